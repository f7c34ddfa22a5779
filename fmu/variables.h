/*
 * variables.h - the FMU's variables: the library's parameter table read through the public API
 * (dose_param_info), the motor command, the choice of controller, and the outputs (state, flows,
 * torques, the figures of the cycle under way and of the last one). The generator of
 * modelDescription.xml and the FMU's binary read the same list, so that value references, types
 * and bounds cannot disagree.
 */
#ifndef DOSE_FMU_VARIABLES_H
#define DOSE_FMU_VARIABLES_H

#include <stddef.h>

typedef enum { FMU_REAL, FMU_INTEGER, FMU_ENUMERATION } fmu_type_t;
typedef enum { FMU_PARAMETER, FMU_INPUT, FMU_OUTPUT, FMU_INDEPENDENT } fmu_causality_t;
typedef enum { FMU_FIXED, FMU_TUNABLE, FMU_DISCRETE, FMU_CONTINUOUS } fmu_variability_t;

/* Where a variable's value lives. */
typedef enum {
    FMU_FROM_TIME,       /* the model time, the independent variable */
    FMU_FROM_PARAMETER,  /* the library parameter `index` (dose_get / dose_set) */
    FMU_FROM_CONTROLLER, /* who commands the motor (the FMU's own parameter) */
    FMU_FROM_U,          /* the motor command input */
    FMU_FROM_STATE,      /* the double at `offset` in dose_state_t */
    FMU_FROM_MODE,       /* dose_state_t.mode */
    FMU_FROM_SAMPLE,     /* the double at `offset` in dose_sample_t */
    FMU_FROM_CYCLE,      /* the double at `offset` in the dose_cycle_t of the cycle under way */
    FMU_FROM_CYCLE_FLAGS,
    FMU_FROM_LAST,       /* the double at `offset` in the dose_cycle_t of the last cycle that ended */
    FMU_FROM_LAST_FLAGS,
    FMU_FROM_CYCLES      /* cycles ended since the initialization */
} fmu_source_t;

enum { FMU_CONTROL_LIMIT_SWITCH = 0, FMU_CONTROL_EXTERNAL = 1 };

typedef struct fmu_variable {
    unsigned vr;
    const char *name, *description, *unit; /* unit "" for none */
    fmu_type_t type;
    fmu_causality_t causality;
    fmu_variability_t variability;
    fmu_source_t source;
    int index;         /* FMU_FROM_PARAMETER: the library's parameter index */
    size_t offset;     /* the struct member of FMU_FROM_STATE/SAMPLE/CYCLE/LAST */
    const char *enum_type;         /* FMU_ENUMERATION: its declared type's name */
    const char *const *labels;     /* FMU_ENUMERATION: the items, value = position */
    int nlabels;
    int has_start;
    double start, min, max;        /* +-HUGE_VAL: no bound */
} fmu_variable_t;

/* Number of variables of the drive's FMU. */
int fmu_variable_count(int drive);
/* The variable at `position` (0-based) of ModelVariables; 0, or -1 if there is none. */
int fmu_variable_at(int drive, int position, fmu_variable_t *v);
/* The variable with value reference vr; 0, or -1 if the drive's FMU has none. */
int fmu_variable_find(int drive, unsigned vr, fmu_variable_t *v);

/* The drives are the library's (dose_drive_count): one FMU each. */
int fmu_drive_valid(int drive);
/* The drive's name and one-line description (dose_drive_info). */
const char *fmu_drive_name(int drive);
const char *fmu_drive_description(int drive);
/* The FMU's model identifier, "libdose_" and the drive's name ("libdose_cam"), into out. */
enum { FMU_IDENTIFIER_SIZE = 64 };
void fmu_model_identifier(int drive, char *out, size_t size);

/* The guid / instantiation token: a digest of the library's version, the parameter table and the
 * FMU's variables, as "{8-4-4-4-12}" hex (size >= 39). */
void fmu_guid(int drive, char *out, size_t size);

#endif /* DOSE_FMU_VARIABLES_H */

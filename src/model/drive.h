/*
 * drive.h - the one interface between the model core and a drive (docs/drives.md).
 *
 * A drive is what moves the plunger: its own parameters (with their defaults, and its defaults
 * for the shared ones), derived constants, validation rules, state vector, right-hand side,
 * Jacobian, root functions and mode rules, samples and its share of the cycle figures. It lives
 * in one place (src/model/drives/NAME.c and its helpers) and the rest of the library reaches it
 * only through this table of operations; the registry (drives.c) lists the drives.
 *
 * A drive keeps what is its own in two plain structs of its own, inside the model: its
 * parameters (described by its parameter entries, offsets into that struct; m->drive_params,
 * dose_own_params) and its data, derived constants and segment state (m->drive_data,
 * dose_own_data), at most DOSE_DRIVE_PARAMS_DOUBLES (for all drives together) and
 * DOSE_DRIVE_DATA_DOUBLES doubles large (model_internal.h).
 */
#ifndef DOSE_MODEL_DRIVE_H
#define DOSE_MODEL_DRIVE_H

#include <stddef.h>

#include "dose.h"
#include "model/params.h"

struct dose_model;
struct dose_rule_report;

/* The physical state in named form; a drive packs it into the integrator's vector and back. */
typedef struct plant_state {
    double phi, omega, x, v, p_pow, p_disp, v_out, v_in, e_motor;
} plant_state_t;

/* What on_roots tells the run loop; the built-in cycle controller (run.c) acts on the sensors. */
enum {
    DOSE_SEGMENT_RESTART = 1,   /* the equations changed (mode, phase, impact): restart */
    DOSE_SENSOR_TOP = 2,        /* the plunger reached the end of its delivery stroke */
    DOSE_SENSOR_BOTTOM = 4,     /* the plunger came back to the start of its stroke */
    DOSE_SENSOR_REVOLUTION = 8, /* the driven shaft completed the revolution of the cycle */
    DOSE_SENSOR_CAVITATION = 16, /* the dispenser pressure fell below the vapour pressure */
    DOSE_SENSOR_RELIEF = 32      /* a relief valve opened or closed (the run is flagged) */
};

/* A default a drive gives to a shared parameter (by name: the shared table's order may change). */
typedef struct dose_param_default_entry {
    const char *name;
    double value;
} dose_param_default_entry_t;

/* A run of a drive's parameters listed after a shared one (NULL: at the end of the table), so
 * that listings keep related parameters together. */
typedef struct dose_param_section {
    const char *after;
    const dose_param_entry_t *entries;
    int count;
} dose_param_section_t;

typedef struct dose_drive {
    const char *name;        /* as the command line and Python spell it: "cam" */
    const char *description; /* one line */
    int reports;             /* DOSE_REPORTS_* of dose.h: the quantities it has */

    /* parameters */
    const dose_param_section_t *param_sections;
    int nsections;
    size_t params_size;                         /* bytes of its parameter struct (<= DOSE_DRIVE_PARAMS_BYTES) */
    const dose_param_default_entry_t *defaults; /* its defaults for shared parameters */
    int ndefaults;
    /* shared parameters it does not use, by prefix ("motor." ...), NULL-terminated, or NULL */
    const char *const *unused_prefixes;

    size_t data_size; /* bytes of its data struct (<= DOSE_DRIVE_DATA_BYTES) */
    size_t n_states;  /* <= DOSE_MODEL_MAX_STATES */
    size_t n_roots;   /* <= DOSE_MODEL_MAX_ROOTS */
    const int *root_directions;
    /* the states whose absolute tolerances resolve the events: the dispenser pressure (a valve's
     * kink) and the speed whose sign change is a halt */
    int pressure_state, speed_state;

    /* Its derived constants, after the shared ones (derived.c); it may set the plunger's power
     * side (dose_model_derived_t). */
    void (*derive)(struct dose_model *m);
    /* Its rules across parameters, reported into r (validate.c). */
    void (*validate)(const struct dose_model *m, struct dose_rule_report *r);
    /* The default initial state (dose_reset). */
    void (*initial_state)(struct dose_model *m);
    /* dose_set_state: check the drive's part of s (nonzero, with the error set, if refused), then
     * apply it once everything is checked. */
    int (*check_state)(const struct dose_model *m, const dose_state_t *s);
    void (*apply_state)(struct dose_model *m, const dose_state_t *s);
    /* Typical magnitudes of the states: the absolute tolerances are rtol times these. */
    void (*state_scales)(const struct dose_model *m, double *scale);
    /* The integrator's vector from the model's state m->plant (angles and integrals from the
     * segment's origin m->origin), and the plant state *s of a vector y (the model unchanged:
     * the run unpacks into m->plant, the cycle figures into a state of their own); unpack sets
 * every member of *s (0 for what the drive does not have). */
    void (*pack)(const struct dose_model *m, double *y);
    void (*unpack)(const struct dose_model *m, const double *y, plant_state_t *s);
    dose_rhs_fn rhs;      /* user pointer: the model */
    dose_jac_fn jacobian; /* df/dy of rhs in the same frozen segment */
    dose_root_fn roots;
    /* A run starts (its cycle state reset, cycle: 1 under the built-in cycle controller). */
    void (*begin_run)(struct dose_model *m, int cycle);
    /* Freeze what the coming segment's equations depend on (mode, phase, signs). */
    void (*begin_segment)(struct dose_model *m);
    /* Apply the roots that fired (which[] from dose_ode_root_info): DOSE_SEGMENT_* | DOSE_SENSOR_*. */
    int (*on_roots)(struct dose_model *m, const int *which);
    /* A sample's t is the public time, dose_model_time(m) (m->t counts from the clock's epoch). */
    void (*sample)(const struct dose_model *m, const double *y, dose_sample_t *s);
    /* The cam's pressure angle |alpha| at the state s, for the cycle's extreme; NULL if none. */
    double (*pressure_angle)(const struct dose_model *m, const plant_state_t *s);
    /* The delivery stroke's duration in the cycle that began at t_start; NULL: from the top sensor. */
    double (*forward_duration)(const struct dose_model *m, double t_start);
    /* The part of its data struct that is the run's (what begin_run starts and the run's mode
     * rules carry on), as bytes from the struct's start: dose_run_for (run_for.c) keeps it with
     * the controller between its calls. 0, 0 if its run keeps nothing; at most
     * DOSE_DRIVE_RUN_DATA_BYTES (run_for.c). */
    size_t run_data_offset, run_data_size;
} dose_drive_t;

/* The registry (drives.c): the drives this build knows, by their number (the paper's D first). */
const dose_drive_t *dose_drive_at(int drive);
/* Where a drive's parameter struct lies within a model's drive parameters (all drives'
 * parameters live in every model: setting another drive's parameter is accepted, as before). */
size_t dose_drive_params_offset(int drive);

#endif /* DOSE_MODEL_DRIVE_H */

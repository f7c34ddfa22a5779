/*
 * instance.h - one FMU instance over the library's public API, apart from any FMI version's
 * calling conventions: the state machine of the standard's co-simulation interface (instantiated,
 * initialization mode, step complete, step failed, terminated, error), values by value reference,
 * the communication step, FMU states as plain data, logging through the importer's logger.
 * fmi2.c maps the FMI 2.0 functions onto it.
 */
#ifndef DOSE_FMU_INSTANCE_H
#define DOSE_FMU_INSTANCE_H

#include <stddef.h>
#include <stdint.h>

#include "dose.h"

typedef enum { FMU_OK, FMU_WARNING, FMU_DISCARD, FMU_ERROR, FMU_FATAL } fmu_status_t;

typedef enum {
    FMU_INSTANTIATED = 1,
    FMU_INITIALIZATION = 2,
    FMU_STEP_COMPLETE = 4,
    FMU_STEP_FAILED = 8,
    FMU_TERMINATED = 16,
    FMU_ERROR_STATE = 32
} fmu_machine_t;

/* What the importer gave: its logger and memory functions, and its pointer for them. */
typedef struct fmu_host {
    void *env;
    void (*log)(void *env, const char *instance_name, fmu_status_t status, const char *category, const char *message);
    void *(*allocate)(void *env, size_t size); /* zeroed memory, NULL if none */
    void (*release)(void *env, void *p);
} fmu_host_t;

/* The log categories of modelDescription.xml, in this order. */
enum { FMU_LOG_ERROR, FMU_LOG_WARNING, FMU_LOG_CALLS, FMU_N_LOG_CATEGORIES };
const char *fmu_log_category_name(int k);
const char *fmu_log_category_description(int k);

/* The most library parameters an FMU state holds. */
#define FMU_MAX_PARAMS 128

/* An FMU state: everything that makes the instance what it is, as plain data (copied to
 * serialize it). */
typedef struct fmu_snapshot {
    char magic[8];
    uint32_t size;
    int drive;
    char guid[40];
    fmu_machine_t machine;
    int controller;
    double u, start_time, stop_time, last_successful_time;
    int stop_defined, has_state;
    int nparams;
    double params[FMU_MAX_PARAMS];
    dose_state_t state;
    dose_cycle_run_t run;
    dose_cycle_t current, last;
    uint64_t cycles;
} fmu_snapshot_t;

typedef struct fmu_instance fmu_instance_t;

/* A new instance of the FMU of the drive of that name (dose_drive_find); NULL (and a message
 * through host->log) if the library has no such drive, the token is not this FMU's or there is
 * no memory. */
fmu_instance_t *fmu_instantiate(const fmu_host_t *host, const char *fn, const char *name, const char *drive_name,
                                const char *token, int logging_on);
void fmu_free(fmu_instance_t *in);

/* Each call names the function the importer called (for messages and the state machine). */
fmu_status_t fmu_set_logging(fmu_instance_t *in, const char *fn, int on, size_t n, const char *const categories[]);
fmu_status_t fmu_setup(fmu_instance_t *in, const char *fn, int tolerance_defined, double tolerance, double start_time,
                       int stop_defined, double stop_time);
fmu_status_t fmu_enter_initialization(fmu_instance_t *in, const char *fn);
fmu_status_t fmu_exit_initialization(fmu_instance_t *in, const char *fn);
fmu_status_t fmu_terminate(fmu_instance_t *in, const char *fn);
fmu_status_t fmu_reset(fmu_instance_t *in, const char *fn);

fmu_status_t fmu_get_real(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, double value[]);
fmu_status_t fmu_get_integer(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, int value[]);
fmu_status_t fmu_set_real(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, const double value[]);
fmu_status_t fmu_set_integer(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, const int value[]);
/* A type the FMU has no variables of (Boolean, String): only n = 0 is right. */
fmu_status_t fmu_no_variables_of_type(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n,
                                      const void *values, int setting);

fmu_status_t fmu_do_step(fmu_instance_t *in, const char *fn, double current_point, double step_size);
/* The model time the last step reached (after a discarded step: how far it got). */
fmu_status_t fmu_last_successful_time(fmu_instance_t *in, const char *fn, double *t);

fmu_status_t fmu_get_state(fmu_instance_t *in, const char *fn, fmu_snapshot_t **state);
fmu_status_t fmu_set_state(fmu_instance_t *in, const char *fn, const fmu_snapshot_t *state);
fmu_status_t fmu_free_state(fmu_instance_t *in, const char *fn, fmu_snapshot_t **state);
/* The bytes a serialized state takes (a state is its own serialization: a fixed size). */
fmu_status_t fmu_state_size(fmu_instance_t *in, const char *fn, const fmu_snapshot_t *state, size_t *size);
fmu_status_t fmu_serialize_state(fmu_instance_t *in, const char *fn, const fmu_snapshot_t *state, char *bytes,
                                 size_t size);
fmu_status_t fmu_deserialize_state(fmu_instance_t *in, const char *fn, const char *bytes, size_t size,
                                   fmu_snapshot_t **state);

/* OK, or DISCARD after a step that stopped part way, in *status. */
fmu_status_t fmu_step_status(fmu_instance_t *in, const char *fn, fmu_status_t *status);
/* A status the FMU cannot give (it does not step asynchronously): a warning, fmi2Discard. */
fmu_status_t fmu_unavailable(fmu_instance_t *in, const char *fn, const char *what);
/* An error for a function the FMU does not provide (its capability flag says so). */
fmu_status_t fmu_not_provided(fmu_instance_t *in, const char *fn, const char *why);
/* The host's env pointer given at fmu_instantiate (the FMI layer's copy of the callbacks). */
void *fmu_host_env(const fmu_instance_t *in);
/* Log an error through the importer's logger and enter the error state (FMU_ERROR). */
fmu_status_t fmu_fail(fmu_instance_t *in, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
int fmu_drive_of(const fmu_instance_t *in);
/* A NULL instance: nothing to log through; the caller returns an error. */
int fmu_is_instance(const fmu_instance_t *in);

#endif /* DOSE_FMU_INSTANCE_H */

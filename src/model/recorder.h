/*
 * recorder.h - the recorder of dose_set_recorder (recorder.c): samples and their envelope
 * written into the caller's arrays, on the run loop's sample path (run.c), and the run that a
 * full recorder suspends between two steps, to go on exactly where it stopped.
 */
#ifndef DOSE_MODEL_RECORDER_H
#define DOSE_MODEL_RECORDER_H

#include "model/model_internal.h"
#include "model/tracker.h"

/* Free places in the recorder's arrays (0 without a recorder). */
size_t dose_recorder_room(const dose_model_t *m);
/* The arrays and their sizes are usable: else the run is refused, naming what is wrong. */
int dose_recorder_check(dose_model_t *m);
/* Where the next sample is written, when the sample can be made there in place (the caller's
 * arrays are of this library's dose_sample_t); else NULL. */
dose_sample_t *dose_recorder_slot(const dose_model_t *m);
/* Write a sample (made in the slot, or copied) and its envelope: the points seen since the last
 * sample, and this one. */
void dose_recorder_put(dose_model_t *m, const dose_sample_t *s);
/* A point of the envelope that is no sample (an accepted step's end between two grid points). */
void dose_recorder_see(dose_model_t *m, const dose_sample_t *s);
/* The recorder keeps an envelope (lo and hi given): the step ends between samples matter. */
int dose_recorder_wants_points(const dose_model_t *m);

/* Which call a suspended run belongs to, and with which arguments it must be repeated. */
typedef enum { SUSPENDED_NONE = 0, SUSPENDED_STEP, SUSPENDED_CYCLE } suspended_kind_t;

/* The run loop between its steps (run.c): what it carries from one step to the next, and the
 * step the integrator has taken but the run not yet applied (pending). */
typedef struct run_loop {
    double t_end;
    uint64_t max_steps, next_progress;
    double next_grid; /* the observer's next grid time (public time) */
    plant_state_t last_good;
    double last_good_t;
    int last_good_mode;
    int pending, pending_rc;
    double pending_t, pending_y[DOSE_MODEL_MAX_STATES];
    dose_ode_stats_t base; /* the integrator's counters when the piece began (carried ticks run them on) */
} run_loop_t;

typedef struct run_suspension {
    suspended_kind_t kind;
    double dt, u; /* dose_step's arguments */
    run_loop_t loop;
    cycle_tracker_t tracker;
    /* what must be as the suspension left it for the repeated call to go on (recorder.c) */
    uint64_t fingerprint;
} run_suspension_t;

/* the suspension fits into the model's storage for it (a C99 compile-time check) */
typedef char run_suspension_fits[sizeof(run_suspension_t) <= sizeof(((dose_model_t *)0)->suspended) ? 1 : -1];

/* Keep the run the recorder stopped: its loop, its figures so far, and the model's fingerprint. */
void dose_suspend_run(dose_model_t *m, suspended_kind_t kind, double dt, double u, const run_loop_t *loop,
                      const cycle_tracker_t *tracker);
/* Is a run of this kind (and arguments) suspended, the model untouched since? Then its loop and
 * tracker come back (returns 1) and it is no longer suspended. Otherwise any suspended run is
 * abandoned (the model stays at its last step boundary) and 0 is returned. */
int dose_resume_run(dose_model_t *m, suspended_kind_t kind, double dt, double u, run_loop_t *loop,
                    cycle_tracker_t *tracker);
/* Which call the suspended run belongs to (SUSPENDED_NONE: none). */
suspended_kind_t dose_suspended_kind(const dose_model_t *m);

#endif /* DOSE_MODEL_RECORDER_H */

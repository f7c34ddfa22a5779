/*
 * run.h - the steps of the run loop (run.c) for a caller that drives another integrator over the
 * model's equations: bench/stiff.c runs SUNDIALS CVODE this way, through the drive's operations
 * (m->ops: rhs, roots, pack/unpack, state_scales) and these two steps, so that the mode logic
 * and the cycle controller are the library's own, not a copy. dose_step and dose_run_cycle run
 * the library's own loop whole; dose_run_for (run_for.c) runs a cycle of the built-in controller
 * in as many pieces as its caller's steps (the last declarations below).
 */
#ifndef DOSE_MODEL_RUN_H
#define DOSE_MODEL_RUN_H

#include "model/model_internal.h"
#include "model/tracker.h"

/* A run starts at the model's state with the control input u held (control CONTROL_HELD) or the
 * built-in cycle controller (CONTROL_CYCLE): run context reset, the drive's run and first
 * segment begun. The caller then (re)starts its integrator at m->t from the drive's pack()
 * (m->t: the time since the model clock's epoch, clock.c). */
void dose_run_begin(dose_model_t *m, control_kind_t control, double u);
/* The roots that fired (which[i] = +1 rose, -1 fell, 0 not), after the caller moved the model
 * to their time (m->t, unpack): the drive's mode rules, then the controller. Returns the
 * drive's DOSE_SEGMENT_* | DOSE_SENSOR_* answer: with DOSE_SEGMENT_RESTART the caller restarts
 * its integrator. m->run.cycle_done says when a cycle has ended. */
int dose_run_apply_roots(dose_model_t *m, const int *which);

/* How a run begins: who commands the motor, and the input u it starts with. */
typedef struct run_start {
    control_kind_t control;
    double u;
} run_start_t;

/* Everything that can refuse a run (the parameters' rules, the solver's settings), before
 * anything of the model changes. */
int dose_run_prepare(dose_model_t *m);
/* Integrate from the model's state to t_end (or until the built-in controller's cycle is done,
 * m->run.cycle_done), after dose_run_prepare succeeded. start != NULL begins a run
 * (dose_run_begin) and its figures (*tracker) at the present state. start == NULL goes on with
 * the controller (m->run), the drive's run (its run data, drive.h) and the figures as the
 * previous piece left them, the input u the model's. The integrator restarts either way.
 * *st: the integrator's work of this piece, already added to the model's totals. On failure
 * the model holds the last good point. */
int dose_run_piece(dose_model_t *m, double t_end, const run_start_t *start, cycle_tracker_t *tracker,
                   dose_ode_stats_t *st);
/* The figures of the cycle *c tracks, up to the model's present state, with the integrator's
 * work *st; out may be NULL, out->size set by the caller. */
void dose_run_fill_cycle(const dose_model_t *m, const cycle_tracker_t *c, const dose_ode_stats_t *st,
                         dose_cycle_t *out);

#endif /* DOSE_MODEL_RUN_H */

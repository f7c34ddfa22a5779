/*
 * run.h - the steps of the run loop (run.c) for a caller that drives another integrator over the
 * model's equations: bench/stiff.c runs SUNDIALS CVODE this way, through the drive's operations
 * (m->ops: rhs, roots, pack/unpack, state_scales) and these two steps, so that the mode logic
 * and the cycle controller are the library's own, not a copy.
 */
#ifndef DOSE_MODEL_RUN_H
#define DOSE_MODEL_RUN_H

#include "model/model_internal.h"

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

#endif /* DOSE_MODEL_RUN_H */

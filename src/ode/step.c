/*
 * step.c - dose_ode_step: one accepted step at a time (CVODE's CV_ONE_STEP with a stop time).
 *
 * The driver of dose_ode_advance runs with one_step set: it returns after the first accepted
 * step (or at a root inside it), so the step sequence, the tout rule, the failure handling and
 * the roots are exactly those of dose_ode_advance; a far tout taken step by step visits the same
 * points as one advance call. The step budget (dose_ode_set_max_steps) bounds the attempts of
 * one call. After a DOSE_ROOT, the next call first finishes the rest of that step (more roots
 * there, else DOSE_OK at the step's end) without taking a new one.
 */
#include "ode/ode_internal.h"

int dose_ode_step(dose_ode_t *ode, double tout, double *t, double *y)
{
    return dose_ode_integrate(ode, tout, 1, t, y);
}

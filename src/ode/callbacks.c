/*
 * callbacks.c - the user-callback contract (SUNDIALS'), applied in one place:
 * 0 success, > 0 recoverable (the driver retries with a smaller step), < 0 fatal.
 * A derivative with NaN or infinity is treated as recoverable by the driver too (a step that was
 * too large often leaves the domain of f), up to a limit.
 */
#include <math.h>

#include "ode/ode_internal.h"

/* x * 0 is 0 for every finite x and NaN for a NaN or an infinity: one multiply-add per value
 * and no branch (this runs after every evaluation). */
static int all_finite(const double *v, size_t n)
{
    double probe = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        probe += v[i] * 0.0;
    return probe == 0.0;
}

/* t is internal (ode_internal.h): the callbacks see the caller's time. */
int dose_ode_call_rhs(struct dose_ode *ode, double t, const double *y, double *dydt)
{
    int rc;
    ode->stats.nfev++;
    rc = ode->rhs(dose_ode_public_time(ode, t), y, dydt, ode->user);
    if (rc < 0)
        return DOSE_ECALLBACK;
    if (rc > 0)
        return ODE_RECOVER;
    return all_finite(dydt, ode->n) ? 0 : ODE_NONFINITE;
}

/* Root functions are evaluated on the interpolant, never to take a step: a smaller step would
 * not help, so any nonzero return is fatal, and a non-finite g is an error of its own. */
int dose_ode_call_roots(struct dose_ode *ode, double t, const double *y, double *g)
{
    if (ode->g(dose_ode_public_time(ode, t), y, g, ode->user) != 0)
        return DOSE_ECALLBACK;
    return all_finite(g, ode->ng) ? 0 : DOSE_ENONFINITE;
}

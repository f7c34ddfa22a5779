/*
 * callbacks.c - the user-callback contract (SUNDIALS'), applied in one place:
 * 0 success, > 0 recoverable (the driver retries with a smaller step), < 0 fatal.
 * A derivative with NaN or infinity is treated as recoverable by the driver too (a step that was
 * too large often leaves the domain of f), up to a limit.
 */
#include <math.h>

#include "ode/ode_internal.h"

/* x * 0 is 0 for every finite x and NaN for a NaN or an infinity: one multiply-add per value
 * and no branch (this runs after every evaluation). Four sums at a time: the loop's own
 * counting was as many instructions as the test. */
static int all_finite(const double *v, size_t n)
{
    double p0 = 0.0, p1 = 0.0, p2 = 0.0, p3 = 0.0;
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        p0 += v[i] * 0.0;
        p1 += v[i + 1] * 0.0;
        p2 += v[i + 2] * 0.0;
        p3 += v[i + 3] * 0.0;
    }
    for (; i < n; i++)
        p0 += v[i] * 0.0;
    return (p0 + p1) + (p2 + p3) == 0.0;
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

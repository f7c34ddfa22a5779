/*
 * hinit.c - the first step size of Hairer's codes (HINIT), shared by the adaptive methods.
 *
 * With norms not divided by n and sk = atol + rtol*|y0|: h = 0.01*sqrt(dny/dnf) (1e-6 if either
 * is tiny), capped by hmax; one explicit Euler step gives f1 and der2 = |f1 - f0|/h; with
 * der12 = max(der2, sqrt(dnf)) the step solves h^order * der12 = 0.01, and is at most 100 times
 * the first guess and hmax. A user h0 (dose_ode_set_initial_step) wins.
 */
#include <math.h>

#include "ode/ode_internal.h"


int dose_ode_initial_step(struct dose_ode *ode, double tout, double hmax, double order, double *hout)
{
    const size_t n = ode->n;
    const double *y = ode->y, *f0 = ode->f, *atol = ode->atol;
    const double rtol = ode->rtol, posneg = tout >= ode->t ? 1.0 : -1.0;
    double *y1 = ode->ynew, *f1 = ode->fnew;
    double dnf = 0.0, dny = 0.0, der2 = 0.0, der12, h, h1;
    size_t i;
    int rc;

    if (ode->h0 > 0.0) {
        *hout = posneg * fmin(ode->h0, hmax);
        return 0;
    }
    for (i = 0; i < n; i++) {
        double sk = fmax(atol[i] + rtol * fabs(y[i]), 1e-300); /* atol = 0 at y = 0 */
        dnf += dose_ode_square(f0[i] / sk);
        dny += dose_ode_square(y[i] / sk);
    }
    if (dnf <= 1.0e-10 || dny <= 1.0e-10)
        h = 1.0e-6;
    else
        h = sqrt(dny / dnf) * 0.01;
    h = posneg * fmin(h, hmax);
    /* One explicit Euler step. A recoverable failure there shrinks the trial step. */
    for (;;) {
        for (i = 0; i < n; i++)
            y1[i] = y[i] + h * f0[i];
        rc = dose_ode_call_rhs(ode, ode->t + h, y1, f1);
        if (rc <= 0)
            break;
        ode->nfail++;
        h *= 0.25;
        if (0.1 * fabs(h) <= fabs(ode->t) * ODE_UROUND || h == 0.0)
            return rc == ODE_NONFINITE ? DOSE_ENONFINITE : DOSE_ESTEP;
    }
    if (rc < 0)
        return rc;
    for (i = 0; i < n; i++) {
        double sk = fmax(atol[i] + rtol * fabs(y[i]), 1e-300);
        der2 += dose_ode_square((f1[i] - f0[i]) / sk);
    }
    der2 = sqrt(der2) / fabs(h);
    der12 = fmax(der2, sqrt(dnf));
    if (der12 <= 1.0e-15)
        h1 = fmax(1.0e-6, fabs(h) * 1.0e-3);
    else
        h1 = pow(0.01 / der12, 1.0 / order);
    *hout = posneg * fmin(fmin(100.0 * fabs(h), h1), hmax);
    return 0;
}

/*
 * rk4.c - the classic fixed-step 4th-order Runge-Kutta method: deterministic cost per step
 * (firmware-style stepping) and a fast rough option. No error estimate: every step is accepted.
 *
 * The step is dose_ode_set_initial_step's h0, or, when that is 0, (tout - t0)/100 for the first
 * tout after dose_ode_init, capped by the maximum step size. Steps still end exactly at tout
 * (the driver's last-step rule), and a failed right-hand side still shrinks a step for a retry.
 * Dense output is the cubic Hermite interpolant of the step's end values and derivatives (f at
 * the new point is evaluated anyway: it is the next step's first stage).
 */
#include <math.h>

#include "ode/ode_internal.h"

enum { RK4_K2 = 0, RK4_K3, RK4_K4 };

static void rk4_reset(struct dose_ode *ode) { ode->method_state.rk4.h = 0.0; }

static int rk4_initial_step(struct dose_ode *ode, double tout, double hmax, double *hout)
{
    double h = ode->h0 > 0.0 ? ode->h0 : fabs(tout - ode->t) / 100.0;
    h = fmin(h, hmax);
    if (!(h > 0.0))
        return DOSE_ESTEP;
    ode->method_state.rk4.h = h;
    *hout = tout >= ode->t ? h : -h;
    return 0;
}

static int rk4_attempt(struct dose_ode *ode, double h, double *err)
{
    const size_t n = ode->n;
    const double t = ode->t, hh = 0.5 * h;
    const double *restrict y = ode->y, *restrict k1 = ode->f;
    double *restrict k2 = ode->stage[RK4_K2], *restrict k3 = ode->stage[RK4_K3];
    double *restrict k4 = ode->stage[RK4_K4];
    double *restrict y1 = ode->ynew;
    size_t i;
    int rc;

    for (i = 0; i < n; i++)
        y1[i] = y[i] + hh * k1[i];
    if ((rc = dose_ode_call_rhs(ode, t + hh, y1, k2)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        y1[i] = y[i] + hh * k2[i];
    if ((rc = dose_ode_call_rhs(ode, t + hh, y1, k3)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        y1[i] = y[i] + h * k3[i];
    if ((rc = dose_ode_call_rhs(ode, t + h, y1, k4)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        y1[i] = y[i] + (h / 6.0) * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    if ((rc = dose_ode_call_rhs(ode, t + h, y1, ode->fnew)) != 0)
        return rc;
    *err = 0.0;
    return 0;
}

/* Fixed step: always the chosen size, whatever the last (possibly shortened) step was. */
static double rk4_control(struct dose_ode *ode, double h, double err)
{
    (void)err;
    return h >= 0.0 ? ode->method_state.rk4.h : -ode->method_state.rk4.h;
}

static void rk4_accepted(struct dose_ode *ode, double h)
{
    size_t i;
    for (i = 0; i < ode->n; i++) {
        ode->cont[0][i] = ode->y[i];
        ode->cont[1][i] = ode->ynew[i] - ode->y[i];
        ode->cont[2][i] = h * ode->f[i];
        ode->cont[3][i] = h * ode->fnew[i];
    }
}

/* Cubic Hermite: y0 + (3 th^2 - 2 th^3) (y1 - y0) + (th^3 - 2 th^2 + th) h f0 + (th^3 - th^2) h f1 */
static void rk4_dense(const struct dose_ode *ode, double t, double *y)
{
    const double th = (t - ode->t_old) / ode->h_done;
    const double th2 = th * th, th3 = th2 * th;
    const double b1 = 3.0 * th2 - 2.0 * th3, b2 = th3 - 2.0 * th2 + th, b3 = th3 - th2;
    size_t i;
    for (i = 0; i < ode->n; i++)
        y[i] = ode->cont[0][i] + b1 * ode->cont[1][i] + b2 * ode->cont[2][i] + b3 * ode->cont[3][i];
}

const ode_method_t dose_ode_method_rk4 = {
    "rk4", rk4_reset, rk4_initial_step, rk4_attempt, rk4_control, rk4_accepted, rk4_dense, NULL, {4, 0, 3, 0, 1, 0}
};

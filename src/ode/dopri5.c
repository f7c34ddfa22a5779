/*
 * dopri5.c - Dormand-Prince 5(4) as in Hairer's code "dopri5" (Hairer, Norsett & Wanner,
 * Solving ODEs I, 2nd ed.; code version of 2005): the tableau, FSAL, the error norm, the PI
 * ("Lund-stabilized") controller, HINIT, the stiffness test and Shampine's dense output.
 *
 * Expressions keep the reference code's order of operations so that the step sequence (and the
 * counts on its test problems) come out the same. docs/ode.md ("DOPRI5") lists the numbers.
 */
#include <math.h>

#include "minmax.h"
#include "ode/ode_internal.h"

/* Nodes and coefficients (Hairer's CDOPRI). */
#define C2 0.2
#define C3 0.3
#define C4 0.8
#define C5 (8.0 / 9.0)
#define A21 0.2
#define A31 (3.0 / 40.0)
#define A32 (9.0 / 40.0)
#define A41 (44.0 / 45.0)
#define A42 (-56.0 / 15.0)
#define A43 (32.0 / 9.0)
#define A51 (19372.0 / 6561.0)
#define A52 (-25360.0 / 2187.0)
#define A53 (64448.0 / 6561.0)
#define A54 (-212.0 / 729.0)
#define A61 (9017.0 / 3168.0)
#define A62 (-355.0 / 33.0)
#define A63 (46732.0 / 5247.0)
#define A64 (49.0 / 176.0)
#define A65 (-5103.0 / 18656.0)
#define A71 (35.0 / 384.0)
#define A73 (500.0 / 1113.0)
#define A74 (125.0 / 192.0)
#define A75 (-2187.0 / 6784.0)
#define A76 (11.0 / 84.0)
/* Error coefficients: 5th-order weights minus the embedded 4th-order ones. */
#define E1 (71.0 / 57600.0)
#define E3 (-71.0 / 16695.0)
#define E4 (71.0 / 1920.0)
#define E5 (-17253.0 / 339200.0)
#define E6 (22.0 / 525.0)
#define E7 (-1.0 / 40.0)
/* Shampine's dense output of order 4. */
#define D1 (-12715105075.0 / 11282082432.0)
#define D3 (87487479700.0 / 32700410799.0)
#define D4 (-10690763975.0 / 1880347072.0)
#define D5 (701980252875.0 / 199316789632.0)
#define D6 (-1453857185.0 / 822651844.0)
#define D7 (69997945.0 / 29380423.0)

/* Controller defaults of dopri5. */
#define SAFE 0.9
#define FAC1 0.2   /* h_new / h >= FAC1 */
#define FAC2 10.0  /* h_new / h <= FAC2 */
#define BETA 0.04  /* Lund stabilization */
#define FACOLD0 1.0e-4

/* Stiffness test: every ode->stiff_interval accepted steps (Hairer's NSTIFF), and at each step
 * while positive results accumulate. */
#define STIFF_HLAMB 3.25
#define STIFF_COUNT 15
#define NONSTIFF_RESET 6

/* The stages live in the shared work vectors; k1 is ode->f (FSAL), k7 is ode->fnew. */
enum { K2 = 0, K3, K4, K5, K6, YSTI };

static void dopri5_reset(struct dose_ode *ode)
{
    ode->method_state.dopri5.facold = FACOLD0;
    ode->method_state.dopri5.hlamb = 0.0;
    ode->method_state.dopri5.iasti = 0;
    ode->method_state.dopri5.nonsti = 0;
}


/* HINIT for order 5 (hinit.c). */
static int dopri5_initial_step(struct dose_ode *ode, double tout, double hmax, double *hout)
{
    return dose_ode_initial_step(ode, tout, hmax, 5.0, hout);
}

static int dopri5_attempt(struct dose_ode *ode, double h, double *errout)
{
    const size_t n = ode->n;
    const double t = ode->t;
    const double *restrict y = ode->y;
    const double *restrict k1 = ode->f;
    const double *restrict atol = ode->atol;
    double *restrict k2 = ode->stage[K2], *restrict k3 = ode->stage[K3];
    double *restrict k4 = ode->stage[K4], *restrict k5 = ode->stage[K5];
    double *restrict k6 = ode->stage[K6], *restrict ysti = ode->stage[YSTI];
    double *restrict y1 = ode->ynew, *restrict k7 = ode->fnew;
    const double rtol = ode->rtol;
    double err = 0.0;
    size_t i;
    int rc;

    for (i = 0; i < n; i++)
        y1[i] = y[i] + h * A21 * k1[i];
    if ((rc = dose_ode_call_rhs(ode, t + C2 * h, y1, k2)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        y1[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    if ((rc = dose_ode_call_rhs(ode, t + C3 * h, y1, k3)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        y1[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    if ((rc = dose_ode_call_rhs(ode, t + C4 * h, y1, k4)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        y1[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    if ((rc = dose_ode_call_rhs(ode, t + C5 * h, y1, k5)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        ysti[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    if ((rc = dose_ode_call_rhs(ode, t + h, ysti, k6)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        y1[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    /* FSAL: the 7th stage is f at the new point, the next step's first stage. */
    if ((rc = dose_ode_call_rhs(ode, t + h, y1, k7)) != 0)
        return rc;

    /* err = sqrt(1/n sum (e_i / sk_i)^2), sk_i = atol_i + rtol max(|y0_i|, |y1_i|) */
    for (i = 0; i < n; i++) {
        double e = (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]) * h;
        double sk = atol[i] + rtol * dose_larger(fabs(y1[i]), fabs(y[i]));
        /* atol_i = 0 with y_i = 0: only an exactly zero error passes */
        if (sk < 1e-300)
            sk = 1e-300;
        err = err + dose_ode_square(e / sk);
    }
    *errout = sqrt(err / (double)n);
    return 0;
}

/* PI controller: fac = err^expo1 / facold^beta (limited to [1/fac2, 1/fac1] after /safe). */
static double dopri5_control(struct dose_ode *ode, double h, double err)
{
    struct ode_dopri5_state *s = &ode->method_state.dopri5;
    const double expo1 = 0.2 - BETA * 0.75;
    const double facc1 = 1.0 / FAC1, facc2 = 1.0 / FAC2;
    double fac11 = pow(err, expo1);
    double fac = fac11 / pow(s->facold, BETA);

    if (err <= 1.0) {
        fac = dose_larger(dose_smaller(fac / SAFE, facc1), facc2);
        s->facold = dose_larger(err, 1.0e-4);
        return h / fac;
    }
    return h / dose_smaller(fac11 / SAFE, facc1);
}

/* Stiffness test: h*|lambda| estimated from the last two stages, which share the time t + h. */
static void dopri5_stiffness(struct dose_ode *ode, double h)
{
    struct ode_dopri5_state *s = &ode->method_state.dopri5;
    const double *k7 = ode->fnew, *k6 = ode->stage[K6];
    const double *y1 = ode->ynew, *ysti = ode->stage[YSTI];
    double stnum = 0.0, stden = 0.0;
    size_t i;

    if (ode->stats.naccept % ode->stiff_interval != 0 && s->iasti <= 0)
        return;
    for (i = 0; i < ode->n; i++) {
        stnum = stnum + dose_ode_square(k7[i] - k6[i]);
        stden = stden + dose_ode_square(y1[i] - ysti[i]);
    }
    if (stden > 0.0)
        s->hlamb = fabs(h) * sqrt(stnum / stden);
    if (s->hlamb > STIFF_HLAMB) {
        s->nonsti = 0;
        s->iasti++;
        /* dopri5 stops here; we only report it (the caller may switch to a stiff method). */
        if (s->iasti >= STIFF_COUNT)
            ode->stats.stiff = 1;
    } else {
        s->nonsti++;
        if (s->nonsti == NONSTIFF_RESET)
            s->iasti = 0;
    }
}

static void dopri5_accepted(struct dose_ode *ode, double h)
{
    const size_t n = ode->n;
    const double *y = ode->y, *y1 = ode->ynew, *k1 = ode->f, *k7 = ode->fnew;
    const double *k3 = ode->stage[K3], *k4 = ode->stage[K4], *k5 = ode->stage[K5];
    const double *k6 = ode->stage[K6];
    double *c0 = ode->cont[0], *c1 = ode->cont[1], *c2 = ode->cont[2], *c3 = ode->cont[3];
    double *c4 = ode->cont[4];
    size_t i;

    dopri5_stiffness(ode, h);
    for (i = 0; i < n; i++) {
        double ydiff = y1[i] - y[i];
        double bspl = h * k1[i] - ydiff;
        c0[i] = y[i];
        c1[i] = ydiff;
        c2[i] = bspl;
        c3[i] = -h * k7[i] + ydiff - bspl;
        c4[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
}

/* y(theta) = c0 + theta (c1 + (1 - theta)(c2 + theta (c3 + (1 - theta) c4))) */
static void dopri5_dense(const struct dose_ode *ode, double t, double *y)
{
    const double theta = (t - ode->t_old) / ode->h_done, theta1 = 1.0 - theta;
    const double *c0 = ode->cont[0], *c1 = ode->cont[1], *c2 = ode->cont[2];
    const double *c3 = ode->cont[3], *c4 = ode->cont[4];
    size_t i;
    for (i = 0; i < ode->n; i++)
        y[i] = c0[i] + theta * (c1[i] + theta1 * (c2[i] + theta * (c3[i] + theta1 * c4[i])));
}

const ode_method_t dose_ode_method_dopri5 = {
    "dopri5", dopri5_reset, dopri5_initial_step, dopri5_attempt,
    dopri5_control, dopri5_accepted, dopri5_dense, NULL, {5, 4, 4, 0, 0, 0}
};

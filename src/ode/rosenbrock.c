/*
 * rosenbrock.c - RODAS4: the Rosenbrock method of Hairer & Wanner's code "rodas" (Solving ODEs
 * II, 2nd ed., section IV.7; rodas.f of 1996, coefficients METH = 1, "see book page 452").
 * Six stages, order 4 with an embedded order-3 solution, L-stable and stiffly accurate (the
 * solution is the last stage value plus its increment, so the error estimate is the last
 * increment k6), dense output of order 3 from the stages. docs/stiff.md explains the choice.
 *
 * One step from (t, y), with J = df/dy (t, y), fx = df/dt (t, y) and the iteration matrix
 * E = I / (h gamma) - J, factored once per attempt:
 *   E k_i = f(t + alpha_i h, y + sum_{j<i} a_ij k_j) + sum_{j<i} (c_ij / h) k_j + h d_i fx
 *   y1 = y + a51 k1 + ... + a54 k4 + k5 + k6,   err = ||k6||.
 * The Jacobian (and fx) is that of the step's start point: after a rejection it is re-used and
 * only E is refactored; after an accepted step it is evaluated anew. J comes from the user's
 * callback (dose_ode_set_jacobian) or by forward differences, column by column, with the
 * increments of rodas, sqrt(uround max(1e-5, |y_j|)); fx always by a forward difference in t
 * (one evaluation per Jacobian; exactly 0 for an autonomous f).
 *
 * Error norm and controller are those of rodas: err = sqrt(1/n sum (k6_i / sk_i)^2) with
 * sk_i = atol_i + rtol max(|y0_i|, |y1_i|); fac = max(1/6, min(5, err^(1/4) / 0.9)), h_new =
 * h / fac, with Gustafsson's predictive controller on accepted steps. A singular E (zero or
 * non-finite pivot) makes the driver retry with a smaller step; SINGULAR_LIMIT singular
 * matrices in a row end with DOSE_ESINGULAR.
 *
 * Workspace: all in the integrator's block (stage[0..5] = k1..k6, stage[6] = fx, stage[7] =
 * scratch; ynew holds the stage values; jacobian, lu, pivots); nothing is allocated.
 */
#include <math.h>
#include <string.h>

#include "ode/lu.h"
#include "ode/ode_internal.h"

/* rodas.f, ROCOE, METH = 1 */
#define GAMMA 0.25
#define C2 0.386
#define C3 0.21
#define C4 0.63
#define D1 0.25
#define D2 (-0.1043)
#define D3 0.1035
#define D4 (-0.03620000000000023)
#define A21 1.544
#define A31 0.9466785280815826
#define A32 0.2557011698983284
#define A41 3.314825187068521
#define A42 2.896124015972201
#define A43 0.9986419139977817
#define A51 1.221224509226641
#define A52 6.019134481288629
#define A53 12.53708332932087
#define A54 (-0.6878860361058950)
#define G21 (-5.6688)
#define G31 (-2.430093356833875)
#define G32 (-0.2063599157091915)
#define G41 (-0.1073529058151375)
#define G42 (-9.594562251023355)
#define G43 (-20.47028614809616)
#define G51 7.496443313967647
#define G52 (-10.24680431464352)
#define G53 (-33.99990352819905)
#define G54 11.70890893206160
#define G61 8.083246795921522
#define G62 (-7.981132988064893)
#define G63 (-31.52159432874371)
#define G64 16.31930543123136
#define G65 (-6.058818238834054)
/* dense output */
#define D21 10.12623508344586
#define D22 (-7.487995877610167)
#define D23 (-34.80091861555747)
#define D24 (-7.992771707568823)
#define D25 1.025137723295662
#define D31 (-0.6762803392801253)
#define D32 6.087714651680015
#define D33 16.43084320892478
#define D34 24.76722511418386
#define D35 (-6.594389125716872)

/* Controller of rodas: 0.2 <= h_new / h <= 6 (FAC1 = 1/0.2, FAC2 = 1/6), SAFE = 0.9. */
#define SAFE 0.9
#define FACL 5.0
#define FACR (1.0 / 6.0)
#define PREDICTIVE 1           /* Gustafsson's controller (rodas' default, IWORK(3) = 1) */
#define SINGULAR_LIMIT 5       /* singular matrices in a row before DOSE_ESINGULAR */
#define FD_UROUND 1.0e-16      /* rodas' UROUND in the difference increments */
#define SQRT_UROUND 1.0e-8

enum { K1 = 0, K2, K3, K4, K5, K6, FX, DY };

static void rodas_reset(struct dose_ode *ode)
{
    struct ode_rodas4_state *s = &ode->ms.rodas4;
    s->jac_valid = 0;
    s->nsing = 0;
    s->naccpt = 0;
    s->hacc = 0.0;
    s->erracc = 1.0e-2;
}

static double sq(double x) { return x * x; }

/* HINIT of Hairer's codes for a method of order 4 (hinit.c); rodas itself starts at 1e-6. */
static int rodas_initial_step(struct dose_ode *ode, double tout, double hmax, double *hout)
{
    return ode_initial_step(ode, tout, hmax, 4.0, hout);
}

/* J and fx at the step's start (t, y), f0 = f(t, y). */
static int rodas_jacobian(struct dose_ode *ode)
{
    const size_t n = ode->n;
    const double t = ode->t, *y = ode->y, *f0 = ode->f;
    double *jac = ode->jacobian, *yp = ode->ynew, *fp = ode->stage[DY], *fx = ode->stage[FX];
    double delt;
    size_t i, j;
    int rc;

    ode->stats.njac++;
    if (ode->jac != NULL) {
        if (ode->jac(t, y, f0, jac, ode->user) != 0)
            return DOSE_ECALLBACK;
        for (i = 0; i < n * n; i++)
            if (!isfinite(jac[i]))
                return DOSE_ENONFINITE;
    } else {
        memcpy(yp, y, n * sizeof *yp);
        for (j = 0; j < n; j++) {
            double ysafe = y[j], scale = fmax(fabs(ysafe), ode->atol[j] / ode->rtol);
            delt = scale > 0.0 ? SQRT_UROUND * scale : sqrt(FD_UROUND * 1.0e-5);
            yp[j] = ysafe + delt;
            delt = yp[j] - ysafe; /* the increment actually representable */
            if ((rc = ode_call_rhs(ode, t, yp, fp)) != 0)
                return rc;
            for (i = 0; i < n; i++)
                jac[i * n + j] = (fp[i] - f0[i]) / delt;
            yp[j] = ysafe;
        }
    }
    delt = sqrt(FD_UROUND * fmax(1.0e-5, fabs(t)));
    {
        double tp = t + delt;
        delt = tp - t;
        if ((rc = ode_call_rhs(ode, tp, y, fp)) != 0)
            return rc;
        for (i = 0; i < n; i++)
            fx[i] = (fp[i] - f0[i]) / delt;
    }
    ode->ms.rodas4.jac_valid = 1;
    return 0;
}

/* k = E^-1 (dy + hd fx + sum_j g_j k_j): the right-hand side is already in k. */
#define SOLVE(k) ode_lu_solve(n, lu, piv, (k))

static int rodas_attempt(struct dose_ode *ode, double h, double *errout)
{
    struct ode_rodas4_state *s = &ode->ms.rodas4;
    const size_t n = ode->n;
    const double t = ode->t, rtol = ode->rtol;
    const double *restrict y = ode->y, *restrict f0 = ode->f, *restrict atol = ode->atol;
    const double *restrict jac = ode->jacobian;
    double *restrict k1 = ode->stage[K1], *restrict k2 = ode->stage[K2];
    double *restrict k3 = ode->stage[K3], *restrict k4 = ode->stage[K4];
    double *restrict k5 = ode->stage[K5], *restrict k6 = ode->stage[K6];
    double *restrict fx = ode->stage[FX], *restrict dy = ode->stage[DY];
    double *restrict yn = ode->ynew, *restrict lu = ode->lu;
    int *piv = ode->pivots;
    double fac, err = 0.0;
    double hd1, hd2, hd3, hd4, hc21, hc31, hc32, hc41, hc42, hc43, hc51, hc52, hc53, hc54;
    double hc61, hc62, hc63, hc64, hc65;
    size_t i, nn = n * n;
    int rc;

    if (!s->jac_valid && (rc = rodas_jacobian(ode)) != 0)
        return rc;

    /* E = I / (h gamma) - J */
    fac = 1.0 / (h * GAMMA);
    for (i = 0; i < nn; i++)
        lu[i] = -jac[i];
    for (i = 0; i < n; i++)
        lu[i * n + i] += fac;
    ode->stats.ndecomp++;
    if (ode_lu_factor(n, lu, piv) != 0) {
        if (++s->nsing >= SINGULAR_LIMIT)
            return DOSE_ESINGULAR;
        return ODE_RECOVER;
    }
    s->nsing = 0;

    hc21 = G21 / h; hc31 = G31 / h; hc32 = G32 / h;
    hc41 = G41 / h; hc42 = G42 / h; hc43 = G43 / h;
    hc51 = G51 / h; hc52 = G52 / h; hc53 = G53 / h; hc54 = G54 / h;
    hc61 = G61 / h; hc62 = G62 / h; hc63 = G63 / h; hc64 = G64 / h; hc65 = G65 / h;
    hd1 = h * D1; hd2 = h * D2; hd3 = h * D3; hd4 = h * D4;

    for (i = 0; i < n; i++)
        k1[i] = f0[i] + hd1 * fx[i];
    SOLVE(k1);

    for (i = 0; i < n; i++)
        yn[i] = y[i] + A21 * k1[i];
    if ((rc = ode_call_rhs(ode, t + C2 * h, yn, dy)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        k2[i] = dy[i] + hd2 * fx[i] + hc21 * k1[i];
    SOLVE(k2);

    for (i = 0; i < n; i++)
        yn[i] = y[i] + A31 * k1[i] + A32 * k2[i];
    if ((rc = ode_call_rhs(ode, t + C3 * h, yn, dy)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        k3[i] = dy[i] + hd3 * fx[i] + (hc31 * k1[i] + hc32 * k2[i]);
    SOLVE(k3);

    for (i = 0; i < n; i++)
        yn[i] = y[i] + A41 * k1[i] + A42 * k2[i] + A43 * k3[i];
    if ((rc = ode_call_rhs(ode, t + C4 * h, yn, dy)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        k4[i] = dy[i] + hd4 * fx[i] + (hc41 * k1[i] + hc42 * k2[i] + hc43 * k3[i]);
    SOLVE(k4);

    for (i = 0; i < n; i++)
        yn[i] = y[i] + A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i];
    if ((rc = ode_call_rhs(ode, t + h, yn, dy)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        k5[i] = dy[i] + (hc51 * k1[i] + hc52 * k2[i] + hc53 * k3[i] + hc54 * k4[i]);
    SOLVE(k5);

    /* embedded solution (order 3): the 6th stage value */
    for (i = 0; i < n; i++)
        yn[i] += k5[i];
    if ((rc = ode_call_rhs(ode, t + h, yn, dy)) != 0)
        return rc;
    for (i = 0; i < n; i++)
        k6[i] = dy[i] + (hc61 * k1[i] + hc62 * k2[i] + hc63 * k3[i] + hc64 * k4[i] + hc65 * k5[i]);
    SOLVE(k6);

    /* new solution (order 4) and the error k6 */
    for (i = 0; i < n; i++) {
        double sk;
        yn[i] += k6[i];
        sk = atol[i] + rtol * fmax(fabs(y[i]), fabs(yn[i]));
        if (sk < 1e-300)
            sk = 1e-300;
        err += sq(k6[i] / sk);
    }
    err = sqrt(err / (double)n);
    if (!isfinite(err)) /* the stages overflowed: retry smaller */
        return ODE_NONFINITE;
    *errout = err;
    /* f at the new point, the next step's f0: only needed when the step is accepted */
    if (err <= 1.0 && (rc = ode_call_rhs(ode, t + h, yn, ode->fnew)) != 0)
        return rc;
    return 0;
}

static double rodas_control(struct dose_ode *ode, double h, double err)
{
    struct ode_rodas4_state *s = &ode->ms.rodas4;
    double fac = fmax(FACR, fmin(FACL, pow(err, 0.25) / SAFE));
    double hnew = h / fac;
    if (err <= 1.0) {
        if (PREDICTIVE) {
            if (s->naccpt >= 1) {
                double facgus = (s->hacc / h) * pow(err * err / s->erracc, 0.25) / SAFE;
                facgus = fmax(FACR, fmin(FACL, facgus));
                fac = fmax(fac, facgus);
                hnew = h / fac;
            }
            s->hacc = h;
            s->erracc = fmax(1.0e-2, err);
        }
        s->naccpt++;
    }
    return hnew;
}

/* Dense output of rodas: y(s) = (1 - s) y0 + s (y1 + (1 - s)(c2 + s c3)). The Jacobian of the
 * step's start no longer applies at its end. */
static void rodas_accepted(struct dose_ode *ode, double h)
{
    const size_t n = ode->n;
    const double *k1 = ode->stage[K1], *k2 = ode->stage[K2], *k3 = ode->stage[K3];
    const double *k4 = ode->stage[K4], *k5 = ode->stage[K5];
    const double *y = ode->y, *yn = ode->ynew;
    double *c0 = ode->cont[0], *c1 = ode->cont[1], *c2 = ode->cont[2], *c3 = ode->cont[3];
    size_t i;
    (void)h;
    for (i = 0; i < n; i++) {
        c0[i] = y[i];
        c1[i] = yn[i];
        c2[i] = D21 * k1[i] + D22 * k2[i] + D23 * k3[i] + D24 * k4[i] + D25 * k5[i];
        c3[i] = D31 * k1[i] + D32 * k2[i] + D33 * k3[i] + D34 * k4[i] + D35 * k5[i];
    }
    ode->ms.rodas4.jac_valid = 0;
}

static void rodas_dense(const struct dose_ode *ode, double t, double *y)
{
    const double s = (t - ode->t_old) / ode->h_done, s1 = 1.0 - s;
    const double *c0 = ode->cont[0], *c1 = ode->cont[1], *c2 = ode->cont[2], *c3 = ode->cont[3];
    size_t i;
    for (i = 0; i < ode->n; i++)
        y[i] = c0[i] * s1 + s * (c1[i] + s1 * (c2[i] + s * c3[i]));
}

const ode_method_t ode_method_rodas4 = {
    "rodas4", rodas_reset, rodas_initial_step, rodas_attempt,
    rodas_control, rodas_accepted, rodas_dense
};

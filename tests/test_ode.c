/* The integrator: DOPRI5's step sequence against the reference code, accuracy on problems with
 * exact solutions, dense output, RK4, the stiffness test, caller memory, one-step mode. */
#include <stdio.h>
#include <string.h>

#include "ode_problems.h"
#include "test_util.h"

#include "dose.h"
#include "ode/ode_internal.h" /* the stiffness-test interval has no public setter */

#define PI 3.14159265358979323846

static dose_ode_t *make(size_t n, dose_rhs_fn f, void *user, double rtol, double atol)
{
    dose_ode_t *ode = dose_ode_new(n, f, user);
    assert_non_null(ode);
    assert_int_equal(dose_ode_set_tolerances(ode, rtol, atol), DOSE_OK);
    return ode;
}

/* Least-squares slope of y over x. */
static double slope(const double *x, const double *y, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* ---- Arenstorf orbit: Hairer's dr_dopri5 ------------------------------------------------- */

#define AREN_TEND 17.0652165601579625588917206249
static const double aren_y0[4] = {0.994, 0.0, 0.0, -2.00158510637908252240537862224};

static int arenstorf(double t, const double *y, double *f, void *user)
{
    const double amu = 0.012277471, amup = 1.0 - amu;
    double r1, r2;
    (void)t, (void)user;
    f[0] = y[2];
    f[1] = y[3];
    r1 = (y[0] + amu) * (y[0] + amu) + y[1] * y[1];
    r1 = r1 * sqrt(r1);
    r2 = (y[0] - amup) * (y[0] - amup) + y[1] * y[1];
    r2 = r2 * sqrt(r2);
    f[2] = y[0] + 2 * y[3] - amup * (y[0] + amu) / r1 - amu * (y[0] - amup) / r2;
    f[3] = y[1] - 2 * y[2] - amup * y[1] / r1 - amu * y[1] / r2;
    return 0;
}

/* The published output of dr_dopri5 (rtol = atol = 1e-7):
 *   X = XEND  Y = 0.9940021016E+00 0.8911185692E-05
 *   tol=0.10D-06  fcn= 1442 step= 240 accpt= 216 rejct= 22
 * dopri5 counts a rejection only after the first accepted step (IF (NACCPT.GE.1)); the two
 * rejections before it are in step = 240 = 216 + 24. Our nreject counts all 24. */
static void check_arenstorf_reference(dose_ode_t *ode)
{
    double y[4], t;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-7, 1e-7), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, aren_y0), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, AREN_TEND, &t, y), DOSE_OK);
    assert_true(t == AREN_TEND);
    dose_ode_stats_t s = stats_of(ode);
    assert_int_equal(s.nfev, 1442);
    assert_int_equal(s.nsteps, 240);
    assert_int_equal(s.naccept, 216);
    assert_int_equal(s.nreject, 24);
    assert_int_equal(s.stiff, 0);
    assert_close(y[0], 0.9940021016, 1e-10);
    assert_true(fabs(y[1] - 0.8911185692e-5) < 1e-12);
}

static void test_arenstorf_matches_dopri5(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(4, arenstorf, NULL);
    assert_non_null(ode);
    check_arenstorf_reference(ode);
    dose_ode_free(ode);
}

/* The orbit closes: at a tight tolerance the end point is the start point. */
static void test_arenstorf_closes(void **state)
{
    (void)state;
    dose_ode_t *ode = make(4, arenstorf, NULL, 1e-11, 1e-11);
    double y[4], t;
    assert_int_equal(dose_ode_init(ode, 0.0, aren_y0), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, AREN_TEND, &t, y), DOSE_OK);
    for (int i = 0; i < 4; i++)
        assert_true(fabs(y[i] - aren_y0[i]) < 1e-6);
    dose_ode_free(ode);
}

/* ---- DETEST A1-A4 on [0, 20] ------------------------------------------------------------- */

static int a1(double t, const double *y, double *f, void *u) { (void)t, (void)u; f[0] = -y[0]; return 0; }
static int a2(double t, const double *y, double *f, void *u) { (void)t, (void)u; f[0] = -0.5 * y[0] * y[0] * y[0]; return 0; }
static int a3(double t, const double *y, double *f, void *u) { (void)u; f[0] = y[0] * cos(t); return 0; }
static int a4(double t, const double *y, double *f, void *u) { (void)t, (void)u; f[0] = 0.25 * y[0] * (1.0 - y[0] / 20.0); return 0; }
static double a1_exact(double t) { return exp(-t); }
static double a2_exact(double t) { return 1.0 / sqrt(1.0 + t); }
static double a3_exact(double t) { return exp(sin(t)); }
static double a4_exact(double t) { return 20.0 / (1.0 + 19.0 * exp(-t / 4.0)); }

/* Returns the slope of log(error) against log(nfev). */
static double check_detest(dose_rhs_fn f, double (*exact)(double), const char *name)
{
    enum { NTOL = 6 };
    double ltol[NTOL], lerr[NTOL], lfev[NTOL];
    for (int k = 0; k < NTOL; k++) {
        double tol = pow(10.0, -6.0 - k), y = 1.0, t;
        dose_ode_t *ode = make(1, f, NULL, tol, tol);
        assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
        assert_int_equal(dose_ode_advance(ode, 20.0, &t, &y), DOSE_OK);
        double err = fabs(y - exact(20.0)) / fmax(1.0, fabs(exact(20.0)));
        ltol[k] = log10(tol);
        lerr[k] = log10(fmax(err, 1e-17));
        lfev[k] = log10((double)stats_of(ode).nfev);
        /* the global error is of the order of the tolerance */
        if (!(err < 30 * tol))
            fail_msg("%s tol %g: error %g", name, tol, err);
        dose_ode_free(ode);
    }
    /* Error per step ~ tol with h ~ tol^(1/5): the global error is proportional to tol
     * (slope 1), and falls as the 5th power of the work (slope -5 against nfev; a 4th-order
     * method would give -4). Measured: A1 -4.6, A2 -6.4, A3 -5.8, A4 -5.6. */
    double s_tol = slope(ltol, lerr, NTOL), s_work = slope(lfev, lerr, NTOL);
    if (!(s_tol > 0.75 && s_tol < 1.25) || !(s_work < -4.3 && s_work > -7.0))
        fail_msg("%s: slope %.3f against tol, %.3f against nfev", name, s_tol, s_work);
    return s_work;
}

static void test_detest_a1_a4_fifth_order(void **state)
{
    (void)state;
    double mean = (check_detest(a1, a1_exact, "A1") + check_detest(a2, a2_exact, "A2") +
                   check_detest(a3, a3_exact, "A3") + check_detest(a4, a4_exact, "A4")) / 4;
    if (!(mean < -4.8 && mean > -6.2))
        fail_msg("mean slope against nfev %.3f, expected about -5", mean);
}

/* ---- Kepler orbit, e = 0.5, and the harmonic oscillator ---------------------------------- */

#define KEPLER_E 0.5

static int kepler(double t, const double *y, double *f, void *u)
{
    double r2 = y[0] * y[0] + y[1] * y[1], r3 = r2 * sqrt(r2);
    (void)t, (void)u;
    f[0] = y[2];
    f[1] = y[3];
    f[2] = -y[0] / r3;
    f[3] = -y[1] / r3;
    return 0;
}

static void kepler_start(double *y)
{
    y[0] = 1.0 - KEPLER_E;
    y[1] = 0.0;
    y[2] = 0.0;
    y[3] = sqrt((1.0 + KEPLER_E) / (1.0 - KEPLER_E));
}

/* Exact state at time t: Kepler's equation E - e sin E = t (mean motion 1, from pericentre). */
static void kepler_exact(double t, double *y)
{
    const double e = KEPLER_E, b = sqrt(1.0 - e * e);
    double E = t;
    for (int i = 0; i < 50; i++)
        E -= (E - e * sin(E) - t) / (1.0 - e * cos(E));
    double d = 1.0 - e * cos(E);
    y[0] = cos(E) - e;
    y[1] = b * sin(E);
    y[2] = -sin(E) / d;
    y[3] = b * cos(E) / d;
}

static void test_kepler_orbit_exact_and_periodic(void **state)
{
    (void)state;
    dose_ode_t *ode = make(4, kepler, NULL, 1e-10, 1e-10);
    double y[4], ex[4], y0[4], t;
    kepler_start(y0);
    assert_int_equal(dose_ode_init(ode, 0.0, y0), DOSE_OK);
    /* against Kepler's equation at a few output times inside the first orbit */
    for (int k = 1; k <= 5; k++) {
        assert_int_equal(dose_ode_advance(ode, 1.1 * k, &t, y), DOSE_OK);
        kepler_exact(t, ex);
        for (int i = 0; i < 4; i++)
            if (!(fabs(y[i] - ex[i]) < 2e-8))
                fail_msg("t = %g: y[%d] = %.12g, exact %.12g", t, i, y[i], ex[i]);
    }
    /* three periods later it is back at the start */
    assert_int_equal(dose_ode_advance(ode, 6 * PI, &t, y), DOSE_OK);
    for (int i = 0; i < 4; i++)
        if (!(fabs(y[i] - y0[i]) < 1e-7))
            fail_msg("after 3 periods y[%d] = %.12g, start %.12g", i, y[i], y0[i]);
    dose_ode_free(ode);
}

static void test_oscillator_energy(void **state)
{
    (void)state;
    const double tols[2] = {1e-6, 1e-9};
    double drift[2];
    for (int k = 0; k < 2; k++) {
        dose_ode_t *ode = make(2, oscillator, NULL, tols[k], tols[k]);
        double y[2] = {1.0, 0.0}, t;
        assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
        assert_int_equal(dose_ode_advance(ode, 20 * PI, &t, y), DOSE_OK);
        drift[k] = fabs(0.5 * (y[0] * y[0] + y[1] * y[1]) - 0.5);

        assert_true(fabs(y[0] - 1.0) < 100 * tols[k]);
        dose_ode_free(ode);
    }
    /* the energy error over 10 periods is of the order of the tolerance (measured 1.9e-5 and
     * 1.9e-8) and shrinks in proportion to it */
    assert_true(drift[0] < 50 * tols[0] && drift[0] > 0.1 * tols[0]);
    assert_true(drift[1] < 50 * tols[1]);
    assert_true(drift[1] < drift[0] / 300);
}

/* ---- dense output ------------------------------------------------------------------------ */

/* One accepted step of size h from 0 on A3; the interpolant's error in the middle is a local
 * error: O(h^5) for DOPRI5's 4th-order interpolant, O(h^4) for RK4's cubic Hermite. */
static double dense_error(int method, double h, double theta)
{
    dose_ode_t *ode = make(1, a3, NULL, 1.0, 1.0);
    double y = 1.0, t, yd;
    assert_int_equal(dose_ode_set_method(ode, method), DOSE_OK);
    assert_int_equal(dose_ode_set_initial_step(ode, h), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, h, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).naccept, 1);
    assert_int_equal(dose_ode_dense(ode, theta * h, &yd), DOSE_OK);
    dose_ode_free(ode);
    return fabs(yd - a3_exact(theta * h));
}

static void test_dense_output_order(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        int method = m == 0 ? DOSE_METHOD_DOPRI5 : DOSE_METHOD_RK4;
        double e1 = dense_error(method, 0.4, 0.5), e2 = dense_error(method, 0.2, 0.5);
        double e3 = dense_error(method, 0.1, 0.5);
        double p1 = log2(e1 / e2), p2 = log2(e2 / e3);
        /* halving h divides the error by ~32 (DOPRI5) or ~16 (RK4) */
        double lo = m == 0 ? 4.4 : 3.6, hi = m == 0 ? 5.8 : 4.6;
        if (!(p1 > lo && p1 < hi && p2 > lo && p2 < hi))
            fail_msg("method %d: dense errors %g %g %g, orders %.2f %.2f", method, e1, e2, e3, p1, p2);
    }
}

/* Between the steps of a long run the interpolant is as accurate as the steps themselves. */
static void test_dense_output_between_steps(void **state)
{
    (void)state;
    dose_ode_t *ode = make(4, kepler, NULL, 1e-9, 1e-9);
    double y[4], ex[4], yd[4], t, worst = 0.0;
    kepler_start(y);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    int steps = 0;
    while (steps < 400 && dose_ode_step(ode, 2 * PI, &t, y) == DOSE_OK) {
        dose_ode_stats_t s = stats_of(ode);
        double h = s.h_last;
        for (int k = 1; k < 4; k++) {
            double tk = t - h + 0.25 * k * h;
            assert_int_equal(dose_ode_dense(ode, tk, yd), DOSE_OK);
            kepler_exact(tk, ex);
            for (int i = 0; i < 4; i++)
                worst = fmax(worst, fabs(yd[i] - ex[i]));
        }
        steps++;
        if (t == 2 * PI)
            break;
    }
    assert_true(t == 2 * PI);
    assert_true(worst < 1e-6);
    /* outside the last step: refused */
    assert_int_equal(dose_ode_dense(ode, t + 0.1, yd), DOSE_EINVAL);
    assert_int_equal(dose_ode_dense(ode, 0.0, yd), DOSE_EINVAL);
    dose_ode_free(ode);
}

/* ---- RK4 --------------------------------------------------------------------------------- */

static void test_rk4_fourth_order(void **state)
{
    (void)state;
    double err[3];
    for (int k = 0; k < 3; k++) {
        double h = 0.1 / (1 << k), y = 1.0, t;
        dose_ode_t *ode = dose_ode_new(1, a3, NULL);
        assert_int_equal(dose_ode_set_method(ode, DOSE_METHOD_RK4), DOSE_OK);
        assert_int_equal(dose_ode_set_initial_step(ode, h), DOSE_OK);
        assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
        assert_int_equal(dose_ode_advance(ode, 2.0, &t, &y), DOSE_OK);
        assert_true(t == 2.0);
        dose_ode_stats_t s = stats_of(ode);
        /* exactly 2/h steps, 4 evaluations each plus f at the start */
        assert_int_equal(s.naccept, 20 << k);
        assert_int_equal(s.nsteps, 20 << k);
        assert_int_equal(s.nfev, 1 + 4 * (20 << k));
        err[k] = fabs(y - a3_exact(2.0));
        dose_ode_free(ode);
    }
    double p1 = log2(err[0] / err[1]), p2 = log2(err[1] / err[2]);
    if (!(p1 > 3.8 && p1 < 4.3 && p2 > 3.8 && p2 < 4.3))
        fail_msg("RK4 errors %g %g %g, orders %.2f %.2f", err[0], err[1], err[2], p1, p2);
}

/* The default fixed step is (tout - t0)/100 for the first tout after init, capped by hmax. */
static void test_rk4_default_step(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(1, a1, NULL);
    double y = 1.0, t;
    assert_int_equal(dose_ode_set_method(ode, DOSE_METHOD_RK4), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).naccept, 100);
    assert_close(stats_of(ode).h_last, 0.03, 1e-12);
    /* the step stays: another 1.5 is 50 more steps */
    assert_int_equal(dose_ode_advance(ode, 4.5, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).naccept, 150);
    assert_close(y, exp(-4.5), 1e-6);
    /* capped by hmax after a restart */
    assert_int_equal(dose_ode_set_max_step_size(ode, 0.01), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_reset_stats(ode), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).naccept, 300);
    dose_ode_free(ode);
}

/* ---- stiffness test ---------------------------------------------------------------------- */

static int vdpol(double t, const double *y, double *f, void *u)
{
    const double eps = 0.003;
    (void)t, (void)u;
    f[0] = y[1];
    f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / eps;
    return 0;
}

/* Hairer's dopri5 tests every 1000 accepted steps (NSTIFF), which this short run does not
 * reach (about 500 steps): test every step, as in Hairer & Wanner II, section IV.2. */
static void test_stiffness_fires_on_van_der_pol(void **state)
{
    (void)state;
    dose_ode_t *ode = make(2, vdpol, NULL, 1e-5, 1e-5);
    double y[2] = {2.0, 0.0}, t;
    ode->stiff_interval = 1;
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    /* reported, never stopping: the run reaches its end */
    assert_int_equal(dose_ode_advance(ode, 2.0, &t, y), DOSE_OK);
    assert_true(t == 2.0);
    dose_ode_stats_t s = stats_of(ode);
    assert_int_equal(s.stiff, 1);
    assert_true(s.naccept < 1000);
    /* reset_stats clears the flag */
    assert_int_equal(dose_ode_reset_stats(ode), DOSE_OK);
    assert_int_equal(stats_of(ode).stiff, 0);
    assert_int_equal(stats_of(ode).nfev, 0);
    dose_ode_free(ode);
}

/* With the default interval the test fires once a longer run passes 1000 accepted steps in a
 * stability-limited stretch (measured: at step 1014, t = 4.81, of about 4100). */
static void test_stiffness_default_interval(void **state)
{
    (void)state;
    dose_ode_t *ode = make(2, vdpol, NULL, 1e-4, 1e-4);
    double y[2] = {2.0, 0.0}, t;
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    while (dose_ode_step(ode, 20.0, &t, y) == DOSE_OK && !stats_of(ode).stiff && t != 20.0)
        ;
    dose_ode_stats_t s = stats_of(ode);
    assert_int_equal(s.stiff, 1);
    assert_true(s.naccept >= 1014 && s.naccept < 1100); /* 15 positive tests from step 1000 */
    dose_ode_free(ode);
}

static void test_stiffness_silent_on_kepler(void **state)
{
    (void)state;
    dose_ode_t *ode = make(4, kepler, NULL, 1e-10, 1e-10);
    double y[4], t;
    kepler_start(y);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 40 * PI, &t, y), DOSE_OK);
    dose_ode_stats_t s = stats_of(ode);
    assert_true(s.naccept > 2000); /* the test ran at least twice */
    assert_int_equal(s.stiff, 0);
    dose_ode_free(ode);
}

/* ---- stepping to tout -------------------------------------------------------------------- */

struct tracker {
    double tmin, tmax;
};

static int tracked_decay(double t, const double *y, double *f, void *user)
{
    struct tracker *tr = user;
    tr->tmin = fmin(tr->tmin, t);
    tr->tmax = fmax(tr->tmax, t);
    f[0] = -y[0];
    return 0;
}

/* Steps end exactly at every tout and f is never evaluated beyond it, in both directions. */
static void test_never_beyond_tout(void **state)
{
    (void)state;
    struct tracker tr = {0.0, 0.0};
    dose_ode_t *ode = make(1, tracked_decay, &tr, 1e-8, 1e-10);
    double y = 1.0, t;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    for (int k = 1; k <= 30; k++) {
        double tout = 0.37 * k;
        assert_int_equal(dose_ode_advance(ode, tout, &t, &y), DOSE_OK);
        assert_true(t == tout);
        assert_true(tr.tmax <= tout);
    }
    assert_close(y, exp(-0.37 * 30), 1e-6);
    /* backward from a fresh start: the first tout sets the direction */
    tr.tmin = tr.tmax = 1.0;
    y = exp(-1.0);
    assert_int_equal(dose_ode_init(ode, 1.0, &y), DOSE_OK);
    for (int k = 1; k <= 10; k++) {
        double tout = 1.0 - 0.1 * k;
        assert_int_equal(dose_ode_advance(ode, tout, &t, &y), DOSE_OK);
        assert_true(t == tout);
        assert_true(tr.tmin >= tout);
    }
    assert_close(y, 1.0, 1e-7);
    dose_ode_free(ode);
}

static void test_max_step_size_respected(void **state)
{
    (void)state;
    dose_ode_t *ode = make(1, a1, NULL, 1e-3, 1e-3);
    double y = 1.0, t;
    assert_int_equal(dose_ode_set_max_step_size(ode, 0.05), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    while (dose_ode_step(ode, 2.0, &t, &y) == DOSE_OK) {
        assert_true(stats_of(ode).h_last <= 0.05);
        if (t == 2.0)
            break;
    }
    assert_true(t == 2.0);
    assert_true(stats_of(ode).naccept >= 40);
    dose_ode_free(ode);
}

/* dose_ode_step visits the points of one dose_ode_advance call. */
static void test_one_step_mode_same_sequence(void **state)
{
    (void)state;
    dose_ode_t *a = make(4, arenstorf, NULL, 1e-7, 1e-7), *b = make(4, arenstorf, NULL, 1e-7, 1e-7);
    double ya[4], yb[4], ta, tb;
    int nstep = 0;
    assert_int_equal(dose_ode_init(a, 0.0, aren_y0), DOSE_OK);
    assert_int_equal(dose_ode_init(b, 0.0, aren_y0), DOSE_OK);
    assert_int_equal(dose_ode_advance(a, AREN_TEND, &ta, ya), DOSE_OK);
    do {
        assert_int_equal(dose_ode_step(b, AREN_TEND, &tb, yb), DOSE_OK);
        nstep++;
    } while (tb != AREN_TEND);
    assert_int_equal(nstep, 216);
    assert_memory_equal(ya, yb, sizeof ya);
    dose_ode_stats_t sa = stats_of(a), sb = stats_of(b);
    assert_int_equal(sa.nfev, sb.nfev);
    assert_int_equal(sa.nsteps, sb.nsteps);
    /* at tout: a further call returns at once */
    assert_int_equal(dose_ode_step(b, AREN_TEND, &tb, yb), DOSE_OK);
    assert_int_equal(stats_of(b).nsteps, sb.nsteps);
    dose_ode_free(a);
    dose_ode_free(b);
}

/* A restart re-evaluates f at the new point (the FSAL stage of the old run is stale). */
static void test_init_restarts_cleanly(void **state)
{
    (void)state;
    dose_ode_t *ode = make(1, a1, NULL, 1e-9, 1e-12);
    double y = 1.0, t;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    uint64_t before = stats_of(ode).nfev;
    y = 5.0; /* a jump */
    assert_int_equal(dose_ode_init(ode, 1.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 2.0, &t, &y), DOSE_OK);
    assert_close(y, 5.0 * exp(-1.0), 1e-8);
    /* counters kept across init; the restart paid f at the start and HINIT's Euler step */
    dose_ode_stats_t s = stats_of(ode);
    assert_true(s.nfev > before);
    assert_int_equal((s.nfev - 4) % 6, 0); /* two starts: 2 + 2 evaluations, 6 per step */
    dose_ode_free(ode);
}

/* ---- memory ------------------------------------------------------------------------------ */

static void test_caller_memory(void **state)
{
    (void)state;
    static double block[8192];
    size_t need = dose_ode_size(4);
    assert_true(need > 0 && need <= sizeof block);
    /* it holds the stiff method's n x n matrices too */
    assert_true(dose_ode_size(100) >= 2 * 100 * 100 * sizeof(double));
    assert_int_equal(dose_ode_size(0), 0);
    assert_int_equal(dose_ode_size(SIZE_MAX / 2), 0);
    assert_null(dose_ode_init_in(block, need - 1, 4, arenstorf, NULL));
    assert_null(dose_ode_init_in((char *)block + 1, need, 4, arenstorf, NULL));
    assert_null(dose_ode_init_in(NULL, need, 4, arenstorf, NULL));
    assert_null(dose_ode_init_in(block, need, 4, NULL, NULL));
    dose_ode_t *ode = dose_ode_init_in(block, need, 4, arenstorf, NULL);
    assert_ptr_equal(ode, (void *)block);
    /* the same run, the same numbers as on the heap */
    check_arenstorf_reference(ode);
    dose_ode_free(ode); /* a no-op for caller memory */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arenstorf_matches_dopri5),
        cmocka_unit_test(test_arenstorf_closes),
        cmocka_unit_test(test_detest_a1_a4_fifth_order),
        cmocka_unit_test(test_kepler_orbit_exact_and_periodic),
        cmocka_unit_test(test_oscillator_energy),
        cmocka_unit_test(test_dense_output_order),
        cmocka_unit_test(test_dense_output_between_steps),
        cmocka_unit_test(test_rk4_fourth_order),
        cmocka_unit_test(test_rk4_default_step),
        cmocka_unit_test(test_stiffness_fires_on_van_der_pol),
        cmocka_unit_test(test_stiffness_default_interval),
        cmocka_unit_test(test_stiffness_silent_on_kepler),
        cmocka_unit_test(test_never_beyond_tout),
        cmocka_unit_test(test_max_step_size_respected),
        cmocka_unit_test(test_one_step_mode_same_sequence),
        cmocka_unit_test(test_init_restarts_cleanly),
        cmocka_unit_test(test_caller_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The stiff methods (DOSE_METHOD_RODAS4, DOSE_METHOD_RODAS5P), every test for each: published
 * reference solutions (Robertson, Van der Pol), order on Prothero-Robinson, events and dense
 * output through the method interface, the user Jacobian, the singular-matrix path, the
 * integral states left out of the linear algebra, and the counters. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "ode_problems.h"
#include "test_util.h"

#include "dose.h"
#include "ode/lu.h"
#include "ode/rosenbrock.h"

#define PI 3.14159265358979323846

/* The method under test: cmocka's state of each test. */
typedef struct stiff_method {
    int id;
    int order;    /* of the solution */
    double gamma; /* the diagonal of the method */
} stiff_method_t;

static stiff_method_t rodas4 = {DOSE_METHOD_RODAS4, 4, 0.25};
static stiff_method_t rodas5p = {DOSE_METHOD_RODAS5P, 5, 0.21193756319429014};

static const stiff_method_t *method_of(void **state) { return *state; }

static dose_ode_t *new_rodas(const stiff_method_t *method, size_t n, dose_rhs_fn f, void *u)
{
    dose_ode_t *ode = dose_ode_new(n, f, u);
    assert_non_null(ode);
    assert_int_equal(dose_ode_set_method(ode, method->id), DOSE_OK);
    return ode;
}

/* ---- Robertson (Hairer & Wanner II, IV.1; IVP test set "rober") ------------------------ */

static int robertson(double t, const double *y, double *f, void *u)
{
    (void)t, (void)u;
    f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    f[2] = 3e7 * y[1] * y[1];
    f[1] = -f[0] - f[2];
    return 0;
}

static int robertson_jac(double t, const double *y, const double *fy, double *j, void *u)
{
    (void)t, (void)fy, (void)u;
    j[0] = -0.04, j[1] = 1e4 * y[2], j[2] = 1e4 * y[1];
    j[6] = 0.0, j[7] = 6e7 * y[1], j[8] = 0.0;
    j[3] = -j[0] - j[6], j[4] = -j[1] - j[7], j[5] = -j[2] - j[8];
    return 0;
}

static void run_robertson(const stiff_method_t *method, dose_jac_fn jac, int autonomous, double tend,
                          double rtol, double *y, dose_ode_stats_t *st)
{
    dose_ode_t *ode = new_rodas(method, 3, robertson, NULL);
    const double atol[3] = {1e-6 * rtol, 1e-12 * rtol, 1e-6 * rtol};
    double t;
    y[0] = 1.0, y[1] = 0.0, y[2] = 0.0;
    assert_int_equal(dose_ode_set_tolerances_v(ode, rtol, atol), DOSE_OK);
    assert_int_equal(dose_ode_set_jacobian(ode, jac), DOSE_OK);
    assert_int_equal(dose_ode_set_autonomous(ode, autonomous), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, tend, &t, y), DOSE_OK);
    assert_true(t == tend);
    *st = stats_of(ode);
    dose_ode_free(ode);
}

static void test_robertson_reference(void **state)
{
    /* t = 40: Hairer & Wanner II, IV.1 (to the digits given by several independent solvers) */
    const double r40[3] = {0.7158270687194, 9.1855347645578e-6, 0.28416374574583};
    /* t = 1e11: the IVP test set (Mazzia & Magherini), problem ROBER */
    const double r11[3] = {0.2083340149701255e-7, 0.8333360770334713e-13, 0.9999999791665050};
    double y[3];
    dose_ode_stats_t st;

    run_robertson(method_of(state), NULL, 0, 40.0, 1e-9, y, &st);
    for (int i = 0; i < 3; i++)
        assert_close(y[i], r40[i], 1e-7);
    assert_true(st.naccept < 3000);
    assert_true(st.njac > 0 && st.ndecomp >= st.naccept);

    run_robertson(method_of(state), NULL, 0, 1e11, 1e-8, y, &st);
    assert_close(y[0], r11[0], 1e-5);
    assert_close(y[1], r11[1], 1e-5);
    assert_close(y[2], r11[2], 1e-12);
    assert_true(st.naccept < 2500); /* 11 decades in about 1500 steps */
}

/* The user Jacobian and forward differences give the same answer (and cost fewer f's). */
static void test_user_jacobian_matches_differences(void **state)
{
    double ya[3], yd[3];
    dose_ode_stats_t sa, sd;
    run_robertson(method_of(state), robertson_jac, 0, 40.0, 1e-8, ya, &sa);
    run_robertson(method_of(state), NULL, 0, 40.0, 1e-8, yd, &sd);
    for (int i = 0; i < 3; i++)
        assert_close(ya[i], yd[i], 1e-6);
    /* one Jacobian per accepted step (re-used after rejections), plus at most the failures */
    assert_true(sa.njac >= sa.naccept && sa.njac <= sa.nsteps - sa.nreject);
    assert_true(sd.njac >= sd.naccept && sd.njac <= sd.nsteps - sd.nreject);
    assert_true(sa.ndecomp == sa.nsteps && sd.ndecomp == sd.nsteps);
    /* differences cost n = 3 evaluations per Jacobian */
    assert_true(sd.nfev - 3 * sd.njac < sd.nfev);
    assert_true((double)sa.nfev / (double)sa.nsteps < (double)sd.nfev / (double)sd.nsteps - 2.5);
}

/* Declared autonomous, Robertson takes exactly the same steps without the t-difference: one
 * evaluation fewer per Jacobian. */
static void test_autonomous_skips_the_time_derivative(void **state)
{
    dose_ode_stats_t st[2];
    double y[2][3];
    for (int autonomous = 0; autonomous <= 1; autonomous++)
        run_robertson(method_of(state), robertson_jac, autonomous, 40.0, 1e-8, y[autonomous], &st[autonomous]);
    /* f has no t: the difference in t is exactly 0, so both runs are the same to the bit */
    for (int i = 0; i < 3; i++)
        assert_true(y[0][i] == y[1][i]);
    assert_int_equal(st[0].nsteps, st[1].nsteps);
    assert_int_equal(st[0].njac, st[1].njac);
    assert_int_equal(st[0].nfev - st[1].nfev, st[0].njac);
}

/* ---- Van der Pol, eps = 1e-6, Hairer's scaling ------------------------------------------ */

static int vdpol(double t, const double *y, double *f, void *u)
{
    (void)t, (void)u;
    f[0] = y[1];
    f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
    return 0;
}

static void run_vdpol(const stiff_method_t *method, double y1, double rtol, double *y,
                      dose_ode_stats_t *st)
{
    dose_ode_t *ode = new_rodas(method, 2, vdpol, NULL);
    double t;
    y[0] = 2.0, y[1] = y1;
    assert_int_equal(dose_ode_set_tolerances(ode, rtol, rtol), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 2.0, &t, y), DOSE_OK);
    assert_true(t == 2.0);
    *st = stats_of(ode);
    dose_ode_free(ode);
}

static void test_van_der_pol_reference(void **state)
{
    /* IVP test set VDPOL (mu = 1000, y0 = (2, 0), t = 2000) in Hairer's scaling */
    const double ref[2] = {1.706167732170469, -0.8928097010248125};
    double y[2];
    dose_ode_stats_t st;
    run_vdpol(method_of(state), 0.0, 1e-8, y, &st);
    assert_close(y[0], ref[0], 1e-7);
    assert_close(y[1], ref[1], 1e-7);
    assert_true(st.naccept < 7000);
    /* Hairer's start y0 = (2, -0.66) joins the same slow manifold within O(eps) */
    run_vdpol(method_of(state), -0.66, 1e-7, y, &st);
    assert_close(y[0], ref[0], 1e-4);
    assert_close(y[1], ref[1], 1e-4);
}

/* ---- Prothero-Robinson: y' = lambda (y - phi) + phi', phi = sin t ----------------------- */

static int prothero(double t, const double *y, double *f, void *u)
{
    const double lambda = *(const double *)u;
    f[0] = lambda * (y[0] - sin(t)) + cos(t);
    return 0;
}

/* Error at t = 1 with constant steps h (all accepted: a loose tolerance, hmax = h). */
static double pr_fixed_step(const stiff_method_t *method, double lambda, double h)
{
    dose_ode_t *ode = new_rodas(method, 1, prothero, &lambda);
    double y = 0.0, t;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e3, 1e3), DOSE_OK);
    assert_int_equal(dose_ode_set_initial_step(ode, h), DOSE_OK);
    assert_int_equal(dose_ode_set_max_step_size(ode, h), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).nreject, 0);
    dose_ode_free(ode);
    return fabs(y - sin(1.0));
}

static double pr_adaptive(const stiff_method_t *method, double lambda, double rtol, uint64_t *steps)
{
    dose_ode_t *ode = new_rodas(method, 1, prothero, &lambda);
    double y = 0.0, t;
    assert_int_equal(dose_ode_set_tolerances(ode, rtol, rtol), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    *steps = stats_of(ode).naccept;
    dose_ode_free(ode);
    return fabs(y - sin(1.0));
}

static void test_prothero_robinson_order(void **state)
{
    const stiff_method_t *method = method_of(state);
    const double order = method->order;
    /* nonstiff (lambda = -1): the classical order, error ratio 2^order on halving h */
    double e1 = pr_fixed_step(method, -1.0, 0.1), e2 = pr_fixed_step(method, -1.0, 0.05);
    double p = log2(e1 / e2);
    if (!(p > order - 0.3 && p < order + 0.5))
        fail_msg("observed order %.3f, expected %g (errors %.3g, %.3g)", p, order, e1, e2);
    /* very stiff (lambda = -1e6, h lambda = -1e5): L-stable and stiffly accurate, the error
     * stays of the size of the smooth solution's local error over lambda (no blow-up) */
    e1 = pr_fixed_step(method, -1e6, 0.1), e2 = pr_fixed_step(method, -1e6, 0.05);
    if (!(e1 < 1e-7 && e2 < 1e-7))
        fail_msg("stiff PR: errors %.3g, %.3g", e1, e2);
    /* tolerance proportionality, nonstiff: steps grow like rtol^(-1/order) with the error
     * estimate of order - 1 (1e5^(1/4) = 18, 1e5^(1/5) = 10) */
    uint64_t s1, s2;
    double a1 = pr_adaptive(method, -1.0, 1e-7, &s1), a2 = pr_adaptive(method, -1.0, 1e-12, &s2);
    assert_true(a1 < 1e-6 && a2 < 1e-11);
    double growth = (double)s2 / (double)s1, expected = pow(1e5, 1.0 / order);
    if (!(growth > 0.5 * expected && growth < 2.0 * expected))
        fail_msg("steps %llu -> %llu, expected a growth near %.3g", (unsigned long long)s1,
                 (unsigned long long)s2, expected);
    /* stiff (lambda = -1e4): the global error follows the tolerance. The embedded estimates
     * are pessimistic here (the order reduction of Rosenbrock methods on Prothero-Robinson,
     * see docs/stiff.md): the error stays well below rtol */
    a1 = pr_adaptive(method, -1e4, 1e-6, &s1), a2 = pr_adaptive(method, -1e4, 1e-9, &s2);
    if (!(a1 < 1e-5 && a2 < 1e-8 && a2 < 1e-2 * a1))
        fail_msg("stiff PR errors %.3g (rtol 1e-6), %.3g (rtol 1e-9)", a1, a2);
}

/* ---- events on the stiff method --------------------------------------------------------- */

static void test_bouncing_ball(void **state)
{
    check_bouncing_ball(method_of(state)->id, 0, 1e-10);
    check_bouncing_ball(method_of(state)->id, 1, 1e-10);
}

/* sin t from 0 (a root at t0: inactive until g leaves zero), each direction filter */
static void test_sin_roots_with_directions(void **state)
{
    for (int direction = -1; direction <= 1; direction++) {
        dose_ode_t *ode = new_rodas(method_of(state), 2, oscillator, NULL);
        double y[2] = {0.0, 1.0}, t;
        int which[1], found = 0, rc;
        assert_int_equal(dose_ode_set_tolerances(ode, 1e-10, 1e-10), DOSE_OK);
        assert_int_equal(dose_ode_set_roots(ode, 1, first_component, &direction), DOSE_OK);
        assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
        while ((rc = dose_ode_advance(ode, 10.5 * PI, &t, y)) == DOSE_ROOT) {
            double k = round(t / PI);
            int expected = ((long)k % 2 == 0) ? 1 : -1;
            assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
            assert_int_equal(which[0], expected);
            assert_true(direction == 0 || direction == expected);
            if (!(fabs(t - k * PI) < 1e-8))
                fail_msg("root at %.15g, expected %.15g", t, k * PI);
            assert_true(k != 0.0);
            found++;
        }
        assert_int_equal(rc, DOSE_OK);
        assert_true(t == 10.5 * PI);
        assert_int_equal(found, direction == 0 ? 10 : 5);
        dose_ode_free(ode);
    }
}

static int parabola(double t, const double *y, double *g, void *u)
{
    const double *ab = u;
    (void)t;
    g[0] = (y[0] - ab[0]) * (y[0] - ab[1]);
    return 0;
}

/* Two crossings 1e-6 apart inside one step of the stiff method (y = t is exact). */
static void test_double_crossing_inside_one_step(void **state)
{
    double ab[2] = {0.5, 0.5 + 1e-6};
    dose_ode_t *ode = new_rodas(method_of(state), 1, unit_speed, ab);
    double y = 0.0, t;
    int which[1];
    assert_int_equal(dose_ode_set_initial_step(ode, 1.0), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, parabola, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ROOT);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], -1);
    /* y = t is exact up to the round-off of the dense output's combinations of the stages
     * (coefficients up to 80 for Rodas5P: a few 1e-14) */
    assert_true(fabs(t - ab[0]) < 1e-13);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ROOT);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], 1);
    assert_true(fabs(t - ab[1]) < 1e-13);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    assert_true(t == 1.0);
    assert_int_equal(stats_of(ode).naccept, 1);
    dose_ode_free(ode);
}

/* Dense output: order 3 inside the steps, exact at their ends; switching a running integrator
 * from DOPRI5 to the stiff method goes on from the caller's point. */
static void test_dense_output_and_method_switch(void **state)
{
    dose_ode_t *ode = dose_ode_new(2, oscillator, NULL);
    double y[2] = {0.0, 1.0}, t, yd[2], maxerr = 0.0;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-8, 1e-8), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, y), DOSE_OK);
    assert_int_equal(dose_ode_set_method(ode, method_of(state)->id), DOSE_OK);
    while (t < 6.0) {
        double t0 = t;
        assert_int_equal(dose_ode_step(ode, 6.0, &t, y), DOSE_OK);
        for (int k = 1; k < 8; k++) {
            double ti = t0 + (t - t0) * k / 8.0;
            assert_int_equal(dose_ode_dense(ode, ti, yd), DOSE_OK);
            maxerr = fmax(maxerr, fmax(fabs(yd[0] - sin(ti)), fabs(yd[1] - cos(ti))));
        }
        assert_int_equal(dose_ode_dense(ode, t, yd), DOSE_OK);
        assert_true(yd[0] == y[0] && yd[1] == y[1]);
    }
    assert_true(t == 6.0);
    assert_true(fabs(y[0] - sin(6.0)) < 1e-6);
    if (!(maxerr < 1e-6))
        fail_msg("dense output error %.3g", maxerr);
    assert_true(stats_of(ode).njac > 0);
    dose_ode_free(ode);
}

/* ---- singular iteration matrix ---------------------------------------------------------- */

#define NSING 8
#define SING_H0 1e-3

typedef struct singular_case {
    int how_many;  /* diagonal entries that make E singular */
    double gamma;  /* the method's */
} singular_case_t;

static int decay(double t, const double *y, double *f, void *u)
{
    (void)t, (void)u;
    for (int i = 0; i < NSING; i++)
        f[i] = -y[i];
    return 0;
}

/* A (wrong) Jacobian diag(1 / (gamma h_k)), h_k = h0 / 4^k: I / (gamma h) - J is exactly
 * singular for the first step and for each of the driver's retries. */
static int singular_jac(double t, const double *y, const double *fy, double *j, void *u)
{
    (void)t, (void)y, (void)fy;
    const singular_case_t *c = u;
    memset(j, 0, NSING * NSING * sizeof *j);
    for (int k = 0; k < c->how_many; k++)
        j[k * NSING + k] = 1.0 / ((SING_H0 * pow(0.25, k)) * c->gamma);
    return 0;
}

static void test_singular_matrix(void **state)
{
    double y[NSING], t;
    for (int how_many = 1; how_many <= NSING; how_many += NSING - 1) {
        singular_case_t c = {how_many, method_of(state)->gamma};
        dose_ode_t *ode = new_rodas(method_of(state), NSING, decay, &c);
        for (int i = 0; i < NSING; i++)
            y[i] = 1.0;
        assert_int_equal(dose_ode_set_jacobian(ode, singular_jac), DOSE_OK);
        assert_int_equal(dose_ode_set_initial_step(ode, SING_H0), DOSE_OK);
        assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
        int rc = dose_ode_advance(ode, 1.0, &t, y);
        dose_ode_stats_t st = stats_of(ode);
        if (how_many == 1) {
            /* one singular matrix: a smaller step, then on (the Jacobian is wrong but the
             * method still converges with a few more steps) */
            assert_int_equal(rc, DOSE_OK);
            assert_true(t == 1.0);
            assert_true(st.nsteps > st.naccept + st.nreject);
        } else {
            assert_int_equal(rc, DOSE_ESINGULAR);
            assert_true(t == 0.0 && y[0] == 1.0);
            assert_int_equal(st.naccept, 0);
            assert_int_equal(st.njac, 1); /* re-used across the retries */
            assert_true(st.ndecomp >= 5);
        }
        dose_ode_free(ode);
    }
}

/* A Jacobian with a NaN or an infinity in it stops at the start with DOSE_ENONFINITE and
 * leaves the solution where it was; mended, the same integrator goes on from there (the bad
 * Jacobian is not kept). The bad entry sits in row 7, column 6 of the true Jacobian -I: next to
 * the diagonal; alone in its column (the column is left in the factored part only by it); or
 * in the row of a state whose own column is zero (so in the part left out of the LU). */
typedef struct poisoned_case {
    double poison; /* 0: the true Jacobian */
    int placement; /* 0, 1, 2 as above */
} poisoned_case_t;

static int poisoned_jac(double t, const double *y, const double *fy, double *j, void *u)
{
    (void)t, (void)y, (void)fy;
    const poisoned_case_t *c = u;
    memset(j, 0, NSING * NSING * sizeof *j);
    for (int k = 0; k < NSING; k++)
        j[k * NSING + k] = -1.0;
    if (c->poison != 0.0) {
        j[7 * NSING + 6] = c->poison;
        if (c->placement == 1)
            j[6 * NSING + 6] = 0.0;
        if (c->placement == 2)
            j[7 * NSING + 7] = 0.0;
    }
    return 0;
}

static void run_poisoned(const stiff_method_t *method, poisoned_case_t c, double *y, dose_ode_stats_t *st)
{
    double t;
    dose_ode_t *ode = new_rodas(method, NSING, decay, &c);
    for (int i = 0; i < NSING; i++)
        y[i] = 1.0;
    assert_int_equal(dose_ode_set_jacobian(ode, poisoned_jac), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    if (c.poison != 0.0) {
        assert_int_equal(dose_ode_advance(ode, 1.0, &t, y), DOSE_ENONFINITE);
        assert_true(t == 0.0 && y[0] == 1.0 && y[NSING - 1] == 1.0);
        *st = stats_of(ode);
        assert_int_equal(st->njac, 1);
        assert_int_equal(st->naccept, 0);
        c.poison = 0.0;
    }
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, y), DOSE_OK);
    assert_true(t == 1.0);
    *st = stats_of(ode);
    dose_ode_free(ode);
}

static void test_non_finite_jacobian(void **state)
{
    const double poisons[2] = {(double)NAN, -(double)INFINITY};
    double y_fresh[NSING];
    dose_ode_stats_t fresh;
    run_poisoned(method_of(state), (poisoned_case_t){0.0, 0}, y_fresh, &fresh);
    assert_close(y_fresh[0], exp(-1.0), 1e-5);
    for (int k = 0; k < 2; k++)
        for (int placement = 0; placement < 3; placement++) {
            double y[NSING];
            dose_ode_stats_t st;
            run_poisoned(method_of(state), (poisoned_case_t){poisons[k], placement}, y, &st);
            /* exactly the run that never saw the bad Jacobian, one Jacobian more */
            assert_true(memcmp(y, y_fresh, sizeof y) == 0);
            assert_int_equal(st.naccept, fresh.naccept);
            assert_int_equal(st.njac, fresh.njac + 1);
        }
}

/* ---- the tableaus ------------------------------------------------------------------------ */

/* The stages from `chained` on are computed as the previous stage value plus its increment, not
 * from their rows of a: those rows must say the same (stiff accuracy), and d_1 = gamma. The
 * shapes are those the step's kernels are instantiated for. */
static void test_tableaus_are_consistent(void **state)
{
    const rosenbrock_tableau_t *tab = method_of(state)->id == DOSE_METHOD_RODAS4 ? &dose_rosenbrock_rodas4
                                                                               : &dose_rosenbrock_rodas5p;
    assert_int_equal(tab->order, method_of(state)->order);
    assert_true(tab->gamma == method_of(state)->gamma && tab->d[0] == tab->gamma);
    assert_true(tab->chained > 1 && tab->chained < tab->stages);
    /* rosenbrock.c instantiates its stage loop and dense coefficients for these shapes only */
    assert_true((tab->stages == 6 && tab->ndense == 2) || (tab->stages == ROS_MAX_STAGES && tab->ndense == ROS_MAX_DENSE));
    for (int i = tab->chained; i < tab->stages; i++) {
        for (int j = 0; j < i - 1; j++)
            assert_true(tab->a[i][j] == tab->a[i - 1][j]);
        assert_true(tab->a[i][i - 1] == 1.0);
        assert_true(tab->alpha[i] == 1.0 && tab->d[i] == 0.0);
    }
}

/* ---- integral states: left out of the linear algebra, same solution ---------------------- */

/* y0' = lambda (y0 - sin t) + cos t (y0 = sin t), y1' = y0 (y1 = 1 - cos t): y1 is an integral
 * state (a zero column of J). With coupling != 0, y1' also gets coupling * y1, which puts y1 back
 * into the factored system without changing the numbers (coupling = 1e-300). */
typedef struct quadrature_case {
    double lambda, coupling;
} quadrature_case_t;

static int with_quadrature(double t, const double *y, double *f, void *u)
{
    const quadrature_case_t *c = u;
    f[0] = c->lambda * (y[0] - sin(t)) + cos(t);
    f[1] = y[0] + c->coupling * y[1];
    return 0;
}

static void run_quadrature(const stiff_method_t *method, double coupling, double *y, dose_ode_stats_t *st)
{
    quadrature_case_t c = {-1e5, coupling};
    dose_ode_t *ode = new_rodas(method, 2, with_quadrature, &c);
    double t;
    y[0] = 0.0, y[1] = 0.0;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-8, 1e-10), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, y), DOSE_OK);
    *st = stats_of(ode);
    dose_ode_free(ode);
}

static void test_integral_states(void **state)
{
    double yq[2], yf[2];
    dose_ode_stats_t sq, sf;
    run_quadrature(method_of(state), 0.0, yq, &sq);
    run_quadrature(method_of(state), 1e-300, yf, &sf);
    assert_close(yq[0], sin(3.0), 1e-7);
    assert_close(yq[1], 1.0 - cos(3.0), 1e-7);
    /* the partitioned and the full factorization: the same steps, the same answer to round-off */
    assert_int_equal(sq.nsteps, sf.nsteps);
    assert_close(yq[0], yf[0], 1e-12);
    assert_close(yq[1], yf[1], 1e-12);
}

/* 35 copies of that system side by side, 70 states interleaved: the copies must take exactly
 * the steps of the single system (the error norm of identical components is the same), which
 * they would not if a stiff state were taken for an integral one or the other way round. */
#define NCOPIES 35

static int quadrature_copies(double t, const double *y, double *f, void *u)
{
    for (int k = 0; k < NCOPIES; k++)
        with_quadrature(t, y + 2 * k, f + 2 * k, u);
    return 0;
}

static void test_integral_states_of_a_larger_system(void **state)
{
    double y1[2], y[2 * NCOPIES], t;
    dose_ode_stats_t s1;
    run_quadrature(method_of(state), 0.0, y1, &s1);
    quadrature_case_t c = {-1e5, 0.0};
    dose_ode_t *ode = new_rodas(method_of(state), 2 * NCOPIES, quadrature_copies, &c);
    memset(y, 0, sizeof y);
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-8, 1e-10), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, y), DOSE_OK);
    dose_ode_stats_t st = stats_of(ode);
    assert_int_equal(st.nsteps, s1.nsteps);
    /* the error norm sums 70 terms instead of 2: the step sizes agree to round-off, and over
     * the run the solutions to about 1e-12 */
    for (int k = 0; k < NCOPIES; k++) {
        assert_close(y[2 * k], y1[0], 1e-10);
        assert_close(y[2 * k + 1], y1[1], 1e-10);
    }
    dose_ode_free(ode);
}

/* ---- no allocation: the stiff method in caller memory ------------------------------------ */

static void test_in_caller_memory(void **state)
{
    static double block[4096];
    size_t need = dose_ode_size(3);
    assert_true(need <= sizeof block);
    dose_ode_t *ode = dose_ode_init_in(block, sizeof block, 3, robertson, NULL);
    assert_non_null(ode);
    assert_int_equal(dose_ode_set_method(ode, method_of(state)->id), DOSE_OK);
    double y[3] = {1.0, 0.0, 0.0}, t;
    const double atol[3] = {1e-12, 1e-18, 1e-12};
    assert_int_equal(dose_ode_set_tolerances_v(ode, 1e-6, atol), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 40.0, &t, y), DOSE_OK);
    assert_close(y[0], 0.7158270687194, 1e-5);
}

/* ---- the small dense LU (both methods' linear algebra) ---------------------------------- */

/* A x = b for a matrix that needs row exchanges (zeros on its diagonal, entries of 1e-3 to
 * 1e5), through dose_lu_factor and dose_lu_substitute: the residual at round-off, the factors
 * reproducing P A = L D U; a singular matrix reported at the column that fails. */
#define NLU 6

static void test_lu_solves_with_pivoting(void **state)
{
    (void)state;
    double a[NLU * NLU], lu[NLU * NLU], x[NLU], b[NLU];
    int rows[NLU];
    for (int i = 0; i < NLU; i++)
        for (int j = 0; j < NLU; j++)
            a[i * NLU + j] = i == j ? 0.0 : pow(10.0, (double)((i * 7 + j * 3) % 9) - 3.0) * ((i + j) % 3 - 1.0);
    a[0 * NLU + 5] = 2.0e5; /* the first pivot is in the last row */
    a[5 * NLU + 0] = -3.0e5;
    for (int i = 0; i < NLU; i++)
        b[i] = 1.0 + i;
    memcpy(lu, a, sizeof lu);
    assert_int_equal(dose_lu_factor(NLU, lu, rows), 0);
    assert_int_equal(rows[0], 5);
    for (int i = 0; i < NLU; i++)
        x[i] = b[rows[i]];
    dose_lu_substitute(NLU, lu, x);
    double norm_a = 0.0;
    for (int i = 0; i < NLU * NLU; i++)
        norm_a = fmax(norm_a, fabs(a[i]));
    /* componentwise: each residual within a few ulps of the sizes of its row's terms */
    for (int i = 0; i < NLU; i++) {
        double r = -b[i], size = fabs(b[i]);
        for (int j = 0; j < NLU; j++) {
            r += a[i * NLU + j] * x[j];
            size += fabs(a[i * NLU + j] * x[j]);
        }
        assert_true(fabs(r) <= 8.0 * NLU * DBL_EPSILON * size);
    }
    /* (L D U)_ij = sum_k L_ik d_k U_kj reproduces row rows[i] of A */
    for (int i = 0; i < NLU; i++)
        for (int j = 0; j < NLU; j++) {
            double sum = 0.0;
            for (int k = 0; k <= (i < j ? i : j); k++) {
                double l = k == i ? 1.0 : lu[i * NLU + k], u = k == j ? 1.0 : lu[k * NLU + j];
                sum += l * u / lu[k * NLU + k];
            }
            assert_true(fabs(sum - a[rows[i] * NLU + j]) <= 64.0 * DBL_EPSILON * norm_a);
        }
    /* two equal rows: singular at the last column */
    memcpy(lu, a, sizeof lu);
    memcpy(lu + 4 * NLU, lu + 2 * NLU, NLU * sizeof *lu);
    assert_int_equal(dose_lu_factor(NLU, lu, rows), NLU);
}

#define FOR_BOTH(test) \
    cmocka_unit_test_prestate(test, &rodas4), cmocka_unit_test_prestate(test, &rodas5p)

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lu_solves_with_pivoting),
        FOR_BOTH(test_robertson_reference),
        FOR_BOTH(test_user_jacobian_matches_differences),
        FOR_BOTH(test_autonomous_skips_the_time_derivative),
        FOR_BOTH(test_van_der_pol_reference),
        FOR_BOTH(test_prothero_robinson_order),
        FOR_BOTH(test_bouncing_ball),
        FOR_BOTH(test_sin_roots_with_directions),
        FOR_BOTH(test_double_crossing_inside_one_step),
        FOR_BOTH(test_dense_output_and_method_switch),
        FOR_BOTH(test_singular_matrix),
        FOR_BOTH(test_non_finite_jacobian),
        FOR_BOTH(test_tableaus_are_consistent),
        FOR_BOTH(test_integral_states),
        FOR_BOTH(test_integral_states_of_a_larger_system),
        FOR_BOTH(test_in_caller_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

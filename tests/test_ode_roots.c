/* Root finding on the dense output: impact times, direction filters, two crossings inside one
 * step, roots at the start and restart point, simultaneous roots, going on after a root. */
#include <float.h>
#include <string.h>

#include "ode_problems.h"
#include "test_util.h"

#include "dose.h"

#define PI 3.14159265358979323846

/* ---- bouncing ball ----------------------------------------------------------------------- */

static void test_bouncing_ball_impact_times(void **state)
{
    (void)state;
    check_bouncing_ball(DOSE_METHOD_DOPRI5, 0, 1e-12);
    check_bouncing_ball(DOSE_METHOD_DOPRI5, 1, 1e-12);
}

/* ---- sin t: roots at k pi, direction filters --------------------------------------------- */

/* y = (sin t, cos t) from t0 = 0, where g = sin t is exactly 0: not a root there. */
static void sin_roots(int direction, double t0, double tend)
{
    dose_ode_t *ode = dose_ode_new(2, oscillator, NULL);
    double y[2] = {sin(t0), cos(t0)}, t;
    int which[1], found = 0;
    const int dir = tend > t0 ? 1 : -1;
    if (t0 == 0.0)
        y[0] = 0.0;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-11, 1e-11), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, first_component, &direction), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, t0, y), DOSE_OK);
    int rc;
    while ((rc = dose_ode_advance(ode, tend, &t, y)) == DOSE_ROOT) {
        double k = round(t / PI);
        /* along the integration direction, sin rises through k pi when cos(k pi) * dir > 0 */
        int expected = (((long)k % 2 == 0) ? 1 : -1) * dir;
        assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
        assert_int_equal(which[0], expected);
        assert_true(direction == 0 || direction == expected);
        if (!(fabs(t - k * PI) < 1e-9))
            fail_msg("root at %.15g, expected %.15g", t, k * PI);
        assert_true(k != 0.0);
        found++;
    }
    assert_int_equal(rc, DOSE_OK);
    assert_true(t == tend);
    /* 0 < t <= 10.5 pi holds 10 roots; a filter keeps every other one */
    int total = (int)floor(fabs(tend - t0) / PI + (t0 == 0.0 ? 0.0 : 0.5));
    if (direction == 0)
        assert_int_equal(found, total);
    else
        assert_true(found == total / 2 || found == (total + 1) / 2);
    assert_int_equal(stats_of(ode).nroots, found);
    dose_ode_free(ode);
}

static void test_sin_roots_each_direction(void **state)
{
    (void)state;
    sin_roots(0, 0.0, 10.5 * PI);
    sin_roots(1, 0.0, 10.5 * PI);
    sin_roots(-1, 0.0, 10.5 * PI);
}

/* Backward: "rising" is along the integration direction (as CVODE's rootdir). */
static void test_sin_roots_backward(void **state)
{
    (void)state;
    sin_roots(0, 10.0, 0.5);
    sin_roots(1, 10.0, 0.5);
}

/* ---- two crossings inside one step ------------------------------------------------------- */

struct pair {
    double a, b;
};

static int parabola(double t, const double *y, double *g, void *u)
{
    const struct pair *p = u;
    (void)t;
    g[0] = (y[0] - p->a) * (y[0] - p->b);
    return 0;
}

/* y = t in a single step [0, 1]; g = (t - a)(t - b) with b - a = 1e-6 is positive at every
 * sample: only the search for a minimum of |g| between samples finds the two roots. */
static void double_crossing(unsigned samples, double a, double b, int expect_roots)
{
    struct pair p = {a, b};
    dose_ode_t *ode = dose_ode_new(1, unit_speed, &p);
    if (a > b) { /* the same function; the roots come in time order */
        double swap = a;
        a = b, b = swap;
    }
    double y = 0.0, t;
    int which[1];
    assert_int_equal(dose_ode_set_initial_step(ode, 1.0), DOSE_OK);
    assert_int_equal(dose_ode_set_root_samples(ode, samples), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, parabola, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    if (expect_roots) {
        assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ROOT);
        assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
        assert_int_equal(which[0], -1);
        if (!(fabs(t - a) < 1e-14))
            fail_msg("first root at %.17g, expected %.17g", t, a);
        assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ROOT);
        assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
        assert_int_equal(which[0], 1);
        if (!(fabs(t - b) < 1e-14))
            fail_msg("second root at %.17g, expected %.17g", t, b);
    }
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    assert_true(t == 1.0);
    assert_int_equal(stats_of(ode).naccept, 1); /* all inside one step */
    dose_ode_free(ode);
}

static void test_double_crossing_inside_one_step(void **state)
{
    (void)state;
    double_crossing(4, 0.5, 0.5 + 1e-6, 1);
    double_crossing(4, 0.3, 0.3 + 1e-6, 1);    /* next to a sample */
    double_crossing(0, 0.5, 0.5 + 1e-6, 1);    /* only the step's ends are sampled */
    double_crossing(7, 0.123, 0.123 + 1e-7, 1);
    double_crossing(4, 0.5 + 1e-6, 0.5, 1);    /* same function */
}

struct dip {
    double c, depth;
};

static int near_miss(double t, const double *y, double *g, void *u)
{
    const struct dip *d = u;
    (void)t;
    g[0] = (y[0] - d->c) * (y[0] - d->c) + d->depth;
    return 0;
}

/* A dip that stays above zero is not a root. */
static void test_dip_without_crossing_not_reported(void **state)
{
    (void)state;
    struct dip d = {0.5, 1e-14};
    dose_ode_t *ode = dose_ode_new(1, unit_speed, &d);
    double y = 0.0, t;
    assert_int_equal(dose_ode_set_initial_step(ode, 1.0), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, near_miss, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).nroots, 0);
    dose_ode_free(ode);
}

struct counted_dip {
    struct dip dip;
    int calls;
};

static int counted_near_miss(double t, const double *y, double *g, void *u)
{
    struct counted_dip *d = u;
    d->calls++;
    return near_miss(t, y, g, &d->dip);
}

/* A dip far from zero (a pressure trough megapascals from a valve's threshold) ends the search
 * for a sign change at its first point: the parabola through it and the piece's ends shows a
 * bottom above half the lowest value. The dip of depth 1e-14 above goes on minimizing. */
static void test_shallow_dip_costs_one_evaluation(void **state)
{
    (void)state;
    struct counted_dip d = {{0.5, 0.1}, 0};
    dose_ode_t *ode = dose_ode_new(1, unit_speed, &d);
    double y = 0.0, t;
    assert_int_equal(dose_ode_set_initial_step(ode, 1.0), DOSE_OK);
    assert_int_equal(dose_ode_set_root_samples(ode, 0), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, counted_near_miss, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).naccept, 1);
    assert_int_equal(stats_of(ode).nroots, 0);
    /* the start, the step's end, a one-sided difference at each end, one point inside */
    assert_int_equal(d.calls, 5);
    dose_ode_free(ode);

    struct counted_dip deep = {{0.5, 1e-14}, 0};
    ode = dose_ode_new(1, unit_speed, &deep);
    assert_int_equal(dose_ode_set_initial_step(ode, 1.0), DOSE_OK);
    assert_int_equal(dose_ode_set_root_samples(ode, 0), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, counted_near_miss, NULL), DOSE_OK);
    y = 0.0;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    assert_true(deep.calls > d.calls + 2); /* the minimization goes on past its first point */
    dose_ode_free(ode);
}

static int sin_near_top(double t, const double *y, double *g, void *u)
{
    (void)t, (void)u;
    g[0] = y[0] - (1.0 - 1e-10);
    return 0;
}

/* sin t touches 1 - 1e-10 twice, 2.8e-5 apart, inside one of the steps of an ordinary run. */
static void test_near_tangent_crossings_in_a_run(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(2, oscillator, NULL);
    double y[2] = {0.0, 1.0}, t;
    int which[1];
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-13, 1e-13), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, sin_near_top, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    const double t1 = asin(1.0 - 1e-10), t2 = PI - t1;
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, y), DOSE_ROOT);
    if (!(stats_of(ode).h_last > 100 * (t2 - t1))) /* far below the step */
        fail_msg("step %g, crossings %g apart", stats_of(ode).h_last, t2 - t1);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], 1);
    assert_true(fabs(t - t1) < 1e-6);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, y), DOSE_ROOT);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], -1);
    if (!(fabs(t - t2) < 1e-6))
        fail_msg("second root at %.15g, expected %.15g (first %.15g)", t, t2, t1);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, y), DOSE_OK);
    dose_ode_free(ode);
}

/* ---- roots at the start, at tout, simultaneous, precision -------------------------------- */

static int time_minus_half(double t, const double *y, double *g, void *u)
{
    (void)y, (void)u;
    g[0] = t;        /* zero at t0 = 0 */
    g[1] = t - 0.5;  /* zero exactly at a tout */
    return 0;
}

static void test_root_at_t0_and_at_tout(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(1, unit_speed, NULL);
    double y = 0.0, t;
    int which[2];
    assert_int_equal(dose_ode_set_roots(ode, 2, time_minus_half, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    /* g0 = 0 at t0: inactive, then positive: never a root */
    assert_int_equal(dose_ode_advance(ode, 0.25, &t, &y), DOSE_OK);
    /* a root exactly at tout is reported as a root, at tout */
    assert_int_equal(dose_ode_advance(ode, 0.5, &t, &y), DOSE_ROOT);
    assert_true(t == 0.5);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], 0);
    assert_int_equal(which[1], 1);
    /* then tout is reached at once, and g1 = 0 there does not fire again */
    assert_int_equal(dose_ode_advance(ode, 0.5, &t, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 2.0, &t, &y), DOSE_OK);
    assert_true(t == 2.0);
    /* a restart where g0 = t is zero again */
    y = 0.0;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 0.4, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).nroots, 1);
    dose_ode_free(ode);
}

static int several(double t, const double *y, double *g, void *u)
{
    (void)u;
    g[0] = t - 1.0;
    g[1] = y[0] - 1.0;
    g[2] = 1.0 - y[0];
    g[3] = y[0] - 2.0;
    g[4] = y[0] - 1.0; /* watched falling only: it rises */
    return 0;
}

static void test_simultaneous_roots(void **state)
{
    (void)state;
    const int dirs[5] = {0, 1, 0, 0, -1};
    dose_ode_t *ode = dose_ode_new(1, unit_speed, NULL);
    double y = 0.0, t;
    int which[5];
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-8, 1e-8), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 5, several, dirs), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, &y), DOSE_ROOT);
    assert_true(fabs(t - 1.0) < 1e-14);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], 1);
    assert_int_equal(which[1], 1);
    assert_int_equal(which[2], -1);
    assert_int_equal(which[3], 0);
    assert_int_equal(which[4], 0);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, &y), DOSE_ROOT);
    assert_true(fabs(t - 2.0) < 1e-14);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], 0);
    assert_int_equal(which[1], 0);
    assert_int_equal(which[2], 0);
    assert_int_equal(which[3], 1);
    assert_int_equal(dose_ode_advance(ode, 3.0, &t, &y), DOSE_OK);
    assert_int_equal(stats_of(ode).nroots, 2);
    dose_ode_free(ode);
}

static int linear_root(double t, const double *y, double *g, void *u)
{
    (void)t, (void)u;
    g[0] = y[0] - 0.3;
    return 0;
}

/* Located to a few ulps, on the side where the crossing has happened. */
static void test_root_precision(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(1, unit_speed, NULL);
    double y = 0.0, t, yd;
    assert_int_equal(dose_ode_set_initial_step(ode, 1.0), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, linear_root, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ROOT);
    assert_true(fabs(t - 0.3) <= 8 * DBL_EPSILON);
    assert_true(y >= 0.3);
    assert_int_equal(dose_ode_dense(ode, t - 8 * DBL_EPSILON, &yd), DOSE_OK);
    assert_true(yd < 0.3);
    dose_ode_free(ode);
}

/* After a root, a tout inside the rest of the step is answered from the interpolant, and
 * dose_ode_step finishes that step before taking another. */
static void test_going_on_after_a_root(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(2, oscillator, NULL);
    double y[2] = {0.0, 1.0}, t;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-10, 1e-10), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, first_component, NULL), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 10.0, &t, y), DOSE_ROOT);
    assert_true(fabs(t - PI) < 1e-8);
    dose_ode_stats_t s = stats_of(ode);
    double step_end = t, tin;
    /* the last step ends after the root; find a tout inside it via dose_ode_dense's range */
    double probe[2];
    tin = t + 0.25 * s.h_last;
    while (dose_ode_dense(ode, tin, probe) != DOSE_OK)
        tin = t + 0.5 * (tin - t);
    assert_int_equal(dose_ode_advance(ode, tin, &t, y), DOSE_OK);
    assert_true(t == tin);
    assert_true(fabs(y[0] - sin(tin)) < 1e-8);
    assert_int_equal(stats_of(ode).nsteps, s.nsteps); /* no new step */
    assert_int_equal(dose_ode_step(ode, 10.0, &t, y), DOSE_OK);
    assert_true(t > step_end);
    assert_int_equal(stats_of(ode).nsteps, s.nsteps); /* finished the step that was taken */
    assert_int_equal(dose_ode_advance(ode, 10.0, &t, y), DOSE_ROOT);
    assert_true(fabs(t - 2 * PI) < 1e-8);
    /* tout behind the caller's point (the root) is refused, even inside the step */
    assert_int_equal(dose_ode_advance(ode, t - 1e-3, &t, y), DOSE_EINVAL);
    /* removing the root functions: straight to tout */
    assert_int_equal(dose_ode_set_roots(ode, 0, NULL, NULL), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 10.0, &t, y), DOSE_OK);
    assert_true(t == 10.0);
    assert_true(fabs(y[0] - sin(10.0)) < 1e-8);
    dose_ode_free(ode);
}

/* ---- a second crossing soon after a restart at a root ------------------------------------ */

/* y' = speed, g = sign (y - a)(y - b): roots at y = a and y = b = a + 2^-13, both exact doubles,
 * so a restart exactly at either makes g exactly 0 there. */
struct restart_pair {
    double speed, sign, a, b;
};

static int pair_speed(double t, const double *y, double *f, void *u)
{
    const struct restart_pair *p = u;
    (void)t, (void)y;
    f[0] = p->speed;
    return 0;
}

static int pair_roots(double t, const double *y, double *g, void *u)
{
    const struct restart_pair *p = u;
    (void)t;
    g[0] = p->sign * (y[0] - p->a) * (y[0] - p->b);
    return 0;
}

/* Restart at the first root (g exactly 0 there) and expect the second, one 8000th of the time
 * unit later, well inside the first step: forward from a to b, or backward from b to a.
 * direction filters the roots watched (0: both). */
static void second_root_after_restart(int method, double speed, double sign, int backward,
                                      int direction)
{
    struct restart_pair p = {speed, sign, 1.0, 1.0 + 0x1p-13};
    dose_ode_t *ode = dose_ode_new(1, pair_speed, &p);
    const double t0 = (backward ? p.b : p.a) / speed, t1 = (backward ? p.a : p.b) / speed;
    const double tout = backward ? 0.5 / speed : 2.0 / speed;
    /* between the roots g has the sign -sign; past the second root along the run, +sign */
    const int expected = sign > 0 ? 1 : -1;
    double y = backward ? p.b : p.a, t;
    int which[1], rc;
    assert_int_equal(dose_ode_set_method(ode, method), DOSE_OK);
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-10, 1e-12), DOSE_OK);
    /* HINIT's choice for speed 1 (0.004), in the problem's time unit */
    assert_int_equal(dose_ode_set_initial_step(ode, 0.004 / speed), DOSE_OK);
    assert_int_equal(dose_ode_set_roots(ode, 1, pair_roots, &direction), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, t0, &y), DOSE_OK);
    rc = dose_ode_advance(ode, tout, &t, &y);
    if (direction != 0 && direction != expected) {
        assert_int_equal(rc, DOSE_OK); /* the only crossing is in the direction not watched */
        assert_int_equal(stats_of(ode).nroots, 0);
        dose_ode_free(ode);
        return;
    }
    if (rc != DOSE_ROOT)
        fail_msg("method %d, speed %g, sign %g, %s: no root after the restart at t = %.17g (rc %d, "
                 "first step %g)", method, speed, sign, backward ? "backward" : "forward", t0, rc,
                 stats_of(ode).h_last);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(which[0], expected);
    if (!(fabs(t - t1) <= 1e-9 * fabs(t1)))
        fail_msg("method %d: second root at %.17g, expected %.17g", method, t, t1);
    if (stats_of(ode).naccept != 1)
        fail_msg("method %d: the second root is not inside the first step (%g)", method,
                 stats_of(ode).h_last);
    assert_int_equal(dose_ode_advance(ode, tout, &t, &y), DOSE_OK);
    assert_true(t == tout);
    assert_int_equal(stats_of(ode).nroots, 1);
    dose_ode_free(ode);
}

static void test_second_root_soon_after_a_restart(void **state)
{
    const int methods[] = {DOSE_METHOD_DOPRI5, DOSE_METHOD_RK4, DOSE_METHOD_RODAS4,
                           DOSE_METHOD_RODAS5P};
    (void)state;
    for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++) {
        for (int backward = 0; backward <= 1; backward++) {
            second_root_after_restart(methods[k], 1.0, 1.0, backward, 0);  /* g rises through b */
            second_root_after_restart(methods[k], 1.0, -1.0, backward, 0); /* g falls through b */
            second_root_after_restart(methods[k], 1.0, 1.0, backward, 1);
            second_root_after_restart(methods[k], 1.0, -1.0, backward, -1);
            second_root_after_restart(methods[k], 1.0, 1.0, backward, -1); /* not watched */
            /* so slow that the state has not moved at t0 + 100 ulps of the step: the sign is
             * looked for farther on */
            second_root_after_restart(methods[k], 1e-3, 1.0, backward, 0);
        }
    }
}

/* The way the issue met it: the first root found by a run, the restart at its reported time and
 * state, and the second root found after the restart as it is without one. */
static void test_restart_at_a_found_root_keeps_the_next(void **state)
{
    struct restart_pair p = {1.0, 1.0, 1.0, 1.0 + 1e-4};
    double t_plain = 0.0;
    (void)state;
    for (int restart = 0; restart <= 1; restart++) {
        dose_ode_t *ode = dose_ode_new(1, pair_speed, &p);
        double y = 0.0, t;
        int which[1];
        assert_int_equal(dose_ode_set_roots(ode, 1, pair_roots, NULL), DOSE_OK);
        assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
        assert_int_equal(dose_ode_advance(ode, 2.0, &t, &y), DOSE_ROOT);
        assert_true(fabs(t - 1.0) < 1e-12);
        y = 1.0; /* the caller puts the state exactly on the root, as an event handler does */
        if (restart)
            assert_int_equal(dose_ode_init(ode, t, &y), DOSE_OK);
        assert_int_equal(dose_ode_advance(ode, 2.0, &t, &y), DOSE_ROOT);
        assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
        assert_int_equal(which[0], 1);
        assert_true(fabs(t - (1.0 + 1e-4)) < 1e-9);
        if (restart)
            assert_true(fabs(t - t_plain) < 1e-9);
        t_plain = t;
        dose_ode_free(ode);
    }
}

static int lands_and_stays(double t, const double *y, double *g, void *u)
{
    (void)t, (void)u;
    g[0] = y[0] < 1.0 ? 1.0 - y[0] : 0.0; /* falls to 0 at y = 1 and stays exactly there */
    return 0;
}

/* A g_i that lands on 0 at its root and stays exactly 0 has no further roots: none is reported
 * again (each step's ends are 0), and none past the step or behind the last one (found by
 * tests/fuzz/fuzz_ode.c: roots were reported step after step, one beyond the step's end). */
static void test_landed_on_zero_and_stays(void **state)
{
    (void)state;
    for (unsigned samples = 0; samples <= 4; samples += 4) {
        dose_ode_t *ode = dose_ode_new(1, unit_speed, NULL);
        double y = 0.0, t, t_root;
        int which[1];
        assert_int_equal(dose_ode_set_initial_step(ode, 0.3), DOSE_OK);
        assert_int_equal(dose_ode_set_root_samples(ode, samples), DOSE_OK);
        assert_int_equal(dose_ode_set_roots(ode, 1, lands_and_stays, NULL), DOSE_OK);
        assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
        assert_int_equal(dose_ode_advance(ode, 3.0, &t_root, &y), DOSE_ROOT);
        assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
        assert_int_equal(which[0], -1);
        assert_true(fabs(t_root - 1.0) < 1e-14);
        int rc = dose_ode_advance(ode, 3.0, &t, &y);
        if (rc != DOSE_OK)
            fail_msg("samples %u: rc %d at t = %.17g after the root at %.17g", samples, rc, t, t_root);
        assert_true(t == 3.0);
        assert_int_equal(stats_of(ode).nroots, 1);
        dose_ode_free(ode);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bouncing_ball_impact_times),
        cmocka_unit_test(test_sin_roots_each_direction),
        cmocka_unit_test(test_sin_roots_backward),
        cmocka_unit_test(test_double_crossing_inside_one_step),
        cmocka_unit_test(test_dip_without_crossing_not_reported),
        cmocka_unit_test(test_shallow_dip_costs_one_evaluation),
        cmocka_unit_test(test_near_tangent_crossings_in_a_run),
        cmocka_unit_test(test_root_at_t0_and_at_tout),
        cmocka_unit_test(test_simultaneous_roots),
        cmocka_unit_test(test_root_precision),
        cmocka_unit_test(test_going_on_after_a_root),
        cmocka_unit_test(test_second_root_soon_after_a_restart),
        cmocka_unit_test(test_restart_at_a_found_root_keeps_the_next),
        cmocka_unit_test(test_landed_on_zero_and_stays),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

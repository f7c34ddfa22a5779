/* The integrator far from t = 0 (docs/ode.md, "Time"): it steps on t - t0, so an exact solution
 * integrated from t0 = 1e12 (where a double resolves 1.2e-4) is as accurate as from t0 = 0,
 * the callbacks see the caller's times, tout is reached exactly and roots are found. */
#include <float.h>
#include <string.h>

#include "ode_problems.h"
#include "test_util.h"

#include "dose.h"

#define PI 3.14159265358979323846
#define T0 1e12

static const int methods[] = {DOSE_METHOD_DOPRI5, DOSE_METHOD_RK4, DOSE_METHOD_RODAS4,
                              DOSE_METHOD_RODAS5P};
#define NMETHODS (sizeof methods / sizeof methods[0])

/* The oscillator with the times its right-hand side was called at. */
struct watched {
    double t_min, t_max;
};

static int watched_oscillator(double t, const double *y, double *f, void *u)
{
    struct watched *w = u;
    if (t < w->t_min) w->t_min = t;
    if (t > w->t_max) w->t_max = t;
    return oscillator(t, y, f, NULL);
}

static dose_ode_t *oscillator_from(int method, double t0, struct watched *w)
{
    dose_ode_t *ode = dose_ode_new(2, watched_oscillator, w);
    const double y0[2] = {0.0, 1.0};
    assert_int_equal(dose_ode_set_method(ode, method), DOSE_OK);
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-10, 1e-10), DOSE_OK);
    /* (else the stiff methods' df/dt probe, at t + sqrt(eps |t|), may pass tout) */
    assert_int_equal(dose_ode_set_autonomous(ode, 1), DOSE_OK);
    if (method == DOSE_METHOD_RK4)
        assert_int_equal(dose_ode_set_initial_step(ode, 1e-3), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, t0, y0), DOSE_OK);
    w->t_min = HUGE_VAL, w->t_max = -HUGE_VAL;
    return ode;
}

/* y = (sin(t - t0), cos(t - t0)) to t0 + 20 (an exact double): within 1e-7 of the exact solution
 * (the tolerance's error growth over 3 periods), and to 1e-12 of the same run from t0 = 0,
 * whose internal times are the same. */
static void test_exact_solution_from_1e12(void **state)
{
    (void)state;
    for (size_t k = 0; k < NMETHODS; k++) {
        struct watched w, w0;
        dose_ode_t *ode = oscillator_from(methods[k], T0, &w);
        dose_ode_t *ref = oscillator_from(methods[k], 0.0, &w0);
        double y[2], y0[2], t, t_ref;
        int rc = dose_ode_advance(ode, T0 + 20.0, &t, y);
        if (rc != DOSE_OK)
            fail_msg("method %d: %s at t = %.17g", methods[k], dose_strerror(rc), t);
        assert_true(t == T0 + 20.0);
        assert_int_equal(dose_ode_advance(ref, 20.0, &t_ref, y0), DOSE_OK);
        assert_close_at(y[0], sin(20.0), 1e-7, 1.0, "y0", __FILE__, __LINE__);
        assert_close_at(y[1], cos(20.0), 1e-7, 1.0, "y1", __FILE__, __LINE__);
        assert_close_at(y[0], y0[0], 1e-12, 1.0, "y0 vs t0 = 0", __FILE__, __LINE__);
        assert_close_at(y[1], y0[1], 1e-12, 1.0, "y1 vs t0 = 0", __FILE__, __LINE__);
        assert_true(stats_of(ode).naccept == stats_of(ref).naccept);
        /* f saw the caller's times, never beyond tout */
        if (!(w.t_min == T0 && w.t_max == T0 + 20.0))
            fail_msg("method %d: f called at %.17g .. %.17g", methods[k], w.t_min, w.t_max);
        /* dense output at the caller's times of the last step */
        assert_int_equal(dose_ode_dense(ode, T0 + 20.0, y), DOSE_OK);
        assert_close_at(y[0], sin(20.0), 1e-7, 1.0, "dense y0", __FILE__, __LINE__);
        assert_int_equal(dose_ode_dense(ode, T0 + 21.0, y), DOSE_EINVAL);
        dose_ode_free(ode);
        dose_ode_free(ref);
    }
}

/* dose_ode_step far from 0, then backward: every step is taken (no step-size underflow). */
static void test_step_by_step_from_1e12_and_back(void **state)
{
    (void)state;
    for (size_t k = 0; k < NMETHODS; k++) {
        struct watched w;
        dose_ode_t *ode = oscillator_from(methods[k], -T0, &w);
        double y[2], t;
        int steps = 0;
        do {
            assert_int_equal(dose_ode_step(ode, -T0 - 2.0, &t, y), DOSE_OK);
            steps++;
        } while (t != -T0 - 2.0);
        assert_true(steps > 10);
        assert_close_at(y[0], sin(-2.0), 1e-7, 1.0, "y0", __FILE__, __LINE__);
        assert_close_at(y[1], cos(-2.0), 1e-7, 1.0, "y1", __FILE__, __LINE__);
        dose_ode_free(ode);
    }
}

/* The roots of y0 = sin(t - t0) at t0 + k pi: reported at the double nearest the time (within
 * an ulp of 1e12 either side), with the state at the root itself (|y0| far below that ulp's
 * worth of motion, 1.2e-4). */
static void test_roots_from_1e12(void **state)
{
    (void)state;
    for (size_t k = 0; k < NMETHODS; k++) {
        struct watched w;
        dose_ode_t *ode = oscillator_from(methods[k], T0, &w);
        double y[2], t;
        int which[1], found = 0, rc;
        assert_int_equal(dose_ode_set_roots(ode, 1, first_component, NULL), DOSE_OK);
        while ((rc = dose_ode_advance(ode, T0 + 10.0, &t, y)) == DOSE_ROOT) {
            found++;
            assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
            assert_int_equal(which[0], found % 2 ? -1 : 1);
            if (!(fabs(t - (T0 + found * PI)) <= T0 * DBL_EPSILON))
                fail_msg("method %d: root %d at %.17g, expected %.17g", methods[k], found, t,
                         T0 + found * PI);
            if (!(fabs(y[0]) < 1e-8))
                fail_msg("method %d: y0 = %g at root %d", methods[k], y[0], found);
            /* handing the root's time back is the caller's point, not a time behind it */
            assert_int_equal(dose_ode_dense(ode, t, y), DOSE_OK);
        }
        assert_int_equal(rc, DOSE_OK);
        assert_int_equal(found, 3);
        assert_true(t == T0 + 10.0);
        dose_ode_free(ode);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_solution_from_1e12),
        cmocka_unit_test(test_step_by_step_from_1e12_and_back),
        cmocka_unit_test(test_roots_from_1e12),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

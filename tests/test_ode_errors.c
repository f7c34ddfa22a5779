/* The integrator's errors: bad arguments (a failed call changes nothing), calls out of order,
 * failing and non-finite callbacks, step budget and step-size underflow. */
#include <string.h>

#include "ode_problems.h"
#include "test_util.h"

#include "dose.h"
#include "ode/ode_internal.h" /* to see that the Jacobian callback is stored */

static int decay(double t, const double *y, double *f, void *u)
{
    (void)t, (void)u;
    f[0] = -y[0];
    return 0;
}

static int some_root(double t, const double *y, double *g, void *u)
{
    (void)t, (void)u;
    g[0] = y[0] - 0.5;
    return 0;
}

static int some_jacobian(double t, const double *y, const double *fy, double *jac, void *u)
{
    (void)t, (void)y, (void)fy, (void)u;
    jac[0] = -1.0;
    return 0;
}

static void test_creation_arguments(void **state)
{
    (void)state;
    assert_null(dose_ode_new(0, decay, NULL));
    assert_null(dose_ode_new(1, NULL, NULL));
    assert_null(dose_ode_new(SIZE_MAX, decay, NULL));
    dose_ode_free(NULL); /* harmless */
}

/* Every setter refuses bad values, and a refused call leaves the integrator as it was: the run
 * afterwards is the default run, step for step. */
static void test_setters_validate_and_change_nothing(void **state)
{
    (void)state;
    dose_ode_t *ref = dose_ode_new(1, decay, NULL), *ode = dose_ode_new(1, decay, NULL);
    const double bad_atol[1] = {(double)NAN};
    const int bad_dir[1] = {2};
    double y = 1.0, t, yr = 1.0, tr;

    assert_int_equal(dose_ode_set_tolerances(NULL, 1e-6, 1e-9), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances(ode, 0.0, 1e-9), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances(ode, -1e-6, 1e-9), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances(ode, (double)NAN, 1e-9), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances(ode, (double)INFINITY, 1e-9), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-3, -1.0), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-3, (double)NAN), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances_v(ode, 1e-3, NULL), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances_v(ode, 1e-3, bad_atol), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_tolerances_v(ode, 0.0, &y), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_max_step_size(ode, 0.0), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_max_step_size(ode, -1.0), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_max_step_size(ode, (double)NAN), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_initial_step(ode, -1.0), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_initial_step(ode, (double)NAN), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_initial_step(ode, (double)INFINITY), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_roots(ode, DOSE_ODE_MAX_ROOTS + 1, some_root, NULL), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_roots(ode, 1, NULL, NULL), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_roots(ode, 1, some_root, bad_dir), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_root_samples(ode, 1001), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_method(ode, 99), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_method(ode, -1), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_method(NULL, DOSE_METHOD_RK4), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_max_steps(NULL, 5), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_jacobian(NULL, some_jacobian), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_autonomous(NULL, 1), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_autonomous(ode, 2), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_autonomous(ode, -1), DOSE_EINVAL);
    assert_int_equal(dose_ode_set_root_samples(NULL, 4), DOSE_EINVAL);
    assert_int_equal(dose_ode_init(ode, 0.0, NULL), DOSE_EINVAL);
    assert_int_equal(dose_ode_init(NULL, 0.0, &y), DOSE_EINVAL);
    y = (double)NAN;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_EINVAL);
    y = (double)INFINITY;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_EINVAL);
    y = 1.0;
    assert_int_equal(dose_ode_init(ode, (double)NAN, &y), DOSE_EINVAL);
    /* a refused init left it uninitialized */
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ESTATE);

    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_init(ref, 0.0, &yr), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 5.0, &t, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ref, 5.0, &tr, &yr), DOSE_OK);
    assert_true(y == yr);
    assert_int_equal(stats_of(ode).nsteps, stats_of(ref).nsteps);
    assert_int_equal(stats_of(ode).nfev, stats_of(ref).nfev);
    assert_int_equal(stats_of(ode).nroots, 0);

    /* the Jacobian is kept for the stiff method */
    assert_int_equal(dose_ode_set_jacobian(ode, some_jacobian), DOSE_OK);
    assert_true(ode->jac == some_jacobian);
    assert_int_equal(dose_ode_set_jacobian(ode, NULL), DOSE_OK);
    dose_ode_free(ode);
    dose_ode_free(ref);
}

static void test_call_order_and_direction(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(1, decay, NULL);
    double y = 1.0, t;
    int which[1];
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ESTATE);
    assert_int_equal(dose_ode_step(ode, 1.0, &t, &y), DOSE_ESTATE);
    assert_int_equal(dose_ode_dense(ode, 0.0, &y), DOSE_ESTATE);
    assert_int_equal(dose_ode_root_info(ode, NULL), DOSE_EINVAL);
    assert_int_equal(dose_ode_root_info(ode, which), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, (double)NAN, &t, &y), DOSE_EINVAL);
    assert_int_equal(dose_ode_advance(ode, 1.0, NULL, &y), DOSE_EINVAL);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, NULL), DOSE_EINVAL);
    assert_int_equal(dose_ode_advance(NULL, 1.0, &t, &y), DOSE_EINVAL);
    /* tout == t0 on a fresh start: nothing to do */
    assert_int_equal(dose_ode_advance(ode, 0.0, &t, &y), DOSE_OK);
    assert_true(t == 0.0 && y == 1.0);
    assert_int_equal(dose_ode_dense(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_dense(ode, 0.5, &y), DOSE_EINVAL);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    /* behind the current point in the direction of integration */
    assert_int_equal(dose_ode_advance(ode, 0.5, &t, &y), DOSE_EINVAL);
    assert_true(t == 1.0);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    /* a fresh init: the first tout sets the direction again */
    assert_int_equal(dose_ode_init(ode, 1.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 0.0, &t, &y), DOSE_OK);
    assert_close(y, 1.0, 1e-6);
    assert_int_equal(dose_ode_advance(ode, 0.5, &t, &y), DOSE_EINVAL);
    /* statistics: the caller's size is checked, an older (smaller) struct gets its prefix */
    dose_ode_stats_t s;
    memset(&s, 0xff, sizeof s);
    s.size = 0;
    assert_int_equal(dose_ode_get_stats(ode, &s), DOSE_EINVAL);
    s.size = (uint32_t)offsetof(dose_ode_stats_t, nreject);
    assert_int_equal(dose_ode_get_stats(ode, &s), DOSE_OK);
    assert_true(s.nsteps > 0 && s.nsteps < 1000);
    assert_true(s.nreject == UINT64_MAX); /* beyond the caller's size: untouched */
    assert_int_equal(dose_ode_get_stats(NULL, &s), DOSE_EINVAL);
    assert_int_equal(dose_ode_get_stats(ode, NULL), DOSE_EINVAL);
    assert_int_equal(dose_ode_reset_stats(NULL), DOSE_EINVAL);
    dose_ode_free(ode);
}

/* ---- failing right-hand sides ------------------------------------------------------------ */

struct failing {
    double t_bad;   /* beyond this time f fails */
    int code;       /* what it returns there (0: it writes NaN instead) */
    int transient;  /* > 0: only that many times, returning 1; 0: always */
    long calls;
};

static int failing_decay(double t, const double *y, double *f, void *u)
{
    struct failing *fl = u;
    fl->calls++;
    if (t > fl->t_bad) {
        if (fl->transient > 0) {
            if (--fl->transient == 0)
                fl->transient = -1; /* used up: f works again */
            return 1;
        }
        if (fl->transient == 0 && fl->code != 0)
            return fl->code;
        if (fl->transient == 0) {
            f[0] = (double)NAN;
            return 0;
        }
    }
    f[0] = -y[0];
    return 0;
}

static void run_failing(struct failing *fl, int expected_rc, double *t_end, double *y_end)
{
    dose_ode_t *ode = dose_ode_new(1, failing_decay, fl);
    double y = 1.0, t;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-9, 1e-12), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    int rc = dose_ode_advance(ode, 2.0, &t, &y);
    if (rc != expected_rc)
        fail_msg("advance returned %d (%s), expected %d", rc, dose_strerror(rc), expected_rc);
    /* the state is the last good point: an accepted step of the true solution */
    assert_true(isfinite(y));
    assert_true(fabs(y - exp(-t)) < 1e-8);
    double yd;
    assert_int_equal(dose_ode_dense(ode, t, &yd), DOSE_OK);
    assert_true(yd == y);
    *t_end = t;
    *y_end = y;
    dose_ode_free(ode);
}

static void test_callback_failure_stops(void **state)
{
    (void)state;
    struct failing fl = {0.7, -3, 0, 0};
    double t, y;
    run_failing(&fl, DOSE_ECALLBACK, &t, &y);
    assert_true(t <= 0.7 && t > 0.3);
}

static void test_recoverable_failures_are_retried(void **state)
{
    (void)state;
    struct failing fl = {0.7, 1, 3, 0}; /* three transient failures beyond t = 0.7 */
    dose_ode_t *ode = dose_ode_new(1, failing_decay, &fl);
    double y = 1.0, t;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-9, 1e-12), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 2.0, &t, &y), DOSE_OK);
    assert_true(t == 2.0);
    assert_close(y, exp(-2.0), 1e-8);
    assert_int_equal(fl.transient, -1);
    dose_ode_stats_t s = stats_of(ode);
    /* retried attempts are steps neither accepted nor rejected by the error test */
    assert_int_equal(s.nsteps - s.naccept - s.nreject, 3);
    assert_int_equal(s.nfev, fl.calls);
    dose_ode_free(ode);
}

/* A right-hand side that refuses (> 0) everything beyond t = 1: the steps shrink towards 1
 * until the step size underflows. */
static void test_persistent_recoverable_failure_underflows(void **state)
{
    (void)state;
    struct failing fl = {1.0, 1, 0, 0};
    double t, y;
    run_failing(&fl, DOSE_ESTEP, &t, &y);
    assert_true(t <= 1.0 && t > 1.0 - 1e-9);
}

/* NaN beyond t = 1: retried with smaller steps, then DOSE_ENONFINITE at the last good step. */
static void test_nan_derivative(void **state)
{
    (void)state;
    struct failing fl = {1.0, 0, 0, 0};
    double t, y;
    run_failing(&fl, DOSE_ENONFINITE, &t, &y);
    assert_true(t <= 1.0 && t > 0.9);
}

static int nan_from_start(double t, const double *y, double *f, void *u)
{
    (void)t, (void)y, (void)u;
    f[0] = (double)INFINITY;
    return 0;
}

static void test_nan_at_start(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(1, nan_from_start, NULL);
    double y = 1.0, t;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_ENONFINITE);
    assert_true(t == 0.0 && y == 1.0);
    dose_ode_free(ode);
}

static void test_max_steps(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(1, decay, NULL);
    double y = 1.0, t;
    int calls = 0, rc;
    assert_int_equal(dose_ode_set_tolerances(ode, 1e-10, 1e-12), DOSE_OK);
    assert_int_equal(dose_ode_set_max_steps(ode, 10), DOSE_OK);
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    while ((rc = dose_ode_advance(ode, 10.0, &t, &y)) == DOSE_EMAXSTEPS) {
        assert_true(t < 10.0);
        assert_true(fabs(y - exp(-t)) < 1e-8 * exp(-t) + 1e-12);
        calls++;
    }
    assert_int_equal(rc, DOSE_OK);
    assert_true(t == 10.0);
    dose_ode_stats_t s = stats_of(ode);
    assert_int_equal(calls, (int)((s.nsteps - 1) / 10)); /* 10 attempts per call */
    assert_true(calls >= 5);
    /* 0: unlimited */
    assert_int_equal(dose_ode_set_max_steps(ode, 0), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 20.0, &t, &y), DOSE_OK);
    dose_ode_free(ode);
}

/* ---- failing root functions -------------------------------------------------------------- */

static int bad_root(double t, const double *y, double *g, void *u)
{
    const int *mode = u;
    (void)y;
    g[0] = t - 0.5;
    if (t > 0.25)
        return *mode == 0 ? -1 : (g[0] = (double)NAN, 0);
    return 0;
}

static void test_root_function_failure(void **state)
{
    (void)state;
    for (int mode = 0; mode < 2; mode++) {
        dose_ode_t *ode = dose_ode_new(1, decay, &mode);
        double y = 1.0, t;
        assert_int_equal(dose_ode_set_roots(ode, 1, bad_root, NULL), DOSE_OK);
        assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
        int rc = dose_ode_advance(ode, 1.0, &t, &y);
        assert_int_equal(rc, mode == 0 ? DOSE_ECALLBACK : DOSE_ENONFINITE);
        /* before the step whose roots are unknown */
        assert_true(t <= 0.25);
        assert_true(fabs(y - exp(-t)) < 1e-6);
        dose_ode_free(ode);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_creation_arguments),
        cmocka_unit_test(test_setters_validate_and_change_nothing),
        cmocka_unit_test(test_call_order_and_direction),
        cmocka_unit_test(test_callback_failure_stops),
        cmocka_unit_test(test_recoverable_failures_are_retried),
        cmocka_unit_test(test_persistent_recoverable_failure_underflows),
        cmocka_unit_test(test_nan_derivative),
        cmocka_unit_test(test_nan_at_start),
        cmocka_unit_test(test_max_steps),
        cmocka_unit_test(test_root_function_failure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

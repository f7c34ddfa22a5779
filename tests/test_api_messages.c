/* A failure names its true cause and leaves the last good point (docs/api.md, "The error
 * contract"): parameters out of scale are named as such, not as a solver method or a hook; a
 * state broken by an earlier run says so, and dose_reset gives a usable model back; a cycle that
 * cannot begin at its time says why; a cam hook that turns NaN leaves the state before it. */
#include <float.h>
#include <string.h>

#include "dose.h"
#include "model/model_internal.h"
#include "model_fixtures.h"
#include "test_util.h"

static int has(const char *text, const char *part)
{
    if (strstr(text, part) != NULL) return 1;
    print_error("\"%s\" does not contain \"%s\"\n", text, part);
    return 0;
}

static void test_an_infinite_initial_speed_is_named(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++) {
        dose_model_t *m = dose_model_new(drive);
        /* (a bound may refuse it at dose_set; if not, the run must name it) */
        if (dose_set(m, "gear.ratio", 1e-310) == DOSE_OK) {
            dose_cycle_t c = new_cycle();
            assert_true(dose_run_cycle(m, &c) < 0);
            const char *msg = dose_last_error(m);
            assert_true(has(msg, "omega = inf") && has(msg, "gear.ratio"));
            assert_null(strstr(msg, "solver.method"));
            assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_EINVAL);
            assert_null(strstr(dose_last_error(m), "solver.method"));
        } else {
            assert_true(has(dose_last_error(m), "gear.ratio"));
        }
        dose_model_free(m);
    }
}

static void test_the_built_in_motor_is_not_blamed_on_a_hook(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++) {
        dose_model_t *m = dose_model_new(drive);
        if (dose_set(m, "motor.critical_slip", 5e-324) == DOSE_OK) {
            int rc = dose_step(m, 1e-3, 1.0);
            assert_true(rc < 0);
            const char *msg = dose_last_error(m);
            assert_null(strstr(msg, "hook"));
            assert_true(has(msg, "Kloss") && has(msg, "motor.critical_slip"));
        }
        dose_model_free(m);
    }
}

/* An overflowed integral (a stall with e_motor = inf), put where an earlier run would leave it. */
static void test_a_broken_state_says_so_and_reset_repairs_it(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++) {
        dose_model_t *m = dose_model_new(drive);
        dose_cycle_t c = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        m->plant.e_motor = (double)INFINITY;
        for (int k = 0; k < 2; k++) {
            assert_int_equal(dose_run_cycle(m, &c), DOSE_EINVAL);
            const char *msg = dose_last_error(m);
            assert_true(has(msg, "e_motor = inf") && has(msg, "dose_reset"));
            assert_null(strstr(msg, "cannot start the integrator"));
        }
        assert_int_equal(dose_reset(m), DOSE_OK);
        run_cycles(m, 2, &c);
        assert_true(c.v_delivered > 0.0 && isfinite(c.e_motor));
        dose_model_free(m);
    }
}

/* At t = 1e300 a cycle used to "stall after 10 s" with duration 0 (t + 10 == t): the model's clock
 * is an epoch plus the time since it (src/model/clock.c), so the cycle runs as it does from 0. */
static void test_a_cycle_far_out_in_time_runs_as_from_zero(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++) {
        dose_model_t *m = dose_model_new(drive), *ref = dose_model_new(drive);
        dose_state_t s = new_state();
        dose_get_state(m, &s);
        s.t = 1e300;
        assert_int_equal(dose_set_state(m, &s), DOSE_OK);
        dose_cycle_t c = new_cycle(), r = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        assert_int_equal(dose_run_cycle(ref, &r), DOSE_OK);
        assert_true(c.duration > 0.1 && fabs(c.duration / r.duration - 1.0) < 1e-9);
        assert_true(fabs(c.v_delivered / r.v_delivered - 1.0) < 1e-9);
        assert_true(c.t_start == 1e300);
        dose_model_free(m);
        dose_model_free(ref);
    }
}

/* A cam law that gives NaN from its 300th evaluation on, wherever it is asked. */
static int cam_calls;
static int cam_failing_later(double phi, double s[3], void *user)
{
    (void)user;
    double h = 0.01;
    s[0] = 0.5 * h * (1.0 - cos(phi)), s[1] = 0.5 * h * sin(phi), s[2] = 0.5 * h * cos(phi);
    if (++cam_calls > 300) s[0] = (double)NAN;
    return 0;
}

static void test_a_nan_cam_hook_leaves_the_last_good_point(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    assert_int_equal(dose_set_cam(m, cam_failing_later, NULL), DOSE_OK);
    assert_int_equal(dose_set_string(m, "cam.law", "user"), DOSE_OK);
    cam_calls = 0;
    dose_cycle_t c = new_cycle();
    assert_int_equal(dose_run_cycle(m, &c), DOSE_ECALLBACK); /* the one code, as dose.h says */
    assert_true(has(dose_last_error(m), "cam hook returned a non-finite value"));
    dose_state_t s = new_state();
    dose_get_state(m, &s);
    assert_true(isfinite(s.x) && isfinite(s.v) && isfinite(s.phi) && isfinite(s.omega) && isfinite(s.p_disp));
    assert_true(s.t > 0.0);
    /* the last good point lies on the law: x = s(phi) */
    assert_close(s.x, 0.005 * (1.0 - cos(s.phi)), 1e-9);
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_an_infinite_initial_speed_is_named),
        cmocka_unit_test(test_the_built_in_motor_is_not_blamed_on_a_hook),
        cmocka_unit_test(test_a_broken_state_says_so_and_reset_repairs_it),
        cmocka_unit_test(test_a_cycle_far_out_in_time_runs_as_from_zero),
        cmocka_unit_test(test_a_nan_cam_hook_leaves_the_last_good_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

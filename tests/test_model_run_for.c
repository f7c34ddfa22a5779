/* dose_run_for: the built-in cycle controller advanced by the caller's steps, against
 * dose_run_cycle; saving and resuming a run; stalls; refused arguments. */
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

static dose_cycle_run_t new_run(void)
{
    dose_cycle_run_t r;
    memset(&r, 0, sizeof r);
    r.size = sizeof r;
    return r;
}

static void assert_same_state(const dose_model_t *a, const dose_model_t *b)
{
    dose_state_t sa = new_state(), sb = new_state();
    assert_int_equal(dose_get_state(a, &sa), DOSE_OK);
    assert_int_equal(dose_get_state(b, &sb), DOSE_OK);
    assert_memory_equal(&sa, &sb, sizeof sa);
}

/* One step of dt = cycle.t_max is the very run dose_run_cycle makes: the same figures, bit for bit. */
static void test_one_long_step_is_dose_run_cycle(void **state)
{
    (void)state;
    for (int drive = 0; drive <= 1; drive++) {
        dose_model_t *a = dose_model_new(drive), *b = dose_model_new(drive);
        /* (a cycle lasts 1.53 s hydraulic, 0.61 s cam: the step holds one cycle's end) */
        double t_max = drive == DOSE_DRIVE_CAM ? 1.0 : 2.0;
        set_or_fail(a, "cycle.t_max", t_max);
        set_or_fail(b, "cycle.t_max", t_max);
        dose_cycle_t by_cycle = new_cycle(), ended = new_cycle(), current = new_cycle();
        dose_cycle_run_t run = new_run();
        assert_int_equal(dose_run_cycle(a, &by_cycle), DOSE_OK);
        /* the cycle ends inside the step and the next one begins, which the step carries on */
        assert_int_equal(dose_run_for(b, t_max, &run, &current, &ended), 1);
        assert_memory_equal(&by_cycle, &ended, sizeof ended);
        assert_true(current.t_start > 0.0 && current.v_delivered > 0.0);
        dose_model_free(a);
        dose_model_free(b);
    }
}

/* In 1 ms steps the cycle ends where dose_run_cycle's does, to the integrator's tolerance (each
 * step restarts the integrator, as dose_step does), and the cycle under way is reported as it goes. */
static void test_millisecond_steps_give_the_cycle_figures(void **state)
{
    (void)state;
    for (int drive = 0; drive <= 1; drive++) {
        dose_model_t *a = dose_model_new(drive), *b = dose_model_new(drive);
        dose_cycle_t expected[2] = {new_cycle(), new_cycle()}, got[2] = {new_cycle(), new_cycle()};
        assert_int_equal(dose_run_cycle(a, &expected[0]), DOSE_OK);
        assert_int_equal(dose_run_cycle(a, &expected[1]), DOSE_OK);
        dose_cycle_run_t run = new_run();
        int ended = 0;
        double delivered_before = -1.0;
        while (ended < 2) {
            dose_cycle_t current = new_cycle(), last = new_cycle();
            int n = dose_run_for(b, 1e-3, &run, &current, &last);
            assert_true(n == 0 || n == 1);
            if (n == 1) {
                got[ended++] = last;
                delivered_before = -1.0;
            } else {
                dose_state_t s = new_state();
                assert_int_equal(dose_get_state(b, &s), DOSE_OK);
                assert_close(current.duration, s.t - current.t_start, 1e-12);
                assert_true(current.v_delivered >= delivered_before); /* the valve only lets out */
                delivered_before = current.v_delivered;
            }
        }
        for (int k = 0; k < 2; k++) {
            assert_close(got[k].t_start, expected[k].t_start, 1e-5);
            assert_close(got[k].duration, expected[k].duration, 1e-5);
            assert_close(got[k].forward_duration, expected[k].forward_duration, 1e-5);
            assert_close(got[k].v_delivered, expected[k].v_delivered, 1e-5);
            assert_close(got[k].v_intake, expected[k].v_intake, 1e-5);
            assert_close(got[k].p_disp_max, expected[k].p_disp_max, 1e-4);
            assert_close(got[k].e_motor, expected[k].e_motor, 1e-4);
            assert_int_equal(got[k].flags & DOSE_FLAG_STALLED, 0);
            assert_true(got[k].nsteps > expected[k].nsteps); /* a restart every millisecond */
        }
        dose_model_free(a);
        dose_model_free(b);
    }
}

/* State and run copied mid-cycle: another model goes on from the copies exactly as the first. */
static void test_saved_run_resumes_bit_for_bit(void **state)
{
    (void)state;
    for (int drive = 0; drive <= 1; drive++) {
        dose_model_t *a = dose_model_new(drive), *b = dose_model_new(drive);
        dose_cycle_run_t run = new_run();
        for (int k = 0; k < 700; k++) assert_true(dose_run_for(a, 1e-3, &run, NULL, NULL) >= 0);
        dose_state_t saved = new_state();
        assert_int_equal(dose_get_state(a, &saved), DOSE_OK);
        dose_cycle_run_t saved_run = run, saved_copy = run;
        dose_cycle_t ca = new_cycle(), cb = new_cycle(), ea = new_cycle(), eb = new_cycle();
        int na = 0, nb = 0;
        for (int k = 0; k < 1500; k++) na += dose_run_for(a, 1e-3, &run, &ca, &ea);
        assert_int_equal(dose_set_state(b, &saved), DOSE_OK);
        for (int k = 0; k < 1500; k++) nb += dose_run_for(b, 1e-3, &saved_run, &cb, &eb);
        assert_true(na >= 1);
        assert_int_equal(na, nb);
        assert_same_state(a, b);
        assert_memory_equal(&ca, &cb, sizeof ca);
        assert_memory_equal(&ea, &eb, sizeof ea);
        assert_memory_equal(&run, &saved_run, sizeof run);
        /* the state set back on the model that ran on is the state saved, to the bit (the cam's
         * shaft angle once came back rounded through the origin of the run after it), and the
         * model goes on from there as the run did */
        dose_state_t again = new_state();
        assert_int_equal(dose_set_state(a, &saved), DOSE_OK);
        assert_int_equal(dose_get_state(a, &again), DOSE_OK);
        assert_memory_equal(&again, &saved, sizeof saved);
        dose_cycle_run_t replay = saved_copy;
        for (int k = 0; k < 1500; k++) dose_run_for(a, 1e-3, &replay, NULL, NULL);
        assert_same_state(a, b);
        dose_model_free(a);
        dose_model_free(b);
    }
}

/* A cycle that outlasts cycle.t_max ends there flagged as stalled, as dose_run_cycle reports it,
 * and the next one begins. */
static void test_stalled_cycle_ends_at_t_max(void **state)
{
    (void)state;
    dose_model_t *a = dose_model_new(DOSE_DRIVE_HYDRAULIC), *b = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    set_or_fail(a, "cycle.t_max", 0.5);
    set_or_fail(b, "cycle.t_max", 0.5);
    dose_cycle_t expected = new_cycle(), ended = new_cycle(), current = new_cycle();
    assert_int_equal(dose_run_cycle(a, &expected), DOSE_ESTALL);
    dose_cycle_run_t run = new_run();
    assert_int_equal(dose_run_for(b, 0.75, &run, &current, &ended), 1);
    assert_memory_equal(&expected, &ended, sizeof ended);
    assert_true(ended.flags & DOSE_FLAG_STALLED);
    assert_close(current.t_start, 0.5, 1e-15);
    assert_close(current.duration, 0.25, 1e-12);
    assert_int_equal(current.flags & DOSE_FLAG_STALLED, 0);
    dose_model_free(a);
    dose_model_free(b);
}

/* Refused calls name the cause and change nothing. */
static void test_bad_arguments_are_refused(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM), *ref = dose_model_new(DOSE_DRIVE_CAM);
    dose_cycle_run_t run = new_run();
    assert_int_equal(dose_run_for(m, 0.01, &run, NULL, NULL), 0);
    assert_int_equal(dose_run_for(ref, 0.01, &(dose_cycle_run_t){.size = sizeof run}, NULL, NULL), 0);
    dose_cycle_run_t before = run;
    dose_cycle_t c = new_cycle();

    assert_int_equal(dose_run_for(NULL, 0.01, &run, NULL, NULL), DOSE_EINVAL);
    assert_int_equal(dose_run_for(m, 0.01, NULL, NULL, NULL), DOSE_EINVAL);
    assert_int_equal(dose_run_for(m, 0.0, &run, NULL, NULL), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "dt = 0"));
    assert_int_equal(dose_run_for(m, (double)NAN, &run, NULL, NULL), DOSE_EINVAL);
    assert_int_equal(dose_run_for(m, 1e-300, &run, NULL, NULL), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "time resolution"));
    c.size = 0;
    assert_int_equal(dose_run_for(m, 0.01, &run, &c, NULL), DOSE_EINVAL);
    assert_int_equal(dose_run_for(m, 0.01, &run, NULL, &c), DOSE_EINVAL);
    dose_cycle_run_t bad = run;
    bad.size = 8;
    assert_int_equal(dose_run_for(m, 0.01, &bad, NULL, NULL), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "run->size"));
    bad = run;
    memset(bad.kept, 0x5a, sizeof bad.kept);
    assert_int_equal(dose_run_for(m, 0.01, &bad, NULL, NULL), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "neither zeroed"));
    /* a cycle of the other drive */
    dose_model_t *h = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_cycle_run_t other = new_run();
    assert_int_equal(dose_run_for(h, 0.01, &other, NULL, NULL), 0);
    assert_int_equal(dose_run_for(m, 0.01, &other, NULL, NULL), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "other drive"));
    /* a cycle that began after the model's time (the state was set back) */
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    dose_state_t back = s;
    back.t = -1.0;
    assert_int_equal(dose_set_state(m, &back), DOSE_OK);
    assert_int_equal(dose_run_for(m, 0.01, &run, NULL, NULL), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "after the model's"));
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
    /* parameters that contradict each other refuse the run before anything moves */
    set_or_fail(m, "cam.rise", 4.0);
    set_or_fail(m, "cam.return", 4.0);
    assert_int_equal(dose_run_for(m, 0.01, &run, NULL, NULL), DOSE_EINCONSISTENT);
    set_or_fail(m, "cam.rise", get_or_fail(ref, "cam.rise"));
    set_or_fail(m, "cam.return", get_or_fail(ref, "cam.return"));

    assert_memory_equal(&run, &before, sizeof run);
    assert_same_state(m, ref);
    dose_model_free(h);
    dose_model_free(m);
    dose_model_free(ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_long_step_is_dose_run_cycle),
        cmocka_unit_test(test_millisecond_steps_give_the_cycle_figures),
        cmocka_unit_test(test_saved_run_resumes_bit_for_bit),
        cmocka_unit_test(test_stalled_cycle_ends_at_t_max),
        cmocka_unit_test(test_bad_arguments_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

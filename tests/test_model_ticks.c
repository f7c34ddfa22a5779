/* dose_step ticks that carry on (docs/api.md, "Ticks"): while u and the model stay as they are a
 * tick goes on with the integrator where the last left it. Checked here: the tick ends agree with
 * ticks that restart every time and with one long call, within the tolerance; no event is taken
 * before its tick; what restarts and what carries on; the step budget; the exact clock; the same
 * calls give the same results; a snapshot replays bit for bit, in the same model and another. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

#include "dose.h"

/* The limit-switch schedule a controller ticks on the hydraulic drive (u = 1 until the top stop,
 * 0 until the bottom stop); u = 1 throughout on the cam. */
static double command(int drive, const dose_state_t *s, double u)
{
    if (drive != DOSE_DRIVE_HYDRAULIC) return 1.0;
    if (s->mode == DOSE_MODE_AT_TOP) return 0.0;
    if (s->mode == DOSE_MODE_AT_BOTTOM) return 1.0;
    return u;
}

/* Ticks of dt from the default state under the schedule, each restarting (a parameter set to its
 * own value before it: any dose_set restarts) or carrying on; the state after every tick in
 * out[k] (may be NULL) and the right-hand sides of all ticks in *nfev. */
static dose_state_t tick_run(int drive, double dt, int ticks, int restart, dose_state_t *out, uint64_t *nfev)
{
    dose_model_t *m = dose_model_new(drive);
    assert_non_null(m);
    const double rtol = get_or_fail(m, "solver.rtol");
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    double u = command(drive, &s, 1.0);
    for (int k = 0; k < ticks; k++) {
        if (restart) set_or_fail(m, "solver.rtol", rtol);
        int rc = dose_step(m, dt, u);
        if (rc != DOSE_OK) fail_msg("tick %d: %s", k, dose_last_error(m));
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        if (out) out[k] = s;
        u = command(drive, &s, u);
    }
    dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    assert_int_equal(dose_get_stats(m, &st), DOSE_OK);
    if (nfev) *nfev = st.nfev;
    dose_model_free(m);
    return s;
}

/* |a - b| within tol of the quantity's scale (its magnitude, at least floor). */
static void assert_near(double a, double b, double tol, double floor_value, const char *what, int k)
{
    double scale = fmax(fmax(fabs(a), fabs(b)), floor_value);
    if (!(fabs(a - b) <= tol * scale))
        fail_msg("%s at tick %d: %.12g against %.12g (tolerance %g of %g)", what, k, a, b, tol, scale);
}

static void assert_states_near(const dose_state_t *a, const dose_state_t *b, double tol, int k)
{
    if (a->mode != b->mode) fail_msg("tick %d: mode %d against %d", k, a->mode, b->mode);
    assert_true(a->t == b->t);
    assert_near(a->x, b->x, tol, 1e-3, "x", k);
    assert_near(a->v, b->v, tol, 1e-2, "v", k);
    assert_near(a->omega, b->omega, tol, 1.0, "omega", k);
    assert_near(a->p_disp, b->p_disp, tol, 1e6, "p_disp", k);
    assert_near(a->p_pow, b->p_pow, tol, 1e6, "p_pow", k);
    assert_near(a->v_out, b->v_out, tol, 1e-6, "v_out", k);
    assert_near(a->phi, b->phi, tol, 1.0, "phi", k);
}

/* At every tick end of 1 s (a hydraulic stroke to the top stop and back, a cam revolution and a
 * half, every kind of event) the carried ticks agree with ticks that restart, at 1 kHz and
 * 10 kHz, and with one long call at the end; all three are integrations at rtol 1e-6, so they
 * agree to what that tolerance leaves after a second of events, not to the bit. */
static void test_carried_ticks_agree_with_restarts_and_one_call(void **state)
{
    (void)state;
    static const double dts[] = {1e-3, 1e-4};
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++)
        for (size_t j = 0; j < sizeof dts / sizeof dts[0]; j++) {
            const int ticks = (int)(1.0 / dts[j] + 0.5);
            dose_state_t *carried = calloc((size_t)ticks, sizeof *carried),
                         *restarted = calloc((size_t)ticks, sizeof *restarted);
            assert_non_null(carried);
            assert_non_null(restarted);
            uint64_t nfev_carried = 0, nfev_restarted = 0;
            tick_run(drive, dts[j], ticks, 0, carried, &nfev_carried);
            tick_run(drive, dts[j], ticks, 1, restarted, &nfev_restarted);
            for (int k = 0; k < ticks; k++) assert_states_near(&carried[k], &restarted[k], 2e-4, k);
            /* a restart costs a first-step estimate and a step onto the tick's end: at least 10 */
            assert_true(nfev_restarted >= 10u * (uint64_t)ticks);
            if (drive == DOSE_DRIVE_CAM) { /* one long call under u = 1 */
                dose_model_t *m = dose_model_new(drive);
                assert_int_equal(dose_step(m, 1.0, 1.0), DOSE_OK);
                dose_state_t one = new_state();
                assert_int_equal(dose_get_state(m, &one), DOSE_OK);
                assert_states_near(&carried[ticks - 1], &one, 2e-4, ticks - 1);
                dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
                assert_int_equal(dose_get_stats(m, &st), DOSE_OK);
                /* the carried ticks do the long call's work, not the restarts' */
                assert_true(nfev_carried < 2u * st.nfev);
                dose_model_free(m);
            }
            free(carried);
            free(restarted);
        }
}

/* An event inside the integrator's step but beyond the tick's end belongs to a later tick: the
 * hydraulic plunger's arrival at the top stop, located by one long call, shows in the mode of
 * the first tick that ends after it, never earlier, at 1 kHz and 10 kHz. */
static int record_top(const dose_sample_t *sample, void *user)
{
    double *t_top = user;
    if (sample->mode == DOSE_MODE_AT_TOP && *t_top < 0.0) *t_top = sample->t;
    return 0;
}

static void test_events_are_taken_in_their_tick(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    double t_top = -1.0;
    assert_int_equal(dose_set_observer(m, record_top, &t_top, 0.0), DOSE_OK);
    assert_int_equal(dose_step(m, 2.0, 1.0), DOSE_OK);
    assert_true(t_top > 0.1 && t_top < 1.9);
    dose_model_free(m);
    static const double dts[] = {1e-3, 1e-4};
    for (size_t j = 0; j < 2; j++) {
        dose_model_t *t = dose_model_new(DOSE_DRIVE_HYDRAULIC);
        dose_state_t s = new_state();
        int first_top = -1;
        const int ticks = (int)(2.0 / dts[j] + 0.5);
        for (int k = 0; k < ticks && first_top < 0; k++) {
            assert_int_equal(dose_step(t, dts[j], 1.0), DOSE_OK);
            assert_int_equal(dose_get_state(t, &s), DOSE_OK);
            if (s.mode == DOSE_MODE_AT_TOP) first_top = k;
        }
        assert_true(first_top > 0);
        /* tick k ends at (k + 1) dt: the first to end after the event (to its location's tolerance) */
        const double end = (first_top + 1) * dts[j];
        if (!(end >= t_top - 1e-6 && end - dts[j] < t_top + 1e-6))
            fail_msg("dt %g: the top stop shows at the tick ending %.9g s; one call located it at %.9g s", dts[j], end,
                     t_top);
        dose_model_free(t);
    }
}

/* What carries on and what restarts: carried 10 kHz ticks on the cam cost a fraction of the 10
 * right-hand sides a restart costs; a dose_set, a dose_set_state, a change of u, a hook each
 * restart the next tick (it costs a restart's evaluations again), the same u carries on. */
static uint64_t nfev_of(const dose_model_t *m)
{
    dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    assert_int_equal(dose_get_stats(m, &st), DOSE_OK);
    return st.nfev;
}

static uint64_t tick_cost(dose_model_t *m, double u)
{
    uint64_t before = nfev_of(m);
    assert_int_equal(dose_step(m, 1e-4, u), DOSE_OK);
    return nfev_of(m) - before;
}

static void test_what_restarts_and_what_carries_on(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    for (int k = 0; k < 200; k++) tick_cost(m, 1.0); /* past the first steps' growth */
    uint64_t carried = 0;
    for (int k = 0; k < 1000; k++) carried += tick_cost(m, 1.0);
    assert_true(carried < 3000u);
    set_or_fail(m, "solver.rtol", get_or_fail(m, "solver.rtol"));
    assert_true(tick_cost(m, 1.0) >= 10u);
    assert_true(tick_cost(m, 0.9) >= 10u); /* another u */
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
    assert_true(tick_cost(m, 0.9) >= 10u);
    assert_int_equal(dose_set_motor(m, NULL, NULL), DOSE_OK);
    assert_true(tick_cost(m, 0.9) >= 10u);
    for (int k = 0; k < 50; k++) tick_cost(m, 0.9);
    carried = 0;
    for (int k = 0; k < 100; k++) carried += tick_cost(m, 0.9);
    assert_true(carried < 300u);
    dose_model_free(m);
}

/* The per-call step budget holds for a carried tick: a long tick that needs more steps than
 * solver.max_steps_per_tick stops with DOSE_EMAXSTEPS at a consistent state, and the next tick
 * goes on from there. */
static void test_carried_tick_keeps_the_budget(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    for (int k = 0; k < 200; k++) assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_OK); /* past the start */
    set_or_fail(m, "solver.max_steps_per_tick", 20);
    for (int k = 0; k < 10; k++) assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_OK);
    dose_state_t before = new_state(), after = new_state();
    assert_int_equal(dose_get_state(m, &before), DOSE_OK);
    assert_int_equal(dose_step(m, 1.0, 1.0), DOSE_EMAXSTEPS); /* through the impact on the top stop */
    assert_non_null(strstr(dose_last_error(m), "solver.max_steps_per_tick = 20"));
    assert_int_equal(dose_get_state(m, &after), DOSE_OK);
    assert_true(after.t > before.t && after.t < before.t + 1.0);
    assert_true(after.x > before.x);
    assert_int_equal(dose_step(m, 1e-5, 1.0), DOSE_OK);
    dose_state_t later = new_state();
    assert_int_equal(dose_get_state(m, &later), DOSE_OK);
    assert_true(fabs(later.t - (after.t + 1e-5)) <= 4.0 * DBL_EPSILON);
    dose_model_free(m);
}

/* 20,000 carried ticks of 0.1 ms end at the double nearest the exact sum of the ticks, as
 * restarted ticks do (the epoch takes up the rounding of the run's time, clock.c), from t = 0
 * and from t = 1e9 s. */
static void test_carried_ticks_keep_the_clock_exact(void **state)
{
    (void)state;
    static const double t0s[] = {0.0, 1e9};
    for (size_t j = 0; j < 2; j++) {
        dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
        dose_state_t s = new_state();
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        s.t = t0s[j];
        assert_int_equal(dose_set_state(m, &s), DOSE_OK);
        double hi = t0s[j], lo = 0.0; /* the exact sum, as two doubles */
        for (int k = 0; k < 20000; k++) {
            assert_int_equal(dose_step(m, 1e-4, 1.0), DOSE_OK);
            double sum = hi + 1e-4, b = sum - hi, err = (hi - (sum - b)) + (1e-4 - b);
            hi = sum, lo += err;
        }
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        if (s.t != hi + lo) fail_msg("from %g: t = %.17g after 20000 ticks, exactly %.17g", t0s[j], s.t, hi + lo);
        dose_model_free(m);
    }
}

/* The calls of a controller run: ticks under the schedule, a change of a parameter and a state
 * set midway; the state after every call. */
static void scripted_run(dose_model_t *m, int drive, dose_state_t *out, int n)
{
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    double u = command(drive, &s, 1.0);
    for (int k = 0; k < n; k++) {
        if (k == n / 3) set_or_fail(m, "line.supply_pressure", get_or_fail(m, "line.supply_pressure") * 1.01);
        if (k == 2 * n / 3) {
            s.omega *= 0.99;
            assert_int_equal(dose_set_state(m, &s), DOSE_OK);
        }
        assert_int_equal(dose_step(m, k % 7 == 0 ? 2e-3 : 1e-3, u), DOSE_OK);
        assert_int_equal(dose_get_state(m, &s), DOSE_OK);
        out[k] = s;
        u = command(drive, &s, u);
    }
}

static void test_same_calls_same_results(void **state)
{
    (void)state;
    enum { N = 1500 };
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_state_t *a = calloc(N, sizeof *a), *b = calloc(N, sizeof *b);
        assert_non_null(a);
        assert_non_null(b);
        dose_model_t *m1 = dose_model_new(drive), *m2 = dose_model_new(drive);
        dose_run_cycle(m2, NULL); /* another history first: a reset forgets it */
        assert_int_equal(dose_reset(m2), DOSE_OK);
        scripted_run(m1, drive, a, N);
        scripted_run(m2, drive, b, N);
        assert_memory_equal(a, b, N * sizeof *a);
        dose_model_free(m1);
        dose_model_free(m2);
        free(a);
        free(b);
    }
}

/* A snapshot taken between carried ticks replays bit for bit: in the same model, in another of
 * the same drive that ran elsewhere, from bytes copied away; one of another drive, of another
 * size or damaged is refused and changes nothing. */
static void ticks_after(dose_model_t *m, int drive, dose_state_t *out, int n)
{
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    double u = command(drive, &s, 1.0);
    for (int k = 0; k < n; k++) {
        assert_int_equal(dose_step(m, 1e-3, u), DOSE_OK);
        out[k] = new_state();
        assert_int_equal(dose_get_state(m, &out[k]), DOSE_OK);
        u = command(drive, &out[k], u);
    }
}

static void test_snapshot_replays_bit_for_bit(void **state)
{
    (void)state;
    enum { N = 1200 };
    const size_t size = dose_snapshot_size();
    assert_true(size > 0);
    unsigned char *saved = malloc(size), *copy = malloc(size + 1), *cam = malloc(size);
    dose_state_t *a = calloc(N, sizeof *a), *b = calloc(N, sizeof *b);
    assert_non_null(saved), assert_non_null(copy), assert_non_null(cam), assert_non_null(a), assert_non_null(b);
    dose_model_t *c = dose_model_new(DOSE_DRIVE_CAM);
    assert_int_equal(dose_snapshot_save(c, cam, size), DOSE_OK);
    assert_int_equal(dose_snapshot_save(c, cam, size - 1), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(c), "dose_snapshot_size()"));
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *m = dose_model_new(drive), *other = dose_model_new(drive);
        ticks_after(m, drive, a, 333);
        assert_int_equal(dose_snapshot_save(m, saved, size), DOSE_OK);
        memcpy(copy + 1, saved, size); /* any alignment */
        ticks_after(m, drive, a, N);
        assert_int_equal(dose_snapshot_restore(m, saved, size), DOSE_OK);
        ticks_after(m, drive, b, N);
        assert_memory_equal(a, b, N * sizeof *a);

        ticks_after(other, drive, b, 77);
        set_or_fail(other, "solver.rtol", 1e-5); /* restored too: the parameters are the snapshot's */
        memset(b, 0, N * sizeof *b);
        assert_int_equal(dose_snapshot_restore(other, copy + 1, size), DOSE_OK);
        assert_close(get_or_fail(other, "solver.rtol"), 1e-6, 0.0);
        ticks_after(other, drive, b, N);
        assert_memory_equal(a, b, N * sizeof *a);

        /* refused, changing nothing */
        dose_state_t s0 = new_state(), s1 = new_state();
        assert_int_equal(dose_get_state(other, &s0), DOSE_OK);
        assert_int_equal(dose_snapshot_restore(other, saved, size - 1), DOSE_EINVAL);
        if (drive != DOSE_DRIVE_CAM) {
            assert_int_equal(dose_snapshot_restore(other, cam, size), DOSE_EINVAL);
            assert_non_null(strstr(dose_last_error(other), "drive"));
        }
        memcpy(copy, saved, size);
        copy[0] ^= 1;
        assert_int_equal(dose_snapshot_restore(other, copy, size), DOSE_EINVAL);
        assert_non_null(strstr(dose_last_error(other), "not a snapshot"));
        assert_int_equal(dose_get_state(other, &s1), DOSE_OK);
        assert_memory_equal(&s0, &s1, sizeof s0);
        dose_model_free(m);
        dose_model_free(other);
    }
    dose_model_free(c);
    free(saved), free(copy), free(cam), free(a), free(b);
}

/* What is the caller's stays out of a snapshot: a model with a recorder and a motor table saves
 * the same bytes as its twin without them, and restoring a snapshot of a cam on a table into a
 * model with no table is a model that says so at its next tick (never runs on a missing law). */
static void test_snapshot_leaves_out_the_callers_recorder_and_tables(void **state)
{
    (void)state;
    const size_t size = dose_snapshot_size();
    unsigned char *a = malloc(size), *b = malloc(size);
    assert_non_null(a), assert_non_null(b);
    static dose_sample_t samples[64];
    static const double omega[] = {0.0, 100.0, 200.0}, torque[] = {3.0, 3.0, 3.0};
    dose_recorder_t rec = {sizeof rec, sizeof(dose_sample_t), 1e-3, samples, NULL, NULL, 64, 0, 0};
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC), *twin = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_non_null(m), assert_non_null(twin);
    assert_int_equal(dose_set_recorder(m, &rec), DOSE_OK);
    assert_int_equal(dose_set_motor_table(m, omega, torque, 3), DOSE_OK);
    assert_int_equal(dose_set_motor_table(m, NULL, NULL, 0), DOSE_OK); /* removed again: the same law as twin's */
    assert_int_equal(dose_set_motor_table(m, omega, torque, 3), DOSE_OK);
    assert_int_equal(dose_snapshot_save(m, a, size), DOSE_OK);
    assert_int_equal(dose_snapshot_save(twin, b, size), DOSE_OK);
    assert_memory_equal(a, b, size);
    dose_model_free(m), dose_model_free(twin);

    /* a cam run on a table, restored where there is none */
    enum { ROWS = 37 };
    double phi[ROWS], lift[ROWS], work[3 * ROWS];
    for (int k = 0; k < ROWS; k++) {
        double tau = k <= 18 ? k / 18.0 : (k - 18) / 18.0, f = tau * tau * (3.0 - 2.0 * tau);
        phi[k] = 6.283185307179586 * k / (ROWS - 1);
        lift[k] = 0.02 * (k <= 18 ? f : 1.0 - f);
    }
    lift[ROWS - 1] = lift[0];
    dose_model_t *c = dose_model_new(DOSE_DRIVE_CAM), *bare = dose_model_new(DOSE_DRIVE_CAM);
    assert_non_null(c), assert_non_null(bare);
    assert_int_equal(dose_set_cam_table(c, phi, lift, ROWS, work, 3 * ROWS), DOSE_OK);
    assert_int_equal(dose_set_string(c, "cam.law", "table"), DOSE_OK);
    for (int k = 0; k < 20; k++) assert_int_equal(dose_step(c, 1e-3, 1.0), DOSE_OK);
    assert_int_equal(dose_snapshot_save(c, a, size), DOSE_OK);
    assert_int_equal(dose_snapshot_restore(bare, a, size), DOSE_OK);
    int rc = dose_step(bare, 1e-3, 1.0);
    assert_true(rc < 0);
    assert_non_null(strstr(dose_last_error(bare), "table"));
    /* given its table again, it goes on as the model it came from */
    assert_int_equal(dose_set_cam_table(bare, phi, lift, ROWS, work, 3 * ROWS), DOSE_OK);
    assert_int_equal(dose_snapshot_restore(bare, a, size), DOSE_OK);
    assert_int_equal(dose_step(bare, 1e-3, 1.0), DOSE_OK);
    assert_int_equal(dose_step(c, 1e-3, 1.0), DOSE_OK);
    dose_state_t sc = new_state(), sb = new_state();
    assert_int_equal(dose_get_state(c, &sc), DOSE_OK);
    assert_int_equal(dose_get_state(bare, &sb), DOSE_OK);
    assert_memory_equal(&sc, &sb, sizeof sc);
    dose_model_free(c), dose_model_free(bare);
    free(a), free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_carried_ticks_agree_with_restarts_and_one_call),
        cmocka_unit_test(test_events_are_taken_in_their_tick),
        cmocka_unit_test(test_what_restarts_and_what_carries_on),
        cmocka_unit_test(test_carried_tick_keeps_the_budget),
        cmocka_unit_test(test_carried_ticks_keep_the_clock_exact),
        cmocka_unit_test(test_same_calls_same_results),
        cmocka_unit_test(test_snapshot_replays_bit_for_bit),
        cmocka_unit_test(test_snapshot_leaves_out_the_callers_recorder_and_tables),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

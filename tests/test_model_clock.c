/* The model's clock after months and years of uptime (docs/api.md, "Model time"): 1 ms
 * dose_step ticks from t = 1e9 s (32 years) and cycles from t = 1e12 s give the figures of the
 * same runs from t = 0, with the public time the double nearest the exact time. */
#include <float.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

#include "dose.h"

#define TICK 1e-3
#define TICKS 3000 /* 3 s: two hydraulic cycles, five cam revolutions, every kind of event */

/* The state as dose_set_state takes it: the default initial state at time t0. */
static void start_at(dose_model_t *m, double t0)
{
    dose_state_t s = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    s.t = t0;
    assert_int_equal(dose_set_state(m, &s), DOSE_OK);
}

/* The built-in schedule ticked by a controller: u = 1 until AT_TOP, 0 until AT_BOTTOM (the
 * hydraulic drive), or u = 1 throughout (the cam drive turns on). */
static void tick(dose_model_t *m, int drive, int ticks, dose_state_t *s)
{
    double u = 1.0;
    for (int k = 0; k < ticks; k++) {
        int rc = dose_step(m, TICK, u);
        if (rc != DOSE_OK) fail_msg("tick %d: %s (%s)", k, dose_strerror(rc), dose_last_error(m));
        assert_int_equal(dose_get_state(m, s), DOSE_OK);
        if (drive == DOSE_DRIVE_HYDRAULIC && s->mode == DOSE_MODE_AT_TOP) u = 0.0;
        if (drive == DOSE_DRIVE_HYDRAULIC && s->mode == DOSE_MODE_AT_BOTTOM) u = 1.0;
    }
}

/* Relative 1e-12 (with the quantity's own scale as the floor): the integration is the same, so
 * only round-off separates the two runs (in practice they agree to the last bit). */
static void assert_same_state(const dose_state_t *a, const dose_state_t *b)
{
    assert_int_equal(a->mode, b->mode);
    assert_close_at(a->phi, b->phi, 1e-12, 1.0, "phi", __FILE__, __LINE__);
    assert_close_at(a->omega, b->omega, 1e-12, 1.0, "omega", __FILE__, __LINE__);
    assert_close_at(a->x, b->x, 1e-12, 1e-3, "x", __FILE__, __LINE__);
    assert_close_at(a->v, b->v, 1e-12, 1e-3, "v", __FILE__, __LINE__);
    assert_close_at(a->p_pow, b->p_pow, 1e-12, 1e5, "p_pow", __FILE__, __LINE__);
    assert_close_at(a->p_disp, b->p_disp, 1e-12, 1e5, "p_disp", __FILE__, __LINE__);
    assert_close_at(a->v_out, b->v_out, 1e-12, 1e-6, "v_out", __FILE__, __LINE__);
    assert_close_at(a->v_in, b->v_in, 1e-12, 1e-6, "v_in", __FILE__, __LINE__);
    assert_close_at(a->e_motor, b->e_motor, 1e-12, 1.0, "e_motor", __FILE__, __LINE__);
}

/* 3000 ticks of 1 ms from t = 1e9 s end exactly 3 s later (one ulp of 1e9, 1.2e-7 s; summing
 * the rounded t + dt would drift by 4.8e-8 s per tick, 1.4e-4 s in all) in the state the same
 * ticks reach from t = 0. */
static void test_ticks_after_32_years(void **state)
{
    (void)state;
    const double t0 = 1e9;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *fresh = dose_model_new(drive), *old = dose_model_new(drive);
        dose_state_t a = new_state(), b = new_state();
        start_at(old, t0);
        tick(fresh, drive, TICKS, &a);
        tick(old, drive, TICKS, &b);
        assert_true(a.t == TICKS * TICK);
        if (!(fabs(b.t - (t0 + TICKS * TICK)) <= t0 * DBL_EPSILON))
            fail_msg("drive %d: t = %.17g after %d ticks from %g", drive, b.t, TICKS, t0);
        assert_same_state(&a, &b);
        dose_model_free(fresh);
        dose_model_free(old);
    }
}

/* Cycles started at t = 1e12 s (31700 years) have the figures of the same cycles from t = 0:
 * the durations too, measured on the run's own clock (at 1e12 s a double resolves 1.2e-4 s),
 * to 1e-12; t_start is the start's public time. */
static void test_cycles_at_1e12_s(void **state)
{
    (void)state;
    const double t0 = 1e12;
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *fresh = dose_model_new(drive), *old = dose_model_new(drive);
        start_at(old, t0);
        for (int k = 0; k < 2; k++) {
            dose_cycle_t a = new_cycle(), b = new_cycle();
            run_cycles(fresh, 1, &a);
            run_cycles(old, 1, &b);
            if (k == 0) {
                assert_true(a.t_start == 0.0);
                assert_true(b.t_start == t0);
            } else {
                assert_true(fabs(b.t_start - (t0 + a.t_start)) <= t0 * DBL_EPSILON);
            }
            assert_int_equal(a.flags, b.flags);
            assert_close(b.duration, a.duration, 1e-12);
            assert_close(b.forward_duration, a.forward_duration, 1e-12);
            assert_close(b.v_delivered, a.v_delivered, 1e-12);
            assert_close(b.v_intake, a.v_intake, 1e-12);
            assert_close(b.p_disp_max, a.p_disp_max, 1e-12);
            assert_close(b.p_disp_min, a.p_disp_min, 1e-12);
            assert_close_at(b.p_pow_max, a.p_pow_max, 1e-12, 1e5, "p_pow_max", __FILE__, __LINE__);
            assert_close(b.omega_max, a.omega_max, 1e-12);
            assert_close(b.e_motor, a.e_motor, 1e-12);
            assert_close(b.mean_power, a.mean_power, 1e-12);
            assert_true(b.nevents == a.nevents);
        }
        dose_model_free(fresh);
        dose_model_free(old);
    }
}

struct grid {
    double first, last;
    int count, on_grid;
    double interval;
};

static int on_grid(const dose_sample_t *s, void *user)
{
    struct grid *g = user;
    double k = round(s->t / g->interval);
    if (g->count == 0) g->first = s->t;
    g->count++;
    /* the grid's samples are on it to an ulp of t (the others: the run's start, events) */
    if (fabs(s->t - k * g->interval) <= 2.0 * fabs(s->t) * DBL_EPSILON) g->on_grid++, g->last = s->t;
    return 0;
}

/* The observer's grid k * interval is one of public time at 1e9 s too. */
static void test_observer_grid_after_32_years(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    struct grid g = {0.0, 0.0, 0, 0, 1e-2};
    start_at(m, 1e9 + 0.005);
    assert_int_equal(dose_set_observer(m, on_grid, &g, g.interval), DOSE_OK);
    assert_int_equal(dose_step(m, 0.1, 0.0), DOSE_OK);
    assert_int_equal(g.on_grid, 10); /* 1e9 + 0.01, ..., 1e9 + 0.1 */
    assert_true(g.first == 1e9 + 0.005); /* the start */
    assert_true(fabs(g.last - (1e9 + 0.1)) <= 1e9 * DBL_EPSILON);
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ticks_after_32_years),
        cmocka_unit_test(test_cycles_at_1e12_s),
        cmocka_unit_test(test_observer_grid_after_32_years),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

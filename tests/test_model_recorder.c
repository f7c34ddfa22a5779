/* dose_set_recorder: the samples in caller memory against an observer's, a tiny buffer drained
 * at every DOSE_FULL against one large enough, the envelope against the record of every step,
 * and refused recorders. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

/* Samples, and their envelope, as a growing record the test keeps. */
typedef struct record {
    dose_sample_t *samples, *lo, *hi;
    size_t n, cap;
} record_t;

static void record_add(record_t *r, const dose_sample_t *s, const dose_sample_t *lo, const dose_sample_t *hi)
{
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 1024;
        r->samples = realloc(r->samples, r->cap * sizeof *r->samples);
        r->lo = realloc(r->lo, r->cap * sizeof *r->lo);
        r->hi = realloc(r->hi, r->cap * sizeof *r->hi);
        assert_non_null(r->samples);
        assert_non_null(r->lo);
        assert_non_null(r->hi);
    }
    r->samples[r->n] = *s;
    if (lo != NULL) r->lo[r->n] = *lo, r->hi[r->n] = *hi;
    r->n++;
}

static void record_free(record_t *r)
{
    free(r->samples), free(r->lo), free(r->hi);
    memset(r, 0, sizeof *r);
}

static int keep_sample(const dose_sample_t *s, void *user)
{
    record_add(user, s, NULL, NULL);
    return 0;
}

/* What a run writes into a recorder of `capacity` samples, drained into *out at every DOSE_FULL
 * and at the end: `cycles` cycles, or (cycles = 0) one dose_step of 0.8 s at u = 1. */
static void record_run(int drive, double interval, size_t capacity, int cycles, record_t *out, dose_cycle_t *last)
{
    dose_model_t *m = dose_model_new(drive);
    dose_sample_t *samples = calloc(capacity, sizeof *samples), *lo = calloc(capacity, sizeof *lo),
                  *hi = calloc(capacity, sizeof *hi);
    assert_non_null(samples);
    assert_non_null(lo);
    assert_non_null(hi);
    dose_recorder_t rec = {sizeof rec, sizeof(dose_sample_t), interval, samples, lo, hi, capacity, 0, 0};
    assert_int_equal(dose_set_recorder(m, &rec), DOSE_OK);
    uint64_t written = 0;
    for (int k = 0; k < (cycles > 0 ? cycles : 1); k++) {
        int rc;
        do {
            dose_cycle_t c = new_cycle();
            rc = cycles > 0 ? dose_run_cycle(m, &c) : dose_step(m, 0.8, 1.0);
            assert_true(rc == DOSE_OK || rc == DOSE_FULL);
            if (rc == DOSE_FULL) assert_true(rec.count + 2 > capacity); /* full: no room for an event */
            assert_true(rec.count <= capacity);
            for (size_t i = 0; i < rec.count; i++) record_add(out, &samples[i], &lo[i], &hi[i]);
            written += rec.count;
            rec.count = 0;
            if (last != NULL) *last = c;
        } while (rc == DOSE_FULL);
    }
    assert_int_equal(rec.total, written);
    dose_model_free(m);
    free(samples), free(lo), free(hi);
}

static void assert_same_records(const record_t *a, const record_t *b)
{
    assert_int_equal(a->n, b->n);
    assert_memory_equal(a->samples, b->samples, a->n * sizeof *a->samples);
    assert_memory_equal(a->lo, b->lo, a->n * sizeof *a->lo);
    assert_memory_equal(a->hi, b->hi, a->n * sizeof *a->hi);
}

/* Drained at every DOSE_FULL, two places or seven give exactly the samples, envelopes and cycle
 * figures of one buffer large enough for the whole run: nothing lost, repeated or changed. */
static void test_tiny_buffer_gives_the_large_buffers_samples(void **state)
{
    (void)state;
    const double intervals[] = {5e-4, 0.0};
    for (int drive = 0; drive <= 1; drive++)
        for (int k = 0; k < 2; k++)
            for (int cycles = 0; cycles <= 2; cycles += 2) {
                record_t big = {0}, tiny = {0}, seven = {0};
                dose_cycle_t c_big = new_cycle(), c_tiny = new_cycle();
                record_run(drive, intervals[k], 1u << 20, cycles, &big, &c_big);
                record_run(drive, intervals[k], 2, cycles, &tiny, &c_tiny);
                record_run(drive, intervals[k], 7, cycles, &seven, NULL);
                assert_true(big.n > 100);
                assert_same_records(&big, &tiny);
                assert_same_records(&big, &seven);
                if (cycles > 0) assert_memory_equal(&c_big, &c_tiny, sizeof c_big);
                record_free(&big), record_free(&tiny), record_free(&seven);
            }
}

/* The recorder is given the very samples an observer of the same interval sees. */
static void test_recorder_records_the_observers_samples(void **state)
{
    (void)state;
    for (int drive = 0; drive <= 1; drive++) {
        record_t seen = {0}, recorded = {0};
        dose_model_t *m = dose_model_new(drive);
        assert_int_equal(dose_set_observer(m, keep_sample, &seen, 1e-4), DOSE_OK);
        dose_cycle_t c = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        dose_model_free(m);
        record_run(drive, 1e-4, 1u << 20, 2, &recorded, NULL);
        assert_int_equal(seen.n, recorded.n);
        assert_memory_equal(seen.samples, recorded.samples, seen.n * sizeof *seen.samples);
        record_free(&seen), record_free(&recorded);
    }
}

/* A sample's derived members agree with the trajectory its states trace: on the cam drive (whose
 * sample reuses the right-hand side's terms) the shaft's balance J dw/dt = drive - load - b w, the
 * follower's v = dx/dt and the delivery flow dV_out/dt, each derivative a central difference over
 * the neighbouring grid samples of one segment. The difference's own error (and the kinks at the
 * valves' switches) leaves a few samples off: nearly all must agree to 0.01% of the largest drive
 * torque (the balance; measured: 1.4e-5 at most) and 0.1% of the largest speed and flow. */
static void test_cam_samples_agree_with_their_trajectory(void **state)
{
    (void)state;
    const double interval = 1e-5;
    record_t r = {0};
    record_run(DOSE_DRIVE_CAM, interval, 1u << 20, 1, &r, NULL);
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    double motor_inertia, ratio, shaft_inertia, viscous;
    assert_int_equal(dose_get(m, "motor.inertia", &motor_inertia), DOSE_OK);
    assert_int_equal(dose_get(m, "gear.ratio", &ratio), DOSE_OK);
    assert_int_equal(dose_get(m, "shaft.inertia", &shaft_inertia), DOSE_OK);
    assert_int_equal(dose_get(m, "shaft.viscous_friction", &viscous), DOSE_OK);
    dose_model_free(m);
    const double inertia = motor_inertia * ratio * ratio + shaft_inertia;
    double torque_scale = 0.0, speed_scale = 0.0, flow_scale = 0.0;
    for (size_t k = 0; k < r.n; k++) {
        torque_scale = fmax(torque_scale, fabs(r.samples[k].drive_torque));
        speed_scale = fmax(speed_scale, fabs(r.samples[k].v));
        flow_scale = fmax(flow_scale, fabs(r.samples[k].q_delivery));
    }
    assert_true(torque_scale > 0.0 && speed_scale > 0.0 && flow_scale > 0.0);
    size_t checked = 0, shaft_ok = 0, follower_ok = 0, flow_ok = 0;
    for (size_t k = 1; k + 1 < r.n; k++) {
        const dose_sample_t *a = &r.samples[k - 1], *s = &r.samples[k], *b = &r.samples[k + 1];
        const double dt = b->t - a->t;
        /* grid neighbours of one segment, the shaft turning */
        if (fabs(dt - 2.0 * interval) > 1e-3 * interval || a->mode != s->mode || b->mode != s->mode) continue;
        if (s->mode == DOSE_MODE_STUCK) continue;
        checked++;
        const double shaft =
            inertia * (b->omega - a->omega) / dt - (s->drive_torque - s->load_torque - viscous * s->omega);
        shaft_ok += fabs(shaft) <= 1e-4 * torque_scale;
        follower_ok += fabs((b->x - a->x) / dt - s->v) <= 1e-3 * speed_scale;
        flow_ok += fabs((b->v_out - a->v_out) / dt - s->q_delivery) <= 1e-3 * flow_scale;
    }
    assert_true(checked > r.n / 2);
    assert_true(shaft_ok >= 0.99 * (double)checked);
    assert_true(follower_ok >= 0.99 * (double)checked);
    assert_true(flow_ok >= 0.99 * (double)checked);
    record_free(&r);
}

/* The envelope of a coarse grid holds every point of the record of every step, so its peaks are
 * those of that record or, where a grid point on the interpolant rises above the steps' ends,
 * a little beyond (and inside the cycle's own extremes, taken on the interpolant too); each
 * sample lies within its envelope, which covers the time since the sample before. */
static void test_envelope_keeps_every_peak(void **state)
{
    (void)state;
    for (int drive = 0; drive <= 1; drive++) {
        record_t every = {0}, coarse = {0};
        dose_cycle_t c = new_cycle();
        record_run(drive, 0.0, 1u << 20, 1, &every, NULL);
        record_run(drive, 5e-3, 1u << 20, 1, &coarse, &c);
        double q_true = -HUGE_VAL, q_env = -HUGE_VAL, q_grid = -HUGE_VAL, p_env = -HUGE_VAL, p_low = HUGE_VAL;
        for (size_t i = 0; i < every.n; i++) q_true = fmax(q_true, every.samples[i].q_supply);
        for (size_t i = 0; i < coarse.n; i++) {
            const dose_sample_t *s = &coarse.samples[i], *lo = &coarse.lo[i], *hi = &coarse.hi[i];
            assert_true(lo->q_supply <= s->q_supply && s->q_supply <= hi->q_supply);
            assert_true(lo->p_disp <= s->p_disp && s->p_disp <= hi->p_disp);
            assert_true(lo->t <= s->t && hi->t == s->t);
            if (i > 0) assert_true(lo->t >= coarse.samples[i - 1].t);
            q_env = fmax(q_env, hi->q_supply), q_grid = fmax(q_grid, s->q_supply);
            p_env = fmax(p_env, hi->p_disp), p_low = fmin(p_low, lo->p_disp);
        }
        /* every step's end is in the envelope, and beyond them only grid points of the interpolant */
        assert_true(q_env >= q_true);
        assert_true(q_env <= q_true * (1.0 + 1e-2));
        assert_true(q_grid < 0.9 * q_true || drive == DOSE_DRIVE_CAM); /* the grid alone misses the peak */
        /* the cycle's own extremes are taken on the interpolant inside the steps as well */
        const double span = c.p_disp_max - c.p_disp_min;
        assert_true(p_env <= c.p_disp_max && p_env >= c.p_disp_max - 1e-4 * span);
        assert_true(p_low >= c.p_disp_min && p_low <= c.p_disp_min + 1e-4 * span);
        record_free(&every), record_free(&coarse);
    }
}

/* A run that finds the arrays full changes nothing; a recorder's bad fields are refused by name;
 * dose_run_for does not run with one; a suspended run is abandoned when the model changes. */
static void test_full_and_refused_recorders(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_sample_t samples[4], lo[4], hi[4];
    dose_recorder_t rec = {sizeof rec, sizeof(dose_sample_t), 1e-3, samples, NULL, NULL, 4, 4, 0};
    assert_int_equal(dose_set_recorder(m, &rec), DOSE_OK);
    dose_state_t before = new_state(), after = new_state();
    assert_int_equal(dose_get_state(m, &before), DOSE_OK);
    assert_int_equal(dose_run_cycle(m, NULL), DOSE_FULL);
    assert_int_equal(dose_step(m, 0.1, 1.0), DOSE_FULL);
    assert_int_equal(dose_get_state(m, &after), DOSE_OK);
    assert_memory_equal(&before, &after, sizeof before);
    dose_cycle_run_t run;
    memset(&run, 0, sizeof run);
    run.size = sizeof run;
    assert_int_equal(dose_run_for(m, 0.1, &run, NULL, NULL), DOSE_ESTATE);
    assert_non_null(strstr(dose_last_error(m), "recorder"));

    /* suspended mid-cycle, then a parameter changes: the next cycle is a new one, from the
     * suspended run's last step boundary */
    rec.count = 0;
    assert_int_equal(dose_run_cycle(m, NULL), DOSE_FULL);
    set_or_fail(m, "line.delivery_pressure", get_or_fail(m, "line.delivery_pressure") * 1.01);
    rec.count = 0;
    dose_cycle_t c = new_cycle();
    int rc;
    while ((rc = dose_run_cycle(m, &c)) == DOSE_FULL) rec.count = 0;
    assert_int_equal(rc, DOSE_OK);
    assert_true(c.t_start > 0.0 && c.duration > 1.0);

    const dose_recorder_t good = {sizeof rec, sizeof(dose_sample_t), 1e-3, samples, lo, hi, 4, 0, 0};
    dose_recorder_t bad = good;
    bad.size = 8;
    assert_int_equal(dose_set_recorder(m, &bad), DOSE_EINVAL);
    bad = good, bad.sample_size = 4;
    assert_int_equal(dose_set_recorder(m, &bad), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "sample_size"));
    bad = good, bad.capacity = 1;
    assert_int_equal(dose_set_recorder(m, &bad), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "capacity"));
    bad = good, bad.interval = -1.0;
    assert_int_equal(dose_set_recorder(m, &bad), DOSE_EINVAL);
    bad = good, bad.interval = (double)NAN;
    assert_int_equal(dose_set_recorder(m, &bad), DOSE_EINVAL);
    bad = good, bad.hi = NULL;
    assert_int_equal(dose_set_recorder(m, &bad), DOSE_EINVAL);
    bad = good, bad.samples = NULL;
    assert_int_equal(dose_set_recorder(m, &bad), DOSE_EINVAL);
    /* a field spoiled after dose_set_recorder is refused by the run, which changes nothing */
    assert_int_equal(dose_get_state(m, &before), DOSE_OK);
    rec.count = 9;
    assert_int_equal(dose_run_cycle(m, NULL), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "count"));
    assert_int_equal(dose_get_state(m, &after), DOSE_OK);
    assert_memory_equal(&before, &after, sizeof before);
    assert_int_equal(dose_set_recorder(m, NULL), DOSE_OK);
    assert_int_equal(dose_run_cycle(m, NULL), DOSE_OK);
    assert_int_equal(dose_set_recorder(NULL, &rec), DOSE_EINVAL);
    dose_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tiny_buffer_gives_the_large_buffers_samples),
        cmocka_unit_test(test_recorder_records_the_observers_samples),
        cmocka_unit_test(test_cam_samples_agree_with_their_trajectory),
        cmocka_unit_test(test_envelope_keeps_every_peak),
        cmocka_unit_test(test_full_and_refused_recorders),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The busy guard (docs/api.md, "The error contract"): inside a hook or observer, every call that
 * changes or runs the same model returns DOSE_EMISUSE and changes nothing, and dose_model_free is
 * deferred to the end of the running call. Each call is made from an observer, a motor hook and
 * a cam hook, on both drives where the hook exists. */
#include <stdlib.h>
#include <string.h>

#include "dose.h"
#include "model_fixtures.h"
#include "test_util.h"

enum { CALL_SET, CALL_SET_STRING, CALL_RESET, CALL_SET_STATE, CALL_STEP, CALL_RUN_CYCLE, CALL_SET_MOTOR,
       CALL_SET_CAM, CALL_SET_OBSERVER, CALL_SET_PROGRESS, CALL_SNAPSHOT_SAVE, CALL_SNAPSHOT_RESTORE, N_CALLS };

typedef struct probe {
    dose_model_t *m;
    int call;         /* which call the callback makes, once */
    int made;
    int rc;           /* what it returned */
    dose_state_t before, after;
    double stroke_after;
    int free_inside;  /* call dose_model_free instead */
} probe_t;

static int progress_fn(double t, uint64_t steps, void *user)
{
    (void)t, (void)steps, (void)user;
    return 0;
}

static double kloss_like(double omega_m, void *user)
{
    (void)user;
    return 5.0 * (157.0 - omega_m) / 157.0;
}

static int make_call(probe_t *p)
{
    dose_model_t *m = p->m;
    dose_state_t s = p->before;
    dose_cycle_t c = new_cycle();
    switch (p->call) {
    case CALL_SET: return dose_set(m, "plunger.stroke", 0.01);
    case CALL_SET_STRING: return dose_set_string(m, "plunger.stroke", "0.01");
    case CALL_RESET: return dose_reset(m);
    case CALL_SET_STATE: return dose_set_state(m, &s);
    case CALL_STEP: return dose_step(m, 1e-3, 1.0);
    case CALL_RUN_CYCLE: return dose_run_cycle(m, &c);
    case CALL_SET_MOTOR: return dose_set_motor(m, kloss_like, NULL);
    case CALL_SET_CAM: return dose_set_cam(m, NULL, NULL);
    case CALL_SET_OBSERVER: return dose_set_observer(m, NULL, NULL, 0.0);
    case CALL_SET_PROGRESS: return dose_set_progress(m, progress_fn, NULL, 10);
    default: break;
    }
    /* a snapshot: saving one mid-run, or restoring a good one (of a fresh model of the drive) */
    size_t size = dose_snapshot_size();
    void *buf = malloc(size);
    dose_model_t *fresh = dose_model_new(dose_model_drive(m));
    assert_non_null(buf);
    assert_non_null(fresh);
    assert_int_equal(dose_snapshot_save(fresh, buf, size), DOSE_OK);
    int rc = p->call == CALL_SNAPSHOT_SAVE ? dose_snapshot_save(m, buf, size) : dose_snapshot_restore(m, buf, size);
    dose_model_free(fresh);
    free(buf);
    return rc;
}

static void probe_inside(probe_t *p)
{
    if (p->made) return;
    p->made = 1;
    if (p->free_inside) {
        dose_model_free(p->m); /* deferred: the model must stay usable until the run returns */
        return;
    }
    p->before = new_state();
    dose_get_state(p->m, &p->before);
    p->rc = make_call(p);
    p->after = new_state();
    dose_get_state(p->m, &p->after);
    double stroke = 0.0;
    dose_get(p->m, "plunger.stroke", &stroke);
    p->stroke_after = stroke;
}

static int observer(const dose_sample_t *s, void *user)
{
    probe_t *p = user;
    if (s->t > 0.0) probe_inside(p);
    return 0;
}

static double motor_hook(double omega_m, void *user)
{
    probe_t *p = user;
    probe_inside(p);
    return 2.0 * 5.7 * (157.08 - omega_m) * 0.3 * 157.08 /
           ((157.08 - omega_m) * (157.08 - omega_m) + 0.09 * 157.08 * 157.08);
}

static int cam_hook(double phi, double s[3], void *user)
{
    probe_t *p = user;
    probe_inside(p);
    double h = 0.01;
    s[0] = 0.5 * h * (1.0 - cos(phi)), s[1] = 0.5 * h * sin(phi), s[2] = 0.5 * h * cos(phi);
    return 0;
}

enum { FROM_OBSERVER, FROM_MOTOR, FROM_CAM };

/* A model whose callback of that kind probes p during a run. */
static dose_model_t *model_probing(int drive, int from, probe_t *p)
{
    dose_model_t *m = dose_model_new(drive);
    assert_non_null(m);
    p->m = m;
    if (from == FROM_OBSERVER) assert_int_equal(dose_set_observer(m, observer, p, 0.0), DOSE_OK);
    if (from == FROM_MOTOR) assert_int_equal(dose_set_motor(m, motor_hook, p), DOSE_OK);
    if (from == FROM_CAM) {
        p->made = 1; /* not while the law is set: the hook is evaluated there already */
        assert_int_equal(dose_set_cam(m, cam_hook, p), DOSE_OK);
        assert_int_equal(dose_set_string(m, "cam.law", "user"), DOSE_OK);
        p->made = 0;
    }
    return m;
}

static void test_every_changing_call_inside_is_refused_and_changes_nothing(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++)
        for (int from = FROM_OBSERVER; from <= FROM_CAM; from++) {
            if (from == FROM_CAM && drive != DOSE_DRIVE_CAM) continue;
            for (int call = 0; call < N_CALLS; call++) {
                probe_t p;
                memset(&p, 0, sizeof p);
                p.call = call;
                dose_model_t *m = model_probing(drive, from, &p);
                double stroke0 = 0.0;
                dose_get(m, "plunger.stroke", &stroke0);
                assert_int_equal(dose_step(m, 2e-3, 1.0), DOSE_OK);
                assert_true(p.made);
                if (p.rc != DOSE_EMISUSE)
                    fail_msg("drive %d, callback %d, call %d returned %d inside, not DOSE_EMISUSE", drive, from, call, p.rc);
                assert_memory_equal(&p.before, &p.after, sizeof p.before);
                assert_true(p.stroke_after == stroke0);
                /* the run went on from the state the hook saw: 2 ms of model time */
                dose_state_t s = new_state();
                dose_get_state(m, &s);
                assert_close(s.t, 2e-3, 1e-12);
                /* outside the run, the same call works again */
                p.before = s;
                assert_true(make_call(&p) >= 0);
                dose_model_free(m);
            }
        }
}

static void test_a_refused_call_keeps_the_runs_message(void **state)
{
    (void)state;
    probe_t p;
    memset(&p, 0, sizeof p);
    p.call = CALL_RESET;
    dose_model_t *m = model_probing(DOSE_DRIVE_HYDRAULIC, FROM_OBSERVER, &p);
    assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_OK);
    assert_int_equal(p.rc, DOSE_EMISUSE);
    assert_string_equal(dose_last_error(m), "");
    assert_string_equal(dose_strerror(DOSE_EMISUSE), "called from inside a hook or observer of the same model");
    dose_model_free(m);
}

/* Freed from inside: the run finishes on the model (ASan and valgrind see a use after free if
 * it did not) and the free happens when the call returns (a leak if it did not). */
static void test_free_inside_is_deferred_to_the_end_of_the_call(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++)
        for (int from = FROM_OBSERVER; from <= FROM_CAM; from++) {
            if (from == FROM_CAM && drive != DOSE_DRIVE_CAM) continue;
            probe_t p;
            memset(&p, 0, sizeof p);
            p.free_inside = 1;
            dose_model_t *m = model_probing(drive, from, &p);
            dose_cycle_t c = new_cycle();
            assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
            assert_true(p.made);
            assert_true(c.duration > 0.0 && c.v_delivered > 0.0);
        }
}

/* dose_get_sample evaluates the hooks too: a free from there is deferred to its end. */
static void test_free_inside_a_sample_is_deferred(void **state)
{
    (void)state;
    probe_t p;
    memset(&p, 0, sizeof p);
    p.free_inside = 1;
    dose_model_t *m = model_probing(DOSE_DRIVE_HYDRAULIC, FROM_MOTOR, &p);
    dose_sample_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    assert_int_equal(dose_get_sample(m, &s), DOSE_OK);
    assert_true(p.made);
    assert_true(s.omega > 0.0 && s.t == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_changing_call_inside_is_refused_and_changes_nothing),
        cmocka_unit_test(test_a_refused_call_keeps_the_runs_message),
        cmocka_unit_test(test_free_inside_is_deferred_to_the_end_of_the_call),
        cmocka_unit_test(test_free_inside_a_sample_is_deferred),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

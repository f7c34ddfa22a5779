/* Stopping runs (docs/api.md, "The error contract"): dose_interrupt from a hook or another thread,
 * the progress callback, and the two step budgets (solver.max_steps for a cycle,
 * solver.max_steps_per_tick for a dose_step). Each stop leaves a consistent state that a later
 * call goes on from. The threaded test also runs under ThreadSanitizer (make check-tsan). */
#include <pthread.h>
#include <string.h>
#include <time.h>

#include "dose.h"
#include "model_fixtures.h"
#include "test_util.h"

static int state_is_finite(const dose_state_t *s)
{
    return isfinite(s->t) && isfinite(s->phi) && isfinite(s->omega) && isfinite(s->x) && isfinite(s->v) &&
           isfinite(s->p_pow) && isfinite(s->p_disp) && isfinite(s->v_out) && isfinite(s->v_in) && isfinite(s->e_motor);
}

/* The stopped model goes on: another call from its state succeeds and moves time on. */
static void assert_resumable(dose_model_t *m)
{
    dose_state_t s = new_state(), after = new_state();
    assert_int_equal(dose_get_state(m, &s), DOSE_OK);
    assert_true(state_is_finite(&s));
    assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_OK);
    assert_int_equal(dose_get_state(m, &after), DOSE_OK);
    assert_close(after.t, s.t + 1e-3, 1e-9);
}

typedef struct counter {
    dose_model_t *m;
    int calls, stop_at;
    uint64_t last_steps;
    int steps_went_back;
} counter_t;

static int interrupting_observer(const dose_sample_t *s, void *user)
{
    counter_t *c = user;
    if (s->t > 0.0 && ++c->calls == c->stop_at) dose_interrupt(c->m);
    return 0;
}

static void test_an_interrupt_from_an_observer_stops_at_the_next_step(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++) {
        dose_model_t *m = dose_model_new(drive);
        set_or_fail(m, "solver.max_steps_per_tick", 1e12);
        counter_t c = {m, 0, 50, 0, 0};
        assert_int_equal(dose_set_observer(m, interrupting_observer, &c, 0.0), DOSE_OK);
        assert_int_equal(dose_step(m, 1e300, 1.0), DOSE_EINTERRUPTED); /* without it: for hours */
        assert_non_null(strstr(dose_last_error(m), "interrupted"));
        assert_true(c.calls >= 50 && c.calls <= 53); /* the steps of one boundary's events */
        assert_int_equal(dose_set_observer(m, NULL, NULL, 0.0), DOSE_OK);
        assert_resumable(m);
        dose_model_free(m);
    }
}

static void test_an_interrupt_between_runs_is_dropped(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_interrupt(m);
    assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_OK);
    dose_interrupt(NULL); /* ignored */
    dose_model_free(m);
}

static void test_an_interrupted_cycle_keeps_its_figures_so_far(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    counter_t c = {m, 0, 200, 0, 0};
    assert_int_equal(dose_set_observer(m, interrupting_observer, &c, 0.0), DOSE_OK);
    dose_cycle_t cycle = new_cycle();
    assert_int_equal(dose_run_cycle(m, &cycle), DOSE_EINTERRUPTED);
    dose_state_t s = new_state();
    dose_get_state(m, &s);
    assert_true(cycle.duration > 0.0);
    assert_close(cycle.duration, s.t, 1e-12);
    assert_true(cycle.nsteps > 0 && (cycle.flags & DOSE_FLAG_STALLED) == 0);
    assert_int_equal(dose_set_observer(m, NULL, NULL, 0.0), DOSE_OK);
    dose_cycle_t next = new_cycle();
    assert_int_equal(dose_run_cycle(m, &next), DOSE_OK); /* the rest of it, then a whole cycle */
    dose_model_free(m);
}

typedef struct interrupter {
    dose_model_t *m;
    int started;    /* the run's progress callback has been called: the run is in progress */
    pthread_mutex_t lock;
} interrupter_t;

static int note_started(double t, uint64_t steps, void *user)
{
    (void)t, (void)steps;
    interrupter_t *it = user;
    pthread_mutex_lock(&it->lock);
    it->started = 1;
    pthread_mutex_unlock(&it->lock);
    return 0;
}

static void *interrupt_when_started(void *arg)
{
    interrupter_t *it = arg;
    for (;;) {
        pthread_mutex_lock(&it->lock);
        int started = it->started;
        pthread_mutex_unlock(&it->lock);
        if (started) break;
        struct timespec pause = {0, 1000000};
        nanosleep(&pause, NULL);
    }
    dose_interrupt(it->m); /* while the run goes on in the other thread */
    return NULL;
}

static void test_an_interrupt_from_another_thread(void **state)
{
    (void)state;
    for (int drive = 0; drive < 2; drive++) {
        dose_model_t *m = dose_model_new(drive);
        set_or_fail(m, "solver.max_steps_per_tick", 1e12);
        interrupter_t it;
        it.m = m, it.started = 0;
        pthread_mutex_init(&it.lock, NULL);
        assert_int_equal(dose_set_progress(m, note_started, &it, 100), DOSE_OK);
        pthread_t thread;
        assert_int_equal(pthread_create(&thread, NULL, interrupt_when_started, &it), 0);
        assert_int_equal(dose_step(m, 1e300, 1.0), DOSE_EINTERRUPTED);
        pthread_join(thread, NULL);
        pthread_mutex_destroy(&it.lock);
        assert_int_equal(dose_set_progress(m, NULL, NULL, 0), DOSE_OK);
        assert_resumable(m);
        dose_model_free(m);
    }
}

static int counting_progress(double t, uint64_t steps, void *user)
{
    counter_t *c = user;
    (void)t;
    if (steps < c->last_steps) c->steps_went_back = 1;
    c->last_steps = steps;
    return ++c->calls == c->stop_at;
}

static void test_the_progress_callback_sees_every_so_many_steps_and_can_stop(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    assert_int_equal(dose_set_progress(m, counting_progress, NULL, 0), DOSE_EINVAL);
    counter_t c = {m, 0, -1, 0, 0};
    assert_int_equal(dose_set_progress(m, counting_progress, &c, 50), DOSE_OK);
    dose_cycle_t cycle = new_cycle();
    assert_int_equal(dose_run_cycle(m, &cycle), DOSE_OK);
    /* at most one call per 50 steps plus one per event, at least one per 50 steps */
    assert_true((uint64_t)c.calls <= cycle.nsteps / 50 + cycle.nevents + 1);
    assert_true((uint64_t)c.calls >= cycle.nsteps / 50);
    assert_false(c.steps_went_back);
    /* nonzero stops the run as dose_interrupt does */
    counter_t stop = {m, 0, 3, 0, 0};
    assert_int_equal(dose_set_progress(m, counting_progress, &stop, 50), DOSE_OK);
    assert_int_equal(dose_run_cycle(m, &cycle), DOSE_EINTERRUPTED);
    assert_non_null(strstr(dose_last_error(m), "progress callback"));
    assert_int_equal(stop.calls, 3);
    assert_int_equal(dose_set_progress(m, NULL, NULL, 0), DOSE_OK);
    assert_resumable(m);
    dose_model_free(m);
}

static void test_a_dose_step_has_its_own_budget(void **state)
{
    (void)state;
    int index = dose_param_find("solver.max_steps_per_tick");
    assert_true(index >= 0);
    double budget = 0.0, cycle_budget = 0.0;
    assert_int_equal(dose_param_default(index, DOSE_DRIVE_CAM, &budget), DOSE_OK);
    assert_true(budget == 1e5);
    assert_int_equal(dose_param_default(dose_param_find("solver.max_steps"), DOSE_DRIVE_CAM, &cycle_budget), DOSE_OK);
    assert_true(cycle_budget == 1e7);
    for (int drive = 0; drive < 2; drive++) {
        dose_model_t *m = dose_model_new(drive);
        /* a runaway call ends at the per-call budget, not the cycle's 1e7 */
        set_or_fail(m, "solver.max_steps_per_tick", 2000);
        assert_int_equal(dose_step(m, 1e300, 1.0), DOSE_EMAXSTEPS);
        assert_non_null(strstr(dose_last_error(m), "solver.max_steps_per_tick = 2000 reached"));
        dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
        dose_get_stats(m, &st);
        assert_true(st.nsteps == 2000);
        assert_resumable(m);
        /* the cycle's budget is the cycle's alone, and the other way round */
        dose_reset(m);
        set_or_fail(m, "solver.max_steps_per_tick", 1);
        dose_cycle_t c = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        set_or_fail(m, "solver.max_steps_per_tick", 1e5);
        set_or_fail(m, "solver.max_steps", 1);
        assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_OK);
        assert_int_equal(dose_run_cycle(m, &c), DOSE_EMAXSTEPS);
        assert_non_null(strstr(dose_last_error(m), "solver.max_steps = 1 reached"));
        dose_model_free(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_an_interrupt_from_an_observer_stops_at_the_next_step),
        cmocka_unit_test(test_an_interrupt_between_runs_is_dropped),
        cmocka_unit_test(test_an_interrupted_cycle_keeps_its_figures_so_far),
        cmocka_unit_test(test_an_interrupt_from_another_thread),
        cmocka_unit_test(test_the_progress_callback_sees_every_so_many_steps_and_can_stop),
        cmocka_unit_test(test_a_dose_step_has_its_own_budget),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

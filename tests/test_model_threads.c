/* Models in threads never interfere: each gives the figures it gives alone. */
#include <math.h>
#include <pthread.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

typedef struct job {
    int drive;
    double delivery_pressure;
    dose_cycle_t cycle;
    int rc;
} job_t;

static void *run_job(void *arg)
{
    job_t *job = arg;
    dose_model_t *m = dose_model_new(job->drive);
    job->rc = m == NULL ? DOSE_ENOMEM : dose_set(m, "line.delivery_pressure", job->delivery_pressure);
    for (int i = 0; i < 2 && job->rc == DOSE_OK; i++) {
        memset(&job->cycle, 0, sizeof job->cycle);
        job->cycle.size = sizeof job->cycle;
        job->rc = dose_run_cycle(m, &job->cycle);
    }
    dose_model_free(m);
    return NULL;
}

static void test_two_models_in_two_threads(void **state)
{
    (void)state;
    job_t alone[2] = {{DOSE_DRIVE_CAM, 4e6, {0}, 0}, {DOSE_DRIVE_HYDRAULIC, 8e6, {0}, 0}};
    job_t together[2];
    memcpy(together, alone, sizeof together);
    run_job(&alone[0]);
    run_job(&alone[1]);
    pthread_t threads[2];
    for (int i = 0; i < 2; i++) assert_int_equal(pthread_create(&threads[i], NULL, run_job, &together[i]), 0);
    for (int i = 0; i < 2; i++) assert_int_equal(pthread_join(threads[i], NULL), 0);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(alone[i].rc, DOSE_OK);
        assert_int_equal(together[i].rc, DOSE_OK);
        /* bit for bit: nothing is shared */
        assert_memory_equal(&alone[i].cycle, &together[i].cycle, sizeof alone[i].cycle);
    }
    assert_true(alone[0].cycle.v_delivered != alone[1].cycle.v_delivered);
}

/* ---- several models with hooks and observers ------------------------------------------------
 * Each thread runs its own model through cycles and fixed steps, with a motor hook (a Kloss law
 * of its own), a cam hook (cam drive), and an observer that sums what it sees, while reading the
 * library's shared tables (parameter info, messages, version). Run alone and run together, every
 * job gives the same bits; `make check-tsan` runs this under ThreadSanitizer. */

typedef struct hooked_job {
    int drive;
    const char *method;
    double torque_scale;
    /* results */
    dose_cycle_t cycle;
    dose_state_t state;
    double observed_sum;
    unsigned long observed, motor_calls, cam_calls;
    int rc;
} hooked_job_t;

static double job_motor(double omega_motor, void *user)
{
    hooked_job_t *job = user;
    job->motor_calls++;
    const double w0 = 157.08, mk = 2.2, sk = 0.25, slip = (w0 - omega_motor) / w0;
    return job->torque_scale * 2.0 * mk / (slip / sk + sk / (slip == 0.0 ? 1e-300 : slip));
}

static int job_cam(double phi, double s[3], void *user)
{
    hooked_job_t *job = user;
    job->cam_calls++;
    const double stroke = 0.01; /* the default cam's plunger.stroke, a harmonic law over a turn */
    s[0] = 0.5 * stroke * (1.0 - cos(phi));
    s[1] = 0.5 * stroke * sin(phi);
    s[2] = 0.5 * stroke * cos(phi);
    return 0;
}

static int job_observer(const dose_sample_t *sample, void *user)
{
    hooked_job_t *job = user;
    job->observed++;
    job->observed_sum += sample->x + 1e-9 * sample->p_disp;
    return 0;
}

static void read_shared_tables(void)
{
    for (int k = 0; k < dose_param_count(); k++) {
        dose_param_info_t info;
        memset(&info, 0, sizeof info);
        info.size = sizeof info;
        assert_int_equal(dose_param_info(k, &info), DOSE_OK);
        assert_int_equal(dose_param_find(info.name), k);
    }
    assert_non_null(dose_strerror(DOSE_ESTALL));
    assert_non_null(dose_version_string());
}

static void *run_hooked_job(void *arg)
{
    hooked_job_t *job = arg;
    dose_model_t *m = dose_model_new(job->drive);
    job->rc = m == NULL ? DOSE_ENOMEM : dose_set_string(m, "solver.method", job->method);
    if (job->rc == DOSE_OK) job->rc = dose_set_motor(m, job_motor, job);
    if (job->rc == DOSE_OK && job->drive == DOSE_DRIVE_CAM) {
        job->rc = dose_set_cam(m, job_cam, job);
        if (job->rc == DOSE_OK) job->rc = dose_set_string(m, "cam.law", "user");
    }
    if (job->rc == DOSE_OK) job->rc = dose_set_observer(m, job_observer, job, 1e-4);
    for (int i = 0; i < 2 && job->rc == DOSE_OK; i++) {
        read_shared_tables();
        job->cycle = new_cycle();
        job->rc = dose_run_cycle(m, &job->cycle);
    }
    for (int i = 0; i < 20 && job->rc == DOSE_OK; i++) job->rc = dose_step(m, 5e-4, i % 2);
    job->state = new_state();
    if (job->rc == DOSE_OK) job->rc = dose_get_state(m, &job->state);
    dose_model_free(m);
    return NULL;
}

static void test_models_with_hooks_and_observers_in_threads(void **state)
{
    (void)state;
    enum { NJOBS = 4 };
    const hooked_job_t setup[NJOBS] = {
        {DOSE_DRIVE_HYDRAULIC, "dopri5", 1.0, {0}, {0}, 0, 0, 0, 0, 0},
        {DOSE_DRIVE_HYDRAULIC, "rodas5p", 1.1, {0}, {0}, 0, 0, 0, 0, 0},
        {DOSE_DRIVE_CAM, "dopri5", 1.2, {0}, {0}, 0, 0, 0, 0, 0},
        {DOSE_DRIVE_CAM, "rodas4", 0.9, {0}, {0}, 0, 0, 0, 0, 0},
    };
    hooked_job_t alone[NJOBS], together[NJOBS];
    memcpy(alone, setup, sizeof alone);
    memcpy(together, setup, sizeof together);
    for (int i = 0; i < NJOBS; i++) run_hooked_job(&alone[i]);
    pthread_t threads[NJOBS];
    for (int i = 0; i < NJOBS; i++)
        assert_int_equal(pthread_create(&threads[i], NULL, run_hooked_job, &together[i]), 0);
    for (int i = 0; i < NJOBS; i++) assert_int_equal(pthread_join(threads[i], NULL), 0);
    for (int i = 0; i < NJOBS; i++) {
        assert_int_equal(alone[i].rc, DOSE_OK);
        assert_int_equal(together[i].rc, DOSE_OK);
        assert_true(alone[i].observed > 100);
        assert_true(alone[i].motor_calls > 100);
        if (setup[i].drive == DOSE_DRIVE_CAM) assert_true(alone[i].cam_calls > 100);
        assert_memory_equal(&alone[i].cycle, &together[i].cycle, sizeof alone[i].cycle);
        assert_memory_equal(&alone[i].state, &together[i].state, sizeof alone[i].state);
        assert_true(alone[i].observed_sum == together[i].observed_sum);
        assert_int_equal(alone[i].observed, together[i].observed);
        assert_int_equal(alone[i].motor_calls, together[i].motor_calls);
        assert_int_equal(alone[i].cam_calls, together[i].cam_calls);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_models_in_two_threads),
        cmocka_unit_test(test_models_with_hooks_and_observers_in_threads),
    };
    return cmocka_run_group_tests_name("model_threads", tests, NULL, NULL);
}

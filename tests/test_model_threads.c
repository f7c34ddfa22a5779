/* Two models in two threads never interfere: each gives the figures it gives alone. */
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_models_in_two_threads),
    };
    return cmocka_run_group_tests_name("model_threads", tests, NULL, NULL);
}

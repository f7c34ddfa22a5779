/* The workers share one counter into the to-do list under the session's lock; the main thread
 * draws the progress line while it waits for them. */
#include "study_pool.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "diag.h"

typedef struct pool {
    sweep_session_t *ss;
    size_t next;      /* into ss->missing; under ss->lock */
    size_t finished;  /* workers that ran out of work */
} pool_t;

long study_cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n >= 1 ? n : 1;
}

static void *worker(void *arg)
{
    pool_t *pool = arg;
    sweep_session_t *ss = pool->ss;
    void *mem = malloc(law_tables_model_size(&ss->study->base.tables));
    study_result_t *r = malloc(sizeof *r);
    for (;;) {
        pthread_mutex_lock(&ss->lock);
        int have = mem != NULL && r != NULL && pool->next < ss->nmissing;
        size_t position = have ? ss->missing[pool->next++] : 0;
        if (!have) {
            if (mem == NULL || r == NULL) ss->out_of_memory = 1;
            pool->finished++;
            pthread_cond_broadcast(&ss->changed);
        }
        pthread_mutex_unlock(&ss->lock);
        if (!have) break;
        study_run_design(ss->study, study_design_index(ss->study, position), mem, r);
        session_store(ss, r);
    }
    free(r);
    free(mem);
    return NULL;
}

static void deadline_in(struct timespec *ts, long ms)
{
    clock_gettime(CLOCK_REALTIME, ts);
    ts->tv_nsec += ms * 1000000L;
    ts->tv_sec += ts->tv_nsec / 1000000000L;
    ts->tv_nsec %= 1000000000L;
}

int study_pool_run(sweep_session_t *ss, long jobs)
{
    if (jobs <= 0) jobs = study_cores();
    if ((size_t)jobs > ss->nmissing) jobs = ss->nmissing > 0 ? (long)ss->nmissing : 1;
    pool_t pool = {ss, 0, 0};
    pthread_t *threads = calloc((size_t)jobs, sizeof *threads);
    long started = 0;
    while (threads != NULL && started < jobs && pthread_create(&threads[started], NULL, worker, &pool) == 0) started++;
    if (started == 0) {
        diag_error("cannot start a thread: %s", threads == NULL ? "out of memory" : strerror(errno));
        free(threads);
        return EXIT_IO;
    }
    pthread_mutex_lock(&ss->lock);
    while (pool.finished < (size_t)started) {
        struct timespec ts;
        deadline_in(&ts, 250);
        pthread_cond_timedwait(&ss->changed, &ss->lock, &ts);
        size_t done = ss->done, failed = ss->failed;
        pthread_mutex_unlock(&ss->lock);
        progress_update(&ss->progress, done, failed, 0);
        pthread_mutex_lock(&ss->lock);
    }
    pthread_mutex_unlock(&ss->lock);
    for (long k = 0; k < started; k++) pthread_join(threads[k], NULL);
    free(threads);
    return EXIT_DONE;
}

/* One process's share of a study from start to file: the rows found in the journal, the
 * designs still to compute, each new row journaled and kept, and at the end the study's file
 * written sorted by design index, atomically, with its side file; then the journal goes.
 * The runners (cli/study_pool.c: threads; mpi/dosesim_mpi.c: MPI ranks) hand rows to
 * session_store from any thread. */
#ifndef DOSESIM_STUDY_SESSION_H
#define DOSESIM_STUDY_SESSION_H

#include <pthread.h>
#include <stddef.h>

#include "study.h"
#include "study_journal.h"
#include "study_progress.h"
#include "study_run.h"

typedef struct sweep_session {
    const study_t *study;
    journal_t journal;
    char **rows;            /* by position in the shard; NULL: not computed yet */
    size_t *missing;           /* positions still to compute, ascending */
    size_t nmissing;
    size_t done, failed;    /* rows in hand; rows of this run whose status is not "ok" */
    int out_of_memory;
    int complete;           /* --resume found the file of this study in place: nothing to do */
    pthread_mutex_t lock;
    pthread_cond_t changed; /* signalled when a worker of cli/study_pool.c runs out of work */
    progress_t progress;
} sweep_session_t;

/* Returns EXIT_DONE, or EXIT_USAGE / EXIT_IO after a message (nothing of the output touched). */
int session_open(sweep_session_t *ss, const study_t *s, int resume, int quiet);
/* Format, journal and keep a row (thread-safe). */
void session_store(sweep_session_t *ss, const study_result_t *r);
/* The same for a row already formatted (text is taken over; failed: its status is not "ok"). */
void session_store_text(sweep_session_t *ss, size_t index, char *text, int failed);
/* Write the file and its side file, remove the journal. Returns EXIT_DONE or EXIT_IO. */
int session_finish(sweep_session_t *ss);
void session_free(sweep_session_t *ss);

#endif

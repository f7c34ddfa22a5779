/* The threads of `dosesim sweep --jobs N`: N workers, each with its own model memory, take the
 * next design still to compute, one at a time, so a slow design holds up only its worker. The
 * library has no threads and no global state; the threads are all here. */
#ifndef DOSESIM_STUDY_POOL_H
#define DOSESIM_STUDY_POOL_H

#include "study_session.h"

/* Compute every design of ss->missing with `jobs` threads (0: one per core). Returns EXIT_DONE,
 * or EXIT_IO when no thread or no memory could be had (message said; rows done are journaled). */
int study_pool_run(sweep_session_t *ss, long jobs);
/* The cores of this machine (at least 1). */
long study_cores(void);

#endif

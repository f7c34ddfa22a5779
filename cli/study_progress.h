/* The progress line of a sweep on a terminal: designs done of the total, designs per second,
 * failures so far, time left. Nothing when stderr is not a terminal or with --quiet. */
#ifndef DOSESIM_STUDY_PROGRESS_H
#define DOSESIM_STUDY_PROGRESS_H

#include <stddef.h>

typedef struct progress {
    int on;
    double t0, last_shown;
    size_t total, already; /* designs of the shard, and those the journal had */
} progress_t;

/* on: the caller's wish (not --quiet); the line shows only if stderr is a terminal as well. */
void progress_begin(progress_t *p, int on, size_t total, size_t already);
/* Redraw, at most four times a second unless force. */
void progress_update(progress_t *p, size_t done, size_t failed, int force);
/* Erase the line. */
void progress_end(progress_t *p);
/* Seconds on a monotonic clock. */
double progress_now(void);

#endif

/* The rate counts only the designs computed by this run (not those a resume found done), so
 * the time left is an honest estimate from the start of the run. */
#include "study_progress.h"

#include <stdio.h>
#include <time.h>
#include <unistd.h>

double progress_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void progress_begin(progress_t *p, int on, size_t total, size_t already)
{
    p->on = on && isatty(STDERR_FILENO);
    p->t0 = progress_now();
    p->last_shown = 0.0;
    p->total = total, p->already = already;
}

static void clock_text(double seconds, char *out, size_t size)
{
    long s = (long)(seconds + 0.5);
    if (s >= 3600)
        snprintf(out, size, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    else
        snprintf(out, size, "%ld:%02ld", s / 60, s % 60);
}

void progress_update(progress_t *p, size_t done, size_t failed, int force)
{
    if (!p->on) return;
    double now = progress_now();
    if (!force && now - p->last_shown < 0.25) return;
    p->last_shown = now;
    double elapsed = now - p->t0;
    size_t computed = done > p->already ? done - p->already : 0;
    double rate = elapsed > 0.0 ? (double)computed / elapsed : 0.0;
    char left[32] = "?";
    if (rate > 0.0) clock_text((double)(p->total - done) / rate, left, sizeof left);
    fprintf(stderr, "\r\033[Kdosesim: sweep: %zu/%zu designs, %.1f/s, %zu failed, %s left", done, p->total, rate,
            failed, left);
    fflush(stderr);
}

void progress_end(progress_t *p)
{
    if (!p->on) return;
    fputs("\r\033[K", stderr);
    fflush(stderr);
}

/* bench/record: what recording a trajectory adds to a cycle in C, at 1e-4 s sampling. One cycle
 * of each drive's default design, going on from the last: bare dose_run_cycle; an observer that
 * copies each sample into an array (the C user's way before the recorder); the recorder
 * (dose_set_recorder) into arrays of 4096 samples drained at every DOSE_FULL; the recorder with
 * the envelope (lo, hi). Figures, not pass/fail: the median time of a cycle over rounds of
 * cycles of each kind in turn, the ratio to the bare cycle, and the cost per sample. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dose.h"

enum { CAPACITY = 4096, ROUNDS = 15, PER_ROUND = 4 };
#define SAMPLE 1e-4

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static dose_sample_t samples[CAPACITY], lo[CAPACITY], hi[CAPACITY];
static size_t observed;

static int copy_sample(const dose_sample_t *s, void *user)
{
    (void)user;
    samples[observed++ % CAPACITY] = *s;
    return 0;
}

typedef enum { BARE, OBSERVER, RECORDER, ENVELOPE, NKINDS } kind_t;
static const char *const kind_names[NKINDS] = {"dose_run_cycle", "observer copying", "recorder", "recorder + envelope"};

/* One cycle of the kind on m; the samples it gave in *n. */
static double one_cycle(dose_model_t *m, kind_t kind, size_t *n)
{
    dose_recorder_t rec = {sizeof rec,
                           sizeof(dose_sample_t),
                           SAMPLE,
                           samples,
                           kind == ENVELOPE ? lo : NULL,
                           kind == ENVELOPE ? hi : NULL,
                           CAPACITY,
                           0,
                           0};
    observed = 0;
    if (kind == OBSERVER) dose_set_observer(m, copy_sample, NULL, SAMPLE);
    if (kind >= RECORDER) dose_set_recorder(m, &rec);
    double t0 = now();
    int rc;
    while ((rc = dose_run_cycle(m, NULL)) == DOSE_FULL) rec.count = 0;
    double t = now() - t0;
    if (rc != DOSE_OK) {
        fprintf(stderr, "%s: %s\n", kind_names[kind], dose_last_error(m));
        exit(1);
    }
    dose_set_observer(m, NULL, NULL, 0.0);
    dose_set_recorder(m, NULL);
    *n = kind == OBSERVER ? observed : (size_t)rec.total;
    return t;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    printf("| drive | kind | samples/cycle | ms/cycle | vs dose_run_cycle | ns/sample added |\n");
    printf("|---|---|---:|---:|---:|---:|\n");
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *m[NKINDS];
        double times[NKINDS][ROUNDS * PER_ROUND];
        size_t n[NKINDS] = {0};
        for (int k = 0; k < NKINDS; k++) m[k] = dose_model_new(drive);
        for (int r = 0; r < ROUNDS; r++)
            for (int k = 0; k < NKINDS; k++)
                for (int j = 0; j < PER_ROUND; j++) times[k][r * PER_ROUND + j] = one_cycle(m[k], k, &n[k]);
        dose_drive_info_t info = {sizeof info, NULL, NULL, 0};
        dose_drive_info(drive, &info);
        double median[NKINDS];
        for (int k = 0; k < NKINDS; k++) {
            qsort(times[k], ROUNDS * PER_ROUND, sizeof times[k][0], by_value);
            median[k] = times[k][ROUNDS * PER_ROUND / 2];
        }
        for (int k = 0; k < NKINDS; k++) {
            printf("| %s | %s | %zu | %.3f | %.2f | ", info.name, kind_names[k], n[k], 1e3 * median[k],
                   median[k] / median[BARE]);
            if (k == BARE)
                printf("|\n");
            else
                printf("%.0f |\n", 1e9 * (median[k] - median[BARE]) / (double)n[k]);
        }
        for (int k = 0; k < NKINDS; k++) dose_model_free(m[k]);
    }
    return 0;
}

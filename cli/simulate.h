/* Running the cycles of a design: the figures of each cycle, the samples to whoever wants them,
 * progress on a terminal, and what stopped the run if something did. */
#ifndef DOSESIM_SIMULATE_H
#define DOSESIM_SIMULATE_H

#include <stddef.h>

#include "design.h"
#include "series.h"

/* The peaks of a cycle's flows at full resolution: over every accepted step and every event the
 * integrator computed, whatever the sampling interval of the series (which aliases peaks away).
 * NaN when they were not asked for. */
typedef struct cycle_peaks {
    double q_delivery_max; /* Q1, m^3/s */
    double q_supply_max;   /* Q2, m^3/s */
} cycle_peaks_t;

typedef struct run_result {
    dose_cycle_t *cycles;  /* the figures of every cycle run; after a failure the last entry is
                              the failed cycle's figures so far */
    cycle_peaks_t *peaks;  /* one per cycle, beside cycles */
    size_t ncycles, capacity;
    int status;            /* DOSE_OK, or the code that stopped the run (DOSE_ESTALL, ...) */
    char error[640];       /* "cycle N: reason", when status != DOSE_OK */
    char reason[512];      /* the reason alone (dose_last_error, or the observer's) */
} run_result_t;

typedef struct sim_hooks {
    /* Every sample (on the DT grid, at every event and at each cycle's start). Return 0 to go on;
     * nonzero stops the run, with the reason written to why. NULL: no samples are taken. */
    int (*on_sample)(const series_point_t *p, void *user, char *why, size_t why_size);
    /* Before cycle index (0-based) starts. May be NULL. */
    void (*on_cycle_start)(size_t index, void *user);
    /* After cycle index ended or failed (failed != 0: the run stops after it). May be NULL. */
    void (*on_cycle_end)(size_t index, const dose_cycle_t *c, int failed, void *user);
    void *user;
    /* Nonzero: fill r->peaks from every accepted step. With samples on a grid (interval > 0) the
     * library observes the grid only, so a twin model of the same settings, which takes the very
     * same steps, is run beside it for the peaks (twice the work, nothing kept but the peaks). */
    int want_peaks;
} sim_hooks_t;

/* Run ncycles cycles of d, sampling every sample_interval seconds of model time (0: every
 * accepted step). Returns EXIT_DONE, or EXIT_SIMULATION with r->status and r->error set.
 * Progress goes to stderr only when it is a terminal. */
int simulate(design_t *d, long ncycles, double sample_interval, const sim_hooks_t *hooks, run_result_t *r);
/* The figures of the last cycle in r, or NULL if none ran. */
const dose_cycle_t *run_result_last(const run_result_t *r);
/* Whether cycle index (0-based) is the one that failed. */
int run_result_failed_at(const run_result_t *r, size_t index);
void run_result_free(run_result_t *r);

#endif

/* bench/tick: the work of one dose_step tick, the way a firmware loop or a SIL test calls it:
 * the default designs stepped for a few simulated seconds at a fixed tick (1 kHz, 10 kHz) with
 * the motor command of bench/tick_load.h decided every tick. Per tick: host nanoseconds and
 * the integrator's right-hand-side evaluations and steps (attempted), as mean, p99 and max.
 * Figures, not pass/fail (bench/README.md, docs/firmware.md). Options: --seconds S (3),
 * --method NAME (rodas5p, rodas4 and dopri5 when absent; rk4 on request). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dose.h"
#include "tick_load.h"

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct summary {
    double mean, p99, max;
} summary_t;

/* sorts v */
static summary_t summarize(double *v, size_t n)
{
    summary_t s = {0.0, 0.0, 0.0};
    for (size_t i = 0; i < n; i++) s.mean += v[i] / (double)n;
    qsort(v, n, sizeof *v, compare_doubles);
    s.p99 = v[(size_t)(0.99 * (double)(n - 1) + 0.5)];
    s.max = v[n - 1];
    return s;
}

/* One configuration: its per-tick figures on one line; 0, or 1 when a tick failed. */
static int bench(int drive, const char *method, double rate, double seconds)
{
    size_t n = (size_t)(rate * seconds + 0.5);
    double *ns = malloc(n * sizeof *ns), *fev = malloc(n * sizeof *fev), *steps = malloc(n * sizeof *steps);
    dose_model_t *m = dose_model_new(drive);
    int rc = ns && fev && steps && m ? DOSE_OK : DOSE_ENOMEM;
    if (rc == DOSE_OK) rc = dose_set_string(m, "solver.method", method);
    tick_load_t load = {0};
    dose_ode_stats_t before = {sizeof before, 0, 0, 0, 0, 0, 0, 0.0, 0, 0}, after = before;
    size_t k;
    for (k = 0; k < n && rc == DOSE_OK; k++) {
        double u = tick_load_command(&load, m);
        dose_get_stats(m, &before);
        double t0 = now_ns();
        rc = dose_step(m, 1.0 / rate, u);
        ns[k] = now_ns() - t0;
        dose_get_stats(m, &after);
        fev[k] = (double)(after.nfev - before.nfev);
        steps[k] = (double)(after.nsteps - before.nsteps);
    }
    if (rc != DOSE_OK) {
        printf("%-9s %-7s %6.0f Hz  FAILED at tick %zu: %s\n", drive ? "hydraulic" : "cam", method, rate, k,
               m ? dose_last_error(m) : dose_strerror(rc));
    } else {
        summary_t t = summarize(ns, n), f = summarize(fev, n), s = summarize(steps, n);
        printf("%-9s %-7s %6.0f %7zu %9.0f %9.0f %9.0f %7.2f %5.0f %5.0f %6.2f %5.0f %5.0f\n",
               drive ? "hydraulic" : "cam", method, rate, n, t.mean, t.p99, t.max, f.mean, f.p99, f.max,
               s.mean, s.p99, s.max);
    }
    dose_model_free(m);
    free(ns), free(fev), free(steps);
    return rc != DOSE_OK;
}

int main(int argc, char **argv)
{
    double seconds = 3.0;
    const char *only = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--seconds") == 0 && i + 1 < argc && (seconds = atof(argv[++i])) > 0.0) continue;
        if (strcmp(argv[i], "--method") == 0 && i + 1 < argc) {
            only = argv[++i];
            continue;
        }
        fprintf(stderr, "usage: tick [--seconds S] [--method dopri5|rk4|rodas4|rodas5p]\n");
        return 2;
    }
    static const char *const methods[] = {"rodas5p", "rodas4", "dopri5", "rk4"};
    static const double rates[] = {1000.0, 10000.0};
    /* every method but the fixed-step one unless asked for: rk4 at its default 1e-6 s step
     * costs a thousand steps per 1 kHz tick */
    size_t nmethods = only ? sizeof methods / sizeof methods[0] : 3;
    int known = only == NULL;
    for (size_t j = 0; j < nmethods; j++) known |= only != NULL && strcmp(only, methods[j]) == 0;
    if (!known) {
        fprintf(stderr, "tick: unknown method '%s' (dopri5, rk4, rodas4, rodas5p)\n", only);
        return 2;
    }
    printf("dose_step per tick over %.3g simulated s (ns: host wall time; rhs: right-hand-side evaluations;"
           " steps: attempted)\n", seconds);
    printf("%-9s %-7s %6s %7s %9s %9s %9s %7s %5s %5s %6s %5s %5s\n", "drive", "method", "Hz", "ticks", "ns_mean",
           "ns_p99", "ns_max", "rhs_avg", "p99", "max", "st_avg", "p99", "max");
    int failed = 0;
    for (int d = 0; d < 2; d++)
        for (size_t j = 0; j < nmethods; j++)
            for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++)
                if (only == NULL || strcmp(only, methods[j]) == 0)
                    failed += bench(d == 0 ? DOSE_DRIVE_HYDRAULIC : DOSE_DRIVE_CAM, methods[j], rates[r], seconds);
    return failed != 0;
}

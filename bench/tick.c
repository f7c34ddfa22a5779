/* bench/tick: the work of one dose_step tick, the way a firmware loop or a SIL test calls it.
 *
 * First table: 10 s of held input u = 1 from the default state, as one long dose_step call, as
 * 1 kHz and 10 kHz ticks that carry on (the library's ticks: docs/api.md, "Ticks"), and as the
 * same ticks restarting every time (a parameter set to its own value before each tick: what every
 * tick cost before ticks carried on), side by side: right-hand sides, steps, CPU time, the ratios
 * to the one call, and how far the end state's V_out is from the one call's.
 *
 * Second table: the default designs stepped for a few simulated seconds at a fixed tick (1 kHz,
 * 10 kHz) with the motor command of bench/tick_load.h decided every tick. Per tick: host
 * nanoseconds and the integrator's right-hand-side evaluations and steps (attempted), as mean,
 * p99 and max, for carried ticks (and restarted ones, for the default method).
 *
 * Figures, not pass/fail (bench/README.md, docs/firmware.md). Options: --seconds S (3, the second
 * table), --method NAME (rodas5p, rodas4 and dopri5 when absent; rk4 on request), --held-only,
 * --ticks-only. */
#include <math.h>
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

/* the process's CPU time: on a shared machine the time other processes run does not count */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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

static const char *drive_name(int drive) { return drive == DOSE_DRIVE_HYDRAULIC ? "hydraulic" : "cam"; }

/* Before a tick: restart = 1 makes it restart, as every tick did before ticks carried on: setting
 * a hook restarts the next tick (docs/api.md, "Ticks"), and the default motor law set again
 * changes nothing else. (A dose_set restarts as well, but costs 60 us itself: the parameter
 * lookup.) */
static int prepare_tick(dose_model_t *m, int restart)
{
    return restart ? dose_set_motor(m, NULL, NULL) : DOSE_OK;
}

/* ---- held input: ticks against one long call -------------------------------------------- */

typedef struct held_result {
    unsigned long long nfev, nsteps;
    double seconds, v_out;
} held_result_t;

/* 10 s of u = 1 from the default state in ticks of dt (dt = 10: one call); 0, or -1 on failure. */
static int held_input(int drive, const char *method, double dt, int restart, held_result_t *r)
{
    dose_model_t *m = dose_model_new(drive);
    if (m == NULL || dose_set_string(m, "solver.method", method) != DOSE_OK) return -1;
    const long ticks = (long)(10.0 / dt + 0.5);
    double t0 = cpu_s();
    for (long i = 0; i < ticks; i++)
        if (prepare_tick(m, restart) != DOSE_OK || dose_step(m, dt, 1.0) != DOSE_OK) {
            fprintf(stderr, "dose_step: %s\n", dose_last_error(m));
            dose_model_free(m);
            return -1;
        }
    r->seconds = cpu_s() - t0;
    dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    dose_get_stats(m, &st);
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    dose_get_state(m, &s);
    r->nfev = st.nfev, r->nsteps = st.nsteps, r->v_out = s.v_out;
    dose_model_free(m);
    return 0;
}

static int held_table(const char *method, int repeat)
{
    static const struct {
        const char *name;
        double dt;
        int restart;
    } runs[] = {{"one call", 10.0, 0}, {"1 kHz carry-on", 1e-3, 0}, {"1 kHz restart", 1e-3, 1},
                {"10 kHz carry-on", 1e-4, 0}, {"10 kHz restart", 1e-4, 1}};
    enum { NRUNS = sizeof runs / sizeof runs[0] };
    printf("10 s of held input (u = 1, %s) from the default state: one dose_step call, carried ticks, ticks that "
           "restart (CPU ms, the best of %d)\n", method, repeat);
    printf("%-9s %-16s %10s %9s %9s %8s %8s %12s\n", "drive", "calls", "nfev", "steps", "ms", "nfev x", "time x",
           "dV_out/V_out");
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        held_result_t r[NRUNS];
        for (int k = 0; k < NRUNS; k++) {
            double best = HUGE_VAL;
            for (int trial = 0; trial < repeat; trial++) {
                if (held_input(drive, method, runs[k].dt, runs[k].restart, &r[k]) != 0) return 1;
                if (r[k].seconds < best) best = r[k].seconds;
            }
            r[k].seconds = best;
        }
        for (int k = 0; k < NRUNS; k++)
            printf("%-9s %-16s %10llu %9llu %9.2f %7.2fx %7.2fx %12.2e\n", drive_name(drive), runs[k].name, r[k].nfev,
                   r[k].nsteps, 1e3 * r[k].seconds, (double)r[k].nfev / (double)r[0].nfev, r[k].seconds / r[0].seconds,
                   (r[k].v_out - r[0].v_out) / r[0].v_out);
    }
    return 0;
}

/* ---- the distribution per tick under the tick_load.h command ------------------------------- */

/* One configuration: its per-tick figures on one line; 0, or 1 when a tick failed. */
static int bench(int drive, const char *method, double rate, double seconds, int restart)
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
        if ((rc = prepare_tick(m, restart)) != DOSE_OK) break;
        dose_get_stats(m, &before);
        double t0 = now_ns();
        rc = dose_step(m, 1.0 / rate, u);
        ns[k] = now_ns() - t0;
        dose_get_stats(m, &after);
        fev[k] = (double)(after.nfev - before.nfev);
        steps[k] = (double)(after.nsteps - before.nsteps);
    }
    const char *ticks = restart ? "restart" : "carry";
    if (rc != DOSE_OK) {
        printf("%-9s %-7s %-7s %6.0f Hz  FAILED at tick %zu: %s\n", drive_name(drive), method, ticks, rate, k,
               m ? dose_last_error(m) : dose_strerror(rc));
    } else {
        summary_t t = summarize(ns, n), f = summarize(fev, n), s = summarize(steps, n);
        printf("%-9s %-7s %-7s %6.0f %7zu %9.0f %9.0f %9.0f %7.2f %5.0f %5.0f %6.2f %5.0f %5.0f\n", drive_name(drive),
               method, ticks, rate, n, t.mean, t.p99, t.max, f.mean, f.p99, f.max, s.mean, s.p99, s.max);
    }
    dose_model_free(m);
    free(ns), free(fev), free(steps);
    return rc != DOSE_OK;
}

int main(int argc, char **argv)
{
    double seconds = 3.0;
    const char *only = NULL;
    int held = 1, per_tick = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--seconds") == 0 && i + 1 < argc && (seconds = atof(argv[++i])) > 0.0) continue;
        if (strcmp(argv[i], "--method") == 0 && i + 1 < argc) {
            only = argv[++i];
            continue;
        }
        if (strcmp(argv[i], "--held-only") == 0) {
            per_tick = 0;
            continue;
        }
        if (strcmp(argv[i], "--ticks-only") == 0) {
            held = 0;
            continue;
        }
        fprintf(stderr, "usage: tick [--seconds S] [--method dopri5|rk4|rodas4|rodas5p] [--held-only | --ticks-only]\n");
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
    printf("libdose %s\n", dose_version_string());
    int failed = 0;
    if (held) failed += held_table(only ? only : "rodas5p", 3);
    if (!per_tick) return failed != 0;
    printf("\ndose_step per tick over %.3g simulated s (ns: host wall time; rhs: right-hand-side evaluations;"
           " steps: attempted)\n", seconds);
    printf("%-9s %-7s %-7s %6s %7s %9s %9s %9s %7s %5s %5s %6s %5s %5s\n", "drive", "method", "ticks", "Hz", "ticks",
           "ns_mean", "ns_p99", "ns_max", "rhs_avg", "p99", "max", "st_avg", "p99", "max");
    for (int d = 0; d < 2; d++)
        for (size_t j = 0; j < nmethods; j++)
            for (int restart = 0; restart <= 1; restart++)
                for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++) {
                    if (only != NULL && strcmp(only, methods[j]) != 0) continue;
                    /* restarted ticks for the default method (or the one asked for): the comparison */
                    if (restart && only == NULL && j != 0) continue;
                    failed += bench(d == 0 ? DOSE_DRIVE_HYDRAULIC : DOSE_DRIVE_CAM, methods[j], rates[r], seconds, restart);
                }
    return failed != 0;
}

/* bench/soak: months of use in one run (issue 14). A model ticked by dose_step at 1 kHz from a
 * far time origin (t = 1e9 s, 32 years, set by dose_set_state) under the limit-switch command of
 * bench/tick_load.h, and long runs of dose_run_cycle on each drive's default design. Reported:
 * failures (the first one's message), memory (getrusage's peak resident set before and after:
 * flat means nothing grows) and drift (the last cycles' figures against the first periodic
 * ones, cycle 3 on). Figures, not pass/fail; not part of make check (bench/README.md).
 * Options: --ticks N (1e6), --cycles N (1e5 per drive), --seconds S (120: the wall-clock budget
 * of each drive's cycles; the count reached is reported), --t0 T (1e9). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "dose.h"
#include "tick_load.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static long peak_rss_kb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

static void ticks(long n, double t0)
{
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    dose_get_state(m, &s);
    s.t = t0;
    if (dose_set_state(m, &s) != DOSE_OK) {
        printf("ticks: dose_set_state(t = %g) refused: %s\n", t0, dose_last_error(m));
        dose_model_free(m);
        return;
    }
    tick_load_t load = {0};
    long failed = 0, strokes = 0, rss_warm = 0;
    char first[256] = "";
    double start = now_s(), dt = 1e-3;
    int was_top = 0;
    for (long k = 0; k < n; k++) {
        if (k == n / 10) rss_warm = peak_rss_kb();
        double u = tick_load_command(&load, m);
        if (dose_step(m, dt, u) != DOSE_OK) {
            if (failed++ == 0) snprintf(first, sizeof first, "tick %ld: %s", k, dose_last_error(m));
            dose_reset(m);
            dose_get_state(m, &s);
            s.t = t0 + (double)(k + 1) * dt;
            dose_set_state(m, &s);
        }
        int top = load.returning;
        if (top && !was_top) strokes++;
        was_top = top;
    }
    double wall = now_s() - start;
    dose_get_state(m, &s);
    printf("ticks: %ld at 1 kHz from t0 = %.3g s (%.0f s of model time) in %.1f s wall, %.2f us/tick\n", n, t0,
           (double)n * dt, wall, 1e6 * wall / (double)n);
    printf("  strokes %ld, failed ticks %ld%s%s\n", strokes, failed, failed ? ", first: " : "", first);
    printf("  model time at the end %.9f s (t0 + %.6f s; %ld ticks of 1 ms give %.6f s)\n", s.t, s.t - t0, n,
           (double)n * dt);
    printf("  peak RSS after 10%% of the ticks %ld kB, at the end %ld kB\n", rss_warm, peak_rss_kb());
    dose_model_free(m);
}

typedef struct figures {
    double duration, v_delivered, p_disp_max, e_motor;
} figures_t;

static figures_t figures_of(const dose_cycle_t *c)
{
    figures_t f = {c->duration, c->v_delivered, c->p_disp_max, c->e_motor};
    return f;
}

static double rel(double a, double b) { return b != 0.0 ? fabs(a - b) / fabs(b) : fabs(a - b); }

static void cycles(int drive, long n, double budget)
{
    dose_model_t *m = dose_model_new(drive);
    dose_cycle_t c;
    figures_t periodic = {0, 0, 0, 0}, last = {0, 0, 0, 0}, worst = {0, 0, 0, 0};
    long done = 0, failed = 0, rss_warm = 0;
    char first[256] = "";
    double start = now_s();
    for (long k = 0; k < n && now_s() - start < budget; k++) {
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        if (dose_run_cycle(m, &c) != DOSE_OK && failed++ == 0)
            snprintf(first, sizeof first, "cycle %ld: %s", k + 1, dose_last_error(m));
        done++;
        if (k == 2) periodic = figures_of(&c);
        if (k == 20) rss_warm = peak_rss_kb();
        if (k >= 2) {
            last = figures_of(&c);
            worst.duration = fmax(worst.duration, rel(last.duration, periodic.duration));
            worst.v_delivered = fmax(worst.v_delivered, rel(last.v_delivered, periodic.v_delivered));
            worst.p_disp_max = fmax(worst.p_disp_max, rel(last.p_disp_max, periodic.p_disp_max));
            worst.e_motor = fmax(worst.e_motor, rel(last.e_motor, periodic.e_motor));
        }
    }
    double wall = now_s() - start;
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    dose_get_state(m, &s);
    printf("%s: %ld cycles of %ld asked (%.1f s wall budget) in %.1f s, %.2f ms/cycle; model time %.1f s\n",
           drive == DOSE_DRIVE_CAM ? "cam" : "hydraulic", done, n, budget, wall, 1e3 * wall / (double)done, s.t);
    printf("  failed %ld%s%s\n", failed, failed ? ", first: " : "", first);
    printf("  last cycle against cycle 3 (relative): duration %.2e, V_out %.2e, p_disp max %.2e, E_m %.2e\n",
           rel(last.duration, periodic.duration), rel(last.v_delivered, periodic.v_delivered),
           rel(last.p_disp_max, periodic.p_disp_max), rel(last.e_motor, periodic.e_motor));
    printf("  largest over cycles 3..%ld: duration %.2e, V_out %.2e, p_disp max %.2e, E_m %.2e\n", done,
           worst.duration, worst.v_delivered, worst.p_disp_max, worst.e_motor);
    printf("  V_out total %.6e m^3 (cycles x V_out of cycle 3: %.6e), phi %.6e rad\n", s.v_out,
           periodic.v_delivered * (double)done, s.phi);
    printf("  peak RSS after 20 cycles %ld kB, at the end %ld kB\n", rss_warm, peak_rss_kb());
    dose_model_free(m);
}

int main(int argc, char **argv)
{
    long nticks = 1000000, ncycles = 100000;
    double budget = 120.0, t0 = 1e9;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--ticks") == 0) nticks = atol(argv[i + 1]);
        else if (strcmp(argv[i], "--cycles") == 0) ncycles = atol(argv[i + 1]);
        else if (strcmp(argv[i], "--seconds") == 0) budget = atof(argv[i + 1]);
        else if (strcmp(argv[i], "--t0") == 0) t0 = atof(argv[i + 1]);
        else {
            fprintf(stderr, "usage: soak [--ticks N] [--cycles N] [--seconds S] [--t0 T]\n");
            return 2;
        }
    }
    printf("peak RSS at the start %ld kB\n", peak_rss_kb());
    ticks(nticks, t0);
    cycles(DOSE_DRIVE_HYDRAULIC, ncycles, budget);
    cycles(DOSE_DRIVE_CAM, ncycles, budget);
    return 0;
}

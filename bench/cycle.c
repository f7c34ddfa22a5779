/* bench/cycle: the cost of one dosing cycle for both default drives, per method and tolerance.
 * Figures, not pass/fail: cycles per second, accepted steps, right-hand-side evaluations and
 * events per cycle, and the cycle's own figures so that runs can be compared for accuracy.
 * Then many cycles in a row per stiff method (a sweep's view): the mean cost, the median and the
 * worst cycle's steps, the outliers, and how much the dose varies between cycles that should be
 * alike. `--many` prints only that second table. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dose.h"

static double now(void)
{
    struct timespec ts;
    /* the process's CPU time: on a shared machine the time other processes run does not count */
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A model of the drive with the method and rtol, or NULL (said on the table's line). */
static dose_model_t *new_model(int drive, const char *method, double rtol)
{
    dose_model_t *m = dose_model_new(drive);
    if (m == NULL || dose_set_string(m, "solver.method", method) != DOSE_OK ||
        dose_set(m, "solver.rtol", rtol) != DOSE_OK) {
        printf("%-9s %-7s %7.0e  (not available: %s)\n", drive ? "hydraulic" : "cam", method, rtol,
               m ? dose_last_error(m) : "no memory");
        dose_model_free(m);
        return NULL;
    }
    return m;
}

static void bench(int drive, const char *method, double rtol)
{
    dose_model_t *m = new_model(drive, method, rtol);
    if (m == NULL) return;
    dose_cycle_t c;
    int cycles = 0, rc = DOSE_OK;
    double t0 = now(), elapsed;
    do { /* at least 3 cycles and 1 s, the first cycle from the default state included */
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        rc = dose_run_cycle(m, &c);
        cycles++;
        elapsed = now() - t0;
    } while (rc == DOSE_OK && (cycles < 3 || elapsed < 1.0));
    printf("%-9s %-7s %7.0e %10.2f %10llu %10llu %8llu %9.5f %10.6f%s\n", drive ? "hydraulic" : "cam",
           method, rtol, cycles / elapsed, (unsigned long long)c.nsteps, (unsigned long long)c.nfev,
           (unsigned long long)c.nevents, c.duration, c.v_delivered * 1e6, rc == DOSE_OK ? "" : "  FAILED: ");
    if (rc != DOSE_OK) printf("          %s\n", dose_last_error(m));
    dose_model_free(m);
}

static int by_value(const void *a, const void *b)
{
    unsigned long long x = *(const unsigned long long *)a, y = *(const unsigned long long *)b;
    return (x > y) - (x < y);
}

/* n cycles in a row on one model: mean cycles/s and steps, the median and the worst cycle's
 * steps (and the 90th percentile's), how many cycles take more than 1.5 times the median (the outliers), the spread
 * (max - min) / max of the dose over the cycles after the first, and the mean relative error of
 * the dose against the same cycles by Rodas5P at rtol 1e-10 (reference_doses). */
#define MANY_MAX 100
#define REFERENCE_RTOL 1e-10
static double reference_dose[2][MANY_MAX];
static int reference_cycles[2];

/* the reference cycles of the drive, once: n cycles in a row by Rodas5P at REFERENCE_RTOL */
static const double *reference_doses(int drive, int n)
{
    if (reference_cycles[drive] >= n) return reference_dose[drive];
    dose_model_t *m = new_model(drive, "rodas5p", REFERENCE_RTOL);
    if (m == NULL) return NULL;
    int k;
    for (k = 0; k < n; k++) {
        dose_cycle_t c;
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        if (dose_run_cycle(m, &c) != DOSE_OK) break;
        reference_dose[drive][k] = c.v_delivered;
    }
    dose_model_free(m);
    reference_cycles[drive] = k;
    return k >= n ? reference_dose[drive] : NULL;
}

static void bench_many(int drive, const char *method, double rtol, int n)
{
    dose_model_t *m = new_model(drive, method, rtol);
    if (m == NULL) return;
    if (n > MANY_MAX) n = MANY_MAX;
    const double *reference = reference_doses(drive, n);
    unsigned long long steps = 0, worst = 0, per_cycle[MANY_MAX];
    double dose[MANY_MAX], dose_min = 0.0, dose_max = 0.0, t0 = now();
    int k, rc = DOSE_OK;
    for (k = 0; k < n && rc == DOSE_OK; k++) {
        dose_cycle_t c;
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        rc = dose_run_cycle(m, &c);
        steps += c.nsteps;
        per_cycle[k] = c.nsteps;
        dose[k] = c.v_delivered;
        if (c.nsteps > worst) worst = c.nsteps;
        if (k == 1 || (k > 1 && c.v_delivered < dose_min)) dose_min = c.v_delivered;
        if (k == 1 || (k > 1 && c.v_delivered > dose_max)) dose_max = c.v_delivered;
    }
    double elapsed = now() - t0;
    if (rc != DOSE_OK) {
        printf("%-9s %-7s %7.0e  FAILED in cycle %d: %s\n", drive ? "hydraulic" : "cam", method, rtol, k,
               dose_last_error(m));
    } else {
        double error = 0.0;
        for (k = 0; k < n && reference != NULL; k++) error += fabs(dose[k] - reference[k]) / reference[k];
        qsort(per_cycle, (size_t)n, sizeof per_cycle[0], by_value);
        unsigned long long median = per_cycle[n / 2], p90 = per_cycle[(9 * n) / 10];
        int outliers = 0;
        for (k = 0; k < n; k++) outliers += 2 * per_cycle[k] > 3 * median;
        printf("%-9s %-7s %7.0e %7d %10.1f %10.1f %7llu %7llu %8llu %8d %10.1e %10.1e\n", drive ? "hydraulic" : "cam",
               method, rtol, n, n / elapsed, (double)steps / n, median, p90, worst, outliers, (dose_max - dose_min) / dose_max,
               reference != NULL ? error / n : NAN);
    }
    dose_model_free(m);
}

int main(int argc, char **argv)
{
    static const char *const methods[] = {"dopri5", "rodas4", "rodas5p"};
    static const double rtols[] = {1e-6, 1e-9};
    const int many_only = argc > 1 && strcmp(argv[1], "--many") == 0;
    printf("libdose %s\n", dose_version_string());
    if (!many_only) {
        printf("one dosing cycle (the last of >= 3 cycles and >= 1 s of runs)\n");
        printf("%-9s %-7s %7s %10s %10s %10s %8s %9s %10s\n", "drive", "method", "rtol", "cycles/s", "steps",
               "rhs evals", "events", "cycle s", "dose mL");
        for (int drive = DOSE_DRIVE_HYDRAULIC; drive >= DOSE_DRIVE_CAM; drive--)
            for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++)
                for (size_t r = 0; r < sizeof rtols / sizeof rtols[0]; r++) bench(drive, methods[k], rtols[r]);
    }

    static const double sweep_rtols[] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
    printf("\nmany cycles in a row on one model\n");
    printf("%-9s %-7s %7s %7s %10s %10s %7s %7s %8s %8s %10s %10s\n", "drive", "method", "rtol", "cycles", "cycles/s",
           "steps", "median", "p90", "worst", ">1.5x", "dose spread", "dose error");
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++)
        for (size_t r = 0; r < sizeof sweep_rtols / sizeof sweep_rtols[0]; r++) {
            if (drive == DOSE_DRIVE_HYDRAULIC && r % 2 == 1) continue; /* 1e-4, 1e-6, 1e-8 */
            for (size_t k = 1; k < sizeof methods / sizeof methods[0]; k++)
                bench_many(drive, methods[k], sweep_rtols[r], drive == DOSE_DRIVE_CAM ? 100 : 30);
        }
    return 0;
}

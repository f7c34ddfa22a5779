/* bench/cycle: the cost of one dosing cycle for both default drives, per method and tolerance.
 * Figures, not pass/fail: cycles per second, accepted steps, right-hand-side evaluations and
 * events per cycle, and the cycle's own figures so that runs can be compared for accuracy. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "dose.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void bench(int drive, const char *method, double rtol)
{
    dose_model_t *m = dose_model_new(drive);
    if (m == NULL || dose_set_string(m, "solver.method", method) != DOSE_OK ||
        dose_set(m, "solver.rtol", rtol) != DOSE_OK) {
        printf("%-9s %-7s %7.0e  (not available: %s)\n", drive ? "hydraulic" : "cam", method, rtol,
               m ? dose_last_error(m) : "no memory");
        dose_model_free(m);
        return;
    }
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

int main(void)
{
    static const char *const methods[] = {"dopri5", "rodas4", "rodas5p"};
    static const double rtols[] = {1e-6, 1e-9};
    printf("libdose %s: one dosing cycle (the last of >= 3 cycles and >= 1 s of runs)\n", dose_version_string());
    printf("%-9s %-7s %7s %10s %10s %10s %8s %9s %10s\n", "drive", "method", "rtol", "cycles/s", "steps",
           "rhs evals", "events", "cycle s", "dose mL");
    for (int drive = DOSE_DRIVE_HYDRAULIC; drive >= DOSE_DRIVE_CAM; drive--)
        for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++)
            for (size_t r = 0; r < sizeof rtols / sizeof rtols[0]; r++) bench(drive, methods[k], rtols[r]);
    return 0;
}

/* bench/sweep_loop: the floor under `dosesim sweep`: the designs of a bench/sweep.py study run
 * in a bare C loop of dose_run_cycle, one thread, no rows, no journal, no file. bench/sweep.py
 * sets the sweep's designs per second beside it; run alone it times the default study.
 *
 *   sweep_loop [DRIVE N_BORE N_PRESSURE CYCLES]   (default: hydraulic 20 20 2)
 *
 * The grid is bench/sweep.py's: dispenser.bore 0.016:0.024:N_BORE x line.delivery_pressure
 * 3e6:8e6:N_PRESSURE, with the values the sweep computes (cli/study_design.c). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dose.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double grid_value(double lo, double hi, long n, long k)
{
    if (n == 1) return lo;
    if (k + 1 == n) return hi;
    return ((double)(n - 1 - k) * lo + (double)k * hi) / (double)(n - 1);
}

int main(int argc, char **argv)
{
    const char *drive_name = argc > 1 ? argv[1] : "hydraulic";
    long nb = argc > 2 ? atol(argv[2]) : 20, np = argc > 3 ? atol(argv[3]) : 20, cycles = argc > 4 ? atol(argv[4]) : 2;
    int drive = strcmp(drive_name, "cam") == 0 ? DOSE_DRIVE_CAM : DOSE_DRIVE_HYDRAULIC;
    void *mem = malloc(dose_model_size());
    if (mem == NULL || nb < 1 || np < 1 || cycles < 1) {
        fprintf(stderr, "usage: sweep_loop [hydraulic|cam N_BORE N_PRESSURE CYCLES]\n");
        return 2;
    }
    double t0 = now(), volume = 0.0;
    long failed = 0;
    for (long b = 0; b < nb; b++)
        for (long p = 0; p < np; p++) {
            dose_model_t *m = dose_model_init_in(mem, dose_model_size(), drive);
            dose_set(m, "dispenser.bore", grid_value(0.016, 0.024, nb, b));
            dose_set(m, "line.delivery_pressure", grid_value(3e6, 8e6, np, p));
            for (long c = 0; c < cycles; c++) {
                dose_cycle_t fig;
                memset(&fig, 0, sizeof fig);
                fig.size = sizeof fig;
                if (dose_run_cycle(m, &fig) < 0) {
                    failed++;
                    break;
                }
                volume += fig.v_delivered;
            }
        }
    double elapsed = now() - t0;
    long n = nb * np;
    printf("bare C loop: %s, %ld designs x %ld cycles in %.3f s = %.1f designs/s (%ld failed; sum V_out %.6g m^3)\n",
           drive_name, n, cycles, elapsed, (double)n / elapsed, failed, volume);
    free(mem);
    return 0;
}

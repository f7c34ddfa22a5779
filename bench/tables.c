/* bench/tables: what a tabulated law costs per cycle against the built-in law it tabulates
 * (dose_set_cam_table, dose_set_motor_table). Figures, not pass/fail: CPU microseconds per
 * cycle (the process's CPU time, best of 5 runs of 20 cycles), accepted and rejected steps and
 * right-hand-side evaluations of the last cycle, and the dose, for
 *   - the cam drive: the built-in poly5 law and poly5 as tables of 73 and 1441 rows;
 *   - the hydraulic drive: the built-in Kloss motor and Kloss as tables of 121 and 601 rows;
 *   - both with the default method (rodas5p) and dopri5. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "dose.h"

#define PI 3.14159265358979323846
#define MAX_ROWS 1441

static double phi[MAX_ROWS], lift[MAX_ROWS], work[3 * MAX_ROWS], speed[MAX_ROWS], torque[MAX_ROWS];

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double poly5(double tau) { return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau); }

static double kloss(double w)
{
    const double w0 = 157.08, mk = 5.7, sk = 0.36, lag = w0 - w, a = sk * w0;
    return 2.0 * mk * lag * a / (lag * lag + a * a);
}

/* A model of the drive with the method, and the table of `rows` rows (0: the built-in law). */
static dose_model_t *model(int drive, const char *method, size_t rows)
{
    dose_model_t *m = dose_model_new(drive);
    dose_set_string(m, "solver.method", method);
    if (drive == DOSE_DRIVE_CAM) {
        dose_set_string(m, "cam.law", rows ? "table" : "poly5");
        for (size_t k = 0; k < rows; k++) {
            phi[k] = 2.0 * PI * (double)k / (double)(rows - 1);
            lift[k] = 0.02 * (phi[k] <= PI ? poly5(phi[k] / PI) : 1.0 - poly5(phi[k] / PI - 1.0));
        }
        if (rows) lift[rows - 1] = lift[0];
        if (rows && dose_set_cam_table(m, phi, lift, rows, work, dose_cam_table_work_size(rows)) != DOSE_OK)
            printf("%s\n", dose_last_error(m));
    } else if (rows) {
        for (size_t k = 0; k < rows; k++) {
            speed[k] = 1.05 * 157.08 * (double)k / (double)(rows - 1);
            torque[k] = kloss(speed[k]);
        }
        if (dose_set_motor_table(m, speed, torque, rows) != DOSE_OK) printf("%s\n", dose_last_error(m));
    }
    return m;
}

static void bench(int drive, const char *method, size_t rows)
{
    double best = HUGE_VAL;
    dose_cycle_t c;
    memset(&c, 0, sizeof c);
    for (int run = 0; run < 5; run++) {
        dose_model_t *m = model(drive, method, rows);
        double t0 = now();
        for (int i = 0; i < 20; i++) {
            c.size = sizeof c;
            if (dose_run_cycle(m, &c) != DOSE_OK) {
                printf("FAILED: %s\n", dose_last_error(m));
                break;
            }
        }
        double us = (now() - t0) / 20 * 1e6;
        if (us < best) best = us;
        dose_model_free(m);
    }
    char law[32];
    if (rows)
        snprintf(law, sizeof law, "table of %zu", rows);
    else
        snprintf(law, sizeof law, "%s", drive == DOSE_DRIVE_CAM ? "poly5" : "Kloss");
    printf("%-9s %-8s %-14s %10.0f %8llu %8llu %9llu %12.7f\n", drive == DOSE_DRIVE_CAM ? "cam" : "hydraulic", method,
           law, best, (unsigned long long)c.nsteps, (unsigned long long)c.nrejected, (unsigned long long)c.nfev,
           c.v_delivered * 1e6);
}

int main(void)
{
    printf("%-9s %-8s %-14s %10s %8s %8s %9s %12s\n", "drive", "method", "law", "us/cycle", "steps", "rejected",
           "rhs evals", "dose mL");
    const char *methods[] = {"rodas5p", "dopri5"};
    const size_t cam_rows[] = {0, 73, 1441}, motor_rows[] = {0, 121, 601};
    for (int k = 0; k < 2; k++)
        for (int r = 0; r < 3; r++) bench(DOSE_DRIVE_CAM, methods[k], cam_rows[r]);
    for (int k = 0; k < 2; k++)
        for (int r = 0; r < 3; r++) bench(DOSE_DRIVE_HYDRAULIC, methods[k], motor_rows[r]);
    return 0;
}

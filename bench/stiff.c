/* bench/stiff.c - one default dosing cycle of each drive: libdose DOPRI5 against libdose RODAS4
 * at matched tolerances, the error of v_delivered and duration against a tight DOPRI5 run
 * (rtol 1e-10). Prints cycles/s, steps, RHS evaluations, Jacobians, LU factorizations and the
 * speed ratio. Figures, not tests. (The CVODE and SciPy columns of the issue are not here yet:
 * see bench/README.md.) */
#include <math.h>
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

struct result {
    dose_cycle_t c;
    double seconds; /* per cycle */
};

static int run(int drive, int method, double rtol, struct result *r)
{
    dose_model_t *m = dose_model_new(drive);
    int reps = 0, rc = DOSE_OK;
    double t0, t1;
    if (m == NULL)
        return DOSE_ENOMEM;
    dose_set(m, "solver.method", (double)method);
    dose_set(m, "solver.rtol", rtol);
    dose_set(m, "solver.max_steps", 1e8);
    t0 = now();
    do { /* the same first cycle from the default state, repeated for >= 0.2 s */
        dose_reset(m);
        memset(&r->c, 0, sizeof r->c);
        r->c.size = sizeof r->c;
        rc = dose_run_cycle(m, &r->c);
        reps++;
        t1 = now();
    } while (rc == DOSE_OK && t1 - t0 < 0.2);
    r->seconds = (t1 - t0) / reps;
    dose_model_free(m);
    return rc;
}

int main(void)
{
    static const char *const names[2] = {"cam", "hydraulic"};
    static const int drives[2] = {DOSE_DRIVE_CAM, DOSE_DRIVE_HYDRAULIC};
    static const double rtols[3] = {1e-4, 1e-6, 1e-8};
    printf("%-9s %-6s %6s %10s %9s %9s %9s %7s %7s %9s %9s\n", "drive", "method", "rtol",
           "cycles/s", "steps", "rejected", "nfev", "njac", "ndecomp", "err_vdel", "err_dur");
    for (int d = 0; d < 2; d++) {
        struct result ref, r[2];
        if (run(drives[d], DOSE_METHOD_DOPRI5, 1e-10, &ref) != DOSE_OK)
            return 1;
        for (int k = 0; k < 3; k++) {
            for (int meth = 0; meth < 2; meth++) {
                int method = meth == 0 ? DOSE_METHOD_DOPRI5 : DOSE_METHOD_RODAS4;
                struct result *x = &r[meth];
                if (run(drives[d], method, rtols[k], x) != DOSE_OK) {
                    printf("%s method %d rtol %g failed\n", names[d], method, rtols[k]);
                    return 1;
                }
                printf("%-9s %-6s %6.0e %10.1f %9llu %9llu %9llu %7llu %7llu %9.1e %9.1e\n",
                       names[d], meth == 0 ? "dopri5" : "rodas4", rtols[k], 1.0 / x->seconds,
                       (unsigned long long)x->c.nsteps, (unsigned long long)x->c.nrejected,
                       (unsigned long long)x->c.nfev, (unsigned long long)x->c.njac,
                       (unsigned long long)x->c.ndecomp,
                       fabs(x->c.v_delivered / ref.c.v_delivered - 1.0),
                       fabs(x->c.duration / ref.c.duration - 1.0));
            }
            printf("%-9s ratio  %6.0e %10.1fx (rodas4 cycles/s over dopri5's)\n", names[d],
                   rtols[k], r[0].seconds / r[1].seconds);
        }
    }
    return 0;
}

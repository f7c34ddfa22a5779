/* bench/run_for: the cost of advancing the built-in cycle controller by communication steps
 * (dose_run_for, what the FMUs' fmi2DoStep/fmi3DoStep call), against whole cycles of
 * dose_run_cycle over the same model time. Figures, not pass/fail: model seconds per wall
 * second, integrator steps and right-hand-side evaluations per model second, the ratio to
 * dose_run_cycle, and the first cycle's dose against dose_run_cycle's. */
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

typedef struct figures {
    double model_s_per_s, steps_per_model_s, nfev_per_model_s, first_dose;
} figures_t;

/* Run the drive's default design for `span` model seconds, by whole cycles (dt = 0) or in steps
 * of dt; repeated until a second of wall time has passed. */
static figures_t measure(int drive, double span, double dt)
{
    figures_t f = {0, 0, 0, 0};
    double t0 = now(), elapsed, model_time = 0.0;
    dose_ode_stats_t st;
    do {
        dose_model_t *m = dose_model_new(drive);
        dose_cycle_run_t run;
        memset(&run, 0, sizeof run);
        run.size = sizeof run;
        dose_state_t s;
        memset(&s, 0, sizeof s);
        s.size = sizeof s;
        int first = 1;
        do {
            dose_cycle_t c;
            memset(&c, 0, sizeof c);
            c.size = sizeof c;
            int ended = dt > 0.0 ? dose_run_for(m, dt, &run, NULL, &c) : (dose_run_cycle(m, &c) == DOSE_OK);
            if (ended < 0) {
                printf("failed: %s\n", dose_last_error(m));
                dose_model_free(m);
                return f;
            }
            if (ended > 0 && first) f.first_dose = c.v_delivered, first = 0;
            dose_get_state(m, &s);
        } while (s.t < span);
        memset(&st, 0, sizeof st);
        st.size = sizeof st;
        dose_get_stats(m, &st);
        model_time += s.t;
        dose_model_free(m);
        elapsed = now() - t0;
    } while (elapsed < 1.0);
    f.model_s_per_s = model_time / elapsed;
    f.steps_per_model_s = (double)st.naccept / span;
    f.nfev_per_model_s = (double)st.nfev / span;
    return f;
}

/* The model time of four cycles of the drive's default design (dose_run_cycle). */
static double four_cycles(int drive)
{
    dose_model_t *m = dose_model_new(drive);
    dose_cycle_t c;
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    for (int k = 0; k < 4 && m != NULL; k++) dose_run_cycle(m, &c);
    dose_model_free(m);
    return c.t_start + c.duration;
}

int main(void)
{
    static const double steps[] = {0.0, 1e-2, 1e-3, 1e-4};
    printf("libdose %s: dose_run_for by communication steps against dose_run_cycle (rodas5p, rtol 1e-6)\n\n",
           dose_version_string());
    printf("%-9s %10s %14s %14s %14s %12s %14s\n", "drive", "step", "model s / s", "steps / s", "nfev / s",
           "cost ratio", "dose rel. diff");
    for (int drive = 0; drive < dose_drive_count(); drive++) {
        dose_drive_info_t info = {sizeof info, NULL, NULL, 0};
        dose_drive_info(drive, &info);
        double span = four_cycles(drive);
        figures_t whole = measure(drive, span, 0.0);
        for (size_t k = 0; k < sizeof steps / sizeof steps[0]; k++) {
            figures_t f = k == 0 ? whole : measure(drive, span, steps[k]);
            char label[32];
            if (k == 0) snprintf(label, sizeof label, "cycle");
            else snprintf(label, sizeof label, "%g s", steps[k]);
            printf("%-9s %10s %14.2f %14.0f %14.0f %11.2fx %14.1e\n", info.name, label, f.model_s_per_s,
                   f.steps_per_model_s, f.nfev_per_model_s,
                   whole.model_s_per_s / f.model_s_per_s, (f.first_dose - whole.first_dose) / whole.first_dose);
        }
    }
    return 0;
}

/* bench/floor.c - the cost of one default dosing cycle against its floor, and the cost of
 * controller ticks against one long call, for both drives, measured side by side in one run.
 * Figures, not pass/fail.
 *
 * The floor of a cycle is the work no stiff integrator of this kind can avoid: the cycle's own
 * right-hand-side evaluations at the cost of a bare right-hand side, plus its LU factorizations
 * at the cost of a bare factorization of the iteration matrix,
 *     floor = nfev x t_rhs + ndecomp x t_lu,
 * with t_rhs and t_lu timed here on the drive's own right-hand side and iteration matrix, at
 * states along the cycle (the best of several trials at each, averaged over the states).
 *
 * The ticks: 10 s of held input u = 1 from the default state, as one dose_step call and as
 * 1 kHz and 10 kHz ticks of dose_step; right-hand sides and time of each.
 *
 *   build/bench/floor [--repeat N]          the tables
 *   build/bench/floor --cycles DRIVE N      N first cycles of DRIVE (hydraulic, cam) and nothing
 *                                           else: the workload to run under callgrind
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dose.h"
#include "model/model_internal.h"
#include "ode/lu.h"
#include "ode/rosenbrock.h"

#define STATES_SAMPLED 16
#define TRIALS 5

static double now(void)
{
    struct timespec ts;
    /* the process's CPU time: on a shared machine the time other processes run does not count */
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static volatile double sink; /* keeps the timed results alive */

static const char *drive_name(int drive) { return drive == DOSE_DRIVE_CAM ? "cam" : "hydraulic"; }

/* The first cycle from the default state; its work in *c. */
static int first_cycle(dose_model_t *m, dose_cycle_t *c)
{
    dose_reset(m);
    memset(c, 0, sizeof *c);
    c->size = sizeof *c;
    int rc = dose_run_cycle(m, c);
    if (rc != DOSE_OK) fprintf(stderr, "dose_run_cycle: %s\n", dose_last_error(m));
    return rc;
}

/* Seconds per cycle: the best of `repeat` trials of at least 0.2 s each. */
static double time_cycle(dose_model_t *m, dose_cycle_t *c)
{
    int reps = 0;
    double t0 = now(), t1;
    do {
        if (first_cycle(m, c) != DOSE_OK) return -1.0;
        reps++;
        t1 = now();
    } while (t1 - t0 < 0.2);
    return (t1 - t0) / reps;
}

/* The states at STATES_SAMPLED instants spread over the first cycle (its mode frozen by the
 * segment in force there), for timing the bare right-hand side and LU. */
typedef struct sampled {
    dose_model_t *m[STATES_SAMPLED];
    double y[STATES_SAMPLED][DOSE_MODEL_MAX_STATES];
} sampled_t;

/* The observer that stops the cycle at its `left`-th sample. */
static int stop_at(const dose_sample_t *sample, void *user)
{
    int *left = user;
    (void)sample;
    return --*left <= 0;
}

static int sample_states(int drive, double duration, sampled_t *s)
{
    for (int k = 0; k < STATES_SAMPLED; k++) {
        dose_model_t *m = dose_model_new(drive);
        dose_cycle_t c;
        int left = 2 * k + 2; /* the grid's odd points: the first sample is at the start */
        if (m == NULL) return -1;
        s->m[k] = m;
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        /* a stopped observer leaves the model at its sample, in the segment in force there */
        dose_set_observer(m, stop_at, &left, duration / (2 * STATES_SAMPLED));
        if (dose_run_cycle(m, &c) != DOSE_ECALLBACK || left != 0) {
            fprintf(stderr, "sampling the cycle: %s\n", dose_last_error(m));
            return -1;
        }
        dose_set_observer(m, NULL, NULL, 0.0);
        m->ops->pack(m, s->y[k]);
    }
    return 0;
}

/* Seconds per call of the drive's right-hand side at state k. */
static double time_rhs(const sampled_t *s, int k, int calls)
{
    dose_model_t *m = s->m[k];
    double y[DOSE_MODEL_MAX_STATES], f[DOSE_MODEL_MAX_STATES], best = 1e30;
    memcpy(y, s->y[k], sizeof y);
    for (int trial = 0; trial < TRIALS; trial++) {
        double t0 = now();
        for (int i = 0; i < calls; i++) {
            m->ops->rhs(0.0, y, f, m);
            y[0] += 0.0 * f[0]; /* each call waits for the last, as the stages do */
        }
        double dt = (now() - t0) / calls;
        if (dt < best) best = dt;
    }
    sink = y[0];
    return best;
}

/* Seconds per factorization of the iteration matrix E_AA = I / (h gamma) - J_AA of state k
 * (the states whose columns of J are not zero, as src/ode/rosenbrock.c factors it), with the
 * cycle's last step size. The copy into the work matrix is timed too (rosenbrock.c makes it). */
static double time_lu(const sampled_t *s, int k, double h, int calls, size_t *m_out)
{
    dose_model_t *m = s->m[k];
    const size_t n = m->ops->n_states;
    double f[DOSE_MODEL_MAX_STATES], jac[DOSE_MODEL_MAX_STATES * DOSE_MODEL_MAX_STATES];
    double e[DOSE_MODEL_MAX_STATES * DOSE_MODEL_MAX_STATES], work[DOSE_MODEL_MAX_STATES * DOSE_MODEL_MAX_STATES];
    int active[DOSE_MODEL_MAX_STATES], rows[DOSE_MODEL_MAX_STATES];
    size_t na = 0, i, j;
    m->ops->rhs(0.0, s->y[k], f, m);
    m->ops->jacobian(0.0, s->y[k], f, jac, m);
    for (j = 0; j < n; j++) {
        for (i = 0; i < n && jac[i * n + j] == 0.0; i++)
            ;
        if (i < n) active[na++] = (int)j;
    }
    for (i = 0; i < na; i++)
        for (j = 0; j < na; j++)
            e[i * na + j] = (i == j ? 1.0 / (h * dose_rosenbrock_rodas5p.gamma) : 0.0) - jac[(size_t)active[i] * n + (size_t)active[j]];
    double best = 1e30;
    for (int trial = 0; trial < TRIALS; trial++) {
        double t0 = now();
        for (int c = 0; c < calls; c++) {
            memcpy(work, e, na * na * sizeof *work);
            if (dose_lu_factor(na, work, rows) != 0) return -1.0;
            e[0] += 0.0 * work[0];
        }
        double dt = (now() - t0) / calls;
        if (dt < best) best = dt;
    }
    sink = work[0];
    *m_out = na;
    return best;
}

static void floor_table(int repeat)
{
    static const int drives[2] = {DOSE_DRIVE_HYDRAULIC, DOSE_DRIVE_CAM};
    dose_model_t *model[2];
    dose_cycle_t c[2];
    double t_cycle[2] = {1e30, 1e30};
    for (int d = 0; d < 2; d++) {
        model[d] = dose_model_new(drives[d]);
        if (model[d] == NULL || first_cycle(model[d], &c[d]) != DOSE_OK) exit(1);
    }
    for (int trial = 0; trial < repeat; trial++) /* interleaved: a burst of load hits both */
        for (int d = 0; d < 2; d++) {
            double t = time_cycle(model[d], &c[d]);
            if (t < 0.0) exit(1);
            if (t < t_cycle[d]) t_cycle[d] = t;
        }
    printf("one default cycle (rodas5p, rtol 1e-6, the first from the default state) against its floor\n");
    printf("%-9s %9s %7s %7s %6s %6s %5s %8s %8s %10s %10s %7s\n", "drive", "us/cycle", "steps", "nfev",
           "nLU", "njac", "m", "ns/rhs", "ns/LU", "floor us", "ns/attempt", "/floor");
    for (int d = 0; d < 2; d++) {
        sampled_t s;
        double t_rhs = 0.0, t_lu = 0.0;
        size_t na = 0, m_lo = DOSE_MODEL_MAX_STATES, m_hi = 0;
        memset(&s, 0, sizeof s);
        dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
        dose_get_stats(model[d], &st);
        if (sample_states(drives[d], c[d].duration, &s) != 0) exit(1);
        for (int k = 0; k < STATES_SAMPLED; k++) {
            double lu = time_lu(&s, k, st.h_last, 100000, &na);
            if (lu < 0.0) exit(1);
            t_rhs += time_rhs(&s, k, 200000) / STATES_SAMPLED;
            t_lu += lu / STATES_SAMPLED;
            if (na < m_lo) m_lo = na;
            if (na > m_hi) m_hi = na;
            dose_model_free(s.m[k]);
        }
        double floor_s = (double)c[d].nfev * t_rhs + (double)c[d].ndecomp * t_lu;
        printf("%-9s %9.1f %7llu %7llu %6llu %6llu %2zu-%-2zu %8.1f %8.1f %10.1f %10.1f %6.2fx\n", drive_name(drives[d]),
               1e6 * t_cycle[d], (unsigned long long)c[d].nsteps, (unsigned long long)c[d].nfev,
               (unsigned long long)c[d].ndecomp, (unsigned long long)c[d].njac, m_lo, m_hi, 1e9 * t_rhs, 1e9 * t_lu,
               1e6 * floor_s, 1e9 * t_cycle[d] / (double)(c[d].nsteps + c[d].nrejected), t_cycle[d] / floor_s);
        dose_model_free(model[d]);
    }
}

/* 10 s of u = 1 from the default state in ticks of dt (dt = 10: one call): the right-hand
 * sides and the seconds it takes. */
static int held_input(int drive, double dt, unsigned long long *nfev, double *seconds)
{
    dose_model_t *m = dose_model_new(drive);
    if (m == NULL) return -1;
    const long ticks = (long)(10.0 / dt + 0.5);
    double t0 = now();
    for (long i = 0; i < ticks; i++)
        if (dose_step(m, dt, 1.0) != DOSE_OK) {
            fprintf(stderr, "dose_step: %s\n", dose_last_error(m));
            dose_model_free(m);
            return -1;
        }
    *seconds = now() - t0;
    dose_ode_stats_t st = {sizeof st, 0, 0, 0, 0, 0, 0, 0.0, 0, 0};
    dose_get_stats(m, &st);
    *nfev = st.nfev;
    dose_model_free(m);
    return 0;
}

static void tick_table(int repeat)
{
    static const double dts[3] = {10.0, 1e-3, 1e-4};
    static const char *const names[3] = {"one call", "1 kHz", "10 kHz"};
    printf("\n10 s of held input (u = 1) from the default state: one dose_step call against ticks\n");
    printf("%-9s %-8s %10s %10s %8s %8s\n", "drive", "calls", "nfev", "ms", "nfev x", "time x");
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        unsigned long long nfev[3] = {0, 0, 0};
        double best[3] = {1e30, 1e30, 1e30};
        for (int trial = 0; trial < repeat; trial++)
            for (int k = 0; k < 3; k++) {
                double s;
                if (held_input(drive, dts[k], &nfev[k], &s) != 0) exit(1);
                if (s < best[k]) best[k] = s;
            }
        for (int k = 0; k < 3; k++)
            printf("%-9s %-8s %10llu %10.2f %7.2fx %7.2fx\n", drive_name(drive), names[k], nfev[k], 1e3 * best[k],
                   (double)nfev[k] / (double)nfev[0], best[k] / best[0]);
    }
}

int main(int argc, char **argv)
{
    int repeat = 5;
    if (argc == 4 && strcmp(argv[1], "--cycles") == 0) {
        int drive = strcmp(argv[2], "cam") == 0 ? DOSE_DRIVE_CAM : DOSE_DRIVE_HYDRAULIC;
        dose_model_t *m = dose_model_new(drive);
        dose_cycle_t c;
        for (int k = atoi(argv[3]); k > 0; k--)
            if (m == NULL || first_cycle(m, &c) != DOSE_OK) return 1;
        printf("%s: %llu steps, %llu rejected, %llu nfev, %.9f mL\n", drive_name(drive),
               (unsigned long long)c.nsteps, (unsigned long long)c.nrejected, (unsigned long long)c.nfev,
               c.v_delivered * 1e6);
        dose_model_free(m);
        return 0;
    }
    if (argc == 3 && strcmp(argv[1], "--repeat") == 0) {
        repeat = atoi(argv[2]);
    } else if (argc != 1) {
        fprintf(stderr, "usage: %s [--repeat N] | --cycles hydraulic|cam N\n", argv[0]);
        return 2;
    }
    if (repeat < 1) repeat = 1;
    printf("libdose %s\n", dose_version_string());
    floor_table(repeat);
    tick_table(repeat < 3 ? repeat : 3);
    return 0;
}

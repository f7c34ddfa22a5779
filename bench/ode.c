/*
 * bench/ode - the integrator's cost: steps, right-hand-side evaluations and nanoseconds per step
 * of libdose's DOPRI5, side by side with SUNDIALS ARKODE's ERKStep on its Dormand-Prince 7-4-5
 * table at the same rtol/atol (when libsundials-dev is installed: HAVE_SUNDIALS).
 *
 * Figures only, never pass/fail. Both solvers integrate the same problem from the same start to
 * the same end (ARKODE with a stop time there, so that neither steps past it); the error column
 * is the max-norm distance of the end state from a libdose run at rtol = atol = 1e-13.
 * ARKODE uses its default PID controller and a WRMS norm of the same weights, so its step counts
 * differ; ns/step is the fair comparison of per-step overhead.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "dose.h"

#ifdef HAVE_SUNDIALS
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#endif

#define NMAX 20
#define MIN_SECONDS 0.2

typedef struct problem {
    const char *name;
    size_t n;
    dose_rhs_fn f;
    double t0, tend, rtol, atol;
    double y0[NMAX];
} problem_t;

static int arenstorf(double t, const double *y, double *f, void *user)
{
    const double amu = 0.012277471, amup = 1.0 - amu;
    double r1 = (y[0] + amu) * (y[0] + amu) + y[1] * y[1];
    double r2 = (y[0] - amup) * (y[0] - amup) + y[1] * y[1];
    (void)t, (void)user;
    r1 = r1 * sqrt(r1);
    r2 = r2 * sqrt(r2);
    f[0] = y[2];
    f[1] = y[3];
    f[2] = y[0] + 2 * y[3] - amup * (y[0] + amu) / r1 - amu * (y[0] - amup) / r2;
    f[3] = y[1] - 2 * y[2] - amup * y[1] / r1 - amu * y[1] / r2;
    return 0;
}

/* Lorenz-96 with 20 variables, forcing 8 (chaotic). */
static int lorenz96(double t, const double *y, double *f, void *user)
{
    const int n = 20;
    (void)t, (void)user;
    for (int i = 0; i < n; i++) {
        double ym1 = y[(i + n - 1) % n], ym2 = y[(i + n - 2) % n], yp1 = y[(i + 1) % n];
        f[i] = (yp1 - ym2) * ym1 - y[i] + 8.0;
    }
    return 0;
}

/* 10 masses in a chain between two walls, springs 1..11 of stiffness 1 + k/10, light damping:
 * 20 equations, smooth and not chaotic. */
static int chain(double t, const double *y, double *f, void *user)
{
    const int m = 10;
    (void)t, (void)user;
    for (int i = 0; i < m; i++) {
        double xl = i > 0 ? y[i - 1] : 0.0, xr = i < m - 1 ? y[i + 1] : 0.0;
        double kl = 1.0 + 0.1 * i, kr = 1.0 + 0.1 * (i + 1);
        f[i] = y[m + i];
        f[m + i] = kl * (xl - y[i]) + kr * (xr - y[i]) - 0.01 * y[m + i];
    }
    return 0;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct result {
    unsigned long long steps, accepted, rejected, nfev;
    double ns_per_step, us_per_run, err;
    int ok;
} result_t;

static double max_diff(const double *a, const double *b, size_t n)
{
    double d = 0.0;
    for (size_t i = 0; i < n; i++)
        d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

static int dose_run(const problem_t *p, double rtol, double atol, double *y)
{
    dose_ode_t *ode = dose_ode_new(p->n, p->f, NULL);
    double t;
    int rc;
    if (ode == NULL)
        return -1;
    dose_ode_set_tolerances(ode, rtol, atol);
    dose_ode_set_max_steps(ode, 0);
    memcpy(y, p->y0, p->n * sizeof *y);
    dose_ode_init(ode, p->t0, y);
    rc = dose_ode_advance(ode, p->tend, &t, y);
    dose_ode_free(ode);
    return rc;
}

static result_t bench_dose(const problem_t *p, const double *yref)
{
    result_t r;
    dose_ode_t *ode = dose_ode_new(p->n, p->f, NULL);
    dose_ode_stats_t s;
    double y[NMAX], t, start, elapsed;
    long reps = 0;

    memset(&r, 0, sizeof r);
    dose_ode_set_tolerances(ode, p->rtol, p->atol);
    dose_ode_set_max_steps(ode, 0);
    start = now();
    do {
        memcpy(y, p->y0, p->n * sizeof *y);
        dose_ode_init(ode, p->t0, y);
        if (dose_ode_advance(ode, p->tend, &t, y) != DOSE_OK)
            break;
        reps++;
        elapsed = now() - start;
    } while (elapsed < MIN_SECONDS);
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    dose_ode_get_stats(ode, &s);
    dose_ode_free(ode);
    if (reps == 0)
        return r;
    r.ok = 1;
    r.steps = (unsigned long long)s.nsteps / (unsigned long long)reps;
    r.accepted = (unsigned long long)s.naccept / (unsigned long long)reps;
    r.rejected = (unsigned long long)s.nreject / (unsigned long long)reps;
    r.nfev = (unsigned long long)s.nfev / (unsigned long long)reps;
    r.us_per_run = 1e6 * elapsed / (double)reps;
    r.ns_per_step = 1e9 * elapsed / (double)(reps * (long)r.steps);
    r.err = max_diff(y, yref, p->n);
    return r;
}

#ifdef HAVE_SUNDIALS
static int ark_rhs(realtype t, N_Vector y, N_Vector ydot, void *user)
{
    const problem_t *p = user;
    return p->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), NULL);
}

static result_t bench_arkode(const problem_t *p, const double *yref)
{
    result_t r;
    problem_t user = *p; /* ARKODE's user data is not const */
    SUNContext ctx;
    N_Vector y;
    void *mem;
    double start, elapsed;
    long reps = 0;
    long nst = 0, natt = 0, netf = 0, nfe = 0;
    realtype t;

    memset(&r, 0, sizeof r);
    if (SUNContext_Create(NULL, &ctx) != 0)
        return r;
    y = N_VNew_Serial((sunindextype)p->n, ctx);
    memcpy(N_VGetArrayPointer(y), p->y0, p->n * sizeof(double));
    mem = ERKStepCreate(ark_rhs, p->t0, y, ctx);
    ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5);
    ERKStepSStolerances(mem, p->rtol, p->atol);
    ERKStepSetMaxNumSteps(mem, -1); /* unlimited */
    ERKStepSetUserData(mem, &user);
    start = now();
    do {
        memcpy(N_VGetArrayPointer(y), p->y0, p->n * sizeof(double));
        ERKStepReInit(mem, ark_rhs, p->t0, y);
        ERKStepSetStopTime(mem, p->tend);
        if (ERKStepEvolve(mem, p->tend, y, &t, ARK_NORMAL) < 0)
            break;
        if (reps == 0) { /* counters of one run (ReInit resets them) */
            ERKStepGetNumSteps(mem, &nst);
            ERKStepGetNumStepAttempts(mem, &natt);
            ERKStepGetNumErrTestFails(mem, &netf);
            ERKStepGetNumRhsEvals(mem, &nfe);
        }
        reps++;
        elapsed = now() - start;
    } while (elapsed < MIN_SECONDS);
    if (reps > 0) {
        r.ok = 1;
        r.steps = (unsigned long long)natt;
        r.accepted = (unsigned long long)nst;
        r.rejected = (unsigned long long)netf;
        r.nfev = (unsigned long long)nfe;
        r.us_per_run = 1e6 * elapsed / (double)reps;
        r.ns_per_step = 1e9 * elapsed / ((double)reps * (double)natt);
        r.err = max_diff(N_VGetArrayPointer(y), yref, p->n);
    }
    ERKStepFree(&mem);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
    return r;
}
#endif

static void print_row(const char *problem, const char *solver, const result_t *r)
{
    if (!r->ok) {
        printf("%-22s %-16s failed\n", problem, solver);
        return;
    }
    printf("%-22s %-16s %7llu %7llu %6llu %8llu %9.1f %10.2f %10.2e\n", problem, solver, r->steps,
           r->accepted, r->rejected, r->nfev, r->ns_per_step, r->us_per_run, r->err);
}

int main(void)
{
    problem_t problems[4];
    size_t np = 0;
    memset(problems, 0, sizeof problems);

    problems[np] = (problem_t){"Arenstorf 1e-7", 4, arenstorf, 0.0, 17.0652165601579625588917206249,
                               1e-7, 1e-7, {0.994, 0.0, 0.0, -2.00158510637908252240537862224}};
    np++;
    problems[np] = problems[0];
    problems[np].name = "Arenstorf 1e-10";
    problems[np].rtol = problems[np].atol = 1e-10;
    np++;
    problems[np] = (problem_t){"chain n=20 1e-8", 20, chain, 0.0, 20.0, 1e-8, 1e-8, {0}};
    problems[np].y0[0] = 1.0;
    problems[np].y0[15] = -0.5;
    np++;
    problems[np] = (problem_t){"Lorenz-96 n=20 1e-8", 20, lorenz96, 0.0, 2.0, 1e-8, 1e-8, {0}};
    for (int i = 0; i < 20; i++)
        problems[np].y0[i] = 8.0 + (i == 0 ? 0.01 : 0.0) + 0.1 * sin(i);
    np++;

    printf("ODE integrators: libdose DOPRI5 vs SUNDIALS ARKODE ERKStep (Dormand-Prince 7-4-5)\n");
    printf("steps = attempts; err = max |y_end - y_ref| (y_ref: libdose at 1e-13)\n\n");
    printf("%-22s %-16s %7s %7s %6s %8s %9s %10s %10s\n", "problem", "solver", "steps", "accept",
           "reject", "nfev", "ns/step", "us/run", "err");
    for (size_t k = 0; k < np; k++) {
        const problem_t *p = &problems[k];
        double yref[NMAX];
        if (dose_run(p, 1e-13, 1e-13, yref) != DOSE_OK) {
            printf("%s: reference run failed\n", p->name);
            continue;
        }
        result_t d = bench_dose(p, yref);
        print_row(p->name, "libdose dopri5", &d);
#ifdef HAVE_SUNDIALS
        result_t a = bench_arkode(p, yref);
        print_row(p->name, "ARKODE ERK DP5", &a);
        if (d.ok && a.ok)
            printf("%-22s %-16s ns/step ARKODE/libdose = %.2f, time per run ARKODE/libdose = %.2f\n",
                   "", "ratio", a.ns_per_step / d.ns_per_step, a.us_per_run / d.us_per_run);
#endif
    }
#ifndef HAVE_SUNDIALS
    printf("\n(SUNDIALS not installed: no ARKODE comparison)\n");
#endif
    return 0;
}

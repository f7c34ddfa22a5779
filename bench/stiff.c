/* bench/stiff.c - one default dosing cycle of each drive: libdose DOPRI5 and libdose RODAS4
 * against SUNDIALS CVODE (BDF, dense direct linear solver, difference-quotient Jacobian; with its
 * defaults, and tuned: "cvode-t") on the same C right-hand side, root functions and mode logic
 * of the model, at a range of tolerances.
 * Errors of v_delivered and duration are relative to a DOPRI5 run at rtol 1e-10. Prints cycles/s,
 * steps, RHS evaluations, Jacobians, LU factorizations, and the speed ratios at the same rtol
 * and at matched accuracy. Figures, not tests.
 *
 *   build/bench/stiff [--repeat N] [--min-time S] [--tsv | --cvode-sweep]
 *
 * --repeat N: timing trials per configuration, interleaved over the configurations, the best is
 * kept (default 3); each trial repeats the cycle for at least --min-time seconds (default 0.2). --tsv: machine-readable rows (read by
 * bench/stiff_scipy.py, which adds SciPy's solve_ivp and prints the combined table).
 *
 * The CVODE run loop (compiled only when SUNDIALS is installed: HAVE_SUNDIALS) uses the
 * library's documented internal run interface (src/model/run.h): the drive's own operations
 * (rhs, roots, root directions, pack/unpack, state scales), dose_run_begin to start the cycle
 * and dose_run_apply_roots for the mode changes and the cycle controller; it locates every
 * event with CVODE's rootfinding in CV_ONE_STEP mode with a stop time and calls CVodeReInit at
 * every restart the drive asks for. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dose.h"

#ifdef HAVE_SUNDIALS
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "model/model_internal.h"
#include "model/run.h"
#endif

/* cvode: CVODE's defaults (BDF up to order 5, dense LU, difference-quotient Jacobian).
 * cvode-t: tuned for this model: BDF stability limit detection (CVodeSetStabLimDet; orders 3-5
 * are not A-stable and the model's lightly damped hydraulic modes cap their steps) and up to 20
 * error-test failures per step (CVODE's 7 end the default cam cycle at rtol 1e-6, where the
 * delivery valve's sqrt law has an infinite derivative).
 * cvode-j: CVODE's defaults with the drive's analytic Jacobian (the one libdose's stiff methods
 * use, src/model/drives/NAME_jacobian.c).
 * cvode-best: the strongest CVODE a user could run, per drive and rtol: the fastest of the grid
 * of settings in cvode_grid (the analytic Jacobian or difference quotients, stability limit
 * detection, the maximum order, how often the Newton matrix is set up, the nonlinear
 * convergence coefficient; always 20 error-test failures), picked by short timings
 * (best_settings), then timed like every other row; --cvode-sweep prints the whole grid. */
enum { SOLVER_DOPRI5, SOLVER_RODAS4, SOLVER_RODAS5P, SOLVER_CVODE, SOLVER_CVODE_TUNED, SOLVER_CVODE_JAC,
       SOLVER_CVODE_BEST, N_SOLVERS };
static const char *const solver_names[N_SOLVERS] = {"dopri5", "rodas4", "rodas5p", "cvode", "cvode-t", "cvode-j",
                                                    "cvode-best"};
static const int libdose_methods[SOLVER_CVODE] = {DOSE_METHOD_DOPRI5, DOSE_METHOD_RODAS4, DOSE_METHOD_RODAS5P};
enum { N_DRIVES = 2, N_RTOLS = 5, MAX_ROWS = N_DRIVES * N_SOLVERS * N_RTOLS };
static const int drives[N_DRIVES] = {DOSE_DRIVE_HYDRAULIC, DOSE_DRIVE_CAM};
static const char *const drive_names[N_DRIVES] = {"hydraulic", "cam"};
static const double rtols[N_RTOLS] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
#define REFERENCE_RTOL 1e-10

static double now(void)
{
    struct timespec ts;
    /* the process's CPU time: on a shared machine the time other processes run does not count */
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One measured configuration: the figures and work of one cycle, the best time per cycle. */
typedef struct row {
    int drive, solver, ok;
    double rtol;
    double duration, v_delivered;
    unsigned long long steps, rejected, nfev, njac, nlu, nevents;
    double seconds;
    double err_vdel, err_dur;
} row_t;

static double row_error(const row_t *r) { return fmax(r->err_vdel, r->err_dur); }

/* ---- libdose ------------------------------------------------------------------------------- */

static dose_model_t *libdose_open(int drive, int method, double rtol)
{
    dose_model_t *m = dose_model_new(drive);
    if (m == NULL) return NULL;
    if (dose_set(m, "solver.method", (double)method) != DOSE_OK || dose_set(m, "solver.rtol", rtol) != DOSE_OK ||
        dose_set(m, "solver.max_steps", 1e8) != DOSE_OK) {
        dose_model_free(m);
        return NULL;
    }
    return m;
}

/* The first cycle from the default state. */
static int libdose_cycle(void *ctx, row_t *r)
{
    dose_model_t *m = ctx;
    dose_cycle_t c;
    dose_reset(m);
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    int rc = dose_run_cycle(m, &c);
    if (rc != DOSE_OK) {
        fprintf(stderr, "dose_run_cycle: %s\n", dose_last_error(m));
        return -1;
    }
    r->duration = c.duration, r->v_delivered = c.v_delivered;
    r->steps = c.nsteps, r->rejected = c.nrejected, r->nfev = c.nfev;
    r->njac = c.njac, r->nlu = c.ndecomp, r->nevents = c.nevents;
    return 0;
}

/* ---- SUNDIALS CVODE on the model's own drive -------------------------------------------------- */

#ifdef HAVE_SUNDIALS
typedef struct cvode_run {
    SUNContext ctx;
    void *mem;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver ls;
    dose_model_t *m;
    unsigned long long nrhs;
} cvode_run_t;

static int cv_rhs(realtype t, N_Vector y, N_Vector ydot, void *user)
{
    cvode_run_t *cv = user;
    cv->nrhs++;
    return cv->m->ops->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), cv->m) == 0 ? 0 : -1;
}

/* The drive's analytic Jacobian (row-major) into CVODE's dense matrix (column-major). */
static int cv_jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector tmp1, N_Vector tmp2,
                  N_Vector tmp3)
{
    cvode_run_t *cv = user;
    const size_t n = cv->m->ops->n_states;
    double jac[DOSE_MODEL_MAX_STATES * DOSE_MODEL_MAX_STATES];
    (void)tmp1, (void)tmp2, (void)tmp3;
    if (cv->m->ops->jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy), jac, cv->m) != 0) return -1;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) SM_ELEMENT_D(J, (sunindextype)i, (sunindextype)j) = jac[i * n + j];
    return 0;
}

static int cv_roots(realtype t, N_Vector y, realtype *g, void *user)
{
    cvode_run_t *cv = user;
    return cv->m->ops->roots(t, N_VGetArrayPointer(y), g, cv->m) == 0 ? 0 : -1;
}

static void cvode_close(cvode_run_t *cv)
{
    if (cv == NULL) return;
    if (cv->mem != NULL) CVodeFree(&cv->mem);
    if (cv->ls != NULL) SUNLinSolFree(cv->ls);
    if (cv->A != NULL) SUNMatDestroy(cv->A);
    if (cv->y != NULL) N_VDestroy(cv->y);
    if (cv->ctx != NULL) SUNContext_Free(&cv->ctx);
    dose_model_free(cv->m);
    free(cv);
}

/* What a CVODE run changes from CVODE's defaults (0: the default). */
typedef struct cvode_settings {
    int analytic_jacobian;
    int stab_lim_det;
    int max_err_test_fails;
    int max_order;
    long lsetup_frequency;  /* CVodeSetLSetupFrequency (default 20) */
    double nonlin_conv_coef; /* CVodeSetNonlinConvCoef (default 0.1) */
} cvode_settings_t;

static const cvode_settings_t cvode_presets[N_SOLVERS] = {
    [SOLVER_CVODE_TUNED] = {0, 1, 20, 0, 0, 0.0},
    [SOLVER_CVODE_JAC] = {1, 0, 0, 0, 0, 0.0},
};

/* The grid cvode-best picks from: 2 x 2 x 3 x 3 x 2 = 72 settings. */
enum { GRID_ORDERS = 3, GRID_LSETUPS = 3, GRID_COEFS = 2, GRID_SIZE = 2 * 2 * GRID_ORDERS * GRID_LSETUPS * GRID_COEFS };
static cvode_settings_t cvode_grid(int k)
{
    static const int orders[GRID_ORDERS] = {2, 3, 5};
    static const long lsetups[GRID_LSETUPS] = {1, 5, 20};
    static const double coefs[GRID_COEFS] = {0.1, 0.3};
    cvode_settings_t set = {0, 0, 20, 0, 0, 0.0};
    set.nonlin_conv_coef = coefs[k % GRID_COEFS], k /= GRID_COEFS;
    set.lsetup_frequency = lsetups[k % GRID_LSETUPS], k /= GRID_LSETUPS;
    set.max_order = orders[k % GRID_ORDERS], k /= GRID_ORDERS;
    set.stab_lim_det = k % 2, k /= 2;
    set.analytic_jacobian = k % 2;
    return set;
}

static void print_settings(const cvode_settings_t *set)
{
    printf("jac %s, stald %d, maxord %d, lsetup %ld, nlcoef %.1f", set->analytic_jacobian ? "analytic" : "dq",
           set->stab_lim_det, set->max_order, set->lsetup_frequency, set->nonlin_conv_coef);
}

/* A model with the default parameters and CVODE set up on its drive: BDF, dense direct linear
 * solver with CVODE's default difference-quotient Jacobian or the drive's analytic one, the
 * model's rtol and atol_i = rtol * scale_i (as configure_solver in src/model/run.c), rootfinding
 * on the drive's root functions with their directions, and the settings' changes. */
static cvode_run_t *cvode_open(int drive, double rtol, const cvode_settings_t *set)
{
    cvode_run_t *cv = calloc(1, sizeof *cv);
    if (cv == NULL) return NULL;
    cv->m = libdose_open(drive, DOSE_METHOD_DOPRI5, rtol); /* the method is not used */
    if (cv->m == NULL) goto fail;
    const dose_drive_t *ops = cv->m->ops;
    sunindextype n = (sunindextype)ops->n_states;
    double scale[DOSE_MODEL_MAX_STATES];
    int directions[DOSE_ODE_MAX_ROOTS];
    if (SUNContext_Create(NULL, &cv->ctx) != 0) goto fail;
    if ((cv->y = N_VNew_Serial(n, cv->ctx)) == NULL) goto fail;
    ops->pack(cv->m, N_VGetArrayPointer(cv->y));
    if ((cv->mem = CVodeCreate(CV_BDF, cv->ctx)) == NULL) goto fail;
    if (CVodeInit(cv->mem, cv_rhs, 0.0, cv->y) != CV_SUCCESS) goto fail;
    if (CVodeSetUserData(cv->mem, cv) != CV_SUCCESS) goto fail;
    N_Vector atol = N_VNew_Serial(n, cv->ctx);
    if (atol == NULL) goto fail;
    ops->state_scales(cv->m, scale);
    for (sunindextype i = 0; i < n; i++) N_VGetArrayPointer(atol)[i] = rtol * scale[i];
    int rc = CVodeSVtolerances(cv->mem, rtol, atol); /* CVODE keeps a copy */
    N_VDestroy(atol);
    if (rc != CV_SUCCESS) goto fail;
    if ((cv->A = SUNDenseMatrix(n, n, cv->ctx)) == NULL) goto fail;
    if ((cv->ls = SUNLinSol_Dense(cv->y, cv->A, cv->ctx)) == NULL) goto fail;
    if (CVodeSetLinearSolver(cv->mem, cv->ls, cv->A) != CV_SUCCESS) goto fail;
    if (CVodeRootInit(cv->mem, (int)ops->n_roots, cv_roots) != CV_SUCCESS) goto fail;
    for (size_t i = 0; i < ops->n_roots; i++) directions[i] = ops->root_directions[i];
    if (CVodeSetRootDirection(cv->mem, directions) != CV_SUCCESS) goto fail;
    /* a watched root function may start exactly at 0 after a restart (v = 0 after a halt):
     * CVODE then keeps it inactive until it leaves 0, as libdose does; no warning for that */
    if (CVodeSetNoInactiveRootWarn(cv->mem) != CV_SUCCESS) goto fail;
    if (CVodeSetMaxNumSteps(cv->mem, 100000) != CV_SUCCESS) goto fail;
    if (set->analytic_jacobian) {
        /* the Jacobian resolves the valves' kinks to the solver's pressure tolerance, as
         * configure_solver in src/model/run.c tells it */
        cv->m->thresholds.pressure = rtol * scale[ops->pressure_state];
        cv->m->thresholds.speed = rtol * scale[ops->speed_state];
        if (CVodeSetJacFn(cv->mem, cv_jac) != CV_SUCCESS) goto fail;
    }
    if (set->stab_lim_det && CVodeSetStabLimDet(cv->mem, SUNTRUE) != CV_SUCCESS) goto fail;
    if (set->max_err_test_fails && CVodeSetMaxErrTestFails(cv->mem, set->max_err_test_fails) != CV_SUCCESS) goto fail;
    if (set->max_order && CVodeSetMaxOrd(cv->mem, set->max_order) != CV_SUCCESS) goto fail;
    if (set->lsetup_frequency && CVodeSetLSetupFrequency(cv->mem, set->lsetup_frequency) != CV_SUCCESS) goto fail;
    if (set->nonlin_conv_coef > 0.0 && CVodeSetNonlinConvCoef(cv->mem, set->nonlin_conv_coef) != CV_SUCCESS)
        goto fail;
    return cv;
fail:
    fprintf(stderr, "cvode: setup failed\n");
    cvode_close(cv);
    return NULL;
}

/* Add the work of the segment that ends (CVODE's counters restart at CVodeReInit). */
static void cvode_segment_stats(const cvode_run_t *cv, row_t *r)
{
    long nst = 0, netf = 0, ncfn = 0, njev = 0, nsetups = 0;
    CVodeGetNumSteps(cv->mem, &nst);
    CVodeGetNumErrTestFails(cv->mem, &netf);
    CVodeGetNumNonlinSolvConvFails(cv->mem, &ncfn);
    CVodeGetNumJacEvals(cv->mem, &njev);
    CVodeGetNumLinSolvSetups(cv->mem, &nsetups);
    r->steps += (unsigned long long)nst;
    r->rejected += (unsigned long long)(netf + ncfn);
    r->njac += (unsigned long long)njev;
    r->nlu += (unsigned long long)nsetups; /* each setup factorizes I - gamma J */
}

static int cvode_restart(cvode_run_t *cv, double t_end)
{
    dose_model_t *m = cv->m;
    m->ops->pack(m, N_VGetArrayPointer(cv->y));
    if (CVodeReInit(cv->mem, m->t, cv->y) != CV_SUCCESS) return -1;
    return CVodeSetStopTime(cv->mem, t_end) == CV_SUCCESS ? 0 : -1;
}

/* One dosing cycle from the default state, the loop of src/model/run.c (integrate() with
 * CONTROL_CYCLE) with CVODE as the integrator. */
static int cvode_cycle(void *ctx, row_t *r)
{
    cvode_run_t *cv = ctx;
    dose_model_t *m = cv->m;
    const dose_drive_t *ops = m->ops;
    dose_reset(m);
    if (dose_model_validate(m) != DOSE_OK) {
        fprintf(stderr, "cvode: %s\n", dose_last_error(m));
        return -1;
    }
    dose_run_begin(m, CONTROL_CYCLE, 1.0);
    run_context_t *run = &m->run;

    double t_start = m->t, v_out0 = m->plant.v_out, t_end = m->t + m->params.cycle_t_max;
    r->steps = r->rejected = r->njac = r->nlu = 0;
    cv->nrhs = 0;
    if (CVodeSetInitStep(cv->mem, 0.0) != CV_SUCCESS || cvode_restart(cv, t_end) != 0) return -1;
    const double *y = N_VGetArrayPointer(cv->y);
    while (m->t < t_end && !run->cycle_done) {
        realtype t = m->t;
        int flag = CVode(cv->mem, t_end, cv->y, &t, CV_ONE_STEP);
        if (flag < 0) {
            fprintf(stderr, "cvode: CVode failed (%s) at t = %.9g s\n", CVodeGetReturnFlagName(flag), t);
            return -1;
        }
        m->t = t;
        ops->unpack(m, y, &m->plant);
        if (flag == CV_ROOT_RETURN) {
            int found[DOSE_ODE_MAX_ROOTS], which[DOSE_ODE_MAX_ROOTS];
            CVodeGetRootInfo(cv->mem, found);
            for (size_t i = 0; i < ops->n_roots; i++) which[i] = found[i] != 0;
            run->nevents++;
            if (dose_run_apply_roots(m, which) & DOSE_SEGMENT_RESTART) {
                /* restart with CVODE's own initial step estimate (restarting with the last
                 * step size, as the model's run loop does, gave CVODE mixed results and one
                 * failure: bench/README.md) */
                cvode_segment_stats(cv, r);
                if (cvode_restart(cv, t_end) != 0) return -1;
            }
        } else if (flag == CV_TSTOP_RETURN) {
            break;
        }
    }
    cvode_segment_stats(cv, r);
    r->nfev = cv->nrhs; /* every call: steps, Newton iterations and Jacobian columns */
    r->nevents = run->nevents;
    r->duration = m->t - t_start;
    r->v_delivered = m->plant.v_out - v_out0;
    if (!run->cycle_done) {
        fprintf(stderr, "cvode: the cycle did not end (t = %g s)\n", m->t);
        return -1;
    }
    return 0;
}
#endif

/* ---- timing -------------------------------------------------------------------------------- */

typedef int (*cycle_fn)(void *ctx, row_t *r);

/* The best time per cycle over `repeat` trials of at least min_time seconds each. */
static int measure(cycle_fn cycle, void *ctx, int repeat, double min_time, row_t *r)
{
    r->seconds = HUGE_VAL;
    for (int k = 0; k < repeat; k++) {
        int reps = 0;
        double t0 = now(), t1;
        do {
            if (cycle(ctx, r) != 0) return -1;
            reps++;
            t1 = now();
        } while (t1 - t0 < min_time);
        r->seconds = fmin(r->seconds, (t1 - t0) / reps);
    }
    return 0;
}

#ifdef HAVE_SUNDIALS
/* cvode-best's settings per drive and rtol, picked once (the further trials reuse them). */
static cvode_settings_t best_found[N_DRIVES][N_RTOLS];
static int best_known[N_DRIVES][N_RTOLS];

static int rtol_index(double rtol)
{
    for (int k = 0; k < N_RTOLS; k++)
        if (rtols[k] == rtol) return k;
    return -1;
}

/* One timing of CVODE with the settings (seconds per cycle), or HUGE_VAL when it fails. */
static double cvode_time(int d, double rtol, const cvode_settings_t *set, int repeat, double min_time)
{
    row_t r;
    memset(&r, 0, sizeof r);
    cvode_run_t *cv = cvode_open(drives[d], rtol, set);
    int rc = cv != NULL ? measure(cvode_cycle, cv, repeat, min_time, &r) : -1;
    cvode_close(cv);
    return rc == 0 ? r.seconds : HUGE_VAL;
}

/* The grid timed once each, then its fastest BEST_FINALISTS again with three trials: the
 * fastest of those. Picked once per drive and rtol (the further trials reuse it). */
#define BEST_FINALISTS 6
static const cvode_settings_t *best_settings(int d, double rtol, double min_time)
{
    const int k = rtol_index(rtol);
    if (k < 0) return NULL;
    if (!best_known[d][k]) {
        double seconds[GRID_SIZE];
        int finalist[BEST_FINALISTS], nf = 0;
        for (int g = 0; g < GRID_SIZE; g++) {
            const cvode_settings_t set = cvode_grid(g);
            seconds[g] = cvode_time(d, rtol, &set, 1, 0.25 * min_time);
        }
        for (int f = 0; f < BEST_FINALISTS; f++) { /* the fastest, the next fastest, ... */
            int pick = -1;
            for (int g = 0; g < GRID_SIZE; g++)
                if (seconds[g] < HUGE_VAL && (pick < 0 || seconds[g] < seconds[pick])) pick = g;
            if (pick < 0) break;
            finalist[nf++] = pick;
            seconds[pick] = HUGE_VAL;
        }
        double fastest = HUGE_VAL;
        for (int f = 0; f < nf; f++) {
            const cvode_settings_t set = cvode_grid(finalist[f]);
            double t = cvode_time(d, rtol, &set, 3, 0.25 * min_time);
            if (t < fastest) {
                fastest = t;
                best_found[d][k] = set;
                best_known[d][k] = 1;
            }
        }
        if (!best_known[d][k]) return NULL;
    }
    return &best_found[d][k];
}
#endif

static int run_config(int d, int solver, double rtol, int repeat, double min_time, row_t *r)
{
    int rc = -1;
    memset(r, 0, sizeof *r);
    r->drive = d, r->solver = solver, r->rtol = rtol;
    if (solver >= SOLVER_CVODE) {
#ifdef HAVE_SUNDIALS
        const cvode_settings_t *set = &cvode_presets[solver];
        if (solver == SOLVER_CVODE_BEST) set = best_settings(d, rtol, min_time);
        cvode_run_t *cv = set != NULL ? cvode_open(drives[d], rtol, set) : NULL;
        if (cv != NULL) rc = measure(cvode_cycle, cv, repeat, min_time, r);
        cvode_close(cv);
#endif
    } else {
        dose_model_t *m = libdose_open(drives[d], libdose_methods[solver], rtol);
        if (m != NULL) rc = measure(libdose_cycle, m, repeat, min_time, r);
        dose_model_free(m);
    }
    r->ok = rc == 0;
    return rc;
}

/* The fastest row of a solver on a drive at least as accurate as `error`, or NULL. */
static const row_t *fastest_within(const row_t *rows, int nrows, int d, int solver, double error)
{
    const row_t *best = NULL;
    for (int i = 0; i < nrows; i++) {
        const row_t *x = &rows[i];
        if (x->ok && x->drive == d && x->solver == solver && row_error(x) <= error &&
            (best == NULL || x->seconds < best->seconds))
            best = x;
    }
    return best;
}

static const row_t *find_row(const row_t *rows, int nrows, int d, int solver, double rtol)
{
    for (int i = 0; i < nrows; i++)
        if (rows[i].ok && rows[i].drive == d && rows[i].solver == solver && rows[i].rtol == rtol) return &rows[i];
    return NULL;
}

static void print_ratios(const row_t *rows, int nrows, int d)
{
    for (int k = 0; k < N_RTOLS; k++) {
        const row_t *ro = find_row(rows, nrows, d, SOLVER_RODAS5P, rtols[k]);
        if (ro == NULL) continue;
        printf("%-9s rodas5p %6.0e (err %.1e, %8.1f cycles/s)", drive_names[d], rtols[k], row_error(ro), 1.0 / ro->seconds);
        for (int s = 0; s < N_SOLVERS; s++) {
            if (s == SOLVER_RODAS5P) continue;
            const row_t *same = find_row(rows, nrows, d, s, rtols[k]);
            const row_t *match = fastest_within(rows, nrows, d, s, row_error(ro));
            if (same == NULL) continue;
            printf("  / %s: %6.1fx same rtol, ", solver_names[s], same->seconds / ro->seconds);
            if (match != NULL)
                printf("%6.1fx matched (rtol %.0e)", match->seconds / ro->seconds, match->rtol);
            else
                printf("  none as accurate");
        }
        printf("\n");
    }
}

#ifdef HAVE_SUNDIALS
/* --cvode-sweep: CVODE on both drives at rtol 1e-4, 1e-6 and 1e-8 over the settings a user would
 * try (the analytic Jacobian or difference quotients, stability limit detection, the maximum
 * order, how often the Newton matrix is set up, the nonlinear convergence coefficient), always
 * with 20 error-test failures (the cam cycle fails with CVODE's 7 at some rtol): where
 * the grid cvode-best picks from. */
static int cvode_sweep(double min_time)
{
    static const double sweep_rtols[3] = {1e-4, 1e-6, 1e-8};
    printf("%-9s %6s %-8s %5s %6s %6s %6s %10s %8s %9s %9s\n", "drive", "rtol", "jac", "stald", "maxord", "lsetup",
           "nlcoef", "cycles/s", "steps", "nfev", "err");
    for (int d = 0; d < N_DRIVES; d++) {
        row_t ref;
        if (run_config(d, SOLVER_DOPRI5, REFERENCE_RTOL, 1, 0.0, &ref) != 0) return 1;
        for (int k = 0; k < 3; k++)
            for (int g = 0; g < GRID_SIZE; g++) {
                const cvode_settings_t set = cvode_grid(g);
                row_t r;
                memset(&r, 0, sizeof r);
                cvode_run_t *cv = cvode_open(drives[d], sweep_rtols[k], &set);
                int rc = cv != NULL ? measure(cvode_cycle, cv, 1, min_time, &r) : -1;
                cvode_close(cv);
                printf("%-9s %6.0e %-8s %5d %6d %6ld %6.1f ", drive_names[d], sweep_rtols[k],
                       set.analytic_jacobian ? "analytic" : "dq", set.stab_lim_det, set.max_order,
                       set.lsetup_frequency, set.nonlin_conv_coef);
                if (rc != 0) {
                    printf("%10s\n", "failed");
                    continue;
                }
                double err = fmax(fabs(r.v_delivered / ref.v_delivered - 1.0), fabs(r.duration / ref.duration - 1.0));
                printf("%10.1f %8llu %9llu %9.1e\n", 1.0 / r.seconds, r.steps, r.nfev, err);
            }
    }
    return 0;
}
#endif

int main(int argc, char **argv)
{
    int repeat = 3, tsv = 0;
    double min_time = 0.2;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
            repeat = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--min-time") == 0 && i + 1 < argc) {
            min_time = atof(argv[++i]);
        } else if (strcmp(argv[i], "--tsv") == 0) {
            tsv = 1;
#ifdef HAVE_SUNDIALS
        } else if (strcmp(argv[i], "--cvode-sweep") == 0) {
            return cvode_sweep(min_time);
#endif
        } else {
            fprintf(stderr, "usage: %s [--repeat N] [--min-time S] [--tsv | --cvode-sweep]\n", argv[0]);
            return 2;
        }
    }
    if (repeat < 1) repeat = 1;
#ifdef HAVE_SUNDIALS
    const int n_solvers = N_SOLVERS;
#else
    const int n_solvers = SOLVER_CVODE; /* built without SUNDIALS: no CVODE rows */
#endif
    static row_t rows[MAX_ROWS];
    row_t refs[N_DRIVES];
    int nrows = 0;
    for (int d = 0; d < N_DRIVES; d++) {
        if (run_config(d, SOLVER_DOPRI5, REFERENCE_RTOL, 1, 0.0, &refs[d]) != 0) return 1;
        for (int k = 0; k < N_RTOLS; k++)
            for (int s = 0; s < n_solvers; s++) {
                row_t *x = &rows[nrows++];
                if (run_config(d, s, rtols[k], 1, min_time, x) != 0) continue;
                x->err_vdel = fabs(x->v_delivered / refs[d].v_delivered - 1.0);
                x->err_dur = fabs(x->duration / refs[d].duration - 1.0);
            }
    }
    /* further timing trials interleaved over all configurations, so that a burst of load from
     * other processes does not hit every trial of one configuration */
    for (int trial = 1; trial < repeat; trial++)
        for (int i = 0; i < nrows; i++) {
            row_t again;
            if (rows[i].ok && run_config(rows[i].drive, rows[i].solver, rows[i].rtol, 1, min_time, &again) == 0)
                rows[i].seconds = fmin(rows[i].seconds, again.seconds);
        }

    if (!tsv)
        printf("%-9s %-7s %6s %10s %8s %8s %9s %6s %6s %6s %9s %9s\n", "drive", "solver", "rtol", "cycles/s",
               "steps", "rejected", "nfev", "njac", "nLU", "events", "err_vdel", "err_dur");
    for (int d = 0; d < N_DRIVES; d++) {
        if (tsv)
            printf("ref\t%s\t%.17g\t%.17g\t%.0e\n", drive_names[d], refs[d].duration, refs[d].v_delivered,
                   REFERENCE_RTOL);
        else
            printf("%-9s reference: dopri5 rtol %.0e: duration %.12g s, v_delivered %.12g m^3\n", drive_names[d],
                   REFERENCE_RTOL, refs[d].duration, refs[d].v_delivered);
        for (int i = 0; i < nrows; i++) {
            const row_t *x = &rows[i];
            if (x->drive != d) continue;
            if (!x->ok) {
                if (tsv)
                    printf("fail\t%s\t%s\t%.0e\n", drive_names[d], solver_names[x->solver], x->rtol);
                else
                    printf("%-9s %-7s %6.0e     failed (the message is on stderr)\n", drive_names[d],
                           solver_names[x->solver], x->rtol);
            } else if (tsv) {
                printf("row\t%s\t%s\t%.0e\t%.6g\t%llu\t%llu\t%llu\t%llu\t%llu\t%llu\t%.17g\t%.17g\n",
                       drive_names[d], solver_names[x->solver], x->rtol, 1.0 / x->seconds, x->steps, x->rejected,
                       x->nfev, x->njac, x->nlu, x->nevents, x->duration, x->v_delivered);
            } else {
                printf("%-9s %-7s %6.0e %10.1f %8llu %8llu %9llu %6llu %6llu %6llu %9.1e %9.1e\n",
                       drive_names[d], solver_names[x->solver], x->rtol, 1.0 / x->seconds, x->steps, x->rejected,
                       x->nfev, x->njac, x->nlu, x->nevents, x->err_vdel, x->err_dur);
            }
        }
    }
#ifdef HAVE_SUNDIALS
    for (int d = 0; d < N_DRIVES; d++)
        for (int k = 0; k < N_RTOLS; k++) {
            if (!best_known[d][k]) continue;
            printf(tsv ? "best\t%s\t%.0e\t" : "cvode-best %-9s rtol %.0e: ", drive_names[d], rtols[k]);
            print_settings(&best_found[d][k]);
            printf("\n");
        }
#endif
    if (!tsv) {
        printf("\nratios: rodas5p (the default) cycles/s over the other's, at the same rtol and at matched\n"
               "accuracy (the other's fastest run whose error max(err_vdel, err_dur) is at most rodas5p's)\n");
        for (int d = 0; d < N_DRIVES; d++) print_ratios(rows, nrows, d);
    }
    return 0;
}

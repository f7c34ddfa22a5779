/*
 * fuzz_ode.c - libFuzzer target: dose_ode on random small problems with roots.
 *
 * The input bytes choose a problem y' = A y + b + k y0^2 (n <= 4, with a right-hand side that
 * may refuse a region of the state, recoverably or not), up to 4 root functions
 * g_i = c_i . y + d_i + e_i (t - t0) with directions, a method, tolerances, t0 (up to 1e15 s
 * from 0, either sign), tout either side of it, and how the run goes: dose_ode_advance or
 * dose_ode_step, a restart with dose_ode_init or going on after a root, a method switch, a
 * dense-output probe. What is checked besides ASan and UBSan:
 *   - a success (DOSE_OK, DOSE_ROOT) never carries a non-finite time or state;
 *   - DOSE_OK is at tout exactly; roots come in order, between t0 and tout;
 *   - at a reported root each reported g_i is 0 to its round-off and to the time tolerance of
 *     the location, and dose_ode_root_info's direction is the one asked for;
 *   - dose_ode_dense inside the last step succeeds and gives finite values.
 * A violated check aborts (a finding). Build and run: `make fuzz-ode` (this target alone) or
 * `make fuzz` (every target), FUZZ_SECONDS seconds from the seeds in tests/fuzz/corpus/fuzz_ode
 * (docs/ode.md, "Fuzzing"; docs/testing.md).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dose.h"

#define MAX_N 4
#define MAX_G 4
#define MAX_CALLS 40
#define STEP_BUDGET 5000u

struct problem {
    size_t n, ng;
    double a[MAX_N][MAX_N], b[MAX_N], k;
    double c[MAX_G][MAX_N], d[MAX_G], e[MAX_G];
    int dir[MAX_G];
    double t0;
    double refuse_above; /* |y0| beyond it: the right-hand side refuses */
    int refuse_fatal;    /* ... with < 0 instead of > 0 */
};

/* The input read as a stream; past its end every value is 0. */
struct bytes {
    const uint8_t *p;
    size_t left;
};

static unsigned byte(struct bytes *in)
{
    if (in->left == 0)
        return 0;
    in->left--;
    return *in->p++;
}

/* A coefficient in [-range, range], 0 and +-range exactly reachable. */
static double coef(struct bytes *in, double range)
{
    return range * ((double)byte(in) - 128.0) / 127.0;
}

static double magnitude(struct bytes *in, int lo, int hi)
{
    return pow(10.0, lo + (double)(byte(in) % (unsigned)(hi - lo + 1)));
}

static void fail(const char *what, double t)
{
    fprintf(stderr, "fuzz_ode: %s (t = %.17g)\n", what, t);
    abort();
}

static int rhs(double t, const double *y, double *f, void *user)
{
    const struct problem *p = user;
    size_t i, j;
    (void)t;
    if (fabs(y[0]) > p->refuse_above)
        return p->refuse_fatal ? -1 : 1;
    for (i = 0; i < p->n; i++) {
        f[i] = p->b[i];
        for (j = 0; j < p->n; j++)
            f[i] += p->a[i][j] * y[j];
    }
    f[0] += p->k * y[0] * y[0];
    return 0;
}

static int roots(double t, const double *y, double *g, void *user)
{
    const struct problem *p = user;
    size_t i, j;
    for (i = 0; i < p->ng; i++) {
        g[i] = p->d[i] + p->e[i] * (t - p->t0);
        for (j = 0; j < p->n; j++)
            g[i] += p->c[i][j] * y[j];
    }
    return 0;
}

static void read_problem(struct bytes *in, struct problem *p)
{
    size_t i, j;
    memset(p, 0, sizeof *p);
    p->n = 1 + byte(in) % MAX_N;
    p->ng = 1 + byte(in) % MAX_G;
    for (i = 0; i < p->n; i++) {
        for (j = 0; j < p->n; j++)
            p->a[i][j] = coef(in, byte(in) % 4 == 0 ? 1000.0 : 2.0);
        p->b[i] = coef(in, 5.0);
    }
    p->k = byte(in) % 3 == 0 ? coef(in, 1.0) : 0.0;
    for (i = 0; i < p->ng; i++) {
        for (j = 0; j < p->n; j++)
            p->c[i][j] = coef(in, 1.0);
        p->d[i] = coef(in, 1.0);
        p->e[i] = byte(in) % 2 ? coef(in, 1.0) : 0.0;
        p->dir[i] = (int)(byte(in) % 3) - 1;
    }
    p->refuse_above = byte(in) % 4 == 0 ? magnitude(in, 0, 3) : HUGE_VAL;
    p->refuse_fatal = byte(in) % 2;
    switch (byte(in) % 4) {
    case 0: p->t0 = 0.0; break;
    case 1: p->t0 = coef(in, 10.0); break;
    default: p->t0 = (byte(in) % 2 ? -1.0 : 1.0) * magnitude(in, 0, 15) * (1.0 + byte(in) / 256.0);
    }
}

/* The size of g_i's terms at (t, y): round-off makes a located root's |g_i| a few ulps of it. */
static double g_terms(const struct problem *p, size_t i, double t, const double *y)
{
    double terms = fabs(p->d[i]) + fabs(p->e[i] * (t - p->t0));
    size_t j;
    for (j = 0; j < p->n; j++)
        terms += fabs(p->c[i][j] * y[j]);
    return terms;
}

static void check_finite(const double *y, size_t n, double t, const char *what)
{
    size_t i;
    if (!isfinite(t))
        fail(what, t);
    for (i = 0; i < n; i++)
        if (!isfinite(y[i]))
            fail(what, t);
}

/* At a reported root each reported g_i is 0 to within its change over twice the location's
 * tolerance (4 ulps of max(|t - t_init|, |h|), t_init the last dose_ode_init's time), measured
 * on the interpolant just before the root, where g_i had the other sign, plus its round-off.
 * That is judged where a double resolves such a distance at t (|t| within |t - t_init| + |h|):
 * farther out the caller's times are coarser than the location, and a point just before the
 * root cannot be named. */
static void check_root(const struct problem *p, dose_ode_t *ode, double t, const double *y, int dir,
                       double t_init)
{
    double g[MAX_G], g_before[MAX_G], y_before[MAX_N], w;
    int which[MAX_G], any = 0, judge;
    size_t i;
    dose_ode_stats_t st;
    memset(&st, 0, sizeof st);
    st.size = sizeof st;
    if (dose_ode_root_info(ode, which) != DOSE_OK || dose_ode_get_stats(ode, &st) != DOSE_OK)
        fail("root info", t);
    roots(t, y, g, (void *)(uintptr_t)p);
    w = 8.0 * DBL_EPSILON * (fabs(t - t_init) + st.h_last);
    /* (before the step's start the interpolant is not defined: nothing to judge by either) */
    judge = fabs(t) <= fabs(t - t_init) + st.h_last && dose_ode_dense(ode, t - dir * w, y_before) == DOSE_OK;
    if (judge)
        roots(t - dir * w, y_before, g_before, (void *)(uintptr_t)p);
    for (i = 0; i < p->ng; i++) {
        double bound;
        if (which[i] == 0)
            continue;
        any = 1;
        if (which[i] != 1 && which[i] != -1)
            fail("root direction not +-1", t);
        if (p->dir[i] != 0 && p->dir[i] != which[i])
            fail("root in a direction not watched", t);
        if (!judge)
            continue;
        bound = fabs(g[i] - g_before[i]) + 1e3 * DBL_EPSILON * g_terms(p, i, t, y) + DBL_MIN;
        if (!(fabs(g[i]) <= bound)) {
            fprintf(stderr, "g[%zu] = %g, bound %g\n", i, g[i], bound);
            fail("g far from 0 at a reported root", t);
        }
    }
    if (!any)
        fail("DOSE_ROOT without a root function", t);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct bytes in = {data, size};
    struct problem p;
    dose_ode_t *ode;
    double y[MAX_N], t, t_prev, t_init, tout, span;
    size_t i;
    int dir, call;

    read_problem(&in, &p);
    ode = dose_ode_new(p.n, rhs, &p);
    if (ode == NULL)
        return 0;
    for (i = 0; i < p.n; i++)
        y[i] = coef(&in, 2.0);
    if (dose_ode_set_method(ode, (int)(byte(&in) % 4)) != DOSE_OK ||
        dose_ode_set_tolerances(ode, magnitude(&in, -10, -3), magnitude(&in, -12, -4)) != DOSE_OK ||
        dose_ode_set_roots(ode, p.ng, roots, p.dir) != DOSE_OK ||
        dose_ode_set_root_samples(ode, byte(&in) % 6) != DOSE_OK ||
        dose_ode_set_max_steps(ode, STEP_BUDGET) != DOSE_OK ||
        dose_ode_set_autonomous(ode, byte(&in) % 2) != DOSE_OK)
        fail("a valid setting refused", 0.0);
    if (byte(&in) % 3 == 0 && dose_ode_set_initial_step(ode, magnitude(&in, -6, 0)) != DOSE_OK)
        fail("a valid initial step refused", 0.0);
    if (dose_ode_init(ode, p.t0, y) != DOSE_OK)
        fail("init refused", p.t0);
    span = (byte(&in) % 2 ? -1.0 : 1.0) * magnitude(&in, -2, 1);
    tout = p.t0 + span;
    dir = tout > p.t0 ? 1 : -1;
    t_prev = t_init = p.t0;

    for (call = 0; call < MAX_CALLS; call++) {
        const unsigned how = byte(&in);
        int rc = how % 2 ? dose_ode_step(ode, tout, &t, y) : dose_ode_advance(ode, tout, &t, y);
        if (rc != DOSE_OK && rc != DOSE_ROOT)
            break; /* a failure, reported; the integrator stays usable */
        check_finite(y, p.n, t, "a success with a non-finite time or state");
        if ((t - t_prev) * dir < 0.0 || (t - tout) * dir > 0.0)
            fail("a result out of order or past tout", t);
        t_prev = t;
        if (rc == DOSE_ROOT) {
            check_root(&p, ode, t, y, dir, t_init);
            if (how & 4) { /* restart at the root, as an event handler does */
                if (dose_ode_init(ode, t, y) != DOSE_OK)
                    fail("restart refused", t);
                t_init = t;
            }
        } else if (t == tout) {
            break;
        } else if (how % 2 == 0) {
            fail("dose_ode_advance returned DOSE_OK before tout", t);
        }
        if (how & 8) {
            double yd[MAX_N];
            if (dose_ode_dense(ode, t, yd) != DOSE_OK)
                fail("dense output refused at the point just returned", t);
            check_finite(yd, p.n, t, "non-finite dense output");
        }
        if ((how & 48) == 48 && dose_ode_set_method(ode, (int)(byte(&in) % 4)) != DOSE_OK)
            fail("method switch refused", t);
    }
    dose_ode_free(ode);
    return 0;
}

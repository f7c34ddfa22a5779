/* Why this shape: a criterion over a simulated cycle is cheap to evaluate (milliseconds) but
 * has kinks (|dose - target|), a design space with infeasible corners (stalls, cavitation) and
 * sometimes more than one valley. A space-filling sample finds the valleys and the feasible
 * part; COBYLA, derivative-free and with inequality constraints of its own, then descends in
 * each of the best few. A failed design gives the local method a criterion worse than any of
 * the sample and every constraint violated, which steers it away; whether a design counts is
 * decided by the caller's strict feasibility, never by that steering value. */
#include "search.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef HAVE_NLOPT
#include <nlopt.h>
#endif

enum { MAX_STARTS = 4, MAX_ROUNDS = 8 };

void search_plan(size_t dim, long budget, long *sample_size, int *nstarts)
{
    long n0 = budget / 3;
    if (n0 < (long)dim + 1) n0 = (long)dim + 1;
    if (n0 > budget - 1) n0 = budget - 1;
    if (n0 < 1) n0 = 1;
    long rest = budget - n0;
    long starts = rest / (10 * ((long)dim + 1));
    if (starts > MAX_STARTS) starts = MAX_STARTS;
    if (starts < 1) starts = 1;
    if (rest <= 0) starts = 0;
    *sample_size = n0;
    *nstarts = (int)starts;
}

/* splitmix64: a small generator whose stream depends on the seed alone. */
static uint64_t next_random(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *state) { return (double)(next_random(state) >> 11) * 0x1.0p-53; }

void search_latin_hypercube(size_t dim, long n, unsigned long seed, double *out)
{
    uint64_t state = (uint64_t)seed * 0x2545F4914F6CDD1DULL + 1;
    long *perm = malloc((size_t)n * sizeof *perm);
    for (size_t j = 0; j < dim; j++) {
        for (long i = 0; i < n; i++) perm[i] = i;
        for (long i = n - 1; i > 0; i--) { /* Fisher-Yates */
            long k = (long)(next_random(&state) % (uint64_t)(i + 1));
            long t = perm[i];
            perm[i] = perm[k], perm[k] = t;
        }
        for (long i = 0; i < n; i++) out[(size_t)i * dim + j] = ((double)perm[i] + uniform(&state)) / (double)n;
    }
    free(perm);
}

int search_available(void)
{
#ifdef HAVE_NLOPT
    return 1;
#else
    return 0;
#endif
}

#ifdef HAVE_NLOPT
/* ---- work shared by threads ------------------------------------------------------------------ */

typedef struct pool {
    pthread_mutex_t lock;
    long next, count;
    void (*task)(long k, void *user);
    void *user;
} pool_t;

static void *pool_worker(void *arg)
{
    pool_t *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        long k = p->next < p->count ? p->next++ : -1;
        pthread_mutex_unlock(&p->lock);
        if (k < 0) return NULL;
        p->task(k, p->user);
    }
}

/* Run task(0..count-1) on up to jobs threads (the caller's thread is one of them). */
static void pool_run(long count, long jobs, void (*task)(long, void *), void *user)
{
    pool_t p = {PTHREAD_MUTEX_INITIALIZER, 0, count, task, user};
    long extra = (jobs < count ? jobs : count) - 1;
    pthread_t *threads = extra > 0 ? calloc((size_t)extra, sizeof *threads) : NULL;
    long started = 0;
    for (long t = 0; threads != NULL && t < extra; t++)
        if (pthread_create(&threads[t], NULL, pool_worker, &p) == 0) started++;
        else break;
    pool_worker(&p);
    for (long t = 0; t < started; t++) pthread_join(threads[t], NULL);
    free(threads);
    pthread_mutex_destroy(&p.lock);
}

/* ---- the two passes -------------------------------------------------------------------------- */

typedef struct run_state {
    const search_config_t *c;
    search_result_t *r;
    /* the local searches of the current round: where each begins, the evaluation slots it may
     * fill (in order) and its number (the phase of its evaluations) */
    long start_index[MAX_STARTS];
    long *slots[MAX_STARTS];
    long nslots[MAX_STARTS];
    int number[MAX_STARTS];
    double fill;           /* the steering criterion of a failed design */
} run_state_t;

static void evaluate_at(run_state_t *s, long index, const double *u)
{
    const search_config_t *c = s->c;
    search_result_t *r = s->r;
    double *slot = &r->u[(size_t)index * c->dim];
    if (slot != u) memcpy(slot, u, c->dim * sizeof *slot);
    search_point_t *p = &r->points[index];
    p->cons = &r->cons[(size_t)index * c->ncons];
    p->criterion = (double)NAN, p->feasible = 0, p->violation = (double)INFINITY;
    for (size_t k = 0; k < c->ncons; k++) p->cons[k] = 1.0;
    c->evaluate(index, slot, p, c->user);
    r->used[index] = 1;
}

static void sample_task(long k, void *user)
{
    run_state_t *s = user;
    evaluate_at(s, k, &s->r->u[(size_t)k * s->c->dim]);
}

/* Better as a result: feasible before infeasible, then lower criterion (or violation), then
 * the earlier evaluation. */
static int better(const search_result_t *r, long a, long b)
{
    const search_point_t *p = &r->points[a], *q = &r->points[b];
    if (p->feasible != q->feasible) return p->feasible;
    if (p->feasible) {
        if (p->criterion != q->criterion) return p->criterion < q->criterion;
    } else if (p->violation != q->violation) {
        return p->violation < q->violation;
    }
    return a < b;
}

typedef struct local_run {
    run_state_t *s;
    int start;
    long count;        /* evaluations made by this start */
    long last;         /* its last evaluation, or -1 */
    nlopt_opt opt;
} local_run_t;

static long local_evaluate(local_run_t *l, const double *x)
{
    run_state_t *s = l->s;
    size_t dim = s->c->dim;
    if (l->last >= 0 && memcmp(&s->r->u[(size_t)l->last * dim], x, dim * sizeof *x) == 0) return l->last;
    if (l->count >= s->nslots[l->start]) {
        nlopt_force_stop(l->opt);
        return l->last;
    }
    long index = s->slots[l->start][l->count++];
    double u[64];
    for (size_t j = 0; j < dim; j++) u[j] = x[j] < 0.0 ? 0.0 : x[j] > 1.0 ? 1.0 : x[j];
    evaluate_at(s, index, u);
    s->r->phase[index] = s->number[l->start];
    if (l->count >= s->nslots[l->start]) nlopt_force_stop(l->opt);
    return l->last = index;
}

static double local_objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n, (void)grad;
    local_run_t *l = data;
    long index = local_evaluate(l, x);
    double f = index >= 0 ? l->s->r->points[index].criterion : (double)NAN;
    return isfinite(f) ? f : l->s->fill;
}

static void local_constraints(unsigned m, double *result, unsigned n, const double *x, double *grad, void *data)
{
    (void)n, (void)grad;
    local_run_t *l = data;
    long index = local_evaluate(l, x);
    for (unsigned k = 0; k < m; k++) {
        double v = index >= 0 ? l->s->r->points[index].cons[k] : 1.0;
        result[k] = isfinite(v) ? v : 1.0;
    }
}

static void local_task(long k, void *user)
{
    run_state_t *s = user;
    const search_config_t *c = s->c;
    local_run_t l = {s, (int)k, 0, -1, nlopt_create(NLOPT_LN_COBYLA, (unsigned)c->dim)};
    if (l.opt == NULL) return;
    double x[64], lo[64], hi[64];
    for (size_t j = 0; j < c->dim; j++) lo[j] = 0.0, hi[j] = 1.0;
    memcpy(x, &s->r->u[(size_t)s->start_index[k] * c->dim], c->dim * sizeof *x);
    nlopt_set_lower_bounds(l.opt, lo);
    nlopt_set_upper_bounds(l.opt, hi);
    nlopt_set_min_objective(l.opt, local_objective, &l);
    if (c->ncons > 0) nlopt_add_inequality_mconstraint(l.opt, (unsigned)c->ncons, local_constraints, &l, NULL);
    /* The first step: about the spacing of the sample, so the start's neighbourhood is what
     * the local method explores first. */
    double step = 0.5 * pow((double)s->r->sample_size, -1.0 / (double)c->dim);
    nlopt_set_initial_step1(l.opt, step < 1e-3 ? 1e-3 : step > 0.25 ? 0.25 : step);
    nlopt_set_xtol_abs1(l.opt, 1e-12);
    nlopt_set_maxeval(l.opt, (int)(s->nslots[k] + 1));
    double f;
    nlopt_optimize(l.opt, x, &f);
    nlopt_destroy(l.opt);
}
#endif

int search_run(const search_config_t *c, search_result_t *r, char *err, size_t errsize)
{
    memset(r, 0, sizeof *r);
    r->best = r->least_infeasible = -1;
#ifndef HAVE_NLOPT
    (void)c;
    snprintf(err, errsize, "this dosesim was built without NLopt: optimize is not available (install "
             "libnlopt-dev and rebuild)");
    return -1;
#else
    if (c->dim == 0 || c->dim > 64 || c->budget < 2) {
        snprintf(err, errsize, "a search needs 1 to 64 parameters and a budget of 2 or more");
        return -1;
    }
    size_t n = (size_t)c->budget;
    r->budget = c->budget;
    r->used = calloc(n, sizeof *r->used);
    r->phase = calloc(n, sizeof *r->phase);
    r->u = calloc(n * c->dim, sizeof *r->u);
    r->points = calloc(n, sizeof *r->points);
    r->cons = calloc(n * (c->ncons ? c->ncons : 1), sizeof *r->cons);
    long *free_slots = malloc(n * sizeof *free_slots);
    if (r->used == NULL || r->phase == NULL || r->u == NULL || r->points == NULL || r->cons == NULL ||
        free_slots == NULL) {
        free(free_slots);
        search_result_free(r);
        snprintf(err, errsize, "out of memory for %ld evaluations", c->budget);
        return -1;
    }
    search_plan(c->dim, c->budget, &r->sample_size, &r->nstarts);
    run_state_t s;
    memset(&s, 0, sizeof s);
    s.c = c, s.r = r;

    search_latin_hypercube(c->dim, r->sample_size, c->seed, r->u);
    pool_run(r->sample_size, c->jobs, sample_task, &s);
    double worst = -(double)INFINITY;
    for (long i = 0; i < r->sample_size; i++)
        if (isfinite(r->points[i].criterion) && r->points[i].criterion > worst) worst = r->points[i].criterion;
    s.fill = isfinite(worst) ? worst + fabs(worst) + 1.0 : 1.0;

    /* Rounds of local searches. The first starts from the best points of the sample; a search
     * that converges early leaves slots, and the next round restarts from the best points
     * found so far that were no start yet (a fresh COBYLA there takes a new, wider look). Each
     * round begins when the one before has ended, so its starts do not depend on the threads. */
    long *is_start = calloc(n, sizeof *is_start);
    int per_round = r->nstarts, number = 0;
    r->nstarts = 0;
    for (int round = 0; is_start != NULL && per_round > 0 && round < MAX_ROUNDS; round++) {
        long nfree = 0;
        for (long i = 0; i < c->budget; i++)
            if (!r->used[i]) free_slots[nfree++] = i;
        if (nfree < (round == 0 ? 1 : 2 * ((long)c->dim + 1))) break;
        int nstarts = 0;
        for (int k = 0; k < per_round; k++) {
            long pick = -1;
            for (long i = 0; i < c->budget; i++)
                if (r->used[i] && !is_start[i] && (pick < 0 || better(r, i, pick))) pick = i;
            if (pick < 0) break;
            is_start[pick] = 1;
            s.start_index[nstarts++] = pick;
        }
        if (nstarts == 0) break;
        long begin = 0;
        for (int k = 0; k < nstarts; k++) {
            s.nslots[k] = nfree / nstarts + (k < nfree % nstarts ? 1 : 0);
            s.slots[k] = &free_slots[begin];
            s.number[k] = ++number;
            begin += s.nslots[k];
        }
        pool_run(nstarts, c->jobs, local_task, &s);
        r->nstarts += nstarts;
    }
    free(is_start);
    free(free_slots);

    for (long i = 0; i < c->budget; i++) {
        if (!r->used[i]) continue;
        r->nevals++;
        if (r->points[i].feasible) {
            if (r->best < 0 || better(r, i, r->best)) r->best = i;
        } else if (r->least_infeasible < 0 || better(r, i, r->least_infeasible)) {
            r->least_infeasible = i;
        }
    }
    return 0;
#endif
}

void search_result_free(search_result_t *r)
{
    free(r->used), free(r->phase), free(r->u), free(r->points), free(r->cons);
    memset(r, 0, sizeof *r);
}

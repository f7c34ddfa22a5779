/* The search of dosesim optimize, over the unit cube [0, 1]^dim (the caller maps it to the
 * parameters): a Latin-hypercube sample first (the global pass, its designs evaluated side by
 * side), then NLopt's COBYLA from the best few of them (the multi-start, one start a thread).
 * Each evaluation has a fixed index in 0..budget-1 decided before it runs, so the evaluations
 * and their order are the same whatever the number of threads. */
#ifndef DOSESIM_SEARCH_H
#define DOSESIM_SEARCH_H

#include <stddef.h>

/* What the caller says of one evaluated point. */
typedef struct search_point {
    double criterion;  /* to minimise; NaN when the design has no value (it failed) */
    int feasible;      /* meets every requirement: only these can be the result */
    double violation;  /* >= 0, how far from feasible (orders infeasible starts) */
    double *cons;      /* ncons values the local method steers by, <= 0 where met */
} search_point_t;

/* Evaluate the design at u (dim values in [0, 1]) as evaluation `index`. Called from several
 * threads at once with distinct indices. */
typedef void (*search_eval_fn)(long index, const double *u, search_point_t *out, void *user);

typedef struct search_config {
    size_t dim, ncons;
    long budget;           /* evaluations in all */
    unsigned long seed;    /* of the sample */
    long jobs;             /* threads */
    search_eval_fn evaluate;
    void *user;
} search_config_t;

typedef struct search_result {
    long budget;
    long nevals;           /* evaluations made */
    int *used;             /* used[i]: evaluation i was made (a start that converged early
                              leaves the rest of its share unused) */
    int *phase;            /* 0 the sample, s the s-th local search (1, 2, ...) */
    double *u;             /* budget x dim points */
    search_point_t *points;
    double *cons;          /* their constraint values (budget x ncons) */
    long sample_size;
    int nstarts;           /* local searches made */
    long best;             /* the best feasible evaluation, or -1 */
    long least_infeasible; /* when none is feasible: the one of least violation, or -1 */
} search_result_t;

/* Whether this dosesim was built with NLopt. */
int search_available(void);
/* Run the search. Returns 0, or -1 with err set (no NLopt, out of memory). */
int search_run(const search_config_t *c, search_result_t *r, char *err, size_t errsize);
void search_result_free(search_result_t *r);
/* Sample size and number of starts for a budget (documented in docs/dosesim.md). */
void search_plan(size_t dim, long budget, long *sample_size, int *nstarts);
/* A Latin hypercube of n points in [0, 1]^dim (n x dim, row-major) from seed: the same seed
 * gives the same points. */
void search_latin_hypercube(size_t dim, long n, unsigned long seed, double *out);

#endif

/* What a study says about its parameters: for each figure, its normalised elasticity to each
 * varied parameter at the study's centre (a local linear regression, or the grid's centre point
 * and its neighbours when the study is a grid) and Spearman's rank correlation over all of it;
 * and the non-dominated designs of dose accuracy, productivity and energy. */
#ifndef DOSESIM_STUDY_STATS_H
#define DOSESIM_STUDY_STATS_H

#include "study_table.h"

typedef struct study_sensitivity {
    size_t nfig;
    int *figure;          /* nfig indices into s->names (-1: the criterion) */
    double *elasticity;   /* nfig x nparams: (dy/y) / (dx/x) at the centre; NaN where undefined */
    double *rank;         /* nfig x nparams: Spearman's rho over the designs that ran */
    double *centre;       /* nparams: the parameters' values at the centre */
    size_t nlocal;        /* designs the local regression used */
    int grid;             /* the centre is a grid point */
} study_sensitivity_t;

/* Returns 0, or -1 when out of memory. */
int study_sensitivity(const study_table_t *s, study_sensitivity_t *out);
void study_sensitivity_free(study_sensitivity_t *out);

/* The objectives of the Pareto front: dose accuracy (dose_error, or dose_spread when the study
 * has no target), productivity (maximised) and e_motor. */
typedef struct study_pareto {
    int accuracy;         /* index into s->names of the accuracy figure, -1 if the study has none */
    int productivity, energy;
    int *on_front;        /* nrows flags */
    size_t count;
} study_pareto_t;

int study_pareto(const study_table_t *s, study_pareto_t *out);
void study_pareto_free(study_pareto_t *out);

/* Whether figure k of the names is one a report shows (not a solver counter, not t_start) and
 * takes more than one value among the designs that ran. */
int study_figure_varies(const study_table_t *s, int k);

#endif

/* Study files: one row a design, with the columns of a `dosesim sweep` row (index, the varied
 * parameters, status, message, cycles, then the last cycle's flags and every figure of
 * dose_cycle_t in SI units under its member name, then the same of the first cycle prefixed
 * "first.") and after them, for a search or a verdict, the derived figures, the criterion, one
 * margin column per requirement (named by its text) and `feasible` (1 or 0). */
#ifndef DOSESIM_STUDY_LOG_H
#define DOSESIM_STUDY_LOG_H

#include <stdio.h>

#include "criterion.h"
#include "evaluate.h"
#include "requirements.h"

typedef struct study_columns {
    const char *const *params;  /* the varied parameters' names */
    size_t nparams;
    const criterion_names_t *names;
    int derived;                /* write dose_error, productivity, dose_spread after the figures */
    int phase;                  /* write the search's phase (0 sample, s start s) */
    int criterion;              /* write a criterion column */
    const requirements_t *req;  /* NULL: no margin and feasible columns */
} study_columns_t;

/* A field for CSV: quoted when it holds a comma, a quote or a line break. */
void study_csv_field(FILE *f, const char *text);
void study_log_header(FILE *f, const study_columns_t *c);
/* One row. values: the criterion names' values of the design (cli/criterion.h); margins: one
 * per requirement (ignored without requirements). */
void study_log_row(FILE *f, const study_columns_t *c, long index, int phase, const double *params,
                   const evaluation_t *e, const double *values, double criterion, const double *margins,
                   int feasible);

#endif

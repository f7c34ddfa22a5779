/* Study files: one row a design, the columns of a sweep row (index, the varied parameters, every
 * figure of dose_cycle_t in SI units under its member name, flags as the DOSE_FLAG_* bits of all the
 * cycles run, status, error) and, for a
 * search or a verdict, the criterion, one margin column per requirement and `feasible`. */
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

/* A study in memory: one row a design, its varied parameters and its figures (the names of
 * cli/criterion.h), from a search (cmd_optimize.c) or read from a study file (study_read.c). */
#ifndef DOSESIM_STUDY_TABLE_H
#define DOSESIM_STUDY_TABLE_H

#include <stddef.h>

#include "criterion.h"

typedef struct study_table_row {
    long index;
    const double *params;  /* nparams values */
    const double *values;  /* names->count values; NaN where missing */
    int ok;                /* the design ran every cycle */
    int feasible;          /* met every requirement (1 when the study has none) */
    double criterion;      /* NaN when the study has none */
} study_table_row_t;

typedef struct study_table {
    const char *const *params;
    size_t nparams;
    const criterion_names_t *names;
    study_table_row_t *rows;
    size_t nrows;
    int have_criterion;
    int is_grid;           /* the designs are a full grid of the parameters' values */
} study_table_t;

#endif

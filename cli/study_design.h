/* The designs of a study: a table of parameter values, one row a design, one column a varied
 * parameter, made from --vary axes (the full grid, or a Latin hypercube with --lhs) or read from
 * --designs FILE.csv. Values are kept as text, the text `dosesim run --set NAME=TEXT` would take,
 * so that a design of a sweep and the same design run alone apply the very same value. */
#ifndef DOSESIM_STUDY_DESIGN_H
#define DOSESIM_STUDY_DESIGN_H

#include <stddef.h>

#include "args.h"

typedef struct design_table {
    size_t nparams;
    char **names;       /* the varied parameters, in column order */
    size_t ndesigns;
    char *pool;         /* every value, NUL-terminated, one after the other */
    size_t pool_used, pool_capacity;
    size_t *offsets;    /* value (design d, parameter p) starts at pool + offsets[d * nparams + p] */
    size_t nvalues, offsets_capacity;
} design_table_t;

/* The most designs one study may have (the grid's product is checked against it). */
#define STUDY_MAX_DESIGNS 100000000UL

/* Build the table from --vary/--lhs/--seed or --designs for the given drive. Returns EXIT_DONE,
 * or EXIT_USAGE after a one-line message naming the option, file or line at fault. */
int design_table_build(design_table_t *t, const options_t *o, int drive);
const char *design_table_value(const design_table_t *t, size_t design, size_t param);
void design_table_free(design_table_t *t);

/* Building blocks, for the CSV reader (cli/study_designs_csv.c). */
int design_table_add_param(design_table_t *t, const char *name);
int design_table_add_value(design_table_t *t, const char *text); /* appends to the current design */
/* The number as the shortest text that reads back as the same double. */
void study_number_text(double v, char *out, size_t size);
/* Check a parameter name for the drive; a message naming `where` on failure. */
int study_check_param(const char *where, const char *name, int drive);

/* --designs FILE.csv (cli/study_designs_csv.c). */
int design_table_read_csv(design_table_t *t, const char *path, int drive);

#endif

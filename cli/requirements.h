/* Requirements: constraints on the figures (cli/criterion.h) that a design must meet, from
 * --subject-to options and --require files (one a line), and their verdict on a run. */
#ifndef DOSESIM_REQUIREMENTS_H
#define DOSESIM_REQUIREMENTS_H

#include <stdio.h>

#include "criterion.h"
#include "expr.h"

typedef struct requirement {
    char *text;      /* as written, trimmed */
    char *where;     /* "FILE:LINE" or "--subject-to" */
    constraint_t constraint;
} requirement_t;

typedef struct requirements {
    requirement_t *items;
    size_t count, capacity;
} requirements_t;

/* Add one constraint. On an error says "WHERE: 'TEXT': column N: ..." on stderr (the compiler's
 * form for a FILE:LINE) and returns -1; the list is left as it was. */
int requirements_add(requirements_t *r, const criterion_names_t *names, const char *text, const char *where,
                     int have_target, long cycles);
/* Every line of path that is not blank or a comment (#) is a constraint. Returns 0 or -1. */
int requirements_read(requirements_t *r, const criterion_names_t *names, const char *path, int have_target,
                      long cycles);
/* margins[k] of each requirement for these figure values; returns 1 if all are met. */
int requirements_margins(const requirements_t *r, const double *values, double *margins);
/* The pass/fail table: requirement, value, limit, margin, verdict. label: a heading line above
 * it (NULL: none). Returns 1 if all are met. */
int requirements_table(FILE *f, const requirements_t *r, const double *values, const char *label);
/* The JSON array of the verdicts (no trailing newline). */
void requirements_json(FILE *f, const requirements_t *r, const double *values);
void requirements_free(requirements_t *r);

#endif

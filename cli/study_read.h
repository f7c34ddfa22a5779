/* Reading a study file (CSV, a header row of column names): the columns named by parameters
 * are the varied parameters (those that take more than one value), the columns named by
 * figures (cli/criterion.h) their figures; `status`, `feasible` and `criterion` are read when
 * present; other columns are ignored. */
#ifndef DOSESIM_STUDY_READ_H
#define DOSESIM_STUDY_READ_H

#include "study_table.h"

typedef struct study_file {
    study_table_t study;
    criterion_names_t names;
    char **param_names;
    double *params, *values; /* storage of the rows */
} study_file_t;

/* Read path into out. Says what is wrong ("FILE:LINE: ...") on stderr and returns -1. */
int study_read(const char *path, study_file_t *out);
void study_file_free(study_file_t *out);

#endif

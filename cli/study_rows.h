/* The rows of a study's output: the columns (index, the varied parameters, status, message,
 * cycles, the last cycle's figures, the first cycle's prefixed "first."), their SI units, and
 * one design's row as a line of CSV or JSON Lines. The figures are written with 17 significant
 * digits, which read back as the same double, so that a row is the same bit for bit wherever it
 * was made; the design's values as they were applied. */
#ifndef DOSESIM_STUDY_ROWS_H
#define DOSESIM_STUDY_ROWS_H

#include <stdio.h>

#include "study.h"
#include "study_run.h"

typedef struct study_column {
    char name[160];
    char unit[32];   /* SI, the library's ASCII spelling ("m^3", "N*m"); "" for none */
} study_column_t;

/* The columns of s: *count set, an array to free(), or NULL when out of memory. */
study_column_t *study_columns(const study_t *s, size_t *count);
/* The CSV header line (with its '\n'); nothing for JSON Lines. */
void study_write_header(FILE *f, const study_t *s);
/* One row without its line end, as a malloc'd string (NULL when out of memory). The text holds
 * no newline. */
char *study_row_text(const study_t *s, const study_result_t *r);

#endif

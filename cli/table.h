/* Text tables on stdout: the cycle figures of a run (one row per cycle), the comparison of
 * designs (one column per design), the parameter list, and the warnings under them. */
#ifndef DOSESIM_TABLE_H
#define DOSESIM_TABLE_H

#include <stdio.h>

#include "design.h"
#include "simulate.h"
#include "warnings.h"

/* The run table is printed row by row as cycles end, so long runs show results early. */
void table_cycles_header(FILE *f, int drive);
void table_cycles_row(FILE *f, int drive, size_t index, const dose_cycle_t *c, int failed);
/* The figures of each design's last cycle, side by side. */
void table_compare(FILE *f, const design_t *designs, const run_result_t *results, size_t n);
/* Every parameter (drive < 0: both drives' defaults; else only that drive's). */
void table_params(FILE *f, int drive);
/* "warning: ..." lines, prefixed with the design's label when label != NULL. */
void table_warnings(FILE *f, const warnings_t *w, const char *label);

#endif

/* The time series as CSV: one header line of named columns with units, one line per sample. */
#ifndef DOSESIM_CSV_H
#define DOSESIM_CSV_H

#include <stdio.h>

#include "series.h"

void csv_write_header(FILE *f);
void csv_write_point(FILE *f, const series_point_t *p);

#endif

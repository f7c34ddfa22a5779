/* The report of a study: one self-contained HTML file (no network, figures as inline SVG). */
#ifndef DOSESIM_STUDY_REPORT_H
#define DOSESIM_STUDY_REPORT_H

#include <stdio.h>

#include "study_table.h"

void study_report_write(FILE *f, const study_table_t *s, const char *title);

#endif

/* The report's headline box: a design's dose, flows, rates, spread, peaks and energy in the
 * units a designer reads (mL, mL/min, L/h, strokes/min, ms, mL/s, %, J, W). */
#ifndef DOSESIM_REPORT_HEADLINE_H
#define DOSESIM_REPORT_HEADLINE_H

#include <stddef.h>
#include <stdio.h>

#include "simulate.h"

/* The box of one design's run; label names it (a comparison), NULL for a run. */
void report_headline(FILE *f, const run_result_t *r, const char *label);
/* A value to four significant digits in fixed notation ("0.0001468", "245.7", "1528"), "—"
 * when it is not finite. */
void report_number(double v, char *out, size_t size);

#endif

/* The report: one self-contained HTML file (no network; one inline script, the animation of a
 * run's mechanism) with the parameters, the cycle figures, the figure inline, the warnings and
 * the library version. */
#ifndef DOSESIM_REPORT_H
#define DOSESIM_REPORT_H

#include <stdio.h>

#include "design.h"
#include "simulate.h"
#include "svg.h"
#include "warnings.h"

typedef struct report {
    const design_t *designs;
    const run_result_t *results;
    const warnings_t *warnings;
    size_t n;              /* 1 for a run, the designs of a comparison */
    int compare;           /* side by side: each design's last cycle */
    long cycles;           /* cycles requested per design */
    const plot_t *plot;
} report_t;

void report_write(FILE *f, const report_t *r);

#endif

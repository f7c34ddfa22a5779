/* The files a run writes (--csv, --svg, --report): opened before the run, so that a bad path is
 * a usage error with nothing run or written, and committed all together at the end. */
#ifndef DOSESIM_OUTPUTS_H
#define DOSESIM_OUTPUTS_H

#include "args.h"
#include "outfile.h"
#include "report.h"
#include "svg.h"

typedef struct outputs {
    outfile_t csv, svg, report;
    int want_csv, want_svg, want_report;
} outputs_t;

/* Open the temporaries of the requested files. Returns EXIT_DONE, or EXIT_USAGE (message said,
 * nothing left behind). */
int outputs_open(outputs_t *o, const options_t *opt);
/* Whether the samples must be kept for a figure. */
int outputs_need_series(const outputs_t *o);
/* Write the figure and the report, then rename every file into place. Returns EXIT_DONE, or
 * EXIT_IO when a file could not be written (message said). */
int outputs_finish(outputs_t *o, const plot_t *plot, const report_t *report);
/* Remove the temporaries (an error before the run). */
void outputs_abort(outputs_t *o);

#endif

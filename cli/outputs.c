/* Each output is complete or absent: the temporaries become the files only in outputs_finish. */
#include "outputs.h"

#include <string.h>

#include "diag.h"

int outputs_open(outputs_t *o, const options_t *opt)
{
    memset(o, 0, sizeof *o);
    if (opt->csv_path != NULL) {
        if (outfile_open(&o->csv, opt->csv_path) != 0) goto fail;
        o->want_csv = 1;
    }
    if (opt->svg_path != NULL) {
        if (outfile_open(&o->svg, opt->svg_path) != 0) goto fail;
        o->want_svg = 1;
    }
    if (opt->report_path != NULL) {
        if (outfile_open(&o->report, opt->report_path) != 0) goto fail;
        o->want_report = 1;
    }
    return EXIT_DONE;
fail:
    outputs_abort(o);
    return EXIT_USAGE;
}

int outputs_need_series(const outputs_t *o) { return o->want_svg || o->want_report; }

int outputs_finish(outputs_t *o, const plot_t *plot, const report_t *report)
{
    int rc = EXIT_DONE;
    if (o->want_svg) svg_write(o->svg.f, plot, 1);
    if (o->want_report) report_write(o->report.f, report);
    if (o->want_csv && outfile_commit(&o->csv) != 0) rc = EXIT_IO;
    if (o->want_svg && outfile_commit(&o->svg) != 0) rc = EXIT_IO;
    if (o->want_report && outfile_commit(&o->report) != 0) rc = EXIT_IO;
    o->want_csv = o->want_svg = o->want_report = 0;
    return rc;
}

void outputs_abort(outputs_t *o)
{
    outfile_abort(&o->csv);
    outfile_abort(&o->svg);
    outfile_abort(&o->report);
    o->want_csv = o->want_svg = o->want_report = 0;
}

/* Each output is complete or absent: the temporaries become the files only in outputs_finish. */
#include "outputs.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "diag.h"

/* Whether two outputs are one regular file: a link to the other, or a path of its own to the same
 * file ("out.csv" and "./out.csv"). Renamed one after the other, the second would replace the
 * first. Two outputs to one device or FIFO are what the user asked for. */
static int same_regular_file(const outfile_t *a, const outfile_t *b)
{
    struct stat sa, sb;
    int a_exists = stat(a->target, &sa) == 0, b_exists = stat(b->target, &sb) == 0;
    if (a_exists && b_exists) return S_ISREG(sa.st_mode) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    if (a_exists || b_exists) return 0;
    /* two new files: the same name in the same directory */
    const char *base_a = strrchr(a->target, '/'), *base_b = strrchr(b->target, '/');
    base_a = base_a ? base_a + 1 : a->target, base_b = base_b ? base_b + 1 : b->target;
    if (strcmp(base_a, base_b) != 0 || a->tmp_path == NULL || b->tmp_path == NULL) return 0;
    struct stat da, db;
    char dir_a[4096], dir_b[4096];
    snprintf(dir_a, sizeof dir_a, "%.*s.", (int)(base_a - a->target), a->target);
    snprintf(dir_b, sizeof dir_b, "%.*s.", (int)(base_b - b->target), b->target);
    return stat(dir_a, &da) == 0 && stat(dir_b, &db) == 0 && da.st_dev == db.st_dev && da.st_ino == db.st_ino;
}

static int check_distinct_files(const outputs_t *o, const options_t *opt)
{
    const outfile_t *files[] = {&o->csv, &o->svg, &o->report};
    const int wanted[] = {o->want_csv, o->want_svg, o->want_report};
    const char *names[] = {"--csv", "--svg", "--report"};
    const char *paths[] = {opt->csv_path, opt->svg_path, opt->report_path};
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (wanted[i] && wanted[j] && same_regular_file(files[i], files[j])) {
                diag_error("%s '%s' and %s '%s' are the same file", names[i], paths[i], names[j], paths[j]);
                return -1;
            }
    return 0;
}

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
    if (check_distinct_files(o, opt) != 0) goto fail;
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

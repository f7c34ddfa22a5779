/* dosesim sweep: a parameter study. The study is built (every option and the base design
 * checked, nothing run), the journal opened (or resumed), the missing designs computed on
 * --jobs threads, and the file written. A design that fails is a row with its status; the sweep
 * itself fails only when it cannot write. */
#include <stdio.h>

#include "commands.h"
#include "diag.h"
#include "outfile.h"
#include "study.h"
#include "study_pool.h"
#include "study_read.h"
#include "study_report.h"
#include "study_session.h"

/* --report FILE.html: the report of the study file just written (as 'dosesim report'). */
static int write_report(const char *study_path, const char *report_path)
{
    study_file_t study;
    if (study_read(study_path, &study) != 0) return EXIT_IO;
    outfile_t out;
    if (outfile_open(&out, report_path) != 0) {
        study_file_free(&study);
        return EXIT_IO;
    }
    char title[512];
    snprintf(title, sizeof title, "Study %s", study_path);
    study_report_write(out.f, &study.study, title);
    study_file_free(&study);
    return outfile_commit(&out) == 0 ? EXIT_DONE : EXIT_IO;
}

int command_sweep(const options_t *o)
{
    study_t study;
    if (o->report_path != NULL && study_format_of(o->out_path ? o->out_path : "") != STUDY_CSV) {
        diag_error("sweep --report needs --out FILE.csv (the report reads the CSV rows)");
        return EXIT_USAGE;
    }
    int rc = study_build(&study, o);
    sweep_session_t ss;
    int opened = 0;
    if (rc == EXIT_DONE) {
        rc = session_open(&ss, &study, o->resume, o->quiet);
        opened = 1;
    }
    if (rc == EXIT_DONE && ss.complete) {
        if (!o->quiet) diag_error("sweep: '%s' holds this study complete already; nothing to do", study.out_path);
    } else if (rc == EXIT_DONE) {
        rc = study_pool_run(&ss, o->jobs);
    }
    if (rc == EXIT_DONE) rc = session_finish(&ss);
    if (rc == EXIT_DONE && o->report_path != NULL) rc = write_report(study.out_path, o->report_path);
    if (rc == EXIT_DONE && !o->quiet && ss.failed > 0)
        diag_error("sweep: %zu of %zu designs did not run to the end (see the status column of '%s')", ss.failed,
                   study.npositions, study.out_path);
    if (opened) session_free(&ss);
    study_free(&study);
    return rc;
}

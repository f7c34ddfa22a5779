/* dosesim sweep: a parameter study. The study is built (every option and the base design
 * checked, nothing run), the journal opened (or resumed), the missing designs computed on
 * --jobs threads, and the file written. A design that fails is a row with its status; the sweep
 * itself fails only when it cannot write. */
#include <stdio.h>

#include "commands.h"
#include "diag.h"
#include "study.h"
#include "study_pool.h"
#include "study_session.h"

int command_sweep(const options_t *o)
{
    study_t study;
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
    if (rc == EXIT_DONE && !o->quiet && ss.failed > 0)
        diag_error("sweep: %zu of %zu designs did not run to the end (see the status column of '%s')", ss.failed,
                   study.npositions, study.out_path);
    if (opened) session_free(&ss);
    study_free(&study);
    return rc;
}

/* dosesim report STUDY.csv --out F.html: the study's report (cli/study_report.c), from a file
 * of one row a design (a log of optimize, or any table with parameter and figure columns). */
#include <stdio.h>

#include "commands.h"
#include "diag.h"
#include "outfile.h"
#include "study_read.h"
#include "study_report.h"

int command_report(const options_t *o)
{
    if (o->study_path == NULL || o->out_path == NULL) {
        diag_error("report needs a study file and --out FILE.html (dosesim report STUDY.csv --out F.html)");
        return EXIT_USAGE;
    }
    study_file_t study;
    if (study_read(o->study_path, &study) != 0) return EXIT_USAGE;
    outfile_t out;
    if (outfile_open(&out, o->out_path) != 0) {
        study_file_free(&study);
        return EXIT_USAGE;
    }
    char title[512];
    snprintf(title, sizeof title, "Study %s", o->study_path);
    study_report_write(out.f, &study.study, title);
    study_file_free(&study);
    return outfile_commit(&out) == 0 ? EXIT_DONE : EXIT_IO;
}

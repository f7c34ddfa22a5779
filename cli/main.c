/* dosesim: the command-line program of libdose (docs/dosesim.md). It uses the public API only. */
#include <stdio.h>

#include "args.h"
#include "commands.h"
#include "diag.h"
#include "dose.h"
#include "help.h"

#define STRINGIFY2(x) #x
#define STRINGIFY(x) STRINGIFY2(x)
/* The header dosesim was built with; the library it runs with says its own version. */
#define HEADER_VERSION STRINGIFY(DOSE_VERSION_MAJOR) "." STRINGIFY(DOSE_VERSION_MINOR) "." STRINGIFY(DOSE_VERSION_PATCH)

int main(int argc, char **argv)
{
    options_t o;
    int rc = args_parse(argc, argv, &o);
    if (rc == EXIT_DONE) {
        switch (o.command) {
        case COMMAND_HELP: help_print(stdout, o.help_for); break;
        case COMMAND_VERSION: printf("dosesim %s (libdose %s)\n", HEADER_VERSION, dose_version_string()); break;
        case COMMAND_RUN: rc = command_run(&o); break;
        case COMMAND_COMPARE: rc = command_compare(&o); break;
        case COMMAND_PARAMS: rc = command_params(&o); break;
        case COMMAND_SWEEP: rc = command_sweep(&o); break;
        case COMMAND_MERGE: rc = command_merge(&o); break;
        case COMMAND_OPTIMIZE: rc = command_optimize(&o); break;
        case COMMAND_REPORT: rc = command_report(&o); break;
        case COMMAND_NONE: rc = EXIT_USAGE; break;
        }
    }
    args_free(&o);
    return diag_finish_stdout(rc);
}

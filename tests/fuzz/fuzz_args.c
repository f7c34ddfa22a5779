/* libFuzzer target: dosesim's command-line parser (cli/args.c) on arbitrary arguments (the
 * input split at NUL bytes), then, for a run or a compare without configuration files, the
 * design built from the parsed --set, --rtol and --method (cli/design.c), which hands their text
 * to the library. Checked besides the sanitizers: a parse succeeds or is a usage error, and a
 * successful one has its options in their documented ranges. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "design.h"
#include "diag.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_ARGS = 64 };

static void check_options(const options_t *o)
{
    if (o->cycles < 1 || o->cycles > 1000000000L) abort();
    if (!(o->sample_interval >= 0.0) || !isfinite(o->sample_interval)) abort();
    if (o->nconfigs > 1 && o->command == COMMAND_RUN) abort();
    const char *paths[] = {o->csv_path, o->svg_path, o->report_path};
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (paths[i] != NULL && paths[j] != NULL && strcmp(paths[i], paths[j]) == 0) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (text == NULL) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    char *argv[MAX_ARGS + 2];
    int argc = 0;
    argv[argc++] = (char *)"dosesim";
    for (char *p = text; p <= text + size && argc <= MAX_ARGS; p += strlen(p) + 1) argv[argc++] = p;
    argv[argc] = NULL;

    options_t o;
    int rc = args_parse(argc, argv, &o);
    if (rc != EXIT_DONE && rc != EXIT_USAGE) abort();
    if (rc == EXIT_DONE) {
        check_options(&o);
        if ((o.command == COMMAND_RUN || o.command == COMMAND_COMPARE) && o.nconfigs == 0) {
            design_t d;
            design_build(&d, NULL, o.command == COMMAND_RUN ? o.drive : DOSE_DRIVE_CAM, o.overrides, o.noverrides);
            design_free(&d);
        }
    }
    args_free(&o);
    free(text);
    return 0;
}

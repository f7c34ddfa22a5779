/* Command-line parsing. Every option is checked here for its form (a number where a number is
 * due, a known drive, a NAME=VALUE) and for the command it belongs to; parameter values are
 * checked later by the library, which knows their rules. Errors are one line on stderr. */
#include "args.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "drive.h"

enum { ON_RUN = 1, ON_COMPARE = 2, ON_PARAMS = 4 };

typedef enum {
    OPT_DRIVE, OPT_CONFIG, OPT_SET, OPT_CYCLES, OPT_RTOL, OPT_METHOD, OPT_CSV, OPT_SAMPLE,
    OPT_SVG, OPT_REPORT, OPT_JSON, OPT_HELP
} option_id_t;

typedef struct option_spec {
    const char *name;
    option_id_t id;
    int takes_value;
    int commands; /* ON_* mask of the commands that accept it */
} option_spec_t;

static const option_spec_t specs[] = {
    {"--drive", OPT_DRIVE, 1, ON_RUN | ON_PARAMS},
    {"--config", OPT_CONFIG, 1, ON_RUN | ON_COMPARE},
    {"--set", OPT_SET, 1, ON_RUN | ON_COMPARE},
    {"--cycles", OPT_CYCLES, 1, ON_RUN | ON_COMPARE},
    {"--rtol", OPT_RTOL, 1, ON_RUN | ON_COMPARE},
    {"--method", OPT_METHOD, 1, ON_RUN | ON_COMPARE},
    {"--csv", OPT_CSV, 1, ON_RUN},
    {"--sample", OPT_SAMPLE, 1, ON_RUN | ON_COMPARE},
    {"--svg", OPT_SVG, 1, ON_RUN | ON_COMPARE},
    {"--report", OPT_REPORT, 1, ON_RUN | ON_COMPARE},
    {"--json", OPT_JSON, 0, ON_RUN | ON_COMPARE | ON_PARAMS},
    {"--help", OPT_HELP, 0, ON_RUN | ON_COMPARE | ON_PARAMS},
    {"-h", OPT_HELP, 0, ON_RUN | ON_COMPARE | ON_PARAMS},
};

const char *args_command_name(command_t c)
{
    switch (c) {
    case COMMAND_RUN: return "run";
    case COMMAND_COMPARE: return "compare";
    case COMMAND_PARAMS: return "params";
    default: return "";
    }
}

static command_t command_from_name(const char *name)
{
    if (strcmp(name, "run") == 0) return COMMAND_RUN;
    if (strcmp(name, "compare") == 0) return COMMAND_COMPARE;
    if (strcmp(name, "params") == 0) return COMMAND_PARAMS;
    return COMMAND_NONE;
}

static int command_bit(command_t c)
{
    return c == COMMAND_RUN ? ON_RUN : c == COMMAND_COMPARE ? ON_COMPARE : ON_PARAMS;
}

static int parse_cycles(const char *text, long *out)
{
    char *end;
    errno = 0;
    long n = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || n < 1 || n > 1000000000L) {
        diag_error("--cycles '%s': expected a whole number from 1 to 1000000000", text);
        return -1;
    }
    *out = n;
    return 0;
}

static int parse_sample(const char *text, double *out)
{
    char *end;
    double dt = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(dt) || dt < 0.0) {
        diag_error("--sample '%s': expected a time in seconds >= 0 (e.g. 0.0005)", text);
        return -1;
    }
    *out = dt;
    return 0;
}

static int set_path(const char **slot, const char *option, const char *value)
{
    if (*slot != NULL) {
        diag_error("%s given twice", option);
        return -1;
    }
    if (*value == '\0') {
        diag_error("%s needs a file name", option);
        return -1;
    }
    *slot = value;
    return 0;
}

/* --set NAME=VALUE: the name is copied (the value stays in argv). */
static int add_set(options_t *o, const char *text)
{
    const char *eq = strchr(text, '=');
    if (eq == NULL || eq == text) {
        diag_error("--set '%s': expected NAME=VALUE (e.g. --set dispenser.bore=0.025)", text);
        return -1;
    }
    char *name = strndup(text, (size_t)(eq - text));
    if (name == NULL) {
        diag_error("out of memory");
        return -1;
    }
    o->overrides[o->noverrides++] = (override_t){"--set", name, eq + 1, name};
    return 0;
}

static int apply_option(options_t *o, const option_spec_t *spec, const char *value)
{
    switch (spec->id) {
    case OPT_DRIVE:
        if (o->drive >= 0) {
            diag_error("--drive given twice");
            return -1;
        }
        o->drive = drive_parse(value);
        if (o->drive < 0) {
            char names[128];
            diag_error("--drive '%s': expected %s", value, drive_names(names, sizeof names));
            return -1;
        }
        return 0;
    case OPT_CONFIG:
        if (o->command == COMMAND_RUN && o->nconfigs == 1) {
            diag_error("run takes one --config (compare takes several)");
            return -1;
        }
        if (*value == '\0') {
            diag_error("--config needs a file name");
            return -1;
        }
        o->configs[o->nconfigs++] = value;
        return 0;
    case OPT_SET: return add_set(o, value);
    case OPT_CYCLES: return parse_cycles(value, &o->cycles);
    case OPT_RTOL: o->overrides[o->noverrides++] = (override_t){"--rtol", "solver.rtol", value, NULL}; return 0;
    case OPT_METHOD: o->overrides[o->noverrides++] = (override_t){"--method", "solver.method", value, NULL}; return 0;
    case OPT_SAMPLE: return parse_sample(value, &o->sample_interval);
    case OPT_CSV: return set_path(&o->csv_path, "--csv", value);
    case OPT_SVG: return set_path(&o->svg_path, "--svg", value);
    case OPT_REPORT: return set_path(&o->report_path, "--report", value);
    case OPT_JSON: o->json = 1; return 0;
    case OPT_HELP: o->help_for = o->command, o->command = COMMAND_HELP; return 0;
    }
    return 0;
}

/* Two outputs to one file would overwrite each other. */
static int check_distinct_outputs(const options_t *o)
{
    const char *paths[] = {o->csv_path, o->svg_path, o->report_path};
    const char *names[] = {"--csv", "--svg", "--report"};
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (paths[i] != NULL && paths[j] != NULL && strcmp(paths[i], paths[j]) == 0) {
                diag_error("%s and %s name the same file '%s'", names[i], names[j], paths[i]);
                return -1;
            }
    return 0;
}

static int parse_command_options(int argc, char **argv, options_t *o)
{
    command_t command = o->command;
    for (int i = 2; i < argc; i++) {
        const char *arg = argv[i];
        const char *eq = strncmp(arg, "--", 2) == 0 ? strchr(arg, '=') : NULL;
        size_t name_len = eq != NULL ? (size_t)(eq - arg) : strlen(arg);
        const option_spec_t *spec = NULL;
        for (size_t k = 0; k < sizeof specs / sizeof specs[0]; k++)
            if (strlen(specs[k].name) == name_len && strncmp(specs[k].name, arg, name_len) == 0)
                spec = &specs[k];
        if (spec == NULL) {
            if (arg[0] == '-')
                diag_error("%s: unknown option '%.*s' (see 'dosesim %s --help')", args_command_name(command),
                           (int)name_len, arg, args_command_name(command));
            else
                diag_error("%s: unexpected argument '%s' (see 'dosesim %s --help')", args_command_name(command),
                           arg, args_command_name(command));
            return -1;
        }
        if (!(spec->commands & command_bit(command))) {
            diag_error("%s does not take %s (see 'dosesim %s --help')", args_command_name(command), spec->name,
                       args_command_name(command));
            return -1;
        }
        const char *value = NULL;
        if (spec->takes_value) {
            if (eq != NULL) {
                value = eq + 1;
            } else if (i + 1 < argc && strncmp(argv[i + 1], "--", 2) != 0) {
                value = argv[++i]; /* "--config --csv x" is a missing value, not a file "--csv" */
            } else {
                diag_error("%s needs a value", spec->name);
                return -1;
            }
        } else if (eq != NULL) {
            diag_error("%s takes no value", spec->name);
            return -1;
        }
        if (apply_option(o, spec, value) != 0) return -1;
        if (o->command == COMMAND_HELP) return 0; /* COMMAND --help: the rest does not matter */
    }
    return check_distinct_outputs(o);
}

int args_parse(int argc, char **argv, options_t *o)
{
    memset(o, 0, sizeof *o);
    o->drive = -1;
    o->cycles = DEFAULT_CYCLES;
    o->sample_interval = DEFAULT_SAMPLE_INTERVAL;
    if (argc < 2) {
        diag_error("no command given (run, compare or params; see 'dosesim --help')");
        return EXIT_USAGE;
    }
    const char *first = argv[1];
    if (strcmp(first, "--help") == 0 || strcmp(first, "-h") == 0) {
        o->command = COMMAND_HELP;
        return EXIT_DONE;
    }
    if (strcmp(first, "--version") == 0) {
        o->command = COMMAND_VERSION;
        return EXIT_DONE;
    }
    if (strcmp(first, "help") == 0) {
        o->command = COMMAND_HELP;
        if (argc > 2 && (o->help_for = command_from_name(argv[2])) == COMMAND_NONE) {
            diag_error("help: unknown command '%s' (run, compare or params)", argv[2]);
            return EXIT_USAGE;
        }
        return EXIT_DONE;
    }
    o->command = command_from_name(first);
    if (o->command == COMMAND_NONE) {
        diag_error("unknown command '%s' (run, compare or params; see 'dosesim --help')", first);
        return EXIT_USAGE;
    }
    /* Every option could be a --config or a --set: argc bounds both lists. */
    o->configs = calloc((size_t)argc, sizeof *o->configs);
    o->overrides = calloc((size_t)argc, sizeof *o->overrides);
    if (o->configs == NULL || o->overrides == NULL) {
        diag_error("out of memory");
        return EXIT_USAGE;
    }
    return parse_command_options(argc, argv, o) == 0 ? EXIT_DONE : EXIT_USAGE;
}

void args_free(options_t *o)
{
    for (size_t k = 0; k < o->noverrides; k++) free(o->overrides[k].owned);
    free(o->overrides);
    free((void *)o->configs);
    o->overrides = NULL, o->configs = NULL;
    o->noverrides = o->nconfigs = 0;
}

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

enum { ON_RUN = 1, ON_COMPARE = 2, ON_PARAMS = 4, ON_SWEEP = 8, ON_MERGE = 16, ON_OPTIMIZE = 32, ON_REPORT = 64 };

typedef enum {
    OPT_DRIVE, OPT_CONFIG, OPT_SET, OPT_CYCLES, OPT_RTOL, OPT_METHOD, OPT_CSV, OPT_SAMPLE,
    OPT_SVG, OPT_REPORT, OPT_JSON, OPT_STRICT, OPT_HELP,
    OPT_VARY, OPT_LHS, OPT_SEED, OPT_DESIGNS, OPT_OUT, OPT_JOBS, OPT_SHARD, OPT_RESUME, OPT_QUIET, OPT_MAX_STEPS,
    OPT_MINIMIZE, OPT_SUBJECT_TO, OPT_TARGET_DOSE, OPT_BUDGET, OPT_LOG, OPT_BEST, OPT_REQUIRE, OPT_WRITE_CONFIG
} option_id_t;

typedef struct option_spec {
    const char *name;
    option_id_t id;
    int takes_value;
    int commands; /* ON_* mask of the commands that accept it */
} option_spec_t;

static const option_spec_t specs[] = {
    {"--drive", OPT_DRIVE, 1, ON_RUN | ON_PARAMS | ON_SWEEP | ON_OPTIMIZE},
    {"--config", OPT_CONFIG, 1, ON_RUN | ON_COMPARE | ON_SWEEP | ON_OPTIMIZE},
    {"--set", OPT_SET, 1, ON_RUN | ON_COMPARE | ON_SWEEP | ON_OPTIMIZE},
    {"--cycles", OPT_CYCLES, 1, ON_RUN | ON_COMPARE | ON_SWEEP | ON_OPTIMIZE},
    {"--rtol", OPT_RTOL, 1, ON_RUN | ON_COMPARE | ON_SWEEP | ON_OPTIMIZE},
    {"--method", OPT_METHOD, 1, ON_RUN | ON_COMPARE | ON_SWEEP | ON_OPTIMIZE},
    {"--csv", OPT_CSV, 1, ON_RUN},
    {"--sample", OPT_SAMPLE, 1, ON_RUN | ON_COMPARE},
    {"--svg", OPT_SVG, 1, ON_RUN | ON_COMPARE},
    {"--report", OPT_REPORT, 1, ON_RUN | ON_COMPARE | ON_OPTIMIZE | ON_SWEEP},
    {"--json", OPT_JSON, 0, ON_RUN | ON_COMPARE | ON_PARAMS},
    {"--strict", OPT_STRICT, 0, ON_RUN | ON_COMPARE},
    {"--vary", OPT_VARY, 1, ON_SWEEP | ON_OPTIMIZE},
    {"--lhs", OPT_LHS, 1, ON_SWEEP},
    {"--seed", OPT_SEED, 1, ON_SWEEP | ON_OPTIMIZE},
    {"--designs", OPT_DESIGNS, 1, ON_SWEEP},
    {"--out", OPT_OUT, 1, ON_SWEEP | ON_MERGE | ON_REPORT},
    {"--jobs", OPT_JOBS, 1, ON_SWEEP | ON_OPTIMIZE},
    {"--shard", OPT_SHARD, 1, ON_SWEEP},
    {"--resume", OPT_RESUME, 0, ON_SWEEP},
    {"--quiet", OPT_QUIET, 0, ON_SWEEP | ON_MERGE},
    {"--max-steps", OPT_MAX_STEPS, 1, ON_SWEEP},
    {"--minimize", OPT_MINIMIZE, 1, ON_OPTIMIZE | ON_COMPARE},
    {"--subject-to", OPT_SUBJECT_TO, 1, ON_OPTIMIZE},
    {"--target-dose", OPT_TARGET_DOSE, 1, ON_RUN | ON_COMPARE | ON_OPTIMIZE | ON_SWEEP},
    {"--budget", OPT_BUDGET, 1, ON_OPTIMIZE},
    {"--log", OPT_LOG, 1, ON_OPTIMIZE},
    {"--best", OPT_BEST, 1, ON_OPTIMIZE},
    {"--require", OPT_REQUIRE, 1, ON_RUN | ON_COMPARE | ON_OPTIMIZE | ON_SWEEP},
    {"--write-config", OPT_WRITE_CONFIG, 1, ON_RUN},
    {"--help", OPT_HELP, 0, ON_RUN | ON_COMPARE | ON_PARAMS | ON_SWEEP | ON_MERGE | ON_OPTIMIZE | ON_REPORT},
    {"-h", OPT_HELP, 0, ON_RUN | ON_COMPARE | ON_PARAMS | ON_SWEEP | ON_MERGE | ON_OPTIMIZE | ON_REPORT},
};

const char *args_command_name(command_t c)
{
    switch (c) {
    case COMMAND_RUN: return "run";
    case COMMAND_COMPARE: return "compare";
    case COMMAND_PARAMS: return "params";
    case COMMAND_SWEEP: return "sweep";
    case COMMAND_MERGE: return "merge";
    case COMMAND_OPTIMIZE: return "optimize";
    case COMMAND_REPORT: return "report";
    default: return "";
    }
}

static command_t command_from_name(const char *name)
{
    if (strcmp(name, "run") == 0) return COMMAND_RUN;
    if (strcmp(name, "compare") == 0) return COMMAND_COMPARE;
    if (strcmp(name, "params") == 0) return COMMAND_PARAMS;
    if (strcmp(name, "sweep") == 0) return COMMAND_SWEEP;
    if (strcmp(name, "merge") == 0) return COMMAND_MERGE;
    if (strcmp(name, "optimize") == 0) return COMMAND_OPTIMIZE;
    if (strcmp(name, "report") == 0) return COMMAND_REPORT;
    return COMMAND_NONE;
}

static int command_bit(command_t c)
{
    switch (c) {
    case COMMAND_RUN: return ON_RUN;
    case COMMAND_COMPARE: return ON_COMPARE;
    case COMMAND_SWEEP: return ON_SWEEP;
    case COMMAND_MERGE: return ON_MERGE;
    case COMMAND_OPTIMIZE: return ON_OPTIMIZE;
    case COMMAND_REPORT: return ON_REPORT;
    default: return ON_PARAMS;
    }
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

/* A whole number in [lo, hi] for option `option`. */
static int parse_count(const char *option, const char *text, unsigned long long lo, unsigned long long hi,
                       unsigned long long *out)
{
    char *end;
    errno = 0;
    unsigned long long n = strtoull(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || text[0] == '-' || n < lo || n > hi) {
        diag_error("%s '%s': expected a whole number from %llu to %llu", option, text, lo, hi);
        return -1;
    }
    *out = n;
    return 0;
}

static int parse_long(const char *option, const char *text, long lo, long hi, long *out)
{
    unsigned long long n;
    if (parse_count(option, text, (unsigned long long)lo, (unsigned long long)hi, &n) != 0) return -1;
    *out = (long)n;
    return 0;
}

/* --shard K/M: part K (1-based) of M. */
static int parse_shard(const char *text, options_t *o)
{
    char *end;
    errno = 0;
    long k = strtol(text, &end, 10);
    long m = 0;
    int ok = end != text && *end == '/' && errno == 0;
    if (ok) {
        const char *m_text = end + 1;
        m = strtol(m_text, &end, 10);
        ok = end != m_text && *end == '\0' && errno == 0 && m >= 1 && m <= 1000000L && k >= 1 && k <= m;
    }
    if (!ok) {
        diag_error("--shard '%s': expected K/M with 1 <= K <= M (e.g. --shard 2/4)", text);
        return -1;
    }
    o->shard_k = k, o->shard_m = m;
    return 0;
}

static int parse_target_dose(const char *text, double *out)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v) || v <= 0.0) {
        diag_error("--target-dose '%s': expected a volume in m^3 > 0 (e.g. 6e-6 for 6 mL)", text);
        return -1;
    }
    *out = v;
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
        if (o->command != COMMAND_COMPARE && o->nconfigs == 1) {
            diag_error("%s takes one --config (compare takes several)", args_command_name(o->command));
            return -1;
        }
        if (*value == '\0') {
            diag_error("--config needs a file name");
            return -1;
        }
        o->configs[o->nconfigs++] = value;
        return 0;
    case OPT_SET: return add_set(o, value);
    case OPT_CYCLES: o->cycles_given = 1; return parse_cycles(value, &o->cycles);
    case OPT_RTOL: o->overrides[o->noverrides++] = (override_t){"--rtol", "solver.rtol", value, NULL}; return 0;
    case OPT_METHOD: o->overrides[o->noverrides++] = (override_t){"--method", "solver.method", value, NULL}; return 0;
    case OPT_SAMPLE: return parse_sample(value, &o->sample_interval);
    case OPT_CSV: return set_path(&o->csv_path, "--csv", value);
    case OPT_SVG: return set_path(&o->svg_path, "--svg", value);
    case OPT_REPORT: return set_path(&o->report_path, "--report", value);
    case OPT_JSON: o->json = 1; return 0;
    case OPT_STRICT: o->strict = 1; return 0;
    case OPT_HELP: o->help_for = o->command, o->command = COMMAND_HELP; return 0;
    case OPT_VARY: o->varies[o->nvaries++] = value; return 0;
    case OPT_LHS: return parse_long("--lhs", value, 1, 100000000L, &o->lhs);
    case OPT_SEED: return parse_count("--seed", value, 0, ~0ULL, &o->seed);
    case OPT_DESIGNS: return set_path(&o->designs_path, "--designs", value);
    case OPT_OUT: return set_path(&o->out_path, "--out", value);
    case OPT_JOBS: return parse_long("--jobs", value, 1, 4096, &o->jobs);
    case OPT_SHARD: return parse_shard(value, o);
    case OPT_RESUME: o->resume = 1; return 0;
    case OPT_QUIET: o->quiet = 1; return 0;
    case OPT_MAX_STEPS: return parse_count("--max-steps", value, 1, 1000000000000ULL, &o->max_steps);
    case OPT_MINIMIZE:
        if (o->minimize != NULL || *value == '\0') {
            diag_error(o->minimize != NULL ? "--minimize given twice (one criterion: weigh its parts, "
                       "e.g. '1.0*dose_error + 0.2*duration')" : "--minimize needs an expression");
            return -1;
        }
        o->minimize = value;
        return 0;
    case OPT_SUBJECT_TO: o->subject_to[o->nsubject_to++] = value; return 0;
    case OPT_TARGET_DOSE: return parse_target_dose(value, &o->target_dose);
    case OPT_BUDGET: return parse_long("--budget", value, 2, 100000000L, &o->budget);
    case OPT_LOG: return set_path(&o->log_path, "--log", value);
    case OPT_BEST: return set_path(&o->best_path, "--best", value);
    case OPT_REQUIRE: return set_path(&o->require_path, "--require", value);
    case OPT_WRITE_CONFIG: return set_path(&o->write_config_path, "--write-config", value);
    }
    return 0;
}

/* Two outputs to one file would overwrite each other. */
static int check_distinct_outputs(const options_t *o)
{
    const char *paths[] = {o->csv_path, o->svg_path, o->report_path, o->log_path, o->best_path,
                           o->write_config_path, o->out_path};
    const char *names[] = {"--csv", "--svg", "--report", "--log", "--best", "--write-config", "--out"};
    enum { NOUT = sizeof paths / sizeof paths[0] };
    for (int i = 0; i < NOUT; i++)
        for (int j = i + 1; j < NOUT; j++)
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
        if (spec == NULL && command == COMMAND_REPORT && arg[0] != '-' && o->study_path == NULL) {
            o->study_path = arg; /* dosesim report STUDY.csv */
            continue;
        }
        if (spec == NULL && command == COMMAND_MERGE && arg[0] != '-') {
            o->parts[o->nparts++] = arg; /* merge PARTS... */
            continue;
        }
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
    o->seed = 1;
    o->shard_k = o->shard_m = 1;
    o->max_steps = DEFAULT_SWEEP_MAX_STEPS;
    o->target_dose = (double)NAN;
    o->budget = DEFAULT_BUDGET;
    if (argc < 2) {
        diag_error("no command given (run, compare, params, sweep, merge, optimize or report; see 'dosesim --help')");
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
            diag_error("help: unknown command '%s' (run, compare, params, sweep, merge, optimize or report)", argv[2]);
            return EXIT_USAGE;
        }
        return EXIT_DONE;
    }
    o->command = command_from_name(first);
    if (o->command == COMMAND_NONE) {
        diag_error("unknown command '%s' (run, compare, params, sweep, merge, optimize or report; see 'dosesim --help')", first);
        return EXIT_USAGE;
    }
    /* Every option could be a --config or a --set: argc bounds both lists. */
    o->configs = calloc((size_t)argc, sizeof *o->configs);
    o->overrides = calloc((size_t)argc, sizeof *o->overrides);
    o->varies = calloc((size_t)argc, sizeof *o->varies);
    o->parts = calloc((size_t)argc, sizeof *o->parts);
    o->subject_to = calloc((size_t)argc, sizeof *o->subject_to);
    if (o->configs == NULL || o->overrides == NULL || o->varies == NULL || o->parts == NULL || o->subject_to == NULL) {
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
    free((void *)o->varies);
    free((void *)o->parts);
    free((void *)o->subject_to);
    o->overrides = NULL, o->configs = NULL, o->varies = NULL, o->parts = NULL, o->subject_to = NULL;
    o->nsubject_to = 0;
    o->noverrides = o->nconfigs = 0;
}

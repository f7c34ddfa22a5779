/* The command line: which command, and its options, checked but not yet applied. */
#ifndef DOSESIM_ARGS_H
#define DOSESIM_ARGS_H

#include <stddef.h>

typedef enum {
    COMMAND_NONE = 0,
    COMMAND_RUN,
    COMMAND_COMPARE,
    COMMAND_PARAMS,
    COMMAND_OPTIMIZE, /* cli/cmd_optimize.c */
    COMMAND_REPORT,   /* cli/cmd_report.c */
    COMMAND_HELP,    /* dosesim --help, dosesim help [COMMAND] */
    COMMAND_VERSION  /* dosesim --version */
} command_t;

/* A parameter assignment from the command line: --set NAME=VALUE, or the shorthands
 * --rtol R (solver.rtol) and --method M (solver.method). Applied in command-line order. */
typedef struct override {
    const char *option; /* "--set", "--rtol", "--method": named in error messages */
    const char *name;   /* parameter name (points into argv or a static string) */
    const char *value;  /* value text: a number or an enumeration label */
    char *owned;        /* --set: the copy of NAME that name points to (freed by args_free) */
} override_t;

typedef struct options {
    command_t command;
    command_t help_for;        /* COMMAND_HELP: the command asked about (COMMAND_NONE: general) */
    int drive;                 /* DOSE_DRIVE_*, or -1 when --drive was not given */
    const char **configs;      /* --config FILE, in order */
    size_t nconfigs;
    override_t *overrides;     /* --set, --rtol, --method, in order */
    size_t noverrides;
    long cycles;               /* --cycles N (default 3) */
    double sample_interval;    /* --sample DT, s (default 0.5 ms); 0 = every accepted step */
    const char *csv_path, *svg_path, *report_path;
    int json;                  /* --json */
    /* optimize, report and the requirements (docs/dosesim.md, "Optimisation") */
    const char **varies;       /* --vary NAME=LO:HI[:log], in order */
    size_t nvaries;
    const char *minimize;      /* --minimize EXPR */
    const char **subject_to;   /* --subject-to CONSTRAINT, in order */
    size_t nsubject_to;
    double target_dose;        /* --target-dose V, m^3; NaN when not given */
    long budget;               /* --budget N evaluations (default DEFAULT_BUDGET) */
    unsigned long seed;        /* --seed S (default 1) */
    long jobs;                 /* --jobs N (default: the processors online) */
    const char *log_path, *best_path, *require_path, *write_config_path;
    const char *study_path;    /* report: the study file */
    const char *out_path;      /* report: --out FILE.html */
} options_t;

enum { DEFAULT_BUDGET = 300 };

enum { DEFAULT_CYCLES = 3 };
#define DEFAULT_SAMPLE_INTERVAL 0.5e-3

/* Parse argv. Returns EXIT_DONE, or EXIT_USAGE after a one-line message on stderr. */
int args_parse(int argc, char **argv, options_t *o);
void args_free(options_t *o);
/* "run", "compare", "params". */
const char *args_command_name(command_t c);

#endif

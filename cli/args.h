/* The command line: which command, and its options, checked but not yet applied. */
#ifndef DOSESIM_ARGS_H
#define DOSESIM_ARGS_H

#include <stddef.h>

typedef enum {
    COMMAND_NONE = 0,
    COMMAND_RUN,
    COMMAND_COMPARE,
    COMMAND_PARAMS,
    COMMAND_SWEEP,   /* dosesim sweep: a parameter study (docs/dosesim.md, "sweep") */
    COMMAND_MERGE,   /* dosesim merge: the shards of a study into one file */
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
    int strict;                /* --strict: warnings about the design and the results are errors */
    /* sweep and merge (cli/cmd_sweep.c, cli/cmd_merge.c) */
    const char **varies;       /* --vary NAME=SPEC, in order (checked by cli/study_design.c) */
    size_t nvaries;
    long lhs;                  /* --lhs N (0: none, the full grid of the --vary axes) */
    unsigned long long seed;   /* --seed S (default 1) */
    const char *designs_path;  /* --designs FILE.csv */
    const char *out_path;      /* --out FILE.csv or FILE.jsonl */
    long jobs;                 /* --jobs N (0: one per core) */
    long shard_k, shard_m;     /* --shard K/M (default 1/1) */
    unsigned long long max_steps; /* --max-steps N: integration steps one design may take */
    int resume, quiet;         /* --resume, --quiet */
    int cycles_given;          /* --cycles was on the command line */
    const char **parts;        /* merge: the part files, in order */
    size_t nparts;
    /* optimize, report and the requirements (docs/dosesim.md, "Optimisation"); --vary, --seed,
     * --jobs and --out above serve them too */
    const char *minimize;      /* --minimize EXPR */
    const char **subject_to;   /* --subject-to CONSTRAINT, in order */
    size_t nsubject_to;
    double target_dose;        /* --target-dose V, m^3; NaN when not given */
    long budget;               /* --budget N evaluations (default DEFAULT_BUDGET) */
    const char *log_path, *best_path, *require_path, *write_config_path;
    const char *study_path;    /* report: the study file */
} options_t;

enum { DEFAULT_BUDGET = 300 };

/* The per-design step cap of a sweep (docs/dosesim.md, "sweep"): some 800 cycles of the default
 * designs, so only a design that has lost its way reaches it. */
#define DEFAULT_SWEEP_MAX_STEPS 500000ULL

enum { DEFAULT_CYCLES = 3 };
#define DEFAULT_SAMPLE_INTERVAL 0.5e-3

/* Parse argv. Returns EXIT_DONE, or EXIT_USAGE after a one-line message on stderr. */
int args_parse(int argc, char **argv, options_t *o);
void args_free(options_t *o);
/* "run", "compare", "params". */
const char *args_command_name(command_t c);

#endif

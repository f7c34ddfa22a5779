/* The usage texts. They are the short form of docs/dosesim.md and docs/dosesim.1; keep them in
 * step when options change. */
#include "help.h"

#include <string.h>

#include "drive.h"

static const char overview[] =
    "usage: dosesim COMMAND [OPTIONS]\n"
    "\n"
    "Simulate volumetric liquid dosing systems (metering pumps) with libdose.\n"
    "\n"
    "commands:\n"
    "  run       simulate cycles of one design: table of cycle figures, CSV, SVG, HTML report\n"
    "  compare   run several designs (every drive by default) and show them side by side\n"
    "  params    list every parameter: name, unit, default, bounds, description\n"
    "  sweep     a parameter study: many designs on every core, one row each, resumable\n"
    "  merge     join the shards of a study (sweep --shard K/M) into one file\n"
    "  optimize  search the design that minimises a criterion under requirements (NLopt)\n"
    "  report    the HTML report of a study file: sensitivities, scatter plots, Pareto front\n"
    "\n"
    "  dosesim --version      the program's and the library's version\n"
    "  dosesim COMMAND --help the options of a command\n"
    "\n"
    "exit status: 0 success, 1 an output could not be written, 2 usage or configuration error\n"
    "(nothing written), 3 simulation failed (what was computed is printed and written),\n"
    "4 requirements not met (run, compare) or no feasible design (optimize).\n";

static const char run_usage[] =
    "usage: dosesim run [--drive @DRIVES@] [--config FILE] [--set NAME=VALUE]...\n"
    "                   [--cycles N] [--rtol R] [--method rodas5p|rodas4|dopri5|rk4]\n"
    "                   [--csv FILE] [--sample DT] [--svg FILE] [--report FILE] [--json]\n"
    "                   [--strict]\n"
    "                   [--require FILE] [--target-dose V] [--write-config FILE]\n"
    "\n"
    "Simulate N cycles of one design and print a table of the figures of each cycle.\n"
    "\n"
    "  --drive D        @DRIVE_CHOICE@; overrides the config file's 'drive'\n"
    "  --config FILE    INI file of parameters ([section] key = value, SI units)\n"
    "  --set NAME=VALUE set one parameter (e.g. --set dispenser.bore=0.025 or =25mm; a unit\n"
    "                   is checked against the parameter's); repeatable, applied after the\n"
    "                   config file, in order\n"
    "  --cycles N       number of cycles (default 3)\n"
    "  --rtol R         relative tolerance of the integrator (= --set solver.rtol=R)\n"
    "  --method M       integration method: rodas5p (default), rodas4, dopri5, rk4 (= --set solver.method=M)\n"
    "  --csv FILE       write the time series as CSV (sampled every DT, plus every event)\n"
    "  --sample DT      sampling interval of the time series in seconds (default 0.0005;\n"
    "                   0: every integrator step)\n"
    "  --svg FILE       write the figure (the paper's Figure 7 panels) as SVG\n"
    "  --report FILE    write one self-contained HTML report (parameters, figures, warnings)\n"
    "  --json           print the results as JSON instead of the table\n"
    "  --strict         warnings are errors: parameters the drive does not use (exit 2),\n"
    "                   results no real pump gives (exit 3)\n"
    "  --require FILE   requirements, one a line (e.g. 'duration <= 1.6'): a pass/fail table\n"
    "                   with the margin of each; exit status 4 when one is not met\n"
    "  --target-dose V  the dose aimed at, m^3 (for the figure dose_error)\n"
    "  --write-config FILE  write the complete design (every parameter) as a config file\n";

static const char compare_usage[] =
    "usage: dosesim compare [--config FILE]... [--set NAME=VALUE]... [--cycles N]\n"
    "                       [--rtol R] [--method M] [--sample DT] [--svg FILE]\n"
    "                       [--report FILE] [--json] [--strict] [--require FILE [--minimize EXPR]]\n"
    "\n"
    "Run several designs and show them side by side: one table (the figures of each design's\n"
    "last cycle) and one figure (each design's last cycle, time from its start). Without\n"
    "--config, the drives (@DRIVES_OR@) with their default parameters are compared.\n"
    "\n"
    "  --config FILE    one design per file (repeatable; the file's 'drive' picks its drive)\n"
    "  --set NAME=VALUE applied to every design, after its file\n"
    "  --cycles N       cycles per design (default 3; the last one is compared)\n"
    "  --rtol, --method, --sample, --svg, --report, --json, --strict   as for 'dosesim run'\n"
    "  --require FILE   each design's pass/fail table, then the designs meeting every\n"
    "                   requirement (exit status 4 when none does)\n"
    "  --minimize EXPR  order those designs, best first (e.g. duration)\n"
    "  --target-dose V  the dose aimed at, m^3 (for dose_error)\n";

static const char optimize_usage[] =
    "usage: dosesim optimize --vary NAME=LO:HI[:log]... --minimize EXPR [--subject-to CONSTRAINT]...\n"
    "                        [--require FILE] [--target-dose V] [--budget N] [--seed S] [--jobs N]\n"
    "                        [--log FILE.csv] [--best FILE.ini] [--report FILE.html]\n"
    "                        [--drive D] [--config FILE] [--set NAME=VALUE]... [--cycles K]\n"
    "                        [--rtol R] [--method M]\n"
    "\n"
    "Search the design that minimises a criterion: a Latin-hypercube sample, then NLopt's COBYLA\n"
    "from its best points. Each design runs K cycles (default 3); the figures are the last one's.\n"
    "A design is feasible when it runs every cycle without cavitation or a stall and meets every\n"
    "requirement; only a feasible design can be the result.\n"
    "\n"
    "  --vary NAME=LO:HI[:log]   a real parameter and its range (SI units; log: a scale parameter)\n"
    "  --minimize EXPR   numbers, figures, + - * /, abs, min, max, parentheses, e.g.\n"
    "                    '1.0*dose_error + 0.2*duration + 1e-3*e_motor'\n"
    "  figures           the names of dose_cycle_t (duration, v_delivered, p_disp_max, e_motor, ...,\n"
    "                    SI units), dose_error (with --target-dose), productivity = v_delivered /\n"
    "                    duration, dose_spread = (max - min) / mean of v_delivered over the K cycles\n"
    "  --subject-to C    a requirement 'EXPR <= EXPR' (or >=, <, >), e.g. 'p_disp_max <= 12e6'\n"
    "  --require FILE    requirements, one a line\n"
    "  --budget N        evaluations in all (default 300)\n"
    "  --seed S          seed of the sample (default 1)\n"
    "  --jobs N          designs evaluated side by side (default: every processor); the result\n"
    "                    does not depend on it\n"
    "  --log FILE.csv    every evaluation: parameters, figures, status, criterion, margins, feasible\n"
    "  --best FILE.ini   the best design, complete: 'dosesim run --config FILE.ini --cycles K'\n"
    "                    reproduces its figures exactly\n"
    "  --report FILE     the study's HTML report (as 'dosesim report')\n"
    "\n"
    "exit status 4 when no feasible design was found.\n";

static const char report_usage[] =
    "usage: dosesim report STUDY.csv --out FILE.html\n"
    "\n"
    "The report of a study file (a log of 'dosesim optimize', or any CSV whose columns are\n"
    "parameter names and figures): for each figure its sensitivity to each varied parameter\n"
    "(normalised elasticities at the study's centre and Spearman's rank correlation over the\n"
    "study) as a table and a heat map, scatter plots of each figure against each parameter, and\n"
    "the non-dominated designs of dose accuracy, productivity and energy. One self-contained\n"
    "HTML file, figures as SVG.\n";

static const char params_usage[] =
    "usage: dosesim params [--drive @DRIVES@] [--json]\n"
    "\n"
    "List every parameter: name, unit, default (for both drives, or for the one given),\n"
    "bounds and description. These names serve config files, --set and the library.\n"
    "\n"
    "  --drive D   only the parameters drive D uses, with its defaults\n"
    "  --json      print the list as JSON\n";

static const char sweep_usage[] =
    "usage: dosesim sweep [--drive D] [--config FILE] [--set NAME=VALUE]... [--rtol R] [--method M]\n"
    "                     (--vary NAME=SPEC... [--lhs N [--seed S]] | --designs FILE.csv)\n"
    "                     [--cycles C] --out FILE.csv|FILE.jsonl [--jobs N] [--shard K/M]\n"
    "                     [--max-steps N] [--resume] [--quiet] [--require FILE [--target-dose V]]\n"
    "                     [--report FILE.html]\n"
    "\n"
    "Run every design of a study and write one row a design, sorted by design index: the\n"
    "varied parameters, status (ok, invalid, stalled, step_cap, failed), message, cycles done,\n"
    "the last cycle's figures and the first's (prefixed first.), in SI units (listed with the\n"
    "study in FILE.meta.json). A design that fails is a row; the sweep goes on.\n"
    "\n"
    "  --vary NAME=LO:HI:N      a grid axis of N values (NAME=LO:HI:N:log: logarithmic);\n"
    "  --vary NAME=a,b,c        listed values; several --vary make the full grid\n"
    "  --lhs N                  N designs of a Latin hypercube over --vary NAME=LO:HI[:log] ranges\n"
    "  --seed S                 the hypercube's random seed (default 1)\n"
    "  --designs FILE.csv       one design a row, columns named by parameter\n"
    "  --cycles C               cycles per design from its initial state (default 3)\n"
    "  --out FILE               .csv or .jsonl; written at the end, atomically\n"
    "  --jobs N                 threads (default: one per core)\n"
    "  --shard K/M              only designs K-1, K-1+M, K-1+2M, ... (join with dosesim merge)\n"
    "  --max-steps N            integration steps one design may take (default 500000)\n"
    "  --require FILE           a margin column per requirement and 'feasible' (as optimize)\n"
    "  --target-dose V          the dose aimed at, m^3 (for dose_error in requirements)\n"
    "  --report FILE.html       the study's report (as 'dosesim report'; needs --out FILE.csv)\n"
    "  --resume                 go on with the journal FILE.journal of an interrupted sweep\n"
    "  --quiet                  no progress line and no summary on stderr\n"
    "  --drive, --config, --set, --rtol, --method   the base design, as for 'dosesim run'\n";

static const char merge_usage[] =
    "usage: dosesim merge PART... --out FILE\n"
    "\n"
    "Join the parts of one study (dosesim sweep --shard K/M) into the file one run of the whole\n"
    "study writes. The parts must belong to one study and hold every design.\n";

/* The drives the library has, in the texts' places: @DRIVES@ "hydraulic|cam", @DRIVES_OR@
 * "hydraulic or cam", @DRIVE_CHOICE@ "hydraulic (default) or cam". */
static void put_drives(FILE *f, const char *key)
{
    int n = drive_count();
    for (int k = 0; k < n; k++) {
        const char *sep = strcmp(key, "@DRIVES@") == 0 ? "|" : k == n - 1 ? " or " : ", ";
        if (k > 0) fputs(sep, f);
        fputs(drive_name(drive_listed(k)), f);
        if (k == 0 && strcmp(key, "@DRIVE_CHOICE@") == 0) fputs(" (default)", f);
    }
}

static void put_text(FILE *f, const char *text)
{
    static const char *const keys[] = {"@DRIVES@", "@DRIVES_OR@", "@DRIVE_CHOICE@"};
    while (*text != '\0') {
        const char *at = strchr(text, '@');
        size_t k = 0;
        while (at != NULL && k < 3 && strncmp(at, keys[k], strlen(keys[k])) != 0) k++;
        if (at == NULL || k == 3) {
            size_t n = at == NULL ? strlen(text) : (size_t)(at - text) + 1;
            fwrite(text, 1, n, f);
            text += n;
            continue;
        }
        fwrite(text, 1, (size_t)(at - text), f);
        put_drives(f, keys[k]);
        text = at + strlen(keys[k]);
    }
}

void help_print(FILE *f, command_t command)
{
    switch (command) {
    case COMMAND_RUN: put_text(f, run_usage); break;
    case COMMAND_COMPARE: put_text(f, compare_usage); break;
    case COMMAND_PARAMS: put_text(f, params_usage); break;
    case COMMAND_SWEEP: put_text(f, sweep_usage); break;
    case COMMAND_MERGE: put_text(f, merge_usage); break;
    case COMMAND_OPTIMIZE: put_text(f, optimize_usage); break;
    case COMMAND_REPORT: put_text(f, report_usage); break;
    default: put_text(f, overview); break;
    }
}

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
    "\n"
    "  dosesim --version      the program's and the library's version\n"
    "  dosesim COMMAND --help the options of a command\n"
    "\n"
    "exit status: 0 success, 1 an output could not be written, 2 usage or configuration error\n"
    "(nothing written), 3 simulation failed (what was computed is printed and written).\n";

static const char run_usage[] =
    "usage: dosesim run [--drive @DRIVES@] [--config FILE] [--set NAME=VALUE]...\n"
    "                   [--cycles N] [--rtol R] [--method rodas5p|rodas4|dopri5|rk4]\n"
    "                   [--csv FILE] [--sample DT] [--svg FILE] [--report FILE] [--json]\n"
    "\n"
    "Simulate N cycles of one design and print a table of the figures of each cycle.\n"
    "\n"
    "  --drive D        @DRIVE_CHOICE@; overrides the config file's 'drive'\n"
    "  --config FILE    INI file of parameters ([section] key = value, SI units)\n"
    "  --set NAME=VALUE set one parameter (e.g. --set dispenser.bore=0.025); repeatable,\n"
    "                   applied after the config file, in order\n"
    "  --cycles N       number of cycles (default 3)\n"
    "  --rtol R         relative tolerance of the integrator (= --set solver.rtol=R)\n"
    "  --method M       integration method: rodas5p (default), rodas4, dopri5, rk4 (= --set solver.method=M)\n"
    "  --csv FILE       write the time series as CSV (sampled every DT, plus every event)\n"
    "  --sample DT      sampling interval of the time series in seconds (default 0.0005;\n"
    "                   0: every integrator step)\n"
    "  --svg FILE       write the figure (the paper's Figure 7 panels) as SVG\n"
    "  --report FILE    write one self-contained HTML report (parameters, figures, warnings)\n"
    "  --json           print the results as JSON instead of the table\n";

static const char compare_usage[] =
    "usage: dosesim compare [--config FILE]... [--set NAME=VALUE]... [--cycles N]\n"
    "                       [--rtol R] [--method M] [--sample DT] [--svg FILE]\n"
    "                       [--report FILE] [--json]\n"
    "\n"
    "Run several designs and show them side by side: one table (the figures of each design's\n"
    "last cycle) and one figure (each design's last cycle, time from its start). Without\n"
    "--config, the drives (@DRIVES_OR@) with their default parameters are compared.\n"
    "\n"
    "  --config FILE    one design per file (repeatable; the file's 'drive' picks its drive)\n"
    "  --set NAME=VALUE applied to every design, after its file\n"
    "  --cycles N       cycles per design (default 3; the last one is compared)\n"
    "  --rtol, --method, --sample, --svg, --report, --json   as for 'dosesim run'\n";

static const char params_usage[] =
    "usage: dosesim params [--drive @DRIVES@] [--json]\n"
    "\n"
    "List every parameter: name, unit, default (for both drives, or for the one given),\n"
    "bounds and description. These names serve config files, --set and the library.\n"
    "\n"
    "  --drive D   only the parameters drive D uses, with its defaults\n"
    "  --json      print the list as JSON\n";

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
    default: put_text(f, overview); break;
    }
}

/* Building a design. The drive has to be known before the model exists, so a config file is
 * read whole first; its settings are then applied in order, then the command line's. Value
 * errors come from dose_set_string and are placed on the line (or option) that set the value;
 * rules across parameters come from dose_validate and are placed on the line of the first
 * parameter they name that was set somewhere. */
#include "design.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "config.h"
#include "diag.h"
#include "drive.h"
#include "quantity.h"
#include "suggest.h"

/* "FILE:LINE: message" for file settings (the compiler's form), "dosesim: --set: message" for
 * options, "dosesim: message" when no setting is to blame. */
static void report_at(const setting_t *s, const char *message)
{
    if (s == NULL)
        diag_error("%s", message);
    else if (s->in_file)
        diag_located("%s: %s", s->where, message);
    else
        diag_error("%s: %s", s->where, message);
}

static int is_name_char(char c) { return isalnum((unsigned char)c) || c == '_' || c == '.'; }

/* The setting behind the first parameter named in a rule that was set somewhere. */
static const setting_t *first_named_setting(const design_t *d, const char *rule)
{
    const setting_t *best = NULL;
    const char *best_at = NULL;
    for (size_t k = 0; k < d->settings.count; k++) {
        const char *name = d->settings.items[k].name;
        if (law_table_phrase(name) != NULL) name = law_table_phrase(name); /* "cam table: ..." */
        size_t len = strlen(name);
        for (const char *at = strstr(rule, name); at != NULL; at = strstr(at + 1, name)) {
            int whole = (at == rule || !is_name_char(at[-1])) && !is_name_char(at[len]);
            if (whole) {
                const setting_t *s = settings_find(&d->settings, d->settings.items[k].name); /* the one in force */
                if (best_at == NULL || at < best_at) best = s, best_at = at;
                break;
            }
        }
    }
    return best;
}

/* dose_validate joins broken rules with "; ": one line per rule, each at its own place. */
static void report_rules(const design_t *d, const char *message)
{
    char rule[1024];
    const char *p = message;
    while (*p != '\0') {
        const char *end = strstr(p, "; ");
        size_t len = end != NULL ? (size_t)(end - p) : strlen(p);
        if (len >= sizeof rule) len = sizeof rule - 1;
        memcpy(rule, p, len);
        rule[len] = '\0';
        report_at(first_named_setting(d, rule), rule);
        p += len;
        if (end != NULL) p = end + 2;
    }
}

static void report_unknown(const setting_t *s)
{
    char message[512];
    const char *near = suggest_parameter(s->name);
    if (near != NULL)
        snprintf(message, sizeof message, "unknown parameter '%s'; did you mean '%s'?", s->name, near);
    else
        snprintf(message, sizeof message, "unknown parameter '%s' (dosesim params lists them)", s->name);
    report_at(s, message);
}

/* A value with a unit is converted here and set as a number; a plain number or a label goes to
 * the library as written, so that its parsing and its messages stay the one authority. */
static int apply(design_t *d, const setting_t *s)
{
    if (law_table_is_setting(s->name)) return law_tables_apply_setting(&d->tables, d->model, s, d->config);
    int index = dose_param_find(s->name);
    if (index < 0) {
        report_unknown(s);
        return -1;
    }
    dose_param_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    dose_param_info(index, &info);
    double value = 0.0;
    char why[400];
    int rc;
    switch (quantity_read(s->value, info.unit, &value, why, sizeof why)) {
    case QUANTITY_CONVERTED:
        rc = dose_set(d->model, s->name, value);
        break;
    case QUANTITY_ERROR: {
        char message[600];
        snprintf(message, sizeof message, "%s = '%s': %s", s->name, s->value, why);
        report_at(s, message);
        return -1;
    }
    default:
        rc = dose_set_string(d->model, s->name, s->value);
        break;
    }
    if (rc == DOSE_OK) return 0;
    report_at(s, dose_last_error(d->model));
    return -1;
}

/* The drives that use a parameter, named: "the cam drive", "the cam and hydraulic drives". */
static void users_of(const dose_param_info_t *info, char *out, size_t size)
{
    size_t used = 0;
    int named = 0;
    out[0] = '\0';
    for (int drive = 0; drive < 31; drive++) {
        if (!(info->drives & (1 << drive))) continue;
        int n = snprintf(out + used, size - used, "%s%s", named ? " and " : "", drive_name(drive));
        if (n > 0 && (size_t)n < size - used) used += (size_t)n;
        named++;
    }
    if (used + 8 < size) snprintf(out + used, size - used, named > 1 ? " drives" : " drive");
}

/* Settings the chosen drive never reads: a warning (an error under --strict). A config file
 * that sets no drive but only the other drive's parameters is most likely missing its
 * "drive = ..." line, and the message says so. */
static int check_unused(const design_t *d, int file_drive, int flags)
{
    int strict = (flags & DESIGN_STRICT) != 0, unused = 0;
    for (size_t k = 0; k < d->settings.count; k++) {
        const setting_t *s = &d->settings.items[k];
        if (!s->in_file && (flags & DESIGN_SHARED_OVERRIDES)) continue; /* design_check_shared_overrides */
        dose_param_info_t info;
        int index = dose_param_find(s->name);
        if (law_table_is_setting(s->name)) { /* not the library's parameter: the drives it fits */
            memset(&info, 0, sizeof info);
            info.drives = law_table_used_by(s->name);
            if ((info.drives >> d->drive) & 1) continue;
        } else if (index < 0 || drive_param_info(index, d->drive, &info))
            continue;
        char users[96], message[600];
        users_of(&info, users, sizeof users);
        int hint = s->in_file && file_drive < 0 && info.drives != 0;
        int only = 0;
        while (only < 31 && info.drives != (1 << only)) only++;
        snprintf(message, sizeof message, "%s%s is used only by the %s, not by the %s drive: it has no effect%s%s%s",
                 strict ? "" : "warning: ", s->name, users, drive_name(d->drive),
                 hint && only < 31 ? " (the file sets no drive; did you mean 'drive = " : "",
                 hint && only < 31 ? drive_name(only) : "", hint && only < 31 ? "'?)" : "");
        report_at(s, message);
        unused++;
    }
    return strict && unused > 0 ? -1 : 0;
}
static void make_label(design_t *d)
{
    if (d->config == NULL) {
        snprintf(d->label, sizeof d->label, "%s", drive_name(d->drive));
        return;
    }
    const char *base = strrchr(d->config, '/');
    base = base != NULL ? base + 1 : d->config;
    size_t len = strlen(base);
    if (len > 4 && strcmp(base + len - 4, ".ini") == 0) len -= 4;
    if (len >= sizeof d->label) len = sizeof d->label - 1;
    memcpy(d->label, base, len);
    d->label[len] = '\0';
}

int design_build_checked(design_t *d, const char *config, int drive_option, const override_t *overrides,
                         size_t noverrides, int flags)
{
    memset(d, 0, sizeof *d);
    d->config = config;
    int file_drive = -1;
    /* a file with bad lines still has its good lines applied below, so that their value errors
     * are reported in the same run */
    int file_failed = config != NULL && config_read(config, &d->settings, &file_drive) != EXIT_DONE;
    d->drive = drive_option >= 0 ? drive_option : file_drive >= 0 ? file_drive : DOSE_DRIVE_HYDRAULIC;
    make_label(d);
    for (size_t k = 0; k < noverrides; k++)
        if (settings_add(&d->settings, overrides[k].name, overrides[k].value, overrides[k].option, 0) != 0) {
            diag_error("out of memory");
            return EXIT_USAGE;
        }
    d->model = dose_model_new(d->drive);
    if (d->model == NULL) {
        diag_error("out of memory creating the model");
        return EXIT_USAGE;
    }
    /* every bad setting is reported, not only the first: a file with four slips shows four */
    int failed = 0;
    for (size_t k = 0; k < d->settings.count; k++)
        if (apply(d, &d->settings.items[k]) != 0) failed++;
    if (failed || file_failed) return EXIT_USAGE;
    if (dose_validate(d->model) != DOSE_OK) {
        report_rules(d, dose_last_error(d->model));
        return EXIT_USAGE;
    }
    if (check_unused(d, file_drive, flags) != 0) return EXIT_USAGE;
    return EXIT_DONE;
}

int design_build(design_t *d, const char *config, int drive_option, const override_t *overrides,
                 size_t noverrides)
{
    return design_build_checked(d, config, drive_option, overrides, noverrides, 0);
}

int design_check_shared_overrides(const design_t *designs, size_t n, const override_t *overrides,
                                  size_t noverrides, int flags)
{
    int unused = 0;
    for (size_t k = 0; k < noverrides; k++) {
        int index = dose_param_find(overrides[k].name), used = 0;
        dose_param_info_t info;
        for (size_t j = 0; index >= 0 && j < n && !used; j++) used = drive_param_info(index, designs[j].drive, &info);
        if (index < 0 || used) continue;
        diag_error("%s%s: %s is used by none of the drives compared: it has no effect",
                   flags & DESIGN_STRICT ? "" : "warning: ", overrides[k].option, overrides[k].name);
        unused++;
    }
    return (flags & DESIGN_STRICT) && unused > 0 ? EXIT_USAGE : EXIT_DONE;
}

const char *design_origin(const design_t *d, const char *name)
{
    const setting_t *s = settings_find(&d->settings, name);
    return s != NULL ? s->where : NULL;
}

void design_free(design_t *d)
{
    dose_model_free(d->model);
    d->model = NULL;
    law_tables_free(&d->tables);
    settings_free(&d->settings);
}

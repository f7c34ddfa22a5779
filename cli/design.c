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
        size_t len = strlen(name);
        for (const char *at = strstr(rule, name); at != NULL; at = strstr(at + 1, name)) {
            int whole = (at == rule || !is_name_char(at[-1])) && !is_name_char(at[len]);
            if (whole) {
                const setting_t *s = settings_find(&d->settings, name); /* the one in force */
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

static int apply(design_t *d, const setting_t *s)
{
    if (dose_set_string(d->model, s->name, s->value) == DOSE_OK) return 0;
    report_at(s, dose_last_error(d->model));
    return -1;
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

int design_build(design_t *d, const char *config, int drive_option, const override_t *overrides,
                 size_t noverrides)
{
    memset(d, 0, sizeof *d);
    d->config = config;
    int file_drive = -1;
    if (config != NULL && config_read(config, &d->settings, &file_drive) != EXIT_DONE) return EXIT_USAGE;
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
    for (size_t k = 0; k < d->settings.count; k++)
        if (apply(d, &d->settings.items[k]) != 0) return EXIT_USAGE;
    if (dose_validate(d->model) != DOSE_OK) {
        report_rules(d, dose_last_error(d->model));
        return EXIT_USAGE;
    }
    return EXIT_DONE;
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
    settings_free(&d->settings);
}

/* JSON output. Numbers are printed so that a script reads back the very doubles dose_run_cycle
 * returned (number_text.h); non-finite numbers (unbounded parameters) are null. */
#include "json.h"

#include <math.h>
#include <string.h>

#include "drive.h"
#include "escape.h"
#include "figures.h"
#include "headline.h"
#include "number_text.h"

static void number(FILE *f, double v)
{
    if (isfinite(v))
        number_print(f, v);
    else
        fputs("null", f);
}

static void string_or_null(FILE *f, const char *s)
{
    if (s != NULL)
        escape_json(f, s);
    else
        fputs("null", f);
}

/* A figure the drive does not have (p_pow_max of the cam, pressure_angle_max of the hydraulic
 * drive) is null rather than a 0 that reads as a measurement. */
static void cycle_object(FILE *f, size_t index, const dose_cycle_t *c, int failed, int drive)
{
    size_t n;
    const figure_t *list = figures_list(&n);
    char words[96];
    fprintf(f, "    {\"cycle\": %zu, \"flags\": [", index + 1);
    figure_flags_words(c->flags, failed, words, sizeof words);
    /* the words are ", "-separated identifiers: one JSON string each */
    for (char *w = words, *end; *w != '\0'; w = end) {
        end = strstr(w, ", ");
        if (end != NULL) *end = '\0';
        fprintf(f, "%s\"%s\"", w == words ? "" : ", ", w);
        end = end != NULL ? end + 2 : w + strlen(w);
    }
    fprintf(f, "], \"flag_bits\": %d", c->flags);
    for (size_t k = 0; k < n; k++) {
        fprintf(f, ", \"%s\": ", list[k].key);
        if (!figure_applies(&list[k], drive))
            fputs("null", f);
        else if (list[k].is_count)
            fprintf(f, "%.0f", figure_value(&list[k], c));
        else
            number(f, figure_value(&list[k], c));
    }
    fputc('}', f);
}

static const char *status_word(const run_result_t *r)
{
    return r->status == DOSE_OK ? "ok" : r->status == DOSE_ESTALL ? "stalled" : "failed";
}

/* "value": the number the model holds (SI, after any unit conversion; an enumeration's index,
 * with its "label"), and "text": the value as written. */
static void setting_value(FILE *f, const design_t *d, const setting_t *s)
{
    double value = (double)NAN;
    dose_get(d->model, s->name, &value);
    fputs(", \"value\": ", f), number(f, value);
    dose_param_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    int index = dose_param_find(s->name);
    if (index >= 0 && dose_param_info(index, &info) == DOSE_OK && info.nlabels > 0 && value >= 0.0 &&
        value < (double)info.nlabels)
        fputs(", \"label\": ", f), escape_json(f, info.labels[(int)value]);
    fputs(", \"text\": ", f), escape_json(f, s->value);
}

/* The headline (cli/headline.h) in SI; null when no cycle completed, and for a figure that
 * cannot be had (the spread of one cycle, a peak that was not observed). */
static void headline_object(FILE *f, const run_result_t *r, const char *in)
{
    headline_t h;
    headline_compute(r, &h);
    if (!h.valid) {
        fputs("null", f);
        return;
    }
    const struct {
        const char *key;
        double value;
    } members[] = {
        {"dose", h.dose}, {"flow", h.flow}, {"stroke_rate", h.stroke_rate}, {"cycle_time", h.cycle_time},
        {"dose_spread", h.dose_spread}, {"q_delivery_peak", h.q_delivery_peak},
        {"q_delivery_mean", h.q_delivery_mean}, {"q_delivery_pulsation", h.q_delivery_pulsation},
        {"q_supply_peak", h.q_supply_peak}, {"q_supply_mean", h.q_supply_mean},
        {"q_supply_pulsation", h.q_supply_pulsation}, {"energy_per_dose", h.energy_per_dose},
        {"mean_power", h.mean_power},
    };
    fprintf(f, "{\"cycle\": %zu, \"dose_spread_cycles\": %zu", h.cycle, h.ncomplete);
    for (size_t k = 0; k < sizeof members / sizeof members[0]; k++) {
        fprintf(f, ",\n%s  \"%s\": ", in, members[k].key);
        number(f, members[k].value);
    }
    fputc('}', f);
}

/* The members of a design (no braces), indented for the top level or inside "designs". */
static void design_members(FILE *f, const design_t *d, const run_result_t *r, const warnings_t *w, const char *in)
{
    fprintf(f, "%s\"label\": ", in), escape_json(f, d->label);
    fprintf(f, ",\n%s\"drive\": \"%s\"", in, drive_name(d->drive));
    fprintf(f, ",\n%s\"config\": ", in), string_or_null(f, d->config);
    fprintf(f, ",\n%s\"settings\": [", in);
    for (size_t k = 0; k < d->settings.count; k++) {
        const setting_t *s = &d->settings.items[k];
        fprintf(f, "%s{\"name\": ", k ? ", " : "");
        escape_json(f, s->name);
        setting_value(f, d, s);
        fputs(", \"where\": ", f), escape_json(f, s->where);
        fputc('}', f);
    }
    fprintf(f, "],\n%s\"status\": \"%s\"", in, status_word(r));
    fprintf(f, ",\n%s\"error\": ", in), string_or_null(f, r->status != DOSE_OK ? r->error : NULL);
    fprintf(f, ",\n%s\"headline\": ", in), headline_object(f, r, in);
    fprintf(f, ",\n%s\"cycles\": [\n", in);
    for (size_t i = 0; i < r->ncycles; i++) {
        fputs(in, f);
        cycle_object(f, i, &r->cycles[i], run_result_failed_at(r, i), d->drive);
        fputs(i + 1 < r->ncycles ? ",\n" : "\n", f);
    }
    fprintf(f, "%s]", in);
    fprintf(f, ",\n%s\"warnings\": [", in);
    for (size_t k = 0; k < w->count; k++) {
        const warning_t *item = &w->items[k];
        fprintf(f, "%s\n%s  {\"kind\": \"%s\", \"message\": ", k ? "," : "", in, item->key);
        escape_json(f, item->message);
        fputs(", \"cycles\": [", f);
        for (size_t i = 0; i < item->ncycles; i++) fprintf(f, "%s%zu", i ? ", " : "", item->cycles[i]);
        fputs("]}", f);
    }
    fprintf(f, "%s%s]", w->count ? "\n" : "", w->count ? in : "");
}

static void program_members(FILE *f, const char *command, long cycles_requested)
{
    fprintf(f, "  \"program\": \"dosesim\",\n  \"version\": \"%s\",\n  \"command\": \"%s\",\n", dose_version_string(),
            command);
    if (cycles_requested > 0) fprintf(f, "  \"cycles_requested\": %ld,\n", cycles_requested);
}

void json_run(FILE *f, const design_t *d, long cycles_requested, const run_result_t *r, const warnings_t *w)
{
    json_run_with(f, d, cycles_requested, r, w, NULL, NULL);
}

void json_run_with(FILE *f, const design_t *d, long cycles_requested, const run_result_t *r, const warnings_t *w,
                   void (*more)(FILE *f, void *user), void *user)
{
    fputs("{\n", f);
    program_members(f, "run", cycles_requested);
    design_members(f, d, r, w, "  ");
    if (more != NULL) more(f, user);
    fputs("\n}\n", f);
}

void json_compare(FILE *f, const design_t *designs, const run_result_t *results, const warnings_t *warnings,
                  size_t n, long cycles_requested)
{
    fputs("{\n", f);
    program_members(f, "compare", cycles_requested);
    fputs("  \"designs\": [\n", f);
    for (size_t k = 0; k < n; k++) {
        fputs("   {\n", f);
        design_members(f, &designs[k], &results[k], &warnings[k], "    ");
        fputs(k + 1 < n ? "\n   },\n" : "\n   }\n", f);
    }
    fputs("  ]\n}\n", f);
}

void json_params(FILE *f, int drive)
{
    fputs("{\n", f);
    program_members(f, "params", 0);
    fputs("  \"parameters\": [\n", f);
    int count = dose_param_count(), first = 1;
    for (int i = 0; i < count; i++) {
        dose_param_info_t p;
        if (!drive_param_info(i, drive, &p)) continue;
        int kind = p.flags & DOSE_PARAM_KIND_MASK;
        fputs(first ? "    {\"name\": " : ",\n    {\"name\": ", f);
        first = 0;
        escape_json(f, p.name);
        fputs(", \"unit\": ", f), escape_json(f, p.unit);
        fprintf(f, ", \"kind\": \"%s\"", kind == DOSE_PARAM_ENUM ? "enum" : kind == DOSE_PARAM_INTEGER ? "integer" : "real");
        fputs(", \"drives\": [", f);
        for (int k = 0, listed = 0; k < drive_count(); k++)
            if (p.drives & (1 << drive_listed(k))) {
                fputs(listed++ ? ", " : "", f);
                escape_json(f, drive_name(drive_listed(k)));
            }
        fputs("]", f);
        if (drive >= 0) {
            fputs(", \"default\": ", f);
            number(f, drive_param_default(&p, i, drive));
        } else {
            for (int k = 0; k < drive_count(); k++) {
                fputs(k == 0 ? ", \"default\": {" : ", ", f);
                escape_json(f, drive_name(drive_listed(k)));
                fputs(": ", f), number(f, drive_param_default(&p, i, drive_listed(k)));
            }
            fputc('}', f);
        }
        fputs(", \"min\": ", f), number(f, p.min);
        fputs(", \"max\": ", f), number(f, p.max);
        fprintf(f, ", \"min_open\": %s, \"max_open\": %s", (p.flags & DOSE_PARAM_MIN_OPEN) ? "true" : "false",
                (p.flags & DOSE_PARAM_MAX_OPEN) ? "true" : "false");
        if (kind == DOSE_PARAM_ENUM) {
            fputs(", \"labels\": [", f);
            for (int k = 0; k < p.nlabels; k++) {
                if (k) fputs(", ", f);
                escape_json(f, p.labels[k]);
            }
            fputc(']', f);
        }
        fputs(", \"description\": ", f), escape_json(f, p.doc);
        fputc('}', f);
    }
    fputs("\n  ]\n}\n", f);
}

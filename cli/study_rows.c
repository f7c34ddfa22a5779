/* Formatting the rows. The figures are those of cli/figures.c in its order (the JSON of
 * `dosesim run` uses the same keys); their SI units follow from the display units there. */
#include "study_rows.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "escape.h"
#include "figures.h"

/* The SI unit of a figure from its display unit (values in the rows are SI). */
static const char *si_unit(const figure_t *f)
{
    static const char *const map[][2] = {
        {"ms", "s"}, {"mL", "m^3"}, {"%", "1"}, {"MPa", "Pa"}, {"\xc2\xb0", "rad"}, {"N\xc2\xb7m", "N*m"},
    };
    for (size_t k = 0; k < sizeof map / sizeof map[0]; k++)
        if (strcmp(f->unit, map[k][0]) == 0) return map[k][1];
    return f->unit;
}

static const char *const fixed_after_params[] = {"status", "message", "cycles"};

study_column_t *study_columns(const study_t *s, size_t *count)
{
    size_t nfig;
    const figure_t *figs = figures_list(&nfig);
    size_t n = 1 + s->table.nparams + 3 + 2 * (1 + nfig) + (s->req.count > 0 ? s->req.count + 1 : 0);
    study_column_t *c = calloc(n, sizeof *c);
    if (c == NULL) return NULL;
    size_t k = 0;
    snprintf(c[k++].name, sizeof c->name, "index");
    for (size_t p = 0; p < s->table.nparams; p++, k++) {
        dose_param_info_t info;
        memset(&info, 0, sizeof info);
        info.size = sizeof info;
        snprintf(c[k].name, sizeof c->name, "%s", s->table.names[p]);
        if (dose_param_info(dose_param_find(s->table.names[p]), &info) == DOSE_OK)
            snprintf(c[k].unit, sizeof c->unit, "%s", info.unit);
    }
    for (size_t j = 0; j < 3; j++) snprintf(c[k++].name, sizeof c->name, "%s", fixed_after_params[j]);
    for (int pass = 0; pass < 2; pass++) {
        const char *prefix = pass == 0 ? "" : "first.";
        snprintf(c[k++].name, sizeof c->name, "%sflags", prefix);
        for (size_t j = 0; j < nfig; j++, k++) {
            snprintf(c[k].name, sizeof c->name, "%s%s", prefix, figs[j].key);
            snprintf(c[k].unit, sizeof c->unit, "%s", si_unit(&figs[j]));
        }
    }
    /* --require: a margin per requirement, named by its text (in the unit of its left side), then
     * the verdict */
    for (size_t j = 0; j < s->req.count; j++, k++) snprintf(c[k].name, sizeof c->name, "%s", s->req.items[j].text);
    if (s->req.count > 0) snprintf(c[k++].name, sizeof c->name, "feasible");
    *count = n;
    return c;
}

static void csv_text(FILE *f, const char *text);

void study_write_header(FILE *f, const study_t *s)
{
    if (s->format != STUDY_CSV) return;
    size_t n;
    study_column_t *c = study_columns(s, &n);
    for (size_t k = 0; c != NULL && k < n; k++) {
        if (k) fputc(',', f);
        csv_text(f, c[k].name); /* a requirement's text may hold a comma: min(a, b) <= 1 */
    }
    fputc('\n', f);
    free(c);
}

/* ---- cells ---------------------------------------------------------------------------------- */

static void csv_text(FILE *f, const char *text)
{
    if (strpbrk(text, ",\"\n\r") == NULL) {
        fputs(text, f);
        return;
    }
    fputc('"', f);
    for (const char *p = text; *p != '\0'; p++) {
        if (*p == '"') fputc('"', f);
        fputc(*p == '\n' || *p == '\r' ? ' ' : *p, f);
    }
    fputc('"', f);
}

/* Figures with 17 significant digits, as `dosesim run --json` writes them: one snprintf, which
 * reads back as the same double (the shortest form would cost three times as much per row).
 * Whole numbers below 1e17 (counts, listed values, zeros), which %.17g writes as the integer,
 * are written by the integer conversion: the same text at a tenth of the cost. */
static void number(FILE *f, double v, study_format_t format)
{
    char text[40];
    if (fabs(v) < 1e17 && v == floor(v) && !(v == 0.0 && signbit(v)))
        snprintf(text, sizeof text, "%lld", (long long)v);
    else if (isfinite(v))
        snprintf(text, sizeof text, "%.17g", v);
    else if (format == STUDY_JSONL)
        snprintf(text, sizeof text, "null");
    else
        snprintf(text, sizeof text, "%s", isnan(v) ? "nan" : v > 0 ? "inf" : "-inf");
    fputs(text, f);
}

/* A value's text as a number, if it is all one (a JSON number is then written in the shortest
 * form, which JSON's grammar always takes: "+5", ".5" and "0x10" are not JSON). */
static int as_number(const char *text, double *v)
{
    char *end;
    *v = strtod(text, &end);
    return end != text && *end == '\0' && isfinite(*v);
}

static void key(FILE *f, const study_t *s, const char *prefix, const char *name)
{
    if (s->format == STUDY_CSV) {
        fputc(',', f);
        return;
    }
    fprintf(f, ", \"%s%s\": ", prefix, name);
}

static void figures(FILE *f, const study_t *s, const char *prefix, const dose_cycle_t *c)
{
    size_t nfig;
    const figure_t *figs = figures_list(&nfig);
    const char *none = s->format == STUDY_JSONL ? "null" : "";
    key(f, s, prefix, "flags");
    if (c != NULL)
        fprintf(f, "%d", c->flags);
    else
        fputs(none, f);
    for (size_t j = 0; j < nfig; j++) {
        key(f, s, prefix, figs[j].key);
        if (c == NULL) {
            fputs(none, f);
        } else if (figs[j].is_count) {
            uint64_t n;
            memcpy(&n, (const char *)c + figs[j].offset, sizeof n);
            fprintf(f, "%llu", (unsigned long long)n);
        } else {
            number(f, figure_value(&figs[j], c), s->format);
        }
    }
}

/* --require's cells: each margin (empty, or null, when it has no value) and feasible 0/1. */
static void verdict(FILE *f, const study_t *s, const study_result_t *r)
{
    if (s->req.count == 0) return;
    for (size_t k = 0; k < s->req.count; k++) {
        if (s->format == STUDY_CSV) {
            fputc(',', f);
            if (isfinite(r->margins[k])) number(f, r->margins[k], s->format);
        } else {
            fputs(", ", f);
            escape_json(f, s->req.items[k].text);
            fputs(": ", f);
            number(f, r->margins[k], s->format);
        }
    }
    key(f, s, "", "feasible");
    fputs(r->feasible ? "1" : "0", f);
}

char *study_row_text(const study_t *s, const study_result_t *r)
{
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    if (f == NULL) return NULL;
    int json = s->format == STUDY_JSONL;
    double number_value;
    fprintf(f, json ? "{\"index\": %zu" : "%zu", r->index);
    for (size_t p = 0; p < s->table.nparams; p++) {
        const char *value = design_table_value(&s->table, r->index, p);
        key(f, s, "", s->table.names[p]);
        if (!json)
            csv_text(f, value);
        else if (as_number(value, &number_value))
            number(f, number_value, s->format);
        else
            escape_json(f, value);
    }
    key(f, s, "", "status");
    if (json)
        fprintf(f, "\"%s\"", result_status_word(r->status));
    else
        fputs(result_status_word(r->status), f);
    key(f, s, "", "message");
    if (json)
        escape_json(f, r->message);
    else
        csv_text(f, r->message);
    key(f, s, "", "cycles");
    fprintf(f, "%ld", r->cycles_done);
    figures(f, s, "", r->have_last ? &r->last : NULL);
    figures(f, s, "first.", r->have_first ? &r->first : NULL);
    verdict(f, s, r);
    if (json) fputc('}', f);
    if (fclose(f) != 0) {
        free(text);
        return NULL;
    }
    return text;
}

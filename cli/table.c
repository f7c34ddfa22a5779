/* Column widths are fixed from the headings (not from the values), so that the run table can be
 * printed a row at a time. Headings and units are UTF-8 ("N·m", "ω min"): padding counts code
 * points, not bytes, to keep the columns aligned on a terminal. */
#include "table.h"

#include <math.h>
#include <string.h>

#include "drive.h"
#include "figures.h"
#include "units.h"

enum { MIN_REAL_WIDTH = 8, MIN_COUNT_WIDTH = 9, CYCLE_WIDTH = 5 };

static void pad_right_aligned(FILE *f, const char *text, size_t width)
{
    size_t w = units_display_width(text);
    for (size_t k = w; k < width; k++) fputc(' ', f);
    fputs(text, f);
}

static void pad_left_aligned(FILE *f, const char *text, size_t width)
{
    fputs(text, f);
    for (size_t k = units_display_width(text); k < width; k++) fputc(' ', f);
}

static size_t column_width(const figure_t *fig)
{
    size_t w = fig->is_count ? MIN_COUNT_WIDTH : MIN_REAL_WIDTH;
    size_t h = units_display_width(fig->heading), u = units_display_width(fig->unit);
    if (h > w) w = h;
    if (u > w) w = u;
    return w;
}

static int in_run_table(const figure_t *fig, int drive) { return fig->in_table && figure_applies(fig, drive); }

void table_cycles_header(FILE *f, int drive)
{
    size_t n;
    const figure_t *list = figures_list(&n);
    size_t last_unit = 0; /* the units line ends at the last column that has a unit */
    for (size_t k = 0; k < n; k++)
        if (in_run_table(&list[k], drive) && list[k].unit[0] != '\0') last_unit = k;
    pad_right_aligned(f, "cycle", CYCLE_WIDTH);
    for (size_t k = 0; k < n; k++)
        if (in_run_table(&list[k], drive)) fputs("  ", f), pad_right_aligned(f, list[k].heading, column_width(&list[k]));
    fputs("  flags\n", f);
    pad_right_aligned(f, "", CYCLE_WIDTH);
    for (size_t k = 0; k <= last_unit; k++)
        if (in_run_table(&list[k], drive)) fputs("  ", f), pad_right_aligned(f, list[k].unit, column_width(&list[k]));
    fputc('\n', f);
}

void table_cycles_row(FILE *f, int drive, size_t index, const dose_cycle_t *c, int failed)
{
    size_t n;
    const figure_t *list = figures_list(&n);
    char text[64];
    snprintf(text, sizeof text, "%zu", index + 1);
    pad_right_aligned(f, text, CYCLE_WIDTH);
    for (size_t k = 0; k < n; k++) {
        if (!in_run_table(&list[k], drive)) continue;
        figure_format(&list[k], c, text, sizeof text);
        fputs("  ", f);
        pad_right_aligned(f, text, column_width(&list[k]));
    }
    figure_flags_words(c->flags, failed, text, sizeof text);
    fprintf(f, "  %s\n", text[0] ? text : "-");
    fflush(f); /* a row per cycle: let a pipe see it when it is done */
}

void table_compare(FILE *f, const design_t *designs, const run_result_t *results, size_t n)
{
    size_t nfig;
    const figure_t *list = figures_list(&nfig);
    size_t label_width = strlen("flags"), unit_width = strlen("unit"), col = 12;
    for (size_t k = 0; k < nfig; k++) {
        if (units_display_width(list[k].label) > label_width) label_width = units_display_width(list[k].label);
        if (units_display_width(list[k].unit) > unit_width) unit_width = units_display_width(list[k].unit);
    }
    for (size_t d = 0; d < n; d++)
        if (units_display_width(designs[d].label) > col) col = units_display_width(designs[d].label);

    pad_left_aligned(f, "figure (last cycle)", label_width);
    fputs("  ", f);
    pad_left_aligned(f, "unit", unit_width);
    for (size_t d = 0; d < n; d++) fputs("  ", f), pad_right_aligned(f, designs[d].label, col);
    fputc('\n', f);

    char text[64];
    for (size_t k = 0; k < nfig; k++) {
        if (!list[k].in_table) continue;
        int any = 0;
        for (size_t d = 0; d < n; d++) any |= figure_applies(&list[k], designs[d].drive);
        if (!any) continue;
        pad_left_aligned(f, list[k].label, label_width);
        fputs("  ", f);
        pad_left_aligned(f, list[k].unit, unit_width);
        for (size_t d = 0; d < n; d++) {
            const dose_cycle_t *c = run_result_last(&results[d]);
            if (c != NULL && figure_applies(&list[k], designs[d].drive))
                figure_format(&list[k], c, text, sizeof text);
            else
                snprintf(text, sizeof text, "-");
            fputs("  ", f);
            pad_right_aligned(f, text, col);
        }
        fputc('\n', f);
    }
    pad_left_aligned(f, "flags", label_width);
    fputs("  ", f);
    pad_left_aligned(f, "", unit_width);
    for (size_t d = 0; d < n; d++) {
        const dose_cycle_t *c = run_result_last(&results[d]);
        if (c != NULL)
            figure_flags_words(c->flags, results[d].status != DOSE_OK, text, sizeof text);
        else
            snprintf(text, sizeof text, "not run");
        fputs("  ", f);
        pad_right_aligned(f, text[0] ? text : "-", col);
    }
    fputc('\n', f);
}

/* ---- parameters ---------------------------------------------------------------------------- */

static void format_value(const dose_param_info_t *p, double v, char *out, size_t size)
{
    int kind = p->flags & DOSE_PARAM_KIND_MASK;
    if (kind == DOSE_PARAM_ENUM && v >= 0 && (int)v < p->nlabels)
        snprintf(out, size, "%s", p->labels[(int)v]);
    else
        snprintf(out, size, "%.6g", v);
}

static void format_bounds(const dose_param_info_t *p, char *out, size_t size)
{
    int kind = p->flags & DOSE_PARAM_KIND_MASK;
    if (kind == DOSE_PARAM_ENUM) {
        size_t used = 0;
        out[0] = '\0';
        for (int k = 0; k < p->nlabels && used < size; k++)
            used += (size_t)snprintf(out + used, size - used, "%s%s", k ? "|" : "", p->labels[k]);
        return;
    }
    char lo[32], hi[32];
    if (isinf(p->min)) snprintf(lo, sizeof lo, "-inf"); else snprintf(lo, sizeof lo, "%g", p->min);
    if (isinf(p->max)) snprintf(hi, sizeof hi, "inf"); else snprintf(hi, sizeof hi, "%g", p->max);
    snprintf(out, size, "%s%s, %s%s", (p->flags & DOSE_PARAM_MIN_OPEN) || isinf(p->min) ? "(" : "[", lo, hi,
             (p->flags & DOSE_PARAM_MAX_OPEN) || isinf(p->max) ? ")" : "]");
}

void table_params(FILE *f, int drive)
{
    int count = dose_param_count();
    size_t name_w = 4, unit_w = 4, bounds_w = 6, value_w = 10;
    char unit[64], bounds[128], value[64];
    for (int i = 0; i < count; i++) {
        dose_param_info_t p;
        if (!drive_param_info(i, -1, &p)) continue;
        if (strlen(p.name) > name_w) name_w = strlen(p.name);
        units_pretty(p.unit, unit, sizeof unit);
        if (units_display_width(unit) > unit_w) unit_w = units_display_width(unit);
        format_bounds(&p, bounds, sizeof bounds);
        if (strlen(bounds) > bounds_w) bounds_w = strlen(bounds);
    }
    pad_left_aligned(f, "name", name_w);
    fputs("  ", f), pad_left_aligned(f, "unit", unit_w);
    if (drive < 0) {
        for (int k = 0; k < drive_count(); k++) fputs("  ", f), pad_right_aligned(f, drive_name(drive_listed(k)), value_w);
    } else {
        fputs("  ", f), pad_right_aligned(f, "default", value_w);
    }
    fputs("  ", f), pad_left_aligned(f, "bounds", bounds_w);
    fputs("  description\n", f);
    for (int i = 0; i < count; i++) {
        dose_param_info_t p;
        if (!drive_param_info(i, drive, &p)) continue;
        pad_left_aligned(f, p.name, name_w);
        fputs("  ", f), pad_left_aligned(f, units_pretty(p.unit, unit, sizeof unit), unit_w);
        for (int k = 0; k < drive_count(); k++) {
            int dr = drive_listed(k);
            if (drive >= 0 && dr != drive) continue;
            if (p.drives & (1 << dr))
                format_value(&p, drive_param_default(&p, i, dr), value, sizeof value);
            else
                snprintf(value, sizeof value, "-");
            fputs("  ", f), pad_right_aligned(f, value, value_w);
        }
        format_bounds(&p, bounds, sizeof bounds);
        fputs("  ", f), pad_left_aligned(f, bounds, bounds_w);
        fprintf(f, "  %s\n", p.doc);
    }
}

void table_warnings(FILE *f, const warnings_t *w, const char *label)
{
    for (size_t k = 0; k < w->count; k++) {
        if (label != NULL)
            fprintf(f, "warning: %s: %s\n", label, w->items[k].message);
        else
            fprintf(f, "warning: %s\n", w->items[k].message);
    }
}

/* Engineering units from cli/eng_units.c; an enumeration shows its label, and a value is
 * written with six significant digits in both units so the SI column can be typed back. */
#include "report_parameters.h"

#include <string.h>

#include "drive.h"
#include "eng_units.h"
#include "escape.h"
#include "units.h"

static void element(FILE *f, const char *tag, const char *attrs, const char *content)
{
    fprintf(f, "<%s%s%s>", tag, attrs ? " " : "", attrs ? attrs : "");
    escape_xml(f, content);
    fprintf(f, "</%s>", tag);
}

static int is_enum(const dose_param_info_t *p)
{
    return (p->flags & DOSE_PARAM_KIND_MASK) == DOSE_PARAM_ENUM;
}

/* The value in the parameter's engineering unit (or its label), without the unit. */
static void engineering_text(const dose_param_info_t *p, double v, char *out, size_t size)
{
    if (is_enum(p) && v >= 0 && (int)v < p->nlabels) {
        snprintf(out, size, "%s", p->labels[(int)v]);
        return;
    }
    eng_unit_t u = eng_unit_for(p->name, p->unit);
    double shown = v * u.scale;
    snprintf(out, size, "%.6g", shown == 0.0 ? 0.0 : shown);
}

/* The SI value with its unit ("0.02 m"), or "" for an enumeration or a unit that is already SI. */
static void si_text(const dose_param_info_t *p, double v, char *out, size_t size)
{
    char unit[64];
    eng_unit_t u = eng_unit_for(p->name, p->unit);
    if (is_enum(p) || u.symbol == NULL || u.scale == 1.0) {
        out[0] = '\0';
        return;
    }
    units_pretty(p->unit, unit, sizeof unit);
    snprintf(out, size, "%.6g %s", v, unit);
}

static const char *unit_text(const dose_param_info_t *p, char *out, size_t size)
{
    eng_unit_t u = eng_unit_for(p->name, p->unit);
    if (u.symbol != NULL) return u.symbol;
    return units_pretty(p->unit, out, size);
}

/* A comparison's cell: the engineering value, the SI value on a second line. */
static void value_cell(FILE *f, const dose_param_info_t *p, double v)
{
    char eng[96], si[96];
    engineering_text(p, v, eng, sizeof eng);
    si_text(p, v, si, sizeof si);
    fputs("<td class=\"num\">", f);
    escape_xml(f, eng);
    if (si[0] != '\0') {
        fputs("<span class=\"si\">", f);
        escape_xml(f, si);
        fputs("</span>", f);
    }
    fputs("</td>", f);
}

static void header(FILE *f, const report_t *r)
{
    fputs("<div class=\"scroll\"><table class=\"parameters\">\n<thead><tr><th>parameter</th><th>unit</th>", f);
    if (r->compare)
        for (size_t d = 0; d < r->n; d++) element(f, "th", "class=\"num\"", r->designs[d].label);
    else
        fputs("<th class=\"num\">value</th><th class=\"num\">SI</th><th class=\"num\">default</th><th>set in</th>", f);
    fputs("<th>description</th></tr></thead>\n<tbody>\n", f);
}

void report_parameters(FILE *f, const report_t *r)
{
    char text[96], unit[64];
    header(f, r);
    int count = dose_param_count();
    for (int i = 0; i < count; i++) {
        dose_param_info_t p;
        if (!drive_param_info(i, -1, &p)) continue;
        int used = 0, changed = 0;
        for (size_t d = 0; d < r->n; d++) {
            used |= (p.drives & (1 << r->designs[d].drive)) != 0;
            changed |= design_origin(&r->designs[d], p.name) != NULL;
        }
        if (!used) continue;
        fputs(changed ? "<tr class=\"changed\">" : "<tr>", f);
        fputs("<td><code>", f);
        escape_xml(f, p.name);
        fputs("</code></td>", f);
        element(f, "td", NULL, unit_text(&p, unit, sizeof unit));
        for (size_t d = 0; d < r->n; d++) {
            const design_t *des = &r->designs[d];
            double v = 0.0;
            if (!(p.drives & (1 << des->drive))) {
                element(f, "td", "class=\"num\"", "\xe2\x80\x94");
                continue;
            }
            dose_get(des->model, p.name, &v);
            if (r->compare) {
                value_cell(f, &p, v);
                continue;
            }
            engineering_text(&p, v, text, sizeof text);
            element(f, "td", "class=\"num\"", text);
            si_text(&p, v, text, sizeof text);
            element(f, "td", "class=\"num si\"", text);
            engineering_text(&p, drive_param_default(&p, i, des->drive), text,
                             sizeof text);
            element(f, "td", "class=\"num\"", text);
            const char *origin = design_origin(des, p.name);
            element(f, "td", NULL, origin ? origin : "default");
        }
        element(f, "td", NULL, p.doc);
        fputs("</tr>\n", f);
    }
    fputs("</tbody></table></div>\n", f);
}

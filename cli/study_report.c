/* Like the run's report (cli/report.c) this is well-formed XML as well as HTML, carries its
 * style and its figures inline and refers to nothing outside itself. Each figure is shown in
 * the units of the run table (cli/figures.c); parameters in their SI units. */
#include "study_report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "escape.h"
#include "figures.h"
#include "study_stats.h"
#include "ticks.h"
#include "units.h"

#define FONT "DejaVu Sans, Helvetica, Arial, sans-serif"

static const char style[] =
    "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;color:#1a1a1a;margin:24px auto;max-width:1100px;"
    "padding:0 16px;line-height:1.4;font-size:14px}\n"
    "h1{font-size:22px;margin:0 0 4px}\n"
    "h2{font-size:17px;margin:28px 0 8px;border-bottom:1px solid #ddd;padding-bottom:3px}\n"
    "h3{font-size:14px;margin:16px 0 6px}\n"
    ".meta{color:#555;margin:0 0 12px}\n"
    "table{border-collapse:collapse;font-size:12.5px}\n"
    "th,td{padding:3px 8px;border-bottom:1px solid #e6e6e6;vertical-align:top}\n"
    "th{background:#f3f5f8;text-align:left;font-weight:600}\n"
    "td.num,th.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\n"
    ".scroll{overflow-x:auto}\n"
    ".plots{display:flex;flex-wrap:wrap;gap:8px}\n"
    "figure{margin:0}\n"
    "figure svg{border:1px solid #e3e3e3}\n"
    "figcaption{color:#555;font-size:12.5px;margin-top:4px}\n"
    "p.none{border-left:4px solid #d55e00;background:#fff4ec;padding:6px 10px}\n"
    "footer{margin-top:32px;color:#666;font-size:12px;border-top:1px solid #ddd;padding-top:6px}\n";

/* A scatter plot draws at most this many of the designs that miss a requirement (evenly chosen);
 * feasible designs and the front are always all drawn. It keeps a 10 000-design study's report
 * a few megabytes. */
enum { MAX_GREY_POINTS = 1500 };

/* Colours: designs that ran but miss a requirement, feasible ones, the Pareto front. */
#define GREY "#9a9a9a"
#define BLUE "#0072B2"
#define ORANGE "#D55E00"

typedef struct display {
    char label[96];
    char unit[48];
    double scale;
} display_t;

static void display_of(const study_table_t *s, int k, display_t *d)
{
    d->scale = 1.0;
    d->unit[0] = '\0';
    if (k < 0) {
        snprintf(d->label, sizeof d->label, "criterion");
        return;
    }
    const char *key = s->names->names[k];
    size_t n;
    const figure_t *list = figures_list(&n);
    for (size_t j = 0; j < n; j++)
        if (strcmp(list[j].key, key) == 0) {
            snprintf(d->label, sizeof d->label, "%s", key);
            snprintf(d->unit, sizeof d->unit, "%s", list[j].unit);
            d->scale = list[j].scale;
            return;
        }
    snprintf(d->label, sizeof d->label, "%s", key);
    if (k == s->names->productivity) snprintf(d->unit, sizeof d->unit, "mL/s"), d->scale = 1e6;
    if (k == s->names->dose_error || k == s->names->dose_spread) snprintf(d->unit, sizeof d->unit, "%%"), d->scale = 100.0;
}

static void param_unit(const char *name, char *out, size_t size)
{
    out[0] = '\0';
    int index = dose_param_find(name);
    dose_param_info_t p;
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    if (index >= 0 && dose_param_info(index, &p) == DOSE_OK) units_pretty(p.unit, out, size);
}

static double value_of(const study_table_t *s, size_t i, int k) { return k < 0 ? s->rows[i].criterion : s->rows[i].values[k]; }

static void text_element(FILE *f, const char *tag, const char *attrs, const char *content)
{
    fprintf(f, "<%s%s%s>", tag, attrs ? " " : "", attrs ? attrs : "");
    escape_xml(f, content);
    fprintf(f, "</%s>", tag);
}

/* A number with `digits` significant digits (0: with three decimals); a dash when it has none. */
static void number_cell(FILE *f, double v, int digits)
{
    if (!isfinite(v))
        fputs("<td class=\"num\">\xe2\x80\x94</td>", f);
    else if (digits > 0)
        fprintf(f, "<td class=\"num\">%.*g</td>", digits, v);
    else
        fprintf(f, "<td class=\"num\">%.3f</td>", v);
}

/* ---- the heat map -------------------------------------------------------------------------- */

/* Blue for negative, white for 0, red for positive; |v| >= full is the full colour. */
static void diverging(double v, double full, char *out, size_t size)
{
    if (!isfinite(v)) {
        snprintf(out, size, "#eeeeee");
        return;
    }
    double t = fabs(v) / full;
    if (t > 1.0) t = 1.0;
    int r = v < 0 ? 0x21 : 0xB2, g = v < 0 ? 0x66 : 0x18, b = v < 0 ? 0xAC : 0x2B;
    snprintf(out, size, "#%02X%02X%02X", (int)(255.0 + t * (r - 255)), (int)(255.0 + t * (g - 255)),
             (int)(255.0 + t * (b - 255)));
}

static void heat_map(FILE *f, const study_table_t *s, const study_sensitivity_t *sens, const double *values, double full,
                     const char *id, const char *caption)
{
    enum { LABEL_W = 170, CELL_W = 120, CELL_H = 22, TOP = 40 };
    size_t d = s->nparams;
    int width = LABEL_W + (int)d * CELL_W + 10, height = TOP + (int)sens->nfig * CELL_H + 10;
    fprintf(f, "<figure><svg xmlns=\"http://www.w3.org/2000/svg\" id=\"%s\" class=\"heatmap\" width=\"%d\" height=\"%d\" "
            "viewBox=\"0 0 %d %d\" font-family=\"%s\" font-size=\"11\">\n", id, width, height, width, height, FONT);
    fprintf(f, "<rect width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n", width, height);
    for (size_t j = 0; j < d; j++) {
        fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">", LABEL_W + (int)j * CELL_W + CELL_W / 2, TOP - 10);
        escape_xml(f, s->params[j]);
        fputs("</text>\n", f);
    }
    for (size_t r = 0; r < sens->nfig; r++) {
        display_t disp;
        display_of(s, sens->figure[r], &disp);
        int y = TOP + (int)r * CELL_H;
        fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\">", LABEL_W - 8, y + 15);
        escape_xml(f, disp.label);
        fputs("</text>\n", f);
        for (size_t j = 0; j < d; j++) {
            double v = values[r * d + j];
            char colour[16];
            diverging(v, full, colour, sizeof colour);
            int x = LABEL_W + (int)j * CELL_W;
            fprintf(f, "<rect class=\"cell\" x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\" stroke=\"#ffffff\"/>",
                    x, y, CELL_W, CELL_H, colour);
            if (isfinite(v))
                fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" fill=\"%s\">%.2f</text>\n", x + CELL_W / 2,
                        y + 15, fabs(v) / full > 0.6 ? "#ffffff" : "#1a1a1a", v);
            else
                fputc('\n', f);
        }
    }
    fputs("</svg>", f);
    text_element(f, "figcaption", NULL, caption);
    fputs("</figure>\n", f);
}

static void sensitivity_table(FILE *f, const study_table_t *s, const study_sensitivity_t *sens)
{
    size_t d = s->nparams;
    fputs("<div class=\"scroll\"><table id=\"sensitivity\">\n<thead><tr><th>figure</th><th>unit</th>", f);
    for (size_t j = 0; j < d; j++) {
        fputs("<th class=\"num\">E: ", f);
        escape_xml(f, s->params[j]);
        fputs("</th>", f);
    }
    for (size_t j = 0; j < d; j++) {
        fputs("<th class=\"num\">\xcf\x81: ", f);
        escape_xml(f, s->params[j]);
        fputs("</th>", f);
    }
    fputs("</tr></thead>\n<tbody>\n", f);
    for (size_t r = 0; r < sens->nfig; r++) {
        display_t disp;
        display_of(s, sens->figure[r], &disp);
        fputs("<tr>", f);
        text_element(f, "td", NULL, disp.label);
        text_element(f, "td", NULL, disp.unit);
        for (size_t j = 0; j < d; j++) number_cell(f, sens->elasticity[r * d + j], 0);
        for (size_t j = 0; j < d; j++) number_cell(f, sens->rank[r * d + j], 0);
        fputs("</tr>\n", f);
    }
    fputs("</tbody></table></div>\n", f);
}

/* ---- scatter plots ------------------------------------------------------------------------- */

typedef struct scatter {
    const char *id, *xlabel, *ylabel;
    int width, height;
} scatter_t;

static void range_of(const double *v, size_t n, double *lo, double *hi)
{
    *lo = (double)INFINITY, *hi = -(double)INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i])) *lo = v[i] < *lo ? v[i] : *lo, *hi = v[i] > *hi ? v[i] : *hi;
}

/* kind[i]: 0 not drawn, 1 ran (grey), 2 feasible (blue), 3 on the Pareto front (orange). */
static void scatter_plot(FILE *f, const scatter_t *p, const double *x, const double *y, const int *kind, size_t n)
{
    enum { LEFT = 56, RIGHT = 10, TOP = 10, BOTTOM = 38 };
    double xlo, xhi, ylo, yhi;
    range_of(x, n, &xlo, &xhi);
    range_of(y, n, &ylo, &yhi);
    axis_t ax, ay;
    axis_nice(xlo, xhi, 4, 1, &ax);
    axis_nice(ylo, yhi, 4, 1, &ay);
    int pw = p->width - LEFT - RIGHT, ph = p->height - TOP - BOTTOM;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"%s\" class=\"scatter\" width=\"%d\" height=\"%d\" "
            "viewBox=\"0 0 %d %d\" font-family=\"%s\" font-size=\"10\">\n", p->id, p->width, p->height, p->width,
            p->height, FONT);
    fprintf(f, "<rect width=\"%d\" height=\"%d\" fill=\"#ffffff\"/><rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" "
            "fill=\"none\" stroke=\"#bbbbbb\"/>\n", p->width, p->height, LEFT, TOP, pw, ph);
    char text[48];
    for (double t = axis_first_tick(&ax); t <= ax.hi + 1e-9 * ax.step; t += ax.step) {
        double px = LEFT + (t - ax.lo) / (ax.hi - ax.lo) * pw;
        axis_format(&ax, t, text, sizeof text);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#bbbbbb\"/>"
                "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%s</text>\n", px, TOP + ph, px, TOP + ph + 4, px,
                TOP + ph + 14, text);
    }
    for (double t = axis_first_tick(&ay); t <= ay.hi + 1e-9 * ay.step; t += ay.step) {
        double py = TOP + ph - (t - ay.lo) / (ay.hi - ay.lo) * ph;
        axis_format(&ay, t, text, sizeof text);
        fprintf(f, "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#bbbbbb\"/>"
                "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n", LEFT - 4, py, LEFT, py, LEFT - 6, py + 3, text);
    }
    fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">", LEFT + pw / 2, p->height - 6);
    escape_xml(f, p->xlabel);
    fprintf(f, "</text><text transform=\"translate(11,%d) rotate(-90)\" text-anchor=\"middle\">", TOP + ph / 2);
    escape_xml(f, p->ylabel);
    fputs("</text>\n", f);
    static const char *const colours[] = {NULL, GREY, BLUE, ORANGE};
    size_t grey = 0;
    for (size_t i = 0; i < n; i++) grey += kind[i] == 1;
    size_t stride = grey > MAX_GREY_POINTS ? (grey + MAX_GREY_POINTS - 1) / MAX_GREY_POINTS : 1;
    for (int layer = 1; layer <= 3; layer++) { /* the front drawn last, on top */
        fprintf(f, "<g fill=\"%s\" fill-opacity=\"%s\">", colours[layer], layer == 1 ? "0.5" : "0.85");
        size_t seen = 0;
        for (size_t i = 0; i < n; i++) {
            if (kind[i] != layer || !isfinite(x[i]) || !isfinite(y[i])) continue;
            if (layer == 1 && seen++ % stride != 0) continue; /* a large study: every stride-th grey point */
            double px = LEFT + (x[i] - ax.lo) / (ax.hi - ax.lo) * pw, py = TOP + ph - (y[i] - ay.lo) / (ay.hi - ay.lo) * ph;
            fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%s\"/>", px, py, layer == 3 ? "3.2" : "2.2");
        }
        fputs("</g>\n", f);
    }
    fputs("</svg>", f);
}

static void axis_label(char *out, size_t size, const char *name, const char *unit)
{
    if (unit[0] != '\0')
        snprintf(out, size, "%s, %s", name, unit);
    else
        snprintf(out, size, "%s", name);
}

static void scatter_plots(FILE *f, const study_table_t *s, const study_sensitivity_t *sens, const int *kind, double *x,
                          double *y)
{
    for (size_t r = 0; r < sens->nfig; r++) {
        display_t disp;
        display_of(s, sens->figure[r], &disp);
        char ylabel[160];
        axis_label(ylabel, sizeof ylabel, disp.label, disp.unit);
        fputs("<h3>", f);
        escape_xml(f, ylabel);
        fputs("</h3>\n<div class=\"plots\">\n", f);
        for (size_t j = 0; j < s->nparams; j++) {
            for (size_t i = 0; i < s->nrows; i++)
                x[i] = s->rows[i].params[j], y[i] = value_of(s, i, sens->figure[r]) * disp.scale;
            char unit[48], xlabel[200], id[64];
            param_unit(s->params[j], unit, sizeof unit);
            axis_label(xlabel, sizeof xlabel, s->params[j], unit);
            snprintf(id, sizeof id, "scatter-%zu-%zu", r, j);
            scatter_t p = {id, xlabel, ylabel, 260, 200};
            scatter_plot(f, &p, x, y, kind, s->nrows);
            fputc('\n', f);
        }
        fputs("</div>\n", f);
    }
}

/* ---- the Pareto front ---------------------------------------------------------------------- */

static void pareto_section(FILE *f, const study_table_t *s, const study_pareto_t *p, const int *kind, double *x, double *y)
{
    display_t acc, prod, energy;
    if (p->accuracy >= 0) display_of(s, p->accuracy, &acc);
    display_of(s, p->productivity, &prod);
    display_of(s, p->energy, &energy);
    fprintf(f, "<p>Designs that ran, met every requirement and are not dominated on %s%s%s (higher is better) and "
            "%s (lower is better): %zu of %zu.</p>\n", p->accuracy >= 0 ? acc.label : "",
            p->accuracy >= 0 ? " (lower is better), " : "", prod.label, energy.label, p->count, s->nrows);
    if (p->count == 0) {
        fputs("<p class=\"none\">No design is on the front: none ran and met every requirement.</p>\n", f);
        return;
    }
    fputs("<div class=\"scroll\"><table id=\"pareto\">\n<thead><tr><th class=\"num\">design</th>", f);
    for (size_t j = 0; j < s->nparams; j++) fputs("<th class=\"num\">", f), escape_xml(f, s->params[j]), fputs("</th>", f);
    char label[160];
    const display_t *cols[3] = {p->accuracy >= 0 ? &acc : NULL, &prod, &energy};
    int keys[3] = {p->accuracy, p->productivity, p->energy};
    for (int c = 0; c < 3; c++)
        if (cols[c] != NULL) axis_label(label, sizeof label, cols[c]->label, cols[c]->unit), text_element(f, "th", "class=\"num\"", label);
    fputs("</tr></thead>\n<tbody>\n", f);
    for (size_t i = 0; i < s->nrows; i++) {
        if (!p->on_front[i]) continue;
        fprintf(f, "<tr class=\"front\"><td class=\"num\">%ld</td>", s->rows[i].index);
        for (size_t j = 0; j < s->nparams; j++) number_cell(f, s->rows[i].params[j], 6);
        for (int c = 0; c < 3; c++)
            if (cols[c] != NULL) number_cell(f, s->rows[i].values[keys[c]] * cols[c]->scale, 6);
        fputs("</tr>\n", f);
    }
    fputs("</tbody></table></div>\n<div class=\"plots\">\n", f);
    /* the front seen two objectives at a time */
    int pairs[3][2] = {{p->productivity, p->energy}, {p->productivity, p->accuracy}, {p->energy, p->accuracy}};
    for (int q = 0; q < 3; q++) {
        if (pairs[q][0] < 0 || pairs[q][1] < 0) continue;
        display_t dx, dy;
        display_of(s, pairs[q][0], &dx);
        display_of(s, pairs[q][1], &dy);
        for (size_t i = 0; i < s->nrows; i++)
            x[i] = s->rows[i].values[pairs[q][0]] * dx.scale, y[i] = s->rows[i].values[pairs[q][1]] * dy.scale;
        char xl[160], yl[160], id[32];
        axis_label(xl, sizeof xl, dx.label, dx.unit);
        axis_label(yl, sizeof yl, dy.label, dy.unit);
        snprintf(id, sizeof id, "pareto-plot-%d", q);
        scatter_t sp = {id, xl, yl, 340, 260};
        scatter_plot(f, &sp, x, y, kind, s->nrows);
        fputc('\n', f);
    }
    fputs("</div>\n", f);
}

/* ---- the page ------------------------------------------------------------------------------ */

static void summary(FILE *f, const study_table_t *s, const study_sensitivity_t *sens)
{
    size_t ok = 0, feasible = 0;
    for (size_t i = 0; i < s->nrows; i++) ok += s->rows[i].ok != 0, feasible += s->rows[i].ok && s->rows[i].feasible;
    fprintf(f, "<p class=\"meta\">%zu designs, %zu ran every cycle, %zu of them met every requirement. "
            "libdose %s.</p>\n", s->nrows, ok, feasible, dose_version_string());
    fputs("<table id=\"parameters\"><thead><tr><th>varied parameter</th><th>unit</th><th class=\"num\">from</th>"
          "<th class=\"num\">to</th><th class=\"num\">centre</th></tr></thead>\n<tbody>\n", f);
    for (size_t j = 0; j < s->nparams; j++) {
        double lo = (double)INFINITY, hi = -(double)INFINITY;
        for (size_t i = 0; i < s->nrows; i++) {
            double v = s->rows[i].params[j];
            lo = v < lo ? v : lo, hi = v > hi ? v : hi;
        }
        char unit[48];
        param_unit(s->params[j], unit, sizeof unit);
        fputs("<tr>", f);
        text_element(f, "td", NULL, s->params[j]);
        text_element(f, "td", NULL, unit);
        number_cell(f, lo, 6), number_cell(f, hi, 6), number_cell(f, sens->centre[j], 6);
        fputs("</tr>\n", f);
    }
    fputs("</tbody></table>\n", f);
}

void study_report_write(FILE *f, const study_table_t *s, const char *title)
{
    study_sensitivity_t sens;
    study_pareto_t pareto;
    size_t n = s->nrows ? s->nrows : 1;
    int *kind = calloc(n, sizeof *kind);
    double *x = calloc(n, sizeof *x), *y = calloc(n, sizeof *y);
    int have_sens = study_sensitivity(s, &sens) == 0, have_pareto = study_pareto(s, &pareto) == 0;
    fputs("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head><meta charset=\"utf-8\"/>"
          "<title>", f);
    escape_xml(f, title);
    fprintf(f, "</title>\n<style>\n%s</style></head>\n<body>\n", style);
    text_element(f, "h1", NULL, title);
    fputc('\n', f);
    if (!have_sens || !have_pareto || kind == NULL || x == NULL || y == NULL) {
        fputs("<p class=\"none\">Out of memory: the study's statistics could not be computed.</p>\n", f);
    } else {
        for (size_t i = 0; i < s->nrows; i++)
            kind[i] = !s->rows[i].ok ? 0 : pareto.on_front[i] ? 3 : s->rows[i].feasible ? 2 : 1;
        summary(f, s, &sens);
        fputs("<h2 id=\"sensitivities\">Sensitivity of each figure to each parameter</h2>\n", f);
        fprintf(f, "<p>E: the normalised elasticity (dy/y)/(dx/x) at the centre of the study, from a linear "
                "regression on %s (%zu designs). \xcf\x81: Spearman's rank correlation over every design that ran. "
                "Blue: the figure falls as the parameter rises; red: it rises.</p>\n",
                sens.grid ? "the grid's centre point and its neighbours on each axis" : "the designs nearest the centre",
                sens.nlocal);
        sensitivity_table(f, s, &sens);
        fputs("<div class=\"plots\">\n", f);
        heat_map(f, s, &sens, sens.elasticity, 2.0, "heatmap",
                 "Elasticities at the centre (full colour at |E| >= 2).");
        heat_map(f, s, &sens, sens.rank, 1.0, "heatmap-rank", "Spearman's rank correlation over the study.");
        fputs("</div>\n<h2 id=\"pareto-front\">Pareto front</h2>\n", f);
        pareto_section(f, s, &pareto, kind, x, y);
        fprintf(f, "<h2 id=\"scatter\">Each figure against each parameter</h2>\n<p>Grey: ran, missed a requirement%s; "
                "blue: feasible; orange: on the Pareto front.</p>\n",
                s->nrows > MAX_GREY_POINTS ? " (at most 1500 of them drawn, evenly chosen)" : "");
        scatter_plots(f, s, &sens, kind, x, y);
    }
    fprintf(f, "<footer>dosesim %s, libdose %s</footer>\n</body>\n</html>\n", dose_version_string(), dose_version_string());
    if (have_sens) study_sensitivity_free(&sens);
    if (have_pareto) study_pareto_free(&pareto);
    free(kind), free(x), free(y);
}

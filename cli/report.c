/* The report is well-formed XML as well as HTML (every element closed, only XML's entities), so
 * that it can be checked with any XML parser; it carries its style sheet and its figure inline
 * and refers to nothing outside itself, so it opens the same on a machine with no network. The
 * run's report has one inline script, the mechanism's animation (cli/animation.c). */
#include "report.h"

#include <stdlib.h>

#include "animation.h"
#include "design_text.h"
#include "drive.h"
#include "escape.h"
#include "figures.h"
#include "report_headline.h"
#include "report_parameters.h"
#include "svg_cam.h"

static const char style[] =
    "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;color:#1a1a1a;margin:24px auto;max-width:1010px;"
    "padding:0 16px;line-height:1.4;font-size:14px}\n"
    "h1{font-size:22px;margin:0 0 4px}\n"
    "h2{font-size:17px;margin:28px 0 8px;border-bottom:1px solid #ddd;padding-bottom:3px}\n"
    ".meta{color:#555;margin:0 0 12px}\n"
    "table{border-collapse:collapse;font-size:12.5px}\n"
    "th,td{padding:3px 8px;border-bottom:1px solid #e6e6e6;vertical-align:top}\n"
    "th{background:#f3f5f8;text-align:left;font-weight:600}\n"
    "td.num,th.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\n"
    "table.figures td:first-child{white-space:nowrap}\n"
    "th .unit{display:block;font-weight:400;color:#666}\n"
    "tr.changed td{background:#fff8e1}\n"
    ".scroll{overflow-x:auto}\n"
    "ul.warnings{padding-left:0;list-style:none}\n"
    "ul.warnings li{border-left:4px solid #d55e00;background:#fff4ec;padding:6px 10px;margin:6px 0}\n"
    "ul.warnings li.stiff{border-color:#e69f00;background:#fffaeb}\n"
    "p.ok{border-left:4px solid #009e73;background:#eefaf5;padding:6px 10px}\n"
    "figure{margin:0}\n"
    "figure svg{max-width:100%;height:auto;border:1px solid #e3e3e3}\n"
    "figcaption{color:#555;font-size:12.5px;margin-top:4px}\n"
    "footer{margin-top:32px;color:#666;font-size:12px;border-top:1px solid #ddd;padding-top:6px}\n"
    "section.headline{display:flex;flex-wrap:wrap;gap:8px;margin:8px 0 4px}\n"
    "section.headline h3{flex-basis:100%;font-size:15px;margin:6px 0 0}\n"
    ".tile{flex:1 1 210px;border:1px solid #d6dde8;background:#f6f8fb;border-radius:4px;padding:6px 10px}\n"
    ".tile .name{color:#555;font-size:12px}\n"
    ".tile .value{font-size:20px;font-weight:600;font-variant-numeric:tabular-nums}\n"
    ".tile .value .unit{font-size:13px;font-weight:400;color:#444}\n"
    ".tile .detail{color:#555;font-size:12px}\n"
    "td .si,td.si{color:#777}\n"
    "td .si{display:block;font-size:11px}\n"
    "code{font-family:'DejaVu Sans Mono',monospace;font-size:12.5px}\n";

static void element(FILE *f, const char *tag, const char *attrs, const char *content)
{
    fprintf(f, "<%s%s%s>", tag, attrs ? " " : "", attrs ? attrs : "");
    escape_xml(f, content);
    fprintf(f, "</%s>", tag);
}

static void solver_text(const design_t *d, char *out, size_t size)
{
    double method = 0.0, rtol = 0.0;
    dose_get(d->model, "solver.method", &method);
    dose_get(d->model, "solver.rtol", &rtol);
    int index = dose_param_find("solver.method");
    dose_param_info_t p;
    const char *name = "?";
    if (index >= 0 && drive_param_info(index, -1, &p) && (int)method < p.nlabels) name = p.labels[(int)method];
    snprintf(out, size, "%s, rtol %g", name, rtol);
}

/* One column of the figures table: a cycle of a run, or a design's last cycle. */
typedef struct column {
    char heading[80];
    int drive;
    const dose_cycle_t *cycle; /* NULL: not run (an ellipsis column when heading is "...") */
    int failed;
} column_t;

/* Figures as rows and cycles (or designs) as columns: about twenty figures fit the page down,
 * where twenty columns would not fit it across. A run of many cycles shows its first and last
 * REPORT_EDGE_CYCLES; the table on stdout and the JSON have them all. */
enum { REPORT_EDGE_CYCLES = 5 };

static void figures_table(FILE *f, const column_t *cols, size_t ncols, const char *corner)
{
    size_t n;
    const figure_t *list = figures_list(&n);
    char text[96];
    fputs("<div class=\"scroll\"><table class=\"figures\">\n<thead><tr>", f);
    element(f, "th", NULL, corner);
    fputs("<th>unit</th>", f);
    for (size_t c = 0; c < ncols; c++) element(f, "th", "class=\"num\"", cols[c].heading);
    fputs("</tr></thead>\n<tbody>\n", f);
    for (size_t k = 0; k < n; k++) {
        if (!list[k].in_table) continue;
        int any = 0;
        for (size_t c = 0; c < ncols; c++) any |= cols[c].cycle != NULL && figure_applies(&list[k], cols[c].drive);
        if (!any) continue;
        fputs("<tr>", f);
        element(f, "td", NULL, list[k].label);
        element(f, "td", NULL, list[k].unit);
        for (size_t c = 0; c < ncols; c++) {
            if (cols[c].cycle != NULL && figure_applies(&list[k], cols[c].drive))
                figure_format(&list[k], cols[c].cycle, text, sizeof text);
            else
                snprintf(text, sizeof text, "%s", cols[c].cycle == NULL ? "\xe2\x80\xa6" : "\xe2\x80\x94");
            element(f, "td", "class=\"num\"", text);
        }
        fputs("</tr>\n", f);
    }
    fputs("<tr><td>flags</td><td></td>", f);
    for (size_t c = 0; c < ncols; c++) {
        if (cols[c].cycle != NULL)
            figure_flags_words(cols[c].cycle->flags, cols[c].failed, text, sizeof text);
        else
            snprintf(text, sizeof text, "\xe2\x80\xa6");
        element(f, "td", "class=\"num\"", text[0] ? text : "\xe2\x80\x94");
    }
    fputs("</tr>\n</tbody></table></div>\n", f);
}

static void run_figures(FILE *f, const design_t *d, const run_result_t *r)
{
    column_t cols[2 * REPORT_EDGE_CYCLES + 1];
    size_t ncols = 0;
    int elide = r->ncycles > 2 * REPORT_EDGE_CYCLES;
    for (size_t i = 0; i < r->ncycles; i++) {
        if (elide && i >= REPORT_EDGE_CYCLES && i < r->ncycles - REPORT_EDGE_CYCLES) {
            if (i == REPORT_EDGE_CYCLES) {
                column_t gap = {"\xe2\x80\xa6", d->drive, NULL, 0};
                cols[ncols++] = gap;
            }
            continue;
        }
        column_t *c = &cols[ncols++];
        snprintf(c->heading, sizeof c->heading, "cycle %zu", i + 1);
        c->drive = d->drive, c->cycle = &r->cycles[i], c->failed = run_result_failed_at(r, i);
    }
    if (elide)
        fprintf(f, "<p>Cycles %d to %zu are left out here; the table dosesim prints and its --json output have "
                   "every cycle.</p>\n", REPORT_EDGE_CYCLES + 1, r->ncycles - REPORT_EDGE_CYCLES);
    figures_table(f, cols, ncols, "figure");
}

static int compare_figures(FILE *f, const report_t *r)
{
    column_t *cols = calloc(r->n, sizeof *cols);
    if (cols == NULL) return -1;
    for (size_t d = 0; d < r->n; d++) {
        snprintf(cols[d].heading, sizeof cols[d].heading, "%s", r->designs[d].label);
        cols[d].drive = r->designs[d].drive;
        cols[d].cycle = run_result_last(&r->results[d]);
        cols[d].failed = r->results[d].status != DOSE_OK;
    }
    figures_table(f, cols, r->n, "figure (last cycle)");
    free(cols);
    return 0;
}

static void warnings_section(FILE *f, const report_t *r)
{
    size_t total = 0;
    for (size_t d = 0; d < r->n; d++) total += r->warnings[d].count;
    fputs("<h2 id=\"warnings\">Warnings</h2>\n", f);
    if (total == 0) {
        fputs("<p class=\"ok\">No warnings: no stall, no cavitation, no stiffness, no pressure angle over 30\xc2\xb0.</p>\n", f);
        return;
    }
    fputs("<ul class=\"warnings\">\n", f);
    for (size_t d = 0; d < r->n; d++)
        for (size_t k = 0; k < r->warnings[d].count; k++) {
            const warning_t *w = &r->warnings[d].items[k];
            fprintf(f, "<li class=\"%s\">", w->key);
            if (r->compare) {
                fputs("<strong>", f);
                escape_xml(f, r->designs[d].label);
                fputs(":</strong> ", f);
            }
            escape_xml(f, w->message);
            fputs("</li>\n", f);
        }
    fputs("</ul>\n", f);
}

/* The points of trace t within [t0, t1] of model time: *first and the count returned. */
static size_t points_within(const plot_trace_t *t, double t0, double t1, size_t *first)
{
    size_t lo = t->first, end = t->first + t->count;
    while (lo < end && t->series->points[lo].t < t0) lo++;
    size_t hi = lo;
    while (hi < end && t->series->points[hi].t <= t1) hi++;
    *first = lo;
    return hi - lo;
}

/* For each cam design: its last complete cycle over the cam angle (cli/svg_cam.c). */
static void cam_section(FILE *f, const report_t *r)
{
    int any = 0;
    for (size_t d = 0; d < r->n && d < r->plot->ntraces; d++) {
        const run_result_t *res = &r->results[d];
        size_t complete = res->ncycles - (res->status != DOSE_OK && res->ncycles > 0 ? 1 : 0);
        if (!(drive_reports(r->designs[d].drive) & DOSE_REPORTS_CAM) || complete == 0) continue;
        const dose_cycle_t *c = &res->cycles[complete - 1];
        const plot_trace_t *t = &r->plot->traces[d];
        size_t first, count = points_within(t, c->t_start, c->t_start + c->duration, &first);
        if (count < 2) continue;
        if (!any) fputs("<h2 id=\"cam\">Cam over its angle</h2>\n", f);
        any = 1;
        char title[128];
        snprintf(title, sizeof title, "%s%scycle %zu over the cam angle", r->compare ? r->designs[d].label : "",
                 r->compare ? ": " : "", complete);
        fputs("<figure>\n", f);
        svg_cam_write(f, t->series, first, count, title);
        fputs("<figcaption>Lift, pressure angle (dashed: the 30\xc2\xb0 usually allowed) and follower force of the "
              "last complete cycle. The force is the cam moment over the cam's slope s\xe2\x80\xb2 = v/\xcf\x89; where "
              "the cam is nearly flat (|s\xe2\x80\xb2| under 5 % of its largest: dwells, the ends of rise and "
              "return) it cannot be recovered so and is not drawn.</figcaption>\n</figure>\n", f);
    }
}

void report_write(FILE *f, const report_t *r)
{
    char title[256], solver[96];
    const design_t *first = &r->designs[0];
    if (r->compare) {
        size_t used = (size_t)snprintf(title, sizeof title, "Dosing systems compared:");
        for (size_t d = 0; d < r->n && used < sizeof title; d++)
            used += (size_t)snprintf(title + used, sizeof title - used, "%s %s", d ? "," : "", r->designs[d].label);
    } else {
        design_title(first, title, sizeof title);
    }
    solver_text(first, solver, sizeof solver);

    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n", f);
    fputs("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n", f);
    element(f, "title", NULL, title);
    fprintf(f, "\n<style>\n%s</style>\n</head>\n<body>\n", style);
    element(f, "h1", NULL, title);
    fputs("\n<p class=\"meta\">", f);
    if (!r->compare && r->results[0].status != DOSE_OK)
        fprintf(f, "%zu of %ld cycle%s (the run stopped) \xc2\xb7 solver ", r->results[0].ncycles, r->cycles,
                r->cycles == 1 ? "" : "s");
    else
        fprintf(f, "%ld cycle%s%s \xc2\xb7 solver ", r->cycles, r->cycles == 1 ? "" : "s",
                r->compare ? " per design, the last one compared" : "");
    escape_xml(f, solver);
    fputs(" \xc2\xb7 libdose ", f);
    escape_xml(f, dose_version_string());
    fputs("</p>\n", f);
    for (size_t d = 0; d < r->n; d++) {
        fputs("<p class=\"meta design\">", f);
        if (r->compare) {
            fputs("<strong>", f);
            escape_xml(f, r->designs[d].label);
            fputs(":</strong> ", f);
        }
        design_describe_xml(f, &r->designs[d]);
        fputs("</p>\n", f);
    }

    fputs("<h2 id=\"headline\">Headline</h2>\n", f);
    for (size_t d = 0; d < r->n; d++)
        report_headline(f, &r->results[d], r->compare ? r->designs[d].label : NULL);
    fputs("<p class=\"meta\">Figures of the last complete cycle (the first starts from rest). Mean flows are the "
          "cycle's volumes over its duration; peaks are taken over every integration step, whatever --sample; "
          "pulsation = (peak \xe2\x88\x92 mean)/mean.</p>\n", f);

    warnings_section(f, r);
    fputs("<h2 id=\"figures\">Cycle figures</h2>\n", f);
    if (r->compare)
        compare_figures(f, r);
    else
        run_figures(f, first, &r->results[0]);

    if (!r->compare) animation_write(f, &r->designs[0], &r->results[0], r->plot);
    fputs("<h2 id=\"time-histories\">Time histories</h2>\n<figure>\n", f);
    svg_write(f, r->plot, 0);
    fputs("<figcaption>", f);
    escape_xml(f, r->compare ? "The last cycle of each design, time from its start (the paper's Figure 7 panels)."
                             : "Every cycle of the run on one time axis (the paper's Figure 7 panels).");
    fputs("</figcaption>\n</figure>\n", f);
    cam_section(f, r);

    fputs("<h2 id=\"parameters\">Parameters</h2>\n", f);
    fputs("<p>Values in engineering units with the SI value beside (the unit the library, config files and --set "
          "take without a unit); rows set by the configuration or the command line are highlighted.</p>\n", f);
    report_parameters(f, r);

    fputs("<footer>Made by dosesim with libdose ", f);
    escape_xml(f, dose_version_string());
    fputs(" (the library's version, from dose_version_string).</footer>\n</body>\n</html>\n", f);
}

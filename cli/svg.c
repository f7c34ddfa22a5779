/* The figure, drawn by hand so that dosesim needs nothing but libc. Layout: a title and a
 * legend, then one panel per quantity, all on the same time axis (ticks on every panel, labels
 * under the last), each with its own nicely rounded value axis and its unit in its title.
 *
 * A long run has far more samples than the panel has pixels; each trace is thinned per pixel
 * column to the first sample in it, the lowest and highest of their envelopes (series.h: what the
 * integrator gave between the samples, so a peak between two grid points is drawn, and none
 * that is not there) and the last (the "M4" rule), which keeps every peak and jump visible while
 * the file stays small whatever the run's length. */
#include "svg.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "dose.h"
#include "drive.h"
#include "escape.h"
#include "ticks.h"
#include "units.h"

#define FONT "DejaVu Sans, Helvetica, Arial, sans-serif"

enum {
    WIDTH = 960,
    MARGIN_LEFT = 70,
    MARGIN_RIGHT = 24,
    HEADER = 78,        /* title and legend */
    PANEL_TITLE = 20,   /* the panel's title above its plot area */
    PANEL_HEIGHT = 118, /* plot area */
    PANEL_GAP = 16,
    FOOTER = 50,        /* time tick labels and axis label */
    CYCLE_ROW = 16,     /* the row of cycle labels above the first panel, when there are cycles */
    CYCLE_LABEL_GAP = 4, /* px between two cycle labels */
    Y_TICKS = 5,
    X_TICKS = 10
};

typedef struct panel {
    const char *id;          /* element id, for scripts and tests */
    const char *title;       /* UTF-8 */
    const char *unit;
    size_t channel;          /* offsetof(series_point_t, member) */
    size_t channel2;         /* a second curve (dashed in comparisons), or 0 */
    double scale;            /* SI -> unit */
    int hydraulic_only;
} panel_t;

#define CH(member) offsetof(series_point_t, member)

/* The panels of the paper's Figure 7, in its order. */
static const panel_t panels[] = {
    {"omega", "Shaft speed \xcf\x89", "rad/s", CH(omega), 0, 1.0, 0},
    {"x", "Plunger displacement x", "mm", CH(x), 0, 1e3, 0},
    {"v", "Plunger speed v", "mm/s", CH(v), 0, 1e3, 0},
    {"p_pow", "Power-cylinder pressure p_pow", "MPa", CH(p_pow), 0, 1e-6, 1},
    {"p_disp", "Dispenser pressure p_disp", "MPa", CH(p_disp), 0, 1e-6, 0},
    {"flows", "Flows: delivery line Q\xe2\x82\x81, supply line Q\xe2\x82\x82", "mL/s", CH(q_delivery),
     CH(q_supply), 1e6, 0},
    {"motor_torque", "Motor torque M", "N\xc2\xb7m", CH(motor_torque), 0, 1.0, 0},
};
enum { NPANELS = sizeof panels / sizeof panels[0] };

/* Okabe & Ito's colour-blind-safe palette: a comparison's designs. */
static const char *const palette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};
enum { NCOLORS = sizeof palette / sizeof palette[0] };
#define RUN_COLOR "#0b5394"
#define SECOND_COLOR "#D55E00"
#define MOTOR_ON_FILL "#fdf3d6"

static double channel(const series_point_t *p, size_t offset)
{
    double v;
    memcpy(&v, (const char *)p + offset, sizeof v);
    return v;
}

#define MOTOR_SPEED_TITLE "Motor speed i\xc2\xb7\xcf\x89"

static int is_comparison(const plot_t *p) { return p->ntraces > 1; }

/* The factor a trace's channel is plotted with: the unit's scale, times i for the speed of a
 * comparison. */
static double trace_scale(const panel_t *panel, const plot_t *p, const plot_trace_t *t)
{
    int motor_speed = is_comparison(p) && panel->channel == CH(omega) && t->gear_ratio > 0.0;
    return panel->scale * (motor_speed ? t->gear_ratio : 1.0);
}

static int panel_shows(const panel_t *panel, const plot_trace_t *t)
{
    return !panel->hydraulic_only || (drive_reports(t->drive) & DOSE_REPORTS_POWER_CHAMBER) != 0;
}

typedef struct frame {
    double left, top, width, height; /* plot area, px */
    axis_t x, y;
} frame_t;

static double px_x(const frame_t *fr, double t) { return fr->left + (t - fr->x.lo) / (fr->x.hi - fr->x.lo) * fr->width; }
static double px_y(const frame_t *fr, double v) { return fr->top + (fr->y.hi - v) / (fr->y.hi - fr->y.lo) * fr->height; }

/* ---- traces ---------------------------------------------------------------------------------- */

/* The samples of one pixel column: the first, lowest, highest and last of them. */
typedef struct column {
    int active;
    long x;
    size_t first, last, lo, hi;
} column_t;

typedef struct path_writer {
    FILE *f;
    const frame_t *fr;
    const plot_trace_t *t;
    size_t offset;
    double scale;
    int pen_down; /* 0: the next point starts a new subpath (after a gap) */
    int started;
} path_writer_t;

/* Which of a point's values a path goes through: the value, or the low or high of its envelope. */
typedef enum { AT_VALUE, AT_LOW, AT_HIGH } point_part_t;

static double part_of(const series_point_t *pt, size_t offset, point_part_t part)
{
    return part == AT_LOW ? series_low(pt, offset) : part == AT_HIGH ? series_high(pt, offset) : channel(pt, offset);
}

static void path_point(path_writer_t *w, size_t i, point_part_t part)
{
    const series_point_t *pt = &w->t->series->points[w->t->first + i];
    double x = px_x(w->fr, pt->t - w->t->t0), y = px_y(w->fr, part_of(pt, w->offset, part) * w->scale);
    fprintf(w->f, "%s%.1f %.1f", w->pen_down ? " L" : w->started ? " M" : "M", x, y);
    w->pen_down = w->started = 1;
}

/* Emit a column's points in time order: the first value, the lowest low and the highest high of
 * the envelopes (the one of the earlier point first), the last value; a point's value once. */
static void column_flush(path_writer_t *w, column_t *c)
{
    if (!c->active) return;
    const int low_first = c->lo <= c->hi;
    size_t idx[4] = {c->first, low_first ? c->lo : c->hi, low_first ? c->hi : c->lo, c->last};
    point_part_t part[4] = {AT_VALUE, low_first ? AT_LOW : AT_HIGH, low_first ? AT_HIGH : AT_LOW, AT_VALUE};
    for (int k = 0; k < 4; k++) {
        const series_point_t *pt = &w->t->series->points[w->t->first + idx[k]];
        /* an extreme that is the point's value itself, next to it in the path, is drawn once */
        if (k > 0 && idx[k] == idx[k - 1] && part_of(pt, w->offset, part[k]) == part_of(pt, w->offset, part[k - 1]))
            continue;
        path_point(w, idx[k], part[k]);
    }
    c->active = 0;
}

/* One curve, thinned to at most four points per pixel column. */
static void trace_path(FILE *f, const frame_t *fr, const plot_trace_t *t, size_t offset, double scale,
                       const char *stroke, const char *dash)
{
    path_writer_t w = {f, fr, t, offset, scale, 0, 0};
    fprintf(f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"1.6\" stroke-linejoin=\"round\"", stroke);
    if (dash != NULL) fprintf(f, " stroke-dasharray=\"%s\"", dash);
    fputs(" d=\"", f);
    const series_point_t *pts = t->series->points + t->first;
    column_t c = {0, 0, 0, 0, 0, 0};
    for (size_t i = 0; i < t->count; i++) {
        double v = channel(&pts[i], offset);
        if (!isfinite(v)) { /* a gap in the curve */
            column_flush(&w, &c);
            w.pen_down = 0;
            continue;
        }
        long x = (long)floor(px_x(fr, pts[i].t - t->t0));
        if (c.active && x == c.x) {
            c.last = i;
            if (series_low(&pts[i], offset) < series_low(&pts[c.lo], offset)) c.lo = i;
            if (series_high(&pts[i], offset) > series_high(&pts[c.hi], offset)) c.hi = i;
            continue;
        }
        column_flush(&w, &c);
        c = (column_t){1, x, i, i, i, i};
    }
    column_flush(&w, &c);
    fputs("\"/>\n", f);
}

/* The range of a panel's values in display units, over every trace it shows. */
static void panel_range(const panel_t *panel, const plot_t *p, double *min, double *max)
{
    *min = HUGE_VAL, *max = -HUGE_VAL;
    for (size_t k = 0; k < p->ntraces; k++) {
        const plot_trace_t *t = &p->traces[k];
        if (!panel_shows(panel, t)) continue;
        for (size_t i = 0; i < t->count; i++) {
            const series_point_t *pt = &t->series->points[t->first + i];
            size_t chans[2] = {panel->channel, panel->channel2};
            for (int c = 0; c < (panel->channel2 ? 2 : 1); c++) {
                const double scale = trace_scale(panel, p, t);
                double v = channel(pt, chans[c]) * scale;
                if (!isfinite(v)) continue;
                /* the envelope's extremes (scale > 0) */
                double low = series_low(pt, chans[c]) * scale, high = series_high(pt, chans[c]) * scale;
                if (!(low <= v)) low = v;
                if (!(high >= v)) high = v;
                if (low < *min) *min = low;
                if (high > *max) *max = high;
            }
        }
    }
    if (*min > *max) *min = 0.0, *max = 1.0; /* no data: an empty, labelled panel */
}

static void time_range(const plot_t *p, double *lo, double *hi)
{
    *lo = HUGE_VAL, *hi = -HUGE_VAL;
    for (size_t k = 0; k < p->ntraces; k++) {
        const plot_trace_t *t = &p->traces[k];
        if (t->count == 0) continue;
        double a = t->series->points[t->first].t - t->t0, b = t->series->points[t->first + t->count - 1].t - t->t0;
        if (a < *lo) *lo = a;
        if (b > *hi) *hi = b;
    }
    if (!(*lo < *hi)) *lo = 0.0, *hi = 1.0;
}

/* ---- decorations ----------------------------------------------------------------------------- */

static void text(FILE *f, double x, double y, const char *anchor, const char *style, const char *s)
{
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\"%s%s%s %s>", x, y, anchor ? " text-anchor=\"" : "", anchor ? anchor : "",
            anchor ? "\"" : "", style);
    escape_xml(f, s);
    fputs("</text>\n", f);
}

/* Light bands where the motor runs (u > 0): a hydraulic cycle's delivery stroke. */
static void motor_on_bands(FILE *f, const frame_t *fr, const plot_trace_t *t)
{
    const series_point_t *pts = t->series->points + t->first;
    double start = 0.0;
    int on = 0;
    for (size_t i = 0; i <= t->count; i++) {
        int now = i < t->count && pts[i].u > 0.5;
        if (now && !on) start = pts[i].t;
        if (!now && on) {
            double end = i < t->count ? pts[i].t : pts[i - 1].t;
            double x0 = px_x(fr, start - t->t0), x1 = px_x(fr, end - t->t0);
            fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"" MOTOR_ON_FILL "\"/>\n", x0,
                    fr->top, x1 - x0, fr->height);
        }
        on = now;
    }
}

static int motor_switches(const plot_t *p)
{
    if (p->ntraces != 1) return 0;
    const plot_trace_t *t = &p->traces[0];
    for (size_t i = 1; i < t->count; i++)
        if ((t->series->points[t->first + i].u > 0.5) != (t->series->points[t->first].u > 0.5)) return 1;
    return 0;
}

static void grid_and_axes(FILE *f, const frame_t *fr, int last_panel, const char *time_label)
{
    char label[48];
    /* horizontal grid and value labels */
    for (double v = axis_first_tick(&fr->y); v <= fr->y.hi + 1e-9 * fr->y.step; v += fr->y.step) {
        double y = px_y(fr, v);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#e3e3e3\" stroke-width=\"1\"/>\n",
                fr->left, y, fr->left + fr->width, y);
        axis_format(&fr->y, v, label, sizeof label);
        text(f, fr->left - 7, y + 4, "end", "font-size=\"11\" fill=\"#444\"", label);
    }
    /* zero, where the values change sign, a little darker than the grid */
    if (fr->y.lo < 0.0 && fr->y.hi > 0.0)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#b5b5b5\" stroke-width=\"1\"/>\n",
                fr->left, px_y(fr, 0.0), fr->left + fr->width, px_y(fr, 0.0));
    /* vertical grid, time ticks; their labels under the last panel only */
    for (double t = axis_first_tick(&fr->x); t <= fr->x.hi + 1e-9 * fr->x.step; t += fr->x.step) {
        double x = px_x(fr, t);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#eeeeee\" stroke-width=\"1\"/>\n", x,
                fr->top, x, fr->top + fr->height);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#666\" stroke-width=\"1\"/>\n", x,
                fr->top + fr->height, x, fr->top + fr->height + 4);
        if (last_panel) {
            axis_format(&fr->x, t, label, sizeof label);
            text(f, x, fr->top + fr->height + 17, "middle", "font-size=\"11\" fill=\"#444\"", label);
        }
    }
    /* the frame */
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#888\" "
               "stroke-width=\"1\"/>\n", fr->left, fr->top, fr->width, fr->height);
    if (last_panel)
        text(f, fr->left + fr->width / 2, fr->top + fr->height + 38, "middle", "font-size=\"12.5\" fill=\"#222\"",
             time_label);
}

/* Dashed lines where cycles start (the first, at the axis' left edge, needs none). Lines closer
 * than MARKER_GAP pixels to the one before are left out: a run of thousands of cycles would
 * otherwise fill the panel with them (and the file with their elements). */
#define MARKER_GAP 3.0
static void cycle_markers(FILE *f, const frame_t *fr, const plot_t *p)
{
    double last_x = -HUGE_VAL;
    for (size_t k = 0; k < p->ncycle_starts; k++) {
        double t = p->cycle_starts[k];
        if (t <= fr->x.lo || t >= fr->x.hi) continue;
        double x = px_x(fr, t);
        if (x < last_x + MARKER_GAP) continue;
        last_x = x;
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#777\" stroke-width=\"1\" "
                   "stroke-dasharray=\"4 3\"/>\n", x, fr->top, x, fr->top + fr->height);
    }
}

/* Width of a cycle label in px: DejaVu Sans at CYCLE_FONT px, about 0.64 em per digit or
 * letter of "cycle " (tests/cli/test_svg.py checks the labels apart with the same estimate). */
#define CYCLE_FONT 10.5
static double label_width(const char *s) { return 0.64 * CYCLE_FONT * (double)strlen(s); }

/* The px span [*a, *b] of cycle k on the time axis: from its start to the next one's (the
 * axis' end for the last). */
static void cycle_span(const frame_t *fr, const plot_t *p, size_t k, double *a, double *b)
{
    double t0 = fmax(p->cycle_starts[k], fr->x.lo);
    double t1 = k + 1 < p->ncycle_starts ? fmin(p->cycle_starts[k + 1], fr->x.hi) : fr->x.hi;
    *a = px_x(fr, t0), *b = px_x(fr, t1);
}

/* Whether labels of the given form, one every `every` cycles from the first, fit their spans
 * with a gap: each label is centred on its cycle and must stay clear of the next one drawn. */
static int labels_fit(const frame_t *fr, const plot_t *p, size_t every, int words)
{
    char label[32];
    double prev_end = -HUGE_VAL;
    for (size_t k = 0; k < p->ncycle_starts; k += every) {
        double a, b;
        cycle_span(fr, p, k, &a, &b);
        snprintf(label, sizeof label, words ? "cycle %zu" : "%zu", k + 1);
        double w = label_width(label), mid = (a + b) / 2;
        if (mid - w / 2 < prev_end + CYCLE_LABEL_GAP) return 0;
        prev_end = mid + w / 2;
    }
    return 1;
}

/* The cycles' labels, in a row of their own above the first panel, each centred on its cycle:
 * "cycle 1", "cycle 2", ... when they all fit; else "cycle" at the row's left and the numbers;
 * else the numbers of every 2nd, 5th, 10th, 20th, 50th, ... cycle from the first (1, 3, 5, ... or
 * 1, 6, 11, ...), the smallest step at which they stay apart. */
static void cycle_labels(FILE *f, const frame_t *fr, const plot_t *p, double y)
{
    if (p->ncycle_starts < 2) return;
    int words = labels_fit(fr, p, 1, 1);
    size_t every = 1;
    for (size_t base = 1; !words && !labels_fit(fr, p, every, 0); ) {
        if (every == base) every = 2 * base;
        else if (every == 2 * base) every = 5 * base;
        else base *= 10, every = base;
    }
    char label[32];
    fprintf(f, "<g class=\"cycle-labels\" data-every=\"%zu\" font-size=\"%.1f\" fill=\"#555\">\n", every, CYCLE_FONT);
    if (!words) text(f, fr->left - 7, y, "end", "font-style=\"italic\"", "cycle");
    for (size_t k = 0; k < p->ncycle_starts; k += every) {
        double a, b;
        cycle_span(fr, p, k, &a, &b);
        snprintf(label, sizeof label, words ? "cycle %zu" : "%zu", k + 1);
        text(f, (a + b) / 2, y, "middle", "class=\"cycle\"", label);
    }
    fputs("</g>\n", f);
}

typedef struct legend_entry {
    const char *label;
    const char *color; /* NULL: the motor-on swatch */
    const char *dash;  /* NULL: solid */
} legend_entry_t;

/* The legend: the designs and the two flows' line styles in a comparison; in a run the two
 * flows (the only panel with two curves), the motor-on band and the cycle markers. */
static void legend(FILE *f, const plot_t *p, int bands, double y)
{
    legend_entry_t entries[NCOLORS + 4];
    size_t n = 0;
    if (p->ntraces > 1) {
        for (size_t k = 0; k < p->ntraces && n < NCOLORS; k++)
            entries[n++] = (legend_entry_t){p->traces[k].label, palette[k % NCOLORS], NULL};
        entries[n++] = (legend_entry_t){"Q\xe2\x82\x81 delivery (solid)", "#555", NULL};
        entries[n++] = (legend_entry_t){"Q\xe2\x82\x82 supply (dashed)", "#555", "5 3"};
    } else {
        entries[n++] = (legend_entry_t){"Q\xe2\x82\x81 delivery line, to the consumer", RUN_COLOR, NULL};
        entries[n++] = (legend_entry_t){"Q\xe2\x82\x82 supply line, from the tank", SECOND_COLOR, "5 3"};
        if (bands) entries[n++] = (legend_entry_t){"motor on (u = 1)", NULL, NULL};
        if (p->ncycle_starts > 1) entries[n++] = (legend_entry_t){"start of a cycle", "#777", "4 3"};
    }
    double x = MARGIN_LEFT;
    for (size_t k = 0; k < n; k++) {
        const legend_entry_t *e = &entries[k];
        if (e->color == NULL)
            fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"22\" height=\"12\" fill=\"" MOTOR_ON_FILL
                       "\" stroke=\"#e4cf8f\" stroke-width=\"1\"/>\n", x, y - 9);
        else
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"2\"%s%s%s/>\n",
                    x, y - 3, x + 22, y - 3, e->color, e->dash ? " stroke-dasharray=\"" : "", e->dash ? e->dash : "",
                    e->dash ? "\"" : "");
        text(f, x + 28, y + 1, NULL, "font-size=\"12\" fill=\"#222\"", e->label);
        /* DejaVu Sans at 12 px: about 6.6 px per character */
        x += 28 + 6.6 * (double)units_display_width(e->label) + 24;
    }
}

/* The title and legend, and the row of cycle labels when there is more than one cycle. */
static int header_height(const plot_t *p) { return HEADER + (p->ncycle_starts > 1 ? CYCLE_ROW : 0); }

void svg_write(FILE *f, const plot_t *p, int standalone)
{
    int shown[NPANELS], npanels = 0;
    for (int k = 0; k < NPANELS; k++) {
        shown[k] = 0;
        for (size_t t = 0; t < p->ntraces; t++) shown[k] |= panel_shows(&panels[k], &p->traces[t]);
        npanels += shown[k];
    }
    int height = header_height(p) + npanels * (PANEL_TITLE + PANEL_HEIGHT + PANEL_GAP) - PANEL_GAP + FOOTER;
    if (standalone)
        fputs("<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n", f);
    fprintf(f, "<svg%s version=\"1.1\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" font-family=\"" FONT "\">\n",
            standalone ? " xmlns=\"http://www.w3.org/2000/svg\"" : "", WIDTH, height, WIDTH, height);
    fputs("<title>", f);
    escape_xml(f, p->title);
    fputs("</title>\n", f);
    fputs("<desc>Time histories of the dosing system, drawn by dosesim (libdose ", f);
    escape_xml(f, dose_version_string());
    fputs(").</desc>\n", f);
    fprintf(f, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n", WIDTH, height);
    text(f, MARGIN_LEFT, 28, NULL, "font-size=\"17\" font-weight=\"bold\" fill=\"#111\"", p->title);
    int bands = motor_switches(p);
    fputs("<g class=\"legend\">\n", f);
    legend(f, p, bands, 56);
    fputs("</g>\n", f);

    double tlo, thi;
    time_range(p, &tlo, &thi);
    axis_t x_axis;
    axis_nice(tlo, thi, X_TICKS, 0, &x_axis);
    double top = header_height(p);
    int index = 0;
    for (int k = 0; k < NPANELS; k++) {
        if (!shown[k]) continue;
        const panel_t *panel = &panels[k];
        frame_t fr = {MARGIN_LEFT, top + PANEL_TITLE, WIDTH - MARGIN_LEFT - MARGIN_RIGHT, PANEL_HEIGHT, x_axis, {0, 0, 0, 0}};
        double vmin, vmax;
        panel_range(panel, p, &vmin, &vmax);
        axis_for_data(vmin, vmax, Y_TICKS, &fr.y);
        int last = index == npanels - 1;

        fprintf(f, "<g class=\"panel\" id=\"panel-%s\">\n", panel->id);
        const char *title = is_comparison(p) && panel->channel == CH(omega) ? MOTOR_SPEED_TITLE : panel->title;
        fprintf(f, "<text x=\"%d\" y=\"%.1f\" font-size=\"12.5\" fill=\"#111\"><tspan font-weight=\"bold\">%c</tspan>"
                   "<tspan dx=\"8\">", MARGIN_LEFT, top + 14, 'a' + index);
        escape_xml(f, title);
        fputs("</tspan><tspan fill=\"#555\">, ", f);
        escape_xml(f, panel->unit);
        fputs("</tspan></text>\n", f);
        if (bands) motor_on_bands(f, &fr, &p->traces[0]);
        grid_and_axes(f, &fr, last, p->time_label);
        /* DejaVu Sans at 12.5 px: about 6.9 px per character */
        cycle_markers(f, &fr, p);
        if (index == 0) cycle_labels(f, &fr, p, top - 4);
        for (size_t t = 0; t < p->ntraces; t++) {
            const plot_trace_t *tr = &p->traces[t];
            if (!panel_shows(panel, tr) || tr->count == 0) continue;
            const char *color = p->ntraces > 1 ? palette[t % NCOLORS] : RUN_COLOR;
            double scale = trace_scale(panel, p, tr);
            trace_path(f, &fr, tr, panel->channel, scale, color, NULL);
            if (panel->channel2)
                trace_path(f, &fr, tr, panel->channel2, scale, is_comparison(p) ? color : SECOND_COLOR, "5 3");
        }
        fputs("</g>\n", f);
        top += PANEL_TITLE + PANEL_HEIGHT + PANEL_GAP;
        index++;
    }
    fputs("</svg>\n", f);
}

void svg_time_geometry(const plot_t *p, svg_time_geometry_t *g)
{
    int npanels = 0;
    for (int k = 0; k < NPANELS; k++) {
        int shown = 0;
        for (size_t t = 0; t < p->ntraces; t++) shown |= panel_shows(&panels[k], &p->traces[t]);
        npanels += shown;
    }
    time_range(p, &g->t_lo, &g->t_hi);
    g->x_lo = MARGIN_LEFT;
    g->x_hi = WIDTH - MARGIN_RIGHT;
    g->y_top = header_height(p) + PANEL_TITLE;
    g->y_bottom = header_height(p) + npanels * (PANEL_TITLE + PANEL_HEIGHT + PANEL_GAP) - PANEL_GAP;
}

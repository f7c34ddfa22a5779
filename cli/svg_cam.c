/* The follower force is recovered from the cam moment the library reports, M = F·s′
 * (docs/model.md, "Cam drive"), with s′ = v/ω; where the cam is nearly flat (|s′| under
 * FLAT_SLOPE of its largest: the dwells and the ends of the rise and return) F cannot be read from
 * M and is not drawn, rather than drawn as a 0/0 spike. */
#include "svg_cam.h"

#include <math.h>
#include <string.h>

#include "escape.h"
#include "ticks.h"

#define PI 3.14159265358979323846
#define FONT "DejaVu Sans, Helvetica, Arial, sans-serif"
#define FLAT_SLOPE 0.05
#define ALPHA_LIMIT_DEG 30.0 /* the usual limit for a translating follower: cli/warnings.c warns above it */

enum { WIDTH = 960, LEFT = 70, RIGHT = 24, HEADER = 34, TITLE = 20, HEIGHT = 110, GAP = 16, FOOTER = 46 };

typedef enum { LIFT, ALPHA, FORCE, NPANELS } panel_kind_t;

static const struct {
    const char *id, *title, *unit;
} panels[NPANELS] = {
    {"cam-lift", "Lift s (plunger displacement x)", "mm"},
    {"cam-alpha", "Pressure angle \xce\xb1", "\xc2\xb0"},
    {"cam-force", "Follower force F = M / s\xe2\x80\xb2", "N"},
};

/* The cam angle of a point in degrees, 0 <= angle < 360. */
static double angle_deg(const series_point_t *p)
{
    double a = fmod(p->phi, 2.0 * PI);
    if (a < 0.0) a += 2.0 * PI;
    return a * 180.0 / PI;
}

static double slope(const series_point_t *p) { return p->omega != 0.0 ? p->v / p->omega : (double)NAN; }

/* The value a panel plots at a point, NaN where it has none. */
static double value(panel_kind_t k, const series_point_t *p, double flat)
{
    switch (k) {
    case LIFT: return p->x * 1e3;
    case ALPHA: return p->pressure_angle * 180.0 / PI;
    case FORCE: {
        double s1 = slope(p);
        return isfinite(s1) && fabs(s1) >= flat ? p->load_torque / s1 : (double)NAN;
    }
    default: return (double)NAN;
    }
}

typedef struct frame {
    double left, top, width, height;
    axis_t y;
} frame_t;

static double px_x(const frame_t *fr, double deg) { return fr->left + deg / 360.0 * fr->width; }
static double px_y(const frame_t *fr, double v) { return fr->top + (fr->y.hi - v) / (fr->y.hi - fr->y.lo) * fr->height; }

static void label(FILE *f, double x, double y, const char *anchor, const char *text)
{
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\" font-size=\"11\" fill=\"#444\">", x, y, anchor);
    escape_xml(f, text);
    fputs("</text>\n", f);
}

static void axes(FILE *f, const frame_t *fr, int last)
{
    char text[32];
    for (double v = axis_first_tick(&fr->y); v <= fr->y.hi + 1e-9 * fr->y.step; v += fr->y.step) {
        double y = px_y(fr, v);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#e3e3e3\"/>\n", fr->left, y,
                fr->left + fr->width, y);
        axis_format(&fr->y, v, text, sizeof text);
        label(f, fr->left - 7, y + 4, "end", text);
    }
    for (int deg = 0; deg <= 360; deg += 45) {
        double x = px_x(fr, deg);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#eeeeee\"/>\n", x, fr->top, x,
                fr->top + fr->height);
        if (last) {
            snprintf(text, sizeof text, "%d", deg);
            label(f, x, fr->top + fr->height + 17, "middle", text);
        }
    }
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#888\"/>\n",
            fr->left, fr->top, fr->width, fr->height);
}

/* Dashed lines at ±30° where the pressure angle's axis reaches them. */
static void alpha_limits(FILE *f, const frame_t *fr)
{
    for (int sign = -1; sign <= 1; sign += 2) {
        double v = sign * ALPHA_LIMIT_DEG;
        if (v < fr->y.lo || v > fr->y.hi) continue;
        fprintf(f, "<line class=\"limit\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#D55E00\" "
                   "stroke-dasharray=\"5 3\"/>\n", fr->left, px_y(fr, v), fr->left + fr->width, px_y(fr, v));
    }
}

/* The curve, lifted where it has no value or where the angle wraps past 360°. */
static void curve(FILE *f, const frame_t *fr, panel_kind_t k, const series_point_t *pts, size_t n, double flat)
{
    fputs("<path fill=\"none\" stroke=\"#0b5394\" stroke-width=\"1.6\" stroke-linejoin=\"round\" d=\"", f);
    int pen = 0;
    double previous = -1.0;
    for (size_t i = 0; i < n; i++) {
        double a = angle_deg(&pts[i]), v = value(k, &pts[i], flat);
        if (!isfinite(v) || a < previous - 180.0) pen = 0;
        previous = a;
        if (!isfinite(v)) continue;
        fprintf(f, "%s%.1f %.1f", pen ? " L" : (i ? " M" : "M"), px_x(fr, a), px_y(fr, v));
        pen = 1;
    }
    fputs("\"/>\n", f);
}

void svg_cam_write(FILE *f, const series_t *s, size_t first, size_t count, const char *title)
{
    const series_point_t *pts = s->points + first;
    double flat = 0.0;
    for (size_t i = 0; i < count; i++)
        if (isfinite(slope(&pts[i]))) flat = fmax(flat, FLAT_SLOPE * fabs(slope(&pts[i])));
    int height = HEADER + NPANELS * (TITLE + HEIGHT + GAP) - GAP + FOOTER;
    fprintf(f, "<svg version=\"1.1\" id=\"cam-figure\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
               "font-family=\"" FONT "\">\n", WIDTH, height, WIDTH, height);
    fprintf(f, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n", WIDTH, height);
    fprintf(f, "<text x=\"%d\" y=\"24\" font-size=\"15\" font-weight=\"bold\" fill=\"#111\">", LEFT);
    escape_xml(f, title);
    fputs("</text>\n", f);
    double top = HEADER;
    for (int k = 0; k < NPANELS; k++) {
        frame_t fr = {LEFT, top + TITLE, WIDTH - LEFT - RIGHT, HEIGHT, {0, 0, 0, 0}};
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t i = 0; i < count; i++) {
            double v = value((panel_kind_t)k, &pts[i], flat);
            if (isfinite(v)) lo = fmin(lo, v), hi = fmax(hi, v);
        }
        axis_for_data(lo, hi, 5, &fr.y);
        fprintf(f, "<g class=\"panel\" id=\"panel-%s\">\n", panels[k].id);
        fprintf(f, "<text x=\"%d\" y=\"%.1f\" font-size=\"12.5\" fill=\"#111\"><tspan font-weight=\"bold\">%c</tspan>"
                   "<tspan dx=\"8\">", LEFT, top + 14, 'a' + k);
        escape_xml(f, panels[k].title);
        fputs("</tspan><tspan fill=\"#555\">, ", f);
        escape_xml(f, panels[k].unit);
        fputs("</tspan></text>\n", f);
        axes(f, &fr, k == NPANELS - 1);
        if (k == ALPHA) alpha_limits(f, &fr);
        curve(f, &fr, (panel_kind_t)k, pts, count, flat);
        fputs("</g>\n", f);
        top += TITLE + HEIGHT + GAP;
    }
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" font-size=\"12.5\" fill=\"#222\">cam angle "
               "\xcf\x86, \xc2\xb0 (the rise starts at 0\xc2\xb0)</text>\n", LEFT + (WIDTH - LEFT - RIGHT) / 2.0, top - GAP + 38);
    fputs("</svg>\n", f);
}

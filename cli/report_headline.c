/* The headline's figures are those of the last complete cycle (cli/headline.h); the box says
 * which, and over how many cycles the spread was taken, so nobody reads a start-up cycle as the
 * design's dose. */
#include "report_headline.h"

#include <math.h>
#include <string.h>

#include "escape.h"
#include "headline.h"

void report_number(double v, char *out, size_t size)
{
    if (!isfinite(v)) {
        snprintf(out, size, "\xe2\x80\x94");
        return;
    }
    int decimals = v == 0.0 ? 0 : 3 - (int)floor(log10(fabs(v)));
    if (decimals < 0) decimals = 0;
    snprintf(out, size, "%.*f", decimals, v);
}

/* One tile: a name, the value with its unit large, and a line of detail under it. */
static void tile(FILE *f, const char *name, double value, const char *unit, const char *detail)
{
    char number[48];
    report_number(value, number, sizeof number);
    fputs("<div class=\"tile\"><div class=\"name\">", f);
    escape_xml(f, name);
    fputs("</div><div class=\"value\">", f);
    escape_xml(f, number);
    if (isfinite(value) && unit[0] != '\0') fprintf(f, " <span class=\"unit\">%s</span>", unit);
    fputs("</div><div class=\"detail\">", f);
    escape_xml(f, detail);
    fputs("</div></div>\n", f);
}

static void flow_detail(double mean, double pulsation, char *out, size_t size)
{
    char m[48], p[48];
    report_number(mean * 1e6, m, sizeof m);
    report_number(pulsation * 100.0, p, sizeof p);
    snprintf(out, size, "mean %s mL/s \xc2\xb7 pulsation %s %%", m, p);
}

void report_headline(FILE *f, const run_result_t *r, const char *label)
{
    headline_t h;
    headline_compute(r, &h);
    fputs("<section class=\"headline\">\n", f);
    if (label != NULL) {
        fputs("<h3>", f);
        escape_xml(f, label);
        fputs("</h3>\n", f);
    }
    if (!h.valid) {
        fputs("<p>No cycle completed: there is no dose to report (see the warnings and the figures).</p>\n"
              "</section>\n", f);
        return;
    }
    char detail[160], a[48], b[48];
    snprintf(detail, sizeof detail, "delivered in cycle %zu of %zu", h.cycle, r->ncycles);
    tile(f, "Dose", h.dose * 1e6, "mL", detail);
    report_number(h.flow * 3.6e6, a, sizeof a);
    snprintf(detail, sizeof detail, "%s L/h", a);
    tile(f, "Flow", h.flow * 6e7, "mL/min", detail);
    report_number(h.cycle_time * 1e3, a, sizeof a);
    snprintf(detail, sizeof detail, "cycle time %s ms", a);
    tile(f, "Stroke rate", h.stroke_rate * 60.0, "strokes/min", detail);
    if (h.ncomplete < 2)
        snprintf(detail, sizeof detail, "needs two complete cycles or more; %zu ran", h.ncomplete);
    else
        snprintf(detail, sizeof detail, "(max \xe2\x88\x92 min)/mean of the dose over %zu cycles", h.ncomplete);
    tile(f, "Dose spread", h.dose_spread * 100.0, "%", detail);
    flow_detail(h.q_delivery_mean, h.q_delivery_pulsation, detail, sizeof detail);
    tile(f, "Delivery flow Q\xe2\x82\x81, peak", h.q_delivery_peak * 1e6, "mL/s", detail);
    flow_detail(h.q_supply_mean, h.q_supply_pulsation, detail, sizeof detail);
    tile(f, "Supply flow Q\xe2\x82\x82, peak", h.q_supply_peak * 1e6, "mL/s", detail);
    report_number(h.energy_per_dose / (h.dose * 1e6), b, sizeof b);
    snprintf(detail, sizeof detail, "%s J per mL delivered", b);
    tile(f, "Motor energy per dose", h.energy_per_dose, "J", detail);
    tile(f, "Mean motor power", h.mean_power, "W", "motor energy over the cycle time");
    fputs("</section>\n", f);
}

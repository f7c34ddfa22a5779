/* Heckbert's "nice numbers for graph labels" (Graphics Gems, 1990). */
#include "ticks.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double nice_number(double x, int round_it)
{
    double exponent = floor(log10(x));
    double fraction = x / pow(10.0, exponent);
    double nice;
    if (round_it)
        nice = fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0;
    else
        nice = fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0;
    return nice * pow(10.0, exponent);
}

void axis_nice(double min, double max, int target, int widen, axis_t *a)
{
    if (!isfinite(min) || !isfinite(max) || min > max) min = 0.0, max = 1.0;
    double magnitude = fmax(fabs(min), fabs(max));
    if (max - min <= 1e-9 * magnitude || max - min < 1e-300) {
        double half = magnitude > 0.0 ? 0.1 * magnitude : 1.0;
        min -= half, max += half;
    }
    if (target < 2) target = 2;
    double range = nice_number(max - min, 0);
    double step = nice_number(range / (target - 1), 1);
    a->step = step;
    a->lo = widen ? floor(min / step) * step : min;
    a->hi = widen ? ceil(max / step) * step : max;
    int decimals = (int)-floor(log10(step) + 1e-9);
    a->decimals = decimals > 0 ? decimals : 0;
}

/* The ticks of a's step within [lo, hi]. */
static double ticks_inside(const axis_t *a)
{
    return floor(a->hi / a->step + 1e-9) - ceil(a->lo / a->step - 1e-9) + 1.0;
}

/* The nice number below a nice step: 5 -> 2 -> 1 -> 0.5 (times a power of ten). */
static double smaller_nice(double step)
{
    double exponent = floor(log10(step) + 1e-9);
    double fraction = step / pow(10.0, exponent);
    return (fraction > 4.0 ? 2.0 : fraction > 1.5 ? 1.0 : 0.5) * pow(10.0, exponent);
}

void axis_for_data(double min, double max, int target, axis_t *a)
{
    if (!isfinite(min) || !isfinite(max) || min > max) min = 0.0, max = 1.0;
    double margin = AXIS_MARGIN * (max - min);
    double lo = min - margin, hi = max + margin;
    double zero = 1e-9 * (max - min); /* round-off: x = -5e-17 m at the bottom of a 20 mm stroke */
    if (min >= -zero && lo < 0.0) lo = fmin(min, 0.0);
    if (max <= zero && hi > 0.0) hi = fmax(max, 0.0);
    axis_nice(lo, hi, target, 0, a); /* opens a range of zero width, sets the decimals */
    if (a->hi > a->lo && target >= 2) {
        /* the step from the range itself: about target ticks in it, not in a rounded-out one;
         * one rounded up can leave only two (50 over -87 .. 45), then the next smaller nice step */
        a->step = nice_number((a->hi - a->lo) / (target - 1), 1);
        while (ticks_inside(a) < 3 && target >= 3) a->step = smaller_nice(a->step);
        int decimals = (int)-floor(log10(a->step) + 1e-9);
        a->decimals = decimals > 0 ? decimals : 0;
    }
}

double axis_first_tick(const axis_t *a)
{
    double first = ceil(a->lo / a->step - 1e-9) * a->step;
    return first;
}

void axis_format(const axis_t *a, double value, char *out, size_t size)
{
    if (fabs(value) < 1e-9 * a->step) value = 0.0; /* 3e-17 from accumulated steps is 0 */
    snprintf(out, size, "%.*f", a->decimals, value);
    if (out[0] == '-' && strspn(out + 1, "0.") == strlen(out + 1)) memmove(out, out + 1, strlen(out));
}

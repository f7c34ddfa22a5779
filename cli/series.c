/* Growth doubles the capacity, so appending stays amortized O(1) for long runs; the size
 * computation is checked, so an absurd run fails with a clear message instead of wrapping.
 *
 * A series with a limit is thinned as it grows: when it holds `limit` points, its time span is
 * cut into SLICES equal slices and each slice keeps only its first and last point and, for every
 * plotted quantity, the points of its lowest and highest envelope and its first non-finite one
 * (a gap in the curve); a point dropped widens the envelope of the next one kept, so the
 * envelope still holds everything the integrator gave. That is the figure's own per-pixel-column
 * rule (svg.c) at a finer grain than the figure's pixels, so the figure drawn from the thinned
 * series shows every peak, jump and gap, while the memory stays bounded whatever the run's
 * length. */
#include "series.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The quantities the figure plots (svg.c's panels) and u, whose switching draws the motor bands:
 * the quantities with an envelope, band k the k-th of them. */
static const size_t plotted[] = {
    offsetof(series_point_t, omega),    offsetof(series_point_t, x),
    offsetof(series_point_t, v),        offsetof(series_point_t, p_pow),
    offsetof(series_point_t, p_disp),   offsetof(series_point_t, q_delivery),
    offsetof(series_point_t, q_supply), offsetof(series_point_t, motor_torque),
    offsetof(series_point_t, u),
};
enum {
    NPLOTTED = sizeof plotted / sizeof plotted[0],
    KEEP_PER_SLICE = 2 + 3 * NPLOTTED,
    /* after thinning at most SLICES * KEEP_PER_SLICE <= limit / 2 points remain */
    SLICE_DIVISOR = 2 * KEEP_PER_SLICE
};

/* one band per plotted quantity (a C99 compile-time check) */
typedef char series_bands_fit[(int)NPLOTTED == (int)SERIES_BANDS ? 1 : -1];

static double value_at(const series_point_t *p, size_t offset)
{
    double v;
    memcpy(&v, (const char *)p + offset, sizeof v);
    return v;
}

int series_band_of(size_t offset)
{
    for (int k = 0; k < NPLOTTED; k++)
        if (plotted[k] == offset) return k;
    return -1;
}

double series_low(const series_point_t *p, size_t offset)
{
    int k = series_band_of(offset);
    return k >= 0 ? p->lo[k] : value_at(p, offset);
}

double series_high(const series_point_t *p, size_t offset)
{
    int k = series_band_of(offset);
    return k >= 0 ? p->hi[k] : value_at(p, offset);
}

/* The sample's own quantities: the values, each band the value alone. */
static void point_values(const dose_sample_t *s, series_point_t *p)
{
    p->t = s->t, p->phi = s->phi, p->omega = s->omega, p->x = s->x, p->v = s->v;
    p->p_pow = s->p_pow, p->p_disp = s->p_disp;
    p->q_delivery = s->q_delivery, p->q_supply = s->q_supply;
    p->drive_torque = s->drive_torque, p->motor_torque = s->motor_torque;
    p->u = s->u;
    p->mode = s->mode;
    p->load_torque = s->load_torque, p->pressure_angle = s->pressure_angle;
}

void series_point_from_sample(const dose_sample_t *s, series_point_t *p)
{
    point_values(s, p);
    for (int k = 0; k < NPLOTTED; k++) p->lo[k] = p->hi[k] = value_at(p, plotted[k]);
}

void series_point_from_recorded(const dose_sample_t *s, const dose_sample_t *lo, const dose_sample_t *hi,
                                series_point_t *p)
{
    series_point_t low, high;
    point_values(lo, &low);
    point_values(hi, &high);
    point_values(s, p);
    for (int k = 0; k < NPLOTTED; k++) p->lo[k] = value_at(&low, plotted[k]), p->hi[k] = value_at(&high, plotted[k]);
}

/* The envelope of b widened by that of a (a point dropped before b). */
static void band_merge(series_point_t *b, const series_point_t *a)
{
    for (int k = 0; k < NPLOTTED; k++) {
        if (a->lo[k] < b->lo[k]) b->lo[k] = a->lo[k];
        if (a->hi[k] > b->hi[k]) b->hi[k] = a->hi[k];
    }
}

/* The points of [first, end) that one slice keeps, as indices in time order (no repeats). */
static size_t slice_keep(const series_point_t *pts, size_t first, size_t end, size_t keep[KEEP_PER_SLICE])
{
    size_t n = 0;
    keep[n++] = first;
    for (size_t c = 0; c < NPLOTTED; c++) {
        size_t lo = SIZE_MAX, hi = SIZE_MAX, gap = SIZE_MAX;
        for (size_t i = first; i < end; i++) {
            double v = value_at(&pts[i], plotted[c]);
            if (!isfinite(v)) {
                if (gap == SIZE_MAX) gap = i;
                continue;
            }
            if (lo == SIZE_MAX || pts[i].lo[c] < pts[lo].lo[c]) lo = i;
            if (hi == SIZE_MAX || pts[i].hi[c] > pts[hi].hi[c]) hi = i;
        }
        size_t found[3] = {lo, hi, gap};
        for (int k = 0; k < 3; k++) {
            if (found[k] == SIZE_MAX) continue;
            size_t j = 0;
            while (j < n && keep[j] != found[k]) j++;
            if (j == n) keep[n++] = found[k];
        }
    }
    size_t last = end - 1, j = 0;
    while (j < n && keep[j] != last) j++;
    if (j == n) keep[n++] = last;
    for (size_t a = 1; a < n; a++) /* insertion sort: a handful of indices */
        for (size_t b = a; b > 0 && keep[b - 1] > keep[b]; b--) {
            size_t swap = keep[b];
            keep[b] = keep[b - 1], keep[b - 1] = swap;
        }
    return n;
}

/* Thin in place; the kept points stay in time order. Returns 0, or -1 when the points span no
 * time to slice (cannot be thinned). */
static int series_thin(series_t *s)
{
    series_point_t *pts = s->points;
    double t0 = pts[0].t, span = pts[s->count - 1].t - t0;
    size_t slices = s->limit / SLICE_DIVISOR;
    if (!(span > 0.0) || !isfinite(span) || slices < 1) return -1;
    double width = span / (double)slices;
    size_t out = 0, first = 0;
    while (first < s->count) {
        double slice = floor((pts[first].t - t0) / width);
        size_t end = first + 1;
        while (end < s->count && floor((pts[end].t - t0) / width) <= slice) end++;
        size_t keep[KEEP_PER_SLICE];
        size_t n = slice_keep(pts, first, end, keep);
        size_t next = first; /* the points dropped before a kept one widen its envelope */
        for (size_t k = 0; k < n; k++) {
            series_point_t kept = pts[keep[k]];
            for (; next < keep[k]; next++) band_merge(&kept, &pts[next]);
            next = keep[k] + 1;
            pts[out++] = kept; /* out <= keep[k]: no overwrite of a point still to read */
        }
        first = end;
    }
    s->count = out;
    return 0;
}

int series_append(series_t *s, const series_point_t *p)
{
    if (s->limit > 0 && s->count >= s->limit && series_thin(s) != 0 && s->count >= 2 * s->limit) return -1;
    if (s->count == s->capacity) {
        size_t capacity = s->capacity ? 2 * s->capacity : 4096;
        if (s->limit > 0 && capacity > s->limit && s->capacity < s->limit) capacity = s->limit;
        if (capacity < s->capacity || capacity > SIZE_MAX / sizeof *s->points) return -1;
        series_point_t *points = realloc(s->points, capacity * sizeof *points);
        if (points == NULL) return -1;
        s->points = points, s->capacity = capacity;
    }
    s->points[s->count++] = *p;
    return 0;
}

void series_free(series_t *s)
{
    free(s->points);
    s->points = NULL;
    s->count = s->capacity = 0;
}

size_t series_point_size(void) { return sizeof(series_point_t); }

/* Elasticity: y is fitted as b0 + sum_j b_j z_j on the designs nearest the centre, with z_j the
 * parameter scaled to [-1, 1] over the study's range (h_j its half-width), so that the fit is
 * well conditioned whatever the units; then E_j = (b_j / h_j) * c_j / b0. For a grid, the centre
 * point and its two neighbours on each axis make the fit a central difference. Spearman's rho:
 * Pearson's correlation of the ranks, ties given their mean rank. */
#include "study_stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "figures.h"

static double value_of(const study_table_t *s, size_t row, int k)
{
    return k < 0 ? s->rows[row].criterion : s->rows[row].values[k];
}

int study_figure_varies(const study_table_t *s, int k)
{
    if (k >= 0) {
        const char *name = s->names->names[k];
        size_t n;
        const figure_t *list = figures_list(&n);
        for (size_t j = 0; j < n; j++)
            if (strcmp(list[j].key, name) == 0 && (list[j].is_count || strcmp(name, "t_start") == 0)) return 0;
        if (k == s->names->cavitation || k == s->names->stalled) return 0;
    } else if (!s->have_criterion) {
        return 0;
    }
    double first = (double)NAN;
    for (size_t i = 0; i < s->nrows; i++) {
        if (!s->rows[i].ok) continue;
        double v = value_of(s, i, k);
        if (!isfinite(v)) continue;
        if (isnan(first)) first = v;
        else if (v != first) return 1;
    }
    return 0;
}

/* Solve the n x n system a x = b (row-major, destroyed) by elimination with partial pivoting;
 * -1 when it is singular. */
static int solve(double *a, double *b, size_t n)
{
    for (size_t c = 0; c < n; c++) {
        size_t p = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(a[r * n + c]) > fabs(a[p * n + c])) p = r;
        if (!(fabs(a[p * n + c]) > 1e-12)) return -1;
        if (p != c) {
            for (size_t j = 0; j < n; j++) {
                double t = a[c * n + j];
                a[c * n + j] = a[p * n + j], a[p * n + j] = t;
            }
            double t = b[c];
            b[c] = b[p], b[p] = t;
        }
        for (size_t r = c + 1; r < n; r++) {
            double f = a[r * n + c] / a[c * n + c];
            for (size_t j = c; j < n; j++) a[r * n + j] -= f * a[c * n + j];
            b[r] -= f * b[c];
        }
    }
    for (size_t c = n; c-- > 0;) {
        for (size_t j = c + 1; j < n; j++) b[c] -= a[c * n + j] * b[j];
        b[c] /= a[c * n + c];
    }
    return 0;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The distinct values of parameter j among the rows, sorted; returns their number. */
static size_t distinct(const study_table_t *s, size_t j, double *out)
{
    size_t n = 0;
    for (size_t i = 0; i < s->nrows; i++) out[n++] = s->rows[i].params[j];
    qsort(out, n, sizeof *out, compare_doubles);
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (m == 0 || out[i] != out[m - 1]) out[m++] = out[i];
    return m;
}

/* Grid: the centre is the middle value of each axis; the local designs are the centre and its
 * axis neighbours. Otherwise the centre is the middle of each range and the local designs the
 * nearest quarter of the study (at least 2 (d + 1)). local[] gets the rows, returns their count. */
static size_t choose_local(const study_table_t *s, study_sensitivity_t *out, const double *half, size_t *local,
                           double *scratch)
{
    size_t d = s->nparams, count = 0;
    if (s->is_grid) {
        double below[64], above[64];
        for (size_t j = 0; j < d; j++) {
            size_t m = distinct(s, j, scratch);
            out->centre[j] = scratch[m / 2];
            below[j] = m / 2 > 0 ? scratch[m / 2 - 1] : (double)NAN;
            above[j] = m / 2 + 1 < m ? scratch[m / 2 + 1] : (double)NAN;
        }
        for (size_t i = 0; i < s->nrows; i++) {
            size_t off = 0, neighbour = 1;
            for (size_t j = 0; j < d; j++) {
                double x = s->rows[i].params[j];
                if (x == out->centre[j]) continue;
                off++;
                if (x != below[j] && x != above[j]) neighbour = 0;
            }
            if (s->rows[i].ok && (off == 0 || (off == 1 && neighbour))) local[count++] = i;
        }
        return count;
    }
    double *distance = scratch;
    size_t nok = 0;
    for (size_t i = 0; i < s->nrows; i++) {
        if (!s->rows[i].ok) continue;
        double sum = 0.0;
        for (size_t j = 0; j < d; j++) {
            double z = half[j] > 0.0 ? (s->rows[i].params[j] - out->centre[j]) / half[j] : 0.0;
            sum += z * z;
        }
        distance[nok] = sum;
        local[nok++] = i;
    }
    size_t want = nok / 4 > 2 * (d + 1) ? nok / 4 : 2 * (d + 1);
    if (want > nok) want = nok;
    for (size_t a = 0; a < want; a++) { /* partial selection sort: the want nearest first */
        size_t best = a;
        for (size_t b = a + 1; b < nok; b++)
            if (distance[b] < distance[best] || (distance[b] == distance[best] && local[b] < local[best])) best = b;
        double td = distance[a];
        distance[a] = distance[best], distance[best] = td;
        size_t tl = local[a];
        local[a] = local[best], local[best] = tl;
    }
    return want;
}

static void elasticities(const study_table_t *s, const size_t *local, size_t nlocal, const double *half, int k,
                         const double *centre, double *out)
{
    size_t d = s->nparams, n = d + 1;
    double a[65 * 65], b[65];
    memset(a, 0, n * n * sizeof *a);
    memset(b, 0, n * sizeof *b);
    size_t used = 0;
    for (size_t r = 0; r < nlocal; r++) {
        double y = value_of(s, local[r], k);
        if (!isfinite(y)) continue;
        double z[65];
        z[0] = 1.0;
        for (size_t j = 0; j < d; j++)
            z[j + 1] = half[j] > 0.0 ? (s->rows[local[r]].params[j] - centre[j]) / half[j] : 0.0;
        for (size_t p = 0; p < n; p++) {
            for (size_t q = 0; q < n; q++) a[p * n + q] += z[p] * z[q];
            b[p] += z[p] * y;
        }
        used++;
    }
    for (size_t j = 0; j < d; j++) out[j] = (double)NAN;
    if (used < n || solve(a, b, n) != 0 || b[0] == 0.0) return;
    for (size_t j = 0; j < d; j++)
        if (half[j] > 0.0) out[j] = b[j + 1] / half[j] * centre[j] / b[0];
}

typedef struct ranked {
    double value;
    size_t index;
} ranked_t;

static int compare_ranked(const void *a, const void *b)
{
    const ranked_t *x = a, *y = b;
    if (x->value != y->value) return x->value < y->value ? -1 : 1;
    return x->index < y->index ? -1 : x->index > y->index;
}

/* Ranks of v[0..n-1] (1-based, ties averaged) into rank. */
static void ranks(const double *v, size_t n, double *rank, ranked_t *order)
{
    for (size_t i = 0; i < n; i++) order[i] = (ranked_t){v[i], i};
    qsort(order, n, sizeof *order, compare_ranked);
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j + 1 < n && order[j + 1].value == order[i].value) j++;
        double mean = 0.5 * (double)(i + j) + 1.0;
        for (size_t t = i; t <= j; t++) rank[order[t].index] = mean;
        i = j + 1;
    }
}

static double pearson(const double *x, const double *y, size_t n)
{
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; i++) mx += x[i], my += y[i];
    mx /= (double)n, my /= (double)n;
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (size_t i = 0; i < n; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxx > 0.0 && syy > 0.0 ? sxy / sqrt(sxx * syy) : (double)NAN;
}

static void spearman(const study_table_t *s, int k, double *out, double *x, double *y, double *rx, double *ry,
                     ranked_t *order)
{
    for (size_t j = 0; j < s->nparams; j++) {
        size_t n = 0;
        for (size_t i = 0; i < s->nrows; i++) {
            double v = value_of(s, i, k);
            if (!s->rows[i].ok || !isfinite(v)) continue;
            x[n] = s->rows[i].params[j], y[n] = v, n++;
        }
        out[j] = (double)NAN;
        if (n < 3) continue;
        ranks(x, n, rx, order);
        ranks(y, n, ry, order);
        out[j] = pearson(rx, ry, n);
    }
}

int study_sensitivity(const study_table_t *s, study_sensitivity_t *out)
{
    memset(out, 0, sizeof *out);
    size_t d = s->nparams, nn = s->names->count + 1, n = s->nrows ? s->nrows : 1;
    if (d > 64) d = 64;
    out->figure = calloc(nn, sizeof *out->figure);
    out->elasticity = calloc(nn * d, sizeof *out->elasticity);
    out->rank = calloc(nn * d, sizeof *out->rank);
    out->centre = calloc(d ? d : 1, sizeof *out->centre);
    size_t *local = calloc(n, sizeof *local);
    ranked_t *order = calloc(n, sizeof *order);
    double *scratch = calloc(5 * n, sizeof *scratch);
    double half[64];
    if (out->figure == NULL || out->elasticity == NULL || out->rank == NULL || out->centre == NULL || local == NULL ||
        order == NULL || scratch == NULL) {
        free(local), free(order), free(scratch);
        study_sensitivity_free(out);
        return -1;
    }
    for (size_t j = 0; j < d; j++) {
        double lo = (double)INFINITY, hi = -(double)INFINITY;
        for (size_t i = 0; i < s->nrows; i++) {
            double x = s->rows[i].params[j];
            if (x < lo) lo = x;
            if (x > hi) hi = x;
        }
        out->centre[j] = 0.5 * (lo + hi);
        half[j] = hi > lo ? 0.5 * (hi - lo) : 0.0;
    }
    out->grid = s->is_grid;
    out->nlocal = choose_local(s, out, half, local, scratch);
    for (int k = -1; k < (int)s->names->count; k++) {
        if (!study_figure_varies(s, k)) continue;
        size_t f = out->nfig++;
        out->figure[f] = k;
        elasticities(s, local, out->nlocal, half, k, out->centre, &out->elasticity[f * d]);
        spearman(s, k, &out->rank[f * d], scratch, scratch + n, scratch + 2 * n, scratch + 3 * n, order);
    }
    free(local), free(order), free(scratch);
    return 0;
}

void study_sensitivity_free(study_sensitivity_t *out)
{
    free(out->figure), free(out->elasticity), free(out->rank), free(out->centre);
    memset(out, 0, sizeof *out);
}

static int has_values(const study_table_t *s, int k)
{
    for (size_t i = 0; i < s->nrows; i++)
        if (s->rows[i].ok && isfinite(s->rows[i].values[k])) return 1;
    return 0;
}

/* The objectives of row i, all to minimise. */
static int objectives(const study_table_t *s, const study_pareto_t *p, size_t i, double *o)
{
    const study_table_row_t *r = &s->rows[i];
    if (!r->ok || !r->feasible) return 0;
    size_t n = 0;
    if (p->accuracy >= 0) o[n++] = r->values[p->accuracy];
    o[n++] = -r->values[p->productivity];
    o[n++] = r->values[p->energy];
    for (size_t k = 0; k < n; k++)
        if (!isfinite(o[k])) return 0;
    return (int)n;
}

int study_pareto(const study_table_t *s, study_pareto_t *out)
{
    memset(out, 0, sizeof *out);
    const criterion_names_t *names = s->names;
    out->accuracy = has_values(s, names->dose_error) ? names->dose_error
                    : has_values(s, names->dose_spread) ? names->dose_spread : -1;
    out->productivity = names->productivity;
    out->energy = -1;
    for (size_t k = 0; k < names->count; k++)
        if (strcmp(names->names[k], "e_motor") == 0) out->energy = (int)k;
    out->on_front = calloc(s->nrows ? s->nrows : 1, sizeof *out->on_front);
    if (out->on_front == NULL) return -1;
    for (size_t i = 0; i < s->nrows; i++) {
        double a[3], b[3];
        int n = objectives(s, out, i, a);
        if (n == 0) continue;
        int dominated = 0;
        for (size_t j = 0; j < s->nrows && !dominated; j++) {
            if (j == i || objectives(s, out, j, b) == 0) continue;
            int no_worse = 1, better = 0;
            for (int k = 0; k < n; k++) {
                if (b[k] > a[k]) no_worse = 0;
                if (b[k] < a[k]) better = 1;
            }
            dominated = no_worse && better;
        }
        if (!dominated) out->on_front[i] = 1, out->count++;
    }
    return 0;
}

void study_pareto_free(study_pareto_t *out)
{
    free(out->on_front);
    memset(out, 0, sizeof *out);
}

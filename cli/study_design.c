/* Designs from --vary axes. A grid axis NAME=LO:HI:N has the N values
 * ((N-1-k) lo + k hi) / (N-1), k = 0 .. N-1, a logarithmic one NAME=LO:HI:N:log
 * exp(((N-1-k) log lo + k log hi) / (N-1)); NAME=a,b,c lists values as they are written. Several axes make the full grid, the
 * first axis varying slowest (as nested loops in the order the options were given).
 *
 * --lhs N draws a Latin hypercube over the LO:HI ranges: each axis is cut into N strata of equal
 * width (in log space for :log), every stratum holds exactly one design, and the strata are
 * paired across axes by random permutations. The generator is splitmix64 seeded with --seed, so
 * a study is the same on every machine; python/dosing/sweep.py draws the same designs. */
#include "study_design.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "dose.h"
#include "drive.h"

typedef enum { AXIS_LIST, AXIS_GRID, AXIS_RANGE } axis_kind_t;

typedef struct axis {
    const char *spec;   /* the option's text, for messages */
    char name[128];
    axis_kind_t kind;
    int log;
    double lo, hi;
    size_t n;           /* grid: points; list: values */
    char *list;         /* list: a copy of the values, NUL-separated */
} axis_t;

/* ---- the table ----------------------------------------------------------------------------- */

static int pool_append(design_table_t *t, const char *text, size_t *offset)
{
    size_t len = strlen(text) + 1;
    if (t->pool_used + len > t->pool_capacity) {
        size_t capacity = t->pool_capacity ? t->pool_capacity : 4096;
        while (capacity < t->pool_used + len) capacity *= 2;
        char *pool = realloc(t->pool, capacity);
        if (pool == NULL) return -1;
        t->pool = pool, t->pool_capacity = capacity;
    }
    memcpy(t->pool + t->pool_used, text, len);
    *offset = t->pool_used;
    t->pool_used += len;
    return 0;
}

int design_table_add_param(design_table_t *t, const char *name)
{
    char **names = realloc(t->names, (t->nparams + 1) * sizeof *names);
    if (names == NULL) return -1;
    t->names = names;
    if ((t->names[t->nparams] = strdup(name)) == NULL) return -1;
    t->nparams++;
    return 0;
}

/* Values fill the table row by row; a design is complete after nparams values. */
int design_table_add_value(design_table_t *t, const char *text)
{
    if (t->nparams == 0) return -1; /* the parameters come first */
    if (t->nvalues == t->offsets_capacity) {
        size_t capacity = t->offsets_capacity ? 2 * t->offsets_capacity : 256;
        size_t *offsets = realloc(t->offsets, capacity * sizeof *offsets);
        if (offsets == NULL) return -1;
        t->offsets = offsets, t->offsets_capacity = capacity;
    }
    if (pool_append(t, text, &t->offsets[t->nvalues]) != 0) return -1;
    t->nvalues++;
    t->ndesigns = t->nvalues / t->nparams;
    return 0;
}

const char *design_table_value(const design_table_t *t, size_t design, size_t param)
{
    return t->pool + t->offsets[design * t->nparams + param];
}

void design_table_free(design_table_t *t)
{
    for (size_t k = 0; k < t->nparams; k++) free(t->names[k]);
    free(t->names);
    free(t->pool);
    free(t->offsets);
    memset(t, 0, sizeof *t);
}

void study_number_text(double v, char *out, size_t size)
{
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(out, size, "%.*g", digits, v);
        if (strtod(out, NULL) == v) return;
    }
}

int study_check_param(const char *where, const char *name, int drive)
{
    int index = dose_param_find(name);
    dose_param_info_t info;
    if (index < 0) {
        diag_error("%s: unknown parameter '%s' (see 'dosesim params')", where, name);
        return -1;
    }
    if (!drive_param_info(index, drive, &info)) {
        diag_error("%s: '%s' is not a parameter of the %s drive", where, name, drive_name(drive));
        return -1;
    }
    return 0;
}

/* ---- parsing --vary ------------------------------------------------------------------------ */

static int parse_number(const axis_t *a, const char *text, size_t len, double *out)
{
    char buf[64];
    char *end;
    if (len == 0 || len >= sizeof buf) goto bad;
    memcpy(buf, text, len);
    buf[len] = '\0';
    errno = 0;
    *out = strtod(buf, &end);
    if (end == buf || *end != '\0' || !isfinite(*out)) goto bad;
    return 0;
bad:
    diag_error("--vary '%s': '%.*s' is not a number", a->spec, (int)len, text);
    return -1;
}

/* LO:HI, LO:HI:log, LO:HI:N or LO:HI:N:log. */
static int parse_range(axis_t *a, const char *spec)
{
    const char *parts[5];
    size_t lens[5], nparts = 0;
    for (const char *p = spec;;) {
        const char *colon = strchr(p, ':');
        if (nparts == 5) goto bad;
        parts[nparts] = p;
        lens[nparts++] = colon ? (size_t)(colon - p) : strlen(p);
        if (colon == NULL) break;
        p = colon + 1;
    }
    if (nparts > 4) goto bad;
    if (nparts >= 3 && lens[nparts - 1] == 3 && strncmp(parts[nparts - 1], "log", 3) == 0) a->log = 1, nparts--;
    if (nparts != 2 && nparts != 3) goto bad;
    if (parse_number(a, parts[0], lens[0], &a->lo) != 0 || parse_number(a, parts[1], lens[1], &a->hi) != 0) return -1;
    a->kind = AXIS_RANGE;
    if (nparts == 3) {
        char buf[32], *end;
        if (lens[2] == 0 || lens[2] >= sizeof buf) goto bad;
        memcpy(buf, parts[2], lens[2]);
        buf[lens[2]] = '\0';
        errno = 0;
        unsigned long long n = strtoull(buf, &end, 10);
        if (*end != '\0' || errno != 0 || buf[0] == '-' || n < 1 || n > STUDY_MAX_DESIGNS) {
            diag_error("--vary '%s': N = '%s' must be a whole number from 1 to %lu", a->spec, buf, STUDY_MAX_DESIGNS);
            return -1;
        }
        a->kind = AXIS_GRID, a->n = (size_t)n;
    }
    if (a->log && !(a->lo > 0.0 && a->hi > 0.0)) {
        diag_error("--vary '%s': a logarithmic axis needs LO > 0 and HI > 0", a->spec);
        return -1;
    }
    return 0;
bad:
    diag_error("--vary '%s': expected NAME=LO:HI:N, NAME=LO:HI:N:log, NAME=a,b,c (or NAME=LO:HI[:log] with --lhs)",
               a->spec);
    return -1;
}

static int parse_list(axis_t *a, const char *spec)
{
    a->kind = AXIS_LIST;
    a->list = strdup(spec);
    if (a->list == NULL) {
        diag_error("out of memory");
        return -1;
    }
    a->n = 0;
    char *p = a->list;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma != NULL) *comma = '\0';
        if (*p == '\0') {
            diag_error("--vary '%s': an empty value in the list", a->spec);
            return -1;
        }
        a->n++;
        if (comma == NULL) break;
        p = comma + 1;
    }
    return 0;
}

static int parse_axis(axis_t *a, const char *text, int drive)
{
    memset(a, 0, sizeof *a);
    a->spec = text;
    const char *eq = strchr(text, '=');
    if (eq == NULL || eq == text || (size_t)(eq - text) >= sizeof a->name) {
        diag_error("--vary '%s': expected NAME=LO:HI:N or NAME=a,b,c", text);
        return -1;
    }
    memcpy(a->name, text, (size_t)(eq - text));
    char where[160];
    snprintf(where, sizeof where, "--vary %s", a->name);
    if (study_check_param(where, a->name, drive) != 0) return -1;
    const char *spec = eq + 1;
    return strchr(spec, ':') != NULL ? parse_range(a, spec) : parse_list(a, spec);
}

/* ---- values -------------------------------------------------------------------------------- */

static double grid_value(const axis_t *a, size_t k)
{
    if (a->n == 1) return a->lo;
    if (k + 1 == a->n) return a->hi;
    /* weights of the two ends rather than lo + (hi - lo) * t: 0.01:0.03:3 gives 0.02, not
     * 0.019999999999999997 */
    double below = (double)(a->n - 1 - k), above = (double)k, span = (double)(a->n - 1);
    if (a->log) return exp((below * log(a->lo) + above * log(a->hi)) / span);
    return (below * a->lo + above * a->hi) / span;
}

static const char *list_value(const axis_t *a, size_t k)
{
    const char *p = a->list;
    while (k-- > 0) p += strlen(p) + 1;
    return p;
}

static int add_axis_value(design_table_t *t, const axis_t *a, size_t k)
{
    if (a->kind == AXIS_LIST) return design_table_add_value(t, list_value(a, k));
    char text[40];
    study_number_text(grid_value(a, k), text, sizeof text);
    return design_table_add_value(t, text);
}

static int build_grid(design_table_t *t, const axis_t *axes, size_t naxes)
{
    size_t total = 1;
    for (size_t j = 0; j < naxes; j++) {
        if (axes[j].kind == AXIS_RANGE) {
            diag_error("--vary '%s': a grid axis needs N points (NAME=LO:HI:N); LO:HI alone is for --lhs", axes[j].spec);
            return EXIT_USAGE;
        }
        if (total > STUDY_MAX_DESIGNS / axes[j].n) {
            diag_error("--vary: the grid has more than %lu designs", STUDY_MAX_DESIGNS);
            return EXIT_USAGE;
        }
        total *= axes[j].n;
    }
    for (size_t d = 0; d < total; d++) {
        size_t rest = d, stride = total;
        for (size_t j = 0; j < naxes; j++) {
            stride /= axes[j].n;
            if (add_axis_value(t, &axes[j], rest / stride) != 0) goto no_memory;
            rest %= stride;
        }
    }
    return EXIT_DONE;
no_memory:
    diag_error("out of memory for %zu designs", total);
    return EXIT_USAGE;
}

/* splitmix64 (Steele, Lea, Flood 2014): one 64-bit state, the same stream everywhere. */
static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t *state) { return (double)(splitmix64(state) >> 11) * 0x1.0p-53; }

/* For every axis in turn: a Fisher-Yates permutation of the strata, then one uniform offset
 * inside each design's stratum. */
static int build_lhs(design_table_t *t, const axis_t *axes, size_t naxes, size_t n, uint64_t seed)
{
    for (size_t j = 0; j < naxes; j++)
        if (axes[j].kind != AXIS_RANGE) {
            diag_error("--vary '%s': --lhs takes ranges NAME=LO:HI or NAME=LO:HI:log", axes[j].spec);
            return EXIT_USAGE;
        }
    double *values = malloc(n * naxes * sizeof *values);
    size_t *perm = malloc(n * sizeof *perm);
    if (values == NULL || perm == NULL) {
        free(values), free(perm);
        diag_error("out of memory for %zu designs", n);
        return EXIT_USAGE;
    }
    uint64_t state = seed;
    for (size_t j = 0; j < naxes; j++) {
        const axis_t *a = &axes[j];
        for (size_t i = 0; i < n; i++) perm[i] = i;
        for (size_t i = n - 1; i > 0; i--) {
            size_t k = (size_t)(uniform01(&state) * (double)(i + 1));
            size_t tmp = perm[i];
            perm[i] = perm[k], perm[k] = tmp;
        }
        double lo = a->log ? log(a->lo) : a->lo, hi = a->log ? log(a->hi) : a->hi;
        for (size_t i = 0; i < n; i++) {
            double u = ((double)perm[i] + uniform01(&state)) / (double)n;
            double x = lo + (hi - lo) * u;
            values[i * naxes + j] = a->log ? exp(x) : x;
        }
    }
    int rc = EXIT_DONE;
    char text[40];
    for (size_t i = 0; i < n * naxes && rc == EXIT_DONE; i++) {
        study_number_text(values[i], text, sizeof text);
        if (design_table_add_value(t, text) != 0) {
            diag_error("out of memory for %zu designs", n);
            rc = EXIT_USAGE;
        }
    }
    free(values), free(perm);
    return rc;
}

int design_table_build(design_table_t *t, const options_t *o, int drive)
{
    memset(t, 0, sizeof *t);
    if (o->designs_path != NULL) {
        if (o->nvaries > 0 || o->lhs > 0) {
            diag_error("--designs gives the designs: it does not go with --vary or --lhs");
            return EXIT_USAGE;
        }
        return design_table_read_csv(t, o->designs_path, drive);
    }
    if (o->seed != 1 && o->lhs == 0) {
        diag_error("--seed goes with --lhs (the grid and --designs draw nothing at random)");
        return EXIT_USAGE;
    }
    if (o->nvaries == 0) {
        diag_error("sweep needs designs: --vary NAME=LO:HI:N (repeatable), --lhs N with --vary NAME=LO:HI, "
                   "or --designs FILE.csv");
        return EXIT_USAGE;
    }
    axis_t *axes = calloc(o->nvaries, sizeof *axes);
    if (axes == NULL) {
        diag_error("out of memory");
        return EXIT_USAGE;
    }
    int rc = EXIT_DONE;
    for (size_t j = 0; j < o->nvaries && rc == EXIT_DONE; j++) {
        if (parse_axis(&axes[j], o->varies[j], drive) != 0) rc = EXIT_USAGE;
        for (size_t k = 0; k < j && rc == EXIT_DONE; k++)
            if (strcmp(axes[k].name, axes[j].name) == 0) {
                diag_error("--vary %s given twice", axes[j].name);
                rc = EXIT_USAGE;
            }
        if (rc == EXIT_DONE && design_table_add_param(t, axes[j].name) != 0) {
            diag_error("out of memory");
            rc = EXIT_USAGE;
        }
    }
    if (rc == EXIT_DONE)
        rc = o->lhs > 0 ? build_lhs(t, axes, o->nvaries, (size_t)o->lhs, (uint64_t)o->seed) : build_grid(t, axes, o->nvaries);
    for (size_t j = 0; j < o->nvaries; j++) free(axes[j].list);
    free(axes);
    return rc;
}

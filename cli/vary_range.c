/* Only real parameters are searched: an integer or an enumeration has no neighbourhood a local
 * method could use (a study of them is a sweep's job). */
#include "vary_range.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "drive.h"

static int parse_bound(const char *text, const char *end, double *out)
{
    char buf[64];
    size_t n = (size_t)(end - text);
    if (n == 0 || n >= sizeof buf) return -1;
    memcpy(buf, text, n);
    buf[n] = '\0';
    char *stop;
    *out = strtod(buf, &stop);
    return *stop == '\0' && isfinite(*out) ? 0 : -1;
}

static int inside_bounds(const dose_param_info_t *p, double v)
{
    if (p->flags & DOSE_PARAM_MIN_OPEN ? !(v > p->min) : !(v >= p->min)) return 0;
    if (p->flags & DOSE_PARAM_MAX_OPEN ? !(v < p->max) : !(v <= p->max)) return 0;
    return 1;
}

int vary_range_parse(const char *text, int drive, vary_range_t *out)
{
    memset(out, 0, sizeof *out);
    const char *eq = strchr(text, '=');
    const char *c1 = eq != NULL ? strchr(eq + 1, ':') : NULL;
    if (eq == NULL || eq == text || c1 == NULL || (size_t)(eq - text) >= sizeof out->name) {
        diag_error("--vary '%s': expected NAME=LO:HI or NAME=LO:HI:log (e.g. dispenser.bore=0.015:0.03)", text);
        return -1;
    }
    memcpy(out->name, text, (size_t)(eq - text));
    const char *c2 = strchr(c1 + 1, ':');
    const char *hi_end = c2 != NULL ? c2 : c1 + strlen(c1);
    if (parse_bound(eq + 1, c1, &out->lo) != 0 || parse_bound(c1 + 1, hi_end, &out->hi) != 0) {
        diag_error("--vary '%s': LO and HI must be numbers (SI units), as in %s=0.015:0.03", text, out->name);
        return -1;
    }
    if (c2 != NULL) {
        if (strcmp(c2 + 1, "log") != 0) {
            diag_error("--vary '%s': after LO:HI only ':log' may follow", text);
            return -1;
        }
        out->log = 1;
    }
    int index = dose_param_find(out->name);
    dose_param_info_t p;
    if (index < 0) {
        diag_error("--vary '%s': unknown parameter '%s' (see 'dosesim params')", text, out->name);
        return -1;
    }
    if (!drive_param_info(index, drive, &p)) {
        diag_error("--vary '%s': the %s drive does not use %s", text, drive_name(drive), out->name);
        return -1;
    }
    if ((p.flags & DOSE_PARAM_KIND_MASK) != DOSE_PARAM_REAL) {
        diag_error("--vary '%s': %s is %s; optimize varies real parameters only (study the others with a sweep)",
                   text, out->name, (p.flags & DOSE_PARAM_KIND_MASK) == DOSE_PARAM_ENUM ? "an enumeration" : "an integer");
        return -1;
    }
    if (!(out->lo < out->hi)) {
        diag_error("--vary '%s': LO must be below HI", text);
        return -1;
    }
    if (!inside_bounds(&p, out->lo) || !inside_bounds(&p, out->hi)) {
        diag_error("--vary '%s': the range leaves the bounds of %s (%g%s .. %g%s)", text, out->name, p.min,
                   p.flags & DOSE_PARAM_MIN_OPEN ? " excluded" : "", p.max, p.flags & DOSE_PARAM_MAX_OPEN ? " excluded" : "");
        return -1;
    }
    if (out->log && !(out->lo > 0.0)) {
        diag_error("--vary '%s': a logarithmic range needs LO > 0", text);
        return -1;
    }
    return 0;
}

double vary_range_at(const vary_range_t *r, double u)
{
    if (u <= 0.0) return r->lo; /* the bounds exactly, not exp(log(lo)) */
    if (u >= 1.0) return r->hi;
    double v = r->log ? exp(log(r->lo) + u * (log(r->hi) - log(r->lo))) : r->lo + u * (r->hi - r->lo);
    return v < r->lo ? r->lo : v > r->hi ? r->hi : v;
}

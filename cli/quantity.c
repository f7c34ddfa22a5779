/* A small unit reader of the project's own: products and quotients of symbols with optional
 * SI prefixes and exponents, parentheses, and the typographic forms the tables print (m³, N·m,
 * √N). A unit is a scale to SI and a dimension: the exponents of m, kg, s and rad. The angle is a
 * dimension of its own here, so that "30deg" fits cam.rise (rad) and "1500rpm" motor.sync_speed
 * (rad/s) but neither fits a dimensionless gear ratio. Exponents are kept in halves because the
 * valve conductances' unit m^4/(s*N^0.5) has a square root. */
#include "quantity.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

enum { DIM_M, DIM_KG, DIM_S, DIM_RAD, DIMS };

typedef struct unit {
    double scale;   /* one of this unit in SI */
    int half[DIMS]; /* twice the exponent of m, kg, s, rad */
} unit_t;

typedef struct symbol {
    const char *name;
    double scale;
    int half[DIMS];
    int prefixable; /* takes an SI prefix: mm, kPa, mL, kg */
} symbol_t;

/* Longer names first where one begins another ("min" before "m", "mol" is not used). */
static const symbol_t symbols[] = {
    {"rpm", 2.0 * PI / 60.0, {0, 0, -2, 2}, 0},
    {"rev", 2.0 * PI, {0, 0, 0, 2}, 0},
    {"rad", 1.0, {0, 0, 0, 2}, 1},
    {"deg", PI / 180.0, {0, 0, 0, 2}, 0},
    {"\xc2\xb0", PI / 180.0, {0, 0, 0, 2}, 0}, /* ° */
    {"min", 60.0, {0, 0, 2, 0}, 0},
    {"bar", 1e5, {-2, 2, -4, 0}, 1},
    {"Pa", 1.0, {-2, 2, -4, 0}, 1},
    {"N", 1.0, {2, 2, -4, 0}, 1},
    {"J", 1.0, {4, 2, -4, 0}, 1},
    {"W", 1.0, {4, 2, -6, 0}, 1},
    {"L", 1e-3, {6, 0, 0, 0}, 1},
    {"l", 1e-3, {6, 0, 0, 0}, 1},
    {"g", 1e-3, {0, 2, 0, 0}, 1},
    {"m", 1.0, {2, 0, 0, 0}, 1},
    {"s", 1.0, {0, 0, 2, 0}, 1},
    {"h", 3600.0, {0, 0, 2, 0}, 0},
    {"%", 0.01, {0, 0, 0, 0}, 0},
};

typedef struct prefix {
    const char *name;
    double scale;
} prefix_t;

static const prefix_t prefixes[] = {
    {"G", 1e9}, {"M", 1e6}, {"k", 1e3}, {"h", 1e2}, {"d", 1e-1}, {"c", 1e-2}, {"m", 1e-3},
    {"u", 1e-6}, {"\xc2\xb5", 1e-6} /* µ */, {"\xce\xbc", 1e-6} /* μ */, {"n", 1e-9},
};

const char *quantity_symbols(void)
{
    return "m, g, s, min, h, rad, deg (or \xc2\xb0), rev, rpm, N, Pa, bar, J, W, L, % with the prefixes G M k h d c m u n";
}

/* ---- reading a unit ------------------------------------------------------------------------ */

typedef struct reader {
    const char *p;
    char *why;
    size_t why_size;
    int failed;
} reader_t;

static void fail(reader_t *r, const char *what)
{
    if (!r->failed) snprintf(r->why, r->why_size, "%s", what);
    r->failed = 1;
}

static unit_t unit_one(void)
{
    unit_t u = {1.0, {0, 0, 0, 0}};
    return u;
}

static unit_t unit_power(reader_t *r, unit_t u, int half_exponent)
{
    unit_t out = {pow(u.scale, half_exponent / 2.0), {0, 0, 0, 0}};
    for (int d = 0; d < DIMS; d++) {
        if (u.half[d] * half_exponent % 2 != 0) fail(r, "only square roots of whole powers are understood, e.g. N^0.5");
        out.half[d] = u.half[d] * half_exponent / 2;
    }
    return out;
}

static unit_t unit_times(unit_t a, unit_t b, int sign)
{
    unit_t out = {sign > 0 ? a.scale * b.scale : a.scale / b.scale, {0, 0, 0, 0}};
    for (int d = 0; d < DIMS; d++) out.half[d] = a.half[d] + sign * b.half[d];
    return out;
}

static int starts(const char *p, const char *s) { return strncmp(p, s, strlen(s)) == 0; }

static size_t symbol_length(const char *p)
{
    size_t n = 0;
    while (p[n] != '\0' && strchr(" */()^.\t", p[n]) == NULL && !starts(p + n, "\xc2\xb7") &&
           !starts(p + n, "\xc2\xb2") && !starts(p + n, "\xc2\xb3") && !starts(p + n, "\xe2\x81\xb4") &&
           !(n > 0 && p[n] >= '0' && p[n] <= '9'))
        n++;
    return n;
}

/* A symbol, whole or behind a prefix ("min" is a minute, "mm" a millimetre). */
static int lookup_symbol(const char *p, size_t len, unit_t *out)
{
    for (size_t k = 0; k < sizeof symbols / sizeof symbols[0]; k++)
        if (strlen(symbols[k].name) == len && strncmp(p, symbols[k].name, len) == 0) {
            out->scale = symbols[k].scale;
            memcpy(out->half, symbols[k].half, sizeof out->half);
            return 1;
        }
    for (size_t j = 0; j < sizeof prefixes / sizeof prefixes[0]; j++) {
        size_t plen = strlen(prefixes[j].name);
        if (plen >= len || strncmp(p, prefixes[j].name, plen) != 0) continue;
        for (size_t k = 0; k < sizeof symbols / sizeof symbols[0]; k++)
            if (symbols[k].prefixable && strlen(symbols[k].name) == len - plen &&
                strncmp(p + plen, symbols[k].name, len - plen) == 0) {
                out->scale = prefixes[j].scale * symbols[k].scale;
                memcpy(out->half, symbols[k].half, sizeof out->half);
                return 1;
            }
    }
    return 0;
}

/* "^2", "^-1", "^0.5", or a superscript ², ³, ⁴; the exponent in halves (2 when none). */
static int read_exponent(reader_t *r)
{
    if (starts(r->p, "\xc2\xb2")) return r->p += 2, 4;
    if (starts(r->p, "\xc2\xb3")) return r->p += 2, 6;
    if (starts(r->p, "\xe2\x81\xb4")) return r->p += 3, 8;
    if (*r->p != '^') return 2;
    r->p++;
    char *end;
    double e = strtod(r->p, &end);
    if (end == r->p || !(fabs(e) <= 8.0) || 2.0 * e != floor(2.0 * e)) {
        fail(r, "an exponent must be a whole or half number, e.g. m^3 or N^0.5");
        return 2;
    }
    r->p = end;
    return (int)(2.0 * e);
}

static unit_t read_product(reader_t *r);

static unit_t read_factor(reader_t *r)
{
    unit_t u = unit_one();
    int root = 0;
    if (starts(r->p, "\xe2\x88\x9a")) r->p += 3, root = 1; /* √N */
    if (*r->p == '(') {
        r->p++;
        u = read_product(r);
        if (*r->p != ')') fail(r, "a '(' is not closed");
        else r->p++;
    } else {
        size_t len = symbol_length(r->p);
        if (len == 0 || !lookup_symbol(r->p, len, &u)) {
            char what[160];
            snprintf(what, sizeof what, "unknown unit '%.*s' (units: %s)", (int)(len ? len : 1), r->p, quantity_symbols());
            fail(r, what);
            return u;
        }
        r->p += len;
    }
    u = unit_power(r, u, read_exponent(r));
    return root ? unit_power(r, u, 1) : u;
}

static void skip_blanks(reader_t *r)
{
    while (*r->p == ' ' || *r->p == '\t') r->p++;
}

/* factor (('*' | '·' | '.' | ' ' | '/') factor)*, read left to right: N*m*s/rad, m^3/rev. */
static unit_t read_product(reader_t *r)
{
    skip_blanks(r);
    unit_t u = read_factor(r);
    while (!r->failed) {
        skip_blanks(r);
        int sign = 1;
        if (*r->p == '*' || *r->p == '.') r->p++;
        else if (starts(r->p, "\xc2\xb7")) r->p += 2;
        else if (*r->p == '/') r->p++, sign = -1;
        else if (*r->p == '\0' || *r->p == ')') break;
        skip_blanks(r);
        u = unit_times(u, read_factor(r), sign);
    }
    return u;
}

static int read_unit(const char *text, unit_t *u, char *why, size_t why_size)
{
    reader_t r = {text, why, why_size, 0};
    if (strcmp(text, "1") == 0 || *text == '\0') {
        *u = unit_one();
        return 0;
    }
    *u = read_product(&r);
    if (!r.failed && *r.p != '\0') fail(&r, "a ')' without its '('");
    return r.failed ? -1 : 0;
}

/* ---- dimensions by name, for the messages -------------------------------------------------- */

static const struct {
    int half[DIMS];
    const char *what;
} dimension_names[] = {
    {{0, 0, 0, 0}, "dimensionless"},       {{2, 0, 0, 0}, "a length"},
    {{4, 0, 0, 0}, "an area"},             {{6, 0, 0, 0}, "a volume"},
    {{0, 2, 0, 0}, "a mass"},              {{0, 0, 2, 0}, "a time"},
    {{0, 0, 0, 2}, "an angle"},            {{0, 0, -2, 2}, "an angular speed"},
    {{2, 0, -2, 0}, "a speed"},            {{-2, 2, -4, 0}, "a pressure"},
    {{2, 2, -4, 0}, "a force"},            {{4, 2, -4, 0}, "a torque or an energy"},
    {{4, 2, -6, 0}, "a power"},            {{4, 2, 0, 0}, "a moment of inertia"},
    {{0, 2, -4, 0}, "a spring rate"},      {{0, 2, -2, 0}, "a viscous friction coefficient"},
    {{6, 0, 0, -2}, "a displacement per angle"}, {{6, 0, -2, 0}, "a flow"},
};

static const char *dimension_name(const int half[DIMS])
{
    for (size_t k = 0; k < sizeof dimension_names / sizeof dimension_names[0]; k++)
        if (memcmp(dimension_names[k].half, half, sizeof dimension_names[k].half) == 0) return dimension_names[k].what;
    return NULL;
}

static void describe(const int half[DIMS], const char *as_written, char *out, size_t size)
{
    const char *name = dimension_name(half);
    if (name != NULL) snprintf(out, size, "%s", name);
    else snprintf(out, size, "a quantity in %s", as_written);
}

/* ---- a value ------------------------------------------------------------------------------- */

/* number * ratio. When the ratio is a power of ten (mm, kPa, mL, bar) the decimal text is read
 * again with its exponent moved, so that "22mm" gives exactly the double "0.022" gives, and a
 * design typed either way runs bit for bit the same; other ratios (rpm, deg, min) multiply. */
static double scaled(const char *number_text, size_t length, double number, double ratio)
{
    double k = floor(log10(ratio) + 0.5);
    int decimal = fabs(ratio / pow(10.0, k) - 1.0) < 1e-12 && fabs(k) < 300.0 && length < 64;
    for (size_t i = 0; decimal && i < length; i++)
        decimal = strchr("0123456789.+-eE", number_text[i]) != NULL;
    if (!decimal) return number * ratio;
    char mantissa[64], text[96];
    memcpy(mantissa, number_text, length);
    mantissa[length] = '\0';
    long exponent = 0;
    char *e = strpbrk(mantissa, "eE");
    if (e != NULL) {
        exponent = strtol(e + 1, NULL, 10);
        *e = '\0';
    }
    snprintf(text, sizeof text, "%se%ld", mantissa, exponent + (long)k);
    return strtod(text, NULL);
}

quantity_kind_t quantity_read(const char *text, const char *param_unit, double *value, char *why, size_t why_size)
{
    char *end;
    errno = 0;
    double number = strtod(text, &end);
    if (end == text) return QUANTITY_NOT_A_NUMBER;
    const char *unit_text = end;
    while (*unit_text == ' ' || *unit_text == '\t') unit_text++;
    if (*unit_text == '\0') return QUANTITY_PLAIN;

    unit_t given, wanted;
    if (read_unit(unit_text, &given, why, why_size) != 0) return QUANTITY_ERROR;
    if (read_unit(param_unit, &wanted, why, why_size) != 0) {
        snprintf(why, why_size, "the parameter's unit '%s' is not one this program reads", param_unit);
        return QUANTITY_ERROR;
    }
    if (memcmp(given.half, wanted.half, sizeof given.half) != 0) {
        char a[96], b[96];
        describe(given.half, unit_text, a, sizeof a);
        describe(wanted.half, param_unit, b, sizeof b);
        snprintf(why, why_size, "%s is %s, but the parameter is %s (%s)", unit_text, a, b,
                 *param_unit && strcmp(param_unit, "1") != 0 ? param_unit : "no unit");
        return QUANTITY_ERROR;
    }
    *value = scaled(text, (size_t)(end - text), number, given.scale / wanted.scale);
    return QUANTITY_CONVERTED;
}

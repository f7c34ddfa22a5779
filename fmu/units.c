/*
 * units.c - unit texts to FMI unit definitions (units.h). The grammar of the parameter table's
 * units: products and quotients of symbols with optional exponents "^e" (e may be a fraction,
 * as in N^0.5), parentheses, and "1" for a dimensionless quantity.
 */
#include "units.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.28318530717958647692

typedef struct symbol {
    const char *name;
    double exponent[UNIT_N_BASE]; /* kg, m, s, A, K, mol, cd, rad */
    double factor;
} symbol_t;

static const symbol_t symbols[] = {
    {"kg", {1, 0, 0, 0, 0, 0, 0, 0}, 1.0},   {"m", {0, 1, 0, 0, 0, 0, 0, 0}, 1.0},
    {"s", {0, 0, 1, 0, 0, 0, 0, 0}, 1.0},    {"A", {0, 0, 0, 1, 0, 0, 0, 0}, 1.0},
    {"K", {0, 0, 0, 0, 1, 0, 0, 0}, 1.0},    {"mol", {0, 0, 0, 0, 0, 1, 0, 0}, 1.0},
    {"cd", {0, 0, 0, 0, 0, 0, 1, 0}, 1.0},   {"rad", {0, 0, 0, 0, 0, 0, 0, 1}, 1.0},
    {"rev", {0, 0, 0, 0, 0, 0, 0, 1}, TWO_PI}, /* one revolution, 2 pi rad */
    {"N", {1, 1, -2, 0, 0, 0, 0, 0}, 1.0},   {"Pa", {1, -1, -2, 0, 0, 0, 0, 0}, 1.0},
    {"J", {1, 2, -2, 0, 0, 0, 0, 0}, 1.0},   {"W", {1, 2, -3, 0, 0, 0, 0, 0}, 1.0},
};

typedef struct parser {
    const char *p;
    int failed;
} parser_t;

typedef struct quantity {
    double exponent[UNIT_N_BASE];
    double log_factor; /* products of factors as sums: exponents may be fractions */
} quantity_t;

static void combine(quantity_t *into, const quantity_t *q, double power)
{
    for (int k = 0; k < UNIT_N_BASE; k++) into->exponent[k] += power * q->exponent[k];
    into->log_factor += power * q->log_factor;
}

static quantity_t parse_product(parser_t *ps);

static quantity_t parse_factor(parser_t *ps)
{
    quantity_t q;
    memset(&q, 0, sizeof q);
    if (*ps->p == '(') {
        ps->p++;
        q = parse_product(ps);
        if (*ps->p != ')') ps->failed = 1;
        else ps->p++;
    } else if (*ps->p == '1') {
        ps->p++; /* dimensionless */
    } else {
        size_t n = 0;
        while (isalpha((unsigned char)ps->p[n])) n++;
        size_t k = 0;
        for (; k < sizeof symbols / sizeof symbols[0]; k++)
            if (strlen(symbols[k].name) == n && n > 0 && strncmp(symbols[k].name, ps->p, n) == 0) break;
        if (k == sizeof symbols / sizeof symbols[0]) {
            ps->failed = 1;
            return q;
        }
        memcpy(q.exponent, symbols[k].exponent, sizeof q.exponent);
        q.log_factor = log(symbols[k].factor);
        ps->p += n;
    }
    if (*ps->p == '^') {
        char *end;
        double e = strtod(ps->p + 1, &end);
        if (end == ps->p + 1) ps->failed = 1;
        ps->p = end;
        quantity_t powered;
        memset(&powered, 0, sizeof powered);
        combine(&powered, &q, e);
        q = powered;
    }
    return q;
}

static quantity_t parse_product(parser_t *ps)
{
    quantity_t total = parse_factor(ps);
    while (!ps->failed && (*ps->p == '*' || *ps->p == '/')) {
        double power = *ps->p == '*' ? 1.0 : -1.0;
        ps->p++;
        quantity_t q = parse_factor(ps);
        combine(&total, &q, power);
    }
    return total;
}

/* "kg*m^2" -> "kg.m2": the notation of Modelica's and most FMI tools' unit strings. */
static void dotted_name(const char *text, char *out, size_t size)
{
    size_t n = 0;
    for (const char *p = text; *p && n + 1 < size; p++) {
        if (*p == '^') continue;
        out[n++] = *p == '*' ? '.' : *p;
    }
    out[n] = '\0';
}

int fmu_unit_parse(const char *text, fmu_unit_t *u)
{
    memset(u, 0, sizeof *u);
    parser_t ps = {text, 0};
    quantity_t q = parse_product(&ps);
    if (ps.failed || *ps.p != '\0') return -1;
    dotted_name(text, u->name, sizeof u->name);
    u->whole = 1;
    for (int k = 0; k < UNIT_N_BASE; k++) {
        u->exponent[k] = q.exponent[k];
        if (q.exponent[k] != floor(q.exponent[k])) u->whole = 0;
    }
    u->factor = exp(q.log_factor);
    if (fabs(q.log_factor) < 1e-15) u->factor = 1.0; /* exactly, for the units made of SI symbols */
    return 0;
}

const char *fmu_unit_base_name(int k)
{
    static const char *const names[UNIT_N_BASE] = {"kg", "m", "s", "A", "K", "mol", "cd", "rad"};
    return names[k];
}

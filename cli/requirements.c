/* The margin is in the units of the requirement's two sides (SI, as the figures): positive is
 * room to spare, negative how far it is missed. */
#include "requirements.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "escape.h"

static char *trimmed_copy(const char *text)
{
    while (*text == ' ' || *text == '\t') text++;
    size_t n = strlen(text);
    while (n > 0 && strchr(" \t\r\n", text[n - 1]) != NULL) n--;
    return strndup(text, n);
}

static void report_error(const char *where, const char *text, const char *err)
{
    if (strcmp(where, "--subject-to") != 0 && strchr(where, ':') != NULL)
        diag_located("%s: '%s': %s", where, text, err);
    else
        diag_error("%s '%s': %s", where, text, err);
}

int requirements_add(requirements_t *r, const criterion_names_t *names, const char *text, const char *where,
                     int have_target, long cycles)
{
    char err[2560];
    constraint_t c;
    if (constraint_parse(text, names->names, names->count, &c, err, sizeof err) != 0) {
        report_error(where, text, err);
        return -1;
    }
    if (criterion_check(names, &c.lhs, have_target, cycles, err, sizeof err) != 0 ||
        criterion_check(names, &c.rhs, have_target, cycles, err, sizeof err) != 0) {
        constraint_free(&c);
        report_error(where, text, err);
        return -1;
    }
    if (r->count == r->capacity) {
        size_t capacity = r->capacity ? 2 * r->capacity : 8;
        requirement_t *items = realloc(r->items, capacity * sizeof *items);
        if (items == NULL) goto oom;
        r->items = items, r->capacity = capacity;
    }
    requirement_t *q = &r->items[r->count];
    q->text = trimmed_copy(text);
    q->where = strdup(where);
    if (q->text == NULL || q->where == NULL) {
        free(q->text), free(q->where);
        goto oom;
    }
    q->constraint = c;
    r->count++;
    return 0;
oom:
    constraint_free(&c);
    diag_error("out of memory");
    return -1;
}

int requirements_read(requirements_t *r, const criterion_names_t *names, const char *path, int have_target,
                      long cycles)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        diag_error("cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    char *buf = NULL;
    size_t cap = 0;
    long line = 0;
    int rc = 0, any = 0;
    while (rc == 0 && getline(&buf, &cap, f) >= 0) {
        line++;
        char *text = buf;
        if (line == 1 && strncmp(text, "\xef\xbb\xbf", 3) == 0) text += 3;
        text[strcspn(text, "\r\n")] = '\0';
        char *hash = strchr(text, '#'); /* a comment, also after a requirement */
        if (hash != NULL) *hash = '\0';
        if (strspn(text, " \t") == strlen(text)) continue;
        char where[1024];
        snprintf(where, sizeof where, "%s:%ld", path, line);
        rc = requirements_add(r, names, text, where, have_target, cycles);
        any = 1;
    }
    if (rc == 0 && ferror(f)) {
        diag_error("cannot read '%s': %s", path, strerror(errno));
        rc = -1;
    }
    if (rc == 0 && !any) {
        diag_error("%s: no requirement in the file (one a line, e.g. 'duration <= 1.6')", path);
        rc = -1;
    }
    free(buf);
    fclose(f);
    return rc;
}

int requirements_margins(const requirements_t *r, const double *values, double *margins)
{
    int all = 1;
    for (size_t k = 0; k < r->count; k++) {
        margins[k] = constraint_margin(&r->items[k].constraint, values, NULL, NULL);
        if (!constraint_met(&r->items[k].constraint, margins[k])) all = 0;
    }
    return all;
}

static void number(char *out, size_t size, double v)
{
    if (isnan(v))
        snprintf(out, size, "-");
    else
        snprintf(out, size, "%.6g", v);
}

int requirements_table(FILE *f, const requirements_t *r, const double *values, const char *label)
{
    size_t width = strlen("requirement");
    for (size_t k = 0; k < r->count; k++)
        if (strlen(r->items[k].text) > width) width = strlen(r->items[k].text);
    if (label != NULL) fprintf(f, "%s\n", label);
    fprintf(f, "%-*s  %14s  %14s  %14s  verdict\n", (int)width, "requirement", "value", "limit", "margin");
    int all = 1;
    for (size_t k = 0; k < r->count; k++) {
        const requirement_t *q = &r->items[k];
        double a, b, m = constraint_margin(&q->constraint, values, &a, &b);
        int met = constraint_met(&q->constraint, m);
        all = all && met;
        char va[32], vb[32], vm[32];
        number(va, sizeof va, a), number(vb, sizeof vb, b), number(vm, sizeof vm, m);
        fprintf(f, "%-*s  %14s  %14s  %14s  %s\n", (int)width, q->text, va, vb, vm, met ? "pass" : "FAIL");
    }
    fprintf(f, "%s\n", all ? "all requirements met" : "requirements NOT met");
    return all;
}

static void json_number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
}

void requirements_json(FILE *f, const requirements_t *r, const double *values)
{
    fputc('[', f);
    for (size_t k = 0; k < r->count; k++) {
        const requirement_t *q = &r->items[k];
        double a, b, m = constraint_margin(&q->constraint, values, &a, &b);
        fputs(k ? ", {\"requirement\": " : "{\"requirement\": ", f);
        escape_json(f, q->text);
        fputs(", \"value\": ", f), json_number(f, a);
        fputs(", \"limit\": ", f), json_number(f, b);
        fputs(", \"margin\": ", f), json_number(f, m);
        fprintf(f, ", \"met\": %s}", constraint_met(&q->constraint, m) ? "true" : "false");
    }
    fputc(']', f);
}

void requirements_free(requirements_t *r)
{
    for (size_t k = 0; k < r->count; k++) {
        free(r->items[k].text);
        free(r->items[k].where);
        constraint_free(&r->items[k].constraint);
    }
    free(r->items);
    memset(r, 0, sizeof *r);
}

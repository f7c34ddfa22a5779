/* CSV as RFC 4180 writes it (and cli/study_log.c): fields separated by commas, a field in
 * double quotes may hold commas, quotes (doubled) and line breaks. An empty number is missing. */
#include "study_read.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"

typedef struct fields {
    char **items;
    size_t count, capacity;
} fields_t;

/* One record (which may span lines) into fields; returns 0, 1 at the end of the file, -1 on
 * an error (message said). */
static int read_record(FILE *f, const char *path, long *line, fields_t *out)
{
    for (size_t k = 0; k < out->count; k++) free(out->items[k]);
    out->count = 0;
    int c = fgetc(f);
    if (c == EOF) return 1;
    char *buf = NULL;
    size_t len = 0, cap = 0;
    int quoted = 0, at_start = 1;
    (*line)++;
    for (;; c = fgetc(f)) {
        int end_field = 0, end_record = 0;
        if (c == EOF) {
            if (quoted) {
                diag_located("%s:%ld: a quoted field is not closed", path, *line);
                free(buf);
                return -1;
            }
            end_field = end_record = 1;
        } else if (quoted) {
            if (c == '"') {
                int next = fgetc(f);
                if (next == '"') {
                    c = '"';
                } else {
                    quoted = 0;
                    if (next != EOF) ungetc(next, f);
                    continue;
                }
            } else if (c == '\n') {
                (*line)++;
            }
        } else if (c == '"' && at_start) {
            quoted = 1, at_start = 0;
            continue;
        } else if (c == ',') {
            end_field = 1;
        } else if (c == '\n') {
            end_field = end_record = 1;
        } else if (c == '\r') {
            continue;
        }
        if (!end_field) {
            if (len + 2 > cap) {
                cap = cap ? 2 * cap : 64;
                char *grown = realloc(buf, cap);
                if (grown == NULL) goto oom;
                buf = grown;
            }
            buf[len++] = (char)c;
            at_start = 0;
            continue;
        }
        if (out->count == out->capacity) {
            size_t capacity = out->capacity ? 2 * out->capacity : 32;
            char **items = realloc(out->items, capacity * sizeof *items);
            if (items == NULL) goto oom;
            out->items = items, out->capacity = capacity;
        }
        out->items[out->count] = strndup(buf ? buf : "", len);
        if (out->items[out->count] == NULL) goto oom;
        out->count++;
        len = 0, at_start = 1;
        if (end_record) break;
    }
    free(buf);
    return 0;
oom:
    free(buf);
    diag_error("out of memory reading '%s'", path);
    return -1;
}

static void fields_free(fields_t *f)
{
    for (size_t k = 0; k < f->count; k++) free(f->items[k]);
    free(f->items);
}

static int parse_number(const char *text, double *out)
{
    if (*text == '\0') return *out = (double)NAN, 0;
    char *end;
    *out = strtod(text, &end);
    return *end == '\0' ? 0 : -1;
}

/* The index of an enumeration's label, as the parameter's value. Returns 0, or -1 when name is no
 * enumeration or text none of its labels. */
static int label_index(const char *name, const char *text, double *out)
{
    dose_param_info_t p;
    memset(&p, 0, sizeof p);
    p.size = sizeof p;
    if (dose_param_info(dose_param_find(name), &p) != DOSE_OK || (p.flags & DOSE_PARAM_KIND_MASK) != DOSE_PARAM_ENUM)
        return -1;
    for (int k = 0; k < p.nlabels; k++)
        if (strcmp(p.labels[k], text) == 0) return *out = k, 0;
    return -1;
}

enum { ROLE_NONE, ROLE_PARAM, ROLE_FIGURE, ROLE_STATUS, ROLE_FEASIBLE, ROLE_CRITERION };

typedef struct column {
    int role, index;
} column_t;

int study_read(const char *path, study_file_t *out)
{
    memset(out, 0, sizeof *out);
    criterion_names_init(&out->names);
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        diag_error("cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    fields_t header = {NULL, 0, 0}, rec = {NULL, 0, 0};
    long line = 0;
    column_t *cols = NULL;
    size_t nparams = 0, nrows = 0, cap_rows = 0, ncols = 0;
    int rc = read_record(f, path, &line, &header);
    if (rc == 1) diag_error("%s: the file is empty (a study file has a header row of column names)", path);
    if (rc != 0) goto fail;
    ncols = header.count;
    cols = calloc(ncols, sizeof *cols);
    out->param_names = calloc(ncols, sizeof *out->param_names);
    if (cols == NULL || out->param_names == NULL) goto oom;
    int have_criterion = 0, have_feasible = 0;
    for (size_t c = 0; c < ncols; c++) {
        const char *name = header.items[c];
        if (strcmp(name, "status") == 0) cols[c].role = ROLE_STATUS;
        else if (strcmp(name, "feasible") == 0) cols[c].role = ROLE_FEASIBLE, have_feasible = 1;
        else if (strcmp(name, "criterion") == 0) cols[c].role = ROLE_CRITERION, have_criterion = 1;
        for (size_t k = 0; cols[c].role == ROLE_NONE && k < out->names.count; k++)
            if (strcmp(name, out->names.names[k]) == 0) cols[c].role = ROLE_FIGURE, cols[c].index = (int)k;
        if (cols[c].role == ROLE_NONE && dose_param_find(name) >= 0) {
            cols[c].role = ROLE_PARAM, cols[c].index = (int)nparams;
            if ((out->param_names[nparams++] = strdup(name)) == NULL) goto oom;
        }
    }
    if (nparams == 0) {
        diag_error("%s: no column is named by a parameter (e.g. dispenser.bore): not a study file", path);
        goto fail;
    }
    size_t nnames = out->names.count;
    while ((rc = read_record(f, path, &line, &rec)) == 0) {
        if (rec.count == 1 && rec.items[0][0] == '\0') continue; /* a blank line */
        if (rec.count != ncols) {
            diag_located("%s:%ld: %zu fields where the header has %zu", path, line, rec.count, ncols);
            goto fail;
        }
        if (nrows == cap_rows) {
            cap_rows = cap_rows ? 2 * cap_rows : 256;
            study_table_row_t *rows = realloc(out->study.rows, cap_rows * sizeof *rows);
            double *params = realloc(out->params, cap_rows * nparams * sizeof *params);
            if (rows != NULL) out->study.rows = rows;
            if (params != NULL) out->params = params;
            double *values = realloc(out->values, cap_rows * nnames * sizeof *values);
            if (values != NULL) out->values = values;
            if (rows == NULL || params == NULL || values == NULL) goto oom;
        }
        study_table_row_t *r = &out->study.rows[nrows];
        r->index = (long)nrows, r->ok = 1, r->feasible = 1, r->criterion = (double)NAN;
        double *p = &out->params[nrows * nparams], *v = &out->values[nrows * nnames];
        for (size_t k = 0; k < nnames; k++) v[k] = (double)NAN;
        for (size_t c = 0; c < ncols; c++) {
            const char *text = rec.items[c];
            double x = 0.0;
            if (cols[c].role == ROLE_STATUS) {
                r->ok = strcmp(text, "ok") == 0;
                continue;
            }
            if (cols[c].role == ROLE_NONE) continue;
            if (cols[c].role == ROLE_PARAM && label_index(header.items[c], text, &x) == 0) {
                p[cols[c].index] = x; /* an enumeration's label (a sweep writes labels as given) */
                continue;
            }
            if (parse_number(text, &x) != 0) {
                diag_located("%s:%ld: %s = '%s': not a number", path, line, header.items[c], text);
                goto fail;
            }
            if (cols[c].role == ROLE_PARAM) p[cols[c].index] = x;
            else if (cols[c].role == ROLE_FIGURE) v[cols[c].index] = x;
            else if (cols[c].role == ROLE_FEASIBLE) r->feasible = x == 1.0;
            else if (cols[c].role == ROLE_CRITERION) r->criterion = x;
        }
        for (size_t j = 0; j < nparams; j++)
            if (!isfinite(p[j])) {
                diag_located("%s:%ld: %s has no value", path, line, out->param_names[j]);
                goto fail;
            }
        nrows++;
    }
    if (rc < 0) goto fail;
    if (nrows < 2) {
        diag_error("%s: %zu design%s: a study needs two or more", path, nrows, nrows == 1 ? "" : "s");
        goto fail;
    }
    /* pointers into the storage, now that it has stopped moving; productivity from its parts
     * when the file does not have it (a sweep writes the figures of dose_cycle_t only) */
    int have_productivity = 0, v_col = -1, d_col = -1;
    for (size_t c = 0; c < ncols; c++) {
        if (cols[c].role != ROLE_FIGURE) continue;
        const char *name = out->names.names[cols[c].index];
        have_productivity |= cols[c].index == out->names.productivity;
        if (strcmp(name, "v_delivered") == 0) v_col = cols[c].index;
        if (strcmp(name, "duration") == 0) d_col = cols[c].index;
    }
    for (size_t i = 0; i < nrows; i++) {
        double *v = &out->values[i * nnames];
        if (!have_productivity && v_col >= 0 && d_col >= 0 && v[d_col] > 0.0)
            v[out->names.productivity] = v[v_col] / v[d_col];
        out->study.rows[i].params = &out->params[i * nparams];
        out->study.rows[i].values = &out->values[i * nnames];
        if (!have_feasible) out->study.rows[i].feasible = 1;
    }
    out->study.params = (const char *const *)out->param_names;
    out->study.nparams = nparams;
    out->study.names = &out->names;
    out->study.nrows = nrows;
    out->study.have_criterion = have_criterion;
    /* a grid: as many designs as the product of each parameter's distinct values */
    double product = 1.0;
    for (size_t j = 0; j < nparams; j++) {
        size_t distinct = 0;
        for (size_t i = 0; i < nrows; i++) {
            int seen = 0;
            for (size_t k = 0; k < i && !seen; k++) seen = out->params[k * nparams + j] == out->params[i * nparams + j];
            distinct += !seen;
        }
        product *= (double)distinct;
    }
    out->study.is_grid = product == (double)nrows && nrows >= 3;
    fields_free(&header), fields_free(&rec), free(cols);
    fclose(f);
    return 0;
oom:
    diag_error("out of memory reading '%s'", path);
fail:
    fields_free(&header), fields_free(&rec), free(cols);
    fclose(f);
    study_file_free(out);
    return -1;
}

void study_file_free(study_file_t *out)
{
    for (size_t k = 0; out->param_names != NULL && out->param_names[k] != NULL; k++) free(out->param_names[k]);
    free(out->param_names);
    free(out->params), free(out->values), free(out->study.rows);
    memset(out, 0, sizeof *out);
}

/* Numbers with 17 significant digits (the doubles themselves); a figure with no value (no cycle
 * ran) is an empty field, which spreadsheets and pandas read as missing. */
#include "study_log.h"

#include <math.h>
#include <string.h>

#include "figures.h"
#include "study_verdict.h"


void study_csv_field(FILE *f, const char *text)
{
    if (strpbrk(text, ",\"\r\n") == NULL) {
        fputs(text, f);
        return;
    }
    fputc('"', f);
    for (const char *p = text; *p != '\0'; p++) {
        if (*p == '"') fputc('"', f);
        fputc(*p, f);
    }
    fputc('"', f);
}

static void number(FILE *f, double v)
{
    fputc(',', f);
    if (isfinite(v)) fprintf(f, "%.17g", v);
}

static int derived_name(const study_columns_t *c, size_t k)
{
    const criterion_names_t *n = c->names;
    return (int)k == n->dose_error || (int)k == n->productivity || (int)k == n->dose_spread;
}

/* The figures of a cycle, after its flags (a sweep row's "flags,t_start,...,ndecomp"). */
static void figure_columns(FILE *f, const study_columns_t *c, const char *prefix)
{
    fprintf(f, ",%sflags", prefix);
    for (size_t k = 0; k < c->names->nfigures; k++) fprintf(f, ",%s%s", prefix, c->names->names[k]);
}

void study_log_header(FILE *f, const study_columns_t *c)
{
    fputs("index", f);
    if (c->phase) fputs(",phase", f);
    for (size_t k = 0; k < c->nparams; k++) fputc(',', f), study_csv_field(f, c->params[k]);
    fputs(",status,message,cycles", f);
    figure_columns(f, c, "");
    figure_columns(f, c, "first.");
    for (size_t k = c->names->nfigures; c->derived && k < c->names->count; k++)
        if (derived_name(c, k)) fprintf(f, ",%s", c->names->names[k]);
    if (c->criterion) fputs(",criterion", f);
    if (c->req != NULL) study_verdict_header(f, c->req);
    fputc('\n', f);
}

static void cycle_cells(FILE *f, const study_columns_t *c, const dose_cycle_t *cycle)
{
    size_t n;
    const figure_t *list = figures_list(&n);
    if (cycle == NULL) {
        for (size_t k = 0; k <= c->names->nfigures; k++) fputc(',', f);
        return;
    }
    fprintf(f, ",%d", cycle->flags);
    for (size_t k = 0; k < n && k < c->names->nfigures; k++)
        if (list[k].is_count)
            fprintf(f, ",%.0f", figure_value(&list[k], cycle));
        else
            number(f, figure_value(&list[k], cycle));
}

void study_log_row(FILE *f, const study_columns_t *c, long index, int phase, const double *params,
                   const evaluation_t *e, const double *values, double criterion, const double *margins,
                   int feasible)
{
    fprintf(f, "%ld", index);
    if (c->phase) fprintf(f, ",%d", phase);
    for (size_t k = 0; k < c->nparams; k++) number(f, params[k]);
    fprintf(f, ",%s,", eval_status_word(e->status));
    study_csv_field(f, e->error);
    /* the cycles that ran to their end */
    fprintf(f, ",%zu", e->status == EVAL_OK ? e->ncycles : e->ncycles > 0 ? e->ncycles - 1 : 0);
    cycle_cells(f, c, e->ncycles > 0 ? &e->cycles[e->ncycles - 1] : NULL);
    cycle_cells(f, c, e->ncycles > 0 ? &e->cycles[0] : NULL);
    for (size_t k = c->names->nfigures; c->derived && k < c->names->count; k++)
        if (derived_name(c, k)) number(f, values[k]);
    if (c->criterion) number(f, criterion);
    if (c->req != NULL) study_verdict_write(f, c->req, margins, feasible);
    fputc('\n', f);
}

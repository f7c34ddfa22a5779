/* The model is rebuilt for every design rather than reset and changed: a design's result then
 * depends on that design alone, whichever designs a thread ran before it. */
#include "evaluate.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setting_value.h"

int evaluation_init(evaluation_t *e, long cycles)
{
    memset(e, 0, sizeof *e);
    e->cycles = calloc((size_t)(cycles > 0 ? cycles : 1), sizeof *e->cycles);
    return e->cycles != NULL ? 0 : -1;
}

dose_model_t *evaluate_model(const design_t *base, const char *const *names, const double *values, size_t n,
                             char *err, size_t errsize)
{
    /* the model and its own cam-table workspace in one block (law_table.h) */
    void *mem = malloc(law_tables_model_size(&base->tables));
    if (mem == NULL) {
        snprintf(err, errsize, "out of memory creating the model");
        return NULL;
    }
    dose_model_t *m = law_tables_model_in(&base->tables, mem, base->drive, err, errsize);
    if (m == NULL) {
        free(mem);
        return NULL;
    }
    for (size_t k = 0; k < base->settings.count; k++) {
        const setting_t *s = &base->settings.items[k];
        if (law_table_is_setting(s->name)) continue; /* given above */
        if (design_set_value(m, s->name, s->value) != DOSE_OK) {
            snprintf(err, errsize, "%s: %s", s->where, dose_last_error(m));
            free(mem);
            return NULL;
        }
    }
    for (size_t k = 0; k < n; k++)
        if (dose_set(m, names[k], values[k]) != DOSE_OK) {
            snprintf(err, errsize, "%s", dose_last_error(m));
            free(mem);
            return NULL;
        }
    if (dose_validate(m) != DOSE_OK) {
        snprintf(err, errsize, "%s", dose_last_error(m));
        free(mem);
        return NULL;
    }
    return m;
}

void evaluate_model_free(dose_model_t *m) { free(m); }

eval_status_t evaluate_design(const design_t *base, const char *const *names, const double *values, size_t n,
                              long cycles, evaluation_t *e)
{
    e->ncycles = 0;
    e->status = EVAL_OK;
    e->error[0] = '\0';
    dose_model_t *m = evaluate_model(base, names, values, n, e->error, sizeof e->error);
    if (m == NULL) return e->status = EVAL_INVALID;
    for (long i = 0; i < cycles; i++) {
        dose_cycle_t *c = &e->cycles[e->ncycles++];
        memset(c, 0, sizeof *c);
        c->size = sizeof *c;
        int rc = dose_run_cycle(m, c);
        if (rc < 0) {
            e->status = rc == DOSE_ESTALL ? EVAL_STALLED : EVAL_FAILED;
            const char *why = dose_last_error(m);
            snprintf(e->error, sizeof e->error, "cycle %ld: %s", i + 1, why[0] ? why : dose_strerror(rc));
            break;
        }
    }
    evaluate_model_free(m);
    return e->status;
}

const char *eval_status_word(eval_status_t s)
{
    switch (s) {
    case EVAL_OK: return "ok";
    case EVAL_INVALID: return "invalid";
    case EVAL_STALLED: return "stalled";
    case EVAL_FAILED: return "failed";
    }
    return "failed";
}

void evaluation_free(evaluation_t *e)
{
    free(e->cycles);
    memset(e, 0, sizeof *e);
}

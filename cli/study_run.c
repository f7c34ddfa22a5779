/* Running one design. The step cap counts the integration steps of all cycles of the design:
 * each cycle's budget (solver.max_steps, a budget check in the library that leaves the steps
 * themselves alone) is what remains of the cap, or the base design's own solver.max_steps when
 * that is smaller. Steps are those attempted, accepted or rejected, as the library counts them. */
#include "study_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setting_value.h"

const char *result_status_word(result_status_t status)
{
    switch (status) {
    case RESULT_OK: return "ok";
    case RESULT_INVALID: return "invalid";
    case RESULT_STALLED: return "stalled";
    case RESULT_STEP_CAP: return "step_cap";
    case RESULT_FAILED: return "failed";
    }
    return "failed";
}

static int apply_values(const study_t *s, size_t index, dose_model_t *m, study_result_t *r)
{
    for (size_t k = 0; k < s->base.settings.count; k++) {
        const setting_t *set = &s->base.settings.items[k];
        if (law_table_is_setting(set->name)) continue; /* given when the model was placed */
        if (design_set_value(m, set->name, set->value) != DOSE_OK) { /* checked when the study was built */
            snprintf(r->message, sizeof r->message, "%s=%s: %s", set->name, set->value, dose_last_error(m));
            return -1;
        }
    }
    const design_table_t *t = &s->table;
    for (size_t p = 0; p < t->nparams; p++) {
        const char *value = design_table_value(t, index, p);
        int rc = dose_set_string(m, t->names[p], value);
        if (rc != DOSE_OK) {
            r->code = rc;
            snprintf(r->message, sizeof r->message, "%s", dose_last_error(m)); /* it names the parameter */
            return -1;
        }
    }
    int rc = dose_validate(m);
    if (rc != DOSE_OK) {
        r->code = rc;
        snprintf(r->message, sizeof r->message, "%s", dose_last_error(m));
        return -1;
    }
    return 0;
}

static result_status_t status_of(int code)
{
    return code == DOSE_ESTALL ? RESULT_STALLED : code == DOSE_EMAXSTEPS ? RESULT_STEP_CAP : RESULT_FAILED;
}

/* The design's cycles, each kept in all[] (s->cycles slots, or NULL) for the requirements. */
static void run_design(const study_t *s, size_t index, void *model_mem, study_result_t *r, dose_cycle_t *all,
                       size_t *nall)
{
    memset(r, 0, sizeof *r);
    r->index = index;
    dose_model_t *m = law_tables_model_in(&s->base.tables, model_mem, s->base.drive, r->message, sizeof r->message);
    if (m == NULL) {
        r->status = RESULT_FAILED, r->code = DOSE_EINVAL;
        return;
    }
    if (apply_values(s, index, m, r) != 0) {
        r->status = RESULT_INVALID;
        if (r->code == 0) r->code = DOSE_EINVAL;
        return;
    }
    double own_budget = 0.0;
    dose_get(m, "solver.max_steps", &own_budget);
    uint64_t used = 0;
    for (long i = 0; i < s->cycles; i++) {
        uint64_t left = s->max_steps - used;
        if (left == 0) {
            r->status = RESULT_STEP_CAP, r->code = DOSE_EMAXSTEPS;
            snprintf(r->message, sizeof r->message, "cycle %ld: the design's step cap of %llu steps was used up",
                     i + 1, (unsigned long long)s->max_steps);
            return;
        }
        double budget = (double)left < own_budget ? (double)left : own_budget;
        dose_set(m, "solver.max_steps", budget);
        dose_cycle_t c;
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        int rc = dose_run_cycle(m, &c);
        used += c.nsteps + c.nrejected; /* the library's budget counts every step attempted */
        if (all != NULL) all[(*nall)++] = c;
        if (i == 0) r->first = c, r->have_first = 1;
        r->last = c, r->have_last = 1;
        if (rc < 0) {
            r->status = status_of(rc), r->code = rc;
            int capped = rc == DOSE_EMAXSTEPS && (double)left < own_budget;
            if (capped)
                snprintf(r->message, sizeof r->message, "cycle %ld: the design's step cap of %llu steps was used up",
                         i + 1, (unsigned long long)s->max_steps);
            else
                snprintf(r->message, sizeof r->message, "cycle %ld: %s", i + 1, dose_last_error(m));
            return;
        }
        r->cycles_done = i + 1;
    }
}

/* The verdict of --require on the cycles run: the same figures and rule as optimize's log
 * (cli/study_verdict.c): feasible when every cycle ran, without cavitation or a stall, and
 * every requirement is met. */
static void judge(const study_t *s, study_result_t *r, const dose_cycle_t *cycles, size_t ncycles)
{
    double values[CRITERION_MAX_NAMES];
    int ran = r->status == RESULT_OK;
    criterion_input_t in = {cycles, ncycles, !ran, s->target_dose};
    criterion_values(&s->names, &in, values);
    int met = requirements_margins(&s->req, values, r->margins);
    r->feasible = ran && met && values[s->names.cavitation] == 0.0 && values[s->names.stalled] == 0.0;
}

void study_run_design(const study_t *s, size_t index, void *model_mem, study_result_t *r)
{
    if (s->req.count == 0) {
        run_design(s, index, model_mem, r, NULL, NULL);
        return;
    }
    dose_cycle_t *cycles = calloc((size_t)s->cycles, sizeof *cycles);
    size_t ncycles = 0;
    run_design(s, index, model_mem, r, cycles, &ncycles);
    if (cycles == NULL) { /* no memory for the verdict: no margins, not feasible (nothing claimed) */
        for (size_t k = 0; k < s->req.count; k++) r->margins[k] = (double)NAN;
        r->feasible = 0;
        return;
    }
    judge(s, r, cycles, ncycles);
    free(cycles);
}

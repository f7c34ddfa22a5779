/* Derived figures (docs/dosesim.md, "Optimisation"):
 *   dose_error   = |v_delivered - target| / target        (with --target-dose)
 *   productivity = v_delivered / duration, m^3/s
 *   dose_spread  = (max - min) / mean of v_delivered over the cycles run (--cycles K)
 *   cavitation, stalled = 1 if any cycle run had that flag, else 0 */
#include "criterion.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "figures.h"

void criterion_names_init(criterion_names_t *n)
{
    memset(n, 0, sizeof *n);
    size_t count;
    const figure_t *list = figures_list(&count);
    for (size_t k = 0; k < count && n->count < CRITERION_MAX_NAMES - 5; k++) n->names[n->count++] = list[k].key;
    n->nfigures = n->count;
    n->dose_error = (int)n->count, n->names[n->count++] = "dose_error";
    n->productivity = (int)n->count, n->names[n->count++] = "productivity";
    n->dose_spread = (int)n->count, n->names[n->count++] = "dose_spread";
    n->cavitation = (int)n->count, n->names[n->count++] = "cavitation";
    n->stalled = (int)n->count, n->names[n->count++] = "stalled";
}

static double spread(const dose_cycle_t *cycles, size_t n)
{
    if (n < 2) return (double)NAN;
    double lo = cycles[0].v_delivered, hi = lo, sum = 0.0;
    for (size_t k = 0; k < n; k++) {
        double v = cycles[k].v_delivered;
        if (v < lo) lo = v;
        if (v > hi) hi = v;
        sum += v;
    }
    return (hi - lo) / (sum / (double)n);
}

void criterion_values(const criterion_names_t *n, const criterion_input_t *in, double *values)
{
    for (size_t k = 0; k < n->count; k++) values[k] = (double)NAN;
    if (in->ncycles == 0) return;
    size_t count;
    const figure_t *list = figures_list(&count);
    const dose_cycle_t *last = &in->cycles[in->ncycles - 1];
    for (size_t k = 0; k < n->nfigures; k++) values[k] = figure_value(&list[k], last);
    int flags = 0;
    for (size_t k = 0; k < in->ncycles; k++) flags |= in->cycles[k].flags;
    double v = last->v_delivered;
    values[n->dose_error] = fabs(v - in->target_dose) / in->target_dose; /* NaN without a target */
    values[n->productivity] = last->duration > 0.0 ? v / last->duration : (double)NAN;
    values[n->dose_spread] = spread(in->cycles, in->ncycles);
    values[n->cavitation] = (flags & DOSE_FLAG_CAVITATION) ? 1.0 : 0.0;
    values[n->stalled] = (flags & DOSE_FLAG_STALLED) ? 1.0 : 0.0;
}

int criterion_check(const criterion_names_t *n, const expr_t *e, int have_target, long cycles, char *err,
                    size_t errsize)
{
    int at = expr_uses(e, n->dose_error);
    if (at && !have_target) {
        snprintf(err, errsize, "column %d: dose_error needs --target-dose V (the dose aimed at, m^3)", at);
        return -1;
    }
    at = expr_uses(e, n->dose_spread);
    if (at && cycles < 2) {
        snprintf(err, errsize, "column %d: dose_spread needs --cycles 2 or more (it compares the cycles run)", at);
        return -1;
    }
    return 0;
}

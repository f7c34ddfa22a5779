#include "study_verdict.h"

#include <math.h>
#include <stdlib.h>

#include "study_log.h"

void study_verdict_header(FILE *f, const requirements_t *r)
{
    for (size_t k = 0; k < r->count; k++) fputc(',', f), study_csv_field(f, r->items[k].text);
    fputs(",feasible", f);
}

void study_verdict_write(FILE *f, const requirements_t *r, const double *margins, int feasible)
{
    for (size_t k = 0; k < r->count; k++) {
        fputc(',', f);
        if (isfinite(margins[k])) fprintf(f, "%.17g", margins[k]);
    }
    fprintf(f, ",%d", feasible ? 1 : 0);
}

int study_verdict_cells(FILE *f, const requirements_t *r, const criterion_names_t *names,
                        const dose_cycle_t *cycles, size_t ncycles, int ran, double target_dose)
{
    double values[CRITERION_MAX_NAMES];
    criterion_input_t in = {cycles, ncycles, !ran, target_dose};
    criterion_values(names, &in, values);
    double *margins = calloc(r->count ? r->count : 1, sizeof *margins);
    int met = margins != NULL; /* out of memory: empty margins, not feasible (nothing claimed) */
    for (size_t k = 0; k < r->count; k++) {
        double m = margins != NULL ? constraint_margin(&r->items[k].constraint, values, NULL, NULL) : (double)NAN;
        if (margins != NULL) margins[k] = m;
        if (!constraint_met(&r->items[k].constraint, m)) met = 0;
    }
    int feasible = ran && met && values[names->cavitation] == 0.0 && values[names->stalled] == 0.0;
    if (margins != NULL) {
        study_verdict_write(f, r, margins, feasible);
    } else {
        for (size_t k = 0; k < r->count; k++) fputc(',', f);
        fputs(",0", f);
    }
    free(margins);
    return feasible;
}

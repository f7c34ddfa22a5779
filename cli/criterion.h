/* The names an expression of --minimize, --subject-to and --require may use, and their values
 * for a run: every figure of dose_cycle_t (its member name, SI units, the last cycle's value)
 * and the derived figures below. One table serves the reader's errors, the study's columns and
 * the evaluation, so that a name means the same everywhere. */
#ifndef DOSESIM_CRITERION_H
#define DOSESIM_CRITERION_H

#include <stddef.h>

#include "dose.h"
#include "expr.h"

enum { CRITERION_MAX_NAMES = 48 };

typedef struct criterion_names {
    const char *names[CRITERION_MAX_NAMES];
    size_t count;
    size_t nfigures;       /* names[0..nfigures-1] are dose_cycle_t's, the rest derived */
    int dose_error, productivity, dose_spread, cavitation, stalled; /* indices of the derived */
} criterion_names_t;

/* What a run is judged on. */
typedef struct criterion_input {
    const dose_cycle_t *cycles; /* every cycle run, in order; figures are the last one's */
    size_t ncycles;
    int failed;                 /* the run stopped with an error (the last cycle is partial) */
    double target_dose;         /* m^3, for dose_error; NaN when not given */
} criterion_input_t;

void criterion_names_init(criterion_names_t *n);
/* values[0..n->count-1] for the run; a figure that has no value is NaN (no cycle ran;
 * dose_error without a target; dose_spread of fewer than two cycles). */
void criterion_values(const criterion_names_t *n, const criterion_input_t *in, double *values);
/* Check that the expression can be evaluated with these settings: "column N: dose_error needs
 * --target-dose V" and "dose_spread needs --cycles 2 or more". Returns 0 or -1 with err. */
int criterion_check(const criterion_names_t *n, const expr_t *e, int have_target, long cycles, char *err,
                    size_t errsize);

#endif

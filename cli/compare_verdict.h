/* compare --require FILE [--minimize EXPR]: each design's pass/fail table, then the designs that
 * meet every requirement, best first by the criterion. */
#ifndef DOSESIM_COMPARE_VERDICT_H
#define DOSESIM_COMPARE_VERDICT_H

#include "args.h"
#include "criterion.h"
#include "design.h"
#include "expr.h"
#include "requirements.h"
#include "simulate.h"

typedef struct compare_verdict {
    criterion_names_t names;
    requirements_t req;
    expr_t criterion;   /* nops == 0 without --minimize */
} compare_verdict_t;

/* Read --require and --minimize. Returns EXIT_DONE (also when neither was given) or EXIT_USAGE
 * after a message. */
int compare_verdict_load(compare_verdict_t *v, const options_t *o);
/* Print the verdict (nothing without --require). Returns EXIT_DONE when at least one design
 * meets every requirement, EXIT_UNMET when none does. */
int compare_verdict_print(const compare_verdict_t *v, const options_t *o, const design_t *designs,
                          const run_result_t *results, size_t n);
void compare_verdict_free(compare_verdict_t *v);

#endif

/* The requirement columns of a study row: one margin column per requirement, named by its text,
 * then `feasible` (1: the design ran every cycle, without cavitation or a stall, and met every
 * requirement). The optimisation log writes them (cli/study_log.c); a sweep's row writer adds
 * them for `dosesim sweep --require FILE` by calling study_verdict_header after its header and
 * study_verdict_cells after each row's cells. */
#ifndef DOSESIM_STUDY_VERDICT_H
#define DOSESIM_STUDY_VERDICT_H

#include <stdio.h>

#include "criterion.h"
#include "requirements.h"

/* ",REQUIREMENT,...,feasible" */
void study_verdict_header(FILE *f, const requirements_t *r);
/* ",MARGIN,...,FEASIBLE" for margins already computed (an empty field for a margin with no value). */
void study_verdict_write(FILE *f, const requirements_t *r, const double *margins, int feasible);
/* The cells of a design from its cycles (in order; ran: every cycle ran to its end). Returns
 * whether the design is feasible. */
int study_verdict_cells(FILE *f, const requirements_t *r, const criterion_names_t *names,
                        const dose_cycle_t *cycles, size_t ncycles, int ran, double target_dose);

#endif

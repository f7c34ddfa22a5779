/* plausible.h - the rule that a run's success carries a physical result (plausible.c). */
#ifndef DOSE_MODEL_PLAUSIBLE_H
#define DOSE_MODEL_PLAUSIBLE_H

#include "model/model_internal.h"
#include "model/tracker.h"

/* How many times the design's own scales a result may reach before it counts as a numerical
 * breakdown (docs/model.md section 6, "Plausible results"). */
#define DOSE_PLAUSIBLE_FACTOR 1e3

/* The largest pressure or liquid modulus among the parameters the model's drive uses (every
 * parameter in Pa but the walls' Young's moduli), at least one atmosphere: the scale of every
 * pressure the design can produce. */
double dose_design_pressure_scale(const dose_model_t *m);
/* DOSE_OK if the model's state and the run's extremes (c, or NULL) are finite and within the
 * bounds; else the error, recorded with the quantity that broke the rule. */
int dose_check_result(const dose_model_t *m, const cycle_tracker_t *c);

#endif /* DOSE_MODEL_PLAUSIBLE_H */

/* Where a hook failed, in the words of the physics (docs/api.md, "Hooks and tables"): a hook's
 * own message names the value it was asked for (the motor speed, the cam angle); the caller that
 * ran it adds when and for what. The integrator's trial stages evaluate the right-hand side at
 * states that are not points of the solution (a Rosenbrock stage of the default design asks the
 * motor for speeds four times the synchronous one, or negative), and a hook that fails on such a
 * speed should not read as if the shaft had turned that fast. Appended to the message when a
 * failure is reported, so that the hot path keeps no state. */
#include <string.h>

#include "model/hook_context.h"
#include "model/model_internal.h"
#include "text/format.h"

static const char *const hook_places[] = {
    "a trial stage of the integrator (its state need not be a point of the solution)",
    "the integrator's Jacobian (by differences near a point of the solution)",
    "the integrator's event search (on its dense output)",
};

int dose_hook_failed_at(const dose_model_t *m, double t, int place)
{
    model_error_t *e = m->error;
    size_t used = strlen(e->text);
    if (e->code != DOSE_ECALLBACK && e->code != DOSE_ENONFINITE) return -1; /* not a hook's failure */
    if (place < 0 || place > DOSE_HOOK_AT_ROOTS || used + 1 >= sizeof e->text) return -1;
    DOSE_SNPRINTF(e->text + used, sizeof e->text - used, ", t = %.6g s: %s", dose_model_time_at(m, t),
                  hook_places[place]);
    return -1;
}

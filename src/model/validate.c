/* Rules that tie parameters together. They are checked when a run starts and by dose_validate,
 * not by dose_set, so that parameters can be set in any order. Every broken rule is reported,
 * naming each parameter involved: the shared rules here, the drive's by its validate operation. */
#include <stdarg.h>
#include <stdio.h>

#include "model/model_internal.h"
#include "model/motor_table.h"
#include "model/rules.h"
#include "text/format.h"

void dose_rule_broken(dose_rule_report_t *r, const char *fmt, ...)
{
    if (r->used + 2 < r->size) {
        if (r->broken) r->used += (size_t)DOSE_SNPRINTF(r->buf + r->used, r->size - r->used, "; ");
        va_list ap;
        va_start(ap, fmt);
        int n = DOSE_VSNPRINTF(r->buf + r->used, r->size - r->used, fmt, ap);
        va_end(ap);
        if (n > 0) r->used += (size_t)n;
        if (r->used >= r->size) r->used = r->size - 1;
    }
    r->broken++;
}

int dose_model_validate(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    dose_rule_report_t r = {m->error->text, sizeof m->error->text, 0, 0};
    m->error->text[0] = '\0';

    if (!(p->dispenser.rod < p->dispenser.bore))
        dose_rule_broken(&r, "dispenser.rod = %g: must be smaller than dispenser.bore (%g)", p->dispenser.rod,
                         p->dispenser.bore);
    if (!(m->derived.inertia > 0.0))
        dose_rule_broken(&r,
                         "motor.inertia = %g, gear.ratio = %g, shaft.inertia = %g: the total inertia "
                         "motor.inertia*gear.ratio^2 + shaft.inertia must be > 0",
                         p->motor_inertia, p->gear_ratio, p->shaft_inertia);
    dose_motor_table_validate(m, &r);
    m->ops->validate(m, &r);
    return r.broken ? (m->error->code = DOSE_EINCONSISTENT) : DOSE_OK;
}

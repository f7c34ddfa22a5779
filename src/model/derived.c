/* Derived constants (docs/model.md section 2, "Derived constants"): computed once per parameter change so
 * that the right-hand side, which runs millions of times a cycle, only reads them. The shared
 * ones here, then the drive's (its derive operation). */
#include <math.h>

#include "constants.h"
#include "model/elements.h"
#include "model/model_internal.h"
#include "model/plausible.h"

void dose_model_derive(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    const cylinder_params_t *disp = &p->dispenser;
    model_derived_t *d = &m->derived;

    d->A2 = DOSE_PI * disp->bore * disp->bore / 4.0;
    d->A4 = DOSE_PI * (disp->bore * disp->bore - disp->rod * disp->rod) / 4.0;
    d->B6 = DOSE_PI * disp->seal_friction * disp->bore * disp->seal_height / 2.0;
    d->B8 = DOSE_PI * disp->seal_friction * (disp->bore + disp->rod) * disp->seal_height / 2.0;
    d->K2 = dose_effective_compressibility(disp->bore, disp->wall_thickness, disp->wall_modulus, disp->liquid_modulus);
    d->A1 = d->A3 = d->B5 = d->B7 = d->p7 = 0.0; /* no power piston unless the drive has one */
    d->B4 = disp->viscous;
    d->inertia = p->motor_inertia * p->gear_ratio * p->gear_ratio + p->shaft_inertia;
    d->inv_inertia = 1.0 / d->inertia;
    d->inv_plunger_mass = 1.0 / p->plunger_mass;
    d->v_geometric = d->A2 * p->plunger_stroke;
    m->ops->derive(m);
    /* the constant overflow pressures' and the spring preload's shares of the plunger's forces
     * (A3 = B7 = p7 = 0 without a power piston) */
    d->breakaway_fixed = p->friction_static + d->B7 * fabs(d->p7) + d->B8 * fabs(p->dispenser_overflow_pressure);
    d->force_fixed = -d->A3 * d->p7 + d->A4 * p->dispenser_overflow_pressure - p->spring_rate * p->spring_preload;
    d->pressure_scale = dose_design_pressure_scale(m);
}

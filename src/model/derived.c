/* Derived constants (docs/model.md, "Derived constants"): computed once per parameter change so
 * that the right-hand side, which runs millions of times a cycle, only reads them. */
#include <math.h>

#include "constants.h"
#include "model/elements.h"
#include "model/model_internal.h"


static void derive_cam_phases(model_derived_t *d, const model_params_t *p)
{
    const double lengths[4] = {p->cam_rise, p->cam_dwell_top, p->cam_return, p->cam_dwell_bottom};
    double start = 0.0;
    for (int k = 0; k < 4; k++) {
        d->phase_start[k] = start;
        d->phase_length[k] = lengths[k];
        start += lengths[k];
    }
    double r2 = p->cam_base_radius * p->cam_base_radius - p->cam_eccentricity * p->cam_eccentricity;
    d->cam_s0 = r2 > 0.0 ? sqrt(r2) : 0.0;
}

void dose_model_derive(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    const cylinder_params_t *disp = &p->dispenser, *pow_ = &p->power;
    model_derived_t *d = &m->derived;
    int hydraulic = m->drive == DOSE_DRIVE_HYDRAULIC;

    d->A2 = DOSE_PI * disp->bore * disp->bore / 4.0;
    d->A4 = DOSE_PI * (disp->bore * disp->bore - disp->rod * disp->rod) / 4.0;
    d->B6 = DOSE_PI * disp->seal_friction * disp->bore * disp->seal_height / 2.0;
    d->B8 = DOSE_PI * disp->seal_friction * (disp->bore + disp->rod) * disp->seal_height / 2.0;
    d->K2 = dose_effective_compressibility(disp->bore, disp->wall_thickness, disp->wall_modulus,
                                      disp->liquid_modulus);
    if (hydraulic) {
        d->A1 = DOSE_PI * pow_->bore * pow_->bore / 4.0;
        d->A3 = DOSE_PI * (pow_->bore * pow_->bore - pow_->rod * pow_->rod) / 4.0;
        d->B4 = pow_->viscous + disp->viscous;
        d->B5 = DOSE_PI * pow_->seal_friction * pow_->bore * pow_->seal_height / 2.0;
        d->B7 = DOSE_PI * pow_->seal_friction * (pow_->bore + pow_->rod) * pow_->seal_height / 2.0;
        d->K1 = dose_effective_compressibility(pow_->bore, pow_->wall_thickness, pow_->wall_modulus,
                                          pow_->liquid_modulus);
        if ((int)p->pump_type == PUMP_VANE) {
            d->g1 = p->pump_displacement / (2.0 * DOSE_PI);
            d->g2 = p->pump_displacement * p->pump_efficiency / (2.0 * DOSE_PI);
        } else {
            double bm2 = p->pump_gear_width * p->pump_gear_module * p->pump_gear_module;
            d->g1 = bm2 * (p->pump_gear_teeth + 1.0);
            d->g2 = bm2 * p->pump_gear_teeth * p->pump_efficiency;
        }
    } else {
        d->A1 = d->A3 = d->B5 = d->B7 = d->K1 = d->g1 = d->g2 = 0.0;
        d->B4 = disp->viscous;
    }
    d->inertia = p->motor_inertia * p->gear_ratio * p->gear_ratio + p->shaft_inertia;
    d->inv_inertia = 1.0 / d->inertia;
    d->inv_plunger_mass = 1.0 / p->plunger_mass;
    d->cam_inertial_mass = p->plunger_mass / (1.0 - p->cam_friction);
    /* the constant overflow pressures' and the spring preload's shares of the plunger's forces
     * (A3 = B7 = 0 for the cam drive) */
    d->breakaway_fixed = p->friction_static + d->B7 * fabs(p->power_overflow_pressure) +
                         d->B8 * fabs(p->dispenser_overflow_pressure);
    d->force_fixed = -d->A3 * p->power_overflow_pressure + d->A4 * p->dispenser_overflow_pressure -
                     p->spring_rate * p->spring_preload;
    d->v_geometric = d->A2 * p->plunger_stroke;
    derive_cam_phases(d, p);
}

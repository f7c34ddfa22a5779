/* The elements both drives share: motor torque, forces on the plunger, the dispenser's check
 * valves (docs/model.md section 3, "Elements"). */
#include <math.h>

#include "model/elements.h"
#include "model/model_internal.h"

double dose_motor_torque(const dose_model_t *m, double omega_m)
{
    const model_params_t *p = &m->params;
    if (m->motor_hook != NULL) return m->motor_hook(omega_m, m->motor_user);
    if (m->motor_table.n > 0) return dose_motor_table_torque(&m->motor_table, omega_m, NULL);
    return dose_motor_kloss(omega_m, p->motor_sync_speed, p->motor_breakdown_torque, p->motor_critical_slip);
}

int dose_motor_torque_failed(const dose_model_t *m, double omega_m)
{
    const model_params_t *p = &m->params;
    if (m->motor_hook != NULL)
        return dose_model_fail(m, DOSE_ECALLBACK, "motor hook returned a non-finite torque at motor speed %g rad/s", omega_m);
    if (m->motor_table.n > 0)
        return dose_model_fail(m, DOSE_ENONFINITE,
                               "the motor table's torque is not finite at motor speed %g rad/s: its values are out of scale",
                               omega_m);
    /* the built-in law: only parameters out of scale make it so (s^2 + s_k^2 underflowing to 0) */
    return dose_model_fail(m, DOSE_ENONFINITE,
                           "the motor's Kloss torque is not finite at motor speed %g rad/s: motor.critical_slip = %g, "
                           "motor.breakdown_torque = %g, motor.sync_speed = %g are out of scale",
                           omega_m, p->motor_critical_slip, p->motor_breakdown_torque, p->motor_sync_speed);
}

/* F_fric(0): the force the plunger must exceed to break away from rest. */
double dose_plunger_breakaway(const dose_model_t *m, double p_pow, double p_disp)
{
    const model_derived_t *d = &m->derived;
    return d->breakaway_fixed + d->B5 * fabs(p_pow) + d->B6 * fabs(p_disp);
}

double dose_plunger_friction(const dose_model_t *m, double v, double p_pow, double p_disp)
{
    return dose_plunger_breakaway(m, p_pow, p_disp) + m->derived.B4 * fabs(v);
}

/* P: the pressures' and the spring's net force in the delivery direction. */
double dose_plunger_driving_force(const dose_model_t *m, double x, double p_pow, double p_disp)
{
    const model_derived_t *d = &m->derived;
    return d->A1 * p_pow - d->A2 * p_disp + d->force_fixed - m->params.spring_rate * x;
}

void dose_dispenser_valve_flows(const dose_model_t *m, double p_disp, double *q_out, double *q_in)
{
    const model_params_t *p = &m->params;
    *q_out = dose_valve_flow(p->delivery_conductance, p_disp - p->delivery_pressure, p->transition_pressure);
    *q_in = dose_valve_flow(p->supply_conductance, p->supply_pressure - p_disp, p->transition_pressure);
}

int dose_plunger_check_state(const dose_model_t *m, const dose_state_t *s)
{
    double L = m->params.plunger_stroke;
    if (s->x < 0.0 || s->x > L)
        return dose_model_fail(m, DOSE_ERANGE, "dose_set_state: x = %g: must be in [0, plunger.stroke = %g]", s->x, L);
    switch (s->mode) {
    case DOSE_MODE_SLIDE_FWD:
        if (s->v < 0.0) return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: mode SLIDE_FWD needs v >= 0");
        return DOSE_OK;
    case DOSE_MODE_SLIDE_BWD:
        if (s->v > 0.0) return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: mode SLIDE_BWD needs v <= 0");
        return DOSE_OK;
    case DOSE_MODE_STUCK:
    case DOSE_MODE_AT_BOTTOM:
    case DOSE_MODE_AT_TOP:
        if (s->v != 0.0) return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: a resting mode needs v = 0");
        if (s->mode == DOSE_MODE_AT_BOTTOM && s->x != 0.0)
            return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: mode AT_BOTTOM needs x = 0");
        if (s->mode == DOSE_MODE_AT_TOP && s->x != L)
            return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: mode AT_TOP needs x = plunger.stroke");
        return DOSE_OK;
    default:
        return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: mode = %d: not a DOSE_MODE_* value", s->mode);
    }
}

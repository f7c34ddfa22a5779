/* The hydraulic drive (D = 1): motor -> pump -> power cylinder -> plunger, spring return, with the
 * plunger's stick/slide/stop modes as a hybrid automaton (docs/model.md section 4, "Hydraulic drive"). */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "constants.h"
#include "model/drives/hydraulic.h"
#include "model/elements.h"
#include "model/hook_context.h"
#include "model/rules.h"

enum {
    HY_PHI = HYD_PHI,
    HY_OMEGA = HYD_OMEGA,
    HY_X = HYD_X,
    HY_V = HYD_V,
    HY_P_POW = HYD_P_POW,
    HY_P_DISP = HYD_P_DISP,
    HY_V_OUT = HYD_V_OUT,
    HY_V_IN = HYD_V_IN,
    HY_E_MOTOR = HYD_E_MOTOR,
    HY_N_STATES = HYD_N_STATES
};

/* Root functions; those a mode does not watch return a constant that never crosses zero. */
enum {
    HR_VALVE_OUT,  /* p_disp - p_press: delivery valve opens or closes */
    HR_VALVE_IN,   /* p_supply - p_disp: supply valve opens or closes */
    HR_UNLOAD,     /* p_pow - p0 while unloading: the square root's kink */
    HR_CAVITATION, /* p_disp falls below the vapour pressure */
    HR_TOP,        /* SLIDE_FWD: x reaches L */
    HR_BOTTOM,     /* SLIDE_BWD: x reaches 0 */
    HR_HALT_FWD,   /* SLIDE_FWD: v falls to 0 */
    HR_HALT_BWD,   /* SLIDE_BWD: v rises to 0 */
    HR_BREAK_FWD,  /* at rest (stuck or bottom): P - F_fric(0) rises through 0 */
    HR_BREAK_BWD,  /* at rest (stuck or top): -P - F_fric(0) rises through 0 */
    HR_RELIEF,     /* p_pow - p_relief: the relief valve opens or closes */
    HR_N_ROOTS
};

static const int hydraulic_root_directions[HR_N_ROOTS] = {0, 0, 0, -1, +1, -1, -1, +1, +1, +1, 0};

static int hydraulic_is_sliding(int mode) { return mode == DOSE_MODE_SLIDE_FWD || mode == DOSE_MODE_SLIDE_BWD; }

/* The integrator's vector: phi, V_out, V_in and E_m from the segment's origin. */
static void hydraulic_pack(const dose_model_t *m, double *y)
{
    const plant_state_t *s = &m->plant, *o = &m->origin;
    y[HY_PHI] = s->phi - o->phi, y[HY_OMEGA] = s->omega, y[HY_X] = s->x, y[HY_V] = s->v;
    y[HY_P_POW] = s->p_pow, y[HY_P_DISP] = s->p_disp;
    y[HY_V_OUT] = s->v_out - o->v_out, y[HY_V_IN] = s->v_in - o->v_in, y[HY_E_MOTOR] = s->e_motor - o->e_motor;
}

static void hydraulic_unpack(const dose_model_t *m, const double *y, plant_state_t *s)
{
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[HY_PHI], s->omega = y[HY_OMEGA], s->x = y[HY_X], s->v = y[HY_V];
    s->p_pow = y[HY_P_POW], s->p_disp = y[HY_P_DISP];
    s->v_out = o->v_out + y[HY_V_OUT], s->v_in = o->v_in + y[HY_V_IN], s->e_motor = o->e_motor + y[HY_E_MOTOR];
}

double dose_hydraulic_relief_flow(const hydraulic_params_t *hp, double p_pow)
{
    /* the plain square-root law: valve.transition_pressure regularizes the check valves only */
    return hydraulic_has_relief(hp) ? dose_valve_flow(hp->relief_conductance, p_pow - hp->relief_pressure, 0.0) : 0.0;
}

/* Flows of a state: delivery valve, supply valve, unloading path, relief valve. */
static void hydraulic_flows(const dose_model_t *m, const double *y, double *q_out, double *q_in, double *q_unload,
                            double *q_relief)
{
    const hydraulic_params_t *hp = hydraulic_params(m);
    dose_dispenser_valve_flows(m, y[HY_P_DISP], q_out, q_in);
    *q_unload = (1.0 - m->u) * dose_orifice_flow(hp->pump_unload_conductance, y[HY_P_POW] - hp->pump_inlet_pressure);
    *q_relief = dose_hydraulic_relief_flow(hp, y[HY_P_POW]);
}

static int hydraulic_rhs(double t, const double *y, double *dydt, void *user)
{
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    const hydraulic_params_t *hp = hydraulic_params(m);
    const hydraulic_data_t *hd = hydraulic_data(m);
    double omega = y[HY_OMEGA], x = y[HY_X], v = y[HY_V], p_pow = y[HY_P_POW], p_disp = y[HY_P_DISP];

    double omega_m = p->gear_ratio * omega;
    double motor = m->u * dose_motor_torque(m, omega_m);
    if (!isfinite(motor)) {
        dose_motor_torque_failed(m, omega_m);
        return dose_hook_failed_at(m, t, DOSE_HOOK_AT_STAGE);
    }
    double drive_torque = motor * p->gear_ratio * p->gear_efficiency;
    double pump_torque = hd->g1 * (p_pow - hp->pump_inlet_pressure);

    dydt[HY_PHI] = omega;
    dydt[HY_OMEGA] = (drive_torque - pump_torque - p->shaft_viscous_friction * omega) * d->inv_inertia;
    if (hydraulic_is_sliding(m->mode)) {
        double direction = m->mode == DOSE_MODE_SLIDE_FWD ? 1.0 : -1.0;
        double force = dose_plunger_driving_force(m, x, p_pow, p_disp);
        dydt[HY_X] = v;
        dydt[HY_V] = (force - dose_plunger_friction(m, v, p_pow, p_disp) * direction) * d->inv_plunger_mass;
    } else {
        dydt[HY_X] = 0.0;
        dydt[HY_V] = 0.0;
    }
    double q_out, q_in, q_unload, q_relief;
    hydraulic_flows(m, y, &q_out, &q_in, &q_unload, &q_relief);
    dydt[HY_P_POW] = (hd->g2 * omega - q_unload - q_relief - d->A1 * v) / (hd->K1 * (hp->power.dead_volume + d->A1 * x));
    dydt[HY_P_DISP] =
        (d->A2 * v - q_out + q_in) / (d->K2 * (p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - x)));
    dydt[HY_V_OUT] = q_out;
    dydt[HY_V_IN] = q_in;
    dydt[HY_E_MOTOR] = motor * omega_m;
    return 0;
}

static int hydraulic_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const hydraulic_params_t *hp = hydraulic_params(m);
    int mode = m->mode;
    int at_rest = !hydraulic_is_sliding(mode);
    /* the forces matter only at rest, where they decide the breakaway */
    double force = at_rest ? dose_plunger_driving_force(m, y[HY_X], y[HY_P_POW], y[HY_P_DISP]) : 0.0;
    double breakaway = at_rest ? dose_plunger_breakaway(m, y[HY_P_POW], y[HY_P_DISP]) : 0.0;
    int unloading = m->u < 1.0 && hp->pump_unload_conductance > 0.0;

    g[HR_VALVE_OUT] = dose_quiet_or_live(m, HR_VALVE_OUT, y[HY_P_DISP] - p->delivery_pressure);
    g[HR_VALVE_IN] = dose_quiet_or_live(m, HR_VALVE_IN, p->supply_pressure - y[HY_P_DISP]);
    g[HR_UNLOAD] = unloading ? dose_quiet_or_live(m, HR_UNLOAD, y[HY_P_POW] - hp->pump_inlet_pressure) : 1.0;
    g[HR_CAVITATION] = dose_quiet_or_live(m, HR_CAVITATION, y[HY_P_DISP] - p->vapor_pressure);
    g[HR_TOP] = mode == DOSE_MODE_SLIDE_FWD ? y[HY_X] - p->plunger_stroke : -1.0;
    g[HR_BOTTOM] = mode == DOSE_MODE_SLIDE_BWD ? y[HY_X] : 1.0;
    /* A slide starts from v = 0 with an acceleration barely above 0 (the breakaway is where the
     * force just exceeds the static friction), so for a while v is far below its absolute
     * tolerance and the integrator's v is 0 within that tolerance, of either sign. A halt is
     * only meaningful beyond it: v = -/+ atol_v, a shift of the halt by atol_v / |v'| (1e-9 s
     * at rtol 1e-6), below the resolution of the halt itself (docs/model.md section 6, "Events"). */
    g[HR_HALT_FWD] = mode == DOSE_MODE_SLIDE_FWD ? y[HY_V] + m->thresholds.speed : 1.0;
    g[HR_HALT_BWD] = mode == DOSE_MODE_SLIDE_BWD ? y[HY_V] - m->thresholds.speed : -1.0;
    g[HR_BREAK_FWD] = mode == DOSE_MODE_STUCK || mode == DOSE_MODE_AT_BOTTOM ? force - breakaway : -1.0;
    g[HR_BREAK_BWD] = mode == DOSE_MODE_STUCK || mode == DOSE_MODE_AT_TOP ? -force - breakaway : -1.0;
    /* the relief valve, in every mode and for any u (without one: closed for good) */
    g[HR_RELIEF] = hydraulic_has_relief(hp) ? dose_quiet_or_live(m, HR_RELIEF, y[HY_P_POW] - hp->relief_pressure) : -1.0;
    return 0;
}

/* From rest (stuck mid-stroke or on a stop), slide if the force exceeds the breakaway force. */
static int hydraulic_settle(const dose_model_t *m, int rest_mode)
{
    const plant_state_t *s = &m->plant;
    double force = dose_plunger_driving_force(m, s->x, s->p_pow, s->p_disp);
    double breakaway = dose_plunger_breakaway(m, s->p_pow, s->p_disp);
    if (force > breakaway && rest_mode != DOSE_MODE_AT_TOP) return DOSE_MODE_SLIDE_FWD;
    if (-force > breakaway && rest_mode != DOSE_MODE_AT_BOTTOM) return DOSE_MODE_SLIDE_BWD;
    return rest_mode;
}

static void hydraulic_begin_segment(dose_model_t *m)
{
    memset(m->quiet_sign, 0, sizeof m->quiet_sign);
    if (!hydraulic_is_sliding(m->mode)) m->plant.v = 0.0;
    if (m->mode == DOSE_MODE_STUCK || m->mode == DOSE_MODE_AT_BOTTOM || m->mode == DOSE_MODE_AT_TOP)
        m->mode = hydraulic_settle(m, m->mode);
}

static int hydraulic_on_roots(dose_model_t *m, const int *which)
{
    plant_state_t *s = &m->plant;
    /* Valve and unloading switches are located but need no restart: the right-hand side is
     * continuous there. Each reports its first crossing in a segment only: the explicit method's
     * chatter around a closing valve is not a switch (docs/model.md section 6, "Events"). */
    int restart = 0, sensed = 0;
    static const int quiet_after_firing[] = {HR_VALVE_OUT, HR_VALVE_IN, HR_UNLOAD, HR_CAVITATION, HR_RELIEF};
    dose_silence_fired(m, which, quiet_after_firing, sizeof quiet_after_firing / sizeof quiet_after_firing[0]);
    if (which[HR_CAVITATION]) sensed |= DOSE_SENSOR_CAVITATION;
    if (which[HR_RELIEF]) sensed |= DOSE_SENSOR_RELIEF; /* it opened (or, open, closed) */

    if (which[HR_TOP] && m->mode == DOSE_MODE_SLIDE_FWD) {
        /* plastic impact on the top stop */
        s->x = m->params.plunger_stroke, s->v = 0.0;
        m->mode = DOSE_MODE_AT_TOP;
        sensed |= DOSE_SENSOR_TOP; /* the limit switch (the cycle controller turns the motor off) */
        restart = 1;
    } else if (which[HR_BOTTOM] && m->mode == DOSE_MODE_SLIDE_BWD) {
        s->x = 0.0, s->v = 0.0;
        m->mode = DOSE_MODE_AT_BOTTOM;
        sensed |= DOSE_SENSOR_BOTTOM;
        restart = 1;
    } else if ((which[HR_HALT_FWD] && m->mode == DOSE_MODE_SLIDE_FWD) ||
               (which[HR_HALT_BWD] && m->mode == DOSE_MODE_SLIDE_BWD)) {
        s->v = 0.0;
        m->mode = DOSE_MODE_STUCK;
        restart = 1;
    } else if (which[HR_BREAK_FWD] && m->mode != DOSE_MODE_AT_TOP) {
        m->mode = DOSE_MODE_SLIDE_FWD;
        restart = 1;
    } else if (which[HR_BREAK_BWD] && m->mode != DOSE_MODE_AT_BOTTOM) {
        m->mode = DOSE_MODE_SLIDE_BWD;
        restart = 1;
    }
    if (restart) hydraulic_begin_segment(m);
    return (restart ? DOSE_SEGMENT_RESTART : 0) | sensed;
}

static void hydraulic_sample(const dose_model_t *m, const double *y, dose_sample_t *s)
{
    const model_params_t *p = &m->params;
    const hydraulic_params_t *hp = hydraulic_params(m);
    /* every member is set below (no memset first: thousands of samples per cycle at 1e-4 s) */
    s->size = sizeof *s;
    s->mode = m->mode;
    s->t = dose_model_time(m);
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[HY_PHI], s->omega = y[HY_OMEGA], s->x = y[HY_X], s->v = y[HY_V];
    s->p_pow = y[HY_P_POW], s->p_disp = y[HY_P_DISP];
    s->p7 = hp->power_overflow_pressure, s->p8 = p->dispenser_overflow_pressure;
    s->v_out = o->v_out + y[HY_V_OUT], s->v_in = o->v_in + y[HY_V_IN], s->e_motor = o->e_motor + y[HY_E_MOTOR];
    s->u = m->u;
    hydraulic_flows(m, y, &s->q_delivery, &s->q_supply, &s->q_unload, &s->q_relief);
    s->motor_torque = m->u * dose_motor_torque(m, p->gear_ratio * y[HY_OMEGA]);
    s->drive_torque = s->motor_torque * p->gear_ratio * p->gear_efficiency;
    s->load_torque = hydraulic_data(m)->g1 * (y[HY_P_POW] - hp->pump_inlet_pressure);
    s->pressure_angle = 0.0;
}

static void hydraulic_initial_state(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    memset(&m->plant, 0, sizeof m->plant);
    m->plant.omega = p->motor_sync_speed / p->gear_ratio;
    m->plant.p_pow = hydraulic_params(m)->pump_inlet_pressure;
    m->plant.p_disp = p->supply_pressure;
    m->mode = DOSE_MODE_AT_BOTTOM;
}

/* Typical magnitudes of the states; the absolute tolerances are rtol times these. */
static void hydraulic_state_scales(const dose_model_t *m, double *scale)
{
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double omega = p->motor_sync_speed / p->gear_ratio;
    double pressure = fmax(fmax(p->delivery_pressure, p->supply_pressure), hydraulic_params(m)->pump_inlet_pressure);
    double plunger_speed = hydraulic_data(m)->g2 * omega / d->A1; /* the pump's flow pushing the power piston */
    scale[HY_PHI] = DOSE_TWO_PI;
    scale[HY_OMEGA] = omega;
    scale[HY_X] = p->plunger_stroke;
    scale[HY_V] = plunger_speed > 0.0 ? plunger_speed : p->plunger_stroke;
    scale[HY_P_POW] = pressure;
    scale[HY_P_DISP] = pressure;
    scale[HY_V_OUT] = d->v_geometric;
    scale[HY_V_IN] = d->v_geometric;
    scale[HY_E_MOTOR] = d->v_geometric * pressure;
}

/* ---- parameters, derived constants, rules, state ---------------------------------------- */

static void hydraulic_derive(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    const hydraulic_params_t *hp = hydraulic_params(m);
    const cylinder_params_t *disp = &p->dispenser, *pow_ = &hp->power;
    hydraulic_data_t *hd = dose_own_data(m);
    model_derived_t *d = &m->derived;
    d->A1 = DOSE_PI * pow_->bore * pow_->bore / 4.0;
    d->A3 = DOSE_PI * (pow_->bore * pow_->bore - pow_->rod * pow_->rod) / 4.0;
    d->B4 = pow_->viscous + disp->viscous;
    d->B5 = DOSE_PI * pow_->seal_friction * pow_->bore * pow_->seal_height / 2.0;
    d->B7 = DOSE_PI * pow_->seal_friction * (pow_->bore + pow_->rod) * pow_->seal_height / 2.0;
    d->p7 = hp->power_overflow_pressure;
    hd->K1 = dose_effective_compressibility(pow_->bore, pow_->wall_thickness, pow_->wall_modulus, pow_->liquid_modulus);
    if ((int)hp->pump_type == PUMP_VANE) {
        hd->g1 = hp->pump_displacement / (2.0 * DOSE_PI);
        hd->g2 = hp->pump_displacement * hp->pump_efficiency / (2.0 * DOSE_PI);
    } else {
        double bm2 = hp->pump_gear_width * hp->pump_gear_module * hp->pump_gear_module;
        hd->g1 = bm2 * (hp->pump_gear_teeth + 1.0);
        hd->g2 = bm2 * hp->pump_gear_teeth * hp->pump_efficiency;
    }
}

static void hydraulic_validate(const dose_model_t *m, dose_rule_report_t *r)
{
    const hydraulic_params_t *hp = hydraulic_params(m);
    const cylinder_params_t *c = &hp->power;
    if (!(c->rod < c->bore))
        dose_rule_broken(r, "power.rod = %g: must be smaller than power.bore (%g)", c->rod, c->bore);
    /* a relief valve that cracks at or below the pressure it relieves to would be open at rest */
    if (hp->relief_pressure > 0.0 && !(hp->relief_pressure > hp->pump_inlet_pressure))
        dose_rule_broken(r, "power.relief_pressure = %g: must be above pump.inlet_pressure (%g), or 0 for no relief valve",
                         hp->relief_pressure, hp->pump_inlet_pressure);
}

static int hydraulic_check_state(const dose_model_t *m, const dose_state_t *s)
{
    return dose_plunger_check_state(m, s);
}

static void hydraulic_apply_state(dose_model_t *m, const dose_state_t *s)
{
    m->plant.x = s->x;
    m->plant.v = s->v;
    m->plant.p_pow = s->p_pow;
    m->mode = s->mode;
}

/* A run that starts with the relief valve open sees no opening event: it is flagged here. */
static void hydraulic_begin_run(dose_model_t *m, int cycle)
{
    (void)cycle;
    if (dose_hydraulic_relief_flow(hydraulic_params(m), m->plant.p_pow) > 0.0) m->run.flags |= DOSE_FLAG_RELIEF;
}

#define AT(field) offsetof(hydraulic_params_t, field)
#define INF DOSE_PARAM_INF
static const char *const pump_labels[] = {"vane", "gear"};

static const dose_param_entry_t power_and_pump[] = {
    DOSE_CYLINDER_PARAMS("power", power, AT(power), 0.040, 2e-5, 0.006, 1.5e9),
    {"pump.type", "", "pump of the hydraulic drive: 0 vane, 1 gear", AT(pump_type), 1.0, 0, 1, DOSE_PARAM_ENUM,
     pump_labels, 2},
    {"pump.displacement", "m^3/rev", "displacement V of the vane pump per revolution (1e-9..1 m^3/rev)", AT(pump_displacement),
     1.4e-6, 1e-9, 1, DOSE_PARAM_REAL, NULL, 0},
    {"pump.gear_width", "m", "gear width b of the gear pump (1e-4..10 m)", AT(pump_gear_width), 0.010, 1e-4, 10,
     DOSE_PARAM_REAL, NULL, 0},
    {"pump.gear_module", "m", "gear module m_r of the gear pump (1e-5..1 m)", AT(pump_gear_module), 0.0015, 1e-5, 1,
     DOSE_PARAM_REAL, NULL, 0},
    {"pump.gear_teeth", "1", "number of teeth z of the gear pump", AT(pump_gear_teeth), 10.0, 1, 1000,
     DOSE_PARAM_INTEGER, NULL, 0},
    {"pump.efficiency", "1", "volumetric efficiency eta of the pump (0.01..1)", AT(pump_efficiency), 0.9, 0.01, 1,
     DOSE_PARAM_REAL, NULL, 0},
    {"pump.inlet_pressure", "Pa", "pressure p0 at the pump inlet (absolute; at most 1e10 Pa)", AT(pump_inlet_pressure), 1e5, 0, 1e10,
     DOSE_PARAM_REAL, NULL, 0},
    {"pump.unload_conductance", "m^4/(s*N^0.5)",
     "conductance of the path that relieves the power chamber while the motor is off", AT(pump_unload_conductance),
     2e-7, 0, 1e-2, DOSE_PARAM_REAL, NULL, 0},
    {"power.relief_pressure", "Pa",
     "cracking pressure p_relief of the power chamber's relief valve to the pump inlet (absolute; 0: no valve)",
     AT(relief_pressure), 25e6, 0, 1e10, DOSE_PARAM_REAL, NULL, 0},
    {"power.relief_conductance", "m^4/(s*N^0.5)",
     "conductance G_relief of the relief valve: Q = G sqrt(p_pow - p_relief) while open (0: no valve)",
     AT(relief_conductance), 2e-7, 0, 1e-2, DOSE_PARAM_REAL, NULL, 0},
};

static const dose_param_entry_t power_overflow[] = {
    {"line.power_overflow_pressure", "Pa", "constant pressure p7 in the power cylinder's rod chamber",
     AT(power_overflow_pressure), 1e5, 0, 1e10, DOSE_PARAM_REAL, NULL, 0},
};
#undef AT
#undef INF

static const dose_param_section_t hydraulic_sections[] = {
    {"dispenser.viscous", power_and_pump, (int)(sizeof power_and_pump / sizeof power_and_pump[0])},
    {"line.delivery_pressure", power_overflow, 1},
};

const dose_drive_t dose_drive_hydraulic = {
    .name = "hydraulic",
    .description = "motor, pump and power cylinder push the plunger; a spring returns it",
    .reports = DOSE_REPORTS_SHAFT | DOSE_REPORTS_POWER_CHAMBER,
    .param_sections = hydraulic_sections,
    .nsections = 2,
    .params_size = sizeof(hydraulic_params_t),
    .data_size = sizeof(hydraulic_data_t),
    .n_states = HY_N_STATES,
    .n_roots = HR_N_ROOTS,
    .root_directions = hydraulic_root_directions,
    .pressure_state = HY_P_DISP,
    .speed_state = HY_V,
    .derive = hydraulic_derive,
    .validate = hydraulic_validate,
    .initial_state = hydraulic_initial_state,
    .check_state = hydraulic_check_state,
    .apply_state = hydraulic_apply_state,
    .state_scales = hydraulic_state_scales,
    .pack = hydraulic_pack,
    .unpack = hydraulic_unpack,
    .rhs = hydraulic_rhs,
    .jacobian = dose_hydraulic_jacobian,
    .roots = hydraulic_roots,
    .begin_run = hydraulic_begin_run,
    .begin_segment = hydraulic_begin_segment,
    .on_roots = hydraulic_on_roots,
    .sample = hydraulic_sample,
};

/* hydraulic_sample sets every member of dose_sample_t: q_relief is its last, and it has no
 * padding (a C99 compile-time check; a member added to dose_sample_t must be set there) */
typedef char hydraulic_sample_complete[offsetof(dose_sample_t, q_relief) + sizeof(double) == sizeof(dose_sample_t) &&
                                               offsetof(dose_sample_t, t) == sizeof(uint32_t) + sizeof(int)
                                           ? 1
                                           : -1];

/* quiet_sign has room for every root function (a C99 compile-time check) */
typedef char hydraulic_roots_fit[HR_N_ROOTS <= DOSE_MODEL_MAX_ROOTS ? 1 : -1];

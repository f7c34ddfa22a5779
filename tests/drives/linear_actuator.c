/*
 * linear_actuator.c - a third drive, kept as a test fixture to prove the drive interface
 * (src/model/drive.h, docs/drives.md): a linear actuator pushes the plunger with the constant
 * force u * actuator.force during the delivery stroke; at the top the limit switch turns it
 * off (u = 0) and the return spring brings the plunger back. No motor, no shaft. The plunger
 * has the modes of the hydraulic drive (slide, stuck, on the stops) with the same friction.
 *
 * Linked only into a test build (make check-drive: -DDOSE_EXTRA_DRIVE=dose_drive_linear_actuator);
 * nothing in src/, cli/ or python/ names it.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "model/drive.h"
#include "model/jacobian_elements.h"
#include "model/model_internal.h"
#include "model/rules.h"

typedef struct actuator_params {
    double force;
} actuator_params_t;

enum { LA_X, LA_V, LA_P_DISP, LA_V_OUT, LA_V_IN, LA_E_ACT, LA_N_STATES };

enum {
    LR_VALVE_OUT,
    LR_VALVE_IN,
    LR_CAVITATION,
    LR_TOP,
    LR_BOTTOM,
    LR_HALT_FWD,
    LR_HALT_BWD,
    LR_BREAK_FWD,
    LR_BREAK_BWD,
    LR_N_ROOTS
};

static const int actuator_root_directions[LR_N_ROOTS] = {0, 0, -1, +1, -1, -1, +1, +1, +1};

static double actuator_force(const dose_model_t *m)
{
    return m->u * ((const actuator_params_t *)dose_own_params(m))->force;
}

static int actuator_sliding(int mode) { return mode == DOSE_MODE_SLIDE_FWD || mode == DOSE_MODE_SLIDE_BWD; }

/* The net force in the delivery direction but friction: actuator, pressures, spring. */
static double net_force(const dose_model_t *m, double x, double p_disp)
{
    return actuator_force(m) + dose_plunger_driving_force(m, x, 0.0, p_disp);
}

static void actuator_pack(const dose_model_t *m, double *y)
{
    const plant_state_t *s = &m->plant, *o = &m->origin;
    y[LA_X] = s->x, y[LA_V] = s->v, y[LA_P_DISP] = s->p_disp;
    y[LA_V_OUT] = s->v_out - o->v_out, y[LA_V_IN] = s->v_in - o->v_in, y[LA_E_ACT] = s->e_motor - o->e_motor;
}

static void actuator_unpack(const dose_model_t *m, const double *y, plant_state_t *s)
{
    const plant_state_t *o = &m->origin;
    s->phi = s->omega = s->p_pow = 0.0; /* no shaft, no power chamber */
    s->x = y[LA_X], s->v = y[LA_V], s->p_disp = y[LA_P_DISP];
    s->v_out = o->v_out + y[LA_V_OUT], s->v_in = o->v_in + y[LA_V_IN], s->e_motor = o->e_motor + y[LA_E_ACT];
}

static int actuator_rhs(double t, const double *y, double *dydt, void *user)
{
    (void)t;
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double x = y[LA_X], v = y[LA_V], p_disp = y[LA_P_DISP], q_out, q_in;
    dydt[LA_X] = dydt[LA_V] = 0.0;
    if (actuator_sliding(m->mode)) {
        double direction = m->mode == DOSE_MODE_SLIDE_FWD ? 1.0 : -1.0;
        dydt[LA_X] = v;
        dydt[LA_V] =
            (net_force(m, x, p_disp) - dose_plunger_friction(m, v, 0.0, p_disp) * direction) * d->inv_plunger_mass;
    }
    dose_dispenser_valve_flows(m, p_disp, &q_out, &q_in);
    dydt[LA_P_DISP] =
        (d->A2 * v - q_out + q_in) / (d->K2 * (p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - x)));
    dydt[LA_V_OUT] = q_out;
    dydt[LA_V_IN] = q_in;
    dydt[LA_E_ACT] = actuator_force(m) * v;
    return 0;
}

static int actuator_jacobian(double t, const double *y, const double *fy, double *jac, void *user)
{
    (void)t;
    enum { N = LA_N_STATES };
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double x = y[LA_X], v = y[LA_V], p_disp = y[LA_P_DISP], q1_slope, q2_slope;
    double(*J)[N] = (double(*)[N])jac;
    memset(jac, 0, N * N * sizeof *jac);
    if (actuator_sliding(m->mode)) {
        double dir = m->mode == DOSE_MODE_SLIDE_FWD ? 1.0 : -1.0, mass = p->plunger_mass;
        J[LA_X][LA_V] = 1.0;
        J[LA_V][LA_X] = -p->spring_rate / mass;
        J[LA_V][LA_V] = -d->B4 * dose_jac_abs_slope(v, dir) * dir / mass;
        J[LA_V][LA_P_DISP] = (-d->A2 - d->B6 * dose_jac_abs_slope(p_disp, 1.0) * dir) / mass;
        J[LA_E_ACT][LA_V] = actuator_force(m);
    }
    double vol = p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - x), cap = d->K2 * vol;
    dose_jac_valve_slopes(m, p_disp, d->A2 * v, &q1_slope, &q2_slope);
    if (actuator_sliding(m->mode)) {
        J[LA_P_DISP][LA_X] = fy[LA_P_DISP] * d->A2 / vol;
        J[LA_P_DISP][LA_V] = d->A2 / cap;
    }
    J[LA_P_DISP][LA_P_DISP] = (q2_slope - q1_slope) / cap;
    J[LA_V_OUT][LA_P_DISP] = q1_slope;
    J[LA_V_IN][LA_P_DISP] = q2_slope;
    return 0;
}

static int actuator_roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    int mode = m->mode, at_rest = !actuator_sliding(mode);
    double force = at_rest ? net_force(m, y[LA_X], y[LA_P_DISP]) : 0.0;
    double breakaway = at_rest ? dose_plunger_breakaway(m, 0.0, y[LA_P_DISP]) : 0.0;
    g[LR_VALVE_OUT] = dose_quiet_or_live(m, LR_VALVE_OUT, y[LA_P_DISP] - p->delivery_pressure);
    g[LR_VALVE_IN] = dose_quiet_or_live(m, LR_VALVE_IN, p->supply_pressure - y[LA_P_DISP]);
    g[LR_CAVITATION] = dose_quiet_or_live(m, LR_CAVITATION, y[LA_P_DISP] - p->vapor_pressure);
    g[LR_TOP] = mode == DOSE_MODE_SLIDE_FWD ? y[LA_X] - p->plunger_stroke : -1.0;
    g[LR_BOTTOM] = mode == DOSE_MODE_SLIDE_BWD ? y[LA_X] : 1.0;
    g[LR_HALT_FWD] = mode == DOSE_MODE_SLIDE_FWD ? y[LA_V] + m->thresholds.speed : 1.0;
    g[LR_HALT_BWD] = mode == DOSE_MODE_SLIDE_BWD ? y[LA_V] - m->thresholds.speed : -1.0;
    g[LR_BREAK_FWD] = mode == DOSE_MODE_STUCK || mode == DOSE_MODE_AT_BOTTOM ? force - breakaway : -1.0;
    g[LR_BREAK_BWD] = mode == DOSE_MODE_STUCK || mode == DOSE_MODE_AT_TOP ? -force - breakaway : -1.0;
    return 0;
}

static void actuator_begin_segment(dose_model_t *m)
{
    memset(m->quiet_sign, 0, sizeof m->quiet_sign);
    if (actuator_sliding(m->mode)) return;
    m->plant.v = 0.0;
    double force = net_force(m, m->plant.x, m->plant.p_disp),
           breakaway = dose_plunger_breakaway(m, 0.0, m->plant.p_disp);
    if (force > breakaway && m->mode != DOSE_MODE_AT_TOP)
        m->mode = DOSE_MODE_SLIDE_FWD;
    else if (-force > breakaway && m->mode != DOSE_MODE_AT_BOTTOM)
        m->mode = DOSE_MODE_SLIDE_BWD;
}

static int actuator_on_roots(dose_model_t *m, const int *which)
{
    static const int quiet_after_firing[] = {LR_VALVE_OUT, LR_VALVE_IN, LR_CAVITATION};
    int answer = 0;
    dose_silence_fired(m, which, quiet_after_firing, sizeof quiet_after_firing / sizeof quiet_after_firing[0]);
    if (which[LR_CAVITATION]) answer |= DOSE_SENSOR_CAVITATION;
    if (which[LR_TOP] && m->mode == DOSE_MODE_SLIDE_FWD) {
        m->plant.x = m->params.plunger_stroke, m->plant.v = 0.0, m->mode = DOSE_MODE_AT_TOP;
        answer |= DOSE_SEGMENT_RESTART | DOSE_SENSOR_TOP;
    } else if (which[LR_BOTTOM] && m->mode == DOSE_MODE_SLIDE_BWD) {
        m->plant.x = 0.0, m->plant.v = 0.0, m->mode = DOSE_MODE_AT_BOTTOM;
        answer |= DOSE_SEGMENT_RESTART | DOSE_SENSOR_BOTTOM;
    } else if ((which[LR_HALT_FWD] && m->mode == DOSE_MODE_SLIDE_FWD) ||
               (which[LR_HALT_BWD] && m->mode == DOSE_MODE_SLIDE_BWD)) {
        m->plant.v = 0.0, m->mode = DOSE_MODE_STUCK;
        answer |= DOSE_SEGMENT_RESTART;
    } else if (which[LR_BREAK_FWD] && m->mode != DOSE_MODE_AT_TOP) {
        m->mode = DOSE_MODE_SLIDE_FWD;
        answer |= DOSE_SEGMENT_RESTART;
    } else if (which[LR_BREAK_BWD] && m->mode != DOSE_MODE_AT_BOTTOM) {
        m->mode = DOSE_MODE_SLIDE_BWD;
        answer |= DOSE_SEGMENT_RESTART;
    }
    if (answer & DOSE_SEGMENT_RESTART) actuator_begin_segment(m);
    return answer;
}

static void actuator_sample(const dose_model_t *m, const double *y, dose_sample_t *s)
{
    const plant_state_t *o = &m->origin;
    memset(s, 0, sizeof *s);
    s->size = sizeof *s;
    s->mode = m->mode, s->t = dose_model_time(m), s->u = m->u;
    s->x = y[LA_X], s->v = y[LA_V], s->p_disp = y[LA_P_DISP];
    s->p8 = m->params.dispenser_overflow_pressure;
    s->v_out = o->v_out + y[LA_V_OUT], s->v_in = o->v_in + y[LA_V_IN], s->e_motor = o->e_motor + y[LA_E_ACT];
    dose_dispenser_valve_flows(m, y[LA_P_DISP], &s->q_delivery, &s->q_supply);
}

static void actuator_initial_state(dose_model_t *m)
{
    memset(&m->plant, 0, sizeof m->plant);
    m->plant.p_disp = m->params.supply_pressure;
    m->mode = DOSE_MODE_AT_BOTTOM;
}

static void actuator_state_scales(const dose_model_t *m, double *scale)
{
    const model_params_t *p = &m->params;
    double pressure = fmax(p->delivery_pressure, p->supply_pressure), v_geo = m->derived.v_geometric;
    scale[LA_X] = p->plunger_stroke;
    scale[LA_V] = p->plunger_stroke / 0.1; /* a stroke in a tenth of a second */
    scale[LA_P_DISP] = pressure;
    scale[LA_V_OUT] = scale[LA_V_IN] = v_geo;
    scale[LA_E_ACT] = v_geo * pressure;
}

static void actuator_derive(dose_model_t *m) { (void)m; }

static void actuator_validate(const dose_model_t *m, dose_rule_report_t *r)
{
    const model_params_t *p = &m->params;
    double top = p->delivery_pressure * m->derived.A2 + p->spring_rate * (p->spring_preload + p->plunger_stroke);
    double force = ((const actuator_params_t *)dose_own_params(m))->force;
    if (!(force > top))
        dose_rule_broken(r,
                         "actuator.force = %g: must exceed line.delivery_pressure*A2 + spring.rate*(spring.preload "
                         "+ plunger.stroke) = %g N, or the stroke never ends",
                         force, top);
}

static void actuator_apply_state(dose_model_t *m, const dose_state_t *s)
{
    m->plant.x = s->x, m->plant.v = s->v, m->mode = s->mode;
}

static void actuator_begin_run(dose_model_t *m, int cycle) { (void)m, (void)cycle; }

static const dose_param_entry_t actuator_entries[] = {
    {"actuator.force", "N", "force of the linear actuator on the plunger while it is on",
     offsetof(actuator_params_t, force), 2500.0, 0, DOSE_PARAM_INF, DOSE_PARAM_REAL | DOSE_PARAM_MIN_OPEN, NULL, 0},
};
static const dose_param_section_t actuator_sections[] = {{NULL, actuator_entries, 1}};
static const char *const actuator_unused[] = {"motor.", "gear.", "shaft.", NULL};
/* a softer return spring than the shared default: the return stroke then draws the chamber
 * full without cavitating */
static const dose_param_default_entry_t actuator_defaults[] = {{"spring.rate", 1000.0}, {"spring.preload", 0.010}};

const dose_drive_t dose_drive_linear_actuator = {
    .name = "linear",
    .description = "a linear actuator pushes the plunger with a constant force; a spring returns it",
    .param_sections = actuator_sections,
    .nsections = 1,
    .params_size = sizeof(actuator_params_t),
    .defaults = actuator_defaults,
    .ndefaults = 2,
    .unused_prefixes = actuator_unused,
    .n_states = LA_N_STATES,
    .n_roots = LR_N_ROOTS,
    .root_directions = actuator_root_directions,
    .pressure_state = LA_P_DISP,
    .speed_state = LA_V,
    .derive = actuator_derive,
    .validate = actuator_validate,
    .initial_state = actuator_initial_state,
    .check_state = dose_plunger_check_state,
    .apply_state = actuator_apply_state,
    .state_scales = actuator_state_scales,
    .pack = actuator_pack,
    .unpack = actuator_unpack,
    .rhs = actuator_rhs,
    .jacobian = actuator_jacobian,
    .roots = actuator_roots,
    .begin_run = actuator_begin_run,
    .begin_segment = actuator_begin_segment,
    .on_roots = actuator_on_roots,
    .sample = actuator_sample,
};

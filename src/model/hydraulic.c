/* The hydraulic drive (D = 1): motor -> pump -> power cylinder -> plunger, spring return, with the
 * plunger's stick/slide/stop modes as a hybrid automaton (docs/model.md, "Hydraulic drive"). */
#include <math.h>
#include <string.h>

#include "constants.h"
#include "model/elements.h"
#include "model/model_internal.h"

enum {
    Y_PHI = HYD_PHI, Y_OMEGA = HYD_OMEGA, Y_X = HYD_X, Y_V = HYD_V, Y_P_POW = HYD_P_POW,
    Y_P_DISP = HYD_P_DISP, Y_V_OUT = HYD_V_OUT, Y_V_IN = HYD_V_IN, Y_E_MOTOR = HYD_E_MOTOR,
    N_STATES = HYD_N_STATES
};

/* Root functions; those a mode does not watch return a constant that never crosses zero. */
enum {
    R_VALVE_OUT,  /* p_disp - p_press: delivery valve opens or closes */
    R_VALVE_IN,   /* p_supply - p_disp: supply valve opens or closes */
    R_UNLOAD,     /* p_pow - p0 while unloading: the square root's kink */
    R_CAVITATION, /* p_disp falls below the vapour pressure */
    R_TOP,        /* SLIDE_FWD: x reaches L */
    R_BOTTOM,     /* SLIDE_BWD: x reaches 0 */
    R_HALT_FWD,   /* SLIDE_FWD: v falls to 0 */
    R_HALT_BWD,   /* SLIDE_BWD: v rises to 0 */
    R_BREAK_FWD,  /* at rest (stuck or bottom): P - F_fric(0) rises through 0 */
    R_BREAK_BWD,  /* at rest (stuck or top): -P - F_fric(0) rises through 0 */
    N_ROOTS
};

static const int root_directions[N_ROOTS] = {0, 0, 0, -1, +1, -1, -1, +1, +1, +1};

static int is_sliding(int mode) { return mode == DOSE_MODE_SLIDE_FWD || mode == DOSE_MODE_SLIDE_BWD; }

/* The integrator's vector: phi, V_out, V_in and E_m from the segment's origin. */
static void pack(const dose_model_t *m, double *y)
{
    const plant_state_t *s = &m->x, *o = &m->origin;
    y[Y_PHI] = s->phi - o->phi, y[Y_OMEGA] = s->omega, y[Y_X] = s->x, y[Y_V] = s->v;
    y[Y_P_POW] = s->p_pow, y[Y_P_DISP] = s->p_disp;
    y[Y_V_OUT] = s->v_out - o->v_out, y[Y_V_IN] = s->v_in - o->v_in, y[Y_E_MOTOR] = s->e_motor - o->e_motor;
}

static void unpack(dose_model_t *m, const double *y)
{
    plant_state_t *s = &m->x;
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[Y_PHI], s->omega = y[Y_OMEGA], s->x = y[Y_X], s->v = y[Y_V];
    s->p_pow = y[Y_P_POW], s->p_disp = y[Y_P_DISP];
    s->v_out = o->v_out + y[Y_V_OUT], s->v_in = o->v_in + y[Y_V_IN], s->e_motor = o->e_motor + y[Y_E_MOTOR];
}

/* Flows of a state: delivery valve, supply valve, unloading path. */
static void flows(const dose_model_t *m, const double *y, double *q_out, double *q_in, double *q_unload)
{
    const model_params_t *p = &m->params;
    dose_dispenser_valve_flows(m, y[Y_P_DISP], q_out, q_in);
    *q_unload = (1.0 - m->u) * dose_orifice_flow(p->pump_unload_conductance, y[Y_P_POW] - p->pump_inlet_pressure);
}

static int rhs(double t, const double *y, double *dydt, void *user)
{
    (void)t;
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double omega = y[Y_OMEGA], x = y[Y_X], v = y[Y_V], p_pow = y[Y_P_POW], p_disp = y[Y_P_DISP];

    double omega_m = p->gear_ratio * omega;
    double motor = m->u * dose_motor_torque(m, omega_m);
    if (!isfinite(motor)) {
        dose_model_fail(m, DOSE_ECALLBACK, "motor hook returned a non-finite torque at motor speed %g rad/s", omega_m);
        return -1;
    }
    double drive_torque = motor * p->gear_ratio * p->gear_efficiency;
    double pump_torque = d->g1 * (p_pow - p->pump_inlet_pressure);

    dydt[Y_PHI] = omega;
    dydt[Y_OMEGA] = (drive_torque - pump_torque - p->shaft_viscous_friction * omega) * d->inv_inertia;
    if (is_sliding(m->mode)) {
        double direction = m->mode == DOSE_MODE_SLIDE_FWD ? 1.0 : -1.0;
        double force = dose_plunger_driving_force(m, x, p_pow, p_disp);
        dydt[Y_X] = v;
        dydt[Y_V] = (force - dose_plunger_friction(m, v, p_pow, p_disp) * direction) * d->inv_plunger_mass;
    } else {
        dydt[Y_X] = 0.0;
        dydt[Y_V] = 0.0;
    }
    double q_out, q_in, q_unload;
    flows(m, y, &q_out, &q_in, &q_unload);
    dydt[Y_P_POW] = (d->g2 * omega - q_unload - d->A1 * v) / (d->K1 * (p->power.dead_volume + d->A1 * x));
    dydt[Y_P_DISP] = (d->A2 * v - q_out + q_in) /
                     (d->K2 * (p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - x)));
    dydt[Y_V_OUT] = q_out;
    dydt[Y_V_IN] = q_in;
    dydt[Y_E_MOTOR] = motor * omega_m;
    return 0;
}

static int roots(double t, const double *y, double *g, void *user)
{
    (void)t;
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    int mode = m->mode;
    int at_rest = !is_sliding(mode);
    /* the forces matter only at rest, where they decide the breakaway */
    double force = at_rest ? dose_plunger_driving_force(m, y[Y_X], y[Y_P_POW], y[Y_P_DISP]) : 0.0;
    double breakaway = at_rest ? dose_plunger_breakaway(m, y[Y_P_POW], y[Y_P_DISP]) : 0.0;
    int unloading = m->u < 1.0 && p->pump_unload_conductance > 0.0;

    g[R_VALVE_OUT] = quiet_or_live(m, R_VALVE_OUT, y[Y_P_DISP] - p->delivery_pressure);
    g[R_VALVE_IN] = quiet_or_live(m, R_VALVE_IN, p->supply_pressure - y[Y_P_DISP]);
    g[R_UNLOAD] = unloading ? quiet_or_live(m, R_UNLOAD, y[Y_P_POW] - p->pump_inlet_pressure) : 1.0;
    g[R_CAVITATION] = quiet_or_live(m, R_CAVITATION, y[Y_P_DISP] - p->vapor_pressure);
    g[R_TOP] = mode == DOSE_MODE_SLIDE_FWD ? y[Y_X] - p->plunger_stroke : -1.0;
    g[R_BOTTOM] = mode == DOSE_MODE_SLIDE_BWD ? y[Y_X] : 1.0;
    /* A slide starts from v = 0 with an acceleration barely above 0 (the breakaway is where the
     * force just exceeds the static friction), so for a while v is far below its absolute
     * tolerance and the integrator's v is 0 within that tolerance, of either sign. A halt is
     * only meaningful beyond it: v = -/+ atol_v, a shift of the halt by atol_v / |v'| (1e-9 s
     * at rtol 1e-6), below the resolution of the halt itself (docs/model.md, "Events"). */
    g[R_HALT_FWD] = mode == DOSE_MODE_SLIDE_FWD ? y[Y_V] + m->velocity_atol : 1.0;
    g[R_HALT_BWD] = mode == DOSE_MODE_SLIDE_BWD ? y[Y_V] - m->velocity_atol : -1.0;
    g[R_BREAK_FWD] = mode == DOSE_MODE_STUCK || mode == DOSE_MODE_AT_BOTTOM ? force - breakaway : -1.0;
    g[R_BREAK_BWD] = mode == DOSE_MODE_STUCK || mode == DOSE_MODE_AT_TOP ? -force - breakaway : -1.0;
    return 0;
}

/* From rest (stuck mid-stroke or on a stop), slide if the force exceeds the breakaway force. */
static int settle(const dose_model_t *m, int rest_mode)
{
    const plant_state_t *s = &m->x;
    double force = dose_plunger_driving_force(m, s->x, s->p_pow, s->p_disp);
    double breakaway = dose_plunger_breakaway(m, s->p_pow, s->p_disp);
    if (force > breakaway && rest_mode != DOSE_MODE_AT_TOP) return DOSE_MODE_SLIDE_FWD;
    if (-force > breakaway && rest_mode != DOSE_MODE_AT_BOTTOM) return DOSE_MODE_SLIDE_BWD;
    return rest_mode;
}

static void begin_segment(dose_model_t *m)
{
    memset(m->quiet_sign, 0, sizeof m->quiet_sign);
    if (!is_sliding(m->mode)) m->x.v = 0.0;
    if (m->mode == DOSE_MODE_STUCK || m->mode == DOSE_MODE_AT_BOTTOM || m->mode == DOSE_MODE_AT_TOP)
        m->mode = settle(m, m->mode);
}

static int on_roots(dose_model_t *m, const int *which)
{
    run_context_t *run = &m->run;
    plant_state_t *s = &m->x;
    /* Valve and unloading switches are located but need no restart: the right-hand side is
     * continuous there. Each reports its first crossing in a segment only: the explicit method's
     * chatter around a closing valve is not a switch (docs/model.md, "Events"). */
    int restart = 0;
    static const int quiet_after_firing[] = {R_VALVE_OUT, R_VALVE_IN, R_UNLOAD, R_CAVITATION};
    silence_fired(m, which, quiet_after_firing, sizeof quiet_after_firing / sizeof quiet_after_firing[0]);
    if (which[R_CAVITATION]) run->flags |= DOSE_FLAG_CAVITATION;

    if (which[R_TOP] && m->mode == DOSE_MODE_SLIDE_FWD) {
        /* plastic impact on the top stop */
        s->x = m->params.plunger_stroke, s->v = 0.0;
        m->mode = DOSE_MODE_AT_TOP;
        if (run->control == CONTROL_CYCLE && !run->reached_top) {
            run->reached_top = 1;
            run->t_forward_end = m->t;
            m->u = 0.0; /* the limit switch turns the motor off */
        }
        restart = 1;
    } else if (which[R_BOTTOM] && m->mode == DOSE_MODE_SLIDE_BWD) {
        s->x = 0.0, s->v = 0.0;
        m->mode = DOSE_MODE_AT_BOTTOM;
        if (run->control == CONTROL_CYCLE && run->reached_top) run->cycle_done = 1;
        restart = 1;
    } else if ((which[R_HALT_FWD] && m->mode == DOSE_MODE_SLIDE_FWD) ||
               (which[R_HALT_BWD] && m->mode == DOSE_MODE_SLIDE_BWD)) {
        s->v = 0.0;
        m->mode = DOSE_MODE_STUCK;
        restart = 1;
    } else if (which[R_BREAK_FWD] && m->mode != DOSE_MODE_AT_TOP) {
        m->mode = DOSE_MODE_SLIDE_FWD;
        restart = 1;
    } else if (which[R_BREAK_BWD] && m->mode != DOSE_MODE_AT_BOTTOM) {
        m->mode = DOSE_MODE_SLIDE_BWD;
        restart = 1;
    }
    if (restart) begin_segment(m);
    return restart;
}

static void sample(const dose_model_t *m, const double *y, dose_sample_t *s)
{
    const model_params_t *p = &m->params;
    memset(s, 0, sizeof *s);
    s->size = sizeof *s;
    s->mode = m->mode;
    s->t = m->t;
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[Y_PHI], s->omega = y[Y_OMEGA], s->x = y[Y_X], s->v = y[Y_V];
    s->p_pow = y[Y_P_POW], s->p_disp = y[Y_P_DISP];
    s->p7 = p->power_overflow_pressure, s->p8 = p->dispenser_overflow_pressure;
    s->v_out = o->v_out + y[Y_V_OUT], s->v_in = o->v_in + y[Y_V_IN], s->e_motor = o->e_motor + y[Y_E_MOTOR];
    s->u = m->u;
    flows(m, y, &s->q_delivery, &s->q_supply, &s->q_unload);
    s->motor_torque = m->u * dose_motor_torque(m, p->gear_ratio * y[Y_OMEGA]);
    s->drive_torque = s->motor_torque * p->gear_ratio * p->gear_efficiency;
    s->load_torque = m->derived.g1 * (y[Y_P_POW] - p->pump_inlet_pressure);
    s->pressure_angle = 0.0;
}

static void initial_state(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    memset(&m->x, 0, sizeof m->x);
    m->x.omega = p->motor_sync_speed / p->gear_ratio;
    m->x.p_pow = p->pump_inlet_pressure;
    m->x.p_disp = p->supply_pressure;
    m->mode = DOSE_MODE_AT_BOTTOM;
}

/* Typical magnitudes of the states; the absolute tolerances are rtol times these. */
static void state_scales(const dose_model_t *m, double *scale)
{
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double omega = p->motor_sync_speed / p->gear_ratio;
    double pressure = fmax(fmax(p->delivery_pressure, p->supply_pressure), p->pump_inlet_pressure);
    double plunger_speed = d->g2 * omega / d->A1; /* the pump's flow pushing the power piston */
    scale[Y_PHI] = DOSE_TWO_PI;
    scale[Y_OMEGA] = omega;
    scale[Y_X] = p->plunger_stroke;
    scale[Y_V] = plunger_speed > 0.0 ? plunger_speed : p->plunger_stroke;
    scale[Y_P_POW] = pressure;
    scale[Y_P_DISP] = pressure;
    scale[Y_V_OUT] = d->v_geometric;
    scale[Y_V_IN] = d->v_geometric;
    scale[Y_E_MOTOR] = d->v_geometric * pressure;
}

const model_drive_t dose_drive_hydraulic = {
    N_STATES, N_ROOTS, pack, unpack, rhs, dose_hydraulic_jacobian, roots, root_directions,
    begin_segment, on_roots, sample, initial_state, state_scales,
};

/* quiet_sign has room for every root function (a C99 compile-time check) */
typedef char hydraulic_roots_fit[N_ROOTS <= MODEL_MAX_ROOTS ? 1 : -1];

/* The cam drive (D = 0): motor -> gearbox -> cam -> follower. The plunger follows the cam law
 * kinematically; the shaft equation carries the follower's inertia (docs/model.md section 5, "Cam drive").
 * Each cam phase is one segment of the integration: the law's pieces and the friction's sign are
 * frozen for the segment, and phase boundaries are events where the integrator restarts. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "constants.h"
#include "model/drives/cam.h"
#include "model/drives/cam_table.h"
#include "model/elements.h"
#include "model/hook_context.h"
#include "model/rules.h"

enum {
    CY_PHI = CAM_PHI,
    CY_OMEGA = CAM_OMEGA,
    CY_P_DISP = CAM_P_DISP,
    CY_V_OUT = CAM_V_OUT,
    CY_V_IN = CAM_V_IN,
    CY_E_MOTOR = CAM_E_MOTOR,
    CY_N_STATES = CAM_N_STATES
};

enum {
    CR_VALVE_OUT,   /* p_disp - p_press */
    CR_VALVE_IN,    /* p_supply - p_disp */
    CR_CAVITATION,  /* p_disp below the vapour pressure */
    CR_PHASE_END,   /* turning forward: phi reaches the end of the phase */
    CR_PHASE_BEGIN, /* turning backward: phi falls to the start of the phase */
    CR_CYCLE_END,   /* dose_run_cycle: one revolution done */
    CR_HALT,        /* turning: omega passes zero by atol_omega against its direction */
    CR_BREAKAWAY,   /* at rest: the torque on the shaft exceeds what static friction holds */
    CR_N_ROOTS
};

static const int cam_root_directions[CR_N_ROOTS] = {0, 0, -1, +1, -1, +1, -1, +1};

int dose_cam_profile(const dose_model_t *m, double phi, double s[3])
{
    const cam_params_t *cp = cam_params(m);
    const cam_data_t *cd = cam_data(m);
    const model_params_t *p = &m->params;
    if ((int)cp->law == CAM_USER && m->cam_hook != NULL) {
        double phi_rev = phi - DOSE_TWO_PI * floor(phi / DOSE_TWO_PI);
        if (m->cam_hook(phi_rev, s, m->cam_user) != 0)
            return dose_model_fail(m, DOSE_ECALLBACK, "cam hook failed at phi = %g rad", phi_rev);
        if (!isfinite(s[0]) || !isfinite(s[1]) || !isfinite(s[2]))
            return dose_model_fail(m, DOSE_ECALLBACK, "cam hook returned a non-finite value at phi = %g rad", phi_rev);
        return 0;
    }
    if (dose_cam_uses_table(m)) {
        dose_cam_table_lift(m, phi, s, NULL);
        return 0;
    }
    int phase = cd->phase;
    double tau = (phi - cd->phase_start_abs) / cd->phase_length[phase];
    if (!(tau >= 0.0 && tau <= 1.0)) /* outside the segment's phase (rarely: a stage past its end) */
        tau = dose_cam_phase_at(m, phi, &phase);
    dose_cam_phase_profile((int)cp->law, phase, p->plunger_stroke, cd->phase_length[phase], tau, s);
    return 0;
}

/* The segment entered its phase at the phase's start (turning forward) or its end (turning
 * backward), and its state may lie an ulp outside on that side: dose_cam_locate_phase takes a state
 * within a few ulps of a boundary for the phase it turns into. There tau is held to the
 * phase: the law continued past its end turns back, at tau = -1e-16 a velocity of -1e-46 m/s,
 * which the stiff method's valve slopes (jacobian_elements.c) read as the plunger drawing back (the
 * first step then passed the displaced liquid back through the supply valve, the dose 8e-5
 * short). */
double dose_cam_phase_tau(const dose_model_t *m, double phi)
{
    const cam_data_t *cd = cam_data(m);
    const double tau = (phi - cd->phase_start_abs) / cd->phase_length[cd->phase];
    if (cd->direction > 0 && tau < 0.0) return 0.0;
    if (cd->direction < 0 && tau > 1.0) return 1.0;
    return tau;
}

static int cam_next_phase(const dose_model_t *m, int phase, int step)
{
    const cam_data_t *cd = cam_data(m);
    for (int k = 1; k <= 4; k++) {
        int candidate = ((phase + step * k) % 4 + 4) % 4;
        if (cd->phase_length[candidate] > 0.0) return candidate;
    }
    return phase;
}

/* Past the far end of the segment's phase (where the stages of the step that crosses it, which
 * the phase-end root cuts, evaluate the law) the cam's own law holds: the phase phi falls in, not
 * the segment's polynomial continued. The continued poly7 rises without bound past tau = 1 (the
 * chamber of a rise's last step then saw pressures of 1e10 Pa in its stages, and the step landed
 * 200 tolerances off: bench/README.md, "The cam's outlier cycles"). The segment's friction sign
 * and shaft direction stay frozen: only the lift is the true one. */
double dose_cam_phase_at(const dose_model_t *m, double phi, int *phase)
{
    const cam_data_t *cd = cam_data(m);
    double tau = dose_cam_phase_tau(m, phi);
    *phase = cd->phase;
    if (cd->direction > 0 && tau > 1.0) {
        double start = cd->phase_start_abs + cd->phase_length[cd->phase];
        int k = cam_next_phase(m, cd->phase, +1);
        for (int n = 0; n < 8 && phi - start >= cd->phase_length[k]; n++) {
            start += cd->phase_length[k];
            k = cam_next_phase(m, k, +1);
        }
        *phase = k;
        tau = (phi - start) / cd->phase_length[k];
        return tau < 1.0 ? tau : 1.0; /* more than two turns past: the last phase's end */
    }
    if (cd->direction < 0 && tau < 0.0) {
        int k = cam_next_phase(m, cd->phase, -1);
        double start = cd->phase_start_abs - cd->phase_length[k];
        for (int n = 0; n < 8 && phi < start; n++) {
            k = cam_next_phase(m, k, -1);
            start -= cd->phase_length[k];
        }
        *phase = k;
        tau = (phi - start) / cd->phase_length[k];
        return tau > 0.0 ? tau : 0.0;
    }
    return tau;
}

void dose_cam_locate_phase(dose_model_t *m, double phi, int dir)
{
    cam_data_t *cd = cam_data_mut(m);
    const cam_data_t *d = cd;
    /* the turn counted from the start of the rise (0 but for a table's, cam_table.c) */
    const double base = d->phase_start[CAM_PHASE_RISE];
    double revolution = DOSE_TWO_PI * floor((phi - base) / DOSE_TWO_PI);
    double phi_rev = phi - revolution; /* in [base, base + 2 pi) */
    double eps = 64.0 * 2.2e-16 * fmax(1.0, fabs(phi));
    int phase = CAM_PHASE_RISE;
    for (int k = 0; k < 4; k++) {
        if (d->phase_length[k] <= 0.0) continue;
        if (phi_rev >= d->phase_start[k] && phi_rev < d->phase_start[k] + d->phase_length[k]) phase = k;
    }
    double start = revolution + d->phase_start[phase];
    double end = start + d->phase_length[phase];
    if (dir > 0 && end - phi <= eps) { /* on a boundary, turning forward: the next phase */
        start = end;
        phase = cam_next_phase(m, phase, +1);
    } else if (dir < 0 && phi - start <= eps) {
        phase = cam_next_phase(m, phase, -1);
        start -= d->phase_length[phase];
    }
    cd->phase = phase;
    cd->phase_start_abs = start;
    cd->direction = dir > 0 ? 1 : -1; /* the side the phase is entered from (dose_cam_phase_tau) */
}

/* The integrator's vector: phi, V_out, V_in and E_m from the segment's origin. */
static void cam_pack(const dose_model_t *m, double *y)
{
    const plant_state_t *s = &m->plant, *o = &m->origin;
    y[CY_PHI] = s->phi - o->phi, y[CY_OMEGA] = s->omega, y[CY_P_DISP] = s->p_disp;
    y[CY_V_OUT] = s->v_out - o->v_out, y[CY_V_IN] = s->v_in - o->v_in, y[CY_E_MOTOR] = s->e_motor - o->e_motor;
}

static void cam_unpack(const dose_model_t *m, const double *y, plant_state_t *s)
{
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[CY_PHI], s->omega = y[CY_OMEGA], s->p_disp = y[CY_P_DISP];
    s->v_out = o->v_out + y[CY_V_OUT], s->v_in = o->v_in + y[CY_V_IN], s->e_motor = o->e_motor + y[CY_E_MOTOR];
    s->p_pow = 0.0;
    double lift[3] = {0.0, 0.0, 0.0};
    (void)dose_cam_profile(m, s->phi, lift); /* a failing hook is reported by the right-hand side */
    s->x = lift[0];
    s->v = lift[1] * s->omega;
}

double dose_cam_pressure_angle(const dose_model_t *m, const double lift[3])
{
    const cam_data_t *cd = cam_data(m);
    return atan((lift[1] - cam_params(m)->eccentricity) / (lift[0] + cd->s0));
}

/* F_rest: the follower force without its inertial term. */
static double cam_follower_rest_force(const dose_model_t *m, const double lift[3], double omega, double p_disp)
{
    const cam_data_t *cd = cam_data(m);
    double v = lift[1] * omega;
    double friction = dose_plunger_friction(m, v, 0.0, p_disp) * (double)cd->motion_sign;
    return -dose_plunger_driving_force(m, lift[0], 0.0, p_disp) + friction;
}

/* The shaft at rest (omega = 0): the torque that would turn it forward, static friction left
 * out, and the most that static friction holds against it, |s'| F_fric(0). */
static double cam_rest_torque(const dose_model_t *m, const double lift[3], double p_disp, double *held)
{
    const model_params_t *p = &m->params;
    double drive_torque = m->u * dose_motor_torque(m, 0.0) * p->gear_ratio * p->gear_efficiency;
    *held = fabs(lift[1]) * dose_plunger_breakaway(m, 0.0, p_disp);
    return drive_torque + lift[1] * dose_plunger_driving_force(m, lift[0], 0.0, p_disp);
}

/* What the right-hand side computes on the way that a sample reports too (cam_sample): worked
 * out once per point, so that a sample costs one evaluation of the cam law, the valves and the
 * motor, not two. */
typedef struct cam_terms {
    double lift[3];
    double motor, drive_torque, rest, q_out, q_in;
} cam_terms_t;

#if defined(__GNUC__)
#define CAM_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define CAM_ALWAYS_INLINE inline
#endif

/* The right-hand side of the segment at y, and (terms not NULL) the terms it was made of;
 * inlined into both callers, so that the right-hand side pays nothing for the sample's terms. */
static CAM_ALWAYS_INLINE int cam_evaluate(const dose_model_t *m, const double *y, double *dydt, cam_terms_t *terms)
{
    const cam_data_t *cd = cam_data(m);
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double phi = m->origin.phi + y[CY_PHI], omega = y[CY_OMEGA], p_disp = y[CY_P_DISP];
    double lift[3];
    if (dose_cam_profile(m, phi, lift) != 0) return -1;

    double omega_m = p->gear_ratio * omega;
    double motor = m->u * dose_motor_torque(m, omega_m);
    if (!isfinite(motor)) {
        dose_motor_torque_failed(m, omega_m);
        return -1;
    }
    double drive_torque = motor * p->gear_ratio * p->gear_efficiency;
    double inertial = cd->inertial_mass;
    double sp = lift[1], spp = lift[2];
    double rest = cam_follower_rest_force(m, lift, omega, p_disp);

    dydt[CY_PHI] = omega;
    dydt[CY_OMEGA] =
        cd->stuck
            ? 0.0
            : (drive_torque - sp * inertial * spp * omega * omega - sp * rest - p->shaft_viscous_friction * omega) /
                  (d->inertia + inertial * sp * sp);
    double q_out, q_in;
    dose_dispenser_valve_flows(m, p_disp, &q_out, &q_in);
    dydt[CY_P_DISP] = (d->A2 * sp * omega - q_out + q_in) /
                      (d->K2 * (p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - lift[0])));
    dydt[CY_V_OUT] = q_out;
    dydt[CY_V_IN] = q_in;
    dydt[CY_E_MOTOR] = motor * omega_m;
    if (terms != NULL) {
        memcpy(terms->lift, lift, sizeof lift);
        terms->motor = motor, terms->drive_torque = drive_torque, terms->rest = rest;
        terms->q_out = q_out, terms->q_in = q_in;
    }
    return 0;
}

static int cam_rhs(double t, const double *y, double *dydt, void *user)
{
    if (cam_evaluate(user, y, dydt, NULL) != 0) return dose_hook_failed_at(user, t, DOSE_HOOK_AT_STAGE);
    return 0;
}

static int cam_roots(double t, const double *y, double *g, void *user)
{
    const dose_model_t *m = user;
    const cam_data_t *cd = cam_data(m);
    const model_params_t *p = &m->params;
    double phase_end = cd->phase_start_abs + cd->phase_length[cd->phase];
    g[CR_VALVE_OUT] = dose_quiet_or_live(m, CR_VALVE_OUT, y[CY_P_DISP] - p->delivery_pressure);
    g[CR_VALVE_IN] = dose_quiet_or_live(m, CR_VALVE_IN, p->supply_pressure - y[CY_P_DISP]);
    g[CR_CAVITATION] = dose_quiet_or_live(m, CR_CAVITATION, y[CY_P_DISP] - p->vapor_pressure);
    /* the angles from the segment's origin, as the integrator carries phi */
    const double phi0 = m->origin.phi;
    g[CR_PHASE_END] = cd->direction > 0 ? y[CY_PHI] - (phase_end - phi0) : -1.0;
    g[CR_PHASE_BEGIN] = cd->direction < 0 ? y[CY_PHI] - (cd->phase_start_abs - phi0) : 1.0;
    g[CR_CYCLE_END] = cd->cycle ? y[CY_PHI] - (cd->phi_cycle_end - phi0) : -1.0;
    /* The shaft comes to rest where omega passes zero, but only beyond its absolute tolerance
     * counts: after a breakaway omega starts from 0 with a barely positive acceleration, and
     * the integrator's omega is 0 within atol_omega, of either sign (as the plunger's halts,
     * docs/model.md section 6, "Events"). */
    g[CR_HALT] = cd->stuck ? 1.0 : m->thresholds.speed + (double)cd->direction * y[CY_OMEGA];
    g[CR_BREAKAWAY] = -1.0;
    if (cd->stuck) {
        double lift[3], held;
        if (dose_cam_profile(m, m->origin.phi + y[CY_PHI], lift) != 0)
            return dose_hook_failed_at(m, t, DOSE_HOOK_AT_ROOTS);
        g[CR_BREAKAWAY] = fabs(cam_rest_torque(m, lift, y[CY_P_DISP], &held)) - held;
    }
    return 0;
}

/* The plunger moves forward in the rise and back in the return, for every law (a user law must
 * rise monotonically in the rise phase and fall in the return phase). */
static int cam_motion_sign(const dose_model_t *m)
{
    const cam_data_t *cd = cam_data(m);
    if (cd->phase == CAM_PHASE_RISE) return 1;
    if (cd->phase == CAM_PHASE_RETURN) return -1;
    return 0;
}

static int cam_mode_of_motion(const dose_model_t *m, int v_sign)
{
    const cam_data_t *cd = cam_data(m);
    if (cd->stuck && v_sign != 0) return DOSE_MODE_STUCK;
    if (v_sign > 0) return DOSE_MODE_SLIDE_FWD;
    if (v_sign < 0) return DOSE_MODE_SLIDE_BWD;
    return m->plant.x >= 0.5 * m->params.plunger_stroke ? DOSE_MODE_AT_TOP : DOSE_MODE_AT_BOTTOM;
}

static void cam_track_rise(dose_model_t *m)
{
    cam_data_t *cd = cam_data_mut(m);
    int in_rise = cd->phase == CAM_PHASE_RISE;
    if (cd->in_rise && !in_rise) cd->rise_time += m->t - cd->t_rise_start;
    if (!cd->in_rise && in_rise) cd->t_rise_start = m->t;
    cd->in_rise = in_rise;
}

/* At rest the shaft stays if static friction holds the torque on it, else it turns the way the
 * torque does (the plunger's rule at a halt, docs/model.md section 5, "The shaft at rest", on the shaft
 * the follower turns); turning, the way it turns. */
static void cam_settle(dose_model_t *m)
{
    cam_data_t *cd = cam_data_mut(m);
    double lift[3], held, torque;
    cd->stuck = 0;
    if (m->plant.omega > 0.0) cd->direction = 1;
    if (m->plant.omega < 0.0) cd->direction = -1;
    /* (a failing hook is reported by the right-hand side) */
    if (m->plant.omega != 0.0 || dose_cam_profile(m, m->plant.phi, lift) != 0) return;
    torque = cam_rest_torque(m, lift, m->plant.p_disp, &held);
    if (fabs(torque) <= held)
        cd->stuck = 1;
    else if (torque != 0.0)
        cd->direction = torque > 0.0 ? 1 : -1;
}

static void cam_begin_segment(dose_model_t *m)
{
    cam_data_t *cd = cam_data_mut(m);
    memset(m->quiet_sign, 0, sizeof m->quiet_sign);
    cam_settle(m);
    cd->motion_sign = cam_motion_sign(m) * cd->direction;
    double y[CY_N_STATES];
    cam_pack(m, y);
    cam_unpack(m, y, &m->plant); /* x and v of the phase now frozen */
    m->mode = cam_mode_of_motion(m, cd->motion_sign);
    cam_track_rise(m);
}

static int cam_on_roots(dose_model_t *m, const int *which)
{
    cam_data_t *cd = cam_data_mut(m);
    /* Valve switches are located (the observer sees the exact instant) but need no restart: the
     * right-hand side is continuous there. Each reports its first crossing in a segment only:
     * the explicit method's chatter around a closing valve is not a switch (docs/model.md). */
    int restart = 0, sensed = 0;
    static const int quiet_after_firing[] = {CR_VALVE_OUT, CR_VALVE_IN, CR_CAVITATION};
    dose_silence_fired(m, which, quiet_after_firing, sizeof quiet_after_firing / sizeof quiet_after_firing[0]);
    if (which[CR_CAVITATION]) sensed |= DOSE_SENSOR_CAVITATION;
    if (which[CR_PHASE_END] && cd->direction > 0) {
        cd->phase_start_abs += cd->phase_length[cd->phase];
        cd->phase = cam_next_phase(m, cd->phase, +1);
        restart = 1;
    } else if (which[CR_PHASE_BEGIN] && cd->direction < 0) {
        cd->phase = cam_next_phase(m, cd->phase, -1);
        cd->phase_start_abs -= cd->phase_length[cd->phase];
        restart = 1;
    }
    if (which[CR_HALT] && !cd->stuck) {
        m->plant.omega = 0.0;
        restart = 1;
    }
    if (which[CR_BREAKAWAY] && cd->stuck) restart = 1;
    if (which[CR_CYCLE_END] && cd->cycle) {
        sensed |= DOSE_SENSOR_REVOLUTION;
        restart = 1;
    }
    if (restart) cam_begin_segment(m);
    return (restart ? DOSE_SEGMENT_RESTART : 0) | sensed;
}

static void cam_sample(const dose_model_t *m, const double *y, dose_sample_t *s)
{
    const cam_data_t *cd = cam_data(m);
    const model_params_t *p = &m->params;
    double dydt[CY_N_STATES];
    cam_terms_t terms;
    /* every member is set here (no memset first: thousands of samples per cycle at 1e-4 s); the
     * ones the cam drive does not have are 0, and so are the derived ones if the law fails */
    s->size = sizeof *s;
    s->mode = m->mode;
    s->t = dose_model_time(m);
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[CY_PHI], s->omega = y[CY_OMEGA], s->p_disp = y[CY_P_DISP];
    s->p_pow = 0.0, s->p7 = 0.0, s->p8 = p->dispenser_overflow_pressure;
    s->v_out = o->v_out + y[CY_V_OUT], s->v_in = o->v_in + y[CY_V_IN], s->e_motor = o->e_motor + y[CY_E_MOTOR];
    s->u = m->u;
    s->q_unload = 0.0, s->q_relief = 0.0;
    if (cam_evaluate(m, y, dydt, &terms) != 0) {
        s->x = s->v = s->q_delivery = s->q_supply = 0.0;
        s->motor_torque = s->drive_torque = s->load_torque = s->pressure_angle = 0.0;
        return;
    }
    const double *lift = terms.lift;
    s->x = lift[0];
    s->v = lift[1] * y[CY_OMEGA];
    s->q_delivery = terms.q_out, s->q_supply = terms.q_in;
    s->motor_torque = terms.motor;
    s->drive_torque = terms.drive_torque;
    double accel = lift[2] * y[CY_OMEGA] * y[CY_OMEGA] + lift[1] * dydt[CY_OMEGA];
    double follower = cd->inertial_mass * accel + terms.rest;
    /* held at rest, static friction takes whatever value balances the drive */
    s->load_torque = cd->stuck ? s->drive_torque : follower * lift[1];
    s->pressure_angle = dose_cam_pressure_angle(m, lift);
}

static void cam_initial_state(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    memset(&m->plant, 0, sizeof m->plant);
    m->plant.phi = cam_data(m)->phase_start[CAM_PHASE_RISE]; /* the lowest point: 0 but for a table */
    m->plant.omega = p->motor_sync_speed / p->gear_ratio;
    m->plant.p_disp = p->supply_pressure;
    dose_cam_locate_phase(m, m->plant.phi, +1);
    cam_begin_segment(m);
}

static void cam_state_scales(const dose_model_t *m, double *scale)
{
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double pressure = fmax(p->delivery_pressure, p->supply_pressure);
    scale[CY_PHI] = DOSE_TWO_PI;
    scale[CY_OMEGA] = p->motor_sync_speed / p->gear_ratio;
    scale[CY_P_DISP] = pressure;
    scale[CY_V_OUT] = d->v_geometric;
    scale[CY_V_IN] = d->v_geometric;
    scale[CY_E_MOTOR] = d->v_geometric * pressure;
}

/* ---- parameters, derived constants, rules, state, figures --------------------------------- */

/* The four angles may miss 2*pi by CAM_TURN_TOLERANCE (angles typed to five or six digits:
 * 3.14159 + 3.14159); beyond the old 1e-9 they are scaled to close the turn exactly, so that the
 * shares of the turn are kept and nothing depends on how pi was written. */
#define CAM_TURN_TOLERANCE 1e-4
#define CAM_TURN_EXACT 1e-9

static void cam_derive(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    const cam_params_t *cp = cam_params(m);
    cam_data_t *cd = cam_data_mut(m);
    const double lengths[4] = {cp->rise, cp->dwell_top, cp->return_angle, cp->dwell_bottom};
    double sum = lengths[0] + lengths[1] + lengths[2] + lengths[3];
    double scale = sum > 0.0 && fabs(sum - DOSE_TWO_PI) > CAM_TURN_EXACT * DOSE_TWO_PI ? DOSE_TWO_PI / sum : 1.0;
    double start = 0.0;
    for (int k = 0; k < 4; k++) {
        cd->phase_start[k] = start;
        cd->phase_length[k] = scale == 1.0 ? lengths[k] : lengths[k] * scale;
        start += cd->phase_length[k];
    }
    if (dose_cam_uses_table(m)) dose_cam_table_phases(m, cd->phase_start, cd->phase_length);
    double r2 = cp->base_radius * cp->base_radius - cp->eccentricity * cp->eccentricity;
    cd->s0 = r2 > 0.0 ? sqrt(r2) : 0.0;
    cd->inertial_mass = p->plunger_mass / (1.0 - cp->friction);
}

static void cam_validate(const dose_model_t *m, dose_rule_report_t *r)
{
    const cam_params_t *cp = cam_params(m);
    double sum = cp->rise + cp->dwell_top + cp->return_angle + cp->dwell_bottom;
    if (!(fabs(sum - DOSE_TWO_PI) <= CAM_TURN_TOLERANCE * DOSE_TWO_PI))
        dose_rule_broken(r,
                         "cam.rise + cam.dwell_top + cam.return + cam.dwell_bottom = %.12g: must be 2*pi to within "
                         "%g (%g + %g + %g + %g)",
                         sum, CAM_TURN_TOLERANCE * DOSE_TWO_PI, cp->rise, cp->dwell_top, cp->return_angle,
                         cp->dwell_bottom);
    if (!(fabs(cp->eccentricity) < cp->base_radius))
        dose_rule_broken(r, "cam.eccentricity = %g: its magnitude must be smaller than cam.base_radius (%g)",
                         cp->eccentricity, cp->base_radius);
    if ((int)cp->law == CAM_USER && m->cam_hook == NULL)
        dose_rule_broken(r, "cam.law = user: needs a cam hook (dose_set_cam)");
    dose_cam_table_validate(m, r);
}

/* x, v and the mode follow from phi and omega through the cam law: nothing more to check. */
static int cam_check_state(const dose_model_t *m, const dose_state_t *s)
{
    (void)m, (void)s;
    return DOSE_OK;
}

static void cam_apply_state(dose_model_t *m, const dose_state_t *s)
{
    dose_cam_locate_phase(m, s->phi, s->omega >= 0.0 ? 1 : -1);
    cam_begin_segment(m);
}

static void cam_begin_run(dose_model_t *m, int cycle)
{
    cam_data_t *cd = cam_data_mut(m);
    cd->in_rise = 0, cd->t_rise_start = 0.0, cd->rise_time = 0.0, cd->phi_cycle_end = 0.0;
    cd->cycle = cycle;
    if (cycle) cd->phi_cycle_end = m->plant.phi + DOSE_TWO_PI;
}

static double cam_tracked_pressure_angle(const dose_model_t *m, const plant_state_t *s)
{
    double lift[3];
    return dose_cam_profile(m, s->phi, lift) == 0 ? fabs(dose_cam_pressure_angle(m, lift)) : -HUGE_VAL;
}

/* The delivery stroke of a cam cycle: the time spent in the rise. */
static double cam_forward_duration(const dose_model_t *m, double t_start)
{
    (void)t_start;
    const cam_data_t *cd = cam_data(m);
    return cd->rise_time + (cd->in_rise ? m->t - cd->t_rise_start : 0.0);
}

#define AT(field) offsetof(cam_params_t, field)
#define INF DOSE_PARAM_INF
static const char *const law_labels[] = {"poly7", "poly5", "cycloidal", "harmonic", "user", "table"};

static const dose_param_entry_t cam_entries[] = {
    {"cam.law", "", "cam law: 0 poly7, 1 poly5, 2 cycloidal, 3 harmonic, 4 user hook, 5 table", AT(law), 0.0, 0, 5,
     DOSE_PARAM_ENUM, law_labels, 6},
    {"cam.rise", "rad", "cam angle of the rise (delivery stroke; at least 1e-3 rad)", AT(rise), DOSE_PI, 1e-3, 2 * DOSE_PI,
     DOSE_PARAM_REAL, NULL, 0},
    {"cam.dwell_top", "rad", "cam angle of the dwell at the top", AT(dwell_top), 0.0, 0, 2 * DOSE_PI, DOSE_PARAM_REAL,
     NULL, 0},
    {"cam.return", "rad", "cam angle of the return (intake stroke; at least 1e-3 rad)", AT(return_angle), DOSE_PI, 1e-3,
     2 * DOSE_PI, DOSE_PARAM_REAL, NULL, 0},
    {"cam.dwell_bottom", "rad", "cam angle of the dwell at the bottom", AT(dwell_bottom), 0.0, 0, 2 * DOSE_PI,
     DOSE_PARAM_REAL, NULL, 0},
    {"cam.base_radius", "m", "base-circle radius R0 of the cam (1e-4..10 m)", AT(base_radius), 0.04, 1e-4, 10,
     DOSE_PARAM_REAL, NULL, 0},
    {"cam.eccentricity", "m", "eccentricity e of the follower (at most 10 m either way)", AT(eccentricity), 0.0, -10, 10,
     DOSE_PARAM_REAL, NULL, 0},
    {"cam.friction", "1", "friction coefficient f at the cam contact", AT(friction), 0.05, 0, 1,
     DOSE_PARAM_REAL | DOSE_PARAM_MAX_OPEN, NULL, 0},
};
#undef AT
#undef INF

static const dose_param_section_t cam_sections[] = {
    {"liquid.vapor_pressure", cam_entries, (int)(sizeof cam_entries / sizeof cam_entries[0])},
};

/* where the cam drive's design differs from the shared defaults (the hydraulic drive's) */
static const dose_param_default_entry_t cam_defaults[] = {
    {"gear.ratio", 15.0},  {"gear.efficiency", 0.9}, {"shaft.inertia", 0.02},
    {"plunger.mass", 0.8}, {"spring.rate", 2000.0},  {"spring.preload", 0.010},
};

const dose_drive_t dose_drive_cam = {
    .name = "cam",
    .description = "motor and gearbox turn a cam; its follower moves the plunger by the cam law",
    .reports = DOSE_REPORTS_SHAFT | DOSE_REPORTS_CAM,
    .param_sections = cam_sections,
    .nsections = 1,
    .params_size = sizeof(cam_params_t),
    .defaults = cam_defaults,
    .ndefaults = (int)(sizeof cam_defaults / sizeof cam_defaults[0]),
    .data_size = sizeof(cam_data_t),
    .n_states = CY_N_STATES,
    .n_roots = CR_N_ROOTS,
    .root_directions = cam_root_directions,
    .pressure_state = CY_P_DISP,
    .speed_state = CY_OMEGA,
    .derive = cam_derive,
    .validate = cam_validate,
    .initial_state = cam_initial_state,
    .check_state = cam_check_state,
    .apply_state = cam_apply_state,
    .state_scales = cam_state_scales,
    .pack = cam_pack,
    .unpack = cam_unpack,
    .rhs = cam_rhs,
    .jacobian = dose_cam_jacobian,
    .roots = cam_roots,
    .begin_run = cam_begin_run,
    .begin_segment = cam_begin_segment,
    .on_roots = cam_on_roots,
    .sample = cam_sample,
    .pressure_angle = cam_tracked_pressure_angle,
    .forward_duration = cam_forward_duration,
    /* the run's members close cam_data_t (cam.h): from whether it is a cycle on */
    .run_data_offset = offsetof(cam_data_t, cycle),
    .run_data_size = sizeof(cam_data_t) - offsetof(cam_data_t, cycle),
};

/* cam_sample sets every member of dose_sample_t: q_relief is its last, and it has no padding (a
 * C99 compile-time check; a member added to dose_sample_t must be set there) */
typedef char cam_sample_complete[offsetof(dose_sample_t, q_relief) + sizeof(double) == sizeof(dose_sample_t) &&
                                         offsetof(dose_sample_t, t) == sizeof(uint32_t) + sizeof(int)
                                     ? 1
                                     : -1];

/* quiet_sign has room for every root function (a C99 compile-time check) */
typedef char cam_roots_fit[CR_N_ROOTS <= DOSE_MODEL_MAX_ROOTS ? 1 : -1];

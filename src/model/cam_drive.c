/* The cam drive (D = 0): motor -> gearbox -> cam -> follower. The plunger follows the cam law
 * kinematically; the shaft equation carries the follower's inertia (docs/model.md, "Cam drive").
 * Each cam phase is one segment of the integration: the law's pieces and the friction's sign are
 * frozen for the segment, and phase boundaries are events where the integrator restarts. */
#include <math.h>
#include <string.h>

#include "constants.h"
#include "model/cam_law.h"
#include "model/elements.h"
#include "model/model_internal.h"


enum {
    Y_PHI = CAM_PHI, Y_OMEGA = CAM_OMEGA, Y_P_DISP = CAM_P_DISP, Y_V_OUT = CAM_V_OUT,
    Y_V_IN = CAM_V_IN, Y_E_MOTOR = CAM_E_MOTOR, N_STATES = CAM_N_STATES
};

enum {
    R_VALVE_OUT,   /* p_disp - p_press */
    R_VALVE_IN,    /* p_supply - p_disp */
    R_CAVITATION,  /* p_disp below the vapour pressure */
    R_PHASE_END,   /* turning forward: phi reaches the end of the phase */
    R_PHASE_BEGIN, /* turning backward: phi falls to the start of the phase */
    R_CYCLE_END,   /* dose_run_cycle: one revolution done */
    R_HALT,        /* turning: omega passes zero by atol_omega against its direction */
    R_BREAKAWAY,   /* at rest: the torque on the shaft exceeds what static friction holds */
    N_ROOTS
};

static const int root_directions[N_ROOTS] = {0, 0, -1, +1, -1, +1, -1, +1};

int dose_cam_profile(const dose_model_t *m, double phi, double s[3])
{
    const model_params_t *p = &m->params;
    if ((int)p->cam_law == CAM_USER && m->cam_hook != NULL) {
        double phi_rev = phi - DOSE_TWO_PI * floor(phi / DOSE_TWO_PI);
        if (m->cam_hook(phi_rev, s, m->cam_user) != 0)
            return dose_model_fail(m, DOSE_ECALLBACK, "cam hook failed at phi = %g rad", phi_rev);
        if (!isfinite(s[0]) || !isfinite(s[1]) || !isfinite(s[2]))
            return dose_model_fail(m, DOSE_ECALLBACK, "cam hook returned a non-finite value at phi = %g rad", phi_rev);
        return 0;
    }
    dose_cam_phase_profile((int)p->cam_law, m->cam_phase, p->plunger_stroke, m->derived.phase_length[m->cam_phase],
                      dose_cam_phase_tau(m, phi), s);
    return 0;
}

/* The segment entered its phase at the phase's start (turning forward) or its end (turning
 * backward), and its state may lie an ulp outside on that side: dose_cam_locate_phase takes a state
 * within a few ulps of a boundary for the phase it turns into. There tau is held to the
 * phase: the law continued past its end turns back, at tau = -1e-16 a velocity of -1e-46 m/s,
 * which the stiff method's valve slopes (jacobian.c) read as the plunger drawing back (the
 * first step then passed the displaced liquid back through the supply valve, the dose 8e-5
 * short). Past the far end the law is continued: the stages of the step that crosses it, which
 * the phase-end root cuts. */
double dose_cam_phase_tau(const dose_model_t *m, double phi)
{
    const double tau = (phi - m->cam_phase_start) / m->derived.phase_length[m->cam_phase];
    if (m->cam_direction > 0 && tau < 0.0) return 0.0;
    if (m->cam_direction < 0 && tau > 1.0) return 1.0;
    return tau;
}

static int next_phase(const dose_model_t *m, int phase, int step)
{
    for (int k = 1; k <= 4; k++) {
        int candidate = ((phase + step * k) % 4 + 4) % 4;
        if (m->derived.phase_length[candidate] > 0.0) return candidate;
    }
    return phase;
}

void dose_cam_locate_phase(dose_model_t *m, double phi, int dir)
{
    const model_derived_t *d = &m->derived;
    double revolution = DOSE_TWO_PI * floor(phi / DOSE_TWO_PI);
    double phi_rev = phi - revolution;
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
        phase = next_phase(m, phase, +1);
    } else if (dir < 0 && phi - start <= eps) {
        phase = next_phase(m, phase, -1);
        start -= d->phase_length[phase];
    }
    m->cam_phase = phase;
    m->cam_phase_start = start;
    m->cam_direction = dir > 0 ? 1 : -1; /* the side the phase is entered from (dose_cam_phase_tau) */
}

/* The integrator's vector: phi, V_out, V_in and E_m from the segment's origin. */
static void pack(const dose_model_t *m, double *y)
{
    const plant_state_t *s = &m->x, *o = &m->origin;
    y[Y_PHI] = s->phi - o->phi, y[Y_OMEGA] = s->omega, y[Y_P_DISP] = s->p_disp;
    y[Y_V_OUT] = s->v_out - o->v_out, y[Y_V_IN] = s->v_in - o->v_in, y[Y_E_MOTOR] = s->e_motor - o->e_motor;
}

static void unpack(dose_model_t *m, const double *y)
{
    plant_state_t *s = &m->x;
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[Y_PHI], s->omega = y[Y_OMEGA], s->p_disp = y[Y_P_DISP];
    s->v_out = o->v_out + y[Y_V_OUT], s->v_in = o->v_in + y[Y_V_IN], s->e_motor = o->e_motor + y[Y_E_MOTOR];
    s->p_pow = 0.0;
    double lift[3] = {0.0, 0.0, 0.0};
    (void)dose_cam_profile(m, s->phi, lift); /* a failing hook is reported by the right-hand side */
    s->x = lift[0];
    s->v = lift[1] * s->omega;
}

double dose_cam_pressure_angle(const dose_model_t *m, const double lift[3])
{
    return atan((lift[1] - m->params.cam_eccentricity) / (lift[0] + m->derived.cam_s0));
}

/* F_rest: the follower force without its inertial term. */
static double follower_rest_force(const dose_model_t *m, const double lift[3], double omega, double p_disp)
{
    double v = lift[1] * omega;
    double friction = dose_plunger_friction(m, v, 0.0, p_disp) * (double)m->cam_motion_sign;
    return -dose_plunger_driving_force(m, lift[0], 0.0, p_disp) + friction;
}

/* The shaft at rest (omega = 0): the torque that would turn it forward, static friction left
 * out, and the most that static friction holds against it, |s'| F_fric(0). */
static double rest_torque(const dose_model_t *m, const double lift[3], double p_disp, double *held)
{
    const model_params_t *p = &m->params;
    double drive_torque = m->u * dose_motor_torque(m, 0.0) * p->gear_ratio * p->gear_efficiency;
    *held = fabs(lift[1]) * dose_plunger_breakaway(m, 0.0, p_disp);
    return drive_torque + lift[1] * dose_plunger_driving_force(m, lift[0], 0.0, p_disp);
}

static int rhs(double t, const double *y, double *dydt, void *user)
{
    (void)t;
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double phi = m->origin.phi + y[Y_PHI], omega = y[Y_OMEGA], p_disp = y[Y_P_DISP];
    double lift[3];
    if (dose_cam_profile(m, phi, lift) != 0) return -1;

    double omega_m = p->gear_ratio * omega;
    double motor = m->u * dose_motor_torque(m, omega_m);
    if (!isfinite(motor)) {
        dose_model_fail(m, DOSE_ECALLBACK, "motor hook returned a non-finite torque at motor speed %g rad/s", omega_m);
        return -1;
    }
    double drive_torque = motor * p->gear_ratio * p->gear_efficiency;
    double inertial = d->cam_inertial_mass;
    double sp = lift[1], spp = lift[2];
    double rest = follower_rest_force(m, lift, omega, p_disp);

    dydt[Y_PHI] = omega;
    dydt[Y_OMEGA] = m->cam_stuck ? 0.0
                                 : (drive_torque - sp * inertial * spp * omega * omega - sp * rest -
                                    p->shaft_viscous_friction * omega) /
                                       (d->inertia + inertial * sp * sp);
    double q_out, q_in;
    dose_dispenser_valve_flows(m, p_disp, &q_out, &q_in);
    dydt[Y_P_DISP] = (d->A2 * sp * omega - q_out + q_in) /
                     (d->K2 * (p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - lift[0])));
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
    double phase_end = m->cam_phase_start + m->derived.phase_length[m->cam_phase];
    g[R_VALVE_OUT] = quiet_or_live(m, R_VALVE_OUT, y[Y_P_DISP] - p->delivery_pressure);
    g[R_VALVE_IN] = quiet_or_live(m, R_VALVE_IN, p->supply_pressure - y[Y_P_DISP]);
    g[R_CAVITATION] = quiet_or_live(m, R_CAVITATION, y[Y_P_DISP] - p->vapor_pressure);
    /* the angles from the segment's origin, as the integrator carries phi */
    const double phi0 = m->origin.phi;
    g[R_PHASE_END] = m->cam_direction > 0 ? y[Y_PHI] - (phase_end - phi0) : -1.0;
    g[R_PHASE_BEGIN] = m->cam_direction < 0 ? y[Y_PHI] - (m->cam_phase_start - phi0) : 1.0;
    g[R_CYCLE_END] = m->run.control == CONTROL_CYCLE ? y[Y_PHI] - (m->run.phi_cycle_end - phi0) : -1.0;
    /* The shaft comes to rest where omega passes zero, but only beyond its absolute tolerance
     * counts: after a breakaway omega starts from 0 with a barely positive acceleration, and
     * the integrator's omega is 0 within atol_omega, of either sign (as the plunger's halts,
     * docs/model.md, "Events"). */
    g[R_HALT] = m->cam_stuck ? 1.0 : m->velocity_atol + (double)m->cam_direction * y[Y_OMEGA];
    g[R_BREAKAWAY] = -1.0;
    if (m->cam_stuck) {
        double lift[3], held;
        if (dose_cam_profile(m, m->origin.phi + y[Y_PHI], lift) != 0) return -1;
        g[R_BREAKAWAY] = fabs(rest_torque(m, lift, y[Y_P_DISP], &held)) - held;
    }
    return 0;
}

/* The plunger moves forward in the rise and back in the return, for every law (a user law must
 * rise monotonically in the rise phase and fall in the return phase). */
static int motion_sign(const dose_model_t *m)
{
    if (m->cam_phase == CAM_PHASE_RISE) return 1;
    if (m->cam_phase == CAM_PHASE_RETURN) return -1;
    return 0;
}

static int mode_of_motion(const dose_model_t *m, int v_sign)
{
    if (m->cam_stuck && v_sign != 0) return DOSE_MODE_STUCK;
    if (v_sign > 0) return DOSE_MODE_SLIDE_FWD;
    if (v_sign < 0) return DOSE_MODE_SLIDE_BWD;
    return m->x.x >= 0.5 * m->params.plunger_stroke ? DOSE_MODE_AT_TOP : DOSE_MODE_AT_BOTTOM;
}

static void track_rise(dose_model_t *m)
{
    run_context_t *run = &m->run;
    int in_rise = m->cam_phase == CAM_PHASE_RISE;
    if (run->in_rise && !in_rise) run->rise_time += m->t - run->t_rise_start;
    if (!run->in_rise && in_rise) run->t_rise_start = m->t;
    run->in_rise = in_rise;
}

/* At rest the shaft stays if static friction holds the torque on it, else it turns the way the
 * torque does (the plunger's rule at a halt, MODEL.md section 4, on the shaft the follower
 * turns); turning, the way it turns. */
static void settle(dose_model_t *m)
{
    double lift[3], held, torque;
    m->cam_stuck = 0;
    if (m->x.omega > 0.0) m->cam_direction = 1;
    if (m->x.omega < 0.0) m->cam_direction = -1;
    /* (a failing hook is reported by the right-hand side) */
    if (m->x.omega != 0.0 || dose_cam_profile(m, m->x.phi, lift) != 0) return;
    torque = rest_torque(m, lift, m->x.p_disp, &held);
    if (fabs(torque) <= held) m->cam_stuck = 1;
    else if (torque != 0.0) m->cam_direction = torque > 0.0 ? 1 : -1;
}

static void begin_segment(dose_model_t *m)
{
    memset(m->quiet_sign, 0, sizeof m->quiet_sign);
    settle(m);
    m->cam_motion_sign = motion_sign(m) * m->cam_direction;
    double y[N_STATES];
    pack(m, y);
    unpack(m, y); /* x and v of the phase now frozen */
    m->mode = mode_of_motion(m, m->cam_motion_sign);
    track_rise(m);
}

static int on_roots(dose_model_t *m, const int *which)
{
    /* Valve switches are located (the observer sees the exact instant) but need no restart: the
     * right-hand side is continuous there. Each reports its first crossing in a segment only:
     * the explicit method's chatter around a closing valve is not a switch (docs/model.md). */
    int restart = 0;
    static const int quiet_after_firing[] = {R_VALVE_OUT, R_VALVE_IN, R_CAVITATION};
    silence_fired(m, which, quiet_after_firing, sizeof quiet_after_firing / sizeof quiet_after_firing[0]);
    if (which[R_CAVITATION]) m->run.flags |= DOSE_FLAG_CAVITATION;
    if (which[R_PHASE_END] && m->cam_direction > 0) {
        m->cam_phase_start += m->derived.phase_length[m->cam_phase];
        m->cam_phase = next_phase(m, m->cam_phase, +1);
        restart = 1;
    } else if (which[R_PHASE_BEGIN] && m->cam_direction < 0) {
        m->cam_phase = next_phase(m, m->cam_phase, -1);
        m->cam_phase_start -= m->derived.phase_length[m->cam_phase];
        restart = 1;
    }
    if (which[R_HALT] && !m->cam_stuck) {
        m->x.omega = 0.0;
        restart = 1;
    }
    if (which[R_BREAKAWAY] && m->cam_stuck) restart = 1;
    if (which[R_CYCLE_END] && m->run.control == CONTROL_CYCLE) {
        m->run.cycle_done = 1;
        restart = 1;
    }
    if (restart) begin_segment(m);
    return restart;
}

static void sample(const dose_model_t *m, const double *y, dose_sample_t *s)
{
    const model_params_t *p = &m->params;
    double lift[3] = {0.0, 0.0, 0.0}, dydt[N_STATES];
    memset(s, 0, sizeof *s);
    s->size = sizeof *s;
    s->mode = m->mode;
    s->t = m->t;
    const plant_state_t *o = &m->origin;
    s->phi = o->phi + y[Y_PHI], s->omega = y[Y_OMEGA], s->p_disp = y[Y_P_DISP];
    s->p8 = p->dispenser_overflow_pressure;
    s->v_out = o->v_out + y[Y_V_OUT], s->v_in = o->v_in + y[Y_V_IN], s->e_motor = o->e_motor + y[Y_E_MOTOR];
    s->u = m->u;
    if (dose_cam_profile(m, s->phi, lift) != 0 || rhs(m->t, y, dydt, (void *)(uintptr_t)m) != 0) return;
    s->x = lift[0];
    s->v = lift[1] * y[Y_OMEGA];
    dose_dispenser_valve_flows(m, y[Y_P_DISP], &s->q_delivery, &s->q_supply);
    s->motor_torque = m->u * dose_motor_torque(m, p->gear_ratio * y[Y_OMEGA]);
    s->drive_torque = s->motor_torque * p->gear_ratio * p->gear_efficiency;
    double accel = lift[2] * y[Y_OMEGA] * y[Y_OMEGA] + lift[1] * dydt[Y_OMEGA];
    double follower = m->derived.cam_inertial_mass * accel + follower_rest_force(m, lift, y[Y_OMEGA], y[Y_P_DISP]);
    /* held at rest, static friction takes whatever value balances the drive */
    s->load_torque = m->cam_stuck ? s->drive_torque : follower * lift[1];
    s->pressure_angle = dose_cam_pressure_angle(m, lift);
}

static void initial_state(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    memset(&m->x, 0, sizeof m->x);
    m->x.omega = p->motor_sync_speed / p->gear_ratio;
    m->x.p_disp = p->supply_pressure;
    dose_cam_locate_phase(m, 0.0, +1);
    begin_segment(m);
}

static void state_scales(const dose_model_t *m, double *scale)
{
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double pressure = fmax(p->delivery_pressure, p->supply_pressure);
    scale[Y_PHI] = DOSE_TWO_PI;
    scale[Y_OMEGA] = p->motor_sync_speed / p->gear_ratio;
    scale[Y_P_DISP] = pressure;
    scale[Y_V_OUT] = d->v_geometric;
    scale[Y_V_IN] = d->v_geometric;
    scale[Y_E_MOTOR] = d->v_geometric * pressure;
}

const model_drive_t dose_drive_cam = {
    N_STATES, N_ROOTS, pack, unpack, rhs, dose_cam_jacobian, roots, root_directions,
    begin_segment, on_roots, sample, initial_state, state_scales,
};

/* quiet_sign has room for every root function (a C99 compile-time check) */
typedef char cam_roots_fit[N_ROOTS <= MODEL_MAX_ROOTS ? 1 : -1];

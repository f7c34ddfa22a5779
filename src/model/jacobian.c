/* Analytic Jacobians J = df/dy of both drives' right-hand sides, for the stiff method
 * (docs/stiff.md, "The model's Jacobian"). Each one differentiates exactly what rhs() in
 * hydraulic.c / cam_drive.c computes in the current segment: the frozen plunger mode, cam phase,
 * shaft direction and friction sign, the control u. Row-major: J[i*n + j] = d f_i / d y_j.
 *
 * Non-smooth points are differentiated on the side the state is on, as the right-hand side
 * evaluates there: |v| and |p| have the derivative sign(.), at 0 the sign of the frozen motion
 * (or +1 for a pressure); a valve at dp <= 0 is closed (flow and derivative 0). The valves'
 * entries where their kink is not resolved are the one deliberate exception (below). The
 * integral states (V_out, V_in, E_m) appear in no right-hand side: their columns are zero.
 *
 * A user motor hook is differentiated by a central difference, the Kloss characteristic
 * analytically; a user cam hook's s''' by a difference of its s'' inside the frozen phase, the
 * built-in laws analytically. Nothing here allocates or keeps state. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "constants.h"
#include "minmax.h"
#include "model/cam_law.h"
#include "model/elements.h"
#include "model/model_internal.h"

#define CBRT_EPS 6.0555e-06 /* DBL_EPSILON^(1/3): central-difference step, relative */

/* ---- valves ---------------------------------------------------------------------------------
 *
 * The check valve's law Q(dp) = G sqrt(dp) for dp > 0, 0 else, has an infinite slope where the
 * valve closes, and its tangent says nothing about the flow a little way across the kink. That
 * is harmless while the kink is resolved: farther than KINK_BAND pressure tolerances from the
 * state, the Jacobian entry is the exact derivative. Within that band the stages of a linearly
 * implicit step cross the kink, and the tangent at the state misleads them: on the open side it
 * lets the linearized valve pass a reverse flow that pins the chamber pressure to the line
 * pressure while the plunger retreats (the delivered volume then comes out short); on the closed
 * side it is 0 and the step runs explicitly into the open valve and back (thousands of rejected
 * steps). There the entry is the slope the step's path sees, from the state towards the chamber's
 * quasi-static equilibrium, where the valve passes exactly the flow the chamber balance asks of it:
 * - no positive flow asked (the plunger draws liquid back): the valve is closing, and the step
 *   sees it closed: 0;
 * - a flow q_eq > 0 at dp_eq > 0: the chord slope (Q(dp) - q_eq) / (dp - dp_eq), with which the
 *   step's linearization leads to the equilibrium from either side; used on the closed side, and
 *   on the open side while dp_eq itself is below the tolerance (unresolved). An open valve near a
 *   resolved equilibrium keeps the exact tangent (the chord's limit there).
 * Only the iteration matrix changes: the right-hand side, and with it the model, is the exact
 * one, and the error control judges every step by it (docs/stiff.md, "Valves"). */

#define KINK_BAND 10.0 /* the kink counts as unresolved within this many pressure tolerances */

/* dQ/d(dp) for dp > 0 (elements.c's dose_valve_flow) */
static double valve_law_slope(double conductance, double dp, double transition_pressure)
{
    if (transition_pressure > 0.0) {
        /* Q = G dp (dp^2 + d^2)^(-1/4): Q' = G (dp^2 / 2 + d^2) (dp^2 + d^2)^(-5/4) */
        double r = dp * dp + transition_pressure * transition_pressure;
        return conductance * (0.5 * dp * dp + transition_pressure * transition_pressure) / (r * sqrt(sqrt(r)));
    }
    return 0.5 * conductance / sqrt(dp);
}

/* The pressure drop at which the valve passes the flow q > 0: (q/G)^2, or for the regularized
 * law the root of z^2 - w^4 z - w^4 d^2 = 0 in z = dp^2, with w = q/G. */
static double valve_law_inverse(double conductance, double q, double transition_pressure)
{
    double w = q / conductance, w2 = w * w;
    if (transition_pressure > 0.0)
        return sqrt(0.5 * (w2 * w2 + w2 * sqrt(w2 * w2 + 4.0 * transition_pressure * transition_pressure)));
    return w2;
}

/* The Jacobian's dQ/d(dp) for a valve of conductance G at pressure drop dp, of which the chamber
 * balance asks the flow q_eq; line: the pressure on the valve's far side, which sets how finely dp
 * is resolved at all (below an ulp of it dp is taken as that ulp: the slope stays finite). */
static double valve_jacobian_slope(const dose_model_t *m, double conductance, double dp, double line, double q_eq)
{
    const double delta = m->params.transition_pressure;
    const double floor = DBL_EPSILON * dose_larger(fabs(line), 1.0), tol = m->pressure_atol;
    double tangent = dp > 0.0 ? valve_law_slope(conductance, dose_larger(dp, floor), delta) : 0.0;
    if (!(fabs(dp) < KINK_BAND * tol)) return tangent; /* the kink is resolved */
    if (!(q_eq > 0.0)) return 0.0;                     /* closing */
    double dp_eq = valve_law_inverse(conductance, q_eq, delta);
    if (dp > 0.0 && !(dp_eq < tol)) return tangent; /* open near a resolved equilibrium */
    if (dp <= 0.0) return q_eq / (dp_eq - dp);
    if (delta == 0.0) return conductance / (sqrt(dp) + sqrt(dp_eq));
    if (fabs(dp - dp_eq) <= 1e-6 * dose_larger(dp, dp_eq))
        return valve_law_slope(conductance, dose_larger(0.5 * (dp + dp_eq), floor), delta);
    return (dose_valve_flow(conductance, dp, delta) - q_eq) / (dp - dp_eq);
}

/* dQ1/dp_disp and dQ2/dp_disp of the delivery and the supply valve; a2v = A2 v is the plunger's
 * displacement flow. The chamber balance A2 v - Q1 + Q2 = 0 asks Q1 = A2 v + Q2 of the delivery
 * valve and Q2 = Q1 - A2 v of the supply valve. */
static void valve_slopes(const dose_model_t *m, double p_disp, double a2v, double *q1_slope, double *q2_slope)
{
    const model_params_t *p = &m->params;
    const double delta = p->transition_pressure;
    double dp_out = p_disp - p->delivery_pressure, dp_in = p->supply_pressure - p_disp;
    double q1 = dose_valve_flow(p->delivery_conductance, dp_out, delta);
    double q2 = dose_valve_flow(p->supply_conductance, dp_in, delta);
    *q1_slope = valve_jacobian_slope(m, p->delivery_conductance, dp_out, p->delivery_pressure, a2v + q2);
    *q2_slope = -valve_jacobian_slope(m, p->supply_conductance, dp_in, p->supply_pressure, q1 - a2v);
}

/* d dose_orifice_flow / d dp = G / (2 sqrt|dp|) both ways (|dp| below an ulp of the line pressure is
 * that ulp). */
static double orifice_slope(double conductance, double dp, double line)
{
    return 0.5 * conductance / sqrt(dose_larger(fabs(dp), DBL_EPSILON * dose_larger(fabs(line), 1.0)));
}

/* ---- shared elements ------------------------------------------------------------------------ */

/* d|z|/dz = sign(z); at z = 0 the side given by tie (+1/-1). */
static double abs_slope(double z, double tie)
{
    return z > 0.0 ? 1.0 : z < 0.0 ? -1.0 : tie;
}

/* Motor torque M_m and dM_m/d(omega_m) at motor speed omega_m. Nonzero (with the error set)
 * when a user hook returns a non-finite value. */
static int motor_torque_slope(const dose_model_t *m, double omega_m, double *torque, double *slope)
{
    const model_params_t *p = &m->params;
    if (m->motor_hook == NULL) {
        double w0 = p->motor_sync_speed, mk = p->motor_breakdown_torque, sk = p->motor_critical_slip;
        double s = (w0 - omega_m) / w0, den = s * s + sk * sk;
        *torque = dose_motor_kloss(omega_m, w0, mk, sk);
        /* dM/ds = 2 M_k s_k (s_k^2 - s^2) / (s^2 + s_k^2)^2, ds/d(omega_m) = -1/omega_0 */
        *slope = -2.0 * mk * sk * (sk * sk - s * s) / (den * den * w0);
        return 0;
    }
    double h = CBRT_EPS * dose_larger(fabs(omega_m), p->motor_sync_speed);
    double up = omega_m + h, down = omega_m - h;
    double m0 = m->motor_hook(omega_m, m->motor_user);
    double mu = m->motor_hook(up, m->motor_user), md = m->motor_hook(down, m->motor_user);
    if (!isfinite(m0) || !isfinite(mu) || !isfinite(md))
        return dose_model_fail(m, DOSE_ECALLBACK, "motor hook returned a non-finite torque near motor speed %g rad/s",
                          omega_m);
    *torque = m0;
    *slope = (mu - md) / (up - down);
    return 0;
}

/* ---- hydraulic drive ------------------------------------------------------------------------ */

int dose_hydraulic_jacobian(double t, const double *y, const double *fy, double *jac, void *user)
{
    (void)t;
    enum { N = HYD_N_STATES };
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double omega = y[HYD_OMEGA], x = y[HYD_X], v = y[HYD_V], p_pow = y[HYD_P_POW], p_disp = y[HYD_P_DISP];
    double (*J)[N] = (double (*)[N])jac;
    memset(jac, 0, N * N * sizeof *jac);

    double gear = p->gear_ratio, omega_m = gear * omega, torque, slope;
    if (motor_torque_slope(m, omega_m, &torque, &slope) != 0) return -1;
    double u = m->u;

    /* phi' = omega */
    J[HYD_PHI][HYD_OMEGA] = 1.0;
    /* omega' = (u M(i omega) i eta - g1 (p_pow - p0) - b omega) / I */
    J[HYD_OMEGA][HYD_OMEGA] = (u * slope * gear * gear * p->gear_efficiency - p->shaft_viscous_friction) / d->inertia;
    J[HYD_OMEGA][HYD_P_POW] = -d->g1 / d->inertia;
    /* x' = v, v' = (P - F_fric(v) dir) / m while sliding; both 0 at rest */
    int sliding = m->mode == DOSE_MODE_SLIDE_FWD || m->mode == DOSE_MODE_SLIDE_BWD;
    if (sliding) {
        double dir = m->mode == DOSE_MODE_SLIDE_FWD ? 1.0 : -1.0, mass = p->plunger_mass;
        J[HYD_X][HYD_V] = 1.0;
        J[HYD_V][HYD_X] = -p->spring_rate / mass;
        J[HYD_V][HYD_V] = -d->B4 * abs_slope(v, dir) * dir / mass;
        J[HYD_V][HYD_P_POW] = (d->A1 - d->B5 * abs_slope(p_pow, 1.0) * dir) / mass;
        J[HYD_V][HYD_P_DISP] = (-d->A2 - d->B6 * abs_slope(p_disp, 1.0) * dir) / mass;
    }
    /* p_pow' = (g2 omega - Q_unload - A1 v) / (K1 (dV1 + A1 x)) */
    double vol_pow = p->power.dead_volume + d->A1 * x;
    double cap_pow = d->K1 * vol_pow;
    double unload_slope = (1.0 - u) * orifice_slope(p->pump_unload_conductance, p_pow - p->pump_inlet_pressure,
                                                    p->pump_inlet_pressure);
    J[HYD_P_POW][HYD_OMEGA] = d->g2 / cap_pow;
    J[HYD_P_POW][HYD_X] = -fy[HYD_P_POW] * d->A1 / vol_pow;
    J[HYD_P_POW][HYD_V] = -d->A1 / cap_pow;
    J[HYD_P_POW][HYD_P_POW] = -unload_slope / cap_pow;
    /* p_disp' = (A2 v - Q1 + Q2) / (K2 (dV2 + A2 (L - x))); V_out' = Q1, V_in' = Q2 */
    double vol_disp = p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - x);
    double cap_disp = d->K2 * vol_disp;
    double q1_slope, q2_slope;
    valve_slopes(m, p_disp, d->A2 * v, &q1_slope, &q2_slope);
    J[HYD_P_DISP][HYD_X] = fy[HYD_P_DISP] * d->A2 / vol_disp;
    J[HYD_P_DISP][HYD_V] = d->A2 / cap_disp;
    J[HYD_P_DISP][HYD_P_DISP] = (q2_slope - q1_slope) / cap_disp;
    J[HYD_V_OUT][HYD_P_DISP] = q1_slope;
    J[HYD_V_IN][HYD_P_DISP] = q2_slope;
    /* E_m' = u M(i omega) i omega */
    J[HYD_E_MOTOR][HYD_OMEGA] = u * gear * (torque + omega_m * slope);
    /* At rest x and v are constants of the segment (x' = v' = 0, v = 0): their columns are
     * left out, which changes nothing in exact arithmetic (the stages' x and v parts are 0) and
     * makes the stiff method keep them exactly, without round-off from the pressure rows
     * that pivoting would otherwise mix into theirs. */
    if (!sliding) {
        for (int i = 0; i < N; i++) J[i][HYD_X] = J[i][HYD_V] = 0.0;
    }
    return 0;
}

/* ---- cam drive ------------------------------------------------------------------------------ */

/* f''' of a built-in law (cam_law.c has f, f', f''). */
static double lift_third(int law, double tau)
{
    switch (law) {
    case CAM_POLY5:
        return 60.0 - 360.0 * tau + 360.0 * tau * tau;
    case CAM_CYCLOIDAL:
        return 4.0 * DOSE_PI * DOSE_PI * cos(2.0 * DOSE_PI * tau);
    case CAM_HARMONIC:
        return -0.5 * DOSE_PI * DOSE_PI * DOSE_PI * sin(DOSE_PI * tau);
    default: /* CAM_POLY7 */
        return tau * (840.0 - 5040.0 * tau + 8400.0 * tau * tau - 4200.0 * tau * tau * tau);
    }
}

/* s'''(phi) in the frozen phase. Built-in laws analytically; a user hook by a difference of its
 * s'' that stays inside the phase (its ends are discontinuities of s''). */
static int cam_third(const dose_model_t *m, double phi, double *s3)
{
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double beta = d->phase_length[m->cam_phase];
    if (!((int)p->cam_law == CAM_USER && m->cam_hook != NULL)) { /* as dose_cam_profile decides */
        double sign = m->cam_phase == CAM_PHASE_RISE ? 1.0 : m->cam_phase == CAM_PHASE_RETURN ? -1.0 : 0.0;
        double tau = dose_cam_phase_tau(m, phi);
        *s3 = sign == 0.0 ? 0.0 : sign * p->plunger_stroke * lift_third((int)p->cam_law, tau) / (beta * beta * beta);
        return 0;
    }
    double h = CBRT_EPS * dose_larger(1.0, fabs(phi)), start = m->cam_phase_start, end = start + beta;
    double a = phi - h, b = phi + h;
    if (a < start) a = phi;
    if (b > end) b = phi;
    if (!(b > a)) { /* a phase shorter than the step: no usable difference */
        *s3 = 0.0;
        return 0;
    }
    double la[3], lb[3];
    if (dose_cam_profile(m, a, la) != 0 || dose_cam_profile(m, b, lb) != 0) return -1;
    *s3 = (lb[2] - la[2]) / (b - a);
    return 0;
}

int dose_cam_jacobian(double t, const double *y, const double *fy, double *jac, void *user)
{
    (void)t;
    enum { N = CAM_N_STATES };
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    double phi = m->origin.phi + y[CAM_PHI], omega = y[CAM_OMEGA], p_disp = y[CAM_P_DISP];
    double (*J)[N] = (double (*)[N])jac;
    memset(jac, 0, N * N * sizeof *jac);

    double lift[3], s3;
    if (dose_cam_profile(m, phi, lift) != 0 || cam_third(m, phi, &s3) != 0) return -1;
    double s = lift[0], sp = lift[1], spp = lift[2];
    double gear = p->gear_ratio, omega_m = gear * omega, torque, slope;
    if (motor_torque_slope(m, omega_m, &torque, &slope) != 0) return -1;
    double u = m->u;

    /* F_rest = A2 p - A4 p8 + c (x0 + s) + sigma (F0 + B4 |s' omega| + B6 |p| + B8 |p8|) */
    double sigma = (double)m->cam_motion_sign, v = sp * omega;
    double dabs_v = sigma * abs_slope(v, sigma); /* d(sigma |v|)/dv */
    double rest = -dose_plunger_driving_force(m, s, 0.0, p_disp) + sigma * dose_plunger_friction(m, v, 0.0, p_disp);
    double rest_phi = p->spring_rate * sp + d->B4 * dabs_v * spp * omega;
    double rest_omega = d->B4 * dabs_v * sp;
    double rest_p = d->A2 + sigma * d->B6 * abs_slope(p_disp, 1.0);

    /* omega' = N / D, N = u M i eta - s' mu s'' omega^2 - s' F_rest - b omega, D = I + mu s'^2 */
    double mu = d->cam_inertial_mass;
    double den = d->inertia + mu * sp * sp;
    double num_phi = -mu * omega * omega * (spp * spp + sp * s3) - spp * rest - sp * rest_phi;
    double den_phi = 2.0 * mu * sp * spp;
    J[CAM_PHI][CAM_OMEGA] = 1.0;
    J[CAM_OMEGA][CAM_PHI] = (num_phi - fy[CAM_OMEGA] * den_phi) / den;
    J[CAM_OMEGA][CAM_OMEGA] = (u * slope * gear * gear * p->gear_efficiency - 2.0 * sp * mu * spp * omega -
                               sp * rest_omega - p->shaft_viscous_friction) / den;
    J[CAM_OMEGA][CAM_P_DISP] = -sp * rest_p / den;
    if (m->cam_stuck) /* held at rest: omega' = 0 whatever the state */
        J[CAM_OMEGA][CAM_PHI] = J[CAM_OMEGA][CAM_OMEGA] = J[CAM_OMEGA][CAM_P_DISP] = 0.0;

    /* p' = (A2 s' omega - Q1 + Q2) / (K2 (dV + A2 (L - s))); V_out' = Q1, V_in' = Q2 */
    double vol = p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - s);
    double cap = d->K2 * vol;
    double q1_slope, q2_slope;
    valve_slopes(m, p_disp, d->A2 * v, &q1_slope, &q2_slope);
    J[CAM_P_DISP][CAM_PHI] = d->A2 * spp * omega / cap + fy[CAM_P_DISP] * d->A2 * sp / vol;
    J[CAM_P_DISP][CAM_OMEGA] = d->A2 * sp / cap;
    J[CAM_P_DISP][CAM_P_DISP] = (q2_slope - q1_slope) / cap;
    J[CAM_V_OUT][CAM_P_DISP] = q1_slope;
    J[CAM_V_IN][CAM_P_DISP] = q2_slope;
    /* E_m' = u M(i omega) i omega */
    J[CAM_E_MOTOR][CAM_OMEGA] = u * gear * (torque + omega_m * slope);
    return 0;
}

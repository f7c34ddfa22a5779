/* The cam drive's analytic Jacobian J = df/dy (docs/stiff.md, "The model's Jacobian"): it
 * differentiates exactly what the right-hand side in cam.c computes in the current segment (the
 * frozen cam phase, shaft direction and friction sign, the control u). Row-major:
 * J[i*n + j] = d f_i / d y_j. A user cam hook's third derivative by a difference of its s''
 * inside the frozen phase, the built-in laws analytically. */
#include <math.h>
#include <string.h>

#include "constants.h"
#include "minmax.h"
#include "model/drives/cam.h"
#include "model/drives/cam_table.h"
#include "model/hook_context.h"
#include "model/jacobian_elements.h"

/* f''' of a built-in law (cam_law.c has f, f', f''). */
static double lift_third(int law, double tau)
{
    switch (law) {
    case CAM_POLY5: return 60.0 - 360.0 * tau + 360.0 * tau * tau;
    case CAM_CYCLOIDAL: return 4.0 * DOSE_PI * DOSE_PI * cos(2.0 * DOSE_PI * tau);
    case CAM_HARMONIC: return -0.5 * DOSE_PI * DOSE_PI * DOSE_PI * sin(DOSE_PI * tau);
    default: /* CAM_POLY7 */ return tau * (840.0 - 5040.0 * tau + 8400.0 * tau * tau - 4200.0 * tau * tau * tau);
    }
}

/* s'''(phi) in the frozen phase. Built-in laws analytically; a user hook by a difference of its
 * s'' that stays inside the phase (its ends are discontinuities of s''). */
static int cam_third(const dose_model_t *m, double phi, double *s3)
{
    const model_params_t *p = &m->params;
    const cam_params_t *cp = cam_params(m);
    const cam_data_t *cd = cam_data(m);
    double beta = cd->phase_length[cd->phase];
    if (dose_cam_uses_table(m)) { /* the spline's, piecewise constant */
        double lift[3];
        dose_cam_table_lift(m, phi, lift, s3);
        return 0;
    }
    if (!((int)cp->law == CAM_USER && m->cam_hook != NULL)) { /* as dose_cam_profile decides */
        int phase;
        double tau = dose_cam_phase_at(m, phi, &phase);
        double sign = phase == CAM_PHASE_RISE ? 1.0 : phase == CAM_PHASE_RETURN ? -1.0 : 0.0;
        beta = cd->phase_length[phase];
        *s3 = sign == 0.0 ? 0.0 : sign * p->plunger_stroke * lift_third((int)cp->law, tau) / (beta * beta * beta);
        return 0;
    }
    double h = DOSE_CBRT_EPS * dose_larger(1.0, fabs(phi)), start = cd->phase_start_abs, end = start + beta;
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
    enum { N = CAM_N_STATES };
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    const cam_data_t *cd = cam_data(m);
    double phi = m->origin.phi + y[CAM_PHI], omega = y[CAM_OMEGA], p_disp = y[CAM_P_DISP];
    double(*J)[N] = (double(*)[N])jac;
    memset(jac, 0, N * N * sizeof *jac);

    double lift[3], s3;
    if (dose_cam_profile(m, phi, lift) != 0 || cam_third(m, phi, &s3) != 0)
        return dose_hook_failed_at(m, t, DOSE_HOOK_AT_JACOBIAN);
    double s = lift[0], sp = lift[1], spp = lift[2];
    double gear = p->gear_ratio, omega_m = gear * omega, torque, slope;
    if (dose_jac_motor_torque_slope(m, omega_m, &torque, &slope) != 0)
        return dose_hook_failed_at(m, t, DOSE_HOOK_AT_JACOBIAN);
    double u = m->u;

    /* F_rest = A2 p - A4 p8 + c (x0 + s) + sigma (F0 + B4 |s' omega| + B6 |p| + B8 |p8|) */
    double sigma = (double)cd->motion_sign, v = sp * omega;
    double dabs_v = sigma * dose_jac_abs_slope(v, sigma); /* d(sigma |v|)/dv */
    double rest = -dose_plunger_driving_force(m, s, 0.0, p_disp) + sigma * dose_plunger_friction(m, v, 0.0, p_disp);
    double rest_phi = p->spring_rate * sp + d->B4 * dabs_v * spp * omega;
    double rest_omega = d->B4 * dabs_v * sp;
    double rest_p = d->A2 + sigma * d->B6 * dose_jac_abs_slope(p_disp, 1.0);

    /* omega' = N / D, N = u M i eta - s' mu s'' omega^2 - s' F_rest - b omega, D = I + mu s'^2 */
    double mu = cd->inertial_mass;
    double den = d->inertia + mu * sp * sp;
    double num_phi = -mu * omega * omega * (spp * spp + sp * s3) - spp * rest - sp * rest_phi;
    double den_phi = 2.0 * mu * sp * spp;
    J[CAM_PHI][CAM_OMEGA] = 1.0;
    J[CAM_OMEGA][CAM_PHI] = (num_phi - fy[CAM_OMEGA] * den_phi) / den;
    J[CAM_OMEGA][CAM_OMEGA] = (u * slope * gear * gear * p->gear_efficiency - 2.0 * sp * mu * spp * omega -
                               sp * rest_omega - p->shaft_viscous_friction) /
                              den;
    J[CAM_OMEGA][CAM_P_DISP] = -sp * rest_p / den;
    if (cd->stuck) /* held at rest: omega' = 0 whatever the state */
        J[CAM_OMEGA][CAM_PHI] = J[CAM_OMEGA][CAM_OMEGA] = J[CAM_OMEGA][CAM_P_DISP] = 0.0;

    /* p' = (A2 s' omega - Q1 + Q2) / (K2 (dV + A2 (L - s))); V_out' = Q1, V_in' = Q2 */
    double vol = p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - s);
    double cap = d->K2 * vol;
    double q1_slope, q2_slope;
    dose_jac_valve_slopes(m, p_disp, d->A2 * v, &q1_slope, &q2_slope);
    J[CAM_P_DISP][CAM_PHI] = d->A2 * spp * omega / cap + fy[CAM_P_DISP] * d->A2 * sp / vol;
    J[CAM_P_DISP][CAM_OMEGA] = d->A2 * sp / cap;
    J[CAM_P_DISP][CAM_P_DISP] = (q2_slope - q1_slope) / cap;
    J[CAM_V_OUT][CAM_P_DISP] = q1_slope;
    J[CAM_V_IN][CAM_P_DISP] = q2_slope;
    /* E_m' = u M(i omega) i omega */
    J[CAM_E_MOTOR][CAM_OMEGA] = u * gear * (torque + omega_m * slope);
    return 0;
}

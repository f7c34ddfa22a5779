/* The hydraulic drive's analytic Jacobian J = df/dy (docs/stiff.md, "The model's Jacobian"):
 * it differentiates exactly what the right-hand side in hydraulic.c computes in the current
 * segment (the frozen plunger mode, the control u). Row-major: J[i*n + j] = d f_i / d y_j. The
 * integral states (V_out, V_in, E_m) appear in no right-hand side: their columns are zero. */
#include <math.h>
#include <string.h>

#include "model/drives/hydraulic.h"
#include "model/elements.h"
#include "model/hook_context.h"
#include "model/jacobian_elements.h"

int dose_hydraulic_jacobian(double t, const double *y, const double *fy, double *jac, void *user)
{
    enum { N = HYD_N_STATES };
    const dose_model_t *m = user;
    const model_params_t *p = &m->params;
    const model_derived_t *d = &m->derived;
    const hydraulic_params_t *hp = hydraulic_params(m);
    const hydraulic_data_t *hd = hydraulic_data(m);
    double omega = y[HYD_OMEGA], x = y[HYD_X], v = y[HYD_V], p_pow = y[HYD_P_POW], p_disp = y[HYD_P_DISP];
    double(*J)[N] = (double(*)[N])jac;
    memset(jac, 0, N * N * sizeof *jac);

    double gear = p->gear_ratio, omega_m = gear * omega, torque, slope;
    if (dose_jac_motor_torque_slope(m, omega_m, &torque, &slope) != 0)
        return dose_hook_failed_at(m, t, DOSE_HOOK_AT_JACOBIAN);
    double u = m->u;

    /* phi' = omega */
    J[HYD_PHI][HYD_OMEGA] = 1.0;
    /* omega' = (u M(i omega) i eta - g1 (p_pow - p0) - b omega) / I */
    J[HYD_OMEGA][HYD_OMEGA] = (u * slope * gear * gear * p->gear_efficiency - p->shaft_viscous_friction) / d->inertia;
    J[HYD_OMEGA][HYD_P_POW] = -hd->g1 / d->inertia;
    /* x' = v, v' = (P - F_fric(v) dir) / m while sliding; both 0 at rest */
    int sliding = m->mode == DOSE_MODE_SLIDE_FWD || m->mode == DOSE_MODE_SLIDE_BWD;
    if (sliding) {
        double dir = m->mode == DOSE_MODE_SLIDE_FWD ? 1.0 : -1.0, mass = p->plunger_mass;
        J[HYD_X][HYD_V] = 1.0;
        J[HYD_V][HYD_X] = -p->spring_rate / mass;
        J[HYD_V][HYD_V] = -d->B4 * dose_jac_abs_slope(v, dir) * dir / mass;
        J[HYD_V][HYD_P_POW] = (d->A1 - d->B5 * dose_jac_abs_slope(p_pow, 1.0) * dir) / mass;
        J[HYD_V][HYD_P_DISP] = (-d->A2 - d->B6 * dose_jac_abs_slope(p_disp, 1.0) * dir) / mass;
    }
    /* p_pow' = (g2 omega - Q_unload - Q_relief - A1 v) / (K1 (dV1 + A1 x)) */
    double vol_pow = hp->power.dead_volume + d->A1 * x;
    double cap_pow = hd->K1 * vol_pow;
    double q_unload = (1.0 - u) * dose_orifice_flow(hp->pump_unload_conductance, p_pow - hp->pump_inlet_pressure);
    double unload_slope = (1.0 - u) * dose_jac_orifice_slope(hp->pump_unload_conductance,
                                                             p_pow - hp->pump_inlet_pressure, hp->pump_inlet_pressure);
    /* the relief valve passes what the pump delivers beyond the unloading path and the piston */
    double relief_slope = hydraulic_has_relief(hp)
                              ? dose_jac_relief_slope(m, hp->relief_conductance, p_pow - hp->relief_pressure,
                                                      hp->relief_pressure, hd->g2 * omega - q_unload - d->A1 * v)
                              : 0.0;
    J[HYD_P_POW][HYD_OMEGA] = hd->g2 / cap_pow;
    J[HYD_P_POW][HYD_X] = -fy[HYD_P_POW] * d->A1 / vol_pow;
    J[HYD_P_POW][HYD_V] = -d->A1 / cap_pow;
    J[HYD_P_POW][HYD_P_POW] = -(unload_slope + relief_slope) / cap_pow;
    /* p_disp' = (A2 v - Q1 + Q2) / (K2 (dV2 + A2 (L - x))); V_out' = Q1, V_in' = Q2 */
    double vol_disp = p->dispenser.dead_volume + d->A2 * (p->plunger_stroke - x);
    double cap_disp = d->K2 * vol_disp;
    double q1_slope, q2_slope;
    dose_jac_valve_slopes(m, p_disp, d->A2 * v, &q1_slope, &q2_slope);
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

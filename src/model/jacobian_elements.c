/* The derivatives of the shared elements for the drives' analytic Jacobians J = df/dy
 * (docs/stiff.md, "The model's Jacobian"): the dispenser's check valves, the unloading orifice,
 * |z|, the motor torque. Each drive's Jacobian (src/model/drives/NAME_jacobian.c) differentiates
 * exactly what its right-hand side computes in the current segment. Non-smooth points are
 * differentiated on the side the state is on, as the right-hand side evaluates there: |v| and |p|
 * have the derivative sign(.), at 0 the sign of the frozen motion (or +1 for a pressure); a valve
 * at dp <= 0 is closed (flow and derivative 0). The valves' entries where their kink is not
 * resolved are the one deliberate exception (below). A user motor hook is differentiated by a
 * central difference, the Kloss characteristic analytically. Nothing here allocates or keeps
 * state. */
#include <float.h>
#include <math.h>

#include "minmax.h"
#include "model/elements.h"
#include "model/jacobian_elements.h"
#include "model/model_internal.h"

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
static double valve_jacobian_slope(const dose_model_t *m, double conductance, double dp, double line, double q_eq,
                                   double delta)
{
    const double floor = DBL_EPSILON * dose_larger(fabs(line), 1.0), tol = m->thresholds.pressure;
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
void dose_jac_valve_slopes(const dose_model_t *m, double p_disp, double a2v, double *q1_slope, double *q2_slope)
{
    const model_params_t *p = &m->params;
    const double delta = p->transition_pressure;
    double dp_out = p_disp - p->delivery_pressure, dp_in = p->supply_pressure - p_disp;
    double q1 = dose_valve_flow(p->delivery_conductance, dp_out, delta);
    double q2 = dose_valve_flow(p->supply_conductance, dp_in, delta);
    *q1_slope = valve_jacobian_slope(m, p->delivery_conductance, dp_out, p->delivery_pressure, a2v + q2, delta);
    *q2_slope = -valve_jacobian_slope(m, p->supply_conductance, dp_in, p->supply_pressure, q1 - a2v, delta);
}

/* dQ/dp of a relief valve (the plain law G sqrt(dp), no transition pressure) at dp = p - p_relief,
 * of which the chamber balance asks the flow q_eq: the check valves' rule at the kink. */
double dose_jac_relief_slope(const dose_model_t *m, double conductance, double dp, double relief_pressure, double q_eq)
{
    return valve_jacobian_slope(m, conductance, dp, relief_pressure, q_eq, 0.0);
}

/* d dose_orifice_flow / d dp = G / (2 sqrt|dp|) both ways (|dp| below an ulp of the line pressure is
 * that ulp). */
double dose_jac_orifice_slope(double conductance, double dp, double line)
{
    return 0.5 * conductance / sqrt(dose_larger(fabs(dp), DBL_EPSILON * dose_larger(fabs(line), 1.0)));
}

/* ---- other shared elements ------------------------------------------------------------------ */

/* Motor torque M_m and dM_m/d(omega_m) at motor speed omega_m. Nonzero (with the error set)
 * when a user hook returns a non-finite value. */
int dose_jac_motor_torque_slope(const dose_model_t *m, double omega_m, double *torque, double *slope)
{
    const model_params_t *p = &m->params;
    if (m->motor_hook == NULL && m->motor_table.n > 0) {
        *torque = dose_motor_table_torque(&m->motor_table, omega_m, slope);
        return 0;
    }
    if (m->motor_hook == NULL) {
        double w0 = p->motor_sync_speed, mk = p->motor_breakdown_torque, sk = p->motor_critical_slip;
        double s = (w0 - omega_m) / w0, den = s * s + sk * sk;
        *torque = dose_motor_kloss(omega_m, w0, mk, sk);
        /* dM/ds = 2 M_k s_k (s_k^2 - s^2) / (s^2 + s_k^2)^2, ds/d(omega_m) = -1/omega_0 */
        *slope = -2.0 * mk * sk * (sk * sk - s * s) / (den * den * w0);
        return 0;
    }
    double h = DOSE_CBRT_EPS * dose_larger(fabs(omega_m), p->motor_sync_speed);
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

/* jacobian_elements.h - derivatives of the shared elements, for the drives' Jacobians. */
#ifndef DOSE_MODEL_JACOBIAN_ELEMENTS_H
#define DOSE_MODEL_JACOBIAN_ELEMENTS_H

#include "model/model_internal.h"

#define DOSE_CBRT_EPS 6.0555e-06 /* DBL_EPSILON^(1/3): central-difference step, relative */

/* dQ1/dp_disp and dQ2/dp_disp of the delivery and the supply valve at p_disp; a2v = A2 v is the
 * plunger's displacement flow. */
void dose_jac_valve_slopes(const dose_model_t *m, double p_disp, double a2v, double *q1_slope, double *q2_slope);
/* dQ/dp of a relief valve Q = G sqrt(p - p_relief) (0 while closed) at dp = p - p_relief; q_eq:
 * the flow the chamber's balance asks of it (the valves' rule where the kink is not resolved). */
double dose_jac_relief_slope(const dose_model_t *m, double conductance, double dp, double relief_pressure, double q_eq);
/* d orifice_flow / d dp = G / (2 sqrt|dp|) both ways (|dp| below an ulp of the line pressure is
 * that ulp). */
double dose_jac_orifice_slope(double conductance, double dp, double line);
/* d|z|/dz = sign(z); at z = 0 the side given by tie (+1/-1). */
static inline double dose_jac_abs_slope(double z, double tie) { return z > 0.0 ? 1.0 : z < 0.0 ? -1.0 : tie; }
/* Motor torque M_m and dM_m/d(omega_m) at motor speed omega_m. Nonzero (with the error set)
 * when a user hook returns a non-finite value. */
int dose_jac_motor_torque_slope(const dose_model_t *m, double omega_m, double *torque, double *slope);

#endif /* DOSE_MODEL_JACOBIAN_ELEMENTS_H */

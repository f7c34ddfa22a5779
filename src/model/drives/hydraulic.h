/* The hydraulic drive's own parameters, data and state vector (hydraulic.c, hydraulic_jacobian.c). */
#ifndef DOSE_DRIVES_HYDRAULIC_H
#define DOSE_DRIVES_HYDRAULIC_H

#include "model/model_internal.h"

enum { PUMP_VANE = 0, PUMP_GEAR = 1 };

typedef struct hydraulic_params {
    cylinder_params_t power;
    double pump_type, pump_displacement, pump_gear_width, pump_gear_module, pump_gear_teeth;
    double pump_efficiency, pump_inlet_pressure, pump_unload_conductance;
    double power_overflow_pressure;
    double relief_pressure, relief_conductance; /* the power chamber's relief valve; p_relief = 0: none */
} hydraulic_params_t;

/* Derived constants of the hydraulic drive (docs/model.md section 2, "Derived constants"). */
typedef struct hydraulic_data {
    double K1;     /* the power chamber's effective compressibility, 1/Pa */
    double g1, g2; /* pump torque and delivery per radian, m^3/rad */
} hydraulic_data_t;

/* The integrator's state vector. */
enum { HYD_PHI, HYD_OMEGA, HYD_X, HYD_V, HYD_P_POW, HYD_P_DISP, HYD_V_OUT, HYD_V_IN, HYD_E_MOTOR, HYD_N_STATES };

static inline const hydraulic_params_t *hydraulic_params(const dose_model_t *m) { return dose_own_params(m); }
static inline const hydraulic_data_t *hydraulic_data(const dose_model_t *m) { return dose_own_data_const(m); }

/* The relief valve's flow from the power chamber to the pump inlet at p_pow:
 * G_relief sqrt(p_pow - p_relief) while p_pow > p_relief, else 0 (and always 0 without a valve). */
static inline int hydraulic_has_relief(const hydraulic_params_t *hp)
{
    return hp->relief_pressure > 0.0 && hp->relief_conductance > 0.0;
}
double dose_hydraulic_relief_flow(const hydraulic_params_t *hp, double p_pow);

int dose_hydraulic_jacobian(double t, const double *y, const double *fy, double *jac, void *user);

#endif /* DOSE_DRIVES_HYDRAULIC_H */

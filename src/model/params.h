/* The model's parameters: one struct of values, described once by the table in params.c. */
#ifndef DOSE_MODEL_PARAMS_H
#define DOSE_MODEL_PARAMS_H

#include "dose.h"

/* Values of one cylinder (the dispenser, or the power cylinder of the hydraulic drive). */
typedef struct cylinder_params {
    double bore, rod, dead_volume;
    double wall_thickness, wall_modulus, liquid_modulus;
    double seal_friction, seal_height, viscous;
} cylinder_params_t;

enum { PUMP_VANE = 0, PUMP_GEAR = 1 };
enum { CAM_POLY7 = 0, CAM_POLY5 = 1, CAM_CYCLOIDAL = 2, CAM_HARMONIC = 3, CAM_USER = 4 };

typedef struct model_params {
    double motor_sync_speed, motor_breakdown_torque, motor_critical_slip, motor_inertia;
    double gear_ratio, gear_efficiency;
    double shaft_inertia, shaft_viscous_friction;
    double plunger_stroke, plunger_mass;
    double spring_rate, spring_preload;
    double friction_static;
    cylinder_params_t dispenser, power;
    double pump_type, pump_displacement, pump_gear_width, pump_gear_module, pump_gear_teeth;
    double pump_efficiency, pump_inlet_pressure, pump_unload_conductance;
    double supply_pressure, delivery_pressure, power_overflow_pressure, dispenser_overflow_pressure;
    double supply_conductance, delivery_conductance, transition_pressure;
    double vapor_pressure;
    double cam_law, cam_rise, cam_dwell_top, cam_return, cam_dwell_bottom;
    double cam_base_radius, cam_eccentricity, cam_friction;
    double cycle_t_max;
    double solver_method, solver_rtol, solver_max_steps, solver_fixed_step;
} model_params_t;

/* Every value at its default for the drive. */
void dose_params_set_defaults(model_params_t *p, int drive);
/* Index of a name in the table, or DOSE_EUNKNOWN. */
int dose_params_find(const char *name);
/* Check a value against the table entry's own rules; on failure write why into msg. */
int dose_params_check_value(int index, double value, char *msg, size_t msg_size);
double *dose_params_slot(model_params_t *p, int index);
double dose_params_value(const model_params_t *p, int index);
/* Value of an enumeration label of the entry, or DOSE_EUNKNOWN. */
int dose_params_label_value(int index, const char *label, double *value);
/* "name" of the table entry (for messages). */
const char *dose_params_name(int index);

#endif

/* The model's parameters: the shared ones in one struct of values, described by the table in
 * params.c, and each drive's own, described by the drive (drive.h); params.c composes the one
 * table that dose_param_info lists. */
#ifndef DOSE_MODEL_PARAMS_H
#define DOSE_MODEL_PARAMS_H

#include <math.h>
#include <stddef.h>

#include "dose.h"

struct dose_model;

/* Values of one cylinder (the dispenser, or the power cylinder of the hydraulic drive). */
typedef struct cylinder_params {
    double bore, rod, dead_volume;
    double wall_thickness, wall_modulus, liquid_modulus;
    double seal_friction, seal_height, viscous;
} cylinder_params_t;

/* The parameters every drive shares: motor, shaft, plunger, dispenser, lines, valves, solver. */
typedef struct model_params {
    double motor_sync_speed, motor_breakdown_torque, motor_critical_slip, motor_inertia;
    double gear_ratio, gear_efficiency;
    double shaft_inertia, shaft_viscous_friction;
    double plunger_stroke, plunger_mass;
    double spring_rate, spring_preload;
    double friction_static;
    cylinder_params_t dispenser;
    double supply_pressure, delivery_pressure, dispenser_overflow_pressure;
    double supply_conductance, delivery_conductance, transition_pressure;
    double vapor_pressure;
    double cycle_t_max;
    double solver_method, solver_rtol, solver_max_steps, solver_fixed_step;
    double solver_max_steps_per_tick; /* dose_step's own step budget (solver_max_steps: a cycle's) */
} model_params_t;

/* One parameter: the offset is into model_params_t for a shared one, into the drive's own
 * parameter struct for a drive's. `def` is its default (a drive may give a shared parameter its
 * own, drive.h). */
typedef struct dose_param_entry {
    const char *name, *unit, *doc;
    size_t offset;
    double def, min, max;
    int flags;
    const char *const *labels;
    int nlabels;
} dose_param_entry_t;

#define DOSE_PARAM_INF HUGE_VAL

/* The nine entries of a cylinder's parameters (the dispenser's here, the power cylinder's in the
 * hydraulic drive), `base` the offset of its cylinder_params_t. */
/* clang-format off */
#define DOSE_CYLINDER_PARAMS(prefix, member, base, bore_m, dead_volume_m3, wall_m, liquid_pa)                     \
    {prefix ".bore", "m", "bore (inner diameter) of the " #member " cylinder (1e-4..10 m)", (base) + offsetof(cylinder_params_t, bore), \
     bore_m, 1e-4, 10, DOSE_PARAM_REAL, NULL, 0},                                    \
    {prefix ".rod", "m", "diameter of the rod joining power piston and plunger",                                    \
     (base) + offsetof(cylinder_params_t, rod), 0.012, 0, 10, DOSE_PARAM_REAL, NULL, 0},               \
    {prefix ".dead_volume", "m^3", "liquid volume of the chamber that the piston never sweeps (1e-12..100 m^3: a 0.1 mm cube to a tank)", \
     (base) + offsetof(cylinder_params_t, dead_volume), dead_volume_m3, 1e-12, 100,                              \
     DOSE_PARAM_REAL, NULL, 0},                                                               \
    {prefix ".wall_thickness", "m", "wall thickness S of the cylinder barrel (1e-5..10 m)",                          \
     (base) + offsetof(cylinder_params_t, wall_thickness), wall_m, 1e-5, 10,                                       \
     DOSE_PARAM_REAL, NULL, 0},                                                               \
    {prefix ".wall_modulus", "Pa", "Young's modulus of the cylinder wall (1e6..1e15 Pa: rubber hose to an idealized rigid wall)", \
     (base) + offsetof(cylinder_params_t, wall_modulus), 2.0e11, 1e6, 1e15,                                         \
     DOSE_PARAM_REAL, NULL, 0},                                                               \
    {prefix ".liquid_modulus", "Pa", "bulk modulus of the liquid in the chamber (1e5..1e11 Pa: a frothy liquid to mercury)", \
     (base) + offsetof(cylinder_params_t, liquid_modulus), liquid_pa, 1e5, 1e11,                                    \
     DOSE_PARAM_REAL, NULL, 0},                                                               \
    {prefix ".seal_friction", "1", "friction coefficient f of the seal (cuff)",                                     \
     (base) + offsetof(cylinder_params_t, seal_friction), 0.05, 0, 10, DOSE_PARAM_REAL, NULL, 0},      \
    {prefix ".seal_height", "m", "height H of the seal (cuff)", (base) + offsetof(cylinder_params_t, seal_height), \
     0.008, 0, 10, DOSE_PARAM_REAL, NULL, 0},                                                           \
    {prefix ".viscous", "N*s/m", "viscous friction coefficient h of the piston",                                    \
     (base) + offsetof(cylinder_params_t, viscous), 50.0, 0, 1e8, DOSE_PARAM_REAL, NULL, 0}
/* clang-format on */

/* Every parameter of every drive at its default for the model's drive. */
void dose_params_set_defaults(struct dose_model *m);
/* The number of parameters of the composed table. */
int dose_params_count(void);
/* Calls visit on every parameter in table order, with its entry, the drives that use it (a
 * DOSE_USED_BY_* mask) and its value in m: one walk of the table, where a loop over the indices
 * walks it once per parameter. */
typedef void (*dose_params_visitor_t)(void *ctx, int index, const dose_param_entry_t *entry, int drives,
                                      double value);
void dose_params_each(const struct dose_model *m, dose_params_visitor_t visit, void *ctx);
/* Index of a name in the table, or DOSE_EUNKNOWN. */
int dose_params_find(const char *name);
/* Check a value against the table entry's own rules; on failure write why into msg. */
int dose_params_check_value(int index, double value, char *msg, size_t msg_size);
double *dose_params_slot(struct dose_model *m, int index);
double dose_params_value(const struct dose_model *m, int index);
/* Value of an enumeration label of the entry, or DOSE_EUNKNOWN. */
int dose_params_label_value(int index, const char *label, double *value);
/* "name" of the table entry (for messages). */
const char *dose_params_name(int index);

#endif

/* The one table of parameters: name, unit, description, default for each drive, bounds, labels.
 * Every other place (dose_set, the command line, Python, the docs) reads this table. */
#include "constants.h"
#include "model/params.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#define INF HUGE_VAL

enum { CAM = DOSE_USED_BY_CAM, HYD = DOSE_USED_BY_HYDRAULIC, BOTH = CAM | HYD };
enum { REAL = DOSE_PARAM_REAL, INT = DOSE_PARAM_INTEGER, ENUM = DOSE_PARAM_ENUM };
enum { GT = DOSE_PARAM_MIN_OPEN, LT = DOSE_PARAM_MAX_OPEN };

typedef struct param_entry {
    const char *name, *unit, *doc;
    size_t offset;
    double default_cam, default_hydraulic, min, max;
    int flags, drives;
    const char *const *labels;
    int nlabels;
} param_entry_t;

static const char *const pump_labels[] = {"vane", "gear"};
static const char *const law_labels[] = {"poly7", "poly5", "cycloidal", "harmonic", "user"};
static const char *const method_labels[] = {"dopri5", "rk4", "rodas4", "rodas5p"};

#define AT(field) offsetof(model_params_t, field)
#define SAME(v) (v), (v)
#define CYLINDER(prefix, member, who, bore_m, dead_volume_m3, wall_m, liquid_pa)                                                \
    {prefix ".bore", "m", "bore (inner diameter) of the " #member " cylinder", AT(member.bore), SAME(bore_m),   \
     0, INF, REAL | GT, who, NULL, 0},                                                             \
    {prefix ".rod", "m", "diameter of the rod joining power piston and plunger", AT(member.rod),   \
     SAME(0.012), 0, INF, REAL, who, NULL, 0},                                                     \
    {prefix ".dead_volume", "m^3", "liquid volume of the chamber that the piston never sweeps",    \
     AT(member.dead_volume), SAME(dead_volume_m3), 0, INF, REAL | GT, who, NULL, 0},                      \
    {prefix ".wall_thickness", "m", "wall thickness S of the cylinder barrel",                     \
     AT(member.wall_thickness), SAME(wall_m), 0, INF, REAL | GT, who, NULL, 0},                   \
    {prefix ".wall_modulus", "Pa", "Young's modulus of the cylinder wall",                         \
     AT(member.wall_modulus), SAME(2.0e11), 0, INF, REAL | GT, who, NULL, 0},                      \
    {prefix ".liquid_modulus", "Pa", "bulk modulus of the liquid in the chamber",                  \
     AT(member.liquid_modulus), SAME(liquid_pa), 0, INF, REAL | GT, who, NULL, 0},                    \
    {prefix ".seal_friction", "1", "friction coefficient f of the seal (cuff)",                    \
     AT(member.seal_friction), SAME(0.05), 0, INF, REAL, who, NULL, 0},                            \
    {prefix ".seal_height", "m", "height H of the seal (cuff)", AT(member.seal_height),            \
     SAME(0.008), 0, INF, REAL, who, NULL, 0},                                                     \
    {prefix ".viscous", "N*s/m", "viscous friction coefficient h of the piston",                   \
     AT(member.viscous), SAME(50.0), 0, INF, REAL, who, NULL, 0}


static const param_entry_t table[] = {
    {"motor.sync_speed", "rad/s", "synchronous speed w0 of the motor", AT(motor_sync_speed),
     SAME(157.08), 0, INF, REAL | GT, BOTH, NULL, 0},
    {"motor.breakdown_torque", "N*m", "breakdown (maximum) torque M_k of the Kloss characteristic",
     AT(motor_breakdown_torque), SAME(5.7), 0, INF, REAL | GT, BOTH, NULL, 0},
    {"motor.critical_slip", "1", "slip s_k at the breakdown torque", AT(motor_critical_slip),
     SAME(0.36), 0, 10, REAL | GT, BOTH, NULL, 0},
    {"motor.inertia", "kg*m^2", "moment of inertia of the motor rotor", AT(motor_inertia),
     SAME(8e-4), 0, INF, REAL, BOTH, NULL, 0},
    {"gear.ratio", "1", "gear ratio i = motor speed / driven-shaft speed", AT(gear_ratio), 15.0, 1.0,
     0, INF, REAL | GT, BOTH, NULL, 0},
    {"gear.efficiency", "1", "efficiency of the gearbox", AT(gear_efficiency), 0.9, 1.0, 0, 1,
     REAL | GT, BOTH, NULL, 0},
    {"shaft.inertia", "kg*m^2", "moment of inertia of the driven shaft (pump or cam) and its load",
     AT(shaft_inertia), 0.02, 2e-4, 0, INF, REAL, BOTH, NULL, 0},
    {"shaft.viscous_friction", "N*m*s/rad", "viscous friction b of the driven shaft",
     AT(shaft_viscous_friction), SAME(1e-4), 0, INF, REAL, BOTH, NULL, 0},
    {"plunger.stroke", "m", "stroke L of the plunger", AT(plunger_stroke), SAME(0.020), 0, INF,
     REAL | GT, BOTH, NULL, 0},
    {"plunger.mass", "kg", "reduced mass m of the moving parts", AT(plunger_mass), 0.8, 1.5, 0, INF,
     REAL | GT, BOTH, NULL, 0},
    {"spring.rate", "N/m", "rate c of the return spring", AT(spring_rate), 2000.0, 5000.0, 0, INF,
     REAL, BOTH, NULL, 0},
    {"spring.preload", "m", "pre-compression x0 of the return spring at x = 0", AT(spring_preload),
     0.010, 0.020, 0, INF, REAL, BOTH, NULL, 0},
    {"friction.static", "N", "static friction force F0 of the moving parts", AT(friction_static),
     SAME(20.0), 0, INF, REAL, BOTH, NULL, 0},
    CYLINDER("dispenser", dispenser, BOTH, 0.020, 2e-6, 0.005, 2.2e9),
    CYLINDER("power", power, HYD, 0.040, 2e-5, 0.006, 1.5e9),
    {"pump.type", "", "pump of the hydraulic drive: 0 vane, 1 gear", AT(pump_type), SAME(1.0), 0, 1,
     ENUM, HYD, pump_labels, 2},
    {"pump.displacement", "m^3/rev", "displacement V of the vane pump per revolution",
     AT(pump_displacement), SAME(1.4e-6), 0, INF, REAL | GT, HYD, NULL, 0},
    {"pump.gear_width", "m", "gear width b of the gear pump", AT(pump_gear_width), SAME(0.010), 0,
     INF, REAL | GT, HYD, NULL, 0},
    {"pump.gear_module", "m", "gear module m_r of the gear pump", AT(pump_gear_module),
     SAME(0.0015), 0, INF, REAL | GT, HYD, NULL, 0},
    {"pump.gear_teeth", "1", "number of teeth z of the gear pump", AT(pump_gear_teeth), SAME(10.0),
     1, 1000, INT, HYD, NULL, 0},
    {"pump.efficiency", "1", "volumetric efficiency eta of the pump", AT(pump_efficiency),
     SAME(0.9), 0, 1, REAL | GT, HYD, NULL, 0},
    {"pump.inlet_pressure", "Pa", "pressure p0 at the pump inlet (absolute)",
     AT(pump_inlet_pressure), SAME(1e5), 0, INF, REAL, HYD, NULL, 0},
    {"pump.unload_conductance", "m^4/(s*N^0.5)",
     "conductance of the path that relieves the power chamber while the motor is off",
     AT(pump_unload_conductance), SAME(2e-7), 0, INF, REAL, HYD, NULL, 0},
    {"line.supply_pressure", "Pa", "pressure in the supply tank (absolute)", AT(supply_pressure),
     SAME(1.5e5), 0, INF, REAL, BOTH, NULL, 0},
    {"line.delivery_pressure", "Pa", "pressure of the consumer (absolute)", AT(delivery_pressure),
     SAME(6.0e6), 0, INF, REAL, BOTH, NULL, 0},
    {"line.power_overflow_pressure", "Pa", "constant pressure p7 in the power cylinder's rod chamber",
     AT(power_overflow_pressure), SAME(1e5), 0, INF, REAL, HYD, NULL, 0},
    {"line.dispenser_overflow_pressure", "Pa", "constant pressure p8 in the dispenser's rod chamber",
     AT(dispenser_overflow_pressure), SAME(1e5), 0, INF, REAL, BOTH, NULL, 0},
    {"valve.supply_conductance", "m^4/(s*N^0.5)", "conductance G_supply of the supply check valve",
     AT(supply_conductance), SAME(2e-7), 0, INF, REAL, BOTH, NULL, 0},
    {"valve.delivery_conductance", "m^4/(s*N^0.5)",
     "conductance G_press of the delivery check valve", AT(delivery_conductance), SAME(6e-8), 0,
     INF, REAL, BOTH, NULL, 0},
    {"valve.transition_pressure", "Pa",
     "regularization pressure of the valves' square-root law (0: the exact law)",
     AT(transition_pressure), SAME(0.0), 0, INF, REAL, BOTH, NULL, 0},
    {"liquid.vapor_pressure", "Pa", "vapour pressure of the liquid (cavitation below it)",
     AT(vapor_pressure), SAME(2.3e3), 0, INF, REAL, BOTH, NULL, 0},
    {"cam.law", "", "cam law: 0 poly7, 1 poly5, 2 cycloidal, 3 harmonic, 4 user hook", AT(cam_law),
     SAME(0.0), 0, 4, ENUM, CAM, law_labels, 5},
    {"cam.rise", "rad", "cam angle of the rise (delivery stroke)", AT(cam_rise), SAME(DOSE_PI), 0, 2 * DOSE_PI,
     REAL | GT, CAM, NULL, 0},
    {"cam.dwell_top", "rad", "cam angle of the dwell at the top", AT(cam_dwell_top), SAME(0.0), 0,
     2 * DOSE_PI, REAL, CAM, NULL, 0},
    {"cam.return", "rad", "cam angle of the return (intake stroke)", AT(cam_return), SAME(DOSE_PI), 0,
     2 * DOSE_PI, REAL | GT, CAM, NULL, 0},
    {"cam.dwell_bottom", "rad", "cam angle of the dwell at the bottom", AT(cam_dwell_bottom),
     SAME(0.0), 0, 2 * DOSE_PI, REAL, CAM, NULL, 0},
    {"cam.base_radius", "m", "base-circle radius R0 of the cam", AT(cam_base_radius), SAME(0.04), 0,
     INF, REAL | GT, CAM, NULL, 0},
    {"cam.eccentricity", "m", "eccentricity e of the follower", AT(cam_eccentricity), SAME(0.0),
     -INF, INF, REAL, CAM, NULL, 0},
    {"cam.friction", "1", "friction coefficient f at the cam contact", AT(cam_friction),
     SAME(0.05), 0, 1, REAL | LT, CAM, NULL, 0},
    {"cycle.t_max", "s", "longest a cycle may last before it is reported as stalled",
     AT(cycle_t_max), SAME(10.0), 0, INF, REAL | GT, BOTH, NULL, 0},
    {"solver.method", "", "integration method: 0 dopri5, 1 rk4 (fixed step), 2 rodas4 (stiff, order 4), 3 rodas5p (stiff, order 5; the default)",
     AT(solver_method), SAME(3.0), 0, 3, ENUM, BOTH, method_labels, 4},
    {"solver.rtol", "1", "relative tolerance of the integrator", AT(solver_rtol), SAME(1e-6), 1e-12,
     0.1, REAL, BOTH, NULL, 0},
    {"solver.max_steps", "1", "most integration steps one dose_step or dose_run_cycle may take",
     AT(solver_max_steps), SAME(1e7), 1, 1e12, INT, BOTH, NULL, 0},
    {"solver.fixed_step", "s", "step size of the fixed-step method (rk4)", AT(solver_fixed_step),
     SAME(1e-6), 0, 1, REAL | GT, BOTH, NULL, 0},
};

enum { TABLE_SIZE = (int)(sizeof table / sizeof table[0]) };

int dose_param_count(void) { return TABLE_SIZE; }

int dose_param_find(const char *name) { return dose_params_find(name); }

int dose_params_find(const char *name)
{
    if (name == NULL) return DOSE_EUNKNOWN;
    for (int i = 0; i < TABLE_SIZE; i++)
        if (strcmp(table[i].name, name) == 0) return i;
    return DOSE_EUNKNOWN;
}

const char *dose_params_name(int index) { return table[index].name; }

double *dose_params_slot(model_params_t *p, int index)
{
    return (double *)(void *)((char *)p + table[index].offset);
}

double dose_params_value(const model_params_t *p, int index)
{
    return *(const double *)(const void *)((const char *)p + table[index].offset);
}

void dose_params_set_defaults(model_params_t *p, int drive)
{
    memset(p, 0, sizeof *p);
    for (int i = 0; i < TABLE_SIZE; i++)
        *dose_params_slot(p, i) = drive == DOSE_DRIVE_CAM ? table[i].default_cam : table[i].default_hydraulic;
}

int dose_params_check_value(int index, double value, char *msg, size_t msg_size)
{
    const param_entry_t *e = &table[index];
    int kind = e->flags & DOSE_PARAM_KIND_MASK;
    if (!isfinite(value)) {
        snprintf(msg, msg_size, "%s = %g: must be a finite number", e->name, value);
        return DOSE_EINVAL;
    }
    if (kind == ENUM && (value != floor(value) || value < e->min || value > e->max)) {
        int n = snprintf(msg, msg_size, "%s = %g: must be one of", e->name, value);
        for (int k = 0; k < e->nlabels && n > 0 && (size_t)n < msg_size; k++)
            n += snprintf(msg + n, msg_size - (size_t)n, "%s %d (%s)", k ? "," : "", k, e->labels[k]);
        return DOSE_ERANGE;
    }
    if (kind == INT && value != floor(value)) {
        snprintf(msg, msg_size, "%s = %g: must be a whole number", e->name, value);
        return DOSE_ERANGE;
    }
    int below = (e->flags & GT) ? !(value > e->min) : !(value >= e->min);
    int above = (e->flags & LT) ? !(value < e->max) : !(value <= e->max);
    if (below || above) {
        if (e->max == INF)
            snprintf(msg, msg_size, "%s = %g: must be %s %g", e->name, value, (e->flags & GT) ? ">" : ">=",
                     e->min);
        else
            snprintf(msg, msg_size, "%s = %g: must be in %s%g, %g%s", e->name, value,
                     (e->flags & GT) ? "(" : "[", e->min, e->max, (e->flags & LT) ? ")" : "]");
        return DOSE_ERANGE;
    }
    return DOSE_OK;
}

int dose_params_label_value(int index, const char *label, double *value)
{
    const param_entry_t *e = &table[index];
    for (int k = 0; k < e->nlabels; k++)
        if (strcmp(e->labels[k], label) == 0) {
            *value = (double)k;
            return DOSE_OK;
        }
    return DOSE_EUNKNOWN;
}

int dose_param_info(int index, dose_param_info_t *info)
{
    if (info == NULL || index < 0 || index >= TABLE_SIZE || info->size < sizeof(uint32_t))
        return DOSE_EINVAL;
    const param_entry_t *e = &table[index];
    dose_param_info_t full;
    memset(&full, 0, sizeof full);
    full.size = info->size < sizeof full ? info->size : (uint32_t)sizeof full;
    full.flags = e->flags;
    full.drives = e->drives;
    full.nlabels = e->nlabels;
    full.name = e->name;
    full.unit = e->unit;
    full.doc = e->doc;
    full.labels = e->labels;
    full.default_cam = e->default_cam;
    full.default_hydraulic = e->default_hydraulic;
    full.min = e->min;
    full.max = e->max;
    /* An older caller's smaller struct gets its prefix only. */
    memcpy(info, &full, full.size);
    return DOSE_OK;
}

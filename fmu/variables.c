/*
 * variables.c - the FMU's variable list (variables.h): the library's parameters through
 * dose_param_info, in the order of its table, between the FMU's own inputs and its outputs.
 *
 * Value references: the FMU's own variables 1, 2, ... in the order of `own` below (time is 1); the library's
 * parameter of table index i, 1000 + i. The parameters a drive does not use are left out of its
 * FMU. The consumer's pressure line.delivery_pressure is an input (it may change at every step,
 * as a downstream model's pressure does); the parameters whose change between two steps the
 * model takes as it comes (boundary pressures, the solver, the stall limit) are tunable, every
 * other one fixed: a change of geometry, masses or laws in the middle of a stroke is not a
 * physical event, and the state would not fit it.
 */
#include "variables.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "dose.h"

#define PARAM_VR_BASE 1000u

static const char *const controller_labels[] = {"limit_switch", "external"};
static const char *const mode_labels[] = {"stuck", "slide_forward", "slide_back", "at_bottom", "at_top"};

/* What a drive must report (dose_drive_info_t.reports) for its FMU to have a variable: ANY every
 * drive, SHAFT a motor-driven shaft, POWER a power chamber, CAM a cam. */
enum { ANY = 0, SHAFT = DOSE_REPORTS_SHAFT, POWER = DOSE_REPORTS_POWER_CHAMBER, CAM = DOSE_REPORTS_CAM };

typedef struct own_variable {
    const char *name, *description, *unit;
    fmu_type_t type;
    fmu_causality_t causality;
    fmu_variability_t variability;
    fmu_source_t source;
    size_t offset;
    int requires; /* DOSE_REPORTS_* the drive must have */
} own_variable_t;

#define STATE(field) offsetof(dose_state_t, field)
#define SAMPLE(field) offsetof(dose_sample_t, field)
#define CYC(field) offsetof(dose_cycle_t, field)
#define OUT_REAL(name, doc, unit, source, offset, requires) \
    {name, doc, unit, FMU_REAL, FMU_OUTPUT, FMU_CONTINUOUS, source, offset, requires}
#define LAST_REAL(name, doc, unit, offset, requires) \
    {name, doc, unit, FMU_REAL, FMU_OUTPUT, FMU_DISCRETE, FMU_FROM_LAST, offset, requires}
/* the figures of a cycle, for the cycle under way (cycle.*) and the last one (last_cycle.*) */
#define FIGURES(prefix, what, MAKE)                                                                             \
    MAKE(prefix "t_start", "model time " what " began", "s", CYC(t_start), ANY),                          \
    MAKE(prefix "duration", "duration of " what, "s", CYC(duration), ANY),                                 \
    MAKE(prefix "forward_duration", "delivery stroke of " what " (hydraulic: until x = L; cam: the rise)", \
         "s", CYC(forward_duration), ANY),                                                                 \
    MAKE(prefix "v_delivered", "volume delivered in " what, "m^3", CYC(v_delivered), ANY),                 \
    MAKE(prefix "v_intake", "volume drawn from the tank in " what, "m^3", CYC(v_intake), ANY),            \
    MAKE(prefix "volumetric_efficiency", "v_delivered / (A2 L) of " what, "1", CYC(volumetric_efficiency), ANY), \
    MAKE(prefix "p_disp_max", "highest dispenser pressure in " what, "Pa", CYC(p_disp_max), ANY),         \
    MAKE(prefix "p_disp_min", "lowest dispenser pressure in " what, "Pa", CYC(p_disp_min), ANY),          \
    MAKE(prefix "p_pow_max", "highest power-chamber pressure in " what, "Pa", CYC(p_pow_max), POWER),       \
    MAKE(prefix "omega_min", "lowest driven-shaft speed in " what, "rad/s", CYC(omega_min), SHAFT),         \
    MAKE(prefix "omega_max", "highest driven-shaft speed in " what, "rad/s", CYC(omega_max), SHAFT),        \
    MAKE(prefix "motor_torque_max", "highest motor torque in " what, "N*m", CYC(motor_torque_max), SHAFT),  \
    MAKE(prefix "e_motor", "energy the motor gave in " what, "J", CYC(e_motor), SHAFT),                     \
    MAKE(prefix "mean_power", "mean motor power of " what, "W", CYC(mean_power), SHAFT),                    \
    MAKE(prefix "pressure_angle_max", "largest cam pressure angle in " what, "rad", CYC(pressure_angle_max), CAM)
#define CURRENT_REAL(name, doc, unit, offset, requires) OUT_REAL(name, doc, unit, FMU_FROM_CYCLE, offset, requires)

static const own_variable_t own[] = {
    {"time", "model time", "s", FMU_REAL, FMU_INDEPENDENT, FMU_CONTINUOUS, FMU_FROM_TIME, 0, ANY},
    {"u", "motor command (0 off .. 1 on), obeyed when controller = external", "1", FMU_REAL, FMU_INPUT,
     FMU_CONTINUOUS, FMU_FROM_U, 0, ANY},
    {"controller", "who commands the motor: the built-in limit-switch controller of dosesim run, or the input u",
     "", FMU_ENUMERATION, FMU_PARAMETER, FMU_FIXED, FMU_FROM_CONTROLLER, 0, ANY},
    OUT_REAL("phi", "driven-shaft angle", "rad", FMU_FROM_STATE, STATE(phi), SHAFT),
    OUT_REAL("omega", "driven-shaft speed", "rad/s", FMU_FROM_STATE, STATE(omega), SHAFT),
    OUT_REAL("x", "plunger displacement (0 bottom .. plunger.stroke top)", "m", FMU_FROM_STATE, STATE(x), ANY),
    OUT_REAL("v", "plunger speed (> 0 delivery)", "m/s", FMU_FROM_STATE, STATE(v), ANY),
    OUT_REAL("p_pow", "power-chamber pressure (absolute)", "Pa", FMU_FROM_STATE, STATE(p_pow), POWER),
    OUT_REAL("p_disp", "dispenser-chamber pressure (absolute)", "Pa", FMU_FROM_STATE, STATE(p_disp), ANY),
    OUT_REAL("v_out", "volume delivered to the consumer since the start", "m^3", FMU_FROM_STATE, STATE(v_out), ANY),
    OUT_REAL("v_in", "volume drawn from the tank since the start", "m^3", FMU_FROM_STATE, STATE(v_in), ANY),
    OUT_REAL("e_motor", "energy given by the motor shaft since the start", "J", FMU_FROM_STATE, STATE(e_motor), SHAFT),
    OUT_REAL("u_applied", "motor command applied at the end of the step", "1", FMU_FROM_STATE, STATE(u), ANY),
    {"mode", "plunger mode of the hybrid automaton", "", FMU_ENUMERATION, FMU_OUTPUT, FMU_DISCRETE, FMU_FROM_MODE,
     0, ANY},
    OUT_REAL("q_delivery", "flow to the consumer (delivery valve)", "m^3/s", FMU_FROM_SAMPLE, SAMPLE(q_delivery), ANY),
    OUT_REAL("q_supply", "flow from the tank (supply valve)", "m^3/s", FMU_FROM_SAMPLE, SAMPLE(q_supply), ANY),
    OUT_REAL("q_unload", "flow from the power chamber to the pump inlet", "m^3/s", FMU_FROM_SAMPLE, SAMPLE(q_unload),
             POWER),
    OUT_REAL("motor_torque", "torque at the motor shaft", "N*m", FMU_FROM_SAMPLE, SAMPLE(motor_torque), SHAFT),
    OUT_REAL("drive_torque", "motor torque on the driven shaft (through the gear)", "N*m", FMU_FROM_SAMPLE,
             SAMPLE(drive_torque), SHAFT),
    OUT_REAL("load_torque", "load torque on the driven shaft (pump or cam follower)", "N*m", FMU_FROM_SAMPLE,
             SAMPLE(load_torque), SHAFT),
    OUT_REAL("pressure_angle", "cam pressure angle", "rad", FMU_FROM_SAMPLE, SAMPLE(pressure_angle), CAM),
    FIGURES("cycle.", "the cycle under way", CURRENT_REAL),
    {"cycle.flags", "flags of the cycle under way: 1 stalled, 2 cavitation, 4 stiff", "", FMU_INTEGER, FMU_OUTPUT,
     FMU_DISCRETE, FMU_FROM_CYCLE_FLAGS, 0, ANY},
    FIGURES("last_cycle.", "the last cycle that ended", LAST_REAL),
    {"last_cycle.flags", "flags of the last cycle that ended: 1 stalled, 2 cavitation, 4 stiff", "", FMU_INTEGER,
     FMU_OUTPUT, FMU_DISCRETE, FMU_FROM_LAST_FLAGS, 0, ANY},
    {"cycles", "cycles ended since the initialization", "", FMU_INTEGER, FMU_OUTPUT, FMU_DISCRETE, FMU_FROM_CYCLES, 0,
     ANY},
};

enum { N_OWN = (int)(sizeof own / sizeof own[0]), N_OWN_LEADING = 3 /* time, u, controller: before the parameters */ };

static const char *const tunable[] = {
    "line.supply_pressure", "pump.inlet_pressure", "line.power_overflow_pressure", "line.dispenser_overflow_pressure",
    "liquid.vapor_pressure", "cycle.t_max", "solver.method", "solver.rtol", "solver.max_steps", "solver.fixed_step",
};
#define DELIVERY_PRESSURE "line.delivery_pressure"

/* a parameter's DOSE_USED_BY_* bit of the drive (dose.h: 1 << drive) */
static int drive_mask(int drive) { return 1 << drive; }

static int drive_reports(int drive)
{
    dose_drive_info_t info = {sizeof info, NULL, NULL, 0};
    return dose_drive_info(drive, &info) == DOSE_OK ? info.reports : 0;
}

static int is_tunable(const char *name)
{
    for (size_t k = 0; k < sizeof tunable / sizeof tunable[0]; k++)
        if (strcmp(tunable[k], name) == 0) return 1;
    return 0;
}

static void own_variable(int k, fmu_variable_t *v)
{
    const own_variable_t *o = &own[k];
    memset(v, 0, sizeof *v);
    v->vr = (unsigned)k + 1u;
    v->name = o->name, v->description = o->description, v->unit = o->unit;
    v->type = o->type, v->causality = o->causality, v->variability = o->variability;
    v->source = o->source, v->offset = o->offset, v->index = -1;
    v->min = -HUGE_VAL, v->max = HUGE_VAL;
    if (o->source == FMU_FROM_U) v->has_start = 1, v->start = 0.0, v->min = 0.0, v->max = 1.0;
    if (o->source == FMU_FROM_CONTROLLER) {
        v->enum_type = "Controller", v->labels = controller_labels, v->nlabels = 2;
        v->has_start = 1, v->start = FMU_CONTROL_LIMIT_SWITCH;
    }
    if (o->source == FMU_FROM_MODE) v->enum_type = "Mode", v->labels = mode_labels, v->nlabels = 5;
}

/* The library's parameter `index` as an FMU variable; 0, or -1 if the drive does not use it. */
static int parameter_variable(int drive, int index, fmu_variable_t *v)
{
    dose_param_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    if (dose_param_info(index, &info) != DOSE_OK || !(info.drives & drive_mask(drive))) return -1;
    memset(v, 0, sizeof *v);
    v->vr = PARAM_VR_BASE + (unsigned)index;
    v->name = info.name, v->description = info.doc, v->unit = info.unit;
    v->source = FMU_FROM_PARAMETER, v->index = index;
    v->has_start = 1;
    if (dose_param_default(index, drive, &v->start) != DOSE_OK) return -1;
    v->min = info.min, v->max = info.max;
    switch (info.flags & DOSE_PARAM_KIND_MASK) {
    case DOSE_PARAM_ENUM:
        v->type = FMU_ENUMERATION, v->enum_type = info.name, v->labels = info.labels, v->nlabels = info.nlabels;
        v->unit = "";
        break;
    case DOSE_PARAM_INTEGER:
        /* an fmi2Integer is 32 bits: the table's larger bounds are cut to what it can carry */
        v->type = FMU_INTEGER, v->unit = "";
        if (v->max > 2147483647.0) v->max = 2147483647.0;
        if (v->min < -2147483647.0) v->min = -2147483647.0;
        break;
    default:
        v->type = FMU_REAL;
    }
    if (strcmp(info.name, DELIVERY_PRESSURE) == 0) {
        v->causality = FMU_INPUT, v->variability = FMU_CONTINUOUS;
    } else {
        v->causality = FMU_PARAMETER, v->variability = is_tunable(info.name) ? FMU_TUNABLE : FMU_FIXED;
    }
    return 0;
}

static int own_used(int drive, int k) { return (own[k].requires & ~drive_reports(drive)) == 0; }

int fmu_variable_count(int drive)
{
    int n = 0;
    for (int k = 0; k < N_OWN; k++) n += own_used(drive, k);
    fmu_variable_t v;
    for (int i = 0; i < dose_param_count(); i++) n += parameter_variable(drive, i, &v) == 0;
    return n;
}

int fmu_variable_at(int drive, int position, fmu_variable_t *v)
{
    if (position < 0) return -1;
    int seen = 0;
    for (int k = 0; k < N_OWN_LEADING; k++)
        if (own_used(drive, k) && seen++ == position) return own_variable(k, v), 0;
    for (int i = 0; i < dose_param_count(); i++)
        if (parameter_variable(drive, i, v) == 0 && seen++ == position) return 0;
    for (int k = N_OWN_LEADING; k < N_OWN; k++)
        if (own_used(drive, k) && seen++ == position) return own_variable(k, v), 0;
    return -1;
}

int fmu_variable_find(int drive, unsigned vr, fmu_variable_t *v)
{
    if (vr >= 1u && vr <= (unsigned)N_OWN) {
        int k = (int)vr - 1;
        if (!own_used(drive, k)) return -1;
        own_variable(k, v);
        return 0;
    }
    if (vr >= PARAM_VR_BASE && vr - PARAM_VR_BASE < (unsigned)dose_param_count())
        return parameter_variable(drive, (int)(vr - PARAM_VR_BASE), v);
    return -1;
}

int fmu_drive_valid(int drive) { return drive >= 0 && drive < dose_drive_count(); }

const char *fmu_drive_name(int drive)
{
    dose_drive_info_t info = {sizeof info, NULL, NULL, 0};
    return dose_drive_info(drive, &info) == DOSE_OK ? info.name : "(no drive)";
}

const char *fmu_drive_description(int drive)
{
    dose_drive_info_t info = {sizeof info, NULL, NULL, 0};
    return dose_drive_info(drive, &info) == DOSE_OK ? info.description : "";
}

void fmu_model_identifier(int drive, char *out, size_t size) { snprintf(out, size, "libdose_%s", fmu_drive_name(drive)); }

/* FNV-1a, 64 bits, over the bytes of text (two different offsets give the guid's 128 bits). */
static uint64_t fnv1a(uint64_t h, const char *text)
{
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) h = (h ^ *p) * 0x100000001b3ull;
    return (h ^ 0xffu) * 0x100000001b3ull; /* a field separator */
}

static void digest_number(uint64_t h[2], double x)
{
    char text[40];
    snprintf(text, sizeof text, "%.17g", x);
    h[0] = fnv1a(h[0], text), h[1] = fnv1a(h[1], text);
}

static void digest_text(uint64_t h[2], const char *text)
{
    h[0] = fnv1a(h[0], text ? text : ""), h[1] = fnv1a(h[1], text ? text : "");
}

void fmu_guid(int drive, char *out, size_t size)
{
    uint64_t h[2] = {0xcbf29ce484222325ull, 0x84222325cbf29ce4ull};
    digest_text(h, "libdose FMU 1");
    digest_text(h, dose_version_string());
    char identifier[FMU_IDENTIFIER_SIZE];
    fmu_model_identifier(drive, identifier, sizeof identifier);
    digest_text(h, identifier);
    int n = fmu_variable_count(drive);
    for (int k = 0; k < n; k++) {
        fmu_variable_t v;
        fmu_variable_at(drive, k, &v);
        digest_number(h, (double)v.vr);
        digest_text(h, v.name), digest_text(h, v.description), digest_text(h, v.unit);
        digest_number(h, (double)v.type), digest_number(h, (double)v.causality), digest_number(h, (double)v.variability);
        if (v.has_start) digest_number(h, v.start);
        else digest_text(h, "no start");
        digest_number(h, v.min), digest_number(h, v.max);
        for (int j = 0; j < v.nlabels; j++) digest_text(h, v.labels[j]);
    }
    snprintf(out, size, "{%08x-%04x-%04x-%04x-%012llx}", (unsigned)(h[0] >> 32), (unsigned)(h[0] >> 16) & 0xffffu,
             (unsigned)h[0] & 0xffffu, (unsigned)(h[1] >> 48), (unsigned long long)(h[1] & 0xffffffffffffull));
}

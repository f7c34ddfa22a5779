/* The one table of parameters: the shared ones here, each drive's own from the drive (drive.h),
 * composed into one list: a drive's sections follow the shared parameter they name. Every other
 * place (dose_set, the command line, Python, the docs) reads this table. */
#include "model/params.h"
#include "text/format.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "model/drive.h"
#include "model/model_internal.h"

#define INF DOSE_PARAM_INF
enum { REAL = DOSE_PARAM_REAL, INT = DOSE_PARAM_INTEGER, ENUM = DOSE_PARAM_ENUM };
enum { GT = DOSE_PARAM_MIN_OPEN, LT = DOSE_PARAM_MAX_OPEN };

static const char *const method_labels[] = {"dopri5", "rk4", "rodas4", "rodas5p"};

#define AT(field) offsetof(model_params_t, field)

/* The defaults are the hydraulic drive's; the cam drive gives its own where they differ. */
static const dose_param_entry_t shared[] = {
    {"motor.sync_speed", "rad/s", "synchronous speed w0 of the motor (0.1..1e5 rad/s: 1 rpm to 1e6 rpm, beyond any motor)", AT(motor_sync_speed), 157.08, 0.1, 1e5, REAL,
     NULL, 0},
    {"motor.breakdown_torque", "N*m", "breakdown (maximum) torque M_k of the Kloss characteristic (1e-6..1e7 N*m: micromotors to mill drives)",
     AT(motor_breakdown_torque), 5.7, 1e-6, 1e7, REAL, NULL, 0},
    {"motor.critical_slip", "1", "slip s_k at the breakdown torque (1e-3..10: no induction motor breaks down nearer synchronism)", AT(motor_critical_slip), 0.36, 1e-3, 10, REAL,
     NULL, 0},
    {"motor.inertia", "kg*m^2", "moment of inertia of the motor rotor (at most 1e12 kg*m^2: an idealized flywheel that holds its speed)",
     AT(motor_inertia), 8e-4, 0, 1e12, REAL, NULL, 0},
    {"gear.ratio", "1", "gear ratio i = motor speed / driven-shaft speed (1e-3..1e5: the range of real gear trains)", AT(gear_ratio), 1.0, 1e-3, 1e5, REAL, NULL,
     0},
    {"gear.efficiency", "1", "efficiency of the gearbox (0.01..1: a drive that loses more is no drive)", AT(gear_efficiency), 1.0, 0.01, 1, REAL, NULL, 0},
    {"shaft.inertia", "kg*m^2", "moment of inertia of the driven shaft (pump or cam) and its load (at most 1e12 kg*m^2: an idealized "
     "flywheel)", AT(shaft_inertia), 2e-4, 0, 1e12, REAL, NULL, 0},
    {"shaft.viscous_friction", "N*m*s/rad", "viscous friction b of the driven shaft (at most 1e4 N*m*s/rad)", AT(shaft_viscous_friction),
     1e-4, 0, 1e4, REAL, NULL, 0},
    {"plunger.stroke", "m", "stroke L of the plunger (1e-5..10 m: 10 um micro-dosers to 10 m rams)", AT(plunger_stroke), 0.020, 1e-5, 10, REAL, NULL, 0},
    {"plunger.mass", "kg", "reduced mass m of the moving parts (1e-6..1e5 kg)", AT(plunger_mass), 1.5, 1e-6, 1e5, REAL, NULL, 0},
    {"spring.rate", "N/m", "rate c of the return spring (at most 1e10 N/m, a steel block's)", AT(spring_rate), 5000.0, 0, 1e10, REAL, NULL, 0},
    {"spring.preload", "m", "pre-compression x0 of the return spring at x = 0 (at most 10 m)", AT(spring_preload), 0.020, 0, 10,
     REAL,
     NULL, 0},
    {"friction.static", "N", "static friction force F0 of the moving parts (at most 1e8 N)", AT(friction_static), 20.0, 0, 1e8,
     REAL,
     NULL, 0},
    DOSE_CYLINDER_PARAMS("dispenser", dispenser, AT(dispenser), 0.020, 2e-6, 0.005, 2.2e9),
    {"line.supply_pressure", "Pa", "pressure in the supply tank (absolute; at most 1e10 Pa, 10 times the highest-pressure pumps')", AT(supply_pressure),
     1.5e5, 0, 1e10, REAL,
     NULL, 0},
    {"line.delivery_pressure", "Pa", "pressure of the consumer (absolute; at most 1e10 Pa)", AT(delivery_pressure), 6.0e6, 0, 1e10, REAL,
     NULL, 0},
    {"line.dispenser_overflow_pressure", "Pa", "constant pressure p8 in the dispenser's rod chamber",
     AT(dispenser_overflow_pressure), 1e5, 0, 1e10, REAL, NULL, 0},
    {"valve.supply_conductance", "m^4/(s*N^0.5)", "conductance G_supply of the supply check valve (at most 1e-2: a 1 m pipe)",
     AT(supply_conductance), 2e-7, 0, 1e-2, REAL, NULL, 0},
    {"valve.delivery_conductance", "m^4/(s*N^0.5)", "conductance G_press of the delivery check valve (at most 1e-2)",
     AT(delivery_conductance), 6e-8, 0, 1e-2, REAL, NULL, 0},
    {"valve.transition_pressure", "Pa", "regularization pressure of the valves' square-root law (0: the exact law)",
     AT(transition_pressure), 0.0, 0, 1e10, REAL, NULL, 0},
    {"liquid.vapor_pressure", "Pa", "vapour pressure of the liquid (cavitation below it)", AT(vapor_pressure), 2.3e3, 0,
     1e10, REAL, NULL, 0},
    {"cycle.t_max", "s", "longest a cycle may last before it is reported as stalled (1e-6..1e9 s)", AT(cycle_t_max), 10.0,
     1e-6, 1e9, REAL, NULL, 0},
    {"solver.method", "",
     "integration method: 0 dopri5, 1 rk4 (fixed step), 2 rodas4 (stiff, order 4), 3 rodas5p (stiff, order 5; the "
     "default)",
     AT(solver_method), 3.0, 0, 3, ENUM, method_labels, 4},
    {"solver.rtol", "1", "relative tolerance of the integrator", AT(solver_rtol), 1e-6, 1e-12, 0.1, REAL, NULL, 0},
    {"solver.max_steps", "1", "most integration steps one dose_run_cycle may take", AT(solver_max_steps),
     1e7, 1, 1e12, INT, NULL, 0},
    /* CVODE's mxstep is 500 per call, for BDF steps that span much of a transient; an explicit
     * method's steps here are held near 1e-5 s by stability, so 500 would end a 10 ms tick. 1e5
     * (dose_ode_set_max_steps' default) lets such a method cover about a second of model time in
     * one call and ends a runaway call (dt = 1e300) within a fraction of a second (docs/model.md). */
    {"solver.max_steps_per_tick", "1", "most integration steps one dose_step may take",
     AT(solver_max_steps_per_tick), 1e5, 1, 1e12, INT, NULL, 0},
    {"solver.fixed_step", "s", "step size of the fixed-step method (rk4; 1e-12..1 s)", AT(solver_fixed_step), 1e-6, 1e-12, 1, REAL,
     NULL, 0},
};
#undef AT

enum { N_SHARED = (int)(sizeof shared / sizeof shared[0]) };

/* Where a table index leads: a shared entry (owner -1) or one of a drive's. */
typedef struct located {
    const dose_param_entry_t *entry;
    int owner;
} located_t;

/* Visits one located entry of the walk; a nonzero return stops it there. */
typedef int (*entry_visitor_t)(void *ctx, int index, const located_t *at);

/* Walk the composed table: the shared entries, each followed by the sections anchored to it,
 * then the sections anchored to none, calling visit on each in order. Returns the index where
 * visit stopped the walk, or the number of entries when it went to the end. */
static int each_entry(entry_visitor_t visit, void *ctx)
{
    int k = 0, ndrives = dose_drive_count();
    for (int i = 0; i <= N_SHARED; i++) {
        const char *anchor = i < N_SHARED ? shared[i].name : NULL;
        if (i < N_SHARED) {
            located_t at = {&shared[i], -1};
            if (visit != NULL && visit(ctx, k, &at)) return k;
            k++;
        }
        for (int d = 0; d < ndrives; d++) {
            const dose_drive_t *drive = dose_drive_at(d);
            for (int s = 0; s < drive->nsections; s++) {
                const dose_param_section_t *sec = &drive->param_sections[s];
                /* the first letters first: this walk is every lookup's, and most anchors differ there */
                int here = anchor == NULL ? sec->after == NULL
                                          : sec->after != NULL && sec->after[0] == anchor[0] && strcmp(sec->after, anchor) == 0;
                if (!here) continue;
                for (int e = 0; e < sec->count; e++, k++) {
                    located_t at = {&sec->entries[e], d};
                    if (visit != NULL && visit(ctx, k, &at)) return k;
                }
            }
        }
    }
    return k;
}

typedef struct index_search {
    int index;
    located_t found;
} index_search_t;

static int is_index(void *ctx, int index, const located_t *at)
{
    index_search_t *search = ctx;
    if (index != search->index) return 0;
    search->found = *at;
    return 1;
}

int dose_params_count(void) { return each_entry(NULL, NULL); }

static located_t locate_entry(int index)
{
    index_search_t search = {index, {NULL, -1}};
    each_entry(is_index, &search);
    return search.found;
}

int dose_param_count(void) { return dose_params_count(); }

int dose_param_find(const char *name) { return dose_params_find(name); }

typedef struct name_search {
    const char *name;
    int found;
} name_search_t;

static int has_name(void *ctx, int index, const located_t *at)
{
    (void)index;
    name_search_t *search = ctx;
    const char *name = at->entry->name;
    /* the first letters first: most names differ there */
    search->found = name[0] == search->name[0] && strcmp(name, search->name) == 0;
    return search->found;
}

/* One walk of the table: dose_set finds its parameter in linear time (a lookup by index in a
 * loop over the names made every dose_set quadratic in the table's length) */
int dose_params_find(const char *name)
{
    if (name == NULL) return DOSE_EUNKNOWN;
    name_search_t search = {name, 0};
    int index = each_entry(has_name, &search);
    return search.found ? index : DOSE_EUNKNOWN;
}

const char *dose_params_name(int index) { return locate_entry(index).entry->name; }

/* Where the value of a located entry lives, in bytes from the start of the model. */
static size_t value_offset(const located_t *at)
{
    size_t base = at->owner < 0 ? offsetof(dose_model_t, params)
                                : offsetof(dose_model_t, drive_params) + dose_drive_params_offset(at->owner);
    return base + at->entry->offset;
}

double *dose_params_slot(dose_model_t *m, int index)
{
    located_t at = locate_entry(index);
    return (double *)(void *)((char *)m + value_offset(&at));
}

double dose_params_value(const dose_model_t *m, int index)
{
    located_t at = locate_entry(index);
    return *(const double *)(const void *)((const char *)m + value_offset(&at));
}

/* The default of a located entry for a drive: the drive's own for a shared one, if it gives one. */
static double default_for(const located_t *at, int drive)
{
    if (at->owner < 0) {
        const dose_drive_t *d = dose_drive_at(drive);
        for (int k = 0; d != NULL && k < d->ndefaults; k++)
            if (strcmp(d->defaults[k].name, at->entry->name) == 0) return d->defaults[k].value;
    }
    return at->entry->def;
}

/* The drives (as a DOSE_USED_BY_* mask) that use a located entry. */
static int used_by(const located_t *at)
{
    if (at->owner >= 0) return 1 << at->owner;
    int mask = 0;
    for (int d = 0, n = dose_drive_count(); d < n; d++) {
        const char *const *unused = dose_drive_at(d)->unused_prefixes;
        int uses = 1;
        for (int k = 0; unused != NULL && unused[k] != NULL; k++)
            if (strncmp(at->entry->name, unused[k], strlen(unused[k])) == 0) uses = 0;
        if (uses) mask |= 1 << d;
    }
    return mask;
}

static int set_default(void *ctx, int index, const located_t *at)
{
    (void)index;
    dose_model_t *m = ctx;
    *(double *)(void *)((char *)m + value_offset(at)) = default_for(at, m->drive);
    return 0;
}

void dose_params_set_defaults(dose_model_t *m)
{
    memset(&m->params, 0, sizeof m->params);
    memset(m->drive_params, 0, sizeof m->drive_params);
    each_entry(set_default, m);
}

typedef struct visit_values {
    const dose_model_t *m;
    dose_params_visitor_t visit;
    void *ctx;
} visit_values_t;

static int visit_value(void *ctx, int index, const located_t *at)
{
    const visit_values_t *v = ctx;
    double value = *(const double *)(const void *)((const char *)v->m + value_offset(at));
    v->visit(v->ctx, index, at->entry, used_by(at), value);
    return 0;
}

void dose_params_each(const dose_model_t *m, dose_params_visitor_t visit, void *ctx)
{
    visit_values_t v = {m, visit, ctx};
    each_entry(visit_value, &v);
}

int dose_params_check_value(int index, double value, char *msg, size_t msg_size)
{
    const dose_param_entry_t *e = locate_entry(index).entry;
    int kind = e->flags & DOSE_PARAM_KIND_MASK;
    if (!isfinite(value)) {
        DOSE_SNPRINTF(msg, msg_size, "%s = %g: must be a finite number", e->name, value);
        return DOSE_EINVAL;
    }
    /* a subnormal value is no design's (it is 0 or a slip of the exponent) and its reciprocals
     * overflow: refused for every parameter */
    if (fpclassify(value) == FP_SUBNORMAL) {
        DOSE_SNPRINTF(msg, msg_size, "%s = %g: a subnormal number (below %g): use 0 or a physical value", e->name, value,
                 DBL_MIN);
        return DOSE_ERANGE;
    }
    if (kind == ENUM && (value != floor(value) || value < e->min || value > e->max)) {
        int n = DOSE_SNPRINTF(msg, msg_size, "%s = %g: must be one of", e->name, value);
        for (int k = 0; k < e->nlabels && n > 0 && (size_t)n < msg_size; k++)
            n += DOSE_SNPRINTF(msg + n, msg_size - (size_t)n, "%s %d (%s)", k ? "," : "", k, e->labels[k]);
        return DOSE_ERANGE;
    }
    if (kind == INT && value != floor(value)) {
        DOSE_SNPRINTF(msg, msg_size, "%s = %g: must be a whole number", e->name, value);
        return DOSE_ERANGE;
    }
    int below = (e->flags & GT) ? !(value > e->min) : !(value >= e->min);
    int above = (e->flags & LT) ? !(value < e->max) : !(value <= e->max);
    if (below || above) {
        if (e->max == INF)
            DOSE_SNPRINTF(msg, msg_size, "%s = %g: must be %s %g", e->name, value, (e->flags & GT) ? ">" : ">=", e->min);
        else
            DOSE_SNPRINTF(msg, msg_size, "%s = %g: must be in %s%g, %g%s", e->name, value, (e->flags & GT) ? "(" : "[",
                     e->min, e->max, (e->flags & LT) ? ")" : "]");
        return DOSE_ERANGE;
    }
    return DOSE_OK;
}

int dose_params_label_value(int index, const char *label, double *value)
{
    const dose_param_entry_t *e = locate_entry(index).entry;
    for (int k = 0; k < e->nlabels; k++)
        if (strcmp(e->labels[k], label) == 0) {
            *value = (double)k;
            return DOSE_OK;
        }
    return DOSE_EUNKNOWN;
}

int dose_param_info(int index, dose_param_info_t *info)
{
    if (info == NULL || index < 0 || index >= dose_params_count() || info->size < sizeof(uint32_t)) return DOSE_EINVAL;
    located_t at = locate_entry(index);
    const dose_param_entry_t *e = at.entry;
    dose_param_info_t full;
    memset(&full, 0, sizeof full);
    full.flags = e->flags;
    full.drives = used_by(&at);
    full.nlabels = e->nlabels;
    full.name = e->name;
    full.unit = e->unit;
    full.doc = e->doc;
    full.labels = e->labels;
    /* the two built-in drives' defaults, kept for callers of version 1.0 (dose_param_default) */
    full.default_cam = default_for(&at, DOSE_DRIVE_CAM);
    full.default_hydraulic = default_for(&at, DOSE_DRIVE_HYDRAULIC);
    full.min = e->min;
    full.max = e->max;
    return dose_struct_copy_out(info, &full, sizeof full);
}

int dose_param_default(int index, int drive, double *value)
{
    if (value == NULL || index < 0 || index >= dose_params_count() || dose_drive_at(drive) == NULL) return DOSE_EINVAL;
    located_t at = locate_entry(index);
    *value = default_for(&at, drive);
    return DOSE_OK;
}

/* The model object: creation in its own or the caller's memory, parameters, hooks, state. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "text/format.h"
#include "text/number.h"

#define ALIGN_UP(n) (((n) + 15u) & ~(size_t)15u)
/* The size of dose_state_t in version 1.0: its last member is u. A later version may add fields
 * after it; a 1.0 caller's state must still be accepted then. */
#define STATE_SIZE_V1_0 (offsetof(dose_state_t, u) + sizeof(double))

int dose_model_fail(const dose_model_t *m, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    DOSE_VSNPRINTF(m->error->text, sizeof m->error->text, fmt, ap);
    m->error->code = code;
    va_end(ap);
    return code;
}

/* A call that changed the model succeeded: no failure to report. */
static void clear_error(dose_model_t *m)
{
    m->error->code = DOSE_OK;
    m->error->text[0] = '\0';
}

/* ---- the busy guard (docs/api.md, "The error contract") ---------------------------------- */

/* Inside a hook or observer the model is in the middle of a computation: a call that changed it
 * would pull the state from under the running integrator, and freeing it would crash it. Such a
 * call is refused, changing nothing (not even dose_last_error, which belongs to the running
 * call); a free is deferred to the end of that call. */
int dose_model_refuse_busy(const dose_model_t *m)
{
    return m->guard->busy > 0 ? DOSE_EMISUSE : DOSE_OK;
}

void dose_model_enter(const dose_model_t *m) { m->guard->busy++; }

int dose_model_leave(const dose_model_t *m, int rc)
{
#ifdef DOSE_NO_MALLOC
    --m->guard->busy; /* models live in caller storage: there is nothing to free */
#else
    if (--m->guard->busy == 0 && m->guard->free_pending) free((void *)(uintptr_t)m);
#endif
    return rc;
}

size_t dose_model_size(void)
{
    size_t ode_bytes = dose_ode_size(DOSE_MODEL_MAX_STATES);
    return ode_bytes == 0 ? 0 : ALIGN_UP(sizeof(dose_model_t)) + ode_bytes;
}

/* A drive of the registry that fits the model's fixed storage (a third drive is checked here). */
static const dose_drive_t *usable_drive(int drive)
{
    const dose_drive_t *d = dose_drive_at(drive);
    if (d == NULL) return NULL;
    size_t all_params = dose_drive_params_offset(dose_drive_count());
    if (all_params > sizeof(((dose_model_t *)0)->drive_params) || d->data_size > sizeof(((dose_model_t *)0)->drive_data) ||
        d->n_states > DOSE_MODEL_MAX_STATES || d->n_roots > DOSE_MODEL_MAX_ROOTS)
        return NULL;
    return d;
}

dose_model_t *dose_model_init_in(void *mem, size_t size, int drive)
{
    const dose_drive_t *ops = usable_drive(drive);
    if (mem == NULL || ops == NULL) return NULL;
    if (((uintptr_t)mem & (sizeof(double) - 1)) != 0 || size < dose_model_size()) return NULL;
    dose_model_t *m = mem;
    memset(m, 0, sizeof *m);
    m->drive = drive;
    m->ops = ops;
    m->own_params = dose_drive_params_offset(drive);
    m->error = &m->error_storage;
    m->guard = &m->guard_storage;
    dose_params_set_defaults(m);
    dose_model_derive(m);
    void *ode_mem = (char *)mem + ALIGN_UP(sizeof(dose_model_t));
    m->ode = dose_ode_init_in(ode_mem, size - ALIGN_UP(sizeof(dose_model_t)), m->ops->n_states,
                              m->ops->rhs, m);
    if (m->ode == NULL) return NULL;
    if (dose_ode_set_roots(m->ode, m->ops->n_roots, m->ops->roots, m->ops->root_directions) != DOSE_OK)
        return NULL;
    m->stats_total.size = sizeof m->stats_total;
    dose_reset(m);
    return m;
}

dose_model_t *dose_model_new(int drive)
{
#ifdef DOSE_NO_MALLOC
    (void)drive;
    return NULL; /* no allocator in this build: dose_model_init_in places a model in caller memory */
#else
    if (usable_drive(drive) == NULL) return NULL;
    size_t size = dose_model_size();
    void *mem = malloc(size);
    if (mem == NULL) return NULL;
    dose_model_t *m = dose_model_init_in(mem, size, drive);
    if (m == NULL) {
        free(mem);
        return NULL;
    }
    m->owns_memory = 1;
    return m;
#endif
}

void dose_model_free(dose_model_t *m)
{
#ifdef DOSE_NO_MALLOC
    (void)m; /* nothing was allocated */
#else
    if (m == NULL || !m->owns_memory) return;
    if (m->guard->busy > 0)
        m->guard->free_pending = 1; /* from inside a hook: when the running call returns */
    else
        free(m);
#endif
}

int dose_model_drive(const dose_model_t *m) { return m == NULL ? DOSE_EINVAL : m->drive; }

const char *dose_last_error(const dose_model_t *m)
{
    return m == NULL ? "no model (NULL)" : m->error->text;
}

/* ---- parameters ---------------------------------------------------------------------------- */

static int lookup(const dose_model_t *m, const char *name)
{
    if (name == NULL) return dose_model_fail(m, DOSE_EINVAL, "parameter name is NULL");
    int index = dose_params_find(name);
    if (index < 0) return dose_model_fail(m, DOSE_EUNKNOWN, "unknown parameter '%s'", name);
    return index;
}

/* dose_set of the parameter at index (found once by the caller: the lookup walks the table). */
static int set_at(dose_model_t *m, int index, double value)
{
    int rc = dose_params_check_value(index, value, m->error->text, sizeof m->error->text);
    if (rc != DOSE_OK) return m->error->code = rc;
    *dose_params_slot(m, index) = value;
    dose_model_derive(m);
    m->carry = 0; /* the next tick restarts under the new value (docs/api.md, "Ticks") */
    clear_error(m);
    if (!m->follows_defaults) return DOSE_OK;
    dose_model_enter(m); /* the cam drive's initial state evaluates a cam hook */
    m->ops->initial_state(m);
    return dose_model_leave(m, DOSE_OK);
}

int dose_set(dose_model_t *m, const char *name, double value)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    int index = lookup(m, name);
    if (index < 0) return index;
    return set_at(m, index, value);
}

int dose_set_string(dose_model_t *m, const char *name, const char *text)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    int index = lookup(m, name);
    if (index < 0) return index;
    if (text == NULL) return dose_model_fail(m, DOSE_EINVAL, "%s: value is NULL", name);
    double value;
    if (dose_params_label_value(index, text, &value) == DOSE_OK) return set_at(m, index, value);
    char *end;
    value = DOSE_STRTOD(text, &end);
    while (end != text && (*end == ' ' || *end == '\t')) end++;
    if (end == text || *end != '\0') {
        dose_param_info_t info = {sizeof info, 0, 0, 0, NULL, NULL, NULL, NULL, 0, 0, 0, 0};
        dose_param_info(index, &info);
        if (info.nlabels > 0) {
            char *msg = m->error->text;
            int n = DOSE_SNPRINTF(msg, DOSE_MODEL_ERROR_SIZE, "%s = '%s': unknown label; expected", name, text);
            for (int k = 0; k < info.nlabels && n > 0 && n < DOSE_MODEL_ERROR_SIZE; k++)
                n += DOSE_SNPRINTF(msg + n, DOSE_MODEL_ERROR_SIZE - (size_t)n, "%s %s", k ? "," : "",
                              info.labels[k]);
            return m->error->code = DOSE_EUNKNOWN;
        }
        return dose_model_fail(m, DOSE_EINVAL, "%s = '%s': not a number", name, text);
    }
    return set_at(m, index, value);
}

int dose_get(const dose_model_t *m, const char *name, double *value)
{
    if (m == NULL) return DOSE_EINVAL;
    int index = lookup(m, name);
    if (index < 0) return index;
    if (value == NULL) return dose_model_fail(m, DOSE_EINVAL, "dose_get(%s): value pointer is NULL", name);
    *value = dose_params_value(m, index);
    return DOSE_OK;
}

int dose_validate(dose_model_t *m)
{
    if (m == NULL) return DOSE_EINVAL;
    int rc = dose_model_validate(m);
    if (rc == DOSE_OK) clear_error(m);
    return rc;
}

/* ---- hooks and observer -------------------------------------------------------------------- */

int dose_set_motor(dose_model_t *m, dose_motor_fn f, void *user)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    m->motor_hook = f;
    m->motor_user = f ? user : NULL;
    m->motor_table.n = 0; /* one motor at a time: a hook (or NULL, the Kloss law) replaces a table */
    m->carry = 0;
    clear_error(m);
    return DOSE_OK;
}

int dose_set_cam(dose_model_t *m, dose_cam_fn f, void *user)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    m->cam_hook = f;
    m->cam_user = f ? user : NULL;
    m->carry = 0;
    clear_error(m);
    return DOSE_OK;
}

int dose_set_observer(dose_model_t *m, dose_observer_fn f, void *user, double interval)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (!(interval >= 0.0) || !isfinite(interval))
        return dose_model_fail(m, DOSE_EINVAL, "observer interval = %g: must be a finite number >= 0", interval);
    m->observer = f;
    m->observer_user = f ? user : NULL;
    m->observer_interval = f ? interval : 0.0;
    clear_error(m);
    return DOSE_OK;
}

/* ---- state --------------------------------------------------------------------------------- */

int dose_reset(dose_model_t *m)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    dose_model_enter(m);
    dose_model_clock_set(m, 0.0);
    m->carry = 0;
    m->u = 0.0;
    m->follows_defaults = 1;
    m->ops->initial_state(m);
    clear_error(m);
    return dose_model_leave(m, DOSE_OK);
}

int dose_get_state(const dose_model_t *m, dose_state_t *s)
{
    if (m == NULL || s == NULL) return DOSE_EINVAL;
    if (s->size < sizeof(uint32_t))
        return dose_model_fail(m, DOSE_EINVAL, "dose_get_state: state.size is not set (use sizeof(dose_state_t))");
    dose_state_t full;
    memset(&full, 0, sizeof full);
    full.mode = m->mode;
    full.t = dose_model_time(m);
    full.phi = m->plant.phi;
    full.omega = m->plant.omega;
    full.x = m->plant.x;
    full.v = m->plant.v;
    full.p_pow = m->plant.p_pow;
    full.p_disp = m->plant.p_disp;
    full.p7 = m->derived.p7;
    full.p8 = m->params.dispenser_overflow_pressure;
    full.v_out = m->plant.v_out;
    full.v_in = m->plant.v_in;
    full.e_motor = m->plant.e_motor;
    full.u = m->u;
    return dose_struct_copy_out(s, &full, sizeof full);
}

/* The rules every drive shares: finite values, u in [0, 1]; then the drive's. */
static int check_state(const dose_model_t *m, const dose_state_t *s)
{
    const double values[] = {s->t, s->phi, s->omega, s->x, s->v, s->p_pow, s->p_disp,
                             s->v_out, s->v_in, s->e_motor, s->u};
    static const char *const names[] = {"t", "phi", "omega", "x", "v", "p_pow", "p_disp",
                                        "v_out", "v_in", "e_motor", "u"};
    for (size_t i = 0; i < sizeof values / sizeof values[0]; i++)
        if (!isfinite(values[i]))
            return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: %s = %g: must be finite", names[i], values[i]);
    if (s->u < 0.0 || s->u > 1.0)
        return dose_model_fail(m, DOSE_ERANGE, "dose_set_state: u = %g: must be in [0, 1]", s->u);
    return m->ops->check_state(m, s);
}

static int set_state(dose_model_t *m, const dose_state_t *s);

int dose_set_state(dose_model_t *m, const dose_state_t *s)
{
    if (m == NULL || s == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    dose_model_enter(m); /* the cam drive's rules evaluate a cam hook */
    return dose_model_leave(m, set_state(m, s));
}

static int set_state(dose_model_t *m, const dose_state_t *s)
{
    /* every field of version 1.0 is needed; fields a newer caller adds beyond ours are ignored */
    if (s->size < STATE_SIZE_V1_0)
        return dose_model_fail(m, DOSE_EINVAL, "dose_set_state: state.size = %u: must be at least %u (sizeof(dose_state_t))",
                          (unsigned)s->size, (unsigned)STATE_SIZE_V1_0);
    int rc = check_state(m, s);
    if (rc != DOSE_OK) return rc;
    dose_model_clock_set(m, s->t);
    m->carry = 0;
    m->u = s->u;
    m->plant.phi = s->phi;
    m->plant.omega = s->omega;
    m->plant.p_disp = s->p_disp;
    m->plant.v_out = s->v_out;
    m->plant.v_in = s->v_in;
    m->plant.e_motor = s->e_motor;
    /* a drive's segment start packs and unpacks through the origin (the cam's phi): from a zero
     * one the state set is the state given, to the bit, whatever run came before (run.c,
     * dose_run_begin) */
    memset(&m->origin, 0, sizeof m->origin);
    m->ops->apply_state(m, s);
    m->follows_defaults = 0;
    clear_error(m);
    return DOSE_OK;
}

int dose_get_sample(const dose_model_t *m, dose_sample_t *s)
{
    if (m == NULL || s == NULL) return DOSE_EINVAL;
    if (s->size < sizeof(uint32_t))
        return dose_model_fail(m, DOSE_EINVAL, "dose_get_sample: sample.size is not set (use sizeof(dose_sample_t))");
    double y[DOSE_MODEL_MAX_STATES];
    dose_sample_t full;
    m->ops->pack(m, y);
    dose_model_enter(m); /* the sample evaluates the hooks */
    m->ops->sample(m, y, &full);
    return dose_model_leave(m, dose_struct_copy_out(s, &full, sizeof full));
}

int dose_get_stats(const dose_model_t *m, dose_ode_stats_t *stats)
{
    if (m == NULL || stats == NULL) return DOSE_EINVAL;
    return dose_struct_copy_out(stats, &m->stats_total, sizeof m->stats_total);
}

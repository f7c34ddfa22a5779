/*
 * instance.c - an FMU instance over the public API of libdose (instance.h).
 *
 * The state machine is the co-simulation one of FMI 2.0, section 4.2.4: every call checks that
 * the standard allows it in the present state, and an fmi2Error puts the instance in the error
 * state, from which only reading values, restoring an FMU state, fmi2Reset and fmi2FreeInstance
 * lead on. A refused call changes nothing else. Messages go to the importer's logger and carry
 * the library's own text (dose_last_error).
 */
#include "instance.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "variables.h"

#define INSTANCE_MAGIC 0x646f7365464d5532ull /* "doseFMU2" */
#define SNAPSHOT_MAGIC "doseFMUs"

struct fmu_instance {
    uint64_t magic;
    fmu_host_t host;
    char name[128];
    char guid[40];
    int drive;
    fmu_machine_t machine;
    int logging_on;
    int category_on[FMU_N_LOG_CATEGORIES];
    dose_model_t *model; /* in `model_memory`, from the importer's allocator */
    void *model_memory;
    int controller;      /* FMU_CONTROL_* */
    double u;
    double start_time, stop_time, last_successful_time;
    int stop_defined;
    dose_cycle_run_t run;
    dose_cycle_t current, last;
    uint64_t cycles;
};

static const char *const category_names[FMU_N_LOG_CATEGORIES] = {"logStatusError", "logStatusWarning", "logCalls"};
static const char *const category_docs[FMU_N_LOG_CATEGORIES] = {
    "errors: the refused call and why (always sent)", "warnings and discarded steps (always sent)",
    "every call of the importer"};

const char *fmu_log_category_name(int k) { return category_names[k]; }
const char *fmu_log_category_description(int k) { return category_docs[k]; }

int fmu_is_instance(const fmu_instance_t *in) { return in != NULL && in->magic == INSTANCE_MAGIC; }

void *fmu_host_env(const fmu_instance_t *in) { return in->host.env; }

int fmu_drive_of(const fmu_instance_t *in) { return in->drive; }

static const char *machine_name(fmu_machine_t s)
{
    switch (s) {
    case FMU_INSTANTIATED: return "instantiated";
    case FMU_INITIALIZATION: return "initialization mode";
    case FMU_STEP_COMPLETE: return "step complete";
    case FMU_STEP_FAILED: return "step failed";
    case FMU_TERMINATED: return "terminated";
    default: return "error";
    }
}

static void vlog(const fmu_instance_t *in, fmu_status_t status, int category, const char *fmt, va_list ap)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 0)))
#endif
    ;
static void vlog(const fmu_instance_t *in, fmu_status_t status, int category, const char *fmt, va_list ap)
{
    if (in->host.log == NULL) return;
    /* errors and warnings always reach the importer; the call trace only when asked for */
    if (category == FMU_LOG_CALLS && !(in->logging_on && in->category_on[FMU_LOG_CALLS])) return;
    char message[1024];
    vsnprintf(message, sizeof message, fmt, ap);
    in->host.log(in->host.env, in->name, status, category_names[category], message);
}

static void trace(const fmu_instance_t *in, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void trace(const fmu_instance_t *in, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(in, FMU_OK, FMU_LOG_CALLS, fmt, ap);
    va_end(ap);
}

/* Log an error and enter the error state (instance.h). */
fmu_status_t fmu_fail(fmu_instance_t *in, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(in, FMU_ERROR, FMU_LOG_ERROR, fmt, ap);
    va_end(ap);
    in->machine = FMU_ERROR_STATE;
    return FMU_ERROR;
}

/* The call is allowed in the present state (a mask of fmu_machine_t), or an error says where it is. */
static int allowed(fmu_instance_t *in, const char *fn, unsigned states)
{
    if (in->machine & states) return 1;
    char where[200] = "";
    size_t n = 0;
    for (unsigned s = FMU_INSTANTIATED; s <= FMU_ERROR_STATE; s <<= 1)
        if (states & s) n += (size_t)snprintf(where + n, sizeof where - n, "%s%s", n ? ", " : "", machine_name((fmu_machine_t)s));
    fmu_fail(in, "%s: not allowed in state %s (only in: %s)", fn, machine_name(in->machine), where);
    return 0;
}

enum {
    ANY_LIVE = FMU_INSTANTIATED | FMU_INITIALIZATION | FMU_STEP_COMPLETE | FMU_STEP_FAILED | FMU_TERMINATED |
               FMU_ERROR_STATE,
    AFTER_INSTANTIATION = FMU_INITIALIZATION | FMU_STEP_COMPLETE | FMU_STEP_FAILED | FMU_TERMINATED | FMU_ERROR_STATE,
    SETTABLE = FMU_INSTANTIATED | FMU_INITIALIZATION | FMU_STEP_COMPLETE,
    STATE_CALLS = FMU_INSTANTIATED | FMU_INITIALIZATION | FMU_STEP_COMPLETE | FMU_STEP_FAILED | FMU_TERMINATED,
};

/* the instance back to what fmu_instantiate made, the logging settings kept */
static int start_over(fmu_instance_t *in)
{
    in->model = dose_model_init_in(in->model_memory, dose_model_size(), in->drive);
    if (in->model == NULL) return -1;
    in->machine = FMU_INSTANTIATED;
    in->controller = FMU_CONTROL_LIMIT_SWITCH;
    in->u = 0.0;
    in->start_time = 0.0, in->stop_time = 0.0, in->last_successful_time = 0.0, in->stop_defined = 0;
    memset(&in->run, 0, sizeof in->run);
    in->run.size = sizeof in->run;
    memset(&in->current, 0, sizeof in->current);
    in->current.size = sizeof in->current;
    in->last = in->current;
    in->cycles = 0;
    return 0;
}

fmu_instance_t *fmu_instantiate(const fmu_host_t *host, const char *fn, const char *name, const char *drive_name,
                                const char *token, int logging_on)
{
    if (host == NULL || host->allocate == NULL || host->release == NULL) return NULL;
    fmu_instance_t probe; /* for the messages before there is an instance */
    memset(&probe, 0, sizeof probe);
    probe.host = *host;
    snprintf(probe.name, sizeof probe.name, "%s", name ? name : "");
    if (name == NULL || name[0] == '\0') {
        fmu_fail(&probe, "%s: instanceName is NULL or empty", fn);
        return NULL;
    }
    const int drive = dose_drive_find(drive_name);
    if (!fmu_drive_valid(drive)) {
        fmu_fail(&probe, "%s: this FMU's drive \"%s\" is not one of the library it was built with", fn, drive_name);
        return NULL;
    }
    fmu_guid(drive, probe.guid, sizeof probe.guid);
    if (token == NULL || strcmp(token, probe.guid) != 0) {
        fmu_fail(&probe, "%s: guid %s is not this FMU's (the %s drive's: %s); the modelDescription.xml and the binary "
             "come from different builds", fn, token ? token : "(NULL)", fmu_drive_name(drive), probe.guid);
        return NULL;
    }
    if (dose_param_count() > FMU_MAX_PARAMS) {
        fmu_fail(&probe, "%s: the library has %d parameters, more than an FMU state holds (%d)", fn,
             dose_param_count(), FMU_MAX_PARAMS);
        return NULL;
    }
    fmu_instance_t *in = host->allocate(host->env, sizeof *in);
    void *memory = host->allocate(host->env, dose_model_size());
    if (in == NULL || memory == NULL) {
        if (in) host->release(host->env, in);
        if (memory) host->release(host->env, memory);
        fmu_fail(&probe, "%s: the importer's allocateMemory gave no memory", fn);
        return NULL;
    }
    *in = probe;
    in->magic = INSTANCE_MAGIC;
    in->drive = drive;
    in->model_memory = memory;
    in->logging_on = logging_on != 0;
    for (int k = 0; k < FMU_N_LOG_CATEGORIES; k++) in->category_on[k] = 1;
    if (start_over(in) != 0) {
        fmu_fail(in, "%s: the model could not be placed in the memory given", fn);
        host->release(host->env, memory);
        host->release(host->env, in);
        return NULL;
    }
    trace(in, "%s: %s FMU, libdose %s", fn, fmu_drive_name(drive), dose_version_string());
    return in;
}

void fmu_free(fmu_instance_t *in)
{
    if (!fmu_is_instance(in)) return;
    trace(in, "free the instance");
    fmu_host_t host = in->host;
    in->magic = 0;
    host.release(host.env, in->model_memory);
    host.release(host.env, in);
}

fmu_status_t fmu_set_logging(fmu_instance_t *in, const char *fn, int on, size_t n, const char *const categories[])
{
    if (!allowed(in, fn, ANY_LIVE)) return FMU_ERROR;
    if (n > 0 && categories == NULL) return fmu_fail(in, "%s: categories is NULL with nCategories = %zu", fn, n);
    int wanted[FMU_N_LOG_CATEGORIES];
    for (int k = 0; k < FMU_N_LOG_CATEGORIES; k++) wanted[k] = n == 0 ? on != 0 : in->category_on[k];
    for (size_t j = 0; j < n; j++) {
        int k = 0;
        while (k < FMU_N_LOG_CATEGORIES && (categories[j] == NULL || strcmp(categories[j], category_names[k]) != 0)) k++;
        if (k == FMU_N_LOG_CATEGORIES)
            return fmu_fail(in, "%s: unknown log category \"%s\" (the FMU has logStatusError, logStatusWarning, logCalls)",
                        fn, categories[j] ? categories[j] : "(NULL)");
        wanted[k] = on != 0;
    }
    memcpy(in->category_on, wanted, sizeof wanted);
    in->logging_on = on != 0 || n > 0 ? 1 : 0;
    trace(in, "%s: logging %s", fn, on ? "on" : "off");
    return FMU_OK;
}

/* ---- the experiment and the modes ------------------------------------------------------------ */

fmu_status_t fmu_setup(fmu_instance_t *in, const char *fn, int tolerance_defined, double tolerance, double start_time,
                       int stop_defined, double stop_time)
{
    if (!allowed(in, fn, FMU_INSTANTIATED)) return FMU_ERROR;
    if (!isfinite(start_time)) return fmu_fail(in, "%s: startTime = %g: must be finite", fn, start_time);
    if (stop_defined && !(isfinite(stop_time) && stop_time >= start_time))
        return fmu_fail(in, "%s: stopTime = %g: must be finite and >= startTime = %g", fn, stop_time, start_time);
    if (tolerance_defined && dose_set(in->model, "solver.rtol", tolerance) != DOSE_OK)
        return fmu_fail(in, "%s: tolerance: %s", fn, dose_last_error(in->model));
    in->start_time = start_time;
    in->stop_defined = stop_defined != 0;
    in->stop_time = stop_time;
    trace(in, "%s: start %g s%s", fn, start_time, stop_defined ? "" : ", no stop time");
    return FMU_OK;
}

fmu_status_t fmu_enter_initialization(fmu_instance_t *in, const char *fn)
{
    if (!allowed(in, fn, FMU_INSTANTIATED)) return FMU_ERROR;
    in->machine = FMU_INITIALIZATION;
    trace(in, "%s", fn);
    return FMU_OK;
}

fmu_status_t fmu_exit_initialization(fmu_instance_t *in, const char *fn)
{
    if (!allowed(in, fn, FMU_INITIALIZATION)) return FMU_ERROR;
    if (dose_validate(in->model) != DOSE_OK) return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model));
    /* the initial state of the parameters as they are now, at the experiment's start time */
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    if (dose_get_state(in->model, &s) != DOSE_OK) return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model));
    s.t = in->start_time;
    if (dose_set_state(in->model, &s) != DOSE_OK) return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model));
    in->current.t_start = in->start_time;
    in->last_successful_time = in->start_time;
    in->machine = FMU_STEP_COMPLETE;
    trace(in, "%s", fn);
    return FMU_OK;
}

fmu_status_t fmu_terminate(fmu_instance_t *in, const char *fn)
{
    if (!allowed(in, fn, FMU_STEP_COMPLETE | FMU_STEP_FAILED)) return FMU_ERROR;
    in->machine = FMU_TERMINATED;
    trace(in, "%s", fn);
    return FMU_OK;
}

fmu_status_t fmu_reset(fmu_instance_t *in, const char *fn)
{
    if (!allowed(in, fn, ANY_LIVE)) return FMU_ERROR;
    if (start_over(in) != 0) return fmu_fail(in, "%s: the model could not be placed anew", fn);
    trace(in, "%s", fn);
    return FMU_OK;
}

/* ---- values --------------------------------------------------------------------------------- */

static int lookup(fmu_instance_t *in, const char *fn, unsigned vr, fmu_variable_t *v)
{
    if (fmu_variable_find(in->drive, vr, v) == 0) return 1;
    fmu_fail(in, "%s: value reference %u: no such variable in the %s drive's FMU", fn, vr, fmu_drive_name(in->drive));
    return 0;
}

static double field(const void *base, size_t offset)
{
    double x;
    memcpy(&x, (const char *)base + offset, sizeof x);
    return x;
}

/* The value of v as a double (integers and enumerations too); 0, or -1 after a failure was logged. */
static int read_value(fmu_instance_t *in, const char *fn, const fmu_variable_t *v, double *x)
{
    dose_state_t s;
    dose_sample_t sample;
    switch (v->source) {
    case FMU_FROM_PARAMETER:
        if (dose_get(in->model, v->name, x) != DOSE_OK) return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model)), -1;
        return 0;
    case FMU_FROM_CONTROLLER: *x = in->controller; return 0;
    case FMU_FROM_U: *x = in->u; return 0;
    case FMU_FROM_TIME:
    case FMU_FROM_STATE:
    case FMU_FROM_MODE:
        memset(&s, 0, sizeof s);
        s.size = sizeof s;
        if (dose_get_state(in->model, &s) != DOSE_OK) return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model)), -1;
        *x = v->source == FMU_FROM_MODE ? (double)s.mode : v->source == FMU_FROM_TIME ? s.t : field(&s, v->offset);
        return 0;
    case FMU_FROM_SAMPLE:
        memset(&sample, 0, sizeof sample);
        sample.size = sizeof sample;
        if (dose_get_sample(in->model, &sample) != DOSE_OK)
            return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model)), -1;
        *x = field(&sample, v->offset);
        return 0;
    case FMU_FROM_CYCLE: *x = field(&in->current, v->offset); return 0;
    case FMU_FROM_CYCLE_FLAGS: *x = in->current.flags; return 0;
    case FMU_FROM_LAST: *x = field(&in->last, v->offset); return 0;
    case FMU_FROM_LAST_FLAGS: *x = in->last.flags; return 0;
    case FMU_FROM_CYCLES: *x = (double)in->cycles; return 0;
    }
    return fmu_fail(in, "%s: %s: no value", fn, v->name), -1;
}

static int is_integral(fmu_type_t t) { return t == FMU_INTEGER || t == FMU_ENUMERATION; }

static fmu_status_t get_values(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, double *reals,
                               int *integers)
{
    if (!allowed(in, fn, AFTER_INSTANTIATION)) return FMU_ERROR;
    if (n > 0 && (vr == NULL || (reals == NULL && integers == NULL)))
        return fmu_fail(in, "%s: vr or value is NULL with nvr = %zu", fn, n);
    for (size_t k = 0; k < n; k++) {
        fmu_variable_t v;
        double x;
        if (!lookup(in, fn, vr[k], &v)) return FMU_ERROR;
        if (is_integral(v.type) != (integers != NULL))
            return fmu_fail(in, "%s: value reference %u (%s) is %s", fn, vr[k], v.name,
                        is_integral(v.type) ? "an Integer or Enumeration" : "a Real");
        if (read_value(in, fn, &v, &x) != 0) return FMU_ERROR;
        if (integers) integers[k] = (int)x;
        else reals[k] = x;
    }
    return FMU_OK;
}

fmu_status_t fmu_get_real(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, double value[])
{
    return get_values(in, fn, vr, n, value, NULL);
}

fmu_status_t fmu_get_integer(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, int value[])
{
    return get_values(in, fn, vr, n, NULL, value);
}

/* May v be set now? (FMI 2.0 section 4.2.4: before the steps every parameter and input, during
 * them the inputs and the tunable parameters; an output never.) */
static int settable_now(fmu_instance_t *in, const char *fn, const fmu_variable_t *v)
{
    if (v->causality == FMU_OUTPUT || v->causality == FMU_INDEPENDENT)
        return fmu_fail(in, "%s: %s is %s: it cannot be set", fn, v->name,
                    v->causality == FMU_OUTPUT ? "an output" : "the independent variable"), 0;
    if (in->machine == FMU_STEP_COMPLETE && v->causality == FMU_PARAMETER && v->variability != FMU_TUNABLE)
        return fmu_fail(in, "%s: %s is a fixed parameter: it can be set only before the initialization ends", fn,
                    v->name), 0;
    return 1;
}

/* One value into the model; in step mode a change the parameters' rules refuse is undone. */
static int write_value(fmu_instance_t *in, const char *fn, const fmu_variable_t *v, double x)
{
    if (v->source == FMU_FROM_U) {
        if (!(x >= 0.0 && x <= 1.0)) return fmu_fail(in, "%s: u = %g: must be in [0, 1]", fn, x), -1;
        in->u = x;
        return 0;
    }
    if (v->source == FMU_FROM_CONTROLLER) {
        if (x != FMU_CONTROL_LIMIT_SWITCH && x != FMU_CONTROL_EXTERNAL)
            return fmu_fail(in, "%s: controller = %g: must be 0 (limit_switch) or 1 (external)", fn, x), -1;
        in->controller = (int)x;
        return 0;
    }
    double before;
    if (dose_get(in->model, v->name, &before) != DOSE_OK || dose_set(in->model, v->name, x) != DOSE_OK)
        return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model)), -1;
    if (in->machine == FMU_STEP_COMPLETE && dose_validate(in->model) != DOSE_OK) {
        char why[600];
        snprintf(why, sizeof why, "%s", dose_last_error(in->model));
        dose_set(in->model, v->name, before);
        return fmu_fail(in, "%s: %s = %g refused: %s", fn, v->name, x, why), -1;
    }
    return 0;
}

static fmu_status_t set_values(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, const double *reals,
                               const int *integers)
{
    if (!allowed(in, fn, SETTABLE)) return FMU_ERROR;
    if (n > 0 && (vr == NULL || (reals == NULL && integers == NULL)))
        return fmu_fail(in, "%s: vr or value is NULL with nvr = %zu", fn, n);
    for (size_t k = 0; k < n; k++) {
        fmu_variable_t v;
        if (!lookup(in, fn, vr[k], &v)) return FMU_ERROR;
        if (is_integral(v.type) != (integers != NULL))
            return fmu_fail(in, "%s: value reference %u (%s) is %s", fn, vr[k], v.name,
                        is_integral(v.type) ? "an Integer or Enumeration" : "a Real");
        if (!settable_now(in, fn, &v)) return FMU_ERROR;
        double x = integers ? (double)integers[k] : reals[k];
        if (write_value(in, fn, &v, x) != 0) return FMU_ERROR;
        trace(in, "%s: %s = %.17g", fn, v.name, x);
    }
    return FMU_OK;
}

fmu_status_t fmu_set_real(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, const double value[])
{
    return set_values(in, fn, vr, n, value, NULL);
}

fmu_status_t fmu_set_integer(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n, const int value[])
{
    return set_values(in, fn, vr, n, NULL, value);
}

fmu_status_t fmu_no_variables_of_type(fmu_instance_t *in, const char *fn, const unsigned vr[], size_t n,
                                      const void *values, int setting)
{
    if (!allowed(in, fn, setting ? SETTABLE : AFTER_INSTANTIATION)) return FMU_ERROR;
    if (n == 0) return FMU_OK;
    if (vr == NULL || values == NULL) return fmu_fail(in, "%s: vr or value is NULL with nvr = %zu", fn, n);
    return fmu_fail(in, "%s: value reference %u: the %s drive's FMU has no variable of this type", fn, vr[0],
                fmu_drive_name(in->drive));
}

/* ---- the communication step ------------------------------------------------------------------ */

fmu_status_t fmu_do_step(fmu_instance_t *in, const char *fn, double current_point, double step_size)
{
    if (!allowed(in, fn, FMU_STEP_COMPLETE)) return FMU_ERROR;
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    dose_get_state(in->model, &s);
    if (!isfinite(current_point) || !isfinite(step_size) || step_size < 0.0)
        return fmu_fail(in, "%s: currentCommunicationPoint = %g, communicationStepSize = %g: must be finite, the step >= 0",
                    fn, current_point, step_size);
    /* the master's clock and the FMU's agree to rounding: a master that adds its steps up and one
     * that multiplies them out both pass */
    if (fabs(current_point - s.t) > 1e-9 * (fabs(s.t) > 1.0 ? fabs(s.t) : 1.0))
        return fmu_fail(in, "%s: currentCommunicationPoint = %.17g s, but the FMU is at t = %.17g s", fn, current_point, s.t);
    double t_end = current_point + step_size;
    if (in->stop_defined && t_end > in->stop_time + 1e-9 * (fabs(in->stop_time) > 1.0 ? fabs(in->stop_time) : 1.0))
        return fmu_fail(in, "%s: the step would end at %.17g s, past the experiment's stop time %.17g s", fn, t_end,
                    in->stop_time);
    trace(in, "%s: %.17g + %.17g s", fn, current_point, step_size);
    if (step_size == 0.0 || !(t_end > s.t)) return FMU_OK; /* nothing to integrate: the outputs stand */

    int rc;
    if (in->controller == FMU_CONTROL_LIMIT_SWITCH) {
        dose_cycle_t ended;
        memset(&ended, 0, sizeof ended);
        ended.size = sizeof ended;
        rc = dose_run_for(in->model, t_end - s.t, &in->run, &in->current, &ended);
        if (rc > 0) in->last = ended, in->cycles += (uint64_t)rc;
    } else {
        rc = dose_step(in->model, t_end - s.t, in->u);
    }
    dose_state_t reached;
    memset(&reached, 0, sizeof reached);
    reached.size = sizeof reached;
    dose_get_state(in->model, &reached);
    in->last_successful_time = reached.t;
    if (rc >= 0) {
        in->machine = FMU_STEP_COMPLETE;
        return FMU_OK;
    }
    if (reached.t > s.t) {
        /* the model holds the last good point: the step is discarded part way (fmi2Discard) */
        char message[700];
        snprintf(message, sizeof message, "%s: the step stopped at t = %.17g s: %s", fn, reached.t,
                 dose_last_error(in->model));
        if (in->host.log) in->host.log(in->host.env, in->name, FMU_DISCARD, category_names[FMU_LOG_WARNING], message);
        in->machine = FMU_STEP_FAILED;
        return FMU_DISCARD;
    }
    return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model));
}

fmu_status_t fmu_last_successful_time(fmu_instance_t *in, const char *fn, double *t)
{
    if (!allowed(in, fn, FMU_STEP_COMPLETE | FMU_STEP_FAILED | FMU_TERMINATED)) return FMU_ERROR;
    if (t == NULL) return fmu_fail(in, "%s: value is NULL", fn);
    *t = in->last_successful_time;
    return FMU_OK;
}

fmu_status_t fmu_step_status(fmu_instance_t *in, const char *fn, fmu_status_t *status)
{
    if (!allowed(in, fn, FMU_STEP_COMPLETE | FMU_STEP_FAILED | FMU_TERMINATED)) return FMU_ERROR;
    if (status == NULL) return fmu_fail(in, "%s: value is NULL", fn);
    *status = in->machine == FMU_STEP_FAILED ? FMU_DISCARD : FMU_OK;
    return FMU_OK;
}

fmu_status_t fmu_unavailable(fmu_instance_t *in, const char *fn, const char *what)
{
    if (!allowed(in, fn, FMU_STEP_COMPLETE | FMU_STEP_FAILED | FMU_TERMINATED)) return FMU_ERROR;
    if (in->host.log) {
        char message[300];
        snprintf(message, sizeof message, "%s: %s is not available from this FMU", fn, what);
        in->host.log(in->host.env, in->name, FMU_DISCARD, category_names[FMU_LOG_WARNING], message);
    }
    return FMU_DISCARD;
}

/* ---- FMU states ----------------------------------------------------------------------------- */

/* An FMU state's bytes: the struct, then the model's snapshot (dose_snapshot_save: the
 * integrator where dose_step carries it on too, so that a state set goes on to the bit as the
 * run it was taken from). */
static size_t snapshot_bytes(void) { return sizeof(fmu_snapshot_t) + dose_snapshot_size(); }
static void *model_part(fmu_snapshot_t *st) { return (char *)st + sizeof *st; }
static const void *model_part_const(const fmu_snapshot_t *st) { return (const char *)st + sizeof *st; }

static void take(const fmu_instance_t *in, fmu_snapshot_t *st)
{
    memset(st, 0, snapshot_bytes());
    memcpy(st->magic, SNAPSHOT_MAGIC, sizeof st->magic);
    st->size = (uint32_t)snapshot_bytes();
    st->drive = in->drive;
    memcpy(st->guid, in->guid, sizeof st->guid);
    st->machine = in->machine;
    st->controller = in->controller;
    st->u = in->u, st->start_time = in->start_time, st->stop_time = in->stop_time;
    st->last_successful_time = in->last_successful_time;
    st->stop_defined = in->stop_defined;
    st->nparams = dose_param_count();
    for (int i = 0; i < st->nparams; i++) {
        dose_param_info_t info;
        memset(&info, 0, sizeof info);
        info.size = sizeof info;
        dose_param_info(i, &info);
        dose_get(in->model, info.name, &st->params[i]);
    }
    /* before the initialization ends the state is the parameters' default one */
    st->has_state = in->machine != FMU_INSTANTIATED && in->machine != FMU_INITIALIZATION;
    st->state.size = sizeof st->state;
    dose_get_state(in->model, &st->state);
    st->run = in->run, st->current = in->current, st->last = in->last, st->cycles = in->cycles;
    dose_snapshot_save(in->model, model_part(st), dose_snapshot_size());
}

static int is_snapshot_of(const fmu_instance_t *in, const fmu_snapshot_t *st)
{
    return memcmp(st->magic, SNAPSHOT_MAGIC, sizeof st->magic) == 0 && st->size == snapshot_bytes() &&
           st->drive == in->drive && memcmp(st->guid, in->guid, sizeof st->guid) == 0 &&
           st->nparams == dose_param_count();
}

fmu_status_t fmu_get_state(fmu_instance_t *in, const char *fn, fmu_snapshot_t **state)
{
    if (!allowed(in, fn, STATE_CALLS)) return FMU_ERROR;
    if (state == NULL) return fmu_fail(in, "%s: FMUstate is NULL", fn);
    fmu_snapshot_t *st = *state;
    if (st != NULL && !is_snapshot_of(in, st))
        return fmu_fail(in, "%s: *FMUstate is neither NULL nor an FMU state of this instance", fn);
    if (st == NULL && (st = in->host.allocate(in->host.env, snapshot_bytes())) == NULL)
        return fmu_fail(in, "%s: the importer's allocateMemory gave no memory", fn);
    take(in, st);
    *state = st;
    trace(in, "%s", fn);
    return FMU_OK;
}

fmu_status_t fmu_set_state(fmu_instance_t *in, const char *fn, const fmu_snapshot_t *st)
{
    if (!allowed(in, fn, STATE_CALLS | FMU_ERROR_STATE)) return FMU_ERROR;
    if (st == NULL || !is_snapshot_of(in, st)) return fmu_fail(in, "%s: FMUstate is not an FMU state of this FMU", fn);
    /* the parameters, the state and the integrator's continuation, as they were (st->params and
     * st->state say the same in plain words) */
    if (dose_snapshot_restore(in->model, model_part_const(st), dose_snapshot_size()) != DOSE_OK)
        return fmu_fail(in, "%s: %s", fn, dose_last_error(in->model));
    in->machine = st->machine;
    in->controller = st->controller;
    in->u = st->u, in->start_time = st->start_time, in->stop_time = st->stop_time;
    in->last_successful_time = st->last_successful_time;
    in->stop_defined = st->stop_defined;
    in->run = st->run, in->current = st->current, in->last = st->last, in->cycles = st->cycles;
    trace(in, "%s", fn);
    return FMU_OK;
}

fmu_status_t fmu_free_state(fmu_instance_t *in, const char *fn, fmu_snapshot_t **state)
{
    if (!allowed(in, fn, ANY_LIVE)) return FMU_ERROR;
    if (state == NULL) return fmu_fail(in, "%s: FMUstate is NULL", fn);
    if (*state == NULL) return FMU_OK;
    if (!is_snapshot_of(in, *state)) return fmu_fail(in, "%s: *FMUstate is not an FMU state of this FMU", fn);
    memset((*state)->magic, 0, sizeof (*state)->magic);
    in->host.release(in->host.env, *state);
    *state = NULL;
    trace(in, "%s", fn);
    return FMU_OK;
}

fmu_status_t fmu_state_size(fmu_instance_t *in, const char *fn, const fmu_snapshot_t *st, size_t *size)
{
    if (!allowed(in, fn, ANY_LIVE)) return FMU_ERROR;
    if (st == NULL || !is_snapshot_of(in, st)) return fmu_fail(in, "%s: FMUstate is not an FMU state of this FMU", fn);
    if (size == NULL) return fmu_fail(in, "%s: size is NULL", fn);
    *size = snapshot_bytes();
    return FMU_OK;
}

fmu_status_t fmu_serialize_state(fmu_instance_t *in, const char *fn, const fmu_snapshot_t *st, char *bytes, size_t size)
{
    if (!allowed(in, fn, ANY_LIVE)) return FMU_ERROR;
    if (st == NULL || !is_snapshot_of(in, st)) return fmu_fail(in, "%s: FMUstate is not an FMU state of this FMU", fn);
    if (bytes == NULL || size != snapshot_bytes())
        return fmu_fail(in, "%s: the buffer must be %zu bytes (the serialized state's size), not %zu%s", fn, snapshot_bytes(), size,
                    bytes == NULL ? " at NULL" : "");
    memcpy(bytes, st, snapshot_bytes());
    return FMU_OK;
}

fmu_status_t fmu_deserialize_state(fmu_instance_t *in, const char *fn, const char *bytes, size_t size,
                                   fmu_snapshot_t **state)
{
    if (!allowed(in, fn, ANY_LIVE)) return FMU_ERROR;
    if (bytes == NULL || state == NULL) return fmu_fail(in, "%s: serializedState or FMUstate is NULL", fn);
    fmu_snapshot_t probe;
    if (size != snapshot_bytes())
        return fmu_fail(in, "%s: %zu bytes: not a serialized state of this FMU (%zu bytes)", fn, size, snapshot_bytes());
    memcpy(&probe, bytes, sizeof probe);
    if (!is_snapshot_of(in, &probe))
        return fmu_fail(in, "%s: the bytes are not a serialized state of this FMU (another FMU, build or version)", fn);
    if (probe.machine != FMU_INSTANTIATED && probe.machine != FMU_INITIALIZATION && probe.machine != FMU_STEP_COMPLETE &&
        probe.machine != FMU_STEP_FAILED && probe.machine != FMU_TERMINATED)
        return fmu_fail(in, "%s: the serialized state is damaged (state machine %d)", fn, (int)probe.machine);
    fmu_snapshot_t *st = in->host.allocate(in->host.env, snapshot_bytes());
    if (st == NULL) return fmu_fail(in, "%s: the importer's allocateMemory gave no memory", fn);
    memcpy(st, bytes, snapshot_bytes());
    *state = st;
    return FMU_OK;
}

fmu_status_t fmu_not_provided(fmu_instance_t *in, const char *fn, const char *why)
{
    return fmu_fail(in, "%s: not provided by this FMU (%s)", fn, why);
}

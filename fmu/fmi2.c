/*
 * fmi2.c - the FMI 2.0 co-simulation functions of the FMU, over the instance of instance.c.
 * Compiled once per FMU, its fmu_drive.h naming the drive (the Makefile's `fmu` target writes it).
 * Every function takes a NULL or foreign component, NULL arrays and calls out of order without
 * harm: fmi2Error, and a message through the importer's logger where there is one.
 */
#include <stdarg.h>
#include <string.h>

#include "dose.h"
#include "fmi2_api.h"
#include "fmu_drive.h" /* written by `make fmu` for each FMU: DOSE_FMU_DRIVE_NAME */
#include "instance.h"

#ifndef DOSE_FMU_DRIVE_NAME
#error "fmu_drive.h must define DOSE_FMU_DRIVE_NAME (a drive's name, as dose_drive_find takes it)"
#endif

/* The importer's callbacks, copied at fmi2Instantiate: the standard does not promise that its
 * struct outlives the call. */
typedef struct fmi2_host {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocate;
    fmi2CallbackFreeMemory release;
    fmi2ComponentEnvironment env;
} fmi2_host_t;

static fmi2Status to_fmi2(fmu_status_t s)
{
    switch (s) {
    case FMU_OK: return fmi2OK;
    case FMU_WARNING: return fmi2Warning;
    case FMU_DISCARD: return fmi2Discard;
    case FMU_ERROR: return fmi2Error;
    default: return fmi2Fatal;
    }
}

static void host_log(void *env, const char *instance_name, fmu_status_t status, const char *category, const char *message)
{
    const fmi2_host_t *h = env;
    /* the logger's message is a format: the text goes in as an argument, never as the format */
    if (h->logger) h->logger(h->env, instance_name, to_fmi2(status), category, "%s", message);
}

static void *host_allocate(void *env, size_t size)
{
    const fmi2_host_t *h = env;
    return h->allocate(1, size);
}

static void host_release(void *env, void *p)
{
    const fmi2_host_t *h = env;
    h->release(p);
}

static fmu_instance_t *instance(fmi2Component c) { return fmu_is_instance(c) ? (fmu_instance_t *)c : NULL; }

#define WITH_INSTANCE(c, in)                          \
    fmu_instance_t *in = instance(c);                 \
    if (in == NULL) return fmi2Error

const char *fmi2GetTypesPlatform(void) { return "default"; }

const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)fmuResourceLocation, (void)visible; /* the FMU needs no resources and shows no window */
    if (functions == NULL || functions->allocateMemory == NULL || functions->freeMemory == NULL) {
        if (functions != NULL && functions->logger != NULL)
            functions->logger(functions->componentEnvironment, instanceName ? instanceName : "", fmi2Error,
                              "logStatusError", "%s", "fmi2Instantiate: allocateMemory and freeMemory are required");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        if (functions->logger != NULL)
            functions->logger(functions->componentEnvironment, instanceName ? instanceName : "", fmi2Error,
                              "logStatusError", "%s",
                              "fmi2Instantiate: this FMU is for co-simulation only (fmuType = fmi2CoSimulation)");
        return NULL;
    }
    fmi2_host_t *h = functions->allocateMemory(1, sizeof *h);
    if (h == NULL) return NULL;
    h->logger = functions->logger, h->allocate = functions->allocateMemory, h->release = functions->freeMemory;
    h->env = functions->componentEnvironment;
    const fmu_host_t host = {h, host_log, host_allocate, host_release};
    fmu_instance_t *in = fmu_instantiate(&host, "fmi2Instantiate", instanceName, DOSE_FMU_DRIVE_NAME, fmuGUID, loggingOn);
    if (in == NULL) h->release(h);
    return in;
}

void fmi2FreeInstance(fmi2Component c)
{
    fmu_instance_t *in = instance(c);
    if (in == NULL) return;
    fmi2_host_t *h = fmu_host_env(in); /* the host copy outlives the instance it serves */
    fmu_free(in);
    h->release(h);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories, const fmi2String categories[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_set_logging(in, "fmi2SetDebugLogging", loggingOn, nCategories, categories));
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_setup(in, "fmi2SetupExperiment", toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime));
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_enter_initialization(in, "fmi2EnterInitializationMode"));
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_exit_initialization(in, "fmi2ExitInitializationMode"));
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_terminate(in, "fmi2Terminate"));
}

fmi2Status fmi2Reset(fmi2Component c)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_reset(in, "fmi2Reset"));
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_get_real(in, "fmi2GetReal", vr, nvr, value));
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_get_integer(in, "fmi2GetInteger", vr, nvr, value));
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_no_variables_of_type(in, "fmi2GetBoolean", vr, nvr, value, 0));
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_no_variables_of_type(in, "fmi2GetString", vr, nvr, value, 0));
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_set_real(in, "fmi2SetReal", vr, nvr, value));
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_set_integer(in, "fmi2SetInteger", vr, nvr, value));
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_no_variables_of_type(in, "fmi2SetBoolean", vr, nvr, value, 1));
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_no_variables_of_type(in, "fmi2SetString", vr, nvr, value, 1));
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_get_state(in, "fmi2GetFMUstate", (fmu_snapshot_t **)FMUstate));
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_set_state(in, "fmi2SetFMUstate", FMUstate));
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_free_state(in, "fmi2FreeFMUstate", (fmu_snapshot_t **)FMUstate));
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_state_size(in, "fmi2SerializedFMUstateSize", FMUstate, size));
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_serialize_state(in, "fmi2SerializeFMUstate", FMUstate, serializedState, size));
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size, fmi2FMUstate *FMUstate)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_deserialize_state(in, "fmi2DeSerializeFMUstate", serializedState, size, (fmu_snapshot_t **)FMUstate));
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_not_provided(in, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative = false"));
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_not_provided(in, "fmi2SetRealInputDerivatives", "canInterpolateInputs = false"));
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_not_provided(in, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder = 0"));
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint; /* FMU states are kept whole: nothing to let go of */
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_do_step(in, "fmi2DoStep", currentCommunicationPoint, communicationStepSize));
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_not_provided(in, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending"));
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    WITH_INSTANCE(c, in);
    if (s != fmi2DoStepStatus) return to_fmi2(fmu_unavailable(in, "fmi2GetStatus", "this status kind"));
    fmu_status_t last = FMU_OK;
    fmu_status_t rc = fmu_step_status(in, "fmi2GetStatus", value ? &last : NULL);
    if (rc == FMU_OK) *value = to_fmi2(last);
    return to_fmi2(rc);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    WITH_INSTANCE(c, in);
    if (s != fmi2LastSuccessfulTime) return to_fmi2(fmu_unavailable(in, "fmi2GetRealStatus", "this status kind"));
    return to_fmi2(fmu_last_successful_time(in, "fmi2GetRealStatus", value));
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s, (void)value;
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_unavailable(in, "fmi2GetIntegerStatus", "an Integer status"));
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    WITH_INSTANCE(c, in);
    if (s != fmi2Terminated) return to_fmi2(fmu_unavailable(in, "fmi2GetBooleanStatus", "this status kind"));
    fmu_status_t last = FMU_OK;
    fmu_status_t rc = fmu_step_status(in, "fmi2GetBooleanStatus", value ? &last : NULL);
    if (rc == FMU_OK) *value = fmi2False; /* the FMU never asks to end the simulation */
    return to_fmi2(rc);
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s, (void)value;
    WITH_INSTANCE(c, in);
    return to_fmi2(fmu_unavailable(in, "fmi2GetStringStatus", "a String status"));
}

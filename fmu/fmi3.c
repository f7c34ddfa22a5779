/*
 * fmi3.c - the FMI 3.0 functions of the FMU for co-simulation, over the same instance as the
 * FMI 2.0 ones (instance.c). Compiled once per FMU, its fmu_drive.h naming the drive.
 *
 * FMI 3.0 reads an enumeration with fmi3GetInt64 and the FMU's Integers with fmi3GetInt32; it
 * has no fmi2SetupExperiment (fmi3EnterInitializationMode takes the experiment) and no memory
 * callbacks (the FMU allocates with calloc). The FMU declares no event mode, clocks,
 * intermediate updates, early return, derivatives or per-element dependencies: those functions
 * return fmi3Error and say so.
 */
#include <stdlib.h>
#include <string.h>

#include "dose.h"
#include "fmi3_api.h"
#include "fmu_drive.h" /* written by `make fmu` for each FMU: DOSE_FMU_DRIVE_NAME */
#include "instance.h"
#include "variables.h"

#ifndef DOSE_FMU_DRIVE_NAME
#error "fmu_drive.h must define DOSE_FMU_DRIVE_NAME (a drive's name, as dose_drive_find takes it)"
#endif

typedef struct fmi3_host {
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
} fmi3_host_t;

static fmi3Status to_fmi3(fmu_status_t s)
{
    switch (s) {
    case FMU_OK: return fmi3OK;
    case FMU_WARNING: return fmi3Warning;
    case FMU_DISCARD: return fmi3Discard;
    case FMU_ERROR: return fmi3Error;
    default: return fmi3Fatal;
    }
}

static void host_log(void *env, const char *instance_name, fmu_status_t status, const char *category, const char *message)
{
    (void)instance_name; /* FMI 3.0's logger knows its instance by the environment */
    const fmi3_host_t *h = env;
    if (h->log) h->log(h->env, to_fmi3(status), category, message);
}

static void *host_allocate(void *env, size_t size)
{
    (void)env;
    return calloc(1, size);
}

static void host_release(void *env, void *p)
{
    (void)env;
    free(p);
}

static fmu_instance_t *instance(fmi3Instance c) { return fmu_is_instance(c) ? (fmu_instance_t *)c : NULL; }

#define WITH_INSTANCE(c, in)          \
    fmu_instance_t *in = instance(c); \
    if (in == NULL) return fmi3Error

static void refuse_instantiation(fmi3LogMessageCallback log, fmi3InstanceEnvironment env, const char *message)
{
    if (log) log(env, fmi3Error, "logStatusError", message);
}

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    refuse_instantiation(logMessage, instanceEnvironment,
                         "fmi3InstantiateModelExchange: this FMU is for co-simulation only");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    refuse_instantiation(logMessage, instanceEnvironment,
                         "fmi3InstantiateScheduledExecution: this FMU is for co-simulation only");
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)resourcePath, (void)visible, (void)requiredIntermediateVariables, (void)intermediateUpdate;
    (void)earlyReturnAllowed; /* the FMU never returns early: allowed or not, nothing changes */
    if (eventModeUsed) {
        refuse_instantiation(logMessage, instanceEnvironment,
                             "fmi3InstantiateCoSimulation: eventModeUsed, but the FMU has no event mode (hasEventMode = false)");
        return NULL;
    }
    if (nRequiredIntermediateVariables > 0) {
        refuse_instantiation(logMessage, instanceEnvironment,
                             "fmi3InstantiateCoSimulation: the FMU provides no intermediate update");
        return NULL;
    }
    fmi3_host_t *h = calloc(1, sizeof *h);
    if (h == NULL) return NULL;
    h->log = logMessage, h->env = instanceEnvironment;
    const fmu_host_t host = {h, host_log, host_allocate, host_release};
    fmu_instance_t *in = fmu_instantiate(&host, "fmi3InstantiateCoSimulation", instanceName, DOSE_FMU_DRIVE_NAME,
                                         instantiationToken, loggingOn);
    if (in == NULL) free(h);
    return in;
}

void fmi3FreeInstance(fmi3Instance c)
{
    fmu_instance_t *in = instance(c);
    if (in == NULL) return;
    void *h = fmu_host_env(in);
    fmu_free(in);
    free(h);
}

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories, const fmi3String categories[])
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_set_logging(in, "fmi3SetDebugLogging", loggingOn, nCategories, categories));
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    WITH_INSTANCE(c, in);
    const char *fn = "fmi3EnterInitializationMode";
    fmu_status_t s = fmu_setup(in, fn, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
    return to_fmi3(s == FMU_OK ? fmu_enter_initialization(in, fn) : s);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_exit_initialization(in, "fmi3ExitInitializationMode"));
}

fmi3Status fmi3Terminate(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_terminate(in, "fmi3Terminate"));
}

fmi3Status fmi3Reset(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_reset(in, "fmi3Reset"));
}

/* ---- values --------------------------------------------------------------------------------- */

static int counts_agree(fmu_instance_t *in, const char *fn, size_t nvr, size_t nvalues)
{
    if (nvr == nvalues) return 1;
    fmu_fail(in, "%s: nValues = %zu for %zu value references (every variable is a scalar)", fn, nvalues, nvr);
    return 0;
}

/* Each value reference names a variable of the FMI 3.0 type `want` (integral types only). */
static int all_of_type(fmu_instance_t *in, const char *fn, const fmi3ValueReference vr[], size_t n, fmu_type_t want)
{
    for (size_t k = 0; k < n && vr != NULL; k++) {
        fmu_variable_t v;
        if (fmu_variable_find(fmu_drive_of(in), vr[k], &v) == 0 && v.type != want) {
            fmu_fail(in, "%s: value reference %u (%s) is %s", fn, vr[k], v.name,
                     v.type == FMU_REAL ? "a Float64" : v.type == FMU_INTEGER ? "an Int32" : "an Enumeration (Int64)");
            return 0;
        }
    }
    return 1;
}

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[], size_t n)
{
    WITH_INSTANCE(c, in);
    if (!counts_agree(in, "fmi3GetFloat64", nvr, n)) return fmi3Error;
    return to_fmi3(fmu_get_real(in, "fmi3GetFloat64", vr, nvr, values));
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[], size_t n)
{
    WITH_INSTANCE(c, in);
    if (!counts_agree(in, "fmi3SetFloat64", nvr, n)) return fmi3Error;
    return to_fmi3(fmu_set_real(in, "fmi3SetFloat64", vr, nvr, values));
}

fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[], size_t n)
{
    WITH_INSTANCE(c, in);
    const char *fn = "fmi3GetInt32";
    if (!counts_agree(in, fn, nvr, n) || !all_of_type(in, fn, vr, nvr, FMU_INTEGER)) return fmi3Error;
    return to_fmi3(fmu_get_integer(in, fn, vr, nvr, values));
}

fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[], size_t n)
{
    WITH_INSTANCE(c, in);
    const char *fn = "fmi3SetInt32";
    if (!counts_agree(in, fn, nvr, n) || !all_of_type(in, fn, vr, nvr, FMU_INTEGER)) return fmi3Error;
    return to_fmi3(fmu_set_integer(in, fn, vr, nvr, values));
}

/* Enumerations: one at a time through an int (their values are item indices). */
fmi3Status fmi3GetInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Int64 values[], size_t n)
{
    WITH_INSTANCE(c, in);
    const char *fn = "fmi3GetInt64";
    if (!counts_agree(in, fn, nvr, n) || !all_of_type(in, fn, vr, nvr, FMU_ENUMERATION)) return fmi3Error;
    fmu_status_t s = fmu_get_integer(in, fn, vr, 0, NULL); /* the state machine and the arguments */
    if (s == FMU_OK && nvr > 0 && (vr == NULL || values == NULL))
        s = fmu_fail(in, "%s: valueReferences or values is NULL with nValueReferences = %zu", fn, nvr);
    for (size_t k = 0; k < nvr && s == FMU_OK; k++) {
        int x = 0;
        s = fmu_get_integer(in, fn, &vr[k], 1, &x);
        values[k] = x;
    }
    return to_fmi3(s);
}

fmi3Status fmi3SetInt64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Int64 values[], size_t n)
{
    WITH_INSTANCE(c, in);
    const char *fn = "fmi3SetInt64";
    if (!counts_agree(in, fn, nvr, n) || !all_of_type(in, fn, vr, nvr, FMU_ENUMERATION)) return fmi3Error;
    fmu_status_t s = fmu_set_integer(in, fn, vr, 0, NULL);
    if (s == FMU_OK && nvr > 0 && (vr == NULL || values == NULL))
        s = fmu_fail(in, "%s: valueReferences or values is NULL with nValueReferences = %zu", fn, nvr);
    for (size_t k = 0; k < nvr && s == FMU_OK; k++) {
        if (values[k] < -2147483647 || values[k] > 2147483647)
            return to_fmi3(fmu_fail(in, "%s: value %lld is no item of the enumeration", fn, (long long)values[k]));
        int x = (int)values[k];
        s = fmu_set_integer(in, fn, &vr[k], 1, &x);
    }
    return to_fmi3(s);
}

/* The types the FMU has no variables of. */
#define NONE_OF_TYPE(Type, type)                                                                                    \
    fmi3Status fmi3Get##Type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, type values[], size_t n)    \
    {                                                                                                               \
        WITH_INSTANCE(c, in);                                                                                       \
        if (!counts_agree(in, "fmi3Get" #Type, nvr, n)) return fmi3Error;                                           \
        return to_fmi3(fmu_no_variables_of_type(in, "fmi3Get" #Type, vr, nvr, values, 0));                          \
    }                                                                                                               \
    fmi3Status fmi3Set##Type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const type values[],        \
                             size_t n)                                                                              \
    {                                                                                                               \
        WITH_INSTANCE(c, in);                                                                                       \
        if (!counts_agree(in, "fmi3Set" #Type, nvr, n)) return fmi3Error;                                           \
        return to_fmi3(fmu_no_variables_of_type(in, "fmi3Set" #Type, vr, nvr, values, 1));                          \
    }

NONE_OF_TYPE(Float32, fmi3Float32)
NONE_OF_TYPE(Int8, fmi3Int8)
NONE_OF_TYPE(UInt8, fmi3UInt8)
NONE_OF_TYPE(Int16, fmi3Int16)
NONE_OF_TYPE(UInt16, fmi3UInt16)
NONE_OF_TYPE(UInt32, fmi3UInt32)
NONE_OF_TYPE(UInt64, fmi3UInt64)
NONE_OF_TYPE(Boolean, fmi3Boolean)
NONE_OF_TYPE(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t n)
{
    WITH_INSTANCE(c, in);
    (void)valueSizes;
    if (!counts_agree(in, "fmi3GetBinary", nvr, n)) return fmi3Error;
    return to_fmi3(fmu_no_variables_of_type(in, "fmi3GetBinary", vr, nvr, values, 0));
}

fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t n)
{
    WITH_INSTANCE(c, in);
    (void)valueSizes;
    if (!counts_agree(in, "fmi3SetBinary", nvr, n)) return fmi3Error;
    return to_fmi3(fmu_no_variables_of_type(in, "fmi3SetBinary", vr, nvr, values, 1));
}

fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[])
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_no_variables_of_type(in, "fmi3GetClock", vr, nvr, values, 0));
}

fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[])
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_no_variables_of_type(in, "fmi3SetClock", vr, nvr, values, 1));
}

/* ---- FMU states ----------------------------------------------------------------------------- */

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *FMUState)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_get_state(in, "fmi3GetFMUState", (fmu_snapshot_t **)FMUState));
}

fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_set_state(in, "fmi3SetFMUState", FMUState));
}

fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *FMUState)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_free_state(in, "fmi3FreeFMUState", (fmu_snapshot_t **)FMUState));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState FMUState, size_t *size)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_state_size(in, "fmi3SerializedFMUStateSize", FMUState, size));
}

fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_serialize_state(in, "fmi3SerializeFMUState", FMUState, (char *)serializedState, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte serializedState[], size_t size, fmi3FMUState *FMUState)
{
    WITH_INSTANCE(c, in);
    return to_fmi3(fmu_deserialize_state(in, "fmi3DeserializeFMUState", (const char *)serializedState, size,
                                         (fmu_snapshot_t **)FMUState));
}

/* ---- the step ------------------------------------------------------------------------------- */

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    (void)noSetFMUStatePriorToCurrentPoint; /* FMU states are kept whole: nothing to let go of */
    WITH_INSTANCE(c, in);
    const char *fn = "fmi3DoStep";
    if (eventHandlingNeeded == NULL || terminateSimulation == NULL || earlyReturn == NULL || lastSuccessfulTime == NULL)
        return to_fmi3(fmu_fail(in, "%s: an output argument (eventHandlingNeeded, terminateSimulation, earlyReturn, "
                                    "lastSuccessfulTime) is NULL", fn));
    fmu_status_t s = fmu_do_step(in, fn, currentCommunicationPoint, communicationStepSize);
    *eventHandlingNeeded = fmi3False;
    *earlyReturn = fmi3False;
    /* a step the model could not finish leaves the last good point: going on needs a restored state */
    *terminateSimulation = s == FMU_DISCARD ? fmi3True : fmi3False;
    if (s == FMU_OK || s == FMU_DISCARD) fmu_last_successful_time(in, fn, lastSuccessfulTime);
    return to_fmi3(s);
}

/* ---- what the FMU does not provide ---------------------------------------------------------- */

#define NOT_PROVIDED(fn, why) return to_fmi3(fmu_not_provided(in, fn, why))

fmi3Status fmi3EnterEventMode(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3EnterEventMode", "hasEventMode = false");
}

fmi3Status fmi3EnterStepMode(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3EnterStepMode", "hasEventMode = false: fmi3ExitInitializationMode enters step mode");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates = false");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    (void)discreteStatesNeedUpdate, (void)terminateSimulation, (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged, (void)nextEventTimeDefined, (void)nextEventTime;
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3UpdateDiscreteStates", "hasEventMode = false");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference valueReference, size_t *nDependencies)
{
    (void)valueReference, (void)nDependencies;
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3GetNumberOfVariableDependencies", "providesPerElementDependencies = false");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[], size_t nDependencies)
{
    (void)dependent, (void)elementIndicesOfDependent, (void)independents, (void)elementIndicesOfIndependents;
    (void)dependencyKinds, (void)nDependencies;
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3GetVariableDependencies", "providesPerElementDependencies = false");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed, (void)sensitivity;
    (void)nSensitivity;
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3GetDirectionalDerivative", "providesDirectionalDerivatives = false");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed, (void)sensitivity;
    (void)nSensitivity;
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3GetAdjointDerivative", "providesAdjointDerivatives = false");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3EnterConfigurationMode", "the FMU has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance c)
{
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3ExitConfigurationMode", "the FMU has no structural parameters");
}

#define NO_CLOCKS(fn) NOT_PROVIDED(fn, "the FMU has no clocks")

fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)intervals, (void)qualifiers;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3GetIntervalDecimal");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3GetIntervalFraction");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3GetShiftDecimal");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3GetShiftFraction");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 intervals[])
{
    (void)vr, (void)nvr, (void)intervals;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3SetIntervalDecimal");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3SetIntervalFraction");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3SetShiftDecimal");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    WITH_INSTANCE(c, in);
    NO_CLOCKS("fmi3SetShiftFraction");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t n)
{
    (void)vr, (void)nvr, (void)orders, (void)values, (void)n;
    WITH_INSTANCE(c, in);
    NOT_PROVIDED("fmi3GetOutputDerivatives", "maxOutputDerivativeOrder = 0");
}

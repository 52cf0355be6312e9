/*
 * fmi3_layer.c -- the FMI 3.0 Co-Simulation interface of every gearfmu model.
 *
 * A thin translation onto the FMI 2.0 layer (fmi2_layer.c), which is compiled into the same binary with
 * GF_FMI2_ENGINE defined (its functions renamed gf2_fmi2* and not exported; gf_engine.h): one instance
 * machinery, state machine, argument checks, integrators and FMU-state blob for both versions, so that the
 * two give bit-identical results.
 * What FMI 3.0 adds is mapped here: Float64/Int32/Boolean getters and setters (the types these models
 * use; every other type is refused by value reference), the independent variable `time` (value
 * reference n_vars, beyond the model table), fmi3EnterInitializationMode with the experiment, fmi3DoStep
 * with its output flags, and the logger (messages are renamed to the FMI 3.0 functions).
 * Event mode, clocks, Model Exchange and Scheduled Execution are not provided (hasEventMode = false):
 * those functions answer fmi3Error with a message.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef GF_FMI2_ENGINE
#error "fmi3_layer.c runs on the FMI 2.0 layer renamed: build both with GF_FMI2_ENGINE defined (gearfmu/fmi/build.py)"
#endif

#include "fmi2Functions.h"
#include "gf_engine.h" /* with GF_FMI2_ENGINE: gf2_fmi2*, the engine, not this FMU's interface */
#include "fmi3Functions.h"
#include "model.h"

#define FMI3_TAG 0x47464d33u /* "GFM3" */
#define TEXT_SIZE 1400

typedef struct {
    unsigned tag;
    fmi2Component inner;
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
    const gf_model *m;
    double time;  /* the independent variable, as the master last set or reached it */
    int quiet;    /* drop the engine's messages (a status query whose failure is expected) */
} Fmi3;

/* ---- logging ---------------------------------------------------------------- */

/* The FMI 2.0 function names in the engine's messages, as the FMI 3.0 ones the master called. */
static const char *const RENAMES[][2] = {
    { "fmi2GetReal", "fmi3GetFloat64" }, { "fmi2SetReal", "fmi3SetFloat64" },
    { "fmi2GetInteger", "fmi3GetInt32" }, { "fmi2SetInteger", "fmi3SetInt32" },
    { "fmi2SetupExperiment", "fmi3EnterInitializationMode" }, { "fmi2Instantiate", "fmi3InstantiateCoSimulation" },
    { "fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState" }, { "fmi2SerializeFMUstate", "fmi3SerializeFMUState" },
    { "fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize" }, { "fmi2GetFMUstate", "fmi3GetFMUState" },
    { "fmi2SetFMUstate", "fmi3SetFMUState" }, { "fmi2FreeFMUstate", "fmi3FreeFMUState" },
    { "FMUstate", "FMUState" }, { "fmi2", "fmi3" },
};

static void rename_text(const char *in, char *out, size_t size)
{
    size_t o = 0;
    while (*in && o + 1 < size) {
        size_t k = 0, n = sizeof RENAMES / sizeof RENAMES[0];
        for (; k < n; ++k)
            if (strncmp(in, RENAMES[k][0], strlen(RENAMES[k][0])) == 0) break;
        if (k == n) {
            out[o++] = *in++;
            continue;
        }
        for (const char *r = RENAMES[k][1]; *r && o + 1 < size; ++r) out[o++] = *r;
        in += strlen(RENAMES[k][0]);
    }
    out[o] = 0;
}

static void relay(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                  fmi2String message, ...)
{
    Fmi3 *w = (Fmi3 *)env;
    (void)name;
    if (!w || !w->log || w->quiet || !message) return;
    char text[TEXT_SIZE];
    rename_text(message, text, sizeof text);
    w->log(w->env, (fmi3Status)status, category, text);
}

static fmi3Status say(const Fmi3 *w, fmi3Status status, const char *text)
{
    if (w && w->log) w->log(w->env, status, status == fmi3Error ? "logStatusError" : "logCalls", text);
    return status;
}

static Fmi3 *unwrap(fmi3Instance instance)
{
    Fmi3 *w = (Fmi3 *)instance;
    return (w && w->tag == FMI3_TAG) ? w : NULL;
}

/* ---- lifecycle ---------------------------------------------------------------- */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    return (fmi3Status)gf2_fmi2SetDebugLogging(w->inner, loggingOn ? fmi2True : fmi2False, nCategories,
                                               (const fmi2String *)categories);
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
    (void)earlyReturnAllowed; (void)requiredIntermediateVariables; (void)intermediateUpdate;
    Fmi3 *w = (Fmi3 *)calloc(1, sizeof(Fmi3));
    if (!w) return NULL;
    w->tag = FMI3_TAG;
    w->log = logMessage;
    w->env = instanceEnvironment;
    w->m = gf_model_definition();
    if (eventModeUsed || nRequiredIntermediateVariables > 0) {
        say(w, fmi3Error, eventModeUsed ? "fmi3InstantiateCoSimulation: event mode is not provided (hasEventMode "
                                          "= false); instantiate with eventModeUsed = false"
                                        : "fmi3InstantiateCoSimulation: intermediate updates are not provided");
        free(w);
        return NULL;
    }
    const fmi2CallbackFunctions callbacks = { relay, calloc, free, NULL, w };
    w->inner = gf2_fmi2Instantiate(instanceName, fmi2CoSimulation, instantiationToken, resourcePath, &callbacks,
                                   visible ? fmi2True : fmi2False, loggingOn ? fmi2True : fmi2False);
    if (!w->inner) {
        free(w);
        return NULL;
    }
    return w;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               "fmi3InstantiateModelExchange: this FMU provides Co-Simulation only");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               "fmi3InstantiateScheduledExecution: this FMU provides Co-Simulation only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return;
    gf2_fmi2FreeInstance(w->inner);
    w->tag = 0;
    free(w);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    fmi2Status s = gf2_fmi2SetupExperiment(w->inner, toleranceDefined ? fmi2True : fmi2False, tolerance, startTime,
                                           stopTimeDefined ? fmi2True : fmi2False, stopTime);
    if (s > fmi2Warning) return (fmi3Status)s;
    s = gf2_fmi2EnterInitializationMode(w->inner);
    if (s <= fmi2Warning) w->time = startTime;
    return (fmi3Status)s;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    Fmi3 *w = unwrap(instance);
    return w ? (fmi3Status)gf2_fmi2ExitInitializationMode(w->inner) : fmi3Error;
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    Fmi3 *w = unwrap(instance);
    return w ? (fmi3Status)gf2_fmi2Terminate(w->inner) : fmi3Error;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    const fmi2Status s = gf2_fmi2Reset(w->inner);
    if (s <= fmi2Warning) w->time = 0.0;
    return (fmi3Status)s;
}

/* ---- values ------------------------------------------------------------------ */

/* The engine's time when it has one (past initialization), else what the master set. */
static double now(Fmi3 *w)
{
    fmi2Real t = w->time;
    w->quiet = 1;
    if (gf2_fmi2GetRealStatus(w->inner, fmi2LastSuccessfulTime, &t) == fmi2OK) w->time = t;
    w->quiet = 0;
    return w->time;
}

static fmi3Status scalars(const Fmi3 *w, const char *fn, size_t nvr, size_t nValues)
{
    if (nvr == nValues) return fmi3OK;
    char text[200];
    snprintf(text, sizeof text, "%s: nValues = %zu must equal nValueReferences = %zu (every variable is a scalar)",
             fn, nValues, nvr);
    return say(w, fmi3Error, text);
}

/* Does vr[0..n) name the independent variable (value reference n_vars, which the engine does not know)? */
static int names_time(const Fmi3 *w, const fmi3ValueReference vr[], size_t n)
{
    for (size_t i = 0; vr && i < n; ++i)
        if (vr[i] == (fmi3ValueReference)w->m->n_vars) return 1;
    return 0;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Float64 values[], size_t nValues)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    if (scalars(w, "fmi3GetFloat64", nValueReferences, nValues) != fmi3OK) return fmi3Error;
    if (!values || !names_time(w, valueReferences, nValueReferences)) /* the engine checks everything */
        return (fmi3Status)gf2_fmi2GetReal(w->inner, valueReferences, nValueReferences, values);
    for (size_t i = 0; i < nValueReferences; ++i) {
        if (valueReferences[i] == (fmi3ValueReference)w->m->n_vars) {
            values[i] = now(w);
            continue;
        }
        const fmi2Status s = gf2_fmi2GetReal(w->inner, valueReferences + i, 1, values + i);
        if (s > fmi2Warning) return (fmi3Status)s;
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Float64 values[], size_t nValues)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    if (scalars(w, "fmi3SetFloat64", nValueReferences, nValues) != fmi3OK) return fmi3Error;
    if (names_time(w, valueReferences, nValueReferences))
        return say(w, fmi3Error, "fmi3SetFloat64: time (the independent variable) cannot be set");
    return (fmi3Status)gf2_fmi2SetReal(w->inner, valueReferences, nValueReferences, values);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int32 values[], size_t nValues)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    if (scalars(w, "fmi3GetInt32", nValueReferences, nValues) != fmi3OK) return fmi3Error;
    return (fmi3Status)gf2_fmi2GetInteger(w->inner, valueReferences, nValueReferences, (fmi2Integer *)values);
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Int32 values[], size_t nValues)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    if (scalars(w, "fmi3SetInt32", nValueReferences, nValues) != fmi3OK) return fmi3Error;
    return (fmi3Status)gf2_fmi2SetInteger(w->inner, valueReferences, nValueReferences, (const fmi2Integer *)values);
}

/* fmi3Boolean is bool, fmi2Boolean int: one value at a time through the engine. Without values to convert
 * (none asked, or a NULL array) the engine's own checks answer. */
fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Boolean values[], size_t nValues)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    if (scalars(w, "fmi3GetBoolean", nValueReferences, nValues) != fmi3OK) return fmi3Error;
    fmi2Boolean b = fmi2False;
    if (nValueReferences == 0 || !valueReferences || !values)
        return (fmi3Status)gf2_fmi2GetBoolean(w->inner, valueReferences, nValueReferences, values ? &b : NULL);
    for (size_t i = 0; i < nValueReferences; ++i) {
        const fmi2Status s = gf2_fmi2GetBoolean(w->inner, valueReferences + i, 1, &b);
        if (s > fmi2Warning) return (fmi3Status)s;
        values[i] = b != fmi2False;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Boolean values[], size_t nValues)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    if (scalars(w, "fmi3SetBoolean", nValueReferences, nValues) != fmi3OK) return fmi3Error;
    fmi2Boolean b = fmi2False;
    if (nValueReferences == 0 || !valueReferences || !values)
        return (fmi3Status)gf2_fmi2SetBoolean(w->inner, valueReferences, nValueReferences, values ? &b : NULL);
    for (size_t i = 0; i < nValueReferences; ++i) {
        b = values[i] ? fmi2True : fmi2False;
        const fmi2Status s = gf2_fmi2SetBoolean(w->inner, valueReferences + i, 1, &b);
        if (s > fmi2Warning) return (fmi3Status)s;
    }
    return fmi3OK;
}

/* Types no gearfmu variable has: any value reference is refused, naming it. */
static fmi3Status no_variable_of(Fmi3 *w, const char *fn, const char *type, const fmi3ValueReference vr[], size_t n)
{
    if (!w) return fmi3Error;
    if (n == 0) return fmi3OK;
    char text[240];
    snprintf(text, sizeof text, "%s: value reference %u is not a %s variable (this model has Float64, Int32 and "
             "Boolean variables only)", fn, vr ? (unsigned)vr[0] : 0u, type);
    return say(w, fmi3Error, text);
}

#define NO_TYPE_GET(T, CT)                                                                                        \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],                     \
                          size_t nValueReferences, CT values[], size_t nValues)                                  \
    {                                                                                                            \
        (void)values; (void)nValues;                                                                             \
        return no_variable_of(unwrap(instance), "fmi3Get" #T, #T, valueReferences, nValueReferences);            \
    }
#define NO_TYPE_SET(T, CT)                                                                                        \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],                     \
                          size_t nValueReferences, const CT values[], size_t nValues)                            \
    {                                                                                                            \
        (void)values; (void)nValues;                                                                             \
        return no_variable_of(unwrap(instance), "fmi3Set" #T, #T, valueReferences, nValueReferences);            \
    }
#define NO_TYPE(T, CT) NO_TYPE_GET(T, CT) NO_TYPE_SET(T, CT)

NO_TYPE(Float32, fmi3Float32)
NO_TYPE(Int8, fmi3Int8)
NO_TYPE(UInt8, fmi3UInt8)
NO_TYPE(Int16, fmi3Int16)
NO_TYPE(UInt16, fmi3UInt16)
NO_TYPE(UInt32, fmi3UInt32)
NO_TYPE(Int64, fmi3Int64)
NO_TYPE(UInt64, fmi3UInt64)
NO_TYPE(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues)
{
    (void)valueSizes; (void)values; (void)nValues;
    return no_variable_of(unwrap(instance), "fmi3GetBinary", "Binary", valueReferences, nValueReferences);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    (void)valueSizes; (void)values; (void)nValues;
    return no_variable_of(unwrap(instance), "fmi3SetBinary", "Binary", valueReferences, nValueReferences);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Clock values[])
{
    (void)values;
    return no_variable_of(unwrap(instance), "fmi3GetClock", "Clock", valueReferences, nValueReferences);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Clock values[])
{
    (void)values;
    return no_variable_of(unwrap(instance), "fmi3SetClock", "Clock", valueReferences, nValueReferences);
}

/* ---- FMU state: the same versioned blob as the FMI 2.0 FMU --------------------- */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    Fmi3 *w = unwrap(instance);
    return w ? (fmi3Status)gf2_fmi2GetFMUstate(w->inner, (fmi2FMUstate *)FMUState) : fmi3Error;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    const fmi2Status s = gf2_fmi2SetFMUstate(w->inner, (fmi2FMUstate)FMUState);
    if (s <= fmi2Warning) now(w);
    return (fmi3Status)s;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    Fmi3 *w = unwrap(instance);
    return w ? (fmi3Status)gf2_fmi2FreeFMUstate(w->inner, (fmi2FMUstate *)FMUState) : fmi3Error;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    Fmi3 *w = unwrap(instance);
    return w ? (fmi3Status)gf2_fmi2SerializedFMUstateSize(w->inner, (fmi2FMUstate)FMUState, size) : fmi3Error;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size)
{
    Fmi3 *w = unwrap(instance);
    return w ? (fmi3Status)gf2_fmi2SerializeFMUstate(w->inner, (fmi2FMUstate)FMUState, (fmi2Byte *)serializedState,
                                                     size)
             : fmi3Error;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState)
{
    Fmi3 *w = unwrap(instance);
    return w ? (fmi3Status)gf2_fmi2DeSerializeFMUstate(w->inner, (const fmi2Byte *)serializedState, size,
                                                       (fmi2FMUstate *)FMUState)
             : fmi3Error;
}

/* ---- stepping ------------------------------------------------------------------ */

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    Fmi3 *w = unwrap(instance);
    if (!w) return fmi3Error;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return say(w, fmi3Error, "fmi3DoStep: eventHandlingNeeded, terminateSimulation, earlyReturn and "
                                 "lastSuccessfulTime must not be NULL");
    const fmi2Status s = gf2_fmi2DoStep(w->inner, currentCommunicationPoint, communicationStepSize,
                                        noSetFMUStatePriorToCurrentPoint ? fmi2True : fmi2False);
    *eventHandlingNeeded = false;
    *earlyReturn = false;
    *terminateSimulation = false;
    if (s == fmi2OK) {
        w->time = currentCommunicationPoint + communicationStepSize;
        *lastSuccessfulTime = w->time;
        return fmi3OK;
    }
    *lastSuccessfulTime = now(w);
    if (s == fmi2Discard) {
        fmi2Boolean terminated = fmi2False;
        w->quiet = 1;
        gf2_fmi2GetBooleanStatus(w->inner, fmi2Terminated, &terminated);
        w->quiet = 0;
        *terminateSimulation = terminated != fmi2False;
    }
    return (fmi3Status)s;
}

/* ---- not provided ------------------------------------------------------------- */

static fmi3Status not_provided(fmi3Instance instance, const char *text)
{
    Fmi3 *w = unwrap(instance);
    return w ? say(w, fmi3Error, text) : fmi3Error;
}

#define NOT_PROVIDED(call, why) return not_provided(instance, #call ": not provided (" why ")")

fmi3Status fmi3EnterEventMode(fmi3Instance instance) { NOT_PROVIDED(fmi3EnterEventMode, "hasEventMode = false"); }
fmi3Status fmi3EnterStepMode(fmi3Instance instance) { NOT_PROVIDED(fmi3EnterStepMode, "hasEventMode = false"); }
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    NOT_PROVIDED(fmi3EnterConfigurationMode, "no structural parameters");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    NOT_PROVIDED(fmi3ExitConfigurationMode, "no structural parameters");
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    NOT_PROVIDED(fmi3EvaluateDiscreteStates, "hasEventMode = false");
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    NOT_PROVIDED(fmi3EnterContinuousTimeMode, "Co-Simulation only");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    (void)discreteStatesNeedUpdate; (void)terminateSimulation; (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged; (void)nextEventTimeDefined; (void)nextEventTime;
    NOT_PROVIDED(fmi3UpdateDiscreteStates, "hasEventMode = false");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies)
{
    (void)valueReference; (void)nDependencies;
    NOT_PROVIDED(fmi3GetNumberOfVariableDependencies, "the dependencies are in modelDescription.xml");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    NOT_PROVIDED(fmi3GetVariableDependencies, "the dependencies are in modelDescription.xml");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    NOT_PROVIDED(fmi3GetDirectionalDerivative, "providesDirectionalDerivatives = false");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    NOT_PROVIDED(fmi3GetAdjointDerivative, "providesAdjointDerivatives = false");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    (void)valueReferences; (void)orders; (void)values; (void)nValues;
    if (nValueReferences == 0) return unwrap(instance) ? fmi3OK : fmi3Error;
    NOT_PROVIDED(fmi3GetOutputDerivatives, "maxOutputDerivativeOrder = 0");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences; (void)nValueReferences; (void)intervals; (void)qualifiers;
    NOT_PROVIDED(fmi3GetIntervalDecimal, "no clocks");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions; (void)qualifiers;
    NOT_PROVIDED(fmi3GetIntervalFraction, "no clocks");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[])
{
    (void)valueReferences; (void)nValueReferences; (void)shifts;
    NOT_PROVIDED(fmi3GetShiftDecimal, "no clocks");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3GetShiftFraction, "no clocks");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[])
{
    (void)valueReferences; (void)nValueReferences; (void)intervals;
    NOT_PROVIDED(fmi3SetIntervalDecimal, "no clocks");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3SetIntervalFraction, "no clocks");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[])
{
    (void)valueReferences; (void)nValueReferences; (void)shifts;
    NOT_PROVIDED(fmi3SetShiftDecimal, "no clocks");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3SetShiftFraction, "no clocks");
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint; (void)enterEventMode; (void)terminateSimulation;
    NOT_PROVIDED(fmi3CompletedIntegratorStep, "Co-Simulation only");
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    (void)time;
    NOT_PROVIDED(fmi3SetTime, "Co-Simulation only");
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates; (void)nContinuousStates;
    NOT_PROVIDED(fmi3SetContinuousStates, "Co-Simulation only");
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    (void)derivatives; (void)nContinuousStates;
    NOT_PROVIDED(fmi3GetContinuousStateDerivatives, "Co-Simulation only");
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators)
{
    (void)eventIndicators; (void)nEventIndicators;
    NOT_PROVIDED(fmi3GetEventIndicators, "Co-Simulation only");
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates)
{
    (void)continuousStates; (void)nContinuousStates;
    NOT_PROVIDED(fmi3GetContinuousStates, "Co-Simulation only");
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates)
{
    (void)nominals; (void)nContinuousStates;
    NOT_PROVIDED(fmi3GetNominalsOfContinuousStates, "Co-Simulation only");
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    (void)nEventIndicators;
    NOT_PROVIDED(fmi3GetNumberOfEventIndicators, "Co-Simulation only");
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    (void)nContinuousStates;
    NOT_PROVIDED(fmi3GetNumberOfContinuousStates, "Co-Simulation only");
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference; (void)activationTime;
    NOT_PROVIDED(fmi3ActivateModelPartition, "Co-Simulation only");
}

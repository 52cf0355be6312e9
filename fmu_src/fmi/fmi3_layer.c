/*
 * fmi3_layer.c -- the FMI 3.0 interfaces, Co-Simulation and Model Exchange: each fmi3* function translates its
 * signature and status codes onto the instance core (instance.h), which does the work, and names itself in the
 * core's messages. The types these models use are Float64, Int32 and Boolean; the independent variable `time`
 * has value reference n_vars (beyond the model table). Co-Simulation's event mode, clocks and Scheduled Execution
 * are not provided (hasEventMode = false): those functions answer fmi3Error with a message.
 */
#include <stdio.h>

#include "fmi3Functions.h"
#include "instance.h"

/* The master's fmi3LogMessageCallback, with the instance's environment. */
static void emit3(const gf_host *host, const char *name, gf_status status, const char *category, const char *message)
{
    const fmi3LogMessageCallback log = (fmi3LogMessageCallback)host->logger;
    (void)name;
    if (log) log((fmi3InstanceEnvironment)host->env, (fmi3Status)status, category, message);
}

#define INSTANCE(instance) gf_instance *c = gf_instance_of(instance); if (!c) return fmi3Error
#define RUN(call) return (fmi3Status)(call)

/* Every variable is a scalar: nValues must equal nValueReferences. */
static int scalars(gf_instance *c, const char *fn, size_t nvr, size_t nValues)
{
    if (nvr == nValues) return 1;
    char text[200];
    snprintf(text, sizeof text, "nValues = %zu must equal nValueReferences = %zu (every variable is a scalar)",
             nValues, nvr);
    gf_report(c, GF_STATUS_ERROR, fn, text);
    return 0;
}

/* ---- lifecycle ---- */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    INSTANCE(instance);
    RUN(gf_set_debug_logging(c, "fmi3SetDebugLogging", loggingOn, nCategories, (const void *)categories));
}

static fmi3Instance refuse_instantiation(const gf_host *host, const char *name, const char *text)
{
    emit3(host, name, GF_STATUS_ERROR, "logStatusError", text);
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
    (void)resourcePath; (void)visible; (void)requiredIntermediateVariables; (void)intermediateUpdate;
    const gf_host host = { emit3, (void (*)(void))logMessage, instanceEnvironment, NULL, NULL };
    if (eventModeUsed)
        return refuse_instantiation(&host, instanceName, "fmi3InstantiateCoSimulation: event mode is not provided "
                                    "(hasEventMode = false); instantiate with eventModeUsed = false");
    if (nRequiredIntermediateVariables > 0)
        return refuse_instantiation(&host, instanceName,
                                    "fmi3InstantiateCoSimulation: intermediate updates are not provided");
    return gf_instantiate(GF_FMI3, GF_CS, "fmi3InstantiateCoSimulation", instanceName, instantiationToken, &host,
                          loggingOn, earlyReturnAllowed);
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)resourcePath; (void)visible;
    const gf_host host = { emit3, (void (*)(void))logMessage, instanceEnvironment, NULL, NULL };
    return gf_instantiate(GF_FMI3, GF_ME, "fmi3InstantiateModelExchange", instanceName, instantiationToken, &host,
                          loggingOn, 0);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    const gf_host host = { emit3, (void (*)(void))logMessage, instanceEnvironment, NULL, NULL };
    return refuse_instantiation(&host, instanceName,
                                "fmi3InstantiateScheduledExecution: this FMU provides no Scheduled Execution");
}

void fmi3FreeInstance(fmi3Instance instance) { gf_free_instance(gf_instance_of(instance)); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    INSTANCE(instance);
    static const char fn[] = "fmi3EnterInitializationMode";
    const gf_status s = gf_setup_experiment(c, fn, toleranceDefined, tolerance, startTime, stopTimeDefined,
                                            stopTime);
    RUN(s != GF_STATUS_OK ? s : gf_enter_initialization(c, fn));
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    INSTANCE(instance);
    RUN(gf_exit_initialization(c, "fmi3ExitInitializationMode"));
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    INSTANCE(instance);
    RUN(gf_terminate(c, "fmi3Terminate"));
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    INSTANCE(instance);
    RUN(gf_reset(c, "fmi3Reset"));
}

/* ---- values: fmi3Int32 is int, fmi3Boolean bool ---- */

#define VALUES(call, T, CTYPE, TYPE, CONST)                                                                     \
    fmi3Status fmi3##call##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],                 \
                             size_t nValueReferences, CONST fmi3##T values[], size_t nValues)                  \
    {                                                                                                          \
        INSTANCE(instance);                                                                                    \
        if (!scalars(c, "fmi3" #call #T, nValueReferences, nValues)) return fmi3Error;                        \
        RUN(gf_##call(c, "fmi3" #call #T, valueReferences, nValueReferences, values, CTYPE, TYPE));           \
    }
#define gf_Get gf_get
#define gf_Set gf_set
VALUES(Get, Float64, GF_C_DOUBLE, GF_REAL, )
VALUES(Get, Int32, GF_C_INT, GF_INTEGER, )
VALUES(Get, Boolean, GF_C_BOOL, GF_BOOLEAN, )
VALUES(Set, Float64, GF_C_DOUBLE, GF_REAL, const)
VALUES(Set, Int32, GF_C_INT, GF_INTEGER, const)
VALUES(Set, Boolean, GF_C_BOOL, GF_BOOLEAN, const)

/* Types no gearfmu variable has: any value reference is refused, naming it. */
#define NO_TYPE_GET(T, CT)                                                                                        \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],                     \
                          size_t nValueReferences, CT values[], size_t nValues)                                  \
    {                                                                                                            \
        INSTANCE(instance);                                                                                      \
        (void)values; (void)nValues;                                                                             \
        RUN(gf_no_variables(c, "fmi3Get" #T, GF_OP_GET, #T, valueReferences, nValueReferences));                \
    }
#define NO_TYPE_SET(T, CT)                                                                                        \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],                     \
                          size_t nValueReferences, const CT values[], size_t nValues)                            \
    {                                                                                                            \
        INSTANCE(instance);                                                                                      \
        (void)values; (void)nValues;                                                                             \
        RUN(gf_no_variables(c, "fmi3Set" #T, GF_OP_SET, #T, valueReferences, nValueReferences));                \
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
    INSTANCE(instance);
    (void)valueSizes; (void)values; (void)nValues;
    RUN(gf_no_variables(c, "fmi3GetBinary", GF_OP_GET, "Binary", valueReferences, nValueReferences));
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    INSTANCE(instance);
    (void)valueSizes; (void)values; (void)nValues;
    RUN(gf_no_variables(c, "fmi3SetBinary", GF_OP_SET, "Binary", valueReferences, nValueReferences));
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Clock values[])
{
    INSTANCE(instance);
    (void)values;
    RUN(gf_no_variables(c, "fmi3GetClock", GF_OP_NEVER, "Clock", valueReferences, nValueReferences));
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Clock values[])
{
    INSTANCE(instance);
    (void)values;
    RUN(gf_no_variables(c, "fmi3SetClock", GF_OP_NEVER, "Clock", valueReferences, nValueReferences));
}

/* ---- FMU state: the same versioned blob as the FMI 2.0 FMU ---- */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    INSTANCE(instance);
    RUN(gf_get_fmu_state(c, "fmi3GetFMUState", FMUState));
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    INSTANCE(instance);
    RUN(gf_set_fmu_state(c, "fmi3SetFMUState", FMUState));
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    INSTANCE(instance);
    RUN(gf_free_fmu_state(c, "fmi3FreeFMUState", FMUState));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    INSTANCE(instance);
    RUN(gf_serialized_size(c, "fmi3SerializedFMUStateSize", FMUState, size));
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size)
{
    INSTANCE(instance);
    RUN(gf_serialize(c, "fmi3SerializeFMUState", FMUState, serializedState, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState)
{
    INSTANCE(instance);
    RUN(gf_deserialize(c, "fmi3DeserializeFMUState", serializedState, size, FMUState));
}

/* ---- stepping ---- */

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    INSTANCE(instance);
    static const char fn[] = "fmi3DoStep";
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        RUN(gf_report(c, GF_STATUS_ERROR, fn, "eventHandlingNeeded, terminateSimulation, earlyReturn and "
                                              "lastSuccessfulTime must not be NULL"));
    gf_step_info info;
    const gf_status s = gf_do_step(c, fn, currentCommunicationPoint, communicationStepSize, &info);
    *eventHandlingNeeded = false;
    *earlyReturn = info.early_return != 0;
    *terminateSimulation = info.terminate != 0;
    *lastSuccessfulTime = info.last_time;
    RUN(s);
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    INSTANCE(instance);
    (void)valueReferences; (void)orders; (void)values; (void)nValues;
    RUN(gf_get_output_derivatives(c, "fmi3GetOutputDerivatives", nValueReferences));
}

/* ---- not provided ---- */

#define NOT_PROVIDED(call, op, why)                                                                           \
    INSTANCE(instance);                                                                                       \
    RUN(gf_not_provided(c, op, #call, "not provided (" why ")"))
#define NEVER GF_OP_NEVER
fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    INSTANCE(instance);
    RUN(gf_enter_event_mode(c, "fmi3EnterEventMode"));
}
fmi3Status fmi3EnterStepMode(fmi3Instance instance) { NOT_PROVIDED(fmi3EnterStepMode, NEVER, "hasEventMode = false"); }
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    NOT_PROVIDED(fmi3EnterConfigurationMode, NEVER, "no structural parameters");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    NOT_PROVIDED(fmi3ExitConfigurationMode, NEVER, "no structural parameters");
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    NOT_PROVIDED(fmi3EvaluateDiscreteStates, NEVER, "hasEventMode = false");
}
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    INSTANCE(instance);
    RUN(gf_enter_continuous_time_mode(c, "fmi3EnterContinuousTimeMode"));
}

/* Each out argument may be NULL (the importer asks only for what it needs). */
static void put_bool(fmi3Boolean *p, int value)
{
    if (p) *p = value ? fmi3True : fmi3False;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    INSTANCE(instance);
    gf_event_info info;
    const gf_status s = gf_update_discrete_states(c, "fmi3UpdateDiscreteStates", &info);
    if (s <= GF_STATUS_DISCARD) {
        put_bool(discreteStatesNeedUpdate, info.new_discrete_states_needed);
        put_bool(terminateSimulation, info.terminate);
        put_bool(nominalsOfContinuousStatesChanged, info.nominals_changed);
        put_bool(valuesOfContinuousStatesChanged, info.values_changed);
        put_bool(nextEventTimeDefined, info.next_time_defined);
        if (nextEventTime) *nextEventTime = info.next_time;
    }
    RUN(s);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies)
{
    (void)valueReference; (void)nDependencies;
    NOT_PROVIDED(fmi3GetNumberOfVariableDependencies, NEVER, "the dependencies are in modelDescription.xml");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    NOT_PROVIDED(fmi3GetVariableDependencies, NEVER, "the dependencies are in modelDescription.xml");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    INSTANCE(instance);
    static const char fn[] = "fmi3GetDirectionalDerivative";
    if (!scalars(c, fn, nKnowns, nSeed) || !scalars(c, fn, nUnknowns, nSensitivity)) return fmi3Error;
    RUN(gf_directional_derivative(c, fn, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity));
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    NOT_PROVIDED(fmi3GetAdjointDerivative, GF_OP_DIRECTIONAL_DERIVATIVE, "providesAdjointDerivatives = false");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences; (void)nValueReferences; (void)intervals; (void)qualifiers;
    NOT_PROVIDED(fmi3GetIntervalDecimal, NEVER, "no clocks");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions; (void)qualifiers;
    NOT_PROVIDED(fmi3GetIntervalFraction, NEVER, "no clocks");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[])
{
    (void)valueReferences; (void)nValueReferences; (void)shifts;
    NOT_PROVIDED(fmi3GetShiftDecimal, NEVER, "no clocks");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3GetShiftFraction, NEVER, "no clocks");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[])
{
    (void)valueReferences; (void)nValueReferences; (void)intervals;
    NOT_PROVIDED(fmi3SetIntervalDecimal, NEVER, "no clocks");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3SetIntervalFraction, NEVER, "no clocks");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[])
{
    (void)valueReferences; (void)nValueReferences; (void)shifts;
    NOT_PROVIDED(fmi3SetShiftDecimal, NEVER, "no clocks");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)nValueReferences; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3SetShiftFraction, NEVER, "no clocks");
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    INSTANCE(instance);
    (void)noSetFMUStatePriorToCurrentPoint;
    int enter = 0, terminate = 0;
    const gf_status s = gf_completed_integrator_step(c, "fmi3CompletedIntegratorStep", enterEventMode ? &enter : NULL,
                                                     terminateSimulation ? &terminate : NULL);
    if (s <= GF_STATUS_DISCARD) {
        put_bool(enterEventMode, enter);
        put_bool(terminateSimulation, terminate);
    }
    RUN(s);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    INSTANCE(instance);
    RUN(gf_set_time(c, "fmi3SetTime", time));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    INSTANCE(instance);
    RUN(gf_set_continuous_states(c, "fmi3SetContinuousStates", continuousStates, nContinuousStates));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    INSTANCE(instance);
    RUN(gf_get_continuous(c, "fmi3GetContinuousStateDerivatives", GF_ME_DERIVATIVES, derivatives, nContinuousStates));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators)
{
    INSTANCE(instance);
    RUN(gf_get_continuous(c, "fmi3GetEventIndicators", GF_ME_EVENT_INDICATORS, eventIndicators, nEventIndicators));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates)
{
    INSTANCE(instance);
    RUN(gf_get_continuous(c, "fmi3GetContinuousStates", GF_ME_STATES, continuousStates, nContinuousStates));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates)
{
    INSTANCE(instance);
    RUN(gf_get_continuous(c, "fmi3GetNominalsOfContinuousStates", GF_ME_NOMINALS, nominals, nContinuousStates));
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    INSTANCE(instance);
    RUN(gf_get_number_of(c, "fmi3GetNumberOfEventIndicators", 0, nEventIndicators));
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    INSTANCE(instance);
    RUN(gf_get_number_of(c, "fmi3GetNumberOfContinuousStates", 1, nContinuousStates));
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference; (void)activationTime;
    NOT_PROVIDED(fmi3ActivateModelPartition, NEVER, "no Scheduled Execution");
}

/*
 * fmi2_layer.c -- the FMI 2.0 interfaces, Co-Simulation and Model Exchange: each fmi2* function translates its
 * signature and status codes onto the instance core (instance.h), which does the work, and names itself in the
 * core's messages.
 */
#include <stdio.h>

#include "fmi2Functions.h"
#include "instance.h"

/* The master's fmi2CallbackLogger, with the instance's environment. */
static void emit2(const gf_host *host, const char *name, gf_status status, const char *category, const char *message)
{
    const fmi2CallbackLogger logger = (fmi2CallbackLogger)host->logger;
    if (logger) logger((fmi2ComponentEnvironment)host->env, name, (fmi2Status)status, category, message);
}

/* The instance behind `comp`, or NULL (not an instance of this FMU: fmi2Error without a message). */
#define INSTANCE(comp) gf_instance *c = gf_instance_of(comp); if (!c) return fmi2Error
#define RUN(call) return (fmi2Status)(call)

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    INSTANCE(comp);
    RUN(gf_set_debug_logging(c, "fmi2SetDebugLogging", loggingOn, nCategories, (const void *)categories));
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)fmuResourceLocation;
    (void)visible;
    gf_host host = { emit2, NULL, NULL, NULL, NULL };
    if (functions) {
        host.logger = (void (*)(void))functions->logger;
        host.env = functions->componentEnvironment;
        host.alloc = functions->allocateMemory;
        host.release = functions->freeMemory;
    }
    if (fmuType != fmi2CoSimulation && fmuType != fmi2ModelExchange) {
        char text[200];
        snprintf(text, sizeof text, "fmi2Instantiate: fmuType = %d is neither fmi2ModelExchange nor fmi2CoSimulation",
                 (int)fmuType);
        emit2(&host, instanceName ? instanceName : "?", GF_STATUS_ERROR, "logStatusError", text);
        return NULL;
    }
    return gf_instantiate(GF_FMI2, fmuType == fmi2ModelExchange ? GF_ME : GF_CS, "fmi2Instantiate", instanceName,
                          fmuGUID, &host, loggingOn, 0);
}

void fmi2FreeInstance(fmi2Component comp) { gf_free_instance(gf_instance_of(comp)); }

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    INSTANCE(comp);
    RUN(gf_setup_experiment(c, "fmi2SetupExperiment", toleranceDefined, tolerance, startTime, stopTimeDefined,
                            stopTime));
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    INSTANCE(comp);
    RUN(gf_enter_initialization(c, "fmi2EnterInitializationMode"));
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    INSTANCE(comp);
    RUN(gf_exit_initialization(c, "fmi2ExitInitializationMode"));
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
    INSTANCE(comp);
    RUN(gf_terminate(c, "fmi2Terminate"));
}

fmi2Status fmi2Reset(fmi2Component comp)
{
    INSTANCE(comp);
    RUN(gf_reset(c, "fmi2Reset"));
}

/* ---- get / set: fmi2Integer and fmi2Boolean are int ---- */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    INSTANCE(comp);
    RUN(gf_get(c, "fmi2GetReal", vr, nvr, value, GF_C_DOUBLE, GF_REAL));
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    INSTANCE(comp);
    RUN(gf_get(c, "fmi2GetInteger", vr, nvr, value, GF_C_INT, GF_INTEGER));
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    INSTANCE(comp);
    RUN(gf_get(c, "fmi2GetBoolean", vr, nvr, value, GF_C_INT, GF_BOOLEAN));
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    INSTANCE(comp);
    (void)value;
    RUN(gf_no_variables(c, "fmi2GetString", GF_OP_GET, "String", vr, nvr));
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    INSTANCE(comp);
    RUN(gf_set(c, "fmi2SetReal", vr, nvr, value, GF_C_DOUBLE, GF_REAL));
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    INSTANCE(comp);
    RUN(gf_set(c, "fmi2SetInteger", vr, nvr, value, GF_C_INT, GF_INTEGER));
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    INSTANCE(comp);
    RUN(gf_set(c, "fmi2SetBoolean", vr, nvr, value, GF_C_INT, GF_BOOLEAN));
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    INSTANCE(comp);
    (void)value;
    RUN(gf_no_variables(c, "fmi2SetString", GF_OP_SET, "String", vr, nvr));
}

/* ---- FMU state ---- */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    INSTANCE(comp);
    RUN(gf_get_fmu_state(c, "fmi2GetFMUstate", FMUstate));
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate FMUstate)
{
    INSTANCE(comp);
    RUN(gf_set_fmu_state(c, "fmi2SetFMUstate", FMUstate));
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    INSTANCE(comp);
    RUN(gf_free_fmu_state(c, "fmi2FreeFMUstate", FMUstate));
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate FMUstate, size_t *size)
{
    INSTANCE(comp);
    RUN(gf_serialized_size(c, "fmi2SerializedFMUstateSize", FMUstate, size));
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    INSTANCE(comp);
    RUN(gf_serialize(c, "fmi2SerializeFMUstate", FMUstate, (unsigned char *)serializedState, size));
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    INSTANCE(comp);
    RUN(gf_deserialize(c, "fmi2DeSerializeFMUstate", (const unsigned char *)serializedState, size, FMUstate));
}

/* ---- derivatives ---- */

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    INSTANCE(comp);
    RUN(gf_directional_derivative(c, "fmi2GetDirectionalDerivative", vUnknown_ref, nUnknown, vKnown_ref, nKnown,
                                  dvKnown, dvUnknown));
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    INSTANCE(comp);
    RUN(gf_set_input_derivatives(c, "fmi2SetRealInputDerivatives", vr, nvr, order, value));
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    INSTANCE(comp);
    (void)vr; (void)order; (void)value;
    RUN(gf_get_output_derivatives(c, "fmi2GetRealOutputDerivatives", nvr));
}

/* ---- stepping and status ---- */

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    INSTANCE(comp);
    gf_step_info info;
    (void)noSetFMUStatePriorToCurrentPoint;
    RUN(gf_do_step(c, "fmi2DoStep", currentCommunicationPoint, communicationStepSize, &info));
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    INSTANCE(comp);
    RUN(gf_not_provided(c, GF_OP_NEVER, "fmi2CancelStep", "no asynchronous step is pending (steps are synchronous)"));
}

/* The status kinds of FMI 2.0 section 4.2.3 these FMUs answer. */
static fmi2Status unavailable(gf_instance *c, const char *fn, fmi2StatusKind s)
{
    char text[80];
    snprintf(text, sizeof text, "status kind %d is not available", (int)s);
    return (fmi2Status)gf_report(c, GF_STATUS_DISCARD, fn, text);
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value)
{
    INSTANCE(comp);
    static const char fn[] = "fmi2GetStatus";
    if (gf_status_query(c, fn, value) != GF_STATUS_OK) return fmi2Error;
    if (s != fmi2DoStepStatus) return unavailable(c, fn, s);
    *value = fmi2OK; /* doStep is synchronous: never pending */
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value)
{
    INSTANCE(comp);
    static const char fn[] = "fmi2GetRealStatus";
    if (gf_status_query(c, fn, value) != GF_STATUS_OK) return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return unavailable(c, fn, s);
    *value = gf_last_time(c);
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value)
{
    INSTANCE(comp);
    static const char fn[] = "fmi2GetIntegerStatus";
    if (gf_status_query(c, fn, value) != GF_STATUS_OK) return fmi2Error;
    return unavailable(c, fn, s);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value)
{
    INSTANCE(comp);
    static const char fn[] = "fmi2GetBooleanStatus";
    if (gf_status_query(c, fn, value) != GF_STATUS_OK) return fmi2Error;
    if (s != fmi2Terminated) return unavailable(c, fn, s);
    *value = gf_terminated(c) ? fmi2True : fmi2False; /* the model ended the simulation (unbounded motion) */
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value)
{
    INSTANCE(comp);
    static const char fn[] = "fmi2GetStringStatus";
    if (gf_status_query(c, fn, value) != GF_STATUS_OK) return fmi2Error;
    return unavailable(c, fn, s);
}

/* ---- Model Exchange ---- */

fmi2Status fmi2EnterEventMode(fmi2Component comp)
{
    INSTANCE(comp);
    RUN(gf_enter_event_mode(c, "fmi2EnterEventMode"));
}

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *fmi2eventInfo)
{
    INSTANCE(comp);
    gf_event_info info;
    const gf_status s = gf_update_discrete_states(c, "fmi2NewDiscreteStates", fmi2eventInfo ? &info : NULL);
    if (s <= GF_STATUS_DISCARD && fmi2eventInfo) {
        fmi2eventInfo->newDiscreteStatesNeeded = info.new_discrete_states_needed;
        fmi2eventInfo->terminateSimulation = info.terminate;
        fmi2eventInfo->nominalsOfContinuousStatesChanged = info.nominals_changed;
        fmi2eventInfo->valuesOfContinuousStatesChanged = info.values_changed;
        fmi2eventInfo->nextEventTimeDefined = info.next_time_defined;
        fmi2eventInfo->nextEventTime = info.next_time;
    }
    RUN(s);
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp)
{
    INSTANCE(comp);
    RUN(gf_enter_continuous_time_mode(c, "fmi2EnterContinuousTimeMode"));
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    INSTANCE(comp);
    (void)noSetFMUStatePriorToCurrentPoint;
    int enter = 0, terminate = 0;
    const gf_status s = gf_completed_integrator_step(c, "fmi2CompletedIntegratorStep",
                                                     enterEventMode ? &enter : NULL,
                                                     terminateSimulation ? &terminate : NULL);
    if (s <= GF_STATUS_DISCARD && enterEventMode && terminateSimulation) {
        *enterEventMode = enter;
        *terminateSimulation = terminate;
    }
    RUN(s);
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time)
{
    INSTANCE(comp);
    RUN(gf_set_time(c, "fmi2SetTime", time));
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx)
{
    INSTANCE(comp);
    RUN(gf_set_continuous_states(c, "fmi2SetContinuousStates", x, nx));
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real derivatives[], size_t nx)
{
    INSTANCE(comp);
    RUN(gf_get_continuous(c, "fmi2GetDerivatives", GF_ME_DERIVATIVES, derivatives, nx));
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real eventIndicators[], size_t ni)
{
    INSTANCE(comp);
    RUN(gf_get_continuous(c, "fmi2GetEventIndicators", GF_ME_EVENT_INDICATORS, eventIndicators, ni));
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx)
{
    INSTANCE(comp);
    RUN(gf_get_continuous(c, "fmi2GetContinuousStates", GF_ME_STATES, x, nx));
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx)
{
    INSTANCE(comp);
    RUN(gf_get_continuous(c, "fmi2GetNominalsOfContinuousStates", GF_ME_NOMINALS, x_nominal, nx));
}

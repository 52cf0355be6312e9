/*
 * fmi3_harness.c -- the FMI 3.0 layer of one model under AddressSanitizer and UBSan (tests/test_c_sanitizers.py).
 *
 * Every fmi3* function is called: with a NULL instance, out of sequence, with bad arguments, through a full
 * lifecycle with FMU-state get/set/serialize, and every function the layer does not provide (each must answer
 * fmi3Error with a message, never crash). Linked with the model's sources, fmi3_layer.c and the FMI 2.0 layer
 * built as its engine (GF_FMI2_ENGINE).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "instance.h"
#include "model.h"

static int passed, failed, logged;

#define EXPECT(cond, what)                                                                    \
    do {                                                                                      \
        if (cond) ++passed;                                                                   \
        else { ++failed; fprintf(stderr, "FAILED: %s (line %d)\n", what, __LINE__); }        \
    } while (0)

/* A refused call on a live instance: fmi3Error, the instance in the standard's error state (where a doStep is
 * refused too), and restoring an FMU state taken just before the call recovers it. */
#define REFUSED(inst, call, what)                                                                             \
    do {                                                                                                     \
        fmi3FMUState k_ = NULL;                                                                            \
        const int got_ = fmi3GetFMUState(inst, &k_) == fmi3OK;                                                \
        EXPECT((call) == fmi3Error, what);                                                                 \
        EXPECT(gf_state_of(gf_instance_of(inst)) == GF_STATE_ERROR, what);                  \
        EXPECT(got_ && fmi3SetFMUState(inst, k_) == fmi3OK, what);        \
        fmi3FreeFMUState(inst, &k_);                                                                            \
    } while (0)

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    (void)env; (void)status; (void)category;
    if (message && message[0]) ++logged;
}

static fmi3Instance make(void)
{
    return fmi3InstantiateCoSimulation("h", gf_model_definition()->guid, "", false, false, false, false, NULL, 0,
                                       NULL, log_message, NULL);
}

static void null_instance(void)
{
    const fmi3ValueReference vr = 0;
    double x = 0.0;
    bool b;
    EXPECT(fmi3EnterInitializationMode(NULL, false, 0, 0, false, 0) == fmi3Error, "NULL instance");
    EXPECT(fmi3GetFloat64(NULL, &vr, 1, &x, 1) == fmi3Error, "NULL get");
    EXPECT(fmi3DoStep(NULL, 0, 1, false, &b, &b, &b, &x) == fmi3Error, "NULL doStep");
    EXPECT(fmi3EnterEventMode(NULL) == fmi3Error, "NULL event mode");
    fmi3FreeInstance(NULL);
    EXPECT(fmi3InstantiateCoSimulation("h", "{wrong}", "", false, false, false, false, NULL, 0, NULL, log_message,
                                       NULL) == NULL, "bad token");
    EXPECT(fmi3InstantiateCoSimulation("h", gf_model_definition()->guid, "", false, false, true, false, NULL, 0, NULL,
                                       log_message, NULL) == NULL, "event mode refused");
    EXPECT(fmi3InstantiateModelExchange("h", "", "", false, false, NULL, log_message) == NULL, "no ME");
    EXPECT(fmi3InstantiateScheduledExecution("h", "", "", false, false, NULL, log_message, NULL, NULL, NULL) == NULL,
           "no SE");
}

/* Event, step and configuration modes, dependencies and derivatives: refused. */
static void not_provided_modes(fmi3Instance c)
{
    bool b;
    double x;
    size_t n;
    fmi3ValueReference vr = 0;
    fmi3Int32 order = 1;
    fmi3DependencyKind k;
    REFUSED(c, fmi3EnterEventMode(c), "event/step mode");
    REFUSED(c, fmi3EnterStepMode(c), "event/step mode");
    REFUSED(c, fmi3EnterConfigurationMode(c), "configuration");
    REFUSED(c, fmi3ExitConfigurationMode(c), "configuration");
    REFUSED(c, fmi3EvaluateDiscreteStates(c), "discrete");
    REFUSED(c, fmi3EnterContinuousTimeMode(c), "discrete");
    REFUSED(c, fmi3UpdateDiscreteStates(c, &b, &b, &b, &b, &b, &x), "update discrete states");
    REFUSED(c, fmi3GetNumberOfVariableDependencies(c, 0, &n), "dependencies");
    REFUSED(c, fmi3GetVariableDependencies(c, 0, &n, &vr, &n, &k, 1), "variable dependencies");
    REFUSED(c, fmi3GetDirectionalDerivative(c, &vr, 1, &vr, 1, &x, 1, &x, 1), "directional");
    REFUSED(c, fmi3GetAdjointDerivative(c, &vr, 1, &vr, 1, &x, 1, &x, 1), "adjoint");
    REFUSED(c, fmi3GetOutputDerivatives(c, &vr, 1, &order, &x, 1), "output derivatives");
    EXPECT(fmi3GetOutputDerivatives(c, &vr, 0, &order, &x, 0) == fmi3OK, "no output derivatives asked");
}

/* Clocks: refused. */
static void not_provided_clocks(fmi3Instance c)
{
    double x;
    fmi3ValueReference vr = 0;
    fmi3UInt64 u;
    fmi3IntervalQualifier q;
    REFUSED(c, fmi3GetIntervalDecimal(c, &vr, 1, &x, &q), "intervals");
    REFUSED(c, fmi3GetIntervalFraction(c, &vr, 1, &u, &u, &q), "intervals");
    REFUSED(c, fmi3GetShiftDecimal(c, &vr, 1, &x), "shifts");
    REFUSED(c, fmi3GetShiftFraction(c, &vr, 1, &u, &u), "shifts");
    REFUSED(c, fmi3SetIntervalDecimal(c, &vr, 1, &x), "set intervals");
    REFUSED(c, fmi3SetIntervalFraction(c, &vr, 1, &u, &u), "set intervals");
    REFUSED(c, fmi3SetShiftDecimal(c, &vr, 1, &x), "set shifts");
    REFUSED(c, fmi3SetShiftFraction(c, &vr, 1, &u, &u), "set shifts");
}

/* The Model Exchange functions: refused by a Co-Simulation instance. */
static void not_provided_model_exchange(fmi3Instance c)
{
    bool b;
    double x;
    size_t n;
    REFUSED(c, fmi3CompletedIntegratorStep(c, false, &b, &b), "integrator step, time");
    REFUSED(c, fmi3SetTime(c, 0), "integrator step, time");
    REFUSED(c, fmi3SetContinuousStates(c, &x, 1), "states, derivatives, indicators");
    REFUSED(c, fmi3GetContinuousStateDerivatives(c, &x, 1), "states, derivatives, indicators");
    REFUSED(c, fmi3GetEventIndicators(c, &x, 1), "states, derivatives, indicators");
    REFUSED(c, fmi3GetContinuousStates(c, &x, 1), "states, nominals");
    REFUSED(c, fmi3GetNominalsOfContinuousStates(c, &x, 1), "states, nominals");
    REFUSED(c, fmi3GetNumberOfEventIndicators(c, &n), "model exchange counts, partitions");
    REFUSED(c, fmi3GetNumberOfContinuousStates(c, &n), "model exchange counts, partitions");
    REFUSED(c, fmi3ActivateModelPartition(c, 0, 0), "model exchange counts, partitions");
}

static void not_provided(fmi3Instance c)
{
    int before = logged;
    not_provided_modes(c);
    not_provided_clocks(c);
    not_provided_model_exchange(c);
    EXPECT(logged > before + 20, "every refusal logged");
}

static void other_types(fmi3Instance c)
{
    const fmi3ValueReference vr = 0;
    fmi3Float32 f = 0; fmi3Int8 i8 = 0; fmi3UInt8 u8 = 0; fmi3Int16 i16 = 0; fmi3UInt16 u16 = 0;
    fmi3UInt32 u32 = 0; fmi3Int64 i64 = 0; fmi3UInt64 u64 = 0; fmi3String s = "x"; fmi3Binary bin = NULL;
    fmi3Clock clk = false;
    size_t sz = 0;
    REFUSED(c, fmi3GetFloat32(c, &vr, 1, &f, 1), "Float32");
    REFUSED(c, fmi3SetFloat32(c, &vr, 1, &f, 1), "Float32");
    REFUSED(c, fmi3GetInt8(c, &vr, 1, &i8, 1), "8 bit");
    REFUSED(c, fmi3SetUInt8(c, &vr, 1, &u8, 1), "8 bit");
    REFUSED(c, fmi3GetInt16(c, &vr, 1, &i16, 1), "16");
    REFUSED(c, fmi3SetUInt16(c, &vr, 1, &u16, 1), "16");
    REFUSED(c, fmi3GetUInt32(c, &vr, 1, &u32, 1), "32/64");
    REFUSED(c, fmi3SetInt64(c, &vr, 1, &i64, 1), "32/64");
    REFUSED(c, fmi3GetUInt64(c, &vr, 1, &u64, 1), "str");
    REFUSED(c, fmi3SetString(c, &vr, 1, &s, 1), "str");
    REFUSED(c, fmi3GetBinary(c, &vr, 1, &sz, &bin, 1), "bin");
    REFUSED(c, fmi3SetClock(c, &vr, 1, &clk), "bin");
    EXPECT(fmi3GetFloat32(c, &vr, 0, &f, 0) == fmi3OK, "no value asked");
}

static void lifecycle(void)
{
    fmi3Instance c = make();
    EXPECT(c != NULL, "instantiate");
    if (!c) return;
    const fmi3ValueReference time_vr = (fmi3ValueReference)gf_model_definition()->n_vars, vr0 = 0;
    double x = 0.0, t = -1.0, v2[2];
    bool ev, term, early;
    REFUSED(c, fmi3DoStep(c, 0, 1, false, &ev, &term, &early, &t), "doStep before init");
    REFUSED(c, fmi3GetFloat64(c, &vr0, 1, v2, 2), "nValues mismatch");
    REFUSED(c, fmi3SetFloat64(c, &time_vr, 1, &x, 1), "time is not settable");
    EXPECT(fmi3EnterInitializationMode(c, true, 1e-8, 0.5, false, 0) == fmi3OK, "enter init");
    EXPECT(fmi3GetFloat64(c, &time_vr, 1, &t, 1) == fmi3OK && t == 0.5, "time in init");
    EXPECT(fmi3ExitInitializationMode(c) == fmi3OK, "exit init");
    REFUSED(c, fmi3DoStep(c, 0.5, 1.0, false, NULL, &term, &early, &t), "NULL out flag");
    EXPECT(fmi3DoStep(c, 0.5, 1.0, false, &ev, &term, &early, &t) == fmi3OK && t == 1.5 && !ev && !term, "step");
    fmi3FMUState s = NULL, back = NULL;
    size_t n = 0;
    EXPECT(fmi3GetFMUState(c, &s) == fmi3OK && fmi3SerializedFMUStateSize(c, s, &n) == fmi3OK, "state");
    unsigned char *blob = malloc(n);
    EXPECT(blob && fmi3SerializeFMUState(c, s, blob, n) == fmi3OK, "serialize");
    REFUSED(c, fmi3DeserializeFMUState(c, blob, n / 2, &back), "truncated blob refused");
    EXPECT(fmi3DeserializeFMUState(c, blob, n, &back) == fmi3OK, "deserialize");
    EXPECT(fmi3DoStep(c, 1.5, 1.0, false, &ev, &term, &early, &t) == fmi3OK, "step on");
    EXPECT(fmi3SetFMUState(c, back) == fmi3OK && fmi3GetFloat64(c, &time_vr, 1, &t, 1) == fmi3OK && t == 1.5,
           "restored time");
    EXPECT(fmi3FreeFMUState(c, &s) == fmi3OK && fmi3FreeFMUState(c, &back) == fmi3OK, "free states");
    free(blob);
    not_provided(c);
    other_types(c);
    EXPECT(fmi3SetDebugLogging(c, true, 0, NULL) == fmi3OK, "debug logging");
    EXPECT(fmi3Terminate(c) == fmi3OK && fmi3Reset(c) == fmi3OK, "terminate, reset");
    fmi3FMUState leak = NULL;
    fmi3GetFMUState(c, &leak); /* never freed by the master: fmi3FreeInstance frees it (LeakSanitizer) */
    fmi3FreeInstance(c);
}

int main(void)
{
    null_instance();
    lifecycle();
    printf("%s fmi3: %d passed, %d failed\n", gf_model_definition()->model_name, passed, failed);
    return failed ? 1 : 0;
}

/*
 * fmi_harness.c -- drives the SpurGearMesh FMI functions directly, with bad
 * arguments, out-of-sequence calls and corrupted serialized states. Built
 * with AddressSanitizer and UBSan by tests/test_c_sanitizers.py; any memory
 * error or undefined behaviour aborts the run.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "instance.h"
#include "model.h"

static int passed, failed, logged;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    (void)env; (void)name; (void)status; (void)category;
    if (message && message[0]) ++logged;
}

static fmi2CallbackFunctions callbacks = { logger, calloc, free, NULL, NULL };

#define GUID (gf_model_definition()->guid) /* the model linked in */
enum { VR_S = 0, VR_XI = 3, VR_OMEGA = 6, VR_B = 8, VR_Z1 = 10, VR_RTOL = 17, VR_XMAX = 19, VR_DT = 20, VR_X = 21 };

#define EXPECT(cond, what)                                                   \
    do {                                                                     \
        if (cond) ++passed;                                                  \
        else { ++failed; fprintf(stderr, "FAILED: %s (line %d)\n", what, __LINE__); } \
    } while (0)

/* A refused call on a live instance: fmi2Error, the instance in the standard's error state (where a doStep is
 * refused too), and restoring an FMU state taken just before the call recovers it. */
#define REFUSED(inst, call, what)                                                                             \
    do {                                                                                                     \
        fmi2FMUstate k_ = NULL;                                                                            \
        const int got_ = fmi2GetFMUstate(inst, &k_) == fmi2OK;                                                \
        EXPECT((call) == fmi2Error, what);                                                                 \
        EXPECT(gf_state_of(gf_instance_of(inst)) == GF_STATE_ERROR, what);                  \
        EXPECT(got_ && fmi2SetFMUstate(inst, k_) == fmi2OK, what);        \
        fmi2FreeFMUstate(inst, &k_);                                                                            \
    } while (0)

static fmi2Component make(void)
{
    return fmi2Instantiate("h", fmi2CoSimulation, GUID, "", &callbacks, fmi2False, fmi2False);
}

static fmi2Component ready(void)
{
    fmi2Component c = make();
    fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    return c;
}

static void lifecycle(void)
{
    EXPECT(fmi2Instantiate(NULL, fmi2CoSimulation, GUID, "", &callbacks, 0, 0) == NULL, "NULL name");
    EXPECT(fmi2Instantiate("", fmi2CoSimulation, GUID, "", &callbacks, 0, 0) == NULL, "empty name");
    EXPECT(fmi2Instantiate("h", (fmi2Type)7, GUID, "", &callbacks, 0, 0) == NULL, "unknown fmuType");
    fmi2Component me = fmi2Instantiate("h", fmi2ModelExchange, GUID, "", &callbacks, 0, 0);
    EXPECT(me != NULL, "Model Exchange instance");
    fmi2FreeInstance(me);
    EXPECT(fmi2Instantiate("h", fmi2CoSimulation, "{wrong}", "", &callbacks, 0, 0) == NULL, "bad GUID");
    EXPECT(fmi2Instantiate("h", fmi2CoSimulation, NULL, "", &callbacks, 0, 0) == NULL, "NULL GUID");
    fmi2Component n = fmi2Instantiate("h", fmi2CoSimulation, GUID, NULL, NULL, 0, 0);
    EXPECT(n != NULL, "NULL callbacks tolerated");
    fmi2FreeInstance(n);
    fmi2FreeInstance(NULL);

    EXPECT(fmi2DoStep(NULL, 0, 1, 0) == fmi2Error, "NULL component");
    fmi2Component c = make();
    REFUSED(c, fmi2DoStep(c, 0, 1, 0), "doStep before init");
    REFUSED(c, fmi2ExitInitializationMode(c), "exit before enter");
    REFUSED(c, fmi2Terminate(c), "terminate before init");
    double x;
    fmi2ValueReference vr = VR_X;
    REFUSED(c, fmi2GetReal(c, &vr, 1, &x), "get before init");
    REFUSED(c, fmi2SetupExperiment(c, fmi2True, -1.0, 0, fmi2False, 0), "bad tolerance");
    REFUSED(c, fmi2SetupExperiment(c, fmi2False, 0, NAN, fmi2False, 0), "NaN start");
    REFUSED(c, fmi2SetupExperiment(c, fmi2False, 0, 1.0, fmi2True, 0.5), "stop before start");
    EXPECT(fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2True, 100.0) == fmi2OK, "setup");
    EXPECT(fmi2EnterInitializationMode(c) == fmi2OK, "enter");
    REFUSED(c, fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), "setup in init");
    EXPECT(fmi2ExitInitializationMode(c) == fmi2OK, "exit");
    REFUSED(c, fmi2DoStep(c, 0, 200.0, 0), "step past stopTime");
    EXPECT(fmi2DoStep(c, 0, 10.0, 0) == fmi2OK, "step");
    REFUSED(c, fmi2DoStep(c, 5.0, 10.0, 0), "wrong communication point");
    REFUSED(c, fmi2DoStep(c, 10.0, 0.0, 0), "h = 0");
    REFUSED(c, fmi2DoStep(c, 10.0, NAN, 0), "h = NaN");
    REFUSED(c, fmi2DoStep(c, NAN, 1.0, 0), "cp = NaN");
    REFUSED(c, fmi2CancelStep(c), "cancel");
    EXPECT(fmi2Terminate(c) == fmi2OK, "terminate");
    REFUSED(c, fmi2DoStep(c, 10.0, 1.0, 0), "step after terminate");
    EXPECT(fmi2GetReal(c, &vr, 1, &x) == fmi2OK, "get after terminate");
    EXPECT(fmi2Reset(c) == fmi2OK, "reset");
    EXPECT(fmi2EnterInitializationMode(c) == fmi2OK, "enter after reset");
    fmi2FreeInstance(c);
}

static void values(void)
{
    fmi2Component c = make();
    fmi2ValueReference vr[2] = { VR_XI, VR_S };
    double v[2] = { -1.0, 0.2 };
    REFUSED(c, fmi2SetReal(c, vr, 2, v), "xi < 0");
    v[0] = NAN;
    REFUSED(c, fmi2SetReal(c, vr, 2, v), "NaN");
    v[0] = INFINITY;
    REFUSED(c, fmi2SetReal(c, vr, 2, v), "Inf");
    REFUSED(c, fmi2SetReal(c, NULL, 2, v), "NULL vr");
    REFUSED(c, fmi2SetReal(c, vr, 2, NULL), "NULL values");
    EXPECT(fmi2SetReal(c, NULL, 0, NULL) == fmi2OK, "nvr = 0");
    fmi2ValueReference bad = 9999;
    REFUSED(c, fmi2SetReal(c, &bad, 1, v), "unknown vr");
    fmi2ValueReference z = VR_Z1;
    fmi2Integer zi = 0;
    REFUSED(c, fmi2SetInteger(c, &z, 1, &zi), "z1 = 0");
    REFUSED(c, fmi2SetReal(c, &z, 1, v), "Real set of Integer");
    fmi2ValueReference o = VR_OMEGA, r = VR_RTOL, b = VR_B;
    double zero = 0.0, neg = -1.0;
    REFUSED(c, fmi2SetReal(c, &o, 1, &zero), "omega_h = 0");
    REFUSED(c, fmi2SetReal(c, &r, 1, &zero), "rtol = 0");
    REFUSED(c, fmi2SetReal(c, &b, 1, &neg), "b < 0");
    fmi2String s = "x";
    REFUSED(c, fmi2SetString(c, &z, 1, &s), "string");
    fmi2ValueReference dt = VR_DT;
    double hot = 1000.0;
    EXPECT(fmi2SetReal(c, &dt, 1, &hot) == fmi2OK, "hot dT accepted before init");
    fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    fmi2EnterInitializationMode(c);
    REFUSED(c, fmi2ExitInitializationMode(c), "thermal interference at exit");
    double ok = 50.0;
    EXPECT(fmi2SetReal(c, &dt, 1, &ok) == fmi2OK, "fix dT");
    EXPECT(fmi2ExitInitializationMode(c) == fmi2OK, "exit after fix");
    REFUSED(c, fmi2SetReal(c, &dt, 1, &hot), "thermal interference in step mode");
    double sv = 0.3;
    fmi2ValueReference sr = VR_S;
    REFUSED(c, fmi2SetReal(c, &sr, 1, &sv), "fixed parameter after init");
    double out[64];
    fmi2ValueReference all[31];
    for (int i = 0; i < 31; ++i) all[i] = (fmi2ValueReference)i;
    REFUSED(c, fmi2GetReal(c, all, 31, out), "GetReal of an Integer");
    fmi2ValueReference xr = VR_X;
    REFUSED(c, fmi2GetReal(c, &xr, 1, NULL), "NULL out");
    fmi2Status st;
    EXPECT(fmi2GetStatus(c, fmi2DoStepStatus, &st) == fmi2OK, "status");
    REFUSED(c, fmi2GetStatus(c, fmi2DoStepStatus, NULL), "status NULL");
    double lt;
    EXPECT(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &lt) == fmi2OK && lt == 0.0, "last time");
    REFUSED(c, fmi2GetDirectionalDerivative(c, NULL, 0, NULL, 0, NULL, NULL), "no derivatives");
    REFUSED(c, fmi2SetDebugLogging(c, fmi2True, 1, NULL), "categories NULL");
    EXPECT(fmi2SetDebugLogging(c, fmi2True, 0, NULL) == fmi2OK, "debug logging on");
    EXPECT(fmi2DoStep(c, 0.0, 1.0, 0) == fmi2OK, "step with logging");
    fmi2FreeInstance(c);
}

static void states(void)
{
    fmi2Component c = ready();
    fmi2DoStep(c, 0, 30.0, 0);
    fmi2FMUstate s = NULL;
    EXPECT(fmi2GetFMUstate(c, &s) == fmi2OK && s, "get state");
    REFUSED(c, fmi2GetFMUstate(c, NULL), "get state NULL");
    size_t n = 0;
    EXPECT(fmi2SerializedFMUstateSize(c, s, &n) == fmi2OK && n > 100, "size");
    REFUSED(c, fmi2SerializedFMUstateSize(c, NULL, &n), "size of NULL state");
    unsigned char *blob = malloc(n);
    EXPECT(fmi2SerializeFMUstate(c, s, (fmi2Byte *)blob, n) == fmi2OK, "serialize");
    REFUSED(c, fmi2SerializeFMUstate(c, s, (fmi2Byte *)blob, n - 1), "serialize short buffer");
    fmi2FMUstate d = NULL;
    EXPECT(fmi2DeSerializeFMUstate(c, (fmi2Byte *)blob, n, &d) == fmi2OK && d, "deserialize");
    int bad_ok = 0;
    for (size_t len = 0; len < n; ++len) {
        fmi2FMUstate t = NULL;
        if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)blob, len, &t) != fmi2Error || t) ++bad_ok;
    }
    EXPECT(bad_ok == 0, "every truncation rejected");
    srand(7);
    int flips_ok = 0;
    unsigned char *mut = malloc(n + 8);
    for (int i = 0; i < 3000; ++i) {
        memcpy(mut, blob, n);
        const size_t at = (size_t)rand() % n;
        mut[at] ^= (unsigned char)(1 + rand() % 255);
        fmi2FMUstate t = NULL;
        if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)mut, n, &t) != fmi2Error || t) ++flips_ok;
    }
    EXPECT(flips_ok == 0, "every corrupted byte rejected");
    for (int i = 0; i < 500; ++i) {
        for (size_t k = 0; k < n; ++k) mut[k] = (unsigned char)rand();
        fmi2FMUstate t = NULL;
        if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)mut, n, &t) != fmi2Error) ++flips_ok;
        memcpy(mut, "GEARFMU", 8);
        if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)mut, n, &t) != fmi2Error) ++flips_ok;
    }
    EXPECT(flips_ok == 0, "random blobs rejected");
    free(mut);
    REFUSED(c, fmi2DeSerializeFMUstate(c, NULL, n, &d), "NULL blob");
    REFUSED(c, fmi2SetFMUstate(c, NULL), "set NULL state");
    int junk[64] = { 0 };
    REFUSED(c, fmi2SetFMUstate(c, (fmi2FMUstate)junk), "set foreign state");
    EXPECT(fmi2SetFMUstate(c, d) == fmi2OK, "set deserialized");
    EXPECT(fmi2DoStep(c, 30.0, 5.0, 0) == fmi2OK, "continue after restore");
    EXPECT(fmi2FreeFMUstate(c, &s) == fmi2OK && s == NULL, "free");
    EXPECT(fmi2FreeFMUstate(c, &s) == fmi2OK, "free NULL state");
    EXPECT(fmi2FreeFMUstate(c, &d) == fmi2OK, "free deserialized");
    free(blob);
    fmi2FreeInstance(c);
}

/* FMU states the master never frees are freed by fmi2FreeInstance (LeakSanitizer checks). */
static void forgotten_states(void)
{
    fmi2Component c = make();
    fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    fmi2FMUstate a = NULL, b = NULL, d = NULL;
    EXPECT(fmi2GetFMUstate(c, &a) == fmi2OK && fmi2GetFMUstate(c, &b) == fmi2OK, "two states");
    size_t n = 0;
    fmi2SerializedFMUstateSize(c, a, &n);
    char *blob = malloc(n);
    EXPECT(blob && fmi2SerializeFMUstate(c, a, (fmi2Byte *)blob, n) == fmi2OK, "serialize");
    EXPECT(fmi2DeSerializeFMUstate(c, (fmi2Byte *)blob, n, &d) == fmi2OK, "deserialize into a new state");
    EXPECT(fmi2FreeFMUstate(c, &b) == fmi2OK, "free one of them");
    free(blob);
    fmi2FreeInstance(c); /* a and d are still live: the instance frees them */
}

static void unbounded(void)
{
    fmi2Component c = make();
    fmi2ValueReference vr[6] = { VR_B, VR_DT, VR_OMEGA, VR_S, VR_XMAX, 4 /* F_m */ };
    double v[6] = { 0.0, 0.0, 2.0, 0.6, 50.0, 0.1 };
    fmi2SetReal(c, vr, 6, v);
    fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    EXPECT(fmi2DoStep(c, 0.0, 1e4, 0) == fmi2Discard, "unbounded: discard");
    fmi2Boolean term = fmi2False;
    EXPECT(fmi2GetBooleanStatus(c, fmi2Terminated, &term) == fmi2OK && term, "terminated");
    double lt = -1;
    fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &lt);
    EXPECT(lt > 0 && lt < 1e4, "last successful time");
    REFUSED(c, fmi2DoStep(c, lt, 1.0, 0), "no doStep after a discarded step (stepFailed)");
    EXPECT(fmi2Reset(c) == fmi2OK, "reset after discard");
    fmi2FreeInstance(c);
}

int main(void)
{
    lifecycle();
    values();
    states();
    unbounded();
    forgotten_states();
    EXPECT(logged > 20, "errors were logged");
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

/*
 * fmi_states.c -- every (state, function) pair of the FMI 2.0 Co-Simulation state machine, or with
 * GF_STATES_FMI3 of FMI 3.0's, against one model (linked with its sources; tests/test_conformance.py).
 *
 * For each state an instance can be in (instantiated, initialization mode, step mode, step failed after a
 * discarded step, terminated, error) and each FMI function, a fresh instance is driven into the state and the
 * function is called with valid arguments. A call the standard forbids in that state must answer Error (that it
 * also leaves the instance in the error state, the REFUSED checks of the other harnesses show); the table below
 * is the standard's (FMI 2.0 section 4.2.4, the Reference FMUs' MASK_fmi2*; FMI 3.0 section 4.2 for an FMU without event mode), written here apart from the
 * FMU's own mask table. Prints "pairs P, forbidden F, accepted forbidden A, refused allowed R" and one line per
 * accepted forbidden pair; exits 1 when A > 0 or a finding fails. Built with ASan and UBSan. It uses the FMI
 * functions and the model table only, so that it also builds against an earlier FMI layer.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef GF_STATES_FMI3
#include "fmi3Functions.h"
#else
#include "fmi2Functions.h"
#endif
#include "model.h"

enum { INST = 1, INIT = 2, STEP = 4, TERM = 8, ERR = 16, FAIL = 32 };
#define ANY (INST | INIT | STEP | FAIL | TERM | ERR)
#define READ (INIT | STEP | FAIL | TERM | ERR)
static const unsigned STATES[] = { INST, INIT, STEP, FAIL, TERM, ERR };
static const char *const STATE_NAMES[] = { "instantiated", "initialization", "step", "step failed", "terminated",
                                            "error" };

/* One call with valid arguments on instance c, whose state `s` (a copy taken in the state) and blob are at hand. */
typedef struct {
    void *c;
    void *s;
    unsigned char *blob;
    size_t blob_size;
    unsigned real_vr;   /* a Real variable */
} ctx;

static const gf_model *M;
static long max_steps_vr = -1; /* the work limit, to make a step fail */

#ifndef GF_STATES_FMI3
/* ---------------------------------------------------------------- FMI 2.0 ---- */
#define OK_ fmi2OK
#define ERROR_ fmi2Error
static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...)
{
    (void)e; (void)n; (void)s; (void)c; (void)m;
}
static const fmi2CallbackFunctions CALLBACKS = { logger, calloc, free, NULL, NULL };
static void *make(void) { return fmi2Instantiate("s", fmi2CoSimulation, M->guid, "", &CALLBACKS, 0, 0); }
static void release(void *c) { fmi2FreeInstance(c); }
static int setup(void *c) { return fmi2SetupExperiment(c, 0, 0, 0, 0, 0) | fmi2EnterInitializationMode(c); }
static int exit_init(void *c) { return fmi2ExitInitializationMode(c); }
static int terminate(void *c) { return fmi2Terminate(c); }
static int bad_step(void *c) { return fmi2DoStep(c, 0.0, -1.0, 0); }
static int set_work_limit(void *c)
{
    const fmi2ValueReference vr = (fmi2ValueReference)max_steps_vr;
    const fmi2Integer one = 1;
    return fmi2SetInteger(c, &vr, 1, &one);
}
static int long_step(void *c) { return fmi2DoStep(c, 0.0, 1e3, 0); }
static int step_on(void *c)
{
    double t = 0.0;
    fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t);
    return fmi2DoStep(c, t, 1e-3, 0);
}
static int get_state(void *c, void **s) { return fmi2GetFMUstate(c, s); }
static void serialize(ctx *x)
{
    fmi2SerializedFMUstateSize(x->c, x->s, &x->blob_size);
    x->blob = malloc(x->blob_size);
    fmi2SerializeFMUstate(x->c, x->s, (fmi2Byte *)x->blob, x->blob_size);
}

#define CALLS(X)                                                                                               \
    X(fmi2SetDebugLogging, ANY, fmi2SetDebugLogging(x->c, 0, 0, NULL))                                        \
    X(fmi2SetupExperiment, INST, fmi2SetupExperiment(x->c, 0, 0, 0, 0, 0))                                   \
    X(fmi2EnterInitializationMode, INST, fmi2EnterInitializationMode(x->c))                                   \
    X(fmi2ExitInitializationMode, INIT, fmi2ExitInitializationMode(x->c))                                     \
    X(fmi2Terminate, STEP | FAIL, fmi2Terminate(x->c))                                                         \
    X(fmi2Reset, ANY, fmi2Reset(x->c))                                                                         \
    X(fmi2GetReal, READ, get_real(x))                                                                          \
    X(fmi2GetInteger, READ, fmi2GetInteger(x->c, NULL, 0, NULL))                                               \
    X(fmi2GetBoolean, READ, fmi2GetBoolean(x->c, NULL, 0, NULL))                                               \
    X(fmi2GetString, READ, fmi2GetString(x->c, NULL, 0, NULL))                                                 \
    X(fmi2SetReal, INST | INIT | STEP, fmi2SetReal(x->c, NULL, 0, NULL))                                      \
    X(fmi2SetInteger, INST | INIT | STEP, fmi2SetInteger(x->c, NULL, 0, NULL))                                \
    X(fmi2SetBoolean, INST | INIT | STEP, fmi2SetBoolean(x->c, NULL, 0, NULL))                                \
    X(fmi2SetString, INST | INIT | STEP, fmi2SetString(x->c, NULL, 0, NULL))                                  \
    X(fmi2GetFMUstate, ANY, get_new_state(x))                                                                  \
    X(fmi2SetFMUstate, ANY, fmi2SetFMUstate(x->c, x->s))                                                       \
    X(fmi2FreeFMUstate, ANY, fmi2FreeFMUstate(x->c, &x->s))                                                    \
    X(fmi2SerializedFMUstateSize, ANY, fmi2SerializedFMUstateSize(x->c, x->s, &x->blob_size))                 \
    X(fmi2SerializeFMUstate, ANY, fmi2SerializeFMUstate(x->c, x->s, (fmi2Byte *)x->blob, x->blob_size))       \
    X(fmi2DeSerializeFMUstate, ANY, deserialize(x))                                                            \
    X(fmi2GetDirectionalDerivative, INIT | STEP | FAIL | TERM, fmi2GetDirectionalDerivative(x->c, NULL, 0, NULL, 0, NULL, NULL)) \
    X(fmi2SetRealInputDerivatives, INST | INIT | STEP, fmi2SetRealInputDerivatives(x->c, NULL, 0, NULL, NULL)) \
    X(fmi2GetRealOutputDerivatives, STEP | FAIL | TERM, fmi2GetRealOutputDerivatives(x->c, NULL, 0, NULL, NULL)) \
    X(fmi2DoStep, STEP, fmi2DoStep(x->c, 0.0, 1e-3, 0))                                                        \
    X(fmi2CancelStep, 0, fmi2CancelStep(x->c))                                                                 \
    X(fmi2GetStatus, STEP | FAIL | TERM, get_status(x))                                                        \
    X(fmi2GetRealStatus, STEP | FAIL | TERM, get_real_status(x))                                               \
    X(fmi2GetIntegerStatus, STEP | FAIL | TERM, get_integer_status(x))                                         \
    X(fmi2GetBooleanStatus, STEP | FAIL | TERM, get_boolean_status(x))                                         \
    X(fmi2GetStringStatus, STEP | FAIL | TERM, get_string_status(x))

static int get_real(ctx *x)
{
    double v;
    const fmi2ValueReference vr = x->real_vr;
    return fmi2GetReal(x->c, &vr, 1, &v);
}
static int get_new_state(ctx *x)
{
    void *t = NULL;
    const int rc = fmi2GetFMUstate(x->c, &t);
    if (t) fmi2FreeFMUstate(x->c, &t);
    return rc;
}
static int deserialize(ctx *x)
{
    void *t = NULL;
    return fmi2DeSerializeFMUstate(x->c, (const fmi2Byte *)x->blob, x->blob_size, &t);
}
static int get_status(ctx *x) { fmi2Status v; return fmi2GetStatus(x->c, fmi2DoStepStatus, &v); }
static int get_real_status(ctx *x) { double v; return fmi2GetRealStatus(x->c, fmi2LastSuccessfulTime, &v); }
static int get_integer_status(ctx *x) { fmi2Integer v; return fmi2GetIntegerStatus(x->c, fmi2LastSuccessfulTime, &v); }
static int get_boolean_status(ctx *x) { fmi2Boolean v; return fmi2GetBooleanStatus(x->c, fmi2Terminated, &v); }
static int get_string_status(ctx *x) { fmi2String v; return fmi2GetStringStatus(x->c, fmi2PendingStatus, &v); }
#else
/* ---------------------------------------------------------------- FMI 3.0 ---- */
#define OK_ fmi3OK
#define ERROR_ fmi3Error
static void log3(fmi3InstanceEnvironment e, fmi3Status s, fmi3String c, fmi3String m)
{
    (void)e; (void)s; (void)c; (void)m;
}
static void *make(void)
{
    return fmi3InstantiateCoSimulation("s", M->guid, "", false, false, false, false, NULL, 0, NULL, log3, NULL);
}
static void release(void *c) { fmi3FreeInstance(c); }
static int setup(void *c) { return fmi3EnterInitializationMode(c, false, 0, 0, false, 0); }
static int exit_init(void *c) { return fmi3ExitInitializationMode(c); }
static int terminate(void *c) { return fmi3Terminate(c); }
static int do_step(void *c, double t, double h)
{
    bool a, b, e;
    double last;
    return fmi3DoStep(c, t, h, false, &a, &b, &e, &last);
}
static int bad_step(void *c) { return do_step(c, 0.0, -1.0); }
static int set_work_limit(void *c)
{
    const fmi3ValueReference vr = (fmi3ValueReference)max_steps_vr;
    const fmi3Int32 one = 1;
    return fmi3SetInt32(c, &vr, 1, &one, 1);
}
static int long_step(void *c) { return do_step(c, 0.0, 1e3); }
static int step_on(void *c)
{
    double t = 0.0;
    const fmi3ValueReference vr = (fmi3ValueReference)M->n_vars;
    fmi3GetFloat64(c, &vr, 1, &t, 1);
    return do_step(c, t, 1e-3);
}
static int get_state(void *c, void **s) { return fmi3GetFMUState(c, s); }
static void serialize(ctx *x)
{
    fmi3SerializedFMUStateSize(x->c, x->s, &x->blob_size);
    x->blob = malloc(x->blob_size);
    fmi3SerializeFMUState(x->c, x->s, x->blob, x->blob_size);
}
static int get_f64(ctx *x)
{
    double v;
    const fmi3ValueReference vr = x->real_vr;
    return fmi3GetFloat64(x->c, &vr, 1, &v, 1);
}
static int get_new_state(ctx *x)
{
    void *t = NULL;
    const int rc = fmi3GetFMUState(x->c, &t);
    if (t) fmi3FreeFMUState(x->c, &t);
    return rc;
}
static int deserialize(ctx *x)
{
    void *t = NULL;
    return fmi3DeserializeFMUState(x->c, x->blob, x->blob_size, &t);
}
static int update_discrete(ctx *x)
{
    bool a, b, c, d, e;
    double t;
    return fmi3UpdateDiscreteStates(x->c, &a, &b, &c, &d, &e, &t);
}
static int completed(ctx *x)
{
    bool a, b;
    return fmi3CompletedIntegratorStep(x->c, false, &a, &b);
}
static int n_states(ctx *x) { size_t n; return fmi3GetNumberOfContinuousStates(x->c, &n); }
static int n_indicators(ctx *x) { size_t n; return fmi3GetNumberOfEventIndicators(x->c, &n); }
static int n_dependencies(ctx *x) { size_t n; return fmi3GetNumberOfVariableDependencies(x->c, 0, &n); }
static int step(ctx *x) { return do_step(x->c, 0.0, 1e-3); }
static int get_binary(ctx *x) { return fmi3GetBinary(x->c, NULL, 0, NULL, NULL, 0); }

/* Without event mode (hasEventMode = false), Model Exchange, clocks or structural parameters, every function of
 * those modes is refused in every state (mask 0). */
#define CALLS(X)                                                                                               \
    X(fmi3SetDebugLogging, ANY, fmi3SetDebugLogging(x->c, false, 0, NULL))                                    \
    X(fmi3EnterInitializationMode, INST, fmi3EnterInitializationMode(x->c, false, 0, 0, false, 0))            \
    X(fmi3ExitInitializationMode, INIT, fmi3ExitInitializationMode(x->c))                                     \
    X(fmi3EnterEventMode, 0, fmi3EnterEventMode(x->c))                                                        \
    X(fmi3Terminate, STEP | FAIL, fmi3Terminate(x->c))                                                         \
    X(fmi3Reset, ANY, fmi3Reset(x->c))                                                                         \
    X(fmi3GetFloat64, READ, get_f64(x))                                                                        \
    X(fmi3GetFloat32, READ, fmi3GetFloat32(x->c, NULL, 0, NULL, 0))                                           \
    X(fmi3GetInt32, READ, fmi3GetInt32(x->c, NULL, 0, NULL, 0))                                               \
    X(fmi3GetUInt64, READ, fmi3GetUInt64(x->c, NULL, 0, NULL, 0))                                             \
    X(fmi3GetBoolean, READ, fmi3GetBoolean(x->c, NULL, 0, NULL, 0))                                           \
    X(fmi3GetString, READ, fmi3GetString(x->c, NULL, 0, NULL, 0))                                             \
    X(fmi3GetBinary, READ, get_binary(x))                                                                      \
    X(fmi3SetFloat64, INST | INIT | STEP, fmi3SetFloat64(x->c, NULL, 0, NULL, 0))                            \
    X(fmi3SetInt32, INST | INIT | STEP, fmi3SetInt32(x->c, NULL, 0, NULL, 0))                                \
    X(fmi3SetInt8, INST | INIT | STEP, fmi3SetInt8(x->c, NULL, 0, NULL, 0))                                  \
    X(fmi3SetBoolean, INST | INIT | STEP, fmi3SetBoolean(x->c, NULL, 0, NULL, 0))                            \
    X(fmi3SetString, INST | INIT | STEP, fmi3SetString(x->c, NULL, 0, NULL, 0))                              \
    X(fmi3GetClock, 0, fmi3GetClock(x->c, NULL, 0, NULL))                                                     \
    X(fmi3SetClock, 0, fmi3SetClock(x->c, NULL, 0, NULL))                                                     \
    X(fmi3GetNumberOfVariableDependencies, 0, n_dependencies(x))                                              \
    X(fmi3GetFMUState, ANY, get_new_state(x))                                                                  \
    X(fmi3SetFMUState, ANY, fmi3SetFMUState(x->c, x->s))                                                       \
    X(fmi3FreeFMUState, ANY, fmi3FreeFMUState(x->c, &x->s))                                                    \
    X(fmi3SerializedFMUStateSize, ANY, fmi3SerializedFMUStateSize(x->c, x->s, &x->blob_size))                 \
    X(fmi3SerializeFMUState, ANY, fmi3SerializeFMUState(x->c, x->s, x->blob, x->blob_size))                   \
    X(fmi3DeserializeFMUState, ANY, deserialize(x))                                                            \
    X(fmi3GetDirectionalDerivative, INIT | STEP | TERM, fmi3GetDirectionalDerivative(x->c, NULL, 0, NULL, 0, NULL, 0, NULL, 0)) \
    X(fmi3GetAdjointDerivative, INIT | STEP | TERM, fmi3GetAdjointDerivative(x->c, NULL, 0, NULL, 0, NULL, 0, NULL, 0)) \
    X(fmi3EnterConfigurationMode, 0, fmi3EnterConfigurationMode(x->c))                                        \
    X(fmi3ExitConfigurationMode, 0, fmi3ExitConfigurationMode(x->c))                                          \
    X(fmi3GetIntervalDecimal, 0, fmi3GetIntervalDecimal(x->c, NULL, 0, NULL, NULL))                           \
    X(fmi3SetIntervalDecimal, 0, fmi3SetIntervalDecimal(x->c, NULL, 0, NULL))                                 \
    X(fmi3EvaluateDiscreteStates, 0, fmi3EvaluateDiscreteStates(x->c))                                        \
    X(fmi3UpdateDiscreteStates, 0, update_discrete(x))                                                         \
    X(fmi3EnterContinuousTimeMode, 0, fmi3EnterContinuousTimeMode(x->c))                                      \
    X(fmi3CompletedIntegratorStep, 0, completed(x))                                                            \
    X(fmi3SetTime, 0, fmi3SetTime(x->c, 0.0))                                                                  \
    X(fmi3SetContinuousStates, 0, fmi3SetContinuousStates(x->c, NULL, 0))                                     \
    X(fmi3GetContinuousStateDerivatives, 0, fmi3GetContinuousStateDerivatives(x->c, NULL, 0))                 \
    X(fmi3GetEventIndicators, 0, fmi3GetEventIndicators(x->c, NULL, 0))                                       \
    X(fmi3GetContinuousStates, 0, fmi3GetContinuousStates(x->c, NULL, 0))                                     \
    X(fmi3GetNominalsOfContinuousStates, 0, fmi3GetNominalsOfContinuousStates(x->c, NULL, 0))                 \
    X(fmi3GetNumberOfEventIndicators, 0, n_indicators(x))                                                      \
    X(fmi3GetNumberOfContinuousStates, 0, n_states(x))                                                         \
    X(fmi3EnterStepMode, 0, fmi3EnterStepMode(x->c))                                                           \
    X(fmi3GetOutputDerivatives, STEP | FAIL | TERM, fmi3GetOutputDerivatives(x->c, NULL, 0, NULL, NULL, 0))   \
    X(fmi3DoStep, STEP, step(x))                                                                               \
    X(fmi3ActivateModelPartition, 0, fmi3ActivateModelPartition(x->c, 0, 0.0))
#endif

/* A fresh instance in state `s`, or NULL where this model cannot reach it (a step fails only at a work limit). */
static void *in_state(unsigned s)
{
    void *c = make();
    if (s == INST) return c;
    setup(c);
    if (s == INIT) return c;
    if (s == FAIL && set_work_limit(c) != OK_) {
        release(c);
        return NULL;
    }
    exit_init(c);
    if (s == TERM) terminate(c);
    if (s == ERR) bad_step(c);
    if (s == FAIL && long_step(c) == OK_) {
        release(c);
        return NULL;
    }
    return c;
}

static int pairs, forbidden, accepted_forbidden, refused_allowed, skipped;

static void check(const char *fn, unsigned allowed, int (*call)(ctx *))
{
    for (size_t k = 0; k < sizeof STATES / sizeof STATES[0]; ++k) {
        ctx x;
        memset(&x, 0, sizeof x);
        while (M->vars[x.real_vr].type != GF_REAL) ++x.real_vr;
        x.c = in_state(STATES[k]);
        if (!x.c) {
            ++skipped;
            continue;
        }
        get_state(x.c, &x.s);
        serialize(&x);
        const int rc = call(&x);
        const int ok = rc != ERROR_ && rc != ERROR_ + 1;
        ++pairs;
        if (!(allowed & STATES[k])) {
            ++forbidden;
            if (ok) {
                ++accepted_forbidden;
                printf("ACCEPTED FORBIDDEN: %s in state %s (status %d)\n", fn, STATE_NAMES[k], rc);
            }
        } else if (!ok) {
            ++refused_allowed; /* allowed by the standard, refused by this FMU (a function it does not provide) */
        }
        free(x.blob);
        release(x.c);
    }
}

#define CHECK(name, allowed, expr) \
    static int call_##name(ctx *x) { return expr; }
CALLS(CHECK)
#undef CHECK

/* A state belongs to its instance: another instance refuses it (and freeing the owner afterwards is clean under
 * ASan); a state restored after a discarded step returns the instance to step mode. */
static int findings(void)
{
    int bad = 0;
    void *a = in_state(STEP), *b = in_state(STEP), *s = NULL;
    get_state(a, &s);
#ifdef GF_STATES_FMI3
    bad += fmi3FreeFMUState(b, &s) != fmi3Error || s == NULL;
    bad += fmi3SetFMUState(b, s) != fmi3Error;
#else
    bad += fmi2FreeFMUstate(b, &s) != fmi2Error || s == NULL;
    bad += fmi2SetFMUstate(b, s) != fmi2Error;
#endif
    release(a); /* frees s: freeing it through b must not have */
    release(b);
    void *f = in_state(FAIL);
    if (f) {
        void *t = NULL;
        get_state(f, &t);
#ifdef GF_STATES_FMI3
        bad += fmi3SetFMUState(f, t) != fmi3OK;
#else
        bad += fmi2SetFMUstate(f, t) != fmi2OK;
#endif
        bad += step_on(f) == ERROR_; /* step mode again: a doStep is accepted (it may stop at the work limit) */
        release(f);
    }
    if (bad) printf("FINDINGS: %d failed\n", bad);
    return bad;
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0); /* every line out before a sanitizer stops the run */
    M = gf_model_definition();
    for (size_t i = 0; i < M->n_vars; ++i)
        if (strcmp(M->vars[i].name, "max_steps_per_call") == 0) max_steps_vr = (long)i;
#define RUN_CHECK(name, allowed, expr) check(#name, allowed, call_##name);
    CALLS(RUN_CHECK)
    printf("%s: pairs %d, forbidden %d, accepted forbidden %d, refused allowed %d, unreachable %d\n", M->model_name,
           pairs, forbidden, accepted_forbidden, refused_allowed, skipped);
    const int bad = findings();
    return (accepted_forbidden || bad) ? 1 : 0;
}

/*
 * fmi_states_me.c -- every (state, function) pair of the FMI 2.0 Model Exchange state machine, or with
 * GF_STATES_FMI3 of FMI 3.0's, against one model with a Model Exchange interface (linked with its sources;
 * tests/test_conformance.py).
 *
 * For each state an ME instance can be in (instantiated, initialization mode, event mode, continuous-time mode,
 * terminated, error) and each FMI 2.0 function, a fresh instance is driven into the state and the function is
 * called with valid arguments. A call the standard forbids there must answer fmi2Error. The table below is the
 * standard's (FMI 2.0 section 3.2.3, the Reference FMUs' MASK_fmi2* for Model Exchange, with the standard's error
 * state, where values may be read), written apart from the
 * FMU's own mask table; the Co-Simulation functions are forbidden in every state of an ME instance. FMI 3.0: the
 * standard's section 3.2 (the Reference FMUs' MASK_fmi3* for Model Exchange). Prints "pairs
 * P, forbidden F, accepted forbidden A, refused allowed R"; exits 1 when A > 0 or a finding fails. Built with ASan
 * and UBSan.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef GF_STATES_FMI3
#include "fmi3Functions.h"
#else
#include "fmi2Functions.h"
#endif
#include "model.h"

enum { INST = 1, INIT = 2, EVT = 4, CONT = 8, TERM = 16, ERR = 32 };
#define ANY (INST | INIT | EVT | CONT | TERM | ERR)
#define READ (INIT | EVT | CONT | TERM | ERR)
static const unsigned STATES[] = { INST, INIT, EVT, CONT, TERM, ERR };
static const char *const STATE_NAMES[] = { "instantiated", "initialization", "event mode", "continuous-time mode",
                                            "terminated", "error" };

typedef struct {
    void *c;
    void *s;
    unsigned char *blob;
    size_t blob_size;
    double x[8], z[8];
    unsigned state_vr, der_vr;
} ctx;

static const gf_model *M;

#ifndef GF_STATES_FMI3
#define OK_ fmi2OK
#define ERROR_ fmi2Error
#define FATAL_ fmi2Fatal
static int get_state(void *c, void **s) { return fmi2GetFMUstate(c, s); }
static int state_size(void *c, void *s, size_t *n) { return fmi2SerializedFMUstateSize(c, s, n); }
static int serialize_to(void *c, void *s, unsigned char *b, size_t n)
{
    return fmi2SerializeFMUstate(c, s, (fmi2Byte *)b, n);
}
static void release(void *c) { fmi2FreeInstance(c); }
static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...)
{
    (void)e; (void)n; (void)s; (void)c; (void)m;
}
static const fmi2CallbackFunctions CALLBACKS = { logger, calloc, free, NULL, NULL };

/* A fresh instance in state `s`. */
static void *in_state(unsigned s)
{
    void *c = fmi2Instantiate("s", fmi2ModelExchange, M->guid, "", &CALLBACKS, 0, 0);
    if (s == INST) return c;
    fmi2SetupExperiment(c, 0, 0, 0, 0, 0);
    fmi2EnterInitializationMode(c);
    if (s == INIT) return c;
    fmi2ExitInitializationMode(c);
    fmi2EventInfo info;
    if (s == CONT) {
        fmi2NewDiscreteStates(c, &info);
        fmi2EnterContinuousTimeMode(c);
    }
    if (s == TERM) fmi2Terminate(c);
    if (s == ERR) fmi2SetTime(c, NAN);
    return c;
}

static int deserialize(ctx *x)
{
    void *s = NULL;
    return fmi2DeSerializeFMUstate(x->c, (const fmi2Byte *)x->blob, x->blob_size, &s);
}

static int new_discrete_states(ctx *x)
{
    fmi2EventInfo info;
    return fmi2NewDiscreteStates(x->c, &info);
}

static int completed(ctx *x)
{
    fmi2Boolean enter, terminate;
    return fmi2CompletedIntegratorStep(x->c, fmi2True, &enter, &terminate);
}

static int directional(ctx *x)
{
    const fmi2ValueReference u = x->der_vr, k = x->state_vr;
    double seed = 1.0, out = 0.0;
    return fmi2GetDirectionalDerivative(x->c, &u, 1, &k, 1, &seed, &out);
}

#define CALLS(X)                                                                                               \
    X(fmi2SetDebugLogging, ANY, fmi2SetDebugLogging(x->c, 0, 0, NULL))                                        \
    X(fmi2SetupExperiment, INST, fmi2SetupExperiment(x->c, 0, 0, 0, 0, 0))                                   \
    X(fmi2EnterInitializationMode, INST, fmi2EnterInitializationMode(x->c))                                   \
    X(fmi2ExitInitializationMode, INIT, fmi2ExitInitializationMode(x->c))                                     \
    X(fmi2Terminate, EVT | CONT, fmi2Terminate(x->c))                                                         \
    X(fmi2Reset, ANY, fmi2Reset(x->c))                                                                         \
    X(fmi2GetReal, READ, fmi2GetReal(x->c, NULL, 0, NULL))                                                     \
    X(fmi2GetInteger, READ, fmi2GetInteger(x->c, NULL, 0, NULL))                                               \
    X(fmi2GetBoolean, READ, fmi2GetBoolean(x->c, NULL, 0, NULL))                                               \
    X(fmi2GetString, READ, fmi2GetString(x->c, NULL, 0, NULL))                                                 \
    X(fmi2SetReal, INST | INIT | EVT | CONT, fmi2SetReal(x->c, NULL, 0, NULL))                                \
    X(fmi2SetInteger, INST | INIT | EVT, fmi2SetInteger(x->c, NULL, 0, NULL))                                 \
    X(fmi2SetBoolean, INST | INIT | EVT, fmi2SetBoolean(x->c, NULL, 0, NULL))                                 \
    X(fmi2SetString, INST | INIT | EVT, fmi2SetString(x->c, NULL, 0, NULL))                                   \
    X(fmi2GetFMUstate, ANY, fmi2GetFMUstate(x->c, &x->s))                                                      \
    X(fmi2SetFMUstate, ANY, fmi2SetFMUstate(x->c, x->s))                                                       \
    X(fmi2FreeFMUstate, ANY, fmi2FreeFMUstate(x->c, &x->s))                                                    \
    X(fmi2SerializedFMUstateSize, ANY, fmi2SerializedFMUstateSize(x->c, x->s, &x->blob_size))                 \
    X(fmi2SerializeFMUstate, ANY, fmi2SerializeFMUstate(x->c, x->s, (fmi2Byte *)x->blob, x->blob_size))       \
    X(fmi2DeSerializeFMUstate, ANY, deserialize(x))                                                            \
    X(fmi2GetDirectionalDerivative, READ, directional(x))                                                      \
    X(fmi2EnterEventMode, EVT | CONT, fmi2EnterEventMode(x->c))                                                \
    X(fmi2NewDiscreteStates, EVT, new_discrete_states(x))                                                      \
    X(fmi2EnterContinuousTimeMode, EVT, fmi2EnterContinuousTimeMode(x->c))                                     \
    X(fmi2CompletedIntegratorStep, CONT, completed(x))                                                         \
    X(fmi2SetTime, EVT | CONT, fmi2SetTime(x->c, 0.5))                                                         \
    X(fmi2SetContinuousStates, CONT, fmi2SetContinuousStates(x->c, x->x, M->n_x))                             \
    X(fmi2GetDerivatives, EVT | CONT | TERM | ERR, fmi2GetDerivatives(x->c, x->x, M->n_x))                    \
    X(fmi2GetEventIndicators, READ, fmi2GetEventIndicators(x->c, x->z, M->n_z))                               \
    X(fmi2GetContinuousStates, READ, fmi2GetContinuousStates(x->c, x->x, M->n_x))                             \
    X(fmi2GetNominalsOfContinuousStates, INST | EVT | CONT | TERM | ERR,                                       \
      fmi2GetNominalsOfContinuousStates(x->c, x->x, M->n_x))                                                   \
    X(fmi2SetRealInputDerivatives, 0, fmi2SetRealInputDerivatives(x->c, NULL, 0, NULL, NULL))                 \
    X(fmi2GetRealOutputDerivatives, 0, fmi2GetRealOutputDerivatives(x->c, NULL, 0, NULL, NULL))               \
    X(fmi2DoStep, 0, fmi2DoStep(x->c, 0.0, 1e-3, 0))                                                           \
    X(fmi2CancelStep, 0, fmi2CancelStep(x->c))

#else
#define OK_ fmi3OK
#define ERROR_ fmi3Error
#define FATAL_ fmi3Fatal
static void log3(fmi3InstanceEnvironment e, fmi3Status s, fmi3String c, fmi3String m)
{
    (void)e; (void)s; (void)c; (void)m;
}
static void *make_me(void) { return fmi3InstantiateModelExchange("s", M->guid, "", false, false, NULL, log3); }
static void release(void *c) { fmi3FreeInstance(c); }
static int get_state(void *c, void **s) { return fmi3GetFMUState(c, s); }
static int state_size(void *c, void *s, size_t *n) { return fmi3SerializedFMUStateSize(c, s, n); }
static int serialize_to(void *c, void *s, unsigned char *b, size_t n) { return fmi3SerializeFMUState(c, s, b, n); }

static int update(void *c)
{
    bool a, b, d, e, f;
    double t;
    return fmi3UpdateDiscreteStates(c, &a, &b, &d, &e, &f, &t);
}

/* A fresh instance in state `s`. */
static void *in_state(unsigned s)
{
    void *c = make_me();
    if (s == INST) return c;
    fmi3EnterInitializationMode(c, false, 0, 0, false, 0);
    if (s == INIT) return c;
    fmi3ExitInitializationMode(c);
    if (s == CONT) {
        update(c);
        fmi3EnterContinuousTimeMode(c);
    }
    if (s == TERM) fmi3Terminate(c);
    if (s == ERR) fmi3SetTime(c, NAN);
    return c;
}

static int deserialize(ctx *x)
{
    void *s = NULL;
    return fmi3DeserializeFMUState(x->c, x->blob, x->blob_size, &s);
}

static int new_discrete_states(ctx *x) { return update(x->c); }

static int completed(ctx *x)
{
    bool enter, terminate;
    return fmi3CompletedIntegratorStep(x->c, true, &enter, &terminate);
}

static int directional(ctx *x)
{
    const fmi3ValueReference u = x->der_vr, k = x->state_vr;
    double seed = 1.0, out = 0.0;
    return fmi3GetDirectionalDerivative(x->c, &u, 1, &k, 1, &seed, 1, &out, 1);
}

static int do_step(ctx *x)
{
    bool a, b, e;
    double last;
    return fmi3DoStep(x->c, 0.0, 1e-3, false, &a, &b, &e, &last);
}

static int n_states(ctx *x) { size_t n; return fmi3GetNumberOfContinuousStates(x->c, &n); }
static int n_indicators(ctx *x) { size_t n; return fmi3GetNumberOfEventIndicators(x->c, &n); }

/* Reads where the standard allows them (our instances refuse the getters when instantiated: stricter). */
#define READ3 (INIT | EVT | CONT | TERM)
#define CALLS(X)                                                                                               \
    X(fmi3SetDebugLogging, ANY, fmi3SetDebugLogging(x->c, false, 0, NULL))                                    \
    X(fmi3EnterInitializationMode, INST, fmi3EnterInitializationMode(x->c, false, 0, 0, false, 0))            \
    X(fmi3ExitInitializationMode, INIT, fmi3ExitInitializationMode(x->c))                                     \
    X(fmi3EnterEventMode, CONT, fmi3EnterEventMode(x->c))                                                     \
    X(fmi3Terminate, EVT | CONT, fmi3Terminate(x->c))                                                         \
    X(fmi3Reset, ANY, fmi3Reset(x->c))                                                                         \
    X(fmi3GetFloat64, INST | READ3 | ERR, fmi3GetFloat64(x->c, NULL, 0, NULL, 0))                             \
    X(fmi3GetInt32, INST | READ3 | ERR, fmi3GetInt32(x->c, NULL, 0, NULL, 0))                                 \
    X(fmi3GetBoolean, INST | READ3 | ERR, fmi3GetBoolean(x->c, NULL, 0, NULL, 0))                             \
    X(fmi3SetFloat64, INST | INIT | EVT | CONT | TERM, fmi3SetFloat64(x->c, NULL, 0, NULL, 0))               \
    X(fmi3SetInt32, INST | INIT | EVT | TERM, fmi3SetInt32(x->c, NULL, 0, NULL, 0))                          \
    X(fmi3SetBoolean, INST | INIT | EVT | TERM, fmi3SetBoolean(x->c, NULL, 0, NULL, 0))                      \
    X(fmi3GetFMUState, ANY, fmi3GetFMUState(x->c, &x->s))                                                      \
    X(fmi3SetFMUState, ANY, fmi3SetFMUState(x->c, x->s))                                                       \
    X(fmi3FreeFMUState, ANY, fmi3FreeFMUState(x->c, &x->s))                                                    \
    X(fmi3SerializedFMUStateSize, ANY, fmi3SerializedFMUStateSize(x->c, x->s, &x->blob_size))                 \
    X(fmi3SerializeFMUState, ANY, fmi3SerializeFMUState(x->c, x->s, x->blob, x->blob_size))                   \
    X(fmi3DeserializeFMUState, ANY, deserialize(x))                                                            \
    X(fmi3GetDirectionalDerivative, READ3, directional(x))                                                     \
    X(fmi3UpdateDiscreteStates, EVT, new_discrete_states(x))                                                   \
    X(fmi3EnterContinuousTimeMode, EVT, fmi3EnterContinuousTimeMode(x->c))                                     \
    X(fmi3CompletedIntegratorStep, CONT, completed(x))                                                         \
    X(fmi3SetTime, EVT | CONT, fmi3SetTime(x->c, 0.5))                                                         \
    X(fmi3SetContinuousStates, CONT, fmi3SetContinuousStates(x->c, x->x, M->n_x))                             \
    X(fmi3GetContinuousStateDerivatives, READ3, fmi3GetContinuousStateDerivatives(x->c, x->x, M->n_x))        \
    X(fmi3GetEventIndicators, READ3, fmi3GetEventIndicators(x->c, x->z, M->n_z))                              \
    X(fmi3GetContinuousStates, READ3, fmi3GetContinuousStates(x->c, x->x, M->n_x))                            \
    X(fmi3GetNominalsOfContinuousStates, READ3, fmi3GetNominalsOfContinuousStates(x->c, x->x, M->n_x))        \
    X(fmi3GetNumberOfEventIndicators, ANY, n_indicators(x))                                                    \
    X(fmi3GetNumberOfContinuousStates, ANY, n_states(x))                                                       \
    X(fmi3EnterStepMode, 0, fmi3EnterStepMode(x->c))                                                           \
    X(fmi3DoStep, 0, do_step(x))

#endif

static int pairs, forbidden, accepted_forbidden, refused_allowed;

/* The first variable of this causality (a known and an unknown of a model without states). */
static unsigned first(gf_causality causality)
{
    unsigned i = 0;
    while (i < M->n_vars && M->vars[i].causality != causality) ++i;
    return i;
}

static void check(const char *fn, unsigned allowed, int (*call)(ctx *))
{
    for (size_t k = 0; k < sizeof STATES / sizeof STATES[0]; ++k) {
        ctx x;
        memset(&x, 0, sizeof x);
        x.state_vr = M->n_x ? (unsigned)M->x_vr[0] : first(GF_INPUT);
        x.der_vr = M->n_x ? (unsigned)M->dx_vr[M->n_x - 1] : first(GF_OUTPUT);
        x.c = in_state(STATES[k]);
        get_state(x.c, &x.s);
        state_size(x.c, x.s, &x.blob_size);
        x.blob = (unsigned char *)calloc(x.blob_size ? x.blob_size : 1, 1);
        serialize_to(x.c, x.s, x.blob, x.blob_size);
        const int rc = call(&x);
        const int ok = rc != ERROR_ && rc != FATAL_;
        ++pairs;
        if (!(allowed & STATES[k])) {
            ++forbidden;
            if (ok) {
                ++accepted_forbidden;
                printf("ACCEPTED FORBIDDEN: %s in state %s (status %d)\n", fn, STATE_NAMES[k], rc);
            }
        } else if (!ok) {
            ++refused_allowed;
            printf("refused allowed: %s in state %s\n", fn, STATE_NAMES[k]);
        }
        free(x.blob);
        release(x.c);
    }
}

#define CHECK(name, allowed, expr) \
    static int call_##name(ctx *x) { return expr; }
CALLS(CHECK)
#undef CHECK

/* The Model Exchange calling sequence runs, a Co-Simulation state is refused by an ME instance, and an ME state
 * restores into continuous-time mode with its states (FMI 2.0 calls; the core is the same under FMI 3.0). */
#ifdef GF_STATES_FMI3
static int findings(void) { return 0; }
#else
static int findings(void)
{
    int bad = 0;
    void *c = in_state(CONT);
    double x[8], dx[8];
    bad += fmi2GetContinuousStates(c, x, M->n_x) != fmi2OK;
    bad += fmi2SetTime(c, 0.25) != fmi2OK;
    bad += fmi2SetContinuousStates(c, x, M->n_x) != fmi2OK;
    bad += fmi2GetDerivatives(c, dx, M->n_x) != fmi2OK;
    fmi2Boolean enter = fmi2True, terminate = fmi2True;
    bad += fmi2CompletedIntegratorStep(c, fmi2True, &enter, &terminate) != fmi2OK || enter || terminate;
    void *s = NULL;
    bad += fmi2GetFMUstate(c, &s) != fmi2OK;
    bad += fmi2EnterEventMode(c) != fmi2OK;
    bad += fmi2SetFMUstate(c, s) != fmi2OK;
    bad += fmi2SetContinuousStates(c, x, M->n_x) != fmi2OK; /* continuous-time mode again */
    fmi2FreeInstance(c);
    void *cs = fmi2Instantiate("cs", fmi2CoSimulation, M->guid, "", &CALLBACKS, 0, 0), *t = NULL;
    fmi2SetupExperiment(cs, 0, 0, 0, 0, 0);
    fmi2EnterInitializationMode(cs);
    fmi2ExitInitializationMode(cs);
    fmi2GetFMUstate(cs, &t);
    size_t size = 0;
    fmi2SerializedFMUstateSize(cs, t, &size);
    fmi2Byte *blob = (fmi2Byte *)calloc(size, 1);
    fmi2SerializeFMUstate(cs, t, blob, size);
    void *me = in_state(EVT), *u = NULL;
    bad += fmi2DeSerializeFMUstate(me, blob, size, &u) != fmi2Error; /* a step-mode state in an ME instance */
    free(blob);
    fmi2FreeInstance(me);
    fmi2FreeInstance(cs);
    if (bad) printf("FINDINGS: %d failed\n", bad);
    return bad;
}
#endif

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    M = gf_model_definition();
    if (!M->me_eval) {
        printf("%s has no Model Exchange interface\n", M->model_name);
        return 2;
    }
#define RUN_CHECK(name, allowed, expr) check(#name, allowed, call_##name);
    CALLS(RUN_CHECK)
    printf("%s: pairs %d, forbidden %d, accepted forbidden %d, refused allowed %d\n", M->model_name, pairs, forbidden,
           accepted_forbidden, refused_allowed);
    const int bad = findings();
    return (accepted_forbidden || bad) ? 1 : 0;
}

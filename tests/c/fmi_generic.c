/*
 * fmi_generic.c -- a model-independent FMI robustness run for any gearfmu model
 * (linked with one model's sources). It reads the model's own variable table:
 * every parameter and input gets NaN and +-Inf (must be rejected), the model
 * runs a few steps, bad doStep arguments are rejected, and serialized states
 * are truncated and corrupted byte by byte (must be rejected). Built with
 * AddressSanitizer and UBSan by tests/test_c_sanitizers.py.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "instance.h"
#include "model.h"

static int passed, failed;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

static fmi2CallbackFunctions callbacks = { logger, calloc, free, NULL, NULL };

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

/* Every Real parameter and input refuses NaN and the infinities. */
static void non_finite_refused(fmi2Component c, const gf_model *m)
{
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    for (size_t i = 0; i < m->n_vars; ++i) {
        const gf_variable *v = &m->vars[i];
        if (v->type != GF_REAL || (v->causality != GF_PARAMETER && v->causality != GF_INPUT)) continue;
        fmi2ValueReference vr = (fmi2ValueReference)i;
        for (int k = 0; k < 3; ++k) REFUSED(c, fmi2SetReal(c, &vr, 1, &bad[k]), v->name);
    }
}

/* Initialization, 20 steps, and the communication points and step sizes a doStep refuses. Returns the time. */
static double init_and_step(fmi2Component c, double h)
{
    REFUSED(c, fmi2DoStep(c, 0.0, 1e-3, fmi2False), "doStep before init");
    EXPECT(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setup");
    EXPECT(fmi2EnterInitializationMode(c) == fmi2OK, "enter");
    EXPECT(fmi2ExitInitializationMode(c) == fmi2OK, "exit");
    double t = 0.0;
    for (int k = 0; k < 20; ++k, t += h) EXPECT(fmi2DoStep(c, t, h, fmi2False) == fmi2OK, "doStep");
    REFUSED(c, fmi2DoStep(c, t + 1.0, h, fmi2False), "wrong communication point");
    REFUSED(c, fmi2DoStep(c, t, -h, fmi2False), "negative step");
    REFUSED(c, fmi2DoStep(c, t, NAN, fmi2False), "NaN step");
    return t;
}

/* The first fixed Real parameter refuses a new value after initialization. */
static void fixed_after_init(fmi2Component c, const gf_model *m)
{
    for (size_t i = 0; i < m->n_vars; ++i) {
        const gf_variable *v = &m->vars[i];
        if (v->causality != GF_PARAMETER || v->type != GF_REAL) continue;
        fmi2ValueReference vr = (fmi2ValueReference)i;
        double one = 1.0;
        REFUSED(c, fmi2SetReal(c, &vr, 1, &one), "fixed parameter after init");
        break;
    }
}

/* Input derivatives: order 1 of a Real input where the model interpolates, never order 2 or a non-finite
 * value or a non-input (the layer's checks). */
static void input_derivatives(fmi2Component c, const gf_model *m)
{
    for (size_t i = 0; i < m->n_vars; ++i) {
        const gf_variable *v = &m->vars[i];
        fmi2ValueReference vr = (fmi2ValueReference)i;
        const fmi2Integer one = 1, two = 2;
        const double dv = 0.5, nan = NAN;
        const int interpolated = m->set_input_derivative && v->causality == GF_INPUT && v->type == GF_REAL;
        if (interpolated) EXPECT(fmi2SetRealInputDerivatives(c, &vr, 1, &one, &dv) == fmi2OK, v->name);
        else REFUSED(c, fmi2SetRealInputDerivatives(c, &vr, 1, &one, &dv), v->name);
        REFUSED(c, fmi2SetRealInputDerivatives(c, &vr, 1, &two, &dv), "order 2");
        REFUSED(c, fmi2SetRealInputDerivatives(c, &vr, 1, &one, &nan), "NaN derivative");
    }
}

/* Every variable reads. */
static void get_all(fmi2Component c, const gf_model *m)
{
    double *out = calloc(m->n_vars, sizeof(double));
    for (size_t i = 0; i < m->n_vars; ++i) {
        fmi2ValueReference vr = (fmi2ValueReference)i;
        if (m->vars[i].type == GF_REAL) EXPECT(fmi2GetReal(c, &vr, 1, out + i) == fmi2OK, "get");
        else { fmi2Integer iv; EXPECT(fmi2GetInteger(c, &vr, 1, &iv) == fmi2OK, "get integer"); }
    }
    free(out);
}

/* How many truncated or one-byte-corrupted copies of blob (n bytes) deserialize (none may). */
static int corrupted_accepted(fmi2Component c, const unsigned char *blob, size_t n)
{
    unsigned char *mut = malloc(n);
    int accepted = 0;
    for (size_t len = 0; len < n; ++len) {
        fmi2FMUstate d = NULL;
        if (fmi2DeSerializeFMUstate(c, (const fmi2Byte *)blob, len, &d) != fmi2Error || d) ++accepted;
    }
    for (size_t at = 0; at < n; ++at) {
        memcpy(mut, blob, n);
        mut[at] ^= 0xA5;
        fmi2FMUstate d = NULL;
        if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)mut, n, &d) != fmi2Error || d) ++accepted;
    }
    free(mut);
    return accepted;
}

/* The state serializes, every damaged copy is refused, the whole copy restores and the run continues. */
static void state_round_trip(fmi2Component c, double t, double h)
{
    fmi2FMUstate s = NULL;
    size_t n = 0;
    EXPECT(fmi2GetFMUstate(c, &s) == fmi2OK, "get state");
    EXPECT(fmi2SerializedFMUstateSize(c, s, &n) == fmi2OK, "size");
    unsigned char *blob = malloc(n);
    EXPECT(fmi2SerializeFMUstate(c, s, (fmi2Byte *)blob, n) == fmi2OK, "serialize");
    EXPECT(corrupted_accepted(c, blob, n) == 0, "every truncated or corrupted state rejected");
    fmi2FMUstate d = NULL;
    EXPECT(fmi2DeSerializeFMUstate(c, (fmi2Byte *)blob, n, &d) == fmi2OK, "deserialize");
    EXPECT(fmi2SetFMUstate(c, d) == fmi2OK, "set state");
    EXPECT(fmi2DoStep(c, t, h, fmi2False) == fmi2OK, "continue");
    fmi2FreeFMUstate(c, &s);
    fmi2FreeFMUstate(c, &d);
    free(blob);
}

int main(void)
{
    const gf_model *m = gf_model_definition();
    fmi2Component c = fmi2Instantiate("g", fmi2CoSimulation, m->guid, "", &callbacks, fmi2False, fmi2False);
    EXPECT(c != NULL, "instantiate");
    const double h = 1e-3;
    non_finite_refused(c, m);
    double t = init_and_step(c, h);
    fixed_after_init(c, m);
    input_derivatives(c, m);
    EXPECT(fmi2DoStep(c, t, h, fmi2False) == fmi2OK, "doStep after input derivatives");
    t += h;
    get_all(c, m);
    state_round_trip(c, t, h);
    EXPECT(fmi2Terminate(c) == fmi2OK, "terminate");
    fmi2FreeInstance(c);
    printf("%s: %d passed, %d failed\n", m->model_identifier, passed, failed);
    return failed ? 1 : 0;
}

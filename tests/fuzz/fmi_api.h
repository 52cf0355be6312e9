/*
 * fmi_api.h -- the FMI calls of the fuzz harness (fmi_fuzz.c), for the FMI 2.0 layer or, with
 * GF_FUZZ_FMI3, for the FMI 3.0 layer (fmi3_layer.c; both layers over the one instance core). The harness's
 * programs and oracles are the same for both; only these few lines differ. Statuses are FMI's numbers
 * (OK 0, Warning 1, Discard 2, Error 3), which the two versions share.
 */
#ifndef GEARFMU_FUZZ_API_H
#define GEARFMU_FUZZ_API_H

#include <stddef.h>
#include <stdlib.h>

#include "model.h"

enum { API_OK = 0, API_WARNING = 1, API_DISCARD = 2, API_ERROR = 3 };

/* Every message any call logs goes here (the harness checks it). */
static void note_message(const char *message);

#ifndef GF_FUZZ_FMI3

#include "fmi2Functions.h"

typedef fmi2Component api_instance;

static void api_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                       fmi2String message, ...)
{
    (void)env; (void)name; (void)status; (void)category;
    note_message(message);
}

static fmi2CallbackFunctions api_callbacks = { api_logger, calloc, free, NULL, NULL };

/* With GF_FUZZ_ME the instance is a Model Exchange one (models with a Model Exchange interface). */
static api_instance api_instantiate(const char *guid)
{
#ifdef GF_FUZZ_ME
    const fmi2Type type = fmi2ModelExchange;
#else
    const fmi2Type type = fmi2CoSimulation;
#endif
    return fmi2Instantiate("fuzz", type, guid, "", &api_callbacks, fmi2False, fmi2False);
}

/* ---- Model Exchange (GF_FUZZ_ME) ---- */
#ifdef GF_FUZZ_ME
static int api_me_set_time(api_instance c, double t) { return fmi2SetTime(c, t); }
static int api_me_set_states(api_instance c, const double *x, size_t n) { return fmi2SetContinuousStates(c, x, n); }
static int api_me_get_states(api_instance c, double *x, size_t n) { return fmi2GetContinuousStates(c, x, n); }
static int api_me_derivatives(api_instance c, double *dx, size_t n) { return fmi2GetDerivatives(c, dx, n); }
static int api_me_indicators(api_instance c, double *z, size_t n) { return fmi2GetEventIndicators(c, z, n); }
static int api_me_nominals(api_instance c, double *x, size_t n) { return fmi2GetNominalsOfContinuousStates(c, x, n); }
static int api_me_enter_event(api_instance c) { return fmi2EnterEventMode(c); }
static int api_me_enter_continuous(api_instance c) { return fmi2EnterContinuousTimeMode(c); }
static int api_me_update(api_instance c)
{
    fmi2EventInfo info;
    return fmi2NewDiscreteStates(c, &info);
}
static int api_me_completed(api_instance c)
{
    fmi2Boolean enter, terminate;
    return fmi2CompletedIntegratorStep(c, fmi2True, &enter, &terminate);
}
static int api_me_directional(api_instance c, const unsigned *u, size_t nu, const unsigned *k, size_t nk,
                              const double *seed, double *out)
{
    return fmi2GetDirectionalDerivative(c, u, nu, k, nk, seed, out);
}
#endif /* GF_FUZZ_ME */
static void api_free(api_instance c) { fmi2FreeInstance(c); }
static int api_set_real(api_instance c, const unsigned *vr, size_t n, const double *v) { return fmi2SetReal(c, vr, n, v); }
static int api_set_integer(api_instance c, const unsigned *vr, size_t n, const int *v) { return fmi2SetInteger(c, vr, n, v); }
static int api_set_boolean(api_instance c, const unsigned *vr, size_t n, const int *v) { return fmi2SetBoolean(c, vr, n, v); }
static int api_get_real(api_instance c, const unsigned *vr, size_t n, double *v) { return fmi2GetReal(c, vr, n, v); }
static int api_get_integer(api_instance c, const unsigned *vr, size_t n, int *v) { return fmi2GetInteger(c, vr, n, v); }
static int api_get_boolean(api_instance c, const unsigned *vr, size_t n, int *v) { return fmi2GetBoolean(c, vr, n, v); }
static int api_setup(api_instance c, int has_tol, double tol, double start, int has_stop, double stop)
{
    return fmi2SetupExperiment(c, has_tol, tol, start, has_stop, stop);
}
static int api_enter(api_instance c) { return fmi2EnterInitializationMode(c); }
static int api_exit(api_instance c) { return fmi2ExitInitializationMode(c); }
static int api_terminate(api_instance c) { return fmi2Terminate(c); }
static int api_reset(api_instance c) { return fmi2Reset(c); }
static int api_do_step(api_instance c, double cp, double h, int noset) { return fmi2DoStep(c, cp, h, noset); }
static int api_last_time(api_instance c, double *t) { return fmi2GetRealStatus(c, fmi2LastSuccessfulTime, t); }
static int api_terminated(api_instance c, int *b) { return fmi2GetBooleanStatus(c, fmi2Terminated, b); }
static int api_input_derivative(api_instance c, unsigned vr, int order, double v)
{
    return fmi2SetRealInputDerivatives(c, &vr, 1, &order, &v);
}
static int api_get_state(api_instance c, void **s) { return fmi2GetFMUstate(c, s); }
static int api_set_state(api_instance c, void *s) { return fmi2SetFMUstate(c, s); }
static int api_free_state(api_instance c, void **s) { return fmi2FreeFMUstate(c, s); }
static int api_state_size(api_instance c, void *s, size_t *n) { return fmi2SerializedFMUstateSize(c, s, n); }
static int api_serialize(api_instance c, void *s, unsigned char *b, size_t n)
{
    return fmi2SerializeFMUstate(c, s, (fmi2Byte *)b, n);
}
static int api_deserialize(api_instance c, const unsigned char *b, size_t n, void **s)
{
    return fmi2DeSerializeFMUstate(c, (const fmi2Byte *)b, n, s);
}

#else /* GF_FUZZ_FMI3 */

#include "fmi3Functions.h"

/* FMI 3.0 takes the experiment at fmi3EnterInitializationMode: api_setup keeps it until then. */
typedef struct {
    fmi3Instance i;
    int has_tol, has_stop, terminated;
    double tol, start, stop;
} api_fmi3;
typedef api_fmi3 *api_instance;

static void api_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    (void)env; (void)status; (void)category;
    note_message(message);
}

static api_instance api_instantiate(const char *guid)
{
    api_fmi3 *a = (api_fmi3 *)calloc(1, sizeof *a);
    if (!a) return NULL;
    a->i = fmi3InstantiateCoSimulation("fuzz", guid, "", false, false, false, false, NULL, 0, NULL, api_logger, NULL);
    if (!a->i) {
        free(a);
        return NULL;
    }
    return a;
}
static void api_free(api_instance a)
{
    fmi3FreeInstance(a->i);
    free(a);
}
static int api_set_real(api_instance a, const unsigned *vr, size_t n, const double *v) { return fmi3SetFloat64(a->i, vr, n, v, n); }
static int api_set_integer(api_instance a, const unsigned *vr, size_t n, const int *v) { return fmi3SetInt32(a->i, vr, n, v, n); }
static int api_set_boolean(api_instance a, const unsigned *vr, size_t n, const int *v)
{
    bool b[1] = { n > 0 && v[0] != 0 };
    return fmi3SetBoolean(a->i, vr, n, b, n);
}
static int api_get_real(api_instance a, const unsigned *vr, size_t n, double *v) { return fmi3GetFloat64(a->i, vr, n, v, n); }
static int api_get_integer(api_instance a, const unsigned *vr, size_t n, int *v) { return fmi3GetInt32(a->i, vr, n, v, n); }
static int api_get_boolean(api_instance a, const unsigned *vr, size_t n, int *v)
{
    bool b[1] = { false };
    const int s = fmi3GetBoolean(a->i, vr, n, b, n);
    if (n > 0) v[0] = b[0];
    return s;
}
static int api_setup(api_instance a, int has_tol, double tol, double start, int has_stop, double stop)
{
    a->has_tol = has_tol; a->tol = tol; a->start = start; a->has_stop = has_stop; a->stop = stop;
    return fmi3OK;
}
static int api_enter(api_instance a)
{
    return fmi3EnterInitializationMode(a->i, a->has_tol, a->tol, a->start, a->has_stop, a->stop);
}
static int api_exit(api_instance a) { return fmi3ExitInitializationMode(a->i); }
/* FMI 3.0 has no input derivatives (the FMI 3.0 build extrapolates with the speeds only). */
static int api_input_derivative(api_instance a, unsigned vr, int order, double v)
{
    (void)a; (void)vr; (void)order; (void)v;
    return API_OK;
}
static int api_terminate(api_instance a) { return fmi3Terminate(a->i); }
static int api_reset(api_instance a)
{
    const int s = fmi3Reset(a->i);
    if (s == fmi3OK) a->has_tol = a->has_stop = a->terminated = 0, a->start = 0.0;
    return s;
}
static int api_do_step(api_instance a, double cp, double h, int noset)
{
    bool event = true, terminate = true, early = true;
    double last = -1.0;
    const int s = fmi3DoStep(a->i, cp, h, noset != 0, &event, &terminate, &early, &last);
    if (s == fmi3Discard) a->terminated = terminate;
    return s;
}
/* The time from the independent variable (value reference n_vars). */
static int api_last_time(api_instance a, double *t)
{
    const unsigned vr = (unsigned)gf_model_definition()->n_vars;
    return fmi3GetFloat64(a->i, &vr, 1, t, 1);
}
static int api_terminated(api_instance a, int *b)
{
    *b = a->terminated;
    return fmi3OK;
}
static int api_get_state(api_instance a, void **s) { return fmi3GetFMUState(a->i, s); }
static int api_set_state(api_instance a, void *s) { return fmi3SetFMUState(a->i, s); }
static int api_free_state(api_instance a, void **s) { return fmi3FreeFMUState(a->i, s); }
static int api_state_size(api_instance a, void *s, size_t *n) { return fmi3SerializedFMUStateSize(a->i, s, n); }
static int api_serialize(api_instance a, void *s, unsigned char *b, size_t n) { return fmi3SerializeFMUState(a->i, s, b, n); }
static int api_deserialize(api_instance a, const unsigned char *b, size_t n, void **s)
{
    return fmi3DeserializeFMUState(a->i, b, n, s);
}

#endif /* GF_FUZZ_FMI3 */

#endif /* GEARFMU_FUZZ_API_H */

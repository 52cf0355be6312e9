/*
 * fmi2_layer.c -- the FMI 2.0 Co-Simulation interface, shared by every
 * gearfmu model. It implements the instance lifecycle, the FMI 2.0 state
 * machine, get/set by value reference with argument checks, doStep with
 * communication-point checks, and FMU-state get/set/serialize. It knows no
 * gear: everything model-specific comes through gf_model_definition().
 *
 * Rejected calls (bad arguments, out-of-sequence calls, invalid values) return
 * fmi2Error with a logger message and change nothing: the instance keeps its
 * state and values. A doStep whose integration fails moves the instance to
 * the FMI error state; an unbounded motion returns fmi2Discard.
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "gf_engine.h" /* renames the fmi2* functions in an FMI 3.0 build */
#include "fmu_state.h"
#include "model.h"

typedef enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_STEP = 1 << 2,
    ST_TERMINATED = 1 << 3,
    ST_ERROR = 1 << 4
} fmu_state;

#define ANY_STATE (ST_INSTANTIATED | ST_INIT | ST_STEP | ST_TERMINATED | ST_ERROR)
#define PREPARED_STATES (ST_STEP | ST_TERMINATED | ST_ERROR) /* past exitInitializationMode */
#define INSTANCE_TAG 0x47464d55u  /* "GFMU" */
#define SNAPSHOT_TAG 0x47534e50u  /* "GSNP" */
#define MSG_SIZE 1024

typedef struct Snapshot Snapshot;

typedef struct {
    unsigned tag;
    const gf_model *m;
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory alloc;
    fmi2CallbackFreeMemory free_mem;
    fmi2ComponentEnvironment env;
    char *name;
    int logging;
    int state;
    gf_data data;
    double *buf;            /* val | y | d */
    double *undo;           /* buf before the current doStep or input change (rolled back on non-finite outputs) */
    double start_time, stop_time, last_time;
    int stop_defined;
    int terminated;         /* the model ended the simulation (fmi2Discard) */
    Snapshot *states;       /* FMU states of this instance not yet freed (fmi2FreeInstance frees them) */
    int tol_source;         /* where the tolerance parameter's value comes from: TOL_START, TOL_MASTER, TOL_USER */
    double master_tol;      /* the master's tolerance (fmi2SetupExperiment; FMI 3.0 passes it there too), 0 if none */
    char msg[MSG_SIZE];
} Instance;

/* Who set the tolerance parameter (the model's tolerance_vr): a value the user set with fmi2SetReal wins
 * over the master's fmi2SetupExperiment tolerance, before or after it; the master's applies where the user
 * set none. */
enum { TOL_START = 0, TOL_MASTER = 1, TOL_USER = 2 };

struct Snapshot {
    unsigned tag;
    const gf_model *m;
    double *buf;
    double time, start_time, stop_time, last_time;
    int stop_defined, state, terminated;
    Snapshot *next;         /* in the instance's list of live states */
};

/* ---- helpers ------------------------------------------------------------- */

static void free_snapshot(Instance *c, Snapshot *s);

static size_t buf_len(const gf_model *m) { return m->n_vars + m->n_y + m->n_d; }

static void *mem_alloc(Instance *c, size_t n, size_t sz)
{
    return c->alloc ? c->alloc(n, sz) : calloc(n, sz);
}

static void mem_free(Instance *c, void *p)
{
    if (!p) return;
    if (c->free_mem) c->free_mem(p);
    else free(p);
}

/* The FMI logger treats its message as a printf format: never hand it a '%'. */
static void emit(Instance *c, fmi2Status status, const char *category, const char *text)
{
    if (!c->logger) return;
    char clean[MSG_SIZE];
    size_t i = 0;
    for (; text[i] && i < MSG_SIZE - 1; ++i) clean[i] = (text[i] == '%') ? '#' : text[i];
    clean[i] = 0;
    c->logger(c->env, c->name ? c->name : "?", status, category, clean);
}

static fmi2Status log_status(Instance *c, fmi2Status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static fmi2Status log_status(Instance *c, fmi2Status status, const char *fmt, ...)
{
    char text[MSG_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    const char *cat = status == fmi2Error ? "logStatusError"
                    : status == fmi2Discard ? "logStatusDiscard"
                    : status == fmi2Warning ? "logStatusWarning" : "logCalls";
    if (status != fmi2OK || c->logging) emit(c, status, cat, text);
    return status;
}

static const char *state_name(int s)
{
    switch (s) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INIT: return "initialization mode";
    case ST_STEP: return "step mode";
    case ST_TERMINATED: return "terminated";
    case ST_ERROR: return "error";
    default: return "unknown";
    }
}

/* Validate the component pointer and the state for function `fn`. */
static Instance *checked(fmi2Component comp, const char *fn, int allowed, fmi2Status *rc)
{
    Instance *c = (Instance *)comp;
    *rc = fmi2Error;
    if (!c || c->tag != INSTANCE_TAG) return NULL;
    if (!(c->state & allowed)) {
        log_status(c, fmi2Error, "%s: not allowed in state '%s'", fn, state_name(c->state));
        return NULL;
    }
    *rc = fmi2OK;
    if (c->logging) log_status(c, fmi2OK, "%s", fn);
    return c;
}

static void reset_values(Instance *c)
{
    const gf_model *m = c->m;
    memset(c->buf, 0, buf_len(m) * sizeof(double));
    for (size_t i = 0; i < m->n_vars; ++i) c->buf[i] = m->vars[i].start;
    c->data.time = 0.0;
    c->start_time = c->last_time = 0.0;
    c->stop_time = INFINITY;
    c->stop_defined = 0;
    c->terminated = 0;
    c->tol_source = TOL_START;
    c->master_tol = 0.0;
}

/* The model's prepare callback, if it has one. */
static int model_prepare(const gf_model *m, gf_data *data, gf_msg *msg)
{
    return m->prepare ? m->prepare(data, msg) : GF_OK;
}

/* The value reference of the first output that is not finite, or -1. Finite inputs can still overflow
 * an output (a torque from a speed of 1e300): that is refused, never reported as fmi2OK. */
static long nonfinite_output(const Instance *c)
{
    for (size_t i = 0; i < c->m->n_vars; ++i) {
        const gf_variable *v = &c->m->vars[i];
        const double x = c->data.val[i];
        if (v->causality == GF_OUTPUT && !isfinite(x) && !(isnan(x) && (v->flags & GF_NAN_WHEN_OFF))) return (long)i;
    }
    return -1;
}

/* The index of the first non-finite value of the continuous and discrete state (y | d), or -1. Derived values
 * in d (prepare's) can overflow while every output stays finite (an output that is a step average), and a
 * state holding them could not be restored from its own serialization. */
static long nonfinite_state(const Instance *c)
{
    for (size_t i = 0; i < c->m->n_y + c->m->n_d; ++i)
        if (!isfinite(c->data.y[i])) return (long)i;
    return -1;
}

/* GF_OK when every output and the whole state are finite, else GF_ERROR with "output NAME would be VALUE (not
 * finite)" or "internal state value K would be VALUE (not finite)". */
static int outputs_finite(const Instance *c, gf_msg *msg)
{
    const long bad = nonfinite_output(c);
    if (bad >= 0)
        return gf_msg_set(msg, GF_ERROR, "output %s would be %g (not finite)", c->m->vars[bad].name,
                          c->data.val[bad]);
    const long k = nonfinite_state(c);
    if (k < 0) return GF_OK;
    return gf_msg_set(msg, GF_ERROR, "internal state value %ld would be %g (not finite)", k, c->data.y[k]);
}

/* Outputs before initialization is complete: derived from the start values. */
static void preview_outputs(Instance *c)
{
    char text[MSG_SIZE];
    gf_msg msg = { text, sizeof text };
    if (model_prepare(c->m, &c->data, &msg) == GF_OK && c->m->init_state) c->m->init_state(&c->data);
    c->m->outputs(&c->data);
}

static const char *type_name(gf_type t)
{
    return t == GF_REAL ? "Real" : t == GF_INTEGER ? "Integer" : "Boolean";
}

static fmi2Status check_vrs(Instance *c, const char *fn, const fmi2ValueReference vr[], size_t nvr,
                            const void *values, gf_type type)
{
    if (nvr == 0) return fmi2OK;
    if (!vr) return log_status(c, fmi2Error, "%s: vr is NULL with nvr = %zu", fn, nvr);
    if (!values) return log_status(c, fmi2Error, "%s: value array is NULL with nvr = %zu", fn, nvr);
    for (size_t i = 0; i < nvr; ++i) {
        if (vr[i] >= c->m->n_vars)
            return log_status(c, fmi2Error, "%s: value reference %u does not exist (this model has 0..%zu)",
                              fn, (unsigned)vr[i], c->m->n_vars - 1);
        const gf_variable *v = &c->m->vars[vr[i]];
        if (v->type != type)
            return log_status(c, fmi2Error, "%s: variable %s (vr %u) is of type %s, not %s",
                              fn, v->name, (unsigned)vr[i], type_name(v->type), type_name(type));
    }
    return fmi2OK;
}

/* May variable v be set in the instance's current state? */
static int settable(const Instance *c, const gf_variable *v)
{
    if (v->causality == GF_INPUT) return 1;
    if (v->causality != GF_PARAMETER) return 0;
    if (c->state & (ST_INSTANTIATED | ST_INIT)) return 1;
    return v->variability == GF_TUNABLE;
}

/* A value set or restored for variable var: an integer of its type, and in its declared range (parameters,
 * inputs). */
static int check_admissible(const gf_variable *var, double x, gf_msg *msg)
{
    if (var->type == GF_INTEGER && (x != floor(x) || x < -2147483648.0 || x > 2147483647.0))
        return gf_msg_set(msg, GF_ERROR, "Integer variable %s = %g is not an Integer", var->name, x);
    if (var->type == GF_BOOLEAN && x != 0.0 && x != 1.0)
        return gf_msg_set(msg, GF_ERROR, "Boolean variable %s = %g is not 0 or 1", var->name, x);
    if (var->causality == GF_PARAMETER || var->causality == GF_INPUT) return gf_check_range(var, x, msg);
    return GF_OK;
}

/* May variable vr be set to v in the current state, and is v admissible? */
static fmi2Status check_value(Instance *c, const char *fn, fmi2ValueReference vr, double v)
{
    const gf_variable *var = &c->m->vars[vr];
    if (!settable(c, var)) {
        const char *why = var->causality == GF_PARAMETER
            ? "it is a fixed parameter and can only be set before initialization is complete"
            : "it is not a parameter or an input";
        return log_status(c, fmi2Error, "%s: cannot set %s in %s: %s", fn, var->name, state_name(c->state), why);
    }
    if (!isfinite(v))
        return log_status(c, fmi2Error, "%s: %s = %g is invalid: values must be finite", fn, var->name, v);
    gf_msg msg = { c->msg, sizeof c->msg };
    if (check_admissible(var, v, &msg) != GF_OK) return log_status(c, fmi2Error, "%s: %s", fn, c->msg);
    return fmi2OK;
}

/* In step mode new values must also be consistent as a whole (e.g. thermal
 * interference): apply, prepare, and roll back on failure. */
static fmi2Status apply_in_step_mode(Instance *c, const char *fn, const fmi2ValueReference vr[], size_t nvr,
                                     const double *v)
{
    memcpy(c->undo, c->buf, buf_len(c->m) * sizeof(double));
    for (size_t i = 0; i < nvr; ++i) c->data.val[vr[i]] = v[i];
    gf_msg msg = { c->msg, sizeof c->msg };
    if (c->m->input_set)
        for (size_t i = 0; i < nvr; ++i)
            if (c->m->vars[vr[i]].causality == GF_INPUT) c->m->input_set(&c->data, vr[i]);
    int ok = model_prepare(c->m, &c->data, &msg) == GF_OK;
    if (ok) {
        c->m->outputs(&c->data);
        ok = outputs_finite(c, &msg) == GF_OK;
    }
    if (!ok) {
        memcpy(c->buf, c->undo, buf_len(c->m) * sizeof(double)); /* values and the model's state */
        char keep[MSG_SIZE];
        gf_msg scratch = { keep, sizeof keep };
        model_prepare(c->m, &c->data, &scratch);
        c->m->outputs(&c->data);
        return log_status(c, fmi2Error, "%s: %s; the value was not applied", fn, c->msg);
    }
    return fmi2OK;
}

static fmi2Status set_values(fmi2Component comp, const char *fn, const fmi2ValueReference vr[], size_t nvr,
                             const double *v, gf_type type)
{
    fmi2Status rc;
    Instance *c = checked(comp, fn, ST_INSTANTIATED | ST_INIT | ST_STEP, &rc);
    if (!c) return rc;
    if (check_vrs(c, fn, vr, nvr, v, type) != fmi2OK) return fmi2Error;
    for (size_t i = 0; i < nvr; ++i)
        if (check_value(c, fn, vr[i], v[i]) != fmi2OK) return fmi2Error;
    if (c->state == ST_STEP) return apply_in_step_mode(c, fn, vr, nvr, v);
    for (size_t i = 0; i < nvr; ++i) {
        c->data.val[vr[i]] = v[i];
        if (c->m->tolerance_vr >= 0 && vr[i] == (fmi2ValueReference)c->m->tolerance_vr) c->tol_source = TOL_USER;
    }
    return fmi2OK;
}

static fmi2Status get_values(fmi2Component comp, const char *fn, const fmi2ValueReference vr[], size_t nvr,
                             double *out, gf_type type)
{
    fmi2Status rc;
    Instance *c = checked(comp, fn, ST_INIT | ST_STEP | ST_TERMINATED | ST_ERROR, &rc);
    if (!c) return rc;
    if (check_vrs(c, fn, vr, nvr, out, type) != fmi2OK) return fmi2Error;
    if (c->state == ST_INIT) {
        memcpy(c->undo, c->buf, buf_len(c->m) * sizeof(double));
        preview_outputs(c);
        gf_msg msg = { c->msg, sizeof c->msg };
        if (outputs_finite(c, &msg) != GF_OK) { /* these parameters overflow an output: nothing kept */
            memcpy(c->buf, c->undo, buf_len(c->m) * sizeof(double));
            return log_status(c, fmi2Error, "%s: %s with these parameters", fn, c->msg);
        }
    }
    for (size_t i = 0; i < nvr; ++i)
        out[i] = (c->m->vars[vr[i]].causality == GF_INDEPENDENT) ? c->data.time : c->data.val[vr[i]];
    return fmi2OK;
}

/* ---- inquiry, lifecycle -------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2SetDebugLogging", ANY_STATE, &rc);
    if (!c) return rc;
    if (nCategories > 0 && !categories)
        return log_status(c, fmi2Error, "fmi2SetDebugLogging: categories is NULL with nCategories = %zu",
                          nCategories);
    c->logging = loggingOn ? 1 : 0;
    return fmi2OK;
}

/* The instance and its arrays, with the master's memory functions (copied from tmp); NULL when out of memory. */
static Instance *allocate_instance(Instance *tmp, const gf_model *m, const char *instance_name)
{
    Instance *c = (Instance *)mem_alloc(tmp, 1, sizeof(Instance));
    if (!c) {
        log_status(tmp, fmi2Error, "fmi2Instantiate: out of memory");
        return NULL;
    }
    memcpy(c, tmp, sizeof *tmp);
    c->m = m;
    c->name = (char *)mem_alloc(c, strlen(instance_name) + 1, 1);
    c->buf = (double *)mem_alloc(c, buf_len(m), sizeof(double));
    c->undo = (double *)mem_alloc(c, buf_len(m), sizeof(double));
    c->data.work = m->work_size ? mem_alloc(c, 1, m->work_size) : NULL;
    if (!c->name || !c->buf || !c->undo || (m->work_size && !c->data.work)) {
        log_status(tmp, fmi2Error, "fmi2Instantiate: out of memory");
        mem_free(c, c->data.work);
        mem_free(c, c->undo);
        mem_free(c, c->buf);
        mem_free(c, c->name);
        mem_free(c, c);
        return NULL;
    }
    strcpy(c->name, instance_name);
    c->data.val = c->buf;
    c->data.y = c->buf + m->n_vars;
    c->data.d = c->data.y + m->n_y;
    return c;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    const gf_model *m = gf_model_definition();
    Instance tmp;
    (void)fmuResourceLocation;
    (void)visible;
    memset(&tmp, 0, sizeof tmp);
    if (functions) {
        tmp.logger = functions->logger;
        tmp.alloc = functions->allocateMemory;
        tmp.free_mem = functions->freeMemory;
        tmp.env = functions->componentEnvironment;
    }
    tmp.name = (char *)(instanceName ? instanceName : "?");
    tmp.tag = INSTANCE_TAG;

    if (!instanceName || !instanceName[0]) {
        log_status(&tmp, fmi2Error, "fmi2Instantiate: instanceName is missing");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        log_status(&tmp, fmi2Error, "fmi2Instantiate: %s supports Co-Simulation only (fmuType = %d)",
                   m->model_identifier, (int)fmuType);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, m->guid) != 0) {
        log_status(&tmp, fmi2Error, "fmi2Instantiate: GUID %s does not match this binary's %s",
                   fmuGUID ? fmuGUID : "(null)", m->guid);
        return NULL;
    }
    Instance *c = allocate_instance(&tmp, m, instanceName);
    if (!c) return NULL;
    c->logging = loggingOn ? 1 : 0;
    c->state = ST_INSTANTIATED;
    reset_values(c);
    return c;
}

void fmi2FreeInstance(fmi2Component comp)
{
    Instance *c = (Instance *)comp;
    if (!c || c->tag != INSTANCE_TAG) return;
    c->tag = 0;
    while (c->states) free_snapshot(c, c->states); /* FMI 2.0: the instance frees the states it made */
    mem_free(c, c->data.work);
    mem_free(c, c->undo);
    mem_free(c, c->buf);
    mem_free(c, c->name);
    mem_free(c, c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2SetupExperiment", ST_INSTANTIATED, &rc);
    if (!c) return rc;
    if (!isfinite(startTime))
        return log_status(c, fmi2Error, "fmi2SetupExperiment: startTime = %g is not finite", startTime);
    if (stopTimeDefined && !(stopTime >= startTime))
        return log_status(c, fmi2Error, "fmi2SetupExperiment: stopTime = %g is before startTime = %g",
                          stopTime, startTime);
    if (toleranceDefined) {
        if (!(tolerance > 0.0 && tolerance < 1.0))
            return log_status(c, fmi2Error, "fmi2SetupExperiment: tolerance = %g is invalid: it must lie in (0, 1)",
                              tolerance);
        /* The master's tolerance becomes the relative tolerance of the integrator, unless the user set one. */
        if (c->m->tolerance_vr >= 0) {
            gf_msg msg = { c->msg, sizeof c->msg };
            if (gf_check_range(&c->m->vars[c->m->tolerance_vr], tolerance, &msg) != GF_OK)
                return log_status(c, fmi2Error, "fmi2SetupExperiment: tolerance: %s", c->msg);
            c->master_tol = tolerance;
            if (c->tol_source != TOL_USER) {
                c->data.val[c->m->tolerance_vr] = tolerance;
                c->tol_source = TOL_MASTER;
            }
        }
    }
    c->start_time = startTime;
    c->data.time = startTime;
    c->last_time = startTime;
    c->stop_defined = stopTimeDefined ? 1 : 0;
    c->stop_time = stopTimeDefined ? stopTime : INFINITY;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2EnterInitializationMode", ST_INSTANTIATED, &rc);
    if (!c) return rc;
    c->state = ST_INIT;
    return fmi2OK;
}

/* With logging on: which tolerance the integrator uses, and why (logCalls). */
static void log_tolerance(Instance *c)
{
    if (c->m->tolerance_vr < 0 || !c->logging) return;
    const gf_variable *v = &c->m->vars[c->m->tolerance_vr];
    const double value = c->data.val[c->m->tolerance_vr];
    if (c->tol_source == TOL_USER && c->master_tol > 0.0)
        log_status(c, fmi2OK, "%s = %g, set by the user (the master's tolerance %g is not used)", v->name, value,
                   c->master_tol);
    else if (c->tol_source == TOL_USER)
        log_status(c, fmi2OK, "%s = %g, set by the user", v->name, value);
    else if (c->tol_source == TOL_MASTER)
        log_status(c, fmi2OK, "%s = %g, the master's tolerance", v->name, value);
    else
        log_status(c, fmi2OK, "%s = %g, its start value (no tolerance set by the master or the user)", v->name,
                   value);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2ExitInitializationMode", ST_INIT, &rc);
    if (!c) return rc;
    gf_msg msg = { c->msg, sizeof c->msg };
    memcpy(c->undo, c->buf, buf_len(c->m) * sizeof(double)); /* a refused exit changes nothing */
    double *zero_from = c->data.d + c->m->n_d_kept; /* y and d zeroed, except what the master set (n_d_kept) */
    memset(c->data.y, 0, c->m->n_y * sizeof(double));
    memset(zero_from, 0, (c->m->n_d - c->m->n_d_kept) * sizeof(double));
    if (model_prepare(c->m, &c->data, &msg) != GF_OK) {
        memcpy(c->buf, c->undo, buf_len(c->m) * sizeof(double));
        return log_status(c, fmi2Error, "fmi2ExitInitializationMode: %s", c->msg);
    }
    if (c->m->init_state) c->m->init_state(&c->data);
    const double time = c->data.time;
    c->data.time = c->start_time;
    c->m->outputs(&c->data);
    if (outputs_finite(c, &msg) != GF_OK) { /* parameters that overflow an output: still in initialization */
        memcpy(c->buf, c->undo, buf_len(c->m) * sizeof(double));
        c->data.time = time;
        return log_status(c, fmi2Error, "fmi2ExitInitializationMode: %s with these parameters", c->msg);
    }
    c->last_time = c->start_time;
    c->state = ST_STEP;
    log_tolerance(c);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2Terminate", ST_STEP, &rc);
    if (!c) return rc;
    c->state = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2Reset", ANY_STATE, &rc);
    if (!c) return rc;
    reset_values(c);
    c->state = ST_INSTANTIATED;
    return fmi2OK;
}

/* ---- get / set ------------------------------------------------------------ */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    return get_values(c, "fmi2GetReal", vr, nvr, value, GF_REAL);
}

/* A double as an fmi2Integer without undefined behaviour: rounded toward zero, saturated at the type's
 * range, NaN as 0. Values are integral and in range by construction (set-time and restore-time checks);
 * this is the last line of defence. */
static fmi2Integer to_integer(double x)
{
    if (!(x == x)) return 0;
    if (x >= 2147483647.0) return (fmi2Integer)2147483647;
    if (x <= -2147483648.0) return (fmi2Integer)(-2147483647 - 1);
    return (fmi2Integer)x;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    double tmp[64];
    for (size_t done = 0; done < nvr || done == 0; done += 64) {
        const size_t n = (nvr - done < 64) ? nvr - done : 64;
        const fmi2Status rc = get_values(comp, "fmi2GetInteger", vr ? vr + done : NULL, n,
                                         value ? (void *)tmp : NULL, GF_INTEGER);
        if (rc != fmi2OK) return rc;
        for (size_t i = 0; i < n; ++i) value[done + i] = to_integer(tmp[i]);
        if (n == 0) break;
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    double tmp[64];
    for (size_t done = 0; done < nvr || done == 0; done += 64) {
        const size_t n = (nvr - done < 64) ? nvr - done : 64;
        const fmi2Status rc = get_values(comp, "fmi2GetBoolean", vr ? vr + done : NULL, n,
                                         value ? (void *)tmp : NULL, GF_BOOLEAN);
        if (rc != fmi2OK) return rc;
        for (size_t i = 0; i < n; ++i) value[done + i] = tmp[i] != 0.0 ? fmi2True : fmi2False;
        if (n == 0) break;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetString", ST_INIT | ST_STEP | ST_TERMINATED | ST_ERROR, &rc);
    if (!c) return rc;
    (void)vr;
    (void)value;
    if (nvr == 0) return fmi2OK;
    return log_status(c, fmi2Error, "fmi2GetString: this model has no String variables");
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    return set_values(c, "fmi2SetReal", vr, nvr, value, GF_REAL);
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    double tmp[64];
    if (nvr > 64) {
        Instance *c = (Instance *)comp;
        if (!c || c->tag != INSTANCE_TAG) return fmi2Error;
        return log_status(c, fmi2Error, "fmi2SetInteger: at most 64 values per call");
    }
    for (size_t i = 0; value && i < nvr; ++i) tmp[i] = (double)value[i];
    return set_values(comp, "fmi2SetInteger", vr, nvr, value ? tmp : NULL, GF_INTEGER);
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    double tmp[64];
    if (nvr > 64) {
        Instance *c = (Instance *)comp;
        if (!c || c->tag != INSTANCE_TAG) return fmi2Error;
        return log_status(c, fmi2Error, "fmi2SetBoolean: at most 64 values per call");
    }
    for (size_t i = 0; value && i < nvr; ++i) tmp[i] = value[i] ? 1.0 : 0.0;
    return set_values(comp, "fmi2SetBoolean", vr, nvr, value ? tmp : NULL, GF_BOOLEAN);
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2SetString", ST_INSTANTIATED | ST_INIT | ST_STEP, &rc);
    if (!c) return rc;
    (void)vr;
    (void)value;
    if (nvr == 0) return fmi2OK;
    return log_status(c, fmi2Error, "fmi2SetString: this model has no String variables");
}

/* ---- FMU state ------------------------------------------------------------ */

static void snapshot_store(const Instance *c, Snapshot *s)
{
    memcpy(s->buf, c->buf, buf_len(c->m) * sizeof(double));
    s->time = c->data.time;
    s->start_time = c->start_time;
    s->stop_time = c->stop_time;
    s->last_time = c->last_time;
    s->stop_defined = c->stop_defined;
    s->state = c->state;
    s->terminated = c->terminated;
}

static void snapshot_load(Instance *c, const Snapshot *s)
{
    memcpy(c->buf, s->buf, buf_len(c->m) * sizeof(double));
    c->data.time = s->time;
    c->start_time = s->start_time;
    c->stop_time = s->stop_time;
    c->last_time = s->last_time;
    c->stop_defined = s->stop_defined;
    c->state = s->state;
    c->terminated = s->terminated;
}

/* A new FMU state of this instance, on its list of live states (NULL: out of memory). */
static Snapshot *new_snapshot(Instance *c)
{
    Snapshot *s = (Snapshot *)mem_alloc(c, 1, sizeof(Snapshot));
    if (!s) return NULL;
    s->tag = SNAPSHOT_TAG;
    s->m = c->m;
    s->buf = NULL;
    s->next = c->states;
    c->states = s;
    return s;
}

static void free_snapshot(Instance *c, Snapshot *s)
{
    for (Snapshot **p = &c->states; *p; p = &(*p)->next)
        if (*p == s) {
            *p = s->next;
            break;
        }
    s->tag = 0;
    mem_free(c, s->buf);
    mem_free(c, s);
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetFMUstate", ANY_STATE, &rc);
    if (!c) return rc;
    if (!FMUstate) return log_status(c, fmi2Error, "fmi2GetFMUstate: FMUstate is NULL");
    Snapshot *s = (Snapshot *)*FMUstate;
    if (s && (s->tag != SNAPSHOT_TAG || s->m != c->m))
        return log_status(c, fmi2Error, "fmi2GetFMUstate: *FMUstate is not a state of this FMU");
    if (!s) {
        s = new_snapshot(c);
        if (!s) return log_status(c, fmi2Error, "fmi2GetFMUstate: out of memory");
        s->buf = (double *)mem_alloc(c, buf_len(c->m), sizeof(double));
        if (!s->buf) {
            free_snapshot(c, s);
            return log_status(c, fmi2Error, "fmi2GetFMUstate: out of memory");
        }
    }
    snapshot_store(c, s);
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate FMUstate)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2SetFMUstate", ANY_STATE, &rc);
    if (!c) return rc;
    const Snapshot *s = (const Snapshot *)FMUstate;
    if (!s || s->tag != SNAPSHOT_TAG || s->m != c->m)
        return log_status(c, fmi2Error, "fmi2SetFMUstate: FMUstate is not a state of this FMU");
    /* Derived data (the model's work memory) is not part of a state: prepare rebuilds it from the
     * restored values of a state past initialization (before it, exitInitializationMode prepares, and
     * a restored state stays the bytes it was). Should that fail, the instance keeps what it had. */
    Snapshot keep;
    memset(&keep, 0, sizeof keep);
    if (s->state & PREPARED_STATES) {
        keep.buf = (double *)mem_alloc(c, buf_len(c->m), sizeof(double));
        if (!keep.buf) return log_status(c, fmi2Error, "fmi2SetFMUstate: out of memory");
        snapshot_store(c, &keep);
    }
    snapshot_load(c, s);
    if (keep.buf) {
        gf_msg msg = { c->msg, sizeof c->msg };
        int ok = model_prepare(c->m, &c->data, &msg) == GF_OK;
        if (ok) {
            c->m->outputs(&c->data); /* from the state, never from the blob */
            ok = outputs_finite(c, &msg) == GF_OK;
        }
        if (!ok) {
            char text[MSG_SIZE];
            gf_msg scratch = { text, sizeof text };
            snapshot_load(c, &keep);
            if (c->state & PREPARED_STATES) model_prepare(c->m, &c->data, &scratch);
        }
        mem_free(c, keep.buf);
        if (!ok) return log_status(c, fmi2Error, "fmi2SetFMUstate: %s; the state was not restored", c->msg);
    }
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2FreeFMUstate", ANY_STATE, &rc);
    if (!c) return rc;
    if (!FMUstate) return log_status(c, fmi2Error, "fmi2FreeFMUstate: FMUstate is NULL");
    Snapshot *s = (Snapshot *)*FMUstate;
    if (!s) return fmi2OK;
    if (s->tag != SNAPSHOT_TAG || s->m != c->m)
        return log_status(c, fmi2Error, "fmi2FreeFMUstate: *FMUstate is not a state of this FMU");
    free_snapshot(c, s);
    *FMUstate = NULL;
    return fmi2OK;
}

static size_t serialized_size(const gf_model *m)
{
    return gf_state_size((uint32_t)m->n_vars, (uint32_t)m->n_y, (uint32_t)m->n_d);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate FMUstate, size_t *size)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2SerializedFMUstateSize", ANY_STATE, &rc);
    if (!c) return rc;
    const Snapshot *s = (const Snapshot *)FMUstate;
    if (!s || s->tag != SNAPSHOT_TAG || s->m != c->m)
        return log_status(c, fmi2Error, "fmi2SerializedFMUstateSize: FMUstate is not a state of this FMU");
    if (!size) return log_status(c, fmi2Error, "fmi2SerializedFMUstateSize: size is NULL");
    *size = serialized_size(c->m);
    return fmi2OK;
}

/* The model's part of a state view: identity, releases and array sizes. */
/* gf_state_view's nan_ok: an output that reads NaN when its computation is switched off. */
static int nan_when_off(const void *ctx, uint32_t i)
{
    const gf_model *m = (const gf_model *)ctx;
    return i < m->n_vars && (m->vars[i].flags & GF_NAN_WHEN_OFF) && m->vars[i].causality == GF_OUTPUT;
}

static gf_state_view model_state_view(const gf_model *m)
{
    gf_state_view v;
    memset(&v, 0, sizeof v);
    v.guid = m->guid;
    v.model_name = m->model_name;
    v.version = m->version;
    v.releases = m->releases;
    v.n_releases = m->n_releases;
    v.n_vars = (uint32_t)m->n_vars;
    v.n_y = (uint32_t)m->n_y;
    v.n_d = (uint32_t)m->n_d;
    v.nan_ok = nan_when_off;
    v.nan_ctx = m;
    return v;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2SerializeFMUstate", ANY_STATE, &rc);
    if (!c) return rc;
    const Snapshot *s = (const Snapshot *)FMUstate;
    if (!s || s->tag != SNAPSHOT_TAG || s->m != c->m)
        return log_status(c, fmi2Error, "fmi2SerializeFMUstate: FMUstate is not a state of this FMU");
    if (!serializedState) return log_status(c, fmi2Error, "fmi2SerializeFMUstate: serializedState is NULL");
    const gf_model *m = c->m;
    gf_state_view v = model_state_view(m);
    v.fmi_state = (uint32_t)s->state;
    v.stop_defined = (uint32_t)s->stop_defined | ((uint32_t)s->terminated << 1);
    v.time = s->time;
    v.start_time = s->start_time;
    v.stop_time = s->stop_time;
    v.last_time = s->last_time;
    v.val = s->buf;
    v.y = s->buf + m->n_vars;
    v.d = v.y + m->n_y;
    gf_msg msg = { c->msg, sizeof c->msg };
    if (gf_state_encode(&v, (unsigned char *)serializedState, size, &msg) != GF_OK)
        return log_status(c, fmi2Error, "fmi2SerializeFMUstate: %s", c->msg);
    return fmi2OK;
}

/* A decoded state is well formed (magic, sizes, GUID, checksum, finite numbers); is it also admissible?
 * Integer and Boolean variables hold integers of their type, parameters and inputs lie in their declared
 * ranges, and the model accepts its discrete state. Derived values (b_eff, work
 * tables) are recomputed by prepare when the state is set. */
static int check_restored(const gf_model *m, const gf_state_view *v, gf_msg *msg)
{
    if (v->fmi_state != ST_INSTANTIATED && v->fmi_state != ST_INIT && v->fmi_state != ST_STEP
        && v->fmi_state != ST_TERMINATED && v->fmi_state != ST_ERROR)
        return gf_msg_set(msg, GF_ERROR, "invalid FMI state code %u", (unsigned)v->fmi_state);
    if (v->stop_defined > 3u) return gf_msg_set(msg, GF_ERROR, "invalid flags %u", (unsigned)v->stop_defined);
    for (size_t i = 0; i < m->n_vars; ++i)
        if (check_admissible(&m->vars[i], v->val[i], msg) != GF_OK) return GF_ERROR;
    if (!m->check_state) return GF_OK;
    gf_data d;
    d.val = v->val;
    d.y = v->y;
    d.d = v->d;
    d.time = v->time;
    d.work = NULL;
    return m->check_state(&d, msg);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2DeSerializeFMUstate", ANY_STATE, &rc);
    if (!c) return rc;
    if (!FMUstate) return log_status(c, fmi2Error, "fmi2DeSerializeFMUstate: FMUstate is NULL");
    const gf_model *m = c->m;
    double *tmp = (double *)mem_alloc(c, buf_len(m), sizeof(double));
    if (!tmp) return log_status(c, fmi2Error, "fmi2DeSerializeFMUstate: out of memory");
    gf_state_view v = model_state_view(m);
    v.val = tmp;
    v.y = tmp + m->n_vars;
    v.d = v.y + m->n_y;
    gf_msg msg = { c->msg, sizeof c->msg };
    if (gf_state_decode(&v, (const unsigned char *)serializedState, size, &msg) != GF_OK) {
        mem_free(c, tmp);
        return log_status(c, fmi2Error, "fmi2DeSerializeFMUstate: %s", c->msg);
    }
    if (check_restored(m, &v, &msg) != GF_OK) {
        mem_free(c, tmp);
        return log_status(c, fmi2Error, "fmi2DeSerializeFMUstate: serialized FMU state refused: %s", c->msg);
    }
    Snapshot *s = (Snapshot *)*FMUstate;
    if (s && (s->tag != SNAPSHOT_TAG || s->m != m)) {
        mem_free(c, tmp);
        return log_status(c, fmi2Error, "fmi2DeSerializeFMUstate: *FMUstate is not a state of this FMU");
    }
    if (!s) {
        s = new_snapshot(c);
        if (!s) {
            mem_free(c, tmp);
            return log_status(c, fmi2Error, "fmi2DeSerializeFMUstate: out of memory");
        }
    } else {
        mem_free(c, s->buf);
    }
    s->buf = tmp;
    s->time = v.time;
    s->start_time = v.start_time;
    s->stop_time = v.stop_time;
    s->last_time = v.last_time;
    s->stop_defined = (int)(v.stop_defined & 1u);
    s->terminated = (int)((v.stop_defined >> 1) & 1u);
    s->state = (int)v.fmi_state;
    *FMUstate = s;
    return fmi2OK;
}

/* ---- derivatives: directional not provided, input derivatives where the model interpolates ---- */

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetDirectionalDerivative", ANY_STATE, &rc);
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    if (!c) return rc;
    return log_status(c, fmi2Error, "fmi2GetDirectionalDerivative: not provided "
                                    "(providesDirectionalDerivative = false)");
}

/* Each (vr, order, value) of fmi2SetRealInputDerivatives: a Real input, an order >= 1, a finite value. */
static fmi2Status check_input_derivatives(Instance *c, const char *fn, const fmi2ValueReference vr[], size_t nvr,
                                          const fmi2Integer order[], const fmi2Real value[])
{
    const gf_model *m = c->m;
    for (size_t i = 0; i < nvr; ++i) {
        if (vr[i] >= m->n_vars || m->vars[vr[i]].causality != GF_INPUT || m->vars[vr[i]].type != GF_REAL)
            return log_status(c, fmi2Error, "%s: value reference %u is not a Real input", fn, (unsigned)vr[i]);
        const char *name = m->vars[vr[i]].name;
        if (order[i] < 1)
            return log_status(c, fmi2Error, "%s: order %d of %s is invalid: it must be >= 1", fn, (int)order[i], name);
        if (!isfinite(value[i]))
            return log_status(c, fmi2Error, "%s: derivative %d of %s = %g is invalid: values must be finite", fn,
                              (int)order[i], name, value[i]);
    }
    return fmi2OK;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    static const char fn[] = "fmi2SetRealInputDerivatives";
    fmi2Status rc;
    Instance *c = checked(comp, fn, ST_INSTANTIATED | ST_INIT | ST_STEP, &rc);
    if (!c) return rc;
    if (nvr == 0) return fmi2OK;
    const gf_model *m = c->m;
    if (!m->set_input_derivative)
        return log_status(c, fmi2Error, "%s: inputs are not interpolated (canInterpolateInputs = false)", fn);
    if (!vr || !order || !value)
        return log_status(c, fmi2Error, "%s: %s is NULL with nvr = %zu", fn, !vr ? "vr" : !order ? "order" : "value",
                          nvr);
    if (check_input_derivatives(c, fn, vr, nvr, order, value) != fmi2OK) return fmi2Error;
    /* all or nothing: apply on a copy of the state, keep it only when every value was accepted */
    memcpy(c->undo, c->buf, buf_len(m) * sizeof(double));
    gf_msg msg = { c->msg, sizeof c->msg };
    for (size_t i = 0; i < nvr; ++i) {
        if (m->set_input_derivative(&c->data, vr[i], (int)order[i], value[i], &msg) != GF_OK) {
            memcpy(c->buf, c->undo, buf_len(m) * sizeof(double));
            return log_status(c, fmi2Error, "%s: %s; no derivative was applied", fn, c->msg);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetRealOutputDerivatives", ANY_STATE, &rc);
    (void)vr; (void)order; (void)value;
    if (!c) return rc;
    if (nvr == 0) return fmi2OK;
    return log_status(c, fmi2Error, "fmi2GetRealOutputDerivatives: not provided "
                                    "(maxOutputDerivativeOrder = 0)");
}

/* ---- stepping ------------------------------------------------------------- */

/* After a doStep: 1 and "output NAME = VALUE" or "internal state value K = VALUE" in text when something is not
 * finite, else 0. */
static int nonfinite_after_step(const Instance *c, char *text, size_t size)
{
    const long bad = nonfinite_output(c);
    if (bad >= 0) {
        snprintf(text, size, "output %s = %g", c->m->vars[bad].name, c->data.val[bad]);
        return 1;
    }
    const long k = nonfinite_state(c);
    if (k >= 0) snprintf(text, size, "internal state value %ld = %g", k, c->data.y[k]);
    return k >= 0;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2DoStep", ST_STEP, &rc);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!c) return rc;
    const double t = c->data.time;
    const double cp = currentCommunicationPoint, h = communicationStepSize;
    if (!isfinite(cp))
        return log_status(c, fmi2Error, "fmi2DoStep: currentCommunicationPoint = %g is not finite", cp);
    if (!isfinite(h) || !(h > 0.0))
        return log_status(c, fmi2Error, "fmi2DoStep: communicationStepSize = %g is invalid: it must be finite and > 0", h);
    /* Masters compute communication points as t0 + n*h; accept rounding (relative to the time, not to
     * the step size) and adopt the master's time so that the two never drift apart. */
    const double tol = 1e3 * DBL_EPSILON * fmax(fabs(t), 1.0);
    if (fabs(cp - t) > tol)
        return log_status(c, fmi2Error,
                          "fmi2DoStep: currentCommunicationPoint = %.17g does not match the FMU time %.17g",
                          cp, t);
    const double t_end = cp + h;
    if (!isfinite(t_end))
        return log_status(c, fmi2Error, "fmi2DoStep: the step to currentCommunicationPoint + communicationStepSize "
                          "= %.17g + %.17g overflows", cp, h);
    if (c->stop_defined && t_end > c->stop_time + tol)
        return log_status(c, fmi2Error, "fmi2DoStep: step to %.17g passes stopTime = %.17g", t_end, c->stop_time);
    memcpy(c->undo, c->buf, buf_len(c->m) * sizeof(double));
    const double last = c->last_time;
    c->data.time = cp;
    gf_msg msg = { c->msg, sizeof c->msg };
    const int res = c->m->do_step(&c->data, t_end, &msg);
    c->last_time = c->data.time;
    c->m->outputs(&c->data);
    char text[MSG_SIZE];
    if (res != GF_ERROR && nonfinite_after_step(c, text, sizeof text)) {
        /* roll back: the step is not taken, the instance stays in step mode */
        const double reached = c->data.time;
        memcpy(c->buf, c->undo, buf_len(c->m) * sizeof(double));
        c->data.time = t;
        c->last_time = last;
        return log_status(c, fmi2Error, "fmi2DoStep: %s is not finite at t = %.17g; the step from %.17g was not "
                          "taken", text, reached, t);
    }
    if (res == GF_OK) {
        c->data.time = t_end;
        c->last_time = t_end;
        return fmi2OK;
    }
    if (res == GF_INCOMPLETE) /* stopped at the work limit: the master may continue from last_time */
        return log_status(c, fmi2Discard, "fmi2DoStep: %s", c->msg);
    if (res == GF_DISCARD) {
        c->terminated = 1;
        return log_status(c, fmi2Discard, "fmi2DoStep: %s", c->msg);
    }
    c->state = ST_ERROR;
    return log_status(c, fmi2Error, "fmi2DoStep: %s", c->msg);
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2CancelStep", ST_STEP, &rc);
    if (!c) return rc;
    return log_status(c, fmi2Error, "fmi2CancelStep: no asynchronous step is pending");
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetStatus", ST_STEP | ST_TERMINATED | ST_ERROR, &rc);
    if (!c) return rc;
    if (!value) return log_status(c, fmi2Error, "fmi2GetStatus: value is NULL");
    if (s == fmi2DoStepStatus) {
        *value = fmi2OK;
        return fmi2OK;
    }
    return log_status(c, fmi2Discard, "fmi2GetStatus: status kind %d is not available", (int)s);
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetRealStatus", ST_STEP | ST_TERMINATED | ST_ERROR, &rc);
    if (!c) return rc;
    if (!value) return log_status(c, fmi2Error, "fmi2GetRealStatus: value is NULL");
    if (s == fmi2LastSuccessfulTime) {
        *value = c->last_time;
        return fmi2OK;
    }
    return log_status(c, fmi2Discard, "fmi2GetRealStatus: status kind %d is not available", (int)s);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetIntegerStatus", ST_STEP | ST_TERMINATED | ST_ERROR, &rc);
    (void)value;
    if (!c) return rc;
    return log_status(c, fmi2Discard, "fmi2GetIntegerStatus: status kind %d is not available", (int)s);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetBooleanStatus", ST_STEP | ST_TERMINATED | ST_ERROR, &rc);
    if (!c) return rc;
    if (!value) return log_status(c, fmi2Error, "fmi2GetBooleanStatus: value is NULL");
    if (s == fmi2Terminated) {
        /* The slave wants to end the simulation after an unbounded motion. */
        *value = c->terminated ? fmi2True : fmi2False;
        return fmi2OK;
    }
    return log_status(c, fmi2Discard, "fmi2GetBooleanStatus: status kind %d is not available", (int)s);
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value)
{
    fmi2Status rc;
    Instance *c = checked(comp, "fmi2GetStringStatus", ST_STEP | ST_TERMINATED | ST_ERROR, &rc);
    (void)value;
    if (!c) return rc;
    return log_status(c, fmi2Discard, "fmi2GetStringStatus: status kind %d is not available", (int)s);
}

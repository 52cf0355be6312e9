/*
 * instance.c -- the version-neutral instance core (see instance.h): memory, the state machine as one mask
 * table, argument and range checks, values, doStep, FMU states, messages and the transactions that make a
 * refused call change nothing. It knows no gear: everything model-specific comes through
 * gf_model_definition(), and no FMI type: the layers translate.
 */
#include "instance.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_state.h"

#define INSTANCE_TAG 0x47464d55u /* "GFMU" */
#define SNAPSHOT_TAG 0x47534e50u /* "GSNP" */
#define MSG_SIZE 1024

#define S_INST GF_STATE_INSTANTIATED
#define S_INIT GF_STATE_INITIALIZATION
#define S_STEP GF_STATE_STEP
#define S_FAIL GF_STATE_STEP_FAILED
#define S_TERM GF_STATE_TERMINATED
#define S_ERR GF_STATE_ERROR
#define S_EVT GF_STATE_EVENT
#define S_CONT GF_STATE_CONTINUOUS
#define S_READ (S_INIT | S_STEP | S_FAIL | S_TERM | S_ERR) /* where values may be read */
#define S_READ_ME (S_INIT | S_EVT | S_CONT | S_TERM | S_ERR)

/* The state machine: the states in which each operation is allowed, for FMI 2.0 and FMI 3.0 Co-Simulation, then
 * FMI 2.0 and FMI 3.0 Model Exchange. FMI 2.0: the standard's tables of calling sequences (sections 3.2.3 and
 * 4.2.4), which the Reference FMUs' MASK_fmi2* transcribe, with its error state (values readable, reset and FMU
 * states recover). FMI 3.0: sections 3.2 and 4.2 (Step Mode; fmi3Discard from fmi3DoStep leaves only reading,
 * terminating, resetting and restoring; Model Exchange's Event and Continuous-Time Modes). */
enum { COL_FMI2_CS, COL_FMI3_CS, COL_FMI2_ME, COL_FMI3_ME, N_COLS };
static const unsigned MASKS[GF_OP_COUNT][N_COLS] = {
    [GF_OP_SET_DEBUG_LOGGING] = { GF_ANY_STATE, GF_ANY_STATE, GF_ANY_STATE, GF_ANY_STATE },
    [GF_OP_RESET] = { GF_ANY_STATE, GF_ANY_STATE, GF_ANY_STATE, GF_ANY_STATE },
    [GF_OP_SETUP_EXPERIMENT] = { S_INST, S_INST, S_INST, S_INST },
    [GF_OP_ENTER_INITIALIZATION] = { S_INST, S_INST, S_INST, S_INST },
    [GF_OP_EXIT_INITIALIZATION] = { S_INIT, S_INIT, S_INIT, S_INIT },
    [GF_OP_TERMINATE] = { S_STEP | S_FAIL, S_STEP | S_FAIL, S_EVT | S_CONT, S_EVT | S_CONT },
    [GF_OP_GET] = { S_READ, S_READ, S_READ_ME, S_READ_ME },
    [GF_OP_SET] = { S_INST | S_INIT | S_STEP, S_INST | S_INIT | S_STEP, S_INST | S_INIT | S_EVT | S_CONT,
                    S_INST | S_INIT | S_EVT | S_CONT },
    [GF_OP_FMU_STATE] = { GF_ANY_STATE, GF_ANY_STATE, GF_ANY_STATE, GF_ANY_STATE },
    [GF_OP_DIRECTIONAL_DERIVATIVE] = { S_INIT | S_STEP | S_FAIL | S_TERM, S_INIT | S_STEP | S_TERM, S_READ_ME,
                                       S_INIT | S_EVT | S_CONT | S_TERM },
    [GF_OP_SET_INPUT_DERIVATIVES] = { S_INST | S_INIT | S_STEP, 0, 0, 0 },
    [GF_OP_GET_OUTPUT_DERIVATIVES] = { S_STEP | S_FAIL | S_TERM, S_STEP | S_FAIL | S_TERM, 0, 0 },
    [GF_OP_DO_STEP] = { S_STEP, S_STEP, 0, 0 },
    [GF_OP_STATUS] = { S_STEP | S_FAIL | S_TERM, 0, 0, 0 },
    [GF_OP_ENTER_EVENT_MODE] = { 0, 0, S_EVT | S_CONT, S_CONT },
    [GF_OP_UPDATE_DISCRETE_STATES] = { 0, 0, S_EVT, S_EVT },
    [GF_OP_ENTER_CONTINUOUS_TIME_MODE] = { 0, 0, S_EVT, S_EVT },
    [GF_OP_COMPLETED_INTEGRATOR_STEP] = { 0, 0, S_CONT, S_CONT },
    [GF_OP_SET_TIME] = { 0, 0, S_EVT | S_CONT, S_EVT | S_CONT },
    [GF_OP_SET_CONTINUOUS_STATES] = { 0, 0, S_CONT, S_CONT },
    [GF_OP_GET_CONTINUOUS] = { 0, 0, S_READ_ME, S_INIT | S_EVT | S_CONT | S_TERM },
    [GF_OP_GET_DERIVATIVES] = { 0, 0, S_EVT | S_CONT | S_TERM | S_ERR, S_INIT | S_EVT | S_CONT | S_TERM },
    [GF_OP_GET_NOMINALS] = { 0, 0, S_INST | S_EVT | S_CONT | S_TERM | S_ERR, S_INIT | S_EVT | S_CONT | S_TERM },
    [GF_OP_GET_NUMBER_OF] = { 0, 0, 0, S_INST | S_INIT | S_EVT | S_CONT | S_TERM },
    [GF_OP_NEVER] = { 0, 0, 0, 0 },
};

/* What a transaction saves beside the value buffer, and what an FMU state holds beside it. */
typedef struct {
    double time, start_time, stop_time, last_time;
    int stop_defined;
    int terminated;         /* the model ended the simulation (Discard with terminate) */
    unsigned state;
} scalars;

typedef struct Snapshot Snapshot;
struct Snapshot {
    unsigned tag;
    const gf_instance *owner; /* a state belongs to its instance: every other instance refuses it */
    double *buf;
    scalars sc;
    Snapshot *next;           /* in the owner's list of live states (freed with it) */
};

/* Who set the tolerance parameter (the model's tolerance_vr): a value the user set wins over the master's
 * tolerance (setup experiment), before or after it; the master's applies where the user set none. */
enum { TOL_START = 0, TOL_MASTER = 1, TOL_USER = 2 };

struct gf_instance {
    unsigned tag;
    const gf_model *m;
    gf_fmi_version version;
    gf_kind kind;
    int me_stale;           /* Model Exchange: time, states or inputs changed since the last evaluation */
    gf_host host;
    char *name;
    int logging;
    int early_return;       /* FMI 3.0 earlyReturnAllowed: the work limit returns OK with earlyReturn */
    gf_data data;
    double *buf;            /* val | y | d */
    scalars sc;             /* sc.time is unused: the time is data.time */
    int prepared;           /* the model's work memory matches the values (set at exit of initialization) */
    int tol_source;
    double master_tol;
    Snapshot *states;
    /* the open transaction */
    double *undo;
    scalars undo_sc;
    int undo_prepared, undo_tol_source;
    double undo_master_tol;
    char msg[MSG_SIZE];
};

/* ---- memory, messages -------------------------------------------------------- */

static size_t buf_len(const gf_model *m) { return m->n_vars + m->n_y + m->n_d; }

static void *mem_alloc(const gf_host *h, size_t n, size_t size)
{
    return h->alloc ? h->alloc(n, size) : calloc(n, size);
}

static void mem_free(const gf_host *h, void *p)
{
    if (!p) return;
    if (h->release) h->release(p);
    else free(p);
}

static const char *category_of(gf_status status)
{
    switch (status) {
    case GF_STATUS_ERROR: return "logStatusError";
    case GF_STATUS_DISCARD: return "logStatusDiscard";
    case GF_STATUS_WARNING: return "logStatusWarning";
    default: return "logCalls";
    }
}

/* The logger treats its message as a printf format: never hand it a '%'. */
static void emit(const gf_host *h, const char *name, gf_status status, const char *text)
{
    if (!h->emit) return;
    char clean[MSG_SIZE];
    size_t i = 0;
    for (; text[i] && i < MSG_SIZE - 1; ++i) clean[i] = (text[i] == '%') ? '#' : text[i];
    clean[i] = 0;
    h->emit(h, name ? name : "?", status, category_of(status), clean);
}

static gf_status say(gf_instance *c, gf_status status, const char *fmt, ...) GF_PRINTF(3, 4);

/* A formatted message; OK messages only with logging on. GF_STATUS_ERROR puts the instance in the error state:
 * every fmi2Error / fmi3Error an instance answers leaves it there (FMI 2.0 section 2.1.3, FMI 3.0 2.2.4). */
static gf_status say(gf_instance *c, gf_status status, const char *fmt, ...)
{
    char text[MSG_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (status != GF_STATUS_OK || c->logging) emit(&c->host, c->name, status, text);
    if (status >= GF_STATUS_ERROR) c->sc.state = S_ERR;
    return status;
}

gf_status gf_report(gf_instance *c, gf_status status, const char *fn, const char *text)
{
    return say(c, status, "%s: %s", fn, text);
}

static const char *state_name(unsigned s)
{
    switch (s) {
    case S_INST: return "instantiated";
    case S_INIT: return "initialization mode";
    case S_STEP: return "step mode";
    case S_FAIL: return "step failed";
    case S_TERM: return "terminated";
    case S_ERR: return "error";
    case S_EVT: return "event mode";
    case S_CONT: return "continuous-time mode";
    default: return "unknown";
    }
}

/* The argument name of an FMU state in the calling standard. */
static const char *state_word(const gf_instance *c) { return c->version == GF_FMI3 ? "FMUState" : "FMUstate"; }

/* Is `op` allowed in the current state? If not: the message, the error state, 0. */
static int begin(gf_instance *c, gf_op op, const char *fn)
{
    const int col = (c->version == GF_FMI3 ? COL_FMI3_CS : COL_FMI2_CS) + (c->kind == GF_ME ? 2 : 0);
    if (!(c->sc.state & MASKS[op][col])) {
        say(c, GF_STATUS_ERROR, "%s: not allowed in state '%s'", fn, state_name(c->sc.state));
        return 0;
    }
    if (c->logging) say(c, GF_STATUS_OK, "%s", fn);
    return 1;
}

gf_status gf_not_provided(gf_instance *c, gf_op op, const char *fn, const char *text)
{
    if (!begin(c, op, fn)) return GF_STATUS_ERROR;
    return say(c, GF_STATUS_ERROR, "%s: %s", fn, text);
}

/* ---- transactions: save what a call may change, roll it back on every rejecting path ---- */

static int model_prepare(const gf_model *m, gf_data *data, gf_msg *msg)
{
    return m->prepare ? m->prepare(data, msg) : GF_OK;
}

static void txn_begin(gf_instance *c)
{
    memcpy(c->undo, c->buf, buf_len(c->m) * sizeof(double));
    c->undo_sc = c->sc;
    c->undo_sc.time = c->data.time;
    c->undo_prepared = c->prepared;
    c->undo_tol_source = c->tol_source;
    c->undo_master_tol = c->master_tol;
}

/* Everything back as it was at txn_begin; `reprepare`: the call ran prepare with other values, so the model's
 * work memory is rebuilt from the restored ones. */
static void txn_rollback(gf_instance *c, int reprepare)
{
    memcpy(c->buf, c->undo, buf_len(c->m) * sizeof(double));
    c->sc = c->undo_sc;
    c->data.time = c->undo_sc.time;
    c->prepared = c->undo_prepared;
    c->tol_source = c->undo_tol_source;
    c->master_tol = c->undo_master_tol;
    if (reprepare && c->prepared) {
        char text[MSG_SIZE];
        gf_msg scratch = { text, sizeof text };
        model_prepare(c->m, &c->data, &scratch);
    }
}

/* Roll back, then refuse with "fn: <c->msg><tail>". */
static gf_status txn_refuse(gf_instance *c, int reprepare, const char *fn, const char *tail)
{
    txn_rollback(c, reprepare);
    return say(c, GF_STATUS_ERROR, "%s: %s%s", fn, c->msg, tail);
}

/* ---- checks ----------------------------------------------------------------- */

/* The value reference of the first output or computed local (a derivative, an event indicator) that is not
 * finite, or -1. Finite inputs can still overflow one (a torque from a speed of 1e300): that is refused, never
 * reported as OK. */
static long nonfinite_output(const gf_instance *c)
{
    for (size_t i = 0; i < c->m->n_vars; ++i) {
        const gf_variable *v = &c->m->vars[i];
        const double x = c->data.val[i];
        const unsigned exempt = GF_NAN_WHEN_OFF | (c->kind == GF_ME ? GF_CS_ONLY : 0u);
        const int computed = v->causality == GF_OUTPUT || v->causality == GF_LOCAL;
        if (computed && !isfinite(x) && !(isnan(x) && (v->flags & exempt))) return (long)i;
    }
    return -1;
}

/* The index of the first non-finite value of the continuous and discrete state (y | d), or -1: a state holding
 * one could not be restored from its own serialization. */
static long nonfinite_state(const gf_instance *c)
{
    for (size_t i = 0; i < c->m->n_y + c->m->n_d; ++i)
        if (!isfinite(c->data.y[i])) return (long)i;
    return -1;
}

/* GF_OK when every output and the whole state are finite, else GF_ERROR with "output NAME would be VALUE (not
 * finite)" or "internal state value K would be VALUE (not finite)". */
static int outputs_finite(const gf_instance *c, gf_msg *msg)
{
    const long bad = nonfinite_output(c);
    if (bad >= 0)
        return gf_msg_set(msg, GF_ERROR, "%s %s would be %g (not finite)",
                          c->m->vars[bad].causality == GF_LOCAL ? "variable" : "output", c->m->vars[bad].name,
                          c->data.val[bad]);
    const long k = nonfinite_state(c);
    if (k < 0) return GF_OK;
    return gf_msg_set(msg, GF_ERROR, "internal state value %ld would be %g (not finite)", k, c->data.y[k]);
}

/* The index in dx_vr of the first derivative that is not finite, or -1. */
static long nonfinite_derivative(const gf_instance *c)
{
    for (size_t i = 0; i < c->m->n_x; ++i)
        if (!isfinite(c->data.val[c->m->dx_vr[i]])) return (long)i;
    return -1;
}

/* Model Exchange: evaluate the model at the current time, states and inputs where any of them changed. Where a
 * value comes out not finite the evaluation is not kept (the values stay as they were, still to be evaluated):
 * returns the value reference of that value, else -1. */
static long me_evaluate(gf_instance *c, double *value)
{
    if (c->kind != GF_ME || !c->me_stale) return -1;
    txn_begin(c);
    c->m->me_eval(&c->data);
    const long k = nonfinite_derivative(c);
    const long bad = k >= 0 ? (long)c->m->dx_vr[k] : nonfinite_output(c);
    if (bad < 0) {
        c->me_stale = 0;
        return -1;
    }
    *value = c->data.val[bad];
    txn_rollback(c, 0);
    return bad;
}

/* me_evaluate for a call: a value that is not finite is fmi2Discard / fmi3Discard (the solver may retry with a
 * smaller step). */
static gf_status me_refresh(gf_instance *c, const char *fn)
{
    double value = 0.0;
    const long bad = me_evaluate(c, &value);
    if (bad < 0) return GF_STATUS_OK;
    return say(c, GF_STATUS_DISCARD, "%s: %s would be %g (not finite) at t = %.17g", fn, c->m->vars[bad].name, value,
               c->data.time);
}

static const char *type_name(const gf_instance *c, gf_type t)
{
    if (c->version == GF_FMI3) return t == GF_REAL ? "Float64" : t == GF_INTEGER ? "Int32" : "Boolean";
    return t == GF_REAL ? "Real" : t == GF_INTEGER ? "Integer" : "Boolean";
}

/* FMI 3.0 gives the independent variable `time` a value reference: n_vars, beyond the model table. */
static int is_time(const gf_instance *c, unsigned vr)
{
    return c->version == GF_FMI3 && vr == c->m->n_vars;
}

static gf_status check_vrs(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr, const void *values,
                           gf_type type)
{
    if (nvr == 0) return GF_STATUS_OK;
    if (!vr) return say(c, GF_STATUS_ERROR, "%s: vr is NULL with nvr = %zu", fn, nvr);
    if (!values) return say(c, GF_STATUS_ERROR, "%s: value array is NULL with nvr = %zu", fn, nvr);
    for (size_t i = 0; i < nvr; ++i) {
        if (is_time(c, vr[i]) && type == GF_REAL) continue;
        if (vr[i] >= c->m->n_vars)
            return say(c, GF_STATUS_ERROR, "%s: value reference %u does not exist (this model has 0..%zu)", fn,
                       vr[i], c->m->n_vars - 1);
        const gf_variable *v = &c->m->vars[vr[i]];
        if (v->type != type)
            return say(c, GF_STATUS_ERROR, "%s: variable %s (vr %u) is of type %s, not %s", fn, v->name, vr[i],
                       type_name(c, v->type), type_name(c, type));
    }
    return GF_STATUS_OK;
}

/* May variable v be set in the instance's current state? */
static int settable(const gf_instance *c, const gf_variable *v)
{
    if (v->causality == GF_INPUT) return 1;
    if (v->causality != GF_PARAMETER) return 0;
    if (c->sc.state & (S_INST | S_INIT)) return 1;
    return v->variability == GF_TUNABLE && c->sc.state != S_CONT; /* ME: tunable parameters in Event Mode only */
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

/* May variable vr be set to x in the current state, and is x admissible? */
static gf_status check_value(gf_instance *c, const char *fn, unsigned vr, double x)
{
    if (is_time(c, vr)) return say(c, GF_STATUS_ERROR, "%s: time (the independent variable) cannot be set", fn);
    const gf_variable *var = &c->m->vars[vr];
    if (!settable(c, var)) {
        const char *why = var->causality == GF_PARAMETER
            ? "it is a fixed parameter and can only be set before initialization is complete"
            : "it is not a parameter or an input";
        return say(c, GF_STATUS_ERROR, "%s: cannot set %s in %s: %s", fn, var->name, state_name(c->sc.state), why);
    }
    if (!isfinite(x)) return say(c, GF_STATUS_ERROR, "%s: %s = %g is invalid: values must be finite", fn, var->name, x);
    gf_msg msg = { c->msg, sizeof c->msg };
    if (check_admissible(var, x, &msg) != GF_OK) return say(c, GF_STATUS_ERROR, "%s: %s", fn, c->msg);
    return GF_STATUS_OK;
}

/* ---- lifecycle ------------------------------------------------------------------ */

static void reset_values(gf_instance *c)
{
    const gf_model *m = c->m;
    memset(c->buf, 0, buf_len(m) * sizeof(double));
    for (size_t i = 0; i < m->n_vars; ++i) c->buf[i] = m->vars[i].start;
    c->data.time = 0.0;
    memset(&c->sc, 0, sizeof c->sc);
    c->sc.stop_time = INFINITY;
    c->sc.state = S_INST;
    c->prepared = 0;
    c->me_stale = 0;
    c->tol_source = TOL_START;
    c->master_tol = 0.0;
}

static void free_arrays(gf_instance *c)
{
    mem_free(&c->host, c->data.work);
    mem_free(&c->host, c->undo);
    mem_free(&c->host, c->buf);
    mem_free(&c->host, c->name);
}

/* The instance and its arrays; NULL when out of memory (with a message). */
static gf_instance *allocate_instance(const gf_instance *tmp, const gf_model *m, const char *fn, const char *name)
{
    gf_instance *c = (gf_instance *)mem_alloc(&tmp->host, 1, sizeof(gf_instance));
    if (!c) {
        emit(&tmp->host, name, GF_STATUS_ERROR, "instantiation: out of memory");
        return NULL;
    }
    memcpy(c, tmp, sizeof *tmp);
    c->name = (char *)mem_alloc(&c->host, strlen(name) + 1, 1);
    c->buf = (double *)mem_alloc(&c->host, buf_len(m), sizeof(double));
    c->undo = (double *)mem_alloc(&c->host, buf_len(m), sizeof(double));
    c->data.work = m->work_size ? mem_alloc(&c->host, 1, m->work_size) : NULL;
    if (!c->name || !c->buf || !c->undo || (m->work_size && !c->data.work)) {
        char text[200];
        snprintf(text, sizeof text, "%s: out of memory", fn);
        emit(&tmp->host, name, GF_STATUS_ERROR, text);
        free_arrays(c);
        mem_free(&tmp->host, c);
        return NULL;
    }
    strcpy(c->name, name);
    c->data.val = c->buf;
    c->data.y = c->buf + m->n_vars;
    c->data.d = c->data.y + m->n_y;
    return c;
}

gf_instance *gf_instantiate(gf_fmi_version version, gf_kind kind, const char *fn, const char *name,
                            const char *token, const gf_host *host, int logging, int early_return)
{
    const gf_model *m = gf_model_definition();
    gf_instance tmp;
    memset(&tmp, 0, sizeof tmp);
    tmp.tag = INSTANCE_TAG;
    tmp.m = m;
    tmp.version = version;
    tmp.kind = kind;
    if (host) tmp.host = *host;
    tmp.name = (char *)(name ? name : "?");
    char text[MSG_SIZE];
    if (!name || !name[0]) {
        snprintf(text, sizeof text, "%s: instanceName is missing", fn);
        emit(&tmp.host, tmp.name, GF_STATUS_ERROR, text);
        return NULL;
    }
    if (kind == GF_ME && !m->me_eval) {
        snprintf(text, sizeof text, "%s: %s provides Co-Simulation only", fn, m->model_identifier);
        emit(&tmp.host, tmp.name, GF_STATUS_ERROR, text);
        return NULL;
    }
    if (!token || strcmp(token, m->guid) != 0) {
        snprintf(text, sizeof text, "%s: GUID %s does not match this binary's %s", fn, token ? token : "(null)",
                 m->guid);
        emit(&tmp.host, tmp.name, GF_STATUS_ERROR, text);
        return NULL;
    }
    gf_instance *c = allocate_instance(&tmp, m, fn, name);
    if (!c) return NULL;
    c->logging = logging ? 1 : 0;
    c->early_return = early_return ? 1 : 0;
    reset_values(c);
    return c;
}

gf_instance *gf_instance_of(void *handle)
{
    gf_instance *c = (gf_instance *)handle;
    return (c && c->tag == INSTANCE_TAG) ? c : NULL;
}

static void free_snapshot(gf_instance *c, Snapshot *s)
{
    for (Snapshot **p = &c->states; *p; p = &(*p)->next)
        if (*p == s) {
            *p = s->next;
            break;
        }
    s->tag = 0;
    mem_free(&c->host, s->buf);
    mem_free(&c->host, s);
}

void gf_free_instance(gf_instance *c)
{
    if (!c || c->tag != INSTANCE_TAG) return;
    c->tag = 0;
    while (c->states) free_snapshot(c, c->states); /* an instance frees the states it made */
    const gf_host host = c->host;
    free_arrays(c);
    mem_free(&host, c);
}

gf_status gf_set_debug_logging(gf_instance *c, const char *fn, int on, size_t n_categories, const void *categories)
{
    if (!begin(c, GF_OP_SET_DEBUG_LOGGING, fn)) return GF_STATUS_ERROR;
    if (n_categories > 0 && !categories)
        return say(c, GF_STATUS_ERROR, "%s: categories is NULL with nCategories = %zu", fn, n_categories);
    c->logging = on ? 1 : 0;
    return GF_STATUS_OK;
}

/* The master's tolerance becomes the relative tolerance of the integrator, unless the user set one. */
static gf_status take_tolerance(gf_instance *c, const char *fn, double tolerance)
{
    if (!(tolerance > 0.0 && tolerance < 1.0))
        return say(c, GF_STATUS_ERROR, "%s: tolerance = %g is invalid: it must lie in (0, 1)", fn, tolerance);
    if (c->m->tolerance_vr < 0) return GF_STATUS_OK;
    gf_msg msg = { c->msg, sizeof c->msg };
    if (gf_check_range(&c->m->vars[c->m->tolerance_vr], tolerance, &msg) != GF_OK)
        return say(c, GF_STATUS_ERROR, "%s: tolerance: %s", fn, c->msg);
    c->master_tol = tolerance;
    if (c->tol_source != TOL_USER) {
        c->data.val[c->m->tolerance_vr] = tolerance;
        c->tol_source = TOL_MASTER;
    }
    return GF_STATUS_OK;
}

gf_status gf_setup_experiment(gf_instance *c, const char *fn, int tolerance_defined, double tolerance,
                              double start_time, int stop_defined, double stop_time)
{
    if (!begin(c, GF_OP_SETUP_EXPERIMENT, fn)) return GF_STATUS_ERROR;
    if (!isfinite(start_time)) return say(c, GF_STATUS_ERROR, "%s: startTime = %g is not finite", fn, start_time);
    if (stop_defined && !(stop_time >= start_time))
        return say(c, GF_STATUS_ERROR, "%s: stopTime = %g is before startTime = %g", fn, stop_time, start_time);
    if (tolerance_defined && take_tolerance(c, fn, tolerance) != GF_STATUS_OK) return GF_STATUS_ERROR;
    c->sc.start_time = start_time;
    c->data.time = start_time;
    c->sc.last_time = start_time;
    c->sc.stop_defined = stop_defined ? 1 : 0;
    c->sc.stop_time = stop_defined ? stop_time : INFINITY;
    return GF_STATUS_OK;
}

gf_status gf_enter_initialization(gf_instance *c, const char *fn)
{
    if (!begin(c, GF_OP_ENTER_INITIALIZATION, fn)) return GF_STATUS_ERROR;
    c->sc.state = S_INIT;
    return GF_STATUS_OK;
}

/* With logging on: which tolerance the integrator uses, and why (logCalls). */
static void log_tolerance(gf_instance *c)
{
    if (c->m->tolerance_vr < 0 || !c->logging) return;
    const gf_variable *v = &c->m->vars[c->m->tolerance_vr];
    const double value = c->data.val[c->m->tolerance_vr];
    if (c->tol_source == TOL_USER && c->master_tol > 0.0)
        say(c, GF_STATUS_OK, "%s = %g, set by the user (the master's tolerance %g is not used)", v->name, value,
            c->master_tol);
    else if (c->tol_source == TOL_USER)
        say(c, GF_STATUS_OK, "%s = %g, set by the user", v->name, value);
    else if (c->tol_source == TOL_MASTER)
        say(c, GF_STATUS_OK, "%s = %g, the master's tolerance", v->name, value);
    else
        say(c, GF_STATUS_OK, "%s = %g, its start value (no tolerance set by the master or the user)", v->name, value);
}

gf_status gf_exit_initialization(gf_instance *c, const char *fn)
{
    if (!begin(c, GF_OP_EXIT_INITIALIZATION, fn)) return GF_STATUS_ERROR;
    const gf_model *m = c->m;
    gf_msg msg = { c->msg, sizeof c->msg };
    txn_begin(c);
    memset(c->data.y, 0, m->n_y * sizeof(double)); /* y and d zeroed, except what the master set (n_d_kept) */
    memset(c->data.d + m->n_d_kept, 0, (m->n_d - m->n_d_kept) * sizeof(double));
    if (model_prepare(m, &c->data, &msg) != GF_OK) return txn_refuse(c, 0, fn, "");
    if (m->init_state) m->init_state(&c->data);
    c->data.time = c->sc.start_time;
    m->outputs(&c->data);
    if (c->kind == GF_ME) m->me_eval(&c->data);
    c->me_stale = 0;
    if (outputs_finite(c, &msg) != GF_OK) return txn_refuse(c, 0, fn, " with these parameters");
    c->sc.last_time = c->sc.start_time;
    c->sc.state = c->kind == GF_ME ? S_EVT : S_STEP;
    c->prepared = 1;
    log_tolerance(c);
    return GF_STATUS_OK;
}

gf_status gf_terminate(gf_instance *c, const char *fn)
{
    if (!begin(c, GF_OP_TERMINATE, fn)) return GF_STATUS_ERROR;
    c->sc.state = S_TERM;
    return GF_STATUS_OK;
}

gf_status gf_reset(gf_instance *c, const char *fn)
{
    if (!begin(c, GF_OP_RESET, fn)) return GF_STATUS_ERROR;
    reset_values(c);
    return GF_STATUS_OK;
}

/* ---- values ------------------------------------------------------------------------ */

/* A double as an int without undefined behaviour: rounded toward zero, saturated, NaN as 0. Values are
 * integral and in range by construction (set-time and restore-time checks); this is the last line of defence. */
static int to_int(double x)
{
    if (!(x == x)) return 0;
    if (x >= 2147483647.0) return 2147483647;
    if (x <= -2147483648.0) return -2147483647 - 1;
    return (int)x;
}

static void store(void *values, gf_ctype ctype, size_t i, double x)
{
    if (ctype == GF_C_DOUBLE) ((double *)values)[i] = x;
    else if (ctype == GF_C_INT) ((int *)values)[i] = to_int(x);
    else ((bool *)values)[i] = x != 0.0;
}

/* Element i of a value array as a double (a Boolean as 0 or 1, whatever nonzero value the master passed). */
static double load(const void *values, gf_ctype ctype, size_t i, gf_type type)
{
    double x;
    if (ctype == GF_C_DOUBLE) x = ((const double *)values)[i];
    else if (ctype == GF_C_INT) x = (double)((const int *)values)[i];
    else x = ((const bool *)values)[i] ? 1.0 : 0.0;
    return (type == GF_BOOLEAN && ctype != GF_C_DOUBLE) ? (x != 0.0 ? 1.0 : 0.0) : x;
}

/* Outputs before initialization is complete, derived from the current values; refused (nothing kept) when
 * they overflow. */
static gf_status preview_outputs(gf_instance *c, const char *fn)
{
    char text[MSG_SIZE];
    gf_msg scratch = { text, sizeof text };
    txn_begin(c);
    if (model_prepare(c->m, &c->data, &scratch) == GF_OK && c->m->init_state) c->m->init_state(&c->data);
    c->m->outputs(&c->data);
    if (c->kind == GF_ME) c->m->me_eval(&c->data);
    gf_msg msg = { c->msg, sizeof c->msg };
    if (outputs_finite(c, &msg) != GF_OK) return txn_refuse(c, 0, fn, " with these parameters");
    return GF_STATUS_OK;
}

gf_status gf_get(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr, void *values, gf_ctype ctype,
                 gf_type type)
{
    if (!begin(c, GF_OP_GET, fn)) return GF_STATUS_ERROR;
    if (check_vrs(c, fn, vr, nvr, values, type) != GF_STATUS_OK) return GF_STATUS_ERROR;
    if (nvr == 0) return GF_STATUS_OK;
    if (c->sc.state == S_INIT && preview_outputs(c, fn) != GF_STATUS_OK) return GF_STATUS_ERROR;
    const gf_status fresh = me_refresh(c, fn);
    for (size_t i = 0; i < nvr; ++i) {
        const int independent = is_time(c, vr[i]) || c->m->vars[vr[i]].causality == GF_INDEPENDENT;
        store(values, ctype, i, independent ? c->data.time : c->data.val[vr[i]]);
    }
    return fresh;
}

/* In step mode new values must also be consistent as a whole (e.g. thermal interference): apply, prepare, and
 * roll back on failure. */
static gf_status apply_in_step_mode(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr,
                                    const void *values, gf_ctype ctype, gf_type type)
{
    const gf_model *m = c->m;
    txn_begin(c);
    for (size_t i = 0; i < nvr; ++i) c->data.val[vr[i]] = load(values, ctype, i, type);
    if (m->input_set)
        for (size_t i = 0; i < nvr; ++i)
            if (m->vars[vr[i]].causality == GF_INPUT) m->input_set(&c->data, vr[i]);
    gf_msg msg = { c->msg, sizeof c->msg };
    if (model_prepare(m, &c->data, &msg) != GF_OK) return txn_refuse(c, 1, fn, "; the value was not applied");
    m->outputs(&c->data);
    if (outputs_finite(c, &msg) != GF_OK) return txn_refuse(c, 1, fn, "; the value was not applied");
    return GF_STATUS_OK;
}

/* Model Exchange, Event or Continuous-Time Mode: apply, prepare (derived quantities such as b'), roll back on
 * failure; the model is evaluated again when a value is next read. */
static gf_status apply_in_me_mode(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr,
                                  const void *values, gf_ctype ctype, gf_type type)
{
    txn_begin(c);
    for (size_t i = 0; i < nvr; ++i) c->data.val[vr[i]] = load(values, ctype, i, type);
    gf_msg msg = { c->msg, sizeof c->msg };
    if (model_prepare(c->m, &c->data, &msg) != GF_OK) return txn_refuse(c, 1, fn, "; the value was not applied");
    c->me_stale = 1;
    return GF_STATUS_OK;
}

/* Continuous-Time Mode (Model Exchange): only continuous-time (Real) inputs change there. */
static gf_status continuous_only(gf_instance *c, const char *fn)
{
    return say(c, GF_STATUS_ERROR, "%s: not allowed in state '%s': only Real inputs change in continuous time", fn,
               state_name(c->sc.state));
}

gf_status gf_set(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr, const void *values,
                 gf_ctype ctype, gf_type type)
{
    if (!begin(c, GF_OP_SET, fn)) return GF_STATUS_ERROR;
    if (c->sc.state == S_CONT && type != GF_REAL) return continuous_only(c, fn);
    if (check_vrs(c, fn, vr, nvr, values, type) != GF_STATUS_OK) return GF_STATUS_ERROR;
    for (size_t i = 0; i < nvr; ++i)
        if (check_value(c, fn, vr[i], load(values, ctype, i, type)) != GF_STATUS_OK) return GF_STATUS_ERROR;
    if (c->sc.state == S_STEP) return apply_in_step_mode(c, fn, vr, nvr, values, ctype, type);
    if (c->sc.state & (S_EVT | S_CONT)) return apply_in_me_mode(c, fn, vr, nvr, values, ctype, type);
    for (size_t i = 0; i < nvr; ++i) {
        c->data.val[vr[i]] = load(values, ctype, i, type);
        if (c->m->tolerance_vr >= 0 && vr[i] == (unsigned)c->m->tolerance_vr) c->tol_source = TOL_USER;
    }
    return GF_STATUS_OK;
}

gf_status gf_no_variables(gf_instance *c, const char *fn, gf_op op, const char *type, const unsigned vr[],
                          size_t nvr)
{
    if (!begin(c, op, fn)) return GF_STATUS_ERROR;
    if (op == GF_OP_SET && c->sc.state == S_CONT) return continuous_only(c, fn);
    if (nvr == 0) return GF_STATUS_OK;
    if (c->version == GF_FMI2)
        return say(c, GF_STATUS_ERROR, "%s: this model has no %s variables", fn, type);
    return say(c, GF_STATUS_ERROR, "%s: value reference %u is not a %s variable (this model has Float64, Int32 and "
               "Boolean variables only)", fn, vr ? vr[0] : 0u, type);
}

/* ---- FMU state ------------------------------------------------------------------------ */

/* `p` as a state of instance c, or NULL (not a state, or another instance's). */
/* The live state of this instance that p is, or NULL. p is only compared, never read: a master that passes
 * anything else (another instance's state, a freed one, the state where the FMI function wants its address, as
 * fmusim 0.0.39's FMISaveFMUStateToFile does in fmi2FreeFMUstate) gets an error, not a crash. */
static Snapshot *own_state(const gf_instance *c, void *p)
{
    for (Snapshot *s = c->states; p && s; s = s->next)
        if ((void *)s == p) return s->tag == SNAPSHOT_TAG && s->owner == c ? s : NULL;
    return NULL;
}

/* A new FMU state of this instance, on its list of live states (NULL: out of memory). */
static Snapshot *new_snapshot(gf_instance *c, double *buf)
{
    Snapshot *s = buf ? (Snapshot *)mem_alloc(&c->host, 1, sizeof(Snapshot)) : NULL;
    if (!s) {
        mem_free(&c->host, buf);
        return NULL;
    }
    s->tag = SNAPSHOT_TAG;
    s->owner = c;
    s->buf = buf;
    s->next = c->states;
    c->states = s;
    return s;
}

/* A state holds values consistent with its time, states and inputs (Model Exchange evaluates lazily: the values
 * derived from a change not yet read are computed first, as restoring the state would compute them). */
static void snapshot_store(gf_instance *c, Snapshot *s)
{
    double ignored;
    me_evaluate(c, &ignored); /* not finite: the values are kept as they were */
    memcpy(s->buf, c->buf, buf_len(c->m) * sizeof(double));
    s->sc = c->sc;
    s->sc.time = c->data.time;
}

gf_status gf_get_fmu_state(gf_instance *c, const char *fn, void **state)
{
    if (!begin(c, GF_OP_FMU_STATE, fn)) return GF_STATUS_ERROR;
    if (!state) return say(c, GF_STATUS_ERROR, "%s: %s is NULL", fn, state_word(c));
    Snapshot *s = (Snapshot *)*state;
    if (s && !own_state(c, s))
        return say(c, GF_STATUS_ERROR, "%s: *%s is not a state of this instance", fn, state_word(c));
    if (!s) {
        s = new_snapshot(c, (double *)mem_alloc(&c->host, buf_len(c->m), sizeof(double)));
        if (!s) return say(c, GF_STATUS_ERROR, "%s: out of memory", fn);
    }
    snapshot_store(c, s);
    *state = s;
    return GF_STATUS_OK;
}

/* The state a restored FMU state puts the instance in: stepFailed returns to step mode (the master restores a
 * state to go on after a discarded step). */
static unsigned restored_state(unsigned s) { return s == S_FAIL ? S_STEP : s; }

gf_status gf_set_fmu_state(gf_instance *c, const char *fn, void *state)
{
    if (!begin(c, GF_OP_FMU_STATE, fn)) return GF_STATUS_ERROR;
    const Snapshot *s = own_state(c, state);
    if (!s) return say(c, GF_STATUS_ERROR, "%s: %s is not a state of this instance", fn, state_word(c));
    txn_begin(c);
    memcpy(c->buf, s->buf, buf_len(c->m) * sizeof(double));
    c->sc = s->sc;
    c->data.time = s->sc.time;
    c->sc.state = restored_state(s->sc.state);
    /* Derived data (the model's work memory) is not part of a state: prepare rebuilds it from the restored
     * values of a state past initialization; the outputs come from the state, never from the blob. */
    c->prepared = (c->sc.state & (S_STEP | S_TERM | S_EVT | S_CONT)) != 0;
    if (!c->prepared) return GF_STATUS_OK;
    gf_msg msg = { c->msg, sizeof c->msg };
    if (model_prepare(c->m, &c->data, &msg) != GF_OK) return txn_refuse(c, 1, fn, "; the state was not restored");
    if (c->kind == GF_ME) { /* the ME states are values of the table: evaluated when next read */
        c->me_stale = 1;
        return GF_STATUS_OK;
    }
    c->m->outputs(&c->data);
    if (outputs_finite(c, &msg) != GF_OK) return txn_refuse(c, 1, fn, "; the state was not restored");
    return GF_STATUS_OK;
}

gf_status gf_free_fmu_state(gf_instance *c, const char *fn, void **state)
{
    if (!begin(c, GF_OP_FMU_STATE, fn)) return GF_STATUS_ERROR;
    if (!state) return say(c, GF_STATUS_ERROR, "%s: %s is NULL", fn, state_word(c));
    if (!*state) return GF_STATUS_OK;
    Snapshot *s = own_state(c, *state);
    if (!s) return say(c, GF_STATUS_ERROR, "%s: *%s is not a state of this instance", fn, state_word(c));
    free_snapshot(c, s);
    *state = NULL;
    return GF_STATUS_OK;
}

gf_status gf_serialized_size(gf_instance *c, const char *fn, void *state, size_t *size)
{
    if (!begin(c, GF_OP_FMU_STATE, fn)) return GF_STATUS_ERROR;
    if (!own_state(c, state)) return say(c, GF_STATUS_ERROR, "%s: %s is not a state of this instance", fn,
                                         state_word(c));
    if (!size) return say(c, GF_STATUS_ERROR, "%s: size is NULL", fn);
    *size = gf_state_size((uint32_t)c->m->n_vars, (uint32_t)c->m->n_y, (uint32_t)c->m->n_d);
    return GF_STATUS_OK;
}

/* gf_state_view's nan_ok: an output that reads NaN when its computation is switched off. */
static int nan_when_off(const void *ctx, uint32_t i)
{
    const gf_model *m = (const gf_model *)ctx;
    return i < m->n_vars && (m->vars[i].flags & (GF_NAN_WHEN_OFF | GF_CS_ONLY)) && m->vars[i].causality == GF_OUTPUT;
}

/* The model's part of a state view: identity, releases and sizes; arrays in `buf`. */
static gf_state_view model_state_view(const gf_model *m, double *buf)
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
    v.val = buf;
    v.y = buf + m->n_vars;
    v.d = v.y + m->n_y;
    return v;
}

gf_status gf_serialize(gf_instance *c, const char *fn, void *state, unsigned char *bytes, size_t size)
{
    if (!begin(c, GF_OP_FMU_STATE, fn)) return GF_STATUS_ERROR;
    const Snapshot *s = own_state(c, state);
    if (!s) return say(c, GF_STATUS_ERROR, "%s: %s is not a state of this instance", fn, state_word(c));
    if (!bytes) return say(c, GF_STATUS_ERROR, "%s: serializedState is NULL", fn);
    gf_state_view v = model_state_view(c->m, s->buf);
    v.fmi_state = s->sc.state;
    v.stop_defined = (uint32_t)s->sc.stop_defined | ((uint32_t)s->sc.terminated << 1);
    v.time = s->sc.time;
    v.start_time = s->sc.start_time;
    v.stop_time = s->sc.stop_time;
    v.last_time = s->sc.last_time;
    gf_msg msg = { c->msg, sizeof c->msg };
    if (gf_state_encode(&v, bytes, size, &msg) != GF_OK) return say(c, GF_STATUS_ERROR, "%s: %s", fn, c->msg);
    return GF_STATUS_OK;
}

/* A state code is one state (a single bit of GF_ANY_STATE) of the instance's interface. */
static int check_state_code(uint32_t s, gf_kind kind, gf_msg *msg)
{
    if (s == 0 || (s & (s - 1)) != 0 || (s & ~(uint32_t)GF_ANY_STATE) != 0)
        return gf_msg_set(msg, GF_ERROR, "invalid FMI state code %u", (unsigned)s);
    const unsigned other = kind == GF_ME ? (S_STEP | S_FAIL) : (S_EVT | S_CONT);
    if (!(s & other)) return GF_OK;
    return gf_msg_set(msg, GF_ERROR, "a %s state (%s) cannot be restored in a %s instance",
                      kind == GF_ME ? "Co-Simulation" : "Model Exchange", state_name(s),
                      kind == GF_ME ? "Model Exchange" : "Co-Simulation");
}

/* A decoded state is well formed (magic, sizes, GUID, checksum, finite numbers); is it also admissible? Integer
 * and Boolean variables hold integers of their type, parameters and inputs lie in their declared ranges, and
 * the model accepts its discrete state. Derived values are recomputed by prepare when the state is set. */
static int check_restored(const gf_model *m, gf_kind kind, const gf_state_view *v, gf_msg *msg)
{
    if (check_state_code(v->fmi_state, kind, msg) != GF_OK) return GF_ERROR;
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

/* Decode `bytes` into a new buffer; NULL (with the reason in c->msg; *refused: decoded, but not admissible) when
 * it does not restore. */
static double *decode_state(gf_instance *c, const unsigned char *bytes, size_t size, scalars *sc, int *refused)
{
    const gf_model *m = c->m;
    gf_msg msg = { c->msg, sizeof c->msg };
    double *buf = (double *)mem_alloc(&c->host, buf_len(m), sizeof(double));
    *refused = 0;
    if (!buf) {
        gf_msg_set(&msg, GF_ERROR, "out of memory");
        return NULL;
    }
    for (size_t i = 0; i < m->n_vars; ++i) buf[i] = m->vars[i].start; /* what a blob of fewer variables lacks */
    gf_state_view v = model_state_view(m, buf);
    int rc = gf_state_decode(&v, bytes, size, &msg);
    if (rc == GF_OK && check_restored(m, c->kind, &v, &msg) != GF_OK) {
        *refused = 1;
        rc = GF_ERROR;
    }
    if (rc != GF_OK) {
        mem_free(&c->host, buf);
        return NULL;
    }
    sc->time = v.time;
    sc->start_time = v.start_time;
    sc->stop_time = v.stop_time;
    sc->last_time = v.last_time;
    sc->stop_defined = (int)(v.stop_defined & 1u);
    sc->terminated = (int)((v.stop_defined >> 1) & 1u);
    sc->state = v.fmi_state;
    return buf;
}

gf_status gf_deserialize(gf_instance *c, const char *fn, const unsigned char *bytes, size_t size, void **state)
{
    if (!begin(c, GF_OP_FMU_STATE, fn)) return GF_STATUS_ERROR;
    if (!state) return say(c, GF_STATUS_ERROR, "%s: %s is NULL", fn, state_word(c));
    Snapshot *s = (Snapshot *)*state;
    if (s && !own_state(c, s))
        return say(c, GF_STATUS_ERROR, "%s: *%s is not a state of this instance", fn, state_word(c));
    scalars sc;
    int refused;
    double *buf = decode_state(c, bytes, size, &sc, &refused);
    if (!buf)
        return say(c, GF_STATUS_ERROR, "%s: %s%s", fn, refused ? "serialized FMU state refused: " : "", c->msg);
    if (!s) {
        s = new_snapshot(c, buf);
        if (!s) return say(c, GF_STATUS_ERROR, "%s: out of memory", fn);
    } else {
        mem_free(&c->host, s->buf);
        s->buf = buf;
    }
    s->sc = sc;
    *state = s;
    return GF_STATUS_OK;
}

/* ---- derivatives ---------------------------------------------------------------------- */

/* Each (vr, order, value): a Real input, an order >= 1, a finite value. */
static gf_status check_input_derivatives(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr,
                                         const int order[], const double value[])
{
    const gf_model *m = c->m;
    for (size_t i = 0; i < nvr; ++i) {
        if (vr[i] >= m->n_vars || m->vars[vr[i]].causality != GF_INPUT || m->vars[vr[i]].type != GF_REAL)
            return say(c, GF_STATUS_ERROR, "%s: value reference %u is not a Real input", fn, vr[i]);
        const char *name = m->vars[vr[i]].name;
        if (order[i] < 1)
            return say(c, GF_STATUS_ERROR, "%s: order %d of %s is invalid: it must be >= 1", fn, order[i], name);
        if (!isfinite(value[i]))
            return say(c, GF_STATUS_ERROR, "%s: derivative %d of %s = %g is invalid: values must be finite", fn,
                       order[i], name, value[i]);
    }
    return GF_STATUS_OK;
}

gf_status gf_set_input_derivatives(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr,
                                   const int order[], const double value[])
{
    if (!begin(c, GF_OP_SET_INPUT_DERIVATIVES, fn)) return GF_STATUS_ERROR;
    if (nvr == 0) return GF_STATUS_OK;
    const gf_model *m = c->m;
    if (!m->set_input_derivative)
        return say(c, GF_STATUS_ERROR, "%s: inputs are not interpolated (canInterpolateInputs = false)", fn);
    if (!vr || !order || !value)
        return say(c, GF_STATUS_ERROR, "%s: %s is NULL with nvr = %zu", fn, !vr ? "vr" : !order ? "order" : "value",
                   nvr);
    if (check_input_derivatives(c, fn, vr, nvr, order, value) != GF_STATUS_OK) return GF_STATUS_ERROR;
    txn_begin(c); /* all or nothing */
    gf_msg msg = { c->msg, sizeof c->msg };
    for (size_t i = 0; i < nvr; ++i)
        if (m->set_input_derivative(&c->data, vr[i], order[i], value[i], &msg) != GF_OK)
            return txn_refuse(c, 0, fn, "; no derivative was applied");
    return GF_STATUS_OK;
}

gf_status gf_get_output_derivatives(gf_instance *c, const char *fn, size_t nvr)
{
    if (!begin(c, GF_OP_GET_OUTPUT_DERIVATIVES, fn)) return GF_STATUS_ERROR;
    if (nvr == 0) return GF_STATUS_OK;
    return say(c, GF_STATUS_ERROR, "%s: not provided (maxOutputDerivativeOrder = 0)", fn);
}

/* ---- stepping ---------------------------------------------------------------------------- */

/* After a doStep: 1 and "output NAME = VALUE" or "internal state value K = VALUE" in text when something is not
 * finite, else 0. */
static int nonfinite_after_step(const gf_instance *c, char *text, size_t size)
{
    const long bad = nonfinite_output(c);
    if (bad >= 0) {
        snprintf(text, size, "%s %s = %g", c->m->vars[bad].causality == GF_LOCAL ? "variable" : "output",
                 c->m->vars[bad].name, c->data.val[bad]);
        return 1;
    }
    const long k = nonfinite_state(c);
    if (k >= 0) snprintf(text, size, "internal state value %ld = %g", k, c->data.y[k]);
    return k >= 0;
}

/* The arguments of a doStep: finite, a positive step from the FMU's time, not past the stop time. Masters
 * compute communication points as t0 + n*h: rounding is accepted (relative to the time, not to the step size). */
static gf_status check_step(gf_instance *c, const char *fn, double cp, double h)
{
    const double t = c->data.time;
    if (!isfinite(cp)) return say(c, GF_STATUS_ERROR, "%s: currentCommunicationPoint = %g is not finite", fn, cp);
    if (!isfinite(h) || !(h > 0.0))
        return say(c, GF_STATUS_ERROR, "%s: communicationStepSize = %g is invalid: it must be finite and > 0", fn, h);
    const double tol = 1e3 * DBL_EPSILON * fmax(fabs(t), 1.0);
    if (fabs(cp - t) > tol)
        return say(c, GF_STATUS_ERROR, "%s: currentCommunicationPoint = %.17g does not match the FMU time %.17g", fn,
                   cp, t);
    if (!isfinite(cp + h))
        return say(c, GF_STATUS_ERROR, "%s: the step to currentCommunicationPoint + communicationStepSize = %.17g + "
                   "%.17g overflows", fn, cp, h);
    if (c->sc.stop_defined && cp + h > c->sc.stop_time + tol)
        return say(c, GF_STATUS_ERROR, "%s: step to %.17g passes stopTime = %.17g", fn, cp + h, c->sc.stop_time);
    return GF_STATUS_OK;
}

/* A step that ended early: at the work limit (GF_INCOMPLETE; FMI 3.0 with earlyReturnAllowed: OK and
 * earlyReturn) or because the model ended the simulation (GF_DISCARD). Either way the time reached is kept. */
static gf_status step_ended_early(gf_instance *c, const char *fn, int res, gf_step_info *info)
{
    if (res == GF_INCOMPLETE && c->early_return) {
        info->early_return = 1;
        if (c->logging) say(c, GF_STATUS_OK, "%s: returned early: %s", fn, c->msg);
        return GF_STATUS_OK;
    }
    if (res == GF_DISCARD) {
        c->sc.terminated = 1;
        info->terminate = 1;
    }
    c->sc.state = S_FAIL;
    return say(c, GF_STATUS_DISCARD, "%s: %s", fn, c->msg);
}

gf_status gf_do_step(gf_instance *c, const char *fn, double current, double h, gf_step_info *info)
{
    memset(info, 0, sizeof *info);
    if (!begin(c, GF_OP_DO_STEP, fn)) return GF_STATUS_ERROR;
    if (check_step(c, fn, current, h) != GF_STATUS_OK) return GF_STATUS_ERROR;
    const double t = c->data.time, t_end = current + h;
    info->last_time = c->sc.last_time;
    txn_begin(c);
    c->data.time = current; /* adopt the master's time, so that the two never drift apart */
    gf_msg msg = { c->msg, sizeof c->msg };
    /* a step too short to move the time has nothing to integrate: the outputs at the adopted time */
    const int res = t_end == current ? GF_OK : c->m->do_step(&c->data, t_end, &msg);
    c->sc.last_time = c->data.time;
    c->m->outputs(&c->data);
    char text[MSG_SIZE];
    if (res == GF_ERROR) return txn_refuse(c, 0, fn, "");
    if (nonfinite_after_step(c, text, sizeof text)) {
        const double reached = c->data.time;
        txn_rollback(c, 0); /* the step is not taken */
        return say(c, GF_STATUS_ERROR, "%s: %s is not finite at t = %.17g; the step from %.17g was not taken", fn,
                   text, reached, t);
    }
    if (res == GF_OK) {
        c->data.time = t_end;
        c->sc.last_time = t_end;
    }
    info->last_time = c->sc.last_time;
    return res == GF_OK ? GF_STATUS_OK : step_ended_early(c, fn, res, info);
}

gf_status gf_status_query(gf_instance *c, const char *fn, const void *value)
{
    if (!begin(c, GF_OP_STATUS, fn)) return GF_STATUS_ERROR;
    if (!value) return say(c, GF_STATUS_ERROR, "%s: value is NULL", fn);
    return GF_STATUS_OK;
}

/* ---- Model Exchange -------------------------------------------------------------------------- */

gf_status gf_enter_event_mode(gf_instance *c, const char *fn)
{
    if (!begin(c, GF_OP_ENTER_EVENT_MODE, fn)) return GF_STATUS_ERROR;
    c->sc.state = S_EVT;
    return GF_STATUS_OK;
}

/* The models have no discrete states: an event (a contact switching) changes nothing but the region the
 * continuous law is evaluated in, which follows the states. One iteration, nothing changed, no time event. */
gf_status gf_update_discrete_states(gf_instance *c, const char *fn, gf_event_info *info)
{
    if (!begin(c, GF_OP_UPDATE_DISCRETE_STATES, fn)) return GF_STATUS_ERROR;
    if (!info) return say(c, GF_STATUS_ERROR, "%s: the event information is NULL", fn);
    memset(info, 0, sizeof *info);
    return me_refresh(c, fn);
}

gf_status gf_enter_continuous_time_mode(gf_instance *c, const char *fn)
{
    if (!begin(c, GF_OP_ENTER_CONTINUOUS_TIME_MODE, fn)) return GF_STATUS_ERROR;
    c->sc.state = S_CONT;
    return GF_STATUS_OK;
}

gf_status gf_completed_integrator_step(gf_instance *c, const char *fn, int *enter_event_mode, int *terminate)
{
    if (!begin(c, GF_OP_COMPLETED_INTEGRATOR_STEP, fn)) return GF_STATUS_ERROR;
    if (!enter_event_mode || !terminate)
        return say(c, GF_STATUS_ERROR, "%s: %s is NULL", fn, !enter_event_mode ? "enterEventMode" : "terminateSimulation");
    *enter_event_mode = 0; /* no step events: every switching is an event indicator's zero */
    *terminate = 0;
    c->sc.last_time = c->data.time;
    return me_refresh(c, fn);
}

gf_status gf_set_time(gf_instance *c, const char *fn, double time)
{
    if (!begin(c, GF_OP_SET_TIME, fn)) return GF_STATUS_ERROR;
    if (!isfinite(time)) return say(c, GF_STATUS_ERROR, "%s: time = %g is not finite", fn, time);
    c->data.time = time;
    c->me_stale = 1;
    return GF_STATUS_OK;
}

/* n is the model's number of `what` (continuous states or event indicators), and the array is there. */
static gf_status check_me_array(gf_instance *c, const char *fn, const void *values, size_t n, size_t expected,
                                const char *what)
{
    if (n != expected)
        return say(c, GF_STATUS_ERROR, "%s: n = %zu, but %s has %zu %s", fn, n, c->m->model_identifier, expected,
                   what);
    if (n > 0 && !values) return say(c, GF_STATUS_ERROR, "%s: the array of %s is NULL with n = %zu", fn, what, n);
    return GF_STATUS_OK;
}

gf_status gf_set_continuous_states(gf_instance *c, const char *fn, const double x[], size_t nx)
{
    if (!begin(c, GF_OP_SET_CONTINUOUS_STATES, fn)) return GF_STATUS_ERROR;
    const gf_model *m = c->m;
    if (check_me_array(c, fn, x, nx, m->n_x, "continuous states") != GF_STATUS_OK) return GF_STATUS_ERROR;
    for (size_t i = 0; i < nx; ++i)
        if (!isfinite(x[i]))
            return say(c, GF_STATUS_ERROR, "%s: %s = %g is invalid: states must be finite", fn,
                       m->vars[m->x_vr[i]].name, x[i]);
    for (size_t i = 0; i < nx; ++i) c->data.val[m->x_vr[i]] = x[i];
    c->me_stale = 1;
    return GF_STATUS_OK;
}

gf_status gf_get_continuous(gf_instance *c, const char *fn, gf_me_array what, double values[], size_t n)
{
    const gf_model *m = c->m;
    const gf_op op = what == GF_ME_NOMINALS ? GF_OP_GET_NOMINALS
                   : what == GF_ME_DERIVATIVES ? GF_OP_GET_DERIVATIVES : GF_OP_GET_CONTINUOUS;
    if (!begin(c, op, fn)) return GF_STATUS_ERROR;
    const int indicators = what == GF_ME_EVENT_INDICATORS;
    if (check_me_array(c, fn, values, n, indicators ? m->n_z : m->n_x,
                       indicators ? "event indicators" : "continuous states") != GF_STATUS_OK)
        return GF_STATUS_ERROR;
    if (what == GF_ME_NOMINALS) {
        for (size_t i = 0; i < n; ++i) values[i] = 1.0;
        return GF_STATUS_OK;
    }
    if (n == 0) return GF_STATUS_OK;
    if (c->sc.state == S_INIT && preview_outputs(c, fn) != GF_STATUS_OK) return GF_STATUS_ERROR;
    const gf_status fresh = me_refresh(c, fn);
    const size_t *vr = what == GF_ME_DERIVATIVES ? m->dx_vr : indicators ? m->z_vr : m->x_vr;
    for (size_t i = 0; i < n; ++i) values[i] = c->data.val[vr[i]];
    return fresh;
}

gf_status gf_get_number_of(gf_instance *c, const char *fn, int states, size_t *n)
{
    if (!begin(c, GF_OP_GET_NUMBER_OF, fn)) return GF_STATUS_ERROR;
    if (!n) return say(c, GF_STATUS_ERROR, "%s: the result pointer is NULL", fn);
    *n = states ? c->m->n_x : c->m->n_z;
    return GF_STATUS_OK;
}

/* Is vr one of the n value references in list? */
static int listed(const size_t *list, size_t n, size_t vr)
{
    for (size_t i = 0; i < n; ++i)
        if (list[i] == vr) return 1;
    return 0;
}

/* Every unknown a derivative, an event indicator or an output, every known a state or an input. */
static gf_status check_sensitivity_vrs(gf_instance *c, const char *fn, const unsigned unknowns[], size_t nu,
                                       const unsigned knowns[], size_t nk)
{
    const gf_model *m = c->m;
    for (size_t i = 0; i < nu; ++i) {
        const int ok = unknowns[i] < m->n_vars && (listed(m->dx_vr, m->n_x, unknowns[i])
                                                   || listed(m->z_vr, m->n_z, unknowns[i])
                                                   || m->vars[unknowns[i]].causality == GF_OUTPUT);
        if (!ok)
            return say(c, GF_STATUS_ERROR, "%s: unknown %u is not a state derivative, an event indicator or an output",
                       fn, unknowns[i]);
    }
    for (size_t j = 0; j < nk; ++j) {
        const int ok = knowns[j] < m->n_vars && (listed(m->x_vr, m->n_x, knowns[j])
                                                 || m->vars[knowns[j]].causality == GF_INPUT);
        if (!ok) return say(c, GF_STATUS_ERROR, "%s: known %u is not a continuous state or an input", fn, knowns[j]);
    }
    return GF_STATUS_OK;
}

gf_status gf_directional_derivative(gf_instance *c, const char *fn, const unsigned unknowns[], size_t n_unknowns,
                                    const unsigned knowns[], size_t n_knowns, const double seed[],
                                    double sensitivity[])
{
    if (!begin(c, GF_OP_DIRECTIONAL_DERIVATIVE, fn)) return GF_STATUS_ERROR;
    if (c->kind != GF_ME)
        return say(c, GF_STATUS_ERROR, "%s: not provided in Co-Simulation (providesDirectionalDerivative = false)",
                   fn);
    if ((n_unknowns && (!unknowns || !sensitivity)) || (n_knowns && (!knowns || !seed)))
        return say(c, GF_STATUS_ERROR, "%s: an argument array is NULL", fn);
    if (check_sensitivity_vrs(c, fn, unknowns, n_unknowns, knowns, n_knowns) != GF_STATUS_OK) return GF_STATUS_ERROR;
    if (c->sc.state == S_INIT && preview_outputs(c, fn) != GF_STATUS_OK) return GF_STATUS_ERROR;
    const gf_status fresh = me_refresh(c, fn);
    for (size_t i = 0; i < n_unknowns; ++i) {
        double sum = 0.0;
        for (size_t j = 0; j < n_knowns; ++j) {
            const double d = unknowns[i] == knowns[j] ? 1.0 : c->m->partial(&c->data, unknowns[i], knowns[j]);
            sum += d * seed[j];
        }
        sensitivity[i] = sum;
    }
    return fresh;
}

double gf_last_time(const gf_instance *c) { return c->sc.last_time; }
int gf_terminated(const gf_instance *c) { return c->sc.terminated; }
unsigned gf_state_of(const gf_instance *c) { return c->sc.state; }

/*
 * instance.h -- the version-neutral instance core under fmi2_layer.c and fmi3_layer.c.
 *
 * The core owns everything an FMI instance is, whatever the standard's spelling: its memory, the state
 * machine (one mask table: which operation is allowed in which state, per FMI version), argument and range
 * checks, get/set by value reference, doStep, FMU states and their serialization, and the messages. The two
 * layers only translate their standard's signatures and status codes onto these functions; each passes the
 * name of the FMI function the master called (`fn`), which every message of the call starts with.
 *
 * Errors are the standards' errors: a refused call changes nothing (one transaction mechanism saves what a
 * call may change and rolls it back on every rejecting path), answers GF_STATUS_ERROR, and puts the instance
 * in the error state. There the values stay readable; reset, freeing the instance and restoring an FMU state
 * recover. A doStep that ends early with fmi2Discard / fmi3Discard leaves the instance in the step-failed
 * state (FMI 2.0 stepFailed; FMI 3.0's step discarded), from which terminate, reset or restoring an FMU state
 * (which returns it to step mode) continue.
 */
#ifndef GEARFMU_INSTANCE_H
#define GEARFMU_INSTANCE_H

#include <stddef.h>

#include "model.h"

/* Status codes: the same numbers as fmi2Status and fmi3Status (OK, Warning, Discard, Error, Fatal). */
typedef enum {
    GF_STATUS_OK = 0,
    GF_STATUS_WARNING = 1,
    GF_STATUS_DISCARD = 2,
    GF_STATUS_ERROR = 3,
    GF_STATUS_FATAL = 4
} gf_status;

/* The FMI version an instance answers to (messages, masks, the FMI 3.0 independent variable). */
typedef enum { GF_FMI2 = 2, GF_FMI3 = 3 } gf_fmi_version;

/* The instance states (bits, so that a mask is a set of states). */
enum {
    GF_STATE_INSTANTIATED = 1u << 0,
    GF_STATE_INITIALIZATION = 1u << 1,
    GF_STATE_STEP = 1u << 2,        /* FMI 2.0 stepComplete, FMI 3.0 Step Mode */
    GF_STATE_TERMINATED = 1u << 3,
    GF_STATE_ERROR = 1u << 4,
    GF_STATE_STEP_FAILED = 1u << 5, /* FMI 2.0 stepFailed, FMI 3.0 after fmi3DoStep returned fmi3Discard */
    GF_STATE_EVENT = 1u << 6,       /* Model Exchange: Event Mode */
    GF_STATE_CONTINUOUS = 1u << 7   /* Model Exchange: Continuous-Time Mode */
};
/* (The codes are those of the serialized FMU state, format version 2: blobs of earlier releases restore.) */
#define GF_ANY_STATE (GF_STATE_INSTANTIATED | GF_STATE_INITIALIZATION | GF_STATE_STEP | GF_STATE_STEP_FAILED \
                      | GF_STATE_TERMINATED | GF_STATE_ERROR | GF_STATE_EVENT | GF_STATE_CONTINUOUS)

/* The interface an instance was instantiated for. */
typedef enum { GF_CS = 0, GF_ME = 1 } gf_kind;

/* The operations of the mask table (instance.c): one row each, with its allowed states per FMI version. */
typedef enum {
    GF_OP_SET_DEBUG_LOGGING,
    GF_OP_RESET,
    GF_OP_SETUP_EXPERIMENT,
    GF_OP_ENTER_INITIALIZATION,
    GF_OP_EXIT_INITIALIZATION,
    GF_OP_TERMINATE,
    GF_OP_GET,
    GF_OP_SET,
    GF_OP_FMU_STATE,            /* get, set, free, size, serialize, deserialize */
    GF_OP_DIRECTIONAL_DERIVATIVE,
    GF_OP_SET_INPUT_DERIVATIVES,
    GF_OP_GET_OUTPUT_DERIVATIVES,
    GF_OP_DO_STEP,
    GF_OP_STATUS,               /* FMI 2.0 fmi2Get*Status */
    GF_OP_ENTER_EVENT_MODE,     /* Model Exchange from here on */
    GF_OP_UPDATE_DISCRETE_STATES,
    GF_OP_ENTER_CONTINUOUS_TIME_MODE,
    GF_OP_COMPLETED_INTEGRATOR_STEP,
    GF_OP_SET_TIME,
    GF_OP_SET_CONTINUOUS_STATES,
    GF_OP_GET_CONTINUOUS,       /* event indicators, continuous states */
    GF_OP_GET_DERIVATIVES,
    GF_OP_GET_NOMINALS,
    GF_OP_GET_NUMBER_OF,        /* FMI 3.0 fmi3GetNumberOf{ContinuousStates,EventIndicators} */
    GF_OP_NEVER,                /* functions of interfaces and modes these FMUs do not provide */
    GF_OP_COUNT
} gf_op;

/* How a layer's value array holds its elements. */
typedef enum { GF_C_DOUBLE, GF_C_INT, GF_C_BOOL } gf_ctype;

typedef struct gf_host gf_host;

/* The layer's message sink: forwards one finished message (no '%' in it) to the master's logger. */
typedef void (*gf_emit)(const gf_host *host, const char *instance_name, gf_status status, const char *category,
                        const char *message);

/* What the master gave at instantiation. `logger` is the master's callback in the layer's own type, cast to
 * a generic function pointer (the layer's `emit` casts it back); `alloc`/`release` NULL: calloc and free. */
struct gf_host {
    gf_emit emit;
    void (*logger)(void);
    void *env;
    void *(*alloc)(size_t n, size_t size);
    void (*release)(void *p);
};

typedef struct gf_instance gf_instance;

/* What a doStep reports beside its status. */
typedef struct {
    int early_return;      /* FMI 3.0: stopped at its work limit with fmi3OK (earlyReturnAllowed) */
    int terminate;         /* the model ended the simulation (unbounded motion) */
    double last_time;      /* the time reached */
} gf_step_info;

/* ---- lifecycle ---- */

/* A new instance of the linked model, or NULL (with a message through host when it can). `token`: the GUID or
 * instantiation token the master read; `early_return`: FMI 3.0 earlyReturnAllowed; `kind`: Co-Simulation or
 * Model Exchange (refused for a model without a Model Exchange interface). */
gf_instance *gf_instantiate(gf_fmi_version version, gf_kind kind, const char *fn, const char *name,
                            const char *token, const gf_host *host, int logging, int early_return);
/* The instance behind a layer's handle, or NULL when it is not one (checked by tag). */
gf_instance *gf_instance_of(void *handle);
void gf_free_instance(gf_instance *c);

/* A function this FMU does not provide (or not with these arguments): the state check of `op`, then the
 * message "fn: text", GF_STATUS_ERROR and the error state. */
gf_status gf_not_provided(gf_instance *c, gf_op op, const char *fn, const char *text);
/* A message "fn: text" with `status` (GF_STATUS_ERROR also enters the error state); returns `status`. */
gf_status gf_report(gf_instance *c, gf_status status, const char *fn, const char *text);

gf_status gf_set_debug_logging(gf_instance *c, const char *fn, int on, size_t n_categories, const void *categories);
gf_status gf_setup_experiment(gf_instance *c, const char *fn, int tolerance_defined, double tolerance,
                              double start_time, int stop_defined, double stop_time);
gf_status gf_enter_initialization(gf_instance *c, const char *fn);
gf_status gf_exit_initialization(gf_instance *c, const char *fn);
gf_status gf_terminate(gf_instance *c, const char *fn);
gf_status gf_reset(gf_instance *c, const char *fn);

/* ---- values: `values` holds nvr elements of `ctype`; `type` is the FMI type the function names ---- */

gf_status gf_get(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr, void *values, gf_ctype ctype,
                 gf_type type);
gf_status gf_set(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr, const void *values,
                 gf_ctype ctype, gf_type type);
/* A type no variable has (String, Binary, Clock, the other FMI 3.0 integers): refused unless nvr == 0. */
gf_status gf_no_variables(gf_instance *c, const char *fn, gf_op op, const char *type, const unsigned vr[],
                          size_t nvr);

/* ---- FMU state ---- */

gf_status gf_get_fmu_state(gf_instance *c, const char *fn, void **state);
gf_status gf_set_fmu_state(gf_instance *c, const char *fn, void *state);
gf_status gf_free_fmu_state(gf_instance *c, const char *fn, void **state);
gf_status gf_serialized_size(gf_instance *c, const char *fn, void *state, size_t *size);
gf_status gf_serialize(gf_instance *c, const char *fn, void *state, unsigned char *bytes, size_t size);
gf_status gf_deserialize(gf_instance *c, const char *fn, const unsigned char *bytes, size_t size, void **state);

/* ---- derivatives ---- */

gf_status gf_set_input_derivatives(gf_instance *c, const char *fn, const unsigned vr[], size_t nvr,
                                   const int order[], const double value[]);
/* Output derivatives are not provided: OK for nvr == 0 in the states that allow the call. */
gf_status gf_get_output_derivatives(gf_instance *c, const char *fn, size_t nvr);

/* ---- stepping and status ---- */

gf_status gf_do_step(gf_instance *c, const char *fn, double current, double h, gf_step_info *info);
/* The FMI 2.0 status queries: their state check, then these values. */
gf_status gf_status_query(gf_instance *c, const char *fn, const void *value);
double gf_last_time(const gf_instance *c);
int gf_terminated(const gf_instance *c);

/* ---- Model Exchange ---- */

/* What an event iteration reports (fmi2EventInfo, fmi3UpdateDiscreteStates' out arguments). */
typedef struct {
    int new_discrete_states_needed, terminate, nominals_changed, values_changed, next_time_defined;
    double next_time;
} gf_event_info;

gf_status gf_enter_event_mode(gf_instance *c, const char *fn);
gf_status gf_update_discrete_states(gf_instance *c, const char *fn, gf_event_info *info);
gf_status gf_enter_continuous_time_mode(gf_instance *c, const char *fn);
gf_status gf_completed_integrator_step(gf_instance *c, const char *fn, int *enter_event_mode, int *terminate);
gf_status gf_set_time(gf_instance *c, const char *fn, double time);
gf_status gf_set_continuous_states(gf_instance *c, const char *fn, const double x[], size_t nx);
/* `what`: the derivatives, the event indicators or the continuous states, n of them. */
typedef enum { GF_ME_DERIVATIVES, GF_ME_EVENT_INDICATORS, GF_ME_STATES, GF_ME_NOMINALS } gf_me_array;
gf_status gf_get_continuous(gf_instance *c, const char *fn, gf_me_array what, double values[], size_t n);
/* FMI 3.0: the number of continuous states (`states` nonzero) or of event indicators. */
gf_status gf_get_number_of(gf_instance *c, const char *fn, int states, size_t *n);
/* d(unknowns)/d(knowns) * seed: unknowns derivatives or outputs, knowns states or inputs (Model Exchange). */
gf_status gf_directional_derivative(gf_instance *c, const char *fn, const unsigned unknowns[], size_t n_unknowns,
                                    const unsigned knowns[], size_t n_knowns, const double seed[],
                                    double sensitivity[]);

/* For tests and the fuzzer: the instance's state (a GF_STATE_* bit). */
unsigned gf_state_of(const gf_instance *c);

#endif /* GEARFMU_INSTANCE_H */

/*
 * model.h -- the contract between the generic FMI 2.0 layer (fmi2_layer.c)
 * and one model (e.g. spur_gear_mesh.c).
 *
 * A model is a constant table (gf_model): its variables, the sizes of its
 * state arrays and a handful of callbacks. The FMI layer owns every
 * instance's memory, the FMI state machine, get/set by value reference and
 * FMU-state serialization; the model owns the physics. The value reference
 * of a variable is its index in the variable table.
 */
#ifndef GEARFMU_MODEL_H
#define GEARFMU_MODEL_H

#include <stddef.h>

#include "gf_common.h"

typedef enum { GF_REAL, GF_INTEGER, GF_BOOLEAN } gf_type;

typedef enum {
    GF_INDEPENDENT,
    GF_PARAMETER,
    GF_CALCULATED_PARAMETER,
    GF_INPUT,
    GF_OUTPUT,
    GF_LOCAL
} gf_causality;

typedef enum { GF_CONSTANT, GF_FIXED, GF_TUNABLE, GF_DISCRETE, GF_CONTINUOUS } gf_variability;

typedef struct {
    const char *name;
    gf_type type;
    gf_causality causality;
    gf_variability variability;
    double start;             /* start value (also the value after fmi2Reset) */
    const char *unit;         /* NULL: no unit */
    const char *display_unit; /* NULL: same as unit */
    const char *description;
} gf_variable;

typedef struct {
    const char *name;         /* e.g. "mm" */
    double factor;            /* value in SI = factor * value + offset */
    double offset;
    int m, kg, s, K, rad;     /* SI base unit exponents */
} gf_unit;

typedef struct {
    const char *name;         /* display unit name, e.g. "deg" */
    const char *unit;         /* the unit it displays, e.g. "rad" */
    double factor;            /* display = factor * value + offset */
    double offset;
} gf_display_unit;

/* Per-instance data handed to every callback. All arrays are owned by the FMI
 * layer; val, y and d are serialized with the FMU state, scratch is not. */
typedef struct {
    double *val;      /* variable values indexed by value reference */
    double *y;        /* continuous state (n_y doubles) */
    double *d;        /* discrete and integrator state (n_d doubles) */
    double time;      /* current (communication-point) time */
} gf_data;

typedef struct gf_model {
    const char *model_name;
    const char *model_identifier;
    const char *guid;
    const char *description;
    const char *version;

    const gf_variable *vars;
    size_t n_vars;
    const gf_unit *units;
    size_t n_units;
    const gf_display_unit *display_units;
    size_t n_display_units;

    size_t n_y;       /* continuous state size */
    size_t n_d;       /* discrete state size */

    /* Range check of one value about to be set (NaN/Inf are refused by the
     * FMI layer before this is called). Returns GF_OK or GF_ERROR. */
    int (*check_value)(unsigned vr, double value, gf_msg *msg);

    /* Compute derived quantities from parameters and inputs and check their
     * combination (e.g. thermal interference). Called at exit of
     * initialization mode, after an input changes in step mode and after an
     * FMU state is restored. Returns GF_OK or GF_ERROR. */
    int (*prepare)(gf_data *data, gf_msg *msg);

    /* Set the continuous and discrete state from the start parameters.
     * Called once at exit of initialization mode, after prepare. */
    void (*init_state)(gf_data *data);

    /* Integrate from data->time to t_end. On GF_OK data->time == t_end; on
     * GF_DISCARD data->time is the last time reached. */
    int (*do_step)(gf_data *data, double t_end, gf_msg *msg);

    /* Update the output variables in data->val from the state. */
    void (*outputs)(gf_data *data);
} gf_model;

/* Each FMU links exactly one model, which provides this function. */
const gf_model *gf_model_definition(void);

#endif /* GEARFMU_MODEL_H */

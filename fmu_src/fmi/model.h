/*
 * model.h -- the contract between the instance core (instance.c, under the FMI 2.0 and 3.0 layers)
 * and one model (e.g. models/SpurGearMesh/spur_gear_mesh.c).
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

#include "fmu_state.h"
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

/* Flags of a variable. The GF_*_EXCL bits make a bound strict; the GF_ROLE_*
 * bits tell analysis tools what a variable means (they are written into
 * modelDescription.xml as a gearfmu vendor annotation, so that Python reads
 * them from the model description instead of spelling variable names). Where
 * a role has several variables (the state), their order is the table order. */
enum {
    GF_MIN_EXCL = 1u << 0,           /* the value must be > min (else >= min) */
    GF_MAX_EXCL = 1u << 1,           /* the value must be < max (else <= max) */
    GF_ROLE_STATE = 1u << 2,         /* output: a component of the dynamic state */
    GF_ROLE_INITIAL_STATE = 1u << 3, /* parameter: the start value of the state component of the same rank */
    GF_ROLE_EXPONENT = 1u << 4,      /* output: accumulated ln stretch of a tangent vector */
    GF_ROLE_CONTACT = 1u << 5,       /* output: contact region (+1 drive, 0 free, -1 back) */
    GF_ROLE_FORCE = 1u << 6,         /* output: the mesh force */
    GF_ROLE_CLEARANCE = 1u << 7,     /* output: the effective half backlash b' */
    GF_ROLE_FREQUENCY = 1u << 8,     /* parameter: the forcing frequency w (forcing period 2 pi / w) */
    GF_ROLE_TEMPERATURE = 1u << 9,   /* input: the temperature rise */
    GF_ROLE_KEY = 1u << 10,          /* parameter or input: named in figure titles */
    GF_ROLE_STM = 1u << 11,          /* output: state-transition matrix of the last doStep, row-major */
    GF_ROLE_EXTREMES = 1u << 12,     /* output: min and max of the first state component over the last doStep */
    GF_ROLE_TANGENTS = 1u << 13,     /* parameter: what is integrated beside the state (0 nothing, 1 the Lyapunov
                                        vectors, 2 also the state-transition matrix and the extremes) */
    GF_NAN_WHEN_OFF = 1u << 14,      /* output: reads NaN where the tangents parameter left it out (exempt from the
                                        non-finite checks of outputs and of serialized states) */
    GF_CS_ONLY = 1u << 15,           /* output: computed by the FMU's own integration only (Lyapunov sums, the
                                        state-transition matrix, extremes, counters): NaN under Model Exchange,
                                        exempt there from the non-finite checks */
    GF_ROLE_DAMPING = 1u << 16       /* parameter: the damping ratio zeta whose time 1 / zeta sets how fast a
                                        transient decays (x'' + 2 zeta x' + ...: as e^(-zeta t)) */
};

typedef struct {
    const char *name;
    gf_type type;
    gf_causality causality;
    gf_variability variability;
    double start;             /* start value (also the value after fmi2Reset) */
    const char *unit;         /* NULL: no unit */
    const char *display_unit; /* NULL: same as unit */
    const char *description;
    double min, max;          /* admissible range of a parameter or input (-INFINITY/INFINITY: none);
                                 checked by the FMI layer, written as min/max into modelDescription.xml */
    unsigned flags;           /* GF_MIN_EXCL, GF_MAX_EXCL, GF_ROLE_* */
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
 * layer; val, y and d are serialized with the FMU state, work is not. */
typedef struct {
    double *val;      /* variable values indexed by value reference */
    double *y;        /* continuous state (n_y doubles) */
    double *d;        /* discrete and integrator state (n_d doubles) */
    double time;      /* current (communication-point) time */
    void *work;       /* work_size zeroed bytes for derived data (e.g. integrator tables): never
                         serialized, so whatever lives here must be rebuilt by prepare from val */
} gf_data;

/* What an output depends on, for <ModelStructure> in modelDescription.xml: space-separated variable
 * names. `inputs`: the inputs it reads directly in step mode (direct feedthrough; a state output reads
 * none). `initial`: the parameters and inputs its value after initialization is computed from. An
 * output without an entry depends on nothing (a counter, an accumulated exponent). */
typedef struct {
    const char *output;
    const char *inputs;
    const char *initial;
} gf_dependency;

/* The default experiment a tool uses without options (modelDescription.xml). */
typedef struct {
    double start, stop, step;
} gf_experiment;

/* One member of a terminal: the variable, its name inside the terminal, and its FMI 3.0 variableKind
 * ("signal"; "inflow" / "outflow" for a flow quantity counted positive into / out of the FMU). */
typedef struct {
    const char *variable;
    const char *member;
    const char *kind;
} gf_terminal_member;

/* A terminal of FMI 3.0's terminalsAndIcons.xml: a group of variables a tool connects as one connector
 * (a flange, a heat port). Members are matched by name ("bus": a connected terminal may lack some). */
typedef struct {
    const char *name;
    const char *kind;        /* terminalKind: what the terminal is, e.g. org.gearfmu.CausalRotationalFlange */
    const char *description;
    const gf_terminal_member *members;
    size_t n_members;
} gf_terminal;

/* The terminal kinds of the gearfmu models (the generator describes each in terminalsAndIcons.xml). */
#define GF_FLANGE "org.gearfmu.CausalRotationalFlange"
#define GF_HEAT_PORT "org.gearfmu.CausalThermalPort"

typedef struct gf_model {
    const char *model_name;
    const char *model_identifier;
    const char *guid;
    const char *description;
    const char *version;
    /* Earlier releases of this model (GUID, version, and whether their FMU states restore here): a model's
     * GUID and version change whenever its model description changes (CHANGELOG.md). */
    const gf_release *releases;
    size_t n_releases;

    const gf_variable *vars;
    size_t n_vars;
    const gf_unit *units;
    size_t n_units;
    const gf_display_unit *display_units;
    size_t n_display_units;

    size_t n_y;       /* continuous state size */
    size_t n_d;       /* discrete state size */
    size_t n_d_kept;  /* the first n_d_kept discrete slots hold what the master may set before initialization is
                         complete (input derivatives): fmi2ExitInitializationMode keeps them, zeroing the rest */
    size_t work_size; /* bytes of per-instance work memory (0: none) */

    const gf_dependency *dependencies;
    size_t n_dependencies;

    gf_experiment experiment;
    /* The parameter that a master's fmi2SetupExperiment tolerance sets (the
     * integrator's relative tolerance), or -1 when the model has none. */
    long tolerance_vr;

    /* Every callback but do_step and outputs may be NULL (nothing to do).
     * Range checks are not callbacks: they are min/max in the variable table. */

    /* Compute derived quantities from parameters and inputs and check their
     * combination (e.g. thermal interference). Called at exit of
     * initialization mode, after an input changes in step mode and after an
     * FMU state is restored. Returns GF_OK or GF_ERROR. */
    int (*prepare)(gf_data *data, gf_msg *msg);

    /* Check the continuous and discrete state of an FMU state restored from bytes
     * (fmi2DeSerializeFMUstate): every field in its range (region codes, counters,
     * step sizes), so that no crafted blob reaches the integrator. The FMI layer has
     * already checked the variable values against the table. Returns GF_OK, or
     * GF_ERROR with a message naming the field and its value. */
    int (*check_state)(const gf_data *data, gf_msg *msg);

    /* Set the continuous and discrete state from the start parameters.
     * Called once at exit of initialization mode, after prepare. */
    void (*init_state)(gf_data *data);

    /* Integrate from data->time to t_end. On GF_OK data->time == t_end; on
     * GF_DISCARD data->time is the last time reached. */
    int (*do_step)(gf_data *data, double t_end, gf_msg *msg);

    /* Update the output variables in data->val from the state. */
    void (*outputs)(gf_data *data);

    /* Input interpolation (FMI 2.0 canInterpolateInputs, fmi2SetRealInputDerivatives), or NULL when the
     * model holds its inputs constant over a step. Stores the `order`-th time derivative of the Real
     * input `vr` (already checked: an input, finite value; instantiated, initialization or step mode) in
     * the first n_d_kept discrete slots, so that it travels with an FMU state and survives the exit of
     * initialization mode, for the next doStep. Returns GF_OK, or GF_ERROR with a message (e.g.
     * an order it does not interpolate) and nothing changed. */
    int (*set_input_derivative)(gf_data *data, size_t vr, int order, double value, gf_msg *msg);

    /* The master set input `vr` in step mode (called for each, before prepare and outputs), or NULL. */
    void (*input_set)(gf_data *data, size_t vr);

    /* Terminals (FMI 3.0 terminalsAndIcons.xml; none: NULL, 0). Written by the generator, not used at run time. */
    const gf_terminal *terminals;
    size_t n_terminals;

    /* ---- Model Exchange (me_eval NULL: Co-Simulation only) ----
     * The continuous states are variables of the table (outputs, value references x_vr); their derivatives are
     * variables too (dx_vr; a state's derivative may be another state, as a speed is the angle's). The event
     * indicators are local variables (z_vr): every contact switching of the piecewise-linear law is a zero of
     * one, so that the importer's solver never steps across a kink. */
    size_t n_x;
    const size_t *x_vr, *dx_vr;
    size_t n_z;
    const size_t *z_vr;
    /* ModelStructure under Model Exchange: for each derivative and output, the states and inputs it reads
     * (`inputs`) and what its initial value is computed from (`initial`). Outputs without an entry use
     * `dependencies`. */
    const gf_dependency *me_dependencies;
    size_t n_me_dependencies;
    /* At data->time, from the states in val (x_vr), the inputs and the parameters (prepare has run): the
     * derivatives, the outputs and the event indicators into val; the GF_CS_ONLY outputs NaN. */
    void (*me_eval)(gf_data *data);
    /* After me_eval: d(unknown)/d(known) of a derivative or output with respect to a state or an input, exact
     * from the piecewise-linear law (on a kink: the side of the region the state is in or entering). The core
     * answers d(state)/d(same state) = 1 itself. */
    double (*partial)(const gf_data *data, size_t unknown, size_t known);
} gf_model;

/* Range check of one value against the variable table (min/max and their
 * strictness). Returns GF_OK, or GF_ERROR with a message naming the
 * variable, the value and the admissible range. */
int gf_check_range(const gf_variable *v, double value, gf_msg *msg);

/* Checks for a model's check_state: d is in {-1, 0, +1}; d is a counter (an integer in
 * [0, 2^53]); d >= 0 (or > 0 when strict). GF_OK, or GF_ERROR naming `what`. */
int gf_check_sign_code(const char *what, double d, gf_msg *msg);
int gf_check_counter(const char *what, double d, gf_msg *msg);
int gf_check_nonnegative(const char *what, double d, int strict, gf_msg *msg);

/* The fields every contact model keeps in its discrete state: the contact region (a sign code), the
 * integrator statistics (step size, accepted and rejected steps, events: GF_ODE_H .. GF_ODE_EVENTS of
 * integrator.h, in that order from `stats`), the unbounded flag (0 or 1) and b_eff (>= 0). */
int gf_check_contact_state(double region, const double *stats, double unbounded, double b_eff, gf_msg *msg);

/* The value reference of the k-th variable (in table order) whose flags hold
 * `role`, or -1 when there is none. */
long gf_find_role(const gf_model *m, unsigned role, size_t k);

/* Each FMU links exactly one model, which provides this function. */
const gf_model *gf_model_definition(void);

#endif /* GEARFMU_MODEL_H */

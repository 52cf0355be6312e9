/*
 * inertia.c -- Inertia: a rigid shaft (motor rotor, load) with its own moment of inertia, the partner
 * of SpurGearMeshCoupling in a co-simulation.
 *
 *   J omega' = tau_a + tau_b,   phi' = omega   (outputs phi, omega, domega = omega')
 *
 * Both torques act on the shaft, positive in the direction of rotation (a load torque enters with a
 * minus sign). They are held over a communication step, as a master holds them, and the step is
 * solved exactly for a constant torque: phi += omega h + a h^2 / 2, omega += a h, a = (tau_a + tau_b) / J.
 * With a step-averaged torque from SpurGearMeshCoupling this transfers the mesh's angular impulse
 * exactly. Under Model Exchange the states are phi and omega, omega is der(phi) and domega der(omega).
 */
#include <math.h>

#include "model.h"

/* The variables in value-reference order, written once as ENTRY(name in the enum, table entry): the enum
 * and the table are both expanded from it, so they cannot disagree; a variable added later goes at the end
 * (earlier value references stay). */
#define VARIABLES(ENTRY)                                                                                                \
    ENTRY(J, { "J", GF_REAL, GF_PARAMETER, GF_FIXED, 0.0015, "kg.m2", NULL, "Moment of inertia of the shaft",           \
        0.0, INFINITY, GF_MIN_EXCL })                                                                                   \
    ENTRY(PHI_0, { "phi_0", GF_REAL, GF_PARAMETER, GF_FIXED, 0.0, "rad", NULL, "Initial angle", NONE, 0 })              \
    ENTRY(W_0, { "w_0", GF_REAL, GF_PARAMETER, GF_FIXED, 0.0, "rad/s", NULL, "Initial speed", NONE, 0 })                \
    ENTRY(TAU_A, { "tau_a", GF_REAL, GF_INPUT, GF_CONTINUOUS, 0.15, "N.m", NULL,                                        \
        "Torque on the shaft (e.g. motor or mesh), positive in the direction of rotation", NONE, 0 })                   \
    ENTRY(TAU_B, { "tau_b", GF_REAL, GF_INPUT, GF_CONTINUOUS, 0.0, "N.m", NULL,                                         \
        "Second torque on the shaft (e.g. mesh or minus a load), positive in the direction of rotation",                \
        NONE, 0 })                                                                                                      \
    ENTRY(PHI, { "phi", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "rad", NULL, "Shaft angle", NONE, 0 })                  \
    ENTRY(W, { "omega", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "rad/s", NULL, "Shaft speed", NONE, 0 })                \
    ENTRY(A, { "domega", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "rad/s2", NULL,                                        \
        "Angular acceleration (tau_a + tau_b) / J at the current torques", NONE, 0 })

#define VARIABLES_ENUM(id, ...) V_##id,
enum { VARIABLES(VARIABLES_ENUM) N_VARS };
#undef VARIABLES_ENUM
enum { Y_PHI, Y_W, N_Y };

#define NONE (-INFINITY), INFINITY

#define VARIABLES_ENTRY(id, ...) [V_##id] = __VA_ARGS__,
static const gf_variable vars[N_VARS] = { VARIABLES(VARIABLES_ENTRY) };
#undef VARIABLES_ENTRY

#undef NONE

/* <ModelStructure>: angle and speed are the state; the acceleration reads both torques directly. */
static const gf_dependency dependencies[] = {
    { "phi", NULL, "phi_0" },
    { "omega", NULL, "w_0" },
    { "domega", "tau_a tau_b", "J tau_a tau_b" },
};

static const gf_unit units[] = {
    { "kg.m2", 1.0, 0.0, 2, 1, 0, 0, 0 },
    { "rad", 1.0, 0.0, 0, 0, 0, 0, 1 },
    { "rad/s", 1.0, 0.0, 0, 0, -1, 0, 1 },
    { "rad/s2", 1.0, 0.0, 0, 0, -2, 0, 1 },
    { "N.m", 1.0, 0.0, 2, 1, -2, 0, 0 },
};

static void init_state(gf_data *dd)
{
    dd->y[Y_PHI] = dd->val[V_PHI_0];
    dd->y[Y_W] = dd->val[V_W_0];
}

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    const double *p = dd->val;
    const double h = t_end - dd->time;
    const double a = (p[V_TAU_A] + p[V_TAU_B]) / p[V_J];
    (void)msg;
    dd->y[Y_PHI] += h * (dd->y[Y_W] + 0.5 * a * h);
    dd->y[Y_W] += a * h;
    dd->time = t_end;
    return GF_OK;
}

static void outputs(gf_data *dd)
{
    double *o = dd->val;
    o[V_PHI] = dd->y[Y_PHI];
    o[V_W] = dd->y[Y_W];
    o[V_A] = (o[V_TAU_A] + o[V_TAU_B]) / o[V_J];
}

/* ---- Model Exchange: phi' = omega, omega' = domega; no contact, no event indicators ---- */

static const size_t me_states[] = { V_PHI, V_W };
static const size_t me_derivatives[] = { V_W, V_A };

static const gf_dependency me_dependencies[] = {
    { "phi", "phi", "phi_0" },
    { "omega", "omega", "w_0" },
    { "domega", "tau_a tau_b", "J tau_a tau_b" },
};

static void me_eval(gf_data *dd)
{
    double *o = dd->val;
    o[V_A] = (o[V_TAU_A] + o[V_TAU_B]) / o[V_J];
}

static double partial(const gf_data *dd, size_t unknown, size_t known)
{
    return (unknown == V_A && (known == V_TAU_A || known == V_TAU_B)) ? 1.0 / dd->val[V_J] : 0.0;
}

/* Earlier releases (CHANGELOG.md). */
static const gf_release releases[] = {
    { "{9b41e6d2-7c05-4f8a-b3e1-6a2d5c8f0e17}", "1.0.0", NULL, 0 }, /* 1.1.0: FMI state machine conformed, same layout */
    { "{8522d6d8-a9cb-47ed-948e-8a5b25b7dd10}", "1.1.0", NULL, 0 }, /* 1.2.0: Model Exchange, same layout */
    { "{d7b8ba94-24a8-4c79-828d-1628e1914f40}", "1.2.0", NULL, 0 }, /* 1.3.0: tau_a starts at 0.15 N.m */
};

/* Terminals (FMI 3.0 terminalsAndIcons.xml; the FMI 2.0 names map to them as README.md tabulates). */
static const gf_terminal_member flange_a[] = {
    { "phi", "phi", "signal" },
    { "omega", "w", "signal" },
    { "tau_a", "tau", "inflow" },
};
static const gf_terminal_member flange_b[] = {
    { "phi", "phi", "signal" },
    { "omega", "w", "signal" },
    { "tau_b", "tau", "inflow" },
};
static const gf_terminal terminals[] = {
    { "flange_a", GF_FLANGE,
      "The shaft, driven by torque tau_a",
      flange_a, sizeof flange_a / sizeof flange_a[0] },
    { "flange_b", GF_FLANGE,
      "The shaft, driven by torque tau_b",
      flange_b, sizeof flange_b / sizeof flange_b[0] },
};

static const gf_model inertia = {
    .model_name = "Inertia",
    .model_identifier = "Inertia",
    .guid = "{195689dc-d49a-465c-901c-9de5a7a8e1a8}",
    .description = "Rigid shaft with its own moment of inertia, driven by two torques held over each step "
                   "(exact constant-torque step)",
    .version = "1.3.0",
    .releases = releases, .n_releases = sizeof releases / sizeof releases[0],
    .vars = vars, .n_vars = N_VARS,
    .terminals = terminals, .n_terminals = sizeof terminals / sizeof terminals[0],
    .units = units, .n_units = sizeof units / sizeof units[0],
    .n_y = N_Y, .n_d = 0,
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    .experiment = { 0.0, 1.0, 1e-3 }, /* tau_a = 0.15 N.m spins the shaft up from rest to 100 rad/s */
    .tolerance_vr = -1,
    .init_state = init_state,
    .do_step = do_step,
    .outputs = outputs,
    .n_x = 2, .x_vr = me_states, .dx_vr = me_derivatives,
    .me_dependencies = me_dependencies, .n_me_dependencies = sizeof me_dependencies / sizeof me_dependencies[0],
    .me_eval = me_eval,
    .partial = partial,
};

const gf_model *gf_model_definition(void) { return &inertia; }

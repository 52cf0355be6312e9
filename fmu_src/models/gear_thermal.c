/*
 * gear_thermal.c -- GearThermal: lumped thermal model of the gear bodies.
 *
 *   C_th dT' = P_loss - hA dT
 *
 * With P_loss held over a communication step (as a co-simulation master
 * does), the exact solution dT(t+h) = dT_inf + (dT - dT_inf) exp(-h hA/C_th),
 * dT_inf = P_loss/hA, is used: no integrator error at any step size.
 */
#include <math.h>

#include "model.h"

/* The variables in value-reference order, written once as ENTRY(name in the enum, table entry): the enum
 * and the table are both expanded from it, so they cannot disagree; a variable added later goes at the end
 * (earlier value references stay). */
#define VARIABLES(ENTRY)                                                                                                \
    ENTRY(C_TH, { "C_th", GF_REAL, GF_PARAMETER, GF_FIXED, 3000.0, "J/K", NULL, "Heat capacity of the gear bodies",     \
        0.0, INFINITY, GF_MIN_EXCL })                                                                                   \
    ENTRY(HA, { "hA", GF_REAL, GF_PARAMETER, GF_FIXED, 5.0, "W/K", NULL,                                                \
        "Convective conductance to ambient (h times area)", 0.0, INFINITY, GF_MIN_EXCL })                               \
    ENTRY(DT_0, { "dT_0", GF_REAL, GF_PARAMETER, GF_FIXED, 0.0, "K", NULL, "Initial temperature rise above ambient",    \
        NONE, 0 })                                                                                                      \
    ENTRY(P_LOSS, { "P_loss", GF_REAL, GF_INPUT, GF_CONTINUOUS, 0.0, "W", NULL, "Heat input (mesh power loss)", NONE,   \
        0 })                                                                                                            \
    ENTRY(DT, { "dT", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "K", NULL, "Temperature rise of the gear bodies",         \
        NONE, GF_ROLE_TEMPERATURE })                                                                                    \
    ENTRY(Q_OUT, { "Q_out", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "W", NULL, "Heat flow to ambient hA dT", NONE, 0    \
        })

#define VARIABLES_ENUM(id, ...) V_##id,
enum { VARIABLES(VARIABLES_ENUM) N_VARS };
#undef VARIABLES_ENUM
enum { Y_DT, N_Y };

#define NONE (-INFINITY), INFINITY

#define VARIABLES_ENTRY(id, ...) [V_##id] = __VA_ARGS__,
static const gf_variable vars[N_VARS] = { VARIABLES(VARIABLES_ENTRY) };
#undef VARIABLES_ENTRY

#undef NONE

/* <ModelStructure>: both outputs follow the state; P_loss enters its derivative only. */
static const gf_dependency dependencies[] = {
    { "dT", NULL, "dT_0" },
    { "Q_out", NULL, "hA dT_0" },
};

static const gf_unit units[] = {
    { "J/K", 1.0, 0.0, 2, 1, -2, -1, 0 },
    { "W/K", 1.0, 0.0, 2, 1, -3, -1, 0 },
    { "K", 1.0, 0.0, 0, 0, 0, 1, 0 },
    { "W", 1.0, 0.0, 2, 1, -3, 0, 0 },
};

static void init_state(gf_data *dd) { dd->y[Y_DT] = dd->val[V_DT_0]; }

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    const double *p = dd->val;
    const double h = t_end - dd->time;
    const double dT_inf = p[V_P_LOSS] / p[V_HA];
    (void)msg;
    dd->y[Y_DT] = dT_inf + (dd->y[Y_DT] - dT_inf) * exp(-h * p[V_HA] / p[V_C_TH]);
    dd->time = t_end;
    return GF_OK;
}

static void outputs(gf_data *dd)
{
    dd->val[V_DT] = dd->y[Y_DT];
    dd->val[V_Q_OUT] = dd->val[V_HA] * dd->y[Y_DT];
}

/* Earlier releases (CHANGELOG.md). */
static const gf_release releases[] = {
    { "{5e7a2c19-8b3d-4f10-9c6e-2d4b8a1f7e35}", "1.0.0", NULL, 0 }, /* 1.1.0: FMI state machine conformed, same layout */
};

/* Terminals (FMI 3.0 terminalsAndIcons.xml; the FMI 2.0 names map to them as README.md tabulates). */
static const gf_terminal_member heat_port[] = {
    { "dT", "dT", "signal" },
    { "P_loss", "Q_flow", "inflow" },
};
static const gf_terminal terminals[] = {
    { "heat_port", GF_HEAT_PORT,
      "The gear bodies: their temperature rise out, the heat flowing into them in",
      heat_port, sizeof heat_port / sizeof heat_port[0] },
};

static const gf_model gear_thermal = {
    .model_name = "GearThermal",
    .model_identifier = "GearThermal",
    .guid = "{317577b8-fc29-48f3-8a0f-9808fc100514}",
    .description = "Lumped thermal model of the gear bodies: heat capacity, convection to ambient, "
                   "mesh power loss as input",
    .version = "1.1.0",
    .releases = releases, .n_releases = sizeof releases / sizeof releases[0],
    .vars = vars, .n_vars = N_VARS,
    .terminals = terminals, .n_terminals = sizeof terminals / sizeof terminals[0],
    .units = units, .n_units = sizeof units / sizeof units[0],
    .n_y = N_Y, .n_d = 0,
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    .experiment = { 0.0, 3000.0, 1.0 }, /* five time constants C_th/hA = 600 s at the defaults */
    .tolerance_vr = -1,
    .init_state = init_state,
    .do_step = do_step,
    .outputs = outputs,
};

const gf_model *gf_model_definition(void) { return &gear_thermal; }

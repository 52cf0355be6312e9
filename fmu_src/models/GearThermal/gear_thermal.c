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
    ENTRY(P_LOSS, { "P_loss", GF_REAL, GF_INPUT, GF_CONTINUOUS, 100.0, "W", NULL, "Heat input (mesh power loss)", NONE, \
        0 })                                                                                                            \
    ENTRY(DT, { "dT", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "K", NULL, "Temperature rise of the gear bodies",         \
        NONE, GF_ROLE_TEMPERATURE })                                                                                    \
    ENTRY(Q_OUT, { "Q_out", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "W", NULL, "Heat flow to ambient hA dT", NONE, 0    \
        })                                                                                                              \
    ENTRY(DER_DT, { "der(dT)", GF_REAL, GF_LOCAL, GF_CONTINUOUS, 0.0, "K/s", NULL,                                     \
        "Rate of the temperature rise (P_loss - hA dT) / C_th", NONE, 0 })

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
    { "K/s", 1.0, 0.0, 0, 0, -1, 1, 0 },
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

/* The outputs and the rate at the temperature rise in val[V_DT] (both interfaces). */
static void from_temperature(double *o)
{
    o[V_Q_OUT] = o[V_HA] * o[V_DT];
    o[V_DER_DT] = (o[V_P_LOSS] - o[V_Q_OUT]) / o[V_C_TH];
}

static void outputs(gf_data *dd)
{
    dd->val[V_DT] = dd->y[Y_DT];
    from_temperature(dd->val);
}

/* ---- Model Exchange: dT' = (P_loss - hA dT) / C_th, the temperature rise the state ---- */

static const size_t me_states[] = { V_DT };
static const size_t me_derivatives[] = { V_DER_DT };

static const gf_dependency me_dependencies[] = {
    { "dT", "dT", "dT_0" },
    { "Q_out", "dT", "hA dT_0" },
    { "der(dT)", "dT P_loss", "C_th hA dT_0 P_loss" },
};

static void me_eval(gf_data *dd) { from_temperature(dd->val); }

static double partial(const gf_data *dd, size_t unknown, size_t known)
{
    const double *p = dd->val;
    if (unknown == V_Q_OUT) return known == V_DT ? p[V_HA] : 0.0;
    if (unknown != V_DER_DT) return 0.0;
    return known == V_DT ? -p[V_HA] / p[V_C_TH] : known == V_P_LOSS ? 1.0 / p[V_C_TH] : 0.0;
}

/* Earlier releases (CHANGELOG.md). */
static const gf_release releases[] = {
    { "{5e7a2c19-8b3d-4f10-9c6e-2d4b8a1f7e35}", "1.0.0", NULL, V_DER_DT }, /* 1.1.0: state machine conformed */
    { "{317577b8-fc29-48f3-8a0f-9808fc100514}", "1.1.0", NULL, V_DER_DT }, /* 1.2.0 appended der(dT) */
    { "{dfe85b6b-c08a-4335-88a6-b6a238050d88}", "1.2.0", NULL, 0 }, /* 1.3.0: P_loss starts at 100 W */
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
    .guid = "{ac69f85c-913a-48bc-abff-0b1a23a2860f}",
    .description = "Lumped thermal model of the gear bodies: heat capacity, convection to ambient, "
                   "mesh power loss as input",
    .version = "1.3.0",
    .releases = releases, .n_releases = sizeof releases / sizeof releases[0],
    .vars = vars, .n_vars = N_VARS,
    .terminals = terminals, .n_terminals = sizeof terminals / sizeof terminals[0],
    .units = units, .n_units = sizeof units / sizeof units[0],
    .n_y = N_Y, .n_d = 0,
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    .experiment = { 0.0, 3000.0, 1.0 }, /* P_loss = 100 W heats the gears by 20 K in five time constants C_th/hA = 600 s */
    .tolerance_vr = -1,
    .init_state = init_state,
    .do_step = do_step,
    .outputs = outputs,
    .n_x = 1, .x_vr = me_states, .dx_vr = me_derivatives,
    .me_dependencies = me_dependencies, .n_me_dependencies = sizeof me_dependencies / sizeof me_dependencies[0],
    .me_eval = me_eval,
    .partial = partial,
};

const gf_model *gf_model_definition(void) { return &gear_thermal; }

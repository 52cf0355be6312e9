/*
 * drive_torques.c -- DriveTorques: motor and load torques of the drivetrain
 * example, as an FMU so that any co-simulation engine can run the system.
 *
 *   tau_1 = ramp(t) * tau_stall * (1 - w_1 / w_noload)    DC-motor line, ramped in over t_ramp
 *   tau_2 = tau_load_0 + c_load * w_2 |w_2|                load torque ~ speed^2
 */
#include <math.h>

#include "model.h"

/* The variables in value-reference order, written once as ENTRY(name in the enum, table entry): the enum
 * and the table are both expanded from it, so they cannot disagree; a variable added later goes at the end
 * (earlier value references stay). */
#define VARIABLES(ENTRY)                                                                                                \
    ENTRY(TAU_STALL, { "tau_stall", GF_REAL, GF_PARAMETER, GF_FIXED, 120.0, "N.m", NULL, "Motor stall torque", NONE, 0 }) \
    ENTRY(W_NOLOAD, { "w_noload", GF_REAL, GF_PARAMETER, GF_FIXED, 160.0, "rad/s", NULL, "Motor no-load speed", 0.0,    \
        INFINITY, GF_MIN_EXCL })                                                                                        \
    ENTRY(T_RAMP, { "t_ramp", GF_REAL, GF_PARAMETER, GF_FIXED, 0.5, "s", NULL, "Duration of the start-up ramp", 0.0,    \
        INFINITY, 0 })                                                                                                  \
    ENTRY(TAU_LOAD_0, { "tau_load_0", GF_REAL, GF_PARAMETER, GF_FIXED, 2.0, "N.m", NULL,                                \
        "Constant part of the load torque", NONE, 0 })                                                                  \
    ENTRY(C_LOAD, { "c_load", GF_REAL, GF_PARAMETER, GF_FIXED, 0.01, "N.m.s2", NULL,                                    \
        "Load torque per squared wheel speed", 0.0, INFINITY, 0 })                                                      \
    ENTRY(W_1, { "w_1", GF_REAL, GF_INPUT, GF_CONTINUOUS, 0.0, "rad/s", NULL, "Pinion (motor) speed", NONE, 0 })        \
    ENTRY(W_2, { "w_2", GF_REAL, GF_INPUT, GF_CONTINUOUS, 0.0, "rad/s", NULL, "Wheel (load) speed", NONE, 0 })          \
    ENTRY(TAU_1, { "tau_1", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "N.m", NULL, "Motor torque on the pinion", NONE,    \
        0 })                                                                                                            \
    ENTRY(TAU_2, { "tau_2", GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, "N.m", NULL, "Load torque on the wheel", NONE, 0    \
        })

#define VARIABLES_ENUM(id, ...) V_##id,
enum { VARIABLES(VARIABLES_ENUM) N_VARS };
#undef VARIABLES_ENUM

#define NONE (-INFINITY), INFINITY

#define VARIABLES_ENTRY(id, ...) [V_##id] = __VA_ARGS__,
static const gf_variable vars[N_VARS] = { VARIABLES(VARIABLES_ENTRY) };
#undef VARIABLES_ENTRY

#undef NONE

/* <ModelStructure>: direct feedthrough, each torque from its own speed. */
static const gf_dependency dependencies[] = {
    { "tau_1", "w_1", "tau_stall w_noload t_ramp w_1" },
    { "tau_2", "w_2", "tau_load_0 c_load w_2" },
};

static const gf_unit units[] = {
    { "N.m", 1.0, 0.0, 2, 1, -2, 0, 0 },
    { "N.m.s2", 1.0, 0.0, 2, 1, 0, 0, 0 },
    { "rad/s", 1.0, 0.0, 0, 0, -1, 0, 1 },
    { "s", 1.0, 0.0, 0, 0, 1, 0, 0 },
};

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    (void)msg;
    dd->time = t_end;
    return GF_OK;
}

static void outputs(gf_data *dd)
{
    double *p = dd->val;
    const double ramp = p[V_T_RAMP] > 0.0 ? fmin(1.0, fmax(0.0, dd->time / p[V_T_RAMP])) : 1.0;
    p[V_TAU_1] = ramp * p[V_TAU_STALL] * (1.0 - p[V_W_1] / p[V_W_NOLOAD]);
    p[V_TAU_2] = p[V_TAU_LOAD_0] + p[V_C_LOAD] * p[V_W_2] * fabs(p[V_W_2]);
}

/* ---- Model Exchange: algebraic (no states, no event indicators); the same outputs at the solver's time ---- */

static void me_eval(gf_data *dd) { outputs(dd); }

static double partial(const gf_data *dd, size_t unknown, size_t known)
{
    const double *p = dd->val;
    const double ramp = p[V_T_RAMP] > 0.0 ? fmin(1.0, fmax(0.0, dd->time / p[V_T_RAMP])) : 1.0;
    if (unknown == V_TAU_1 && known == V_W_1) return -ramp * p[V_TAU_STALL] / p[V_W_NOLOAD];
    if (unknown == V_TAU_2 && known == V_W_2) return 2.0 * p[V_C_LOAD] * fabs(p[V_W_2]);
    return 0.0;
}

/* Earlier releases (CHANGELOG.md). */
static const gf_release releases[] = {
    { "{c2f4a8e1-6b7d-4a39-8e05-1f9d3c7b2a64}", "1.0.0", NULL, 0 }, /* 1.1.0: FMI state machine conformed, same layout */
    { "{0feb5b69-4d73-4100-882a-0cdd9556e77c}", "1.1.0", NULL, 0 }, /* 1.2.0: Model Exchange, same layout */
};

/* Terminals (FMI 3.0 terminalsAndIcons.xml; the FMI 2.0 names map to them as README.md tabulates). */
static const gf_terminal_member motor[] = {
    { "w_1", "w", "signal" },
    { "tau_1", "tau", "outflow" },
};
static const gf_terminal_member load[] = {
    { "w_2", "w", "signal" },
    { "tau_2", "tau", "outflow" },
};
static const gf_terminal terminals[] = {
    { "motor", GF_FLANGE,
      "The motor acting on the pinion shaft: its speed in, the motor torque out",
      motor, sizeof motor / sizeof motor[0] },
    { "load", GF_FLANGE,
      "The load acting on the wheel shaft: its speed in, the load torque out",
      load, sizeof load / sizeof load[0] },
};

static const gf_model drive_torques = {
    .model_name = "DriveTorques",
    .model_identifier = "DriveTorques",
    .guid = "{1b8bb3a5-22f8-46c9-80a0-2c02f1e68609}",
    .description = "Motor (ramped DC-motor line) and load (~ speed squared) torques for the drivetrain example",
    .version = "1.2.0",
    .releases = releases, .n_releases = sizeof releases / sizeof releases[0],
    .vars = vars, .n_vars = N_VARS,
    .terminals = terminals, .n_terminals = sizeof terminals / sizeof terminals[0],
    .units = units, .n_units = sizeof units / sizeof units[0],
    .n_y = 0, .n_d = 0,
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    .experiment = { 0.0, 2.0, 1e-3 }, /* the start-up ramp (t_ramp = 0.5 s) and after it */
    .tolerance_vr = -1,
    .do_step = do_step,
    .outputs = outputs,
    .me_eval = me_eval, /* no states: the ME dependencies are the CS ones */
    .partial = partial,
};

const gf_model *gf_model_definition(void) { return &drive_torques; }

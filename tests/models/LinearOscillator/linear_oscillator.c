/*
 * linear_oscillator.c -- LinearOscillator, a test model (not shipped): the forced, damped linear oscillator
 *
 *   x'' + 2 zeta x' + x = F cos(omega t)
 *
 * laid out as every product model is (one folder: this file, buildDescription.xml, about.md, cases.json) to show
 * that a model added by copying a folder is built and tested with no other file edited. Co-Simulation integrates
 * it with the DOP853 integrator and two Gram-Schmidt tangent vectors (both Lyapunov exponents are -zeta exactly);
 * Model Exchange hands the importer x' = v, v' = a with their exact partials.
 */
#include <math.h>
#include <string.h>

#include "integrator.h"
#include "model.h"

enum { V_ZETA, V_F, V_OMEGA, V_X_0, V_V_0, V_X_MAX, V_MAX_STEPS, V_X, V_V, V_A, V_L1, V_L2, N_VARS };
enum { N_S = 2, N_TAN = 2, N_Y = N_S * (1 + N_TAN) };
enum { D_H, D_STEPS, D_REJECTED, D_EVENTS, D_L1, D_L2, N_D };

#define NONE (-INFINITY), INFINITY
#define PAR(name, start, desc, ...) \
    { name, GF_REAL, GF_PARAMETER, GF_FIXED, start, NULL, NULL, desc, __VA_ARGS__ }
#define OUT(name, desc, flags) \
    { name, GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, NULL, NULL, desc, NONE, flags }

static const gf_variable vars[N_VARS] = {
    PAR("zeta", 0.05, "Damping ratio", 0.0, INFINITY, GF_ROLE_KEY),
    PAR("F", 0.3, "Forcing amplitude", NONE, GF_ROLE_KEY),
    PAR("omega", 0.8, "Forcing frequency", 0.0, INFINITY, GF_MIN_EXCL | GF_ROLE_FREQUENCY),
    PAR("x_0", 0.5, "Initial displacement", NONE, GF_ROLE_INITIAL_STATE),
    PAR("v_0", 0.0, "Initial velocity", NONE, GF_ROLE_INITIAL_STATE),
    PAR("x_max", 1e3, "Bound on |x|, |v|: beyond it doStep returns fmi2Discard", 0.0, INFINITY, GF_MIN_EXCL),
    { "max_steps_per_call", GF_INTEGER, GF_PARAMETER, GF_TUNABLE, 1e5, NULL, NULL,
      "Work limit: most integrator steps one doStep may take (beyond it the step fails, resumable)", 1.0, 1e15, 0 },
    OUT("x", "Displacement", GF_ROLE_STATE),
    OUT("v", "Velocity", GF_ROLE_STATE),
    OUT("a", "Acceleration F cos(omega t) - 2 zeta v - x", 0),
    OUT("lyap_1", "Accumulated ln stretch of the first tangent vector", GF_ROLE_EXPONENT | GF_CS_ONLY),
    OUT("lyap_2", "Accumulated ln stretch of the second (Gram-Schmidt) tangent vector",
        GF_ROLE_EXPONENT | GF_CS_ONLY),
};

#undef NONE
#undef PAR
#undef OUT

static const gf_dependency dependencies[] = {
    { "x", NULL, "x_0" }, { "v", NULL, "v_0" }, { "a", NULL, "zeta F x_0 v_0" },
};

static void init_state(gf_data *dd)
{
    memset(dd->y, 0, N_Y * sizeof(double));
    memset(dd->d, 0, N_D * sizeof(double));
    dd->y[0] = dd->val[V_X_0];
    dd->y[1] = dd->val[V_V_0];
    dd->y[N_S + 0] = 1.0; /* the tangent vectors start as e1, e2 */
    dd->y[2 * N_S + 1] = 1.0;
}

static double accel(const double *p, double t, double x, double v)
{
    return p[V_F] * cos(p[V_OMEGA] * t) - 2.0 * p[V_ZETA] * v - x;
}

static void rhs(void *ctx, double t, const double *y, double *f, double *J)
{
    const double *p = (const double *)ctx;
    f[0] = y[1];
    f[1] = accel(p, t, y[0], y[1]);
    if (J) {
        J[0] = 0.0;
        J[1] = 1.0;
        J[2] = -1.0;
        J[3] = -2.0 * p[V_ZETA];
    }
}

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    gf_ode ode;
    memset(&ode, 0, sizeof ode);
    ode.n = N_S;
    ode.n_tan = N_TAN;
    ode.n_gs = N_TAN;
    ode.ctx = dd->val;
    ode.rhs = rhs;
    ode.extreme_index = -1;
    ode.rtol = 1e-10;
    ode.atol = 1e-12;
    ode.h_max = 2.0 * 3.14159265358979323846 / dd->val[V_OMEGA] / 8.0;
    ode.y_max = dd->val[V_X_MAX];
    ode.max_steps = dd->val[V_MAX_STEPS];
    ode.bound_first = 0;
    ode.bound_count = N_S;
    return gf_ode_integrate(&ode, &dd->time, dd->y, t_end, dd->d + D_H, dd->d + D_L1, msg);
}

static void outputs(gf_data *dd)
{
    double *o = dd->val;
    o[V_X] = dd->y[0];
    o[V_V] = dd->y[1];
    o[V_A] = accel(o, dd->time, dd->y[0], dd->y[1]);
    o[V_L1] = dd->d[D_L1];
    o[V_L2] = dd->d[D_L2];
}

/* ---- Model Exchange: x' = v, v' = a ---- */

static const size_t me_states[] = { V_X, V_V };
static const size_t me_derivatives[] = { V_V, V_A };

static const gf_dependency me_dependencies[] = {
    { "x", "x", "x_0" }, { "v", "v", "v_0" }, { "a", "x v", "zeta F x_0 v_0" },
};

static void me_eval(gf_data *dd)
{
    double *o = dd->val;
    o[V_A] = accel(o, dd->time, o[V_X], o[V_V]);
}

static double partial(const gf_data *dd, size_t unknown, size_t known)
{
    if (unknown != V_A) return 0.0;
    return known == V_X ? -1.0 : known == V_V ? -2.0 * dd->val[V_ZETA] : 0.0;
}

static const gf_model linear_oscillator = {
    .model_name = "LinearOscillator",
    .model_identifier = "LinearOscillator",
    .guid = "{6a0c51e2-93f4-4b7d-8e21-5c9d07a3f148}",
    .description = "The forced, damped linear oscillator (a test model)",
    .version = "1.0.0",
    .vars = vars, .n_vars = N_VARS,
    .n_y = N_Y, .n_d = N_D,
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    .experiment = { 0.0, 40.0, 0.1 },
    .tolerance_vr = -1,
    .init_state = init_state,
    .do_step = do_step,
    .outputs = outputs,
    .n_x = 2, .x_vr = me_states, .dx_vr = me_derivatives,
    .me_dependencies = me_dependencies, .n_me_dependencies = sizeof me_dependencies / sizeof me_dependencies[0],
    .me_eval = me_eval,
    .partial = partial,
};

const gf_model *gf_model_definition(void) { return &linear_oscillator; }

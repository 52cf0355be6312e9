/*
 * duffing_chain.c -- DuffingChain, a second forced model for the tests (not shipped): two Duffing
 * oscillators coupled by a spring, the first one forced,
 *
 *   q1'' + 2 zeta q1' + q1 + beta q1^3 + kappa (q1 - q2) = F cos(omega t)
 *   q2'' + 2 zeta q2' + q2 + beta q2^3 + kappa (q2 - q1) = 0
 *
 * built with the same machinery as the product models (the FMI layer, the variable table with roles, the
 * DOP853 integrator with two Gram-Schmidt tangent vectors), so that the analyses can be shown to work for
 * a model with four states, other names and no contact: state (q1, p1, q2, p2), initial state
 * (q1_0, p1_0, q2_0, p2_0), forcing frequency omega, exponents lyap_1, lyap_2.
 */
#include <math.h>
#include <string.h>

#include "integrator.h"
#include "model.h"

enum { V_ZETA, V_BETA, V_KAPPA, V_F, V_OMEGA, V_Q1_0, V_P1_0, V_Q2_0, V_P2_0, V_X_MAX,
       V_Q1, V_P1, V_Q2, V_P2, V_L1, V_L2, N_VARS };
enum { N_S = 4, N_TAN = 2, N_Y = N_S * (1 + N_TAN) };
enum { D_H, D_STEPS, D_REJECTED, D_EVENTS, D_L1, D_L2, N_D };

#define NONE (-INFINITY), INFINITY
#define PAR(name, start, desc, ...) \
    { name, GF_REAL, GF_PARAMETER, GF_FIXED, start, NULL, NULL, desc, __VA_ARGS__ }
#define OUT(name, desc, flags) \
    { name, GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, NULL, NULL, desc, NONE, flags }

static const gf_variable vars[N_VARS] = {
    PAR("zeta", 0.05, "Damping ratio", 0.0, INFINITY, GF_ROLE_KEY),
    PAR("beta", 1.0, "Cubic stiffness", NONE, 0),
    PAR("kappa", 0.2, "Coupling stiffness", 0.0, INFINITY, 0),
    PAR("F", 0.3, "Forcing amplitude on the first oscillator", NONE, GF_ROLE_KEY),
    PAR("omega", 1.2, "Forcing frequency", 0.0, INFINITY, GF_MIN_EXCL | GF_ROLE_FREQUENCY),
    PAR("q1_0", 0.0, "Initial q1", NONE, GF_ROLE_INITIAL_STATE),
    PAR("p1_0", 0.0, "Initial dq1/dt", NONE, GF_ROLE_INITIAL_STATE),
    PAR("q2_0", 0.0, "Initial q2", NONE, GF_ROLE_INITIAL_STATE),
    PAR("p2_0", 0.0, "Initial dq2/dt", NONE, GF_ROLE_INITIAL_STATE),
    PAR("x_max", 1e3, "Bound on |q1|, |q2|: beyond it doStep returns fmi2Discard", 0.0, INFINITY, GF_MIN_EXCL),
    OUT("q1", "Displacement of the forced oscillator", GF_ROLE_STATE),
    OUT("p1", "Its velocity", GF_ROLE_STATE),
    OUT("q2", "Displacement of the coupled oscillator", GF_ROLE_STATE),
    OUT("p2", "Its velocity", GF_ROLE_STATE),
    OUT("lyap_1", "Accumulated ln stretch of the first tangent vector", GF_ROLE_EXPONENT),
    OUT("lyap_2", "Accumulated ln stretch of the second (Gram-Schmidt) tangent vector", GF_ROLE_EXPONENT),
};

#undef NONE
#undef PAR
#undef OUT

static const gf_dependency dependencies[] = {
    { "q1", NULL, "q1_0" }, { "p1", NULL, "p1_0" }, { "q2", NULL, "q2_0" }, { "p2", NULL, "p2_0" },
};

static void init_state(gf_data *dd)
{
    memset(dd->y, 0, N_Y * sizeof(double));
    memset(dd->d, 0, N_D * sizeof(double));
    for (int i = 0; i < N_S; ++i) dd->y[i] = dd->val[V_Q1_0 + i];
    dd->y[N_S + 0] = 1.0;         /* the tangent vectors start as e1, e2 */
    dd->y[2 * N_S + 1] = 1.0;
}

static void rhs(void *ctx, double t, const double *y, double *f, double *J)
{
    const double *p = (const double *)ctx;
    const double z2 = 2.0 * p[V_ZETA], b = p[V_BETA], k = p[V_KAPPA];
    f[0] = y[1];
    f[1] = p[V_F] * cos(p[V_OMEGA] * t) - z2 * y[1] - y[0] - b * y[0] * y[0] * y[0] - k * (y[0] - y[2]);
    f[2] = y[3];
    f[3] = -z2 * y[3] - y[2] - b * y[2] * y[2] * y[2] - k * (y[2] - y[0]);
    if (J) {
        memset(J, 0, N_S * N_S * sizeof(double));
        J[0 * N_S + 1] = 1.0;
        J[1 * N_S + 0] = -1.0 - 3.0 * b * y[0] * y[0] - k;
        J[1 * N_S + 1] = -z2;
        J[1 * N_S + 2] = k;
        J[2 * N_S + 3] = 1.0;
        J[3 * N_S + 0] = k;
        J[3 * N_S + 2] = -1.0 - 3.0 * b * y[2] * y[2] - k;
        J[3 * N_S + 3] = -z2;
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
    ode.bound_first = 0;
    ode.bound_count = N_S;
    return gf_ode_integrate(&ode, &dd->time, dd->y, t_end, dd->d + D_H, dd->d + D_L1, msg);
}

static void outputs(gf_data *dd)
{
    for (int i = 0; i < N_S; ++i) dd->val[V_Q1 + i] = dd->y[i];
    dd->val[V_L1] = dd->d[D_L1];
    dd->val[V_L2] = dd->d[D_L2];
}

static const gf_model duffing_chain = {
    .model_name = "DuffingChain",
    .model_identifier = "DuffingChain",
    .guid = "{0d6f2a9b-41c7-4e58-9a3d-b27e5f1c8e40}",
    .description = "Two coupled Duffing oscillators, the first one forced (a test model)",
    .version = "1.0.0",
    .vars = vars, .n_vars = N_VARS,
    .n_y = N_Y, .n_d = N_D,
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    .experiment = { 0.0, 50.0, 0.05 },
    .tolerance_vr = -1,
    .init_state = init_state,
    .do_step = do_step,
    .outputs = outputs,
};

const gf_model *gf_model_definition(void) { return &duffing_chain; }

/*
 * forced_van_der_pol.c -- ForcedVanDerPol, a test model (not shipped) whose periodic orbit has a Neimark-Sacker
 * bifurcation: the forced van der Pol oscillator
 *
 *   x'' - eps (1 - x^2) x' + x = F cos(omega t)
 *
 * Its Poincare map has det M = exp(eps * integral of (1 - x^2) dt) over a period, which is above 1 where the
 * forced orbit is small (weak forcing, detuned): the entrained orbit loses stability through a complex pair of
 * multipliers leaving the unit circle (a torus is born), the classic Neimark-Sacker of the forced van der Pol
 * oscillator. Built with the product's machinery (FMI layer, variable table with roles, DOP853), with the roles
 * the orbit analyses need: state (x, v), initial state (x0, v0), forcing frequency omega, the state-transition
 * matrix of the last doStep (stm_xx, stm_xv, stm_vx, stm_vv; two free tangent vectors started at the identity
 * at every doStep) and the extremes of x over it (x_lo, x_hi).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "integrator.h"
#include "model.h"

enum { V_EPS, V_F, V_OMEGA, V_X0, V_V0, V_X_MAX, V_X, V_V, V_STM_XX, V_STM_XV, V_STM_VX, V_STM_VV, V_X_LO,
       V_X_HI, N_VARS };
enum { N_S = 2, N_Y = N_S };
enum { D_H, D_STEPS, D_REJECTED, D_EVENTS, D_STM, D_X_LO = D_STM + 4, D_X_HI, N_D };

#define NONE (-INFINITY), INFINITY
#define PAR(name, start, desc, ...) \
    { name, GF_REAL, GF_PARAMETER, GF_FIXED, start, NULL, NULL, desc, __VA_ARGS__ }
#define OUT(name, desc, flags) \
    { name, GF_REAL, GF_OUTPUT, GF_CONTINUOUS, 0.0, NULL, NULL, desc, NONE, flags }
#define DOUT(name, desc, flags) \
    { name, GF_REAL, GF_OUTPUT, GF_DISCRETE, 0.0, NULL, NULL, desc, NONE, flags }

static const gf_variable vars[N_VARS] = {
    PAR("eps", 0.3, "Nonlinear damping (negative at small x)", 0.0, INFINITY, GF_ROLE_KEY),
    PAR("F", 1.0, "Forcing amplitude", NONE, GF_ROLE_KEY),
    PAR("omega", 1.3, "Forcing frequency", 0.0, INFINITY, GF_MIN_EXCL | GF_ROLE_FREQUENCY),
    PAR("x0", 1.0, "Initial x", NONE, GF_ROLE_INITIAL_STATE),
    PAR("v0", 0.0, "Initial dx/dt", NONE, GF_ROLE_INITIAL_STATE),
    PAR("x_max", 1e3, "Bound on |x|, |v|: beyond it doStep returns fmi2Discard", 0.0, INFINITY, GF_MIN_EXCL),
    OUT("x", "Displacement", GF_ROLE_STATE),
    OUT("v", "Velocity dx/dt", GF_ROLE_STATE),
    DOUT("stm_xx", "State-transition matrix of the last doStep: dx(end)/dx(start)", GF_ROLE_STM),
    DOUT("stm_xv", "State-transition matrix of the last doStep: dx(end)/dv(start)", GF_ROLE_STM),
    DOUT("stm_vx", "State-transition matrix of the last doStep: dv(end)/dx(start)", GF_ROLE_STM),
    DOUT("stm_vv", "State-transition matrix of the last doStep: dv(end)/dv(start)", GF_ROLE_STM),
    DOUT("x_lo", "Smallest x over the last doStep (turning points located)", GF_ROLE_EXTREMES),
    DOUT("x_hi", "Largest x over the last doStep (turning points located)", GF_ROLE_EXTREMES),
};

#undef NONE
#undef PAR
#undef OUT
#undef DOUT

static const gf_dependency dependencies[] = {
    { "x", NULL, "x0" }, { "v", NULL, "v0" },
};

static void init_state(gf_data *dd)
{
    memset(dd->d, 0, N_D * sizeof(double));
    dd->y[0] = dd->val[V_X0];
    dd->y[1] = dd->val[V_V0];
    dd->d[D_STM] = dd->d[D_STM + 3] = 1.0;
    dd->d[D_X_LO] = dd->d[D_X_HI] = dd->y[0];
}

static void rhs(void *ctx, double t, const double *y, double *f, double *J)
{
    const double *p = (const double *)ctx;
    const double eps = p[V_EPS];
    f[0] = y[1];
    f[1] = eps * (1.0 - y[0] * y[0]) * y[1] - y[0] + p[V_F] * cos(p[V_OMEGA] * t);
    if (J) {
        J[0] = 0.0;
        J[1] = 1.0;
        J[2] = -1.0 - 2.0 * eps * y[0] * y[1];
        J[3] = eps * (1.0 - y[0] * y[0]);
    }
}

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    /* the state and two free tangent vectors, the columns of the state-transition matrix of this doStep */
    double yl[N_S * 3] = { dd->y[0], dd->y[1], 1.0, 0.0, 0.0, 1.0 };
    double ex[2] = { dd->y[0], dd->y[0] };
    int stm_exp = 0;
    const gf_ode ode = {
        .n = N_S,
        .n_tan = 2,
        .n_gs = 0,
        .free_exp2 = &stm_exp,
        .extreme_index = 0,
        .extremes = ex,
        .ctx = dd->val,
        .rhs = rhs,
        .rtol = 1e-11,
        .atol = 1e-13,
        .h_max = 2.0 * 3.14159265358979323846 / dd->val[V_OMEGA] / 16.0,
        .y_max = dd->val[V_X_MAX],
        .bound_first = 0,
        .bound_count = N_S,
    };
    const int rc = gf_ode_integrate(&ode, &dd->time, yl, t_end, dd->d + D_H, NULL, msg);
    dd->y[0] = yl[0];
    dd->y[1] = yl[1];
    static const int slot[4] = { D_STM, D_STM + 2, D_STM + 1, D_STM + 3 }; /* columns (dx, dv)/dx0, /dv0 */
    for (int i = 0; i < 4; ++i) {
        const double v = ldexp(yl[N_S + i], stm_exp);
        dd->d[slot[i]] = isfinite(v) ? v : copysign(DBL_MAX, yl[N_S + i]);
    }
    dd->d[D_X_LO] = ex[0];
    dd->d[D_X_HI] = ex[1];
    return rc;
}

static void outputs(gf_data *dd)
{
    dd->val[V_X] = dd->y[0];
    dd->val[V_V] = dd->y[1];
    for (int i = 0; i < 4; ++i) dd->val[V_STM_XX + i] = dd->d[D_STM + i];
    dd->val[V_X_LO] = dd->d[D_X_LO];
    dd->val[V_X_HI] = dd->d[D_X_HI];
}

static const gf_model forced_van_der_pol = {
    .model_name = "ForcedVanDerPol",
    .model_identifier = "ForcedVanDerPol",
    .guid = "{5b1e7c2d-93a4-4f06-8e21-c4d7a9b30f61}",
    .description = "The forced van der Pol oscillator, whose periodic orbit has a Neimark-Sacker bifurcation "
                   "(a test model)",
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

const gf_model *gf_model_definition(void) { return &forced_van_der_pol; }

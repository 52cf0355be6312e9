/* spur_gear_mesh.c -- the SpurGearMesh model. See spur_gear_mesh.h. */
#include "spur_gear_mesh.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "gear_physics.h"
#include "integrator.h"
#include "semi_analytic.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Continuous state: x, v, then two tangent vectors (w1, w2). */
enum { Y_X, Y_V, Y_W1X, Y_W1V, Y_W2X, Y_W2V, N_Y };
/* Discrete state. */
enum { D_MODE, D_H, D_STEPS, D_REJECTED, D_EVENTS, D_UNBOUNDED, D_B_EFF, D_LYAP1, D_LYAP2, D_SURFACE,
       D_STM, D_X_LO = D_STM + 4, D_X_HI, N_D };
/* D_MODE is the contact region; D_SURFACE (semi-analytic integrator) is +1/-1
 * when a switching left the state exactly on the surface x = +b'/-b'. */
enum { METHOD_SEMI_ANALYTIC = 0, METHOD_DOP853 = 1 };
/* d[D_H .. D_EVENTS] is the integrator's statistics array (integrator.h). */
typedef char sgm_stats_layout[(D_STEPS - D_H == GF_ODE_STEPS && D_REJECTED - D_H == GF_ODE_REJECTED
                               && D_EVENTS - D_H == GF_ODE_EVENTS) ? 1 : -1];

/* Default work limit of one doStep (max_steps_per_call): about 10 s of work on the 2-core EPYC VM it was
 * measured on (`python -m gearfmu.bench --work-limit`); DOP853 (method = 1) takes 0.8-1.4 us a step, the semi-analytic integrator ~0.08 us a piece. */
#define MAX_STEPS_DEFAULT 7e6

#define R GF_REAL
#define I GF_INTEGER
#define NONE (-INFINITY), INFINITY
/* PAR(name, type, start, unit, display unit, description, min, max, flags) */
#define PAR(name, type, start, unit, dunit, desc, ...) \
    { name, type, GF_PARAMETER, GF_FIXED, start, unit, dunit, desc, __VA_ARGS__ }
#define OUT(name, type, desc, unit, flags) \
    { name, type, GF_OUTPUT, GF_CONTINUOUS, 0.0, unit, NULL, desc, NONE, flags }
#define DOUT(name, type, desc, flags) \
    { name, type, GF_OUTPUT, GF_DISCRETE, 0.0, NULL, NULL, desc, NONE, flags }
#define LOC(name, desc) { name, GF_REAL, GF_LOCAL, GF_CONTINUOUS, 0.0, NULL, NULL, desc, NONE, 0 }
/* What each tangents setting computes (the `tangents` parameter). */
enum { TANGENTS_NONE = 0, TANGENTS_LYAPUNOV = 1, TANGENTS_ALL = 2 };
#define OFF_BELOW_1 " (NaN with tangents = 0)"
#define OFF_BELOW_2 " (NaN with tangents < 2)"

#define SGM_ENTRY(id, ...) [SGM_##id] = __VA_ARGS__,
static const gf_variable vars[SGM_N_VARS] = { SGM_VARIABLES(SGM_ENTRY) };
#undef SGM_ENTRY

#undef R
#undef I
#undef NONE
#undef PAR
#undef OUT
#undef DOUT
#undef LOC
#undef OFF_BELOW_1
#undef OFF_BELOW_2

/* <ModelStructure>: b' and everything computed from it read the temperatures directly; the state does not. */
#define TEMPS "dT dT_2 dT_h"
#define DB_FROM "module z1 z2 alpha gamma split_temperatures gamma_2 gamma_h " TEMPS
#define BEFF_FROM "b b_c " DB_FROM
static const gf_dependency dependencies[] = {
    { "x", NULL, "x0" },
    { "v", NULL, "v0" },
    { "b_eff", TEMPS, BEFF_FROM },
    { "delta_b", TEMPS, DB_FROM },
    { "mesh_force", TEMPS, "s s2 s3 omega_h x0 " BEFF_FROM },
    { "contact", TEMPS, "x0 v0 " BEFF_FROM },
    { "x_lo", NULL, "x0" },
    { "x_hi", NULL, "x0" },
};

static const gf_unit units[] = {
    { "m", 1.0, 0.0, 1, 0, 0, 0, 0 },
    { "K", 1.0, 0.0, 0, 0, 0, 1, 0 },
    { "1/K", 1.0, 0.0, 0, 0, 0, -1, 0 },
    { "rad", 1.0, 0.0, 0, 0, 0, 0, 1 },
};

static const gf_display_unit display_units[] = {
    { "mm", "m", 1000.0, 0.0 },
    { "deg", "rad", 57.29577951308232, 0.0 },
};

/* ---- derived quantities ---------------------------------------------------- */

/* Eq. (27) as the semi-analytic integrator's system: kappa = k(t), F = F_m + F_h w^2 sin(w t + phi_h). */
static int prepare_tables(gf_data *dd, gf_msg *msg)
{
    const double *p = dd->val;
    const double w = p[SGM_OMEGA_H], amp = p[SGM_F_H] * w * w;
    gf_sa_system sys;
    memset(&sys, 0, sizeof sys);
    sys.zeta = p[SGM_XI];
    sys.w = w;
    sys.kc[0] = 1.0;
    sys.kc[1] = p[SGM_S];
    sys.kc[2] = p[SGM_S2];
    sys.kc[3] = p[SGM_S3];
    sys.fc[0] = p[SGM_F_M];
    sys.fc[1] = amp * sin(p[SGM_PHI_H]);
    sys.fs[1] = amp * cos(p[SGM_PHI_H]);
    return gf_sa_prepare((gf_sa_tables *)dd->work, &sys, msg);
}

/* The thermal strains of pinion, wheel and housing (split_temperatures = 1). */
static gf_thermal_strains strains(const double *p)
{
    gf_thermal_strains e;
    e.pinion = p[SGM_DT] * p[SGM_GAMMA];
    e.wheel = p[SGM_DT_2] * p[SGM_GAMMA_2];
    e.housing = p[SGM_DT_H] * p[SGM_GAMMA_H];
    return e;
}

/* Delta_b1: eq. (6) at dT, or (split temperatures) its generalisation to pinion, wheel and housing. */
static double backlash_reduction(const double *p)
{
    if (p[SGM_SPLIT] == 0.0)
        return gf_thermal_backlash_reduction(p[SGM_DT], p[SGM_GAMMA], p[SGM_MODULE], p[SGM_Z1], p[SGM_Z2],
                                             p[SGM_ALPHA]);
    return gf_backlash_reduction(strains(p), p[SGM_MODULE], p[SGM_Z1], p[SGM_Z2], p[SGM_ALPHA]);
}

static int prepare(gf_data *dd, gf_msg *msg)
{
    const double *p = dd->val;
    const double db = backlash_reduction(p);
    const double b_eff = p[SGM_B] - db / (2.0 * p[SGM_B_C]);
    if (!(b_eff >= 0.0) && p[SGM_SPLIT] != 0.0)
        return gf_msg_set(msg, GF_ERROR,
                          "thermal interference: the thermal expansion closed the backlash at dT = %g K (pinion), "
                          "dT_2 = %g K (wheel), dT_h = %g K (housing) (Delta_b1 = %.6g mm exceeds the nominal "
                          "backlash 2*b*b_c = %.6g mm), giving b' = b_eff = %.6g < 0",
                          p[SGM_DT], p[SGM_DT_2], p[SGM_DT_H], 1e3 * db, 2e3 * p[SGM_B] * p[SGM_B_C], b_eff);
    if (!(b_eff >= 0.0))
        return gf_msg_set(msg, GF_ERROR,
                          "thermal interference: the thermal expansion closed the backlash at dT = %g K "
                          "(Delta_b1 = %.6g mm exceeds the nominal backlash 2*b*b_c = %.6g mm), "
                          "giving b' = b_eff = %.6g < 0; the largest admissible dT for this gear is %.6g K",
                          p[SGM_DT], 1e3 * db, 2e3 * p[SGM_B] * p[SGM_B_C], b_eff,
                          gf_thermal_limit(2.0 * p[SGM_B] * p[SGM_B_C], p[SGM_GAMMA], p[SGM_MODULE], p[SGM_Z1],
                                           p[SGM_Z2], p[SGM_ALPHA]));
    if (b_eff != dd->d[D_B_EFF]) {
        /* The contact surfaces moved: re-select the region of the current state. */
        dd->d[D_B_EFF] = b_eff;
        dd->d[D_MODE] = gf_dead_zone_region(dd->y[Y_X], dd->y[Y_V], b_eff);
        dd->d[D_SURFACE] = 0.0;
    }
    dd->val[SGM_B_EFF] = b_eff;
    dd->val[SGM_DELTA_B] = db;
    return (p[SGM_METHOD] == METHOD_SEMI_ANALYTIC) ? prepare_tables(dd, msg) : GF_OK;
}

/* A restored state: every discrete field in its range (values and finiteness are checked by the layer). */
static int check_state(const gf_data *dd, gf_msg *msg)
{
    const double *d = dd->d;
    int rc = gf_check_contact_state(d[D_MODE], d + D_H, d[D_UNBOUNDED], d[D_B_EFF], msg);
    if (rc == GF_OK) rc = gf_check_sign_code("contact surface", d[D_SURFACE], msg);
    if (rc == GF_OK && !(d[D_X_LO] <= d[D_X_HI]))
        rc = gf_msg_set(msg, GF_ERROR, "x_lo = %g > x_hi = %g is invalid", d[D_X_LO], d[D_X_HI]);
    return rc;
}

static void init_state(gf_data *dd)
{
    const double *p = dd->val;
    double *y = dd->y, *d = dd->d;
    y[Y_X] = p[SGM_X0];
    y[Y_V] = p[SGM_V0];
    y[Y_W1X] = 1.0; y[Y_W1V] = 0.0;
    y[Y_W2X] = 0.0; y[Y_W2V] = 1.0;
    d[D_MODE] = gf_dead_zone_region(y[Y_X], y[Y_V], d[D_B_EFF]);
    d[D_H] = 0.0;
    d[D_STEPS] = d[D_REJECTED] = d[D_EVENTS] = 0.0;
    d[D_UNBOUNDED] = 0.0;
    d[D_LYAP1] = d[D_LYAP2] = 0.0;
    d[D_SURFACE] = 0.0;
    d[D_STM] = d[D_STM + 3] = 1.0;
    d[D_STM + 1] = d[D_STM + 2] = 0.0;
    d[D_X_LO] = d[D_X_HI] = y[Y_X];
}

/* ---- right-hand side and switching ----------------------------------------- */

typedef struct {
    double s1, s2, s3, two_xi, F_m, F_h_w2, w, cphi, sphi, b;
    int mode;
} mesh_ctx;

static void rhs(void *vc, double t, const double *y, double *f, double *J)
{
    const mesh_ctx *c = (const mesh_ctx *)vc;
    const double th = c->w * t;
    const double co = cos(th), si = sin(th);
    const double k = gf_stiffness_series3(co, c->s1, c->s2, c->s3);
    const double force = c->F_m + c->F_h_w2 * (si * c->cphi + co * c->sphi);
    const double fp = gf_dead_zone_branch(c->mode, y[Y_X], c->b);
    f[Y_X] = y[Y_V];
    f[Y_V] = force - c->two_xi * y[Y_V] - k * fp;
    if (J) {
        J[0] = 0.0;
        J[1] = 1.0;
        J[2] = (c->mode != GF_SEPARATED) ? -k : 0.0;
        J[3] = -c->two_xi;
    }
}

/* g > 0 inside the current region: g[0] for the upper surface x = b',
 * g[1] for the lower surface x = -b'. */
static void switching(void *vc, double t, const double *y, double *g)
{
    const mesh_ctx *c = (const mesh_ctx *)vc;
    const double x = y[Y_X];
    (void)t;
    switch (c->mode) {
    case GF_DRIVE_SIDE: g[0] = x - c->b; g[1] = 1.0; break;
    case GF_BACK_SIDE: g[0] = 1.0; g[1] = -x - c->b; break;
    default: g[0] = c->b - x; g[1] = x + c->b; break;
    }
}

static void on_switch(void *vc, double t, const double *y, size_t which)
{
    mesh_ctx *c = (mesh_ctx *)vc;
    (void)t; (void)y;
    if (c->mode == GF_SEPARATED)
        c->mode = (which == 0) ? GF_DRIVE_SIDE : GF_BACK_SIDE;
    else
        c->mode = GF_SEPARATED;
}

static void resync(void *vc, double t, const double *y)
{
    mesh_ctx *c = (mesh_ctx *)vc;
    (void)t;
    c->mode = gf_dead_zone_region(y[Y_X], y[Y_V], c->b);
}

/* DOP853 with contact-event location (method = 1). */
static int do_step_dop853(gf_data *dd, double t_end, gf_msg *msg)
{
    const double *p = dd->val;
    double *d = dd->d;
    mesh_ctx c;
    c.s1 = p[SGM_S];
    c.s2 = p[SGM_S2];
    c.s3 = p[SGM_S3];
    c.two_xi = 2.0 * p[SGM_XI];
    c.F_m = p[SGM_F_M];
    c.w = p[SGM_OMEGA_H];
    c.F_h_w2 = p[SGM_F_H] * c.w * c.w;
    c.cphi = cos(p[SGM_PHI_H]);
    c.sphi = sin(p[SGM_PHI_H]);
    c.b = d[D_B_EFF];
    /* Without backlash f'(x) = x is smooth: one region, no switching. */
    c.mode = (c.b > 0.0) ? (d[D_MODE] > 0.0) - (d[D_MODE] < 0.0) : GF_DRIVE_SIDE; /* by sign: see do_step_semi_analytic */

    /* y and two more tangent vectors, the columns of the state-transition matrix (not renormalised) */
    double yl[N_Y + 4];
    memcpy(yl, dd->y, N_Y * sizeof(double));
    yl[N_Y] = 1.0; yl[N_Y + 1] = 0.0; yl[N_Y + 2] = 0.0; yl[N_Y + 3] = 1.0;
    double ex[2] = { dd->y[Y_X], dd->y[Y_X] };
    const int tangents = (int)p[SGM_TANGENTS];
    int stm_exp = 0;
    const gf_ode ode = {
        .n = 2,
        .n_tan = (tangents == TANGENTS_ALL) ? 4 : (tangents == TANGENTS_LYAPUNOV) ? 2 : 0,
        .n_gs = (tangents == TANGENTS_NONE) ? 0 : 2,
        .free_exp2 = &stm_exp,
        .extreme_index = (tangents == TANGENTS_ALL) ? Y_X : -1,
        .extremes = ex,
        .n_g = (c.b > 0.0) ? 2 : 0,
        .ctx = &c,
        .rhs = rhs,
        .switching = switching,
        .on_switch = on_switch,
        .resync = resync,
        .rtol = p[SGM_RTOL],
        .atol = p[SGM_ATOL],
        .h_max = fmin(2.0 * M_PI / c.w, 2.0 * M_PI) / 8.0,
        .y_max = p[SGM_X_MAX],
        .max_steps = p[SGM_MAX_STEPS],
        .bound_first = 0,
        .bound_count = 2,
    };

    const int rc = gf_ode_integrate(&ode, &dd->time, yl, t_end, d + D_H, d + D_LYAP1, msg);
    memcpy(dd->y, yl, N_Y * sizeof(double));
    static const int slot[4] = { D_STM, D_STM + 2, D_STM + 1, D_STM + 3 }; /* columns (dx, dv)/dx0, /dv0 */
    for (int i = 0; i < 4 && tangents == TANGENTS_ALL; ++i) {
        const double v = ldexp(yl[N_Y + i], stm_exp);
        d[slot[i]] = isfinite(v) ? v : copysign(DBL_MAX, yl[N_Y + i]); /* saturated beyond the double range */
    }
    if (tangents == TANGENTS_ALL) {
        d[D_X_LO] = ex[0];
        d[D_X_HI] = ex[1];
    }

    if (c.b > 0.0) d[D_MODE] = c.mode;
    else d[D_MODE] = gf_dead_zone_region(dd->y[Y_X], dd->y[Y_V], 0.0);
    if (rc == GF_DISCARD && fabs(dd->y[Y_X]) > p[SGM_X_MAX]) d[D_UNBOUNDED] = 1.0;
    return rc;
}

/* The semi-analytic integrator (method = 0). */
static int do_step_semi_analytic(gf_data *dd, double t_end, gf_msg *msg)
{
    const double *p = dd->val;
    double *y = dd->y, *d = dd->d;
    /* region and surface by sign: a restored state is finite but need not hold small integers there */
    gf_sa_state s;
    memset(&s, 0, sizeof s);
    s.t = dd->time;
    s.x = y[Y_X];
    s.v = y[Y_V];
    s.w[0] = y[Y_W1X]; s.w[1] = y[Y_W1V];
    s.w[2] = y[Y_W2X]; s.w[3] = y[Y_W2V];
    s.region = (d[D_MODE] > 0.0) - (d[D_MODE] < 0.0);
    s.surface = (d[D_SURFACE] > 0.0) - (d[D_SURFACE] < 0.0);
    s.tangents = (int)p[SGM_TANGENTS];
    gf_sa_counts n = { d[D_STEPS], d[D_EVENTS], { d[D_LYAP1], d[D_LYAP2] }, p[SGM_MAX_STEPS] };
    const int rc = gf_sa_advance((gf_sa_tables *)dd->work, &s, t_end, d[D_B_EFF], p[SGM_X_MAX], &n, msg);
    if (rc == GF_ERROR) return rc;
    dd->time = s.t;
    y[Y_X] = s.x;
    y[Y_V] = s.v;
    y[Y_W1X] = s.w[0]; y[Y_W1V] = s.w[1];
    y[Y_W2X] = s.w[2]; y[Y_W2V] = s.w[3];
    d[D_MODE] = s.region;
    d[D_SURFACE] = s.surface;
    d[D_STEPS] = n.pieces;
    d[D_EVENTS] = n.events;
    d[D_LYAP1] = n.lyap[0];
    d[D_LYAP2] = n.lyap[1];
    d[D_H] = ((const gf_sa_tables *)dd->work)->h;
    if (s.tangents == TANGENTS_ALL) {
        memcpy(d + D_STM, s.stm, sizeof s.stm);
        d[D_X_LO] = s.x_lo;
        d[D_X_HI] = s.x_hi;
    }
    if (rc == GF_DISCARD) d[D_UNBOUNDED] = 1.0;
    return rc;
}

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    if (dd->d[D_UNBOUNDED] != 0.0)
        return gf_msg_set(msg, GF_DISCARD,
                          "the motion became unbounded (|x| > x_max = %g) at t = %.17g; "
                          "reset the FMU or restore an earlier FMU state", dd->val[SGM_X_MAX], dd->time);
    return (dd->val[SGM_METHOD] == METHOD_SEMI_ANALYTIC) ? do_step_semi_analytic(dd, t_end, msg)
                                                          : do_step_dop853(dd, t_end, msg);
}

/* The right-hand side's excitation F_m + F_h w^2 sin(w t + phi_h). */
static double forcing(const double *p, double t)
{
    const double w = p[SGM_OMEGA_H];
    return p[SGM_F_M] + p[SGM_F_H] * w * w * sin(w * t + p[SGM_PHI_H]);
}

static void outputs(gf_data *dd)
{
    const double *p = dd->val, *y = dd->y, *d = dd->d;
    double *o = dd->val;
    const double b = d[D_B_EFF];
    const double th = p[SGM_OMEGA_H] * dd->time;
    const double k = gf_stiffness_series3(cos(th), p[SGM_S], p[SGM_S2], p[SGM_S3]);
    o[SGM_X] = y[Y_X];
    o[SGM_V] = y[Y_V];
    o[SGM_MESH_FORCE] = k * gf_dead_zone(y[Y_X], b);
    o[SGM_DER_V] = forcing(p, dd->time) - 2.0 * p[SGM_XI] * y[Y_V] - o[SGM_MESH_FORCE];
    o[SGM_GAP_DRIVE] = y[Y_X] - b;
    o[SGM_GAP_BACK] = y[Y_X] + b;
    o[SGM_CONTACT] = (b > 0.0) ? d[D_MODE] : gf_dead_zone_region(y[Y_X], y[Y_V], 0.0);
    const int tangents = (int)p[SGM_TANGENTS];
    const double off = NAN; /* outputs the tangents setting leaves out */
    o[SGM_LYAP_SUM] = (tangents >= TANGENTS_LYAPUNOV) ? d[D_LYAP1] : off;
    o[SGM_LYAP_SUM2] = (tangents >= TANGENTS_LYAPUNOV) ? d[D_LYAP2] : off;
    o[SGM_N_STEPS] = d[D_STEPS];
    o[SGM_N_EVENTS] = d[D_EVENTS];
    for (int i = 0; i < 4; ++i) o[SGM_STM_XX + i] = (tangents == TANGENTS_ALL) ? d[D_STM + i] : off;
    o[SGM_X_LO] = (tangents == TANGENTS_ALL) ? d[D_X_LO] : off;
    o[SGM_X_HI] = (tangents == TANGENTS_ALL) ? d[D_X_HI] : off;
}

/* ---- Model Exchange: eq. (27) as x' = v, v' = der(v), with the contact switchings as event indicators ---- */

static const size_t me_states[] = { SGM_X, SGM_V };
static const size_t me_derivatives[] = { SGM_V, SGM_DER_V };
static const size_t me_indicators[] = { SGM_GAP_DRIVE, SGM_GAP_BACK };

/* Under Model Exchange the outputs and derivatives read the states x and v and the temperature inputs. */
static const gf_dependency me_dependencies[] = {
    { "x", "x", "x0" },
    { "v", "v", "v0" },
    { "der(v)", "x v " TEMPS, "xi F_m F_h omega_h phi_h s s2 s3 x0 v0 " BEFF_FROM },
    { "mesh_force", "x " TEMPS, "s s2 s3 omega_h x0 " BEFF_FROM },
    { "contact", "x v " TEMPS, "x0 v0 " BEFF_FROM },
    { "gap_drive", "x " TEMPS, "x0 " BEFF_FROM },
    { "gap_back", "x " TEMPS, "x0 " BEFF_FROM },
};
#undef BEFF_FROM
#undef DB_FROM
#undef TEMPS

static void me_eval(gf_data *dd)
{
    double *o = dd->val;
    const double x = o[SGM_X], v = o[SGM_V], b = o[SGM_B_EFF];
    const double k = gf_stiffness_series3(cos(o[SGM_OMEGA_H] * dd->time), o[SGM_S], o[SGM_S2], o[SGM_S3]);
    o[SGM_MESH_FORCE] = k * gf_dead_zone(x, b);
    o[SGM_DER_V] = forcing(o, dd->time) - 2.0 * o[SGM_XI] * v - o[SGM_MESH_FORCE];
    o[SGM_CONTACT] = gf_dead_zone_region(x, v, b);
    o[SGM_GAP_DRIVE] = x - b;
    o[SGM_GAP_BACK] = x + b;
    for (size_t i = 0; i < SGM_N_VARS; ++i)
        if (vars[i].flags & GF_CS_ONLY) o[i] = NAN; /* the FMU's own integration computes these */
}

/* d(Delta_b1)/d(known): nonzero for the temperature inputs only. */
static double thermal_rate(const double *p, size_t known)
{
    if (p[SGM_SPLIT] == 0.0)
        return known == SGM_DT ? gf_thermal_backlash_rate(p[SGM_DT], p[SGM_GAMMA], p[SGM_MODULE], p[SGM_Z1],
                                                          p[SGM_Z2], p[SGM_ALPHA]) : 0.0;
    if (known != SGM_DT && known != SGM_DT_2 && known != SGM_DT_H) return 0.0;
    double r[3];
    gf_backlash_reduction_rates(strains(p), p[SGM_MODULE], p[SGM_Z1], p[SGM_Z2], p[SGM_ALPHA], r);
    return known == SGM_DT ? p[SGM_GAMMA] * r[0] : known == SGM_DT_2 ? p[SGM_GAMMA_2] * r[1] : p[SGM_GAMMA_H] * r[2];
}

/* d(unknown)/d(known) for eq. (27): f'(x) has slope 1 in contact (region +-1) and 0 in the gap; b' moves with dT
 * at db'/ddT = -(dDelta_b1/ddT) / (2 b_c), and f' moves against it (df'/db' = -region). */
static double partial(const gf_data *dd, size_t unknown, size_t known)
{
    const double *p = dd->val;
    const double x = p[SGM_X], b = p[SGM_B_EFF];
    const int region = gf_dead_zone_region(x, p[SGM_V], b);
    const double k = gf_stiffness_series3(cos(p[SGM_OMEGA_H] * dd->time), p[SGM_S], p[SGM_S2], p[SGM_S3]);
    const double rate = thermal_rate(p, known); /* d(Delta_b1)/d(known) */
    const double db = -rate / (2.0 * p[SGM_B_C]); /* db'/d(known) */
    const double dx = known == SGM_X ? 1.0 : 0.0;
    const double dforce = k * (region != 0 ? dx : 0.0) - k * region * db; /* d(k f')/d(known) */
    switch (unknown) {
    case SGM_DER_V: return -dforce - (known == SGM_V ? 2.0 * p[SGM_XI] : 0.0);
    case SGM_MESH_FORCE: return dforce;
    case SGM_B_EFF: return db;
    case SGM_DELTA_B: return rate;
    case SGM_GAP_DRIVE: return dx - db;
    case SGM_GAP_BACK: return dx + db;
    default: return 0.0; /* x, v (by other knowns), the piecewise-constant contact, the CS-only outputs */
    }
}

/* Earlier releases (CHANGELOG.md). */
static const gf_release releases[] = {
    { "{dca796c6-a97b-4dc7-ac2a-9055cb94a635}", "1.2.0",
      "module, b_c and delta_b are in m since 2.0.0 (they were in mm)", 0 },
    { "{5f0c2b7e-3d41-4c8a-9e6b-71a2d4c0e913}", "2.0.0",
      "2.1.0 added the parameter tangents (a state holds one more variable)", 0 },
    { "{c3a8e41d-7b25-4f96-8d0e-2e5b9a17f604}", "2.1.0", NULL, SGM_N_VARS_2_2 }, /* its states restore */
    { "{8e2f6d14-5a9c-4b73-a1d8-3c70e95b2f46}", "2.1.1", NULL, SGM_N_VARS_2_2 }, /* 2.2.0: same layout */
    { "{34b459e9-da8a-4eff-9d20-b65053df4b22}", "2.2.0", NULL, SGM_N_VARS_2_2 }, /* 2.3.0 appended der(v), gaps */
    { "{5b1f7c3e-92d4-4e8a-b6c0-7d3a1e9f4c28}", "2.3.0", NULL, SGM_N_VARS_2_3 }, /* 2.4.0 appended split temperatures */
};

/* Terminals (FMI 3.0 terminalsAndIcons.xml; the FMI 2.0 names map to them as README.md tabulates). */
static const gf_terminal_member heat_port[] = {
    { "dT", "dT", "signal" },
};
static const gf_terminal terminals[] = {
    { "heat_port", GF_HEAT_PORT,
      "The temperature rise of the gears that sets the thermal backlash (this dimensionless model has no "
      "heat flow)",
      heat_port, sizeof heat_port / sizeof heat_port[0] },
};

static const gf_model spur_gear_mesh = {
    .model_name = "SpurGearMesh",
    .model_identifier = "SpurGearMesh",
    .guid = "{4646b9dc-4fa7-4343-8743-bc8322890147}",
    .description = "Dimensionless spur gear mesh with time-varying stiffness, transmission-error excitation "
                   "and thermal backlash (eq. 27), integrated semi-analytically (exact linear maps between "
                   "contact switchings) or by DOP853 with contact-event location",
    .version = "2.4.0",
    .releases = releases, .n_releases = sizeof releases / sizeof releases[0],
    .vars = vars, .n_vars = SGM_N_VARS,
    .terminals = terminals, .n_terminals = sizeof terminals / sizeof terminals[0],
    .units = units, .n_units = sizeof units / sizeof units[0],
    .display_units = display_units, .n_display_units = sizeof display_units / sizeof display_units[0],
    .n_y = N_Y, .n_d = N_D,
    .work_size = sizeof(gf_sa_tables),
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    .experiment = { 0.0, 20.0 * M_PI, 2.0 * M_PI / 50.0 }, /* ten forcing periods at omega_h = 1 */
    .tolerance_vr = SGM_RTOL,
    .prepare = prepare,
    .check_state = check_state,
    .init_state = init_state,
    .do_step = do_step,
    .outputs = outputs,
    .n_x = 2, .x_vr = me_states, .dx_vr = me_derivatives,
    .n_z = 2, .z_vr = me_indicators,
    .me_dependencies = me_dependencies, .n_me_dependencies = sizeof me_dependencies / sizeof me_dependencies[0],
    .me_eval = me_eval,
    .partial = partial,
};

const gf_model *gf_model_definition(void)
{
    return &spur_gear_mesh;
}

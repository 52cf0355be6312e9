/* spur_gear_mesh_coupling.c -- the SpurGearMeshCoupling model. See spur_gear_mesh_coupling.h. */
#include "spur_gear_mesh_coupling.h"

#include <math.h>

#include "gear_mesh.h"
#include "gear_physics.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The extrapolated inputs, in this order in the discrete state (derivatives, step-end values); in_vr below holds
 * their value references. */
enum { IN_PHI1, IN_W1, IN_PHI2, IN_W2, IN_DT, IN_DT2, IN_DTH, N_IN };

enum {
    D_DER = 0,                 /* N_IN derivatives for the next doStep (fmi2SetRealInputDerivatives) */
    D_PHI1_SET = D_DER + N_IN, /* 1: the derivative of phi_1 was set and replaces w_1 as its slope */
    D_PHI2_SET,
    D_AVG_VALID,               /* 1 after a step: F_avg and P_avg hold the last step's averages */
    D_F_AVG, D_P_AVG,
    D_END_VALID,               /* 1 after a step: the outputs are evaluated at D_END */
    D_END,                     /* N_IN input values at the step end (extrapolated, or set since) */
    D_PIECES = D_END + N_IN, D_EVENTS,
    D_RB1, D_RB2, D_C, D_SBAR, /* derived by prepare */
    N_D
};

/* Largest mesh phase z1 * dphi_1 of one quadrature piece, divided by the highest stiffness harmonic. */
#define PIECE_PHASE 0.25
/* Default work limit of one doStep: quadrature pieces (about 6 evaluations each; 10^6 pieces take ~0.5 s). */
#define MAX_PIECES_DEFAULT 1e6

#define R GF_REAL
#define I GF_INTEGER
#define NONE (-INFINITY), INFINITY
#define POS 0.0, INFINITY, GF_MIN_EXCL  /* > 0 */
#define NONNEG 0.0, INFINITY, 0         /* >= 0 */
#define FREE NONE, 0                    /* any finite value */
#define PAR(name, type, start, unit, dunit, desc, ...) \
    { name, type, GF_PARAMETER, GF_FIXED, start, unit, dunit, desc, __VA_ARGS__ }
#define INP(name, start, unit, desc, flags) { name, R, GF_INPUT, GF_CONTINUOUS, start, unit, NULL, desc, NONE, flags }
#define OUT(name, type, var, unit, desc, flags) { name, type, GF_OUTPUT, var, 0.0, unit, NULL, desc, NONE, flags }
#define LOC(name, unit, desc) { name, R, GF_LOCAL, GF_CONTINUOUS, 0.0, unit, NULL, desc, NONE, 0 }
#define INPUT(name, start, desc) INP(name, start, "K", desc, 0)

#define SMC_VARIABLES_ENTRY(id, ...) [SMC_##id] = __VA_ARGS__,
static const gf_variable vars[SMC_N_VARS] = { SMC_VARIABLES(SMC_VARIABLES_ENTRY) };
#undef SMC_VARIABLES_ENTRY

#undef R
#undef I
#undef NONE
#undef POS
#undef NONNEG
#undef FREE
#undef PAR
#undef INP
#undef OUT
#undef LOC
#undef INPUT

/* <ModelStructure>: the averaged outputs are computed by doStep and read no input directly; the
 * instantaneous ones are functions of the current inputs. */
#define GEOMETRY "module z1 z2 alpha"
#define BEFF_FROM "backlash gamma split_temperatures gamma_2 gamma_h " GEOMETRY " dT dT_2 dT_h"
#define STIFFNESS "k_m z1 s_1 s_2 s_3 s_4 s_5 psi_1 psi_2 psi_3 psi_4 psi_5"
#define FORCE_FROM "I_1 I_2 xi e_a psi_e " STIFFNESS " " BEFF_FROM " phi_1 w_1 phi_2 w_2"
#define X_FROM GEOMETRY " e_a psi_e phi_1 phi_2"
static const gf_dependency dependencies[] = {
    { "tau_1", NULL, FORCE_FROM },
    { "tau_2", NULL, FORCE_FROM },
    { "F_mesh", NULL, FORCE_FROM },
    { "P_loss", NULL, "mu ha " FORCE_FROM },
    { "dte", "phi_1 phi_2", X_FROM },
    { "contact", "phi_1 w_1 phi_2 w_2 dT dT_2 dT_h", X_FROM " w_1 w_2 backlash gamma split_temperatures gamma_2 gamma_h dT dT_2 dT_h" },
    { "b_eff", "dT dT_2 dT_h", BEFF_FROM },
    { "delta_b", "dT dT_2 dT_h", "gamma split_temperatures gamma_2 gamma_h " GEOMETRY " dT dT_2 dT_h" },
    { "k_mesh", "phi_1", STIFFNESS " phi_1" },
};
#undef GEOMETRY
#undef BEFF_FROM
#undef STIFFNESS
#undef FORCE_FROM
#undef X_FROM

/* The shared parameter block (gear_mesh.h) sits at the same offsets from module. */
typedef char smc_gear_layout[(SMC_MU - SMC_MODULE == GF_MESH_P_MU && SMC_S_1 - SMC_MODULE == GF_MESH_P_S_1
                              && SMC_BACKLASH - SMC_MODULE == GF_MESH_P_BACKLASH) ? 1 : -1];

static const size_t in_vr[N_IN] = { SMC_PHI_1, SMC_W_1, SMC_PHI_2, SMC_W_2, SMC_DT, SMC_DT_2, SMC_DT_H };

/* The index of input vr in in_vr (every Real input is one of them). */
static size_t input_index(size_t vr)
{
    size_t k = 0;
    while (k + 1 < N_IN && in_vr[k] != vr) ++k;
    return k;
}

/* The split temperatures of p with the wheel's and housing's rises dT2, dTh (t: GF_MESH_N_TEMPERATURES values). */
static const double *temps_at(const double *p, double dT2, double dTh, double *t)
{
    for (int i = 0; i < GF_MESH_N_TEMPERATURES; ++i) t[i] = p[SMC_SPLIT + i];
    t[GF_MESH_T_DT_2] = dT2;
    t[GF_MESH_T_DT_H] = dTh;
    return t;
}

/* Delta_b1 and b' at the temperature rises of pinion, wheel and housing (u: the inputs, in_vr order). */
static double delta_b(const double *p, const double *u)
{
    double t[GF_MESH_N_TEMPERATURES];
    return gf_mesh_delta_b_split(p + SMC_MODULE, temps_at(p, u[IN_DT2], u[IN_DTH], t), u[IN_DT]);
}

static double b_eff_temps(const double *p, double dT, double dT2, double dTh)
{
    double t[GF_MESH_N_TEMPERATURES];
    return gf_mesh_b_eff_split(p + SMC_MODULE, temps_at(p, dT2, dTh, t), dT);
}

static int interference(const double *p, double dT, double dT2, double dTh, const char *when, gf_msg *msg,
                        int status)
{
    double t[GF_MESH_N_TEMPERATURES];
    return gf_mesh_interference_split(p + SMC_MODULE, temps_at(p, dT2, dTh, t), dT, when, msg, status);
}

/* The inputs in in_vr order. */
static void inputs_of(const double *p, double *u)
{
    for (int i = 0; i < N_IN; ++i) u[i] = p[in_vr[i]];
}

static int prepare(gf_data *dd, gf_msg *msg)
{
    const double *p = dd->val;
    double *d = dd->d;
    if (!(b_eff_temps(p, p[SMC_DT], p[SMC_DT_2], p[SMC_DT_H]) >= 0.0))
        return interference(p, p[SMC_DT], p[SMC_DT_2], p[SMC_DT_H], "", msg, GF_ERROR);
    gf_spur_geometry g;
    gf_spur_geometry_of(p[SMC_MODULE], p[SMC_Z1], p[SMC_Z2], p[SMC_ALPHA], p[SMC_HA], &g);
    d[D_RB1] = g.rb1;
    d[D_RB2] = g.rb2;
    d[D_C] = gf_mesh_damping(p[SMC_XI], p[SMC_K_M], gf_mesh_equivalent_mass(p[SMC_I_1], p[SMC_I_2], g.rb1, g.rb2));
    d[D_SBAR] = gf_mean_sliding_distance(&g);
    gf_mesh_phases_update((gf_mesh_phases *)dd->work, p + SMC_PSI_1, p[SMC_PSI_E]);
    return GF_OK;
}

static int check_flag(const char *what, double f, gf_msg *msg)
{
    if (f == 0.0 || f == 1.0) return GF_OK;
    return gf_msg_set(msg, GF_ERROR, "%s = %g is invalid: it must be 0 or 1", what, f);
}

/* A restored state: flags 0/1, whole counters, an admissible step-end temperature. */
static int check_state(const gf_data *dd, gf_msg *msg)
{
    const double *d = dd->d;
    int rc = check_flag("phi_1 slope flag", d[D_PHI1_SET], msg);
    if (rc == GF_OK) rc = check_flag("phi_2 slope flag", d[D_PHI2_SET], msg);
    if (rc == GF_OK) rc = check_flag("average flag", d[D_AVG_VALID], msg);
    if (rc == GF_OK) rc = check_flag("step-end flag", d[D_END_VALID], msg);
    if (rc == GF_OK) rc = gf_check_counter("n_pieces", d[D_PIECES], msg);
    if (rc == GF_OK) rc = gf_check_counter("n_events", d[D_EVENTS], msg);
    /* A step-end dT whose clearance is closed is no corruption: the instance can hold it (an input derivative that
     * extrapolates into interference), and the next doStep refuses it without advancing. Found by the fuzzer: a
     * state the instance was in must restore from its own serialization. */
    return rc;
}

static int set_input_derivative(gf_data *dd, size_t vr, int order, double value, gf_msg *msg)
{
    if (order != 1)
        return gf_msg_set(msg, GF_ERROR, "order %d of %s is not interpolated: inputs are extrapolated linearly "
                          "(order 1 only)", order, vars[vr].name);
    const size_t k = input_index(vr); /* vr is a Real input */
    dd->d[D_DER + k] = value;
    if (k == IN_PHI1) dd->d[D_PHI1_SET] = 1.0;
    if (k == IN_PHI2) dd->d[D_PHI2_SET] = 1.0;
    return GF_OK;
}

static void input_set(gf_data *dd, size_t vr)
{
    if (dd->d[D_END_VALID] != 0.0) dd->d[D_END + input_index(vr)] = dd->val[vr];
}

/* The mesh along the extrapolated motion of one step, s in [0, h] from its start. */
typedef struct {
    gf_mesh_law law;
    const double *p;
    double rb1, rb2, sbar, mu;
    double phi1, v1, w1, a1, w2, a2; /* phi_1(s) = phi1 + v1 s, w_i(s) = w_i + a_i s */
    double q0, dq;                   /* q = r_b1 phi_1 - r_b2 phi_2 = q0 + dq s */
    double vrel, dvrel;              /* r_b1 w_1 - r_b2 w_2 = vrel + dvrel s */
    double dT, dTd, b0;              /* dT(s) = dT + dTd s; b0: b' when no temperature moves */
    double t2, t2d, th, thd;         /* dT_2(s) = t2 + t2d s, dT_h(s) = th + thd s */
} coupling_ctx;

typedef struct {
    double x, xd, k, b, f_el, F, P;
} mesh_point;

/* The context at inputs u (N_IN values) and derivatives der (NULL: none, the angles follow the speeds). */
static void make_ctx(const gf_data *dd, const double *u, const double *der, coupling_ctx *c)
{
    const double *p = dd->val, *d = dd->d;
    gf_mesh_law_set(&c->law, (const gf_mesh_phases *)dd->work, p[SMC_Z1], p[SMC_K_M], d[D_C], p[SMC_E_A],
                    p + SMC_S_1);
    c->p = p;
    c->rb1 = d[D_RB1];
    c->rb2 = d[D_RB2];
    c->sbar = d[D_SBAR];
    c->mu = p[SMC_MU];
    const double a1 = der ? der[IN_W1] : 0.0, a2 = der ? der[IN_W2] : 0.0;
    const double v1 = (der && d[D_PHI1_SET] != 0.0) ? der[IN_PHI1] : u[IN_W1];
    const double v2 = (der && d[D_PHI2_SET] != 0.0) ? der[IN_PHI2] : u[IN_W2];
    c->phi1 = u[IN_PHI1];
    c->v1 = v1;
    c->a1 = a1;
    c->w1 = u[IN_W1];
    c->w2 = u[IN_W2];
    c->a2 = a2;
    c->q0 = c->rb1 * u[IN_PHI1] - c->rb2 * u[IN_PHI2];
    c->dq = c->rb1 * v1 - c->rb2 * v2;
    c->vrel = c->rb1 * u[IN_W1] - c->rb2 * u[IN_W2];
    c->dvrel = c->rb1 * a1 - c->rb2 * a2;
    c->dT = u[IN_DT];
    c->dTd = der ? der[IN_DT] : 0.0;
    c->t2 = u[IN_DT2];
    c->t2d = der ? der[IN_DT2] : 0.0;
    c->th = u[IN_DTH];
    c->thd = der ? der[IN_DTH] : 0.0;
    c->b0 = b_eff_temps(p, c->dT, c->t2, c->th);
}

static double b_at(const coupling_ctx *c, double s)
{
    if (c->dTd == 0.0 && c->t2d == 0.0 && c->thd == 0.0) return c->b0;
    return b_eff_temps(c->p, c->dT + c->dTd * s, c->t2 + c->t2d * s, c->th + c->thd * s);
}

/* x(s) alone (for locating contact changes). */
static double x_at(const coupling_ctx *c, double s)
{
    const double phi1 = c->phi1 + s * c->v1;
    const double th = c->law.z1 * phi1;
    const double ce = cos(th) * c->law.cpe - sin(th) * c->law.spe;
    return c->q0 + s * c->dq - c->law.e_a * ce;
}

static void eval(const coupling_ctx *c, double s, mesh_point *m)
{
    const double phi1 = c->phi1 + s * c->v1;
    const double w1 = c->w1 + c->a1 * s, w2 = c->w2 + c->a2 * s;
    const double th = c->law.z1 * phi1, co = cos(th), si = sin(th);
    double e, ed;
    gf_mesh_te(&c->law, co, si, w1, &e, &ed);
    m->x = c->q0 + s * c->dq - e;
    m->xd = c->vrel + c->dvrel * s - ed;
    m->k = c->law.km * (1.0 + gf_mesh_harmonics(&c->law, co, si));
    m->b = b_at(c, s);
    m->f_el = m->k * gf_dead_zone(m->x, m->b);
    m->F = c->law.c * m->xd + m->f_el;
    m->P = c->mu * fabs(m->f_el) * (fabs(w1) + fabs(w2)) * c->sbar;
}

/* 5-point Gauss-Legendre on [a, b]: the integrals of F and P. */
static void gauss(const coupling_ctx *c, double a, double b, double *iF, double *iP)
{
    static const double node[5] = { -0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                    0.9061798459386640 };
    static const double weight[5] = { 0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                      0.4786286704993665, 0.2369268850561891 };
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double sF = 0.0, sP = 0.0;
    for (int i = 0; i < 5; ++i) {
        mesh_point m;
        eval(c, mid + half * node[i], &m);
        sF += weight[i] * m.F;
        sP += weight[i] * m.P;
    }
    *iF += half * sF;
    *iP += half * sP;
}

/* g(s) = x(s) - side * b'(s): its zero in [lo, hi] (g(lo), g(hi) of opposite signs), by bisection. */
static double contact_change(const coupling_ctx *c, double side, double lo, double hi)
{
    const int neg_lo = x_at(c, lo) - side * b_at(c, lo) < 0.0;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi)) break;
        if ((x_at(c, mid) - side * b_at(c, mid) < 0.0) == neg_lo) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* One piece [a, b]: split where the teeth meet or part (|x| = b'), integrate each part. Returns the
 * number of contact changes located. ga, gb: x - b' and x + b' at a (in) and b (out). */
static int piece(const coupling_ctx *c, double a, double b, double g[2], double *iF, double *iP)
{
    const double xb = x_at(c, b), bb = b_at(c, b);
    const double gb[2] = { xb - bb, xb + bb };
    double cut[2];
    int n = 0;
    for (int k = 0; k < 2; ++k)
        if ((g[k] < 0.0) != (gb[k] < 0.0)) cut[n++] = contact_change(c, k == 0 ? 1.0 : -1.0, a, b);
    if (n == 2 && cut[1] < cut[0]) {
        const double t = cut[0];
        cut[0] = cut[1];
        cut[1] = t;
    }
    double from = a;
    for (int k = 0; k < n; ++k) {
        gauss(c, from, cut[k], iF, iP);
        from = cut[k];
    }
    gauss(c, from, b, iF, iP);
    g[0] = gb[0];
    g[1] = gb[1];
    return n;
}

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    const double *p = dd->val;
    double *d = dd->d;
    const double h = t_end - dd->time;
    double u[N_IN];
    inputs_of(p, u);
    coupling_ctx c;
    make_ctx(dd, u, d + D_DER, &c);
    if (!(b_at(&c, h) >= 0.0))
        return interference(p, c.dT + c.dTd * h, c.t2 + c.t2d * h, c.th + c.thd * h,
                            " at the end of the step (the temperatures extrapolated with their derivatives)", msg,
                            GF_INCOMPLETE);
    const int harm = c.law.n_harm > 1 ? c.law.n_harm : 1;
    const double span = c.law.z1 * harm * fabs(c.v1) * h;
    const double n = fmax(1.0, ceil(span / PIECE_PHASE));
    if (!(n <= p[SMC_MAX_STEPS]))
        return gf_msg_set(msg, GF_INCOMPLETE, "the step from t = %.17g of %g s needs %g quadrature pieces "
                          "(mesh phase %g rad), more than max_steps_per_call = %g; the step was not taken: take a "
                          "shorter step", dd->time, h, n, span / harm, p[SMC_MAX_STEPS]);
    const double x0 = x_at(&c, 0.0);
    double g[2] = { x0 - c.b0, x0 + c.b0 };
    double iF = 0.0, iP = 0.0, events = 0.0;
    for (double j = 0.0; j < n; ++j) {
        const double a = h * (j / n), b = (j + 1.0 == n) ? h : h * ((j + 1.0) / n);
        events += piece(&c, a, b, g, &iF, &iP);
    }
    d[D_F_AVG] = iF / h;
    d[D_P_AVG] = iP / h;
    d[D_AVG_VALID] = 1.0;
    d[D_END + IN_PHI1] = c.phi1 + h * c.v1;
    d[D_END + IN_W1] = c.w1 + c.a1 * h;
    d[D_END + IN_PHI2] = u[IN_PHI2] + h * (d[D_PHI2_SET] != 0.0 ? d[D_DER + IN_PHI2] : u[IN_W2]);
    d[D_END + IN_W2] = c.w2 + c.a2 * h;
    d[D_END + IN_DT] = c.dT + c.dTd * h;
    d[D_END + IN_DT2] = c.t2 + c.t2d * h;
    d[D_END + IN_DTH] = c.th + c.thd * h;
    d[D_END_VALID] = 1.0;
    for (int i = 0; i < N_IN; ++i) d[D_DER + i] = 0.0; /* derivatives hold for one step */
    d[D_PHI1_SET] = d[D_PHI2_SET] = 0.0;
    d[D_PIECES] += n;
    d[D_EVENTS] += events;
    dd->time = t_end;
    return GF_OK;
}

static void outputs(gf_data *dd)
{
    const double *d = dd->d;
    double *o = dd->val;
    double u[N_IN];
    for (int i = 0; i < N_IN; ++i) u[i] = (d[D_END_VALID] != 0.0) ? d[D_END + i] : o[in_vr[i]];
    coupling_ctx c;
    make_ctx(dd, u, NULL, &c);
    mesh_point m;
    eval(&c, 0.0, &m);
    const int avg = d[D_AVG_VALID] != 0.0;
    const double F = avg ? d[D_F_AVG] : m.F;
    o[SMC_F_MESH] = F;
    o[SMC_TAU_1] = -c.rb1 * F;
    o[SMC_TAU_2] = c.rb2 * F;
    o[SMC_P_LOSS] = avg ? d[D_P_AVG] : m.P;
    o[SMC_DTE] = m.x;
    o[SMC_CONTACT] = gf_dead_zone_region(m.x, m.xd, m.b);
    o[SMC_B_EFF] = m.b;
    o[SMC_DELTA_B] = delta_b(o, u);
    o[SMC_K_MESH] = m.k;
    o[SMC_N_PIECES] = d[D_PIECES];
    o[SMC_N_EVENTS] = d[D_EVENTS];
    o[SMC_GAP_DRIVE] = m.x - m.b;
    o[SMC_GAP_BACK] = m.x + m.b;
}

/* ---- Model Exchange: algebraic, the instantaneous mesh at the current angles and speeds (no averaging: under one
 * solver, Inertia - mesh - Inertia is one exact ODE); the contact switchings x = +-b' as event indicators ---- */

static const size_t me_indicators[] = { SMC_GAP_DRIVE, SMC_GAP_BACK };

#define FORCE "phi_1 w_1 phi_2 w_2 dT dT_2 dT_h"
static const gf_dependency me_dependencies[] = {
    { "tau_1", FORCE, "I_1 I_2 xi e_a psi_e k_m z1 s_1 s_2 s_3 s_4 s_5 backlash gamma split_temperatures gamma_2 gamma_h module z2 alpha " FORCE },
    { "tau_2", FORCE, "I_1 I_2 xi e_a psi_e k_m z1 s_1 s_2 s_3 s_4 s_5 backlash gamma split_temperatures gamma_2 gamma_h module z2 alpha " FORCE },
    { "F_mesh", FORCE, "I_1 I_2 xi e_a psi_e k_m z1 s_1 s_2 s_3 s_4 s_5 backlash gamma split_temperatures gamma_2 gamma_h module z2 alpha " FORCE },
    { "P_loss", FORCE, "mu ha I_1 I_2 xi e_a psi_e k_m z1 s_1 s_2 s_3 s_4 s_5 backlash gamma split_temperatures gamma_2 gamma_h module z2 alpha " FORCE },
    { "gap_drive", "phi_1 phi_2 dT dT_2 dT_h", "module z1 z2 alpha e_a psi_e backlash gamma split_temperatures gamma_2 gamma_h phi_1 phi_2 dT dT_2 dT_h" },
    { "gap_back", "phi_1 phi_2 dT dT_2 dT_h", "module z1 z2 alpha e_a psi_e backlash gamma split_temperatures gamma_2 gamma_h phi_1 phi_2 dT dT_2 dT_h" },
};
#undef FORCE

/* The mesh at the current inputs. */
static void me_point(const gf_data *dd, coupling_ctx *c, mesh_point *m)
{
    double u[N_IN];
    inputs_of(dd->val, u);
    make_ctx(dd, u, NULL, c);
    eval(c, 0.0, m);
}

static void me_eval(gf_data *dd)
{
    double *o = dd->val;
    coupling_ctx c;
    mesh_point m;
    me_point(dd, &c, &m);
    o[SMC_F_MESH] = m.F;
    o[SMC_TAU_1] = -c.rb1 * m.F;
    o[SMC_TAU_2] = c.rb2 * m.F;
    o[SMC_P_LOSS] = m.P;
    o[SMC_DTE] = m.x;
    o[SMC_CONTACT] = gf_dead_zone_region(m.x, m.xd, m.b);
    o[SMC_B_EFF] = m.b;
    double u[N_IN];
    inputs_of(o, u);
    o[SMC_DELTA_B] = delta_b(o, u);
    o[SMC_K_MESH] = m.k;
    o[SMC_GAP_DRIVE] = m.x - m.b;
    o[SMC_GAP_BACK] = m.x + m.b;
    o[SMC_N_PIECES] = o[SMC_N_EVENTS] = NAN; /* the FMU's own quadrature counts these */
}

/* What the mesh law sees of a known: one of the inputs. */
static gf_mesh_known mesh_known(size_t known)
{
    switch (known) {
    case SMC_PHI_1: return GF_MESH_BY_PHI_1;
    case SMC_W_1: return GF_MESH_BY_W_1;
    case SMC_PHI_2: return GF_MESH_BY_PHI_2;
    case SMC_W_2: return GF_MESH_BY_W_2;
    case SMC_DT: return GF_MESH_BY_DT;
    case SMC_DT_2: return GF_MESH_BY_DT_2;
    case SMC_DT_H: return GF_MESH_BY_DT_H;
    default: return GF_MESH_BY_OTHER;
    }
}

static double partial(const gf_data *dd, size_t unknown, size_t known)
{
    const double *p = dd->val;
    coupling_ctx c;
    mesh_point m;
    me_point(dd, &c, &m);
    const double th = c.law.z1 * p[SMC_PHI_1];
    double de, dde, dk;
    gf_mesh_slopes(&c.law, cos(th), sin(th), &de, &dde, &dk);
    const gf_mesh_known by = mesh_known(known);
    const gf_mesh_sens s = gf_mesh_sensitivity(by, c.rb1, c.rb2, de, dde, dk, p[SMC_W_1], p + SMC_MODULE,
                                               p + SMC_SPLIT, p[SMC_DT]);
    const double region = gf_dead_zone_region(m.x, m.xd, m.b), f = m.b > 0.0 ? gf_dead_zone(m.x, m.b) : m.x;
    double dF, df_el;
    gf_mesh_force_slopes(&c.law, m.k, f, region, m.b, s.x, s.xd, s.k, s.b, &dF, &df_el);
    switch (unknown) {
    case SMC_F_MESH: return dF;
    case SMC_TAU_1: return -c.rb1 * dF;
    case SMC_TAU_2: return c.rb2 * dF;
    case SMC_P_LOSS: return gf_mesh_loss_slope(c.mu, c.sbar, m.f_el, df_el, p[SMC_W_1], p[SMC_W_2], by);
    case SMC_DTE: return s.x;
    case SMC_K_MESH: return s.k;
    case SMC_B_EFF: return s.b;
    case SMC_DELTA_B: return -2.0 * s.b;
    case SMC_GAP_DRIVE: return s.x - s.b;
    case SMC_GAP_BACK: return s.x + s.b;
    default: return 0.0;
    }
}

static const gf_unit units[] = { GF_MESH_UNITS };
static const gf_display_unit display_units[] = { GF_MESH_DISPLAY_UNITS };

/* Earlier releases (CHANGELOG.md). */
#define CHANGE_1_4 "1.4.0 extrapolates the new inputs dT_2 and dT_h over a step: a state holds four more discrete values"
static const gf_release releases[] = {
    /* 1.4.0 added the split temperatures, whose inputs dT_2 and dT_h are extrapolated like dT: four more discrete
     * values in a state, so no earlier state restores */
    { "{5d0c8f3a-2b9e-4c71-a6d4-8e13f0b7c952}", "1.0.0", CHANGE_1_4, SMC_N_VARS_1_1 },
    { "{8439a0c4-c421-4976-9f88-8b7d72169d08}", "1.1.0", CHANGE_1_4, SMC_N_VARS_1_1 },
    { "{6b40d32d-0c31-4e6a-ab1b-9e9737193e56}", "1.2.0", CHANGE_1_4, SMC_N_VARS_1_3 },
    { "{e55cc8df-dea9-44cd-a268-8aeeb8ad597a}", "1.3.0", CHANGE_1_4, SMC_N_VARS_1_3 },
};

/* Terminals (FMI 3.0 terminalsAndIcons.xml; the FMI 2.0 names map to them as README.md tabulates). */
static const gf_terminal_member flange_1[] = {
    { "phi_1", "phi", "signal" },
    { "w_1", "w", "signal" },
    { "tau_1", "tau", "outflow" },
};
static const gf_terminal_member flange_2[] = {
    { "phi_2", "phi", "signal" },
    { "w_2", "w", "signal" },
    { "tau_2", "tau", "outflow" },
};
static const gf_terminal_member heat_port[] = {
    { "dT", "dT", "signal" },
    { "P_loss", "Q_flow", "outflow" },
};
static const gf_terminal terminals[] = {
    { "flange_1", GF_FLANGE,
      "The pinion shaft: its angle and speed in, the mesh reaction torque on it out",
      flange_1, sizeof flange_1 / sizeof flange_1[0] },
    { "flange_2", GF_FLANGE,
      "The wheel shaft: its angle and speed in, the mesh reaction torque on it out",
      flange_2, sizeof flange_2 / sizeof flange_2[0] },
    { "heat_port", GF_HEAT_PORT,
      "The gear bodies: their temperature rise in, the mesh power loss flowing into them out",
      heat_port, sizeof heat_port / sizeof heat_port[0] },
};

static const gf_model spur_gear_mesh_coupling = {
    .model_name = "SpurGearMeshCoupling",
    .model_identifier = "SpurGearMeshCoupling",
    .guid = "{2c5534bb-5ae0-4db5-9484-078a88917c52}",
    .description = "Spur gear mesh between two shafts that carry their own inertias: pinion and wheel angles and "
                   "speeds in, step-averaged reaction torques out; the stiffness, transmission error, thermal "
                   "backlash, damping and power loss of SpurGearPair",
    .version = "1.4.0",
    .releases = releases, .n_releases = sizeof releases / sizeof releases[0],
    .vars = vars, .n_vars = SMC_N_VARS,
    .terminals = terminals, .n_terminals = sizeof terminals / sizeof terminals[0],
    .units = units, .n_units = sizeof units / sizeof units[0],
    .display_units = display_units, .n_display_units = sizeof display_units / sizeof display_units[0],
    .n_y = 0, .n_d = N_D, .n_d_kept = D_PHI2_SET + 1, /* the derivatives and their flags */
    .work_size = sizeof(gf_mesh_phases),
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    /* 0.02 s in steps of 2 us: the explicit coupling with shaft FMUs needs h well below 2 / omega_n
     * (omega_n = sqrt(k_m / m_e) = 2.7e4 rad/s at the defaults). Unconnected, its outputs follow its inputs only
     * (it has no state of its own): they start at a mesh loaded by 20 N.m on the pinion (phi_2 = -1.18 mrad at
     * w_1 = 100 rad/s, w_2 = 50 rad/s) and stay there; connected to two shafts it moves with them */
    .experiment = { 0.0, 0.02, 2e-6 },
    .tolerance_vr = -1,
    .prepare = prepare,
    .check_state = check_state,
    .do_step = do_step,
    .outputs = outputs,
    .set_input_derivative = set_input_derivative,
    .input_set = input_set,
    .n_z = 2, .z_vr = me_indicators,
    .me_dependencies = me_dependencies, .n_me_dependencies = sizeof me_dependencies / sizeof me_dependencies[0],
    .me_eval = me_eval,
    .partial = partial,
};

const gf_model *gf_model_definition(void)
{
    return &spur_gear_mesh_coupling;
}

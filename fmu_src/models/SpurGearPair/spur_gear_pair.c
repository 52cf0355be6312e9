/* spur_gear_pair.c -- the SpurGearPair model. See spur_gear_pair.h. */
#include "spur_gear_pair.h"

#include <math.h>

#include "gear_mesh.h"
#include "gear_physics.h"
#include "integrator.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The relative displacement q = r_b1 phi_1 - r_b2 phi_2 is integrated as a
 * state of its own (in units of LSCALE), so that error control acts on the
 * micrometre-sized mesh deflection and not on the large absolute angles. */
#define LSCALE 1e-4

enum { Y_PHI1, Y_W1, Y_Q, Y_QD, N_Y };
enum { D_MODE, D_H, D_STEPS, D_REJECTED, D_EVENTS, D_UNBOUNDED, D_B_EFF, D_ME, D_C, D_RB1, D_RB2, D_SBAR, N_D };
/* d[D_H .. D_EVENTS] is the integrator's statistics array (integrator.h). */
typedef char sgp_stats_layout[(D_STEPS - D_H == GF_ODE_STEPS && D_REJECTED - D_H == GF_ODE_REJECTED
                               && D_EVENTS - D_H == GF_ODE_EVENTS) ? 1 : -1];

/* Default work limit of one doStep (max_steps_per_call): about 10 s of work on the 2-core EPYC VM it was
 * measured on (`python -m gearfmu.bench --work-limit`); DOP853 takes ~0.4 us a step. */
#define MAX_STEPS_DEFAULT 2e7

#define R GF_REAL
#define I GF_INTEGER
#define NONE (-INFINITY), INFINITY
#define POS 0.0, INFINITY, GF_MIN_EXCL  /* > 0 */
#define NONNEG 0.0, INFINITY, 0         /* >= 0 */
#define FREE NONE, 0                    /* any finite value */
/* PAR(name, type, start, unit, display unit, description, min, max, flags) */
#define PAR(name, type, start, unit, dunit, desc, ...) \
    { name, type, GF_PARAMETER, GF_FIXED, start, unit, dunit, desc, __VA_ARGS__ }
#define INP(name, start, unit, desc, flags) { name, R, GF_INPUT, GF_CONTINUOUS, start, unit, NULL, desc, NONE, flags }
#define OUT(name, type, var, unit, desc, flags) { name, type, GF_OUTPUT, var, 0.0, unit, NULL, desc, NONE, flags }
#define LOC(name, unit, desc) { name, R, GF_LOCAL, GF_CONTINUOUS, 0.0, unit, NULL, desc, NONE, 0 }
#define INPUT(name, start, desc) INP(name, start, "K", desc, 0)

#define SGP_VARIABLES_ENTRY(id, ...) [SGP_##id] = __VA_ARGS__,
static const gf_variable vars[SGP_N_VARS] = { SGP_VARIABLES(SGP_VARIABLES_ENTRY) };
#undef SGP_VARIABLES_ENTRY

#undef R
#undef I
#undef PAR
#undef INP
#undef OUT
#undef LOC
#undef INPUT
#undef NONE
#undef POS
#undef NONNEG
#undef FREE

/* <ModelStructure>: the mesh force, contact, loss and b' read dT dT_2 dT_h directly (through b'); the torques
 * enter the accelerations only, so no output reads tau_1 or tau_2 directly. */
#define BEFF_FROM "backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha dT dT_2 dT_h"
#define MESH_FROM "I_1 I_2 module z1 z2 alpha k_m s_1 s_2 s_3 s_4 s_5 psi_1 psi_2 psi_3 psi_4 psi_5 xi e_a psi_e " \
                  "w_1_0 w_2_0 dte_0 backlash gamma split_temperatures gamma_2 gamma_h dT dT_2 dT_h"
static const gf_dependency dependencies[] = {
    { "w_1", NULL, "w_1_0" },
    { "phi_2", NULL, "module z1 z2 alpha dte_0 e_a psi_e" },
    { "w_2", NULL, "module z1 z2 alpha w_1_0 w_2_0" },
    { "dte", NULL, "dte_0 e_a psi_e" },
    { "F_mesh", "dT dT_2 dT_h", MESH_FROM },
    { "contact", "dT dT_2 dT_h", "module z1 z2 alpha dte_0 w_1_0 w_2_0 e_a psi_e " BEFF_FROM },
    { "P_loss", "dT dT_2 dT_h", "mu ha " MESH_FROM },
    { "b_eff", "dT dT_2 dT_h", BEFF_FROM },
    { "delta_b", "dT dT_2 dT_h", "gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha dT dT_2 dT_h" },
    { "k_mesh", NULL, "k_m z1 s_1 s_2 s_3 s_4 s_5 psi_1 psi_2 psi_3 psi_4 psi_5" },
};
#undef BEFF_FROM
#undef MESH_FROM

/* The shared parameter block (gear_mesh.h) sits at the same offsets from module. */
typedef char sgp_gear_layout[(SGP_MU - SGP_MODULE == GF_MESH_P_MU && SGP_S_1 - SGP_MODULE == GF_MESH_P_S_1
                              && SGP_BACKLASH - SGP_MODULE == GF_MESH_P_BACKLASH) ? 1 : -1];

/* Derived data in the instance's work memory: cos and sin of the fixed phases (recomputed only when
 * they change; prepare runs on every input change in step mode). */
static void prepare_phases(gf_data *dd)
{
    gf_mesh_phases_update((gf_mesh_phases *)dd->work, dd->val + SGP_PSI_1, dd->val[SGP_PSI_E]);
}

static int prepare(gf_data *dd, gf_msg *msg)
{
    const double *p = dd->val;
    gf_spur_geometry g;
    gf_spur_geometry_of(p[SGP_MODULE], p[SGP_Z1], p[SGP_Z2], p[SGP_ALPHA], p[SGP_HA], &g);
    const double db = gf_mesh_delta_b_split(p + SGP_MODULE, p + SGP_SPLIT, p[SGP_DT]);
    const double b_eff = 0.5 * p[SGP_BACKLASH] - 0.5 * db; /* gf_mesh_b_eff_split, from the db at hand */
    if (!(b_eff >= 0.0)) return gf_mesh_interference_split(p + SGP_MODULE, p + SGP_SPLIT, p[SGP_DT], "", msg, GF_ERROR);
    const double m_e = gf_mesh_equivalent_mass(p[SGP_I_1], p[SGP_I_2], g.rb1, g.rb2);
    double *d = dd->d;
    if (b_eff != d[D_B_EFF]) {
        d[D_B_EFF] = b_eff;
        const double phi1 = dd->y[Y_PHI1], w1 = dd->y[Y_W1];
        const double th = p[SGP_Z1] * phi1 + p[SGP_PSI_E];
        const double x = LSCALE * dd->y[Y_Q] - p[SGP_E_A] * cos(th);
        const double xd = LSCALE * dd->y[Y_QD] + p[SGP_E_A] * p[SGP_Z1] * w1 * sin(th);
        d[D_MODE] = gf_dead_zone_region(x, xd, b_eff);
    }
    d[D_ME] = m_e;
    d[D_C] = gf_mesh_damping(p[SGP_XI], p[SGP_K_M], m_e);
    d[D_RB1] = g.rb1;
    d[D_RB2] = g.rb2;
    d[D_SBAR] = gf_mean_sliding_distance(&g);
    dd->val[SGP_B_EFF] = b_eff;
    dd->val[SGP_DELTA_B] = db;
    prepare_phases(dd);
    return GF_OK;
}

/* A restored state: every discrete field in its range (the derived ones are recomputed by prepare). */
static int check_state(const gf_data *dd, gf_msg *msg)
{
    const double *d = dd->d;
    return gf_check_contact_state(d[D_MODE], d + D_H, d[D_UNBOUNDED], d[D_B_EFF], msg);
}

static void init_state(gf_data *dd)
{
    const double *p = dd->val;
    double *y = dd->y, *d = dd->d;
    const double rb1 = d[D_RB1], rb2 = d[D_RB2];
    const double e0 = p[SGP_E_A] * cos(p[SGP_PSI_E]);
    y[Y_PHI1] = 0.0;
    y[Y_W1] = p[SGP_W_1_0];
    y[Y_Q] = (p[SGP_DTE_0] + e0) / LSCALE;
    y[Y_QD] = (rb1 * p[SGP_W_1_0] - rb2 * p[SGP_W_2_0]) / LSCALE;
    const double xd = LSCALE * y[Y_QD] + p[SGP_E_A] * p[SGP_Z1] * p[SGP_W_1_0] * sin(p[SGP_PSI_E]);
    d[D_MODE] = gf_dead_zone_region(p[SGP_DTE_0], xd, d[D_B_EFF]);
    d[D_H] = d[D_STEPS] = d[D_REJECTED] = d[D_EVENTS] = d[D_UNBOUNDED] = 0.0;
}

typedef struct {
    gf_mesh_law law;                    /* stiffness, transmission error, damping (gear_mesh.h) */
    double I1, I2, rb1, rb2, b, tau1, tau2;
    double inv_I1, inv_I2;              /* 1/I1, 1/I2: no division per stage */
    int mode;
    /* The mesh phase th = z1 phi_1 at a reference angle (by libm), from which the stages' phases
     * follow by angle addition: one sin/cos per step instead of four per stage. */
    int ref_valid;
    double ref_phi, ref_c, ref_s;
    /* x at the state of the last right-hand side (the step end, FSAL), for switching there */
    int last_valid;
    double last_phi, last_q, last_x;
} pair_ctx;

#define PHASE_REUSE 0.3 /* largest |th - th_ref| computed by angle addition (a step spans <= ~0.3) */

/* cos and sin of d for |d| <= PHASE_REUSE (Taylor to d^11 and d^12: error < 3e-17), in d^4 steps
 * (short dependency chains). */
static void small_sincos(double d, double *c, double *s)
{
    const double d2 = d * d, d4 = d2 * d2;
    /* sin d / d = (1 - d^2/3!) + d^4 (1/5! - d^2/7!) + d^8 (1/9! - d^2/11!) */
    const double s0 = 1.0 - d2 * (1.0 / 6.0), s1 = 1.0 / 120.0 - d2 * (1.0 / 5040.0);
    const double s2 = 1.0 / 362880.0 - d2 * (1.0 / 39916800.0);
    /* cos d = (1 - d^2/2!) + d^4 (1/4! - d^2/6!) + d^8 (1/8! - d^2/10!) + d^12/12! */
    const double c0 = 1.0 - 0.5 * d2, c1 = 1.0 / 24.0 - d2 * (1.0 / 720.0);
    const double c2 = 1.0 / 40320.0 - d2 * (1.0 / 3628800.0), c3 = 1.0 / 479001600.0;
    *s = d * (s0 + d4 * (s1 + d4 * s2));
    *c = c0 + d4 * (c1 + d4 * (c2 + d4 * c3));
}

/* cos and sin of the mesh phase th = z1 phi_1. */
static void mesh_phase(pair_ctx *c, double phi1, double *co, double *si)
{
    const double d = c->law.z1 * (phi1 - c->ref_phi);
    if (!c->ref_valid || !(fabs(d) <= PHASE_REUSE)) {
        const double th = c->law.z1 * phi1;
        c->ref_phi = phi1;
        c->ref_c = cos(th);
        c->ref_s = sin(th);
        c->ref_valid = 1;
        *co = c->ref_c;
        *si = c->ref_s;
        return;
    }
    double cd, sd;
    small_sincos(d, &cd, &sd);
    *co = c->ref_c * cd - c->ref_s * sd;
    *si = c->ref_s * cd + c->ref_c * sd;
}

typedef struct {
    double x, xd, k, f_el, F;
} mesh_state;

static void mesh(pair_ctx *c, const double *y, mesh_state *m)
{
    double co, si, e, ed;
    mesh_phase(c, y[Y_PHI1], &co, &si);
    gf_mesh_te(&c->law, co, si, y[Y_W1], &e, &ed);
    m->x = LSCALE * y[Y_Q] - e;
    m->xd = LSCALE * y[Y_QD] - ed;
    m->k = c->law.km * (1.0 + gf_mesh_harmonics(&c->law, co, si));
    m->f_el = m->k * (c->mode > 0 ? m->x - c->b : c->mode < 0 ? m->x + c->b : 0.0); /* gf_dead_zone_branch */
    m->F = c->law.c * m->xd + m->f_el;
}

static void rhs(void *vc, double t, const double *y, double *f, double *J)
{
    pair_ctx *c = (pair_ctx *)vc;
    mesh_state m;
    (void)t;
    (void)J; /* no tangent vectors for this model */
    mesh(c, y, &m);
    c->last_valid = 1;
    c->last_phi = y[Y_PHI1];
    c->last_q = y[Y_Q];
    c->last_x = m.x;
    const double w1d = (c->tau1 - c->rb1 * m.F) * c->inv_I1;
    const double w2d = (c->rb2 * m.F - c->tau2) * c->inv_I2;
    f[Y_PHI1] = y[Y_W1];
    f[Y_W1] = w1d;
    f[Y_Q] = y[Y_QD];
    f[Y_QD] = (c->rb1 * w1d - c->rb2 * w2d) * (1.0 / LSCALE);
}

static void switching(void *vc, double t, const double *y, double *g)
{
    pair_ctx *c = (pair_ctx *)vc;
    double x;
    (void)t;
    if (c->last_valid && y[Y_PHI1] == c->last_phi && y[Y_Q] == c->last_q) {
        x = c->last_x; /* x depends on phi_1 and q only */
    } else {
        double co, si, e, ed;
        mesh_phase(c, y[Y_PHI1], &co, &si);
        gf_mesh_te(&c->law, co, si, y[Y_W1], &e, &ed);
        x = LSCALE * y[Y_Q] - e;
    }
    switch (c->mode) {
    case GF_DRIVE_SIDE: g[0] = (x - c->b) * (1.0 / LSCALE); g[1] = 1.0; break;
    case GF_BACK_SIDE: g[0] = 1.0; g[1] = (-x - c->b) * (1.0 / LSCALE); break;
    default: g[0] = (c->b - x) * (1.0 / LSCALE); g[1] = (x + c->b) * (1.0 / LSCALE); break;
    }
}

static void on_switch(void *vc, double t, const double *y, size_t which)
{
    pair_ctx *c = (pair_ctx *)vc;
    (void)t; (void)y;
    if (c->mode == GF_SEPARATED) c->mode = (which == 0) ? GF_DRIVE_SIDE : GF_BACK_SIDE;
    else c->mode = GF_SEPARATED;
}

static void resync(void *vc, double t, const double *y)
{
    pair_ctx *c = (pair_ctx *)vc;
    mesh_state m;
    (void)t;
    mesh(c, y, &m);
    c->mode = gf_dead_zone_region(m.x, m.xd, c->b);
}

static void make_ctx(const gf_data *dd, pair_ctx *c)
{
    const double *p = dd->val, *d = dd->d;
    c->I1 = p[SGP_I_1];
    c->I2 = p[SGP_I_2];
    c->inv_I1 = 1.0 / c->I1;
    c->inv_I2 = 1.0 / c->I2;
    c->rb1 = d[D_RB1];
    c->rb2 = d[D_RB2];
    gf_mesh_law_set(&c->law, (const gf_mesh_phases *)dd->work, p[SGP_Z1], p[SGP_K_M], d[D_C], p[SGP_E_A],
                    p + SGP_S_1);
    c->b = d[D_B_EFF];
    c->tau1 = p[SGP_TAU_1];
    c->tau2 = p[SGP_TAU_2];
    c->mode = (c->b > 0.0) ? (d[D_MODE] > 0.0) - (d[D_MODE] < 0.0) : GF_DRIVE_SIDE; /* by sign (a restored state) */
    c->ref_valid = 0;
    c->ref_phi = c->ref_c = c->ref_s = 0.0;
    c->last_valid = 0;
    c->last_phi = c->last_q = c->last_x = 0.0;
}

static int do_step(gf_data *dd, double t_end, gf_msg *msg)
{
    const double *p = dd->val;
    double *d = dd->d;
    if (d[D_UNBOUNDED] != 0.0)
        return gf_msg_set(msg, GF_DISCARD, "the mesh deflection became unbounded (|q| > x_max = %g m) at t = %.17g; "
                          "reset the FMU or restore an earlier FMU state", p[SGP_X_MAX], dd->time);
    pair_ctx c;
    make_ctx(dd, &c);
    const double w0 = sqrt(p[SGP_K_M] / d[D_ME]);
    const double wm = p[SGP_Z1] * fabs(dd->y[Y_W1]);
    double h_max = 2.0 * M_PI / w0;
    if (wm > 0.0 && 2.0 * M_PI / wm < h_max) h_max = 2.0 * M_PI / wm;

    const gf_ode ode = {
        .n = N_Y,
        .n_tan = 0,
        .n_gs = 0,
        .free_exp2 = NULL,
        .extreme_index = -1,
        .extremes = NULL,
        .n_g = (c.b > 0.0) ? 2 : 0,
        .ctx = &c,
        .rhs = rhs,
        .switching = switching,
        .on_switch = on_switch,
        .resync = resync,
        .rtol = p[SGP_RTOL],
        .atol = p[SGP_ATOL],
        .h_max = h_max / 8.0,
        .y_max = p[SGP_X_MAX] / LSCALE,
        .max_steps = p[SGP_MAX_STEPS],
        .bound_first = Y_Q,
        .bound_count = 1,
    };

    const int rc = gf_ode_integrate(&ode, &dd->time, dd->y, t_end, d + D_H, NULL, msg);
    if (c.b > 0.0) {
        d[D_MODE] = c.mode;
    } else {
        mesh_state m;
        mesh(&c, dd->y, &m);
        d[D_MODE] = gf_dead_zone_region(m.x, m.xd, 0.0);
    }
    if (rc == GF_DISCARD && fabs(LSCALE * dd->y[Y_Q]) > p[SGP_X_MAX]) d[D_UNBOUNDED] = 1.0;
    return rc;
}

static void outputs(gf_data *dd)
{
    const double *y = dd->y, *d = dd->d;
    double *o = dd->val;
    pair_ctx c;
    make_ctx(dd, &c);
    mesh_state m;
    c.mode = (c.b > 0.0) ? (d[D_MODE] > 0.0) - (d[D_MODE] < 0.0) : GF_DRIVE_SIDE;
    mesh(&c, y, &m);
    const double q = LSCALE * y[Y_Q], qd = LSCALE * y[Y_QD];
    o[SGP_PHI_1] = y[Y_PHI1];
    o[SGP_W_1] = y[Y_W1];
    o[SGP_PHI_2] = (c.rb1 * y[Y_PHI1] - q) / c.rb2;
    o[SGP_W_2] = (c.rb1 * y[Y_W1] - qd) / c.rb2;
    o[SGP_DTE] = m.x;
    o[SGP_F_MESH] = m.F;
    o[SGP_CONTACT] = (c.b > 0.0) ? d[D_MODE] : gf_dead_zone_region(m.x, m.xd, 0.0);
    o[SGP_P_LOSS] = o[SGP_MU] * fabs(m.f_el) * (fabs(o[SGP_W_1]) + fabs(o[SGP_W_2])) * d[D_SBAR];
    o[SGP_K_MESH] = m.k;
    o[SGP_N_STEPS] = d[D_STEPS];
    o[SGP_N_EVENTS] = d[D_EVENTS];
    o[SGP_DER_W_1] = (o[SGP_TAU_1] - c.rb1 * m.F) / o[SGP_I_1];
    o[SGP_DER_W_2] = (c.rb2 * m.F - o[SGP_TAU_2]) / o[SGP_I_2];
    o[SGP_GAP_DRIVE] = m.x - c.b;
    o[SGP_GAP_BACK] = m.x + c.b;
}

/* ---- Model Exchange: states phi_1, w_1, phi_2, w_2 (w_i = der(phi_i)); the contact switchings x = +-b' as event
 * indicators. The deflection is x = r_b1 phi_1 - r_b2 phi_2 - e(phi_1) from the angles themselves. ---- */

static const size_t me_states[] = { SGP_PHI_1, SGP_W_1, SGP_PHI_2, SGP_W_2 };
static const size_t me_derivatives[] = { SGP_W_1, SGP_DER_W_1, SGP_W_2, SGP_DER_W_2 };
static const size_t me_indicators[] = { SGP_GAP_DRIVE, SGP_GAP_BACK };

#define STATES "phi_1 w_1 phi_2 w_2"
static const gf_dependency me_dependencies[] = {
    { "phi_1", "phi_1", "" },
    { "w_1", "w_1", "w_1_0" },
    { "phi_2", "phi_2", "module z1 z2 alpha dte_0 e_a psi_e" },
    { "w_2", "w_2", "module z1 z2 alpha w_1_0 w_2_0" },
    { "der(w_1)", STATES " tau_1 dT dT_2 dT_h", "I_1 I_2 k_m xi e_a psi_e backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha w_1_0 w_2_0 dte_0 "
      "tau_1 dT dT_2 dT_h" },
    { "der(w_2)", STATES " tau_2 dT dT_2 dT_h", "I_1 I_2 k_m xi e_a psi_e backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha w_1_0 w_2_0 dte_0 "
      "tau_2 dT dT_2 dT_h" },
    { "dte", "phi_1 phi_2", "dte_0 e_a psi_e" },
    { "F_mesh", STATES " dT dT_2 dT_h", "k_m xi e_a psi_e backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha w_1_0 w_2_0 dte_0 dT dT_2 dT_h" },
    { "contact", STATES " dT dT_2 dT_h", "e_a psi_e backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha w_1_0 w_2_0 dte_0 dT dT_2 dT_h" },
    { "P_loss", STATES " dT dT_2 dT_h", "mu ha k_m e_a psi_e backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha w_1_0 w_2_0 dte_0 dT dT_2 dT_h" },
    { "k_mesh", "phi_1", "k_m z1 s_1 s_2 s_3 s_4 s_5 psi_1 psi_2 psi_3 psi_4 psi_5" },
    { "gap_drive", "phi_1 phi_2 dT dT_2 dT_h", "dte_0 backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha dT dT_2 dT_h" },
    { "gap_back", "phi_1 phi_2 dT dT_2 dT_h", "dte_0 backlash gamma split_temperatures gamma_2 gamma_h module z1 z2 alpha dT dT_2 dT_h" },
};
#undef STATES

/* The mesh at the ME states, with the phase functions' slopes for the partials. */
typedef struct {
    pair_ctx c;
    double co, si, x, xd, k, f, f_el, F, region;
    double de, dde, dk; /* de/dphi_1, d(de/dphi_1)/dphi_1, dk/dphi_1 */
} me_point;

static void me_mesh(const gf_data *dd, me_point *m)
{
    const double *p = dd->val;
    make_ctx(dd, &m->c);
    const gf_mesh_law *l = &m->c.law;
    const double th = l->z1 * p[SGP_PHI_1];
    m->co = cos(th);
    m->si = sin(th);
    double e, ed;
    gf_mesh_te(l, m->co, m->si, p[SGP_W_1], &e, &ed);
    gf_mesh_slopes(l, m->co, m->si, &m->de, &m->dde, &m->dk);
    m->x = m->c.rb1 * p[SGP_PHI_1] - m->c.rb2 * p[SGP_PHI_2] - e;
    m->xd = m->c.rb1 * p[SGP_W_1] - m->c.rb2 * p[SGP_W_2] - ed;
    m->k = l->km * (1.0 + gf_mesh_harmonics(l, m->co, m->si));
    m->region = gf_dead_zone_region(m->x, m->xd, m->c.b);
    m->f = m->c.b > 0.0 ? gf_dead_zone(m->x, m->c.b) : m->x;
    m->f_el = m->k * m->f;
    m->F = l->c * m->xd + m->f_el;
}

static void me_eval(gf_data *dd)
{
    double *o = dd->val;
    me_point m;
    me_mesh(dd, &m);
    o[SGP_DER_W_1] = (o[SGP_TAU_1] - m.c.rb1 * m.F) / o[SGP_I_1];
    o[SGP_DER_W_2] = (m.c.rb2 * m.F - o[SGP_TAU_2]) / o[SGP_I_2];
    o[SGP_DTE] = m.x;
    o[SGP_F_MESH] = m.F;
    o[SGP_CONTACT] = m.c.b > 0.0 ? m.region : gf_dead_zone_region(m.x, m.xd, 0.0);
    o[SGP_P_LOSS] = o[SGP_MU] * fabs(m.f_el) * (fabs(o[SGP_W_1]) + fabs(o[SGP_W_2])) * dd->d[D_SBAR];
    o[SGP_K_MESH] = m.k;
    o[SGP_GAP_DRIVE] = m.x - m.c.b;
    o[SGP_GAP_BACK] = m.x + m.c.b;
    o[SGP_N_STEPS] = o[SGP_N_EVENTS] = NAN; /* the FMU's own integration counts these */
}

/* What the mesh law sees of a known: a state or the temperature input. */
static gf_mesh_known mesh_known(size_t known)
{
    switch (known) {
    case SGP_PHI_1: return GF_MESH_BY_PHI_1;
    case SGP_W_1: return GF_MESH_BY_W_1;
    case SGP_PHI_2: return GF_MESH_BY_PHI_2;
    case SGP_W_2: return GF_MESH_BY_W_2;
    case SGP_DT: return GF_MESH_BY_DT;
    case SGP_DT_2: return GF_MESH_BY_DT_2;
    case SGP_DT_H: return GF_MESH_BY_DT_H;
    default: return GF_MESH_BY_OTHER;
    }
}

static double partial(const gf_data *dd, size_t unknown, size_t known)
{
    const double *p = dd->val;
    me_point m;
    me_mesh(dd, &m);
    const gf_mesh_known by = mesh_known(known);
    const gf_mesh_sens s = gf_mesh_sensitivity(by, m.c.rb1, m.c.rb2, m.de, m.dde, m.dk, p[SGP_W_1], p + SGP_MODULE,
                                               p + SGP_SPLIT, p[SGP_DT]);
    double dF, df_el;
    gf_mesh_force_slopes(&m.c.law, m.k, m.f, m.region, m.c.b, s.x, s.xd, s.k, s.b, &dF, &df_el);
    switch (unknown) {
    case SGP_DER_W_1: return ((known == SGP_TAU_1 ? 1.0 : 0.0) - m.c.rb1 * dF) / p[SGP_I_1];
    case SGP_DER_W_2: return (m.c.rb2 * dF - (known == SGP_TAU_2 ? 1.0 : 0.0)) / p[SGP_I_2];
    case SGP_DTE: return s.x;
    case SGP_F_MESH: return dF;
    case SGP_K_MESH: return s.k;
    case SGP_B_EFF: return s.b;
    case SGP_DELTA_B: return -2.0 * s.b;
    case SGP_GAP_DRIVE: return s.x - s.b;
    case SGP_GAP_BACK: return s.x + s.b;
    case SGP_P_LOSS:
        return gf_mesh_loss_slope(p[SGP_MU], dd->d[D_SBAR], m.f_el, df_el, p[SGP_W_1], p[SGP_W_2], by);
    default: return 0.0;
    }
}

static const gf_unit units[] = { GF_MESH_UNITS };
static const gf_display_unit display_units[] = { GF_MESH_DISPLAY_UNITS };

/* Earlier releases (CHANGELOG.md): 1.2.0 changed behaviour (the tolerance rule), not the state. */
static const gf_release releases[] = {
    { "{a063730e-8e7c-4a50-80e7-991b38d1557d}", "1.1.0", NULL, SGP_N_VARS_1_3 },
    { "{9b3e6d12-58c4-4f07-a2d9-0c6e8f41b735}", "1.2.0", NULL, SGP_N_VARS_1_3 }, /* 1.3.0: state machine conformed */
    { "{1538899c-b2be-462d-8503-d0ae2d4e5b0e}", "1.3.0", NULL, SGP_N_VARS_1_3 }, /* 1.4.0: Model Exchange */
    { "{ab10baaa-9494-45c7-a723-458c62397ee0}", "1.4.0", NULL, SGP_N_VARS_1_5 }, /* 1.5.0: tau_1 starts at 20 N.m */
    { "{ca352196-09db-4ed0-9a2d-f7e9349fa826}", "1.5.0", NULL, SGP_N_VARS_1_5 }, /* 1.6.0 appended the split temperatures */
};

/* Terminals (FMI 3.0 terminalsAndIcons.xml; the FMI 2.0 names map to them as README.md tabulates). */
static const gf_terminal_member flange_1[] = {
    { "phi_1", "phi", "signal" },
    { "w_1", "w", "signal" },
    { "tau_1", "tau", "inflow" },
};
static const gf_terminal_member flange_2[] = {
    { "phi_2", "phi", "signal" },
    { "w_2", "w", "signal" },
    { "tau_2", "tau", "inflow" },
};
static const gf_terminal_member heat_port[] = {
    { "dT", "dT", "signal" },
    { "P_loss", "Q_flow", "outflow" },
};
static const gf_terminal terminals[] = {
    { "flange_1", GF_FLANGE,
      "The pinion: the torque driving it in, its angle and speed out",
      flange_1, sizeof flange_1 / sizeof flange_1[0] },
    { "flange_2", GF_FLANGE,
      "The wheel: the torque on it in, its angle and speed out",
      flange_2, sizeof flange_2 / sizeof flange_2[0] },
    { "heat_port", GF_HEAT_PORT,
      "The gear bodies: their temperature rise in, the mesh power loss flowing into them out",
      heat_port, sizeof heat_port / sizeof heat_port[0] },
};

static const gf_model spur_gear_pair = {
    .model_name = "SpurGearPair",
    .model_identifier = "SpurGearPair",
    .guid = "{b80e9240-8d29-4b75-bda1-33bc6882205e}",
    .description = "Dimensional torque-driven spur gear pair: two inertias on the line of action, mesh stiffness "
                   "and transmission error following the pinion angle, thermal backlash and mesh power loss",
    .version = "1.6.0",
    .releases = releases, .n_releases = sizeof releases / sizeof releases[0],
    .vars = vars, .n_vars = SGP_N_VARS,
    .terminals = terminals, .n_terminals = sizeof terminals / sizeof terminals[0],
    .units = units, .n_units = sizeof units / sizeof units[0],
    .display_units = display_units, .n_display_units = sizeof display_units / sizeof display_units[0],
    .n_y = N_Y, .n_d = N_D,
    .work_size = sizeof(gf_mesh_phases),
    .dependencies = dependencies, .n_dependencies = sizeof dependencies / sizeof dependencies[0],
    /* 0.1 s in steps of 0.1 ms: ten steps per mesh period up to a pinion speed of 300 rad/s (z1 = 20); tau_1 = 20 N.m
     * spins the unloaded pair up from rest to about 260 rad/s, the teeth in contact after the first impacts */
    .experiment = { 0.0, 0.1, 1e-4 },
    .tolerance_vr = SGP_RTOL,
    .prepare = prepare,
    .check_state = check_state,
    .init_state = init_state,
    .do_step = do_step,
    .outputs = outputs,
    .n_x = 4, .x_vr = me_states, .dx_vr = me_derivatives,
    .n_z = 2, .z_vr = me_indicators,
    .me_dependencies = me_dependencies, .n_me_dependencies = sizeof me_dependencies / sizeof me_dependencies[0],
    .me_eval = me_eval,
    .partial = partial,
};

const gf_model *gf_model_definition(void)
{
    return &spur_gear_pair;
}

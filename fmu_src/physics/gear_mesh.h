/*
 * gear_mesh.h -- the dimensional mesh law shared by SpurGearPair (inertias inside the FMU) and
 * SpurGearMeshCoupling (shaft angles and speeds in, torques out), so that both have one stiffness,
 * transmission error, backlash and damping:
 *
 *   k(th) = k_m [1 + sum_i s_i cos(i th + psi_i)],  th = z1 phi_1    (mesh phase from the pinion angle)
 *   e(th) = e_a cos(th + psi_e),  e' = -e_a z1 w_1 sin(th + psi_e)     (static transmission error)
 *   F = c_h x' + k f(x; b'),  x = r_b1 phi_1 - r_b2 phi_2 - e          (damping acts in every region)
 *   c_h = 2 xi sqrt(k_m m_e),  m_e = I1 I2 / (I1 r_b2^2 + I2 r_b1^2)
 *
 * The functions are static inline: they sit in SpurGearPair's right-hand side, which is called
 * millions of times per second.
 */
#ifndef GEARFMU_GEAR_MESH_H
#define GEARFMU_GEAR_MESH_H

#include <math.h>

#include "gear_physics.h"
#include "gf_common.h"

#define GF_MESH_HARMONICS 5

/* The gear and mesh parameters of SpurGearPair and SpurGearMeshCoupling (module .. mu, in this order, in both
 * variable lists) as ENTRY(id, table entry), the entry in the including file's PAR(name, type, start, unit,
 * display unit, description, min, max, flags) notation with its shorthands R, I, POS, NONNEG, FREE and M_PI: one
 * definition of names, start values, ranges and descriptions, and of the offsets GF_MESH_P_<id> below. */
#define GF_MESH_PARAMETERS(ENTRY)                                                                                       \
    ENTRY(MODULE, PAR("module", R, 0.005, "m", "mm", "Gear module", POS))                                               \
    ENTRY(Z1, PAR("z1", I, 20.0, NULL, NULL, "Number of teeth of the pinion", 1.0, INFINITY, 0))                        \
    ENTRY(Z2, PAR("z2", I, 40.0, NULL, NULL, "Number of teeth of the wheel", 1.0, INFINITY, 0))                         \
    ENTRY(ALPHA, PAR("alpha", R, 0.3490658503988659, "rad", "deg", "Pressure angle", 0.0, M_PI / 2, GF_MIN_EXCL |       \
        GF_MAX_EXCL))                                                                                                   \
    ENTRY(HA, PAR("ha", R, 1.0, NULL, NULL, "Addendum coefficient (tip radius r + ha*module)", NONNEG))                 \
    ENTRY(K_M, PAR("k_m", R, 4e8, "N/m", NULL, "Mean mesh stiffness", POS))                                             \
    ENTRY(S_1, PAR("s_1", R, 0.1, NULL, NULL, "Stiffness harmonic 1 relative to k_m", FREE))                            \
    ENTRY(S_2, PAR("s_2", R, 0.0, NULL, NULL, "Stiffness harmonic 2 relative to k_m", FREE))                            \
    ENTRY(S_3, PAR("s_3", R, 0.0, NULL, NULL, "Stiffness harmonic 3 relative to k_m", FREE))                            \
    ENTRY(S_4, PAR("s_4", R, 0.0, NULL, NULL, "Stiffness harmonic 4 relative to k_m", FREE))                            \
    ENTRY(S_5, PAR("s_5", R, 0.0, NULL, NULL, "Stiffness harmonic 5 relative to k_m", FREE))                            \
    ENTRY(PSI_1, PAR("psi_1", R, 0.0, "rad", "deg", "Phase of stiffness harmonic 1", FREE))                             \
    ENTRY(PSI_2, PAR("psi_2", R, 0.0, "rad", "deg", "Phase of stiffness harmonic 2", FREE))                             \
    ENTRY(PSI_3, PAR("psi_3", R, 0.0, "rad", "deg", "Phase of stiffness harmonic 3", FREE))                             \
    ENTRY(PSI_4, PAR("psi_4", R, 0.0, "rad", "deg", "Phase of stiffness harmonic 4", FREE))                             \
    ENTRY(PSI_5, PAR("psi_5", R, 0.0, "rad", "deg", "Phase of stiffness harmonic 5", FREE))                             \
    ENTRY(XI, PAR("xi", R, 0.05, NULL, NULL, "Mesh damping ratio (c_h = 2 xi sqrt(k_m m_e))", NONNEG))                  \
    ENTRY(BACKLASH, PAR("backlash", R, 2e-4, "m", "mm", "Nominal (cold) backlash 2b on the line of action", NONNEG))    \
    ENTRY(E_A, PAR("e_a", R, 1e-5, "m", "mm", "Amplitude of the static transmission error", NONNEG))                    \
    ENTRY(PSI_E, PAR("psi_e", R, 0.0, "rad", "deg", "Phase of the static transmission error", FREE))                    \
    ENTRY(GAMMA, PAR("gamma", R, 1.2e-5, "1/K", NULL, "Linear thermal expansion coefficient", NONNEG))                  \
    ENTRY(MU, PAR("mu", R, 0.05, NULL, NULL, "Sliding friction coefficient of the mesh (power loss model)",             \
        NONNEG))

/* Offsets of the parameters in GF_MESH_PARAMETERS, from `module` on: both models' value references of these
 * parameters are their own value reference of `module` plus these (checked at compile time in each model). */
#define GF_MESH_OFFSET(id, ...) GF_MESH_P_##id,
enum { GF_MESH_PARAMETERS(GF_MESH_OFFSET) GF_MESH_N_PARAMETERS };
#undef GF_MESH_OFFSET

/* The units and display units of both models' variables, as initializers of the model table's unit arrays (name,
 * factor, offset, exponents of kg, m, s, K, rad; display unit, its unit, factor, offset). */
#define GF_MESH_UNITS                                                                                                   \
    { "m", 1.0, 0.0, 1, 0, 0, 0, 0 }, { "kg.m2", 1.0, 0.0, 2, 1, 0, 0, 0 }, { "N/m", 1.0, 0.0, 0, 1, -2, 0, 0 },        \
    { "N", 1.0, 0.0, 1, 1, -2, 0, 0 }, { "N.m", 1.0, 0.0, 2, 1, -2, 0, 0 }, { "W", 1.0, 0.0, 2, 1, -3, 0, 0 },          \
    { "rad", 1.0, 0.0, 0, 0, 0, 0, 1 }, { "rad/s", 1.0, 0.0, 0, 0, -1, 0, 1 }, { "rad/s2", 1.0, 0.0, 0, 0, -2, 0, 1 },  \
    { "K", 1.0, 0.0, 0, 0, 0, 1, 0 }, { "1/K", 1.0, 0.0, 0, 0, 0, -1, 0 }
#define GF_MESH_DISPLAY_UNITS { "mm", "m", 1000.0, 0.0 }, { "deg", "rad", 57.29577951308232, 0.0 }

/* The split temperatures of both models (appended to their variable lists in this order, at the end), as ENTRY(id,
 * table entry) like GF_MESH_PARAMETERS: split_temperatures = 0 is eq. (6) (both gears at dT, a housing that does
 * not expand); 1 puts the pinion at dT with gamma, the wheel at dT_2 with gamma_2 and the housing at dT_h with
 * gamma_h (gf_backlash_reduction). The inputs take the model's INPUT(name, start, description) notation. */
#define GF_MESH_TEMPERATURES(ENTRY)                                                                                     \
    ENTRY(SPLIT, PAR("split_temperatures", I, 0.0, NULL, NULL,                                                          \
        "0: both gears at dT with gamma, a housing that does not expand (eq. 6); 1: the pinion at dT with gamma, "      \
        "the wheel at dT_2 with gamma_2, the housing (centre distance) at dT_h with gamma_h", 0.0, 1.0, 0))             \
    ENTRY(GAMMA_2, PAR("gamma_2", R, 1.2e-5, "1/K", NULL,                                                               \
        "Linear thermal expansion coefficient of the wheel (split_temperatures = 1)", NONNEG))                          \
    ENTRY(GAMMA_H, PAR("gamma_h", R, 1.2e-5, "1/K", NULL,                                                               \
        "Linear thermal expansion coefficient of the housing (split_temperatures = 1; aluminium about 2.3e-5)",         \
        NONNEG))                                                                                                        \
    ENTRY(DT_2, INPUT("dT_2", 50.0, "Wheel temperature rise (split_temperatures = 1)"))                                 \
    ENTRY(DT_H, INPUT("dT_h", 0.0, "Housing temperature rise: its expansion opens the centre distance "                \
        "(split_temperatures = 1)"))

#define GF_MESH_T_OFFSET(id, ...) GF_MESH_T_##id,
enum { GF_MESH_TEMPERATURES(GF_MESH_T_OFFSET) GF_MESH_N_TEMPERATURES };
#undef GF_MESH_T_OFFSET

/* Thermal reduction of backlash Delta_b1 (eq. 6) and b' = backlash/2 - Delta_b1/2 at dT, in m; `gear` points at
 * the model's value of `module` (GF_MESH_P_* offsets). */
static inline double gf_mesh_delta_b(const double *gear, double dT)
{
    return gf_thermal_backlash_reduction(dT, gear[GF_MESH_P_GAMMA], gear[GF_MESH_P_MODULE], gear[GF_MESH_P_Z1],
                                         gear[GF_MESH_P_Z2], gear[GF_MESH_P_ALPHA]);
}

static inline double gf_mesh_b_eff(const double *gear, double dT)
{
    return 0.5 * gear[GF_MESH_P_BACKLASH] - 0.5 * gf_mesh_delta_b(gear, dT);
}

/* The message of a closed backlash at dT (`when` follows "thermal interference", e.g. ""); returns `status`. */
static inline int gf_mesh_interference(const double *gear, double dT, const char *when, gf_msg *msg, int status)
{
    const double backlash = gear[GF_MESH_P_BACKLASH];
    return gf_msg_set(msg, status,
                      "thermal interference%s: the thermal expansion closed the backlash at dT = %g K "
                      "(Delta_b1 = %.6g m exceeds the nominal backlash %.6g m), giving b' = b_eff = %.6g m < 0; "
                      "the largest admissible dT for this gear is %.6g K", when, dT, gf_mesh_delta_b(gear, dT),
                      backlash, gf_mesh_b_eff(gear, dT),
                      gf_thermal_limit(backlash, gear[GF_MESH_P_GAMMA], gear[GF_MESH_P_MODULE], gear[GF_MESH_P_Z1],
                                       gear[GF_MESH_P_Z2], gear[GF_MESH_P_ALPHA]));
}

/* Delta_b1 at pinion temperature rise dT with the split temperatures `temps` (the model's value of
 * split_temperatures, GF_MESH_T_* offsets): eq. (6) unless split, else gf_backlash_reduction. */
static inline double gf_mesh_delta_b_split(const double *gear, const double *temps, double dT)
{
    if (temps[GF_MESH_T_SPLIT] == 0.0) return gf_mesh_delta_b(gear, dT);
    gf_thermal_strains e;
    e.pinion = dT * gear[GF_MESH_P_GAMMA];
    e.wheel = temps[GF_MESH_T_DT_2] * temps[GF_MESH_T_GAMMA_2];
    e.housing = temps[GF_MESH_T_DT_H] * temps[GF_MESH_T_GAMMA_H];
    return gf_backlash_reduction(e, gear[GF_MESH_P_MODULE], gear[GF_MESH_P_Z1], gear[GF_MESH_P_Z2],
                                 gear[GF_MESH_P_ALPHA]);
}

static inline double gf_mesh_b_eff_split(const double *gear, const double *temps, double dT)
{
    return 0.5 * gear[GF_MESH_P_BACKLASH] - 0.5 * gf_mesh_delta_b_split(gear, temps, dT);
}

/* d(Delta_b1)/d(dT_i) with the split temperatures: which = 0 the pinion's dT, 1 the wheel's dT_2, 2 the
 * housing's dT_h (without a split only dT acts, through eq. 6). */
static inline double gf_mesh_delta_b_rate(const double *gear, const double *temps, double dT, int which)
{
    if (temps[GF_MESH_T_SPLIT] == 0.0)
        return which == 0 ? gf_thermal_backlash_rate(dT, gear[GF_MESH_P_GAMMA], gear[GF_MESH_P_MODULE],
                                                     gear[GF_MESH_P_Z1], gear[GF_MESH_P_Z2], gear[GF_MESH_P_ALPHA])
                          : 0.0;
    gf_thermal_strains e;
    e.pinion = dT * gear[GF_MESH_P_GAMMA];
    e.wheel = temps[GF_MESH_T_DT_2] * temps[GF_MESH_T_GAMMA_2];
    e.housing = temps[GF_MESH_T_DT_H] * temps[GF_MESH_T_GAMMA_H];
    double r[3];
    gf_backlash_reduction_rates(e, gear[GF_MESH_P_MODULE], gear[GF_MESH_P_Z1], gear[GF_MESH_P_Z2],
                                gear[GF_MESH_P_ALPHA], r);
    const double gamma[3] = { gear[GF_MESH_P_GAMMA], temps[GF_MESH_T_GAMMA_2], temps[GF_MESH_T_GAMMA_H] };
    return gamma[which] * r[which];
}

/* The message of a closed backlash with the split temperatures (as gf_mesh_interference without a split). */
static inline int gf_mesh_interference_split(const double *gear, const double *temps, double dT, const char *when,
                                             gf_msg *msg, int status)
{
    if (temps[GF_MESH_T_SPLIT] == 0.0) return gf_mesh_interference(gear, dT, when, msg, status);
    return gf_msg_set(msg, status,
                      "thermal interference%s: the thermal expansion closed the backlash at dT = %g K (pinion), "
                      "dT_2 = %g K (wheel), dT_h = %g K (housing) (Delta_b1 = %.6g m exceeds the nominal backlash "
                      "%.6g m), giving b' = b_eff = %.6g m < 0", when, dT, temps[GF_MESH_T_DT_2],
                      temps[GF_MESH_T_DT_H], gf_mesh_delta_b_split(gear, temps, dT), gear[GF_MESH_P_BACKLASH],
                      gf_mesh_b_eff_split(gear, temps, dT));
}

/* cos and sin of the fixed phases psi_1..psi_5 and psi_e, kept in an instance's work memory and
 * recomputed only when a phase changes. */
typedef struct {
    int valid;
    double psi[GF_MESH_HARMONICS + 1];
    double cpsi[GF_MESH_HARMONICS + 1], spsi[GF_MESH_HARMONICS + 1];
} gf_mesh_phases;

/* The constants of the law for one doStep. */
typedef struct {
    double z1, km, c, e_a;               /* pinion teeth, mean stiffness, damping coefficient c_h, TE amplitude */
    double cpe, spe;                     /* cos, sin of psi_e */
    double s[GF_MESH_HARMONICS], cpsi[GF_MESH_HARMONICS], spsi[GF_MESH_HARMONICS];
    int n_harm;                          /* harmonics up to the last nonzero one */
} gf_mesh_law;

/* psi[0..4]: the harmonics' phases, psi[5]: psi_e. */
static inline void gf_mesh_phases_update(gf_mesh_phases *w, const double *psi_harm, double psi_e)
{
    for (int i = 0; i <= GF_MESH_HARMONICS; ++i) {
        const double psi = (i < GF_MESH_HARMONICS) ? psi_harm[i] : psi_e;
        if (!w->valid || w->psi[i] != psi) {
            w->psi[i] = psi;
            w->cpsi[i] = cos(psi);
            w->spsi[i] = sin(psi);
        }
    }
    w->valid = 1;
}

/* s: the relative harmonics s_1..s_5. */
static inline void gf_mesh_law_set(gf_mesh_law *l, const gf_mesh_phases *w, double z1, double km, double c,
                                   double e_a, const double *s)
{
    l->z1 = z1;
    l->km = km;
    l->c = c;
    l->e_a = e_a;
    l->cpe = w->cpsi[GF_MESH_HARMONICS];
    l->spe = w->spsi[GF_MESH_HARMONICS];
    l->n_harm = 0;
    for (int i = 0; i < GF_MESH_HARMONICS; ++i) {
        l->s[i] = s[i];
        l->cpsi[i] = w->cpsi[i];
        l->spsi[i] = w->spsi[i];
        if (s[i] != 0.0) l->n_harm = i + 1;
    }
}

/* k(th)/k_m - 1 from c1 = cos(th), s1 = sin(th). */
static inline double gf_mesh_harmonics(const gf_mesh_law *l, double c1, double s1)
{
    double ci = c1, si = s1, sum = 0.0;
    for (int i = 0; i < l->n_harm; ++i) {
        sum += l->s[i] * (ci * l->cpsi[i] - si * l->spsi[i]); /* cos(i th + psi_i) */
        const double cn = ci * c1 - si * s1, sn = si * c1 + ci * s1;
        ci = cn;
        si = sn;
    }
    return sum;
}

/* Transmission error e and its rate from cos/sin of th and the pinion speed w1. */
static inline void gf_mesh_te(const gf_mesh_law *l, double co, double si, double w1, double *e, double *ed)
{
    const double ce = co * l->cpe - si * l->spe, se = si * l->cpe + co * l->spe;
    *e = l->e_a * ce;
    *ed = -l->e_a * l->z1 * w1 * se;
}

/* The law's slopes in the pinion angle at cos/sin of th = z1 phi_1 (Model Exchange's exact partials): de/dphi_1,
 * its derivative d2e/dphi_1^2, and dk/dphi_1. */
static inline void gf_mesh_slopes(const gf_mesh_law *l, double co, double si, double *de, double *dde, double *dk)
{
    const double ce = co * l->cpe - si * l->spe, se = si * l->cpe + co * l->spe;
    *de = -l->e_a * l->z1 * se;
    *dde = -l->e_a * l->z1 * l->z1 * ce;
    double dh = 0.0, ci = co, sn = si;
    for (int i = 0; i < l->n_harm; ++i) { /* d/dphi_1 cos(i th + psi_i) = -i z1 sin(i th + psi_i) */
        dh -= l->s[i] * (i + 1) * l->z1 * (sn * l->cpsi[i] + ci * l->spsi[i]);
        const double cn = ci * co - sn * si, s2 = sn * co + ci * si;
        ci = cn;
        sn = s2;
    }
    *dk = l->km * dh;
}

/* d(F)/d(known) and d(f_el)/d(known) from the sensitivities of x, xd, k and b' (Model Exchange's partials): f is the
 * dead zone's value at x (region: its side, 0 in the gap; b' = 0: one linear region). */
static inline void gf_mesh_force_slopes(const gf_mesh_law *l, double k, double f, double region, double b, double sx,
                                        double sxd, double sk, double sb, double *dF, double *df_el)
{
    const double contact = b > 0.0 ? (region != 0.0 ? 1.0 : 0.0) : 1.0;
    const double df = contact * sx - (b > 0.0 ? region : 0.0) * sb;
    *df_el = sk * f + k * df;
    *dF = l->c * sxd + *df_el;
}

/* What a Model Exchange partial of the mesh is taken with respect to: the pinion's and wheel's angles and speeds,
 * the temperature rise, or anything else (no direct effect on the mesh). */
typedef enum { GF_MESH_BY_PHI_1, GF_MESH_BY_W_1, GF_MESH_BY_PHI_2, GF_MESH_BY_W_2, GF_MESH_BY_DT, GF_MESH_BY_DT_2,
               GF_MESH_BY_DT_H, GF_MESH_BY_OTHER } gf_mesh_known;

/* d(x, x', k, b')/d(known) of the mesh. */
typedef struct {
    double x, xd, k, b;
} gf_mesh_sens;

/* The sensitivities of the deflection x = r_b1 phi_1 - r_b2 phi_2 - e, its rate, the stiffness and b' to one
 * known, at pinion speed w1; de, dde, dk are gf_mesh_slopes at the point; `gear` points at the model's value of
 * `module` (GF_MESH_P_* offsets), `temps` at its split_temperatures (GF_MESH_T_*). */
static inline gf_mesh_sens gf_mesh_sensitivity(gf_mesh_known by, double rb1, double rb2, double de, double dde,
                                               double dk, double w1, const double *gear, const double *temps,
                                               double dT)
{
    gf_mesh_sens s = { 0.0, 0.0, 0.0, 0.0 };
    switch (by) {
    case GF_MESH_BY_PHI_1: s.x = rb1 - de; s.xd = -dde * w1; s.k = dk; break;
    case GF_MESH_BY_W_1: s.xd = rb1 - de; break;
    case GF_MESH_BY_PHI_2: s.x = -rb2; break;
    case GF_MESH_BY_W_2: s.xd = -rb2; break;
    case GF_MESH_BY_DT: s.b = -0.5 * gf_mesh_delta_b_rate(gear, temps, dT, 0); break;
    case GF_MESH_BY_DT_2: s.b = -0.5 * gf_mesh_delta_b_rate(gear, temps, dT, 1); break;
    case GF_MESH_BY_DT_H: s.b = -0.5 * gf_mesh_delta_b_rate(gear, temps, dT, 2); break;
    default: break;
    }
    return s;
}

/* d(P_loss)/d(known) of the mesh power loss P_loss = mu s_mean |f_el| (|w1| + |w2|), from the slope df_el of the
 * elastic force. */
static inline double gf_mesh_loss_slope(double mu, double sbar, double f_el, double df_el, double w1, double w2,
                                        gf_mesh_known by)
{
    const double speeds = fabs(w1) + fabs(w2);
    const double w = by == GF_MESH_BY_W_1 ? w1 : by == GF_MESH_BY_W_2 ? w2 : 0.0;
    const double sign_f = (f_el > 0) - (f_el < 0);
    return mu * sbar * (sign_f * df_el * speeds + fabs(f_el) * ((w > 0) - (w < 0)));
}

/* Equivalent mass on the line of action and the damping coefficient c_h = 2 xi sqrt(k_m m_e). */
static inline double gf_mesh_equivalent_mass(double I1, double I2, double rb1, double rb2)
{
    return I1 * I2 / (I1 * rb2 * rb2 + I2 * rb1 * rb1);
}

static inline double gf_mesh_damping(double xi, double km, double m_e)
{
    return 2.0 * xi * sqrt(km * m_e);
}

#endif /* GEARFMU_GEAR_MESH_H */

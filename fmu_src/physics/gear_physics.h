/*
 * gear_physics.h -- gear physics shared by every gearfmu model:
 * the backlash dead zone (eqs. 5 and 8 of the paper), the thermal reduction
 * of backlash (eq. 6), and the Fourier series of the mesh stiffness (eq. 3).
 */
#ifndef GEARFMU_GEAR_PHYSICS_H
#define GEARFMU_GEAR_PHYSICS_H

/* Contact regions of the dead zone. */
enum { GF_BACK_SIDE = -1, GF_SEPARATED = 0, GF_DRIVE_SIDE = 1 };

/* Reduction of backlash Delta_b1 by thermal expansion, eq. (6):
 *   Delta_b1 = dT g (1 + dT g) m pi + m dT g (z1 + z2) sin(alpha) / 2
 * dT in K, gamma in 1/K, module in any length unit (the result has the same
 * unit), alpha in rad. */
double gf_thermal_backlash_reduction(double dT, double gamma, double module,
                                     double z1, double z2, double alpha);

/* d(Delta_b1)/d(dT): the rate at which the thermal expansion closes the backlash (m/K). */
double gf_thermal_backlash_rate(double dT, double gamma, double module, double z1, double z2, double alpha);

/* The temperature rise at which Delta_b1 equals `backlash` (same length unit as module): the largest
 * admissible dT of the gear, the positive root of eq. (6) in dT. INFINITY when gamma == 0. */
double gf_thermal_limit(double backlash, double gamma, double module, double z1, double z2, double alpha);

/* Thermal strains gamma_i dT_i of pinion, wheel and housing. */
typedef struct {
    double pinion, wheel, housing;
} gf_thermal_strains;

/* Eq. (6) generalised to a pinion, a wheel and a housing that each expand with their own strain:
 *   Delta_b1 = m pi [e1 (1 + e1) + e2 (1 + e2)] / 2 + m [e1 z1 + e2 z2 - e_h (z1 + z2)] sin(alpha) / 2
 * (each gear's tooth thickness grows with its own strain, each pitch radius r_i = m z_i / 2 by e_i r_i, and the
 * housing's centre distance a = r1 + r2 by e_h a). With e1 == e2 == e and e_h == 0 it is eq. (6) bit for bit;
 * a housing that expands more than the gears (steel gears in aluminium) gains backlash (Delta_b1 < 0). */
double gf_backlash_reduction(gf_thermal_strains e, double module, double z1, double z2, double alpha);

/* d(Delta_b1)/d(e_i) of gf_backlash_reduction for the pinion, wheel and housing strain (rate[0..2]). */
void gf_backlash_reduction_rates(gf_thermal_strains e, double module, double z1, double z2, double alpha,
                                 double rate[3]);

/* Elastic deflection in a contact region (the branch of f' in eq. 8):
 * x - b (drive side), 0 (separated), x + b (back side). */
double gf_dead_zone_branch(int region, double x, double b);

/* The region that contains x for half backlash b >= 0. On the boundary
 * (|x| == b) the velocity decides: moving into contact gives contact. */
int gf_dead_zone_region(double x, double v, double b);

/* Dead-zone function f'(x) of eq. (8) (region chosen from x alone). */
double gf_dead_zone(double x, double b);

/* Relative stiffness 1 + s1 cos(th) + s2 cos(2 th) + s3 cos(3 th), from
 * c = cos(th) by the Chebyshev identities (one cosine per call). */
double gf_stiffness_series3(double c, double s1, double s2, double s3);


/* Involute spur-pair geometry (standard gears, no profile shift). Lengths in
 * the unit of `module`. */
typedef struct {
    double r1, r2;     /* pitch radii */
    double rb1, rb2;   /* base radii */
    double ra1, ra2;   /* tip radii (addendum ha * module) */
    double g_a, g_f;   /* approach and recess lengths of the path of contact */
    double p_b;        /* base pitch */
    double eps_alpha;  /* transverse contact ratio (g_a + g_f) / p_b */
} gf_spur_geometry;

void gf_spur_geometry_of(double module, double z1, double z2, double alpha, double ha, gf_spur_geometry *g);

/* Mean distance of the contact point from the pitch point over the path of
 * contact (for uniform motion along it): (g_a^2 + g_f^2) / (2 (g_a + g_f)). */
double gf_mean_sliding_distance(const gf_spur_geometry *g);

#endif /* GEARFMU_GEAR_PHYSICS_H */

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

/* The temperature rise at which Delta_b1 equals `backlash` (same length unit as module): the largest
 * admissible dT of the gear, the positive root of eq. (6) in dT. INFINITY when gamma == 0. */
/* d(Delta_b1)/d(dT): the rate at which the thermal expansion closes the backlash (m/K). */
double gf_thermal_backlash_rate(double dT, double gamma, double module, double z1, double z2, double alpha);

double gf_thermal_limit(double backlash, double gamma, double module, double z1, double z2, double alpha);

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

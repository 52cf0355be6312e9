/* gear_physics.c -- see gear_physics.h. */
#include "gear_physics.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

double gf_thermal_backlash_reduction(double dT, double gamma, double module,
                                     double z1, double z2, double alpha)
{
    const double e = dT * gamma; /* thermal strain */
    return e * (1.0 + e) * module * M_PI + module * e * (z1 + z2) * sin(alpha) / 2.0;
}

double gf_thermal_backlash_rate(double dT, double gamma, double module, double z1, double z2, double alpha)
{
    const double e = dT * gamma;
    return gamma * (1.0 + 2.0 * e) * module * M_PI + module * gamma * (z1 + z2) * sin(alpha) / 2.0;
}

double gf_backlash_reduction(gf_thermal_strains e, double module, double z1, double z2, double alpha)
{
    const double e1 = e.pinion, e2 = e.wheel;
    /* written so that e1 == e2, e_h == 0 repeats eq. (6)'s operations: (t + t) m pi / 2 == t m pi exactly */
    const double thickness = (e1 * (1.0 + e1) + e2 * (1.0 + e2)) * module * M_PI / 2.0;
    const double gears = (e1 == e2) ? module * e1 * (z1 + z2) : module * (e1 * z1 + e2 * z2);
    const double housing = module * e.housing * (z1 + z2);
    return thickness + (gears - housing) * sin(alpha) / 2.0;
}

void gf_backlash_reduction_rates(gf_thermal_strains e, double module, double z1, double z2, double alpha,
                                 double rate[3])
{
    const double s = sin(alpha) / 2.0;
    rate[0] = (1.0 + 2.0 * e.pinion) * module * M_PI / 2.0 + module * z1 * s;
    rate[1] = (1.0 + 2.0 * e.wheel) * module * M_PI / 2.0 + module * z2 * s;
    rate[2] = -module * (z1 + z2) * s;
}

double gf_thermal_limit(double backlash, double gamma, double module, double z1, double z2, double alpha)
{
    if (!(gamma > 0.0)) return INFINITY;
    /* pi e^2 + c e - backlash / module = 0 for the strain e = dT gamma */
    const double c = M_PI + (z1 + z2) * sin(alpha) / 2.0, q = backlash / module;
    const double e = 2.0 * q / (c + sqrt(c * c + 4.0 * M_PI * q)); /* the positive root, without cancellation */
    return e / gamma;
}

double gf_dead_zone_branch(int region, double x, double b)
{
    if (region > 0) return x - b;
    if (region < 0) return x + b;
    return 0.0;
}

int gf_dead_zone_region(double x, double v, double b)
{
    if (x > b) return GF_DRIVE_SIDE;
    if (x < -b) return GF_BACK_SIDE;
    if (b == 0.0) return (v < 0.0) ? GF_BACK_SIDE : GF_DRIVE_SIDE;
    if (x == b && v > 0.0) return GF_DRIVE_SIDE;
    if (x == -b && v < 0.0) return GF_BACK_SIDE;
    return GF_SEPARATED;
}

double gf_dead_zone(double x, double b)
{
    if (x > b) return x - b;
    if (x < -b) return x + b;
    return 0.0;
}

double gf_stiffness_series3(double c, double s1, double s2, double s3)
{
    const double c2 = 2.0 * c * c - 1.0;       /* cos 2th */
    const double c3 = (4.0 * c * c - 3.0) * c; /* cos 3th */
    return 1.0 + s1 * c + s2 * c2 + s3 * c3;
}

void gf_spur_geometry_of(double module, double z1, double z2, double alpha, double ha, gf_spur_geometry *g)
{
    const double ca = cos(alpha), sa = sin(alpha);
    g->r1 = 0.5 * module * z1;
    g->r2 = 0.5 * module * z2;
    g->rb1 = g->r1 * ca;
    g->rb2 = g->r2 * ca;
    g->ra1 = g->r1 + ha * module;
    g->ra2 = g->r2 + ha * module;
    g->g_f = sqrt(g->ra1 * g->ra1 - g->rb1 * g->rb1) - g->r1 * sa;
    g->g_a = sqrt(g->ra2 * g->ra2 - g->rb2 * g->rb2) - g->r2 * sa;
    g->p_b = M_PI * module * ca;
    g->eps_alpha = (g->g_a + g->g_f) / g->p_b;
}

double gf_mean_sliding_distance(const gf_spur_geometry *g)
{
    const double L = g->g_a + g->g_f;
    return L > 0.0 ? (g->g_a * g->g_a + g->g_f * g->g_f) / (2.0 * L) : 0.0;
}

/*
 * test_semi_analytic.c -- unit tests of the semi-analytic integrator (fmu_src/integrators/semi_analytic.c) on
 * cases with closed-form solutions, without any model or FMI layer:
 *
 *   1. exact linear cases (b = 0, one region): the damped oscillator x'' + 2 zeta x' + x = 0 and the same with a
 *      constant force, over many sub-intervals and periods, to rounding;
 *   2. the state-transition matrix of the linear case: the closed-form fundamental matrix, det = e^(-2 zeta t);
 *   3. crossing location: free flight at constant speed reaching x = b at t = 2, half a contact oscillation,
 *      free flight back: the state and two located switchings;
 *   4. a double crossing inside one sub-interval (both ends in free flight): a brief touch of the contact
 *      surface under a force pulling away, found (two switchings) and integrated exactly;
 *   5. the limits: a step ending beyond what the grid resolves stops at its end with GF_INCOMPLETE.
 *
 * Built and run by tests/test_integrator.py (with AddressSanitizer and UBSan). Prints "N passed, M failed".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "semi_analytic.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int passed, failed;

#define EXPECT(cond, ...)                                                          \
    do {                                                                           \
        if (cond) ++passed;                                                        \
        else { ++failed; fprintf(stderr, "FAILED (line %d): ", __LINE__);          \
               fprintf(stderr, __VA_ARGS__); fputc('\n', stderr); }                \
    } while (0)

static gf_sa_tables *tables;
static char text[512];
static gf_msg msg = { text, sizeof text };

/* Tables for x'' + 2 zeta x' + kappa f(x) = F with constant kappa and F, forcing frequency w = 1. */
static int prepare(double zeta, double kappa, double force)
{
    gf_sa_system sys;
    memset(&sys, 0, sizeof sys);
    sys.zeta = zeta;
    sys.w = 1.0;
    sys.kc[0] = kappa;
    sys.fc[0] = force;
    tables->valid = 0;
    return gf_sa_prepare(tables, &sys, &msg);
}

/* Advance (x0, v0) from 0 to t_end with clearance b, tangents = 2; the counts in *n. */
static int advance(gf_sa_state *s, double x0, double v0, double t_end, double b, gf_sa_counts *n)
{
    memset(s, 0, sizeof *s);
    memset(n, 0, sizeof *n);
    s->x = x0;
    s->v = v0;
    s->w[0] = 1.0;
    s->w[3] = 1.0;
    s->region = gf_sa_region(x0, v0, b);
    s->tangents = 2;
    return gf_sa_advance(tables, s, t_end, b, 1e300, n, &msg);
}

static void linear_cases(void)
{
    const double zeta = 0.05, wd = sqrt(1.0 - zeta * zeta);
    EXPECT(prepare(zeta, 1.0, 0.0) == GF_OK, "prepare: %s", text);
    gf_sa_state s;
    gf_sa_counts n;
    const double t = 37.0; /* about 6 periods, ~94 sub-intervals */
    EXPECT(advance(&s, 1.0, 0.0, t, 0.0, &n) == GF_OK, "advance: %s", text);
    const double e = exp(-zeta * t);
    const double x = e * (cos(wd * t) + zeta / wd * sin(wd * t)), v = -e / wd * sin(wd * t);
    EXPECT(fabs(s.x - x) < 1e-13 && fabs(s.v - v) < 1e-13, "damped oscillator: (%.17g, %.17g) vs (%.17g, %.17g)",
           s.x, s.v, x, v);
    EXPECT(s.t == t && n.events == 0.0, "lands on t_end without switchings (t = %.17g, %g events)", s.t, n.events);
    /* the state-transition matrix: columns are the solutions from (1, 0) and (0, 1) */
    const double xb = e / wd * sin(wd * t), vb = e * (cos(wd * t) - zeta / wd * sin(wd * t));
    EXPECT(fabs(s.stm[0] - x) < 1e-13 && fabs(s.stm[2] - v) < 1e-13 && fabs(s.stm[1] - xb) < 1e-13
           && fabs(s.stm[3] - vb) < 1e-13, "stm [%g %g; %g %g]", s.stm[0], s.stm[1], s.stm[2], s.stm[3]);
    const double det = s.stm[0] * s.stm[3] - s.stm[1] * s.stm[2];
    EXPECT(fabs(det - exp(-2.0 * zeta * t)) < 1e-13, "det(stm) = %.17g vs e^(-2 zeta t) = %.17g", det,
           exp(-2.0 * zeta * t));
    /* a constant force: the same oscillation about x = F */
    EXPECT(prepare(zeta, 1.0, 0.3) == GF_OK, "prepare with force: %s", text);
    EXPECT(advance(&s, 1.3, 0.0, t, 0.0, &n) == GF_OK, "advance with force: %s", text);
    EXPECT(fabs(s.x - (0.3 + x)) < 1e-13 && fabs(s.v - v) < 1e-13, "forced: (%.17g, %.17g)", s.x, s.v);
}

/* Free flight at speed 1/2 from x = 0 to the surface x = b = 1 (t = 2), half a contact oscillation of
 * u = x - b'' + u = 0 (duration pi), free flight back at speed -1/2. */
static void crossing_location(void)
{
    EXPECT(prepare(0.0, 1.0, 0.0) == GF_OK, "prepare: %s", text);
    gf_sa_state s;
    gf_sa_counts n;
    const double t_end = 2.0 + M_PI + 1.0;
    EXPECT(advance(&s, 0.0, 0.5, t_end, 1.0, &n) == GF_OK, "advance: %s", text);
    EXPECT(fabs(s.x - 0.5) < 1e-12 && fabs(s.v + 0.5) < 1e-12, "after the contact: (%.17g, %.17g)", s.x, s.v);
    EXPECT(n.events == 2.0 && s.region == 0, "two switchings (%g), back in free flight (region %d)", n.events,
           s.region);
    EXPECT(fabs(s.x_hi - 1.5) < 1e-12 && fabs(s.x_lo - 0.0) < 1e-15, "extremes [%.17g, %.17g]", s.x_lo, s.x_hi);
    /* stopping inside the contact: u = 0.5 sin(t - 2) */
    EXPECT(advance(&s, 0.0, 0.5, 3.0, 1.0, &n) == GF_OK && n.events == 1.0 && s.region == 1, "into contact");
    EXPECT(fabs(s.x - (1.0 + 0.5 * sin(1.0))) < 1e-12 && fabs(s.v - 0.5 * cos(1.0)) < 1e-12,
           "in contact: (%.17g, %.17g)", s.x, s.v);
}

/* In free flight just below the surface x = b, moving up slowly under a force F = -1: it touches the contact
 * region (kappa = 1) briefly and leaves it, all within the first sub-interval. */
static void double_crossing(void)
{
    const double b = 1.0, delta = 1e-8, v0 = 1e-3;
    EXPECT(prepare(0.0, 1.0, -1.0) == GF_OK, "prepare: %s", text);
    gf_sa_state s;
    gf_sa_counts n;
    const double t_end = 0.1; /* well inside the first sub-interval (2 pi / n_sub) */
    EXPECT(t_end < tables->h, "sub-interval %g", tables->h);
    EXPECT(advance(&s, b - delta, v0, t_end, b, &n) == GF_OK, "advance: %s", text);
    const double v1 = sqrt(v0 * v0 - 2.0 * delta);     /* speed at the surface */
    const double t_in = v0 - v1;                        /* free flight: x = x0 + v0 t - t^2/2 */
    const double t_out = t_in + 2.0 * atan(v1);         /* in contact: u = -1 + cos + v1 sin returns to 0 */
    const double s_out = t_end - t_out;
    const double x = b - v1 * s_out - 0.5 * s_out * s_out, v = -v1 - s_out;
    EXPECT(n.events == 2.0 && s.region == 0, "a double crossing: %g switchings, region %d", n.events, s.region);
    EXPECT(fabs(s.x - x) < 1e-13 && fabs(s.v - v) < 1e-13, "after the touch: (%.17g, %.17g) vs (%.17g, %.17g)",
           s.x, s.v, x, v);
    EXPECT(s.x_hi > b && s.x_hi - b < 1e-6, "the touch shows in x_hi = b + %g", s.x_hi - b);
}

static void limits(void)
{
    EXPECT(prepare(0.05, 1.0, 0.0) == GF_OK, "prepare: %s", text);
    gf_sa_state s;
    gf_sa_counts n;
    memset(&s, 0, sizeof s);
    s.t = tables->h * 0x1p53;
    s.x = 1.0;
    EXPECT(gf_sa_advance(tables, &s, s.t * 2.0, 0.0, 1e300, &n, &msg) == GF_INCOMPLETE && s.t == tables->h * 0x1p53,
           "beyond the grid: nothing integrated, GF_INCOMPLETE (%s)", text);
    memset(&n, 0, sizeof n);
    s.t = 0.0;
    n.max_pieces = 10.0; /* a step to 1e30: stopped at the work limit, never an error */
    EXPECT(gf_sa_advance(tables, &s, 1e30, 0.0, 1e300, &n, &msg) == GF_INCOMPLETE && s.t > 0.0 && s.t < 1e30,
           "far end: %s", text);
}

/* A forcing period of up to 65536 sub-intervals in at most 16 MB per instance; a longer one is refused clearly. */
static void memory_and_long_periods(void)
{
    EXPECT(sizeof(gf_sa_tables) <= (16u << 20), "tables of %zu bytes exceed 16 MB", sizeof(gf_sa_tables));
    gf_sa_system sys;
    memset(&sys, 0, sizeof sys);
    sys.zeta = 0.05;
    sys.kc[0] = 1.0;
    sys.kc[1] = 0.3;
    sys.w = 1e-3;
    tables->valid = 0;
    EXPECT(gf_sa_prepare(tables, &sys, &msg) == GF_OK && tables->n_sub > GF_SA_POLY_SLOTS,
           "w = 1e-3: %d sub-intervals (%s)", tables->n_sub, text);
    sys.w = 1e-300;
    EXPECT(gf_sa_prepare(tables, &sys, &msg) == GF_ERROR && strstr(text, "is too low") && strstr(text, "method = 1"),
           "w = 1e-300 refused: %s", text);
}

int main(void)
{
    tables = (gf_sa_tables *)calloc(1, sizeof *tables);
    memory_and_long_periods();
    if (!tables) return 2;
    linear_cases();
    crossing_location();
    double_crossing();
    limits();
    free(tables);
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

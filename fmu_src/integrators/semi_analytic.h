/*
 * semi_analytic.h -- exact integrator for a periodically forced oscillator
 * with a dead zone (clearance), between and across its switchings:
 *
 *   x'' + 2 zeta x' + kappa(t) f(x) = F(t)
 *   f(x) = x - b (x > b),  0 (|x| <= b),  x + b (x < -b),  b >= 0
 *   kappa(t), F(t): trigonometric polynomials of period T = 2 pi / w
 *
 * In each region, in its own coordinate u = x - b (region +1), x (region 0)
 * or x + b (region -1), the equation is linear:
 *
 *   u'' + 2 zeta u' + K(t) u = F(t),   K = kappa in contact, K = 0 in free flight,
 *
 * and independent of b. The forcing period is split into N equal
 * sub-intervals; for each one and each region kind the tables hold Taylor
 * coefficients (in tau = sigma / h, sigma the time since the sub-interval
 * start, h = T / N) of two homogeneous solutions A (A = 1, A' = 0 at sigma = 0),
 * B (0, 1) and one particular solution P (0, 0), their values at the end (a
 * 2x2 map and a vector), bounds of |A''|, |B''|, |P''|, and Bernstein
 * coefficients. The tables depend on zeta, w, kappa and F only: a new b (a
 * temperature change) moves the switching thresholds and costs nothing.
 *
 * A sub-interval without a switching costs one affine map of the state and a
 * linear map of the tangent vectors (and of the state-transition matrix, which is not
 * renormalised), after a rigorous no-crossing test
 * (linear interpolation of the switching function plus the bound h^2/8 sup|g''|).
 * Where that test fails, the switching polynomial goes into Bernstein form:
 * no sign change proves there is no root; one sign change brackets exactly
 * one; otherwise it is subdivided (de Casteljau), so a grazing double crossing
 * inside one sub-interval is found even though both end points lie on the
 * same side. The first root is refined by bracketed Newton to machine
 * precision, the state there is taken from the polynomials and put exactly on
 * the contact surface, and the sub-interval is finished in the new region
 * (its solution expressed in the new region's tables through the inverse of
 * their fundamental matrix at the switching time). f is continuous, so the
 * saltation matrix is the identity and the tangent vectors pass unchanged.
 *
 * There is no global mutable state: the tables live in caller memory (one per
 * model instance) and every call works on its arguments only.
 */
#ifndef GEARFMU_SEMI_ANALYTIC_H
#define GEARFMU_SEMI_ANALYTIC_H

#include "gf_common.h"

#define GF_SA_MIN_SUB 16    /* fewest sub-intervals per period (a power of two) */
#define GF_SA_MAX_SUB 65536 /* most sub-intervals per period (a forcing period of up to 98304 / rho) */
#define GF_SA_POLY_SLOTS 256 /* polynomials kept: every sub-interval's up to this many per period, else a cache */
#define GF_SA_MAX_DEG 28    /* highest Taylor degree computed */
#define GF_SA_NC (GF_SA_MAX_DEG + 1)
#define GF_SA_MAX_HARM 3    /* highest harmonic of kappa and F */
#define GF_SA_MAX_EVENTS 64 /* most switchings within one sub-interval (more: chattering, an error) */

/* The system: zeta, w and the Fourier coefficients of kappa and F,
 * kappa(t) = sum_n kc[n] cos(n w t) + ks[n] sin(n w t) (ks[0] unused). */
typedef struct {
    double zeta;
    double w;
    double kc[GF_SA_MAX_HARM + 1], ks[GF_SA_MAX_HARM + 1];
    double fc[GF_SA_MAX_HARM + 1], fs[GF_SA_MAX_HARM + 1];
} gf_sa_system;

/* What a sub-interval without a switching needs, per region kind. */
typedef struct {
    double m[6];   /* A(h), B(h), P(h), A'(h), B'(h), P'(h) (derivatives in sigma) */
    double d2[3];  /* bounds of |A''|, |B''|, |P''| (in sigma) on the sub-interval */
} gf_sa_map;

/* Polynomials of one sub-interval and region kind, in tau in [0, 1]. */
typedef struct {
    double a[GF_SA_NC], b[GF_SA_NC], p[GF_SA_NC];    /* Taylor coefficients */
    double ba[GF_SA_NC], bb[GF_SA_NC], bp[GF_SA_NC]; /* Bernstein coefficients */
    double da[GF_SA_NC], db[GF_SA_NC], dp[GF_SA_NC]; /* Taylor coefficients of d/dtau */
} gf_sa_poly;

/* Region kinds. */
enum { GF_SA_FREE = 0, GF_SA_CONTACT = 1 };

/* The tables: derived data, rebuilt from the system (not part of a
 * serialized state). About 10.5 MB of address space, of which a period of
 * n_sub sub-intervals touches 144 n_sub bytes of maps and at most 1.07 MB of
 * polynomials; allocate one per instance (zeroed).
 *
 * Every sub-interval's end map is kept (what a sub-interval without a
 * switching needs). The polynomials (what locating a switching, a turning
 * point or a partial sub-interval needs) are kept for every sub-interval when
 * a period has at most GF_SA_POLY_SLOTS of them; for longer periods (low
 * speeds) poly[kind][j mod GF_SA_POLY_SLOTS] is a cache, built on demand from
 * the same series as the map (`slot` says which sub-interval it holds), so
 * memory stays bounded however long the period. */
typedef struct {
    int valid;
    gf_sa_system sys;          /* what the tables were built for */
    int n_sub, deg;
    double period, h;
    double binom[GF_SA_NC][GF_SA_NC];  /* binomial coefficients */
    gf_sa_map map[2][GF_SA_MAX_SUB];   /* [kind][sub-interval] */
    gf_sa_poly poly[2][GF_SA_POLY_SLOTS];
    int slot[2][GF_SA_POLY_SLOTS];     /* with n_sub > GF_SA_POLY_SLOTS: the sub-interval poly[kind][i] holds, or -1 */
} gf_sa_tables;

/* The state the integrator advances. The region is -1, 0 or +1 (x < -b,
 * |x| <= b, x > b); `surface` is nonzero (+1 at x = b, -1 at x = -b) when a
 * switching left the state exactly on that contact surface, moving into the
 * region. Both must be kept with the state for a bit-identical continuation. */
typedef struct {
    double t, x, v;
    double w[4];         /* two tangent vectors (w[0], w[1]) and (w[2], w[3]) as (dx, dv) */
    int region, surface;
    int tangents;        /* in: what is integrated beside the state: 0 nothing, 1 the two tangent vectors
                            (Gram-Schmidt, Lyapunov sums), 2 also the state-transition matrix and the extremes;
                            x and v are the same bit for bit for every value */
    /* written by gf_sa_advance for the interval it integrated (stm and extremes with tangents = 2): */
    double stm[4];       /* state-transition matrix d(x, v)(end) / d(x, v)(start): xx, xv, vx, vv */
    double x_lo, x_hi;   /* extremes of x (turning points located on the polynomials) */
} gf_sa_state;

/* Statistics and the Lyapunov sums the integrator adds to. */
typedef struct {
    double pieces;       /* integrated pieces (sub-intervals, or parts of them) */
    double events;       /* located switchings */
    double lyap[2];      /* accumulated ln stretch of the two Gram-Schmidt tangent vectors */
    double max_pieces;   /* in: most pieces one call may integrate (<= 0: no limit); beyond it the call
                            returns GF_INCOMPLETE at the grid point reached */
} gf_sa_counts;

/* Build the tables for `sys` unless they were built for the same system.
 * Returns GF_OK, or GF_ERROR (invalid system, or one that needs more than
 * GF_SA_MAX_SUB sub-intervals: a forcing period too long for its fastest
 * dynamics) with a message. */
int gf_sa_prepare(gf_sa_tables *tb, const gf_sa_system *sys, gf_msg *msg);

/* The region of (x, v) for clearance b (on a surface the velocity decides). */
int gf_sa_region(double x, double v, double b);

/* Advance `s` from s->t to t_end (> s->t) with clearance b >= 0 (b == 0: one
 * linear region, no switching). Gram-Schmidt on the tangent vectors at each
 * period boundary and at the end. |x| > x_max at a sub-interval end stops the
 * integration there with GF_DISCARD; a non-finite state gives GF_ERROR.
 * On GF_OK s->t == t_end. The tables are written only as the cache of
 * polynomials of a long period (see gf_sa_tables). */
int gf_sa_advance(gf_sa_tables *tb, gf_sa_state *s, double t_end, double b, double x_max,
                  gf_sa_counts *counts, gf_msg *msg);

#endif /* GEARFMU_SEMI_ANALYTIC_H */

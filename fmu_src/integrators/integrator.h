/*
 * integrator.h -- adaptive Dormand-Prince 8(5,3) (DOP853) integrator with
 * event location on switching functions and tangent (variational) vectors
 * kept orthonormal by Gram-Schmidt for Lyapunov exponents.
 *
 * It knows nothing of gears: the model supplies the right-hand side and its
 * Jacobian, its switching functions (positive inside the current mode) and
 * what to do when one of them crosses zero.
 *
 * State layout: y[0..n-1] is the base state, followed by n_tan tangent
 * vectors of length n. The tangent vectors evolve by w' = J(t, y) w.
 */
#ifndef GEARFMU_INTEGRATOR_H
#define GEARFMU_INTEGRATOR_H

#include <stddef.h>

#include "gf_common.h"

#define GF_ODE_MAX_N 4       /* largest base dimension */
#define GF_ODE_MAX_TAN 4     /* most tangent vectors */
#define GF_ODE_MAX_G 4       /* most switching functions */
#define GF_ODE_MAX_Y (GF_ODE_MAX_N * (1 + GF_ODE_MAX_TAN))

typedef struct {
    size_t n;      /* base dimension, 1..GF_ODE_MAX_N */
    size_t n_tan;  /* tangent vectors, 0..GF_ODE_MAX_TAN */
    size_t n_g;    /* switching functions, 0..GF_ODE_MAX_G */
    void *ctx;     /* handed to every callback */

    /* f = dy/dt of the base state in the current mode; J (n x n, row major)
     * is filled when not NULL. */
    void (*rhs)(void *ctx, double t, const double *y, double *f, double *J);
    /* g[i] > 0 while the base state is inside the current mode. g may depend on
     * t and the base state only (not on the tangent vectors). */
    void (*switching)(void *ctx, double t, const double *y, double *g);
    /* g[which] crossed zero at (t, y): the model changes its mode. */
    void (*on_switch)(void *ctx, double t, const double *y, size_t which);
    /* The state is outside the current mode at a step start (an excursion
     * shorter than the event sampling resolved): re-select the mode. */
    void (*resync)(void *ctx, double t, const double *y);

    /* The first n_gs tangent vectors are kept orthonormal (Gram-Schmidt after every step, their ln
     * stretches accumulated in lyap[0..n_gs-1]); the others evolve freely, e.g. as the columns of a
     * state-transition matrix. n_gs <= n. */
    size_t n_gs;
    /* The free tangent vectors (n_gs..n_tan-1) are kept within [2^-500, 2^500] by powers of two; their
     * true value is y * 2^(*free_exp2). May be NULL only when there are none. */
    int *free_exp2;
    /* Extremes of base component extreme_index (>= 0; -1: none) are merged into extremes[0] (min) and
     * extremes[1] (max): the step ends, and turning points located on the continuous extension. */
    long extreme_index;
    double *extremes;

    double rtol, atol;
    double h_max;  /* largest step (> 0) */
    double max_steps; /* most steps (accepted and rejected) one call may take; <= 0: no limit. Beyond it
                         the call returns GF_INCOMPLETE at the last accepted point */
    double y_max;  /* |y[i]| beyond this, for i in the bounded range: GF_DISCARD */
    size_t bound_first, bound_count; /* the bounded base components */
} gf_ode;

/* The integrator's statistics, kept by the caller between calls (e.g. in a
 * model's discrete state, so that they travel with the FMU state): an array
 * of GF_ODE_N_STATS doubles indexed by these constants. */
enum {
    GF_ODE_H,         /* next step size proposal (0: choose one) */
    GF_ODE_STEPS,     /* accepted steps (an integer kept in a double) */
    GF_ODE_REJECTED,  /* rejected steps */
    GF_ODE_EVENTS,    /* located switchings */
    GF_ODE_N_STATS
};

/* Integrate from *t to t_end (> *t) in place. stats (GF_ODE_N_STATS doubles)
 * and lyap (the accumulated ln stretch of each orthonormalised tangent vector,
 * n_gs doubles; may be NULL when n_gs == 0) are updated. Returns GF_OK with *t == t_end,
 * GF_DISCARD (bound exceeded, step size underflow) or GF_ERROR (non-finite
 * state), leaving *t and y at the last accepted point; msg explains.
 * on_switch and resync may be NULL (nothing to do). */
int gf_ode_integrate(const gf_ode *ode, double *t, double *y, double t_end,
                     double *stats, double *lyap, gf_msg *msg);

#endif /* GEARFMU_INTEGRATOR_H */

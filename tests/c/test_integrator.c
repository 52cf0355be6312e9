/*
 * test_integrator.c -- unit tests of the DOP853 integrator (fmu_src/integrators/integrator.c)
 * on problems with known solutions, without any model or FMI layer:
 *
 *   1. order of convergence: at fixed step size (loose tolerance, h = h_max)
 *      the global error of the harmonic oscillator falls as h^8;
 *   2. dense output: an event located inside large fixed steps takes its time
 *      and state from the 7th-order continuous extension; their errors fall
 *      at least as h^7 and stay close to the error of the steps themselves;
 *   3. event location on known roots at tight tolerance: free fall reaching
 *      y = 0 at t = sqrt(2), exponential growth reaching 2 at t = ln 2, and a
 *      root in the first quarter of a step (found by the sampling);
 *   4. bookkeeping: statistics, landing exactly on t_end, NULL callbacks;
 *   5. a crossing within rounding of the step start (the state 1 ulp inside
 *      its mode, moving out): it switches there instead of re-detecting it.
 *
 * Built and run by tests/test_integrator.py (with AddressSanitizer and UBSan).
 * Prints "N passed, M failed".
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "integrator.h"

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

/* ---- problems ------------------------------------------------------------- */

typedef struct {
    int kind;          /* 0: oscillator x'' = -x, 1: free fall y'' = -1, 2: y' = y */
    double level;      /* switching at y[0] = level */
    int sign;          /* g = sign * (y[0] - level), flipped at every event */
    int events;
    double t_event, y_event[2];
} problem;

static void rhs(void *ctx, double t, const double *y, double *f, double *J)
{
    const problem *p = (const problem *)ctx;
    (void)t;
    if (p->kind == 2) {
        f[0] = y[0];
        if (J) J[0] = 1.0;
        return;
    }
    f[0] = y[1];
    f[1] = (p->kind == 0) ? -y[0] : -1.0;
    if (J) { J[0] = 0.0; J[1] = 1.0; J[2] = (p->kind == 0) ? -1.0 : 0.0; J[3] = 0.0; }
}

static void switching(void *ctx, double t, const double *y, double *g)
{
    const problem *p = (const problem *)ctx;
    (void)t;
    g[0] = p->sign * (y[0] - p->level);
}

static void on_switch(void *ctx, double t, const double *y, size_t which)
{
    problem *p = (problem *)ctx;
    (void)which;
    if (p->events++ == 0) {
        p->t_event = t;
        p->y_event[0] = y[0];
        p->y_event[1] = (p->kind == 2) ? 0.0 : y[1];
    }
    p->sign = -p->sign;
}

static gf_ode make_ode(problem *p, size_t n, size_t n_g, double rtol, double atol, double h_max)
{
    gf_ode o;
    memset(&o, 0, sizeof o);
    o.n = n;
    o.n_tan = 0;
    o.n_gs = 0;
    o.free_exp2 = NULL;
    o.extreme_index = -1;
    o.extremes = NULL;
    o.n_g = n_g;
    o.ctx = p;
    o.rhs = rhs;
    o.switching = n_g ? switching : NULL;
    o.on_switch = n_g ? on_switch : NULL;
    o.resync = NULL;
    o.rtol = rtol;
    o.atol = atol;
    o.h_max = h_max;
    o.y_max = 1e6;
    o.bound_first = 0;
    o.bound_count = n;
    return o;
}

/* Integrate the oscillator from (1, 0) over [0, t_end] with fixed steps h
 * (a tolerance so loose that every step is accepted at h = h_max). */
static int fixed_step_oscillator(double h, double t_end, size_t n_g, problem *p, double *y, double *stats)
{
    char text[256];
    gf_msg msg = { text, sizeof text };
    gf_ode o = make_ode(p, 2, n_g, 1.0, 1.0, h);
    double t = 0.0;
    y[0] = 1.0;
    y[1] = 0.0;
    memset(stats, 0, GF_ODE_N_STATS * sizeof(double));
    stats[GF_ODE_H] = h;
    const int rc = gf_ode_integrate(&o, &t, y, t_end, stats, NULL, &msg);
    if (rc != GF_OK) fprintf(stderr, "integrator: %s\n", text);
    return rc == GF_OK && t == t_end;
}

/* ---- 1. order of convergence ---------------------------------------------- */

static void test_order_of_convergence(void)
{
    const double t_end = 4.0;
    double err[3];
    for (int k = 0; k < 3; ++k) {
        const double h = t_end / (8 << k);
        problem p = { 0, 0.0, 1, 0, 0.0, { 0.0, 0.0 } };
        double y[2], stats[GF_ODE_N_STATS];
        EXPECT(fixed_step_oscillator(h, t_end, 0, &p, y, stats), "fixed-step run h = %g reaches t_end", h);
        EXPECT(stats[GF_ODE_STEPS] == (double)(8 << k) && stats[GF_ODE_REJECTED] == 0.0,
               "h = %g: %g steps, %g rejected", h, stats[GF_ODE_STEPS], stats[GF_ODE_REJECTED]);
        err[k] = hypot(y[0] - cos(t_end), y[1] + sin(t_end));
    }
    for (int k = 0; k < 2; ++k) {
        const double order = log2(err[k] / err[k + 1]);
        EXPECT(order > 7.5 && order < 8.6, "observed order %.3f between h and h/2 (errors %.3g, %.3g)", order,
               err[k], err[k + 1]);
    }
    printf("order of convergence: errors %.3g %.3g %.3g, orders %.2f %.2f\n", err[0], err[1], err[2],
           log2(err[0] / err[1]), log2(err[1] / err[2]));
}

/* ---- 2. dense output --------------------------------------------------------- */

static void test_dense_output(void)
{
    /* x = cos t crosses 0.3 downwards at t* = acos(0.3), inside a step for
     * every h below (t* is no multiple of h). */
    const double level = 0.3, t_star = acos(level), t_end = 2.0;
    double e_t[3], e_y[3], e_end[3];
    for (int k = 0; k < 3; ++k) {
        const double h = 1.0 / (1 << k);
        problem p = { 0, level, 1, 0, 0.0, { 0.0, 0.0 } };
        double y[2], stats[GF_ODE_N_STATS];
        EXPECT(fixed_step_oscillator(h, t_end, 1, &p, y, stats), "dense run h = %g reaches t_end", h);
        EXPECT(p.events == 1, "h = %g: %d events (expected 1)", h, p.events);
        EXPECT(stats[GF_ODE_EVENTS] == 1.0, "h = %g: event counter %g", h, stats[GF_ODE_EVENTS]);
        e_t[k] = fabs(p.t_event - t_star);
        e_y[k] = fabs(p.y_event[1] + sin(p.t_event)); /* the velocity at the located time */
        e_end[k] = hypot(y[0] - cos(t_end), y[1] + sin(t_end));
        EXPECT(fabs(p.y_event[0] - level) < 1e-14, "h = %g: x at the event %.17g is the level", h, p.y_event[0]);
    }
    for (int k = 0; k < 2; ++k) {
        EXPECT(e_y[k] < 10.0 * e_end[k] + 1e-15, "state at the event (%.3g) as accurate as the steps (%.3g)",
               e_y[k], e_end[k]);
    }
    /* Where t* falls inside its step changes with h, so the order is judged over two halvings. */
    EXPECT(e_t[0] / e_t[2] > 8192.0, "event time error falls at least as h^6.5: %.3g -> %.3g", e_t[0], e_t[2]);
    EXPECT(e_t[2] < 1e-9, "event time error at h = 0.25: %.3g", e_t[2]);
    printf("dense output: event-time errors %.3g %.3g %.3g\n", e_t[0], e_t[1], e_t[2]);
}

/* ---- 3. event location on known roots --------------------------------------- */

static void test_known_roots(void)
{
    char text[256];
    gf_msg msg = { text, sizeof text };
    {   /* free fall from y = 1 at rest: y = 0 at t = sqrt(2) */
        problem p = { 1, 0.0, 1, 0, 0.0, { 0.0, 0.0 } };
        gf_ode o = make_ode(&p, 2, 1, 1e-12, 1e-12, 10.0);
        double t = 0.0, y[2] = { 1.0, 0.0 }, stats[GF_ODE_N_STATS] = { 0 };
        const int rc = gf_ode_integrate(&o, &t, y, 3.0, stats, NULL, &msg);
        EXPECT(rc == GF_OK && t == 3.0, "free fall reaches t_end exactly (t = %.17g)", t);
        EXPECT(p.events == 1 && fabs(p.t_event - sqrt(2.0)) < 1e-12, "free fall: root %.17g vs sqrt(2)",
               p.t_event);
        EXPECT(fabs(p.y_event[1] + sqrt(2.0)) < 1e-12, "free fall: speed at the root %.17g", p.y_event[1]);
        EXPECT(fabs(y[0] - (1.0 - 4.5)) < 1e-11, "free fall: y(3) = %.17g", y[0]);
    }
    {   /* y' = y from 1: y = 2 at t = ln 2 (g = 2 - y: sign -1, level 2) */
        problem p = { 2, 2.0, -1, 0, 0.0, { 0.0, 0.0 } };
        gf_ode o = make_ode(&p, 1, 1, 1e-13, 1e-13, 10.0);
        double t = 0.0, y[1] = { 1.0 }, stats[GF_ODE_N_STATS] = { 0 };
        const int rc = gf_ode_integrate(&o, &t, y, 1.0, stats, NULL, &msg);
        EXPECT(rc == GF_OK && p.events == 1, "exponential: one event (rc %d, %d events)", rc, p.events);
        EXPECT(fabs(p.t_event - log(2.0)) < 1e-12, "exponential: root %.17g vs ln 2", p.t_event);
        EXPECT(fabs(y[0] - exp(1.0)) < 1e-11, "exponential: y(1) = %.17g vs e", y[0]);
    }
    {   /* a root in the first sampling interval of a long step: cos t = 0.999 at t = 0.0447, where
         * x is flat (slope 0.045), so the time is only as good as x / slope */
        problem p = { 0, 0.999, 1, 0, 0.0, { 0.0, 0.0 } };
        double y[2], stats[GF_ODE_N_STATS];
        EXPECT(fixed_step_oscillator(0.5, 0.5, 1, &p, y, stats), "early root run");
        EXPECT(p.events == 1 && fabs(p.t_event - acos(0.999)) < 1e-8, "early root: %.17g vs %.17g", p.t_event,
               acos(0.999));
    }
}

/* ---- 4. bookkeeping ------------------------------------------------------------ */

static void test_bookkeeping(void)
{
    char text[256];
    gf_msg msg = { text, sizeof text };
    problem p = { 0, 0.0, 1, 0, 0.0, { 0.0, 0.0 } };
    gf_ode o = make_ode(&p, 2, 0, 1e-10, 1e-12, 0.5);
    double t = 0.0, y[2] = { 1.0, 0.0 }, stats[GF_ODE_N_STATS] = { 0 };
    for (int k = 1; k <= 10; ++k) {
        const double t_end = 0.1 * k * M_PI;
        const int rc = gf_ode_integrate(&o, &t, y, t_end, stats, NULL, &msg);
        EXPECT(rc == GF_OK && t == t_end, "call %d lands exactly on t_end", k);
    }
    EXPECT(fabs(y[0] + 1.0) < 1e-9 && fabs(y[1]) < 1e-9, "x(pi) = %.17g, v(pi) = %.17g", y[0], y[1]);
    EXPECT(stats[GF_ODE_STEPS] > 0.0 && stats[GF_ODE_H] > 0.0, "statistics kept between calls");
    const double steps = stats[GF_ODE_STEPS];
    EXPECT(gf_ode_integrate(&o, &t, y, t, stats, NULL, &msg) == GF_OK && stats[GF_ODE_STEPS] == steps,
           "t_end == t: nothing to do");
    o.n = 0;
    EXPECT(gf_ode_integrate(&o, &t, y, t + 1.0, stats, NULL, &msg) == GF_ERROR, "invalid configuration refused");
    o.n = 2;
    o.n_tan = 1;
    o.n_gs = 1;
    EXPECT(gf_ode_integrate(&o, &t, y, t + 1.0, stats, NULL, &msg) == GF_ERROR, "orthonormalised vectors need lyap");
    o.n_gs = 0;
    o.n_tan = 0;
    o.extreme_index = 0;
    EXPECT(gf_ode_integrate(&o, &t, y, t + 1.0, stats, NULL, &msg) == GF_ERROR, "extremes need an array");
}

/* ---- 5. a crossing at the step start ------------------------------------------- */

/* Re-select the mode from the state, as the gear models do: the side it is on. */
static void resync_side(void *ctx, double t, const double *y)
{
    problem *p = (problem *)ctx;
    (void)t;
    p->sign = (y[0] - p->level >= 0.0) ? 1 : -1;
}

static void test_crossing_at_step_start(void)
{
    char text[256];
    gf_msg msg = { text, sizeof text };
    problem p = { 0, 1.0, 1, 0, 0.0, { 0.0, 0.0 } };
    gf_ode o = make_ode(&p, 2, 1, 1e-10, 1e-12, 0.5);
    o.resync = resync_side;
    /* x'' = -x through x = 1 at speed -1: from one ulp above the level, the crossing is 2e-16 away */
    const double x0 = nextafter(1.0, 2.0);
    double t = 0.0, y[2] = { x0, -1.0 }, stats[GF_ODE_N_STATS] = { 0 };
    const int rc = gf_ode_integrate(&o, &t, y, 1.0, stats, NULL, &msg);
    EXPECT(rc == GF_OK && t == 1.0, "integrates on (rc %d: %s)", rc, rc == GF_OK ? "" : text);
    EXPECT(p.events == 1 && p.sign == -1, "one switching, at the start (events %d)", p.events);
    const double x = x0 * cos(1.0) - sin(1.0), v = -x0 * sin(1.0) - cos(1.0);
    EXPECT(fabs(y[0] - x) < 1e-9 && fabs(y[1] - v) < 1e-9, "x(1) = %.17g (exact %.17g)", y[0], x);
}

int main(void)
{
    test_order_of_convergence();
    test_dense_output();
    test_known_roots();
    test_bookkeeping();
    test_crossing_at_step_start();
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}

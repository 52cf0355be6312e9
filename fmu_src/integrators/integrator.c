/*
 * integrator.c -- DOP853 (Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed.)
 * with error control, switching-function event location and Gram-Schmidt
 * renormalised tangent vectors. See integrator.h.
 *
 * Event location. After every accepted step each switching function is
 * sampled on the cheap cubic Hermite interpolant of the base state. Only when
 * that suggests a crossing (a function going from > 0 to <= 0) is the
 * 7th-order DOP853 continuous extension built (three more stages); the first
 * root on it is located by the Illinois method to ~1e-15 in the step fraction,
 * the step is cut there, the state at the event is taken from the continuous
 * extension (accurate to the local error of the step) and the model changes
 * its mode. So no step ever straddles a kink of the right-hand side.
 */
#include "integrator.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Dormand-Prince 8(5,3) coefficients. */
static const double C[12] = {
    0.0, 0.05260015195876773, 0.0789002279381516,
    0.1183503419072274, 0.2816496580927726, 0.3333333333333333,
    0.25, 0.3076923076923077, 0.6512820512820513,
    0.6, 0.8571428571428571, 1.0};

static const double A[12][11] = {
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402, 0.008273789163814023, 0.0, 0.0, 0.0, 0.0},
    {0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894, -43.48988418106996, 0.0, 0.0, 0.0},
    {0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627, 0.0, 0.0},
    {-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196, 0.0},
    {2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636}};

static const double B[12] = {
    0.054293734116568765, 0.0, 0.0,
    0.0, 0.0, 4.450312892752409,
    1.8915178993145003, -5.801203960010585, 0.3111643669578199,
    -0.1521609496625161, 0.20136540080403034, 0.04471061572777259};

static const double E3[12] = {
    -0.18980075407240762, 0.0, 0.0,
    0.0, 0.0, 4.450312892752409,
    1.8915178993145003, -5.801203960010585, -0.4226823213237919,
    -0.1521609496625161, 0.20136540080403034, 0.02265179219836082};

static const double E5[12] = {
    0.01312004499419488, 0.0, 0.0,
    0.0, 0.0, -1.2251564463762044,
    -0.4957589496572502, 1.6643771824549864, -0.35032884874997366,
    0.3341791187130175, 0.08192320648511571, -0.022355307863886294};

/* Dense-output extension (Hairer's contd8): three extra stages and the
 * coefficients of the 7th-order continuous extension. */
static const double C_EXTRA[3] = {0.1, 0.2, 0.7777777777777778};
static const double A_EXTRA[3][15] = {
    {0.056167502283047954, 0.0, 0.0, 0.0, 0.0, 0.0, 0.25350021021662483, -0.2462390374708025, -0.12419142326381637, 0.15329179827876568, 0.00820105229563469, 0.007567897660545699, -0.008298, 0.0, 0.0},
    {0.03183464816350214, 0.0, 0.0, 0.0, 0.0, 0.028300909672366776, 0.053541988307438566, -0.05492374857139099, 0.0, 0.0, -0.00010834732869724932, 0.0003825710908356584, -0.00034046500868740456, 0.1413124436746325, 0.0},
    {-0.42889630158379194, 0.0, 0.0, 0.0, 0.0, -4.697621415361164, 7.683421196062599, 4.06898981839711, 0.3567271874552811, 0.0, 0.0, 0.0, -0.0013990241651590145, 2.9475147891527724, -9.15095847217987}};
static const double D_DENSE[4][16] = {
    {-8.428938276109013, 0.0, 0.0, 0.0, 0.0, 0.5667149535193777, -3.0689499459498917, 2.38466765651207, 2.117034582445028, -0.871391583777973, 2.2404374302607883, 0.6315787787694688, -0.08899033645133331, 18.148505520854727, -9.194632392478356, -4.436036387594894},
    {10.427508642579134, 0.0, 0.0, 0.0, 0.0, 242.28349177525817, 165.20045171727028, -374.5467547226902, -22.113666853125306, 7.733432668472264, -30.674084731089398, -9.332130526430229, 15.697238121770845, -31.139403219565178, -9.35292435884448, 35.81684148639408},
    {19.985053242002433, 0.0, 0.0, 0.0, 0.0, -387.0373087493518, -189.17813819516758, 527.8081592054236, -11.57390253995963, 6.8812326946963, -1.0006050966910838, 0.7777137798053443, -2.778205752353508, -60.19669523126412, 84.32040550667716, 11.99229113618279},
    {-25.69393346270375, 0.0, 0.0, 0.0, 0.0, -154.18974869023643, -231.5293791760455, 357.6391179106141, 93.40532418362432, -37.45832313645163, 104.0996495089623, 29.8402934266605, -43.53345659001114, 96.32455395918828, -39.17726167561544, -149.72683625798564}};

#define N_STAGES 12
#define N_SAMPLES 4          /* event sampling intervals per step */
#define SAFETY 0.9
#define MIN_FACTOR 0.2
#define MAX_FACTOR 10.0

typedef struct {
    const gf_ode *o;
    size_t n;   /* base dimension */
    size_t N;   /* full dimension incl. tangent vectors */
} ode_ctx;

/* Full right-hand side: base state and tangent vectors. */
static void eval(const ode_ctx *c, double t, const double *y, double *f)
{
    const gf_ode *o = c->o;
    const size_t n = c->n;
    double J[GF_ODE_MAX_N * GF_ODE_MAX_N];
    o->rhs(o->ctx, t, y, f, o->n_tan ? J : NULL);
    for (size_t j = 0; j < o->n_tan; ++j) {
        const double *w = y + n + j * n;
        double *fw = f + n + j * n;
        for (size_t i = 0; i < n; ++i) {
            double s = 0.0;
            for (size_t l = 0; l < n; ++l) s += J[i * n + l] * w[l];
            fw[i] = s;
        }
    }
}

/* The nonzero coefficients of each stage row of A (stages 1..11) and of the
 * weights, so that the stage sums skip the zeros of the tableau. */
static const unsigned char A_NZ[12][10] = {
    {0}, {1, 0}, {2, 0, 1}, {2, 0, 2}, {3, 0, 2, 3}, {3, 0, 3, 4}, {4, 0, 3, 4, 5}, {5, 0, 3, 4, 5, 6},
    {6, 0, 3, 4, 5, 6, 7}, {7, 0, 3, 4, 5, 6, 7, 8}, {8, 0, 3, 4, 5, 6, 7, 8, 9},
    {9, 0, 3, 4, 5, 6, 7, 8, 9, 10}};
static const unsigned char W_NZ[8] = {0, 5, 6, 7, 8, 9, 10, 11}; /* B, E3, E5: all but 1..4 */
#define W_COUNT 8

/* err^(-1/8) without pow (the step-size factor of an 8th-order method). */
static double inv_eighth_root(double err) { return 1.0 / sqrt(sqrt(sqrt(err))); }

/* One DOP853 step of size h from (t, y) with K[0] = f(t, y) given.
 * K has N_STAGES + 4 rows. Writes ynew, K[1..12] (K[12] = f(t + h, ynew)) and returns the scaled
 * error norm (< 1: acceptable). N is the full dimension: dop853_step calls
 * this with constant N for the usual sizes, so that the compiler specialises
 * (unrolls and vectorises) the stage sums for each. */
static inline double dop853_step_n(const ode_ctx *c, double t, const double *y, double h,
                                   double (*K)[GF_ODE_MAX_Y], double *ynew, const size_t N)
{
    double ytmp[GF_ODE_MAX_Y];
    double acc[GF_ODE_MAX_Y], a5[GF_ODE_MAX_Y], a3[GF_ODE_MAX_Y];
    /* Stage sums over the nonzero coefficients, the component loop innermost (it vectorizes); each
     * component still sums its terms in stage order. */
    for (size_t s = 1; s < N_STAGES; ++s) {
        const unsigned char *nz = A_NZ[s];
        for (size_t i = 0; i < N; ++i) acc[i] = 0.0;
        for (size_t q = 1; q <= nz[0]; ++q) {
            const double a = A[s][nz[q]], *k = K[nz[q]];
            for (size_t i = 0; i < N; ++i) acc[i] += a * k[i];
        }
        for (size_t i = 0; i < N; ++i) ytmp[i] = y[i] + h * acc[i];
        eval(c, t + C[s] * h, ytmp, K[s]);
    }
    for (size_t i = 0; i < N; ++i) acc[i] = a5[i] = a3[i] = 0.0;
    for (size_t q = 0; q < W_COUNT; ++q) {
        const size_t j = W_NZ[q];
        const double b = B[j], e5j = E5[j], e3j = E3[j], *k = K[j];
        for (size_t i = 0; i < N; ++i) {
            acc[i] += b * k[i];
            a5[i] += e5j * k[i];
            a3[i] += e3j * k[i];
        }
    }
    for (size_t i = 0; i < N; ++i) ynew[i] = y[i] + h * acc[i];
    eval(c, t + h, ynew, K[N_STAGES]);

    double e5 = 0.0, e3 = 0.0;
    for (size_t i = 0; i < N; ++i) {
        const double sc = c->o->atol + c->o->rtol * fmax(fabs(y[i]), fabs(ynew[i]));
        const double r5 = a5[i] / sc, r3 = a3[i] / sc;
        e5 += r5 * r5;
        e3 += r3 * r3;
    }
    if (e5 == 0.0 && e3 == 0.0) return 0.0;
    return fabs(h) * e5 / sqrt((e5 + 0.01 * e3) * (double)N);
}

static double dop853_step(const ode_ctx *c, double t, const double *y, double h,
                          double (*K)[GF_ODE_MAX_Y], double *ynew)
{
    switch (c->N) {
    case 2: return dop853_step_n(c, t, y, h, K, ynew, 2);   /* SpurGearMesh, tangents = 0 */
    case 4: return dop853_step_n(c, t, y, h, K, ynew, 4);   /* SpurGearPair */
    case 6: return dop853_step_n(c, t, y, h, K, ynew, 6);   /* SpurGearMesh, tangents = 1 */
    case 10: return dop853_step_n(c, t, y, h, K, ynew, 10); /* SpurGearMesh: 2 Lyapunov vectors + the STM (tangents = 2) */
    default: return dop853_step_n(c, t, y, h, K, ynew, c->N);
    }
}

static double rms_scaled(const ode_ctx *c, const double *a, const double *y)
{
    double s = 0.0;
    for (size_t i = 0; i < c->N; ++i) {
        const double v = a[i] / (c->o->atol + c->o->rtol * fabs(y[i]));
        s += v * v;
    }
    return sqrt(s / (double)c->N);
}

/* Initial step size (Hairer's algorithm, as in scipy's select_initial_step). */
static double initial_step(const ode_ctx *c, double t, const double *y, const double *f0)
{
    double y1[GF_ODE_MAX_Y], f1[GF_ODE_MAX_Y], df[GF_ODE_MAX_Y];
    const double d0 = rms_scaled(c, y, y), d1 = rms_scaled(c, f0, y);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = fmin(h0, c->o->h_max);
    for (size_t i = 0; i < c->N; ++i) y1[i] = y[i] + h0 * f0[i];
    eval(c, t + h0, y1, f1);
    for (size_t i = 0; i < c->N; ++i) df[i] = f1[i] - f0[i];
    const double d2 = rms_scaled(c, df, y) / h0;
    double h1;
    if (d1 <= 1e-15 && d2 <= 1e-15)
        h1 = fmax(1e-6, h0 * 1e-3);
    else
        h1 = pow(0.01 / fmax(d1, d2), 1.0 / 8.0);
    /* The heuristic can propose a step below what the step-size control may use (a state near zero
     * with a huge derivative: tau_1 = 1e6 on a gear at rest); start above that floor and let the control
     * reject down if it must (it grows a step by at most MAX_FACTOR, so too small costs steps, not success). */
    const double floor_h = 1024.0 * 16.0 * DBL_EPSILON * fmax(fabs(t), 1.0);
    return fmin(fmax(fmin(100.0 * h0, h1), floor_h), c->o->h_max);
}

/* Cubic Hermite interpolation of base component i at theta in [0, 1]. */
static double hermite(double th, double h, double y0, double f0, double y1, double f1)
{
    const double t2 = th * th, t3 = t2 * th;
    return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + th) * h * f0
         + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * h * f1;
}

/* The interpolants of one accepted step: cubic Hermite (cheap, for detection)
 * and, once built, the 7th-order continuous extension F[0..6]. */
typedef struct {
    double t, h;
    const double *y0, *f0, *y1, *f1;
    int dense;
    double F[7][GF_ODE_MAX_Y];
} step_interp;

/* Build the continuous extension from the stages K[0..12] (3 more stages). */
static void dense_build(const ode_ctx *c, step_interp *s, double (*K)[GF_ODE_MAX_Y])
{
    const size_t N = c->N;
    const double h = s->h;
    double ytmp[GF_ODE_MAX_Y];
    for (size_t e = 0; e < 3; ++e) {
        const size_t st = N_STAGES + 1 + e; /* 13, 14, 15 */
        for (size_t i = 0; i < N; ++i) {
            double acc = 0.0;
            for (size_t j = 0; j < st; ++j) acc += A_EXTRA[e][j] * K[j][i];
            ytmp[i] = s->y0[i] + h * acc;
        }
        eval(c, s->t + C_EXTRA[e] * h, ytmp, K[st]);
    }
    for (size_t i = 0; i < N; ++i) {
        const double dy = s->y1[i] - s->y0[i];
        s->F[0][i] = dy;
        s->F[1][i] = h * K[0][i] - dy;
        s->F[2][i] = 2.0 * dy - h * (K[N_STAGES][i] + K[0][i]);
        for (size_t r = 0; r < 4; ++r) {
            double acc = 0.0;
            for (size_t j = 0; j < N_STAGES + 4; ++j) acc += D_DENSE[r][j] * K[j][i];
            s->F[3 + r][i] = h * acc;
        }
    }
    s->dense = 1;
}

/* State components [0, m) at theta on the best interpolant available. */
static void interp(const step_interp *s, double th, size_t m, double *out)
{
    if (s->dense) {
        const double u = 1.0 - th;
        for (size_t i = 0; i < m; ++i) {
            const double (*F)[GF_ODE_MAX_Y] = s->F;
            out[i] = s->y0[i] + th * (F[0][i] + u * (F[1][i] + th * (F[2][i] + u * (F[3][i]
                     + th * (F[4][i] + u * (F[5][i] + th * F[6][i]))))));
        }
    } else {
        for (size_t i = 0; i < m; ++i) out[i] = hermite(th, s->h, s->y0[i], s->f0[i], s->y1[i], s->f1[i]);
    }
}

/* Switching functions at theta on the interpolant. */
static void g_interp(const ode_ctx *c, const step_interp *s, double th, double *g)
{
    double yb[GF_ODE_MAX_N];
    interp(s, th, c->n, yb);
    c->o->switching(c->o->ctx, s->t + th * s->h, yb, g);
}

/* Root of g_k on the interpolant in [a, b] with g(a) > 0 >= g(b) (Illinois). */
static double root_interp(const ode_ctx *c, const step_interp *s, size_t k,
                          double a, double ga, double b, double gb)
{
    double g[GF_ODE_MAX_G];
    int side = 0;
    for (int it = 0; it < 100 && b - a > 1e-15; ++it) {
        double m = (a * gb - b * ga) / (gb - ga);
        if (!(m > a && m < b)) m = 0.5 * (a + b);
        g_interp(c, s, m, g);
        const double gm = g[k];
        if (gm > 0.0) {
            a = m; ga = gm;
            if (side == +1) gb *= 0.5;
            side = +1;
        } else {
            b = m; gb = gm;
            if (side == -1) ga *= 0.5;
            side = -1;
        }
    }
    return b; /* the side where g <= 0 */
}

/* First crossing (> 0 to <= 0) of any switching function on the interpolant;
 * returns theta in (0, 1] or 2 when there is none. */
static double first_crossing(const ode_ctx *c, const step_interp *s, const double *g0, const double *g1,
                             size_t *which)
{
    const gf_ode *o = c->o;
    double gprev[GF_ODE_MAX_G], g[GF_ODE_MAX_G];
    double theta = 2.0;
    memcpy(gprev, g0, o->n_g * sizeof(double));
    for (int k = 1; k <= N_SAMPLES && theta > 1.0; ++k) {
        const double th = (double)k / N_SAMPLES;
        if (k == N_SAMPLES) memcpy(g, g1, o->n_g * sizeof(double));
        else g_interp(c, s, th, g);
        for (size_t i = 0; i < o->n_g; ++i) {
            if (gprev[i] > 0.0 && g[i] <= 0.0) {
                const double r = root_interp(c, s, i, th - 1.0 / N_SAMPLES, gprev[i], th, g[i]);
                if (r < theta) {
                    theta = r;
                    *which = i;
                }
            }
        }
        memcpy(gprev, g, o->n_g * sizeof(double));
    }
    return theta;
}

/* Modified Gram-Schmidt on the tangent vectors; the same linear map is
 * applied to their derivatives in f so that f stays f(t, y) (FSAL). */
static void orthonormalize(const ode_ctx *c, double *y, double *f, double *lyap)
{
    const size_t n = c->n;
    for (size_t j = 0; j < c->o->n_gs; ++j) {
        double *wj = y + n + j * n, *kj = f + n + j * n;
        for (size_t i = 0; i < j; ++i) {
            const double *wi = y + n + i * n, *ki = f + n + i * n;
            double p = 0.0;
            for (size_t l = 0; l < n; ++l) p += wj[l] * wi[l];
            for (size_t l = 0; l < n; ++l) {
                wj[l] -= p * wi[l];
                kj[l] -= p * ki[l];
            }
        }
        double nn = 0.0;
        for (size_t l = 0; l < n; ++l) nn += wj[l] * wj[l];
        nn = sqrt(nn);
        if (nn > 0.0 && isfinite(nn)) {
            lyap[j] += log(nn);
            for (size_t l = 0; l < n; ++l) {
                wj[l] /= nn;
                kj[l] /= nn;
            }
        }
    }
}

static int check_state(const ode_ctx *c, double t, const double *y, gf_msg *msg)
{
    for (size_t i = 0; i < c->N; ++i) {
        if (!isfinite(y[i]))
            return gf_msg_set(msg, GF_ERROR,
                              "integrator: state component %zu is not finite (%g) at t = %.17g",
                              i, y[i], t);
    }
    for (size_t i = c->o->bound_first; i < c->o->bound_first + c->o->bound_count && i < c->n; ++i) {
        if (fabs(y[i]) > c->o->y_max)
            return gf_msg_set(msg, GF_DISCARD,
                              "integrator: |state component %zu| = %g exceeds the bound %g at t = %.17g "
                              "(unbounded motion)", i, fabs(y[i]), c->o->y_max, t);
    }
    return GF_OK;
}

/* The working state of one gf_ode_integrate call. */
typedef struct {
    ode_ctx c;
    double *t, *y, t_end;
    double *stats, *lyap;
    double K[N_STAGES + 4][GF_ODE_MAX_Y];
    double ynew[GF_ODE_MAX_Y], f0[GF_ODE_MAX_Y];
    double g0[GF_ODE_MAX_G], g1[GF_ODE_MAX_G];
    int g0_known;     /* g0 already holds the switching functions at (t, y) */
    int null_events;  /* consecutive events without progress */
    double h;         /* the step size to try next */
} run_state;

/* The state must lie inside the current mode at a step start: re-select the
 * mode when a switching function is clearly negative. */
static void ensure_mode(run_state *r)
{
    const gf_ode *o = r->c.o;
    const double gtol_resync = 1e-8;
    if (!o->n_g) return;
    if (!r->g0_known) o->switching(o->ctx, *r->t, r->y, r->g0);
    r->g0_known = 0;
    for (size_t k = 0; k < o->n_g; ++k) {
        if (r->g0[k] < -gtol_resync) {
            if (o->resync) o->resync(o->ctx, *r->t, r->y);
            eval(&r->c, *r->t, r->y, r->f0);
            o->switching(o->ctx, *r->t, r->y, r->g0);
            return;
        }
    }
}

/* Step-size control: try steps from *t of size *h until one is accepted.
 * Writes the accepted size into *h and its error norm into *err. */
static int accept_step(run_state *r, double min_step, int *last, int *rejected, double *h, double *err, gf_msg *msg)
{
    for (;;) {
        if (*h < min_step && !*last)
            return gf_msg_set(msg, GF_DISCARD, "integrator: step size %g too small at t = %.17g", *h, *r->t);
        memcpy(r->K[0], r->f0, r->c.N * sizeof(double));
        *err = dop853_step(&r->c, *r->t, r->y, *h, r->K, r->ynew);
        if (*err < 1.0) return GF_OK;
        if (!isfinite(*err)) *err = 1e10;
        *h *= fmax(MIN_FACTOR, SAFETY * inv_eighth_root(*err));
        *last = 0;
        *rejected = 1;
        r->stats[GF_ODE_REJECTED] += 1.0;
    }
}

/* The first crossing of a switching function within the accepted step of
 * size h, as a step fraction in (0, 1], or 2 when there is none. The cheap
 * Hermite interpolant detects; the continuous extension then locates. */
static double locate_event(run_state *r, double h, step_interp *si, size_t *which)
{
    const gf_ode *o = r->c.o;
    si->t = *r->t; si->h = h; si->y0 = r->y; si->f0 = r->f0; si->y1 = r->ynew; si->f1 = r->K[N_STAGES];
    si->dense = 0;
    o->switching(o->ctx, *r->t + h, r->ynew, r->g1);
    double theta = first_crossing(&r->c, si, r->g0, r->g1, which);
    if (theta <= 1.0) {
        dense_build(&r->c, si, r->K);
        theta = first_crossing(&r->c, si, r->g0, r->g1, which);
    }
    return theta;
}

/* Cut the step at the event (theta * h), take the state from the continuous
 * extension and let the model change its mode. */
static int commit_event(run_state *r, const step_interp *si, double theta, size_t which, double min_step,
                        double h_next, gf_msg *msg)
{
    const gf_ode *o = r->c.o;
    const double he = theta * si->h;
    if (he >= min_step) {
        double yev[GF_ODE_MAX_Y];
        interp(si, theta, r->c.N, yev);
        *r->t += he;
        memcpy(r->y, yev, r->c.N * sizeof(double));
        orthonormalize(&r->c, r->y, r->K[1], r->lyap); /* K[1]: scratch */
        if (o->on_switch) o->on_switch(o->ctx, *r->t, r->y, which);
        r->null_events = 0;
    } else if (++r->null_events > 8) {
        return gf_msg_set(msg, GF_ERROR, "integrator: repeated switching without progress at t = %.17g", *r->t);
    } else if (r->null_events <= 2 && o->on_switch) {
        /* The crossing lies within rounding of the step start (the state is on the surface, moving
         * out): switch here. Re-selecting the mode from the state would keep the side it is on by
         * 1e-18 and find the same crossing again. */
        o->on_switch(o->ctx, *r->t, r->y, which);
    } else if (o->resync) {
        o->resync(o->ctx, *r->t, r->y); /* a tangency: let the state decide */
    }
    r->stats[GF_ODE_STEPS] += 1.0;
    r->stats[GF_ODE_EVENTS] += 1.0;
    eval(&r->c, *r->t, r->y, r->f0);
    r->h = h_next;
    r->stats[GF_ODE_H] = h_next;
    return check_state(&r->c, *r->t, r->y, msg);
}

/* Keep the free tangent vectors (and their derivatives, FSAL) within [2^-500, 2^500] (see gf_ode.free_exp2). */
static void rescale_free(const ode_ctx *c, double *y, double *f)
{
    const gf_ode *o = c->o;
    if (o->n_gs >= o->n_tan) return;
    const size_t first = c->n * (1 + o->n_gs), last = c->n * (1 + o->n_tan);
    double big = 0.0;
    for (size_t i = first; i < last; ++i) big = fmax(big, fabs(y[i]));
    const int shift = (big > 0x1p500) ? -500 : (big > 0.0 && big < 0x1p-500) ? 500 : 0;
    if (!shift) return;
    for (size_t i = first; i < last; ++i) {
        y[i] = ldexp(y[i], shift);
        f[i] = ldexp(f[i], shift);
    }
    *o->free_exp2 -= shift;
}

/* Take the accepted step whole. */
static int commit_step(run_state *r, double h, int last, double h_keep, double h_next, gf_msg *msg)
{
    const gf_ode *o = r->c.o;
    *r->t = last ? r->t_end : *r->t + h;
    memcpy(r->y, r->ynew, r->c.N * sizeof(double));
    memcpy(r->f0, r->K[N_STAGES], r->c.N * sizeof(double));
    orthonormalize(&r->c, r->y, r->f0, r->lyap); /* tangent vectors only: the switching values stay valid */
    rescale_free(&r->c, r->y, r->f0);
    if (o->n_g) {
        memcpy(r->g0, r->g1, o->n_g * sizeof(double)); /* the next step starts where this one ended */
        r->g0_known = 1;
    }
    r->stats[GF_ODE_STEPS] += 1.0;
    r->stats[GF_ODE_H] = h_keep;
    r->h = h_next;
    return check_state(&r->c, *r->t, r->y, msg);
}

/* Merge the extremes of the tracked component over the accepted step up to theta (its end, or an event)
 * into o->extremes: the value there and, when the component's derivative changes sign over the whole step,
 * the turning point, by golden section on the continuous extension (to ~1e-9 in theta, so the extreme
 * value is exact to rounding). */
static void track_extremes(run_state *r, double h, step_interp *si, double theta)
{
    const gf_ode *o = r->c.o;
    if (o->extreme_index < 0) return;
    const size_t i = (size_t)o->extreme_index;
    double *ex = o->extremes, yb[GF_ODE_MAX_Y];
    if (si->h != h) { /* no event search ran: set up the interpolant of this step */
        si->t = *r->t; si->h = h; si->y0 = r->y; si->f0 = r->f0; si->y1 = r->ynew; si->f1 = r->K[N_STAGES];
        si->dense = 0;
    }
    const double d0 = r->f0[i], d1 = r->K[N_STAGES][i];
    if ((d0 > 0.0 && d1 < 0.0) || (d0 < 0.0 && d1 > 0.0)) {
        if (!si->dense) dense_build(&r->c, si, r->K);
        const double sgn = d0 > 0.0 ? -1.0 : 1.0; /* minimise sgn * y_i: a maximum when it was rising */
        const double g = 0.6180339887498949;
        double a = 0.0, b = 1.0, x1 = b - g * (b - a), x2 = a + g * (b - a), f1, f2;
        interp(si, x1, r->c.n, yb); f1 = sgn * yb[i];
        interp(si, x2, r->c.n, yb); f2 = sgn * yb[i];
        for (int it = 0; it < 45; ++it) {
            if (f1 < f2) { b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); interp(si, x1, r->c.n, yb); f1 = sgn * yb[i]; }
            else { a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); interp(si, x2, r->c.n, yb); f2 = sgn * yb[i]; }
        }
        const double tm = 0.5 * (a + b);
        if (tm <= theta) {
            interp(si, tm, r->c.n, yb);
            ex[0] = fmin(ex[0], yb[i]);
            ex[1] = fmax(ex[1], yb[i]);
        }
    }
    if (theta < 1.0) interp(si, theta, r->c.n, yb);
    const double ye = (theta < 1.0) ? yb[i] : r->ynew[i];
    ex[0] = fmin(ex[0], ye);
    ex[1] = fmax(ex[1], ye);
}

/* One accepted step from *t (cut at an event if one lies inside it). Sets
 * *done when t_end is reached. */
static int advance(run_state *r, int *done, gf_msg *msg)
{
    const gf_ode *o = r->c.o;
    ensure_mode(r);
    const double min_step = 16.0 * DBL_EPSILON * fmax(fabs(*r->t), 1.0);
    double h = fmin(r->h, o->h_max);
    const double h_prop = h; /* the proposal before clipping to t_end */
    int last = 0, rejected = 0;
    if (*r->t + h >= r->t_end - min_step) {
        h = r->t_end - *r->t;
        last = 1;
    }
    double err = 0.0;
    const int rc = accept_step(r, min_step, &last, &rejected, &h, &err, msg);
    if (rc != GF_OK) return rc;
    double factor = (err == 0.0) ? MAX_FACTOR : fmin(MAX_FACTOR, SAFETY * inv_eighth_root(err));
    if (rejected) factor = fmin(1.0, factor);
    const double h_next = h * factor;
    step_interp si;
    si.dense = 0;
    si.h = 0.0;
    if (o->n_g) {
        size_t which = 0;
        const double theta = locate_event(r, h, &si, &which);
        if (theta <= 1.0) {
            track_extremes(r, h, &si, theta);
            return commit_event(r, &si, theta, which, min_step, h_next, msg);
        }
    }
    track_extremes(r, h, &si, 1.0);
    *done = last;
    /* A step shortened only to land on t_end keeps the earlier proposal. */
    return commit_step(r, h, last, (last && !rejected) ? h_prop : h_next, h_next, msg);
}

static int valid_sizes(const gf_ode *o)
{
    return o->n >= 1 && o->n <= GF_ODE_MAX_N && o->n_tan <= GF_ODE_MAX_TAN && o->n_gs <= o->n_tan
           && o->n_gs <= o->n && o->n_g <= GF_ODE_MAX_G;
}

static int valid_config(const gf_ode *o, const double *stats, const double *lyap)
{
    const int tolerances = o->rtol > 0.0 && o->atol >= 0.0 && o->h_max > 0.0;
    const int extremes = (o->extreme_index < 0 || ((size_t)o->extreme_index < o->n && o->extremes))
                         && (o->n_gs >= o->n_tan || o->free_exp2);
    const int arrays = o->rhs && stats && (o->n_g == 0 || o->switching) && (o->n_gs == 0 || lyap);
    return valid_sizes(o) && tolerances && extremes && arrays;
}

int gf_ode_integrate(const gf_ode *o, double *t, double *y, double t_end, double *stats, double *lyap,
                     gf_msg *msg)
{
    if (!valid_config(o, stats, lyap)) return gf_msg_set(msg, GF_ERROR, "integrator: invalid configuration");
    if (!(t_end > *t)) return GF_OK;

    run_state r;
    r.c.o = o;
    r.c.n = o->n;
    r.c.N = o->n * (1 + o->n_tan);
    r.t = t;
    r.y = y;
    r.t_end = t_end;
    r.stats = stats;
    r.lyap = lyap;
    r.g0_known = 0;
    r.null_events = 0;
    eval(&r.c, *t, y, r.f0);
    r.h = stats[GF_ODE_H];
    if (!(r.h > 0.0)) r.h = initial_step(&r.c, *t, y, r.f0);

    const double work0 = stats[GF_ODE_STEPS] + stats[GF_ODE_REJECTED];
    int done = 0;
    while (*t < t_end && !done) {
        if (o->max_steps > 0.0 && stats[GF_ODE_STEPS] + stats[GF_ODE_REJECTED] - work0 >= o->max_steps)
            return gf_msg_set(msg, GF_INCOMPLETE,
                              "work limit reached: max_steps_per_call = %.0f steps taken, stopped at t = %.17g "
                              "short of %.17g; continue from there with another doStep, or raise "
                              "max_steps_per_call", o->max_steps, *t, t_end);
        const int rc = advance(&r, &done, msg);
        if (rc != GF_OK) return rc;
    }
    return GF_OK;
}

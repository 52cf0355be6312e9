/* semi_analytic.c -- see semi_analytic.h. */
#include "semi_analytic.h"

#include <float.h>
#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifndef M_LN2
#define M_LN2 0.69314718055994530942
#endif

/* ---- tables ---------------------------------------------------------------- */

/* Add amp_c cos(th + r tau) + amp_s sin(th + r tau) to Taylor coefficients c[0..deg] in tau. */
static void add_trig(double *c, int deg, double amp_c, double amp_s, double th, double r)
{
    if (amp_c == 0.0 && amp_s == 0.0) return;
    const double co = cos(th), si = sin(th);
    /* The k-th derivative at tau = 0 is r^k times one of these four, in turn. */
    const double d[4] = { amp_c * co + amp_s * si, amp_s * co - amp_c * si,
                          -amp_c * co - amp_s * si, amp_c * si - amp_s * co };
    double f = 1.0; /* r^k / k! */
    for (int k = 0; k <= deg; ++k) {
        c[k] += f * d[k & 3];
        f *= r / (k + 1);
    }
}

/* Taylor coefficients f[] (in tau) of sum_n c[n] cos(n w t) + s[n] sin(n w t) about t = t0. */
static void trig_series(double *f, const double *c, const double *s, double w, double t0, double h)
{
    memset(f, 0, GF_SA_NC * sizeof(double));
    f[0] = c[0];
    for (int n = 1; n <= GF_SA_MAX_HARM; ++n)
        add_trig(f, GF_SA_MAX_DEG, c[n], s[n], n * w * t0, n * w * h);
}

/* Taylor coefficients u[] (in tau = sigma / h) of the solution of
 * u'' + 2 zeta u' + K u = F (derivatives in sigma) with u(0) = u0, u'(0) = v0;
 * K and F as Taylor coefficients in tau (F == NULL: homogeneous). */
static void solve_series(double *u, double u0, double v0, const double *K, const double *F, double zeta,
                         double h)
{
    const double hh = h * h, zh = 2.0 * zeta * h;
    u[0] = u0;
    u[1] = v0 * h;
    for (int k = 0; k + 2 <= GF_SA_MAX_DEG; ++k) {
        double conv = 0.0;
        if (K)
            for (int i = 0; i <= k; ++i) conv += K[i] * u[k - i];
        const double rhs = (F ? F[k] * hh : 0.0) - zh * (k + 1) * u[k + 1] - hh * conv;
        u[k + 2] = rhs / ((k + 2.0) * (k + 1.0));
    }
}

/* Bernstein coefficients beta[0..m] on [0, 1] of the polynomial with Taylor coefficients q[0..m]. */
static void to_bernstein(const gf_sa_tables *tb, const double *q, int m, double *beta)
{
    for (int i = 0; i <= m; ++i) {
        double s = 0.0;
        for (int k = 0; k <= i; ++k) s += tb->binom[i][k] / tb->binom[m][k] * q[k];
        beta[i] = s;
    }
}

/* Highest index whose coefficient matters (|c_k| > 2^-60 max|c|). */
static int significant_degree(const double *c)
{
    double big = 0.0;
    for (int k = 0; k <= GF_SA_MAX_DEG; ++k) big = fmax(big, fabs(c[k]));
    int deg = 0;
    for (int k = 0; k <= GF_SA_MAX_DEG; ++k)
        if (fabs(c[k]) > 0x1p-60 * big) deg = k;
    return deg;
}

/* Are the computed series converged (the last two coefficients negligible)? */
static int converged(const double *c)
{
    double big = 0.0;
    for (int k = 0; k <= GF_SA_MAX_DEG; ++k) big = fmax(big, fabs(c[k]));
    return fabs(c[GF_SA_MAX_DEG]) <= 0x1p-66 * big && fabs(c[GF_SA_MAX_DEG - 1]) <= 0x1p-66 * big;
}

static int check_system(const gf_sa_system *sys, gf_msg *msg)
{
    const double *all = &sys->zeta;
    for (size_t i = 0; i < sizeof *sys / sizeof(double); ++i)
        if (!isfinite(all[i]))
            return gf_msg_set(msg, GF_ERROR, "semi-analytic integrator: non-finite system coefficient");
    if (!(sys->w > 0.0))
        return gf_msg_set(msg, GF_ERROR, "semi-analytic integrator: frequency w = %g must be > 0", sys->w);
    if (!(sys->zeta >= 0.0))
        return gf_msg_set(msg, GF_ERROR, "semi-analytic integrator: damping zeta = %g must be >= 0", sys->zeta);
    return GF_OK;
}

/* Sub-intervals per period: the smallest power of two >= GF_SA_MIN_SUB with
 * rho h <= 1.5, rho the fastest rate of the system (damping + stiffness, or
 * the highest harmonic). Then a degree-28 Taylor series is exact to far below
 * rounding. Returns 0 when more than GF_SA_MAX_SUB would be needed. */
static int sub_intervals(const gf_sa_system *sys, double *rho_out)
{
    double kmax = 0.0;
    int top = 1;
    for (int n = 0; n <= GF_SA_MAX_HARM; ++n) {
        kmax += fabs(sys->kc[n]) + (n ? fabs(sys->ks[n]) : 0.0);
        if (n && (sys->kc[n] != 0.0 || sys->ks[n] != 0.0 || sys->fc[n] != 0.0 || sys->fs[n] != 0.0)) top = n;
    }
    const double rho = fmax(2.0 * sys->zeta + sqrt(kmax), top * sys->w);
    const double T = 2.0 * M_PI / sys->w;
    *rho_out = rho;
    int n = GF_SA_MIN_SUB;
    while (n * 1.5 < T * rho) {
        n *= 2;
        if (n > GF_SA_MAX_SUB) return 0;
    }
    return n;
}

/* Taylor series of sub-interval j for region kind `kind` into p (coefficients up to GF_SA_MAX_DEG). */
static void build_piece(const gf_sa_tables *tb, int kind, int j, gf_sa_poly *p)
{
    const gf_sa_system *sys = &tb->sys;
    double K[GF_SA_NC], F[GF_SA_NC];
    const double t0 = j * tb->h;
    trig_series(K, sys->kc, sys->ks, sys->w, t0, tb->h);
    trig_series(F, sys->fc, sys->fs, sys->w, t0, tb->h);
    const double *Kk = (kind == GF_SA_CONTACT) ? K : NULL;
    solve_series(p->a, 1.0, 0.0, Kk, NULL, sys->zeta, tb->h);
    solve_series(p->b, 0.0, 1.0, Kk, NULL, sys->zeta, tb->h);
    solve_series(p->p, 0.0, 0.0, Kk, F, sys->zeta, tb->h);
}

/* Truncate p at degree tb->deg and complete it (Bernstein form, derivative); the end map and second-derivative
 * bounds into mp unless NULL. */
static void finish_piece(const gf_sa_tables *tb, gf_sa_poly *p, gf_sa_map *mp)
{
    const int deg = tb->deg;
    double *c[3] = { p->a, p->b, p->p };
    double *bern[3] = { p->ba, p->bb, p->bp };
    double *dcoef[3] = { p->da, p->db, p->dp };
    for (int f = 0; f < 3; ++f) {
        double *cf = c[f];
        for (int k = deg + 1; k <= GF_SA_MAX_DEG; ++k) cf[k] = 0.0;
        double val = 0.0, der = 0.0, d2 = 0.0;
        for (int k = deg; k >= 0; --k) {
            val += cf[k];
            der += k * cf[k];
            d2 += k * (k - 1.0) * fabs(cf[k]);
        }
        if (mp) {
            mp->m[f] = val;
            mp->m[3 + f] = der / tb->h;
            /* sup |u''| <= sum k (k-1) |c_k| / h^2; 1 + 1e-12 covers the rounding of the sum */
            mp->d2[f] = d2 / (tb->h * tb->h) * (1.0 + 1e-12);
        }
        to_bernstein(tb, cf, deg, bern[f]);
        for (int k = 0; k < GF_SA_NC; ++k) dcoef[f][k] = (k < deg) ? (k + 1) * cf[k + 1] : 0.0;
    }
}

static int piece_converged(const gf_sa_poly *p)
{
    return converged(p->a) && converged(p->b) && converged(p->p);
}

/* Build the Taylor series of every sub-interval of an n_sub grid; 0 where all converged, else the index of the
 * first sub-interval whose series did not, plus one. A period of at most GF_SA_POLY_SLOTS sub-intervals keeps
 * every series and truncates them at the highest significant degree (*deg; finished by the caller); a longer one
 * keeps the full degree and only the end maps, finished here (the polynomials are rebuilt on demand). */
static int build_pieces(gf_sa_tables *tb, int n_sub, int *deg)
{
    tb->n_sub = n_sub;
    tb->h = tb->period / n_sub; /* exact: n_sub is a power of two */
    const int all = n_sub <= GF_SA_POLY_SLOTS;
    *deg = all ? 2 : GF_SA_MAX_DEG;
    tb->deg = *deg;
    gf_sa_poly scratch;
    for (int kind = 0; kind < 2; ++kind)
        for (int j = 0; j < n_sub; ++j) {
            gf_sa_poly *p = all ? &tb->poly[kind][j] : &scratch;
            build_piece(tb, kind, j, p);
            if (!piece_converged(p)) return j + 1;
            if (all)
                *deg = (int)fmax(*deg, fmax(significant_degree(p->a),
                                            fmax(significant_degree(p->b), significant_degree(p->p))));
            else
                finish_piece(tb, p, &tb->map[kind][j]);
        }
    return 0;
}

int gf_sa_prepare(gf_sa_tables *tb, const gf_sa_system *sys, gf_msg *msg)
{
    if (tb->valid && memcmp(&tb->sys, sys, sizeof *sys) == 0) return GF_OK;
    tb->valid = 0;
    if (check_system(sys, msg) != GF_OK) return GF_ERROR;
    double rho;
    int n_sub = sub_intervals(sys, &rho);
    if (n_sub == 0)
        return gf_msg_set(msg, GF_ERROR,
                          "semi-analytic integrator: w = %g is too low: its forcing period 2 pi / w = %g "
                          "would need more than %d sub-intervals at the system's fastest rate %g (the lowest "
                          "w it runs is 2 pi rho / (1.5 * %d) = %g, the limit that keeps its tables within "
                          "about 10.5 MB); use the DOP853 integrator (method = 1) below it",
                          sys->w, 2.0 * M_PI / sys->w, GF_SA_MAX_SUB, rho, GF_SA_MAX_SUB,
                          2.0 * M_PI * rho / (1.5 * GF_SA_MAX_SUB));
    tb->sys = *sys;
    tb->period = 2.0 * M_PI / sys->w;
    for (int i = 0; i < GF_SA_NC; ++i) {
        tb->binom[i][0] = 1.0;
        for (int k = 1; k <= i; ++k) tb->binom[i][k] = tb->binom[i][k - 1] * (i - k + 1) / k;
    }
    /* The grid from the rate bound suffices almost always; where a series has not converged at the highest
     * degree (a long sub-interval with strong higher harmonics: e.g. s = 0.3, s2 = 0.11, s3 = 0.034 at
     * w = 0.35, rate 1.46 per sub-interval), the grid is refined, each halving shrinking the series' terms
     * geometrically. A grid that converged at once is the one used before, so those results do not change. */
    int deg, bad;
    while ((bad = build_pieces(tb, n_sub, &deg)) != 0) {
        if (2 * n_sub > GF_SA_MAX_SUB)
            return gf_msg_set(msg, GF_ERROR, "semi-analytic integrator: Taylor series not converged "
                              "(sub-interval %d of %d, rate %g); use the DOP853 integrator (method = 1) for this "
                              "case", bad - 1, n_sub, rho);
        n_sub *= 2;
    }
    tb->deg = deg;
    for (int kind = 0; kind < 2; ++kind)
        for (int i = 0; i < GF_SA_POLY_SLOTS; ++i) {
            tb->slot[kind][i] = -1;
            if (n_sub <= GF_SA_POLY_SLOTS && i < n_sub) finish_piece(tb, &tb->poly[kind][i], &tb->map[kind][i]);
        }
    tb->valid = 1;
    return GF_OK;
}

/* ---- root finding on one sub-interval --------------------------------------- */

/* Value and derivative of sum q[k] s^k. */
static double horner(const double *q, int m, double s, double *dq)
{
    double v = q[m], d = 0.0;
    for (int k = m - 1; k >= 0; --k) {
        d = d * s + v;
        v = v * s + q[k];
    }
    *dq = d;
    return v;
}

/* The root of q in [lo, hi] with q(lo) > 0 >= q(hi): bracketed Newton. */
static double refine_root(const double *q, int m, double lo, double hi)
{
    double x = 0.5 * (lo + hi);
    for (int it = 0; it < 200; ++it) {
        double dq;
        const double f = horner(q, m, x, &dq);
        if (f == 0.0) return x;
        if (f > 0.0) lo = x;
        else hi = x;
        double xn = x - f / dq;
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        if (fabs(xn - x) <= 2.0 * DBL_EPSILON * fabs(xn) || hi - lo <= 2.0 * DBL_EPSILON * fabs(hi)) return xn;
        x = xn;
    }
    return x;
}

/* Split Bernstein coefficients on [lo, hi] at the midpoint (de Casteljau). */
static void split_half(const double *beta, int m, double *left, double *right)
{
    double w[GF_SA_NC];
    memcpy(w, beta, (size_t)(m + 1) * sizeof(double));
    for (int r = 0; r <= m; ++r) {
        left[r] = w[0];
        right[m - r] = w[m - r];
        for (int i = 0; i < m - r; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
    }
}

/* First s in [lo, hi] where the polynomial (Taylor q, Bernstein beta on
 * [lo, hi]) stops being positive. Bernstein coefficients bound the
 * polynomial (convex hull), and their sign changes bound its root count
 * (Descartes): no change proves no root, one change exactly one. */
static int first_root(const double *beta, int m, const double *q, double lo, double hi, int depth, double *root)
{
    int changes = 0, all_pos = 1;
    for (int i = 0; i <= m; ++i) {
        if (!(beta[i] > 0.0)) all_pos = 0;
        if (i > 0 && ((beta[i] > 0.0) != (beta[i - 1] > 0.0))) ++changes;
    }
    if (all_pos) return 0;
    if (!(beta[0] > 0.0)) {
        *root = lo;
        return 1;
    }
    if (changes == 1) {
        *root = refine_root(q, m, lo, hi);
        return 1;
    }
    if (hi - lo < 0x1p-44 || depth > 60) { /* a tangency resolved to 1e-13: only a crossing counts */
        if (!(beta[m] > 0.0)) {
            *root = hi;
            return 1;
        }
        return 0;
    }
    double left[GF_SA_NC], right[GF_SA_NC];
    split_half(beta, m, left, right);
    const double mid = 0.5 * (lo + hi);
    if (first_root(left, m, q, lo, mid, depth + 1, root)) return 1;
    return first_root(right, m, q, mid, hi, depth + 1, root);
}

/* ---- the run ----------------------------------------------------------------- */

typedef struct {
    gf_sa_tables *tb;
    double b;
    int switching;
    int r, surf;      /* region, surface the state is on */
    long long k;      /* sub-interval (global index; k * h is its start time) */
    int j;            /* its index within the forcing period, k mod n_sub (kept with k: no division per lookup) */
    double tau;       /* position in it, in [0, 1] */
    double al, be;    /* the state as initial values of the region's basis at tau = 0 */
    double wv[8];     /* the tangent vectors likewise: 0-3 the Gram-Schmidt pair, 4-7 the columns of the
                         state-transition matrix of this call (never renormalised) */
    double u, v;      /* the state at tau (region coordinate) */
    double w[8];      /* the tangent vectors at tau */
    double x_lo, x_hi;/* extremes of x so far */
    int events_here;
    int orthonormal;  /* Gram-Schmidt ran at the current point */
    int stm_exp;      /* the state-transition matrix is w[4..7] * 2^stm_exp (kept in range over long steps) */
    int n_w;          /* entries of w integrated: 0, 4 (the Gram-Schmidt pair) or 8 (also the matrix) */
    int extremes;     /* track x_lo, x_hi */
    double stretch[2];/* stretch factors not yet in cnt->lyap */
    int texp[2];      /* tangent vector i is w[2i..2i+1] * 2^-texp[i] of its length since the last Gram-Schmidt */
    gf_sa_counts *cnt;
} sa_run;

typedef struct {
    double A, B, P, dA, dB, dP;
} basis_at;

static int kind_of(int r) { return r != 0 ? GF_SA_CONTACT : GF_SA_FREE; }

/* The polynomials of the current sub-interval and region kind: from the table, or (a long period) from the cache,
 * rebuilt there when its slot holds another sub-interval. */
static const gf_sa_poly *poly_of(const sa_run *R)
{
    gf_sa_tables *tb = R->tb;
    const int kind = kind_of(R->r);
    if (tb->n_sub <= GF_SA_POLY_SLOTS) return &tb->poly[kind][R->j];
    const int i = R->j & (GF_SA_POLY_SLOTS - 1);
    gf_sa_poly *p = &tb->poly[kind][i];
    if (tb->slot[kind][i] != R->j) {
        build_piece(tb, kind, R->j, p); /* converged: checked when the tables were prepared */
        finish_piece(tb, p, NULL);
        tb->slot[kind][i] = R->j;
    }
    return p;
}

static const gf_sa_map *map_of(const sa_run *R)
{
    return &R->tb->map[kind_of(R->r)][R->j];
}

/* k mod n_sub in [0, n_sub) (k may be negative). */
static int index_in_period(long long k, int n_sub)
{
    return (int)(((k % n_sub) + n_sub) % n_sub);
}

static void eval_basis(const gf_sa_poly *p, int deg, double h, double tau, basis_at *e)
{
    double A = p->a[deg], B = p->b[deg], P = p->p[deg], dA = 0.0, dB = 0.0, dP = 0.0;
    for (int k = deg - 1; k >= 0; --k) {
        dA = dA * tau + A;
        A = A * tau + p->a[k];
        dB = dB * tau + B;
        B = B * tau + p->b[k];
        dP = dP * tau + P;
        P = P * tau + p->p[k];
    }
    e->A = A; e->B = B; e->P = P;
    e->dA = dA / h; e->dB = dB / h; e->dP = dP / h;
}

/* State and tangent vectors at tau from the basis values there. */
static void state_at(sa_run *R, const basis_at *e)
{
    R->u = R->al * e->A + R->be * e->B + e->P;
    R->v = R->al * e->dA + R->be * e->dB + e->dP;
    for (int i = 0; i < R->n_w; i += 2) {
        const double wx = R->wv[i], wv = R->wv[i + 1];
        R->w[i] = e->A * wx + e->B * wv;
        R->w[i + 1] = e->dA * wx + e->dB * wv;
    }
}

/* Express the state (u, v, w at tau) in the current region's basis. */
static void to_basis(sa_run *R, const basis_at *e)
{
    const double det = e->A * e->dB - e->B * e->dA; /* Wronskian exp(-2 zeta sigma) > 0 */
    const double du = R->u - e->P, dv = R->v - e->dP;
    R->al = (du * e->dB - e->B * dv) / det;
    R->be = (e->A * dv - e->dA * du) / det;
    for (int i = 0; i < R->n_w; i += 2) {
        const double wx = R->w[i], wv = R->w[i + 1];
        R->wv[i] = (wx * e->dB - e->B * wv) / det;
        R->wv[i + 1] = (e->A * wv - e->dA * wx) / det;
    }
}

/* The switching functions of the current region: g = c0 + c1 u >= 0 inside;
 * surf[i] is the contact surface each one belongs to. Returns their count. */
static int switching_functions(const sa_run *R, double *c0, double *c1, int *surf)
{
    if (R->r != 0) {
        c0[0] = 0.0; c1[0] = R->r; surf[0] = R->r;
        return 1;
    }
    c0[0] = R->b; c1[0] = -1.0; surf[0] = 1;
    c0[1] = R->b; c1[1] = 1.0; surf[1] = -1;
    return 2;
}

/* Rigorous first root of g = c0 + c1 u on (tau_a, tau_b] (slow path). `deflate`: the order of the zero g has at
 * tau_a (0: none; 1 on a surface the state crosses; 2 on a surface it touches with zero normal velocity, as a
 * start at x = b' with v = 0: then g' = 0 there too, and only g / s^2 tells which way it moves). */
static int search(const sa_run *R, double c0, double c1, int deflate, double tau_b, double *root)
{
    const gf_sa_tables *tb = R->tb;
    const gf_sa_poly *p = poly_of(R);
    const int deg = tb->deg;
    double q[GF_SA_NC], beta[GF_SA_NC];
    for (int k = 0; k <= deg; ++k) q[k] = c1 * (R->al * p->a[k] + R->be * p->b[k] + p->p[k]);
    q[0] += c0;
    const double ta = R->tau, len = tau_b - ta;
    int m = deg;
    if (ta == 0.0 && tau_b == 1.0 && !deflate) {
        for (int i = 0; i <= deg; ++i) beta[i] = c1 * (R->al * p->ba[i] + R->be * p->bb[i] + p->bp[i]) + c0;
    } else {
        for (int i = 0; i < m; ++i) /* Taylor shift to tau_a, then scale to [0, 1] */
            for (int k = m - 1; k >= i; --k) q[k] += ta * q[k + 1];
        double f = 1.0;
        for (int k = 0; k <= m; ++k, f *= len) q[k] *= f;
        for (int d = 0; d < deflate && m > 0; ++d) { /* g(tau_a) = 0: the roots in (0, 1] are those of g / s */
            for (int k = 0; k < m; ++k) q[k] = q[k + 1];
            --m;
        }
        to_bernstein(tb, q, m, beta);
    }
    double s;
    if (!first_root(beta, m, q, 0.0, 1.0, 0, &s)) return 0;
    *root = ta + len * s;
    if (*root > tau_b) *root = tau_b;
    return 1;
}

/* Is there a switching in (tau, tau_b]? The state at tau_b (ub) is known. */
static int find_switch(const sa_run *R, double tau_b, double ub, double *root, int *surf_out)
{
    double c0[2], c1[2];
    int surf[2];
    const int n = switching_functions(R, c0, c1, surf);
    const double *d2 = map_of(R)->d2;
    const double G = fabs(R->al) * d2[0] + fabs(R->be) * d2[1] + d2[2]; /* >= sup |u''| */
    const double dt = (tau_b - R->tau) * R->tb->h;
    int found = 0;
    double best = tau_b;
    for (int i = 0; i < n; ++i) {
        const double ga = c0[i] + c1[i] * R->u, gb = c0[i] + c1[i] * ub;
        const int on = (R->surf == surf[i]);
        if (on) {
            if (gb > 0.5 * G * dt * dt || c1[i] * R->v > 0.5 * G * dt) continue;
        } else if (fmin(ga, gb) > 0.125 * G * dt * dt) {
            continue;
        }
        double t;
        const int order = on ? (c1[i] * R->v == 0.0 ? 2 : 1) : 0; /* the zero of g at tau on its surface */
        if (search(R, c0[i], c1[i], order, tau_b, &t) && (!found || t < best)) {
            found = 1;
            best = t;
            *surf_out = surf[i];
        }
    }
    *root = best;
    return found;
}

/* Cross the contact surface `surf` at tau (e: the current region's basis there): change region, put the
 * state exactly on the surface. */
static void cross(sa_run *R, double tau, int surf, const basis_at *e_old)
{
    const gf_sa_tables *tb = R->tb;
    basis_at e;
    state_at(R, e_old);
    if (R->r != 0) { /* leave contact: x = surf * b, free coordinate u = x */
        R->r = 0;
        R->u = surf * R->b;
    } else {         /* enter contact: u = x - surf * b = 0 */
        R->r = surf;
        R->u = 0.0;
    }
    R->surf = surf;
    R->tau = tau;
    eval_basis(poly_of(R), tb->deg, tb->h, tau, &e);
    to_basis(R, &e);
    R->cnt->events += 1.0;
}

/* x in the current region's coordinate shift */
static double shift_of(const sa_run *R) { return R->r * (R->switching ? R->b : 0.0); }

/* Extremes of x over [tau_a, tau_b] of the current piece (va, vb: the velocity at its ends; the end values
 * themselves are added by the caller): a sign change of the velocity brackets a turning point, located by
 * bracketed Newton on the derivative polynomial. */
static void turning_point(sa_run *R, double tau_a, double tau_b, double va, double vb)
{
    if (!R->extremes || !((va > 0.0 && vb < 0.0) || (va < 0.0 && vb > 0.0))) return;
    const gf_sa_tables *tb = R->tb;
    const gf_sa_poly *p = poly_of(R);
    const int deg = tb->deg;
    double d[GF_SA_NC] = { 0.0 };
    for (int k = 0; k < deg; ++k) d[k] = R->al * p->da[k] + R->be * p->db[k] + p->dp[k];
    /* The extreme value is insensitive to the location to first order (x' = 0 there), so Newton from the
     * secant of the velocity, safeguarded by the bracket, stops once a step is <= 1e-6 (quadratic
     * convergence: the location is then good to ~1e-12 and the value exact to rounding). */
    double lo = tau_a, hi = tau_b, tau = tau_a + (tau_b - tau_a) * va / (va - vb);
    for (int it = 0; it < 8; ++it) {
        double dd;
        const double f = horner(d, deg - 1, tau, &dd);
        if ((f > 0.0) == (va > 0.0)) lo = tau;
        else hi = tau;
        double tn = (dd != 0.0) ? tau - f / dd : 0.5 * (lo + hi);
        if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
        const double step = fabs(tn - tau);
        tau = tn;
        if (step <= 1e-6) break; /* the next step would be ~1e-12: the value is exact to rounding */
    }
    basis_at e;
    eval_basis(p, deg, tb->h, tau, &e);
    const double x = R->al * e.A + R->be * e.B + e.P + shift_of(R);
    R->x_lo = fmin(R->x_lo, x);
    R->x_hi = fmax(R->x_hi, x);
}

static void add_extreme(sa_run *R, double x)
{
    if (!R->extremes) return;
    R->x_lo = fmin(R->x_lo, x);
    R->x_hi = fmax(R->x_hi, x);
}

/* Advance from R->tau to tau_b (<= 1) within the current sub-interval. */
static int advance_within(sa_run *R, double tau_b, gf_msg *msg)
{
    const gf_sa_tables *tb = R->tb;
    for (;;) {
        /* the state at tau_b if no switching intervenes */
        double ub, vb, wb[8] = { 0.0 };
        basis_at e;
        if (tau_b == 1.0) {
            const double *m = map_of(R)->m;
            ub = m[0] * R->al + m[1] * R->be + m[2];
            vb = m[3] * R->al + m[4] * R->be + m[5];
            for (int i = 0; i < R->n_w; i += 2) {
                wb[i] = m[0] * R->wv[i] + m[1] * R->wv[i + 1];
                wb[i + 1] = m[3] * R->wv[i] + m[4] * R->wv[i + 1];
            }
        } else {
            eval_basis(poly_of(R), tb->deg, tb->h, tau_b, &e);
            ub = R->al * e.A + R->be * e.B + e.P;
            vb = R->al * e.dA + R->be * e.dB + e.dP;
            for (int i = 0; i < R->n_w; i += 2) {
                wb[i] = e.A * R->wv[i] + e.B * R->wv[i + 1];
                wb[i + 1] = e.dA * R->wv[i] + e.dB * R->wv[i + 1];
            }
        }
        double root;
        int surf = 0;
        if (R->switching && tau_b > R->tau && find_switch(R, tau_b, ub, &root, &surf)) {
            if (++R->events_here > GF_SA_MAX_EVENTS)
                return gf_msg_set(msg, GF_ERROR,
                                  "semi-analytic integrator: more than %d contact switchings within one "
                                  "sub-interval at t = %.17g (chattering)", GF_SA_MAX_EVENTS,
                                  ((double)R->k + root) * tb->h);
            basis_at er;
            eval_basis(poly_of(R), tb->deg, tb->h, root, &er);
            turning_point(R, R->tau, root, R->v, R->al * er.dA + R->be * er.dB + er.dP);
            cross(R, root, surf, &er);
            add_extreme(R, R->u + shift_of(R)); /* exactly on the surface */
            continue;
        }
        if (tau_b > R->tau) {
            turning_point(R, R->tau, tau_b, R->v, vb);
            add_extreme(R, ub + shift_of(R));
        }
        if (tau_b > R->tau) {
            R->surf = 0; /* the state moved off the surface */
            R->cnt->pieces += 1.0;
        }
        R->u = ub;
        R->v = vb;
        memcpy(R->w, wb, (size_t)R->n_w * sizeof(double));
        R->tau = tau_b;
        return GF_OK;
    }
}

/* Gram-Schmidt on the two tangent vectors; their stretch factors are multiplied into stretch[] and the
 * logarithms taken only when a product nears the range of a double (and at the end: flush_stretch). texp[i]: the
 * powers of two vector i was scaled by within a long period (keep_vectors_in_range), added back here. */
static void gram_schmidt(double *w, double *stretch, int *texp, double *lyap)
{
    const double n1 = sqrt(w[0] * w[0] + w[1] * w[1]);
    w[0] /= n1;
    w[1] /= n1;
    const double dot = w[0] * w[2] + w[1] * w[3];
    w[2] -= dot * w[0];
    w[3] -= dot * w[1];
    const double n2 = sqrt(w[2] * w[2] + w[3] * w[3]);
    w[2] /= n2;
    w[3] /= n2;
    stretch[0] *= n1;
    stretch[1] *= n2;
    for (int i = 0; i < 2; ++i) {
        if (texp[i] != 0) {
            lyap[i] -= texp[i] * M_LN2;
            texp[i] = 0;
        }
        if (!(stretch[i] > 1e-200 && stretch[i] < 1e200)) {
            lyap[i] += log(stretch[i]);
            stretch[i] = 1.0;
        }
    }
}

/* Within a forcing period (Gram-Schmidt runs at its ends), scale each tangent vector by a power of two when it
 * leaves [2^-500, 2^500]: a period of thousands of damping times (a low speed) would underflow it. Exact; only for
 * periods of more than GF_SA_POLY_SLOTS sub-intervals (a shorter one, T <= 384 / rho with rho >= 2 zeta, decays by
 * at most e^-192 between two Gram-Schmidt steps). */
static void keep_vectors_in_range(double *w, int *texp)
{
    for (int i = 0; i < 2; ++i) {
        const double big = fmax(fabs(w[2 * i]), fabs(w[2 * i + 1]));
        const int shift = (big > 0x1p500) ? -500 : (big > 0.0 && big < 0x1p-500) ? 500 : 0;
        if (!shift) continue;
        w[2 * i] = ldexp(w[2 * i], shift);
        w[2 * i + 1] = ldexp(w[2 * i + 1], shift);
        texp[i] += shift;
    }
}

static void flush_stretch(double *stretch, double *lyap)
{
    for (int i = 0; i < 2; ++i) {
        lyap[i] += log(stretch[i]);
        stretch[i] = 1.0;
    }
}

int gf_sa_region(double x, double v, double b)
{
    if (x > b) return 1;
    if (x < -b) return -1;
    if (b == 0.0) return (v < 0.0) ? -1 : 1;
    if (x == b && v > 0.0) return 1;
    if (x == -b && v < 0.0) return -1;
    return 0;
}

/* Region and surface of the state at the start, checked against x: a state
 * outside its region by more than rounding gets the region that contains it. */
static void start_region(sa_run *R, const gf_sa_state *s)
{
    int r = s->region, surf = s->surface;
    if (!R->switching) {
        R->r = 1;
        R->surf = 0;
        return;
    }
    const double tol = 16.0 * DBL_EPSILON * fmax(R->b, fabs(s->x));
    const int valid = (r >= -1 && r <= 1) && (surf >= -1 && surf <= 1) && (surf == 0 || surf == r || r == 0);
    const int inside = r == 0 ? fabs(s->x) <= R->b + tol : r * s->x >= R->b - tol;
    if (!valid || !inside) {
        r = gf_sa_region(s->x, s->v, R->b);
        surf = 0;
    }
    if (surf != 0 && s->x != surf * R->b) surf = 0;
    R->r = r;
    R->surf = surf;
}

/* The sub-interval of time t, and the position in it (grid points within
 * rounding count as grid points). */
static void locate(sa_run *R, double t)
{
    const double h = R->tb->h;
    const double snap = 8.0 * DBL_EPSILON * fmax(fabs(t), h);
    const double kr = floor(t / h + 0.5);
    if (fabs(t - kr * h) <= snap) {
        R->k = (long long)kr;
        R->j = index_in_period(R->k, R->tb->n_sub);
        R->tau = 0.0;
        return;
    }
    double kf = floor(t / h);
    double tau = (t - kf * h) / h;
    if (tau >= 1.0) { kf += 1.0; tau = 0.0; }
    if (tau < 0.0) tau = 0.0;
    R->k = (long long)kf;
    R->j = index_in_period(R->k, R->tb->n_sub);
    R->tau = tau;
}

/* Set up the run from the state: region, position on the grid, basis coordinates. */
static void begin(sa_run *R, gf_sa_tables *tb, const gf_sa_state *s, double b, gf_sa_counts *counts)
{
    memset(R, 0, sizeof *R);
    R->tb = tb;
    R->b = b;
    R->switching = b > 0.0;
    R->cnt = counts;
    R->n_w = s->tangents <= 0 ? 0 : s->tangents == 1 ? 4 : 8;
    R->extremes = s->tangents >= 2;
    R->stretch[0] = R->stretch[1] = 1.0;
    start_region(R, s);
    locate(R, s->t);
    R->u = s->x - shift_of(R);
    R->v = s->v;
    memcpy(R->w, s->w, 4 * sizeof(double));
    R->w[4] = 1.0; R->w[5] = 0.0; /* the state-transition matrix starts as the identity */
    R->w[6] = 0.0; R->w[7] = 1.0;
    R->x_lo = R->x_hi = s->x;
    if (R->tau > 0.0) {
        basis_at e;
        eval_basis(poly_of(R), tb->deg, tb->h, R->tau, &e);
        to_basis(R, &e);
    } else {
        R->al = R->u;
        R->be = R->v;
        memcpy(R->wv, R->w, sizeof R->w);
    }
}

static double x_of(const sa_run *R) { return R->u + shift_of(R); }

/* Scale the four entries of the state-transition matrix by a power of two when they leave [2^-500, 2^500],
 * so that its growth (e^(lambda t) on a chaotic orbit) or decay never overflows within a long doStep. */
static void keep_in_range(double *m, int *exp2)
{
    double big = 0.0;
    for (int i = 0; i < 4; ++i) big = fmax(big, fabs(m[i]));
    const int shift = (big > 0x1p500) ? -500 : (big > 0.0 && big < 0x1p-500) ? 500 : 0;
    if (!shift) return;
    for (int i = 0; i < 4; ++i) m[i] = ldexp(m[i], shift);
    *exp2 -= shift;
}

/* The state-transition matrix entry m * 2^exp2, saturated at the largest finite double. */
static double stm_value(double m, int exp2)
{
    const double v = ldexp(m, exp2);
    return isfinite(v) ? v : copysign(DBL_MAX, m);
}

/* Start sub-interval k + 1 at its grid point (Gram-Schmidt at a period boundary). */
static void next_grid_point(sa_run *R)
{
    ++R->k;
    R->j = (R->j + 1 == R->tb->n_sub) ? 0 : R->j + 1;
    R->tau = 0.0;
    R->orthonormal = R->j == 0;
    if (R->orthonormal && R->n_w >= 4) gram_schmidt(R->w, R->stretch, R->texp, R->cnt->lyap);
    else if (R->n_w >= 4 && R->tb->n_sub > GF_SA_POLY_SLOTS) keep_vectors_in_range(R->w, R->texp);
    if (R->n_w == 8) keep_in_range(R->w + 4, &R->stm_exp);
    R->al = R->u;
    R->be = R->v;
    memcpy(R->wv, R->w, sizeof R->w);
}

/* Integrate sub-interval after sub-interval up to t_end; *t_reached is where it stopped. */
static int run_to(sa_run *R, double t_end, double x_max, double *t_reached, gf_msg *msg)
{
    const double h = R->tb->h;
    const double snap = 8.0 * DBL_EPSILON * fmax(fabs(t_end), h);
    const double pieces0 = R->cnt->pieces, limit = R->cnt->max_pieces;
    for (;;) {
        const double t_next = (double)(R->k + 1) * h;
        const int full = t_next <= t_end + snap;
        const double tau_b = full ? 1.0 : (t_end - (double)R->k * h) / h;
        R->events_here = 0;
        R->orthonormal = 0;
        const int rc = advance_within(R, fmax(tau_b, R->tau), msg);
        if (rc != GF_OK) return rc;
        const double x = x_of(R);
        double wsum = 0.0;
        for (int i = 0; i < R->n_w; ++i) wsum += R->w[i];
        if (!isfinite(x) || !isfinite(R->v) || !isfinite(wsum))
            return gf_msg_set(msg, GF_ERROR, "semi-analytic integrator: non-finite state at t = %.17g",
                              full ? t_next : t_end);
        if (!full) {
            *t_reached = t_end;
            return GF_OK;
        }
        next_grid_point(R);
        *t_reached = t_next;
        if (fabs(x) > x_max)
            return gf_msg_set(msg, GF_DISCARD, "the motion became unbounded: |x| = %g > x_max = %g at t = %.17g",
                              fabs(x), x_max, t_next);
        if (t_next >= t_end - snap) {
            *t_reached = t_end;
            return GF_OK;
        }
        if (limit > 0.0 && R->cnt->pieces - pieces0 >= limit)
            return gf_msg_set(msg, GF_INCOMPLETE,
                              "work limit reached: max_steps_per_call = %.0f pieces integrated, stopped at "
                              "t = %.17g short of %.17g; continue from there with another doStep, or raise "
                              "max_steps_per_call", limit, t_next, t_end);
    }
}

int gf_sa_advance(gf_sa_tables *tb, gf_sa_state *s, double t_end, double b, double x_max,
                  gf_sa_counts *counts, gf_msg *msg)
{
    if (!tb->valid) return gf_msg_set(msg, GF_ERROR, "semi-analytic integrator: tables not prepared");
    if (!(t_end > s->t))
        return gf_msg_set(msg, GF_ERROR, "semi-analytic integrator: t_end = %.17g <= t = %.17g", t_end, s->t);
    /* The grid's sub-interval indices stay exact below `far`: a step is integrated up to there at most, and one
     * that ends beyond it stops there, at the time reached, as at the work limit (never an error: every step size
     * the master may give is valid). */
    const double far = tb->h * 0x1p52;
    if (!(fabs(s->t) < far))
        return gf_msg_set(msg, GF_INCOMPLETE, "semi-analytic integrator: t = %.17g is beyond the %.17g that its grid "
                          "of %.17g-long sub-intervals resolves; nothing was integrated", s->t, far, tb->h);
    const double end = fabs(t_end) < far ? t_end : nextafter(far, 0.0);
    sa_run R;
    begin(&R, tb, s, b, counts);
    double t_reached = s->t;
    int rc = run_to(&R, end, x_max, &t_reached, msg);
    if (rc == GF_ERROR) return rc;
    if (rc == GF_OK && end != t_end)
        rc = gf_msg_set(msg, GF_INCOMPLETE, "semi-analytic integrator: stopped at t = %.17g, the end of what its grid "
                        "of %.17g-long sub-intervals resolves, short of %.17g", t_reached, tb->h, t_end);
    if (R.n_w >= 4) {
        if (!R.orthonormal) gram_schmidt(R.w, R.stretch, R.texp, counts->lyap); /* at the end of every doStep */
        flush_stretch(R.stretch, counts->lyap);
    }
    s->t = t_reached;
    s->x = x_of(&R);
    s->v = R.v;
    memcpy(s->w, R.w, 4 * sizeof(double));
    s->stm[0] = stm_value(R.w[4], R.stm_exp); s->stm[1] = stm_value(R.w[6], R.stm_exp); /* d x / d (x0, v0) */
    s->stm[2] = stm_value(R.w[5], R.stm_exp); s->stm[3] = stm_value(R.w[7], R.stm_exp); /* d v / d (x0, v0) */
    s->x_lo = R.x_lo;
    s->x_hi = R.x_hi;
    s->region = R.switching ? R.r : gf_sa_region(s->x, s->v, 0.0);
    s->surface = R.surf;
    return rc;
}

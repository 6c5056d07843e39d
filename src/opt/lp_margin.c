/* src/opt/lp_margin.c - the margin LP of Hartley §9 (eqs. (7) (8)) by a
 * dense dual active-set method (see include/mvg/lp_margin.h).
 *
 * Constraint j, n_j . x >= b_j on x = (pi, delta) in R^(d+1):
 *   j < n            ((a_j, -1), 0)       a_j . pi - delta >= 0
 *   j = n + 2k       (e_k, -1)            x_k >= -1     (k <= d)
 *   j = n + 2k + 1   (-e_k, -1)           x_k <= 1
 * so j = n + 2d + 1 is the cap delta <= 1 and n + 2d is delta >= -1.
 * B = M^-1 (m1 x m1, m1 = d + 1), column k for the active constraint
 * act[k]; sc[k] the 1-norm of its normal. */
#include <string.h>
#include "mvg/lp_margin.h"

typedef struct lpm {
    int n, d, m1, lda, *act;
    const mvg_real *A;
    mvg_real *B, *x, *al, *nv, *sc, *lam, tol;
} lpm;

/* normal of constraint j into nv; returns b_j */
static mvg_real lpm_normal(const lpm *c, int j)
{
    int k;
    for (k = 0; k < c->m1; k++) c->nv[k] = 0;
    if (j < c->n) {
        for (k = 0; k < c->d; k++) c->nv[k] = c->A[(size_t)j * (size_t)c->lda + (size_t)k];
        c->nv[c->d] = -1;
        return 0;
    }
    j -= c->n;
    c->nv[j >> 1] = (j & 1) ? MVG_R(-1.0) : MVG_R(1.0);
    return -1;
}

/* al = B^T n_j: al_k = n_j . (column k of B) */
static void lpm_alpha(const lpm *c, int j)
{
    int i, k, m1 = c->m1;
    lpm_normal(c, j);
    for (k = 0; k < m1; k++) {
        mvg_real s = 0;
        for (i = 0; i < m1; i++) s += c->B[i * m1 + k] * c->nv[i];
        c->al[k] = s;
    }
}

/* B := M^-1 for the active set act, x = M^-1 b.  Gauss-Jordan with
 * partial pivoting, written as pivots: from B = I (the stand-ins +e_k,
 * sc[k] = 0), each active constraint replaces the stand-in with the
 * largest |al_l| (B_l := B_l / al_l, B_k := B_k - al_k B_l / al_l); act
 * is reordered so.  Returns 0 (x untouched) when M is singular to working
 * precision. */
static int lpm_vertex(const lpm *c)
{
    int rw[MVG_LP_MARGIN_DMAX + 1], m1 = c->m1, i, j, k, l;
    mvg_real *B = c->B;
    for (k = 0; k < m1 * m1; k++) B[k] = 0;
    for (k = 0; k < m1; k++) {
        rw[k] = c->act[k];
        c->sc[k] = 0;
        B[k * m1 + k] = 1;
    }
    for (i = 0; i < m1; i++) {
        mvg_real amax = 0, s = 0;
        lpm_alpha(c, rw[i]);
        l = -1;
        for (k = 0; k < m1; k++) {
            mvg_real a = MVG_M(fabs)(c->al[k]);
            s += MVG_M(fabs)(c->nv[k]);
            if (a > amax) amax = a;
            if (c->sc[k] == 0 && (l < 0 || a > MVG_M(fabs)(c->al[l]))) l = k;
        }
        if (!(MVG_M(fabs)(c->al[l]) > MVG_R(16.0) * MVG_EPS * amax)) return 0;
        for (j = 0; j < m1; j++) {
            mvg_real p = B[j * m1 + l] / c->al[l];
            for (k = 0; k < m1; k++) B[j * m1 + k] -= c->al[k] * p;
            B[j * m1 + l] = p;
        }
        c->act[l] = rw[i];
        c->sc[l] = s;
    }
    /* b_k = -1 for a bound, 0 for a row */
    for (j = 0; j < m1; j++) {
        mvg_real s = 0;
        for (k = 0; k < m1; k++)
            if (c->act[k] >= c->n) s -= B[j * m1 + k];
        c->x[j] = s;
    }
    return 1;
}

/* The most violated constraint not in act (violation relative to
 * 1 + sum_k |n_jk x_k|, in *worst; the lowest-numbered under Bland), -1
 * if none; *gmin = min_r a_r . pi - delta over the rows. */
static int lpm_scan(const lpm *c, int bland, mvg_real *worst, mvg_real *gmin)
{
    int j, k, q = -1, m1 = c->m1;
    *gmin = MVG_REAL_MAX;
    for (j = 0; j < c->n + 2 * m1; j++) {
        mvg_real g = -lpm_normal(c, j), s = 1, v;
        for (k = 0; k < m1; k++) {
            g += c->nv[k] * c->x[k];
            s += MVG_M(fabs)(c->nv[k] * c->x[k]);
        }
        if (j < c->n && g < *gmin) *gmin = g;
        v = -g / s;
        if (!(v > c->tol) || (q >= 0 && (bland || v <= *worst))) continue;
        for (k = 0; k < m1 && c->act[k] != j; k++) {
        }
        if (k < m1) continue;                          /* active: rounding */
        q = j;
        *worst = v;
    }
    return q;
}

void mvg_lp_margin_options_default(mvg_lp_margin_options *o)
{
    if (!o) return;
    o->max_iter = 0;
    o->tol = 0;
    o->bland = 0;
    o->progress = 0;
    o->user = 0;
}

/* The allocation plan of mvg_lp_margin (and of its size query) for m1 =
 * d + 1: one block holding B (m1 x m1) and the five m1-vectors x, al, nv,
 * sc, lam, then the active set act (m1). */
static mvg_status lpm_plan(lpm *c, int m1, mvg_arena *ws)
{
    size_t m = (size_t)m1;
    c->B = mvg_arena_reals(ws, m * m + 5 * m);
    c->act = mvg_arena_ints(ws, m);
    if (!c->B || !c->act) return MVG_ENOMEM;
    c->x = c->B + m * m;
    c->al = c->x + m;
    c->nv = c->al + m;
    c->sc = c->nv + m;
    c->lam = c->sc + m;
    return MVG_OK;
}

size_t mvg_lp_margin_workspace(int n, int d)
{
    mvg_arena a;
    lpm c;
    if (n < 0 || n > MVG_LP_MARGIN_NMAX || d < 1 || d > MVG_LP_MARGIN_DMAX)
        return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, lpm_plan(&c, d + 1, &a));
}

mvg_status mvg_lp_margin(int n, int d, const mvg_real *A, int lda,
                         const mvg_lp_margin_options *opt, mvg_real *pi,
                         mvg_real *delta, mvg_lp_margin_report *rep, mvg_arena *ws)
{
    mvg_lp_margin_options o;
    mvg_lp_margin_report r0, *r = rep ? rep : &r0;
    lpm c;
    mvg_real dl, worst = 0;
    int m1 = d + 1, j, k, q, l, max_iter, stall = 0;
    size_t mark;
    mvg_status st = MVG_OK;

    if (opt) o = *opt;
    else mvg_lp_margin_options_default(&o);
    if (!pi || !delta || !ws || n < 0 || d < 1 || d > MVG_LP_MARGIN_DMAX ||
        (n > 0 && (!A || lda < d)) || n > MVG_LP_MARGIN_NMAX || o.max_iter < 0 ||
        !(o.tol >= 0 && o.tol < MVG_REAL_MAX))
        return MVG_EINVAL;
    for (j = 0; j < n; j++)
        if (!mvg_all_finite(A + (size_t)j * (size_t)lda, (size_t)d)) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (lpm_plan(&c, m1, ws) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    if (o.tol == 0) o.tol = MVG_R(0.1) * MVG_M(sqrt)(MVG_EPS);
    max_iter = o.max_iter > 0 ? o.max_iter : 10 * (n + 2 * m1) + 100;

    c.n = n;
    c.d = d;
    c.m1 = m1;
    c.lda = lda;
    c.A = A;
    c.tol = o.tol;
    memset(r, 0, sizeof *r);
    r->tol = o.tol;

    /* start: delta = 1, pi_k at the bound of the sign of column k's sum */
    for (k = 0; k < d; k++) {
        mvg_real s = 0;
        for (j = 0; j < n; j++) s += A[(size_t)j * (size_t)lda + (size_t)k];
        c.act[k] = n + 2 * k + (s >= 0);
    }
    c.act[d] = n + 2 * d + 1;
    lpm_vertex(&c);                                /* +-I: never singular */

    for (;;) {
        mvg_real tmax = MVG_REAL_MAX, amax = 0, t;
        int bland = o.bland || stall >= 4 * m1;
        q = lpm_scan(&c, bland, &worst, &dl);
        if (q < 0) break;
        if (r->iterations >= max_iter) {
            st = MVG_ENOCONV;
            break;
        }
        if (o.progress && o.progress(o.user, r->iterations, c.x[d])) {
            st = MVG_ECALLBACK;
            break;
        }
        /* alpha = M^-T n_q, lambda_i = -(M^-1)_{d i}, both times the size
         * of constraint i (as if every normal had unit 1-norm) */
        lpm_alpha(&c, q);
        for (k = 0; k < m1; k++) {
            c.al[k] *= c.sc[k];
            c.lam[k] = -c.B[d * m1 + k] * c.sc[k];
            if (MVG_M(fabs)(c.al[k]) > amax) amax = MVG_M(fabs)(c.al[k]);
        }
        amax *= MVG_R(256.0) * MVG_EPS;
        /* dual ratio test, Harris' two passes: the bound with slack tol,
         * then the largest pivot (the lowest number under Bland) among the
         * ratios within it */
        for (k = 0; k < m1; k++)
            if (c.al[k] > amax && (c.lam[k] + o.tol) / c.al[k] < tmax)
                tmax = (c.lam[k] + o.tol) / c.al[k];
        l = -1;
        for (k = 0; k < m1; k++) {
            if (!(c.al[k] > amax) || c.lam[k] / c.al[k] > tmax) continue;
            if (l < 0 || (bland ? c.act[k] < c.act[l] : c.al[k] > c.al[l])) l = k;
        }
        if (l < 0) {
            st = MVG_ESINGULAR;
            break;
        }
        t = c.lam[l] / c.al[l];
        r->iterations++;
        r->bland += bland;
        if (t * worst > MVG_EPS) {
            stall = 0;
        } else {
            stall++;
            r->degenerate++;
        }
        c.act[l] = q;
        if (!lpm_vertex(&c)) {
            st = MVG_ESINGULAR;
            break;
        }
    }
    /* pi clipped to the box, delta attained there */
    for (k = 0; k < d; k++) {
        if (c.x[k] > 1) c.x[k] = 1;
        if (c.x[k] < -1) c.x[k] = -1;
        pi[k] = c.x[k];
    }
    c.x[d] = 0;
    lpm_scan(&c, 0, &worst, &dl);
    if (dl > 1) dl = 1;
    *delta = dl;
    mvg_arena_reset(ws, mark);
    r->status = st;
    r->delta = dl;
    return st;
}

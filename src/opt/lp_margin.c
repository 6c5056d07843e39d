/* src/opt/lp_margin.c - the margin LP of Hartley §9 (eqs. (7) (8)) by a
 * dense dual active-set method (see include/mvg/lp_margin.h).
 *
 * Constraint j, n_j . x >= b_j on x = (pi, delta) in R^(d+1):
 *   j < n            ((a_j, -1), 0)       a_j . pi - delta >= 0
 *   j = n + 2k       (e_k, -1)            x_k >= -1     (k <= d)
 *   j = n + 2k + 1   (-e_k, -1)           x_k <= 1
 * so j = n + 2d + 1 is the cap delta <= 1 and n + 2d is delta >= -1. */
#include "mvg/lp_margin.h"

/* normal of constraint j into nv (d + 1); returns b_j */
static mvg_real lpm_normal(int j, int n, int d, const mvg_real *A, int lda, mvg_real *nv)
{
    int k;
    for (k = 0; k <= d; k++) nv[k] = 0;
    if (j < n) {
        for (k = 0; k < d; k++) nv[k] = A[(size_t)j * (size_t)lda + (size_t)k];
        nv[d] = -1;
        return 0;
    }
    j -= n;
    nv[j >> 1] = (j & 1) ? MVG_R(-1.0) : MVG_R(1.0);
    return -1;
}

/* W (m1 x 2 m1) := [M | I] with M's rows the active normals, reduced to
 * [I | M^-1] by Gauss-Jordan with partial pivoting; then x = M^-1 b, and
 * sc the 1-norms of the normals.  x is untouched when M is singular
 * (returns 0). */
static int lpm_vertex(int n, int d, const mvg_real *A, int lda, const int *act, mvg_real *W,
                      mvg_real *nv, mvg_real *x, mvg_real *sc)
{
    int m1 = d + 1, w = 2 * m1, r, c, k, p;
    mvg_real amax = 0;
    for (r = 0; r < m1; r++) {
        lpm_normal(act[r], n, d, A, lda, nv);
        sc[r] = 0;
        for (c = 0; c < m1; c++) {
            W[r * w + c] = nv[c];
            W[r * w + m1 + c] = r == c ? MVG_R(1.0) : 0;
            sc[r] += MVG_M(fabs)(nv[c]);
        }
        if (sc[r] > amax) amax = sc[r];
    }
    for (c = 0; c < m1; c++) {
        mvg_real piv;
        p = c;
        for (r = c + 1; r < m1; r++)
            if (MVG_M(fabs)(W[r * w + c]) > MVG_M(fabs)(W[p * w + c])) p = r;
        piv = W[p * w + c];
        if (!(MVG_M(fabs)(piv) > MVG_EPS * amax)) return 0;
        for (k = 0; k < w; k++) {
            mvg_real s = W[p * w + k];
            W[p * w + k] = W[c * w + k];
            W[c * w + k] = s / piv;
        }
        for (r = 0; r < m1; r++) {
            mvg_real f = W[r * w + c];
            if (r == c || f == 0) continue;
            for (k = 0; k < w; k++) W[r * w + k] -= f * W[c * w + k];
        }
    }
    /* b_i = -1 for a bound, 0 for a row */
    for (r = 0; r < m1; r++) {
        mvg_real s = 0;
        for (k = 0; k < m1; k++)
            if (act[k] >= n) s -= W[r * w + m1 + k];
        x[r] = s;
    }
    return 1;
}

void mvg_lp_margin_options_default(mvg_lp_margin_options *o)
{
    if (!o) return;
    o->max_iter = 0;
    o->tol = 0;
    o->progress = 0;
    o->user = 0;
}

size_t mvg_lp_margin_workspace(int n, int d)
{
    size_t m1 = (size_t)d + 1;
    if (n < 0 || d < 1 || d > MVG_LP_MARGIN_DMAX) return SIZE_MAX;
    return mvg_size_add(mvg_ws_reals(2 * m1 * m1 + 5 * m1), mvg_ws_ints(m1));
}

mvg_status mvg_lp_margin(int n, int d, const mvg_real *A, int lda,
                         const mvg_lp_margin_options *opt, mvg_real *pi,
                         mvg_real *delta, mvg_lp_margin_report *rep, mvg_arena *ws)
{
    mvg_lp_margin_options o;
    mvg_lp_margin_report r = {MVG_OK, 0, 0, 0, 0, 0};
    mvg_real *W, *x, *al, *nv, *sc, *lam, dl;
    int *act, m1 = d + 1, w = 2 * m1, m, j, k, q, l, max_iter, stall = 0;
    size_t mark;
    mvg_status st = MVG_OK;

    if (opt) o = *opt;
    else mvg_lp_margin_options_default(&o);
    if (!pi || !delta || !ws || n < 0 || d < 1 || d > MVG_LP_MARGIN_DMAX ||
        (n > 0 && (!A || lda < d)) || o.max_iter < 0 || !(o.tol >= 0 && o.tol < MVG_REAL_MAX))
        return MVG_EINVAL;
    for (j = 0; j < n; j++)
        if (!mvg_all_finite(A + (size_t)j * (size_t)lda, (size_t)d)) return MVG_EINVAL;
    if (n > 0x3fffffff - 2 * m1) return MVG_EINVAL;
    m = n + 2 * m1;
    if (o.tol == 0) o.tol = MVG_R(0.1) * MVG_M(sqrt)(MVG_EPS);
    max_iter = o.max_iter > 0 ? o.max_iter : 10 * m + 100;
    r.tol = o.tol;

    if (mvg_arena_remaining(ws) < mvg_lp_margin_workspace(n, d)) return MVG_ENOMEM;
    mark = mvg_arena_mark(ws);
    W = mvg_arena_reals(ws, (size_t)(w * m1 + 5 * m1));
    act = mvg_arena_ints(ws, (size_t)m1);
    if (!W || !act) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    x = W + w * m1;
    al = x + m1;
    nv = al + m1;
    sc = nv + m1;
    lam = sc + m1;

    /* start: delta = 1, pi_k at the bound of the sign of column k's sum */
    for (k = 0; k < d; k++) {
        mvg_real s = 0;
        for (j = 0; j < n; j++) s += A[(size_t)j * (size_t)lda + (size_t)k];
        act[k] = n + 2 * k + (s >= 0);
    }
    act[d] = n + 2 * d + 1;
    lpm_vertex(n, d, A, lda, act, W, nv, x, sc);   /* +-I: never singular */

    for (;;) {
        mvg_real worst = 0, tmax = MVG_REAL_MAX, amax = 0, t;
        int bland = stall >= 4 * m1;
        /* the most violated constraint (the lowest-numbered under Bland) */
        q = -1;
        for (j = 0; j < m && !(bland && q >= 0); j++) {
            mvg_real g = -lpm_normal(j, n, d, A, lda, nv), s = 1, v;
            for (k = 0; k < m1; k++) {
                g += nv[k] * x[k];
                s += MVG_M(fabs)(nv[k] * x[k]);
            }
            v = -g / s;
            if (!(v > o.tol) || (q >= 0 && v <= worst)) continue;
            for (k = 0; k < m1 && act[k] != j; k++) {
            }
            if (k < m1) continue;                  /* active: rounding */
            q = j;
            worst = v;
        }
        if (q < 0) break;
        if (r.iterations >= max_iter) {
            st = MVG_ENOCONV;
            break;
        }
        if (o.progress && o.progress(o.user, r.iterations, x[d])) {
            st = MVG_ECALLBACK;
            break;
        }
        /* alpha = M^-T n_q, lambda_i = -(M^-1)_{d i}, both times the size
         * of constraint i (as if every normal had unit 1-norm) */
        lpm_normal(q, n, d, A, lda, nv);
        for (k = 0; k < m1; k++) {
            mvg_real s = 0;
            for (j = 0; j < m1; j++) s += W[j * w + m1 + k] * nv[j];
            al[k] = s * sc[k];
            lam[k] = -W[d * w + m1 + k] * sc[k];
            if (MVG_M(fabs)(al[k]) > amax) amax = MVG_M(fabs)(al[k]);
        }
        amax *= MVG_R(256.0) * MVG_EPS;
        /* dual ratio test, Harris' two passes: the bound with slack tol,
         * then the largest pivot (the lowest number under Bland) among the
         * ratios within it */
        for (k = 0; k < m1; k++)
            if (al[k] > amax && (lam[k] + o.tol) / al[k] < tmax)
                tmax = (lam[k] + o.tol) / al[k];
        l = -1;
        for (k = 0; k < m1; k++) {
            if (!(al[k] > amax) || lam[k] / al[k] > tmax) continue;
            if (l < 0 || (bland ? act[k] < act[l] : al[k] > al[l])) l = k;
        }
        if (l < 0) {
            st = MVG_ESINGULAR;
            break;
        }
        t = lam[l] / al[l];
        r.iterations++;
        r.bland += bland;
        if (t * worst > MVG_EPS) {
            stall = 0;
        } else {
            stall++;
            r.degenerate++;
        }
        act[l] = q;
        if (!lpm_vertex(n, d, A, lda, act, W, nv, x, sc)) {
            st = MVG_ESINGULAR;
            break;
        }
    }
    /* pi clipped to the box, delta attained there */
    dl = 1;
    for (k = 0; k < d; k++) nv[k] = x[k] < -1 ? -1 : (x[k] > 1 ? 1 : x[k]);
    for (j = 0; j < n; j++) {
        mvg_real s = 0;
        for (k = 0; k < d; k++) s += A[(size_t)j * (size_t)lda + (size_t)k] * nv[k];
        if (s < dl) dl = s;
    }
    for (k = 0; k < d; k++) pi[k] = nv[k];
    *delta = dl;
    mvg_arena_reset(ws, mark);
    r.status = st;
    r.delta = dl;
    if (rep) *rep = r;
    return st;
}

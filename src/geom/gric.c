/* src/geom/gric.c - model selection between F and H by GRIC (Torr 1998),
 * the rotation test of a homography, the pair classifier of issue 16, and
 * the shape (collinear / coplanar) of 3-D point sets. */
#include "mvg/homography.h"
#include "mvg/eig.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include "homography_internal.h"
#include <string.h>

/* ----------------------------------------------------------------- GRIC */

/* Torr (1998): rho(x) = min(x, lambda3 (r - d)), lambda3 = 2. */
static mvg_real gric_rho(mvg_real e2, mvg_real inv_s2, mvg_real cap)
{
    mvg_real x = e2 * inv_s2;
    return x < cap ? x : cap;      /* +Inf and overflow -> cap */
}

static mvg_real gric_penalty(int n, int r, int d, int k)
{
    /* lambda1 d n + lambda2 k, lambda1 = log r, lambda2 = log(r n) */
    return mvg_log((mvg_real)r) * (mvg_real)d * (mvg_real)n +
           mvg_log((mvg_real)r * (mvg_real)n) * (mvg_real)k;
}

static int sigma_ok(mvg_real sigma) { return sigma > 0 && sigma < MVG_REAL_MAX; }

mvg_status mvg_gric(int n, const mvg_real *e2, int r, int d, int k, mvg_real sigma,
                    mvg_real *gric)
{
    mvg_real acc = 0, inv, cap;
    int i;
    if (!e2 || !gric || n < 1 || r < 1 || d < 0 || d > r || k < 0 || !sigma_ok(sigma))
        return MVG_EINVAL;
    for (i = 0; i < n; i++)
        if (!(e2[i] >= 0)) return MVG_EINVAL;      /* NaN or negative */
    inv = 1 / (sigma * sigma);
    cap = 2 * (mvg_real)(r - d);
    for (i = 0; i < n; i++) acc += gric_rho(e2[i], inv, cap);
    *gric = acc + gric_penalty(n, r, d, k);
    return MVG_OK;
}

mvg_status mvg_gric_fh(const mvg_real F[9], const mvg_real H[9], int n, const mvg_real *x1,
                       int ld1, const mvg_real *x2, int ld2, const unsigned char *use,
                       mvg_real sigma, mvg_real *gric_f, mvg_real *gric_h)
{
    mvg_real af = 0, ah = 0, inv;
    int i, m = 0;
    if (!F || !H || !MVG__FINITE(F, 9) || !MVG__FINITE(H, 9) || !sigma_ok(sigma) ||
        mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK || mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    inv = 1 / (sigma * sigma);
    for (i = 0; i < n; i++) {
        const mvg_real *a = x1 + (size_t)i * ld1, *b = x2 + (size_t)i * ld2;
        mvg_real df;
        if (use && !use[i]) continue;
        m++;
        df = mvg__geom_sampson1(F, a, b);
        af += gric_rho(df * df, inv, MVG_R(2.0));           /* r 4, d 3 */
        ah += gric_rho(mvg__geom_hsampson2(H, a, b), inv, MVG_R(4.0));   /* d 2 */
    }
    if (m < 1) return MVG_EINVAL;
    if (gric_f) *gric_f = af + gric_penalty(m, 4, 3, 7);
    if (gric_h) *gric_h = ah + gric_penalty(m, 4, 2, 8);
    return MVG_OK;
}

/* ------------------------------------------------- rotation homography */

/* Hartley normalization of the 2n points of both views together. */
static void pooled_similarity(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                              int ld2, mvg_real T[9])
{
    mvg_real cx = 0, cy = 0, md = 0, s = 1;
    int i, v;
    memset(T, 0, 9 * sizeof(mvg_real));
    T[0] = T[4] = T[8] = 1;
    if (n < 1) return;
    for (v = 0; v < 2; v++)
        for (i = 0; i < n; i++) {
            const mvg_real *p = v ? x2 + (size_t)i * ld2 : x1 + (size_t)i * ld1;
            cx += p[0]; cy += p[1];
        }
    cx /= (mvg_real)(2 * n); cy /= (mvg_real)(2 * n);
    for (v = 0; v < 2; v++)
        for (i = 0; i < n; i++) {
            const mvg_real *p = v ? x2 + (size_t)i * ld2 : x1 + (size_t)i * ld1;
            md += mvg_hypot(p[0] - cx, p[1] - cy);
        }
    md /= (mvg_real)(2 * n);
    if (md > 0 && md < MVG_REAL_MAX) s = MVG_M(sqrt)(MVG_R(2.0)) / md;
    T[0] = T[4] = s;
    T[2] = -s * cx;
    T[5] = -s * cy;
}

static mvg_real frob(const mvg_real A[9])
{
    mvg_real s = 0;
    int i;
    for (i = 0; i < 9; i++) s += A[i] * A[i];
    return MVG_M(sqrt)(s);
}

/* Real roots of the monic cubic l^3 + a l^2 + b l + c (Numerical Recipes
 * 5.6, mvg__geom_cubic_monic), each polished by two Newton steps; returns
 * their count, 1 or 3. */
static int cubic_real_roots(mvg_real a, mvg_real b, mvg_real c, mvg_real z[3])
{
    int nr = mvg__geom_cubic_monic(a, b, c, z), i, k;
    for (i = 0; i < nr; i++)
        for (k = 0; k < 2; k++) {
            mvg_real l = z[i], f = ((l + a) * l + b) * l + c, g = (3 * l + 2 * a) * l + b;
            if (g != 0) z[i] = l - f / g;
        }
    return nr;
}

/* Hn = T Hs T^-1 - I for the pooled normalization T; returns
 * |(Hn - I)^2|_F / |Hn - I|_F^2 through *ratio and |Hn - I|_F. */
static mvg_real elation_measure(const mvg_real Hs[9], int n, const mvg_real *x1, int ld1,
                                const mvg_real *x2, int ld2, mvg_real *ratio)
{
    mvg_real T[9], Ti[9], A[9], D[9], D2[9], nd;
    pooled_similarity(n, x1, ld1, x2, ld2, T);
    mvg__geom_similarity_inverse(T, Ti);
    mvg_mul3(T, Hs, A);
    mvg_mul3(A, Ti, D);
    D[0] -= 1; D[4] -= 1; D[8] -= 1;
    mvg_mul3(D, D, D2);
    nd = frob(D);
    *ratio = nd > 0 ? frob(D2) / (nd * nd) : 0;
    return nd;
}

mvg_status mvg_homography_is_rotation(const mvg_real H[9], int n, const mvg_real *x1,
                                      int ld1, const mvg_real *x2, int ld2, mvg_real tol,
                                      mvg_real elation_tol, int *is_rotation,
                                      mvg_real *trace_gap, mvg_real *eig_dev,
                                      mvg_real *theta)
{
    mvg_real Hs[9], z[3], det, c, t, s, dev = 0, ct, er;
    int i, nr, rot;
    if (!H || !is_rotation || !MVG__FINITE(H, 9) || !(tol >= 0) || !(elation_tol >= 0) ||
        !(tol < MVG_REAL_MAX) || mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK ||
        mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    memcpy(Hs, H, sizeof Hs);
    if (!(mvg__geom_unit(9, Hs) > 0)) return MVG_EDEGENERATE;
    det = mvg_det3(Hs);
    if (!(MVG_M(fabs)(det) > 64 * MVG_EPS * MVG_EPS)) return MVG_EDEGENERATE;
    c = mvg_cbrt(det);
    for (i = 0; i < 9; i++) Hs[i] /= c;               /* det Hs = 1 */
    t = Hs[0] + Hs[4] + Hs[8];
    /* tr Hs^-1 = tr adj Hs: the sum of the principal 2x2 minors */
    s = (Hs[4] * Hs[8] - Hs[5] * Hs[7]) + (Hs[0] * Hs[8] - Hs[2] * Hs[6]) +
        (Hs[0] * Hs[4] - Hs[1] * Hs[3]);
    /* eigenvalues: roots of l^3 - t l^2 + s l - 1 (det Hs = 1) */
    nr = cubic_real_roots(-t, s, -1, z);
    ct = (t - 1) / 2;
    if (nr == 1) {
        /* z[0] > 0 (p(0) = -1); the complex pair has modulus 1/sqrt(z0) */
        mvg_real rho = z[0] > 0 ? 1 / MVG_M(sqrt)(z[0]) : MVG_REAL_MAX;
        dev = MVG_M(fmax)(MVG_M(fabs)(z[0] - 1), MVG_M(fabs)(rho - 1));
        if (rho < MVG_REAL_MAX) ct = (t - z[0]) / (2 * rho);
    } else {
        for (i = 0; i < 3; i++) dev = MVG_M(fmax)(dev, MVG_M(fabs)(MVG_M(fabs)(z[i]) - 1));
    }
    if (ct > 1) ct = 1;
    if (ct < -1) ct = -1;
    rot = dev <= tol;
    if (rot && elation_measure(Hs, n, x1, ld1, x2, ld2, &er) > 8 * MVG_M(sqrt)(MVG_EPS) &&
        er <= elation_tol)
        rot = 0;
    *is_rotation = rot;
    if (trace_gap) *trace_gap = t - s;
    if (eig_dev) *eig_dev = dev;
    if (theta) *theta = mvg_atan2(MVG_M(sqrt)((1 - ct) * (1 + ct)), ct);
    return MVG_OK;
}

/* ------------------------------------------------- pair classification */

void mvg_pair_degeneracy_options_default(mvg_pair_degeneracy_options *o)
{
    if (!o) return;
    o->threshold = 3;
    o->sigma = 1;
    o->rotation_tol = MVG_HOMOGRAPHY_ROTATION_TOL;
    o->elation_tol = MVG_HOMOGRAPHY_ELATION_TOL;
    o->parallax_tol = 2;
    mvg_ransac_options_default(&o->ransac);
}

/* mvg_pair_degeneracy's report under construction and the RANSACs'
 * options, in its arena (pd_plan) instead of its frame: the frame is under
 * the RANSACs' progress callback on the stack's worst chain */
typedef struct pd_tab {
    mvg_pair_degeneracy_report rep;
    mvg_ransac_options ro;
} pd_tab;

/* The allocation plan of mvg_pair_degeneracy (and of its size query): the
 * F, H and union inlier masks (n each), the residuals e (n), its tables
 * (pd_tab), then room for the two RANSACs, run one after the other. */
static mvg_status pd_plan(int n, mvg_arena *ws, unsigned char **mf, unsigned char **mh,
                          unsigned char **mu, mvg_real **e, pd_tab **tab)
{
    mvg_status st;
    *mf = (unsigned char *)mvg_arena_alloc(ws, (size_t)n);
    *mh = (unsigned char *)mvg_arena_alloc(ws, (size_t)n);
    *mu = (unsigned char *)mvg_arena_alloc(ws, (size_t)n);
    *e = mvg_arena_reals(ws, (size_t)n);
    *tab = (pd_tab *)mvg_arena_alloc(ws, sizeof(pd_tab));
    if (!*mf || !*mh || !*mu || !*e || !*tab) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_fundamental_ransac_workspace(n))) != MVG_OK) return st;
    return mvg_arena_need(ws, mvg_homography_ransac_workspace(n));
}

size_t mvg_pair_degeneracy_workspace(int n)
{
    mvg_arena a;
    unsigned char *mf, *mh, *mu;
    mvg_real *e;
    pd_tab *tab;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, pd_plan(n, &a, &mf, &mh, &mu, &e, &tab));
}

/* k-th smallest of v[0..m) (0 <= k < m), v reordered (Hoare's FIND). */
static mvg_real select_kth(mvg_real *v, int m, int k)
{
    int lo = 0, hi = m - 1;
    while (lo < hi) {
        mvg_real piv = v[lo + (hi - lo) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (v[i] < piv) i++;
            while (piv < v[j]) j--;
            if (i <= j) {
                mvg_real tmp = v[i];
                v[i] = v[j]; v[j] = tmp;
                i++; j--;
            }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else break;
    }
    return v[k];
}

static mvg_real median(mvg_real *v, int m)
{
    mvg_real a, b;
    int i;
    if (m < 1) return 0;
    a = select_kth(v, m, m / 2);
    if (m % 2) return a;
    b = v[0];                       /* largest of the lower half */
    for (i = 1; i < m / 2; i++) if (v[i] > b) b = v[i];
    return (a + b) / 2;
}

static int options_ok(const mvg_pair_degeneracy_options *o)
{
    const mvg_ransac_options *r = &o->ransac;
    return o->threshold > 0 && o->threshold < MVG_REAL_MAX && sigma_ok(o->sigma) &&
           o->rotation_tol >= 0 && o->rotation_tol < MVG_REAL_MAX && o->elation_tol >= 0 &&
           o->elation_tol < MVG_REAL_MAX && o->parallax_tol >= 0 &&
           o->parallax_tol < MVG_REAL_MAX && r->max_iter >= 1 && r->confidence > 0 &&
           r->confidence < 1 && r->max_refits >= 0;
}

static void report_clear(mvg_pair_degeneracy_report *r, int n)
{
    memset(r, 0, sizeof *r);
    r->verdict = MVG_PAIR_GENERAL;
    r->n_matches = n;
    r->status_f = r->status_h = MVG_EDEGENERATE;
    r->gric_f = r->gric_h = MVG_REAL_MAX;
}

mvg_status mvg_pair_degeneracy(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                               int ld2, const mvg_pair_degeneracy_options *opt,
                               unsigned char *F_inliers, unsigned char *H_inliers,
                               mvg_pair_degeneracy_report *report, mvg_arena *ws)
{
    mvg_pair_degeneracy_options o;
    mvg_pair_degeneracy_report *rp;
    mvg_ransac_options *ro;
    pd_tab *tab;
    unsigned char *mf, *mh, *mu;
    mvg_real *e;
    size_t mark;
    mvg_status st = MVG_OK;
    int i, m;
    if (opt) o = *opt; else mvg_pair_degeneracy_options_default(&o);
    if (!report || !ws || !options_ok(&o) || mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK ||
        mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    if (n < 8) { report_clear(report, n); return MVG_EDEGENERATE; }
    mark = mvg_arena_mark(ws);
    if ((st = pd_plan(n, ws, &mf, &mh, &mu, &e, &tab)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    rp = &tab->rep;
    ro = &tab->ro;
    report_clear(rp, n);
    memset(mf, 0, (size_t)n);
    memset(mh, 0, (size_t)n);
    *ro = o.ransac;
    ro->threshold = o.threshold;
    rp->status_f = mvg_fundamental_ransac(n, x1, ld1, x2, ld2, ro, rp->F, mf, &rp->ransac_f, ws);
    if (rp->status_f != MVG_OK && rp->status_f != MVG_EDEGENERATE) { st = rp->status_f; goto done; }
    rp->status_h = mvg_homography_ransac(n, x1, ld1, x2, ld2, ro, rp->H, mh, &rp->ransac_h, ws);
    if (rp->status_h != MVG_OK && rp->status_h != MVG_EDEGENERATE) { st = rp->status_h; goto done; }
    if (rp->status_f != MVG_OK) { memset(rp->F, 0, sizeof rp->F); memset(mf, 0, (size_t)n); }
    if (rp->status_h != MVG_OK) { memset(rp->H, 0, sizeof rp->H); memset(mh, 0, (size_t)n); }
    rp->n_inliers_f = rp->status_f == MVG_OK ? rp->ransac_f.n_inliers : 0;
    rp->n_inliers_h = rp->status_h == MVG_OK ? rp->ransac_h.n_inliers : 0;
    if (rp->status_f != MVG_OK && rp->status_h != MVG_OK) {
        st = MVG_EDEGENERATE;
        goto done;
    }
    /* the GRIC set: matches explained by F or by H */
    for (i = 0; i < n; i++) {
        mu[i] = (unsigned char)(mf[i] | mh[i]);
        rp->n_scored += mu[i];
    }
    if (rp->status_f == MVG_OK && rp->status_h == MVG_OK) {
        st = mvg_gric_fh(rp->F, rp->H, n, x1, ld1, x2, ld2, mu, o.sigma, &rp->gric_f,
                         &rp->gric_h);
        if (st != MVG_OK) goto done;
    } else if (rp->status_f == MVG_OK) {
        rp->gric_f = 0;                  /* only F: it wins, gric_h stays MAX */
    } else {
        rp->gric_h = 0;
    }
    /* parallax: median H residual of F's inliers */
    if (rp->status_f == MVG_OK && rp->status_h == MVG_OK) {
        for (i = 0, m = 0; i < n; i++)
            if (mf[i]) {
                mvg_real q = mvg__geom_hsampson2(rp->H, x1 + (size_t)i * ld1, x2 + (size_t)i * ld2);
                e[m++] = q < MVG_REAL_MAX ? MVG_M(sqrt)(q) : MVG_REAL_MAX;
            }
        rp->parallax = median(e, m);
    } else if (rp->status_f == MVG_OK) {
        rp->parallax = MVG_REAL_MAX;
    }
    if (rp->status_h == MVG_OK) {
        int rot = 0, h_wins;
        mvg_status sr = mvg_homography_is_rotation(rp->H, n, x1, ld1, x2, ld2, o.rotation_tol,
                                                   o.elation_tol, &rot, &rp->trace_gap,
                                                   &rp->eig_dev, &rp->theta);
        if (sr != MVG_OK) rot = 0;   /* singular H: not a rotation */
        /* GRIC, and the median-parallax guard for its small-sample misses */
        h_wins = rp->gric_h <= rp->gric_f;
        if (!h_wins && rp->status_f == MVG_OK && rp->parallax <= o.parallax_tol * o.sigma &&
            4 * (rp->n_scored - rp->n_inliers_h) <= rp->n_inliers_f) {
            h_wins = 1;
            rp->by_parallax = 1;
        }
        if (h_wins)
            rp->verdict = rot ? MVG_PAIR_HOMOGRAPHY_ROTATION : MVG_PAIR_HOMOGRAPHY_PLANE;
    }
done:
    if (st == MVG_OK || st == MVG_EDEGENERATE) {
        if (F_inliers) memcpy(F_inliers, mf, (size_t)n);
        if (H_inliers) memcpy(H_inliers, mh, (size_t)n);
        *report = *rp;
    }
    mvg_arena_reset(ws, mark);
    return st;
}

/* ------------------------------------------------- 3-D point set shape */

mvg_status mvg_points_shape(int n, const mvg_real *X, int ld, mvg_real sv[3])
{
    unsigned char buf[1024];
    mvg_arena a;
    mvg_real c[3] = {0, 0, 0}, S[9], w[3];
    mvg_status st;
    int i, j, k;
    if (!sv || ld < 3 || mvg__geom_check_pts(n, 3, X, ld) != MVG_OK) return MVG_EINVAL;
    if (mvg_eig_workspace(3) > sizeof buf) return MVG_ENOMEM;
    memset(S, 0, sizeof S);
    if (n > 0) {
        for (i = 0; i < n; i++)
            for (k = 0; k < 3; k++) c[k] += X[(size_t)i * ld + k];
        for (k = 0; k < 3; k++) c[k] /= (mvg_real)n;
        for (i = 0; i < n; i++) {
            mvg_real d[3];
            for (k = 0; k < 3; k++) d[k] = X[(size_t)i * ld + k] - c[k];
            for (j = 0; j < 3; j++)
                for (k = 0; k <= j; k++) S[3 * j + k] += d[j] * d[k];
        }
    }
    mvg_arena_init(&a, buf, sizeof buf);
    st = mvg_eig_jacobi(3, S, 3, w, NULL, 3, NULL, &a);
    if (st != MVG_OK) return st;
    for (k = 0; k < 3; k++) sv[k] = w[2 - k] > 0 ? MVG_M(sqrt)(w[2 - k]) : 0;
    return MVG_OK;
}

static mvg_status shape_test(int n, const mvg_real *X, int ld, mvg_real tol, int which,
                             int *yes, mvg_real *ratio)
{
    mvg_real sv[3], q;
    mvg_status st;
    if (!yes || !(tol >= 0 && tol <= 1)) return MVG_EINVAL;
    if ((st = mvg_points_shape(n, X, ld, sv)) != MVG_OK) return st;
    q = sv[0] > 0 ? sv[which] / sv[0] : 0;
    *yes = n <= which + 1 || q <= tol;
    if (ratio) *ratio = q;
    return MVG_OK;
}

mvg_status mvg_points_collinear(int n, const mvg_real *X, int ld, mvg_real tol, int *yes,
                                mvg_real *ratio)
{
    return shape_test(n, X, ld, tol, 1, yes, ratio);
}

mvg_status mvg_points_coplanar(int n, const mvg_real *X, int ld, mvg_real tol, int *yes,
                               mvg_real *ratio)
{
    return shape_test(n, X, ld, tol, 2, yes, ratio);
}

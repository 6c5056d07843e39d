/* src/recon/recon_kinf.c - K from the plane at infinity (Hartley §8) and
 * the plane at infinity from affine information (§8.1). */
#include "mvg/recon.h"
#include "mvg/eig.h"
#include "mvg/chol.h"
#include "mvg/mat3.h"
#include "mvg/svd.h"
#include "recon_internal.h"

mvg_status mvg__recon_proj_check(const mvg_projective *pr)
{
    int i, j, k;
    mvg_real nrm = 0, err = 0;
    const mvg_real *P0;
    if (!pr || pr->n_views < 1 || pr->n_points < 0 || !pr->P) return MVG_EINVAL;
    if (pr->n_points > 0 && !pr->X) return MVG_EINVAL;
    if (pr->ref_view < 0 || pr->ref_view >= pr->n_views) return MVG_EINVAL;
    if (!MVG__VIEW_OK(pr, pr->ref_view)) return MVG_EINVAL;
    for (i = 0; i < pr->n_views; i++)
        if (MVG__VIEW_OK(pr, i) && !mvg_all_finite(pr->P + 12 * i, 12)) return MVG_EINVAL;
    for (j = 0; j < pr->n_points; j++)
        if (MVG__POINT_OK(pr, j) && !mvg_all_finite(pr->X + 4 * j, 4)) return MVG_EINVAL;
    P0 = pr->P + 12 * pr->ref_view;
    for (k = 0; k < 12; k++) nrm += P0[k] * P0[k];
    for (i = 0; i < 3; i++)
        for (k = 0; k < 4; k++) {
            mvg_real d = P0[4 * i + k] - (i == k ? P0[0] : 0);
            err += d * d;
        }
    /* (I | 0) up to scale */
    if (!(nrm > 0) || err > MVG_R(1e6) * MVG_EPS * MVG_EPS * nrm) return MVG_EINVAL;
    return MVG_OK;
}

void mvg__plane_left(const mvg_real P[12], const mvg_real v[3], mvg_real Ap[9])
{
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) Ap[3 * r + c] = P[4 * r + c] - P[4 * r + 3] * v[c];
}

int mvg__other_views(const mvg_projective *pr)
{
    int i, n = 0;
    for (i = 0; i < pr->n_views; i++)
        if (i != pr->ref_view && MVG__VIEW_OK(pr, i)) n++;
    return n;
}

void mvg__k_from_params(const mvg_real q[5], mvg_real K[9])
{
    K[0] = q[0]; K[1] = q[1]; K[2] = q[2];
    K[3] = 0; K[4] = q[3]; K[5] = q[4];
    K[6] = 0; K[7] = 0; K[8] = 1;
}

void mvg__k_to_params(const mvg_real K[9], mvg_real q[5])
{
    q[0] = K[0]; q[1] = K[1]; q[2] = K[2]; q[3] = K[4]; q[4] = K[5];
}

/* The allocation plan of one solve of eq. (6) (kinf_pass, three per
 * mvg_recon_k_from_plane, one after another, so also the plan of the
 * routine and of its size query): X^T X and its eigenvectors V (6 x 6),
 * the eigenvalues w (6), then room for the Jacobi eigen-decomposition. */
static mvg_status kinf_plan(mvg_arena *ws, mvg_real **XtX, mvg_real **V, mvg_real **w)
{
    *XtX = mvg_arena_reals(ws, 36);
    *V = mvg_arena_reals(ws, 36);
    *w = mvg_arena_reals(ws, 6);
    if (!*XtX || !*V || !*w) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_eig_workspace(6));
}

size_t mvg_recon_k_from_plane_workspace(int n_views)
{
    mvg_arena a;
    mvg_real *XtX, *V, *w;
    if (n_views < 1) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, kinf_plan(&a, &XtX, &V, &w));
}

/* index pairs of the six independent entries (a b c d e f) of C */
static const int kinf_r[6] = {0, 0, 0, 1, 1, 2};
static const int kinf_c[6] = {0, 1, 2, 1, 2, 2};

/* One solve of eq. (6) in the frame conjugated by T (B'' = T B T^-1, so
 * C'' = T C T^T; T = NULL: identity).  C (out) in that frame, scaled to
 * unit norm with a positive trace. */
static mvg_status kinf_pass(const mvg_projective *pr, const mvg_real v[3], const mvg_real *T,
                            const mvg_real *Ti, mvg_real C[9], mvg_recon_kinf_info *inf,
                            mvg_arena *ws)
{
    mvg_real *XtX, *V, *w;
    size_t mark;
    int i, k, l, r, n_used = 0;
    mvg_status st;

    mark = mvg_arena_mark(ws);
    if ((st = kinf_plan(ws, &XtX, &V, &w)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    for (k = 0; k < 36; k++) XtX[k] = 0;

    for (i = 0; i < pr->n_views; i++) {
        mvg_real B[9], G[9], Xi[54], d, alpha;
        if (i == pr->ref_view || !MVG__VIEW_OK(pr, i)) continue;
        mvg__plane_left(pr->P + 12 * i, v, B);   /* A_i (I + t_i v^T), §8 */
        if (T) {
            mvg_mul3(T, B, G);
            mvg_mul3(G, Ti, B);
        }
        d = mvg_det3(B);
        if (!isfinite(d) || d == 0) {
            mvg_arena_reset(ws, mark);
            return MVG_ESINGULAR;
        }
        alpha = MVG_R(1.0) / mvg_cbrt(d);     /* det B_i = 1 */
        for (k = 0; k < 9; k++) B[k] *= alpha;
        if (mvg_inv3(B, G) != MVG_OK) {
            mvg_arena_reset(ws, mark);
            return MVG_ESINGULAR;
        }
        mvg_transpose3(G, G);                    /* B_i^-T */
        /* column k of X_i = vec(E_k B^-T - B E_k), eq. (6) */
        for (k = 0; k < 6; k++) {
            mvg_real E[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, EG[9], BE[9];
            E[3 * kinf_r[k] + kinf_c[k]] = 1;
            E[3 * kinf_c[k] + kinf_r[k]] = 1;
            mvg_mul3(E, G, EG);
            mvg_mul3(B, E, BE);
            for (r = 0; r < 9; r++) Xi[6 * r + k] = EG[r] - BE[r];
        }
        for (k = 0; k < 6; k++)
            for (l = 0; l < 6; l++) {
                mvg_real s = 0;
                for (r = 0; r < 9; r++) s += Xi[6 * r + k] * Xi[6 * r + l];
                XtX[6 * k + l] += s;
            }
        n_used++;
    }

    st = mvg_eig_jacobi(6, XtX, 6, w, V, 6, NULL, ws);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* least eigenvector (ascending order: column 0) */
    for (k = 0; k < 6; k++) {
        C[3 * kinf_r[k] + kinf_c[k]] = V[6 * k];
        C[3 * kinf_c[k] + kinf_r[k]] = V[6 * k];
    }
    if (C[0] + C[4] + C[8] < 0)
        for (k = 0; k < 9; k++) C[k] = -C[k];
    for (k = 0; k < 6; k++) inf->eig[k] = w[k];
    inf->null_ratio = w[1] > 0 ? w[0] / w[1] : MVG_R(1.0);
    if (inf->null_ratio < 0) inf->null_ratio = 0;
    inf->n_used = n_used;
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

/* K (K33 = 1) with C = K K^T, or MVG_ENOTPD */
static mvg_status kinf_chol(const mvg_real C[9], mvg_real K[9])
{
    mvg_real Kc[9];
    int k;
    mvg_status st = mvg_chol_upper(3, C, 3, Kc, 3);
    if (st == MVG_ENOTPD || st == MVG_ESINGULAR) return MVG_ENOTPD;
    if (st != MVG_OK) return st;
    if (!(Kc[8] > 0)) return MVG_ENOTPD;
    for (k = 0; k < 9; k++) K[k] = Kc[k] / Kc[8];
    K[3] = K[6] = K[7] = 0;
    K[8] = 1;
    return MVG_OK;
}

mvg_status mvg_recon_k_from_plane(const mvg_projective *pr, const mvg_real v[3],
                                  mvg_real K[9], mvg_recon_kinf_info *info,
                                  mvg_arena *ws)
{
    mvg_recon_kinf_info inf;
    mvg_real C[9], K1[9], K1i[9], K2[9], Kr[9];
    int i, k;
    mvg_status st;

    if (!pr || !v || !K || !ws) return MVG_EINVAL;
    st = mvg__recon_proj_check(pr);
    if (st != MVG_OK) return st;
    if (!mvg_all_finite(v, 3)) return MVG_EINVAL;
    if (mvg__other_views(pr) < 2) return MVG_EDEGENERATE;
    /* the plan of the passes, checked before anything is written */
    st = mvg_arena_need(ws, mvg_recon_k_from_plane_workspace(pr->n_views));
    if (st != MVG_OK) return st;

    /* pass 1 in a balanced frame T0 = diag(1/s, 1/s, 1): s^2 is the ratio
     * of the magnitudes of the (0..1, 2) and (2, 0..1) entries of the B_i
     * (about k^2 in pixel units, where K B K^-1 is a rotation) */
    {
        mvg_real num = 0, den = 0, sc = 1, T0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T0i[9], K1n[9];
        for (i = 0; i < pr->n_views; i++) {
            mvg_real B[9], d, al;
            if (i == pr->ref_view || !MVG__VIEW_OK(pr, i)) continue;
            mvg__plane_left(pr->P + 12 * i, v, B);
            d = mvg_det3(B);
            if (!isfinite(d) || d == 0) return MVG_ESINGULAR;
            al = MVG_R(1.0) / mvg_cbrt(d);
            num += MVG_M(fabs)(al) * (MVG_M(fabs)(B[2]) + MVG_M(fabs)(B[5]));
            den += MVG_M(fabs)(al) * (MVG_M(fabs)(B[6]) + MVG_M(fabs)(B[7]));
        }
        if (num > 0 && den > 0 && isfinite(num / den)) sc = MVG_M(sqrt)(MVG_M(sqrt)(num / den));
        T0[0] = T0[4] = 1 / sc;
        for (k = 0; k < 9; k++) T0i[k] = 0;
        T0i[0] = T0i[4] = sc;
        T0i[8] = 1;
        st = kinf_pass(pr, v, T0, T0i, C, &inf, ws);
        if (st != MVG_OK) return st;
        st = kinf_chol(C, K1n);
        if (st == MVG_ENOTPD && sc != 1) {
            /* ill-conditioned systems (near-critical motions) answer
             * differently in different frames: try the given one */
            mvg_recon_kinf_info inf1;
            mvg_real C1[9];
            mvg_status s1 = kinf_pass(pr, v, NULL, NULL, C1, &inf1, ws);
            if (s1 == MVG_OK && kinf_chol(C1, K1n) == MVG_OK) {
                sc = 1;
                T0i[0] = T0i[4] = 1;
                inf = inf1;
                st = MVG_OK;
            }
        }
        if (st != MVG_OK) {
            /* report C in the given frame: T0^-1 C T0^-T */
            for (k = 0; k < 9; k++) {
                int r = k / 3, c = k % 3;
                inf.C[k] = C[k] * (r < 2 ? sc : 1) * (c < 2 ? sc : 1);
            }
            for (k = 0; k < 9; k++) inf.C[k] = C[8] != 0 ? inf.C[k] / C[8] : inf.C[k];
            if (info && st == MVG_ENOTPD) *info = inf;
            return st;
        }
        mvg_mul3(T0i, K1n, K1);
        for (k = 0; k < 9; k++) K1[k] /= K1[8];
    }
    /* pass 2 conjugated by K1^-1, where B_i ~ R_i and C ~ I: the same
     * equations, well scaled whatever the pixel units (matters in float) */
    if (mvg_inv3(K1, K1i) == MVG_OK &&
        kinf_pass(pr, v, K1i, K1, C, &inf, ws) == MVG_OK && kinf_chol(C, K2) == MVG_OK) {
        mvg_mul3(K1, K2, Kr);
        for (k = 0; k < 9; k++) Kr[k] /= Kr[8];
        Kr[3] = Kr[6] = Kr[7] = 0;
        Kr[8] = 1;
    } else {
        for (k = 0; k < 9; k++) Kr[k] = K1[k];
    }
    /* C = K K^T of the result, C33 = 1 */
    for (k = 0; k < 9; k++) {
        int r = k / 3, c = k % 3;
        inf.C[k] = Kr[3 * r] * Kr[3 * c] + Kr[3 * r + 1] * Kr[3 * c + 1] + Kr[3 * r + 2] * Kr[3 * c + 2];
    }
    for (k = 0; k < 9; k++) K[k] = Kr[k];
    if (info) *info = inf;
    return MVG_OK;
}

/* ------------------------------------------------------------ §8.1 */

/* The allocation plan of mvg_recon_vanishing_parallel (and of
 * mvg_recon_affine_workspace): the 4 x 4 system M and its right vectors V,
 * then room for the SVD. */
static mvg_status vp_plan(mvg_arena *ws, mvg_real **M, mvg_real **V)
{
    *M = mvg_arena_reals(ws, 16);
    *V = mvg_arena_reals(ws, 16);
    if (!*M || !*V) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_svd_workspace(4, 4, 0));
}

size_t mvg_recon_affine_workspace(void)
{
    mvg_arena a;
    mvg_real *M, *V;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, vp_plan(&a, &M, &V));
}

static mvg_real aff_norm4(const mvg_real x[4])
{
    return MVG_M(sqrt)(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
}

mvg_status mvg_recon_vanishing_parallel(const mvg_real a0[4], const mvg_real a1[4],
                                        const mvg_real b0[4], const mvg_real b1[4],
                                        mvg_real X[4], mvg_arena *ws)
{
    mvg_real *M, *V, s[4], n[4], Y[4], ny;
    const mvg_real *pts[4];
    size_t mark;
    int r, k;
    mvg_status st;
    if (!a0 || !a1 || !b0 || !b1 || !X || !ws) return MVG_EINVAL;
    pts[0] = a0; pts[1] = a1; pts[2] = b0; pts[3] = b1;
    for (k = 0; k < 4; k++) {
        if (!mvg_all_finite(pts[k], 4)) return MVG_EINVAL;
        n[k] = aff_norm4(pts[k]);
        if (!(n[k] > 0)) return MVG_EDEGENERATE;
    }
    mark = mvg_arena_mark(ws);
    if ((st = vp_plan(ws, &M, &V)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* alpha a0 + beta a1 = gamma b0 + delta b1: the columns are the unit
     * points; the right singular vector of the least singular value gives
     * the (least-squares) meeting point of the two lines */
    for (r = 0; r < 4; r++)
        for (k = 0; k < 4; k++) M[4 * r + k] = (k < 2 ? 1 : -1) * pts[k][r] / n[k];
    st = mvg_svd(4, 4, M, 4, s, NULL, 4, V, 4, 0, ws);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    for (r = 0; r < 4; r++) Y[r] = V[4 * 0 + 3] * a0[r] / n[0] + V[4 * 1 + 3] * a1[r] / n[1];
    mvg_arena_reset(ws, mark);
    /* coincident lines (or a line given by one point twice): a second null
     * direction */
    if (s[2] <= MVG_R(1e3) * MVG_EPS * s[0]) return MVG_EDEGENERATE;
    ny = aff_norm4(Y);
    if (!(ny > 0)) return MVG_EDEGENERATE;
    for (r = 0; r < 4; r++) X[r] = Y[r] / ny;
    return MVG_OK;
}

mvg_status mvg_recon_vanishing_ratio(const mvg_real o[4], const mvg_real a[4],
                                     const mvg_real b[4], mvg_real ra, mvg_real rb,
                                     mvg_real X[4])
{
    /* a ~ alpha o + beta b (least squares in the 2-D span of o and b); the
     * projective parameter mu = beta / alpha of A and the scene positions
     * 0, ra, rb, infinity of O, A, B, I give (by the cross ratio)
     * I ~ ra alpha o - beta (rb - ra) b. */
    mvg_real oo = 0, ob = 0, bb = 0, ao = 0, ab = 0, det, alpha, beta, res = 0, an = 0, n;
    mvg_real Y[4];
    int k;
    if (!o || !a || !b || !X) return MVG_EINVAL;
    if (!mvg_all_finite(o, 4) || !mvg_all_finite(a, 4) || !mvg_all_finite(b, 4) ||
        !isfinite(ra) || !isfinite(rb) || ra <= 0 || rb <= 0 || ra == rb)
        return MVG_EINVAL;
    for (k = 0; k < 4; k++) {
        oo += o[k] * o[k]; ob += o[k] * b[k]; bb += b[k] * b[k];
        ao += a[k] * o[k]; ab += a[k] * b[k]; an += a[k] * a[k];
    }
    det = oo * bb - ob * ob;
    if (!(det > MVG_R(1e3) * MVG_EPS * oo * bb)) return MVG_EDEGENERATE;
    alpha = (ao * bb - ab * ob) / det;
    beta = (ab * oo - ao * ob) / det;
    for (k = 0; k < 4; k++) {
        mvg_real d = a[k] - alpha * o[k] - beta * b[k];
        res += d * d;
    }
    if (res > MVG_R(1e-12) * an + MVG_EPS * an) return MVG_EDEGENERATE;   /* not collinear */
    if (alpha == 0 || beta == 0) return MVG_EDEGENERATE;                  /* a = o or b */
    for (k = 0; k < 4; k++) Y[k] = ra * alpha * o[k] - beta * (rb - ra) * b[k];
    n = aff_norm4(Y);
    if (!(n > 0)) return MVG_EDEGENERATE;
    for (k = 0; k < 4; k++) X[k] = Y[k] / n;
    return MVG_OK;
}

/* The allocation plan of mvg_recon_plane_from_points (and of its size
 * query): the unit points M (n x 4), then room for the null vector and the
 * rank test's SVD, one after the other. */
static mvg_status pfp_plan(int n, mvg_arena *ws, mvg_real **M)
{
    mvg_status st;
    *M = mvg_arena_reals(ws, mvg_size_mul((size_t)n, 4));
    if (!*M) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_null_vector_workspace(n, 4))) != MVG_OK) return st;
    return mvg_arena_need(ws, mvg_svd_workspace(n, 4, 0));
}

size_t mvg_recon_plane_from_points_workspace(int n)
{
    mvg_arena a;
    mvg_real *M;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, pfp_plan(n, &a, &M));
}

mvg_status mvg_recon_plane_from_points(int n, const mvg_real *Y, mvg_real v[3],
                                       mvg_arena *ws)
{
    mvg_real *M, pi[4], smin, ratio, sv[4];
    size_t mark;
    int j, k;
    mvg_status st;
    if (n < 3 || !Y || !v || !ws) return n < 3 && n >= 0 && Y && v && ws ? MVG_EDEGENERATE
                                                                          : MVG_EINVAL;
    if (!mvg_all_finite(Y, (size_t)n * 4)) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if ((st = pfp_plan(n, ws, &M)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    for (j = 0; j < n; j++) {
        mvg_real nn = aff_norm4(Y + 4 * j);
        if (!(nn > 0)) {
            mvg_arena_reset(ws, mark);
            return MVG_EDEGENERATE;
        }
        for (k = 0; k < 4; k++) M[4 * j + k] = Y[4 * j + k] / nn;
    }
    st = mvg_null_vector(n, 4, M, 4, pi, &smin, &ratio, ws);
    /* rank 3 needed: a second null direction means collinear points */
    if (st == MVG_OK) st = mvg_svd(n, 4, M, 4, sv, NULL, 4, NULL, 4, 0, ws);
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK) return st;
    if (!(sv[2] > MVG_R(1e3) * MVG_EPS * sv[0])) return MVG_EDEGENERATE;
    if (MVG_M(fabs)(pi[3]) <= MVG_R(1e3) * MVG_EPS) return MVG_EDEGENERATE;
    for (k = 0; k < 3; k++) v[k] = pi[k] / pi[3];
    return MVG_OK;
}

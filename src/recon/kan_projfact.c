/* src/recon/kan_projfact.c - projective reconstruction by factorization,
 * Kanatani §4.5 and Appendix B: primal (B.1, Mahamud-Hebert) and dual
 * (B.2, Heyden et al.) methods. */
#include "mvg/projfact.h"
#include "mvg/eig.h"
#include "mvg/svd.h"
#include "mvg/mat3.h"
#include "mvg/normalize.h"
#include <string.h>


void mvg_projfact_options_default(mvg_projfact_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->method = MVG_PROJFACT_PRIMAL;
    /* Not a rounding tolerance: on noisy data the residual keeps creeping
     * down by 1e-6..1e-5 relative per iteration for thousands of iterations (the
     * depths drift slowly, Remark 27: convergence "very slow in general")
     * while the reprojection error no longer changes; exact data reach
     * the rounding level first (MVG_PROJFACT_CONV_EXACT). */
    o->tol = MVG_R(1e-4);
    o->max_iter = 1000;
    o->ref_view = -1;
    o->progress = NULL;
    o->progress_user = NULL;
}

/* Scratch of one run (all taken from the arena up front). */
typedef struct pf_work {
    int m, n, p, ld;          /* views, points, min(3m, n), ld of W (= n)   */
    mvg_real *xh;             /* [3 m n] unit x_ka / |x_ka|, (k n + a) 3 + c */
    mvg_real *W;              /* [3m x n] (43): W(3k+c, a) = xi_ka xh_ka,c    */
    mvg_real *tn;             /* [3 m] per view (s, cx, cy): x' = s (x - c)   */
    mvg_real *sv;             /* [p] singular values of W                     */
    mvg_real *U;              /* [3m x p] left singular vectors               */
    mvg_real *V4;             /* [n x 4] leading right singular vectors       */
    mvg_real *xi;             /* [max(m, n)] eigenvector (94)                 */
    mvg_real *G;              /* [m x 4] (primal) rows x_ka . p_ik / |x_ka|   */
    mvg_real *Pw;             /* [12 m] cameras, input coordinates            */
    mvg_real *Xw;             /* [4 n] points                                 */
} pf_work;

/* The allocation plan of mvg_projfact_raw (and of mvg_projfact_workspace):
 * the blocks of pf_work in its order, then room for the SVD of W (42) and
 * the eigenvector of the update ((94): 4 x 4 primal, 12 x 12 dual), one
 * after the other. */
static mvg_status pf_plan(pf_work *w, int m, int n, mvg_projfact_method method,
                          mvg_arena *ws)
{
    size_t mn = mvg_size_mul((size_t)m, (size_t)n), m3 = 3 * (size_t)m;
    mvg_status st;
    w->m = m;
    w->n = n;
    w->ld = n;
    w->p = 3 * m < n ? 3 * m : n;
    w->xh = mvg_arena_reals(ws, mvg_size_mul(3, mn));
    w->W = mvg_arena_reals(ws, mvg_size_mul(3, mn));
    w->tn = mvg_arena_reals(ws, m3);
    w->sv = mvg_arena_reals(ws, (size_t)w->p);
    w->U = mvg_arena_reals(ws, mvg_size_mul(m3, (size_t)w->p));
    w->V4 = mvg_arena_reals(ws, mvg_size_mul(4, (size_t)n));
    w->xi = mvg_arena_reals(ws, (size_t)(m > n ? m : n));
    w->G = mvg_arena_reals(ws, mvg_size_mul(4, (size_t)m));
    w->Pw = mvg_arena_reals(ws, mvg_size_mul(12, (size_t)m));
    w->Xw = mvg_arena_reals(ws, mvg_size_mul(4, (size_t)n));
    if (!w->xh || !w->W || !w->tn || !w->sv || !w->U || !w->V4 || !w->xi || !w->G || !w->Pw ||
        !w->Xw)
        return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_svd_workspace(3 * m, n, 0))) != MVG_OK) return st;
    return mvg_arena_need(ws, mvg_eig_workspace(method == MVG_PROJFACT_PRIMAL ? 4 : 12));
}

size_t mvg_projfact_workspace(int m, int n, mvg_projfact_method method)
{
    mvg_arena a;
    pf_work w;
    if (m < 2 || n < 5) return MVG_WS_INVALID;
    if (method != MVG_PROJFACT_PRIMAL && method != MVG_PROJFACT_DUAL) return MVG_WS_INVALID;
    if ((size_t)m > (size_t)INT32_MAX / 3 || (size_t)n > (size_t)INT32_MAX / 2)
        return MVG_WS_INVALID;                    /* as mvg_projfact_raw */
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, pf_plan(&w, m, n, method, &a));
}

/* Normalize each view (centroid 0, mean distance sqrt 2: the f0 scaling of
 * Kanatani §2), store x_ka / |x_ka| and start from z_ka = 1 (Remark 23)
 * with the scale normalization (93) (primal: unit columns) or (101) (dual:
 * unit row triple per view).  Returns MVG_EDEGENERATE for a view whose
 * points coincide. */
static mvg_status pf_init(pf_work *w, const mvg_real *xy, int ld, mvg_projfact_method method)
{
    int m = w->m, n = w->n, k, a, c;
    for (k = 0; k < m; k++) {
        mvg_real T[9], s;
        if (mvg_normalize_2d(n, xy + (size_t)k * (size_t)ld, 2, T) != MVG_OK)
            return MVG_EDEGENERATE;
        s = T[0];
        w->tn[3 * k] = s;
        w->tn[3 * k + 1] = -T[2] / s;
        w->tn[3 * k + 2] = -T[5] / s;
        for (a = 0; a < n; a++) {
            const mvg_real *u = xy + (size_t)k * (size_t)ld + 2 * (size_t)a;
            mvg_real *h = w->xh + ((size_t)k * (size_t)n + (size_t)a) * 3, nr;
            h[0] = s * (u[0] - w->tn[3 * k + 1]);
            h[1] = s * (u[1] - w->tn[3 * k + 2]);
            h[2] = 1;
            nr = mvg_norm3(h);
            for (c = 0; c < 3; c++) h[c] /= nr;
            /* xi_ka = |x_ka| z_ka (94) with z = 1, normalized below */
            for (c = 0; c < 3; c++) w->W[(size_t)(3 * k + c) * (size_t)n + (size_t)a] = nr * h[c];
        }
    }
    if (method == MVG_PROJFACT_PRIMAL) {
        for (a = 0; a < n; a++) {            /* |u_a| = 1 (93) */
            mvg_real s2 = 0, q;
            for (k = 0; k < 3 * m; k++) {
                q = w->W[(size_t)k * (size_t)n + (size_t)a];
                s2 += q * q;
            }
            s2 = 1 / MVG_M(sqrt)(s2);
            for (k = 0; k < 3 * m; k++) w->W[(size_t)k * (size_t)n + (size_t)a] *= s2;
        }
    } else {
        for (k = 0; k < m; k++) {            /* sum_i |v_k^(i)|^2 = 1 (101) */
            mvg_real s2 = 0, *row = w->W + (size_t)(3 * k) * (size_t)n;
            size_t i;
            for (i = 0; i < 3 * (size_t)n; i++) s2 += row[i] * row[i];
            s2 = 1 / MVG_M(sqrt)(s2);
            for (i = 0; i < 3 * (size_t)n; i++) row[i] *= s2;
        }
    }
    return MVG_OK;
}

/* Leading unit eigenvector y (dim d) of the symmetric d x d matrix S. */
static mvg_status top_eig(int d, const mvg_real *S, mvg_real *y, mvg_arena *ws)
{
    mvg_real ev[12], V[144];
    int i;
    mvg_status st = mvg_eig_jacobi(d, S, d, ev, V, d, NULL, ws);
    if (st != MVG_OK) return st;
    for (i = 0; i < d; i++) y[i] = V[i * d + d - 1];
    return MVG_OK;
}

/* xi <- xi / |xi| with sum xi >= 0 ((97), (107)); 0 if xi = 0. */
static int unit_signed(int len, mvg_real *xi)
{
    mvg_real s2 = 0, sum = 0;
    int i;
    for (i = 0; i < len; i++) {
        s2 += xi[i] * xi[i];
        sum += xi[i];
    }
    if (!(s2 > 0)) return 0;
    s2 = MVG_M(sqrt)(s2);
    if (sum < 0) s2 = -s2;
    for (i = 0; i < len; i++) xi[i] /= s2;
    return 1;
}

/* B.1 step 4: for each point, xi_a = the leading eigenvector of
 * A^a = G G^T (96), G_ki = (x_ka, p_ik) / |x_ka| (M x 4), taken as G y
 * with y the leading eigenvector of the 4 x 4 G^T G; then u_a = (xi_ka
 * x_ka / |x_ka|)_k (94), a unit vector. */
static mvg_status primal_update(pf_work *w, mvg_arena *ws)
{
    int m = w->m, n = w->n, p = w->p, k, a, c, i, j;
    for (a = 0; a < n; a++) {
        mvg_real S[16], y[4];
        mvg_status st;
        for (k = 0; k < m; k++) {
            const mvg_real *h = w->xh + ((size_t)k * (size_t)n + (size_t)a) * 3;
            for (i = 0; i < 4; i++) {
                mvg_real g = 0;
                for (c = 0; c < 3; c++) g += h[c] * w->U[(size_t)(3 * k + c) * (size_t)p + i];
                w->G[4 * k + i] = g;
            }
        }
        for (i = 0; i < 4; i++)
            for (j = 0; j <= i; j++) {
                mvg_real s = 0;
                for (k = 0; k < m; k++) s += w->G[4 * k + i] * w->G[4 * k + j];
                S[4 * i + j] = S[4 * j + i] = s;
            }
        st = top_eig(4, S, y, ws);
        if (st != MVG_OK) return st;
        for (k = 0; k < m; k++) {
            mvg_real s = 0;
            for (i = 0; i < 4; i++) s += w->G[4 * k + i] * y[i];
            w->xi[k] = s;
        }
        if (!unit_signed(m, w->xi)) continue;   /* orthogonal to L: keep */
        for (k = 0; k < m; k++) {
            const mvg_real *h = w->xh + ((size_t)k * (size_t)n + (size_t)a) * 3;
            for (c = 0; c < 3; c++)
                w->W[(size_t)(3 * k + c) * (size_t)n + (size_t)a] = w->xi[k] * h[c];
        }
    }
    return MVG_OK;
}

/* V4 = orth(W^T U4 diag(1/sigma)): the leading right singular vectors of
 * W (the basis q_1..q_4 of L*, B.2), by two passes of modified
 * Gram-Schmidt. */
static void right_vectors(pf_work *w)
{
    int m3 = 3 * w->m, n = w->n, p = w->p, a, r, i, j, pass;
    for (a = 0; a < n; a++)
        for (i = 0; i < 4; i++) {
            mvg_real s = 0;
            for (r = 0; r < m3; r++) s += w->W[(size_t)r * (size_t)n + (size_t)a] * w->U[(size_t)r * (size_t)p + i];
            w->V4[4 * (size_t)a + i] = s / w->sv[i];
        }
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i < 4; i++) {
            mvg_real nr = 0;
            for (j = 0; j < i; j++) {
                mvg_real d = 0;
                for (a = 0; a < n; a++) d += w->V4[4 * (size_t)a + i] * w->V4[4 * (size_t)a + j];
                for (a = 0; a < n; a++) w->V4[4 * (size_t)a + i] -= d * w->V4[4 * (size_t)a + j];
            }
            for (a = 0; a < n; a++) nr += w->V4[4 * (size_t)a + i] * w->V4[4 * (size_t)a + i];
            nr = MVG_M(sqrt)(nr);
            for (a = 0; a < n; a++) w->V4[4 * (size_t)a + i] /= nr;
        }
}

/* B.2 step 4: for each view, xi_k = the leading eigenvector of the N x N
 * B^k (106), B_ab = (q_a, q_b)(x_ka, x_kb) / (|x_ka| |x_kb|).  B^k = H H^T
 * with H_a,(4c+i) = xh_ka,c q_a,i (N x 12), so xi_k = H y with y the
 * leading eigenvector of the 12 x 12 H^T H: O(144 N), rank <= 12. */
static mvg_status dual_update(pf_work *w, mvg_arena *ws)
{
    int m = w->m, n = w->n, k, a, c, i, j;
    for (k = 0; k < m; k++) {
        mvg_real S[144], y[12];
        mvg_status st;
        memset(S, 0, sizeof S);
        for (a = 0; a < n; a++) {
            const mvg_real *h = w->xh + ((size_t)k * (size_t)n + (size_t)a) * 3;
            const mvg_real *q = w->V4 + 4 * (size_t)a;
            mvg_real hr[12];
            for (c = 0; c < 3; c++)
                for (i = 0; i < 4; i++) hr[4 * c + i] = h[c] * q[i];
            for (i = 0; i < 12; i++)
                for (j = 0; j <= i; j++) S[12 * i + j] += hr[i] * hr[j];
        }
        st = top_eig(12, S, y, ws);   /* reads the lower triangle */
        if (st != MVG_OK) return st;
        for (a = 0; a < n; a++) {
            const mvg_real *h = w->xh + ((size_t)k * (size_t)n + (size_t)a) * 3;
            const mvg_real *q = w->V4 + 4 * (size_t)a;
            mvg_real s = 0;
            for (c = 0; c < 3; c++)
                for (i = 0; i < 4; i++) s += h[c] * q[i] * y[4 * c + i];
            w->xi[a] = s;
        }
        if (!unit_signed(n, w->xi)) continue;
        for (a = 0; a < n; a++) {
            const mvg_real *h = w->xh + ((size_t)k * (size_t)n + (size_t)a) * 3;
            for (c = 0; c < 3; c++)
                w->W[(size_t)(3 * k + c) * (size_t)n + (size_t)a] = w->xi[a] * h[c];
        }
    }
    return MVG_OK;
}

static void scale_unit(int len, mvg_real *v)
{
    mvg_real s2 = 0, amax = 0;
    int i, e = 0;
    /* by the largest entry first (an exact power of two), so the sum of
     * squares neither overflows nor underflows for any finite v */
    for (i = 0; i < len; i++)
        if (MVG_M(fabs)(v[i]) > amax) amax = MVG_M(fabs)(v[i]);
    if (!(amax > 0) || !(amax <= MVG_REAL_MAX)) return;
    (void)mvg_frexp(amax, &e);
    for (i = 0; i < len; i++) v[i] = mvg_ldexp(v[i], -e);
    for (i = 0; i < len; i++) s2 += v[i] * v[i];
    s2 = MVG_M(sqrt)(s2);
    for (i = 0; i < len; i++) v[i] /= s2;
}

/* Steps 6-7: P, X from the last fit ((98)-(99) primal, (108)-(109) dual),
 * in the normalized image coordinates of each view (P'_k; pf_denormalize
 * takes them to input coordinates after the reframe). */
static void pf_extract(pf_work *w, mvg_projfact_method method)
{
    int m = w->m, n = w->n, p = w->p, k, a, c, i, r;
    for (k = 0; k < m; k++) {
        mvg_real *P = w->Pw + 12 * k;
        for (c = 0; c < 3; c++)
            for (i = 0; i < 4; i++) {
                const mvg_real *row = w->W + (size_t)(3 * k + c) * (size_t)n;
                mvg_real v = 0;
                if (method == MVG_PROJFACT_PRIMAL) {
                    v = w->U[(size_t)(3 * k + c) * (size_t)p + i];      /* (99) */
                } else {
                    for (a = 0; a < n; a++) v += row[a] * w->V4[4 * (size_t)a + i]; /* (109) */
                }
                P[4 * c + i] = v;
            }
        scale_unit(12, P);
    }
    for (a = 0; a < n; a++) {
        mvg_real *X = w->Xw + 4 * (size_t)a;
        for (i = 0; i < 4; i++) {
            mvg_real v = 0;
            if (method == MVG_PROJFACT_PRIMAL) {
                for (r = 0; r < 3 * m; r++)      /* (98) */
                    v += w->U[(size_t)r * (size_t)p + i] * w->W[(size_t)r * (size_t)n + (size_t)a];
            } else {
                v = w->V4[4 * (size_t)a + i];   /* (108) */
            }
            X[i] = v;
        }
        scale_unit(4, X);
    }
}

/* Cameras back to input coordinates, P_k = T_k^-1 P'_k D, unit norms; with
 * a reference view r (ref >= 0) the frame is changed once more by
 * D = diag(T_r, 1), X <- D^-1 X, so that P_r = T_r^-1 (I | 0) D = (I | 0)
 * exactly.  The reframe itself (pf_reframe) ran on the normalized P'_r,
 * which is balanced whatever the image units or origin; a pixel-unit
 * camera of images ~2^40 or shifted by 1e9 has rows some 2^40 apart, and
 * its (P P^T)^-1 is singular to working precision (issue 19 item 2). */
static void pf_denormalize(pf_work *w, int ref)
{
    int m = w->m, n = w->n, k, i, a;
    mvg_real sr = ref >= 0 ? w->tn[3 * ref] : 1, cxr = ref >= 0 ? w->tn[3 * ref + 1] : 0;
    mvg_real cyr = ref >= 0 ? w->tn[3 * ref + 2] : 0;
    for (k = 0; k < m; k++) {
        mvg_real *P = w->Pw + 12 * k, s = w->tn[3 * k], cx = w->tn[3 * k + 1];
        mvg_real cy = w->tn[3 * k + 2];
        for (i = 0; i < 4; i++) {   /* T^-1 = [1/s 0 cx; 0 1/s cy; 0 0 1] */
            P[i] = P[i] / s + cx * P[8 + i];
            P[4 + i] = P[4 + i] / s + cy * P[8 + i];
        }
        if (ref >= 0)
            for (i = 0; i < 3; i++) {   /* P D: D = diag(T_r, 1), T_r = [sr 0 -sr cxr; ...] */
                mvg_real *row = P + 4 * i, p0 = row[0], p1 = row[1];
                row[2] = row[2] - sr * (cxr * p0 + cyr * p1);
                row[0] = sr * p0;
                row[1] = sr * p1;
            }
        scale_unit(12, P);
        if (k == ref)
            for (i = 0; i < 12; i++) P[i] = (i % 5 == 0) ? 1 : 0;   /* exactly (I | 0) */
    }
    if (ref >= 0)
        for (a = 0; a < n; a++) {   /* X <- D^-1 X, T_r^-1 on the first three */
            mvg_real *X = w->Xw + 4 * (size_t)a, x0 = X[0], x1 = X[1];
            X[0] = x0 / sr + cxr * X[2];
            X[1] = x1 / sr + cyr * X[2];
            scale_unit(4, X);
        }
}

/* Change the frame so view r's camera is (I | 0): H = [P_r^+ | c] with c
 * the unit centre of P_r, H^-1 = [P_r; c^T]; P_k <- P_k H, X <- H^-1 X.
 * Returns 0 when P_r has rank < 3. */
static int pf_reframe(pf_work *w, int r)
{
    const mvg_real *Pr = w->Pw + 12 * r;
    mvg_real c[4], PPt[9], Pi[9], H[16], Pr0[12];
    int i, j, k, a;
    memcpy(Pr0, Pr, sizeof Pr0);
    for (i = 0; i < 4; i++) {   /* c_i = (-1)^i det(P without column i) */
        mvg_real B[9];
        int col, jj;
        for (j = 0; j < 3; j++)
            for (col = 0, jj = 0; col < 4; col++)
                if (col != i) B[3 * j + jj++] = Pr0[4 * j + col];
        c[i] = (i % 2 ? -1 : 1) * mvg_det3(B);
    }
    scale_unit(4, c);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (k = 0; k < 4; k++) s += Pr0[4 * i + k] * Pr0[4 * j + k];
            PPt[3 * i + j] = s;
        }
    if (mvg_inv3(PPt, Pi) != MVG_OK) return 0;
    for (k = 0; k < 4; k++) {   /* H = [P^T (P P^T)^-1 | c] */
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (i = 0; i < 3; i++) s += Pr0[4 * i + k] * Pi[3 * i + j];
            H[4 * k + j] = s;
        }
        H[4 * k + 3] = c[k];
    }
    for (k = 0; k < w->m; k++) {
        mvg_real *P = w->Pw + 12 * k, Q[12];
        for (i = 0; i < 3; i++)
            for (j = 0; j < 4; j++) {
                mvg_real s = 0;
                for (a = 0; a < 4; a++) s += P[4 * i + a] * H[4 * a + j];
                Q[4 * i + j] = s;
            }
        if (k == r)
            for (i = 0; i < 12; i++) Q[i] = (i % 5 == 0) ? 1 : 0;   /* exactly (I | 0) */
        memcpy(P, Q, sizeof Q);
        scale_unit(12, P);
        if (k == r)
            for (i = 0; i < 12; i++) P[i] = (i % 5 == 0) ? 1 : 0;
    }
    for (a = 0; a < w->n; a++) {
        mvg_real *X = w->Xw + 4 * (size_t)a, Y[4];
        for (i = 0; i < 3; i++) Y[i] = Pr0[4 * i] * X[0] + Pr0[4 * i + 1] * X[1] +
                                      Pr0[4 * i + 2] * X[2] + Pr0[4 * i + 3] * X[3];
        Y[3] = c[0] * X[0] + c[1] * X[1] + c[2] * X[2] + c[3] * X[3];
        memcpy(X, Y, sizeof Y);
        scale_unit(4, X);
    }
    return 1;
}

/* Reprojection RMS / max (pixels) and points behind cameras. */
static void pf_reproj(const pf_work *w, const mvg_real *xy, int ld, mvg_projfact_report *r)
{
    int k, a, behind = 0;
    mvg_real s2 = 0, mx = 0;
    for (k = 0; k < w->m; k++) {
        const mvg_real *P = w->Pw + 12 * k;
        for (a = 0; a < w->n; a++) {
            const mvg_real *X = w->Xw + 4 * (size_t)a;
            const mvg_real *u = xy + (size_t)k * (size_t)ld + 2 * (size_t)a;
            mvg_real q[3], e2;
            int i;
            for (i = 0; i < 3; i++)
                q[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
            if (q[2] <= 0) behind++;
            if (q[2] == 0) {
                e2 = MVG_REAL_MAX;
            } else {
                mvg_real dx = q[0] / q[2] - u[0], dy = q[1] / q[2] - u[1];
                e2 = dx * dx + dy * dy;
            }
            s2 += e2;
            if (e2 > mx) mx = e2;
        }
    }
    r->rms = MVG_M(sqrt)(s2 / ((mvg_real)w->m * (mvg_real)w->n));
    r->max_err = MVG_M(sqrt)(mx);
    r->n_behind = behind;
}

static int rep_cap(const mvg_projfact_report *rep)
{
    return rep && rep->history && rep->history_cap > 0 ? rep->history_cap : 0;
}

static mvg_status check_options(const mvg_projfact_options *o, int m)
{
    if (o->method != MVG_PROJFACT_PRIMAL && o->method != MVG_PROJFACT_DUAL) return MVG_EINVAL;
    if (!(o->tol >= 0) || o->tol > MVG_REAL_MAX || o->max_iter < 0) return MVG_EINVAL;
    if (o->ref_view < -1 || o->ref_view >= m) return MVG_EINVAL;
    return MVG_OK;
}

mvg_status mvg_projfact_raw(int m, int n, const mvg_real *xy, int ld,
                            const mvg_projfact_options *o, mvg_projective *out,
                            mvg_projfact_report *rep, mvg_arena *ws)
{
    mvg_projfact_options def;
    mvg_projfact_report r;
    pf_work w;
    size_t mark;
    mvg_status st = MVG_OK, ret = MVG_OK;
    mvg_real prev = 0, floor_res;
    int it, i;

    if (!o) {
        mvg_projfact_options_default(&def);
        o = &def;
    }
    if (!ws || !out || !xy || m < 2 || n < 5) return MVG_EINVAL;
    if ((size_t)m > (size_t)INT32_MAX / 3 || (size_t)n > (size_t)INT32_MAX / 2) return MVG_EINVAL;
    if (ld < 2 * n || check_options(o, m) != MVG_OK) return MVG_EINVAL;
    if (out->n_views != m || out->n_points != n || !out->P || !out->X) return MVG_EINVAL;
    if (!mvg_mat_finite(m, 2 * n, xy, ld)) return MVG_EINVAL;

    mark = mvg_arena_mark(ws);
    /* the plan checks the kernels' room too, before anything is written */
    if ((st = pf_plan(&w, m, n, o->method, ws)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    memset(&r, 0, sizeof r);
    st = pf_init(&w, xy, ld, o->method);
    if (st != MVG_OK) goto done;
    /* rounding level of sum_{i>4} sigma_i^2: |W|_F^2 = N (primal) or M
     * (dual), each sigma off by ~ p eps sigma_1 */
    floor_res = (mvg_real)w.p * (mvg_real)(w.p - 4 > 0 ? w.p - 4 : 1) * MVG_EPS * MVG_EPS *
                (mvg_real)(o->method == MVG_PROJFACT_PRIMAL ? n : m);
    for (it = 0;; it++) {
        mvg_real res = 0;
        int stop = 0;
        st = mvg_svd(3 * m, n, w.W, w.ld, w.sv, w.U, w.p, NULL, 1, 0, ws);   /* (42) */
        if (st != MVG_OK) goto done;
        for (i = 4; i < w.p; i++) res += w.sv[i] * w.sv[i];     /* (91), (104) */
        if (w.p < 4 || !(w.sv[3] > MVG_R(10.0) * (mvg_real)w.p * MVG_EPS * w.sv[0])) {
            st = MVG_EDEGENERATE;
            break;
        }
        if (it < rep_cap(rep)) rep->history[it] = res;
        r.n_history = it + 1;
        if (it == 0) r.residual_initial = res;
        r.residual_final = res;
        r.iterations = it;
        if (res <= floor_res) {
            r.termination = MVG_PROJFACT_CONV_EXACT;
            stop = 1;
        } else if (it > 0 && prev - res <= o->tol * prev) {
            r.termination = MVG_PROJFACT_CONV_RESID;
            stop = 1;
        }
        if (!stop && o->progress && o->progress(o->progress_user, it, res) != 0) {
            r.termination = MVG_PROJFACT_USER_STOP;
            ret = MVG_ECALLBACK;
            stop = 1;
        }
        if (!stop && it >= o->max_iter) {
            r.termination = MVG_PROJFACT_MAX_ITER;
            ret = MVG_ENOCONV;
            stop = 1;
        }
        if (o->method == MVG_PROJFACT_DUAL) right_vectors(&w);
        if (stop) break;
        prev = res;
        st = o->method == MVG_PROJFACT_PRIMAL ? primal_update(&w, ws) : dual_update(&w, ws);
        if (st != MVG_OK) goto done;
    }
    for (i = 0; i < 5; i++) r.sigma[i] = i < w.p ? w.sv[i] : 0;
    if (st != MVG_OK) goto done;
    pf_extract(&w, o->method);
    if (o->ref_view >= 0 && !pf_reframe(&w, o->ref_view)) {
        st = MVG_EDEGENERATE;
        goto done;
    }
    pf_denormalize(&w, o->ref_view);
    pf_reproj(&w, xy, ld, &r);
    memcpy(out->P, w.Pw, (size_t)12 * (size_t)m * sizeof(mvg_real));
    memcpy(out->X, w.Xw, (size_t)4 * (size_t)n * sizeof(mvg_real));
    if (out->view_ok) memset(out->view_ok, 1, (size_t)m);
    if (out->point_ok) memset(out->point_ok, 1, (size_t)n);
    out->ref_view = o->ref_view;
done:
    if (rep && (st == MVG_OK || st == MVG_EDEGENERATE)) {
        r.history = rep->history;
        r.history_cap = rep->history_cap;
        *rep = r;
    }
    mvg_arena_reset(ws, mark);
    return st != MVG_OK ? st : ret;
}

/* The allocation plan of mvg_projfact (and of its size query): the dense
 * copy xy (m x 2n) and, above it, the seen flags (m n), which are given
 * back before mvg_projfact_raw runs in the same place: the plan releases
 * them at once (the routine allocates nothing while it uses them), then
 * makes room for mvg_projfact_raw. */
static mvg_status pft_plan(int m, int n, mvg_projfact_method method, mvg_arena *ws,
                           mvg_real **xy, unsigned char **seen)
{
    size_t mn = mvg_size_mul((size_t)m, (size_t)n), above;
    *xy = mvg_arena_reals(ws, mvg_size_mul(2, mn));
    if (!*xy) return MVG_ENOMEM;
    above = mvg_arena_mark(ws);
    *seen = (unsigned char *)mvg_arena_alloc(ws, mn);
    mvg_arena_reset(ws, above);
    if (!*seen) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_projfact_workspace(m, n, method));
}

size_t mvg_projfact_tracks_workspace(const mvg_tracks *t, mvg_projfact_method method)
{
    mvg_arena a;
    mvg_real *xy;
    unsigned char *seen;
    if (!t) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, pft_plan(t->n_views, t->n_tracks, method, &a, &xy, &seen));
}

mvg_status mvg_projfact(const mvg_tracks *t, const mvg_projfact_options *o,
                        mvg_projective *out, mvg_projfact_report *rep, mvg_arena *ws)
{
    int m, n, i;
    size_t mark, mn;
    mvg_projfact_options def;
    mvg_real *xy;
    unsigned char *seen;
    mvg_status st;
    if (!t || !ws || t->n_views < 2 || t->n_tracks < 5 || t->n_obs < 0) return MVG_EINVAL;
    if (t->n_obs > 0 && !t->obs) return MVG_EINVAL;
    m = t->n_views;
    n = t->n_tracks;
    if ((size_t)n > (size_t)INT32_MAX / 2) return MVG_EINVAL;
    mn = (size_t)m * (size_t)n;
    /* every point in every view, each once */
    if ((size_t)t->n_obs != mn) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (!o) {
        mvg_projfact_options_default(&def);
        o = &def;
    }
    if ((st = pft_plan(m, n, o->method, ws, &xy, &seen)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    memset(seen, 0, mn);
    for (i = 0; i < t->n_obs; i++) {
        const mvg_obs *ob = t->obs + i;
        size_t at;
        if (ob->view < 0 || ob->view >= m || ob->track < 0 || ob->track >= n) break;
        at = (size_t)ob->view * (size_t)n + (size_t)ob->track;
        if (seen[at]) break;   /* duplicate, hence some pair is missing */
        seen[at] = 1;
        xy[2 * at] = ob->x;
        xy[2 * at + 1] = ob->y;
    }
    if (i < t->n_obs) {
        mvg_arena_reset(ws, mark);
        return MVG_EINVAL;
    }
    st = mvg_projfact_raw(m, n, xy, 2 * n, o, out, rep, ws);
    mvg_arena_reset(ws, mark);
    return st;
}

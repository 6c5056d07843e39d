/* src/geom/homography.c - homography of two views: normalized DLT (HZ 4.1,
 * 4.4), Sampson and transfer distances (HZ 4.2), RANSAC over 4-point
 * samples (HZ 4.7). */
#include "mvg/homography.h"
#include "mvg/normalize.h"
#include "mvg/svd.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include "homography_internal.h"
#include <limits.h>
#include <string.h>

#define SYS_TOL (64 * MVG_EPS)      /* 8th singular value floor (relative) */
#define SING_TOL (1024 * MVG_EPS)   /* |det Hn| floor for unit |Hn|_F      */
#define SAMPLE_COLLINEAR_TOL MVG_R(1e-3)

static mvg_status check_pairs(int n, const mvg_real *x1, int ld1, const mvg_real *x2, int ld2)
{
    if (mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK || mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    return MVG_OK;
}

/* The allocation plan of mvg_homography_dlt (and of its size query) for
 * rows = max(2 n, 9): the system A (rows x 9), its right vectors V, then
 * room for the SVD. */
static mvg_status hdlt_plan(int rows, mvg_arena *ws, mvg_real **A, mvg_real **V)
{
    *A = mvg_arena_reals(ws, mvg_size_mul((size_t)rows, 9));
    *V = mvg_arena_reals(ws, 81);
    if (!*A || !*V) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_svd_workspace(rows, 9, 0));
}

size_t mvg_homography_dlt_workspace(int n)
{
    mvg_arena a;
    mvg_real *A, *V;
    if (n < 0 || n > INT_MAX / 2) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, hdlt_plan(2 * n > 9 ? 2 * n : 9, &a, &A, &V));
}

/* Two rows of x2 x (H x1) = 0 in the entries of H (row-major), for the
 * normalized points p = (a, b, 1) -> q = (c, d, 1):
 *   h1 . p - c h3 . p = 0,  h2 . p - d h3 . p = 0. */
static void dlt_rows(const mvg_real p[2], const mvg_real q[2], mvg_real *r)
{
    memset(r, 0, 18 * sizeof(mvg_real));
    r[0] = p[0]; r[1] = p[1]; r[2] = 1;
    r[6] = -q[0] * p[0]; r[7] = -q[0] * p[1]; r[8] = -q[0];
    r[9 + 3] = p[0]; r[9 + 4] = p[1]; r[9 + 5] = 1;
    r[9 + 6] = -q[1] * p[0]; r[9 + 7] = -q[1] * p[1]; r[9 + 8] = -q[1];
}

/* H = T2^-1 Hn T1 with T2^-1 = [1/s 0 -tx/s; 0 1/s -ty/s; 0 0 1]
 * (mvg__geom_similarity_inverse), unit norm, sign fixed */
static void h_denormalize(const mvg_real T1[9], const mvg_real T2[9], const mvg_real Hn[9],
                          mvg_real H[9])
{
    mvg_real T2i[9], A9[9];
    mvg__geom_similarity_inverse(T2, T2i);
    mvg_mul3(T2i, Hn, A9);
    mvg_mul3(A9, T1, H);
    mvg__geom_sign_unit(9, H);
}

mvg_status mvg_homography_dlt(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                              int ld2, mvg_real H[9], mvg_arena *ws)
{
    mvg_real T1[9], T2[9], Hn[9], s[9], *A, *V;
    size_t mark;
    mvg_status st;
    int rows, i;
    if (!H || !ws || check_pairs(n, x1, ld1, x2, ld2) != MVG_OK) return MVG_EINVAL;
    if (n < 4) return MVG_EDEGENERATE;
    if ((st = mvg_normalize_2d(n, x1, ld1, T1)) != MVG_OK) return st;
    if ((st = mvg_normalize_2d(n, x2, ld2, T2)) != MVG_OK) return st;
    rows = 2 * n > 9 ? 2 * n : 9;
    mark = mvg_arena_mark(ws);
    if ((st = hdlt_plan(rows, ws, &A, &V)) != MVG_OK) { mvg_arena_reset(ws, mark); return st; }
    memset(A, 0, (size_t)rows * 9 * sizeof(mvg_real));  /* zero pad row (n = 4) */
    for (i = 0; i < n; i++) {
        const mvg_real *a = x1 + (size_t)i * ld1, *b = x2 + (size_t)i * ld2;
        mvg_real p[2], q[2];
        p[0] = T1[0] * a[0] + T1[2]; p[1] = T1[4] * a[1] + T1[5];
        q[0] = T2[0] * b[0] + T2[2]; q[1] = T2[4] * b[1] + T2[5];
        dlt_rows(p, q, A + (size_t)i * 18);
    }
    st = mvg_svd(rows, 9, A, 9, s, NULL, 9, V, 9, 0, ws);
    if (st == MVG_OK && !(s[7] > SYS_TOL * s[0])) st = MVG_EDEGENERATE;
    if (st == MVG_OK) {
        for (i = 0; i < 9; i++) Hn[i] = V[i * 9 + 8];
        mvg__geom_unit(9, Hn);
        if (!(MVG_M(fabs)(mvg_det3(Hn)) > SING_TOL)) st = MVG_EDEGENERATE;
    }
    if (st == MVG_OK) h_denormalize(T1, T2, Hn, H);
    mvg_arena_reset(ws, mark);
    return st;
}

/* The homography of a minimal sample of 4 matches in closed form (the
 * RANSAC's samples; HZ 4.1 gives the same H by the 8 x 9 DLT, whose null
 * space is one-dimensional for 4 points in general position).  In the
 * normalized coordinates p_i -> q_i (homogeneous, third coordinate 1),
 * M_p = [l0 p0, l1 p1, l2 p2] with (l0, l1, l2) = adj[p0 p1 p2] p3 maps
 * the canonical frame e0, e1, e2, (1, 1, 1) to p0..p3 (up to the common
 * factor det[p0 p1 p2]); likewise M_q, and Hn = M_q adj(M_p).  No division
 * but the normalization's: MVG_EDEGENERATE when the sample's triples are
 * (numerically) collinear, i.e. |det Hn| of the unit Hn is below SING_TOL,
 * as for the DLT.  Out of line (called from mvg__geom_ransac_run,
 * ransac.c): its ~800 bytes of 3 x 3 tables are not in the RANSAC's
 * frame, under the progress callback it calls (noinline: with link-time
 * optimisation GCC merged it back into the RANSAC's frame, on stage 1's
 * initial-pair chain, docs/bench/embedded.md "LTO, session 11"). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
mvg_status mvg__geom_hminimal(const mvg_real *s1, const mvg_real *s2, mvg_real H[9])
{
    mvg_real T1[9], T2[9], p[12], q[12], Mp[9], Mq[9], Ap[9], Hn[9], l[3];
    mvg_status st;
    int i, r, k;
    if ((st = mvg_normalize_2d(4, s1, 2, T1)) != MVG_OK) return st;
    if ((st = mvg_normalize_2d(4, s2, 2, T2)) != MVG_OK) return st;
    for (i = 0; i < 4; i++) {
        p[3 * i] = T1[0] * s1[2 * i] + T1[2];
        p[3 * i + 1] = T1[4] * s1[2 * i + 1] + T1[5];
        p[3 * i + 2] = 1;
        q[3 * i] = T2[0] * s2[2 * i] + T2[2];
        q[3 * i + 1] = T2[4] * s2[2 * i + 1] + T2[5];
        q[3 * i + 2] = 1;
    }
    for (k = 0; k < 2; k++) {
        const mvg_real *x = k ? q : p;
        mvg_real *M = k ? Mq : Mp, B[9], Bi[9];
        for (r = 0; r < 3; r++)                 /* B = [x0 x1 x2] (columns) */
            for (i = 0; i < 3; i++) B[3 * r + i] = x[3 * i + r];
        mvg_adj3(B, Bi);
        for (r = 0; r < 3; r++)
            l[r] = Bi[3 * r] * x[9] + Bi[3 * r + 1] * x[10] + Bi[3 * r + 2] * x[11];
        for (r = 0; r < 3; r++)
            for (i = 0; i < 3; i++) M[3 * r + i] = B[3 * r + i] * l[i];
    }
    mvg_adj3(Mp, Ap);
    mvg_mul3(Mq, Ap, Hn);
    if (!MVG__FINITE(Hn, 9) || !(mvg__geom_unit(9, Hn) > 0)) return MVG_EDEGENERATE;
    if (!(MVG_M(fabs)(mvg_det3(Hn)) > SING_TOL)) return MVG_EDEGENERATE;
    h_denormalize(T1, T2, Hn, H);
    return MVG_OK;
}

/* ------------------------------------------------------------ distances */

mvg_real mvg__geom_hsampson2(const mvg_real H[9], const mvg_real x1[2], const mvg_real x2[2])
{
    mvg_real y0 = H[0] * x1[0] + H[1] * x1[1] + H[2];
    mvg_real y1 = H[3] * x1[0] + H[4] * x1[1] + H[5];
    mvg_real y2 = H[6] * x1[0] + H[7] * x1[1] + H[8];
    mvg_real r0 = y0 - x2[0] * y2, r1 = y1 - x2[1] * y2;
    /* J = [a b -y2 0; c d 0 -y2] */
    mvg_real a = H[0] - x2[0] * H[6], b = H[1] - x2[0] * H[7];
    mvg_real c = H[3] - x2[1] * H[6], d = H[4] - x2[1] * H[7];
    mvg_real w = y2 * y2;
    mvg_real m00 = a * a + b * b + w, m01 = a * c + b * d, m11 = c * c + d * d + w;
    mvg_real det = m00 * m11 - m01 * m01, q;
    if (!(det > 0)) return (r0 == 0 && r1 == 0) ? 0 : MVG_REAL_MAX;
    /* r^T M^-1 r with M^-1 = [m11 -m01; -m01 m00] / det */
    q = (m11 * r0 * r0 - 2 * m01 * r0 * r1 + m00 * r1 * r1) / det;
    return q > 0 ? q : 0;
}

mvg_status mvg_homography_sampson(const mvg_real H[9], int n, const mvg_real *x1, int ld1,
                                  const mvg_real *x2, int ld2, mvg_real *d)
{
    int i;
    if (!H || !MVG__FINITE(H, 9) || (n > 0 && !d) || check_pairs(n, x1, ld1, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    for (i = 0; i < n; i++) {
        mvg_real e = mvg__geom_hsampson2(H, x1 + (size_t)i * ld1, x2 + (size_t)i * ld2);
        d[i] = e < MVG_REAL_MAX ? MVG_M(sqrt)(e) : MVG_REAL_MAX;
    }
    return MVG_OK;
}

/* |x - pi(M p)|^2, or -1 when M p is at infinity. */
static mvg_real transfer2(const mvg_real M[9], const mvg_real *p, const mvg_real *x)
{
    mvg_real y0 = M[0] * p[0] + M[1] * p[1] + M[2];
    mvg_real y1 = M[3] * p[0] + M[4] * p[1] + M[5];
    mvg_real y2 = M[6] * p[0] + M[7] * p[1] + M[8], du, dv;
    if (!(MVG_M(fabs)(y2) > 0)) return -1;
    du = y0 / y2 - x[0];
    dv = y1 / y2 - x[1];
    return du * du + dv * dv;
}

mvg_status mvg_homography_transfer(const mvg_real H[9], int n, const mvg_real *x1, int ld1,
                                   const mvg_real *x2, int ld2, mvg_real *d)
{
    mvg_real Hi[9];
    int i;
    if (!H || !MVG__FINITE(H, 9) || (n > 0 && !d) || check_pairs(n, x1, ld1, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    if (mvg_inv3(H, Hi) != MVG_OK) return MVG_EDEGENERATE;
    for (i = 0; i < n; i++) {
        const mvg_real *a = x1 + (size_t)i * ld1, *b = x2 + (size_t)i * ld2;
        mvg_real f = transfer2(H, a, b), g = transfer2(Hi, b, a), s;
        s = f + g;
        d[i] = (f < 0 || g < 0 || !(s < MVG_REAL_MAX)) ? MVG_REAL_MAX : MVG_M(sqrt)(s);
    }
    return MVG_OK;
}

/* --------------------------------------------------------------- RANSAC */

/* The allocation plan of mvg_homography_ransac (and of its size query):
 * mvg__geom_ransac_blocks (c1, c2, the current and the refit mask), the
 * sample and model tables (HRANSAC_TAB reals: the two 4-point samples, the
 * candidate and the best H; in the arena, not the frame, which is under the
 * progress callback on the stack's worst chain), then room for the 4-point
 * fits and the refit on up to n points. */
#define HRANSAC_TAB (8 + 8 + 9 + 9)
mvg_status mvg__geom_hransac_plan(int n, mvg_arena *ws, mvg_real **c1, mvg_real **c2,
                                  unsigned char **mask, unsigned char **mnew, mvg_real **tab)
{
    mvg_status st;
    if (mvg__geom_ransac_blocks(n, ws, c1, c2, mask, mnew) != MVG_OK) return MVG_ENOMEM;
    if (!(*tab = mvg_arena_reals(ws, HRANSAC_TAB))) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_homography_dlt_workspace(4))) != MVG_OK) return st;
    return mvg_arena_need(ws, mvg_homography_dlt_workspace(n));
}

size_t mvg_homography_ransac_workspace(int n)
{
    mvg_arena a;
    mvg_real *c1, *c2, *tab;
    unsigned char *mask, *mnew;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, mvg__geom_hransac_plan(n, &a, &c1, &c2, &mask, &mnew, &tab));
}

int mvg__geom_ransac_trials(int n_in, int n, int k, mvg_real conf, int cap)
{
    /* N = log(1 - conf) / log(1 - w^k), w the inlier fraction (HZ 4.7.1) */
    mvg_real w = (mvg_real)n_in / (mvg_real)n, p = 1, lden, t;
    int j;
    for (j = 0; j < k; j++) p *= w;
    if (!(p < 1)) return 1;
    if (!(p > 0)) return cap;
    lden = mvg_log1p(-p);
    t = mvg_log(1 - conf) / lden;
    if (!(t < (mvg_real)cap)) return cap;
    j = (int)t;
    return (mvg_real)j < t ? j + 1 : (j < 1 ? 1 : j);
}

/* Three of the 2-D points a, b, c (nearly) on a line. */
static int collinear3(const mvg_real *a, const mvg_real *b, const mvg_real *c)
{
    mvg_real ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
    mvg_real cr = ux * vy - uy * vx;
    return MVG_M(fabs)(cr) <= SAMPLE_COLLINEAR_TOL * MVG_M(sqrt)(ux * ux + uy * uy) *
                                  MVG_M(sqrt)(vx * vx + vy * vy);
}

static int bad_sample(const mvg_real *s)
{
    return collinear3(s, s + 2, s + 4) || collinear3(s, s + 2, s + 6) ||
           collinear3(s, s + 4, s + 6) || collinear3(s + 2, s + 4, s + 6);
}

int mvg__geom_hsample_bad(const mvg_real *s1, const mvg_real *s2)
{
    return bad_sample(s1) || bad_sample(s2);
}

mvg_status mvg_homography_ransac(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                                 int ld2, const mvg_ransac_options *opt, mvg_real H[9],
                                 unsigned char *inlier, mvg_ransac_report *report,
                                 mvg_arena *ws)
{
    return mvg__geom_ransac_run(1, n, x1, ld1, x2, ld2, opt, H, inlier, report, ws);
}

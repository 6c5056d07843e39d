/* src/geom/essential.c - essential matrix, its four motions and the
 * cheirality choice (Kanatani Remark 14; HZ 9.6). */
#include "mvg/fundamental.h"
#include "mvg/svd.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include <string.h>

mvg_status mvg_essential_from_fundamental(const mvg_real F[9], const mvg_real K1[9],
                                          const mvg_real K2[9], mvg_real E[9])
{
    mvg_real A[9], K2t[9];
    if (!F || !K1 || !K2 || !E || !MVG__FINITE(F, 9) || !MVG__FINITE(K1, 9) ||
        !MVG__FINITE(K2, 9))
        return MVG_EINVAL;
    mvg_transpose3(K2, K2t);
    mvg_mul3(K2t, F, A);
    mvg_mul3(A, K1, E);
    return MVG_OK;
}

size_t mvg_essential_decompose_workspace(void)
{
    return mvg_svd_workspace(3, 3, 0);
}

static mvg_status decompose(const mvg_real E[9], mvg_real R[36], mvg_real t[12],
                            mvg_arena *ws)
{
    static const mvg_real W[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    mvg_real s[3], U[9], V[9], Vt[9], A[9], Wt[9];
    mvg_status st;
    int i, k;
    st = mvg_svd(3, 3, E, 3, s, U, 3, V, 3, 0, ws);
    if (st != MVG_OK) return st;
    if (!(s[1] > 64 * MVG_EPS * s[0])) return MVG_EDEGENERATE;
    if (mvg_det3(U) < 0) for (i = 0; i < 9; i++) U[i] = -U[i];
    if (mvg_det3(V) < 0) for (i = 0; i < 9; i++) V[i] = -V[i];
    mvg_transpose3(V, Vt);
    mvg_transpose3(W, Wt);
    mvg_mul3(U, W, A);
    mvg_mul3(A, Vt, R);          /* U W V^T  */
    mvg_mul3(U, Wt, A);
    mvg_mul3(A, Vt, R + 18);     /* U W^T V^T */
    memcpy(R + 9, R, 9 * sizeof *R);
    memcpy(R + 27, R + 18, 9 * sizeof *R);
    for (k = 0; k < 4; k++)
        for (i = 0; i < 3; i++) t[3 * k + i] = ((k & 1) ? MVG_R(-1.0) : MVG_R(1.0)) * U[3 * i + 2];
    return MVG_OK;
}

mvg_status mvg_essential_decompose(const mvg_real E[9], mvg_real R[36], mvg_real t[12],
                                   mvg_arena *ws)
{
    mvg_real r[36], tt[12];
    mvg_status st;
    if (!E || !R || !t || !ws || !MVG__FINITE(E, 9)) return MVG_EINVAL;
    st = decompose(E, r, tt, ws);
    if (st != MVG_OK) return st;
    memcpy(R, r, sizeof r);
    memcpy(t, tt, sizeof tt);
    return MVG_OK;
}

size_t mvg_essential_pose_workspace(void)
{
    return mvg_essential_decompose_workspace();
}

/* Depths (l1, l2) with l2 x2 = R (l1 x1) + t in the least-squares sense;
 * 0 when the rays are parallel (no parallax). */
static int two_view_depths(const mvg_real R[9], const mvg_real t[3], const mvg_real *p,
                           const mvg_real *q, mvg_real *l1, mvg_real *l2)
{
    mvg_real x1[3], x2[3], a[3], aa, ab, bb, at, bt, det;
    x1[0] = p[0]; x1[1] = p[1]; x1[2] = 1;
    x2[0] = q[0]; x2[1] = q[1]; x2[2] = 1;
    mvg_mul3v(R, x1, a);
    /* minimize |l1 a - l2 x2 + t|^2: normal equations in (l1, l2) */
    aa = mvg_dot3(a, a); ab = mvg_dot3(a, x2); bb = mvg_dot3(x2, x2);
    at = mvg_dot3(a, t); bt = mvg_dot3(x2, t);
    det = aa * bb - ab * ab;
    if (!(det > 64 * MVG_EPS * aa * bb)) return 0;
    *l1 = (-at * bb + ab * bt) / det;
    *l2 = (aa * bt - ab * at) / det;
    return 1;
}

mvg_status mvg_essential_pose(const mvg_real E[9], int n, const mvg_real *x1, int ld1,
                              const mvg_real *x2, int ld2, mvg_real R[9], mvg_real t[3],
                              int *n_front, mvg_arena *ws)
{
    mvg_real Rs[36], ts[12];
    mvg_status st;
    int k, i, best = -1, kbest = 0;
    if (!E || !R || !t || !ws || !MVG__FINITE(E, 9) ||
        mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK || mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    if (n == 0) return MVG_EDEGENERATE;
    st = decompose(E, Rs, ts, ws);
    if (st != MVG_OK) return st;
    for (k = 0; k < 4; k++) {
        int cnt = 0;
        for (i = 0; i < n; i++) {
            mvg_real l1, l2;
            if (two_view_depths(Rs + 9 * k, ts + 3 * k, x1 + (size_t)i * ld1,
                                x2 + (size_t)i * ld2, &l1, &l2) && l1 > 0 && l2 > 0)
                cnt++;
        }
        if (cnt > best) { best = cnt; kbest = k; }
    }
    if (best <= 0) return MVG_EDEGENERATE;
    memcpy(R, Rs + 9 * kbest, 9 * sizeof *R);
    memcpy(t, ts + 3 * kbest, 3 * sizeof *t);
    if (n_front) *n_front = best;
    return MVG_OK;
}

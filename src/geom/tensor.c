/* src/geom/tensor.c - trifocal (Kanatani (21)-(25)) and quadrifocal
 * (Kanatani (26)-(30)) tensors. */
#include "mvg/tensor.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include <string.h>

/* (l, m) with eps_ilm = +1 for i = 0, 1, 2 */
static const int cyc_l[3] = {1, 2, 0}, cyc_m[3] = {2, 0, 1};

static mvg_real sq_norm(int n, const mvg_real *a)
{
    mvg_real s = 0;
    int i;
    for (i = 0; i < n; i++) s += a[i] * a[i];
    return s;
}

/* unit-normalize t (n); MVG_EDEGENERATE when ~0 relative to the camera
 * scale prod of |P|^2. */
static mvg_status finish(int n, mvg_real *t, mvg_real scale, mvg_real *out)
{
    if (!(mvg__geom_sign_unit(n, t) > 64 * MVG_EPS * scale)) return MVG_EDEGENERATE;
    memcpy(out, t, (size_t)n * sizeof *t);
    return MVG_OK;
}

mvg_status mvg_trifocal_from_cameras(const mvg_real P1[12], const mvg_real P2[12],
                                     const mvg_real P3[12], mvg_real T[27])
{
    mvg_real t[27];
    int i, j, k;
    if (!P1 || !P2 || !P3 || !T || !MVG__FINITE(P1, 12) || !MVG__FINITE(P2, 12) ||
        !MVG__FINITE(P3, 12))
        return MVG_EINVAL;
    /* Kanatani (22); the two nonzero (l, m) orders give equal terms */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                t[9 * i + 3 * j + k] = 2 * mvg__geom_det4_rows(P1 + 4 * cyc_l[i], P1 + 4 * cyc_m[i],
                                                          P2 + 4 * j, P3 + 4 * k);
    return finish(27, t, sq_norm(12, P1) * MVG_M(sqrt)(sq_norm(12, P2) * sq_norm(12, P3)), T);
}

/* G_jk = sum_i u^i T_i^{jk} */
static void contract1(const mvg_real T[27], const mvg_real u[3], mvg_real G[9])
{
    int j;
    for (j = 0; j < 9; j++) G[j] = u[0] * T[j] + u[1] * T[9 + j] + u[2] * T[18 + j];
}

mvg_status mvg_trifocal_point_residual(const mvg_real T[27], const mvg_real u1[3],
                                       const mvg_real u2[3], const mvg_real u3[3],
                                       mvg_real r[9])
{
    mvg_real G[9], S2[9], S3[9], A[9], S2t[9];
    if (!T || !u1 || !u2 || !u3 || !r || !MVG__FINITE(T, 27) || !MVG__FINITE(u1, 3) ||
        !MVG__FINITE(u2, 3) || !MVG__FINITE(u3, 3))
        return MVG_EINVAL;
    /* sum_l eps_jlp u^l = ([u]x)_jp, so (21) = [u2]x^T G [u3]x */
    contract1(T, u1, G);
    mvg_skew3(u2, S2);
    mvg_skew3(u3, S3);
    mvg_transpose3(S2, S2t);
    mvg_mul3(S2t, G, A);
    mvg_mul3(A, S3, r);
    return MVG_OK;
}

mvg_status mvg_trifocal_line_residual(const mvg_real T[27], const mvg_real u1[3],
                                      const mvg_real l2[3], const mvg_real l3[3],
                                      mvg_real *r)
{
    mvg_real G[9], g[3];
    if (!T || !u1 || !l2 || !l3 || !r || !MVG__FINITE(T, 27) || !MVG__FINITE(u1, 3) ||
        !MVG__FINITE(l2, 3) || !MVG__FINITE(l3, 3))
        return MVG_EINVAL;
    contract1(T, u1, G);       /* (25): l2^T G l3 */
    mvg_mul3v(G, l3, g);
    *r = mvg_dot3(l2, g);
    return MVG_OK;
}

mvg_status mvg_quadrifocal_from_cameras(const mvg_real P1[12], const mvg_real P2[12],
                                        const mvg_real P3[12], const mvg_real P4[12],
                                        mvg_real Q[81])
{
    mvg_real q[81];
    int i, j, k, l;
    if (!P1 || !P2 || !P3 || !P4 || !Q || !MVG__FINITE(P1, 12) || !MVG__FINITE(P2, 12) ||
        !MVG__FINITE(P3, 12) || !MVG__FINITE(P4, 12))
        return MVG_EINVAL;
    for (i = 0; i < 3; i++)                /* Kanatani (27) */
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                for (l = 0; l < 3; l++)
                    q[27 * i + 9 * j + 3 * k + l] =
                        mvg__geom_det4_rows(P1 + 4 * i, P2 + 4 * j, P3 + 4 * k, P4 + 4 * l);
    return finish(81, q, MVG_M(sqrt)(sq_norm(12, P1) * sq_norm(12, P2) * sq_norm(12, P3) *
                                     sq_norm(12, P4)), Q);
}

/* out = Q contracted on each index with M1..M4 (3x3 each):
 * out[a b c d] = sum Q^{ijkl} M1_ia M2_jb M3_kc M4_ld. */
static void contract4(const mvg_real Q[81], const mvg_real *M[4], mvg_real out[81])
{
    mvg_real a[81], b[81];
    const mvg_real *src = Q;
    mvg_real *dst = a;
    int ax, idx, c;
    /* contract one index at a time; the contracted index moves to the end,
     * so after four passes the order is (a, b, c, d) again */
    for (ax = 0; ax < 4; ax++) {
        for (idx = 0; idx < 81; idx++) {
            int rest = idx / 3, e = idx % 3;     /* dst[rest][e], rest = 3 old indices */
            mvg_real s = 0;
            for (c = 0; c < 3; c++) s += src[27 * c + rest] * M[ax][3 * c + e];
            dst[idx] = s;
        }
        src = dst;
        dst = (dst == a) ? b : a;
    }
    memcpy(out, src, 81 * sizeof *out);
}

mvg_status mvg_quadrifocal_point_residual(const mvg_real Q[81], const mvg_real u1[3],
                                          const mvg_real u2[3], const mvg_real u3[3],
                                          const mvg_real u4[3], mvg_real r[81])
{
    mvg_real S[36];
    const mvg_real *M[4];
    int v;
    if (!Q || !u1 || !u2 || !u3 || !u4 || !r || !MVG__FINITE(Q, 81) || !MVG__FINITE(u1, 3) ||
        !MVG__FINITE(u2, 3) || !MVG__FINITE(u3, 3) || !MVG__FINITE(u4, 3))
        return MVG_EINVAL;
    /* sum_m eps_ima u^m = ([u]x)_ia (Kanatani (26)) */
    mvg_skew3(u1, S);
    mvg_skew3(u2, S + 9);
    mvg_skew3(u3, S + 18);
    mvg_skew3(u4, S + 27);
    for (v = 0; v < 4; v++) M[v] = S + 9 * v;
    contract4(Q, M, r);
    return MVG_OK;
}

mvg_status mvg_quadrifocal_line_residual(const mvg_real Q[81], const mvg_real l1[3],
                                         const mvg_real l2[3], const mvg_real l3[3],
                                         const mvg_real l4[3], mvg_real *r)
{
    mvg_real s = 0;
    int i, j, k, l;
    if (!Q || !l1 || !l2 || !l3 || !l4 || !r || !MVG__FINITE(Q, 81) || !MVG__FINITE(l1, 3) ||
        !MVG__FINITE(l2, 3) || !MVG__FINITE(l3, 3) || !MVG__FINITE(l4, 3))
        return MVG_EINVAL;
    for (i = 0; i < 3; i++)                /* (30) */
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                for (l = 0; l < 3; l++)
                    s += Q[27 * i + 9 * j + 3 * k + l] * l1[i] * l2[j] * l3[k] * l4[l];
    *r = s;
    return MVG_OK;
}

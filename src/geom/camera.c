/* src/geom/camera.c - K, P = K[R|t], RQ decomposition, centre, projection
 * (Kanatani §2, Hartley §2). */
#include "mvg/camera.h"
#include "mvg/qr.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include <string.h>

mvg_status mvg_camera_k_kanatani(mvg_real f, mvg_real gamma, mvg_real theta,
                                 mvg_real u0, mvg_real v0, mvg_real K[9])
{
    mvg_real in[5], st, ct;
    in[0] = f; in[1] = gamma; in[2] = theta; in[3] = u0; in[4] = v0;
    if (!K || !MVG__FINITE(in, 5) || f == 0 || gamma == 0 ||
        !(MVG_M(fabs)(theta) < MVG_PI / 2))
        return MVG_EINVAL;
    /* Kanatani (4) */
    mvg_sincos(theta, &st, &ct);
    K[0] = f * gamma; K[1] = f * gamma * (st / ct);        K[2] = u0;
    K[3] = 0;         K[4] = f;                             K[5] = v0;
    K[6] = 0;         K[7] = 0;                             K[8] = 1;
    return MVG_OK;
}

mvg_status mvg_camera_k_kanatani_params(const mvg_real K[9], mvg_real p[5])
{
    mvg_real tol = 8 * MVG_EPS;
    if (!K || !p || !MVG__FINITE(K, 9)) return MVG_EINVAL;
    if (MVG_M(fabs)(K[8] - 1) > tol || K[3] != 0 || K[6] != 0 || K[7] != 0 ||
        K[0] == 0 || K[4] == 0)
        return MVG_EINVAL;
    p[0] = K[4];                      /* f     */
    p[1] = K[0] / K[4];               /* gamma */
    p[2] = mvg_atan2(K[1] / K[0], 1); /* theta: K12 = f gamma tan(theta) */
    p[3] = K[2];
    p[4] = K[5];
    return MVG_OK;
}

mvg_status mvg_camera_k_hartley(mvg_real ku, mvg_real kv, mvg_real s,
                                mvg_real pu, mvg_real pv, mvg_real K[9])
{
    mvg_real in[5];
    in[0] = ku; in[1] = kv; in[2] = s; in[3] = pu; in[4] = pv;
    if (!K || !MVG__FINITE(in, 5) || ku == 0 || kv == 0) return MVG_EINVAL;
    /* Hartley eq. (1) */
    K[0] = ku; K[1] = s;  K[2] = pu;
    K[3] = 0;  K[4] = kv; K[5] = pv;
    K[6] = 0;  K[7] = 0;  K[8] = 1;
    return MVG_OK;
}

mvg_status mvg_camera_compose(const mvg_real K[9], const mvg_real R[9],
                              const mvg_real t[3], mvg_real P[12])
{
    int i, j, k;
    mvg_real out[12];
    if (!K || !R || !t || !P || !MVG__FINITE(K, 9) || !MVG__FINITE(R, 9) ||
        !MVG__FINITE(t, 3))
        return MVG_EINVAL;
    /* Kanatani (11): P = K (R | t) */
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (k = 0; k < 3; k++) s += K[3 * i + k] * R[3 * k + j];
            out[4 * i + j] = s;
        }
        out[4 * i + 3] = K[3 * i] * t[0] + K[3 * i + 1] * t[1] + K[3 * i + 2] * t[2];
    }
    memcpy(P, out, sizeof out);
    return MVG_OK;
}

size_t mvg_camera_decompose_workspace(void)
{
    return mvg_rq_workspace(3);
}

mvg_status mvg_camera_decompose(const mvg_real P[12], mvg_real K[9], mvg_real R[9],
                                mvg_real t[3], mvg_real C[3], mvg_real *scale,
                                mvg_arena *ws)
{
    mvg_real M[9], U[9], Q[9], Ui[9], tt[3], d, sg, nrm = 0;
    mvg_status st;
    int i, j;
    if (!P || !ws || !MVG__FINITE(P, 12)) return MVG_EINVAL;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            M[3 * i + j] = P[4 * i + j];
            nrm += M[3 * i + j] * M[3 * i + j];
        }
    d = mvg_det3(M);
    /* det M ~ 0 relative to |M|^3: no finite centre / no K[R|t] form */
    if (!(MVG_M(fabs)(d) > 16 * MVG_EPS * nrm * MVG_M(sqrt)(nrm)))
        return MVG_EDEGENERATE;
    sg = d > 0 ? MVG_R(1.0) : MVG_R(-1.0);
    for (i = 0; i < 9; i++) M[i] *= sg;       /* det(sg M) > 0 -> det Q = +1 */
    st = mvg_rq(3, M, 3, U, 3, Q, 3, ws);     /* sg M = U Q */
    if (st == MVG_ESINGULAR) return MVG_EDEGENERATE;
    if (st != MVG_OK) return st;
    st = mvg_inv3(U, Ui);
    if (st != MVG_OK) return MVG_EDEGENERATE;
    /* sg P = U (Q | U^-1 sg p4)  ->  K = U / U33, t = U^-1 sg p4 */
    for (i = 0; i < 3; i++)
        tt[i] = sg * (Ui[3 * i] * P[3] + Ui[3 * i + 1] * P[7] + Ui[3 * i + 2] * P[11]);
    if (scale) *scale = sg * U[8];
    if (t) memcpy(t, tt, sizeof tt);
    if (C)  /* Kanatani (8): C = -R^T t */
        for (i = 0; i < 3; i++)
            C[i] = -(Q[i] * tt[0] + Q[3 + i] * tt[1] + Q[6 + i] * tt[2]);
    if (R) memcpy(R, Q, sizeof Q);
    if (K) {
        for (i = 0; i < 9; i++) K[i] = U[i] / U[8];
        K[3] = K[6] = K[7] = 0;
        K[8] = 1;
    }
    return MVG_OK;
}

mvg_status mvg_camera_centre(const mvg_real P[12], mvg_real C[4])
{
    mvg_real c[4], m[9], nP = 0;
    int col, i, j, k;
    if (!P || !C || !MVG__FINITE(P, 12)) return MVG_EINVAL;
    for (i = 0; i < 12; i++) nP += P[i] * P[i];
    /* C_col = (-1)^col det(P with column col removed): P C = 0 by the
     * Laplace expansion of the 4x4 matrix (P; P_row) with a repeated row. */
    for (col = 0; col < 4; col++) {
        for (i = 0; i < 3; i++)
            for (j = 0, k = 0; j < 4; j++)
                if (j != col) m[3 * i + k++] = P[4 * i + j];
        c[col] = ((col & 1) ? MVG_R(-1.0) : MVG_R(1.0)) * mvg_det3(m);
    }
    if (!(mvg__geom_unit(4, c) > 16 * MVG_EPS * nP * MVG_M(sqrt)(nP)))
        return MVG_EDEGENERATE;
    if (c[3] < 0)
        for (i = 0; i < 4; i++) c[i] = -c[i];
    memcpy(C, c, sizeof c);
    return MVG_OK;
}

mvg_status mvg_camera_project(const mvg_real P[12], int n, const mvg_real *X, int ldX,
                              mvg_real *x, int ldx, mvg_real *depth)
{
    mvg_real y[3], n3;
    int i;
    if (!P || !MVG__FINITE(P, 12) || n < 0 || ldX < 3 || ldx < 2 ||
        (n > 0 && !x) || mvg__geom_check_pts(n, 3, X, ldX) != MVG_OK)
        return MVG_EINVAL;
    n3 = MVG_M(fabs)(P[8]) + MVG_M(fabs)(P[9]) + MVG_M(fabs)(P[10]) + MVG_M(fabs)(P[11]);
    /* first pass: refuse points on the principal plane, write nothing */
    for (i = 0; i < n; i++) {
        const mvg_real *Xi = X + (size_t)i * ldX;
        mvg_real sc = n3 * (1 + MVG_M(fabs)(Xi[0]) + MVG_M(fabs)(Xi[1]) + MVG_M(fabs)(Xi[2]));
        mvg__geom_proj(P, Xi, y);
        if (!(MVG_M(fabs)(y[2]) > MVG_EPS * sc)) return MVG_EDEGENERATE;
    }
    for (i = 0; i < n; i++) {
        mvg__geom_proj(P, X + (size_t)i * ldX, y);   /* Kanatani (17) */
        x[(size_t)i * ldx] = y[0] / y[2];
        x[(size_t)i * ldx + 1] = y[1] / y[2];
        if (depth) depth[i] = y[2];
    }
    return MVG_OK;
}

mvg_status mvg_camera_depth(const mvg_real P[12], const mvg_real X[4], mvg_real *depth)
{
    mvg_real M[9], w, m3, d;
    int i;
    if (!P || !X || !depth || !MVG__FINITE(P, 12) || !MVG__FINITE(X, 4))
        return MVG_EINVAL;
    for (i = 0; i < 3; i++) {
        M[3 * i] = P[4 * i]; M[3 * i + 1] = P[4 * i + 1]; M[3 * i + 2] = P[4 * i + 2];
    }
    d = mvg_det3(M);
    m3 = MVG_M(sqrt)(M[6] * M[6] + M[7] * M[7] + M[8] * M[8]);
    if (X[3] == 0 || d == 0 || m3 == 0) return MVG_EDEGENERATE;
    w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3];
    *depth = (d > 0 ? w : -w) / (X[3] * m3);
    return MVG_OK;
}

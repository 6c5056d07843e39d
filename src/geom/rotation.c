/* src/geom/rotation.c - Euler angles, incremental rotations (Hartley §5),
 * Rodrigues vectors, quaternions. */
#include "mvg/rotation.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include <string.h>

mvg_status mvg_rot_euler(const mvg_real a[3], mvg_real R[9])
{
    mvg_real ct, st, cp, sp, ck, sk;
    if (!a || !R || !MVG__FINITE(a, 3)) return MVG_EINVAL;
    mvg_sincos(a[0], &st, &ct);
    mvg_sincos(a[1], &sp, &cp);
    mvg_sincos(a[2], &sk, &ck);
    /* Rx(theta) Ry(phi) Rz(kappa), multiplied out */
    R[0] = cp * ck;                 R[1] = -cp * sk;                R[2] = sp;
    R[3] = ct * sk + st * sp * ck;  R[4] = ct * ck - st * sp * sk;  R[5] = -st * cp;
    R[6] = st * sk - ct * sp * ck;  R[7] = st * ck + ct * sp * sk;  R[8] = ct * cp;
    return MVG_OK;
}

mvg_status mvg_rot_euler_angles(const mvg_real R[9], mvg_real a[3])
{
    mvg_real s, cphi, out[3];
    if (!R || !a || !MVG__FINITE(R, 9)) return MVG_EINVAL;
    s = R[2] > 1 ? MVG_R(1.0) : R[2] < -1 ? MVG_R(-1.0) : R[2];   /* R finite */
    cphi = MVG_M(sqrt)(R[0] * R[0] + R[1] * R[1]);
    out[1] = mvg_atan2(s, cphi);
    if (cphi > 16 * MVG_EPS) {
        out[0] = mvg_atan2(-R[5], R[8]);
        out[2] = mvg_atan2(-R[1], R[0]);
    } else {  /* gimbal lock: theta := 0, row 2 of R = (sin k, cos k, 0) */
        out[0] = 0;
        out[2] = mvg_atan2(R[3], R[4]);
    }
    memcpy(a, out, sizeof out);
    return MVG_OK;
}

mvg_status mvg_rot_incremental(const mvg_real X[9], const mvg_real a[3], mvg_real R[9])
{
    mvg_real D[9];
    mvg_status st;
    if (!X || !R || !MVG__FINITE(X, 9)) return MVG_EINVAL;
    st = mvg_rot_euler(a, D);
    if (st != MVG_OK) return st;
    mvg_mul3(X, D, R);      /* Hartley §5: R_i = X_i Delta(theta, phi, kappa) */
    return MVG_OK;
}

mvg_status mvg_rot_rodrigues(const mvg_real w[3], mvg_real R[9])
{
    mvg_real th2, th, A, B, S[9], S2[9];
    int i;
    if (!w || !R || !MVG__FINITE(w, 3)) return MVG_EINVAL;
    th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    th = MVG_M(sqrt)(th2);
    if (th < MVG_M(sqrt)(MVG_M(sqrt)(MVG_EPS))) {  /* series: error O(th^4) */
        A = 1 - th2 / 6;
        B = MVG_R(0.5) - th2 / 24;
    } else {
        mvg_real sn, cs;
        mvg_sincos(th, &sn, &cs);
        A = sn / th;
        B = (1 - cs) / th2;
    }
    mvg_skew3(w, S);
    mvg_mul3(S, S, S2);
    for (i = 0; i < 9; i++) R[i] = A * S[i] + B * S2[i];
    R[0] += 1; R[4] += 1; R[8] += 1;
    return MVG_OK;
}

mvg_status mvg_rot_rodrigues_from(const mvg_real R[9], mvg_real w[3])
{
    mvg_real q[4], vn, ang;
    mvg_status st = mvg_rot_to_quat(R, q);
    if (st != MVG_OK || !w) return MVG_EINVAL;
    vn = MVG_M(sqrt)(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    /* angle = 2 atan2(|v|, w), w >= 0: angle in [0, pi] */
    ang = 2 * mvg_atan2(vn, q[0]);
    if (vn > 0) {
        w[0] = ang * q[1] / vn; w[1] = ang * q[2] / vn; w[2] = ang * q[3] / vn;
    } else {
        w[0] = w[1] = w[2] = 0;
    }
    return MVG_OK;
}

mvg_status mvg_rot_from_quat(const mvg_real q[4], mvg_real R[9])
{
    mvg_real u[4], w, x, y, z;
    if (!q || !R || !MVG__FINITE(q, 4)) return MVG_EINVAL;
    memcpy(u, q, sizeof u);
    if (!(mvg__geom_unit(4, u) > 0)) return MVG_EINVAL;
    w = u[0]; x = u[1]; y = u[2]; z = u[3];
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
    return MVG_OK;
}

mvg_status mvg_rot_to_quat(const mvg_real R[9], mvg_real q[4])
{
    /* Shepperd's four cases, one table: in case c the largest of 4w^2,
     * 4x^2, 4y^2, 4z^2 is component c's, s = 2 sqrt(that); the other three
     * components are (R[a] + g R[b]) / s with g = -1 or +1 (x - y and
     * x + (-1) y are the same IEEE operation, so each case's arithmetic
     * is that of its formula written out).  Row c: the diagonal's signs in
     * 1 + d0 R0 + d1 R4 + d2 R8 (c > 0), then a, b, g of the components
     * in order, component c's left as is. */
    static const signed char tab[4][4][3] = {
        {{0, 0, 0}, {7, 5, -1}, {2, 6, -1}, {3, 1, -1}},
        {{7, 5, -1}, {1, -1, -1}, {1, 3, 1}, {2, 6, 1}},
        {{2, 6, -1}, {1, 3, 1}, {-1, 1, -1}, {5, 7, 1}},
        {{3, 1, -1}, {2, 6, 1}, {5, 7, 1}, {-1, -1, 1}}};
    mvg_real tr, s, u[4];
    int i, c;
    if (!R || !q || !MVG__FINITE(R, 9)) return MVG_EINVAL;
    tr = R[0] + R[4] + R[8];
    /* Shepperd: divide by the largest of 4w^2, 4x^2, 4y^2, 4z^2 */
    if (tr >= R[0] && tr >= R[4] && tr >= R[8]) c = 0;
    else if (R[0] >= R[4] && R[0] >= R[8]) c = 1;
    else if (R[4] >= R[8]) c = 2;
    else c = 3;
    if (c == 0) {
        s = 2 * MVG_M(sqrt)(1 + tr);
    } else {
        const signed char *d = tab[c][c];     /* the signs of R0, R4, R8 */
        s = 2 * MVG_M(sqrt)(MVG_M(fmax)(1 + (mvg_real)d[0] * R[0] + (mvg_real)d[1] * R[4] +
                                            (mvg_real)d[2] * R[8],
                                        MVG_EPS));
    }
    for (i = 0; i < 4; i++) {
        const signed char *e = tab[c][i];
        u[i] = i == c ? s / 4 : (R[e[0]] + (mvg_real)e[2] * R[e[1]]) / s;
    }
    if (u[0] < 0)
        for (i = 0; i < 4; i++) u[i] = -u[i];
    mvg__geom_unit(4, u);
    memcpy(q, u, sizeof u);
    return MVG_OK;
}

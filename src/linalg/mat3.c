/* src/linalg/mat3.c - fixed-size 3x3 and 3-vector helpers. */
#include "mvg/mat3.h"

mvg_real mvg_det3(const mvg_real A[9])
{
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

void mvg_adj3(const mvg_real A[9], mvg_real c[9])
{
    /* c = cof(A)^T, so A c = c A = det(A) I */
    c[0] = A[4] * A[8] - A[5] * A[7];
    c[1] = A[2] * A[7] - A[1] * A[8];
    c[2] = A[1] * A[5] - A[2] * A[4];
    c[3] = A[5] * A[6] - A[3] * A[8];
    c[4] = A[0] * A[8] - A[2] * A[6];
    c[5] = A[2] * A[3] - A[0] * A[5];
    c[6] = A[3] * A[7] - A[4] * A[6];
    c[7] = A[1] * A[6] - A[0] * A[7];
    c[8] = A[0] * A[4] - A[1] * A[3];
}

mvg_status mvg_inv3(const mvg_real A[9], mvg_real Ainv[9])
{
    mvg_real c[9], B[9], det, scale = MVG_R(1.0), inv, mx = MVG_R(0.0), s;
    int i, e;
    if (!A || !Ainv || !mvg_all_finite(A, 9)) return MVG_EINVAL;
    /* B = 2^-e A with max|b_ij| in [0.5, 1): exact, and det(B) can neither
     * overflow nor underflow for a regular matrix; A^-1 = 2^-e B^-1 */
    for (i = 0; i < 9; i++)
        if (MVG_M(fabs)(A[i]) > mx) mx = MVG_M(fabs)(A[i]);
    if (mx == MVG_R(0.0)) return MVG_ESINGULAR;
    (void)mvg_frexp(mx, &e);
    for (i = 0; i < 9; i++) B[i] = mvg_ldexp(A[i], -e);
    A = B;
    mvg_adj3(A, c);
    det = A[0] * c[0] + A[1] * c[3] + A[2] * c[6];
    for (i = 0; i < 3; i++) scale *= mvg_norm3(A + 3 * i);    /* Hadamard bound */
    if (!(MVG_M(fabs)(det) > MVG_R(8.0) * MVG_EPS * scale)) return MVG_ESINGULAR;
    inv = MVG_R(1.0) / det;
    s = mvg_ldexp(MVG_R(1.0), -e);
    for (i = 0; i < 9; i++) Ainv[i] = (c[i] * inv) * s;
    return MVG_OK;
}

void mvg_cross3(const mvg_real a[3], const mvg_real b[3], mvg_real c[3])
{
    mvg_real x = a[1] * b[2] - a[2] * b[1];
    mvg_real y = a[2] * b[0] - a[0] * b[2];
    mvg_real z = a[0] * b[1] - a[1] * b[0];
    c[0] = x;
    c[1] = y;
    c[2] = z;
}

void mvg_skew3(const mvg_real a[3], mvg_real S[9])
{
    mvg_real x = a[0], y = a[1], z = a[2];
    S[0] = MVG_R(0.0); S[1] = -z;          S[2] = y;
    S[3] = z;          S[4] = MVG_R(0.0); S[5] = -x;
    S[6] = -y;         S[7] = x;          S[8] = MVG_R(0.0);
}

void mvg_mul3(const mvg_real A[9], const mvg_real B[9], mvg_real C[9])
{
    mvg_real t[9];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            t[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    for (i = 0; i < 9; i++) C[i] = t[i];
}

void mvg_mul3v(const mvg_real A[9], const mvg_real x[3], mvg_real y[3])
{
    mvg_real t0 = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
    mvg_real t1 = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
    mvg_real t2 = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
    y[0] = t0;
    y[1] = t1;
    y[2] = t2;
}

void mvg_transpose3(const mvg_real A[9], mvg_real B[9])
{
    mvg_real t;
    B[0] = A[0]; B[4] = A[4]; B[8] = A[8];
    t = A[1]; B[1] = A[3]; B[3] = t;
    t = A[2]; B[2] = A[6]; B[6] = t;
    t = A[5]; B[5] = A[7]; B[7] = t;
}

mvg_real mvg_dot3(const mvg_real a[3], const mvg_real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

mvg_real mvg_norm3(const mvg_real a[3])
{
    mvg_real s = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    mvg_real mx, x, y, z;
    if (s <= MVG_REAL_MAX && s >= MVG_REAL_MIN / MVG_EPS) return MVG_M(sqrt)(s);
    if (s != s) return s;
    /* rescale for overflow / underflow */
    x = MVG_M(fabs)(a[0]); y = MVG_M(fabs)(a[1]); z = MVG_M(fabs)(a[2]);
    mx = x > y ? x : y;
    if (z > mx) mx = z;
    if (mx == MVG_R(0.0) || mx > MVG_REAL_MAX) return mx;
    x /= mx; y /= mx; z /= mx;
    return mx * MVG_M(sqrt)(x * x + y * y + z * z);
}

/* src/geom/util.c - small private helpers of the geom layer. */
#include "geom_internal.h"

mvg_real mvg__geom_det4_rows(const mvg_real *a, const mvg_real *b,
                        const mvg_real *c, const mvg_real *d)
{
    /* Laplace expansion along 2x2 minors of rows (a, b) and (c, d). */
    mvg_real s0 = a[0] * b[1] - a[1] * b[0], s1 = a[0] * b[2] - a[2] * b[0];
    mvg_real s2 = a[0] * b[3] - a[3] * b[0], s3 = a[1] * b[2] - a[2] * b[1];
    mvg_real s4 = a[1] * b[3] - a[3] * b[1], s5 = a[2] * b[3] - a[3] * b[2];
    mvg_real c5 = c[2] * d[3] - c[3] * d[2], c4 = c[1] * d[3] - c[3] * d[1];
    mvg_real c3 = c[1] * d[2] - c[2] * d[1], c2 = c[0] * d[3] - c[3] * d[0];
    mvg_real c1 = c[0] * d[2] - c[2] * d[0], c0 = c[0] * d[1] - c[1] * d[0];
    return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

int mvg__geom_levi(int i, int j, int k)
{
    if (i == j || j == k || i == k) return 0;
    /* even permutations of (0,1,2): 012, 120, 201 */
    return ((j - i + 3) % 3 == 1) ? 1 : -1;
}

mvg_real mvg__geom_unit(int n, mvg_real *v)
{
    mvg_real s = 0;
    int i;
    for (i = 0; i < n; i++) s += v[i] * v[i];
    s = MVG_M(sqrt)(s);
    if (s > 0)
        for (i = 0; i < n; i++) v[i] /= s;
    return s;
}

mvg_status mvg__geom_check_pts(int n, int c, const mvg_real *x, int ld)
{
    return mvg_check_mat_finite(n, c, x, ld);
}

void mvg__geom_proj(const mvg_real P[12], const mvg_real X[3], mvg_real y[3])
{
    int i;
    for (i = 0; i < 3; i++)
        y[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3];
}

int mvg__geom_reproj(const mvg_real P[12], const mvg_real X[3], const mvg_real x[2],
                mvg_real r[2], mvg_real J[6])
{
    mvg_real y[3], w;
    int i, k;
    mvg__geom_proj(P, X, y);
    if (!(y[2] != 0)) return 0;
    w = y[2];
    r[0] = y[0] / w - x[0];
    r[1] = y[1] / w - x[1];
    if (J)
        for (i = 0; i < 2; i++)
            for (k = 0; k < 3; k++)   /* d(y_i / w)/dX_k */
                J[3 * i + k] = (P[4 * i + k] - (y[i] / w) * P[8 + k]) / w;
    return 1;
}

int mvg__geom_collinear2(int n, const mvg_real *x, int ld, mvg_real tol)
{
    mvg_real cx = 0, cy = 0, sxx = 0, sxy = 0, syy = 0, tr, dt, disc, lmax, lmin;
    int i;
    if (n < 3) return 1;
    for (i = 0; i < n; i++) { cx += x[(size_t)i * ld]; cy += x[(size_t)i * ld + 1]; }
    cx /= (mvg_real)n; cy /= (mvg_real)n;
    for (i = 0; i < n; i++) {
        mvg_real dx = x[(size_t)i * ld] - cx, dy = x[(size_t)i * ld + 1] - cy;
        sxx += dx * dx; sxy += dx * dy; syy += dy * dy;
    }
    /* eigenvalues of the 2x2 scatter matrix = squared singular values */
    tr = sxx + syy;
    dt = sxx * syy - sxy * sxy;
    disc = MVG_M(sqrt)(MVG_M(fmax)(tr * tr / 4 - dt, MVG_R(0.0)));
    lmax = tr / 2 + disc;
    if (!(lmax > 0)) return 1;
    lmin = dt / lmax;           /* product of eigenvalues / larger one */
    return lmin <= tol * tol * lmax;
}

mvg_real mvg__geom_sign_unit(int n, mvg_real *v)
{
    mvg_real s, big = 0;
    int i, ib = 0;
    for (i = 0; i < n; i++)
        if (MVG_M(fabs)(v[i]) > big) { big = MVG_M(fabs)(v[i]); ib = i; }
    s = mvg__geom_unit(n, v);
    if (s > 0 && v[ib] < 0)
        for (i = 0; i < n; i++) v[i] = -v[i];
    return s;
}

mvg_real mvg__geom_sampson1(const mvg_real F[9], const mvg_real x1[2], const mvg_real x2[2])
{
    mvg_real a0 = F[0] * x1[0] + F[1] * x1[1] + F[2];   /* F x1   */
    mvg_real a1 = F[3] * x1[0] + F[4] * x1[1] + F[5];
    mvg_real a2 = F[6] * x1[0] + F[7] * x1[1] + F[8];
    mvg_real b0 = F[0] * x2[0] + F[3] * x2[1] + F[6];   /* F^T x2 */
    mvg_real b1 = F[1] * x2[0] + F[4] * x2[1] + F[7];
    mvg_real e = x2[0] * a0 + x2[1] * a1 + a2;          /* x2^T F x1 */
    mvg_real g = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    if (!(g > 0)) return 0;
    return MVG_M(fabs)(e) / MVG_M(sqrt)(g);
}

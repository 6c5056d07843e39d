/* src/geom/normalize.c - isotropic point normalization (Hartley). */
#include "mvg/normalize.h"
#include "geom_internal.h"
#include <string.h>

/* centroid c[d] and mean distance of the n points y_i = sc x_i of
 * dimension d (sc a power of two or 1: the arithmetic of x scaled
 * exactly); 0 on coincident points. */
static mvg_real centroid_spread(int n, int d, const mvg_real *x, int ld, mvg_real sc,
                                mvg_real *c)
{
    mvg_real md = 0, big = 0;
    int i, k;
    for (k = 0; k < d; k++) c[k] = 0;
    for (i = 0; i < n; i++)
        for (k = 0; k < d; k++) {
            mvg_real y = sc * x[(size_t)i * ld + k];
            c[k] += y;
            big = MVG_M(fmax)(big, MVG_M(fabs)(y));
        }
    for (k = 0; k < d; k++) c[k] /= (mvg_real)n;
    for (i = 0; i < n; i++) {
        mvg_real s = 0;
        for (k = 0; k < d; k++) {
            mvg_real e = sc * x[(size_t)i * ld + k] - c[k];
            s += e * e;
        }
        md += MVG_M(sqrt)(s);
    }
    md /= (mvg_real)n;
    /* spread at rounding level of the coordinates: coincident */
    if (!(md > 4 * MVG_EPS * big) || !(md > MVG_REAL_MIN)) return 0;
    return md;
}

mvg_status mvg__geom_similarity_2d(int n, const mvg_real *x, int ld, mvg_real sc, mvg_real T[9])
{
    mvg_real c[2], md = centroid_spread(n, 2, x, ld, sc, c), s;
    if (md == 0) return MVG_EDEGENERATE;
    s = MVG_M(sqrt)(MVG_R(2.0)) / md;
    T[0] = s; T[1] = 0; T[2] = -s * c[0];
    T[3] = 0; T[4] = s; T[5] = -s * c[1];
    T[6] = 0; T[7] = 0; T[8] = 1;
    return MVG_OK;
}

mvg_status mvg_normalize_2d(int n, const mvg_real *x, int ld, mvg_real T[9])
{
    if (!T || ld < 2 || mvg__geom_check_pts(n, 2, x, ld) != MVG_OK) return MVG_EINVAL;
    if (n == 0) return MVG_EDEGENERATE;
    return mvg__geom_similarity_2d(n, x, ld, MVG_R(1.0), T);
}

void mvg__geom_similarity_inverse(const mvg_real T[9], mvg_real Ti[9])
{
    Ti[0] = 1 / T[0]; Ti[1] = 0; Ti[2] = -T[2] / T[0];
    Ti[3] = 0; Ti[4] = 1 / T[4]; Ti[5] = -T[5] / T[4];
    Ti[6] = 0; Ti[7] = 0; Ti[8] = 1;
}

mvg_status mvg_normalize_inverse_2d(const mvg_real T[9], mvg_real Ti[9])
{
    mvg_real s;
    if (!T || !Ti || !MVG__FINITE(T, 9)) return MVG_EINVAL;
    s = T[0];
    if (!(s > 0) || T[4] != s || T[1] != 0 || T[3] != 0 || T[6] != 0 || T[7] != 0 || T[8] != 1)
        return MVG_EINVAL;
    mvg__geom_similarity_inverse(T, Ti);        /* T[4] = T[0] = s */
    if (!MVG__FINITE(Ti, 9)) return MVG_EINVAL;
    return MVG_OK;
}

mvg_status mvg_normalize_3d(int n, const mvg_real *X, int ld, mvg_real T[16])
{
    mvg_real c[3], md, s;
    int k;
    if (!T || ld < 3 || mvg__geom_check_pts(n, 3, X, ld) != MVG_OK) return MVG_EINVAL;
    if (n == 0) return MVG_EDEGENERATE;
    md = centroid_spread(n, 3, X, ld, MVG_R(1.0), c);
    if (md == 0) return MVG_EDEGENERATE;
    s = MVG_M(sqrt)(MVG_R(3.0)) / md;
    memset(T, 0, 16 * sizeof(mvg_real));
    for (k = 0; k < 3; k++) {
        T[5 * k] = s;
        T[4 * k + 3] = -s * c[k];
    }
    T[15] = 1;
    return MVG_OK;
}

mvg_status mvg_normalize_apply_2d(const mvg_real T[9], int n, const mvg_real *x, int ld,
                                  mvg_real *y, int ldy)
{
    int i;
    if (!T || !MVG__FINITE(T, 9) || T[6] != 0 || T[7] != 0 || T[8] != 1 || ldy < 2 ||
        (n > 0 && !y) || mvg__geom_check_pts(n, 2, x, ld) != MVG_OK)
        return MVG_EINVAL;
    for (i = 0; i < n; i++) {
        mvg_real a = x[(size_t)i * ld], b = x[(size_t)i * ld + 1];
        y[(size_t)i * ldy] = T[0] * a + T[1] * b + T[2];
        y[(size_t)i * ldy + 1] = T[3] * a + T[4] * b + T[5];
    }
    return MVG_OK;
}

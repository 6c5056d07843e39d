/* mvg/normalize.h - Hartley-style isotropic normalization of point sets.
 *
 * The transform moves the centroid to the origin and scales so that the
 * mean distance from it is sqrt(2) (2-D) or sqrt(3) (3-D).  Estimators built
 * on normalized points are de-normalized with T: e.g. F = T2^T Fn T1.
 * Statuses: MVG_OK; MVG_EINVAL (NULL, n < 0, ld too small, NaN/Inf);
 * MVG_EDEGENERATE (n == 0 or all points coincide to working precision).
 * No workspace; T untouched on failure.
 */
#ifndef MVG_NORMALIZE_H
#define MVG_NORMALIZE_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* n points x (n x 2, ld >= 2) -> similarity T (3x3, row-major) with
 * T (x_i, 1) the normalized point. */
mvg_status mvg_normalize_2d(int n, const mvg_real *x, int ld, mvg_real T[9]);
/* n points X (n x 3, ld >= 3) -> similarity T (4x4, row-major). */
mvg_status mvg_normalize_3d(int n, const mvg_real *X, int ld, mvg_real T[16]);
/* y_i = T x_i for the 2-D similarity T from mvg_normalize_2d (last row of T
 * must be (0, 0, 1)); y (n x 2, ldy >= 2) may alias x when ldy == ld.
 * MVG_EINVAL also when T's last row is not (0, 0, 1). */
mvg_status mvg_normalize_apply_2d(const mvg_real T[9], int n, const mvg_real *x, int ld,
                                  mvg_real *y, int ldy);

#ifdef __cplusplus
}
#endif
#endif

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
/* The inverse of a 2-D similarity T of mvg_normalize_2d (T = [s 0 a; 0 s
 * b; 0 0 1], s > 0) in closed form: Ti = [1/s 0 -a/s; 0 1/s -b/s; 0 0 1].
 * A general 3x3 inverse refuses such a T when s is far from 1 (image
 * coordinates of 1e6 or more, or far from their origin: its determinant
 * test sees the grading, not a singularity).  MVG_EINVAL: NULL, T not of
 * that form, s not finite and > 0.  Ti may not alias T. */
mvg_status mvg_normalize_inverse_2d(const mvg_real T[9], mvg_real Ti[9]);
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

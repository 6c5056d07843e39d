/* src/geom/geom_internal.h - private helpers shared by the geom modules
 * (mvg__ prefix, not installed). */
#ifndef MVG_GEOM_INTERNAL_H
#define MVG_GEOM_INTERNAL_H
#include "mvg/core.h"

/* 1 if all n entries of x are finite (x non-NULL). */
#define MVG__FINITE(x, n) mvg_all_finite((x), (size_t)(n))

/* det of the 4x4 matrix whose rows are r0..r3 (each 4 reals). */
mvg_real mvg__geom_det4_rows(const mvg_real *r0, const mvg_real *r1,
                        const mvg_real *r2, const mvg_real *r3);
/* Levi-Civita symbol eps_{ijk}, indices 0..2. */
int mvg__geom_levi(int i, int j, int k);
/* Scale v (n) to unit Euclidean norm; returns the old norm (0: unchanged). */
mvg_real mvg__geom_unit(int n, mvg_real *v);
/* Validate an n x c point array with leading dimension ld (ld >= c),
 * non-NULL when n > 0, all entries finite.  MVG_OK or MVG_EINVAL. */
mvg_status mvg__geom_check_pts(int n, int c, const mvg_real *x, int ld);
/* Homogeneous projection of Euclidean X[3] by P: y = P (X, 1). */
void mvg__geom_proj(const mvg_real P[12], const mvg_real X[3], mvg_real y[3]);
/* Reprojection residual of X[3] in P against x[2]: r = proj - x, and the
 * 2x3 Jacobian J (row-major, may be NULL) of r w.r.t. X.  Returns 0 when
 * the point is on the principal plane (depth 0; r, J untouched). */
int mvg__geom_reproj(const mvg_real P[12], const mvg_real X[3], const mvg_real x[2],
                mvg_real r[2], mvg_real J[6]);
/* 2-D points lie on one line (or coincide) at relative tolerance tol:
 * the smallest singular value of the centred n x 2 set <= tol * largest. */
int mvg__geom_collinear2(int n, const mvg_real *x, int ld, mvg_real tol);
/* The blocks the geom RANSACs take first, part of the allocation plans of
 * mvg_fundamental_ransac and mvg_homography_ransac (real or measuring ws):
 * the inlier copies c1, c2 (n x 2 each), the current and the new mask (n
 * each).  MVG_OK or MVG_ENOMEM. */
mvg_status mvg__geom_ransac_blocks(int n, mvg_arena *ws, mvg_real **c1, mvg_real **c2,
                              unsigned char **mask, unsigned char **mnew);

/* Scale v (n) to unit norm with its entry of largest magnitude positive;
 * returns the old norm (0: v unchanged). */
mvg_real mvg__geom_sign_unit(int n, mvg_real *v);
/* Hartley's normalizing similarity T (3 x 3: scale sqrt(2) / mean distance
 * about the centroid) of the n 2-D points y_i = sc x_i (x: n x 2, stride
 * ld; sc a power of two or 1, so that the arithmetic is that of x scaled
 * exactly; normalize.c, mvg_normalize_2d's).  MVG_OK, or MVG_EDEGENERATE
 * when the points coincide to the rounding of their coordinates (T
 * untouched). */
mvg_status mvg__geom_similarity_2d(int n, const mvg_real *x, int ld, mvg_real sc, mvg_real T[9]);
/* Ti = T^-1 for a similarity T = [a 0 b; 0 c d; 0 0 1] (normalize.c;
 * a = c for the normalizations): [1/a 0 -b/a; 0 1/c -d/c; 0 0 1]
 * unchecked (mvg_normalize_inverse_2d checks first). */
void mvg__geom_similarity_inverse(const mvg_real T[9], mvg_real Ti[9]);
/* The real roots of the monic cubic l^3 + a l^2 + b l + c in closed form,
 * unpolished (fundamental.c); returns their count, 1 or 3. */
int mvg__geom_cubic_monic(mvg_real a, mvg_real b, mvg_real c, mvg_real z[3]);
/* Sampson distance (pixels) of one match under F (x2^T F x1 = 0). */
mvg_real mvg__geom_sampson1(const mvg_real F[9], const mvg_real x1[2], const mvg_real x2[2]);

#endif

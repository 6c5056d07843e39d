/* mvg/camera.h - pinhole camera model: K, P = K[R|t], decomposition,
 * projection with projective depth, camera centre (Kanatani §2, Hartley §2).
 *
 * Conventions: P is 3x4 row-major (P[4*i + j]); K, R 3x3 row-major.  A
 * world point X maps to the camera frame as R X + t (Kanatani (6)) and to
 * the image as lambda u = P (X, 1) with u = (u, v, 1) (Kanatani (17)); the
 * camera centre is C = -R^T t (Kanatani (8)).  Hartley writes the same
 * camera as M = K(R | -R t_c) with t_c = C.
 *
 * Common statuses: MVG_EINVAL for a NULL pointer (other than documented
 * optional outputs), a negative count or leading dimension too small, or
 * NaN/Inf input.  Outputs are untouched on any non-OK status.
 */
#ifndef MVG_CAMERA_H
#define MVG_CAMERA_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* K from Kanatani's intrinsics, eq. (4):
 *   K = [f*gamma  f*gamma*tan(theta)  u0;  0  f  v0;  0 0 1]
 * f focal length (pixel rows), gamma aspect ratio, theta skew angle
 * (radians, 0 = no skew), (u0, v0) principal point.
 * MVG_EINVAL: f or gamma zero/non-finite, |theta| >= pi/2. */
mvg_status mvg_camera_k_kanatani(mvg_real f, mvg_real gamma, mvg_real theta,
                                 mvg_real u0, mvg_real v0, mvg_real K[9]);
/* Inverse of mvg_camera_k_kanatani: p = (f, gamma, theta, u0, v0) from an
 * upper-triangular K with K33 = 1 (as returned by mvg_camera_decompose).
 * MVG_EINVAL: K not upper triangular with K33 = 1 (to 8 eps), or K11/K22 zero. */
mvg_status mvg_camera_k_kanatani_params(const mvg_real K[9], mvg_real p[5]);
/* K from Hartley's intrinsics, eq. (1): K = [ku s pu; 0 kv pv; 0 0 1].
 * MVG_EINVAL: ku or kv zero or any input non-finite. */
mvg_status mvg_camera_k_hartley(mvg_real ku, mvg_real kv, mvg_real s,
                                mvg_real pu, mvg_real pv, mvg_real K[9]);

/* P = K [R | t]  (Kanatani (11)).  No checks on R being a rotation. */
mvg_status mvg_camera_compose(const mvg_real K[9], const mvg_real R[9],
                              const mvg_real t[3], mvg_real P[12]);

size_t mvg_camera_decompose_workspace(void);
/* Decompose a rank-3 P with a non-singular left 3x3 block M into
 *   P = scale * K [R | t]
 * by RQ of M (Hartley §2, §7 eq. (4)): K upper triangular with a positive
 * diagonal and K33 = 1, R a rotation (det R = +1), t, the centre C = -R^T t
 * and the scalar scale (its sign is sign(det M): a P from a left-handed
 * frame or with the "wrong" overall sign gives scale < 0).  Any output may
 * be NULL.  Workspace: mvg_camera_decompose_workspace() bytes.
 * Statuses: MVG_OK, MVG_EINVAL, MVG_ENOMEM, MVG_EDEGENERATE (M singular to
 * working precision: camera at infinity or rank(P) < 3). */
mvg_status mvg_camera_decompose(const mvg_real P[12], mvg_real K[9], mvg_real R[9],
                                mvg_real t[3], mvg_real C[3], mvg_real *scale,
                                mvg_arena *ws);

/* Homogeneous camera centre C (4, unit norm, last entry >= 0 when nonzero):
 * the null vector P C = 0, from the signed 3x3 minors of P (no workspace).
 * MVG_EDEGENERATE: rank(P) < 3 (all minors ~ 0). */
mvg_status mvg_camera_centre(const mvg_real P[12], mvg_real C[4]);

/* Project n Euclidean points X (n x 3, leading dim ldX >= 3): image points
 * x (n x 2, ldx >= 2) and projective depths depth[n] (may be NULL) with
 * depth_i (x_i, 1) = P (X_i, 1)  (Kanatani (17)).
 * MVG_EDEGENERATE: some point lies on the principal plane (depth 0 to
 * working precision); nothing is written. */
mvg_status mvg_camera_project(const mvg_real P[12], int n, const mvg_real *X, int ldX,
                              mvg_real *x, int ldx, mvg_real *depth);

/* Cheirality depth of a homogeneous point X (4) in P (Hartley's "depth",
 * invariant to the scales of P and X):
 *   *depth = sign(det M) (P X)_3 / (X_4 ||m^3||),  m^3 = row 3 of M.
 * Positive in front of the camera.  For a metric P = K[R|t] with det R = 1
 * it is the distance along the optical axis.  For X_4 = 0 (point at
 * infinity) MVG_EDEGENERATE.  Also MVG_EDEGENERATE when det M = 0. */
mvg_status mvg_camera_depth(const mvg_real P[12], const mvg_real X[4], mvg_real *depth);

#ifdef __cplusplus
}
#endif
#endif

/* mvg/rotation.h - rotations: Euler angles and incremental rotations about
 * a base rotation (Hartley §5), Rodrigues vectors, unit quaternions.
 *
 * R is 3x3 row-major.  Quaternions are q = (w, x, y, z), scalar first, and
 * represent R(q) = rotation by angle 2 acos(w) about (x, y, z).
 * Functions that take a rotation assume (do not check) R^T R = I, det R = 1.
 * Statuses: MVG_OK, MVG_EINVAL (NULL pointer or NaN/Inf input; for
 * quaternions also a zero quaternion).  Outputs may alias inputs; nothing is
 * written on failure.  No workspace.
 */
#ifndef MVG_ROTATION_H
#define MVG_ROTATION_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Euler angles a = (theta, phi, kappa), radians:
 *   Delta(a) = Rx(theta) Ry(phi) Rz(kappa)   (rotations about fixed x, y, z,
 * applied right to left; the photogrammetric omega-phi-kappa convention).
 * Rx(t) = [1 0 0; 0 c -s; 0 s c] and similarly for y, z. */
mvg_status mvg_rot_euler(const mvg_real a[3], mvg_real R[9]);
/* Angles of R in the convention above, phi in [-pi/2, pi/2]; at the gimbal
 * lock (|phi| = pi/2) theta is set to 0. */
mvg_status mvg_rot_euler_angles(const mvg_real R[9], mvg_real a[3]);
/* Hartley §5 incremental rotation: R = X Delta(a) for a base rotation X.
 * The caller re-bases (X <- R, a <- 0) after each accepted step; at a = 0
 * the derivatives dR/da_k are X [e_x]x, X [e_y]x, X [e_z]x. */
mvg_status mvg_rot_incremental(const mvg_real X[9], const mvg_real a[3], mvg_real R[9]);

/* Rodrigues: w = angle * unit axis; R = exp([w]x) (angle |w|). */
mvg_status mvg_rot_rodrigues(const mvg_real w[3], mvg_real R[9]);
/* Inverse: w with |w| in [0, pi] (stable near 0 and near pi). */
mvg_status mvg_rot_rodrigues_from(const mvg_real R[9], mvg_real w[3]);

/* R from a quaternion (normalized first; q need not be unit). */
mvg_status mvg_rot_from_quat(const mvg_real q[4], mvg_real R[9]);
/* Unit quaternion of R with w >= 0 (Shepperd's branch choice). */
mvg_status mvg_rot_to_quat(const mvg_real R[9], mvg_real q[4]);

#ifdef __cplusplus
}
#endif
#endif

/* mvg/resection.h - camera resection: the DLT camera matrix from >= 6
 * 3-D <-> 2-D correspondences with Hartley normalization (Hartley §6,
 * Sutherland), and its refinement by LM on the reprojection error.
 *
 * X: n x 3 world points (ldX >= 3); x: n x 2 image points (ldx >= 2).
 * Common statuses: MVG_EINVAL (NULL, n < 0, bad ld, NaN/Inf), MVG_ENOMEM,
 * MVG_EDEGENERATE (n < 6, coplanar or collinear world points, collinear
 * image points, rank-deficient system).  Outputs untouched on failure
 * except where stated.
 */
#ifndef MVG_RESECTION_H
#define MVG_RESECTION_H
#include "mvg/core.h"
#include "mvg/refine.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Bytes of arena mvg_resection_dlt(n, ...) takes (the rule of core.h;
 * n < 6 counts as 6; 0 for n < 0 or 2 n > INT_MAX).  With less it returns
 * MVG_ENOMEM, P untouched. */
size_t mvg_resection_dlt_workspace(int n);
/* P (3x4) with x_i ~ P (X_i, 1), minimizing the algebraic error of the
 * normalized DLT (SVD), de-normalized.  Scaled to unit Frobenius norm and
 * signed so that most points have positive projective depth
 * (P (X_i, 1))_3 > 0.  MVG_EDEGENERATE also when the world points are
 * coplanar (thickness <= sqrt(eps) of their spread after normalization),
 * the image points collinear (same test), or the second-smallest singular
 * value of the system is <= 64 eps times the largest. */
mvg_status mvg_resection_dlt(int n, const mvg_real *X, int ldX, const mvg_real *x, int ldx,
                             mvg_real P[12], mvg_arena *ws);

/* Bytes of arena mvg_resection_refine takes (exact, the rule of core.h). */
size_t mvg_resection_refine_workspace(void);
/* Refine P (in/out) by LM over its 12 entries minimizing the reprojection
 * error sum |proj(P X_i) - x_i|^2 (px^2; computed in Hartley-normalized
 * coordinates for conditioning, reported in pixels).  P keeps unit norm and
 * its sign on return.  opt NULL = defaults; rep may be NULL.  Workspace:
 * mvg_resection_refine_workspace() bytes (MVG_ENOMEM: P untouched).
 * MVG_EDEGENERATE: n < 6, coincident points, or a point on the principal
 * plane of the starting P (P untouched).  MVG_ECALLBACK: stopped by the
 * progress callback; P holds the best estimate so far.  Reaching max_iter
 * is MVG_OK (see rep->termination). */
mvg_status mvg_resection_refine(int n, const mvg_real *X, int ldX, const mvg_real *x,
                                int ldx, mvg_real P[12], const mvg_refine_options *opt,
                                mvg_refine_report *rep, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

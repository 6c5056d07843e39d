/* mvg/triangulate.h - triangulation of one point from >= 2 views: linear
 * (DLT, Kanatani (17)-(18) / HZ 12.2), iterative reprojection-error
 * refinement, and the point's cheirality in each view.
 *
 * Cameras: P holds nv camera matrices, P + 12 v for view v (3x4 row-major).
 * Observations: x (nv x 2, ldx >= 2), row v = the point in view v (pixels).
 * vis (nv, may be NULL = all visible): nonzero marks the views that see the
 * point; rows of x for other views are not read (may hold NaN).
 * Common statuses: MVG_EINVAL (NULL, nv < 0, ldx < 2, NaN/Inf in a used
 * P or x), MVG_ENOMEM, MVG_EDEGENERATE (fewer than 2 visible views,
 * coincident camera centres, point at infinity).  Outputs untouched on
 * any non-OK status except where stated.
 */
#ifndef MVG_TRIANGULATE_H
#define MVG_TRIANGULATE_H
#include "mvg/core.h"
#include "mvg/refine.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Bytes of arena mvg_triangulate_dlt(nv, ...) takes with every view
 * visible (an upper bound with fewer; the rule of core.h: 0 for nv < 0 or
 * 2 nv > INT_MAX).  The routine checks what its visible views need before
 * writing anything (MVG_ENOMEM, X untouched). */
size_t mvg_triangulate_dlt_workspace(int nv);
/* Linear triangulation: the homogeneous X minimizing |A X| where each
 * visible view adds the rows u p3 - p1, v p3 - p2 (scaled to unit norm),
 * by SVD; X (3) is the Euclidean point.  MVG_EDEGENERATE also when the
 * centres of all visible views coincide (to sqrt(eps) relative), when the
 * null space is not one-dimensional (rays coincide), or |X_4| <= 64 eps |X|
 * (point at infinity). */
mvg_status mvg_triangulate_dlt(int nv, const mvg_real *P, const mvg_real *x, int ldx,
                               const unsigned char *vis, mvg_real X[3], mvg_arena *ws);

/* Refine X (3, in/out) by LM on the reprojection error sum over visible
 * views of |proj(P_v X) - x_v|^2 (px^2).  opt NULL = defaults, rep may be
 * NULL.  No workspace.  MVG_EDEGENERATE: < 2 visible views, or X on the
 * principal plane of a visible view at the start (X untouched).
 * MVG_EINVAL also for invalid options.  MVG_ECALLBACK: progress stopped the
 * run; X holds the best point so far.  Reaching max_iter is MVG_OK (the
 * cost never increases; rep->termination says how it ended). */
mvg_status mvg_triangulate_refine(int nv, const mvg_real *P, const mvg_real *x, int ldx,
                                  const unsigned char *vis, mvg_real X[3],
                                  const mvg_refine_options *opt, mvg_refine_report *rep);

/* Cheirality of X (3) in each view: depth[v] (nv) = mvg_camera_depth of
 * (X, 1) in P_v for visible views, 0 for the others; *n_front (may be
 * NULL) = number of visible views with depth > 0.  MVG_EDEGENERATE: a
 * visible P has a singular left 3x3 block (nothing written). */
mvg_status mvg_triangulate_depths(int nv, const mvg_real *P, const mvg_real X[3],
                                  const unsigned char *vis, mvg_real *depth, int *n_front);

#ifdef __cplusplus
}
#endif
#endif

/* mvg/affine.h - 3-D reconstruction from affine cameras by factorization
 * (Kanatani, "Latest progress of 3-D reconstruction from multiple camera
 * images", §5 and Appendix C): the general framework C.1 steps 1-13 with
 * the orthographic (C.3), weak-perspective (C.4), paraperspective (C.5)
 * and generic (C.6) camera models.
 *
 * Conventions (Kanatani (49)): camera coordinates X_c = R_k X + t_k, so
 * t_k is the world origin (the centroid of the points) in view k and the
 * columns of R_k are the world axes seen from view k.  Image coordinates
 * are measured from the principal point, in the units of f (pixels).
 * The world frame is the one the factorization picks (the eigenvectors of
 * the metric matrix T): shape and rotations are recovered up to one common
 * rotation of the world, and - except for the orthographic model - up to
 * the depth/size scale that affine cameras cannot observe (weak and
 * paraperspective fix it through f and t_z, so S and t share one scale).
 * Two solutions are always returned: {R_k, S} and the mirror image
 * {R'_k = Omega_k R_k, S' = -S} (C.1 step 13, eq. (114)); affine images
 * cannot tell them apart.
 */
#ifndef MVG_AFFINE_H
#define MVG_AFFINE_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

typedef enum mvg_affine_model {
    MVG_AFFINE_ORTHOGRAPHIC = 0,   /* zeta = 1, beta = 0            (46) */
    MVG_AFFINE_WEAK_PERSPECTIVE,   /* zeta = t_z / f, beta = 0      (47) */
    MVG_AFFINE_PARAPERSPECTIVE,    /* zeta = t_z / f, beta = 1/t_z  (48) */
    MVG_AFFINE_GENERIC             /* zeta, beta unknown per view   (45) */
} mvg_affine_model;

/* Per-view and global diagnostics of mvg_affine_factorize. */
typedef struct mvg_affine_report {
    mvg_real sigma[4];     /* 4 largest singular values of the centred
                              trajectory matrix (sigma[3] ~ 0 for exact
                              affine data; 0 where 2M or N is smaller) */
    mvg_real T[9];         /* metric matrix T = A A^T (53), (124) */
    mvg_real residual;     /* RMS image residual of the reconstruction,
                              sqrt(sum |u - (Pi_k R_k s + u_C)|^2 / (N M)) */
} mvg_affine_report;

/* Arena bytes mvg_affine_factorize(m, n, ...) takes (exact, the rule of
 * core.h; the routine checks it all before writing anything); 0 for m < 1,
 * n < 1 or 2m > INT_MAX. */
size_t mvg_affine_factorize_workspace(int m, int n);

/* Affine factorization of N point trajectories over M views.
 * @param m      views M: >= 2 (orthographic), >= 3 (weak perspective,
 *               paraperspective), >= 5 (generic: one equation per view).
 * @param n      points N >= 4.
 * @param uv     N x 2M, row alpha = (x_1a y_1a ... x_Ma y_Ma) (110);
 *               ld >= 2M; finite; every point in every view.
 * @param f      M focal lengths (weak and paraperspective; ignored by the
 *               other models; may be NULL there). f_k > 0.
 * @param R, Rm  M x 9 each (row-major 3x3 per view): R_k and the mirror
 *               R'_k = Omega_k R_k (114); Rm may be NULL.
 * @param t      M x 3: t_k = (t_x, t_y, t_z).  t_z is indeterminate for the
 *               orthographic and generic models and returned as 0; for the
 *               generic model (t_x, t_y) = zeta_k (~t_x, ~t_y) (146).
 * @param S, Sm  N x 3 (ld 3): shape s_alpha (113) and s'_alpha = -s_alpha;
 *               Sm may be NULL.
 * @param P      may be NULL; M x 8, the 2x4 affine camera (Pi_k R_k | u_C,k)
 *               of each view, so that u_k,alpha = P_k (s_alpha, 1).  The
 *               mirror camera is (-Pi_k R_k | u_C,k).
 * @param rep    may be NULL; see mvg_affine_report.
 * @param ws     arena, mvg_affine_factorize_workspace(m, n) bytes suffice;
 *               given back before returning.
 * Outputs are written only on MVG_OK and must not overlap the inputs.
 * @return MVG_OK; MVG_EINVAL (NULL uv/R/t/S/ws, f NULL or f_k <= 0 where
 * needed, bad m, n or ld, NaN/Inf, unknown model); MVG_ENOMEM (arena too
 * small); MVG_EDEGENERATE (the trajectories span fewer than 3 dimensions,
 * too few views for the model, or the metric matrix T is not positive
 * semi-definite with rank 3 - e.g. the data do not fit the model);
 * MVG_ENOCONV (from the eigen/SVD kernels; not expected). */
mvg_status mvg_affine_factorize(int m, int n, const mvg_real *uv, int ld,
                                mvg_affine_model model, const mvg_real *f,
                                mvg_real *R, mvg_real *Rm, mvg_real *t,
                                mvg_real *S, mvg_real *Sm, mvg_real *P,
                                mvg_affine_report *rep, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif /* MVG_AFFINE_H */

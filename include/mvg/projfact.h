/* mvg/projfact.h - projective reconstruction by factorization (Kanatani,
 * "Latest progress of 3-D reconstruction from multiple camera images",
 * §4.5 and Appendix B): the primal method (Mahamud-Hebert, B.1) and the
 * dual method (Heyden et al., B.2).
 *
 * Both iterate on the 3M x N matrix W of (43), column alpha the stacked
 * z_ka x_ka, row 3k+i the vector v_k^(i) of (100):
 *   1. fit the 4-D subspace by the SVD of W (42): L = span of the first
 *      four left singular vectors (primal), L* = span of the first four
 *      right ones (dual);
 *   2. move the projective depths z_ka to bring each column (primal) or
 *      each view's row triple (dual) closest to the subspace: the largest
 *      eigenvector of A^alpha (96) (M x M) or B^k (106) (N x N).
 * The subspace residual (sum of squared distances (91) resp. (104), =
 * sum_{i>4} sigma_i^2 of W) never increases (Remark 27): both steps
 * minimise the same quantity.  Both A^alpha = G G^T (G: M x 4) and
 * B^k = H H^T (H: N x 12, rank <= 12) are low rank, so their leading
 * eigenvector is G y resp. H y with y the leading eigenvector of the 4 x 4
 * G^T G resp. the 12 x 12 H^T H: the dual step costs O(144 N) per view,
 * never an N x N eigenproblem.
 *
 * Conditioning: each view's image points are first normalized by a
 * similarity (centroid 0, mean distance sqrt 2; the role of Kanatani's
 * f0 scaling), x_ka = T_k (x, y, 1)^T, and the cameras are expressed back
 * in input coordinates, P_k = T_k^-1 P'_k.
 *
 * Output frame.  The factorization fixes its own projective frame: P (99)
 * resp. (109) and X (98) resp. (108) from the converged SVD, then every
 * camera (in input coordinates) and every point scaled by a positive
 * factor to unit Frobenius norm.  The signs are those of (97)/(107), so
 * P_k3 . X_a is the projective depth, positive for a real scene
 * (report n_behind counts the exceptions).  No camera is (I | 0) there
 * (ref_view = -1).  With options ref_view = r >= 0 the frame is changed by
 * the 4x4 H with P_r H = (I | 0) (H^-1 = [P_r; c_r^T], c_r the unit centre
 * of P_r; depths unchanged), so view r's camera is exactly (I | 0) and
 * ref_view = r, as mvg_recon_projective gives it: use that to feed the
 * Hartley stages of mvg/recon.h, which assume it.  Either way x ~ P_k X_a
 * in the input's pixel coordinates.
 *
 * Every point must be seen in every view (no missing data).
 */
#ifndef MVG_PROJFACT_H
#define MVG_PROJFACT_H
#include "mvg/core.h"
#include "mvg/tracks.h"
#include "mvg/recon.h"
#ifdef __cplusplus
extern "C" {
#endif

typedef enum mvg_projfact_method {
    MVG_PROJFACT_PRIMAL = 0,   /* B.1: per-point eigenproblems, M x M (96)   */
    MVG_PROJFACT_DUAL          /* B.2: per-view eigenproblems, N x N (106)    */
} mvg_projfact_method;

typedef enum mvg_projfact_termination {
    MVG_PROJFACT_NOT_RUN = 0,  /* failed before iterating                     */
    MVG_PROJFACT_CONV_EXACT,   /* residual at rounding level: exact data      */
    MVG_PROJFACT_CONV_RESID,   /* relative decrease of the residual <= tol    */
    MVG_PROJFACT_MAX_ITER,     /* max_iter depth updates (MVG_ENOCONV)        */
    MVG_PROJFACT_USER_STOP     /* progress returned nonzero (MVG_ECALLBACK)   */
} mvg_projfact_termination;

typedef struct mvg_projfact_options {
    mvg_projfact_method method;   /* MVG_PROJFACT_PRIMAL                      */
    mvg_real tol;                 /* stop when (r_{k-1} - r_k) <= tol r_{k-1}
                                     (1e-4); >= 0.  Exact data stop earlier,
                                     at the rounding level of the residual.
                                     On noisy data the residual keeps
                                     creeping down (1e-6..1e-5 relative per
                                     iteration, Remark 27's slow convergence)
                                     with no visible change of the
                                     reprojection error: a smaller tol mostly
                                     costs iterations                         */
    int max_iter;                 /* depth updates at most (1000); >= 0 (0:
                                     the z = 1 affine start, Remark 23)       */
    int ref_view;                 /* -1 (default): factorization frame; r in
                                     [0, M): change frame so P_r = (I | 0)    */
    /* Optional: called after each subspace fit with the iteration number
     * (0 = the z = 1 start) and the residual; nonzero stops the run with
     * MVG_ECALLBACK (outputs are then written from that fit). */
    int (*progress)(void *user, int iter, mvg_real residual);
    void *progress_user;
} mvg_projfact_options;

typedef struct mvg_projfact_report {
    /* in: caller-owned array for the residual history (may be NULL) and its
     * capacity; history[k] = residual after the k-th subspace fit (k = 0:
     * z = 1), the first min(count, history_cap) entries are written. */
    mvg_real *history;
    int history_cap;
    /* out: */
    int iterations;               /* depth updates done                        */
    int n_history;                /* subspace fits = iterations + 1            */
    mvg_real residual_initial;    /* residual at z = 1                         */
    mvg_real residual_final;      /* residual of the returned factorization    */
    mvg_real sigma[5];            /* leading singular values of the final W
                                     (sigma[4] = 0 where 3M or N is 4)         */
    mvg_real rms;                 /* reprojection RMS in input pixels,
                                     sqrt(sum |x - pi(P_k X_a)|^2 / (M N))     */
    mvg_real max_err;             /* largest reprojection error (pixels)       */
    int n_behind;                 /* (view, point) pairs with P_k3 . X_a <= 0
                                     in the output (0 for a real scene up to
                                     the sign of each point)                   */
    mvg_projfact_termination termination;
} mvg_projfact_report;

void mvg_projfact_options_default(mvg_projfact_options *o);

/* Arena bytes mvg_projfact_raw(m, n, ...) with this method takes (the rule
 * of core.h; the routine checks it all, the SVD's and the eigen kernel's
 * room included, before writing anything); mvg_projfact adds 2 m n reals
 * for its dense copy of the tracks (mvg_projfact_tracks_workspace).  0 for
 * m < 2, n < 5, 3m or 2n beyond INT32_MAX, or an unknown method; SIZE_MAX
 * on overflow. */
size_t mvg_projfact_workspace(int m, int n, mvg_projfact_method method);
/* Arena bytes mvg_projfact needs for t with this method (the options'
 * method; the defaults' is MVG_PROJFACT_PRIMAL); 0 for NULL t or bad
 * sizes. */
size_t mvg_projfact_tracks_workspace(const mvg_tracks *t, mvg_projfact_method method);

/* Projective factorization of N points seen in all of M views.
 * @param m, n   views M >= 2, points N >= 5.
 * @param xy     M x 2N, row k = (x_k0 y_k0 x_k1 y_k1 ...) pixels, ld >= 2N;
 *               finite; untouched.
 * @param o      options (NULL: defaults).
 * @param out    n_views = m, n_points = n; P [12 m], X [4 n] required;
 *               view_ok, point_ok may be NULL (set to 1 when given);
 *               ref_view is set (see the header comment).  Must not overlap
 *               xy.
 * @param rep    may be NULL; see mvg_projfact_report.
 * @param ws     arena, mvg_projfact_workspace(m, n, method) bytes suffice;
 *               given back before returning.
 * @return MVG_OK; MVG_EINVAL (NULL, m < 2, n < 5, ld < 2n, size mismatch
 *   with out, NaN/Inf, bad options);
 *   MVG_ENOMEM (arena too small); MVG_EDEGENERATE (a view whose points
 *   all coincide, or sigma_4 of W at the rounding level during the
 *   iteration, e.g. every view showing the same image); MVG_ENOCONV
 *   (max_iter reached before convergence: out and rep are written from the
 *   last fit, usable; not expected: the SVD or eigen kernel's own sweep
 *   limit, then out is untouched); MVG_ECALLBACK (progress stopped it: out and rep
 *   written from the last fit).  On MVG_EINVAL, MVG_ENOMEM and
 *   MVG_EDEGENERATE out is untouched (rep is written on MVG_EDEGENERATE). */
mvg_status mvg_projfact_raw(int m, int n, const mvg_real *xy, int ld,
                            const mvg_projfact_options *o, mvg_projective *out,
                            mvg_projfact_report *rep, mvg_arena *ws);

/* The same from tracks: every (view, track) pair must be observed exactly
 * once (n_obs = n_views n_tracks).  MVG_EINVAL also for a missing track
 * (any view not seeing any track), an out-of-range index, a duplicate or
 * a NaN/Inf coordinate. */
mvg_status mvg_projfact(const mvg_tracks *t, const mvg_projfact_options *o,
                        mvg_projective *out, mvg_projfact_report *rep, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

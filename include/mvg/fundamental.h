/* mvg/fundamental.h - two-view geometry: fundamental matrix (normalized
 * 8-point, 7-point, from two cameras, robust RANSAC), epipoles, epipolar
 * lines, Sampson and symmetric distances, the canonical camera pair
 * (Hartley §6), the essential matrix and its decomposition (Kanatani §3).
 *
 * Convention: x2^T F x1 = 0 for a match x1 (view 1) <-> x2 (view 2), in
 * homogeneous pixel coordinates x = (u, v, 1): F maps a view-1 point to its
 * epipolar line F x1 in view 2 (Hartley's u'^T F u = 0).  Kanatani writes
 * u1^T F u2 = 0 (eq. (19)); his F is the transpose of ours.  Points are
 * n x 2 arrays with leading dimension ld >= 2.  Every F returned has unit
 * Frobenius norm and its entry of largest magnitude positive.
 *
 * Common statuses: MVG_EINVAL (NULL pointer, n < 0, ld too small, NaN/Inf
 * input), MVG_ENOMEM (arena too small; nothing written), MVG_EDEGENERATE
 * (too few points, or a configuration that does not determine the answer:
 * coincident points, all points of a view collinear, coincident centres).
 * Outputs are untouched on any non-OK status; the arena is restored.
 *
 * Workspace: each mvg_xxx_workspace follows the rule of core.h (0 invalid,
 * SIZE_MAX overflow, else the bytes the routine takes, counting what its
 * SVDs, null vectors and minimal solvers take after it).  A routine checks
 * the whole amount before writing anything: with less it returns
 * MVG_ENOMEM.  The 8-point query is exact for n >= 9; the RANSAC query
 * covers both minimal solvers, whichever the options pick.
 */
#ifndef MVG_FUNDAMENTAL_H
#define MVG_FUNDAMENTAL_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Bytes of arena mvg_fundamental_8pt(n, ...) takes (n < 8 counts as 8;
 * 0 for n < 0). */
size_t mvg_fundamental_8pt_workspace(int n);
/* Normalized 8-point algorithm (Hartley normalization, linear solve by SVD,
 * rank 2 enforced by zeroing the smallest singular value, de-normalized).
 * n >= 8 matches.  MVG_EDEGENERATE: n < 8, or the linear system has a null
 * space of dimension > 1 (second-smallest singular value <= 64 eps * largest),
 * which includes all-collinear points in a view and coincident points.
 * Range: any finite coordinates from the normal range's low end
 * (MVG_REAL_MIN / MVG_EPS spread) to MVG_REAL_MAX / 4, the two images
 * independently: the matches are read scaled by exact powers of two and
 * the powers folded into the unit-norm F at the end.
 * MVG_EINVAL: F, ws NULL, n < 0, ld < 2, x1/x2 NULL with n > 0, NaN/Inf. */
mvg_status mvg_fundamental_8pt(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                               int ld2, mvg_real F[9], mvg_arena *ws);

size_t mvg_fundamental_7pt_workspace(void);
/* 7-point algorithm on exactly 7 matches: the 1, 2 or 3 real solutions of
 * det(a F1 + (1 - a) F2) = 0 go to F[9 * k], k < *nsol.  Rank 2 by
 * construction.  MVG_EDEGENERATE: the 7x9 system has rank < 7, or no real
 * root gives a usable F. */
mvg_status mvg_fundamental_7pt(const mvg_real *x1, int ld1, const mvg_real *x2, int ld2,
                               mvg_real F[27], int *nsol, mvg_arena *ws);

/* F of two finite cameras, Kanatani (20) in our convention:
 *   F_ij = sum eps_ikl eps_jmn det(P2^k; P2^l; P1^m; P1^n)
 * (P^k = row k).  MVG_EDEGENERATE: F ~ 0 (coincident centres or rank < 3). */
mvg_status mvg_fundamental_from_cameras(const mvg_real P1[12], const mvg_real P2[12],
                                        mvg_real F[9]);

size_t mvg_fundamental_epipoles_workspace(void);
/* Epipoles as unit homogeneous 3-vectors: F e1 = 0 (e1 in view 1, the image
 * of centre 2) and F^T e2 = 0 (e2 in view 2, Hartley's p').  Least-squares
 * null vectors by SVD, so F need not be exactly rank 2.  Either output may
 * be NULL.  MVG_EDEGENERATE: rank F < 2. */
mvg_status mvg_fundamental_epipoles(const mvg_real F[9], mvg_real e1[3], mvg_real e2[3],
                                    mvg_arena *ws);

/* Epipolar lines of n points: view == 1: x are view-1 points and
 * l_i = F (x_i, 1) are lines in view 2; view == 2: l_i = F^T (x_i, 1) in
 * view 1.  l (n x 3, ldl >= 3) scaled so l0^2 + l1^2 = 1 (l . (u, v, 1) is
 * then the signed distance in pixels).  MVG_EINVAL also for view not 1 or
 * 2; MVG_EDEGENERATE: some x_i is the epipole (line undefined). */
mvg_status mvg_fundamental_epilines(const mvg_real F[9], int view, int n, const mvg_real *x,
                                    int ld, mvg_real *l, int ldl);

/* First-order geometric (Sampson) distance of each match, in pixels:
 *   d_i = |x2^T F x1| / sqrt((F x1)_1^2 + (F x1)_2^2 + (F^T x2)_1^2 + (F^T x2)_2^2),
 * whose square is the Sampson error.  d_i = 0 when the gradient vanishes.
 * d (n) may not alias the points. */
mvg_status mvg_fundamental_sampson(const mvg_real F[9], int n, const mvg_real *x1, int ld1,
                                   const mvg_real *x2, int ld2, mvg_real *d);
/* Symmetric epipolar distance d_i = sqrt(dist(x2, F x1)^2 + dist(x1, F^T x2)^2),
 * pixels (a term whose line is undefined counts 0). */
mvg_status mvg_fundamental_symmetric(const mvg_real F[9], int n, const mvg_real *x1,
                                     int ld1, const mvg_real *x2, int ld2, mvg_real *d);

size_t mvg_fundamental_cameras_workspace(void);
/* Canonical camera pair of F (Hartley §6): P1 = (I | 0), P2 = (M | p') with
 * p' = e2 (F^T p' = 0) and F = [p']x M exactly for the rank-2 part of F.
 * M = -[p']x F + p' e1^T: the added p' e1^T (a choice of the plane at
 * infinity) does not change [p']x M and makes M non-singular.
 * MVG_EDEGENERATE: rank F < 2. */
mvg_status mvg_fundamental_cameras(const mvg_real F[9], mvg_real P1[12], mvg_real P2[12],
                                   mvg_arena *ws);

/* ----------------------------------------------------------- essential */

/* E = K2^T F K1 (for x2^T F x1 = 0 with calibrations K1, K2). */
mvg_status mvg_essential_from_fundamental(const mvg_real F[9], const mvg_real K1[9],
                                          const mvg_real K2[9], mvg_real E[9]);

size_t mvg_essential_decompose_workspace(void);
/* The four motions of E (HZ 9.6.2): with E = U diag(1,1,0) V^T (det U,
 * det V > 0) and W = [0 -1 0; 1 0 0; 0 0 1], R[9k] in {U W V^T, U W^T V^T},
 * t[3k] = +-u3 (unit), k = 0..3, each giving P2 = (R | t) with P1 = (I | 0)
 * and E ~ [t]x R.  MVG_EDEGENERATE: the two largest singular values of E
 * are not both nonzero (rank E < 2). */
mvg_status mvg_essential_decompose(const mvg_real E[9], mvg_real R[36], mvg_real t[12],
                                   mvg_arena *ws);

size_t mvg_essential_pose_workspace(void);
/* The motion (R, t) of view 2 (P2 = (R | t), P1 = (I | 0)) among the four of
 * mvg_essential_decompose that puts the most of the n matches (x1, x2 in
 * normalized coordinates K^-1 u) in front of both cameras: the cheirality
 * test of Kanatani Remark 14.  *n_front (may be NULL) gets that count.
 * MVG_EDEGENERATE: n == 0, rank E < 2, or no point in front in any. */
mvg_status mvg_essential_pose(const mvg_real E[9], int n, const mvg_real *x1, int ld1,
                              const mvg_real *x2, int ld2, mvg_real R[9], mvg_real t[3],
                              int *n_front, mvg_arena *ws);

/* -------------------------------------------------------------- RANSAC */

typedef struct mvg_ransac_options {
    mvg_real threshold;   /* inlier if Sampson distance <= threshold (px); 1.0 */
    int max_iter;         /* sample limit; 2000 */
    mvg_real confidence;  /* stop when P(all-outlier samples) < 1 - conf; 0.999 */
    uint64_t seed;        /* PRNG seed (deterministic runs); 1 */
    int minimal_7pt;      /* 1: 7-point samples (default), 0: 8-point samples */
    int max_refits;       /* refit-on-inliers rounds; 5 */
    /* optional: called after every sample; nonzero return stops the run
     * (the best model so far is refit and returned, report says so) */
    int (*progress)(void *user, int iter, int best_inliers);
    void *user;
} mvg_ransac_options;

typedef enum mvg_ransac_termination {
    MVG_RANSAC_CONFIDENCE = 0,  /* adaptive sample count reached */
    MVG_RANSAC_MAX_ITER,        /* max_iter samples drawn */
    MVG_RANSAC_USER_STOP        /* progress returned nonzero */
} mvg_ransac_termination;

typedef struct mvg_ransac_report {
    int iterations;         /* samples drawn */
    int n_inliers;          /* inliers of the returned F */
    int refits;             /* refit rounds done */
    mvg_real inlier_rms;    /* RMS Sampson distance over inliers (px) */
    mvg_ransac_termination termination;
} mvg_ransac_report;

void mvg_ransac_options_default(mvg_ransac_options *o);
/* Bytes of arena mvg_fundamental_ransac(n, ...) takes, for either
 * minimal solver (0 for n < 0): the refit's copies of the inliers (4 n
 * reals), two masks (n bytes each), the samples and the candidate and best
 * models (68 reals), and the solvers' own. */
size_t mvg_fundamental_ransac_workspace(int n);
/* Robust F: RANSAC over minimal samples (7- or 8-point), inliers by Sampson
 * distance, then the normalized 8-point refit on the inliers, repeated until
 * the inlier set stops changing (at most max_refits).  inlier (n, may be
 * NULL) gets 1/0 per match; report may be NULL; opt NULL = defaults.
 * MVG_EINVAL also for invalid options (threshold <= 0, max_iter < 1,
 * confidence outside (0, 1)).  MVG_EDEGENERATE: n < 8 or fewer than 8
 * inliers for the best model. */
mvg_status mvg_fundamental_ransac(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                                  int ld2, const mvg_ransac_options *opt, mvg_real F[9],
                                  unsigned char *inlier, mvg_ransac_report *report,
                                  mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

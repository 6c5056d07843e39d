/* mvg/recon.h - Euclidean reconstruction from uncalibrated views
 * (R. Hartley, "Euclidean Reconstruction from Uncalibrated Views", §5-§10).
 *
 * The pipeline (§10) runs six stages, each its own function here:
 *   1. mvg_recon_projective      projective reconstruction with missing data (§6)
 *   2. mvg_recon_quasi_affine    cheiral inequalities by LP -> plane v (§9)
 *   3. mvg_recon_k_from_plane    K from the plane at infinity (§8)
 *   4. mvg_recon_search          candidate planes in the cheiral region (§9, §10.3)
 *   5. mvg_recon_p2e             projective -> Euclidean LM over (K, v) (§7)
 *   6. mvg_recon_euclidean_ba    Euclidean bundle adjustment, shared K (§5)
 * and mvg_reconstruct_uncalibrated chains them.
 *
 * Conventions.
 *  - Cameras are 3x4 row-major, P = (A | p).  A projective reconstruction
 *    has its reference view's camera equal to (I | 0) (Hartley §6, M_0).
 *  - The projective-to-Euclidean transform is, Hartley (2),
 *        H^-1 = [K 0; -v^T K 1],   H = [K^-1 0; v^T 1],
 *    Euclidean cameras P_i H^-1 = s_i K (R_i | t_i), points H X_j.  So a
 *    plane v (3-vector) means the plane (v^T, 1) of the projective frame
 *    that H sends to infinity (§8).
 *  - Euclidean cameras: x ~ K (R X + t), K = [k_u s p_u; 0 k_v p_v; 0 0 1]
 *    (Hartley (1)); the reference view has R = I, t = 0.
 *  - K parameters are ordered (k_u, s, p_u, k_v, p_v) wherever a vector of
 *    five is used.
 * Scratch comes from the arena; every function gives it back.  Nothing is
 * written to outputs on MVG_EINVAL or MVG_ENOMEM.
 */
#ifndef MVG_RECON_H
#define MVG_RECON_H
#include "mvg/core.h"
#include "mvg/tracks.h"
#include "mvg/ba.h"
#ifdef __cplusplus
extern "C" {
#endif

struct mvg_kanatani_report;   /* mvg/kanatani.h */

/* Calibration constraints (Hartley §7 footnote 2), OR-ed into flags. */
#define MVG_RECON_ZERO_SKEW     1   /* s = 0                         */
#define MVG_RECON_SQUARE_PIXELS 2   /* k_u = k_v                     */
#define MVG_RECON_FIXED_PU      8   /* p_u held at the given point's u
                                       (stage 6 only: stage 5 leaves it
                                       free)                          */
#define MVG_RECON_FIXED_PV      16  /* p_v held at the given point's v
                                       (stage 6 only)                 */
#define MVG_RECON_FIXED_PP      (MVG_RECON_FIXED_PU | MVG_RECON_FIXED_PV)
                                    /* (p_u, p_v) held at a given point
                                       (stage 6 only); a test
                                       flags & FIXED_PP asks whether
                                       either coordinate is held      */

/* ------------------------------------------------------- reconstructions */

/* A projective reconstruction.  The caller owns the arrays. */
typedef struct mvg_projective {
    int n_views, n_points;
    mvg_real *P;              /* [12 n_views] cameras                        */
    mvg_real *X;              /* [4 n_points] homogeneous points             */
    unsigned char *view_ok;   /* [n_views] 1 = camera estimated (NULL: all)  */
    unsigned char *point_ok;  /* [n_points] 1 = point estimated (NULL: all)  */
    int ref_view;             /* the view whose camera is (I | 0)            */
} mvg_projective;

/* A Euclidean reconstruction.  The caller owns the arrays. */
typedef struct mvg_euclidean {
    int n_views, n_points;
    mvg_real K[9];            /* common calibration, K33 = 1                 */
    mvg_real *R;              /* [9 n_views] rotations                       */
    mvg_real *t;              /* [3 n_views] translations (x ~ K(RX + t))    */
    mvg_real *X;              /* [3 n_points] points                         */
    unsigned char *view_ok;   /* [n_views] (NULL: all)                       */
    unsigned char *point_ok;  /* [n_points] (NULL: all)                      */
} mvg_euclidean;

/* ---------------------------------- stage 1: projective reconstruction (§6) */

typedef struct mvg_recon_projective_options {
    int min_shared;           /* tracks the initial pair must share (>= 8; 8)  */
    int min_resection;        /* reconstructed points a view must see to be
                                 added by DLT resection (>= 6; 6)             */
    int pair_iter;            /* LM iterations refining the initial pair (30)  */
    int step_iter;            /* LM iterations of the intermediate bundles,
                                 whole-scene and local (10; 0 = none).  On
                                 the robust route, in double, they start at
                                 lambda 1e-5 and end after their first step
                                 when its actual cost decrease is within
                                 1 sigma^2 of the decrease its quadratic
                                 model predicted (recon_projective.c,
                                 proj_step_done); the final least-squares
                                 bundle without a gross error also starts
                                 at 1e-5, in both precisions (not
                                 Hartley's 1e-3)                           */
    int step_first;           /* an intermediate bundle of the whole scene
                                 follows every added view while at most this
                                 many views are estimated (10; >= 2) ...     */
    mvg_real step_growth;     /* ... then only once their number has grown
                                 by this fraction since the last one (0.5;
                                 0 = after every view), and not after the
                                 last view (the final bundles follow).  Each
                                 other added view gets a local bundle: its
                                 camera and the points it sees, the rest
                                 fixed (an 11-parameter reduced system).
                                 Keeps stage 1 at O(log n) whole-scene
                                 bundles instead of O(n) on long sequences.
                                 On the robust route, up to 2 step_first
                                 views, a bundle that would follow an added
                                 view is left out when it does not pay: no
                                 active observation's standardized error is
                                 above the robust threshold, the scene grew
                                 by less than 25% since the last whole
                                 bundle (while at most step_first views are
                                 estimated), and views are left to try
                                 (recon_projective.c, proj_step_skip)      */
    int final_iter;           /* LM iterations of the final bundle (100)       */
    mvg_real max_ray_ratio;   /* a point is triangulated only when the
                                 smallest/second singular value ratio of its
                                 DLT system is below this (0.1): rays too
                                 close to parallel are left for later        */
    mvg_ba_solver solver;     /* linear solver of the bundles (mvg/ba.h):
                                 MVG_BA_DENSE (default); MVG_BA_CG for a
                                 small arena (no stored Jacobian or reduced
                                 matrix: O(views + points), several times
                                 slower; its CG stops at a relative residual
                                 of 1e-3, inexact LM steps); MVG_BA_CHOLMOD
                                 in CHOLMOD builds (else MVG_EINVAL and a
                                 workspace query of 0); MVG_BA_AUTO, ba.h's
                                 rule by the number of views              */
    /* Robustness to gross mismatches (a real tracker's tracks). */
    int robust;               /* nonzero (default): the initial pair by RANSAC
                                 on F, each new view by RANSAC resection,
                                 every triangulated point tested, bundles
                                 with a Cauchy loss, outliers re-tested, a
                                 last least-squares bundle on the inliers;
                                 pure rotation and planar scenes named.  0:
                                 every observation is trusted (the plain
                                 Hartley §6 stage, as before)               */
    mvg_real inlier_threshold;/* px: an observation is an inlier when its
                                 reprojection error is at most this; 0
                                 (default): automatic, 5 times the robust
                                 noise estimate (noise_px in the report)     */
    uint64_t seed;            /* of the RANSAC samples (1)                     */
    int ransac_iter;          /* sample limit of each RANSAC (4000; >= 1: a pair
                                 at 40% mismatches has 36% consistent
                                 tracks, and 7-point samples need ~6000
                                 draws for 99% there)                      */
    mvg_real min_inlier_ratio;/* a view is added only when more than this
                                 fraction of its observations of
                                 reconstructed tracks are inliers (0.5: a
                                 view whose majority disagrees is left out) */
} mvg_recon_projective_options;

typedef struct mvg_recon_projective_report {
    int pair[2];              /* the initial pair (pair[0] is the reference)   */
    int pair_shared;          /* tracks the pair shares                        */
    int n_views_ok;           /* views with a camera                           */
    int n_points_ok;          /* tracks with a point                           */
    int n_obs_used;           /* observations in the final bundle              */
    int first_failed_view;    /* a view left out (-1: none)                    */
    mvg_real rms_before;      /* RMS reprojection error before / after the   */
    mvg_real rms_after;       /*   final bundle, in the input's units (px)     */
    int ba_iterations;        /* of the final bundle                           */
    mvg_status ba_status;
    /* robust mode (zero otherwise) */
    int n_outliers;           /* observations marked outliers (of estimated
                                 views; a left-out view's are not counted)  */
    mvg_real noise_px;        /* robust estimate of the image noise sigma (px) */
    mvg_real threshold_px;    /* inlier threshold used (px)                    */
    int pair_inliers;         /* tracks of the initial pair consistent with F  */
    int n_views_few_inliers;  /* views left out for too few inliers            */
    int few_inlier_view;      /* the first of them (-1: none)                  */
    unsigned degeneracy;      /* MVG_RECON_DEGEN_* bits (then MVG_EDEGENERATE) */
    mvg_real pair_gric[2];    /* GRIC of F and of H on the initial pair       */
    int n_restarts;           /* robust: starts from another initial pair (a
                                 start that left a third of the views out
                                 for too few inliers is tried again from the
                                 next candidate, up to 3 starts)             */
} mvg_recon_projective_report;

/* Geometry from which no Euclidean reconstruction can be had
 * (mvg_recon_projective_report.degeneracy, with MVG_EDEGENERATE). */
#define MVG_RECON_DEGEN_NO_PARALLAX 1u   /* every pair is explained by a
                                            homography conjugate to a rotation:
                                            a camera turning about its centre */
#define MVG_RECON_DEGEN_PLANAR      2u   /* every pair is explained by a
                                            homography: a planar scene (F, and
                                            so the projective frame, is not
                                            determined by the points)         */

void mvg_recon_projective_options_default(mvg_recon_projective_options *o);
/* An upper bound of the arena bytes mvg_recon_projective needs (SIZE_MAX on
 * overflow, 0 for invalid tracks or options). */
size_t mvg_recon_projective_workspace(const mvg_tracks *t,
                                      const mvg_recon_projective_options *o);

/* Projective reconstruction from tracks with missing data (Hartley §6,
 * §10 step 1).  Image points are normalized (one similarity for all views:
 * centroid 0, mean distance sqrt 2) for conditioning and the result is
 * expressed back in the input's coordinates.  The initial pair is the one
 * sharing the most tracks (among those within 90% of the most, the one with
 * the largest mean image displacement); its F (normalized 8-point) is
 * factored into (I | 0), (M | p') (§6), the shared points triangulated and
 * the pair refined by LM; then views are added one at a time, always the
 * one that sees the most reconstructed points, by DLT resection from >= 6
 * of them; a track gets its point (DLT) as soon as two of its views have
 * cameras; finally all cameras (12 entries stepped in 11 - the largest
 * held, a chart per bundle -; the reference held at (I | 0)) and
 * homogeneous points (4 entries in 3) are refined by the block-sparse LM.
 * Triangulation and resection are homogeneous (points may lie anywhere,
 * including near the plane at infinity of the projective frame).
 * Robust mode (o->robust, the default; src/recon/recon_robust.c): among
 * the pairs sharing >= 90% of the most tracks, up to 8 of the widest
 * median displacement get RANSAC on F (7-point samples, seeded by
 * o->seed) with the noise scale iterated from the consensus's Sampson
 * distances, and mvg_pair_degeneracy (mvg/homography.h: GRIC of F
 * against a homography); the pair with the most consistent tracks wins
 * (the widest within 90% of it), pairs a homography explains are skipped,
 * and if every tried pair is one the result is MVG_EDEGENERATE with
 * report->degeneracy NO_PARALLAX (the homographies are rotations) or
 * PLANAR.  Each new view: RANSAC over 6-point DLT resections (consensus
 * at four times the threshold: its points come from few views yet), refit on
 * the consensus; it is added only when more than min_inlier_ratio of its
 * observations of reconstructed tracks agree (else left out and counted
 * in n_views_few_inliers).  A track's point: the DLT of all its views
 * when every observation fits, else the two-view triangulation the most
 * observations agree with, refit on them.  After every bundle the noise
 * sigma is re-estimated (median of the leverage-standardized residual
 * norms over sqrt(2 ln 2), iterated within the threshold) and every
 * observation re-tested: inlier when its standardized error is at most
 * thr = 5 sigma (or the caller's inlier_threshold).  The final bundle,
 * when some inlier's standardized error is above thr at its start, runs a
 * few steps with a Cauchy loss (a = 2.385 sigma), else least squares,
 * re-tests with Hartley's cheirality signs too (an observation whose
 * depth sign disagrees with its camera's and point's is an outlier), then
 * (after the Cauchy steps, or when a verdict changed) least squares on
 * the inliers, re-tested once more.  inlier (n_obs, may be
 * NULL) gets 1 for the observations used (estimated view and point,
 * inlier).  Without robust mode every observation is trusted (the plain
 * §6 stage).
 * @param out  n_views, n_points must equal the tracks'; P, X, view_ok and
 *             point_ok must be given; ref_view is set.  Cameras are scaled
 *             to unit norm (the reference is exactly (I | 0)), points to
 *             unit norm.
 * @return MVG_OK (some views may be left out: view_ok, report);
 *   MVG_EINVAL (NULL, size mismatch, invalid tracks: see
 *   mvg_tracks_validate; invalid options); MVG_EDEGENERATE (no pair
 *   shares min_shared tracks (robust: consistent with F), its F is
 *   degenerate, or every pair tried is a homography: report->degeneracy);
 *   MVG_ENOMEM; an error of the final bundle other than MVG_ENOCONV. */
mvg_status mvg_recon_projective(const mvg_tracks *t, const mvg_recon_projective_options *o,
                                mvg_projective *out, unsigned char *inlier,
                                mvg_recon_projective_report *rep, mvg_arena *ws);

/* ---------------------------------------- stage 2: quasi-affine LP (§9) */

typedef struct mvg_recon_cheiral_report {
    int feasible[2];          /* [0]: det A' > 0 for all views, [1]: < 0     */
    mvg_real margin[2];       /* LP optimum delta for each (<= 0: infeasible) */
    mvg_real v[2][3];         /* plane of each LP                             */
    int lp_iterations[2];     /* mvg_lp_margin iterations of each           */
    int chosen;               /* which v was returned (0 or 1)                */
    int n_sign_conflicts;     /* observations whose depth sign disagrees with
                                 the eps_i eta_j chosen (noise or outliers)  */
    int n_conflict_points;    /* points with such an observation, left out of
                                 the inequalities (7) (0 when they are more
                                 than half the points: all kept)             */
    int n_rows;               /* inequalities (7) + (8) in each LP            */
} mvg_recon_cheiral_report;

size_t mvg_recon_quasi_affine_workspace(int n_views, int n_points, int n_obs);

/* Signs, then the cheiral LP (Hartley §9).  eps_i, eta_j = +-1 are chosen
 * so that every observed w_ij = (eps_i eta_j P_i X_j)_3 > 0 (by propagation
 * from the reference view, majority vote); each point is scaled to unit
 * norm; the inequalities (7) (v^T 1) X_j > 0 and (8) (1 + t_i^T v) det A_i
 * > 0, written without A_i^-1 as det A_i - v^T adj(A_i) p_i > 0 and scaled
 * to unit coefficient norm, get a margin delta: maximize delta subject to
 * a_r . pi >= delta over pi = pi_3 (v^T, 1) boxed to |pi_k| <= 1 and
 * delta <= 1, solved by mvg_lp_margin (mvg/lp_margin.h; a margin within
 * its tolerance counts as infeasible); both signs of det A' are solved and
 * the one with the larger margin is returned.  A point with an observation
 * that no sign choice makes positive (outlier, heavy noise) gets no
 * inequality (7) (report n_conflict_points), unless such points are more
 * than half of them.
 * @param t     the tracks (the visibility of each point)
 * @param pr    in/out: cameras and points are multiplied by eps_i, eta_j and
 *              the points normalized (the same projective reconstruction)
 * @param v     out: the plane of the quasi-affine reconstruction
 * @return MVG_OK; MVG_EINVAL; MVG_EINFEASIBLE (no sign has a positive
 *   margin: the reconstruction is not of a real scene - outliers);
 *   MVG_ENOMEM; MVG_ENOCONV (both LPs hit mvg_lp_margin's iteration cap). */
mvg_status mvg_recon_quasi_affine(const mvg_tracks *t, mvg_projective *pr,
                                  mvg_real v[3], mvg_recon_cheiral_report *rep,
                                  mvg_arena *ws);

/* ------------------------------------------------- stage 3: K from v (§8) */

typedef struct mvg_recon_kinf_info {
    mvg_real C[9];            /* C = K K^T of the result (on MVG_ENOTPD: the
                                 solved C, scaled to C33 = 1)                */
    mvg_real eig[6];          /* eigenvalues of X^T X, ascending (of the
                                 second, K-conjugated pass on MVG_OK)        */
    mvg_real null_ratio;      /* eig[0] / eig[1]: near 0 well determined,
                                 near 1 (the second direction is as good)
                                 C is not determined by the data            */
    int n_used;               /* views i != ref that contributed             */
} mvg_recon_kinf_info;

size_t mvg_recon_k_from_plane_workspace(int n_views);

/* K from the plane at infinity (Hartley §8).  For every estimated view
 * i != ref, B_i = alpha_i A_i (I + t_i v^T) = alpha_i (A_i - p_i v^T) with
 * det B_i = 1; the 9 equations C B_i^-T = B_i C (eq. (6)) in the six
 * entries of the symmetric C are stacked into X (9(N-1) x 6); C is the
 * eigenvector of X^T X of the least eigenvalue (Jacobi), K the upper
 * triangular Cholesky factor C = K K^T scaled to K33 = 1.  A second pass
 * solves the same equations for B'' = K1^-1 B K1 (K1 from the first), in
 * which C'' ~ I: the answer does not depend on the pixel units (float).
 * @param pr   projective reconstruction (only P, view_ok, ref_view read)
 * @param v    the plane (v^T, 1) that goes to infinity
 * @param K    out: calibration (written on MVG_OK only)
 * @param info out (may be NULL): C, eigenvalues, conditioning; written on
 *             MVG_OK, MVG_ENOTPD and MVG_ESINGULAR
 * @return MVG_OK; MVG_EINVAL (NULL, bad sizes, NaN, ref camera not (I|0));
 *   MVG_EDEGENERATE (fewer than two estimated views besides the reference:
 *   three views are the minimum, §8); MVG_ESINGULAR (some A_i - p_i v^T is
 *   singular: v passes through that camera's centre); MVG_ENOTPD (C is not
 *   positive definite: no K for this v, try another, §9); MVG_ENOMEM. */
mvg_status mvg_recon_k_from_plane(const mvg_projective *pr, const mvg_real v[3],
                                  mvg_real K[9], mvg_recon_kinf_info *info,
                                  mvg_arena *ws);

/* §8.1 affine information in place of the cheiral LP.  Points are
 * homogeneous 4-vectors of the projective frame. */

size_t mvg_recon_affine_workspace(void);
/* The vanishing point (on the plane at infinity) of two lines known to be
 * parallel in the scene, the first through a0, a1, the second through b0,
 * b1: their meeting point, in the least-squares sense when noise makes
 * them skew.  X[4] out (unit norm).  MVG_EDEGENERATE: the lines coincide
 * or a line's two points coincide.  Workspace mvg_recon_affine_workspace. */
mvg_status mvg_recon_vanishing_parallel(const mvg_real a0[4], const mvg_real a1[4],
                                        const mvg_real b0[4], const mvg_real b1[4],
                                        mvg_real X[4], mvg_arena *ws);
/* The point at infinity of the line through collinear points o, a, b whose
 * scene distances satisfy |OA| / |OB| = ra / rb (a and b on the same side
 * of o, ra != rb).  MVG_EDEGENERATE: a is not on the line o b, or the
 * points coincide.  No workspace. */
mvg_status mvg_recon_vanishing_ratio(const mvg_real o[4], const mvg_real a[4],
                                     const mvg_real b[4], mvg_real ra, mvg_real rb,
                                     mvg_real X[4]);
/* The plane v through n >= 3 points at infinity (least squares for n > 3):
 * (v^T, 1) Y_k = 0.  MVG_EDEGENERATE: n < 3, collinear points, or the
 * plane passes through the origin of the frame (the reference camera
 * centre). */
size_t mvg_recon_plane_from_points_workspace(int n);
mvg_status mvg_recon_plane_from_points(int n, const mvg_real *Y, mvg_real v[3],
                                       mvg_arena *ws);

/* ------------- stage 5's options and report (stage 4's search takes them) */

typedef struct mvg_recon_p2e_options {
    int flags;                /* MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS */
    int max_iter;             /* LM trial steps, accepted or not (default 200) */
} mvg_recon_p2e_options;

typedef struct mvg_recon_p2e_report {
    mvg_real initial_cost;    /* sum_i>0 ||alpha_i X_i - I||^2, eq. (5)       */
    mvg_real final_cost;
    int iterations;           /* trial steps taken (accepted or rejected)     */
    mvg_status lm_status;     /* MVG_ENOCONV: stopped at max_iter             */
} mvg_recon_p2e_report;

void mvg_recon_p2e_options_default(mvg_recon_p2e_options *o);
size_t mvg_recon_p2e_workspace(int n_views);

/* ------------------------------------ stage 4: search the cheiral region */

typedef struct mvg_recon_search_options {
    int n_candidates;         /* positive-definite candidates to refine (32)  */
    int max_tries;            /* planes drawn at most (5000)                  */
    int n_sweep;              /* best planes whose pencil f v is searched too
                                 (0..MVG_RECON_SEARCH_KEEP; 3)               */
    uint64_t seed;            /* PRNG seed (1)                                */
    int modulus;              /* 1: with exactly three views, also start
                                 stage 5 from every plane of the cheiral
                                 region the modulus constraint admits (1 in
                                 double; 0 in float, where its paths are
                                 lost on Table-1 scenes)                    */
    mvg_recon_p2e_options p2e;
} mvg_recon_search_options;

#define MVG_RECON_SEARCH_KEEP 8   /* refined candidates kept in the report */

typedef struct mvg_recon_search_report {
    int tried;                /* planes for which stage 3 was run             */
    int positive_definite;    /* ... of which gave a positive definite C      */
    int refined;              /* successful stage-5 runs                      */
    int fallback;             /* stage-5 runs started from a clipped C (no
                                 plane gave a positive definite one)         */
    int swept;                /* stage-5 runs started on the pencils f v      */
    int best;                 /* index (in order of refinement) of the winner;
                                 0 = the LP plane itself                     */
    mvg_real best_cost;       /* eq. (5) of the winner                        */
    mvg_real lp_cost;         /* eq. (5) from the LP plane (-1 if not PD)     */
    int n_kept;               /* refined candidates below, by eq. (5) ascending */
    mvg_real kept_K[MVG_RECON_SEARCH_KEEP][9];
    mvg_real kept_v[MVG_RECON_SEARCH_KEEP][3];
    mvg_real kept_cost[MVG_RECON_SEARCH_KEEP];
    int modulus_roots;        /* real and near-real roots of the modulus
                                 constraints (-1: not run)                  */
    int modulus_region;       /* ... inside the cheiral region              */
    int modulus_refined;      /* ... refined by stage 5                      */
    int modulus_lost;         /* of its 64 paths, those the tracker lost     */
} mvg_recon_search_report;

void mvg_recon_search_options_default(mvg_recon_search_options *o);
size_t mvg_recon_search_workspace(int n_views, int n_points);

/* Stage 3 + 5 from the LP plane v0 and from random planes of the region
 * the cheiral inequalities define (Hartley §9, §10 step 3): the
 * quasi-affine reconstruction (H0 from v0) is translated so the point
 * centroid is the origin, where the region is convex and bounded; planes
 * are drawn uniformly along random rays from its centre (the plane at
 * infinity of the quasi-affine frame); those with a positive-definite C
 * are refined by stage 5, and the lowest eq. (5) wins.  The draws stop at
 * n_candidates refines or, with more than four views, once 8 consecutive
 * refines have landed in the best candidate's basin (K within 1e-3 of
 * k_v; a refine elsewhere restarts the count): a cheaper basin that a
 * fraction p of the draws reach is then missed with probability
 * (1 - p)^8 (tests/test_search_stop.c).  If no plane gives a positive
 * definite C (the positive-definite set can be tiny with three views), stage 5 starts
 * from the 8 planes whose §8 system came closest to a solution, with K from
 * their C made positive definite by clipping its eigenvalues (all 8 are
 * refined).  With at most four views (three motions) the eq. (5) basin of
 * the true plane is narrow and the draws often land beside it; then the
 * n_sweep best refined planes v are also tried along two pencils, f v and
 * (v_1, v_2, f v_3), f = 2^(k/2) for 1/8 <= f <= 16 (K from the §8 system
 * at the new plane, the candidate's own K where that C is not positive
 * definite).  With exactly three estimated views and o->modulus, stage 5
 * also starts from every real or near-real root of the three modulus
 * constraints (src/recon/recon_modulus.c: all 64 paths of a total-degree
 * homotopy) that lies inside the region (every point and camera centre on
 * the side of the plane it has under v0), with K from the §8 system there
 * (clipped C if not positive definite): the basins the two motions admit,
 * beside the draws'; in the kept list they take, when it is full, the place
 * of an entry whose K repeats a cheaper one's (within 1e-3 k_v).  The
 * pipeline then takes every distinct kept candidate of three views through
 * stage 6 (not only n_final).  pr must satisfy
 * the sign conditions of stage 2 (call mvg_recon_quasi_affine first).
 * Workspace: mvg_recon_search_workspace(pr->n_views, pr->n_points) (its
 * tables - the report it fills, the fallback planes, the sweep's copy of
 * the kept candidates - the quasi-affine coordinates, and stages 3 and 5
 * one after another); rep may not lie in ws's free part.
 * @param v0    the LP plane
 * @param K, v  out: the winner
 * @return MVG_OK; MVG_EINVAL; MVG_ENOTPD (no plane of max_tries gave a
 *   positive-definite C); MVG_EDEGENERATE; MVG_ENOMEM. */
mvg_status mvg_recon_search(const mvg_tracks *t, const mvg_projective *pr,
                            const mvg_real v0[3], const mvg_recon_search_options *o,
                            mvg_real K[9], mvg_real v[3], mvg_recon_search_report *rep,
                            mvg_arena *ws);

/* ------------------------------------- stage 5: projective -> Euclidean (§7) */

/* Refine (K, v) by LM (Hartley §7): for each estimated view i != ref,
 * (A_i - p_i v^T) K = K'_i R_i by RQ (eq. (4)), X_i = K^-1 K'_i scaled by
 * alpha_i so that the squares of its diagonal sum to 3 and det > 0; the
 * residuals are the six upper-triangular entries of alpha_i X_i - I, eq.
 * (5).  8 parameters (fewer with the flags; a constrained entry of the
 * input K is overwritten by its constraint).  The LM is the library's small
 * dense one (normal equations with Jacobi-scaled Cholesky, forward-difference
 * Jacobian; src/recon/recon_p2e.c says why the normal equations suffice);
 * a trial step where a camera becomes singular is rejected.
 * @param K, v  in: start (e.g. from stage 3); out: the refined values
 * @return MVG_OK (also when the LM stopped at its iteration limit: see
 *   rep->lm_status); MVG_EINVAL (NULL, bad sizes, NaN, K not upper
 *   triangular with a positive diagonal and K33 = 1, max_iter < 1);
 *   MVG_EDEGENERATE (fewer than 2 views besides the reference); MVG_ENOMEM;
 *   MVG_ESINGULAR (a camera singular at the start); MVG_ENONFINITE (the
 *   result has k_u or k_v <= 0).  K, v untouched unless MVG_OK. */
mvg_status mvg_recon_p2e(const mvg_projective *pr, const mvg_recon_p2e_options *o,
                         mvg_real K[9], mvg_real v[3], mvg_recon_p2e_report *rep,
                         mvg_arena *ws);

size_t mvg_recon_upgrade_workspace(void);
/* Apply H = [K^-1 0; v^T 1] (Hartley (2)): each camera P_i H^-1 = s_i K'_i
 * Q_i (RQ); R_i = sign(s_i) Q_i (det +1), t_i = K^-1 p_i / s_i with s_i the
 * mean of diag(K^-1 K'_i) signed; points (H X_j) made inhomogeneous.  If
 * most observed depths come out negative the scene is replaced by its point
 * reflection (X -> -X, t -> -t), which has the same images.  eu->K = K.
 * out->n_views/n_points must equal pr's; view_ok/point_ok copied (when
 * both given).  A point on the plane v (at infinity) is marked not ok.
 * @return MVG_OK; MVG_EINVAL; MVG_ESINGULAR (a camera singular under H;
 *   out untouched); MVG_ENOMEM. */
mvg_status mvg_recon_upgrade(const mvg_tracks *t, const mvg_projective *pr,
                             const mvg_real K[9], const mvg_real v[3],
                             mvg_euclidean *out, mvg_arena *ws);

/* ----------------------------------- stage 6: Euclidean bundle adjustment (§5) */

typedef struct mvg_recon_ebundle_options {
    int flags;                /* MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS
                                 | MVG_RECON_FIXED_PU | MVG_RECON_FIXED_PV
                                 (both: MVG_RECON_FIXED_PP)                 */
    mvg_real pp[2];           /* the principal point (px, finite) whose
                                 coordinates FIXED_PU / FIXED_PV hold (0, 0;
                                 unused without) */
    int max_iter;             /* LM iterations (100)                           */
    int covariance;           /* nonzero (default): K standard deviations (a
                                 dense (5 + 6 views)^2 system in the arena;
                                 with MVG_BA_CG five CG solves in its own
                                 arena instead, mvg_ba_shared_covariance)    */
    mvg_ba_solver solver;     /* the bundle's linear solver, as in
                                 mvg_recon_projective_options (DENSE)        */
} mvg_recon_ebundle_options;

typedef struct mvg_recon_ebundle_report {
    mvg_real rms_before;      /* RMS reprojection error (input units, px)      */
    mvg_real rms_after;
    int iterations;
    mvg_status ba_status;     /* of the block-sparse LM (MVG_ENOCONV kept)     */
    int n_obs_used;
    int scale_view;           /* the view whose t coordinate fixes the scale   */
    int cov_ok;               /* k_sd valid                                    */
    mvg_real sigma;           /* residual standard deviation (px) used        */
    mvg_real k_sd[5];         /* standard deviations of (k_u, s, p_u, k_v, p_v)
                                 from the reduced normal equations (0 = fixed) */
    mvg_real k_corr_min_eig;  /* least eigenvalue of the correlation matrix of
                                 the free K parameters (near 0: a combination
                                 of them is not determined)                  */
    mvg_real k_weak_dir[5];   /* its eigenvector (over k_u, s, p_u, k_v, p_v)   */
} mvg_recon_ebundle_report;

void mvg_recon_ebundle_options_default(mvg_recon_ebundle_options *o);
/* Upper bound of the arena bytes (0: invalid input, SIZE_MAX: overflow). */
size_t mvg_recon_euclidean_ba_workspace(const mvg_tracks *t,
                                        const mvg_recon_ebundle_options *o);

/* Euclidean bundle adjustment with one shared K (Hartley §5, §10 step 5):
 * parameters K (k_u/k_v, s, p_u, k_v, p_v, with the flags' constraints
 * held: MVG_RECON_FIXED_PU holds p_u = o->pp[0], MVG_RECON_FIXED_PV
 * p_v = o->pp[1]), each camera's R as incremental Euler angles about its current
 * rotation (folded back after every step, §5) and t, and the points; the
 * reference view (R = I, t = 0: the first view with R = I and t = 0 in
 * io, else view 0) is held fixed, and the largest translation coordinate
 * of the view farthest from it fixes the scale.  Works in normalized image
 * coordinates internally; io keeps the input's units.
 * @param io  in: the start (from mvg_recon_upgrade); out: refined
 * @return MVG_OK (also on the iteration limit; rep->ba_status); MVG_EINVAL
 *   (also an unknown flag, or FIXED_PU / FIXED_PV with a non-finite pp);
 *   MVG_EDEGENERATE (fewer than 2 estimated views); MVG_ENOMEM; an LM
 *   failure (MVG_ENONFINITE). */
mvg_status mvg_recon_euclidean_ba(const mvg_tracks *t, const mvg_recon_ebundle_options *o,
                                  mvg_euclidean *io, mvg_recon_ebundle_report *rep,
                                  mvg_arena *ws);

/* ----------------------------------------------------------- the pipeline */

/* Warnings (bits of mvg_reconstruct_report.warnings). */
#define MVG_RECON_W_FEW_VIEWS     0x001u  /* fewer than 3 views: K undetermined (§8)   */
#define MVG_RECON_W_FEW_TRACKS    0x002u  /* fewer than 8 tracks in 2+ views           */
#define MVG_RECON_W_SHORT_VIEW    0x004u  /* a view sees < 6 tracks: left out          */
#define MVG_RECON_W_VIEW_LEFT_OUT 0x008u  /* a view could not be resected              */
#define MVG_RECON_W_IDENTICAL     0x010u  /* two views show identical images           */
#define MVG_RECON_W_COMMON_AXIS   0x020u  /* all relative rotations about one axis
                                             (§11.3): the scale along it and the K
                                             entries in k_weak are weakly determined */
#define MVG_RECON_W_WEAK_K        0x040u  /* a combination of K entries is poorly
                                             determined (k_weak, k_weak_dir)         */
#define MVG_RECON_W_KINF_ILL      0x080u  /* the §8 system has a second near-null
                                             direction at the final plane            */
#define MVG_RECON_W_SIGN_CONFLICT 0x100u  /* observations disagree with cheirality
                                             (outliers or heavy noise)               */
#define MVG_RECON_W_NO_CONV       0x200u  /* a bundle adjustment hit its limit         */
#define MVG_RECON_W_OUTLIERS      0x400u  /* observations rejected as mismatches
                                             (n_outliers, obs_inlier)              */
#define MVG_RECON_W_FEW_INLIERS   0x800u  /* a view left out: too few of its
                                             observations are inliers              */
#define MVG_RECON_W_NO_PARALLAX  0x1000u  /* pure rotation: no depth in any pair
                                             (returned with MVG_EDEGENERATE)       */
#define MVG_RECON_W_PLANAR       0x2000u  /* planar scene: F undetermined
                                             (returned with MVG_EDEGENERATE)       */
#define MVG_RECON_W_AMBIGUOUS    0x8000u  /* another stage-6 result with a different
                                             K fits within the noise (alt_*):
                                             the calibration is ambiguous          */
#define MVG_RECON_W_COLLINEAR    0x4000u  /* the camera centres lie on one line:
                                             the translation direction is common,
                                             depth along it and K weakly fixed     */

/* Static English text of one warning bit (never NULL). */
const char *mvg_reconstruct_warning_text(unsigned bit);

/* ------------------------------------------- the calibration model chosen
 *
 * With options.flags == 0 and options.calib_auto (the default) the
 * pipeline chooses the calibration model itself, from the nested ladder
 *   0 full K (5 parameters)  ->  1 zero skew (ZERO_SKEW)  ->
 *   2 zero skew, unit aspect (ZERO_SKEW | SQUARE_PIXELS)  ->
 *   3 the same with ONE principal-point coordinate held (... | FIXED_PU
 *     or ... | FIXED_PV: the weak one, rule below)  ->
 *   4 the same with the principal point held (... | FIXED_PP),
 * the richest model the data determine and that is physically plausible
 * (issue 21).  Each model m the ladder runs gets a verdict (figures
 * calib[m].verdict, MVG_RECON_CAND_*):
 *  - "determined": its final bundle (stage 6) converged and its K
 *    covariance (mvg_recon_ebundle_report) has no weak direction: every
 *    free K entry's standard deviation is at most 5% of its scale (k_u,
 *    k_v: themselves; s, p_u, p_v: k_v) and the least eigenvalue of the
 *    free entries' correlation matrix is at least 1e-3 (the k_weak rules of
 *    the warnings); a covariance that cannot be had (its system singular)
 *    means not determined, and with ebundle.covariance 0 only the
 *    convergence is judged;
 *  - "plausible" (mvg_recon_calib_figures.implausible == 0): K is finite,
 *    k_u, k_v > 0, and
 *      aspect  1/2 <= k_u / k_v <= 2: the widest pixel aspect in use is the
 *              2x anamorphic squeeze; the non-square video pixels of
 *              ITU-R BT.601 are 0.9-1.46 (Hartley's Table 2 uses 0.9);
 *      skew    |s| <= k_u / sqrt(3): the pixel axes at least 60 degrees
 *              apart (s = k_u tan theta, theta the axes' deviation from
 *              90 degrees, Kanatani eq. (4), mvg/camera.h); sensors are
 *              within a fraction of a degree of 90;
 *      field   the frame (options.image_size, else the observations'
 *              bounding box) seen under at most 150 degrees in each axis,
 *              2 atan(w / (2 k_u)) and 2 atan(h / (2 k_v)): a pinhole
 *              (rectilinear) lens does not reach it, the widest made
 *              have about 130 degrees across the diagonal;
 *      p       the principal point (the foot of the optical axis) within
 *              the frame grown by its own width and height on each side:
 *              at the frame's centre for a lens without shift, at most a
 *              third of the frame off with a shift lens, and the
 *              observations cover part of the image;
 *      regular with ebundle.covariance on, the K covariance exists (its
 *              system is not singular): a singular one means a K
 *              direction the data do not constrain at all where the
 *              bundle ended, a degenerate K (e.g. a focal length running
 *              to infinity, the affine limit);
 *  - the reference is the first model of the ladder (the richest) whose
 *    bundle converged to a plausible K (verdict REFERENCE); a model after
 *    it is accepted (ACCEPTED) when it converged to a plausible K and its
 *    cost increase over the reference is within the noise, the
 *    likelihood-ratio test
 *        chi2 = (C_m - C_r) / sigma_r^2 <= chi^2_0.99(d_m - d_r),
 *    C the sum of squared reprojection residuals (px^2) of the final
 *    bundle, sigma_r^2 = C_r / dof_r the reference's noise estimate, d the
 *    K parameters a model fixes (0, 1, 2, 3, 4), and C_r the lowest cost of
 *    the reference, the models accepted after it and the witnesses (below)
 *    before it (the ladder is nested:
 *    each of them is a point of the reference's model too, so the lowest
 *    is the best estimate of its optimum; a reference bundle that ended in
 *    a worse basin does not make the reductions look rejected); a model
 *    whose bundle stopped at its iteration limit (NOT_CONVERGED: a bundle
 *    at its limit at a plausible K first goes on, from where it stopped,
 *    to MVG_RECON_SETTLE_ITER times ebundle.max_iter steps in all, since
 *    its verdict needs its optimum), is at an implausible K (IMPLAUSIBLE)
 *    or whose run failed (FAILED) is neither a reference nor an answer.
 *    A converged model before the reference whose only implausibility is
 *    a singular K covariance is a witness: not an answer, but the first
 *    plausible model must pass the test above against the witnesses'
 *    lowest cost to become the reference (REJECTED otherwise).  Holding a
 *    truly free K direction costs nothing and passes; in single precision
 *    the covariance's pivot test (n MVG_EPS, chol.h) also fails on
 *    well-determined narrow-field scenes (Table 1 seeds 7, 10, 12), and
 *    there the reductions that fit far worse are rejected.  A later
 *    witness gets the same test against the witnesses' lowest cost; with
 *    no model accepted the answer is the last witness within its limit
 *    (before any, the full fit), reason NONE_PLAUSIBLE.
 *    The test's premise, an interior maximum-likelihood estimate of the
 *    richer model, fails where the motions leave a K combination free
 *    (rotations about one axis, Hartley §11.3): there the richer model's
 *    likelihood grows toward a degenerate K (the Oxford house: aspect
 *    ~40), and testing against it would reject every physical reduction;
 *  - starting at the full model, the ladder goes down while no accepted
 *    (or reference) model is determined, and stops at the first that is
 *    (calib_reason DETERMINED); else at its end the answer is the last
 *    accepted model (reason REJECTED when a model after it was rejected
 *    by the test, else LAST), and with no model accepted at all the last
 *    witness within its limit (below), else the full model, the best fit,
 *    reason NONE_PLAUSIBLE, its K not to be trusted.
 *    A rejected model does not stop the descent (a further one may fit
 *    better: its bundle can reach a basin the richer one missed).  Each
 *    model after the full one runs stages 3-6 under its constraints (as a
 *    forced model would), and a stage-6 continuation from the last
 *    accepted model (before any, the full model), the better of the two
 *    kept.
 * Model 3 holds the principal-point coordinate the data determine least:
 * of the K covariance of the answer so far (the last accepted model, or
 * the reference), the coordinate whose standard deviation is
 * the larger fraction of the frame's size along its axis, sd(p_u) / w
 * against sd(p_v) / h (the frame of "plausible" above; ties: p_v); the
 * other coordinate stays free.  (Rotations about one axis leave the
 * principal point's coordinate across that axis trading off against the
 * focal length and the rotations, Hartley §11.3: the Oxford house's p_v,
 * +-63 px, while its p_u is had to +-2 px.)  With no answer yet (no
 * model before it accepted: there is no estimate whose weak coordinate
 * could be named) or no covariance to read (ebundle.covariance 0, or it
 * singular) model 3 is not tried and the ladder goes on to model 4.  Model 3 is judged as any other (1 degree of
 * freedom against model 2), so when it is determined the ladder stops
 * there and model 4, holding a coordinate the data do determine, is not
 * run.
 * The held principal point of models 3 and 4 is options.principal_point when
 * principal_point_set, else the image centre ((w - 1) / 2, (h - 1) / 2,
 * pixel centres at integer coordinates) when image_size is given, else
 * the centre of the observations' bounding box (report calib_pp_source).
 * Nonzero options.flags force that model (no selection). */
#define MVG_RECON_CALIB_MODELS 5
#define MVG_RECON_SETTLE_ITER 10      /* a ladder model's bundle at its limit
                                         at a plausible K goes on to this
                                         many times ebundle.max_iter        */
#define MVG_RECON_ALT_MAX 3           /* alternative calibrations reported   */

#define MVG_RECON_CALIB_FORCED     0  /* options.flags (or calib_auto 0)     */
#define MVG_RECON_CALIB_DETERMINED 1  /* the chosen model is determined      */
#define MVG_RECON_CALIB_REJECTED   2  /* weak, but a further model's chi2 is
                                         above its limit: the data reject it */
#define MVG_RECON_CALIB_LAST       3  /* the last accepted model of the
                                         ladder, still weak (warnings say so) */
#define MVG_RECON_CALIB_NEXT_FAILED 4 /* (no longer returned: a failed run
                                         goes on down the ladder)            */
#define MVG_RECON_CALIB_NONE_PLAUSIBLE 5 /* no model converged to a plausible
                                         K: the last one with a result       */

/* A ladder model's verdict (figures.verdict) */
#define MVG_RECON_CAND_NOT_TRIED     0 /* not run: the ladder stopped before */
#define MVG_RECON_CAND_REFERENCE     1 /* the richest converged, plausible one */
#define MVG_RECON_CAND_ACCEPTED      2 /* chi2 against the reference in limit */
#define MVG_RECON_CAND_REJECTED_CHI2 3 /* chi2 above the limit               */
#define MVG_RECON_CAND_IMPLAUSIBLE   4 /* converged, K implausible (bits)    */
#define MVG_RECON_CAND_NOT_CONVERGED 5 /* its bundle stopped at its limit    */
#define MVG_RECON_CAND_FAILED        6 /* its run gave no result (status)    */
#define MVG_RECON_CAND_FORCED        7 /* a forced model (no selection)      */

/* Why a K is implausible (figures.implausible, OR-ed; rule above) */
#define MVG_RECON_IMPL_NONFINITE 0x1  /* K not finite, or k_u or k_v <= 0    */
#define MVG_RECON_IMPL_ASPECT    0x2  /* k_u / k_v outside [1/2, 2]          */
#define MVG_RECON_IMPL_SKEW      0x4  /* |s| / k_u above 1 / sqrt(3)         */
#define MVG_RECON_IMPL_FIELD     0x8  /* field of view above 150 degrees     */
#define MVG_RECON_IMPL_PP        0x10 /* principal point off the grown frame */
#define MVG_RECON_IMPL_SINGULAR  0x20 /* K covariance asked for but singular */

#define MVG_RECON_PP_NONE     0       /* no model held the principal point   */
#define MVG_RECON_PP_GIVEN    1       /* options.principal_point             */
#define MVG_RECON_PP_IMAGE    2       /* the centre of options.image_size    */
#define MVG_RECON_PP_OBS_BOX  3       /* the observations' bounding box centre */

/* One model's figures (report calib[m], m the ladder index above). */
typedef struct mvg_recon_calib_figures {
    int flags;                /* the model's MVG_RECON_* constraints           */
    int tried;                /* 1: its stages 3-6 ran; 0: not needed        */
    mvg_status status;        /* of its run (MVG_OK, or why it gave nothing)  */
    mvg_status ba_status;     /* of its final bundle (MVG_ENOCONV: the limit) */
    int n_fixed;              /* K parameters fixed against the full model    */
    int n_obs;                /* observations of its final bundle             */
    mvg_real cost;            /* C_m: sum of squared residuals (px^2)         */
    mvg_real rms;             /* px                                           */
    mvg_real sigma;           /* residual standard deviation (px)            */
    mvg_real chi2;            /* (C_m - C_r) / sigma_r^2 against the
                                 reference r = chi2_ref (0: none, or itself) */
    mvg_real chi2_limit;      /* chi^2_0.99(n_fixed - n_fixed(r)) (0: none)   */
    mvg_real k_rel_sd_max;    /* largest relative std. dev. of a free K entry */
    mvg_real k_corr_min_eig;  /* as in mvg_recon_ebundle_report               */
    mvg_real k_weak_dir[5];   /* its direction over (k_u, s, p_u, k_v, p_v)   */
    int determined;           /* 1: by the rule above                         */
    mvg_real K[9];            /* its calibration (px)                         */
    mvg_real k_sd[5];
    /* the plausibility rule (above), its figures whatever the verdict */
    int verdict;              /* MVG_RECON_CAND_*                             */
    int chi2_ref;             /* ladder index chi2 is against (-1: none)      */
    int implausible;          /* MVG_RECON_IMPL_* bits (0: plausible)         */
    mvg_real aspect;          /* k_u / k_v                                    */
    mvg_real skew_ratio;      /* |s| / k_u                                    */
    mvg_real field_deg;       /* the larger field of view of the frame (deg)  */
    mvg_real pp_offset;       /* principal point's offset from the frame's
                                 centre in frame sizes (the larger of the
                                 two axes; plausible <= 1.5)                */
} mvg_recon_calib_figures;

/* Static English words for a verdict, e.g. "accepted", "implausible" (never
 * NULL). */
const char *mvg_recon_calib_verdict_text(int verdict);
/* Static English words for the first implausibility bit set, e.g.
 * "aspect k_u/k_v outside [1/2, 2]" ("plausible" for 0; never NULL). */
const char *mvg_recon_calib_implausible_text(int bits);

/* Static English words for a weak direction over (k_u, s, p_u, k_v, p_v):
 * its one or two largest components, e.g. "p_v and k_v trade off" (never
 * NULL; "none" for a zero vector or NULL). */
const char *mvg_recon_k_weak_text(const mvg_real dir[5]);
/* Static name of a model's flags: "full", "zero-skew",
 * "zero-skew+square-pixels", "zero-skew+square-pixels+fixed-pv" (p_v held;
 * "fixed-pu": p_u held), "zero-skew+square-pixels+fixed-pp" (both), or for
 * other combinations the constraints joined with '+' ("fixed-pp", ...);
 * "unknown" for a bit outside ZERO_SKEW | SQUARE_PIXELS | FIXED_PP. */
const char *mvg_recon_calib_model_name(int flags);

typedef struct mvg_reconstruct_options {
    int flags;                /* MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS
                                 | MVG_RECON_FIXED_PU | MVG_RECON_FIXED_PV
                                 (both: FIXED_PP) for stages 5 and 6
                                 (FIXED_PU/PV: stage 6): nonzero forces the
                                 model; 0 with calib_auto: chosen (above)  */
    int calib_auto;           /* nonzero (default): choose the model when
                                 flags == 0; 0: the full K, no selection    */
    mvg_real image_size[2];   /* width, height (px; 0, 0 = unknown: the
                                 default)                                    */
    mvg_real principal_point[2]; /* held by FIXED_PU / FIXED_PV when
                                 principal_point_set                         */
    int principal_point_set;  /* 0 (default)                                */
    int run_bundle;           /* nonzero (default): stage 6                  */
    int n_final;              /* distinct stage-5 solutions (by K) taken
                                 through stage 6, the lowest reprojection
                                 error wins (3; the eq. (5) minimum is not
                                 always the maximum-likelihood basin; with
                                 three views and search.modulus: all of
                                 them, up to 2 MVG_RECON_SEARCH_KEEP)       */
    mvg_recon_projective_options proj;
    mvg_recon_search_options search;
    mvg_recon_ebundle_options ebundle;
    /* Optional: called at the start of each stage (1..6; with the
     * factorization method 1 projective, 2 DAQ, 3 bundle); nonzero return
     * stops the run with MVG_ECALLBACK. */
    int (*progress)(void *user, int stage);
    void *progress_user;
    int method;               /* for mvg_reconstruct (below):
                                 MVG_RECON_METHOD_HARTLEY (default): stages
                                 1-6, mvg_reconstruct_uncalibrated.
                                 MVG_RECON_METHOD_FACTORIZATION: Kanatani's
                                 route, mvg_kanatani_reconstruct
                                 (mvg/kanatani.h) with its defaults and this
                                 struct's flags, run_bundle, proj (for
                                 missing tracks: the sequential projective
                                 stage replaces factorization), search and
                                 ebundle; the report then holds stage,
                                 tracks, cheiral and search (of its
                                 fallback), ebundle and rms_stage6 - call
                                 mvg_kanatani_reconstruct for its own report.
                                 mvg_reconstruct_workspace follows this
                                 field; mvg_reconstruct_uncalibrated and
                                 its query mvg_reconstruct_uncalibrated_
                                 workspace accept only HARTLEY; the
                                 factorization route takes no FIXED_PP
                                 (MVG_EINVAL, workspace 0) and runs no model
                                 selection (the report's calib_no_selection
                                 says so)                                 */
    struct mvg_kanatani_report *kanatani_report;
                              /* optional out (NULL by default): with the
                                 factorization method, mvg_reconstruct also
                                 copies the route's own report
                                 (mvg/kanatani.h) here, written whenever
                                 the report is                             */
} mvg_reconstruct_options;

#define MVG_RECON_METHOD_HARTLEY       0
#define MVG_RECON_METHOD_FACTORIZATION 1

/* Caller-owned arrays (n = n_views, m = n_tracks). */
typedef struct mvg_reconstruct_result {
    mvg_real K[9];            /* out: calibration                             */
    mvg_real K_sd[5];         /* out: std. dev. of (k_u, s, p_u, k_v, p_v):
                                 K's upper-triangle entries K[0], K[1],
                                 K[2], K[4], K[5] in row-major order - the
                                 one order of every K standard deviation
                                 of the library (mvg_model.K_std too; in
                                 model.json the names k_u, skew, p_u, k_v,
                                 p_v).  0 when stage 6 gave none
                                 (report ebundle.cov_ok 0)                   */
    mvg_real *R;              /* [9 n] rotations                              */
    mvg_real *t;              /* [3 n] translations, x ~ K (R X + t)          */
    mvg_real *C;              /* [3 n] camera centres (may be NULL)           */
    mvg_real *X;              /* [3 m] points                                 */
    unsigned char *view_ok;   /* [n] required (NULL: MVG_EINVAL)              */
    unsigned char *point_ok;  /* [m] required (NULL: MVG_EINVAL)              */
    mvg_real *view_rms;       /* [n] RMS reprojection error per view (px; may
                                 be NULL)                                    */
    mvg_real rms;             /* out: overall RMS (px) of sqrt(dx^2 + dy^2)   */
    int ref_view;             /* out: the view with R = I, t = 0 (the first
                                 estimated view)                             */
    /* Robust mode's verdicts (options.proj.robust). */
    unsigned char *obs_inlier;/* [n_obs] 1 = the observation is an inlier of
                                 the final model, 0 = an outlier or one of a
                                 view or track not estimated (may be NULL)   */
    int *view_inliers;        /* [n] inlier observations per view (may be
                                 NULL); outliers = the view's count - this  */
    int n_outliers;           /* out: observations of estimated views and
                                 points that are outliers                    */
    mvg_real noise_px;        /* out: robust noise estimate (px)             */
    mvg_real threshold_px;    /* out: inlier threshold used (px)             */
} mvg_reconstruct_result;

typedef struct mvg_reconstruct_report {
    int stage;                /* last stage entered (1..6; 0: input checks)    */
    unsigned warnings;        /* MVG_RECON_W_* bits                            */
    mvg_tracks_info tracks;   /* the input check                               */
    int short_view;           /* a view with < 6 tracks (-1: none)             */
    int identical[2];         /* two identical views (-1: none)                */
    mvg_recon_projective_report proj;
    mvg_recon_cheiral_report cheiral;
    mvg_recon_search_report search;   /* of the winning region           */
    int search_sign;          /* which LP region (cheiral.feasible index) won  */
    int n_final_tried;        /* distinct candidates taken through stage 6     */
    mvg_recon_ebundle_report ebundle;
    mvg_real p2e_cost;        /* eq. (5) at the stage-5 solution               */
    mvg_real rms_stage5;      /* Hartley's Delta_2: RMS (px) after stage 5 of
                                 the cameras K (R_i | t_i) that (K, v) give,
                                 with every point re-triangulated by them
                                 (reprojection LM, cameras held)            */
    mvg_real rms_stage6;      /* Delta_3, after stage 6                        */
    mvg_real kinf_null_ratio; /* of the §8 system at the final plane           */
    mvg_real common_axis[3];  /* mean relative-rotation axis (world frame)     */
    mvg_real axis_spread_deg; /* largest angle of an axis from it              */
    unsigned k_weak;          /* bits 0..4: k_u, s, p_u, k_v, p_v weakly
                                 determined (relative std. dev. > 5%, or the
                                 weak correlation direction)                 */
    int n_outliers;           /* observations marked outliers in the result   */
    int n_readmitted;         /* outliers of stage 1 that fitted the final
                                 model and were taken back                   */
    mvg_real noise_px;        /* robust noise estimate (px)                    */
    mvg_real threshold_px;    /* inlier threshold used (px)                    */
    mvg_real centre_line_ratio;/* second / first singular value of the
                                 centred camera centres (W_COLLINEAR below
                                 0.02)                                        */
    int outliers_as_missing;  /* factorization route: outliers were removed
                                 as missing data and the sequential stage-1
                                 reconstruction used instead of
                                 factorization                               */
    /* The calibration model (above); chosen on Hartley's route only (the
     * factorization route: calib_no_selection at the end). */
    int calib_model;          /* MVG_RECON_* flags of the model returned      */
    int calib_index;          /* its ladder index (0..4; -1: forced off it)   */
    int calib_reason;         /* MVG_RECON_CALIB_*                            */
    mvg_real calib_pp[2];     /* the principal point whose coordinates
                                 FIXED_PU / FIXED_PV hold (px; both given
                                 whichever a model holds)                   */
    int calib_pp_source;      /* MVG_RECON_PP_*                               */
    mvg_recon_calib_figures calib[MVG_RECON_CALIB_MODELS];
                              /* each ladder model's figures (forced: [0]
                                 holds the forced model's)                 */
    /* The other candidates of the returned model's stage 6 (pl_finals: up
     * to n_final distinct stage-5 solutions): those whose K differs from
     * the answer's (some entry by more than 1% of k_v), by cost.  The
     * calibration is ambiguous (MVG_RECON_W_AMBIGUOUS) when one of them
     * has a plausible K (alt_implausible 0: the rule the ladder's
     * references meet), no more points behind a camera and a cost within
     * the noise:
     *     C_alt - C_best <= chi^2_0.99(free K entries) sigma^2,
     * C the bundle's sum of squared residuals (px^2), sigma the answer's
     * residual standard deviation.  Hartley's route only. */
    int ambiguous;            /* 1: MVG_RECON_W_AMBIGUOUS                     */
    mvg_real best_cost;       /* C of the answer's stage 6 (before the
                                 re-admission of outliers)                  */
    int n_alt;                /* alternatives below (0..MVG_RECON_ALT_MAX)    */
    mvg_real alt_K[MVG_RECON_ALT_MAX][9];
    mvg_real alt_cost[MVG_RECON_ALT_MAX];   /* C (px^2)                       */
    mvg_real alt_rms[MVG_RECON_ALT_MAX];    /* px                             */
    int alt_behind[MVG_RECON_ALT_MAX];      /* observations behind a camera   */
    int alt_implausible[MVG_RECON_ALT_MAX]; /* MVG_RECON_IMPL_* bits of its K
                                 by the ladder's rule ("plausible" above, in
                                 the same frame; SINGULAR: its bundle's K
                                 covariance asked for but singular); 0:
                                 plausible.  An implausible alternative is
                                 listed but never makes the calibration
                                 ambiguous                                 */
    int calib_no_selection;   /* 1: the route has no model selection - the
                                 factorization route (mvg_reconstruct with
                                 MVG_RECON_METHOD_FACTORIZATION), which
                                 estimates the K of options.flags (the full
                                 K when 0): calib_model those flags,
                                 calib_index their ladder index (-1: off the
                                 ladder), calib_reason MVG_RECON_CALIB_FORCED,
                                 calib_pp_source MVG_RECON_PP_NONE, and no
                                 figures: every calib[m].tried 0, ambiguous
                                 0, n_alt 0, best_cost 0 (absent, not
                                 measured zeros).  Written on every return of
                                 that route, failures too (not on the stage-0
                                 refusals of mvg_reconstruct: all zero).
                                 0: Hartley's route (calib_reason says whether
                                 the model was chosen or forced)           */
} mvg_reconstruct_report;

void mvg_reconstruct_options_default(mvg_reconstruct_options *o);

/* The uncalibrated pipeline with the method options->method chooses:
 * mvg_reconstruct_uncalibrated or Kanatani's route (see the method field).
 * Same result, same statuses (MVG_EINVAL also for an unknown method).  In
 * its own object file (src/recon/recon_method.c): a program that calls
 * only mvg_reconstruct_uncalibrated (and its query) does not link
 * Kanatani's code.
 *
 * One size query per entry point:
 *   mvg_reconstruct               <- mvg_reconstruct_workspace (follows
 *                                    o->method; NULL o: the defaults)
 *   mvg_reconstruct_uncalibrated  <- mvg_reconstruct_uncalibrated_workspace
 *                                    (HARTLEY only: 0 for another method)
 *   mvg_kanatani_reconstruct      <- mvg_kanatani_reconstruct_workspace
 * Each returns an upper bound of the arena bytes its entry takes with the
 * same tracks and options (0: invalid input or method, SIZE_MAX:
 * overflow).  mvg_reconstruct_method_workspace is the former name of
 * mvg_reconstruct_workspace, kept (same value).  Until this change
 * mvg_reconstruct_workspace was Hartley's only and gave 0 for the
 * factorization method.
 *
 * The report: whenever rep is not NULL, every return of the three entries
 * writes all of *rep - also MVG_EINVAL for a NULL or missing argument
 * (t, res, ws, res->R, res->t, res->view_ok, res->point_ok, res->X) or
 * an unknown method: then stage 0, warnings 0, short_view and identical
 * -1 (and o->kanatani_report, when given with the factorization method,
 * zeroed). */
size_t mvg_reconstruct_workspace(const mvg_tracks *t, const mvg_reconstruct_options *o);
size_t mvg_reconstruct_method_workspace(const mvg_tracks *t, const mvg_reconstruct_options *o);
mvg_status mvg_reconstruct(const mvg_tracks *t, const mvg_reconstruct_options *o,
                           mvg_reconstruct_result *res, mvg_reconstruct_report *rep,
                           mvg_arena *ws);
/* Upper bound of the arena bytes of mvg_reconstruct_uncalibrated (0:
 * invalid input or a method other than HARTLEY, SIZE_MAX: overflow). */
size_t mvg_reconstruct_uncalibrated_workspace(const mvg_tracks *t, const mvg_reconstruct_options *o);

/* Hartley's Euclidean reconstruction from uncalibrated views (§10): stages
 * 1-6 above, with the calibration model chosen as "the calibration model
 * chosen" above says (stages 3-6 again for each reduced model tried; the
 * workspace holds one more copy of the cameras and points for it).
 * Stages 2-5 run on the projective reconstruction in
 * normalized image coordinates (observations' centroid at 0, mean distance
 * sqrt 2; the reference camera stays (I | 0)), where K is of order 1: the
 * report's planes (cheiral, search) are in that frame, its K in pixels.  The result is in the frame of its reference view (the first
 * estimated view: R = I, t = 0), at the scale the projective frame gave.
 * With o->proj.robust (the default) stage 1 also gives its verdicts on
 * every observation (mvg_recon_projective); stages 2-6 then see the
 * inliers only; after stage 6 every observation is tested against the
 * final model (an inlier stays one while its point is in front of the
 * camera; an outlier comes back when it also reprojects within the
 * threshold, raised to 5 sigma of the final model's own residuals when
 * it fits less closely, unless the caller fixed it) and the bundle runs
 * again on the new set when it changed (twice at most): the result is the
 * least-squares estimate of the inliers res->obs_inlier lists, and no
 * point is behind a camera that sees it as an inlier.  Camera centres on
 * one line (second / first singular value < 0.02) are warned about.
 * @return MVG_OK (read report->warnings); MVG_EINVAL (NULL, size mismatch,
 *   NaN/Inf or out-of-range observation: report->tracks says which;
 *   options->method not MVG_RECON_METHOD_HARTLEY, a stage's options out of
 *   range, e.g. a bundle solver this build lacks; a flag other than
 *   ZERO_SKEW | SQUARE_PIXELS | FIXED_PU | FIXED_PV, or principal_point_set with a
 *   non-finite principal_point);
 *   MVG_EDEGENERATE (fewer than 3 usable views, too few tracks, coplanar
 *   points or identical views leaving the initial pair undetermined, pure
 *   rotation (MVG_RECON_W_NO_PARALLAX) or a planar scene
 *   (MVG_RECON_W_PLANAR), ...;
 *   report->warnings and report->stage say what); MVG_ENOTPD (no plane of
 *   the search gave a positive definite C = K K^T); MVG_EINFEASIBLE (the
 *   cheiral LP has no solution: not a real scene, outliers); MVG_ENOMEM;
 *   MVG_ECALLBACK.  On any failure result is untouched except
 *   view_ok/point_ok may not be. */
mvg_status mvg_reconstruct_uncalibrated(const mvg_tracks *t, const mvg_reconstruct_options *o,
                                        mvg_reconstruct_result *res,
                                        mvg_reconstruct_report *rep, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

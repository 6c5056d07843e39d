/* mvg/homography.h - plane-to-plane homographies of two views, and the
 * degeneracy tests of issue 16: does a pair of views determine F, or does a
 * homography explain its matches (no parallax: pure rotation, or a planar
 * scene)?  Model selection by GRIC (Torr 1998, "Geometric motion
 * segmentation and model selection", Phil. Trans. R. Soc. A 356).  Also the
 * shape of a 3-D point set (collinear / coplanar camera centres or points).
 *
 * Convention: x2 ~ H x1 for a match x1 (view 1) <-> x2 (view 2), points in
 * pixels (any common unit), homogeneous (u, v, 1).  Points are n x 2 arrays
 * with leading dimension ld >= 2 (row i at x + i * ld).  Every H returned
 * has unit Frobenius norm and its entry of largest magnitude positive.
 *
 * Common statuses: MVG_EINVAL (NULL pointer where one is required, n < 0,
 * ld too small, NaN/Inf input, invalid option), MVG_ENOMEM (arena too small;
 * nothing written), MVG_EDEGENERATE (too few points, or a configuration
 * that does not determine the answer; see each function).  Outputs are
 * untouched on any non-OK status unless stated; the arena is given back.
 * Output arrays must not alias the inputs.
 */
#ifndef MVG_HOMOGRAPHY_H
#define MVG_HOMOGRAPHY_H
#include "mvg/core.h"
#include "mvg/fundamental.h"
#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ DLT */

/* Arena bytes mvg_homography_dlt(n, ...) takes (exact, the rule of
 * core.h; the system has max(2n, 9) rows); 0 for n < 0 or 2n > INT_MAX. */
size_t mvg_homography_dlt_workspace(int n);
/* Normalized DLT (Hartley normalization of each view, mvg_normalize_2d;
 * the 2n x 9 system of x2 x (H x1) = 0, two rows per match; unit null
 * vector by SVD; de-normalized H = T2^-1 Hn T1).  n >= 4 matches; the
 * least-squares (algebraic) fit for n > 4.
 * MVG_EDEGENERATE: n < 4; coincident points in a view; the system has a
 * null space of dimension > 1 (8th singular value <= 64 eps * largest:
 * e.g. three collinear of four points in both views, all points collinear);
 * or the solution is singular (|det Hn| <= 1024 eps with |Hn|_F = 1: e.g.
 * three of four points collinear in one view only). */
mvg_status mvg_homography_dlt(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                              int ld2, mvg_real H[9], mvg_arena *ws);

/* ------------------------------------------------------------ distances */

/* Sampson (first-order geometric) distance of each match to the variety
 * x2 ~ H x1 in the 4-D space (u1, v1, u2, v2), pixels:
 *   r = (y0 - u2 y2, y1 - v2 y2), y = H (u1, v1, 1), J = dr/d(u1, v1, u2, v2),
 *   d_i^2 = r^T (J J^T)^-1 r        (HZ 4.2.6; two constraints),
 * comparable with the F Sampson distance (one constraint) in a GRIC.
 * Invariant to the scale and sign of H.  d_i = MVG_REAL_MAX where J J^T is
 * singular (only if H x1 is at infinity and H's upper-left block is
 * singular there).  d (n) must not alias the points; no workspace. */
mvg_status mvg_homography_sampson(const mvg_real H[9], int n, const mvg_real *x1, int ld1,
                                  const mvg_real *x2, int ld2, mvg_real *d);
/* Symmetric transfer distance d_i = sqrt(|x2 - H x1|^2 + |x1 - H^-1 x2|^2)
 * (inhomogeneous, pixels); MVG_REAL_MAX where a point maps to infinity.
 * MVG_EDEGENERATE: H singular (mvg_inv3 fails); d untouched. */
mvg_status mvg_homography_transfer(const mvg_real H[9], int n, const mvg_real *x1, int ld1,
                                   const mvg_real *x2, int ld2, mvg_real *d);

/* --------------------------------------------------------------- RANSAC */

/* Arena bytes mvg_homography_ransac(n, ...) takes (the rule of core.h; the
 * refit on all n counted, and checked before anything is written): the
 * refit's copies of the inliers (4 n reals), two masks (n bytes each), the
 * samples and the candidate and best H (34 reals), and the DLT's own; 0 for
 * n < 0. */
size_t mvg_homography_ransac_workspace(int n);
/* Robust H: RANSAC over 4-point samples (a sample with three points
 * collinear in either view, |cross| <= 1e-3 |b - a| |c - a|, is skipped
 * and counts as drawn), inliers by Sampson distance (mvg_homography_sampson)
 * <= opt->threshold, adaptive sample count for opt->confidence, then the
 * normalized DLT on the inliers, repeated until the inlier set stops
 * changing (at most opt->max_refits).  The options and report are those of
 * mvg_fundamental_ransac (opt->minimal_7pt is ignored; report->inlier_rms
 * is the RMS H Sampson distance).  Deterministic for opt->seed.
 * inlier (n, may be NULL) gets 1/0 per match; report may be NULL; opt NULL
 * = mvg_ransac_options_default.
 * MVG_EINVAL also for invalid options (threshold <= 0, max_iter < 1,
 * confidence outside (0, 1), max_refits < 0).  MVG_EDEGENERATE: n < 4 or
 * fewer than 4 inliers for the best model (also when no sample gave a
 * model). */
mvg_status mvg_homography_ransac(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                                 int ld2, const mvg_ransac_options *opt, mvg_real H[9],
                                 unsigned char *inlier, mvg_ransac_report *report,
                                 mvg_arena *ws);

/* ----------------------------------------------------------------- GRIC */

/* Torr's geometric robust information criterion (Torr 1998):
 *   GRIC = sum_i rho(e2_i / sigma^2) + lambda1 d n + lambda2 k,
 *   rho(x) = min(x, lambda3 (r - d)),
 *   lambda1 = log r, lambda2 = log(r n), lambda3 = 2,
 * for n squared residuals e2 (>= 0; +Inf allowed: capped by rho) of a model
 * of dimension d with k parameters in a data space of dimension r
 * (r = 4 for two views; F: d = 3, k = 7; H: d = 2, k = 8).  Lower is
 * better.  MVG_EINVAL: NULL, n < 1, e2 NaN or negative, sigma not finite
 * and > 0, r < 1, d outside [0, r], k < 0.  No workspace. */
mvg_status mvg_gric(int n, const mvg_real *e2, int r, int d, int k, mvg_real sigma,
                    mvg_real *gric);
/* Both GRICs of the two-view models: F (d 3, k 7) with the F Sampson
 * distance, H (d 2, k 8) with the H Sampson distance, over the matches i
 * with use[i] != 0 (use NULL: all n), n in lambda2 the number used.
 * Either output may be NULL.  MVG_EINVAL as mvg_gric (F, H, points
 * non-finite; no match used).  No workspace. */
mvg_status mvg_gric_fh(const mvg_real F[9], const mvg_real H[9], int n, const mvg_real *x1,
                       int ld1, const mvg_real *x2, int ld2, const unsigned char *use,
                       mvg_real sigma, mvg_real *gric_f, mvg_real *gric_h);

/* ------------------------------------------------- rotation homography */

/* Whether H is conjugate to a rotation (H ~ K R K^-1, the infinite
 * homography of two views with one centre).  With Hs = H / cbrt(det H)
 * (det Hs = 1) a rotation's eigenvalues are {1, e^{+-i theta}}, so
 * tr(Hs) = tr(Hs^-1) = 1 + 2 cos theta.  That trace identity only says that
 * 1 is an eigenvalue, and it is weak: for a plane-induced
 * H = K (R + t n^T / d) K^-1 the gap tr(Hs) - tr(Hs^-1) is about
 * -2 delta theta^2 (delta the first-order change of the eigenvalue moduli,
 * O(|t| / d)), and cubic in n.t / d when R = I.  So the test is on the
 * eigenvalues themselves (roots of l^3 - tr l^2 + tr^-1 l - 1):
 *   eig_dev = max_k | |lambda_k| - 1 | <= tol,
 * first order in the translation; and H is not an elation: an elation
 * I + t n^T (n.t = 0: a translation parallel to a scene plane with no
 * rotation, e.g. level flight over the ground) has every eigenvalue 1 but
 * (Hs - I)^2 = 0.  The elation test, on Hn = T Hs T^-1 (T: Hartley
 * normalization of both views' points together, a similarity, so Hn is
 * still conjugate to R), calls H an elation when
 * |Hn - I|_F > 8 sqrt(eps) and |(Hn - I)^2|_F <= elation_tol |Hn - I|_F^2.
 * (A rotation by theta of a normalized camera has that ratio about 1/2 for
 * a roll and sqrt(2) / (a^2 + a^-2) for a pan, a = focal length / mean
 * point distance from the image centre: 0.5 at a = 1.4 (90-degree field),
 * 0.007 at a = 14 (telephoto, where pan and elation are hard to tell
 * apart).)  x1, x2 (n >= 1 matches) only give T; pass n = 0 for T = I.
 * Outputs (each may be NULL but is_rotation): trace_gap = tr Hs - tr Hs^-1,
 * eig_dev as above, theta the rotation angle (radians) from the complex
 * pair (acos((tr Hs - 1) / 2), clamped, when all three are real).
 * Tolerances (tested in tests/test_homography.c):
 * MVG_HOMOGRAPHY_ROTATION_TOL = 0.01: homographies estimated from rotation
 * scenes with 1-px noise (100 matches, 0.05-0.5 rad) have eig_dev below
 * 0.004; plane-induced ones off the ambiguous set are O(|t| / d) (0.26 in
 * the tests: about 19 in 20 exceed the tolerance).
 * MVG_HOMOGRAPHY_ELATION_TOL = 0.02: noisy elations (50 matches, 1 px,
 * 40% mismatches) reach 0.01 at most; pans of the Table-2 camera (a about
 * 4) are at 0.08.  A camera with a diagonal field of view under about 25
 * degrees (a > 8.4) panning without roll falls below 0.02 and is called
 * an elation (not a rotation).
 * MVG_EINVAL: NULL, non-finite, tolerances < 0.  MVG_EDEGENERATE: H
 * singular (det Hs undefined). */
#define MVG_HOMOGRAPHY_ROTATION_TOL MVG_R(0.01)
#define MVG_HOMOGRAPHY_ELATION_TOL MVG_R(0.02)
mvg_status mvg_homography_is_rotation(const mvg_real H[9], int n, const mvg_real *x1,
                                      int ld1, const mvg_real *x2, int ld2, mvg_real tol,
                                      mvg_real elation_tol, int *is_rotation,
                                      mvg_real *trace_gap, mvg_real *eig_dev,
                                      mvg_real *theta);

/* ------------------------------------------------- pair classification */

typedef enum mvg_pair_verdict {
    MVG_PAIR_GENERAL = 0,            /* F wins the GRIC: parallax, F determined */
    MVG_PAIR_HOMOGRAPHY_ROTATION,    /* H wins and is conjugate to a rotation:
                                        no translation (panning camera)       */
    MVG_PAIR_HOMOGRAPHY_PLANE        /* H wins, not a rotation: planar scene  */
} mvg_pair_verdict;

typedef struct mvg_pair_degeneracy_options {
    mvg_real threshold;     /* inlier threshold of both RANSACs (F and H
                               Sampson distance), matches' units; 3        */
    mvg_real sigma;         /* noise standard deviation (same units) in the
                               GRIC; 1                                     */
    mvg_real rotation_tol;  /* eigenvalue test of mvg_homography_is_rotation;
                               MVG_HOMOGRAPHY_ROTATION_TOL (0.01)          */
    mvg_real elation_tol;   /* MVG_HOMOGRAPHY_ELATION_TOL (0.02)           */
    mvg_real parallax_tol;  /* H also wins when the parallax (median H
                               residual of F's inliers) <= parallax_tol *
                               sigma; 2 (0: GRIC alone)                   */
    mvg_ransac_options ransac;  /* sample limit, confidence, seed, refits,
                               progress of both RANSACs (defaults of
                               mvg_ransac_options_default: 2000, 0.999, 1,
                               7-point, 5); its threshold is ignored      */
} mvg_pair_degeneracy_options;

typedef struct mvg_pair_degeneracy_report {
    mvg_pair_verdict verdict;
    int n_matches;          /* n                                            */
    int n_inliers_f;        /* inliers of F (0 when its RANSAC failed)      */
    int n_inliers_h;        /* inliers of H (0 when its RANSAC failed)      */
    int n_scored;           /* matches in the GRIC: inliers of F or of H    */
    mvg_status status_f;    /* mvg_fundamental_ransac's status (OK or
                               EDEGENERATE)                                */
    mvg_status status_h;    /* mvg_homography_ransac's status               */
    mvg_real gric_f;        /* GRIC of F over the scored matches; when only
                               one RANSAC succeeds, 0 for it and
                               MVG_REAL_MAX for the other                   */
    mvg_real gric_h;        /* GRIC of H (ditto)                            */
    mvg_real parallax;      /* median H Sampson distance over F's inliers
                               (matches' units; 0 if F failed, MVG_REAL_MAX
                               if only H failed)                            */
    mvg_real trace_gap;     /* of H (mvg_homography_is_rotation; 0 if none) */
    mvg_real eig_dev;       /* of H (ditto)                                 */
    int by_parallax;        /* 1: GRIC preferred F, the parallax guard
                               gave H                                       */
    mvg_real theta;         /* rotation angle from tr H, radians (ditto)    */
    mvg_real F[9];          /* the F found (zeros if none)                  */
    mvg_real H[9];          /* the H found (zeros if none)                  */
    mvg_ransac_report ransac_f, ransac_h;
} mvg_pair_degeneracy_report;

void mvg_pair_degeneracy_options_default(mvg_pair_degeneracy_options *o);
/* Arena bytes mvg_pair_degeneracy(n, ...) takes (the rule of core.h; both
 * RANSACs' room checked before anything is written): three masks (n bytes
 * each), n residuals, the report under construction and the RANSACs'
 * options (copied to *report at the end: report may not lie in ws's free
 * part), then the larger RANSAC's; 0 for n < 0. */
size_t mvg_pair_degeneracy_workspace(int n);
/* Classify a pair of views from its n matches.  Runs mvg_fundamental_ransac
 * and mvg_homography_ransac on the same matches with the same threshold and
 * seed, then GRIC (mvg_gric_fh) over the matches that at least one model
 * explains (inliers of F or H): matches neither explains are mismatches
 * under both hypotheses and say nothing about which is right; with rho
 * capped at 2 (F) and 4 (H) each would add 0.61 in favour of F, so 40%
 * mismatches would cancel the 0.46 per match by which a homography scene
 * favours H.
 * Verdict: H wins when gric_h <= gric_f, or when the parallax (median H
 * Sampson distance of F's inliers) is <= parallax_tol * sigma and at most a
 * quarter of F's inliers are not inliers of H.  The guard
 * is there because GRIC is a loose test at the sizes of a pair: with data
 * from a homography, sum(e_H^2 - e_F^2) / sigma^2 has mean ~n and sd
 * ~sqrt(2n) against GRIC's threshold ~1.39 n, so with 30 inliers F wins
 * about 15% of the time, and mismatches that the undetermined F of such a
 * scene absorbs push it further (measured on 50-match rotation scenes:
 * 4% at 0%, 23% at 40% mismatches).  The median is robust: under a
 * homography it is sigma sqrt(2 ln 2) = 1.18 sigma (measured at most
 * 1.64 sigma over 400 rotation scenes with up to 50% mismatches), while
 * Hartley's Table-2 pairs (sigma 1 px) have at least 7 sigma.  The quarter
 * keeps it off a dominant plane with parallax elsewhere (F determined; its
 * median is the plane's): the mismatches an undetermined F absorbs are
 * 10% of its inliers at a 3-sigma threshold, 17-20% at 5 sigma, with
 * 40-50% mismatches.  (GRIC itself needs about a fifth of the matches off
 * the plane: each favours F by about 1.8, each on it H by 0.46.)
 * Then HOMOGRAPHY_ROTATION when mvg_homography_is_rotation(H) (the options'
 * tolerances), HOMOGRAPHY_PLANE when not; GENERAL otherwise.  If only one
 * RANSAC succeeds that model wins.
 * What ROTATION means: H is conjugate to a rotation for SOME calibration.
 * From one pair with K unknown a plane seen from a translated centre gives
 * the same data whenever its H has unimodular eigenvalues (a codimension-1
 * set of motions: about 1 in 20 random motions towards a plane at
 * |t| / d = 0.26); PLANE is certain (no rotation explains H: the centre
 * moved).  Constant K is assumed (no zoom).
 * Regime: H wins when the parallax is below the noise: the GRIC's mean
 * per-match difference is e_H^2/sigma^2 - e_F^2/sigma^2 against
 * log 4 = 1.39, so a scene whose parallax is under about sigma comes out a
 * homography, on purpose: at that noise the data cannot fix F.  Noise-free
 * data with sigma set to 1 px and 0.06 px of parallax is a homography; with
 * sigma 0.001 px, GENERAL.
 * F_inliers, H_inliers (n, may be NULL) get each model's inlier flags;
 * report (required) is filled on MVG_OK and on MVG_EDEGENERATE.
 * Returns MVG_OK with the verdict in the report (a degenerate verdict is not
 * an error of this function: the caller names it); MVG_EDEGENERATE when no
 * verdict can be given: n < 8 matches, or neither RANSAC finds a model
 * (verdict GENERAL, counts 0); MVG_EINVAL (NULL, bad points, invalid
 * options: threshold, sigma not finite > 0, tolerances < 0, ransac options
 * as mvg_fundamental_ransac); MVG_ENOMEM (nothing written). */
mvg_status mvg_pair_degeneracy(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                               int ld2, const mvg_pair_degeneracy_options *o,
                               unsigned char *F_inliers, unsigned char *H_inliers,
                               mvg_pair_degeneracy_report *rep, mvg_arena *ws);

/* ------------------------------------------------- 3-D point set shape */

/* Singular values sv[0] >= sv[1] >= sv[2] >= 0 of the centred n x 3 point
 * set X (n x 3, ld >= 3), from the eigenvalues of its 3x3 scatter matrix
 * (mvg_eig_jacobi on a stack arena).  n == 0: all 0.  No workspace.
 * MVG_EINVAL: NULL, n < 0, ld < 3, non-finite. */
mvg_status mvg_points_shape(int n, const mvg_real *X, int ld, mvg_real sv[3]);
/* *yes = 1 when the points lie on one line: sv[1] <= tol sv[0] (also for
 * n <= 2 and coincident points).  Suggested tol MVG_POINTS_SHAPE_TOL
 * (0.01: off the line by 1% of the spread).  ratio (may be NULL) gets
 * sv[1] / sv[0] (0 when sv[0] == 0).  MVG_EINVAL as mvg_points_shape and
 * for tol outside [0, 1]. */
#define MVG_POINTS_SHAPE_TOL MVG_R(0.01)
mvg_status mvg_points_collinear(int n, const mvg_real *X, int ld, mvg_real tol, int *yes,
                                mvg_real *ratio);
/* *yes = 1 when the points lie on one plane: sv[2] <= tol sv[0] (also for
 * n <= 3); ratio gets sv[2] / sv[0]. */
mvg_status mvg_points_coplanar(int n, const mvg_real *X, int ld, mvg_real tol, int *yes,
                               mvg_real *ratio);

#ifdef __cplusplus
}
#endif
#endif

/* src/geom/homography_internal.h - private helpers of the homography and
 * GRIC modules (mvg__ prefix, not installed). */
#ifndef MVG_HOMOGRAPHY_INTERNAL_H
#define MVG_HOMOGRAPHY_INTERNAL_H
#include "mvg/core.h"
#include "mvg/fundamental.h"

/* Squared Sampson distance of one match under H (x2 ~ H x1); MVG_REAL_MAX
 * where it is undefined (see mvg_homography_sampson). */
mvg_real mvg__geom_hsampson2(const mvg_real H[9], const mvg_real x1[2], const mvg_real x2[2]);
/* RANSAC sample count for confidence conf with n_in of n inliers and
 * samples of k, at most cap (HZ 4.7.1). */
int mvg__geom_ransac_trials(int n_in, int n, int k, mvg_real conf, int cap);

/* The allocation plan of mvg_homography_ransac (and of its size query;
 * real or measuring ws): c1, c2 (n x 2), mask, mnew (n), tab (34 reals:
 * samples 8 + 8, candidate 9, best 9), then room for the DLTs on 4 and n
 * matches.  MVG_OK or MVG_ENOMEM. */
mvg_status mvg__geom_hransac_plan(int n, mvg_arena *ws, mvg_real **c1, mvg_real **c2,
                                  unsigned char **mask, unsigned char **mnew, mvg_real **tab);
/* The homography of the 4-point sample s1 -> s2 (4 x 2 each) in closed
 * form: MVG_OK (H written) or MVG_EDEGENERATE (H untouched). */
mvg_status mvg__geom_hminimal(const mvg_real *s1, const mvg_real *s2, mvg_real H[9]);
/* Nonzero when three points of the 4-point sample s1 or of s2 (4 x 2
 * each) are (nearly) collinear. */
int mvg__geom_hsample_bad(const mvg_real *s1, const mvg_real *s2);
/* The RANSAC loop of mvg_fundamental_ransac (h = 0) and of
 * mvg_homography_ransac (h = 1), src/geom/ransac.c: the arguments, outputs
 * and statuses of those entries (fundamental.h, homography.h). */
mvg_status mvg__geom_ransac_run(int h, int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                                int ld2, const mvg_ransac_options *opt, mvg_real M[9],
                                unsigned char *inlier, mvg_ransac_report *report,
                                mvg_arena *ws);

#endif

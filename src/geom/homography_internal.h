/* src/geom/homography_internal.h - private helpers of the homography and
 * GRIC modules (mvg__ prefix, not installed). */
#ifndef MVG_HOMOGRAPHY_INTERNAL_H
#define MVG_HOMOGRAPHY_INTERNAL_H
#include "mvg/core.h"

/* Squared Sampson distance of one match under H (x2 ~ H x1); MVG_REAL_MAX
 * where it is undefined (see mvg_homography_sampson). */
mvg_real mvg__geom_hsampson2(const mvg_real H[9], const mvg_real x1[2], const mvg_real x2[2]);
/* RANSAC sample count for confidence conf with n_in of n inliers and
 * samples of k, at most cap (HZ 4.7.1). */
int mvg__geom_ransac_trials(int n_in, int n, int k, mvg_real conf, int cap);

#endif

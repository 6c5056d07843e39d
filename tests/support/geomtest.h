/* tests/support/geomtest.h - synthetic multi-view scenes and comparisons
 * for the geom suites (test-only; tu_ prefix). */
#ifndef MVG_GEOMTEST_H
#define MVG_GEOMTEST_H
#include "mvg/core.h"
#include "mvg/tracks.h"

/* Random rotation (uniform via a Gaussian quaternion). */
void tu_random_rotation(mvg_rng *r, mvg_real R[9]);
/* R, t for a camera at centre C looking at the origin, rolled by roll. */
void tu_look_at(const mvg_real C[3], mvg_real roll, mvg_real R[9], mvg_real t[3]);

/* A scene: nv cameras at distance dist (+- 20%) around the origin, all
 * looking at it, K = (ku 800, kv 760, skew 3, pu 320, pv 240) perturbed;
 * np points uniform in the unit ball; x (nv * np * 2, view-major) their
 * images plus Gaussian noise sigma (px).  Cameras to P (nv * 12) and,
 * if not NULL, K (nv * 9), R (nv * 9), t (nv * 3). */
void tu_scene(mvg_rng *r, int nv, int np, mvg_real dist, mvg_real sigma, mvg_real *P,
              mvg_real *X, mvg_real *x, mvg_real *K, mvg_real *R, mvg_real *t);

/* Distance between a and b (n entries) up to scale and sign:
 * min |a/|a| -+ b/|b||. */
double tu_prop_err(const mvg_real *a, const mvg_real *b, int n);

/* Delta_1 of Hartley §11: the RMS 3-D distance between the estimated
 * points Xe and the true ones Xt (m x 3 each) over the points with ok[j]
 * (every point if ok is NULL) after the best similarity (Horn, with
 * scale).  A, B: 3 m reals of scratch each.  -1 when fewer than 3 points
 * count or the alignment fails. */
double tu_delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok,
                 mvg_real *A, mvg_real *B);

/* The outlier verdicts inl (n observations obs; inl[k] 0 = flagged an
 * outlier, including an observation of a view or track not estimated)
 * scored against the known mismatches bad[k], over the observations whose
 * view is not skip_view (-1: all).  Recall counts only the mismatches
 * displaced by more than min_disp px from their true image (disp[k]; one
 * within the noise of it cannot be told from a true observation);
 * precision counts every flagged mismatch as right. */
typedef struct tu_outlier_score {
    int n_bad;               /* mismatches counted                          */
    int tp, fp;              /* flagged: mismatches, true observations      */
    int n_far;               /* mismatches displaced by more than min_disp  */
    int far_missed;          /* of those, taken as inliers                  */
    double precision, recall;
} tu_outlier_score;
tu_outlier_score tu_outlier_score_of(int n, const mvg_obs *obs, const unsigned char *inl,
                                     const unsigned char *bad, const double *disp,
                                     double min_disp, int skip_view);

/* The bounds a robust reconstruction's verdicts and points are held to:
 * q's recall >= recall_min and precision >= precision_min, Delta_1 d1 <=
 * opt_ratio times the optimum d1s.  Prints each violation with what (the
 * scene's reproducer) and returns their number (0: all hold). */
int tu_outlier_check(const char *what, const tu_outlier_score *q, double d1, double d1s,
                     double recall_min, double precision_min, double opt_ratio);

#endif

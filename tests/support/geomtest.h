/* tests/support/geomtest.h - synthetic multi-view scenes and comparisons
 * for the geom suites (test-only; tu_ prefix). */
#ifndef MVG_GEOMTEST_H
#define MVG_GEOMTEST_H
#include "mvg/core.h"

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

#endif

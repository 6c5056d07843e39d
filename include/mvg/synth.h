/* mvg/synth.h - synthetic scenes of Hartley §11 (Tables 1 and 2).
 *
 * Points uniform in a ball, cameras at random directions around it at a
 * normally distributed distance, each with a random roll and its principal
 * ray through a random point of a small sphere about the centre, one
 * common calibration K (Hartley (1)), Gaussian pixel noise.  Deterministic
 * for a given mvg_rng state; the noise is drawn after all the geometry, so
 * two runs from the same seed that differ only in sigma see the same scene.
 *
 * Camera convention: x ~ K (R X + t), R a rotation (det +1), t = -R C with
 * C the camera centre (Hartley §2 writes M = K(R | -R t) with t the centre).
 */
#ifndef MVG_SYNTH_H
#define MVG_SYNTH_H
#include "mvg/core.h"
#include "mvg/tracks.h"
#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvg_synth_options {
    int n_views;            /* number of cameras (>= 1)                      */
    int n_points;           /* number of 3-D points (>= 1)                   */
    mvg_real point_radius;  /* points uniform in the ball of this radius     */
    mvg_real dist_mean;     /* camera distance from the centre: mean ...     */
    mvg_real dist_sd;       /* ... and standard deviation (normal)           */
    mvg_real min_dist;      /* distances below this are redrawn; must exceed
                               point_radius + 2 aim_radius (all in front)   */
    mvg_real aim_radius;    /* principal rays pass through random points on
                               the sphere of this radius about the centre   */
    mvg_real p_u, p_v;      /* principal point (pixels)                      */
    mvg_real k_v;           /* magnification in v (pixels)                   */
    mvg_real aspect;        /* k_u / k_v                                     */
    mvg_real skew;          /* s in Hartley (1)                              */
    mvg_real sigma;         /* standard deviation of the pixel noise, >= 0   */
} mvg_synth_options;

/* Hartley §11.2, Table 2: 15 views of 50 points in the unit ball, cameras
 * at 2.5 +- 0.25, aim sphere radius 0.1, p_u 500, p_v 400, k_v 1000,
 * skew -50, k_u/k_v 0.9, sigma 0 (min_dist 1.25). */
void mvg_synth_options_table2(mvg_synth_options *o);
/* Hartley §11.1, Table 1: 3 views, p_u 300, p_v 350, k_v 2500, skew 20,
 * k_u/k_v 0.9.  The paper gives no geometry; we keep 50 points in the unit
 * ball and set the cameras back to 8 +- 0.8 (aim radius 0.32: the Table 2
 * scatter scaled by 8/2.5; min_dist 2), so the points span about 625 px, inside a
 * 700 x 600 image. */
void mvg_synth_options_table1(mvg_synth_options *o);

/* Output of mvg_synth_generate; the caller points the arrays at storage of
 * the sizes given (n = n_views, m = n_points). */
typedef struct mvg_synth_scene {
    mvg_real K[9];          /* out: common calibration, row-major            */
    mvg_real *R;            /* [9 n]  rotations, row-major                   */
    mvg_real *t;            /* [3 n]  translations, t = -R C                 */
    mvg_real *C;            /* [3 n]  camera centres (may be NULL)           */
    mvg_real *X;            /* [3 m]  points                                 */
    mvg_obs *obs;           /* [n m]  observations, view-major              */
    mvg_real *x_true;       /* [2 n m] noise-free images (may be NULL)      */
    mvg_tracks tracks;      /* out: {n, m, n m, obs}                         */
} mvg_synth_scene;

/* Check the options: MVG_OK or MVG_EINVAL (counts < 1, non-finite values,
 * radius <= 0, dist_sd < 0, sigma < 0, k_v or aspect <= 0, aim_radius < 0,
 * min_dist <= point_radius + 2 aim_radius, dist_mean < min_dist). */
mvg_status mvg_synth_options_check(const mvg_synth_options *o);

/* Generate a scene.  Every point is in front of every camera (depth > 0),
 * so every view sees every point.
 * Statuses: MVG_OK; MVG_EINVAL (NULL o/rng/s or a NULL required array, or
 * options failing mvg_synth_options_check; nothing written); no workspace. */
mvg_status mvg_synth_generate(const mvg_synth_options *o, mvg_rng *rng,
                              mvg_synth_scene *s);

#ifdef __cplusplus
}
#endif
#endif

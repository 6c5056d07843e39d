/* tools/bal_model.h - the BAL camera model as an mvg_ba callback (example
 * code, not part of the library; used by tools/bench_ba and tests/test_ba).
 *
 * Camera (9 values): angle-axis rotation w (Rodrigues), translation t,
 * focal length f, radial distortion k1, k2.  Point: X (3 values).
 *     P  = R(w) X + t,   p = -P_xy / P_z,
 *     u  = f (1 + k1 |p|^2 + k2 |p|^4) p          (BAL README)
 */
#ifndef MVG_TOOLS_BAL_MODEL_H
#define MVG_TOOLS_BAL_MODEL_H
#include "mvg/ba.h"
#ifdef __cplusplus
extern "C" {
#endif

#define BAL_CAM_DIM 9
#define BAL_POINT_DIM 3

/* Predict u (2) from camera cam (9) and point X (3).  With Jc (2 x 9) and
 * Jp (2 x 3) non-NULL also the analytic Jacobians (row-major).  Returns 0,
 * or 1 if the point is on the camera plane (P_z == 0). */
int bal_project(const mvg_real cam[9], const mvg_real X[3], mvg_real u[2],
                mvg_real *Jc, mvg_real *Jp);

/* One camera's rotation R(w) and the left Jacobian Jl(w) (Rodrigues),
 * kept for the w they were computed at (valid = 0: none yet). */
typedef struct bal_rot {
    mvg_real w[3];
    mvg_real R[9];
    mvg_real Jl[9];
    int valid;
} bal_rot;

/* bal_project with the rotation from *rc when cam's angle-axis w is bit
 * for bit rc->w, else computed and kept in *rc: the trigonometry once per
 * camera and parameter value instead of once per observation, the same
 * results bit for bit. */
int bal_project_cached(bal_rot *rc, const mvg_real cam[9], const mvg_real X[3],
                       mvg_real u[2], mvg_real *Jc, mvg_real *Jp);

/* mvg_ba_project_fn adapter (user unused). */
int bal_ba_project(void *user, int k, int cam, int pt, const mvg_real *shared,
                   const mvg_real *cam_x, const mvg_real *point_x, mvg_real pred[2],
                   mvg_real *Js, mvg_real *Jc, mvg_real *Jp);

/* The same with the rotation cache: user is an array of n_cams bal_rot
 * (zeroed before the first call; camera cam uses entry cam).  Not for
 * concurrent calls on one array. */
int bal_ba_project_cached(void *user, int k, int cam, int pt, const mvg_real *shared,
                          const mvg_real *cam_x, const mvg_real *point_x, mvg_real pred[2],
                          mvg_real *Js, mvg_real *Jc, mvg_real *Jp);

#ifdef __cplusplus
}
#endif
#endif

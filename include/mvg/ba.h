/* mvg/ba.h - block-sparse Levenberg-Marquardt bundle adjustment
 * (Hartley §4.2 damping, §4.4 block structure).
 *
 * The unknowns are an optional SHARED block (a calibration K common to all
 * views, Hartley §5), CAMERA blocks (one per view) and POINT blocks (one per
 * 3-D point).  Every observation k says "camera obs[k].cam sees point
 * obs[k].point at image position obs[k].x"; the visibility is this list,
 * never a dense mask.  A user callback predicts one observation and gives
 * its Jacobian blocks (SBA's per-(camera, point) callback).
 *
 * Cost (halved, as Ceres and the BAL README define it):
 *     cost(x) = 1/2 sum_k rho( |U_k (f_k(x) - x_k)|^2 )
 * with f_k the prediction, x_k the measurement, U_k^T U_k = W_k the
 * optional 2x2 weight (inverse covariance, Hartley §4.3) and rho the loss
 * (identity, Huber or Cauchy).
 *
 * Each LM iteration (Hartley §4.2) solves the augmented normal equations
 *     (N + lambda D) delta = -J^T e,  D = diag(max(N_ii, min_diag)),
 * i.e. N'_ii = N_ii (1 + lambda) for every non-tiny N_ii; a step that lowers
 * the cost is taken and lambda /= 10, otherwise lambda *= 10 and the system
 * is solved again.  lambda starts at 1e-3.  (options.damping =
 * MVG_BA_DAMP_GAIN_RATIO moves lambda instead by the ratio of the actual to
 * the predicted decrease, Nielsen's rule - a trust-region LM as Ceres's -,
 * and takes a step only when that ratio exceeds min_gain: fewer solves on
 * the BAL problems, see mvg_ba_damping.)  The system is reduced to the
 * camera(+shared) unknowns by the Schur complement over the point blocks
 * (Hartley §4.4): with N = [A B; B^T C], C block diagonal (one small block
 * per point),
 *     (A - B C^-1 B^T) delta_a = r_a - B C^-1 r_b,
 *     delta_b = C^-1 (r_b - B^T delta_a)          (back-substitution),
 * at a cost linear in the number of points.  The reduced system is solved
 * by dense Cholesky in the arena (MVG_BA_DENSE, the default; the packed
 * blocked factorization of mvg/chol.h, mvg_chol_packed_factor), or, in a
 * native build made with `make WITH_CHOLMOD=1`, by SuiteSparse CHOLMOD
 * (MVG_BA_CHOLMOD), which exploits the sparsity between cameras and is the
 * one place in the library that allocates (CHOLMOD's own malloc), or
 * matrix-free (MVG_BA_CG, for small RAM): preconditioned conjugate
 * gradients on the reduced system (Hestenes-Stiefel, Golub & Van Loan
 * Alg. 11.5.1) with the block-Jacobi preconditioner of its camera (and
 * shared) diagonal blocks.  MVG_BA_CG stores neither the Jacobian nor the
 * reduced matrix: each product with the reduced matrix evaluates the
 * observations again, point by point (project() with Jacobians: one pass
 * over all observations per CG iteration, plus two per linear solve), so
 * its arena is linear in the number of cameras and points and independent
 * of the number of observations but for one int each (none when the caller
 * gives point_ptr/point_obs) - about 7 + ct/2 reals per camera tangent
 * parameter (13 for 12-parameter cameras) plus 2 per point parameter,
 * against nr^2 / 2 + 2 (st + ct + pt + 1) n_obs reals for MVG_BA_DENSE -
 * at several times the run time.  The solve is inexact: it stops at
 * |r| <= cg_tol |rhs| or after cg_max_iter iterations, and LM's
 * accept/reject test sees the step it gives.
 *
 * The three solvers share one set of point passes: each forms a point's
 * block C_p (damped) from its observations' rows, factors it and uses it at
 * once - accumulated into the reduced matrix (dense, CHOLMOD) or its
 * diagonal blocks (the CG preconditioner), applied to a vector (CG), or in
 * the back-substitution - so nothing per point is kept but, when the
 * Jacobian is stored, the factor of its block.
 *
 * Every solver skips what fixing makes zero: an observation whose camera
 * and point are both fixed (and no free shared block) is evaluated for the
 * cost only, and a fixed camera's or point's sums are not formed.
 *
 * Parameter vector x (ambient sizes; the caller's in/out array):
 *     x = [ shared (shared_dim) | camera 0 .. n_cams-1 (cam_dim each)
 *         | point 0 .. n_points-1 (point_dim each) ]
 * Steps delta live in the tangent space: each block has a tangent size
 * (cam_tan etc., 0 = same as the ambient size).  Blocks whose tangent size
 * differs from their ambient size need a `plus` callback (a manifold:
 * rotations kept as 3x3 matrices and updated by incremental Euler angles as
 * in Hartley §5, unit homogeneous 4-vectors updated on the sphere).
 * Jacobians returned by `project` are with respect to the tangent step at
 * delta = 0: J = d f(plus(x, delta)) / d delta.
 *
 * Fixing: whole blocks (fixed_cams, fixed_points, fixed_shared) or single
 * tangent coordinates (fixed_params).  A fixed block is never passed to
 * `plus` and keeps its input value bit for bit; a fixed tangent coordinate
 * gets a step of exactly 0 (the block is still passed to `plus` if another
 * of its coordinates is free, so `plus(x, delta)` must leave x unchanged
 * along zero components for that coordinate to stay exact - true for
 * additive and for the Euler updates below).
 *
 * Workspace: mvg_ba_workspace(problem, options) bytes, exact (core.h's
 * rule: the query runs the solver's own allocation plan on a measuring
 * arena); everything is taken from the arena before anything is computed,
 * so a too-small arena (one byte short included) returns MVG_ENOMEM with x
 * and the report untouched.  The arena is restored on
 * every path.  Reentrant: no globals; the callbacks receive `user`.
 *
 * ------------------------------------------------------------------------
 * Example 1: projective bundle adjustment (Hartley §6): 12-parameter
 * cameras P (row-major 3x4), homogeneous points X (4-vectors), camera 0
 * held fixed (gauge).  Prediction u = (P X)_{1,2} / (P X)_3.
 *
 *   static int proj_project(void *user, int k, int cam, int pt,
 *                           const mvg_real *shared, const mvg_real *P,
 *                           const mvg_real *X, mvg_real pred[2],
 *                           mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
 *   {
 *       mvg_real y[3]; int r, c;
 *       for (r = 0; r < 3; r++)
 *           y[r] = P[4*r]*X[0] + P[4*r+1]*X[1] + P[4*r+2]*X[2] + P[4*r+3]*X[3];
 *       if (y[2] == 0) return 1;                       // stop: point at infinity
 *       pred[0] = y[0] / y[2]; pred[1] = y[1] / y[2];
 *       if (!Jc) return 0;                             // prediction only
 *       for (r = 0; r < 2; r++) {                      // d pred_r / d P, d X
 *           for (c = 0; c < 12; c++) Jc[12*r + c] = 0;
 *           for (c = 0; c < 4; c++) {
 *               Jc[12*r + 4*r + c] = X[c] / y[2];
 *               Jc[12*r + 8 + c]   = -pred[r] * X[c] / y[2];
 *               Jp[4*r + c] = (P[4*r + c] - pred[r] * P[8 + c]) / y[2];
 *           }
 *       }
 *       return 0;
 *   }
 *   ...
 *   mvg_ba_problem pb = {0};
 *   unsigned char fixed[NCAM] = {1};                   // camera 0 fixed
 *   pb.n_cams = NCAM; pb.n_points = NPT;
 *   pb.cam_dim = 12; pb.point_dim = 4;                 // tangent = ambient
 *   pb.n_obs = nobs; pb.obs = obs;                     // {cam, point, {u, v}}
 *   pb.project = proj_project; pb.user = NULL;
 *   pb.fixed_cams = fixed;
 *   // x = [P_0 .. P_{NCAM-1} | X_0 .. X_{NPT-1}], length mvg_ba_n_params(&pb)
 *   mvg_ba_options opt; mvg_ba_report rep;
 *   mvg_ba_options_default(&opt);
 *   size_t need = mvg_ba_workspace(&pb, &opt);        // bytes of arena
 *   mvg_status st = mvg_ba_solve(&pb, &opt, x, &rep, &arena);
 *
 *   (The scale of each P and X is a free direction of this cost; the
 *   multiplicative damping keeps the system definite.  To remove it, give
 *   point_tan = 3 and a `plus` that moves X on the unit sphere.)
 *
 * ------------------------------------------------------------------------
 * Example 2: Euclidean bundle adjustment with one unknown calibration
 * (Hartley §5): shared K (5 values fx, s, cx, fy, cy), camera = R (row-major
 * 3x3, ambient 9) and t (3), updated as R <- R Delta(theta, phi, kappa)
 * (incremental Euler angles, Hartley §5), t <- t + dt; points additive.
 * Camera 0 is the gauge: fix it, and fix one coordinate of camera 1's t
 * (the scale) through fixed_params.
 *
 *   pb.shared_dim = 5;                     // K, additive
 *   pb.cam_dim = 12; pb.cam_tan = 6;        // [R(9) t(3)], step [angles(3) dt(3)]
 *   pb.point_dim = 3;
 *   pb.plus = eucl_plus;                    // see below
 *   pb.fixed_cams = fixed;                  // fixed[0] = 1
 *   pb.fixed_params = fixed_tan;            // tangent layout, see mvg_ba_n_tangent
 *   // fixed_tan[shared_tan + 1*cam_tan + 3] = 1 : t_x of camera 1
 *
 *   static int eucl_plus(void *user, mvg_ba_block kind, int index,
 *                        const mvg_real *x, const mvg_real *d, mvg_real *xn)
 *   {
 *       int i;
 *       if (kind != MVG_BA_CAMERA) {       // K and points: x + d
 *           int n = kind == MVG_BA_SHARED ? 5 : 3;
 *           for (i = 0; i < n; i++) xn[i] = x[i] + d[i];
 *           return 0;
 *       }
 *       // xn[0..8] = R * Delta(d[0], d[1], d[2]); xn[9..11] = t + d[3..5]
 *       ...
 *       return 0;
 *   }
 *
 *   The Jacobian of the camera block is then taken at Delta = I:
 *   d/dtheta (K R Delta X) with dDelta/dtheta = [e_x]_x etc.  A complete,
 *   tested version of this model (K = (f, cx, cy)) is eu_project/eu_plus
 *   in tests/test_ba.c; the BAL model (Rodrigues) is tools/bal_model.c.
 *
 * ------------------------------------------------------------------------
 * Timing: the library has no clock.  Give options.clock (a function
 * returning seconds as a double, e.g. clock_gettime(CLOCK_MONOTONIC) in
 * a native program, performance.now()/1000 on the web, a cycle counter on a
 * microcontroller) and the report splits the time into Jacobian
 * evaluation, cost evaluation, normal equations + Schur complement,
 * factorization and back-substitution; without it the times are 0.
 */
#ifndef MVG_BA_H
#define MVG_BA_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Largest tangent size of a point block (the per-point systems are solved
 * by a fixed-size Cholesky). */
#define MVG_BA_MAX_POINT_TAN 4

/* Which kind of block a `plus` call is about. */
typedef enum mvg_ba_block {
    MVG_BA_SHARED = 0,
    MVG_BA_CAMERA = 1,
    MVG_BA_POINT = 2
} mvg_ba_block;

/* One observation: camera `cam` (0..n_cams-1) sees point `point`
 * (0..n_points-1) at image position x. */
typedef struct mvg_ba_obs {
    int cam;
    int point;
    mvg_real x[2];
} mvg_ba_obs;

/* Predict observation k (camera cam, point pt).  shared/cam_x/point_x are
 * the ambient parameter blocks (shared is NULL when shared_dim == 0).
 * Write the prediction to pred[2].  When Jc is non-NULL also write the
 * Jacobian blocks of pred with respect to the tangent steps, row-major:
 *   Js: 2 x shared_tan (NULL when shared_tan == 0), Jc: 2 x cam_tan,
 *   Jp: 2 x point_tan.
 * When Jc is NULL all three are NULL (prediction only).  Blocks that are
 * fixed may get any values (they are ignored).  Return 0, or nonzero to stop
 * the solve (mvg_ba_solve then returns MVG_ECALLBACK).  NaN/Inf output at the
 * starting point gives MVG_ENONFINITE; at a trial point it rejects the step. */
typedef int (*mvg_ba_project_fn)(void *user, int k, int cam, int pt,
                                 const mvg_real *shared, const mvg_real *cam_x,
                                 const mvg_real *point_x, mvg_real pred[2],
                                 mvg_real *Js, mvg_real *Jc, mvg_real *Jp);

/* Manifold update of one block: x_new = x (+) delta, with x the ambient
 * block (size *_dim), delta the tangent step (size *_tan) and x_new (size
 * *_dim, never aliasing x or delta).  `index` is the camera or point index
 * (0 for the shared block).  Must give x_new = x for delta = 0.  Return 0,
 * or nonzero to stop the solve (MVG_ECALLBACK). */
typedef int (*mvg_ba_plus_fn)(void *user, mvg_ba_block kind, int index,
                              const mvg_real *x, const mvg_real *delta,
                              mvg_real *x_new);

typedef struct mvg_ba_problem {
    int n_cams;              /* >= 0 */
    int n_points;            /* >= 0 */
    int shared_dim;          /* ambient size of the shared block, >= 0      */
    int cam_dim;             /* ambient size of a camera block, >= 1        */
    int point_dim;           /* ambient size of a point block, >= 1         */
    int shared_tan;          /* tangent sizes: 0 = same as ambient;         */
    int cam_tan;             /*   point_tan <= MVG_BA_MAX_POINT_TAN;        */
    int point_tan;           /*   != ambient needs `plus`                   */
    int n_obs;               /* >= 0 */
    const mvg_ba_obs *obs;   /* n_obs observations, finite x               */
    /* Optional n_obs x 4 weights: row k is the symmetric positive definite
     * 2x2 W_k = [w0 w1; w2 w3] (w1 == w2), row-major.  NULL: identity. */
    const mvg_real *weights;
    mvg_ba_project_fn project;   /* required */
    mvg_ba_plus_fn plus;         /* NULL: x + delta everywhere */
    void *user;                  /* passed to project and plus */
    /* Optional flags, nonzero = held fixed. */
    const unsigned char *fixed_cams;    /* n_cams or NULL   */
    const unsigned char *fixed_points;  /* n_points or NULL */
    int fixed_shared;                   /* whole shared block */
    /* n_tangent flags over the tangent layout
     * [shared_tan | n_cams x cam_tan | n_points x point_tan], or NULL. */
    const unsigned char *fixed_params;
    /* Optional: the observations grouped by point (CSR), when the caller
     * has them: point p's are point_obs[point_ptr[p]] ..
     * point_obs[point_ptr[p + 1] - 1], increasing (point_ptr: n_points + 1
     * entries from 0 to n_obs; point_obs: n_obs).  Given, they replace the
     * solver's own copy (n_obs + n_points + 1 ints less arena); both NULL:
     * built in the arena. */
    const int *point_ptr;
    const int *point_obs;
    /* Optional 2 x 3 affine map M (6 finite reals, row-major) of the
     * observed positions: observation k is measured at
     * (M0 x0 + M1 x1 + M2, M3 x0 + M4 x1 + M5), x = obs[k].x, computed in
     * that order each time it is used, instead of at x.  A caller whose
     * observations are in pixels and whose model predicts in normalized
     * coordinates (Hartley's normalization) passes the normalization here
     * and needs no normalized copy of the list.  NULL: x as given (a
     * zeroed problem).  A non-finite entry: MVG_EINVAL from the solver,
     * the covariance and the size query alike. */
    const mvg_real *obs_map;
    /* Optional (NULL: the general model): the camera block is a linear
     * camera in a chart, which the solver then exploits.  Given, it says:
     * the camera's ambient block is a 3 x 4 matrix P (cam_dim 12,
     * row-major), the point's is a homogeneous 4-vector X (point_dim 4),
     * the prediction is pred = h(P X) for some h: R^3 -> R^2, and
     * camera j's step is additive on the 11 entries of P other than
     * cam_held[j] (0..11), which it holds (cam_tan 11; tangent coordinate
     * q is ambient entry q + (q >= cam_held[j]); `plus` must make that
     * step).  No shared block (shared_dim 0).  The camera Jacobian is then
     * exactly Jc = A (x) X^T with column cam_held[j] dropped, A = dh/dy at
     * y = P X (2 x 3), and project, asked for Jacobians, writes into Jc
     * only A (its first 6 reals, row-major; Jp as usual).  MVG_BA_DENSE
     * and MVG_BA_CHOLMOD then keep A (whitened, loss-scaled) in place of
     * the 2 x 11 block and form every product from A and X (J^T u =
     * (A^T u) (x) X, J v, diag J^T J), and sum each camera pair's block of
     * the reduced system as sum_p (A_j^T M_p A_k) (x) X_p X_p^T over the
     * points, 9 x 10 distinct products (the 3 x 3 and the 10 entries of
     * the symmetric X X^T), expanded to 11 x 11 once per system, instead
     * of the rank-2 updates: the same matrix to rounding; MVG_BA_CG forms
     * the 2 x 11 block from A.  n_cams entries, only read.  Sizes not
     * those above: MVG_EINVAL (every size query: 0); an entry above 11:
     * MVG_EINVAL from the solver, the covariance and mvg_ba_workspace
     * (mvg_ba_workspace_bound, which reads no data, only sees that it is
     * given).  Arena with MVG_BA_DENSE / MVG_BA_CHOLMOD: 16 reals less an
     * observation (6 for A instead of 22 for Jc), 102 more a camera (the
     * diagonal blocks' sums, 90, and the gradient's ambient terms, 12)
     * and 90 once (one block's sums while it is expanded); with
     * MVG_BA_DENSE in builds not for size (not -Os / -Oz) also 90 a pair
     * of cameras, n_cams (n_cams - 1) / 2 pairs (their sums, held apart
     * from the reduced matrix until it is expanded: 3.6 MB in double at
     * 100 cameras); with MVG_BA_CG the same as without. */
    const unsigned char *cam_held;
} mvg_ba_problem;

typedef enum mvg_ba_loss {
    MVG_BA_LOSS_NONE = 0,    /* rho(s) = s                                   */
    MVG_BA_LOSS_HUBER,       /* rho(s) = s (s <= a^2), 2 a sqrt(s) - a^2     */
    MVG_BA_LOSS_CAUCHY       /* rho(s) = a^2 log(1 + s / a^2)                */
} mvg_ba_loss;

/* How lambda moves between LM iterations. */
typedef enum mvg_ba_damping {
    /* Hartley §4.2: lambda /= lambda_down after a step that lowers the
     * cost, lambda *= lambda_up after one that does not (the default). */
    MVG_BA_DAMP_HARTLEY = 0,
    /* Trust-region LM by the gain ratio (Nielsen; Madsen, Nielsen &
     * Tingleff 2004, eq. 3.16): rho = (cost - cost(x + delta)) / (L(0) -
     * L(delta)), with L the Gauss-Newton model 1/2 |e + J delta|^2.  A step
     * is taken when rho > min_gain; then lambda *= max(1/3, 1 - (2 rho -
     * 1)^3) and nu = 2; otherwise lambda *= nu, nu *= 2.  lambda_up and
     * lambda_down are not used.  Fewer linear solves than the fixed
     * factors where the cost is far from quadratic (the BAL problems). */
    MVG_BA_DAMP_GAIN_RATIO = 1
} mvg_ba_damping;

typedef enum mvg_ba_solver {
    MVG_BA_DENSE = 0,        /* dense Cholesky of the reduced system, arena  */
    MVG_BA_CHOLMOD = 1,      /* sparse CHOLMOD (WITH_CHOLMOD builds only)    */
    MVG_BA_CG = 2,           /* matrix-free preconditioned CG, small arena   */
    MVG_BA_AUTO = 3          /* by size: MVG_BA_DENSE up to
                                MVG_BA_AUTO_DENSE_MAX reduced unknowns
                                (n_reduced: shared_tan + n_cams cam_tan),
                                MVG_BA_CHOLMOD above it in a WITH_CHOLMOD
                                build, MVG_BA_DENSE always without CHOLMOD.
                                The choice depends on the sizes only, so the
                                size queries make it too; the covariance
                                runs its dense path or, where AUTO picks
                                CHOLMOD, CG.                                */
} mvg_ba_solver;

/* @@ MVG_BA_AUTO_DENSE_MAX: largest reduced system MVG_BA_AUTO solves
 * densely.  600: measured in `make bench-ba` (docs/bench/ba.md): dense
 * wins on Trafalgar-21 (189 unknowns) and Ladybug-49 (441: 0.645 s against
 * CHOLMOD's 0.691), CHOLMOD on the synthetic 100-camera problem (900:
 * 0.32 s against 0.39) and beyond (400 cameras: 2.3 s against 6.9). */
#define MVG_BA_AUTO_DENSE_MAX 600

/* How the solve ended.  x holds the lowest-cost point reached in every case
 * except MVG_BA_NOT_RUN (x untouched). */
typedef enum mvg_ba_termination {
    MVG_BA_NOT_RUN = 0,      /* invalid input / no memory: nothing done      */
    MVG_BA_CONV_GRAD,        /* max |J^T e| <= gtol                 (MVG_OK) */
    MVG_BA_CONV_COST,        /* relative cost decrease <= ftol      (MVG_OK) */
    MVG_BA_CONV_STEP,        /* |delta| <= xtol (|x| + xtol)        (MVG_OK) */
    MVG_BA_NO_REDUCTION,     /* lambda > lambda_max without a decrease: a
                                minimum to working precision, or a wrong
                                Jacobian                            (MVG_OK) */
    MVG_BA_MAX_ITER,         /* max_iter iterations            (MVG_ENOCONV) */
    MVG_BA_USER_STOP,        /* progress returned nonzero     (MVG_ECALLBACK) */
    MVG_BA_CALLBACK_FAILED,  /* project/plus returned nonzero (MVG_ECALLBACK) */
    MVG_BA_NONFINITE         /* NaN/Inf prediction or Jacobian at the start
                                                              (MVG_ENONFINITE) */
} mvg_ba_termination;

/* Passed to the progress callback after every LM iteration (accepted step). */
typedef struct mvg_ba_iter {
    int iteration;           /* 1, 2, ...                                   */
    mvg_real cost;           /* cost after the step                         */
    mvg_real lambda;         /* damping that gave the step (before /10)     */
    mvg_real step_norm;      /* |delta| (tangent)                           */
    mvg_real grad_inf;       /* max |J^T e| before the step                 */
    int n_solves;            /* linear systems solved so far                */
} mvg_ba_iter;

typedef int (*mvg_ba_progress)(void *user, const mvg_ba_iter *it);

typedef struct mvg_ba_options {
    int max_iter;            /* LM iterations (accepted steps); default 100 */
    mvg_real ftol;           /* default 1e-6 (Ceres function_tolerance)     */
    mvg_real xtol;           /* default 1e-8 (Ceres parameter_tolerance)    */
    mvg_real gtol;           /* default 1e-10 (Ceres gradient_tolerance)    */
    mvg_real lambda0;        /* default 1e-3 (Hartley §4.2)                 */
    mvg_real lambda_up;      /* factor after a rejected step, > 1; 10       */
    mvg_real lambda_down;    /* divisor after an accepted step, > 1; 10     */
    mvg_real lambda_max;     /* default 1e16: give up (MVG_BA_NO_REDUCTION) */
    mvg_real min_diag;       /* default 1e-6: floor of D (zero columns)    */
    mvg_ba_loss loss;        /* default MVG_BA_LOSS_NONE                    */
    mvg_real loss_scale;     /* a > 0 in the loss, whitened residual units  */
    mvg_ba_solver solver;    /* default MVG_BA_DENSE                        */
    /* MVG_BA_CG only: iteration cap per linear solve (0 = n_reduced, the
     * exact-arithmetic bound; default 0) and relative residual target
     * (default sqrt(MVG_EPS) / 10: 1.5e-9 in double, 3.5e-5 in float). */
    int cg_max_iter;         /* >= 0 */
    mvg_real cg_tol;         /* >= 0 */
    /* MVG_BA_CG only: 1 keeps every observation's Jacobian blocks (as
     * MVG_BA_DENSE does) so that a CG iteration multiplies by stored
     * blocks instead of calling project() again: far faster with a costly
     * camera model, arena of MVG_BA_DENSE minus its reduced matrix.  0
     * (default): matrix-free, the small arena. */
    int cg_store_jacobian;   /* 0 or 1 */
    /* Optional progress callback; nonzero return stops (MVG_ECALLBACK). */
    mvg_ba_progress progress;
    void *progress_user;
    /* Optional clock in seconds (see "Timing" above); NULL: times are 0. */
    double (*clock)(void *user);
    void *clock_user;
    mvg_ba_damping damping;  /* default MVG_BA_DAMP_HARTLEY                 */
    /* MVG_BA_DAMP_GAIN_RATIO only: a step is taken when its gain ratio
     * exceeds min_gain, in [0, 1); default 1e-3 (Ceres's
     * min_relative_decrease). */
    mvg_real min_gain;
    /* A second cost test, for nearly Gauss-Newton steps (a step taken
     * with damping lambda <= gn_lambda and a gain ratio - actual over
     * predicted decrease - of at least 1/2).  Near the optimum such a step
     * on a cost its quadratic model describes covers nearly all the way to
     * it, so a small decrease there bounds what is left; a heavily damped
     * step's small decrease does not (it moves a fraction lambda-dependent
     * of the way along a weakly determined direction), nor does a step the
     * model mispredicts (a small gain ratio: far from the optimum of a
     * model that does not fit), which is why ftol (every step) is usually
     * kept far smaller.  All >= 0, default 0 (off).
     *   gn_check 0: such a step that lowers the cost by at most
     *     gn_ftol * (the cost before it), with |delta| <= gn_xtol |x|
     *     (Euclidean norms), is the last (MVG_BA_CONV_COST).
     *   gn_check 1 (MVG_BA_DENSE only; else as 0 without the test): after
     *     such a step that lowered the cost by at most gn_peek * (the cost
     *     before it), the next iteration first solves undamped (lambda 0,
     *     the Gauss-Newton step) at the new point; when that step would
     *     lower the cost model by at most gn_ftol * cost with |delta| <=
     *     gn_xtol |x|, the run ends there without taking it
     *     (MVG_BA_CONV_COST): what is left to gain is below the gates, and
     *     the reduced matrix just factored is the undamped one at the
     *     answer, which mvg_ba_solve_cov turns into the covariance.
     *     Otherwise the step is not taken and the run goes on exactly as
     *     without the check (it counts in n_solves and n_rejected; one
     *     that ends the run in n_solves only). */
    mvg_real gn_ftol;
    mvg_real gn_lambda;
    mvg_real gn_xtol;
    int gn_check;            /* 0 or 1 */
    mvg_real gn_peek;
    /* MVG_BA_DENSE / MVG_BA_CHOLMOD, 0 or 1 (default 0): a trial point is
     * evaluated with its Jacobian rows, as the gain-ratio damping always
     * does (n_jacobians below), with Hartley's rule too, until the first
     * trial that is not taken: a step taken then needs no second pass over
     * the observations, a trial rejected costs the Jacobian's evaluation
     * and the current point's again (so a run that rejects goes back to
     * cost-only trials).  The same arithmetic either way. */
    int trial_jacobian;
} mvg_ba_options;

typedef struct mvg_ba_report {
    mvg_ba_termination termination;
    int iterations;          /* accepted LM steps                           */
    int n_solves;            /* reduced systems formed (incl. rejected):
                                iterations + n_rejected, + 1 when the last
                                step was too short to take (CONV_STEP) or
                                a gn_check solve ended the run              */
    int n_rejected;          /* trial steps not taken: the cost did not go
                                down (gain ratio: rho <= min_gain), or the
                                system was not definite; and gn_check's
                                solves that did not end the run             */
    int n_linear_solves;     /* of n_solves, those whose reduced system was
                                factored (dense, CHOLMOD) or iterated (CG):
                                not those stopped at a point block that was
                                not positive definite                       */
    mvg_real gain_ratio;     /* rho of the last step taken (both dampings) */
    int n_evals;             /* cost-only evaluations of all observations
                                (the trial points; none with the gain ratio
                                or trial_jacobian and MVG_BA_DENSE /
                                MVG_BA_CHOLMOD, which
                                evaluate a trial point with its Jacobian,
                                below)                                      */
    int n_jacobians;         /* Jacobian evaluations of all observations
                                (matrix-free MVG_BA_CG: every pass, i.e.
                                per solve 2 + its CG iterations, + 1 per
                                accepted step).  With the gain ratio (or
                                trial_jacobian) and MVG_BA_DENSE /
                                MVG_BA_CHOLMOD: the start,
                                one per trial point (so a step taken needs
                                no second pass) and one at the current
                                point again after a rejected trial, before
                                the next solve.  The same arithmetic as
                                cost-only trials: only the count moves     */
    mvg_real initial_cost;
    mvg_real final_cost;
    mvg_real lambda;         /* damping at the end                          */
    mvg_real grad_inf;       /* max |J^T e| at the last Jacobian            */
    mvg_real step_norm;      /* |delta| of the last accepted step           */
    int n_reduced;           /* size of the reduced (camera+shared) system  */
    int cg_iterations;       /* MVG_BA_CG: CG iterations, all solves (else 0) */
    /* Seconds from options.clock (0 without it).  Doubles because a clock
     * reading needs more digits than a float has. */
    double time_total;
    double time_jacobian;    /* project() with Jacobians                    */
    double time_cost;        /* project() without Jacobians (trial points;
                                with Jacobians they count in time_jacobian) */
    double time_schur;       /* normal equations + Schur complement         */
    double time_factor;      /* factorization + solve of reduced system     */
    double time_backsub;     /* point back-substitution + plus updates      */
} mvg_ba_report;

/* Defaults listed in mvg_ba_options.  o NULL: no-op. */
void mvg_ba_options_default(mvg_ba_options *o);
/* MVG_OK if every option is in range (max_iter >= 0, tolerances >= 0,
 * lambda0 > 0, lambda_up > 1, lambda_down > 1, lambda_max >= lambda0,
 * 0 <= min_gain < 1, gn_ftol, gn_lambda, gn_xtol, gn_peek >= 0, gn_check and trial_jacobian 0 or 1,
 * min_diag > 0, loss_scale > 0 with a loss, enums valid), MVG_EINVAL
 * otherwise (also for NULL). */
mvg_status mvg_ba_options_check(const mvg_ba_options *o);

/* Ambient length of x, and length of the tangent layout (fixed_params).
 * 0 for a NULL problem or impossible sizes. */
size_t mvg_ba_n_params(const mvg_ba_problem *pb);
size_t mvg_ba_n_tangent(const mvg_ba_problem *pb);

/* Arena bytes mvg_ba_solve needs for this problem and options (o NULL:
 * defaults), exact at an MVG_ALIGN-aligned position (core.h: with one byte
 * less it returns MVG_ENOMEM).  Depends on the sizes and the number of
 * observations only.
 * 0 when the problem or options are invalid
 * (mvg_ba_solve would return MVG_EINVAL or MVG_EUNSUPPORTED); SIZE_MAX on
 * overflow.  With MVG_BA_CHOLMOD the reduced matrix is not in the arena
 * (CHOLMOD allocates it). */
size_t mvg_ba_workspace(const mvg_ba_problem *pb, const mvg_ba_options *o);

/* The same bound before the observation list exists: the arena
 * mvg_ba_solve needs for any list of n_obs observations (pb->obs and
 * pb->n_obs are ignored; the other fields as for mvg_ba_solve): equal to
 * mvg_ba_workspace of every such list.  0 when the sizes or options are
 * invalid, n_obs < 0 or project is NULL (or MVG_BA_CHOLMOD without
 * CHOLMOD); SIZE_MAX on overflow. */
size_t mvg_ba_workspace_bound(const mvg_ba_problem *pb, int n_obs,
                              const mvg_ba_options *o);

/* Cost at x (definition above; o NULL: defaults, only loss/loss_scale are
 * read).  No workspace.
 * MVG_OK; MVG_EINVAL (NULL, bad sizes/indices, NaN/Inf in x, obs or
 * weights, weights not symmetric positive definite, bad loss options);
 * MVG_ECALLBACK (project returned nonzero); MVG_ENONFINITE (NaN/Inf
 * prediction).  *cost untouched on failure. */
mvg_status mvg_ba_cost(const mvg_ba_problem *pb, const mvg_ba_options *o,
                       const mvg_real *x, mvg_real *cost);

/* Minimise the cost over x (in/out, length mvg_ba_n_params) from the given
 * start.  o NULL: defaults.  rep may be NULL.  Once the arena is taken, x
 * serves as one of the solver's two point buffers (except with
 * MVG_BA_CHOLMOD): do not read it from a callback; at return it holds
 * what is listed below.
 * Returns:
 *   MVG_OK          converged (termination GTOL, FTOL, XTOL or NO_DECREASE);
 *   MVG_ENOCONV     max_iter reached (x = best point reached);
 *   MVG_ECALLBACK   progress, project or plus returned nonzero (x = best
 *                   point reached, termination USER_STOP/CALLBACK_FAILED);
 *   MVG_ENONFINITE  NaN/Inf prediction or Jacobian at the start (x untouched);
 *   MVG_EINVAL      NULL problem/x/arena/callback, bad sizes, an observation
 *                   index out of range, point_ptr/point_obs given but not
 *                   the grouping described above (or only one given),
 *                   NaN/Inf in x, obs or weights, a weight
 *                   not symmetric positive definite, a tangent size !=
 *                   ambient without plus, bad options (max_iter < 0,
 *                   negative tolerances, lambda0 <= 0, lambda_up or lambda_down <= 1,
 *                   loss_scale <= 0 with a loss, cg_max_iter < 0,
 *                   cg_tol < 0, cg_store_jacobian not 0 or 1); x and rep
 *                   untouched;
 *   MVG_EUNSUPPORTED  MVG_BA_CHOLMOD in a build without CHOLMOD; untouched;
 *   MVG_ENOMEM      arena too small (or CHOLMOD out of memory); x and rep
 *                   untouched.
 * The arena is restored on every path. */
mvg_status mvg_ba_solve(const mvg_ba_problem *pb, const mvg_ba_options *o,
                        mvg_real *x, mvg_ba_report *rep, mvg_arena *ws);

/* mvg_ba_solve, and when the run ends by the gn_check test (options
 * above; *cov_ok 1) also the shared block's covariance at the returned x
 * for sigma2 = 1 (as mvg_ba_shared_covariance: shared_tan x shared_tan,
 * row-major, symmetrized, fixed rows and columns 0) from the undamped
 * factorization the run ended with - no pass of its own; the same matrix
 * mvg_ba_shared_covariance factors at that x.  Otherwise *cov_ok 0 and cov
 * untouched (call mvg_ba_shared_covariance).  Arena:
 * mvg_ba_solve_cov_workspace(pb, n_obs, o) (the solve's and shared_tan^2
 * reals).  Statuses as mvg_ba_solve; also MVG_EINVAL for NULL cov or
 * cov_ok or no shared block. */
mvg_status mvg_ba_solve_cov(const mvg_ba_problem *pb, const mvg_ba_options *o,
                            mvg_real *x, mvg_ba_report *rep, mvg_real *cov, int *cov_ok,
                            mvg_arena *ws);
/* Its arena for any list of n_obs observations (0: invalid; SIZE_MAX:
 * overflow). */
size_t mvg_ba_solve_cov_workspace(const mvg_ba_problem *pb, int n_obs, const mvg_ba_options *o);

/* Covariance of the shared block at x: sigma2 times the shared rows and
 * columns of (J^T J)^-1, i.e. the inverse of the reduced system with the
 * cameras and points eliminated (Hartley §4.4, no damping), written to cov
 * (shared_tan x shared_tan, row-major, tangent layout; rows and columns of
 * fixed coordinates 0).  With o->solver == MVG_BA_DENSE (also o NULL, the
 * defaults): the dense reduced matrix, one Cholesky factorization and a
 * back-substitution per free shared coordinate, in the dense solver's
 * arena.  Otherwise (MVG_BA_CG, MVG_BA_CHOLMOD) matrix-free: one CG solve
 * per free shared coordinate to o->cg_tol, with o's other CG options, in
 * the CG solver's arena.  Arena: that solver's plus the output,
 * mvg_ba_shared_covariance_workspace(pb, n_obs, o).  x is only read.  The
 * result is symmetrized ((C + C^T) / 2; the CG solves are inexact).
 * Returns MVG_OK; MVG_EINVAL (as mvg_ba_solve, no shared block, NULL cov,
 * sigma2 < 0 or not finite); MVG_ENOMEM; MVG_ENOTPD (a point block or
 * the reduced system is not positive definite: the data leave a
 * direction undetermined); MVG_ECALLBACK; MVG_ENONFINITE (NaN/Inf
 * prediction or Jacobian).  cov is untouched on failure. */
mvg_status mvg_ba_shared_covariance(const mvg_ba_problem *pb, const mvg_ba_options *o,
                                    const mvg_real *x, mvg_real sigma2, mvg_real *cov,
                                    mvg_arena *ws);
/* Its arena for any list of n_obs observations (0: invalid; SIZE_MAX:
 * overflow). */
size_t mvg_ba_shared_covariance_workspace(const mvg_ba_problem *pb, int n_obs,
                                          const mvg_ba_options *o);

/* Static description of a termination reason ("converged: cost", ...). */
const char *mvg_ba_termination_name(mvg_ba_termination t);

#ifdef __cplusplus
}
#endif
#endif /* MVG_BA_H */

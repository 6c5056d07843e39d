/* mvg/lm.h - dense Levenberg-Marquardt least squares (Hartley §4).
 *
 * Finds x (n_params) minimising the weighted squared error
 *
 *     C(x) = eps^T W eps,   eps = yhat - f(x)              (Hartley §4.1)
 *
 * for a user function f: R^n_params -> R^n_resid, a goal vector yhat
 * (NULL = zero) and a weight W (none = I, diagonal, or a full symmetric
 * positive definite inverse covariance C^-1, Hartley §4.3).  The cost has no
 * factor 1/2: it is the residual sum of squares (NIST's RSS, Hartley's
 * ||eps||^2).
 *
 * ---------------------------------------------------------------- algorithm
 * (mvg_lm_solve's conventions; the small LM at the end of this header and
 * the block-sparse LM of mvg/ba.h take the cost as 1/2 sum r^2)
 *
 * 1. Whitening.  W = S^T S with S = I, diag(sqrt(w_i)), or S = L^T from the
 *    Cholesky factor W = L L^T.  The solver works on e = S eps and
 *    A = S J (J = df/dx, n_resid x n_params), so N = A^T A = J^T W J and
 *    g = A^T e = J^T W eps (Hartley §4.3: J^T C^-1 J delta = J^T C^-1 eps).
 * 2. Damping (one "iteration" = one Jacobian, Hartley §4.2):
 *      N' delta = g,   N' = N + lambda D,
 *    with D = diag(N_ii) (Marquardt, the default: N'_ii = (1 + lambda) N_ii),
 *    D = I (Levenberg, MVG_LM_LEVENBERG), or D_ii = the largest N_ii met so
 *    far (MVG_LM_MARQUARDT_MAX, Moré's scaling).  A column of J that
 *    vanishes (N_ii == 0, so g_i == 0 and delta_i == 0) gets D_ii =
 *    max_j N_jj to keep N' positive definite.  The system is solved in the
 *    scaled unknowns y_i = c_i delta_i, c_i = sqrt(D_ii) of the Marquardt
 *    kinds (sqrt(N_ii) for Levenberg): Jacobi scaling, exact in exact
 *    arithmetic, so the tests of step 3 do not depend on the units of x;
 *    with either Marquardt kind the iterates are invariant under a
 *    rescaling x -> diag(s) x.
 *    lambda starts at options.lambda0 (1e-3).  A trial x + delta whose cost
 *    is strictly lower is accepted and lambda /= lambda_down (10), but never
 *    below MVG_EPS (unless lambda0 was already below it).  Otherwise
 *    lambda *= lambda_up (10; from 0 it jumps to MVG_EPS) and N' delta = g
 *    is solved again with the same J, until a step lowers the cost, the
 *    step is below the increment tolerance, or lambda exceeds lambda_max.
 * 3. Linear solve: Cholesky of N' (mvg_chol_factor).  If N' is not
 *    numerically positive definite, the same step is obtained from the
 *    least-squares problem [A; sqrt(lambda D)] delta ~ [e; 0] by Householder
 *    QR (mvg_qr_lstsq), which has half the condition number in digits.  If
 *    that too is rank deficient the trial counts as a rejected step.
 * 4. Finite differences (no Jacobian callback): column i of J is
 *    (f(x + h_i e_i) - f(x)) / h_i with h_i = max(|diff_rel * x_i|,
 *    diff_abs) = max(|1e-4 x_i|, 1e-6) by default (Hartley §4.3); the
 *    central option uses (f(x + h_i e_i) - f(x - h_i e_i)) / (2 h_i).
 *    h_i is rounded so that (x_i + h_i) - x_i is exact.
 * 5. Stopping, tested in this order (each test is one function of
 *    src/opt/lm_rules.c, the same for the small LM below):
 *      gradient:  max_j |g_j| / sqrt(N_jj * C) <= gtol (the cosine of the
 *                 angle between e and a column of A, MINPACK's gtol), or
 *                 g == 0, tested after each Jacobian;
 *      increment: |delta_i| <= xtol * (|x_i| + xtol) or x_i + delta_i ==
 *                 x_i, for every i (Hartley §4.3's "minimum increment", per
 *                 component so that parameters of different magnitudes
 *                 count alike; the second form ends the solve even with
 *                 xtol = 0 once no step can change x), tested
 *                 on every trial step; an improving small step is still
 *                 accepted first;
 *      small cost: C <= ctol * C(x0) after an accepted step (a zero-residual
 *                 problem solved to rounding level; default MVG_EPS^2);
 *      cost:      (C_old - C_new) <= ftol * C_old after an accepted step;
 *      lambda:    lambda > lambda_max without an improving step;
 *      iterations: max_iter Jacobians.
 * 6. After every accepted step the optional after_step callback may modify x
 *    in place (Hartley §5 folds incremental rotations into base rotations).
 *    If it changed any entry of x, f is evaluated again there.
 * 7. Geodesic acceleration (options.accel = 1; Transtrum & Sethna,
 *    "Improvements to the Levenberg-Marquardt algorithm for nonlinear
 *    least-squares minimization", 2012, eqs. 14-16 and 21): with v the
 *    damped step of 2, the second directional derivative of the residual
 *    along v is differenced, r_vv ~ (2/h) ((r(x + h v) - r(x)) / h - J v)
 *    (h = accel_h, one more f evaluation per trial), the acceleration a
 *    solves N' a = -A^T S r_vv with the same N', and the trial step is
 *    v + a/2.  A trial with 2 |a| / |v| > accel_alpha (norms in the scaled
 *    unknowns y_i = c_i delta_i of 2, so unit-free) is rejected as a step
 *    that does not lower C.  It keeps a step from following a straight line
 *    off the curved valley of the cost - the "parameter evaporation" of
 *    exponential models, where a rate constant runs to where exp(-b x)
 *    underflows and the model loses a term.  If f is not finite at
 *    x + h v, or if the difference
 *    e(x + h v) - e(x) + h A v is within 1000 MVG_EPS of the norms of e and
 *    f at the two points (the residual is linear along v to working
 *    precision: what is left is rounding, which near the minimum, where v
 *    is small, would otherwise stall the solve), the trial goes on without
 *    acceleration.
 * 8. Restart rule (options.restart = 1): if the last Jacobian of the run
 *    has a zero column (N_jj == 0: the model no longer depends on that
 *    parameter, as when a rate constant has run to where its exponential
 *    underflows) and the run ended with MVG_OK or MVG_ENOCONV, the solve
 *    is run again from x0 with damping MVG_LM_MARQUARDT_MAX (Moré's
 *    running-max diagonal keeps the damping of a column that vanishes);
 *    the run with the lower final cost is returned (its termination,
 *    status and x), the counters of the report add both runs.
 *
 * ---------------------------------------------------------------- statuses
 * mvg_lm_solve returns
 *   MVG_OK          converged (gradient, increment, small cost, cost) or
 *                   no further reduction possible (lambda_max); x holds the
 *                   solution;
 *   MVG_ENOCONV     max_iter reached; x holds the best point found;
 *   MVG_ECALLBACK   a callback (func, jac, after_step, progress) returned
 *                   nonzero; x holds the last accepted point;
 *   MVG_ENONFINITE  func or jac produced NaN/Inf (see nonfinite_retry);
 *                   x holds the last accepted point (x0 if it was at x0);
 *   MVG_ENOTPD      the full weight matrix is not positive definite
 *                   (x untouched, report untouched);
 *   MVG_EINVAL      NULL pointer, n_params < 1, n_resid < 0 (or n_params +
 *                   n_resid > INT32_MAX), a NaN/Inf in
 *                   x0, yhat or the weights, negative diagonal weights, or
 *                   invalid options (x and report untouched);
 *   MVG_ENOMEM      arena smaller than mvg_lm_workspace (x and report
 *                   untouched).
 * In all cases except EINVAL/ENOMEM/ENOTPD the report is filled, and the
 * arena is always restored to its entry mark.
 */
#ifndef MVG_LM_H
#define MVG_LM_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* f = f(x): fill f[0..n_resid).  x must not be modified.  Return 0 to
 * continue, nonzero to stop the solve (MVG_ECALLBACK). */
typedef int (*mvg_lm_func)(void *user, const mvg_real *x, mvg_real *f);
/* J = df/dx at x: J[i * n_params + j] = d f_i / d x_j (row-major,
 * n_resid x n_params).  Return 0 to continue, nonzero to stop. */
typedef int (*mvg_lm_jac)(void *user, const mvg_real *x, mvg_real *J);
/* Called after every accepted step with the new x, which it may modify in
 * place (Hartley §5).  Return 0 to continue, nonzero to stop. */
typedef int (*mvg_lm_after_step)(void *user, mvg_real *x);

typedef enum mvg_lm_weight {
    MVG_LM_WEIGHT_NONE = 0,  /* W = I; weights ignored                       */
    MVG_LM_WEIGHT_DIAG,      /* W = diag(weights[0..n_resid)), each >= 0     */
    MVG_LM_WEIGHT_FULL       /* W = weights, n_resid x n_resid symmetric PD,
                                row-major with leading dimension ldw; all
                                entries must be finite, only the lower
                                triangle is used                            */
} mvg_lm_weight;

typedef struct mvg_lm_problem {
    int n_params;               /* m >= 1                                    */
    int n_resid;                /* n >= 0 (usually >= n_params)              */
    mvg_lm_func func;           /* required                                  */
    mvg_lm_jac jac;             /* NULL: finite differences                  */
    mvg_lm_after_step after_step; /* NULL: none                              */
    void *user;                 /* passed to func, jac, after_step           */
    const mvg_real *yhat;       /* goal vector (n_resid), NULL = zeros       */
    mvg_lm_weight weight;
    const mvg_real *weights;    /* see mvg_lm_weight; NULL with WEIGHT_NONE  */
    int ldw;                    /* leading dimension for WEIGHT_FULL         */
} mvg_lm_problem;

typedef enum mvg_lm_damping {
    MVG_LM_MARQUARDT = 0,       /* N'_ii = (1 + lambda) N_ii (Hartley §4.2)  */
    MVG_LM_LEVENBERG,           /* N' = N + lambda I                         */
    MVG_LM_MARQUARDT_MAX        /* N'_ii = N_ii + lambda max_k N_ii(x_k), the
                                   largest N_ii met so far (Moré 1978, as in
                                   MINPACK): a column that fades far from the
                                   solution keeps its damping               */
} mvg_lm_damping;

typedef enum mvg_lm_diff {
    MVG_LM_DIFF_FORWARD = 0,    /* n_params extra evaluations per Jacobian   */
    MVG_LM_DIFF_CENTRAL         /* 2 n_params, error O(h^2) instead of O(h)  */
} mvg_lm_diff;

/* State passed to the progress callback after every accepted step. */
typedef struct mvg_lm_iter {
    int iteration;              /* 1, 2, ... (Jacobians evaluated so far)    */
    mvg_real cost;              /* C at the accepted x                       */
    mvg_real lambda;            /* damping for the next step                 */
    mvg_real step_norm;         /* ||delta||_2 of the accepted step          */
    mvg_real grad_cos;          /* gradient measure of the stop test 5       */
    int n_fev;                  /* func calls so far                         */
    const mvg_real *x;          /* current x (n_params), read-only           */
} mvg_lm_iter;

typedef int (*mvg_lm_progress)(void *user, const mvg_lm_iter *it);

typedef struct mvg_lm_options {
    int max_iter;               /* Jacobian evaluations                 100  */
    mvg_real lambda0;           /* initial lambda                      1e-3  */
    mvg_real lambda_up;         /* factor after a rejected step (> 1)    10  */
    mvg_real lambda_down;       /* divisor after an accepted step (> 1)  10  */
    mvg_real lambda_max;        /* give up above this                  1e16  */
    mvg_real xtol;              /* increment tolerance  1e-2 sqrt(MVG_EPS)   */
    mvg_real ftol;              /* relative cost reduction    100 MVG_EPS    */
    mvg_real gtol;              /* gradient cosine                MVG_EPS    */
    mvg_real ctol;              /* cost relative to C(x0)     MVG_EPS^2      */
    mvg_lm_damping damping;     /*                           MVG_LM_MARQUARDT */
    mvg_lm_diff diff;           /*                        MVG_LM_DIFF_FORWARD */
    mvg_real diff_rel;          /* relative difference step           1e-4  */
    mvg_real diff_abs;          /* absolute difference step           1e-6  */
    int nonfinite_retry;        /* 0: a NaN/Inf f at a trial point ends the
                                   solve (MVG_ENONFINITE); 1: the trial is
                                   rejected and lambda raised, as a failed
                                   step (NaN at x0 or in J still ends it).  0 */
    int accel;                  /* 1: geodesic acceleration (step 7 below)  0 */
    mvg_real accel_alpha;       /* its acceptance bound 2|a|/|v| <= alpha 0.75 */
    mvg_real accel_h;           /* its difference step along v           0.1 */
    int restart;                /* 1: the restart rule (step 8 below)      0 */
    mvg_lm_progress progress;   /* NULL: none                                */
    void *progress_user;
} mvg_lm_options;

typedef enum mvg_lm_termination {
    MVG_LM_NOT_RUN = 0,         /* never started (report of a failed check)  */
    MVG_LM_CONV_GRAD,           /* gradient test 5; x is a stationary point  */
    MVG_LM_CONV_STEP,           /* increment below xtol, or too small to
                                   change x                                  */
    MVG_LM_CONV_COST,           /* relative cost reduction below ftol        */
    MVG_LM_CONV_SMALL_COST,     /* C <= ctol C(x0)                           */
    MVG_LM_NO_REDUCTION,        /* lambda > lambda_max: no step lowers C; x
                                   is a minimum to working precision, or J
                                   is wrong                                  */
    MVG_LM_MAX_ITER,            /* MVG_ENOCONV; x is the best point found    */
    MVG_LM_USER_STOP,           /* MVG_ECALLBACK; x = last accepted point    */
    MVG_LM_NONFINITE            /* MVG_ENONFINITE; x = last accepted point   */
} mvg_lm_termination;

typedef struct mvg_lm_report {
    mvg_lm_termination termination;
    int iterations;             /* Jacobians evaluated                       */
    int n_fev;                  /* func calls, finite differences included   */
    int n_jev;                  /* Jacobians (analytic or differenced)       */
    int n_solves;               /* damped systems solved                     */
    int n_qr;                   /* ... of which by the QR fallback           */
    int n_rejected;             /* trial steps that did not lower C          */
    mvg_real initial_cost;      /* C(x0)                                     */
    mvg_real final_cost;        /* C at the returned x                       */
    mvg_real lambda;            /* final lambda                              */
    mvg_real grad_cos;          /* last gradient measure (test 5)            */
    mvg_real step_norm;         /* last accepted ||delta||_2                 */
} mvg_lm_report;

/* Fill o with the defaults listed in mvg_lm_options.  o NULL: no-op. */
void mvg_lm_options_default(mvg_lm_options *o);
/* MVG_OK if every option is in range (max_iter >= 1, lambda0 >= 0,
 * lambda_up > 1, lambda_down > 1, lambda_max > lambda0, xtol, ftol, gtol,
 * ctol >= 0, diff_rel > 0 or diff_abs > 0, nonfinite_retry 0 or 1, accel 0
 * or 1 (with 1: accel_alpha > 0 and accel_h > 0, finite), restart 0 or 1,
 * enums
 * valid, all finite), MVG_EINVAL otherwise. */
mvg_status mvg_lm_options_check(const mvg_lm_options *o);

/* Static name of a termination reason ("converged: gradient", ...). */
const char *mvg_lm_termination_name(mvg_lm_termination t);

/* Bytes of arena mvg_lm_solve needs (exact, the rule of core.h: 0 for p
 * NULL, n_params < 1, n_resid < 0 or n_params + n_resid > INT32_MAX, for
 * which mvg_lm_solve returns MVG_EINVAL; SIZE_MAX on overflow).  Depends
 * on the dims and the weight kind, and covers every damping and difference
 * scheme: O(n_resid * n_params + n_params^2), plus n_resid^2 for
 * WEIGHT_FULL. */
size_t mvg_lm_workspace(const mvg_lm_problem *p);

/* Minimise C(x) from x (in: x0, out: solution; n_params).  o may be NULL
 * (defaults).  report may be NULL.  See the status list above. */
mvg_status mvg_lm_solve(const mvg_lm_problem *p, const mvg_lm_options *o,
                        mvg_real *x, mvg_lm_report *report, mvg_arena *ws);

/* ---------------------------------------------------------------- covariance */

typedef enum mvg_lm_cov_scale {
    MVG_LM_COV_RESIDUAL = 0,    /* (J^T W J)^-1 * C / (n_resid - n_params):
                                   the residual variance estimates the
                                   unknown noise level (NIST's convention)   */
    MVG_LM_COV_UNSCALED         /* (J^T W J)^-1: W is the true C^-1          */
} mvg_lm_cov_scale;

/* Bytes of arena mvg_lm_covariance needs (exact; 0 for invalid dims as
 * mvg_lm_workspace, SIZE_MAX on overflow). */
size_t mvg_lm_covariance_workspace(const mvg_lm_problem *p);

/* Covariance of the estimate at x (usually the solution of mvg_lm_solve):
 * cov (n_params x n_params, leading dimension ldc) = (J^T W J)^-1, times
 * C(x) / (n_resid - n_params) for MVG_LM_COV_RESIDUAL.  J is evaluated
 * once (analytic, or differenced as options o say; o may be NULL).  The
 * inverse is formed from the QR factor R of S J, (R^T R)^-1, never from the
 * normal equations.  *sigma2 (may be NULL) gets C(x) / (n_resid - n_params)
 * (0 when n_resid == n_params).
 * Statuses: MVG_OK; MVG_EINVAL (as mvg_lm_solve, cov NULL, ldc < n_params,
 * or n_resid <= n_params with COV_RESIDUAL); MVG_ESINGULAR (J^T W J
 * numerically singular: the parameters are not all determined);
 * MVG_ENONFINITE, MVG_ECALLBACK (from func/jac); MVG_ENOTPD (weights);
 * MVG_ENOMEM.  cov and sigma2 are written only on MVG_OK. */
mvg_status mvg_lm_covariance(const mvg_lm_problem *p, const mvg_lm_options *o,
                             const mvg_real *x, mvg_lm_cov_scale scale,
                             mvg_real *cov, int ldc, mvg_real *sigma2,
                             mvg_arena *ws);

/* ---------------------------------------------------------------- Jacobian check */

/* Bytes of arena mvg_lm_check_jacobian needs (exact; 0 for invalid dims
 * as mvg_lm_workspace, SIZE_MAX on overflow). */
size_t mvg_lm_check_jacobian_workspace(const mvg_lm_problem *p);

/* Compare p->jac at x with central differences D of p->func (relative
 * step h_j = cbrt(MVG_EPS) * |x_j|, cbrt(MVG_EPS) at x_j = 0; weights and
 * yhat are ignored).  *max_err gets
 *     max_ij |J_ij - D_ij| / (|J_ij| + |D_ij| + ||f||_inf / |x_j|)
 * (||f||_inf for x_j = 0), a number in [0, 1]: about MVG_EPS^(2/3) (4e-11
 * in double, 2e-5 in float) times the function's relative curvature for a
 * correct Jacobian; an entry off by a relative r scores about
 * r |J_ij| / (2 |J_ij| + ||f||_inf / |x_j|).  The floor ||f|| / |x_j|
 * is the derivative's natural scale (where the difference's rounding error
 * lives), so entries far below it (rows where f is negligible) are not
 * judged.  *row, *col (may be
 * NULL) get the worst entry.
 * Statuses: MVG_OK; MVG_EINVAL (NULL p/func/jac/x/max_err/ws, bad dims,
 * NaN in x); MVG_ENONFINITE (f, J or a difference not finite);
 * MVG_ECALLBACK; MVG_ENOMEM.  Outputs are written only on MVG_OK. */
mvg_status mvg_lm_check_jacobian(const mvg_lm_problem *p, const mvg_real *x,
                                 mvg_real *max_err, int *row, int *col,
                                 mvg_arena *ws);

/* ================================================================ small LM
 *
 * mvg_lm_small_solve: the small dense LM of the library's own refinements
 * (triangulation and resection, mvg/refine.h; stage 5's projective ->
 * Euclidean LM, Hartley §7; the DAQ polish, Kanatani App. A).  One
 * contract:
 *
 *   cost      C(x) = 1/2 sum_i r_i(x)^2, given by the caller's eval together
 *             with, on request, N = J^T J (n x n, row-major) and
 *             g = J^T r (n), J = dr/dx: the problem is given by its normal
 *             equations, so that a caller may form them without storing J
 *             (the triangulation sums 2 x 3 blocks).
 *   step      (Hartley §4.2, Marquardt's scaling) with c_j = sqrt(N_jj)
 *             (1 for a zero column), the system
 *                 (C^-1 N C^-1 + (lambda + MVG_REAL_MIN) I) y = -C^-1 g,
 *             delta = C^-1 y, is factored by Cholesky: the positive-
 *             definiteness test does not depend on the units of x.  A
 *             failed factorization counts as a rejected trial.
 *   renorm    optional: the trial x + delta is passed to o->renorm before it
 *             is evaluated (a parametrisation with a gauge: the DAQ polish
 *             rescales its 4 x 3 G to unit norm).
 *   damping   MVG_LM_DAMP_HARTLEY: lambda /= lambda_down (never below
 *             MVG_EPS) after a step that lowers C, lambda *= lambda_up after
 *             one that does not (the rule of mvg_lm_solve, the same code);
 *             MVG_LM_DAMP_GAIN_RATIO: Nielsen's rule (Madsen, Nielsen &
 *             Tingleff 2004, eq. 3.16; as mvg/ba.h's MVG_BA_DAMP_GAIN_RATIO):
 *             rho = (C(x) - C(x + delta)) / (L(0) - L(delta)) with the
 *             model L(delta) = C + delta^T g + 1/2 delta^T N delta; a step
 *             is taken when rho > min_gain, then lambda *= max(1/3,
 *             1 - (2 rho - 1)^3), nu = 2; otherwise lambda *= nu, nu *= 2.
 *   stopping  the tests of mvg_lm_solve (mvg/lm.h step 5; one definition,
 *             src/opt/lm_rules.c), in this order:
 *               gradient    max_j |g_j| / sqrt(N_jj sum r^2) <= gtol, after
 *                           each Jacobian (gtol = 0: not tested);
 *               small cost  C == 0 (at the start or after a step);
 *               cost        C_old - C_new <= ftol C_old after a step;
 *               increment   per component as mvg_lm_solve
 *                           (MVG_LM_STEP_COMPONENT), or on the whole vector
 *                           |delta| <= xtol (|x| + xtol)
 *                           (MVG_LM_STEP_NORM), after every trial;
 *               lambda      lambda > lambda_max after a rejected trial;
 *               iterations  max_iter trials (accepted or rejected: unlike
 *                           mvg_lm_solve's count of Jacobians).
 *
 * Statuses: MVG_OK (rep->termination says which test stopped it,
 *   MVG_LM_MAX_ITER included); MVG_EINVAL (n < 1, NULL x or eval, invalid
 *   options; x untouched); MVG_EDEGENERATE (eval fails at the start: x
 *   untouched); MVG_ECALLBACK (o->progress or o->renorm returned nonzero:
 *   x = the last accepted point); MVG_ENOMEM (arena below
 *   mvg_lm_small_workspace; x untouched).  rep may be NULL; it is written
 *   on MVG_OK and MVG_ECALLBACK.  A failure of eval at a trial point is a
 *   rejected step; at an accepted point (where the Jacobian is asked for)
 *   it ends the run with MVG_LM_NONFINITE, status MVG_OK and x = that
 *   point, its cost the one eval gave without the Jacobian.
 */

/* eval: *cost = 1/2 sum r(x)^2 and, when N != NULL, N = J^T J (n x n) and
 * g = J^T r (n).  x must not be modified.  Nonzero: x is outside the
 * domain (a rejected trial). */
typedef int (*mvg_lm_small_eval)(void *user, const mvg_real *x, mvg_real *cost,
                                 mvg_real *N, mvg_real *g);

typedef enum mvg_lm_step_test {
    MVG_LM_STEP_COMPONENT = 0,  /* per component, as mvg_lm_solve            */
    MVG_LM_STEP_NORM            /* |delta|_2 <= xtol (|x|_2 + xtol)          */
} mvg_lm_step_test;

typedef enum mvg_lm_small_damping {
    MVG_LM_DAMP_HARTLEY = 0,    /* x lambda_up / lambda_down (Hartley §4.2)  */
    MVG_LM_DAMP_GAIN_RATIO      /* Nielsen's gain-ratio rule                 */
} mvg_lm_small_damping;

typedef struct mvg_lm_small_options {
    int max_iter;               /* trial steps                          50  */
    mvg_real ftol;              /* relative cost reduction    100 MVG_EPS   */
    mvg_real xtol;              /* increment             1e-2 sqrt(MVG_EPS) */
    mvg_real gtol;              /* gradient cosine (0: off)       MVG_EPS   */
    mvg_lm_step_test step_test; /*                     MVG_LM_STEP_COMPONENT */
    mvg_lm_small_damping damping; /*                     MVG_LM_DAMP_HARTLEY */
    mvg_real lambda0;           /* initial lambda (>= MVG_EPS)        1e-3  */
    mvg_real lambda_up;         /* Hartley: factor after a rejection    10  */
    mvg_real lambda_down;       /* Hartley: divisor after a step        10  */
    mvg_real lambda_max;        /* give up above this                 1e12  */
    mvg_real min_gain;          /* gain ratio: take a step if rho > this,
                                   in [0, 1)                          1e-3  */
    /* optional: map a trial point onto the parametrisation in place
     * (before eval).  Nonzero stops the run (MVG_ECALLBACK). */
    int (*renorm)(void *user, mvg_real *x);
    /* optional: after each accepted step, with the trial count and C.
     * Nonzero stops the run (MVG_ECALLBACK). */
    int (*progress)(void *user, int iter, mvg_real cost);
    void *user;                 /* passed to renorm and progress            */
} mvg_lm_small_options;

typedef struct mvg_lm_small_report {
    mvg_lm_termination termination; /* CONV_GRAD, CONV_STEP, CONV_COST,
                                   CONV_SMALL_COST (C == 0), NO_REDUCTION,
                                   MAX_ITER, USER_STOP, NONFINITE           */
    int iterations;             /* trials (accepted or rejected)             */
    int accepted;               /* steps taken                               */
    int n_eval;                 /* eval calls                                */
    mvg_real initial_cost;      /* C(x0) = 1/2 sum r^2                       */
    mvg_real final_cost;        /* C at the returned x                       */
    mvg_real lambda;            /* final lambda                              */
} mvg_lm_small_report;

/* Fill o with the defaults above (no-op on NULL). */
void mvg_lm_small_options_default(mvg_lm_small_options *o);
/* MVG_OK if the options are in range (max_iter >= 0; ftol, xtol, gtol >= 0;
 * lambda0 >= MVG_EPS; lambda_up, lambda_down > 1; lambda_max > lambda0;
 * 0 <= min_gain < 1; all finite; enums valid), MVG_EINVAL otherwise. */
mvg_status mvg_lm_small_options_check(const mvg_lm_small_options *o);

/* Reals of caller scratch mvg_lm_small_solve_buf needs for n unknowns. */
#define MVG_LM_SMALL_SCRATCH(n) (2 * (n) * (n) + 3 * (n))
/* Bytes of arena mvg_lm_small_solve needs (exact; 0 for n < 1, SIZE_MAX on
 * overflow): one block of MVG_LM_SMALL_SCRATCH(n) reals. */
size_t mvg_lm_small_workspace(int n);

/* Minimise C from x (in: x0, out: the best point found; n).  o may be NULL
 * (defaults).  The arena is restored to its entry mark.  Statuses above. */
mvg_status mvg_lm_small_solve(int n, mvg_real *x, mvg_lm_small_eval eval, void *user,
                              const mvg_lm_small_options *o, mvg_lm_small_report *rep,
                              mvg_arena *ws);
/* The same with caller scratch of MVG_LM_SMALL_SCRATCH(n) reals (not
 * aliasing x) instead of an arena, for fixed small n on the stack; NULL
 * scratch is MVG_EINVAL. */
mvg_status mvg_lm_small_solve_buf(int n, mvg_real *x, mvg_lm_small_eval eval, void *user,
                                  const mvg_lm_small_options *o, mvg_lm_small_report *rep,
                                  mvg_real *scratch);

#ifdef __cplusplus
}
#endif
#endif /* MVG_LM_H */

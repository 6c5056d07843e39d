/* mvg/lp.h - bounded revised simplex (primal and dual) for linear programs.
 *
 * Problem (all vectors in mvg_real, A row-major):
 *
 *      minimise (or maximise)   c^T x + obj_offset
 *      subject to               row_lo[i] <= a_i^T x <= row_up[i]   i < rows
 *                               col_lo[j] <=   x_j   <= col_up[j]   j < cols
 *
 * One form covers every row type:  a^T x <= b  is (lo, up) = (-INF, b);
 * a^T x >= b is (b, +INF);  a^T x = b is (b, b);  a range is (lo, up).
 * A missing side is -MVG_LP_INF / +MVG_LP_INF (any value with
 * |v| >= MVG_REAL_MAX counts as infinite).  col_lo / col_up may be NULL:
 * then every variable is in [0, +INF).  A free variable has
 * (-MVG_LP_INF, +MVG_LP_INF); it is handled natively (nonbasic at 0 until it
 * enters, never leaves the basis), not by splitting.
 *
 * Method: revised simplex on [A  -I] (x, s) = 0 with one logical s_i = a_i^T x
 * per row carrying the row bounds; all variables bounded (bound flips in the
 * ratio test).
 * - If the all-logical start is dual feasible (the cheiral LP; min c^T x
 *   with c >= 0 at lower bounds) a dual simplex (largest violation leaves,
 *   Harris dual ratio test) runs first.
 * - Otherwise, or when the dual stalls, composite primal phase 1 minimises
 *   the sum of bound violations with a long-step (breakpoint-passing) ratio
 *   test; phase 2 minimises the cost.  The primal simplex always makes the
 *   final optimality check, after a fresh reinversion.
 * - Pricing: Dantzig (largest |d_j|); ratio test: Harris two-pass.
 * - Anti-cycling: after opts.stall_limit consecutive degenerate steps the
 *   bounds of the basic variables are widened by small random amounts
 *   (removed again at the end, the primal then cleans up); if it stalls
 *   again, Bland's rule (smallest index enters, smallest index leaves
 *   among ties) until the objective moves.
 * - Basis inverse in product form (eta file) from B0 = -I, reinverted with
 *   partial pivoting every MVG_LP_REFACTOR updates (fewer, down to 8, when
 *   min(rows, cols) is small); x_B is then recomputed from scratch;
 *   dependent basic columns found there are replaced by logicals.
 * - Rows and columns are scaled by powers of two (geometric mean passes,
 *   then equilibration), so the tolerances in mvg_lp_options apply to data
 *   of unit size; the cost is not rescaled (dual_tol is absolute on c_j
 *   times the column scale).
 *
 * A and the etas are stored packed (nonzeros only), so an iteration costs
 * about nnz(A) + nnz(etas) + rows.  The workspace is sized for the dense
 * worst case: rows x cols (value + index) for A and (min(rows, cols) +
 * refactor period) x rows for the eta file, so a problem with few columns
 * and many rows (the cheiral LP) stays small: about 1.7 MB for 5015 x 4.
 *
 * Duals: on MVG_OK, y (rows) and z (cols) satisfy c = A^T y + z.  For a
 * minimisation y_i >= 0 when the lower side of row i is active, <= 0 at the
 * upper side, 0 for an inactive row (z_j likewise for the bounds of x_j);
 * for a maximisation the signs flip.  The duality gap is
 *      c^T x - (sum_i y_i * b_i(active) + sum_j z_j * bound_j(active)) = 0.
 *
 * Example (Hartley §9: maximise the margin delta subject to
 * f_i^T v - delta >= g_i, i < N, with v in R^3 free; delta is capped at 1 so
 * the LP is never unbounded).  f is N x 3 row-major, g has N entries; A
 * (4 N), lo, up (N) are the caller's storage, ws an arena with at least
 * mvg_lp_workspace(N, 4) bytes free:
 *
 *      static const mvg_real c[4] = {0, 0, 0, 1};
 *      static const mvg_real clo[4] = {-MVG_LP_INF, -MVG_LP_INF, -MVG_LP_INF, -MVG_LP_INF};
 *      static const mvg_real cup[4] = {MVG_LP_INF, MVG_LP_INF, MVG_LP_INF, 1};
 *      mvg_lp_problem p = {0};
 *      mvg_lp_report rep;
 *      mvg_real x[4];
 *      for (i = 0; i < N; i++) {              // row i: f_i^T v - delta >= g_i
 *          A[4 * i + 0] = f[3 * i + 0];
 *          A[4 * i + 1] = f[3 * i + 1];
 *          A[4 * i + 2] = f[3 * i + 2];
 *          A[4 * i + 3] = -1;
 *          lo[i] = g[i];
 *          up[i] = MVG_LP_INF;
 *      }
 *      p.rows = N; p.cols = 4; p.A = A; p.lda = 4; p.c = c;
 *      p.row_lo = lo; p.row_up = up; p.col_lo = clo; p.col_up = cup;
 *      p.maximize = 1;
 *      st = mvg_lp_solve(&p, NULL, x, NULL, NULL, &rep, &ws);
 *      // MVG_OK: v = (x[0], x[1], x[2]), delta = x[3] = rep.objective.
 *      // delta > 0: the strict inequalities hold at v; delta <= 0: they
 *      // have no solution.  Hartley solves twice, with the camera rows (8)
 *      // for det A' > 0 and negated for det A' < 0.
 * This start is dual feasible (delta at its cap, v free with zero cost),
 * so the dual simplex solves it in a few iterations of O(N) each.
 *
 * Reentrant; no allocation; scratch from the arena, given back on return.
 */
#ifndef MVG_LP_H
#define MVG_LP_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Infinite bound. */
#define MVG_LP_INF ((mvg_real)INFINITY)

/* @@ MVG_LP_REFACTOR: basis updates between reinversions (sizes the eta
 * file, hence mvg_lp_workspace). */
#ifndef MVG_LP_REFACTOR
#define MVG_LP_REFACTOR 64
#endif

/* Problem description.  All arrays are read only.  mvg_mps_read (io layer)
 * fills one of these. */
typedef struct mvg_lp_problem {
    int rows, cols;          /* rows >= 0, cols >= 0                         */
    const mvg_real *A;       /* rows x cols, row-major, leading dim lda      */
    int lda;                 /* >= max(1, cols)                              */
    const mvg_real *c;       /* cols objective coefficients                  */
    const mvg_real *row_lo;  /* rows; -MVG_LP_INF for no lower side          */
    const mvg_real *row_up;  /* rows; +MVG_LP_INF for no upper side          */
    const mvg_real *col_lo;  /* cols or NULL (all 0)                         */
    const mvg_real *col_up;  /* cols or NULL (all +MVG_LP_INF)               */
    int maximize;            /* nonzero: maximise                            */
    mvg_real obj_offset;     /* constant added to the reported objective     */
} mvg_lp_problem;

/* Passed to the progress callback once per iteration. */
typedef struct mvg_lp_progress {
    int iteration;
    int phase;               /* 1: minimising infeasibility, 2: cost         */
    mvg_real infeasibility;  /* sum of scaled bound violations               */
    mvg_real objective;      /* scaled internal objective (phase 2)          */
} mvg_lp_progress;

typedef struct mvg_lp_options {
    int max_iter;            /* 0: automatic, 50 * (rows + cols) + 1000      */
    mvg_real primal_tol;     /* bound violation tolerance (scaled problem);
                                default 0.1 sqrt(MVG_EPS)                    */
    mvg_real dual_tol;       /* reduced-cost tolerance (scaled); same        */
    mvg_real pivot_tol;      /* smallest pivot accepted; default sqrt(MVG_EPS) */
    int scale;               /* nonzero (default): scale rows and columns    */
    int bland;               /* nonzero: Bland's rule from the start         */
    int stall_limit;         /* degenerate steps before perturbing, then
                                before Bland; default 50                     */
    int dual;                /* nonzero (default): when the slack basis is
                                dual feasible but not primal feasible, start
                                with the dual simplex                        */
    /* Called once per iteration (may be NULL); nonzero return stops the
     * solve with MVG_ECALLBACK. */
    int (*progress)(void *user, const mvg_lp_progress *pr);
    void *user;
} mvg_lp_options;

typedef struct mvg_lp_report {
    mvg_status status;       /* same as the return value                     */
    mvg_real objective;      /* c^T x + obj_offset (valid on MVG_OK)         */
    int iterations;          /* simplex iterations (pivots + bound flips)    */
    int phase1_iterations;   /* of which in phase 1                          */
    int bound_flips;
    int bland_iterations;    /* iterations taken under Bland's rule          */
    int dual_iterations;     /* iterations of the dual simplex               */
    int refactorizations;
    mvg_real primal_infeas;  /* max bound violation of x and Ax (unscaled)   */
    mvg_real dual_infeas;    /* max sign violation of y, z (unscaled)        */
} mvg_lp_report;

void mvg_lp_options_default(mvg_lp_options *o);

/* Workspace bytes for a problem of the given size (exact, the rule of
 * core.h; independent of the data): 0 for negative sizes or sizes
 * mvg_lp_solve rejects (rows x cols or the eta file beyond int indices),
 * SIZE_MAX on overflow. */
size_t mvg_lp_workspace(int rows, int cols);

/* Solve the LP.
 * @param[in]  p     problem; A, c finite; bounds finite or +-infinite, never
 *                   NaN, lo <= up.
 * @param[in]  opt   options or NULL for the defaults.
 * @param[out] x     cols primal solution (written only on MVG_OK).
 * @param[out] y     rows row duals, or NULL (written only on MVG_OK).
 * @param[out] z     cols reduced costs, or NULL (written only on MVG_OK).
 * @param[out] rep   report, or NULL; filled on every status except MVG_EINVAL
 *                   and MVG_ENOMEM.
 * @param[in,out] ws arena with mvg_lp_workspace(rows, cols) bytes free.
 * x, y, z must not alias each other or the problem arrays.
 * @return MVG_OK optimal; MVG_EINVAL NULL/bad dimensions (also rows x cols
 *   or the eta file beyond 2^31 - 1 entries)/NaN/Inf in A or c,
 *   NaN bound or lo > up; MVG_ENOMEM arena too small (nothing written);
 *   MVG_EINFEASIBLE no point satisfies the constraints (to primal_tol);
 *   MVG_EUNBOUNDED the objective is unbounded on the feasible set;
 *   MVG_ENOCONV iteration limit reached; MVG_ECALLBACK stopped by progress.
 * rows == 0 or cols == 0 are valid (bounds alone decide).
 */
mvg_status mvg_lp_solve(const mvg_lp_problem *p, const mvg_lp_options *opt,
                        mvg_real *x, mvg_real *y, mvg_real *z,
                        mvg_lp_report *rep, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif /* MVG_LP_H */

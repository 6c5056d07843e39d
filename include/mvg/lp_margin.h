/* mvg/lp_margin.h - the margin LP of Hartley §9 by a small dense dual
 * active-set method.
 *
 * Problem (A row-major, n x d, leading dimension lda; pi in R^d):
 *
 *      maximise   delta
 *      over       (pi, delta)
 *      subject to a_r . pi - delta >= 0     r < n
 *                 -1 <= pi_k <= 1           k < d
 *                 delta <= 1
 *
 * The cheiral inequalities (7) and (8) of Hartley §9 have this form (d = 4,
 * pi the plane in homogeneous coordinates, each row a unit-norm point or
 * camera centre): delta > 0 proves a plane with every a_r . pi > 0.  The
 * problem is always feasible (pi = 0, delta = 0) and bounded (delta <= 1),
 * so the optimum delta* is in [0, 1]; for any pi in the box the best
 * delta is min(1, min_r a_r . pi).
 *
 * Method: the dual simplex on the primal, as an active-set method on the
 * d + 1 unknowns x = (pi, delta) (the "dual" method of Goldfarb-Idnani
 * specialised to a linear objective).  The 2 (d + 1) + n constraints are
 * n_j . x >= b_j (a row: ((a_r, -1), 0); a bound: (+-e_k, -1), including
 * delta >= -1, which never binds: delta* >= 0).  A vertex is d + 1 active
 * constraints with nonsingular normals M; x = M^-1 b and the multipliers
 * lambda = -M^-T e_delta (e_delta = -sum lambda_i n_i).  The start
 * delta = 1, pi_k = +-1 (the sign of column k's sum, so most rows start
 * near satisfied) has lambda = (1 on delta's cap, 0 on the box): dual
 * feasible.  Each iteration adds the most violated constraint q
 * (violation relative to 1 + sum_k |n_qk x_k|, the size of its terms) and
 * drops the active one that the dual ratio test picks (lambda_i - t
 * alpha_i >= 0 with alpha = M^-T n_q; Harris' two passes: among the
 * ratios within a tolerance of the smallest, the largest pivot alpha_i),
 * so lambda stays >= 0 (to tol) and delta never increases.  At this size
 * no update is worth its code: M^-1 is formed afresh every iteration by
 * Gauss-Jordan with partial pivoting (from the identity, each active
 * constraint pivoted in on its largest entry), (d + 1)^3 flops against
 * the n (d + 1) of the scan, and x and lambda are recomputed from it, so
 * there is no drift.  Why not the general mvg_lp_solve: the same dual
 * simplex, but its Netlib machinery (scaling, eta file, long step,
 * perturbation) costs ~9 KB of Cortex-M7 code and an n x (d + 1) packed
 * copy of A plus an eta file in the arena; this is ~2 KB and needs
 * neither.  On the cheiral LPs of synthetic scenes and the Oxford house it
 * takes 2-10 iterations where mvg_lp_solve takes 5-19
 * (docs/bench/lp.md).
 *
 * Degeneracy: at the start every box multiplier is 0, so the first steps
 * are degenerate (t = 0: a box constraint is released, delta stays); ties
 * go to the largest pivot.  After 4 (d + 1) consecutive degenerate steps
 * Bland's rule takes over (the lowest-numbered violated constraint enters,
 * the lowest-numbered tie leaves; rows are numbered first, in order) until
 * delta decreases again: the dual simplex with Bland's rule cannot cycle.
 *
 * Tolerances: a constraint counts as violated when n_j . x - b_j <
 * -tol (1 + sum_k |n_jk x_k|) (tol default 0.1 sqrt(MVG_EPS), as the
 * general LP's primal_tol).  The ratio test works on multipliers and
 * pivots scaled by the 1-norm of their constraint's normal (as if every
 * row had unit size, so a huge row's multiplier is not held to an absolute
 * slack): Harris' slack is tol, a pivot must exceed 256 MVG_EPS times the
 * largest |alpha_i|; an active set whose pivot in M^-1 falls below 16
 * MVG_EPS of its column is singular.  The returned delta is not the
 * vertex's: it is recomputed as min(1, min_r a_r . pi) at the returned pi
 * (clipped to the box), so (pi, delta) satisfies every row to rounding and
 * delta is attained; it is within about tol of the optimum.
 *
 * Workspace: (d + 1)^2 + 5 (d + 1) reals and d + 1 ints (independent of
 * n; 464 bytes at d = 4 in double).  An iteration costs n (d + 1) + (d + 1)^3
 * flops; from the start the method typically takes a few times d
 * iterations.
 *
 * Reentrant; no allocation; scratch from the arena, given back on return.
 */
#ifndef MVG_LP_MARGIN_H
#define MVG_LP_MARGIN_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* @@ MVG_LP_MARGIN_DMAX: largest d accepted. */
#define MVG_LP_MARGIN_DMAX 8
/* Largest n accepted (the automatic iteration cap stays an int). */
#define MVG_LP_MARGIN_NMAX 200000000

typedef struct mvg_lp_margin_options {
    int max_iter;            /* 0: automatic, 10 (n + 2 d + 2) + 100         */
    mvg_real tol;            /* violation tolerance relative to the
                                constraint's size; 0: 0.1 sqrt(MVG_EPS)      */
    int bland;               /* nonzero: Bland's rule from the start         */
    /* Called once per iteration with the vertex's delta (may be NULL);
     * nonzero return stops the solve with MVG_ECALLBACK. */
    int (*progress)(void *user, int iteration, mvg_real delta);
    void *user;
} mvg_lp_margin_options;

typedef struct mvg_lp_margin_report {
    mvg_status status;       /* same as the return value                     */
    int iterations;          /* pivots: one constraint in, one out           */
    int degenerate;          /* of which left delta unchanged                */
    int bland;               /* of which chosen by Bland's rule              */
    mvg_real delta;          /* the returned delta                           */
    mvg_real tol;            /* the violation tolerance applied              */
} mvg_lp_margin_report;

void mvg_lp_margin_options_default(mvg_lp_margin_options *o);

/* Workspace bytes for n rows in dimension d (exact, the rule of core.h:
 * 0 for n < 0, n > MVG_LP_MARGIN_NMAX, d < 1 or d > MVG_LP_MARGIN_DMAX).
 * Does not grow with n. */
size_t mvg_lp_margin_workspace(int n, int d);

/* Solve the margin LP.
 * @param[in]  n     rows, 0 <= n <= MVG_LP_MARGIN_NMAX (n = 0: pi at the
 *                   start vertex, delta = 1)
 * @param[in]  d     dimension of pi, 1 <= d <= MVG_LP_MARGIN_DMAX
 * @param[in]  A     n x d, row-major, finite (may be NULL when n = 0)
 * @param[in]  lda   >= d
 * @param[in]  opt   options or NULL for the defaults
 * @param[out] pi    d values in [-1, 1]
 * @param[out] delta min(1, min_r a_r . pi)
 * @param[out] rep   report or NULL; filled on every status but MVG_EINVAL
 *                   and MVG_ENOMEM
 * @param[in,out] ws arena with mvg_lp_margin_workspace(n, d) bytes free
 * pi and delta must not alias A.
 * @return MVG_OK: optimal (to tol); MVG_EINVAL: NULL pointer, bad n, d,
 *   lda, NaN/Inf in A, max_iter < 0, tol < 0 or not finite; MVG_ENOMEM:
 *   arena too small (nothing written); MVG_ENOCONV: max_iter reached;
 *   MVG_ECALLBACK: stopped by progress; MVG_ESINGULAR: the active set lost
 *   rank or no pivot passed the test (rounding; not seen on data of unit
 *   size).  On the last three pi and delta are still written: the last
 *   vertex's pi and its attained delta, a feasible point, not the optimum.
 */
mvg_status mvg_lp_margin(int n, int d, const mvg_real *A, int lda,
                         const mvg_lp_margin_options *opt, mvg_real *pi,
                         mvg_real *delta, mvg_lp_margin_report *rep, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif /* MVG_LP_MARGIN_H */

/* mvg/refine.h - options and report of the geom layer's small nonlinear
 * refinements (triangulation, resection): a damped Gauss-Newton
 * (Levenberg-Marquardt, Hartley §4.2) on the reprojection error, with the
 * normal equations solved by Cholesky (3 or 12 parameters).
 */
#ifndef MVG_REFINE_H
#define MVG_REFINE_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvg_refine_options {
    int max_iter;     /* accepted + rejected steps; default 50 */
    mvg_real ftol;    /* stop when the cost falls by < ftol * cost; default 1e-12
                         in double, 1e-6 in float (i.e. ~ 4500 MVG_EPS) */
    mvg_real xtol;    /* stop when |step| < xtol * (|params| + xtol); same default */
    /* optional: called after each accepted step with the iteration and the
     * cost; nonzero return stops the run with MVG_ECALLBACK */
    int (*progress)(void *user, int iter, mvg_real cost);
    void *user;
} mvg_refine_options;

typedef enum mvg_refine_termination {
    MVG_REFINE_FTOL = 0,   /* relative cost decrease below ftol */
    MVG_REFINE_XTOL,       /* relative step below xtol */
    MVG_REFINE_ZERO_COST,  /* cost exactly zero */
    MVG_REFINE_MAX_ITER,   /* max_iter steps taken (estimate still improved) */
    MVG_REFINE_NO_DESCENT, /* damping grew without finding a lower cost */
    MVG_REFINE_USER_STOP   /* progress returned nonzero */
} mvg_refine_termination;

typedef struct mvg_refine_report {
    int iterations;        /* steps tried (accepted or not) */
    int accepted;          /* steps accepted */
    mvg_real initial_cost; /* sum of squared reprojection errors (px^2) */
    mvg_real final_cost;
    mvg_refine_termination termination;
} mvg_refine_report;

/* Fill o with the defaults above (no-op on NULL). */
void mvg_refine_options_default(mvg_refine_options *o);

/* The small dense LM these refinements run: the opt layer's
 * mvg_lm_small_solve (mvg/lm.h, which stage 5 of the pipeline calls
 * directly) with Hartley's x10 / /10 damping from 1e-3 up to 1e12, the
 * step test on the whole vector (xtol) and the cost test (ftol), no
 * gradient test: Hartley §4.2 damping on the normal equations, solved by
 * the Cholesky of the Jacobi-scaled J^T J.  The caller's eval gives the cost (sum of
 * squares) at p and, when JtJ != NULL, J^T J (np x np, row-major) and
 * J^T r (np); a nonzero return says p is outside the domain (a rejected
 * step).  Scratch: MVG_REFINE_LM_SCRATCH(np) reals, caller-owned, not
 * aliasing p.  p (np) is updated in place with the best point.
 * @return MVG_OK (rep->termination says why it stopped); MVG_EINVAL (np < 1,
 *   NULL p, eval, o or scratch, invalid options); MVG_EDEGENERATE (eval
 *   fails at the start; p untouched); MVG_ECALLBACK (progress stop; p =
 *   best so far).  rep may be NULL. */
#define MVG_REFINE_LM_SCRATCH(np) (2 * (np) * (np) + 3 * (np)) /* = MVG_LM_SMALL_SCRATCH */
typedef int (*mvg_refine_lm_eval)(void *ctx, const mvg_real *p, mvg_real *cost, mvg_real *JtJ,
                                  mvg_real *Jtr);
mvg_status mvg_refine_lm_small(int np, mvg_real *p, mvg_refine_lm_eval eval, void *ctx,
                               const mvg_refine_options *o, mvg_refine_report *rep,
                               mvg_real *scratch);

#ifdef __cplusplus
}
#endif
#endif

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

#ifdef __cplusplus
}
#endif
#endif

/* src/geom/refine.c - the options of the geom layer's refinements
 * (triangulation, resection) and mvg_refine_lm_small, their small dense
 * Levenberg-Marquardt (Hartley §4.2): the opt layer's mvg_lm_small_solve
 * behind the refine.h contract. */
#include "mvg/refine.h"
#include "mvg/lm.h"
#include "refine_internal.h"
#include <string.h>

void mvg_refine_options_default(mvg_refine_options *o)
{
    if (!o) return;
    o->max_iter = 50;
#ifdef MVG_REAL_FLOAT
    o->ftol = MVG_R(1e-6);
    o->xtol = MVG_R(1e-6);
#else
    o->ftol = MVG_R(1e-12);
    o->xtol = MVG_R(1e-12);
#endif
    o->progress = NULL;
    o->user = NULL;
}

int mvg__geom_refine_options_ok(const mvg_refine_options *o)
{
    return o->max_iter >= 0 && o->ftol >= 0 && o->xtol >= 0 &&
           isfinite(o->ftol) && isfinite(o->xtol);
}

/* mvg_refine_lm_small on the small LM of the opt layer (mvg/lm.h): the
 * caller's cost is sum r^2, the small LM's 1/2 sum r^2 (halving is exact,
 * so the iterates are those of the caller's cost), the damping Hartley's
 * x10 / /10 from 1e-3 up to 1e12, the step test on the whole vector, no
 * gradient test. */
typedef struct refine_adapter {
    mvg_refine_lm_eval eval;
    void *ctx;
    const mvg_refine_options *o;
} refine_adapter;

static int refine_eval(void *user, const mvg_real *x, mvg_real *cost, mvg_real *N, mvg_real *g)
{
    const refine_adapter *a = (const refine_adapter *)user;
    mvg_real c;
    int rc = a->eval(a->ctx, x, &c, N, g);
    if (rc == 0) *cost = MVG_R(0.5) * c;
    return rc;
}

static int refine_progress(void *user, int iter, mvg_real cost)
{
    const refine_adapter *a = (const refine_adapter *)user;
    return a->o->progress(a->o->user, iter, 2 * cost);
}

static mvg_refine_termination refine_term(mvg_lm_termination t)
{
    switch (t) {
    case MVG_LM_CONV_STEP: return MVG_REFINE_XTOL;
    case MVG_LM_CONV_SMALL_COST: return MVG_REFINE_ZERO_COST;
    case MVG_LM_MAX_ITER: return MVG_REFINE_MAX_ITER;
    case MVG_LM_USER_STOP: return MVG_REFINE_USER_STOP;
    case MVG_LM_NO_REDUCTION:
    case MVG_LM_NONFINITE: return MVG_REFINE_NO_DESCENT;
    default: return MVG_REFINE_FTOL;        /* CONV_COST (CONV_GRAD: gtol 0) */
    }
}

mvg_status mvg_refine_lm_small(int np, mvg_real *p, mvg_refine_lm_eval eval, void *ctx,
                               const mvg_refine_options *o, mvg_refine_report *rep,
                               mvg_real *scratch)
{
    mvg_lm_small_options lo;
    mvg_lm_small_report lr;
    refine_adapter a;
    mvg_status st;
    if (np < 1 || !p || !eval || !o || !scratch || !mvg__geom_refine_options_ok(o))
        return MVG_EINVAL;
    a.eval = eval;
    a.ctx = ctx;
    a.o = o;
    mvg_lm_small_options_default(&lo);
    lo.max_iter = o->max_iter;
    lo.ftol = o->ftol;
    lo.xtol = o->xtol;
    lo.gtol = 0;
    lo.step_test = MVG_LM_STEP_NORM;
    lo.progress = o->progress ? refine_progress : NULL;
    lo.user = &a;
    st = mvg_lm_small_solve_buf(np, p, refine_eval, &a, &lo, &lr, scratch);
    if (st != MVG_OK && st != MVG_ECALLBACK) return st;
    if (rep) {
        rep->iterations = lr.iterations;
        rep->accepted = lr.accepted;
        rep->initial_cost = 2 * lr.initial_cost;
        rep->final_cost = 2 * lr.final_cost;
        rep->termination = refine_term(lr.termination);
    }
    return st;
}

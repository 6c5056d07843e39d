/* src/geom/refine_internal.h - the private small LM of the geom layer. */
#ifndef MVG_REFINE_INTERNAL_H
#define MVG_REFINE_INTERNAL_H
#include "mvg/refine.h"

/* Scratch reals mvg__lm_small needs for np parameters. */
#define MVG__LM_SCRATCH(np) (2 * (np) * (np) + 3 * (np))

/* Cost (sum of squares) at p and, when JtJ != NULL, J^T J (np x np) and
 * J^T r (np).  Nonzero return: p is outside the domain (e.g. a point on a
 * principal plane). */
typedef int (*mvg__lm_eval)(void *ctx, const mvg_real *p, mvg_real *cost,
                            mvg_real *JtJ, mvg_real *Jtr);

/* 1 if the options are valid. */
int mvg__refine_options_ok(const mvg_refine_options *o);
/* Minimize from p (updated in place with the best point), with scratch
 * of MVG__LM_SCRATCH(np) reals.  MVG_OK, MVG_EDEGENERATE (eval fails at the start; p untouched),
 * MVG_ECALLBACK (progress stop; p = best so far).  rep may be NULL. */
mvg_status mvg__lm_small(int np, mvg_real *p, mvg__lm_eval eval, void *ctx,
                         const mvg_refine_options *o, mvg_refine_report *rep,
                         mvg_real *scratch);

#endif

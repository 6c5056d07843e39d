/* src/opt/lm_priv.h - helpers shared by the dense LM files (not public). */
#ifndef MVG_LM_PRIV_H
#define MVG_LM_PRIV_H
#include "mvg/lm.h"

/* Evaluation context: the problem, its whitening S (mvg/lm.h step 1) and
 * the function-call counter. */
typedef struct mvg__lm_ctx {
    const mvg_lm_problem *p;
    int m, n;             /* n_params, n_resid                         */
    mvg_real *sw;         /* WEIGHT_DIAG: sqrt(w_i) (n), else NULL     */
    mvg_real *L;          /* WEIGHT_FULL: W = L L^T (n x n), else NULL */
    int n_fev;
} mvg__lm_ctx;

/* MVG_OK if p is a well-formed problem (pointers, dims, finite yhat and
 * weights, diagonal weights >= 0), MVG_EINVAL otherwise. */
mvg_status mvg__lm_check_problem(const mvg_lm_problem *p);
/* Entry checks of mvg_lm_solve / mvg_lm_covariance: p well-formed, x
 * (n_params) finite, ws not NULL, *o valid; *o == NULL is replaced by def
 * filled with the defaults.  MVG_OK or MVG_EINVAL. */
mvg_status mvg__lm_check_entry(const mvg_lm_problem *p, const mvg_lm_options **o,
                               mvg_lm_options *def, const mvg_real *x,
                               const mvg_arena *ws);
/* Part of every LM entry point's allocation plan: set c's dims and take the
 * whitening block (sqrt(w) or L) from ws (real or measuring).  MVG_OK or
 * MVG_ENOMEM. */
mvg_status mvg__lm_ctx_plan(mvg__lm_ctx *c, const mvg_lm_problem *p, mvg_arena *ws);
/* Fill c's whitening after mvg__lm_ctx_plan on a real arena.  MVG_ENOTPD
 * if a full weight matrix is not PD. */
mvg_status mvg__lm_ctx_init(mvg__lm_ctx *c);
/* f = f(x) (n), e = S (yhat - f) (n), *cost = e^T e.  MVG_ECALLBACK or
 * MVG_ENONFINITE (f or the cost not finite). */
mvg_status mvg__lm_resid(mvg__lm_ctx *c, const mvg_real *x, mvg_real *f,
                         mvg_real *e, mvg_real *cost);
/* A = S J at x (n x m, ld m), analytic or by differences (mvg/lm.h step 4)
 * around f = f(x).  Scratch: xt (m), fp (n), fm (n).  MVG_ECALLBACK,
 * MVG_ENONFINITE. */
mvg_status mvg__lm_jacobian(mvg__lm_ctx *c, const mvg_lm_options *o,
                            const mvg_real *x, const mvg_real *f, mvg_real *A,
                            mvg_real *xt, mvg_real *fp, mvg_real *fm);
/* The x/f/e/J/difference scratch (m + 4n + n m reals) every LM entry
 * point takes. */
typedef struct mvg__lm_scratch {
    mvg_real *xt, *f, *e, *A, *fp, *fm;
} mvg__lm_scratch;
/* Part of every LM entry point's allocation plan: take the scratch above
 * from ws (real or measuring).  MVG_OK or MVG_ENOMEM. */
mvg_status mvg__lm_scratch_plan(mvg__lm_scratch *s, int m, int n, mvg_arena *ws);
/* 1 if p's dims are ones an LM entry point accepts (p not NULL,
 * n_params >= 1, n_resid >= 0, n_params + n_resid <= INT32_MAX): the size
 * queries return 0 otherwise. */
int mvg__lm_dims_ok(const mvg_lm_problem *p);

#endif

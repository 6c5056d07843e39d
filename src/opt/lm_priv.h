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
/* Arena bytes mvg__lm_ctx_init takes. */
size_t mvg__lm_ctx_workspace(const mvg_lm_problem *p);
/* Set up c (takes mvg__lm_ctx_workspace bytes from ws, which the caller
 * has checked).  MVG_ENOTPD if a full weight matrix is not PD. */
mvg_status mvg__lm_ctx_init(mvg__lm_ctx *c, const mvg_lm_problem *p, mvg_arena *ws);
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
/* Arena bytes of the x/f/e/J/difference scratch (m + 4n + n m reals)
 * every LM entry point allocates with mvg__lm_scratch. */
size_t mvg__lm_scratch_workspace(int m, int n);

typedef struct mvg__lm_scratch {
    mvg_real *xt, *f, *e, *A, *fp, *fm;
} mvg__lm_scratch;
/* Allocate the scratch above (caller has checked the arena). */
void mvg__lm_scratch_alloc(mvg__lm_scratch *s, int m, int n, mvg_arena *ws);

#endif

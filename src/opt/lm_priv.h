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

/* ---- the stopping tests and damping rules of both dense LMs
 * (mvg_lm_solve, mvg/lm.h step 5; mvg_lm_small_solve), one definition
 * each, in src/opt/lm_rules.c. */

/* Gradient test: max_j |g_j| / sqrt(N_jj rr) over the columns with N_jj
 * > 0 and g_j != 0 (N n x n, rr = sum r^2): the largest cosine between
 * the residual and a column of J (MINPACK's gtol). */
mvg_real mvg__lm_grad_cos(int n, const mvg_real *N, const mvg_real *g, mvg_real rr);
/* Increment test per component: 1 if |delta_i| <= xtol (|x_i| + xtol) or
 * x_i + delta_i == x_i for every i. */
int mvg__lm_step_small(int n, const mvg_real *x, const mvg_real *delta, mvg_real xtol);
/* Increment test on the whole vector: 1 if |delta|_2 <= xtol (|x|_2 +
 * xtol). */
int mvg__lm_step_norm_small(int n, const mvg_real *x, const mvg_real *delta, mvg_real xtol);
/* Cost test: 1 if old - now <= ftol old (a step lowered the cost from
 * old to now). */
int mvg__lm_cost_small(mvg_real old, mvg_real now, mvg_real ftol);
/* Hartley §4.2: lambda after a rejected trial (times up; 0 goes to
 * MVG_EPS) and after an accepted one (divided by down, never below
 * MVG_EPS unless it already was). */
mvg_real mvg__lm_raise(mvg_real lambda, mvg_real up);
mvg_real mvg__lm_lower(mvg_real lambda, mvg_real down);
/* Nielsen's rule (Madsen, Nielsen & Tingleff 2004, eq. 3.16) for the gain
 * ratio rho of the last trial: taken (rho > min_gain) lambda *= max(1/3,
 * 1 - (2 rho - 1)^3) (never below MVG_EPS), *nu = 2; otherwise lambda *= *nu, *nu *= 2.  Returns
 * the new lambda. */
mvg_real mvg__lm_gain_update(mvg_real lambda, mvg_real rho, int taken, mvg_real *nu);

#endif

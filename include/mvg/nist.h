/* mvg/nist.h - reader and models of the NIST StRD nonlinear regression
 * suite (native only, in libmvgio: the reader allocates and uses stdio).
 *
 * The 27 problems of https://www.itl.nist.gov/div898/strd/nls/ as shipped
 * in their .dat files: data, the two starting points, certified parameters,
 * standard deviations and residual sum of squares.  Every model comes with
 * its analytic Jacobian, so a solver is judged by its own accuracy, not by
 * that of numerical differences.
 */
#ifndef MVG_NIST_H
#define MVG_NIST_H
#include "mvg/core.h"
#include "mvg/lm.h"
#ifdef __cplusplus
extern "C" {
#endif

#define MVG_NIST_COUNT 27
#define MVG_NIST_MAX_PARAMS 9

typedef struct mvg_nist_problem {
    char name[16];            /* "Misra1a", ...                               */
    char difficulty[8];       /* "Lower", "Average" or "Higher"               */
    int model;                /* index into the built-in model table          */
    int n_params, n_obs;
    int n_x;                  /* predictors per observation (2 for Nelson)    */
    mvg_real *y;              /* response (n_obs); log(y) for Nelson, whose
                                 model is written for log[y]                  */
    mvg_real *x;              /* predictors, n_obs x n_x, row-major           */
    double start[2][MVG_NIST_MAX_PARAMS];   /* Start 1 (far), Start 2 (near)  */
    double certified[MVG_NIST_MAX_PARAMS];
    double certified_sd[MVG_NIST_MAX_PARAMS];
    double certified_rss;     /* residual sum of squares                      */
    int dof;                  /* degrees of freedom, n_obs - n_params         */
} mvg_nist_problem;

/* Name of problem i (0 <= i < MVG_NIST_COUNT; NULL otherwise), in NIST's
 * order of difficulty: Misra1a, Chwirut2, ... Bennett5. */
const char *mvg_nist_name(int i);

/* Read <dir>/<name>.dat into *p (allocates p->y and p->x; release with
 * mvg_nist_free).  Statuses: MVG_OK; MVG_EINVAL (NULL, or a name not in
 * the suite); MVG_EIO (file missing/unreadable); MVG_EPARSE (header, counts
 * or numbers not as NIST writes them); MVG_ENOMEM (malloc failed).  On
 * failure *p holds no allocation. */
mvg_status mvg_nist_load(const char *dir, const char *name, mvg_nist_problem *p);
void mvg_nist_free(mvg_nist_problem *p);

/* Model values f[i] = model(x_i; b) (n_obs; may be NULL) and Jacobian
 * J[i * n_params + j] = d f_i / d b_j (may be NULL) at parameters b.
 * Returns 0. */
int mvg_nist_model(const mvg_nist_problem *p, const mvg_real *b, mvg_real *f,
                   mvg_real *J);

/* Fill *lp (all of it) so that mvg_lm_solve fits problem p: f = the model
 * with its analytic Jacobian (set lp->jac = NULL for differences), yhat =
 * p->y, no weights, user = p (p must outlive lp). */
void mvg_nist_lm_problem(const mvg_nist_problem *p, mvg_lm_problem *lp);

/* Digits matched: min over the parameters of mvg_nist_lre(b_j, certified_j). */
double mvg_nist_min_lre(const mvg_nist_problem *p, const mvg_real *b);

/* Log relative error -log10(|est - cert| / |cert|) (-log10 |est| when
 * cert == 0), clamped to [0, 11]: the certified values carry 11 digits.
 * A NaN estimate gives 0. */
double mvg_nist_lre(double est, double cert);

#ifdef __cplusplus
}
#endif
#endif

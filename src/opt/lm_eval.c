/* src/opt/lm_eval.c - residuals, whitening and Jacobians for the dense LM
 * (Hartley §4.3). */
#include <string.h>
#include "mvg/chol.h"
#include "lm_priv.h"

mvg_status mvg__lm_check_problem(const mvg_lm_problem *p)
{
    size_t n, i;
    if (!p || !p->func || p->n_params < 1 || p->n_resid < 0) return MVG_EINVAL;
    n = (size_t)p->n_resid;
    if (p->yhat && !mvg_all_finite(p->yhat, n)) return MVG_EINVAL;
    switch (p->weight) {
    case MVG_LM_WEIGHT_NONE:
        return MVG_OK;
    case MVG_LM_WEIGHT_DIAG:
        if (!mvg_all_finite(p->weights, n)) return MVG_EINVAL;
        for (i = 0; i < n; i++)
            if (p->weights[i] < 0) return MVG_EINVAL;
        return MVG_OK;
    case MVG_LM_WEIGHT_FULL:
        if (p->n_resid > 0 && p->ldw < p->n_resid) return MVG_EINVAL;
        return mvg_check_mat_finite(p->n_resid, p->n_resid, p->weights,
                                    p->n_resid > 0 ? p->ldw : 1);
    default:
        return MVG_EINVAL;
    }
}

mvg_status mvg__lm_check_entry(const mvg_lm_problem *p, const mvg_lm_options **o,
                               mvg_lm_options *def, const mvg_real *x,
                               const mvg_arena *ws)
{
    mvg_status st;
    if (!*o) {
        mvg_lm_options_default(def);
        *o = def;
    }
    st = mvg__lm_check_problem(p);
    if (st != MVG_OK) return st;
    if (!x || !ws || mvg_lm_options_check(*o) != MVG_OK ||
        !mvg_all_finite(x, (size_t)p->n_params))
        return MVG_EINVAL;
    return MVG_OK;
}

int mvg__lm_dims_ok(const mvg_lm_problem *p)
{
    return p && p->n_params >= 1 && p->n_resid >= 0 &&
           (size_t)p->n_resid + (size_t)p->n_params <= (size_t)INT32_MAX;
}

mvg_status mvg__lm_ctx_plan(mvg__lm_ctx *c, const mvg_lm_problem *p, mvg_arena *ws)
{
    size_t n = (size_t)p->n_resid;
    c->p = p;
    c->m = p->n_params;
    c->n = p->n_resid;
    c->sw = NULL;
    c->L = NULL;
    c->n_fev = 0;
    if (p->weight == MVG_LM_WEIGHT_DIAG) {
        if (!(c->sw = mvg_arena_reals(ws, n))) return MVG_ENOMEM;
    } else if (p->weight == MVG_LM_WEIGHT_FULL) {
        if (!(c->L = mvg_arena_reals(ws, mvg_size_mul(n, n)))) return MVG_ENOMEM;
    }
    return MVG_OK;
}

mvg_status mvg__lm_ctx_init(mvg__lm_ctx *c)
{
    const mvg_lm_problem *p = c->p;
    int i, j, n = c->n;
    if (c->sw) {
        for (i = 0; i < n; i++) c->sw[i] = MVG_M(sqrt)(p->weights[i]);
    } else if (c->L) {
        for (i = 0; i < n; i++)
            for (j = 0; j <= i; j++)
                c->L[(size_t)i * n + j] = p->weights[(size_t)i * p->ldw + j];
        if (n > 0 && mvg_chol_factor(n, c->L, n) != MVG_OK) return MVG_ENOTPD;
    }
    return MVG_OK;
}

/* v (n) = S v: sqrt(w) .* v, or L^T v in place (row i of L^T v needs
 * v_k for k >= i only, so a top-down sweep may overwrite v_i). */
static void lm_whiten_rows(const mvg__lm_ctx *c, mvg_real *v, int cols)
{
    int i, k, j, n = c->n;
    if (c->sw) {
        for (i = 0; i < n; i++)
            for (j = 0; j < cols; j++) v[(size_t)i * cols + j] *= c->sw[i];
    } else if (c->L) {
        for (i = 0; i < n; i++)
            for (j = 0; j < cols; j++) {
                mvg_real s = 0;
                for (k = i; k < n; k++)
                    s += c->L[(size_t)k * n + i] * v[(size_t)k * cols + j];
                v[(size_t)i * cols + j] = s;
            }
    }
}

mvg_status mvg__lm_resid(mvg__lm_ctx *c, const mvg_real *x, mvg_real *f,
                         mvg_real *e, mvg_real *cost)
{
    const mvg_lm_problem *p = c->p;
    int i, n = c->n;
    mvg_real s = 0;
    c->n_fev++;
    if (p->func(p->user, x, f) != 0) return MVG_ECALLBACK;
    if (!mvg_all_finite(f, (size_t)n)) return MVG_ENONFINITE;
    for (i = 0; i < n; i++) e[i] = (p->yhat ? p->yhat[i] : 0) - f[i];
    lm_whiten_rows(c, e, 1);
    for (i = 0; i < n; i++) s += e[i] * e[i];
    if (!isfinite(s)) return MVG_ENONFINITE;
    *cost = s;
    return MVG_OK;
}

mvg_status mvg__lm_jacobian(mvg__lm_ctx *c, const mvg_lm_options *o,
                            const mvg_real *x, const mvg_real *f, mvg_real *A,
                            mvg_real *xt, mvg_real *fp, mvg_real *fm)
{
    const mvg_lm_problem *p = c->p;
    int i, j, m = c->m, n = c->n;
    int central = o->diff == MVG_LM_DIFF_CENTRAL;
    if (p->jac) {
        if (p->jac(p->user, x, A) != 0) return MVG_ECALLBACK;
    } else {
        memcpy(xt, x, (size_t)m * sizeof *xt);
        for (j = 0; j < m; j++) {
            /* Hartley §4.3: delta = max(|1e-4 x_j|, 1e-6) */
            mvg_real h = MVG_M(fabs)(o->diff_rel * x[j]);
            if (h < o->diff_abs) h = o->diff_abs;
            xt[j] = x[j] + h;
            h = xt[j] - x[j];              /* the step actually taken */
            c->n_fev++;
            if (p->func(p->user, xt, fp) != 0) return MVG_ECALLBACK;
            if (central) {
                xt[j] = x[j] - h;
                c->n_fev++;
                if (p->func(p->user, xt, fm) != 0) return MVG_ECALLBACK;
                for (i = 0; i < n; i++)
                    A[(size_t)i * m + j] = (fp[i] - fm[i]) / (h + h);
            } else {
                for (i = 0; i < n; i++) A[(size_t)i * m + j] = (fp[i] - f[i]) / h;
            }
            xt[j] = x[j];
        }
    }
    if (!mvg_all_finite(A, (size_t)n * (size_t)m)) return MVG_ENONFINITE;
    lm_whiten_rows(c, A, m);
    return MVG_OK;
}

mvg_status mvg__lm_scratch_plan(mvg__lm_scratch *s, int m, int n, mvg_arena *ws)
{
    s->xt = mvg_arena_reals(ws, (size_t)m);
    s->f = mvg_arena_reals(ws, (size_t)n);
    s->e = mvg_arena_reals(ws, (size_t)n);
    s->fp = mvg_arena_reals(ws, (size_t)n);
    s->fm = mvg_arena_reals(ws, (size_t)n);
    s->A = mvg_arena_reals(ws, mvg_size_mul((size_t)n, (size_t)m));
    return s->xt && s->f && s->e && s->fp && s->fm && s->A ? MVG_OK : MVG_ENOMEM;
}

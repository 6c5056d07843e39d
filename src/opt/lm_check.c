/* src/opt/lm_check.c - compare a user Jacobian with central differences
 * (the role of MINPACK's chkder / levmar's dlevmar_chkjac). */
#include <string.h>
#include "lm_priv.h"

/* The allocation plan of mvg_lm_check_jacobian (and of its size query):
 * the shared scratch and a second n x m block Dj for the differenced
 * Jacobian. */
static mvg_status chk_plan(const mvg_lm_problem *p, mvg_arena *ws, mvg__lm_scratch *s,
                           mvg_real **Dj)
{
    if (mvg__lm_scratch_plan(s, p->n_params, p->n_resid, ws) != MVG_OK) return MVG_ENOMEM;
    *Dj = mvg_arena_reals(ws, mvg_size_mul((size_t)p->n_resid, (size_t)p->n_params));
    return *Dj ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_lm_check_jacobian_workspace(const mvg_lm_problem *p)
{
    mvg_arena a;
    mvg__lm_scratch s;
    mvg_real *Dj;
    if (!mvg__lm_dims_ok(p)) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, chk_plan(p, &a, &s, &Dj));
}

mvg_status mvg_lm_check_jacobian(const mvg_lm_problem *p, const mvg_real *x,
                                 mvg_real *max_err, int *row, int *col,
                                 mvg_arena *ws)
{
    mvg__lm_scratch s;
    mvg_real *Dj, worst = 0, fmax = 0, h0 = mvg_cbrt(MVG_EPS);
    size_t mark;
    int m, n, i, j, wi = 0, wj = 0;
    mvg_status st = MVG_OK;

    if (!p || !p->func || !p->jac || p->n_params < 1 || p->n_resid < 0 || !x ||
        !max_err || !ws || !mvg_all_finite(x, (size_t)p->n_params))
        return MVG_EINVAL;
    m = p->n_params;
    n = p->n_resid;
    if (!mvg__lm_dims_ok(p)) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (chk_plan(p, ws, &s, &Dj) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }

    if (p->func(p->user, x, s.f) != 0 || p->jac(p->user, x, s.A) != 0) {
        st = MVG_ECALLBACK;
        goto done;
    }
    if (!mvg_all_finite(s.f, (size_t)n) || !mvg_all_finite(s.A, (size_t)n * (size_t)m)) {
        st = MVG_ENONFINITE;
        goto done;
    }
    memcpy(s.xt, x, (size_t)m * sizeof *x);
    for (j = 0; j < m; j++) {
        mvg_real ax = MVG_M(fabs)(x[j]), h = h0 * (ax > 0 ? ax : 1);
        s.xt[j] = x[j] + h;
        h = s.xt[j] - x[j];
        if (p->func(p->user, s.xt, s.fp) != 0) { st = MVG_ECALLBACK; goto done; }
        s.xt[j] = x[j] - h;
        if (p->func(p->user, s.xt, s.fm) != 0) { st = MVG_ECALLBACK; goto done; }
        s.xt[j] = x[j];
        for (i = 0; i < n; i++) Dj[(size_t)i * m + j] = (s.fp[i] - s.fm[i]) / (h + h);
    }
    if (!mvg_all_finite(Dj, (size_t)n * (size_t)m)) {
        st = MVG_ENONFINITE;
        goto done;
    }
    /* error relative to the entry, floored by the derivative's natural
     * scale ||f||_inf / |x_j| (||f||_inf at x_j = 0), where the rounding
     * error of the difference is MVG_EPS^(2/3) */
    for (i = 0; i < n; i++)
        if (MVG_M(fabs)(s.f[i]) > fmax) fmax = MVG_M(fabs)(s.f[i]);
    for (i = 0; i < n; i++)
        for (j = 0; j < m; j++) {
            mvg_real a = s.A[(size_t)i * m + j], d = Dj[(size_t)i * m + j];
            mvg_real ax = MVG_M(fabs)(x[j]);
            mvg_real den = MVG_M(fabs)(a) + MVG_M(fabs)(d) +
                           fmax / (ax > 0 ? ax : 1) + MVG_REAL_MIN;
            mvg_real err = MVG_M(fabs)(a - d) / den;
            if (err > worst) {
                worst = err;
                wi = i;
                wj = j;
            }
        }
    *max_err = worst;
    if (row) *row = wi;
    if (col) *col = wj;
done:
    mvg_arena_reset(ws, mark);
    return st;
}

/* src/opt/lm_cov.c - covariance of the LM estimate, (J^T W J)^-1 scaled by
 * the residual variance (Hartley §4.3 weights; NIST's standard errors). */
#include <string.h>
#include "mvg/chol.h"
#include "mvg/qr.h"
#include "lm_priv.h"

/* The allocation plan of mvg_lm_covariance (and of its size query): the
 * whitening, the shared scratch, tau and cs (m each), Lt and B (m x m). */
static mvg_status cov_plan(const mvg_lm_problem *p, mvg_arena *ws, mvg__lm_ctx *ctx,
                           mvg__lm_scratch *s, mvg_real **tau, mvg_real **cs, mvg_real **Lt,
                           mvg_real **B)
{
    size_t m = (size_t)p->n_params, mm = mvg_size_mul(m, m);
    if (mvg__lm_ctx_plan(ctx, p, ws) != MVG_OK ||
        mvg__lm_scratch_plan(s, p->n_params, p->n_resid, ws) != MVG_OK)
        return MVG_ENOMEM;
    *tau = mvg_arena_reals(ws, m);
    *cs = mvg_arena_reals(ws, m);
    *Lt = mvg_arena_reals(ws, mm);
    *B = mvg_arena_reals(ws, mm);
    return *tau && *cs && *Lt && *B ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_lm_covariance_workspace(const mvg_lm_problem *p)
{
    mvg_arena a;
    mvg__lm_ctx ctx;
    mvg__lm_scratch s;
    mvg_real *tau, *cs, *Lt, *B;
    if (!mvg__lm_dims_ok(p)) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, cov_plan(p, &a, &ctx, &s, &tau, &cs, &Lt, &B));
}

mvg_status mvg_lm_covariance(const mvg_lm_problem *p, const mvg_lm_options *o,
                             const mvg_real *x, mvg_lm_cov_scale scale,
                             mvg_real *cov, int ldc, mvg_real *sigma2,
                             mvg_arena *ws)
{
    mvg_lm_options def;
    mvg__lm_ctx ctx;
    mvg__lm_scratch s;
    mvg_real *tau, *cs, *Lt, *B, cost, s2 = 1, rmax = 0;
    mvg_status st;
    size_t mark;
    int m, n, i, j;

    st = mvg__lm_check_entry(p, &o, &def, x, ws);
    if (st != MVG_OK) return st;
    m = p->n_params;
    n = p->n_resid;
    if (!cov || ldc < m || (scale != MVG_LM_COV_RESIDUAL && scale != MVG_LM_COV_UNSCALED))
        return MVG_EINVAL;
    if (scale == MVG_LM_COV_RESIDUAL && n <= m) return MVG_EINVAL;
    if (!mvg__lm_dims_ok(p)) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (cov_plan(p, ws, &ctx, &s, &tau, &cs, &Lt, &B) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    if (n < m) {
        mvg_arena_reset(ws, mark);
        return MVG_ESINGULAR;
    }
    st = mvg__lm_ctx_init(&ctx);
    if (st != MVG_OK) goto done;

    st = mvg__lm_resid(&ctx, x, s.f, s.e, &cost);
    if (st != MVG_OK) goto done;
    st = mvg__lm_jacobian(&ctx, o, x, s.f, s.A, s.xt, s.fp, s.fm);
    if (st != MVG_OK) goto done;
    /* equilibrate the columns of A = S J so the rank test is unit-free */
    for (j = 0; j < m; j++) {
        mvg_real nj = 0;
        for (i = 0; i < n; i++) nj += s.A[(size_t)i * m + j] * s.A[(size_t)i * m + j];
        nj = MVG_M(sqrt)(nj);
        if (!(nj > 0)) {
            st = MVG_ESINGULAR;
            goto done;
        }
        cs[j] = nj;
        for (i = 0; i < n; i++) s.A[(size_t)i * m + j] /= nj;
    }
    st = mvg_qr_factor(n, m, s.A, m, tau);
    if (st != MVG_OK) goto done;
    for (i = 0; i < m; i++) {
        mvg_real v = MVG_M(fabs)(s.A[(size_t)i * m + i]);
        if (v > rmax) rmax = v;
    }
    /* (A^T A)^-1 = (R^T R)^-1: solve with L = R^T as a Cholesky factor */
    for (i = 0; i < m; i++) {
        if (MVG_M(fabs)(s.A[(size_t)i * m + i]) <= (mvg_real)(n > m ? n : m) * MVG_EPS * rmax) {
            st = MVG_ESINGULAR;
            goto done;
        }
        for (j = 0; j < m; j++) {
            /* row j of R times sign(r_jj): a positive diagonal, same R^T R */
            mvg_real sg = s.A[(size_t)j * m + j] < 0 ? MVG_R(-1.0) : MVG_R(1.0);
            Lt[(size_t)i * m + j] = j <= i ? sg * s.A[(size_t)j * m + i] : 0;
            B[(size_t)i * m + j] = i == j ? MVG_R(1.0) : 0;
        }
    }
    st = mvg_chol_solve_factored(m, m, Lt, m, B, m);
    if (st != MVG_OK) goto done;
    if (scale == MVG_LM_COV_RESIDUAL) s2 = cost / (mvg_real)(n - m);
    for (i = 0; i < m * m; i++) B[i] *= s2 / (cs[i / m] * cs[i % m]);
    if (!mvg_all_finite(B, (size_t)m * (size_t)m)) {
        st = MVG_ESINGULAR;
        goto done;
    }
    for (i = 0; i < m; i++) memcpy(cov + (size_t)i * ldc, B + (size_t)i * m, (size_t)m * sizeof *B);
    if (sigma2) *sigma2 = n > m ? cost / (mvg_real)(n - m) : 0;
done:
    mvg_arena_reset(ws, mark);
    return st;
}

/* src/geom/refine.c - small dense Levenberg-Marquardt (Hartley §4.2) shared
 * by triangulation and resection refinement. */
#include "mvg/refine.h"
#include "mvg/chol.h"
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

int mvg__refine_options_ok(const mvg_refine_options *o)
{
    return o->max_iter >= 0 && o->ftol >= 0 && o->xtol >= 0 &&
           isfinite(o->ftol) && isfinite(o->xtol);
}

mvg_status mvg_refine_lm_small(int np, mvg_real *p, mvg_refine_lm_eval eval, void *ctx,
                               const mvg_refine_options *o, mvg_refine_report *rep,
                               mvg_real *scratch)
{
    mvg_real *JtJ, *A, *Jtr, *d, *q;
    mvg_real cost, cnew, mu, pn, dn;
    mvg_refine_report r;
    int i;
    if (np < 1 || !p || !eval || !o || !scratch || !mvg__refine_options_ok(o)) return MVG_EINVAL;
    JtJ = scratch;
    A = JtJ + np * np;
    Jtr = A + np * np;
    d = Jtr + np;
    q = d + np;
    memset(&r, 0, sizeof r);
    if (eval(ctx, p, &cost, JtJ, Jtr) != 0) return MVG_EDEGENERATE;
    r.initial_cost = r.final_cost = cost;
    r.termination = MVG_REFINE_MAX_ITER;
    mu = MVG_R(1e-3);    /* dimensionless: the damping is mu diag(J^T J) */
    if (cost == 0) r.termination = MVG_REFINE_ZERO_COST;
    while (cost > 0 && r.iterations < o->max_iter) {
        int ok;
        r.iterations++;
        /* (J^T J + mu diag(J^T J)) d = -J^T r   (Marquardt scaling), solved
         * as (C^-1 J^T J C^-1 + mu I) C d = -C^-1 J^T r with c_i^2 = (J^T J)_ii
         * (1 for a zero column) so that the factorization's singularity test
         * does not depend on the units of p (columns of J 1e8 apart in
         * mvg_recon_p2e) */
        for (i = 0; i < np; i++) {
            mvg_real di = JtJ[i * np + i];
            q[i] = MVG_M(sqrt)(di > 0 ? di : 1);
        }
        for (i = 0; i < np * np; i++) A[i] = JtJ[i] / (q[i / np] * q[i % np]);
        for (i = 0; i < np; i++) {
            A[i * np + i] += mu + MVG_REAL_MIN;
            d[i] = -Jtr[i] / q[i];
        }
        ok = mvg_chol_factor(np, A, np) == MVG_OK &&
             mvg_chol_solve_factored(np, 1, A, np, d, 1) == MVG_OK &&
             mvg_all_finite(d, (size_t)np);
        for (i = 0; i < np; i++) d[i] /= q[i];
        if (!ok) { mu *= 10; continue; }
        pn = 0; dn = 0;
        for (i = 0; i < np; i++) {
            q[i] = p[i] + d[i];
            pn += p[i] * p[i];
            dn += d[i] * d[i];
        }
        pn = MVG_M(sqrt)(pn); dn = MVG_M(sqrt)(dn);
        if (eval(ctx, q, &cnew, NULL, NULL) == 0 && cnew < cost) {
            mvg_real drop = cost - cnew;
            memcpy(p, q, (size_t)np * sizeof *p);
            if (eval(ctx, p, &cost, JtJ, Jtr) != 0) break;
            r.accepted++;
            mu = mu / 10 > MVG_EPS ? mu / 10 : MVG_EPS;      /* fmax, mu finite */
            r.final_cost = cost;
            if (o->progress && o->progress(o->user, r.iterations, cost)) {
                r.termination = MVG_REFINE_USER_STOP;
                if (rep) *rep = r;
                return MVG_ECALLBACK;
            }
            if (cost == 0) { r.termination = MVG_REFINE_ZERO_COST; break; }
            if (drop <= o->ftol * (cost + drop)) { r.termination = MVG_REFINE_FTOL; break; }
            if (dn <= o->xtol * (pn + o->xtol)) { r.termination = MVG_REFINE_XTOL; break; }
        } else {
            if (dn <= o->xtol * (pn + o->xtol)) { r.termination = MVG_REFINE_XTOL; break; }
            mu *= 10;
            if (mu > MVG_R(1e12)) {
                r.termination = MVG_REFINE_NO_DESCENT;
                break;
            }
        }
    }
    r.final_cost = cost;
    if (rep) *rep = r;
    return MVG_OK;
}

/* src/opt/lm.c - dense Levenberg-Marquardt, Hartley §4.2-4.3 (conventions
 * in include/mvg/lm.h). */
#include <string.h>
#include "mvg/blas.h"
#include "mvg/chol.h"
#include "mvg/qr.h"
#include "lm_priv.h"

void mvg_lm_options_default(mvg_lm_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->max_iter = 100;
    o->lambda0 = MVG_R(1e-3);               /* Hartley §4.2 */
    o->lambda_up = MVG_R(10.0);
    o->lambda_down = MVG_R(10.0);
    o->lambda_max = MVG_R(1e16);
    o->xtol = MVG_R(1e-2) * MVG_M(sqrt)(MVG_EPS);
    o->ftol = MVG_R(100.0) * MVG_EPS;
    o->gtol = MVG_EPS;
    o->ctol = MVG_EPS * MVG_EPS;
    o->damping = MVG_LM_MARQUARDT;
    o->diff = MVG_LM_DIFF_FORWARD;
    o->diff_rel = MVG_R(1e-4);              /* Hartley §4.3 */
    o->diff_abs = MVG_R(1e-6);
    o->nonfinite_retry = 0;
    o->accel = 0;
    o->accel_alpha = MVG_R(0.75);           /* Transtrum & Sethna (2012) */
    o->accel_h = MVG_R(0.1);
    o->restart = 0;
    o->progress = NULL;
    o->progress_user = NULL;
}

static int lm_nonneg(mvg_real v) { return isfinite(v) && v >= 0; }

mvg_status mvg_lm_options_check(const mvg_lm_options *o)
{
    if (!o || o->max_iter < 1) return MVG_EINVAL;
    if (!lm_nonneg(o->lambda0) || !lm_nonneg(o->xtol) || !lm_nonneg(o->ftol) ||
        !lm_nonneg(o->gtol) || !lm_nonneg(o->ctol) || !lm_nonneg(o->diff_rel) || !lm_nonneg(o->diff_abs))
        return MVG_EINVAL;
    if (!(o->lambda_up > 1) || !isfinite(o->lambda_up) || !(o->lambda_down > 1) ||
        !isfinite(o->lambda_down) || !isfinite(o->lambda_max) ||
        !(o->lambda_max > o->lambda0))
        return MVG_EINVAL;
    if (o->diff_rel == 0 && o->diff_abs == 0) return MVG_EINVAL;
    if (o->damping != MVG_LM_MARQUARDT && o->damping != MVG_LM_LEVENBERG &&
        o->damping != MVG_LM_MARQUARDT_MAX)
        return MVG_EINVAL;
    if (o->diff != MVG_LM_DIFF_FORWARD && o->diff != MVG_LM_DIFF_CENTRAL) return MVG_EINVAL;
    if (o->nonfinite_retry != 0 && o->nonfinite_retry != 1) return MVG_EINVAL;
    if (o->accel != 0 && o->accel != 1) return MVG_EINVAL;
    if (o->restart != 0 && o->restart != 1) return MVG_EINVAL;
    if (o->accel && (!(o->accel_alpha > 0) || !isfinite(o->accel_alpha) ||
                     !(o->accel_h > 0) || !isfinite(o->accel_h)))
        return MVG_EINVAL;
    return MVG_OK;
}

const char *mvg_lm_termination_name(mvg_lm_termination t)
{
    switch (t) {
    case MVG_LM_NOT_RUN: return "not run";
    case MVG_LM_CONV_GRAD: return "converged: gradient";
    case MVG_LM_CONV_STEP: return "converged: increment";
    case MVG_LM_CONV_COST: return "converged: cost reduction";
    case MVG_LM_CONV_SMALL_COST: return "converged: cost at rounding level";
    case MVG_LM_NO_REDUCTION: return "no further reduction (lambda_max)";
    case MVG_LM_MAX_ITER: return "iteration limit";
    case MVG_LM_USER_STOP: return "stopped by a callback";
    case MVG_LM_NONFINITE: return "non-finite function value or Jacobian";
    }
    return "unknown termination";
}

/* The blocks of mvg_lm_solve. */
typedef struct lm_work {
    mvg__lm_ctx ctx;
    mvg__lm_scratch s;
    mvg_real *x0, *g, *D, *c, *delta, *xs, *dhist, *xbest; /* m each  */
    mvg_real *ft, *et, *kv;                          /* n each        */
    mvg_real *ga, *av;                               /* m each: geodesic
                                                        acceleration's
                                                        A^T k and a      */
    mvg_real *N, *Nf;                                /* m x m each    */
    mvg_real *Aq, *bq;                               /* (n + m) x m, n + m */
} lm_work;

/* The allocation plan of mvg_lm_solve (and of mvg_lm_workspace): the
 * whitening, the shared scratch, the blocks above, then room for the QR
 * least-squares fallback of the damped solve. */
static mvg_status lm_plan(const mvg_lm_problem *p, mvg_arena *ws, lm_work *w)
{
    mvg_real **mv[8];
    size_t m = (size_t)p->n_params, n = (size_t)p->n_resid, mm = mvg_size_mul(m, m);
    size_t nm = n + m;
    int k, ok;
    if (mvg__lm_ctx_plan(&w->ctx, p, ws) != MVG_OK ||
        mvg__lm_scratch_plan(&w->s, p->n_params, p->n_resid, ws) != MVG_OK)
        return MVG_ENOMEM;
    mv[0] = &w->x0; mv[1] = &w->g; mv[2] = &w->D; mv[3] = &w->c;
    mv[4] = &w->delta; mv[5] = &w->xs; mv[6] = &w->dhist; mv[7] = &w->xbest;
    for (ok = 1, k = 0; k < 8; k++) ok = (*mv[k] = mvg_arena_reals(ws, m)) != NULL && ok;
    w->ft = mvg_arena_reals(ws, n);
    w->et = mvg_arena_reals(ws, n);
    w->kv = mvg_arena_reals(ws, n);
    w->ga = mvg_arena_reals(ws, m);
    w->av = mvg_arena_reals(ws, m);
    w->N = mvg_arena_reals(ws, mm);
    w->Nf = mvg_arena_reals(ws, mm);
    w->Aq = mvg_arena_reals(ws, mvg_size_mul(nm, m));
    w->bq = mvg_arena_reals(ws, nm);
    if (!ok || !w->ft || !w->et || !w->kv || !w->ga || !w->av || !w->N || !w->Nf || !w->Aq || !w->bq) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_qr_lstsq_workspace((int)nm, p->n_params, 1));
}

size_t mvg_lm_workspace(const mvg_lm_problem *p)
{
    mvg_arena a;
    lm_work w;
    if (!mvg__lm_dims_ok(p)) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, lm_plan(p, &a, &w));
}

/* Damped solve (mvg/lm.h steps 2-3) in the variables y = diag(c) delta,
 * c_i = sqrt(D^M_ii) (Marquardt's D), so that the positive-definiteness and rank
 * tests do not depend on the units of x:
 *   (C^-1 N C^-1 + lambda C^-1 D C^-1) y = C^-1 g.
 * Returns 0 (delta set), 1 (solved by QR), -1 (singular). */
static int lm_solve_damped(int m, int n, const mvg_real *N, const mvg_real *A,
                           const mvg_real *e, const mvg_real *g, const mvg_real *D,
                           const mvg_real *c, mvg_real lambda, mvg_real *Nf,
                           mvg_real *Aq, mvg_real *bq, mvg_real *delta, mvg_arena *ws)
{
    int i, j, nq = n + m;
    for (i = 0; i < m; i++) {
        for (j = 0; j < m; j++)
            Nf[(size_t)i * m + j] = N[(size_t)i * m + j] / (c[i] * c[j]);
        Nf[(size_t)i * m + i] += lambda * D[i] / (c[i] * c[i]);
        delta[i] = g[i] / c[i];
    }
    if (mvg_chol_factor(m, Nf, m) == MVG_OK &&
        mvg_chol_solve_factored(m, 1, Nf, m, delta, 1) == MVG_OK &&
        mvg_all_finite(delta, (size_t)m)) {
        for (i = 0; i < m; i++) delta[i] /= c[i];
        return 0;
    }
    /* QR fallback: [A C^-1; sqrt(lambda D) C^-1] y ~ [e; 0] */
    for (i = 0; i < n; i++)
        for (j = 0; j < m; j++) Aq[(size_t)i * m + j] = A[(size_t)i * m + j] / c[j];
    memset(Aq + (size_t)n * m, 0, (size_t)m * (size_t)m * sizeof *Aq);
    for (i = 0; i < m; i++) Aq[(size_t)(n + i) * m + i] = MVG_M(sqrt)(lambda * D[i]) / c[i];
    memcpy(bq, e, (size_t)n * sizeof *bq);
    memset(bq + n, 0, (size_t)m * sizeof *bq);
    if (mvg_qr_lstsq(nq, m, 1, Aq, m, bq, 1, delta, 1, NULL, ws) != MVG_OK ||
        !mvg_all_finite(delta, (size_t)m))
        return -1;
    for (i = 0; i < m; i++) delta[i] /= c[i];
    return 1;
}

static mvg_lm_termination lm_term_of(mvg_status st)
{
    return st == MVG_ECALLBACK ? MVG_LM_USER_STOP : MVG_LM_NONFINITE;
}

/* Geodesic acceleration (mvg/lm.h step 7) of the damped step v (delta)
 * at x0 (residuals e, whitened Jacobian A): a from N' a = A^T k with
 * k = (2/h) ((e(x0 + h v) - e) / h + A v), which is -S r_vv in the
 * whitened residual e = S (yhat - f).  Replaces delta by v + a/2 and
 * returns 0; 1 when 2 |a| / |v| > alpha in the scaled unknowns (reject
 * the trial); 2 when f is not finite at x0 + h v, the solve fails, or
 * |e(x0 + h v) - e + h A v| is within 1000 MVG_EPS of the norms of e and
 * f at both points (rounding: the residual is linear along v to working
 * precision) - delta kept, no acceleration; or the callback status as a negative
 * value -1 (MVG_ECALLBACK). */
static int lm_accel(mvg__lm_ctx *ctx, const mvg_lm_options *o, int m, int n,
                    const mvg_real *x0, const mvg_real *f, const mvg_real *e, const mvg_real *A,
                    const mvg_real *N, const mvg_real *D, const mvg_real *c,
                    mvg_real lambda, mvg_real *delta, mvg_real *xt, mvg_real *ft,
                    mvg_real *et, mvg_real *k, mvg_real *ga, mvg_real *av,
                    mvg_real *Nf, mvg_real *Aq, mvg_real *bq, mvg_arena *ws)
{
    mvg_real h = o->accel_h, cost_h, na = 0, nv = 0;
    mvg_status st;
    int i, j;
    for (i = 0; i < m; i++) xt[i] = x0[i] + h * delta[i];
    st = mvg__lm_resid(ctx, xt, ft, et, &cost_h);
    if (st == MVG_ECALLBACK) return -1;
    if (st != MVG_OK) return 2;
    for (i = 0; i < n; i++) {
        mvg_real av_i = 0;                            /* (A v)_i */
        for (j = 0; j < m; j++) av_i += A[(size_t)i * m + j] * delta[j];
        k[i] = (et[i] - e[i]) + h * av_i;             /* h^2 / 2 times k, below */
    }
    /* below the rounding of e and f the difference is noise, not
     * curvature: the residual is linear along v to working precision and
     * the step stays v (without this, the noise's a would stall the
     * solve near the minimum, where v is small) */
    if (mvg_vec_norm2(n, k) <= MVG_R(1e3) * MVG_EPS *
                                  (mvg_vec_norm2(n, et) + mvg_vec_norm2(n, e) +
                                   mvg_vec_norm2(n, ft) + mvg_vec_norm2(n, f)))
        return 2;
    for (i = 0; i < n; i++) k[i] *= 2 / (h * h);
    mvg_mat_tvec(n, m, A, m, k, ga);
    if (lm_solve_damped(m, n, N, A, k, ga, D, c, lambda, Nf, Aq, bq, av, ws) < 0) return 2;
    for (i = 0; i < m; i++) {
        na += (c[i] * av[i]) * (c[i] * av[i]);
        nv += (c[i] * delta[i]) * (c[i] * delta[i]);
    }
    if (!(4 * na <= o->accel_alpha * o->accel_alpha * nv)) return 1;
    for (i = 0; i < m; i++) delta[i] += av[i] / 2;
    return 0;
}

/* The damping diagonal of mvg/lm.h step 2 from N (m x m): D_i = N_ii
 * (Moré's running max dhist_i of it for MVG_LM_MARQUARDT_MAX; 1 for
 * Levenberg), max_j N_jj for a vanishing column (g_i = 0 there), and the
 * scaling c_i = sqrt of it.  Returns 1 if a column vanished (N_ii == 0,
 * the restart rule of step 8). */
static int lm_scaling(int m, const mvg_real *N, mvg_lm_damping damping, mvg_real *dhist,
                      mvg_real *c, mvg_real *D)
{
    mvg_real maxd = 0;
    int i, vanished = 0;
    for (i = 0; i < m; i++)
        if (N[(size_t)i * m + i] > maxd) maxd = N[(size_t)i * m + i];
    for (i = 0; i < m; i++)
        if (N[(size_t)i * m + i] == 0) vanished = 1;
    for (i = 0; i < m; i++) {
        mvg_real d = N[(size_t)i * m + i];
        if (damping == MVG_LM_MARQUARDT_MAX) {   /* Moré's running max */
            if (d > dhist[i]) dhist[i] = d;
            d = dhist[i];
        }
        c[i] = MVG_M(sqrt)(d > 0 ? d : maxd);
        D[i] = damping == MVG_LM_LEVENBERG ? MVG_R(1.0) : c[i] * c[i];
    }
    return vanished;
}

/* After an accepted step (x0, f, e in s, cost *cost): the after_step
 * callback of step 6 (which may rewrite x0: f is evaluated again there;
 * xs, ft, et keep the accepted point to fall back on) and the progress
 * callback.  MVG_OK to go on; otherwise r->termination is set and the
 * status ends the run (x0 the last good point). */
static mvg_status lm_hooks(const mvg_lm_problem *p, const mvg_lm_options *o, mvg__lm_ctx *ctx,
                           mvg_real *x0, mvg_real *xs, const mvg__lm_scratch *s,
                           const mvg_real *ft, const mvg_real *et, mvg_real *cost,
                           mvg_lm_report *r, mvg_real dn, mvg_real lambda)
{
    int m = p->n_params, n = p->n_resid;
    mvg_status st;
    mvg_real cost_t;
    if (p->after_step) {
        /* Hartley §5: the callback may rewrite x (fold rotations) */
        memcpy(xs, x0, (size_t)m * sizeof *xs);
        if (p->after_step(p->user, x0) != 0) {
            memcpy(x0, xs, (size_t)m * sizeof *xs);
            r->termination = MVG_LM_USER_STOP;
            return MVG_ECALLBACK;
        }
        if (memcmp(xs, x0, (size_t)m * sizeof *xs) != 0) {
            st = mvg__lm_resid(ctx, x0, s->f, s->e, &cost_t);
            if (st != MVG_OK) {      /* keep the last good point */
                memcpy(x0, xs, (size_t)m * sizeof *xs);
                memcpy(s->f, ft, (size_t)n * sizeof *ft);
                memcpy(s->e, et, (size_t)n * sizeof *et);
                r->termination = lm_term_of(st);
                return st;
            }
            *cost = cost_t;
        }
    }
    if (o->progress) {
        mvg_lm_iter it;
        it.iteration = r->iterations;
        it.cost = *cost;
        it.lambda = lambda;
        it.step_norm = dn;
        it.grad_cos = r->grad_cos;
        it.n_fev = ctx->n_fev;
        it.x = x0;
        if (o->progress(o->progress_user, &it) != 0) {
            r->termination = MVG_LM_USER_STOP;
            return MVG_ECALLBACK;
        }
    }
    return MVG_OK;
}

/* One run of the LM loop (mvg/lm.h steps 2-6) from xstart on the planned
 * work w: the result in w->x0 and *rep (final_cost -1 when f failed at
 * xstart), *pctx's counters carried on.  *vanished: 1 if the last Jacobian
 * evaluated had a zero column (N_jj == 0: a parameter the model no longer
 * depends on, the restart rule of step 8). */
static mvg_status lm_run(const mvg_lm_problem *p, const mvg_lm_options *o, lm_work *w,
                         mvg__lm_ctx *pctx, const mvg_real *xstart, mvg_lm_report *rep,
                         int *vanished, mvg_arena *ws)
{
    mvg_lm_report r;
    mvg__lm_ctx ctx = *pctx;
    mvg__lm_scratch s = w->s;
    mvg_real *x0 = w->x0, *g = w->g, *D = w->D, *c = w->c, *delta = w->delta, *xs = w->xs;
    mvg_real *dhist = w->dhist, *ft = w->ft, *et = w->et, *N = w->N, *Nf = w->Nf;
    mvg_real *Aq = w->Aq, *bq = w->bq;
    mvg_real cost = 0, cost_t = 0, lambda;
    mvg_status st;
    int m = p->n_params, n = p->n_resid, i, kind;
    *vanished = 0;

    memset(&r, 0, sizeof r);
    r.termination = MVG_LM_NOT_RUN;
    memcpy(x0, xstart, (size_t)m * sizeof *x0);
    memset(dhist, 0, (size_t)m * sizeof *dhist);
    lambda = o->lambda0;
    r.initial_cost = r.final_cost = -1;

    st = mvg__lm_resid(&ctx, x0, s.f, s.e, &cost);
    if (st != MVG_OK) {
        r.termination = lm_term_of(st);
        goto done;
    }
    r.initial_cost = r.final_cost = cost;

    for (;;) {
        int accepted = 0, small = 0;
        mvg_real dn = 0, old = cost;
        if (r.iterations >= o->max_iter) {
            r.termination = MVG_LM_MAX_ITER;
            st = MVG_ENOCONV;
            break;
        }
        r.iterations++;
        r.n_jev++;
        st = mvg__lm_jacobian(&ctx, o, x0, s.f, s.A, s.xt, s.fp, s.fm);
        if (st != MVG_OK) {
            r.termination = lm_term_of(st);
            break;
        }
        /* N = A^T A = J^T W J, g = A^T e = J^T W eps (Hartley §4.3) */
        mvg_mat_ata(n, m, s.A, m, N, m);
        mvg_mat_tvec(n, m, s.A, m, s.e, g);
        r.grad_cos = mvg__lm_grad_cos(m, N, g, cost);
        if (r.grad_cos <= o->gtol) {
            r.termination = MVG_LM_CONV_GRAD;
            break;
        }
        *vanished = lm_scaling(m, N, o->damping, dhist, c, D);
        /* one LM iteration: raise lambda until a step lowers C (§4.2) */
        while (!accepted) {
            r.n_solves++;
            kind = lm_solve_damped(m, n, N, s.A, s.e, g, D, c, lambda, Nf, Aq, bq,
                                   delta, ws);
            if (kind == 1) r.n_qr++;
            small = 0;
            if (kind >= 0 && o->accel) {
                int ac = lm_accel(&ctx, o, m, n, x0, s.f, s.e, s.A, N, D, c, lambda, delta, s.xt,
                                  ft, et, w->kv, w->ga, w->av, Nf, Aq, bq, ws);
                if (ac < 0) {
                    r.termination = MVG_LM_USER_STOP;
                    st = MVG_ECALLBACK;
                    goto done;
                }
                if (ac == 1) kind = -1;               /* rejected: raise lambda */
            }
            if (kind >= 0) {
                dn = mvg_vec_norm2(m, delta);
                small = mvg__lm_step_small(m, x0, delta, o->xtol);
                for (i = 0; i < m; i++) s.xt[i] = x0[i] + delta[i];
                st = mvg__lm_resid(&ctx, s.xt, ft, et, &cost_t);
                if (st == MVG_ECALLBACK || (st == MVG_ENONFINITE && !o->nonfinite_retry)) {
                    r.termination = lm_term_of(st);
                    goto done;
                }
                accepted = st == MVG_OK && cost_t < cost;
            }
            if (accepted) break;
            r.n_rejected++;
            if (small) {
                r.termination = MVG_LM_CONV_STEP;
                st = MVG_OK;
                goto done;
            }
            lambda = mvg__lm_raise(lambda, o->lambda_up);
            if (lambda > o->lambda_max) {
                r.termination = MVG_LM_NO_REDUCTION;
                st = MVG_OK;
                goto done;
            }
        }
        /* accepted step: x <- x + delta, lambda /= 10 (§4.2) */
        memcpy(x0, s.xt, (size_t)m * sizeof *x0);
        memcpy(s.f, ft, (size_t)n * sizeof *ft);
        memcpy(s.e, et, (size_t)n * sizeof *et);
        cost = cost_t;
        lambda = mvg__lm_lower(lambda, o->lambda_down);
        r.step_norm = dn;
        st = lm_hooks(p, o, &ctx, x0, xs, &s, ft, et, &cost, &r, dn, lambda);
        if (st != MVG_OK) goto done;
        if (small) {
            r.termination = MVG_LM_CONV_STEP;
            break;
        }
        if (cost <= o->ctol * r.initial_cost) {
            r.termination = MVG_LM_CONV_SMALL_COST;
            break;
        }
        if (mvg__lm_cost_small(old, cost, o->ftol)) {
            r.termination = MVG_LM_CONV_COST;
            break;
        }
    }
done:
    r.final_cost = cost;
    if (r.termination == MVG_LM_NOT_RUN || r.initial_cost < 0) r.final_cost = -1;
    r.lambda = lambda;
    r.n_fev = ctx.n_fev;
    *rep = r;
    *pctx = ctx;
    return st;
}

mvg_status mvg_lm_solve(const mvg_lm_problem *p, const mvg_lm_options *o,
                        mvg_real *x, mvg_lm_report *report, mvg_arena *ws)
{
    mvg_lm_options def;
    mvg_lm_report r;
    lm_work w;
    mvg_status st;
    size_t mark;
    int m, vanished;

    st = mvg__lm_check_entry(p, &o, &def, x, ws);
    if (st != MVG_OK) return st;
    m = p->n_params;
    if (!mvg__lm_dims_ok(p)) return MVG_EINVAL;

    mark = mvg_arena_mark(ws);
    if (lm_plan(p, ws, &w) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    st = mvg__lm_ctx_init(&w.ctx);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    st = lm_run(p, o, &w, &w.ctx, x, &r, &vanished, ws);
    if (o->restart && vanished && r.initial_cost >= 0 && (st == MVG_OK || st == MVG_ENOCONV)) {
        /* step 8: again from x0 with Moré's running-max diagonal; the
         * lower final cost wins, the counters add up */
        mvg_lm_options o2 = *o;
        mvg_lm_report r2;
        mvg_status st2;
        int v2;
        o2.damping = MVG_LM_MARQUARDT_MAX;
        memcpy(w.xbest, w.x0, (size_t)m * sizeof *x);
        st2 = lm_run(p, &o2, &w, &w.ctx, x, &r2, &v2, ws);
        r2.iterations += r.iterations;
        r2.n_jev += r.n_jev;
        r2.n_solves += r.n_solves;
        r2.n_qr += r.n_qr;
        r2.n_rejected += r.n_rejected;
        if (st2 == MVG_ECALLBACK) {            /* a callback stopped the rerun */
            memcpy(w.x0, w.xbest, (size_t)m * sizeof *x);
            st = st2;
            r2.final_cost = r.final_cost;
            r2.initial_cost = r.initial_cost;
            r = r2;
        } else if ((st2 == MVG_OK || st2 == MVG_ENOCONV) && r2.final_cost >= 0 &&
            r2.final_cost < r.final_cost) {
            st = st2;
            r = r2;
        } else {
            memcpy(w.x0, w.xbest, (size_t)m * sizeof *x);
            r2.termination = r.termination;
            r2.final_cost = r.final_cost;
            r2.lambda = r.lambda;
            r2.grad_cos = r.grad_cos;
            r2.step_norm = r.step_norm;
            r2.initial_cost = r.initial_cost;
            r = r2;
        }
    }
    if (r.initial_cost >= 0) memcpy(x, w.x0, (size_t)m * sizeof *x);
    if (report) *report = r;
    mvg_arena_reset(ws, mark);
    return st;
}

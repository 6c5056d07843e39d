/* src/opt/ba.c - block-sparse Levenberg-Marquardt bundle adjustment, the
 * driver: options, validation, the allocation plan (one for the solve and
 * its size query), the LM loop (Hartley §4.2 and Nielsen's gain-ratio
 * damping; stopping tests; report) and the shared block's covariance.  The
 * per-point passes (Jacobians, Schur complement, back-substitution,
 * Hartley §4.4) are in ba_points.c, the reduced system's back ends in
 * ba_reduced.c; ba_internal.h is the interface between them. */
#include <string.h>
#include "mvg/ba.h"
#include "mvg/chol.h"
#include "ba_internal.h"

/* ------------------------------------------------------------ options */

void mvg_ba_options_default(mvg_ba_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->max_iter = 100;
    o->ftol = MVG_R(1e-6);
    o->xtol = MVG_R(1e-8);
    o->gtol = MVG_R(1e-10);
    o->lambda0 = MVG_R(1e-3);          /* Hartley §4.2 */
    o->lambda_up = MVG_R(10.0);        /* Hartley §4.2 */
    o->lambda_down = MVG_R(10.0);
    o->lambda_max = MVG_R(1e16);
    o->min_diag = MVG_R(1e-6);
    o->loss = MVG_BA_LOSS_NONE;
    o->loss_scale = MVG_R(1.0);
    o->solver = MVG_BA_DENSE;
    o->cg_max_iter = 0;
    o->cg_tol = MVG_M(sqrt)(MVG_EPS) / 10;
    o->cg_store_jacobian = 0;
    o->damping = MVG_BA_DAMP_HARTLEY;
    o->min_gain = MVG_R(1e-3);
    o->gn_ftol = 0;
    o->gn_lambda = 0;
    o->gn_xtol = 0;
    o->gn_check = 0;
    o->gn_peek = 0;
    o->trial_jacobian = 0;
}

const char *mvg_ba_termination_name(mvg_ba_termination t)
{
    switch (t) {
    case MVG_BA_NOT_RUN: return "not run";
    case MVG_BA_CONV_GRAD: return "converged: gradient";
    case MVG_BA_CONV_COST: return "converged: cost";
    case MVG_BA_CONV_STEP: return "converged: step";
    case MVG_BA_NO_REDUCTION: return "no reduction (lambda > lambda_max)";
    case MVG_BA_MAX_ITER: return "iteration limit";
    case MVG_BA_USER_STOP: return "stopped by progress callback";
    case MVG_BA_CALLBACK_FAILED: return "project/plus callback failed";
    case MVG_BA_NONFINITE: return "NaN/Inf at the start";
    }
    return "unknown termination";
}

static int ba_options_ok(const mvg_ba_options *o)
{
    /* each v[i] finite and >= lo[i] (i < 5) or > lo[i] */
    const mvg_real v[10] = {o->ftol, o->xtol, o->gtol, o->cg_tol, o->lambda_max,
                            o->lambda0, o->min_diag, o->lambda_up, o->lambda_down,
                            o->loss != MVG_BA_LOSS_NONE ? o->loss_scale : 1};
    const mvg_real lo[10] = {0, 0, 0, 0, o->lambda0, 0, 0, 1, 1, 0};
    int i;
    for (i = 0; i < 10; i++)
        if (!mvg__ba_finite(v[i]) || !(i < 5 ? v[i] >= lo[i] : v[i] > lo[i])) return 0;
    if (!mvg__ba_finite(o->min_gain) || !(o->min_gain >= 0) || !(o->min_gain < 1)) return 0;
    if (!mvg__ba_finite(o->gn_ftol) || !(o->gn_ftol >= 0) || !mvg__ba_finite(o->gn_lambda) ||
        !(o->gn_lambda >= 0) || !mvg__ba_finite(o->gn_xtol) || !(o->gn_xtol >= 0) ||
        !mvg__ba_finite(o->gn_peek) || !(o->gn_peek >= 0))
        return 0;
    return o->max_iter >= 0 && o->cg_max_iter >= 0 &&
           (unsigned)o->damping <= (unsigned)MVG_BA_DAMP_GAIN_RATIO &&
           (unsigned)o->loss <= (unsigned)MVG_BA_LOSS_CAUCHY &&
           (unsigned)o->solver <= (unsigned)MVG_BA_AUTO &&
           (o->cg_store_jacobian == 0 || o->cg_store_jacobian == 1) &&
           (o->gn_check == 0 || o->gn_check == 1) &&
           (o->trial_jacobian == 0 || o->trial_jacobian == 1);
}

mvg_status mvg_ba_options_check(const mvg_ba_options *o)
{
    return o && ba_options_ok(o) ? MVG_OK : MVG_EINVAL;
}

/* ------------------------------------------------------------ validation */

/* Sizes only (no data scan).  0 on impossible sizes. */
static int ba_dims(const mvg_ba_problem *pb, mvg__ba_dims *d)
{
    size_t nx, nt, nr;
    if (!pb) return 0;
    if (pb->n_cams < 0 || pb->n_points < 0 || pb->n_obs < 0) return 0;
    if (pb->shared_dim < 0 || pb->cam_dim < 1 || pb->point_dim < 1) return 0;
    if (pb->shared_tan < 0 || pb->cam_tan < 0 || pb->point_tan < 0) return 0;
    d->C = pb->n_cams;
    d->P = pb->n_points;
    d->N = pb->n_obs;
    d->sa = pb->shared_dim;
    d->ca = pb->cam_dim;
    d->pa = pb->point_dim;
    d->st = pb->shared_tan ? pb->shared_tan : pb->shared_dim;
    d->ct = pb->cam_tan ? pb->cam_tan : pb->cam_dim;
    d->pt = pb->point_tan ? pb->point_tan : pb->point_dim;
    if (d->sa == 0 && d->st != 0) return 0;
    if (d->pt > MVG_BA_MAX_POINT_TAN) return 0;
    if (!pb->plus && (d->st != d->sa || d->ct != d->ca || d->pt != d->pa)) return 0;
    d->kr = pb->cam_held != NULL;          /* the linear camera's chart (ba.h) */
    if (d->kr && (d->ca != 12 || d->ct != 11 || d->pa != 4 || d->sa != 0)) return 0;
    d->hs = d->st > 0;
    nx = mvg_size_add(mvg_size_add((size_t)d->sa, mvg_size_mul((size_t)d->C, (size_t)d->ca)),
                      mvg_size_mul((size_t)d->P, (size_t)d->pa));
    nr = mvg_size_add((size_t)d->st, mvg_size_mul((size_t)d->C, (size_t)d->ct));
    nt = mvg_size_add(nr, mvg_size_mul((size_t)d->P, (size_t)d->pt));
    if (nx == SIZE_MAX || nt == SIZE_MAX || nr > (size_t)INT32_MAX) return 0;
    if ((size_t)d->C + (size_t)d->hs > (size_t)INT32_MAX) return 0;
    d->nb = d->hs + d->C;
    d->nr = (int)nr;
    d->hg = pb->point_ptr != NULL || pb->point_obs != NULL;
    d->bc = d->N < d->C ? d->N : d->C;
    if (d->bc < 1) d->bc = 1;
    d->nx = nx;
    d->nt = nt;
    return 1;
}

size_t mvg_ba_n_params(const mvg_ba_problem *pb)
{
    mvg__ba_dims d;
    return ba_dims(pb, &d) ? d.nx : 0;
}

size_t mvg_ba_n_tangent(const mvg_ba_problem *pb)
{
    mvg__ba_dims d;
    return ba_dims(pb, &d) ? d.nt : 0;
}

/* Validation of problem and options; with scan also of the observations
 * and the grouping (else only the sizes: a workspace bound). */
static mvg_status ba_check(const mvg_ba_problem *pb, const mvg_ba_options *o,
                           mvg__ba_dims *d, int scan)
{
    int k;
    if (!pb || !o || !ba_dims(pb, d) || !ba_options_ok(o)) return MVG_EINVAL;
    if (!pb->project) return MVG_EINVAL;
    if (scan && d->N > 0 && !pb->obs) return MVG_EINVAL;
    if (pb->obs_map)
        for (k = 0; k < 6; k++)
            if (!mvg__ba_finite(pb->obs_map[k])) return MVG_EINVAL;
    for (k = 0; scan && d->kr && k < d->C; k++)
        if (pb->cam_held[k] > 11) return MVG_EINVAL;
    for (k = 0; scan && k < d->N; k++) {
        const mvg_ba_obs *ob = &pb->obs[k];
        mvg_real u[3];
        if (ob->cam < 0 || ob->cam >= d->C || ob->point < 0 || ob->point >= d->P)
            return MVG_EINVAL;
        if (!mvg__ba_finite(ob->x[0]) || !mvg__ba_finite(ob->x[1])) return MVG_EINVAL;
        if (pb->weights && !mvg__ba_weight_factor(pb->weights + 4 * (size_t)k, u))
            return MVG_EINVAL;
    }
    if (scan && d->hg) {               /* a caller's grouping: exactly the CSR */
        const int *pp = pb->point_ptr, *po = pb->point_obs;
        int p, a;
        if (!pp || !po || pp[0] != 0 || pp[d->P] != d->N) return MVG_EINVAL;
        for (p = 0; p < d->P; p++) {
            if (pp[p + 1] < pp[p] || pp[p + 1] > d->N) return MVG_EINVAL;
            for (a = pp[p]; a < pp[p + 1]; a++)
                if (po[a] < 0 || po[a] >= d->N || pb->obs[po[a]].point != p ||
                    (a > pp[p] && po[a] <= po[a - 1]))
                    return MVG_EINVAL;
        }
    }
#ifndef MVG_WITH_CHOLMOD
    if (o->solver == MVG_BA_CHOLMOD) return MVG_EUNSUPPORTED;
#endif
    return MVG_OK;
}

/* ------------------------------------------------------------ workspace */

/* 1 if the solver keeps every observation's Jacobian rows (the dense and
 * CHOLMOD reductions, CG with cg_store_jacobian). */
static int ba_stored(const mvg_ba_options *o)
{
    return o->solver != MVG_BA_CG || o->cg_store_jacobian;
}

/* n elements of el bytes from the arena; NULL and *ok = 0 when the arena
 * is full or the count overflows.  n == 0 gives a valid pointer to no
 * bytes (mvg_arena_alloc). */
static void *ba_take(mvg_arena *a, size_t n, size_t el, int *ok)
{
    size_t b = mvg_size_mul(n, el);
    void *p = b == SIZE_MAX ? NULL : mvg_arena_alloc(a, b);
    if (!p) *ok = 0;
    return p;
}

static mvg_real *ba_take_reals(mvg_arena *a, size_t n, int *ok)
{
    return (mvg_real *)ba_take(a, n, sizeof(mvg_real), ok);
}

/* Packed lower triangle of n x n, saturating (SIZE_MAX on overflow). */
static size_t ba_tri_sat(size_t n)
{
    size_t m = mvg_size_mul(n, mvg_size_add(n, 1));
    return m == SIZE_MAX ? m : m / 2;
}

/* The allocation plan of mvg_ba_solve (extra NULL) and of
 * mvg_ba_shared_covariance (*extra: its st x st output block, after the
 * solver's arrays): every array of w, dims and options in, pointers out.
 * The routines run it on their arena, the size queries on a measuring one
 * (mvg_arena_query), so the two cannot drift apart.  Except with CHOLMOD
 * the caller's x serves as xc (taken with no elements here).  MVG_OK or
 * MVG_ENOMEM (the arena is full or a size overflows; the caller resets
 * the arena). */
static mvg_status ba_plan(mvg_arena *a, const mvg__ba_dims *d, const mvg_ba_options *o,
                          mvg__ba_work *w, mvg_real **extra)
{
    size_t N = (size_t)d->N, P = (size_t)d->P, C = (size_t)d->C;
    size_t st = (size_t)d->st, ct = (size_t)d->ct, pt = (size_t)d->pt;
    size_t nr = (size_t)d->nr;
    int dense = o->solver == MVG_BA_DENSE, cg = o->solver == MVG_BA_CG, ok = 1;
    int kf = d->kr && !cg;     /* the linear camera, whole matrix: A, no Jc */
    size_t held = ba_stored(o) ? N : (size_t)d->bc;   /* observations' rows held */
    w->xc = ba_take_reals(a, o->solver == MVG_BA_CHOLMOD ? d->nx : 0, &ok);
    w->xt = ba_take_reals(a, d->nx, &ok);
    w->delta = ba_take_reals(a, d->nt, &ok);
    w->e = ba_take_reals(a, mvg_size_mul(2, held), &ok);
    w->Js = ba_take_reals(a, mvg_size_mul(2 * st, held), &ok);
    w->Jc = ba_take_reals(a, kf ? 0 : mvg_size_mul(2 * ct, held), &ok);
    w->Jp = ba_take_reals(a, mvg_size_mul(2 * pt, held), &ok);
    w->Ka = ba_take_reals(a, kf ? mvg_size_mul(6, N) : 0, &ok);
    w->Kd = ba_take_reals(a, kf ? mvg_size_mul(90, C) : 0, &ok);
    w->Kr = ba_take_reals(a, kf ? mvg_size_mul(12, C) : 0, &ok);
    w->Ks = ba_take_reals(a, kf ? 90 : 0, &ok);
    w->Kp = !MVG__BA_KP ? NULL            /* (builds for size: not taken at all) */
            : ba_take_reals(a, kf && dense ? mvg_size_mul(90, C ? ba_tri_sat(C - 1) : 0) : 0, &ok);
    w->T = ba_take_reals(a, 2 * (ct > st ? ct : st), &ok);
    w->rhs = ba_take_reals(a, nr, &ok);
    w->R = ba_take_reals(a, dense ? ba_tri_sat(nr)
                            : cg ? mvg_size_add(ba_tri_sat(st), mvg_size_mul(C, ba_tri_sat(ct)))
                            : 0, &ok);
    w->scale = ba_take_reals(a, dense || cg ? nr : 0, &ok);
    w->Ws = ba_take_reals(a, st * pt, &ok);
    w->Ys = ba_take_reals(a, st * pt, &ok);
    w->dA = ba_take_reals(a, nr, &ok);
    w->Vp = ba_take_reals(a, ba_stored(o) ? mvg_size_mul(P, pt * pt) : 0, &ok);
    w->cp = ba_take_reals(a, cg ? nr : 0, &ok);
    w->cq = ba_take_reals(a, cg ? nr : 0, &ok);
    w->own_ptr = (int *)ba_take(a, d->hg ? 0 : mvg_size_add(P, 1), sizeof(int), &ok);
    w->own_obs = (int *)ba_take(a, d->hg ? 0 : N, sizeof(int), &ok);
    w->slot = (int *)ba_take(a, ba_stored(o) ? N : 0, sizeof(int), &ok);
    w->scam = (int *)ba_take(a, ba_stored(o) ? N : 0, sizeof(int), &ok);
    w->fr = (unsigned char *)ba_take(a, d->nt, 1, &ok);
    w->cw = ba_take_reals(a, dense ? mvg_chol_packed_scratch(d->nr) : 0, &ok);
    if (extra) *extra = ba_take_reals(a, st * st, &ok);
    w->pt_ptr = w->own_ptr;
    w->pt_obs = w->own_obs;
    if (!ba_stored(o)) w->slot = w->scam = NULL;
    if (!kf) w->Ka = w->Kd = w->Kr = w->Ks = NULL;         /* (ba_internal.h: NULL = not kron) */
    if (!MVG__BA_KP || !kf || !dense) w->Kp = NULL;
    return ok ? MVG_OK : MVG_ENOMEM;
}

/* MVG_BA_AUTO resolved by the size of the reduced system (ba.h); for
 * the covariance (cov) every solver but the dense one becomes CG. */
static void ba_resolve(mvg_ba_options *o, const mvg__ba_dims *d, int cov)
{
    if (o->solver == MVG_BA_AUTO) {
#ifdef MVG_WITH_CHOLMOD
        o->solver = d->nr > MVG_BA_AUTO_DENSE_MAX ? MVG_BA_CHOLMOD : MVG_BA_DENSE;
#else
        (void)d;
        o->solver = MVG_BA_DENSE;
#endif
    }
    if (cov && o->solver != MVG_BA_DENSE) o->solver = MVG_BA_CG;
}

/* The size query of the plan for valid dims d. */
static size_t ba_query(const mvg__ba_dims *d, const mvg_ba_options *o, int cov)
{
    mvg_arena m;
    mvg__ba_work w;
    mvg_real *extra;
    mvg_status st = mvg_arena_init_measure(&m);
    if (st == MVG_OK) st = ba_plan(&m, d, o, &w, cov ? &extra : NULL);
    return mvg_arena_query(&m, st);
}

size_t mvg_ba_workspace(const mvg_ba_problem *pb, const mvg_ba_options *o)
{
    mvg_ba_options oc;
    mvg__ba_dims d;
    if (o) oc = *o;
    else mvg_ba_options_default(&oc);
    if (ba_check(pb, &oc, &d, 1) != MVG_OK) return MVG_WS_INVALID;
    ba_resolve(&oc, &d, 0);
    return ba_query(&d, &oc, 0);
}

/* The problem's sizes with n_obs observations validated into d (no data
 * scan).  0 when invalid. */
static int ba_bound_dims(const mvg_ba_problem *pb, int n_obs, const mvg_ba_options *o,
                         mvg__ba_dims *d)
{
    mvg_ba_problem q;
    if (!pb || n_obs < 0) return 0;
    q = *pb;
    q.n_obs = n_obs;
    return ba_check(&q, o, d, 0) == MVG_OK;
}

size_t mvg_ba_workspace_bound(const mvg_ba_problem *pb, int n_obs, const mvg_ba_options *o)
{
    mvg_ba_options oc;
    mvg__ba_dims d;
    if (o) oc = *o;
    else mvg_ba_options_default(&oc);
    if (!ba_bound_dims(pb, n_obs, &oc, &d)) return MVG_WS_INVALID;
    ba_resolve(&oc, &d, 0);
    return ba_query(&d, &oc, 0);
}

mvg_status mvg_ba_cost(const mvg_ba_problem *pb, const mvg_ba_options *o,
                       const mvg_real *x, mvg_real *cost)
{
    mvg_ba_options def;
    mvg__ba_dims d;
    mvg_real c;
    mvg_status st;
    if (!o) { mvg_ba_options_default(&def); o = &def; }
    st = ba_check(pb, o, &d, 1);
    if (st == MVG_EUNSUPPORTED) st = MVG_OK;     /* the solver is not used */
    if (st != MVG_OK) return st;
    if (!x || !cost || !mvg_all_finite(x, d.nx)) return MVG_EINVAL;
    st = mvg__ba_eval(pb, o, &d, x, 0, NULL, &c);
    if (st == MVG_OK) *cost = c;
    return st;
}


/* One block update x_new = x (+) delta. */
static int ba_plus_block(const mvg__ba_ctx *c, mvg_ba_block kind, int idx, int fixed,
                         const mvg_real *x, const mvg_real *dl, mvg_real *xn,
                         int na, int nt)
{
    int i;
    if (fixed) {
        for (i = 0; i < na; i++) xn[i] = x[i];
        return 0;
    }
    if (c->pb->plus) return c->pb->plus(c->pb->user, kind, idx, x, dl, xn);
    for (i = 0; i < nt; i++) xn[i] = x[i] + dl[i];
    return 0;
}

/* xt = xc (+) delta over all blocks.  0 or nonzero (callback stop). */
static int ba_plus(const mvg__ba_ctx *c)
{
    const mvg__ba_dims *d = &c->d;
    const mvg__ba_work *w = &c->w;
    const mvg_ba_problem *pb = c->pb;
    size_t xo = (size_t)d->sa, to = (size_t)d->st;
    int j;
    if (d->sa && ba_plus_block(c, MVG_BA_SHARED, 0, pb->fixed_shared != 0, w->xc,
                               w->delta, w->xt, d->sa, d->st))
        return 1;
    for (j = 0; j < d->C; j++, xo += (size_t)d->ca, to += (size_t)d->ct)
        if (ba_plus_block(c, MVG_BA_CAMERA, j, mvg__ba_cam_fixed(c, j), w->xc + xo,
                          w->delta + to, w->xt + xo, d->ca, d->ct))
            return 1;
    for (j = 0; j < d->P; j++, xo += (size_t)d->pa, to += (size_t)d->pt)
        if (ba_plus_block(c, MVG_BA_POINT, j, pb->fixed_points && pb->fixed_points[j],
                          w->xc + xo, w->delta + to, w->xt + xo, d->pa, d->pt))
            return 1;
    return 0;
}

/* ------------------------------------------------------------ setup */

static void ba_setup(mvg__ba_ctx *c, const mvg_real *x)
{
    const mvg__ba_dims *d = &c->d;
    const mvg_ba_problem *pb = c->pb;
    mvg__ba_work *w = &c->w;
    size_t i;
    int k, j, q;
    if (w->xc != x) memcpy(w->xc, x, sizeof(mvg_real) * d->nx);
    memcpy(w->xt, x, sizeof(mvg_real) * d->nx);
    memset(w->delta, 0, sizeof(mvg_real) * d->nt);
    /* free mask over the tangent layout */
    for (i = 0; i < d->nt; i++) w->fr[i] = pb->fixed_params ? !pb->fixed_params[i] : 1;
    if (pb->fixed_shared)
        for (q = 0; q < d->st; q++) w->fr[q] = 0;
    for (j = 0; j < d->C; j++)
        if (mvg__ba_cam_fixed(c, j))
            for (q = 0; q < d->ct; q++) w->fr[d->st + (size_t)j * d->ct + q] = 0;
    for (j = 0; j < d->P; j++)
        if (pb->fixed_points && pb->fixed_points[j])
            for (q = 0; q < d->pt; q++) w->fr[d->nr + (size_t)j * d->pt + q] = 0;
    /* observations grouped by point (counting sort, stable) */
    if (d->hg) {
        w->pt_ptr = pb->point_ptr;
        w->pt_obs = pb->point_obs;
    } else {
        int *pp = w->own_ptr, *po = w->own_obs;
        for (j = 0; j <= d->P; j++) pp[j] = 0;
        for (k = 0; k < d->N; k++) pp[pb->obs[k].point + 1]++;
        for (j = 0; j < d->P; j++) pp[j + 1] += pp[j];
        for (k = 0; k < d->N; k++) po[pp[pb->obs[k].point]++] = k;
        for (j = d->P; j > 0; j--) pp[j] = pp[j - 1];
        pp[0] = 0;
    }
    if (w->slot)                        /* (pt_obs is a permutation: ba_check) */
        for (k = 0; k < d->N; k++) {
            w->slot[w->pt_obs[k]] = k;
            w->scam[k] = pb->obs[w->pt_obs[k]].cam;
        }
}

static double ba_now(const mvg_ba_options *o)
{
    return o->clock ? o->clock(o->clock_user) : 0.0;
}



/* ------------------------------------------------------------ solve */

/* A callback failure after the start (project/plus stopped, or a NaN
 * where the start was finite). */
static mvg_status ba_failed(mvg_ba_report *rep, mvg_status st)
{
    rep->termination = MVG_BA_CALLBACK_FAILED;
    return st == MVG_ECALLBACK ? st : MVG_ENONFINITE;
}

/* The damping after a trial step: in lambda, nu (the gain rule's growth
 * factor) and rep->n_rejected; out the next lambda and nu.  ok: the step
 * is taken; gain: Nielsen's rule with rho, else Hartley's x up / down. */
static void ba_damp(const mvg_ba_options *o, int gain, int ok, mvg_real rho,
                    mvg_real *lambda, mvg_real *nu, mvg_ba_report *rep)
{
    if (ok) {
        if (gain) {                         /* Nielsen's rule */
            mvg_real q = 2 * rho - 1, f = 1 - q * q * q;
            *lambda *= f > MVG_R(1.0) / 3 ? f : MVG_R(1.0) / 3;
            *nu = 2;
        } else {
            *lambda /= o->lambda_down;
        }
    } else {
        rep->n_rejected++;
        if (gain) {
            *lambda *= *nu;
            *nu *= 2;
        } else {
            *lambda *= o->lambda_up;
        }
    }
}

/* The LM loop on a set-up context.  Returns the final status; c->rep and
 * c->w.xc (best point) are filled; *gn_stop 1 when gn_check's test ended
 * the run (the undamped reduced matrix at xc then factored in w.R, dense
 * solver: mvg_ba_solve_cov). */
static mvg_status ba_run(mvg__ba_ctx *c, int *gn_stop)
{
    const mvg_ba_options *o = c->o;
    mvg_ba_report *rep = &c->rep;
    mvg__ba_work *w = &c->w;
    mvg_real cost = 0, lambda = o->lambda0, g = 0, nu = 2;
    mvg_status st;
    double t;
    int it, gain = o->damping == MVG_BA_DAMP_GAIN_RATIO;
    /* With the gain ratio nearly every step is taken, so the dense and
     * CHOLMOD solvers evaluate a trial point with its Jacobian rows at
     * once (spec; with Hartley's rule too when trial_jacobian, ba.h):
     * a taken step then needs no second pass over the
     * observations.  fresh: the rows hold the Jacobian at the point just
     * taken; stale: the rows are not xc's (a trial overwrote them), to be
     * evaluated again before the next solve.  The same arithmetic either
     * way: only the number of passes changes. */
    int spec = (gain || o->trial_jacobian) && c->full, fresh = 0, stale = 0;
    int peek = 0;                /* gn_check's undamped solve before the next step */

    *gn_stop = 0;
    for (it = 0;; it++) {
        mvg_real newcost = 0, snorm = 0, lam_used = lambda, rho = 0;
        int accepted = 0;
        /* Jacobian (the cost too at the start; matrix-free CG evaluates
         * it point by point in each pass) and gradient at xc */
        t = ba_now(o);
        st = (it == 0 || c->stored) && !fresh
                 ? mvg__ba_eval(c->pb, o, &c->d, w->xc, c->stored, w, &newcost) : MVG_OK;
        if (st == MVG_OK) st = mvg__ba_grad(c, &g);
        if (!fresh) rep->n_jacobians++;
        fresh = 0;
        rep->time_jacobian += ba_now(o) - t;
        if (st != MVG_OK) {       /* after the start, the cost evaluated fine a moment ago */
            if (it > 0 || st == MVG_ECALLBACK) return ba_failed(rep, st);
            rep->termination = MVG_BA_NONFINITE;
            return st;
        }
        if (it == 0) rep->initial_cost = rep->final_cost = cost = newcost;
        rep->grad_inf = g;
        if (g <= o->gtol) { rep->termination = MVG_BA_CONV_GRAD; break; }
        if (it >= o->max_iter) { rep->termination = MVG_BA_MAX_ITER; break; }
        if (peek) {
            /* gn_check (ba.h): the undamped (Gauss-Newton) solve at xc,
             * never taken as a step; when what it would still gain is
             * below the gates, xc is the answer and the undamped reduced
             * matrix at it stays factored in w.R (*gn_stop); else the run
             * goes on as without it */
            int ok;
            peek = 0;
            rep->n_solves++;
            t = ba_now(o);
            st = mvg__ba_schur(c, 0, &ok);
            rep->time_schur += ba_now(o) - t;
            if (st == MVG_OK && ok) {
                rep->n_linear_solves++;
                t = ba_now(o);
                st = mvg__ba_red_solve(c, 0, &ok);
                rep->time_factor += ba_now(o) - t;
            }
            if (st == MVG_OK && ok) {
                t = ba_now(o);
                st = mvg__ba_backsub(c, 0);
                rep->time_backsub += ba_now(o) - t;
            }
            if (st != MVG_OK) return ba_failed(rep, st);
            if (ok && c->model <= o->gn_ftol * cost &&
                mvg__ba_norm(w->delta, c->d.nt) <= o->gn_xtol * mvg__ba_norm(w->xc, c->d.nx)) {
                rep->termination = MVG_BA_CONV_COST;
                *gn_stop = 1;
                break;
            }
            rep->n_rejected++;                      /* (not taken) */
        }
        while (!accepted) {                         /* Hartley §4.2; Nielsen */
            int ok;
            if (lambda > o->lambda_max) break;
            rep->n_solves++;
            if (stale) {                            /* xc's rows again */
                mvg_real c2;
                t = ba_now(o);
                st = mvg__ba_eval(c->pb, o, &c->d, w->xc, 1, w, &c2);
                rep->n_jacobians++;
                rep->time_jacobian += ba_now(o) - t;
                if (st != MVG_OK) return ba_failed(rep, st);
                stale = 0;
            }
            t = ba_now(o);
            st = mvg__ba_schur(c, lambda, &ok);
            rep->time_schur += ba_now(o) - t;
            if (st == MVG_OK && ok) {
                rep->n_linear_solves++;
                t = ba_now(o);
                st = mvg__ba_red_solve(c, lambda, &ok);
                rep->time_factor += ba_now(o) - t;
                if (st == MVG_ENOMEM) { rep->termination = MVG_BA_NOT_RUN; return st; }
            }
            if (st == MVG_OK && ok) {
                t = ba_now(o);
                st = mvg__ba_backsub(c, lambda);
                rep->time_backsub += ba_now(o) - t;
            }
            if (st != MVG_OK) return ba_failed(rep, st);
            if (ok) {
                t = ba_now(o);
                snorm = mvg__ba_norm(w->delta, c->d.nt);
                if (snorm <= o->xtol * (mvg__ba_norm(w->xc, c->d.nx) + o->xtol)) {
                    rep->time_backsub += ba_now(o) - t;
                    rep->termination = MVG_BA_CONV_STEP;
                    return MVG_OK;
                }
                if (ba_plus(c)) {
                    rep->termination = MVG_BA_CALLBACK_FAILED;
                    return MVG_ECALLBACK;
                }
                rep->time_backsub += ba_now(o) - t;
                t = ba_now(o);
                if (spec) {                         /* with its rows */
                    st = mvg__ba_eval(c->pb, o, &c->d, w->xt, 1, w, &newcost);
                    rep->n_jacobians++;
                    stale = 1;
                    fresh = st == MVG_OK;
                    rep->time_jacobian += ba_now(o) - t;
                    t = ba_now(o);
                }
                if (!spec || st == MVG_ENONFINITE) {
                    /* (a finite cost with a non-finite Jacobian row is
                     * judged by its cost, as without spec) */
                    st = mvg__ba_eval(c->pb, o, &c->d, w->xt, 0, w, &newcost);
                    rep->n_evals++;
                }
                rep->time_cost += ba_now(o) - t;
                if (st == MVG_ECALLBACK) {
                    rep->termination = MVG_BA_CALLBACK_FAILED;
                    return st;
                }
                /* gain ratio: actual over predicted decrease (a model
                 * decrease <= 0 is rounding: the sign of the actual one) */
                if (st == MVG_OK)
                    rho = c->model > 0 ? (cost - newcost) / c->model : newcost < cost ? 1 : -1;
                ok = st == MVG_OK && newcost < cost && (!gain || rho > o->min_gain);
            }
            lam_used = lambda;
            if (!ok) fresh = 0;
            /* trial_jacobian: until the first trial not taken (ba.h) */
            if (!ok && !gain) spec = 0;
            if (ok) {
                accepted = 1;
                stale = 0;              /* the rows are (or will be) the new xc's */
            }
            ba_damp(o, gain, ok, rho, &lambda, &nu, rep);
        }
        rep->lambda = lambda;
        if (!accepted) { rep->termination = MVG_BA_NO_REDUCTION; break; }
        {
            mvg_real *tmp = w->xc;                   /* accept the step */
            mvg_real old = cost;
            w->xc = w->xt;
            w->xt = tmp;
            cost = newcost;
            rep->iterations++;
            rep->final_cost = cost;
            rep->step_norm = snorm;
            rep->gain_ratio = rho;
            if (o->progress) {
                mvg_ba_iter iv;
                iv.iteration = rep->iterations;
                iv.cost = cost;
                iv.lambda = lam_used;
                iv.step_norm = snorm;
                iv.grad_inf = g;
                iv.n_solves = rep->n_solves;
                if (o->progress(o->progress_user, &iv)) {
                    rep->termination = MVG_BA_USER_STOP;
                    return MVG_ECALLBACK;
                }
            }
            if (old - cost <= o->ftol * old) { rep->termination = MVG_BA_CONV_COST; break; }
            /* the nearly Gauss-Newton step's gates (ba.h: gn_ftol) */
            if (lam_used <= o->gn_lambda && rho >= MVG_R(0.5)) {
                if (o->gn_check) {
                    peek = c->full && !c->sp && old - cost <= o->gn_peek * old;
                } else if (old - cost <= o->gn_ftol * old &&
                           snorm <= o->gn_xtol * mvg__ba_norm(w->xc, c->d.nx)) {
                    rep->termination = MVG_BA_CONV_COST;
                    break;
                }
            }
        }
    }
    return rep->termination == MVG_BA_MAX_ITER ? MVG_ENOCONV : MVG_OK;
}

/* Validate (MVG_EINVAL also for a NULL x or ws, a non-finite x, and for
 * the covariance, nst, no shared block), resolve the solver in o (the
 * caller's copy, which c keeps), fill c, take the workspace (and for the
 * covariance, extra non-NULL, st^2 more reals, *extra) and set up.  MVG_OK
 * or the status to return, the arena as it was. */
static mvg_status ba_begin(mvg__ba_ctx *c, const mvg_ba_problem *pb, mvg_ba_options *o,
                           const mvg_real *x, mvg_arena *ws, mvg_real **extra, int cov,
                           size_t *mark)
{
    mvg_status st = ba_check(pb, o, &c->d, 1);
    if (st != MVG_OK) return st;
    ba_resolve(o, &c->d, cov);
    if (!x || !ws || (extra && c->d.st == 0) || !mvg_all_finite(x, c->d.nx))
        return MVG_EINVAL;
    c->pb = pb;
    c->o = o;
    c->sp = NULL;
    c->stored = ba_stored(o);
    c->full = o->solver != MVG_BA_CG;
    /* the camera pairs' blocks by their Kronecker form (ba.h, cam_held):
     * where the whole reduced matrix is formed */
    c->kron = c->d.kr && c->full;
    /* the AVX2 copies of the fixed-size block updates (ba_reduced.c: the
     * camera blocks of 6, 9 and 11 and the shared block of 5) where the
     * processor runs them; the same bits either way */
    c->wide = mvg__ba_red_wide();
    memset(&c->rep, 0, sizeof c->rep);
    c->rep.n_reduced = c->d.nr;
    *mark = mvg_arena_mark(ws);
    if (ba_plan(ws, &c->d, o, &c->w, extra) != MVG_OK) {
        mvg_arena_reset(ws, *mark);
        return MVG_ENOMEM;
    }
    /* the caller's x is the current-point buffer (one nx array less; only
     * read by the covariance, which takes no step), except with CHOLMOD,
     * whose out-of-memory mid-run must leave x as it was */
    if (o->solver != MVG_BA_CHOLMOD) c->w.xc = (mvg_real *)(void *)x;
    ba_setup(c, x);
    return MVG_OK;
}

/* The st x st covariance block from the reduced matrix as the Schur pass
 * left it (c->full: factored by mvg__ba_red_factor or a dense solve, m
 * free coordinates; CG: solved per column): sigma2 times the shared rows
 * and columns of its inverse into out (scratch, st^2), symmetrized into
 * cov.  Uses w.rhs.  MVG_OK or the CG solve's statuses (MVG_ENOTPD). */
static mvg_status ba_cov_cols(mvg__ba_ctx *c, int m, mvg_real sigma2, mvg_real *out,
                              mvg_real *cov)
{
    int i, j, ok, stn = c->d.st;
    mvg_status st = MVG_OK;
    for (i = 0; i < stn && st == MVG_OK; i++) {             /* column i */
        for (j = 0; j < stn; j++) out[j * stn + i] = 0;
        if (!c->w.fr[i]) continue;                          /* fixed: 0 */
        memset(c->w.rhs, 0, sizeof(mvg_real) * (size_t)c->d.nr);
        c->w.rhs[i] = 1;
        if (c->full) mvg__ba_red_back(c, m);
        else {
            st = mvg__ba_red_solve(c, 0, &ok);
            if (st == MVG_OK && !ok) st = MVG_ENOTPD;
        }
        for (j = 0; j < stn && st == MVG_OK; j++)
            out[j * stn + i] = c->w.fr[j] ? sigma2 * c->w.rhs[j] : 0;
    }
    if (st == MVG_OK)
        for (i = 0; i < stn; i++)                           /* symmetric part */
            for (j = 0; j < stn; j++)
                cov[i * stn + j] = (out[i * stn + j] + out[j * stn + i]) / 2;
    return st;
}

/* mvg_ba_solve; with cov non-NULL also mvg_ba_solve_cov's covariance
 * (*cov_ok). */
static mvg_status ba_solve(const mvg_ba_problem *pb, const mvg_ba_options *o, mvg_real *x,
                           mvg_ba_report *rep, mvg_real *cov, int *cov_ok, mvg_arena *ws)
{
    mvg_ba_options oc;
    mvg__ba_ctx c;
    size_t mark;
    mvg_status st;
    mvg_real *out = NULL;
    double t0;
    int gn_stop = 0;
    if (o) oc = *o;
    else mvg_ba_options_default(&oc);
    o = &oc;
    if (cov && !cov_ok) return MVG_EINVAL;
    st = ba_begin(&c, pb, &oc, x, ws, cov ? &out : NULL, 0, &mark);
    if (st != MVG_OK) return st;
    t0 = ba_now(o);
#ifdef MVG_WITH_CHOLMOD
    if (o->solver == MVG_BA_CHOLMOD &&
        mvg__ba_sparse_create(&c.sp, &c.d, c.w.pt_ptr, c.w.pt_obs, pb->obs) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
#endif
    st = ba_run(&c, &gn_stop);
#ifdef MVG_WITH_CHOLMOD
    if (c.sp) mvg__ba_sparse_destroy(c.sp);
#endif
    if (st == MVG_ENOMEM) {                 /* CHOLMOD ran out: write nothing */
        mvg_arena_reset(ws, mark);
        return st;
    }
    if (cov) {
        /* the undamped factorization the run ended with is the covariance's
         * (mvg_ba_shared_covariance at the same x: the same matrix) */
        int m = 0, i;
        *cov_ok = 0;
        if (st == MVG_OK && gn_stop) {
            for (i = 0; i < c.d.nr; i++) m += c.w.fr[i] != 0;
            *cov_ok = ba_cov_cols(&c, m, 1, out, cov) == MVG_OK;
        }
    }
    /* the best point (equal to the input when nothing was accepted) */
    if (c.w.xc != x) memcpy(x, c.w.xc, sizeof(mvg_real) * c.d.nx);
    c.rep.time_total = ba_now(o) - t0;
    if (rep) *rep = c.rep;
    mvg_arena_reset(ws, mark);
    return st;
}

mvg_status mvg_ba_solve(const mvg_ba_problem *pb, const mvg_ba_options *o,
                        mvg_real *x, mvg_ba_report *rep, mvg_arena *ws)
{
    return ba_solve(pb, o, x, rep, NULL, NULL, ws);
}

mvg_status mvg_ba_solve_cov(const mvg_ba_problem *pb, const mvg_ba_options *o,
                            mvg_real *x, mvg_ba_report *rep, mvg_real *cov, int *cov_ok,
                            mvg_arena *ws)
{
    if (!cov) return MVG_EINVAL;
    return ba_solve(pb, o, x, rep, cov, cov_ok, ws);
}

size_t mvg_ba_solve_cov_workspace(const mvg_ba_problem *pb, int n_obs, const mvg_ba_options *o)
{
    mvg_ba_options oc;
    mvg__ba_dims d;
    if (o) oc = *o;
    else mvg_ba_options_default(&oc);
    if (!ba_bound_dims(pb, n_obs, &oc, &d) || d.st == 0) return MVG_WS_INVALID;
    ba_resolve(&oc, &d, 0);
    return ba_query(&d, &oc, 1);
}

/* ------------------------------------------------------------ covariance */

/* The covariance's options: o's (NULL: defaults); its solver is resolved
 * with the sizes (ba_resolve: the dense reduction for MVG_BA_DENSE and
 * where MVG_BA_AUTO picks it, CG otherwise). */
static void ba_cov_options(const mvg_ba_options *o, mvg_ba_options *oc)
{
    if (o) *oc = *o;
    else mvg_ba_options_default(oc);
}

mvg_status mvg_ba_shared_covariance(const mvg_ba_problem *pb, const mvg_ba_options *o,
                                    const mvg_real *x, mvg_real sigma2, mvg_real *cov,
                                    mvg_arena *ws)
{
    mvg_ba_options oc;
    mvg__ba_ctx c;
    size_t mark;
    mvg_status st;
    mvg_real cost, *out;
    int ok, m = 0;
    ba_cov_options(o, &oc);
    if (!cov || !mvg__ba_finite(sigma2) || sigma2 < 0) return MVG_EINVAL;
    st = ba_begin(&c, pb, &oc, x, ws, &out, 1, &mark);
    if (st != MVG_OK) return st;
    st = c.stored ? mvg__ba_eval(pb, &oc, &c.d, x, 1, &c.w, &cost) : MVG_OK;
    /* Undamped (lambda 0): mvg__ba_damp(dii, 0, ...) - dii is +0 on a free
     * coordinate whatever dii (finite) and 1 on a fixed one (whose column is
     * zero, dii 0), so the diagonal the Schur pass starts from, and CG's
     * lambda D v, do not depend on dA: it is zeroed instead of summed by a
     * gradient pass, which costs a pass over the observations (the same
     * bits; only a sum of squares overflowing to Inf would start from NaN
     * instead of 0, and fail the factorization either way: MVG_ENOTPD). */
    memset(c.w.dA, 0, sizeof(mvg_real) * (size_t)c.d.nr);
    if (st == MVG_OK) st = mvg__ba_schur(&c, 0, &ok);         /* undamped */
    if (st == MVG_OK && !ok) st = MVG_ENOTPD;
    if (st == MVG_OK && c.full) st = mvg__ba_red_factor(&c, &m);
    if (st == MVG_OK) st = ba_cov_cols(&c, m, sigma2, out, cov);
    if (st != MVG_OK && st != MVG_ECALLBACK && st != MVG_ENOTPD) st = MVG_ENONFINITE;
    mvg_arena_reset(ws, mark);
    return st;
}

size_t mvg_ba_shared_covariance_workspace(const mvg_ba_problem *pb, int n_obs,
                                          const mvg_ba_options *o)
{
    mvg_ba_options oc;
    mvg__ba_dims d;
    ba_cov_options(o, &oc);
    if (!ba_bound_dims(pb, n_obs, &oc, &d) || d.st == 0) return MVG_WS_INVALID;
    ba_resolve(&oc, &d, 1);
    return ba_query(&d, &oc, 1);
}


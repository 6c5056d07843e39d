/* src/recon/recon_ebundle.c - Euclidean bundle adjustment with one shared
 * calibration (Hartley §5, §10 step 5) and the standard deviations of K
 * from the reduced normal equations. */
#include <stddef.h>
#include <string.h>
#include "mvg/recon.h"
#include "mvg/ba.h"
#include "mvg/rotation.h"
#include "mvg/normalize.h"
#include "mvg/chol.h"
#include "mvg/eig.h"
#include "mvg/mat3.h"
#include "recon_internal.h"

void mvg_recon_ebundle_options_default(mvg_recon_ebundle_options *o)
{
    if (!o) return;
    o->flags = 0;
    o->pp[0] = o->pp[1] = 0;
    o->max_iter = 100;
    o->covariance = 1;
    o->solver = MVG_BA_DENSE;
}

/* shared block q = (a, s, p_u, k_v, p_v), k_u = a k_v: square pixels is
 * then "a fixed at 1" */
static void eb_q_from_k(const mvg_real K[9], mvg_real q[5])
{
    q[0] = K[0] / K[4];
    q[1] = K[1];
    q[2] = K[2];
    q[3] = K[4];
    q[4] = K[5];
}

static void eb_k_from_q(const mvg_real q[5], mvg_real K[9])
{
    K[0] = q[0] * q[3]; K[1] = q[1]; K[2] = q[2];
    K[3] = 0; K[4] = q[3]; K[5] = q[4];
    K[6] = 0; K[7] = 0; K[8] = 1;
}

/* The bundle's state.  bobs: its list (an own copy, or the caller's
 * converted in place); NULL in the map mode (mvg__recon_euclidean_ba_sel):
 * the caller's list tobs (the same layout) read through the normalization
 * T (the solver's obs_map) with the verdicts sel (NULL: all). */
typedef struct eb_ctx {
    int nv, np, no, ref, scale_view, scale_coord;
    mvg_real *x;             /* [5 | 12 nv | 3 np] */
    mvg_ba_obs *bobs;
    unsigned char *fcam, *fpt, *fpar;
    const unsigned char *vok, *pok;
    const mvg_obs *tobs;     /* the map mode: the caller's list            */
    const unsigned char *sel;
    const mvg_real *T;
} eb_ctx;

/* the map mode: 1 when observation k (camera cam, point pt) is not the
 * bundle's - not an inlier, or of a point or a view (but the reference)
 * held fixed: those eb_compact drops from a list */
static int eb_left_out(const eb_ctx *c, int k, int cam, int pt)
{
    return (c->sel && !c->sel[k]) || (c->fcam[cam] && cam != c->ref) || c->fpt[pt];
}

/* observation k measured through T: the expression of
 * mvg_normalize_apply_2d and of the solver's obs_map (the bits of the
 * normalized list) */
static void eb_obs_xy(const eb_ctx *c, int k, mvg_real xy[2])
{
    const mvg_obs *o = &c->tobs[k];
    const mvg_real *T = c->T;
    xy[0] = T[0] * o->x + T[1] * o->y + T[2];
    xy[1] = T[3] * o->x + T[4] * o->y + T[5];
}

/* prediction and Jacobians (tangent: shared 5, camera [Euler 3, dt 3],
 * point 3) of x ~ K (R X + t), analytic.  With c = R X + t, the image
 * rows' gradients in c are du, dv (below); the point's Jacobian is
 * du^T R, dv^T R, and the rotation's, for the incremental rotation
 * R Delta(theta) of Hartley §5, dc/dtheta_k = R (e_k x X), so
 * du . R (e_k x X) = (R^T du) . (e_k x X) = e_k . (X x R^T du): the
 * point's row crossed with X, with no per-observation product of R and
 * the skew matrix of X (the rotation itself is held as its 9 entries, per
 * view, never rebuilt here).
 * user: the map mode's context (else NULL): an observation not the
 * bundle's predicts itself with zero Jacobians, a zero residual that adds
 * exactly nothing to any of the solver's sums (as in stage 1's bundles,
 * mvg__recon_project), so the whole list gives the bundle of the
 * compacted one without a copy of it. */
static int eb_project(void *user, int k, int cam, int pt, const mvg_real *q,
                      const mvg_real *cx, const mvg_real *X, mvg_real pred[2],
                      mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    const mvg_real *R = cx, *t = cx + 9;
    mvg_real c[3], x, y, a = q[0], s = q[1], kv = q[3], akv, du[3], dv1, dv2;
    mvg_real *pu, *pv;
    int r;
    const eb_ctx *ctx = (const eb_ctx *)user;
    if (ctx && eb_left_out(ctx, k, cam, pt)) {
        eb_obs_xy(ctx, k, pred);
        if (Jc) {
            for (r = 0; r < 10; r++) Js[r] = 0;
            for (r = 0; r < 12; r++) Jc[r] = 0;
            for (r = 0; r < 6; r++) Jp[r] = 0;
        }
        return 0;
    }
    for (r = 0; r < 3; r++) c[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * X[2] + t[r];
    if (c[2] == 0) {
        pred[0] = pred[1] = (mvg_real)NAN;
        return 0;
    }
    x = c[0] / c[2];
    y = c[1] / c[2];
    akv = a * kv;
    pred[0] = akv * x + s * y + q[2];
    pred[1] = kv * y + q[4];
    if (!Jc) return 0;
    Js[0] = kv * x; Js[1] = y; Js[2] = 1; Js[3] = a * x; Js[4] = 0;
    Js[5] = 0; Js[6] = 0; Js[7] = 0; Js[8] = y; Js[9] = 1;
    /* d(pred)/dc: du = (a k_v, s, -(a k_v x + s y)) / c_2,
     * dv = (0, k_v, -k_v y) / c_2 */
    du[0] = akv / c[2];
    du[1] = s / c[2];
    du[2] = -(akv * x + s * y) / c[2];
    dv1 = kv / c[2];
    dv2 = -kv * y / c[2];
    pu = Jp;
    pv = Jp + 3;
    for (r = 0; r < 3; r++) {                  /* R^T du, R^T dv */
        pu[r] = du[0] * R[r] + du[1] * R[3 + r] + du[2] * R[6 + r];
        pv[r] = dv1 * R[3 + r] + dv2 * R[6 + r];
    }
    Jc[0] = X[1] * pu[2] - X[2] * pu[1];       /* X x R^T du */
    Jc[1] = X[2] * pu[0] - X[0] * pu[2];
    Jc[2] = X[0] * pu[1] - X[1] * pu[0];
    Jc[3] = du[0]; Jc[4] = du[1]; Jc[5] = du[2];
    Jc[6] = X[1] * pv[2] - X[2] * pv[1];       /* X x R^T dv */
    Jc[7] = X[2] * pv[0] - X[0] * pv[2];
    Jc[8] = X[0] * pv[1] - X[1] * pv[0];
    Jc[9] = 0; Jc[10] = dv1; Jc[11] = dv2;
    return 0;
}

static int eb_plus(void *user, mvg_ba_block kind, int index, const mvg_real *x,
                   const mvg_real *d, mvg_real *xn)
{
    int i;
    (void)user; (void)index;
    if (kind == MVG_BA_CAMERA) {
        /* R <- R Delta(theta, phi, kappa), folded into the base (§5) */
        if (mvg_rot_incremental(x, d, xn) != MVG_OK) return 1;
        for (i = 0; i < 3; i++) xn[9 + i] = x[9 + i] + d[3 + i];
        return 0;
    }
    for (i = 0; i < (kind == MVG_BA_SHARED ? 5 : 3); i++) xn[i] = x[i] + d[i];
    return 0;
}


static void eb_problem(const eb_ctx *c, int n, mvg_ba_problem *pb)
{
    memset(pb, 0, sizeof *pb);
    pb->n_cams = c->nv;
    pb->n_points = c->np;
    pb->shared_dim = 5;
    pb->cam_dim = 12;
    pb->cam_tan = 6;
    pb->point_dim = 3;
    pb->n_obs = n;
    pb->obs = c->bobs;
    if (!c->bobs) {
        /* the map mode: the caller's whole list, through T, the left-out
         * observations predicting themselves (eb_project) */
        pb->n_obs = c->no;
        pb->obs = (const mvg_ba_obs *)(const void *)c->tobs;
        pb->obs_map = c->T;
        pb->user = (void *)c;
    }
    pb->project = eb_project;
    pb->plus = eb_plus;
    pb->fixed_cams = c->fcam;
    pb->fixed_points = c->fpt;
    pb->fixed_params = c->fpar;
}

/* RMS over the bundle's n observations: the first n of bobs, or in the
 * map mode those of the caller's c->no not left out (the same ones in the
 * same order) */
static mvg_real eb_rms(const eb_ctx *c, int n)
{
    mvg_real ss = 0;
    int k, m = c->bobs ? n : c->no;
    for (k = 0; k < m; k++) {
        mvg_real pred[2], d0, d1, xy[2];
        int cam, pt;
        if (c->bobs) {
            cam = c->bobs[k].cam;
            pt = c->bobs[k].point;
            xy[0] = c->bobs[k].x[0];
            xy[1] = c->bobs[k].x[1];
        } else {
            cam = c->tobs[k].view;
            pt = c->tobs[k].track;
            if (eb_left_out(c, k, cam, pt)) continue;
            eb_obs_xy(c, k, xy);
        }
        eb_project(NULL, k, cam, pt, c->x, c->x + 5 + 12 * cam,
                   c->x + 5 + 12 * c->nv + 3 * pt, pred, NULL, NULL, NULL);
        d0 = pred[0] - xy[0];
        d1 = pred[1] - xy[1];
        ss += d0 * d0 + d1 * d1;
    }
    return n ? MVG_M(sqrt)(ss / (mvg_real)n) : 0;
}

/* The bundle's problem for the workspace queries: sizes and callbacks
 * (mvg_ba_solve groups the observations by point itself) */
static void eb_size_problem(mvg_ba_problem *pb, int nv, int np)
{
    memset(pb, 0, sizeof *pb);
    pb->n_cams = nv;
    pb->n_points = np;
    pb->shared_dim = 5;
    pb->cam_dim = 12;
    pb->cam_tan = 6;
    pb->point_dim = 3;
    pb->project = eb_project;
    pb->plus = eb_plus;
}

static size_t eb_ba_bytes(int nv, int np, int no, mvg_ba_solver solver)
{
    mvg_ba_problem pb;
    eb_size_problem(&pb, nv, np);
    return mvg__recon_ba_workspace(&pb, no, solver);
}

/* the covariance's solver options: the dense reduction after a dense (or
 * CHOLMOD) bundle, matrix-free CG after a CG one (mvg_ba_shared_covariance
 * takes CHOLMOD as CG; the dense reduced matrix here is 5 + 6 n_views
 * square, what the dense bundle holds anyway) */
static void eb_cov_options(const mvg_recon_ebundle_options *o, mvg_ba_options *bo)
{
    mvg_ba_options_default(bo);             /* CG to sqrt(eps) / 10 */
    bo->solver = o->solver == MVG_BA_CG ? MVG_BA_CG : MVG_BA_DENSE;
}

/* The allocation plan of mvg_recon_euclidean_ba (and of its size query)
 * for nv views, np points, no observations: the parameters x
 * (5 + 12 nv + 3 np), the bundle's observations, the fixed flags of the
 * cameras and points (nv + np) and of the parameters (5 + 6 nv + 3 np),
 * then room for the bundle adjustment and, with the covariance, for the
 * shared covariance (and the dense bundle's own, mvg_ba_solve_cov) and its
 * 5 x 5 eigen-decomposition, one after another.
 * The bundle's own queries (ba.c) are upper bounds. */
static mvg_status eb_plan(int nv, int np, int no, const mvg_recon_ebundle_options *o,
                          int own_obs, mvg_arena *ws, eb_ctx *c)
{
    size_t nvs = (size_t)nv, nps = (size_t)np;
    mvg_status st;
    c->x = mvg_arena_reals(ws, mvg_size_add(5 + mvg_size_mul(12, nvs), mvg_size_mul(3, nps)));
    /* own_obs 0: the caller's list is converted in place
     * (mvg__recon_euclidean_ba_inplace) */
    c->bobs = NULL;
    if (own_obs)
        c->bobs = (mvg_ba_obs *)mvg_arena_alloc(ws, mvg_size_mul((size_t)no, sizeof(mvg_ba_obs)));
    c->fcam = (unsigned char *)mvg_arena_alloc(ws, nvs + nps);
    c->fpar = (unsigned char *)mvg_arena_alloc(ws, mvg_size_add(5 + mvg_size_mul(6, nvs),
                                                                mvg_size_mul(3, nps)));
    if (!c->x || (own_obs && !c->bobs) || !c->fcam || !c->fpar) return MVG_ENOMEM;
    c->fpt = c->fcam + nv;
    if ((st = mvg_arena_need(ws, eb_ba_bytes(nv, np, no, o->solver))) != MVG_OK) return st;
    if (o->covariance) {
        mvg_ba_problem pb;
        mvg_ba_options bo;
        eb_size_problem(&pb, nv, np);
        eb_cov_options(o, &bo);
        if ((st = mvg_arena_need(ws, mvg_ba_shared_covariance_workspace(&pb, no, &bo))) !=
                MVG_OK ||
            (o->solver != MVG_BA_CG &&         /* eb_solve's mvg_ba_solve_cov */
             (st = mvg_arena_need(ws, mvg_ba_solve_cov_workspace(&pb, no, &bo))) != MVG_OK) ||
            (st = mvg_arena_need(ws, mvg_eig_workspace(5))) != MVG_OK)
            return st;
    }
    return MVG_OK;
}

static size_t eb_workspace(const mvg_tracks *t, const mvg_recon_ebundle_options *o, int own_obs)
{
    mvg_recon_ebundle_options od;
    mvg_arena a;
    eb_ctx c;
    if (!o) {
        mvg_recon_ebundle_options_default(&od);
        o = &od;
    }
    if (!mvg__recon_solver_ok(o->solver)) return MVG_WS_INVALID;
    if (!t || t->n_views < 1 || t->n_tracks < 0 || t->n_obs < 0 || (t->n_obs && !t->obs))
        return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, eb_plan(t->n_views, t->n_tracks, t->n_obs, o, own_obs, &a, &c));
}

size_t mvg_recon_euclidean_ba_workspace(const mvg_tracks *t,
                                        const mvg_recon_ebundle_options *o)
{
    return eb_workspace(t, o, 1);
}

size_t mvg__recon_euclidean_ba_inplace_workspace(const mvg_tracks *t,
                                                 const mvg_recon_ebundle_options *o)
{
    return eb_workspace(t, o, 0);
}

/* K's standard deviations, the least eigenvalue of the free parameters'
 * correlation matrix and its direction into rep, from the covariance cov
 * of the free shared parameters (ns x ns at a stride of 5, in the order of
 * sfree).  Out of line (as eb_covariance): their tables (~1.1 KB on M7)
 * are not in eb_run's frame, which is under the bundle's whole chain, the
 * stack's deepest (issue 22, session 10). */
static __attribute__((noinline)) void eb_cov_report(const eb_ctx *c, const mvg_real cov[25], const int sfree[5], int ns,
                          mvg_real T0, mvg_recon_ebundle_report *rep, mvg_arena *ws)
{
    mvg_real q[5], sdq[5], corr[25], w5[5], V5[25];
    int k, u;
    /* map q = (a, s, p_u, k_v, p_v) standard deviations to
     * (k_u, s, p_u, k_v, p_v) in the input's units: k_u = a k_v, first
     * order; normalized units / T0 */
    for (k = 0; k < 5; k++) {
        int i = sfree[k];
        sdq[k] = i >= 0 ? MVG_M(sqrt)(MVG_M(fabs)(cov[5 * i + i])) : 0;
    }
    for (k = 0; k < 5; k++) q[k] = c->x[k];
    {
        mvg_real va = sfree[0] >= 0 ? cov[5 * sfree[0] + sfree[0]] : 0;
        mvg_real vk = sfree[3] >= 0 ? cov[5 * sfree[3] + sfree[3]] : 0;
        mvg_real cak = sfree[0] >= 0 && sfree[3] >= 0 ? cov[5 * sfree[0] + sfree[3]] : 0;
        mvg_real vku = q[3] * q[3] * va + q[0] * q[0] * vk + 2 * q[0] * q[3] * cak;
        rep->k_sd[0] = MVG_M(sqrt)(MVG_M(fabs)(vku)) / T0;
    }
    rep->k_sd[1] = sdq[1] / T0;
    rep->k_sd[2] = sdq[2] / T0;
    rep->k_sd[3] = sdq[3] / T0;
    rep->k_sd[4] = sdq[4] / T0;
    /* correlation of the free parameters: its least eigenvalue and
     * direction name what the data leave undetermined */
    for (u = 0; u < ns; u++)
        for (k = 0; k < ns; k++) {
            mvg_real d = MVG_M(sqrt)(cov[5 * u + u] * cov[5 * k + k]);
            corr[ns * u + k] = d > 0 ? cov[5 * u + k] / d : (u == k ? 1 : 0);
        }
    rep->k_corr_min_eig = 1;
    for (k = 0; k < 5; k++) rep->k_weak_dir[k] = 0;
    if (ns > 0 && mvg_eig_jacobi(ns, corr, ns, w5, V5, ns, NULL, ws) == MVG_OK) {
        rep->k_corr_min_eig = w5[0];
        for (k = 0; k < 5; k++)
            if (sfree[k] >= 0) rep->k_weak_dir[k] = V5[ns * sfree[k]];
    }
    rep->cov_ok = 1;
}

/* The same from the bundle's own problem: cov1 (non-NULL) the bundle's
 * covariance for sigma^2 1 from the factorization its last solve left
 * (mvg_ba_solve_cov, the dense solver), else mvg_ba_shared_covariance (the
 * undamped reduced system, dense or by five CG solves, eb_cov_options). */
static __attribute__((noinline)) mvg_status eb_covariance(const eb_ctx *c,
                                                         const mvg_ba_problem *pb,
                                                         const mvg_recon_ebundle_options *o,
                                                         mvg_real T0, mvg_real sigma2,
                                                         const mvg_real *cov1,
                                                         mvg_recon_ebundle_report *rep,
                                                         mvg_arena *ws)
{
    mvg_ba_options bo;
    mvg_real cov[25];
    int sfree[5], ns = 0, k, u;
    mvg_status st = MVG_OK;
    for (k = 0; k < 5; k++) sfree[k] = c->fpar[k] ? -1 : ns++;
    eb_cov_options(o, &bo);
    if (cov1)                       /* the bundle's own (mvg_ba_solve_cov), sigma^2 1 */
        for (u = 0; u < 25; u++) cov[u] = sigma2 * cov1[u];
    else
        st = mvg_ba_shared_covariance(pb, &bo, c->x, sigma2, cov, ws);
    if (st != MVG_OK) return st;
    /* the free parameters' block compacted where it is (ns x ns at a
     * stride of 5): entry (u, k) moves to (sfree[u], sfree[k]), never
     * past where it was, and in row-major order no entry is written
     * before it has been read; then the rest cleared */
    for (u = 0; u < 5; u++)
        for (k = 0; k < 5; k++)
            if (sfree[u] >= 0 && sfree[k] >= 0) cov[5 * sfree[u] + sfree[k]] = cov[5 * u + k];
    for (u = 0; u < 5; u++)
        for (k = 0; k < 5; k++)
            if (u >= ns || k >= ns) cov[5 * u + k] = 0;
    eb_cov_report(c, cov, sfree, ns, T0, rep, ws);
    return MVG_OK;
}

/* The arguments of eb_run past the NULL checks, o resolved: MVG_OK or
 * MVG_EINVAL (options, sizes, K, an observation out of range or
 * non-finite). */
static mvg_status eb_check(const mvg_tracks *t, const mvg_recon_ebundle_options *o,
                           const mvg_euclidean *io)
{
    int k;
    if (o->max_iter < 0 ||
        (o->flags & ~(MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PP)) ||
        !mvg__recon_solver_ok(o->solver) ||
        ((o->flags & MVG_RECON_FIXED_PP) && !mvg_all_finite(o->pp, 2)))
        return MVG_EINVAL;
    if (t->n_views != io->n_views || t->n_tracks != io->n_points || t->n_obs < 0 ||
        (t->n_obs > 0 && !t->obs) || t->n_views < 1)
        return MVG_EINVAL;
    if (!mvg_all_finite(io->K, 9) || !(io->K[0] > 0) || !(io->K[4] > 0)) return MVG_EINVAL;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *ob = &t->obs[k];
        if (ob->view < 0 || ob->view >= t->n_views || ob->track < 0 || ob->track >= t->n_tracks ||
            !isfinite(ob->x) || !isfinite(ob->y))
            return MVG_EINVAL;
    }
    return MVG_OK;
}

/* c->ref from io: the first usable view with R = I, t = 0 (from
 * mvg_recon_upgrade), else the first usable view (c->vok set). */
static void eb_pick_ref(eb_ctx *c, const mvg_euclidean *io)
{
    int k;
    c->ref = -1;
    for (k = 0; k < c->nv && c->ref < 0; k++) {
        const mvg_real *R = io->R + 9 * k, *tt = io->t + 3 * k;
        if (c->vok && !c->vok[k]) continue;
        if (R[0] == 1 && R[4] == 1 && R[8] == 1 && R[1] == 0 && R[2] == 0 && R[3] == 0 &&
            R[5] == 0 && R[6] == 0 && R[7] == 0 && tt[0] == 0 && tt[1] == 0 && tt[2] == 0)
            c->ref = k;
    }
    if (c->ref < 0)
        for (k = 0; k < c->nv && c->ref < 0; k++)
            if (!c->vok || c->vok[k]) c->ref = k;
}

/* The start c->x from io in normalized coordinates (T the normalization,
 * out Kn = T K): the shared block (the flags' fixed values), the cameras
 * (an unusable view as R = I, t = 0) and points (an unusable or non-finite
 * one as 0); c->fcam (unusable or the reference) and c->fpt. */
static void eb_load(eb_ctx *c, const mvg_recon_ebundle_options *o, const mvg_euclidean *io,
                    const mvg_real T[9], mvg_real Kn[9])
{
    int k, j;
    mvg_mul3(T, io->K, Kn);
    eb_q_from_k(Kn, c->x);
    if (o->flags & MVG_RECON_SQUARE_PIXELS) c->x[0] = 1;
    if (o->flags & MVG_RECON_ZERO_SKEW) c->x[1] = 0;
    /* a held coordinate of the principal point in normalized coordinates,
     * its row of T (p_u, p_v, 1); only the held one is set, the other
     * starts where the start's K has it */
    if (o->flags & MVG_RECON_FIXED_PU) c->x[2] = T[0] * o->pp[0] + T[1] * o->pp[1] + T[2];
    if (o->flags & MVG_RECON_FIXED_PV) c->x[4] = T[3] * o->pp[0] + T[4] * o->pp[1] + T[5];
    for (k = 0; k < c->nv; k++) {
        int ok = !c->vok || c->vok[k];
        for (j = 0; j < 9; j++) c->x[5 + 12 * k + j] = ok ? io->R[9 * k + j] : (j % 4 == 0);
        for (j = 0; j < 3; j++) c->x[5 + 12 * k + 9 + j] = ok ? io->t[3 * k + j] : 0;
        c->fcam[k] = (unsigned char)(!ok || k == c->ref);
    }
    for (j = 0; j < c->np; j++) {
        int ok = !c->pok || c->pok[j];
        if (ok && !mvg_all_finite(io->X + 3 * j, 3)) ok = 0;
        for (k = 0; k < 3; k++) c->x[5 + 12 * c->nv + 3 * j + k] = ok ? io->X[3 * j + k] : 0;
        c->fpt[j] = (unsigned char)!ok;
    }
}

/* The scene in c->x scaled by 2^-e so the RMS point distance from the
 * reference camera is in [0.5, 1) (exact; undone on output): the normal
 * equations and the covariance would otherwise depend on the frame's
 * arbitrary scale, and in float fail for a far-off one.  Returns e. */
static int eb_rescale(eb_ctx *c)
{
    mvg_real ss = 0;
    int cntp = 0, escale = 0, j, k;
    for (j = 0; j < c->np; j++)
        if (!c->fpt[j]) {
            const mvg_real *X = c->x + 5 + 12 * c->nv + 3 * j;
            ss += X[0] * X[0] + X[1] * X[1] + X[2] * X[2];
            cntp++;
        }
    if (cntp > 0 && ss > 0 && mvg_all_finite(&ss, 1))
        (void)mvg_frexp(MVG_M(sqrt)(ss / (mvg_real)cntp), &escale);
    for (k = 0; k < c->nv; k++)
        for (j = 0; j < 3; j++) c->x[5 + 12 * k + 9 + j] = mvg_ldexp(c->x[5 + 12 * k + 9 + j], -escale);
    for (j = 0; j < 3 * c->np; j++) c->x[5 + 12 * c->nv + j] = mvg_ldexp(c->x[5 + 12 * c->nv + j], -escale);
    return escale;
}

/* The fixed parameters c->fpar: the flags' shared ones and the gauge, the
 * scale by the largest |t| coordinate (c->scale_coord) of the free view
 * farthest from the reference (c->scale_view, -1 if none). */
static void eb_gauge(eb_ctx *c, const mvg_recon_ebundle_options *o)
{
    mvg_real far = -1;
    int k;
    c->scale_view = -1;
    for (k = 0; k < c->nv; k++) {
        const mvg_real *tt = c->x + 5 + 12 * k + 9;
        mvg_real d = tt[0] * tt[0] + tt[1] * tt[1] + tt[2] * tt[2];
        if (c->fcam[k]) continue;
        if (d > far) {
            far = d;
            c->scale_view = k;
        }
    }
    for (k = 0; k < 5 + 6 * c->nv + 3 * c->np; k++) c->fpar[k] = 0;
    if (o->flags & MVG_RECON_SQUARE_PIXELS) c->fpar[0] = 1;
    if (o->flags & MVG_RECON_ZERO_SKEW) c->fpar[1] = 1;
    if (o->flags & MVG_RECON_FIXED_PU) c->fpar[2] = 1;
    if (o->flags & MVG_RECON_FIXED_PV) c->fpar[4] = 1;
    if (c->scale_view >= 0) {
        const mvg_real *tt = c->x + 5 + 12 * c->scale_view + 9;
        int m = 0;
        for (k = 1; k < 3; k++)
            if (MVG_M(fabs)(tt[k]) > MVG_M(fabs)(tt[m])) m = k;
        c->scale_coord = m;
        c->fpar[5 + 6 * c->scale_view + 3 + m] = 1;
    }
}

/* The first no records of c->bobs compacted in place to those of free
 * points in free views or the reference; returns their number (the map
 * mode: the number of those, nothing moved). */
static int eb_compact(eb_ctx *c, int no)
{
    int k, n = 0;
    if (!c->bobs) {
        for (k = 0; k < no; k++) n += !eb_left_out(c, k, c->tobs[k].view, c->tobs[k].track);
        return n;
    }
    for (k = 0; k < no; k++) {          /* compact in place (n <= k) */
        const mvg_ba_obs *ob = &c->bobs[k];
        if (c->fcam[ob->cam] && ob->cam != c->ref) continue;
        if (c->fpt[ob->point]) continue;
        c->bobs[n++] = *ob;
    }
    return n;
}

/* The degrees of freedom of the bundle on n observations: 2 n less the
 * free parameters (the gauge's fixed scale coordinate given back). */
static int eb_dof(const eb_ctx *c, int n)
{
    int dof = 2 * n, u;
    for (u = 0; u < 5; u++) dof -= !c->fpar[u];
    for (u = 0; u < c->nv; u++)
        if (!c->fcam[u]) dof -= 6;
    if (c->scale_view >= 0) dof += 1;
    for (u = 0; u < c->np; u++)
        if (!c->fpt[u]) dof -= 3;
    return dof;
}

/* The stop rule of the dense bundle (ba.h, gn_check): a step taken with
 * little damping (lambda <= EB_GN_LAMBDA, Hartley's rule has divided it
 * down from 1e-3 twice) and a gain ratio of at least 1/2 that lowered the
 * cost C = 1/2 sum |r|^2 by at most EB_PEEK sigma^2 (sigma^2 = 2 C / dof,
 * the noise variance the residuals give) is followed by one undamped
 * (Gauss-Newton) solve at the new point.  Near the optimum C(x) - C(x*) =
 * 1/2 |x - x*|^2 in the metric J^T J, and the Gauss-Newton model's
 * decrease is that distance: when it is at most EB_TAU sigma^2 (the point
 * within sqrt(2 EB_TAU) ~ 1.4e-4 standard deviations of the optimum, the
 * covariance J^T J / sigma^2 its inverse) and the step at most EB_GN_XTOL
 * |x|, the bundle stops there: below what the printed figures show even
 * for the least determined parameters (a k_u of 647 +- 46 px printed to
 * 0.01 px is 2e-4 standard deviations), and the reduced matrix just
 * factored is the undamped one at the answer, which gives the covariance
 * without a pass of its own (mvg_ba_solve_cov).  When the test fails the
 * solve is not taken as a step and the bundle goes on exactly as without
 * it: its path (the slow descents among the calibration ladder's models
 * included, which stop at the iteration limit) is the old one, step for
 * step.  The 15 x 50 scene's fourth step lowered C by 4e-6 sigma^2 and
 * its fifth by 0: the check after the fourth ends it, a solve and the
 * covariance's pass less (docs/bench/pipeline.md, "Stage 6, session 9"). */
#define EB_TAU MVG_R(1e-8)
#define EB_PEEK MVG_R(1e-3)
#define EB_GN_LAMBDA MVG_R(1e-5)
#define EB_GN_XTOL MVG_R(1e-6)

/* The bundle of pb from x (in place) with o's solver and limit, dof its
 * degrees of freedom (eb_dof; the stop rule); out br.  The status of the
 * last mvg_ba_solve (MVG_OK for max_iter 0). */
static mvg_status eb_solve(const mvg_ba_problem *pb, const mvg_recon_ebundle_options *o,
                           int dof, mvg_real *x, mvg_ba_report *br, mvg_real cov1[25],
                           int *cov_ok, mvg_arena *ws)
{
    mvg_ba_options bo;
    mvg_status st;
    mvg_ba_options_default(&bo);
    bo.solver = o->solver;
    bo.cg_tol = MVG_R(1e-3);   /* MVG_BA_CG: inexact LM steps; the same results as the
                                  dense solve on the 100-scene sweep (footprint.md) */
    bo.max_iter = o->max_iter;
    bo.ftol = MVG_R(1e-12);
    bo.xtol = MVG_R(1e-12);
    /* a trial point with its Jacobian (ba.h): stage 6's steps are nearly
     * all taken (none rejected on 15 x 50), so each saves a pass */
    bo.trial_jacobian = 1;
    /* the dense solver's noise-tied stop (EB_TAU; MVG_BA_AUTO where it
     * picks the dense solver, ba.c tells); none without degrees of freedom
     * (as many unknowns as measurements: no noise to compare with) */
    if (dof > 0 && o->solver != MVG_BA_CG) {
        bo.gn_check = 1;
        bo.gn_ftol = 2 * EB_TAU / (mvg_real)dof;
        bo.gn_peek = 2 * EB_PEEK / (mvg_real)dof;
        bo.gn_lambda = EB_GN_LAMBDA;
        bo.gn_xtol = EB_GN_XTOL;
    }
    st = MVG_OK;
    *cov_ok = 0;
    br->iterations = 0;
    /* two-phase damping: Hartley's x10 / /10 rule (§4.2) for the first
     * EB_PHASE1 steps (it converges there on well-determined scenes, in
     * fewer solves than the gain ratio), then, only when it has not, the
     * gain-ratio rule (ba.h, MVG_BA_DAMP_GAIN_RATIO) from the point and
     * lambda reached: Hartley's rule oscillates between a rejected and an
     * accepted lambda on slow descents and stops at the limit
     * (docs/bench/recon.md, "stage 6's iteration limit") */
    if (o->max_iter > 0) {
        enum { EB_PHASE1 = 10 };
        int it1;
        bo.max_iter = o->max_iter < EB_PHASE1 ? o->max_iter : EB_PHASE1;
        st = o->covariance && bo.gn_check ? mvg_ba_solve_cov(pb, &bo, x, br, cov1, cov_ok, ws)
                                           : mvg_ba_solve(pb, &bo, x, br, ws);
        it1 = br->iterations;
        if (st == MVG_ENOCONV && br->termination == MVG_BA_MAX_ITER && o->max_iter > EB_PHASE1) {
            bo.damping = MVG_BA_DAMP_GAIN_RATIO;
            bo.gn_check = 0;    /* a slow descent: to rounding, as before (EB_TAU) */
            bo.gn_ftol = 0;
            *cov_ok = 0;
            if (br->lambda > 0 && isfinite(br->lambda)) bo.lambda0 = br->lambda;
            bo.max_iter = o->max_iter - EB_PHASE1;
            st = mvg_ba_solve(pb, &bo, x, br, ws);
            br->iterations += it1;
        }
    }
    return st;
}

/* r->sigma from r->rms_after (n observations, T0 the normalization's
 * scale) and the degrees of freedom, then the covariance of K
 * (eb_covariance; r->cov_ok 0 when it fails).  MVG_OK, or MVG_ENOMEM. */
static mvg_status eb_sigma(const eb_ctx *c, const mvg_ba_problem *pb,
                           const mvg_recon_ebundle_options *o, int n, mvg_real T0,
                           const mvg_real *cov1, mvg_recon_ebundle_report *r, mvg_arena *ws)
{
    int dof = eb_dof(c, n);
    mvg_real ss = 0;
    mvg_status st;
    ss = r->rms_after * T0;
    ss = ss * ss * (mvg_real)n;          /* sum of squares, normalized units */
    r->sigma = dof > 0 ? MVG_M(sqrt)(ss / (mvg_real)dof) / T0 : 0;
    if (dof > 0) {
        st = eb_covariance(c, pb, o, T0, ss / (mvg_real)dof, cov1, r, ws);
        if (st == MVG_ENOMEM) return st;
        if (st != MVG_OK) r->cov_ok = 0;
    }
    return MVG_OK;
}

/* Back into io: K = T^-1 K_n (Ti = T^-1), the usable views' R and t and
 * the free points, the scale 2^escale undone. */
static void eb_store(const eb_ctx *c, const mvg_real Ti[9], int escale, mvg_euclidean *io)
{
    mvg_real Kn[9];
    int k, j;
    eb_k_from_q(c->x, Kn);
    mvg_mul3(Ti, Kn, io->K);
    io->K[3] = io->K[6] = io->K[7] = 0;
    io->K[8] = 1;
    for (k = 0; k < c->nv; k++) {
        if (c->vok && !c->vok[k]) continue;
        for (j = 0; j < 9; j++) io->R[9 * k + j] = c->x[5 + 12 * k + j];
        for (j = 0; j < 3; j++) io->t[3 * k + j] = mvg_ldexp(c->x[5 + 12 * k + 9 + j], escale);
    }
    for (j = 0; j < c->np; j++)
        if (!c->fpt[j])
            for (k = 0; k < 3; k++) io->X[3 * j + k] = mvg_ldexp(c->x[5 + 12 * c->nv + 3 * j + k], escale);
}

/* The map mode's T: Hartley's normalization of the observations of t with
 * sel[k] (NULL: all), the arithmetic of mvg_normalize_2d (its centroid and
 * mean distance, src/geom/normalize.c, term by term in the same order) on
 * them, so T is the bits mvg__recon_normalize_obs gives on their filtered
 * list.  MVG_OK, or MVG_EDEGENERATE (none, or all coincide). */
static mvg_status eb_normalize_sel(const mvg_tracks *t, const unsigned char *sel, mvg_real T[9])
{
    mvg_real c0 = 0, c1 = 0, md = 0, big = 0, s;
    int k, n = 0;
    for (k = 0; k < t->n_obs; k++) {
        if (sel && !sel[k]) continue;
        c0 += t->obs[k].x;
        big = MVG_M(fmax)(big, MVG_M(fabs)(t->obs[k].x));
        c1 += t->obs[k].y;
        big = MVG_M(fmax)(big, MVG_M(fabs)(t->obs[k].y));
        n++;
    }
    if (n == 0) return MVG_EDEGENERATE;
    c0 /= (mvg_real)n;
    c1 /= (mvg_real)n;
    for (k = 0; k < t->n_obs; k++) {
        mvg_real q = 0, e;
        if (sel && !sel[k]) continue;
        e = t->obs[k].x - c0;
        q += e * e;
        e = t->obs[k].y - c1;
        q += e * e;
        md += MVG_M(sqrt)(q);
    }
    md /= (mvg_real)n;
    if (!(md > 4 * MVG_EPS * big) || !(md > MVG_REAL_MIN)) return MVG_EDEGENERATE;
    s = MVG_M(sqrt)(MVG_R(2.0)) / md;
    T[0] = s; T[1] = 0; T[2] = -s * c0;
    T[3] = 0; T[4] = s; T[5] = -s * c1;
    T[6] = 0; T[7] = 0; T[8] = 1;
    return MVG_OK;
}

/* mvg_recon_euclidean_ba; own_obs 1: an own normalized copy of the list;
 * 0: the bundle's list is t->obs itself, converted in place
 * (mvg__recon_euclidean_ba_inplace); EB_MAP: t->obs read as it is through
 * the normalization with the verdicts sel (mvg__recon_euclidean_ba_sel) */
#define EB_MAP 2
static mvg_status eb_run(const mvg_tracks *t, const unsigned char *sel,
                         const mvg_recon_ebundle_options *o,
                         mvg_euclidean *io, mvg_recon_ebundle_report *rep, int own_obs,
                         mvg_arena *ws)
{
    mvg_recon_ebundle_options od;
    mvg_recon_ebundle_report r;
    mvg_ba_problem pb;
    mvg_ba_report br;
    eb_ctx c;
    mvg_real T[9], Ti[9], Kn[9], cov1[25];
    int k, n, nvo = 0, escale, cov_ok = 0;
    size_t mark;
    mvg_status st;

    if (!t || !io || !ws || !io->R || !io->t || (t->n_tracks > 0 && !io->X)) return MVG_EINVAL;
    if (!o) {
        mvg_recon_ebundle_options_default(&od);
        o = &od;
    }
    if ((st = eb_check(t, o, io)) != MVG_OK) return st;
    memset(&c, 0, sizeof c);
    memset(&r, 0, sizeof r);
    mark = mvg_arena_mark(ws);
    if ((st = eb_plan(t->n_views, t->n_tracks, t->n_obs, o, own_obs == 1, ws, &c)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* the same bytes at the same offsets (checked at compile time): each
     * record of t->obs becomes its mvg_ba_obs where it lies (read before
     * written, mvg__recon_normalize_obs) */
    if (!own_obs) c.bobs = (mvg_ba_obs *)(void *)t->obs;
    if (own_obs == EB_MAP) {
        c.tobs = t->obs;
        c.sel = sel;
        c.T = T;
    }
    c.no = t->n_obs;
    c.nv = t->n_views;
    c.np = t->n_tracks;
    c.vok = io->view_ok;
    c.pok = io->point_ok;
    for (k = 0; k < c.nv; k++)
        if (!c.vok || c.vok[k]) {
            if (!mvg_all_finite(io->R + 9 * k, 9) || !mvg_all_finite(io->t + 3 * k, 3)) {
                mvg_arena_reset(ws, mark);
                return MVG_EINVAL;
            }
            nvo++;
        }
    if (nvo < 2) {
        mvg_arena_reset(ws, mark);
        return MVG_EDEGENERATE;
    }
    eb_pick_ref(&c, io);

    /* normalized image coordinates: x_n = T x, K_n = T K, in the bundle's
     * observation list (all observations here, compacted below) */
    st = own_obs == EB_MAP ? eb_normalize_sel(t, sel, T) : mvg__recon_normalize_obs(t, c.bobs, T);
    if (st != MVG_OK || mvg_normalize_inverse_2d(T, Ti) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st == MVG_OK ? MVG_EDEGENERATE : st;
    }
    eb_load(&c, o, io, T, Kn);
    escale = eb_rescale(&c);
    eb_gauge(&c, o);
    n = eb_compact(&c, t->n_obs);
    r.n_obs_used = n;
    r.scale_view = c.scale_view;
    r.rms_before = eb_rms(&c, n) / T[0];
    eb_problem(&c, n, &pb);
    st = eb_solve(&pb, o, eb_dof(&c, n), c.x, &br, cov1, &cov_ok, ws);
    r.ba_status = st;
    r.iterations = br.iterations;
    if (st != MVG_OK && st != MVG_ENOCONV) {
        mvg_arena_reset(ws, mark);
        if (rep) *rep = r;
        return st;
    }
    r.rms_after = eb_rms(&c, n) / T[0];
    if (o->covariance && n > 0 &&
        eb_sigma(&c, &pb, o, n, T[0], cov_ok ? cov1 : NULL, &r, ws) == MVG_ENOMEM) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    eb_store(&c, Ti, escale, io);
    mvg_arena_reset(ws, mark);
    if (rep) *rep = r;
    return MVG_OK;
}

mvg_status mvg_recon_euclidean_ba(const mvg_tracks *t, const mvg_recon_ebundle_options *o,
                                  mvg_euclidean *io, mvg_recon_ebundle_report *rep,
                                  mvg_arena *ws)
{
    return eb_run(t, NULL, o, io, rep, 1, ws);
}

mvg_status mvg__recon_euclidean_ba_inplace(mvg_tracks *t, const mvg_recon_ebundle_options *o,
                                           mvg_euclidean *io, mvg_recon_ebundle_report *rep,
                                           mvg_arena *ws)
{
    typedef char same_layout[sizeof(mvg_obs) == sizeof(mvg_ba_obs) &&
                                     offsetof(mvg_obs, view) == offsetof(mvg_ba_obs, cam) &&
                                     offsetof(mvg_obs, track) == offsetof(mvg_ba_obs, point) &&
                                     offsetof(mvg_obs, x) == offsetof(mvg_ba_obs, x) &&
                                     offsetof(mvg_obs, y) == offsetof(mvg_ba_obs, x) + sizeof(mvg_real)
                                 ? 1 : -1];
    (void)sizeof(same_layout);
    return eb_run(t, NULL, o, io, rep, 0, ws);
}

mvg_status mvg__recon_euclidean_ba_sel(const mvg_tracks *t, const unsigned char *sel,
                                       const mvg_recon_ebundle_options *o, mvg_euclidean *io,
                                       mvg_recon_ebundle_report *rep, mvg_arena *ws)
{
    /* the caller's records read as the solver's (pb->obs): the layout
     * checked above */
    return eb_run(t, sel, o, io, rep, EB_MAP, ws);
}

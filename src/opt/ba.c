/* src/opt/ba.c - block-sparse Levenberg-Marquardt bundle adjustment:
 * validation, workspace, cost, the LM loop (Hartley §4.2), normal
 * equations, Schur complement over point blocks and back-substitution
 * (Hartley §4.4), dense reduced-system solve. */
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

static int ba_finite(mvg_real v) { return v - v == 0; }

static int ba_options_ok(const mvg_ba_options *o)
{
    /* each v[i] finite and >= lo[i] (i < 5) or > lo[i] */
    const mvg_real v[10] = {o->ftol, o->xtol, o->gtol, o->cg_tol, o->lambda_max,
                            o->lambda0, o->min_diag, o->lambda_up, o->lambda_down,
                            o->loss != MVG_BA_LOSS_NONE ? o->loss_scale : 1};
    const mvg_real lo[10] = {0, 0, 0, 0, o->lambda0, 0, 0, 1, 1, 0};
    int i;
    for (i = 0; i < 10; i++)
        if (!ba_finite(v[i]) || !(i < 5 ? v[i] >= lo[i] : v[i] > lo[i])) return 0;
    if (!ba_finite(o->min_gain) || !(o->min_gain >= 0) || !(o->min_gain < 1)) return 0;
    return o->max_iter >= 0 && o->cg_max_iter >= 0 &&
           (unsigned)o->damping <= (unsigned)MVG_BA_DAMP_GAIN_RATIO &&
           (unsigned)o->loss <= (unsigned)MVG_BA_LOSS_CAUCHY &&
           (unsigned)o->solver <= (unsigned)MVG_BA_CG &&
           (o->cg_store_jacobian == 0 || o->cg_store_jacobian == 1);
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

/* Upper factor U of a 2x2 weight (U^T U = W): u[0] = U00, u[1] = U01,
 * u[2] = U11.  0 if W is not symmetric positive definite. */
static int ba_weight_factor(const mvg_real *w, mvg_real u[3])
{
    mvg_real a = w[0], b = w[1], c = w[3], r;
    if (!(a > 0) || b != w[2] || !ba_finite(a) || !ba_finite(b) || !ba_finite(c))
        return 0;
    u[0] = MVG_M(sqrt)(a);
    u[1] = b / u[0];
    r = c - u[1] * u[1];
    if (!(r > MVG_EPS * c)) return 0;
    u[2] = MVG_M(sqrt)(r);
    return 1;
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
    for (k = 0; scan && k < d->N; k++) {
        const mvg_ba_obs *ob = &pb->obs[k];
        mvg_real u[3];
        if (ob->cam < 0 || ob->cam >= d->C || ob->point < 0 || ob->point >= d->P)
            return MVG_EINVAL;
        if (!ba_finite(ob->x[0]) || !ba_finite(ob->x[1])) return MVG_EINVAL;
        if (pb->weights && !ba_weight_factor(pb->weights + 4 * (size_t)k, u))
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

/* Everything mvg_ba_solve takes from the arena, in allocation order.
 * Every solver runs the same point passes (one point at a time: its
 * observations' rows, its block C*_p and its inverse, used at once), so no
 * per-point or camera-side normal-equation blocks are kept.  MVG_BA_CG
 * without cg_store_jacobian holds one point's observations (bc of them)
 * in e/Js/Jc/Jp, and the factored block-Jacobi preconditioner in R. */
typedef struct ba_work {
    mvg_real *xc, *xt;       /* current and trial point (nx)               */
    mvg_real *delta;         /* tangent step (nt)                           */
    mvg_real *e;             /* whitened, loss-scaled residuals (2N)        */
    mvg_real *Js, *Jc, *Jp;  /* Jacobian blocks per observation             */
    mvg_real *T;             /* 2 x max(ct, st) scratch                     */
    mvg_real *rhs;           /* reduced right-hand side (nr)                */
    mvg_real *R;             /* dense reduced matrix, lower triangle packed
                                by rows (nr (nr + 1) / 2), or NULL; CG:
                                the diagonal blocks, packed, one after the
                                other                                       */
    mvg_real *scale;         /* Jacobi scaling of R (nr), or NULL           */
    mvg_real *Ws, *Ys;       /* per-point shared coupling (st x pt)        */
    mvg_real *dA;            /* diag of J_a^T J_a (nr)                      */
    mvg_real *Vp;            /* stored Jacobian: each point's C*_p^-1 (pt x
                                pt) from ba_prepare, for ba_cg_apply and
                                ba_backsub                                  */
    mvg_real *cp, *cq;       /* CG: direction; A p / z                      */
    const int *pt_ptr, *pt_obs; /* observations grouped by point (CSR): the
                                problem's, or built in the arena            */
    unsigned char *fr;       /* [nt] 1 = tangent coordinate is not fixed    */
    mvg_real *cw;            /* dense: the blocked Cholesky's panel scratch
                                (mvg_chol_packed_scratch(nr), 0 when small) */
} ba_work;

/* Packed lower triangle of an n x n block. */
static size_t ba_tri(size_t n) { return n * (n + 1) / 2; }

/* 1 if the solver keeps every observation's Jacobian rows (the dense and
 * CHOLMOD reductions, CG with cg_store_jacobian). */
static int ba_stored(const mvg_ba_options *o)
{
    return o->solver != MVG_BA_CG || o->cg_store_jacobian;
}

/* The arrays of ba_work in allocation order: where each pointer is and
 * its element size; ba_counts gives the element counts in the same order. */
#define BA_NREQ 21
#define BA_W(f) (unsigned short)offsetof(ba_work, f)
static const unsigned short ba_req_off[BA_NREQ] = {
    BA_W(xc), BA_W(xt), BA_W(delta), BA_W(e), BA_W(Js), BA_W(Jc), BA_W(Jp), BA_W(T),
    BA_W(rhs), BA_W(R), BA_W(scale), BA_W(Ws), BA_W(Ys), BA_W(dA), BA_W(Vp), BA_W(cp),
    BA_W(cq), BA_W(pt_ptr), BA_W(pt_obs), BA_W(fr), BA_W(cw)
};
#undef BA_W
static const unsigned char ba_req_elem[BA_NREQ] = {
    sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real),
    sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real),
    sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real),
    sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real), sizeof(mvg_real),
    sizeof(mvg_real), sizeof(int), sizeof(int), 1, sizeof(mvg_real)
};

static void ba_counts(const mvg__ba_dims *d, const mvg_ba_options *o, size_t *q)
{
    size_t N = (size_t)d->N, P = (size_t)d->P, C = (size_t)d->C;
    size_t st = (size_t)d->st, ct = (size_t)d->ct, pt = (size_t)d->pt;
    size_t nr = (size_t)d->nr;
    int dense = o->solver == MVG_BA_DENSE, cg = o->solver == MVG_BA_CG;
    size_t nj = ba_stored(o) ? N : (size_t)d->bc;   /* Jacobian rows held */
    size_t ncg = cg ? nr : 0;
    q[0] = o->solver == MVG_BA_CHOLMOD ? d->nx : 0;  /* xc; else the caller's x */
    q[1] = d->nx;
    q[2] = d->nt;
    q[3] = mvg_size_mul(2, nj);
    q[4] = mvg_size_mul(2 * st, nj);
    q[5] = mvg_size_mul(2 * ct, nj);
    q[6] = mvg_size_mul(2 * pt, nj);
    q[7] = 2 * (ct > st ? ct : st);
    q[8] = nr;
    q[9] = dense ? mvg_size_mul(nr, nr + 1) / 2
         : cg ? mvg_size_add(ba_tri(st), mvg_size_mul(C, ba_tri(ct))) : 0;
    q[10] = dense || cg ? nr : 0;
    q[11] = q[12] = st * pt;
    q[13] = nr;
    q[14] = ba_stored(o) ? mvg_size_mul(P, pt * pt) : 0;
    q[15] = q[16] = ncg;
    q[17] = d->hg ? 0 : mvg_size_add(P, 1);
    q[18] = d->hg ? 0 : N;
    q[19] = d->nt;
    q[20] = dense ? mvg_chol_packed_scratch(d->nr) : 0;
}

static size_t ba_ws_size(const mvg__ba_dims *d, const mvg_ba_options *o)
{
    size_t q[BA_NREQ], total = 0;
    int i;
    ba_counts(d, o, q);
    for (i = 0; i < BA_NREQ; i++)
        total = mvg_size_add(total, mvg_ws_bytes(mvg_size_mul(q[i], ba_req_elem[i])));
    return total;
}

size_t mvg_ba_workspace(const mvg_ba_problem *pb, const mvg_ba_options *o)
{
    mvg_ba_options def;
    mvg__ba_dims d;
    if (!o) { mvg_ba_options_default(&def); o = &def; }
    if (ba_check(pb, o, &d, 1) != MVG_OK) return 0;
    return ba_ws_size(&d, o);
}

size_t mvg_ba_workspace_bound(const mvg_ba_problem *pb, int n_obs, const mvg_ba_options *o)
{
    mvg_ba_options def;
    mvg_ba_problem q;
    mvg__ba_dims d;
    if (!pb || n_obs < 0) return 0;
    if (!o) { mvg_ba_options_default(&def); o = &def; }
    q = *pb;
    q.n_obs = n_obs;
    return ba_check(&q, o, &d, 0) == MVG_OK ? ba_ws_size(&d, o) : 0;
}

static int ba_alloc(mvg_arena *a, const mvg__ba_dims *d, const mvg_ba_options *o,
                    ba_work *w)
{
    size_t q[BA_NREQ];
    int i;
    ba_counts(d, o, q);
    for (i = 0; i < BA_NREQ; i++) {
        size_t b = mvg_size_mul(q[i], ba_req_elem[i]);
        void *p = b == SIZE_MAX ? NULL : mvg_arena_alloc(a, b);
        if (!p) return 0;
        *(void **)(void *)((char *)w + ba_req_off[i]) = p;
    }
    return 1;
}

/* ------------------------------------------------------------ evaluation */

typedef struct ba_ctx {
    const mvg_ba_problem *pb;
    const mvg_ba_options *o;
    mvg__ba_dims d;
    ba_work w;
    mvg__ba_sparse *sp;
    mvg_ba_report rep;
    int stored;              /* ba_stored(o) */
    int full;                /* the whole reduced matrix is formed (dense,
                                CHOLMOD), not only its diagonal blocks (CG) */
    mvg_real model;          /* decrease of the Gauss-Newton model by the
                                last step, L(0) - L(delta) (ba_backsub)     */
} ba_ctx;

/* Loss rho(s) and its derivative rho'(s) (s = squared whitened norm). */
static mvg_real ba_loss(const mvg_ba_options *o, mvg_real s, mvg_real *drho)
{
    mvg_real a = o->loss_scale, a2 = a * a;
    switch (o->loss) {
    case MVG_BA_LOSS_HUBER:
        if (s <= a2) { *drho = 1; return s; }
        {
            mvg_real r = MVG_M(sqrt)(s);
            *drho = a / r;
            return 2 * a * r - a2;
        }
    case MVG_BA_LOSS_CAUCHY:
        *drho = 1 / (1 + s / a2);
        return a2 * mvg_log1p(s / a2);
    case MVG_BA_LOSS_NONE:
    default:
        *drho = 1;
        return s;
    }
}

static int ba_all_finite(const mvg_real *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!ba_finite(v[i])) return 0;
    return 1;
}

/* Whiten and loss-scale one 2-row Jacobian block in place:
 * J <- sc * U J, then zero the columns of fixed coordinates. */
static void ba_scale_rows(mvg_real *J, int n, const mvg_real *u, mvg_real sc,
                          const unsigned char *fr)
{
    int c;
    for (c = 0; c < n; c++) {
        mvg_real j0 = J[c], j1 = J[n + c];
        if (u) { j0 = u[0] * j0 + u[1] * j1; j1 = u[2] * j1; }
        if (fr && !fr[c]) { j0 = 0; j1 = 0; }
        J[c] = sc * j0;
        J[n + c] = sc * j1;
    }
}

/* Observation k at x: its loss term *rho; with Jc (and Jp, Js when st)
 * non-NULL also the whitened, loss-scaled residual e[2] and Jacobian
 * blocks, fixed columns zeroed (fr: the tangent free mask).  MVG_OK,
 * MVG_ECALLBACK, MVG_ENONFINITE. */
static mvg_status ba_eval_one(const mvg_ba_problem *pb, const mvg_ba_options *o,
                              const mvg__ba_dims *d, const mvg_real *x, int k,
                              const unsigned char *fr, mvg_real *Js, mvg_real *Jc,
                              mvg_real *Jp, mvg_real *e, mvg_real *rho)
{
    const mvg_ba_obs *ob = &pb->obs[k];
    const mvg_real *xcam = x + d->sa;
    const mvg_real *xpt = xcam + (size_t)d->C * d->ca;
    mvg_real pred[2], r0, r1, s, drho, u[3], *up = NULL;
    if (pb->project(pb->user, k, ob->cam, ob->point, d->sa ? x : NULL,
                    xcam + (size_t)ob->cam * d->ca, xpt + (size_t)ob->point * d->pa,
                    pred, Jc ? Js : NULL, Jc, Jc ? Jp : NULL))
        return MVG_ECALLBACK;
    r0 = pred[0] - ob->x[0];
    r1 = pred[1] - ob->x[1];
    if (pb->weights) {
        ba_weight_factor(pb->weights + 4 * (size_t)k, u);   /* checked */
        up = u;
        r0 = u[0] * r0 + u[1] * r1;
        r1 = u[2] * r1;
    }
    s = r0 * r0 + r1 * r1;
    if (!ba_finite(s)) return MVG_ENONFINITE;
    *rho = ba_loss(o, s, &drho);
    if (Jc) {
        mvg_real sc = o->loss == MVG_BA_LOSS_NONE ? 1 : MVG_M(sqrt)(drho);
        if (!ba_all_finite(Jc, 2 * d->ct) || !ba_all_finite(Jp, 2 * d->pt) ||
            (Js && !ba_all_finite(Js, 2 * d->st)))
            return MVG_ENONFINITE;
        if (Js) ba_scale_rows(Js, d->st, up, sc, fr);
        ba_scale_rows(Jc, d->ct, up, sc, fr + d->st + (size_t)ob->cam * d->ct);
        ba_scale_rows(Jp, d->pt, up, sc, fr + d->nr + (size_t)ob->point * d->pt);
        e[0] = sc * r0;
        e[1] = sc * r1;
    }
    return MVG_OK;
}

/* 1 if observation k can change nothing but the cost: its camera and its
 * point are held fixed as wholes and there is no free shared block, so its
 * Jacobian is zero after fixing.  Its Jacobian is neither evaluated nor
 * stored (its rows are left as they are) and every pass skips it - an
 * incremental reconstruction that holds most of the scene fixed pays for
 * the rest only. */
static int ba_inert(const mvg_ba_problem *pb, const mvg__ba_dims *d, int k)
{
    const mvg_ba_obs *ob = &pb->obs[k];
    return pb->fixed_cams && pb->fixed_cams[ob->cam] && pb->fixed_points &&
           pb->fixed_points[ob->point] && (d->st == 0 || pb->fixed_shared);
}

/* Cost at x; with jac (ctx must have its workspace) also the whitened,
 * loss-scaled residuals and Jacobian blocks of every observation (but the
 * inert ones).
 * MVG_OK, MVG_ECALLBACK, MVG_ENONFINITE. */
static mvg_status ba_eval(const mvg_ba_problem *pb, const mvg_ba_options *o,
                          const mvg__ba_dims *d, const mvg_real *x, int jac,
                          ba_work *w, mvg_real *cost)
{
    mvg_real sum = 0, comp = 0;   /* Neumaier-compensated sum: float builds
                                     add 10^4..10^6 terms */
    int k;
    for (k = 0; k < d->N; k++) {
        mvg_real rho, t;
        mvg_status st;
        if (jac && !ba_inert(pb, d, k))
            st = ba_eval_one(pb, o, d, x, k, w->fr,
                             d->st ? w->Js + (size_t)k * 2 * d->st : NULL,
                             w->Jc + (size_t)k * 2 * d->ct, w->Jp + (size_t)k * 2 * d->pt,
                             w->e + 2 * (size_t)k, &rho);
        else
            st = ba_eval_one(pb, o, d, x, k, NULL, NULL, NULL, NULL, NULL, &rho);
        if (st != MVG_OK) return st;
        t = sum + rho;
        comp += MVG_M(fabs)(sum) >= MVG_M(fabs)(rho) ? (sum - t) + rho : (rho - t) + sum;
        sum = t;
    }
    sum += comp;
    if (!ba_finite(sum)) return MVG_ENONFINITE;
    *cost = sum / 2;
    return MVG_OK;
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
    st = ba_eval(pb, o, &d, x, 0, NULL, &c);
    if (st == MVG_OK) *cost = c;
    return st;
}

/* ------------------------------------------------------------ small blocks */

/* Offset of row q of a block whose row 0 is at offset 0: q ldc in a plain
 * row-major block (inc 0); in the packed lower triangle (inc 1) row r is
 * r + 1 long, so a block starting at row r0 has ldc = r0 + 1 and row q
 * starts q ldc + q (q - 1) / 2 further on. */
static size_t ba_row(int q, int ldc, int inc)
{
    return (size_t)q * (size_t)ldc + (size_t)inc * ((size_t)q * (size_t)(q > 0 ? q - 1 : 0) / 2);
}

/* C (m x n) -= A (m x k) B^T (n x k), row-major; C's rows at ba_row(i,
 * ldc, inc); lower: only j <= i (a diagonal block of the reduced matrix,
 * whose upper triangle is never read). */
static void ba_sub_abt(int m, int n, int k, const mvg_real *A, const mvg_real *B,
                       mvg_real *Cm, int ldc, int inc, int lower)
{
    int i, j, l;
    for (i = 0; i < m; i++) {
        const mvg_real *a = A + (size_t)i * k;
        mvg_real *c = Cm + ba_row(i, ldc, inc);
        int nj = lower ? i + 1 : n;
        for (j = 0; j < nj; j++) {
            const mvg_real *b = B + (size_t)j * k;
            mvg_real s = 0;
            for (l = 0; l < k; l++) s += a[l] * b[l];
            c[j] -= s;
        }
    }
}

/* C (m x n) += A^T B for 2-row A (2 x m) and B (2 x n). */
static void ba_add_t2(int m, int n, const mvg_real *A, const mvg_real *B,
                      mvg_real *Cm, int ldc)
{
    int i, j;
    for (i = 0; i < m; i++) {
        mvg_real a0 = A[i], a1 = A[m + i];
        mvg_real *c = Cm + (size_t)i * ldc;
        for (j = 0; j < n; j++) c[j] += a0 * B[j] + a1 * B[n + j];
    }
}

/* C (m x n, rows at ba_row(i, ldc, inc)) -= A^T T for 2-row A (2 x m) and
 * T (2 x n): the rank-2 update at the heart of the Schur complement (every
 * observation has two rows); lower: only j <= i (diagonal blocks).
 * Unrolled by two columns for the compiler's SLP vectoriser. */
static void ba_sub_rank2(int m, int n, const mvg_real *restrict A,
                         const mvg_real *restrict T, mvg_real *restrict Cm, int ldc,
                         int inc, int lower)
{
    const mvg_real *T0 = T, *T1 = T + n;
    int i, j;
    for (i = 0; i < m; i++) {
        mvg_real a0 = A[i], a1 = A[m + i];
        mvg_real *restrict c = Cm + ba_row(i, ldc, inc);
        int nj = lower ? i + 1 : n;
        for (j = 0; j + 1 < nj; j += 2) {
            c[j] -= a0 * T0[j] + a1 * T1[j];
            c[j + 1] -= a0 * T0[j + 1] + a1 * T1[j + 1];
        }
        if (j < nj) c[j] -= a0 * T0[j] + a1 * T1[j];
    }
}

/* g (n) -= A^T e for 2-row A (2 x n). */
static void ba_sub_t2v(int n, const mvg_real *A, const mvg_real *e, mvg_real *g)
{
    int i;
    for (i = 0; i < n; i++) g[i] -= A[i] * e[0] + A[n + i] * e[1];
}

/* Inverse of a small symmetric positive definite n x n block (n <=
 * MVG_BA_MAX_POINT_TAN) by Cholesky: the fixed-size point-block inverse of
 * the Schur complement (Hartley §4.4).  0 if not positive definite. */
static int ba_small_inv(int n, const mvg_real *A, mvg_real *Ainv)
{
    mvg_real L[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN];
    mvg_real maxd = 0, thr;
    int i, j, l, c;
    for (i = 0; i < n; i++)
        if (A[i * n + i] > maxd) maxd = A[i * n + i];
    thr = (mvg_real)n * MVG_EPS * maxd;
    for (j = 0; j < n; j++) {
        mvg_real s = A[j * n + j];
        for (l = 0; l < j; l++) s -= L[j * n + l] * L[j * n + l];
        if (!(s > thr) || !ba_finite(s)) return 0;
        L[j * n + j] = MVG_M(sqrt)(s);
        for (i = j + 1; i < n; i++) {
            mvg_real t = A[i * n + j];
            for (l = 0; l < j; l++) t -= L[i * n + l] * L[j * n + l];
            L[i * n + j] = t / L[j * n + j];
        }
    }
    for (c = 0; c < n; c++) {          /* column c of the inverse */
        mvg_real y[MVG_BA_MAX_POINT_TAN];
        for (i = 0; i < n; i++) {
            mvg_real t = i == c ? 1 : 0;
            for (l = 0; l < i; l++) t -= L[i * n + l] * y[l];
            y[i] = t / L[i * n + i];
        }
        for (i = n - 1; i >= 0; i--) {
            mvg_real t = y[i];
            for (l = i + 1; l < n; l++) t -= L[l * n + i] * y[l];
            y[i] = t / L[i * n + i];
        }
        for (i = 0; i < n; i++) Ainv[i * n + c] = y[i];
    }
    return 1;
}

/* Augmented diagonal (Hartley §4.2): N_ii (1 + lambda), with the floor
 * min_diag for (near-)zero columns; fixed coordinates get 1. */
static mvg_real ba_damp(mvg_real dii, mvg_real lambda, mvg_real min_diag, int free_)
{
    if (!free_) return 1;
    return dii + lambda * (dii > min_diag ? dii : min_diag);
}

/* ------------------------------------------------------------ normal eq. */

static int ba_cam_fixed(const ba_ctx *c, int j)
{
    return c->pb->fixed_cams && c->pb->fixed_cams[j];
}

/* Dense solve of the reduced system (the packed lower triangle R, row i
 * at i (i + 1) / 2) with Jacobi scaling, so that the Cholesky pivot test is
 * relative to a unit diagonal whatever the parameter scales (focal lengths
 * vs distortion): mvg_chol_packed_factor (src/linalg/chol_packed.c, blocked
 * for the cache from MVG_CHOL_PACKED_BLOCK_MIN free coordinates on, pivot
 * threshold m MVG_EPS).  The packed rows halve the storage of the largest
 * block of the workspace.  A non-finite entry fails a later pivot:
 * MVG_ENOTPD.  The solution replaces rhs.  Rows of fixed coordinates
 * (whole fixed cameras, fixed_params) are unit rows with a zero
 * right-hand side; they are squeezed out first, in place (each entry
 * moves to a packed index no larger than its own), so the factorization
 * costs m^3/6 for the m free coordinates rather than nr^3/6 - an
 * incremental reconstruction that holds most cameras fixed pays for the
 * free ones only. */
/* The reduced matrix (packed, in w.R) with the fixed coordinates squeezed
 * out, factored in place (mvg_chol_packed_factor); *m: the free
 * coordinates. */
static mvg_status ba_dense_factor(ba_ctx *c, int *m)
{
    int n = c->d.nr, i, j, ic, jc;
    mvg_real *R = c->w.R;
    const unsigned char *fr = c->w.fr;
    for (i = 0, ic = 0; i < n; i++) {
        const mvg_real *Ri = R + (size_t)i * (i + 1) / 2;
        mvg_real *Rc = R + (size_t)ic * (ic + 1) / 2;
        if (!fr[i]) continue;
        for (j = 0, jc = 0; j <= i; j++)
            if (fr[j]) Rc[jc++] = Ri[j];
        ic++;
    }
    *m = ic;
    return ic ? mvg_chol_packed_factor_work(ic, R, c->w.scale, c->w.cw) : MVG_OK;
}

/* w.rhs := M^-1 w.rhs with the factor of ba_dense_factor (0 on the fixed
 * coordinates). */
static void ba_dense_back(ba_ctx *c, int m)
{
    int n = c->d.nr, i, ic;
    mvg_real *b = c->w.rhs;
    const unsigned char *fr = c->w.fr;
    for (i = 0, ic = 0; i < n; i++)
        if (fr[i]) b[ic++] = b[i];
    if (m) mvg_chol_packed_solve(m, c->w.R, c->w.scale, b);
    for (i = n - 1, ic = m - 1; i >= 0; i--) b[i] = fr[i] ? b[ic--] : 0;
}

static mvg_status ba_dense_solve(ba_ctx *c)
{
    int m;
    mvg_status st = ba_dense_factor(c, &m);
    if (st == MVG_OK) ba_dense_back(c, m);
    return st;
}

/* One block update x_new = x (+) delta. */
static int ba_plus_block(const ba_ctx *c, mvg_ba_block kind, int idx, int fixed,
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
static int ba_plus(const ba_ctx *c)
{
    const mvg__ba_dims *d = &c->d;
    const ba_work *w = &c->w;
    const mvg_ba_problem *pb = c->pb;
    size_t xo = (size_t)d->sa, to = (size_t)d->st;
    int j;
    if (d->sa && ba_plus_block(c, MVG_BA_SHARED, 0, pb->fixed_shared != 0, w->xc,
                               w->delta, w->xt, d->sa, d->st))
        return 1;
    for (j = 0; j < d->C; j++, xo += (size_t)d->ca, to += (size_t)d->ct)
        if (ba_plus_block(c, MVG_BA_CAMERA, j, ba_cam_fixed(c, j), w->xc + xo,
                          w->delta + to, w->xt + xo, d->ca, d->ct))
            return 1;
    for (j = 0; j < d->P; j++, xo += (size_t)d->pa, to += (size_t)d->pt)
        if (ba_plus_block(c, MVG_BA_POINT, j, pb->fixed_points && pb->fixed_points[j],
                          w->xc + xo, w->delta + to, w->xt + xo, d->pa, d->pt))
            return 1;
    return 0;
}

/* ------------------------------------------------------------ setup */

static void ba_setup(ba_ctx *c, const mvg_real *x)
{
    const mvg__ba_dims *d = &c->d;
    const mvg_ba_problem *pb = c->pb;
    ba_work *w = &c->w;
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
        if (ba_cam_fixed(c, j))
            for (q = 0; q < d->ct; q++) w->fr[d->st + (size_t)j * d->ct + q] = 0;
    for (j = 0; j < d->P; j++)
        if (pb->fixed_points && pb->fixed_points[j])
            for (q = 0; q < d->pt; q++) w->fr[d->nr + (size_t)j * d->pt + q] = 0;
    /* observations grouped by point (counting sort, stable) */
    if (d->hg) {
        w->pt_ptr = pb->point_ptr;
        w->pt_obs = pb->point_obs;
    } else {
        int *pp = (int *)(void *)w->pt_ptr, *po = (int *)(void *)w->pt_obs;  /* ours */
        for (j = 0; j <= d->P; j++) pp[j] = 0;
        for (k = 0; k < d->N; k++) pp[pb->obs[k].point + 1]++;
        for (j = 0; j < d->P; j++) pp[j + 1] += pp[j];
        for (k = 0; k < d->N; k++) po[pp[pb->obs[k].point]++] = k;
        for (j = d->P; j > 0; j--) pp[j] = pp[j - 1];
        pp[0] = 0;
    }
}

static double ba_now(const mvg_ba_options *o)
{
    return o->clock ? o->clock(o->clock_user) : 0.0;
}

static mvg_real ba_norm(const mvg_real *v, size_t n)
{
    mvg_real s = 0;
    size_t i;
    for (i = 0; i < n; i++) s += v[i] * v[i];
    return MVG_M(sqrt)(s);
}

/* ------------------------------------------------------------ point passes */

/* Every solver visits the points one by one: the point's observations'
 * rows, its damped block C*_p = V_p + lambda D_p, gradient r_b,p and
 * inverse are formed from them and used at once (Hartley §4.4), so nothing
 * per point is kept between passes.  The dense and CHOLMOD solvers (and CG
 * with cg_store_jacobian) read the rows ba_eval stored for every
 * observation (row k for observation k) at each new xc; ba_prepare
 * accumulates the reduced matrix M* = A* - B C*^-1 B^T.  Matrix-free CG
 * stores nothing of size n_obs but the grouping by point: every pass
 * evaluates the point's observations at xc (project() with Jacobians,
 * whitened and loss-scaled exactly as ba_eval does) into the one-point
 * buffer; ba_prepare forms only the diagonal blocks of M* (the
 * preconditioner) and ba_cg_apply applies M* to a vector.  A point with
 * more than bc observations (only possible when a camera sees it twice)
 * does not fit the buffer: its observations are evaluated again at each
 * use (row 0 of the buffer). */

/* Rows of one observation of the current point. */
typedef struct ba_orow {
    const mvg_real *Js, *Jc, *Jp, *e;
    int cam;
    int cfree;               /* the camera is not fixed as a whole (else its
                                Jc is zero: its sums are skipped)          */
    int inert;               /* ba_inert: no rows; skip it */
} ba_orow;

/* Observation a (0-based) of point p: from the buffer when the point fits
 * (buffered; fill: evaluate it into its row now), else evaluated now into
 * row 0; with a stored Jacobian, the stored row. */
static mvg_status ba_pt_row(ba_ctx *c, int p, int a, int buffered, int fill, ba_orow *r)
{
    const mvg__ba_dims *d = &c->d;
    ba_work *w = &c->w;
    int k = w->pt_obs[w->pt_ptr[p] + a];
    int row = c->stored ? k : buffered ? a : 0;
    mvg_real *Js = d->st ? w->Js + (size_t)row * 2 * d->st : NULL;
    mvg_real *Jc = w->Jc + (size_t)row * 2 * d->ct;
    mvg_real *Jp = w->Jp + (size_t)row * 2 * d->pt;
    mvg_real *e = w->e + 2 * (size_t)row, rho;
    r->Js = Js;
    r->Jc = Jc;
    r->Jp = Jp;
    r->e = e;
    r->cam = c->pb->obs[k].cam;
    r->cfree = !ba_cam_fixed(c, r->cam);
    r->inert = !r->cfree && ba_inert(c->pb, d, k);
    if (r->inert || c->stored || (buffered && !fill)) return MVG_OK;   /* held */
    return ba_eval_one(c->pb, c->o, d, w->xc, k, w->fr, Js, Jc, Jp, e, &rho);
}

/* Evaluate point p's observations into the buffer if they fit.  *n: how
 * many; *buffered: 1 if held. */
static mvg_status ba_pt_fill(ba_ctx *c, int p, int *n, int *buffered)
{
    ba_orow r;
    int a;
    mvg_status st;
    *n = c->w.pt_ptr[p + 1] - c->w.pt_ptr[p];
    *buffered = *n <= c->d.bc || c->stored;
    if (!*buffered || c->stored) return MVG_OK;
    for (a = 0; a < *n; a++) {
        st = ba_pt_row(c, p, a, 1, 1, &r);
        if (st != MVG_OK) return st;
    }
    return MVG_OK;
}

/* y (n) += A^T v for 2-row A (2 x n) and v (2). */
static void ba_add_t2v(int n, const mvg_real *A, const mvg_real *v, mvg_real *y)
{
    int i;
    for (i = 0; i < n; i++) y[i] += A[i] * v[0] + A[n + i] * v[1];
}

/* u (2) = J_a v_a for observation r: camera block and shared block. */
static void ba_ja_times(const ba_ctx *c, const ba_orow *r, const mvg_real *v, mvg_real u[2])
{
    int st = c->d.st, ct = c->d.ct, l;
    const mvg_real *vc = v + st + (size_t)r->cam * ct;
    u[0] = u[1] = 0;
    if (r->cfree)
        for (l = 0; l < ct; l++) { u[0] += r->Jc[l] * vc[l]; u[1] += r->Jc[ct + l] * vc[l]; }
    for (l = 0; l < st; l++) { u[0] += r->Js[l] * v[l]; u[1] += r->Js[st + l] * v[l]; }
}

/* y (nr) += s J_a^T u for observation r. */
static void ba_ja_t_add(const ba_ctx *c, const ba_orow *r, const mvg_real u[2],
                        mvg_real s, mvg_real *y)
{
    int st = c->d.st, ct = c->d.ct;
    mvg_real su[2];
    su[0] = s * u[0];
    su[1] = s * u[1];
    if (r->cfree) ba_add_t2v(ct, r->Jc, su, y + st + (size_t)r->cam * ct);
    if (st) ba_add_t2v(st, r->Js, su, y);
}

/* z (n) = A y for A n x n. */
static void ba_matvec(int n, const mvg_real *A, const mvg_real *y, mvg_real *z)
{
    int q, i;
    for (q = 0; q < n; q++) {
        z[q] = 0;
        for (i = 0; i < n; i++) z[q] += A[q * n + i] * y[i];
    }
}

/* Damped inverse point block Vi = C*_p^-1 = (V_p + lambda D_p)^-1 from
 * accumulated V (pt x pt, undamped; its diagonal is damped in place), and
 * z = Vi y.  0 if not positive definite. */
static int ba_pt_inv(const ba_ctx *c, int p, mvg_real *V, mvg_real lambda, mvg_real *Vi,
                     const mvg_real *y, mvg_real *z)
{
    const unsigned char *f = c->w.fr + c->d.nr + (size_t)p * c->d.pt;
    int pt = c->d.pt, q;
    for (q = 0; q < pt; q++) V[q * pt + q] = ba_damp(V[q * pt + q], lambda, c->o->min_diag, f[q]);
    if (!ba_small_inv(pt, V, Vi)) return 0;
    ba_matvec(pt, Vi, y, z);
    return 1;
}

/* z = C*_p^-1 y for the damped point block: by the inverse ba_prepare
 * kept (stored Jacobian), else from V (accumulated, undamped) now.  0 if
 * not positive definite. */
static int ba_pt_solve(const ba_ctx *c, int p, mvg_real *V, mvg_real lambda,
                       const mvg_real *y, mvg_real *z)
{
    mvg_real Vi[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN];
    int pt = c->d.pt;
    if (c->stored) {
        ba_matvec(pt, c->w.Vp + (size_t)p * pt * pt, y, z);
        return 1;
    }
    return ba_pt_inv(c, p, V, lambda, Vi, y, z);
}

/* Gradient pass at xc: dA = diag(J_a^T J_a); *g = max |J^T e| over all
 * (free) coordinates (-J_a^T e is formed in rhs, which ba_prepare forms
 * again: no gradient array is kept). */
static mvg_status ba_grad(ba_ctx *c, mvg_real *g)
{
    const mvg__ba_dims *d = &c->d;
    ba_work *w = &c->w;
    int st = d->st, ct = d->ct, pt = d->pt, p, a, n, buf, q;
    mvg_real gm = 0;
    mvg_status s;
    memset(w->rhs, 0, sizeof(mvg_real) * (size_t)d->nr);
    memset(w->dA, 0, sizeof(mvg_real) * (size_t)d->nr);
    for (p = 0; p < d->P; p++) {
        mvg_real gb[MVG_BA_MAX_POINT_TAN] = {0};
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        for (a = 0; a < n; a++) {
            ba_orow r;
            mvg_real *dc;
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_t_add(c, &r, r.e, -1, w->rhs);
            dc = w->dA + st + (size_t)r.cam * ct;
            if (r.cfree)
                for (q = 0; q < ct; q++) dc[q] += r.Jc[q] * r.Jc[q] + r.Jc[ct + q] * r.Jc[ct + q];
            for (q = 0; q < st; q++) w->dA[q] += r.Js[q] * r.Js[q] + r.Js[st + q] * r.Js[st + q];
            ba_sub_t2v(pt, r.Jp, r.e, gb);
        }
        for (q = 0; q < pt; q++)
            if (MVG_M(fabs)(gb[q]) > gm) gm = MVG_M(fabs)(gb[q]);
    }
    for (q = 0; q < d->nr; q++)
        if (MVG_M(fabs)(w->rhs[q]) > gm) gm = MVG_M(fabs)(w->rhs[q]);
    *g = gm;
    return MVG_OK;
}

/* Block a (0..nb-1) of the preconditioner: packed lower triangle in R. */
static mvg_real *ba_cg_block(const ba_ctx *c, int a)
{
    const mvg__ba_dims *d = &c->d;
    size_t off = 0;
    if (d->hs) {
        if (a == 0) return c->w.R;
        off = ba_tri((size_t)d->st);
        a -= 1;
    }
    return c->w.R + off + (size_t)a * ba_tri((size_t)d->ct);
}

/* Block (a, b), a >= b, of the matrix ba_prepare forms; its row q starts
 * at ba_row(q, *ld, *inc).  Dense: the packed lower triangle (row r at
 * r (r + 1) / 2), so ld = r0 + 1, inc = 1; CHOLMOD: a row-major block;
 * CG (a == b only): the packed diagonal block, ld = 1, inc = 1. */
static mvg_real *ba_block(ba_ctx *c, int a, int b, int *ld, int *inc)
{
    size_t r0;
    *inc = 1;
    if (!c->full) {
        *ld = 1;
        return ba_cg_block(c, a);
    }
#ifdef MVG_WITH_CHOLMOD
    if (c->sp) {
        *ld = mvg__ba_bsize(&c->d, b);
        *inc = 0;
        return mvg__ba_sparse_block(c->sp, a, b);
    }
#endif
    r0 = (size_t)mvg__ba_boff(&c->d, a);
    *ld = (int)r0 + 1;
    return c->w.R + r0 * (r0 + 1) / 2 + (size_t)mvg__ba_boff(&c->d, b);
}

/* Block (a, b) -= Ja^T T for 2-row Ja (2 x bsize(a)) and T = w->T (2 x
 * bsize(b)); lower when a == b (a diagonal block). */
static void ba_sub_t(ba_ctx *c, int a, int b, const mvg_real *Ja)
{
    int ld, inc;
    mvg_real *B = ba_block(c, a, b, &ld, &inc);
    ba_sub_rank2(mvg__ba_bsize(&c->d, a), mvg__ba_bsize(&c->d, b), Ja, c->w.T, B, ld, inc,
                 a == b);
}

/* Per-linear-solve pass: the reduced right-hand side rhs = r_a - B C*^-1
 * r_b and the reduced matrix M* = A* - B C*^-1 B^T (Hartley §4.4), for the
 * dense and CHOLMOD solvers whole (lower block triangle), for CG only its
 * diagonal blocks, A*_jj - sum_p B_jp C*_p^-1 B_jp^T, then Jacobi-scaled
 * and factored (the block-Jacobi preconditioner).  *ok = 0 when a point
 * block or a preconditioner block is not positive definite (the caller
 * raises lambda). */
static mvg_status ba_prepare(ba_ctx *c, mvg_real lambda, int *ok)
{
    const mvg__ba_dims *d = &c->d;
    ba_work *w = &c->w;
    int st = d->st, ct = d->ct, hs = d->hs, pt = d->pt, p, a, b, n, buf, q, i, ld, inc;
    mvg_status s;
    *ok = 0;
    if (!c->stored) c->rep.n_jacobians++;   /* a pass of project() */
    if (c->sp) {
#ifdef MVG_WITH_CHOLMOD
        mvg__ba_sparse_zero(c->sp);
#endif
    } else {
        memset(w->R, 0, sizeof(mvg_real) * (c->full ? ba_tri((size_t)d->nr)
                 : ba_tri((size_t)st) + (size_t)d->C * ba_tri((size_t)d->ct)));
    }
    memset(w->rhs, 0, sizeof(mvg_real) * (size_t)d->nr);
    for (i = 0; i < d->nb; i++) {                  /* lambda D, 1 on fixed */
        int bo = mvg__ba_boff(d, i);
        mvg_real *B = ba_block(c, i, i, &ld, &inc);
        for (q = 0; q < mvg__ba_bsize(d, i); q++) {
            mvg_real dii = w->dA[bo + q];
            B[ba_row(q, ld, inc) + q] = ba_damp(dii, lambda, c->o->min_diag, w->fr[bo + q]) - dii;
        }
    }
    for (p = 0; p < d->P; p++) {
        mvg_real V[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real Vb[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN];
        mvg_real gb[MVG_BA_MAX_POINT_TAN] = {0}, z[MVG_BA_MAX_POINT_TAN];
        mvg_real *Vi = c->stored ? w->Vp + (size_t)p * pt * pt : Vb;
        int fixed = c->pb->fixed_points && c->pb->fixed_points[p];
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        if (st) memset(w->Ws, 0, sizeof(mvg_real) * (size_t)st * pt);
        for (a = 0; a < n; a++) {                  /* r_a, V, r_b, W_s */
            ba_orow r;
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_t_add(c, &r, r.e, -1, w->rhs);
            if (st) ba_add_t2(st, pt, r.Js, r.Jp, w->Ws, pt);
            ba_add_t2(pt, pt, r.Jp, r.Jp, V, pt);
            ba_sub_t2v(pt, r.Jp, r.e, gb);
        }
        if (fixed) memset(z, 0, sizeof z);          /* z = C*^-1 r_b */
        else if (!ba_pt_inv(c, p, V, lambda, Vi, gb, z)) return MVG_OK;
        /* Observation a's terms of A* and of - B C*^-1 B^T together: the
         * camera blocks -= Jc_a^T (Q_a Jp_b^T - [a == b] I) Jc_b with Q_a =
         * Jp_a C*^-1 (zero for a fixed point), over the point's
         * observations b in a camera not after a's (CG: in the same
         * camera: b == a when every (camera, point) pair is unique; an
         * unbuffered point uses b == a only, the preconditioner is then
         * approximate); the shared blocks likewise.  A*_jj costs no
         * rank-2 update of its own. */
        for (a = 0; a < n; a++) {
            ba_orow r;
            mvg_real u[2], Q[2 * MVG_BA_MAX_POINT_TAN] = {0};
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            u[0] = u[1] = 0;                       /* rhs -= J_a^T Jp z */
            for (q = 0; q < pt; q++) { u[0] += r.Jp[q] * z[q]; u[1] += r.Jp[pt + q] * z[q]; }
            ba_ja_t_add(c, &r, u, -1, w->rhs);
            if (st) {                              /* shared -= Js^T (-Js) */
                for (q = 0; q < 2 * st; q++) w->T[q] = -r.Js[q];
                ba_sub_t(c, 0, 0, r.Js);
            }
            if (!r.cfree) continue;                /* a unit block */
            for (q = 0; q < 2 && !fixed; q++)      /* Q = Jp_a C*^-1 */
                for (i = 0; i < pt; i++) {
                    int l;
                    for (l = 0; l < pt; l++) Q[q * pt + i] += r.Jp[q * pt + l] * Vi[l * pt + i];
                }
            if (st && c->full) {                   /* (cam, shared): Q Ws^T - Js */
                int m;
                for (q = 0; q < 2; q++)
                    for (m = 0; m < st; m++) {
                        mvg_real t = -r.Js[q * st + m];
                        for (i = 0; i < pt; i++) t += Q[q * pt + i] * w->Ws[m * pt + i];
                        w->T[q * st + m] = t;
                    }
                ba_sub_t(c, hs + r.cam, 0, r.Jc);
            }
            for (b = buf ? 0 : a; b < (buf ? n : a + 1); b++) {
                int l = w->pt_obs[w->pt_ptr[p] + b], jl = c->pb->obs[l].cam, m;
                size_t row = (size_t)(c->stored ? l : b);
                const mvg_real *Jp = buf ? w->Jp + row * 2 * pt : r.Jp;
                const mvg_real *Jc = buf ? w->Jc + row * 2 * ct : r.Jc;
                mvg_real M00 = b == a ? MVG_R(-1.0) : 0, M01 = 0, M10 = 0, M11 = M00;
                mvg_real *T = w->T, *B;
                if ((fixed && b != a) || jl > r.cam || ba_cam_fixed(c, jl) || (!c->full && jl != r.cam))
                    continue;
                for (i = 0; i < pt; i++) {          /* M = Q_a Jp_b^T - [a == b] I */
                    M00 += Q[i] * Jp[i];
                    M01 += Q[i] * Jp[pt + i];
                    M10 += Q[pt + i] * Jp[i];
                    M11 += Q[pt + i] * Jp[pt + i];
                }
                for (m = 0; m < ct; m++) {          /* T = M Jc_b (2 x ct) */
                    T[m] = M00 * Jc[m] + M01 * Jc[ct + m];
                    T[ct + m] = M10 * Jc[m] + M11 * Jc[ct + m];
                }
                B = ba_block(c, hs + r.cam, hs + jl, &ld, &inc);
                ba_sub_rank2(ct, ct, r.Jc, T, B, ld, inc, jl == r.cam);   /* -= Jc_a^T T */
            }
        }
        if (st && !fixed) {                        /* shared -= Ws C*^-1 Ws^T */
            mvg_real *B = ba_block(c, 0, 0, &ld, &inc);
            for (q = 0; q < st * pt; q++) {         /* Ys = Ws C*^-1 */
                int l;
                w->Ys[q] = 0;
                for (l = 0; l < pt; l++) w->Ys[q] += w->Ws[q - q % pt + l] * Vi[l * pt + q % pt];
            }
            ba_sub_abt(st, st, pt, w->Ys, w->Ws, B, ld, inc, 1);
        }
    }
    if (!c->full)
        for (i = 0; i < d->nb; i++)
            if (mvg_chol_packed_factor_work(mvg__ba_bsize(d, i), ba_cg_block(c, i),
                                            w->scale + mvg__ba_boff(d, i), NULL) != MVG_OK)
                return MVG_OK;
    *ok = 1;
    return MVG_OK;
}

/* out = M* v, M* = A* - B C*^-1 B^T the damped reduced matrix, one pass
 * over the observations (Hartley §4.4 applied to a vector). */
static mvg_status ba_cg_apply(ba_ctx *c, mvg_real lambda, const mvg_real *v, mvg_real *out)
{
    const mvg__ba_dims *d = &c->d;
    ba_work *w = &c->w;
    int pt = d->pt, p, a, n, buf, q, i;
    mvg_status s;
    if (!c->stored) c->rep.n_jacobians++;
    for (i = 0; i < d->nr; i++)                    /* lambda D v, v on fixed */
        out[i] = (ba_damp(w->dA[i], lambda, c->o->min_diag, w->fr[i]) - w->dA[i]) * v[i];
    for (p = 0; p < d->P; p++) {
        mvg_real V[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real y[MVG_BA_MAX_POINT_TAN] = {0}, z[MVG_BA_MAX_POINT_TAN];
        int fixed = c->pb->fixed_points && c->pb->fixed_points[p];
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        for (a = 0; a < n; a++) {                  /* A v; y = B^T v */
            ba_orow r;
            mvg_real u[2];
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_times(c, &r, v, u);
            ba_ja_t_add(c, &r, u, 1, out);
            if (!c->stored) ba_add_t2(pt, pt, r.Jp, r.Jp, V, pt);
            ba_add_t2v(pt, r.Jp, u, y);
        }
        if (fixed) continue;
        if (!ba_pt_solve(c, p, V, lambda, y, z)) return MVG_ENOTPD;   /* prepare passed */
        for (a = 0; a < n; a++) {                  /* -= B C*^-1 y */
            ba_orow r;
            mvg_real u[2] = {0, 0};
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            for (q = 0; q < pt; q++) { u[0] += r.Jp[q] * z[q]; u[1] += r.Jp[pt + q] * z[q]; }
            ba_ja_t_add(c, &r, u, -1, out);
        }
    }
    return MVG_OK;
}

/* z = P^-1 r, the block-Jacobi preconditioner from ba_prepare. */
static void ba_cg_precond(const ba_ctx *c, const mvg_real *r, mvg_real *z)
{
    const mvg__ba_dims *d = &c->d;
    int i;
    memcpy(z, r, sizeof(mvg_real) * (size_t)d->nr);
    for (i = 0; i < d->nb; i++) {
        int o = mvg__ba_boff(d, i);
        mvg_chol_packed_solve(mvg__ba_bsize(d, i), ba_cg_block(c, i), c->w.scale + o, z + o);
    }
}

static mvg_real ba_dot(const mvg_real *a, const mvg_real *b, int n)
{
    mvg_real s = 0;
    int i;
    for (i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* Preconditioned conjugate gradients (Golub & Van Loan Alg. 11.5.1) on
 * M* delta_a = rhs from delta_a = 0; delta_a goes to rhs (as the dense
 * solve leaves it).  Stops at |r| <= cg_tol |rhs|, at cg_max_iter
 * iterations (0: nr), or when p^T M* p <= 0 (rounding); *ok = 0 if that
 * happens at the first iteration (no descent step: raise lambda). */
static mvg_status ba_cg_solve(ba_ctx *c, mvg_real lambda, int *ok)
{
    ba_work *w = &c->w;
    int n = c->d.nr, it, i;
    int maxit = c->o->cg_max_iter > 0 ? c->o->cg_max_iter : n;
    mvg_real *x = w->delta, *r = w->rhs, *pv = w->cp, *q = w->cq;
    mvg_real rz, r0, tol;
    mvg_status s;
    *ok = 1;
    for (i = 0; i < n; i++) x[i] = 0;
    r0 = ba_norm(r, (size_t)n);
    tol = c->o->cg_tol * r0;
    ba_cg_precond(c, r, pv);
    rz = ba_dot(r, pv, n);
    for (it = 0; it < maxit && ba_norm(r, (size_t)n) > tol && r0 > 0; it++) {
        mvg_real pq, al, rz1, be;
        s = ba_cg_apply(c, lambda, pv, q);
        if (s != MVG_OK) {
            if (s == MVG_ENOTPD) { *ok = 0; return MVG_OK; }
            return s;
        }
        c->rep.cg_iterations++;
        pq = ba_dot(pv, q, n);
        if (!(pq > 0) || !ba_finite(pq)) {
            if (it == 0) *ok = 0;
            break;
        }
        al = rz / pq;
        for (i = 0; i < n; i++) {
            x[i] += al * pv[i];
            r[i] -= al * q[i];
        }
        ba_cg_precond(c, r, q);                    /* z, in q's place */
        rz1 = ba_dot(r, q, n);
        be = rz1 / rz;
        rz = rz1;
        for (i = 0; i < n; i++) pv[i] = q[i] + be * pv[i];
    }
    memcpy(r, x, sizeof(mvg_real) * (size_t)n);
    return MVG_OK;
}

/* delta = [delta_a | C*^-1 (r_b - B^T delta_a) per free point]: the
 * back-substitution (Hartley §4.4) in one pass; with it c->model, the
 * decrease of the Gauss-Newton model L(delta) = 1/2 |e + J delta|^2,
 * L(0) - L(delta) = - sum_k (e_k . u_k + |u_k|^2 / 2) with u_k = J_k delta
 * (exact whatever the accuracy of the reduced solve, unlike
 * 1/2 delta^T (g + lambda D delta)): the gain ratio's denominator. */
static mvg_status ba_backsub(ba_ctx *c, mvg_real lambda)
{
    const mvg__ba_dims *d = &c->d;
    ba_work *w = &c->w;
    int pt = d->pt, p, a, n, buf, q;
    mvg_real model = 0;
    mvg_status s;
    memcpy(w->delta, w->rhs, sizeof(mvg_real) * (size_t)d->nr);
    if (!c->stored) c->rep.n_jacobians++;
    for (p = 0; p < d->P; p++) {
        mvg_real V[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real y[MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real *db = w->delta + d->nr + (size_t)p * pt;
        int fixed = c->pb->fixed_points && c->pb->fixed_points[p];
        for (q = 0; q < pt; q++) db[q] = 0;
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        for (a = 0; a < n && !fixed; a++) {
            ba_orow r;
            mvg_real u[2];
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_times(c, &r, w->delta, u);       /* y = r_b - Jp^T J_a delta_a */
            u[0] += r.e[0];
            u[1] += r.e[1];
            if (!c->stored) ba_add_t2(pt, pt, r.Jp, r.Jp, V, pt);
            ba_sub_t2v(pt, r.Jp, u, y);
        }
        if (!fixed && !ba_pt_solve(c, p, V, lambda, y, db)) return MVG_ENOTPD;
        for (a = 0; a < n; a++) {                  /* u = J_a delta_a + Jp delta_b */
            ba_orow r;
            mvg_real u[2];
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_times(c, &r, w->delta, u);
            for (q = 0; q < pt; q++) { u[0] += r.Jp[q] * db[q]; u[1] += r.Jp[pt + q] * db[q]; }
            model -= r.e[0] * u[0] + r.e[1] * u[1] + (u[0] * u[0] + u[1] * u[1]) / 2;
        }
    }
    c->model = model;
    return MVG_OK;
}

/* ------------------------------------------------------------ solve */

/* A callback failure after the start (project/plus stopped, or a NaN
 * where the start was finite). */
static mvg_status ba_failed(mvg_ba_report *rep, mvg_status st)
{
    rep->termination = MVG_BA_CALLBACK_FAILED;
    return st == MVG_ECALLBACK ? st : MVG_ENONFINITE;
}

/* The LM loop on a set-up context.  Returns the final status; c->rep and
 * c->w.xc (best point) are filled. */
static mvg_status ba_run(ba_ctx *c)
{
    const mvg_ba_options *o = c->o;
    mvg_ba_report *rep = &c->rep;
    ba_work *w = &c->w;
    mvg_real cost = 0, lambda = o->lambda0, g = 0, nu = 2;
    mvg_status st;
    double t;
    int it, cg = o->solver == MVG_BA_CG, gain = o->damping == MVG_BA_DAMP_GAIN_RATIO;

    for (it = 0;; it++) {
        mvg_real newcost = 0, snorm = 0, lam_used = lambda, rho = 0;
        int accepted = 0;
        /* Jacobian (the cost too at the start; matrix-free CG evaluates
         * it point by point in each pass) and gradient at xc */
        t = ba_now(o);
        st = it == 0 || c->stored ? ba_eval(c->pb, o, &c->d, w->xc, c->stored, w, &newcost)
                                  : MVG_OK;
        if (st == MVG_OK) st = ba_grad(c, &g);
        rep->n_jacobians++;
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
        while (!accepted) {                         /* Hartley §4.2; Nielsen */
            int ok;
            if (lambda > o->lambda_max) break;
            rep->n_solves++;
            t = ba_now(o);
            st = ba_prepare(c, lambda, &ok);
            rep->time_schur += ba_now(o) - t;
            if (st == MVG_OK && ok) {
                rep->n_linear_solves++;
                t = ba_now(o);
                if (cg) {
                    st = ba_cg_solve(c, lambda, &ok);
                } else {
#ifdef MVG_WITH_CHOLMOD
                    if (c->sp) {
                        st = mvg__ba_sparse_solve(c->sp, w->rhs, w->rhs);
                        if (st == MVG_ENOMEM) { rep->termination = MVG_BA_NOT_RUN; return st; }
                    } else
#endif
                        st = ba_dense_solve(c);
                    ok = st == MVG_OK;
                    st = MVG_OK;
                }
                rep->time_factor += ba_now(o) - t;
            }
            if (st == MVG_OK && ok) {
                t = ba_now(o);
                st = ba_backsub(c, lambda);
                rep->time_backsub += ba_now(o) - t;
            }
            if (st != MVG_OK) return ba_failed(rep, st);
            if (ok) {
                t = ba_now(o);
                snorm = ba_norm(w->delta, c->d.nt);
                if (snorm <= o->xtol * (ba_norm(w->xc, c->d.nx) + o->xtol)) {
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
                st = ba_eval(c->pb, o, &c->d, w->xt, 0, w, &newcost);
                rep->n_evals++;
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
            if (ok) {
                accepted = 1;
                if (gain) {                         /* Nielsen's rule */
                    mvg_real q = 2 * rho - 1, f = 1 - q * q * q;
                    lambda *= f > MVG_R(1.0) / 3 ? f : MVG_R(1.0) / 3;
                    nu = 2;
                } else {
                    lambda /= o->lambda_down;
                }
            } else {
                rep->n_rejected++;
                if (gain) {
                    lambda *= nu;
                    nu *= 2;
                } else {
                    lambda *= o->lambda_up;
                }
            }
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
        }
    }
    return rep->termination == MVG_BA_MAX_ITER ? MVG_ENOCONV : MVG_OK;
}

/* Validate (MVG_EINVAL also for a NULL x or ws, a non-finite x, and for
 * the covariance, nst, no shared block), fill c, take the workspace (and
 * for the covariance st^2 more reals, *extra) and set up.  MVG_OK or the
 * status to return, the arena as it was. */
static mvg_status ba_begin(ba_ctx *c, const mvg_ba_problem *pb, const mvg_ba_options *o,
                           const mvg_real *x, mvg_arena *ws, mvg_real **extra, size_t *mark)
{
    mvg_status st = ba_check(pb, o, &c->d, 1);
    if (st != MVG_OK) return st;
    if (!x || !ws || (extra && c->d.st == 0) || !mvg_all_finite(x, c->d.nx))
        return MVG_EINVAL;
    c->pb = pb;
    c->o = o;
    c->sp = NULL;
    c->stored = ba_stored(o);
    c->full = o->solver != MVG_BA_CG;
    memset(&c->rep, 0, sizeof c->rep);
    c->rep.n_reduced = c->d.nr;
    *mark = mvg_arena_mark(ws);
    if (!ba_alloc(ws, &c->d, o, &c->w) ||
        (extra && !(*extra = mvg_arena_reals(ws, (size_t)c->d.st * (size_t)c->d.st)))) {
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

mvg_status mvg_ba_solve(const mvg_ba_problem *pb, const mvg_ba_options *o,
                        mvg_real *x, mvg_ba_report *rep, mvg_arena *ws)
{
    mvg_ba_options def;
    ba_ctx c;
    size_t mark;
    mvg_status st;
    double t0;
    if (!o) { mvg_ba_options_default(&def); o = &def; }
    st = ba_begin(&c, pb, o, x, ws, NULL, &mark);
    if (st != MVG_OK) return st;
    t0 = ba_now(o);
#ifdef MVG_WITH_CHOLMOD
    if (o->solver == MVG_BA_CHOLMOD &&
        mvg__ba_sparse_create(&c.sp, &c.d, c.w.pt_ptr, c.w.pt_obs, pb->obs) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
#endif
    st = ba_run(&c);
#ifdef MVG_WITH_CHOLMOD
    if (c.sp) mvg__ba_sparse_destroy(c.sp);
#endif
    if (st == MVG_ENOMEM) {                 /* CHOLMOD ran out: write nothing */
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* the best point (equal to the input when nothing was accepted) */
    if (c.w.xc != x) memcpy(x, c.w.xc, sizeof(mvg_real) * c.d.nx);
    c.rep.time_total = ba_now(o) - t0;
    if (rep) *rep = c.rep;
    mvg_arena_reset(ws, mark);
    return st;
}

/* ------------------------------------------------------------ covariance */

/* The covariance's solver: the dense reduction for MVG_BA_DENSE, CG
 * otherwise. */
static void ba_cov_options(const mvg_ba_options *o, mvg_ba_options *oc)
{
    mvg_ba_options def;
    if (!o) { mvg_ba_options_default(&def); o = &def; }
    *oc = *o;
    if (oc->solver != MVG_BA_DENSE) oc->solver = MVG_BA_CG;
}

mvg_status mvg_ba_shared_covariance(const mvg_ba_problem *pb, const mvg_ba_options *o,
                                    const mvg_real *x, mvg_real sigma2, mvg_real *cov,
                                    mvg_arena *ws)
{
    mvg_ba_options oc;
    ba_ctx c;
    size_t mark;
    mvg_status st;
    mvg_real g, cost, *out;
    int i, j, ok, stn, m = 0;
    ba_cov_options(o, &oc);
    if (!cov || !ba_finite(sigma2) || sigma2 < 0) return MVG_EINVAL;
    st = ba_begin(&c, pb, &oc, x, ws, &out, &mark);
    if (st != MVG_OK) return st;
    stn = c.d.st;
    st = c.stored ? ba_eval(pb, &oc, &c.d, x, 1, &c.w, &cost) : MVG_OK;
    if (st == MVG_OK) st = ba_grad(&c, &g);
    if (st == MVG_OK) st = ba_prepare(&c, 0, &ok);         /* undamped */
    if (st == MVG_OK && !ok) st = MVG_ENOTPD;
    if (st == MVG_OK && c.full) st = ba_dense_factor(&c, &m);
    for (i = 0; i < stn && st == MVG_OK; i++) {             /* column i */
        for (j = 0; j < stn; j++) out[j * stn + i] = 0;
        if (!c.w.fr[i]) continue;                           /* fixed: 0 */
        memset(c.w.rhs, 0, sizeof(mvg_real) * (size_t)c.d.nr);
        c.w.rhs[i] = 1;
        if (c.full) ba_dense_back(&c, m);
        else {
            st = ba_cg_solve(&c, 0, &ok);
            if (st == MVG_OK && !ok) st = MVG_ENOTPD;
        }
        for (j = 0; j < stn && st == MVG_OK; j++)
            out[j * stn + i] = c.w.fr[j] ? sigma2 * c.w.rhs[j] : 0;
    }
    if (st == MVG_OK) {
        for (i = 0; i < stn; i++)                           /* symmetric part */
            for (j = 0; j < stn; j++)
                cov[i * stn + j] = (out[i * stn + j] + out[j * stn + i]) / 2;
    } else if (st != MVG_ECALLBACK && st != MVG_ENOTPD) {
        st = MVG_ENONFINITE;
    }
    mvg_arena_reset(ws, mark);
    return st;
}

size_t mvg_ba_shared_covariance_workspace(const mvg_ba_problem *pb, int n_obs,
                                          const mvg_ba_options *o)
{
    mvg_ba_options oc;
    size_t w;
    int st;
    ba_cov_options(o, &oc);
    w = mvg_ba_workspace_bound(pb, n_obs, &oc);
    st = pb ? (pb->shared_tan ? pb->shared_tan : pb->shared_dim) : 0;
    if (w == 0 || w == SIZE_MAX || st <= 0) return w == SIZE_MAX ? w : 0;
    return mvg_size_add(w, mvg_ws_reals(mvg_size_mul((size_t)st, (size_t)st)));
}

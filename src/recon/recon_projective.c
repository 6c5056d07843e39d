/* src/recon/recon_projective.c - projective reconstruction with missing
 * data (Hartley §6, §10 step 1): initial pair from F, resection, homogeneous
 * triangulation, projective bundle adjustment with (I | 0) held fixed. */
#include <stddef.h>
#include <string.h>
#include "mvg/recon.h"
#include "mvg/ba.h"
#include "mvg/fundamental.h"
#include "mvg/normalize.h"
#include "mvg/svd.h"
#include "mvg/qr.h"
#include "mvg/mat3.h"
#include "recon_internal.h"
#include "recon_proj.h"

#define PROJ_ATTEMPTS 3   /* robust starts from different initial pairs */

/* When a bundle before the final one stops: a relative cost decrease of
 * at most PROJ_STEP_FTOL in a step (mvg_ba_options.ftol).  These bundles -
 * the whole-scene and local ones between resections, and the final
 * route's Cauchy pass, which is run for its verdicts only - seed later
 * steps: the next resections and triangulations, the re-test against the
 * threshold (a few sigma), the final least-squares bundle (ftol 1e-12),
 * which converges whatever they leave.  Their LM steps after the first
 * two or three lower the cost by 1e-4 - 1e-6 of it; those are not taken.
 * Measured (issue 22): 15 x 50 3-4 solves -> 2-3 per bundle, 481.9 M ->
 * 399.4 M x86 instructions for the whole run; `make tables` RUNS=50 and
 * the robust benchmark's verdicts unchanged (docs/bench/pipeline.md). */
#define PROJ_STEP_FTOL MVG_R(1e-4)

/* The damping the final least-squares bundles start with (Hartley §4.2
 * starts at 1e-3, mvg_ba_options_default).  They start where the Cauchy
 * pass, or the least-squares bundle before a re-test, has just converged
 * for nearly the same cost, so the first steps need next to no damping; a
 * step that does not lower the cost raises lambda tenfold as always.
 * Measured (issue 22): 15 x 50 4 -> 3 solves for the same cost to 12
 * digits; 100 x 5000 6 + 5 -> 4 + 3 full-size solves.  The least-squares
 * bundle of the final route without a gross error starts with it too
 * (proj_robust_final, session 9), and so do the intermediate bundles of
 * the robust route (PROJ_STEP_MODEL). */
#define PROJ_WARM_LAMBDA0 MVG_R(1e-5)

void mvg_recon_projective_options_default(mvg_recon_projective_options *o)
{
    if (!o) return;
    o->min_shared = 8;
    o->min_resection = 6;
    o->pair_iter = 30;
    o->step_iter = 10;
    o->final_iter = 100;
    o->step_first = 10;     /* Table 1, Table 2 to 10 views, the house: as before */
    o->step_growth = MVG_R(0.5);
    o->max_ray_ratio = MVG_R(0.1);
    o->solver = MVG_BA_DENSE;
    o->robust = 1;
    o->inlier_threshold = 0;
    o->seed = 1;
    o->ransac_iter = 4000;
    o->min_inlier_ratio = MVG_R(0.5);
}

static mvg_status proj_opts_check(const mvg_recon_projective_options *o)
{
    if (o->min_shared < 8 || o->min_resection < 6 || o->pair_iter < 0 || o->step_iter < 0 ||
        o->final_iter < 0 || !isfinite(o->max_ray_ratio) || !(o->max_ray_ratio > 0) ||
        o->step_first < 2 || !isfinite(o->step_growth) || o->step_growth < 0 ||
        !mvg__recon_solver_ok(o->solver) || !isfinite(o->inlier_threshold) ||
        o->inlier_threshold < 0 || o->ransac_iter < 1 || !isfinite(o->min_inlier_ratio) ||
        o->min_inlier_ratio < 0 || o->min_inlier_ratio >= 1)
        return MVG_EINVAL;
    return MVG_OK;
}

/* ----------------------------------------------- homogeneous DLT helpers
 * (mvg_triangulate_dlt and mvg_resection_dlt of the geom layer work with
 * Euclidean points; a projective frame needs homogeneous ones, so these two
 * small variants live here.) */

size_t mvg__tri_h_workspace(int nv)
{
    return mvg_size_add(mvg_ws_reals(mvg_size_mul((size_t)nv, 8)),
                        mvg_null_vector_workspace(2 * nv, 4));
}

/* X (4, unit) from k views: cameras Ps[v] (12 each, pointers), points
 * x[2v..2v+1].  *ratio = smallest / second singular value. */
mvg_status mvg__tri_h(int k, const mvg_real *const *Ps, const mvg_real *x, mvg_real X[4],
                      mvg_real *ratio, mvg_arena *ws)
{
    mvg_real *A, smin;
    size_t mark = mvg_arena_mark(ws);
    int v, c;
    mvg_status st;
    A = mvg_arena_reals(ws, (size_t)k * 8);
    if (!A) return MVG_ENOMEM;
    for (v = 0; v < k; v++) {
        const mvg_real *P = Ps[v];
        int r;
        for (r = 0; r < 2; r++) {
            mvg_real *row = A + 8 * v + 4 * r, n = 0;
            for (c = 0; c < 4; c++) {
                row[c] = x[2 * v + r] * P[8 + c] - P[4 * r + c];
                n += row[c] * row[c];
            }
            n = MVG_M(sqrt)(n);
            if (n > 0)
                for (c = 0; c < 4; c++) row[c] /= n;
        }
    }
    st = mvg_null_vector(2 * k, 4, A, 4, X, &smin, ratio, ws);
    mvg_arena_reset(ws, mark);
    return st;
}

/* The DLT resection's system (Hartley §6): for each point two rows of
 * A p = 0 (2n x 12, p the rows p1 | p2 | p3 of P),
 *   u (p3 . X) - p1 . X = 0,  v (p3 . X) - p2 . X = 0,
 * i.e. [-X 0 uX] and [0 -X vX].  P is its unit null vector (the smallest
 * right singular vector).  Beyond six points the 2n x 12 matrix is first
 * reduced to a 12 x 12 triangle R with the same singular values and right
 * vectors (R = Q^T A, Q orthogonal), using its zeros and its twice-repeated
 * X block: the rows [-X 0 uX] and [0 -X vX] are two row blocks that share
 * the block X, so one Householder QR of X (n x 4, Q1^T X = [Rx; 0]) applied
 * to the columns uX and vX gives Q1^T [X uX] = [Rx U1; 0 U2] and Q1^T [X vX]
 * = [Rx V1; 0 V2]; then the QR of [U2; V2] (2(n - 4) x 4) gives R33:
 *   R = [-Rx 0 U1; 0 -Rx V1; 0 0 R33]
 * (the blocks' row order and signs do not change the singular vectors).
 * That is ~160 n flops instead of the ~580 n of the Householder QR of the
 * whole matrix (mvg_null_vector's reduction), the same backward-stable
 * orthogonal reduction.  Up to six points the square (or wide) system goes
 * to mvg_null_vector as it is.  Measured (issue 22, session 9, 15 x 50):
 * mvg__resect_h 4.94 -> 3.51 M x86 instructions (13 calls), the final
 * cost and Delta1 the same.  In double only (RESECT_STRUCTURED): in float
 * the same rounding-level change moves a weakly determined calibration
 * (test_calib_select's common-axis scene) into another basin; float keeps
 * the whole system and its results as before. */
#define RESECT_SQUARE 6   /* points up to which A goes to mvg_null_vector as it is */
#define RESECT_STRUCTURED (MVG_EPS < MVG_R(1e-10))   /* double */

/* the allocation plan of mvg__resect_h (and of its size query): n > 6
 * (double):
 * B = [X | uX | vX] (n x 12), S = [U2; V2] (2(n - 4) x 4), R (12 x 12), the
 * reflectors' tau (4 + 4), then mvg_null_vector's room for R; else A (2n x
 * 12) and mvg_null_vector's room for it */
static mvg_status resect_plan(int n, mvg_arena *ws, mvg_real **B, mvg_real **S, mvg_real **R,
                              mvg_real **tau)
{
    if (n <= RESECT_SQUARE || !RESECT_STRUCTURED) {
        *B = mvg_arena_reals(ws, mvg_size_mul((size_t)n, 24));
        *S = *R = *tau = NULL;
        if (!*B) return MVG_ENOMEM;
        return mvg_arena_need(ws, mvg_null_vector_workspace(2 * n, 12));
    }
    *B = mvg_arena_reals(ws, mvg_size_mul((size_t)n, 12));
    *S = mvg_arena_reals(ws, mvg_size_mul((size_t)n - 4, 8));
    *R = mvg_arena_reals(ws, 144);
    *tau = mvg_arena_reals(ws, 8);
    if (!*B || !*S || !*R || !*tau) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_null_vector_workspace(12, 12));
}

size_t mvg__resect_h_workspace(int n)
{
    mvg_arena a;
    mvg_real *B, *S, *R, *tau;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, resect_plan(n, &a, &B, &S, &R, &tau));
}

/* y (m entries, stride ld) <- H^T y for the Householder reflector k of an
 * mvg_qr_factor'ed m x nc matrix F (v_k below the diagonal of column k,
 * implicit 1 at (k, k)): y -= tau (v . y) v */
static void resect_reflect(int m, int k, const mvg_real *F, int ldf, mvg_real tau,
                           mvg_real *y, int ld)
{
    mvg_real d = y[(size_t)k * ld];
    int i;
    for (i = k + 1; i < m; i++) d += F[(size_t)i * ldf + k] * y[(size_t)i * ld];
    d *= tau;
    y[(size_t)k * ld] -= d;
    for (i = k + 1; i < m; i++) y[(size_t)i * ld] -= d * F[(size_t)i * ldf + k];
}

/* P (12) from n >= 6 homogeneous points X (4 each, unit) and images x.
 * *ratio as above. */
mvg_status mvg__resect_h(int n, const mvg_real *X, const mvg_real *x, mvg_real P[12],
                         mvg_real *ratio, mvg_arena *ws)
{
    mvg_real *A, *S, *R, *tau, smin;
    size_t mark = mvg_arena_mark(ws);
    int i, c, k;
    mvg_status st;
    if (n < 0 || (n > 0 && (!X || !x))) return MVG_EINVAL;
    if (resect_plan(n, ws, &A, &S, &R, &tau) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    if (n <= RESECT_SQUARE || !RESECT_STRUCTURED) {
        for (i = 0; i < n; i++) {
            const mvg_real *Xi = X + 4 * i;
            mvg_real u = x[2 * i], v = x[2 * i + 1];
            mvg_real *r0 = A + 24 * i, *r1 = r0 + 12;
            for (c = 0; c < 4; c++) {
                /* u (p3 . X) - p1 . X = 0,  v (p3 . X) - p2 . X = 0 */
                r0[c] = -Xi[c]; r0[4 + c] = 0; r0[8 + c] = u * Xi[c];
                r1[c] = 0; r1[4 + c] = -Xi[c]; r1[8 + c] = v * Xi[c];
            }
        }
        st = mvg_null_vector(2 * n, 12, A, 12, P, &smin, ratio, ws);
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* B = [X | uX | vX]; the QR of its first four columns (in place) and
     * its reflectors applied to the other eight */
    for (i = 0; i < n; i++) {
        const mvg_real *Xi = X + 4 * i;
        mvg_real u = x[2 * i], v = x[2 * i + 1], *b = A + 12 * i;
        for (c = 0; c < 4; c++) {
            b[c] = Xi[c];
            b[4 + c] = u * Xi[c];
            b[8 + c] = v * Xi[c];
        }
    }
    st = mvg_qr_factor(n, 4, A, 12, tau);
    if (st != MVG_OK) {                       /* NaN / Inf input */
        mvg_arena_reset(ws, mark);
        return st;
    }
    for (k = 0; k < 4; k++)
        for (c = 4; c < 12; c++) resect_reflect(n, k, A, 12, tau[k], A + c, 12);
    /* S = [U2; V2], its R33 (in place) */
    for (i = 4; i < n; i++)
        for (c = 0; c < 4; c++) {
            S[4 * (i - 4) + c] = A[12 * i + 4 + c];
            S[4 * (n - 4 + i - 4) + c] = A[12 * i + 8 + c];
        }
    st = mvg_qr_factor(2 * (n - 4), 4, S, 4, tau + 4);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* R = [-Rx 0 U1; 0 -Rx V1; 0 0 R33] */
    for (i = 0; i < 144; i++) R[i] = 0;
    for (i = 0; i < 4; i++)
        for (c = 0; c < 4; c++) {
            mvg_real rx = c >= i ? -A[12 * i + c] : 0;
            R[12 * i + c] = rx;
            R[12 * (4 + i) + 4 + c] = rx;
            R[12 * i + 8 + c] = A[12 * i + 4 + c];
            R[12 * (4 + i) + 8 + c] = A[12 * i + 8 + c];
            R[12 * (8 + i) + 8 + c] = c >= i ? S[4 * i + c] : 0;
        }
    st = mvg_null_vector(12, 12, R, 12, P, &smin, ratio, ws);
    mvg_arena_reset(ws, mark);
    return st;
}

/* --------------------------------------------------- projective bundle */

/* The camera pairs of the bundles' reduced systems in their Kronecker
 * form (mvg_ba_problem.cam_held, ba.h: the chart's camera is a linear
 * camera, Jc = A (x) X^T): in double.  Float keeps the 2 x 11 blocks and
 * their rank-2 updates, as before: the calibration selection's float
 * tests (test_calib_select: test_common_axis_one_pp,
 * test_alternatives_plausible) flip to another basin on stage 1's
 * rounding-level change (docs/bench/pipeline.md "Kronecker camera blocks,
 * session 10"), as recon.h's step rules are double-only.  So does
 * MVG_BA_CG in double (proj_kron). */
#ifndef MVG_REAL_FLOAT
#define PROJ_KRON 1
/* the bundles give the Kronecker form (cam_held) to the solvers that form
 * the whole reduced matrix; MVG_BA_CG (the small-RAM solver: no stored
 * Jacobian, only the diagonal blocks) keeps the 2 x 11 blocks, as before.
 * The one rule for the bundles (proj_ba_problem, mvg__recon_project) and
 * their size query (proj_ba_bytes). */
static int proj_kron(mvg_ba_solver s)
{
    return s != MVG_BA_CG;
}
#endif

/* The bundles' charts (11-parameter cameras, 3-parameter points).  The
 * cost is invariant to the scale of each P and each X, so a 12 x 4
 * additive parameterization leaves one free direction per camera and per
 * point that only the damping holds (Hartley §6 notes the scale
 * ambiguity).  Each bundle instead holds, for every free camera, the entry
 * of P of largest magnitude at its start fixed (cfix, an index 0..11) and
 * steps the other eleven additively; likewise each point's largest entry
 * (pfix, 0..3) and the other three.  P with P_m fixed at its largest value
 * is a chart of the projective camera around the start (P_m stays away
 * from 0 along any step that could be taken before another entry
 * outgrows it; the bundles renormalize afterwards).  The reduced camera
 * system shrinks from 12 to 11 unknowns a camera (the Schur rank-2 updates
 * by 121/144, the Cholesky by (11/12)^3) and each point block from 4 x 4
 * to 3 x 3.  Tangent coordinate j of a block maps to the ambient entry
 * j + (j >= m). */
static void proj_charts(proj_ctx *c)
{
    int k, i;
    for (k = 0; k < c->nv; k++) {
        const mvg_real *P = c->x + 12 * k;
        int m = 0;
        for (i = 1; i < 12; i++)
            if (MVG_M(fabs)(P[i]) > MVG_M(fabs)(P[m])) m = i;
        c->cfix[k] = (unsigned char)m;
    }
    for (k = 0; k < c->np; k++) {
        const mvg_real *X = c->x + 12 * c->nv + 4 * k;
        int m = 0;
        for (i = 1; i < 4; i++)
            if (MVG_M(fabs)(X[i]) > MVG_M(fabs)(X[m])) m = i;
        c->pfix[k] = (unsigned char)m;
    }
}

void mvg__recon_obs_xy(const proj_ctx *c, int k, mvg_real xy[2])
{
    if (c->bobs) {
        xy[0] = c->bobs[k].x[0];
        xy[1] = c->bobs[k].x[1];
    } else {
        const mvg_obs *o = &c->t->obs[k];
        const mvg_real *T = c->T;
        xy[0] = T[0] * o->x + T[1] * o->y + T[2];
        xy[1] = T[3] * o->x + T[4] * o->y + T[5];
    }
}

/* the mvg_ba_problem `plus`: the chart's additive step, the held entry
 * unchanged */
static int proj_plus(void *user, mvg_ba_block kind, int index, const mvg_real *x,
                     const mvg_real *d, mvg_real *xn)
{
    const proj_ctx *c = (const proj_ctx *)user;
    int n = kind == MVG_BA_CAMERA ? 12 : 4, i, j;
    int m = kind == MVG_BA_CAMERA ? c->cfix[index] : c->pfix[index];
    for (i = 0, j = 0; i < n; i++) xn[i] = i == m ? x[i] : x[i] + d[j++];
    return 0;
}

/* u = (P X)_{1,2} / (P X)_3; NaN on the principal plane (a rejected step).
 * With the Jacobians (a bundle: user is the context) they are of the
 * charts above: 2 x 11 for the camera, 2 x 3 for the point. */
int mvg__recon_project(void *user, int k, int cam, int pt, const mvg_real *shared,
                      const mvg_real *P, const mvg_real *X, mvg_real pred[2],
                      mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    mvg_real y[3], w, h[2][4];
    int r, c, mp;
    const proj_ctx *ctx = (const proj_ctx *)user;
    (void)shared; (void)Js;
    if (ctx && ctx->cmap) k = ctx->cmap[k];   /* the compact list's entry k */
    if (ctx && (!ctx->vok[cam] || !ctx->pok[pt] || (ctx->act && !ctx->act[k]))) {
        /* an observation of a view or track not (yet) estimated, or one
         * rejected as an outlier: zero
         * residual, zero Jacobian - it adds exactly nothing to the bundle,
         * so the bundles take the whole list and no copy of the active
         * part is made */
        mvg__recon_obs_xy(ctx, k, pred);
        if (Jc)
            for (r = 0; r < 22; r++) Jc[r] = 0;
        if (Jp)
            for (r = 0; r < 6; r++) Jp[r] = 0;
        return 0;
    }
    for (r = 0; r < 3; r++)
        y[r] = P[4 * r] * X[0] + P[4 * r + 1] * X[1] + P[4 * r + 2] * X[2] + P[4 * r + 3] * X[3];
    if (y[2] == 0) {
        pred[0] = pred[1] = (mvg_real)NAN;
        return 0;
    }
    pred[0] = y[0] / y[2];
    pred[1] = y[1] / y[2];
    if (!Jc || !ctx) return 0;
    /* double with the dense / CHOLMOD solvers (proj_kron): the camera in
     * its chart is a linear camera (mvg_ba_problem.cam_held,
     * proj_ba_problem): Jc gets A = d pred / d y = [1 0 -u; 0 1 -v] / y3
     * (2 x 3), from which the solver forms its products with d pred / d P
     * = A (x) X^T without the held column; float and MVG_BA_CG: the 2 x
     * 11 block itself.  d pred_r / d X = (P_r - pred_r P_3) / y3, the
     * chart's columns: the held entry's dropped */
    w = 1 / y[2];
    for (r = 0; r < 2; r++)
        for (c = 0; c < 4; c++) h[r][c] = (P[4 * r + c] - pred[r] * P[8 + c]) * w;
#ifdef PROJ_KRON
    if (proj_kron(ctx->solver)) {
        Jc[0] = w;
        Jc[1] = 0;
        Jc[2] = -pred[0] * w;
        Jc[3] = 0;
        Jc[4] = w;
        Jc[5] = -pred[1] * w;
    } else
#endif
    {   /* float and MVG_BA_CG: the 12 x 4 Jacobian (d pred_r / d P: row r
         * of P gets X / y3, row 3 -pred_r X / y3), then the chart's
         * columns: the held entry's dropped */
        mvg_real g[2][12];
        int mc = ctx->cfix[cam];
        for (r = 0; r < 2; r++) {
            for (c = 0; c < 12; c++) g[r][c] = 0;
            for (c = 0; c < 4; c++) {
                g[r][4 * r + c] = X[c] * w;
                g[r][8 + c] = -pred[r] * X[c] * w;
            }
        }
        for (r = 0; r < 2; r++) {
            for (c = 0; c < mc; c++) Jc[11 * r + c] = g[r][c];
            for (c = mc + 1; c < 12; c++) Jc[11 * r + c - 1] = g[r][c];
        }
    }
    mp = ctx->pfix[pt];
    for (r = 0; r < 2; r++) {
        for (c = 0; c < mp; c++) Jp[3 * r + c] = h[r][c];
        for (c = mp + 1; c < 4; c++) Jp[3 * r + c - 1] = h[r][c];
    }
    return 0;
}


/* The bundle's list of observations: the whole list and its by-track
 * index where there is no room for a second one (MVG_BA_CG, the small-RAM
 * solver: cobs and bobs NULL, the input's list read through T), else the
 * active observations alone - those of an estimated view and point not
 * rejected as outliers - copied in their order to cobs with their index into bobs in cmap and their by-point
 * index (cptr, cidx).  The observations left out predict themselves with a
 * zero Jacobian (mvg__recon_project) and add exact zeros to every sum of
 * the solver, so both lists give the same bundle; the compact one spares
 * the solver their rows (before every view is estimated most of the list,
 * 2/3 of it at the fifth of 15 views).  Returns the list's length. */
static int proj_ba_list(proj_ctx *c)
{
    int k, j, n = 0;
    if (!c->cobs) return c->no;
    for (j = 0; j <= c->np; j++) c->cptr[j] = 0;
    for (k = 0; k < c->no; k++) {
        const mvg_obs *o = &c->t->obs[k];
        if (!c->vok[o->view] || !c->pok[o->track] || (c->act && !c->act[k])) continue;
        c->cobs[n] = c->bobs[k];   /* (cobs only beside bobs: proj_plan) */
        c->cmap[n++] = k;
        c->cptr[o->track + 1]++;
    }
    for (j = 0; j < c->np; j++) c->cptr[j + 1] += c->cptr[j];
    for (k = 0; k < n; k++) c->cidx[c->cptr[c->cobs[k].point]++] = k;
    for (j = c->np; j > 0; j--) c->cptr[j] = c->cptr[j - 1];
    c->cptr[0] = 0;
    return n;
}

static void proj_ba_problem(proj_ctx *c, mvg_ba_problem *pb, int n_obs)
{
    memset(pb, 0, sizeof *pb);
    pb->n_cams = c->nv;
    pb->n_points = c->np;
    pb->cam_dim = 12;
    pb->point_dim = 4;
    pb->cam_tan = 11;
    pb->point_tan = 3;
    pb->n_obs = n_obs;
    pb->project = mvg__recon_project;
    pb->plus = proj_plus;
    pb->user = c;
    pb->fixed_cams = c->fcam;
    pb->fixed_points = c->fpt;
#ifdef PROJ_KRON
    if (proj_kron(c->solver)) pb->cam_held = c->cfix;   /* the charts: linear cameras (ba.h) */
#endif
    if (c->cobs) {
        pb->obs = c->cobs;
        pb->point_ptr = c->cptr;
        pb->point_obs = c->cidx;
    } else {
        /* the whole list in observation order: the by-track index is the
         * by-point one; without bobs (MVG_BA_CG) the input's own list,
         * measured through T (obs_map: the same bits as bobs) */
        pb->obs = c->bobs ? c->bobs : (const mvg_ba_obs *)(const void *)c->t->obs;
        pb->obs_map = c->bobs ? NULL : c->T;
        pb->point_ptr = c->tptr;
        pb->point_obs = c->tobs;
    }
}

/* fixed flags of the bundle: views and tracks not (yet) estimated, and
 * the reference view */
static void proj_ba_fill(proj_ctx *c)
{
    int k;
    for (k = 0; k < c->nv; k++) c->fcam[k] = (unsigned char)(!c->vok[k] || k == c->ref);
    for (k = 0; k < c->np; k++) c->fpt[k] = (unsigned char)!c->pok[k];
}

/* RMS reprojection error (normalized units) over the active observations */
static mvg_real proj_rms(const proj_ctx *c)
{
    mvg_real ss = 0;
    int k, n = 0;
    for (k = 0; k < c->no; k++) {
        const mvg_obs *o = &c->t->obs[k];
        mvg_real pred[2], xy[2], d0, d1;
        if (!c->vok[o->view] || !c->pok[o->track] || (c->act && !c->act[k])) continue;
        mvg__recon_project(NULL, k, 0, 0, NULL, c->x + 12 * o->view, c->x + 12 * c->nv + 4 * o->track,
                     pred, NULL, NULL, NULL);
        mvg__recon_obs_xy(c, k, xy);
        d0 = pred[0] - xy[0];
        d1 = pred[1] - xy[1];
        ss += d0 * d0 + d1 * d1;
        n++;
    }
    return n ? MVG_M(sqrt)(ss / (mvg_real)n) : 0;
}

/* The intermediate bundles of the robust route (after an added view, whole
 * or local: they seed the next resections and re-tests, the final bundles
 * converge whatever they leave) start warm (PROJ_WARM_LAMBDA0: every view
 * but the new one sits at the last bundle's optimum) and stop after their
 * first step when it was the step its quadratic model predicted: the
 * actual decrease within PROJ_STEP_MODEL sigma^2 of the predicted one
 * (actual / rho, rho the gain ratio of the step; sigma the noise estimate
 * of the last re-test, in the residuals' units).  With lambda 1e-5 the
 * step is the Gauss-Newton one to 1e-5 of the diagonal, so its model's
 * minimum is the Gauss-Newton point; a model that held along the step
 * leaves a decrease of about its own error to a second step.  Otherwise
 * (the model was off, a robust loss, no sigma yet) the bundle goes on as
 * before, from the damping the first step left, with the same stop
 * (ftol, max_iter).  Measured (issue 22, session 9, 15 x 50): the model
 * matched to 0.01-0.33 sigma^2 and the second steps left out would have
 * lowered the cost by 0-0.13 sigma^2; 14 -> 6 solves, the final cost and
 * Delta1 the same; stage 1 58.65 -> 48.77 M x86 instructions.  In double
 * only (PROJ_STEP_RULE), as PROJ_FINAL_EPS: in float the Oxford house's
 * default run (test_calib_select's test_house_default) then lands its
 * calibration search in the full model's implausible basin; float keeps
 * the bundles as before. */
#define PROJ_STEP_MODEL MVG_R(1.0)
#define PROJ_STEP_RULE (MVG_EPS < MVG_R(1e-10))   /* double */

/* whether the first step r of an intermediate bundle ends it (above) */
static int proj_step_done(const proj_ctx *c, const mvg_ba_report *r)
{
    mvg_real d = r->initial_cost - r->final_cost, rho = r->gain_ratio;
    if (r->termination != MVG_BA_MAX_ITER) return 1;   /* it stopped on its own */
    if (!(rho > 0) || !(d > 0)) return 0;
    return MVG_M(fabs)(d - d / rho) <= PROJ_STEP_MODEL * c->sigma * c->sigma;
}

/* The bundle over the whole scene (local < 0), or a local one over view
 * `local` alone: that camera and the points it sees free, every other
 * camera and point fixed (so the reduced system is that camera's 12 x 12
 * block and the other observations of its points only fill the point
 * blocks). step:
 * an intermediate bundle of the robust route (PROJ_STEP_MODEL above). */
static mvg_status proj_bundle_in(proj_ctx *c, int max_iter, mvg_real ftol, int local,
                                 int step, mvg_ba_report *rep)
{
    mvg_ba_problem pb;
    mvg_ba_options bo;
    mvg_ba_report r;
    int n, k;
    mvg_status st;
    if (max_iter <= 0) return MVG_OK;
    proj_ba_fill(c);
    if (local >= 0) {
        for (k = 0; k < c->nv; k++) c->fcam[k] = (unsigned char)(k != local || k == c->ref);
        for (k = 0; k < c->np; k++) c->fpt[k] = 1;
        for (k = c->vptr[local]; k < c->vptr[local + 1]; k++) {
            int o = c->vobs[k], tr = c->t->obs[o].track;
            if (c->pok[tr] && (!c->act || c->act[o])) c->fpt[tr] = 0;
        }
    }
    proj_charts(c);
    proj_ba_problem(c, &pb, proj_ba_list(c));
    mvg_ba_options_default(&bo);
    bo.solver = c->solver;
    bo.cg_tol = MVG_R(1e-3);   /* MVG_BA_CG: inexact LM steps; the same results as the
                                  dense solve on the 100-scene sweep (footprint.md) */
    bo.max_iter = max_iter;
    bo.ftol = ftol;
    /* a trial point evaluated with its Jacobian rows (dense / CHOLMOD; ba.h:
     * the same arithmetic, fewer passes): the steps of these bundles are
     * nearly all taken, and a one-step bundle (below) then needs no second
     * pass over the observations for the gradient at the point it ends on */
    bo.trial_jacobian = PROJ_STEP_RULE;
    if (c->lambda0 > 0) bo.lambda0 = c->lambda0;
    if (c->act && c->loss != MVG_BA_LOSS_NONE) {
        /* Cauchy at a = 2.385 sigma (95% efficiency at the Gaussian) */
        bo.loss = c->loss;
        bo.loss_scale = c->thr * (MVG_R(2.385) / MVG__RECON_THR_MULT);
    }
    if (step && PROJ_STEP_RULE && max_iter > 1 && c->sigma > 0 && bo.loss == MVG_BA_LOSS_NONE) {
        /* an intermediate bundle: warm, and one step when it was the model's */
        if (!(c->lambda0 > 0)) bo.lambda0 = PROJ_WARM_LAMBDA0;
        bo.max_iter = 1;
        st = mvg_ba_solve(&pb, &bo, c->x, &r, c->ws);
        if ((st == MVG_OK || st == MVG_ENOCONV) && r.iterations == 1 && !proj_step_done(c, &r)) {
            /* (the first step's counts kept in scalars, not a second
             * report: the stack of the microcontroller builds) */
            mvg_real c0 = r.initial_cost;
            int n0 = r.n_solves, j0 = r.n_rejected, l0 = r.n_linear_solves;
            bo.max_iter = max_iter - 1;
            bo.lambda0 = r.lambda;            /* where the first step left it */
            st = mvg_ba_solve(&pb, &bo, c->x, &r, c->ws);
            if (st == MVG_OK || st == MVG_ENOCONV) {
                r.initial_cost = c0;
                r.iterations += 1;
                r.n_solves += n0;
                r.n_rejected += j0;
                r.n_linear_solves += l0;
            }
        }
    } else {
        st = mvg_ba_solve(&pb, &bo, c->x, &r, c->ws);
    }
    if (rep) *rep = r;
    if (st == MVG_ENOCONV) st = MVG_OK;
    /* unit scale for cameras (but the reference) and points */
    for (k = 0; k < c->nv; k++) {
        mvg_real *P = c->x + 12 * k, nn = 0;
        int i;
        if (c->fcam[k]) continue;            /* estimated, free views only */
        for (i = 0; i < 12; i++) nn += P[i] * P[i];
        nn = MVG_M(sqrt)(nn);
        if (nn > 0)
            for (i = 0; i < 12; i++) P[i] /= nn;
    }
    for (k = 0; k < c->np; k++) {
        mvg_real *X = c->x + 12 * c->nv + 4 * k, nn;
        if (c->fpt[k]) continue;
        nn = MVG_M(sqrt)(X[0] * X[0] + X[1] * X[1] + X[2] * X[2] + X[3] * X[3]);
        if (nn > 0)
            for (n = 0; n < 4; n++) X[n] /= nn;
    }
    return st;
}

static mvg_status proj_bundle(proj_ctx *c, int max_iter, mvg_real ftol, mvg_ba_report *rep)
{
    return proj_bundle_in(c, max_iter, ftol, -1, 0, rep);
}

/* triangulate track j from its estimated views (>= 2) */
static mvg_status proj_triangulate(proj_ctx *c, int j, mvg_real max_ratio)
{
    mvg_real *xs, X[4], ratio;
    int k, n = 0;
    mvg_status st;
    size_t mark = mvg_arena_mark(c->ws);
    xs = mvg_arena_reals(c->ws, 2 * (size_t)(c->tptr[j + 1] - c->tptr[j]));
    if (!xs) return MVG_ENOMEM;
    for (k = c->tptr[j]; k < c->tptr[j + 1]; k++) {
        int o = c->tobs[k], v = c->t->obs[o].view;
        if (!c->vok[v]) continue;
        c->Ps[n] = c->x + 12 * v;
        mvg__recon_obs_xy(c, o, xs + 2 * n);
        n++;
    }
    st = n < 2 ? MVG_EDEGENERATE : mvg__tri_h(n, c->Ps, xs, X, &ratio, c->ws);
    mvg_arena_reset(c->ws, mark);
    if (st != MVG_OK) return st == MVG_ENOMEM ? st : MVG_OK;
    if (!(ratio < max_ratio)) return MVG_OK;
    for (k = 0; k < 4; k++) c->x[12 * c->nv + 4 * j + k] = X[k];
    c->pok[j] = 1;
    return MVG_OK;
}

/* initial pair: most shared tracks; among those within 90% of the most,
 * the largest mean displacement.  Returns the shared count (0: none). */
static int proj_pair(proj_ctx *c, int *pa, int *pb, int *cnt, mvg_real *disp)
{
    int a, b, k, j, best = 0, ba = -1, bb = -1;
    mvg_real bd = -1;
    for (k = 0; k < c->nv * c->nv; k++) cnt[k] = 0;
    for (j = 0; j < c->np; j++)
        for (k = c->tptr[j]; k < c->tptr[j + 1]; k++) {
            int l, va = c->t->obs[c->tobs[k]].view;
            for (l = k + 1; l < c->tptr[j + 1]; l++) {
                int vb = c->t->obs[c->tobs[l]].view;
                if (va < vb) cnt[va * c->nv + vb]++;
                else cnt[vb * c->nv + va]++;
            }
        }
    for (k = 0; k < c->nv * c->nv; k++)
        if (cnt[k] > best) best = cnt[k];
    if (best == 0) return 0;
    for (a = 0; a < c->nv; a++)
        for (b = a + 1; b < c->nv; b++) {
            int s = cnt[a * c->nv + b], n = 0;
            mvg_real d = 0;
            if (10 * s < 9 * best) continue;
            /* displacement: view b's coordinates per track into disp */
            for (k = c->vptr[b]; k < c->vptr[b + 1]; k++) {
                int o = c->vobs[k];
                mvg__recon_obs_xy(c, o, disp + 2 * c->t->obs[o].track);
            }
            for (j = 0; j < c->np; j++) c->fpt[j] = 0;
            for (k = c->vptr[b]; k < c->vptr[b + 1]; k++) c->fpt[c->t->obs[c->vobs[k]].track] = 1;
            for (k = c->vptr[a]; k < c->vptr[a + 1]; k++) {
                int o = c->vobs[k], tr = c->t->obs[o].track;
                mvg_real dx, dy, xy[2];
                if (!c->fpt[tr]) continue;
                mvg__recon_obs_xy(c, o, xy);
                dx = xy[0] - disp[2 * tr];
                dy = xy[1] - disp[2 * tr + 1];
                d += MVG_M(sqrt)(dx * dx + dy * dy);
                n++;
            }
            if (n) d /= (mvg_real)n;
            if (d > bd) {
                bd = d;
                ba = a;
                bb = b;
            }
        }
    *pa = ba;
    *pb = bb;
    return cnt[ba * c->nv + bb];
}

mvg_status mvg__recon_normalize_obs(const mvg_tracks *t, mvg_ba_obs *obs, mvg_real T[9])
{
    /* the x of whole mvg_ba_obs records at a stride of sizeof(mvg_ba_obs)
     * reals: a whole number (checked at compile time) */
    typedef char obs_stride_is_whole_reals[sizeof(mvg_ba_obs) % sizeof(mvg_real) == 0 ? 1 : -1];
    const int ld = (int)(sizeof(mvg_ba_obs) / sizeof(mvg_real));
    int k, n = t->n_obs;
    mvg_real *x0 = n > 0 ? obs[0].x : NULL;
    mvg_status st;
    (void)sizeof(obs_stride_is_whole_reals);
    for (k = 0; k < n; k++) {
        obs[k].cam = t->obs[k].view;
        obs[k].point = t->obs[k].track;
        obs[k].x[0] = t->obs[k].x;
        obs[k].x[1] = t->obs[k].y;
    }
    st = mvg_normalize_2d(n, x0, ld, T);
    if (st != MVG_OK) return st;
    return mvg_normalize_apply_2d(T, n, x0, ld, x0, ld);
}

size_t mvg__recon_ba_workspace(mvg_ba_problem *pb, int no, mvg_ba_solver solver)
{
    mvg_ba_options bo;
    size_t w;
    mvg_ba_options_default(&bo);
    bo.solver = solver;
    w = mvg_ba_workspace_bound(pb, no, &bo);
    return w == 0 ? SIZE_MAX : w;
}

int mvg__recon_solver_ok(mvg_ba_solver s)
{
#ifdef MVG_WITH_CHOLMOD
    if (s == MVG_BA_CHOLMOD) return 1;
#endif
    /* MVG_BA_AUTO: every bundle here has the problem's full n_cams (fixed
     * flags, not fewer cameras), so mvg_ba_solve and the size queries
     * resolve it alike */
    return s == MVG_BA_DENSE || s == MVG_BA_CG || s == MVG_BA_AUTO;
}

static size_t proj_ba_bytes(int nv, int np, int no, mvg_ba_solver solver)
{
#ifdef PROJ_KRON
    static const unsigned char held = 0;
#endif
    mvg_ba_problem pb;
    memset(&pb, 0, sizeof pb);
    pb.n_cams = nv;
    pb.n_points = np;
    pb.cam_dim = 12;
    pb.point_dim = 4;
    pb.cam_tan = 11;
    pb.point_tan = 3;
    pb.project = mvg__recon_project;
    pb.plus = proj_plus;
    pb.point_ptr = pb.point_obs = &no;     /* given (proj_ba_problem) */
#ifdef PROJ_KRON
    if (proj_kron(solver)) pb.cam_held = &held;   /* given (the bound reads no entry) */
#endif
    return mvg__recon_ba_workspace(&pb, no, solver);
}

/* The allocation plan of mvg_recon_projective (and of its size query):
 * room for the input's validation (released before the rest), the state's
 * blocks, kept to the end (pointers into c), then room for the largest of
 * the steps, which run one after another at that position.  A view sees
 * each track at most once and a track each view at most once
 * (mvg_tracks_validate rejects a repeated (view, track) pair), so the
 * per-view count (a pair's shared tracks, a resection's points) is at most
 * mv = min(np, no) and a track's at most min(nv, no). */
static mvg_status proj_plan(int nv, int np, int no, const mvg_recon_projective_options *o,
                            proj_ctx *c, mvg_arena *ws)
{
    size_t mv = (size_t)(np < no ? np : no), mt = (size_t)(nv < no ? nv : no), mark;
    mvg_status st;
    if ((st = mvg_arena_need(ws, mvg_tracks_validate_workspace(nv, np, no))) != MVG_OK) return st;
    c->vptr = mvg_arena_ints(ws, (size_t)nv + 1);
    c->vobs = mvg_arena_ints(ws, (size_t)no);
    c->tptr = mvg_arena_ints(ws, (size_t)np + 1);
    c->tobs = mvg_arena_ints(ws, (size_t)no);
    c->x = mvg_arena_reals(ws, mvg_size_add(mvg_size_mul(12, (size_t)nv),
                                            mvg_size_mul(4, (size_t)np)));
    c->vok = (unsigned char *)mvg_arena_alloc(ws, mvg_size_mul(4, (size_t)nv));
    c->pok = (unsigned char *)mvg_arena_alloc(ws, mvg_size_mul(3, (size_t)np));
    /* the normalized copy of the observations, but for the small-RAM
     * solver (n_obs x 24 bytes in double): that reads the input through
     * the normalization (mvg__recon_obs_xy, the bundles' obs_map) */
    c->bobs = o->solver == MVG_BA_CG
                  ? NULL
                  : (mvg_ba_obs *)mvg_arena_alloc(ws, mvg_size_mul((size_t)no, sizeof(mvg_ba_obs)));
    c->Ps = (const mvg_real **)mvg_arena_alloc(ws, mvg_size_mul((size_t)nv, sizeof(mvg_real *)));
    c->act = o->robust ? (unsigned char *)mvg_arena_alloc(ws, (size_t)(no > 0 ? no : 1)) : NULL;
    if (!c->vptr || !c->vobs || !c->tptr || !c->tobs || !c->x || !c->vok || !c->pok ||
        (o->solver != MVG_BA_CG && !c->bobs) || !c->Ps || (o->robust && !c->act))
        return MVG_ENOMEM;
    /* the bundles' compact list (proj_ba_list), but for the small-RAM
     * solver: 24 + 12 bytes an observation in double, beside the 2 (11 + 3
     * + 1) reals an observation the other solvers keep */
    c->cobs = NULL;
    c->cmap = c->cptr = c->cidx = NULL;
    if (o->solver != MVG_BA_CG) {
        c->cobs = (mvg_ba_obs *)mvg_arena_alloc(ws, mvg_size_mul((size_t)no, sizeof(mvg_ba_obs)));
        c->cmap = mvg_arena_ints(ws, (size_t)no);
        c->cptr = mvg_arena_ints(ws, (size_t)np + 1);
        c->cidx = mvg_arena_ints(ws, (size_t)no);
        if (!c->cobs || !c->cmap || !c->cptr || !c->cidx) return MVG_ENOMEM;
    }
    mark = mvg_arena_mark(ws);
    /* the bundles (whole and local: the same problem) */
    if ((st = mvg_arena_need(ws, proj_ba_bytes(nv, np, no, o->solver))) != MVG_OK) return st;
    /* the pair's cameras from F */
    if ((st = mvg_arena_need(ws, mvg_fundamental_cameras_workspace())) != MVG_OK) return st;
    if (!o->robust) {
        /* the plain pair: cnt, disp, then x1, x2 and the 8-point F */
        if (!mvg_arena_ints(ws, mvg_size_mul((size_t)nv, (size_t)nv)) ||
            !mvg_arena_reals(ws, mvg_size_mul(2, (size_t)np)) ||
            !mvg_arena_reals(ws, mvg_size_mul(2, mv)) || !mvg_arena_reals(ws, mvg_size_mul(2, mv)))
            return MVG_ENOMEM;
        if ((st = mvg_arena_need(ws, mvg_fundamental_8pt_workspace((int)mv))) != MVG_OK) return st;
        mvg_arena_reset(ws, mark);
        /* a resection: X and x gathered (6 reals a point), the DLT */
        if (!mvg_arena_reals(ws, mvg_size_mul(6, mv))) return MVG_ENOMEM;
        if ((st = mvg_arena_need(ws, mvg__resect_h_workspace(mv > 6 ? (int)mv : 6))) != MVG_OK)
            return st;
        mvg_arena_reset(ws, mark);
        /* a track's triangulation: its images (2 reals a view), the DLT */
        if (!mvg_arena_reals(ws, mvg_size_mul(2, mt))) return MVG_ENOMEM;
        if ((st = mvg_arena_need(ws, mvg__tri_h_workspace(nv))) != MVG_OK) return st;
        mvg_arena_reset(ws, mark);
        return MVG_OK;
    }
    /* robust steps (recon_robust.c) */
    if ((st = mvg_arena_need(ws, mvg__recon_pair_robust_workspace(nv, np, no))) != MVG_OK) return st;
    if ((st = mvg_arena_need(ws, mvg__recon_resect_robust_workspace(nv, np, no))) != MVG_OK)
        return st;
    if ((st = mvg_arena_need(ws, mvg__recon_tri_robust_workspace(nv))) != MVG_OK) return st;
    /* mvg__recon_scale: the residuals, the counts (mvg__recon_gross: the
     * counts alone) */
    if (!mvg_arena_reals(ws, (size_t)(no > 0 ? no : 1)) ||
        !mvg_arena_ints(ws, mvg_size_add((size_t)nv, (size_t)np)))
        return MVG_ENOMEM;
    mvg_arena_reset(ws, mark);
    /* mvg__recon_retest: the counts and the signs (then released before
     * its re-triangulations, covered above) */
    if (!mvg_arena_ints(ws, mvg_size_add((size_t)nv, (size_t)np)) ||
        !mvg_arena_alloc(ws, mvg_size_add((size_t)nv, (size_t)np)))
        return MVG_ENOMEM;
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

size_t mvg_recon_projective_workspace(const mvg_tracks *t,
                                      const mvg_recon_projective_options *o)
{
    mvg_recon_projective_options od;
    mvg_arena m;
    proj_ctx c;
    if (!t || t->n_views < 1 || t->n_tracks < 0 || t->n_obs < 0 || (t->n_obs && !t->obs))
        return MVG_WS_INVALID;
    if (!o) {
        mvg_recon_projective_options_default(&od);
        o = &od;
    }
    if (proj_opts_check(o) != MVG_OK) return MVG_WS_INVALID;
    mvg_arena_init_measure(&m);
    return mvg_arena_query(&m, proj_plan(t->n_views, t->n_tracks, t->n_obs, o, &c, &m));
}

/* the robust bundle, then noise, threshold and every observation again */
static mvg_status proj_robust_bundle(proj_ctx *c, int iter, mvg_real ftol, mvg_real max_ratio,
                                     int sign, int step, mvg_ba_report *rep, int *changed)
{
    mvg_status st = proj_bundle_in(c, iter, ftol, -1, step, rep);
    *changed = 0;
    if (st != MVG_OK) return st;
    st = mvg__recon_scale(c);
    if (st == MVG_OK) st = mvg__recon_retest(c, max_ratio, sign, changed);
    return st;
}

/* The final robust sequence runs its Cauchy pass only when the state it
 * starts from shows a gross error: an active observation (an inlier at
 * the last re-test, or taken in since by a resection or triangulation)
 * whose standardized residual (the re-test's) is above PROJ_GROSS_MULT
 * times the threshold (mvg__recon_gross; 1: 5 sigma).  Without one the
 * re-test would keep every inlier as it is, no observation the fit holds
 * is one the robust loss would discount as an outlier, and least squares
 * on them, then the re-test with the cheirality signs, gives the verdicts
 * (the step bundles before are least squares + re-test too).  With one
 * (views resected since the last whole bundle - 30 x 500 and 100 x 5000
 * -, real corners with heavy-tailed errors - the house -, mismatches) the
 * sequence is the one before this rule, step for step.
 * Measured (issue 22, session 8): 15 x 50 the Cauchy pass and one of the
 * two least-squares bundles left out (6 -> 4 solves, 348.7 M -> 323.0 M
 * x86 instructions for the whole run); `make tables` "=opt" and Delta1
 * medians the same or better, bench_robust the same; tried and dropped:
 * least squares first, then the test on its residuals (and Cauchy from
 * it when it fails): the house's 3-D error 0.0803 -> 0.0830 (threshold
 * 1) or 0.0955 (threshold 2); docs/bench/pipeline.md "Stage 1 (session
 * 8)". */
#define PROJ_GROSS_MULT MVG_R(1.0)

/* ... and only where that test can tell a gross error from the noise.  n
 * active observations of Gaussian noise (2-D, sigma a coordinate: P(r > z
 * sigma) = exp(-z^2 / 2)) put one above z = 5 PROJ_GROSS_MULT sigma with
 * probability ~ n exp(-z^2 / 2): where that is above PROJ_GROSS_ALARM
 * (n > 13,416 at z = 5: no scene of the tables, the house, bench_robust's
 * default scenes or tests/ident) the test says little about gross errors,
 * and at 100 x 5000 (125,000 observations, a false alarm in ~37% of runs
 * on the noise alone) it fired on every seed 1-8, mostly on the views
 * resected since the last whole bundle: the Cauchy pass then cost 4-6
 * solves over the whole scene and the least-squares rounds after it 4-6
 * (8-12 in all), against 5-9 for the least-squares rounds alone, with the
 * same Delta1 and RMS to the printed digits (docs/bench/pipeline.md "100 x 5000, session
 * 11").  There the route without a gross error is taken: least squares,
 * every observation re-tested against the threshold (so a gross error is
 * still found and left out), least squares on the inliers while the
 * verdicts change. */
#define PROJ_GROSS_ALARM MVG_R(0.05)
/* exp(-z^2 / 2) for z = 5 PROJ_GROSS_MULT = 5 (a constant: no exp in the
 * microcontroller programs' flash; change it with PROJ_GROSS_MULT) */
#define PROJ_GROSS_TAIL MVG_R(3.7266531720786709e-06)

#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))    /* (its frame not under the bundles' chain) */
#endif
static int proj_gross_blind(const proj_ctx *c)
{
    int k, n = 0;
    for (k = 0; k < c->no; k++) {
        const mvg_obs *ob = &c->t->obs[k];
        n += c->act[k] && c->vok[ob->view] && c->pok[ob->track];
    }
    return (mvg_real)n * PROJ_GROSS_TAIL > PROJ_GROSS_ALARM;
}

/* The final least-squares bundles of the robust route stop when a step
 * lowers the cost by at most PROJ_FINAL_EPS sigma^2: at the optimum the
 * cost is about m sigma^2 / 2 for m residuals (two per active
 * observation), so the relative tolerance is ftol = 2 PROJ_FINAL_EPS / m
 * (the tolerance before this rule was 1e-12).  A decrease of
 * eps sigma^2 is a step of sqrt(2 eps) standard deviations of the
 * estimate (in the metric of its covariance, J^T J / sigma^2): 0.045 for
 * eps = 1e-3, far below what the noise leaves.  Measured (issue 22,
 * session 8): with ftol 1e-12 the last step of each final bundle lowered
 * the cost by ~1e-15 of it and the one before by ~5e-9 (100 x 5000: 2 /
 * 250,070 = 8e-9), i.e. one solve a bundle was spent on nothing.  Only
 * where that tolerance is well above the rounding of the cost (1e3
 * MVG_EPS: always in double; never in float, where 1e-3 / n is a few ulps
 * of the cost and the stop would be decided by rounding): else 1e-12 as
 * before. */
#define PROJ_FINAL_EPS MVG_R(1e-3)

static mvg_real proj_final_ftol(const proj_ctx *c)
{
    mvg_real f;
    int k, n = 0;
    for (k = 0; k < c->no; k++) {
        const mvg_obs *ob = &c->t->obs[k];
        n += c->act[k] && c->vok[ob->view] && c->pok[ob->track];
    }
    f = n > 0 ? PROJ_FINAL_EPS / (mvg_real)n : 0;     /* 2 eps / (2 n) */
    if (!(f >= MVG_R(1e3) * MVG_EPS)) return MVG_R(1e-12);   /* below the cost's rounding */
    return f;
}

/* the last bundles of the robust route: when the start shows a gross error
 * (PROJ_GROSS_MULT) robust, outliers re-tested (the cheirality signs
 * too), else least squares, re-tested likewise; then, if that changed a
 * verdict (always after the robust pass), least squares on the inliers
 * until their set stops changing (at most two more rounds): the ML
 * estimate of the inliers */
static mvg_status proj_robust_final(proj_ctx *c, const mvg_recon_projective_options *o,
                                    mvg_ba_report *br)
{
    int changed, gross = 0;
    mvg_status st = MVG_OK;
    if (!proj_gross_blind(c)) st = mvg__recon_gross(c, PROJ_GROSS_MULT, &gross);
    if (st != MVG_OK) return st;
    if (gross) {
        /* Cauchy (a few steps: only the verdicts are wanted from it), then
         * every observation re-tested with the cheirality signs */
        c->loss = MVG_BA_LOSS_CAUCHY;
        st = proj_robust_bundle(c, o->final_iter < 10 ? o->final_iter : 10, PROJ_STEP_FTOL,
                                o->max_ray_ratio, 1, 0, br, &changed);
        c->loss = MVG_BA_LOSS_NONE;
        if (st != MVG_OK) return st;
    } else {
        /* least squares from the step bundles' state, then every
         * observation re-tested with the cheirality signs.  It starts warm
         * too (PROJ_WARM_LAMBDA0, not Hartley's 1e-3): no observation
         * there is a gross error (PROJ_GROSS_MULT), every view but those
         * resected since the last bundle sits at a bundle's optimum, so
         * the first step is all but the Gauss-Newton one, and the next one
         * already lowers the cost by less than PROJ_FINAL_EPS sigma^2;
         * with 1e-3 the first step stopped short and a third solve was
         * needed to meet the stop.  A step that does not lower the cost
         * raises lambda tenfold as always.  Measured (issue 22, session
         * 9): 15 x 50 3 -> 2 solves for the same cost to 6 digits and the
         * same Delta1, stage 1 67.62 -> 58.65 M x86 instructions. */
        c->lambda0 = PROJ_WARM_LAMBDA0;
        st = proj_robust_bundle(c, o->final_iter, proj_final_ftol(c), o->max_ray_ratio, 1, 0, br,
                                &changed);
        c->lambda0 = 0;
        if (st != MVG_OK || !changed) return st;
    }
    /* least squares on the inliers, re-tested once more: the answer is the
     * least-squares (ML) estimate of the inliers it reports (both bundles
     * start warm: PROJ_WARM_LAMBDA0) */
    c->lambda0 = PROJ_WARM_LAMBDA0;
    st = proj_robust_bundle(c, o->final_iter, proj_final_ftol(c), o->max_ray_ratio, 0, 0, br,
                            &changed);
    if (st == MVG_OK && changed) st = proj_bundle(c, o->final_iter, proj_final_ftol(c), br);
    c->lambda0 = 0;
    return st;
}

/* every view and point unestimated: vok, vfail, pok and x cleared */
static void proj_clear(proj_ctx *c)
{
    int k;
    for (k = 0; k < c->nv; k++) c->vok[k] = c->vfail[k] = 0;
    for (k = 0; k < c->np; k++) c->pok[k] = 0;
    for (k = 0; k < 12 * c->nv + 4 * c->np; k++) c->x[k] = 0;
}

/* the state's derived pointers (fcam, vfail, cfix in vok's block; fpt, pfix
 * in pok's) and a clear start: every view and point unestimated, x zero */
static void proj_state_init(proj_ctx *c)
{
    c->fcam = c->vok + c->nv;
    c->vfail = c->vok + 2 * c->nv;
    c->cfix = c->vok + 3 * c->nv;
    c->fpt = c->pok + c->np;
    c->pfix = c->pok + 2 * c->np;
    proj_clear(c);
}

/* a fresh robust start, the n_excl-th: in: o, T (the normalization of the
 * observations); out: every observation active, the state cleared, the
 * RANSAC seeded by the start's number, the threshold set, r's per-start
 * counts reset */
static void proj_robust_start(proj_ctx *c, const mvg_recon_projective_options *o,
                              const mvg_real T[9], int n_excl, mvg_recon_projective_report *r)
{
    int k;
    for (k = 0; k < c->no; k++) c->act[k] = 1;
    proj_clear(c);
    r->first_failed_view = r->few_inlier_view = -1;
    r->n_views_few_inliers = 0;
    c->sigma = 0;
    mvg_rng_seed(&c->rng, o->seed + (uint64_t)n_excl * 0x9e3779b97f4a7c15ull);
    c->ransac_iter = o->ransac_iter;
    c->min_inlier_ratio = o->min_inlier_ratio;
    c->floor = MVG_R(1e4) * MVG_EPS;
    c->loss = MVG_BA_LOSS_NONE;     /* the re-tests keep outliers out; Cauchy in the final bundle */
    c->thr_fixed = o->inlier_threshold > 0;
    c->thr = c->thr_fixed ? o->inlier_threshold * T[0] : MVG_R(0.01);
}

/* the plain route's pair correspondences: in: views a, b with nshared
 * shared tracks, disp (2 np reals of scratch); out: *x1, *x2 (2 nshared
 * reals each, from the arena: the caller releases them), fpt marking the
 * tracks b sees; returns their number, or -1 when the arena is short */
static int proj_pair_points(proj_ctx *c, int a, int b, int nshared, mvg_real *disp,
                            mvg_real **px1, mvg_real **px2)
{
    const mvg_tracks *t = c->t;
    mvg_real *x1, *x2;
    int j, k;
    x1 = mvg_arena_reals(c->ws, 2 * (size_t)nshared);
    x2 = mvg_arena_reals(c->ws, 2 * (size_t)nshared);
    if (!x1 || !x2) return -1;
    for (j = 0; j < c->np; j++) c->fpt[j] = 0;
    for (k = c->vptr[b]; k < c->vptr[b + 1]; k++) {
        int o2 = c->vobs[k], tr = t->obs[o2].track;
        c->fpt[tr] = 1;
        mvg__recon_obs_xy(c, o2, disp + 2 * tr);
    }
    j = 0;
    for (k = c->vptr[a]; k < c->vptr[a + 1]; k++) {
        int o2 = c->vobs[k], tr = t->obs[o2].track;
        if (!c->fpt[tr]) continue;
        mvg__recon_obs_xy(c, o2, x1 + 2 * j);
        x2[2 * j] = disp[2 * tr];
        x2[2 * j + 1] = disp[2 * tr + 1];
        j++;
    }
    *px1 = x1;
    *px2 = x2;
    return j;
}

/* track j's point by the route's triangulation (robust or plain) */
static mvg_status proj_tri(proj_ctx *c, const mvg_recon_projective_options *o, int j)
{
    return o->robust ? mvg__recon_tri_robust(c, j, o->max_ray_ratio)
                     : proj_triangulate(c, j, o->max_ray_ratio);
}

/* the initial pair's scene: in: the pair's cameras in x and vok (robust:
 * its consensus tracks in fpt); out: their points triangulated (robust:
 * the consensus tracks only; the other shared ones wait for a third view)
 * and bundled; returns the first failing status */
static mvg_status proj_pair_scene(proj_ctx *c, const mvg_recon_projective_options *o)
{
    mvg_status st = MVG_OK;
    int j;
    if (o->robust) {
        for (j = 0; j < c->np; j++) {
            if (!c->fpt[j]) continue;
            st = mvg__recon_tri_robust(c, j, o->max_ray_ratio);
            if (st != MVG_OK) break;
        }
        if (st == MVG_OK) {
            int changed;
            st = proj_robust_bundle(c, o->pair_iter, MVG_R(1e-8), o->max_ray_ratio, 0, 0, NULL,
                                    &changed);
        }
    } else {
        for (j = 0; j < c->np; j++) {
            st = proj_triangulate(c, j, o->max_ray_ratio);
            if (st != MVG_OK) break;
        }
        if (st == MVG_OK) st = proj_bundle(c, o->pair_iter, MVG_R(1e-8), NULL);
    }
    return st;
}

/* the next view to resect: of those neither estimated nor failed, the
 * first that sees the most estimated points; out: *bestn their number;
 * returns the view, or -1 */
static int proj_next_view(const proj_ctx *c, int *bestn)
{
    int best = -1, v, k, n;
    *bestn = 0;
    for (v = 0; v < c->nv; v++) {
        if (c->vok[v] || c->vfail[v]) continue;
        n = 0;
        for (k = c->vptr[v]; k < c->vptr[v + 1]; k++)
            if (c->pok[c->t->obs[c->vobs[k]].track]) n++;
        if (n > *bestn) {
            *bestn = n;
            best = v;
        }
    }
    return best;
}

/* view best's camera from the bestn estimated points it sees (robust: by
 * RANSAC; plain: the homogeneous DLT, refused on coplanar points); out: P,
 * *ok (0: the view failed, marked in vfail and in r); returns MVG_OK or
 * the status that ends the run */
static mvg_status proj_resect(proj_ctx *c, const mvg_recon_projective_options *o, int best,
                              int bestn, mvg_real P[12], mvg_recon_projective_report *r, int *ok)
{
    const mvg_tracks *t = c->t;
    mvg_arena *ws = c->ws;
    mvg_real *tmp, ratio;
    size_t m2;
    int k, j, n;
    mvg_status st;
    if (o->robust) {
        int few;
        st = mvg__recon_resect_robust(c, best, o->min_resection, P, ok, &few);
        if (st != MVG_OK) return st;
        if (!*ok) {
            c->vfail[best] = 1;
            if (r->first_failed_view < 0) r->first_failed_view = best;
            if (few) {
                r->n_views_few_inliers++;
                if (r->few_inlier_view < 0) r->few_inlier_view = best;
            }
        }
        return MVG_OK;
    }
    /* gather X (4 each) and x into tmp: 4n + 2n reals */
    m2 = mvg_arena_mark(ws);
    tmp = mvg_arena_reals(ws, 6 * (size_t)bestn);
    if (!tmp) return MVG_ENOMEM;
    n = 0;
    for (k = c->vptr[best]; k < c->vptr[best + 1]; k++) {
        int o2 = c->vobs[k], tr = t->obs[o2].track;
        if (!c->pok[tr]) continue;
        for (j = 0; j < 4; j++) tmp[4 * n + j] = c->x[12 * c->nv + 4 * tr + j];
        n++;
    }
    j = 0;
    for (k = c->vptr[best]; k < c->vptr[best + 1]; k++) {
        int o2 = c->vobs[k], tr = t->obs[o2].track;
        if (!c->pok[tr]) continue;
        mvg__recon_obs_xy(c, o2, tmp + 4 * n + 2 * j);
        j++;
    }
    st = mvg__resect_h(n, tmp, tmp + 4 * n, P, &ratio, ws);
    mvg_arena_reset(ws, m2);
    if (st == MVG_ENOMEM) return st;
    *ok = st == MVG_OK && ratio < MVG_R(0.5);
    if (!*ok) {
        c->vfail[best] = 1;            /* coplanar points seen, or worse */
        if (r->first_failed_view < 0) r->first_failed_view = best;
    }
    return MVG_OK;
}

/* view best joins: in: its camera P; out: x, vok set, the points of its
 * tracks not yet estimated triangulated; returns the first failing status */
static mvg_status proj_add_view(proj_ctx *c, const mvg_recon_projective_options *o, int best,
                                const mvg_real P[12])
{
    int k;
    mvg_status st;
    for (k = 0; k < 12; k++) c->x[12 * best + k] = P[k];
    c->vok[best] = 1;
    for (k = c->vptr[best]; k < c->vptr[best + 1]; k++) {
        int tr = c->t->obs[c->vobs[k]].track;
        if (c->pok[tr]) continue;
        st = proj_tri(c, o, tr);
        if (st != MVG_OK) return st;
    }
    return MVG_OK;
}

/* When a step's bundle is left out (robust route, step_iter > 0): up to
 * 2 step_first views, when no active observation - the new view's
 * resection inliers and the points triangulated with it included - has a
 * standardized reprojection error above the robust threshold
 * (mvg__recon_gross with multiple 1: the re-test after the bundle would
 * keep every inlier as it is; the views and points it would refine
 * already fit within the noise) and, while at most step_first views are
 * estimated (where every step had a whole-scene bundle), the scene has
 * grown by less than PROJ_SKIP_GROWTH since the last whole bundle
 * (n_est - n_bundled < PROJ_SKIP_GROWTH n_bundled: with 0.25 the whole
 * bundles of Table 2 come after views 3, 4, 5, 7 and 9, not 3-10).
 * Never after the last view to be resected (none left): the final
 * sequence starts from that bundle's re-tested verdicts and noise
 * estimate (without this clause float's test_calib_select
 * test_common_axis_reduced, 6 views, went to a wrong full K).  A gross
 * observation, or faster growth, gets the bundle of the schedule below
 * as before (whole or local); beyond 2 step_first views nothing changes.
 * The next whole bundle, or the final ones, refine what was left.
 * Measured (issue 22, session 8, docs/bench/pipeline.md "Stage 1
 * schedule (session 8, late)"): 15 x 50 13 step bundles -> 6 (8 whole +
 * 5 local -> 5 whole + 1 local), 179.5 M -> 143.8 M x86 instructions
 * for the whole process, Delta1 1.303e-3 and RMS 1.283 px as before;
 * `make tables` "=opt", the house and bench_robust the same. */
#define PROJ_SKIP_GROWTH MVG_R(0.25)

/* out: *skip = 1 when the rule above leaves the bundle after this step
 * (n_est views estimated, n_bundled at the last whole bundle, left views
 * neither estimated nor failed) out;
 * returns MVG_OK or MVG_ENOMEM (scratch: nv + np ints, given back) */
static mvg_status proj_step_skip(proj_ctx *c, const mvg_recon_projective_options *o, int n_est,
                                 int n_bundled, int left, int *skip)
{
    int gross;
    mvg_status st;
    *skip = 0;
    if (!o->robust || o->step_iter <= 0 || left <= 0 || n_est > 2 * o->step_first) return MVG_OK;
    if (n_est <= o->step_first &&
        !((mvg_real)(n_est - n_bundled) < PROJ_SKIP_GROWTH * (mvg_real)n_bundled))
        return MVG_OK;
    st = mvg__recon_gross(c, MVG_R(1.0), &gross);
    if (st == MVG_OK) *skip = !gross;
    return st;
}

/* the bundle after view best joined (n_est views estimated; *n_bundled
 * their number at the last whole-scene bundle, updated): none when
 * proj_step_skip says so, else whole, local or none by the schedule
 * below; returns its status (the caller stops only
 * on MVG_ENOMEM).
 *
 * A bundle over the whole scene only when the schedule says it
 * pays (while at most step_first views are estimated, then once
 * their number has grown by step_growth since the last one, but
 * not after the last view: the final bundles follow at once).
 * Between them a local bundle over the new view (its camera and
 * the points it sees; every other camera and point fixed) takes
 * up most of the new view's excess residual - on Table 2 it
 * lowers the cost by ~95% of what the whole-scene bundle would -
 * at the price of a 12-parameter reduced system.  Only up to
 * 2 step_first views: each local bundle still passes over every
 * observation and clears the reduced matrix of all the cameras
 * (O(n_obs + views^2) per step), so beyond that, where the whole
 * bundles come at growing intervals, O(n) of them cost more than
 * they save (100 x 5000: 18.0 s CPU with them after every view
 * against 13.3 s before this schedule). */
static mvg_status proj_step_bundle(proj_ctx *c, const mvg_recon_projective_options *o, int best,
                                   int n_est, int *n_bundled)
{
    int v, left, changed, skip, nb;
    mvg_status st = MVG_OK;
    for (v = 0, left = 0; v < c->nv; v++) left += !c->vok[v] && !c->vfail[v];
    /* the growth schedule counts from step_first views at the least: a
     * whole bundle proj_step_skip left out before that does not bring
     * the next one forward */
    nb = n_est > o->step_first && *n_bundled < o->step_first ? o->step_first : *n_bundled;
    st = proj_step_skip(c, o, n_est, *n_bundled, left, &skip);
    if (st != MVG_OK || skip) return st;
    if (n_est <= o->step_first ||
        (left > 0 && (mvg_real)n_est >= (1 + o->step_growth) * (mvg_real)nb)) {
        if (o->robust)
            st = proj_robust_bundle(c, o->step_iter, PROJ_STEP_FTOL, o->max_ray_ratio, 0, 1, NULL,
                                    &changed);
        else
            st = proj_bundle(c, o->step_iter, PROJ_STEP_FTOL, NULL);
        if (st != MVG_ENOMEM) *n_bundled = n_est;
    } else if (o->step_iter > 0 && n_est <= 2 * o->step_first) {
        st = proj_bundle_in(c, o->step_iter, PROJ_STEP_FTOL, best, o->robust, NULL);
        if (st == MVG_OK && o->robust) {
            /* the verdicts as after a whole bundle: noise, threshold
             * and every observation again (cheap: one pass) */
            st = mvg__recon_scale(c);
            if (st == MVG_OK) st = mvg__recon_retest(c, o->max_ray_ratio, 0, &changed);
        }
    }
    return st;
}

/* the starts of the robust route: those excluded pairs (a * nv + b), the
 * best start so far by its estimated views, and whether this is the rerun */
typedef struct proj_starts {
    int excl[PROJ_ATTEMPTS], n_excl, best_views, best_attempt, rerun;
} proj_starts;

/* Robust: whether to start again after a start (its report r, pair a, b;
 * s updated).  A start that leaves a third of the views out for too few
 * inliers (at high mismatch rates a wrong initial pair can be
 * self-consistent) is tried again from the next candidate pair, up to
 * PROJ_ATTEMPTS starts; if none does better the one with the most
 * views is run again (each start's RANSAC is seeded by its number, so
 * the rerun is the same).  Returns 1 to start again. */
static int proj_restart(const proj_ctx *c, const mvg_recon_projective_report *r, int a, int b,
                        proj_starts *s)
{
    int k, nvok = 0, bad = r->n_views_few_inliers >= (c->nv + 2) / 3 && r->n_views_few_inliers >= 2;
    for (k = 0; k < c->nv; k++) nvok += c->vok[k];
    if (nvok > s->best_views) {
        s->best_views = nvok;
        s->best_attempt = s->n_excl;
    }
    if (bad && s->n_excl + 1 < PROJ_ATTEMPTS) {
        s->excl[s->n_excl++] = a * c->nv + b;
        return 1;
    }
    if (bad && s->best_attempt != s->n_excl) {
        s->n_excl = s->best_attempt;
        s->rerun = 1;
        return 1;
    }
    return 0;
}

/* the report's counts after the final bundle: in: the state, T; out: r's
 * observations used and outliers (between estimated views and tracks),
 * views and points estimated, rms_after, and (robust) noise, threshold */
static void proj_tally(const proj_ctx *c, const mvg_recon_projective_options *o,
                       const mvg_real T[9], mvg_recon_projective_report *r)
{
    const mvg_tracks *t = c->t;
    int k;
    r->rms_after = proj_rms(c) / T[0];
    for (k = 0; k < c->no; k++) {               /* observations between estimated */
        int used = c->vok[t->obs[k].view] && c->pok[t->obs[k].track];   /* views, tracks */
        r->n_obs_used += used && (!c->act || c->act[k]);
        r->n_outliers += used && c->act && !c->act[k];
    }
    for (k = 0; k < c->nv; k++) r->n_views_ok += c->vok[k];
    for (k = 0; k < c->np; k++) r->n_points_ok += c->pok[k];
    if (o->robust) {
        /* c.sigma is of the leverage-standardized residuals (recon_robust.c):
         * the noise's, not the fitted residuals' */
        r->noise_px = c->sigma / T[0];
        r->threshold_px = c->thr / T[0];
    }
}

/* back to the input's coordinates: P' = T^-1 P H, X' = H^-1 X with
 * H = diag(T, 1), so (I | 0) stays (I | 0); out: out (cameras, points,
 * flags, ref_view), inlier if given.  MVG_EDEGENERATE (T not invertible)
 * before anything is written, else MVG_OK. */
static mvg_status proj_write(const proj_ctx *c, const mvg_real T[9], mvg_projective *out,
                             unsigned char *inlier)
{
    const mvg_tracks *t = c->t;
    mvg_real Ti[9];
    int k, j;
    if (mvg_normalize_inverse_2d(T, Ti) != MVG_OK) return MVG_EDEGENERATE;
    for (k = 0; k < c->nv; k++) {
        out->view_ok[k] = c->vok[k];
        for (j = 0; j < 12; j++)
            out->P[12 * k + j] = k == c->ref ? (mvg_real)(j == 0 || j == 5 || j == 10) : c->vok[k] ? c->x[12 * k + j] : 0;
    }
    for (j = 0; j < c->np; j++) {
        out->point_ok[j] = c->pok[j];
        for (k = 0; k < 4; k++) out->X[4 * j + k] = c->pok[j] ? c->x[12 * c->nv + 4 * j + k] : 0;
    }
    if (inlier)
        for (k = 0; k < c->no; k++)
            inlier[k] = (unsigned char)(c->vok[t->obs[k].view] && c->pok[t->obs[k].track] &&
                                        (!c->act || c->act[k]));
    out->ref_view = c->ref;
    mvg__recon_proj_similarity(out, Ti, T);
    return MVG_OK;
}

/* the run's state: c's sizes and blocks (proj_plan: MVG_ENOMEM here,
 * before anything is written), the observations normalized by one
 * similarity T for all views (keeps a common K common) in the bundles'
 * list, their lists by view and by track; the plain route's pair tables
 * *cnt, *disp (from the arena after *mpair; NULL when robust).  Returns
 * MVG_OK or the status to return (the caller releases the arena). */
static mvg_status proj_setup(proj_ctx *c, const mvg_tracks *t,
                             const mvg_recon_projective_options *o, mvg_real T[9], int **cnt,
                             mvg_real **disp, size_t *mpair, mvg_arena *ws)
{
    mvg_status st;
    memset(c, 0, sizeof *c);
    c->t = t;
    c->nv = t->n_views;
    c->np = t->n_tracks;
    c->no = t->n_obs;
    c->ws = ws;
    c->solver = o->solver;
    st = proj_plan(c->nv, c->np, c->no, o, c, ws);
    if (st != MVG_OK) return st;
    *mpair = mvg_arena_mark(ws);       /* the pair's tables, released after it */
    *cnt = o->robust ? NULL : mvg_arena_ints(ws, (size_t)c->nv * (size_t)c->nv);
    *disp = o->robust ? NULL : mvg_arena_reals(ws, 2 * (size_t)c->np);
    if (!o->robust && (!*cnt || !*disp)) return MVG_ENOMEM;   /* (in the plan: not reached) */
    proj_state_init(c);
    if (c->bobs) {
        st = mvg__recon_normalize_obs(t, c->bobs, T);
    } else {
        typedef char obs_layout[sizeof(mvg_obs) == sizeof(mvg_ba_obs) &&
                                offsetof(mvg_obs, view) == offsetof(mvg_ba_obs, cam) &&
                                offsetof(mvg_obs, track) == offsetof(mvg_ba_obs, point) &&
                                offsetof(mvg_obs, x) == offsetof(mvg_ba_obs, x) &&
                                offsetof(mvg_obs, y) == offsetof(mvg_ba_obs, x) + sizeof(mvg_real) &&
                                sizeof(mvg_obs) % sizeof(mvg_real) == 0 ? 1 : -1];
        (void)sizeof(obs_layout);
        /* T from the input's own x (at the stride of its records, the
         * layout of mvg_ba_obs: the same numbers in the same order as
         * mvg__recon_normalize_obs sees in the copy, so the same T) */
        st = mvg_normalize_2d(c->no, c->no > 0 ? &t->obs[0].x : NULL,
                              (int)(sizeof(mvg_obs) / sizeof(mvg_real)), T);
    }
    if (st != MVG_OK) return st;
    memcpy(c->T, T, sizeof c->T);
    mvg__recon_csr(c->nv, c->no, t->obs, 1, c->vptr, c->vobs);
    mvg__recon_csr(c->np, c->no, t->obs, 0, c->tptr, c->tobs);
    return MVG_OK;
}

/* the robust route's initial pair, from a fresh start (proj_robust_start;
 * when another start finds no pair, the best start again): out: *pa, *pb
 * (-1: none), F, r's pair and (first start) degeneracy; returns MVG_OK or
 * the status that ends the run */
static mvg_status proj_pair_ransac(proj_ctx *c, const mvg_recon_projective_options *o,
                                   const mvg_real T[9], proj_starts *s, int *pa, int *pb,
                                   mvg_real F[9], mvg_recon_projective_report *r)
{
    unsigned degen;
    mvg_status st;
    for (;;) {
        degen = 0;
        proj_robust_start(c, o, T, s->n_excl, r);
        st = mvg__recon_pair_robust(c, o->min_shared, s->excl, s->n_excl, pa, pb, F, r, &degen);
        if (st != MVG_OK) return st;
        if (*pa < 0 && s->n_excl > 0 && !s->rerun) {
            /* no other pair: the best attempt again */
            s->n_excl = s->best_attempt;
            s->rerun = 1;
            continue;
        }
        break;
    }
    r->pair[0] = *pa;
    r->pair[1] = *pb;
    if (s->n_excl == 0) r->degeneracy = degen;
    return MVG_OK;
}

mvg_status mvg_recon_projective(const mvg_tracks *t, const mvg_recon_projective_options *o,
                                mvg_projective *out, unsigned char *inlier,
                                mvg_recon_projective_report *rep, mvg_arena *ws)
{
    mvg_recon_projective_options od;
    mvg_recon_projective_report r;
    mvg_tracks_info info;
    proj_ctx c;
    proj_starts s;
    mvg_real T[9], *disp, *x1, *x2, F[9], P1[12], P2[12];
    int *cnt, a = -1, b = -1, k, j, nshared, n_est, n_bundled;
    size_t mark, m2, mpair;
    mvg_status st;
    mvg_ba_report br;

    memset(&br, 0, sizeof br);
    if (!t || !out || !ws) return MVG_EINVAL;
    if (!o) {
        mvg_recon_projective_options_default(&od);
        o = &od;
    }
    if (proj_opts_check(o) != MVG_OK) return MVG_EINVAL;
    if (t->n_views < 2 || out->n_views != t->n_views || out->n_points != t->n_tracks ||
        !out->P || (t->n_tracks > 0 && !out->X) || !out->view_ok || !out->point_ok)
        return t->n_views < 2 && t->n_views >= 0 && out->n_views == t->n_views ? MVG_EDEGENERATE
                                                                              : MVG_EINVAL;
    st = mvg_tracks_validate(t, &info, ws);
    if (st != MVG_OK) return st;

    memset(&r, 0, sizeof r);
    memset(&s, 0, sizeof s);
    s.best_views = -1;
    r.first_failed_view = -1;
    r.few_inlier_view = -1;
    mark = mvg_arena_mark(ws);
    st = proj_setup(&c, t, o, T, &cnt, &disp, &mpair, ws);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }

    /* ---- initial pair (§6) */
attempt:
    if (o->robust) {
        st = proj_pair_ransac(&c, o, T, &s, &a, &b, F, &r);
        if (st != MVG_OK) {
            mvg_arena_reset(ws, mark);
            return st;
        }
        if (a < 0) {
            mvg_arena_reset(ws, mark);
            if (rep) *rep = r;
            return MVG_EDEGENERATE;
        }
        c.ref = a;
        st = mvg_fundamental_cameras(F, P1, P2, ws);
    } else {
        nshared = proj_pair(&c, &a, &b, cnt, disp);
        r.pair[0] = a;
        r.pair[1] = b;
        r.pair_shared = nshared;
        if (nshared < o->min_shared) {
            mvg_arena_reset(ws, mark);
            if (rep) *rep = r;
            return MVG_EDEGENERATE;
        }
        c.ref = a;
        m2 = mvg_arena_mark(ws);
        j = proj_pair_points(&c, a, b, nshared, disp, &x1, &x2);
        if (j < 0) {
            mvg_arena_reset(ws, mark);
            return MVG_ENOMEM;
        }
        st = mvg_fundamental_8pt(j, x1, 2, x2, 2, F, ws);
        if (st == MVG_OK) st = mvg_fundamental_cameras(F, P1, P2, ws);
        mvg_arena_reset(ws, m2);
    }
    mvg_arena_reset(ws, mpair);       /* cnt, disp: not used again */
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        if (rep) *rep = r;
        return st == MVG_ENOMEM ? st : MVG_EDEGENERATE;
    }
    for (k = 0; k < 12; k++) {
        c.x[12 * a + k] = (k == 0 || k == 5 || k == 10) ? 1 : 0;   /* M_0 = (I | 0) */
        c.x[12 * b + k] = P2[k];
    }
    c.vok[a] = c.vok[b] = 1;
    st = proj_pair_scene(&c, o);
    if (st != MVG_OK && st != MVG_ECALLBACK && st != MVG_ENONFINITE) {
        mvg_arena_reset(ws, mark);
        if (rep) *rep = r;
        return st;
    }

    /* ---- resection, one view at a time (§6) */
    n_est = n_bundled = 2;
    for (;;) {
        int bestn, ok, best = proj_next_view(&c, &bestn);
        mvg_real P[12];
        if (best < 0 || bestn < o->min_resection) break;
        st = proj_resect(&c, o, best, bestn, P, &r, &ok);
        if (st == MVG_OK && ok) st = proj_add_view(&c, o, best, P);
        if (st != MVG_OK) {
            mvg_arena_reset(ws, mark);
            return st;
        }
        if (!ok) continue;
        n_est++;
        if (proj_step_bundle(&c, o, best, n_est, &n_bundled) == MVG_ENOMEM) {
            mvg_arena_reset(ws, mark);
            return MVG_ENOMEM;
        }
    }
    for (k = 0; k < c.nv; k++)
        if (!c.vok[k] && r.first_failed_view < 0) r.first_failed_view = k;
    /* late points: tracks whose views all arrived */
    for (j = 0; j < c.np; j++)
        if (!c.pok[j]) {
            st = proj_tri(&c, o, j);
            if (st != MVG_OK) {
                mvg_arena_reset(ws, mark);
                return st;
            }
        }
    if (o->robust && !s.rerun && proj_restart(&c, &r, a, b, &s)) goto attempt;
    r.n_restarts = s.n_excl;

    /* ---- final bundle (§6, §10 step 1d) */
    r.rms_before = proj_rms(&c) / T[0];
    st = o->robust ? proj_robust_final(&c, o, &br) : proj_bundle(&c, o->final_iter, MVG_R(1e-12), &br);
    r.ba_status = st;
    r.ba_iterations = br.iterations;
    if (st != MVG_OK && st != MVG_ECALLBACK && st != MVG_ENONFINITE) {
        mvg_arena_reset(ws, mark);
        if (rep) *rep = r;
        return st;
    }
    proj_tally(&c, o, T, &r);
    st = proj_write(&c, T, out, inlier);
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK) return st;
    if (rep) *rep = r;
    return MVG_OK;
}

/* src/recon/recon_p2e.c - projective -> Euclidean by LM over (K, v)
 * (Hartley §7, eqs. (2)-(5)) and the upgrade H = [K^-1 0; v^T 1]. */
#include <limits.h>
#include <string.h>
#include "mvg/recon.h"
#include "mvg/qr.h"
#include "mvg/lm.h"
#include "mvg/mat3.h"
#include "recon_internal.h"

void mvg_recon_p2e_options_default(mvg_recon_p2e_options *o)
{
    if (!o) return;
    o->flags = 0;
    o->max_iter = 200;
}

/* Eq. (5) by the small dense LM of the opt layer (mvg_lm_small_solve: normal
 * equations J^T J + mu diag(J^T J), Jacobi-scaled Cholesky; Hartley §4.2).
 * Its eval gets the cost 1/2 sum f^2 and, on request, J^T J and J^T r from
 * the analytic Jacobian of eq. (5) (p2e_resid_jac: the derivative of the
 * RQ of each camera; tests/test_p2e_jac.c checks it against central
 * differences).  At most 8 parameters: J is 6(n-1) x 8 in the arena.  The LM works in y = x / sc (K in units of the start's k_v, v in
 * units of 1/k_v, sc a power of 2) so that its |step| test weighs every
 * parameter alike.
 *
 * Why the normal equations are adequate here.  They square cond(J), but
 * the Cholesky of the column-scaled J^T J (what mvg_lm_small_solve factors) is
 * governed by the condition of the column-equilibrated J (van der Sluis),
 * not of J.  Measured at the solution (docs/benchmarks.md, "Stage 5's LM
 * on the small dense LM"; the tool, tools/p2e_cond.c, is in the tree only
 * up to the commits named there): Table 1 scenes cond(J)
 * 3e8..3e9 but equilibrated 13..93; Table 2 5e6 and 3..4; the Oxford house
 * (all 64 calls of the pipeline) 2.4e3 and at most 675.  So the scaled
 * J^T J has cond <= 5e5: ~1e-10 relative error in the step in double,
 * <= ~0.05 in float, where the step stays a descent direction and every
 * step is checked on the exactly evaluated cost (a bad one is rejected).
 * mvg_lm_solve, used here before, factored the same scaled normal
 * equations first and fell back to QR only when that Cholesky failed. */
typedef struct p2e_ctx {
    const mvg_projective *pr;
    int flags;
    int n_free, nres;
    mvg_real *f, *J;          /* [nres], J by columns [8][nres] (the first
                                 n_free after p2e_eval's mapping) */
    mvg_real sc[8];           /* units of the free parameters: x = sc y */
    mvg_arena *ws;
} p2e_ctx;

/* free parameters x -> (k_u, s, p_u, k_v, p_v, v) */
static void p2e_unpack(const p2e_ctx *c, const mvg_real *x, mvg_real q[8])
{
    int k = 0;
    if (c->flags & MVG_RECON_SQUARE_PIXELS) q[0] = 0;     /* set below */
    else q[0] = x[k++];
    if (c->flags & MVG_RECON_ZERO_SKEW) q[1] = 0;
    else q[1] = x[k++];
    q[2] = x[k++];
    q[3] = x[k++];
    q[4] = x[k++];
    if (c->flags & MVG_RECON_SQUARE_PIXELS) q[0] = q[3];
    q[5] = x[k++];
    q[6] = x[k++];
    q[7] = x[k];
}

static int p2e_pack(int flags, const mvg_real q[8], mvg_real *x)
{
    int k = 0, j;
    if (!(flags & MVG_RECON_SQUARE_PIXELS)) x[k++] = q[0];
    if (!(flags & MVG_RECON_ZERO_SKEW)) x[k++] = q[1];
    for (j = 2; j < 8; j++) x[k++] = q[j];
    return k;
}

/* Y = A K for K = [k_u s p_u; 0 k_v p_v; 0 0 1] (the +0 entries and the 1
 * checked): mvg_mul3's operations in its order with the terms whose factor
 * is K's +0 or 1 left out.  Those terms are +-0 (or the other factor
 * itself), which leave a finite nonzero sum unchanged, so the result has
 * mvg_mul3's bits whenever every entry comes out finite and nonzero
 * (checked at once: their product is finite and nonzero only then; an
 * over- or underflow of the product merely takes the general path); if
 * one does not (or K is not of that form), mvg_mul3 itself is used. */
static void p2e_mul_ak(const mvg_real A[9], const mvg_real K[9], mvg_real Y[9])
{
    mvg_real p = 1;
    int i;
    if (K[3] == 0 && K[6] == 0 && K[7] == 0 && K[8] == 1) {
        for (i = 0; i < 9; i += 3) {
            Y[i] = A[i] * K[0];
            Y[i + 1] = A[i] * K[1] + A[i + 1] * K[4];
            Y[i + 2] = A[i] * K[2] + A[i + 1] * K[5] + A[i + 2];
            p *= Y[i] * Y[i + 1] * Y[i + 2];
        }
        if (p != 0 && isfinite(p)) return;
    }
    mvg_mul3(A, K, Y);
}

/* The upper triangle of X = Ki Kp (X[0], X[1], X[2], X[4], X[5], X[8];
 * the rest is not used) for upper-triangular Ki and Kp (their zeros
 * checked), with mvg_mul3's bits by the argument of p2e_mul_ak: the terms
 * left out have a zero factor, the others keep mvg_mul3's order. */
static void p2e_mul_kik(const mvg_real Ki[9], const mvg_real Kp[9], mvg_real X[9])
{
    mvg_real p;
    if (Ki[3] == 0 && Ki[6] == 0 && Ki[7] == 0 && Kp[3] == 0 && Kp[6] == 0 && Kp[7] == 0) {
        X[0] = Ki[0] * Kp[0];
        X[1] = Ki[0] * Kp[1] + Ki[1] * Kp[4];
        X[2] = Ki[0] * Kp[2] + Ki[1] * Kp[5] + Ki[2] * Kp[8];
        X[4] = Ki[4] * Kp[4];
        X[5] = Ki[4] * Kp[5] + Ki[5] * Kp[8];
        X[8] = Ki[8] * Kp[8];
        p = ((X[0] * X[1]) * (X[2] * X[4])) * (X[5] * X[8]);
        if (p != 0 && isfinite(p)) return;
    }
    mvg_mul3(Ki, Kp, X);
}

/* x = U^-1 b for an upper-triangular U with a nonzero diagonal */
static void p2e_solve_upper(const mvg_real U[9], const mvg_real b[3], mvg_real x[3])
{
    x[2] = b[2] / U[8];
    x[1] = (b[1] - U[5] * x[2]) / U[4];
    x[0] = (b[0] - U[1] * x[1] - U[2] * x[2]) / U[0];
}

/* Residuals of eq. (5) at q (k_u, s, p_u, k_v, p_v, v) and, when J is not
 * NULL, their analytic derivatives with respect to the 8 entries of q:
 * J[j * ldj + r] = d f_r / d q_j (by columns).  0 on success, 1 when a
 * camera is singular (f and J then hold nothing meaningful).
 *
 * Per view i: A = A_i - a_i v^T (a_i the last column of P_i), Y = A K,
 * Y = K' Q (eq. (4), mvg_rq: K' upper with a positive diagonal, Q
 * orthogonal), X = K^-1 K', f = upper(alpha X) - upper(I) with alpha =
 * +-sqrt(3 / sum_k X_kk^2) (the scale of eq. (5); sign so det > 0).
 *
 * The derivative of the RQ (the standard triangular/orthogonal split): from
 * dY = dK' Q + K' dQ, G = K'^-1 dY Q^T = K'^-1 dK' + dQ Q^T, an upper-
 * triangular part M = K'^-1 dK' plus the skew-symmetric dQ Q^T; the strict
 * lower triangle of G is that of the skew part, so M_kk = G_kk and M_kl =
 * G_kl + G_lk (k < l), and dK' = K' M.  Then dX = K^-1 dK' - K^-1 dK X
 * = X M - K^-1 dK X, and d alpha = -alpha sum_k X_kk dX_kk / sum_k X_kk^2.
 * Every parameter's dY is of rank one, dY = a w'^T, so G = u w^T with
 * u = K'^-1 a and w = Q w': K's entry (a, b) gives dY = A e_a e_b^T (u =
 * K'^-1 A e_a, w = Q e_b); v_c gives dY = -a_i e_c^T K (u = -K'^-1 a_i,
 * w = Q K^T e_c). */
static int p2e_resid_jac(const mvg_projective *pr, const mvg_real q[8], mvg_real *f,
                         mvg_real *J, size_t ldj, mvg_arena *ws)
{
    /* K's entry (row, column) of parameter j < 5 */
    static const int kr[5] = {0, 0, 0, 1, 1}, kc[5] = {0, 1, 2, 1, 2};
    mvg_real K[9], Ki[9];
    int i, n = 0;
    mvg__k_from_params(q, K);
    if (mvg_inv3(K, Ki) != MVG_OK) return 1;
    for (i = 0; i < pr->n_views; i++) {
        mvg_real A[9], Y[9], Kp[9], Q[9], X[9], ss, alpha;
        size_t mark;
        mvg_status st;
        int j;
        if (i == pr->ref_view || !MVG__VIEW_OK(pr, i)) continue;
        mvg__plane_left(pr->P + 12 * i, q + 5, A);        /* A_i (I + t_i v^T) */
        p2e_mul_ak(A, K, Y);
        mark = mvg_arena_mark(ws);                         /* eq. (4): K'_i R_i */
        st = mvg_rq3(Y, 3, Kp, 3, J ? Q : NULL, 3, ws);
        mvg_arena_reset(ws, mark);
        if (st != MVG_OK) return 1;
        p2e_mul_kik(Ki, Kp, X);                            /* X_i = K^-1 K'_i */
        ss = X[0] * X[0] + X[4] * X[4] + X[8] * X[8];
        if (!(ss > 0) || !isfinite(ss)) return 1;
        alpha = MVG_M(sqrt)(MVG_R(3.0) / ss);              /* sum diag^2 = 3 */
        if (X[0] * X[4] * X[8] < 0) alpha = -alpha;        /* det > 0 */
        f[n] = alpha * X[0] - 1;
        f[n + 1] = alpha * X[1];
        f[n + 2] = alpha * X[2];
        f[n + 3] = alpha * X[4] - 1;
        f[n + 4] = alpha * X[5];
        f[n + 5] = alpha * X[8] - 1;
        if (J) {
            mvg_real ua[2][3], up[3], a[3], Xu[6];
            Xu[0] = X[0]; Xu[1] = X[1]; Xu[2] = X[2];
            Xu[3] = X[4]; Xu[4] = X[5]; Xu[5] = X[8];
            for (j = 0; j < 2; j++) {
                a[0] = A[j]; a[1] = A[3 + j]; a[2] = A[6 + j];
                p2e_solve_upper(Kp, a, ua[j]);
            }
            for (j = 0; j < 3; j++) a[j] = -pr->P[12 * i + 4 * j + 3];
            p2e_solve_upper(Kp, a, up);
            for (j = 0; j < 8; j++) {
                const mvg_real *u;
                mvg_real w[3], M[6], dX[6], t;
                int k;
                if (j < 5) {
                    u = ua[kr[j]];
                    for (k = 0; k < 3; k++) w[k] = Q[3 * k + kc[j]];
                } else {
                    const mvg_real *kk = K + 3 * (j - 5);   /* row c of K */
                    u = up;
                    for (k = 0; k < 3; k++)
                        w[k] = Q[3 * k] * kk[0] + Q[3 * k + 1] * kk[1] + Q[3 * k + 2] * kk[2];
                }
                M[0] = u[0] * w[0];                        /* M = K'^-1 dK' */
                M[1] = u[0] * w[1] + u[1] * w[0];
                M[2] = u[0] * w[2] + u[2] * w[0];
                M[3] = u[1] * w[1];
                M[4] = u[1] * w[2] + u[2] * w[1];
                M[5] = u[2] * w[2];
                dX[0] = X[0] * M[0];                       /* upper(X M) */
                dX[1] = X[0] * M[1] + X[1] * M[3];
                dX[2] = X[0] * M[2] + X[1] * M[4] + X[2] * M[5];
                dX[3] = X[4] * M[3];
                dX[4] = X[4] * M[4] + X[5] * M[5];
                dX[5] = X[8] * M[5];
                if (j < 5) {
                    /* - K^-1 e_a e_b^T X: entry (r, s) -Ki[r][a] X[b][s],
                     * X upper (X[b][s] = 0 for s < b) */
                    int ra = kr[j], cb = kc[j], r, s, e = 0;
                    for (r = 0; r < 3; r++)
                        for (s = r; s < 3; s++, e++)
                            if (r <= ra && s >= cb) dX[e] -= Ki[3 * r + ra] * X[3 * cb + s];
                }
                t = -alpha * (X[0] * dX[0] + X[4] * dX[3] + X[8] * dX[5]) / ss;
                for (k = 0; k < 6; k++)
                    J[(size_t)j * ldj + (size_t)(n + k)] = t * Xu[k] + alpha * dX[k];
            }
        }
        n += 6;
    }
    return 0;
}

int mvg__p2e_resid_jac(const mvg_projective *pr, const mvg_real q[8], mvg_real *f,
                       mvg_real *J, mvg_arena *ws)
{
    return p2e_resid_jac(pr, q, f, J, (size_t)(6 * mvg__other_views(pr)), ws);
}

/* mvg_lm_small_eval in the scaled variables y (x = sc y): cost = 1/2 sum f^2;
 * 1 if a camera is singular there (the trial step is rejected).  With N
 * requested, the analytic Jacobian of p2e_resid_jac (one evaluation gives f
 * and J; before, a forward-difference Jacobian took 1 + 8 evaluations):
 * its 8 columns d f / d q mapped to the free parameters (square pixels:
 * k_u = k_v, the column of k_v is d/dq_0 + d/dq_3; zero skew: no column of
 * s) and scaled to y (d/dy_j = sc_j d/dx_j). */
static int p2e_eval(void *user, const mvg_real *y, mvg_real *cost, mvg_real *JtJ,
                    mvg_real *Jtr)
{
    p2e_ctx *c = (p2e_ctx *)user;
    mvg_real x[8], q[8], s = 0;
    int i, j, k, m = c->n_free, n = c->nres;
    for (j = 0; j < m; j++) x[j] = c->sc[j] * y[j];
    p2e_unpack(c, x, q);
    if (p2e_resid_jac(c->pr, q, c->f, JtJ ? c->J : NULL, (size_t)n, c->ws)) return 1;
    for (i = 0; i < n; i++) s += c->f[i] * c->f[i];
    if (!isfinite(s)) return 1;
    *cost = MVG_R(0.5) * s;
    if (!JtJ) return 0;
    if (c->flags & MVG_RECON_SQUARE_PIXELS)
        for (i = 0; i < n; i++) c->J[3 * (size_t)n + i] += c->J[i];
    for (j = 0, k = 0; j < 8; j++) {               /* compact to the free columns */
        mvg_real *src = c->J + (size_t)j * n, *dst = c->J + (size_t)k * n, sj;
        if (j == 0 && (c->flags & MVG_RECON_SQUARE_PIXELS)) continue;
        if (j == 1 && (c->flags & MVG_RECON_ZERO_SKEW)) continue;
        sj = c->sc[k];
        for (i = 0; i < n; i++) dst[i] = sj * src[i];
        k++;
    }
    if (!mvg_all_finite(c->J, (size_t)n * (size_t)m)) return 1;
    /* J^T J and J^T f: each entry a dot product over the rows in order
     * (J is kept by columns, J[j n + i], so that both are read with unit
     * stride) */
    for (j = 0; j < m; j++) {
        const mvg_real *cj = c->J + (size_t)j * n;
        for (k = j; k < m; k++) {
            const mvg_real *ck = c->J + (size_t)k * n;
            mvg_real a = 0;
            for (i = 0; i < n; i++) a += cj[i] * ck[i];
            JtJ[j * m + k] = JtJ[k * m + j] = a;
        }
        {
            mvg_real g = 0;
            for (i = 0; i < n; i++) g += cj[i] * c->f[i];
            Jtr[j] = g;
        }
    }
    return 0;
}

/* arena reals of mvg_recon_p2e besides mvg_rq's scratch: f, J, the LM's */
static size_t p2e_reals(int nres)
{
    return mvg_size_add(mvg_size_mul((size_t)nres, 1 + 8), MVG_LM_SMALL_SCRATCH(8));
}

/* The allocation plan of mvg_recon_p2e (and of its size query) for nres
 * residuals (6 per estimated view besides the reference; the query takes
 * every view as estimated): one block for f, J and the small LM's
 * scratch, then room for the RQ of the evaluations. */
static mvg_status p2e_plan(int nres, mvg_arena *ws, mvg_real **buf)
{
    *buf = mvg_arena_reals(ws, p2e_reals(nres));
    if (!*buf) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_rq3_workspace());
}

size_t mvg_recon_p2e_workspace(int n_views)
{
    mvg_arena a;
    mvg_real *buf;
    if (n_views < 1 || n_views > INT_MAX / 6) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, p2e_plan(6 * (n_views - 1), &a, &buf));
}

static mvg_status p2e_check_k(const mvg_real K[9])
{
    if (!mvg_all_finite(K, 9)) return MVG_EINVAL;
    if (K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1) return MVG_EINVAL;
    if (!(K[0] > 0) || !(K[4] > 0)) return MVG_EINVAL;
    return MVG_OK;
}

mvg_status mvg_recon_p2e(const mvg_projective *pr, const mvg_recon_p2e_options *o,
                         mvg_real K[9], mvg_real v[3], mvg_recon_p2e_report *rep,
                         mvg_arena *ws)
{
    mvg_recon_p2e_options od;
    mvg_lm_small_options lo;
    mvg_lm_small_report lr;
    p2e_ctx c;
    mvg_real q[8], x[8], *buf, u;
    size_t mark;
    int k;
    mvg_status st;

    if (!pr || !K || !v || !ws) return MVG_EINVAL;
    st = mvg__recon_proj_check(pr);
    if (st != MVG_OK) return st;
    if (!o) {
        mvg_recon_p2e_options_default(&od);
        o = &od;
    }
    if (o->max_iter < 1 || (o->flags & ~(MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS)))
        return MVG_EINVAL;
    if (p2e_check_k(K) != MVG_OK || !mvg_all_finite(v, 3)) return MVG_EINVAL;
    if (mvg__other_views(pr) < 2) return MVG_EDEGENERATE;

    c.pr = pr;
    c.flags = o->flags;
    c.ws = ws;
    c.nres = 6 * mvg__other_views(pr);
    mvg__k_to_params(K, q);
    q[5] = v[0]; q[6] = v[1]; q[7] = v[2];
    if (o->flags & MVG_RECON_ZERO_SKEW) q[1] = 0;
    if (o->flags & MVG_RECON_SQUARE_PIXELS) q[0] = q[3];
    c.n_free = p2e_pack(o->flags, q, x);
    /* LM in y = x / sc: K's entries in units of the start's k_v, v in
     * units of 1 / k_v (v^T K X is dimensionless), so that the step test
     * below weighs every parameter alike; sc a power of 2 (exact) */
    for (u = 1; u < K[4] && u < MVG_R(1e30); u *= 2) {}
    for (; u > K[4] && u > MVG_R(1e-30); u /= 2) {}
    for (k = 0; k < 8; k++) q[k] = k < 5 ? u : 1 / u;
    p2e_pack(o->flags, q, c.sc);
    for (k = 0; k < c.n_free; k++) x[k] /= c.sc[k];

    mark = mvg_arena_mark(ws);
    if ((st = p2e_plan(c.nres, ws, &buf)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    c.f = buf;
    c.J = c.f + c.nres;
    /* stop at a relative cost drop of 100 eps (mvg_lm's default, Hartley
     * §4.2) or a step below eps |y|: mvg_lm's 1e-2 sqrt(eps) was per
     * component, on the whole |y| it stops float runs early (the 100-scene
     * sweep's K errors grew), so the tail runs until the damping gives up */
    mvg_lm_small_options_default(&lo);
    lo.max_iter = o->max_iter;
    lo.ftol = MVG_R(100.0) * MVG_EPS;
    lo.xtol = MVG_EPS;
    lo.step_test = MVG_LM_STEP_NORM;
    lo.gtol = 0;
    st = mvg_lm_small_solve_buf(c.n_free, x, p2e_eval, &c, &lo, &lr, c.J + 8 * c.nres);
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK) return MVG_ESINGULAR;   /* singular at the start */
    for (k = 0; k < c.n_free; k++) x[k] *= c.sc[k];
    p2e_unpack(&c, x, q);
    if (!(q[0] > 0) || !(q[3] > 0)) return MVG_ENONFINITE;
    mvg__k_from_params(q, K);
    for (k = 0; k < 3; k++) v[k] = q[5 + k];
    if (rep) {
        rep->initial_cost = 2 * lr.initial_cost;     /* sum f^2 */
        rep->final_cost = 2 * lr.final_cost;
        rep->iterations = lr.iterations;
        rep->lm_status = lr.termination == MVG_LM_MAX_ITER ? MVG_ENOCONV : MVG_OK;
    }
    return MVG_OK;
}

/* ---------------------------------------------------------- upgrade */

/* The allocation plan of mvg_recon_upgrade (and of its size query): no
 * block of its own, room for the RQ of each camera. */
static mvg_status upgrade_plan(mvg_arena *ws)
{
    return mvg_arena_need(ws, mvg_rq3_workspace());
}

size_t mvg_recon_upgrade_workspace(void)
{
    mvg_arena a;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, upgrade_plan(&a));
}

mvg_status mvg_recon_upgrade(const mvg_tracks *t, const mvg_projective *pr,
                             const mvg_real K[9], const mvg_real v[3],
                             mvg_euclidean *out, mvg_arena *ws)
{
    return mvg__recon_upgrade_sel(t, NULL, pr, K, v, out, ws);
}

/* out of line (GCC): with link-time optimisation its 560-byte M7 frame
 * was merged into its one caller's on the pipeline's deepest stack chain
 * (pl_finals, 344 -> 880 bytes; docs/bench/embedded.md "LTO, session 11") */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
mvg_status mvg__recon_upgrade_sel(const mvg_tracks *t, const unsigned char *sel,
                                  const mvg_projective *pr, const mvg_real K[9],
                                  const mvg_real v[3], mvg_euclidean *out, mvg_arena *ws)
{
    mvg_real Ki[9];
    int i, j, k, pass, n_pos = 0, n_neg = 0;
    mvg_status st;
    if (!pr || !K || !v || !out || !ws || !out->R || !out->t) return MVG_EINVAL;
    if (pr->n_points > 0 && !out->X) return MVG_EINVAL;
    st = mvg__recon_proj_check(pr);
    if (st != MVG_OK) return st;
    if (out->n_views != pr->n_views || out->n_points != pr->n_points) return MVG_EINVAL;
    if (p2e_check_k(K) != MVG_OK || !mvg_all_finite(v, 3)) return MVG_EINVAL;
    if (t && (t->n_views != pr->n_views || t->n_tracks != pr->n_points || t->n_obs < 0 ||
              (t->n_obs > 0 && !t->obs)))
        return MVG_EINVAL;
    if (mvg_inv3(K, Ki) != MVG_OK) return MVG_EINVAL;
    if ((st = upgrade_plan(ws)) != MVG_OK) return st;
    /* all cameras first (they can fail: pass 0 writes nothing), then the
     * same computation again, writing (pass 1) */
    for (pass = 0; pass < 2; pass++)
    for (i = 0; i < pr->n_views; i++) {
        mvg_real A[9], Y[9], Kp[9], Q[9], D[9], p[3], s;
        size_t mark;
        if (!MVG__VIEW_OK(pr, i)) continue;
        mvg__plane_left(pr->P + 12 * i, v, A);
        mvg_mul3(A, K, Y);                  /* P_i H^-1 = ((A - p v^T) K | p) */
        mark = mvg_arena_mark(ws);
        st = mvg_rq3(Y, 3, Kp, 3, Q, 3, ws);
        mvg_arena_reset(ws, mark);
        if (st == MVG_ENOMEM) return st;
        if (st != MVG_OK) return MVG_ESINGULAR;
        mvg_mul3(Ki, Kp, D);
        s = (D[0] + D[4] + D[8]) / 3;
        if (mvg_det3(Q) < 0) {
            for (k = 0; k < 9; k++) Q[k] = -Q[k];
            s = -s;
        }
        if (!(MVG_M(fabs)(s) > 0)) return MVG_ESINGULAR;
        if (!pass) continue;
        for (k = 0; k < 3; k++) p[k] = pr->P[12 * i + 4 * k + 3];
        mvg_mul3v(Ki, p, p);
        for (k = 0; k < 9; k++) out->R[9 * i + k] = Q[k];
        for (k = 0; k < 3; k++) out->t[3 * i + k] = p[k] / s;
    }
    for (j = 0; j < pr->n_points; j++) {
        const mvg_real *X = pr->X + 4 * j;
        mvg_real y[3], w;
        int ok = MVG__POINT_OK(pr, j);
        mvg_mul3v(Ki, X, y);
        w = v[0] * X[0] + v[1] * X[1] + v[2] * X[2] + X[3];
        if (ok && MVG_M(fabs)(w) <= MVG_R(1e3) * MVG_EPS * MVG_M(fabs)(mvg_norm3(y))) ok = 0;
        for (k = 0; k < 3; k++) out->X[3 * j + k] = ok ? y[k] / w : 0;
        if (out->point_ok) out->point_ok[j] = (unsigned char)ok;
    }
    for (i = 0; i < 9; i++) out->K[i] = K[i];
    if (out->view_ok)
        for (i = 0; i < pr->n_views; i++) out->view_ok[i] = (unsigned char)MVG__VIEW_OK(pr, i);
    /* cheirality: the images do not tell a scene from its point reflection */
    if (t) {
        for (k = 0; k < t->n_obs; k++) {
            int vi = t->obs[k].view, pj = t->obs[k].track;
            const mvg_real *R, *X, *tt;
            mvg_real d;
            if (sel && !sel[k]) continue;
            if (vi < 0 || vi >= pr->n_views || pj < 0 || pj >= pr->n_points) continue;
            if (!MVG__VIEW_OK(pr, vi) || !MVG__POINT_OK(pr, pj)) continue;
            if (out->point_ok && !out->point_ok[pj]) continue;
            R = out->R + 9 * vi;
            X = out->X + 3 * pj;
            tt = out->t + 3 * vi;
            d = R[6] * X[0] + R[7] * X[1] + R[8] * X[2] + tt[2];
            if (d > 0) n_pos++;
            else if (d < 0) n_neg++;
        }
        if (n_neg > n_pos) {
            for (j = 0; j < 3 * pr->n_points; j++) out->X[j] = -out->X[j];
            for (i = 0; i < 3 * pr->n_views; i++) out->t[i] = -out->t[i];
        }
    }
    return MVG_OK;
}

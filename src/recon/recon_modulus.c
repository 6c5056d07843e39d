/* src/recon/recon_modulus.c - every plane at infinity of a three-view
 * projective reconstruction that the modulus constraint admits (Pollefeys
 * & Van Gool), by total-degree homotopy continuation.
 *
 * With P_ref = (I | 0), P_i = (A_i | a_i) and the plane at infinity
 * (p^T, 1), the infinite homography of view i is H_i = A_i - a_i p^T
 * (Hartley §7, A (I + t v^T)); it is mu_i K R_i K^-1, so its eigenvalues
 * are mu, mu e^(+-i theta).  For a pair of homographies (X, Y) the pencil
 *   det(lambda X - Y) = d3 lambda^3 - d2 lambda^2 + d1 lambda - d0,
 *   d3 = det X, d2 = tr(adj(X) Y), d1 = tr(X adj(Y)), d0 = det Y,
 * is det X times the characteristic polynomial of Y X^-1, and the modulus
 * constraint (its roots have one modulus) reads
 *   d2^3 d0 = d1^3 d3                                        (*)
 * (c2^3 c0 = c1^3 with c_k = d_k / d3; for X = I it is the constraint of
 * H_i itself).  det(lambda X - Y) = det(B) - p^T adj(B) b with B = lambda
 * A_X - A_Y, b = lambda a_X - a_Y (matrix determinant lemma), so every d_k
 * is affine in p and (*) is a quartic.  Three views give three quartics
 * (pairs (I, H_a), (I, H_b), (H_a, H_b)) in three unknowns: at most
 * 4^3 = 64 isolated roots (Bezout).
 *
 * They are all found by tracking the 64 paths of
 *   h(q, t) = (1 - t) gamma G(q) + t F(q),   G_e(q) = q_e^4 - 1,
 * from the 64 roots of G (q_e in {1, i, -1, -i}) at t = 0 to t = 1 (the
 * "gamma trick": for all but finitely many gamma on the unit circle the
 * paths are smooth for t < 1, and every isolated root of F is the end of
 * one; Sommese & Wampler, The Numerical Solution of Systems of Polynomials,
 * 2005).  A path that leaves |q| < MOD_BIG has gone to a root at infinity
 * (or beyond any plane the cheiral region admits); one whose step falls to
 * its floor within MOD_STALL of t = 1 ends at a singular root (the true
 * plane of noise-free views is one) or creeps to infinity, and is kept as
 * "stalled" with its last point; one the tracker loses before that is
 * counted as failed, so the report says whether the enumeration was
 * complete.  Predictor: classical Runge-Kutta on
 * dq/dt = -h_q^-1 h_t; corrector: Newton at the new t, at most 3 steps,
 * each at most half the last (else the step is halved); three accepted
 * steps in a row double it.  End points are polished by Newton on F. */
#include <string.h>
#include "mvg/recon.h"
#include "mvg/mat3.h"
#include "recon_internal.h"

typedef struct mc {
    mvg_real re, im;
} mc;

static mc c_mk(mvg_real re, mvg_real im)
{
    mc z;
    z.re = re;
    z.im = im;
    return z;
}
static mc c_add(mc a, mc b) { return c_mk(a.re + b.re, a.im + b.im); }
static mc c_sub(mc a, mc b) { return c_mk(a.re - b.re, a.im - b.im); }
static mc c_mul(mc a, mc b) { return c_mk(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re); }
static mc c_scale(mc a, mvg_real s) { return c_mk(a.re * s, a.im * s); }
static mvg_real c_abs2(mc a) { return a.re * a.re + a.im * a.im; }
static mvg_real c_abs(mc a) { return MVG_M(sqrt)(c_abs2(a)); }
/* a / b by Smith's method (no overflow of |b|^2); b != 0.  Out of line
 * (GCC): c_solve3's two divisions inlined were 144 bytes of Cortex-M7 code
 * for this function's 90 */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static mc c_div(mc a, mc b)
{
    mvg_real r, d;
    if (MVG_M(fabs)(b.re) >= MVG_M(fabs)(b.im)) {
        r = b.im / b.re;
        d = b.re + b.im * r;
        return c_mk((a.re + a.im * r) / d, (a.im - a.re * r) / d);
    }
    r = b.re / b.im;
    d = b.re * r + b.im;
    return c_mk((a.re * r + a.im) / d, (a.im * r - a.re) / d);
}

/* gamma = (0.6 + 0.8 i) rotated: a fixed point of the unit circle with no
 * special relation to the system (any but finitely many will do) */
#define MOD_GAMMA_RE MVG_R(0.5963553655)
#define MOD_GAMMA_IM MVG_R(0.8027142106)
#define MOD_MAX_STEPS 4000          /* predictor steps per path            */
#define MOD_BIG (MVG_R(100.0) / MVG_M(sqrt)(MVG_EPS))   /* |q| at infinity */
#define MOD_NEAR_REAL MVG_R(0.05)   /* |Im q| / (1 + |q|) of a near-real root */
#define MOD_SAME MVG_R(1e-4)        /* |q - q'| / (1 + |q|) of one start     */
/* 1 - t below which a path whose step hit its floor (16 MVG_EPS) counts as
 * stalled at its end point: 1e-6 in double, 1e4 MVG_EPS (1.2e-3) in float,
 * where t itself has a spacing of MVG_EPS / 2 below 1 */
#define MOD_STALL (MVG_R(1e4) * MVG_EPS > MVG_R(1e-6) ? MVG_R(1e4) * MVG_EPS : MVG_R(1e-6))

/* the affine forms d_k(q) = D[k][0] + sum_j D[k][1 + j] q_j, k = 0..3, of
 * one pair, scaled to a unit largest coefficient */
typedef struct mod_eq {
    mvg_real D[4][4];
} mod_eq;

/* d0..d3 of the pair (X, Y) (X NULL: I) */
static void pencil_coeffs(const mvg_real *X, const mvg_real Y[9], mvg_real d[4])
{
    mvg_real adjX[9], adjY[9];
    int k;
    mvg_adj3(Y, adjY);
    d[0] = mvg_det3(Y);
    if (!X) {
        d[1] = adjY[0] + adjY[4] + adjY[8];
        d[2] = Y[0] + Y[4] + Y[8];
        d[3] = 1;
        return;
    }
    mvg_adj3(X, adjX);
    d[1] = 0;
    d[2] = 0;
    for (k = 0; k < 9; k++) {
        int r = k / 3, c = k % 3;
        d[1] += X[3 * r + c] * adjY[3 * c + r];     /* tr(X adj Y)   */
        d[2] += adjX[3 * r + c] * Y[3 * c + r];     /* tr(adj(X) Y)  */
    }
    d[3] = mvg_det3(X);
}

/* the equation of the pair (views ia, ib of pr; ia < 0: the reference)
 * in q, p = pc + s q; 0 if its coefficients are all zero or not finite */
static int mod_equation(const mvg_projective *pr, int ia, int ib, const mvg_real pc[3], mvg_real s,
                        mod_eq *e)
{
    mvg_real dv[4][4], p[3], X[9], Y[9], mx = 0;
    int j, k, nz[4];
    for (j = 0; j < 4; j++) {                   /* q = 0, e_1, e_2, e_3 */
        for (k = 0; k < 3; k++) p[k] = pc[k] + (j > 0 && k == j - 1 ? s : 0);
        if (ia >= 0) mvg__plane_left(pr->P + 12 * ia, p, X);
        mvg__plane_left(pr->P + 12 * ib, p, Y);
        pencil_coeffs(ia >= 0 ? X : NULL, Y, dv[j]);
    }
    for (k = 0; k < 4; k++) {
        e->D[k][0] = dv[0][k];
        for (j = 1; j < 4; j++) e->D[k][j] = dv[j][k] - dv[0][k];    /* exact: affine */
        for (j = 0; j < 4; j++)
            if (MVG_M(fabs)(e->D[k][j]) > mx) mx = MVG_M(fabs)(e->D[k][j]);
    }
    if (!(mx > 0) || !(mx <= MVG_REAL_MAX)) return 0;
    for (k = 0; k < 4; k++) {
        nz[k] = 0;
        for (j = 0; j < 4; j++) {
            e->D[k][j] /= mx;
            if (MVG_M(fabs)(e->D[k][j]) > MVG_EPS) nz[k] = 1;
        }
    }
    /* d2^3 d0 - d1^3 d3 vanishes identically when a factor of each term
     * does (a camera A = 0, a = 0, or two equal views) */
    return (nz[2] && nz[0]) || (nz[1] && nz[3]);
}

/* F_e(q) and its gradient (row), complex q; also the size of the two
 * terms of (*) (for the relative residual) in *mag when mag != NULL */
static mc mod_eval(const mod_eq *e, const mc q[3], mc g[3], mvg_real *mag)
{
    mc d[4], t1, t2, d1s, d2s;
    int k, j;
    for (k = 0; k < 4; k++) {
        d[k] = c_mk(e->D[k][0], 0);
        for (j = 0; j < 3; j++) d[k] = c_add(d[k], c_scale(q[j], e->D[k][j + 1]));
    }
    d2s = c_mul(d[2], d[2]);
    d1s = c_mul(d[1], d[1]);
    t1 = c_mul(c_mul(d2s, d[2]), d[0]);        /* d2^3 d0 */
    t2 = c_mul(c_mul(d1s, d[1]), d[3]);        /* d1^3 d3 */
    if (g) {
        mc a2 = c_scale(c_mul(d2s, d[0]), 3), a0 = c_mul(d2s, d[2]);
        mc a1 = c_scale(c_mul(d1s, d[3]), 3), a3 = c_mul(d1s, d[1]);
        for (j = 0; j < 3; j++) {
            mc v = c_add(c_scale(a2, e->D[2][j + 1]), c_scale(a0, e->D[0][j + 1]));
            v = c_sub(v, c_add(c_scale(a1, e->D[1][j + 1]), c_scale(a3, e->D[3][j + 1])));
            g[j] = v;
        }
    }
    if (mag) *mag = c_abs(t1) + c_abs(t2);
    return c_sub(t1, t2);
}

/* Solve the complex 3 x 3 system A x = b (A row-major, destroyed) by
 * Gaussian elimination with partial pivoting; 0 if a pivot is 0 or not
 * finite. */
static int c_solve3(mc A[9], mc b[3], mc x[3])
{
    int c, r, k, piv;
    for (c = 0; c < 3; c++) {
        mvg_real best = -1;
        piv = c;
        for (r = c; r < 3; r++)
            if (c_abs2(A[3 * r + c]) > best) {
                best = c_abs2(A[3 * r + c]);
                piv = r;
            }
        if (!(best > 0) || !(best <= MVG_REAL_MAX)) return 0;
        if (piv != c) {
            mc tmp;
            for (k = 0; k < 3; k++) {
                tmp = A[3 * c + k];
                A[3 * c + k] = A[3 * piv + k];
                A[3 * piv + k] = tmp;
            }
            tmp = b[c];
            b[c] = b[piv];
            b[piv] = tmp;
        }
        for (r = c + 1; r < 3; r++) {
            mc f = c_div(A[3 * r + c], A[3 * c + c]);
            for (k = c; k < 3; k++) A[3 * r + k] = c_sub(A[3 * r + k], c_mul(f, A[3 * c + k]));
            b[r] = c_sub(b[r], c_mul(f, b[c]));
        }
    }
    for (r = 2; r >= 0; r--) {
        mc s = b[r];
        for (k = r + 1; k < 3; k++) s = c_sub(s, c_mul(A[3 * r + k], x[k]));
        x[r] = c_div(s, A[3 * r + r]);
    }
    for (r = 0; r < 3; r++)
        if (!(c_abs2(x[r]) <= MVG_REAL_MAX)) return 0;
    return 1;
}

/* h(q, t) (into hv), h_q (into J) and h_t (into ht, when not NULL) */
static void hom_eval(const mod_eq e[3], const mc q[3], mvg_real t, mc hv[3], mc J[9], mc ht[3])
{
    mc gam = c_mk(MOD_GAMMA_RE, MOD_GAMMA_IM);
    int i, j;
    for (i = 0; i < 3; i++) {
        mc g[3], f = mod_eval(&e[i], q, g, NULL);
        mc q2 = c_mul(q[i], q[i]), q3 = c_mul(q2, q[i]);
        mc G = c_sub(c_mul(q3, q[i]), c_mk(1, 0));
        mc gG = c_mul(gam, G);
        hv[i] = c_add(c_scale(gG, 1 - t), c_scale(f, t));
        for (j = 0; j < 3; j++) J[3 * i + j] = c_scale(g[j], t);
        J[3 * i + i] = c_add(J[3 * i + i], c_scale(c_mul(gam, c_scale(q3, 4)), 1 - t));
        if (ht) ht[i] = c_sub(f, gG);
    }
}

static mvg_real c_norm3(const mc v[3])
{
    return MVG_M(sqrt)(c_abs2(v[0]) + c_abs2(v[1]) + c_abs2(v[2]));
}

/* the tangent dq/dt = -h_q^-1 h_t at (q, t); 0 if h_q is singular */
static int hom_tangent(const mod_eq e[3], const mc q[3], mvg_real t, mc v[3])
{
    mc hv[3], J[9], ht[3];
    int i;
    hom_eval(e, q, t, hv, J, ht);
    for (i = 0; i < 3; i++) ht[i] = c_scale(ht[i], -1);
    return c_solve3(J, ht, v);
}

/* Newton on h(., t) from q (in place): at most maxit steps, each at most
 * half the last; 1 when a step fell below tol (1 + |q|) */
static int hom_correct(const mod_eq e[3], mc q[3], mvg_real t, int maxit, mvg_real tol)
{
    mc hv[3], J[9], dq[3];
    mvg_real last = MVG_REAL_MAX;
    int it, i;
    for (it = 0; it < maxit; it++) {
        mvg_real n;
        hom_eval(e, q, t, hv, J, NULL);
        for (i = 0; i < 3; i++) hv[i] = c_scale(hv[i], -1);
        if (!c_solve3(J, hv, dq)) return 0;
        n = c_norm3(dq);
        if (it > 0 && n > MVG_R(0.5) * last) return 0;
        for (i = 0; i < 3; i++) q[i] = c_add(q[i], dq[i]);
        if (n <= tol * (1 + c_norm3(q))) return 1;
        last = n;
    }
    return 0;
}

enum { MOD_PATH_FINITE = 0, MOD_PATH_INFINITE = 1, MOD_PATH_STALLED = 2, MOD_PATH_FAILED = 3 };

/* one path from q (in place, the start root) to t = 1; the steps taken
 * are added to *steps.  MOD_PATH_STALLED: the step fell below its floor
 * past t = 1 - MOD_STALL (a singular end point, reached at the rate
 * (1 - t)^(1/m) for multiplicity m, or one at infinity, approached as
 * (1 - t)^(-1/m)); q is the last point. */
static int hom_track(const mod_eq e[3], mc q[3], long *steps)
{
    mvg_real t = 0, dt = MVG_R(0.02), dtmin = MVG_R(16.0) * MVG_EPS;
    mvg_real tol = MVG_R(10.0) * MVG_M(sqrt)(MVG_EPS);
    int nsucc = 0, n, i;
    for (n = 0; n < MOD_MAX_STEPS; n++) {
        mc k1[3], k2[3], k3[3], k4[3], qa[3], qp[3];
        mvg_real h = dt < 1 - t ? dt : 1 - t, t1 = h < 1 - t ? t + h : 1;
        int ok;
        (*steps)++;
        ok = hom_tangent(e, q, t, k1);
        for (i = 0; ok && i < 3; i++) qa[i] = c_add(q[i], c_scale(k1[i], h / 2));
        ok = ok && hom_tangent(e, qa, t + h / 2, k2);
        for (i = 0; ok && i < 3; i++) qa[i] = c_add(q[i], c_scale(k2[i], h / 2));
        ok = ok && hom_tangent(e, qa, t + h / 2, k3);
        for (i = 0; ok && i < 3; i++) qa[i] = c_add(q[i], c_scale(k3[i], h));
        ok = ok && hom_tangent(e, qa, t1, k4);
        for (i = 0; ok && i < 3; i++) {
            mc s = c_add(c_add(k1[i], k4[i]), c_scale(c_add(k2[i], k3[i]), 2));
            qp[i] = c_add(q[i], c_scale(s, h / 6));
        }
        ok = ok && hom_correct(e, qp, t1, 3, tol);
        if (ok) {
            for (i = 0; i < 3; i++) q[i] = qp[i];
            t = t1;
            if (c_norm3(q) > MOD_BIG) return MOD_PATH_INFINITE;
            if (t >= 1) return MOD_PATH_FINITE;
            if (++nsucc >= 3) {
                dt = 2 * dt < MVG_R(0.1) ? 2 * dt : MVG_R(0.1);
                nsucc = 0;
            }
        } else {
            dt /= 2;
            nsucc = 0;
            if (dt < dtmin) break;
        }
    }
    return 1 - t <= MOD_STALL ? MOD_PATH_STALLED : MOD_PATH_FAILED;
}

/* Newton on F from q (in place), up to 8 steps; the largest relative
 * residual |F_e| / (|d2^3 d0| + |d1^3 d3|) at the end */
static mvg_real mod_polish(const mod_eq e[3], mc q[3])
{
    mc f[3], J[9], dq[3];
    mvg_real res = 0, mag;
    int it, i;
    for (it = 0; it < 8; it++) {
        for (i = 0; i < 3; i++) f[i] = c_scale(mod_eval(&e[i], q, J + 3 * i, NULL), -1);
        if (!c_solve3(J, f, dq)) break;
        for (i = 0; i < 3; i++) q[i] = c_add(q[i], dq[i]);
        if (c_norm3(dq) <= 4 * MVG_EPS * (1 + c_norm3(q))) break;
    }
    for (i = 0; i < 3; i++) {
        mvg_real r = c_abs(mod_eval(&e[i], q, NULL, &mag));
        r = mag > 0 ? r / mag : r;
        if (r > res) res = r;
    }
    return res;
}

/* the allocation plan: the distinct starts (3 reals each) and their kinds */
static mvg_status mod_plan(mvg_arena *ws, mvg_real **qs, int **kinds)
{
    *qs = mvg_arena_reals(ws, 3 * MVG__MODULUS_PATHS);
    *kinds = mvg_arena_ints(ws, MVG__MODULUS_PATHS);
    return *qs && *kinds ? MVG_OK : MVG_ENOMEM;
}

size_t mvg__recon_modulus_workspace(void)
{
    mvg_arena a;
    mvg_real *qs;
    int *kinds;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, mod_plan(&a, &qs, &kinds));
}

mvg_status mvg__recon_modulus(const mvg_projective *pr, const mvg_real pc[3], mvg_real s,
                              mvg_real *roots, int *kind_out, int *n_roots,
                              mvg__modulus_report *rep, mvg_arena *ws)
{
    mvg__modulus_report r;
    mod_eq e[3];
    mvg_real *qs;
    int *kinds;
    mvg_real tol_im = MVG_R(100.0) * MVG_M(sqrt)(MVG_EPS);
    int views[2], nvw = 0, i, j, k, nr = 0;
    size_t mark;
    mvg_status st;

    if (!pr || !pc || !roots || !kind_out || !n_roots || !ws) return MVG_EINVAL;
    if (!mvg_all_finite(pc, 3) || !(s > 0) || !(s <= MVG_REAL_MAX)) return MVG_EINVAL;
    if ((st = mvg__recon_proj_check(pr)) != MVG_OK) return st;
    for (i = 0; i < pr->n_views; i++)
        if (i != pr->ref_view && MVG__VIEW_OK(pr, i)) {
            if (nvw == 2) return MVG_EINVAL;      /* three estimated views only */
            views[nvw++] = i;
        }
    if (nvw != 2) return MVG_EINVAL;
    memset(&r, 0, sizeof r);
    if (!mod_equation(pr, -1, views[0], pc, s, &e[0]) ||
        !mod_equation(pr, -1, views[1], pc, s, &e[1]) ||
        !mod_equation(pr, views[0], views[1], pc, s, &e[2]))
        return MVG_EDEGENERATE;
    mark = mvg_arena_mark(ws);
    if ((st = mod_plan(ws, &qs, &kinds)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    r.n_paths = MVG__MODULUS_PATHS;
    for (k = 0; k < MVG__MODULUS_PATHS; k++) {
        /* the start root (i^a, i^b, i^c), k = 16 a + 4 b + c */
        static const mvg_real ur[4] = {1, 0, -1, 0}, ui[4] = {0, 1, 0, -1};
        mc q[3], qr[3];
        mvg_real nq, res, dim = 0;
        int kind, cls;
        q[0] = c_mk(ur[k / 16], ui[k / 16]);
        q[1] = c_mk(ur[(k / 4) % 4], ui[(k / 4) % 4]);
        q[2] = c_mk(ur[k % 4], ui[k % 4]);
        kind = hom_track(e, q, &r.steps);
        if (kind == MOD_PATH_INFINITE) {
            r.n_infinite++;
            continue;
        }
        if (kind == MOD_PATH_FAILED) {
            r.n_failed++;
            continue;
        }
        if (kind == MOD_PATH_STALLED) r.n_stalled++;
        else r.n_finite++;
        mod_polish(e, q);
        nq = c_norm3(q);
        for (i = 0; i < 3; i++)
            if (MVG_M(fabs)(q[i].im) > dim) dim = MVG_M(fabs)(q[i].im);
        dim /= 1 + nq;
        if (!(dim <= MOD_NEAR_REAL) || !(nq <= MOD_BIG)) continue;
        /* real Newton from the real part: a real root when it converges
         * (a singular one converges too, linearly); else the real part of
         * a near-real root (a real root of the noise-free system split
         * into a complex cluster by the noise) is still a start */
        for (i = 0; i < 3; i++) qr[i] = c_mk(q[i].re, 0);
        res = mod_polish(e, qr);
        cls = dim <= tol_im && res <= MVG_R(1e3) * MVG_EPS ? MVG__MODULUS_REAL : MVG__MODULUS_NEAR;
        if (cls == MVG__MODULUS_REAL)
            for (i = 0; i < 3; i++) q[i] = qr[i];
        /* one start per point (a root reached by several paths is singular) */
        for (j = 0; j < nr; j++) {
            mvg_real d = 0;
            for (i = 0; i < 3; i++) d += (qs[3 * j + i] - q[i].re) * (qs[3 * j + i] - q[i].re);
            if (MVG_M(sqrt)(d) <= MOD_SAME * (1 + nq)) break;
        }
        if (j < nr) {
            r.n_repeated++;
            if (cls == MVG__MODULUS_REAL && kinds[j] != MVG__MODULUS_REAL) {
                kinds[j] = cls;
                for (i = 0; i < 3; i++) qs[3 * j + i] = q[i].re;
            }
            continue;
        }
        kinds[nr] = cls;
        for (i = 0; i < 3; i++) qs[3 * nr + i] = q[i].re;
        nr++;
    }
    for (j = 0; j < nr; j++) {
        if (kinds[j] == MVG__MODULUS_REAL) r.n_real++;
        else r.n_near++;
    }
    for (j = 0; j < nr; j++) {
        for (i = 0; i < 3; i++) roots[3 * j + i] = pc[i] + s * qs[3 * j + i];
        kind_out[j] = kinds[j];
    }
    *n_roots = nr;
    mvg_arena_reset(ws, mark);
    if (rep) *rep = r;
    return MVG_OK;
}

/* src/recon/kan_affine.c - affine-camera factorization, Kanatani §5 and
 * Appendix C (C.1 steps 1-13; models C.3-C.6). */
#include "mvg/affine.h"
#include "mvg/eig.h"
#include "mvg/svd.h"
#include "mvg/lu.h"
#include "mvg/mat3.h"
#include <limits.h>
#include <string.h>

#define SQRT2 MVG_R(1.41421356237309504880)

/* The allocation plan of mvg_affine_factorize (and of its size query), for
 * d = 2m: C (57) and its eigenvectors E (d x d), the eigenvalues ev and
 * the centroid uc (d), the motion Mot (d x 3), one block Rk for R, R', t
 * and P per view (9 + 9 + 3 + 8 per view), the shape Sk (n x 3), then room
 * for the kernels run one after another: the d x d, 6 x 6 and 3 x 3
 * eigen-decompositions, the 6 x 6 solve and the rotations' full-U SVDs. */
static mvg_status aff_plan(int m, int n, mvg_arena *ws, mvg_real **C, mvg_real **E,
                           mvg_real **ev, mvg_real **uc, mvg_real **Mot, mvg_real **Rk,
                           mvg_real **Sk)
{
    size_t d = 2 * (size_t)m, dd = mvg_size_mul(d, d);
    mvg_status st;
    *C = mvg_arena_reals(ws, dd);
    *E = mvg_arena_reals(ws, dd);
    *ev = mvg_arena_reals(ws, d);
    *uc = mvg_arena_reals(ws, d);
    *Mot = mvg_arena_reals(ws, mvg_size_mul(d, 3));
    *Rk = mvg_arena_reals(ws, mvg_size_mul((size_t)m, 9 + 9 + 3 + 8));
    *Sk = mvg_arena_reals(ws, mvg_size_mul((size_t)n, 3));
    if (!*C || !*E || !*ev || !*uc || !*Mot || !*Rk || !*Sk) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_eig_workspace(2 * m))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_eig_workspace(6))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_eig_workspace(3))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_lu_workspace(6))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_svd_workspace(3, 3, MVG_SVD_FULL_U))) != MVG_OK)
        return st;
    return mvg_arena_need(ws, mvg_svd_workspace(3, 2, MVG_SVD_FULL_U));
}

size_t mvg_affine_factorize_workspace(int m, int n)
{
    mvg_arena a;
    mvg_real *C, *E, *ev, *uc, *Mot, *Rk, *Sk;
    if (m < 1 || n < 1 || m > INT_MAX / 2) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, aff_plan(m, n, &a, &C, &E, &ev, &uc, &Mot, &Rk, &Sk));
}

/* Row w(a, b) with (a, T b) = w . tau for T of (124), symmetrised. */
static void wrow(const mvg_real a[3], const mvg_real b[3], mvg_real w[6])
{
    w[0] = a[0] * b[0];
    w[1] = a[1] * b[1];
    w[2] = a[2] * b[2];
    w[3] = (a[1] * b[2] + a[2] * b[1]) / SQRT2;
    w[4] = (a[2] * b[0] + a[0] * b[2]) / SQRT2;
    w[5] = (a[0] * b[1] + a[1] * b[0]) / SQRT2;
}

/* B += r r^T, c += rhs r.  Homogeneous rows (rhs 0) are scaled to unit
 * length first: the exact solution is unchanged and every view weighs the
 * same, which keeps the least eigenvalue of B well separated. */
static void accum(mvg_real B[36], mvg_real c[6], mvg_real r[6], mvg_real rhs)
{
    int i, j;
    if (rhs == 0) {
        mvg_real nr = 0;
        for (i = 0; i < 6; i++) nr += r[i] * r[i];
        nr = MVG_M(sqrt)(nr);
        if (nr > 0)
            for (i = 0; i < 6; i++) r[i] /= nr;
    }
    for (i = 0; i < 6; i++) {
        for (j = 0; j < 6; j++) B[i * 6 + j] += r[i] * r[j];
        c[i] += r[i] * rhs;
    }
}

static mvg_real quad(const mvg_real T[9], const mvg_real a[3], const mvg_real b[3])
{
    int i, j;
    mvg_real s = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) s += a[i] * T[i * 3 + j] * b[j];
    return s;
}


/* Step 5: the 6x6 system B tau = c (121)-(123) or B tau = lambda_min tau,
 * built as the normal matrix of the per-view linear metric constraints
 * (119), (128), (134), (142) - B is the same tensor as (120), (129), (136),
 * (144) in the 6x6 arrangement of (121). */
static void metric_system(mvg_affine_model model, int m, const mvg_real *Q,
                          const mvg_real *uc, const mvg_real *f, mvg_real B[36],
                          mvg_real c[6])
{
    int k, i;
    memset(B, 0, 36 * sizeof(mvg_real));
    memset(c, 0, 6 * sizeof(mvg_real));
    for (k = 0; k < m; k++) {
        const mvg_real *q1 = Q + (size_t)(2 * k) * 3, *q2 = q1 + 3;
        mvg_real w11[6], w22[6], w12[6], r[6];
        wrow(q1, q1, w11);
        wrow(q2, q2, w22);
        wrow(q1, q2, w12);
        switch (model) {
        case MVG_AFFINE_ORTHOGRAPHIC:   /* (119) */
            accum(B, c, w11, 1);
            accum(B, c, w22, 1);
            accum(B, c, w12, 0);
            break;
        case MVG_AFFINE_WEAK_PERSPECTIVE:   /* (128) without f^2/t_z^2 */
            for (i = 0; i < 6; i++) r[i] = w11[i] - w22[i];
            accum(B, c, r, 0);
            accum(B, c, w12, 0);
            break;
        case MVG_AFFINE_PARAPERSPECTIVE: {  /* (134)-(135), f^2/t_z^2 eliminated */
            mvg_real f2 = f[k] * f[k];
            mvg_real al = 1 / (1 + uc[2 * k] * uc[2 * k] / f2);
            mvg_real be = 1 / (1 + uc[2 * k + 1] * uc[2 * k + 1] / f2);
            mvg_real ga = uc[2 * k] * uc[2 * k + 1] / f2;
            for (i = 0; i < 6; i++) r[i] = al * w11[i] - be * w22[i];
            accum(B, c, r, 0);
            for (i = 0; i < 6; i++) r[i] = 2 * w12[i] - ga * (al * w11[i] + be * w22[i]);
            accum(B, c, r, 0);
            break;
        }
        default: {                          /* generic (142)-(143) */
            mvg_real A = uc[2 * k] * uc[2 * k + 1];
            mvg_real C = uc[2 * k] * uc[2 * k] - uc[2 * k + 1] * uc[2 * k + 1];
            for (i = 0; i < 6; i++) r[i] = A * (w11[i] - w22[i]) - C * w12[i];
            accum(B, c, r, 0);
            break;
        }
        }
    }
}

/* R = U diag(1, 1, det(V U^T)) V^T from the SVD X = V L U^T of X whose
 * columns are the rows of R (126); X given as 3 x ncol (ncol 2 or 3, a
 * missing third column is zero as in (125), (132)). */
static mvg_status rot_from(const mvg_real *X, int ncol, mvg_real R[9], mvg_arena *ws)
{
    mvg_real s[3], V[9], U[9], D[9];
    mvg_status st;
    int i, j, k;
    mvg_real det;
    st = mvg_svd(3, ncol, X, ncol, s, V, 3, U, ncol, MVG_SVD_FULL_U, ws);
    if (st != MVG_OK) return st;
    if (ncol == 2) {   /* right singular vectors of (X 0): blockdiag(U2, 1) */
        mvg_real U2[4];
        memcpy(U2, U, sizeof U2);
        U[0] = U2[0]; U[1] = U2[1]; U[2] = 0;
        U[3] = U2[2]; U[4] = U2[3]; U[5] = 0;
        U[6] = 0; U[7] = 0; U[8] = 1;
    }
    /* D = V U^T; det(D) = +-1 */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real a = 0;
            for (k = 0; k < 3; k++) a += V[i * 3 + k] * U[j * 3 + k];
            D[i * 3 + j] = a;
        }
    det = mvg_det3(D) < 0 ? MVG_R(-1.0) : MVG_R(1.0);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            R[i * 3 + j] = U[i * 3 + 0] * V[j * 3 + 0] + U[i * 3 + 1] * V[j * 3 + 1]
                         + det * U[i * 3 + 2] * V[j * 3 + 2];
    return MVG_OK;
}

static int min_views(mvg_affine_model model)
{
    switch (model) {
    case MVG_AFFINE_ORTHOGRAPHIC: return 2;
    case MVG_AFFINE_GENERIC: return 5;
    default: return 3;
    }
}

/* Steps 1-2 and the matrix of step 3: in the n tracks uv (ld apart, d = 2M
 * coordinates each); out the centroid uc (56) (d) and the full symmetric
 * scatter C (57) (d x d). */
static void aff_scatter(int d, int n, const mvg_real *uv, int ld, mvg_real *uc, mvg_real *C)
{
    int i, j, a;
    for (i = 0; i < d; i++) {
        mvg_real s = 0;
        for (a = 0; a < n; a++) s += uv[(size_t)a * ld + i];
        uc[i] = s / (mvg_real)n;
    }
    for (i = 0; i < d; i++)
        for (j = 0; j <= i; j++) {
            mvg_real s = 0;
            for (a = 0; a < n; a++)
                s += (uv[(size_t)a * ld + i] - uc[i]) * (uv[(size_t)a * ld + j] - uc[j]);
            C[(size_t)i * d + j] = s;
            C[(size_t)j * d + i] = s;
        }
}

/* Step 5: in Q (2M x 3), uc, f; out the metric matrix T (124), for the
 * non-orthographic models with det T >= 0.  MVG_OK, MVG_EDEGENERATE (B
 * singular, or its least eigenvalue not simple) or the kernels' status. */
static mvg_status aff_metric(mvg_affine_model model, int m, const mvg_real *Q,
                             const mvg_real *uc, const mvg_real *f, mvg_real T[9],
                             mvg_arena *ws)
{
    mvg_real B[36], c[6], tau[6], w6[6], V6[36];
    mvg_status st;
    int i;
    metric_system(model, m, Q, uc, f, B, c);
    if (model == MVG_AFFINE_ORTHOGRAPHIC) {
        memcpy(tau, c, sizeof tau);
        st = mvg_lu_solve(6, 1, B, 6, tau, 1, ws);   /* (123) */
        if (st == MVG_ESINGULAR) st = MVG_EDEGENERATE;
        if (st != MVG_OK) return st;
    } else {
        st = mvg_eig_jacobi(6, B, 6, w6, V6, 6, NULL, ws);
        if (st != MVG_OK) return st;
        /* the least eigenvalue must be simple, else T is not determined */
        if (!(w6[1] > MVG_R(64.0) * MVG_EPS * (MVG_M(fabs)(w6[5]) + MVG_REAL_MIN)) )
            return MVG_EDEGENERATE;
        for (i = 0; i < 6; i++) tau[i] = V6[i * 6];
    }
    T[0] = tau[0]; T[4] = tau[1]; T[8] = tau[2];       /* (124) */
    T[5] = T[7] = tau[3] / SQRT2;
    T[2] = T[6] = tau[4] / SQRT2;
    T[1] = T[3] = tau[5] / SQRT2;
    if (model != MVG_AFFINE_ORTHOGRAPHIC) {
        if (mvg_det3(T) < 0)
            for (i = 0; i < 9; i++) T[i] = -T[i];
    }
    return MVG_OK;
}

/* Steps 7 and 10 for view k: in Q, the motion Mot (both 2M x 3), uc, T
 * and f; out the matrix X whose SVD gives R_k (3 x ncol, *ncol 2 or 3),
 * Pi_k (2 x 3) and t_k (tt).  MVG_OK or MVG_EDEGENERATE. */
static mvg_status aff_view(mvg_affine_model model, int k, const mvg_real *Q,
                           const mvg_real *Mot, const mvg_real *uc, const mvg_real T[9],
                           const mvg_real *f, mvg_real X[9], mvg_real Pi[6],
                           mvg_real tt[3], int *ncol)
{
    const mvg_real *q1 = Q + (size_t)(2 * k) * 3, *q2 = q1 + 3;
    const mvg_real *m1 = Mot + (size_t)(2 * k) * 3, *m2 = m1 + 3;
    mvg_real ttx = uc[2 * k], tty = uc[2 * k + 1];
    mvg_real tx, ty, tz;
    mvg_real q11 = quad(T, q1, q1), q22 = quad(T, q2, q2), q12 = quad(T, q1, q2);
    int i;
    *ncol = 2;
    switch (model) {
    case MVG_AFFINE_ORTHOGRAPHIC:
        tx = ttx; ty = tty; tz = 0;
        for (i = 0; i < 3; i++) { X[i * 2] = m1[i]; X[i * 2 + 1] = m2[i]; }
        Pi[0] = 1; Pi[1] = 0; Pi[2] = 0; Pi[3] = 0; Pi[4] = 1; Pi[5] = 0;   /* (127) */
        break;
    case MVG_AFFINE_WEAK_PERSPECTIVE: {
        mvg_real den = q11 + q22, sc;
        if (!(den > 0)) return MVG_EDEGENERATE;
        tz = f[k] * MVG_M(sqrt)(2 / den);                 /* (130) */
        sc = tz / f[k];
        tx = sc * ttx; ty = sc * tty;                     /* (131) */
        for (i = 0; i < 3; i++) { X[i * 2] = sc * m1[i]; X[i * 2 + 1] = sc * m2[i]; } /* (132) */
        Pi[0] = 1 / sc; Pi[1] = 0; Pi[2] = 0;             /* (133) */
        Pi[3] = 0; Pi[4] = 1 / sc; Pi[5] = 0;
        break;
    }
    case MVG_AFFINE_PARAPERSPECTIVE: {
        mvg_real f2 = f[k] * f[k];
        mvg_real al = 1 / (1 + ttx * ttx / f2), be = 1 / (1 + tty * tty / f2);
        mvg_real den = al * q11 + be * q22, sc, ax, ay, r3[3], mc[3], g;
        if (!(den > 0)) return MVG_EDEGENERATE;
        tz = f[k] * MVG_M(sqrt)(2 / den);                 /* (137) */
        sc = tz / f[k];
        tx = sc * ttx; ty = sc * tty;                     /* (131) */
        ax = tx / tz; ay = ty / tz;
        mvg_cross3(m1, m2, mc);
        g = sc / (1 + ax * ax + ay * ay);
        for (i = 0; i < 3; i++) r3[i] = g * (sc * mc[i] - ax * m1[i] - ay * m2[i]); /* (138) */
        for (i = 0; i < 3; i++) {
            X[i * 3] = sc * m1[i] + ax * r3[i];
            X[i * 3 + 1] = sc * m2[i] + ay * r3[i];
            X[i * 3 + 2] = r3[i];
        }
        *ncol = 3;
        Pi[0] = 1 / sc; Pi[1] = 0; Pi[2] = -ax / sc;      /* (140) */
        Pi[3] = 0; Pi[4] = 1 / sc; Pi[5] = -ay / sc;
        break;
    }
    default: {   /* generic: (145)-(148) */
        /* (145) is the normal equation of (142) for 1/zeta^2, beta^2;
         * it is solved in the variable b = beta^2 |~t|^2 with the unit
         * direction c = ~t/|~t| (same solution, condition number <= 6
         * instead of ~|~t|^4). */
        mvg_real s2 = ttx * ttx + tty * tty, iz2, be2, ze, be, r3[3], mc[3], g;
        if (!(s2 > MVG_EPS * (q11 + q22) / (MVG_M(fabs)(T[0]) + MVG_M(fabs)(T[4]) + MVG_M(fabs)(T[8]) + MVG_REAL_MIN))) {
            iz2 = (q11 + q22) / 2; be2 = 0;   /* ~t = 0: beta unobservable */
        } else {
            mvg_real rr = MVG_M(sqrt)(s2), cx = ttx / rr, cy = tty / rr;
            mvg_real a22 = cx * cx * cx * cx + cy * cy * cy * cy + cx * cx * cy * cy;
            mvg_real b1 = q11 + q22, b2 = cx * cx * q11 + cy * cy * q22 + cx * cy * q12;
            mvg_real det = 2 * a22 - 1;
            iz2 = (a22 * b1 - b2) / det;
            be2 = (2 * b2 - b1) / det / s2;
        }
        if (!(iz2 > 0)) return MVG_EDEGENERATE;
        if (be2 < 0) be2 = 0;
        ze = 1 / MVG_M(sqrt)(iz2);
        be = MVG_M(sqrt)(be2);
        tx = ze * ttx; ty = ze * tty; tz = 0;             /* (146) */
        mvg_cross3(m1, m2, mc);
        g = ze / (1 + be2 * (tx * tx + ty * ty));
        for (i = 0; i < 3; i++)
            r3[i] = g * (ze * mc[i] - be * (tx * m1[i] + ty * m2[i])); /* (147) */
        for (i = 0; i < 3; i++) {
            X[i * 3] = ze * m1[i] + be * tx * r3[i];
            X[i * 3 + 1] = ze * m2[i] + be * ty * r3[i];
            X[i * 3 + 2] = r3[i];
        }
        *ncol = 3;
        Pi[0] = 1 / ze; Pi[1] = 0; Pi[2] = -be * tx / ze; /* (148) */
        Pi[3] = 0; Pi[4] = 1 / ze; Pi[5] = -be * ty / ze;
        break;
    }
    }
    tt[0] = tx; tt[1] = ty; tt[2] = tz;
    return MVG_OK;
}

/* Steps 11 and 13 for view k: in Pi_k (2 x 3), R_k (Rv), uc; out block k of
 * the motion Mot (112) and of P (Pk8: 2 x 4, the centroid last) and the
 * mirror rotation R'_k = Omega_k R_k (Rmv). */
static void aff_view_finish(int k, const mvg_real Pi[6], const mvg_real *Rv,
                            const mvg_real *uc, mvg_real *Mot, mvg_real *Pk8, mvg_real *Rmv)
{
    mvg_real n3[3], Om[9], nn;
    int a, i, j;
    /* Step 11 (112): block k of M = Pi_k R_k. */
    for (a = 0; a < 2; a++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (i = 0; i < 3; i++) s += Pi[a * 3 + i] * Rv[i * 3 + j];
            Mot[(size_t)(2 * k + a) * 3 + j] = s;
            Pk8[a * 4 + j] = s;
        }
    Pk8[3] = uc[2 * k];
    Pk8[7] = uc[2 * k + 1];
    /* Step 13: Omega_k = 2 n n^T / |n|^2 - I, n spanning the null space
     * of Pi_k: (0,0,1) for (127)/(133), t_k for (141), (149). */
    mvg_cross3(Pi, Pi + 3, n3);
    nn = n3[0] * n3[0] + n3[1] * n3[1] + n3[2] * n3[2];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) Om[i * 3 + j] = 2 * n3[i] * n3[j] / nn - (i == j ? 1 : 0);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (a = 0; a < 3; a++) s += Om[i * 3 + a] * Rv[a * 3 + j];
            Rmv[i * 3 + j] = s;
        }
}

/* Step 12 (113): in uv (n tracks, ld apart), uc and the motion Mot (d x 3);
 * out the shape Sk (n x 3), s = (M^T M)^-1 M^T (u - u_C), and *res2 the sum
 * of squared residuals.  MVG_OK or MVG_EDEGENERATE (M^T M singular). */
static mvg_status aff_shape(int d, int n, const mvg_real *uv, int ld, const mvg_real *uc,
                            const mvg_real *Mot, mvg_real *Sk, mvg_real *res2)
{
    mvg_real MtM[9], iM[9], r2 = 0;
    int a, i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (k = 0; k < d; k++) s += Mot[(size_t)k * 3 + i] * Mot[(size_t)k * 3 + j];
            MtM[i * 3 + j] = s;
        }
    if (mvg_inv3(MtM, iM) != MVG_OK) return MVG_EDEGENERATE;
    for (a = 0; a < n; a++) {
        mvg_real b[3] = {0, 0, 0};
        const mvg_real *u = uv + (size_t)a * ld;
        for (k = 0; k < d; k++)
            for (j = 0; j < 3; j++) b[j] += Mot[(size_t)k * 3 + j] * (u[k] - uc[k]);
        for (j = 0; j < 3; j++)
            Sk[(size_t)a * 3 + j] = iM[j * 3] * b[0] + iM[j * 3 + 1] * b[1] + iM[j * 3 + 2] * b[2];
        for (k = 0; k < d; k++) {
            const mvg_real *mr = Mot + (size_t)k * 3;
            mvg_real e = u[k] - uc[k] - (mr[0] * Sk[(size_t)a * 3] + mr[1] * Sk[(size_t)a * 3 + 1]
                                         + mr[2] * Sk[(size_t)a * 3 + 2]);
            r2 += e * e;
        }
    }
    *res2 = r2;
    return MVG_OK;
}

mvg_status mvg_affine_factorize(int m, int n, const mvg_real *uv, int ld,
                                mvg_affine_model model, const mvg_real *f,
                                mvg_real *R, mvg_real *Rm, mvg_real *t,
                                mvg_real *S, mvg_real *Sm, mvg_real *P,
                                mvg_affine_report *rep, mvg_arena *ws)
{
    size_t mark;
    int d, k, i, j, need_f;
    mvg_real *C, *E, *ev, *uc, *Mot, *Rk, *tk, *Pk, *Sk;
    mvg_real T[9], lam[3], Vt[9];
    mvg_real res2 = 0, sig[4] = {0, 0, 0, 0};
    mvg_status st = MVG_OK;

    if (!uv || !R || !t || !S || !ws || m < 1 || n < 1 || ld < 2 * m)
        return MVG_EINVAL;
    if ((unsigned)model > (unsigned)MVG_AFFINE_GENERIC) return MVG_EINVAL;
    need_f = model == MVG_AFFINE_WEAK_PERSPECTIVE || model == MVG_AFFINE_PARAPERSPECTIVE;
    if (need_f) {
        if (!f) return MVG_EINVAL;
        for (k = 0; k < m; k++)
            if (!(f[k] > 0) || !mvg_all_finite(f + k, 1)) return MVG_EINVAL;
    }
    if (!mvg_mat_finite(n, 2 * m, uv, ld)) return MVG_EINVAL;
    if (m < min_views(model) || n < 4) return MVG_EDEGENERATE;

    d = 2 * m;
    mark = mvg_arena_mark(ws);
    if ((st = aff_plan(m, n, ws, &C, &E, &ev, &uc, &Mot, &Rk, &Sk)) != MVG_OK) goto out;
    tk = Rk + (size_t)m * 18;     /* Rk: R (9m) then R' (9m) */
    Pk = tk + (size_t)m * 3;

    /* Steps 1-2: centroid (56); ~t_k = its components.  Step 3: basis of
     * the fitted affine space, eigenvectors of C (57) for the three
     * largest eigenvalues. */
    aff_scatter(d, n, uv, ld, uc, C);
    st = mvg_eig_jacobi(d, C, d, ev, E, d, NULL, ws);
    if (st != MVG_OK) goto out;
    for (i = 0; i < 4 && i < d; i++)
        sig[i] = MVG_M(sqrt)(ev[d - 1 - i] > 0 ? ev[d - 1 - i] : 0);
    /* rank 3 (eigenvalues of C are the squared singular values) */
    if (d < 3 || !(ev[d - 3] > MVG_R(64.0) * MVG_EPS * (mvg_real)d * ev[d - 1])) {
        st = MVG_EDEGENERATE;
        goto out;
    }
    /* Step 4: Q (2M x 3) into C's storage; row 2k+a-1 is q+_k(a). */
    for (i = 0; i < d; i++)
        for (j = 0; j < 3; j++) C[(size_t)i * 3 + j] = E[(size_t)i * d + (d - 1 - j)];

    /* Step 5: metric matrix T. */
    if ((st = aff_metric(model, m, C, uc, f, T, ws)) != MVG_OK) goto out;
    /* Step 6: eigen-decomposition of T. */
    st = mvg_eig_jacobi(3, T, 3, lam, Vt, 3, NULL, ws);
    if (st != MVG_OK) goto out;
    if (!(lam[0] > MVG_R(64.0) * MVG_EPS * lam[2])) { st = MVG_EDEGENERATE; goto out; }

    /* Step 8: M = Q V diag(sqrt(lambda)) (111), columns by decreasing lambda. */
    for (i = 0; i < d; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            int col = 2 - j;
            for (k = 0; k < 3; k++) s += C[(size_t)i * 3 + k] * Vt[k * 3 + col];
            Mot[(size_t)i * 3 + j] = MVG_M(sqrt)(lam[col]) * s;
        }

    /* Steps 7, 10, 11 and 13 per view. */
    for (k = 0; k < m; k++) {
        mvg_real X[9], Pi[6], tt[3];
        mvg_real *Rv = Rk + (size_t)k * 9, *Rmv = Rk + (size_t)(m + k) * 9;
        int ncol;
        if ((st = aff_view(model, k, C, Mot, uc, T, f, X, Pi, tt, &ncol)) != MVG_OK) goto out;
        st = rot_from(X, ncol, Rv, ws);                        /* (126) */
        if (st != MVG_OK) goto out;
        tk[3 * k] = tt[0]; tk[3 * k + 1] = tt[1]; tk[3 * k + 2] = tt[2];
        aff_view_finish(k, Pi, Rv, uc, Mot, Pk + (size_t)k * 8, Rmv);
    }

    /* Step 12 (113): s = (M^T M)^-1 M^T (u - u_C). */
    if ((st = aff_shape(d, n, uv, ld, uc, Mot, Sk, &res2)) != MVG_OK) goto out;
    if (!mvg_all_finite(Rk, (size_t)m * 29) || !mvg_all_finite(Sk, (size_t)n * 3)) {
        st = MVG_EDEGENERATE;
        goto out;
    }

    /* Outputs. */
    memcpy(R, Rk, (size_t)m * 9 * sizeof(mvg_real));
    if (Rm) memcpy(Rm, Rk + (size_t)m * 9, (size_t)m * 9 * sizeof(mvg_real));
    memcpy(t, tk, (size_t)m * 3 * sizeof(mvg_real));
    memcpy(S, Sk, (size_t)n * 3 * sizeof(mvg_real));
    if (Sm)
        for (i = 0; i < 3 * n; i++) Sm[i] = -Sk[i];
    if (P) memcpy(P, Pk, (size_t)m * 8 * sizeof(mvg_real));
    if (rep) {
        memcpy(rep->sigma, sig, sizeof sig);
        memcpy(rep->T, T, sizeof T);
        rep->residual = MVG_M(sqrt)(res2 / ((mvg_real)n * (mvg_real)m));
    }
out:
    mvg_arena_reset(ws, mark);
    return st;
}

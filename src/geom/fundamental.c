/* src/geom/fundamental.c - fundamental matrix: normalized 8-point, 7-point,
 * from cameras (Kanatani (20)), epipoles, lines, distances, canonical pair
 * (Hartley §6). */
#include "mvg/fundamental.h"
#include "mvg/normalize.h"
#include "mvg/svd.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include <string.h>

#define DEG_TOL (64 * MVG_EPS)   /* relative singular-value floor */

static mvg_status check_pairs(int n, const mvg_real *x1, int ld1, const mvg_real *x2, int ld2)
{
    if (mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK || mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    return MVG_OK;
}

/* Row of the linear system x2^T F x1 = 0 in the entries of F (row-major). */
static void epi_row(const mvg_real T1[9], const mvg_real T2[9], const mvg_real *p1,
                    const mvg_real *p2, mvg_real *row)
{
    mvg_real a = T1[0] * p1[0] + T1[2], b = T1[4] * p1[1] + T1[5];
    mvg_real c = T2[0] * p2[0] + T2[2], d = T2[4] * p2[1] + T2[5];
    row[0] = c * a; row[1] = c * b; row[2] = c;
    row[3] = d * a; row[4] = d * b; row[5] = d;
    row[6] = a;     row[7] = b;     row[8] = 1;
}

/* F = T2^T Fn T1, then unit norm / sign. */
static void denormalize(const mvg_real T1[9], const mvg_real T2[9], const mvg_real Fn[9],
                        mvg_real F[9])
{
    mvg_real A[9], T2t[9];
    mvg_transpose3(T2, T2t);
    mvg_mul3(T2t, Fn, A);
    mvg_mul3(A, T1, F);
    mvg__geom_sign_unit(9, F);
}

/* The supported range of the 8-point routine (issue 19 item 5): the
 * matches are read as y = 2^-e x with 2^e near max |x|, so the centroid,
 * the spread and the normalizing similarity Tt of y stay in range for any
 * finite x; T = Tt diag(2^-e, 2^-e, 1) is never formed.  Powers of two
 * scale every rounding exactly, so in the normal range this is the same
 * arithmetic as mvg_normalize_2d on x.  *sc = 2^-e (finite: e is clamped
 * where max |x| is subnormal). */
static mvg_status f8_normalize(int n, const mvg_real *x, int ld, mvg_real Tt[9],
                               mvg_real *sc, int *e)
{
    mvg_real big = 0;
    int i, k;
    for (i = 0; i < n; i++)
        for (k = 0; k < 2; k++) big = MVG_M(fmax)(big, MVG_M(fabs)(x[(size_t)i * ld + k]));
    *e = 0;
    if (big > 0) (void)mvg_frexp(big, e);
    while (!(mvg_ldexp(MVG_R(1.0), -*e) <= MVG_REAL_MAX)) (*e)++;
    *sc = mvg_ldexp(MVG_R(1.0), -*e);
    /* centroid, mean distance and similarity of y = sc x: the arithmetic
     * of mvg_normalize_2d (normalize.c), on y */
    return mvg__geom_similarity_2d(n, x, ld, *sc, Tt);
}

/* F = diag(2^-e2, 2^-e2, 1) G diag(2^-e1, 2^-e1, 1) / norm for G = Tt2^T
 * Fn Tt1 (of order one), the powers folded in with a common shift so that
 * no entry overflows and the largest stays normal; then unit norm / sign
 * as denormalize. */
static void f8_denormalize(const mvg_real T1[9], const mvg_real T2[9], const mvg_real Fn[9],
                           int e1, int e2, mvg_real F[9])
{
    mvg_real A[9], T2t[9];
    int ex[9], i, k, top = 0, any = 0;
    mvg_transpose3(T2, T2t);
    mvg_mul3(T2t, Fn, A);
    mvg_mul3(A, T1, F);
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++) {
            int j = 3 * i + k, fe = 0;
            ex[j] = -(i < 2 ? e2 : 0) - (k < 2 ? e1 : 0);
            if (F[j] != 0) {
                (void)mvg_frexp(F[j], &fe);
                if (!any || ex[j] + fe > top) top = ex[j] + fe;
                any = 1;
            }
        }
    for (k = 0; k < 9; k++) F[k] = mvg_ldexp(F[k], ex[k] - top);
    mvg__geom_sign_unit(9, F);
}

/* The allocation plan of mvg_fundamental_8pt (and of its size query): the
 * n x 9 system A, its right vectors VA, then room for the SVD of A, the
 * null vector of A (n < 9) and the rank-2 SVD, which run one after
 * another on what is left. */
static mvg_status f8_plan(int n, mvg_arena *ws, mvg_real **A, mvg_real **VA)
{
    mvg_status st;
    *A = mvg_arena_reals(ws, mvg_size_mul((size_t)n, 9));
    *VA = mvg_arena_reals(ws, 81);
    if (!*A || !*VA) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_svd_workspace(n, 9, 0))) != MVG_OK) return st;
    if (n < 9 && (st = mvg_arena_need(ws, mvg_null_vector_workspace(n, 9))) != MVG_OK)
        return st;
    return mvg_arena_need(ws, mvg_svd_workspace(3, 3, 0));
}

size_t mvg_fundamental_8pt_workspace(int n)
{
    mvg_arena m;
    mvg_real *A, *VA;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&m);
    return mvg_arena_query(&m, f8_plan(n < 8 ? 8 : n, &m, &A, &VA));
}

/* Singular values s[min(m,9)] of the m x 9 system A (m >= 7) and its
 * least-squares null vector f (unit).  For m >= 9 from one SVD; for
 * m < 9 the values come from the SVD of A and f from mvg_null_vector (no
 * zero padding rows). */
static mvg_status null9(int m, const mvg_real *A, mvg_real *s, mvg_real *VA, mvg_real f[9],
                        mvg_arena *ws)
{
    mvg_status st;
    int j;
    if (m >= 9) {
        st = mvg_svd(m, 9, A, 9, s, NULL, 9, VA, 9, 0, ws);
        if (st == MVG_OK)
            for (j = 0; j < 9; j++) f[j] = VA[j * 9 + 8];
        return st;
    }
    st = mvg_svd(m, 9, A, 9, s, NULL, 9, NULL, 9, 0, ws);
    if (st == MVG_OK) st = mvg_null_vector(m, 9, A, 9, f, NULL, NULL, ws);
    return st;
}

mvg_status mvg_fundamental_8pt(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                               int ld2, mvg_real F[9], mvg_arena *ws)
{
    mvg_real T1[9], T2[9], s[9], Fn[9], U[9], V[9], sv[3], *A, *VA, sc1, sc2;
    size_t mark;
    mvg_status st;
    int m, i, j, k, e1, e2;
    if (!F || !ws || check_pairs(n, x1, ld1, x2, ld2) != MVG_OK) return MVG_EINVAL;
    if (n < 8) return MVG_EDEGENERATE;
    if ((st = f8_normalize(n, x1, ld1, T1, &sc1, &e1)) != MVG_OK) return st;
    if ((st = f8_normalize(n, x2, ld2, T2, &sc2, &e2)) != MVG_OK) return st;
    mark = mvg_arena_mark(ws);
    m = n;
    if ((st = f8_plan(m, ws, &A, &VA)) != MVG_OK) { mvg_arena_reset(ws, mark); return st; }
    for (i = 0; i < n; i++) {
        const mvg_real *p1 = x1 + (size_t)i * ld1, *p2 = x2 + (size_t)i * ld2;
        mvg_real y1[2], y2[2];
        y1[0] = sc1 * p1[0]; y1[1] = sc1 * p1[1];
        y2[0] = sc2 * p2[0]; y2[1] = sc2 * p2[1];
        epi_row(T1, T2, y1, y2, A + (size_t)i * 9);
    }
    st = null9(m, A, s, VA, Fn, ws);
    if (st == MVG_OK && !(s[7] > DEG_TOL * s[0])) st = MVG_EDEGENERATE;
    if (st == MVG_OK) {
        /* rank 2: zero the smallest singular value of Fn */
        st = mvg_svd(3, 3, Fn, 3, sv, U, 3, V, 3, 0, ws);
    }
    if (st == MVG_OK) {
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                mvg_real acc = 0;
                for (k = 0; k < 2; k++) acc += U[3 * i + k] * sv[k] * V[3 * j + k];
                Fn[3 * i + j] = acc;
            }
        f8_denormalize(T1, T2, Fn, e1, e2, F);
    }
    mvg_arena_reset(ws, mark);
    return st;
}

/* ----------------------------------------------------------- 7-point */

/* The real roots of the monic cubic l^3 + a l^2 + b l + c in closed form
 * (Numerical Recipes 5.6: three by the trigonometric form when R^2 < Q^3,
 * else one by Cardano's), unpolished; returns their count, 1 or 3.  The
 * 7-point solver (below) and the rotation test of a homography (gric.c)
 * polish them by Newton on their own polynomials. */
int mvg__geom_cubic_monic(mvg_real a, mvg_real b, mvg_real c, mvg_real z[3])
{
    mvg_real Q = (a * a - 3 * b) / 9, R = (2 * a * a * a - 9 * a * b + 27 * c) / 54;
    mvg_real Q3 = Q * Q * Q;
    if (R * R < Q3) {                                /* three real roots */
        mvg_real cth = R / MVG_M(sqrt)(Q3), sq = -2 * MVG_M(sqrt)(Q);
        mvg_real th = mvg_atan2(MVG_M(sqrt)((1 - cth) * (1 + cth)), cth);  /* acos */
        z[0] = sq * mvg_cos(th / 3) - a / 3;
        z[1] = sq * mvg_cos((th + 2 * MVG_PI) / 3) - a / 3;
        z[2] = sq * mvg_cos((th - 2 * MVG_PI) / 3) - a / 3;
        return 3;
    } else {
        mvg_real A = (R >= 0 ? MVG_R(-1.0) : MVG_R(1.0)) *
                     mvg_cbrt(MVG_M(fabs)(R) + MVG_M(sqrt)(R * R - Q3));
        mvg_real B = (A != 0) ? Q / A : 0;
        z[0] = (A + B) - a / 3;
        return 1;
    }
}

/* Real roots of c3 a^3 + c2 a^2 + c1 a + c0; returns the count (0..3). */
static int cubic_roots(mvg_real c3, mvg_real c2, mvg_real c1, mvg_real c0, mvg_real r[3])
{
    mvg_real big = MVG_M(fmax)(MVG_M(fmax)(MVG_M(fabs)(c3), MVG_M(fabs)(c2)),
                               MVG_M(fmax)(MVG_M(fabs)(c1), MVG_M(fabs)(c0)));
    int nr = 0, i, it;
    if (!(big > 0)) return 0;
    if (MVG_M(fabs)(c3) <= 16 * MVG_EPS * big) {     /* quadratic or linear */
        if (MVG_M(fabs)(c2) <= 16 * MVG_EPS * big) {
            if (c1 == 0) return 0;
            r[0] = -c0 / c1;
            return 1;
        } else {
            mvg_real disc = c1 * c1 - 4 * c2 * c0, q;
            if (disc < 0) return 0;
            q = -MVG_R(0.5) * (c1 + (c1 >= 0 ? MVG_R(1.0) : MVG_R(-1.0)) * MVG_M(sqrt)(disc));
            r[nr++] = q / c2;
            if (q != 0) r[nr++] = c0 / q;
            return nr;
        }
    } else {
        nr = mvg__geom_cubic_monic(c2 / c3, c1 / c3, c0 / c3, r);
        for (i = 0; i < nr; i++)                     /* polish by Newton */
            for (it = 0; it < 2; it++) {
                mvg_real x = r[i];
                mvg_real f = ((c3 * x + c2) * x + c1) * x + c0;
                mvg_real df = (3 * c3 * x + 2 * c2) * x + c1;
                if (df != 0) r[i] = x - f / df;
            }
        return nr;
    }
}

static mvg_real det_comb(mvg_real a, const mvg_real F1[9], const mvg_real F2[9])
{
    mvg_real G[9];
    int j;
    for (j = 0; j < 9; j++) G[j] = a * F1[j] + (1 - a) * F2[j];
    return mvg_det3(G);
}

/* The allocation plan of mvg_fundamental_7pt (and of its size query): the
 * 7 x 9 system A; its null space is found in place. */
static mvg_status f7_plan(mvg_arena *ws, mvg_real **A)
{
    *A = mvg_arena_reals(ws, 63);
    return *A ? MVG_OK : MVG_ENOMEM;
}

/* The two-dimensional null space of the 7 x 9 system A (row-major,
 * destroyed) by Gauss-Jordan elimination with complete pivoting: A becomes
 * [I | B] in permuted columns and the null vectors are (-B e_k ; e_k),
 * k = 1, 2, scaled to unit norm.  MVG_EDEGENERATE when a pivot falls
 * below DEG_TOL of the first (rank < 7: the seven matches do not fix a
 * pencil of F).  About 1.5 k flops against three SVDs before (the 7-point
 * solver is the inner loop of RANSAC). */
static mvg_status f7_null2(mvg_real *A, mvg_real N1[9], mvg_real N2[9])
{
    int perm[9], r, i, j;
    mvg_real p0 = 0;
    for (j = 0; j < 9; j++) perm[j] = j;
    for (r = 0; r < 7; r++) {
        int bi = r, bj = r, tmpi;
        mvg_real b = 0, piv, t;
        for (i = r; i < 7; i++)
            for (j = r; j < 9; j++) {
                mvg_real v = MVG_M(fabs)(A[9 * i + j]);
                if (v > b) {
                    b = v;
                    bi = i;
                    bj = j;
                }
            }
        if (r == 0) p0 = b;
        if (!(p0 > 0) || !(b > DEG_TOL * p0)) return MVG_EDEGENERATE;
        for (j = 0; j < 9; j++) {                 /* rows r <-> bi */
            t = A[9 * r + j];
            A[9 * r + j] = A[9 * bi + j];
            A[9 * bi + j] = t;
        }
        for (i = 0; i < 7; i++) {                 /* columns r <-> bj */
            t = A[9 * i + r];
            A[9 * i + r] = A[9 * i + bj];
            A[9 * i + bj] = t;
        }
        tmpi = perm[r];
        perm[r] = perm[bj];
        perm[bj] = tmpi;
        piv = A[9 * r + r];
        for (j = r; j < 9; j++) A[9 * r + j] /= piv;
        for (i = 0; i < 7; i++) {
            mvg_real f = A[9 * i + r];
            if (i == r || f == 0) continue;
            for (j = r; j < 9; j++) A[9 * i + j] -= f * A[9 * r + j];
        }
    }
    for (r = 0; r < 2; r++) {
        mvg_real *N = r == 0 ? N1 : N2, nn = 0;
        N[perm[7 + r]] = 1;
        N[perm[8 - r]] = 0;
        for (i = 0; i < 7; i++) N[perm[i]] = -A[9 * i + 7 + r];
        for (j = 0; j < 9; j++) nn += N[j] * N[j];
        nn = MVG_M(sqrt)(nn);
        for (j = 0; j < 9; j++) N[j] /= nn;
    }
    return MVG_OK;
}

size_t mvg_fundamental_7pt_workspace(void)
{
    mvg_arena m;
    mvg_real *A;
    mvg_arena_init_measure(&m);
    return mvg_arena_query(&m, f7_plan(&m, &A));
}

/* out of line (GCC): with link-time optimisation its 872-byte M7 frame
 * was merged into the F RANSAC's, which then calls the 8-point solver on
 * top of it on the pipeline's deepest stack chain (docs/bench/embedded.md
 * "LTO, session 11") */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
mvg_status mvg_fundamental_7pt(const mvg_real *x1, int ld1, const mvg_real *x2, int ld2,
                               mvg_real F[27], int *nsol, mvg_arena *ws)
{
    mvg_real T1[9], T2[9], F1[9], F2[9], G[9], out[27], roots[3];
    mvg_real d0, d1, dm, d2, c0, c1, c2, c3, p, *A;
    size_t mark;
    mvg_status st;
    int i, j, nr, ns = 0;
    if (!F || !nsol || !ws || check_pairs(7, x1, ld1, x2, ld2) != MVG_OK) return MVG_EINVAL;
    if ((st = mvg_normalize_2d(7, x1, ld1, T1)) != MVG_OK) return st;
    if ((st = mvg_normalize_2d(7, x2, ld2, T2)) != MVG_OK) return st;
    mark = mvg_arena_mark(ws);
    if ((st = f7_plan(ws, &A)) != MVG_OK) { mvg_arena_reset(ws, mark); return st; }
    for (i = 0; i < 7; i++)
        epi_row(T1, T2, x1 + (size_t)i * ld1, x2 + (size_t)i * ld2, A + (size_t)i * 9);
    /* the two-dimensional null space (the pencil F1, F2) */
    st = f7_null2(A, F1, F2);
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK) return st;
    /* det(a F1 + (1 - a) F2) is a cubic in a: interpolate at a = 0, 1, -1, 2 */
    d0 = det_comb(MVG_R(0.0), F1, F2);
    d1 = det_comb(MVG_R(1.0), F1, F2);
    dm = det_comb(MVG_R(-1.0), F1, F2);
    d2 = det_comb(MVG_R(2.0), F1, F2);
    c0 = d0;
    c2 = (d1 + dm) / 2 - c0;
    p = (d1 - dm) / 2;                      /* c3 + c1 */
    c3 = (d2 - c0 - 4 * c2 - 2 * p) / 6;
    c1 = p - c3;
    nr = cubic_roots(c3, c2, c1, c0, roots);
    for (i = 0; i < nr; i++) {
        for (j = 0; j < 9; j++) G[j] = roots[i] * F1[j] + (1 - roots[i]) * F2[j];
        if (!MVG__FINITE(G, 9)) continue;
        denormalize(T1, T2, G, out + 9 * ns);
        if (MVG__FINITE(out + 9 * ns, 9)) ns++;
    }
    if (ns == 0) return MVG_EDEGENERATE;
    memcpy(F, out, (size_t)ns * 9 * sizeof *F);
    *nsol = ns;
    return MVG_OK;
}

/* ------------------------------------------------------ from cameras */

mvg_status mvg_fundamental_from_cameras(const mvg_real P1[12], const mvg_real P2[12],
                                        mvg_real F[9])
{
    /* (k, l) with eps_ikl = +1 for i = 0, 1, 2 */
    static const int ck[3] = {1, 2, 0}, cl[3] = {2, 0, 1};
    mvg_real out[9], n1 = 0, n2 = 0, nf;
    int i, j;
    if (!P1 || !P2 || !F || !MVG__FINITE(P1, 12) || !MVG__FINITE(P2, 12)) return MVG_EINVAL;
    for (i = 0; i < 12; i++) { n1 += P1[i] * P1[i]; n2 += P2[i] * P2[i]; }
    /* Kanatani (20) with the views swapped (our x2^T F x1 = 0); each of the
     * four nonzero (k,l),(m,n) orderings contributes the same term, so
     * F_ij = 4 det(P2^k; P2^l; P1^m; P1^n) for the cyclic (i,k,l), (j,m,n). */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            out[3 * i + j] = 4 * mvg__geom_det4_rows(P2 + 4 * ck[i], P2 + 4 * cl[i],
                                                P1 + 4 * ck[j], P1 + 4 * cl[j]);
    nf = mvg__geom_sign_unit(9, out);
    if (!(nf > DEG_TOL * n1 * n2)) return MVG_EDEGENERATE;
    memcpy(F, out, sizeof out);
    return MVG_OK;
}

/* ------------------------------------------------ epipoles and lines */

size_t mvg_fundamental_epipoles_workspace(void)
{
    return mvg_svd_workspace(3, 3, 0);
}

/* SVD-based epipoles; st MVG_EDEGENERATE when rank F < 2. */
static mvg_status epipoles(const mvg_real F[9], mvg_real e1[3], mvg_real e2[3],
                           mvg_arena *ws)
{
    mvg_real s[3], U[9], V[9];
    int i;
    mvg_status st = mvg_svd(3, 3, F, 3, s, U, 3, V, 3, 0, ws);
    if (st != MVG_OK) return st;
    if (!(s[1] > DEG_TOL * s[0])) return MVG_EDEGENERATE;
    for (i = 0; i < 3; i++) { e1[i] = V[3 * i + 2]; e2[i] = U[3 * i + 2]; }
    mvg__geom_sign_unit(3, e1);
    mvg__geom_sign_unit(3, e2);
    return MVG_OK;
}

mvg_status mvg_fundamental_epipoles(const mvg_real F[9], mvg_real e1[3], mvg_real e2[3],
                                    mvg_arena *ws)
{
    mvg_real a[3], b[3];
    mvg_status st;
    if (!F || !ws || !MVG__FINITE(F, 9)) return MVG_EINVAL;
    st = epipoles(F, a, b, ws);
    if (st != MVG_OK) return st;
    if (e1) memcpy(e1, a, sizeof a);
    if (e2) memcpy(e2, b, sizeof b);
    return MVG_OK;
}

mvg_status mvg_fundamental_epilines(const mvg_real F[9], int view, int n, const mvg_real *x,
                                    int ld, mvg_real *l, int ldl)
{
    int pass, i, k;
    if (!F || !MVG__FINITE(F, 9) || (view != 1 && view != 2) || ldl < 3 ||
        (n > 0 && !l) || mvg__geom_check_pts(n, 2, x, ld) != MVG_OK)
        return MVG_EINVAL;
    /* pass 0 checks every line is defined, pass 1 writes */
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i < n; i++) {
            const mvg_real *p = x + (size_t)i * ld;
            mvg_real v[3], h;
            for (k = 0; k < 3; k++)
                v[k] = view == 1 ? F[3 * k] * p[0] + F[3 * k + 1] * p[1] + F[3 * k + 2]
                                 : F[k] * p[0] + F[3 + k] * p[1] + F[6 + k];
            h = MVG_M(sqrt)(v[0] * v[0] + v[1] * v[1]);
            if (pass == 0) {
                if (!(h > MVG_REAL_MIN)) return MVG_EDEGENERATE;
            } else {
                for (k = 0; k < 3; k++) l[(size_t)i * ldl + k] = v[k] / h;
            }
        }
    return MVG_OK;
}

mvg_status mvg_fundamental_sampson(const mvg_real F[9], int n, const mvg_real *x1, int ld1,
                                   const mvg_real *x2, int ld2, mvg_real *d)
{
    int i;
    if (!F || !MVG__FINITE(F, 9) || (n > 0 && !d) || check_pairs(n, x1, ld1, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    for (i = 0; i < n; i++)
        d[i] = mvg__geom_sampson1(F, x1 + (size_t)i * ld1, x2 + (size_t)i * ld2);
    return MVG_OK;
}

mvg_status mvg_fundamental_symmetric(const mvg_real F[9], int n, const mvg_real *x1,
                                     int ld1, const mvg_real *x2, int ld2, mvg_real *d)
{
    int i;
    if (!F || !MVG__FINITE(F, 9) || (n > 0 && !d) || check_pairs(n, x1, ld1, x2, ld2) != MVG_OK)
        return MVG_EINVAL;
    for (i = 0; i < n; i++) {
        const mvg_real *p = x1 + (size_t)i * ld1, *q = x2 + (size_t)i * ld2;
        mvg_real a0 = F[0] * p[0] + F[1] * p[1] + F[2];
        mvg_real a1 = F[3] * p[0] + F[4] * p[1] + F[5];
        mvg_real a2 = F[6] * p[0] + F[7] * p[1] + F[8];
        mvg_real b0 = F[0] * q[0] + F[3] * q[1] + F[6];
        mvg_real b1 = F[1] * q[0] + F[4] * q[1] + F[7];
        mvg_real e = q[0] * a0 + q[1] * a1 + a2, ha = a0 * a0 + a1 * a1, hb = b0 * b0 + b1 * b1;
        mvg_real s = 0;
        (void)a2;
        if (ha > 0) s += e * e / ha;
        if (hb > 0) s += e * e / hb;
        d[i] = MVG_M(sqrt)(s);
    }
    return MVG_OK;
}

/* ------------------------------------------------- canonical cameras */

size_t mvg_fundamental_cameras_workspace(void)
{
    return mvg_fundamental_epipoles_workspace();
}

mvg_status mvg_fundamental_cameras(const mvg_real F[9], mvg_real P1[12], mvg_real P2[12],
                                   mvg_arena *ws)
{
    mvg_real e1[3], e2[3], S[9], M[9];
    mvg_status st;
    int i, j;
    if (!F || !P1 || !P2 || !ws || !MVG__FINITE(F, 9)) return MVG_EINVAL;
    st = epipoles(F, e1, e2, ws);
    if (st != MVG_OK) return st;
    /* Hartley §6: F = [p']x M.  With unit p' = e2 and e2^T F = 0,
     * [p']x (-[p']x F) = F - p' p'^T F = F (rank-2 part of F). */
    mvg_skew3(e2, S);
    mvg_mul3(S, F, M);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) M[3 * i + j] = -M[3 * i + j] + e2[i] * e1[j];
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            P1[4 * i + j] = (i == j) ? 1 : 0;
            P2[4 * i + j] = M[3 * i + j];
        }
        P1[4 * i + 3] = 0;
        P2[4 * i + 3] = e2[i];
    }
    return MVG_OK;
}

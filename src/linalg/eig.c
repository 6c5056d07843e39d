/* src/linalg/eig.c - symmetric eigen-decomposition by cyclic Jacobi
 * (Hartley §8 solves X^T X a = lambda a and C = U D U^T this way).
 *
 * Row-cyclic Jacobi (Golub & Van Loan Alg. 8.5.3) with Rutishauser's
 * rotation formulas: each rotation J(p, q, theta) zeroes a_pq of
 * A <- J^T A J; the rotations accumulate in V, so A V = V diag(w) with V
 * orthogonal to working precision.  Threshold strategy: during the first
 * three sweeps only entries above 0.2 * (sum of |a_pq|) / n^2 are rotated
 * (skips work on the small ones that later rotations would fill in again);
 * from the start an entry is set to zero when it is negligible relative to
 * its diagonal pair, |a_pq| <= eps sqrt(|a_pp| |a_qq|) (the relative test of
 * Demmel & Veselic, which keeps tiny eigenvalues of graded matrices
 * accurate).  Converged when every off-diagonal entry is zero; a sweep
 * limit turns non-convergence into MVG_ENOCONV.
 *
 * Storage: the working matrix is kept as its strict upper triangle S and
 * its diagonal d (as in Numerical Recipes' jacobi), so a rotation touches
 * each of the 2(n-2) other entries of rows/columns p and q once; V is kept
 * transposed (Vt rows = eigenvectors) so its update is contiguous.
 */
#include "mvg/eig.h"
#include "linalg_priv.h"

#define EIG_MAX_SWEEPS 60
/* sqrt(smallest normal) / eps: above it, squares are normal to full precision */
#define EIG_TINY (MVG_M(sqrt)(MVG_REAL_MIN) / MVG_EPS)

/* The allocation plan of mvg_eig_jacobi (and of its size query, which
 * takes want_v = 1): the strict upper triangle S, the transposed
 * eigenvectors Vt (only when wanted), the diagonal d and the order perm. */
static mvg_status eig_plan(int n, int want_v, mvg_arena *ws, mvg_real **S, mvg_real **Vt,
                           mvg_real **d, int **perm)
{
    size_t nn = mvg_size_mul((size_t)n, (size_t)n);
    *S = mvg_arena_reals(ws, nn);
    *Vt = want_v ? mvg_arena_reals(ws, nn) : NULL;
    *d = mvg_arena_reals(ws, (size_t)n);
    *perm = mvg_arena_ints(ws, (size_t)n);
    return *S && (*Vt || !want_v) && *d && *perm ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_eig_workspace(int n)
{
    mvg_arena m;
    mvg_real *S, *Vt, *d;
    int *perm;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&m);
    return mvg_arena_query(&m, eig_plan(n, 1, &m, &S, &Vt, &d, &perm));
}

/* |x| negligible next to the diagonal pair (d1, d2), or below the range
 * where relative accuracy means anything.  (d1 d2 cannot overflow: the
 * matrix is scaled to max |a_ij| < 1; if it underflows the test is merely
 * conservative.) */
static int negligible(mvg_real x, mvg_real d1, mvg_real d2)
{
    mvg_real ax = MVG_M(fabs)(x);
    return ax <= MVG_EPS * MVG_M(sqrt)(MVG_M(fabs)(d1 * d2)) || ax <= MVG_REAL_MIN / MVG_EPS;
}

/* The plane rotation of Rutishauser's formulas on the pair (g, h):
 * g' = g - s (h + tau g), h' = h + s (g - tau h). */
#define EIG_ROT(g, h) do { mvg_real g_ = (g), h_ = (h); \
        (g) = g_ - s * (h_ + tau * g_); (h) = h_ + s * (g_ - tau * h_); } while (0)

/* EIG_ROT over two disjoint contiguous rows (restrict, and unrolled by two
 * so that -O2's straight-line vectoriser pairs the operations). */
static void rot_rows(int len, mvg_real *restrict x, mvg_real *restrict y, mvg_real s,
                     mvg_real tau)
{
    int k = 0;
#ifndef __OPTIMIZE_SIZE__     /* -Os: the plain loop, the same arithmetic */
    for (; k + 1 < len; k += 2) {
        mvg_real g0 = x[k], h0 = y[k], g1 = x[k + 1], h1 = y[k + 1];
        x[k] = g0 - s * (h0 + tau * g0);
        x[k + 1] = g1 - s * (h1 + tau * g1);
        y[k] = h0 + s * (g0 - tau * h0);
        y[k + 1] = h1 + s * (g1 - tau * h1);
    }
#endif
    for (; k < len; k++) {
        mvg_real g = x[k], h = y[k];
        x[k] = g - s * (h + tau * g);
        y[k] = h + s * (g - tau * h);
    }
}

/* One rotation annihilating a_pq (p < q) of the matrix held as its strict
 * upper triangle in S and its diagonal in d. */
static void rotate(int n, mvg_real *S, size_t lds, mvg_real *d, mvg_real *Vt, int p, int q)
{
    mvg_real *sp = S + (size_t)p * lds, *sq = S + (size_t)q * lds;
    mvg_real apq = sp[q], h = d[q] - d[p], g = 2 * apq, ah = MVG_M(fabs)(h), t, r, c, s, tau;
    int k;
    /* t = tan(phi), the smaller root of t^2 + 2 t theta - 1 = 0 with
     * theta = h / g (Golub & Van Loan 8.5.2), written without the division
     * for theta: t = sign(h) g / (|h| + sqrt(h^2 + g^2)).  The matrix is
     * scaled to |a_ij| < 1, so h^2 + g^2 cannot overflow; where it could
     * lose precision to underflow, the theta form is used. */
    if (ah > EIG_TINY || MVG_M(fabs)(g) > EIG_TINY) {
        t = g / (ah + MVG_M(sqrt)(h * h + g * g));
        if (h < 0) t = -t;
    } else {
        mvg_real theta = h / g;
        if (MVG_M(fabs)(theta) > 1)
            t = 1 / (MVG_M(fabs)(theta) * (1 + MVG_M(sqrt)(1 + 1 / (theta * theta))));
        else
            t = 1 / (MVG_M(fabs)(theta) + MVG_M(sqrt)(1 + theta * theta));
        if (theta < 0) t = -t;
    }
    r = MVG_M(sqrt)(1 + t * t);
    c = 1 / r;
    s = t * c;
    tau = t / (1 + r);              /* = s / (1 + c) */
    d[p] -= t * apq;
    d[q] += t * apq;
    sp[q] = 0;
    /* rows/columns p and q, reading the upper triangle only:
     * a_kp, a_kq at S[k][p], S[k][q] (k < p), S[p][k], S[k][q] (p < k < q),
     * S[p][k], S[q][k] (k > q) */
    for (k = 0; k < p; k++) EIG_ROT(S[(size_t)k * lds + p], S[(size_t)k * lds + q]);
    for (k = p + 1; k < q; k++) EIG_ROT(sp[k], S[(size_t)k * lds + q]);
    rot_rows(n - q - 1, sp + q + 1, sq + q + 1, s, tau);
    if (Vt) rot_rows(n, Vt + (size_t)p * (size_t)n, Vt + (size_t)q * (size_t)n, s, tau);
}

/* Row-cyclic sweeps; returns the sweep count or -1 at the limit. */
static int jacobi_sweeps(int n, mvg_real *S, mvg_real *d, mvg_real *Vt)
{
    size_t lds = (size_t)n;
    int sweep, p, q;
    for (sweep = 1; sweep <= EIG_MAX_SWEEPS; sweep++) {
        mvg_real off = 0, thresh;
        for (p = 0; p < n - 1; p++)
            for (q = p + 1; q < n; q++) {
                mvg_real *x = S + (size_t)p * lds + q;
                if (*x != 0 && negligible(*x, d[p], d[q])) *x = 0;
                off += MVG_M(fabs)(*x);
            }
        if (off == 0) return sweep - 1;
        thresh = sweep <= 3 ? MVG_R(0.2) * off / ((mvg_real)n * (mvg_real)n) : 0;
        for (p = 0; p < n - 1; p++)
            for (q = p + 1; q < n; q++) {
                mvg_real x = S[(size_t)p * lds + q];
                if (x == 0) continue;
                if (negligible(x, d[p], d[q])) {
                    S[(size_t)p * lds + q] = 0;
                    continue;
                }
                if (MVG_M(fabs)(x) <= thresh) continue;
                rotate(n, S, lds, d, Vt, p, q);
            }
    }
    return -1;
}

mvg_status mvg_eig_jacobi(int n, const mvg_real *A, int lda, mvg_real *w,
                          mvg_real *V, int ldv, int *sweeps, mvg_arena *ws)
{
    size_t mark, ldn = (size_t)n;
    mvg_real *S, *Vt, *d, amax = 0, scale;
    int *perm, i, j, k, nsw, expo = 0;
    mvg_status st;

    if (!ws || n < 0 || lda < (n > 1 ? n : 1)) return MVG_EINVAL;
    if (n > 0 && (!A || !w)) return MVG_EINVAL;
    if (V && ldv < (n > 1 ? n : 1)) return MVG_EINVAL;
    /* only the lower triangle is read */
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) {
            mvg_real x = A[(size_t)i * (size_t)lda + j];
            if (!isfinite(x)) return MVG_EINVAL;
            if (MVG_M(fabs)(x) > amax) amax = MVG_M(fabs)(x);
        }
    st = MVG_OK;
    mark = mvg_arena_mark(ws);
    if (eig_plan(n, V != NULL, ws, &S, &Vt, &d, &perm) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    /* exact power-of-two scaling keeps every intermediate in range (for a
     * subnormal amax, 2^-expo is past MVG_REAL_MAX: mvg__scale_pow2) */
    if (amax > 0) (void)mvg_frexp(amax, &expo);
    scale = mvg_ldexp(MVG_R(1.0), -expo);
    for (i = 0; i < n; i++) {
        for (j = 0; j < i; j++) S[(size_t)j * ldn + i] =
                mvg__scale_pow2(A[(size_t)i * (size_t)lda + j], scale, expo);
        d[i] = mvg__scale_pow2(A[(size_t)i * (size_t)lda + i], scale, expo);
    }
    if (Vt)
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) Vt[(size_t)i * ldn + j] = i == j ? 1 : 0;
    nsw = jacobi_sweeps(n, S, d, Vt);
    if (nsw < 0) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOCONV;
    }
    /* ascending order (insertion sort; stable) */
    for (i = 0; i < n; i++) {
        k = i;
        while (k > 0 && d[perm[k - 1]] > d[i]) {
            perm[k] = perm[k - 1];
            k--;
        }
        perm[k] = i;
    }
    for (k = 0; k < n; k++)
        w[k] = mvg_ldexp(d[perm[k]], expo);
    if (V)
        for (i = 0; i < n; i++)
            for (k = 0; k < n; k++)
                V[(size_t)i * (size_t)ldv + k] = Vt[(size_t)perm[k] * ldn + i];
    if (sweeps) *sweeps = nsw;
    mvg_arena_reset(ws, mark);
    return st;
}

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
 * Storage: the working matrix S is kept full (both triangles), so a
 * rotation updates rows p and q contiguously and mirrors them into the
 * columns; V is kept transposed (Vt rows = eigenvectors), contiguous too.
 */
#include "mvg/eig.h"

#define EIG_MAX_SWEEPS 60

size_t mvg_eig_workspace(int n)
{
    size_t nn;
    if (n < 0) return 0;
    nn = mvg_size_mul((size_t)n, (size_t)n);
    return mvg_size_add(mvg_size_add(mvg_ws_reals(nn), mvg_ws_reals(nn)),
                        mvg_ws_ints((size_t)n));
}

/* |x| negligible next to the diagonal pair (d1, d2), or below the range
 * where relative accuracy means anything. */
static int negligible(mvg_real x, mvg_real d1, mvg_real d2)
{
    mvg_real ax = MVG_M(fabs)(x);
    return ax <= MVG_EPS * MVG_M(sqrt)(MVG_M(fabs)(d1)) * MVG_M(sqrt)(MVG_M(fabs)(d2)) ||
           ax <= MVG_REAL_MIN / MVG_EPS;
}

/* One rotation annihilating S[p][q] (p < q), S n x n full symmetric. */
static void rotate(int n, mvg_real *S, size_t lds, mvg_real *Vt, int p, int q)
{
    mvg_real *sp = S + (size_t)p * lds, *sq = S + (size_t)q * lds;
    mvg_real apq = sp[q], app = sp[p], aqq = sq[q];
    mvg_real theta = (aqq - app) / (2 * apq), t, c, s, tau;
    int r;
    /* t = tan(phi), the smaller root of t^2 + 2 t theta - 1 = 0
     * (Golub & Van Loan 8.5.2); overflow-safe for huge theta */
    if (MVG_M(fabs)(theta) > 1)
        t = 1 / (MVG_M(fabs)(theta) * (1 + MVG_M(sqrt)(1 + 1 / (theta * theta))));
    else
        t = 1 / (MVG_M(fabs)(theta) + MVG_M(sqrt)(1 + theta * theta));
    if (theta < 0) t = -t;
    c = 1 / MVG_M(sqrt)(1 + t * t);
    s = t * c;
    tau = s / (1 + c);
    sp[p] = app - t * apq;
    sq[q] = aqq + t * apq;
    sp[q] = sq[p] = 0;
    /* Rutishauser's update of the other entries of rows/columns p, q:
     * a_rp' = a_rp - s (a_rq + tau a_rp), a_rq' = a_rq + s (a_rp - tau a_rq) */
    for (r = 0; r < n; r++) {
        mvg_real x, y;
        if (r == p || r == q) continue;
        x = sp[r];
        y = sq[r];
        sp[r] = x - s * (y + tau * x);
        sq[r] = y + s * (x - tau * y);
    }
    for (r = 0; r < n; r++) {
        if (r == p || r == q) continue;
        S[(size_t)r * lds + p] = sp[r];
        S[(size_t)r * lds + q] = sq[r];
    }
    if (Vt) {
        mvg_real *vp = Vt + (size_t)p * (size_t)n, *vq = Vt + (size_t)q * (size_t)n;
        for (r = 0; r < n; r++) {
            mvg_real x = vp[r], y = vq[r];
            vp[r] = x - s * (y + tau * x);
            vq[r] = y + s * (x - tau * y);
        }
    }
}

/* Row-cyclic sweeps on S; returns the sweep count or -1 at the limit. */
static int jacobi_sweeps(int n, mvg_real *S, mvg_real *Vt)
{
    size_t lds = (size_t)n;
    int sweep, p, q;
    for (sweep = 1; sweep <= EIG_MAX_SWEEPS; sweep++) {
        mvg_real off = 0, thresh;
        for (p = 0; p < n - 1; p++)
            for (q = p + 1; q < n; q++) {
                mvg_real *x = S + (size_t)p * lds + q;
                if (*x != 0 && negligible(*x, S[(size_t)p * lds + p], S[(size_t)q * lds + q]))
                    *x = S[(size_t)q * lds + p] = 0;
                off += MVG_M(fabs)(*x);
            }
        if (off == 0) return sweep - 1;
        thresh = sweep <= 3 ? MVG_R(0.2) * off / ((mvg_real)n * (mvg_real)n) : 0;
        for (p = 0; p < n - 1; p++)
            for (q = p + 1; q < n; q++) {
                mvg_real x = S[(size_t)p * lds + q];
                if (x == 0) continue;
                if (negligible(x, S[(size_t)p * lds + p], S[(size_t)q * lds + q])) {
                    S[(size_t)p * lds + q] = S[(size_t)q * lds + p] = 0;
                    continue;
                }
                if (MVG_M(fabs)(x) <= thresh) continue;
                rotate(n, S, lds, Vt, p, q);
            }
    }
    return -1;
}

mvg_status mvg_eig_jacobi(int n, const mvg_real *A, int lda, mvg_real *w,
                          mvg_real *V, int ldv, int *sweeps, mvg_arena *ws)
{
    size_t mark, nn, ldn = (size_t)n;
    mvg_real *S, *Vt, amax = 0, scale;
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
    nn = ldn * ldn;
    mark = mvg_arena_mark(ws);
    S = mvg_arena_reals(ws, nn);
    Vt = V ? mvg_arena_reals(ws, nn) : NULL;
    perm = mvg_arena_ints(ws, ldn);
    if (!S || (V && !Vt) || !perm) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    /* exact power-of-two scaling keeps every intermediate in range */
    if (amax > 0) (void)MVG_M(frexp)(amax, &expo);
    scale = MVG_M(ldexp)(MVG_R(1.0), -expo);
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++)
            S[(size_t)i * ldn + j] = S[(size_t)j * ldn + i] =
                scale * A[(size_t)i * (size_t)lda + j];
    if (Vt)
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) Vt[(size_t)i * ldn + j] = i == j ? 1 : 0;
    nsw = jacobi_sweeps(n, S, Vt);
    if (nsw < 0) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOCONV;
    }
    /* ascending order (insertion sort; stable) */
    for (i = 0; i < n; i++) {
        mvg_real d = S[(size_t)i * ldn + i];
        k = i;
        while (k > 0 && S[(size_t)perm[k - 1] * ldn + perm[k - 1]] > d) {
            perm[k] = perm[k - 1];
            k--;
        }
        perm[k] = i;
    }
    for (k = 0; k < n; k++)
        w[k] = MVG_M(ldexp)(S[(size_t)perm[k] * ldn + perm[k]], expo);
    if (V)
        for (i = 0; i < n; i++)
            for (k = 0; k < n; k++)
                V[(size_t)i * (size_t)ldv + k] = Vt[(size_t)perm[k] * ldn + i];
    if (sweeps) *sweeps = nsw;
    mvg_arena_reset(ws, mark);
    return st;
}

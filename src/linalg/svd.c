/* src/linalg/svd.c - SVD by one-sided (Hestenes) Jacobi with a Householder
 * QR preconditioning step, and unit null vectors.
 *
 * Method.  For m >= n the matrix is first reduced, A = Q R (Householder QR,
 * Golub & Van Loan Alg. 5.2.1), so that the Jacobi sweeps run on the small
 * n x n triangle R and the whole cost is O(m n^2) (Kanatani §4.5 needs
 * 3M x N measurement matrices with M in the thousands).  For m == n the
 * Jacobi sweeps run on A itself.  Hestenes' one-sided Jacobi then
 * orthogonalises the columns of B (= R or A) by plane rotations applied on
 * the right, B J_1 J_2 ... = B V = U_B diag(s); V is the product of the
 * rotations (orthogonal to working precision, so right singular vectors and
 * null vectors are accurate even for tiny singular values), s_k are the
 * column norms and U_B the normalised columns.  Finally U = Q [U_B; 0].
 * Wide matrices (m < n) go through A^T = V S U^T.
 *
 * Storage: the columns of B are kept as the contiguous ROWS of a scratch
 * matrix G (G = B^T), and V likewise as Vt = V^T, so every rotation touches
 * two contiguous rows.  The working copy is scaled by a power of two so its
 * largest entry is in [0.5, 1) (exact; protects the squared norms from
 * overflow) and the singular values are scaled back at the end.
 */
#include "mvg/svd.h"
#include "linalg_priv.h"   /* mvg__qr_house, mvg__qr_form_q, mvg__qr_apply_one (qr.c) */

#define SVD_MAX_SWEEPS 60

/* ----------------------------------------------------------------- Jacobi */

/* x <- c x - s y, y <- s x + c y over two disjoint rows (restrict, and
 * unrolled by two so that -O2's straight-line vectoriser pairs them). */
static void rot_rows(int len, mvg_real *restrict x, mvg_real *restrict y, mvg_real cs,
                     mvg_real sn)
{
    int k = 0;
#ifndef __OPTIMIZE_SIZE__     /* -Os: the plain loop, the same arithmetic */
    for (; k + 1 < len; k += 2) {
        mvg_real a0 = x[k], b0 = y[k], a1 = x[k + 1], b1 = y[k + 1];
        x[k] = cs * a0 - sn * b0;
        x[k + 1] = cs * a1 - sn * b1;
        y[k] = sn * a0 + cs * b0;
        y[k + 1] = sn * a1 + cs * b1;
    }
#endif
    for (; k < len; k++) {
        mvg_real a = x[k], b = y[k];
        x[k] = cs * a - sn * b;
        y[k] = sn * a + cs * b;
    }
}

/* *a = x.x, *b = y.y, *c = x.y in one pass, with two partial sums each
 * (even/odd entries) so the pass vectorises. */
static void dots(int len, const mvg_real *x, const mvg_real *y, mvg_real *a, mvg_real *b,
                 mvg_real *c)
{
    mvg_real a0 = 0, a1 = 0, b0 = 0, b1 = 0, c0 = 0, c1 = 0;
    int k;
    for (k = 0; k + 1 < len; k += 2) {
        mvg_real x0 = x[k], x1 = x[k + 1], y0 = y[k], y1 = y[k + 1];
        a0 += x0 * x0;
        a1 += x1 * x1;
        b0 += y0 * y0;
        b1 += y1 * y1;
        c0 += x0 * y0;
        c1 += x1 * y1;
    }
    if (k < len) {
        a0 += x[k] * x[k];
        b0 += y[k] * y[k];
        c0 += x[k] * y[k];
    }
    *a = a0 + a1;
    *b = b0 + b1;
    *c = c0 + c1;
}

/* One-sided Jacobi on the n rows (length len, stride ldg) of G: rotates
 * pairs of rows until all are mutually orthogonal to tolerance
 * |g_i.g_j| <= tol ||g_i|| ||g_j||.  The same rotations are applied to the
 * rows of Vt (n x n) when Vt != NULL.  Returns the number of sweeps, or -1
 * when the sweep limit is reached. */
static int jacobi_rows(int n, int len, mvg_real *G, size_t ldg, mvg_real *Vt, size_t ldv)
{
    int sweep, i, j;
    mvg_real tol = MVG_EPS * MVG_M(sqrt)((mvg_real)(len > 1 ? len : 1));
    for (sweep = 1; sweep <= SVD_MAX_SWEEPS; sweep++) {
        int rotated = 0;
        /* Rows whose squared norm falls below eps^4 times the largest (a
         * singular value below eps^2 sigma_max: zero to working precision)
         * are left alone.  Without this floor a null direction (e.g. a
         * square matrix with a zero row) never becomes relatively
         * orthogonal: each rotation removes its component along a large row,
         * the rounding of that component leaves a residue of the same
         * relative size, and the row shrinks geometrically to underflow
         * without the test below ever passing.  eps^2 (not eps) keeps the
         * high relative accuracy of graded matrices down to ~1e-30. */
        mvg_real big = 0, floor2;
        for (i = 0; i < n; i++) {
            mvg_real a, b, c;
            dots(len, G + (size_t)i * ldg, G + (size_t)i * ldg, &a, &b, &c);
            if (a > big) big = a;
        }
        floor2 = big * (MVG_EPS * MVG_EPS) * (MVG_EPS * MVG_EPS);
        for (i = 0; i < n - 1; i++) {
            mvg_real *gi = G + (size_t)i * ldg;
            for (j = i + 1; j < n; j++) {
                mvg_real *gj = G + (size_t)j * ldg;
                mvg_real a, b, c, zeta, t, cs, sn;
                dots(len, gi, gj, &a, &b, &c);
                if (!(MVG_M(fabs)(c) > tol * MVG_M(sqrt)(a) * MVG_M(sqrt)(b)))
                    continue;
                if (a <= floor2 || b <= floor2) continue;
                rotated = 1;
                /* Rutishauser's rotation: cot 2theta = (b - a) / (2c),
                 * t = tan theta the smaller root (Golub & Van Loan 8.5.2) */
                zeta = (b - a) / (2 * c);
                if (MVG_M(fabs)(zeta) > 1)
                    t = 1 / (MVG_M(fabs)(zeta) *
                             (1 + MVG_M(sqrt)(1 + 1 / (zeta * zeta))));
                else
                    t = 1 / (MVG_M(fabs)(zeta) + MVG_M(sqrt)(1 + zeta * zeta));
                if (zeta < 0) t = -t;
                cs = 1 / MVG_M(sqrt)(1 + t * t);
                sn = cs * t;
                rot_rows(len, gi, gj, cs, sn);
                if (Vt) rot_rows(n, Vt + (size_t)i * ldv, Vt + (size_t)j * ldv, cs, sn);
            }
        }
        if (!rotated) return sweep;
    }
    return -1;
}

/* Euclidean norm of a row of length len whose entries are at most ~1 in
 * magnitude (the working copy is pre-scaled). */
static mvg_real row_norm(int len, const mvg_real *x)
{
    mvg_real s = 0;
    int k;
    for (k = 0; k < len; k++) s += x[k] * x[k];
    return MVG_M(sqrt)(s);
}

/* Replace the rows perm[0..n-1] of G (length len >= n, unnormalised left
 * vectors scaled by sv) with an orthonormal set, in that order: normalise,
 * re-orthogonalise against the earlier ones (classical Gram-Schmidt, twice:
 * "twice is enough"), and where a row has vanished (zero or negligible
 * singular value) substitute the unit vector e_i that keeps the most norm
 * after projection.  The changes are O(eps s_1 / s_k) in u_k, hence
 * O(eps s_1) in U S V^T. */
static void orthonormalise_rows(int n, int len, mvg_real *G, size_t ldg, const int *perm,
                                const mvg_real *sv)
{
    int a, b, k, pass;
    for (a = 0; a < n; a++) {
        mvg_real *g = G + (size_t)perm[a] * ldg, nrm = 0;
        if (sv[perm[a]] >= MVG_REAL_MIN) {
            mvg_real inv = 1 / sv[perm[a]];
            for (k = 0; k < len; k++) g[k] *= inv;
            for (pass = 0; pass < 2; pass++)
                for (b = 0; b < a; b++) {
                    const mvg_real *h = G + (size_t)perm[b] * ldg;
                    mvg_real d = 0;
                    for (k = 0; k < len; k++) d += h[k] * g[k];
                    for (k = 0; k < len; k++) g[k] -= d * h[k];
                }
            nrm = row_norm(len, g);
        }
        if (!(nrm > MVG_R(0.5))) {
            /* completion: best unit vector, projected off the earlier rows */
            int best = 0;
            mvg_real bestn = -1;
            for (k = 0; k < len; k++) {
                mvg_real r = 1;
                for (b = 0; b < a; b++) {
                    mvg_real h = G[(size_t)perm[b] * ldg + k];
                    r -= h * h;
                }
                if (r > bestn + MVG_EPS) { bestn = r; best = k; }
            }
            for (k = 0; k < len; k++) g[k] = 0;
            g[best] = 1;
            for (pass = 0; pass < 2; pass++)
                for (b = 0; b < a; b++) {
                    const mvg_real *h = G + (size_t)perm[b] * ldg;
                    mvg_real d = h[best];
                    if (pass) {
                        d = 0;
                        for (k = 0; k < len; k++) d += h[k] * g[k];
                    }
                    for (k = 0; k < len; k++) g[k] -= d * h[k];
                }
            nrm = row_norm(len, g);
        }
        {
            mvg_real inv = 1 / nrm;
            for (k = 0; k < len; k++) g[k] *= inv;
        }
    }
}

/* ------------------------------------------------------------- the driver */

/* Scratch of one decomposition of an M x N (M >= N) matrix B0. */
typedef struct svd_work {
    int M, N;
    mvg_real *H;     /* M x N: scaled copy, then Householder QR (if M > N) */
    mvg_real *tau;   /* N */
    mvg_real *G;     /* N x N: rows = columns of B (R or the square B0) */
    mvg_real *Vt;    /* N x N: rotations (rows = right vectors of B), or NULL */
    mvg_real *sv;    /* N: singular values (scaled), unsorted */
    mvg_real *w;     /* max(M, N) scratch */
    int *perm;       /* N: indices by descending sv */
    int expo;        /* B0 = 2^expo * (scaled copy) */
} svd_work;

/* The allocation plan of mvg_svd and mvg_null_vector (and of their size
 * queries): takes all scratch of an M x N (M >= N) decomposition from ws,
 * in the order of the struct; Vt only with want_v. */
static mvg_status svd_plan(svd_work *s, int M, int N, int want_v, mvg_arena *ws)
{
    size_t nn = mvg_size_mul((size_t)N, (size_t)N);
    s->M = M;
    s->N = N;
    s->H = mvg_arena_reals(ws, M > N ? mvg_size_mul((size_t)M, (size_t)N) : 0);
    s->tau = mvg_arena_reals(ws, (size_t)N);
    s->G = mvg_arena_reals(ws, nn);
    s->Vt = want_v ? mvg_arena_reals(ws, nn) : NULL;
    s->sv = mvg_arena_reals(ws, (size_t)N);
    s->w = mvg_arena_reals(ws, (size_t)(M > N ? M : N));
    s->perm = mvg_arena_ints(ws, (size_t)N);
    if (!s->H || !s->tau || !s->G || (want_v && !s->Vt) || !s->sv || !s->w || !s->perm)
        return MVG_ENOMEM;
    return MVG_OK;
}

/* The size query of svd_plan. */
static size_t svd_query(int M, int N, int want_v)
{
    mvg_arena a;
    svd_work w;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, svd_plan(&w, M, N, want_v, &a));
}

/* Scaled copy of B0 = (trans ? A^T : A), an M x N (M >= N >= 1) matrix,
 * reduced to the N x N matrix B (B = R of B0 = Q R when M > N, else B0);
 * G = B^T. */
static void svd_reduce(svd_work *s, const mvg_real *A, size_t lda, int trans, mvg_real amax)
{
    int M = s->M, N = s->N, i, j;
    size_t ldn = (size_t)N;
    mvg_real scale, *dst = M > N ? s->H : s->G;
    /* exact power-of-two scaling of the working copy (2^-expo past
     * MVG_REAL_MAX for a subnormal amax: mvg__scale_pow2) */
    s->expo = 0;
    if (amax > 0) (void)mvg_frexp(amax, &s->expo);
    scale = mvg_ldexp(MVG_R(1.0), -s->expo);
    /* dst = scaled B0 when it is to be QR-factored (M > N), else G = B0^T
     * (rows = columns of B0) */
    if ((M > N) != (trans != 0)) {
        /* dst[i][j] = A[i][j]: B0 = A to be factored, or G = A^T^T = A */
        for (i = 0; i < (M > N ? M : N); i++) {
            const mvg_real *a = A + (size_t)i * lda;
            mvg_real *d = dst + (size_t)i * ldn;
            for (j = 0; j < N; j++) d[j] = mvg__scale_pow2(a[j], scale, s->expo);
        }
    } else {
        /* dst[i][j] = A[j][i] */
        for (j = 0; j < N; j++) {
            const mvg_real *a = A + (size_t)j * lda;
            for (i = 0; i < (M > N ? M : N); i++)
                dst[(size_t)i * ldn + j] = mvg__scale_pow2(a[i], scale, s->expo);
        }
    }
    if (M > N) {
        mvg__qr_house(M, N, s->H, N, s->tau);
        for (j = 0; j < N; j++)         /* G = R^T */
            for (i = 0; i < N; i++)
                s->G[(size_t)j * ldn + i] = i <= j ? s->H[(size_t)i * ldn + j] : 0;
    }
}

/* max |a_ij| of the m x n matrix A, or -1 if an entry is NaN or infinite
 * (the finiteness check and the scaling share one pass). */
static mvg_real max_abs_finite(int m, int n, const mvg_real *A, size_t lda)
{
    mvg_real amax = 0;
    int i, j;
    for (i = 0; i < m; i++) {
        const mvg_real *a = A + (size_t)i * lda;
        for (j = 0; j < n; j++) {
            mvg_real x = MVG_M(fabs)(a[j]);
            if (!(x <= MVG_REAL_MAX)) return -1;
            if (x > amax) amax = x;
        }
    }
    return amax;
}

/* Jacobi on G: sv/perm, Vt (if allocated) and, if want_u, orthonormal left
 * vectors of B in the rows of G (mapped through Q by svd_left).  Returns
 * 0, or -1 if Jacobi did not converge. */
static int svd_jacobi(svd_work *s, int want_u)
{
    int N = s->N, i, j;
    size_t ldn = (size_t)N;
    if (s->Vt)
        for (i = 0; i < N; i++)
            for (j = 0; j < N; j++) s->Vt[(size_t)i * ldn + j] = i == j ? 1 : 0;
    if (jacobi_rows(N, N, s->G, ldn, s->Vt, ldn) < 0) return -1;
    /* singular values and their descending order (insertion sort: stable) */
    for (i = 0; i < N; i++) {
        int k = i;
        s->sv[i] = row_norm(N, s->G + (size_t)i * ldn);
        while (k > 0 && s->sv[s->perm[k - 1]] < s->sv[i]) {
            s->perm[k] = s->perm[k - 1];
            k--;
        }
        s->perm[k] = i;
    }
    if (want_u) orthonormalise_rows(N, N, s->G, ldn, s->perm, s->sv);
    return 0;
}

/* x (n) <- x B for the n x n matrix B (row-major, leading dimension n);
 * t: n scratch. */
static void row_times(int n, mvg_real *restrict x, const mvg_real *restrict B,
                      mvg_real *restrict t)
{
    int j, k;
    for (k = 0; k < n; k++) t[k] = 0;
    for (j = 0; j < n; j++) {
        const mvg_real *b = B + (size_t)j * (size_t)n;
        mvg_real xj = x[j];
        for (k = 0; k + 1 < n; k += 2) {
            t[k] += xj * b[k];
            t[k + 1] += xj * b[k + 1];
        }
        if (k < n) t[k] += xj * b[k];
    }
    for (k = 0; k < n; k++) x[k] = t[k];
}

/* X (M x c, c = N, or M with full) <- left singular vectors of B0 in
 * descending order: X = Q [U_B 0; 0 I].  Q is formed explicitly first and
 * then multiplied by U_B row by row (short dot products of length N), as
 * LAPACK's dgesvd does for tall matrices: more accurate than applying the
 * reflectors to U_B (long sums over M for every column). */
static void svd_left(const svd_work *s, int full, mvg_real *X, size_t ldx)
{
    int M = s->M, N = s->N, i, j, k;
    size_t ldn = (size_t)N;
    if (M > N) {
        if (!full) {
            mvg__qr_form_q(M, N, s->H, N, s->tau, X, (int)ldx);
        } else {
            /* all M columns: H_k leaves the columns j < k (e_j) alone */
            for (i = 0; i < M; i++)
                for (k = 0; k < M; k++) X[(size_t)i * ldx + k] = i == k ? 1 : 0;
            for (k = N - 1; k >= 0; k--)
                mvg__qr_apply_one(M, k, s->H, N, s->tau[k], M - k, X + k, (int)ldx);
        }
        /* the reflectors are spent: H's first N*N entries take U_B in
         * descending order, UB[j][k] = u_k(j), and each row of X becomes
         * x_i U_B */
        for (j = 0; j < N; j++)
            for (k = 0; k < N; k++) s->H[(size_t)j * ldn + k] = s->G[(size_t)s->perm[k] * ldn + j];
        for (i = 0; i < M; i++) row_times(N, X + (size_t)i * ldx, s->H, s->w);
    } else {
        for (i = 0; i < N; i++)
            for (k = 0; k < N; k++) X[(size_t)i * ldx + k] = s->G[(size_t)s->perm[k] * ldn + i];
    }
}

/* Y (N x N) <- right singular vectors of B0 (columns) in descending order. */
static void svd_right(const svd_work *s, mvg_real *Y, size_t ldy)
{
    int N = s->N, i, k;
    for (i = 0; i < N; i++)
        for (k = 0; k < N; k++)
            Y[(size_t)i * ldy + k] = s->Vt[(size_t)s->perm[k] * (size_t)N + i];
}

size_t mvg_svd_workspace(int m, int n, int flags)
{
    if (m < 0 || n < 0 || (flags & ~MVG_SVD_FULL_U) != 0) return MVG_WS_INVALID;
    /* the right vectors of the tall form are always counted (the worst case) */
    return m >= n ? svd_query(m, n, 1) : svd_query(n, m, 1);
}

mvg_status mvg_svd(int m, int n, const mvg_real *A, int lda, mvg_real *s,
                   mvg_real *U, int ldu, mvg_real *V, int ldv, int flags,
                   mvg_arena *ws)
{
    int p = m < n ? m : n, full = (flags & MVG_SVD_FULL_U) != 0, ucols, tall = m >= n;
    int M = tall ? m : n, N = tall ? n : m, i, k;
    size_t mark;
    svd_work w;
    mvg_real amax;

    if ((flags & ~MVG_SVD_FULL_U) != 0 || !ws) return MVG_EINVAL;
    if (mvg_check_mat(m, n, A, lda) != MVG_OK) return MVG_EINVAL;
    amax = max_abs_finite(m, n, A, (size_t)lda);
    if (amax < 0) return MVG_EINVAL;
    ucols = full ? m : p;
    if (p > 0 && !s) return MVG_EINVAL;
    if (U && mvg_check_mat(m, ucols, U, ldu) != MVG_OK) return MVG_EINVAL;
    if (V && mvg_check_mat(n, p, V, ldv) != MVG_OK) return MVG_EINVAL;
    if (p == 0) {
        if (U)
            for (i = 0; i < m; i++)
                for (k = 0; k < ucols; k++) U[(size_t)i * ldu + k] = i == k ? 1 : 0;
        return MVG_OK;
    }

    mark = mvg_arena_mark(ws);
    /* right vectors of B0 are needed for V (tall) or U (wide) */
    if (svd_plan(&w, M, N, tall ? V != NULL : U != NULL, ws) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    svd_reduce(&w, A, (size_t)lda, !tall, amax);
    if (svd_jacobi(&w, tall ? U != NULL : V != NULL) != 0) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOCONV;
    }
    for (k = 0; k < p; k++) s[k] = mvg_ldexp(w.sv[w.perm[k]], w.expo);
    if (tall) {
        if (U) svd_left(&w, full, U, (size_t)ldu);
        if (V) svd_right(&w, V, (size_t)ldv);
    } else {
        if (U) svd_right(&w, U, (size_t)ldu);
        if (V) svd_left(&w, 0, V, (size_t)ldv);
    }
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

/* ----------------------------------------------------------- null vector */

size_t mvg_null_vector_workspace(int m, int n)
{
    if (m < 0 || n < 1) return MVG_WS_INVALID;
    if (m >= n) return svd_query(m, n, 1);
    /* QR of A^T (n x m), then singular values of R (values only) */
    return svd_query(n, m, 0);
}

/* sigma_n / sigma_{n-1} with both raised to the rounding level
 * tau = big * eps * sigma_1, so that exact and rounding-level zeros count
 * alike: 1 when sigma_{n-1} <= tau (ambiguous null direction), else about
 * max(sigma_n, tau) / sigma_{n-1}. */
static mvg_real null_ratio(mvg_real sn, mvg_real sn1, mvg_real s1, int big)
{
    mvg_real tau = (mvg_real)big * MVG_EPS * s1;
    if (sn < tau) sn = tau;
    if (sn1 < tau) sn1 = tau;
    return sn1 > 0 ? sn / sn1 : 1;
}

mvg_status mvg_null_vector(int m, int n, const mvg_real *A, int lda, mvg_real *x,
                           mvg_real *smin, mvg_real *ratio, mvg_arena *ws)
{
    size_t mark;
    svd_work w;
    mvg_real r, big = 0, amax;
    int i, ibig = 0;

    if (n < 1 || !x || !ws || mvg_check_mat(m, n, A, lda) != MVG_OK) return MVG_EINVAL;
    amax = max_abs_finite(m, n, A, (size_t)lda);
    if (amax < 0) return MVG_EINVAL;

    mark = mvg_arena_mark(ws);
    if (m >= n) {
        mvg_real s1, s2;
        if (svd_plan(&w, m, n, 1, ws) != MVG_OK) {
            mvg_arena_reset(ws, mark);
            return MVG_ENOMEM;
        }
        svd_reduce(&w, A, (size_t)lda, 0, amax);
        if (svd_jacobi(&w, 0) != 0) {
            mvg_arena_reset(ws, mark);
            return MVG_ENOCONV;
        }
        s1 = w.sv[w.perm[n - 1]];
        s2 = n > 1 ? w.sv[w.perm[n - 2]] : 0;
        for (i = 0; i < n; i++) x[i] = w.Vt[(size_t)w.perm[n - 1] * (size_t)n + i];
        if (smin) *smin = mvg_ldexp(s1, w.expo);
        r = n == 1 ? 0 : null_ratio(s1, s2, w.sv[w.perm[0]], m);
    } else {
        /* m < n: the last column of the full Q of A^T = Q R is orthogonal to
         * every row of A, whatever the rank of A. */
        if (svd_plan(&w, n, m, 0, ws) != MVG_OK) {
            mvg_arena_reset(ws, mark);
            return MVG_ENOMEM;
        }
        r = 1;               /* n - m >= 2: at least two zero singular values */
        if (m > 0) {
            svd_reduce(&w, A, (size_t)lda, 1, amax);
            if (n - m == 1) {
                /* the second smallest singular value is s_m(A) */
                if (svd_jacobi(&w, 0) != 0) {
                    mvg_arena_reset(ws, mark);
                    return MVG_ENOCONV;
                }
                r = null_ratio(0, w.sv[w.perm[m - 1]], w.sv[w.perm[0]], n);
            }
        }
        for (i = 0; i < n; i++) x[i] = i == n - 1 ? 1 : 0;
        for (i = m - 1; i >= 0; i--) mvg__qr_apply_one(n, i, w.H, m, w.tau[i], 1, x, 1);
        if (smin) *smin = 0;
    }
    /* sign convention: the entry of largest magnitude is positive */
    for (i = 0; i < n; i++)
        if (MVG_M(fabs)(x[i]) > big) { big = MVG_M(fabs)(x[i]); ibig = i; }
    if (x[ibig] < 0)
        for (i = 0; i < n; i++) x[i] = -x[i];
    if (ratio) *ratio = r;
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

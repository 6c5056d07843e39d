/* src/linalg/qr.c - Householder QR, least squares, RQ (Golub & Van Loan
 * §5.1-5.2; RQ by QR of the row-reversed transpose). */
#include "mvg/qr.h"
#include "linalg_priv.h"

/* Householder vector for x = A[k:m, k] (LAPACK dlarfg): returns tau, puts
 * beta in A[k][k] and v(1:) below it. */
static mvg_real house_gen(int m, int k, mvg_real *A, int lda)
{
    mvg_real alpha = MVG__AT(A, lda, k, k), xn, beta, scal;
    int i;
    if (k + 1 >= m) return MVG_R(0.0);
    xn = mvg__norm2_block(m - k - 1, 1, &MVG__AT(A, lda, k + 1, k), lda);
    if (xn == MVG_R(0.0)) return MVG_R(0.0);     /* H = I */
    beta = mvg_hypot(alpha, xn);
    if (alpha > MVG_R(0.0)) beta = -beta;         /* no cancellation in alpha - beta */
    scal = MVG_R(1.0) / (alpha - beta);
    for (i = k + 1; i < m; i++) MVG__AT(A, lda, i, k) *= scal;
    MVG__AT(A, lda, k, k) = beta;
    return (beta - alpha) / beta;
}

void mvg__qr_apply_one(int m, int k, const mvg_real *QR, int ldqr, mvg_real tauk,
                       int nb, mvg_real *B, int ldb)
{
    int i, j;
    if (tauk == MVG_R(0.0)) return;
    for (j = 0; j < nb; j++) {                    /* b <- b - tau v (v^T b) */
        mvg_real s = MVG__AT(B, ldb, k, j);
        for (i = k + 1; i < m; i++) s += MVG__AT(QR, ldqr, i, k) * MVG__AT(B, ldb, i, j);
        s *= tauk;
        MVG__AT(B, ldb, k, j) -= s;
        for (i = k + 1; i < m; i++) MVG__AT(B, ldb, i, j) -= s * MVG__AT(QR, ldqr, i, k);
    }
}

/* As mvg__qr_apply_one, row by row (B and v are read along rows, which is
 * what row-major storage wants), with w[nb] as scratch for w = tau B^T v;
 * w must not overlap rows k..m-1 of B. */
static void apply_rows(int m, int k, const mvg_real *QR, int ldqr, mvg_real tauk,
                       int nb, mvg_real *B, int ldb, mvg_real *w)
{
    mvg_real *bk = B + (size_t)k * (size_t)ldb;
    int i, j;
    if (tauk == MVG_R(0.0)) return;
    for (j = 0; j < nb; j++) w[j] = bk[j];
    for (i = k + 1; i < m; i++) {
        const mvg_real vi = MVG__AT(QR, ldqr, i, k), *bi = B + (size_t)i * (size_t)ldb;
        for (j = 0; j < nb; j++) w[j] += vi * bi[j];
    }
    for (j = 0; j < nb; j++) {
        w[j] *= tauk;
        bk[j] -= w[j];
    }
    for (i = k + 1; i < m; i++) {
        const mvg_real vi = MVG__AT(QR, ldqr, i, k);
        mvg_real *bi = B + (size_t)i * (size_t)ldb;
        for (j = 0; j < nb; j++) bi[j] -= vi * w[j];
    }
}

void mvg__qr_house(int m, int n, mvg_real *A, int lda, mvg_real *tau)
{
    int k;
    for (k = 0; k < n; k++) {
        tau[k] = house_gen(m, k, A, lda);
        /* H_k to the trailing columns; tau[k+1..n-1] is not computed yet
         * and serves as the scratch row */
        if (k + 1 < n) apply_rows(m, k, A, lda, tau[k], n - k - 1, A + k + 1, lda, tau + k + 1);
    }
}

void mvg__qr_form_q(int m, int n, const mvg_real *QR, int ldqr, const mvg_real *tau,
                    mvg_real *Q, int ldq)
{
    int i, j, k;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) MVG__AT(Q, ldq, i, j) = (i == j) ? MVG_R(1.0) : MVG_R(0.0);
    /* Q = H_0 (H_1 (... H_{n-1} [I; 0])); H_k leaves columns < k alone.
     * Before and after step k >= 1, row 0 of columns k..n-1 is zero (those
     * columns started as e_j, j >= k, and H_j only touches rows >= j), so
     * it is the scratch row; step 0 goes column by column. */
    for (k = n - 1; k >= 1; k--) {
        apply_rows(m, k, QR, ldqr, tau[k], n - k, Q + k, ldq, Q + k);
        for (j = k; j < n; j++) Q[j] = MVG_R(0.0);
    }
    if (n > 0) mvg__qr_apply_one(m, 0, QR, ldqr, tau[0], n, Q, ldq);
}

mvg_status mvg_qr_factor(int m, int n, mvg_real *A, int lda, mvg_real *tau)
{
    if (m < n || mvg_check_mat_finite(m, n, A, lda) != MVG_OK || (n > 0 && !tau))
        return MVG_EINVAL;
    mvg__qr_house(m, n, A, lda, tau);
    return MVG_OK;
}

/* The allocation plan of the QR routines (and of their size queries): the
 * m x n factored copy W and the n reflector scalars tau; with nrhs >= 0
 * (mvg_qr_lstsq) also the m x nrhs right-hand sides C and the nrhs row w;
 * with m == n and rq (mvg_rq) the n x n orthogonal factor Q0. */
static mvg_status qr_plan(int m, int n, int nrhs, int rq, mvg_arena *ws, mvg_real **W,
                          mvg_real **tau, mvg_real **C, mvg_real **w, mvg_real **Q0)
{
    int ok;
    *W = mvg_arena_reals(ws, mvg_size_mul((size_t)m, (size_t)n));
    *tau = mvg_arena_reals(ws, (size_t)n);
    ok = *W && *tau;
    *C = *w = *Q0 = NULL;
    if (nrhs >= 0) {
        *C = mvg_arena_reals(ws, mvg_size_mul((size_t)m, (size_t)nrhs));
        *w = mvg_arena_reals(ws, (size_t)nrhs);
        ok = ok && *C && *w;
    }
    if (rq) {
        *Q0 = mvg_arena_reals(ws, mvg_size_mul((size_t)n, (size_t)n));
        ok = ok && *Q0;
    }
    return ok ? MVG_OK : MVG_ENOMEM;
}

/* The size query of qr_plan. */
static size_t qr_query(int m, int n, int nrhs, int rq)
{
    mvg_arena a;
    mvg_real *W, *tau, *C, *w, *Q0;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, qr_plan(m, n, nrhs, rq, &a, &W, &tau, &C, &w, &Q0));
}

size_t mvg_qr_workspace(int m, int n)
{
    if (m < 0 || n < 0) return MVG_WS_INVALID;
    return qr_query(m, n, -1, 0);
}

/* Copies A (m x n) to the plan's W (leading dimension max(n,1)) and
 * factors it. */
static void qr_scratch(int m, int n, const mvg_real *A, int lda, mvg_real *W,
                       mvg_real *tau)
{
    int i, j, ldw = n > 0 ? n : 1;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) MVG__AT(W, ldw, i, j) = MVG__AT(A, lda, i, j);
    mvg__qr_house(m, n, W, ldw, tau);
}

mvg_status mvg_qr(int m, int n, const mvg_real *A, int lda, mvg_real *Q, int ldq,
                  mvg_real *R, int ldr, mvg_arena *ws)
{
    mvg_real *W, *tau, *C, *w, *Q0;
    int i, j, ldw = n > 0 ? n : 1;
    size_t mark;
    if (!ws || m < n || mvg_check_mat_finite(m, n, A, lda) != MVG_OK ||
        (Q && mvg_check_mat(m, n, Q, ldq) != MVG_OK) ||
        (R && mvg_check_mat(n, n, R, ldr) != MVG_OK))
        return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (qr_plan(m, n, -1, 0, ws, &W, &tau, &C, &w, &Q0) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    qr_scratch(m, n, A, lda, W, tau);
    if (Q) {
        mvg__qr_form_q(m, n, W, ldw, tau, Q, ldq);
        for (j = 0; j < n; j++)                   /* sign so that r_jj >= 0 */
            if (MVG__AT(W, ldw, j, j) < MVG_R(0.0))
                for (i = 0; i < m; i++) MVG__AT(Q, ldq, i, j) = -MVG__AT(Q, ldq, i, j);
    }
    if (R)
        for (i = 0; i < n; i++) {
            mvg_real s = MVG__AT(W, ldw, i, i) < MVG_R(0.0) ? MVG_R(-1.0) : MVG_R(1.0);
            for (j = 0; j < n; j++)
                MVG__AT(R, ldr, i, j) = j < i ? MVG_R(0.0) : s * MVG__AT(W, ldw, i, j);
        }
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

size_t mvg_qr_lstsq_workspace(int m, int n, int nrhs)
{
    if (m < 0 || n < 0 || nrhs < 0) return MVG_WS_INVALID;
    return qr_query(m, n, nrhs, 0);
}

/* min |r_kk| and max |r_kk| of a factored QR. */
static void diag_range(int n, const mvg_real *W, int ldw, mvg_real *mn, mvg_real *mx)
{
    int k;
    *mn = MVG_REAL_MAX;
    *mx = MVG_R(0.0);
    for (k = 0; k < n; k++) {
        mvg_real d = MVG_M(fabs)(MVG__AT(W, ldw, k, k));
        if (d < *mn) *mn = d;
        if (d > *mx) *mx = d;
    }
}

mvg_status mvg_qr_lstsq(int m, int n, int nrhs, const mvg_real *A, int lda,
                        const mvg_real *B, int ldb, mvg_real *X, int ldx,
                        mvg_real *rcond, mvg_arena *ws)
{
    mvg_real *W, *tau, *C, *w, *Q0, mn, mx;
    int i, j, k, ldw = n > 0 ? n : 1, ldc = nrhs > 0 ? nrhs : 1;
    size_t mark;
    mvg_status st = MVG_OK;
    if (!ws || nrhs < 0 || m < n || mvg_check_mat_finite(m, n, A, lda) != MVG_OK ||
        mvg_check_mat_finite(m, nrhs, B, ldb) != MVG_OK ||
        mvg_check_mat(n, nrhs, X, ldx) != MVG_OK)
        return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (qr_plan(m, n, nrhs, 0, ws, &W, &tau, &C, &w, &Q0) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    qr_scratch(m, n, A, lda, W, tau);
    diag_range(n, W, ldw, &mn, &mx);
    if (n == 0) mn = mx = MVG_R(1.0);
    if (mn <= (mvg_real)m * MVG_EPS * mx) st = MVG_ESINGULAR;  /* also mx == 0 */
    else {
        for (i = 0; i < m; i++)
            for (j = 0; j < nrhs; j++) MVG__AT(C, ldc, i, j) = MVG__AT(B, ldb, i, j);
        for (k = 0; k < n; k++)                   /* C <- Q^T B */
            apply_rows(m, k, W, ldw, tau[k], nrhs, C, ldc, w);
        mvg__tri_solve(n, nrhs, W, ldw, 0, 0, 0, C, ldc);   /* R X = C(0:n) */
        for (i = 0; i < n; i++)
            for (j = 0; j < nrhs; j++) MVG__AT(X, ldx, i, j) = MVG__AT(C, ldc, i, j);
    }
    if (rcond) *rcond = mx > MVG_R(0.0) ? mn / mx : MVG_R(0.0);
    mvg_arena_reset(ws, mark);
    return st;
}

/* The 2-norm of the (at most 2-) vector x[0..c) as mvg__norm2_block(c, 1, x,
 * 1) computes it (its fast path inline, the same operations in the same
 * order; the slow, scaled path by the call itself). */
static mvg_real norm2_short(int c, const mvg_real *x)
{
    mvg_real s = x[0] * x[0];
    if (c == 2) s += x[1] * x[1];
    if (s != s) return s;
    if (s <= MVG_REAL_MAX && s >= MVG_REAL_MIN / MVG_EPS) return MVG_M(sqrt)(s);
    return mvg__norm2_block(c, 1, x, 1);
}

/* house_gen for the 3 x 3 W (row-major, k = 0 or 1) with the vector part
 * x = W[k+1..2][k] gathered in xv (same arithmetic, same order). */
static mvg_real house3(mvg_real W[9], int k)
{
    mvg_real xv[2], alpha = W[4 * k], xn, beta, scal;
    int c = 2 - k, i;
    for (i = 0; i < c; i++) xv[i] = W[3 * (k + 1 + i) + k];
    xn = norm2_short(c, xv);
    if (xn == MVG_R(0.0)) return MVG_R(0.0);
    beta = mvg_hypot(alpha, xn);
    if (alpha > MVG_R(0.0)) beta = -beta;
    scal = MVG_R(1.0) / (alpha - beta);
    for (i = 0; i < c; i++) W[3 * (k + 1 + i) + k] *= scal;
    W[4 * k] = beta;
    return (beta - alpha) / beta;
}

/* mvg__qr_house(3, 3, W, 3, tau) unrolled: the same floating-point
 * operations in the same order (so the same bits), without the general
 * loops; tau[2] = 0 (the last reflector of a square QR is I). */
static void qr_house3(mvg_real W[9], mvg_real tau[3])
{
    mvg_real t, w1, w2, v1, v2;
    t = tau[0] = house3(W, 0);
    if (t != MVG_R(0.0)) {                   /* apply_rows(3, 0, ..., 2, W + 1) */
        v1 = W[3];
        v2 = W[6];
        w1 = W[1];
        w2 = W[2];
        w1 += v1 * W[4];
        w2 += v1 * W[5];
        w1 += v2 * W[7];
        w2 += v2 * W[8];
        w1 *= t;
        w2 *= t;
        W[1] -= w1;
        W[2] -= w2;
        W[4] -= v1 * w1;
        W[5] -= v1 * w2;
        W[7] -= v2 * w1;
        W[8] -= v2 * w2;
    }
    t = tau[1] = house3(W, 1);
    if (t != MVG_R(0.0)) {                   /* apply_rows(3, 1, ..., 1, W + 2) */
        v2 = W[7];
        w2 = W[5];
        w2 += v2 * W[8];
        w2 *= t;
        W[5] -= w2;
        W[8] -= v2 * w2;
    }
    tau[2] = MVG_R(0.0);
}

/* Bytes of a block of the arena rounded as the arena rounds it (MVG_ALIGN
 * is a power of two): blocks stay aligned, so one block of the rounded sum
 * takes exactly what qr_plan's three blocks take. */
#define RQ3_BLOCK(b) (((b) + (size_t)MVG_ALIGN - 1) & ~((size_t)MVG_ALIGN - 1))
#define RQ3_BYTES                                                              \
    (2 * RQ3_BLOCK(9 * sizeof(mvg_real)) + RQ3_BLOCK(3 * sizeof(mvg_real)))

/* The allocation plan of mvg_rq3 (and of its size query): qr_plan's W,
 * tau and Q0 of n = 3, taken as one block of the same size (the arena is
 * only checked: the arithmetic runs on local storage). */
static mvg_status rq3_plan(mvg_arena *ws)
{
    return mvg_arena_alloc(ws, RQ3_BYTES) ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_rq3_workspace(void)
{
    mvg_arena a;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, rq3_plan(&a));
}

/* mvg_rq for n == 3 (mvg_rq calls it; a caller with 3 x 3 matrices only
 * links it alone): the same checks in the same order (EINVAL, then ENOMEM
 * by the workspace rule, rq3_plan, given back at once), then the general
 * path's arithmetic (identical bits) on local storage, and Q0 only when Q
 * is wanted.  Outputs untouched unless MVG_OK. */
mvg_status mvg_rq3(const mvg_real *A, int lda, mvg_real *R, int ldr, mvg_real *Q, int ldq,
                   mvg_arena *ws)
{
    mvg_real W[9], tau[3], Q0[9], amax = MVG_R(0.0), z = MVG_R(0.0), mn, mx, sg[3];
    int i, j;
    size_t mark;
    mvg_status st;
    if (!ws || !A || lda < 3 || (R && ldr < 3) || (Q && ldq < 3)) return MVG_EINVAL;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real a = MVG__AT(A, lda, 2 - j, i);
            mvg_real v = MVG_M(fabs)(a);
            W[3 * i + j] = a;
            z += a - a;                      /* NaN unless a is finite */
            if (v > amax) amax = v;          /* mvg__max_abs of a finite A */
        }
    if (z != MVG_R(0.0)) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    st = rq3_plan(ws);
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK) return st;
    qr_house3(W, tau);
    diag_range(3, W, 3, &mn, &mx);
    if (mn <= (mvg_real)3 * MVG_EPS * amax) return MVG_ESINGULAR;
    for (i = 0; i < 3; i++) sg[i] = W[4 * (2 - i)] < MVG_R(0.0) ? MVG_R(-1.0) : MVG_R(1.0);
    if (Q) {
        mvg__qr_form_q(3, 3, W, 3, tau, Q0, 3);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) MVG__AT(Q, ldq, i, j) = sg[i] * Q0[3 * j + 2 - i];
    }
    if (R)
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                MVG__AT(R, ldr, i, j) =
                    j < i ? MVG_R(0.0) : sg[j] * W[3 * (2 - j) + 2 - i];
    return MVG_OK;
}

size_t mvg_rq_workspace(int n)
{
    if (n < 0) return MVG_WS_INVALID;
    return qr_query(n, n, -1, 1);
}

mvg_status mvg_rq(int n, const mvg_real *A, int lda, mvg_real *R, int ldr,
                  mvg_real *Q, int ldq, mvg_arena *ws)
{
    mvg_real *W, *tau, *C, *w, *Q0, amax, mn, mx;
    int i, j, ldw = n > 0 ? n : 1;
    size_t mark;
    if (n == 3) return mvg_rq3(A, lda, R, ldr, Q, ldq, ws);
    if (!ws || mvg_check_mat_finite(n, n, A, lda) != MVG_OK ||
        (R && mvg_check_mat(n, n, R, ldr) != MVG_OK) ||
        (Q && mvg_check_mat(n, n, Q, ldq) != MVG_OK))
        return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (qr_plan(n, n, -1, 1, ws, &W, &tau, &C, &w, &Q0) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    /* With the exchange matrix E: A^T E = Q0 R0 gives
     * A = (E R0^T E)(E Q0^T), and E R0^T E is upper triangular. */
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) MVG__AT(W, ldw, i, j) = MVG__AT(A, lda, n - 1 - j, i);
    mvg__qr_house(n, n, W, ldw, tau);
    amax = mvg__max_abs(n, n, A, lda);
    diag_range(n, W, ldw, &mn, &mx);
    if (n > 0 && mn <= (mvg_real)n * MVG_EPS * amax) {
        mvg_arena_reset(ws, mark);
        return MVG_ESINGULAR;
    }
    mvg__qr_form_q(n, n, W, ldw, tau, Q0, ldw);
    /* r_ij = r0[n-1-j][n-1-i], q_ij = q0[j][n-1-i]; then D = sign(diag R):
     * R <- R D, Q <- D Q so that diag R > 0. */
    for (i = 0; i < n; i++) {
        mvg_real si = MVG__AT(W, ldw, n - 1 - i, n - 1 - i) < MVG_R(0.0) ? MVG_R(-1.0)
                                                                      : MVG_R(1.0);
        if (Q)
            for (j = 0; j < n; j++) MVG__AT(Q, ldq, i, j) = si * MVG__AT(Q0, ldw, j, n - 1 - i);
        if (R)
            for (j = 0; j < n; j++) {
                mvg_real sj = MVG__AT(W, ldw, n - 1 - j, n - 1 - j) < MVG_R(0.0)
                                  ? MVG_R(-1.0) : MVG_R(1.0);
                MVG__AT(R, ldr, i, j) =
                    j < i ? MVG_R(0.0) : sj * MVG__AT(W, ldw, n - 1 - j, n - 1 - i);
            }
    }
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

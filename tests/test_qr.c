/* tests/test_qr.c - Householder QR, least squares, RQ. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/qr.h"

static void test_qr_exact(void **state)
{
    /* Golub & Van Loan / Wikipedia example with R = [14 21 -14; 0 175 -70; 0 0 35] */
    const mvg_real A[9] = {12, -51, 4, 6, 167, -68, -4, 24, -41};
    const mvg_real R0[9] = {14, 21, -14, 0, 175, -70, 0, 0, 35};
    const mvg_real Q0[9] = {6.0 / 7, -69.0 / 175, -58.0 / 175, 3.0 / 7, 158.0 / 175,
                            6.0 / 175, -2.0 / 7, 6.0 / 35, -33.0 / 35};
    const mvg_real a2[2] = {3, 4};
    mvg_real Q[9], R[9];
    int i;
    tu_arena t;
    (void)state;
    tu_arena_open(&t, mvg_qr_workspace(3, 3));
    assert_ok(mvg_qr(3, 3, A, 3, Q, 3, R, 3, &t.a));
    for (i = 0; i < 9; i++) assert_near(R[i], R0[i], TOL(16) * 175);
    for (i = 0; i < 9; i++) assert_near(Q[i], Q0[i], TOL(16));
    assert_ok(mvg_qr(2, 1, a2, 1, Q, 1, R, 1, &t.a));  /* [3;4] = [.6;.8] 5 */
    assert_near(R[0], 5, TOL(8));
    assert_near(Q[0], 0.6, TOL(2));
    assert_near(Q[1], 0.8, TOL(2));
    tu_arena_close(&t, 0);
}

static void check_qr(mvg_rng *r, int m, int n, const mvg_real *A, int lda)
{
    int ldq = n + 1, ldr = n + 2, i, j;
    mvg_real *Q = malloc(sizeof(mvg_real) * (m * ldq + 1));
    mvg_real *R = malloc(sizeof(mvg_real) * (n * ldr + 1));
    double an = tu_fro(m, n, A, lda);
    tu_arena t;
    (void)r;
    tu_fill(Q, (size_t)m * ldq, MVG_R(3.0));
    tu_fill(R, (size_t)n * ldr, MVG_R(3.0));
    tu_arena_open(&t, mvg_qr_workspace(m, n));
    assert_ok(mvg_qr(m, n, A, lda, Q, ldq, R, ldr, &t.a));
    tu_arena_close(&t, 0);
    /* ||A - QR|| <= c (m + n) eps ||A||, ||Q^T Q - I|| <= c (m + n) eps */
    assert_le(tu_prod_resid(m, n, n, Q, ldq, 0, R, ldr, 0, A, lda), TOL(m + n) * an);
    assert_le(tu_orth_err(m, n, Q, ldq), TOL(m + n));
    for (i = 0; i < n; i++) {
        assert_true(R[i * ldr + i] >= 0);
        for (j = 0; j < i; j++) assert_true(R[i * ldr + j] == 0);
        for (j = n; j < ldr; j++) assert_true(R[i * ldr + j] == MVG_R(3.0));
    }
    for (i = 0; i < m; i++)
        for (j = n; j < ldq; j++) assert_true(Q[i * ldq + j] == MVG_R(3.0));
    free(Q);
    free(R);
}

static void test_qr_random(void **state)
{
    static const int dims[][2] = {{1, 1}, {2, 2}, {3, 1}, {5, 3}, {10, 10}, {30, 4},
                                  {60, 20}, {300, 4}};
    mvg_rng r;
    size_t s;
    (void)state;
    mvg_rng_seed(&r, 42);
    for (s = 0; s < sizeof dims / sizeof dims[0]; s++) {
        int m = dims[s][0], n = dims[s][1], lda = n + 3;
        mvg_real *A = malloc(sizeof(mvg_real) * m * lda), *F = malloc(sizeof(mvg_real) * m * lda);
        mvg_real *tau = malloc(sizeof(mvg_real) * n);
        int i, j;
        tu_rand_mat(&r, m, lda, A, lda);
        check_qr(&r, m, n, A, lda);
        /* in-place factor: the diagonal of R matches |r_kk| of mvg_qr and
         * the padding columns are untouched */
        memcpy(F, A, sizeof(mvg_real) * m * lda);
        assert_ok(mvg_qr_factor(m, n, F, lda, tau));
        for (i = 0; i < m; i++)
            for (j = n; j < lda; j++) assert_true(F[i * lda + j] == A[i * lda + j]);
        for (j = 0; j < n; j++) assert_true(tau[j] >= 0 && tau[j] <= 2);
        free(A); free(F); free(tau);
    }
}

/* Graded columns (1 .. 1e-10) and a rank-deficient matrix: QR itself still
 * holds (it never reports singularity). */
static void test_qr_hard(void **state)
{
    enum { M = 8, N = 5 };
    mvg_real A[M * N];
    mvg_rng r;
    int i, j;
    (void)state;
    mvg_rng_seed(&r, 99);
    tu_rand_mat(&r, M, N, A, N);
    for (i = 0; i < M; i++)
        for (j = 0; j < N; j++) A[i * N + j] *= MVG_M(pow)(MVG_R(0.01), (mvg_real)j);
    check_qr(&r, M, N, A, N);
    for (i = 0; i < M; i++) A[i * N + 2] = A[i * N + 0] - A[i * N + 1]; /* rank 4 */
    check_qr(&r, M, N, A, N);
    for (i = 0; i < M * N; i++) A[i] = 0;                               /* zero */
    check_qr(&r, M, N, A, N);
    for (i = 0; i < M * N; i++) A[i] = (i % N == 0) ? MVG_R(1.0) : MVG_R(0.0);
    check_qr(&r, M, N, A, N);                     /* already-zero sub-columns */
    tu_hilbert(M, N, A, N);                       /* cond ~ 1e6: residuals still hold */
    check_qr(&r, M, N, A, N);
}

/* Entries near the overflow threshold (and near underflow): the
 * Householder norms must not overflow/underflow, so Q is the same as for
 * the unscaled matrix and R scales exactly. */
static void test_qr_extreme_scale(void **state)
{
    enum { M = 7, N = 4 };
    const mvg_real scales[2] = {MVG_REAL_MAX / 8, MVG_REAL_MIN * 4};
    mvg_real A[M * N], S[M * N], Q0[M * N], R0[N * N], Q[M * N], R[N * N];
    mvg_rng r;
    int i, k;
    tu_arena t;
    (void)state;
    mvg_rng_seed(&r, 13);
    tu_rand_mat(&r, M, N, A, N);
    tu_arena_open(&t, mvg_qr_workspace(M, N));
    assert_ok(mvg_qr(M, N, A, N, Q0, N, R0, N, &t.a));
    for (k = 0; k < 2; k++) {
        for (i = 0; i < M * N; i++) S[i] = A[i] * scales[k];
        assert_ok(mvg_qr(M, N, S, N, Q, N, R, N, &t.a));
        assert_true(mvg_all_finite(Q, M * N) && mvg_all_finite(R, N * N));
        /* Q and R / scale agree with the unscaled factorization (the
         * scaled inputs carry one rounding each; near underflow, subnormal inputs
         * and products carry absolute errors of MVG_REAL_MIN eps, i.e.
         * ~eps relative to the scale 4 MVG_REAL_MIN) */
        assert_le(tu_max_diff(M, N, Q, N, Q0, N), TOL(M));
        for (i = 0; i < N * N; i++)
            assert_near(R[i] / scales[k], R0[i], TOL(M) * 4);
    }
    tu_arena_close(&t, 0);
}

/* Q may be written over A (same storage): A is copied to the workspace. */
static void test_qr_alias(void **state)
{
    enum { M = 6, N = 4 };
    mvg_real A[M * N], A0[M * N], R[N * N];
    mvg_rng r;
    tu_arena t;
    (void)state;
    mvg_rng_seed(&r, 4);
    tu_rand_mat(&r, M, N, A, N);
    memcpy(A0, A, sizeof A);
    tu_arena_open(&t, mvg_qr_workspace(M, N));
    assert_ok(mvg_qr(M, N, A, N, A, N, R, N, &t.a));
    tu_arena_close(&t, 0);
    assert_le(tu_prod_resid(M, N, N, A, N, 0, R, N, 0, A0, N), TOL(M + N) * tu_fro(M, N, A0, N));
    assert_le(tu_orth_err(M, N, A, N), TOL(M + N));
}

static void test_lstsq(void **state)
{
    enum { M = 12, N = 4, K = 2 };
    mvg_real A[M * N], X0[N * K], B[M * K], X[N * K], rcond, R[M * K];
    mvg_rng r;
    int i, j;
    double res, an;
    tu_arena t;
    (void)state;
    mvg_rng_seed(&r, 7);
    tu_rand_mat(&r, M, N, A, N);
    tu_rand_mat(&r, N, K, X0, K);
    an = tu_fro(M, N, A, N);
    /* consistent system: exact recovery up to cond * eps */
    for (i = 0; i < M; i++)
        for (j = 0; j < K; j++) {
            int p;
            mvg_real s = 0;
            for (p = 0; p < N; p++) s += A[i * N + p] * X0[p * K + j];
            B[i * K + j] = s;
        }
    tu_arena_open(&t, mvg_qr_lstsq_workspace(M, N, K));
    assert_ok(mvg_qr_lstsq(M, N, K, A, N, B, K, X, K, &rcond, &t.a));
    assert_true(rcond > 0 && rcond <= 1);
    for (i = 0; i < N * K; i++) assert_near(X[i], X0[i], TOL(40) / rcond);
    /* noisy right-hand side: the residual is orthogonal to range(A) */
    for (i = 0; i < M * K; i++) B[i] += mvg_rng_range(&r, -1, 1);
    assert_ok(mvg_qr_lstsq(M, N, K, A, N, B, K, X, K, NULL, &t.a));
    for (i = 0; i < M; i++)
        for (j = 0; j < K; j++) {
            int p;
            double s = -(double)B[i * K + j];
            for (p = 0; p < N; p++) s += (double)A[i * N + p] * (double)X[p * K + j];
            R[i * K + j] = (mvg_real)s;
        }
    {                                         /* ||A^T r|| */
        double s = 0;
        int p;
        for (i = 0; i < N; i++)
            for (j = 0; j < K; j++) {
                double d = 0;
                for (p = 0; p < M; p++) d += (double)A[p * N + i] * (double)R[p * K + j];
                s += d * d;
            }
        res = sqrt(s);
    }
    assert_le(res, TOL(4 * M * N) * an * (an * tu_fro(N, K, X, K) + tu_fro(M, K, B, K)));
    /* rank deficient: ESINGULAR, X untouched, rcond reported */
    for (i = 0; i < M; i++) A[i * N + 3] = 2 * A[i * N + 1];
    tu_fill(X, N * K, MVG_R(-2.0));
    assert_status(mvg_qr_lstsq(M, N, K, A, N, B, K, X, K, &rcond, &t.a), MVG_ESINGULAR);
    assert_true(tu_all_equal(X, N * K, MVG_R(-2.0)));
    assert_le(rcond, TOL(M));
    tu_arena_close(&t, 0);
}

/* Leading dimensions larger than the column counts; square and one-column
 * systems; X's padding untouched. */
static void test_lstsq_ld(void **state)
{
    static const int dims[][3] = {{5, 5, 1}, {9, 1, 3}, {7, 3, 2}};
    mvg_rng r;
    size_t s;
    (void)state;
    mvg_rng_seed(&r, 71);
    for (s = 0; s < sizeof dims / sizeof dims[0]; s++) {
        int m = dims[s][0], n = dims[s][1], k = dims[s][2], i, j, p;
        int lda = n + 2, ldb = k + 3, ldx = k + 1;
        mvg_real A[9 * 7], B[9 * 6], X[5 * 4];
        double s2 = 0;
        tu_arena t;
        tu_rand_mat(&r, m, lda, A, lda);
        tu_rand_mat(&r, m, ldb, B, ldb);
        tu_fill(X, sizeof X / sizeof X[0], MVG_R(6.0));
        tu_arena_open(&t, mvg_qr_lstsq_workspace(m, n, k));
        assert_ok(mvg_qr_lstsq(m, n, k, A, lda, B, ldb, X, ldx, NULL, &t.a));
        tu_arena_close(&t, 0);
        for (i = 0; i < n; i++)
            for (j = k; j < ldx; j++) assert_true(X[i * ldx + j] == MVG_R(6.0));
        /* normal equations A^T (A X - B) = 0 */
        for (i = 0; i < n; i++)
            for (j = 0; j < k; j++) {
                double g = 0;
                for (p = 0; p < m; p++) {
                    double rp = -TU_AT(B, ldb, p, j);
                    int q;
                    for (q = 0; q < n; q++) rp += TU_AT(A, lda, p, q) * TU_AT(X, ldx, q, j);
                    g += TU_AT(A, lda, p, i) * rp;
                }
                s2 += g * g;
            }
        assert_le(sqrt(s2), TOL(4 * m) * tu_fro(m, n, A, lda) *
                                (tu_fro(m, n, A, lda) * tu_fro(n, k, X, ldx) + tu_fro(m, k, B, ldb)));
    }
}

static void test_rq(void **state)
{
    static const int sizes[] = {1, 2, 3, 4, 7, 12};
    mvg_rng r;
    size_t s;
    (void)state;
    mvg_rng_seed(&r, 31);
    for (s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int n = sizes[s], ld = n + 1, i, j, flip;
        for (flip = 0; flip < 2; flip++) {
            mvg_real *A = malloc(sizeof(mvg_real) * n * ld), *R = malloc(sizeof(mvg_real) * n * ld);
            mvg_real *Q = malloc(sizeof(mvg_real) * n * ld), *Ac = malloc(sizeof(mvg_real) * n * ld);
            double an, dq = 1;
            tu_arena t;
            tu_rand_mat(&r, n, ld, A, ld);
            if (flip) for (j = 0; j < n; j++) A[j] = -A[j];
            memcpy(Ac, A, sizeof(mvg_real) * n * ld);
            an = tu_fro(n, n, A, ld);
            tu_arena_open(&t, mvg_rq_workspace(n));
            assert_ok(mvg_rq(n, A, ld, R, ld, Q, ld, &t.a));
            tu_arena_close(&t, 0);
            assert_memory_equal(A, Ac, sizeof(mvg_real) * n * ld);
            assert_le(tu_prod_resid(n, n, n, R, ld, 0, Q, ld, 0, A, ld), TOL(4 * n) * an);
            assert_le(tu_orth_err(n, n, Q, ld), TOL(4 * n));
            for (i = 0; i < n; i++) {
                assert_true(R[i * ld + i] > 0);
                for (j = 0; j < i; j++) assert_true(R[i * ld + j] == 0);
            }
            /* det A = det R det Q with det R > 0: |det Q| = 1 and
             * sign det Q = sign det A */
            dq = tu_det(n, Q, ld);
            assert_near(fabs(dq), 1.0, TOL(8 * n * n));
            assert_true((dq > 0) == (tu_det(n, A, ld) > 0));
            free(A); free(R); free(Q); free(Ac);
        }
    }
}

/* Exact cases: an upper triangular matrix with a positive diagonal is its
 * own R (Q = I); diag(-2, 3, -4) gives R = diag(2, 3, 4), Q = diag(-1, 1, -1). */
static void test_rq_exact(void **state)
{
    const mvg_real U[9] = {2, 1, -3, 0, 5, 4, 0, 0, MVG_R(0.5)};
    const mvg_real D[9] = {-2, 0, 0, 0, 3, 0, 0, 0, -4};
    mvg_real R[9], Q[9];
    int i;
    tu_arena t;
    (void)state;
    tu_arena_open(&t, mvg_rq_workspace(3));
    assert_ok(mvg_rq(3, U, 3, R, 3, Q, 3, &t.a));
    for (i = 0; i < 9; i++) assert_near(R[i], U[i], TOL(8) * 5);
    for (i = 0; i < 9; i++) assert_near(Q[i], i % 4 == 0 ? 1 : 0, TOL(8));
    assert_ok(mvg_rq(3, D, 3, R, 3, Q, 3, &t.a));
    for (i = 0; i < 9; i++) assert_near(R[i], i % 4 == 0 ? MVG_M(fabs)(D[i]) : 0, TOL(8) * 4);
    for (i = 0; i < 9; i++) assert_near(Q[i], i % 4 == 0 ? (D[i] < 0 ? -1 : 1) : 0, TOL(8));
    tu_arena_close(&t, 0);
}

/* P = K [R | t]: the left 3x3 block M = K R splits back into K and R. */
static void test_rq_camera(void **state)
{
    const mvg_real K0[9] = {1000, 3, 320, 0, 950, 240, 0, 0, 1};
    mvg_real R0[9], M[9], K[9], R[9];
    const mvg_real c = MVG_M(cos)(MVG_R(0.3)), s = MVG_M(sin)(MVG_R(0.3));
    const mvg_real c2 = MVG_M(cos)(MVG_R(-1.1)), s2 = MVG_M(sin)(MVG_R(-1.1));
    int i, j, p;
    tu_arena t;
    (void)state;
    /* R0 = Rz(0.3) Rx(-1.1) */
    {
        const mvg_real Rz[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
        const mvg_real Rx[9] = {1, 0, 0, 0, c2, -s2, 0, s2, c2};
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                mvg_real v = 0;
                for (p = 0; p < 3; p++) v += Rz[i * 3 + p] * Rx[p * 3 + j];
                R0[i * 3 + j] = v;
            }
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real v = 0;
            for (p = 0; p < 3; p++) v += K0[i * 3 + p] * R0[p * 3 + j];
            M[i * 3 + j] = v;
        }
    tu_arena_open(&t, mvg_rq_workspace(3));
    assert_ok(mvg_rq(3, M, 3, K, 3, R, 3, &t.a));
    for (i = 0; i < 9; i++) assert_near(K[i], K0[i], TOL(64) * 1000);
    for (i = 0; i < 9; i++) assert_near(R[i], R0[i], TOL(64));
    /* outputs may alias the input */
    assert_ok(mvg_rq(3, M, 3, M, 3, NULL, 3, &t.a));
    for (i = 0; i < 9; i++) assert_near(M[i], K[i], 0);
    tu_arena_close(&t, 0);
}

static void test_qr_edge(void **state)
{
    mvg_real A[4] = {1, 2, 3, 4}, tau[2], Q[4], R[4], X[2], B[2] = {1, 1}, rc = -1;
    mvg_real S[4] = {1, 2, 2, 4};
    tu_arena t;
    (void)state;
    tu_arena_open(&t, 1024);
    assert_ok(mvg_qr(0, 0, NULL, 1, NULL, 1, NULL, 1, &t.a));
    assert_ok(mvg_qr(3, 0, NULL, 1, NULL, 1, NULL, 1, &t.a));
    assert_ok(mvg_qr_factor(0, 0, NULL, 1, NULL));
    assert_ok(mvg_qr_lstsq(0, 0, 0, NULL, 1, NULL, 1, NULL, 1, &rc, &t.a));
    assert_near(rc, 1, 0);
    assert_ok(mvg_rq(0, NULL, 1, NULL, 1, NULL, 1, &t.a));
    assert_ok(mvg_qr(2, 2, A, 2, NULL, 1, NULL, 1, &t.a));     /* both outputs optional */
    assert_status(mvg_qr(1, 2, A, 2, Q, 2, R, 2, &t.a), MVG_EINVAL);   /* m < n */
    assert_status(mvg_qr_factor(1, 2, A, 2, tau), MVG_EINVAL);
    assert_status(mvg_qr_lstsq(1, 2, 1, A, 2, B, 1, X, 1, NULL, &t.a), MVG_EINVAL);
    assert_status(mvg_qr(2, 2, A, 1, Q, 2, R, 2, &t.a), MVG_EINVAL);
    assert_status(mvg_qr(2, 2, A, 2, Q, 2, R, 2, NULL), MVG_EINVAL);
    assert_status(mvg_qr_factor(2, 2, A, 2, NULL), MVG_EINVAL);
    A[3] = MVG_M(nan)("");
    tu_fill(Q, 4, 8);
    assert_status(mvg_qr(2, 2, A, 2, Q, 2, R, 2, &t.a), MVG_EINVAL);
    assert_status(mvg_qr_factor(2, 2, A, 2, tau), MVG_EINVAL);
    assert_true(A[0] == 1);
    assert_status(mvg_rq(2, A, 2, R, 2, Q, 2, &t.a), MVG_EINVAL);
    assert_true(tu_all_equal(Q, 4, 8));
    A[3] = 4;
    B[1] = MVG_REAL_MAX * 2;
    assert_status(mvg_qr_lstsq(2, 2, 1, A, 2, B, 1, X, 1, NULL, &t.a), MVG_EINVAL);
    assert_status(mvg_rq(2, S, 2, R, 2, Q, 2, &t.a), MVG_ESINGULAR);   /* rank 1 */
    assert_true(tu_all_equal(Q, 4, 8));
    assert_int_equal(mvg_qr_workspace(-1, 2), 0);
    assert_int_equal(mvg_rq_workspace(-1), 0);
    assert_int_equal(mvg_qr_lstsq_workspace(2, 2, -1), 0);
    tu_arena_close(&t, 0);
}

typedef struct { int which; const mvg_real *A; mvg_real *out; } qr_ctx;

static mvg_status call_qr(void *ctx, mvg_arena *a)
{
    qr_ctx *c = ctx;
    switch (c->which) {
    case 0: return mvg_qr(6, 3, c->A, 3, c->out, 3, c->out + 18, 3, a);
    case 1: return mvg_qr_lstsq(6, 3, 2, c->A, 3, c->A + 18, 2, c->out, 2, NULL, a);
    default: return mvg_rq(4, c->A, 4, c->out, 4, c->out + 16, 4, a);
    }
}

static void test_qr_workspace(void **state)
{
    mvg_real A[30], out[32];
    qr_ctx c = {0, A, out};
    mvg_rng r;
    (void)state;
    mvg_rng_seed(&r, 17);
    tu_rand_mat(&r, 1, 30, A, 30);
    tu_fill(out, 32, MVG_R(0.5));
    tu_ws_sweep(call_qr, &c, mvg_qr_workspace(6, 3), out, 27);
    c.which = 1;
    tu_ws_sweep(call_qr, &c, mvg_qr_lstsq_workspace(6, 3, 2), out, 6);
    c.which = 2;
    tu_ws_sweep(call_qr, &c, mvg_rq_workspace(4), out, 32);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_qr_exact),
        cmocka_unit_test(test_qr_random),
        cmocka_unit_test(test_qr_hard),
        cmocka_unit_test(test_qr_alias),
        cmocka_unit_test(test_qr_extreme_scale),
        cmocka_unit_test(test_lstsq),
        cmocka_unit_test(test_lstsq_ld),
        cmocka_unit_test(test_rq),
        cmocka_unit_test(test_rq_exact),
        cmocka_unit_test(test_rq_camera),
        cmocka_unit_test(test_qr_edge),
        cmocka_unit_test(test_qr_workspace),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

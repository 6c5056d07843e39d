/* tests/test_chol.c - Cholesky L L^T, solve, and C = K K^T (Hartley §8). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/chol.h"

static void test_chol_exact(void **state)
{
    /* classic example: L = [2 0 0; 6 1 0; -8 5 3] */
    mvg_real A[9] = {4, 12, -16, 12, 37, -43, -16, -43, 98};
    const mvg_real L[9] = {2, 0, 0, 6, 1, 0, -8, 5, 3};
    mvg_real b[3] = {4 + 12 - 16, 12 + 37 - 43, -16 - 43 + 98}; /* A * ones */
    int i;
    (void)state;
    assert_ok(mvg_chol_factor(3, A, 3));
    for (i = 0; i < 9; i++) assert_near(A[i], L[i], TOL(8));
    assert_ok(mvg_chol_solve_factored(3, 1, A, 3, b, 1));
    for (i = 0; i < 3; i++) assert_near(b[i], 1.0, TOL(200));
}

static void test_chol_random(void **state)
{
    static const int sizes[] = {1, 2, 3, 5, 10, 40};
    mvg_rng r;
    size_t s;
    (void)state;
    mvg_rng_seed(&r, 11);
    for (s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int n = sizes[s], ld = n + 3, i, j;
        mvg_real *A = malloc(sizeof(mvg_real) * n * ld), *L = malloc(sizeof(mvg_real) * n * ld);
        mvg_real *B = malloc(sizeof(mvg_real) * n * 2), *X = malloc(sizeof(mvg_real) * n * 2);
        double an, xn = 0, res = 0;
        tu_fill(L, (size_t)n * ld, MVG_R(-7.0));
        tu_rand_spd(&r, n, MVG_R(0.1), A, ld);
        for (i = 0; i < n; i++)
            for (j = 0; j <= i; j++) L[i * ld + j] = A[i * ld + j];
        assert_ok(mvg_chol_factor(n, L, ld));
        an = tu_fro(n, n, A, ld);
        /* ||L L^T - A|| <= c n eps ||A|| */
        assert_le(tu_prod_resid(n, n, n, L, ld, 0, L, ld, 1, A, ld), TOL(2 * n) * an);
        for (i = 0; i < n; i++) {
            assert_true(L[i * ld + i] > 0);
            for (j = i + 1; j < n; j++) assert_true(L[i * ld + j] == 0);
            for (j = n; j < ld; j++) assert_true(L[i * ld + j] == MVG_R(-7.0)); /* pad */
        }
        tu_rand_mat(&r, n, 2, B, 2);
        memcpy(X, B, sizeof(mvg_real) * n * 2);
        {
            tu_arena t;
            tu_arena_open(&t, mvg_chol_workspace(n));
            assert_ok(mvg_chol_solve(n, 2, A, ld, X, 2, &t.a));
            tu_arena_close(&t, 0);
        }
        /* backward error ||A X - B|| <= c n eps ||A|| ||X|| */
        res = tu_prod_resid(n, 2, n, A, ld, 0, X, 2, 0, B, 2);
        xn = tu_fro(n, 2, X, 2);
        assert_le(res, TOL(2 * n) * an * xn);
        free(A); free(L); free(B); free(X);
    }
}

static void test_chol_not_pd(void **state)
{
    mvg_real A[4] = {1, 2, 2, 1};              /* eigenvalues 3, -1 */
    mvg_real Z[4] = {0, 0, 0, 0};
    mvg_real N[1] = {-1};
    mvg_real S[9], M[6], b[3] = {1, 2, 3}, bs[3];
    mvg_rng r;
    int i, j;
    (void)state;
    assert_status(mvg_chol_factor(2, A, 2), MVG_ENOTPD);
    assert_status(mvg_chol_factor(2, Z, 2), MVG_ENOTPD);
    assert_status(mvg_chol_factor(1, N, 1), MVG_ENOTPD);
    /* positive semidefinite of rank 2: S = M M^T, M 3 x 2 */
    mvg_rng_seed(&r, 5);
    tu_rand_mat(&r, 3, 2, M, 2);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) S[i * 3 + j] = M[i * 2] * M[j * 2] + M[i * 2 + 1] * M[j * 2 + 1];
    memcpy(bs, b, sizeof b);
    {
        tu_arena t;
        tu_arena_open(&t, mvg_chol_workspace(3));
        assert_status(mvg_chol_solve(3, 1, S, 3, b, 1, &t.a), MVG_ENOTPD);
        tu_arena_close(&t, 0);
    }
    assert_memory_equal(b, bs, sizeof b);    /* untouched on failure */
    assert_status(mvg_chol_factor(3, S, 3), MVG_ENOTPD);
}

/* Only the lower triangle is read: NaN above the diagonal is fine. */
static void test_chol_lower_only(void **state)
{
    mvg_real A[4] = {4, MVG_M(nan)(""), 2, 5};
    (void)state;
    assert_ok(mvg_chol_factor(2, A, 2));
    assert_near(A[0], 2, TOL(2));
    assert_near(A[2], 1, TOL(2));
    assert_near(A[3], 2, TOL(4));
    assert_true(A[1] == 0);
    A[0] = 4; A[2] = MVG_M(nan)(""); A[3] = 5;
    assert_status(mvg_chol_factor(2, A, 2), MVG_EINVAL);
}

/* Hilbert 8: cond ~ 1.5e10.  Its smallest pivot l_88^2 ~ 5.7e-9 is far
 * above 8 eps (double), so the factor must succeed with a small residual;
 * in float 8 eps ~ 9.5e-7 exceeds that pivot and the matrix is, to working
 * precision, not positive definite: ENOTPD. */
static void test_chol_hilbert(void **state)
{
    mvg_real H[64], L[64];
    int n;
    (void)state;
    for (n = 2; n <= 8; n++) {
        mvg_status st;
        tu_hilbert(n, n, H, n);
        memcpy(L, H, sizeof(mvg_real) * n * n);
        st = mvg_chol_factor(n, L, n);
        if (sizeof(mvg_real) == sizeof(double) || n <= 4) {
            assert_ok(st);
            assert_le(tu_prod_resid(n, n, n, L, n, 0, L, n, 1, H, n), TOL(4 * n) * tu_fro(n, n, H, n));
        } else if (n == 8) {
            printf("[  INFO    ] float: Cholesky of Hilbert 8 -> %s\n", mvg_status_name(st));
            assert_status(st, MVG_ENOTPD);
        }
    }
}

/* Graded: D A D with D = diag(g^i), g = 0.1 (0.3 in float, so that the
 * smallest pivot stays above n eps max diag): the residual is small
 * entrywise relative to d_i d_j. */
static void test_chol_graded(void **state)
{
    enum { N = 6 };
    mvg_real A[N * N], L[N * N], d[N];
    const mvg_real g = sizeof(mvg_real) == sizeof(double) ? MVG_R(0.1) : MVG_R(0.3);
    mvg_rng r;
    int i, j, k;
    (void)state;
    mvg_rng_seed(&r, 3);
    tu_rand_spd(&r, N, MVG_R(0.5), A, N);
    for (i = 0; i < N; i++) d[i] = MVG_M(pow)(g, (mvg_real)i);
    for (i = 0; i < N; i++)
        for (j = 0; j < N; j++) A[i * N + j] *= d[i] * d[j];
    memcpy(L, A, sizeof A);
    assert_ok(mvg_chol_factor(N, L, N));
    for (i = 0; i < N; i++)
        for (j = 0; j <= i; j++) {
            double s = 0;
            for (k = 0; k <= j; k++) s += (double)L[i * N + k] * (double)L[j * N + k];
            /* relative to the scale d_i d_j of the entry */
            assert_le(fabs(s - (double)A[i * N + j]) / ((double)d[i] * (double)d[j]), TOL(N));
        }
}

static void test_chol_edge(void **state)
{
    mvg_real A[1] = {9}, b[1] = {3}, nanm[4] = {1, 0, 0, 1};
    mvg_real K[4] = {-1, -1, -1, -1}, Ks[4];
    tu_arena t;
    (void)state;
    assert_ok(mvg_chol_factor(0, NULL, 1));
    assert_ok(mvg_chol_solve_factored(0, 3, NULL, 1, NULL, 3));
    assert_ok(mvg_chol_upper(0, NULL, 1, NULL, 1));
    assert_ok(mvg_chol_factor(1, A, 1));
    assert_near(A[0], 3, 0);
    assert_ok(mvg_chol_solve_factored(1, 1, A, 1, b, 1));
    assert_near(b[0], 1.0 / 3.0, TOL(1));
    /* bad arguments */
    assert_status(mvg_chol_factor(-1, A, 1), MVG_EINVAL);
    assert_status(mvg_chol_factor(2, A, 1), MVG_EINVAL);
    assert_status(mvg_chol_factor(1, NULL, 1), MVG_EINVAL);
    nanm[2] = MVG_M(nan)("");
    assert_status(mvg_chol_factor(2, nanm, 2), MVG_EINVAL);
    assert_true(nanm[0] == 1);                   /* EINVAL: not touched */
    nanm[2] = MVG_REAL_MAX * MVG_R(2.0);
    memcpy(Ks, K, sizeof K);
    nanm[1] = nanm[2];
    assert_status(mvg_chol_upper(2, nanm, 2, K, 2), MVG_EINVAL);
    assert_memory_equal(K, Ks, sizeof K);
    {
        mvg_real L[4] = {1, 0, 0, 0}, B[2] = {1, 1};
        assert_status(mvg_chol_solve_factored(2, 1, L, 2, B, 1), MVG_EINVAL); /* l_22 = 0 */
        assert_status(mvg_chol_solve_factored(2, -1, L, 2, B, 1), MVG_EINVAL);
    }
    tu_arena_open(&t, 1024);
    assert_status(mvg_chol_solve(1, 1, A, 1, b, 1, NULL), MVG_EINVAL);
    assert_ok(mvg_chol_solve(0, 0, NULL, 1, NULL, 1, &t.a));
    tu_arena_close(&t, 0);
}

typedef struct { int n; const mvg_real *A; mvg_real *B; } chol_ctx;

static mvg_status call_chol_solve(void *ctx, mvg_arena *a)
{
    chol_ctx *c = ctx;
    return mvg_chol_solve(c->n, 2, c->A, c->n, c->B, 2, a);
}

static void test_chol_workspace(void **state)
{
    enum { N = 5 };
    mvg_real A[N * N], B[N * 2];
    chol_ctx c = {N, A, B};
    mvg_rng r;
    size_t used;
    (void)state;
    mvg_rng_seed(&r, 9);
    tu_rand_spd(&r, N, MVG_R(1.0), A, N);
    tu_rand_mat(&r, N, 2, B, 2);
    used = tu_ws_sweep(call_chol_solve, &c, mvg_chol_workspace(N), B, N * 2);
    assert_true(used > 0 && used <= mvg_chol_workspace(N));
    assert_int_equal(mvg_chol_workspace(-1), 0);
}

/* ---- C = K K^T, K upper triangular (Hartley §8) */

static void test_chol_upper_exact(void **state)
{
    /* a calibration matrix: focal 800/780, skew 2, principal point */
    const mvg_real K0[9] = {800, 2, 320, 0, 780, 240, 0, 0, 1};
    mvg_real C[9], K[9];
    int i, j, p;
    (void)state;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (p = 0; p < 3; p++) s += K0[i * 3 + p] * K0[j * 3 + p];
            C[i * 3 + j] = s;
        }
    assert_ok(mvg_chol_upper(3, C, 3, K, 3));
    for (i = 0; i < 9; i++) assert_near(K[i], K0[i], TOL(4) * 800 * 800);
    assert_le(tu_prod_resid(3, 3, 3, K, 3, 0, K, 3, 1, C, 3), TOL(12) * tu_fro(3, 3, C, 3));
    /* in place: K may be C */
    assert_ok(mvg_chol_upper(3, C, 3, C, 3));
    for (i = 0; i < 9; i++) assert_near(C[i], K[i], 0);
}

static void test_chol_upper_random(void **state)
{
    static const int sizes[] = {1, 2, 3, 4, 8, 20};
    mvg_rng r;
    size_t s;
    (void)state;
    mvg_rng_seed(&r, 21);
    for (s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int n = sizes[s], ldk = n + 2, i, j;
        mvg_real *C = malloc(sizeof(mvg_real) * n * n), *K = malloc(sizeof(mvg_real) * n * ldk);
        tu_rand_spd(&r, n, MVG_R(0.1), C, n);
        for (i = 0; i < n; i++)                  /* lower triangle is not read */
            for (j = 0; j < i; j++) C[i * n + j] = MVG_M(nan)("");
        tu_fill(K, (size_t)n * ldk, MVG_R(5.0));
        assert_ok(mvg_chol_upper(n, C, n, K, ldk));
        for (i = 0; i < n; i++)
            for (j = 0; j < i; j++) C[i * n + j] = C[j * n + i];
        assert_le(tu_prod_resid(n, n, n, K, ldk, 0, K, ldk, 1, C, n), TOL(2 * n) * tu_fro(n, n, C, n));
        for (i = 0; i < n; i++) {
            assert_true(K[i * ldk + i] > 0);
            for (j = 0; j < i; j++) assert_true(K[i * ldk + j] == 0);
            for (j = n; j < ldk; j++) assert_true(K[i * ldk + j] == MVG_R(5.0));
        }
        free(C); free(K);
    }
}

static void test_chol_upper_not_pd(void **state)
{
    mvg_real C[9] = {1, 0, 0, 0, -1, 0, 0, 0, 1}, K[9];
    int i;
    (void)state;
    tu_fill(K, 9, MVG_R(3.0));
    assert_status(mvg_chol_upper(3, C, 3, K, 3), MVG_ENOTPD);
    for (i = 0; i < 9; i++) assert_true(K[i] == 0);   /* documented: zeroed */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chol_exact),
        cmocka_unit_test(test_chol_random),
        cmocka_unit_test(test_chol_not_pd),
        cmocka_unit_test(test_chol_lower_only),
        cmocka_unit_test(test_chol_hilbert),
        cmocka_unit_test(test_chol_graded),
        cmocka_unit_test(test_chol_edge),
        cmocka_unit_test(test_chol_workspace),
        cmocka_unit_test(test_chol_upper_exact),
        cmocka_unit_test(test_chol_upper_random),
        cmocka_unit_test(test_chol_upper_not_pd),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

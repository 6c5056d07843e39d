/* tests/test_blas.c - products, transpose, copy, identity, norms. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/blas.h"

static void test_products_exact(void **state)
{
    const mvg_real A[6] = {1, 2, 3, 4, 5, 6};        /* 2 x 3 */
    const mvg_real B[6] = {7, 8, 9, 10, 11, 12};     /* 3 x 2 */
    const mvg_real AB[4] = {58, 64, 139, 154};
    const mvg_real AtA[9] = {17, 22, 27, 22, 29, 36, 27, 36, 45};
    const mvg_real x[3] = {1, -1, 2}, Ax[2] = {5, 11}, z[2] = {1, -1}, Atz[3] = {-3, -3, -3};
    mvg_real C[9], y[3];
    int i;
    (void)state;
    assert_ok(mvg_mat_mul(2, 2, 3, A, 3, B, 2, C, 2));
    for (i = 0; i < 4; i++) assert_near(C[i], AB[i], 0);
    assert_ok(mvg_mat_ata(2, 3, A, 3, C, 3));
    for (i = 0; i < 9; i++) assert_near(C[i], AtA[i], 0);
    assert_ok(mvg_mat_mul_tn(3, 3, 2, A, 3, A, 3, C, 3));   /* A^T A again */
    for (i = 0; i < 9; i++) assert_near(C[i], AtA[i], 0);
    assert_ok(mvg_mat_mul_nt(2, 2, 3, A, 3, A, 3, C, 2));   /* A A^T */
    assert_near(C[0], 14, 0); assert_near(C[1], 32, 0);
    assert_near(C[2], 32, 0); assert_near(C[3], 77, 0);
    assert_ok(mvg_mat_vec(2, 3, A, 3, x, y));
    assert_near(y[0], Ax[0], 0); assert_near(y[1], Ax[1], 0);
    assert_ok(mvg_mat_tvec(2, 3, A, 3, z, y));
    for (i = 0; i < 3; i++) assert_near(y[i], Atz[i], 0);
    assert_ok(mvg_mat_transpose(2, 3, A, 3, C, 2));
    for (i = 0; i < 6; i++) assert_near(C[i], A[(i % 2) * 3 + i / 2], 0);
}

/* Random products with leading dimensions larger than the column count;
 * the padding of the output must stay untouched. */
static void test_products_random(void **state)
{
    enum { M = 7, N = 5, K = 9, PAD = 3 };
    mvg_real A[K * (K + PAD)], B[K * (K + PAD)], C[K * (K + PAD)], x[K], y[K], yr[K];
    const int lda = K + PAD, ldb = K + PAD, ldc = N + PAD;
    mvg_rng r;
    int i, j;
    (void)state;
    mvg_rng_seed(&r, 5);
    tu_rand_mat(&r, K, lda, A, lda);
    tu_rand_mat(&r, K, ldb, B, ldb);
#define CHECK_PAD(rows, cols) \
    for (i = 0; i < (rows); i++) for (j = (cols); j < ldc; j++) assert_true(C[i * ldc + j] == 99)
    /* each product against the double reference, bound k eps ||A|| ||B|| */
    tu_fill(C, sizeof C / sizeof C[0], 99);
    assert_ok(mvg_mat_mul(M, N, K, A, lda, B, ldb, C, ldc));
    assert_le(tu_prod_resid(M, N, K, A, lda, 0, B, ldb, 0, C, ldc),
              TOL(K) * tu_fro(M, K, A, lda) * tu_fro(K, N, B, ldb));
    CHECK_PAD(M, N);
    tu_fill(C, sizeof C / sizeof C[0], 99);
    assert_ok(mvg_mat_mul_tn(M, N, K, A, lda, B, ldb, C, ldc));
    assert_le(tu_prod_resid(M, N, K, A, lda, 1, B, ldb, 0, C, ldc),
              TOL(K) * tu_fro(K, M, A, lda) * tu_fro(K, N, B, ldb));
    CHECK_PAD(M, N);
    tu_fill(C, sizeof C / sizeof C[0], 99);
    assert_ok(mvg_mat_mul_nt(M, N, K, A, lda, B, ldb, C, ldc));
    assert_le(tu_prod_resid(M, N, K, A, lda, 0, B, ldb, 1, C, ldc),
              TOL(K) * tu_fro(M, K, A, lda) * tu_fro(N, K, B, ldb));
    CHECK_PAD(M, N);
    tu_fill(C, sizeof C / sizeof C[0], 99);
    assert_ok(mvg_mat_ata(K, N, A, lda, C, ldc));
    assert_le(tu_prod_resid(N, N, K, A, lda, 1, A, lda, 0, C, ldc),
              TOL(K) * tu_fro(K, N, A, lda) * tu_fro(K, N, A, lda));
    for (i = 0; i < N; i++)
        for (j = 0; j < N; j++) assert_true(C[i * ldc + j] == C[j * ldc + i]);
    CHECK_PAD(N, N);
    /* mat-vec and its transpose */
    for (i = 0; i < K; i++) x[i] = mvg_rng_gauss(&r);
    assert_ok(mvg_mat_vec(M, K, A, lda, x, y));
    assert_le(tu_prod_resid(M, 1, K, A, lda, 0, x, 1, 0, y, 1),
              TOL(K) * tu_fro(M, K, A, lda) * tu_fro(K, 1, x, 1));
    assert_ok(mvg_mat_tvec(K, N, A, lda, x, yr));
    assert_le(tu_prod_resid(N, 1, K, A, lda, 1, x, 1, 0, yr, 1),
              TOL(K) * tu_fro(K, N, A, lda) * tu_fro(K, 1, x, 1));
    /* transpose / copy round trip is exact */
    tu_fill(C, sizeof C / sizeof C[0], 99);
    assert_ok(mvg_mat_transpose(N, M, A, lda, C, ldc));   /* C is M x N */
    for (i = 0; i < M; i++)
        for (j = 0; j < N; j++) assert_true(C[i * ldc + j] == A[j * lda + i]);
    CHECK_PAD(M, N);
    tu_fill(C, sizeof C / sizeof C[0], 99);
    assert_ok(mvg_mat_copy(M, N, A, lda, C, ldc));
    assert_true(tu_max_diff(M, N, A, lda, C, ldc) == 0);
    CHECK_PAD(M, N);
    assert_ok(mvg_mat_copy(M, N, C, ldc, C, ldc));        /* self copy allowed */
    tu_fill(C, sizeof C / sizeof C[0], 99);
    assert_ok(mvg_mat_identity(N, C, ldc));
    for (i = 0; i < N; i++)
        for (j = 0; j < N; j++) assert_true(C[i * ldc + j] == (i == j ? 1 : 0));
    CHECK_PAD(N, N);
#undef CHECK_PAD
}

static void test_products_edge(void **state)
{
    mvg_real A[4] = {1, 2, 3, 4}, C[4] = {5, 5, 5, 5}, x[2] = {1, 1}, y[2] = {7, 7};
    (void)state;
    /* inner dimension 0 writes zeros */
    assert_ok(mvg_mat_mul(2, 2, 0, NULL, 1, NULL, 2, C, 2));
    assert_true(tu_all_equal(C, 4, 0));
    tu_fill(C, 4, 5);
    assert_ok(mvg_mat_mul_tn(2, 2, 0, NULL, 2, NULL, 2, C, 2));
    assert_true(tu_all_equal(C, 4, 0));
    tu_fill(C, 4, 5);
    assert_ok(mvg_mat_mul_nt(2, 2, 0, NULL, 1, NULL, 1, C, 2));
    assert_true(tu_all_equal(C, 4, 0));
    tu_fill(C, 4, 5);
    assert_ok(mvg_mat_ata(0, 2, NULL, 2, C, 2));
    assert_true(tu_all_equal(C, 4, 0));
    assert_ok(mvg_mat_vec(2, 0, NULL, 1, NULL, y));
    assert_true(tu_all_equal(y, 2, 0));
    /* empty outputs: no-ops, NULL allowed */
    assert_ok(mvg_mat_mul(0, 0, 3, NULL, 3, NULL, 1, NULL, 1));
    assert_ok(mvg_mat_transpose(0, 5, NULL, 5, NULL, 1));
    assert_ok(mvg_mat_identity(0, NULL, 1));
    assert_ok(mvg_mat_vec(0, 2, NULL, 2, x, NULL));
    /* bad arguments: EINVAL, nothing written */
    tu_fill(C, 4, 5);
    tu_fill(y, 2, 7);
    assert_status(mvg_mat_mul(2, 2, 2, A, 1, A, 2, C, 2), MVG_EINVAL);
    assert_status(mvg_mat_mul(2, 2, 2, A, 2, A, 2, C, 1), MVG_EINVAL);
    assert_status(mvg_mat_mul(-1, 2, 2, A, 2, A, 2, C, 2), MVG_EINVAL);
    assert_status(mvg_mat_mul(2, 2, 2, NULL, 2, A, 2, C, 2), MVG_EINVAL);
    assert_status(mvg_mat_mul_tn(2, 2, 2, A, 2, A, 2, NULL, 2), MVG_EINVAL);
    assert_status(mvg_mat_vec(2, 2, A, 2, NULL, y), MVG_EINVAL);
    assert_status(mvg_mat_tvec(2, 2, A, 2, x, NULL), MVG_EINVAL);
    assert_status(mvg_mat_transpose(2, 2, A, 2, C, 1), MVG_EINVAL);
    assert_status(mvg_mat_copy(2, 2, A, 2, NULL, 2), MVG_EINVAL);
    assert_status(mvg_mat_identity(2, C, 1), MVG_EINVAL);
    A[3] = MVG_M(nan)("");                       /* NaN / Inf inputs */
    assert_status(mvg_mat_mul(2, 2, 2, A, 2, A, 2, C, 2), MVG_EINVAL);
    assert_status(mvg_mat_mul_nt(2, 2, 2, A, 2, A, 2, C, 2), MVG_EINVAL);
    assert_status(mvg_mat_ata(2, 2, A, 2, C, 2), MVG_EINVAL);
    assert_status(mvg_mat_vec(2, 2, A, 2, x, y), MVG_EINVAL);
    A[3] = 4;
    x[1] = MVG_REAL_MAX * 2;
    assert_status(mvg_mat_tvec(2, 2, A, 2, x, y), MVG_EINVAL);
    assert_true(tu_all_equal(C, 4, 5));
    assert_true(tu_all_equal(y, 2, 7));
}

static void test_norms(void **state)
{
    const mvg_real A[6] = {1, -2, 3, -4, 5, -6};     /* 2 x 3 */
    const mvg_real big = MVG_REAL_MAX / 4, tiny = MVG_REAL_MIN * MVG_EPS * 16; /* subnormal */
    mvg_real v[4];
    (void)state;
    assert_near(mvg_mat_norm_fro(2, 3, A, 3), sqrt(91.0), TOL(2) * 10);
    assert_near(mvg_mat_norm_max(2, 3, A, 3), 6, 0);
    assert_near(mvg_mat_norm_1(2, 3, A, 3), 9, 0);      /* column |3|+|-6| */
    assert_near(mvg_mat_norm_inf(2, 3, A, 3), 15, 0);   /* row 4+5+6 */
    assert_near(mvg_mat_norm_fro(2, 2, A, 3), sqrt(1 + 4 + 16 + 25.0), TOL(2) * 7); /* ld */
    assert_near(mvg_vec_dot(3, A, A + 3), -4 - 10 - 18, 0);
    /* overflow and underflow safety: 3-4-5 at extreme scales */
    v[0] = 3 * big / 4; v[1] = 4 * big / 4;
    assert_near(mvg_vec_norm2(2, v) / big, 1.25, TOL(2));
    v[0] = 3 * tiny; v[1] = 4 * tiny;
    assert_true(v[0] > 0 && v[0] < MVG_REAL_MIN);
    assert_true(mvg_vec_norm2(2, v) == 5 * tiny);
    assert_true(mvg_mat_norm_fro(1, 2, v, 2) == 5 * tiny);
    v[0] = big; v[1] = big; v[2] = big; v[3] = big;
    assert_near(mvg_mat_norm_fro(2, 2, v, 2) / big, 2, TOL(2));
    /* NaN propagates, Inf gives Inf, empty gives 0 */
    v[0] = 1; v[1] = MVG_M(nan)(""); v[2] = 2; v[3] = 3;
    assert_true(isnan(mvg_vec_norm2(4, v)));
    assert_true(isnan(mvg_mat_norm_fro(2, 2, v, 2)));
    assert_true(isnan(mvg_mat_norm_max(2, 2, v, 2)));
    assert_true(isnan(mvg_mat_norm_1(2, 2, v, 2)));
    assert_true(isnan(mvg_mat_norm_inf(2, 2, v, 2)));
    assert_true(isnan(mvg_vec_dot(4, v, v)));
    v[1] = MVG_REAL_MAX * 2;
    assert_true(isinf(mvg_vec_norm2(4, v)));
    assert_true(isinf(mvg_mat_norm_max(2, 2, v, 2)));
    v[1] = MVG_M(nan)(""); v[3] = MVG_REAL_MAX * 2;       /* NaN wins over Inf */
    assert_true(isnan(mvg_vec_norm2(4, v)));
    assert_true(isnan(mvg_mat_norm_max(2, 2, v, 2)));
    assert_true(mvg_vec_norm2(0, NULL) == 0);
    assert_true(mvg_mat_norm_fro(0, 3, NULL, 3) == 0);
    assert_true(mvg_mat_norm_1(3, 0, NULL, 1) == 0);
    assert_true(mvg_vec_dot(0, NULL, NULL) == 0);
    /* invalid arguments: NaN */
    assert_true(isnan(mvg_vec_norm2(-1, v)));
    assert_true(isnan(mvg_mat_norm_inf(2, 2, v, 1)));
    assert_true(isnan(mvg_vec_dot(2, NULL, v)));
}

/* The 2-norm agrees with a double-precision reference on random data. */
static void test_norm_random(void **state)
{
    mvg_real x[200];
    mvg_rng r;
    int n;
    (void)state;
    mvg_rng_seed(&r, 3);
    for (n = 1; n <= 200; n += 37) {
        tu_rand_mat(&r, 1, n, x, n);
        assert_near(mvg_vec_norm2(n, x), tu_fro(1, n, x, n), TOL(n) * tu_fro(1, n, x, n));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_products_exact),
        cmocka_unit_test(test_products_random),
        cmocka_unit_test(test_products_edge),
        cmocka_unit_test(test_norms),
        cmocka_unit_test(test_norm_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

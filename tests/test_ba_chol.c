/* tests/test_ba_chol.c - the packed-rows Cholesky of the bundle
 * adjustment's reduced system (mvg_chol_packed_*, src/linalg/chol_packed.c):
 * L L^T = S A S on both sides of the blocking threshold and across panel
 * edges, solves, the pivot test, arena one byte short, invalid input. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/chol.h"

static size_t pk(int i, int j) { return (size_t)i * (size_t)(i + 1) / 2 + (size_t)j; }

/* A = S (G G^T / n + I) S, S = I or (spread) with entries over 1e-4 ..
 * 1e4 (the scales of a camera system: focal length vs distortion), packed
 * rows. */
static void spd_packed(int n, uint64_t seed, int spread, mvg_real *A)
{
    mvg_real *G = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)n * (size_t)(n ? n : 1));
    mvg_real *sc = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n ? n : 1));
    mvg_rng r;
    int i, j, k;
    assert_non_null(G);
    assert_non_null(sc);
    mvg_rng_seed(&r, seed);
    tu_rand_mat(&r, n, n, G, n);
    for (i = 0; i < n; i++) sc[i] = spread ? (mvg_real)pow(10.0, (double)(i % 9) - 4) : 1;
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) {
            double t = 0;
            for (k = 0; k < n; k++) t += (double)G[(size_t)i * n + k] * (double)G[(size_t)j * n + k];
            t = t / n + (i == j ? 1.0 : 0.0);
            A[pk(i, j)] = (mvg_real)(t * (double)sc[i] * (double)sc[j]);
        }
    free(G);
    free(sc);
}

static void test_packed_factor_solve(void **state)
{
    static const int sizes[] = {0, 1, 2, 7, 63, MVG_CHOL_PACKED_BLOCK_MIN - 1,
                                MVG_CHOL_PACKED_BLOCK_MIN, MVG_CHOL_PACKED_BLOCK_MIN + 3,
                                MVG_CHOL_PACKED_BLOCK_MIN + MVG_CHOL_PACKED_NB + 1};
    size_t t;
    (void)state;
    for (t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        int n = sizes[t], i, k, sc;
        size_t np = pk(n, 0), need = mvg_chol_packed_workspace(n);
        mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * (np + 1));
        mvg_real *L = (mvg_real *)malloc(sizeof(mvg_real) * (np + 1));
        mvg_real *s = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n + 1));
        mvg_real *x = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n + 1));
        mvg_real *b = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n + 1));
        assert_true(A && L && s && x && b);
#ifndef MVG_CHOL_PACKED_UNBLOCKED
        assert_int_equal(need > 1, n >= MVG_CHOL_PACKED_BLOCK_MIN);   /* 1: none */
#endif
        for (sc = 0; sc < 2; sc++) {
            tu_arena ta;
            double err = 0;
            spd_packed(n, 7 + (uint64_t)n, sc, A);
            memcpy(L, A, sizeof(mvg_real) * np);
            tu_arena_open(&ta, need);
            assert_ok(mvg_chol_packed_factor(n, L, sc ? s : NULL, &ta.a));
            tu_arena_close(&ta, 0);
            /* scaled (the spread matrix): relative to the diagonal,
             * the error is that of the unit-diagonal matrix */
            assert_le(tu_packed_chol_resid(n, A, L, sc ? s : NULL), TOL(50 * (n + 1)));
            for (i = 0; i < n; i++) x[i] = (mvg_real)sin(1.0 + i) / MVG_M(sqrt)(A[pk(i, i)]);
            for (i = 0; i < n; i++) {                 /* b = A x */
                double u = 0;
                for (k = 0; k < n; k++)
                    u += (double)A[i >= k ? pk(i, k) : pk(k, i)] * (double)x[k];
                b[i] = (mvg_real)u;
            }
            if (!sc) continue;
            mvg_chol_packed_solve(n, L, s, b);
            for (i = 0; i < n; i++) {                 /* in units of 1/sqrt(a_ii) */
                double e = fabs((double)b[i] - (double)x[i]) * sqrt((double)A[pk(i, i)]);
                if (e > err) err = e;
            }
            assert_le(err, MVG_EPS > 1e-10 ? 2e-2 : 1e-8);
        }
        free(A); free(L); free(s); free(x); free(b);
    }
}

/* The blocked factorization's operation order, written out plainly (no
 * packing, no groups of rows, no unrolling): Jacobi scaling R_ij *= s_i
 * s_j; per panel K..K+kb-1 (kb = MVG_CHOL_PACKED_NB) the row Cholesky of
 * its diagonal block, then for every row i below it l_ik = (a_ik - sum_{l
 * < k} l_kl l_il) * (1 / l_kk) (l ascending), then a_ij -= (sum_k l_ik
 * l_jk) with the sum over the panel from 0, k ascending.  The library
 * (whatever vector width it dispatches to, src/linalg/chol_packed.c) must
 * give these bits exactly. */
static void ref_blocked(int n, mvg_real *R, mvg_real *s)
{
    int i, j, k, l, K;
    mvg_real tol = (mvg_real)n * MVG_EPS;
    for (i = 0; i < n; i++) s[i] = 1 / MVG_M(sqrt)(R[pk(i, i)]);
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) R[pk(i, j)] *= s[i] * s[j];
    for (K = 0; K < n; K += MVG_CHOL_PACKED_NB) {
        int kb = n - K < MVG_CHOL_PACKED_NB ? n - K : MVG_CHOL_PACKED_NB, r0 = K + kb;
        for (i = K; i < r0; i++) {
            mvg_real t;
            for (j = K; j < i; j++) {
                t = R[pk(i, j)];
                for (k = K; k < j; k++) t -= R[pk(i, k)] * R[pk(j, k)];
                R[pk(i, j)] = t / R[pk(j, j)];
            }
            t = R[pk(i, i)];
            for (k = K; k < i; k++) t -= R[pk(i, k)] * R[pk(i, k)];
            assert_true(t > tol);
            R[pk(i, i)] = MVG_M(sqrt)(t);
        }
        for (i = r0; i < n; i++)
            for (k = 0; k < kb; k++) {
                mvg_real t = R[pk(i, K + k)], inv = 1 / R[pk(K + k, K + k)];
                for (l = 0; l < k; l++) t -= R[pk(K + k, K + l)] * R[pk(i, K + l)];
                R[pk(i, K + k)] = t * inv;
            }
        for (i = r0; i < n; i++)
            for (j = r0; j <= i; j++) {
                mvg_real acc = 0;
                for (k = 0; k < kb; k++) acc += R[pk(i, K + k)] * R[pk(j, K + k)];
                R[pk(i, j)] -= acc;
            }
    }
}

static void test_packed_blocked_bits(void **state)
{
    /* 184 and 250 besides: with NB 64, panels whose row-group counts are
     * 2 and 3 mod 4 (the AVX2 substitution takes four groups at a time) */
    static const int sizes[] = {MVG_CHOL_PACKED_BLOCK_MIN, 441,
                                MVG_CHOL_PACKED_BLOCK_MIN + MVG_CHOL_PACKED_NB + 1, 184, 250};
    size_t t;
    (void)state;
#ifdef MVG_CHOL_PACKED_UNBLOCKED
    skip();
#endif
    for (t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        int n = sizes[t];
        size_t np = pk(n, 0), need = mvg_chol_packed_workspace(n);
        mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * np);
        mvg_real *L = (mvg_real *)malloc(sizeof(mvg_real) * np);
        mvg_real *s = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)n);
        mvg_real *s2 = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)n);
        tu_arena ta;
        assert_true(A && L && s && s2);
        spd_packed(n, 91 + (uint64_t)n, 1, A);
        memcpy(L, A, sizeof(mvg_real) * np);
        tu_arena_open(&ta, need);
        assert_ok(mvg_chol_packed_factor(n, L, s, &ta.a));
        tu_arena_close(&ta, 0);
        ref_blocked(n, A, s2);
        assert_memory_equal(s, s2, sizeof(mvg_real) * (size_t)n);
        assert_memory_equal(L, A, sizeof(mvg_real) * np);
        free(A); free(L); free(s); free(s2);
    }
}

/* Indefinite (a negative pivot after the first panel), a NaN entry, a
 * non-positive diagonal: MVG_ENOTPD.  Arena one byte short: MVG_ENOMEM with
 * R untouched.  Invalid arguments: MVG_EINVAL, R untouched. */
static void test_packed_failures(void **state)
{
    int n = MVG_CHOL_PACKED_BLOCK_MIN + 10;
    size_t np = pk(n, 0), need = mvg_chol_packed_workspace(n);
    mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * np);
    mvg_real *L = (mvg_real *)malloc(sizeof(mvg_real) * np);
    mvg_real s[MVG_CHOL_PACKED_BLOCK_MIN + 10];
    mvg_real *W = (mvg_real *)malloc(need);
    tu_arena ta;
    (void)state;
    assert_true(A && L && W);
    spd_packed(n, 3, 1, A);
    memcpy(L, A, sizeof(mvg_real) * np);
    /* no longer definite: |a_ij| > sqrt(a_ii a_jj), whatever the scales */
    L[pk(n - 5, n - 7)] = 100 * MVG_M(sqrt)(L[pk(n - 5, n - 5)] * L[pk(n - 7, n - 7)]);
    L[pk(n - 7, n - 5)] = 0;
    assert_status(mvg_chol_packed_factor_work(n, L, s, W), MVG_ENOTPD);
    memcpy(L, A, sizeof(mvg_real) * np);
    L[pk(100, 3)] = NAN;
    tu_arena_open(&ta, need);
    assert_status(mvg_chol_packed_factor(n, L, s, &ta.a), MVG_ENOTPD);
    tu_arena_close(&ta, 0);
    memcpy(L, A, sizeof(mvg_real) * np);
    L[pk(9, 9)] = 0;
    assert_status(mvg_chol_packed_factor(3, L, s, NULL), MVG_OK);   /* small: no arena */
    memcpy(L, A, sizeof(mvg_real) * np);
    L[pk(9, 9)] = -1;
    tu_arena_open(&ta, need);
    assert_status(mvg_chol_packed_factor(n, L, s, &ta.a), MVG_ENOTPD);
    tu_arena_close(&ta, 0);
    memcpy(L, A, sizeof(mvg_real) * np);             /* the exact use, then one byte less */
    tu_arena_open(&ta, need);
    assert_ok(mvg_chol_packed_factor(n, L, s, &ta.a));
    need = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);
    memcpy(L, A, sizeof(mvg_real) * np);
    tu_arena_open(&ta, need - 1);
    assert_status(mvg_chol_packed_factor(n, L, s, &ta.a), MVG_ENOMEM);
    tu_arena_close(&ta, 0);
    assert_memory_equal(L, A, sizeof(mvg_real) * np);
    assert_status(mvg_chol_packed_factor(-1, L, s, NULL), MVG_EINVAL);
    assert_status(mvg_chol_packed_factor(n, NULL, s, NULL), MVG_EINVAL);
    assert_status(mvg_chol_packed_factor(n, L, s, NULL), MVG_EINVAL);
    assert_status(mvg_chol_packed_factor_work(n, L, s, NULL), MVG_EINVAL);
    assert_memory_equal(L, A, sizeof(mvg_real) * np);
    assert_int_equal(mvg_chol_packed_workspace(-1), 0);
    assert_int_equal(mvg_chol_packed_workspace(10), 1);       /* takes none (core.h) */
    free(A);
    free(L);
    free(W);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_packed_factor_solve),
        cmocka_unit_test(test_packed_blocked_bits),
        cmocka_unit_test(test_packed_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

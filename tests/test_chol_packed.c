/* tests/test_chol_packed.c - the unblocked path of the packed-rows Cholesky
 * (mvg_chol_packed_factor below MVG_CHOL_PACKED_BLOCK_MIN, and the diagonal
 * blocks of the blocked path): the register-blocked row algorithm of
 * src/linalg/chol_packed.c (two rows by four columns) must give the bits
 * of the plain row algorithm written out below, for every n (odd and even
 * row counts, column counts on and off the multiples of 4), scaled and
 * unscaled, graded and near-singular; a non-PD, NaN or Inf matrix fails
 * with MVG_ENOTPD; n = 0 and 1. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/chol.h"

static size_t pk(int i, int j) { return (size_t)i * (size_t)(i + 1) / 2 + (size_t)j; }

/* A = G G^T / n + delta I (delta small: near-singular), entries graded by
 * S = diag(10^(i mod 7 - 3)) when graded (for the scaled factorization
 * only: unscaled, the pivot test is relative to the largest diagonal),
 * packed rows. */
static void make_spd(int n, uint64_t seed, int graded, double delta, mvg_real *A)
{
    mvg_real *G = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n ? n : 1) * (size_t)(n ? n : 1));
    mvg_rng r;
    int i, j, k;
    assert_non_null(G);
    mvg_rng_seed(&r, seed);
    tu_rand_mat(&r, n, n, G, n);
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) {
            double t = 0, si = graded ? pow(10.0, (double)(i % 7) - 3) : 1;
            double sj = graded ? pow(10.0, (double)(j % 7) - 3) : 1;
            for (k = 0; k < n; k++) t += (double)G[(size_t)i * n + k] * (double)G[(size_t)j * n + k];
            t = t / n + (i == j ? delta : 0.0);
            A[pk(i, j)] = (mvg_real)(t * si * sj);
        }
    free(G);
}

/* The reference: the row algorithm one term at a time (l_ij = (a_ij -
 * sum_{k<j} l_ik l_jk) / l_jj, k ascending; l_ii = sqrt(a_ii - sum_k
 * l_ik^2)), after the library's Jacobi scaling (scale non-NULL) or none,
 * with the pivot test of chol.h.  MVG_OK or MVG_ENOTPD. */
static mvg_status ref_rows(int n, mvg_real *R, mvg_real *s)
{
    int i, j, k;
    mvg_real tol, mx = 0;
    if (s) {
        for (i = 0; i < n; i++) {
            if (!(R[pk(i, i)] > 0) || !isfinite(R[pk(i, i)])) return MVG_ENOTPD;
            s[i] = 1 / MVG_M(sqrt)(R[pk(i, i)]);
        }
        for (i = 0; i < n; i++)
            for (j = 0; j <= i; j++) R[pk(i, j)] *= s[i] * s[j];
        tol = (mvg_real)n * MVG_EPS;
    } else {
        for (i = 0; i < n; i++)
            if (R[pk(i, i)] > mx) mx = R[pk(i, i)];
        tol = (mvg_real)n * MVG_EPS * mx;
    }
    for (i = 0; i < n; i++) {
        mvg_real t;
        for (j = 0; j < i; j++) {
            t = R[pk(i, j)];
            for (k = 0; k < j; k++) t -= R[pk(i, k)] * R[pk(j, k)];
            R[pk(i, j)] = t / R[pk(j, j)];
        }
        t = R[pk(i, i)];
        for (k = 0; k < i; k++) t -= R[pk(i, k)] * R[pk(i, k)];
        if (!(t > tol)) return MVG_ENOTPD;
        R[pk(i, i)] = MVG_M(sqrt)(t);
    }
    return MVG_OK;
}

/* One factorization by the library against the reference: same status,
 * and on MVG_OK the same bits of L and of the scale; returns the
 * library's status. */
static mvg_status check_bits(int n, const mvg_real *A, int scaled)
{
    size_t np = pk(n, 0), need = mvg_chol_packed_workspace(n);
    mvg_real *L = (mvg_real *)malloc(sizeof(mvg_real) * (np + 1));
    mvg_real *R = (mvg_real *)malloc(sizeof(mvg_real) * (np + 1));
    mvg_real *s = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n + 1));
    mvg_real *s2 = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n + 1));
    mvg_status st, st2;
    tu_arena ta;
    assert_true(L && R && s && s2);
    memcpy(L, A, sizeof(mvg_real) * np);
    memcpy(R, A, sizeof(mvg_real) * np);
    tu_arena_open(&ta, need);
    st = mvg_chol_packed_factor(n, L, scaled ? s : NULL, &ta.a);
    tu_arena_close(&ta, 0);
    st2 = ref_rows(n, R, scaled ? s2 : NULL);
    assert_int_equal(st, st2);
    if (st == MVG_OK) {
        assert_memory_equal(L, R, sizeof(mvg_real) * np);
        if (scaled) assert_memory_equal(s, s2, sizeof(mvg_real) * (size_t)n);
    }
    free(L); free(R); free(s); free(s2);
    return st;
}

/* Every n from 0 to 41 (all remainders of the pairs and of the 4-column
 * blocks), then reduced-system sizes (10 and 15 views x 11) and just
 * below the blocking threshold (tests/test_ba_chol.c checks the blocked
 * path's bits from the threshold on). */
static void test_unblocked_bits(void **state)
{
    static const int big[] = {63, 64, 65, 110, 164, 165, MVG_CHOL_PACKED_BLOCK_MIN - 2,
                              MVG_CHOL_PACKED_BLOCK_MIN - 1};
    int n, g;
    size_t t;
    (void)state;
    for (n = 0; n <= 41; n++)
        for (g = 0; g < 3; g++) {               /* plain, scaled, graded and scaled */
            mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * (pk(n, 0) + 1));
            assert_non_null(A);
            make_spd(n, 100 + (uint64_t)n, g == 2, 1.0, A);
            assert_int_equal(check_bits(n, A, g > 0), MVG_OK);
            free(A);
        }
    for (t = 0; t < sizeof big / sizeof big[0]; t++) {
        mvg_real *A;
        n = big[t];
        A = (mvg_real *)malloc(sizeof(mvg_real) * pk(n, 0));
        assert_non_null(A);
        make_spd(n, 200 + (uint64_t)n, 1, 1.0, A);
        assert_int_equal(check_bits(n, A, 1), MVG_OK);
        make_spd(n, 200 + (uint64_t)n, 0, 1.0, A);
        assert_int_equal(check_bits(n, A, 0), MVG_OK);
        free(A);
    }
}

/* Near-singular: G G^T / n with a tiny ridge (n < size of G's rank is
 * full, but ill-conditioned), and a rank-deficient one (rank n - 1 by a
 * repeated row of G: the last pivot is rounding noise).  The library and
 * the reference agree on the status, and on the bits when it factors; the
 * factor it gives reproduces A to rounding relative to the diagonal. */
static void test_unblocked_near_singular(void **state)
{
    static const int sizes[] = {5, 8, 13, 36, 110, MVG_CHOL_PACKED_BLOCK_MIN - 1};
    size_t t;
    (void)state;
    for (t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        int n = sizes[t], sc;
        size_t np = pk(n, 0);
        mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * np);
        mvg_real *L = (mvg_real *)malloc(sizeof(mvg_real) * np);
        mvg_real *s = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)n);
        assert_true(A && L && s);
        make_spd(n, 300 + (uint64_t)n, 0, 1e3 * (double)MVG_EPS * n, A);
        for (sc = 0; sc < 2; sc++)
            if (check_bits(n, A, sc) == MVG_OK) {
                memcpy(L, A, sizeof(mvg_real) * np);
                assert_ok(mvg_chol_packed_factor(n, L, sc ? s : NULL, NULL));
                assert_le(tu_packed_chol_resid(n, A, L, sc ? s : NULL), TOL(50 * (n + 1)));
            }
        /* rank n - 1: the last row a copy of the one before it */
        {
            int j;
            for (j = 0; j < n - 1; j++) A[pk(n - 1, j)] = A[pk(n - 2, j)];
            A[pk(n - 1, n - 2)] = A[pk(n - 2, n - 2)];
            A[pk(n - 1, n - 1)] = A[pk(n - 2, n - 2)];
            assert_int_equal(check_bits(n, A, 1), MVG_ENOTPD);
            assert_int_equal(check_bits(n, A, 0), MVG_ENOTPD);
        }
        free(A); free(L); free(s);
    }
}

/* NaN and Inf entries below the diagonal (in a 4-column block, in the
 * remainder columns, in the second row of a pair), a negative pivot late
 * in the factorization, a zero diagonal: MVG_ENOTPD, scaled and not. */
static void test_unblocked_failures(void **state)
{
    enum { N = 23 };
    static const int at[][2] = {{9, 2}, {9, 8}, {10, 5}, {22, 21}, {22, 0}, {17, 16}};
    mvg_real A[N * (N + 1) / 2], L[N * (N + 1) / 2], s[N];
    size_t t;
    int sc;
    (void)state;
    make_spd(N, 5, 1, 1.0, A);
    for (t = 0; t < sizeof at / sizeof at[0]; t++)
        for (sc = 0; sc < 2; sc++) {
            memcpy(L, A, sizeof A);
            L[pk(at[t][0], at[t][1])] = MVG_M(nan)("");
            assert_status(mvg_chol_packed_factor(N, L, sc ? s : NULL, NULL), MVG_ENOTPD);
            memcpy(L, A, sizeof A);
            L[pk(at[t][0], at[t][1])] = (mvg_real)INFINITY;
            assert_status(mvg_chol_packed_factor(N, L, sc ? s : NULL, NULL), MVG_ENOTPD);
        }
    for (sc = 0; sc < 2; sc++) {
        memcpy(L, A, sizeof A);                      /* indefinite at row 20 */
        L[pk(20, 19)] = 100 * MVG_M(sqrt)(A[pk(20, 20)] * A[pk(19, 19)]);
        assert_status(mvg_chol_packed_factor(N, L, sc ? s : NULL, NULL), MVG_ENOTPD);
        memcpy(L, A, sizeof A);
        L[pk(N - 1, N - 1)] = 0;
        assert_status(mvg_chol_packed_factor(N, L, sc ? s : NULL, NULL), MVG_ENOTPD);
    }
}

/* n = 0: nothing to do, no pointer needed; n = 1: l = sqrt(a) (scale NULL)
 * or 1 with s = 1/sqrt(a); a <= 0 or NaN fails. */
static void test_unblocked_tiny(void **state)
{
    mvg_real a[1], s[1];
    (void)state;
    assert_ok(mvg_chol_packed_factor(0, NULL, NULL, NULL));
    a[0] = 4;
    assert_ok(mvg_chol_packed_factor(1, a, NULL, NULL));
    assert_true(a[0] == 2);
    a[0] = 4;
    assert_ok(mvg_chol_packed_factor(1, a, s, NULL));
    assert_true(a[0] == 1 && s[0] == MVG_R(0.5));
    a[0] = 0;
    assert_status(mvg_chol_packed_factor(1, a, NULL, NULL), MVG_ENOTPD);
    a[0] = -1;
    assert_status(mvg_chol_packed_factor(1, a, s, NULL), MVG_ENOTPD);
    a[0] = MVG_M(nan)("");
    assert_status(mvg_chol_packed_factor(1, a, NULL, NULL), MVG_ENOTPD);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unblocked_bits),
        cmocka_unit_test(test_unblocked_near_singular),
        cmocka_unit_test(test_unblocked_failures),
        cmocka_unit_test(test_unblocked_tiny),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_lu.c - LU with partial pivoting: factor, solve, inverse, det. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/lu.h"

static void test_lu_exact(void **state)
{
    const mvg_real A[9] = {2, 1, 1, 4, -6, 0, -2, 7, 2};   /* det = -16 */
    mvg_real b[3] = {2 + 2 + 3, 4 - 12, -2 + 14 + 6};      /* A (1,2,3)^T */
    mvg_real LU[9], det, Ai[9];
    int piv[3], sign, i;
    tu_arena t;
    (void)state;
    tu_arena_open(&t, mvg_lu_workspace(3));
    assert_ok(mvg_lu_det(3, A, 3, &det, &t.a));
    assert_near(det, -16, TOL(16 * 8));
    assert_ok(mvg_lu_solve(3, 1, A, 3, b, 1, &t.a));
    for (i = 0; i < 3; i++) assert_near(b[i], i + 1, TOL(64));
    assert_ok(mvg_lu_inverse(3, A, 3, Ai, 3, &t.a));
    assert_le(tu_prod_resid(3, 3, 3, A, 3, 0, Ai, 3, 0, NULL, 0), TOL(30));
    tu_arena_close(&t, 0);
    /* the factor: pivot row 4 -6 0 first; P A = L U */
    memcpy(LU, A, sizeof LU);
    assert_ok(mvg_lu_factor(3, LU, 3, piv, &sign));
    assert_int_equal(piv[0], 1);
    assert_near(LU[0], 4, 0);
    assert_near(LU[0] * LU[4] * LU[8] * sign, -16, TOL(16 * 8));
}

/* Builds P^T L U from a factor and compares with A. */
static double lu_resid(int n, const mvg_real *A, int lda, const mvg_real *LU, int ldl,
                       const int *piv)
{
    double *M = malloc(sizeof(double) * (n * n + 1)), s = 0;
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double v = 0;
            for (k = 0; k <= (i < j ? i : j); k++)
                v += (k == i ? 1.0 : TU_AT(LU, ldl, i, k)) * TU_AT(LU, ldl, k, j);
            M[i * n + j] = v;
        }
    for (k = n - 1; k >= 0; k--)                 /* undo the interchanges */
        if (piv[k] != k)
            for (j = 0; j < n; j++) {
                double t = M[k * n + j];
                M[k * n + j] = M[piv[k] * n + j];
                M[piv[k] * n + j] = t;
            }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double d = M[i * n + j] - TU_AT(A, lda, i, j);
            s += d * d;
        }
    free(M);
    return sqrt(s);
}

static void test_lu_random(void **state)
{
    static const int sizes[] = {1, 2, 3, 4, 7, 16, 40};
    mvg_rng r;
    size_t s;
    (void)state;
    mvg_rng_seed(&r, 1234);
    for (s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int n = sizes[s], ld = n + 2, *piv = malloc(sizeof(int) * n), i, sign;
        mvg_real *A = malloc(sizeof(mvg_real) * n * ld), *LU = malloc(sizeof(mvg_real) * n * ld);
        mvg_real *Ai = malloc(sizeof(mvg_real) * n * ld), *B = malloc(sizeof(mvg_real) * n * 3);
        mvg_real *X = malloc(sizeof(mvg_real) * n * 3), det;
        double an, ain;
        tu_arena t;
        tu_rand_mat(&r, n, ld, A, ld);           /* padding columns random too */
        memcpy(LU, A, sizeof(mvg_real) * n * ld);
        assert_ok(mvg_lu_factor(n, LU, ld, piv, &sign));
        an = tu_fro(n, n, A, ld);
        /* partial pivoting: |l_ij| <= 1, and ||P^T L U - A|| <= c n eps ||A||
         * (the growth factor of random matrices is small) */
        for (i = 0; i < n; i++) {
            int j;
            for (j = 0; j < i; j++) assert_true(MVG_M(fabs)(LU[i * ld + j]) <= 1);
            for (j = n; j < ld; j++) assert_true(LU[i * ld + j] == A[i * ld + j]); /* pad */
        }
        assert_le(lu_resid(n, A, ld, LU, ld, piv), TOL(n) * an);
        tu_arena_open(&t, mvg_lu_workspace(n));
        tu_fill(Ai, (size_t)n * ld, MVG_R(9.0));
        assert_ok(mvg_lu_inverse(n, A, ld, Ai, ld, &t.a));
        ain = tu_fro(n, n, Ai, ld);
        /* ||A A^-1 - I|| <= c n eps ||A|| ||A^-1|| */
        assert_le(tu_prod_resid(n, n, n, A, ld, 0, Ai, ld, 0, NULL, 0), TOL(n) * an * ain);
        for (i = 0; i < n; i++) assert_true(Ai[i * ld + n] == MVG_R(9.0));
        tu_rand_mat(&r, n, 3, B, 3);
        memcpy(X, B, sizeof(mvg_real) * n * 3);
        assert_ok(mvg_lu_solve(n, 3, A, ld, X, 3, &t.a));
        assert_le(tu_prod_resid(n, 3, n, A, ld, 0, X, 3, 0, B, 3),
                  TOL(n) * an * tu_fro(n, 3, X, 3));
        /* solve_factored gives the same X */
        memcpy(B + 0, B, 0);
        {
            mvg_real *Y = malloc(sizeof(mvg_real) * n * 3);
            tu_rand_mat(&r, n, 3, Y, 3);
            memcpy(X, Y, sizeof(mvg_real) * n * 3);
            assert_ok(mvg_lu_solve_factored(n, 3, LU, ld, piv, X, 3));
            assert_le(tu_prod_resid(n, 3, n, A, ld, 0, X, 3, 0, Y, 3),
                      TOL(n) * an * tu_fro(n, 3, X, 3));
            free(Y);
        }
        /* det = sign prod u_kk, and det(A) det(A^-1) = 1 */
        assert_ok(mvg_lu_det(n, A, ld, &det, &t.a));
        {
            mvg_real di;
            assert_ok(mvg_lu_det(n, Ai, ld, &di, &t.a));
            assert_near((double)det * (double)di, 1.0, TOL(8 * n) * an * ain);
        }
        tu_arena_close(&t, 0);
        free(A); free(LU); free(Ai); free(B); free(X); free(piv);
    }
}

/* Singularity is judged relative to the input's scale. */
static void test_lu_singular(void **state)
{
    mvg_real A[9] = {1, 2, 3, 4, 5, 6, 5, 7, 9};           /* row3 = row1 + row2 */
    mvg_real b[3] = {1, 1, 1}, bs[3], Ai[9], Ais[9], det;
    mvg_real Z[4] = {0, 0, 0, 1};
    mvg_real S[9];
    int piv[3], i;
    tu_arena t;
    (void)state;
    memcpy(bs, b, sizeof b);
    tu_fill(Ai, 9, MVG_R(4.0));
    memcpy(Ais, Ai, sizeof Ai);
    tu_arena_open(&t, mvg_lu_workspace(3));
    assert_status(mvg_lu_solve(3, 1, A, 3, b, 1, &t.a), MVG_ESINGULAR);
    assert_memory_equal(b, bs, sizeof b);
    assert_status(mvg_lu_inverse(3, A, 3, Ai, 3, &t.a), MVG_ESINGULAR);
    assert_memory_equal(Ai, Ais, sizeof Ai);
    assert_ok(mvg_lu_det(3, A, 3, &det, &t.a));
    assert_le(fabs((double)det), TOL(9 * 3 * 81));
    assert_ok(mvg_lu_det(2, Z, 2, &det, &t.a));
    assert_true(det == 0);                        /* exact zero pivot: exactly 0 */
    assert_status(mvg_lu_solve(2, 1, Z, 2, b, 1, &t.a), MVG_ESINGULAR);
    /* the same matrices scaled by 1e-30 / 1e30 stay singular, and a
     * well-conditioned matrix scaled by 1e-30 is not singular */
    for (i = 0; i < 9; i++) S[i] = A[i] * MVG_R(1e-30);
    assert_status(mvg_lu_solve(3, 1, S, 3, b, 1, &t.a), MVG_ESINGULAR);
    for (i = 0; i < 9; i++) S[i] = A[i] * MVG_R(1e30);
    assert_status(mvg_lu_solve(3, 1, S, 3, b, 1, &t.a), MVG_ESINGULAR);
    {
        mvg_real W[4] = {MVG_R(2e-30), MVG_R(1e-30), MVG_R(1e-30), MVG_R(3e-30)}, c[2] = {1, 1};
        assert_ok(mvg_lu_solve(2, 1, W, 2, c, 1, &t.a));
        assert_near(c[0] * MVG_R(1e-30), 0.4, TOL(8));
        assert_near(c[1] * MVG_R(1e-30), 0.2, TOL(8));
    }
    tu_arena_close(&t, 0);
    memcpy(S, A, sizeof A);
    assert_status(mvg_lu_factor(3, S, 3, piv, NULL), MVG_ESINGULAR);
    /* the factor is still complete: P^T L U = A */
    assert_le(lu_resid(3, A, 3, S, 3, piv), TOL(16) * tu_fro(3, 3, A, 3));
    /* solve_factored refuses an exactly zero pivot */
    {
        mvg_real LU[4] = {1, 0, 0, 0};
        int p[2] = {0, 1};
        assert_status(mvg_lu_solve_factored(2, 1, LU, 2, p, b, 1), MVG_ESINGULAR);
        p[1] = 0;
        assert_status(mvg_lu_solve_factored(2, 1, LU, 2, p, b, 1), MVG_EINVAL);
        p[1] = 2;
        assert_status(mvg_lu_solve_factored(2, 1, LU, 2, p, b, 1), MVG_EINVAL);
    }
}

/* Hilbert: residuals stay small (backward stability) although the
 * forward error grows with cond ~ e^{3.5 n}; det(H4) = 1/6048000. */
static void test_lu_hilbert(void **state)
{
    mvg_real H[100], Hi[100], det;
    int n;
    tu_arena t;
    (void)state;
    tu_arena_open(&t, mvg_lu_workspace(10));
    tu_hilbert(4, 4, H, 4);
    assert_ok(mvg_lu_det(4, H, 4, &det, &t.a));
    /* relative error of det ~ cond(H4) eps = 1.6e4 eps */
    assert_near(det * 6048000, 1.0, TOL(4 * 16000));
    /* float: cond(H6) ~ 1.5e7 ~ 1/eps, so stop at 5 */
    for (n = 2; n <= (sizeof(mvg_real) == sizeof(double) ? 10 : 5); n++) {
        mvg_real x[10], b[10];
        int i;
        tu_hilbert(n, n, H, n);
        for (i = 0; i < n; i++) b[i] = x[i] = 1;
        assert_ok(mvg_lu_solve(n, 1, H, n, x, 1, &t.a));
        assert_le(tu_prod_resid(n, 1, n, H, n, 0, x, 1, 0, b, 1),
                  TOL(4 * n) * tu_fro(n, n, H, n) * tu_fro(n, 1, x, 1));
        assert_ok(mvg_lu_inverse(n, H, n, Hi, n, &t.a));
        assert_le(tu_prod_resid(n, n, n, H, n, 0, Hi, n, 0, NULL, 0),
                  TOL(4 * n) * tu_fro(n, n, H, n) * tu_fro(n, n, Hi, n));
    }
    tu_arena_close(&t, 0);
}

/* Graded a_ij = m_ij g^(i+j), entries from 1 down to 1e-12 (2e-5 in
 * float): the smallest pivot stays above the n eps max|a| singularity
 * threshold, and partial pivoting keeps the backward error small. */
static void test_lu_graded(void **state)
{
    enum { N = 7 };
    mvg_real A[N * N], x[N], b[N], g = sizeof(mvg_real) == sizeof(double) ? MVG_R(0.1)
                                                                           : MVG_R(0.4);
    mvg_rng r;
    int i, j;
    tu_arena t;
    (void)state;
    mvg_rng_seed(&r, 77);
    tu_rand_mat(&r, N, N, A, N);
    for (i = 0; i < N; i++)
        for (j = 0; j < N; j++) A[i * N + j] *= MVG_M(pow)(g, (mvg_real)(i + j));
    tu_rand_mat(&r, N, 1, b, 1);
    memcpy(x, b, sizeof b);
    tu_arena_open(&t, mvg_lu_workspace(N));
    assert_ok(mvg_lu_solve(N, 1, A, N, x, 1, &t.a));
    tu_arena_close(&t, 0);
    assert_le(tu_prod_resid(N, 1, N, A, N, 0, x, 1, 0, b, 1),
              TOL(N) * tu_fro(N, N, A, N) * tu_fro(N, 1, x, 1));
}

static void test_lu_edge(void **state)
{
    mvg_real one[1] = {4}, inv[1], det = 7, nanm[4] = {1, 2, 3, 4}, b[2] = {1, 2}, bs[2];
    int piv[2];
    tu_arena t;
    (void)state;
    tu_arena_open(&t, 256);
    assert_ok(mvg_lu_det(0, NULL, 1, &det, &t.a));
    assert_near(det, 1, 0);
    assert_ok(mvg_lu_solve(0, 2, NULL, 1, NULL, 2, &t.a));
    assert_ok(mvg_lu_inverse(0, NULL, 1, NULL, 1, &t.a));
    assert_ok(mvg_lu_factor(0, NULL, 1, NULL, NULL));
    assert_ok(mvg_lu_inverse(1, one, 1, inv, 1, &t.a));
    assert_near(inv[0], 0.25, 0);
    assert_ok(mvg_lu_inverse(1, one, 1, one, 1, &t.a));   /* in place */
    assert_near(one[0], 0.25, 0);
    tu_arena_close(&t, 0);
    {
        mvg_real M[25], M0[25];
        mvg_rng r;
        mvg_rng_seed(&r, 6);
        tu_rand_mat(&r, 5, 5, M, 5);
        memcpy(M0, M, sizeof M);
        tu_arena_open(&t, mvg_lu_workspace(5));
        assert_ok(mvg_lu_inverse(5, M, 5, M, 5, &t.a));      /* in place, n = 5 */
        assert_le(tu_prod_resid(5, 5, 5, M0, 5, 0, M, 5, 0, NULL, 0),
                  TOL(5) * tu_fro(5, 5, M0, 5) * tu_fro(5, 5, M, 5));
        tu_arena_close(&t, 0);
    }
    tu_arena_open(&t, 256);
    /* NaN / Inf / bad dims: EINVAL, nothing written */
    nanm[3] = MVG_M(nan)("");
    memcpy(bs, b, sizeof b);
    assert_status(mvg_lu_solve(2, 1, nanm, 2, b, 1, &t.a), MVG_EINVAL);
    assert_status(mvg_lu_factor(2, nanm, 2, piv, NULL), MVG_EINVAL);
    assert_true(nanm[0] == 1);
    assert_status(mvg_lu_det(2, nanm, 2, &det, &t.a), MVG_EINVAL);
    nanm[3] = 4;
    b[1] = MVG_REAL_MAX * 2;
    assert_status(mvg_lu_solve(2, 1, nanm, 2, b, 1, &t.a), MVG_EINVAL);
    b[1] = 2;
    assert_status(mvg_lu_solve(2, 1, nanm, 1, b, 1, &t.a), MVG_EINVAL);   /* lda < n */
    assert_status(mvg_lu_solve(2, -1, nanm, 2, b, 1, &t.a), MVG_EINVAL);
    assert_status(mvg_lu_solve(2, 1, nanm, 2, b, 1, NULL), MVG_EINVAL);
    assert_status(mvg_lu_factor(2, nanm, 2, NULL, NULL), MVG_EINVAL);
    assert_status(mvg_lu_det(2, nanm, 2, NULL, &t.a), MVG_EINVAL);
    assert_status(mvg_lu_inverse(-1, nanm, 2, inv, 1, &t.a), MVG_EINVAL);
    assert_memory_equal(b, bs, sizeof b);
    assert_int_equal(mvg_lu_workspace(-3), 0);
    tu_arena_close(&t, 0);
}

typedef struct { int n; const mvg_real *A; mvg_real *out; int which; } lu_ctx;

static mvg_status call_lu(void *ctx, mvg_arena *a)
{
    lu_ctx *c = ctx;
    switch (c->which) {
    case 0: return mvg_lu_solve(c->n, 2, c->A, c->n, c->out, 2, a);
    case 1: return mvg_lu_inverse(c->n, c->A, c->n, c->out, c->n, a);
    default: return mvg_lu_det(c->n, c->A, c->n, c->out, a);
    }
}

static void test_lu_workspace(void **state)
{
    enum { N = 5 };
    mvg_real A[N * N], out[N * N];
    lu_ctx c = {N, A, out, 0};
    mvg_rng r;
    (void)state;
    mvg_rng_seed(&r, 8);
    tu_rand_mat(&r, N, N, A, N);
    for (c.which = 0; c.which < 3; c.which++) {
        tu_rand_mat(&r, N, N, out, N);
        tu_ws_sweep(call_lu, &c, mvg_lu_workspace(N), out, c.which == 0 ? 2 * N : c.which == 1 ? N * N : 1);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lu_exact),
        cmocka_unit_test(test_lu_random),
        cmocka_unit_test(test_lu_singular),
        cmocka_unit_test(test_lu_hilbert),
        cmocka_unit_test(test_lu_graded),
        cmocka_unit_test(test_lu_edge),
        cmocka_unit_test(test_lu_workspace),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

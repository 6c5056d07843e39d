/* tests/test_svd.c - one-sided Jacobi SVD and null vectors. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/svd.h"

/* Outputs of one decomposition, heap-allocated with the full U. */
typedef struct svd_out {
    int m, n, p, ucols;
    mvg_real *s, *U, *V;
} svd_out;

static void out_open(svd_out *o, int m, int n, int full)
{
    o->m = m;
    o->n = n;
    o->p = m < n ? m : n;
    o->ucols = full ? m : o->p;
    o->s = (mvg_real *)calloc((size_t)o->p + 1, sizeof(mvg_real));
    o->U = (mvg_real *)calloc((size_t)m * o->ucols + 1, sizeof(mvg_real));
    o->V = (mvg_real *)calloc((size_t)n * o->p + 1, sizeof(mvg_real));
    assert_true(o->s && o->U && o->V);
}

static void out_close(svd_out *o)
{
    free(o->s);
    free(o->U);
    free(o->V);
}

/* Decompose A and check every property against c * n * eps * ||A||:
 * reconstruction, orthonormal U (all of its columns) and V, s sorted
 * descending and non-negative, arena given back. */
static void check_svd(int m, int n, const mvg_real *A, int lda, int full, svd_out *o)
{
    tu_arena t;
    int k, big = m > n ? m : n;
    double nrm;
    out_open(o, m, n, full);
    tu_arena_open(&t, mvg_svd_workspace(m, n, full ? MVG_SVD_FULL_U : 0));
    assert_ok(mvg_svd(m, n, A, lda, o->s, o->U, o->ucols > 0 ? o->ucols : 1, o->V,
                      o->p > 0 ? o->p : 1, full ? MVG_SVD_FULL_U : 0, &t.a));
    tu_arena_close(&t, 0);
    nrm = tu_fro(m, n, A, lda);
    assert_le(tu_svd_resid(m, n, o->p, A, lda, o->U, o->ucols > 0 ? o->ucols : 1, o->s,
                           o->V, o->p > 0 ? o->p : 1),
              TOL(4 * big) * nrm);
    assert_le(tu_orth_err(m, o->ucols, o->U, o->ucols > 0 ? o->ucols : 1), TOL(4 * big));
    assert_le(tu_orth_err(n, o->p, o->V, o->p > 0 ? o->p : 1), TOL(4 * big));
    for (k = 0; k < o->p; k++) {
        assert_true(o->s[k] >= 0);
        if (k > 0) assert_true(o->s[k] <= o->s[k - 1]);
    }
}

/* ------------------------------------------------------------ exact cases */

static void test_svd_exact_small(void **state)
{
    /* [[3,0],[4,5]]: A^T A = [[25,20],[20,25]], eigenvalues 45 and 5 */
    const mvg_real A[4] = {3, 0, 4, 5};
    /* a permuted, signed diagonal: singular values 3, 2, 1 */
    const mvg_real D[9] = {0, -2, 0, 0, 0, 1, 3, 0, 0};
    svd_out o;
    (void)state;
    check_svd(2, 2, A, 2, 0, &o);
    assert_near(o.s[0], sqrt(45.0), TOL(8) * 7);
    assert_near(o.s[1], sqrt(5.0), TOL(8) * 7);
    out_close(&o);
    check_svd(3, 3, D, 3, 1, &o);
    assert_near(o.s[0], 3, TOL(4) * 3);
    assert_near(o.s[1], 2, TOL(4) * 3);
    assert_near(o.s[2], 1, TOL(4) * 3);
    /* the right vector for 3 is +-e_0, the left one +-e_2 */
    assert_near(fabs((double)o.V[0]), 1, TOL(4));
    assert_near(fabs((double)o.U[2 * 3 + 0]), 1, TOL(4));
    out_close(&o);
}

static void test_svd_1x1_and_empty(void **state)
{
    const mvg_real a = -2.5;
    mvg_real s[1] = {7}, U[9], V[1];
    tu_arena t;
    svd_out o;
    int i;
    (void)state;
    check_svd(1, 1, &a, 1, 0, &o);
    assert_near(o.s[0], 2.5, 0);
    assert_near((double)o.U[0] * (double)o.V[0], -1, 0);
    out_close(&o);
    /* 0 x 0, 0 x 3 and 3 x 0: nothing to decompose; a full U is I */
    tu_arena_open(&t, mvg_svd_workspace(0, 0, 0));
    assert_ok(mvg_svd(0, 0, NULL, 1, NULL, NULL, 1, NULL, 1, 0, &t.a));
    assert_ok(mvg_svd(0, 3, NULL, 3, NULL, NULL, 1, NULL, 1, 0, &t.a));
    for (i = 0; i < 9; i++) U[i] = 5;
    assert_ok(mvg_svd(3, 0, NULL, 1, s, U, 3, V, 1, MVG_SVD_FULL_U, &t.a));
    for (i = 0; i < 9; i++) assert_near(U[i], i % 4 == 0 ? 1 : 0, 0);
    assert_near(s[0], 7, 0);
    tu_arena_close(&t, 0);
}

/* --------------------------------------------------------------- random */

static void test_svd_random_shapes(void **state)
{
    static const int shapes[][2] = {{2, 2}, {3, 3}, {4, 3}, {3, 4}, {9, 9}, {30, 4},
                                    {4, 30}, {12, 7}, {7, 12}, {25, 25}, {1, 6}, {6, 1}};
    mvg_rng r;
    size_t c;
    (void)state;
    mvg_rng_seed(&r, 11);
    for (c = 0; c < sizeof shapes / sizeof shapes[0]; c++) {
        int m = shapes[c][0], n = shapes[c][1], full;
        mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(m * n));
        tu_rand_mat(&r, m, n, A, n);
        for (full = 0; full < 2; full++) {
            svd_out o;
            check_svd(m, n, A, n, full, &o);
            out_close(&o);
        }
        free(A);
    }
}

/* A V = U S: V columns equal the eigenvectors of A^T A; compare with a
 * matrix of known singular values U0 diag(s0) V0^T (orthogonal factors
 * from the SVD of random matrices). */
static void test_svd_known_values(void **state)
{
    const int n = 6;
    const double s0[6] = {5, 4, 3, 2, 1, 0.5};
    mvg_real R1[36], R2[36], A[36];
    svd_out o1, o2, o;
    mvg_rng r;
    int i, j, k;
    (void)state;
    mvg_rng_seed(&r, 5);
    tu_rand_mat(&r, n, n, R1, n);
    tu_rand_mat(&r, n, n, R2, n);
    check_svd(n, n, R1, n, 0, &o1);
    check_svd(n, n, R2, n, 0, &o2);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double d = 0;
            for (k = 0; k < n; k++) d += (double)o1.U[i * n + k] * s0[k] * (double)o2.V[j * n + k];
            A[i * n + j] = (mvg_real)d;
        }
    check_svd(n, n, A, n, 0, &o);
    for (k = 0; k < n; k++) assert_near(o.s[k], s0[k], TOL(20 * n) * 5);
    out_close(&o);
    out_close(&o1);
    out_close(&o2);
}

/* ------------------------------------------------------------ hard cases */

static void test_svd_rank_deficient_and_zero(void **state)
{
    const int m = 8, n = 5, rank = 2;
    mvg_real B[16], C[10], A[40], Z[40] = {0};
    svd_out o;
    mvg_rng r;
    int i, j, k;
    (void)state;
    mvg_rng_seed(&r, 7);
    tu_rand_mat(&r, m, rank, B, rank);
    tu_rand_mat(&r, rank, n, C, n);
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double d = 0;
            for (k = 0; k < rank; k++) d += (double)B[i * rank + k] * (double)C[k * n + j];
            A[i * n + j] = (mvg_real)d;
        }
    check_svd(m, n, A, n, 1, &o);              /* U, V orthonormal, completed */
    for (k = rank; k < n; k++) assert_le(o.s[k], TOL(4 * m) * o.s[0]);
    out_close(&o);
    for (i = 0; i < m; i++)                    /* the wide transpose, 5 x 8 */
        for (j = 0; j < n; j++) Z[j * m + i] = A[i * n + j];
    check_svd(n, m, Z, m, 0, &o);
    for (k = rank; k < n; k++) assert_le(o.s[k], TOL(4 * m) * o.s[0]);
    out_close(&o);
    for (i = 0; i < m * n; i++) Z[i] = 0;
    check_svd(m, n, Z, n, 1, &o);              /* zero matrix: s = 0, U and V orthonormal */
    for (k = 0; k < n; k++) assert_near(o.s[k], 0, 0);
    out_close(&o);
    check_svd(n, m, Z, m, 0, &o);
    out_close(&o);
}

/* Square matrices with an exact zero row or column (a rank-deficient
 * square system: the 8-point matrix of 8 points padded with a zero row).
 * Regression: the null direction used to shrink geometrically without
 * ever passing the relative orthogonality test (MVG_ENOCONV). */
static void test_svd_square_zero_row(void **state)
{
    mvg_real A[81], At[81];
    svd_out o;
    mvg_rng r;
    int trial, i, j, n;
    (void)state;
    mvg_rng_seed(&r, 31);
    for (trial = 0; trial < 40; trial++) {
        n = 3 + trial % 7;
        tu_rand_mat(&r, n, n, A, n);
        for (j = 0; j < n; j++) A[(trial % n) * n + j] = 0;      /* zero row */
        check_svd(n, n, A, n, 0, &o);
        assert_le(o.s[n - 1], TOL(4 * n) * o.s[0]);
        assert_true(o.s[n - 2] > TOL(1000 * n) * o.s[0]);      /* rank n-1 */
        out_close(&o);
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) At[j * n + i] = A[i * n + j];  /* zero column */
        check_svd(n, n, At, n, 0, &o);
        assert_le(o.s[n - 1], TOL(4 * n) * o.s[0]);
        out_close(&o);
    }
}

static void test_svd_hilbert_and_graded(void **state)
{
    const int n = 8;
    mvg_real H[64], G[64];
    svd_out o;
    mvg_rng r;
    int i, j;
    (void)state;
    tu_hilbert(n, n, H, n);
    check_svd(n, n, H, n, 0, &o);
    out_close(&o);
    tu_hilbert(12, 5, H, 5);
    check_svd(12, 5, H, 5, 0, &o);
    out_close(&o);
    /* graded: entries from 1 down to 1e-12 along rows and columns */
    mvg_rng_seed(&r, 9);
    tu_rand_mat(&r, n, n, G, n);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            G[i * n + j] *= (mvg_real)pow(10.0, -12.0 * (i + j) / (2.0 * (n - 1)));
    check_svd(n, n, G, n, 0, &o);
    out_close(&o);
}


/* Kanatani §4.5 measurement matrices, 3M x N, very tall: 3000 x 4 (QR
 * step, then Jacobi on R), and its transpose 4 x 3000 (the wide route),
 * with the same singular values; the vectors-optional variants (s alone,
 * U alone, V alone) give the same singular values too. */
static void test_svd_tall_and_wide(void **state)
{
    const int m = 4, n = 3000;
    mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(m * n));
    mvg_real *At = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(m * n));
    mvg_real *V2 = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n * m));
    mvg_real s2[4], U2[16];
    svd_out o, ot;
    tu_arena t;
    mvg_rng r;
    int i, k;
    (void)state;
    mvg_rng_seed(&r, 4000);
    tu_rand_mat(&r, m, n, A, n);
    for (i = 0; i < m; i++)
        for (k = 0; k < n; k++) At[k * m + i] = A[i * n + k];
    check_svd(n, m, At, m, 0, &ot);
    check_svd(m, n, A, n, 0, &o);
    for (k = 0; k < m; k++) assert_near(ot.s[k], o.s[k], TOL(8 * n) * o.s[0]);
    tu_arena_open(&t, mvg_svd_workspace(m, n, 0));
    assert_ok(mvg_svd(m, n, A, n, s2, NULL, 1, NULL, 1, 0, &t.a));
    for (k = 0; k < m; k++) assert_near(s2[k], o.s[k], TOL(8 * n) * o.s[0]);
    assert_ok(mvg_svd(m, n, A, n, s2, U2, m, NULL, 1, 0, &t.a));
    for (k = 0; k < m; k++) assert_near(s2[k], o.s[k], TOL(8 * n) * o.s[0]);
    assert_le(tu_orth_err(m, m, U2, m), TOL(4 * n));
    assert_ok(mvg_svd(m, n, A, n, s2, NULL, 1, V2, m, 0, &t.a));
    for (k = 0; k < m; k++) assert_near(s2[k], o.s[k], TOL(8 * n) * o.s[0]);
    assert_le(tu_orth_err(n, m, V2, m), TOL(4 * n));
    tu_arena_close(&t, 0);
    out_close(&o);
    out_close(&ot);
    free(A);
    free(At);
    free(V2);
}

/* Entries near the overflow and underflow thresholds: the internal
 * power-of-two scaling makes the result exactly the scaled result of the
 * unscaled matrix. */
static void test_svd_extreme_scale(void **state)
{
    const int m = 7, n = 5;
#ifdef MVG_REAL_FLOAT
    const int e[2] = {100, -100};
#else
    const int e[2] = {900, -900};
#endif
    mvg_real A[35], B[35];
    svd_out o, q;
    mvg_rng r;
    int c, i;
    (void)state;
    mvg_rng_seed(&r, 41);
    tu_rand_mat(&r, m, n, A, n);
    check_svd(m, n, A, n, 0, &o);
    for (c = 0; c < 2; c++) {
        for (i = 0; i < m * n; i++) B[i] = MVG_M(ldexp)(A[i], e[c]);
        out_open(&q, m, n, 0);
        {
            tu_arena t;
            tu_arena_open(&t, mvg_svd_workspace(m, n, 0));
            assert_ok(mvg_svd(m, n, B, n, q.s, q.U, n, q.V, n, 0, &t.a));
            tu_arena_close(&t, 0);
        }
        for (i = 0; i < n; i++) assert_true(q.s[i] == MVG_M(ldexp)(o.s[i], e[c]));
        for (i = 0; i < m * n; i++) assert_true(q.U[i] == o.U[i]);
        for (i = 0; i < n * n; i++) assert_true(q.V[i] == o.V[i]);
        out_close(&q);
    }
    out_close(&o);
}

/* A = B D with B well conditioned and D = diag(1 .. 1e-12): one-sided
 * Jacobi (after the QR step for the tall case) finds every singular value
 * to high RELATIVE accuracy, checked through prod s_k = sqrt(det(A^T A))
 * computed in long double from D^-1 A^T A D^-1. */
static void graded_svd_case(int m, int n)
{
    mvg_real A[20 * 7];
    double d[7];
    long double M[49], L[49], logdet = 0, logs = 0;
    svd_out o;
    mvg_rng r;
    int i, j, k;
    mvg_rng_seed(&r, 43);
    for (j = 0; j < n; j++) d[j] = pow(10.0, -12.0 * j / (n - 1));
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++)
            A[i * n + j] = (mvg_real)((double)mvg_rng_range(&r, -1, 1) * d[j]);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            long double t = 0;
            for (k = 0; k < m; k++)
                t += (long double)A[k * n + i] * (long double)A[k * n + j];
            M[i * n + j] = t / ((long double)d[i] * (long double)d[j]);
        }
    for (j = 0; j < n; j++) {
        long double t = M[j * n + j];
        for (k = 0; k < j; k++) t -= L[j * n + k] * L[j * n + k];
        L[j * n + j] = sqrtl(t);
        for (i = j + 1; i < n; i++) {
            long double u = M[i * n + j];
            for (k = 0; k < j; k++) u -= L[i * n + k] * L[j * n + k];
            L[i * n + j] = u / L[j * n + j];
        }
        logdet += logl(L[j * n + j]) + logl((long double)d[j]);
    }
    check_svd(m, n, A, n, 0, &o);
    for (k = 0; k < n; k++) {
        assert_true(o.s[k] > 0);
        logs += logl((long double)o.s[k]);
    }
    assert_near((double)logs, (double)logdet, TOL(50 * n));
    out_close(&o);
}

static void test_svd_graded_relative(void **state)
{
    (void)state;
    graded_svd_case(7, 7);
    graded_svd_case(20, 7);
}

/* --------------------------------------------------------------- errors */

static void test_svd_invalid(void **state)
{
    mvg_real A[6] = {1, 2, 3, 4, 5, 6}, s[2], U[4], V[6];
    unsigned char buf[4096];
    mvg_arena a;
    (void)state;
    mvg_arena_init(&a, buf, sizeof buf);
    assert_status(mvg_svd(2, 3, A, 3, s, U, 2, V, 2, 0, NULL), MVG_EINVAL);
    assert_status(mvg_svd(-1, 3, A, 3, s, U, 2, V, 2, 0, &a), MVG_EINVAL);
    assert_status(mvg_svd(2, 3, A, 2, s, U, 2, V, 2, 0, &a), MVG_EINVAL);   /* lda < n */
    assert_status(mvg_svd(2, 3, NULL, 3, s, U, 2, V, 2, 0, &a), MVG_EINVAL);
    assert_status(mvg_svd(2, 3, A, 3, NULL, U, 2, V, 2, 0, &a), MVG_EINVAL);
    assert_status(mvg_svd(2, 3, A, 3, s, U, 1, V, 2, 0, &a), MVG_EINVAL);   /* ldu < p */
    assert_status(mvg_svd(2, 3, A, 3, s, U, 2, V, 1, 0, &a), MVG_EINVAL);   /* ldv < p */
    assert_status(mvg_svd(2, 3, A, 3, s, U, 2, V, 2, 4, &a), MVG_EINVAL);   /* bad flag */
    A[4] = (mvg_real)NAN;
    assert_status(mvg_svd(2, 3, A, 3, s, U, 2, V, 2, 0, &a), MVG_EINVAL);
    A[4] = (mvg_real)INFINITY;
    assert_status(mvg_svd(2, 3, A, 3, s, U, 2, V, 2, 0, &a), MVG_EINVAL);
    assert_int_equal(a.used, 0);
}

/* The high-water mark of a successful run, less one byte, must give
 * MVG_ENOMEM with outputs untouched and the arena restored; the query must
 * cover the high-water mark. */
static void test_svd_workspace_short(void **state)
{
    static const int shapes[][2] = {{5, 5}, {9, 4}, {4, 9}};
    mvg_rng r;
    size_t c;
    (void)state;
    mvg_rng_seed(&r, 13);
    for (c = 0; c < 3; c++) {
        int m = shapes[c][0], n = shapes[c][1], p = m < n ? m : n, i;
        mvg_real A[81], s[9], U[81], V[81];
        size_t need = mvg_svd_workspace(m, n, MVG_SVD_FULL_U), high;
        tu_arena t;
        tu_rand_mat(&r, m, n, A, n);
        tu_arena_open(&t, need);
        assert_ok(mvg_svd(m, n, A, n, s, U, m, V, p, MVG_SVD_FULL_U, &t.a));
        high = mvg_arena_high_water(&t.a);
        assert_true(high <= need);
        tu_arena_close(&t, 0);
        tu_arena_open(&t, high - 1);
        for (i = 0; i < 81; i++) s[i % 9] = U[i] = V[i] = 42;
        assert_status(mvg_svd(m, n, A, n, s, U, m, V, p, MVG_SVD_FULL_U, &t.a), MVG_ENOMEM);
        for (i = 0; i < 81; i++) {
            assert_true(U[i] == 42 && V[i] == 42);
            assert_true(s[i % 9] == 42);
        }
        tu_arena_close(&t, 0);
    }
}

/* ------------------------------------------------------------ null vector */

/* ||x|| = 1, ||A x|| within c n eps ||A|| of the smallest singular value,
 * the largest entry positive. */
static void check_null(int m, int n, const mvg_real *A, int lda, mvg_real *x,
                       mvg_real *smin, mvg_real *ratio)
{
    tu_arena t;
    int i, ib = 0;
    double nx, ax, big = 0, nrm = tu_fro(m, n, A, lda);
    tu_arena_open(&t, mvg_null_vector_workspace(m, n));
    assert_ok(mvg_null_vector(m, n, A, lda, x, smin, ratio, &t.a));
    tu_arena_close(&t, 0);
    nx = tu_fro(1, n, x, n);
    assert_near(nx, 1, TOL(4 * n));
    ax = tu_matvec_norm(m, n, A, lda, x);
    assert_near(ax, *smin, TOL(4 * (m > n ? m : n)) * nrm);
    for (i = 0; i < n; i++)
        if (fabs((double)x[i]) > big) { big = fabs((double)x[i]); ib = i; }
    assert_true(x[ib] > 0);
}

static void test_null_vector_exact(void **state)
{
    /* rank 2, rows orthogonal to (1, 2, -3) (row 3 = row 1 + row 2) */
    const mvg_real A[9] = {3, 0, 1, 0, 3, 2, 3, 3, 3};
    const double r14 = sqrt(14.0);
    mvg_real x[3], smin, ratio;
    (void)state;
    check_null(3, 3, A, 3, x, &smin, &ratio);
    assert_near(x[0], -1 / r14, TOL(16));
    assert_near(x[1], -2 / r14, TOL(16));
    assert_near(x[2], 3 / r14, TOL(16));
    assert_le(smin, TOL(16) * 6);
    assert_le(ratio, TOL(16));
    check_null(2, 3, A, 3, x, &smin, &ratio);   /* wide: first two rows */
    assert_near(x[0], -1 / r14, TOL(16));
    assert_near(x[1], -2 / r14, TOL(16));
    assert_near(x[2], 3 / r14, TOL(16));
    assert_near(smin, 0, 0);
    assert_le(ratio, TOL(16));                  /* rounding level / sigma_2 */
    check_null(1, 3, A, 3, x, &smin, &ratio);   /* two-dimensional null space */
    assert_near(ratio, 1, 0);
}

static void test_null_vector_random(void **state)
{
    static const int shapes[][2] = {{9, 9}, {30, 9}, {8, 9}, {3000, 4}, {1, 1}, {5, 1}, {0, 4}};
    mvg_rng r;
    size_t c;
    (void)state;
    mvg_rng_seed(&r, 17);
    for (c = 0; c < sizeof shapes / sizeof shapes[0]; c++) {
        int m = shapes[c][0], n = shapes[c][1];
        mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(m * n + 1));
        mvg_real x[9], smin = -1, ratio = -1;
        tu_rand_mat(&r, m, n, A, n);
        check_null(m, n, A, n, x, &smin, &ratio);
        assert_true(ratio >= 0 && ratio <= 1);
        free(A);
    }
}

/* A with an exact rank-one deficiency: the null vector is recovered to
 * working precision; with a second null direction the ratio says so. */
static void test_null_vector_planted(void **state)
{
    const int m = 20, n = 6;
    mvg_real A[120], x[6], x0[6], smin, ratio;
    mvg_rng r;
    double d = 0, nrm = 0;
    int i, j;
    (void)state;
    mvg_rng_seed(&r, 19);
    tu_rand_mat(&r, m, n, A, n);
    for (j = 0; j < n; j++) { x0[j] = mvg_rng_gauss(&r); nrm += (double)x0[j] * x0[j]; }
    for (j = 0; j < n; j++) x0[j] = (mvg_real)((double)x0[j] / sqrt(nrm));
    for (i = 0; i < m; i++) {            /* A <- A (I - x0 x0^T) */
        double p = 0;
        for (j = 0; j < n; j++) p += (double)A[i * n + j] * x0[j];
        for (j = 0; j < n; j++) A[i * n + j] = (mvg_real)((double)A[i * n + j] - p * x0[j]);
    }
    check_null(m, n, A, n, x, &smin, &ratio);
    for (j = 0; j < n; j++) d += (double)x[j] * x0[j];
    assert_near(fabs(d), 1, TOL(8 * m));
    assert_le(ratio, TOL(8 * m) * 10);
    /* two exactly zero columns: a two-dimensional null space span(e_0, e_1) */
    tu_rand_mat(&r, m, n, A, n);
    for (i = 0; i < m; i++) A[i * n + 0] = A[i * n + 1] = 0;
    check_null(m, n, A, n, x, &smin, &ratio);
    assert_near(ratio, 1, 0);
    assert_near(smin, 0, 0);
    assert_near((double)x[0] * x[0] + (double)x[1] * x[1], 1, TOL(8));
}

/* m < n with dependent rows: still an exact null vector; with n - m == 1
 * and rank < m the null space is two-dimensional and the ratio says so. */
static void test_null_vector_wide_dependent(void **state)
{
    mvg_real A[12], x[4], smin, ratio;
    mvg_rng r;
    int j;
    (void)state;
    mvg_rng_seed(&r, 47);
    tu_rand_mat(&r, 1, 4, A, 4);
    for (j = 0; j < 4; j++) A[4 + j] = 2 * A[j];            /* row 1 = 2 row 0 */
    tu_rand_mat(&r, 1, 4, A + 8, 4);
    check_null(3, 4, A, 4, x, &smin, &ratio);
    assert_near(ratio, 1, 0);
    assert_near(smin, 0, 0);
    check_null(2, 4, A, 4, x, &smin, &ratio);               /* two rows, rank 1 */
    assert_near(ratio, 1, 0);
    assert_near(tu_matvec_norm(1, 4, A, 4, x), 0, TOL(16));
}

static void test_null_vector_invalid(void **state)
{
    mvg_real A[6] = {1, 2, 3, 4, 5, 6}, x[3] = {9, 9, 9}, s, q;
    tu_arena t;
    size_t high;
    (void)state;
    tu_arena_open(&t, mvg_null_vector_workspace(3, 2));
    assert_status(mvg_null_vector(3, 2, A, 2, NULL, &s, &q, &t.a), MVG_EINVAL);
    assert_status(mvg_null_vector(3, 0, A, 2, x, &s, &q, &t.a), MVG_EINVAL);
    assert_status(mvg_null_vector(3, 2, A, 1, x, &s, &q, &t.a), MVG_EINVAL);
    assert_status(mvg_null_vector(3, 2, A, 2, x, &s, &q, NULL), MVG_EINVAL);
    A[0] = (mvg_real)NAN;
    assert_status(mvg_null_vector(3, 2, A, 2, x, &s, &q, &t.a), MVG_EINVAL);
    A[0] = 1;
    assert_ok(mvg_null_vector(3, 2, A, 2, x, NULL, NULL, &t.a));
    high = mvg_arena_high_water(&t.a);
    tu_arena_close(&t, 0);
    tu_arena_open(&t, high - 1);
    x[0] = x[1] = 9;
    assert_status(mvg_null_vector(3, 2, A, 2, x, &s, &q, &t.a), MVG_ENOMEM);
    assert_true(x[0] == 9 && x[1] == 9);
    tu_arena_close(&t, 0);
    tu_arena_open(&t, mvg_null_vector_workspace(2, 3));
    assert_ok(mvg_null_vector(2, 3, A, 3, x, NULL, NULL, &t.a));
    high = mvg_arena_high_water(&t.a);
    tu_arena_close(&t, 0);
    tu_arena_open(&t, high - 1);
    x[0] = x[1] = x[2] = 9;
    assert_status(mvg_null_vector(2, 3, A, 3, x, &s, &q, &t.a), MVG_ENOMEM);
    assert_true(x[0] == 9 && x[1] == 9 && x[2] == 9);
    tu_arena_close(&t, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_svd_exact_small),
        cmocka_unit_test(test_svd_1x1_and_empty),
        cmocka_unit_test(test_svd_random_shapes),
        cmocka_unit_test(test_svd_known_values),
        cmocka_unit_test(test_svd_rank_deficient_and_zero),
        cmocka_unit_test(test_svd_square_zero_row),
        cmocka_unit_test(test_svd_hilbert_and_graded),
        cmocka_unit_test(test_svd_tall_and_wide),
        cmocka_unit_test(test_svd_extreme_scale),
        cmocka_unit_test(test_svd_graded_relative),
        cmocka_unit_test(test_svd_invalid),
        cmocka_unit_test(test_svd_workspace_short),
        cmocka_unit_test(test_null_vector_exact),
        cmocka_unit_test(test_null_vector_random),
        cmocka_unit_test(test_null_vector_planted),
        cmocka_unit_test(test_null_vector_wide_dependent),
        cmocka_unit_test(test_null_vector_invalid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

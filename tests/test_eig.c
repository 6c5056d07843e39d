/* tests/test_eig.c - symmetric eigen-decomposition by cyclic Jacobi. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/eig.h"

/* Decompose the n x n symmetric A (full storage) and check: A V = V diag(w)
 * and V^T V = I to c n eps ||A||, w ascending, arena given back, the
 * eigenvalues-only call gives the same w.  w, V: caller buffers. */
static void check_eig(int n, const mvg_real *A, mvg_real *w, mvg_real *V, int *sweeps)
{
    tu_arena t;
    mvg_real *w2 = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n + 1));
    double nrm = tu_fro(n, n, A, n > 0 ? n : 1);
    int k, ld = n > 0 ? n : 1;
    tu_arena_open(&t, mvg_eig_workspace(n));
    assert_ok(mvg_eig_jacobi(n, A, ld, w, V, ld, sweeps, &t.a));
    assert_ok(mvg_eig_jacobi(n, A, ld, w2, NULL, ld, NULL, &t.a));
    tu_arena_close(&t, 0);
    assert_le(tu_eig_resid(n, A, ld, w, V, ld), TOL(4 * n) * nrm);
    assert_le(tu_orth_err(n, n, V, ld), TOL(4 * n));
    for (k = 0; k < n; k++) {
        if (k > 0) assert_true(w[k] >= w[k - 1]);
        assert_near(w[k], w2[k], TOL(4 * n) * nrm);
    }
    free(w2);
}

/* A = Q diag(d) Q^T with Q a product of two Householder reflections of
 * random vectors (orthogonal to rounding). */
static void planted(mvg_rng *r, int n, const double *d, mvg_real *A)
{
    double *Q = (double *)malloc(sizeof(double) * (size_t)(n * n)), v[2][64], vv[2] = {0, 0};
    int i, j, k, h;
    assert_true(n <= 64);
    for (h = 0; h < 2; h++)
        for (i = 0; i < n; i++) {
            v[h][i] = (double)mvg_rng_gauss(r);
            vv[h] += v[h][i] * v[h][i];
        }
    for (i = 0; i < n; i++)        /* Q = (I - 2 v0 v0^T / v0.v0)(I - 2 v1 v1^T / v1.v1) */
        for (j = 0; j < n; j++) {
            double q = 0;
            for (k = 0; k < n; k++) {
                double a = (i == k) - 2 * v[0][i] * v[0][k] / vv[0];
                double b = (k == j) - 2 * v[1][k] * v[1][j] / vv[1];
                q += a * b;
            }
            Q[i * n + j] = q;
        }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double a = 0;
            for (k = 0; k < n; k++) a += Q[i * n + k] * d[k] * Q[j * n + k];
            A[i * n + j] = (mvg_real)a;
        }
    for (i = 0; i < n; i++)            /* exactly symmetric */
        for (j = 0; j < i; j++) A[j * n + i] = A[i * n + j];
    free(Q);
}

static void rand_sym(mvg_rng *r, int n, mvg_real *A)
{
    int i, j;
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++)
            A[i * n + j] = A[j * n + i] = mvg_rng_range(r, MVG_R(-1.0), MVG_R(1.0));
}

/* ------------------------------------------------------------ exact cases */

static void test_eig_exact_small(void **state)
{
    const mvg_real A[4] = {2, 1, 1, 2};
    const mvg_real D[9] = {3, 0, 0, 0, 1, 0, 0, 0, 2};
    mvg_real w[10], V[100], T[100];
    const int n = 10;
    int i, k;
    (void)state;
    check_eig(2, A, w, V, NULL);
    assert_near(w[0], 1, TOL(8));
    assert_near(w[1], 3, TOL(8));
    assert_near(fabs((double)V[0]), sqrt(0.5), TOL(8));
    assert_near((double)V[0] * (double)V[2], -0.5, TOL(8));   /* (1, -1)/sqrt 2 */
    check_eig(3, D, w, V, NULL);
    for (k = 0; k < 3; k++) assert_near(w[k], k + 1, 0);
    assert_near(fabs((double)V[1 * 3 + 0]), 1, 0);             /* w = 1 -> e_1 */
    assert_near(fabs((double)V[2 * 3 + 1]), 1, 0);             /* w = 2 -> e_2 */
    assert_near(fabs((double)V[0 * 3 + 2]), 1, 0);             /* w = 3 -> e_0 */
    /* tridiag(-1, 2, -1): w_k = 2 - 2 cos(k pi / (n + 1)) */
    for (i = 0; i < n * n; i++) T[i] = 0;
    for (i = 0; i < n; i++) {
        T[i * n + i] = 2;
        if (i > 0) T[i * n + i - 1] = T[(i - 1) * n + i] = -1;
    }
    check_eig(n, T, w, V, NULL);
    for (k = 0; k < n; k++)
        assert_near(w[k], 2 - 2 * cos((k + 1) * 3.14159265358979323846 / (n + 1)), TOL(4 * n) * 4);
}

static void test_eig_1x1_empty_identity_zero(void **state)
{
    mvg_real a = -7, w[4], V[16], I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Z[16] = {0};
    const mvg_real D[9] = {1, 0, 0, 0, 1, 0, 0, 0, 2};
    tu_arena t;
    int sw = -1, k;
    (void)state;
    check_eig(1, &a, w, V, &sw);
    assert_near(w[0], -7, 0);
    assert_near(V[0], 1, 0);
    assert_int_equal(sw, 0);
    tu_arena_open(&t, mvg_eig_workspace(0));
    assert_ok(mvg_eig_jacobi(0, NULL, 1, NULL, NULL, 1, &sw, &t.a));
    assert_int_equal(sw, 0);
    tu_arena_close(&t, 0);
    check_eig(3, I3, w, V, &sw);               /* identity: no rotation at all */
    assert_int_equal(sw, 0);
    for (k = 0; k < 9; k++) assert_near(V[k], I3[k], 0);
    check_eig(3, D, w, V, NULL);               /* diag(1, 1, 2) */
    assert_near(w[0], 1, 0);
    assert_near(w[1], 1, 0);
    assert_near(w[2], 2, 0);
    check_eig(4, Z, w, V, &sw);                /* zero matrix */
    for (k = 0; k < 4; k++) assert_near(w[k], 0, 0);
    assert_int_equal(sw, 0);
}

/* --------------------------------------------------------------- random */

static void test_eig_random(void **state)
{
    static const int sizes[] = {2, 3, 4, 5, 6, 10, 17, 40, 100};
    mvg_real *A = (mvg_real *)malloc(sizeof(mvg_real) * 100 * 100);
    mvg_real *V = (mvg_real *)malloc(sizeof(mvg_real) * 100 * 100), w[100];
    mvg_rng r;
    size_t c;
    int sw;
    (void)state;
    mvg_rng_seed(&r, 23);
    for (c = 0; c < sizeof sizes / sizeof sizes[0]; c++) {
        int n = sizes[c];
        rand_sym(&r, n, A);
        check_eig(n, A, w, V, &sw);
        assert_true(sw >= 1 && sw <= 15);
    }
    free(A);
    free(V);
}

/* Repeated and clustered eigenvalues, and rank deficiency, with the
 * eigenvalues known. */
static void test_eig_planted_repeated(void **state)
{
    static const double d1[8] = {1, 1, 1, 2, 2, 5, 5, 5};
    static const double d2[8] = {0, 0, 0, 0, 0, 3, -1, 4};             /* rank 3 */
    static const double d3[8] = {1, 1 + 1e-9, 1 - 1e-9, 2, 2, 2, 2, 2}; /* clusters */
    const double *ds[3] = {d1, d2, d3};
    mvg_real A[64], w[8], V[64];
    mvg_rng r;
    int c, k;
    (void)state;
    mvg_rng_seed(&r, 29);
    for (c = 0; c < 3; c++) {
        double sorted[8];
        int i, j;
        for (i = 0; i < 8; i++) sorted[i] = ds[c][i];
        for (i = 1; i < 8; i++)
            for (j = i; j > 0 && sorted[j - 1] > sorted[j]; j--) {
                double x = sorted[j];
                sorted[j] = sorted[j - 1];
                sorted[j - 1] = x;
            }
        planted(&r, 8, ds[c], A);
        check_eig(8, A, w, V, NULL);
        for (k = 0; k < 8; k++) assert_near(w[k], sorted[k], TOL(32) * 5);
    }
}

/* ------------------------------------------------------------ hard cases */

static void test_eig_hilbert(void **state)
{
    const int n = 10;
    mvg_real H[100], w[10], V[100];
    (void)state;
    tu_hilbert(n, n, H, n);
    check_eig(n, H, w, V, NULL);
    assert_near(w[n - 1], 1.7519196702651776, TOL(8 * n));
    assert_le(w[0], 1e-6);          /* lambda_min = 1.09e-13 in exact arithmetic */
}

/* A = D M D with D = diag(1 .. 1e-6), entries from 1 down to 1e-12, M
 * well conditioned and positive definite (and a stronger grading): Jacobi with the relative
 * stopping test gets every eigenvalue to high RELATIVE accuracy (Demmel &
 * Veselic), checked through det A = det(D)^2 det(M). */
static void graded_case(double top_exp)
{
    const int n = 7;
    double M[49], L[49], d[7], logdet = 0, logw = 0;
    mvg_real A[49], w[7], V[49];
    mvg_rng r;
    int i, j, k;
    mvg_rng_seed(&r, 31);
    for (i = 0; i < n; i++) {
        d[i] = pow(10.0, -top_exp * i / (n - 1));
        for (j = 0; j <= i; j++)
            M[i * n + j] = M[j * n + i] = (i == j) ? 1.0 : 0.3 * (double)mvg_rng_range(&r, -1, 1) / n;
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) A[i * n + j] = (mvg_real)(d[i] * M[i * n + j] * d[j]);
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++) A[j * n + i] = A[i * n + j];
    /* the same det from the rounded A: Cholesky in double of D^-1 A D^-1 */
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) M[i * n + j] = (double)A[i * n + j] / (d[i] * d[j]);
    for (j = 0; j < n; j++) {
        double s = M[j * n + j];
        for (k = 0; k < j; k++) s -= L[j * n + k] * L[j * n + k];
        L[j * n + j] = sqrt(s);
        for (i = j + 1; i < n; i++) {
            double t = M[i * n + j];
            for (k = 0; k < j; k++) t -= L[i * n + k] * L[j * n + k];
            L[i * n + j] = t / L[j * n + j];
        }
        logdet += 2 * log(L[j * n + j]) + 2 * log(d[j]);
    }
    check_eig(n, A, w, V, NULL);
    for (k = 0; k < n; k++) {
        assert_true(w[k] > 0);
        logw += log((double)w[k]);
    }
    assert_near(logw, logdet, TOL(50 * n));
    assert_le(w[0], 2 * d[n - 1] * d[n - 1]);
    assert_true(w[0] > 0.1 * d[n - 1] * d[n - 1]);
}

static void test_eig_graded(void **state)
{
    (void)state;
    graded_case(6.0);    /* entries from 1 to 1e-12 */
    graded_case(12.0);   /* ... to 1e-24: an absolute stopping test would fail */
}

/* Entries near the overflow/underflow thresholds: the internal power-of-two
 * scaling makes the result exactly the scaled result. */
static void test_eig_extreme_scale(void **state)
{
    const int n = 6;
#ifdef MVG_REAL_FLOAT
    const int e[2] = {100, -100};
#else
    const int e[2] = {900, -900};
#endif
    mvg_real A[36], B[36], w[6], V[36], w2[6], V2[36];
    tu_arena t;
    mvg_rng r;
    int c, i;
    (void)state;
    mvg_rng_seed(&r, 53);
    rand_sym(&r, n, A);
    check_eig(n, A, w, V, NULL);
    for (c = 0; c < 2; c++) {
        for (i = 0; i < n * n; i++) B[i] = MVG_M(ldexp)(A[i], e[c]);
        tu_arena_open(&t, mvg_eig_workspace(n));
        assert_ok(mvg_eig_jacobi(n, B, n, w2, V2, n, NULL, &t.a));
        tu_arena_close(&t, 0);
        for (i = 0; i < n; i++) assert_true(w2[i] == MVG_M(ldexp)(w[i], e[c]));
        for (i = 0; i < n * n; i++) assert_true(V2[i] == V[i]);
    }
}

/* Zero diagonal (theta = 0: 45-degree rotations) and Wilkinson's W21+,
 * whose largest eigenvalues come in pairs agreeing to ~1e-13. */
static void test_eig_zero_diag_and_wilkinson(void **state)
{
    const mvg_real X[9] = {0, 1, 0, 1, 0, 1, 0, 1, 0};   /* eigenvalues -sqrt2, 0, sqrt2 */
    mvg_real W[21 * 21], w[21], V[21 * 21];
    int i, k;
    (void)state;
    check_eig(3, X, w, V, NULL);
    assert_near(w[0], -sqrt(2.0), TOL(8));
    assert_near(w[1], 0, TOL(8));
    assert_near(w[2], sqrt(2.0), TOL(8));
    for (i = 0; i < 21 * 21; i++) W[i] = 0;
    for (i = 0; i < 21; i++) {
        W[i * 21 + i] = (mvg_real)abs(10 - i);
        if (i > 0) W[i * 21 + i - 1] = W[(i - 1) * 21 + i] = 1;
    }
    check_eig(21, W, w, V, NULL);
    /* lambda_max = 10.746194182903393 (Wilkinson), twice to ~1e-13 */
    assert_near(w[20], 10.746194182903393, TOL(64) * 11);
    assert_near(w[19], 10.746194182903322, TOL(64) * 11);
    for (k = 1; k < 21; k++) assert_true(w[k] >= w[k - 1]);
}

/* --------------------------------------------------------------- errors */

static void test_eig_invalid_and_lower_only(void **state)
{
    mvg_real A[9] = {4, 99, 99, 1, 3, 99, 0, 1, 2}, w[3], V[9], Af[9];
    unsigned char buf[2048];
    mvg_arena a;
    int i, j;
    (void)state;
    mvg_arena_init(&a, buf, sizeof buf);
    assert_status(mvg_eig_jacobi(3, A, 3, w, V, 3, NULL, NULL), MVG_EINVAL);
    assert_status(mvg_eig_jacobi(-1, A, 3, w, V, 3, NULL, &a), MVG_EINVAL);
    assert_status(mvg_eig_jacobi(3, A, 2, w, V, 3, NULL, &a), MVG_EINVAL);
    assert_status(mvg_eig_jacobi(3, A, 3, w, V, 2, NULL, &a), MVG_EINVAL);
    assert_status(mvg_eig_jacobi(3, NULL, 3, w, V, 3, NULL, &a), MVG_EINVAL);
    assert_status(mvg_eig_jacobi(3, A, 3, NULL, V, 3, NULL, &a), MVG_EINVAL);
    A[3] = (mvg_real)NAN;
    assert_status(mvg_eig_jacobi(3, A, 3, w, V, 3, NULL, &a), MVG_EINVAL);
    A[3] = 1;
    A[8] = (mvg_real)INFINITY;
    assert_status(mvg_eig_jacobi(3, A, 3, w, V, 3, NULL, &a), MVG_EINVAL);
    A[8] = 2;
    assert_int_equal(a.used, 0);
    /* the upper triangle (99s, then NaN) is never read */
    A[1] = (mvg_real)NAN;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) Af[i * 3 + j] = j <= i ? A[i * 3 + j] : A[j * 3 + i];
    assert_ok(mvg_eig_jacobi(3, A, 3, w, V, 3, NULL, &a));
    assert_le(tu_eig_resid(3, Af, 3, w, V, 3), TOL(12) * 6);
}

static void test_eig_workspace_short(void **state)
{
    const int n = 6;
    mvg_real A[36], w[6], V[36];
    size_t need = mvg_eig_workspace(n), high;
    tu_arena t;
    mvg_rng r;
    int i, withv;
    (void)state;
    mvg_rng_seed(&r, 37);
    rand_sym(&r, n, A);
    for (withv = 0; withv < 2; withv++) {
        tu_arena_open(&t, need);
        assert_ok(mvg_eig_jacobi(n, A, n, w, withv ? V : NULL, n, NULL, &t.a));
        high = mvg_arena_high_water(&t.a);
        assert_true(high <= need);
        tu_arena_close(&t, 0);
        tu_arena_open(&t, high - 1);
        for (i = 0; i < 36; i++) V[i] = w[i % 6] = 42;
        i = 42;
        assert_status(mvg_eig_jacobi(n, A, n, w, withv ? V : NULL, n, &i, &t.a), MVG_ENOMEM);
        assert_int_equal(i, 42);
        for (i = 0; i < 36; i++) assert_true(V[i] == 42 && w[i % 6] == 42);
        tu_arena_close(&t, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eig_exact_small),
        cmocka_unit_test(test_eig_1x1_empty_identity_zero),
        cmocka_unit_test(test_eig_random),
        cmocka_unit_test(test_eig_planted_repeated),
        cmocka_unit_test(test_eig_hilbert),
        cmocka_unit_test(test_eig_graded),
        cmocka_unit_test(test_eig_extreme_scale),
        cmocka_unit_test(test_eig_zero_diag_and_wilkinson),
        cmocka_unit_test(test_eig_invalid_and_lower_only),
        cmocka_unit_test(test_eig_workspace_short),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

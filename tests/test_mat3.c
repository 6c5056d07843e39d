/* tests/test_mat3.c - fixed-size 3x3 helpers. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/mat3.h"

static void test_det_inv_exact(void **state)
{
    const mvg_real A[9] = {2, 0, 1, 1, 3, 2, 1, 1, 2};   /* det = 2*4 - 0 + 1*(-2) = 6 */
    mvg_real Ai[9], B[9];
    int i;
    (void)state;
    assert_near(mvg_det3(A), 6, 0);
    {
        const mvg_real D[9] = {4, 0, 0, 0, 2, 0, 0, 0, MVG_R(0.5)};
        assert_near(mvg_det3(D), 4, 0);
        assert_ok(mvg_inv3(D, Ai));
        assert_near(Ai[0], 0.25, 0);
        assert_near(Ai[4], 0.5, 0);
        assert_near(Ai[8], 2, 0);
    }
    {
        const mvg_real E[9] = {1, 2, 3, 0, 1, 4, 5, 6, 0};    /* det 1, inverse integer */
        const mvg_real Ei[9] = {-24, 18, 5, 20, -15, -4, -5, 4, 1};
        assert_near(mvg_det3(E), 1, 0);
        assert_ok(mvg_inv3(E, Ai));
        for (i = 0; i < 9; i++) assert_near(Ai[i], Ei[i], TOL(64));
        memcpy(B, E, sizeof B);
        assert_ok(mvg_inv3(B, B));                           /* aliasing */
        for (i = 0; i < 9; i++) assert_near(B[i], Ei[i], TOL(64));
    }
}

static void test_inv_random(void **state)
{
    mvg_rng r;
    int k;
    (void)state;
    mvg_rng_seed(&r, 2024);
    for (k = 0; k < 200; k++) {
        mvg_real A[9], Ai[9], s = MVG_M(pow)(MVG_R(10.0), (mvg_real)(k % 13 - 6)); /* scales */
        int i;
        tu_rand_mat(&r, 3, 3, A, 3);
        for (i = 0; i < 9; i++) A[i] *= s;
        assert_near(mvg_det3(A), tu_det(3, A, 3), TOL(4) * pow(tu_fro(3, 3, A, 3), 3));
        if (mvg_inv3(A, Ai) != MVG_OK) continue;
        assert_le(tu_prod_resid(3, 3, 3, A, 3, 0, Ai, 3, 0, NULL, 0),
                  TOL(4) * tu_fro(3, 3, A, 3) * tu_fro(3, 3, Ai, 3));
    }
}

static void test_inv_singular(void **state)
{
    mvg_real S[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9}, Ai[9];
    mvg_real T[9];
    int i;
    (void)state;
    tu_fill(Ai, 9, 11);
    assert_status(mvg_inv3(S, Ai), MVG_ESINGULAR);
    assert_true(tu_all_equal(Ai, 9, 11));
    for (i = 0; i < 9; i++) T[i] = S[i] * MVG_R(1e-20);
    assert_status(mvg_inv3(T, Ai), MVG_ESINGULAR);      /* relative threshold */
    {
        /* tiny or huge but regular: det would under/overflow, inv3 rescales */
        mvg_real D[9] = {MVG_R(1e-20), 0, 0, 0, MVG_R(1e-20), 0, 0, 0, MVG_R(1e-20)};
        assert_ok(mvg_inv3(D, Ai));
        assert_near(Ai[0] * MVG_R(1e-20), 1, TOL(2));
        D[0] = D[4] = D[8] = MVG_R(1e30);
        D[1] = MVG_R(1e29);
        assert_ok(mvg_inv3(D, Ai));
        assert_le(tu_prod_resid(3, 3, 3, D, 3, 0, Ai, 3, 0, NULL, 0), TOL(16));
    }
    S[4] = MVG_M(nan)("");
    tu_fill(Ai, 9, 11);
    assert_status(mvg_inv3(S, Ai), MVG_EINVAL);
    assert_status(mvg_inv3(NULL, Ai), MVG_EINVAL);
    assert_status(mvg_inv3(T, NULL), MVG_EINVAL);
    assert_true(tu_all_equal(Ai, 9, 11));
}

/* A adj(A) = adj(A) A = det(A) I, also for a singular A (rank 2: adj has
 * rank 1 and is not zero) */
static void test_adj(void **state)
{
    mvg_rng r;
    mvg_real A[9], C[9], P[9], Q[9], d;
    int t, k;
    (void)state;
    mvg_rng_seed(&r, 5);
    for (t = 0; t < 20; t++) {
        tu_rand_mat(&r, 3, 3, A, 3);
        if (t == 19)
            for (k = 0; k < 3; k++) A[6 + k] = A[k] + 2 * A[3 + k];     /* singular */
        mvg_adj3(A, C);
        mvg_mul3(A, C, P);
        mvg_mul3(C, A, Q);
        d = mvg_det3(A);
        for (k = 0; k < 9; k++) {
            assert_near(P[k], k % 4 == 0 ? d : 0, 64 * MVG_EPS);
            assert_near(Q[k], k % 4 == 0 ? d : 0, 64 * MVG_EPS);
        }
    }
    assert_true(MVG_M(fabs)(C[0]) + MVG_M(fabs)(C[4]) + MVG_M(fabs)(C[8]) > 0);
}

static void test_vec_ops(void **state)
{
    const mvg_real a[3] = {1, 2, 3}, b[3] = {-2, 0, 5};
    const mvg_real A[9] = {1, 2, 3, 4, 5, 6, 7, 8, 10}, B[9] = {0, 1, 0, -1, 0, 0, 0, 0, 2};
    mvg_real c[3], S[9], C[9], T[9], x[3];
    int i, j, p;
    (void)state;
    mvg_cross3(a, b, c);                         /* (10, -11, 4) */
    assert_near(c[0], 10, 0); assert_near(c[1], -11, 0); assert_near(c[2], 4, 0);
    assert_near(mvg_dot3(c, a), 0, 0);
    assert_near(mvg_dot3(a, b), 13, 0);
    assert_near(mvg_norm3(a), sqrt(14.0), TOL(4));
    mvg_skew3(a, S);                             /* [a]_x b = a x b */
    mvg_mul3v(S, b, x);
    for (i = 0; i < 3; i++) assert_near(x[i], c[i], 0);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) assert_true(S[i * 3 + j] == -S[j * 3 + i]);
    memcpy(c, a, sizeof c);
    mvg_cross3(c, b, c);                         /* aliasing */
    assert_near(c[0], 10, 0); assert_near(c[2], 4, 0);
    memcpy(c, b, sizeof c);
    mvg_cross3(a, c, c);
    assert_near(c[1], -11, 0);
    mvg_mul3(A, B, C);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (p = 0; p < 3; p++) s += A[i * 3 + p] * B[p * 3 + j];
            assert_near(C[i * 3 + j], s, 0);
        }
    memcpy(T, A, sizeof T);
    mvg_mul3(T, B, T);                           /* C may alias A */
    assert_memory_equal(T, C, sizeof T);
    memcpy(T, B, sizeof T);
    mvg_mul3(A, T, T);                           /* ... or B */
    assert_memory_equal(T, C, sizeof T);
    memcpy(x, a, sizeof x);
    mvg_mul3v(A, x, x);
    assert_near(x[0], 14, 0); assert_near(x[2], 53, 0);
    mvg_transpose3(A, T);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) assert_true(T[i * 3 + j] == A[j * 3 + i]);
    mvg_transpose3(T, T);
    assert_memory_equal(T, A, sizeof T);
    /* norm3 at extreme scales */
    x[0] = MVG_REAL_MAX / 2; x[1] = MVG_REAL_MAX / 2; x[2] = 0;
    assert_near(mvg_norm3(x) / (MVG_REAL_MAX / 2), sqrt(2.0), TOL(2));
    x[0] = MVG_REAL_MIN * MVG_EPS * 4; x[1] = 0; x[2] = 0;
    assert_true(mvg_norm3(x) == x[0]);
    x[1] = MVG_M(nan)("");
    assert_true(isnan(mvg_norm3(x)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_det_inv_exact),
        cmocka_unit_test(test_inv_random),
        cmocka_unit_test(test_inv_singular),
        cmocka_unit_test(test_adj),
        cmocka_unit_test(test_vec_ops),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

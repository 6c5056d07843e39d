/* tests/test_resect_h.c - the homogeneous DLT resection of stage 1
 * (src/recon/recon_projective.c: mvg__resect_h).  Beyond six points it
 * reduces the 2n x 12 system [-X 0 uX; 0 -X vX] to a 12 x 12 triangle by
 * its own structured QR before the SVD; the answer must be the unit null
 * vector of the whole system, as mvg_null_vector gives it on the 2n x 12
 * matrix built here.  Both are backward stable, so they may differ by
 * about eps sigma_1 / (sigma_11 - sigma_12) (the null vector's
 * sensitivity, Wedin): the tolerance is that bound, with the singular
 * values of the system computed here, times a factor for the reductions'
 * constants (tens of rounding errors per entry); a wrong reduction is off
 * by O(1).  Then: exact data (the camera itself), coplanar points (the
 * null direction is ambiguous: ratio near 1, as on the whole system),
 * NaN input, the workspace (enough, one byte short: MVG_ENOMEM, P
 * untouched) and the small systems (n <= 6, n = 0), which go to
 * mvg_null_vector as they are. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/svd.h"
#include "../src/recon/recon_internal.h"

#define MAXN 200
#define TOL_FACTOR MVG_R(50.0)   /* times n eps sigma_1 / gap (above) */

/* a random camera and points X (random unit 4-vectors) with
 * |P_3 . X| >= 0.3 |P_3| for every one, x their projections plus uniform
 * noise of +- noise */
static void scene(mvg_rng *r, int n, mvg_real noise, mvg_real P0[12], mvg_real *X, mvg_real *x)
{
    int i, k;
    mvg_real n3;
    tu_rand_mat(r, 3, 4, P0, 4);
    n3 = MVG_M(sqrt)(P0[8] * P0[8] + P0[9] * P0[9] + P0[10] * P0[10] + P0[11] * P0[11]);
    for (i = 0; i < n; i++) {
        mvg_real *Xi = X + 4 * i, y[3], nn;
        do {
            tu_rand_mat(r, 1, 4, Xi, 4);
            nn = MVG_M(sqrt)(Xi[0] * Xi[0] + Xi[1] * Xi[1] + Xi[2] * Xi[2] + Xi[3] * Xi[3]);
            for (k = 0; k < 4; k++) Xi[k] /= nn;
            for (k = 0; k < 3; k++)
                y[k] = P0[4 * k] * Xi[0] + P0[4 * k + 1] * Xi[1] + P0[4 * k + 2] * Xi[2] +
                       P0[4 * k + 3] * Xi[3];
        } while (MVG_M(fabs)(y[2]) < MVG_R(0.3) * n3);
        x[2 * i] = y[0] / y[2] + noise * mvg_rng_range(r, MVG_R(-1.0), MVG_R(1.0));
        x[2 * i + 1] = y[1] / y[2] + noise * mvg_rng_range(r, MVG_R(-1.0), MVG_R(1.0));
    }
}

/* the whole 2n x 12 system, as the routine's comment writes it */
static void full_system(int n, const mvg_real *X, const mvg_real *x, mvg_real *A)
{
    int i, c;
    for (i = 0; i < n; i++)
        for (c = 0; c < 4; c++) {
            A[24 * i + c] = -X[4 * i + c];
            A[24 * i + 4 + c] = 0;
            A[24 * i + 8 + c] = x[2 * i] * X[4 * i + c];
            A[24 * i + 12 + c] = 0;
            A[24 * i + 16 + c] = -X[4 * i + c];
            A[24 * i + 20 + c] = x[2 * i + 1] * X[4 * i + c];
        }
}

static mvg_real max_abs_diff(int n, const mvg_real *a, const mvg_real *b)
{
    mvg_real m = 0;
    int i;
    for (i = 0; i < n; i++)
        if (MVG_M(fabs)(a[i] - b[i]) > m) m = MVG_M(fabs)(a[i] - b[i]);
    return m;
}

/* P and ratio of mvg__resect_h against the null vector of the whole system;
 * returns the tolerance used (the sensitivity bound above) */
static mvg_real check_against_full(int n, const mvg_real *X, const mvg_real *x)
{
    static mvg_real A[24 * MAXN];
    mvg_real P[12], Pf[12], s[12], ratio, rf, tol;
    tu_arena t;
    tu_arena_open(&t, 1u << 20);
    full_system(n, X, x, A);
    assert_ok(mvg__resect_h(n, X, x, P, &ratio, &t.a));
    assert_ok(mvg_null_vector(2 * n, 12, A, 12, Pf, NULL, &rf, &t.a));
    assert_ok(mvg_svd(2 * n, 12, A, 12, s, NULL, 1, NULL, 1, 0, &t.a));
    tol = TOL_FACTOR * (mvg_real)n * MVG_EPS * s[0] / (s[10] - s[11]);
    if (!(tol < MVG_R(0.1))) {                /* not determined at this precision */
        tu_arena_close(&t, 0);
        return tol;
    }
    assert_true(max_abs_diff(12, P, Pf) <= tol);
    /* sigma_12 / sigma_11 to sigma_1 eps / sigma_11 each */
    assert_true(MVG_M(fabs)(ratio - rf) <= TOL_FACTOR * (mvg_real)n * MVG_EPS * s[0] / s[10]);
    tu_arena_close(&t, 0);
    return tol;
}

static void test_resect_matches_full(void **state)
{
    static mvg_real X[4 * MAXN], x[2 * MAXN];
    const int ns[] = {6, 7, 8, 12, 50, 200};
    mvg_real P0[12];
    mvg_rng r;
    int trial, q, checked;
    (void)state;
    mvg_rng_seed(&r, 22);
    for (q = 0; q < (int)(sizeof ns / sizeof ns[0]); q++) {
        for (trial = checked = 0; trial < 20; trial++) {
            scene(&r, ns[q], MVG_R(1e-3), P0, X, x);
            checked += check_against_full(ns[q], X, x) < MVG_R(0.1);
        }
        print_message("n = %d: %d of 20 cameras determined at this precision, compared\n",
                      ns[q], checked);
        assert_true(checked >= 15);
    }
}

/* exact projections: P is the camera (unit, the sign convention) */
static void test_resect_exact(void **state)
{
    static mvg_real X[4 * MAXN], x[2 * MAXN];
    mvg_real P0[12], P[12], nn = 0, big = 0, ratio, tol;
    tu_arena t;
    mvg_rng r;
    int k, q;
    (void)state;
    mvg_rng_seed(&r, 7);
    for (q = 0; q < 10; q++) {
        scene(&r, 30, 0, P0, X, x);
        nn = 0;
        big = 0;
        for (k = 0; k < 12; k++) {
            nn += P0[k] * P0[k];
            if (MVG_M(fabs)(P0[k]) > MVG_M(fabs)(big)) big = P0[k];
        }
        nn = MVG_M(sqrt)(nn);
        for (k = 0; k < 12; k++) P0[k] = (big < 0 ? -P0[k] : P0[k]) / nn;
        tol = check_against_full(30, X, x);
        assert_true(tol < MVG_R(0.1));
        tu_arena_open(&t, mvg__resect_h_workspace(30));
        assert_ok(mvg__resect_h(30, X, x, P, &ratio, &t.a));
        tu_arena_close(&t, 0);
        assert_true(max_abs_diff(12, P, P0) <= tol);
        assert_true(ratio < MVG_R(1e-3));
    }
}

/* points on a plane: the camera is not determined (the null space has
 * dimension > 1), the ratio says so as the whole system's does */
static void test_resect_coplanar(void **state)
{
    static mvg_real X[4 * MAXN], x[2 * MAXN], A[24 * MAXN];
    mvg_real P0[12], P[12], Pf[12], ratio, rf;
    tu_arena t;
    mvg_rng r;
    int i, q;
    (void)state;
    mvg_rng_seed(&r, 3);
    for (q = 0; q < 10; q++) {
        scene(&r, 40, 0, P0, X, x);
        for (i = 0; i < 40; i++) {            /* onto the plane X_3 = 0, re-projected */
            mvg_real y[3];
            int k;
            X[4 * i + 2] = 0;
            for (k = 0; k < 3; k++)
                y[k] = P0[4 * k] * X[4 * i] + P0[4 * k + 1] * X[4 * i + 1] +
                       P0[4 * k + 3] * X[4 * i + 3];
            x[2 * i] = y[0] / y[2];
            x[2 * i + 1] = y[1] / y[2];
        }
        full_system(40, X, x, A);
        tu_arena_open(&t, 1u << 20);
        assert_ok(mvg__resect_h(40, X, x, P, &ratio, &t.a));
        assert_ok(mvg_null_vector(80, 12, A, 12, Pf, NULL, &rf, &t.a));
        tu_arena_close(&t, 0);
        assert_true(rf >= MVG_R(0.5));
        assert_true(ratio >= MVG_R(0.5));
    }
}

static void test_resect_nan(void **state)
{
    static mvg_real X[4 * MAXN], x[2 * MAXN];
    mvg_real P0[12], P[12], ratio;
    tu_arena t;
    mvg_rng r;
    int k;
    (void)state;
    mvg_rng_seed(&r, 5);
    scene(&r, 20, MVG_R(1e-3), P0, X, x);
    tu_arena_open(&t, mvg__resect_h_workspace(20));
    for (k = 0; k < 12; k++) P[k] = 7;
    x[13] = (mvg_real)NAN;
    assert_status(mvg__resect_h(20, X, x, P, &ratio, &t.a), MVG_EINVAL);
    x[13] = 0;
    X[9] = (mvg_real)INFINITY;
    assert_status(mvg__resect_h(20, X, x, P, &ratio, &t.a), MVG_EINVAL);
    for (k = 0; k < 12; k++) assert_true(P[k] == 7);
    tu_arena_close(&t, 0);
}

/* the size query is enough, one byte less is MVG_ENOMEM with P untouched */
static void test_resect_workspace(void **state)
{
    static mvg_real X[4 * MAXN], x[2 * MAXN];
    const int ns[] = {6, 7, 50};
    mvg_real P0[12], P[12], ratio;
    tu_arena t;
    mvg_rng r;
    int q, k;
    (void)state;
    mvg_rng_seed(&r, 11);
    for (q = 0; q < 3; q++) {
        size_t w = mvg__resect_h_workspace(ns[q]);
        scene(&r, ns[q], MVG_R(1e-3), P0, X, x);
        assert_true(w > 0);
        tu_arena_open(&t, w);
        assert_ok(mvg__resect_h(ns[q], X, x, P, &ratio, &t.a));
        tu_arena_close(&t, 0);
        tu_arena_open(&t, w - 1);
        for (k = 0; k < 12; k++) P[k] = 7;
        assert_status(mvg__resect_h(ns[q], X, x, P, &ratio, &t.a), MVG_ENOMEM);
        for (k = 0; k < 12; k++) assert_true(P[k] == 7);
        tu_arena_close(&t, 0);
    }
    assert_true(mvg__resect_h_workspace(-1) == 0);
}

/* no points: the wide system's answer (ambiguous, ratio 1) */
static void test_resect_empty(void **state)
{
    mvg_real P[12], ratio = 0, dummy[4] = {0, 0, 0, 1};
    tu_arena t;
    (void)state;
    tu_arena_open(&t, mvg__resect_h_workspace(0));
    assert_ok(mvg__resect_h(0, dummy, dummy, P, &ratio, &t.a));
    assert_true(ratio == 1);
    tu_arena_close(&t, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resect_matches_full),
        cmocka_unit_test(test_resect_exact),
        cmocka_unit_test(test_resect_coplanar),
        cmocka_unit_test(test_resect_nan),
        cmocka_unit_test(test_resect_workspace),
        cmocka_unit_test(test_resect_empty),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

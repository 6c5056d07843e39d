/* tests/test_horn.c - absolute orientation with scale (Horn 1987). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/horn.h"
#include "mvg/mat3.h"

#define NP 30

static void make_pair(mvg_rng *r, mvg_real *A, mvg_real *B, mvg_real R[9], mvg_real t[3],
                      mvg_real s, mvg_real noise)
{
    int i, k;
    tu_random_rotation(r, R);
    for (k = 0; k < 3; k++) t[k] = mvg_rng_range(r, -10, 10);
    for (i = 0; i < 3 * NP; i++) A[i] = mvg_rng_range(r, -2, 2);
    for (i = 0; i < NP; i++) {
        mvg_mul3v(R, A + 3 * i, B + 3 * i);
        for (k = 0; k < 3; k++) B[3 * i + k] = s * B[3 * i + k] + t[k] + noise * mvg_rng_gauss(r);
    }
}

static void test_horn_exact(void **state)
{
    mvg_rng r;
    mvg_real A[3 * NP], B[3 * NP], R[9], t[3], R2[9], t2[3], s2, rms;
    tu_arena ta;
    int trial, k;
    (void)state;
    mvg_rng_seed(&r, 51);
    tu_arena_open(&ta, mvg_horn_workspace());
    for (trial = 0; trial < 30; trial++) {
        mvg_real s = mvg_rng_range(&r, (mvg_real)0.1, 10);
        make_pair(&r, A, B, R, t, s, 0);
        assert_ok(mvg_horn_align(NP, A, 3, B, 3, MVG_HORN_SCALE, R2, t2, &s2, &rms, &ta.a));
        assert_le(tu_max_diff(3, 3, R, 3, R2, 3), TOL(200));
        for (k = 0; k < 3; k++) assert_near(t2[k], t[k], TOL(2000) * (1 + s));
        assert_near(s2, s, TOL(200) * s);
        assert_le(rms, TOL(1000) * (1 + s));
        /* without scale on a rigid pair */
        make_pair(&r, A, B, R, t, 1, 0);
        assert_ok(mvg_horn_align(NP, A, 3, B, 3, 0, R2, t2, &s2, &rms, &ta.a));
        assert_true(s2 == 1);
        assert_le(tu_max_diff(3, 3, R, 3, R2, 3), TOL(200));
        /* mirrored target: REFLECT finds det -1 with zero residual */
        for (k = 0; k < NP; k++) B[3 * k] = -B[3 * k];
        assert_ok(mvg_horn_align(NP, A, 3, B, 3, MVG_HORN_SCALE | MVG_HORN_REFLECT, R2, t2,
                                 &s2, &rms, &ta.a));
        assert_near(mvg_det3(R2), -1, TOL(64));
        assert_le(rms, TOL(1000));
        assert_near(s2, 1, TOL(200));
        assert_ok(mvg_horn_align(NP, A, 3, B, 3, MVG_HORN_SCALE, R2, t2, &s2, &rms, &ta.a));
        assert_true(rms > 0.1);      /* a proper rotation cannot fit a mirror */
    }
    tu_arena_close(&ta, 0);
}

static void test_horn_noisy_rms(void **state)
{
    mvg_rng r;
    mvg_real A[3 * NP], B[3 * NP], R[9], t[3], R2[9], t2[3], s2, rms, rms2, rmst;
    tu_arena ta;
    (void)state;
    mvg_rng_seed(&r, 52);
    tu_arena_open(&ta, mvg_horn_workspace());
    make_pair(&r, A, B, R, t, 2, (mvg_real)0.01);
    assert_ok(mvg_horn_align(NP, A, 3, B, 3, MVG_HORN_SCALE, R2, t2, &s2, &rms, &ta.a));
    assert_ok(mvg_horn_rms(NP, A, 3, B, 3, R2, t2, s2, &rms2));
    assert_near(rms, rms2, TOL(100));
    assert_ok(mvg_horn_rms(NP, A, 3, B, 3, R, t, 2, &rmst));
    assert_true(rms <= rmst);                       /* least squares */
    assert_true(rms > 0.005 && rms < 0.02);        /* ~ noise level */
    /* perturbing the optimum increases the RMS */
    assert_ok(mvg_horn_rms(NP, A, 3, B, 3, R2, t2, s2 * (mvg_real)1.001, &rms2));
    assert_true(rms2 > rms);
    tu_arena_close(&ta, 0);
}

static void test_horn_degenerate(void **state)
{
    mvg_real A[3 * NP], B[3 * NP], R[9] = {42}, s, rms;
    tu_arena ta;
    int i;
    (void)state;
    tu_arena_open(&ta, mvg_horn_workspace());
    for (i = 0; i < NP; i++) {     /* collinear */
        A[3 * i] = (mvg_real)i; A[3 * i + 1] = (mvg_real)(2 * i); A[3 * i + 2] = (mvg_real)(-i);
        B[3 * i] = (mvg_real)(-i); B[3 * i + 1] = (mvg_real)i; B[3 * i + 2] = (mvg_real)(3 * i);
    }
    assert_status(mvg_horn_align(NP, A, 3, B, 3, MVG_HORN_SCALE, R, NULL, &s, &rms, &ta.a), MVG_EDEGENERATE);
    assert_status(mvg_horn_align(2, A, 3, B, 3, 0, R, NULL, &s, &rms, &ta.a), MVG_EDEGENERATE);
    for (i = 0; i < 3 * NP; i++) A[i] = 1;    /* coincident */
    assert_status(mvg_horn_align(NP, A, 3, B, 3, 0, R, NULL, &s, &rms, &ta.a), MVG_EDEGENERATE);
    assert_true(R[0] == 42);
    assert_status(mvg_horn_align(NP, A, 3, B, 3, 8, R, NULL, &s, &rms, &ta.a), MVG_EINVAL);
    B[2] = NAN;
    assert_status(mvg_horn_align(NP, A, 3, B, 3, 0, R, NULL, &s, &rms, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    tu_arena_open(&ta, 0);
    for (i = 0; i < NP; i++) { A[3 * i] = (mvg_real)i; A[3 * i + 1] = (mvg_real)(i * i % 7); A[3 * i + 2] = (mvg_real)(i % 3); }
    assert_status(mvg_horn_align(NP, A, 3, A, 3, 0, R, NULL, &s, &rms, &ta.a), MVG_ENOMEM);
    assert_true(R[0] == 42);
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_horn_exact),
        cmocka_unit_test(test_horn_noisy_rms),
        cmocka_unit_test(test_horn_degenerate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

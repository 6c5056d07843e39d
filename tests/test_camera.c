/* tests/test_camera.c - K, compose/decompose, centre, projection, depth. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/camera.h"
#include "mvg/rotation.h"

static void test_k_params(void **state)
{
    mvg_real K[9], p[5];
    (void)state;
    assert_ok(mvg_camera_k_kanatani(700, (mvg_real)1.1, (mvg_real)0.05, 320, 240, K));
    assert_near(K[0], 770, TOL(4000));
    assert_near(K[1], 770 * tan(0.05), TOL(4000));
    assert_near(K[4], 700, 0);
    assert_ok(mvg_camera_k_kanatani_params(K, p));
    assert_near(p[0], 700, TOL(4000));
    assert_near(p[1], 1.1, TOL(16));
    assert_near(p[2], 0.05, TOL(64));
    assert_near(p[3], 320, 0);
    assert_near(p[4], 240, 0);
    assert_status(mvg_camera_k_kanatani(0, 1, 0, 0, 0, K), MVG_EINVAL);
    assert_status(mvg_camera_k_kanatani(1, 1, 2, 0, 0, K), MVG_EINVAL);  /* |theta| > pi/2 */
    assert_status(mvg_camera_k_kanatani(NAN, 1, 0, 0, 0, K), MVG_EINVAL);
    assert_ok(mvg_camera_k_hartley(900, 800, -5, 300, 200, K));
    assert_true(K[0] == 900 && K[1] == -5 && K[2] == 300 && K[4] == 800 && K[5] == 200 &&
                K[8] == 1 && K[3] == 0 && K[6] == 0 && K[7] == 0);
    assert_status(mvg_camera_k_hartley(900, 0, 0, 0, 0, K), MVG_EINVAL);
    K[3] = 1;
    assert_status(mvg_camera_k_kanatani_params(K, p), MVG_EINVAL);   /* not triangular */
}

/* compose o decompose = identity, for P of either sign and any scale */
static void test_compose_decompose(void **state)
{
    mvg_rng r;
    tu_arena ta;
    int trial;
    (void)state;
    mvg_rng_seed(&r, 11);
    tu_arena_open(&ta, mvg_camera_decompose_workspace());
    for (trial = 0; trial < 50; trial++) {
        mvg_real K[9], R[9], t[3], P[12], K2[9], R2[9], t2[3], C[3], Ch[4], sc, P2[12];
        mvg_real lam = mvg_rng_range(&r, (mvg_real)0.01, 100) * (trial & 1 ? -1 : 1);
        int i;
        tu_random_rotation(&r, R);
        for (i = 0; i < 3; i++) t[i] = mvg_rng_range(&r, -5, 5);
        assert_ok(mvg_camera_k_hartley(mvg_rng_range(&r, 300, 2000), mvg_rng_range(&r, 300, 2000),
                                       mvg_rng_range(&r, -20, 20), mvg_rng_range(&r, 0, 640),
                                       mvg_rng_range(&r, 0, 480), K));
        assert_ok(mvg_camera_compose(K, R, t, P));
        for (i = 0; i < 12; i++) P[i] *= lam;
        assert_ok(mvg_camera_decompose(P, K2, R2, t2, C, &sc, &ta.a));
        for (i = 0; i < 9; i++) assert_near(K2[i], K[i], TOL(4000) * fabs((double)K[0]));
        assert_true(K2[3] == 0 && K2[6] == 0 && K2[7] == 0 && K2[8] == 1);
        assert_le(tu_max_diff(3, 3, R2, 3, R, 3), TOL(2000));
        assert_le(tu_max_diff(1, 3, t2, 3, t, 3), TOL(20000));
        assert_near(sc, lam, TOL(2000) * fabs((double)lam));
        /* centre: C = -R^T t and P (C, 1) = 0 */
        assert_ok(mvg_camera_centre(P, Ch));
        for (i = 0; i < 3; i++) {
            assert_near(C[i], -(R[i] * t[0] + R[3 + i] * t[1] + R[6 + i] * t[2]), TOL(20000));
            assert_near(Ch[i] / Ch[3], C[i], TOL(20000));
        }
        /* recompose */
        assert_ok(mvg_camera_compose(K2, R2, t2, P2));
        for (i = 0; i < 12; i++) P2[i] *= sc;
        assert_le(tu_prop_err(P, P2, 12), TOL(2000));
    }
    tu_arena_close(&ta, 0);
}

static void test_decompose_degenerate(void **state)
{
    mvg_real P[12] = {1, 0, 0, 1, 0, 1, 0, 2, 1, 1, 0, 3};   /* M singular */
    mvg_real K[9], R[9], t[3], C[3], sc, Ch[4];
    mvg_real Pr2[12] = {1, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0}; /* rank 1 */
    tu_arena ta;
    size_t need = mvg_camera_decompose_workspace(), b;
    (void)state;
    tu_arena_open(&ta, need);
    assert_status(mvg_camera_decompose(P, K, R, t, C, &sc, &ta.a), MVG_EDEGENERATE);
    assert_status(mvg_camera_centre(Pr2, Ch), MVG_EDEGENERATE);
    P[5] = NAN;
    assert_status(mvg_camera_decompose(P, K, R, t, C, &sc, &ta.a), MVG_EINVAL);
    assert_status(mvg_camera_decompose(P, K, R, t, C, &sc, NULL), MVG_EINVAL);
    assert_status(mvg_camera_centre(P, Ch), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    /* too small an arena: MVG_ENOMEM, outputs untouched */
    for (b = 0; b < need; b += (need > 64 ? need / 16 : 1)) {
        mvg_real Pg[12] = {800, 0, 320, 10, 0, 800, 240, 20, 0, 0, 1, 5};
        mvg_real Kg[9] = {7, 7, 7, 7, 7, 7, 7, 7, 7};
        mvg_status st;
        tu_arena_open(&ta, b);
        st = mvg_camera_decompose(Pg, Kg, NULL, NULL, NULL, NULL, &ta.a);
        /* the query includes worst-case alignment padding, so a short
         * arena may still suffice; when it does not, nothing is written */
        if (b == 0 || st != MVG_OK) {
            assert_status(st, MVG_ENOMEM);
            assert_true(Kg[0] == 7 && Kg[8] == 7);
        } else {
            assert_near(Kg[0], 800, TOL(1e4));
        }
        tu_arena_close(&ta, 0);
    }
}

static void test_project_depth(void **state)
{
    mvg_rng r;
    mvg_real K[9], R[9], t[3], P[12], X[30], x[20], d[10], Xh[4], dep, C[3];
    int i, k;
    (void)state;
    mvg_rng_seed(&r, 5);
    C[0] = 1; C[1] = -4; C[2] = 2;
    tu_look_at(C, (mvg_real)0.3, R, t);
    assert_ok(mvg_camera_k_hartley(800, 780, 2, 320, 240, K));
    assert_ok(mvg_camera_compose(K, R, t, P));
    for (i = 0; i < 30; i++) X[i] = mvg_rng_range(&r, -1, 1);
    assert_ok(mvg_camera_project(P, 10, X, 3, x, 2, d));
    for (i = 0; i < 10; i++) {
        mvg_real Xc[3], u;
        for (k = 0; k < 3; k++)
            Xc[k] = R[3 * k] * X[3 * i] + R[3 * k + 1] * X[3 * i + 1] + R[3 * k + 2] * X[3 * i + 2] + t[k];
        /* Kanatani (17): lambda = camera-frame depth since K33 = 1 */
        assert_near(d[i], Xc[2], TOL(64) * 10);
        u = (K[0] * Xc[0] + K[1] * Xc[1]) / Xc[2] + K[2];
        assert_near(x[2 * i], u, TOL(4000) * 10);
        Xh[0] = X[3 * i]; Xh[1] = X[3 * i + 1]; Xh[2] = X[3 * i + 2]; Xh[3] = 1;
        assert_ok(mvg_camera_depth(P, Xh, &dep));
        assert_near(dep, Xc[2], TOL(64) * 10);
        /* invariant to the signs/scales of P and X */
        for (k = 0; k < 4; k++) Xh[k] *= -3;
        {
            mvg_real Pm[12];
            for (k = 0; k < 12; k++) Pm[k] = -2 * P[k];
            assert_ok(mvg_camera_depth(Pm, Xh, &dep));
        }
        assert_near(dep, Xc[2], TOL(64) * 10);
    }
    /* behind the camera: negative depth */
    Xh[0] = 2 * C[0]; Xh[1] = 2 * C[1]; Xh[2] = 2 * C[2]; Xh[3] = 1;
    assert_ok(mvg_camera_depth(P, Xh, &dep));
    assert_true(dep < 0);
    Xh[3] = 0;
    assert_status(mvg_camera_depth(P, Xh, &dep), MVG_EDEGENERATE);
    /* a point on the principal plane: nothing written */
    X[3] = C[0] + R[0]; X[4] = C[1] + R[1]; X[5] = C[2] + R[2];   /* centre + camera x-axis */
    x[0] = 99;
    assert_status(mvg_camera_project(P, 2, X, 3, x, 2, d), MVG_EDEGENERATE);
    assert_true(x[0] == 99);
    assert_status(mvg_camera_project(P, -1, X, 3, x, 2, d), MVG_EINVAL);
    assert_status(mvg_camera_project(P, 2, X, 2, x, 2, d), MVG_EINVAL);
    assert_ok(mvg_camera_project(P, 0, NULL, 3, NULL, 2, NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_k_params),
        cmocka_unit_test(test_compose_decompose),
        cmocka_unit_test(test_decompose_degenerate),
        cmocka_unit_test(test_project_depth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_resection.c - normalized DLT resection and refinement. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/resection.h"
#include "mvg/camera.h"

#define NP 50

static double reproj_rms(const mvg_real P[12], int n, const mvg_real *X, const mvg_real *x)
{
    mvg_real y[2 * NP];
    double acc = 0;
    int i;
    assert_ok(mvg_camera_project(P, n, X, 3, y, 2, NULL));
    for (i = 0; i < 2 * n; i++) acc += (double)(y[i] - x[i]) * (y[i] - x[i]);
    return sqrt(acc / n);
}

static void test_resection_exact(void **state)
{
    mvg_rng r;
    mvg_real P[12], X[3 * NP], x[2 * NP], Q[12], dep[NP];
    tu_arena ta;
    int trial, i;
    (void)state;
    mvg_rng_seed(&r, 41);
    tu_arena_open(&ta, mvg_resection_dlt_workspace(NP));
    for (trial = 0; trial < 20; trial++) {
        int n = trial < 5 ? 6 : NP;
        tu_scene(&r, 1, NP, 4, 0, P, X, x, NULL, NULL, NULL);
        assert_ok(mvg_resection_dlt(n, X, 3, x, 2, Q, &ta.a));
        assert_le(tu_prop_err(P, Q, 12), TOL(n == 6 ? 2e5 : 2e4));
        /* sign: points in front */
        assert_ok(mvg_camera_project(Q, NP, X, 3, x, 2, dep));
        for (i = 0; i < NP; i++) assert_true(dep[i] > 0);
    }
    tu_arena_close(&ta, 0);
}

static void test_resection_noisy_refine(void **state)
{
    mvg_rng r;
    mvg_real P[12], X[3 * NP], x[2 * NP], Q[12], Q0[12];
    mvg_refine_report rep;
    tu_arena ta, tr;
    int trial;
    (void)state;
    mvg_rng_seed(&r, 42);
    tu_arena_open(&ta, mvg_resection_dlt_workspace(NP));
    tu_arena_open(&tr, mvg_resection_refine_workspace());
    for (trial = 0; trial < 10; trial++) {
        double e0, e1, et;
        tu_scene(&r, 1, NP, 4, 1, P, X, x, NULL, NULL, NULL);
        assert_ok(mvg_resection_dlt(NP, X, 3, x, 2, Q, &ta.a));
        memcpy(Q0, Q, sizeof Q);
        e0 = reproj_rms(Q, NP, X, x);
        assert_ok(mvg_resection_refine(NP, X, 3, x, 2, Q, NULL, &rep, &tr.a));
        e1 = reproj_rms(Q, NP, X, x);
        et = reproj_rms(P, NP, X, x);
        /* reported cost is the pixel reprojection error */
        assert_near(rep.final_cost, e1 * e1 * NP, TOL(1e3) * e1 * e1 * NP);
        assert_near(rep.initial_cost, e0 * e0 * NP, TOL(1e3) * e0 * e0 * NP);
        assert_true(e1 <= e0 * (1 + TOL(1e3)));   /* rounding of the de-normalization */
        assert_true(e1 <= et * (1 + TOL(1e3)));   /* ML fit beats the true camera */
        assert_true(tu_prop_err(Q, Q0, 12) < 0.05);
        {   /* keeps unit norm and sign */
            double n = 0, dot = 0; int i;
            for (i = 0; i < 12; i++) { n += (double)Q[i] * Q[i]; dot += (double)Q[i] * Q0[i]; }
            assert_near(n, 1, TOL(64));
            assert_true(dot > 0);
        }
    }
    tu_arena_close(&tr, 0);
    tu_arena_close(&ta, 0);
    /* short arena: MVG_ENOMEM, P untouched */
    tu_arena_open(&tr, mvg_resection_refine_workspace() / 2);
    memcpy(Q0, Q, sizeof Q);
    assert_status(mvg_resection_refine(NP, X, 3, x, 2, Q, NULL, &rep, &tr.a), MVG_ENOMEM);
    assert_true(memcmp(Q0, Q, sizeof Q) == 0);
    tu_arena_close(&tr, 0);
}

static void test_resection_degenerate(void **state)
{
    mvg_rng r;
    mvg_real P[12], X[3 * NP], x[2 * NP], Q[12] = {42};
    tu_arena ta;
    size_t need = mvg_resection_dlt_workspace(NP), b;
    int i;
    (void)state;
    mvg_rng_seed(&r, 43);
    tu_scene(&r, 1, NP, 4, 0, P, X, x, NULL, NULL, NULL);
    tu_arena_open(&ta, need);
    assert_status(mvg_resection_dlt(5, X, 3, x, 2, Q, &ta.a), MVG_EDEGENERATE);
    assert_status(mvg_resection_refine(5, X, 3, x, 2, P, NULL, NULL, &ta.a), MVG_EDEGENERATE);
    /* coplanar world points (z = 0.3 x - 0.2 y + 0.1) */
    {
        mvg_real Xp[3 * NP], xp[2 * NP];
        for (i = 0; i < NP; i++) {
            Xp[3 * i] = X[3 * i]; Xp[3 * i + 1] = X[3 * i + 1];
            Xp[3 * i + 2] = (mvg_real)0.3 * X[3 * i] - (mvg_real)0.2 * X[3 * i + 1] + (mvg_real)0.1;
        }
        assert_ok(mvg_camera_project(P, NP, Xp, 3, xp, 2, NULL));
        assert_status(mvg_resection_dlt(NP, Xp, 3, xp, 2, Q, &ta.a), MVG_EDEGENERATE);
    }
    /* collinear image points (all points on one line through the centre's plane) */
    {
        mvg_real xc[2 * NP];
        for (i = 0; i < NP; i++) { xc[2 * i] = (mvg_real)i; xc[2 * i + 1] = (mvg_real)(3 * i + 1); }
        assert_status(mvg_resection_dlt(NP, X, 3, xc, 2, Q, &ta.a), MVG_EDEGENERATE);
    }
    assert_true(Q[0] == 42);
    X[4] = INFINITY;
    assert_status(mvg_resection_dlt(NP, X, 3, x, 2, Q, &ta.a), MVG_EINVAL);
    assert_status(mvg_resection_refine(NP, X, 3, x, 2, P, NULL, NULL, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    tu_scene(&r, 1, NP, 4, 0, P, X, x, NULL, NULL, NULL);
    for (b = 0; b < need; b += 211) {
        mvg_status st;
        tu_arena_open(&ta, b);
        st = mvg_resection_dlt(NP, X, 3, x, 2, Q, &ta.a);
        if (b == 0 || st != MVG_OK) {
            assert_status(st, MVG_ENOMEM);
            assert_true(Q[0] == 42);
        }
        tu_arena_close(&ta, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resection_exact),
        cmocka_unit_test(test_resection_noisy_refine),
        cmocka_unit_test(test_resection_degenerate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

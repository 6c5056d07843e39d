/* tests/test_triangulate.c - DLT triangulation, refinement, cheirality. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/triangulate.h"
#include "mvg/camera.h"

#define NV 6
#define NP 40

/* observations of point j in all views: xo (NV x 2) */
static void gather(const mvg_real *x, int j, mvg_real *xo)
{
    int v;
    for (v = 0; v < NV; v++) {
        xo[2 * v] = x[(size_t)2 * NP * v + 2 * j];
        xo[2 * v + 1] = x[(size_t)2 * NP * v + 2 * j + 1];
    }
}

static void test_dlt_exact(void **state)
{
    mvg_rng r;
    mvg_real P[12 * NV], X[3 * NP], x[2 * NP * NV], xo[2 * NV], Y[3];
    unsigned char vis[NV];
    tu_arena ta;
    int j, k, v;
    (void)state;
    mvg_rng_seed(&r, 31);
    tu_scene(&r, NV, NP, 5, 0, P, X, x, NULL, NULL, NULL);
    tu_arena_open(&ta, mvg_triangulate_dlt_workspace(NV));
    for (j = 0; j < NP; j++) {
        gather(x, j, xo);
        assert_ok(mvg_triangulate_dlt(NV, P, xo, 2, NULL, Y, &ta.a));
        for (k = 0; k < 3; k++) assert_near(Y[k], X[3 * j + k], TOL(2e3));
        /* any subset of >= 2 views; hidden rows may hold NaN */
        for (v = 0; v < NV; v++) vis[v] = (unsigned char)((j + v) % 3 == 0 || v == j % NV);
        for (v = 0; v < NV; v++) if (!vis[v]) xo[2 * v] = NAN;
        {
            int c = 0;
            for (v = 0; v < NV; v++) c += vis[v];
            if (c < 2) vis[(j + 1) % NV] = 1, gather(x, j, xo);
        }
        assert_ok(mvg_triangulate_dlt(NV, P, xo, 2, vis, Y, &ta.a));
        for (k = 0; k < 3; k++) assert_near(Y[k], X[3 * j + k], TOL(4e3));
    }
    tu_arena_close(&ta, 0);
}

static void test_dlt_degenerate(void **state)
{
    mvg_rng r;
    mvg_real P[12 * NV], X[3 * NP], x[2 * NP * NV], xo[2 * NV], Y[3] = {7, 7, 7}, Pc[24];
    unsigned char vis[NV] = {1, 0, 0, 0, 0, 0};
    tu_arena ta;
    size_t need = mvg_triangulate_dlt_workspace(NV), b;
    int k;
    (void)state;
    mvg_rng_seed(&r, 32);
    tu_scene(&r, NV, NP, 5, 0, P, X, x, NULL, NULL, NULL);
    gather(x, 0, xo);
    tu_arena_open(&ta, need);
    assert_status(mvg_triangulate_dlt(NV, P, xo, 2, vis, Y, &ta.a), MVG_EDEGENERATE);  /* 1 view */
    assert_status(mvg_triangulate_dlt(0, P, xo, 2, NULL, Y, &ta.a), MVG_EDEGENERATE);
    /* two cameras with one centre (pure rotation) */
    for (k = 0; k < 12; k++) Pc[k] = P[k];
    {
        mvg_real K[9], R[9], t[3], C[3], R2[9], t2[3], sc;
        assert_ok(mvg_camera_decompose(P, K, R, t, C, &sc, &ta.a));
        tu_look_at(C, (mvg_real)0.2, R2, t2);
        assert_ok(mvg_camera_compose(K, R2, t2, Pc + 12));
    }
    assert_status(mvg_triangulate_dlt(2, Pc, xo, 2, NULL, Y, &ta.a), MVG_EDEGENERATE);
    xo[3] = NAN;
    assert_status(mvg_triangulate_dlt(NV, P, xo, 2, NULL, Y, &ta.a), MVG_EINVAL);
    assert_status(mvg_triangulate_dlt(NV, P, xo, 1, NULL, Y, &ta.a), MVG_EINVAL);
    assert_true(Y[0] == 7);
    tu_arena_close(&ta, 0);
    gather(x, 0, xo);
    for (b = 0; b < need; b += 16) {
        mvg_status st;
        tu_arena_open(&ta, b);
        st = mvg_triangulate_dlt(NV, P, xo, 2, NULL, Y, &ta.a);
        if (b == 0 || st != MVG_OK) {
            assert_status(st, MVG_ENOMEM);
            assert_true(Y[0] == 7);
        }
        tu_arena_close(&ta, 0);
    }
}

static int stop_now(void *u, int it, mvg_real c) { (void)u; (void)it; (void)c; return 1; }

static void test_refine_cheirality(void **state)
{
    mvg_rng r;
    mvg_real P[12 * NV], X[3 * NP], x[2 * NP * NV], xo[2 * NV], Y[3], Z[3], d[NV];
    mvg_refine_report rep;
    mvg_refine_options o;
    tu_arena ta;
    double e_dlt = 0, e_ref = 0;
    int j, k, nf;
    (void)state;
    mvg_rng_seed(&r, 33);
    tu_scene(&r, NV, NP, 5, (mvg_real)0.5, P, X, x, NULL, NULL, NULL);
    tu_arena_open(&ta, mvg_triangulate_dlt_workspace(NV));
    for (j = 0; j < NP; j++) {
        gather(x, j, xo);
        assert_ok(mvg_triangulate_dlt(NV, P, xo, 2, NULL, Y, &ta.a));
        memcpy(Z, Y, sizeof Z);
        assert_ok(mvg_triangulate_refine(NV, P, xo, 2, NULL, Z, NULL, &rep));
        assert_true(rep.final_cost <= rep.initial_cost);
        assert_true(rep.termination != MVG_REFINE_MAX_ITER);
        /* at the optimum the gradient vanishes: a second run cannot improve */
        {
            mvg_real W[3];
            mvg_refine_report rep2;
            memcpy(W, Z, sizeof W);
            assert_ok(mvg_triangulate_refine(NV, P, xo, 2, NULL, W, NULL, &rep2));
            assert_le(rep2.initial_cost - rep2.final_cost, TOL(1e4) * rep2.initial_cost);
        }
        for (k = 0; k < 3; k++) {
            e_dlt += (double)(Y[k] - X[3 * j + k]) * (Y[k] - X[3 * j + k]);
            e_ref += (double)(Z[k] - X[3 * j + k]) * (Z[k] - X[3 * j + k]);
        }
        assert_ok(mvg_triangulate_depths(NV, P, Z, NULL, d, &nf));
        assert_int_equal(nf, NV);
    }
    /* the ML point is at least as close to the truth on average */
    assert_le(e_ref, e_dlt * 1.05);
    /* a point behind all cameras: negative depth everywhere */
    Z[0] = Z[1] = Z[2] = 0;
    {
        mvg_real C[3], K[9], R[9], t[3], sc;
        assert_ok(mvg_camera_decompose(P, K, R, t, C, &sc, &ta.a));
        for (k = 0; k < 3; k++) Z[k] = 3 * C[k];       /* behind camera 0 */
    }
    {
        unsigned char vis[NV] = {1, 0, 0, 0, 0, 0};
        assert_ok(mvg_triangulate_depths(NV, P, Z, vis, d, &nf));
        assert_int_equal(nf, 0);
        assert_true(d[0] < 0 && d[1] == 0);
    }
    /* user stop returns ECALLBACK with the best point so far */
    gather(x, 0, xo);
    assert_ok(mvg_triangulate_dlt(NV, P, xo, 2, NULL, Y, &ta.a));
    Y[0] += (mvg_real)0.05;
    mvg_refine_options_default(&o);
    o.progress = stop_now;
    assert_status(mvg_triangulate_refine(NV, P, xo, 2, NULL, Y, &o, &rep), MVG_ECALLBACK);
    assert_int_equal(rep.termination, MVG_REFINE_USER_STOP);
    assert_true(rep.final_cost < rep.initial_cost);
    o.max_iter = -1;
    assert_status(mvg_triangulate_refine(NV, P, xo, 2, NULL, Y, &o, &rep), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dlt_exact),
        cmocka_unit_test(test_dlt_degenerate),
        cmocka_unit_test(test_refine_cheirality),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

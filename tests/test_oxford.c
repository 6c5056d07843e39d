/* tests/test_oxford.c - the geom layer on the Oxford VGG model house:
 * reprojection RMS of the given model, F from matches vs F from cameras,
 * resection of every view, triangulation from the given cameras.
 * Skips (saying so) without the data. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/oxford.h"
#include "support/geomtest.h"
#include "mvg/camera.h"
#include "mvg/fundamental.h"
#include "mvg/resection.h"
#include "mvg/triangulate.h"

static tu_oxford H;
static int have;

static int setup(void **state)
{
    char buf[512];
    const char *d = tu_data_dir("oxford-house", buf, sizeof buf);
    (void)state;
    have = d && tu_oxford_load(d, &H) == 0;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    if (have) tu_oxford_free(&H);
    return 0;
}

#define SKIP_IF_NO_DATA() do { if (!have) { printf("[  SKIP    ] no Oxford house data\n"); return; } } while (0)

/* RMS reprojection error (px) of P over the points seen in view v; the
 * number of points to *count. */
static double view_rms(const mvg_real P[12], int v, double *count)
{
    double acc = 0;
    int j, n = 0;
    for (j = 0; j < H.np; j++) {
        mvg_real y[2];
        const mvg_real *xo = H.x + 2 * (j * H.nv + v);
        if (!H.vis[j * H.nv + v]) continue;
        assert_ok(mvg_camera_project(P, 1, H.X + 3 * j, 3, y, 2, NULL));
        acc += (double)(y[0] - xo[0]) * (y[0] - xo[0]) + (double)(y[1] - xo[1]) * (y[1] - xo[1]);
        n++;
    }
    *count = n;
    return sqrt(acc / n);
}

static void test_model_reprojection(void **state)
{
    double acc = 0, cnt = 0, c;
    int v;
    (void)state;
    SKIP_IF_NO_DATA();
    assert_int_equal(H.nv, 10);
    assert_int_equal(H.np, 672);
    for (v = 0; v < H.nv; v++) {
        double r = view_rms(H.P + 12 * v, v, &c);
        acc += r * r * c;
        cnt += c;
    }
    printf("oxford: given model reprojection RMS %.4f px over %.0f observations\n",
           sqrt(acc / cnt), cnt);
    assert_int_equal((int)cnt, 2846);
    assert_le(sqrt(acc / cnt), 1.0);
}

static void test_fundamental_pairs(void **state)
{
    enum { MAXM = 672 };
    mvg_real *x1 = malloc(sizeof(mvg_real) * 2 * MAXM), *x2 = malloc(sizeof(mvg_real) * 2 * MAXM);
    mvg_real *p1 = malloc(sizeof(mvg_real) * 2 * MAXM), *p2 = malloc(sizeof(mvg_real) * 2 * MAXM);
    mvg_real *d = malloc(sizeof(mvg_real) * MAXM);
    tu_arena ta;
    double worst_cam = 0, worst_fit = 0;
    int v, j;
    (void)state;
    SKIP_IF_NO_DATA();
    tu_arena_open(&ta, mvg_fundamental_ransac_workspace(MAXM));
    for (v = 0; v + 1 < H.nv; v++) {
        mvg_real Fm[9], Fc[9], Fr[9];
        mvg_ransac_options o;
        mvg_ransac_report rep;
        double s_m = 0, s_c = 0, s_x = 0, s_r = 0;
        int m = 0;
        for (j = 0; j < H.np; j++)
            if (H.vis[j * H.nv + v] && H.vis[j * H.nv + v + 1]) {
                memcpy(x1 + 2 * m, H.x + 2 * (j * H.nv + v), 2 * sizeof(mvg_real));
                memcpy(x2 + 2 * m, H.x + 2 * (j * H.nv + v + 1), 2 * sizeof(mvg_real));
                /* the model's own projections: exact for the given cameras */
                assert_ok(mvg_camera_project(H.P + 12 * v, 1, H.X + 3 * j, 3, p1 + 2 * m, 2, NULL));
                assert_ok(mvg_camera_project(H.P + 12 * (v + 1), 1, H.X + 3 * j, 3, p2 + 2 * m, 2, NULL));
                m++;
            }
        assert_true(m >= 8);
        assert_ok(mvg_fundamental_8pt(m, x1, 2, x2, 2, Fm, &ta.a));
        assert_ok(mvg_fundamental_from_cameras(H.P + 12 * v, H.P + 12 * (v + 1), Fc));
        mvg_ransac_options_default(&o);
        o.seed = 1234 + (uint64_t)v;
        assert_ok(mvg_fundamental_ransac(m, x1, 2, x2, 2, &o, Fr, NULL, &rep, &ta.a));
        assert_ok(mvg_fundamental_sampson(Fm, m, x1, 2, x2, 2, d));
        for (j = 0; j < m; j++) s_m += d[j];
        assert_ok(mvg_fundamental_sampson(Fc, m, x1, 2, x2, 2, d));
        for (j = 0; j < m; j++) s_c += d[j];
        /* agreement: the 8-point F on the cameras' exact projections */
        assert_ok(mvg_fundamental_sampson(Fm, m, p1, 2, p2, 2, d));
        for (j = 0; j < m; j++) s_x += d[j];
        assert_ok(mvg_fundamental_sampson(Fr, m, p1, 2, p2, 2, d));
        for (j = 0; j < m; j++) s_r += d[j];
        printf("oxford: views %d-%d, %3d matches: mean Sampson (px) of the matches under "
               "F_8pt %.3f, F_cameras %.3f; of the model projections under F_8pt %.3f, "
               "F_ransac %.3f (%d inliers)\n", v, v + 1, m, s_m / m, s_c / m, s_x / m, s_r / m,
               rep.n_inliers);
        if (s_c / m > worst_cam) worst_cam = s_c / m;
        if (s_x / m > worst_fit) worst_fit = s_x / m;
        /* the least-squares F fits its own matches at least about as well */
        assert_le(s_m / m, 1.5 * s_c / m);
    }
    /* stated tolerances: both F agree with the data and with each other to
     * well under a pixel on average */
    assert_le(worst_cam, 1.0);
    assert_le(worst_fit, 1.0);
    tu_arena_close(&ta, 0);
    free(x1); free(x2); free(p1); free(p2); free(d);
}

static void test_resection_views(void **state)
{
    mvg_real *X = malloc(sizeof(mvg_real) * 3 * 672), *x = malloc(sizeof(mvg_real) * 2 * 672);
    tu_arena ta, tr;
    double worst = 0;
    int v, j;
    (void)state;
    SKIP_IF_NO_DATA();
    tu_arena_open(&ta, mvg_resection_dlt_workspace(672));
    tu_arena_open(&tr, mvg_resection_refine_workspace());
    for (v = 0; v < H.nv; v++) {
        mvg_real P[12], Pd[12];
        mvg_refine_report rep;
        double e_given, e_dlt, e_ref, c, err;
        int n = 0;
        for (j = 0; j < H.np; j++)
            if (H.vis[j * H.nv + v]) {
                memcpy(X + 3 * n, H.X + 3 * j, 3 * sizeof(mvg_real));
                memcpy(x + 2 * n, H.x + 2 * (j * H.nv + v), 2 * sizeof(mvg_real));
                n++;
            }
        assert_ok(mvg_resection_dlt(n, X, 3, x, 2, Pd, &ta.a));
        memcpy(P, Pd, sizeof P);
        assert_ok(mvg_resection_refine(n, X, 3, x, 2, P, NULL, &rep, &tr.a));
        e_given = view_rms(H.P + 12 * v, v, &c);
        e_dlt = view_rms(Pd, v, &c);
        e_ref = view_rms(P, v, &c);
        err = tu_prop_err(P, H.P + 12 * v, 12);
        printf("oxford: view %d, %3d points: reprojection RMS given %.4f, DLT %.4f, refined "
               "%.4f px; |P/|P| - P_given/|P_given|| = %.2e\n", v, n, e_given, e_dlt, e_ref, err);
        assert_true(e_ref <= e_dlt * (1 + TOL(1e3)));
        assert_true(e_ref <= e_given * (1 + TOL(1e3)));   /* ML over the same data */
        if (err > worst) worst = err;
    }
    /* stated tolerance: every resected camera reproduces the given P (both
     * scaled to unit Frobenius norm, sign fixed) to 1e-3 (measured: 5.4e-5
     * worst, view 9, in double) */
    printf("oxford: worst resection difference %.2e (tolerance 1e-3)\n", worst);
    assert_le(worst, 1e-3);
    tu_arena_close(&tr, 0);
    tu_arena_close(&ta, 0);
    free(X); free(x);
}

static void test_triangulate_model(void **state)
{
    tu_arena ta;
    mvg_real xo[2 * TU_OXF_VIEWS];
    double acc = 0, span = 0;
    int j, v, k, behind = 0;
    (void)state;
    SKIP_IF_NO_DATA();
    tu_arena_open(&ta, mvg_triangulate_dlt_workspace(H.nv));
    for (j = 0; j < H.np; j++) {
        mvg_real Y[3], dep[TU_OXF_VIEWS];
        int nf, nvis = 0;
        for (v = 0; v < H.nv; v++) {
            xo[2 * v] = H.x[2 * (j * H.nv + v)];
            xo[2 * v + 1] = H.x[2 * (j * H.nv + v) + 1];
            nvis += H.vis[j * H.nv + v];
        }
        assert_ok(mvg_triangulate_dlt(H.nv, H.P, xo, 2, H.vis + j * H.nv, Y, &ta.a));
        assert_ok(mvg_triangulate_refine(H.nv, H.P, xo, 2, H.vis + j * H.nv, Y, NULL, NULL));
        for (k = 0; k < 3; k++) {
            acc += (double)(Y[k] - H.X[3 * j + k]) * (Y[k] - H.X[3 * j + k]);
            span += (double)H.X[3 * j + k] * H.X[3 * j + k];
        }
        /* cheirality: the given frame is left-handed (README), so the
         * Hartley depth is negative in every view; consistently so */
        assert_ok(mvg_triangulate_depths(H.nv, H.P, Y, H.vis + j * H.nv, dep, &nf));
        if (nf != 0 && nf != nvis) behind++;
    }
    printf("oxford: triangulated points vs house.p3d: RMS %.4f (scene RMS radius %.3f)\n",
           sqrt(acc / H.np), sqrt(span / H.np));
    assert_int_equal(behind, 0);
    assert_le(sqrt(acc / H.np), 0.02 * sqrt(span / H.np));
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_reprojection),
        cmocka_unit_test(test_fundamental_pairs),
        cmocka_unit_test(test_resection_views),
        cmocka_unit_test(test_triangulate_model),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}

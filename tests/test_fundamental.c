/* tests/test_fundamental.c - 8/7-point F, F from cameras (Kanatani (20)),
 * epipoles, lines, distances, canonical pair (Hartley §6), essential,
 * RANSAC. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/fundamental.h"
#include "mvg/camera.h"
#include "mvg/mat3.h"

#define NP 60

/* max |x2^T F x1| / (|F| |x1| |x2|) over the matches */
static double epi_resid(const mvg_real F[9], int n, const mvg_real *x1, const mvg_real *x2)
{
    double worst = 0, nf = 0;
    int i, a, b;
    for (i = 0; i < 9; i++) nf += (double)F[i] * F[i];
    nf = sqrt(nf);
    for (i = 0; i < n; i++) {
        double u[3] = {x1[2 * i], x1[2 * i + 1], 1}, v[3] = {x2[2 * i], x2[2 * i + 1], 1}, e = 0;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) e += v[a] * F[3 * a + b] * u[b];
        e = fabs(e) / (nf * sqrt(u[0] * u[0] + u[1] * u[1] + 1) * sqrt(v[0] * v[0] + v[1] * v[1] + 1));
        if (e > worst) worst = e;
    }
    return worst;
}

static void test_from_cameras_and_8pt(void **state)
{
    mvg_rng r;
    mvg_real P[24], X[3 * NP], x[4 * NP], F[9], F8[9], Fs[9];
    tu_arena ta;
    int trial, i;
    (void)state;
    mvg_rng_seed(&r, 21);
    tu_arena_open(&ta, mvg_fundamental_8pt_workspace(NP));
    for (trial = 0; trial < 20; trial++) {
        tu_scene(&r, 2, NP, 5, 0, P, X, x, NULL, NULL, NULL);
        assert_ok(mvg_fundamental_from_cameras(P, P + 12, F));
        assert_le(epi_resid(F, NP, x, x + 2 * NP), TOL(64));       /* (19) holds */
        assert_le(fabs((double)mvg_det3(F)), TOL(64));             /* rank 2 */
        assert_ok(mvg_fundamental_8pt(NP, x, 2, x + 2 * NP, 2, F8, &ta.a));
        assert_le(tu_prop_err(F, F8, 9), TOL(2e4));
        assert_le(fabs((double)mvg_det3(F8)), TOL(64));
        /* exactly 8 points */
        assert_ok(mvg_fundamental_8pt(8, x, 2, x + 2 * NP, 2, F8, &ta.a));
        assert_le(tu_prop_err(F, F8, 9), TOL(2e5));
        /* scale invariance of the camera formula */
        for (i = 0; i < 12; i++) P[12 + i] *= -7;
        assert_ok(mvg_fundamental_from_cameras(P, P + 12, Fs));
        assert_le(tu_prop_err(F, Fs, 9), TOL(64));
    }
    tu_arena_close(&ta, 0);
}

static void test_8pt_degenerate(void **state)
{
    mvg_rng r;
    mvg_real P[24], X[3 * NP], x[4 * NP], F[9];
    tu_arena ta;
    size_t need = mvg_fundamental_8pt_workspace(20), b;
    int i;
    (void)state;
    mvg_rng_seed(&r, 22);
    tu_scene(&r, 2, NP, 5, 0, P, X, x, NULL, NULL, NULL);
    tu_arena_open(&ta, need);
    F[0] = 42;
    assert_status(mvg_fundamental_8pt(7, x, 2, x + 2 * NP, 2, F, &ta.a), MVG_EDEGENERATE);
    /* collinear points in view 1 */
    {
        mvg_real c[40];
        for (i = 0; i < 20; i++) {
            c[2 * i] = (mvg_real)(10 + 7 * i);
            c[2 * i + 1] = (mvg_real)(3 + 2.5 * i);
        }
        assert_status(mvg_fundamental_8pt(20, c, 2, x + 2 * NP, 2, F, &ta.a), MVG_EDEGENERATE);
        for (i = 0; i < 20; i++) c[2 * i] = c[2 * i + 1] = 4;   /* coincident */
        assert_status(mvg_fundamental_8pt(20, c, 2, x + 2 * NP, 2, F, &ta.a), MVG_EDEGENERATE);
    }
    assert_true(F[0] == 42);
    x[5] = NAN;
    assert_status(mvg_fundamental_8pt(20, x, 2, x + 2 * NP, 2, F, &ta.a), MVG_EINVAL);
    assert_status(mvg_fundamental_8pt(20, x + 8, 1, x + 2 * NP, 2, F, &ta.a), MVG_EINVAL);
    assert_status(mvg_fundamental_8pt(20, x + 8, 2, x + 2 * NP, 2, F, NULL), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    /* coincident centres: F from cameras undefined */
    assert_status(mvg_fundamental_from_cameras(P, P, F), MVG_EDEGENERATE);
    /* arena one byte short of what is used -> MVG_ENOMEM, F untouched */
    tu_scene(&r, 2, NP, 5, 0, P, X, x, NULL, NULL, NULL);
    for (b = 0; b < need; b += 97) {
        mvg_status st;
        F[0] = 42;
        tu_arena_open(&ta, b);
        st = mvg_fundamental_8pt(20, x, 2, x + 2 * NP, 2, F, &ta.a);
        if (b == 0 || st != MVG_OK) {
            assert_status(st, MVG_ENOMEM);
            assert_true(F[0] == 42);
        }
        tu_arena_close(&ta, 0);
    }
}

static void test_7pt(void **state)
{
    mvg_rng r;
    mvg_real P[24], X[3 * NP], x[4 * NP], F[9], F7[27];
    tu_arena ta;
    int trial, ns, k;
    (void)state;
    mvg_rng_seed(&r, 23);
    tu_arena_open(&ta, mvg_fundamental_7pt_workspace());
    for (trial = 0; trial < 30; trial++) {
        double best = 1;
        tu_scene(&r, 2, NP, 5, 0, P, X, x, NULL, NULL, NULL);
        assert_ok(mvg_fundamental_from_cameras(P, P + 12, F));
        assert_ok(mvg_fundamental_7pt(x, 2, x + 2 * NP, 2, F7, &ns, &ta.a));
        assert_true(ns >= 1 && ns <= 3);
        for (k = 0; k < ns; k++) {
            double e = tu_prop_err(F, F7 + 9 * k, 9);
            if (e < best) best = e;
            assert_le(epi_resid(F7 + 9 * k, 7, x, x + 2 * NP), TOL(1e4));
            assert_le(fabs((double)mvg_det3(F7 + 9 * k)), TOL(1e4));
        }
        assert_le(best, TOL(1e6));
    }
    {   /* collinear sample */
        mvg_real c[14];
        for (k = 0; k < 7; k++) { c[2 * k] = (mvg_real)k; c[2 * k + 1] = (mvg_real)(2 * k + 1); }
        assert_status(mvg_fundamental_7pt(c, 2, x, 2, F7, &ns, &ta.a), MVG_EDEGENERATE);
    }
    tu_arena_close(&ta, 0);
}

static void test_epipoles_lines_distances(void **state)
{
    mvg_rng r;
    mvg_real P[24], X[3 * NP], x[4 * NP], F[9], e1[3], e2[3], C[4], pe[3], l[3 * NP], d[NP], ds[NP];
    mvg_real P1[12], P2[12], Fc[9], y1[2], y2[2];
    tu_arena ta;
    int i, k;
    (void)state;
    mvg_rng_seed(&r, 24);
    tu_scene(&r, 2, NP, 5, 0, P, X, x, NULL, NULL, NULL);
    assert_ok(mvg_fundamental_from_cameras(P, P + 12, F));
    tu_arena_open(&ta, mvg_fundamental_epipoles_workspace());
    assert_ok(mvg_fundamental_epipoles(F, e1, e2, &ta.a));
    /* e1 = P1 C2 (image of centre 2), e2 = P2 C1 */
    assert_ok(mvg_camera_centre(P + 12, C));
    for (k = 0; k < 3; k++) pe[k] = P[4 * k] * C[0] + P[4 * k + 1] * C[1] + P[4 * k + 2] * C[2] + P[4 * k + 3] * C[3];
    assert_le(tu_prop_err(pe, e1, 3), TOL(1e3));
    assert_ok(mvg_camera_centre(P, C));
    for (k = 0; k < 3; k++) pe[k] = P[12 + 4 * k] * C[0] + P[12 + 4 * k + 1] * C[1] + P[12 + 4 * k + 2] * C[2] + P[12 + 4 * k + 3] * C[3];
    assert_le(tu_prop_err(pe, e2, 3), TOL(1e3));
    /* lines: x2 on F x1 and x1 on F^T x2, through the epipoles */
    assert_ok(mvg_fundamental_epilines(F, 1, NP, x, 2, l, 3));
    for (i = 0; i < NP; i++) {
        assert_near(l[3 * i] * l[3 * i] + l[3 * i + 1] * l[3 * i + 1], 1, TOL(8));
        assert_near(l[3 * i] * x[2 * NP + 2 * i] + l[3 * i + 1] * x[2 * NP + 2 * i + 1] + l[3 * i + 2], 0, TOL(1e5));
        assert_near(mvg_dot3(l + 3 * i, e2) / e2[2], 0, TOL(1e5));
    }
    assert_ok(mvg_fundamental_epilines(F, 2, NP, x + 2 * NP, 2, l, 3));
    for (i = 0; i < NP; i++)
        assert_near(l[3 * i] * x[2 * i] + l[3 * i + 1] * x[2 * i + 1] + l[3 * i + 2], 0, TOL(1e5));
    assert_status(mvg_fundamental_epilines(F, 3, NP, x, 2, l, 3), MVG_EINVAL);
    /* distances vanish on exact matches */
    assert_ok(mvg_fundamental_sampson(F, NP, x, 2, x + 2 * NP, 2, d));
    assert_ok(mvg_fundamental_symmetric(F, NP, x, 2, x + 2 * NP, 2, ds));
    for (i = 0; i < NP; i++) { assert_le(d[i], TOL(1e5)); assert_le(ds[i], TOL(1e5)); }
    /* a point moved off its epipolar line by h px along the line normal:
     * symmetric distance has the view-2 term = h, Sampson ~ h / sqrt(2)-ish */
    assert_ok(mvg_fundamental_epilines(F, 1, 1, x, 2, l, 3));
    y1[0] = x[0]; y1[1] = x[1];
    y2[0] = x[2 * NP] + 2 * l[0]; y2[1] = x[2 * NP + 1] + 2 * l[1];
    assert_ok(mvg_fundamental_symmetric(F, 1, y1, 2, y2, 2, ds));
    assert_ok(mvg_fundamental_sampson(F, 1, y1, 2, y2, 2, d));
    assert_true(ds[0] >= 2 * (1 - 1e-3));
    assert_true(d[0] > 0.5 && d[0] <= 2 * (1 + 1e-3) && d[0] <= ds[0]);
    /* the exact view-2 term of the symmetric distance is 2 */
    {
        mvg_real l2[3];
        assert_ok(mvg_fundamental_epilines(F, 1, 1, y1, 2, l2, 3));
        assert_near(l2[0] * y2[0] + l2[1] * y2[1] + l2[2], 2, TOL(1e5));
    }
    /* canonical pair: F = [p']x M, and cameras reproduce F */
    assert_ok(mvg_fundamental_cameras(F, P1, P2, &ta.a));
    assert_ok(mvg_fundamental_from_cameras(P1, P2, Fc));
    assert_le(tu_prop_err(F, Fc, 9), TOL(1e3));
    {
        mvg_real M[9], S[9], SM[9], p[3];
        for (i = 0; i < 3; i++) {
            for (k = 0; k < 3; k++) M[3 * i + k] = P2[4 * i + k];
            p[i] = P2[4 * i + 3];
            assert_true(P1[4 * i + i] == 1 && P1[4 * i + 3] == 0);
        }
        mvg_skew3(p, S);
        mvg_mul3(S, M, SM);
        assert_le(tu_max_diff(3, 3, SM, 3, F, 3), TOL(64));
        {   /* M is non-singular: M e1 = p' (unit) while M x = -[p']x F x
             * is nonzero for x orthogonal to e1 (rank F = 2) */
            mvg_real Me[3];
            mvg_mul3v(M, e1, Me);
            for (i = 0; i < 3; i++) assert_near(Me[i], p[i], TOL(64));
            assert_true(mvg_det3(M) != 0);
        }
    }
    /* rank-1 F: no epipoles */
    {
        mvg_real F1[9] = {1, 2, 3, 2, 4, 6, 3, 6, 9};
        e1[0] = 42;
        assert_status(mvg_fundamental_epipoles(F1, e1, e2, &ta.a), MVG_EDEGENERATE);
        assert_status(mvg_fundamental_cameras(F1, P1, P2, &ta.a), MVG_EDEGENERATE);
        assert_true(e1[0] == 42);
    }
    tu_arena_close(&ta, 0);
}

static void test_essential(void **state)
{
    mvg_rng r;
    mvg_real P[24], X[3 * NP], x[4 * NP], K[18], R[18], t[6];
    mvg_real Rr[9], tr[3], Rt[9], F[9], E[9], Rs[36], ts[12], Re[9], te[3], xn[4 * NP];
    tu_arena ta;
    int trial, i, k, nf;
    (void)state;
    mvg_rng_seed(&r, 25);
    tu_arena_open(&ta, mvg_essential_pose_workspace());
    for (trial = 0; trial < 20; trial++) {
        mvg_real Ki[9];
        tu_scene(&r, 2, NP, 5, 0, P, X, x, K, R, t);
        /* relative motion: X2 = Rr X1 + tr with Rr = R2 R1^T, tr = t2 - Rr t1 */
        mvg_transpose3(R, Rt);
        mvg_mul3(R + 9, Rt, Rr);
        mvg_mul3v(Rr, t, tr);
        for (k = 0; k < 3; k++) tr[k] = t[3 + k] - tr[k];
        assert_ok(mvg_fundamental_from_cameras(P, P + 12, F));
        assert_ok(mvg_essential_from_fundamental(F, K, K + 9, E));
        assert_ok(mvg_essential_decompose(E, Rs, ts, &ta.a));
        for (k = 0; k < 4; k++) {
            mvg_real St[9], SR[9];
            assert_near(mvg_det3(Rs + 9 * k), 1, TOL(64));
            mvg_skew3(ts + 3 * k, St);
            mvg_mul3(St, Rs + 9 * k, SR);
            assert_le(tu_prop_err(SR, E, 9), TOL(1e3));
        }
        /* normalized coordinates */
        for (k = 0; k < 2; k++) {
            assert_ok(mvg_inv3(K + 9 * k, Ki));
            for (i = 0; i < NP; i++) {
                mvg_real u[3] = {x[2 * NP * k + 2 * i], x[2 * NP * k + 2 * i + 1], 1}, v[3];
                mvg_mul3v(Ki, u, v);
                xn[2 * NP * k + 2 * i] = v[0] / v[2];
                xn[2 * NP * k + 2 * i + 1] = v[1] / v[2];
            }
        }
        assert_ok(mvg_essential_pose(E, NP, xn, 2, xn + 2 * NP, 2, Re, te, &nf, &ta.a));
        assert_int_equal(nf, NP);
        assert_le(tu_max_diff(3, 3, Re, 3, Rr, 3), TOL(1e4));
        {
            mvg_real n = mvg_norm3(tr);
            for (k = 0; k < 3; k++) assert_near(te[k], tr[k] / n, TOL(1e4));
        }
    }
    {
        mvg_real E1[9] = {0, 0, 0, 0, 0, 0, 0, 0, 1};
        assert_status(mvg_essential_decompose(E1, Rs, ts, &ta.a), MVG_EDEGENERATE);
        assert_status(mvg_essential_pose(E, 0, xn, 2, xn, 2, Re, te, &nf, &ta.a), MVG_EDEGENERATE);
    }
    tu_arena_close(&ta, 0);
}

static int stop_at_5(void *u, int it, int best)
{
    (void)u; (void)best;
    return it >= 5;
}

static void test_ransac(void **state)
{
    enum { N = 200 };
    mvg_rng r;
    mvg_real P[24], X[3 * N], x[4 * N], F[9], Fr[9], Fr2[9], d[N];
    unsigned char in[N];
    int outlier[N], i, wrong = 0;
    mvg_ransac_options o;
    mvg_ransac_report rep;
    tu_arena ta;
    size_t need = mvg_fundamental_ransac_workspace(N);
    (void)state;
    mvg_rng_seed(&r, 26);
    tu_scene(&r, 2, N, 5, (mvg_real)0.3, P, X, x, NULL, NULL, NULL);
    assert_ok(mvg_fundamental_from_cameras(P, P + 12, F));
    for (i = 0; i < N; i++) {      /* 35% gross outliers in view 2 */
        outlier[i] = mvg_rng_uniform(&r) < 0.35;
        if (outlier[i]) {
            x[2 * N + 2 * i] += 30 * mvg_rng_gauss(&r) + 20;
            x[2 * N + 2 * i + 1] += 30 * mvg_rng_gauss(&r) - 20;
        }
    }
    mvg_ransac_options_default(&o);
    o.seed = 77;
    tu_arena_open(&ta, need);
    assert_ok(mvg_fundamental_ransac(N, x, 2, x + 2 * N, 2, &o, Fr, in, &rep, &ta.a));
    assert_true(rep.iterations >= 1 && rep.iterations < o.max_iter);
    assert_int_equal(rep.termination, MVG_RANSAC_CONFIDENCE);
    assert_le(rep.inlier_rms, 1.0);
    for (i = 0; i < N; i++) {
        mvg_real dd;
        /* an outlier may land near its epipolar line by chance */
        assert_ok(mvg_fundamental_sampson(F, 1, x + 2 * i, 2, x + 2 * N + 2 * i, 2, &dd));
        if (in[i] != (dd <= 1)) wrong++;
    }
    assert_le(wrong, N / 20);
    /* inlier residuals under the true F are at noise level */
    assert_ok(mvg_fundamental_sampson(Fr, N, x, 2, x + 2 * N, 2, d));
    {
        double acc = 0; int m = 0;
        for (i = 0; i < N; i++) if (!outlier[i]) { acc += d[i] * d[i]; m++; }
        assert_le(sqrt(acc / m), 0.6);
    }
    /* deterministic for a seed */
    assert_ok(mvg_fundamental_ransac(N, x, 2, x + 2 * N, 2, &o, Fr2, NULL, NULL, &ta.a));
    assert_le(tu_max_diff(3, 3, Fr, 3, Fr2, 3), 0);
    /* 8-point samples also work */
    o.minimal_7pt = 0;
    assert_ok(mvg_fundamental_ransac(N, x, 2, x + 2 * N, 2, &o, Fr2, NULL, &rep, &ta.a));
    assert_true(rep.n_inliers > N / 2);
    /* user stop */
    o.progress = stop_at_5;
    assert_ok(mvg_fundamental_ransac(N, x, 2, x + 2 * N, 2, &o, Fr2, NULL, &rep, &ta.a));
    assert_int_equal(rep.termination, MVG_RANSAC_USER_STOP);
    assert_int_equal(rep.iterations, 5);
    /* bad input */
    mvg_ransac_options_default(&o);
    o.threshold = 0;
    assert_status(mvg_fundamental_ransac(N, x, 2, x + 2 * N, 2, &o, Fr2, NULL, NULL, &ta.a), MVG_EINVAL);
    o.threshold = 1; o.confidence = 1;
    assert_status(mvg_fundamental_ransac(N, x, 2, x + 2 * N, 2, &o, Fr2, NULL, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg_fundamental_ransac(7, x, 2, x + 2 * N, 2, NULL, Fr2, NULL, NULL, &ta.a), MVG_EDEGENERATE);
    tu_arena_close(&ta, 0);
    /* short arena: MVG_ENOMEM, F untouched */
    tu_arena_open(&ta, need / 2);
    Fr2[0] = 42;
    assert_status(mvg_fundamental_ransac(N, x, 2, x + 2 * N, 2, NULL, Fr2, in, NULL, &ta.a), MVG_ENOMEM);
    assert_true(Fr2[0] == 42);
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_from_cameras_and_8pt),
        cmocka_unit_test(test_8pt_degenerate),
        cmocka_unit_test(test_7pt),
        cmocka_unit_test(test_epipoles_lines_distances),
        cmocka_unit_test(test_essential),
        cmocka_unit_test(test_ransac),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_homography.c - homography DLT, distances, RANSAC; GRIC; the
 * rotation test; mvg_pair_degeneracy on rotation, planar, general and
 * Table-2 scenes with mismatches; shape of 3-D point sets. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/homography.h"
#include "mvg/mat3.h"
#include "mvg/rotation.h"
#include "mvg/synth.h"

#define NMAX 400

enum { ROT, PLANE, ELATION, GENERAL, TINY, PLANE_PARALLAX };

/* Table-2 style calibration: k_v 1000, k_u 900, skew -50, (500, 400). */
static void make_K(mvg_real K[9])
{
    mvg_real k[9] = {900, -50, 500, 0, 1000, 400, 0, 0, 1};
    memcpy(K, k, sizeof k);
}

/* x = K (R X + t), inhomogeneous. */
static void project(const mvg_real K[9], const mvg_real R[9], const mvg_real t[3],
                    const mvg_real X[3], mvg_real x[2])
{
    mvg_real y[3], z[3];
    mvg_mul3v(R, X, y);
    y[0] += t[0]; y[1] += t[1]; y[2] += t[2];
    mvg_mul3v(K, y, z);
    x[0] = z[0] / z[2];
    x[1] = z[1] / z[2];
}

/* Two views of n points.  View 1: K (I | 0).  View 2: K (R | t) with
 * R = Rodrigues(w) and t = -R C.  kind: ROT (C = 0, points anywhere in
 * front), PLANE (points on a tilted plane 5 ahead, C = (0.8, 0.2, 1): towards it),
 * ELATION (fronto-parallel plane, C = (0.5, 0.2, 0), R = I), PLANE_PARALLAX
 * (PLANE with every i % 10 < 4 point 20% deeper), GENERAL (points
 * in a box at depth 4..6, C = (0.8, 0, 0.1)), TINY (GENERAL with
 * C = (base, 0, 0)).  Gaussian noise sigma on both views; a fraction
 * frac_out of the matches get x2 replaced by a uniform point of the
 * 1000 x 800 image (out[i] = 1).  H_true (may be NULL) gets the homography
 * of the plane (PLANE, ELATION) or K R K^-1 (ROT). */
static void two_view(mvg_rng *r, int kind, int n, mvg_real angle, mvg_real base,
                     mvg_real sigma, double frac_out, mvg_real *x1, mvg_real *x2, int *out,
                     mvg_real *H_true)
{
    mvg_real K[9], Ki[9], R[9], I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, w[3], C[3] = {0, 0, 0};
    mvg_real t[3], z3[3] = {0, 0, 0};
    double nw = 0;
    int i, k;
    make_K(K);
    assert_ok(mvg_inv3(K, Ki));
    for (k = 0; k < 3; k++) { w[k] = (mvg_real)mvg_rng_gauss(r); nw += (double)w[k] * w[k]; }
    for (k = 0; k < 3; k++) w[k] = (mvg_real)((double)w[k] * (double)angle / sqrt(nw));
    assert_ok(mvg_rot_rodrigues(w, R));
    if (kind == ELATION) memcpy(R, I3, sizeof R);
    if (kind == PLANE || kind == PLANE_PARALLAX) {
        C[0] = MVG_R(0.8); C[1] = MVG_R(0.2); C[2] = MVG_R(1.0);
    }
    if (kind == ELATION) { C[0] = MVG_R(0.5); C[1] = MVG_R(0.2); }
    if (kind == GENERAL) { C[0] = MVG_R(0.8); C[2] = MVG_R(0.1); }
    if (kind == TINY) C[0] = base;
    mvg_mul3v(R, C, t);
    for (k = 0; k < 3; k++) t[k] = -t[k];
    for (i = 0; i < n; i++) {
        mvg_real X[3], p[3], d[3];
        p[0] = mvg_rng_range(r, 100, 900);
        p[1] = mvg_rng_range(r, 100, 700);
        p[2] = 1;
        mvg_mul3v(Ki, p, d);                 /* ray of view 1 */
        if (kind == ROT) {
            mvg_real depth = mvg_rng_range(r, 2, 20);
            for (k = 0; k < 3; k++) X[k] = d[k] / d[2] * depth;
        } else if (kind == PLANE || kind == ELATION || kind == PLANE_PARALLAX) {
            /* plane Z = 5 + a X + b Y along the ray */
            mvg_real a = kind != ELATION ? MVG_R(0.3) : 0, b = kind != ELATION ? MVG_R(0.2) : 0;
            mvg_real s = 5 / (d[2] - a * d[0] - b * d[1]);
            /* PLANE_PARALLAX: 40% of the points 20% deeper than the plane */
            if (kind == PLANE_PARALLAX && i % 10 < 4) s *= MVG_R(1.2);
            for (k = 0; k < 3; k++) X[k] = s * d[k];
        } else {
            mvg_real depth = mvg_rng_range(r, 4, 6);
            for (k = 0; k < 3; k++) X[k] = d[k] / d[2] * depth;
        }
        project(K, I3, z3, X, x1 + 2 * i);
        project(K, R, t, X, x2 + 2 * i);
        for (k = 0; k < 2; k++) {
            x1[2 * i + k] += sigma * mvg_rng_gauss(r);
            x2[2 * i + k] += sigma * mvg_rng_gauss(r);
        }
        if (out) out[i] = 0;
        if (mvg_rng_uniform(r) < frac_out) {
            x2[2 * i] = mvg_rng_range(r, 0, 1000);
            x2[2 * i + 1] = mvg_rng_range(r, 0, 800);
            if (out) out[i] = 1;
        }
    }
    if (H_true) {
        mvg_real A[9], M[9];
        memcpy(M, R, sizeof M);
        if (kind == PLANE || kind == ELATION) {
            /* H = K (R + t n^T / dd) K^-1 for the plane n^T X = dd */
            mvg_real nn[3], dd = 5;
            nn[0] = kind == PLANE ? MVG_R(-0.3) : 0;
            nn[1] = kind == PLANE ? MVG_R(-0.2) : 0;
            nn[2] = 1;
            for (i = 0; i < 3; i++)
                for (k = 0; k < 3; k++) M[3 * i + k] += t[i] * nn[k] / dd;
        }
        mvg_mul3(K, M, A);
        mvg_mul3(A, Ki, H_true);
    }
}

/* -------------------------------------------------------------- DLT */

static void test_dlt_exact(void **state)
{
    mvg_rng r;
    mvg_real x1[2 * NMAX], x2[2 * NMAX], H[9], Ht[9], d[NMAX];
    tu_arena ta;
    int kind, trial, i;
    (void)state;
    mvg_rng_seed(&r, 101);
    tu_arena_open(&ta, mvg_homography_dlt_workspace(60));
    for (trial = 0; trial < 10; trial++)
        for (kind = ROT; kind <= ELATION; kind++) {
            two_view(&r, kind, 60, MVG_R(0.2), 0, 0, 0, x1, x2, NULL, Ht);
            assert_ok(mvg_homography_dlt(60, x1, 2, x2, 2, H, &ta.a));
            assert_le(tu_prop_err(Ht, H, 9), TOL(2e4));
            assert_ok(mvg_homography_sampson(H, 60, x1, 2, x2, 2, d));
            for (i = 0; i < 60; i++) assert_le(d[i], 1e3 * TOL(1e3));
            /* minimal: exactly 4 */
            assert_ok(mvg_homography_dlt(4, x1, 2, x2, 2, H, &ta.a));
            assert_le(tu_prop_err(Ht, H, 9), TOL(1e5));
        }
    tu_arena_close(&ta, 0);
}

/* DLT with Hartley normalization is covariant under image similarities:
 * x1' = S1 x1, x2' = S2 x2 give H' ~ S2 H S1^-1. */
static void test_dlt_similarity(void **state)
{
    mvg_rng r;
    mvg_real x1[120], x2[120], y1[120], y2[120], H[9], Hp[9], S1[9], S2[9], S1i[9], A[9], E[9];
    tu_arena ta;
    int i, trial;
    (void)state;
    mvg_rng_seed(&r, 102);
    tu_arena_open(&ta, mvg_homography_dlt_workspace(60));
    for (trial = 0; trial < 10; trial++) {
        mvg_real a1 = mvg_rng_range(&r, -3, 3), a2 = mvg_rng_range(&r, -3, 3);
        mvg_real s1 = mvg_rng_range(&r, MVG_R(0.1), 10), s2 = mvg_rng_range(&r, MVG_R(0.1), 10);
        two_view(&r, PLANE, 60, MVG_R(0.2), 0, 1, 0, x1, x2, NULL, NULL);  /* noisy */
        memset(S1, 0, sizeof S1); memset(S2, 0, sizeof S2);
        S1[0] = S1[4] = s1 * mvg_cos(a1); S1[1] = -s1 * mvg_sin(a1); S1[3] = -S1[1];
        S1[2] = mvg_rng_range(&r, -500, 500); S1[5] = mvg_rng_range(&r, -500, 500); S1[8] = 1;
        S2[0] = S2[4] = s2 * mvg_cos(a2); S2[1] = -s2 * mvg_sin(a2); S2[3] = -S2[1];
        S2[2] = mvg_rng_range(&r, -500, 500); S2[5] = mvg_rng_range(&r, -500, 500); S2[8] = 1;
        for (i = 0; i < 60; i++) {
            mvg_real p[3] = {x1[2 * i], x1[2 * i + 1], 1}, q[3] = {x2[2 * i], x2[2 * i + 1], 1};
            mvg_real u[3], v[3];
            mvg_mul3v(S1, p, u); mvg_mul3v(S2, q, v);
            y1[2 * i] = u[0]; y1[2 * i + 1] = u[1];
            y2[2 * i] = v[0]; y2[2 * i + 1] = v[1];
        }
        assert_ok(mvg_homography_dlt(60, x1, 2, x2, 2, H, &ta.a));
        assert_ok(mvg_homography_dlt(60, y1, 2, y2, 2, Hp, &ta.a));
        assert_ok(mvg_inv3(S1, S1i));
        mvg_mul3(S2, H, A);
        mvg_mul3(A, S1i, E);
        assert_le(tu_prop_err(E, Hp, 9), TOL(1e5));
    }
    tu_arena_close(&ta, 0);
}

static void test_dlt_degenerate(void **state)
{
    mvg_rng r;
    mvg_real x1[120], x2[120], H[9], c1[8], c2[8];
    tu_arena ta;
    size_t peak;
    int i;
    (void)state;
    mvg_rng_seed(&r, 103);
    two_view(&r, PLANE, 60, MVG_R(0.2), 0, 0, 0, x1, x2, NULL, NULL);
    tu_arena_open(&ta, mvg_homography_dlt_workspace(60));
    H[0] = 42;
    assert_status(mvg_homography_dlt(3, x1, 2, x2, 2, H, &ta.a), MVG_EDEGENERATE);
    /* three of four collinear in both views (the identity map) */
    for (i = 0; i < 3; i++) { c1[2 * i] = (mvg_real)(100 + 50 * i); c1[2 * i + 1] = 200; }
    c1[6] = 150; c1[7] = 400;
    memcpy(c2, c1, sizeof c2);
    assert_status(mvg_homography_dlt(4, c1, 2, c2, 2, H, &ta.a), MVG_EDEGENERATE);
    /* ... in view 1 only: the solution is singular */
    memcpy(c2, x2, sizeof c2);
    assert_status(mvg_homography_dlt(4, c1, 2, c2, 2, H, &ta.a), MVG_EDEGENERATE);
    /* all points collinear in both views */
    for (i = 0; i < 20; i++) {
        x1[2 * i] = (mvg_real)(10 + 7 * i); x1[2 * i + 1] = (mvg_real)(3 + 2.5 * i);
        x2[2 * i] = (mvg_real)(30 + 5 * i); x2[2 * i + 1] = (mvg_real)(8 - 1.5 * i);
    }
    assert_status(mvg_homography_dlt(20, x1, 2, x2, 2, H, &ta.a), MVG_EDEGENERATE);
    assert_true(H[0] == 42);
    two_view(&r, PLANE, 60, MVG_R(0.2), 0, 0, 0, x1, x2, NULL, NULL);
    x1[5] = (mvg_real)NAN;
    assert_status(mvg_homography_dlt(20, x1, 2, x2, 2, H, &ta.a), MVG_EINVAL);
    assert_status(mvg_homography_dlt(20, x1 + 8, 1, x2, 2, H, &ta.a), MVG_EINVAL);
    assert_status(mvg_homography_dlt(20, x1 + 8, 2, x2, 2, H, NULL), MVG_EINVAL);
    assert_true(H[0] == 42);
    tu_arena_close(&ta, 0);
    /* arena one byte short of the peak: MVG_ENOMEM, H untouched */
    two_view(&r, PLANE, 60, MVG_R(0.2), 0, 0, 0, x1, x2, NULL, NULL);
    tu_arena_open(&ta, mvg_homography_dlt_workspace(60));
    assert_ok(mvg_homography_dlt(60, x1, 2, x2, 2, H, &ta.a));
    peak = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);
    tu_arena_open(&ta, peak - 1);
    H[0] = 42;
    assert_status(mvg_homography_dlt(60, x1, 2, x2, 2, H, &ta.a), MVG_ENOMEM);
    assert_true(H[0] == 42);
    tu_arena_close(&ta, 0);
}

/* ----------------------------------------------------------- distances */

static void test_distances(void **state)
{
    mvg_rng r;
    mvg_real x1[40], x2[40], d[20], dt[20], H[9];
    int i, trial;
    (void)state;
    mvg_rng_seed(&r, 104);
    /* an affine H makes the variety linear: Sampson = exact 4-D distance.
     * Similarity H = (s R | t): r = s R x1 + t - x2, |r| / sqrt(1 + s^2). */
    for (trial = 0; trial < 10; trial++) {
        mvg_real s = mvg_rng_range(&r, MVG_R(0.5), 2), a = mvg_rng_range(&r, -1, 1), sc;
        H[0] = s * mvg_cos(a); H[1] = -s * mvg_sin(a); H[2] = mvg_rng_range(&r, -50, 50);
        H[3] = s * mvg_sin(a); H[4] = s * mvg_cos(a); H[5] = mvg_rng_range(&r, -50, 50);
        H[6] = 0; H[7] = 0; H[8] = 1;
        for (i = 0; i < 20; i++) {
            mvg_real p[3] = {mvg_rng_range(&r, 0, 500), mvg_rng_range(&r, 0, 500), 1}, q[3];
            mvg_mul3v(H, p, q);
            x1[2 * i] = p[0]; x1[2 * i + 1] = p[1];
            x2[2 * i] = q[0] + 3 * mvg_rng_gauss(&r);
            x2[2 * i + 1] = q[1] + 3 * mvg_rng_gauss(&r);
            dt[i] = mvg_hypot(q[0] - x2[2 * i], q[1] - x2[2 * i + 1]) /
                    MVG_M(sqrt)(1 + s * s);
        }
        sc = mvg_rng_range(&r, -5, 5);               /* scale invariance */
        for (i = 0; i < 9; i++) H[i] *= sc;
        assert_ok(mvg_homography_sampson(H, 20, x1, 2, x2, 2, d));
        for (i = 0; i < 20; i++) assert_near(d[i], dt[i], 1e-2 * TOL(1e6) + TOL(1e3) * dt[i]);
        /* transfer: sqrt(|x2 - H x1|^2 + |x1 - H^-1 x2|^2) = |r| sqrt(1 + 1/s^2) */
        assert_ok(mvg_homography_transfer(H, 20, x1, 2, x2, 2, d));
        for (i = 0; i < 20; i++)
            assert_near(d[i], dt[i] * MVG_M(sqrt)(1 + s * s) * MVG_M(sqrt)(1 + 1 / (s * s)),
                        1e-2 * TOL(1e6) + TOL(1e4) * dt[i]);
    }
    /* a general H: Sampson ~ transfer / sqrt(2)-ish, and 0 for exact */
    two_view(&r, PLANE, 20, MVG_R(0.2), 0, 0, 0, x1, x2, NULL, H);
    assert_ok(mvg_homography_sampson(H, 20, x1, 2, x2, 2, d));
    for (i = 0; i < 20; i++) assert_le(d[i], TOL(1e6));
    memset(H, 0, sizeof H);
    assert_status(mvg_homography_transfer(H, 20, x1, 2, x2, 2, d), MVG_EDEGENERATE);
    H[0] = (mvg_real)NAN;
    assert_status(mvg_homography_sampson(H, 20, x1, 2, x2, 2, d), MVG_EINVAL);
}

/* -------------------------------------------------------------- RANSAC */

static void ransac_case(double frac, uint64_t seed)
{
    enum { N = 300 };
    mvg_rng r;
    mvg_real x1[2 * N], x2[2 * N], Ht[9], H[9], H2[9];
    unsigned char in[N], in2[N];
    int out[N], i, tp = 0, fp = 0, fn = 0;
    mvg_ransac_options o;
    mvg_ransac_report rep;
    tu_arena ta;
    mvg_rng_seed(&r, seed);
    two_view(&r, PLANE, N, MVG_R(0.2), 0, 1, frac, x1, x2, out, Ht);
    mvg_ransac_options_default(&o);
    o.threshold = 3;
    o.seed = 5;
    tu_arena_open(&ta, mvg_homography_ransac_workspace(N));
    assert_ok(mvg_homography_ransac(N, x1, 2, x2, 2, &o, H, in, &rep, &ta.a));
    assert_int_equal(rep.termination, MVG_RANSAC_CONFIDENCE);
    for (i = 0; i < N; i++) {
        if (in[i] && !out[i]) tp++;
        if (in[i] && out[i]) fp++;
        if (!in[i] && !out[i]) fn++;
    }
    /* precision and recall (a mismatch may land within 3 px by chance;
     * an inlier's noise exceeds 3 px Sampson with probability 1.1%) */
    assert_le(fp, 0.01 * N);
    assert_true(tp >= 0.96 * (tp + fn));
    assert_int_equal(rep.n_inliers, tp + fp);
    assert_le(rep.inlier_rms, 1.6);
    assert_le(tu_prop_err(Ht, H, 9), 1e-2);
    /* deterministic for a seed */
    assert_ok(mvg_homography_ransac(N, x1, 2, x2, 2, &o, H2, in2, NULL, &ta.a));
    assert_true(memcmp(H, H2, sizeof H) == 0);
    assert_true(memcmp(in, in2, sizeof in) == 0);
    tu_arena_close(&ta, 0);
}

static void test_ransac_30(void **state) { (void)state; ransac_case(0.3, 105); }
static void test_ransac_50(void **state) { (void)state; ransac_case(0.5, 106); }

static int stop_at_3(void *u, int it, int best) { (void)u; (void)best; return it >= 3; }

static void test_ransac_errors(void **state)
{
    enum { N = 60 };
    mvg_rng r;
    mvg_real x1[2 * N], x2[2 * N], H[9];
    unsigned char in[N];
    mvg_ransac_options o;
    mvg_ransac_report rep;
    tu_arena ta;
    size_t peak;
    int i;
    (void)state;
    mvg_rng_seed(&r, 107);
    two_view(&r, PLANE, N, MVG_R(0.2), 0, 1, 0.2, x1, x2, NULL, NULL);
    tu_arena_open(&ta, mvg_homography_ransac_workspace(N));
    mvg_ransac_options_default(&o);
    o.progress = stop_at_3;
    assert_ok(mvg_homography_ransac(N, x1, 2, x2, 2, &o, H, NULL, &rep, &ta.a));
    assert_int_equal(rep.termination, MVG_RANSAC_USER_STOP);
    assert_int_equal(rep.iterations, 3);
    mvg_ransac_options_default(&o);
    H[0] = 42;
    o.threshold = 0;
    assert_status(mvg_homography_ransac(N, x1, 2, x2, 2, &o, H, in, NULL, &ta.a), MVG_EINVAL);
    o.threshold = 1; o.confidence = 1;
    assert_status(mvg_homography_ransac(N, x1, 2, x2, 2, &o, H, in, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg_homography_ransac(3, x1, 2, x2, 2, NULL, H, in, NULL, &ta.a),
                  MVG_EDEGENERATE);
    for (i = 0; i < N; i++) {   /* every point on one line: no sample */
        x1[2 * i] = (mvg_real)i; x1[2 * i + 1] = (mvg_real)(2 * i);
    }
    assert_status(mvg_homography_ransac(N, x1, 2, x2, 2, NULL, H, in, NULL, &ta.a),
                  MVG_EDEGENERATE);
    x1[7] = (mvg_real)INFINITY;
    assert_status(mvg_homography_ransac(N, x1, 2, x2, 2, NULL, H, in, NULL, &ta.a), MVG_EINVAL);
    assert_true(H[0] == 42);
    tu_arena_close(&ta, 0);
    /* one byte short of the peak */
    two_view(&r, PLANE, N, MVG_R(0.2), 0, 1, 0.2, x1, x2, NULL, NULL);
    tu_arena_open(&ta, mvg_homography_ransac_workspace(N));
    assert_ok(mvg_homography_ransac(N, x1, 2, x2, 2, NULL, H, in, NULL, &ta.a));
    peak = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);
    tu_arena_open(&ta, peak - 1);
    H[0] = 42; in[0] = 7;
    assert_status(mvg_homography_ransac(N, x1, 2, x2, 2, NULL, H, in, &rep, &ta.a), MVG_ENOMEM);
    assert_true(H[0] == 42 && in[0] == 7);
    tu_arena_close(&ta, 0);
}

/* ---------------------------------------------------------------- GRIC */

static void test_gric_definition(void **state)
{
    mvg_real e2[4] = {0, MVG_R(0.5), 3, (mvg_real)INFINITY}, g, gf, gh, F[9], H[9];
    mvg_real x1[2] = {10, 20}, x2[2] = {13, 24};
    double ref;
    (void)state;
    /* sigma 1: rho F-like (r 4, d 3: cap 2) = 0 + 0.5 + 2 + 2,
     * + log(4) * 3 * 4 + log(16) * 7 */
    assert_ok(mvg_gric(4, e2, 4, 3, 7, 1, &g));
    ref = 4.5 + log(4.0) * 12 + log(16.0) * 7;
    assert_near(g, ref, TOL(64) * ref);
    /* sigma 2: e2 / 4 = 0, 0.125, 0.75, cap 4 (d = 2) */
    assert_ok(mvg_gric(4, e2, 4, 2, 8, 2, &g));
    ref = 0.875 + 4 + log(4.0) * 8 + log(16.0) * 8;
    assert_near(g, ref, TOL(64) * ref);
    e2[0] = -1;
    assert_status(mvg_gric(4, e2, 4, 2, 8, 2, &g), MVG_EINVAL);
    e2[0] = 0;
    assert_status(mvg_gric(4, e2, 4, 2, 8, 0, &g), MVG_EINVAL);
    assert_status(mvg_gric(0, e2, 4, 2, 8, 1, &g), MVG_EINVAL);
    /* mvg_gric_fh against the two distances on one match: H = translation
     * (3, 4): e_H = 0; F = [e]x for the epipole (1, 0, 0) (horizontal
     * lines): e_F = |dv| / sqrt(2) = 4 / sqrt(2) -> e_F^2 = 8 capped at 2 */
    memset(H, 0, sizeof H);
    H[0] = H[4] = H[8] = 1; H[2] = 3; H[5] = 4;
    memset(F, 0, sizeof F);
    F[5] = -1; F[7] = 1;
    assert_ok(mvg_gric_fh(F, H, 1, x1, 2, x2, 2, NULL, 1, &gf, &gh));
    assert_near(gf, 2 + 3 * log(4.0) + 7 * log(4.0), TOL(64) * 20);
    assert_near(gh, 0 + 2 * log(4.0) + 8 * log(4.0), TOL(64) * 20);
}

/* --------------------------------------------------- rotation test */

static void test_is_rotation(void **state)
{
    mvg_rng r;
    mvg_real x1[2 * NMAX], x2[2 * NMAX], Ht[9], H[9], gap, th;
    tu_arena ta;
    int rot, trial;
    (void)state;
    mvg_rng_seed(&r, 108);
    /* exact rotation homographies: gap ~ rounding, theta = the angle */
    for (trial = 0; trial < 20; trial++) {
        mvg_real ang = mvg_rng_range(&r, MVG_R(0.01), MVG_R(1.5));
        two_view(&r, ROT, 50, ang, 0, 0, 0, x1, x2, NULL, Ht);
        assert_ok(mvg_homography_is_rotation(Ht, 50, x1, 2, x2, 2, MVG_HOMOGRAPHY_ROTATION_TOL,
                                             MVG_HOMOGRAPHY_ELATION_TOL, &rot, &gap, NULL, &th));
        assert_true(rot);
        assert_le(fabs((double)gap), TOL(1e3));
        assert_near(th, ang, TOL(1e5));
    }
    /* plane-induced homographies (|t| / d = 0.26, towards the plane):
     * the trace gap is small (about -2 delta theta^2), the eigenvalue
     * moduli are off by O(|t| / d); a few are conjugate to a rotation for
     * some K (unimodular eigenvalues: ambiguous from one pair, called
     * rotation by definition).  Elations (R = I, n.t = 0): never. */
    {
        int called = 0, small_gap = 0;
        for (trial = 0; trial < 200; trial++) {
            mvg_real dev;
            two_view(&r, PLANE, 50, mvg_rng_range(&r, 0, MVG_R(0.4)), 0, 0, 0, x1, x2, NULL, Ht);
            assert_ok(mvg_homography_is_rotation(Ht, 50, x1, 2, x2, 2,
                                                 MVG_HOMOGRAPHY_ROTATION_TOL,
                                                 MVG_HOMOGRAPHY_ELATION_TOL, &rot, &gap, &dev,
                                                 &th));
            assert_int_equal(rot, dev <= MVG_HOMOGRAPHY_ROTATION_TOL);
            called += rot;
            small_gap += fabs((double)gap) <= (double)MVG_HOMOGRAPHY_ROTATION_TOL;
        }
        assert_le(called, 20);           /* measured 9 of 200 */
        assert_true(small_gap > 100);    /* the trace test alone would fail */
        for (trial = 0; trial < 20; trial++) {
            two_view(&r, ELATION, 50, 0, 0, 0, 0, x1, x2, NULL, Ht);
            assert_ok(mvg_homography_is_rotation(Ht, 50, x1, 2, x2, 2,
                                                 MVG_HOMOGRAPHY_ROTATION_TOL,
                                                 MVG_HOMOGRAPHY_ELATION_TOL, &rot, &gap, NULL,
                                                 &th));
            assert_false(rot);
            assert_le(fabs((double)gap), TOL(1e3));   /* trace identity holds */
        }
    }
    /* estimated from 1-px noise, 100 matches: eig_dev stays inside the
     * tolerance (measured: below 0.004 over 200 draws) */
    tu_arena_open(&ta, mvg_homography_dlt_workspace(100));
    for (trial = 0; trial < 20; trial++) {
        mvg_real ang = mvg_rng_range(&r, MVG_R(0.05), MVG_R(0.5));
        two_view(&r, ROT, 100, ang, 0, 1, 0, x1, x2, NULL, NULL);
        assert_ok(mvg_homography_dlt(100, x1, 2, x2, 2, H, &ta.a));
        mvg_real dev;
        assert_ok(mvg_homography_is_rotation(H, 100, x1, 2, x2, 2, MVG_HOMOGRAPHY_ROTATION_TOL,
                                             MVG_HOMOGRAPHY_ELATION_TOL, &rot, &gap, &dev, &th));
        assert_le(dev, 0.5 * (double)MVG_HOMOGRAPHY_ROTATION_TOL);
        assert_true(rot);
    }
    tu_arena_close(&ta, 0);
    memset(H, 0, sizeof H);
    assert_status(mvg_homography_is_rotation(H, 0, NULL, 2, NULL, 2, 1, 1, &rot, NULL, NULL, NULL),
                  MVG_EDEGENERATE);
}

/* ------------------------------------------------ pair classification */

static void classify(int n, const mvg_real *x1, const mvg_real *x2, mvg_real sigma,
                     mvg_real thr, mvg_pair_degeneracy_report *rep)
{
    mvg_pair_degeneracy_options o;
    tu_arena ta;
    mvg_pair_degeneracy_options_default(&o);
    o.sigma = sigma;
    o.threshold = thr;
    tu_arena_open(&ta, mvg_pair_degeneracy_workspace(n));
    assert_ok(mvg_pair_degeneracy(n, x1, 2, x2, 2, &o, NULL, NULL, rep, &ta.a));
    tu_arena_close(&ta, 0);
}

/* Returns how many verdicts the parallax guard gave (GRIC preferred F). */
static int scene_verdict(int kind, int n, double frac, mvg_pair_verdict want, int trials,
                         uint64_t seed)
{
    mvg_rng r;
    mvg_real x1[2 * NMAX], x2[2 * NMAX];
    mvg_pair_degeneracy_report rep;
    int trial, guard = 0;
    mvg_rng_seed(&r, seed);
    for (trial = 0; trial < trials; trial++) {
        mvg_real ang = mvg_rng_range(&r, MVG_R(0.05), MVG_R(0.4)), Ht[9], dev;
        int rot, redraw = 0;
        for (;;) {
            two_view(&r, kind, n, ang, 0, 1, frac, x1, x2, NULL, Ht);
            if (kind != PLANE) break;
            /* a plane-induced H whose eigenvalues are (nearly) unimodular is
             * conjugate to a rotation for some K: from one pair that motion
             * cannot be told from a pure rotation.  Draw planes clear of
             * that set (true H's eig_dev >= 3 tol); about 1 in 20 is not. */
            assert_ok(mvg_homography_is_rotation(Ht, 0, NULL, 2, NULL, 2, 0, 0, &rot, NULL,
                                                 &dev, NULL));
            if (dev >= 3 * MVG_HOMOGRAPHY_ROTATION_TOL) break;
            assert_true(++redraw < 10);
        }
        classify(n, x1, x2, 1, 3, &rep);
        if (rep.verdict != want)
            print_error("kind %d frac %.2f trial %d: verdict %d (want %d) gric F %.1f H %.1f "
                        "inl F %d H %d scored %d parallax %.2f gap %.4f theta %.3f\n",
                        kind, frac, trial, (int)rep.verdict, (int)want, (double)rep.gric_f,
                        (double)rep.gric_h, rep.n_inliers_f, rep.n_inliers_h, rep.n_scored,
                        (double)rep.parallax, (double)rep.trace_gap, (double)rep.theta);
        assert_int_equal(rep.verdict, want);
        guard += rep.by_parallax;
    }
    return guard;
}

static void test_pair_rotation(void **state)
{
    (void)state;
    scene_verdict(ROT, 100, 0, MVG_PAIR_HOMOGRAPHY_ROTATION, TU_REPS(10), 110);
    scene_verdict(ROT, 100, 0.3, MVG_PAIR_HOMOGRAPHY_ROTATION, TU_REPS(10), 111);
    scene_verdict(ROT, 150, 0.4, MVG_PAIR_HOMOGRAPHY_ROTATION, TU_REPS(10), 112);
    /* pair-sized: 50 matches, 40% mismatches (GRIC alone misses about one
     * in four here; the parallax guard does not) */
    assert_true(scene_verdict(ROT, 50, 0.4, MVG_PAIR_HOMOGRAPHY_ROTATION, 30, 113) > 0);
}

static void test_pair_plane(void **state)
{
    (void)state;
    scene_verdict(PLANE, 100, 0, MVG_PAIR_HOMOGRAPHY_PLANE, TU_REPS(10), 120);
    scene_verdict(PLANE, 100, 0.3, MVG_PAIR_HOMOGRAPHY_PLANE, TU_REPS(10), 121);
    scene_verdict(ELATION, 100, 0, MVG_PAIR_HOMOGRAPHY_PLANE, TU_REPS(10), 122);
    scene_verdict(ELATION, 150, 0.4, MVG_PAIR_HOMOGRAPHY_PLANE, TU_REPS(10), 123);
    scene_verdict(ELATION, 50, 0.4, MVG_PAIR_HOMOGRAPHY_PLANE, TU_REPS(20), 124);
    scene_verdict(PLANE, 50, 0.4, MVG_PAIR_HOMOGRAPHY_PLANE, TU_REPS(20), 125);
}

static void test_pair_general(void **state)
{
    (void)state;
    scene_verdict(GENERAL, 100, 0, MVG_PAIR_GENERAL, TU_REPS(10), 130);
    scene_verdict(GENERAL, 100, 0.3, MVG_PAIR_GENERAL, TU_REPS(10), 131);
    scene_verdict(GENERAL, 150, 0.4, MVG_PAIR_GENERAL, TU_REPS(10), 132);
    scene_verdict(GENERAL, 50, 0.4, MVG_PAIR_GENERAL, TU_REPS(20), 133);
    assert_int_equal(scene_verdict(GENERAL, 100, 0, MVG_PAIR_GENERAL, TU_REPS(5), 134), 0);
    /* a dominant plane (70%) and 30% of the points off it: F is determined
     * (plane plus parallax); the median parallax is the plane's, the guard
     * must not fire */
    scene_verdict(PLANE_PARALLAX, 100, 0, MVG_PAIR_GENERAL, TU_REPS(10), 135);
    scene_verdict(PLANE_PARALLAX, 100, 0.3, MVG_PAIR_GENERAL, TU_REPS(10), 136);
}

/* Hartley Table 2 (15 views x 50 points, sigma 1 px): every one of the
 * 105 pairs has parallax and must come out GENERAL, clean and with 30% and
 * 40% mismatches in the second view. */
static void test_pair_table2(void **state)
{
    enum { V = 15, M = 50 };
    mvg_synth_options so;
    mvg_synth_scene sc;
    static mvg_real R[9 * V], t[3 * V], X[3 * M];
    static mvg_obs obs[V * M];
    mvg_real x1[2 * M], x2[2 * M];
    mvg_pair_degeneracy_report rep;
    mvg_rng r;
    int a, b, j, pass, worst_parallax_pair = -1;
    double min_margin = 1e30;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    sc.R = R; sc.t = t; sc.C = NULL; sc.X = X; sc.obs = obs; sc.x_true = NULL;
    mvg_rng_seed(&r, 140);
    assert_ok(mvg_synth_generate(&so, &r, &sc));
    for (pass = 0; pass < 3; pass++)
        for (a = 0; a < V; a++)
            for (b = a + 1; b < V; b += TU_REPS(V) == V ? 1 : V) {   /* targets: the next view */
                for (j = 0; j < M; j++) {
                    const mvg_obs *p = &obs[a * M + j], *q = &obs[b * M + j];
                    x1[2 * j] = p->x; x1[2 * j + 1] = p->y;
                    x2[2 * j] = q->x; x2[2 * j + 1] = q->y;
                    if (pass > 0 && mvg_rng_uniform(&r) < (pass == 1 ? 0.3 : 0.4)) {
                        x2[2 * j] = mvg_rng_range(&r, 0, 1000);
                        x2[2 * j + 1] = mvg_rng_range(&r, 0, 800);
                    }
                }
                classify(M, x1, x2, 1, 3, &rep);
                if (rep.verdict != MVG_PAIR_GENERAL)
                    print_error("pair %d-%d pass %d: verdict %d gric F %.1f H %.1f inl %d %d "
                                "parallax %.2f\n", a, b, pass, (int)rep.verdict,
                                (double)rep.gric_f, (double)rep.gric_h, rep.n_inliers_f,
                                rep.n_inliers_h, (double)rep.parallax);
                assert_int_equal(rep.verdict, MVG_PAIR_GENERAL);
                if ((double)(rep.gric_h - rep.gric_f) < min_margin) {
                    min_margin = (double)(rep.gric_h - rep.gric_f);
                    worst_parallax_pair = a * V + b;
                }
            }
    print_message("table 2: smallest GRIC margin H - F %.1f (pair %d)\n", min_margin,
                  worst_parallax_pair);
}

/* Tiny real parallax (baseline 1e-3 at depth 4..6: about 0.06 px), noise
 * free: with sigma = 1 px GRIC takes H (below the noise: intended); with
 * sigma = 0.001 px the parallax is 60 sigma and F wins. */
static void test_pair_tiny_parallax(void **state)
{
    mvg_rng r;
    mvg_real x1[200], x2[200];
    mvg_pair_degeneracy_report rep;
    (void)state;
    mvg_rng_seed(&r, 150);
    two_view(&r, TINY, 100, MVG_R(0.2), MVG_R(1e-3), 0, 0, x1, x2, NULL, NULL);
    classify(100, x1, x2, 1, 3, &rep);
    assert_true(rep.verdict != MVG_PAIR_GENERAL);
    assert_le(rep.parallax, 0.2);
#ifndef MVG_REAL_FLOAT
    classify(100, x1, x2, MVG_R(1e-3), MVG_R(3e-3), &rep);
    assert_int_equal(rep.verdict, MVG_PAIR_GENERAL);
#endif
    /* 1-px noise and 2 px of parallax (baseline 0.03): not misjudged wildly:
     * either verdict, but the parallax is reported at that size */
    two_view(&r, TINY, 100, MVG_R(0.2), MVG_R(0.03), 1, 0, x1, x2, NULL, NULL);
    classify(100, x1, x2, 1, 3, &rep);
    assert_true(rep.parallax > 0.5 && rep.parallax < 4);
}

static void test_pair_errors(void **state)
{
    enum { N = 60 };
    mvg_rng r;
    mvg_real x1[2 * N], x2[2 * N];
    unsigned char fi[N], hi[N];
    mvg_pair_degeneracy_options o;
    mvg_pair_degeneracy_report rep;
    tu_arena ta;
    size_t peak;
    (void)state;
    mvg_rng_seed(&r, 160);
    two_view(&r, GENERAL, N, MVG_R(0.2), 0, 1, 0.2, x1, x2, NULL, NULL);
    tu_arena_open(&ta, mvg_pair_degeneracy_workspace(N));
    mvg_pair_degeneracy_options_default(&o);
    assert_true(o.threshold == 3 && o.sigma == 1);
    /* too few matches */
    assert_status(mvg_pair_degeneracy(7, x1, 2, x2, 2, &o, NULL, NULL, &rep, &ta.a),
                  MVG_EDEGENERATE);
    assert_int_equal(rep.n_matches, 7);
    assert_int_equal(rep.n_inliers_f, 0);
    /* with masks */
    assert_ok(mvg_pair_degeneracy(N, x1, 2, x2, 2, NULL, fi, hi, &rep, &ta.a));
    assert_int_equal(rep.verdict, MVG_PAIR_GENERAL);
    {
        int i, cf = 0, ch = 0;
        for (i = 0; i < N; i++) { cf += fi[i]; ch += hi[i]; }
        assert_int_equal(cf, rep.n_inliers_f);
        assert_int_equal(ch, rep.n_inliers_h);
    }
    o.sigma = 0;
    assert_status(mvg_pair_degeneracy(N, x1, 2, x2, 2, &o, NULL, NULL, &rep, &ta.a), MVG_EINVAL);
    mvg_pair_degeneracy_options_default(&o);
    o.rotation_tol = -1;
    assert_status(mvg_pair_degeneracy(N, x1, 2, x2, 2, &o, NULL, NULL, &rep, &ta.a), MVG_EINVAL);
    assert_status(mvg_pair_degeneracy(N, x1, 2, x2, 2, NULL, NULL, NULL, NULL, &ta.a),
                  MVG_EINVAL);
    x2[9] = (mvg_real)NAN;
    assert_status(mvg_pair_degeneracy(N, x1, 2, x2, 2, NULL, NULL, NULL, &rep, &ta.a),
                  MVG_EINVAL);
    tu_arena_close(&ta, 0);
    /* peak - 1 bytes: MVG_ENOMEM, report and masks untouched */
    two_view(&r, GENERAL, N, MVG_R(0.2), 0, 1, 0.2, x1, x2, NULL, NULL);
    tu_arena_open(&ta, mvg_pair_degeneracy_workspace(N));
    assert_ok(mvg_pair_degeneracy(N, x1, 2, x2, 2, NULL, fi, hi, &rep, &ta.a));
    peak = mvg_arena_high_water(&ta.a);
    assert_le(peak, mvg_pair_degeneracy_workspace(N));
    tu_arena_close(&ta, 0);
    tu_arena_open(&ta, peak - 1);
    rep.n_matches = -5; fi[0] = 9; hi[0] = 9;
    assert_status(mvg_pair_degeneracy(N, x1, 2, x2, 2, NULL, fi, hi, &rep, &ta.a), MVG_ENOMEM);
    assert_true(rep.n_matches == -5 && fi[0] == 9 && hi[0] == 9);
    tu_arena_close(&ta, 0);
}

/* ------------------------------------------------- point set shape */

static void test_points_shape(void **state)
{
    mvg_rng r;
    mvg_real C[3 * 20], sv[3], q;
    int i, k, yes;
    (void)state;
    mvg_rng_seed(&r, 170);
    /* centres on a line, then 1e-4 off it, then 5% off it */
    for (i = 0; i < 20; i++) {
        mvg_real s = mvg_rng_range(&r, -3, 3);
        C[3 * i] = 1 + 2 * s; C[3 * i + 1] = -1 + s; C[3 * i + 2] = 4 - MVG_R(0.5) * s;
    }
    assert_ok(mvg_points_collinear(20, C, 3, MVG_POINTS_SHAPE_TOL, &yes, &q));
    assert_true(yes);
    assert_le(q, sqrt(TOL(64)));      /* the scatter matrix squares: sqrt(eps) */
    for (i = 0; i < 20; i++) C[3 * i + 2] += MVG_R(1e-4) * mvg_rng_gauss(&r);
    assert_ok(mvg_points_collinear(20, C, 3, MVG_POINTS_SHAPE_TOL, &yes, &q));
    assert_true(yes);
    for (i = 0; i < 20; i++) C[3 * i + 1] += MVG_R(0.2) * mvg_rng_gauss(&r);
    assert_ok(mvg_points_collinear(20, C, 3, MVG_POINTS_SHAPE_TOL, &yes, &q));
    assert_false(yes);
    assert_true(q > 0.02);
    /* points on a plane: coplanar, not collinear; then a ball: neither */
    for (i = 0; i < 20; i++) {
        mvg_real a = mvg_rng_range(&r, -1, 1), b = mvg_rng_range(&r, -1, 1);
        C[3 * i] = a; C[3 * i + 1] = b; C[3 * i + 2] = 2 + MVG_R(0.3) * a - MVG_R(0.7) * b;
    }
    assert_ok(mvg_points_coplanar(20, C, 3, MVG_POINTS_SHAPE_TOL, &yes, &q));
    assert_true(yes);
    assert_le(q, sqrt(TOL(64)));
    assert_ok(mvg_points_collinear(20, C, 3, MVG_POINTS_SHAPE_TOL, &yes, NULL));
    assert_false(yes);
    for (i = 0; i < 20; i++)
        for (k = 0; k < 3; k++) C[3 * i + k] = mvg_rng_range(&r, -1, 1);
    assert_ok(mvg_points_coplanar(20, C, 3, MVG_POINTS_SHAPE_TOL, &yes, &q));
    assert_false(yes);
    assert_ok(mvg_points_shape(20, C, 3, sv));
    assert_true(sv[0] >= sv[1] && sv[1] >= sv[2] && sv[2] > 0);
    /* trivial sets and errors */
    assert_ok(mvg_points_collinear(2, C, 3, 0, &yes, NULL));
    assert_true(yes);
    assert_ok(mvg_points_coplanar(3, C, 3, 0, &yes, NULL));
    assert_true(yes);
    assert_status(mvg_points_collinear(20, C, 3, 2, &yes, NULL), MVG_EINVAL);
    assert_status(mvg_points_shape(20, C, 2, sv), MVG_EINVAL);
    C[4] = (mvg_real)NAN;
    assert_status(mvg_points_coplanar(20, C, 3, MVG_POINTS_SHAPE_TOL, &yes, NULL), MVG_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dlt_exact),
        cmocka_unit_test(test_dlt_similarity),
        cmocka_unit_test(test_dlt_degenerate),
        cmocka_unit_test(test_distances),
        cmocka_unit_test(test_ransac_30),
        cmocka_unit_test(test_ransac_50),
        cmocka_unit_test(test_ransac_errors),
        cmocka_unit_test(test_gric_definition),
        cmocka_unit_test(test_is_rotation),
        cmocka_unit_test(test_pair_rotation),
        cmocka_unit_test(test_pair_plane),
        cmocka_unit_test(test_pair_general),
        cmocka_unit_test(test_pair_table2),
        cmocka_unit_test(test_pair_tiny_parallax),
        cmocka_unit_test(test_pair_errors),
        cmocka_unit_test(test_points_shape),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

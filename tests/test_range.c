/* tests/test_range.c - the supported range of the dense kernels and of the
 * small geometric solvers (issue 19 items 1 and 5): finite input of any
 * magnitude, from subnormal entries to a few powers of two short of
 * MVG_REAL_MAX, gives the scaled answer or a named status, never NaN or
 * Inf with MVG_OK.  Scales are exact powers of two so the expected answer
 * is the unscaled one, scaled. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <float.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/eig.h"
#include "mvg/svd.h"
#include "mvg/lu.h"
#include "mvg/horn.h"
#include "mvg/fundamental.h"
#include "mvg/rotation.h"
#include "mvg/mat3.h"

#ifdef MVG_REAL_FLOAT
#define MAX_E FLT_MAX_EXP          /* 128 */
#define MIN_E FLT_MIN_EXP          /* -125: 2^(MIN_E-1) = FLT_MIN */
#define MANT FLT_MANT_DIG
#else
#define MAX_E DBL_MAX_EXP          /* 1024 */
#define MIN_E DBL_MIN_EXP          /* -1021 */
#define MANT DBL_MANT_DIG
#endif

static mvg_real p2(int e) { return mvg_ldexp(MVG_R(1.0), e); }

static int all_finite(int n, const mvg_real *x)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(x[i])) return 0;
    return 1;
}

/* Item 1: a matrix whose entries are all subnormal, below 2^(MIN_E-4), so
 * the scale 2^-e that brings them to [0.5, 1) is itself beyond
 * MVG_REAL_MAX (the case: 1e-310).  t = 2^(MIN_E - 10); results
 * are good to the rounding of a subnormal (SUB_TOL, relative to t). */
#define TINY_E (MIN_E - 10)
#define SUB_TOL (TOL(32) + (double)p2(MIN_E - MANT - TINY_E))
static void test_eig_subnormal(void **state)
{
    /* {2t, t; t, 2t} has eigenvalues t and 3t */
    mvg_real t = p2(TINY_E), A[4], w[2], V[4], D[4] = {t, 0, 0, 2 * t};
    tu_arena a;
    (void)state;
    A[0] = 2 * t; A[1] = t; A[2] = t; A[3] = 2 * t;
    tu_arena_open(&a, mvg_eig_workspace(2));
    assert_ok(mvg_eig_jacobi(2, A, 2, w, V, 2, NULL, &a.a));
    assert_true(all_finite(2, w) && all_finite(4, V));
    assert_near(w[0] / t, 1, SUB_TOL);
    assert_near(w[1] / t, 3, SUB_TOL);
    assert_near(MVG_M(fabs)(V[0]), MVG_M(sqrt)(MVG_R(0.5)), TOL(8));
    /* diagonal: exact */
    assert_ok(mvg_eig_jacobi(2, D, 2, w, NULL, 2, NULL, &a.a));
    assert_true(w[0] == t && w[1] == 2 * t);
    tu_arena_close(&a, 0);
}

static void test_svd_subnormal(void **state)
{
    mvg_real t = p2(TINY_E), A[6], s[2], U[6], V[4], N[4] = {t, 0, 0, 2 * t}, x[2];
    tu_arena a;
    int i;
    (void)state;
    /* 3 x 2: columns orthogonal with norms 3t and t*sqrt(5) */
    A[0] = t; A[1] = 2 * t; A[2] = 2 * t; A[3] = -t; A[4] = 2 * t; A[5] = 0;
    tu_arena_open(&a, mvg_svd_workspace(3, 2, 0) + mvg_null_vector_workspace(2, 2));
    assert_ok(mvg_svd(3, 2, A, 2, s, U, 2, V, 2, 0, &a.a));
    assert_true(all_finite(2, s) && all_finite(6, U) && all_finite(4, V));
    assert_near(s[0] / t, 3, SUB_TOL);
    assert_near(s[1] / t, MVG_M(sqrt)(MVG_R(5.0)), SUB_TOL);
    for (i = 0; i < 2; i++) assert_near(MVG_M(fabs)(V[2 * i + i]), 1, TOL(8));
    assert_ok(mvg_svd(2, 2, N, 2, s, NULL, 1, NULL, 1, 0, &a.a));
    assert_true(s[0] == 2 * t && s[1] == t);
    assert_ok(mvg_null_vector(2, 2, N, 2, x, NULL, NULL, &a.a));
    assert_near(MVG_M(fabs)(x[0]), 1, TOL(8));
    assert_true(x[1] == 0);
    tu_arena_close(&a, 0);
}

/* Item 5: Horn's alignment for point sets scaled by 2^k, k from the
 * subnormal edge to near MVG_REAL_MAX, A and B scaled apart too. */
static void test_horn_range(void **state)
{
    enum { NP = 12 };
    mvg_real A0[3 * NP], B0[3 * NP], A[3 * NP], B[3 * NP], R0[9], t0[3], R[9], t[3], s, rms;
    mvg_real q[4] = {MVG_R(0.8), MVG_R(0.2), MVG_R(-0.4), MVG_R(0.4)}, ref_s;
    int i, k, ka, kb, ks[] = {MIN_E + 60, -MAX_E / 2, -20, 0, 20, MAX_E / 2, MAX_E - 8};
    int nks = (int)(sizeof ks / sizeof ks[0]);
    mvg_rng r;
    tu_arena a;
    (void)state;
    mvg_rng_seed(&r, 19);
    mvg_rot_from_quat(q, R0);
    for (k = 0; k < 3; k++) t0[k] = (mvg_real)(k + 1);
    for (i = 0; i < 3 * NP; i++) A0[i] = mvg_rng_range(&r, -1, 1);
    for (i = 0; i < NP; i++) {
        mvg_mul3v(R0, A0 + 3 * i, B0 + 3 * i);
        for (k = 0; k < 3; k++) B0[3 * i + k] = 2 * B0[3 * i + k] + t0[k];
    }
    tu_arena_open(&a, mvg_horn_workspace());
    for (ka = 0; ka < nks; ka++)
        for (kb = 0; kb < nks; kb++) {
            int ea = ks[ka], eb = ks[kb];
            for (i = 0; i < 3 * NP; i++) {
                A[i] = mvg_ldexp(A0[i], ea);
                B[i] = mvg_ldexp(B0[i], eb);
            }
            /* the expected scale 2^(1 + eb - ea) must be representable */
            if (1 + eb - ea >= MAX_E - 1 || 1 + eb - ea <= MIN_E + 1) {
                mvg_status st = mvg_horn_align(NP, A, 3, B, 3, MVG_HORN_SCALE, R, t, &s, &rms,
                                               &a.a);
                assert_true(st == MVG_OK || st == MVG_ENONFINITE);
                if (st == MVG_OK) assert_true(isfinite(s) && all_finite(3, t));
                continue;
            }
            assert_ok(mvg_horn_align(NP, A, 3, B, 3, MVG_HORN_SCALE, R, t, &s, &rms, &a.a));
            ref_s = p2(1 + eb - ea);
            assert_near(s / ref_s, 1, TOL(64));
            for (k = 0; k < 9; k++) assert_near(R[k], R0[k], TOL(64));
            for (k = 0; k < 3; k++) assert_near(t[k] / p2(eb), t0[k], TOL(64) * 4);
            assert_le(rms / p2(eb), TOL(64));
            if (ea == eb) {     /* s = 1 fixed: a common scale */
                assert_ok(mvg_horn_align(NP, A, 3, A, 3, 0, R, t, &s, &rms, &a.a));
                assert_true(s == 1);
                for (k = 0; k < 9; k++) assert_near(R[k], k % 4 == 0, TOL(64));
                assert_le(rms / p2(ea), TOL(64));
            }
        }
    tu_arena_close(&a, 0);
}

/* Item 5: the 8-point algorithm for matches scaled by 2^k (both images
 * alike, and apart); F is defined up to scale, so the unit-norm F of the
 * scaled matches is diag(2^-k2, 2^-k2, 1)^T F0 diag(2^-k1, 2^-k1, 1)
 * normalized. */
static void test_8pt_range(void **state)
{
    enum { NP = 16 };
    mvg_real x1[2 * NP], x2[2 * NP], y1[2 * NP], y2[2 * NP], F0[9], F[9];
    int i, k, ks[] = {MIN_E + 80, -MAX_E / 2, 0, MAX_E / 2, MAX_E - 16};
    int nks = (int)(sizeof ks / sizeof ks[0]), ia, ib;
    mvg_rng r;
    tu_arena a;
    (void)state;
    mvg_rng_seed(&r, 8);
    for (i = 0; i < NP; i++) {    /* two views of random points */
        mvg_real X[3], Y[3];
        for (k = 0; k < 3; k++) X[k] = mvg_rng_range(&r, -1, 1);
        X[2] += 5;
        Y[0] = X[0] + MVG_R(0.3) * X[2] + 1; Y[1] = X[1] + MVG_R(0.1) * X[2] - MVG_R(0.5);
        Y[2] = X[2] - MVG_R(0.2) * X[0] + MVG_R(0.3);
        x1[2 * i] = X[0] / X[2]; x1[2 * i + 1] = X[1] / X[2];
        x2[2 * i] = Y[0] / Y[2]; x2[2 * i + 1] = Y[1] / Y[2];
    }
    tu_arena_open(&a, mvg_fundamental_8pt_workspace(NP));
    assert_ok(mvg_fundamental_8pt(NP, x1, 2, x2, 2, F0, &a.a));
    for (ia = 0; ia < nks; ia++)
        for (ib = 0; ib < nks; ib++) {
            mvg_real G[9], nrm = 0;
            int e1 = ks[ia], e2 = ks[ib];
            for (i = 0; i < 2 * NP; i++) {
                y1[i] = mvg_ldexp(x1[i], e1);
                y2[i] = mvg_ldexp(x2[i], e2);
            }
            assert_ok(mvg_fundamental_8pt(NP, y1, 2, y2, 2, F, &a.a));
            assert_true(all_finite(9, F));
            /* the expected F, built in exponent-safe steps: scale the row
             * and column blocks, then bring to unit norm */
            {
                int ex[9], emax = -100000;
                for (i = 0; i < 3; i++)
                    for (k = 0; k < 3; k++) ex[3 * i + k] = (i < 2 ? -e2 : 0) + (k < 2 ? -e1 : 0);
                for (k = 0; k < 9; k++)
                    if (F0[k] != 0 && ex[k] > emax) emax = ex[k];
                for (k = 0; k < 9; k++) {
                    G[k] = mvg_ldexp(F0[k], ex[k] - emax);
                    nrm += G[k] * G[k];
                }
                nrm = MVG_M(sqrt)(nrm);
                for (k = 0; k < 9; k++) G[k] /= nrm;
            }
            {
                mvg_real sg = 0;
                for (k = 0; k < 9; k++) sg += G[k] * F[k];
                for (k = 0; k < 9; k++)
                    assert_near(F[k], sg < 0 ? -G[k] : G[k], TOL(4096));
            }
        }
    tu_arena_close(&a, 0);
}

/* Item 5: the determinant by LU is computed with its exponent apart, so a
 * product whose partial products leave the range but whose value does not
 * is exact; one beyond MVG_REAL_MAX is refused, never returned as Inf. */
static void test_lu_det_range(void **state)
{
    mvg_real D[16], det;
    int h = MAX_E - 4, i;
    tu_arena a;
    (void)state;
    memset(D, 0, sizeof D);
    D[0] = p2(h); D[5] = p2(h); D[10] = p2(-h); D[15] = -p2(-h + 3);
    tu_arena_open(&a, mvg_lu_workspace(4));
    assert_ok(mvg_lu_det(4, D, 4, &det, &a.a));
    assert_true(det == -8);
    memset(D, 0, sizeof D);
    for (i = 0; i < 3; i++) D[5 * i] = p2(h);
    det = 7;
    assert_status(mvg_lu_det(3, D, 4, &det, &a.a), MVG_ENONFINITE);
    assert_true(det == 7);
    for (i = 0; i < 3; i++) D[5 * i] = p2(-h);
    assert_ok(mvg_lu_det(3, D, 4, &det, &a.a));   /* below the subnormals: 0 */
    assert_true(det == 0);
    for (i = 0; i < 2; i++) D[5 * i] = p2(MIN_E / 2);
    D[10] = 1;
    assert_ok(mvg_lu_det(3, D, 4, &det, &a.a));
    assert_true(det == p2(2 * (MIN_E / 2)));
    tu_arena_close(&a, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eig_subnormal),
        cmocka_unit_test(test_svd_subnormal),
        cmocka_unit_test(test_horn_range),
        cmocka_unit_test(test_8pt_range),
        cmocka_unit_test(test_lu_det_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

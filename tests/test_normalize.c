/* tests/test_normalize.c - Hartley isotropic normalization. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/normalize.h"

static void test_normalize(void **state)
{
    mvg_rng r;
    mvg_real x[60], y[60], X[90], T[9], T3[16];
    double cx = 0, cy = 0, md = 0, c3[3] = {0, 0, 0}, md3 = 0;
    int i, k;
    (void)state;
    mvg_rng_seed(&r, 9);
    for (i = 0; i < 30; i++) {        /* badly scaled: pixels ~ 1e4 offset */
        x[2 * i] = 1e4 + 300 * mvg_rng_gauss(&r);
        x[2 * i + 1] = -2e3 + 50 * mvg_rng_gauss(&r);
        for (k = 0; k < 3; k++) X[3 * i + k] = 100 * k + mvg_rng_gauss(&r) * (k + 1);
    }
    assert_ok(mvg_normalize_2d(30, x, 2, T));
    assert_ok(mvg_normalize_apply_2d(T, 30, x, 2, y, 2));
    for (i = 0; i < 30; i++) { cx += y[2 * i]; cy += y[2 * i + 1]; }
    assert_near(cx / 30, 0, TOL(1e5));
    assert_near(cy / 30, 0, TOL(1e5));
    for (i = 0; i < 30; i++) md += sqrt((double)(y[2 * i] * y[2 * i] + y[2 * i + 1] * y[2 * i + 1]));
    assert_near(md / 30, sqrt(2.0), TOL(1e5));
    assert_ok(mvg_normalize_3d(30, X, 3, T3));
    assert_true(T3[12] == 0 && T3[13] == 0 && T3[14] == 0 && T3[15] == 1);
    for (i = 0; i < 30; i++) {
        double s = 0;
        for (k = 0; k < 3; k++) {
            double v = (double)T3[5 * k] * X[3 * i + k] + T3[4 * k + 3];
            c3[k] += v;
            s += v * v;
        }
        md3 += sqrt(s);
    }
    for (k = 0; k < 3; k++) assert_near(c3[k] / 30, 0, TOL(1e4));
    assert_near(md3 / 30, sqrt(3.0), TOL(1e4));
    /* in place */
    memcpy(y, x, sizeof x);
    assert_ok(mvg_normalize_apply_2d(T, 30, y, 2, y, 2));
    /* degenerate: coincident points, n == 0 */
    for (i = 0; i < 10; i++) { x[2 * i] = 5; x[2 * i + 1] = -3; }
    T[0] = 42;
    assert_status(mvg_normalize_2d(10, x, 2, T), MVG_EDEGENERATE);
    assert_true(T[0] == 42);
    assert_status(mvg_normalize_2d(0, x, 2, T), MVG_EDEGENERATE);
    assert_status(mvg_normalize_3d(0, X, 3, T3), MVG_EDEGENERATE);
    for (i = 0; i < 10; i++) X[3 * i] = X[3 * i + 1] = X[3 * i + 2] = 1;
    assert_status(mvg_normalize_3d(10, X, 3, T3), MVG_EDEGENERATE);
    /* invalid */
    x[3] = NAN;
    assert_status(mvg_normalize_2d(10, x, 2, T), MVG_EINVAL);
    assert_status(mvg_normalize_2d(10, x, 1, T), MVG_EINVAL);
    assert_status(mvg_normalize_2d(-1, x, 2, T), MVG_EINVAL);
    assert_status(mvg_normalize_3d(3, NULL, 3, T3), MVG_EINVAL);
    T[6] = 1;
    assert_status(mvg_normalize_apply_2d(T, 1, y, 2, y, 2), MVG_EINVAL);
}

/* mvg_normalize_inverse_2d: T Ti = I for graded similarities (image
 * coordinates of 1e6..1e12 and far from the origin), where a general 3x3
 * inverse refuses them; invalid forms refused */
static void test_normalize_inverse(void **state)
{
    static const double scales[4] = {1.0, 1e6, 1e12, 1e-6};
    mvg_real x[8], T[9], Ti[9], P[9], bad[9];
    int k, i, j, l;
    (void)state;
    for (k = 0; k < 4; k++) {
        double sc = scales[k], sh = k >= 2 ? 0.0 : 1e9 * (sizeof(mvg_real) == 8 ? 1.0 : 1e-3);
        for (i = 0; i < 4; i++) {
            x[2 * i] = (mvg_real)(sc * (double)(i * 37 % 11) + sh);
            x[2 * i + 1] = (mvg_real)(sc * (double)(i * 53 % 7) - sh);
        }
        assert_ok(mvg_normalize_2d(4, x, 2, T));
        assert_ok(mvg_normalize_inverse_2d(T, Ti));
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                double v = 0;
                for (l = 0; l < 3; l++) v += (double)T[3 * i + l] * (double)Ti[3 * l + j];
                P[3 * i + j] = (mvg_real)v;
            }
        /* the translation column is a difference of numbers of the size of
         * the shift times the scale: relative to them, rounding */
        for (i = 0; i < 9; i++)
            assert_near(P[i], i % 4 == 0 ? 1 : 0,
                        TOL(64) * (1 + fabs((double)T[2]) + fabs((double)T[5])));
    }
    memcpy(bad, T, sizeof bad);
    bad[1] = MVG_R(0.5);                       /* not a similarity */
    assert_status(mvg_normalize_inverse_2d(bad, Ti), MVG_EINVAL);
    memcpy(bad, T, sizeof bad);
    bad[4] = 2 * bad[0];                       /* anisotropic */
    assert_status(mvg_normalize_inverse_2d(bad, Ti), MVG_EINVAL);
    memcpy(bad, T, sizeof bad);
    bad[0] = bad[4] = 0;
    assert_status(mvg_normalize_inverse_2d(bad, Ti), MVG_EINVAL);
    memcpy(bad, T, sizeof bad);
    bad[2] = (mvg_real)NAN;
    assert_status(mvg_normalize_inverse_2d(bad, Ti), MVG_EINVAL);
    assert_status(mvg_normalize_inverse_2d(NULL, Ti), MVG_EINVAL);
    assert_status(mvg_normalize_inverse_2d(T, NULL), MVG_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_normalize),
        cmocka_unit_test(test_normalize_inverse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

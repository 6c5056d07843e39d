/* tests/test_rotation.c - Euler / incremental (Hartley §5), Rodrigues,
 * quaternions. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/rotation.h"
#include "mvg/mat3.h"

static void assert_rotation(const mvg_real R[9])
{
    mvg_real Rt[9], I[9];
    int i;
    mvg_transpose3(R, Rt);
    mvg_mul3(Rt, R, I);
    for (i = 0; i < 9; i++) assert_near(I[i], (i % 4 == 0) ? 1 : 0, TOL(32));
    assert_near(mvg_det3(R), 1, TOL(32));
}

static void test_euler(void **state)
{
    mvg_rng r;
    mvg_real a[3], b[3], R[9], R2[9], X[9], D[9], XD[9], z[3] = {0, 0, 0};
    int trial, i;
    (void)state;
    mvg_rng_seed(&r, 3);
    for (trial = 0; trial < 100; trial++) {
        a[0] = mvg_rng_range(&r, -3, 3);
        a[1] = mvg_rng_range(&r, -1.5, 1.5);
        a[2] = mvg_rng_range(&r, -3, 3);
        assert_ok(mvg_rot_euler(a, R));
        assert_rotation(R);
        assert_ok(mvg_rot_euler_angles(R, b));
        for (i = 0; i < 3; i++) assert_near(a[i], b[i], TOL(1e4));
    }
    /* gimbal lock: angles differ but the rotation is reproduced */
    a[0] = (mvg_real)0.4; a[1] = MVG_PI / 2; a[2] = (mvg_real)-0.7;
    assert_ok(mvg_rot_euler(a, R));
    assert_ok(mvg_rot_euler_angles(R, b));
    assert_near(b[0], 0, 0);
    assert_ok(mvg_rot_euler(b, R2));
    assert_le(tu_max_diff(3, 3, R, 3, R2, 3), TOL(1e4));
    /* incremental: R = X Delta(a), Delta(0) = I */
    tu_random_rotation(&r, X);
    assert_ok(mvg_rot_incremental(X, z, R));
    assert_le(tu_max_diff(3, 3, R, 3, X, 3), TOL(4));
    a[0] = (mvg_real)0.01; a[1] = (mvg_real)-0.02; a[2] = (mvg_real)0.03;
    assert_ok(mvg_rot_incremental(X, a, R));
    assert_ok(mvg_rot_euler(a, D));
    mvg_mul3(X, D, XD);
    assert_le(tu_max_diff(3, 3, R, 3, XD, 3), TOL(4));
    assert_rotation(R);
    /* derivative at a = 0 about x is X [e_x]x (central difference) */
    {
        mvg_real h = (mvg_real)1e-3, Rp[9], Rm[9], S[9], XS[9], ex[3] = {1, 0, 0};
        mvg_real ap[3] = {0, 0, 0}, am[3] = {0, 0, 0};
        ap[0] = h; am[0] = -h;
        mvg_rot_incremental(X, ap, Rp);
        mvg_rot_incremental(X, am, Rm);
        mvg_skew3(ex, S);
        mvg_mul3(X, S, XS);
        for (i = 0; i < 9; i++) assert_near((Rp[i] - Rm[i]) / (2 * h), XS[i], 1e-6 + TOL(1e5));
    }
    a[1] = NAN;
    assert_status(mvg_rot_euler(a, R), MVG_EINVAL);
    assert_status(mvg_rot_incremental(X, a, R), MVG_EINVAL);
    assert_status(mvg_rot_euler(NULL, R), MVG_EINVAL);
}

static void test_rodrigues_quat(void **state)
{
    mvg_rng r;
    mvg_real w[3], w2[3], R[9], R2[9], q[4], q2[4];
    int trial, i;
    (void)state;
    mvg_rng_seed(&r, 4);
    for (trial = 0; trial < 200; trial++) {
        /* angles from tiny to just below pi */
        mvg_real ang = trial < 20 ? (mvg_real)pow(10.0, -trial * 0.5) :
                       trial < 40 ? MVG_PI - (mvg_real)pow(10.0, -(trial - 20) * 0.3) :
                                    mvg_rng_range(&r, 0, 3.1);
        mvg_real ax[3], n;
        for (i = 0; i < 3; i++) ax[i] = mvg_rng_gauss(&r);
        n = mvg_norm3(ax);
        for (i = 0; i < 3; i++) w[i] = ax[i] / n * ang;
        assert_ok(mvg_rot_rodrigues(w, R));
        assert_rotation(R);
        assert_ok(mvg_rot_rodrigues_from(R, w2));
        assert_ok(mvg_rot_rodrigues(w2, R2));
        assert_le(tu_max_diff(3, 3, R, 3, R2, 3), TOL(64));
        if (ang < 3) /* away from pi the vector itself is unique */
            for (i = 0; i < 3; i++) assert_near(w[i], w2[i], TOL(256) + TOL(64) * ang);
        assert_ok(mvg_rot_to_quat(R, q));
        assert_true(q[0] >= 0);
        assert_near(mvg_norm3(q + 1) * mvg_norm3(q + 1) + q[0] * q[0], 1, TOL(8));
        assert_ok(mvg_rot_from_quat(q, R2));
        assert_le(tu_max_diff(3, 3, R, 3, R2, 3), TOL(64));
        /* quaternion angle matches */
        assert_near(2 * atan2((double)mvg_norm3(q + 1), (double)q[0]), ang, TOL(1e3) + TOL(64) * ang);
        for (i = 0; i < 4; i++) q2[i] = -5 * q[i];     /* scale and sign free */
        assert_ok(mvg_rot_from_quat(q2, R2));
        assert_le(tu_max_diff(3, 3, R, 3, R2, 3), TOL(64));
    }
    q[0] = q[1] = q[2] = q[3] = 0;
    assert_status(mvg_rot_from_quat(q, R), MVG_EINVAL);
    w[0] = INFINITY;
    assert_status(mvg_rot_rodrigues(w, R), MVG_EINVAL);
    R[4] = NAN;
    assert_status(mvg_rot_to_quat(R, q), MVG_EINVAL);
    assert_status(mvg_rot_rodrigues_from(R, w), MVG_EINVAL);
    /* identity */
    w[0] = w[1] = w[2] = 0;
    assert_ok(mvg_rot_rodrigues(w, R));
    assert_ok(mvg_rot_rodrigues_from(R, w2));
    assert_true(w2[0] == 0 && w2[1] == 0 && w2[2] == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_euler),
        cmocka_unit_test(test_rodrigues_quat),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_tensor.c - trifocal (Kanatani (21)-(25)) and quadrifocal
 * ((26)-(30)) tensors on exact synthetic data. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "mvg/tensor.h"
#include "mvg/mat3.h"

#define NP 30

static void hom(const mvg_real *x, int v, int j, mvg_real u[3])
{
    u[0] = x[(size_t)2 * NP * v + 2 * j];
    u[1] = x[(size_t)2 * NP * v + 2 * j + 1];
    u[2] = 1;
}

/* a random line through u */
static void line_through(mvg_rng *r, const mvg_real u[3], mvg_real l[3])
{
    mvg_real w[3];
    w[0] = u[0] + mvg_rng_range(r, -100, 100);
    w[1] = u[1] + mvg_rng_range(r, -100, 100);
    w[2] = 1;
    mvg_cross3(u, w, l);
}

static double nrm(int n, const mvg_real *a)
{
    double s = 0;
    int i;
    for (i = 0; i < n; i++) s += (double)a[i] * a[i];
    return sqrt(s);
}

static void test_trifocal(void **state)
{
    mvg_rng r;
    mvg_real P[36], X[3 * NP], x[6 * NP], T[27], res[9], u1[3], u2[3], u3[3], l2[3], l3[3], rl;
    int trial, j, i;
    (void)state;
    mvg_rng_seed(&r, 61);
    for (trial = 0; trial < 10; trial++) {
        double worst = 0, moved = 0;
        tu_scene(&r, 3, NP, 5, 0, P, X, x, NULL, NULL, NULL);
        assert_ok(mvg_trifocal_from_cameras(P, P + 12, P + 24, T));
        assert_near(nrm(27, T), 1, TOL(16));
        for (j = 0; j < NP; j++) {
            double sc;
            hom(x, 0, j, u1); hom(x, 1, j, u2); hom(x, 2, j, u3);
            sc = nrm(3, u1) * nrm(3, u2) * nrm(3, u3);
            assert_ok(mvg_trifocal_point_residual(T, u1, u2, u3, res));
            for (i = 0; i < 9; i++) if (fabs((double)res[i]) / sc > worst) worst = fabs((double)res[i]) / sc;
            line_through(&r, u2, l2);
            line_through(&r, u3, l3);
            assert_ok(mvg_trifocal_line_residual(T, u1, l2, l3, &rl));
            if (fabs((double)rl) / (nrm(3, u1) * nrm(3, l2) * nrm(3, l3)) > worst)
                worst = fabs((double)rl) / (nrm(3, u1) * nrm(3, l2) * nrm(3, l3));
            /* a wrong match breaks the constraint */
            u3[0] += 5;
            assert_ok(mvg_trifocal_point_residual(T, u1, u2, u3, res));
            moved += nrm(9, res) / sc;
        }
        assert_le(worst, TOL(1e3));
        assert_true(moved / NP > 1e3 * worst);   /* far above rounding */
    }
    {
        mvg_real Z[12] = {0};
        assert_status(mvg_trifocal_from_cameras(Z, P, P + 12, T), MVG_EDEGENERATE);
        u1[1] = NAN;
        assert_status(mvg_trifocal_point_residual(T, u1, u2, u3, res), MVG_EINVAL);
        assert_status(mvg_trifocal_line_residual(T, u1, l2, l3, &rl), MVG_EINVAL);
    }
}

static void test_quadrifocal(void **state)
{
    mvg_rng r;
    mvg_real P[48], X[3 * NP], x[8 * NP], Q[81], res[81], u[12], l[12], rl;
    int trial, j, v, i;
    (void)state;
    mvg_rng_seed(&r, 62);
    for (trial = 0; trial < 10; trial++) {
        double worst = 0, moved = 0;
        tu_scene(&r, 4, NP, 5, 0, P, X, x, NULL, NULL, NULL);
        assert_ok(mvg_quadrifocal_from_cameras(P, P + 12, P + 24, P + 36, Q));
        assert_near(nrm(81, Q), 1, TOL(16));
        for (j = 0; j < NP; j++) {
            double sc = 1, scl = 1;
            for (v = 0; v < 4; v++) {
                hom(x, v, j, u + 3 * v);
                line_through(&r, u + 3 * v, l + 3 * v);
                sc *= nrm(3, u + 3 * v);
                scl *= nrm(3, l + 3 * v);
            }
            assert_ok(mvg_quadrifocal_point_residual(Q, u, u + 3, u + 6, u + 9, res));
            for (i = 0; i < 81; i++) if (fabs((double)res[i]) / sc > worst) worst = fabs((double)res[i]) / sc;
            assert_ok(mvg_quadrifocal_line_residual(Q, l, l + 3, l + 6, l + 9, &rl));
            if (fabs((double)rl) / scl > worst) worst = fabs((double)rl) / scl;
            u[9] += 5;
            assert_ok(mvg_quadrifocal_point_residual(Q, u, u + 3, u + 6, u + 9, res));
            moved += nrm(81, res) / sc;
        }
        assert_le(worst, TOL(1e3));
        assert_true(moved / NP > 1e3 * worst);   /* far above rounding */
    }
    {
        mvg_real Z[12] = {0};
        assert_status(mvg_quadrifocal_from_cameras(P, Z, P + 12, P + 24, Q), MVG_EDEGENERATE);
        l[0] = INFINITY;
        assert_status(mvg_quadrifocal_line_residual(Q, l, l + 3, l + 6, l + 9, &rl), MVG_EINVAL);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trifocal),
        cmocka_unit_test(test_quadrifocal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

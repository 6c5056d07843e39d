/* tests/test_lm_accel.c - mvg_lm_solve's geodesic acceleration and restart
 * rule (mvg/lm.h steps 7 and 8): their options' checks, the exact arena,
 * a linear model (the acceleration of a linear residual is zero, so the
 * solve ends at the least-squares solution), and the two NIST StRD starts
 * the plain solver loses to a vanishing exponential (MGH17 start 1, BoxBOD
 * start 1), which the acceleration with the restart rule must solve to the
 * certified digits (skipped without $MVG_DATA/nist-strd). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/lm.h"
#include "mvg/nist.h"

#define ARENA (1u << 20)

static void test_options(void **state)
{
    mvg_lm_options o;
    (void)state;
    mvg_lm_options_default(&o);
    assert_int_equal(o.accel, 0);                 /* off by default */
    assert_int_equal(o.restart, 0);
    assert_ok(mvg_lm_options_check(&o));
    o.accel = 2;
    assert_status(mvg_lm_options_check(&o), MVG_EINVAL);
    o.accel = 1;
    assert_ok(mvg_lm_options_check(&o));
    o.accel_alpha = 0;
    assert_status(mvg_lm_options_check(&o), MVG_EINVAL);
    o.accel_alpha = (mvg_real)NAN;
    assert_status(mvg_lm_options_check(&o), MVG_EINVAL);
    o.accel_alpha = MVG_R(0.75);
    o.accel_h = -1;
    assert_status(mvg_lm_options_check(&o), MVG_EINVAL);
    o.accel_h = (mvg_real)INFINITY;
    assert_status(mvg_lm_options_check(&o), MVG_EINVAL);
    o.accel_h = MVG_R(0.1);
    o.restart = -1;
    assert_status(mvg_lm_options_check(&o), MVG_EINVAL);
    o.restart = 1;
    assert_ok(mvg_lm_options_check(&o));
    o.accel = 0;                                  /* alpha, h unchecked when off */
    o.accel_alpha = 0;
    assert_ok(mvg_lm_options_check(&o));
}

/* f(x) = M x (5 x 3), yhat given: a linear least-squares problem. */
static const double lin_M[15] = {1, 2, 0, 0, 1, 3, 4, 0, 1, 1, 1, 1, 2, -1, 5};
static const double lin_y[5] = {1, -2, 3, 0.5, 4};

static int lin_f(void *user, const mvg_real *x, mvg_real *f)
{
    int i, j;
    (void)user;
    for (i = 0; i < 5; i++) {
        f[i] = 0;
        for (j = 0; j < 3; j++) f[i] += (mvg_real)lin_M[i * 3 + j] * x[j];
    }
    return 0;
}

static int lin_j(void *user, const mvg_real *x, mvg_real *J)
{
    int i;
    (void)user;
    (void)x;
    for (i = 0; i < 15; i++) J[i] = (mvg_real)lin_M[i];
    return 0;
}

static void lin_problem(mvg_lm_problem *p, mvg_real *yh)
{
    int i;
    memset(p, 0, sizeof *p);
    for (i = 0; i < 5; i++) yh[i] = (mvg_real)lin_y[i];
    p->n_params = 3;
    p->n_resid = 5;
    p->func = lin_f;
    p->jac = lin_j;
    p->yhat = yh;
}

/* The normal equations M^T M x = M^T y solved directly (Cramer, 3 x 3). */
static void lin_reference(double x[3])
{
    double A[9] = {0}, b[3] = {0}, det, Ai[9];
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (k = 0; k < 5; k++) b[i] += lin_M[k * 3 + i] * lin_y[k];
        for (j = 0; j < 3; j++)
            for (k = 0; k < 5; k++) A[i * 3 + j] += lin_M[k * 3 + i] * lin_M[k * 3 + j];
    }
    Ai[0] = A[4] * A[8] - A[5] * A[7];
    Ai[1] = A[2] * A[7] - A[1] * A[8];
    Ai[2] = A[1] * A[5] - A[2] * A[4];
    Ai[3] = A[5] * A[6] - A[3] * A[8];
    Ai[4] = A[0] * A[8] - A[2] * A[6];
    Ai[5] = A[2] * A[3] - A[0] * A[5];
    Ai[6] = A[3] * A[7] - A[4] * A[6];
    Ai[7] = A[1] * A[6] - A[0] * A[7];
    Ai[8] = A[0] * A[4] - A[1] * A[3];
    det = A[0] * Ai[0] + A[1] * Ai[3] + A[2] * Ai[6];
    assert_true(fabs(det) > 1e-6);
    for (i = 0; i < 3; i++) {
        x[i] = 0;
        for (j = 0; j < 3; j++) x[i] += Ai[i * 3 + j] * b[j] / det;
    }
}

/* Linear residual: the acceleration is zero (to rounding), so the
 * accelerated solve reaches the least-squares solution as the plain one
 * does; the arena query (which includes the QR fallback the data may
 * need) works and one byte short is MVG_ENOMEM with x and the report
 * untouched. */
static void test_linear(void **state)
{
    mvg_lm_problem p;
    mvg_lm_options o;
    mvg_lm_report r, r0;
    mvg_real yh[5], x[3], x0[3] = {10, -7, 3};
    double ref[3];
    tu_arena t;
    size_t need;
    int i, accel;
    (void)state;
    lin_problem(&p, yh);
    lin_reference(ref);
    need = mvg_lm_workspace(&p);
    assert_true(need > 1 && need < SIZE_MAX);
    for (accel = 0; accel < 2; accel++) {
        mvg_lm_options_default(&o);
        o.xtol = o.ftol = o.gtol = 0;                 /* to working precision */
        o.accel = accel;
        o.restart = accel;
        memcpy(x, x0, sizeof x);
        tu_arena_open(&t, need);
        assert_ok(mvg_lm_solve(&p, &o, x, &r, &t.a));
        assert_true(mvg_arena_high_water(&t.a) <= need);   /* need: with the QR fallback */
        tu_arena_close(&t, 0);
        for (i = 0; i < 3; i++)
            assert_near((double)x[i], ref[i], TOL(100) * (1 + fabs(ref[i])));
        assert_true(r.final_cost < r.initial_cost);
        /* one byte short */
        memcpy(x, x0, sizeof x);
        memset(&r, 0x5a, sizeof r);
        r0 = r;
        tu_arena_open(&t, need - 1);
        assert_status(mvg_lm_solve(&p, &o, x, &r, &t.a), MVG_ENOMEM);
        tu_arena_close(&t, 0);
        assert_memory_equal(x, x0, sizeof x);
        assert_memory_equal(&r, &r0, sizeof r);
    }
}

/* MGH17 start 1 and BoxBOD start 1: the plain solver ends on the plateau
 * of a vanished exponential (fewer than 6 digits, RSS far above the
 * certified one); with the acceleration and the restart rule both reach
 * >= 6 digits of every certified parameter and the certified RSS. */
static void test_nist_evaporation(void **state)
{
    static const char *names[2] = {"MGH17", "BoxBOD"};
    static unsigned char buf[ARENA];
    char dir[512];
    int q;
    (void)state;
    if (!tu_data_dir("nist-strd", dir, sizeof dir)) return;
    if (sizeof(mvg_real) != sizeof(double)) {
        printf("  float build: the certified digits need double (skipped)\n");
        return;
    }
    for (q = 0; q < 2; q++) {
        mvg_nist_problem np;
        mvg_lm_problem p;
        mvg_lm_options o;
        mvg_lm_report r;
        mvg_arena a;
        mvg_real x[MVG_NIST_MAX_PARAMS];
        double lre[2];
        int pass, j;
        assert_ok(mvg_nist_load(dir, names[q], &np));
        mvg_nist_lm_problem(&np, &p);
        assert_true(mvg_lm_workspace(&p) <= ARENA);
        for (pass = 0; pass < 2; pass++) {
            mvg_lm_options_default(&o);
            o.xtol = o.ftol = o.gtol = 0;          /* working precision, as test_nist */
            o.max_iter = 10000;
            o.nonfinite_retry = 1;
            o.accel = pass;
            o.restart = pass;
            for (j = 0; j < np.n_params; j++) x[j] = (mvg_real)np.start[0][j];
            mvg_arena_init(&a, buf, sizeof buf);
            (void)mvg_lm_solve(&p, &o, x, &r, &a);
            lre[pass] = 20;
            for (j = 0; j < np.n_params; j++) {
                double l = mvg_nist_lre((double)x[j], np.certified[j]);
                if (l < lre[pass]) lre[pass] = l;
            }
            printf("  %s start 1, %s: %.1f digits, RSS %.6g (certified %.6g), %d iterations\n",
                   names[q], pass ? "acceleration + restart" : "plain", lre[pass],
                   (double)r.final_cost, np.certified_rss, r.iterations);
            if (pass) {
                assert_true(lre[1] >= 6);
                assert_near((double)r.final_cost, np.certified_rss, 1e-6 * np.certified_rss);
            } else {
                assert_true(lre[0] < 6);              /* the documented failure */
                assert_true((double)r.final_cost > 2 * np.certified_rss);
            }
        }
        mvg_nist_free(&np);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_linear),
        cmocka_unit_test(test_nist_evaporation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

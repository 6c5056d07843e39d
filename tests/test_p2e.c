/* tests/test_p2e.c - mvg_recon_p2e (Hartley §7, eq. (5)) on the small
 * dense LM of the opt layer (mvg_lm_small_solve, Hartley §4.2): badly scaled
 * parameters, the workspace bound, the iteration limit; and mvg_refine_lm_small
 * (the geom layer's wrapper of it) on a problem whose columns are 1/eps
 * apart. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/refine.h"

/* as tests/test_recon_stages.c: 1e-8 relative in double, scaled in float */
#define REC_TOL (sizeof(mvg_real) == 8 ? 1e-8 : 1e-8 * (double)MVG_EPS / 2.22e-16 * 30)

static rs_scene S;

/* a start 5% off in K and 10% off in v */
static void p2e_start(mvg_real K[9], mvg_real v[3])
{
    int k;
    for (k = 0; k < 9; k++) K[k] = S.K[k];
    K[0] *= MVG_R(1.05); K[2] -= 25; K[4] *= MVG_R(0.96); K[5] += 15;
    for (k = 0; k < 3; k++) v[k] = S.v[k] * MVG_R(1.1);
}

/* Table 1 scene: cond(J) of eq. (5) ~1e9 (K in px, v ~ 1e-3), J^T J
 * beyond an unscaled Cholesky's pivot test at every damping; from the
 * perturbed start the LM must still reach the truth. */
static void test_p2e_badly_scaled(void **state)
{
    mvg_synth_options o;
    mvg_recon_p2e_report rep;
    mvg_real K[9], v[3];
    tu_arena ta;
    int k;
    (void)state;
    mvg_synth_options_table1(&o);
    rs_make(&S, &o, 2, MVG_R(1e-3));
    p2e_start(K, v);
    tu_arena_open(&ta, mvg_recon_p2e_workspace(S.n));
    assert_ok(mvg_recon_p2e(&S.pr, NULL, K, v, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    assert_le(rs_k_err(K, S.K), REC_TOL);
    for (k = 0; k < 3; k++) assert_near(v[k], S.v[k], REC_TOL * 1e-3);
    assert_le(rep.final_cost, TOL(1e3));
    assert_true(rep.final_cost < rep.initial_cost);
    assert_int_equal(rep.lm_status, MVG_OK);
    assert_true(rep.iterations >= 1 && rep.iterations < 200);
}

/* the query bounds the peak; one byte below the peak: ENOMEM, nothing
 * written, the arena given back */
static void test_p2e_workspace(void **state)
{
    mvg_synth_options o;
    mvg_recon_p2e_report rep;
    mvg_real K[9], v[3], K0[9], v0[3];
    tu_arena ta;
    size_t need, high;
    int k;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 41, MVG_R(1e-3));
    need = mvg_recon_p2e_workspace(S.n);
    assert_true(need > 0 && need != SIZE_MAX);
    assert_true(mvg_recon_p2e_workspace(0) == 0);
    p2e_start(K, v);
    tu_arena_open(&ta, need);
    assert_ok(mvg_recon_p2e(&S.pr, NULL, K, v, &rep, &ta.a));
    high = mvg_arena_high_water(&ta.a);
    assert_true(high <= need);
    tu_arena_close(&ta, 0);
    assert_le(rs_k_err(K, S.K), REC_TOL);

    p2e_start(K, v);
    memcpy(K0, K, sizeof K0);
    memcpy(v0, v, sizeof v0);
    rep.iterations = -7;
    tu_arena_open(&ta, high - 1);
    assert_status(mvg_recon_p2e(&S.pr, NULL, K, v, &rep, &ta.a), MVG_ENOMEM);
    tu_arena_close(&ta, 0);
    for (k = 0; k < 9; k++) assert_true(K[k] == K0[k]);
    for (k = 0; k < 3; k++) assert_true(v[k] == v0[k]);
    assert_int_equal(rep.iterations, -7);
}

/* max_iter = 1: one step, MVG_OK with lm_status MVG_ENOCONV, no worse */
static void test_p2e_iteration_limit(void **state)
{
    mvg_synth_options o;
    mvg_recon_p2e_options po;
    mvg_recon_p2e_report rep;
    mvg_real K[9], v[3];
    tu_arena ta;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 42, MVG_R(1e-3));
    p2e_start(K, v);
    mvg_recon_p2e_options_default(&po);
    po.max_iter = 1;
    tu_arena_open(&ta, mvg_recon_p2e_workspace(S.n));
    assert_ok(mvg_recon_p2e(&S.pr, &po, K, v, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    assert_int_equal(rep.iterations, 1);
    assert_int_equal(rep.lm_status, MVG_ENOCONV);
    assert_true(rep.final_cost <= rep.initial_cost);
    assert_true(rep.initial_cost > 0);
    po.max_iter = 0;
    tu_arena_open(&ta, mvg_recon_p2e_workspace(S.n));
    assert_status(mvg_recon_p2e(&S.pr, &po, K, v, &rep, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

/* r(p) = (a p0 - 1, p1 / a - 2, a p0 + p1 / a - 3.5), a = 1 / sqrt(eps):
 * the diagonal of J^T J spans 1/eps^2, beyond the Cholesky's
 * n eps max-diagonal pivot test unless the columns are scaled.  Least
 * squares: a p0 = 3.5 / 3, p1 / a = 6.5 / 3. */
static int scaled_eval(void *ctx, const mvg_real *p, mvg_real *cost, mvg_real *JtJ,
                       mvg_real *Jtr)
{
    mvg_real a = *(const mvg_real *)ctx, r[3], J[6];
    int i, j, k;
    r[0] = a * p[0] - 1;
    r[1] = p[1] / a - 2;
    r[2] = a * p[0] + p[1] / a - MVG_R(3.5);
    *cost = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    if (!JtJ) return 0;
    J[0] = a; J[1] = 0; J[2] = 0; J[3] = 1 / a; J[4] = a; J[5] = 1 / a;
    for (j = 0; j < 2; j++) {
        Jtr[j] = 0;
        for (i = 0; i < 3; i++) Jtr[j] += J[2 * i + j] * r[i];
        for (k = 0; k < 2; k++) {
            JtJ[2 * j + k] = 0;
            for (i = 0; i < 3; i++) JtJ[2 * j + k] += J[2 * i + j] * J[2 * i + k];
        }
    }
    return 0;
}

static void test_lm_small_scaled_columns(void **state)
{
    mvg_refine_options o;
    mvg_refine_report rep;
    mvg_real a = 1 / MVG_M(sqrt)(MVG_EPS), p[2] = {0, 0}, scratch[MVG_REFINE_LM_SCRATCH(2)];
    (void)state;
    mvg_refine_options_default(&o);
    assert_ok(mvg_refine_lm_small(2, p, scaled_eval, &a, &o, &rep, scratch));
    assert_near(a * p[0], 3.5 / 3, TOL(20));
    assert_near(p[1] / a, 6.5 / 3, TOL(20));
    assert_near(rep.final_cost, 1.0 / 12, TOL(20));  /* 3 (1/6)^2 */
    assert_true(rep.accepted >= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p2e_badly_scaled),
        cmocka_unit_test(test_p2e_workspace),
        cmocka_unit_test(test_p2e_iteration_limit),
        cmocka_unit_test(test_lm_small_scaled_columns),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

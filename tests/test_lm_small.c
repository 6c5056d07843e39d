/* tests/test_lm_small.c - the small dense LM of the opt layer
 * (mvg_lm_small_solve, mvg/lm.h "small LM"): Rosenbrock under both
 * dampings, a rank-deficient Jacobian, a trial where the residual is NaN
 * (a rejected step), a gauge removed by the renorm hook, the stopping
 * tests it shares with mvg_lm_solve, zero size, invalid options, and the
 * arena exact / one byte short. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <limits.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/lm.h"

/* ---------------------------------------------------------------- problems */

/* Rosenbrock: r = (10 (x1 - x0^2), 1 - x0), minimum 0 at (1, 1). */
typedef struct counter {
    int calls, nan_trials, renorms;
} counter;

static int rosen_eval(void *u, const mvg_real *x, mvg_real *cost, mvg_real *N, mvg_real *g)
{
    mvg_real r[2], J[4];
    int i, j;
    ((counter *)u)->calls++;
    r[0] = 10 * (x[1] - x[0] * x[0]);
    r[1] = 1 - x[0];
    *cost = MVG_R(0.5) * (r[0] * r[0] + r[1] * r[1]);
    if (!N) return 0;
    J[0] = -20 * x[0]; J[1] = 10;
    J[2] = -1;         J[3] = 0;
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 2; j++) N[2 * i + j] = J[i] * J[j] + J[2 + i] * J[2 + j];
        g[i] = J[i] * r[0] + J[2 + i] * r[1];
    }
    return 0;
}

/* r = (x0 + x1 - 1, x0 + x1 - 3): J has rank 1 (every column (1, 1)); the
 * minimum C = 1 on the line x0 + x1 = 2. */
static int rank1_eval(void *u, const mvg_real *x, mvg_real *cost, mvg_real *N, mvg_real *g)
{
    mvg_real s = x[0] + x[1], r0 = s - 1, r1 = s - 3;
    (void)u;
    *cost = MVG_R(0.5) * (r0 * r0 + r1 * r1);
    if (!N) return 0;
    N[0] = N[1] = N[2] = N[3] = 2;
    g[0] = g[1] = r0 + r1;
    return 0;
}

/* r = sqrt(x) - 1/10 (minimum x = 1/100): from x = 1 the Gauss-Newton step
 * (-1.8) lands where sqrt is NaN; the eval reports the NaN as the cost
 * (returning 0) so the solver must reject it on the value. */
static int sqrt_eval(void *u, const mvg_real *x, mvg_real *cost, mvg_real *N, mvg_real *g)
{
    counter *c = (counter *)u;
    mvg_real s = MVG_M(sqrt)(x[0]), r = s - MVG_R(0.1), J;
    c->calls++;
    if (!(x[0] >= 0)) c->nan_trials++;
    *cost = MVG_R(0.5) * r * r;
    if (!N) return 0;
    J = 1 / (2 * s);
    N[0] = J * J;
    g[0] = J * r;
    return 0;
}

/* The same with the domain error reported by the return value. */
static int sqrt_eval_rc(void *u, const mvg_real *x, mvg_real *cost, mvg_real *N, mvg_real *g)
{
    if (!(x[0] > 0)) {
        ((counter *)u)->nan_trials++;
        return 1;
    }
    return sqrt_eval(u, x, cost, N, g);
}

/* Direction fit with a scale gauge: r = x / |x| - (0.6, 0.8); J x = 0, so
 * J^T J is singular along x.  The renorm hook puts every trial on |x| = 1. */
static int dir_eval(void *u, const mvg_real *x, mvg_real *cost, mvg_real *N, mvg_real *g)
{
    mvg_real n = MVG_M(sqrt)(x[0] * x[0] + x[1] * x[1]), r[2], J[4];
    const mvg_real t[2] = {MVG_R(0.6), MVG_R(0.8)};
    int i, j;
    (void)u;
    if (!(n > 0)) return 1;
    for (i = 0; i < 2; i++) r[i] = x[i] / n - t[i];
    *cost = MVG_R(0.5) * (r[0] * r[0] + r[1] * r[1]);
    if (!N) return 0;
    /* d(x/|x|)/dx = (I - u u^T) / |x| */
    for (i = 0; i < 2; i++)
        for (j = 0; j < 2; j++) J[2 * i + j] = ((i == j) - x[i] * x[j] / (n * n)) / n;
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 2; j++) N[2 * i + j] = J[i] * J[j] + J[2 + i] * J[2 + j];
        g[i] = J[i] * r[0] + J[2 + i] * r[1];
    }
    return 0;
}

static int unit_renorm(void *u, mvg_real *x)
{
    mvg_real n = MVG_M(sqrt)(x[0] * x[0] + x[1] * x[1]);
    ((counter *)u)->renorms++;
    if (n > 0) { x[0] /= n; x[1] /= n; }
    return 0;
}

/* Exponential fit y = a exp(-b t) + c on 12 exact samples of (2, 0.7, 0.5):
 * a nonlinear problem with a zero-residual minimum. */
static int expfit_eval(void *u, const mvg_real *x, mvg_real *cost, mvg_real *N, mvg_real *g)
{
    mvg_real s = 0, J[3];
    int k, i, j;
    (void)u;
    if (N) { memset(N, 0, 9 * sizeof *N); memset(g, 0, 3 * sizeof *g); }
    for (k = 0; k < 12; k++) {
        mvg_real t = MVG_R(0.5) * (mvg_real)k;
        mvg_real y = 2 * MVG_M(exp)(MVG_R(-0.7) * t) + MVG_R(0.5);
        mvg_real e = MVG_M(exp)(-x[1] * t), r = x[0] * e + x[2] - y;
        s += r * r;
        if (!N) continue;
        J[0] = e; J[1] = -x[0] * t * e; J[2] = 1;
        for (i = 0; i < 3; i++) {
            for (j = 0; j < 3; j++) N[3 * i + j] += J[i] * J[j];
            g[i] += J[i] * r;
        }
    }
    *cost = MVG_R(0.5) * s;
    return isfinite(s) ? 0 : 1;
}

static mvg_real sc(double d) { return (mvg_real)d; }

/* ---------------------------------------------------------------- tests */

static void run_small(int n, mvg_real *x, mvg_lm_small_eval f, void *u,
                      const mvg_lm_small_options *o, mvg_lm_small_report *rep, mvg_status expect)
{
    tu_arena ta;
    size_t q = mvg_lm_small_workspace(n);
    assert_true(q > 0 && q != SIZE_MAX);
    tu_arena_open(&ta, q);
    assert_status(mvg_lm_small_solve(n, x, f, u, o, rep, &ta.a), expect);
    tu_arena_close(&ta, 0);
}

static void test_rosenbrock_both_dampings(void **state)
{
    mvg_lm_small_options o;
    mvg_lm_small_report rh, rg;
    counter c = {0, 0, 0};
    mvg_real xh[2] = {sc(-1.2), 1}, xg[2] = {sc(-1.2), 1};
    double tol = sizeof(mvg_real) == 8 ? 1e-7 : 2e-3;
    (void)state;
    mvg_lm_small_options_default(&o);
    o.max_iter = 500;
    run_small(2, xh, rosen_eval, &c, &o, &rh, MVG_OK);
    o.damping = MVG_LM_DAMP_GAIN_RATIO;
    run_small(2, xg, rosen_eval, &c, &o, &rg, MVG_OK);
    /* both reach the minimum (1, 1), not by the iteration limit */
    assert_true(rh.termination != MVG_LM_MAX_ITER && rg.termination != MVG_LM_MAX_ITER);
    assert_near(xh[0], 1, tol); assert_near(xh[1], 1, 2 * tol);
    assert_near(xg[0], 1, tol); assert_near(xg[1], 1, 2 * tol);
    assert_near(xh[0], xg[0], 2 * tol); assert_near(xh[1], xg[1], 4 * tol);
    assert_true(rh.final_cost < sc(1e-6) * rh.initial_cost);
    assert_true(rg.final_cost < sc(1e-6) * rg.initial_cost);
    assert_near(rh.initial_cost, 12.1, 1e-5);     /* 1/2 (4.4^2 + 2.2^2) */
    assert_true(rh.accepted >= 1 && rh.accepted <= rh.iterations);
    assert_true(rg.accepted >= 1 && rg.accepted <= rg.iterations);
    assert_true(rh.n_eval >= rh.accepted + 1);
}

static void test_expfit_both_dampings(void **state)
{
    mvg_lm_small_options o;
    mvg_lm_small_report rh, rg;
    mvg_real xh[3] = {1, sc(0.3), 0}, xg[3] = {1, sc(0.3), 0};
    double tol = sizeof(mvg_real) == 8 ? 1e-8 : 2e-3;
    int k;
    (void)state;
    mvg_lm_small_options_default(&o);
    o.max_iter = 200;
    run_small(3, xh, expfit_eval, NULL, &o, &rh, MVG_OK);
    o.damping = MVG_LM_DAMP_GAIN_RATIO;
    run_small(3, xg, expfit_eval, NULL, &o, &rg, MVG_OK);
    assert_near(xh[0], 2, tol); assert_near(xh[1], 0.7, tol); assert_near(xh[2], 0.5, tol);
    for (k = 0; k < 3; k++) assert_near(xg[k], xh[k], 2 * tol);
    assert_true(rh.termination != MVG_LM_MAX_ITER && rg.termination != MVG_LM_MAX_ITER);
}

static void test_rank_deficient(void **state)
{
    mvg_lm_small_options o;
    mvg_lm_small_report r;
    mvg_real x[2] = {5, -7};
    double tol = sizeof(mvg_real) == 8 ? 1e-9 : 1e-4;
    (void)state;
    mvg_lm_small_options_default(&o);
    run_small(2, x, rank1_eval, NULL, &o, &r, MVG_OK);
    /* J^T J singular: the damped system still gives a descent step; the
     * minimum C = 1 on x0 + x1 = 2, reached with finite x */
    assert_true(isfinite(x[0]) && isfinite(x[1]));
    assert_near(x[0] + x[1], 2, tol);
    assert_near(r.final_cost, 1, tol);
    assert_near(r.initial_cost, 0.5 * (3.0 * 3.0 + 5.0 * 5.0), 1e-5);   /* s = -2 */
    assert_true(r.termination != MVG_LM_MAX_ITER);
    /* the null direction (1, -1) is not moved: Marquardt's step lies in
     * the range of J^T J, so x0 - x1 stays 12 */
    assert_near(x[0] - x[1], 12, 1e3 * tol);
}

static void test_nan_trial_rejected(void **state)
{
    mvg_lm_small_options o;
    mvg_lm_small_report r;
    counter c = {0, 0, 0};
    mvg_real x[1] = {1};
    double tol = sizeof(mvg_real) == 8 ? 1e-10 : 1e-5;
    (void)state;
    mvg_lm_small_options_default(&o);
    run_small(1, x, sqrt_eval, &c, &o, &r, MVG_OK);
    assert_true(c.nan_trials >= 1);             /* the solver met the NaN ... */
    assert_true(r.iterations > r.accepted);     /* ... rejected that trial ... */
    assert_near(x[0], 0.01, tol);               /* ... and still converged */
    assert_true(r.termination != MVG_LM_MAX_ITER && r.termination != MVG_LM_NONFINITE);
    assert_true(isfinite(r.final_cost) && r.final_cost <= 1e-12 * r.initial_cost + 1e-20);

    /* the same with the domain error as a nonzero return */
    c.nan_trials = 0;
    x[0] = 1;
    run_small(1, x, sqrt_eval_rc, &c, &o, &r, MVG_OK);
    assert_true(c.nan_trials >= 1);
    assert_near(x[0], 0.01, tol);

    /* NaN at the start: MVG_EDEGENERATE, x untouched */
    x[0] = -1;
    c.nan_trials = 0;
    run_small(1, x, sqrt_eval_rc, &c, &o, &r, MVG_EDEGENERATE);
    assert_true(x[0] == -1);
}

static void test_renorm_gauge(void **state)
{
    mvg_lm_small_options o;
    mvg_lm_small_report r;
    counter c = {0, 0, 0};
    mvg_real x[2] = {3, -1};
    double tol = sizeof(mvg_real) == 8 ? 1e-10 : 1e-5;
    (void)state;
    mvg_lm_small_options_default(&o);
    o.renorm = unit_renorm;
    o.user = &c;
    run_small(2, x, dir_eval, NULL, &o, &r, MVG_OK);
    assert_true(c.renorms >= r.iterations && r.iterations >= 1);
    assert_near(x[0], 0.6, tol);
    assert_near(x[1], 0.8, tol);
    assert_near(x[0] * x[0] + x[1] * x[1], 1, 10 * (double)MVG_EPS);
}

static int stop_at_2(void *u, int iter, mvg_real cost)
{
    counter *c = (counter *)u;
    (void)iter; (void)cost;
    return ++c->calls >= 2;
}

static void test_callbacks_and_tests(void **state)
{
    mvg_lm_small_options o;
    mvg_lm_small_report r;
    counter c = {0, 0, 0};
    mvg_real x[2] = {sc(-1.2), 1}, x1[2], cost;
    (void)state;
    /* the progress callback stops the run after its second call: x is the
     * second accepted point (the cost the callback saw) */
    mvg_lm_small_options_default(&o);
    o.progress = stop_at_2;
    o.user = &c;
    run_small(2, x, rosen_eval, &(counter){0, 0, 0}, &o, &r, MVG_ECALLBACK);
    assert_int_equal(r.termination, MVG_LM_USER_STOP);
    assert_int_equal(r.accepted, 2);
    rosen_eval(&c, x, &cost, NULL, NULL);
    assert_true(cost == r.final_cost);

    /* iteration limit: one trial, MAX_ITER, status MVG_OK */
    mvg_lm_small_options_default(&o);
    o.max_iter = 1;
    x[0] = sc(-1.2); x[1] = 1;
    run_small(2, x, rosen_eval, &c, &o, &r, MVG_OK);
    assert_int_equal(r.iterations, 1);
    assert_int_equal(r.termination, MVG_LM_MAX_ITER);
    /* max_iter 0: nothing tried, x untouched */
    o.max_iter = 0;
    x1[0] = x[0]; x1[1] = x[1];
    run_small(2, x, rosen_eval, &c, &o, &r, MVG_OK);
    assert_int_equal(r.iterations, 0);
    assert_true(x[0] == x1[0] && x[1] == x1[1]);

    /* zero cost at the start: C == 0 test, no trial */
    mvg_lm_small_options_default(&o);
    x[0] = 1; x[1] = 1;
    run_small(2, x, rosen_eval, &c, &o, &r, MVG_OK);
    assert_int_equal(r.termination, MVG_LM_CONV_SMALL_COST);
    assert_int_equal(r.iterations, 0);

    /* the gradient test at a stationary point of a nonzero residual: the
     * rank-deficient problem on its minimum line */
    x[0] = 1; x[1] = 1;
    run_small(2, x, rank1_eval, NULL, &o, &r, MVG_OK);
    assert_int_equal(r.termination, MVG_LM_CONV_GRAD);
    assert_int_equal(r.iterations, 0);
    /* ... which gtol = 0 turns off: the zero step ends it by the
     * increment test instead */
    o.gtol = 0;
    run_small(2, x, rank1_eval, NULL, &o, &r, MVG_OK);
    assert_int_equal(r.termination, MVG_LM_CONV_STEP);
    assert_int_equal(r.accepted, 0);
    assert_true(x[0] == 1 && x[1] == 1);
}

static void test_invalid_and_zero_size(void **state)
{
    mvg_lm_small_options o;
    mvg_lm_small_report r;
    mvg_real x[2] = {sc(-1.2), 1}, buf[MVG_LM_SMALL_SCRATCH(2)];
    counter c = {0, 0, 0};
    tu_arena ta;
    (void)state;
    assert_int_equal(mvg_lm_small_workspace(0), 0);
    assert_int_equal(mvg_lm_small_workspace(-1), 0);
    assert_true(mvg_lm_small_workspace(INT_MAX) == SIZE_MAX);   /* ~2^63 reals */
    tu_arena_open(&ta, mvg_lm_small_workspace(2));
    memset(&r, 0x5a, sizeof r);
    assert_status(mvg_lm_small_solve(0, x, rosen_eval, &c, NULL, &r, &ta.a), MVG_EINVAL);
    assert_status(mvg_lm_small_solve(2, NULL, rosen_eval, &c, NULL, &r, &ta.a), MVG_EINVAL);
    assert_status(mvg_lm_small_solve(2, x, NULL, &c, NULL, &r, &ta.a), MVG_EINVAL);
    assert_status(mvg_lm_small_solve(2, x, rosen_eval, &c, NULL, &r, NULL), MVG_EINVAL);
    assert_status(mvg_lm_small_solve_buf(2, x, rosen_eval, &c, NULL, &r, NULL), MVG_EINVAL);
    mvg_lm_small_options_default(&o);
    o.lambda_up = 1;
    assert_status(mvg_lm_small_solve(2, x, rosen_eval, &c, &o, &r, &ta.a), MVG_EINVAL);
    mvg_lm_small_options_default(&o);
    o.ftol = (mvg_real)NAN;
    assert_status(mvg_lm_small_options_check(&o), MVG_EINVAL);
    mvg_lm_small_options_default(&o);
    o.min_gain = 1;
    assert_status(mvg_lm_small_options_check(&o), MVG_EINVAL);
    mvg_lm_small_options_default(&o);
    o.lambda0 = 0;
    assert_status(mvg_lm_small_options_check(&o), MVG_EINVAL);
    mvg_lm_small_options_default(&o);
    o.damping = (mvg_lm_small_damping)7;
    assert_status(mvg_lm_small_options_check(&o), MVG_EINVAL);
    mvg_lm_small_options_default(&o);
    assert_ok(mvg_lm_small_options_check(&o));
    assert_status(mvg_lm_small_options_check(NULL), MVG_EINVAL);
    /* nothing was written by the failed calls */
    assert_true(x[0] == sc(-1.2) && x[1] == 1);
    assert_int_equal(c.calls, 0);
    {
        unsigned char z[sizeof r];
        memset(z, 0x5a, sizeof z);
        assert_memory_equal(&r, z, sizeof r);
    }
    tu_arena_close(&ta, 0);
    /* the caller-scratch entry gives the arena entry's answer */
    {
        mvg_real y[2] = {sc(-1.2), 1};
        mvg_lm_small_report r2;
        assert_ok(mvg_lm_small_solve_buf(2, y, rosen_eval, &c, NULL, &r2, buf));
        run_small(2, x, rosen_eval, &c, NULL, &r, MVG_OK);
        assert_true(x[0] == y[0] && x[1] == y[1]);
        assert_int_equal(r.iterations, r2.iterations);
    }
}

static void test_arena_one_byte_short(void **state)
{
    mvg_real x[3] = {1, sc(0.3), 0};
    mvg_lm_small_report r;
    size_t q = mvg_lm_small_workspace(3);
    tu_arena ta;
    (void)state;
    /* one block of the scratch's reals, rounded up to MVG_ALIGN */
    assert_true(q >= MVG_LM_SMALL_SCRATCH(3) * sizeof(mvg_real) &&
                q < MVG_LM_SMALL_SCRATCH(3) * sizeof(mvg_real) + MVG_ALIGN);
    tu_arena_open(&ta, q - 1);
    memset(&r, 0x5a, sizeof r);
    assert_status(mvg_lm_small_solve(3, x, expfit_eval, NULL, NULL, &r, &ta.a), MVG_ENOMEM);
    assert_true(x[0] == 1 && x[1] == sc(0.3) && x[2] == 0);
    assert_true(r.iterations == 0x5a5a5a5a);
    tu_arena_close(&ta, 0);
    tu_arena_open(&ta, q);
    assert_ok(mvg_lm_small_solve(3, x, expfit_eval, NULL, NULL, &r, &ta.a));
    assert_true(r.accepted >= 1);
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rosenbrock_both_dampings),
        cmocka_unit_test(test_expfit_both_dampings),
        cmocka_unit_test(test_rank_deficient),
        cmocka_unit_test(test_nan_trial_rejected),
        cmocka_unit_test(test_renorm_gauge),
        cmocka_unit_test(test_callbacks_and_tests),
        cmocka_unit_test(test_invalid_and_zero_size),
        cmocka_unit_test(test_arena_one_byte_short),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_ba_gnstop.c - the bundle adjuster's second cost test for
 * nearly Gauss-Newton steps (mvg_ba_options gn_ftol / gn_lambda / gn_xtol,
 * ba.h): off by default (the same bits as without the fields), gated by
 * the damping, the gain ratio and the step length, and where it stops the
 * answer is the converged one to the tolerance it states. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/ba.h"

/* A small scene: C cameras that only translate (t, 3 parameters), P
 * points (3), one shared focal length f (1); u = f (X + t)_xy / (X + t)_z
 * seen by every camera, Gaussian noise sigma. */
#define GS_C 6
#define GS_P 40
#define GS_NX (1 + 3 * GS_C + 3 * GS_P)

typedef struct gscene {
    mvg_real x0[GS_NX], xt[GS_NX];
    mvg_ba_obs obs[GS_C * GS_P];
    unsigned char fixc[GS_C];
    mvg_ba_problem pb;
} gscene;

static int gs_project(void *user, int k, int cam, int pt, const mvg_real *sh,
                      const mvg_real *c, const mvg_real *X, mvg_real pred[2],
                      mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    mvg_real f = sh[0], p[3], iz;
    int q;
    (void)user; (void)k; (void)cam; (void)pt;
    for (q = 0; q < 3; q++) p[q] = X[q] + c[q];
    if (!(p[2] > 0)) return 1;
    iz = 1 / p[2];
    pred[0] = f * p[0] * iz;
    pred[1] = f * p[1] * iz;
    if (!Jc) return 0;
    Js[0] = p[0] * iz;
    Js[1] = p[1] * iz;
    /* d pred / d p, the same for the camera's t and the point */
    Jc[0] = f * iz; Jc[1] = 0; Jc[2] = -f * p[0] * iz * iz;
    Jc[3] = 0; Jc[4] = f * iz; Jc[5] = -f * p[1] * iz * iz;
    for (q = 0; q < 6; q++) Jp[q] = Jc[q];
    return 0;
}

static void gs_make(gscene *s, mvg_real sigma, uint64_t seed)
{
    mvg_rng r;
    int i, j, n = 0;
    mvg_rng_seed(&r, seed);
    s->xt[0] = 800;
    for (j = 0; j < GS_C; j++) {
        s->xt[1 + 3 * j] = MVG_R(0.4) * (mvg_real)j - 1;
        s->xt[2 + 3 * j] = mvg_rng_range(&r, MVG_R(-0.3), MVG_R(0.3));
        s->xt[3 + 3 * j] = 5 + mvg_rng_range(&r, MVG_R(-0.5), MVG_R(0.5));
    }
    for (i = 0; i < 3 * GS_P; i++)
        s->xt[1 + 3 * GS_C + i] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
    for (i = 0; i < GS_P; i++)
        for (j = 0; j < GS_C; j++) {
            mvg_ba_obs *o = &s->obs[n++];
            mvg_real u[2] = {0, 0};
            assert_int_equal(gs_project(NULL, 0, j, i, s->xt, s->xt + 1 + 3 * j,
                                        s->xt + 1 + 3 * GS_C + 3 * i, u, NULL, NULL, NULL), 0);
            o->cam = j;
            o->point = i;
            o->x[0] = u[0] + sigma * mvg_rng_gauss(&r);
            o->x[1] = u[1] + sigma * mvg_rng_gauss(&r);
        }
    memcpy(s->x0, s->xt, sizeof s->x0);
    s->x0[0] *= MVG_R(1.05);
    for (i = 1; i < GS_NX; i++) s->x0[i] += mvg_rng_range(&r, MVG_R(-0.03), MVG_R(0.03));
    memset(s->fixc, 0, sizeof s->fixc);
    s->fixc[0] = s->fixc[1] = 1;               /* the gauge: two cameras held */
    memset(&s->pb, 0, sizeof s->pb);
    s->pb.n_cams = GS_C;
    s->pb.n_points = GS_P;
    s->pb.shared_dim = 1;
    s->pb.cam_dim = 3;
    s->pb.point_dim = 3;
    s->pb.n_obs = n;
    s->pb.obs = s->obs;
    s->pb.project = gs_project;
    s->pb.fixed_cams = s->fixc;
}

static mvg_status gs_solve(const gscene *s, const mvg_ba_options *o, mvg_real *x,
                           mvg_ba_report *rep)
{
    tu_arena t;
    size_t need = mvg_ba_workspace(&s->pb, o);
    mvg_status st;
    assert_true(need > 0 && need < SIZE_MAX);
    tu_arena_open(&t, need);
    memcpy(x, s->x0, sizeof s->x0);
    st = mvg_ba_solve(&s->pb, o, x, rep, &t.a);
    tu_arena_close(&t, 0);
    return st;
}

/* The fields' defaults are off, and out-of-range values are refused. */
static void test_options(void **state)
{
    mvg_ba_options o;
    (void)state;
    mvg_ba_options_default(&o);
    assert_true(o.gn_ftol == 0 && o.gn_lambda == 0 && o.gn_xtol == 0);
    assert_ok(mvg_ba_options_check(&o));
    o.gn_ftol = -1;
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
    o.gn_ftol = (mvg_real)NAN;
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
    mvg_ba_options_default(&o);
    o.gn_lambda = -MVG_R(1e-9);
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
    mvg_ba_options_default(&o);
    o.gn_xtol = (mvg_real)INFINITY;
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
    mvg_ba_options_default(&o);
    o.gn_xtol = -1;
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
}

/* The test stops a run early only when every gate passes: with any one
 * closed (gn_lambda below every damping used, gn_xtol 0, gn_ftol 0) the
 * run is the plain one bit for bit; with all open it ends sooner (fewer
 * solves: the reference goes on until no step lowers the cost), by
 * MVG_BA_CONV_COST, at the converged cost to gn_ftol and at the converged
 * parameters to the step gate's size. */
static void test_gates(void **state)
{
    static gscene s;
    mvg_real xr[GS_NX], x[GS_NX];
    mvg_ba_options o, og;
    mvg_ba_report rr, r;
    double xn = 0, dmax = 0;
    int i, g;
    (void)state;
    gs_make(&s, 1, 5);
    mvg_ba_options_default(&o);
    o.ftol = 0;                              /* the reference: to rounding */
    o.xtol = 0;
    o.gtol = 0;
    o.max_iter = 60;
    assert_ok(gs_solve(&s, &o, xr, &rr));
    assert_true(rr.iterations >= 4);          /* the test has steps to save */
    for (g = 0; g < 3; g++) {                 /* one gate closed at a time */
        og = o;
        og.gn_ftol = 1;                       /* (every decrease passes) */
        og.gn_lambda = MVG_R(1e30);
        og.gn_xtol = 1;
        if (g == 0) og.gn_lambda = o.lambda0 / MVG_R(1e30);
        if (g == 1) og.gn_xtol = 0;
        if (g == 2) og.gn_ftol = 0;
        (void)gs_solve(&s, &og, x, &r);
        assert_int_equal(r.iterations, rr.iterations);
        assert_int_equal(r.termination, rr.termination);
        assert_memory_equal(x, xr, sizeof x);
    }
    og = o;
    /* (float: gates above its rounding, which a step reaches first) */
    og.gn_ftol = MVG_EPS > 1e-10 ? MVG_R(1e-4) : MVG_R(1e-8);
    og.gn_lambda = MVG_R(1e-5);
    og.gn_xtol = MVG_EPS > 1e-10 ? MVG_R(1e-3) : MVG_R(1e-6);
    assert_ok(gs_solve(&s, &og, x, &r));
    assert_int_equal(r.termination, MVG_BA_CONV_COST);
    assert_true(r.iterations <= rr.iterations);   /* fewer linear solves */
    assert_true(r.n_solves < rr.n_solves);
    assert_true(r.final_cost >= rr.final_cost * (1 - TOL(100)));
    assert_true(r.final_cost - rr.final_cost <= (double)og.gn_ftol * (double)r.final_cost +
                                                TOL(100) * rr.final_cost);
    for (i = 0; i < GS_NX; i++) {
        xn += (double)xr[i] * (double)xr[i];
        if (fabs((double)(x[i] - xr[i])) > dmax) dmax = fabs((double)(x[i] - xr[i]));
    }
    /* the last step was at most gn_xtol |x|, and a Gauss-Newton rate
     * takes the rest in far less */
    assert_true(dmax <= (double)og.gn_xtol * sqrt(xn));
}

/* gn_check (dense): the run ends on an undamped Gauss-Newton solve (not
 * taken) whose gain is below the gates, at the point it was formed, the
 * converged one to the gates; mvg_ba_solve_cov's
 * covariance from that factorization is mvg_ba_shared_covariance's at the
 * returned x bit for bit (the same matrix).  A run that ends otherwise
 * gives no covariance (cov_ok 0, cov untouched) and is the run without
 * the checks, step for step.  Bad arguments, a workspace one byte short. */
static void test_check_cov(void **state)
{
    static gscene s;
    mvg_real xr[GS_NX], x[GS_NX], cov[1] = {-7}, ref[1] = {-1};
    mvg_ba_options o, og;
    mvg_ba_report rr, r;
    tu_arena t;
    size_t need;
    int ok = -1, i;
    double xn = 0, dmax = 0;
    (void)state;
    gs_make(&s, 1, 9);
    mvg_ba_options_default(&o);
    o.ftol = 0;
    o.xtol = 0;
    o.gtol = 0;
    o.max_iter = 60;
    assert_ok(gs_solve(&s, &o, xr, &rr));
    og = o;
    og.gn_ftol = MVG_EPS > 1e-10 ? MVG_R(1e-4) : MVG_R(1e-8);
    og.gn_lambda = MVG_R(1e-4);
    og.gn_xtol = MVG_EPS > 1e-10 ? MVG_R(1e-3) : MVG_R(1e-6);
    og.gn_check = 1;
    og.gn_peek = 1;                          /* a check after every such step */
    need = mvg_ba_solve_cov_workspace(&s.pb, s.pb.n_obs, &og);
    assert_true(need > mvg_ba_workspace(&s.pb, &og) && need < SIZE_MAX);
    memcpy(x, s.x0, sizeof x);
    tu_arena_open(&t, need - 1);                 /* one byte short */
    assert_status(mvg_ba_solve_cov(&s.pb, &og, x, &r, cov, &ok, &t.a), MVG_ENOMEM);
    tu_arena_close(&t, 0);
    assert_memory_equal(x, s.x0, sizeof x);
    assert_true(cov[0] == -7 && ok == -1);
    tu_arena_open(&t, need);
    assert_status(mvg_ba_solve_cov(&s.pb, &og, x, &r, NULL, &ok, &t.a), MVG_EINVAL);
    assert_status(mvg_ba_solve_cov(&s.pb, &og, x, &r, cov, NULL, &t.a), MVG_EINVAL);
    og.gn_check = 2;
    assert_status(mvg_ba_solve_cov(&s.pb, &og, x, &r, cov, &ok, &t.a), MVG_EINVAL);
    og.gn_check = 1;
    assert_ok(mvg_ba_solve_cov(&s.pb, &og, x, &r, cov, &ok, &t.a));
    tu_arena_close(&t, 0);
    assert_int_equal(ok, 1);
    assert_int_equal(r.termination, MVG_BA_CONV_COST);
    assert_true(r.n_solves < rr.n_solves);
    assert_true(cov[0] > 0);
    need = mvg_ba_shared_covariance_workspace(&s.pb, s.pb.n_obs, NULL);
    tu_arena_open(&t, need);
    assert_ok(mvg_ba_shared_covariance(&s.pb, NULL, x, 1, ref, &t.a));
    tu_arena_close(&t, 0);
    assert_memory_equal(cov, ref, sizeof cov);
    for (i = 0; i < GS_NX; i++) {
        xn += (double)xr[i] * (double)xr[i];
        if (fabs((double)(x[i] - xr[i])) > dmax) dmax = fabs((double)(x[i] - xr[i]));
    }
    assert_true(dmax <= (double)og.gn_xtol * sqrt(xn));
    /* without the check's gates passing (gn_xtol 0): no covariance, and
     * the run is the plain one bit for bit, each check one solve more */
    og.gn_xtol = 0;
    cov[0] = -7;
    memcpy(x, s.x0, sizeof x);
    need = mvg_ba_solve_cov_workspace(&s.pb, s.pb.n_obs, &og);
    tu_arena_open(&t, need);
    (void)mvg_ba_solve_cov(&s.pb, &og, x, &r, cov, &ok, &t.a);
    tu_arena_close(&t, 0);
    assert_int_equal(ok, 0);
    assert_true(cov[0] == -7);
    assert_memory_equal(x, xr, sizeof x);
    assert_int_equal(r.iterations, rr.iterations);
    assert_int_equal(r.termination, rr.termination);
    assert_true(r.n_solves > rr.n_solves);
    assert_int_equal(r.n_solves - rr.n_solves, r.n_rejected - rr.n_rejected);
}

/* trial_jacobian (Hartley's rule, dense): the same run bit for bit, each
 * trial point up to the first rejected one evaluated with its Jacobian (no
 * cost-only pass), so a step taken needs no pass of its own; 0 or 1 only. */
static void test_trial_jacobian(void **state)
{
    static gscene s;
    mvg_real xr[GS_NX], x[GS_NX];
    mvg_ba_options o;
    mvg_ba_report rr, r;
    (void)state;
    gs_make(&s, 1, 13);
    mvg_ba_options_default(&o);
    o.ftol = MVG_EPS > 1e-10 ? MVG_R(1e-5) : MVG_R(1e-12);
    assert_ok(gs_solve(&s, &o, xr, &rr));
    assert_true(rr.n_evals > 0);
    o.trial_jacobian = 1;
    assert_ok(gs_solve(&s, &o, x, &r));
    assert_memory_equal(x, xr, sizeof x);
    assert_int_equal(r.iterations, rr.iterations);
    assert_int_equal(r.n_solves, rr.n_solves);
    assert_true(r.final_cost == rr.final_cost);
    if (r.n_rejected == 0) assert_int_equal(r.n_evals, 0);   /* (else cost-only after it) */
    assert_true(r.n_evals < rr.n_evals);
    /* the start, one per trial, one again after a rejected trial (at
     * most): a pass less per step taken, one more per trial rejected */
    assert_true(r.n_jacobians <= 1 + r.n_solves + r.n_rejected);
    assert_true(r.n_jacobians + r.n_evals <=
                rr.n_jacobians + rr.n_evals - r.iterations + 1 + 2 * rr.n_rejected);
    if (rr.n_rejected == 0) assert_true(r.n_jacobians + r.n_evals < rr.n_jacobians + rr.n_evals);
    o.trial_jacobian = 2;
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_gates),
        cmocka_unit_test(test_check_cov),
        cmocka_unit_test(test_trial_jacobian),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_ba_bal.c - BAL reader and bundle adjustment on the BAL data
 * (../shared/data/bal), plus dense vs CHOLMOD back ends (WITH_CHOLMOD=1).
 * Native only (mvg/bal_io.h is in libmvgio). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <unistd.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/ba.h"
#include "mvg/bal_io.h"
#include "../tools/bal_model.h"

static int bal_path(const char *file, char *buf, size_t len)
{
    char dir[512];
    if (!tu_data_dir("bal", dir, sizeof dir)) return 0;
    snprintf(buf, len, "%s/%s", dir, file);
    return 1;
}

static void bal_problem(const mvg_bal *b, mvg_ba_problem *pb)
{
    memset(pb, 0, sizeof *pb);
    pb->n_cams = b->n_cams;
    pb->n_points = b->n_points;
    pb->cam_dim = 9;
    pb->point_dim = 3;
    pb->n_obs = b->n_obs;
    pb->obs = b->obs;
    pb->project = bal_ba_project;
}

static mvg_status solve(const mvg_ba_problem *pb, const mvg_ba_options *o,
                        mvg_real *x, mvg_ba_report *rep)
{
    tu_arena t;
    size_t need = mvg_ba_workspace(pb, o);
    mvg_status st;
    assert_true(need > 0 && need < SIZE_MAX);
    tu_arena_open(&t, need);
    st = mvg_ba_solve(pb, o, x, rep, &t.a);
    tu_arena_close(&t, 0);
    return st;
}

/* max |J^T r| of the BAL cost at x, from bal_project's Jacobians: the
 * gradient, computed independently of the solver. */
static double bal_grad_inf(const mvg_ba_problem *pb, const mvg_real *x)
{
    size_t nx = mvg_ba_n_params(pb), i;
    double *g = (double *)calloc(nx, sizeof(double)), gm = 0;
    int k, q;
    assert_non_null(g);
    for (k = 0; k < pb->n_obs; k++) {
        const mvg_ba_obs *ob = &pb->obs[k];
        const mvg_real *cam = x + 9 * (size_t)ob->cam;
        const mvg_real *X = x + 9 * (size_t)pb->n_cams + 3 * (size_t)ob->point;
        mvg_real u[2], Jc[18], Jp[6];
        double r0, r1;
        assert_int_equal(bal_project(cam, X, u, Jc, Jp), 0);
        r0 = (double)u[0] - (double)ob->x[0];
        r1 = (double)u[1] - (double)ob->x[1];
        for (q = 0; q < 9; q++)
            g[9 * (size_t)ob->cam + q] += (double)Jc[q] * r0 + (double)Jc[9 + q] * r1;
        for (q = 0; q < 3; q++)
            g[9 * (size_t)pb->n_cams + 3 * (size_t)ob->point + q] +=
                (double)Jp[q] * r0 + (double)Jp[3 + q] * r1;
    }
    for (i = 0; i < nx; i++)
        if (fabs(g[i]) > gm) gm = fabs(g[i]);
    free(g);
    return gm;
}

/* Sizes and initial costs as listed in the data README. */
static void test_bal_read_costs(void **state)
{
    static const struct { const char *f; int c, p, n; double cost; } t[] = {
        {"problem-49-7776-pre.txt", 49, 7776, 31843, 8.509125e+05},
        {"problem-21-11315-pre.txt", 21, 11315, 36455, 4.413239e+06},
        {"dubrovnik-3-7-pre.txt", 3, 7, 19, 2.764220e+03},
        {"dubrovnik-1-1-pre.txt", 1, 1, 1, 6.331642e+01},
    };
    char path[1200];
    size_t i;
    (void)state;
    if (!bal_path("", path, sizeof path)) return;
    for (i = 0; i < sizeof t / sizeof t[0]; i++) {
        mvg_bal b;
        mvg_ba_problem pb;
        mvg_real c;
        bal_path(t[i].f, path, sizeof path);
        assert_ok(mvg_bal_read(path, &b));
        assert_int_equal(b.n_cams, t[i].c);
        assert_int_equal(b.n_points, t[i].p);
        assert_int_equal(b.n_obs, t[i].n);
        bal_problem(&b, &pb);
        assert_ok(mvg_ba_cost(&pb, NULL, b.x, &c));
        /* README gives 7 digits; float sums carry ~1e-5 */
        assert_near(c, t[i].cost, t[i].cost * (5e-7 + TOL(100)));
        mvg_bal_free(&b);
    }
}

static void test_bal_read_errors(void **state)
{
    static const char *bad[] = {
        "2 1 1\n0 0 1.0 2.0\n",                     /* too few parameters */
        "1 1 1\n0 1 1.0 2.0\n",                     /* point index out of range */
        "x 1 1\n",                                  /* bad header */
        "1 1 1\n0 0 1.0 nan 0 0 0 0 0 0 1 0 0 1 2 3\n",
        /* found by the fuzzer: 300 million observations declared in a
         * 38-byte file must be refused before anything is sized from them */
        "2\n 2 300032807\n0.1\n0.1\n00.1\n0.1\n1\n",
        "100000000 100000000 1000000000\n",
    };
    char tmpl[] = "/tmp/mvg_bal_XXXXXX";
    mvg_bal b;
    size_t i;
    int fd;
    (void)state;
    assert_status(mvg_bal_read("/nonexistent/bal.txt", &b), MVG_EIO);
    assert_null(b.obs);
    assert_status(mvg_bal_read(NULL, &b), MVG_EINVAL);
    assert_status(mvg_bal_read("x", NULL), MVG_EINVAL);
    fd = mkstemp(tmpl);
    assert_true(fd >= 0);
    close(fd);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        FILE *f = fopen(tmpl, "w");
        assert_non_null(f);
        fputs(bad[i], f);
        fclose(f);
        assert_status(mvg_bal_read(tmpl, &b), MVG_EPARSE);
        assert_null(b.x);
    }
    remove(tmpl);
    mvg_bal_free(NULL);
}

/* The 3-camera Dubrovnik subset: two orders of magnitude of the cost go in
 * the first iterations. */
static void test_bal_dubrovnik(void **state)
{
    char path[1200];
    mvg_bal b;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    mvg_real c;
    (void)state;
    if (!bal_path("dubrovnik-3-7-pre.txt", path, sizeof path)) return;
    assert_ok(mvg_bal_read(path, &b));
    bal_problem(&b, &pb);
    mvg_ba_options_default(&o);
    o.max_iter = 10;
    (void)solve(&pb, &o, b.x, &rep);
    assert_true(rep.iterations <= 10);
    assert_ok(mvg_ba_cost(&pb, &o, b.x, &c));
    assert_near(c, rep.final_cost, TOL(10) * rep.final_cost);
    assert_le(rep.final_cost, 1e-3 * rep.initial_cost);
    mvg_bal_free(&b);
}

/* A subset of the Ladybug problem (cameras 0..ncam-1 and the points they
 * see at least twice), renumbered. */
static void ladybug_subset(const mvg_bal *b, int ncam, mvg_bal *s)
{
    int *cnt = (int *)calloc((size_t)b->n_points, sizeof(int));
    int *newid = (int *)malloc(sizeof(int) * (size_t)b->n_points);
    int k, p, np = 0, no = 0;
    assert_non_null(cnt);
    assert_non_null(newid);
    for (k = 0; k < b->n_obs; k++)
        if (b->obs[k].cam < ncam) cnt[b->obs[k].point]++;
    for (p = 0; p < b->n_points; p++) newid[p] = cnt[p] >= 2 ? np++ : -1;
    s->n_cams = ncam;
    s->n_points = np;
    s->obs = (mvg_ba_obs *)malloc(sizeof(mvg_ba_obs) * (size_t)b->n_obs);
    s->x = (mvg_real *)malloc(sizeof(mvg_real) * (9 * (size_t)ncam + 3 * (size_t)np));
    assert_non_null(s->obs);
    assert_non_null(s->x);
    for (k = 0; k < b->n_obs; k++)
        if (b->obs[k].cam < ncam && newid[b->obs[k].point] >= 0) {
            s->obs[no] = b->obs[k];
            s->obs[no].point = newid[b->obs[k].point];
            no++;
        }
    s->n_obs = no;
    memcpy(s->x, b->x, sizeof(mvg_real) * 9 * (size_t)ncam);
    for (p = 0; p < b->n_points; p++)
        if (newid[p] >= 0)
            memcpy(s->x + 9 * ncam + 3 * newid[p], b->x + 9 * b->n_cams + 3 * p,
                   3 * sizeof(mvg_real));
    free(cnt);
    free(newid);
}

/* The BAL file in the data folder, or (ncam > 0) its first ncam cameras'
 * subset. */
static void bal_load(const char *file, int ncam, mvg_bal *s)
{
    char path[1200];
    mvg_bal b;
    assert_true(bal_path(file, path, sizeof path));
    assert_ok(mvg_bal_read(path, &b));
    if (ncam > 0) {
        ladybug_subset(&b, ncam, s);
        mvg_bal_free(&b);
    } else {
        *s = b;
    }
}

static void test_bal_ladybug_subset(void **state)
{
    char path[1200];
    mvg_bal b, s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    (void)state;
    if (!bal_path("problem-49-7776-pre.txt", path, sizeof path)) return;
    assert_ok(mvg_bal_read(path, &b));
    ladybug_subset(&b, 8, &s);
    assert_true(s.n_points > 500 && s.n_obs > 2000);
    bal_problem(&s, &pb);
    mvg_ba_options_default(&o);
    o.max_iter = 12;
    (void)solve(&pb, &o, s.x, &rep);
    assert_true(rep.iterations <= 12);
    assert_le(rep.final_cost, 0.05 * rep.initial_cost);
    mvg_bal_free(&s);
    mvg_bal_free(&b);
}

/* Dense and CHOLMOD back ends give the same costs (1e-9 relative) on the
 * Ladybug subset and the full Trafalgar problem's first iterations. */
static void test_dense_vs_cholmod(void **state)
{
#ifdef MVG_WITH_CHOLMOD
    static const char *files[] = {"problem-49-7776-pre.txt", "dubrovnik-3-7-pre.txt"};
    char path[1200];
    size_t f;
    (void)state;
    if (!bal_path(files[0], path, sizeof path)) return;
    for (f = 0; f < 2; f++) {
        mvg_bal s;
        mvg_ba_problem pb;
        mvg_ba_options o;
        mvg_ba_report rd, rc;
        mvg_real *x2;
        size_t nx;
        bal_load(files[f], f == 0 ? 6 : 0, &s);
        bal_problem(&s, &pb);
        nx = mvg_ba_n_params(&pb);
        x2 = (mvg_real *)malloc(sizeof(mvg_real) * nx);
        assert_non_null(x2);
        memcpy(x2, s.x, sizeof(mvg_real) * nx);
        mvg_ba_options_default(&o);
        o.max_iter = 8;
        (void)solve(&pb, &o, s.x, &rd);
        o.solver = MVG_BA_CHOLMOD;
        (void)solve(&pb, &o, x2, &rc);
        assert_int_equal(rd.iterations, rc.iterations);
        assert_int_equal(rd.n_solves, rc.n_solves);
        assert_near(rd.initial_cost, rc.initial_cost, 0);
        assert_near(rd.final_cost, rc.final_cost, 1e-9 * rd.final_cost);
        assert_true(rd.final_cost < 0.5 * rd.initial_cost);
        free(x2);
        mvg_bal_free(&s);
    }
#else
    (void)state;
    printf("[  SKIP    ] dense vs CHOLMOD: build with WITH_CHOLMOD=1\n");
#endif
}

/* Hartley's damping and the gain ratio's (Nielsen) from the same start,
 * run to tight tolerances: the same minimum (final cost to 1e-9 relative
 * in double), the gradient there, computed from bal_project, down by
 * orders of magnitude, the reported cost the cost at the returned x, and
 * the step counts adding up (every formed system is a step taken or
 * rejected). */
static void test_damping_same_minimum(void **state)
{
    /* (not dubrovnik-3-7: 38 residuals, 48 unknowns, a manifold of zero
     * cost - the gain ratio reaches 1e-26 there in ~100 steps, Hartley's
     * factors crawl, 4e-5 after 300) */
    static const char *files[] = {"problem-49-7776-pre.txt", "problem-21-11315-pre.txt"};
    char path[1200];
    size_t f;
    (void)state;
    if (!bal_path(files[0], path, sizeof path)) return;
    for (f = 0; f < sizeof files / sizeof files[0]; f++) {
        mvg_bal s;
        mvg_ba_problem pb;
        mvg_ba_options o;
        mvg_ba_report r[2];
        mvg_real *x[2];
        size_t nx;
        double g0, gf[2];
        int m;
        bal_load(files[f], f == 0 ? 8 : 0, &s);
        bal_problem(&s, &pb);
        nx = mvg_ba_n_params(&pb);
        g0 = bal_grad_inf(&pb, s.x);
        for (m = 0; m < 2; m++) {
            mvg_real c;
            x[m] = (mvg_real *)malloc(sizeof(mvg_real) * nx);
            assert_non_null(x[m]);
            memcpy(x[m], s.x, sizeof(mvg_real) * nx);
            mvg_ba_options_default(&o);
            o.damping = m ? MVG_BA_DAMP_GAIN_RATIO : MVG_BA_DAMP_HARTLEY;
            o.max_iter = 300;
            o.ftol = MVG_EPS > 1e-10 ? MVG_R(1e-6) : MVG_R(1e-10);
            o.xtol = 0;
            o.gtol = 0;
            (void)solve(&pb, &o, x[m], &r[m]);
            assert_ok(mvg_ba_cost(&pb, &o, x[m], &c));
            assert_near(c, r[m].final_cost, TOL(100) * r[m].final_cost);
            assert_int_equal(r[m].n_solves, r[m].iterations + r[m].n_rejected +
                             (r[m].termination == MVG_BA_CONV_STEP));
            assert_true(r[m].n_linear_solves <= r[m].n_solves && r[m].n_linear_solves > 0);
            assert_true(r[m].final_cost < 0.1 * r[m].initial_cost);
            gf[m] = bal_grad_inf(&pb, x[m]);
            printf("  %s %s: cost %.12g, %d accepted, %d rejected, %d linear solves, "
                   "|g| %.3g -> %.3g\n", files[f], m ? "gain" : "hartley",
                   (double)r[m].final_cost, r[m].iterations, r[m].n_rejected,
                   r[m].n_linear_solves, g0, gf[m]);
        }
        /* float: the 8-camera subset is a long, flat valley (gauge and
         * radial-distortion freedoms) that single precision does not
         * finish: 791.03 vs 791.12 */
        assert_near(r[1].final_cost, r[0].final_cost,
                    (MVG_EPS > 1e-10 ? 1e-3 : 1e-7) * r[0].final_cost);
        for (m = 0; m < 2; m++) {
            assert_le(gf[m], (MVG_EPS > 1e-10 ? 1e-2 : 1e-5) * g0);
            free(x[m]);
        }
        mvg_bal_free(&s);
    }
}

/* The three reduced-system back ends (dense, CG with the stored Jacobian
 * and a tight residual target, CHOLMOD when built) from the same start on
 * Trafalgar-21, the gain ratio run to tight tolerances: the same minimum,
 * final costs within 1e-9 relative in double (1e-4 in float, whose CG
 * target is 1e-4), each the cost at its returned x.  (Not the Ladybug
 * subsets: their flat gauge/distortion valley ends the runs 3e-8 apart at
 * ftol 1e-10.) */
static void test_backends_same_minimum(void **state)
{
    char path[1200];
    (void)state;
    if (!bal_path("problem-21-11315-pre.txt", path, sizeof path)) return;
    {
        mvg_bal s;
        mvg_ba_problem pb;
        mvg_ba_report r[3];
        mvg_real *x;
        size_t nx;
        int m, nm = 2;
#ifdef MVG_WITH_CHOLMOD
        nm = 3;
#endif
        bal_load("problem-21-11315-pre.txt", 0, &s);
        bal_problem(&s, &pb);
        nx = mvg_ba_n_params(&pb);
        x = (mvg_real *)malloc(sizeof(mvg_real) * nx);
        assert_non_null(x);
        for (m = 0; m < nm; m++) {
            mvg_ba_options o;
            mvg_real c;
            memcpy(x, s.x, sizeof(mvg_real) * nx);
            mvg_ba_options_default(&o);
            o.damping = MVG_BA_DAMP_GAIN_RATIO;
            o.max_iter = 300;
            o.ftol = MVG_EPS > 1e-10 ? MVG_R(1e-6) : MVG_R(1e-10);
            o.xtol = 0;
            o.gtol = 0;
            o.solver = m == 0 ? MVG_BA_DENSE : m == 1 ? MVG_BA_CG : MVG_BA_CHOLMOD;
            o.cg_store_jacobian = 1;
            o.cg_tol = MVG_EPS > 1e-10 ? MVG_R(1e-4) : MVG_R(1e-12);
            (void)solve(&pb, &o, x, &r[m]);
            assert_ok(mvg_ba_cost(&pb, &o, x, &c));
            assert_near(c, r[m].final_cost, TOL(100) * r[m].final_cost);
            assert_true(r[m].final_cost < 0.1 * r[m].initial_cost);
            printf("  trafalgar-21, %s: cost %.15g, %d iterations, %d linear solves, %d CG iterations\n",
                   m == 0 ? "dense" : m == 1 ? "CG" : "CHOLMOD",
                   (double)r[m].final_cost, r[m].iterations, r[m].n_linear_solves,
                   r[m].cg_iterations);
            if (m > 0)
                assert_near(r[m].final_cost, r[0].final_cost,
                            (MVG_EPS > 1e-10 ? 1e-4 : 1e-9) * r[0].final_cost);
        }
        free(x);
        mvg_bal_free(&s);
    }
}

/* The gain ratio with a stored Jacobian (dense, CHOLMOD) evaluates each
 * trial point with its Jacobian rows (no cost-only pass) and, after a
 * rejected step, the current point's rows again (ba.c, spec): project()
 * calls with and without Jacobians match the report's counters, steps are
 * rejected here (a tiny lambda0: Gauss-Newton steps first), and the cost
 * reached is the cost at the x returned. */
static long trial_calls[2];
static int count_project(void *user, int k, int cam, int pt, const mvg_real *sh,
                         const mvg_real *c, const mvg_real *X, mvg_real pred[2],
                         mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    trial_calls[Jc != NULL]++;
    return bal_ba_project(user, k, cam, pt, sh, c, X, pred, Js, Jc, Jp);
}

static void test_gain_ratio_trial_rows(void **state)
{
    char path[1200];
    mvg_bal b;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report r;
    mvg_real c, *x0;
    size_t nx;
    int m;
    (void)state;
    if (!bal_path("dubrovnik-3-7-pre.txt", path, sizeof path)) return;
    assert_ok(mvg_bal_read(path, &b));
    bal_problem(&b, &pb);
    pb.project = count_project;
    nx = mvg_ba_n_params(&pb);
    x0 = (mvg_real *)malloc(nx * sizeof(mvg_real));
    assert_non_null(x0);
    memcpy(x0, b.x, nx * sizeof(mvg_real));
    for (m = 0; m < 3; m++) {
        mvg_ba_options_default(&o);
        o.damping = m == 2 ? MVG_BA_DAMP_HARTLEY : MVG_BA_DAMP_GAIN_RATIO;
        o.lambda0 = MVG_R(1e-9);
        o.max_iter = 50;
#ifdef MVG_WITH_CHOLMOD
        if (m == 1) o.solver = MVG_BA_CHOLMOD;
#else
        if (m == 1) o.solver = MVG_BA_CG;       /* no trial rows: cost-only */
        o.cg_store_jacobian = 1;
#endif
        memcpy(b.x, x0, nx * sizeof(mvg_real));
        trial_calls[0] = trial_calls[1] = 0;
        (void)solve(&pb, &o, b.x, &r);
        print_message("%s %s: %d steps, %d rejected, %d Jacobian and %d cost passes\n",
                      m == 2 ? "Hartley" : "gain ratio", o.solver == MVG_BA_CG ? "CG" : "direct",
                      r.iterations, r.n_rejected, r.n_jacobians, r.n_evals);
        assert_true(r.n_rejected > 0);
        assert_int_equal(trial_calls[0], (long)r.n_evals * b.n_obs);
        assert_int_equal(trial_calls[1], (long)r.n_jacobians * b.n_obs);
        if (o.damping == MVG_BA_DAMP_GAIN_RATIO && o.solver != MVG_BA_CG) {
            assert_int_equal(r.n_evals, 0);
            /* the start, one per trial point (every step taken had one),
             * one again after each rejected trial followed by a solve */
            assert_true(r.n_jacobians >= 1 + r.iterations);
            assert_true(r.n_jacobians <= 1 + 2 * r.n_solves);
        } else {                                /* a cost pass per trial point */
            assert_true(r.n_evals >= r.iterations && r.n_evals <= r.n_solves);
        }
        assert_ok(mvg_ba_cost(&pb, &o, b.x, &c));
        assert_near(c, r.final_cost, TOL(10) * r.final_cost + 1e-30);
        assert_le(r.final_cost, 1e-3 * r.initial_cost);
    }
    free(x0);
    mvg_bal_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bal_read_costs),
        cmocka_unit_test(test_bal_read_errors),
        cmocka_unit_test(test_bal_dubrovnik),
        cmocka_unit_test(test_gain_ratio_trial_rows),
        cmocka_unit_test(test_bal_ladybug_subset),
        cmocka_unit_test(test_dense_vs_cholmod),
        cmocka_unit_test(test_damping_same_minimum),
        cmocka_unit_test(test_backends_same_minimum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

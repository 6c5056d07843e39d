/* tests/test_lp_margin.c - mvg_lp_margin (the margin LP of Hartley §9)
 * against mvg_lp_solve on the same problems: random feasible, infeasible
 * (optimum 0) and capped instances, the cheiral LPs of synthetic projective
 * reconstructions; every returned (pi, delta) is checked itself.  Hard
 * cases: n = 0, 1, duplicated / identical / multiple rows, many rows tight
 * at the optimum, badly scaled rows, d = 1 and d = 8, bad input, workspace
 * one byte short, iteration cap and callback. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/lp.h"
#include "mvg/lp_margin.h"
#include "mvg/mat3.h"

/* both solvers work to 0.1 sqrt(eps) of the terms' size */
#define STOL (100.0 * sqrt((double)MVG_EPS))
#define MAXN 400
#define MAXD MVG_LP_MARGIN_DMAX

static mvg_real Abuf[MAXN * MAXD];
static rs_scene S;

/* 1 + max_r sum_k |a_rk pi_k|: the size of the terms at pi */
static double term_scale(int n, int d, const mvg_real *A, int lda, const mvg_real *pi)
{
    double sc = 1;
    int r, k;
    for (r = 0; r < n; r++) {
        double s = 1;
        for (k = 0; k < d; k++) s += fabs((double)A[(size_t)r * lda + k] * (double)pi[k]);
        if (s > sc) sc = s;
    }
    return sc;
}

/* (pi, delta) itself: box, every row, delta <= 1 and attained */
static void check_point(int n, int d, const mvg_real *A, int lda, const mvg_real *pi,
                        mvg_real delta)
{
    double dmin = 1, tol = STOL * term_scale(n, d, A, lda, pi);
    int r, k;
    for (k = 0; k < d; k++) assert_le(fabs((double)pi[k]), 1.0);
    assert_le(delta, 1.0);
    for (r = 0; r < n; r++) {
        double s = 0;
        for (k = 0; k < d; k++) s += (double)A[(size_t)r * lda + k] * (double)pi[k];
        assert_le((double)delta - s, tol);
        if (s < dmin) dmin = s;
    }
    assert_near(delta, dmin, tol);
}

/* the general LP on the same problem: the optimum delta */
static double general_delta(int n, int d, const mvg_real *A, int lda, int *iters)
{
    static mvg_real G[MAXN * (MAXD + 1)], lo[MAXN], up[MAXN];
    mvg_real c[MAXD + 1], clo[MAXD + 1], cup[MAXD + 1], x[MAXD + 1];
    mvg_lp_problem p;
    mvg_lp_report rep;
    tu_arena t;
    int r, k;
    for (r = 0; r < n; r++) {
        for (k = 0; k < d; k++) G[r * (d + 1) + k] = A[(size_t)r * lda + k];
        G[r * (d + 1) + d] = -1;
        lo[r] = 0;
        up[r] = MVG_LP_INF;
    }
    for (k = 0; k <= d; k++) {
        c[k] = k == d;
        clo[k] = k == d ? -MVG_LP_INF : -1;
        cup[k] = 1;
    }
    memset(&p, 0, sizeof p);
    p.rows = n; p.cols = d + 1; p.A = G; p.lda = d + 1; p.c = c;
    p.row_lo = lo; p.row_up = up; p.col_lo = clo; p.col_up = cup; p.maximize = 1;
    tu_arena_open(&t, mvg_lp_workspace(n, d + 1));
    assert_ok(mvg_lp_solve(&p, NULL, x, NULL, NULL, &rep, &t.a));
    tu_arena_close(&t, 0);
    if (iters) *iters = rep.iterations;
    return (double)x[d];
}

/* mvg_lp_margin in a canary arena of exactly the advertised size, the point
 * checked, the optimum compared with the general LP's; returns delta */
static double solve_check(int n, int d, const mvg_real *A, int lda, mvg_lp_margin_report *rep)
{
    mvg_lp_margin_options o;
    mvg_lp_margin_report r, rb;
    mvg_real pi[MAXD], delta;
    tu_arena t;
    double ref;
    tu_arena_open(&t, mvg_lp_margin_workspace(n, d));
    assert_ok(mvg_lp_margin(n, d, A, lda, NULL, pi, &delta, &r, &t.a));
    assert_int_equal(r.status, MVG_OK);
    assert_true(r.delta == delta);
    assert_true(r.bland <= r.degenerate && r.degenerate <= r.iterations);
    check_point(n, d, A, lda, pi, delta);
    ref = general_delta(n, d, A, lda, NULL);
    assert_near(delta, ref, STOL * term_scale(n, d, A, lda, pi));
    /* Bland's rule throughout: the same optimum */
    mvg_lp_margin_options_default(&o);
    o.bland = 1;
    assert_ok(mvg_lp_margin(n, d, A, lda, &o, pi, &delta, &rb, &t.a));
    tu_arena_close(&t, 0);
    assert_int_equal(rb.bland, rb.iterations);
    check_point(n, d, A, lda, pi, delta);
    assert_near(delta, ref, STOL * term_scale(n, d, A, lda, pi));
    if (rep) *rep = r;
    return (double)r.delta;
}

/* rows u + spread * noise around a random unit u: feasible with delta > 0
 * for small spread, infeasible (delta* = 0) once they surround the origin */
static void random_rows(mvg_rng *g, int n, int d, mvg_real spread, mvg_real *A, int lda)
{
    mvg_real u[MAXD], nu = 0;
    int r, k;
    for (k = 0; k < d; k++) {
        u[k] = mvg_rng_gauss(g);
        nu += u[k] * u[k];
    }
    nu = MVG_M(sqrt)(nu);
    for (r = 0; r < n; r++)
        for (k = 0; k < d; k++)
            A[(size_t)r * lda + k] = u[k] / nu + spread * mvg_rng_range(g, MVG_R(-1.0), MVG_R(1.0));
}

static void test_random(void **state)
{
    static const int ns[] = {1, 3, 10, 40, 200};
    mvg_rng g;
    mvg_lp_margin_report rep;
    int d, i, pos = 0, zero = 0, capped = 0;
    (void)state;
    mvg_rng_seed(&g, 7);
    for (d = 1; d <= MAXD; d++)
        for (i = 0; i < 5; i++) {
            int sp;
            for (sp = 0; sp < 3; sp++) {
                mvg_real spread = sp == 0 ? MVG_R(0.3) : (sp == 1 ? MVG_R(1.0) : MVG_R(4.0));
                double dl;
                random_rows(&g, ns[i], d, spread, Abuf, d + 1);
                dl = solve_check(ns[i], d, Abuf, d + 1, &rep);
                assert_true(rep.iterations <= 10 * (ns[i] + 2 * d + 2) + 100);
                if (dl > STOL) pos++;
                else zero++;
                if (dl > 1 - STOL) capped++;
            }
        }
    /* every kind came up */
    assert_true(pos > 20 && zero > 10 && capped > 3);
}

/* rows with their negations: the optimum is delta = 0 exactly */
static void test_infeasible(void **state)
{
    mvg_rng g;
    int d, r, k;
    (void)state;
    mvg_rng_seed(&g, 11);
    for (d = 1; d <= MAXD; d++) {
        int n = 6 * d;
        tu_rand_mat(&g, n / 2, d, Abuf, d);
        for (r = 0; r < n / 2; r++)
            for (k = 0; k < d; k++) Abuf[(n / 2 + r) * d + k] = -Abuf[r * d + k];
        assert_near(solve_check(n, d, Abuf, d, NULL), 0, STOL);
    }
}

/* few rows, all leaning the same way: capped at delta = 1 */
static void test_capped(void **state)
{
    static const mvg_real A1[] = {5, 0, 0, 3, 1, 0, 4, -1, 2};
    mvg_lp_margin_report rep;
    (void)state;
    assert_near(solve_check(1, 3, A1, 3, &rep), 1, STOL);
    assert_near(solve_check(3, 3, A1, 3, &rep), 1, STOL);
}

static void test_small_n(void **state)
{
    static const mvg_real a[] = {0.5, -0.25, 0.125};
    mvg_lp_margin_report rep;
    mvg_real pi[3], delta;
    tu_arena t;
    (void)state;
    /* n = 0: nothing to satisfy, delta = 1 at the start, A may be NULL */
    tu_arena_open(&t, mvg_lp_margin_workspace(0, 3));
    assert_ok(mvg_lp_margin(0, 3, NULL, 3, NULL, pi, &delta, &rep, &t.a));
    tu_arena_close(&t, 0);
    assert_true(delta == 1);
    assert_int_equal(rep.iterations, 0);
    /* n = 1: delta* = min(1, ||a||_1) = 0.875 */
    assert_near(solve_check(1, 3, a, 3, NULL), 0.875, STOL);
    /* a zero row pins delta at 0 */
    {
        static const mvg_real z[] = {0, 0, 0, 1, 2, 3};
        assert_near(solve_check(2, 3, z, 3, NULL), 0, STOL);
    }
}

/* d = 1: rows are scalars; delta* = min(1, max over pi of min a_r pi) */
static void test_d1(void **state)
{
    static const mvg_real pos[] = {0.5, 2, 0.25}, mixed[] = {0.5, -0.75, 2};
    static const mvg_real neg[] = {-0.5, -0.125, -2};
    (void)state;
    assert_near(solve_check(3, 1, pos, 1, NULL), 0.25, STOL);
    assert_near(solve_check(3, 1, neg, 1, NULL), 0.125, STOL);
    assert_near(solve_check(3, 1, mixed, 1, NULL), 0, STOL);
}

/* duplicated rows, all rows identical, rows that are positive multiples */
static void test_repeated_rows(void **state)
{
    mvg_rng g;
    int d, r, k;
    (void)state;
    mvg_rng_seed(&g, 13);
    for (d = 2; d <= 5; d++) {
        int n = 30;
        double base;
        random_rows(&g, 10, d, MVG_R(0.5), Abuf, d);
        base = solve_check(10, d, Abuf, d, NULL);
        for (r = 10; r < n; r++)                    /* each row 3 times */
            for (k = 0; k < d; k++) Abuf[r * d + k] = Abuf[(r % 10) * d + k];
        assert_near(solve_check(n, d, Abuf, d, NULL), base, STOL);
        for (r = 0; r < n; r++)                     /* all identical */
            for (k = 0; k < d; k++) Abuf[r * d + k] = Abuf[k];
        solve_check(n, d, Abuf, d, NULL);
        for (r = 0; r < n; r++)                     /* multiples 1/8 .. 4 */
            for (k = 0; k < d; k++)
                Abuf[r * d + k] = mvg_ldexp(Abuf[k], r % 6 - 3);
        solve_check(n, d, Abuf, d, NULL);
    }
}

/* n rows (cos t, sin t, 1/2) around the circle: every row is tight at the
 * optimum pi = (0, 0, 1), delta* = 1/2 - maximal degeneracy; also with
 * integer rows (many ties in every ratio test) */
static void test_degenerate(void **state)
{
    mvg_lp_margin_report rep;
    mvg_rng g;
    int n, r, k;
    (void)state;
    for (n = 4; n <= 64; n *= 2) {
        for (r = 0; r < n; r++) {
            mvg_real t = MVG_R(6.283185307179586) * (mvg_real)r / (mvg_real)n;
            Abuf[3 * r] = MVG_M(cos)(t);
            Abuf[3 * r + 1] = MVG_M(sin)(t);
            Abuf[3 * r + 2] = MVG_R(0.5);
        }
        assert_near(solve_check(n, 3, Abuf, 3, &rep), 0.5, STOL);
        assert_true(rep.degenerate > 0);
    }
    mvg_rng_seed(&g, 17);
    for (r = 0; r < 200; r++)
        for (k = 0; k < 5; k++)
            Abuf[5 * r + k] = (mvg_real)((int)(mvg_rng_uniform(&g) * 3) - 1) + (k == 4);
    solve_check(200, 5, Abuf, 5, &rep);
}

/* rows scaled by 2^-20 .. 2^20 (2^-8 .. 2^8 in float: beyond that the
 * general LP, the reference, fails in single precision) */
static void test_badly_scaled(void **state)
{
    mvg_rng g;
    int d, r, k, emax = MVG_EPS < 1e-10 ? 20 : 8;
    (void)state;
    if (emax < 20) printf("float build: rows scaled by 2^-8 .. 2^8 only\n");
    mvg_rng_seed(&g, 19);
    for (d = 2; d <= 6; d++) {
        random_rows(&g, 60, d, MVG_R(0.6), Abuf, d);
        for (r = 0; r < 60; r++) {
            int e = (int)(mvg_rng_uniform(&g) * (mvg_real)(2 * emax + 1)) - emax;
            for (k = 0; k < d; k++) Abuf[r * d + k] = mvg_ldexp(Abuf[r * d + k], e);
        }
        solve_check(60, d, Abuf, d, NULL);
        /* a column scaled instead */
        for (r = 0; r < 60; r++) Abuf[r * d] = mvg_ldexp(Abuf[r * d], emax / 2 + 2);
        solve_check(60, d, Abuf, d, NULL);
    }
}

/* The cheiral LPs (Hartley §9 (7), (8)) of synthetic projective
 * reconstructions, built as mvg_recon_quasi_affine builds them, both signs:
 * the same optimum as the general LP, and the sign of det A' that the scene
 * has gives delta > 0.  Prints the iteration counts of both solvers. */
static void test_cheiral(void **state)
{
    mvg_synth_options o;
    mvg_recon_cheiral_report crep;
    mvg_lp_margin_report rep;
    mvg_real v[3];
    tu_arena ta;
    uint64_t seed;
    int tab, sig, it_m[2] = {0, 0}, it_g[2] = {0, 0}, runs = 0;
    (void)state;
    for (tab = 1; tab <= 2; tab++)
        for (seed = 30; seed < 34; seed++) {
            double best = 0;
            if (tab == 1) mvg_synth_options_table1(&o);
            else mvg_synth_options_table2(&o);
            rs_make(&S, &o, seed, MVG_R(2e-3));
            tu_arena_open(&ta, mvg_recon_quasi_affine_workspace(S.n, S.m, S.tracks.n_obs));
            assert_ok(mvg_recon_quasi_affine(&S.tracks, &S.pr, v, &crep, &ta.a));
            tu_arena_close(&ta, 0);
            for (sig = 0; sig < 2; sig++) {
                int n = 0, i, j, k, gi;
                double dl;
                for (j = 0; j < S.m; j++, n++) {
                    double nx = 0;
                    for (k = 0; k < 4; k++) nx += (double)S.pr.X[4 * j + k] * S.pr.X[4 * j + k];
                    assert_near(nx, 1, TOL(16));      /* stage 2 normalized them */
                    for (k = 0; k < 4; k++) Abuf[4 * n + k] = S.pr.X[4 * j + k];
                }
                for (i = 0; i < S.n; i++, n++) {
                    mvg_real Am[9], adj[9], C[4], nc = 0;
                    const mvg_real *P = S.pr.P + 12 * i;
                    for (j = 0; j < 3; j++)
                        for (k = 0; k < 3; k++) Am[3 * j + k] = P[4 * j + k];
                    mvg_adj3(Am, adj);
                    for (j = 0; j < 3; j++)
                        C[j] = -(adj[3 * j] * P[3] + adj[3 * j + 1] * P[7] +
                                 adj[3 * j + 2] * P[11]);
                    C[3] = mvg_det3(Am);
                    for (k = 0; k < 4; k++) nc += C[k] * C[k];
                    nc = MVG_M(sqrt)(nc);
                    for (k = 0; k < 4; k++) Abuf[4 * n + k] = (sig ? -C[k] : C[k]) / nc;
                }
                dl = solve_check(n, 4, Abuf, 4, &rep);
                general_delta(n, 4, Abuf, 4, &gi);
                /* the stage's own report: the same optimum */
                assert_near(crep.margin[sig], dl, STOL);
                assert_int_equal(crep.lp_iterations[sig], rep.iterations);
                if (dl > best) best = dl;
                if (tab == 2) {
                    it_m[sig] += rep.iterations;
                    it_g[sig] += gi;
                    runs += !sig;
                }
            }
            /* the scene's sign of det A' has a margin beyond the tolerance */
            assert_true(best > (double)rep.tol);
            assert_true(crep.feasible[crep.chosen]);
        }
    printf("cheiral LPs, %d Table 2 scenes, mean iterations (det A' > 0, < 0): "
           "mvg_lp_margin %.1f %.1f, mvg_lp_solve %.1f %.1f\n", runs,
           (double)it_m[0] / runs, (double)it_m[1] / runs, (double)it_g[0] / runs,
           (double)it_g[1] / runs);
}

static int stop_at_2(void *user, int iteration, mvg_real delta)
{
    int *calls = (int *)user;
    (void)delta;
    (*calls)++;
    return iteration >= 2;
}

/* max_iter and the callback stop it; pi and delta are then a feasible
 * point, not the optimum */
static void test_limits(void **state)
{
    mvg_lp_margin_options o;
    mvg_lp_margin_report rep;
    mvg_real pi[4], delta;
    mvg_rng g;
    tu_arena t;
    int calls = 0;
    (void)state;
    mvg_rng_seed(&g, 23);
    random_rows(&g, 100, 4, MVG_R(0.8), Abuf, 4);
    solve_check(100, 4, Abuf, 4, &rep);
    assert_true(rep.iterations > 3);
    tu_arena_open(&t, mvg_lp_margin_workspace(100, 4));
    mvg_lp_margin_options_default(&o);
    o.max_iter = 2;
    assert_status(mvg_lp_margin(100, 4, Abuf, 4, &o, pi, &delta, &rep, &t.a), MVG_ENOCONV);
    assert_int_equal(rep.status, MVG_ENOCONV);
    assert_int_equal(rep.iterations, 2);
    check_point(100, 4, Abuf, 4, pi, delta);
    mvg_lp_margin_options_default(&o);
    o.progress = stop_at_2;
    o.user = &calls;
    assert_status(mvg_lp_margin(100, 4, Abuf, 4, &o, pi, &delta, &rep, &t.a), MVG_ECALLBACK);
    assert_int_equal(calls, 3);
    check_point(100, 4, Abuf, 4, pi, delta);
    tu_arena_close(&t, 0);
}

static void test_bad_input(void **state)
{
    mvg_lp_margin_options o;
    mvg_lp_margin_report rep;
    mvg_real A[8] = {1, 2, 3, 4, 5, 6, 7, 8}, pi[4] = {9, 9, 9, 9}, delta = 9;
    tu_arena t;
    int k;
    (void)state;
    tu_arena_open(&t, mvg_lp_margin_workspace(2, MAXD));
    assert_status(mvg_lp_margin(2, 4, NULL, 4, NULL, pi, &delta, &rep, &t.a), MVG_EINVAL);
    assert_status(mvg_lp_margin(2, 4, A, 4, NULL, NULL, &delta, &rep, &t.a), MVG_EINVAL);
    assert_status(mvg_lp_margin(2, 4, A, 4, NULL, pi, NULL, &rep, &t.a), MVG_EINVAL);
    assert_status(mvg_lp_margin(2, 4, A, 4, NULL, pi, &delta, &rep, NULL), MVG_EINVAL);
    assert_status(mvg_lp_margin(-1, 4, A, 4, NULL, pi, &delta, &rep, &t.a), MVG_EINVAL);
    assert_status(mvg_lp_margin(2, 0, A, 4, NULL, pi, &delta, &rep, &t.a), MVG_EINVAL);
    assert_status(mvg_lp_margin(1, MAXD + 1, A, MAXD + 1, NULL, pi, &delta, &rep, &t.a),
                  MVG_EINVAL);
    assert_status(mvg_lp_margin(2, 4, A, 3, NULL, pi, &delta, &rep, &t.a), MVG_EINVAL);
    assert_status(mvg_lp_margin(MVG_LP_MARGIN_NMAX + 1, 4, A, 4, NULL, pi, &delta, &rep, &t.a),
                  MVG_EINVAL);
    mvg_lp_margin_options_default(&o);
    o.max_iter = -1;
    assert_status(mvg_lp_margin(2, 4, A, 4, &o, pi, &delta, &rep, &t.a), MVG_EINVAL);
    mvg_lp_margin_options_default(&o);
    o.tol = -1;
    assert_status(mvg_lp_margin(2, 4, A, 4, &o, pi, &delta, &rep, &t.a), MVG_EINVAL);
    o.tol = (mvg_real)NAN;
    assert_status(mvg_lp_margin(2, 4, A, 4, &o, pi, &delta, &rep, &t.a), MVG_EINVAL);
    A[6] = (mvg_real)NAN;
    assert_status(mvg_lp_margin(2, 4, A, 4, NULL, pi, &delta, &rep, &t.a), MVG_EINVAL);
    A[6] = (mvg_real)INFINITY;
    assert_status(mvg_lp_margin(2, 4, A, 4, NULL, pi, &delta, &rep, &t.a), MVG_EINVAL);
    A[6] = -(mvg_real)INFINITY;
    assert_status(mvg_lp_margin(2, 4, A, 4, NULL, pi, &delta, &rep, &t.a), MVG_EINVAL);
    /* lda > d: the padding is never read, NaN there is fine */
    A[3] = A[7] = (mvg_real)NAN;
    A[6] = 1;
    assert_ok(mvg_lp_margin(2, 3, A, 4, NULL, pi, &delta, &rep, &t.a));
    for (k = 0; k < 3; k++) assert_true(pi[k] >= -1 && pi[k] <= 1);
    tu_arena_close(&t, 0);
    assert_true(mvg_lp_margin_workspace(-1, 4) == 0);
    assert_true(mvg_lp_margin_workspace(4, 0) == 0);
    assert_true(mvg_lp_margin_workspace(4, MAXD + 1) == 0);
    assert_true(mvg_lp_margin_workspace(MVG_LP_MARGIN_NMAX + 1, 4) == 0);
    /* independent of n, small */
    assert_true(mvg_lp_margin_workspace(5000, 4) == mvg_lp_margin_workspace(0, 4));
    assert_true(mvg_lp_margin_workspace(5000, 4) < 1024);
    mvg_lp_margin_options_default(NULL);
}

/* one byte short: MVG_ENOMEM, nothing written, arena given back */
static void test_workspace(void **state)
{
    mvg_lp_margin_report rep;
    mvg_real pi[4] = {7, 7, 7, 7}, delta = 7;
    mvg_rng g;
    tu_arena t;
    size_t need = mvg_lp_margin_workspace(50, 4);
    int k;
    (void)state;
    mvg_rng_seed(&g, 29);
    random_rows(&g, 50, 4, MVG_R(0.5), Abuf, 4);
    rep.iterations = -5;
    tu_arena_open(&t, need - 1);
    assert_status(mvg_lp_margin(50, 4, Abuf, 4, NULL, pi, &delta, &rep, &t.a), MVG_ENOMEM);
    tu_arena_close(&t, 0);
    for (k = 0; k < 4; k++) assert_true(pi[k] == 7);
    assert_true(delta == 7);
    assert_int_equal(rep.iterations, -5);
    tu_arena_open(&t, need);
    assert_ok(mvg_lp_margin(50, 4, Abuf, 4, NULL, pi, &delta, &rep, &t.a));
    tu_arena_close(&t, 0);
    check_point(50, 4, Abuf, 4, pi, delta);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_infeasible),
        cmocka_unit_test(test_capped),
        cmocka_unit_test(test_small_n),
        cmocka_unit_test(test_d1),
        cmocka_unit_test(test_repeated_rows),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_badly_scaled),
        cmocka_unit_test(test_cheiral),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_workspace),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

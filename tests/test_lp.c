/* tests/test_lp.c - mvg_lp_solve: textbook optima, infeasible, unbounded,
 * Beale's cycling example, redundant equalities, random LPs checked by
 * duality, the cheiral margin LP (Hartley §9), workspace, bad input. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/lp.h"

#define INF MVG_LP_INF
/* solution tolerance: the solver works to 0.1 sqrt(eps) on the scaled data */
#define STOL (100.0 * sqrt((double)MVG_EPS))

static void problem(mvg_lp_problem *p, int m, int n, const mvg_real *A,
                    const mvg_real *c, const mvg_real *rlo, const mvg_real *rup,
                    const mvg_real *clo, const mvg_real *cup, int maximize)
{
    memset(p, 0, sizeof *p);
    p->rows = m; p->cols = n; p->A = A; p->lda = n > 0 ? n : 1; p->c = c;
    p->row_lo = rlo; p->row_up = rup; p->col_lo = clo; p->col_up = cup;
    p->maximize = maximize;
}

/* Solve in a canary arena of exactly the advertised size. */
static mvg_status solve(const mvg_lp_problem *p, const mvg_lp_options *o,
                        mvg_real *x, mvg_real *y, mvg_real *z, mvg_lp_report *rep)
{
    tu_arena t;
    mvg_status st;
    tu_arena_open(&t, mvg_lp_workspace(p->rows, p->cols));
    st = mvg_lp_solve(p, o, x, y, z, rep, &t.a);
    tu_arena_close(&t, 0);
    return st;
}

/* Checks x, y, z: primal feasibility, dual signs, c = A^T y + z and a zero
 * duality gap, all relative to the data; returns the dual objective. */
static double check_kkt(const mvg_lp_problem *p, const mvg_real *x,
                        const mvg_real *y, const mvg_real *z, double obj)
{
    int i, j, m = p->rows, n = p->cols;
    double sgn = p->maximize ? -1 : 1, dobj = p->obj_offset, scale = 1 + fabs(obj);
    for (i = 0; i < m; i++) {
        double act = 0, amax = 1, yi = sgn * y[i];
        for (j = 0; j < n; j++) {
            act += p->A[(size_t)i * p->lda + j] * x[j];
            amax = fmax(amax, fabs(p->A[(size_t)i * p->lda + j] * x[j]));
        }
        assert_le(p->row_lo[i] - act, STOL * amax);
        assert_le(act - p->row_up[i], STOL * amax);
        /* y_i > 0 needs a finite lower side, < 0 a finite upper side */
        if (yi > STOL) { assert_true(p->row_lo[i] > -INF); dobj += y[i] * p->row_lo[i]; }
        else if (yi < -STOL) { assert_true(p->row_up[i] < INF); dobj += y[i] * p->row_up[i]; }
        else if (p->row_lo[i] > -INF) dobj += y[i] * p->row_lo[i];
        else if (p->row_up[i] < INF) dobj += y[i] * p->row_up[i];
    }
    for (j = 0; j < n; j++) {
        double lo = p->col_lo ? p->col_lo[j] : 0, up = p->col_up ? p->col_up[j] : INF;
        double r = p->c[j], rmax = 1 + fabs(r), zj = sgn * z[j];
        assert_le(lo - x[j], STOL * (1 + fabs(lo)));
        assert_le(x[j] - up, STOL * (1 + fabs(up)));
        for (i = 0; i < m; i++) {
            r -= p->A[(size_t)i * p->lda + j] * y[i];
            rmax = fmax(rmax, fabs(p->A[(size_t)i * p->lda + j] * y[i]));
        }
        assert_near(r, z[j], STOL * rmax);
        /* z_j carries the cancellation error of c_j - a_j^T y: sign test
         * relative to the terms' size */
        if (zj > STOL * rmax) { assert_true(lo > -INF); dobj += z[j] * lo; }
        else if (zj < -STOL * rmax) { assert_true(up < INF); dobj += z[j] * up; }
        else if (lo > -INF) dobj += z[j] * lo;
        else if (up < INF) dobj += z[j] * up;
    }
    assert_near(dobj, obj, STOL * scale);
    return dobj;
}

/* Solve, then check the status, the objective, x against xexp (n values)
 * and the KKT conditions. */
static void expect_optimum(const mvg_lp_problem *p, const mvg_lp_options *o, double obj,
                           const double *xexp, mvg_real *x, mvg_real *y, mvg_real *z,
                           mvg_lp_report *rep)
{
    int j;
    assert_ok(solve(p, o, x, y, z, rep));
    assert_int_equal(rep->status, MVG_OK);
    assert_near(rep->objective, obj, TOL(100) * (1 + fabs(obj)));
    for (j = 0; j < p->cols; j++) assert_near(x[j], xexp[j], TOL(100));
    check_kkt(p, x, y, z, (double)rep->objective);
}

/* ------------------------------------------------------------ textbook */

/* max 3x + 5y, x <= 4, 2y <= 12, 3x + 2y <= 18: optimum 36 at (2, 6),
 * duals (0, 3/2, 1) (Hillier & Lieberman's Wyndor example). */
static void test_textbook_max(void **state)
{
    const mvg_real A[] = {1, 0, 0, 2, 3, 2}, c[] = {3, 5};
    const mvg_real lo[] = {-INF, -INF, -INF}, up[] = {4, 12, 18};
    mvg_lp_problem p;
    mvg_real x[2], y[3], z[2];
    mvg_lp_report rep;
    const double xs[] = {2, 6};
    (void)state;
    problem(&p, 3, 2, A, c, lo, up, NULL, NULL, 1);
    expect_optimum(&p, NULL, 36, xs, x, y, z, &rep);
    assert_near(y[0], 0, TOL(100));
    assert_near(y[1], 1.5, TOL(100));
    assert_near(y[2], 1, TOL(100));
    assert_true(rep.iterations > 0);
}

/* Diet problem with >= rows: min 0.6x + 0.35y, 5x + 7y >= 8, 4x + 2y >= 15,
 * 2x + y >= 3: optimum 2.25 at (3.75, 0), dual of row 2 is 0.15. */
static void test_textbook_diet(void **state)
{
    const mvg_real A[] = {5, 7, 4, 2, 2, 1}, c[] = {MVG_R(0.6), MVG_R(0.35)};
    const mvg_real lo[] = {8, 15, 3}, up[] = {INF, INF, INF};
    mvg_lp_problem p;
    mvg_real x[2], y[3], z[2];
    mvg_lp_report rep;
    (void)state;
    mvg_lp_options o;
    int dual;
    problem(&p, 3, 2, A, c, lo, up, NULL, NULL, 0);
    p.obj_offset = 10;
    for (dual = 0; dual < 2; dual++) {     /* c >= 0: the slack basis is dual feasible */
        const double xs[] = {3.75, 0};
        mvg_lp_options_default(&o);
        o.dual = dual;
        expect_optimum(&p, &o, 12.25, xs, x, y, z, &rep);
        assert_near(y[1], 0.15, TOL(100));
        assert_near(z[1], 0.05, TOL(100));
        assert_true(dual ? rep.dual_iterations > 0 : rep.dual_iterations == 0);
    }
}

/* Free and boxed variables, an equality and a range row:
 * min x1 - x2, x1 + x2 = 1, -1 <= x1 - x2 <= 2, x1 in [-2, 3], x2 free.
 * x2 = 1 - x1 gives 2 x1 - 1 with x1 in [0, 1.5]: optimum -1 at (0, 1). */
static void test_textbook_free_range(void **state)
{
    const mvg_real A[] = {1, 1, 1, -1}, c[] = {1, -1};
    const mvg_real lo[] = {1, -1}, up[] = {1, 2};
    const mvg_real clo[] = {-2, -INF}, cup[] = {3, INF};
    mvg_lp_problem p;
    mvg_real x[2], y[2], z[2];
    mvg_lp_report rep;
    const double xs[] = {0, 1};
    (void)state;
    problem(&p, 2, 2, A, c, lo, up, clo, cup, 0);
    expect_optimum(&p, NULL, -1, xs, x, y, z, &rep);
}

/* No rows: the bounds alone decide. No columns: feasible iff 0 is. */
static void test_zero_sizes(void **state)
{
    const mvg_real c[] = {1, -1}, clo[] = {1, 0}, cup[] = {2, 3};
    const mvg_real rlo[] = {-1}, rup[] = {1}, rlo2[] = {1}, rup2[] = {2};
    const mvg_real cf[] = {1}, cflo[] = {-INF}, cfup[] = {INF};
    mvg_lp_problem p;
    mvg_real x[2];
    mvg_lp_report rep;
    (void)state;
    problem(&p, 0, 2, NULL, c, NULL, NULL, clo, cup, 0);
    assert_ok(solve(&p, NULL, x, NULL, NULL, &rep));
    assert_near(rep.objective, -2, TOL(10));
    assert_near(x[0], 1, TOL(10));
    assert_near(x[1], 3, TOL(10));
    problem(&p, 1, 0, NULL, NULL, rlo, rup, NULL, NULL, 0);
    p.obj_offset = 5;
    assert_ok(solve(&p, NULL, NULL, NULL, NULL, &rep));
    assert_near(rep.objective, 5, 0);
    problem(&p, 1, 0, NULL, NULL, rlo2, rup2, NULL, NULL, 0);
    assert_status(solve(&p, NULL, NULL, NULL, NULL, &rep), MVG_EINFEASIBLE);
    problem(&p, 0, 1, NULL, cf, NULL, NULL, cflo, cfup, 0);   /* min x, x free */
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EUNBOUNDED);
}

/* ------------------------------------------------------------ statuses */

static void test_infeasible(void **state)
{
    const mvg_real A[] = {1, 1, 1, 1}, c[] = {1, 1};
    const mvg_real lo[] = {-INF, 2}, up[] = {1, INF};
    const mvg_real A2[] = {1}, c2[] = {1}, lo2[] = {3}, up2[] = {INF}, clo2[] = {0}, cup2[] = {1};
    mvg_lp_problem p;
    mvg_real x[2] = {-7, -7};
    mvg_lp_report rep;
    (void)state;
    mvg_lp_options o;
    problem(&p, 2, 2, A, c, lo, up, NULL, NULL, 0);
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINFEASIBLE);   /* dual path */
    assert_int_equal(rep.status, MVG_EINFEASIBLE);
    assert_true(rep.dual_iterations > 0);
    assert_near(x[0], -7, 0);                      /* untouched */
    mvg_lp_options_default(&o);
    o.dual = 0;                                    /* primal phase 1 */
    assert_status(solve(&p, &o, x, NULL, NULL, &rep), MVG_EINFEASIBLE);
    assert_int_equal(rep.dual_iterations, 0);
    problem(&p, 1, 1, A2, c2, lo2, up2, clo2, cup2, 1);     /* x in [0,1], x >= 3 */
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINFEASIBLE);
}

/* max x + y, x - y <= 1: unbounded along (1, 1). */
static void test_unbounded(void **state)
{
    const mvg_real A[] = {1, -1}, c[] = {1, 1}, lo[] = {-INF}, up[] = {1};
    mvg_lp_problem p;
    mvg_real x[2] = {-7, -7};
    mvg_lp_report rep;
    (void)state;
    problem(&p, 1, 2, A, c, lo, up, NULL, NULL, 1);
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EUNBOUNDED);
    assert_near(x[0], -7, 0);
}

/* Beale (1955): the example on which Dantzig's rule with lowest-index
 * tie-breaking cycles.  min -3/4 x4 + 20 x5 - 1/2 x6 + 6 x7,
 * 1/4 x4 - 8 x5 - x6 + 9 x7 <= 0, 1/2 x4 - 12 x5 - 1/2 x6 + 3 x7 <= 0,
 * x6 <= 1, x >= 0.  Optimum -5/4 at x = (1, 0, 1, 0). */
static void test_beale_cycling(void **state)
{
    const mvg_real A[] = {MVG_R(0.25), -8, -1, 9,  MVG_R(0.5), -12, MVG_R(-0.5), 3,  0, 0, 1, 0};
    const mvg_real c[] = {MVG_R(-0.75), 20, MVG_R(-0.5), 6};
    const mvg_real lo[] = {-INF, -INF, -INF}, up[] = {0, 0, 1};
    mvg_lp_problem p;
    mvg_lp_options o;
    mvg_real x[4], y[3], z[4];
    mvg_lp_report rep;
    int mode;
    (void)state;
    problem(&p, 3, 4, A, c, lo, up, NULL, NULL, 0);
    for (mode = 0; mode < 4; mode++) {
        mvg_lp_options_default(&o);
        if (mode == 1) o.bland = 1;                      /* Bland throughout */
        if (mode == 2) o.stall_limit = 1;                /* perturb at once  */
        if (mode == 3) { o.scale = 0; o.stall_limit = 1; }
        const double xs[] = {1, 0, 1, 0};
        expect_optimum(&p, &o, -1.25, xs, x, y, z, &rep);
        if (mode == 1) assert_int_equal(rep.bland_iterations, rep.iterations);
        assert_true(rep.iterations < 50);
    }
}

/* Minimum of sum_i C[i][perm[i]] over all permutations (brute force). */
static double best_assignment(const mvg_real *C, int k, int i, int used, double acc)
{
    double best = 1e300;
    int j;
    if (i == k) return acc;
    for (j = 0; j < k; j++)
        if (!(used & (1 << j))) {
            double v = best_assignment(C, k, i + 1, used | (1 << j), acc + C[i * k + j]);
            if (v < best) best = v;
        }
    return best;
}

/* A highly degenerate assignment problem (every vertex has K-1 basic
 * variables at zero, costs with many ties), solved under Bland's rule
 * throughout, with the default rule, and with immediate perturbation; the
 * optimum is checked against brute force over all K! permutations. */
static void test_degenerate_assignment(void **state)
{
    enum { K = 6 };
    mvg_real A[2 * K * K * K], c[K * K], lo[2 * K], up[2 * K], x[K * K], y[2 * K], z[K * K];
    mvg_lp_problem p;
    mvg_lp_options o;
    mvg_lp_report rep;
    int i, j, mode;
    double best;
    (void)state;
    memset(A, 0, sizeof A);
    for (i = 0; i < K; i++)
        for (j = 0; j < K; j++) {
            A[(size_t)i * K * K + i * K + j] = 1;          /* row sums */
            A[(size_t)(K + j) * K * K + i * K + j] = 1;    /* column sums */
            c[i * K + j] = (mvg_real)((i * 7 + j * 3) % K + (i == j ? 2 : 0));
        }
    for (i = 0; i < 2 * K; i++) lo[i] = up[i] = 1;
    best = best_assignment(c, K, 0, 0, 0.0);
    problem(&p, 2 * K, K * K, A, c, lo, up, NULL, NULL, 0);
    for (mode = 0; mode < 3; mode++) {
        mvg_lp_options_default(&o);
        o.bland = mode == 1;
        if (mode == 2) o.stall_limit = 1;
        assert_ok(solve(&p, &o, x, y, z, &rep));
        check_kkt(&p, x, y, z, (double)rep.objective);
        assert_near(rep.objective, best, TOL(1000));
    }
}

/* Redundant equalities (rank 2 of 4 rows): x1 + x2 + x3 = 3, twice that,
 * x1 - x2 = 0, and their sum 2 x1 + x3 = 3.  min -x1: x1 = x2 = 1.5. */
static void test_redundant_equalities(void **state)
{
    const mvg_real A[] = {1, 1, 1,  2, 2, 2,  1, -1, 0,  2, 0, 1}, c[] = {-1, 0, 0};
    const mvg_real lo[] = {3, 6, 0, 3}, up[] = {3, 6, 0, 3};
    mvg_lp_problem p;
    mvg_real x[3], y[4], z[3];
    mvg_lp_report rep;
    const double xs[] = {1.5, 1.5, 0};
    (void)state;
    problem(&p, 4, 3, A, c, lo, up, NULL, NULL, 0);
    expect_optimum(&p, NULL, -1.5, xs, x, y, z, &rep);
}

/* ------------------------------------------------------------ random LPs */

/* Random LPs that are primal feasible (a known x0 satisfies every row) and
 * dual feasible (c = A^T y0 + z0 with signs matching the bounds), hence
 * have an optimum; the solution is checked by the KKT conditions and a
 * zero duality gap.  Row types, bound types and a badly scaled row/column
 * vary with the seed. */
static void test_random_duality(void **state)
{
    enum { MMAX = 30, NMAX = 40 };
    mvg_real A[MMAX * NMAX], c[NMAX], rlo[MMAX], rup[MMAX], clo[NMAX], cup[NMAX];
    mvg_real x[NMAX], y[MMAX], z[NMAX], x0[NMAX];
    mvg_rng rng;
    int trial;
    (void)state;
    mvg_rng_seed(&rng, 2024);
    for (trial = 0; trial < 60; trial++) {
        int m = 1 + (int)mvg_rng_below(&rng, MMAX), n = 1 + (int)mvg_rng_below(&rng, NMAX);
        int i, j;
        mvg_lp_problem p;
        mvg_lp_report rep;
        tu_rand_mat(&rng, m, n, A, n);
        for (i = 0; i < m * n; i++)                    /* about 40% zeros */
            if (mvg_rng_uniform(&rng) < MVG_R(0.4)) A[i] = 0;
        if (trial % 3 == 0) {                          /* bad scaling */
            for (j = 0; j < n; j++) A[(size_t)(m / 2) * n + j] *= MVG_R(1e4);
            for (i = 0; i < m; i++) A[(size_t)i * n + n / 2] *= MVG_R(1e-3);
        }
        for (j = 0; j < n; j++) {
            uint32_t t = mvg_rng_below(&rng, 4);
            mvg_real z0 = mvg_rng_range(&rng, MVG_R(0.0), MVG_R(1.0));
            x0[j] = mvg_rng_range(&rng, MVG_R(0.0), MVG_R(2.0));
            if (t == 0) { clo[j] = 0; cup[j] = INF; c[j] = z0; }               /* >= 0 */
            else if (t == 1) { clo[j] = -INF; cup[j] = INF; c[j] = 0; }        /* free */
            else if (t == 2) { clo[j] = -1; cup[j] = 3; c[j] = 2 * z0 - 1; }   /* box */
            else { clo[j] = -INF; cup[j] = 2; c[j] = -z0; }                    /* <= 2 */
        }
        for (i = 0; i < m; i++) {
            uint32_t t = mvg_rng_below(&rng, 4);
            mvg_real act = 0, y0 = mvg_rng_range(&rng, MVG_R(0.0), MVG_R(1.0));
            mvg_real s1 = mvg_rng_range(&rng, MVG_R(0.0), MVG_R(1.0));
            if (mvg_rng_uniform(&rng) < MVG_R(0.3)) s1 = 0;      /* active at x0 */
            for (j = 0; j < n; j++) act += A[(size_t)i * n + j] * x0[j];
            if (t == 0) { rlo[i] = act - s1; rup[i] = INF; }             /* >=, y >= 0 */
            else if (t == 1) { rlo[i] = -INF; rup[i] = act + s1; y0 = -y0; } /* <= */
            else if (t == 2) { rlo[i] = rup[i] = act; y0 = 2 * y0 - 1; }   /* = */
            else { rlo[i] = act - s1; rup[i] = act + 1; y0 = 2 * y0 - 1; } /* range */
            for (j = 0; j < n; j++) c[j] += A[(size_t)i * n + j] * y0;
        }
        problem(&p, m, n, A, c, rlo, rup, clo, cup, trial % 2);
        if (trial % 2) for (j = 0; j < n; j++) c[j] = -c[j];  /* max -(...) */
        assert_ok(solve(&p, NULL, x, y, z, &rep));
        check_kkt(&p, x, y, z, (double)rep.objective);
        assert_le(rep.primal_infeas, STOL);
    }
}

/* Random covering-type LPs min c^T x, c >= 0, x in [0, u] or [0, inf),
 * rows >= b (or ranges) made feasible by a known x0: the slack basis is
 * dual feasible, so the dual simplex runs; its optimum must satisfy the
 * KKT conditions and equal the primal-only one. */
static void test_random_dual(void **state)
{
    enum { MMAX = 40, NMAX = 25 };
    mvg_real A[MMAX * NMAX], c[NMAX], rlo[MMAX], rup[MMAX], clo[NMAX], cup[NMAX];
    mvg_real x[NMAX], y[MMAX], z[NMAX];
    mvg_rng rng;
    int trial;
    (void)state;
    int dual_runs = 0;
    mvg_rng_seed(&rng, 77);
    for (trial = 0; trial < 40; trial++) {
        int m = 1 + (int)mvg_rng_below(&rng, MMAX), n = 1 + (int)mvg_rng_below(&rng, NMAX), i, j;
        mvg_lp_problem p;
        mvg_lp_options o;
        mvg_lp_report rd, rp;
        double od;
        for (j = 0; j < n; j++) {
            c[j] = mvg_rng_range(&rng, MVG_R(0.0), MVG_R(1.0));
            clo[j] = 0;
            cup[j] = j % 3 == 0 ? MVG_R(2.0) : INF;
        }
        for (i = 0; i < m; i++) {
            mvg_real act = 0;
            for (j = 0; j < n; j++) {
                A[(size_t)i * n + j] = mvg_rng_uniform(&rng) < MVG_R(0.5) ? 0 : mvg_rng_range(&rng, MVG_R(-0.5), MVG_R(1.0));
                act += A[(size_t)i * n + j] * MVG_R(1.5);      /* x0 = 1.5 */
            }
            rlo[i] = act - mvg_rng_range(&rng, MVG_R(0.0), MVG_R(0.5));
            rup[i] = i % 4 == 0 ? act + 1 : INF;
        }
        problem(&p, m, n, A, c, rlo, rup, clo, cup, 0);
        assert_ok(solve(&p, NULL, x, y, z, &rd));
        od = check_kkt(&p, x, y, z, (double)rd.objective);
        dual_runs += rd.dual_iterations > 0;
        mvg_lp_options_default(&o);
        o.dual = 0;
        assert_ok(solve(&p, &o, x, y, z, &rp));
        check_kkt(&p, x, y, z, (double)rp.objective);
        assert_near(od, rp.objective, STOL * (1 + fabs((double)rp.objective)));
    }
    assert_true(dual_runs >= 20);
}

/* ------------------------------------------------------------ cheiral LP */

/* Hartley §9 in the shape mvg's recon layer uses it: maximise delta
 * subject to f_i^T v - delta >= g_i, v in R^3 free, delta <= 1 (so the LP
 * is never unbounded).  Rows: unit f_i, g_i = f_i^T v* - s_i with s_i >= 0,
 * so v* has margin min s_i.  Checked: feasibility, dual certificate
 * sum_i y_i f_i = 0, sum y_i = 1 (y <= 0 convention of a max: -y >= 0),
 * zero gap, and delta >= min s_i. */
static void test_cheiral_margin(void **state)
{
    enum { N = 3000 };
    mvg_real *A = malloc(sizeof(mvg_real) * N * 4), *lo = malloc(sizeof(mvg_real) * N);
    mvg_real *up = malloc(sizeof(mvg_real) * N), *y = malloc(sizeof(mvg_real) * N);
    const mvg_real c[4] = {0, 0, 0, 1};
    const mvg_real clo[4] = {-INF, -INF, -INF, -INF}, cup[4] = {INF, INF, INF, 1};
    mvg_real x[4], z[4], vs[3] = {MVG_R(0.3), MVG_R(-1.2), MVG_R(0.7)}, smin = 10;
    mvg_lp_problem p;
    mvg_lp_report rep;
    mvg_rng rng;
    int i, k, run;
    double sy = 0, syf[3] = {0, 0, 0};
    (void)state;
    assert_non_null(A); assert_non_null(lo); assert_non_null(up); assert_non_null(y);
    mvg_rng_seed(&rng, 9);
    for (run = 0; run < 2; run++) {
        for (i = 0; i < N; i++) {
            mvg_real f[3], nn = 0, s;
            for (k = 0; k < 3; k++) f[k] = mvg_rng_gauss(&rng);
            /* run 1: a thin slab of directions (badly conditioned) */
            if (run == 1) f[2] *= MVG_R(0.01);
            for (k = 0; k < 3; k++) nn += f[k] * f[k];
            nn = MVG_M(sqrt)(nn);
            s = run == 0 ? MVG_R(0.05) + mvg_rng_uniform(&rng) : MVG_R(0.002) * mvg_rng_uniform(&rng) + MVG_R(0.001);
            if (s < smin) smin = s;
            lo[i] = -s; up[i] = INF;
            for (k = 0; k < 3; k++) { A[4 * i + k] = f[k] / nn; lo[i] += f[k] / nn * vs[k]; }
            A[4 * i + 3] = -1;
        }
        problem(&p, N, 4, A, c, lo, up, clo, cup, 1);
        {
            /* the primal simplex alone reaches the same margin */
            mvg_lp_options o;
            mvg_lp_report rp;
            mvg_lp_options_default(&o);
            o.dual = 0;
            assert_ok(solve(&p, &o, x, y, z, &rp));
            check_kkt(&p, x, y, z, (double)rp.objective);
            assert_ok(solve(&p, NULL, x, y, z, &rep));
            assert_true(rep.dual_iterations > 0);       /* delta at its cap: dual feasible */
            assert_near(rep.objective, rp.objective, STOL * (1 + fabs((double)rp.objective)));
        }
        check_kkt(&p, x, y, z, (double)rep.objective);
        assert_near(rep.objective, x[3], 0);
        assert_true((double)x[3] >= (double)smin - STOL);
        assert_true(x[3] < 1);                      /* the cap is not active */
        sy = 0; syf[0] = syf[1] = syf[2] = 0;
        for (i = 0; i < N; i++) {
            assert_true(y[i] <= STOL);                 /* >= rows of a max */
            sy += y[i];
            for (k = 0; k < 3; k++) syf[k] += (double)y[i] * A[4 * i + k];
        }
        assert_near(sy, -1, STOL);
        for (k = 0; k < 3; k++) assert_near(syf[k], 0, STOL);
        assert_true(rep.iterations < 200);
        smin = 10;
    }
    free(A); free(lo); free(up); free(y);
}

/* ------------------------------------------------------------ contract */

static void test_workspace(void **state)
{
    const mvg_real A[] = {1, 0, 0, 2, 3, 2}, c[] = {3, 5};
    const mvg_real lo[] = {-INF, -INF, -INF}, up[] = {4, 12, 18};
    mvg_lp_problem p;
    mvg_real x[2] = {-7, -7}, y[3] = {-7, -7, -7};
    mvg_lp_report rep;
    size_t need = mvg_lp_workspace(3, 2), short_by;
    tu_arena t;
    (void)state;
    problem(&p, 3, 2, A, c, lo, up, NULL, NULL, 1);
    assert_true(need > 0);
    for (short_by = 1; short_by <= 64; short_by *= 4) {
        memset(&rep, 0x5a, sizeof rep);
        tu_arena_open(&t, need - short_by);
        assert_status(mvg_lp_solve(&p, NULL, x, y, NULL, &rep, &t.a), MVG_ENOMEM);
        tu_arena_close(&t, 0);
        assert_near(x[0], -7, 0); assert_near(x[1], -7, 0); assert_near(y[0], -7, 0);
        assert_int_equal(rep.iterations, 0x5a5a5a5a);            /* report untouched */
    }
    /* an arena with something already in it: only the free part counts */
    tu_arena_open(&t, need + mvg_ws_bytes(100));
    assert_non_null(mvg_arena_alloc(&t.a, 100));
    {
        size_t used = t.a.used;
        assert_ok(mvg_lp_solve(&p, NULL, x, y, NULL, &rep, &t.a));
        assert_int_equal(t.a.used, used);
        assert_true(mvg_arena_high_water(&t.a) <= need + mvg_ws_bytes(100));
        mvg_arena_reset(&t.a, 0);
    }
    tu_arena_close(&t, 0);
    assert_near(x[0], 2, TOL(100));
    assert_int_equal(mvg_lp_workspace(-1, 3), 0);                   /* invalid */
    assert_true(mvg_lp_workspace(5000, 4) < 2u * 1024 * 1024);   /* cheiral stays small */
    assert_int_equal(mvg_lp_workspace(100000, 100000), 0);   /* int indices: rejected */
}

static int stop_at_2(void *user, const mvg_lp_progress *pr)
{
    int *calls = user;
    (*calls)++;
    return pr->iteration >= 2;
}

static void test_limits_and_callback(void **state)
{
    const mvg_real A[] = {1, 0, 0, 2, 3, 2}, c[] = {3, 5};
    const mvg_real lo[] = {-INF, -INF, -INF}, up[] = {4, 12, 18};
    mvg_lp_problem p;
    mvg_lp_options o;
    mvg_real x[2] = {-7, -7};
    mvg_lp_report rep;
    int calls = 0;
    (void)state;
    problem(&p, 3, 2, A, c, lo, up, NULL, NULL, 1);
    mvg_lp_options_default(&o);
    o.max_iter = 1;
    assert_status(solve(&p, &o, x, NULL, NULL, &rep), MVG_ENOCONV);
    assert_int_equal(rep.iterations, 1);
    assert_near(x[0], -7, 0);
    mvg_lp_options_default(&o);
    o.progress = stop_at_2;
    o.user = &calls;
    assert_status(solve(&p, &o, x, NULL, NULL, &rep), MVG_ECALLBACK);
    assert_int_equal(calls, 3);
    assert_int_equal(rep.iterations, 2);
    assert_near(x[0], -7, 0);
}

static void test_bad_input(void **state)
{
    mvg_real A[] = {1, 0, 0, 2, 3, 2}, c[] = {3, 5};
    mvg_real lo[] = {-INF, -INF, -INF}, up[] = {4, 12, 18}, clo[] = {0, 0}, cup[] = {1, 1};
    mvg_lp_problem p;
    mvg_lp_options o;
    mvg_real x[2] = {-7, -7};
    mvg_lp_report rep;
    unsigned char buf[64];
    mvg_arena a;
    (void)state;
    mvg_arena_init(&a, buf, sizeof buf);
    problem(&p, 3, 2, A, c, lo, up, clo, cup, 0);
    assert_status(mvg_lp_solve(NULL, NULL, x, NULL, NULL, &rep, &a), MVG_EINVAL);
    assert_status(mvg_lp_solve(&p, NULL, NULL, NULL, NULL, &rep, &a), MVG_EINVAL);
    assert_status(mvg_lp_solve(&p, NULL, x, NULL, NULL, &rep, NULL), MVG_EINVAL);
    A[3] = (mvg_real)NAN;
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    A[3] = (mvg_real)INFINITY;
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    A[3] = 2;
    c[1] = (mvg_real)NAN;
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    c[1] = 5;
    up[1] = (mvg_real)NAN;
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    up[1] = 12;
    clo[0] = 2;                                       /* lo > up */
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    clo[0] = INF; cup[0] = INF;                       /* lower bound +inf */
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    clo[0] = 0; cup[0] = 1;
    p.lda = 1;
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    p.lda = 2; p.rows = -1;
    assert_status(mvg_lp_solve(&p, NULL, x, NULL, NULL, &rep, &a), MVG_EINVAL);
    p.rows = 3;
    p.obj_offset = (mvg_real)NAN;
    assert_status(solve(&p, NULL, x, NULL, NULL, &rep), MVG_EINVAL);
    p.obj_offset = 0;
    mvg_lp_options_default(&o);
    o.primal_tol = 0;
    assert_status(solve(&p, &o, x, NULL, NULL, &rep), MVG_EINVAL);
    assert_near(x[0], -7, 0);
    /* the problem arrays were not modified and still solve */
    assert_ok(solve(&p, NULL, x, NULL, NULL, &rep));
    assert_near(rep.objective, 0, TOL(10));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_textbook_max),
        cmocka_unit_test(test_textbook_diet),
        cmocka_unit_test(test_textbook_free_range),
        cmocka_unit_test(test_zero_sizes),
        cmocka_unit_test(test_infeasible),
        cmocka_unit_test(test_unbounded),
        cmocka_unit_test(test_beale_cycling),
        cmocka_unit_test(test_degenerate_assignment),
        cmocka_unit_test(test_redundant_equalities),
        cmocka_unit_test(test_random_duality),
        cmocka_unit_test(test_random_dual),
        cmocka_unit_test(test_cheiral_margin),
        cmocka_unit_test(test_workspace),
        cmocka_unit_test(test_limits_and_callback),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("lp", tests, NULL, NULL);
}

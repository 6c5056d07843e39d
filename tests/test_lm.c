/* tests/test_lm.c - dense Levenberg-Marquardt (Hartley §4): classic test
 * functions, weights, damping variants, callbacks, failures, workspace. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/lm.h"

#define ARENA_BYTES (1u << 20)

/* x accuracy on well-conditioned zero-residual problems */
#define XTOL_ZERO TOL(1e3)
/* Stationarity a solver that compares costs can resolve: a step dx
 * changes C by about dx^T N dx, invisible below MVG_EPS * C, so the
 * gradient measure of exp_optimality is resolved to ~sqrt(MVG_EPS). */
#define STAT_TOL (10 * sqrt(TOL(1)))

static mvg_lm_problem make_problem(int m, int n, mvg_lm_func f, mvg_lm_jac j, void *user)
{
    mvg_lm_problem p;
    memset(&p, 0, sizeof p);
    p.n_params = m;
    p.n_resid = n;
    p.func = f;
    p.jac = j;
    p.user = user;
    return p;
}

/* every tolerance 0: the solve ends when no step lowers the cost any more
 * and the rejected steps no longer change x, i.e. at a minimum to working
 * precision */
static mvg_lm_options tight_options(void)
{
    mvg_lm_options o;
    mvg_lm_options_default(&o);
    o.xtol = o.ftol = o.gtol = o.ctol = 0;
    o.max_iter = 1000;
    return o;
}

/* run p from x with options o (NULL: defaults) in a canary arena */
static mvg_status run(const mvg_lm_problem *p, const mvg_lm_options *o, mvg_real *x,
                      mvg_lm_report *r)
{
    tu_arena t;
    mvg_status st;
    tu_arena_open(&t, mvg_lm_workspace(p));
    st = mvg_lm_solve(p, o, x, r, &t.a);
    tu_arena_close(&t, 0);
    return st;
}

/* ---------------------------------------------------------------- Rosenbrock */

static int rosen_f(void *u, const mvg_real *x, mvg_real *f)
{
    (void)u;
    f[0] = MVG_R(10.0) * (x[1] - x[0] * x[0]);
    f[1] = MVG_R(1.0) - x[0];
    return 0;
}

static int rosen_j(void *u, const mvg_real *x, mvg_real *J)
{
    (void)u;
    J[0] = MVG_R(-20.0) * x[0];
    J[1] = MVG_R(10.0);
    J[2] = MVG_R(-1.0);
    J[3] = 0;
    return 0;
}

static void check_rosen(mvg_lm_jac jac, mvg_lm_diff diff, mvg_lm_damping damp)
{
    mvg_lm_problem p = make_problem(2, 2, rosen_f, jac, NULL);
    mvg_lm_options o;
    mvg_lm_report r;
    mvg_real x[2] = {MVG_R(-1.2), MVG_R(1.0)};
    mvg_lm_options_default(&o);
    o.diff = diff;
    o.damping = damp;
    assert_ok(run(&p, &o, x, &r));
    assert_near(x[0], 1.0, XTOL_ZERO);
    assert_near(x[1], 1.0, XTOL_ZERO);
    assert_near(r.initial_cost, 24.2, TOL(100));
    assert_le(r.final_cost, TOL(1e3) * TOL(1e3));
    assert_true(r.termination == MVG_LM_CONV_GRAD || r.termination == MVG_LM_CONV_STEP ||
                r.termination == MVG_LM_CONV_SMALL_COST);
    assert_true(r.iterations >= 2 && r.iterations <= 60);
    assert_true(r.n_jev == r.iterations);
    /* f calls: x0, trials, and m (forward) or 2m (central) per differenced J */
    /* f calls: x0, one per trial (J is never singular here), and m
     * (forward) or 2m (central) per differenced Jacobian */
    assert_int_equal(r.n_fev, 1 + r.n_solves +
                     (jac ? 0 : (diff == MVG_LM_DIFF_CENTRAL ? 4 : 2) * r.n_jev));
}

static void test_rosenbrock(void **state)
{
    (void)state;
    check_rosen(rosen_j, MVG_LM_DIFF_FORWARD, MVG_LM_MARQUARDT);
    check_rosen(NULL, MVG_LM_DIFF_FORWARD, MVG_LM_MARQUARDT);
    check_rosen(NULL, MVG_LM_DIFF_CENTRAL, MVG_LM_MARQUARDT);
    check_rosen(rosen_j, MVG_LM_DIFF_FORWARD, MVG_LM_LEVENBERG);
    check_rosen(rosen_j, MVG_LM_DIFF_FORWARD, MVG_LM_MARQUARDT_MAX);
}

/* ---------------------------------------------------------------- Powell singular */

static int powell_f(void *u, const mvg_real *x, mvg_real *f)
{
    mvg_real a = x[1] - MVG_R(2.0) * x[2], b = x[0] - x[3];
    (void)u;
    f[0] = x[0] + MVG_R(10.0) * x[1];
    f[1] = MVG_M(sqrt)(MVG_R(5.0)) * (x[2] - x[3]);
    f[2] = a * a;
    f[3] = MVG_M(sqrt)(MVG_R(10.0)) * b * b;
    return 0;
}

static int powell_j(void *u, const mvg_real *x, mvg_real *J)
{
    mvg_real a = x[1] - MVG_R(2.0) * x[2], b = x[0] - x[3], s5 = MVG_M(sqrt)(MVG_R(5.0)),
             s10 = MVG_M(sqrt)(MVG_R(10.0));
    (void)u;
    memset(J, 0, 16 * sizeof *J);
    J[0] = 1; J[1] = 10;
    J[6] = s5; J[7] = -s5;
    J[9] = 2 * a; J[10] = -4 * a;
    J[12] = 2 * s10 * b; J[15] = -2 * s10 * b;
    return 0;
}

/* Powell's singular function: J is singular at the minimiser x = 0, so the
 * convergence is linear and the last systems are near-singular. */
static void test_powell_singular(void **state)
{
    mvg_lm_jac jacs[2] = {powell_j, NULL};
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        mvg_lm_problem p = make_problem(4, 4, powell_f, jacs[k], NULL);
        mvg_lm_options o;
        mvg_lm_report r;
        mvg_real x[4] = {3, -1, 0, 1};
        int i;
        mvg_lm_options_default(&o);
        o.max_iter = 200;
        assert_ok(run(&p, &o, x, &r));
        assert_near(r.initial_cost, 215.0, TOL(1e3));
        /* zero residual: stops at C <= ctol C0 = 215 eps^2; every f_i is
         * linear or quadratic in x, so |x_i| ~ C^(1/4) */
        assert_int_equal(r.termination, MVG_LM_CONV_SMALL_COST);
        assert_le(r.final_cost, 215 * TOL(1) * TOL(1));
        for (i = 0; i < 4; i++) assert_le(fabs((double)x[i]), 10 * pow(215 * TOL(1) * TOL(1), 0.25));
    }
}

/* ---------------------------------------------------------------- exponential fit */

#define EXP_N 40

typedef struct exp_data {
    mvg_real t[EXP_N];
    mvg_real y[EXP_N];
    int calls;
    int nan_after;          /* > 0: return NaN from this call on */
} exp_data;

/* f_i = a exp(-b t_i) + c */
static int exp_f(void *u, const mvg_real *x, mvg_real *f)
{
    exp_data *d = (exp_data *)u;
    int i;
    d->calls++;
    for (i = 0; i < EXP_N; i++) f[i] = x[0] * MVG_M(exp)(-x[1] * d->t[i]) + x[2];
    if (d->nan_after > 0 && d->calls >= d->nan_after) f[3] = (mvg_real)NAN;
    return 0;
}

static int exp_j(void *u, const mvg_real *x, mvg_real *J)
{
    exp_data *d = (exp_data *)u;
    int i;
    for (i = 0; i < EXP_N; i++) {
        mvg_real e = MVG_M(exp)(-x[1] * d->t[i]);
        J[3 * i] = e;
        J[3 * i + 1] = -x[0] * d->t[i] * e;
        J[3 * i + 2] = 1;
    }
    return 0;
}

/* data a = 5, b = 0.7, c = 1 plus noise of size noise */
static void exp_make(exp_data *d, double noise)
{
    mvg_rng r;
    int i;
    memset(d, 0, sizeof *d);
    mvg_rng_seed(&r, 7);
    for (i = 0; i < EXP_N; i++) {
        d->t[i] = (mvg_real)(0.2 * i);
        d->y[i] = (mvg_real)(5.0 * exp(-0.7 * (double)d->t[i]) + 1.0 +
                             noise * (double)mvg_rng_gauss(&r));
    }
}

/* ||J^T W (y - f)||_inf / (||J||_F ||W|| ||y - f||): first-order optimality
 * at x, computed in double independently of the solver.  W: NULL = I, a
 * diagonal (full == 0) or full EXP_N x EXP_N matrix. */
static double exp_optimality(exp_data *d, const mvg_real *x, const mvg_real *W, int full)
{
    mvg_real f[EXP_N], J[3 * EXP_N];
    double we[EXP_N], g[3] = {0, 0, 0}, gn = 0, jn = 0, en = 0, wn = 0;
    int i, k;
    exp_f(d, x, f);
    exp_j(d, x, J);
    for (i = 0; i < EXP_N; i++) {
        double s = 0;
        if (!W) s = (double)d->y[i] - (double)f[i];
        else if (!full) s = (double)W[i] * ((double)d->y[i] - (double)f[i]);
        else
            for (k = 0; k < EXP_N; k++)
                s += (double)W[i * EXP_N + k] * ((double)d->y[k] - (double)f[k]);
        we[i] = s;
        en += ((double)d->y[i] - (double)f[i]) * ((double)d->y[i] - (double)f[i]);
    }
    for (i = 0; i < EXP_N; i++)
        for (k = 0; k < 3; k++) {
            g[k] += (double)J[3 * i + k] * we[i];
            jn += (double)J[3 * i + k] * (double)J[3 * i + k];
        }
    for (k = 0; k < 3; k++) gn = fmax(gn, fabs(g[k]));
    if (!W) wn = 1;
    else
        for (i = 0; i < (full ? EXP_N * EXP_N : EXP_N); i++) wn = fmax(wn, fabs((double)W[i]));
    return gn / (sqrt(jn) * wn * sqrt(en) + 1e-300);
}

static void test_exp_fit(void **state)
{
    exp_data d;
    mvg_lm_jac jacs[2] = {exp_j, NULL};
    int k;
    (void)state;
    /* noise-free: the known optimum */
    exp_make(&d, 0);
    for (k = 0; k < 2; k++) {
        mvg_lm_problem p = make_problem(3, EXP_N, exp_f, jacs[k], &d);
        mvg_lm_report r;
        mvg_real x[3] = {1, MVG_R(0.1), 0};
        p.yhat = d.y;
        assert_ok(run(&p, NULL, x, &r));
        assert_near(x[0], 5.0, TOL(1e4));
        assert_near(x[1], 0.7, TOL(1e4));
        assert_near(x[2], 1.0, TOL(1e4));
    }
    /* noisy: a stationary point of the cost.  Default tolerances stop
     * when a step lowers C by <= ftol C, i.e. at sqrt(ftol) relative
     * stationarity; tight ones at rounding level. */
    exp_make(&d, 0.05);
    {
        mvg_real xs[2][3], xt[3] = {1, MVG_R(0.1), 0};
        mvg_lm_options o = tight_options(), od;
        mvg_lm_problem p = make_problem(3, EXP_N, exp_f, exp_j, &d);
        mvg_lm_report r;
        mvg_lm_options_default(&od);
        p.yhat = d.y;
        assert_ok(run(&p, &o, xt, &r));
        /* the steps shrink until x + delta == x */
        assert_int_equal(r.termination, MVG_LM_CONV_STEP);
        assert_le(exp_optimality(&d, xt, NULL, 0), STAT_TOL);
        for (k = 0; k < 2; k++) {
            mvg_real *x = xs[k];
            p.jac = jacs[k];
            x[0] = 1; x[1] = MVG_R(0.1); x[2] = 0;
            assert_ok(run(&p, NULL, x, &r));
            assert_true(r.final_cost < r.initial_cost);
        }
        assert_le(exp_optimality(&d, xs[0], NULL, 0), sqrt((double)od.ftol));
        for (k = 0; k < 3; k++) {
            assert_near(xs[0][k], xt[k], sqrt((double)od.ftol) * (1 + fabs((double)xt[k])));
            /* forward differences shift the fixed point by O(h) = 1e-4 */
            assert_near(xs[1][k], xt[k], 1e-4 * (1 + fabs((double)xt[k])));
        }
    }
}

/* Weighted fits: diagonal, and full inverse covariance (Hartley §4.3) */
static void test_weights(void **state)
{
    static mvg_real Wf[EXP_N * EXP_N];
    exp_data d;
    mvg_real w[EXP_N], xd[3] = {1, MVG_R(0.1), 0}, xf[3] = {1, MVG_R(0.1), 0};
    mvg_lm_problem p;
    mvg_lm_report r;
    mvg_lm_options o = tight_options();
    int i, j;
    (void)state;
    exp_make(&d, 0.05);
    for (i = 0; i < EXP_N; i++) w[i] = (mvg_real)(1.0 + 0.5 * sin(1.0 + i));
    p = make_problem(3, EXP_N, exp_f, exp_j, &d);
    p.yhat = d.y;
    p.weight = MVG_LM_WEIGHT_DIAG;
    p.weights = w;
    assert_ok(run(&p, &o, xd, &r));
    assert_le(exp_optimality(&d, xd, w, 0), STAT_TOL);
    /* the same weights as a full matrix give the same estimate */
    memset(Wf, 0, sizeof Wf);
    for (i = 0; i < EXP_N; i++) Wf[i * EXP_N + i] = w[i];
    p.weight = MVG_LM_WEIGHT_FULL;
    p.weights = Wf;
    p.ldw = EXP_N;
    assert_ok(run(&p, &o, xf, &r));
    for (i = 0; i < 3; i++) assert_near(xf[i], xd[i], TOL(1e4) * (1 + fabs((double)xd[i])));
    /* a correlated C^-1: tridiagonal, diagonally dominant, PD */
    for (i = 0; i < EXP_N; i++)
        for (j = 0; j < EXP_N; j++)
            Wf[i * EXP_N + j] = i == j ? w[i] * 2 : (abs(i - j) == 1 ? MVG_R(0.4) : 0);
    xf[0] = 1; xf[1] = MVG_R(0.1); xf[2] = 0;
    assert_ok(run(&p, &o, xf, &r));
    assert_le(exp_optimality(&d, xf, Wf, 1), STAT_TOL);
    /* the weighted cost reported is (y-f)^T W (y-f) */
    {
        mvg_real f[EXP_N];
        double c = 0;
        exp_f(&d, xf, f);
        for (i = 0; i < EXP_N; i++)
            for (j = 0; j < EXP_N; j++)
                c += ((double)d.y[i] - (double)f[i]) * (double)Wf[i * EXP_N + j] *
                     ((double)d.y[j] - (double)f[j]);
        assert_near(r.final_cost, c, TOL(1e3) * c);
    }
    /* not positive definite: MVG_ENOTPD, x untouched */
    Wf[0] = -1;
    xf[0] = 2;
    assert_status(run(&p, NULL, xf, &r), MVG_ENOTPD);
    assert_true(xf[0] == 2);
    /* negative or NaN diagonal weight: MVG_EINVAL */
    p.weight = MVG_LM_WEIGHT_DIAG;
    p.weights = w;
    w[5] = -1;
    assert_status(run(&p, NULL, xf, &r), MVG_EINVAL);
    w[5] = (mvg_real)NAN;
    assert_status(run(&p, NULL, xf, &r), MVG_EINVAL);
}

/* Marquardt's scaling makes the iterates invariant under x -> diag(s) x
 * (Levenberg's lambda I does not). */
typedef struct scaled { exp_data *d; mvg_real s[3]; } scaled;

static int scaled_f(void *u, const mvg_real *x, mvg_real *f)
{
    scaled *q = (scaled *)u;
    mvg_real y[3];
    int k;
    for (k = 0; k < 3; k++) y[k] = x[k] / q->s[k];
    return exp_f(q->d, y, f);
}

static int scaled_j(void *u, const mvg_real *x, mvg_real *J)
{
    scaled *q = (scaled *)u;
    mvg_real y[3];
    int i, k;
    for (k = 0; k < 3; k++) y[k] = x[k] / q->s[k];
    exp_j(q->d, y, J);
    for (i = 0; i < EXP_N; i++)
        for (k = 0; k < 3; k++) J[3 * i + k] /= q->s[k];
    return 0;
}

static void check_scaling(mvg_lm_damping damp)
{
    exp_data d;
    scaled q1, q2;
    mvg_lm_report r1, r2;
    mvg_lm_problem p1, p2;
    mvg_lm_options o;
    mvg_real x1[3] = {1, MVG_R(0.1), 0}, x2[3];
    int k;
    exp_make(&d, 0.05);
    mvg_lm_options_default(&o);
    o.damping = damp;
    q1.d = q2.d = &d;
    q1.s[0] = q1.s[1] = q1.s[2] = 1;
    /* powers of two: the rescaling itself is exact in floating point */
    q2.s[0] = MVG_R(1024.0); q2.s[1] = MVG_R(1.0) / 1024; q2.s[2] = MVG_R(64.0);
    for (k = 0; k < 3; k++) x2[k] = x1[k] * q2.s[k];
    p1 = make_problem(3, EXP_N, scaled_f, scaled_j, &q1);
    p2 = make_problem(3, EXP_N, scaled_f, scaled_j, &q2);
    p1.yhat = p2.yhat = d.y;
    assert_ok(run(&p1, &o, x1, &r1));
    assert_ok(run(&p2, &o, x2, &r2));
    assert_int_equal(r1.iterations, r2.iterations);
    assert_int_equal(r1.n_rejected, r2.n_rejected);
    for (k = 0; k < 3; k++) assert_near(x2[k] / q2.s[k], x1[k], TOL(1e4) * (1 + fabs((double)x1[k])));
}

static void test_marquardt_scaling(void **state)
{
    (void)state;
    check_scaling(MVG_LM_MARQUARDT);
    check_scaling(MVG_LM_MARQUARDT_MAX);
}

/* ---------------------------------------------------------------- rank deficiency */

/* f = (x0 + x1 - 1, x0 + x1 - 3, 0 * x2): J has rank 1 (x0, x1 enter only
 * as a sum) and a zero column (x2).  Minimum: x0 + x1 = 2, cost 2. */
static int rank_f(void *u, const mvg_real *x, mvg_real *f)
{
    (void)u;
    f[0] = x[0] + x[1] - 1;
    f[1] = x[0] + x[1] - 3;
    f[2] = x[0] + x[1] - 2;
    return 0;
}

static int rank_j(void *u, const mvg_real *x, mvg_real *J)
{
    int i;
    (void)u;
    (void)x;
    for (i = 0; i < 3; i++) {
        J[3 * i] = 1;
        J[3 * i + 1] = 1;
        J[3 * i + 2] = 0;
    }
    return 0;
}

static void test_rank_deficient(void **state)
{
    mvg_lm_problem p = make_problem(3, 3, rank_f, rank_j, NULL);
    mvg_lm_options o;
    mvg_lm_report r;
    int damp;
    (void)state;
    for (damp = 0; damp < 2; damp++) {
        mvg_real x[3] = {0, 0, 5};
        mvg_lm_options_default(&o);
        o.lambda0 = 0;              /* plain Gauss-Newton first: N singular */
        o.damping = damp ? MVG_LM_LEVENBERG : MVG_LM_MARQUARDT;
        assert_ok(run(&p, &o, x, &r));
        assert_near(x[0] + x[1], 2.0, TOL(100));
        assert_near(r.final_cost, 2.0, TOL(100));
        assert_true(x[2] == 5);     /* the free parameter does not move */
        assert_true(r.n_qr > 0);    /* Cholesky failed, QR took over */
    }
}

/* ---------------------------------------------------------------- Hartley §5 callback */

/* Rotation fitting with incremental Euler angles: R = R0 Delta(x), and the
 * after-step callback folds Delta into R0 and resets x = 0 (Hartley §5). */
typedef struct rot_data {
    mvg_real R0[9];
    mvg_real P[3 * 8], Q[3 * 8];
    int folds;
    int stop_after;
} rot_data;

static void euler(const mvg_real *a, mvg_real *D)
{
    mvg_real cx = MVG_M(cos)(a[0]), sx = MVG_M(sin)(a[0]), cy = MVG_M(cos)(a[1]),
             sy = MVG_M(sin)(a[1]), cz = MVG_M(cos)(a[2]), sz = MVG_M(sin)(a[2]);
    /* D = Rz(a2) Ry(a1) Rx(a0) */
    D[0] = cz * cy; D[1] = cz * sy * sx - sz * cx; D[2] = cz * sy * cx + sz * sx;
    D[3] = sz * cy; D[4] = sz * sy * sx + cz * cx; D[5] = sz * sy * cx - cz * sx;
    D[6] = -sy;     D[7] = cy * sx;                D[8] = cy * cx;
}

static void mul3(const mvg_real *A, const mvg_real *B, mvg_real *C)
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (k = 0; k < 3; k++) s += A[3 * i + k] * B[3 * k + j];
            C[3 * i + j] = s;
        }
}

static int rot_f(void *u, const mvg_real *x, mvg_real *f)
{
    rot_data *d = (rot_data *)u;
    mvg_real D[9], R[9];
    int i, k;
    euler(x, D);
    mul3(d->R0, D, R);
    for (i = 0; i < 8; i++)
        for (k = 0; k < 3; k++)
            f[3 * i + k] = R[3 * k] * d->P[3 * i] + R[3 * k + 1] * d->P[3 * i + 1] +
                           R[3 * k + 2] * d->P[3 * i + 2];
    return 0;
}

static int rot_fold(void *u, mvg_real *x)
{
    rot_data *d = (rot_data *)u;
    mvg_real D[9], R[9];
    euler(x, D);
    mul3(d->R0, D, R);
    memcpy(d->R0, R, sizeof R);
    x[0] = x[1] = x[2] = 0;
    d->folds++;
    return d->stop_after > 0 && d->folds >= d->stop_after;
}

static void rot_make(rot_data *d, mvg_real *Rtrue)
{
    mvg_rng r;
    mvg_real a[3] = {MVG_R(1.1), MVG_R(-0.6), MVG_R(2.4)};
    int i, k;
    memset(d, 0, sizeof *d);
    mvg_rng_seed(&r, 3);
    euler(a, Rtrue);
    for (i = 0; i < 9; i++) d->R0[i] = (i % 4 == 0);   /* base rotation I */
    for (i = 0; i < 8; i++) {
        for (k = 0; k < 3; k++) d->P[3 * i + k] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
        for (k = 0; k < 3; k++)
            d->Q[3 * i + k] = Rtrue[3 * k] * d->P[3 * i] + Rtrue[3 * k + 1] * d->P[3 * i + 1] +
                              Rtrue[3 * k + 2] * d->P[3 * i + 2];
    }
}

static void test_after_step_rotation(void **state)
{
    rot_data d;
    mvg_real Rtrue[9], x[3] = {0, 0, 0};
    mvg_lm_problem p;
    mvg_lm_options o;
    mvg_lm_report r;
    int i;
    (void)state;
    rot_make(&d, Rtrue);
    p = make_problem(3, 24, rot_f, NULL, &d);
    p.yhat = d.Q;
    p.after_step = rot_fold;
    mvg_lm_options_default(&o);
    o.max_iter = 200;
    assert_ok(run(&p, &o, x, &r));
    /* without the fold, Euler angles from I could not reach a rotation this
     * far away (it is beyond gimbal lock for a1); with it R0 is R */
    for (i = 0; i < 9; i++) assert_near(d.R0[i], Rtrue[i], TOL(1e3));
    assert_true(x[0] == 0 && x[1] == 0 && x[2] == 0);
    /* one fold per accepted step */
    assert_int_equal(d.folds, r.n_solves - r.n_rejected);
    assert_le(r.final_cost, TOL(1e3));

    /* nonzero from the callback stops: MVG_ECALLBACK, x is the point before
     * the callback (the last accepted one) */
    rot_make(&d, Rtrue);
    d.stop_after = 2;
    x[0] = x[1] = x[2] = 0;
    assert_status(run(&p, &o, x, &r), MVG_ECALLBACK);
    assert_int_equal(r.termination, MVG_LM_USER_STOP);
    assert_int_equal(d.folds, 2);
    assert_true(x[0] != 0 || x[1] != 0 || x[2] != 0);
}

/* ---------------------------------------------------------------- NaN */

static int record_x(void *u, const mvg_lm_iter *it)
{
    mvg_real *last = (mvg_real *)u;
    memcpy(last, it->x, 3 * sizeof *last);
    last[3] = it->cost;
    return 0;
}

static void test_nan_mid_run(void **state)
{
    exp_data d;
    mvg_lm_problem p;
    mvg_lm_options o;
    mvg_lm_report r;
    mvg_real x[3] = {1, MVG_R(0.1), 0}, last[4] = {1, MVG_R(0.1), 0, -1};
    (void)state;
    exp_make(&d, 0.05);
    d.nan_after = 5;                    /* the 5th call of f returns a NaN */
    p = make_problem(3, EXP_N, exp_f, exp_j, &d);
    p.yhat = d.y;
    mvg_lm_options_default(&o);
    o.progress = record_x;
    o.progress_user = last;
    assert_status(run(&p, &o, x, &r), MVG_ENONFINITE);
    assert_int_equal(r.termination, MVG_LM_NONFINITE);
    assert_int_equal(d.calls, 5);
    /* x is the last accepted point, and final_cost is its cost */
    assert_true(last[3] > 0);
    assert_true(x[0] == last[0] && x[1] == last[1] && x[2] == last[2]);
    assert_true(r.final_cost == last[3]);
    assert_true(r.final_cost < r.initial_cost);

    /* NaN already at x0: nothing to keep but x0 itself */
    d.calls = 0;
    d.nan_after = 1;
    x[0] = 1; x[1] = MVG_R(0.1); x[2] = 0;
    assert_status(run(&p, &o, x, &r), MVG_ENONFINITE);
    assert_true(x[0] == 1 && x[1] == MVG_R(0.1) && x[2] == 0);
    assert_true(r.initial_cost == -1 && r.final_cost == -1);
}

/* log(x) is NaN for x < 0; the Gauss-Newton step from x = 10 to the goal
 * log(0.5) lands at x = -20. */
static int log_f(void *u, const mvg_real *x, mvg_real *f)
{
    (void)u;
    f[0] = MVG_M(log)(x[0]);
    return 0;
}

static void test_nan_retry(void **state)
{
    mvg_lm_problem p = make_problem(1, 1, log_f, NULL, NULL);
    mvg_lm_options o;
    mvg_lm_report r;
    mvg_real x[1] = {10}, goal[1];
    (void)state;
    goal[0] = MVG_M(log)(MVG_R(0.5));
    p.yhat = goal;
    mvg_lm_options_default(&o);
    assert_status(run(&p, &o, x, &r), MVG_ENONFINITE);
    assert_true(x[0] == 10);
    o.nonfinite_retry = 1;
    assert_ok(run(&p, &o, x, &r));
    assert_near(x[0], 0.5, TOL(100));
    assert_true(r.n_rejected > 0);
    /* lambda may not grow past 2e-2 (from 1e-3: two rejections), and the
     * step stays in the NaN region */
    x[0] = 10;
    o.lambda_max = MVG_R(2e-2);
    assert_ok(run(&p, &o, x, &r));
    assert_int_equal(r.termination, MVG_LM_NO_REDUCTION);
    assert_true(x[0] == 10);
    assert_int_equal(r.n_rejected, 2);
}

/* ---------------------------------------------------------------- callbacks, limits */

static int stop_at_3(void *u, const mvg_lm_iter *it)
{
    int *n = (int *)u;
    assert_true(it->iteration > *n);   /* increasing */
    *n = it->iteration;
    return it->iteration >= 3;
}

static int fail_f(void *u, const mvg_real *x, mvg_real *f)
{
    int *calls = (int *)u;
    rosen_f(NULL, x, f);
    return ++*calls >= 4;
}

static void test_callbacks_and_limits(void **state)
{
    mvg_lm_problem p = make_problem(2, 2, rosen_f, rosen_j, NULL);
    mvg_lm_options o;
    mvg_lm_report r;
    mvg_real x[2] = {MVG_R(-1.2), 1}, c0, f[2];
    int seen = 0, calls = 0;
    (void)state;
    mvg_lm_options_default(&o);
    o.progress = stop_at_3;
    o.progress_user = &seen;
    assert_status(run(&p, &o, x, &r), MVG_ECALLBACK);
    assert_int_equal(r.termination, MVG_LM_USER_STOP);
    assert_int_equal(seen, 3);
    assert_int_equal(r.iterations, 3);
    rosen_f(NULL, x, f);
    assert_near(r.final_cost, (double)f[0] * f[0] + (double)f[1] * f[1], TOL(10) * (double)r.final_cost);

    /* iteration limit: MVG_ENOCONV with the best point so far */
    mvg_lm_options_default(&o);
    o.max_iter = 2;
    x[0] = MVG_R(-1.2); x[1] = 1;
    assert_status(run(&p, &o, x, &r), MVG_ENOCONV);
    assert_int_equal(r.termination, MVG_LM_MAX_ITER);
    assert_int_equal(r.iterations, 2);
    rosen_f(NULL, x, f);
    c0 = f[0] * f[0] + f[1] * f[1];
    assert_near(r.final_cost, c0, TOL(10) * (double)c0);
    assert_true(r.final_cost < r.initial_cost);

    /* the residual callback asks to stop */
    p.func = fail_f;
    p.user = &calls;
    x[0] = MVG_R(-1.2); x[1] = 1;
    assert_status(run(&p, NULL, x, &r), MVG_ECALLBACK);
    assert_int_equal(calls, 4);
    assert_int_equal(r.termination, MVG_LM_USER_STOP);
}

static void test_options(void **state)
{
    mvg_lm_options o, b;
    (void)state;
    mvg_lm_options_default(NULL);
    mvg_lm_options_default(&b);
    assert_ok(mvg_lm_options_check(&b));
    assert_status(mvg_lm_options_check(NULL), MVG_EINVAL);
    assert_true(b.lambda0 == MVG_R(1e-3) && b.diff_rel == MVG_R(1e-4) && b.diff_abs == MVG_R(1e-6));
#define BAD(field, v) do { o = b; o.field = v; assert_status(mvg_lm_options_check(&o), MVG_EINVAL); } while (0)
    BAD(max_iter, 0);
    BAD(lambda0, -1);
    BAD(lambda0, (mvg_real)NAN);
    BAD(lambda_up, 1);
    BAD(lambda_down, MVG_R(0.5));
    BAD(lambda_max, MVG_R(1e-4));
    BAD(xtol, -1);
    BAD(ftol, (mvg_real)INFINITY);
    BAD(gtol, -1);
    BAD(damping, (mvg_lm_damping)7);
    BAD(diff, (mvg_lm_diff)-1);
    BAD(nonfinite_retry, 2);
    o = b;
    o.diff_rel = 0;
    o.diff_abs = 0;
    assert_status(mvg_lm_options_check(&o), MVG_EINVAL);
#undef BAD
    assert_string_equal(mvg_lm_termination_name(MVG_LM_CONV_GRAD), "converged: gradient");
    assert_string_equal(mvg_lm_termination_name((mvg_lm_termination)99), "unknown termination");
}

static void test_invalid(void **state)
{
    mvg_lm_problem p = make_problem(2, 2, rosen_f, rosen_j, NULL);
    mvg_lm_options o;
    mvg_lm_report r, r0;
    mvg_real x[2] = {MVG_R(-1.2), 1}, y[2] = {0, (mvg_real)NAN};
    unsigned char buf[4096];
    mvg_arena a;
    (void)state;
    mvg_arena_init(&a, buf, sizeof buf);
    memset(&r, 0x5a, sizeof r);
    r0 = r;
    assert_status(mvg_lm_solve(NULL, NULL, x, &r, &a), MVG_EINVAL);
    assert_status(mvg_lm_solve(&p, NULL, NULL, &r, &a), MVG_EINVAL);
    assert_status(mvg_lm_solve(&p, NULL, x, &r, NULL), MVG_EINVAL);
    p.func = NULL;
    assert_status(mvg_lm_solve(&p, NULL, x, &r, &a), MVG_EINVAL);
    p.func = rosen_f;
    p.n_params = 0;
    assert_status(mvg_lm_solve(&p, NULL, x, &r, &a), MVG_EINVAL);
    assert_int_equal(mvg_lm_workspace(&p), 0);
    p.n_params = 2;
    p.n_resid = -1;
    assert_status(mvg_lm_solve(&p, NULL, x, &r, &a), MVG_EINVAL);
    p.n_resid = 2;
    p.weight = (mvg_lm_weight)9;
    assert_status(mvg_lm_solve(&p, NULL, x, &r, &a), MVG_EINVAL);
    p.weight = MVG_LM_WEIGHT_FULL;
    p.weights = NULL;
    p.ldw = 2;
    assert_status(mvg_lm_solve(&p, NULL, x, &r, &a), MVG_EINVAL);
    p.weight = MVG_LM_WEIGHT_NONE;
    p.yhat = y;
    assert_status(mvg_lm_solve(&p, NULL, x, &r, &a), MVG_EINVAL);
    p.yhat = NULL;
    mvg_lm_options_default(&o);
    o.xtol = -1;
    assert_status(mvg_lm_solve(&p, &o, x, &r, &a), MVG_EINVAL);
    x[1] = (mvg_real)INFINITY;
    assert_status(mvg_lm_solve(&p, NULL, x, &r, &a), MVG_EINVAL);
    assert_true(x[0] == MVG_R(-1.2));
    assert_int_equal(a.used, 0);
    assert_memory_equal(&r, &r0, sizeof r);
}

/* zero residuals: nothing to fit, x stays */
static int none_f(void *u, const mvg_real *x, mvg_real *f) { (void)u; (void)x; (void)f; return 0; }

static void test_zero_sizes(void **state)
{
    mvg_lm_problem p = make_problem(2, 0, none_f, NULL, NULL);
    mvg_lm_report r;
    mvg_real x[2] = {3, 4};
    (void)state;
    assert_ok(run(&p, NULL, x, &r));
    assert_true(x[0] == 3 && x[1] == 4);
    assert_true(r.initial_cost == 0 && r.final_cost == 0);
    assert_int_equal(r.termination, MVG_LM_CONV_GRAD);
}

/* A one-byte-short arena: MVG_ENOMEM, nothing written, arena unchanged;
 * the exact size works. */
static void test_workspace(void **state)
{
    exp_data d;
    mvg_lm_weight kinds[3] = {MVG_LM_WEIGHT_NONE, MVG_LM_WEIGHT_DIAG, MVG_LM_WEIGHT_FULL};
    static mvg_real Wf[EXP_N * EXP_N];
    mvg_real w[EXP_N];
    int k, i;
    (void)state;
    exp_make(&d, 0.05);
    for (i = 0; i < EXP_N; i++) w[i] = 1;
    for (i = 0; i < EXP_N * EXP_N; i++) Wf[i] = (i % (EXP_N + 1) == 0);
    for (k = 0; k < 3; k++) {
        mvg_lm_problem p = make_problem(3, EXP_N, exp_f, NULL, &d);
        mvg_lm_options o;
        mvg_lm_report r, r0;
        mvg_real x[3] = {1, MVG_R(0.1), 0};
        size_t need;
        tu_arena t;
        p.yhat = d.y;
        p.weight = kinds[k];
        p.weights = k == 1 ? w : (k == 2 ? Wf : NULL);
        p.ldw = EXP_N;
        mvg_lm_options_default(&o);
        o.diff = MVG_LM_DIFF_CENTRAL;
        need = mvg_lm_workspace(&p);
        assert_true(need > 0 && need < ARENA_BYTES);
        memset(&r, 0x5a, sizeof r);
        r0 = r;
        tu_arena_open(&t, need - 1);
        assert_status(mvg_lm_solve(&p, &o, x, &r, &t.a), MVG_ENOMEM);
        assert_true(x[0] == 1 && x[1] == MVG_R(0.1) && x[2] == 0);
        assert_memory_equal(&r, &r0, sizeof r);
        tu_arena_close(&t, 0);
        /* exact size, with something already in the arena */
        tu_arena_open(&t, need + 64);
        assert_non_null(mvg_arena_alloc(&t.a, 64));
        {
            size_t used = t.a.used;
            assert_ok(mvg_lm_solve(&p, &o, x, &r, &t.a));
            assert_int_equal(t.a.used, used);
            assert_true(mvg_arena_high_water(&t.a) <= need + 64);
        }
        tu_arena_close(&t, 64);
        assert_near(x[1], 0.7, 0.05);
    }
}

/* ---------------------------------------------------------------- covariance */

/* y = a + b t: cov = s^2 (X^T X)^-1 in closed form */
static int line_f(void *u, const mvg_real *x, mvg_real *f)
{
    const mvg_real *t = (const mvg_real *)u;
    int i;
    for (i = 0; i < 10; i++) f[i] = x[0] + x[1] * t[i];
    return 0;
}

static int line_j(void *u, const mvg_real *x, mvg_real *J)
{
    const mvg_real *t = (const mvg_real *)u;
    int i;
    (void)x;
    for (i = 0; i < 10; i++) {
        J[2 * i] = 1;
        J[2 * i + 1] = t[i];
    }
    return 0;
}

static void test_covariance(void **state)
{
    mvg_real t[10], y[10], x[2] = {0, 0}, cov[4 * 3], s2;
    double st = 0, stt = 0, det, rss = 0;
    mvg_lm_problem p = make_problem(2, 10, line_f, line_j, t);
    mvg_lm_report r;
    tu_arena ta;
    int i;
    (void)state;
    for (i = 0; i < 10; i++) {
        t[i] = (mvg_real)(i - 3);
        y[i] = (mvg_real)(2.0 - 0.5 * i + 0.1 * sin(3.0 * i));
        st += (double)t[i];
        stt += (double)t[i] * (double)t[i];
    }
    p.yhat = y;
    assert_ok(run(&p, NULL, x, &r));
    for (i = 0; i < 10; i++) {
        double e = (double)y[i] - (double)x[0] - (double)x[1] * (double)t[i];
        rss += e * e;
    }
    det = 10 * stt - st * st;
    tu_arena_open(&ta, mvg_lm_covariance_workspace(&p));
    for (i = 0; i < 12; i++) cov[i] = -7;
    assert_ok(mvg_lm_covariance(&p, NULL, x, MVG_LM_COV_RESIDUAL, cov, 3, &s2, &ta.a));
    assert_near(s2, rss / 8, TOL(1e4) * rss);
    assert_near(cov[0], rss / 8 * stt / det, TOL(1e3) * rss);
    assert_near(cov[1], -rss / 8 * st / det, TOL(1e3) * rss);
    assert_near(cov[3], cov[1], TOL(10) * rss);
    assert_near(cov[4], rss / 8 * 10 / det, TOL(1e3) * rss);
    assert_true(cov[2] == -7 && cov[5] == -7);     /* ldc = 3: padding untouched */
    assert_ok(mvg_lm_covariance(&p, NULL, x, MVG_LM_COV_UNSCALED, cov, 2, NULL, &ta.a));
    assert_near(cov[0], stt / det, TOL(1e3));
    assert_near(cov[3], 10 / det, TOL(1e3));
    /* invalid, singular, and a short arena */
    assert_status(mvg_lm_covariance(&p, NULL, x, MVG_LM_COV_RESIDUAL, cov, 1, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg_lm_covariance(&p, NULL, x, (mvg_lm_cov_scale)5, cov, 2, NULL, &ta.a), MVG_EINVAL);
    for (i = 0; i < 10; i++) t[i] = 0;   /* the slope is undetermined */
    cov[0] = -7;
    assert_status(mvg_lm_covariance(&p, NULL, x, MVG_LM_COV_RESIDUAL, cov, 2, NULL, &ta.a), MVG_ESINGULAR);
    assert_true(cov[0] == -7);
    tu_arena_close(&ta, 0);
    tu_arena_open(&ta, mvg_lm_covariance_workspace(&p) - 1);
    assert_status(mvg_lm_covariance(&p, NULL, x, MVG_LM_COV_RESIDUAL, cov, 2, NULL, &ta.a), MVG_ENOMEM);
    assert_true(cov[0] == -7);
    tu_arena_close(&ta, 0);
    {
        mvg_lm_problem q = make_problem(2, 2, rosen_f, NULL, NULL);
        tu_arena_open(&ta, mvg_lm_covariance_workspace(&q));
        assert_status(mvg_lm_covariance(&q, NULL, x, MVG_LM_COV_RESIDUAL, cov, 2, NULL, &ta.a), MVG_EINVAL);
        tu_arena_close(&ta, 0);
    }
}

/* ---------------------------------------------------------------- Jacobian check */

static int bad_j(void *u, const mvg_real *x, mvg_real *J)
{
    exp_j(u, x, J);
    J[3 * 7 + 1] *= MVG_R(1.05);        /* one entry 5% off */
    return 0;
}

static void test_check_jacobian(void **state)
{
    exp_data d;
    mvg_lm_problem p;
    mvg_real x[3] = {MVG_R(4.0), MVG_R(0.5), MVG_R(1.5)}, err = -1;
    int row = -1, col = -1;
    tu_arena t;
    (void)state;
    exp_make(&d, 0);
    p = make_problem(3, EXP_N, exp_f, exp_j, &d);
    tu_arena_open(&t, mvg_lm_check_jacobian_workspace(&p));
    assert_ok(mvg_lm_check_jacobian(&p, x, &err, &row, &col, &t.a));
    assert_le(err, 100 * pow(TOL(1), 2.0 / 3.0));
    p.jac = bad_j;
    assert_ok(mvg_lm_check_jacobian(&p, x, &err, &row, &col, &t.a));
    /* 5% off on an entry of 2.8 against the floor ||f|| / |x_1| = 11 */
    assert_true(err > 0.005);
    assert_int_equal(row, 7);
    assert_int_equal(col, 1);
    p.jac = NULL;
    assert_status(mvg_lm_check_jacobian(&p, x, &err, &row, &col, &t.a), MVG_EINVAL);
    tu_arena_close(&t, 0);
    p.jac = exp_j;
    tu_arena_open(&t, mvg_lm_check_jacobian_workspace(&p) - 1);
    err = -1;
    assert_status(mvg_lm_check_jacobian(&p, x, &err, &row, &col, &t.a), MVG_ENOMEM);
    assert_true(err == -1);
    tu_arena_close(&t, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_invalid),
        cmocka_unit_test(test_zero_sizes),
        cmocka_unit_test(test_rosenbrock),
        cmocka_unit_test(test_powell_singular),
        cmocka_unit_test(test_exp_fit),
        cmocka_unit_test(test_weights),
        cmocka_unit_test(test_marquardt_scaling),
        cmocka_unit_test(test_rank_deficient),
        cmocka_unit_test(test_after_step_rotation),
        cmocka_unit_test(test_nan_mid_run),
        cmocka_unit_test(test_nan_retry),
        cmocka_unit_test(test_callbacks_and_limits),
        cmocka_unit_test(test_workspace),
        cmocka_unit_test(test_covariance),
        cmocka_unit_test(test_check_jacobian),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

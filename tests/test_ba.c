/* tests/test_ba.c - block-sparse LM bundle adjustment (Hartley §4.4) on
 * synthetic scenes: BAL camera model, projective cameras with homogeneous
 * points, Euclidean cameras on a rotation manifold with a shared K. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/ba.h"
#include "mvg/chol.h"
#include "../tools/bal_model.h"
#include "../src/opt/ba_internal.h"

/* ------------------------------------------------------------ scene */

#define SC_MAXC 8
#define SC_MAXP 80

typedef struct scene {
    int C, P, N;
    mvg_real x_true[9 * SC_MAXC + 3 * SC_MAXP];
    mvg_real x0[9 * SC_MAXC + 3 * SC_MAXP];      /* perturbed start */
    mvg_ba_obs obs[SC_MAXC * SC_MAXP];
} scene;

/* C BAL cameras at distance 6 looking at the origin, P points in the unit
 * cube, observations with Gaussian noise sigma.  drop: a point k with
 * k % 5 == 1 is seen only by cameras 0 and 1; k % 5 == 2 misses camera
 * (k % C). */
static void scene_make(scene *s, int C, int P, mvg_real sigma, uint64_t seed)
{
    mvg_rng r;
    int j, i, q;
    mvg_rng_seed(&r, seed);
    s->C = C;
    s->P = P;
    s->N = 0;
    for (j = 0; j < C; j++) {
        mvg_real *c = s->x_true + 9 * j;
        c[0] = mvg_rng_range(&r, MVG_R(-0.3), MVG_R(0.3));
        c[1] = MVG_R(0.25) * (mvg_real)j - MVG_R(0.6);
        c[2] = mvg_rng_range(&r, MVG_R(-0.3), MVG_R(0.3));
        c[3] = mvg_rng_range(&r, MVG_R(-0.2), MVG_R(0.2));
        c[4] = mvg_rng_range(&r, MVG_R(-0.2), MVG_R(0.2));
        c[5] = MVG_R(-6.0);
        c[6] = mvg_rng_range(&r, MVG_R(450.0), MVG_R(550.0));
        c[7] = mvg_rng_range(&r, MVG_R(-0.05), MVG_R(0.05));
        c[8] = mvg_rng_range(&r, MVG_R(-0.01), MVG_R(0.01));
    }
    for (i = 0; i < P; i++)
        for (q = 0; q < 3; q++)
            s->x_true[9 * C + 3 * i + q] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
    for (i = 0; i < P; i++)
        for (j = 0; j < C; j++) {
            mvg_ba_obs *o = &s->obs[s->N];
            mvg_real u[2];
            if (i % 5 == 1 && j > 1) continue;
            if (i % 5 == 2 && j == i % C) continue;
            assert_int_equal(bal_project(s->x_true + 9 * j, s->x_true + 9 * C + 3 * i,
                                         u, NULL, NULL), 0);
            o->cam = j;
            o->point = i;
            o->x[0] = u[0] + sigma * mvg_rng_gauss(&r);
            o->x[1] = u[1] + sigma * mvg_rng_gauss(&r);
            s->N++;
        }
    for (i = 0; i < 9 * C + 3 * P; i++) s->x0[i] = s->x_true[i];
    for (j = 0; j < C; j++) {
        mvg_real *c = s->x0 + 9 * j;
        for (q = 0; q < 3; q++) c[q] += mvg_rng_range(&r, MVG_R(-0.02), MVG_R(0.02));
        for (q = 3; q < 6; q++) c[q] += mvg_rng_range(&r, MVG_R(-0.05), MVG_R(0.05));
        c[6] *= 1 + mvg_rng_range(&r, MVG_R(-0.03), MVG_R(0.03));
        c[7] = 0;
        c[8] = 0;
    }
    for (i = 0; i < 3 * P; i++)
        s->x0[9 * C + i] += mvg_rng_range(&r, MVG_R(-0.05), MVG_R(0.05));
}

static void scene_problem(const scene *s, mvg_ba_problem *pb)
{
    memset(pb, 0, sizeof *pb);
    pb->n_cams = s->C;
    pb->n_points = s->P;
    pb->cam_dim = 9;
    pb->point_dim = 3;
    pb->n_obs = s->N;
    pb->obs = s->obs;
    pb->project = bal_ba_project;
}

/* Solve with an arena of exactly the queried size (canaries checked). */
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

static double cost_at(const mvg_ba_problem *pb, const mvg_ba_options *o, const mvg_real *x)
{
    mvg_real c = -1;
    assert_ok(mvg_ba_cost(pb, o, x, &c));
    return (double)c;
}

/* CG's default residual target is sqrt(eps)/10: agreement with the dense
 * solve is bounded by it, not by eps */
#define CG_REL(dbl, flt) (MVG_EPS > 1e-10 ? (flt) : (dbl))

/* The matrix-free solver (MVG_BA_CG) from the same start as the dense one:
 * the same minimum (cost to rel_cost, every parameter to rel_x of its
 * size), in a smaller arena when the problem has many observations per
 * parameter.  Returns the CG report. */
static mvg_ba_report cg_vs_dense(const mvg_ba_problem *pb, const mvg_ba_options *o0,
                                 const mvg_real *x0, size_t nx, double rel_cost, double rel_x)
{
    mvg_real xd[3 + 12 * 8 + 4 * 80], xc[3 + 12 * 8 + 4 * 80];
    mvg_ba_options o = *o0;
    mvg_ba_report rd, rc;
    size_t i;
    double xmax = 0;
    assert_true(nx <= sizeof xd / sizeof xd[0]);
    memcpy(xd, x0, nx * sizeof(mvg_real));
    memcpy(xc, x0, nx * sizeof(mvg_real));
    o.solver = MVG_BA_DENSE;
    (void)solve(pb, &o, xd, &rd);
    o.solver = MVG_BA_CG;
    (void)solve(pb, &o, xc, &rc);
    assert_int_equal(mvg_ba_workspace_bound(pb, pb->n_obs, &o), mvg_ba_workspace(pb, &o));
    {   /* with the Jacobian kept: the same arithmetic, so the same x bit
         * for bit, and fewer project() calls than matrix-free */
        mvg_real xs[3 + 12 * 8 + 4 * 80];
        mvg_ba_report rs;
        size_t w_free = mvg_ba_workspace(pb, &o), w_store;
        int cnt[80] = {0}, most = 0, k;
        for (k = 0; k < pb->n_obs; k++)
            if (++cnt[pb->obs[k].point] > most) most = cnt[pb->obs[k].point];
        memcpy(xs, x0, nx * sizeof(mvg_real));
        o.cg_store_jacobian = 1;
        (void)solve(pb, &o, xs, &rs);
        if (most <= pb->n_cams) {      /* every point fit the one-point buffer */
            assert_memory_equal(xs, xc, nx * sizeof(mvg_real));
            assert_true(rs.cg_iterations == rc.cg_iterations && rs.n_solves == rc.n_solves);
            /* matrix-free: one pass of project() per CG iteration and up
             * to two more per solve (right-hand side; back-substitution
             * when the solve succeeded) on top of the stored run's */
            assert_true(rc.n_jacobians > rs.n_jacobians + rc.cg_iterations + rc.n_solves - 1);
            assert_true(rc.n_jacobians <= rs.n_jacobians + rc.cg_iterations + 2 * rc.n_solves);
        } else {                       /* there, only the preconditioner differs */
            assert_near(rs.final_cost, rd.final_cost, rel_cost * rd.final_cost);
        }
        w_store = mvg_ba_workspace(pb, &o);
        assert_true(w_store > w_free);
        o.solver = MVG_BA_DENSE;
        assert_true(w_store < mvg_ba_workspace(pb, &o));    /* no reduced matrix */
        o.solver = MVG_BA_CG;
        o.cg_store_jacobian = 0;
    }
    assert_true(rc.cg_iterations > 0 && rd.cg_iterations == 0);
    assert_true(rc.final_cost < rc.initial_cost);
    assert_near(rc.final_cost, cost_at(pb, &o, xc), TOL(10) * rc.final_cost);
    assert_near(rc.final_cost, rd.final_cost, rel_cost * rd.final_cost);
    for (i = 0; i < nx; i++)
        if (fabs((double)xd[i]) > xmax) xmax = fabs((double)xd[i]);
    for (i = 0; i < nx; i++)
        assert_near(xc[i], xd[i], rel_x * (fabs((double)xd[i]) + 1e-3 * xmax));
    return rc;
}

/* ------------------------------------------------------------ tests */

/* The gain-ratio damping (Nielsen) against Hartley's factors on the
 * synthetic scene, plain and with a Cauchy loss, dense and CG: the same
 * minimum (cost, every parameter), the cost at the returned x, the step
 * counts adding up. */
static void test_damping_gain_ratio(void **state)
{
    scene s;
    mvg_ba_problem pb;
    unsigned char fixc[SC_MAXC] = {1, 1};     /* no gauge freedom left */
    int v;
    (void)state;
    scene_make(&s, 6, 60, MVG_R(0.5), 11);
    memcpy(s.x0, s.x_true, 18 * sizeof(mvg_real));
    scene_problem(&s, &pb);
    pb.fixed_cams = fixc;
    for (v = 0; v < 4; v++) {
        mvg_real x[2][sizeof s.x0 / sizeof s.x0[0]];
        mvg_ba_options o;
        mvg_ba_report r[2];
        size_t nx = mvg_ba_n_params(&pb), i;
        int m;
        for (m = 0; m < 2; m++) {
            mvg_ba_options_default(&o);
            o.damping = m ? MVG_BA_DAMP_GAIN_RATIO : MVG_BA_DAMP_HARTLEY;
            o.solver = v & 1 ? MVG_BA_CG : MVG_BA_DENSE;
            o.cg_tol = MVG_EPS > 1e-10 ? MVG_R(1e-5) : MVG_R(1e-12);
            if (v & 2) { o.loss = MVG_BA_LOSS_CAUCHY; o.loss_scale = 1; }
            o.ftol = MVG_EPS > 1e-10 ? MVG_R(1e-6) : MVG_R(1e-12);
            o.max_iter = 200;
            memcpy(x[m], s.x0, sizeof x[m]);
            assert_ok(solve(&pb, &o, x[m], &r[m]));
            assert_near(r[m].final_cost, cost_at(&pb, &o, x[m]), TOL(10) * r[m].final_cost);
            assert_int_equal(r[m].n_solves, r[m].iterations + r[m].n_rejected +
                             (r[m].termination == MVG_BA_CONV_STEP));
            assert_true(r[m].n_linear_solves <= r[m].n_solves);
            assert_true(r[m].final_cost < 0.1 * r[m].initial_cost);
        }
        assert_near(r[1].final_cost, r[0].final_cost, CG_REL(1e-9, 1e-4) * r[0].final_cost);
        for (i = 0; i < nx; i++)
            assert_near(x[1][i], x[0][i], CG_REL(1e-5, 3e-2) * (fabs((double)x[0][i]) + 1));
    }
}


/* Analytic BAL Jacobians against central differences, at generic and at
 * zero / tiny rotations (the series branch). */
static void test_bal_jacobian_fd(void **state)
{
    mvg_rng r;
    int trial, i, j;
    (void)state;
    mvg_rng_seed(&r, 11);
    for (trial = 0; trial < 40; trial++) {
        mvg_real cam[9], X[3], u[2], Jc[18], Jp[6], wscale;
        wscale = trial < 5 ? 0 : trial < 10 ? MVG_R(1e-5) : MVG_R(1.5);
        for (i = 0; i < 3; i++) cam[i] = wscale * mvg_rng_range(&r, -1, 1);
        for (i = 3; i < 6; i++) cam[i] = mvg_rng_range(&r, -1, 1);
        cam[5] -= 8;
        cam[6] = mvg_rng_range(&r, 300, 800);
        cam[7] = mvg_rng_range(&r, MVG_R(-0.2), MVG_R(0.2));
        cam[8] = mvg_rng_range(&r, MVG_R(-0.05), MVG_R(0.05));
        for (i = 0; i < 3; i++) X[i] = mvg_rng_range(&r, -1, 1);
        assert_int_equal(bal_project(cam, X, u, Jc, Jp), 0);
        for (j = 0; j < 12; j++) {
            mvg_real cp[9], cm[9], Xp[3], Xm[3], up[2], um[2], h, *v, *w;
            memcpy(cp, cam, sizeof cp); memcpy(cm, cam, sizeof cm);
            memcpy(Xp, X, sizeof Xp); memcpy(Xm, X, sizeof Xm);
            v = j < 9 ? cp + j : Xp + (j - 9);
            w = j < 9 ? cm + j : Xm + (j - 9);
            h = MVG_M(cbrt)(MVG_EPS) * (MVG_M(fabs)(*v) + MVG_R(0.1));
            *v += h; *w -= h;
            bal_project(cp, Xp, up, NULL, NULL);
            bal_project(cm, Xm, um, NULL, NULL);
            for (i = 0; i < 2; i++) {
                double fd = ((double)up[i] - (double)um[i]) / (2.0 * (double)h);
                double an = j < 9 ? (double)Jc[9 * i + j] : (double)Jp[3 * i + j - 9];
                /* central-difference error ~ eps^(2/3) relative to the scale
                 * of u (hundreds of pixels) */
                double tol = 200 * pow((double)MVG_EPS, 2.0 / 3) *
                             (fabs(an) + fabs((double)u[i]) + 1);
                assert_near(an, fd, tol);
            }
        }
    }
}

/* A synthetic scene with missing observations and points seen by only two
 * cameras, solved from a perturbed start: the cost must come down to the
 * noise level (at or below the cost of the true parameters, and about
 * sigma^2/2 per residual), and with cameras 0 and 1 fixed (no gauge
 * freedom left) the points land on the true ones within the noise. */
static void test_synthetic_noise_level(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    unsigned char fixc[SC_MAXC] = {1, 1};
    mvg_real x[sizeof s.x0 / sizeof s.x0[0]];
    double c_true, err = 0, err0 = 0, err2 = 0, err20 = 0, sigma = 0.5, expect;
    int i, q, nfree;
    (void)state;
    scene_make(&s, 6, 60, MVG_R(0.5), 5);
    scene_problem(&s, &pb);
    for (i = 0; i < 9 * 2; i++) s.x0[i] = s.x_true[i];   /* fixed = true */
    pb.fixed_cams = fixc;
    mvg_ba_options_default(&o);
    memcpy(x, s.x0, sizeof x);
    c_true = cost_at(&pb, &o, s.x_true);
    assert_true(cost_at(&pb, &o, x) > 20 * c_true);
    assert_ok(solve(&pb, &o, x, &rep));
    assert_true(rep.termination == MVG_BA_CONV_COST || rep.termination == MVG_BA_CONV_STEP ||
                rep.termination == MVG_BA_CONV_GRAD || rep.termination == MVG_BA_NO_REDUCTION);
    assert_true(rep.iterations >= 2 && rep.iterations <= 50);
    assert_near(rep.final_cost, cost_at(&pb, &o, x), TOL(1));
    assert_le(rep.final_cost, c_true * (1 + 1e-6));
    nfree = 9 * 4 + 3 * s.P;
    expect = 0.5 * sigma * sigma * (2.0 * s.N - nfree);
    assert_true(rep.final_cost > 0.6 * expect && rep.final_cost < 1.5 * expect);
    assert_near(rep.initial_cost, cost_at(&pb, &o, s.x0), TOL(10) * rep.initial_cost);
    for (i = 0; i < s.P; i++)               /* RMS point errors, start vs end */
        for (q = 0; q < 3; q++) {
            size_t at = 9 * (size_t)s.C + 3 * i + q;
            double e = (double)x[at] - (double)s.x_true[at];
            double e0 = (double)s.x0[at] - (double)s.x_true[at];
            if (i % 5 == 1) { err2 += e * e; err20 += e0 * e0; }
            else { err += e * e; err0 += e0 * e0; }
        }
    /* start RMS ~0.03; the noise (0.5 px at f = 500, depth 6) allows
     * ~0.005 with 4-6 views, somewhat more with two */
    assert_le(sqrt(err0 / (2.4 * s.P)), 0.035);
    assert_le(sqrt(err / (2.4 * s.P)), 0.01);
    assert_le(sqrt(err2 / (0.6 * s.P)), 0.015);     /* seen by two cameras */
    for (i = 0; i < 18; i++) assert_true(x[i] == s.x_true[i]);   /* fixed, exactly */
}

/* Fixed blocks and fixed single coordinates keep their values bit for bit
 * while the rest moves. */
static void test_fixed_exact(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    unsigned char fixc[SC_MAXC] = {1, 0, 0, 1};
    unsigned char fixp[SC_MAXP] = {0};
    unsigned char fixt[9 * SC_MAXC + 3 * SC_MAXP] = {0};
    mvg_real x[sizeof s.x0 / sizeof s.x0[0]];
    int i, C = 5;
    (void)state;
    scene_make(&s, C, 40, MVG_R(0.3), 9);
    scene_problem(&s, &pb);
    fixp[3] = fixp[17] = 1;
    fixt[9 * 2 + 6] = 1;                /* f of camera 2 */
    fixt[9 * 4 + 0] = 1;                /* w_x of camera 4 */
    fixt[9 * C + 3 * 7 + 2] = 1;        /* z of point 7 */
    pb.fixed_cams = fixc;
    pb.fixed_points = fixp;
    pb.fixed_params = fixt;
    /* the held values are the true ones, so the optimum is at noise level */
    for (i = 0; i < 9; i++) { s.x0[i] = s.x_true[i]; s.x0[27 + i] = s.x_true[27 + i]; }
    s.x0[9 * 2 + 6] = s.x_true[9 * 2 + 6];
    s.x0[9 * 4] = s.x_true[9 * 4];
    s.x0[9 * C + 3 * 7 + 2] = s.x_true[9 * C + 3 * 7 + 2];
    for (i = 0; i < 3; i++) {
        s.x0[9 * C + 9 + i] = s.x_true[9 * C + 9 + i];
        s.x0[9 * C + 51 + i] = s.x_true[9 * C + 51 + i];
    }
    mvg_ba_options_default(&o);
    memcpy(x, s.x0, sizeof x);
    assert_ok(solve(&pb, &o, x, &rep));
    assert_true(rep.initial_cost > 10 * rep.final_cost);
    assert_le(rep.final_cost, cost_at(&pb, &o, s.x_true) * (1 + 1e-6));
    for (i = 0; i < 9; i++) {
        assert_true(x[i] == s.x0[i]);
        assert_true(x[27 + i] == s.x0[27 + i]);
    }
    assert_true(x[9 * 2 + 6] == s.x0[9 * 2 + 6]);
    assert_true(x[9 * 4] == s.x0[9 * 4]);
    assert_true(x[9 * C + 3 * 7 + 2] == s.x0[9 * C + 3 * 7 + 2]);
    for (i = 0; i < 3; i++) {
        assert_true(x[9 * C + 9 + i] == s.x0[9 * C + 9 + i]);
        assert_true(x[9 * C + 51 + i] == s.x0[9 * C + 51 + i]);
    }
    assert_true(x[9 * 2 + 5] != s.x0[9 * 2 + 5]);     /* free ones moved */
    assert_true(x[9 * 4 + 1] != s.x0[9 * 4 + 1]);
    assert_true(x[9 * C + 3 * 7] != s.x0[9 * C + 3 * 7]);
}

/* ---- Euclidean cameras on a rotation manifold with a shared K -------- */

/* camera ambient [R (9, row-major) | t (3)], tangent [angles (3) | dt (3)];
 * shared K = (f, cx, cy); u = (f P_x / P_z + cx, f P_y / P_z + cy),
 * P = R X + t (camera looks along +z). */
static int eu_project(void *user, int k, int cam, int pt, const mvg_real *K,
                      const mvg_real *c, const mvg_real *X, mvg_real pred[2],
                      mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    mvg_real P[3], a, b;
    int i, q;
    (void)user; (void)k; (void)cam; (void)pt;
    for (i = 0; i < 3; i++)
        P[i] = c[3 * i] * X[0] + c[3 * i + 1] * X[1] + c[3 * i + 2] * X[2] + c[9 + i];
    if (!(P[2] > 0)) return 1;
    a = P[0] / P[2];
    b = P[1] / P[2];
    pred[0] = K[0] * a + K[1];
    pred[1] = K[0] * b + K[2];
    if (!Jc) return 0;
    Js[0] = a; Js[1] = 1; Js[2] = 0;
    Js[3] = b; Js[4] = 0; Js[5] = 1;
    {
        /* du/dP = f/Pz [1 0 -a; 0 1 -b]; dP/dt = I; dP/dX = R;
         * dP/dangles = -R [X]_x (R <- R Delta, Delta ~ I + [d]_x) */
        mvg_real D[6], RS[9];
        D[0] = K[0] / P[2]; D[1] = 0; D[2] = -K[0] * a / P[2];
        D[3] = 0; D[4] = K[0] / P[2]; D[5] = -K[0] * b / P[2];
        for (i = 0; i < 3; i++) {      /* RS = -R [X]_x */
            const mvg_real *Ri = c + 3 * i;
            RS[3 * i + 0] = -(Ri[1] * X[2] - Ri[2] * X[1]);
            RS[3 * i + 1] = -(Ri[2] * X[0] - Ri[0] * X[2]);
            RS[3 * i + 2] = -(Ri[0] * X[1] - Ri[1] * X[0]);
        }
        for (i = 0; i < 2; i++)
            for (q = 0; q < 3; q++) {
                Jc[6 * i + q] = D[3 * i] * RS[q] + D[3 * i + 1] * RS[3 + q] + D[3 * i + 2] * RS[6 + q];
                Jc[6 * i + 3 + q] = D[3 * i + q];
                Jp[3 * i + q] = D[3 * i] * c[q] + D[3 * i + 1] * c[3 + q] + D[3 * i + 2] * c[6 + q];
            }
    }
    return 0;
}

/* R <- R Rx(theta) Ry(phi) Rz(kappa) (incremental Euler, Hartley §5). */
static int eu_plus(void *user, mvg_ba_block kind, int index, const mvg_real *x,
                   const mvg_real *d, mvg_real *xn)
{
    int i, j, l, *calls = (int *)user;
    (void)index;
    calls[kind]++;
    if (kind != MVG_BA_CAMERA) {
        for (i = 0; i < 3; i++) xn[i] = x[i] + d[i];
        return 0;
    }
    {
        mvg_real cx = MVG_M(cos)(d[0]), sx = MVG_M(sin)(d[0]);
        mvg_real cy = MVG_M(cos)(d[1]), sy = MVG_M(sin)(d[1]);
        mvg_real cz = MVG_M(cos)(d[2]), sz = MVG_M(sin)(d[2]);
        mvg_real Rx[9] = {1, 0, 0, 0, 0, 0, 0, 0, 0}, Ry[9], Rz[9], T[9], D[9];
        Rx[4] = cx; Rx[5] = -sx; Rx[7] = sx; Rx[8] = cx;
        Ry[0] = cy; Ry[1] = 0; Ry[2] = sy; Ry[3] = 0; Ry[4] = 1; Ry[5] = 0;
        Ry[6] = -sy; Ry[7] = 0; Ry[8] = cy;
        Rz[0] = cz; Rz[1] = -sz; Rz[2] = 0; Rz[3] = sz; Rz[4] = cz; Rz[5] = 0;
        Rz[6] = 0; Rz[7] = 0; Rz[8] = 1;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                T[3 * i + j] = 0;
                for (l = 0; l < 3; l++) T[3 * i + j] += Rx[3 * i + l] * Ry[3 * l + j];
            }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                D[3 * i + j] = 0;
                for (l = 0; l < 3; l++) D[3 * i + j] += T[3 * i + l] * Rz[3 * l + j];
            }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                xn[3 * i + j] = 0;
                for (l = 0; l < 3; l++) xn[3 * i + j] += x[3 * i + l] * D[3 * l + j];
            }
        for (i = 0; i < 3; i++) xn[9 + i] = x[9 + i] + d[3 + i];
    }
    return 0;
}

/* Rotation about axis (unit-normalised) by angle. */
static void rot_axis(mvg_real ax, mvg_real ay, mvg_real az, mvg_real ang, mvg_real R[9])
{
    mvg_real n = MVG_M(sqrt)(ax * ax + ay * ay + az * az), c = MVG_M(cos)(ang), s = MVG_M(sin)(ang), v;
    ax /= n; ay /= n; az /= n;
    v = 1 - c;
    R[0] = c + ax * ax * v;      R[1] = ax * ay * v - az * s; R[2] = ax * az * v + ay * s;
    R[3] = ay * ax * v + az * s; R[4] = c + ay * ay * v;      R[5] = ay * az * v - ax * s;
    R[6] = az * ax * v - ay * s; R[7] = az * ay * v + ax * s; R[8] = c + az * az * v;
}

#define EU_C 5
#define EU_P 40

/* Shared K converges, cameras move on the manifold (R stays a rotation),
 * camera 0 and the scale (t_x of camera 1) held fixed.  Noise-free: the
 * cost goes to ~0 and K is recovered. */

/* Reference covariance of the shared block for the shared-K manifold
 * problem: the dense normal matrix J^T J over the free tangent
 * coordinates, inverted by a Cholesky in double whatever mvg_real is (a
 * float Cholesky of this 97 x 97 system fails); its shared rows x
 * sigma2. */
static void eu_cov_reference(const mvg_ba_problem *pb, const mvg_real *x, double sigma2,
                             double cov[9])
{
    enum { NT = 3 + 6 * EU_C + 3 * EU_P };
    static double N[NT * NT], L[NT * NT], y[NT];
    int map[NT], nf = 0, k, i, j, l;
    const unsigned char *fc = pb->fixed_cams, *ft = pb->fixed_params;
    for (i = 0; i < NT; i++) {
        int cam = i >= 3 && i < 3 + 6 * EU_C ? (i - 3) / 6 : -1;
        int fixed = (ft && ft[i]) || (cam >= 0 && fc && fc[cam]);
        map[i] = fixed ? -1 : nf++;
    }
    memset(N, 0, sizeof N);
    for (k = 0; k < pb->n_obs; k++) {
        const mvg_ba_obs *ob = &pb->obs[k];
        mvg_real pred[2], Js[6], Jc[12], Jp[6];
        double row[2][NT];
        int r;
        assert_int_equal(eu_project(NULL, k, ob->cam, ob->point, x, x + 3 + 12 * ob->cam,
                                    x + 3 + 12 * EU_C + 3 * ob->point, pred, Js, Jc, Jp), 0);
        memset(row, 0, sizeof row);
        for (r = 0; r < 2; r++) {
            for (i = 0; i < 3; i++) row[r][i] = (double)Js[3 * r + i];
            for (i = 0; i < 6; i++) row[r][3 + 6 * ob->cam + i] = (double)Jc[6 * r + i];
            for (i = 0; i < 3; i++) row[r][3 + 6 * EU_C + 3 * ob->point + i] = (double)Jp[3 * r + i];
        }
        for (i = 0; i < NT; i++)
            for (j = 0; j < NT; j++)
                if (map[i] >= 0 && map[j] >= 0)
                    N[map[i] * nf + map[j]] += row[0][i] * row[0][j] + row[1][i] * row[1][j];
    }
    for (j = 0; j < nf; j++) {                  /* L L^T = N */
        double t = N[j * nf + j];
        for (l = 0; l < j; l++) t -= L[j * nf + l] * L[j * nf + l];
        assert_true(t > 0);
        L[j * nf + j] = sqrt(t);
        for (i = j + 1; i < nf; i++) {
            double u = N[i * nf + j];
            for (l = 0; l < j; l++) u -= L[i * nf + l] * L[j * nf + l];
            L[i * nf + j] = u / L[j * nf + j];
        }
    }
    for (i = 0; i < 9; i++) cov[i] = 0;
    for (i = 0; i < 3; i++) {
        if (map[i] < 0) continue;
        for (j = 0; j < nf; j++) {              /* L y = e */
            double t = j == map[i] ? 1 : 0;
            for (l = 0; l < j; l++) t -= L[j * nf + l] * y[l];
            y[j] = t / L[j * nf + j];
        }
        for (j = nf - 1; j >= 0; j--) {         /* L^T z = y */
            double t = y[j];
            for (l = j + 1; l < nf; l++) t -= L[l * nf + j] * y[l];
            y[j] = t / L[j * nf + j];
        }
        for (j = 0; j < 3; j++)
            if (map[j] >= 0) cov[3 * j + i] = sigma2 * y[map[j]];
    }
}

static void test_shared_manifold(void **state)
{
    mvg_real x[3 + 12 * EU_C + 3 * EU_P], xt[3 + 12 * EU_C + 3 * EU_P];
    mvg_real x0[3 + 12 * EU_C + 3 * EU_P];
    mvg_ba_obs obs[EU_C * EU_P];
    unsigned char fixc[EU_C] = {1};
    unsigned char fixt[3 + 6 * EU_C + 3 * EU_P] = {0};
    int calls[3] = {0, 0, 0}, i, j, q, N = 0;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    mvg_rng r;
    double err = 0;
    (void)state;
    mvg_rng_seed(&r, 77);
    xt[0] = 800; xt[1] = 320; xt[2] = 240;
    for (j = 0; j < EU_C; j++) {             /* cameras on an arc, facing the origin */
        mvg_real *c = xt + 3 + 12 * j, ang = MVG_R(0.15) * (mvg_real)(j - 2);
        rot_axis(MVG_R(0.1), 1, MVG_R(0.05), ang, c);
        c[9] = mvg_rng_range(&r, MVG_R(-0.1), MVG_R(0.1));
        c[10] = mvg_rng_range(&r, MVG_R(-0.1), MVG_R(0.1));
        c[11] = 5;
    }
    for (i = 0; i < 3 * EU_P; i++) xt[3 + 12 * EU_C + i] = mvg_rng_range(&r, -1, 1);
    for (i = 0; i < EU_P; i++)
        for (j = 0; j < EU_C; j++) {
            if ((i + j) % 7 == 3) continue;           /* missing */
            obs[N].cam = j;
            obs[N].point = i;
            assert_int_equal(eu_project(NULL, N, j, i, xt, xt + 3 + 12 * j,
                                        xt + 3 + 12 * EU_C + 3 * i, obs[N].x, NULL, NULL, NULL), 0);
            N++;
        }
    memcpy(x, xt, sizeof x);
    x[0] = 880; x[1] = 300; x[2] = 255;               /* K off by 10% / 20 px */
    for (j = 1; j < EU_C; j++) {
        mvg_real d[6], tmp[12];
        for (q = 0; q < 6; q++) d[q] = mvg_rng_range(&r, MVG_R(-0.02), MVG_R(0.02));
        d[3] = 0;                                     /* t_x of cam 1 is the scale */
        eu_plus(calls, MVG_BA_CAMERA, j, x + 3 + 12 * j, d, tmp);
        memcpy(x + 3 + 12 * j, tmp, sizeof tmp);
    }
    for (i = 0; i < 3 * EU_P; i++) x[3 + 12 * EU_C + i] += mvg_rng_range(&r, MVG_R(-0.03), MVG_R(0.03));
    memset(&pb, 0, sizeof pb);
    pb.n_cams = EU_C; pb.n_points = EU_P;
    pb.shared_dim = 3; pb.cam_dim = 12; pb.cam_tan = 6; pb.point_dim = 3;
    pb.n_obs = N; pb.obs = obs;
    pb.project = eu_project; pb.plus = eu_plus; pb.user = calls;
    pb.fixed_cams = fixc;
    fixt[3 + 6 * 1 + 3] = 1;
    pb.fixed_params = fixt;
    assert_int_equal(mvg_ba_n_params(&pb), 3 + 12 * EU_C + 3 * EU_P);
    assert_int_equal(mvg_ba_n_tangent(&pb), 3 + 6 * EU_C + 3 * EU_P);
    mvg_ba_options_default(&o);
    o.ftol = 0; o.xtol = 0;
    o.max_iter = 60;
    o.gtol = MVG_R(1e-7);
    calls[0] = calls[1] = calls[2] = 0;
    memcpy(x0, x, sizeof x);
    (void)solve(&pb, &o, x, &rep);
    assert_true(rep.initial_cost > 1e3);
    assert_le(rep.final_cost, TOL(1e4) * rep.initial_cost);
    assert_near(x[0], 800, 800 * TOL(1e4));
    assert_near(x[1], 320, 320 * TOL(1e5));
    assert_near(x[2], 240, 240 * TOL(1e5));
    assert_true(calls[MVG_BA_SHARED] > 0 && calls[MVG_BA_POINT] > 0);
    assert_true(calls[MVG_BA_CAMERA] == (EU_C - 1) * calls[MVG_BA_SHARED]);
    for (i = 0; i < 12; i++) assert_true(x[3 + i] == xt[3 + i]);    /* camera 0 */
    assert_true(x[3 + 12 + 9] == xt[3 + 12 + 9]);                    /* t_x of 1 */
    for (j = 0; j < EU_C; j++) {          /* R^T R = I and R close to truth */
        const mvg_real *R = x + 3 + 12 * j;
        for (i = 0; i < 3; i++)
            for (q = 0; q < 3; q++) {
                double d = (double)(R[i] * R[q] + R[3 + i] * R[3 + q] + R[6 + i] * R[6 + q]);
                assert_near(d, i == q ? 1.0 : 0.0, TOL(200));
                if (fabs((double)R[3 * i + q] - (double)xt[3 + 12 * j + 3 * i + q]) > err)
                    err = fabs((double)R[3 * i + q] - (double)xt[3 + 12 * j + 3 * i + q]);
            }
    }
    assert_le(err, TOL(1e5));
    {   /* the shared block's covariance, dense and matrix-free, against a
         * double-precision inverse of J^T J; one byte short refused, cov
         * untouched */
        mvg_real cc[9];
        double cref[9], cmax = 0, dmax = 0;
        tu_arena ta;
        size_t need;
        mvg_ba_options oc;
        int sv;
        eu_cov_reference(&pb, x, 0.25, cref);
        for (i = 0; i < 9; i++)
            if (fabs(cref[i]) > cmax) cmax = fabs(cref[i]);
        assert_true(cmax > 0);
        for (sv = 0; sv < 2; sv++) {
            mvg_ba_options_default(&oc);
            oc.solver = sv ? MVG_BA_CG : MVG_BA_DENSE;
            need = mvg_ba_shared_covariance_workspace(&pb, pb.n_obs, &oc);
            assert_true(need > 0 && need < mvg_ba_workspace(&pb, &oc) + 4096);
            tu_arena_open(&ta, need);
            assert_ok(mvg_ba_shared_covariance(&pb, &oc, x, MVG_R(0.25), cc, &ta.a));
            assert_int_equal(mvg_arena_high_water(&ta.a), need);   /* the query is exact */
            need = mvg_arena_high_water(&ta.a);
            tu_arena_close(&ta, 0);
            {   /* one byte short of what it used: ENOMEM, cov untouched */
                mvg_real c7[9];
                tu_arena_open(&ta, need - 1);
                for (i = 0; i < 9; i++) c7[i] = 7;
                assert_status(mvg_ba_shared_covariance(&pb, &oc, x, MVG_R(0.25), c7, &ta.a),
                              MVG_ENOMEM);
                for (i = 0; i < 9; i++) assert_true(c7[i] == 7);
                tu_arena_close(&ta, 0);
            }
            for (i = 0; i < 9; i++)
                if (fabs(cc[i] - cref[i]) > dmax) dmax = fabs(cc[i] - cref[i]);
            printf("covariance (%s): max error %.3g of the largest entry %.3g\n",
                   sv ? "CG" : "dense", dmax, cmax);
            /* dense: a direct solve, only rounding: 2.5e-12 of the largest
             * entry measured in double; in float 0.16-1.6% (CG 0.23-0.56%),
             * moving with rounding-level rearrangements of the point
             * passes: the explicit Schur complement cancels in single
             * precision on this problem in pixel units (K = 800, 320, 240;
             * the pipeline normalizes its coordinates first), hence 3e-2.
             * CG: to cg_tol. */
            for (i = 0; i < 9; i++)
                assert_near(cc[i], cref[i], (sv ? CG_REL(1e-6, 1e-2) : CG_REL(1e-9, 3e-2)) * cmax);
            for (i = 0; i < 3; i++) assert_true(cc[4 * i] > 0);
            assert_status(mvg_ba_shared_covariance(&pb, &oc, x, MVG_R(-1), cc, &ta.a), MVG_EINVAL);
            dmax = 0;
        }
    }
    {   /* matrix-free: shared block, fixed camera, a fixed coordinate */
        mvg_ba_report rc;
        mvg_real xc[3 + 12 * EU_C + 3 * EU_P];
        o.max_iter = 3;     /* as below: compare before the cost reaches 0 */
        rc = cg_vs_dense(&pb, &o, x0, sizeof x / sizeof x[0], CG_REL(1e-6, 1e-2), CG_REL(1e-5, 1e-2));
        assert_true(rc.final_cost < 0.1 * rc.initial_cost);
        memcpy(xc, x0, sizeof xc);
        o.solver = MVG_BA_CG;
        (void)solve(&pb, &o, xc, &rc);
        for (i = 0; i < 12; i++) assert_true(xc[3 + i] == xt[3 + i]);  /* camera 0 */
        assert_true(xc[3 + 12 + 9] == x0[3 + 12 + 9]);                   /* t_x of 1 */
        o.solver = MVG_BA_DENSE;
        o.max_iter = 60;
    }
#ifdef MVG_WITH_CHOLMOD
    {   /* the sparse back end with a shared block: same path, same costs */
        mvg_ba_report rc;
        o.solver = MVG_BA_CHOLMOD;
        o.max_iter = 3;     /* the noise-free cost later tends to 0, where a
                               relative comparison means nothing */
        memcpy(x, x0, sizeof x);
        (void)solve(&pb, &o, x, &rc);
        o.solver = MVG_BA_DENSE;
        memcpy(x, x0, sizeof x);
        (void)solve(&pb, &o, x, &rep);
        assert_int_equal(rep.n_solves, rc.n_solves);
        assert_near(rep.final_cost, rc.final_cost, 1e-9 * rep.final_cost);
        assert_true(rep.final_cost < 0.1 * rep.initial_cost);
    }
#endif
}

/* ---- projective cameras, homogeneous 4-vector points (Hartley §6) ---- */

static int pr_project(void *user, int k, int cam, int pt, const mvg_real *sh,
                      const mvg_real *P, const mvg_real *X, mvg_real pred[2],
                      mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    mvg_real y[3];
    int r, c;
    (void)user; (void)k; (void)cam; (void)pt; (void)sh; (void)Js;
    for (r = 0; r < 3; r++)
        y[r] = P[4 * r] * X[0] + P[4 * r + 1] * X[1] + P[4 * r + 2] * X[2] + P[4 * r + 3] * X[3];
    if (y[2] == 0) return 1;
    pred[0] = y[0] / y[2];
    pred[1] = y[1] / y[2];
    if (!Jc) return 0;
    for (r = 0; r < 2; r++) {
        for (c = 0; c < 12; c++) Jc[12 * r + c] = 0;
        for (c = 0; c < 4; c++) {
            Jc[12 * r + 4 * r + c] = X[c] / y[2];
            Jc[12 * r + 8 + c] = -pred[r] * X[c] / y[2];
            Jp[4 * r + c] = (P[4 * r + c] - pred[r] * P[8 + c]) / y[2];
        }
    }
    return 0;
}

static void test_projective_homogeneous(void **state)
{
    enum { C = 4, P = 30 };
    mvg_real xt[12 * C + 4 * P], x[12 * C + 4 * P];
    mvg_ba_obs obs[C * P];
    unsigned char fixc[C] = {1};
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    mvg_rng r;
    int i, j, N = 0;
    double sigma = 0.2, c_true;
    (void)state;
    mvg_rng_seed(&r, 3);
    for (j = 0; j < C; j++) {            /* K [R | t] with random entries mixed in */
        mvg_real R[9], *Pm = xt + 12 * j;
        int a, b;
        rot_axis(MVG_R(0.2), 1, MVG_R(0.1), MVG_R(0.2) * (mvg_real)j, R);
        for (a = 0; a < 3; a++) {
            for (b = 0; b < 3; b++) Pm[4 * a + b] = R[3 * a + b];
            Pm[4 * a + 3] = a == 2 ? 5 : mvg_rng_range(&r, MVG_R(-0.2), MVG_R(0.2));
        }
        for (b = 0; b < 4; b++) {        /* K = diag(500, 500, 1) */
            Pm[b] *= 500; Pm[4 + b] *= 500;
        }
    }
    for (i = 0; i < P; i++) {
        mvg_real *X = xt + 12 * C + 4 * i;
        X[0] = mvg_rng_range(&r, -1, 1); X[1] = mvg_rng_range(&r, -1, 1);
        X[2] = mvg_rng_range(&r, -1, 1); X[3] = 1;
    }
    for (i = 0; i < P; i++)
        for (j = 0; j < C; j++) {
            if (i % 4 == 1 && j >= 2) continue;
            obs[N].cam = j; obs[N].point = i;
            pr_project(NULL, N, j, i, NULL, xt + 12 * j, xt + 12 * C + 4 * i, obs[N].x, NULL, NULL, NULL);
            obs[N].x[0] += (mvg_real)sigma * mvg_rng_gauss(&r);
            obs[N].x[1] += (mvg_real)sigma * mvg_rng_gauss(&r);
            N++;
        }
    memcpy(x, xt, sizeof x);
    for (i = 12; i < 12 * C; i++) x[i] *= 1 + mvg_rng_range(&r, MVG_R(-0.01), MVG_R(0.01));
    for (i = 0; i < 4 * P; i++) x[12 * C + i] += mvg_rng_range(&r, MVG_R(-0.03), MVG_R(0.03));
    memset(&pb, 0, sizeof pb);
    pb.n_cams = C; pb.n_points = P; pb.cam_dim = 12; pb.point_dim = 4;
    pb.n_obs = N; pb.obs = obs; pb.project = pr_project; pb.fixed_cams = fixc;
    mvg_ba_options_default(&o);
    c_true = cost_at(&pb, &o, xt);
    (void)solve(&pb, &o, x, &rep);
    assert_true(rep.initial_cost > 50 * c_true);
    assert_le(rep.final_cost, c_true * (1 + 1e-5));
    assert_true(rep.final_cost > 0.2 * c_true);
    for (i = 0; i < 12; i++) assert_true(x[i] == xt[i]);
    {   /* matrix-free, with a fixed point and a fixed coordinate of
         * camera 1; the scale of each P and X is free, so only the cost
         * (gauge-invariant) is compared */
        unsigned char fixp[P] = {0}, fixt[12 * C + 4 * P] = {0};
        mvg_real x0[12 * C + 4 * P], xc[12 * C + 4 * P];
        mvg_ba_report rc;
        memcpy(x0, xt, sizeof x0);
        for (i = 12; i < 12 * C; i++) x0[i] *= 1 + mvg_rng_range(&r, MVG_R(-0.01), MVG_R(0.01));
        for (i = 4; i < 4 * P; i++) x0[12 * C + i] += mvg_rng_range(&r, MVG_R(-0.03), MVG_R(0.03));
        fixp[0] = 1;                              /* point 0 at the truth */
        fixt[12 + 5] = 1;                         /* P_1[1][1] */
        pb.fixed_points = fixp;
        pb.fixed_params = fixt;
        rc = cg_vs_dense(&pb, &o, x0, sizeof x0 / sizeof x0[0], CG_REL(1e-7, 1e-3), 1e30);
        assert_le(rc.final_cost, c_true * (1 + 1e-5));
        memcpy(xc, x0, sizeof xc);
        o.solver = MVG_BA_CG;
        (void)solve(&pb, &o, xc, &rc);
        for (i = 0; i < 4; i++) assert_true(xc[12 * C + i] == x0[12 * C + i]);
        assert_true(xc[12 + 5] == x0[12 + 5]);
        for (i = 0; i < 12; i++) assert_true(xc[i] == xt[i]);
        /* one CG iteration per solve: inexact steps, still descent */
        o.cg_max_iter = 1;
        memcpy(xc, x0, sizeof xc);
        (void)solve(&pb, &o, xc, &rc);
        assert_true(rc.final_cost < 0.5 * rc.initial_cost);
        assert_true(rc.cg_iterations <= rc.n_solves && rc.cg_iterations >= rc.iterations);
    }
}

/* A camera that sees a point twice (two observations of the same pair):
 * the point has more observations than the matrix-free solver buffers
 * (min(n_obs, n_cams)), so they are evaluated again at each use and the
 * preconditioner leaves out the pair's cross term; the solve is still the
 * dense one's. */
static void test_cg_repeated_pair(void **state)
{
    enum { C = 3, P = 12 };
    mvg_real xt[12 * C + 4 * P], x0[12 * C + 4 * P];
    mvg_ba_obs obs[C * P + 4];
    unsigned char fixc[C] = {1};
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rc;
    mvg_rng r;
    int i, j, N = 0;
    (void)state;
    mvg_rng_seed(&r, 5);
    for (j = 0; j < C; j++) {
        mvg_real R[9], *Pm = xt + 12 * j;
        int a, b;
        rot_axis(MVG_R(0.1), 1, MVG_R(0.2), MVG_R(0.25) * (mvg_real)j, R);
        for (a = 0; a < 3; a++) {
            for (b = 0; b < 3; b++) Pm[4 * a + b] = R[3 * a + b];
            Pm[4 * a + 3] = a == 2 ? 5 : mvg_rng_range(&r, MVG_R(-0.2), MVG_R(0.2));
        }
    }
    for (i = 0; i < P; i++) {
        mvg_real *X = xt + 12 * C + 4 * i;
        X[0] = mvg_rng_range(&r, -1, 1); X[1] = mvg_rng_range(&r, -1, 1);
        X[2] = mvg_rng_range(&r, -1, 1); X[3] = 1;
    }
    for (i = 0; i < P; i++)
        for (j = 0; j < C + (i < 4); j++) {       /* points 0-3: camera 1 twice */
            int cam = j < C ? j : 1;
            obs[N].cam = cam; obs[N].point = i;
            pr_project(NULL, N, cam, i, NULL, xt + 12 * cam, xt + 12 * C + 4 * i, obs[N].x, NULL, NULL, NULL);
            obs[N].x[0] += MVG_R(0.0005) * mvg_rng_gauss(&r);
            obs[N].x[1] += MVG_R(0.0005) * mvg_rng_gauss(&r);
            N++;
        }
    memcpy(x0, xt, sizeof x0);
    for (i = 12; i < 12 * C; i++) x0[i] *= 1 + mvg_rng_range(&r, MVG_R(-0.01), MVG_R(0.01));
    for (i = 0; i < 4 * P; i++) x0[12 * C + i] += mvg_rng_range(&r, MVG_R(-0.02), MVG_R(0.02));
    memset(&pb, 0, sizeof pb);
    pb.n_cams = C; pb.n_points = P; pb.cam_dim = 12; pb.point_dim = 4;
    pb.n_obs = N; pb.obs = obs; pb.project = pr_project; pb.fixed_cams = fixc;
    mvg_ba_options_default(&o);
    rc = cg_vs_dense(&pb, &o, x0, sizeof x0 / sizeof x0[0], CG_REL(1e-7, 1e-3), 1e30);
    assert_true(rc.initial_cost > 10 * cost_at(&pb, &o, xt));
    assert_le(rc.final_cost, cost_at(&pb, &o, xt));   /* the ML point beats the truth */
}

/* ---- weights, robust losses ------------------------------------------ */

static void test_weights_and_loss_values(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_real W[4 * SC_MAXC * SC_MAXP], c1, c4, ch, cc, a = 2;
    double ref_h = 0, ref_c = 0;
    int k;
    (void)state;
    scene_make(&s, 3, 10, MVG_R(3.0), 21);
    scene_problem(&s, &pb);
    mvg_ba_options_default(&o);
    assert_ok(mvg_ba_cost(&pb, &o, s.x_true, &c1));
    for (k = 0; k < s.N; k++) { W[4 * k] = 4; W[4 * k + 1] = W[4 * k + 2] = 0; W[4 * k + 3] = 4; }
    pb.weights = W;
    assert_ok(mvg_ba_cost(&pb, &o, s.x_true, &c4));
    assert_near(c4, 4 * c1, TOL(100) * c4);
    pb.weights = NULL;
    for (k = 0; k < s.N; k++) {            /* reference loss values */
        mvg_real u[2];
        double r0, r1, sq;
        bal_project(s.x_true + 9 * s.obs[k].cam, s.x_true + 9 * s.C + 3 * s.obs[k].point, u, NULL, NULL);
        r0 = (double)u[0] - (double)s.obs[k].x[0];
        r1 = (double)u[1] - (double)s.obs[k].x[1];
        sq = r0 * r0 + r1 * r1;
        ref_h += sq <= 4 ? sq : 2 * 2 * sqrt(sq) - 4;
        ref_c += 4 * log1p(sq / 4);
    }
    o.loss = MVG_BA_LOSS_HUBER; o.loss_scale = a;
    assert_ok(mvg_ba_cost(&pb, &o, s.x_true, &ch));
    o.loss = MVG_BA_LOSS_CAUCHY;
    assert_ok(mvg_ba_cost(&pb, &o, s.x_true, &cc));
    assert_near(ch, ref_h / 2, TOL(100) * ref_h);
    assert_near(cc, ref_c / 2, TOL(100) * ref_c);
    assert_true(cc < ch && ch < c1);
    /* an off-diagonal weight: W = [2 1; 1 3] */
    for (k = 0; k < s.N; k++) { W[4 * k] = 2; W[4 * k + 1] = W[4 * k + 2] = 1; W[4 * k + 3] = 3; }
    pb.weights = W;
    o.loss = MVG_BA_LOSS_NONE;
    assert_ok(mvg_ba_cost(&pb, &o, s.x_true, &c4));
    {
        double ref = 0;
        for (k = 0; k < s.N; k++) {
            mvg_real u[2];
            double r0, r1;
            bal_project(s.x_true + 9 * s.obs[k].cam, s.x_true + 9 * s.C + 3 * s.obs[k].point, u, NULL, NULL);
            r0 = (double)u[0] - (double)s.obs[k].x[0];
            r1 = (double)u[1] - (double)s.obs[k].x[1];
            ref += 2 * r0 * r0 + 2 * r0 * r1 + 3 * r1 * r1;
        }
        assert_near(c4, ref / 2, TOL(100) * ref);
    }
}

/* 15% of the observations are 40-px outliers: with Cauchy the points come
 * back to the truth, plain least squares is pulled away. */
static void test_robust_outliers(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    unsigned char fixc[SC_MAXC] = {1, 1};
    mvg_real x[sizeof s.x0 / sizeof s.x0[0]];
    mvg_rng r;
    double err_ls = 0, err_c = 0;
    int i, k;
    (void)state;
    scene_make(&s, 6, 50, MVG_R(0.3), 31);
    scene_problem(&s, &pb);
    for (i = 0; i < 18; i++) s.x0[i] = s.x_true[i];
    pb.fixed_cams = fixc;
    mvg_rng_seed(&r, 8);
    for (k = 0; k < s.N; k++)
        if (mvg_rng_uniform(&r) < MVG_R(0.15) && s.obs[k].point % 5 != 1) {
            s.obs[k].x[0] += 40;
            s.obs[k].x[1] -= 30;
        }
    mvg_ba_options_default(&o);
    memcpy(x, s.x0, sizeof x);
    (void)solve(&pb, &o, x, &rep);
    for (i = 9 * s.C; i < 9 * s.C + 3 * s.P; i++)
        err_ls += fabs((double)x[i] - (double)s.x_true[i]);
    o.loss = MVG_BA_LOSS_CAUCHY;
    o.loss_scale = 1;
    memcpy(x, s.x0, sizeof x);
    (void)solve(&pb, &o, x, &rep);
    assert_near(rep.final_cost, cost_at(&pb, &o, x), TOL(10) * rep.final_cost);
    for (i = 9 * s.C; i < 9 * s.C + 3 * s.P; i++)
        err_c += fabs((double)x[i] - (double)s.x_true[i]);
    assert_true(err_c < 0.2 * err_ls);
    assert_le(err_c / (3 * s.P), 0.01);
    o.loss = MVG_BA_LOSS_HUBER;
    o.loss_scale = 1;
    memcpy(x, s.x0, sizeof x);
    (void)solve(&pb, &o, x, &rep);
    assert_near(rep.final_cost, cost_at(&pb, &o, x), TOL(10) * rep.final_cost);
    assert_true(rep.final_cost < rep.initial_cost);
    {   /* matrix-free with a robust loss and 2x2 weights: two fixed
         * cameras fix the gauge, so the parameters are compared too */
        mvg_real W[4 * SC_MAXC * SC_MAXP];
        for (k = 0; k < s.N; k++) {
            W[4 * k] = 2; W[4 * k + 1] = W[4 * k + 2] = MVG_R(0.5); W[4 * k + 3] = 1;
        }
        pb.weights = W;
        (void)cg_vs_dense(&pb, &o, s.x0, (size_t)(9 * s.C + 3 * s.P), CG_REL(1e-8, 1e-3),
                          CG_REL(1e-5, 1e-2));
        o.solver = MVG_BA_CG;          /* the arena: no Jacobian, no reduced matrix */
        assert_true(mvg_ba_workspace(&pb, &o) < 0.25 * (double)mvg_ba_workspace_bound(&pb, s.N, NULL));
        pb.weights = NULL;
    }
}

/* A caller's by-point grouping (point_ptr/point_obs): the same solve bit
 * for bit, n_obs + n_points + 1 ints less arena; a wrong one refused. */
static void test_point_grouping(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report r0, r1;
    mvg_real x0[sizeof s.x0 / sizeof s.x0[0]], x1[sizeof s.x0 / sizeof s.x0[0]];
    int ptr[SC_MAXP + 1], idx[SC_MAXC * SC_MAXP], k, j, solver;
    size_t w0, w1;
    (void)state;
    scene_make(&s, 4, 20, MVG_R(0.5), 9);
    scene_problem(&s, &pb);
    for (j = 0; j <= s.P; j++) ptr[j] = 0;
    for (k = 0; k < s.N; k++) ptr[s.obs[k].point + 1]++;
    for (j = 0; j < s.P; j++) ptr[j + 1] += ptr[j];
    for (k = 0; k < s.N; k++) idx[ptr[s.obs[k].point]++] = k;
    for (j = s.P; j > 0; j--) ptr[j] = ptr[j - 1];
    ptr[0] = 0;
    for (solver = 0; solver < 2; solver++) {
        mvg_ba_options_default(&o);
        o.solver = solver ? MVG_BA_CG : MVG_BA_DENSE;
        pb.point_ptr = NULL; pb.point_obs = NULL;
        w0 = mvg_ba_workspace(&pb, &o);
        memcpy(x0, s.x0, sizeof x0);
        assert_ok(solve(&pb, &o, x0, &r0));
        pb.point_ptr = ptr; pb.point_obs = idx;
        w1 = mvg_ba_workspace(&pb, &o);
        assert_true(w1 < w0 && w0 - w1 >= sizeof(int) * (size_t)(s.N + s.P + 1));
        memcpy(x1, s.x0, sizeof x1);
        assert_ok(solve(&pb, &o, x1, &r1));
        assert_memory_equal(x0, x1, sizeof x0);
        assert_true(r0.final_cost == r1.final_cost && r0.n_solves == r1.n_solves);
    }
    memcpy(x1, s.x0, sizeof x1);
    pb.point_obs = NULL;                                   /* one of two */
    assert_status(mvg_ba_cost(&pb, &o, x1, &r1.final_cost), MVG_EINVAL);
    assert_int_equal(mvg_ba_workspace(&pb, &o), 0);
    pb.point_obs = idx;
    k = idx[0]; idx[0] = idx[1]; idx[1] = k;               /* not increasing */
    assert_int_equal(mvg_ba_workspace(&pb, &o), 0);
    idx[1] = idx[0]; idx[0] = k;
    assert_true(mvg_ba_workspace(&pb, &o) > 0);
    k = idx[ptr[1]]; idx[ptr[1]] = idx[0]; idx[0] = k;     /* wrong point */
    assert_int_equal(mvg_ba_workspace(&pb, &o), 0);
    idx[0] = idx[ptr[1]]; idx[ptr[1]] = k;
    ptr[s.P]--;                                            /* not n_obs */
    assert_int_equal(mvg_ba_workspace(&pb, &o), 0);
    ptr[s.P]++;
    assert_true(mvg_ba_workspace(&pb, &o) > 0);
}

/* ---- failures --------------------------------------------------------- */

static void test_invalid(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep, rep0;
    mvg_real x[sizeof s.x0 / sizeof s.x0[0]], c;
    unsigned char buf[64];
    mvg_arena a;
    mvg_real W[4 * SC_MAXC * SC_MAXP];
    int k;
    (void)state;
    scene_make(&s, 3, 10, MVG_R(0.5), 2);
    scene_problem(&s, &pb);
    mvg_ba_options_default(&o);
    memcpy(x, s.x0, sizeof x);
    mvg_arena_init(&a, buf, sizeof buf);
    memset(&rep, 0x5a, sizeof rep);
    rep0 = rep;
#define EXPECT(stt) do { assert_status(mvg_ba_solve(&pb, &o, x, &rep, &a), stt); \
        assert_memory_equal(x, s.x0, sizeof x); \
        assert_memory_equal(&rep, &rep0, sizeof rep); \
        assert_int_equal(a.used, 0); } while (0)
    s.obs[4].x[1] = NAN;
    EXPECT(MVG_EINVAL);
    assert_status(mvg_ba_cost(&pb, &o, s.x0, &c), MVG_EINVAL);
    assert_int_equal(mvg_ba_workspace(&pb, &o), 0);
    s.obs[4].x[1] = 10;
    s.obs[2].x[0] = INFINITY;
    EXPECT(MVG_EINVAL);
    s.obs[2].x[0] = 10;
    s.obs[3].cam = 3;
    EXPECT(MVG_EINVAL);
    s.obs[3].cam = 0;
    s.obs[3].point = -1;
    EXPECT(MVG_EINVAL);
    s.obs[3].point = 0;
    x[5] = NAN;
    assert_status(mvg_ba_solve(&pb, &o, x, &rep, &a), MVG_EINVAL);
    x[5] = s.x0[5];
    assert_status(mvg_ba_solve(NULL, &o, x, &rep, &a), MVG_EINVAL);
    assert_status(mvg_ba_solve(&pb, &o, NULL, &rep, &a), MVG_EINVAL);
    assert_status(mvg_ba_solve(&pb, &o, x, &rep, NULL), MVG_EINVAL);
    pb.project = NULL; EXPECT(MVG_EINVAL); pb.project = bal_ba_project;
    pb.cam_tan = 6; EXPECT(MVG_EINVAL); pb.cam_tan = 0;      /* no plus */
    pb.point_tan = 5; EXPECT(MVG_EINVAL); pb.point_tan = 0;
    pb.n_points = -1; EXPECT(MVG_EINVAL); pb.n_points = s.P;
    pb.cam_dim = 0; EXPECT(MVG_EINVAL); pb.cam_dim = 9;
    for (k = 0; k < s.N; k++) { W[4 * k] = 1; W[4 * k + 1] = W[4 * k + 2] = 0; W[4 * k + 3] = 1; }
    pb.weights = W;
    W[4 * 5 + 1] = 2; W[4 * 5 + 2] = 2;            /* [1 2; 2 1] indefinite */
    EXPECT(MVG_EINVAL);
    W[4 * 5 + 2] = 0;                              /* not symmetric */
    EXPECT(MVG_EINVAL);
    pb.weights = NULL;
    o.lambda0 = 0; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.lambda_up = 1; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.lambda_down = MVG_R(0.5); EXPECT(MVG_EINVAL);
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
    mvg_ba_options_default(&o);
    assert_ok(mvg_ba_options_check(&o));
    assert_status(mvg_ba_options_check(NULL), MVG_EINVAL);
    o.max_iter = -1; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.ftol = -1; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.loss = MVG_BA_LOSS_HUBER; o.loss_scale = 0; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.solver = (mvg_ba_solver)7; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.cg_tol = -1; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.cg_tol = NAN; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.cg_store_jacobian = 2; EXPECT(MVG_EINVAL); mvg_ba_options_default(&o);
    o.cg_max_iter = -1; EXPECT(MVG_EINVAL);
    assert_int_equal(mvg_ba_workspace_bound(&pb, s.N, &o), 0);
    mvg_ba_options_default(&o);
    assert_int_equal(mvg_ba_workspace_bound(NULL, s.N, &o), 0);
    assert_int_equal(mvg_ba_workspace_bound(&pb, -1, &o), 0);
#ifndef MVG_WITH_CHOLMOD
    o.solver = MVG_BA_CHOLMOD; EXPECT(MVG_EUNSUPPORTED);
    assert_int_equal(mvg_ba_workspace(&pb, &o), 0);
    mvg_ba_options_default(&o);
#endif
#undef EXPECT
    assert_int_equal(mvg_ba_n_params(NULL), 0);
    assert_string_equal(mvg_ba_termination_name(MVG_BA_CONV_COST), "converged: cost");
    assert_string_equal(mvg_ba_termination_name((mvg_ba_termination)99), "unknown termination");
}

/* Arena too small (0, a few sizes, and one byte below the peak a solve
 * used): MVG_ENOMEM, x and the report untouched, the arena given back;
 * the size query is that peak exactly (dense, CG, CG with the stored
 * Jacobian, and CHOLMOD, whose factor is outside the arena). */
static void test_nomem(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep, rep0;
    mvg_real x[sizeof s.x0 / sizeof s.x0[0]];
    size_t need, peak, sizes[6];
    unsigned char *buf;
    mvg_arena a;
    int i, solver;
    (void)state;
    scene_make(&s, 4, 20, MVG_R(0.5), 4);
    scene_problem(&s, &pb);
    for (solver = 0; solver < 4; solver++) {
    mvg_ba_options_default(&o);
    if (solver == 1 || solver == 2) o.solver = MVG_BA_CG;
    if (solver == 2) o.cg_store_jacobian = 1;
    if (solver == 3) {
#ifdef MVG_WITH_CHOLMOD
        o.solver = MVG_BA_CHOLMOD;
#else
        continue;
#endif
    }
    need = mvg_ba_workspace(&pb, &o);
    buf = (unsigned char *)malloc(need);
    assert_non_null(buf);
    mvg_arena_init(&a, buf, need);
    memcpy(x, s.x0, sizeof x);
    assert_ok(mvg_ba_solve(&pb, &o, x, &rep, &a));
    peak = mvg_arena_high_water(&a);
    assert_true(peak == need && a.used == 0);
    sizes[0] = 0; sizes[1] = 1; sizes[2] = peak / 3; sizes[3] = peak / 2;
    sizes[4] = peak - 64; sizes[5] = peak - 1;
    memset(&rep, 0x33, sizeof rep);
    rep0 = rep;
    for (i = 0; i < 6; i++) {
        memcpy(x, s.x0, sizeof x);
        mvg_arena_init(&a, buf, sizes[i]);
        assert_status(mvg_ba_solve(&pb, &o, x, &rep, &a), MVG_ENOMEM);
        assert_memory_equal(x, s.x0, sizeof x);
        assert_memory_equal(&rep, &rep0, sizeof rep);
        assert_int_equal(a.used, 0);
    }
    free(buf);
    }
}

/* MVG_BA_AUTO: dense up to MVG_BA_AUTO_DENSE_MAX reduced unknowns
 * (the same workspace and bit-identical results as MVG_BA_DENSE on a small
 * scene), CHOLMOD above it when built (its workspace), dense always
 * without CHOLMOD; the covariance's query follows (dense, or CG). */
static void test_auto_solver(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o, od;
    mvg_ba_report ra, rd;
    mvg_real xa[sizeof s.x0 / sizeof s.x0[0]], xd[sizeof s.x0 / sizeof s.x0[0]];
    int c;
    (void)state;
    mvg_ba_options_default(&o);
    o.solver = MVG_BA_AUTO;
    assert_ok(mvg_ba_options_check(&o));
    o.solver = (mvg_ba_solver)4;
    assert_status(mvg_ba_options_check(&o), MVG_EINVAL);
    scene_make(&s, 4, 20, MVG_R(0.5), 4);
    scene_problem(&s, &pb);
    mvg_ba_options_default(&o);
    od = o;
    o.solver = MVG_BA_AUTO;
    assert_int_equal(mvg_ba_workspace(&pb, &o), mvg_ba_workspace(&pb, &od));
    memcpy(xa, s.x0, sizeof xa);
    memcpy(xd, s.x0, sizeof xd);
    assert_ok(solve(&pb, &o, xa, &ra));
    assert_ok(solve(&pb, &od, xd, &rd));
    assert_memory_equal(xa, xd, sizeof xa);
    assert_memory_equal(&ra, &rd, sizeof ra);
    /* sizes only (workspace_bound): 6-dim camera tangents, so 100 cameras
     * are 600 reduced unknowns (dense) and 101 are 606 */
    for (c = 100; c <= 101; c++) {
        mvg_ba_problem q;
        mvg_ba_options ch, cg;
        size_t wa, wd, wc;
        memset(&q, 0, sizeof q);
        q.n_cams = c;
        q.n_points = 50;
        q.cam_dim = 6;
        q.point_dim = 3;
        q.project = bal_ba_project;        /* not called by the queries */
        mvg_ba_options_default(&ch);
        ch.solver = MVG_BA_CHOLMOD;
        cg = ch;
        cg.solver = MVG_BA_CG;
        wa = mvg_ba_workspace_bound(&q, 400, &o);
        wd = mvg_ba_workspace_bound(&q, 400, &od);
        wc = mvg_ba_workspace_bound(&q, 400, &ch);
        assert_true(wa > 1 && wa < SIZE_MAX && wd > 1);
#ifdef MVG_WITH_CHOLMOD
        assert_int_equal(wa, c == 100 ? wd : wc);
        assert_true(wc < wd);                  /* no reduced matrix in the arena */
#else
        assert_int_equal(wc, 0);               /* CHOLMOD unsupported */
        assert_int_equal(wa, wd);
#endif
        q.shared_dim = 2;                      /* covariance: dense or CG */
        wa = mvg_ba_shared_covariance_workspace(&q, 400, &o);
        wd = mvg_ba_shared_covariance_workspace(&q, 400, &od);
        wc = mvg_ba_shared_covariance_workspace(&q, 400, &cg);
        assert_true(wa > 1 && wa < SIZE_MAX);
#ifdef MVG_WITH_CHOLMOD
        /* 602 / 608 with the shared block: both above the limit */
        assert_int_equal(wa, wc);
#else
        assert_int_equal(wa, wd);
#endif
    }
}

static int fail_at;
static int nan_project(void *user, int k, int cam, int pt, const mvg_real *sh,
                       const mvg_real *c, const mvg_real *X, mvg_real pred[2],
                       mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    int rc = bal_ba_project(user, k, cam, pt, sh, c, X, pred, Js, Jc, Jp);
    (void)user;
    if (k == 3 && Jc && fail_at == 1) Jc[4] = NAN;
    if (k == 2 && fail_at == 2) return 1;
    return rc;
}

static int stop_after;
static int progress_stop(void *user, const mvg_ba_iter *it)
{
    double *seen = (double *)user;
    assert_true(it->iteration >= 1);
    assert_true(it->cost < seen[0]);          /* strictly decreasing */
    assert_true(it->lambda > 0);
    seen[0] = (double)it->cost;
    seen[1] = it->iteration;
    return it->iteration >= stop_after;
}

static double fake_clock(void *user)
{
    double *t = (double *)user;
    *t += 0.25;
    return *t;
}

/* Callback failures, user stop with the best point kept, the clock. */
static void test_callbacks(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    mvg_real x[sizeof s.x0 / sizeof s.x0[0]];
    double seen[2], clk = 0;
    (void)state;
    scene_make(&s, 4, 20, MVG_R(0.5), 6);
    scene_problem(&s, &pb);
    mvg_ba_options_default(&o);
    pb.project = nan_project;
    fail_at = 1;
    memcpy(x, s.x0, sizeof x);
    assert_status(solve(&pb, &o, x, &rep), MVG_ENONFINITE);
    assert_int_equal(rep.termination, MVG_BA_NONFINITE);
    assert_memory_equal(x, s.x0, sizeof x);
    fail_at = 2;
    assert_status(solve(&pb, &o, x, &rep), MVG_ECALLBACK);
    assert_int_equal(rep.termination, MVG_BA_CALLBACK_FAILED);
    assert_memory_equal(x, s.x0, sizeof x);
    fail_at = 0;
    stop_after = 2;
    seen[0] = 1e300;
    o.progress = progress_stop;
    o.progress_user = seen;
    o.clock = fake_clock;
    o.clock_user = &clk;
    assert_status(solve(&pb, &o, x, &rep), MVG_ECALLBACK);
    assert_int_equal(rep.termination, MVG_BA_USER_STOP);
    assert_int_equal(rep.iterations, 2);
    assert_int_equal((int)seen[1], 2);
    assert_near(rep.final_cost, seen[0], 0);
    assert_near(cost_at(&pb, &o, x), rep.final_cost, 0);
    assert_true(rep.time_total > 0);
    assert_true(rep.time_jacobian > 0 && rep.time_schur > 0 && rep.time_factor > 0 &&
                rep.time_backsub > 0 && rep.time_cost > 0);
    assert_true(rep.time_jacobian + rep.time_cost + rep.time_schur + rep.time_factor +
                rep.time_backsub <= rep.time_total);
    o.progress = NULL;
    o.clock = NULL;
    o.max_iter = 1;                                /* iteration cap */
    memcpy(x, s.x0, sizeof x);
    assert_status(solve(&pb, &o, x, &rep), MVG_ENOCONV);
    assert_int_equal(rep.termination, MVG_BA_MAX_ITER);
    assert_int_equal(rep.iterations, 1);
    assert_true(rep.final_cost < rep.initial_cost);
    assert_true(rep.time_total == 0);
}

/* Empty problems and an unobserved point. */
static void test_zero_sizes(void **state)
{
    mvg_ba_problem pb;
    mvg_ba_report rep;
    mvg_real x[9 + 6] = {0, 0, 0, 0, 0, -5, 500, 0, 0, 0.1, 0.2, 0.3, 1, 2, 3};
    mvg_ba_obs ob[1];
    (void)state;
    memset(&pb, 0, sizeof pb);
    pb.cam_dim = 9; pb.point_dim = 3; pb.project = bal_ba_project;
    assert_ok(solve(&pb, NULL, x, &rep));
    assert_int_equal(rep.termination, MVG_BA_CONV_GRAD);
    assert_near(rep.final_cost, 0, 0);
    pb.n_cams = 1; pb.n_points = 2; pb.n_obs = 1; pb.obs = ob;
    ob[0].cam = 0; ob[0].point = 0; ob[0].x[0] = 3; ob[0].x[1] = -2;
    assert_ok(solve(&pb, NULL, x, &rep));              /* point 1 unseen */
    assert_le(rep.final_cost, 1e-6 * rep.initial_cost);
    assert_true(x[12] == 1 && x[13] == 2 && x[14] == 3);
}

/* The rotation cache of the BAL model (tools/bal_model.c,
 * bal_ba_project_cached): the same bits as bal_project, with the camera
 * changing under the cache (a new w must not reuse the old rotation; a
 * small-angle w takes the Taylor branch), and a whole solve with it the
 * same bits as without. */
static void test_bal_rotation_cache(void **state)
{
    scene s;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report r0, r1;
    mvg_real x0[9 * SC_MAXC + 3 * SC_MAXP], x1[9 * SC_MAXC + 3 * SC_MAXP];
    bal_rot rot[SC_MAXC];
    mvg_real cam[9];
    int k, j, i;
    (void)state;
    scene_make(&s, 4, 30, MVG_R(0.5), 11);
    memset(rot, 0, sizeof rot);
    for (k = 0; k < 200; k++) {
        mvg_real ua[2], ub[2], Jca[18], Jcb[18], Jpa[6], Jpb[6];
        const mvg_real *X = s.x_true + 9 * s.C + 3 * (k % s.P);
        int want_j = k % 3 != 0;
        j = (k * 7) % s.C;
        memcpy(cam, s.x0 + 9 * j, sizeof cam);
        if (k % 5 == 0) cam[k % 3] += MVG_R(1e-3) * (mvg_real)(k + 1);   /* a new w */
        if (k % 11 == 0) { cam[0] = MVG_R(1e-9); cam[1] = 0; cam[2] = MVG_R(-1e-9); }
        memset(Jca, 0, sizeof Jca); memset(Jcb, 0, sizeof Jcb);
        memset(Jpa, 0, sizeof Jpa); memset(Jpb, 0, sizeof Jpb);
        assert_int_equal(bal_project(cam, X, ua, want_j ? Jca : NULL, want_j ? Jpa : NULL), 0);
        assert_int_equal(bal_project_cached(&rot[j], cam, X, ub, want_j ? Jcb : NULL,
                                            want_j ? Jpb : NULL), 0);
        assert_memory_equal(ua, ub, sizeof ua);
        assert_memory_equal(Jca, Jcb, sizeof Jca);
        assert_memory_equal(Jpa, Jpb, sizeof Jpa);
        assert_memory_equal(rot[j].w, cam, sizeof rot[j].w);
    }
    scene_make(&s, 5, 40, MVG_R(0.5), 12);
    scene_problem(&s, &pb);
    mvg_ba_options_default(&o);
    o.damping = MVG_BA_DAMP_GAIN_RATIO;
    for (i = 0; i < 9 * s.C + 3 * s.P; i++) x0[i] = x1[i] = s.x0[i];
    assert_ok(solve(&pb, &o, x0, &r0));
    memset(rot, 0, sizeof rot);
    pb.project = bal_ba_project_cached;
    pb.user = rot;
    assert_ok(solve(&pb, &o, x1, &r1));
    assert_true(r0.iterations > 1);
    assert_int_equal(r0.iterations, r1.iterations);
    assert_memory_equal(&r0.final_cost, &r1.final_cost, sizeof r0.final_cost);
    assert_memory_equal(x0, x1, sizeof(mvg_real) * (size_t)(9 * s.C + 3 * s.P));
}

/* The Schur complement's fixed-size block updates (ba_reduced.c,
 * mvg__ba_red_sub_rank2: unrolled, and on x86 an AVX2 copy when the
 * processor has it; 9: the BAL camera, 11: stage 1's projective camera in
 * its chart, 6 with a shared block of 5: stage 6's Euclidean camera and K,
 * whose 6 x 6, 6 x 5 and 5 x 5 blocks have kernels of their own; 6 and 4
 * without: blocks the loops take): every entry of the packed reduced
 * matrix is c - (a0 t0 + a1 t1) in the order of the updates, the same bits
 * on either copy and against that formula written out here. */
static void rank2_block_bits(int st, int n)
{
    enum { NC = 5, NMAX = 11, NR = NMAX * NC + NMAX };
    static mvg_real R[2][NR * (NR + 1) / 2], ref[NR * (NR + 1) / 2];
    mvg_real Ja[2 * NMAX], T[2 * NMAX];
    mvg__ba_ctx c;
    mvg_rng r;
    int u, v, i, j, a, b, hs = st > 0, nb = NC + hs, nr = st + n * NC;
    memset(&c, 0, sizeof c);
    c.d.C = NC;
    c.d.ct = n;
    c.d.st = st;
    c.d.hs = hs;
    c.d.nb = nb;
    c.d.nr = nr;
    c.full = 1;
    mvg_rng_seed(&r, 5);
    for (i = 0; i < nr * (nr + 1) / 2; i++)
        R[0][i] = R[1][i] = ref[i] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
    for (u = 0; u < 200; u++) {
        int ma, nb_, oa, ob;
        a = u % nb;
        b = (u / nb) % (a + 1);                  /* b <= a; a == b: lower triangle */
        ma = mvg__ba_bsize(&c.d, a);
        nb_ = mvg__ba_bsize(&c.d, b);
        oa = mvg__ba_boff(&c.d, a);
        ob = mvg__ba_boff(&c.d, b);
        for (i = 0; i < 2 * NMAX; i++) {
            Ja[i] = mvg_rng_range(&r, MVG_R(-2.0), MVG_R(2.0));
            T[i] = mvg_rng_range(&r, MVG_R(-2.0), MVG_R(2.0));
        }
        for (v = 0; v < 2; v++) {
            c.wide = v ? mvg__ba_red_wide() : 0;
            c.w.R = R[v];
            mvg__ba_red_sub_rank2(&c, a, b, Ja, T);
        }
        for (i = 0; i < ma; i++)
            for (j = 0; j < (a == b ? i + 1 : nb_); j++) {
                size_t row = (size_t)(oa + i);
                mvg_real *e = &ref[row * (row + 1) / 2 + (size_t)(ob + j)];
                *e -= Ja[i] * T[j] + Ja[ma + i] * T[nb_ + j];
            }
    }
    print_message("%d x %d block updates (shared %d): AVX2 copy %s\n", n, n, st,
                  mvg__ba_red_wide() ? "run" : "not run (no AVX2)");
    assert_memory_equal(R[0], ref, sizeof(mvg_real) * (size_t)(nr * (nr + 1) / 2));
    assert_memory_equal(R[1], ref, sizeof(mvg_real) * (size_t)(nr * (nr + 1) / 2));
}

static void test_rank2_block_bits(void **state)
{
    (void)state;
    rank2_block_bits(0, 9);
    rank2_block_bits(0, 11);
    rank2_block_bits(0, 6);
    rank2_block_bits(5, 6);                      /* stage 6: 6 x 6, 6 x 5, 5 x 5 */
    rank2_block_bits(4, 6);                      /* 6 x 4, 4 x 4: the loops */
    rank2_block_bits(5, 9);                      /* 9 x 5, 5 x 5 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bal_jacobian_fd),
        cmocka_unit_test(test_bal_rotation_cache),
        cmocka_unit_test(test_rank2_block_bits),
        cmocka_unit_test(test_synthetic_noise_level),
        cmocka_unit_test(test_damping_gain_ratio),
        cmocka_unit_test(test_fixed_exact),
        cmocka_unit_test(test_shared_manifold),
        cmocka_unit_test(test_projective_homogeneous),
        cmocka_unit_test(test_cg_repeated_pair),
        cmocka_unit_test(test_point_grouping),
        cmocka_unit_test(test_weights_and_loss_values),
        cmocka_unit_test(test_robust_outliers),
        cmocka_unit_test(test_invalid),
        cmocka_unit_test(test_nomem),
        cmocka_unit_test(test_auto_solver),
        cmocka_unit_test(test_callbacks),
        cmocka_unit_test(test_zero_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

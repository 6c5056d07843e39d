/* tests/test_kan_projfact.c - projective factorization, Kanatani §4.5 and
 * Appendix B (primal B.1, dual B.2) on synthetic scenes of Hartley §11. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/oxford.h"
#include "mvg/projfact.h"
#include "mvg/synth.h"
#include "mvg/svd.h"

#define MAXH 4000

/* A synthetic scene with every point in every view: tracks, the dense
 * M x 2N array of mvg_projfact_raw and the noise-free images. */
typedef struct pscene {
    int m, n;
    mvg_real *R, *t, *X, *xy, *xt;
    mvg_obs *obs;
    mvg_tracks tracks;
    mvg_real K[9];
} pscene;

static void scene_make(pscene *s, int m, int n, mvg_real sigma, uint64_t seed)
{
    mvg_synth_options o;
    mvg_synth_scene sc;
    mvg_rng rng;
    int i;
    mvg_synth_options_table2(&o);
    o.n_views = m;
    o.n_points = n;
    o.sigma = sigma;
    s->m = m;
    s->n = n;
    s->R = malloc(sizeof(mvg_real) * 9 * (size_t)m);
    s->t = malloc(sizeof(mvg_real) * 3 * (size_t)m);
    s->X = malloc(sizeof(mvg_real) * 3 * (size_t)n);
    s->xy = malloc(sizeof(mvg_real) * 2 * (size_t)m * (size_t)n);
    s->xt = malloc(sizeof(mvg_real) * 2 * (size_t)m * (size_t)n);
    s->obs = malloc(sizeof(mvg_obs) * (size_t)m * (size_t)n);
    assert_true(s->R && s->t && s->X && s->xy && s->xt && s->obs);
    memset(&sc, 0, sizeof sc);
    sc.R = s->R;
    sc.t = s->t;
    sc.X = s->X;
    sc.obs = s->obs;
    sc.x_true = s->xt;
    mvg_rng_seed(&rng, seed);
    assert_ok(mvg_synth_generate(&o, &rng, &sc));
    memcpy(s->K, sc.K, sizeof s->K);
    s->tracks = sc.tracks;
    for (i = 0; i < m * n; i++) {
        const mvg_obs *ob = s->obs + i;
        s->xy[(size_t)ob->view * 2 * (size_t)n + 2 * (size_t)ob->track] = ob->x;
        s->xy[(size_t)ob->view * 2 * (size_t)n + 2 * (size_t)ob->track + 1] = ob->y;
    }
}

static void scene_free(pscene *s)
{
    free(s->R); free(s->t); free(s->X); free(s->xy); free(s->xt); free(s->obs);
}

typedef struct presult {
    mvg_real *P, *X;
    mvg_projective pr;
    mvg_projfact_report rep;
    mvg_real hist[MAXH];
} presult;

static void result_open(presult *r, int m, int n)
{
    r->P = malloc(sizeof(mvg_real) * 12 * (size_t)m);
    r->X = malloc(sizeof(mvg_real) * 4 * (size_t)n);
    assert_true(r->P && r->X);
    memset(&r->pr, 0, sizeof r->pr);
    r->pr.n_views = m;
    r->pr.n_points = n;
    r->pr.P = r->P;
    r->pr.X = r->X;
    memset(&r->rep, 0, sizeof r->rep);
    r->rep.history = r->hist;
    r->rep.history_cap = MAXH;
}

static void result_close(presult *r) { free(r->P); free(r->X); }

static mvg_status run(const pscene *s, const mvg_projfact_options *o, presult *r)
{
    tu_arena ta;
    mvg_status st;
    size_t need = mvg_projfact_tracks_workspace(&s->tracks, o->method);
    assert_true(need > 0);
    tu_arena_open(&ta, need);
    st = mvg_projfact(&s->tracks, o, &r->pr, &r->rep, &ta.a);
    assert_true(mvg_arena_high_water(&ta.a) <= need);
    tu_arena_close(&ta, 0);
    return st;
}

/* Max |x - pi(P_k X_a)| over all views and points against images x (M x 2N). */
static double reproj_max(const presult *r, int m, int n, const mvg_real *x)
{
    double e = 0;
    int k, a, i;
    for (k = 0; k < m; k++)
        for (a = 0; a < n; a++) {
            double q[3], dx, dy, d;
            for (i = 0; i < 3; i++) {
                const mvg_real *P = r->P + 12 * k + 4 * i, *X = r->X + 4 * a;
                q[i] = (double)P[0] * X[0] + (double)P[1] * X[1] + (double)P[2] * X[2] +
                       (double)P[3] * X[3];
            }
            dx = q[0] / q[2] - (double)x[(size_t)k * 2 * n + 2 * a];
            dy = q[1] / q[2] - (double)x[(size_t)k * 2 * n + 2 * a + 1];
            d = sqrt(dx * dx + dy * dy);
            if (d > e || d != d) e = d;
        }
    return e;
}

/* The history decreases monotonically (Remark 27), up to rounding. */
static void check_monotone(const presult *r)
{
    int k, n = r->rep.n_history < MAXH ? r->rep.n_history : MAXH;
    assert_true(n >= 1);
    assert_near(r->hist[0], r->rep.residual_initial, 0);
    assert_near(r->hist[n - 1], r->rep.residual_final, 0);
    for (k = 1; k < n; k++) {
        /* each sigma_i (i > 4) is off by <~ 10 eps sigma_1, so the residual
         * sum sigma_i^2 by 20 eps sigma_1 sqrt(3M r); two of them compared */
        double slack = 2.0 * TOL(20) * (double)r->rep.sigma[0] *
                       sqrt(3.0 * r->pr.n_views * (double)r->hist[k - 1]);
        if (!((double)r->hist[k] <= (double)r->hist[k - 1] + slack)) {
            print_error("residual rose at %d: %.17g -> %.17g\n", k, (double)r->hist[k - 1],
                        (double)r->hist[k]);
            fail();
        }
    }
    assert_true(r->rep.residual_final < r->rep.residual_initial);
}

/* The projective ambiguity made explicit: H (4x4) with X_rec ~ H X_true
 * from the points (X_rec_i (H X)_j - X_rec_j (H X)_i = 0, 6 rows per point,
 * null vector of 16 unknowns), then every recovered camera must satisfy
 * P_rec_k H ~ K (R_k | t_k).  Returns the largest distance between the two
 * unit-norm 3x4 matrices (sign fixed). */
static double camera_err(const pscene *s, const presult *r)
{
    int n = s->n, a, i, j, c, k, row = 0;
    mvg_real *A = malloc(sizeof(mvg_real) * 6 * 16 * (size_t)n), H[16];
    tu_arena ta;
    double worst = 0;
    assert_non_null(A);
    memset(A, 0, sizeof(mvg_real) * 6 * 16 * (size_t)n);
    for (a = 0; a < n; a++) {
        const mvg_real *Y = r->X + 4 * a, *X3 = s->X + 3 * a;
        mvg_real X[4];
        X[0] = X3[0]; X[1] = X3[1]; X[2] = X3[2]; X[3] = 1;
        for (i = 0; i < 4; i++)
            for (j = i + 1; j < 4; j++, row++)
                for (c = 0; c < 4; c++) {   /* Y_i H_j. X - Y_j H_i. X */
                    A[row * 16 + 4 * j + c] += Y[i] * X[c];
                    A[row * 16 + 4 * i + c] -= Y[j] * X[c];
                }
    }
    tu_arena_open(&ta, mvg_null_vector_workspace(6 * n, 16));
    assert_ok(mvg_null_vector(6 * n, 16, A, 16, H, NULL, NULL, &ta.a));
    tu_arena_close(&ta, 0);
    for (k = 0; k < s->m; k++) {
        double Pt[12], Ph[12], nt = 0, nh = 0, dp = 0, dm = 0;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 4; j++) {
                double v = 0, w = 0;
                for (c = 0; c < 4; c++) v += (double)r->P[12 * k + 4 * i + c] * H[4 * c + j];
                for (c = 0; c < 3; c++)
                    w += (double)s->K[3 * i + c] *
                         (j < 3 ? (double)s->R[9 * k + 3 * c + j] : (double)s->t[3 * k + c]);
                Ph[4 * i + j] = v;
                Pt[4 * i + j] = w;
                nh += v * v;
                nt += w * w;
            }
        for (i = 0; i < 12; i++) {
            double u = Ph[i] / sqrt(nh), v = Pt[i] / sqrt(nt);
            dp += (u - v) * (u - v);
            dm += (u + v) * (u + v);
        }
        dp = sqrt(dp < dm ? dp : dm);
        if (dp > worst) worst = dp;
    }
    free(A);
    return worst;
}

static void exact_case(mvg_projfact_method method, int m, int n, uint64_t seed, int ref)
{
    pscene s;
    presult r;
    mvg_projfact_options o;
    double err, tol, cerr;
    scene_make(&s, m, n, 0, seed);
    result_open(&r, m, n);
    mvg_projfact_options_default(&o);
    o.method = method;
    o.tol = 0;            /* run to the rounding level */
    o.max_iter = MAXH - 1;
    o.ref_view = ref;
    assert_ok(run(&s, &o, &r));
    assert_int_equal(r.rep.termination, MVG_PROJFACT_CONV_EXACT);
    check_monotone(&r);
    /* images span ~1000 px: 500 eps relative (1e-13 in double, 6e-5 in
     * float; the SVD of W is accurate to a few eps |W|) */
    tol = 1000.0 * TOL(500);
    err = reproj_max(&r, m, n, s.xt);
    printf("  %s M=%d N=%d: %d iterations, max err %.3g px, rms %.3g, residual %.3g -> %.3g\n",
           method == MVG_PROJFACT_PRIMAL ? "primal" : "dual", m, n, r.rep.iterations, err,
           (double)r.rep.rms, (double)r.rep.residual_initial, (double)r.rep.residual_final);
    assert_le(err, tol);
    assert_le(r.rep.rms, tol);
    assert_near(r.rep.max_err, err, tol);
    assert_int_equal(r.rep.n_behind, 0);
    cerr = camera_err(&s, &r);
    printf("  cameras up to the projective ambiguity: %.3g\n", cerr);
    assert_le(cerr, TOL(5000));
    assert_int_equal(r.pr.ref_view, ref);
    if (ref >= 0) {
        int i;
        for (i = 0; i < 12; i++) assert_true(r.P[12 * ref + i] == ((i % 5 == 0) ? 1 : 0));
    }
    result_close(&r);
    scene_free(&s);
}

static void test_primal_exact(void **state)
{
    (void)state;
    exact_case(MVG_PROJFACT_PRIMAL, 15, 50, 1, -1);
    exact_case(MVG_PROJFACT_PRIMAL, 4, 30, 2, 0);
}

static void test_dual_exact(void **state)
{
    (void)state;
    exact_case(MVG_PROJFACT_DUAL, 15, 50, 1, -1);
    exact_case(MVG_PROJFACT_DUAL, 4, 30, 2, 3);
}

/* Reprojection RMS (px) of method on the scene of seed with noise sigma. */
static double noisy_rms(mvg_projfact_method method, mvg_real sigma, uint64_t seed, presult *keep)
{
    pscene s;
    presult r;
    mvg_projfact_options o;
    double rms;
    scene_make(&s, 15, 50, sigma, seed);
    result_open(&r, 15, 50);
    mvg_projfact_options_default(&o);
    o.method = method;
    o.max_iter = MAXH - 1;
    assert_ok(run(&s, &o, &r));
    check_monotone(&r);
    assert_int_equal(r.rep.n_behind, 0);
    rms = (double)r.rep.rms;
    printf("  %s sigma %.2f: rms %.4f px after %d iterations (%s)\n",
           method == MVG_PROJFACT_PRIMAL ? "primal" : "dual", (double)sigma, rms,
           r.rep.iterations, r.rep.termination == MVG_PROJFACT_CONV_RESID ? "tol" : "other");
    if (keep) {
        memcpy(keep->P, r.P, sizeof(mvg_real) * 12 * 15);
        memcpy(keep->X, r.X, sizeof(mvg_real) * 4 * 50);
        keep->rep = r.rep;
    }
    result_close(&r);
    scene_free(&s);
    return rms;
}

/* Same scene, noise 0.5, 1, 2 px: the residual RMS doubles with sigma. */
static void test_noise_linear(void **state)
{
    int meth;
    (void)state;
    for (meth = 0; meth < 2; meth++) {
        mvg_projfact_method method = meth ? MVG_PROJFACT_DUAL : MVG_PROJFACT_PRIMAL;
        double r1 = noisy_rms(method, MVG_R(0.5), 11, NULL);
        double r2 = noisy_rms(method, MVG_R(1.0), 11, NULL);
        double r3 = noisy_rms(method, MVG_R(2.0), 11, NULL);
        /* below the noise itself, sqrt(2) sigma per point */
        assert_true(r1 > 0 && r1 < 0.5 * sqrt(2.0));
        assert_near(r2 / r1, 2.0, 0.1);
        assert_near(r3 / r2, 2.0, 0.1);
    }
}

/* RMS and max (px) of the difference between the images two
 * reconstructions of m views and n points predict. */
static void reproj_diff(const presult *a, const presult *b, int m, int n, double *rms, double *mx)
{
    double s2 = 0, d = 0;
    int k, j, i;
    for (k = 0; k < m; k++)
        for (j = 0; j < n; j++) {
            double qa[3], qb[3], e;
            for (i = 0; i < 3; i++) {
                const mvg_real *Pa = a->P + 12 * k + 4 * i, *Xa = a->X + 4 * j;
                const mvg_real *Pb = b->P + 12 * k + 4 * i, *Xb = b->X + 4 * j;
                qa[i] = (double)(Pa[0] * Xa[0] + Pa[1] * Xa[1] + Pa[2] * Xa[2] + Pa[3] * Xa[3]);
                qb[i] = (double)(Pb[0] * Xb[0] + Pb[1] * Xb[1] + Pb[2] * Xb[2] + Pb[3] * Xb[3]);
            }
            e = hypot(qa[0] / qa[2] - qb[0] / qb[2], qa[1] / qa[2] - qb[1] / qb[2]);
            s2 += e * e;
            if (e > d) d = e;
        }
    *rms = sqrt(s2 / (m * n));
    *mx = d;
}

/* Primal and dual reach nearly the same reprojected images on a noisy
 * scene (they weigh the algebraic residual differently, so not exactly):
 * the RMS of their difference is a fifth of the noise (sqrt(2) sigma
 * per point). */
static void test_primal_dual_agree(void **state)
{
    presult a, b;
    double d, mx, ra, rb;
    (void)state;
    result_open(&a, 15, 50);
    result_open(&b, 15, 50);
    ra = noisy_rms(MVG_PROJFACT_PRIMAL, 1, 5, &a);
    rb = noisy_rms(MVG_PROJFACT_DUAL, 1, 5, &b);
    reproj_diff(&a, &b, 15, 50, &d, &mx);
    printf("  primal vs dual: reprojections differ by %.4f px RMS, %.4f max (sigma 1)\n", d, mx);
    assert_le(d, 0.3);
    assert_near(ra, rb, 0.05 * ra);
    result_close(&a);
    result_close(&b);
}

/* The dual method with N = 2000 points: the per-view N x N eigenproblem
 * goes through the 12 x 12 factor (a dense Jacobi on 2000 x 2000 would
 * take about a minute per view and iteration, and 64 MB; the whole suite
 * would time out).  Timing is left to tools/bench_projfact. */
static void test_dual_large(void **state)
{
    pscene s;
    presult r, p;
    mvg_projfact_options o;
    double d, mx;
    (void)state;
    scene_make(&s, 5, 2000, MVG_R(0.5), 3);
    result_open(&r, 5, 2000);
    result_open(&p, 5, 2000);
    mvg_projfact_options_default(&o);
    o.method = MVG_PROJFACT_DUAL;
    assert_ok(run(&s, &o, &r));
    check_monotone(&r);
    o.method = MVG_PROJFACT_PRIMAL;
    assert_ok(run(&s, &o, &p));
    check_monotone(&p);
    reproj_diff(&r, &p, 5, 2000, &d, &mx);
    printf("  M=5 N=2000 sigma 0.5: dual %d it rms %.4f; primal %d it rms %.4f; "
           "difference %.4f px RMS, %.4f max\n", r.rep.iterations, (double)r.rep.rms,
           p.rep.iterations, (double)p.rep.rms, d, mx);
    assert_le(r.rep.rms, 0.5 * sqrt(2.0));
    assert_le(p.rep.rms, 0.5 * sqrt(2.0));
    assert_le(d, 0.1);
    result_close(&r);
    result_close(&p);
    scene_free(&s);
}

static int stop_at_2(void *user, int iter, mvg_real res)
{
    int *calls = (int *)user;
    (void)res;
    (*calls)++;
    return iter >= 2;
}

/* max_iter reached -> MVG_ENOCONV with usable outputs; progress stop ->
 * MVG_ECALLBACK; a short history array gets its first entries only. */
static void test_stops(void **state)
{
    pscene s;
    presult r;
    mvg_projfact_options o;
    int calls = 0, meth, i;
    double rms3, umax;
    (void)state;
    scene_make(&s, 6, 20, 1, 9);
    result_open(&r, 6, 20);
    for (meth = 0; meth < 2; meth++) {
        mvg_projfact_options_default(&o);
        o.method = meth ? MVG_PROJFACT_DUAL : MVG_PROJFACT_PRIMAL;
        o.tol = 0;
        o.max_iter = 3;
        r.rep.history_cap = 2;
        r.hist[2] = 42;
        assert_status(run(&s, &o, &r), MVG_ENOCONV);
        assert_int_equal(r.rep.termination, MVG_PROJFACT_MAX_ITER);
        assert_int_equal(r.rep.iterations, 3);
        assert_int_equal(r.rep.n_history, 4);
        assert_true(r.hist[2] == 42);
        assert_true(r.hist[1] <= r.hist[0]);
        /* the outputs are the reconstruction the report describes: to
         * rounding, i.e. relative to the error and a few ulps of the image
         * coordinates it is a difference of (in float the latter dominates) */
        umax = 0;
        for (i = 0; i < 6 * 20 * 2; i++)
            if (fabs((double)s.xy[i]) > umax) umax = fabs((double)s.xy[i]);
        assert_near(reproj_max(&r, 6, 20, s.xy), r.rep.max_err,
                    TOL(100) * (double)r.rep.max_err + TOL(8) * umax);
        rms3 = (double)r.rep.rms;
        r.rep.history_cap = MAXH;
        o.max_iter = 0;                     /* the z = 1 start only */
        assert_status(run(&s, &o, &r), MVG_ENOCONV);
        assert_int_equal(r.rep.iterations, 0);
        assert_int_equal(r.rep.n_history, 1);
        assert_true(rms3 < (double)r.rep.rms);   /* 3 updates improved it */
        o.max_iter = 100;
        o.progress = stop_at_2;
        o.progress_user = &calls;
        calls = 0;
        assert_status(run(&s, &o, &r), MVG_ECALLBACK);
        assert_int_equal(r.rep.termination, MVG_PROJFACT_USER_STOP);
        assert_int_equal(calls, 3);
        assert_int_equal(r.rep.iterations, 2);
    }
    result_close(&r);
    scene_free(&s);
}

/* Missing, duplicated, out-of-range and NaN observations, bad sizes and
 * options: MVG_EINVAL, outputs untouched, arena given back. */
static void test_errors(void **state)
{
    pscene s;
    presult r;
    mvg_projfact_options o;
    mvg_tracks t;
    tu_arena ta;
    mvg_obs keep;
    int m = 5, n = 12;
    size_t need;
    (void)state;
    scene_make(&s, m, n, 0, 4);
    result_open(&r, m, n);
    mvg_projfact_options_default(&o);
    need = mvg_projfact_tracks_workspace(&s.tracks, MVG_PROJFACT_DUAL);
    assert_true(need >= mvg_projfact_workspace(m, n, MVG_PROJFACT_DUAL));
    assert_int_equal(mvg_projfact_workspace(1, n, MVG_PROJFACT_PRIMAL), 0);
    assert_int_equal(mvg_projfact_workspace(m, 4, MVG_PROJFACT_PRIMAL), 0);
    assert_int_equal(mvg_projfact_workspace(m, n, (mvg_projfact_method)7), 0);
    assert_int_equal(mvg_projfact_tracks_workspace(NULL, MVG_PROJFACT_PRIMAL), 0);
    tu_arena_open(&ta, need);
    r.P[0] = 42;
    r.X[0] = 42;
    /* a missing track: one observation left out */
    t = s.tracks;
    t.n_obs--;
    assert_status(mvg_projfact(&t, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    /* the right count, but one pair twice (so another is missing) */
    t = s.tracks;
    keep = s.obs[7];
    s.obs[7] = s.obs[8];
    assert_status(mvg_projfact(&t, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    s.obs[7] = keep;
    keep = s.obs[3];
    s.obs[3].view = m;
    assert_status(mvg_projfact(&t, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    s.obs[3] = keep;
    s.obs[3].track = -1;
    assert_status(mvg_projfact(&t, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    s.obs[3] = keep;
    s.obs[3].y = (mvg_real)NAN;
    assert_status(mvg_projfact(&t, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    s.obs[3] = keep;
    s.xy[5] = (mvg_real)INFINITY;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    s.xy[5] = (mvg_real)NAN;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    s.xy[5] = s.obs[2].x;   /* view 0, track 2 */
    /* sizes and pointers */
    assert_status(mvg_projfact(NULL, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    assert_status(mvg_projfact(&t, &o, NULL, &r.rep, &ta.a), MVG_EINVAL);
    assert_status(mvg_projfact(&t, &o, &r.pr, &r.rep, NULL), MVG_EINVAL);
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n - 1, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    assert_status(mvg_projfact_raw(1, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    assert_status(mvg_projfact_raw(m, 4, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    assert_status(mvg_projfact_raw(m, n, NULL, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    r.pr.n_points = n - 1;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    r.pr.n_points = n;
    r.pr.X = NULL;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    r.pr.X = r.X;
    /* options */
    o.tol = -1;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    o.tol = (mvg_real)NAN;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    mvg_projfact_options_default(&o);
    o.max_iter = -1;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    mvg_projfact_options_default(&o);
    o.ref_view = m;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    mvg_projfact_options_default(&o);
    o.method = (mvg_projfact_method)2;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EINVAL);
    assert_true(r.P[0] == 42 && r.X[0] == 42);
    /* NULL options are the defaults; the restored data work */
    assert_ok(mvg_projfact(&t, NULL, &r.pr, NULL, &ta.a));
    tu_arena_close(&ta, 0);
    result_close(&r);
    scene_free(&s);
}

/* Degenerate input: one view's points all coincide; all views identical. */
static void test_degenerate(void **state)
{
    pscene s;
    presult r;
    mvg_projfact_options o;
    tu_arena ta;
    int m = 4, n = 12, a, k;
    (void)state;
    scene_make(&s, m, n, 0, 6);
    result_open(&r, m, n);
    mvg_projfact_options_default(&o);
    tu_arena_open(&ta, mvg_projfact_workspace(m, n, MVG_PROJFACT_PRIMAL));
    for (a = 0; a < n; a++) {
        s.xy[2 * n + 2 * a] = 100;
        s.xy[2 * n + 2 * a + 1] = 200;
    }
    r.P[0] = 42;
    assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EDEGENERATE);
    /* every view the same image (no camera motion): W has rank 3 */
    for (k = 1; k < m; k++)
        memcpy(s.xy + (size_t)k * 2 * n, s.xy, sizeof(mvg_real) * 2 * (size_t)n);
    for (k = 0; k < 2; k++) {
        o.method = k ? MVG_PROJFACT_DUAL : MVG_PROJFACT_PRIMAL;
        assert_status(mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a), MVG_EDEGENERATE);
    }
    assert_true(r.P[0] == 42);
    tu_arena_close(&ta, 0);
    result_close(&r);
    scene_free(&s);
}

/* Workspace: the high-water mark of a run, one byte short -> MVG_ENOMEM,
 * outputs and report untouched, arena given back. */
static void test_workspace(void **state)
{
    pscene s;
    presult r;
    mvg_projfact_options o;
    tu_arena ta;
    int m = 5, n = 12, meth, api;
    size_t high, sz;
    (void)state;
    scene_make(&s, m, n, MVG_R(0.5), 8);
    result_open(&r, m, n);
    for (meth = 0; meth < 2; meth++)
        for (api = 0; api < 2; api++) {
            mvg_projfact_method method = meth ? MVG_PROJFACT_DUAL : MVG_PROJFACT_PRIMAL;
            size_t need = api ? mvg_projfact_tracks_workspace(&s.tracks, method)
                              : mvg_projfact_workspace(m, n, method);
            mvg_projfact_options_default(&o);
            o.method = method;
            tu_arena_open(&ta, need);
            assert_ok(api ? mvg_projfact(&s.tracks, &o, &r.pr, &r.rep, &ta.a)
                          : mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a));
            high = mvg_arena_high_water(&ta.a);
            assert_true(high <= need);
            tu_arena_close(&ta, 0);
            for (sz = high - 1; sz + 64 >= high && sz > 0; sz -= 16) {
                tu_arena_open(&ta, sz);
                r.P[5] = 42;
                r.X[7] = 42;
                r.rep.iterations = -42;
                r.hist[0] = 42;
                assert_status(api ? mvg_projfact(&s.tracks, &o, &r.pr, &r.rep, &ta.a)
                                  : mvg_projfact_raw(m, n, s.xy, 2 * n, &o, &r.pr, &r.rep, &ta.a),
                              MVG_ENOMEM);
                assert_true(r.P[5] == 42 && r.X[7] == 42 && r.rep.iterations == -42 &&
                            r.hist[0] == 42);
                tu_arena_close(&ta, 0);
            }
        }
    result_close(&r);
    scene_free(&s);
}

/* The Oxford house, its largest complete block (views 0-4, the 182
 * points seen in all of them): both methods fit the corners about as well
 * as the published cameras and points do (which are a Euclidean bundle
 * over all 10 views). */
static void test_oxford_house(void **state)
{
    char buf[512];
    const char *d = tu_data_dir("oxford-house", buf, sizeof buf);
    tu_oxford H;
    enum { NV5 = 5 };
    int np = 0, j, k, meth;
    mvg_real *xy;
    double gt = 0;
    (void)state;
    if (!d) return;
    assert_int_equal(tu_oxford_load(d, &H), 0);
    xy = malloc(sizeof(mvg_real) * 2 * NV5 * (size_t)H.np);
    assert_non_null(xy);
    for (j = 0; j < H.np; j++) {
        int all = 1;
        for (k = 0; k < NV5; k++) all &= H.vis[j * H.nv + k] != 0;
        if (!all) continue;
        /* ground truth residual of this point */
        for (k = 0; k < NV5; k++) {
            const mvg_real *P = H.P + 12 * k, *X = H.X + 3 * j;
            double q[3], dx, dy;
            int i;
            for (i = 0; i < 3; i++)
                q[i] = (double)P[4 * i] * X[0] + (double)P[4 * i + 1] * X[1] +
                       (double)P[4 * i + 2] * X[2] + (double)P[4 * i + 3];
            dx = q[0] / q[2] - (double)H.x[2 * (j * H.nv + k)];
            dy = q[1] / q[2] - (double)H.x[2 * (j * H.nv + k) + 1];
            gt += dx * dx + dy * dy;
        }
        np++;
    }
    gt = sqrt(gt / (NV5 * np));
    /* xy is M x 2N: filled in a second pass, now that N is known */
    for (j = 0, k = 0; j < H.np; j++) {
        int all = 1, v;
        for (v = 0; v < NV5; v++) all &= H.vis[j * H.nv + v] != 0;
        if (!all) continue;
        for (v = 0; v < NV5; v++) {
            xy[(size_t)v * 2 * np + 2 * k] = H.x[2 * (j * H.nv + v)];
            xy[(size_t)v * 2 * np + 2 * k + 1] = H.x[2 * (j * H.nv + v) + 1];
        }
        k++;
    }
    assert_int_equal(np, 182);
    for (meth = 0; meth < 2; meth++) {
        presult r;
        mvg_projfact_options o;
        tu_arena ta;
        mvg_projfact_options_default(&o);
        o.method = meth ? MVG_PROJFACT_DUAL : MVG_PROJFACT_PRIMAL;
        result_open(&r, NV5, np);
        tu_arena_open(&ta, mvg_projfact_workspace(NV5, np, o.method));
        assert_ok(mvg_projfact_raw(NV5, np, xy, 2 * np, &o, &r.pr, &r.rep, &ta.a));
        tu_arena_close(&ta, 0);
        check_monotone(&r);
        printf("  house views 0-4, %d points: %s rms %.4f px (max %.3f) after %d iterations; "
               "published cameras/points %.4f px\n", np, meth ? "dual" : "primal",
               (double)r.rep.rms, (double)r.rep.max_err, r.rep.iterations, gt);
        assert_near(reproj_max(&r, NV5, np, xy), r.rep.max_err, TOL(1000) * (double)r.rep.max_err);
        assert_le(r.rep.rms, gt);
        assert_int_equal(r.rep.n_behind, 0);
        result_close(&r);
    }
    free(xy);
    tu_oxford_free(&H);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_primal_exact),
        cmocka_unit_test(test_dual_exact),
        cmocka_unit_test(test_noise_linear),
        cmocka_unit_test(test_primal_dual_agree),
        cmocka_unit_test(test_dual_large),
        cmocka_unit_test(test_stops),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_workspace),
        cmocka_unit_test(test_oxford_house),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

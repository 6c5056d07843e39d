/* tests/test_robust.c - the robust stage 1 and what it hands on (issue 16,
 * "Checks"), tested from the definitions:
 *   - known outlier sets recovered (precision, recall) on Hartley's Table-2
 *     scenes with 5-30% mismatches, Delta1 within 1.5x the inlier-only ML
 *     optimum Delta1* (a stage-6 bundle from the truth on the clean
 *     observations);
 *   - noise-free scenes with 30% mismatches reconstructed exactly;
 *   - a panning camera, a planar scene and collinear camera centres named;
 *   - 50% mismatches in one view leave out that view only;
 *   - seeds and thresholds deterministic and honoured, invalid ones refused;
 *   - the factorization route on mismatches;
 *   - the workspace query is enough, one byte short is MVG_ENOMEM with the
 *     result untouched.
 * Mismatches are made as tools/bench_robust.c makes them (same generators,
 * same draws), so a scene here is `bench_robust --seed S --runs 1
 * --fractions F` there.
 *
 * Each test says what it expects from recon.h.  A test that fails because
 * the library does not (yet) do what recon.h promises goes in an
 * #ifdef MVG_TEST_KNOWN_FAILING block, named in the report to the lead;
 * none is there now (those at the bottom of the list failed on main
 * 8afdc77 and were fixed in the library since). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/horn.h"
#include "support/geomtest.h"

#define IS_DOUBLE (sizeof(mvg_real) == 8)
#define NOBS (RS_MAXV * RS_MAXP)

/* Bounds of the noisy tests (both precisions: float's rounding, ~1e-4 px
 * on 1000-px coordinates, is far below sigma = 1 px). */
#define RECALL_MIN 0.95      /* of mismatches displaced > RECALL_DISP sigma */
#define RECALL_DISP 5.0
#define PRECISION_MIN 0.90
#define OPT_RATIO 1.5        /* Delta1 / Delta1* */

/* Noise-free: the observations are exact up to the rounding of ~1e3-px
 * coordinates (relative MVG_EPS), so the answer is the truth up to that
 * rounding times the conditioning of the chain (normalizations, SVDs, LM
 * solves; K and the image coordinates ~1e3 against the unit scene, so
 * ~1e3), times 10 for what accumulates over 15 views and 50 points:
 * 1e4 MVG_EPS = 2.2e-12 of the scene (unit ball) in double, well below
 * the brief's 1e-6; 1.2e-3 in float, the clean pipeline's float bound
 * (tests/test_recon_pipeline.c).  (Measured on main 8afdc77: ~4 MVG_EPS
 * in both.)  A mismatch is "displaced" when it is farther than
 * EXACT_DISP px from its true image: 3 px, far above the threshold floor
 * (1e4 MVG_EPS of the normalized coordinates: ~0.2 px in float). */
#define EXACT_D1 TOL(1e4)
#define EXACT_DISP 3.0

/* ------------------------------------------------------------ scenes */

typedef struct rb_scene {
    rs_scene s;                    /* truth in view 0's frame; s.obs: input */
    mvg_obs clean[NOBS];           /* the observations before mismatching   */
    unsigned char bad[NOBS];       /* 1 = a mismatch                        */
    double disp[NOBS];             /* distance of obs from the true image   */
    double sigma;
} rb_scene;

static rb_scene SC;

/* the noise-free image of track j in view i (truth) */
static void true_image(const rs_scene *s, int i, int j, double *u, double *v)
{
    const mvg_real *R = s->R + 9 * i, *t = s->t + 3 * i, *X = s->X + 3 * j, *K = s->K;
    double c[3];
    int r;
    for (r = 0; r < 3; r++)
        c[r] = (double)R[3 * r] * X[0] + (double)R[3 * r + 1] * X[1] +
               (double)R[3 * r + 2] * X[2] + (double)t[r];
    *u = ((double)K[0] * c[0] + (double)K[1] * c[1] + (double)K[2] * c[2]) / c[2];
    *v = ((double)K[4] * c[1] + (double)K[5] * c[2]) / c[2];
}

static void fill_disp(rb_scene *sc)
{
    int k;
    for (k = 0; k < sc->s.tracks.n_obs; k++) {
        const mvg_obs *o = &sc->s.obs[k];
        double u, v;
        true_image(&sc->s, o->view, o->track, &u, &v);
        sc->disp[k] = hypot((double)o->x - u, (double)o->y - v);
    }
}

/* Table-2 scene of seed `seed`, sigma px; a fraction f of the observations
 * replaced by a uniform point of the view's image box (tools/bench_robust.c
 * make_scene: the same draws).  only_view >= 0: that view instead has
 * every even-numbered track replaced (exactly half of its observations)
 * and the other views are clean. */
static void make_scene(rb_scene *sc, uint64_t seed, double sigma, double f, int only_view)
{
    mvg_synth_options so;
    mvg_rng rm;
    int k, v;
    mvg_synth_options_table2(&so);
    so.sigma = (mvg_real)sigma;
    rs_make(&sc->s, &so, seed, 0);
    sc->sigma = sigma;
    memcpy(sc->clean, sc->s.obs, sizeof(mvg_obs) * (size_t)sc->s.tracks.n_obs);
    memset(sc->bad, 0, sizeof sc->bad);
    mvg_rng_seed(&rm, seed ^ 0x9e3779b97f4a7c15ull);
    for (v = 0; v < sc->s.n; v++) {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (k = 0; k < sc->s.tracks.n_obs; k++) {
            const mvg_obs *o = &sc->s.obs[k];
            if (o->view != v) continue;
            if (o->x < x0) x0 = o->x;
            if (o->x > x1) x1 = o->x;
            if (o->y < y0) y0 = o->y;
            if (o->y > y1) y1 = o->y;
        }
        for (k = 0; k < sc->s.tracks.n_obs; k++) {
            mvg_obs *o = &sc->s.obs[k];
            double d;
            if (o->view != v) continue;
            d = (double)mvg_rng_uniform(&rm);
            sc->bad[k] = only_view < 0 ? d < f : (v == only_view && o->track % 2 == 0);
            if (sc->bad[k]) {
                o->x = (mvg_real)(x0 + (x1 - x0) * (double)mvg_rng_uniform(&rm));
                o->y = (mvg_real)(y0 + (y1 - y0) * (double)mvg_rng_uniform(&rm));
            } else {
                (void)mvg_rng_uniform(&rm);
                (void)mvg_rng_uniform(&rm);
            }
        }
    }
    fill_disp(sc);
}

/* ----------------------------------------------------------- running */

typedef struct rb_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], C[3 * RS_MAXV], X[3 * RS_MAXP], vr[RS_MAXV];
    unsigned char vok[RS_MAXV], pok[RS_MAXP], inl[NOBS];
    int vin[RS_MAXV];
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_status st;
    size_t high;
} rb_out;

static rb_out OUT, OUT2;

static void out_bind(rb_out *p)
{
    memset(&p->res, 0, sizeof p->res);
    p->res.R = p->R;
    p->res.t = p->t;
    p->res.C = p->C;
    p->res.X = p->X;
    p->res.view_ok = p->vok;
    p->res.point_ok = p->pok;
    p->res.view_rms = p->vr;
    p->res.obs_inlier = p->inl;
    p->res.view_inliers = p->vin;
}

/* the result's verdicts agree with themselves, and no inlier observation
 * has its point behind its camera (recon.h, issue 16: "a returned model
 * never has points behind its cameras") */
static void check_consistent(const mvg_tracks *t, const rb_out *p)
{
    int k, n_out = 0, vin[RS_MAXV];
    memset(vin, 0, sizeof vin);
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        int used = p->vok[o->view] && p->pok[o->track];
        if (!used) {
            assert_int_equal(p->inl[k], 0);
            continue;
        }
        if (p->inl[k]) {
            const mvg_real *R = p->R + 9 * o->view, *tt = p->t + 3 * o->view, *X = p->X + 3 * o->track;
            double z = (double)R[6] * X[0] + (double)R[7] * X[1] + (double)R[8] * X[2] + (double)tt[2];
            if (!(z > 0)) {
                print_error("observation %d (view %d, track %d) is an inlier with depth %g\n", k,
                            o->view, o->track, z);
                fail();
            }
            vin[o->view]++;
        } else {
            n_out++;
        }
    }
    assert_int_equal(p->res.n_outliers, n_out);
    assert_int_equal(p->rep.n_outliers, n_out);
    for (k = 0; k < t->n_views; k++) assert_int_equal(p->vin[k], vin[k]);
    assert_int_equal(!!(p->rep.warnings & MVG_RECON_W_OUTLIERS), n_out > 0);
}

/* mvg_reconstruct with the method's own workspace query; the arena is
 * checked given back and its canaries intact */
static mvg_status run_raw(const mvg_tracks *t, const mvg_reconstruct_options *o, rb_out *p)
{
    tu_arena ta;
    size_t need;
    /* every output array at a sentinel: nothing stale from an earlier run
     * reads as a result, and two runs start alike */
    memset(p, 0x5C, sizeof *p);
    out_bind(p);
    need = mvg_reconstruct_method_workspace(t, o);
    assert_true(need > 0 && need != SIZE_MAX);
    tu_arena_open(&ta, need);
    p->st = mvg_reconstruct(t, o, &p->res, &p->rep, &ta.a);
    p->high = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);
    return p->st;
}

/* ... and on MVG_OK the result's verdicts checked (check_consistent) */
static mvg_status run(const mvg_tracks *t, const mvg_reconstruct_options *o, rb_out *p)
{
    if (run_raw(t, o, p) == MVG_OK) check_consistent(t, p);
    return p->st;
}

static mvg_status run_method(const mvg_tracks *t, int method, rb_out *p)
{
    mvg_reconstruct_options o;
    mvg_reconstruct_options_default(&o);
    o.method = method;
    return run(t, &o, p);
}

static mvg_status run_method_raw(const mvg_tracks *t, int method, rb_out *p)
{
    mvg_reconstruct_options o;
    mvg_reconstruct_options_default(&o);
    o.method = method;
    return run_raw(t, &o, p);
}

/* Delta_1 of Hartley §11: RMS 3-D error after the best similarity (Horn),
 * in units of the unit ball's radius */
static double delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok)
{
    static mvg_real A[3 * RS_MAXP], B[3 * RS_MAXP];
    double d = tu_delta1(m, Xe, Xt, ok, A, B);
    assert_true(d >= 0);
    return d;
}

/* Delta1*: the inlier-only maximum-likelihood optimum - the stage-6 bundle
 * started from the truth on the clean observations (those of view
 * skip_view, >= 0, left out as well), its Delta1 */
static double optimum(const rb_scene *sc, int skip_view)
{
    static mvg_obs ob[NOBS];
    static mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];
    static unsigned char vok[RS_MAXV], pok[RS_MAXP];
    const rs_scene *s = &sc->s;
    mvg_tracks tc;
    mvg_euclidean e;
    mvg_recon_ebundle_options eo;
    mvg_recon_ebundle_report er;
    tu_arena ta;
    int k, n = 0;
    for (k = 0; k < s->tracks.n_obs; k++)
        if (!sc->bad[k] && sc->clean[k].view != skip_view) ob[n++] = sc->clean[k];
    tc = s->tracks;
    tc.obs = ob;
    tc.n_obs = n;
    memset(&e, 0, sizeof e);
    e.n_views = s->n;
    e.n_points = s->m;
    memcpy(e.K, s->K, sizeof e.K);
    memcpy(R, s->R, sizeof(mvg_real) * 9 * (size_t)s->n);
    memcpy(t, s->t, sizeof(mvg_real) * 3 * (size_t)s->n);
    memcpy(X, s->X, sizeof(mvg_real) * 3 * (size_t)s->m);
    for (k = 0; k < s->n; k++) vok[k] = k != skip_view;
    for (k = 0; k < s->m; k++) pok[k] = 1;
    e.R = R;
    e.t = t;
    e.X = X;
    e.view_ok = vok;
    e.point_ok = pok;
    mvg_recon_ebundle_options_default(&eo);
    eo.covariance = 0;
    tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&tc, &eo));
    assert_ok(mvg_recon_euclidean_ba(&tc, &eo, &e, &er, &ta.a));
    tu_arena_close(&ta, 0);
    return delta1(s->m, X, s->X, pok);
}

typedef tu_outlier_score rb_score;

/* outlier precision and recall of the result's verdicts against the known
 * mismatches: an observation is flagged when obs_inlier is 0 (which
 * includes a view or track not estimated).  Recall counts only mismatches
 * displaced by more than min_disp px from their true image (one within
 * the noise of it cannot be told from a true observation); precision
 * counts every flagged mismatch as right. */
static rb_score score(const rb_scene *sc, const rb_out *p, double min_disp)
{
    return tu_outlier_score_of(sc->s.tracks.n_obs, sc->s.obs, p->inl, sc->bad, sc->disp, min_disp, -1);
}

/* views with fewer than 40% mismatches must be kept: their majority is
 * consistent (min_inlier_ratio 0.5) */
static void check_views_kept(const rb_scene *sc, const rb_out *p, const char *what)
{
    int v, k;
    for (v = 0; v < sc->s.n; v++) {
        int nb = 0, no = 0;
        for (k = 0; k < sc->s.tracks.n_obs; k++)
            if (sc->s.obs[k].view == v) {
                no++;
                nb += sc->bad[k];
            }
        if (10 * nb < 4 * no && !p->vok[v]) {
            print_error("%s: view %d (%d of %d observations mismatched) left out "
                        "(few-inlier view %d, warnings 0x%x)\n", what, v, nb, no,
                        p->rep.proj.few_inlier_view, p->rep.warnings);
            fail();
        }
    }
}

/* ------------------------------------- 1. known outlier sets recovered */

/* One scene of test 1: MVG_OK, the views with a consistent majority kept,
 * recall and precision above the bounds, Delta1 within OPT_RATIO of the
 * optimum, the noise estimate of sigma within 15% (about four standard
 * errors of a median-based estimate from ~700 residuals).  Returns the
 * number of violations, each printed with the scene's reproducer (a
 * whole list is more use to whoever tunes stage 1 than the first).  The
 * noise estimate is only checked for gross errors here (within a factor
 * 2 of sigma): test_noise_estimate holds it to its standard error. */
static int outliers_scene(int method, double f, uint64_t seed)
{
    char what[96];
    double d1, d1s;
    rb_score q;
    int bad = 0, v;
    make_scene(&SC, seed, 1.0, f, -1);
    snprintf(what, sizeof what, "%s, %.0f%% mismatches, seed %d",
             method == MVG_RECON_METHOD_HARTLEY ? "hartley" : "factorization", 100 * f, (int)seed);
    d1s = optimum(&SC, -1);
    if (run_method(&SC.s.tracks, method, &OUT) != MVG_OK) {
        print_message("FAIL %s: %s (stage %d, warnings 0x%x)\n", what, mvg_status_name(OUT.st),
                      OUT.rep.stage, OUT.rep.warnings);
        return 1;
    }
    d1 = delta1(SC.s.m, OUT.X, SC.s.X, OUT.pok);
    q = score(&SC, &OUT, RECALL_DISP * SC.sigma);
    print_message("%s: Delta1 %.3e, Delta1* %.3e (ratio %.3f), mismatches %d, flagged right %d "
                  "wrong %d, far missed %d of %d, precision %.3f recall %.3f, noise %.3f px, "
                  "threshold %.3f px, views %d, warnings 0x%x\n", what, d1, d1s, d1 / d1s, q.n_bad,
                  q.tp, q.fp, q.far_missed, q.n_far, q.precision, q.recall, (double)OUT.res.noise_px,
                  (double)OUT.res.threshold_px, OUT.rep.proj.n_views_ok, OUT.rep.warnings);
    for (v = 0; v < SC.s.n; v++) {
        int nb = 0, no = 0, k;
        for (k = 0; k < SC.s.tracks.n_obs; k++)
            if (SC.s.obs[k].view == v) {
                no++;
                nb += SC.bad[k];
            }
        if (10 * nb < 4 * no && !OUT.vok[v]) {
            print_message("FAIL %s: view %d (%d of %d mismatched) left out\n", what, v, nb, no);
            bad++;
        }
    }
    bad += tu_outlier_check(what, &q, d1, d1s, RECALL_MIN, PRECISION_MIN, OPT_RATIO);
    if (!(OUT.res.noise_px > 0.5 * SC.sigma && OUT.res.noise_px < 2 * SC.sigma)) {
        /* gross only: test_noise_estimate holds it to its standard error */
        print_message("FAIL %s: noise_px %.3f, sigma %.1f\n", what, (double)OUT.res.noise_px, SC.sigma);
        bad++;
    }
    if (!(OUT.rep.warnings & MVG_RECON_W_OUTLIERS)) {
        print_message("FAIL %s: no MVG_RECON_W_OUTLIERS\n", what);
        bad++;
    }
    if (method == MVG_RECON_METHOD_FACTORIZATION && !OUT.rep.outliers_as_missing) {
        /* recon.h: the route removes outliers as missing data and says so */
        print_message("FAIL %s: outliers found but report.outliers_as_missing 0\n", what);
        bad++;
    }
    return bad;
}

typedef struct rb_case {
    double f;
    uint64_t seed;
} rb_case;

/* 5, 10, 20, 30% mismatches, seeds 1-3 (chosen before any run) */
static const rb_case CASES1[] = {
    {0.05, 1}, {0.05, 2}, {0.05, 3},
    {0.10, 1}, {0.10, 2}, {0.10, 3},
    {0.20, 1}, {0.20, 2}, {0.20, 3},
    {0.30, 1}, {0.30, 2}, {0.30, 3},
};

static void outliers_cases(int method, const rb_case *c, int n)
{
    int i, bad = 0;
    for (i = 0; i < n; i++) bad += outliers_scene(method, c[i].f, c[i].seed);
    assert_int_equal(bad, 0);
}

static void test_outliers_recovered(void **state)
{
    (void)state;
    outliers_cases(MVG_RECON_METHOD_HARTLEY, CASES1, (int)(sizeof CASES1 / sizeof *CASES1));
}

/* The noise estimate and the automatic threshold (recon.h: noise_px "robust
 * estimate of the image noise sigma"; the threshold "automatic, 3.5 times
 * the robust noise estimate", raised only by the final re-test).  A
 * median-based estimate of sigma from n Rayleigh residuals has a relative
 * standard error of 0.72 / sqrt(n) (the median's 1 / (2 sqrt(n) f(med))
 * over sqrt(2 ln 2)); allowed: 4 of them.  (recon.h is of two minds
 * about the factor: the option's comment says 3.5, mvg_recon_projective's
 * 5 sigma; the weaker 3.5 is asserted.)  Some of test 1's scenes and a
 * clean one. */
static void test_noise_estimate(void **state)
{
    static const rb_case c[4] = {{0, 1}, {0.05, 1}, {0.10, 2}, {0.20, 1}};
    int i, bad = 0;
    (void)state;
    for (i = 0; i < 4; i++) {
        double se, noise, thr;
        int n_in = 0, k;
        make_scene(&SC, c[i].seed, 1.0, c[i].f, -1);
        assert_ok(run_method(&SC.s.tracks, MVG_RECON_METHOD_HARTLEY, &OUT));
        for (k = 0; k < SC.s.tracks.n_obs; k++) n_in += OUT.inl[k];
        se = 0.72 / sqrt((double)n_in);
        noise = (double)OUT.res.noise_px;
        thr = (double)OUT.res.threshold_px;
        print_message("%.0f%% mismatches, seed %d: noise_px %.4f (sigma 1, bound +-%.3f), threshold_px "
                      "%.4f = %.3f noise_px, report %.4f / %.4f\n", 100 * c[i].f, (int)c[i].seed,
                      noise, 4 * se, thr, thr / noise, (double)OUT.rep.noise_px,
                      (double)OUT.rep.threshold_px);
        assert_true(OUT.rep.noise_px == OUT.res.noise_px);
        assert_true(OUT.rep.threshold_px == OUT.res.threshold_px);
        if (!(fabs(noise - 1) <= 4 * se)) {
            print_message("FAIL seed %d, %.0f%%: noise_px %.4f is %.1f standard errors from sigma 1\n",
                          (int)c[i].seed, 100 * c[i].f, noise, (noise - 1) / se);
            bad++;
        }
        if (!(thr >= 3.5 * noise * (1 - TOL(16)))) {
            print_message("FAIL seed %d, %.0f%%: threshold_px %.4f < 3.5 noise_px = %.4f\n",
                          (int)c[i].seed, 100 * c[i].f, thr, 3.5 * noise);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
}

/* --------------------------- 2. noise-free, 30% mismatches: exact */

static int exact_scene(int method, uint64_t seed)
{
    double d1;
    rb_score q;
    int k, bad = 0, vk = 0, pk = 0;
    make_scene(&SC, seed, 0.0, 0.30, -1);
    if (run_method(&SC.s.tracks, method, &OUT) != MVG_OK) {
        print_message("FAIL noise-free, 30%% mismatches, seed %d, method %d: %s (stage %d, "
                      "warnings 0x%x)\n", (int)seed, method, mvg_status_name(OUT.st), OUT.rep.stage,
                      OUT.rep.warnings);
        return 1;
    }
    d1 = delta1(SC.s.m, OUT.X, SC.s.X, OUT.pok);
    q = score(&SC, &OUT, EXACT_DISP);
    for (k = 0; k < SC.s.n; k++) vk += OUT.vok[k];
    for (k = 0; k < SC.s.m; k++) pk += OUT.pok[k];
    print_message("noise-free, 30%% mismatches, seed %d, method %d: Delta1 %.3e (bound %.1e), "
                  "clean flagged %d, displaced (> %.0f px) missed %d of %d, views %d, points %d, "
                  "threshold %.3g px\n", (int)seed, method, d1, EXACT_D1, q.fp, EXACT_DISP, q.far_missed,
                  q.n_far, vk, pk, (double)OUT.res.threshold_px);
    if (vk != SC.s.n || pk != SC.s.m) {
        print_message("FAIL seed %d: %d of %d views, %d of %d points\n", (int)seed, vk, SC.s.n, pk, SC.s.m);
        bad++;
    }
    if (!(d1 <= EXACT_D1)) {
        print_message("FAIL seed %d: Delta1 %.3e > %.1e\n", (int)seed, d1, EXACT_D1);
        bad++;
    }
    if (q.far_missed) {           /* every displaced mismatch flagged */
        print_message("FAIL seed %d: %d displaced mismatches taken as inliers\n", (int)seed, q.far_missed);
        bad++;
    }
    if (q.fp) {               /* no clean observation flagged */
        print_message("FAIL seed %d: %d clean observations flagged\n", (int)seed, q.fp);
        bad++;
    }
    return bad;
}

/* seeds 4, 5 chosen before any run */
static void exact_cases(int method)
{
    static const uint64_t seeds[2] = {4, 5};
    int i, bad = 0;
    for (i = 0; i < 2; i++) bad += exact_scene(method, seeds[i]);
    assert_int_equal(bad, 0);
}

static void test_exact_30(void **state)
{
    (void)state;
    exact_cases(MVG_RECON_METHOD_HARTLEY);
}

/* ------------------------------------------- hand-made geometries */

static mvg_obs HOBS[NOBS];

static void table2_k(mvg_real K[9])
{
    mvg_synth_options so;
    mvg_synth_scene ss;
    static mvg_real R[9], t[3], X[3];
    static mvg_obs ob[1];
    mvg_rng rng;
    mvg_synth_options_table2(&so);
    so.n_views = 1;
    so.n_points = 1;
    memset(&ss, 0, sizeof ss);
    ss.R = R;
    ss.t = t;
    ss.X = X;
    ss.obs = ob;
    mvg_rng_seed(&rng, 1);
    assert_ok(mvg_synth_generate(&so, &rng, &ss));
    memcpy(K, ss.K, 9 * sizeof(mvg_real));
}

/* image of X by K (R X + t) with Gaussian noise sigma; asserts depth > 0 */
static void project(const mvg_real K[9], const double R[9], const double t[3], const double X[3],
                    double sigma, mvg_rng *rng, int view, int track, mvg_obs *o)
{
    double c[3];
    int r;
    for (r = 0; r < 3; r++) c[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * X[2] + t[r];
    assert_true(c[2] > 0.5);
    o->view = view;
    o->track = track;
    o->x = (mvg_real)(((double)K[0] * c[0] + (double)K[1] * c[1] + (double)K[2] * c[2]) / c[2] +
                      sigma * (double)mvg_rng_gauss(rng));
    o->y = (mvg_real)(((double)K[4] * c[1] + (double)K[5] * c[2]) / c[2] + sigma * (double)mvg_rng_gauss(rng));
}

/* rotation by angle |w| about w (Rodrigues) */
static void rodrigues(const double w[3], double R[9])
{
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), a[3], s, c;
    int i, j;
    for (i = 0; i < 9; i++) R[i] = (i % 4 == 0) ? 1 : 0;
    if (th == 0) return;
    for (i = 0; i < 3; i++) a[i] = w[i] / th;
    s = sin(th);
    c = cos(th);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) R[3 * i + j] = c * (i == j) + (1 - c) * a[i] * a[j];
    R[1] -= s * a[2]; R[2] += s * a[1];
    R[3] += s * a[2]; R[5] -= s * a[0];
    R[6] -= s * a[1]; R[7] += s * a[0];
}

static void rand_ball(mvg_rng *rng, double r, double X[3])
{
    double q;
    do {
        int k;
        q = 0;
        for (k = 0; k < 3; k++) {
            X[k] = (double)mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
            q += X[k] * X[k];
        }
    } while (q > 1);
    X[0] *= r; X[1] *= r; X[2] *= r;
}

#define H_VIEWS 10
#define H_POINTS 50

/* a camera panning on a tripod: every centre at the origin, random
 * rotations up to 0.3 rad, 50 points in the ball of radius 1 about
 * (0, 0, 4), sigma 0.5 px */
static mvg_tracks panning_scene(uint64_t seed)
{
    mvg_real K[9];
    double X[3 * H_POINTS];
    mvg_rng rng;
    mvg_tracks t;
    int i, j;
    table2_k(K);
    mvg_rng_seed(&rng, seed);
    for (j = 0; j < H_POINTS; j++) {
        rand_ball(&rng, 1.0, X + 3 * j);
        X[3 * j + 2] += 4;
    }
    for (i = 0; i < H_VIEWS; i++) {
        double w[3], R[9], t0[3] = {0, 0, 0};
        rand_ball(&rng, 0.3, w);
        if (i == 0) w[0] = w[1] = w[2] = 0;
        rodrigues(w, R);
        for (j = 0; j < H_POINTS; j++)
            project(K, R, t0, X + 3 * j, 0.5, &rng, i, j, &HOBS[i * H_POINTS + j]);
    }
    t.n_views = H_VIEWS;
    t.n_tracks = H_POINTS;
    t.n_obs = H_VIEWS * H_POINTS;
    t.obs = HOBS;
    return t;
}

/* a camera looking at the world origin from centre C, aim point jittered
 * by up to aim, rolled by `roll` about its principal ray: R, t = -R C */
static void look_at(const double C[3], mvg_rng *rng, double aim, double roll, double R[9], double t[3])
{
    double z[3], x[3], y[3], A[3], Rb[9], Rz[9], n, up[3] = {0, 1, 0};
    int k, i, j;
    rand_ball(rng, aim, A);
    for (k = 0; k < 3; k++) z[k] = A[k] - C[k];
    n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (k = 0; k < 3; k++) z[k] /= n;
    if (fabs(z[1]) > 0.9) { up[0] = 1; up[1] = 0; }
    x[0] = up[1] * z[2] - up[2] * z[1];
    x[1] = up[2] * z[0] - up[0] * z[2];
    x[2] = up[0] * z[1] - up[1] * z[0];
    n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (k = 0; k < 3; k++) x[k] /= n;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (k = 0; k < 3; k++) {
        Rb[k] = x[k];
        Rb[3 + k] = y[k];
        Rb[6 + k] = z[k];
    }
    {
        double w[3] = {0, 0, roll};
        rodrigues(w, Rz);
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            R[3 * i + j] = Rz[3 * i] * Rb[j] + Rz[3 * i + 1] * Rb[3 + j] + Rz[3 * i + 2] * Rb[6 + j];
    for (k = 0; k < 3; k++) t[k] = -(R[3 * k] * C[0] + R[3 * k + 1] * C[1] + R[3 * k + 2] * C[2]);
}

/* a planar scene: 50 points on the plane z = 0 (the unit disc), cameras
 * moving generally (random directions at 2.5 +- 0.25 from the origin,
 * never within 30 degrees of the plane, random rolls), sigma 0.5 px */
static mvg_tracks planar_scene(uint64_t seed)
{
    mvg_real K[9];
    double X[3 * H_POINTS];
    mvg_rng rng;
    mvg_tracks t;
    int i, j;
    table2_k(K);
    mvg_rng_seed(&rng, seed);
    for (j = 0; j < H_POINTS; j++) {
        do rand_ball(&rng, 1.0, X + 3 * j);
        while (X[3 * j] * X[3 * j] + X[3 * j + 1] * X[3 * j + 1] > 1);
        X[3 * j + 2] = 0;
    }
    for (i = 0; i < H_VIEWS; i++) {
        double C[3], R[9], tt[3], n, d = 2.5 + 0.25 * (double)mvg_rng_gauss(&rng);
        do {
            rand_ball(&rng, 1.0, C);
            n = sqrt(C[0] * C[0] + C[1] * C[1] + C[2] * C[2]);
        } while (n < 0.1 || fabs(C[2]) < 0.5 * n);          /* elevation > 30 deg */
        for (j = 0; j < 3; j++) C[j] *= d / n;
        look_at(C, &rng, 0.1, (double)mvg_rng_range(&rng, MVG_R(-3.14), MVG_R(3.14)), R, tt);
        for (j = 0; j < H_POINTS; j++)
            project(K, R, tt, X + 3 * j, 0.5, &rng, i, j, &HOBS[i * H_POINTS + j]);
    }
    t.n_views = H_VIEWS;
    t.n_tracks = H_POINTS;
    t.n_obs = H_VIEWS * H_POINTS;
    t.obs = HOBS;
    return t;
}

/* collinear camera centres: on the line y = 0, z = -3, x from -1.5 to
 * 1.5, each aimed at a jittered point near the origin and rolled at
 * random; 50 points in the unit ball; sigma 0.5 px */
static mvg_tracks collinear_scene(uint64_t seed)
{
    mvg_real K[9];
    double X[3 * H_POINTS];
    mvg_rng rng;
    mvg_tracks t;
    int i, j;
    table2_k(K);
    mvg_rng_seed(&rng, seed);
    for (j = 0; j < H_POINTS; j++) rand_ball(&rng, 1.0, X + 3 * j);
    for (i = 0; i < H_VIEWS; i++) {
        double C[3], R[9], tt[3];
        C[0] = -1.5 + 3.0 * i / (H_VIEWS - 1);
        C[1] = 0;
        C[2] = -3;
        look_at(C, &rng, 0.1, (double)mvg_rng_range(&rng, MVG_R(-1.0), MVG_R(1.0)), R, tt);
        for (j = 0; j < H_POINTS; j++)
            project(K, R, tt, X + 3 * j, 0.5, &rng, i, j, &HOBS[i * H_POINTS + j]);
    }
    t.n_views = H_VIEWS;
    t.n_tracks = H_POINTS;
    t.n_obs = H_VIEWS * H_POINTS;
    t.obs = HOBS;
    return t;
}

/* the degenerate geometry is refused and named, with the projective
 * report's reason */
static void expect_degenerate(const mvg_tracks *t, int method, unsigned warn, unsigned degen,
                              const char *what)
{
    mvg_status st = run_method_raw(t, method, &OUT);
    int k, behind = 0, used = 0;
    if (st == MVG_OK)           /* every point of these scenes is in front of every camera */
        for (k = 0; k < t->n_obs; k++) {
            const mvg_obs *o = &t->obs[k];
            const mvg_real *R = OUT.R + 9 * o->view, *tt = OUT.t + 3 * o->view, *X = OUT.X + 3 * o->track;
            if (!OUT.vok[o->view] || !OUT.pok[o->track]) continue;
            used++;
            behind += !((double)R[6] * X[0] + (double)R[7] * X[1] + (double)R[8] * X[2] + (double)tt[2] > 0);
        }
    print_message("%s, method %d: %s, stage %d, warnings 0x%x, degeneracy %u, GRIC F %.4g H %.4g, "
                  "observed points behind their camera %d of %d\n", what, method, mvg_status_name(st),
                  OUT.rep.stage, OUT.rep.warnings, OUT.rep.proj.degeneracy,
                  (double)OUT.rep.proj.pair_gric[0], (double)OUT.rep.proj.pair_gric[1], behind, used);
    assert_status(st, MVG_EDEGENERATE);
    assert_true(OUT.rep.warnings & warn);
    assert_true(OUT.rep.proj.degeneracy & degen);
}

/* ------------------------------------------------------ 3. panning */

/* Failed on main 1067f91, fixed by 9dd1402 (degeneracy by parallax too):
 * both scenes came back as general (the panning one MVG_OK with observed
 * points behind their cameras, the planar one MVG_EINFEASIBLE from stage
 * 2), pair_gric F ~ H.  GRIC alone is fragile here: mvg_pair_degeneracy
 * names every pair (0,1)..(1,3) of both scenes right with the true sigma
 * (0.5 px), GRIC H below F by 10-30, but says GENERAL for both at 0.35 px
 * (pair (0,1): GRIC F 294.6, H 300.0). */
static void test_panning_hartley(void **state)
{
    mvg_tracks t;
    (void)state;
    t = panning_scene(31);
    expect_degenerate(&t, MVG_RECON_METHOD_HARTLEY, MVG_RECON_W_NO_PARALLAX,
                      MVG_RECON_DEGEN_NO_PARALLAX, "panning camera, seed 31");
}

static void test_panning_factorization(void **state)
{
    mvg_tracks t;
    (void)state;
    t = panning_scene(31);
    expect_degenerate(&t, MVG_RECON_METHOD_FACTORIZATION, MVG_RECON_W_NO_PARALLAX,
                      MVG_RECON_DEGEN_NO_PARALLAX, "panning camera, seed 31");
}

/* ------------------------------------------------------- 4. planar */

static void test_planar_hartley(void **state)
{
    mvg_tracks t;
    (void)state;
    t = planar_scene(41);
    expect_degenerate(&t, MVG_RECON_METHOD_HARTLEY, MVG_RECON_W_PLANAR, MVG_RECON_DEGEN_PLANAR,
                      "planar scene, seed 41");
}

static void test_planar_factorization(void **state)
{
    mvg_tracks t;
    (void)state;
    t = planar_scene(41);
    expect_degenerate(&t, MVG_RECON_METHOD_FACTORIZATION, MVG_RECON_W_PLANAR,
                      MVG_RECON_DEGEN_PLANAR, "planar scene, seed 41");
}

/* ------------------------------------------ 5. collinear centres */

static void collinear(int method)
{
    mvg_tracks t = collinear_scene(51);
    mvg_status st = run_method_raw(&t, method, &OUT);
    print_message("collinear centres, seed 51, method %d: %s, warnings 0x%x, centre line ratio %.3g\n",
                  method, mvg_status_name(st), OUT.rep.warnings, (double)OUT.rep.centre_line_ratio);
    assert_true(st == MVG_OK || st == MVG_EDEGENERATE);
    assert_true(OUT.rep.warnings & MVG_RECON_W_COLLINEAR);
    if (st == MVG_OK) check_consistent(&t, &OUT);
    if (st == MVG_OK) assert_true(OUT.rep.centre_line_ratio < 0.02);
}

static void test_collinear_hartley(void **state)
{
    (void)state;
    collinear(MVG_RECON_METHOD_HARTLEY);
}

static void test_collinear_factorization(void **state)
{
    (void)state;
    collinear(MVG_RECON_METHOD_FACTORIZATION);
}

/* the general scenes are not named degenerate (the tests above are not
 * passed by a detector that names everything) */
static void test_general_not_named(void **state)
{
    static const unsigned named = MVG_RECON_W_NO_PARALLAX | MVG_RECON_W_PLANAR | MVG_RECON_W_COLLINEAR;
    (void)state;
    make_scene(&SC, 7, 1.0, 0.0, -1);
    assert_ok(run_method(&SC.s.tracks, MVG_RECON_METHOD_HARTLEY, &OUT));
    assert_int_equal(OUT.rep.warnings & named, 0);
    assert_int_equal(OUT.rep.proj.degeneracy, 0);
    assert_true(OUT.rep.centre_line_ratio >= 0.02);
}

/* ------------------------------ 6. 50% mismatches in one view */

static void test_one_view_half_bad(void **state)
{
    static const uint64_t seeds[2] = {6, 8};
    int r, k;
    (void)state;
    for (r = 0; r < 2; r++) {
        const int bv = 5;
        double d1, d1s;
        make_scene(&SC, seeds[r], 1.0, 0, bv);
        d1s = optimum(&SC, bv);
        if (run_method(&SC.s.tracks, MVG_RECON_METHOD_HARTLEY, &OUT) != MVG_OK) {
            print_error("half of view %d mismatched, seed %d: %s (stage %d, warnings 0x%x)\n", bv,
                        (int)seeds[r], mvg_status_name(OUT.st), OUT.rep.stage, OUT.rep.warnings);
            fail();
        }
        d1 = delta1(SC.s.m, OUT.X, SC.s.X, OUT.pok);
        print_message("half of view %d mismatched, seed %d: views kept %d, few-inlier view %d (%d), "
                      "warnings 0x%x, Delta1 %.3e, Delta1* (without it) %.3e\n", bv, (int)seeds[r],
                      OUT.rep.proj.n_views_ok, OUT.rep.proj.few_inlier_view,
                      OUT.rep.proj.n_views_few_inliers, OUT.rep.warnings, d1, d1s);
        for (k = 0; k < SC.s.n; k++) assert_int_equal(OUT.vok[k], k != bv);
        assert_true(OUT.rep.warnings & MVG_RECON_W_FEW_INLIERS);
        assert_int_equal(OUT.rep.proj.n_views_few_inliers, 1);
        assert_int_equal(OUT.rep.proj.few_inlier_view, bv);
        assert_int_equal(OUT.vin[bv], 0);
        for (k = 0; k < SC.s.m; k++) assert_int_equal(OUT.pok[k], 1);
        assert_le(d1, OPT_RATIO * d1s);
    }
}

/* ------------------------------------------- 7. seeds, thresholds */

static void same_result(const rb_out *a, const rb_out *b, const mvg_tracks *t, int nv, int np)
{
    assert_int_equal(a->st, b->st);
    assert_memory_equal(a->res.K, b->res.K, sizeof a->res.K);
    assert_memory_equal(a->res.K_sd, b->res.K_sd, sizeof a->res.K_sd);
    assert_memory_equal(a->R, b->R, 9 * (size_t)nv * sizeof(mvg_real));
    assert_memory_equal(a->t, b->t, 3 * (size_t)nv * sizeof(mvg_real));
    assert_memory_equal(a->C, b->C, 3 * (size_t)nv * sizeof(mvg_real));
    assert_memory_equal(a->X, b->X, 3 * (size_t)np * sizeof(mvg_real));
    assert_memory_equal(a->vr, b->vr, (size_t)nv * sizeof(mvg_real));
    assert_memory_equal(a->vok, b->vok, (size_t)nv);
    assert_memory_equal(a->pok, b->pok, (size_t)np);
    assert_memory_equal(a->inl, b->inl, (size_t)t->n_obs);
    assert_memory_equal(a->vin, b->vin, (size_t)nv * sizeof(int));
    assert_memory_equal(&a->res.rms, &b->res.rms, sizeof(mvg_real));
    assert_memory_equal(&a->res.noise_px, &b->res.noise_px, sizeof(mvg_real));
    assert_memory_equal(&a->res.threshold_px, &b->res.threshold_px, sizeof(mvg_real));
    assert_int_equal(a->res.n_outliers, b->res.n_outliers);
    assert_int_equal(a->res.ref_view, b->res.ref_view);
    assert_int_equal(a->rep.warnings, b->rep.warnings);
    assert_int_equal(a->rep.proj.pair[0], b->rep.proj.pair[0]);
    assert_int_equal(a->rep.proj.pair[1], b->rep.proj.pair[1]);
    assert_int_equal(a->rep.proj.pair_inliers, b->rep.proj.pair_inliers);
    assert_int_equal(a->rep.n_readmitted, b->rep.n_readmitted);
    assert_memory_equal(&a->rep.rms_stage6, &b->rep.rms_stage6, sizeof(mvg_real));
}

static void test_determinism(void **state)
{
    mvg_reconstruct_options o;
    int method;
    (void)state;
    make_scene(&SC, 9, 1.0, 0.15, -1);
    for (method = 0; method < 2; method++) {
        mvg_status st;
        mvg_reconstruct_options_default(&o);
        o.method = method;
        st = run(&SC.s.tracks, &o, &OUT);
        run(&SC.s.tracks, &o, &OUT2);
        /* the same seed: bit-identical (whatever the status) */
        same_result(&OUT, &OUT2, &SC.s.tracks, SC.s.n, SC.s.m);
        assert_ok(st);
    }
}

static void test_other_seed(void **state)
{
    static const uint64_t pseeds[3] = {2, 12345, 0xdeadbeefcafeull};
    mvg_reconstruct_options o;
    double d1s;
    int r;
    (void)state;
    make_scene(&SC, 10, 1.0, 0.10, -1);
    d1s = optimum(&SC, -1);
    for (r = 0; r < 3; r++) {
        double d1;
        rb_score q;
        mvg_reconstruct_options_default(&o);
        o.proj.seed = pseeds[r];
        if (run(&SC.s.tracks, &o, &OUT) != MVG_OK) {
            print_error("scene seed 10, 10%% mismatches, proj.seed %llu: %s (stage %d, warnings 0x%x)\n",
                        (unsigned long long)pseeds[r], mvg_status_name(OUT.st), OUT.rep.stage,
                        OUT.rep.warnings);
            fail();
        }
        d1 = delta1(SC.s.m, OUT.X, SC.s.X, OUT.pok);
        q = score(&SC, &OUT, RECALL_DISP * SC.sigma);
        print_message("scene seed 10, 10%% mismatches, proj.seed %llu: Delta1 %.3e (Delta1* %.3e), "
                      "precision %.3f recall %.3f\n", (unsigned long long)pseeds[r], d1, d1s,
                      q.precision, q.recall);
        check_views_kept(&SC, &OUT, "other proj.seed");
        assert_le(d1, OPT_RATIO * d1s);
        assert_true(q.recall >= RECALL_MIN);
        assert_true(q.precision >= PRECISION_MIN);
    }
}

/* reprojection error (px) of observation o in the result (-1: not
 * estimated) */
static double obs_err(const rb_out *p, const mvg_obs *o)
{
    const mvg_real *R = p->R + 9 * o->view, *t = p->t + 3 * o->view, *X = p->X + 3 * o->track, *K = p->res.K;
    double c[3], u, v;
    int r;
    if (!p->vok[o->view] || !p->pok[o->track]) return -1;
    for (r = 0; r < 3; r++)
        c[r] = (double)R[3 * r] * X[0] + (double)R[3 * r + 1] * X[1] + (double)R[3 * r + 2] * X[2] + (double)t[r];
    u = ((double)K[0] * c[0] + (double)K[1] * c[1] + (double)K[2] * c[2]) / c[2];
    v = ((double)K[4] * c[1] + (double)K[5] * c[2]) / c[2];
    return hypot(u - (double)o->x, v - (double)o->y);
}

static void test_user_threshold(void **state)
{
    static const double thr[2] = {3.0, 2.0};
    mvg_reconstruct_options o;
    int i, k, n_out[2];
    (void)state;
    make_scene(&SC, 11, 1.0, 0.10, -1);
    for (i = 0; i < 2; i++) {
        double worst_in = 0, worst_tol = 0;
        rb_score q;
        mvg_reconstruct_options_default(&o);
        o.proj.inlier_threshold = (mvg_real)thr[i];
        assert_ok(run(&SC.s.tracks, &o, &OUT));
        q = score(&SC, &OUT, RECALL_DISP * SC.sigma);
        /* the threshold used is the one given (to rounding: it goes
         * through the normalization of stage 1 and back) */
        assert_near(OUT.res.threshold_px, thr[i], TOL(8) * thr[i]);
        assert_near(OUT.rep.threshold_px, thr[i], TOL(8) * thr[i]);
        assert_near(OUT.rep.proj.threshold_px, thr[i], TOL(8) * thr[i]);
        /* the verdicts are the threshold's: the final re-test admits
         * exactly the observations within it, then the last bundle moves
         * the model a little (by much less than sigma) */
        for (k = 0; k < SC.s.tracks.n_obs; k++) {
            double e = obs_err(&OUT, &SC.s.obs[k]);
            if (e < 0) continue;
            if (OUT.inl[k] && e > worst_in) worst_in = e;
        }
        worst_tol = thr[i] + 0.25;
        print_message("user threshold %.1f px: outliers %d (mismatches %d), clean flagged %d, worst "
                      "inlier error %.3f px\n", thr[i], OUT.res.n_outliers, q.n_bad, q.fp, worst_in);
        assert_le(worst_in, worst_tol);
        assert_true(q.recall >= RECALL_MIN);
        n_out[i] = OUT.res.n_outliers;
    }
    /* a tighter threshold rejects more (sigma 1: ~1% of the clean
     * observations lie beyond 3 px, ~13.5% beyond 2 px) */
    assert_true(n_out[1] > n_out[0]);

    /* invalid thresholds refused: workspace 0, MVG_EINVAL, result untouched */
    {
        static const double badthr[3] = {-1.0, NAN, INFINITY};
        tu_arena ta;
        mvg_reconstruct_options_default(&o);
        tu_arena_open(&ta, mvg_reconstruct_method_workspace(&SC.s.tracks, &o));
        for (i = 0; i < 3; i++) {
            int method;
            /* the factorization route: test_factorization_bad_threshold */
            for (method = 0; method < 1; method++) {
                mvg_reconstruct_options_default(&o);
                o.method = method;
                o.proj.inlier_threshold = (mvg_real)badthr[i];
                assert_int_equal(mvg_reconstruct_method_workspace(&SC.s.tracks, &o), 0);
                out_bind(&OUT);
                OUT.res.K[0] = 42;
                OUT.X[0] = 42;
                OUT.inl[0] = 7;
                assert_status(mvg_reconstruct(&SC.s.tracks, &o, &OUT.res, &OUT.rep, &ta.a), MVG_EINVAL);
                assert_near(OUT.res.K[0], 42, 0);
                assert_near(OUT.X[0], 42, 0);
                assert_int_equal(OUT.inl[0], 7);
                assert_int_equal(ta.a.used, 0);
            }
        }
        tu_arena_close(&ta, 0);
    }
}

/* robust = 0 (the plain Hartley §6 stage) on clean data: reconstructs,
 * every observation trusted, the robust outputs zero */
static void test_not_robust_clean(void **state)
{
    mvg_reconstruct_options o;
    double d1, d1s;
    int k;
    (void)state;
    make_scene(&SC, 12, 1.0, 0.0, -1);
    d1s = optimum(&SC, -1);
    mvg_reconstruct_options_default(&o);
    assert_true(o.proj.robust != 0);        /* robust by default */
    o.proj.robust = 0;
    assert_ok(run(&SC.s.tracks, &o, &OUT));
    d1 = delta1(SC.s.m, OUT.X, SC.s.X, OUT.pok);
    print_message("robust = 0, clean, seed 12: Delta1 %.3e, Delta1* %.3e\n", d1, d1s);
    assert_le(d1, OPT_RATIO * d1s);
    for (k = 0; k < SC.s.n; k++) assert_int_equal(OUT.vok[k], 1);
    for (k = 0; k < SC.s.tracks.n_obs; k++) assert_int_equal(OUT.inl[k], 1);
    assert_int_equal(OUT.res.n_outliers, 0);
    assert_int_equal(OUT.rep.proj.n_outliers, 0);
    assert_true(OUT.rep.proj.noise_px == 0 && OUT.rep.proj.threshold_px == 0);
    assert_int_equal(OUT.rep.warnings & (MVG_RECON_W_OUTLIERS | MVG_RECON_W_FEW_INLIERS), 0);
}

/* ------------------------------------ 8. the factorization route */

/* recon.h: on the factorization route "outliers were removed as missing
 * data and the sequential stage-1 reconstruction used instead of
 * factorization" (report outliers_as_missing).  So on 10% mismatches:
 * MVG_OK, outliers_as_missing set, the outliers found, Delta1 near the
 * inlier-only optimum. */
static void test_factorization_mismatches(void **state)
{
    static const rb_case c[] = {{0.10, 1}, {0.10, 2}};
    (void)state;
    outliers_cases(MVG_RECON_METHOD_FACTORIZATION, c, 2);
}

/* the route fills the robust outputs (recon.h: obs_inlier, view_inliers,
 * n_outliers of the result; the report's counts): on clean noise-free
 * tracks every observation an inlier */
static void test_factorization_verdicts_clean(void **state)
{
    int k;
    (void)state;
    make_scene(&SC, 14, 0.0, 0.0, -1);
    assert_ok(run_method(&SC.s.tracks, MVG_RECON_METHOD_FACTORIZATION, &OUT));
    for (k = 0; k < SC.s.tracks.n_obs; k++) assert_int_equal(OUT.inl[k], 1);
    assert_int_equal(OUT.res.n_outliers, 0);
}

/* noise-free, 30% mismatches, by the factorization route: exact */
static void test_factorization_exact_30(void **state)
{
    (void)state;
    exact_cases(MVG_RECON_METHOD_FACTORIZATION);
}

/* an invalid inlier threshold is refused by this route too (it takes
 * o.proj, recon.h) */
static void test_factorization_bad_threshold(void **state)
{
    static const double badthr[3] = {-1.0, NAN, INFINITY};
    mvg_reconstruct_options o;
    tu_arena ta;
    int i;
    (void)state;
    make_scene(&SC, 11, 1.0, 0.0, -1);
    mvg_reconstruct_options_default(&o);
    o.method = MVG_RECON_METHOD_FACTORIZATION;
    tu_arena_open(&ta, mvg_reconstruct_method_workspace(&SC.s.tracks, &o));
    for (i = 0; i < 3; i++) {
        o.proj.inlier_threshold = (mvg_real)badthr[i];
        out_bind(&OUT);
        OUT.res.K[0] = 42;
        print_message("factorization, inlier_threshold %g: workspace %zu\n", badthr[i],
                      mvg_reconstruct_method_workspace(&SC.s.tracks, &o));
        assert_int_equal(mvg_reconstruct_method_workspace(&SC.s.tracks, &o), 0);
        assert_status(mvg_reconstruct(&SC.s.tracks, &o, &OUT.res, &OUT.rep, &ta.a), MVG_EINVAL);
        assert_near(OUT.res.K[0], 42, 0);
    }
    tu_arena_close(&ta, 0);
}

/* --------------------------------------------------- 9. workspace */

static rb_out SENT;

/* one byte short of the query and of the peak: MVG_ENOMEM, no result
 * written (recon.h: "nothing is written to outputs on MVG_ENOMEM"; the
 * pipeline's own note lets view_ok / point_ok change on a failure, so
 * those two are not compared) */
static void workspace(int method, double f)
{
    mvg_reconstruct_options o;
    size_t need, sizes[2];
    int i;
    make_scene(&SC, 13, 1.0, f, -1);
    mvg_reconstruct_options_default(&o);
    o.method = method;
    need = mvg_reconstruct_method_workspace(&SC.s.tracks, &o);
    assert_true(need > 0 && need != SIZE_MAX);
    if (method == MVG_RECON_METHOD_HARTLEY)
        assert_int_equal(need, mvg_reconstruct_workspace(&SC.s.tracks, &o));
    /* exactly the query: enough (run_raw() opens an arena of that size);
     * the verdicts are test_outliers_recovered's business */
    assert_ok(run_raw(&SC.s.tracks, &o, &OUT));
    assert_true(OUT.high <= need);
    sizes[0] = need - 1;
    sizes[1] = OUT.high - 1;
    for (i = 0; i < 2; i++) {
        tu_arena ta;
        memset(&SENT, 0x5C, sizeof SENT);
        out_bind(&SENT);
        memset(SENT.res.K, 0x5C, sizeof SENT.res.K);
        memset(SENT.res.K_sd, 0x5C, sizeof SENT.res.K_sd);
        memset(&SENT.res.rms, 0x5C, sizeof SENT.res.rms);
        memset(&SENT.res.noise_px, 0x5C, sizeof SENT.res.noise_px);
        memset(&SENT.res.threshold_px, 0x5C, sizeof SENT.res.threshold_px);
        memset(&SENT.res.n_outliers, 0x5C, sizeof SENT.res.n_outliers);
        memset(&SENT.res.ref_view, 0x5C, sizeof SENT.res.ref_view);
        OUT2 = SENT;                      /* the same sentinels */
        out_bind(&OUT2);
        memcpy(OUT2.res.K, SENT.res.K, sizeof OUT2.res.K);
        memcpy(OUT2.res.K_sd, SENT.res.K_sd, sizeof OUT2.res.K_sd);
        OUT2.res.rms = SENT.res.rms;
        OUT2.res.noise_px = SENT.res.noise_px;
        OUT2.res.threshold_px = SENT.res.threshold_px;
        OUT2.res.n_outliers = SENT.res.n_outliers;
        OUT2.res.ref_view = SENT.res.ref_view;
        tu_arena_open(&ta, sizes[i]);
        assert_status(mvg_reconstruct(&SC.s.tracks, &o, &OUT2.res, &OUT2.rep, &ta.a), MVG_ENOMEM);
        tu_arena_close(&ta, 0);
        assert_memory_equal(OUT2.res.K, SENT.res.K, sizeof SENT.res.K);
        assert_memory_equal(OUT2.res.K_sd, SENT.res.K_sd, sizeof SENT.res.K_sd);
        assert_memory_equal(&OUT2.res.rms, &SENT.res.rms, sizeof SENT.res.rms);
        assert_memory_equal(&OUT2.res.noise_px, &SENT.res.noise_px, sizeof SENT.res.noise_px);
        assert_memory_equal(&OUT2.res.threshold_px, &SENT.res.threshold_px, sizeof SENT.res.threshold_px);
        assert_int_equal(OUT2.res.n_outliers, SENT.res.n_outliers);
        assert_int_equal(OUT2.res.ref_view, SENT.res.ref_view);
        assert_memory_equal(OUT2.R, SENT.R, sizeof SENT.R);
        assert_memory_equal(OUT2.t, SENT.t, sizeof SENT.t);
        assert_memory_equal(OUT2.C, SENT.C, sizeof SENT.C);
        assert_memory_equal(OUT2.X, SENT.X, sizeof SENT.X);
        assert_memory_equal(OUT2.vr, SENT.vr, sizeof SENT.vr);
        assert_memory_equal(OUT2.inl, SENT.inl, sizeof SENT.inl);
        assert_memory_equal(OUT2.vin, SENT.vin, sizeof SENT.vin);
    }
}

static void test_workspace_hartley(void **state)
{
    (void)state;
    workspace(MVG_RECON_METHOD_HARTLEY, 0.10);
}

static void test_workspace_factorization(void **state)
{
    (void)state;
    workspace(MVG_RECON_METHOD_FACTORIZATION, 0.10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_outliers_recovered),
        cmocka_unit_test(test_exact_30),
        cmocka_unit_test(test_collinear_hartley),
        cmocka_unit_test(test_general_not_named),
        cmocka_unit_test(test_one_view_half_bad),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_other_seed),
        cmocka_unit_test(test_user_threshold),
        cmocka_unit_test(test_not_robust_clean),
        cmocka_unit_test(test_factorization_verdicts_clean),
        cmocka_unit_test(test_factorization_mismatches),
        cmocka_unit_test(test_factorization_exact_30),
        cmocka_unit_test(test_factorization_bad_threshold),
        cmocka_unit_test(test_workspace_hartley),
        cmocka_unit_test(test_workspace_factorization),
        /* failed on main 8afdc77 / 1067f91, fixed by 9dd1402 */
        cmocka_unit_test(test_noise_estimate),
        cmocka_unit_test(test_panning_hartley),
        cmocka_unit_test(test_panning_factorization),
        cmocka_unit_test(test_planar_hartley),
        cmocka_unit_test(test_planar_factorization),
        cmocka_unit_test(test_collinear_factorization),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_robust_scale.c - the robust pipeline on scenes above stage 1's
 * gross-error bound (src/recon/recon_projective.c, proj_gross_blind).
 *
 * Stage 1's final robust route tests the active observations for a gross
 * error (a standardized residual above 5 sigma) and runs a Cauchy pass
 * first when it finds one - but only while n exp(-5^2 / 2) <= 0.05 for n
 * active observations (PROJ_GROSS_ALARM), i.e. n <= 13,416.  Above that the
 * route is least squares, the re-test of every observation against the
 * threshold, and least squares on the inliers while the verdicts change.
 * This suite holds mvg_reconstruct (default options, the Hartley route) to
 * its robust behaviour on both sides of that bound:
 *   - 40 x 600 (24,000 observations, every view sees every point) with
 *     10% and 25% of the observations replaced by a uniform point of the
 *     view's image box;
 *   - 40 x 600 with 10% "near" mismatches, 9-12 sigma from the true image
 *     (a neighbouring feature): inside the resection's consensus test (4
 *     times the threshold, recon_robust.c RB_RESECT_MULT) so a view
 *     resected after the last whole bundle takes them in, and only the
 *     final re-test can tell them from the noise;
 *   - 40 x 600 with half of one view's observations mismatched (the case
 *     a Cauchy pass is for: a view whose least-squares fit is pulled);
 *   - below the bound whatever the verdicts (the whole input under it):
 *     30 x 400 (12,000 observations) with 10% near mismatches - more than
 *     20 views, so some are resected after the last whole bundle and
 *     their near mismatches are still active when the final route starts:
 *     the gross-error test fires and the Cauchy pass runs - and 20 x 400
 *     (8,000) with 25% uniform ones (every view re-tested after a local
 *     bundle: no gross error left, least squares).  (Which route each
 *     scene takes was seen with a temporary probe in proj_robust_final,
 *     not committed; the library reports no such flag.)
 * Asserted on the solution: MVG_OK; the side of the bound (the final
 * bundle's observation count, report.proj.n_obs_used); recall of the
 * mismatches displaced by more than 8 sigma and precision of the flags;
 * every view with < 40% mismatches kept; Delta1 within 1.5 of the
 * inlier-only optimum Delta1*; MVG_RECON_W_OUTLIERS; the result's verdicts
 * consistent with themselves.  Scenes and seeds were fixed before any run.
 *
 * The large scenes need megabytes of arena: skipped on the
 * microcontroller targets (as tests/test_ram_plan.c does). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/synth.h"
#include "mvg/recon.h"
#include "mvg/horn.h"
#include "support/geomtest.h"

/* The bound of proj_gross_blind, from its definition: n exp(-z^2 / 2) >
 * 0.05 at z = 5 (PROJ_GROSS_MULT 1 times 5 sigma): n > 13,415.9 */
#define GROSS_BOUND (0.05 / exp(-12.5))
/* A scene above the bound must be clearly above it: the final bundle's
 * count (n_obs_used, after the final re-test) may differ from the count
 * the rule saw before it by the verdicts that re-test changed - the
 * mismatches it found (they only lower the count after: the count before
 * was larger) and the clean observations it took back (at most the clean
 * observations out at that time, a few percent of the noise tail).  10%
 * above covers those; the scenes here are 30% or more above. */
#define ABOVE_MARGIN 1.10

/* Bounds (both precisions: float's rounding, ~1e-4 px on 1000-px
 * coordinates, is far below sigma = 1 px).  The same as tests/test_robust.c
 * (RECALL_MIN, PRECISION_MIN, OPT_RATIO) which holds the 15 x 50 scenes,
 * below the bound, to them: the rule's claim is that above it the
 * pipeline does as well, and with 10-32 times the observations per scene
 * the proportions are less noisy, not more.  RECALL_DISP is 8 sigma (the
 * brief's figure; test_robust.c uses 5): the threshold is 3.5 to 5 times
 * the noise estimate (recon.h gives both factors), a mismatch within it of
 * its true image is an inlier by right; one beyond 8 sigma is 3 sigma
 * clear of the highest threshold. */
#define RECALL_MIN 0.95
#define RECALL_DISP 8.0
#define PRECISION_MIN 0.90
#define OPT_RATIO 1.5
/* "near" mismatches: displaced 9-12 sigma from the true image: beyond
 * RECALL_DISP (each one counts in the recall) and beyond the threshold
 * (3.5 sigma, up to 5 where raised) by more than the noise, but within
 * the resection's 4 x threshold (~14 sigma) */
#define NEAR_MIN 9.0
#define NEAR_MAX 12.0

enum { MM_UNIFORM, MM_NEAR, MM_HALF_VIEW };

typedef struct sc_scene {
    int n, m, no;
    double sigma;
    mvg_real K[9];
    mvg_real *R, *t, *X;         /* truth (synth's world frame)              */
    mvg_obs *obs, *clean;        /* input; before mismatching                */
    unsigned char *bad;          /* 1 = a mismatch                           */
    double *disp;                /* distance of obs from its true image, px  */
    mvg_tracks tracks;
} sc_scene;

typedef struct sc_out {
    mvg_real *R, *t, *C, *X, *vr;
    unsigned char *vok, *pok, *inl;
    int *vin;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_status st;
} sc_out;

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size);
    assert_non_null(p);
    return p;
}

/* the noise-free image of point j in view i */
static void true_image(const sc_scene *s, int i, int j, double *u, double *v)
{
    const mvg_real *R = s->R + 9 * i, *t = s->t + 3 * i, *X = s->X + 3 * j, *K = s->K;
    double c[3];
    int r;
    for (r = 0; r < 3; r++)
        c[r] = (double)R[3 * r] * X[0] + (double)R[3 * r + 1] * X[1] + (double)R[3 * r + 2] * X[2] +
               (double)t[r];
    *u = ((double)K[0] * c[0] + (double)K[1] * c[1] + (double)K[2] * c[2]) / c[2];
    *v = ((double)K[4] * c[1] + (double)K[5] * c[2]) / c[2];
}

/* A Table-2 scene (mvg_synth_options_table2) of n views x m points, sigma
 * px, scene seed `seed`.  Mismatches from a generator seeded apart:
 *   MM_UNIFORM: a fraction f of the observations replaced by a uniform
 *               point of the view's image box (the bounding box of its
 *               clean observations; tools/bench_robust.c's kind);
 *   MM_NEAR:    a fraction f moved to NEAR_MIN..NEAR_MAX sigma (uniform)
 *               from the true image in a uniform direction;
 *   MM_HALF_VIEW: view `view` has every even-numbered track replaced by a
 *               uniform point of its box (exactly half), the rest clean. */
static void make_scene(sc_scene *s, int n, int m, uint64_t seed, double sigma, int kind, double f,
                       int view)
{
    mvg_synth_options so;
    mvg_synth_scene ss;
    mvg_rng rng, rm;
    int k, v;
    memset(s, 0, sizeof *s);
    s->n = n;
    s->m = m;
    s->no = n * m;
    s->sigma = sigma;
    s->R = xcalloc(9 * (size_t)n, sizeof(mvg_real));
    s->t = xcalloc(3 * (size_t)n, sizeof(mvg_real));
    s->X = xcalloc(3 * (size_t)m, sizeof(mvg_real));
    s->obs = xcalloc((size_t)s->no, sizeof(mvg_obs));
    s->clean = xcalloc((size_t)s->no, sizeof(mvg_obs));
    s->bad = xcalloc((size_t)s->no, 1);
    s->disp = xcalloc((size_t)s->no, sizeof(double));
    mvg_synth_options_table2(&so);
    so.n_views = n;
    so.n_points = m;
    so.sigma = (mvg_real)sigma;
    memset(&ss, 0, sizeof ss);
    ss.R = s->R;
    ss.t = s->t;
    ss.X = s->X;
    ss.obs = s->obs;
    mvg_rng_seed(&rng, seed);
    assert_ok(mvg_synth_generate(&so, &rng, &ss));
    memcpy(s->K, ss.K, sizeof s->K);
    s->tracks = ss.tracks;
    assert_int_equal(s->tracks.n_obs, s->no);
    memcpy(s->clean, s->obs, (size_t)s->no * sizeof(mvg_obs));
    mvg_rng_seed(&rm, seed ^ 0x9e3779b97f4a7c15ull);
    for (v = 0; v < n; v++) {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (k = 0; k < s->no; k++) {
            const mvg_obs *o = &s->obs[k];
            if (o->view != v) continue;
            if (o->x < x0) x0 = o->x;
            if (o->x > x1) x1 = o->x;
            if (o->y < y0) y0 = o->y;
            if (o->y > y1) y1 = o->y;
        }
        for (k = 0; k < s->no; k++) {
            mvg_obs *o = &s->obs[k];
            double d, a, b;
            if (o->view != v) continue;
            d = (double)mvg_rng_uniform(&rm);
            a = (double)mvg_rng_uniform(&rm);
            b = (double)mvg_rng_uniform(&rm);
            s->bad[k] = kind == MM_HALF_VIEW ? (v == view && o->track % 2 == 0) : d < f;
            if (!s->bad[k]) continue;
            if (kind == MM_NEAR) {
                double u0, v0, r = sigma * (NEAR_MIN + (NEAR_MAX - NEAR_MIN) * a);
                double th = 6.283185307179586 * b;
                true_image(s, o->view, o->track, &u0, &v0);
                o->x = (mvg_real)(u0 + r * cos(th));
                o->y = (mvg_real)(v0 + r * sin(th));
            } else {
                o->x = (mvg_real)(x0 + (x1 - x0) * a);
                o->y = (mvg_real)(y0 + (y1 - y0) * b);
            }
        }
    }
    for (k = 0; k < s->no; k++) {
        double u, w;
        true_image(s, s->obs[k].view, s->obs[k].track, &u, &w);
        s->disp[k] = hypot((double)s->obs[k].x - u, (double)s->obs[k].y - w);
    }
}

static void free_scene(sc_scene *s)
{
    free(s->R);
    free(s->t);
    free(s->X);
    free(s->obs);
    free(s->clean);
    free(s->bad);
    free(s->disp);
    memset(s, 0, sizeof *s);
}

/* Delta_1 of Hartley §11: RMS 3-D error of the estimated points (ok)
 * after the best similarity (Horn), units of the unit ball's radius */
static double delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok)
{
    mvg_real *A = xcalloc(3 * (size_t)m, sizeof(mvg_real)), *B = xcalloc(3 * (size_t)m, sizeof(mvg_real));
    double d = tu_delta1(m, Xe, Xt, ok, A, B);
    free(A);
    free(B);
    assert_true(d >= 0);
    return d;
}

/* Delta1*: the inlier-only maximum-likelihood optimum - the stage-6 bundle
 * (mvg_recon_euclidean_ba) started from the truth, moved to view 0's frame
 * (view 0 = (I | 0), as the pipeline returns it), on the clean
 * observations (those of view skip_view >= 0 left out too); its Delta1
 * (against the truth in the world frame: Delta1 takes out a similarity) */
static double optimum(const sc_scene *s, int skip_view)
{
    const mvg_real *R0 = s->R, *t0 = s->t;
    mvg_real *R = xcalloc(9 * (size_t)s->n, sizeof(mvg_real)), *t = xcalloc(3 * (size_t)s->n, sizeof(mvg_real));
    mvg_real *X = xcalloc(3 * (size_t)s->m, sizeof(mvg_real));
    unsigned char *vok = xcalloc((size_t)s->n, 1), *pok = xcalloc((size_t)s->m, 1);
    mvg_obs *ob = xcalloc((size_t)s->no, sizeof(mvg_obs));
    mvg_tracks tc;
    mvg_euclidean e;
    mvg_recon_ebundle_options eo;
    mvg_recon_ebundle_report er;
    tu_arena ta;
    double d;
    int i, j, k, l, n = 0;
    for (k = 0; k < s->no; k++)
        if (!s->bad[k] && s->clean[k].view != skip_view) ob[n++] = s->clean[k];
    tc = s->tracks;
    tc.obs = ob;
    tc.n_obs = n;
    /* X' = R0 X + t0, R'_i = R_i R0^T, t'_i = t_i - R'_i t0 */
    for (j = 0; j < s->m; j++) {
        pok[j] = 1;
        for (k = 0; k < 3; k++)
            X[3 * j + k] = R0[3 * k] * s->X[3 * j] + R0[3 * k + 1] * s->X[3 * j + 1] +
                           R0[3 * k + 2] * s->X[3 * j + 2] + t0[k];
    }
    for (i = 0; i < s->n; i++) {
        vok[i] = i != skip_view;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                mvg_real a = 0;
                for (l = 0; l < 3; l++) a += s->R[9 * i + 3 * j + l] * R0[3 * k + l];
                R[9 * i + 3 * j + k] = a;
            }
        for (k = 0; k < 3; k++)
            t[3 * i + k] = s->t[3 * i + k] - (R[9 * i + 3 * k] * t0[0] + R[9 * i + 3 * k + 1] * t0[1] +
                                              R[9 * i + 3 * k + 2] * t0[2]);
    }
    for (k = 0; k < 9; k++) R[k] = (k % 4 == 0) ? 1 : 0;
    for (k = 0; k < 3; k++) t[k] = 0;
    memset(&e, 0, sizeof e);
    e.n_views = s->n;
    e.n_points = s->m;
    memcpy(e.K, s->K, sizeof e.K);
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
    d = delta1(s->m, X, s->X, pok);
    free(R);
    free(t);
    free(X);
    free(vok);
    free(pok);
    free(ob);
    return d;
}

static void out_open(sc_out *p, const sc_scene *s)
{
    memset(p, 0, sizeof *p);
    p->R = xcalloc(9 * (size_t)s->n, sizeof(mvg_real));
    p->t = xcalloc(3 * (size_t)s->n, sizeof(mvg_real));
    p->C = xcalloc(3 * (size_t)s->n, sizeof(mvg_real));
    p->X = xcalloc(3 * (size_t)s->m, sizeof(mvg_real));
    p->vr = xcalloc((size_t)s->n, sizeof(mvg_real));
    p->vok = xcalloc((size_t)s->n, 1);
    p->pok = xcalloc((size_t)s->m, 1);
    p->inl = xcalloc((size_t)s->no, 1);
    p->vin = xcalloc((size_t)s->n, sizeof(int));
    /* sentinels: nothing left unwritten reads as a verdict */
    memset(p->inl, 0x5C, (size_t)s->no);
    memset(p->vok, 0x5C, (size_t)s->n);
    memset(p->pok, 0x5C, (size_t)s->m);
    p->res.R = p->R;
    p->res.t = p->t;
    p->res.C = p->C;
    p->res.X = p->X;
    p->res.view_rms = p->vr;
    p->res.view_ok = p->vok;
    p->res.point_ok = p->pok;
    p->res.obs_inlier = p->inl;
    p->res.view_inliers = p->vin;
}

static void out_close(sc_out *p)
{
    free(p->R);
    free(p->t);
    free(p->C);
    free(p->X);
    free(p->vr);
    free(p->vok);
    free(p->pok);
    free(p->inl);
    free(p->vin);
    memset(p, 0, sizeof *p);
}

/* mvg_reconstruct, default options, in an arena of `bytes` (0: exactly
 * the workspace query; canaries checked, the arena given back); *high
 * (if not NULL) = the arena's high-water mark */
static mvg_status run_in(const sc_scene *s, sc_out *p, size_t bytes, size_t *high)
{
    mvg_reconstruct_options o;
    tu_arena ta;
    size_t need;
    mvg_reconstruct_options_default(&o);
    need = mvg_reconstruct_method_workspace(&s->tracks, &o);
    assert_true(need > 0 && need != SIZE_MAX);
    tu_arena_open(&ta, bytes ? bytes : need);
    p->st = mvg_reconstruct(&s->tracks, &o, &p->res, &p->rep, &ta.a);
    if (high) *high = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);
    return p->st;
}

static mvg_status run(const sc_scene *s, sc_out *p)
{
    return run_in(s, p, 0, NULL);
}

/* the verdicts agree with themselves (recon.h: obs_inlier 0 for a view or
 * point not estimated; n_outliers the outliers of estimated views and
 * points; view_inliers per view; MVG_RECON_W_OUTLIERS iff outliers) and
 * no inlier has its point behind its camera.  Returns violations. */
static int check_consistent(const sc_scene *s, const sc_out *p, const char *what)
{
    int *vin = xcalloc((size_t)s->n, sizeof(int));
    int k, n_out = 0, bad = 0, behind = 0;
    for (k = 0; k < s->no; k++) {
        const mvg_obs *o = &s->obs[k];
        if (p->inl[k] > 1) {
            bad++;
            continue;
        }
        if (!(p->vok[o->view] && p->pok[o->track])) {
            bad += p->inl[k] != 0;
            continue;
        }
        if (p->inl[k]) {
            const mvg_real *R = p->R + 9 * o->view, *tt = p->t + 3 * o->view, *X = p->X + 3 * o->track;
            double z = (double)R[6] * X[0] + (double)R[7] * X[1] + (double)R[8] * X[2] + (double)tt[2];
            behind += !(z > 0);
            vin[o->view]++;
        } else {
            n_out++;
        }
    }
    for (k = 0; k < s->n; k++) bad += p->vin[k] != vin[k];
    bad += p->res.n_outliers != n_out || p->rep.n_outliers != n_out;
    bad += !!(p->rep.warnings & MVG_RECON_W_OUTLIERS) != (n_out > 0);
    if (bad || behind)
        print_message("FAIL %s: verdicts inconsistent (%d) or inliers behind their camera (%d)\n",
                      what, bad, behind);
    free(vin);
    return bad + behind;
}

typedef tu_outlier_score sc_score;

/* outlier precision and recall of obs_inlier against the known
 * mismatches, over the views other than skip_view (-1: all).  Flagged =
 * obs_inlier 0 (includes a view or track not estimated).  Recall counts
 * the mismatches displaced by more than min_disp px; precision counts
 * every flagged mismatch as right. */
static sc_score score(const sc_scene *s, const sc_out *p, double min_disp, int skip_view)
{
    return tu_outlier_score_of(s->no, s->obs, p->inl, s->bad, s->disp, min_disp, skip_view);
}

enum { SIDE_BELOW, SIDE_ABOVE };

typedef struct sc_case {
    int n, m, kind;
    double f;
    uint64_t seed;
    int side;                   /* the side of GROSS_BOUND the scene is for */
} sc_case;

#define HALF_VIEW 5

/* One scene: every check, each violation printed with the scene's
 * reproducer; returns the number of violations */
static int scene_case(const sc_case *c)
{
    static const char *const kname[3] = {"uniform", "near", "half of one view"};
    sc_scene S;
    sc_out P;
    char what[128];
    double d1, d1s;
    sc_score q;
    int bad = 0, v, k, skip = -1;
    make_scene(&S, c->n, c->m, c->seed, 1.0, c->kind, c->f, HALF_VIEW);
    snprintf(what, sizeof what, "%d x %d, %s mismatches %.0f%%, seed %d", c->n, c->m, kname[c->kind],
             c->kind == MM_HALF_VIEW ? 50.0 : 100 * c->f, (int)c->seed);
    out_open(&P, &S);
    if (run(&S, &P) != MVG_OK) {
        print_message("FAIL %s: %s (stage %d, warnings 0x%x)\n", what, mvg_status_name(P.st),
                      P.rep.stage, P.rep.warnings);
        out_close(&P);
        free_scene(&S);
        return 1;
    }
    bad += check_consistent(&S, &P, what);

    /* the side of the bound: below - the whole input under it, so every
     * count the rule can see is; above - the final bundle's count above it
     * by ABOVE_MARGIN */
    if (c->side == SIDE_BELOW && !((double)S.no < GROSS_BOUND)) {
        print_message("FAIL %s: %d observations, not below the bound %.1f\n", what, S.no, GROSS_BOUND);
        bad++;
    }
    if (c->side == SIDE_ABOVE && !((double)P.rep.proj.n_obs_used >= ABOVE_MARGIN * GROSS_BOUND)) {
        print_message("FAIL %s: stage 1's final bundle on %d observations, not above %.2f x the "
                      "bound %.1f\n", what, P.rep.proj.n_obs_used, ABOVE_MARGIN, GROSS_BOUND);
        bad++;
    }

    /* the half-mismatched view sits at recon.h's boundary ("added only
     * when more than min_inlier_ratio (0.5) of its observations agree"):
     * its clean half plus any mismatch that lands within the resection's
     * tolerance of its true image.  Either outcome is the documented one,
     * and each is checked: kept - its verdicts scored with the rest and
     * the optimum with its clean observations; left out - named in the
     * report (MVG_RECON_W_FEW_INLIERS, few_inlier_view) and the optimum
     * without it */
    if (c->kind == MM_HALF_VIEW && !P.vok[HALF_VIEW]) {
        skip = HALF_VIEW;
        if (!(P.rep.warnings & MVG_RECON_W_FEW_INLIERS) || P.rep.proj.few_inlier_view != HALF_VIEW ||
            P.rep.proj.n_views_few_inliers != 1) {
            print_message("FAIL %s: view %d left out without being named (warnings 0x%x, "
                          "few-inlier view %d of %d)\n", what, HALF_VIEW, P.rep.warnings,
                          P.rep.proj.few_inlier_view, P.rep.proj.n_views_few_inliers);
            bad++;
        }
    }
    d1s = optimum(&S, skip);
    d1 = delta1(S.m, P.X, S.X, P.pok);
    q = score(&S, &P, RECALL_DISP * S.sigma, skip);
    print_message("%s: %s side, stage-1 final bundle on %d of %d observations (bound %.0f), views %d, "
                  "half view %s, Delta1 %.4e, Delta1* %.4e (ratio %.3f), mismatches %d, flagged right %d "
                  "wrong %d, far (> %.0f sigma) missed %d of %d, precision %.4f recall %.4f, "
                  "noise %.3f px, threshold %.3f px, warnings 0x%x\n", what,
                  c->side == SIDE_ABOVE ? "above" : "below", P.rep.proj.n_obs_used, S.no, GROSS_BOUND,
                  P.rep.proj.n_views_ok, c->kind != MM_HALF_VIEW ? "-" : P.vok[HALF_VIEW] ? "kept" : "left out",
                  d1, d1s, d1 / d1s, q.n_bad, q.tp, q.fp, RECALL_DISP, q.far_missed, q.n_far, q.precision,
                  q.recall, (double)P.res.noise_px, (double)P.res.threshold_px, P.rep.warnings);

    /* views with fewer than 40% mismatches kept: their majority is
     * consistent (min_inlier_ratio 0.5) */
    for (v = 0; v < S.n; v++) {
        int nb = 0, no = 0;
        for (k = 0; k < S.no; k++)
            if (S.obs[k].view == v) {
                no++;
                nb += S.bad[k];
            }
        if (10 * nb < 4 * no && !P.vok[v]) {
            print_message("FAIL %s: view %d (%d of %d mismatched) left out\n", what, v, nb, no);
            bad++;
        }
    }
    /* every point is seen by every view, most of them clean: all kept */
    for (k = 0; k < S.m; k++)
        if (!P.pok[k]) {
            print_message("FAIL %s: point %d left out\n", what, k);
            bad++;
            break;
        }
    bad += tu_outlier_check(what, &q, d1, d1s, RECALL_MIN, PRECISION_MIN, OPT_RATIO);
    if (!(P.rep.warnings & MVG_RECON_W_OUTLIERS)) {
        print_message("FAIL %s: no MVG_RECON_W_OUTLIERS\n", what);
        bad++;
    }
    out_close(&P);
    free_scene(&S);
    return bad;
}

static void cases(const sc_case *c, int n)
{
    int i, bad = 0;
    for (i = 0; i < n; i++) bad += scene_case(&c[i]);
    assert_int_equal(bad, 0);
}

/* above the bound, uniform mismatches: 10% and 25% of 24,000 (the final
 * bundle's count ~21,600 and ~18,000: 1.6 and 1.3 times the bound) */
static void test_above_uniform(void **state)
{
    static const sc_case c[2] = {
        {40, 600, MM_UNIFORM, 0.10, 1, SIDE_ABOVE},
        {40, 600, MM_UNIFORM, 0.25, 2, SIDE_ABOVE},
    };
    (void)state;
#if defined(__arm__)
    skip();
#endif
    cases(c, 2);
}

/* above the bound, 10% near mismatches: those of the views resected after
 * the last whole bundle pass the resection's test and only the final
 * re-test finds them */
static void test_above_near(void **state)
{
    static const sc_case c[1] = {{40, 600, MM_NEAR, 0.10, 3, SIDE_ABOVE}};
    (void)state;
#if defined(__arm__)
    skip();
#endif
    cases(c, 1);
}

/* above the bound, half of view 5 mismatched, the other 39 views clean */
static void test_above_half_view(void **state)
{
    static const sc_case c[1] = {{40, 600, MM_HALF_VIEW, 0, 4, SIDE_ABOVE}};
    (void)state;
#if defined(__arm__)
    skip();
#endif
    cases(c, 1);
}

/* below the bound (12,000 and 8,000 observations): the gross-error test
 * runs (and on the first scene finds the near mismatches of the views
 * resected after the last whole bundle: the Cauchy pass), held to the
 * same bounds */
static void test_below(void **state)
{
    static const sc_case c[2] = {
        {30, 400, MM_NEAR, 0.10, 5, SIDE_BELOW},
        {20, 400, MM_UNIFORM, 0.25, 6, SIDE_BELOW},
    };
    (void)state;
#if defined(__arm__)
    skip();
#endif
    cases(c, 2);
}

/* The workspace query at this size (it grows with the scene): exactly the
 * query is enough and the peak within it; one byte short of the query and
 * of the peak is MVG_ENOMEM with no result written (recon.h: "nothing is
 * written to outputs on MVG_EINVAL or MVG_ENOMEM"; as tests/test_robust.c
 * notes, the pipeline lets view_ok / point_ok change on a failure, so
 * those two are not compared) */
static void same_bytes(const void *a, const void *b, size_t n, const char *what, int *bad)
{
    if (memcmp(a, b, n)) {
        print_message("FAIL one byte short: %s written\n", what);
        ++*bad;
    }
}

static void test_workspace_short(void **state)
{
    mvg_reconstruct_options o;
    sc_scene S;
    sc_out P, Q;
    size_t need, high = 0, sizes[2];
    int i, bad = 0;
    (void)state;
#if defined(__arm__)
    skip();
#endif
    make_scene(&S, 40, 600, 1, 1.0, MM_UNIFORM, 0.10, -1);
    mvg_reconstruct_options_default(&o);
    need = mvg_reconstruct_method_workspace(&S.tracks, &o);
    out_open(&P, &S);
    assert_ok(run_in(&S, &P, need, &high));
    print_message("40 x 600, 10%% uniform: workspace query %zu bytes, peak %zu\n", need, high);
    assert_true(high > 0 && high <= need);
    out_close(&P);
    sizes[0] = need - 1;
    sizes[1] = high - 1;
    for (i = 0; i < 2; i++) {
        out_open(&P, &S);
        out_open(&Q, &S);
        /* the same sentinels in both: Q is never run */
        memset(P.R, 0x5C, 9 * (size_t)S.n * sizeof(mvg_real));
        memset(P.t, 0x5C, 3 * (size_t)S.n * sizeof(mvg_real));
        memset(P.C, 0x5C, 3 * (size_t)S.n * sizeof(mvg_real));
        memset(P.X, 0x5C, 3 * (size_t)S.m * sizeof(mvg_real));
        memset(P.vr, 0x5C, (size_t)S.n * sizeof(mvg_real));
        memset(P.vin, 0x5C, (size_t)S.n * sizeof(int));
        memset(P.res.K, 0x5C, sizeof P.res.K);
        memset(&P.res.rms, 0x5C, sizeof P.res.rms);
        memset(&P.res.noise_px, 0x5C, sizeof P.res.noise_px);
        memset(&P.res.threshold_px, 0x5C, sizeof P.res.threshold_px);
        memset(&P.res.n_outliers, 0x5C, sizeof P.res.n_outliers);
        memcpy(Q.R, P.R, 9 * (size_t)S.n * sizeof(mvg_real));
        memcpy(Q.t, P.t, 3 * (size_t)S.n * sizeof(mvg_real));
        memcpy(Q.C, P.C, 3 * (size_t)S.n * sizeof(mvg_real));
        memcpy(Q.X, P.X, 3 * (size_t)S.m * sizeof(mvg_real));
        memcpy(Q.vr, P.vr, (size_t)S.n * sizeof(mvg_real));
        memcpy(Q.vin, P.vin, (size_t)S.n * sizeof(int));
        memcpy(Q.res.K, P.res.K, sizeof P.res.K);
        Q.res.rms = P.res.rms;
        Q.res.noise_px = P.res.noise_px;
        Q.res.threshold_px = P.res.threshold_px;
        Q.res.n_outliers = P.res.n_outliers;
        if (run_in(&S, &P, sizes[i], NULL) != MVG_ENOMEM) {
            print_message("FAIL %zu bytes (%s - 1): %s, not MVG_ENOMEM\n", sizes[i], i ? "peak" : "query",
                          mvg_status_name(P.st));
            bad++;
        }
        same_bytes(P.R, Q.R, 9 * (size_t)S.n * sizeof(mvg_real), "R", &bad);
        same_bytes(P.t, Q.t, 3 * (size_t)S.n * sizeof(mvg_real), "t", &bad);
        same_bytes(P.C, Q.C, 3 * (size_t)S.n * sizeof(mvg_real), "C", &bad);
        same_bytes(P.X, Q.X, 3 * (size_t)S.m * sizeof(mvg_real), "X", &bad);
        same_bytes(P.vr, Q.vr, (size_t)S.n * sizeof(mvg_real), "view_rms", &bad);
        same_bytes(P.vin, Q.vin, (size_t)S.n * sizeof(int), "view_inliers", &bad);
        same_bytes(P.inl, Q.inl, (size_t)S.no, "obs_inlier", &bad);
        same_bytes(P.res.K, Q.res.K, sizeof P.res.K, "K", &bad);
        same_bytes(&P.res.rms, &Q.res.rms, sizeof P.res.rms, "rms", &bad);
        same_bytes(&P.res.noise_px, &Q.res.noise_px, sizeof P.res.noise_px, "noise_px", &bad);
        same_bytes(&P.res.threshold_px, &Q.res.threshold_px, sizeof P.res.threshold_px, "threshold_px", &bad);
        same_bytes(&P.res.n_outliers, &Q.res.n_outliers, sizeof P.res.n_outliers, "n_outliers", &bad);
        out_close(&P);
        out_close(&Q);
    }
    free_scene(&S);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_above_uniform),
        cmocka_unit_test(test_above_near),
        cmocka_unit_test(test_above_half_view),
        cmocka_unit_test(test_below),
        cmocka_unit_test(test_workspace_short),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

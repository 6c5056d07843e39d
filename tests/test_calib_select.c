/* tests/test_calib_select.c - the calibration model's choice (issue 21,
 * include/mvg/recon.h "the calibration model chosen"): a scene whose
 * rotations share one axis picks a reduced model and recovers its K; a
 * general scene keeps the full K as determined; a reduced model the data
 * contradict is rejected by its chi^2 against the richest plausible
 * model, not against a richer model whose bundle ends at an implausible K
 * (that one falls back); no plausible model (aspect 3) returns the full
 * fit, flagged; the plausibility figures; the Oxford
 * house (when $MVG_DATA has it) ends at a plausible, converged model;
 * forced models and the held principal point; bad options; the words of a
 * weak direction and of the verdicts. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/rotation.h"
#include "support/oxford.h"
#include "../src/recon/recon_internal.h"

#define AX_N 6
#define IS_FLOAT (sizeof(mvg_real) == 4)
#define AX_M 60

static rs_scene S;

/* chi^2 upper 1% points, 1..5 degrees of freedom (A&S Table 26.8) */
static double mvg__test_chi2(int d)
{
    static const double q[5] = {6.635, 9.210, 11.345, 13.277, 15.086};
    return d >= 1 && d <= 5 ? q[d - 1] : 0;
}

typedef struct ax_scene {
    mvg_real K[9];
    mvg_real X[3 * AX_M];
    mvg_obs obs[AX_N * AX_M];
    mvg_tracks tracks;
} ax_scene;

static ax_scene A;

/* A camera K = [f s pu; 0 f pv; 0 0 1] 4 units from an object (points in
 * the unit ball) that turns about one tilted axis through its centre by
 * -30 .. 30 degrees over AX_N views (an arc, not a full turntable): every
 * relative rotation is about that one axis (Hartley §11.3's critical
 * case for K).  Images x ~ K (Rot_i X + (0, 0, 4)), Gaussian noise sigma. */
static void ax_make_turn(mvg_real f, mvg_real skew, mvg_real sigma, uint64_t seed, mvg_real ang0,
                         mvg_real dang);
static void ax_make(mvg_real f, mvg_real skew, mvg_real sigma, uint64_t seed)
{
    ax_make_turn(f, skew, sigma, seed, MVG_R(-30.0), MVG_R(12.0));
}

/* the general form: the axis (unnormalized) and the principal point given */
static void ax_make_gen(mvg_real f, mvg_real skew, mvg_real pu, mvg_real pv, const mvg_real axis[3],
                        mvg_real sigma, uint64_t seed, mvg_real ang0, mvg_real dang);

/* the same with view i at ang0 + i dang degrees about the axis */
static void ax_make_turn(mvg_real f, mvg_real skew, mvg_real sigma, uint64_t seed, mvg_real ang0,
                         mvg_real dang)
{
    static const mvg_real axis[3] = {MVG_R(0.25), MVG_R(1.0), MVG_R(0.45)};
    ax_make_gen(f, skew, MVG_R(330.0), MVG_R(250.0), axis, sigma, seed, ang0, dang);
}

static void ax_make_gen(mvg_real f, mvg_real skew, mvg_real pu, mvg_real pv, const mvg_real axis[3],
                        mvg_real sigma, uint64_t seed, mvg_real ang0, mvg_real dang)
{
    mvg_rng rng;
    mvg_real ax[3], nn;
    int i, j, k;
    mvg_rng_seed(&rng, seed);
    nn = MVG_M(sqrt)(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    for (k = 0; k < 3; k++) ax[k] = axis[k] / nn;
    memset(A.K, 0, sizeof A.K);
    A.K[0] = f; A.K[1] = skew; A.K[2] = pu;
    A.K[4] = f; A.K[5] = pv; A.K[8] = 1;
    for (j = 0; j < AX_M; j++) {
        mvg_real p[3], r2;
        do {
            for (k = 0; k < 3; k++) p[k] = mvg_rng_range(&rng, MVG_R(-1.0), MVG_R(1.0));
            r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        } while (r2 > 1);
        for (k = 0; k < 3; k++) A.X[3 * j + k] = p[k];
    }
    for (i = 0; i < AX_N; i++) {
        mvg_real w[3], R[9], ang = (ang0 + dang * (mvg_real)i) * MVG_PI / 180;
        for (k = 0; k < 3; k++) w[k] = ang * ax[k];
        assert_ok(mvg_rot_rodrigues(w, R));
        for (j = 0; j < AX_M; j++) {
            const mvg_real *X = A.X + 3 * j;
            mvg_real c[3];
            mvg_obs *o = &A.obs[i * AX_M + j];
            for (k = 0; k < 3; k++) c[k] = R[3 * k] * X[0] + R[3 * k + 1] * X[1] + R[3 * k + 2] * X[2];
            c[2] += 4;
            o->view = i;
            o->track = j;
            o->x = (A.K[0] * c[0] + A.K[1] * c[1] + A.K[2] * c[2]) / c[2] + sigma * mvg_rng_gauss(&rng);
            o->y = (A.K[4] * c[1] + A.K[5] * c[2]) / c[2] + sigma * mvg_rng_gauss(&rng);
        }
    }
    memset(&A.tracks, 0, sizeof A.tracks);
    A.tracks.n_views = AX_N;
    A.tracks.n_tracks = AX_M;
    A.tracks.n_obs = AX_N * AX_M;
    A.tracks.obs = A.obs;
}

typedef struct run_out {
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * AX_M];
    unsigned char vok[RS_MAXV], pok[AX_M];
} run_out;

static run_out OUT;

static mvg_status run(const mvg_tracks *t, const mvg_reconstruct_options *o)
{
    tu_arena ta;
    mvg_status st;
    memset(&OUT, 0, sizeof OUT);
    OUT.res.R = OUT.R;
    OUT.res.t = OUT.t;
    OUT.res.X = OUT.X;
    OUT.res.view_ok = OUT.vok;
    OUT.res.point_ok = OUT.pok;
    tu_arena_open(&ta, mvg_reconstruct_workspace(t, o));
    st = mvg_reconstruct_uncalibrated(t, o, &OUT.res, &OUT.rep, &ta.a);
    tu_arena_close(&ta, 0);
    return st;
}

static void print_calib(const char *what)
{
    int m;
    print_message("%s: model %s (reason %d), K k_u %.2f s %.2f p_u %.2f k_v %.2f p_v %.2f, rms %.3f\n",
                  what, mvg_recon_calib_model_name(OUT.rep.calib_model), OUT.rep.calib_reason,
                  (double)OUT.res.K[0], (double)OUT.res.K[1], (double)OUT.res.K[2],
                  (double)OUT.res.K[4], (double)OUT.res.K[5], (double)OUT.res.rms);
    for (m = 0; m < MVG_RECON_CALIB_MODELS; m++) {
        const mvg_recon_calib_figures *f = &OUT.rep.calib[m];
        if (!f->tried) continue;
        print_message("  %s: cost %.4g chi2 %.3g (limit %.3g, against %d) rel sd %.3g min eig %.3g "
                      "determined %d: %s; %s, %s (aspect %.3g, field %.1f)\n",
                      mvg_recon_calib_model_name(f->flags), (double)f->cost, (double)f->chi2,
                      (double)f->chi2_limit, f->chi2_ref, (double)f->k_rel_sd_max,
                      (double)f->k_corr_min_eig, f->determined, mvg_recon_k_weak_text(f->k_weak_dir),
                      mvg_recon_calib_verdict_text(f->verdict),
                      mvg_recon_calib_implausible_text(f->implausible), (double)f->aspect,
                      (double)f->field_deg);
    }
}

/* rotations about one axis, zero skew and square pixels: the full K is
 * not determined (its figures say so), a reduced model is chosen, and it
 * holds the true K within its noise */
static void test_common_axis_reduced(void **state)
{
    mvg_reconstruct_options o;
    const mvg_recon_calib_figures *f0 = &OUT.rep.calib[0];
    int m;
    (void)state;
    ax_make(MVG_R(800.0), 0, MVG_R(0.3), 7);
    mvg_reconstruct_options_default(&o);
    assert_ok(run(&A.tracks, &o));
    print_calib("common axis");
    assert_true(OUT.rep.warnings & MVG_RECON_W_COMMON_AXIS);
    assert_int_equal(f0->tried, 1);
    assert_int_equal(f0->flags, 0);
    assert_int_equal(f0->determined, 0);
    assert_true(OUT.rep.calib_model & MVG_RECON_ZERO_SKEW);
    assert_true(OUT.rep.calib_index >= 1);
    m = OUT.rep.calib_index;
    assert_int_equal(OUT.rep.calib[m].flags, OUT.rep.calib_model);
    assert_true(OUT.rep.calib[m].chi2 <= OUT.rep.calib[m].chi2_limit);
    assert_true(OUT.rep.calib_reason == MVG_RECON_CALIB_DETERMINED ||
                OUT.rep.calib_reason == MVG_RECON_CALIB_REJECTED ||
                OUT.rep.calib_reason == MVG_RECON_CALIB_LAST);
    assert_true(OUT.res.K[1] == 0);
    /* the chosen K within 3 of its standard deviations (and 5%) of the truth */
    {
        static const int kidx[5] = {0, 1, 2, 4, 5};
        int k;
        for (k = 0; k < 5; k++) {
            double e = fabs((double)OUT.res.K[kidx[k]] - (double)A.K[kidx[k]]);
            if (OUT.res.K_sd[k] == 0) continue;           /* held by the model */
            assert_true(e <= 3 * (double)OUT.res.K_sd[k] + 1e-6 * 800);
            assert_true(e <= 0.05 * 800);
        }
    }
}

/* Rotations about one axis near the image's vertical (as the Oxford
 * house's, Hartley §11.3): the principal point's v coordinate trades off
 * against the focal length and the rotations, its u coordinate does not.
 * The true point (380, 250) is 60 px right of the frame's centre (319.5,
 * 239.5) and 10 px below: the ladder holds only the weak p_v there (model
 * 3, accepted by its chi^2), p_u comes out of the data near its truth;
 * holding p_u instead, forced, is rejected by the same test. */
static void test_common_axis_one_pp(void **state)
{
    static const mvg_real axis[3] = {MVG_R(0.05), MVG_R(1.0), MVG_R(0.35)};
    mvg_reconstruct_options o;
    const mvg_recon_calib_figures *f3 = &OUT.rep.calib[3];
    double cref, s2, chi2_pu, tol = IS_FLOAT ? 1e-4 : 1e-9;
    int m, r, n_fixed_r;
    (void)state;
    ax_make_gen(MVG_R(800.0), 0, MVG_R(380.0), MVG_R(250.0), axis, MVG_R(0.3), 8, MVG_R(-30.0),
                MVG_R(12.0));
    mvg_reconstruct_options_default(&o);
    o.image_size[0] = 640;
    o.image_size[1] = 480;
    assert_ok(run(&A.tracks, &o));
    print_calib("common axis near the vertical");
    assert_true(OUT.rep.warnings & MVG_RECON_W_COMMON_AXIS);
    if (IS_FLOAT && OUT.rep.calib[2].implausible == MVG_RECON_IMPL_SINGULAR) {
        /* float (on the tree of session 8's merges): zero skew's and
         * square pixels' K covariances are not positive definite in 24
         * bits along the weak p_v, so no model has a covariance to choose
         * model 3's coordinate by (not tried) and none is accepted; the
         * held point is rejected against the witnesses, and the answer is
         * the last witness, square pixels, reason NONE_PLAUSIBLE (recon.h):
         * f and p_u still near the truth, p_v the weak one */
        print_message("[  NOTE    ] float: square pixels' K covariance singular; answer %s\n",
                      mvg_recon_calib_model_name(OUT.rep.calib_model));
        assert_int_equal(OUT.rep.calib_reason, MVG_RECON_CALIB_NONE_PLAUSIBLE);
        assert_int_equal(OUT.rep.calib_index, 2);
        assert_int_equal(OUT.rep.calib_model, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS);
        assert_true(mvg__recon_calib_witness_ok(&OUT.rep.calib[2]));
        assert_int_equal(f3->tried, 0);
        assert_int_equal(OUT.rep.calib[4].verdict, MVG_RECON_CAND_REJECTED_CHI2);
        assert_true(fabs((double)OUT.res.K[0] - 800) <= 0.05 * 800);
        assert_true(fabs((double)OUT.res.K[2] - 380) <= 10);
        return;
    }
    /* the answer: p_v alone held, at the image's centre */
    assert_int_equal(OUT.rep.calib_model,
                     MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PV);
    assert_int_equal(OUT.rep.calib_index, 3);
    assert_int_equal(f3->tried, 1);
    assert_int_equal(f3->flags, OUT.rep.calib_model);
    assert_int_equal(f3->n_fixed, 3);
    assert_int_equal(f3->verdict, MVG_RECON_CAND_ACCEPTED);
    assert_true(f3->chi2 <= f3->chi2_limit);
    assert_int_equal(OUT.rep.calib_pp_source, MVG_RECON_PP_IMAGE);
    assert_true(fabs((double)OUT.res.K[5] - 239.5) <= tol * 240);
    assert_true(OUT.res.K_sd[4] == 0 && OUT.res.K_sd[2] > 0);
    /* the model the coordinate was chosen by had p_v the weaker (relative
     * to the frame's height against p_u's to its width) */
    r = f3->chi2_ref;
    assert_true(r >= 0 && r < 3);
    for (m = 2; m >= 0 && OUT.rep.calib[m].verdict != MVG_RECON_CAND_ACCEPTED &&
                OUT.rep.calib[m].verdict != MVG_RECON_CAND_REFERENCE;
         m--)
        ;
    assert_true(m >= 0);
    assert_true((double)OUT.rep.calib[m].k_sd[4] / 480 > (double)OUT.rep.calib[m].k_sd[2] / 640);
    /* p_u and f from the data, near the truth (p_u 60 px off the centre) */
    assert_true(fabs((double)OUT.res.K[2] - 380) <= 3 * (double)OUT.res.K_sd[2] + 0.5);
    assert_true(fabs((double)OUT.res.K[2] - 380) <= 5);
    assert_true(fabs((double)OUT.res.K[0] - 800) <= 3 * (double)OUT.res.K_sd[0] + 0.5);
    assert_true(fabs((double)OUT.res.K[0] - 800) <= 0.05 * 800);
    /* the other coordinate held (forced) is rejected by the same test
     * against the same reference: p_u is determined, and off the centre */
    cref = (double)OUT.rep.calib[r].cost;
    for (m = r + 1; m < 3; m++)
        if (OUT.rep.calib[m].verdict == MVG_RECON_CAND_ACCEPTED && (double)OUT.rep.calib[m].cost < cref)
            cref = (double)OUT.rep.calib[m].cost;
    s2 = (double)OUT.rep.calib[r].sigma * (double)OUT.rep.calib[r].sigma;
    n_fixed_r = OUT.rep.calib[r].n_fixed;
    o.flags = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PU;
    assert_ok(run(&A.tracks, &o));
    print_calib("the same, p_u held (forced)");
    chi2_pu = ((double)OUT.rep.calib[0].cost - cref) / s2;
    print_message("  p_u held: chi2 %.1f against the limit %.2f\n", chi2_pu,
                  mvg__test_chi2(3 - n_fixed_r));
    assert_true(chi2_pu > mvg__test_chi2(3 - n_fixed_r));
}

/* The same motion with a large skew (120 at f 800): the full model's
 * bundle, settled (recon.h: a bundle at its limit at a plausible K goes
 * on), descends along the common axis to a degenerate K (field of view
 * above 150 degrees): implausible, so it is neither the answer nor the
 * reference.  Zero skew converges to a plausible K and is the reference;
 * the held principal point is tested against it (not against the full
 * model) and rejected by its chi^2; the answer fits the images as well as
 * the full model (the skew is not recoverable from one axis). */
static void test_common_axis_skew_rejected(void **state)
{
    mvg_reconstruct_options o;
    int m;
    (void)state;
    ax_make(MVG_R(800.0), MVG_R(120.0), MVG_R(0.3), 8);
    mvg_reconstruct_options_default(&o);
    assert_ok(run(&A.tracks, &o));
    print_calib("common axis, skew 120");
    assert_int_equal(OUT.rep.calib[0].determined, 0);
    assert_int_equal(OUT.rep.calib[0].verdict, MVG_RECON_CAND_IMPLAUSIBLE);
    assert_true(OUT.rep.calib[0].implausible != 0);
    m = OUT.rep.calib_index;
    if (sizeof(mvg_real) == 4 && OUT.rep.calib[1].implausible == MVG_RECON_IMPL_SINGULAR) {
        /* float (seen since the session-7 merges moved float's rounding):
         * the zero-skew bundle's covariance system is not positive definite
         * in 24 bits along the common axis's weak direction, so that model
         * cannot be the reference.  The full fit, implausible only by its
         * singular covariance, is a witness (recon.h): the held principal
         * point, the one plausible model, is tested against it and
         * rejected by its chi^2 as in double, so no model is accepted and
         * the answer is the full fit, flagged NONE_PLAUSIBLE (before the
         * witness rule: the held point, at twice the full fit's RMS, was
         * returned as determined) */
        print_message("[  NOTE    ] float: zero skew's K covariance singular; answer %s\n",
                      mvg_recon_calib_model_name(OUT.rep.calib_model));
        assert_int_equal(OUT.rep.calib[0].implausible, MVG_RECON_IMPL_SINGULAR);
        assert_int_equal(OUT.rep.calib_reason, MVG_RECON_CALIB_NONE_PLAUSIBLE);
        assert_int_equal(m, 0);
        /* (model 3 needs an accepted model's covariance: not tried) */
        assert_int_equal(OUT.rep.calib[3].tried, 0);
        assert_int_equal(OUT.rep.calib[4].verdict, MVG_RECON_CAND_REJECTED_CHI2);
        assert_int_equal(OUT.rep.calib[4].chi2_ref, 0);
        assert_true(OUT.rep.calib[4].chi2 > OUT.rep.calib[4].chi2_limit);
        assert_true(OUT.rep.calib[4].rms > MVG_R(1.5) * OUT.rep.calib[0].rms);
        return;
    }
    assert_true(m >= 1 && m < 3);
    assert_int_equal(OUT.rep.calib[m].verdict, MVG_RECON_CAND_REFERENCE);
    assert_int_equal(OUT.rep.calib[m].ba_status, MVG_OK);
    assert_int_equal(OUT.rep.calib_reason, MVG_RECON_CALIB_REJECTED);
    /* the skew is real: holding the principal point, one coordinate
     * (model 3) or both (model 4), is rejected too */
    for (int j = 3; j < MVG_RECON_CALIB_MODELS; j++) {
        assert_int_equal(OUT.rep.calib[j].tried, 1);
        assert_int_equal(OUT.rep.calib[j].verdict, MVG_RECON_CAND_REJECTED_CHI2);
        assert_int_equal(OUT.rep.calib[j].chi2_ref, m);
        assert_true(OUT.rep.calib[j].chi2 > OUT.rep.calib[j].chi2_limit);
        assert_true(OUT.rep.calib[j].rms > MVG_R(1.5) * OUT.rep.calib[0].rms);
    }
    assert_true(OUT.rep.calib[m].rms <= MVG_R(1.05) * OUT.rep.calib[0].rms);
}

/* A model implausible only by its singular K covariance is a witness
 * (recon.h, mvg__recon_calib_judge): never an answer, but the first
 * plausible model must pass the chi^2 test against its cost to become the
 * reference.  Figures made by hand: a witness at C 100 (sigma 1, 150
 * observations), then a plausible reduction 2 parameters down at C 160
 * (chi^2 60 > 9.21: rejected) and one at C 104 (chi^2 4: the reference);
 * without a witness the first plausible model is the reference at any
 * cost, as before. */
static void test_witness_rule(void **state)
{
    mvg_recon_calib_figures cal[4];
    mvg_real cref = 0;
    int m, ref = -1;
    (void)state;
    memset(cal, 0, sizeof cal);
    for (m = 0; m < 4; m++) {
        cal[m].tried = 1;
        cal[m].status = MVG_OK;
        cal[m].ba_status = MVG_OK;
        cal[m].n_obs = 150;
        cal[m].sigma = 1;
    }
    cal[0].implausible = MVG_RECON_IMPL_SINGULAR;
    cal[0].cost = 100;
    cal[1].implausible = MVG_RECON_IMPL_SINGULAR | MVG_RECON_IMPL_ASPECT;  /* not a witness */
    cal[1].cost = 50;
    cal[1].n_fixed = 1;
    cal[2].cost = 160;
    cal[2].n_fixed = 2;
    cal[3].cost = 104;
    cal[3].n_fixed = 2;
    for (m = 0; m < 4; m++) mvg__recon_calib_judge(cal, m, &ref, &cref);
    assert_int_equal(cal[0].verdict, MVG_RECON_CAND_IMPLAUSIBLE);
    assert_int_equal(cal[1].verdict, MVG_RECON_CAND_IMPLAUSIBLE);
    assert_int_equal(cal[2].verdict, MVG_RECON_CAND_REJECTED_CHI2);
    assert_int_equal(cal[2].chi2_ref, 0);
    assert_true(fabs((double)cal[2].chi2 - 60) < 1e-3);
    assert_int_equal(cal[3].verdict, MVG_RECON_CAND_REFERENCE);
    assert_int_equal(cal[3].chi2_ref, 0);
    assert_true(cal[3].chi2 <= cal[3].chi2_limit);
    assert_int_equal(ref, 3);
    assert_true(fabs((double)cref - 100) < 1e-3);      /* the witness's cost */
    /* no witness (a singular covariance at an unconverged bundle is none):
     * the first plausible model is the reference whatever its cost */
    ref = -1;
    cal[0].ba_status = MVG_ENOCONV;
    for (m = 0; m < 4; m++) mvg__recon_calib_judge(cal, m, &ref, &cref);
    assert_int_equal(cal[2].verdict, MVG_RECON_CAND_REFERENCE);
    assert_int_equal(cal[3].verdict, MVG_RECON_CAND_ACCEPTED);
    assert_int_equal(ref, 2);
    /* later witnesses against the first: C 103 one parameter down (chi^2
     * 3 <= 6.63) within, C 200 two down (chi^2 100) not; a plausible model
     * four down at C 300 is rejected against them, so no model is accepted
     * and the pipeline's answer is the last witness within (model 1) */
    ref = -1;
    cal[0].ba_status = MVG_OK;
    cal[1].implausible = MVG_RECON_IMPL_SINGULAR;
    cal[1].cost = 103;
    cal[2].implausible = MVG_RECON_IMPL_SINGULAR;
    cal[2].cost = 200;
    cal[3].cost = 300;
    cal[3].n_fixed = 4;
    for (m = 0; m < 4; m++) mvg__recon_calib_judge(cal, m, &ref, &cref);
    assert_true(mvg__recon_calib_witness_ok(&cal[0]));
    assert_true(mvg__recon_calib_witness_ok(&cal[1]));
    assert_true(fabs((double)cal[1].chi2 - 3) < 1e-3);
    assert_false(mvg__recon_calib_witness_ok(&cal[2]));
    assert_int_equal(cal[3].verdict, MVG_RECON_CAND_REJECTED_CHI2);
    assert_int_equal(cal[3].chi2_ref, 0);
    assert_true(ref <= -2);                           /* no reference */
}

/* Noise-free Table-1 scenes whose full and zero-skew covariances are
 * beyond float's pivot test (seeds 7, 10, 12: before the witness rule
 * float answered the held principal point at 3.6-7 px RMS): in both
 * precisions the answer fits the images and its K is the truth. */
static void test_noise_free_fits(void **state)
{
    static const int seeds[3] = {7, 10, 12};
    mvg_synth_options so;
    mvg_reconstruct_options o;
    int i, k;
    (void)state;
    for (i = 0; i < 3; i++) {
        mvg_synth_options_table1(&so);
        so.sigma = 0;
        rs_make(&S, &so, (uint64_t)seeds[i], MVG_R(0.1));
        mvg_reconstruct_options_default(&o);
        assert_ok(run(&S.tracks, &o));
        print_message("table 1 seed %d sigma 0: model %s reason %d rms %.3g px, K k_u %.2f k_v %.2f\n",
                      seeds[i], mvg_recon_calib_model_name(OUT.rep.calib_model),
                      OUT.rep.calib_reason, (double)OUT.rep.ebundle.rms_after,
                      (double)OUT.res.K[0], (double)OUT.res.K[4]);
        assert_true(OUT.rep.ebundle.rms_after < (IS_FLOAT ? 0.01 : 1e-6));
        for (k = 0; k < 9; k++)
            assert_true(fabs((double)OUT.res.K[k] - (double)S.K[k]) <= (IS_FLOAT ? 1e-3 : 1e-6) * 2500);
    }
}

/* Table 2 (skew -50, aspect 0.9, general motion): the full K is determined
 * and chosen without trying the reductions */
static void test_general_full(void **state)
{
    mvg_synth_options so;
    mvg_reconstruct_options o;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = MVG_R(1.0);
    rs_make(&S, &so, 3, MVG_R(0.1));
    mvg_reconstruct_options_default(&o);
    assert_ok(run(&S.tracks, &o));
    print_calib("table 2");
    assert_int_equal(OUT.rep.calib_model, 0);
    assert_int_equal(OUT.rep.calib_index, 0);
    assert_int_equal(OUT.rep.calib_reason, MVG_RECON_CALIB_DETERMINED);
    assert_int_equal(OUT.rep.calib[0].determined, 1);
    assert_int_equal(OUT.rep.calib[1].tried, 0);
    assert_true(OUT.rep.calib[0].k_rel_sd_max <= 0.05);
    assert_true(fabs((double)OUT.res.K[1] - (double)S.K[1]) < 5);
}

/* forced models: flags give that model (reason forced); FIXED_PP holds the
 * principal point given; calib_auto 0 keeps the full K */
static void test_forced(void **state)
{
    mvg_synth_options so;
    mvg_reconstruct_options o;
    double tol = sizeof(mvg_real) == 8 ? 1e-9 : 1e-3;
    (void)state;
    ax_make(MVG_R(800.0), 0, MVG_R(0.3), 7);
    mvg_reconstruct_options_default(&o);
    o.calib_auto = 0;
    assert_ok(run(&A.tracks, &o));
    assert_int_equal(OUT.rep.calib_model, 0);
    assert_int_equal(OUT.rep.calib_reason, MVG_RECON_CALIB_FORCED);
    assert_int_equal(OUT.rep.calib[1].tried, 0);
    o.calib_auto = 1;
    o.flags = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PP;
    o.principal_point_set = 1;
    o.principal_point[0] = MVG_R(331.5);
    o.principal_point[1] = MVG_R(249.25);
    assert_ok(run(&A.tracks, &o));
    assert_int_equal(OUT.rep.calib_model, o.flags);
    assert_int_equal(OUT.rep.calib_index, 4);
    assert_int_equal(OUT.rep.calib_reason, MVG_RECON_CALIB_FORCED);
    assert_int_equal(OUT.rep.calib_pp_source, MVG_RECON_PP_GIVEN);
    assert_true(fabs((double)OUT.res.K[2] - 331.5) <= tol * 331.5);
    assert_true(fabs((double)OUT.res.K[5] - 249.25) <= tol * 249.25);
    assert_true(OUT.res.K[0] == OUT.res.K[4]);
    assert_true(OUT.res.K[1] == 0);
    assert_true(OUT.res.K_sd[2] == 0 && OUT.res.K_sd[4] == 0);
    /* one coordinate held (ladder model 3, forced): that one at the given
     * point's, the other free and estimated */
    o.flags = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PV;
    assert_ok(run(&A.tracks, &o));
    assert_int_equal(OUT.rep.calib_model, o.flags);
    assert_int_equal(OUT.rep.calib_index, 3);
    assert_string_equal(mvg_recon_calib_model_name(OUT.rep.calib_model),
                        "zero-skew+square-pixels+fixed-pv");
    assert_true(fabs((double)OUT.res.K[5] - 249.25) <= tol * 249.25);
    assert_true(OUT.res.K_sd[4] == 0 && OUT.res.K_sd[2] > 0);
    assert_true(fabs((double)OUT.res.K[2] - 331.5) > tol * 331.5);
    o.flags = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PU;
    assert_ok(run(&A.tracks, &o));
    assert_int_equal(OUT.rep.calib_index, 3);
    assert_true(fabs((double)OUT.res.K[2] - 331.5) <= tol * 331.5);
    assert_true(OUT.res.K_sd[2] == 0 && OUT.res.K_sd[4] > 0);
    assert_true(fabs((double)OUT.res.K[5] - 249.25) > tol * 249.25);
    o.flags = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PP;
    /* without a given point: the image centre, else the observations' box */
    o.principal_point_set = 0;
    o.image_size[0] = 641;
    o.image_size[1] = 481;
    assert_ok(run(&A.tracks, &o));
    assert_int_equal(OUT.rep.calib_pp_source, MVG_RECON_PP_IMAGE);
    assert_true(fabs((double)OUT.res.K[2] - 320) <= tol * 320);
    assert_true(fabs((double)OUT.res.K[5] - 240) <= tol * 240);
    o.image_size[0] = o.image_size[1] = 0;
    assert_ok(run(&A.tracks, &o));
    assert_int_equal(OUT.rep.calib_pp_source, MVG_RECON_PP_OBS_BOX);
    {
        mvg_real lo[2] = {A.obs[0].x, A.obs[0].y}, hi[2] = {A.obs[0].x, A.obs[0].y};
        int k;
        for (k = 1; k < A.tracks.n_obs; k++) {
            if (A.obs[k].x < lo[0]) lo[0] = A.obs[k].x;
            if (A.obs[k].x > hi[0]) hi[0] = A.obs[k].x;
            if (A.obs[k].y < lo[1]) lo[1] = A.obs[k].y;
            if (A.obs[k].y > hi[1]) hi[1] = A.obs[k].y;
        }
        assert_true(fabs((double)OUT.rep.calib_pp[0] - (double)(lo[0] + hi[0]) / 2) <= tol * 400);
        assert_true(fabs((double)OUT.res.K[5] - (double)(lo[1] + hi[1]) / 2) <= tol * 400);
    }
    (void)so;
}

/* bad options: an unknown flag, a non-finite principal point; the bundle's
 * own check of its pp */
static void test_bad_options(void **state)
{
    mvg_reconstruct_options o;
    mvg_recon_ebundle_options eo;
    mvg_synth_options so;
    mvg_euclidean e;
    mvg_real Kkeep[9];
    tu_arena ta;
    (void)state;
    ax_make(MVG_R(800.0), 0, MVG_R(0.3), 7);
    mvg_reconstruct_options_default(&o);
    o.flags = 4;                      /* no constraint (the old FIXED_PP) */
    assert_status(run(&A.tracks, &o), MVG_EINVAL);
    o.flags = 32;
    assert_status(run(&A.tracks, &o), MVG_EINVAL);
    o.flags = MVG_RECON_FIXED_PV;
    o.principal_point_set = 1;
    o.principal_point[0] = 0;
    o.principal_point[1] = (mvg_real)INFINITY;
    assert_status(run(&A.tracks, &o), MVG_EINVAL);
    o.flags = MVG_RECON_FIXED_PP;
    o.principal_point_set = 1;
    o.principal_point[0] = (mvg_real)NAN;
    assert_status(run(&A.tracks, &o), MVG_EINVAL);
    /* stage 6 alone: FIXED_PP with an infinite pp, the scene untouched */
    mvg_synth_options_table2(&so);
    so.n_views = 4;
    rs_make(&S, &so, 2, MVG_R(0.1));
    memset(&e, 0, sizeof e);
    e.n_views = S.n;
    e.n_points = S.m;
    memcpy(e.K, S.K, sizeof e.K);
    memcpy(Kkeep, S.K, sizeof Kkeep);
    e.R = S.R;
    e.t = S.t;
    e.X = S.X;
    mvg_recon_ebundle_options_default(&eo);
    eo.flags = MVG_RECON_FIXED_PP;
    eo.pp[1] = (mvg_real)INFINITY;
    tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&S.tracks, &eo));
    assert_status(mvg_recon_euclidean_ba(&S.tracks, &eo, &e, NULL, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    assert_memory_equal(e.K, Kkeep, sizeof Kkeep);
    /* the factorization route takes no held principal point */
    mvg_reconstruct_options_default(&o);
    o.method = MVG_RECON_METHOD_FACTORIZATION;
    o.flags = MVG_RECON_FIXED_PP;
    o.principal_point_set = 1;
    assert_int_equal(mvg_reconstruct_method_workspace(&A.tracks, &o), 0);
    {
        tu_arena tb;
        mvg_reconstruct_result rr;
        static mvg_real R2[9 * AX_N], t2[3 * AX_N], X2[3 * AX_M];
        static unsigned char v2[AX_N], p2[AX_M];
        memset(&rr, 0, sizeof rr);
        rr.R = R2; rr.t = t2; rr.X = X2; rr.view_ok = v2; rr.point_ok = p2;
        tu_arena_open(&tb, 1024);
        assert_status(mvg_reconstruct(&A.tracks, &o, &rr, NULL, &tb.a), MVG_EINVAL);
        tu_arena_close(&tb, 0);
    }
    eo.flags = 4;                     /* no constraint (the old FIXED_PP) */
    eo.pp[1] = 0;
    tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&S.tracks, &eo));
    assert_status(mvg_recon_euclidean_ba(&S.tracks, &eo, &e, NULL, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    eo.flags = 32;
    tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&S.tracks, &eo));
    assert_status(mvg_recon_euclidean_ba(&S.tracks, &eo, &e, NULL, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

/* A.tracks under o in an arena one byte short of its query: MVG_ENOMEM,
 * the result (R filled with a pattern) untouched */
static void short_by_one(const mvg_reconstruct_options *o)
{
    mvg_reconstruct_result res;
    static mvg_real R[9 * AX_N], t[3 * AX_N], X[3 * AX_M];
    static unsigned char vok[AX_N], pok[AX_M];
    tu_arena ta;
    size_t need;
    memset(&res, 0, sizeof res);
    memset(R, 0x5a, sizeof R);
    res.R = R;
    res.t = t;
    res.X = X;
    res.view_ok = vok;
    res.point_ok = pok;
    need = mvg_reconstruct_workspace(&A.tracks, o);
    assert_true(need > 0);
    tu_arena_open(&ta, need - 1);
    assert_status(mvg_reconstruct_uncalibrated(&A.tracks, o, &res, NULL, &ta.a), MVG_ENOMEM);
    tu_arena_close(&ta, 0);
    assert_true(R[0] != 0 && R[0] == R[1]);
}

/* one byte short of the workspace: MVG_ENOMEM, the result untouched */
static void test_workspace_short(void **state)
{
    mvg_reconstruct_options o;
    static const mvg_real axis[3] = {MVG_R(0.05), MVG_R(1.0), MVG_R(0.35)};
    (void)state;
    ax_make(MVG_R(800.0), 0, MVG_R(0.3), 7);
    mvg_reconstruct_options_default(&o);
    short_by_one(&o);
    /* the scene whose ladder runs model 3 (test_common_axis_one_pp; there
     * run() gives the exact queried size and succeeds): one byte short */
    ax_make_gen(MVG_R(800.0), 0, MVG_R(380.0), MVG_R(250.0), axis, MVG_R(0.3), 8, MVG_R(-30.0),
                MVG_R(12.0));
    o.image_size[0] = 640;
    o.image_size[1] = 480;
    short_by_one(&o);
}

/* Ambiguity among the stage-6 results (report alt_*): Table 1 seed 10 at
 * sigma 1 (three views, two motions) ends with another plausible K at a
 * cost within chi^2_0.99 sigma^2 of the answer's, both in front of the
 * cameras: flagged, with the alternative's K and cost.  (Seed 10 at sigma
 * 0.5 was this scene until session 8's stage-5 analytic Jacobian moved its
 * arithmetic: no longer flagged there, on main too.  In float no Table-1
 * run of seeds 1..100 at sigma 0..2 is flagged since then -
 * `HT_VERBOSE=1 build/float/tools/hartley_tables --table 1 --runs 50
 * [--seed 51]`, "amb 1" - so this part is asserted in double only; float
 * seed 30 at sigma 2 was it before.)  (Seed 44 at sigma 2, this test's scene before, is ambiguous only by an alternative with
 * p_v ~ -870: implausible, so not flagged - test_alternatives_plausible.)  The full K forced on the common-axis
 * arc has other K too, but with points behind a camera: not ambiguous.
 * Table 2 is not ambiguous. */
static void test_ambiguous(void **state)
{
    mvg_synth_options so;
    mvg_reconstruct_options o;
    int a, n_close = 0, k;
    double lim;
    (void)state;
    mvg_synth_options_table1(&so);
    /* Seed 10 at sigma 1 is a Table-1 run (of seeds 1..50, double) with a
     * plausible alternative within the margin.  In float (the modulus
     * starts off, recon.h) no Table-1 run of seeds 1..50 is flagged since
     * stage 5's analytic Jacobian (session 8: HT_VERBOSE=1 hartley_tables
     * --table 1, "amb 1" in none of the 250 lines); there the scene checks
     * the rule both ways: the flag is set exactly when a plausible, in
     * front alternative is within the margin. */
    so.sigma = MVG_R(1.0);
    rs_make(&S, &so, 10, MVG_R(0.1));
    mvg_reconstruct_options_default(&o);
    assert_ok(run(&S.tracks, &o));
    print_calib("table 1, ambiguous");
    print_message("table 1 seed %d sigma %g: model", 10, (double)so.sigma);
    print_message(" %s, best cost %.4f sigma %.3f, K k_u %.1f k_v %.1f; %d alternatives\n",
                  mvg_recon_calib_model_name(OUT.rep.calib_model), (double)OUT.rep.best_cost,
                  (double)OUT.rep.ebundle.sigma, (double)OUT.rep.calib[OUT.rep.calib_index].K[0],
                  (double)OUT.rep.calib[OUT.rep.calib_index].K[4], OUT.rep.n_alt);
    lim = (double)mvg__test_chi2(5 - ((OUT.rep.calib_model & 1) + ((OUT.rep.calib_model >> 1) & 1) +
                                      !!(OUT.rep.calib_model & MVG_RECON_FIXED_PU) +
                                      !!(OUT.rep.calib_model & MVG_RECON_FIXED_PV))) *
          (double)OUT.rep.ebundle.sigma * (double)OUT.rep.ebundle.sigma;
    for (a = 0; a < OUT.rep.n_alt; a++) {
        double dk = 0;
        const mvg_real *Kb = OUT.rep.calib[OUT.rep.calib_index].K;
        print_message("  alt %d: cost %.4f rms %.4f behind %d K k_u %.1f s %.1f p_u %.1f k_v %.1f p_v %.1f\n", a,
                      (double)OUT.rep.alt_cost[a], (double)OUT.rep.alt_rms[a], OUT.rep.alt_behind[a],
                      (double)OUT.rep.alt_K[a][0], (double)OUT.rep.alt_K[a][1],
                      (double)OUT.rep.alt_K[a][2], (double)OUT.rep.alt_K[a][4],
                      (double)OUT.rep.alt_K[a][5]);
        for (k = 0; k < 9; k++)
            if (fabs((double)(OUT.rep.alt_K[a][k] - Kb[k])) > dk) dk = fabs((double)(OUT.rep.alt_K[a][k] - Kb[k]));
        assert_true(dk > 0.01 * (double)Kb[4]);          /* another K */
        if (a > 0) assert_true(OUT.rep.alt_cost[a] >= OUT.rep.alt_cost[a - 1]);
        if (OUT.rep.alt_behind[a] == 0 && OUT.rep.alt_implausible[a] == 0 &&
            (double)(OUT.rep.alt_cost[a] - OUT.rep.best_cost) <= lim)
            n_close++;
    }
    assert_int_equal(OUT.rep.ambiguous, n_close >= 1);
    assert_int_equal(!!(OUT.rep.warnings & MVG_RECON_W_AMBIGUOUS), n_close >= 1);
    if (!IS_FLOAT) assert_true(n_close >= 1);

    ax_make(MVG_R(800.0), 0, MVG_R(0.3), 7);
    mvg_reconstruct_options_default(&o);
    o.calib_auto = 0;
    assert_ok(run(&A.tracks, &o));
    assert_true(OUT.rep.n_alt >= 1);
    for (a = 0; a < OUT.rep.n_alt; a++) assert_true(OUT.rep.alt_behind[a] > 0);
    /* The answer on this critical arc has points behind a camera too: 36
     * observations in float before session 8's analytic Jacobian of stage
     * 5, 168 after it (the alternatives 150-174), 162 in double (alternatives
     * 168): in float the answer and an alternative tie on cheirality and
     * the flag is set by its rule; asserted in double only. */
    if (sizeof(mvg_real) == 8) assert_int_equal(OUT.rep.ambiguous, 0);

    mvg_synth_options_table2(&so);
    so.sigma = MVG_R(1.0);
    rs_make(&S, &so, 3, MVG_R(0.1));
    mvg_reconstruct_options_default(&o);
    assert_ok(run(&S.tracks, &o));
    assert_int_equal(OUT.rep.ambiguous, 0);
    assert_false(OUT.rep.warnings & MVG_RECON_W_AMBIGUOUS);
}

/* Settling (pl_settle: a bundle stopped at its limit goes on) runs within
 * the size query: Table 1 scenes whose ladder settles a model, each in an
 * arena of exactly the queried size (run()), must succeed - with stage 6
 * bundling the inliers' list in place, a settle that copied the
 * observations ran out of arena (MVG_ENOMEM at stage 6). */
static void test_settle_in_query(void **state)
{
    static const struct { double sigma; int seed; } sc[] = {{1, 11}, {1, 30}, {2, 28}, {2, 43}};
    mvg_synth_options so;
    mvg_reconstruct_options o;
    int i;
    (void)state;
    for (i = 0; i < (int)(sizeof sc / sizeof sc[0]); i++) {
        mvg_synth_options_table1(&so);
        so.sigma = (mvg_real)sc[i].sigma;
        rs_make(&S, &so, (uint64_t)sc[i].seed, MVG_R(0.1));
        mvg_reconstruct_options_default(&o);
        assert_ok(run(&S.tracks, &o));
        assert_int_equal(OUT.rep.calib_index >= 0, 1);
    }
}

/* The alternatives are other calibrations (recon.h: K differing from the
 * answer's by more than 1% of k_v), also when a ladder model's
 * continuation wins over its own search (pl_continue): Table 1 scenes
 * where the continuation and the search land in one basin listed the
 * answer itself as its alternative. */
static void test_alternatives_differ(void **state)
{
    static const struct { double sigma; int seed; } sc[] = {{2, 10}, {2, 7}, {2, 9}, {1, 3}, {1, 10}, {1, 12}};
    mvg_synth_options so;
    mvg_reconstruct_options o;
    int i, a, k, n_alt = 0;
    (void)state;
    for (i = 0; i < (int)(sizeof sc / sizeof sc[0]); i++) {
        mvg_synth_options_table1(&so);
        so.sigma = (mvg_real)sc[i].sigma;
        rs_make(&S, &so, (uint64_t)sc[i].seed, MVG_R(0.1));
        mvg_reconstruct_options_default(&o);
        assert_ok(run(&S.tracks, &o));
        for (a = 0; a < OUT.rep.n_alt; a++) {
            double dk = 0;
            for (k = 0; k < 9; k++)
                if (fabs((double)(OUT.rep.alt_K[a][k] - OUT.res.K[k])) > dk)
                    dk = fabs((double)(OUT.rep.alt_K[a][k] - OUT.res.K[k]));
            assert_true(dk > 0.01 * (double)OUT.res.K[4]);
            n_alt++;
        }
    }
    print_message("alternatives checked: %d\n", n_alt);
}

/* K entries a model's flags hold (zero skew 1, square pixels 1, the
 * principal point 2) */
static int mvg__test_n_fixed(int flags)
{
    return !!(flags & MVG_RECON_ZERO_SKEW) + !!(flags & MVG_RECON_SQUARE_PIXELS) +
           !!(flags & MVG_RECON_FIXED_PU) + !!(flags & MVG_RECON_FIXED_PV);
}

/* The test's own plausibility of K (recon.h, "plausible", without the
 * covariance rule) in the frame of the observations' bounding box: 0 when
 * plausible, else 1 */
static int own_implausible(const mvg_tracks *t, const mvg_real K[9])
{
    double lo[2] = {0, 0}, hi[2] = {0, 0}, c[2], w, h, ku = (double)K[0], kv = (double)K[4];
    int k;
    for (k = 0; k < t->n_obs; k++) {
        double x = (double)t->obs[k].x, y = (double)t->obs[k].y;
        if (k == 0 || x < lo[0]) lo[0] = x;
        if (k == 0 || x > hi[0]) hi[0] = x;
        if (k == 0 || y < lo[1]) lo[1] = y;
        if (k == 0 || y > hi[1]) hi[1] = y;
    }
    c[0] = (lo[0] + hi[0]) / 2;
    c[1] = (lo[1] + hi[1]) / 2;
    w = hi[0] - lo[0];
    h = hi[1] - lo[1];
    if (!(ku > 0) || !(kv > 0)) return 1;
    if (ku / kv < 0.5 || ku / kv > 2) return 1;
    if (fabs((double)K[1]) / ku > 1 / sqrt(3.0)) return 1;
    if (w / 2 > (2 + sqrt(3.0)) * ku || h / 2 > (2 + sqrt(3.0)) * kv) return 1;
    if (fabs((double)K[2] - c[0]) > 1.5 * w || fabs((double)K[5] - c[1]) > 1.5 * h) return 1;
    return 0;
}

/* Only a plausible alternative makes the calibration ambiguous (recon.h,
 * alt_implausible): on Table 1 scenes with alternatives, every listed
 * alternative's verdict agrees with the rule computed here from its K
 * (the covariance bit aside), an ambiguous run has a plausible
 * alternative, and sigma 2 seed 44 - whose alternative at p_v ~ -870 fits
 * within the chi^2 margin - lists it as implausible and is not flagged
 * (before the rule it was, by that alternative alone). */
static void test_alternatives_plausible(void **state)
{
    static const struct { double sigma; int seed; } sc[] = {
        {2, 44}, {0.5, 10}, {2, 5}, {2, 10}, {1, 3}, {1, 12}};
    mvg_synth_options so;
    mvg_reconstruct_options o;
    int i, a, n_alt = 0, n_impl = 0;
    (void)state;
    for (i = 0; i < (int)(sizeof sc / sizeof sc[0]); i++) {
        int any_plausible = 0, impl_within = 0;
        double lim;
        mvg_synth_options_table1(&so);
        so.sigma = (mvg_real)sc[i].sigma;
        rs_make(&S, &so, (uint64_t)sc[i].seed, MVG_R(0.1));
        mvg_reconstruct_options_default(&o);
        assert_ok(run(&S.tracks, &o));
        lim = mvg__test_chi2(5 - mvg__test_n_fixed(OUT.rep.calib_model)) *
              (double)OUT.rep.ebundle.sigma * (double)OUT.rep.ebundle.sigma;
        for (a = 0; a < OUT.rep.n_alt; a++) {
            int bits = OUT.rep.alt_implausible[a], own = own_implausible(&S.tracks, OUT.rep.alt_K[a]);
            print_message("sigma %g seed %d alt %d: p_u %.1f p_v %.1f k_v %.1f aspect %.3f cost %.3f "
                          "(best %.3f, margin %.3f) implausible 0x%x (own %d)\n",
                          sc[i].sigma, sc[i].seed, a, (double)OUT.rep.alt_K[a][2],
                          (double)OUT.rep.alt_K[a][5], (double)OUT.rep.alt_K[a][4],
                          (double)(OUT.rep.alt_K[a][0] / OUT.rep.alt_K[a][4]),
                          (double)OUT.rep.alt_cost[a], (double)OUT.rep.best_cost, lim, bits, own);
            assert_int_equal((bits & ~MVG_RECON_IMPL_SINGULAR) != 0, own);
            if (!bits) any_plausible = 1;
            else if ((double)(OUT.rep.alt_cost[a] - OUT.rep.best_cost) <= lim) impl_within = 1;
            n_alt++;
            n_impl += bits != 0;
        }
        assert_int_equal(OUT.rep.ambiguous, (OUT.rep.warnings & MVG_RECON_W_AMBIGUOUS) != 0);
        if (OUT.rep.ambiguous) assert_true(any_plausible);
        if (sc[i].seed == 44) {
            assert_true(impl_within);
            assert_false(OUT.rep.ambiguous);
        }
    }
    print_message("alternatives checked: %d, implausible: %d\n", n_alt, n_impl);
    assert_true(n_impl > 0);
}

/* A full turntable (six views 60 degrees apart about one axis: the exact
 * critical motion of Hartley §11.3) stays flagged: the common-axis
 * warning, and whatever model the ladder returns its figures say why
 * (the answer is a model whose bundle converged to a plausible K, or the
 * full fit flagged NONE_PLAUSIBLE). */
static void test_turntable_flagged(void **state)
{
    mvg_reconstruct_options o;
    int m;
    (void)state;
    ax_make_turn(MVG_R(800.0), 0, MVG_R(0.3), 9, 0, MVG_R(60.0));
    mvg_reconstruct_options_default(&o);
    assert_ok(run(&A.tracks, &o));
    print_calib("turntable");
    assert_true(OUT.rep.warnings & MVG_RECON_W_COMMON_AXIS);
    assert_true(OUT.rep.axis_spread_deg < 10);
    m = OUT.rep.calib_index;
    assert_true(m >= 0 && m < MVG_RECON_CALIB_MODELS);
    if (OUT.rep.calib_reason == MVG_RECON_CALIB_NONE_PLAUSIBLE) {
        assert_int_equal(m, 0);
    } else {
        assert_true(OUT.rep.calib[m].verdict == MVG_RECON_CAND_REFERENCE ||
                    OUT.rep.calib[m].verdict == MVG_RECON_CAND_ACCEPTED);
        assert_int_equal(OUT.rep.calib[m].implausible, 0);
        assert_int_equal(OUT.rep.calib[m].ba_status, MVG_OK);
    }
    /* a weak answer is said to be weak */
    if (!OUT.rep.calib[m].determined) assert_true(OUT.rep.warnings & MVG_RECON_W_WEAK_K);
}

/* No plausible model: Table 2's general motion with the camera's aspect
 * k_u / k_v = 3 (outside [1/2, 2], recon.h "plausible").  The full K is
 * determined at aspect 3 (forced, the data give it), the reductions cannot
 * fit (square pixels) or end at implausible K; the answer is the full
 * model's fit, flagged NONE_PLAUSIBLE - not the last model tried. */
static void test_none_plausible(void **state)
{
    mvg_synth_options so;
    mvg_reconstruct_options o;
    const mvg_recon_calib_figures *f0 = &OUT.rep.calib[0];
    mvg_real rms_full, K_full[9];
    int m, k;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = MVG_R(0.5);
    so.aspect = 3;
    rs_make(&S, &so, 5, MVG_R(0.1));
    mvg_reconstruct_options_default(&o);
    o.calib_auto = 0;
    assert_ok(run(&S.tracks, &o));
    print_calib("aspect 3, full K forced");
    assert_int_equal(f0->verdict, MVG_RECON_CAND_FORCED);
    assert_true(fabs((double)OUT.res.K[0] / (double)OUT.res.K[4] - 3) < 0.03);
    assert_true(f0->implausible & MVG_RECON_IMPL_ASPECT);
    assert_true(fabs((double)f0->aspect - (double)(f0->K[0] / f0->K[4])) < 1e-6 * (double)f0->aspect);
    rms_full = OUT.res.rms;
    memcpy(K_full, OUT.res.K, sizeof K_full);

    mvg_reconstruct_options_default(&o);
    assert_ok(run(&S.tracks, &o));
    print_calib("aspect 3, default");
    assert_int_equal(f0->ba_status, MVG_OK);
    assert_int_equal(f0->determined, 1);
    assert_int_equal(f0->verdict, MVG_RECON_CAND_IMPLAUSIBLE);
    for (m = 1; m < MVG_RECON_CALIB_MODELS; m++) {
        const mvg_recon_calib_figures *f = &OUT.rep.calib[m];
        /* model 3 (one coordinate held) needs an accepted model's
         * covariance to name its coordinate: none here, not tried */
        if (m == 3) {
            assert_int_equal(f->tried, 0);
            assert_int_equal(f->verdict, MVG_RECON_CAND_NOT_TRIED);
            continue;
        }
        assert_int_equal(f->tried, 1);
        assert_true(f->verdict == MVG_RECON_CAND_IMPLAUSIBLE ||
                    f->verdict == MVG_RECON_CAND_NOT_CONVERGED || f->verdict == MVG_RECON_CAND_FAILED);
        if (f->verdict == MVG_RECON_CAND_IMPLAUSIBLE) assert_true(f->implausible != 0);
    }
    assert_int_equal(OUT.rep.calib_reason, MVG_RECON_CALIB_NONE_PLAUSIBLE);
    assert_int_equal(OUT.rep.calib_index, 0);
    assert_int_equal(OUT.rep.calib_model, 0);
    assert_true(OUT.res.rms <= MVG_R(1.01) * rms_full);
    for (k = 0; k < 9; k++) assert_true(fabs((double)(OUT.res.K[k] - K_full[k])) <= 0.01 * (double)K_full[4]);
}

/* The plausibility figures of a K, against the frame: the image when
 * image_size is given, else the observations' bounding box; and the
 * rule's bits on a K made implausible one way at a time (a forced
 * model's figures carry the verdict "forced" and the bits) */
static void test_plausible_figures(void **state)
{
    mvg_synth_options so;
    mvg_reconstruct_options o;
    const mvg_recon_calib_figures *f0 = &OUT.rep.calib[0];
    const mvg_real *K;
    double fw, fh, hw = 500, hh = 400, field, off;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = MVG_R(0.5);
    rs_make(&S, &so, 4, MVG_R(0.1));
    mvg_reconstruct_options_default(&o);
    o.image_size[0] = 1000;
    o.image_size[1] = 800;
    assert_ok(run(&S.tracks, &o));
    K = f0->K;
    assert_int_equal(f0->verdict, MVG_RECON_CAND_REFERENCE);
    assert_int_equal(f0->implausible, 0);
    assert_true(fabs((double)f0->aspect - (double)K[0] / (double)K[4]) <= 1e-6);
    assert_true(fabs((double)f0->skew_ratio - fabs((double)K[1]) / (double)K[0]) <= 1e-6);
    fw = 2 * atan(hw / (double)K[0]) * 180 / 3.14159265358979;
    fh = 2 * atan(hh / (double)K[4]) * 180 / 3.14159265358979;
    field = fw > fh ? fw : fh;
    assert_true(fabs((double)f0->field_deg - field) <= 1e-3 * field);
    off = fabs((double)K[2] - 499.5) / 1000;
    if (fabs((double)K[5] - 399.5) / 800 > off) off = fabs((double)K[5] - 399.5) / 800;
    assert_true(fabs((double)f0->pp_offset - off) <= 1e-4);
    /* a frame 100 times the image (100000 x 80000 px) is seen under more
     * than 150 degrees; its centre puts the principal point 0.5 frame away
     * at most (plausible) */
    o.image_size[0] = 100000;
    o.image_size[1] = 80000;
    assert_ok(run(&S.tracks, &o));
    assert_true(f0->implausible & MVG_RECON_IMPL_FIELD);
    assert_true(f0->field_deg > 150);
    assert_int_equal(f0->implausible & MVG_RECON_IMPL_PP, 0);
    /* a frame 20 x 16 px at the origin: the principal point (500, 400) is
     * tens of frames off */
    o.image_size[0] = 20;
    o.image_size[1] = 16;
    assert_ok(run(&S.tracks, &o));
    assert_true(f0->implausible & MVG_RECON_IMPL_PP);
    assert_true(f0->pp_offset > 1.5);
    assert_string_equal(mvg_recon_calib_implausible_text(MVG_RECON_IMPL_PP),
                        "principal point more than 1.5 frame sizes off the frame's centre");
    /* a skew of 0.8 k_u (axes 51 degrees apart) */
    so.skew = MVG_R(0.8) * so.aspect * so.k_v;
    rs_make(&S, &so, 4, MVG_R(0.1));
    mvg_reconstruct_options_default(&o);
    o.calib_auto = 0;
    assert_ok(run(&S.tracks, &o));
    assert_true(f0->implausible & MVG_RECON_IMPL_SKEW);
    assert_true(fabs((double)f0->skew_ratio - 0.8) < 0.02);
}

/* The Oxford house as a user runs it (no flags): the full and zero-skew
 * bundles descend toward a degenerate K along the common axis (Hartley
 * §11.3) and are neither converged-and-plausible nor the reference; the
 * answer is a plausible model whose bundle converged, the RMS within the
 * issue's 0.7 px.  Skipped without the data. */
static void test_house_default(void **state)
{
    tu_oxford ox;
    static mvg_obs obs[10 * 672];
    mvg_tracks t;
    mvg_reconstruct_options o;
    int j, v, n = 0, m;
    char dir[512];
    const char *data = getenv("MVG_DATA");
    (void)state;
    snprintf(dir, sizeof dir, "%s/oxford-house", data ? data : "../shared/data");
    if (tu_oxford_load(dir, &ox) != 0) {
        print_message("oxford-house not found: skipped\n");
        skip();
    }
    for (j = 0; j < ox.np && j < 672; j++)
        for (v = 0; v < ox.nv; v++)
            if (ox.vis[j * ox.nv + v]) {
                obs[n].view = v;
                obs[n].track = j;
                obs[n].x = ox.x[2 * (j * ox.nv + v)];
                obs[n].y = ox.x[2 * (j * ox.nv + v) + 1];
                n++;
            }
    memset(&t, 0, sizeof t);
    t.n_views = ox.nv;
    t.n_tracks = ox.np < 672 ? ox.np : 672;
    t.n_obs = n;
    t.obs = obs;
    mvg_reconstruct_options_default(&o);
    {
        static mvg_real R[9 * 10], tt[3 * 10], X[3 * 672];
        static unsigned char vok[10], pok[672];
        static mvg_reconstruct_report rep;
        mvg_reconstruct_result res;
        tu_arena ta;
        memset(&res, 0, sizeof res);
        res.R = R; res.t = tt; res.X = X; res.view_ok = vok; res.point_ok = pok;
        tu_arena_open(&ta, mvg_reconstruct_workspace(&t, &o));
        assert_ok(mvg_reconstruct_uncalibrated(&t, &o, &res, &rep, &ta.a));
        tu_arena_close(&ta, 0);
        OUT.rep = rep;
        OUT.res.K[0] = res.K[0]; OUT.res.K[1] = res.K[1]; OUT.res.K[2] = res.K[2];
        OUT.res.K[4] = res.K[4]; OUT.res.K[5] = res.K[5]; OUT.res.rms = res.rms;
        print_calib("the Oxford house, default");
        m = rep.calib_index;
        assert_true(m >= 1);
        assert_true(rep.calib[0].verdict == MVG_RECON_CAND_NOT_CONVERGED ||
                    rep.calib[0].verdict == MVG_RECON_CAND_IMPLAUSIBLE);
        assert_true(rep.calib[m].verdict == MVG_RECON_CAND_REFERENCE ||
                    rep.calib[m].verdict == MVG_RECON_CAND_ACCEPTED);
        assert_int_equal(rep.calib[m].ba_status, MVG_OK);
        assert_int_equal(rep.calib[m].implausible, 0);
        assert_true(res.K[0] / res.K[4] >= MVG_R(0.5) && res.K[0] / res.K[4] <= 2);
        assert_true(res.rms <= MVG_R(0.7));
    }
    tu_oxford_free(&ox);
}

static void test_words(void **state)
{
    const mvg_real pv_kv[5] = {0, 0, 0, MVG_R(0.7), MVG_R(-0.7)};
    const mvg_real ku[5] = {MVG_R(0.98), 0, MVG_R(0.1), MVG_R(0.1), 0};
    const mvg_real su[5] = {0, MVG_R(0.5), MVG_R(-0.8), 0, MVG_R(0.2)};
    const mvg_real zero[5] = {0, 0, 0, 0, 0};
    (void)state;
    assert_string_equal(mvg_recon_k_weak_text(pv_kv), "p_v and k_v trade off");
    assert_string_equal(mvg_recon_k_weak_text(ku), "k_u alone is weakly determined");
    assert_string_equal(mvg_recon_k_weak_text(su), "the skew s and p_u trade off");
    assert_string_equal(mvg_recon_k_weak_text(zero), "none");
    assert_string_equal(mvg_recon_k_weak_text(NULL), "none");
    assert_string_equal(mvg_recon_calib_model_name(0), "full");
    assert_string_equal(mvg_recon_calib_model_name(MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS),
                        "zero-skew+square-pixels");
    assert_string_equal(mvg_recon_calib_model_name(99), "unknown");
    assert_string_equal(mvg_recon_calib_verdict_text(MVG_RECON_CAND_IMPLAUSIBLE), "implausible K");
    assert_string_equal(mvg_recon_calib_verdict_text(-1), "unknown");
    assert_string_equal(mvg_recon_calib_implausible_text(0), "plausible");
    assert_string_equal(mvg_recon_calib_implausible_text(MVG_RECON_IMPL_ASPECT | MVG_RECON_IMPL_PP),
                        "aspect k_u/k_v outside [1/2, 2]");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_words),
        cmocka_unit_test(test_common_axis_reduced),
        cmocka_unit_test(test_common_axis_one_pp),
        cmocka_unit_test(test_common_axis_skew_rejected),
        cmocka_unit_test(test_general_full),
        cmocka_unit_test(test_forced),
        cmocka_unit_test(test_ambiguous),
        cmocka_unit_test(test_none_plausible),
        cmocka_unit_test(test_turntable_flagged),
        cmocka_unit_test(test_plausible_figures),
        cmocka_unit_test(test_house_default),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_workspace_short),
        cmocka_unit_test(test_settle_in_query),
        cmocka_unit_test(test_alternatives_differ),
        cmocka_unit_test(test_alternatives_plausible),
        cmocka_unit_test(test_witness_rule),
        cmocka_unit_test(test_noise_free_fits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_recon_pipeline.c - stage 1 (projective reconstruction), stage 6
 * (Euclidean bundle adjustment) and mvg_reconstruct_uncalibrated end to
 * end: noise-free truth, the Table 2 bound at sigma = 1, bad input, the
 * Oxford house. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/horn.h"
#include "mvg/tracks_io.h"
#include "support/geomtest.h"

#define IS_DOUBLE (sizeof(mvg_real) == 8)
/* "recovers the truth": 1e-8 relative in double; float reaches ~1e-3 */
#define REC_TOL (IS_DOUBLE ? 1e-8 : 2e-3)

static rs_scene S;

/* reprojection RMS (px) of a projective reconstruction */
static double proj_rms(const mvg_tracks *t, const mvg_projective *pr)
{
    double ss = 0;
    int k, n = 0;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        const mvg_real *P = pr->P + 12 * o->view, *X = pr->X + 4 * o->track;
        double y[3];
        int r;
        if (!pr->view_ok[o->view] || !pr->point_ok[o->track]) continue;
        for (r = 0; r < 3; r++)
            y[r] = (double)(P[4 * r] * X[0] + P[4 * r + 1] * X[1] + P[4 * r + 2] * X[2] +
                            P[4 * r + 3] * X[3]);
        ss += pow(y[0] / y[2] - (double)o->x, 2) + pow(y[1] / y[2] - (double)o->y, 2);
        n++;
    }
    return n ? sqrt(ss / n) : -1;
}

/* Delta_1 of Hartley §11: RMS 3-D error after the similarity (Horn) */
static double delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok)
{
    static mvg_real A[3 * RS_MAXP], B[3 * RS_MAXP];
    double d = tu_delta1(m, Xe, Xt, ok, A, B);
    assert_true(d >= 0);
    return d;
}

/* ------------------------------------------------------------ stage 1 */

static void test_projective(void **state)
{
    static mvg_real P[12 * RS_MAXV], X[4 * RS_MAXP];
    static unsigned char vok[RS_MAXV], pok[RS_MAXP];
    static mvg_obs sub[RS_MAXV * RS_MAXP];
    mvg_synth_options o;
    mvg_projective pr;
    mvg_recon_projective_report rep;
    mvg_tracks t;
    mvg_rng rng;
    tu_arena ta;
    size_t need, high;
    int k, n;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 51, 0);
    memset(&pr, 0, sizeof pr);
    pr.n_views = S.n;
    pr.n_points = S.m;
    pr.P = P;
    pr.X = X;
    pr.view_ok = vok;
    pr.point_ok = pok;
    need = mvg_recon_projective_workspace(&S.tracks, NULL);
    tu_arena_open(&ta, need);
    assert_ok(mvg_recon_projective(&S.tracks, NULL, &pr, NULL, &rep, &ta.a));
    high = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);
    assert_int_equal(rep.n_views_ok, S.n);
    assert_int_equal(rep.n_points_ok, S.m);
    assert_int_equal(pr.ref_view, rep.pair[0]);
    assert_le(proj_rms(&S.tracks, &pr), IS_DOUBLE ? 1e-8 : 1e-2);
    for (k = 0; k < 12; k++)
        assert_near(P[12 * pr.ref_view + k], (k == 0 || k == 5 || k == 10) ? 1 : 0, 0);

    /* one byte short of what it used: ENOMEM, nothing written */
    tu_arena_open(&ta, high - 1);
    P[0] = 42;
    assert_status(mvg_recon_projective(&S.tracks, NULL, &pr, NULL, &rep, &ta.a), MVG_ENOMEM);
    assert_near(P[0], 42, 0);
    tu_arena_close(&ta, 0);

    /* missing data: drop 35% of the observations (each track keeps >= 2) */
    mvg_rng_seed(&rng, 5);
    n = 0;
    for (k = 0; k < S.tracks.n_obs; k++)
        if (S.obs[k].view < 2 || mvg_rng_uniform(&rng) > MVG_R(0.35)) sub[n++] = S.obs[k];
    t = S.tracks;
    t.obs = sub;
    t.n_obs = n;
    tu_arena_open(&ta, mvg_recon_projective_workspace(&t, NULL));
    assert_ok(mvg_recon_projective(&t, NULL, &pr, NULL, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    assert_int_equal(rep.n_views_ok, S.n);
    assert_int_equal(rep.n_points_ok, S.m);
    assert_le(proj_rms(&t, &pr), IS_DOUBLE ? 1e-8 : 1e-2);

    /* intermediate bundles after every view (step_growth 0) and none
     * beyond the third view (step_first 3, huge growth): the same exact
     * reconstruction; a negative or NaN growth, step_first < 2 refused */
    {
        mvg_recon_projective_options po;
        static const double growth[2] = {0, 1e6};
        int g;
        mvg_recon_projective_options_default(&po);
        for (g = 0; g < 2; g++) {
            po.step_growth = (mvg_real)growth[g];
            po.step_first = g ? 3 : 20;
            tu_arena_open(&ta, mvg_recon_projective_workspace(&t, &po));
            assert_ok(mvg_recon_projective(&t, &po, &pr, NULL, &rep, &ta.a));
            tu_arena_close(&ta, 0);
            assert_int_equal(rep.n_views_ok, S.n);
            assert_le(proj_rms(&t, &pr), IS_DOUBLE ? 1e-8 : 1e-2);
        }
        po.step_growth = -1;
        assert_int_equal(mvg_recon_projective_workspace(&t, &po), 0);
        tu_arena_open(&ta, 1024);
        assert_status(mvg_recon_projective(&t, &po, &pr, NULL, &rep, &ta.a), MVG_EINVAL);
        po.step_growth = (mvg_real)NAN;
        assert_status(mvg_recon_projective(&t, &po, &pr, NULL, &rep, &ta.a), MVG_EINVAL);
        po.step_growth = 0;
        po.step_first = 1;
        assert_status(mvg_recon_projective(&t, &po, &pr, NULL, &rep, &ta.a), MVG_EINVAL);
        tu_arena_close(&ta, 0);
    }
}

/* ------------------------------------------------------------ stage 6 */

static void test_euclidean_ba(void **state)
{
    static mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];
    static unsigned char vok[RS_MAXV], pok[RS_MAXP];
    mvg_synth_options o;
    mvg_euclidean e;
    mvg_recon_ebundle_report rep;
    mvg_rng rng;
    tu_arena ta;
    int k;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 61, 0);
    memset(&e, 0, sizeof e);
    e.n_views = S.n;
    e.n_points = S.m;
    e.R = R;
    e.t = t;
    e.X = X;
    e.view_ok = vok;
    e.point_ok = pok;
    memset(vok, 1, sizeof vok);
    memset(pok, 1, sizeof pok);
    /* perturbed start: K by a few %, points and translations by 1% */
    memcpy(e.K, S.K, sizeof e.K);
    e.K[0] *= MVG_R(1.02); e.K[1] += 5; e.K[2] += 8; e.K[4] *= MVG_R(0.99); e.K[5] -= 6;
    memcpy(R, S.R, sizeof(mvg_real) * 9 * (size_t)S.n);
    memcpy(t, S.t, sizeof(mvg_real) * 3 * (size_t)S.n);
    memcpy(X, S.X, sizeof(mvg_real) * 3 * (size_t)S.m);
    mvg_rng_seed(&rng, 9);
    for (k = 3; k < 3 * S.n; k++) t[k] += MVG_R(0.01) * mvg_rng_gauss(&rng);
    for (k = 0; k < 3 * S.m; k++) X[k] += MVG_R(0.01) * mvg_rng_gauss(&rng);
    tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&S.tracks, NULL));
    assert_ok(mvg_recon_euclidean_ba(&S.tracks, NULL, &e, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    assert_true(rep.rms_after < rep.rms_before);
    assert_le(rep.rms_after, IS_DOUBLE ? 1e-7 : 1e-1);
    assert_le(rs_k_err(e.K, S.K), REC_TOL);
    /* the reference (view 0) held, R stays a rotation */
    for (k = 0; k < 9; k++) assert_near(R[k], (k % 4 == 0) ? 1 : 0, 0);
    assert_true(delta1(S.m, X, S.X, NULL) <= (IS_DOUBLE ? 1e-8 : 1e-3));
    assert_true(rep.cov_ok);
}

/* ----------------------------------------------------------- pipeline */

typedef struct pl_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], C[3 * RS_MAXV], X[3 * RS_MAXP], vr[RS_MAXV];
    unsigned char vok[RS_MAXV], pok[RS_MAXP];
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
} pl_out;

static pl_out OUT;

static mvg_status run_pipeline_opts(const mvg_tracks *t, const mvg_reconstruct_options *o,
                                    pl_out *p, size_t *high)
{
    tu_arena ta;
    size_t need;
    mvg_status st;
    memset(&p->res, 0, sizeof p->res);
    p->res.R = p->R;
    p->res.t = p->t;
    p->res.C = p->C;
    p->res.X = p->X;
    p->res.view_ok = p->vok;
    p->res.point_ok = p->pok;
    p->res.view_rms = p->vr;
    need = mvg_reconstruct_workspace(t, o);
    assert_true(need > 0);
    tu_arena_open(&ta, need);
    st = mvg_reconstruct_uncalibrated(t, o, &p->res, &p->rep, &ta.a);
    if (high) *high = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);
    return st;
}

static mvg_status run_pipeline(const mvg_tracks *t, pl_out *p, size_t *high)
{
    mvg_reconstruct_options o;
    mvg_reconstruct_options_default(&o);
    return run_pipeline_opts(t, &o, p, high);
}

static void test_pipeline_noise_free(void **state)
{
    mvg_synth_options o;
    size_t high;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 71, 0);
    assert_ok(run_pipeline(&S.tracks, &OUT, &high));
    assert_le(rs_k_err(OUT.res.K, S.K), REC_TOL);
    assert_le(delta1(S.m, OUT.X, S.X, OUT.pok), IS_DOUBLE ? 1e-8 : 1e-3);
    assert_le(OUT.res.rms, IS_DOUBLE ? 1e-7 : 0.1);
    assert_le(OUT.rep.rms_stage5, IS_DOUBLE ? 1e-6 : 0.5);   /* Delta_2 */
    assert_int_equal(OUT.res.ref_view, 0);
    assert_int_equal(OUT.rep.warnings & ~MVG_RECON_W_NO_CONV, 0);
    /* one byte short of the peak: ENOMEM, result untouched */
    {
        mvg_reconstruct_options op;
        tu_arena ta;
        mvg_reconstruct_options_default(&op);
        tu_arena_open(&ta, high - 1);
        OUT.res.K[0] = 42;
        assert_status(mvg_reconstruct_uncalibrated(&S.tracks, &op, &OUT.res, &OUT.rep, &ta.a),
                      MVG_ENOMEM);
        assert_near(OUT.res.K[0], 42, 0);
        tu_arena_close(&ta, 0);
    }
}

/* Hartley Table 2 at sigma = 1 on a fixed seed: Delta_1 at or below the
 * paper's 1.68e-3, K near the truth */
static void test_pipeline_table2_sigma1(void **state)
{
    mvg_synth_options o;
    double d1;
    (void)state;
    mvg_synth_options_table2(&o);
    o.sigma = 1;
    rs_make(&S, &o, 2, 0);
    assert_ok(run_pipeline(&S.tracks, &OUT, NULL));
    d1 = delta1(S.m, OUT.X, S.X, OUT.pok);
    print_message("Table 2, sigma 1, seed 2: Delta1 %.3e (paper 1.68e-3), RMS %.3f px, "
                  "k_u %.2f k_v %.2f p_u %.2f p_v %.2f s %.2f\n", d1, (double)OUT.res.rms,
                  (double)OUT.res.K[0], (double)OUT.res.K[4], (double)OUT.res.K[2],
                  (double)OUT.res.K[5], (double)OUT.res.K[1]);
    assert_le(d1, 1.68e-3);
    assert_le(rs_k_err(OUT.res.K, S.K), 0.01);
    assert_true(OUT.res.rms > 0.8 && OUT.res.rms < 1.6);    /* ~ sqrt(2) sigma */
    assert_true(OUT.res.K_sd[3] > 0 && OUT.res.K_sd[3] < 10);
    assert_le(OUT.rep.rms_stage6, OUT.rep.rms_stage5);
}

/* Image units and origin (tracks.h: "any origin"; issue 19): the Table 2
 * tracks scaled by 2^k (k = 20, 40: ~1e6 and ~1e12 times pixels) and
 * shifted by 1e9 give the same reconstruction.  Scaling by a
 * power of two is exact and so is the normalization it meets (centroid and
 * mean distance scale by 2^k), so the points agree to rounding and K
 * scales by 2^k; the shift costs ~1e9 MVG_EPS of the coordinates (double
 * only).  Hartley's route here; tests/test_invariance.c runs both routes
 * (2^k for k in -40..40, shifts up to 1e9). */
static void test_pipeline_units(void **state)
{
    static mvg_obs ob[RS_MAXV * RS_MAXP];
    static pl_out ref;
    mvg_synth_options so;
    mvg_tracks t2;
    int pass, k, m;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    rs_make(&S, &so, 3, 0);
    for (m = 0; m < 1; m++) {
        mvg_reconstruct_options o;
        mvg_reconstruct_options_default(&o);
        o.method = m ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
        assert_ok(mvg_reconstruct_method_workspace(&S.tracks, &o) > 0 ? MVG_OK : MVG_EINVAL);
        {
            tu_arena ta;
            memset(&ref.res, 0, sizeof ref.res);
            ref.res.R = ref.R; ref.res.t = ref.t; ref.res.X = ref.X;
            ref.res.view_ok = ref.vok; ref.res.point_ok = ref.pok;
            tu_arena_open(&ta, mvg_reconstruct_method_workspace(&S.tracks, &o));
            assert_ok(mvg_reconstruct(&S.tracks, &o, &ref.res, &ref.rep, &ta.a));
            tu_arena_close(&ta, 0);
        }
        for (pass = 0; pass < (IS_DOUBLE ? 3 : 2); pass++) {
            double sc = pass == 0 ? 1048576.0 : pass == 1 ? 1099511627776.0 : 1.0;
            double sh = pass == 2 ? 1e9 : 0.0, d1r, d1, kr;
            tu_arena ta;
            t2 = S.tracks;
            for (k = 0; k < S.tracks.n_obs; k++) {
                ob[k] = S.tracks.obs[k];
                ob[k].x = (mvg_real)((double)ob[k].x * sc + sh);
                ob[k].y = (mvg_real)((double)ob[k].y * sc + sh);
            }
            t2.obs = ob;
            memset(&OUT.res, 0, sizeof OUT.res);
            OUT.res.R = OUT.R; OUT.res.t = OUT.t; OUT.res.X = OUT.X;
            OUT.res.view_ok = OUT.vok; OUT.res.point_ok = OUT.pok;
            tu_arena_open(&ta, mvg_reconstruct_method_workspace(&t2, &o));
            {
                mvg_status st2 = mvg_reconstruct(&t2, &o, &OUT.res, &OUT.rep, &ta.a);
                if (st2 != MVG_OK)
                    print_error("method %d, x %.3g + %.3g: %s at stage %d\n", m, sc, sh,
                                mvg_status_name(st2), OUT.rep.stage);
                assert_ok(st2);
            }
            tu_arena_close(&ta, 0);
            d1r = delta1(S.m, ref.X, S.X, ref.pok);
            d1 = delta1(S.m, OUT.X, S.X, OUT.pok);
            kr = (double)OUT.res.K[4] / (double)ref.res.K[4];
            print_message("method %d, coordinates x %.3g + %.3g: Delta1 %.4e (unscaled %.4e), "
                          "k_v ratio %.6g\n", m, sc, sh, d1, d1r, kr);
            /* double: equal to rounding; float: the float pipeline's own
             * run-to-run spread (1e-5 relative measured at x 2^20) */
            assert_near(d1, d1r, (pass == 2 ? 1e-3 : IS_DOUBLE ? 1e-6 : 1e-3) * d1r);
            assert_near(kr, sc, (pass == 2 ? 1e-3 : IS_DOUBLE ? 1e-6 : 1e-3) * sc);
            for (k = 0; k < S.n; k++) assert_int_equal(OUT.vok[k], ref.vok[k]);
        }
    }
}

/* The small-RAM options (matrix-free bundles, no K covariance) on the
 * Table 2 scene at sigma 1: the default run's K and RMS, a fraction of its
 * arena, no standard deviations, and one byte short of the peak refused */
static void test_pipeline_small_ram(void **state)
{
    mvg_synth_options so;
    mvg_reconstruct_options o;
    mvg_real K[9], rms;
    size_t high, w_dense, w_small;
    int k;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    rs_make(&S, &so, 2, 0);
    assert_ok(run_pipeline(&S.tracks, &OUT, NULL));
    memcpy(K, OUT.res.K, sizeof K);
    rms = OUT.res.rms;
    mvg_reconstruct_options_default(&o);
    w_dense = mvg_reconstruct_workspace(&S.tracks, &o);
    o.proj.solver = MVG_BA_CG;
    o.ebundle.solver = MVG_BA_CG;
    o.ebundle.covariance = 0;
    w_small = mvg_reconstruct_workspace(&S.tracks, &o);
    assert_true(w_small > 0 && 4 * w_small < w_dense);
    assert_ok(run_pipeline_opts(&S.tracks, &o, &OUT, &high));
    assert_true(high <= w_small);
    for (k = 0; k < 9; k++) assert_near(OUT.res.K[k], K[k], (IS_DOUBLE ? 1e-6 : 1e-3) * (double)K[0]);
    assert_near(OUT.res.rms, rms, (IS_DOUBLE ? 1e-6 : 1e-3) * (double)rms);
    for (k = 0; k < 5; k++) assert_true(OUT.res.K_sd[k] == 0);
    {   /* with the covariance: five CG solves in the same small arena give
         * the dense run's standard deviations */
        mvg_reconstruct_options oc = o;
        mvg_real sd[5];
        size_t w_cov;
        oc.ebundle.covariance = 1;
        w_cov = mvg_reconstruct_workspace(&S.tracks, &oc);
        assert_true(w_cov > 0 && w_cov < w_small + 1024);
        memcpy(sd, OUT.res.K_sd, sizeof sd);
        assert_ok(run_pipeline(&S.tracks, &OUT, NULL));           /* dense: K_sd */
        memcpy(sd, OUT.res.K_sd, sizeof sd);
        assert_ok(run_pipeline_opts(&S.tracks, &oc, &OUT, NULL));
        for (k = 0; k < 5; k++) {
            assert_true(sd[k] > 0);
            assert_near(OUT.res.K_sd[k], sd[k], (IS_DOUBLE ? 1e-5 : 1e-2) * (double)sd[k]);
        }
    }
    {
        tu_arena ta;
        tu_arena_open(&ta, high - 1);
        OUT.res.K[0] = 42;
        assert_status(mvg_reconstruct_uncalibrated(&S.tracks, &o, &OUT.res, &OUT.rep, &ta.a),
                      MVG_ENOMEM);
        assert_near(OUT.res.K[0], 42, 0);
        tu_arena_close(&ta, 0);
    }
    o.proj.solver = (mvg_ba_solver)9;                /* not a solver */
    assert_int_equal(mvg_reconstruct_workspace(&S.tracks, &o), 0);
    o.proj.solver = MVG_BA_CG;
    o.ebundle.solver = (mvg_ba_solver)9;             /* stage 6's: refused up front */
    assert_int_equal(mvg_reconstruct_workspace(&S.tracks, &o), 0);
    {
        tu_arena ta;
        tu_arena_open(&ta, w_dense);
        OUT.res.K[0] = 42;
        assert_status(mvg_reconstruct_uncalibrated(&S.tracks, &o, &OUT.res, &OUT.rep, &ta.a),
                      MVG_EINVAL);
        assert_near(OUT.res.K[0], 42, 0);
        tu_arena_close(&ta, 0);
    }
}

/* MVG_BA_AUTO in both stages' bundles (issue 17): at 15 views ba.h's rule
 * picks the dense solver (12 x 15 and 5 + 6 x 15 reduced unknowns, under
 * MVG_BA_AUTO_DENSE_MAX, CHOLMOD build or not), so the arena and the bits
 * of MVG_BA_DENSE, which stays the default */
static void test_pipeline_solver_auto(void **state)
{
    static pl_out ref;
    mvg_synth_options so;
    mvg_reconstruct_options o;
    size_t w_dense;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    rs_make(&S, &so, 2, 0);
    mvg_reconstruct_options_default(&o);
    assert_int_equal(o.proj.solver, MVG_BA_DENSE);
    assert_int_equal(o.ebundle.solver, MVG_BA_DENSE);
    w_dense = mvg_reconstruct_workspace(&S.tracks, &o);
    assert_true(w_dense > 0 && w_dense < SIZE_MAX);
    assert_ok(run_pipeline_opts(&S.tracks, &o, &ref, NULL));
    o.proj.solver = MVG_BA_AUTO;
    o.ebundle.solver = MVG_BA_AUTO;
    assert_int_equal(mvg_reconstruct_workspace(&S.tracks, &o), w_dense);
    assert_ok(run_pipeline_opts(&S.tracks, &o, &OUT, NULL));
    assert_memory_equal(OUT.res.K, ref.res.K, sizeof ref.res.K);
    assert_memory_equal(OUT.res.K_sd, ref.res.K_sd, sizeof ref.res.K_sd);
    assert_memory_equal(OUT.R, ref.R, sizeof ref.R);
    assert_memory_equal(OUT.X, ref.X, sizeof ref.X);
    assert_memory_equal(OUT.pok, ref.pok, sizeof ref.pok);
    assert_true(OUT.res.rms == ref.res.rms);
    assert_true(ref.res.K_sd[0] > 0);
}

/* Hartley Table 1 set-up (three views), noise-free, on seeds where the
 * search once ended beside the true plane (stage 4 found no positive-
 * definite C and refined one fallback plane, or its candidates all lay in
 * other eq. (5) basins; the pencil sweep of mvg_recon_search finds the
 * true one): the exact reconstruction.  Double only: three views in float
 * leave the §8 system too ill-conditioned to promise 1e-8 or even 1e-3. */
static void test_pipeline_table1_noise_free(void **state)
{
    static const uint64_t seeds[4] = {5, 13, 16, 17};
    mvg_synth_options o;
    int k;
    (void)state;
    if (!IS_DOUBLE) {
        print_message("[  SKIP    ] Table 1 noise-free seeds: double only\n");
        return;
    }
    mvg_synth_options_table1(&o);
    for (k = 0; k < 4; k++) {
        double d1;
        rs_make(&S, &o, seeds[k], 0);
        assert_ok(run_pipeline(&S.tracks, &OUT, NULL));
        d1 = delta1(S.m, OUT.X, S.X, OUT.pok);
        print_message("Table 1, sigma 0, seed %d: Delta1 %.3e, RMS %.3e px, sweep runs %d\n",
                      (int)seeds[k], d1, (double)OUT.res.rms, OUT.rep.search.swept);
        assert_le(d1, 1e-8);
        assert_le(rs_k_err(OUT.res.K, S.K), 1e-8);
        assert_le(OUT.res.rms, 1e-6);
    }
}

static void test_pipeline_bad_input(void **state)
{
    static mvg_obs obs[RS_MAXV * RS_MAXP];
    mvg_synth_options o;
    mvg_tracks t;
    int k, n;
    (void)state;
    mvg_synth_options_table2(&o);
    o.sigma = MVG_R(0.5);
    rs_make(&S, &o, 81, 0);

    /* NaN coordinate: EINVAL, the report names the observation */
    memcpy(obs, S.obs, sizeof(mvg_obs) * (size_t)S.tracks.n_obs);
    t = S.tracks;
    t.obs = obs;
    obs[123].y = (mvg_real)NAN;
    assert_status(run_pipeline(&t, &OUT, NULL), MVG_EINVAL);
    assert_int_equal(OUT.rep.tracks.bad_obs, 123);
    assert_int_equal(OUT.rep.tracks.bad_reason, MVG_TRACKS_BAD_COORD);

    /* a view with < 6 tracks: left out, warned, the rest reconstructed */
    n = 0;
    for (k = 0; k < S.tracks.n_obs; k++)
        if (S.obs[k].view != 4 || S.obs[k].track < 5) obs[n++] = S.obs[k];
    t.n_obs = n;
    assert_ok(run_pipeline(&t, &OUT, NULL));
    assert_true(OUT.rep.warnings & MVG_RECON_W_SHORT_VIEW);
    assert_int_equal(OUT.rep.short_view, 4);
    assert_int_equal(OUT.vok[4], 0);
    assert_le(delta1(S.m, OUT.X, S.X, OUT.pok), 2e-3);

    /* two identical views: warned; with three views only, degenerate */
    memcpy(obs, S.obs, sizeof(mvg_obs) * (size_t)S.tracks.n_obs);
    t.n_obs = S.tracks.n_obs;
    for (k = 0; k < t.n_obs; k++)
        if (obs[k].view == 7) {
            obs[k].x = S.obs[3 * S.m + obs[k].track].x;
            obs[k].y = S.obs[3 * S.m + obs[k].track].y;
        }
    assert_ok(run_pipeline(&t, &OUT, NULL));
    assert_true(OUT.rep.warnings & MVG_RECON_W_IDENTICAL);
    assert_int_equal(OUT.rep.identical[0], 3);
    assert_int_equal(OUT.rep.identical[1], 7);
    n = 0;
    for (k = 0; k < t.n_obs; k++)
        if (obs[k].view == 3 || obs[k].view == 7 || obs[k].view == 9) {
            obs[n] = obs[k];
            obs[n].view = obs[k].view == 3 ? 0 : (obs[k].view == 7 ? 1 : 2);
            n++;
        }
    t.n_obs = n;
    t.n_views = 3;
    assert_status(run_pipeline(&t, &OUT, NULL), MVG_EDEGENERATE);
    assert_true(OUT.rep.warnings & MVG_RECON_W_IDENTICAL);
    assert_true(OUT.rep.warnings & MVG_RECON_W_FEW_VIEWS);

    /* two views: degenerate, said so */
    t.n_views = 2;
    n = 0;
    for (k = 0; k < S.tracks.n_obs; k++)
        if (S.obs[k].view < 2) obs[n++] = S.obs[k];
    t.n_obs = n;
    assert_status(run_pipeline(&t, &OUT, NULL), MVG_EDEGENERATE);
    assert_true(OUT.rep.warnings & MVG_RECON_W_FEW_VIEWS);

    /* all points on one plane: F is not determined, stage 1 says so */
    {
        mvg_synth_options op = o;
        int j, i;
        rs_make(&S, &op, 82, 0);
        for (j = 0; j < S.m; j++) S.X[3 * j + 2] = 0;      /* flatten (z = 0) */
        for (i = 0; i < S.n; i++)
            for (j = 0; j < S.m; j++) {
                const mvg_real *R = S.R + 9 * i, *tt = S.t + 3 * i, *X = S.X + 3 * j;
                mvg_real c[3];
                int r;
                /* z = 0 in camera 0's frame lies through its centre: move the
                 * plane off it */
                for (r = 0; r < 3; r++) c[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * (X[2] + 3) + tt[r];
                obs[i * S.m + j].view = i;
                obs[i * S.m + j].track = j;
                obs[i * S.m + j].x = (S.K[0] * c[0] + S.K[1] * c[1] + S.K[2] * c[2]) / c[2];
                obs[i * S.m + j].y = (S.K[4] * c[1] + S.K[5] * c[2]) / c[2];
            }
        t = S.tracks;
        t.obs = obs;
        assert_status(run_pipeline(&t, &OUT, NULL), MVG_EDEGENERATE);
        assert_int_equal(OUT.rep.stage, 1);
    }
}

static void test_pipeline_house(void **state)
{
    static mvg_real R[90], t[30], C[30], X[3 * 700], vr[10];
    static unsigned char vok[10], pok[700];
    char dir[512], p[600], err[512];
    mvg_tracks tr;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    tu_arena ta;
    mvg_status st;
    (void)state;
    if (!tu_data_dir("oxford-house", dir, sizeof dir)) {
        skip();
        return;
    }
    snprintf(p, sizeof p, "%s/house.nview-corners", dir);
    assert_ok(mvg_tracks_load(p, &tr, err, sizeof err));
    assert_true(tr.n_tracks <= 700);
    memset(&res, 0, sizeof res);
    res.R = R;
    res.t = t;
    res.C = C;
    res.X = X;
    res.view_ok = vok;
    res.point_ok = pok;
    res.view_rms = vr;
    mvg_reconstruct_options_default(&o);
    tu_arena_open(&ta, mvg_reconstruct_workspace(&tr, &o));
    st = mvg_reconstruct_uncalibrated(&tr, &o, &res, &rep, &ta.a);
    tu_arena_close(&ta, 0);
    mvg_tracks_free(&tr);
    assert_ok(st);
    print_message("house: RMS %.3f px, k_u %.1f k_v %.1f p_u %.1f p_v %.1f s %.1f, warnings 0x%x, "
                  "axis spread %.1f deg\n", (double)res.rms, (double)res.K[0], (double)res.K[4],
                  (double)res.K[2], (double)res.K[5], (double)res.K[1], rep.warnings,
                  (double)rep.axis_spread_deg);
    assert_le(res.rms, 1.0);
    /* its cameras turn about nearly one axis (data README): reported */
    assert_true(rep.warnings & MVG_RECON_W_COMMON_AXIS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_projective),
        cmocka_unit_test(test_euclidean_ba),
        cmocka_unit_test(test_pipeline_noise_free),
        cmocka_unit_test(test_pipeline_table2_sigma1),
        cmocka_unit_test(test_pipeline_units),
        cmocka_unit_test(test_pipeline_small_ram),
        cmocka_unit_test(test_pipeline_solver_auto),
        cmocka_unit_test(test_pipeline_table1_noise_free),
        cmocka_unit_test(test_pipeline_bad_input),
        cmocka_unit_test(test_pipeline_house),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

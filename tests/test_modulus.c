/* tests/test_modulus.c - the planes at infinity of three views from the
 * modulus constraint (src/recon/recon_modulus.c) and the basins they give
 * the pipeline (mvg_recon_search's modulus starts, Hartley Table 1).
 *
 * The constraints are checked here from their definition, independently
 * of the solver's pencil form: for H_i = A_i - a_i p^T and H_ab = H_b
 * H_a^-1, the characteristic polynomial lambda^3 - c2 lambda^2 + c1 lambda
 * - c0 (c2 = trace, c1 = sum of the principal 2 x 2 minors, c0 = det) of a
 * scaled rotation has c2^3 c0 = c1^3. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "../src/recon/recon_internal.h"

#define IS_DOUBLE (sizeof(mvg_real) == 8)

static rs_scene S;

/* H = A - a p^T of view i (double) */
static void t_h(const mvg_projective *pr, int i, const double p[3], double H[9])
{
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            H[3 * r + c] = (double)pr->P[12 * i + 4 * r + c] - (double)pr->P[12 * i + 4 * r + 3] * p[c];
}

static double t_det(const double A[9])
{
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

/* |c2^3 c0 - c1^3| / (|c2|^3 |c0| + |c1|^3) of M */
static double t_modulus(const double M[9])
{
    double c2 = M[0] + M[4] + M[8];
    double c1 = M[0] * M[4] - M[1] * M[3] + M[0] * M[8] - M[2] * M[6] + M[4] * M[8] - M[5] * M[7];
    double c0 = t_det(M), den = fabs(c2 * c2 * c2 * c0) + fabs(c1 * c1 * c1);
    return den > 0 ? fabs(c2 * c2 * c2 * c0 - c1 * c1 * c1) / den : 0;
}

/* the largest of the three constraints' relative residuals at p */
static double t_constraints(const mvg_projective *pr, const mvg_real pr_p[3])
{
    double p[3], Ha[9], Hb[9], Hi[9], M[9], d, e, w;
    int r, c, k;
    for (k = 0; k < 3; k++) p[k] = (double)pr_p[k];
    t_h(pr, 1, p, Ha);
    t_h(pr, 2, p, Hb);
    d = t_det(Ha);
    Hi[0] = (Ha[4] * Ha[8] - Ha[5] * Ha[7]) / d; Hi[1] = (Ha[2] * Ha[7] - Ha[1] * Ha[8]) / d;
    Hi[2] = (Ha[1] * Ha[5] - Ha[2] * Ha[4]) / d; Hi[3] = (Ha[5] * Ha[6] - Ha[3] * Ha[8]) / d;
    Hi[4] = (Ha[0] * Ha[8] - Ha[2] * Ha[6]) / d; Hi[5] = (Ha[2] * Ha[3] - Ha[0] * Ha[5]) / d;
    Hi[6] = (Ha[3] * Ha[7] - Ha[4] * Ha[6]) / d; Hi[7] = (Ha[1] * Ha[6] - Ha[0] * Ha[7]) / d;
    Hi[8] = (Ha[0] * Ha[4] - Ha[1] * Ha[3]) / d;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            double s = 0;
            for (k = 0; k < 3; k++) s += Hb[3 * r + k] * Hi[3 * k + c];
            M[3 * r + c] = s;
        }
    e = t_modulus(Ha);
    w = t_modulus(Hb);
    if (w > e) e = w;
    w = t_modulus(M);
    return w > e ? w : e;
}

static double t_rel(const mvg_real *a, const mvg_real *b)
{
    double d = 0, n = 0;
    int k;
    for (k = 0; k < 3; k++) {
        d += ((double)a[k] - (double)b[k]) * ((double)a[k] - (double)b[k]);
        n += (double)b[k] * (double)b[k];
    }
    return sqrt(d / n);
}

/* Noise-free Table-1 scenes (three views, two motions) in a projective
 * frame (recon_scene.h): all 64 paths accounted for, none lost; the true
 * plane at infinity is a real root; every real root satisfies the three
 * constraints; the counts per scene are printed. */
static void test_roots_noise_free(void **state)
{
    mvg_synth_options o;
    mvg_real roots[3 * MVG__MODULUS_PATHS], pc[3] = {0, 0, 0};
    int kinds[MVG__MODULUS_PATHS], n, j, seed;
    mvg__modulus_report r;
    tu_arena ta;
    /* the true plane is a singular root of the three constraints (the
     * (H_a, H_b) constraint's gradient lies in the span of the other two's
     * there; up to four paths end on it), reached at a linear rate: 1e-8
     * in double, the same number of digits lost in float */
    double tol_root = IS_DOUBLE ? 1e-8 : 1e-1, tol_eq = IS_DOUBLE ? 1e-9 : 1e-2;
    (void)state;
    mvg_synth_options_table1(&o);
    for (seed = 1; seed <= 12; seed++) {
        double best = 1e300, worst_eq = 0;
        rs_make(&S, &o, (uint64_t)seed, MVG_R(1e-3));
        tu_arena_open(&ta, mvg__recon_modulus_workspace());
        assert_ok(mvg__recon_modulus(&S.pr, pc, MVG_R(1e-3), roots, kinds, &n, &r, &ta.a));
        tu_arena_close(&ta, 0);
        assert_int_equal(r.n_paths, 64);
        assert_int_equal(r.n_finite + r.n_stalled + r.n_infinite + r.n_failed, 64);
        assert_int_equal(r.n_real + r.n_near, n);
        if (!IS_DOUBLE) {
            /* float: Newton's step near the (singular) true root is
             * below the corrector's tolerance of 24 bits only rarely:
             * nearly every path stalls short of t = 1 and the starts are
             * rough (the search's option is off by default in float) */
            double bf = 1e300;
            for (j = 0; j < n; j++)
                if (t_rel(roots + 3 * j, S.v) < bf) bf = t_rel(roots + 3 * j, S.v);
            print_message("float, Table 1 seed %2d: paths %d finite, %d stalled, %d lost; %d starts, "
                          "the nearest at %.2e of the true plane\n",
                          seed, r.n_finite, r.n_stalled, r.n_failed, n, bf);
            continue;
        }
        if (IS_DOUBLE) assert_true(r.n_real >= 1);
        for (j = 0; j < n; j++) {
            double d = t_rel(roots + 3 * j, S.v);
            assert_true(kinds[j] == MVG__MODULUS_REAL || kinds[j] == MVG__MODULUS_NEAR);
            /* float cannot resolve the singular true root to a residual of
             * 1e3 MVG_EPS: there it is among the near-real starts */
            if (IS_DOUBLE && kinds[j] != MVG__MODULUS_REAL) continue;
            if (d < best) best = d;
            if (kinds[j] == MVG__MODULUS_REAL && t_constraints(&S.pr, roots + 3 * j) > worst_eq)
                worst_eq = t_constraints(&S.pr, roots + 3 * j);
        }
        print_message("Table 1 seed %2d: %d real, %d near-real starts; paths %d finite, %d stalled, %d infinite, "
                      "%d lost, %ld steps; true plane at %.2e, worst constraint %.2e\n",
                      seed, r.n_real, r.n_near, r.n_finite, r.n_stalled, r.n_infinite, r.n_failed,
                      r.steps, best, worst_eq);
        assert_le(best, tol_root);
        assert_le(worst_eq, tol_eq);
        if (IS_DOUBLE) assert_int_equal(r.n_failed, 0);
    }
}

/* Bad input: a clear status, nothing written; one byte short: ENOMEM. */
static void test_roots_bad_input(void **state)
{
    mvg_synth_options o;
    mvg_real roots[3 * MVG__MODULUS_PATHS], pc[3] = {0, 0, 0}, nanv[3] = {0, 0, 0};
    int kinds[MVG__MODULUS_PATHS], n = -7;
    unsigned char vok[4] = {1, 1, 1, 0};
    tu_arena ta;
    size_t need = mvg__recon_modulus_workspace();
    (void)state;
    assert_true(need > 1 && need != SIZE_MAX);
    mvg_synth_options_table1(&o);
    rs_make(&S, &o, 3, MVG_R(1e-3));
    tu_arena_open(&ta, need - 1);
    roots[0] = 99;
    assert_status(mvg__recon_modulus(&S.pr, pc, MVG_R(1e-3), roots, kinds, &n, NULL, &ta.a), MVG_ENOMEM);
    assert_int_equal(n, -7);
    assert_near(roots[0], 99, 0);
    tu_arena_close(&ta, 0);

    tu_arena_open(&ta, need);
    nanv[1] = (mvg_real)NAN;
    assert_status(mvg__recon_modulus(&S.pr, nanv, MVG_R(1e-3), roots, kinds, &n, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg__recon_modulus(&S.pr, pc, 0, roots, kinds, &n, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg__recon_modulus(&S.pr, pc, (mvg_real)NAN, roots, kinds, &n, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg__recon_modulus(NULL, pc, 1, roots, kinds, &n, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg__recon_modulus(&S.pr, pc, 1, NULL, kinds, &n, NULL, &ta.a), MVG_EINVAL);
    /* two views: not three */
    S.pr.n_views = 2;
    assert_status(mvg__recon_modulus(&S.pr, pc, 1, roots, kinds, &n, NULL, &ta.a), MVG_EINVAL);
    S.pr.n_views = 3;
    /* four views with the fourth not estimated: three, fine */
    {
        mvg_synth_options o4 = o;
        o4.n_views = 4;
        rs_make(&S, &o4, 3, MVG_R(1e-3));
        assert_status(mvg__recon_modulus(&S.pr, pc, MVG_R(1e-3), roots, kinds, &n, NULL, &ta.a), MVG_EINVAL);
        S.pr.view_ok = vok;
        S.P[12 * 3] = (mvg_real)NAN;             /* not read */
        assert_ok(mvg__recon_modulus(&S.pr, pc, MVG_R(1e-3), roots, kinds, &n, NULL, &ta.a));
        assert_true(n >= 1);
        S.pr.view_ok = NULL;
    }
    /* a camera A = 0, a = 0: its equations vanish */
    rs_make(&S, &o, 3, MVG_R(1e-3));
    memset(S.P + 12, 0, 12 * sizeof(mvg_real));
    assert_status(mvg__recon_modulus(&S.pr, pc, 1, roots, kinds, &n, NULL, &ta.a), MVG_EDEGENERATE);
    tu_arena_close(&ta, 0);
}

/* The pipeline on noise-free Table-1 scenes with the random draws of stage
 * 4 cut to the LP plane alone and no pencil sweep: with the modulus starts
 * K comes out exactly on every seed (without them, on the seeds printed;
 * the report's counts are of the winning LP region's search, the true
 * plane may be in the other's).  Double only (the §8 system of
 * three views in float: test_recon_pipeline.c). */
static void test_pipeline_exact(void **state)
{
    mvg_synth_options o;
    mvg_reconstruct_options ro;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    static mvg_real R[9 * 3], t[9], X[3 * RS_MAXP];
    static unsigned char vok[3], pok[RS_MAXP];
    tu_arena ta;
    int seed, nroots, nreg, nfin;
    double kerr, rms;
    mvg_status st0;
    (void)state;
    if (!IS_DOUBLE) {
        print_message("[  SKIP    ] the pipeline on Table 1 noise-free: double only\n");
        return;
    }
    mvg_synth_options_table1(&o);
    for (seed = 1; seed <= 12; seed++) {
        rs_make(&S, &o, (uint64_t)seed, 0);
        mvg_reconstruct_options_default(&ro);
        ro.search.max_tries = 0;
        ro.search.n_sweep = 0;
        memset(&res, 0, sizeof res);
        res.R = R;
        res.t = t;
        res.X = X;
        res.view_ok = vok;
        res.point_ok = pok;
        tu_arena_open(&ta, mvg_reconstruct_uncalibrated_workspace(&S.tracks, &ro));
        assert_ok(mvg_reconstruct_uncalibrated(&S.tracks, &ro, &res, &rep, &ta.a));
        tu_arena_close(&ta, 0);
        kerr = rs_k_err(res.K, S.K);
        rms = (double)res.rms;
        nroots = rep.search.modulus_roots;
        nreg = rep.search.modulus_region;
        nfin = rep.n_final_tried;
        ro.search.modulus = 0;
        tu_arena_open(&ta, mvg_reconstruct_uncalibrated_workspace(&S.tracks, &ro));
        st0 = mvg_reconstruct_uncalibrated(&S.tracks, &ro, &res, &rep, &ta.a);
        tu_arena_close(&ta, 0);
        print_message("Table 1 seed %2d, sigma 0: modulus starts %d, in the winning region %d; "
                      "finals %d; K error %.2e, RMS %.2e px (without the starts: %s, K error %.2e)\n",
                      seed, nroots, nreg, nfin, kerr, rms, mvg_status_name(st0),
                      st0 == MVG_OK ? rs_k_err(res.K, S.K) : -1.0);
        assert_true(nroots >= 1);
        assert_le(kerr, 1e-8);
        assert_le(rms, 1e-6);
    }
}

/* Hartley Table 1, seed 21 at sigma = 2 px (the scene of hartley_tables):
 * without the modulus starts the search's candidates all lie in a wrong
 * basin (k_v about a seventh of the truth); with them the true basin is
 * among the stage-6 finals and wins (cheirality first, then the
 * reprojection error): K within 5% of k_v of the truth, the wrong basin's
 * K among the alternatives.  Double only. */
static void test_pipeline_noisy_basin(void **state)
{
    static mvg_real R0[27], t0[9], X0[3 * RS_MAXP], R[27], t[9], X[3 * RS_MAXP];
    static mvg_obs obs[3 * RS_MAXP];
    static unsigned char vok[3], pok[RS_MAXP];
    mvg_synth_options so;
    mvg_synth_scene sc;
    mvg_rng rng;
    mvg_reconstruct_options ro;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    tu_arena ta;
    double err[2], cost[2];
    int pass, a, found = 0;
    (void)state;
    if (!IS_DOUBLE) {
        print_message("[  SKIP    ] Table 1 seed 21 sigma 2 with the modulus starts: double only\n");
        return;
    }
    mvg_synth_options_table1(&so);
    so.sigma = MVG_R(2.0);
    memset(&sc, 0, sizeof sc);
    sc.R = R0;
    sc.t = t0;
    sc.X = X0;
    sc.obs = obs;
    mvg_rng_seed(&rng, 21);
    assert_ok(mvg_synth_generate(&so, &rng, &sc));
    for (pass = 0; pass < 2; pass++) {
        mvg_reconstruct_options_default(&ro);
        ro.search.modulus = pass == 0;
        memset(&res, 0, sizeof res);
        res.R = R;
        res.t = t;
        res.X = X;
        res.view_ok = vok;
        res.point_ok = pok;
        tu_arena_open(&ta, mvg_reconstruct_uncalibrated_workspace(&sc.tracks, &ro));
        assert_ok(mvg_reconstruct_uncalibrated(&sc.tracks, &ro, &res, &rep, &ta.a));
        tu_arena_close(&ta, 0);
        err[pass] = rs_k_err(res.K, sc.K);
        cost[pass] = (double)rep.best_cost;
        print_message("seed 21 sigma 2, modulus %d: K (%.1f %.1f %.1f %.1f %.1f), error %.3f of k_v, RMS %.3f px, "
                      "cost %.1f px^2, finals %d, alternatives %d, ambiguous %d\n",
                      pass == 0, (double)res.K[0], (double)res.K[1], (double)res.K[2], (double)res.K[4],
                      (double)res.K[5], err[pass], (double)res.rms, cost[pass], rep.n_final_tried,
                      rep.n_alt, rep.ambiguous);
        if (pass == 0)
            for (a = 0; a < rep.n_alt; a++)
                if (rs_k_err(rep.alt_K[a], sc.K) > 0.5) found = 1;
    }
    assert_le(err[0], 0.05);
    assert_true(err[1] > 0.5);
    assert_true(found);           /* the wrong basin is reported as an alternative */
}

/* The search's options: modulus must be 0 or 1; with it off the report
 * says the enumeration did not run. */
static void test_search_option(void **state)
{
    mvg_synth_options o;
    mvg_recon_search_options so;
    mvg_recon_search_report sr;
    mvg_real K[9], v[3];
    tu_arena ta;
    (void)state;
    mvg_synth_options_table1(&o);
    rs_make(&S, &o, 5, MVG_R(1e-3));
    tu_arena_open(&ta, mvg_recon_search_workspace(S.n, S.m));
    mvg_recon_search_options_default(&so);
    assert_int_equal(so.modulus, IS_DOUBLE ? 1 : 0);
    so.modulus = 2;
    assert_status(mvg_recon_search(&S.tracks, &S.pr, S.v, &so, K, v, &sr, &ta.a), MVG_EINVAL);
    so.modulus = 0;
    so.n_candidates = 2;
    memset(&sr, 0, sizeof sr);
    if (mvg_recon_search(&S.tracks, &S.pr, S.v, &so, K, v, &sr, &ta.a) == MVG_OK)
        assert_int_equal(sr.modulus_roots, -1);
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roots_noise_free),
        cmocka_unit_test(test_roots_bad_input),
        cmocka_unit_test(test_pipeline_exact),
        cmocka_unit_test(test_pipeline_noisy_basin),
        cmocka_unit_test(test_search_option),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

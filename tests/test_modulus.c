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
#include "mvg/lm.h"
#include "mvg/mat3.h"
#include "mvg/rotation.h"
#include "mvg/qr.h"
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
/* the pipeline on tr under ro into the caller's arrays (res cleared and
 * pointed at them), in an arena of exactly the queried size; must succeed */
static void run_pipeline(const mvg_tracks *tr, const mvg_reconstruct_options *ro, mvg_real *R,
                         mvg_real *t, mvg_real *X, unsigned char *vok, unsigned char *pok,
                         mvg_reconstruct_result *res, mvg_reconstruct_report *rep)
{
    tu_arena ta;
    memset(res, 0, sizeof *res);
    res->R = R;
    res->t = t;
    res->X = X;
    res->view_ok = vok;
    res->point_ok = pok;
    tu_arena_open(&ta, mvg_reconstruct_uncalibrated_workspace(tr, ro));
    assert_ok(mvg_reconstruct_uncalibrated(tr, ro, res, rep, &ta.a));
    tu_arena_close(&ta, 0);
}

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
        run_pipeline(&S.tracks, &ro, R, t, X, vok, pok, &res, &rep);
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
        run_pipeline(&sc.tracks, &ro, R, t, X, vok, pok, &res, &rep);
        err[pass] = rs_k_err(res.K, sc.K);
        cost[pass] = (double)rep.best_cost;
        print_message("seed 21 sigma 2, modulus %d: K (%.1f %.1f %.1f %.1f %.1f), error %.3f of k_v, RMS %.3f px, "
                      "cost %.1f px^2, finals %d, alternatives %d, ambiguous %d\n",
                      pass == 0, (double)res.K[0], (double)res.K[1], (double)res.K[2], (double)res.K[4],
                      (double)res.K[5], err[pass], (double)res.rms, cost[pass], rep.n_final_tried,
                      rep.n_alt, rep.ambiguous);
        if (pass == 0)
            for (a = 0; a < rep.n_alt; a++)
                if (rs_k_err(rep.alt_K[a], sc.K) > 0.2) found = 1;
    }
    /* with the starts: the true basin, at a lower cost than the basin the
     * search alone ends in (0.25 of k_v off under the calibration ladder's
     * criterion; 0.86 before it) */
    assert_le(err[0], 0.05);
    assert_true(err[1] > 0.2);
    assert_true(cost[0] < cost[1]);
    assert_true(found);           /* the wrong basin is reported as an alternative */
}

/* ------------------------------------------- a constructed ambiguity */

/* Two Euclidean interpretations of one three-view projective
 * reconstruction.  In scene 1 (K1 = I) the cameras are (I | 0), (R_a | t_a),
 * (R_b | t_b); the plane d^T X + 1 = 0 is the plane at infinity of scene 2
 * when both H_i = R_i - t_i d^T are nu_i G R'_i G^-1 for one G (then K2 is
 * the triangular factor of K1 G): with R_a, R_b and d_3 fixed, LM over G
 * (G_33 = 1), t_a, t_b (unit), R'_a, R'_b (Rodrigues), nu_a, nu_b, d_1,
 * d_2 solves the 18 + 2 equations exactly (24 unknowns). */
typedef struct amb_eq {
    mvg_real Ra[9], Rb[9], d3;
} amb_eq;

static void amb_mul(const mvg_real *A, const mvg_real *B, mvg_real *C)
{
    mvg_real T[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real v = 0;
            for (k = 0; k < 3; k++) v += A[3 * i + k] * B[3 * k + j];
            T[3 * i + j] = v;
        }
    memcpy(C, T, sizeof T);
}

static int amb_func(void *user, const mvg_real *x, mvg_real *f)
{
    const amb_eq *u = (const amb_eq *)user;
    mvg_real G[9], Gi[9], d[3];
    int v, i, j, k;
    for (k = 0; k < 8; k++) G[k] = x[k];
    G[8] = 1;
    if (mvg_inv3(G, Gi) != MVG_OK) return 1;
    d[0] = x[22];
    d[1] = x[23];
    d[2] = u->d3;
    for (v = 0; v < 2; v++) {
        const mvg_real *R = v ? u->Rb : u->Ra, *t = x + 8 + 3 * v;
        mvg_real Rp[9], M[9];
        if (mvg_rot_rodrigues(x + 14 + 3 * v, Rp) != MVG_OK) return 1;
        amb_mul(G, Rp, M);
        amb_mul(M, Gi, M);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) f[9 * v + 3 * i + j] = R[3 * i + j] - t[i] * d[j] - x[20 + v] * M[3 * i + j];
        f[18 + v] = t[0] * t[0] + t[1] * t[1] + t[2] * t[2] - 1;
    }
    return 0;
}

/* The scene: K1 = Table 1's, the constructed motions, 50 points in the
 * ball of radius 1 about (0, 0, 5) (in front of every camera, and on the
 * side of the plane d^T X + 1 = 0 the centres are on, so both
 * interpretations are quasi-affine), sigma = 0.05 px.  The pipeline with
 * the full K forced must return one of K1, K2 and report the other as an
 * alternative at a cost within the chi^2 margin: flagged ambiguous.
 * (Without the modulus starts the search finds one of them only.) */
static void test_constructed_ambiguity(void **state)
{
    static mvg_obs obs[3 * 50];
    static mvg_real R[27], t[9], X[150];
    static unsigned char vok[3], pok[50];
    amb_eq u;
    mvg_real x[24], wa[3] = {MVG_R(0.1), MVG_R(0.5), MVG_R(0.1)}, wb[3] = {MVG_R(-0.3), MVG_R(-0.4), MVG_R(0.2)};
    mvg_real f[20], K1[9], K2[9], KG[9], Q[9], Pc[3][12], d[3];
    mvg_lm_problem lp;
    mvg_lm_options lo;
    mvg_synth_options so;
    mvg_rng rng;
    mvg_tracks tr;
    mvg_reconstruct_options ro;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    tu_arena ta;
    double c = 0, e1, e2, ea1 = 1e300, ea2 = 1e300;
    int i, j, k, n = 0, a;
    (void)state;
    if (!IS_DOUBLE) {
        print_message("[  SKIP    ] the constructed ambiguity: double only (the modulus starts are off in float)\n");
        return;
    }
    assert_ok(mvg_rot_rodrigues(wa, u.Ra));
    assert_ok(mvg_rot_rodrigues(wb, u.Rb));
    u.d3 = MVG_R(0.12);
    memset(x, 0, sizeof x);
    x[0] = 1; x[4] = 1; x[1] = MVG_R(0.1); x[5] = MVG_R(0.05);
    x[8] = MVG_R(0.8); x[9] = MVG_R(0.1); x[10] = MVG_R(0.6);
    x[11] = MVG_R(-0.6); x[12] = MVG_R(0.2); x[13] = MVG_R(0.77);
    for (k = 0; k < 3; k++) {
        x[14 + k] = wa[k];
        x[17 + k] = wb[k];
    }
    x[20] = x[21] = 1;
    x[22] = MVG_R(0.05);
    x[23] = MVG_R(-0.08);
    memset(&lp, 0, sizeof lp);
    lp.n_params = 24;
    lp.n_resid = 20;
    lp.func = amb_func;
    lp.user = &u;
    mvg_lm_options_default(&lo);
    lo.max_iter = 2000;
    tu_arena_open(&ta, mvg_lm_workspace(&lp));
    assert_ok(mvg_lm_solve(&lp, &lo, x, NULL, &ta.a));
    tu_arena_close(&ta, 0);
    assert_int_equal(amb_func(&u, x, f), 0);
    for (k = 0; k < 20; k++) c += (double)f[k] * (double)f[k];
    assert_le(c, 1e-24);                       /* an exact second interpretation */

    /* K1 and K2 = the triangular factor of K1 G (positive diagonal, K33 1) */
    mvg_synth_options_table1(&so);
    K1[0] = so.aspect * so.k_v; K1[1] = so.skew; K1[2] = so.p_u;
    K1[3] = 0; K1[4] = so.k_v; K1[5] = so.p_v;
    K1[6] = 0; K1[7] = 0; K1[8] = 1;
    {
        mvg_real G[9];
        for (k = 0; k < 8; k++) G[k] = x[k];
        G[8] = 1;
        amb_mul(K1, G, KG);
        tu_arena_open(&ta, 4096);
        assert_ok(mvg_rq(3, KG, 3, K2, 3, Q, 3, &ta.a));
        tu_arena_close(&ta, 0);
        for (k = 0; k < 9; k++) K2[k] /= K2[8];
    }
    e2 = rs_k_err(K2, K1);
    print_message("constructed: K1 (%.1f %.1f %.1f %.1f %.1f), K2 (%.1f %.1f %.1f %.1f %.1f): %.3f of k_v apart\n",
                  (double)K1[0], (double)K1[1], (double)K1[2], (double)K1[4], (double)K1[5],
                  (double)K2[0], (double)K2[1], (double)K2[2], (double)K2[4], (double)K2[5], e2);
    assert_true(e2 > 0.1);                      /* two calibrations, far apart */
    assert_true(K2[0] > 0 && K2[4] > 0);

    /* cameras K1 (R_i | t_i), points, images */
    d[0] = x[22];
    d[1] = x[23];
    d[2] = u.d3;
    for (i = 0; i < 3; i++) {
        mvg_real Rt[12], Ri[9];
        if (i == 0) for (k = 0; k < 9; k++) Ri[k] = (k % 4 == 0) ? 1 : 0;
        else memcpy(Ri, i == 1 ? u.Ra : u.Rb, sizeof Ri);
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++) Rt[4 * j + k] = Ri[3 * j + k];
            Rt[4 * j + 3] = i == 0 ? 0 : x[8 + 3 * (i - 1) + j];
        }
        for (j = 0; j < 3; j++)
            for (k = 0; k < 4; k++)
                Pc[i][4 * j + k] = K1[3 * j] * Rt[k] + K1[3 * j + 1] * Rt[4 + k] + K1[3 * j + 2] * Rt[8 + k];
        /* the centre on the quasi-affine side of both planes */
        if (i > 0) {
            const mvg_real *ti = x + 8 + 3 * (i - 1);
            mvg_real C[3];
            for (k = 0; k < 3; k++) C[k] = -(Ri[k] * ti[0] + Ri[3 + k] * ti[1] + Ri[6 + k] * ti[2]);
            assert_true(d[0] * C[0] + d[1] * C[1] + d[2] * C[2] + 1 > 0);
        }
    }
    mvg_rng_seed(&rng, 7);
    for (j = 0; j < 50; j++) {
        mvg_real p[3], nr;
        do {
            for (k = 0; k < 3; k++) p[k] = 2 * (mvg_real)mvg_rng_uniform(&rng) - 1;
            nr = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        } while (nr > 1);
        p[2] += 5;
        assert_true(d[0] * p[0] + d[1] * p[1] + d[2] * p[2] + 1 > 0);
        for (i = 0; i < 3; i++) {
            mvg_real h[3];
            for (k = 0; k < 3; k++)
                h[k] = Pc[i][4 * k] * p[0] + Pc[i][4 * k + 1] * p[1] + Pc[i][4 * k + 2] * p[2] + Pc[i][4 * k + 3];
            assert_true(h[2] > 0);                  /* in front of every camera */
            obs[n].view = i;
            obs[n].track = j;
            obs[n].x = h[0] / h[2] + MVG_R(0.05) * mvg_rng_gauss(&rng);
            obs[n].y = h[1] / h[2] + MVG_R(0.05) * mvg_rng_gauss(&rng);
            n++;
        }
    }
    tr.n_views = 3;
    tr.n_tracks = 50;
    tr.n_obs = n;
    tr.obs = obs;

    mvg_reconstruct_options_default(&ro);
    ro.calib_auto = 0;                          /* the full K: the basins, not the model */
    memset(&res, 0, sizeof res);
    res.R = R;
    res.t = t;
    res.X = X;
    res.view_ok = vok;
    res.point_ok = pok;
    tu_arena_open(&ta, mvg_reconstruct_uncalibrated_workspace(&tr, &ro));
    assert_ok(mvg_reconstruct_uncalibrated(&tr, &ro, &res, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    e1 = rs_k_err(res.K, K1);
    e2 = rs_k_err(res.K, K2);
    for (a = 0; a < rep.n_alt; a++) {
        if (rs_k_err(rep.alt_K[a], K1) < ea1) ea1 = rs_k_err(rep.alt_K[a], K1);
        if (rs_k_err(rep.alt_K[a], K2) < ea2) ea2 = rs_k_err(rep.alt_K[a], K2);
        print_message("  alternative %d: K (%.1f %.1f %.1f %.1f %.1f), cost %.4f (answer %.4f), behind %d\n", a,
                      (double)rep.alt_K[a][0], (double)rep.alt_K[a][1], (double)rep.alt_K[a][2],
                      (double)rep.alt_K[a][4], (double)rep.alt_K[a][5], (double)rep.alt_cost[a],
                      (double)rep.best_cost, rep.alt_behind[a]);
    }
    print_message("answer K (%.1f %.1f %.1f %.1f %.1f), RMS %.3f px: %.2e from K1, %.2e from K2; ambiguous %d; "
                  "modulus starts %d (in the region %d), finals %d\n",
                  (double)res.K[0], (double)res.K[1], (double)res.K[2], (double)res.K[4], (double)res.K[5],
                  (double)res.rms, e1, e2, rep.ambiguous, rep.search.modulus_roots,
                  rep.search.modulus_region, rep.n_final_tried);
    /* one of the two is the answer, the other an alternative: K1 and K2
     * are 0.37 of k_v apart, and three views at 0.05 px leave K to about
     * 1-3% of k_v (the alternatives near K1 differ by that among
     * themselves) */
    assert_true((e1 < 0.05 && ea2 < 0.05) || (e2 < 0.05 && ea1 < 0.05));
    assert_int_equal(rep.ambiguous, 1);
    assert_true(rep.warnings & MVG_RECON_W_AMBIGUOUS);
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
        cmocka_unit_test(test_constructed_ambiguity),
        cmocka_unit_test(test_search_option),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

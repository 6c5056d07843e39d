/* tests/test_search_stop.c - the stopping rule of mvg_recon_search's draws
 * (src/recon/recon_cheiral.c, recon.h): with more than four views the
 * draws stop once SEARCH_AGREE (8) consecutive refines have landed in the
 * best candidate's basin (K within 1e-3 of k_v); with four views or fewer
 * (the pencil sweep's regime) they run to n_candidates.  On exact
 * projective reconstructions of Table 2 scenes the starts reach the truth:
 * the rule must stop at 8 refines with K the truth's (seed 1: all 8
 * kept are the truth), the same K as searches from other seeds (which
 * draw other planes, 8..32 refines); 5 views (the rule
 * on), 4 and 3 views (off: n_candidates refines); n_candidates below 8
 * caps the draws first. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"

#define AGREE 8            /* SEARCH_AGREE of recon_cheiral.c (recon.h) */

static rs_scene S;

/* an exact projective reconstruction of a scene of nv views, then the
 * search with n_candidates nc and seed (modulus starts off) */
static void run_search(int table, int nv, uint64_t scene_seed, int nc, uint64_t seed,
                       mvg_real K[9], mvg_recon_search_report *sr)
{
    mvg_synth_options o;
    mvg_recon_search_options so;
    mvg_real v0[3], v[3];
    tu_arena ta;
    if (table == 1) mvg_synth_options_table1(&o);
    else mvg_synth_options_table2(&o);
    o.n_views = nv;
    rs_make(&S, &o, scene_seed, MVG_R(1e-3));
    /* rs_make's frame satisfies stage 2's sign conditions (the true H);
     * the search draws around v0 = the true plane (tests/test_modulus.c
     * does the same) */
    memcpy(v0, S.v, sizeof v0);
    mvg_recon_search_options_default(&so);
    so.n_candidates = nc;
    so.seed = seed;
    so.modulus = 0;
    tu_arena_open(&ta, mvg_recon_search_workspace(S.n, S.m));
    assert_ok(mvg_recon_search(&S.tracks, &S.pr, v0, &so, K, v, sr, &ta.a));
    tu_arena_close(&ta, 0);
}

static double k_rel(const mvg_real *K, const mvg_real *Kt)
{
    double d = 0;
    int k;
    for (k = 0; k < 9; k++)
        if (fabs((double)K[k] - (double)Kt[k]) > d) d = fabs((double)K[k] - (double)Kt[k]);
    return d / fabs((double)Kt[4]);
}

/* 15 views: 8 refines, the truth; other seeds draw other planes and agree */
static void test_stop_table2(void **state)
{
    mvg_recon_search_report sr;
    mvg_real K[9], K2[9];
    uint64_t seed;
    int j;
    (void)state;
    run_search(2, 15, 3, 32, 1, K, &sr);
    assert_int_equal(sr.refined, AGREE);
    assert_true(sr.tried >= AGREE);
    assert_int_equal(sr.swept, 0);
    assert_le(k_rel(K, S.K), 1e3 * (double)MVG_EPS);
    for (j = 0; j < sr.n_kept; j++) assert_le(k_rel(sr.kept_K[j], S.K), 1e3 * (double)MVG_EPS);
    /* other seeds: a refine that stops short of the truth (outside the
     * basin by the rule's test) restarts the count, so 8..32 refines */
    for (seed = 2; seed <= 4; seed++) {
        run_search(2, 15, 3, 32, seed, K2, &sr);
        assert_true(sr.refined >= AGREE && sr.refined <= 32);
        assert_le(k_rel(K2, K), 1e3 * (double)MVG_EPS);
    }
}

/* 5 views: the rule on; 4 and 3 views: off, n_candidates refines */
static void test_stop_views(void **state)
{
    mvg_recon_search_report sr;
    mvg_real K[9];
    (void)state;
    run_search(2, 5, 4, 32, 1, K, &sr);
    assert_int_equal(sr.refined, AGREE);
    assert_le(k_rel(K, S.K), 1e3 * (double)MVG_EPS);
    run_search(2, 4, 4, 32, 1, K, &sr);
    assert_true(sr.refined >= 32);                 /* the draws, then the sweep */
    assert_int_equal(sr.refined, 32 + sr.swept + sr.fallback);
    run_search(1, 3, 5, 12, 1, K, &sr);
    assert_int_equal(sr.refined, 12 + sr.swept + sr.fallback);
}

/* n_candidates below SEARCH_AGREE: the cap stops the draws first */
static void test_stop_cap(void **state)
{
    mvg_recon_search_report sr;
    mvg_real K[9];
    (void)state;
    run_search(2, 15, 6, 3, 1, K, &sr);
    assert_int_equal(sr.refined, 3);
    assert_le(k_rel(K, S.K), 1e3 * (double)MVG_EPS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stop_table2),
        cmocka_unit_test(test_stop_views),
        cmocka_unit_test(test_stop_cap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

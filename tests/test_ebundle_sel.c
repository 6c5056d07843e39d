/* tests/test_ebundle_sel.c - stage 6's bundle on the caller's list with
 * the robust verdicts (mvg__recon_euclidean_ba_sel, src/recon/recon_ebundle.c;
 * issue 22, session 9): the pipeline's robust route no longer keeps a
 * filtered copy of the inliers (mvg__recon_filter); its bundle reads the
 * input where it is, through the normalization of the selected
 * observations, the others predicting themselves with zero Jacobians.
 * Checked here: the same K, R, t, X and report, bit for bit, as the
 * copying mvg_recon_euclidean_ba on the filtered list from the same start
 * (noisy Table 2 scene, a seventh of the observations rejected, a view and
 * some points not estimated), dense and CG, with and without the
 * covariance; no selection (NULL) is the whole list's bundle; the input is
 * not written; an arena of exactly mvg__recon_euclidean_ba_inplace_workspace
 * works and one byte short is MVG_ENOMEM with nothing written; a NaN in a
 * rejected observation is still refused (MVG_EINVAL, nothing written);
 * nothing selected is MVG_EDEGENERATE. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "tu_ebundle.h"
#include "../src/recon/recon_internal.h"

static rs_scene S;
static mvg_obs noisy[RS_MAXV * RS_MAXP], keep[RS_MAXV * RS_MAXP], work[RS_MAXV * RS_MAXP + 1];
static unsigned char inl[RS_MAXV * RS_MAXP], none[RS_MAXV * RS_MAXP];

static eb_out A, B;

static int setup(void **state)
{
    mvg_synth_options o;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 61, 0);
    tu_eb_noisy(&S, noisy, inl, 60);
    memcpy(keep, noisy, sizeof keep);
    return 0;
}

static void test_same_bits(void **state)
{
    mvg_tracks tn, ti;
    mvg_recon_ebundle_options o;
    size_t qi;
    tu_arena ta;
    int cov, solver;
    (void)state;
    tn = S.tracks;
    tn.obs = noisy;
    mvg__recon_filter(&tn, inl, work, &ti);
    assert_true(ti.n_obs < tn.n_obs && ti.n_obs > 0);
    for (cov = 0; cov < 2; cov++)
        for (solver = 0; solver < 2; solver++) {
            mvg_recon_ebundle_options_default(&o);
            o.covariance = cov;
            o.solver = solver ? MVG_BA_CG : MVG_BA_DENSE;
            qi = mvg__recon_euclidean_ba_inplace_workspace(&tn, &o);
            assert_true(qi > 0 && qi != SIZE_MAX);

            tu_eb_start(&A, &S);
            tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&ti, &o));
            assert_ok(mvg_recon_euclidean_ba(&ti, &o, &A.e, &A.rep, &ta.a));
            tu_arena_close(&ta, 0);
            assert_true(A.rep.rms_after < A.rep.rms_before);
            assert_true(A.rep.n_obs_used > 0 && A.rep.n_obs_used < ti.n_obs);
            assert_int_equal(A.rep.cov_ok, cov);

            tu_eb_start(&B, &S);
            tu_arena_open(&ta, qi);
            assert_ok(mvg__recon_euclidean_ba_sel(&tn, inl, &o, &B.e, &B.rep, &ta.a));
            tu_arena_close(&ta, 0);
            tu_eb_same(&A, &B);
            assert_memory_equal(noisy, keep, sizeof keep);      /* input untouched */

            /* one byte short: MVG_ENOMEM, nothing written */
            tu_eb_start(&B, &S);
            tu_arena_open(&ta, qi - 1);
            assert_status(mvg__recon_euclidean_ba_sel(&tn, inl, &o, &B.e, &B.rep, &ta.a),
                          MVG_ENOMEM);
            tu_arena_close(&ta, 0);
            tu_eb_start(&A, &S);
            tu_eb_same(&A, &B);

            /* no selection: the whole list's bundle */
            tu_eb_start(&A, &S);
            tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&tn, &o));
            assert_ok(mvg_recon_euclidean_ba(&tn, &o, &A.e, &A.rep, &ta.a));
            tu_arena_close(&ta, 0);
            tu_eb_start(&B, &S);
            tu_arena_open(&ta, qi);
            assert_ok(mvg__recon_euclidean_ba_sel(&tn, NULL, &o, &B.e, &B.rep, &ta.a));
            tu_arena_close(&ta, 0);
            tu_eb_same(&A, &B);
        }
}

static void test_refused_input(void **state)
{
    mvg_tracks tn;
    tu_arena ta;
    int k = 3;                   /* a rejected observation (k % 7 == 3) */
    (void)state;
    tn = S.tracks;
    tn.obs = noisy;
    assert_int_equal(inl[k], 0);
    noisy[k].y = (mvg_real)NAN;
    tu_eb_start(&B, &S);
    tu_arena_open(&ta, mvg__recon_euclidean_ba_inplace_workspace(&tn, NULL));
    assert_status(mvg__recon_euclidean_ba_sel(&tn, inl, NULL, &B.e, &B.rep, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    noisy[k] = keep[k];
    tu_eb_start(&A, &S);
    tu_eb_same(&A, &B);
    /* nothing selected: no normalization, nothing written */
    tu_eb_start(&B, &S);
    tu_arena_open(&ta, mvg__recon_euclidean_ba_inplace_workspace(&tn, NULL));
    assert_status(mvg__recon_euclidean_ba_sel(&tn, none, NULL, &B.e, &B.rep, &ta.a),
                  MVG_EDEGENERATE);
    tu_arena_close(&ta, 0);
    tu_eb_same(&A, &B);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_bits),
        cmocka_unit_test(test_refused_input),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}

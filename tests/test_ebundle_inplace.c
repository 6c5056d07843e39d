/* tests/test_ebundle_inplace.c - stage 6's bundle in the caller's own list
 * (mvg__recon_euclidean_ba_inplace, src/recon/recon_ebundle.c; issue 22,
 * footprint): the pipeline's robust route hands the bundle its inliers'
 * list to normalize in place instead of letting it copy the observations
 * into the arena, then rebuilds the list (mvg__recon_filter).  Checked
 * here: the same K, R, t, X and report, bit for bit, as the copying
 * mvg_recon_euclidean_ba from the same start (noisy Table 2 scene, a view
 * and some points not estimated, so the bundle compacts its list); its
 * query is the copying one less the list; an arena of exactly that works
 * and one byte short is MVG_ENOMEM with nothing written; input refused
 * (NaN) leaves the list as it was; the rebuilt list is the input's. */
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
static mvg_obs noisy[RS_MAXV * RS_MAXP], work[RS_MAXV * RS_MAXP + 1];
static unsigned char inl[RS_MAXV * RS_MAXP];

static eb_out A, B;

static int setup(void **state)
{
    mvg_synth_options o;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 61, 0);
    tu_eb_noisy(&S, noisy, inl, 0);
    return 0;
}

static void test_same_bits(void **state)
{
    mvg_tracks tn, ti, tr;
    mvg_recon_ebundle_options o;
    size_t qc, qi;
    tu_arena ta;
    int cov;
    (void)state;
    tn = S.tracks;
    tn.obs = noisy;
    for (cov = 0; cov < 2; cov++) {
        int solver;
        for (solver = 0; solver < 2; solver++) {
            mvg_recon_ebundle_options_default(&o);
            o.covariance = cov;
            o.solver = solver ? MVG_BA_CG : MVG_BA_DENSE;
            mvg__recon_filter(&tn, inl, work, &ti);
            assert_true(ti.n_obs < tn.n_obs && ti.n_obs > 0);
            qc = mvg_recon_euclidean_ba_workspace(&ti, &o);
            qi = mvg__recon_euclidean_ba_inplace_workspace(&ti, &o);
            assert_true(qc > 0 && qc != SIZE_MAX && qi > 0 && qi != SIZE_MAX);
            /* the list is what the in-place bundle does not take */
            assert_true(qc - qi >= (size_t)ti.n_obs * sizeof(mvg_ba_obs));
            assert_true(qc - qi < (size_t)ti.n_obs * sizeof(mvg_ba_obs) + 2 * MVG_ALIGN);

            tu_eb_start(&A, &S);
            tu_arena_open(&ta, qc);
            assert_ok(mvg_recon_euclidean_ba(&ti, &o, &A.e, &A.rep, &ta.a));
            tu_arena_close(&ta, 0);
            assert_true(A.rep.rms_after < A.rep.rms_before);
            assert_true(A.rep.n_obs_used > 0 && A.rep.n_obs_used < ti.n_obs);

            tu_eb_start(&B, &S);
            tu_arena_open(&ta, qi);
            assert_ok(mvg__recon_euclidean_ba_inplace(&ti, &o, &B.e, &B.rep, &ta.a));
            tu_arena_close(&ta, 0);
            tu_eb_same(&A, &B);
            /* the list was the bundle's: rebuilt, it is the input's again */
            mvg__recon_filter(&tn, inl, work, &tr);
            assert_int_equal(tr.n_obs, ti.n_obs);
            {
                int k, n = 0;
                for (k = 0; k < tn.n_obs; k++)
                    if (inl[k]) assert_memory_equal(&work[n++], &noisy[k], sizeof(mvg_obs));
            }

            /* one byte short: MVG_ENOMEM, nothing written, the list intact */
            tu_eb_start(&B, &S);
            tu_arena_open(&ta, qi - 1);
            assert_status(mvg__recon_euclidean_ba_inplace(&ti, &o, &B.e, &B.rep, &ta.a),
                          MVG_ENOMEM);
            tu_arena_close(&ta, 0);
            tu_eb_start(&A, &S);
            tu_eb_same(&A, &B);
            {
                int k, n = 0;
                for (k = 0; k < tn.n_obs; k++)
                    if (inl[k]) assert_memory_equal(&work[n++], &noisy[k], sizeof(mvg_obs));
            }
        }
    }
}

static void test_refused_input(void **state)
{
    static mvg_obs keep[RS_MAXV * RS_MAXP + 1];
    mvg_tracks tn, ti;
    tu_arena ta;
    (void)state;
    tn = S.tracks;
    tn.obs = noisy;
    mvg__recon_filter(&tn, inl, work, &ti);
    work[ti.n_obs / 2].y = (mvg_real)NAN;
    memcpy(keep, work, sizeof keep);
    tu_eb_start(&B, &S);
    tu_arena_open(&ta, mvg__recon_euclidean_ba_inplace_workspace(&ti, NULL));
    assert_status(mvg__recon_euclidean_ba_inplace(&ti, NULL, &B.e, &B.rep, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    assert_memory_equal(keep, work, sizeof keep);
    tu_eb_start(&A, &S);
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

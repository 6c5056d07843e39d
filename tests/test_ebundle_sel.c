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
#include "../src/recon/recon_internal.h"

static rs_scene S;
static mvg_obs noisy[RS_MAXV * RS_MAXP], keep[RS_MAXV * RS_MAXP], work[RS_MAXV * RS_MAXP + 1];
static unsigned char inl[RS_MAXV * RS_MAXP], none[RS_MAXV * RS_MAXP];

typedef struct eb_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];
    unsigned char vok[RS_MAXV], pok[RS_MAXP];
    mvg_euclidean e;
    mvg_recon_ebundle_report rep;
} eb_out;

static eb_out A, B;

/* the outputs of p and q are the same bytes */
static void same(const eb_out *p, const eb_out *q)
{
    assert_memory_equal(p->e.K, q->e.K, sizeof p->e.K);
    assert_memory_equal(p->R, q->R, sizeof p->R);
    assert_memory_equal(p->t, q->t, sizeof p->t);
    assert_memory_equal(p->X, q->X, sizeof p->X);
    assert_memory_equal(p->vok, q->vok, sizeof p->vok);
    assert_memory_equal(p->pok, q->pok, sizeof p->pok);
    assert_memory_equal(&p->rep, &q->rep, sizeof p->rep);
}

/* the start: the truth perturbed (K by a few %, t and X by 1%), view 3 and
 * points 5, 17 not estimated */
static void start(eb_out *p)
{
    mvg_rng rng;
    int k;
    memset(p, 0, sizeof *p);
    p->e.n_views = S.n;
    p->e.n_points = S.m;
    p->e.R = p->R;
    p->e.t = p->t;
    p->e.X = p->X;
    p->e.view_ok = p->vok;
    p->e.point_ok = p->pok;
    memset(p->vok, 1, sizeof p->vok);
    memset(p->pok, 1, sizeof p->pok);
    p->vok[3] = 0;
    p->pok[5] = p->pok[17] = 0;
    memcpy(p->e.K, S.K, sizeof p->e.K);
    p->e.K[0] *= MVG_R(1.02); p->e.K[1] += 5; p->e.K[2] += 8; p->e.K[4] *= MVG_R(0.99); p->e.K[5] -= 6;
    memcpy(p->R, S.R, sizeof(mvg_real) * 9 * (size_t)S.n);
    memcpy(p->t, S.t, sizeof(mvg_real) * 3 * (size_t)S.n);
    memcpy(p->X, S.X, sizeof(mvg_real) * 3 * (size_t)S.m);
    mvg_rng_seed(&rng, 9);
    for (k = 3; k < 3 * S.n; k++) p->t[k] += MVG_R(0.01) * mvg_rng_gauss(&rng);
    for (k = 0; k < 3 * S.m; k++) p->X[k] += MVG_R(0.01) * mvg_rng_gauss(&rng);
}

static int setup(void **state)
{
    mvg_synth_options o;
    mvg_rng rng;
    int k;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 61, 0);
    mvg_rng_seed(&rng, 5);
    for (k = 0; k < S.tracks.n_obs; k++) {
        noisy[k] = S.tracks.obs[k];
        noisy[k].x += mvg_rng_gauss(&rng);
        noisy[k].y += mvg_rng_gauss(&rng);
        inl[k] = (unsigned char)(k % 7 != 3);    /* some observations out */
        if (!inl[k]) noisy[k].x += 60;           /* and they are gross */
    }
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

            start(&A);
            tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&ti, &o));
            assert_ok(mvg_recon_euclidean_ba(&ti, &o, &A.e, &A.rep, &ta.a));
            tu_arena_close(&ta, 0);
            assert_true(A.rep.rms_after < A.rep.rms_before);
            assert_true(A.rep.n_obs_used > 0 && A.rep.n_obs_used < ti.n_obs);
            assert_int_equal(A.rep.cov_ok, cov);

            start(&B);
            tu_arena_open(&ta, qi);
            assert_ok(mvg__recon_euclidean_ba_sel(&tn, inl, &o, &B.e, &B.rep, &ta.a));
            tu_arena_close(&ta, 0);
            same(&A, &B);
            assert_memory_equal(noisy, keep, sizeof keep);      /* input untouched */

            /* one byte short: MVG_ENOMEM, nothing written */
            start(&B);
            tu_arena_open(&ta, qi - 1);
            assert_status(mvg__recon_euclidean_ba_sel(&tn, inl, &o, &B.e, &B.rep, &ta.a),
                          MVG_ENOMEM);
            tu_arena_close(&ta, 0);
            start(&A);
            same(&A, &B);

            /* no selection: the whole list's bundle */
            start(&A);
            tu_arena_open(&ta, mvg_recon_euclidean_ba_workspace(&tn, &o));
            assert_ok(mvg_recon_euclidean_ba(&tn, &o, &A.e, &A.rep, &ta.a));
            tu_arena_close(&ta, 0);
            start(&B);
            tu_arena_open(&ta, qi);
            assert_ok(mvg__recon_euclidean_ba_sel(&tn, NULL, &o, &B.e, &B.rep, &ta.a));
            tu_arena_close(&ta, 0);
            same(&A, &B);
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
    start(&B);
    tu_arena_open(&ta, mvg__recon_euclidean_ba_inplace_workspace(&tn, NULL));
    assert_status(mvg__recon_euclidean_ba_sel(&tn, inl, NULL, &B.e, &B.rep, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    noisy[k] = keep[k];
    start(&A);
    same(&A, &B);
    /* nothing selected: no normalization, nothing written */
    start(&B);
    tu_arena_open(&ta, mvg__recon_euclidean_ba_inplace_workspace(&tn, NULL));
    assert_status(mvg__recon_euclidean_ba_sel(&tn, none, NULL, &B.e, &B.rep, &ta.a),
                  MVG_EDEGENERATE);
    tu_arena_close(&ta, 0);
    same(&A, &B);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_bits),
        cmocka_unit_test(test_refused_input),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}

/* tests/test_api_traps.c - the traps of issue 20 in the pipeline's API:
 * one size query per entry point (mvg_reconstruct_workspace follows the
 * method), the report written on every return (also NULL view_ok/point_ok
 * and other early refusals), and one order of K's standard deviations
 * (mvg_reconstruct_result.K_sd and mvg_model.K_std, filled by
 * mvg_model_from_result). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/kanatani.h"
#include "mvg/model_io.h"

typedef struct {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP], vr[RS_MAXV];
    unsigned char vok[RS_MAXV], pok[RS_MAXP], inl[RS_MAXV * RS_MAXP];
    int vin[RS_MAXV];
    mvg_reconstruct_result res;
} outs;

static void outs_wire(outs *o)
{
    memset(o, 0, sizeof *o);
    o->res.R = o->R;
    o->res.t = o->t;
    o->res.X = o->X;
    o->res.view_ok = o->vok;
    o->res.point_ok = o->pok;
    o->res.view_rms = o->vr;
    o->res.obs_inlier = o->inl;
    o->res.view_inliers = o->vin;
}

static rs_scene S;

static void make_scene(void)
{
    mvg_synth_options so;
    mvg_synth_options_table2(&so);
    so.n_views = 6;
    so.n_points = 40;
    so.sigma = (mvg_real)0.3;
    rs_make(&S, &so, 7, 0);
}

/* mvg_reconstruct sized by mvg_reconstruct_workspace works for every
 * method; the old name gives the same; the Hartley-only query refuses the
 * factorization method. */
static void test_one_query_per_entry(void **state)
{
    static outs O;
    mvg_reconstruct_options o;
    size_t need, hart;
    tu_arena ta;
    int method;
    (void)state;
    make_scene();
    for (method = 0; method < 2; method++) {
        mvg_reconstruct_options_default(&o);
        o.method = method ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
        need = mvg_reconstruct_workspace(&S.tracks, &o);
        assert_true(need > 0 && need != SIZE_MAX);
        assert_int_equal(need, mvg_reconstruct_method_workspace(&S.tracks, &o));
        hart = mvg_reconstruct_uncalibrated_workspace(&S.tracks, &o);
        if (method) assert_int_equal(hart, 0);
        else assert_int_equal(hart, need);
        outs_wire(&O);
        tu_arena_open(&ta, need);
        assert_ok(mvg_reconstruct(&S.tracks, &o, &O.res, NULL, &ta.a));
        tu_arena_close(&ta, 0);
        /* one byte short: a clear MVG_ENOMEM */
        outs_wire(&O);
        tu_arena_open(&ta, need - 1);
        assert_status(mvg_reconstruct(&S.tracks, &o, &O.res, NULL, &ta.a), MVG_ENOMEM);
        tu_arena_close(&ta, 0);
    }
    /* an unknown method: 0 from every query */
    mvg_reconstruct_options_default(&o);
    o.method = 5;
    assert_int_equal(mvg_reconstruct_workspace(&S.tracks, &o), 0);
    assert_int_equal(mvg_reconstruct_uncalibrated_workspace(&S.tracks, &o), 0);
    /* NULL options: the defaults (Hartley) */
    assert_int_equal(mvg_reconstruct_workspace(&S.tracks, NULL),
                     mvg_reconstruct_uncalibrated_workspace(&S.tracks, NULL));
}

static void expect_blank(const mvg_reconstruct_report *r)
{
    assert_int_equal(r->stage, 0);
    assert_int_equal(r->warnings, 0);
    assert_int_equal(r->short_view, -1);
    assert_int_equal(r->identical[0], -1);
    assert_int_equal(r->identical[1], -1);
}

/* Every early refusal writes the whole report. */
static void test_report_always_written(void **state)
{
    static outs O;
    mvg_reconstruct_options o;
    mvg_reconstruct_report rep;
    mvg_kanatani_report kr;
    mvg_kanatani_options ko;
    tu_arena ta;
    int method, which;
    (void)state;
    make_scene();
    tu_arena_open(&ta, mvg_reconstruct_workspace(&S.tracks, NULL) + 4096);
    for (method = 0; method < 3; method++)
        for (which = 0; which < 6; which++) {
            mvg_status st;
            mvg_reconstruct_options_default(&o);
            o.method = method == 2 ? 7 : method;
            o.kanatani_report = &kr;
            outs_wire(&O);
            if (which == 0) O.res.view_ok = NULL;
            if (which == 1) O.res.point_ok = NULL;
            if (which == 2) O.res.R = NULL;
            if (which == 3) O.res.X = NULL;
            memset(&rep, 0x5A, sizeof rep);
            memset(&kr, 0x5A, sizeof kr);
            if (which == 4) st = mvg_reconstruct(NULL, &o, &O.res, &rep, &ta.a);
            else if (which == 5) st = mvg_reconstruct(&S.tracks, &o, &O.res, &rep, NULL);
            else st = mvg_reconstruct(&S.tracks, &o, &O.res, &rep, &ta.a);
            assert_status(st, MVG_EINVAL);
            expect_blank(&rep);
            if (method == 1) assert_int_equal(kr.stage, 0);
            /* the Hartley entry itself */
            if (method == 0 && which < 4) {
                memset(&rep, 0x5A, sizeof rep);
                assert_status(mvg_reconstruct_uncalibrated(&S.tracks, &o, &O.res, &rep, &ta.a), MVG_EINVAL);
                expect_blank(&rep);
            }
            /* Kanatani's entry */
            if (method == 1 && which < 4) {
                mvg_kanatani_options_default(&ko);
                memset(&kr, 0x5A, sizeof kr);
                assert_status(mvg_kanatani_reconstruct(&S.tracks, &ko, &O.res, &kr, &ta.a), MVG_EINVAL);
                assert_int_equal(kr.stage, 0);
                assert_int_equal(kr.daq_poor, 0);
            }
        }
    /* the Hartley entry with the factorization method: refused, reported */
    mvg_reconstruct_options_default(&o);
    o.method = MVG_RECON_METHOD_FACTORIZATION;
    outs_wire(&O);
    memset(&rep, 0x5A, sizeof rep);
    assert_status(mvg_reconstruct_uncalibrated(&S.tracks, &o, &O.res, &rep, &ta.a), MVG_EINVAL);
    expect_blank(&rep);
    /* Kanatani's entry with a bad projective choice */
    mvg_kanatani_options_default(&ko);
    ko.projective = 9;
    memset(&kr, 0x5A, sizeof kr);
    assert_status(mvg_kanatani_reconstruct(&S.tracks, &ko, &O.res, &kr, &ta.a), MVG_EINVAL);
    assert_int_equal(kr.stage, 0);
    tu_arena_close(&ta, 0);
}

/* mvg_model_from_result: the model the writers take, K_std in the
 * result's order (k_u, s, p_u, k_v, p_v), points compacted with their
 * tracks, the verdicts. */
static void test_model_from_result(void **state)
{
    static outs O;
    mvg_reconstruct_options o;
    mvg_reconstruct_report rep;
    mvg_model m;
    tu_arena ta;
    int i, k, n_ok = 0, n_out = 0;
    (void)state;
    make_scene();
    mvg_reconstruct_options_default(&o);
    outs_wire(&O);
    tu_arena_open(&ta, mvg_reconstruct_workspace(&S.tracks, &o));
    assert_ok(mvg_reconstruct(&S.tracks, &o, &O.res, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    assert_true(rep.ebundle.cov_ok);
    assert_ok(mvg_model_from_result(&m, &S.tracks, &o, MVG_OK, &O.res, &rep));
    assert_string_equal(m.status, "MVG_OK");
    assert_int_equal(m.n_views, S.n);
    assert_true(m.has_K_std);
    for (k = 0; k < 5; k++) assert_true(m.K_std[k] == O.res.K_sd[k] && m.K_std[k] > 0);
    for (k = 0; k < 9; k++) assert_true(m.K[k] == O.res.K[k]);
    assert_true(m.rms_px == O.res.rms);
    for (i = 0; i < S.m; i++)
        if (O.pok[i]) {
            assert_int_equal(m.track[n_ok], i);
            for (k = 0; k < 3; k++) assert_true(m.X[3 * n_ok + k] == O.X[3 * i + k]);
            n_ok++;
        }
    assert_int_equal(m.n_points, n_ok);
    for (i = 0; i < S.n; i++) {
        assert_int_equal(m.view_ok[i], O.vok[i]);
        for (k = 0; k < 9; k++) assert_true(m.R[9 * i + k] == O.R[9 * i + k]);
        if (O.vok[i]) assert_int_equal(m.view_inliers[i], O.vin[i]);
    }
    for (k = 0; k < S.tracks.n_obs; k++)
        n_out += O.vok[S.tracks.obs[k].view] && O.pok[S.tracks.obs[k].track] && !O.inl[k];
    assert_true(m.has_inliers);
    assert_int_equal(m.n_outliers, n_out);
    assert_int_equal(m.n_outliers, O.res.n_outliers);
    /* a warning can be added (the CLI's own) */
    k = m.n_warnings;
    assert_ok(mvg_model_add_warning(&m, "extra"));
    assert_int_equal(m.n_warnings, k + 1);
    assert_string_equal(m.warnings[k], "extra");
    mvg_model_free(&m);

    /* a failure: no views, no points, K NaN, the status named */
    assert_ok(mvg_model_from_result(&m, &S.tracks, &o, MVG_EDEGENERATE, &O.res, &rep));
    assert_string_equal(m.status, "MVG_EDEGENERATE");
    assert_int_equal(m.n_points, 0);
    assert_int_equal(m.n_views, 0);
    assert_false(m.has_K_std);
    assert_true(m.K[0] != m.K[0]);
    mvg_model_free(&m);
    /* bad arguments */
    assert_status(mvg_model_from_result(NULL, &S.tracks, &o, MVG_OK, &O.res, &rep), MVG_EINVAL);
    assert_status(mvg_model_from_result(&m, NULL, &o, MVG_OK, &O.res, &rep), MVG_EINVAL);
    assert_status(mvg_model_from_result(&m, &S.tracks, &o, MVG_OK, NULL, &rep), MVG_EINVAL);
    O.res.point_ok = NULL;
    assert_status(mvg_model_from_result(&m, &S.tracks, &o, MVG_OK, &O.res, &rep), MVG_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_query_per_entry),
        cmocka_unit_test(test_report_always_written),
        cmocka_unit_test(test_model_from_result),
    };
    return cmocka_run_group_tests_name("api_traps", tests, NULL, NULL);
}

/* tests/test_kan_report.c - the calibration fields of mvg_reconstruct's
 * report on Kanatani's factorization route (mvg/recon.h,
 * calib_no_selection): the route runs no model selection, so the report
 * says so - calib_model is the constraint set of options.flags (the full K
 * when none), no candidate has figures, nothing is ambiguous - and the K
 * returned is the one that model allows (zero skew, k_u = k_v when
 * forced).  Hartley's route on the same scene is the contrast (selection
 * ran: figures present, calib_no_selection 0).  model.json (src/io) writes
 * the block for both routes, the factorization one with its reason and no
 * candidates. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>
#include <unistd.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/kanatani.h"
#include "mvg/model_io.h"

static rs_scene S;

typedef struct kr_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], C[3 * RS_MAXV], X[3 * RS_MAXP], vr[RS_MAXV];
    unsigned char vok[RS_MAXV], pok[RS_MAXP];
    mvg_reconstruct_result res;
} kr_out;

static kr_out O;

static void out_init(kr_out *p)
{
    memset(p, 0, sizeof *p);
    p->res.R = p->R;
    p->res.t = p->t;
    p->res.C = p->C;
    p->res.X = p->X;
    p->res.view_ok = p->vok;
    p->res.point_ok = p->pok;
    p->res.view_rms = p->vr;
}

/* mvg_reconstruct with method and flags; the report filled with 0x5a
 * bytes first, so that a field the route leaves unwritten shows */
static mvg_status run(const mvg_tracks *t, int method, int flags, mvg_reconstruct_report *rep,
                      mvg_kanatani_report *kr)
{
    mvg_reconstruct_options o;
    tu_arena ta;
    size_t need;
    mvg_status st;
    mvg_reconstruct_options_default(&o);
    o.method = method;
    o.flags = flags;
    o.kanatani_report = kr;
    need = mvg_reconstruct_workspace(t, &o);
    assert_true(need > 0);
    out_init(&O);
    memset(rep, 0x5a, sizeof *rep);
    tu_arena_open(&ta, need);
    st = mvg_reconstruct(t, &o, &O.res, rep, &ta.a);
    tu_arena_close(&ta, 0);
    return st;
}

/* the fields every factorization-route report has, success or failure */
static void check_no_selection(const mvg_reconstruct_report *r, int flags, int index)
{
    int m, k;
    assert_int_equal(r->calib_no_selection, 1);
    assert_int_equal(r->calib_model, flags);
    assert_int_equal(r->calib_index, index);
    assert_int_equal(r->calib_reason, MVG_RECON_CALIB_FORCED);
    assert_int_equal(r->calib_pp_source, MVG_RECON_PP_NONE);
    assert_true(r->calib_pp[0] == 0 && r->calib_pp[1] == 0);
    for (m = 0; m < MVG_RECON_CALIB_MODELS; m++) {   /* absent, not measured */
        const mvg_recon_calib_figures *c = &r->calib[m];
        assert_int_equal(c->tried, 0);
        assert_int_equal(c->flags, 0);
        assert_int_equal(c->n_obs, 0);
        assert_true(c->cost == 0 && c->rms == 0 && c->sigma == 0 && c->chi2 == 0 && c->chi2_limit == 0);
        for (k = 0; k < 9; k++) assert_true(c->K[k] == 0);
    }
    assert_int_equal(r->ambiguous, 0);
    assert_int_equal(r->n_alt, 0);
    assert_true(r->best_cost == 0);
    assert_int_equal(r->warnings & MVG_RECON_W_AMBIGUOUS, 0);
}

static void make_scene(mvg_real sigma, uint64_t seed)
{
    mvg_synth_options so;
    mvg_synth_options_table2(&so);
    so.sigma = sigma;
    rs_make(&S, &so, seed, 0);
}

/* default: the full K, no selection; the K is the route's own (the same
 * bits as mvg_kanatani_reconstruct's); Hartley's route on the same tracks
 * did select (calib_no_selection 0, the full model's figures there) */
static void test_default_full(void **state)
{
    mvg_reconstruct_report r;
    mvg_kanatani_report kr;
    mvg_real K[9];
    int k;
    (void)state;
    make_scene(1, 2);
    assert_ok(run(&S.tracks, MVG_RECON_METHOD_FACTORIZATION, 0, &r, &kr));
    check_no_selection(&r, 0, 0);
    assert_int_equal(r.stage, 3);
    assert_string_equal(mvg_recon_calib_model_name(r.calib_model), "full");
    /* a full K: Table 2's camera has skew and aspect != 1, and the route
     * estimates both (not held) */
    assert_true(O.res.K[1] != 0);
    assert_true(O.res.K[0] != O.res.K[4]);
    assert_true(fabs((double)(O.res.K[1] - S.K[1])) < 0.1 * fabs((double)S.K[4]));
    memcpy(K, O.res.K, sizeof K);
    {   /* the same run through the route's own entry */
        mvg_kanatani_report kr2;
        kr_out *p = &O;
        tu_arena ta;
        size_t need = mvg_kanatani_reconstruct_workspace(&S.tracks, NULL);
        out_init(p);
        tu_arena_open(&ta, need);
        assert_ok(mvg_kanatani_reconstruct(&S.tracks, NULL, &p->res, &kr2, &ta.a));
        tu_arena_close(&ta, 0);
        for (k = 0; k < 9; k++) assert_true(p->res.K[k] == K[k]);
    }
    assert_ok(run(&S.tracks, MVG_RECON_METHOD_HARTLEY, 0, &r, NULL));
    assert_int_equal(r.calib_no_selection, 0);
    assert_int_equal(r.calib[0].tried, 1);
    assert_true(r.calib[0].cost > 0);
    assert_int_not_equal(r.calib_reason, MVG_RECON_CALIB_FORCED);
}

/* forced constraints: the model named is the one the K obeys */
static void test_forced(void **state)
{
    mvg_reconstruct_report r;
    mvg_kanatani_report kr;
    (void)state;
    make_scene(MVG_R(0.5), 3);
    assert_ok(run(&S.tracks, MVG_RECON_METHOD_FACTORIZATION, MVG_RECON_ZERO_SKEW, &r, &kr));
    check_no_selection(&r, MVG_RECON_ZERO_SKEW, 1);
    assert_string_equal(mvg_recon_calib_model_name(r.calib_model), "zero-skew");
    assert_true(O.res.K[1] == 0);
    assert_true(O.res.K[0] != O.res.K[4]);
    assert_ok(run(&S.tracks, MVG_RECON_METHOD_FACTORIZATION, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS,
                  &r, &kr));
    check_no_selection(&r, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS, 2);
    assert_true(O.res.K[1] == 0);
    assert_true(O.res.K[0] == O.res.K[4]);
    /* square pixels alone: off the ladder */
    assert_ok(run(&S.tracks, MVG_RECON_METHOD_FACTORIZATION, MVG_RECON_SQUARE_PIXELS, &r, &kr));
    check_no_selection(&r, MVG_RECON_SQUARE_PIXELS, -1);
    assert_true(O.res.K[0] == O.res.K[4]);
}

/* a failed run still says what the route would have estimated; a call
 * refused at stage 0 (FIXED_PP is Hartley's only) writes the blank report */
static void test_failures(void **state)
{
    mvg_reconstruct_report r;
    mvg_kanatani_report kr;
    mvg_reconstruct_options o;
    mvg_tracks t;
    tu_arena ta;
    (void)state;
    make_scene(MVG_R(0.5), 4);
    t = S.tracks;
    t.n_views = 2;
    t.n_obs = 2 * S.m;   /* the first two views' observations (view-major) */
    assert_int_equal(S.obs[t.n_obs - 1].view, 1);
    assert_status(run(&t, MVG_RECON_METHOD_FACTORIZATION, 0, &r, &kr), MVG_EDEGENERATE);
    check_no_selection(&r, 0, 0);
    mvg_reconstruct_options_default(&o);
    o.method = MVG_RECON_METHOD_FACTORIZATION;
    o.flags = MVG_RECON_FIXED_PP;
    assert_true(mvg_reconstruct_workspace(&S.tracks, &o) == 0);
    out_init(&O);
    memset(&r, 0x5a, sizeof r);
    tu_arena_open(&ta, 1 << 16);
    assert_status(mvg_reconstruct(&S.tracks, &o, &O.res, &r, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
    assert_int_equal(r.stage, 0);
    assert_int_equal(r.calib_no_selection, 0);
    assert_int_equal(r.calib_model, 0);
}

/* the whole file as a string (malloc) */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long n;
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)n + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
    b[n] = 0;
    fclose(f);
    return b;
}

/* model.json: the block on both routes, the factorization's with its
 * reason and no candidates */
static void test_model_json(void **state)
{
    mvg_reconstruct_report r;
    mvg_kanatani_report kr;
    mvg_reconstruct_options o;
    mvg_model m;
    char dir[64], path[96], err[256], *txt, *c;
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/mvg_kan_report_XXXXXX");
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/model.json", dir);
    make_scene(1, 2);
    assert_ok(run(&S.tracks, MVG_RECON_METHOD_FACTORIZATION, 0, &r, &kr));
    mvg_reconstruct_options_default(&o);
    o.method = MVG_RECON_METHOD_FACTORIZATION;
    assert_ok(mvg_model_from_result(&m, &S.tracks, &o, MVG_OK, &O.res, &r));
    assert_true(m.calib == &r);
    assert_ok(mvg_model_write_json(path, &m, err, sizeof err));
    mvg_model_free(&m);
    txt = slurp(path);
    assert_non_null(strstr(txt, "\"calibration_model\": \"full\""));
    c = strstr(txt, "\"calibration\": {");
    assert_non_null(c);
    assert_non_null(strstr(c, "\"free\": [\"k_u\", \"skew\", \"p_u\", \"k_v\", \"p_v\"]"));
    assert_non_null(strstr(c, "\"reason\": \"no selection: the factorization route"));
    assert_non_null(strstr(c, "\"candidates\": [],"));
    assert_non_null(strstr(c, "\"ambiguous\": false, \"best_cost_px2\": null, \"alternatives\": []}"));
    free(txt);
    /* Hartley's: a candidate with figures */
    assert_ok(run(&S.tracks, MVG_RECON_METHOD_HARTLEY, 0, &r, NULL));
    mvg_reconstruct_options_default(&o);
    assert_ok(mvg_model_from_result(&m, &S.tracks, &o, MVG_OK, &O.res, &r));
    assert_ok(mvg_model_write_json(path, &m, err, sizeof err));
    mvg_model_free(&m);
    txt = slurp(path);
    c = strstr(txt, "\"calibration\": {");
    assert_non_null(c);
    assert_null(strstr(c, "no selection"));
    assert_non_null(strstr(c, "\"candidates\": [\n      {\"model\": \"full\""));
    free(txt);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_full),
        cmocka_unit_test(test_forced),
        cmocka_unit_test(test_failures),
        cmocka_unit_test(test_model_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

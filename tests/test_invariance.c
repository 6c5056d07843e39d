/* tests/test_invariance.c - the reconstruction's promises on both routes
 * (issue 19 items 2-4):
 *  - invariance to image units and origin (tracks.h "any origin"): the
 *    Table 2 tracks scaled by 2^k (k from -40 to 40 in strides) and
 *    shifted (up to 1e9 in double) give the same reconstruction up to a
 *    similarity, K scaled (and its principal point shifted) alike;
 *  - the same status from both methods for too few tracks, and a size
 *    query that does not refuse that input;
 *  - every option of every stage refused with MVG_EINVAL before any
 *    work (the progress callback is never called), the size query 0. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/horn.h"
#include "mvg/kanatani.h"

#define IS_DOUBLE (sizeof(mvg_real) == 8)

static rs_scene S;

typedef struct run_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];
    unsigned char vok[RS_MAXV], pok[RS_MAXP];
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
} run_out;

static run_out REF, OUT;

/* Delta_1 of Hartley §11: RMS 3-D error after Horn's similarity */
static double delta1(const run_out *o)
{
    static mvg_real A[3 * RS_MAXP], B[3 * RS_MAXP];
    unsigned char buf[4096];
    mvg_arena a;
    mvg_real rms = -1;
    int j, k, n = 0;
    for (j = 0; j < S.m; j++) {
        if (!o->pok[j]) continue;
        for (k = 0; k < 3; k++) {
            A[3 * n + k] = o->X[3 * j + k];
            B[3 * n + k] = S.X[3 * j + k];
        }
        n++;
    }
    assert_true(mvg_horn_workspace() <= sizeof buf);
    mvg_arena_init(&a, buf, sizeof buf);
    assert_ok(mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE, NULL, NULL, NULL, &rms, &a));
    return (double)rms;
}

static mvg_status run(const mvg_tracks *t, const mvg_reconstruct_options *o, run_out *out)
{
    tu_arena ta;
    size_t need = mvg_reconstruct_method_workspace(t, o);
    mvg_status st;
    assert_true(need > 0);
    memset(&out->res, 0, sizeof out->res);
    out->res.R = out->R; out->res.t = out->t; out->res.X = out->X;
    out->res.view_ok = out->vok; out->res.point_ok = out->pok;
    tu_arena_open(&ta, need);
    st = mvg_reconstruct(t, o, &out->res, &out->rep, &ta.a);
    tu_arena_close(&ta, 0);
    return st;
}

/* Item 2: scaling by 2^k and shifting, both methods */
static void test_units_and_origin(void **state)
{
    static mvg_obs ob[RS_MAXV * RS_MAXP];
    mvg_synth_options so;
    mvg_tracks t2;
    int m, k, j, pass;
    /* k from -40 to 40 by 16 (and the 20 of the issue); shifts: 1e9 needs
     * double (float's 24 bits would leave ~100 px of a 1e9 coordinate) */
    static const int ks[] = {-40, -24, -8, 8, 20, 24, 40};
    const double shifts_d[] = {1e6, 1e9}, shifts_f[] = {1e3};
    const double *shifts = IS_DOUBLE ? shifts_d : shifts_f;
    int nshift = IS_DOUBLE ? 2 : 1, nk = (int)(sizeof ks / sizeof ks[0]);
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    rs_make(&S, &so, 3, 0);
    for (m = 0; m < 2; m++) {
        mvg_reconstruct_options o;
        double d1r;
        mvg_reconstruct_options_default(&o);
        o.method = m ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
        assert_ok(run(&S.tracks, &o, &REF));
        d1r = delta1(&REF);
        for (pass = 0; pass < nk + nshift; pass++) {
            double sc = pass < nk ? ldexp(1.0, ks[pass]) : 1.0;
            double sh = pass < nk ? 0.0 : shifts[pass - nk], d1, kr, tol;
            mvg_status st;
            t2 = S.tracks;
            for (j = 0; j < S.tracks.n_obs; j++) {
                ob[j] = S.tracks.obs[j];
                ob[j].x = (mvg_real)((double)ob[j].x * sc + sh);
                ob[j].y = (mvg_real)((double)ob[j].y * sc + sh);
            }
            t2.obs = ob;
            st = run(&t2, &o, &OUT);
            if (st != MVG_OK)
                print_error("method %d, x 2^%g + %g: %s at stage %d\n", m, log2(sc), sh,
                            mvg_status_name(st), OUT.rep.stage);
            assert_ok(st);
            d1 = delta1(&OUT);
            kr = (double)OUT.res.K[4] / (double)REF.res.K[4];
            /* a power of two scales every rounding exactly where the
             * normalizations meet it: equal to rounding; a shift costs
             * ~|shift| eps of the coordinates; float: its own spread */
            tol = sh > 0 ? 1e-3 : IS_DOUBLE ? 1e-6 : 1e-3;
            if (!(fabs(d1 - d1r) <= tol * d1r) || !(fabs(kr - sc) <= tol * sc))
                print_error("method %d, x 2^%g + %g: Delta1 %.6e (unscaled %.6e), k_v ratio %.9g\n",
                            m, log2(sc), sh, d1, d1r, kr / sc);
            assert_near(d1, d1r, tol * d1r);
            assert_near(kr, sc, tol * sc);
            /* the principal point moves with the shift */
            assert_near(((double)OUT.res.K[2] - sh) / sc, (double)REF.res.K[2],
                        tol * (double)REF.res.K[4]);
            for (k = 0; k < S.n; k++) assert_int_equal(OUT.vok[k], REF.vok[k]);
        }
    }
}

static int n_progress;
static int count_progress(void *user, int stage)
{
    (void)user;
    (void)stage;
    n_progress++;
    return 0;
}

/* Item 3: 1 track in 3 views, and 7 tracks: MVG_EDEGENERATE from both
 * methods, with a size query that does not refuse the input */
static void test_same_status_few_tracks(void **state)
{
    mvg_obs ob[3 * 7];
    mvg_tracks t;
    int m, v, j, nt;
    (void)state;
    for (nt = 1; nt <= 7; nt += 6) {
        for (v = 0; v < 3; v++)
            for (j = 0; j < nt; j++) {
                mvg_obs *o = &ob[v * nt + j];
                o->view = v;
                o->track = j;
                o->x = (mvg_real)(100 + 10 * j + v);
                o->y = (mvg_real)(50 + 7 * j * j - 3 * v);
            }
        t.n_views = 3;
        t.n_tracks = nt;
        t.n_obs = 3 * nt;
        t.obs = ob;
        for (m = 0; m < 2; m++) {
            mvg_reconstruct_options o;
            mvg_reconstruct_options_default(&o);
            o.method = m ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
            assert_status(run(&t, &o, &OUT), MVG_EDEGENERATE);
        }
    }
}

/* Item 4: one invalid option at a time, both methods: MVG_EINVAL before
 * any stage starts, and a size query of 0 */
typedef void (*spoil_fn)(mvg_reconstruct_options *o);
static void sp_ncand(mvg_reconstruct_options *o) { o->search.n_candidates = -1; }
static void sp_ncand0(mvg_reconstruct_options *o) { o->search.n_candidates = 0; }
static void sp_tries(mvg_reconstruct_options *o) { o->search.max_tries = -1; }
static void sp_sweep(mvg_reconstruct_options *o) { o->search.n_sweep = MVG_RECON_SEARCH_KEEP + 1; }
static void sp_sweep_neg(mvg_reconstruct_options *o) { o->search.n_sweep = -1; }
static void sp_p2e_iter(mvg_reconstruct_options *o) { o->search.p2e.max_iter = 0; }
static void sp_p2e_flags(mvg_reconstruct_options *o) { o->search.p2e.flags = 64; }
static void sp_flags(mvg_reconstruct_options *o) { o->flags = 32; }   /* no constraint (8, 16: FIXED_PU, FIXED_PV) */
static void sp_nfinal(mvg_reconstruct_options *o) { o->n_final = 0; }
static void sp_method(mvg_reconstruct_options *o) { o->method = 7; }
static void sp_proj_iter(mvg_reconstruct_options *o) { o->proj.ransac_iter = 0; }
static void sp_proj_thr(mvg_reconstruct_options *o) { o->proj.inlier_threshold = -1; }
static void sp_proj_nan(mvg_reconstruct_options *o) { o->proj.max_ray_ratio = (mvg_real)NAN; }
static void sp_eb_solver(mvg_reconstruct_options *o) { o->ebundle.solver = 99; }

static void test_options_refused(void **state)
{
    static const struct { const char *name; spoil_fn f; } cases[] = {
        {"search.n_candidates = -1", sp_ncand}, {"search.n_candidates = 0", sp_ncand0},
        {"search.max_tries = -1", sp_tries}, {"search.n_sweep = KEEP + 1", sp_sweep},
        {"search.n_sweep = -1", sp_sweep_neg}, {"search.p2e.max_iter = 0", sp_p2e_iter},
        {"search.p2e.flags = 64", sp_p2e_flags}, {"flags = 32", sp_flags},
        {"n_final = 0", sp_nfinal}, {"method = 7", sp_method},
        {"proj.ransac_iter = 0", sp_proj_iter}, {"proj.inlier_threshold = -1", sp_proj_thr},
        {"proj.max_ray_ratio = NaN", sp_proj_nan}, {"ebundle.solver = 99", sp_eb_solver},
    };
    mvg_synth_options so;
    size_t c;
    int m;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    rs_make(&S, &so, 3, 0);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (m = 0; m < 2; m++) {
            mvg_reconstruct_options o;
            tu_arena ta;
            mvg_status st;
            mvg_reconstruct_options_default(&o);
            o.method = m ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
            o.progress = count_progress;
            cases[c].f(&o);
            n_progress = 0;
            if (mvg_reconstruct_method_workspace(&S.tracks, &o) != 0) {
                print_error("%s, method %d: the size query accepted it\n", cases[c].name, m);
                fail();
            }
            memset(&OUT.res, 0, sizeof OUT.res);
            OUT.res.R = OUT.R; OUT.res.t = OUT.t; OUT.res.X = OUT.X;
            OUT.res.view_ok = OUT.vok; OUT.res.point_ok = OUT.pok;
            tu_arena_open(&ta, 1 << 22);
            st = mvg_reconstruct(&S.tracks, &o, &OUT.res, &OUT.rep, &ta.a);
            tu_arena_close(&ta, 0);
            if (st != MVG_EINVAL || n_progress != 0) {
                print_error("%s, method %d: %s after %d stages\n", cases[c].name, m,
                            mvg_status_name(st), n_progress);
                fail();
            }
        }
    /* and Kanatani's own options, through mvg_kanatani_reconstruct */
    {
        mvg_kanatani_options ko;
        int i;
        for (i = 0; i < 9; i++) {
            tu_arena ta;
            mvg_status st;
            mvg_kanatani_options_default(&ko);
            ko.progress = count_progress;
            switch (i) {
            case 0: ko.fact.tol = -1; break;
            case 1: ko.fact.max_iter = -1; break;
            case 2: ko.fact.ref_view = S.n; break;
            case 3: ko.daq.max_iter = 0; break;
            case 4: ko.daq.rel_tol = 1; break;
            case 5: ko.daq_auto_init = 0; ko.daq.f0 = 0; break;
            case 6: ko.p2e.max_iter = 0; break;
            case 7: ko.search.n_candidates = -1; break;
            default: ko.projective = 5; break;
            }
            n_progress = 0;
            assert_true(mvg_kanatani_reconstruct_workspace(&S.tracks, &ko) == 0);
            memset(&OUT.res, 0, sizeof OUT.res);
            OUT.res.R = OUT.R; OUT.res.t = OUT.t; OUT.res.X = OUT.X;
            OUT.res.view_ok = OUT.vok; OUT.res.point_ok = OUT.pok;
            tu_arena_open(&ta, 1 << 22);
            st = mvg_kanatani_reconstruct(&S.tracks, &ko, &OUT.res, NULL, &ta.a);
            tu_arena_close(&ta, 0);
            if (st != MVG_EINVAL || n_progress != 0) {
                print_error("kanatani option case %d: %s after %d stages\n", i,
                            mvg_status_name(st), n_progress);
                fail();
            }
        }
        /* daq.f0 is not read with daq_auto_init: not refused then */
        mvg_kanatani_options_default(&ko);
        ko.daq.f0 = 0;
        assert_true(mvg_kanatani_reconstruct_workspace(&S.tracks, &ko) > 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_status_few_tracks),
        cmocka_unit_test(test_options_refused),
        cmocka_unit_test(test_units_and_origin),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

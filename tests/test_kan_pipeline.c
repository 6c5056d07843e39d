/* tests/test_kan_pipeline.c - Kanatani's route end to end (factorization,
 * DAQ upgrading, Euclidean bundle): the same optimum as Hartley's route on
 * the Table 2 scene; the Oxford house on its complete tracks. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "support/oxford.h"
#include "mvg/kanatani.h"
#include "mvg/horn.h"
#include "mvg/projfact.h"
#include "support/geomtest.h"

#define IS_DOUBLE (sizeof(mvg_real) == 8)

static rs_scene S;

typedef struct kp_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], C[3 * RS_MAXV], X[3 * 700], vr[RS_MAXV];
    unsigned char vok[RS_MAXV], pok[700];
    mvg_reconstruct_result res;
} kp_out;

static kp_out KO, HO;

static void out_init(kp_out *p)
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

/* RMS 3-D distance after the best similarity (Horn), over the ok points */
static double horn_rms(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok)
{
    mvg_real *A = malloc(sizeof(mvg_real) * 3 * (size_t)m), *B = malloc(sizeof(mvg_real) * 3 * (size_t)m);
    double d;
    assert_non_null(A);
    assert_non_null(B);
    d = tu_delta1(m, Xe, Xt, ok, A, B);
    free(A);
    free(B);
    assert_true(d >= 0);
    return d;
}

static mvg_status run_kanatani(const mvg_tracks *t, const mvg_kanatani_options *o, kp_out *p,
                               mvg_kanatani_report *rep)
{
    tu_arena ta;
    size_t need = mvg_kanatani_reconstruct_workspace(t, o);
    mvg_status st;
    assert_true(need > 0);
    out_init(p);
    tu_arena_open(&ta, need);
    st = mvg_kanatani_reconstruct(t, o, &p->res, rep, &ta.a);
    tu_arena_close(&ta, 0);
    return st;
}

static void print_route(const char *what, const mvg_kanatani_report *kr, const kp_out *p)
{
    printf("%s: projective RMS %.4f px, DAQ %s (%d passes, polished %d) RMS %.3f px%s, f spread "
           "%.3f, start K f %.1f p (%.1f, %.1f), §7 cost %.3g -> %.3g, start RMS %.3f px, "
           "final RMS %.6f px, K k_u %.2f s %.2f p_u %.2f k_v %.2f p_v %.2f\n", what,
           (double)kr->rms_proj, mvg_status_name(kr->daq_status), kr->daq.iterations,
           kr->daq.polished, (double)kr->rms_daq, kr->daq_poor ? " (flagged poor)" : "",
           (double)kr->f_spread, (double)kr->K_start[0], (double)kr->K_start[2],
           (double)kr->K_start[5], (double)kr->p2e.initial_cost, (double)kr->p2e.final_cost,
           (double)kr->rms_start, (double)p->res.rms, (double)p->res.K[0], (double)p->res.K[1],
           (double)p->res.K[2], (double)p->res.K[4], (double)p->res.K[5]);
}

static void hartley_route(const mvg_tracks *t, kp_out *p)
{
    mvg_reconstruct_options ho;
    mvg_reconstruct_report hr;
    tu_arena ta;
    out_init(p);
    mvg_reconstruct_options_default(&ho);
    tu_arena_open(&ta, mvg_reconstruct_workspace(t, &ho));
    assert_ok(mvg_reconstruct_uncalibrated(t, &ho, &p->res, &hr, &ta.a));
    tu_arena_close(&ta, 0);
}

/* The Table 2 scene (15 views x 50 points, sigma = 1) with a camera of the
 * DAQ model (zero skew, unit aspect ratio): Hartley's route and
 * factorization + DAQ + §7 + bundle reach the same optimum (same RMS, K,
 * Delta_1).  Then the Table 2 camera itself (skew -50, aspect 0.9): the
 * figures are printed (the DAQ start is far off; see docs/bench/daq.md). */
static void test_table2_same_optimum(void **state)
{
    mvg_synth_options so;
    mvg_kanatani_report kr;
    double d1h, d1k, dk = 0;
    int k;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    so.skew = 0;
    so.aspect = 1;
    rs_make(&S, &so, 2, 0);
    hartley_route(&S.tracks, &HO);
    assert_ok(run_kanatani(&S.tracks, NULL, &KO, &kr));
    d1h = horn_rms(S.m, HO.X, S.X, HO.pok);
    d1k = horn_rms(S.m, KO.X, S.X, KO.pok);
    for (k = 0; k < 9; k++) {
        double d = fabs((double)(HO.res.K[k] - KO.res.K[k])) / (double)HO.res.K[4];
        if (d > dk) dk = d;
    }
    printf("Table 2 geometry, skew 0, aspect 1, sigma 1, seed 2: Hartley route RMS %.6f px, "
           "Delta1 %.4e; factorization route Delta1 %.4e, K rel diff %.2e\n",
           (double)HO.res.rms, d1h, d1k, dk);
    print_route("  factorization + DAQ + §7 + bundle", &kr, &KO);
    assert_true(KO.res.rms > 0.8 && KO.res.rms < 1.6);          /* ~ sqrt(2) sigma */
    assert_le(fabs((double)(KO.res.rms - HO.res.rms)), 1e-4 * (double)HO.res.rms);
    assert_le(dk, IS_DOUBLE ? 1e-6 : 1e-3);
    assert_le(fabs(d1k - d1h), 0.01 * d1h);
    assert_le(kr.f_spread, 0.1);
    assert_int_equal(kr.daq_poor, 0);
    assert_le(KO.res.rms, kr.rms_start);
    assert_int_equal(KO.res.ref_view, 0);
    for (k = 0; k < 9; k++) assert_near(KO.R[k], k % 4 == 0 ? 1 : 0, 0);

    /* The Table 2 camera itself (skew -50, aspect 0.9): off the DAQ model,
     * whose start is then far off and flagged; without the fallback the
     * bundle ends in a wrong basin (and the flag says so), with it (the
     * default: the plane at infinity from the cheiral search on the
     * factorization's projective reconstruction) the route reaches the same
     * optimum as Hartley's. */
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    rs_make(&S, &so, 2, 0);
    hartley_route(&S.tracks, &HO);
    {
        mvg_kanatani_options ko;
        mvg_kanatani_options_default(&ko);
        ko.search_fallback = 0;
        assert_ok(run_kanatani(&S.tracks, &ko, &KO, &kr));
        print_route("Table 2 camera, no fallback", &kr, &KO);
        /* a wrong basin is always flagged; a flagged start may still be
         * rescued (in float the robust route's last bundle on the inliers
         * reaches the optimum from it) */
        if (KO.res.rms > 2 * HO.res.rms) assert_int_equal(kr.daq_poor, 1);
        assert_int_equal(kr.searched, 0);
    }
    assert_ok(run_kanatani(&S.tracks, NULL, &KO, &kr));
    d1h = horn_rms(S.m, HO.X, S.X, HO.pok);
    d1k = horn_rms(S.m, KO.X, S.X, KO.pok);
    printf("Table 2 camera (skew -50, aspect 0.9), sigma 1, seed 2: Hartley route RMS %.6f px, "
           "Delta1 %.4e; factorization route (search fallback %d) RMS %.6f px, Delta1 %.4e\n",
           (double)HO.res.rms, d1h, kr.searched, (double)KO.res.rms, d1k);
    print_route("  factorization + DAQ (+ fallback) + bundle", &kr, &KO);
    assert_int_equal(kr.daq_poor, 1);
    assert_int_equal(kr.searched, 1);
    assert_le(fabs((double)(KO.res.rms - HO.res.rms)), 1e-4 * (double)HO.res.rms);
    assert_le(fabs(d1k - d1h), 0.01 * d1h);
    assert_near(KO.res.K[1], -50, 2);            /* skew, and the aspect ratio */
    assert_near(KO.res.K[0] / KO.res.K[4], 0.9, 0.01);
}

/* mvg_reconstruct with the method option runs the same route: the same K,
 * RMS and points as mvg_kanatani_reconstruct; with HARTLEY the same as
 * mvg_reconstruct_uncalibrated; an unknown method is refused, and
 * mvg_reconstruct_uncalibrated refuses any method but HARTLEY. */
static void test_pipeline_method_option(void **state)
{
    mvg_synth_options so;
    mvg_kanatani_report kr;
    mvg_reconstruct_options ro;
    mvg_reconstruct_report rr;
    tu_arena ta;
    size_t need;
    int k;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = 1;
    rs_make(&S, &so, 2, 0);
    assert_ok(run_kanatani(&S.tracks, NULL, &KO, &kr));
    mvg_reconstruct_options_default(&ro);
    ro.method = MVG_RECON_METHOD_FACTORIZATION;
    /* the Hartley-only query refuses the method; mvg_reconstruct's own
     * query (and its former name) follows it */
    assert_int_equal(mvg_reconstruct_uncalibrated_workspace(&S.tracks, &ro), 0);
    need = mvg_reconstruct_workspace(&S.tracks, &ro);
    assert_true(need > 0);
    assert_int_equal(mvg_reconstruct_method_workspace(&S.tracks, &ro), need);
    out_init(&HO);
    tu_arena_open(&ta, need);
    assert_status(mvg_reconstruct_uncalibrated(&S.tracks, &ro, &HO.res, &rr, &ta.a), MVG_EINVAL);
    assert_ok(mvg_reconstruct(&S.tracks, &ro, &HO.res, &rr, &ta.a));
    tu_arena_close(&ta, 0);
    for (k = 0; k < 9; k++) assert_true(HO.res.K[k] == KO.res.K[k]);
    for (k = 0; k < 3 * S.m; k++) assert_true(HO.X[k] == KO.X[k]);
    assert_true(HO.res.rms == KO.res.rms);
    assert_int_equal(rr.stage, 3);
    assert_true(rr.rms_stage6 == kr.rms_final);
    assert_int_equal(rr.ebundle.iterations, kr.ebundle.iterations);
    /* HARTLEY through mvg_reconstruct = mvg_reconstruct_uncalibrated */
    ro.method = MVG_RECON_METHOD_HARTLEY;
    hartley_route(&S.tracks, &KO);
    out_init(&HO);
    tu_arena_open(&ta, mvg_reconstruct_method_workspace(&S.tracks, &ro));
    assert_ok(mvg_reconstruct(&S.tracks, &ro, &HO.res, &rr, &ta.a));
    tu_arena_close(&ta, 0);
    for (k = 0; k < 9; k++) assert_true(HO.res.K[k] == KO.res.K[k]);
    assert_int_equal(rr.stage, 6);
    ro.method = 7;
    assert_int_equal(mvg_reconstruct_method_workspace(&S.tracks, &ro), 0);
    tu_arena_open(&ta, 1 << 16);
    assert_status(mvg_reconstruct(&S.tracks, &ro, &HO.res, &rr, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

static int stop_at_stage_2(void *u, int stage)
{
    (void)u;
    return stage == 2;
}

/* missing data: the factorization refuses it (MVG_EINVAL), the
 * sequential projective stage takes it; bad input; too few views;
 * workspace one byte short */
static void test_inputs(void **state)
{
    static mvg_obs obs[RS_MAXV * RS_MAXP];
    mvg_synth_options so;
    mvg_kanatani_options o;
    mvg_kanatani_report kr;
    mvg_tracks t;
    tu_arena ta;
    size_t need;
    int k, n = 0;
    (void)state;
    mvg_synth_options_table2(&so);
    so.sigma = MVG_R(0.5);
    rs_make(&S, &so, 5, 0);
    for (k = 0; k < S.tracks.n_obs; k++)
        if (!(S.obs[k].view == 3 && S.obs[k].track % 7 == 0)) obs[n++] = S.obs[k];
    t = S.tracks;
    t.obs = obs;
    t.n_obs = n;
    assert_status(run_kanatani(&t, NULL, &KO, &kr), MVG_EINVAL);
    mvg_kanatani_options_default(&o);
    o.projective = MVG_KAN_PROJ_SEQUENTIAL;
    assert_ok(run_kanatani(&t, &o, &KO, &kr));
    printf("sequential projective + DAQ + bundle with missing data: RMS %.3f px, Delta1 %.3e\n",
           (double)KO.res.rms, horn_rms(S.m, KO.X, S.X, KO.pok));
    assert_true(KO.res.rms > 0.4 && KO.res.rms < 0.8);
    assert_le(horn_rms(S.m, KO.X, S.X, KO.pok), 2e-3);
    /* NaN observation */
    memcpy(obs, S.obs, sizeof(mvg_obs) * (size_t)S.tracks.n_obs);
    t.n_obs = S.tracks.n_obs;
    obs[40].x = (mvg_real)NAN;
    assert_status(run_kanatani(&t, NULL, &KO, &kr), MVG_EINVAL);
    assert_int_equal(kr.tracks.bad_obs, 40);
    /* two views */
    t = S.tracks;
    t.n_views = 2;
    t.n_obs = 2 * S.m;
    assert_status(run_kanatani(&t, NULL, &KO, &kr), MVG_EDEGENERATE);
    /* one byte short */
    need = mvg_kanatani_reconstruct_workspace(&S.tracks, NULL);
    out_init(&KO);
    KO.res.K[0] = 42;
    tu_arena_open(&ta, need - 1);
    assert_status(mvg_kanatani_reconstruct(&S.tracks, NULL, &KO.res, &kr, &ta.a), MVG_ENOMEM);
    assert_near(KO.res.K[0], 42, 0);
    tu_arena_close(&ta, 0);
    mvg_kanatani_options_default(&o);
    o.progress = stop_at_stage_2;
    out_init(&KO);
    KO.res.K[0] = 42;
    assert_status(run_kanatani(&S.tracks, &o, &KO, &kr), MVG_ECALLBACK);
    assert_int_equal(kr.stage, 2);
    mvg_kanatani_options_default(&o);
    o.projective = 7;
    /* invalid options: the size query says 0, the run MVG_EINVAL */
    assert_true(mvg_kanatani_reconstruct_workspace(&S.tracks, &o) == 0);
    out_init(&KO);
    tu_arena_open(&ta, need);
    assert_status(mvg_kanatani_reconstruct(&S.tracks, &o, &KO.res, &kr, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

/* The Oxford house, complete tracks only: the tracks seen in all 10 views
 * if at least 20, else the consecutive block of >= 5 views with the most
 * view x point complete observations.  Figures printed; the 3-D error is
 * against house.p3d after the best similarity (Horn). */
static void test_house(void **state)
{
    char dbuf[512];
    const char *d = tu_data_dir("oxford-house", dbuf, sizeof dbuf);
    tu_oxford H;
    mvg_obs *obs;
    mvg_tracks t;
    mvg_kanatani_report kr;
    mvg_real *Xt;
    int *sel, a, b, ba = 0, bb = 0, best = -1, n = 0, j, v, fl, n_all = 0;
    double e3, ext = 0;
    (void)state;
    if (!d) return;
    assert_int_equal(tu_oxford_load(d, &H), 0);
    for (a = 0; a < H.nv; a++)
        for (b = a + 5; b <= H.nv; b++) {
            int c = 0, score;
            for (j = 0; j < H.np; j++) {
                int all = 1;
                for (v = a; v < b && all; v++) all = H.vis[j * H.nv + v];
                c += all;
            }
            score = (b - a == H.nv && c >= 20) ? 1 << 30 : c * (b - a);
            if (score > best) {
                best = score;
                ba = a;
                bb = b;
            }
        }
    for (j = 0; j < H.np; j++) {
        int all = 1;
        for (v = 0; v < H.nv && all; v++) all = H.vis[j * H.nv + v];
        n_all += all;
    }
    sel = malloc(sizeof(int) * (size_t)H.np);
    for (j = 0; j < H.np; j++) {
        int all = 1;
        for (v = ba; v < bb && all; v++) all = H.vis[j * H.nv + v];
        if (all) sel[n++] = j;
    }
    obs = malloc(sizeof(mvg_obs) * (size_t)(n * (bb - ba)));
    Xt = malloc(sizeof(mvg_real) * 3 * (size_t)n);
    for (j = 0; j < n; j++) {
        for (v = ba; v < bb; v++) {
            mvg_obs *o = &obs[j * (bb - ba) + v - ba];
            o->view = v - ba;
            o->track = j;
            o->x = H.x[2 * (sel[j] * H.nv + v)];
            o->y = H.x[2 * (sel[j] * H.nv + v) + 1];
        }
        memcpy(Xt + 3 * j, H.X + 3 * sel[j], 3 * sizeof(mvg_real));
    }
    t.n_views = bb - ba;
    t.n_tracks = n;
    t.n_obs = n * (bb - ba);
    t.obs = obs;
    {
        mvg_real c[3] = {0, 0, 0};
        for (j = 0; j < n; j++)
            for (v = 0; v < 3; v++) c[v] += Xt[3 * j + v] / (mvg_real)n;
        for (j = 0; j < n; j++)
            for (v = 0; v < 3; v++) ext += pow((double)(Xt[3 * j + v] - c[v]), 2);
        ext = sqrt(ext / n);
    }
    printf("Oxford house, largest complete block: views %d-%d, %d points (%d tracks are in all "
           "10 views)\n", ba, bb - 1, n, n_all);
    for (fl = 0; fl < 2; fl++) {
        mvg_kanatani_options o;
        char what[160];
        mvg_kanatani_options_default(&o);
        o.projective = fl ? MVG_KAN_PROJ_SEQUENTIAL : MVG_KAN_PROJ_FACTORIZATION;
        o.flags = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS;
        assert_ok(run_kanatani(&t, &o, &KO, &kr));
        e3 = horn_rms(n, KO.X, Xt, KO.pok);
        snprintf(what, sizeof what, "  %s projective stage, zero skew + square pixels: 3-D error "
                 "after Horn %.4f (%.1f%% of the RMS spread %.3f)",
                 fl ? "sequential" : "factorization", e3, 100 * e3 / ext, ext);
        print_route(what, &kr, &KO);
        assert_le(KO.res.rms, kr.rms_start);
        assert_true(e3 < ext);
    }
    free(sel);
    free(obs);
    free(Xt);
    tu_oxford_free(&H);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table2_same_optimum),
        cmocka_unit_test(test_pipeline_method_option),
        cmocka_unit_test(test_inputs),
        cmocka_unit_test(test_house),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

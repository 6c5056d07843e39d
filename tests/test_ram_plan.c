/* tests/test_ram_plan.c - the small-RAM size queries of the 15 x 50 run
 * (issue 22, session 10) on the inputs that reach the plans' worst cases.
 *
 * Stage 1's plan (src/recon/recon_robust.c, rb_pair_plan) now runs the
 * pair verdict (mvg_pair_degeneracy) where the pair's displacement and
 * distance tables are, dead while it runs, on F's consensus compacted in
 * the match table itself, and keeps the candidate table (rb_cands) in the
 * arena; stage 6's covariance (src/recon/recon_ebundle.c) compacts K's
 * block in place.  A plan that lost a byte it needs shows as MVG_ENOMEM
 * inside a run in an arena of exactly the query, or as a result that
 * differs from the run in a larger arena.  So, for Table 2 scenes of
 * 15 x 50 (the M7 figure's size) and 6 x 30 - clean, with every 17th
 * observation a gross mismatch (few), every 3rd (many: stage 1's RANSACs
 * and verdicts on every candidate pair), planar (every pair a homography:
 * the verdict's homography RANSAC refits on all its matches, the pair
 * plan's largest step), nearly planar with mismatches, and turning about
 * one axis (the calibration ladder goes on past the full model: stage 6's
 * bundle runs above the ladder's copy, the pipeline plan's largest
 * region, which sets the M7 query) - with the
 * default options and the small-RAM ones (both bundles MVG_BA_CG), for
 * stage 1 alone (mvg_recon_projective) and the whole pipeline
 * (mvg_reconstruct_uncalibrated):
 *   - an arena of exactly the query gives the status and the outputs,
 *     byte for byte, of the run in an arena 64 KB larger, its canaries
 *     intact, given back;
 *   - its high-water mark does not pass the query;
 *   - one byte short is MVG_ENOMEM with every output untouched (but the
 *     pipeline's report, which every exit writes, recon.h: stage 0, the
 *     input checks').
 * The queries are computed from the sizes only (mvg_arena_query on the
 * plan): an upper bound for any tracks of those dimensions, which these
 * inputs exercise; the expected results are those of the larger arena,
 * not recorded values.  The common-axis scene at 15 x 50 only (its ladder
 * runs cost most of the suite's time); on the emulated targets (QEMU,
 * ~30x slower) the 15 x 50 small-RAM runs of the many-mismatch and planar
 * scenes only. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/recon.h"
#include "mvg/synth.h"
#include "mvg/rotation.h"

#define NV_MAX 15
#define NP_MAX 50
#define SENT 0x5A
#define EXTRA 65536

enum { SC_CLEAN, SC_FEW, SC_MANY, SC_PLANAR, SC_NEAR_PLANAR, SC_AXIS, SC_COUNT };
static const char *const sc_name[SC_COUNT] = {"clean", "every 17th gross", "every 3rd gross",
                                              "planar", "near-planar, every 17th gross",
                                              "common axis"};

typedef struct scene {
    mvg_real R[9 * NV_MAX], t[3 * NV_MAX], X[3 * NP_MAX];
    mvg_obs obs[NV_MAX * NP_MAX];
    mvg_synth_scene s;
} scene;

static scene SC;

/* Table 2 scene of n x m at 1 px, then the kind's changes: points on a
 * plane (z = 0, re-projected; near-planar: z scaled by 0.02 for the first
 * 40 points) and gross mismatches (150-250 px moves).  Common axis: the
 * points turn about one tilted axis by -30 .. 30 degrees over the views,
 * 4 units from a camera with f 800, zero skew, (330, 250) (as in
 * tests/test_calib_select.c): the full K is not determined, so the
 * calibration ladder runs its models' stages 3-6 with the accepted model
 * held - the pipeline plan's largest region (recon_pipeline.c, pl_alloc) */
static void make_axis(int n, int m, mvg_rng *rng)
{
    static const mvg_real axis[3] = {MVG_R(0.25), MVG_R(1.0), MVG_R(0.45)};
    mvg_real ax[3], nn;
    int i, j, k;
    nn = MVG_M(sqrt)(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    for (k = 0; k < 3; k++) ax[k] = axis[k] / nn;
    for (j = 0; j < m; j++) {
        mvg_real r2;
        do {
            for (k = 0; k < 3; k++) SC.X[3 * j + k] = mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
            r2 = SC.X[3 * j] * SC.X[3 * j] + SC.X[3 * j + 1] * SC.X[3 * j + 1] +
                 SC.X[3 * j + 2] * SC.X[3 * j + 2];
        } while (r2 > 1);
    }
    for (i = 0; i < n; i++) {
        mvg_real w[3], R[9], ang = (MVG_R(-30.0) + MVG_R(60.0) * (mvg_real)i / (mvg_real)(n - 1)) *
                                   MVG_PI / 180;
        for (k = 0; k < 3; k++) w[k] = ang * ax[k];
        assert_ok(mvg_rot_rodrigues(w, R));
        for (j = 0; j < m; j++) {
            const mvg_real *X = SC.X + 3 * j;
            mvg_real c[3];
            mvg_obs *o = &SC.obs[i * m + j];
            for (k = 0; k < 3; k++) c[k] = R[3 * k] * X[0] + R[3 * k + 1] * X[1] + R[3 * k + 2] * X[2];
            c[2] += 4;
            o->view = i;
            o->track = j;
            o->x = (800 * c[0] + 330 * c[2]) / c[2] + MVG_R(0.5) * mvg_rng_gauss(rng);
            o->y = (800 * c[1] + 250 * c[2]) / c[2] + MVG_R(0.5) * mvg_rng_gauss(rng);
        }
    }
}

static void make_scene(int n, int m, int kind, uint64_t seed)
{
    mvg_synth_options so;
    mvg_rng rng;
    int k, i;
    mvg_synth_options_table2(&so);
    so.n_views = n;
    so.n_points = m;
    so.sigma = 1;
    memset(&SC, 0, sizeof SC);
    SC.s.R = SC.R;
    SC.s.t = SC.t;
    SC.s.X = SC.X;
    SC.s.obs = SC.obs;
    mvg_rng_seed(&rng, seed);
    assert_ok(mvg_synth_generate(&so, &rng, &SC.s));
    if (kind == SC_AXIS) make_axis(n, m, &rng);
    if (kind == SC_PLANAR || kind == SC_NEAR_PLANAR)
        for (k = 0; k < n * m; k++) {
            int v = SC.obs[k].view, j = SC.obs[k].track;
            mvg_real Xw[3], Xc[3], u[3];
            if (kind == SC_NEAR_PLANAR && j >= 40) continue;
            Xw[0] = SC.X[3 * j];
            Xw[1] = SC.X[3 * j + 1];
            Xw[2] = kind == SC_NEAR_PLANAR ? MVG_R(0.02) * SC.X[3 * j + 2] : 0;
            for (i = 0; i < 3; i++)
                Xc[i] = SC.R[9 * v + 3 * i] * Xw[0] + SC.R[9 * v + 3 * i + 1] * Xw[1] +
                        SC.R[9 * v + 3 * i + 2] * Xw[2] + SC.t[3 * v + i];
            for (i = 0; i < 3; i++)
                u[i] = SC.s.K[3 * i] * Xc[0] + SC.s.K[3 * i + 1] * Xc[1] + SC.s.K[3 * i + 2] * Xc[2];
            SC.obs[k].x = u[0] / u[2] + mvg_rng_range(&rng, MVG_R(-0.5), MVG_R(0.5));
            SC.obs[k].y = u[1] / u[2] + mvg_rng_range(&rng, MVG_R(-0.5), MVG_R(0.5));
        }
    if (kind == SC_FEW || kind == SC_MANY || kind == SC_NEAR_PLANAR) {
        int step = kind == SC_MANY ? 3 : 17;
        for (k = 0; k < n * m; k += step) {
            SC.obs[k].x += mvg_rng_range(&rng, MVG_R(150.0), MVG_R(250.0));
            SC.obs[k].y -= mvg_rng_range(&rng, MVG_R(150.0), MVG_R(250.0));
        }
    }
}

/* ------------------------------------------------------------- outputs */

/* Everything a run writes, in one block (filled with SENT before a run) */
typedef struct outputs {
    /* stage 1 */
    mvg_real P[12 * NV_MAX], X4[4 * NP_MAX];
    unsigned char pvok[NV_MAX], ppok[NP_MAX], inl[NV_MAX * NP_MAX];
    mvg_recon_projective_report prep;
    /* the pipeline */
    mvg_real R[9 * NV_MAX], t[3 * NV_MAX], X[3 * NP_MAX], vrms[NV_MAX];
    unsigned char vok[NV_MAX], pok[NP_MAX];
    mvg_real K[9], K_sd[5], rms;
    mvg_reconstruct_report rep;
} outputs;

static outputs OUT, REF;

static void out_fill(void) { memset(&OUT, SENT, sizeof OUT); }

static int out_untouched(void)
{
    const unsigned char *b = (const unsigned char *)&OUT;
    size_t i;
    for (i = 0; i < sizeof OUT; i++)
        if (b[i] != SENT) return 0;
    return 1;
}

static void small_ram(mvg_reconstruct_options *o, int cg)
{
    mvg_reconstruct_options_default(o);
    if (cg) {
        o->proj.solver = MVG_BA_CG;
        o->ebundle.solver = MVG_BA_CG;
    }
}

static mvg_status run_proj(const mvg_reconstruct_options *o, mvg_arena *a)
{
    mvg_projective p;
    p.n_views = SC.s.tracks.n_views;
    p.n_points = SC.s.tracks.n_tracks;
    p.P = OUT.P;
    p.X = OUT.X4;
    p.view_ok = OUT.pvok;
    p.point_ok = OUT.ppok;
    return mvg_recon_projective(&SC.s.tracks, &o->proj, &p, OUT.inl, &OUT.prep, a);
}

static mvg_status run_recon(const mvg_reconstruct_options *o, mvg_arena *a)
{
    mvg_reconstruct_result res;
    mvg_status st;
    memset(&res, 0, sizeof res);
    res.R = OUT.R;
    res.t = OUT.t;
    res.X = OUT.X;
    res.view_ok = OUT.vok;
    res.point_ok = OUT.pok;
    res.view_rms = OUT.vrms;
    st = mvg_reconstruct_uncalibrated(&SC.s.tracks, o, &res, &OUT.rep, a);
    if (st == MVG_OK) {
        memcpy(OUT.K, res.K, sizeof OUT.K);
        memcpy(OUT.K_sd, res.K_sd, sizeof OUT.K_sd);
        OUT.rms = res.rms;
    }
    return st;
}

typedef mvg_status (*run_fn)(const mvg_reconstruct_options *, mvg_arena *);

/* The three checks of the header for one scene, options and routine
 * (pipeline: its report is written on every exit) */
static void check_plan(const char *what, size_t q, run_fn run, const mvg_reconstruct_options *o,
                       int pipeline)
{
    tu_arena t;
    mvg_status st_ref, st;
    if (q == 0 || q == SIZE_MAX) {
        print_error("%s: query %zu\n", what, q);
        fail();
    }
    /* the reference: 64 KB more than the query */
    out_fill();
    tu_arena_open(&t, q + EXTRA);
    st_ref = run(o, &t.a);
    tu_arena_close(&t, 0);
    if (st_ref == MVG_ENOMEM) {
        print_error("%s: MVG_ENOMEM with %zu bytes\n", what, q + EXTRA);
        fail();
    }
    memcpy(&REF, &OUT, sizeof REF);
    /* exactly the query: the same status and bytes, the peak within it */
    out_fill();
    tu_arena_open(&t, q);
    st = run(o, &t.a);
    if (st != st_ref) {
        print_error("%s: %s with the query's %zu bytes, %s with more\n", what, mvg_status_name(st),
                    q, mvg_status_name(st_ref));
        fail();
    }
    assert_le(mvg_arena_high_water(&t.a), q);
    tu_arena_close(&t, 0);
    if (memcmp(&OUT, &REF, sizeof OUT) != 0) {
        print_error("%s: the outputs in an arena of the query differ from those in a larger one\n",
                    what);
        fail();
    }
    /* one byte short */
    out_fill();
    tu_arena_open(&t, q - 1);
    st = run(o, &t.a);
    if (st != MVG_ENOMEM) {
        print_error("%s: %s with %zu bytes (query %zu), expected MVG_ENOMEM\n", what,
                    mvg_status_name(st), q - 1, q);
        fail();
    }
    if (pipeline) {
        assert_int_equal(OUT.rep.stage, 0);          /* refused before stage 1 */
        memset(&OUT.rep, SENT, sizeof OUT.rep);
    }
    if (!out_untouched()) {
        print_error("%s: MVG_ENOMEM wrote an output\n", what);
        fail();
    }
    tu_arena_close(&t, 0);
}

static void check_size(int n, int m, uint64_t seed)
{
    int kind, cg;
    char what[160];
    for (kind = 0; kind < SC_COUNT; kind++) {
#if defined(__arm__)
        if (kind != SC_MANY && kind != SC_PLANAR) continue;
#endif
        if (kind == SC_AXIS && n != 15) continue;         /* the M7 figure's size only */
        make_scene(n, m, kind, seed + (uint64_t)kind);
        for (cg = 0; cg < 2; cg++) {
#if defined(__arm__)
            if (!cg) continue;
#endif
            mvg_reconstruct_options o;
            small_ram(&o, cg);
            snprintf(what, sizeof what, "%d x %d %s, %s: stage 1", n, m, sc_name[kind],
                     cg ? "small-RAM" : "default");
            check_plan(what, mvg_recon_projective_workspace(&SC.s.tracks, &o.proj), run_proj, &o, 0);
            snprintf(what, sizeof what, "%d x %d %s, %s: pipeline", n, m, sc_name[kind],
                     cg ? "small-RAM" : "default");
            check_plan(what, mvg_reconstruct_uncalibrated_workspace(&SC.s.tracks, &o), run_recon, &o,
                       1);
            /* the common axis: the ladder ran past the full model (REF is
             * the larger arena's run) */
            if (kind == SC_AXIS) assert_true(REF.rep.calib[1].tried);
        }
    }
}

static void test_15x50(void **state)
{
    (void)state;
    check_size(15, 50, 11);
}

static void test_6x30(void **state)
{
    (void)state;
#if defined(__arm__)
    skip();
#endif
    check_size(6, 30, 23);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_15x50),
        cmocka_unit_test(test_6x30),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

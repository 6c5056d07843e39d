/* tests/test_target_e2e.c - end-to-end uncalibrated reconstruction of a
 * small synthetic scene (Hartley §11 Table 2 set-up, fewer views), small
 * enough to run on the emulated Cortex-M targets (make check-qemu) as well
 * as natively; the larger pipeline tests live in test_recon_pipeline.c,
 * which is native-only (it reads the Oxford house).  Skips, saying so,
 * until the pipeline (mvg_reconstruct_uncalibrated, mvg/recon.h) exists.
 *
 * Checks the solution itself: the calibration against the scene's K and
 * the reprojection RMS against the noise level, with tolerances scaled by
 * MVG_EPS for noise-free data. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/synth.h"
#if defined(__has_include)
#if __has_include("mvg/recon.h")
#include "mvg/recon.h"
#endif
#endif

#define NV 8
#define NP 40

#ifdef MVG_RECON_W_COMMON_AXIS
typedef struct e2e {
    mvg_synth_options o;
    mvg_synth_scene s;
    mvg_real R[9 * NV], t[3 * NV], X[3 * NP];
    mvg_obs obs[NV * NP];
    mvg_real Rr[9 * NV], tr[3 * NV], Xr[3 * NP], view_rms[NV];
    unsigned char view_ok[NV], point_ok[NP];
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
} e2e;

static e2e E; /* large: keep it off the target's stack */

/* ||K/K33 - Kt/Kt33||_F / ||Kt/Kt33||_F */
static double k_err(const mvg_real *K, const mvg_real *Kt)
{
    double num = 0, den = 0;
    int i;
    for (i = 0; i < 9; i++) {
        double a = (double)K[i] / (double)K[8], b = (double)Kt[i] / (double)Kt[8];
        num += (a - b) * (a - b);
        den += b * b;
    }
    return sqrt(num / den);
}

static mvg_status run(double sigma, uint64_t seed)
{
    mvg_reconstruct_options ro;
    mvg_rng rng;
    tu_arena ta;
    mvg_status st;
    mvg_synth_options_table2(&E.o);
    E.o.n_views = NV;
    E.o.n_points = NP;
    E.o.sigma = (mvg_real)sigma;
    memset(&E.s, 0, sizeof E.s);
    E.s.R = E.R;
    E.s.t = E.t;
    E.s.X = E.X;
    E.s.obs = E.obs;
    mvg_rng_seed(&rng, seed);
    assert_ok(mvg_synth_generate(&E.o, &rng, &E.s));
    mvg_reconstruct_options_default(&ro);
    memset(&E.res, 0, sizeof E.res);
    E.res.R = E.Rr;
    E.res.t = E.tr;
    E.res.X = E.Xr;
    E.res.view_ok = E.view_ok;
    E.res.point_ok = E.point_ok;
    E.res.view_rms = E.view_rms;
    tu_arena_open(&ta, mvg_reconstruct_uncalibrated_workspace(&E.s.tracks, &ro));
    st = mvg_reconstruct_uncalibrated(&E.s.tracks, &ro, &E.res, &E.rep, &ta.a);
    tu_arena_close(&ta, 0);
    return st;
}

/* Noise-free: the truth, to working precision (scaled by the image size). */
static void test_e2e_exact(void **state)
{
    int i;
    (void)state;
    assert_ok(run(0.0, 1));
    assert_le(k_err(E.res.K, E.s.K), TOL(1e3));
    assert_le(E.res.rms, TOL(1e3) * (double)E.o.k_v);
    for (i = 0; i < NV; i++) assert_true(E.view_ok[i]);
}

/* 1 px of noise: the RMS reprojection error of the maximum-likelihood fit
 * is sigma sqrt(2) sqrt(1 - dof / (2 n m)) for sqrt(dx^2 + dy^2); K within
 * 1% (Hartley Table 2 reaches ~1e-3 at 15 views). */
static void test_e2e_noisy(void **state)
{
    double dof = 5 + 6.0 * (NV - 1) - 1 + 3.0 * NP, expect;
    (void)state;
    assert_ok(run(1.0, 2));
    expect = sqrt(2.0) * sqrt(1.0 - dof / (2.0 * NV * NP));
    assert_le(k_err(E.res.K, E.s.K), 1e-2);
    assert_le(fabs((double)E.res.rms - expect), 0.25 * expect);
}
#else
static void test_e2e_absent(void **state)
{
    (void)state;
    printf("[  SKIP    ] mvg_reconstruct_uncalibrated (mvg/recon.h) not in this tree\n");
    skip();
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
#ifdef MVG_RECON_W_COMMON_AXIS
        cmocka_unit_test(test_e2e_exact),
        cmocka_unit_test(test_e2e_noisy),
#else
        cmocka_unit_test(test_e2e_absent),
#endif
    };
    return cmocka_run_group_tests_name("target_e2e", tests, NULL, NULL);
}

/* tests/test_digest.c - the reproducibility digest (tests/support/digest.h,
 * issue 23) fails when it should: FNV-1a 64 against its published test
 * vectors, the stated byte order and canonical NaN, exact value lines, and
 * on a real reconstruction (Hartley Table 1 scene, sigma 1 px) every real
 * output perturbed by one ulp - each R, t, C, X, view RMS, K, K_sd, the RMS
 * and a selection of the report's fields - and every counter and flag
 * changed by one: each changes the digest, the value lines differ in
 * exactly the output perturbed, and restoring it restores the digest.
 * Runs natively and on the emulated targets (make check-qemu). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/digest.h"
#include "mvg/synth.h"

#define IS_FLOAT (sizeof(mvg_real) == 4)

/* ------------------------------------------------------------ the hash */

static void test_fnv_vectors(void **state)
{
    (void)state;
    /* FNV-1a 64 test vectors (Fowler, Noll, Vo; draft-eastlake-fnv) */
    assert_true(dg_fnv1a(DG_FNV_OFFSET, "", 0) == 0xcbf29ce484222325u);
    assert_true(dg_fnv1a(DG_FNV_OFFSET, "a", 1) == 0xaf63dc4c8601ec8cu);
    assert_true(dg_fnv1a(DG_FNV_OFFSET, "foobar", 6) == 0x85944171f73967e8u);
}

static void test_hex(void **state)
{
    char h[17];
    (void)state;
    dg_hex64(0x0123456789abcdefu, h);
    assert_string_equal(h, "0123456789abcdef");
}

/* a value's bytes go in least significant first, whatever the host */
static void test_byte_order(void **state)
{
    dg_state d;
    mvg_real one = 1;
    int v = -2;
    unsigned char dbl[8] = {0, 0, 0, 0, 0, 0, 0xf0, 0x3f}, flt[4] = {0, 0, 0x80, 0x3f};
    unsigned char i32[4] = {0xfe, 0xff, 0xff, 0xff};
    (void)state;
    dg_init(&d, "x", NULL, NULL);
    dg_reals(&d, "one", -1, &one, 1);
    assert_true(d.h == (IS_FLOAT ? dg_fnv1a(DG_FNV_OFFSET, flt, 4) : dg_fnv1a(DG_FNV_OFFSET, dbl, 8)));
    dg_init(&d, "x", NULL, NULL);
    dg_ints(&d, "v", -1, &v, 1);
    assert_true(d.h == dg_fnv1a(DG_FNV_OFFSET, i32, 4));
}

static uint64_t digest_of(mvg_real x)
{
    dg_state d;
    dg_init(&d, "x", NULL, NULL);
    dg_reals(&d, "x", -1, &x, 1);
    return d.h;
}

/* every NaN is one NaN; -0 and +0 are not the same answer */
static void test_canonical(void **state)
{
    volatile mvg_real zero = 0;
    mvg_real nan1 = zero / zero, nan2 = -nan1, nan3, pz = 0, nz = -pz;
#ifdef MVG_REAL_FLOAT
    uint32_t b = 0x7fa00001u;     /* a signalling NaN with a payload */
#else
    uint64_t b = 0x7ff4000000000001u;
#endif
    (void)state;
    memcpy(&nan3, &b, sizeof nan3);
    assert_true(nan1 != nan1 && nan3 != nan3);
    assert_true(digest_of(nan1) == digest_of(nan2));
    assert_true(digest_of(nan1) == digest_of(nan3));
    assert_true(dg_real_bits(nan3) == (IS_FLOAT ? 0x7fc00000u : 0x7ff8000000000000u));
    assert_true(digest_of(pz) != digest_of(nz));
}

static void fmt_is(mvg_real x, const char *expect)
{
    char out[40];
    size_t n = dg_format_real(x, out);
    assert_string_equal(out, expect);
    assert_int_equal(n, strlen(expect));
}

static void test_format(void **state)
{
    volatile mvg_real zero = 0;
    (void)state;
    fmt_is(MVG_R(1.0), "0x1p+0");
    fmt_is(MVG_R(1.5), "0x1.8p+0");
    fmt_is(MVG_R(-0.0), "-0x0p+0");
    fmt_is(MVG_R(0.0), "0x0p+0");
    fmt_is(MVG_R(-1800.0), "-0x1.c2p+10");
    fmt_is(MVG_R(0.75), "0x1.8p-1");
    fmt_is(MVG_R(1.0) / zero, "inf");
    fmt_is(-MVG_R(1.0) / zero, "-inf");
    fmt_is(zero / zero, "nan");
#ifdef MVG_REAL_FLOAT
    fmt_is(MVG_R(0.1), "0x1.99999ap-4");
    fmt_is(FLT_MIN, "0x1p-126");
    fmt_is(FLT_MIN / 8, "0x0.2p-126");
    fmt_is(FLT_MAX, "0x1.fffffep+127");
#else
    fmt_is(MVG_R(0.1), "0x1.999999999999ap-4");
    fmt_is(DBL_MIN, "0x1p-1022");
    fmt_is(DBL_MIN / 4503599627370496.0, "0x0.0000000000001p-1022");
    fmt_is(DBL_MAX, "0x1.fffffffffffffp+1023");
#endif
}

/* ---------------------------------------- a reconstruction, perturbed */

#define NV 3
#define NP 50
#define MAXL 260
#define LW 320

static mvg_real sR[9 * NV], st_[3 * NV], sX[3 * NP];
static mvg_obs sobs[NV * NP];
static mvg_real rR[9 * NV], rt[3 * NV], rC[3 * NV], rX[3 * NP], rrms[NV];
static unsigned char vok[NV], pok[NP], oin[NV * NP];
static int vin[NV];
static mvg_reconstruct_result res;
static mvg_reconstruct_report rep;
static mvg_status status;

static char lines[2][MAXL][LW];
static int nlines[2], overflow;

static void collect(void *user, const char *line)
{
    int *which = (int *)user;
    if (nlines[*which] >= MAXL || strlen(line) >= LW) { overflow = 1; return; }
    strcpy(lines[*which][nlines[*which]++], line);
}

static uint64_t digest_now(int which)
{
    dg_state d;
    static int w[2] = {0, 1};
    if (which >= 0) nlines[which] = 0;
    dg_init(&d, "t1", which >= 0 ? collect : NULL, which >= 0 ? &w[which] : NULL);
    return dg_reconstruction(&d, status, &res, &rep, NV, NP, NV * NP);
}

static int setup_scene(void **state)
{
    mvg_synth_options so;
    mvg_synth_scene s;
    mvg_reconstruct_options ro;
    mvg_rng rng;
    tu_arena ta;
    (void)state;
    mvg_synth_options_table1(&so);
    so.sigma = 1;
    memset(&s, 0, sizeof s);
    s.R = sR;
    s.t = st_;
    s.X = sX;
    s.obs = sobs;
    mvg_rng_seed(&rng, 2);
    if (mvg_synth_generate(&so, &rng, &s) != MVG_OK || so.n_views != NV || so.n_points != NP)
        return -1;
    mvg_reconstruct_options_default(&ro);
    memset(&res, 0, sizeof res);
    memset(&rep, 0, sizeof rep);
    res.R = rR;
    res.t = rt;
    res.C = rC;
    res.X = rX;
    res.view_ok = vok;
    res.point_ok = pok;
    res.view_rms = rrms;
    res.obs_inlier = oin;
    res.view_inliers = vin;
    tu_arena_open(&ta, mvg_reconstruct_method_workspace(&s.tracks, &ro));
    status = mvg_reconstruct(&s.tracks, &ro, &res, &rep, &ta.a);
    tu_arena_close(&ta, 0);
    return status == MVG_OK ? 0 : -1;
}

/* one ulp up (away from zero for negatives: the next representable value
 * in magnitude; from 0, the least subnormal) */
static void ulp_step(mvg_real *x, int dir)
{
#ifdef MVG_REAL_FLOAT
    uint32_t b;
#else
    uint64_t b;
#endif
    memcpy(&b, x, sizeof b);
    if (dir > 0) b++;
    else b--;
    memcpy(x, &b, sizeof b);
}

static uint64_t base_digest;

/* the name the line of a perturbed output starts with */
static int line_is(const char *line, const char *name)
{
    size_t n = strlen(name);
    return strncmp(line, "t1 ", 3) == 0 && strncmp(line + 3, name, n) == 0 && line[3 + n] == ' ';
}

/* lines 0 and 1 differ in exactly one line, the one named */
static void only_line_differs(const char *name)
{
    int i, ndiff = 0, at = -1;
    assert_false(overflow);
    assert_int_equal(nlines[0], nlines[1]);
    for (i = 0; i < nlines[0]; i++)
        if (strcmp(lines[0][i], lines[1][i]) != 0) { ndiff++; at = i; }
    if (ndiff != 1 || !line_is(lines[1][at], name))
        print_error("perturbed %s: %d lines differ, last: %s\n", name, ndiff,
                    at >= 0 ? lines[1][at] : "(none)");
    assert_int_equal(ndiff, 1);
    assert_true(line_is(lines[1][at], name));
}

/* perturb x by one ulp (each direction), check, restore */
static void check_real(mvg_real *x, const char *name)
{
    int dir;
    mvg_real keep = *x;
    for (dir = 1; dir >= -1; dir -= 2) {
        if (*x == 0 && dir < 0) continue;       /* below +0 is -NaN-ish bits */
        ulp_step(x, dir);
        assert_true(*x != keep);
        assert_true(digest_now(-1) != base_digest);
        if (name) {
            digest_now(1);
            only_line_differs(name);
        }
        *x = keep;
        assert_true(digest_now(-1) == base_digest);
    }
}

static void check_int(int *v, const char *name)
{
    int keep = *v;
    *v = keep + 1;
    assert_true(digest_now(-1) != base_digest);
    digest_now(1);
    only_line_differs(name);
    *v = keep;
    assert_true(digest_now(-1) == base_digest);
}

static void test_perturb_result(void **state)
{
    int i, k;
    char name[32];
    (void)state;
    base_digest = digest_now(0);
    assert_true(digest_now(-1) == base_digest);   /* a digest of the same is the same */
    assert_false(overflow);
    assert_true(nlines[0] > 100);
    /* every real of the result */
    for (k = 0; k < 9; k++) check_real(&res.K[k], k == 0 ? "K" : NULL);
    for (k = 0; k < 5; k++) check_real(&res.K_sd[k], k == 4 ? "K_sd" : NULL);
    check_real(&res.rms, "rms");
    for (i = 0; i < NV; i++) {
        for (k = 0; k < 9; k++) { sprintf(name, "R[%d]", i); check_real(&rR[9 * i + k], name); }
        for (k = 0; k < 3; k++) { sprintf(name, "t[%d]", i); check_real(&rt[3 * i + k], name); }
        for (k = 0; k < 3; k++) { sprintf(name, "C[%d]", i); check_real(&rC[3 * i + k], name); }
        sprintf(name, "view_rms[%d]", i);
        check_real(&rrms[i], name);
    }
    for (i = 0; i < NP; i++)
        for (k = 0; k < 3; k++) { sprintf(name, "X[%d]", i); check_real(&rX[3 * i + k], i % 10 == 7 ? name : NULL); }
    check_int(&res.ref_view, "ref_view");
    check_int(&res.n_outliers, "n_outliers");
    check_int(&vin[NV - 1], "view_inliers");
    check_real(&res.noise_px, "noise_px");
    check_real(&res.threshold_px, "threshold_px");
    /* the flags */
    vok[1] ^= 1u;
    assert_true(digest_now(-1) != base_digest);
    vok[1] ^= 1u;
    pok[NP - 1] ^= 1u;
    digest_now(1);
    only_line_differs("point_ok");
    pok[NP - 1] ^= 1u;
    oin[17] ^= 1u;
    digest_now(1);
    only_line_differs("obs_inlier");
    oin[17] ^= 1u;
    assert_true(digest_now(-1) == base_digest);
    /* the status */
    status = MVG_ENOCONV;
    assert_true(digest_now(-1) != base_digest);
    status = MVG_OK;
    assert_true(digest_now(-1) == base_digest);
}

static void test_perturb_report(void **state)
{
    int keep;
    unsigned ukeep;
    (void)state;
    base_digest = digest_now(0);
    check_real(&rep.p2e_cost, "rep.p2e_cost");
    check_real(&rep.rms_stage5, "rep.rms_stage5");
    check_real(&rep.rms_stage6, "rep.rms_stage6");
    check_real(&rep.kinf_null_ratio, "rep.kinf_null_ratio");
    check_real(&rep.common_axis[2], "rep.common_axis");
    check_real(&rep.axis_spread_deg, "rep.axis_spread_deg");
    check_real(&rep.proj.rms_before, "rep.proj.rms_before");
    check_real(&rep.proj.rms_after, "rep.proj.rms_after");
    check_real(&rep.cheiral.margin[1], "rep.cheiral.margin");
    check_real(&rep.cheiral.v[1][2], "rep.cheiral.v[1]");
    check_real(&rep.search.best_cost, "rep.search.best_cost");
    check_real(&rep.search.kept_K[MVG_RECON_SEARCH_KEEP - 1][8], "rep.search.kept_K[7]");
    check_real(&rep.search.kept_cost[0], "rep.search.kept_cost[0]");
    check_real(&rep.ebundle.rms_after, "rep.ebundle.rms_after");
    check_real(&rep.ebundle.sigma, "rep.ebundle.sigma");
    check_real(&rep.ebundle.k_sd[2], "rep.ebundle.k_sd");
    check_real(&rep.ebundle.k_weak_dir[4], "rep.ebundle.k_weak_dir");
    check_real(&rep.ebundle.k_corr_min_eig, "rep.ebundle.k_corr_min_eig");
    check_int(&rep.stage, "rep.stage");
    check_int(&rep.tracks.max_track_len, "rep.tracks");
    check_int(&rep.identical[1], "rep.identical");
    check_int(&rep.proj.n_obs_used, "rep.proj.n_obs_used");
    check_int(&rep.proj.ba_iterations, "rep.proj.ba_iterations");
    check_int(&rep.cheiral.lp_iterations[0], "rep.cheiral.lp_iterations");
    check_int(&rep.cheiral.n_rows, "rep.cheiral.n_rows");
    check_int(&rep.search.tried, "rep.search.tried");
    check_int(&rep.search.n_kept, "rep.search.n_kept");
    check_int(&rep.search.modulus_roots, "rep.search.modulus_roots");
    check_int(&rep.search.modulus_region, "rep.search.modulus_region");
    check_int(&rep.search.modulus_refined, "rep.search.modulus_refined");
    check_int(&rep.search.modulus_lost, "rep.search.modulus_lost");
    check_int(&rep.n_final_tried, "rep.n_final_tried");
    check_int(&rep.ebundle.iterations, "rep.ebundle.iterations");
    check_int(&rep.ebundle.cov_ok, "rep.ebundle.cov_ok");
    check_int(&rep.proj.n_outliers, "rep.proj.n_outliers");
    check_real(&rep.proj.noise_px, "rep.proj.noise_px");
    check_real(&rep.proj.threshold_px, "rep.proj.threshold_px");
    check_int(&rep.proj.pair_inliers, "rep.proj.pair_inliers");
    check_int(&rep.proj.n_views_few_inliers, "rep.proj.n_views_few_inliers");
    check_int(&rep.proj.few_inlier_view, "rep.proj.few_inlier_view");
    check_real(&rep.proj.pair_gric[1], "rep.proj.pair_gric");
    check_int(&rep.proj.n_restarts, "rep.proj.n_restarts");
    check_int(&rep.n_outliers, "rep.n_outliers");
    check_int(&rep.n_readmitted, "rep.n_readmitted");
    check_real(&rep.noise_px, "rep.noise_px");
    check_real(&rep.threshold_px, "rep.threshold_px");
    check_real(&rep.centre_line_ratio, "rep.centre_line_ratio");
    check_int(&rep.outliers_as_missing, "rep.outliers_as_missing");
    check_int(&rep.calib_model, "rep.calib_model");
    check_int(&rep.calib_index, "rep.calib_index");
    check_int(&rep.calib_reason, "rep.calib_reason");
    check_real(&rep.calib_pp[1], "rep.calib_pp");
    check_int(&rep.calib_pp_source, "rep.calib_pp_source");
    check_int(&rep.calib[3].determined, "rep.calib.ints[3]");
    check_int(&rep.calib[0].n_obs, "rep.calib.ints[0]");
    check_real(&rep.calib[2].chi2, "rep.calib.reals[2]");
    check_real(&rep.calib[0].cost, "rep.calib.reals[0]");
    check_real(&rep.calib[1].k_weak_dir[4], "rep.calib.k_weak_dir[1]");
    check_real(&rep.calib[3].K[8], "rep.calib.K[3]");
    check_real(&rep.calib[0].k_sd[0], "rep.calib.k_sd[0]");
    check_int(&rep.calib[1].verdict, "rep.calib.ints[1]");
    check_int(&rep.calib[2].chi2_ref, "rep.calib.ints[2]");
    check_int(&rep.calib[0].implausible, "rep.calib.ints[0]");
    check_int(&rep.calib[4].tried, "rep.calib.ints[4]");
    check_real(&rep.calib[4].sigma, "rep.calib.reals[4]");
    check_real(&rep.calib[4].K[5], "rep.calib.K[4]");
    check_real(&rep.calib[1].aspect, "rep.calib.reals[1]");
    check_real(&rep.calib[3].skew_ratio, "rep.calib.reals[3]");
    check_real(&rep.calib[0].field_deg, "rep.calib.reals[0]");
    check_real(&rep.calib[2].pp_offset, "rep.calib.reals[2]");
    check_int(&rep.ambiguous, "rep.ambiguous");
    check_real(&rep.best_cost, "rep.best_cost");
    check_int(&rep.n_alt, "rep.n_alt");
    check_real(&rep.alt_K[2][4], "rep.alt_K[2]");
    check_real(&rep.alt_cost[1], "rep.alt_cost[1]");
    check_real(&rep.alt_rms[0], "rep.alt_rms[0]");
    check_int(&rep.alt_behind[2], "rep.alt_behind[2]");
    check_int(&rep.alt_implausible[1], "rep.alt_implausible[1]");
    check_int(&rep.calib_no_selection, "rep.calib_no_selection");
    ukeep = rep.proj.degeneracy;
    rep.proj.degeneracy ^= MVG_RECON_DEGEN_PLANAR;
    digest_now(1);
    only_line_differs("rep.proj.degeneracy");
    rep.proj.degeneracy = ukeep;
    ukeep = rep.warnings;
    rep.warnings ^= MVG_RECON_W_NO_CONV;
    digest_now(1);
    only_line_differs("rep.warnings");
    rep.warnings = ukeep;
    ukeep = rep.k_weak;
    rep.k_weak ^= 4u;
    digest_now(1);
    only_line_differs("rep.k_weak");
    rep.k_weak = ukeep;
    keep = (int)rep.ebundle.ba_status;
    rep.ebundle.ba_status = keep == MVG_OK ? MVG_ENOCONV : MVG_OK;
    digest_now(1);
    only_line_differs("rep.ebundle.ba_status");
    rep.ebundle.ba_status = (mvg_status)keep;
    assert_true(digest_now(-1) == base_digest);
}

/* two values swapped (same multiset of bytes): a different stream */
static void test_order_matters(void **state)
{
    mvg_real k;
    (void)state;
    base_digest = digest_now(-1);
    k = res.K[0];
    res.K[0] = res.K[4];
    res.K[4] = k;
    assert_true(digest_now(-1) != base_digest);
    res.K[4] = res.K[0];
    res.K[0] = k;
    assert_true(digest_now(-1) == base_digest);
}

/* A tripwire: dg_reconstruction hashes the result and the report field by
 * field, so a field added to either must be added there (and perturbed
 * above).  The sizes as of that list, for the ABIs built here (LP64 x86-64;
 * ILP32 Cortex-M and wasm32, both with 8-byte aligned double). */
struct dg_align { char c; double d; };
static void test_layout(void **state)
{
    size_t rep_sz = IS_FLOAT ? (sizeof(void *) == 8 ? 1812 : 1792) : 3216, res_sz;
    (void)state;
    if (offsetof(struct dg_align, d) != 8 || (sizeof(void *) != 8 && sizeof(void *) != 4)) {
        printf("[  SKIP    ] struct sizes recorded for LP64 and ILP32 with 8-byte double only\n");
        skip();
        return;
    }
    res_sz = IS_FLOAT ? (sizeof(void *) == 8 ? 152 : 112) : (sizeof(void *) == 8 ? 224 : 184);
    if (sizeof(mvg_reconstruct_report) != rep_sz || sizeof(mvg_reconstruct_result) != res_sz)
        print_error("mvg_reconstruct_report %u bytes (recorded %u), mvg_reconstruct_result %u "
                    "(recorded %u): a field changed - add it to dg_reconstruction "
                    "(tests/support/digest.c) and to the perturbations here, then record the sizes\n",
                    (unsigned)sizeof(mvg_reconstruct_report), (unsigned)rep_sz,
                    (unsigned)sizeof(mvg_reconstruct_result), (unsigned)res_sz);
    assert_int_equal(sizeof(mvg_reconstruct_report), rep_sz);
    assert_int_equal(sizeof(mvg_reconstruct_result), res_sz);
}

int main(void)
{
    const struct CMUnitTest hash[] = {
        cmocka_unit_test(test_fnv_vectors),
        cmocka_unit_test(test_hex),
        cmocka_unit_test(test_byte_order),
        cmocka_unit_test(test_canonical),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_layout),
    };
    const struct CMUnitTest recon[] = {
        cmocka_unit_test(test_perturb_result),
        cmocka_unit_test(test_perturb_report),
        cmocka_unit_test(test_order_matters),
    };
    int fails = cmocka_run_group_tests_name("digest", hash, NULL, NULL);
    fails += cmocka_run_group_tests_name("digest_recon", recon, setup_scene, NULL);
    return fails;
}

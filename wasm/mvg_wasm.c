/* wasm/mvg_wasm.c - thin Emscripten entry layer behind wasm/mvg.js.
 *
 * Not part of the library: this glue owns memory (malloc) so that the
 * library does not.  Each call sizes its arena from the library's size
 * query (mvg_reconstruct_workspace), allocates it, runs, and frees it
 * before returning; the results come back in one malloc'ed block of
 * doubles whose layout wasm/mvg.js decodes, and which JS releases with
 * mvg_wasm_free.  Single-threaded; no state survives a call.
 */
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <stdio.h>
#include <malloc.h>
#include <emscripten.h>
#include "mvg/core.h"
#include "mvg/recon.h"
#include "mvg/kanatani.h"
#include "mvg/synth.h"
#include "mvg/tracks.h"
#include "mvg/tracks_io.h"

/* Progress: forwarded to Module.onProgress(stage) when it is set. */
EM_JS(int, mvg_js_progress, (int stage), {
    if (Module["onProgress"]) { return Module["onProgress"](stage) ? 1 : 0; }
    return 0;
})

/* The exports (called from wasm/mvg.js only). */
const char *mvg_wasm_error(void);
const char *mvg_wasm_status_name(int s);
const char *mvg_wasm_warning_text(unsigned bit);
void mvg_wasm_free(void *p);
void *mvg_wasm_malloc(int n);
int mvg_wasm_heap_used(void);
double *mvg_wasm_reconstruct(const double *q, int n_views, int n_tracks, int n_obs, int flags,
                             int run_bundle, int seed, int want_progress, int robust,
                             double inlier_threshold, double pp_x, double pp_y);
double *mvg_wasm_synth(int preset, int n_views, int n_points, double sigma, int seed);
double *mvg_wasm_parse(const char *path, int format);

static int progress_cb(void *user, int stage)
{
    (void)user;
    return mvg_js_progress(stage);
}

static char g_err[512];

EMSCRIPTEN_KEEPALIVE const char *mvg_wasm_error(void) { return g_err; }
EMSCRIPTEN_KEEPALIVE const char *mvg_wasm_status_name(int s) { return mvg_status_name((mvg_status)s); }
EMSCRIPTEN_KEEPALIVE const char *mvg_wasm_warning_text(unsigned bit) { return mvg_reconstruct_warning_text(bit); }
EMSCRIPTEN_KEEPALIVE void mvg_wasm_free(void *p) { free(p); }
EMSCRIPTEN_KEEPALIVE void *mvg_wasm_malloc(int n) { return malloc(n > 0 ? (size_t)n : 1); }
/* Bytes in use by malloc (for the leak check). */
EMSCRIPTEN_KEEPALIVE int mvg_wasm_heap_used(void) { return (int)mallinfo().uordblks; }

/* Observations as [view, track, x, y] quadruples of doubles -> tracks. */
static mvg_obs *obs_from(const double *q, int n_obs)
{
    int i;
    mvg_obs *o = (mvg_obs *)malloc((size_t)(n_obs > 0 ? n_obs : 1) * sizeof *o);
    if (!o) return NULL;
    for (i = 0; i < n_obs; i++) {
        o[i].view = (int)q[4 * i];
        o[i].track = (int)q[4 * i + 1];
        o[i].x = (mvg_real)q[4 * i + 2];
        o[i].y = (mvg_real)q[4 * i + 3];
    }
    return o;
}

/* Header of the reconstruct result block (doubles). */
enum {
    R_STATUS, R_STAGE, R_WARN, R_RMS, R_REF, R_K, R_KSD = R_K + 9,
    R_PAIR0 = R_KSD + 5, R_PAIR1, R_PROJ_RMS0, R_PROJ_RMS1, R_PROJ_IT, R_VIEWS_OK, R_POINTS_OK,
    R_LP_ROWS, R_LP_CHOSEN, R_LP_CONFLICTS, R_SEARCH_TRIED, R_SEARCH_PD, R_P2E_COST,
    R_RMS5, R_RMS6, R_EB_IT, R_EB_STATUS, R_NULL_RATIO, R_KWEAK, R_NFINAL, R_WS,
    R_KAN_DAQ_POOR, R_KAN_SEARCHED, R_KAN_SEQ,
    R_NOUT, R_NOISE, R_THR, R_READMIT, R_VERDICTS, R_COV_OK, R_KAN_OUT_MISSING,
    /* the calibration model (mvg/recon.h "the calibration model chosen"):
     * at R_CAL, then MVG_RECON_CALIB_MODELS candidates of R_CAND_N slots,
     * then MVG_RECON_ALT_MAX alternatives of R_ALT_N; static strings as
     * their addresses (wasm32 pointers, exact in a double) */
    R_CAL = 50,
    C_HEADER = 0, C_NMODELS, C_ALTMAX, C_MODEL, C_INDEX, C_REASON, C_PP0, C_PP1, C_PP_SRC,
    C_NO_SELECTION, C_NAME, C_AMBIGUOUS, C_BEST_COST, C_NALT, C_N = 16,
    K_FLAGS = 0, K_TRIED, K_STATUS, K_BA_STATUS, K_NFIXED, K_NOBS, K_COST, K_RMS, K_SIGMA,
    K_CHI2, K_CHI2_LIMIT, K_REL_SD, K_CORR_EIG, K_DETERMINED, K_NAME, K_WEAK_TEXT,
    K_WEAK_DIR, K_K = K_WEAK_DIR + 5, K_SD = K_K + 9,
    /* its verdict (MVG_RECON_CAND_*, and in words), the plausibility bits
     * (MVG_RECON_IMPL_*, and in words), the figures they come from, and
     * the ladder index its chi^2 is against (-1: none) */
    K_VERDICT = K_SD + 5, K_VERDICT_TEXT, K_IMPLAUSIBLE, K_PLAUSIBLE_TEXT, K_ASPECT,
    K_SKEW_RATIO, K_FIELD, K_PP_OFFSET, K_CHI2_REF, R_CAND_N,
    A_K = 0, A_COST = 9, A_RMS, A_BEHIND, A_IMPLAUSIBLE, A_PLAUSIBLE_TEXT, R_ALT_N,
    R_CAND = R_CAL + C_N,
    R_ALT = R_CAND + MVG_RECON_CALIB_MODELS * R_CAND_N,
    R_HEADER = R_ALT + MVG_RECON_ALT_MAX * R_ALT_N
};

static double str_addr(const char *s) { return (double)(uintptr_t)s; }

/* The calibration section of the block (any status: the report is written
 * on every return). */
static void put_calib(double *out, const mvg_reconstruct_report *r)
{
    double *c = out + R_CAL;
    int i, k;
    c[C_HEADER] = R_HEADER;
    c[C_NMODELS] = MVG_RECON_CALIB_MODELS;
    c[C_ALTMAX] = MVG_RECON_ALT_MAX;
    c[C_MODEL] = r->calib_model;
    c[C_INDEX] = r->calib_index;
    c[C_REASON] = r->calib_reason;
    c[C_PP0] = (double)r->calib_pp[0];
    c[C_PP1] = (double)r->calib_pp[1];
    c[C_PP_SRC] = r->calib_pp_source;
    c[C_NO_SELECTION] = r->calib_no_selection;
    c[C_NAME] = str_addr(mvg_recon_calib_model_name(r->calib_model));
    c[C_AMBIGUOUS] = r->ambiguous;
    c[C_BEST_COST] = (double)r->best_cost;
    c[C_NALT] = r->n_alt;
    for (i = 0; i < MVG_RECON_CALIB_MODELS; i++) {
        const mvg_recon_calib_figures *f = &r->calib[i];
        double *d = out + R_CAND + i * R_CAND_N;
        d[K_FLAGS] = f->flags;
        d[K_TRIED] = f->tried;
        d[K_STATUS] = (double)f->status;
        d[K_BA_STATUS] = (double)f->ba_status;
        d[K_NFIXED] = f->n_fixed;
        d[K_NOBS] = f->n_obs;
        d[K_COST] = (double)f->cost;
        d[K_RMS] = (double)f->rms;
        d[K_SIGMA] = (double)f->sigma;
        d[K_CHI2] = (double)f->chi2;
        d[K_CHI2_LIMIT] = (double)f->chi2_limit;
        d[K_REL_SD] = (double)f->k_rel_sd_max;
        d[K_CORR_EIG] = (double)f->k_corr_min_eig;
        d[K_DETERMINED] = f->determined;
        d[K_NAME] = str_addr(mvg_recon_calib_model_name(f->flags));
        d[K_WEAK_TEXT] = str_addr(mvg_recon_k_weak_text(f->k_weak_dir));
        for (k = 0; k < 5; k++) d[K_WEAK_DIR + k] = (double)f->k_weak_dir[k];
        for (k = 0; k < 9; k++) d[K_K + k] = (double)f->K[k];
        for (k = 0; k < 5; k++) d[K_SD + k] = (double)f->k_sd[k];
        d[K_VERDICT] = f->verdict;
        d[K_VERDICT_TEXT] = str_addr(mvg_recon_calib_verdict_text(f->verdict));
        d[K_IMPLAUSIBLE] = f->implausible;
        d[K_PLAUSIBLE_TEXT] = str_addr(mvg_recon_calib_implausible_text(f->implausible));
        d[K_ASPECT] = (double)f->aspect;
        d[K_SKEW_RATIO] = (double)f->skew_ratio;
        d[K_FIELD] = (double)f->field_deg;
        d[K_PP_OFFSET] = (double)f->pp_offset;
        d[K_CHI2_REF] = f->chi2_ref;
    }
    for (i = 0; i < MVG_RECON_ALT_MAX; i++) {
        double *d = out + R_ALT + i * R_ALT_N;
        for (k = 0; k < 9; k++) d[A_K + k] = (double)r->alt_K[i][k];
        d[A_COST] = (double)r->alt_cost[i];
        d[A_RMS] = (double)r->alt_rms[i];
        d[A_BEHIND] = r->alt_behind[i];
        d[A_IMPLAUSIBLE] = r->alt_implausible[i];
        d[A_PLAUSIBLE_TEXT] = str_addr(mvg_recon_calib_implausible_text(r->alt_implausible[i]));
    }
}

/* Reconstruct.  flags: bits 0, 1 MVG_RECON_ZERO_SKEW, SQUARE_PIXELS; bit 2
 * Kanatani's route; bit 3 the full K without selection (calib_auto 0, as
 * `mvg reconstruct --full-k`); bit 4 FIXED_PP at (pp_x, pp_y)
 * (principal_point_set, as --principal-point X Y).  Returns the block (NULL
 * when out of memory): header (with the calibration section), then
 * view_ok[n], view_rms[n], R[9n], t[3n], C[3n], point_ok[m], X[3m],
 * view_inliers[n], obs_inlier[n_obs].  R_VERDICTS 0: the route gave no
 * robust verdicts (every observation of an estimated view and point used).
 * R_COV_OK 0: no K standard deviations (no bundle, or a singular system). */
EMSCRIPTEN_KEEPALIVE double *mvg_wasm_reconstruct(const double *q, int n_views, int n_tracks,
                                                  int n_obs, int flags, int run_bundle,
                                                  int seed, int want_progress, int robust,
                                                  double inlier_threshold, double pp_x, double pp_y)
{
    mvg_tracks t;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_kanatani_options ko;
    mvg_kanatani_report kr;
    int kan = (flags & 4) != 0;   /* bit 2: Kanatani's route (factorization) */
    mvg_arena ws;
    mvg_status st;
    size_t need, n, m, total;
    void *buf = NULL;
    unsigned char *vok = NULL, *pok = NULL;
    mvg_real *R = NULL, *tt = NULL, *C = NULL, *X = NULL, *vr = NULL;
    unsigned char *inl = NULL;
    int *vin = NULL;
    double *out = NULL, *p;
    size_t i;

    g_err[0] = 0;
    if (n_views < 0 || n_tracks < 0 || n_obs < 0) return NULL;
    n = (size_t)n_views;
    m = (size_t)n_tracks;
    total = R_HEADER + 2 * n + 15 * n + m + 3 * m + n + (size_t)n_obs;
    out = (double *)calloc(total, sizeof(double));
    if (!out) return NULL;
    t.n_views = n_views;
    t.n_tracks = n_tracks;
    t.n_obs = n_obs;
    t.obs = obs_from(q, n_obs);
    mvg_reconstruct_options_default(&o);
    /* the calibration options as the CLI sets them (tools/cli/cmd_reconstruct.c) */
    o.flags = (flags & 3) | (flags & 16 ? MVG_RECON_FIXED_PP : 0);
    o.calib_auto = !(flags & 8);
    o.principal_point[0] = (mvg_real)pp_x;
    o.principal_point[1] = (mvg_real)pp_y;
    o.principal_point_set = (flags & 16) != 0;
    o.run_bundle = run_bundle;
    o.search.seed = (uint64_t)seed;
    o.proj.seed = (uint64_t)seed;
    o.proj.robust = robust;
    o.proj.inlier_threshold = (mvg_real)inlier_threshold;
    if (want_progress) o.progress = progress_cb;
    /* one entry for both routes (mvg_reconstruct); ko only says what the
     * factorization route does with these tracks */
    o.method = kan ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
    o.kanatani_report = &kr;
    mvg_kanatani_options_default(&ko);
    if (kan && t.obs && (size_t)n_obs != n * m) ko.projective = MVG_KAN_PROJ_SEQUENTIAL;
    memset(&rep, 0, sizeof rep);
    memset(&kr, 0, sizeof kr);
    need = !t.obs ? 0 : mvg_reconstruct_method_workspace(&t, &o);
    out[R_WS] = (double)need;
    vok = (unsigned char *)calloc(n + 1, 1);
    pok = (unsigned char *)calloc(m + 1, 1);
    R = (mvg_real *)calloc(9 * n + 1, sizeof(mvg_real));
    tt = (mvg_real *)calloc(3 * n + 1, sizeof(mvg_real));
    C = (mvg_real *)calloc(3 * n + 1, sizeof(mvg_real));
    vr = (mvg_real *)calloc(n + 1, sizeof(mvg_real));
    X = (mvg_real *)calloc(3 * m + 1, sizeof(mvg_real));
    inl = (unsigned char *)calloc((size_t)n_obs + 1, 1);
    vin = (int *)calloc(n + 1, sizeof(int));
    /* the size queries are exact at an MVG_ALIGN-aligned start; this
     * malloc aligns to 8 only, so room for the padding (core.h) */
    buf = need && need < (size_t)-1 - MVG_ALIGN ? malloc(need + MVG_ALIGN - 1) : NULL;
    if (!t.obs || !vok || !pok || !R || !tt || !C || !vr || !X || !inl || !vin) {
        st = MVG_ENOMEM;
        snprintf(g_err, sizeof g_err, "out of memory");
    } else if (need == 0) {
        st = MVG_EINVAL;
        snprintf(g_err, sizeof g_err, "input rejected by the size query (invalid tracks or options)");
    } else if (!buf) {
        st = MVG_ENOMEM;
        snprintf(g_err, sizeof g_err, "cannot allocate a %lu-byte workspace", (unsigned long)need);
    } else {
        mvg_arena_init(&ws, buf, need + MVG_ALIGN - 1);
        memset(&res, 0, sizeof res);
        res.R = R; res.t = tt; res.C = C; res.X = X;
        res.view_ok = vok; res.point_ok = pok; res.view_rms = vr;
        res.obs_inlier = inl; res.view_inliers = vin;
        res.n_outliers = -1;   /* stays so when the route gives no verdicts */
        st = mvg_reconstruct(&t, &o, &res, &rep, &ws);
        if (st != MVG_OK)
            snprintf(g_err, sizeof g_err, "reconstruction failed at stage %d: %s", rep.stage, mvg_strerror(st));
        else {
            out[R_RMS] = (double)res.rms;
            out[R_REF] = res.ref_view;
            for (i = 0; i < 9; i++) out[R_K + i] = (double)res.K[i];
            for (i = 0; i < 5; i++) out[R_KSD + i] = (double)res.K_sd[i];
            p = out + R_HEADER;
            for (i = 0; i < n; i++) *p++ = vok[i];
            for (i = 0; i < n; i++) *p++ = (double)vr[i];
            for (i = 0; i < 9 * n; i++) *p++ = (double)R[i];
            for (i = 0; i < 3 * n; i++) *p++ = (double)tt[i];
            for (i = 0; i < 3 * n; i++) *p++ = (double)C[i];
            for (i = 0; i < m; i++) *p++ = pok[i];
            for (i = 0; i < 3 * m; i++) *p++ = (double)X[i];
            out[R_VERDICTS] = res.n_outliers >= 0;
            if (res.n_outliers < 0) {   /* every used observation an inlier */
                memset(vin, 0, n * sizeof *vin);
                for (i = 0; i < (size_t)n_obs; i++) {
                    inl[i] = (unsigned char)(vok[t.obs[i].view] && pok[t.obs[i].track]);
                    vin[t.obs[i].view] += inl[i];
                }
                res.n_outliers = 0;
            }
            for (i = 0; i < n; i++) *p++ = vin[i];
            for (i = 0; i < (size_t)n_obs; i++) *p++ = inl[i];
            out[R_NOUT] = res.n_outliers;
            out[R_NOISE] = (double)res.noise_px;
            out[R_THR] = (double)res.threshold_px;
            out[R_READMIT] = rep.n_readmitted;
        }
    }
    out[R_STATUS] = (double)st;
    out[R_STAGE] = rep.stage;
    out[R_WARN] = (double)rep.warnings;
    out[R_PAIR0] = rep.proj.pair[0];
    out[R_PAIR1] = rep.proj.pair[1];
    out[R_PROJ_RMS0] = (double)rep.proj.rms_before;
    out[R_PROJ_RMS1] = (double)rep.proj.rms_after;
    out[R_PROJ_IT] = rep.proj.ba_iterations;
    out[R_VIEWS_OK] = rep.proj.n_views_ok;
    out[R_POINTS_OK] = rep.proj.n_points_ok;
    out[R_LP_ROWS] = rep.cheiral.n_rows;
    out[R_LP_CHOSEN] = rep.cheiral.chosen;
    out[R_LP_CONFLICTS] = rep.cheiral.n_sign_conflicts;
    out[R_SEARCH_TRIED] = rep.search.tried;
    out[R_SEARCH_PD] = rep.search.positive_definite;
    out[R_P2E_COST] = (double)rep.p2e_cost;
    out[R_RMS5] = (double)rep.rms_stage5;
    out[R_RMS6] = (double)rep.rms_stage6;
    out[R_EB_IT] = rep.ebundle.iterations;
    out[R_EB_STATUS] = (double)rep.ebundle.ba_status;
    out[R_NULL_RATIO] = (double)rep.kinf_null_ratio;
    out[R_KWEAK] = (double)rep.k_weak;
    out[R_NFINAL] = rep.n_final_tried;
    out[R_COV_OK] = rep.ebundle.cov_ok;   /* the K standard deviations exist */
    put_calib(out, &rep);
    if (kan) {   /* Kanatani's report, in the slots that have a counterpart */
        out[R_PROJ_RMS1] = (double)kr.rms_proj;
        int seq = ko.projective == MVG_KAN_PROJ_SEQUENTIAL || kr.outliers_as_missing;
        out[R_VIEWS_OK] = seq ? kr.seq.n_views_ok : n_views;
        out[R_RMS6] = (double)kr.rms_final;
        out[R_EB_IT] = kr.ebundle.iterations;
        out[R_EB_STATUS] = (double)kr.ebundle.ba_status;
        out[R_KAN_DAQ_POOR] = kr.daq_poor;
        out[R_KAN_SEARCHED] = kr.searched;
        out[R_KAN_SEQ] = seq;
        out[R_READMIT] = kr.n_readmitted;
        out[R_COV_OK] = kr.ebundle.cov_ok;
        out[R_KAN_OUT_MISSING] = kr.outliers_as_missing;   /* R_KAN_SEQ: this, or incomplete tracks */
    }
    free(buf); free(t.obs); free(vok); free(pok); free(R); free(tt); free(C); free(vr); free(X);
    free(inl); free(vin);
    return out;
}

/* Synthetic scene.  preset 1 or 2 (Hartley Table 1 / 2); n_views, n_points
 * <= 0 keep the preset's; sigma < 0 keeps it (NaN is rejected).  Block: status, n, m, K[9],
 * then R[9n], t[3n], C[3n], X[3m], obs[4 n m] (view, track, x, y). */
EMSCRIPTEN_KEEPALIVE double *mvg_wasm_synth(int preset, int n_views, int n_points, double sigma,
                                            int seed)
{
    mvg_synth_options o;
    mvg_synth_scene sc;
    mvg_rng rng;
    mvg_status st;
    size_t n, m, i, total;
    double *out, *p;
    mvg_real *R, *t, *C, *X;

    g_err[0] = 0;
    if (preset == 1) mvg_synth_options_table1(&o);
    else mvg_synth_options_table2(&o);
    if (n_views > 0) o.n_views = n_views;
    if (n_points > 0) o.n_points = n_points;
    if (!(sigma < 0)) o.sigma = (mvg_real)sigma; /* NaN reaches the check */
    st = mvg_synth_options_check(&o);
    if (st != MVG_OK) {
        snprintf(g_err, sizeof g_err, "invalid scene options");
        out = (double *)calloc(12, sizeof(double));
        if (out) out[0] = (double)st;
        return out;
    }
    n = (size_t)o.n_views;
    m = (size_t)o.n_points;
    total = 12 + 9 * n + 9 * n + 3 * m + 4 * n * m;
    out = (double *)calloc(total, sizeof(double));
    R = (mvg_real *)malloc((15 * n + 3 * m) * sizeof(mvg_real));
    memset(&sc, 0, sizeof sc);
    sc.obs = (mvg_obs *)malloc(n * m * sizeof(mvg_obs));
    if (!out || !R || !sc.obs) {
        free(out); free(R); free(sc.obs);
        return NULL;
    }
    t = R + 9 * n; C = t + 3 * n; X = C + 3 * n;
    sc.R = R; sc.t = t; sc.C = C; sc.X = X;
    mvg_rng_seed(&rng, (uint64_t)seed);
    st = mvg_synth_generate(&o, &rng, &sc);
    out[0] = (double)st;
    out[1] = (double)n;
    out[2] = (double)m;
    if (st == MVG_OK) {
        for (i = 0; i < 9; i++) out[3 + i] = (double)sc.K[i];
        p = out + 12;
        for (i = 0; i < 15 * n + 3 * m; i++) *p++ = (double)R[i];
        for (i = 0; i < n * m; i++) {
            *p++ = sc.obs[i].view;
            *p++ = sc.obs[i].track;
            *p++ = (double)sc.obs[i].x;
            *p++ = (double)sc.obs[i].y;
        }
    } else snprintf(g_err, sizeof g_err, "scene generation failed: %s", mvg_strerror(st));
    free(R); free(sc.obs);
    return out;
}

/* Parse a track file already written into MEMFS (by mvg.js): format 0 the
 * mvg format at path, 1 Oxford with path the .nview-corners file (its
 * corner files beside it).  Block: status, n_views, n_tracks, n_obs, then
 * obs[4 n_obs]; on failure mvg_wasm_error() has "FILE:LINE: what". */
EMSCRIPTEN_KEEPALIVE double *mvg_wasm_parse(const char *path, int format)
{
    mvg_tracks t;
    mvg_status st;
    double *out;
    int i;

    g_err[0] = 0;
    st = format == 1 ? mvg_tracks_read_oxford(path, &t, g_err, sizeof g_err)
                     : mvg_tracks_read(path, &t, g_err, sizeof g_err);
    out = (double *)calloc(4 + 4 * (size_t)(st == MVG_OK ? t.n_obs : 0), sizeof(double));
    if (!out) { mvg_tracks_free(&t); return NULL; }
    out[0] = (double)st;
    if (st == MVG_OK) {
        out[1] = t.n_views; out[2] = t.n_tracks; out[3] = t.n_obs;
        for (i = 0; i < t.n_obs; i++) {
            out[4 + 4 * i] = t.obs[i].view;
            out[5 + 4 * i] = t.obs[i].track;
            out[6 + 4 * i] = (double)t.obs[i].x;
            out[7 + 4 * i] = (double)t.obs[i].y;
        }
    }
    mvg_tracks_free(&t);
    return out;
}

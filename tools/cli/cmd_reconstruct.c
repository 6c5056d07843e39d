/* tools/cli/cmd_reconstruct.c - `mvg reconstruct TRACKS`: the uncalibrated
 * pipeline (Hartley §10) and its output files. */
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "cli.h"
#ifdef MVG_CLI_NO_RECON
int cmd_reconstruct(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "mvg reconstruct: not built (the recon layer is not in this tree)\n");
    return CLI_USAGE;
}
#else
#include "mvg/recon.h"
#include "mvg/kanatani.h"

static void help(FILE *f)
{
    fputs("usage: mvg reconstruct TRACKS [--method hartley|factorization] [--zero-skew]\n"
          "                       [--square-pixels] [--principal-point X Y] [--full-k]\n"
          "                       [--seed N] [--inlier-threshold PX]\n"
          "                       [--no-robust] [--no-bundle] [--small-ram] [--out DIR]\n"
          "                       [--quiet]\n"
          "\n"
          "Calibrates the camera and reconstructs the scene from point tracks alone.\n"
          "--method hartley (default): Hartley's Euclidean reconstruction from\n"
          "uncalibrated views, §10.  --method factorization: Kanatani's route,\n"
          "projective factorization (needs every track in every view; with missing\n"
          "data Hartley's sequential projective stage is used instead, and said),\n"
          "dual-absolute-quadric upgrade, the same Euclidean bundle adjustment.\n"
          "TRACKS is an mvg track file (docs/formats.md) or an Oxford-layout\n"
          "NAME.nview-corners file with its NAME.NNN.corners files beside it.\n"
          "Prints K with standard deviations, per-view and overall RMS reprojection\n"
          "error, each stage's figures, the observations rejected as gross\n"
          "mismatches (outliers) with the noise estimate and the inlier threshold,\n"
          "per-view inlier counts, and any warning.  With --out DIR writes\n"
          "DIR/model.json, DIR/points.ply, DIR/cameras.txt, DIR/images.txt,\n"
          "DIR/points3D.txt (COLMAP text model) and DIR/model.svg.\n"
          "The outliers are listed in model.json; the PLY and COLMAP files hold\n"
          "inlier observations only.\n"
          "--zero-skew / --square-pixels constrain K in stages 5 and 6, --principal-point\n"
          "X Y holds (p_u, p_v) in stage 6, --full-k keeps all five K entries free;\n"
          "without any of them the calibration model is chosen from the data (the\n"
          "richest one they determine; model.json's \"calibration\" says why).  --seed\n"
          "seeds the RANSAC samples of stage 1 and the search of §9 (default 1).\n"
          "--inlier-threshold PX: an observation is an inlier when its reprojection\n"
          "error is at most PX pixels (default 0: automatic, a multiple of the\n"
          "robust noise estimate).  --no-robust: trust every observation (no RANSAC, no\n"
          "robust loss; the plain Hartley §6 stage 1).  --small-ram: the bundle adjustments\n"
          "and K's standard deviations matrix-free (conjugate gradients, no stored\n"
          "Jacobian or reduced matrix) - the arena a microcontroller would need\n"
          "(printed at the end), at a few times the time.\n"
          "Exit status 0 on success, 1 when the reconstruction failed (model.json\n"
          "is still written, with the reason), 2 for unusable input.\n", f);
}

static const char *const stage_name[7] = {
    "input checks", "projective reconstruction (§6)", "quasi-affine reconstruction by LP (§9)",
    "K from the plane at infinity (§8)", "search of the cheiral region (§9)",
    "projective to Euclidean by LM (§7)", "Euclidean bundle adjustment (§5)"};

static const char *const kan_stage_name[4] = {
    "input checks", "projective reconstruction (factorization, Kanatani App. B)",
    "Euclidean upgrade by the dual absolute quadric (Kanatani App. A)",
    "Euclidean bundle adjustment (Hartley §5)"};

static double t_start;

static int progress(void *user, int stage)
{
    (void)user;
    if (stage >= 0 && stage <= 6)
        fprintf(stderr, "[%6.2f s] stage %d: %s\n", cli_now() - t_start, stage, stage_name[stage]);
    return 0;
}

static int kan_progress(void *user, int stage)
{
    (void)user;
    if (stage >= 0 && stage <= 3)
        fprintf(stderr, "[%6.2f s] stage %d: %s\n", cli_now() - t_start, stage, kan_stage_name[stage]);
    return 0;
}

/* 1 when every track is seen in every view (what factorization needs) */
static int tracks_complete(const mvg_tracks *t)
{
    return t->n_obs == t->n_views * t->n_tracks;
}

static void add_warning(mvg_model *m, int *nw, const char *w)
{
    if (*nw >= 16) return;
    m->warnings[*nw] = (char *)malloc(strlen(w) + 1);
    if (m->warnings[*nw]) strcpy(m->warnings[(*nw)++], w);
}

/* Oxford files: view names "NAME.000" ...; others "view000" ... */
static void view_names(const char *path, int n, char **names)
{
    const char *base = strrchr(path, '/'), *suf = ".nview-corners";
    size_t L, ls = strlen(suf);
    int i;
    base = base ? base + 1 : path;
    L = strlen(base);
    for (i = 0; i < n; i++) {
        char buf[96];
        if (L > ls && strcmp(base + L - ls, suf) == 0)
            snprintf(buf, sizeof buf, "%.*s.%03d", (int)(L - ls > 80 ? 80 : L - ls), base, i);
        else
            snprintf(buf, sizeof buf, "view%03d", i);
        names[i] = (char *)malloc(strlen(buf) + 1);
        if (names[i]) strcpy(names[i], buf);
    }
}

/* The model's verdicts from the result's per-observation flags: the
 * outliers (observations of estimated views and points flagged 0) and each
 * track's inlier count in point_inliers[track] (the caller compacts it
 * with the points). */
static mvg_status fill_verdicts(mvg_model *m, const mvg_tracks *t, const unsigned char *point_ok,
                                const unsigned char *inl)
{
    int k, n = 0;
    mvg_status st;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        n += m->view_ok[o->view] && point_ok[o->track] && !inl[k];
    }
    if ((st = mvg_model_alloc_outliers(m, n)) != MVG_OK) return st;
    for (k = 0; k < t->n_tracks; k++) m->point_inliers[k] = 0;
    for (k = 0, n = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        if (!m->view_ok[o->view] || !point_ok[o->track]) continue;
        if (inl[k]) {
            m->point_inliers[o->track]++;
        } else {
            m->outliers[2 * n] = o->view;
            m->outliers[2 * n++ + 1] = o->track;
        }
    }
    return MVG_OK;
}

/* "outliers: ..." and "per-view inliers: ..." */
static void print_verdicts(const mvg_model *m, const mvg_tracks *t, const mvg_reconstruct_report *rep,
                           int have_verdicts, int robust, int thr_set)
{
    int i, k, used = 0, *seen;
    for (k = 0; k < m->n_views; k++) used += m->view_ok[k] ? m->view_inliers[k] : 0;
    used += m->n_outliers;
    if (!have_verdicts)
        printf("outliers: not tested (this route trusts every observation)\n");
    else if (!robust)
        printf("outliers: not tested (--no-robust: every observation trusted)\n");
    else {
        printf("outliers: %d of %d observations (%.1f%%); noise %.3g px, inlier threshold %.3g px (%s)",
               m->n_outliers, used, used ? 100.0 * m->n_outliers / used : 0.0, (double)m->noise_px,
               (double)m->threshold_px, thr_set ? "--inlier-threshold" : "automatic");
        if (rep && rep->n_readmitted > 0) printf("; %d re-admitted by the final model", rep->n_readmitted);
        putchar('\n');
    }
    seen = (int *)calloc((size_t)m->n_views + 1, sizeof *seen);
    if (!seen) return;
    for (k = 0; k < t->n_obs; k++) seen[t->obs[k].view]++;
    printf("per-view inliers / observations:");
    for (i = 0; i < m->n_views; i++) {
        if (m->view_ok[i]) printf(" %d/%d", m->view_inliers[i], seen[i]);
        else printf(" -/%d", seen[i]);
    }
    putchar('\n');
    free(seen);
}

static int write_outputs(const char *dir, const mvg_model *m, const mvg_tracks *t, int all)
{
    char path[1100], err[512];
    int bad = 0;
    snprintf(path, sizeof path, "%s/model.json", dir);
    if (mvg_model_write_json(path, m, err, sizeof err) != MVG_OK) { fprintf(stderr, "mvg reconstruct: %s\n", err); bad = 1; }
    if (!all) return bad;
    snprintf(path, sizeof path, "%s/points.ply", dir);
    if (mvg_model_write_ply(path, m, err, sizeof err) != MVG_OK) { fprintf(stderr, "mvg reconstruct: %s\n", err); bad = 1; }
    if (mvg_model_write_colmap(dir, m, t, err, sizeof err) != MVG_OK) { fprintf(stderr, "mvg reconstruct: %s\n", err); bad = 1; }
    snprintf(path, sizeof path, "%s/model.svg", dir);
    if (mvg_model_write_svg(path, m, err, sizeof err) != MVG_OK) { fprintf(stderr, "mvg reconstruct: %s\n", err); bad = 1; }
    return bad;
}

int cmd_reconstruct(int argc, char **argv)
{
    mvg_tracks t;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_model m;
    mvg_arena ws;
    void *buf = NULL;
    const char *file = NULL, *out = NULL, *method = "hartley";
    char err[512];
    int i, k, quiet = 0, seed = 1, zero_skew = 0, square = 0, no_bundle = 0, rc, nw = 0, kan = 0;
    int small_ram = 0, robust = 1, have_verdicts, full_k = 0, pp_set = 0;
    double ppx = 0, ppy = 0;
    double inlier_thr = 0;
    unsigned char *inl = NULL;
    mvg_kanatani_options ko;
    mvg_kanatani_report kr;
    mvg_status st;
    size_t need;
    unsigned bit;

    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (cli_is_help(a)) { help(stdout); return CLI_OK; }
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--zero-skew")) zero_skew = 1;
        else if (!strcmp(a, "--square-pixels")) square = 1;
        else if (!strcmp(a, "--full-k")) full_k = 1;
        else if (!strcmp(a, "--principal-point")) {
            char *e1 = NULL, *e2 = NULL;
            if (v && i + 2 < argc) { ppx = strtod(v, &e1); ppy = strtod(argv[i + 2], &e2); }
            if (!v || i + 2 >= argc || e1 == v || *e1 || e2 == argv[i + 2] || *e2 || !isfinite(ppx) || !isfinite(ppy)) {
                fprintf(stderr, "mvg reconstruct: --principal-point expects two coordinates X Y in pixels\n");
                return CLI_USAGE;
            }
            pp_set = 1;
            i += 2;
        }
        else if (!strcmp(a, "--no-bundle")) no_bundle = 1;
        else if (!strcmp(a, "--small-ram")) small_ram = 1;
        else if (!strcmp(a, "--seed")) { if (cli_int("reconstruct", a, v, 0, 2147483647, &seed)) return CLI_USAGE; i++; }
        else if (!strcmp(a, "--no-robust")) robust = 0;
        else if (!strcmp(a, "--inlier-threshold")) {
            char *end = NULL;
            inlier_thr = v ? strtod(v, &end) : -1;
            if (!v || end == v || *end || !isfinite(inlier_thr) || inlier_thr < 0 || inlier_thr > 1e30) {
                fprintf(stderr, "mvg reconstruct: --inlier-threshold expects a distance in pixels >= 0 "
                                "(0: automatic), got '%s'\n", v ? v : "");
                return CLI_USAGE;
            }
            i++;
        }
        else if (!strcmp(a, "--method") && v) { method = v; i++; }
        else if (!strcmp(a, "--out") && v) { out = v; i++; }
        else if (a[0] == '-' && a[1]) { fprintf(stderr, "mvg reconstruct: bad option '%s'\n", a); help(stderr); return CLI_USAGE; }
        else if (!file) file = a;
        else { fprintf(stderr, "mvg reconstruct: one track file expected\n"); return CLI_USAGE; }
    }
    if (!file) { help(stderr); return CLI_USAGE; }
    if (strcmp(method, "hartley") != 0 && strcmp(method, "factorization") != 0) {
        fprintf(stderr, "mvg reconstruct: --method %s: expected 'hartley' or 'factorization'\n", method);
        return CLI_USAGE;
    }
    kan = !strcmp(method, "factorization");
    cli_set_verbose(quiet);
    t_start = cli_now();
    st = mvg_tracks_load(file, &t, err, sizeof err);
    if (st != MVG_OK) { fprintf(stderr, "mvg reconstruct: %s\n", err); return CLI_USAGE; }
    printf("input: %s: %d views, %d tracks, %d observations\n", file, t.n_views, t.n_tracks, t.n_obs);

    mvg_reconstruct_options_default(&o);
    o.flags = (zero_skew ? MVG_RECON_ZERO_SKEW : 0) | (square ? MVG_RECON_SQUARE_PIXELS : 0) |
              (pp_set ? MVG_RECON_FIXED_PP : 0);
    o.calib_auto = !full_k;      /* no flag: the calibration model is chosen (mvg/recon.h) */
    o.principal_point[0] = (mvg_real)ppx;
    o.principal_point[1] = (mvg_real)ppy;
    o.principal_point_set = pp_set;
    o.run_bundle = !no_bundle;
    o.search.seed = (uint64_t)seed;
    o.proj.seed = (uint64_t)seed;
    o.proj.robust = robust;
    o.proj.inlier_threshold = (mvg_real)inlier_thr;
    if (small_ram) {
        o.proj.solver = MVG_BA_CG;
        o.ebundle.solver = MVG_BA_CG;
    }
    /* one entry for both routes (mvg_reconstruct); ko only says what the
     * factorization route does with these tracks (for the printout) */
    o.method = kan ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
    o.kanatani_report = &kr;
    if (cli_verbose) o.progress = kan ? kan_progress : progress;
    mvg_kanatani_options_default(&ko);
    if (kan && !tracks_complete(&t)) {
        ko.projective = MVG_KAN_PROJ_SEQUENTIAL;
        printf("method factorization: %d of %d observations missing, so the projective stage is "
               "Hartley's sequential one (§6); factorization needs every track in every view\n",
               t.n_views * t.n_tracks - t.n_obs, t.n_views * t.n_tracks);
    }
    need = mvg_reconstruct_method_workspace(&t, &o);
    if (need == 0) { fprintf(stderr, "mvg reconstruct: %s: input rejected by the size query\n", file); mvg_tracks_free(&t); return CLI_USAGE; }

    if (mvg_model_alloc(&m, t.n_views, t.n_tracks, 16) != MVG_OK) { fprintf(stderr, "mvg reconstruct: out of memory\n"); mvg_tracks_free(&t); return CLI_FAILED; }
    memset(&res, 0, sizeof res);
    memset(&rep, 0, sizeof rep);
    res.R = m.R;
    res.t = m.t;
    res.X = m.X;
    res.view_ok = m.view_ok;
    res.view_rms = m.view_rms;
    res.point_ok = (unsigned char *)calloc((size_t)t.n_tracks + 1, 1);
    res.obs_inlier = inl = (unsigned char *)calloc((size_t)t.n_obs + 1, 1);
    res.view_inliers = m.view_inliers;
    res.n_outliers = -1;   /* stays so when the route gives no verdicts */
    if (!res.point_ok || !inl) { fprintf(stderr, "mvg reconstruct: out of memory\n"); mvg_model_free(&m); mvg_tracks_free(&t); return CLI_FAILED; }
    cli_arena(&ws, need, &buf);
    memset(&kr, 0, sizeof kr);
    st = mvg_reconstruct(&t, &o, &res, &rep, &ws);
    view_names(file, t.n_views, m.view_names);
    snprintf(m.status, sizeof m.status, "%s", mvg_status_name(st));
    for (bit = 1; bit; bit <<= 1)
        if (rep.warnings & bit) add_warning(&m, &nw, mvg_reconstruct_warning_text(bit));
    if (kan && kr.outliers_as_missing)
        add_warning(&m, &nw, "outliers found: removed as missing data, so the projective stage is Hartley's "
                             "robust sequential one, not factorization (which needs complete, clean tracks)");
    if (kan && ko.projective == MVG_KAN_PROJ_SEQUENTIAL)
        add_warning(&m, &nw, "tracks incomplete: projective stage by Hartley's sequential method, not factorization");
    if (kan && kr.daq_poor)
        add_warning(&m, &nw, kr.searched
                    ? "the dual-absolute-quadric start was poor (camera off its zero-skew, unit-aspect model, "
                      "or near-critical motion): the plane at infinity came from the cheiral search (Hartley §9)"
                    : "the dual-absolute-quadric start was poor (camera off its zero-skew, unit-aspect model, "
                      "or near-critical motion): compare with --method hartley");
    m.n_warnings = nw;

    if (st != MVG_OK) {
        int sg = kan ? kr.stage : rep.stage;
        const char *sn = kan ? kan_stage_name[sg >= 0 && sg <= 3 ? sg : 0]
                             : stage_name[sg >= 0 && sg <= 6 ? sg : 0];
        snprintf(m.message, sizeof m.message, "reconstruction failed at stage %d (%s): %s", sg, sn,
                 mvg_strerror(st));
        fprintf(stderr, "mvg reconstruct: %s\n", m.message);
        for (i = 0; i < nw; i++) fprintf(stderr, "warning: %s\n", m.warnings[i]);
        m.n_points = 0;
        m.n_views = 0;
        for (i = 0; i < 9; i++) m.K[i] = (mvg_real)NAN;
        if (out && !cli_mkdir(out)) write_outputs(out, &m, &t, 0);
        m.n_views = t.n_views;
        rc = st == MVG_EINVAL ? CLI_USAGE : CLI_FAILED;
        goto done;
    }
    /* the model: K, poses, points that were estimated */
    memcpy(m.K, res.K, sizeof m.K);
    /* the K standard deviations exist only when stage 6 computed them
     * (not with --no-bundle or a singular system) */
    m.has_K_std = kan ? kr.ebundle.cov_ok : rep.ebundle.cov_ok;
    /* library order (k_u, s, p_u, k_v, p_v) -> file order (k_u, k_v, skew, p_u, p_v) */
    m.K_std[0] = res.K_sd[0];
    m.K_std[1] = res.K_sd[3];
    m.K_std[2] = res.K_sd[1];
    m.K_std[3] = res.K_sd[2];
    m.K_std[4] = res.K_sd[4];
    m.rms_px = res.rms;
    m.calib = kan ? NULL : &rep;     /* model.json's calibration block */
    if (!kan) printf("calibration model: %s\n", mvg_recon_calib_model_name(rep.calib_model));
    have_verdicts = res.n_outliers >= 0;
    if (!have_verdicts) {
        /* a route without the robust stage's verdicts: every observation
         * of an estimated view and point was used */
        for (i = 0; i < t.n_views; i++) m.view_inliers[i] = 0;
        for (k = 0; k < t.n_obs; k++) {
            inl[k] = (unsigned char)(m.view_ok[t.obs[k].view] && res.point_ok[t.obs[k].track]);
            m.view_inliers[t.obs[k].view] += inl[k];
        }
    }
    if (fill_verdicts(&m, &t, res.point_ok, inl) != MVG_OK) {
        fprintf(stderr, "mvg reconstruct: out of memory\n");
        rc = CLI_FAILED;
        goto done;
    }
    m.noise_px = have_verdicts && robust ? res.noise_px : (mvg_real)NAN;
    m.threshold_px = have_verdicts && robust ? res.threshold_px : (mvg_real)NAN;
    for (i = 0, k = 0; i < t.n_tracks; i++)
        if (res.point_ok[i]) {
            memmove(m.X + 3 * k, res.X + 3 * i, 3 * sizeof(mvg_real));
            m.point_inliers[k] = m.point_inliers[i];
            m.track[k++] = i;
        }
    m.n_points = k;
    {
        int nvok = 0;
        for (i = 0; i < t.n_views; i++) nvok += m.view_ok[i] != 0;
        snprintf(m.message, sizeof m.message, "reconstructed %d of %d views and %d of %d tracks (%s)", nvok,
                 t.n_views, k, t.n_tracks, kan ? "factorization route" : "Hartley route");
    }

    printf("K =\n");
    for (i = 0; i < 3; i++) printf("  [%12.4f %12.4f %12.4f]\n", (double)m.K[3 * i], (double)m.K[3 * i + 1], (double)m.K[3 * i + 2]);
    if (m.has_K_std)
        printf("  k_u %.3f +- %.3g   k_v %.3f +- %.3g   skew %.3f +- %.3g\n  p_u %.3f +- %.3g   p_v %.3f +- %.3g   (k_u/k_v %.5f)\n",
               (double)m.K[0], (double)m.K_std[0], (double)m.K[4], (double)m.K_std[1], (double)m.K[1],
               (double)m.K_std[2], (double)m.K[2], (double)m.K_std[3], (double)m.K[5], (double)m.K_std[4],
               (double)(m.K[0] / m.K[4]));
    else
        printf("  k_u %.3f   k_v %.3f   skew %.3f   p_u %.3f   p_v %.3f   (k_u/k_v %.5f; no standard deviations)\n",
               (double)m.K[0], (double)m.K[4], (double)m.K[1], (double)m.K[2], (double)m.K[5],
               (double)(m.K[0] / m.K[4]));
    if (kan) {
        if (ko.projective == MVG_KAN_PROJ_FACTORIZATION && !kr.outliers_as_missing)
            printf("stage 1 projective factorization (%s): %d iterations (%s), RMS %.4g px\n",
                   ko.fact.method == MVG_PROJFACT_DUAL ? "dual" : "primal", kr.fact.iterations,
                   kr.proj_status == MVG_OK ? "converged" : mvg_status_name(kr.proj_status), (double)kr.rms_proj);
        else
            printf("stage 1 projective (sequential, Hartley §6): %d views, %d points, RMS %.4g px\n",
                   kr.seq.n_views_ok, kr.seq.n_points_ok, (double)kr.seq.rms_after);
        printf("stage 2 dual absolute quadric: %d passes (%s), per-view K RMS %.4g px, focal spread %.3g%s\n",
               kr.daq.iterations, mvg_status_name(kr.daq_status), (double)kr.rms_daq, (double)kr.f_spread,
               kr.daq_poor ? " (poor start)" : "");
        if (kr.searched)
            printf("        plane at infinity from the cheiral search: %d planes tried, %d positive definite, %d refined\n",
                   kr.search.tried, kr.search.positive_definite, kr.search.refined);
        else if (kr.refined)
            printf("        Hartley §7 refinement of (K, plane): cost %.4g -> %.4g\n", (double)kr.p2e.initial_cost,
                   (double)kr.p2e.final_cost);
        if (ko.run_bundle)
            printf("stage 3 Euclidean bundle: RMS %.4g -> %.4g px (%d iterations, %s)\n", (double)kr.ebundle.rms_before,
                   (double)kr.ebundle.rms_after, kr.ebundle.iterations, mvg_status_name(kr.ebundle.ba_status));
    } else {
        printf("stage 1 projective: initial pair (%d, %d) sharing %d tracks; %d views, %d points; RMS %.4g -> %.4g px after bundle (%d iterations)\n",
               rep.proj.pair[0], rep.proj.pair[1], rep.proj.pair_shared, rep.proj.n_views_ok, rep.proj.n_points_ok,
               (double)rep.proj.rms_before, (double)rep.proj.rms_after, rep.proj.ba_iterations);
        printf("stage 2 cheiral LP: %d inequalities; det>0 %s (margin %.3g), det<0 %s (margin %.3g); chose %d; %d sign conflicts\n",
               rep.cheiral.n_rows, rep.cheiral.feasible[0] ? "feasible" : "infeasible", (double)rep.cheiral.margin[0],
               rep.cheiral.feasible[1] ? "feasible" : "infeasible", (double)rep.cheiral.margin[1], rep.cheiral.chosen,
               rep.cheiral.n_sign_conflicts);
        printf("stage 3-4 K from the plane at infinity / search: %d planes tried, %d positive definite, %d refined%s\n",
               rep.search.tried, rep.search.positive_definite, rep.search.refined,
               rep.search.fallback ? " (fallback from a clipped C)" : "");
        printf("stage 5 projective->Euclidean LM: cost %.4g, RMS %.4g px\n", (double)rep.p2e_cost, (double)rep.rms_stage5);
        if (o.run_bundle)
            printf("stage 6 Euclidean bundle: RMS %.4g -> %.4g px (%d iterations, %s)\n", (double)rep.ebundle.rms_before,
                   (double)rep.ebundle.rms_after, rep.ebundle.iterations, mvg_status_name(rep.ebundle.ba_status));
    }
    printf("per-view RMS (px):");
    for (i = 0; i < t.n_views; i++) {
        if (m.view_ok[i]) printf(" %.3f", (double)m.view_rms[i]);
        else printf(" -");
    }
    printf("\noverall RMS reprojection error: %.4f px\n", (double)m.rms_px);
    print_verdicts(&m, &t, &rep, have_verdicts, robust, inlier_thr > 0);
    for (i = 0; i < nw; i++) printf("warning: %s\n", m.warnings[i]);
    printf("time: %.3f s, workspace %.2f MB (peak %.2f MB)\n", cli_now() - t_start, (double)need / 1e6,
           (double)mvg_arena_high_water(&ws) / 1e6);
    rc = CLI_OK;
    if (out) {
        if (cli_mkdir(out)) { fprintf(stderr, "mvg reconstruct: cannot create %s\n", out); rc = CLI_FAILED; }
        else if (write_outputs(out, &m, &t, 1)) rc = CLI_FAILED;
        else printf("wrote %s/{model.json,points.ply,cameras.txt,images.txt,points3D.txt,model.svg}\n", out);
    }
done:
    free(buf);
    free(res.point_ok);
    free(inl);
    mvg_model_free(&m);
    mvg_tracks_free(&t);
    return rc;
}
#endif

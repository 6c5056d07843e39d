/* tools/cli/cmd_reconstruct.c - `mvg reconstruct TRACKS`: the uncalibrated
 * pipeline (Hartley §10) and its output files. */
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <errno.h>
#include <unistd.h>
#include <sys/stat.h>
#include "cli.h"
#include "mvg/recon.h"
#include "mvg/kanatani.h"

static void help(FILE *f)
{
    fputs("usage: mvg reconstruct TRACKS [--method hartley|factorization] [--zero-skew]\n"
          "                       [--square-pixels] [--principal-point X Y] [--full-k]\n"
          "                       [--seed N] [--inlier-threshold PX]\n"
          "                       [--no-robust] [--no-bundle] [--small-ram] [--out DIR]\n"
          "                       [--image-size W H] [--progress=text|json] [--quiet]\n"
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
          "DIR/points3D.txt (COLMAP text model) and DIR/model.svg (default: no\n"
          "files).  The files are written under temporary names and renamed into\n"
          "DIR only when all are written: a failed run leaves no mixed model (a\n"
          "failed reconstruction leaves DIR/model.json with the reason and removes\n"
          "the other five).\n"
          "The outliers are listed in model.json; the PLY and COLMAP files hold\n"
          "inlier observations only.  COLMAP's PINHOLE camera has no skew: the\n"
          "export drops K's skew, and model.json (\"colmap\") states the RMS of the\n"
          "exported model; a warning is given when dropping the skew raises the\n"
          "RMS by more than 1% (and 0.01 px).  --image-size W H: the image size\n"
          "written in cameras.txt and the frame the calibration model is judged in,\n"
          "whose centre a held principal point takes (default: the size in the\n"
          "headers of NAME.000.pgm or .ppm beside an Oxford file, else the extent\n"
          "of the observations).\n"
          "--zero-skew / --square-pixels constrain K in stages 5 and 6, --principal-point\n"
          "X Y holds (p_u, p_v) in stage 6, --full-k keeps all five K entries free;\n"
          "without any of them the calibration model is chosen from the data (the\n"
          "richest one they determine; model.json's \"calibration\" says why).  --seed\n"
          "N seeds the RANSAC samples of stage 1 and the search of §9 (default 1).\n"
          "--inlier-threshold PX: an observation is an inlier when its reprojection\n"
          "error is at most PX pixels (default 0: automatic, a multiple of the\n"
          "robust noise estimate).  --no-robust: trust every observation (no RANSAC, no\n"
          "robust loss; the plain Hartley §6 stage 1; default: robust).\n"
          "--no-bundle: skip the final Euclidean bundle adjustment (default: run it).\n"
          "--small-ram: the bundle adjustments\n"
          "and K's standard deviations matrix-free (conjugate gradients, no stored\n"
          "Jacobian or reduced matrix) - the arena a microcontroller would need\n"
          "(printed at the end), at a few times the time (default: dense).\n"
          "Progress goes to stderr, one line per stage with the elapsed time and\n"
          "the previous stage's time, whatever stderr is connected to\n"
          "(--progress=text, the default); --progress=json writes one JSON object\n"
          "a line instead ({\"event\": \"input\"|\"stage\"|\"end\"|\"warning\", ...};\n"
          "errors stay plain text lines, the exit status says).  Each\n"
          "stage's time is also in model.json (\"stage_times\").  --quiet silences\n"
          "everything but errors (stdout and progress).\n"
          "Exit status 0 on success, 1 when the reconstruction failed (model.json\n"
          "is still written, with the reason) or an output file could not be\n"
          "written, 2 for unusable input (also an --out path too long).\n", f);
}

/* ---- progress: one line per stage on stderr, the stage times kept ------- */

typedef struct {
    int mode;                 /* 0 off, 1 text, 2 JSON                      */
    int method;
    double t0, t_run, t_stage;
    int cur;                  /* stage running (-1: none yet)                */
    int n;                    /* stages timed                                */
    int id[MVG_MODEL_MAX_STAGES];
    double sec[MVG_MODEL_MAX_STAGES];
} cli_prog;

static void prog_json_str(const char *s)
{
    fputc('"', stderr);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') fputc('\\', stderr);
        fputc(*s, stderr);
    }
    fputc('"', stderr);
}

/* close the running stage at time now */
static void prog_close(cli_prog *p, double now)
{
    if (p->cur >= 0 && p->n < MVG_MODEL_MAX_STAGES) {
        p->id[p->n] = p->cur;
        p->sec[p->n++] = now - p->t_stage;
    }
}

static int progress(void *user, int stage)
{
    cli_prog *p = (cli_prog *)user;
    double now = cli_now();
    int prev = p->cur;
    prog_close(p, now);
    p->cur = stage;
    p->t_stage = now;
    if (p->mode == 1) {
        fprintf(stderr, "[%8.2f s] stage %d: %s", now - p->t0, stage, mvg_model_stage_name(p->method, stage));
        if (prev >= 0) fprintf(stderr, " (stage %d took %.2f s)", prev, p->sec[p->n - 1]);
        fputc('\n', stderr);
    } else if (p->mode == 2) {
        fprintf(stderr, "{\"event\": \"stage\", \"stage\": %d, \"name\": ", stage);
        prog_json_str(mvg_model_stage_name(p->method, stage));
        fprintf(stderr, ", \"elapsed_s\": %.6f", now - p->t0);
        if (prev >= 0) fprintf(stderr, ", \"previous_stage\": %d, \"previous_stage_s\": %.6f", prev, p->sec[p->n - 1]);
        fputs("}\n", stderr);
    }
    fflush(stderr);
    return 0;
}

static void prog_end(cli_prog *p, mvg_status st)
{
    double now = cli_now();
    int last = p->cur;
    prog_close(p, now);
    p->cur = -1;
    if (p->mode == 1) {
        fprintf(stderr, "[%8.2f s] %s: %s", now - p->t0, st == MVG_OK ? "done" : "failed", mvg_status_name(st));
        if (last >= 0) fprintf(stderr, " (stage %d took %.2f s)", last, p->sec[p->n - 1]);
        fputc('\n', stderr);
    } else if (p->mode == 2) {
        fprintf(stderr, "{\"event\": \"end\", \"status\": \"%s\", \"elapsed_s\": %.6f", mvg_status_name(st), now - p->t0);
        if (last >= 0) fprintf(stderr, ", \"previous_stage\": %d, \"previous_stage_s\": %.6f", last, p->sec[p->n - 1]);
        fputs("}\n", stderr);
    }
    fflush(stderr);
}

/* ---- the output files: written into DIR/.mvg-tmp-XXXXXX, then renamed -- */

#define N_OUT 6
static const char *const out_name[N_OUT] = {"model.json", "points.ply", "cameras.txt",
                                            "images.txt", "points3D.txt", "model.svg"};
#define TMP_TEMPLATE ".mvg-tmp-XXXXXX"

/* 0 when every path the writer builds under dir fits (checked before
 * anything is computed or written) */
static int out_paths_fit(const char *dir)
{
    char buf[CLI_PATH_MAX], tmp[CLI_PATH_MAX];
    int i;
    if (cli_path(tmp, sizeof tmp, dir, TMP_TEMPLATE)) return 1;
    for (i = 0; i < N_OUT; i++)
        if (cli_path(buf, sizeof buf, tmp, out_name[i]) || cli_path(buf, sizeof buf, dir, out_name[i])) return 1;
    return 0;
}

static void rm_tmp(const char *tmp)
{
    char p[CLI_PATH_MAX];
    int i;
    for (i = 0; i < N_OUT; i++)
        if (!cli_path(p, sizeof p, tmp, out_name[i])) unlink(p);
    rmdir(tmp);
}

/* Write model.json (all = 0: a failed reconstruction) or every file (all
 * = 1) into a temporary directory inside dir, then rename them into dir;
 * with all = 0 the other five names are removed from dir.  0 on success;
 * on failure the exit status (CLI_USAGE for a name the system finds too
 * long, else CLI_FAILED) and dir is as it was. */
static int write_outputs(const char *dir, const mvg_model *m, const mvg_tracks *t, int all)
{
    char tmp[CLI_PATH_MAX], src[CLI_PATH_MAX], dst[CLI_PATH_MAX], err[CLI_PATH_MAX + 256];
    int i, n = all ? N_OUT : 1;
    struct stat sb;
    mvg_status st = MVG_OK;
    if (cli_mkdir(dir)) {
        int e = errno;
        fprintf(stderr, "mvg reconstruct: cannot create %s: %s\n", dir, strerror(e));
        return e == ENAMETOOLONG ? CLI_USAGE : CLI_FAILED;   /* a name too long: unusable input */
    }
    if (cli_path(tmp, sizeof tmp, dir, TMP_TEMPLATE) || !mkdtemp(tmp)) {
        int e = errno;
        fprintf(stderr, "mvg reconstruct: cannot create a temporary directory in %s: %s\n", dir, strerror(e));
        return e == ENAMETOOLONG ? CLI_USAGE : CLI_FAILED;
    }
    /* the paths fit: out_paths_fit was checked first */
    cli_path(src, sizeof src, tmp, out_name[0]);
    st = mvg_model_write_json(src, m, err, sizeof err);
    if (st == MVG_OK && all) {
        cli_path(src, sizeof src, tmp, out_name[1]);
        st = mvg_model_write_ply(src, m, err, sizeof err);
        if (st == MVG_OK) st = mvg_model_write_colmap(tmp, m, t, err, sizeof err);
        cli_path(src, sizeof src, tmp, out_name[5]);
        if (st == MVG_OK) st = mvg_model_write_svg(src, m, err, sizeof err);
    }
    if (st != MVG_OK) {
        fprintf(stderr, "mvg reconstruct: %s (nothing written to %s)\n", err, dir);
        rm_tmp(tmp);
        return 1;
    }
    /* every target must be a file (or absent) before the first rename */
    for (i = 0; i < n; i++) {
        cli_path(dst, sizeof dst, dir, out_name[i]);
        if (lstat(dst, &sb) == 0 && !S_ISREG(sb.st_mode)) {
            fprintf(stderr, "mvg reconstruct: %s exists and is not a regular file (nothing written to %s)\n", dst, dir);
            rm_tmp(tmp);
            return 1;
        }
    }
    for (i = 0; i < n; i++) {
        cli_path(src, sizeof src, tmp, out_name[i]);
        cli_path(dst, sizeof dst, dir, out_name[i]);
        if (rename(src, dst) != 0) {
            fprintf(stderr, "mvg reconstruct: cannot rename %s to %s: %s\n", src, dst, strerror(errno));
            rm_tmp(tmp);
            return 1;
        }
    }
    /* a failed run: no earlier model's files stay beside its model.json */
    for (i = n; i < N_OUT; i++) {
        cli_path(dst, sizeof dst, dir, out_name[i]);
        if (lstat(dst, &sb) == 0 && S_ISREG(sb.st_mode)) unlink(dst);
    }
    rm_tmp(tmp);
    return 0;
}

/* ---- helpers ------------------------------------------------------------ */

/* 1 when every track is seen in every view (what factorization needs) */
static int tracks_complete(const mvg_tracks *t)
{
    return t->n_obs == t->n_views * t->n_tracks;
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

/* Width and height from a binary or ASCII PGM/PPM header; 0 on success. */
static int pnm_size(const char *path, int *w, int *h)
{
    FILE *f = fopen(path, "rb");
    int c, k, v[2] = {0, 0};
    if (!f) return 1;
    if (fgetc(f) != 'P' || ((c = fgetc(f)) != '2' && c != '3' && c != '5' && c != '6')) { fclose(f); return 1; }
    for (k = 0; k < 2; k++) {
        c = fgetc(f);
        for (;;) {      /* white space and comments */
            if (c == '#') while (c != EOF && c != '\n') c = fgetc(f);
            else if (c == ' ' || c == '\t' || c == '\r' || c == '\n') c = fgetc(f);
            else break;
        }
        if (c < '0' || c > '9') { fclose(f); return 1; }
        while (c >= '0' && c <= '9' && v[k] < 1000000) { v[k] = 10 * v[k] + (c - '0'); c = fgetc(f); }
    }
    fclose(f);
    if (v[0] <= 0 || v[1] <= 0 || v[0] >= 1000000 || v[1] >= 1000000) return 1;
    *w = v[0];
    *h = v[1];
    return 0;
}

/* The image size of an Oxford NAME.nview-corners from NAME.000.pgm/.ppm. */
static int oxford_image_size(const char *tracks, int *w, int *h, char *from, size_t len)
{
    static const char *const ext[2] = {".000.pgm", ".000.ppm"};
    const char *suf = ".nview-corners";
    size_t L = strlen(tracks), ls = strlen(suf);
    char p[CLI_PATH_MAX];
    int i;
    if (L <= ls || strcmp(tracks + L - ls, suf) != 0) return 1;
    for (i = 0; i < 2; i++) {
        int n = snprintf(p, sizeof p, "%.*s%s", (int)(L - ls), tracks, ext[i]);
        if (n < 0 || (size_t)n >= sizeof p) return 1;
        if (pnm_size(p, w, h) == 0) {
            const char *b = strrchr(p, '/');
            snprintf(from, len, "%.60s", b ? b + 1 : p);
            return 0;
        }
    }
    return 1;
}

/* "outliers: ..." and "per-view inliers: ..." */
static void print_verdicts(const mvg_model *m, const mvg_tracks *t, const mvg_reconstruct_report *rep,
                           int robust, int thr_set)
{
    int i, k, used = 0, *seen;
    for (k = 0; k < m->n_views; k++) used += m->view_ok[k] ? m->view_inliers[k] : 0;
    used += m->n_outliers;
    if (!robust)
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
    char err[CLI_PATH_MAX + 256];
    int i, quiet = 0, seed = 1, zero_skew = 0, square = 0, no_bundle = 0, rc, kan = 0;
    int small_ram = 0, robust = 1, img_w = 0, img_h = 0, pmode = 1, full_k = 0, pp_set = 0;
    double ppx = 0, ppy = 0;
    double inlier_thr = 0;
    mvg_kanatani_options ko;
    mvg_kanatani_report kr;
    mvg_status st;
    size_t need;
    cli_prog prog;

    memset(&prog, 0, sizeof prog);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (cli_is_help(a)) { help(stdout); return CLI_OK; }
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--progress=text")) pmode = 1;
        else if (!strcmp(a, "--progress=json")) pmode = 2;
        else if (!strncmp(a, "--progress", 10)) {
            fprintf(stderr, "mvg reconstruct: %s: expected --progress=text or --progress=json\n", a);
            return CLI_USAGE;
        }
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
        else if (!strcmp(a, "--image-size")) {
            if (cli_int("reconstruct", "--image-size W", v, 1, 999999, &img_w) ||
                cli_int("reconstruct", "--image-size H", i + 2 < argc ? argv[i + 2] : NULL, 1, 999999, &img_h))
                return CLI_USAGE;
            i += 2;
        }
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
    if (out && (!*out || out_paths_fit(out))) {
        fprintf(stderr, "mvg reconstruct: --out %s: path %s (the files need at most %d characters "
                        "with their names)\n", *out ? "..." : "''", *out ? "too long" : "empty", CLI_PATH_MAX - 1);
        return CLI_USAGE;
    }
    kan = !strcmp(method, "factorization");
    if (quiet) {
        cli_silence_stdout();
        pmode = 0;
    }
    prog.mode = pmode;
    prog.method = kan ? MVG_RECON_METHOD_FACTORIZATION : MVG_RECON_METHOD_HARTLEY;
    prog.cur = -1;
    prog.t0 = cli_now();
    st = mvg_tracks_load(file, &t, err, sizeof err);
    if (st != MVG_OK) { fprintf(stderr, "mvg reconstruct: %s\n", err); return CLI_USAGE; }
    printf("input: %s: %d views, %d tracks, %d observations\n", file, t.n_views, t.n_tracks, t.n_obs);
    if (pmode == 1)
        fprintf(stderr, "[%8.2f s] read %s: %d views, %d tracks, %d observations\n", cli_now() - prog.t0, file,
                t.n_views, t.n_tracks, t.n_obs);
    else if (pmode == 2) {
        fprintf(stderr, "{\"event\": \"input\", \"file\": ");
        prog_json_str(file);
        fprintf(stderr, ", \"views\": %d, \"tracks\": %d, \"observations\": %d, \"elapsed_s\": %.6f}\n", t.n_views,
                t.n_tracks, t.n_obs, cli_now() - prog.t0);
    }

    mvg_reconstruct_options_default(&o);
    o.flags = (zero_skew ? MVG_RECON_ZERO_SKEW : 0) | (square ? MVG_RECON_SQUARE_PIXELS : 0) |
              (pp_set ? MVG_RECON_FIXED_PP : 0);
    o.calib_auto = !full_k;      /* no flag: the calibration model is chosen (mvg/recon.h) */
    o.principal_point[0] = (mvg_real)ppx;
    o.principal_point[1] = (mvg_real)ppy;
    o.principal_point_set = pp_set;
    {
        /* the image size, when known (--image-size, else an Oxford
         * sequence's NAME.000.pgm header), is the frame the calibration
         * model is judged in and the centre a held principal point takes
         * (mvg/recon.h, options.image_size) */
        int iw = img_w, ih = img_h;
        char from[64];
        if (!(iw > 0 && ih > 0) && oxford_image_size(file, &iw, &ih, from, sizeof from) != 0) iw = ih = 0;
        if (iw > 0 && ih > 0) {
            o.image_size[0] = (mvg_real)iw;
            o.image_size[1] = (mvg_real)ih;
        }
    }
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
    o.method = prog.method;
    o.kanatani_report = &kr;
    o.progress = progress;
    o.progress_user = &prog;
    mvg_kanatani_options_default(&ko);
    if (kan && !tracks_complete(&t)) {
        ko.projective = MVG_KAN_PROJ_SEQUENTIAL;
        printf("method factorization: %d of %d observations missing, so the projective stage is "
               "Hartley's sequential one (§6); factorization needs every track in every view\n",
               t.n_views * t.n_tracks - t.n_obs, t.n_views * t.n_tracks);
    }
    need = mvg_reconstruct_workspace(&t, &o);
    if (need == 0) { fprintf(stderr, "mvg reconstruct: %s: input rejected by the size query\n", file); mvg_tracks_free(&t); return CLI_USAGE; }

    memset(&res, 0, sizeof res);
    memset(&rep, 0, sizeof rep);
    memset(&kr, 0, sizeof kr);
    res.R = (mvg_real *)calloc(9 * (size_t)t.n_views + 1, sizeof(mvg_real));
    res.t = (mvg_real *)calloc(3 * (size_t)t.n_views + 1, sizeof(mvg_real));
    res.X = (mvg_real *)calloc(3 * (size_t)t.n_tracks + 1, sizeof(mvg_real));
    res.view_ok = (unsigned char *)calloc((size_t)t.n_views + 1, 1);
    res.view_rms = (mvg_real *)calloc((size_t)t.n_views + 1, sizeof(mvg_real));
    res.view_inliers = (int *)calloc((size_t)t.n_views + 1, sizeof(int));
    res.point_ok = (unsigned char *)calloc((size_t)t.n_tracks + 1, 1);
    res.obs_inlier = (unsigned char *)calloc((size_t)t.n_obs + 1, 1);
    memset(&m, 0, sizeof m);
    if (!res.R || !res.t || !res.X || !res.view_ok || !res.view_rms || !res.view_inliers || !res.point_ok ||
        !res.obs_inlier) {
        fprintf(stderr, "mvg reconstruct: out of memory\n");
        rc = CLI_FAILED;
        goto done;
    }
    cli_arena(&ws, need, &buf);
    prog.t_run = prog.t_stage = cli_now();
    prog.cur = 0;   /* the input checks, until stage 1 starts */
    st = mvg_reconstruct(&t, &o, &res, &rep, &ws);
    prog_end(&prog, st);

    /* the model the writers take, from the library */
    if (mvg_model_from_result(&m, &t, &o, st, &res, &rep) != MVG_OK) {
        fprintf(stderr, "mvg reconstruct: out of memory\n");
        rc = CLI_FAILED;
        goto done;
    }
    if (m.n_views) view_names(file, m.n_views, m.view_names);
    if (kan && kr.daq_poor)
        mvg_model_add_warning(&m, kr.searched
                    ? "the dual-absolute-quadric start was poor (camera off its zero-skew, unit-aspect model, "
                      "or near-critical motion): the plane at infinity came from the cheiral search (Hartley §9)"
                    : "the dual-absolute-quadric start was poor (camera off its zero-skew, unit-aspect model, "
                      "or near-critical motion): compare with --method hartley");
    m.total_seconds = cli_now() - prog.t0;
    for (i = 0; i < prog.n; i++) {
        m.stage_id[i] = prog.id[i];
        m.stage_seconds[i] = prog.sec[i];
        snprintf(m.stage_label[i], sizeof m.stage_label[i], "%s", mvg_model_stage_name(prog.method, prog.id[i]));
    }
    m.n_stage_times = prog.n;

    if (st != MVG_OK) {
        fprintf(stderr, "mvg reconstruct: %s\n", m.message);
        for (i = 0; i < m.n_warnings; i++) fprintf(stderr, "warning: %s\n", m.warnings[i]);
        if (out && write_outputs(out, &m, &t, 0) == 0)
            printf("wrote %s/model.json (the failure; the other files of an earlier model removed)\n", out);
        rc = st == MVG_EINVAL ? CLI_USAGE : CLI_FAILED;
        goto done;
    }
    /* the COLMAP export: image size, the exported model's errors, skew */
    if (img_w > 0) {
        m.image_size[0] = img_w;
        m.image_size[1] = img_h;
        snprintf(m.image_size_from, sizeof m.image_size_from, "--image-size");
    } else if (oxford_image_size(file, &m.image_size[0], &m.image_size[1], m.image_size_from,
                                 sizeof m.image_size_from) != 0) {
        m.image_size[0] = m.image_size[1] = 0;
        snprintf(m.image_size_from, sizeof m.image_size_from, "observations");
    }
    if (out && mvg_model_colmap_info(&m, &t, &m.image_size[0], &m.image_size[1]) == MVG_OK &&
        isfinite(m.colmap_rms_px) && isfinite(m.colmap_rms_skew_px) && m.colmap_skew_px != 0 &&
        m.colmap_rms_px > 1.01 * m.colmap_rms_skew_px && m.colmap_rms_px > m.colmap_rms_skew_px + 0.01) {
        char w[300];
        snprintf(w, sizeof w, "COLMAP export: K's skew %.4g px is dropped (the PINHOLE model has none): the "
                              "exported model's RMS reprojection error is %.4g px against %.4g px with the skew",
                 m.colmap_skew_px, m.colmap_rms_px, m.colmap_rms_skew_px);
        mvg_model_add_warning(&m, w);
        if (pmode == 1) fprintf(stderr, "mvg reconstruct: warning: %s\n", w);
        else if (pmode == 2) {
            fputs("{\"event\": \"warning\", \"text\": ", stderr);
            prog_json_str(w);
            fputs("}\n", stderr);
        }
    }

    printf("calibration model: %s%s\n", mvg_recon_calib_model_name(rep.calib_model),
           rep.calib_no_selection ? " (no selection: the factorization route estimates the K its options give)" : "");
    printf("K =\n");
    for (i = 0; i < 3; i++) printf("  [%12.4f %12.4f %12.4f]\n", (double)m.K[3 * i], (double)m.K[3 * i + 1], (double)m.K[3 * i + 2]);
    if (m.has_K_std)
        printf("  k_u %.3f +- %.3g   k_v %.3f +- %.3g   skew %.3f +- %.3g\n  p_u %.3f +- %.3g   p_v %.3f +- %.3g   (k_u/k_v %.5f)\n",
               (double)m.K[0], (double)m.K_std[0], (double)m.K[4], (double)m.K_std[3], (double)m.K[1],
               (double)m.K_std[1], (double)m.K[2], (double)m.K_std[2], (double)m.K[5], (double)m.K_std[4],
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
    print_verdicts(&m, &t, &rep, robust, inlier_thr > 0);
    for (i = 0; i < m.n_warnings; i++) printf("warning: %s\n", m.warnings[i]);
    printf("time: %.3f s, workspace %.2f MB (peak %.2f MB)\n", cli_now() - prog.t0, (double)need / 1e6,
           (double)mvg_arena_high_water(&ws) / 1e6);
    rc = CLI_OK;
    if (out) {
        int w = write_outputs(out, &m, &t, 1);
        if (w != 0) rc = w;
        else printf("wrote %s/{model.json,points.ply,cameras.txt,images.txt,points3D.txt,model.svg}\n", out);
    }
done:
    free(buf);
    free(res.R);
    free(res.t);
    free(res.X);
    free(res.view_ok);
    free(res.view_rms);
    free(res.view_inliers);
    free(res.point_ok);
    free(res.obs_inlier);
    mvg_model_free(&m);
    mvg_tracks_free(&t);
    return rc;
}

/* tests/test_cli_out.c - the built `mvg` program's outputs (issue 20 and
 * issue 19 items 13-14): --version, `mvg help CMD`, progress on stderr
 * when redirected (text and JSON lines), --quiet, per-stage times in
 * model.json, the same progress rule for `mvg ba` and `mvg lp`, the
 * COLMAP export (per-point errors, --image-size, the skew-dropped RMS;
 * checked by COLMAP's model_analyzer when `colmap` is on the PATH), --out
 * written atomically, --out paths too long. */
#define _XOPEN_SOURCE 700
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <unistd.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include "testutil.h"
#include "mvg/model_io.h"
#include "mvg/version.h"
#include "../src/io/json_priv.h"

static char mvg_bin[1024], tmpdir[256];
static char out_txt[320], err_txt[320];

/* Run "mvg ARGS" (printf-style), stdout to out.txt, stderr to err.txt;
 * the exit status. */
static int runf(const char *fmt, ...)
{
    static char args[16384], cmd[20000];
    va_list ap;
    int rc;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "%s %s > %s 2> %s", mvg_bin, args, out_txt, err_txt);
    rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* the whole file (static buffer, NUL-terminated; "" when absent) */
static const char *slurp(const char *path)
{
    static char buf[1 << 20];
    size_t n = 0;
    FILE *f = fopen(path, "rb");
    buf[0] = 0;
    if (!f) return buf;
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return buf;
}

static int file_has(const char *path, const char *s)
{
    const char *b = slurp(path);
    if (!strstr(b, s)) { print_error("%s lacks '%s':\n%s\n", path, s, b); return 0; }
    return 1;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

static const char *tpath(const char *rel)
{
    static char p[8][600];
    static int k;
    k = (k + 1) % 8;
    snprintf(p[k], sizeof p[k], "%s/%s", tmpdir, rel);
    return p[k];
}

/* a Table 2 scene (sigma 0.5 px, skew -50) in tmpdir/scene */
static void scene(void)
{
    static int made;
    if (made) return;
    assert_int_equal(runf("synth --table2 --noise 0.5 --seed 11 --out %s/scene", tmpdir), 0);
    made = 1;
}

/* parse a JSON file with the io layer's reader */
static void parse_json(const char *path, mvg_js *root)
{
    char msg[200];
    const char *b = slurp(path);
    assert_int_equal(mvg__js_parse(b, strlen(b), root, msg, sizeof msg), 0);
    assert_int_equal(root->type, MVG_JS_OBJ);
}

static void test_version_and_help(void **state)
{
    static const char *const cmds[6] = {"reconstruct", "synth", "eval", "ba", "lp", "tables"};
    char want[64];
    int i;
    (void)state;
    assert_int_equal(runf("--version"), 0);
    snprintf(want, sizeof want, "mvg %d.%d.%d", MVG_VERSION_MAJOR, MVG_VERSION_MINOR, MVG_VERSION_PATCH);
    assert_true(file_has(out_txt, want));
    assert_true(file_has(out_txt, mvg_version(NULL, NULL, NULL)));
    for (i = 0; i < 6; i++) {
        char usage[64];
        snprintf(usage, sizeof usage, "%s", cmds[i]);
        /* mvg help CMD prints the command's help, as mvg CMD --help */
        assert_int_equal(runf("help %s", cmds[i]), 0);
        assert_true(file_has(out_txt, usage));
        {
            static char a[1 << 16];
            snprintf(a, sizeof a, "%s", slurp(out_txt));
            assert_int_equal(runf("%s --help", cmds[i]), 0);
            assert_string_equal(a, slurp(out_txt));
        }
    }
    assert_int_equal(runf("help nosuch"), 2);
    assert_true(file_has(err_txt, "unknown command 'nosuch'"));
    /* defaults stated */
    assert_int_equal(runf("help synth"), 0);
    assert_true(file_has(out_txt, "--noise 0"));
    assert_int_equal(runf("help reconstruct"), 0);
    assert_true(file_has(out_txt, "(default 1)"));
    assert_true(file_has(out_txt, "--progress=text, the default"));
    assert_int_equal(runf("help ba"), 0);
    assert_true(file_has(out_txt, "auto (default)"));
    assert_true(file_has(out_txt, "(default 100)"));
    assert_true(file_has(out_txt, "(default none"));
    assert_true(file_has(out_txt, "whatever stderr is connected to"));
    assert_int_equal(runf("help lp"), 0);
    assert_true(file_has(out_txt, "(default 0: automatic"));
    assert_true(file_has(out_txt, "whatever it is connected to"));
    assert_int_equal(runf("help tables"), 0);
    assert_true(file_has(out_txt, "(default all)"));
    assert_true(file_has(out_txt, "(default 1)"));
    assert_int_equal(runf("help eval"), 0);
    assert_true(file_has(out_txt, "No options"));
}

/* Progress on stderr though it is a file, one line per stage with the
 * time; JSON lines; --quiet silences both streams; stage times in
 * model.json add up to no more than the total. */
static void test_progress_and_quiet(void **state)
{
    mvg_js root;
    const mvg_js *st, *tot;
    const char *e;
    double sum = 0;
    int i, lines = 0, stages = 0, ends = 0, warns = 0;
    (void)state;
    scene();
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s/p1", tmpdir, tmpdir), 0);
    assert_true(file_has(err_txt, "] stage 1: projective reconstruction"));
    assert_true(file_has(err_txt, "(stage 1 took "));
    assert_true(file_has(err_txt, "] done: MVG_OK (stage 6 took "));
    assert_true(file_has(out_txt, "overall RMS reprojection error"));
    parse_json(tpath("p1/model.json"), &root);
    tot = mvg__js_get(&root, "time_s");
    st = mvg__js_get(&root, "stage_times");
    assert_true(tot && tot->type == MVG_JS_NUM && tot->num > 0);
    assert_true(st && st->type == MVG_JS_ARR && st->n >= 5);
    for (i = 0; i < st->n; i++) {
        const mvg_js *s = mvg__js_get(&st->items[i], "seconds"), *id = mvg__js_get(&st->items[i], "stage"),
                     *nm = mvg__js_get(&st->items[i], "name");
        assert_true(s && s->type == MVG_JS_NUM && s->num >= 0);
        assert_true(id && id->type == MVG_JS_NUM && nm && nm->type == MVG_JS_STR);
        if (i) assert_true(id->num > mvg__js_get(&st->items[i - 1], "stage")->num);
        sum += s->num;
    }
    assert_true(sum <= tot->num + 1e-6);
    mvg__js_free(&root);

    /* JSON lines: every stderr line an object with an "event" */
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --progress=json --out %s/pj", tmpdir, tmpdir), 0);
    e = slurp(err_txt);
    while (*e) {
        const char *nl = strchr(e, '\n');
        char msg[200];
        mvg_js ev;
        const mvg_js *kind;
        assert_non_null(nl);
        if (mvg__js_parse(e, (size_t)(nl - e), &ev, msg, sizeof msg) != 0) {
            print_error("not a JSON line (%s): %.*s\n", msg, (int)(nl - e), e);
            fail();
        }
        kind = mvg__js_get(&ev, "event");
        assert_true(kind && kind->type == MVG_JS_STR);
        stages += strcmp(kind->str, "stage") == 0;
        warns += strcmp(kind->str, "warning") == 0;
        ends += strcmp(kind->str, "end") == 0;
        if (strcmp(kind->str, "warning") != 0) assert_non_null(mvg__js_get(&ev, "elapsed_s"));
        mvg__js_free(&ev);
        lines++;
        e = nl + 1;
    }
    assert_true(stages >= 5);
    assert_int_equal(ends, 1);
    assert_int_equal(warns, 1);   /* the skew COLMAP's model drops */
    assert_int_equal(lines, stages + 3);
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --progress=xml", tmpdir), 2);

    /* --quiet: nothing at all on success, the error on failure */
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --quiet --out %s/q", tmpdir, tmpdir), 0);
    assert_string_equal(slurp(out_txt), "");
    assert_string_equal(slurp(err_txt), "");
    assert_true(exists(tpath("q/model.json")));
    assert_int_equal(runf("reconstruct %s/nonexistent.tracks --quiet", tmpdir), 2);
    assert_string_equal(slurp(out_txt), "");
    assert_true(file_has(err_txt, "nonexistent.tracks"));
}

/* lines of a text (a trailing line without newline counts) */
static int count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++) n += *s == '\n' || (s[1] == 0);
    return n;
}

/* `mvg ba` and `mvg lp` follow reconstruct's rule: progress on stderr
 * though it is a file (ba one line per iteration, lp a bounded number),
 * --quiet silences everything but errors. */
static void test_ba_lp_progress(void **state)
{
    FILE *f;
    const char *e;
    int i, n = 2100;
    (void)state;
    f = fopen(tpath("g.bal"), "w");
    assert_non_null(f);
    fputs("1 1 1\n0 0 1 2\n0 0 0 0 0 0 1 0 0\n1 2 3\n", f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(runf("ba %s", tpath("g.bal")), 0);
    assert_true(file_has(err_txt, " s] ba: iteration   1  cost "));
    assert_true(file_has(out_txt, "final_cost: "));
    {
        /* one progress line per iteration the report counts */
        const char *it = strstr(slurp(out_txt), "iterations: ");
        int iters;
        assert_non_null(it);
        assert_int_equal(sscanf(it, "iterations: %d", &iters), 1);
        assert_true(iters > 1);
        assert_int_equal(count_lines(slurp(err_txt)), iters);
    }
    /* the default solver is the library's MVG_BA_AUTO (dense at one
     * camera, CHOLMOD build or not): the bits of --solver dense */
    assert_true(file_has(out_txt, "; dense solver (auto), workspace "));
    {
        static char fc[200];
        const char *c = strstr(slurp(out_txt), "final_cost: ");
        assert_non_null(c);
        snprintf(fc, sizeof fc, "%.*s", (int)(strchr(c, '\n') - c), c);
        assert_int_equal(runf("ba %s --solver auto", tpath("g.bal")), 0);
        assert_true(file_has(out_txt, fc));
        assert_true(file_has(out_txt, "; dense solver (auto), workspace "));
        assert_int_equal(runf("ba %s --solver dense", tpath("g.bal")), 0);
        assert_true(file_has(out_txt, fc));
        assert_true(file_has(out_txt, "; dense solver, workspace "));
    }
    assert_int_equal(runf("ba %s --quiet", tpath("g.bal")), 0);
    assert_string_equal(slurp(out_txt), "");
    assert_string_equal(slurp(err_txt), "");
    assert_int_equal(runf("ba %s --quiet", tpath("nonexistent.bal")), 2);
    assert_string_equal(slurp(out_txt), "");
    assert_true(file_has(err_txt, "nonexistent.bal"));

    /* min sum x_i subject to x_i >= 1: one pivot per row, 2100 iterations */
    f = fopen(tpath("g.mps"), "w");
    assert_non_null(f);
    fputs("NAME G\nROWS\n N obj\n", f);
    for (i = 0; i < n; i++) fprintf(f, " G r%d\n", i);
    fputs("COLUMNS\n", f);
    for (i = 0; i < n; i++) fprintf(f, " c%d obj 1 r%d 1\n", i, i);
    fputs("RHS\n", f);
    for (i = 0; i < n; i++) fprintf(f, " rhs r%d 1\n", i);
    fputs("ENDATA\n", f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(runf("lp %s", tpath("g.mps")), 0);
    assert_true(file_has(out_txt, "objective: 2100\n"));
    e = slurp(err_txt);
    /* iterations 1000 and 2000, and the start of phase 2: no more */
    assert_true(file_has(err_txt, " s] lp: iteration 1000, phase 1"));
    assert_true(file_has(err_txt, " s] lp: iteration 2000, phase 1"));
    assert_true(file_has(err_txt, ", phase 2, infeasibility 0\n"));
    assert_int_equal(count_lines(e), 3);
    assert_int_equal(runf("lp %s --quiet", tpath("g.mps")), 0);
    assert_string_equal(slurp(out_txt), "");
    assert_string_equal(slurp(err_txt), "");
}

/* mean of the ERROR column of points3D.txt, and the number of points */
static double mean_point_error(const char *path, int *n)
{
    FILE *f = fopen(path, "r");
    static char line[1 << 16];
    double sum = 0;
    *n = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        int id;
        double x, y, z, e;
        int r, g, b;
        if (line[0] == '#') continue;
        assert_int_equal(sscanf(line, "%d %lf %lf %lf %d %d %d %lf", &id, &x, &y, &z, &r, &g, &b, &e), 8);
        assert_true(e >= 0);
        sum += e;
        (*n)++;
    }
    fclose(f);
    return *n ? sum / *n : -1;
}

static double colmap_num(const mvg_js *c, const char *key)
{
    const mvg_js *v = mvg__js_get(c, key);
    assert_true(v && v->type == MVG_JS_NUM);
    return v->num;
}

static void test_colmap_export(void **state)
{
    mvg_js root;
    const mvg_js *c, *w;
    double mean, rms, rms_skew, skew, full;
    int n, i, warned = 0;
    (void)state;
    scene();
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s/c1 --image-size 1100 950", tmpdir, tmpdir), 0);
    assert_true(file_has(tpath("c1/cameras.txt"), "\n1 PINHOLE 1100 950 "));
    mean = mean_point_error(tpath("c1/points3D.txt"), &n);
    assert_int_equal(n, 50);
    parse_json(tpath("c1/model.json"), &root);
    c = mvg__js_get(&root, "colmap");
    assert_true(c && c->type == MVG_JS_OBJ);
    assert_int_equal((int)colmap_num(c, "width"), 1100);
    assert_int_equal((int)colmap_num(c, "height"), 950);
    /* the file's errors are the ones model.json states */
    assert_true(fabs(colmap_num(c, "mean_error_px") - mean) <= 1e-9 * mean);
    rms = colmap_num(c, "rms_px");
    rms_skew = colmap_num(c, "rms_with_skew_px");
    skew = colmap_num(c, "skew_dropped_px");
    full = mvg__js_get(&root, "rms_px")->num;
    /* with the skew kept the export's RMS is the model's (same
     * observations: every point has its 15); the scene's skew is -50 px,
     * so dropping it costs pixels, and is warned about */
    /* (the library's RMS is summed in mvg_real, the writer's in double) */
    assert_true(fabs(rms_skew - full) <= 1000 * (double)MVG_EPS * full);
    assert_true(skew < -40 && skew > -60);
    assert_true(rms > 2 * rms_skew);
    w = mvg__js_get(&root, "warnings");
    for (i = 0; i < w->n; i++) warned += strstr(w->items[i].str, "COLMAP export: K's skew") != NULL;
    assert_int_equal(warned, 1);
    assert_true(file_has(err_txt, "warning: COLMAP export: K's skew"));
    mvg__js_free(&root);

    /* K without skew (--zero-skew): nothing dropped, no warning */
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --zero-skew --out %s/c0", tmpdir, tmpdir), 0);
    parse_json(tpath("c0/model.json"), &root);
    c = mvg__js_get(&root, "colmap");
    assert_true(colmap_num(c, "skew_dropped_px") == 0);
    assert_true(colmap_num(c, "rms_px") == colmap_num(c, "rms_with_skew_px"));
    assert_null(strstr(slurp(err_txt), "COLMAP export"));
    mvg__js_free(&root);

    /* COLMAP 3.8 itself, when installed: its mean reprojection error is
     * the mean of the written ERRORs (it prints six decimals) */
    if (system("command -v colmap > /dev/null 2>&1") == 0) {
        static char cmd[2048];
        const char *b, *p;
        double cm;
        snprintf(cmd, sizeof cmd, "colmap model_analyzer --path %s/c1 > %s/ma.txt 2>&1", tmpdir, tmpdir);
        assert_int_equal(system(cmd), 0);
        b = slurp(tpath("ma.txt"));
        p = strstr(b, "Mean reprojection error:");
        assert_non_null(p);
        assert_int_equal(sscanf(p, "Mean reprojection error: %lfpx", &cm), 1);
        assert_true(fabs(cm - mean) <= 1e-6 + 1e-6 * mean);
        print_message("colmap model_analyzer: mean reprojection error %.6f px, ours %.6f px\n", cm, mean);
    } else {
        print_message("colmap not on the PATH: model_analyzer check skipped\n");
    }
}

/* The image size from an Oxford image header beside the tracks: the
 * house (symbolic links to the data set) with a NAME.000.pgm header of
 * 768 x 576, the size of the house's images. */
static void test_colmap_oxford_size(void **state)
{
    static char data[1024], cmd[16384];
    FILE *f;
    mvg_js root;
    const mvg_js *c, *from;
    (void)state;
    static char abs_data[4096];
    if (!tu_data_dir("oxford-house", data, sizeof data)) return;
    assert_non_null(realpath(data, abs_data));
    snprintf(cmd, sizeof cmd, "mkdir -p %s/ox && for f in %s/house.*; do ln -sf \"$f\" %s/ox/; done", tmpdir,
             abs_data, tmpdir);
    assert_int_equal(system(cmd), 0);
    f = fopen(tpath("ox/house.000.pgm"), "wb");
    assert_non_null(f);
    fputs("P5\n# a header only\n768 576\n255\n", f);
    fclose(f);
    assert_int_equal(runf("reconstruct %s/ox/house.nview-corners --out %s/oxr --quiet", tmpdir, tmpdir), 0);
    assert_true(file_has(tpath("oxr/cameras.txt"), "\n1 PINHOLE 768 576 "));
    parse_json(tpath("oxr/model.json"), &root);
    c = mvg__js_get(&root, "colmap");
    assert_non_null(c);
    from = mvg__js_get(c, "size_from");
    assert_true(from && from->type == MVG_JS_STR);
    assert_string_equal(from->str, "house.000.pgm");
    mvg__js_free(&root);
    /* --image-size wins over the header */
    assert_int_equal(runf("reconstruct %s/ox/house.nview-corners --image-size 800 600 --out %s/oxr --quiet",
                          tmpdir, tmpdir), 0);
    assert_true(file_has(tpath("oxr/cameras.txt"), "\n1 PINHOLE 800 600 "));
}

static int is_dir(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

static int no_tmp_left(const char *dir)
{
    static char cmd[16384];
    snprintf(cmd, sizeof cmd, "ls -a %s > /dev/null && ! ls -a %s | grep -q mvg-tmp", dir, dir);
    return system(cmd) == 0;
}

static void test_out_atomic(void **state)
{
    static const char *const files[6] = {"model.json", "points.ply", "cameras.txt",
                                         "images.txt", "points3D.txt", "model.svg"};
    static char keep[1 << 16];
    mvg_model m;
    char err[256];
    int i;
    (void)state;
    scene();
    assert_int_equal(runf("synth --views 2 --points 20 --seed 3 --out %s/two", tmpdir), 0);
    /* a model, then a failed run into the same directory: model.json
     * says why and no earlier file stays beside it */
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s/a", tmpdir, tmpdir), 0);
    for (i = 0; i < 6; i++) assert_true(exists(tpath("a") ) && exists(strcat(strcpy(err, tpath("a/")), files[i])));
    assert_int_equal(runf("reconstruct %s/two/scene.tracks --out %s/a", tmpdir, tmpdir), 1);
    assert_ok(mvg_model_read_json(tpath("a/model.json"), &m, err, sizeof err));
    assert_string_not_equal(m.status, "MVG_OK");
    assert_non_null(strstr(m.message, "failed"));
    mvg_model_free(&m);
    for (i = 1; i < 6; i++) assert_false(exists(strcat(strcpy(err, tpath("a/")), files[i])));
    assert_true(no_tmp_left(tpath("a")));

    /* a writer that cannot write (points.ply a directory): exit 1 and the
     * earlier model untouched, model.json included */
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --zero-skew --out %s/b", tmpdir, tmpdir), 0);
    snprintf(keep, sizeof keep, "%s", slurp(tpath("b/model.json")));
    assert_int_equal(unlink(tpath("b/points.ply")), 0);
    assert_int_equal(mkdir(tpath("b/points.ply"), 0777), 0);
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s/b", tmpdir, tmpdir), 1);
    assert_true(file_has(err_txt, "points.ply exists and is not a regular file"));
    assert_string_equal(keep, slurp(tpath("b/model.json")));
    assert_true(is_dir(tpath("b/points.ply")));
    assert_true(no_tmp_left(tpath("b")));
    /* the obstacle gone, the next run replaces the model */
    assert_int_equal(rmdir(tpath("b/points.ply")), 0);
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s/b", tmpdir, tmpdir), 0);
    assert_ok(mvg_model_read_json(tpath("b/model.json"), &m, err, sizeof err));
    assert_string_equal(m.status, "MVG_OK");
    mvg_model_free(&m);
}

/* --out paths: too long for the program's buffers -> exit 2, nothing
 * created; just under the old 1024-byte buffer -> every file by its full
 * name (issue 19 item 14) */
static void test_out_long_paths(void **state)
{
    static char dir[6000], rel[6000];
    static const char *const files[6] = {"model.json", "points.ply", "cameras.txt",
                                         "images.txt", "points3D.txt", "model.svg"};
    size_t n;
    int i;
    (void)state;
    scene();
    /* 4100 characters */
    n = (size_t)snprintf(dir, sizeof dir, "%s/long", tmpdir);
    while (n < 4100) dir[n++] = 'x';
    dir[n] = 0;
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s", tmpdir, dir), 2);
    assert_true(file_has(err_txt, "too long"));
    assert_false(exists(tpath("long")));   /* refused before any mkdir */
    /* a name longer than the file system takes (300 > NAME_MAX 255) */
    n = (size_t)snprintf(dir, sizeof dir, "%s/", tmpdir);
    for (i = 0; i < 300; i++) dir[n++] = 'n';
    dir[n] = 0;
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s", tmpdir, dir), 2);
    assert_true(file_has(err_txt, "cannot create"));
    assert_false(exists(dir));
    /* ~1018 characters in components of 200 */
    n = (size_t)snprintf(rel, sizeof rel, "%s", tmpdir);
    while (n < 1000) {
        rel[n++] = '/';
        for (i = 0; i < 200 && n < 1018; i++) rel[n++] = 'd';
    }
    rel[n] = 0;
    assert_int_equal(runf("reconstruct %s/scene/scene.tracks --out %s", tmpdir, rel), 0);
    for (i = 0; i < 6; i++) {
        static char p[8000];
        snprintf(p, sizeof p, "%s/%s", rel, files[i]);
        assert_true(exists(p));
    }
    assert_true(no_tmp_left(rel));
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_version_and_help),
        cmocka_unit_test(test_progress_and_quiet),
        cmocka_unit_test(test_ba_lp_progress),
        cmocka_unit_test(test_colmap_export),
        cmocka_unit_test(test_colmap_oxford_size),
        cmocka_unit_test(test_out_atomic),
        cmocka_unit_test(test_out_long_paths),
    };
    char *slash;
    int rc;
    (void)argc;
    /* the program is built beside the tests: BUILD/tests/X -> BUILD/tools/mvg */
    snprintf(mvg_bin, sizeof mvg_bin, "%s", argv[0]);
    slash = strrchr(mvg_bin, '/');
    if (slash) snprintf(slash, sizeof mvg_bin - (size_t)(slash - mvg_bin), "/../tools/mvg");
    else snprintf(mvg_bin, sizeof mvg_bin, "../tools/mvg");
    snprintf(tmpdir, sizeof tmpdir, "/tmp/mvg_cliout_XXXXXX");
    if (!mkdtemp(tmpdir)) return 1;
    snprintf(out_txt, sizeof out_txt, "%s/out.txt", tmpdir);
    snprintf(err_txt, sizeof err_txt, "%s/err.txt", tmpdir);
    rc = cmocka_run_group_tests_name("cli_out", tests, NULL, NULL);
    if (rc == 0) {
        static char cmd[600];
        snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
        if (system(cmd) != 0) rc = 1;
    }
    return rc;
}

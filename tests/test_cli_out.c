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
#include "clitest.h"
#include "mvg/model_io.h"
#include "mvg/version.h"
#include "../src/io/json_priv.h"

/* a Table 2 scene (sigma 0.5 px, skew -50) in cli_tmp/scene */
static void scene(void)
{
    static int made;
    if (made) return;
    assert_int_equal(cli_runf("synth --table2 --noise 0.5 --seed 11 --out %s/scene", cli_tmp), 0);
    made = 1;
}

/* parse a JSON file with the io layer's reader */
static void parse_json(const char *path, mvg_js *root)
{
    char msg[200];
    const char *b = cli_slurp(path);
    assert_int_equal(mvg__js_parse(b, strlen(b), root, msg, sizeof msg), 0);
    assert_int_equal(root->type, MVG_JS_OBJ);
}

static void test_version_and_help(void **state)
{
    static const char *const cmds[6] = {"reconstruct", "synth", "eval", "ba", "lp", "tables"};
    char want[64];
    int i;
    (void)state;
    assert_int_equal(cli_runf("--version"), 0);
    snprintf(want, sizeof want, "mvg %d.%d.%d", MVG_VERSION_MAJOR, MVG_VERSION_MINOR, MVG_VERSION_PATCH);
    assert_true(cli_file_has(cli_out_txt, want));
    assert_true(cli_file_has(cli_out_txt, mvg_version(NULL, NULL, NULL)));
    for (i = 0; i < 6; i++) {
        char usage[64];
        snprintf(usage, sizeof usage, "%s", cmds[i]);
        /* mvg help CMD prints the command's help, as mvg CMD --help */
        assert_int_equal(cli_runf("help %s", cmds[i]), 0);
        assert_true(cli_file_has(cli_out_txt, usage));
        {
            static char a[1 << 16];
            snprintf(a, sizeof a, "%s", cli_slurp(cli_out_txt));
            assert_int_equal(cli_runf("%s --help", cmds[i]), 0);
            assert_string_equal(a, cli_slurp(cli_out_txt));
        }
    }
    assert_int_equal(cli_runf("help nosuch"), 2);
    assert_true(cli_file_has(cli_err_txt, "unknown command 'nosuch'"));
    /* defaults stated */
    assert_int_equal(cli_runf("help synth"), 0);
    assert_true(cli_file_has(cli_out_txt, "--noise 0"));
    assert_int_equal(cli_runf("help reconstruct"), 0);
    assert_true(cli_file_has(cli_out_txt, "(default 1)"));
    assert_true(cli_file_has(cli_out_txt, "--progress=text, the default"));
    assert_int_equal(cli_runf("help ba"), 0);
    assert_true(cli_file_has(cli_out_txt, "auto (default)"));
    assert_true(cli_file_has(cli_out_txt, "(default 100)"));
    assert_true(cli_file_has(cli_out_txt, "(default none"));
    assert_true(cli_file_has(cli_out_txt, "whatever stderr is connected to"));
    assert_int_equal(cli_runf("help lp"), 0);
    assert_true(cli_file_has(cli_out_txt, "(default 0: automatic"));
    assert_true(cli_file_has(cli_out_txt, "whatever it is connected to"));
    assert_int_equal(cli_runf("help tables"), 0);
    assert_true(cli_file_has(cli_out_txt, "(default all)"));
    assert_true(cli_file_has(cli_out_txt, "(default 1)"));
    assert_int_equal(cli_runf("help eval"), 0);
    assert_true(cli_file_has(cli_out_txt, "No options"));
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
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s/p1", cli_tmp, cli_tmp), 0);
    assert_true(cli_file_has(cli_err_txt, "] stage 1: projective reconstruction"));
    assert_true(cli_file_has(cli_err_txt, "(stage 1 took "));
    assert_true(cli_file_has(cli_err_txt, "] done: MVG_OK (stage 6 took "));
    assert_true(cli_file_has(cli_out_txt, "overall RMS reprojection error"));
    parse_json(cli_tp("p1/model.json"), &root);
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
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --progress=json --out %s/pj", cli_tmp, cli_tmp), 0);
    e = cli_slurp(cli_err_txt);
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
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --progress=xml", cli_tmp), 2);

    /* --quiet: nothing at all on success, the error on failure */
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --quiet --out %s/q", cli_tmp, cli_tmp), 0);
    assert_string_equal(cli_slurp(cli_out_txt), "");
    assert_string_equal(cli_slurp(cli_err_txt), "");
    assert_true(cli_exists(cli_tp("q/model.json")));
    assert_int_equal(cli_runf("reconstruct %s/nonexistent.tracks --quiet", cli_tmp), 2);
    assert_string_equal(cli_slurp(cli_out_txt), "");
    assert_true(cli_file_has(cli_err_txt, "nonexistent.tracks"));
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
    f = fopen(cli_tp("g.bal"), "w");
    assert_non_null(f);
    fputs("1 1 1\n0 0 1 2\n0 0 0 0 0 0 1 0 0\n1 2 3\n", f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(cli_runf("ba %s", cli_tp("g.bal")), 0);
    assert_true(cli_file_has(cli_err_txt, " s] ba: iteration   1  cost "));
    assert_true(cli_file_has(cli_out_txt, "final_cost: "));
    {
        /* one progress line per iteration the report counts */
        const char *it = strstr(cli_slurp(cli_out_txt), "iterations: ");
        int iters;
        assert_non_null(it);
        assert_int_equal(sscanf(it, "iterations: %d", &iters), 1);
        assert_true(iters > 1);
        assert_int_equal(count_lines(cli_slurp(cli_err_txt)), iters);
    }
    /* the default solver is the library's MVG_BA_AUTO (dense at one
     * camera, CHOLMOD build or not): the bits of --solver dense */
    assert_true(cli_file_has(cli_out_txt, "; dense solver (auto), workspace "));
    {
        static char fc[200];
        const char *c = strstr(cli_slurp(cli_out_txt), "final_cost: ");
        assert_non_null(c);
        snprintf(fc, sizeof fc, "%.*s", (int)(strchr(c, '\n') - c), c);
        assert_int_equal(cli_runf("ba %s --solver auto", cli_tp("g.bal")), 0);
        assert_true(cli_file_has(cli_out_txt, fc));
        assert_true(cli_file_has(cli_out_txt, "; dense solver (auto), workspace "));
        assert_int_equal(cli_runf("ba %s --solver dense", cli_tp("g.bal")), 0);
        assert_true(cli_file_has(cli_out_txt, fc));
        assert_true(cli_file_has(cli_out_txt, "; dense solver, workspace "));
    }
    assert_int_equal(cli_runf("ba %s --quiet", cli_tp("g.bal")), 0);
    assert_string_equal(cli_slurp(cli_out_txt), "");
    assert_string_equal(cli_slurp(cli_err_txt), "");
    assert_int_equal(cli_runf("ba %s --quiet", cli_tp("nonexistent.bal")), 2);
    assert_string_equal(cli_slurp(cli_out_txt), "");
    assert_true(cli_file_has(cli_err_txt, "nonexistent.bal"));

    /* min sum x_i subject to x_i >= 1: one pivot per row, 2100 iterations */
    f = fopen(cli_tp("g.mps"), "w");
    assert_non_null(f);
    fputs("NAME G\nROWS\n N obj\n", f);
    for (i = 0; i < n; i++) fprintf(f, " G r%d\n", i);
    fputs("COLUMNS\n", f);
    for (i = 0; i < n; i++) fprintf(f, " c%d obj 1 r%d 1\n", i, i);
    fputs("RHS\n", f);
    for (i = 0; i < n; i++) fprintf(f, " rhs r%d 1\n", i);
    fputs("ENDATA\n", f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(cli_runf("lp %s", cli_tp("g.mps")), 0);
    assert_true(cli_file_has(cli_out_txt, "objective: 2100\n"));
    e = cli_slurp(cli_err_txt);
    /* iterations 1000 and 2000, and the start of phase 2: no more */
    assert_true(cli_file_has(cli_err_txt, " s] lp: iteration 1000, phase 1"));
    assert_true(cli_file_has(cli_err_txt, " s] lp: iteration 2000, phase 1"));
    assert_true(cli_file_has(cli_err_txt, ", phase 2, infeasibility 0\n"));
    assert_int_equal(count_lines(e), 3);
    assert_int_equal(cli_runf("lp %s --quiet", cli_tp("g.mps")), 0);
    assert_string_equal(cli_slurp(cli_out_txt), "");
    assert_string_equal(cli_slurp(cli_err_txt), "");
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
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s/c1 --image-size 1100 950", cli_tmp, cli_tmp), 0);
    assert_true(cli_file_has(cli_tp("c1/cameras.txt"), "\n1 PINHOLE 1100 950 "));
    mean = mean_point_error(cli_tp("c1/points3D.txt"), &n);
    assert_int_equal(n, 50);
    parse_json(cli_tp("c1/model.json"), &root);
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
    assert_true(cli_file_has(cli_err_txt, "warning: COLMAP export: K's skew"));
    mvg__js_free(&root);

    /* K without skew (--zero-skew): nothing dropped, no warning */
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --zero-skew --out %s/c0", cli_tmp, cli_tmp), 0);
    parse_json(cli_tp("c0/model.json"), &root);
    c = mvg__js_get(&root, "colmap");
    assert_true(colmap_num(c, "skew_dropped_px") == 0);
    assert_true(colmap_num(c, "rms_px") == colmap_num(c, "rms_with_skew_px"));
    assert_null(strstr(cli_slurp(cli_err_txt), "COLMAP export"));
    mvg__js_free(&root);

    /* COLMAP 3.8 itself, when installed: its mean reprojection error is
     * the mean of the written ERRORs (it prints six decimals) */
    if (system("command -v colmap > /dev/null 2>&1") == 0) {
        static char cmd[2048];
        const char *b, *p;
        double cm;
        snprintf(cmd, sizeof cmd, "colmap model_analyzer --path %s/c1 > %s/ma.txt 2>&1", cli_tmp, cli_tmp);
        assert_int_equal(system(cmd), 0);
        b = cli_slurp(cli_tp("ma.txt"));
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
    snprintf(cmd, sizeof cmd, "mkdir -p %s/ox && for f in %s/house.*; do ln -sf \"$f\" %s/ox/; done", cli_tmp,
             abs_data, cli_tmp);
    assert_int_equal(system(cmd), 0);
    f = fopen(cli_tp("ox/house.000.pgm"), "wb");
    assert_non_null(f);
    fputs("P5\n# a header only\n768 576\n255\n", f);
    fclose(f);
    assert_int_equal(cli_runf("reconstruct %s/ox/house.nview-corners --out %s/oxr --quiet", cli_tmp, cli_tmp), 0);
    assert_true(cli_file_has(cli_tp("oxr/cameras.txt"), "\n1 PINHOLE 768 576 "));
    parse_json(cli_tp("oxr/model.json"), &root);
    c = mvg__js_get(&root, "colmap");
    assert_non_null(c);
    from = mvg__js_get(c, "size_from");
    assert_true(from && from->type == MVG_JS_STR);
    assert_string_equal(from->str, "house.000.pgm");
    mvg__js_free(&root);
    /* the size is also the frame the calibration ladder judges K in: its
     * held principal point is the image centre, not the observations' box */
    assert_true(cli_file_has(cli_tp("oxr/model.json"), "\"principal_point_source\": \"image centre\""));
    /* --image-size wins over the header */
    assert_int_equal(cli_runf("reconstruct %s/ox/house.nview-corners --image-size 800 600 --out %s/oxr --quiet",
                          cli_tmp, cli_tmp), 0);
    assert_true(cli_file_has(cli_tp("oxr/cameras.txt"), "\n1 PINHOLE 800 600 "));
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
    assert_int_equal(cli_runf("synth --views 2 --points 20 --seed 3 --out %s/two", cli_tmp), 0);
    /* a model, then a failed run into the same directory: model.json
     * says why and no earlier file stays beside it */
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s/a", cli_tmp, cli_tmp), 0);
    for (i = 0; i < 6; i++) assert_true(cli_exists(cli_tp("a") ) && cli_exists(strcat(strcpy(err, cli_tp("a/")), files[i])));
    assert_int_equal(cli_runf("reconstruct %s/two/scene.tracks --out %s/a", cli_tmp, cli_tmp), 1);
    assert_ok(mvg_model_read_json(cli_tp("a/model.json"), &m, err, sizeof err));
    assert_string_not_equal(m.status, "MVG_OK");
    assert_non_null(strstr(m.message, "failed"));
    mvg_model_free(&m);
    for (i = 1; i < 6; i++) assert_false(cli_exists(strcat(strcpy(err, cli_tp("a/")), files[i])));
    assert_true(no_tmp_left(cli_tp("a")));

    /* a writer that cannot write (points.ply a directory): exit 1 and the
     * earlier model untouched, model.json included */
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --zero-skew --out %s/b", cli_tmp, cli_tmp), 0);
    snprintf(keep, sizeof keep, "%s", cli_slurp(cli_tp("b/model.json")));
    assert_int_equal(unlink(cli_tp("b/points.ply")), 0);
    assert_int_equal(mkdir(cli_tp("b/points.ply"), 0777), 0);
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s/b", cli_tmp, cli_tmp), 1);
    assert_true(cli_file_has(cli_err_txt, "points.ply exists and is not a regular file"));
    assert_string_equal(keep, cli_slurp(cli_tp("b/model.json")));
    assert_true(is_dir(cli_tp("b/points.ply")));
    assert_true(no_tmp_left(cli_tp("b")));
    /* the obstacle gone, the next run replaces the model */
    assert_int_equal(rmdir(cli_tp("b/points.ply")), 0);
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s/b", cli_tmp, cli_tmp), 0);
    assert_ok(mvg_model_read_json(cli_tp("b/model.json"), &m, err, sizeof err));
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
    n = (size_t)snprintf(dir, sizeof dir, "%s/long", cli_tmp);
    while (n < 4100) dir[n++] = 'x';
    dir[n] = 0;
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s", cli_tmp, dir), 2);
    assert_true(cli_file_has(cli_err_txt, "too long"));
    assert_false(cli_exists(cli_tp("long")));   /* refused before any mkdir */
    /* a name longer than the file system takes (300 > NAME_MAX 255) */
    n = (size_t)snprintf(dir, sizeof dir, "%s/", cli_tmp);
    for (i = 0; i < 300; i++) dir[n++] = 'n';
    dir[n] = 0;
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s", cli_tmp, dir), 2);
    assert_true(cli_file_has(cli_err_txt, "cannot create"));
    assert_false(cli_exists(dir));
    /* ~1018 characters in components of 200 */
    n = (size_t)snprintf(rel, sizeof rel, "%s", cli_tmp);
    while (n < 1000) {
        rel[n++] = '/';
        for (i = 0; i < 200 && n < 1018; i++) rel[n++] = 'd';
    }
    rel[n] = 0;
    assert_int_equal(cli_runf("reconstruct %s/scene/scene.tracks --out %s", cli_tmp, rel), 0);
    for (i = 0; i < 6; i++) {
        static char p[8000];
        snprintf(p, sizeof p, "%s/%s", rel, files[i]);
        assert_true(cli_exists(p));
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
    int rc;
    (void)argc;
    if (cli_init(argv[0], "cliout") != 0) return 1;
    cli_split_stderr = 1;
    rc = cmocka_run_group_tests_name("cli_out", tests, NULL, NULL);
    if (rc == 0 && cli_remove_tmp() != 0) rc = 1;
    return rc;
}

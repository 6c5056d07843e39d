/* tests/test_cli.c - end to end: the built `mvg` program on a synthetic
 * scene, its JSON output checked against the ground truth; exit statuses
 * and file:line messages for unusable input. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <unistd.h>
#include <sys/wait.h>
#include "testutil.h"
#include "clitest.h"
#include "mvg/model_io.h"
#include "mvg/horn.h"

/* `mvg reconstruct` with the given extra options on a Table 2 scene
 * (sigma 0.5 px, written by `mvg synth` into cli_tmp/scene), output into
 * cli_tmp/REC: the JSON model checked against the ground truth. */
static void check_reconstruct(const char *opts, const char *rec, const char *say1, const char *say2)
{
    char args[1024], path[300], err[256];
    mvg_model m, tr;
    mvg_real A[3 * 50], B[3 * 50], rms, sc;
    unsigned char wsbuf[4096];
    mvg_arena ws;
    int i, j, n = 0;
    snprintf(args, sizeof args, "synth --table2 --noise 0.5 --seed 11 --out %s/scene", cli_tmp);
    assert_int_equal(cli_runf("%s", args), 0);
    snprintf(args, sizeof args, "reconstruct %s/scene/scene.tracks %s --out %s/%s", cli_tmp, opts,
             cli_tmp, rec);
    assert_int_equal(cli_runf("%s", args), 0);
    assert_true(cli_output_has("overall RMS reprojection error"));
    assert_true(cli_output_has(say1));
    assert_true(cli_output_has(say2));
    snprintf(path, sizeof path, "%s/%s/model.json", cli_tmp, rec);
    assert_ok(mvg_model_read_json(path, &m, err, sizeof err));
    snprintf(path, sizeof path, "%s/scene/truth.json", cli_tmp);
    assert_ok(mvg_model_read_json(path, &tr, err, sizeof err));
    assert_string_equal(m.status, "MVG_OK");
    assert_int_equal(m.n_views, 15);
    assert_int_equal(m.n_points, 50);
    /* K within 1% of the truth (sigma 0.5 px: Hartley's Table 2 has errors
     * of a few tenths of a pixel in p_u, p_v, k_v) */
    assert_le(fabs((double)(m.K[0] - tr.K[0])), 0.01 * (double)tr.K[0]);
    assert_le(fabs((double)(m.K[4] - tr.K[4])), 0.01 * (double)tr.K[4]);
    assert_le(fabs((double)(m.K[2] - tr.K[2])), 0.01 * (double)tr.K[4]);
    assert_le(fabs((double)(m.K[5] - tr.K[5])), 0.01 * (double)tr.K[4]);
    assert_le(fabs((double)(m.K[1] - tr.K[1])), 0.01 * (double)tr.K[4]);
    assert_true(m.has_K_std && m.K_std[0] > 0 && m.K_std[0] < 10);
    /* residual near the noise: RMS of |dx, dy| ~ sigma sqrt(2) */
    assert_true(m.rms_px > 0.5 * 0.5 && m.rms_px < 1.2 * 0.5 * 1.4143);
    /* Delta_1: 3-D error after a similarity, below twice the paper's 8.36e-4 */
    for (i = 0; i < m.n_points; i++) {
        int k = m.track[i];
        assert_true(k >= 0 && k < tr.n_points);
        for (j = 0; j < 3; j++) { A[3 * n + j] = m.X[3 * i + j]; B[3 * n + j] = tr.X[3 * k + j]; }
        n++;
    }
    mvg_arena_init(&ws, wsbuf, sizeof wsbuf);
    assert_ok(mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE, NULL, NULL, &sc, &rms, &ws));
    assert_le(rms, 2 * 8.36e-4);
    /* eval agrees */
    snprintf(args, sizeof args, "eval %s/%s/model.json %s/scene/truth.json", cli_tmp, rec, cli_tmp);
    assert_int_equal(cli_runf("%s", args), 0);
    assert_true(cli_output_has("3-D RMS error after similarity alignment"));
    /* the other files exist and are non-empty */
    {
        static const char *const files[] = {"points.ply", "cameras.txt", "images.txt", "points3D.txt", "model.svg"};
        for (i = 0; i < 5; i++) {
            FILE *f;
            snprintf(path, sizeof path, "%s/%s/%s", cli_tmp, rec, files[i]);
            f = fopen(path, "r");
            assert_non_null(f);
            fseek(f, 0, SEEK_END);
            assert_true(ftell(f) > 100);
            fclose(f);
        }
    }
    mvg_model_free(&m);
    mvg_model_free(&tr);
}

static void test_reconstruct_synthetic(void **state)
{
    (void)state;
    check_reconstruct("", "rec", "stage 2 cheiral LP", "stage 5 projective->Euclidean LM");
}

/* Kanatani's route: complete tracks, so projective factorization; the
 * Table 2 camera (skew -50, aspect 0.9) is off the DAQ model, so the
 * plane at infinity comes from the cheiral search, and it is said */
static void test_reconstruct_factorization(void **state)
{
    (void)state;
    check_reconstruct("--method factorization", "rec_f", "stage 1 projective factorization",
                      "stage 2 dual absolute quadric");
    assert_int_equal(cli_runf("%s", "reconstruct x.tracks --method bogus"), 2);
    assert_true(cli_output_has("expected 'hartley' or 'factorization'"));
}

/* --small-ram (matrix-free bundles, the K covariance by CG solves): the
 * same model as the default run, standard deviations included */
static void test_reconstruct_small_ram(void **state)
{
    char args[1024], path[300], err[256];
    mvg_model a, b;
    double rel;
    int i;
    (void)state;
    snprintf(args, sizeof args, "synth --table2 --noise 0.5 --seed 11 --out %s/scene", cli_tmp);
    assert_int_equal(cli_runf("%s", args), 0);
    snprintf(args, sizeof args, "reconstruct %s/scene/scene.tracks --out %s/rec_d --quiet", cli_tmp, cli_tmp);
    assert_int_equal(cli_runf("%s", args), 0);
    snprintf(args, sizeof args, "reconstruct %s/scene/scene.tracks --small-ram --out %s/rec_s --quiet",
             cli_tmp, cli_tmp);
    assert_int_equal(cli_runf("%s", args), 0);
    snprintf(path, sizeof path, "%s/rec_d/model.json", cli_tmp);
    assert_ok(mvg_model_read_json(path, &a, err, sizeof err));
    snprintf(path, sizeof path, "%s/rec_s/model.json", cli_tmp);
    assert_ok(mvg_model_read_json(path, &b, err, sizeof err));
    assert_string_equal(b.status, "MVG_OK");
    assert_true(a.has_K_std && b.has_K_std);
    /* the same minimum: the CG solves are inexact (1e-3), the bundles'
     * stopping rule is a relative cost decrease of 1e-12 - in float, where
     * that is below rounding, the two solvers' minima agree to some tens
     * of MVG_EPS, moved by last-bit differences upstream (8 eps in rms_px
     * here; 19 with a cbrt one ulp off) */
    rel = 1e-6 > TOL(64) ? 1e-6 : TOL(64);
    for (i = 0; i < 9; i++)
        assert_near(b.K[i], a.K[i], rel * (double)a.K[0]);
    assert_near(b.rms_px, a.rms_px, rel * (double)a.rms_px);
    for (i = 0; i < 5; i++) {          /* CG to sqrt(eps) / 10 vs Cholesky */
        assert_true(a.K_std[i] > 0);
        assert_near(b.K_std[i], a.K_std[i], (MVG_EPS > 1e-10 ? 1e-2 : 1e-5) * (double)a.K_std[i]);
    }
    mvg_model_free(&a);
    mvg_model_free(&b);
}

/* A Table 2 scene with 10% of its observations replaced by gross
 * mismatches (`mvg synth --mismatches`): the outliers are printed, listed
 * in model.json and found (precision and recall against the injected set),
 * the COLMAP track lists hold inliers only, `mvg eval` scores them;
 * --inlier-threshold and --no-robust reach the pipeline; a bad threshold is
 * a usage error. */
static void test_reconstruct_mismatches(void **state)
{
    char path[300], err[256];
    mvg_model m, tr;
    int i, j, both = 0, sum = 0, used = 0;
    (void)state;
    assert_int_equal(cli_runf("synth --table2 --noise 0.5 --seed 11 --mismatches 0.1 --out %s/mm", cli_tmp), 0);
    assert_true(cli_output_has("of them mismatches"));
    assert_int_equal(cli_runf("reconstruct %s/mm/scene.tracks --out %s/mm/rec", cli_tmp, cli_tmp), 0);
    assert_true(cli_output_has("outliers: "));
    assert_true(cli_output_has("inlier threshold"));
    assert_true(cli_output_has("px (automatic)"));
    assert_true(cli_output_has("per-view inliers / observations:"));
    assert_true(cli_output_has("warning: some observations are gross mismatches"));
    snprintf(path, sizeof path, "%s/mm/rec/model.json", cli_tmp);
    assert_ok(mvg_model_read_json(path, &m, err, sizeof err));
    snprintf(path, sizeof path, "%s/mm/truth.json", cli_tmp);
    assert_ok(mvg_model_read_json(path, &tr, err, sizeof err));
    assert_string_equal(m.status, "MVG_OK");
    assert_true(m.has_inliers && tr.has_inliers);
    assert_true(tr.n_outliers > 50 && tr.n_outliers < 100);   /* ~75 of 750 */
    assert_true(m.n_outliers > 0);
    /* sigma 0.5 px per coordinate */
    assert_true(m.noise_px > 0.25 && m.noise_px < 1.0);
    assert_true(m.threshold_px > 2 * m.noise_px && m.threshold_px < 6 * m.noise_px);
    for (i = 0; i < m.n_outliers; i++)
        for (j = 0; j < tr.n_outliers; j++)
            if (m.outliers[2 * i] == tr.outliers[2 * j] && m.outliers[2 * i + 1] == tr.outliers[2 * j + 1]) both++;
    /* a mismatch that lands near its true image is an inlier, so recall
     * is a little below 1; flagged clean ones are rare at 3.5 sigma */
    assert_true(both >= 0.9 * tr.n_outliers);
    assert_true(both >= 0.9 * m.n_outliers);
    /* the counts add up: every observation of an estimated view is an
     * inlier or a listed outlier (all 50 points estimated) */
    assert_int_equal(m.n_points, 50);
    for (i = 0; i < m.n_views; i++) {
        assert_true(m.view_inliers[i] >= 0);
        if (m.view_ok[i]) { sum += m.view_inliers[i]; used += 50; }
    }
    assert_int_equal(sum + m.n_outliers, used);
    for (i = 0, j = 0; i < m.n_points; i++) { assert_true(m.point_inliers[i] >= 2); j += m.point_inliers[i]; }
    assert_int_equal(j, sum);
    /* COLMAP: the points' tracks hold the inliers only; each outlier's 2-D
     * point is there with POINT3D_ID -1 */
    snprintf(path, sizeof path, "%s/mm/rec/points3D.txt", cli_tmp);
    {
        FILE *f = fopen(path, "r");
        char line[1 << 14];
        int entries = 0;
        assert_non_null(f);
        while (fgets(line, sizeof line, f)) {
            int k = 0;
            char *tok;
            if (line[0] == '#') continue;
            for (tok = strtok(line, " \n"); tok; tok = strtok(NULL, " \n")) k++;
            /* POINT3D_ID X Y Z R G B ERROR, then pairs */
            entries += (k - 8) / 2;
        }
        fclose(f);
        assert_int_equal(entries, sum);
    }
    snprintf(path, sizeof path, "%s/mm/rec/images.txt", cli_tmp);
    {
        FILE *f = fopen(path, "r");
        char line[1 << 14];
        int n_line = 0, minus = 0;
        assert_non_null(f);
        while (fgets(line, sizeof line, f)) {
            char *tok;
            int k = 0;
            if (line[0] == '#' || n_line++ % 2 == 0) continue;   /* comments, image lines */
            for (tok = strtok(line, " \n"); tok; tok = strtok(NULL, " \n"))
                if (k++ % 3 == 2) minus += strcmp(tok, "-1") == 0;
        }
        fclose(f);
        assert_int_equal(minus, m.n_outliers);
    }
    assert_int_equal(cli_runf("eval %s/mm/rec/model.json %s/mm/truth.json", cli_tmp, cli_tmp), 0);
    assert_true(cli_output_has("precision"));
    mvg_model_free(&m);
    /* deterministic: the same run gives the same file */
    assert_int_equal(cli_runf("reconstruct %s/mm/scene.tracks --out %s/mm/rec2", cli_tmp, cli_tmp), 0);
    /* (but for the wall times, on their own line) */
    {
    static char cmd[4096];
    snprintf(cmd, sizeof cmd, "grep -v '\"time_s\"' %s/mm/rec/model.json > %s/a.json && "
             "grep -v '\"time_s\"' %s/mm/rec2/model.json > %s/b.json && cmp -s %s/a.json %s/b.json && "
             "cmp -s %s/mm/rec/points3D.txt %s/mm/rec2/points3D.txt", cli_tmp, cli_tmp, cli_tmp, cli_tmp, cli_tmp,
             cli_tmp, cli_tmp, cli_tmp);
    assert_int_equal(system(cmd), 0);
    }
    /* Kanatani's route: the robust sequential stage's verdicts, outliers
     * as missing data, and said */
    assert_int_equal(cli_runf("reconstruct %s/mm/scene.tracks --method factorization --out %s/mm/recf",
                          cli_tmp, cli_tmp), 0);
    assert_true(cli_output_has("removed as missing data"));
    assert_true(cli_output_has("outliers: "));
    snprintf(path, sizeof path, "%s/mm/recf/model.json", cli_tmp);
    assert_ok(mvg_model_read_json(path, &m, err, sizeof err));
    assert_true(m.has_inliers && m.n_outliers > 0.9 * tr.n_outliers && m.threshold_px > 0);
    mvg_model_free(&m);
    /* a set threshold */
    assert_int_equal(cli_runf("reconstruct %s/mm/scene.tracks --inlier-threshold 4 --seed 3 --out %s/mm/rec4",
                          cli_tmp, cli_tmp), 0);
    assert_true(cli_output_has("inlier threshold 4 px (--inlier-threshold)"));
    snprintf(path, sizeof path, "%s/mm/rec4/model.json", cli_tmp);
    assert_ok(mvg_model_read_json(path, &m, err, sizeof err));
    assert_true(m.threshold_px == 4);
    mvg_model_free(&m);
    /* robust off: said, and no outliers listed (the mismatches then spoil
     * the model, which may fail: exit 1, and no verdicts) */
    i = cli_runf("reconstruct %s/mm/scene.tracks --no-robust --out %s/mm/recn", cli_tmp, cli_tmp);
    assert_true(i == 0 || i == 1);
    if (i == 0) {
        assert_true(cli_output_has("outliers: not tested (--no-robust"));
        snprintf(path, sizeof path, "%s/mm/recn/model.json", cli_tmp);
        assert_ok(mvg_model_read_json(path, &m, err, sizeof err));
        assert_true(m.has_inliers && m.n_outliers == 0 && isnan(m.noise_px) && isnan(m.threshold_px));
        mvg_model_free(&m);
    }
    /* bad thresholds */
    assert_int_equal(cli_runf("reconstruct %s/mm/scene.tracks --inlier-threshold -1", cli_tmp), 2);
    assert_true(cli_output_has("--inlier-threshold expects a distance in pixels >= 0"));
    assert_int_equal(cli_runf("reconstruct %s/mm/scene.tracks --inlier-threshold nan", cli_tmp), 2);
    assert_int_equal(cli_runf("reconstruct %s/mm/scene.tracks --inlier-threshold", cli_tmp), 2);
    assert_int_equal(cli_runf("%s", "synth --mismatches 1.5"), 2);
    mvg_model_free(&tr);
}

static void test_exit_statuses(void **state)
{
    char args[1024], path[300];
    FILE *f;
    (void)state;
    assert_int_equal(cli_runf("%s", ""), 2);
    assert_int_equal(cli_runf("%s", "--help"), 0);
    assert_int_equal(cli_runf("%s", "frobnicate"), 2);
    assert_int_equal(cli_runf("%s", "reconstruct --help"), 0);
    assert_int_equal(cli_runf("%s", "synth --views 0"), 2);
    assert_int_equal(cli_runf("%s", "reconstruct /nonexistent.tracks"), 2);
    assert_true(cli_output_has("/nonexistent.tracks"));
    /* a malformed track file: the message names file and line */
    snprintf(path, sizeof path, "%s/bad.tracks", cli_tmp);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("mvg-tracks 1\nviews 3\ntracks 2\n0 0 1 2\n0 1 x 2\n", f);
    fclose(f);
    snprintf(args, sizeof args, "reconstruct %s", path);
    assert_int_equal(cli_runf("%s", args), 2);
    assert_true(cli_output_has("bad.tracks:5:"));
    /* too few views: the reconstruction fails (1), model.json says why */
    snprintf(args, sizeof args, "synth --views 2 --points 20 --seed 3 --out %s/two", cli_tmp);
    assert_int_equal(cli_runf("%s", args), 0);
    snprintf(args, sizeof args, "reconstruct %s/two/scene.tracks --out %s/two --quiet", cli_tmp, cli_tmp);
    assert_int_equal(cli_runf("%s", args), 1);
    {
        mvg_model m;
        char err[256];
        snprintf(path, sizeof path, "%s/two/model.json", cli_tmp);
        assert_ok(mvg_model_read_json(path, &m, err, sizeof err));
        assert_true(strcmp(m.status, "MVG_OK") != 0);
        assert_non_null(strstr(m.message, "failed"));
        mvg_model_free(&m);
    }
}

static void test_lp_command(void **state)
{
    char dir[512], args[1024];
    (void)state;
    if (!tu_data_dir("netlib-lp", dir, sizeof dir)) { skip(); return; }
    snprintf(args, sizeof args, "lp %s/afiro.mps", dir);
    assert_int_equal(cli_runf("%s", args), 0);
    assert_true(cli_output_has("status: optimal"));
    {
        /* the published optimum of AFIRO, to 1e4 eps relative (1e-12 in
         * double, 1e-3 in float) */
        char path[300], line[256];
        double obj = 0;
        int found = 0;
        FILE *f;
        snprintf(path, sizeof path, "%s/out.txt", cli_tmp);
        f = fopen(path, "r");
        assert_non_null(f);
        while (fgets(line, sizeof line, f))
            if (sscanf(line, "objective: %lf", &obj) == 1) found = 1;
        fclose(f);
        assert_true(found);
        assert_near(obj, -464.7531428571428, 1e4 * (double)MVG_EPS * 464.75);
    }
}

/* `mvg tables --svg`: the plot has the four Table 2 series (mvg median,
 * 90th percentile, the optimum, the paper), each over the six noise levels
 * sigma > 0, and the paper's curve rises with sigma as its values do. */
static void test_tables_plot(void **state)
{
    char args[1024], path[300], buf[1 << 16], *p;
    size_t n;
    int lines = 0;
    FILE *f;
    (void)state;
    snprintf(path, sizeof path, "%s/tables.svg", cli_tmp);
    snprintf(args, sizeof args, "tables --table 2 --runs 2 --svg %s", path);
    assert_int_equal(cli_runf("%s", args), 0);
    assert_true(cli_output_has("paper Delta1 8.360e-04"));
    f = fopen(path, "r");
    assert_non_null(f);
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    assert_non_null(strstr(buf, "</svg>"));
    assert_non_null(strstr(buf, "Hartley's paper"));
    for (p = buf; (p = strstr(p, "<polyline")) != NULL; p++) {
        double x, y, prev_y = 1e30;
        int pts = 0, off;
        char *q = strstr(p, "points='");
        assert_non_null(q);
        q += 8;
        while (sscanf(q, "%lf,%lf%n", &x, &y, &off) == 2) {
            /* the last polyline is the paper's (drawn on top): values rise
             * with sigma, so SVG y (downwards) falls */
            if (lines == 3) assert_true(y < prev_y);
            prev_y = y;
            pts++;
            q += off;
        }
        assert_int_equal(pts, 6);
        lines++;
    }
    assert_int_equal(lines, 4);
    assert_int_equal(cli_runf("%s", "tables --help"), 0);
    assert_int_equal(cli_runf("%s", "tables --bogus"), 2);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tables_plot),
        cmocka_unit_test(test_reconstruct_synthetic),
        cmocka_unit_test(test_reconstruct_factorization),
        cmocka_unit_test(test_reconstruct_small_ram),
        cmocka_unit_test(test_reconstruct_mismatches),
        cmocka_unit_test(test_exit_statuses),
        cmocka_unit_test(test_lp_command),
    };
    (void)argc;
    if (cli_init(argv[0], "cli") != 0) return 1;
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}

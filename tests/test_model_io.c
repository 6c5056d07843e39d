/* tests/test_model_io.c - model JSON round trip, malformed JSON messages,
 * PLY / COLMAP / SVG writers. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <unistd.h>
#include "testutil.h"
#include "mvg/model_io.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/mvg_model_io_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static void fill(mvg_model *m, mvg_rng *r)
{
    int i;
    for (i = 0; i < 9; i++) m->K[i] = mvg_rng_range(r, MVG_R(-1000.0), MVG_R(1000.0));
    for (i = 0; i < 9 * m->n_views; i++) m->R[i] = mvg_rng_gauss(r);
    for (i = 0; i < 3 * m->n_views; i++) m->t[i] = mvg_rng_gauss(r);
    for (i = 0; i < m->n_views; i++) {
        m->view_rms[i] = i == 1 ? (mvg_real)NAN : mvg_rng_uniform(r);
        m->view_ok[i] = (unsigned char)(i != 2);
    }
    for (i = 0; i < 3 * m->n_points; i++) m->X[i] = mvg_rng_gauss(r) * MVG_R(1e-3);
    for (i = 0; i < m->n_points; i++) m->track[i] = 3 * i + 1;
    m->has_K_std = 1;
    for (i = 0; i < 5; i++) m->K_std[i] = mvg_rng_uniform(r);
    m->rms_px = MVG_R(0.625);
    snprintf(m->status, sizeof m->status, "MVG_OK");
    snprintf(m->message, sizeof m->message, "a \"quoted\" message\nwith a newline and \\ backslash");
}

static void test_json_round_trip(void **state)
{
    mvg_model a, b;
    mvg_rng r;
    char path[300], err[256];
    int i;
    (void)state;
    mvg_rng_seed(&r, 5);
    assert_ok(mvg_model_alloc(&a, 4, 7, 2));
    fill(&a, &r);
    a.warnings[0] = strdup("first warning");
    a.warnings[1] = strdup("tab\there");
    a.view_names[0] = strdup("house.000");
    snprintf(path, sizeof path, "%s/m.json", tmpdir);
    assert_ok(mvg_model_write_json(path, &a, err, sizeof err));
    assert_ok(mvg_model_read_json(path, &b, err, sizeof err));
    assert_int_equal(b.n_views, 4);
    assert_int_equal(b.n_points, 7);
    assert_int_equal(b.n_warnings, 2);
    assert_string_equal(b.warnings[1], "tab\there");
    assert_string_equal(b.message, a.message);
    assert_string_equal(b.status, "MVG_OK");
    assert_string_equal(b.view_names[0], "house.000");
    assert_string_equal(b.view_names[3], "view003");
    /* 17 significant digits: exact in double, exact after float rounding too */
    for (i = 0; i < 9; i++) assert_true(a.K[i] == b.K[i]);
    for (i = 0; i < 36; i++) assert_true(a.R[i] == b.R[i]);
    for (i = 0; i < 12; i++) assert_true(a.t[i] == b.t[i]);
    for (i = 0; i < 21; i++) assert_true(a.X[i] == b.X[i]);
    for (i = 0; i < 7; i++) assert_int_equal(a.track[i], b.track[i]);
    for (i = 0; i < 5; i++) assert_true(a.K_std[i] == b.K_std[i]);
    assert_true(isnan(b.view_rms[1]));
    assert_true(b.view_rms[0] == a.view_rms[0]);
    assert_int_equal(b.view_ok[2], 0);
    assert_int_equal(b.view_ok[3], 1);
    assert_true(b.rms_px == a.rms_px);
    mvg_model_free(&a);
    mvg_model_free(&b);
    mvg_model_free(&b); /* idempotent */
}

/* The robust verdicts: written only when has_inliers, read back exactly;
 * a file without them (ground truth) reads as has_inliers 0. */
static void test_json_verdicts(void **state)
{
    mvg_model a, b;
    mvg_rng r;
    char path[300], err[256];
    int i;
    (void)state;
    mvg_rng_seed(&r, 6);
    assert_ok(mvg_model_alloc(&a, 4, 7, 0));
    fill(&a, &r);
    snprintf(path, sizeof path, "%s/v.json", tmpdir);
    assert_ok(mvg_model_write_json(path, &a, err, sizeof err));
    assert_ok(mvg_model_read_json(path, &b, err, sizeof err));
    assert_int_equal(b.has_inliers, 0);
    assert_null(b.outliers);
    assert_true(isnan(b.noise_px) && isnan(b.threshold_px));
    mvg_model_free(&b);
    /* 23 outliers: more than one line of ten pairs */
    assert_ok(mvg_model_alloc_outliers(&a, 23));
    for (i = 0; i < 23; i++) { a.outliers[2 * i] = i % 4; a.outliers[2 * i + 1] = 3 * (i % 7) + 1; }
    a.noise_px = MVG_R(0.7071);
    a.threshold_px = (mvg_real)NAN;   /* --no-robust: none */
    for (i = 0; i < 4; i++) a.view_inliers[i] = i == 2 ? -1 : 40 + i;
    for (i = 0; i < 7; i++) a.point_inliers[i] = i;
    assert_ok(mvg_model_write_json(path, &a, err, sizeof err));
    assert_ok(mvg_model_read_json(path, &b, err, sizeof err));
    assert_int_equal(b.has_inliers, 1);
    assert_int_equal(b.n_outliers, 23);
    for (i = 0; i < 46; i++) assert_int_equal(b.outliers[i], a.outliers[i]);
    assert_true(b.noise_px == a.noise_px);
    assert_true(isnan(b.threshold_px));
    for (i = 0; i < 4; i++) assert_int_equal(b.view_inliers[i], a.view_inliers[i]);
    for (i = 0; i < 7; i++) assert_int_equal(b.point_inliers[i], a.point_inliers[i]);
    mvg_model_free(&b);
    /* none flagged: an empty list, still has_inliers */
    assert_ok(mvg_model_alloc_outliers(&a, 0));
    assert_ok(mvg_model_write_json(path, &a, err, sizeof err));
    assert_ok(mvg_model_read_json(path, &b, err, sizeof err));
    assert_int_equal(b.has_inliers, 1);
    assert_int_equal(b.n_outliers, 0);
    mvg_model_free(&b);
    mvg_model_free(&a);
}

/* The alternatives' plausibility in model.json (issue 21, recon.h
 * alt_implausible): each listed alternative says whether its K is
 * plausible, in the words of mvg_recon_calib_implausible_text, and the
 * file stays readable. */
static void test_json_alternatives(void **state)
{
    static mvg_reconstruct_report rep;
    mvg_model a, b;
    mvg_rng r;
    char path[300], err[256], *buf, *p1, *p2, *alt;
    FILE *f;
    long n;
    int k;
    (void)state;
    mvg_rng_seed(&r, 9);
    assert_ok(mvg_model_alloc(&a, 4, 7, 0));
    fill(&a, &r);
    memset(&rep, 0, sizeof rep);
    rep.calib_index = 0;
    rep.ambiguous = 1;
    rep.best_cost = MVG_R(10.0);
    rep.n_alt = 2;
    for (k = 0; k < 9; k++) rep.alt_K[0][k] = rep.alt_K[1][k] = k % 4 == 0 ? 1 : 0;
    rep.alt_K[1][5] = MVG_R(-870.0);
    rep.alt_cost[0] = MVG_R(11.0);
    rep.alt_cost[1] = MVG_R(12.0);
    rep.alt_implausible[0] = 0;
    rep.alt_implausible[1] = MVG_RECON_IMPL_PP;
    a.calib = &rep;
    snprintf(path, sizeof path, "%s/alt.json", tmpdir);
    assert_ok(mvg_model_write_json(path, &a, err, sizeof err));
    f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = (char *)calloc((size_t)n + 1, 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    alt = strstr(buf, "\"alternatives\"");
    assert_non_null(alt);
    p1 = strstr(alt, "\"plausible\": \"plausible\"");
    assert_non_null(p1);
    p2 = strstr(p1 + 1, "\"plausible\": \"");
    assert_non_null(p2);
    assert_non_null(strstr(p2, mvg_recon_calib_implausible_text(MVG_RECON_IMPL_PP)));
    assert_null(strstr(p2 + 1, "\"plausible\": \""));   /* two alternatives, two verdicts */
    free(buf);
    assert_ok(mvg_model_read_json(path, &b, err, sizeof err));
    mvg_model_free(&b);
    a.calib = NULL;
    mvg_model_free(&a);
}

/* One principal-point coordinate held (ladder model 3, fixed-pv): model.json
 * names the model, lists p_u free and p_v not, and principal_point_held
 * gives the held v with null for the free u; the file stays readable.
 * Both held (fixed-pp): both numbers, neither free. */
static void test_json_one_pp_held(void **state)
{
    static mvg_reconstruct_report rep;
    mvg_model a, b;
    mvg_rng r;
    char path[300], err[256], *buf, *fr, *held;
    FILE *f;
    long n;
    int pass;
    (void)state;
    mvg_rng_seed(&r, 10);
    assert_ok(mvg_model_alloc(&a, 4, 7, 0));
    fill(&a, &r);
    snprintf(path, sizeof path, "%s/pp.json", tmpdir);
    for (pass = 0; pass < 2; pass++) {
        memset(&rep, 0, sizeof rep);
        rep.calib_model = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS |
                          (pass ? MVG_RECON_FIXED_PP : MVG_RECON_FIXED_PV);
        rep.calib_index = pass ? 4 : 3;
        rep.calib_reason = MVG_RECON_CALIB_DETERMINED;
        rep.calib_pp[0] = MVG_R(381.5);
        rep.calib_pp[1] = MVG_R(321.25);
        rep.calib_pp_source = MVG_RECON_PP_OBS_BOX;
        a.calib = &rep;
        assert_ok(mvg_model_write_json(path, &a, err, sizeof err));
        f = fopen(path, "rb");
        assert_non_null(f);
        fseek(f, 0, SEEK_END);
        n = ftell(f);
        fseek(f, 0, SEEK_SET);
        buf = (char *)calloc((size_t)n + 1, 1);
        assert_non_null(buf);
        assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
        fclose(f);
        assert_non_null(strstr(buf, pass ? "\"calibration_model\": \"zero-skew+square-pixels+fixed-pp\""
                                         : "\"calibration_model\": \"zero-skew+square-pixels+fixed-pv\""));
        fr = strstr(buf, "\"free\": [");
        assert_non_null(fr);
        {
            const char *want = pass ? "\"free\": [\"k_v\"]" : "\"free\": [\"p_u\", \"k_v\"]";
            assert_true(strncmp(fr, want, strlen(want)) == 0);
        }
        held = strstr(buf, "\"principal_point_held\": ");
        assert_non_null(held);
        held += strlen("\"principal_point_held\": ");
        if (pass) assert_true(strncmp(held, "[381.5, 321.25]", strlen("[381.5, 321.25]")) == 0);
        else assert_true(strncmp(held, "[null, 321.25]", strlen("[null, 321.25]")) == 0);
        free(buf);
        assert_ok(mvg_model_read_json(path, &b, err, sizeof err));
        mvg_model_free(&b);
    }
    a.calib = NULL;
    mvg_model_free(&a);
}

/* Each malformed input gives MVG_EPARSE, names the source and the line, and
 * leaves the model empty. */
static void test_json_malformed(void **state)
{
    static const struct { const char *text; const char *msg; } cases[] = {
        {"", "src:1: unexpected end of input"},
        {"{\"format\": \"mvg-model 1\",\n \"views\": [\n 1 2]}", "src:3: expected ',' or ']'"},
        {"[1, 2]", "src:1: expected a JSON object"},
        {"{\"format\": \"other\", \"views\": [], \"points\": []}", "src:1: expected \"format\": \"mvg-model 1\""},
        {"{\"format\": \"mvg-model 1\", \"points\": []}", "src:1: expected \"views\": [...]"},
        {"{\"format\": \"mvg-model 1\", \"views\": [], \"points\": [],\n\"K\": [[1,2,3],[4,5,6]]}",
         "src:2: \"K\" must be a 3x3 list of numbers"},
        {"{\"format\": \"mvg-model 1\", \"views\": [], \"K\": [[1,0,0],[0,1,0],[0,0,1]],\n\"points\": [\n{\"X\": [1, 2, 3], \"track\": -4}]}",
         "src:3: point \"track\" must be a non-negative integer"},
        {"{\"format\": \"mvg-model 1\", \"views\": [], \"K\": [[1,0,0],[0,1,0],[0,0,1]], \"points\": [{\"X\": [1, \"a\", 3], \"track\": 0}]}",
         "src:1: point \"X\" must be a list of 3 numbers"},
        {"{\"format\": \"mvg-model 1\", \"views\": [{\"R\": [[1,0,0],[0,1,0],[0,0,1]], \"t\": [0,0]}], \"points\": [], \"K\": [[1,0,0],[0,1,0],[0,0,1]]}",
         "src:1: view \"t\" must be a list of 3 numbers"},
        {"{\"format\": \"mvg-model 1\"} trailing", "src:1: trailing characters after the JSON value"},
        {"{\"a\": \"unterminated}", "src:1: unterminated string"},
        {"{\"a\": 1e}", "src:1: malformed number"},
        {"{\"a\": tru}", "src:1: expected a value"},
        {"{\"format\": \"mvg-model 1\", \"views\": [{\"R\": [[1,0,0],[0,1,0],[0,0,1]], \"t\": [0,0,0]}], \"points\": [], \"K\": [[1,0,0],[0,1,0],[0,0,1]],\n\"outliers\": [[0, 1], [1, 2]]}",
         "src:2: an outlier must be [view, track] of a view of the model"},
        {"{\"format\": \"mvg-model 1\", \"views\": [], \"points\": [], \"K\": [[1,0,0],[0,1,0],[0,0,1]], \"n_outliers\": 2, \"outliers\": []}",
         "src:1: \"n_outliers\" must equal the length of \"outliers\""},
        {"{\"format\": \"mvg-model 1\", \"views\": [], \"points\": [], \"K\": [[1,0,0],[0,1,0],[0,0,1]], \"outliers\": {}}",
         "src:1: \"outliers\" must be a list of [view, track]"},
        {"{\"format\": \"mvg-model 1\", \"views\": [], \"K\": [[1,0,0],[0,1,0],[0,0,1]], \"points\": [{\"X\": [1, 2, 3], \"track\": 0, \"inliers\": 1.5}]}",
         "src:1: point \"inliers\" must be a non-negative integer"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        mvg_model m;
        char err[256] = "";
        mvg_status st = mvg_model_parse_json(cases[i].text, strlen(cases[i].text), "src", &m, err, sizeof err);
        if (st != MVG_EPARSE || strcmp(err, cases[i].msg) != 0)
            print_error("case %zu: got %s '%s', expected '%s'\n", i, mvg_status_name(st), err, cases[i].msg);
        assert_int_equal(st, MVG_EPARSE);
        assert_string_equal(err, cases[i].msg);
        assert_int_equal(m.n_views, 0);
        assert_null(m.R);
    }
    {
        /* deep nesting is refused, not a stack overflow */
        char deep[400];
        mvg_model m;
        char err[128];
        memset(deep, '[', sizeof deep);
        assert_int_equal(mvg_model_parse_json(deep, sizeof deep, "deep", &m, err, sizeof err), MVG_EPARSE);
        assert_non_null(strstr(err, "nesting too deep"));
    }
}

static void test_json_errors(void **state)
{
    mvg_model m;
    char err[256];
    (void)state;
    assert_int_equal(mvg_model_read_json("/nonexistent/x.json", &m, err, sizeof err), MVG_EIO);
    assert_string_equal(err, "/nonexistent/x.json: cannot open");
    assert_int_equal(mvg_model_read_json(NULL, &m, err, sizeof err), MVG_EINVAL);
    assert_int_equal(mvg_model_write_json("/nonexistent/x.json", NULL, err, sizeof err), MVG_EINVAL);
    assert_ok(mvg_model_alloc(&m, 1, 1, 0));
    assert_int_equal(mvg_model_write_json("/nonexistent/dir/x.json", &m, err, sizeof err), MVG_EIO);
    mvg_model_free(&m);
}

static int count_lines(const char *path, const char *prefix)
{
    FILE *f = fopen(path, "r");
    char line[65536];
    int n = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f))
        if (!prefix || strncmp(line, prefix, strlen(prefix)) == 0) n++;
    fclose(f);
    return n;
}

/* distance between the observation of model point p in view v and its
 * projection by the PINHOLE camera (fx, fy, cx, cy) = K[0], K[4], K[2],
 * K[5] over K[8]: the test's own arithmetic */
static double pinhole_error(const mvg_model *m, const mvg_tracks *t, int p, int v)
{
    const mvg_real *R = m->R + 9 * v, *tv = m->t + 3 * v, *X = m->X + 3 * p;
    double c[3], k8 = (double)m->K[8];
    int k;
    for (k = 0; k < t->n_obs; k++)
        if (t->obs[k].view == v && t->obs[k].track == m->track[p]) break;
    assert_true(k < t->n_obs);
    for (int i = 0; i < 3; i++)
        c[i] = (double)R[3 * i] * (double)X[0] + (double)R[3 * i + 1] * (double)X[1] +
               (double)R[3 * i + 2] * (double)X[2] + (double)tv[i];
    return hypot((double)m->K[0] / k8 * c[0] / c[2] + (double)m->K[2] / k8 - (double)t->obs[k].x,
                 (double)m->K[4] / k8 * c[1] / c[2] + (double)m->K[5] / k8 - (double)t->obs[k].y);
}

static void test_writers(void **state)
{
    mvg_model m;
    mvg_rng r;
    mvg_obs obs[4 * 7];
    mvg_tracks t;
    char path[300], err[256];
    int v, k, n = 0;
    FILE *f;
    char buf[65536];
    size_t len;
    (void)state;
    mvg_rng_seed(&r, 9);
    assert_ok(mvg_model_alloc(&m, 4, 7, 0));
    fill(&m, &r);
    /* every track 1, 4, 7, ... seen in every view except view 1 misses track 4 */
    for (v = 0; v < 4; v++)
        for (k = 0; k < 7; k++) {
            if (v == 1 && k == 1) continue;
            obs[n].view = v;
            obs[n].track = 3 * k + 1;
            obs[n].x = (mvg_real)(10 * k + v);
            obs[n].y = (mvg_real)(5 * k);
            n++;
        }
    t.n_views = 4;
    t.n_tracks = 22;
    t.n_obs = n;
    t.obs = obs;
    snprintf(path, sizeof path, "%s/p.ply", tmpdir);
    assert_ok(mvg_model_write_ply(path, &m, err, sizeof err));
    assert_int_equal(count_lines(path, "element vertex 11"), 1);
    assert_int_equal(count_lines(path, NULL), 11 + 11); /* 11 header lines */
    assert_ok(mvg_model_write_colmap(tmpdir, &m, &t, err, sizeof err));
    snprintf(path, sizeof path, "%s/points3D.txt", tmpdir);
    assert_int_equal(count_lines(path, "#"), 3);
    assert_int_equal(count_lines(path, NULL), 3 + 7);
    snprintf(path, sizeof path, "%s/images.txt", tmpdir);
    assert_int_equal(count_lines(path, NULL), 4 + 2 * 3); /* view 2 is not ok: left out */
    snprintf(path, sizeof path, "%s/cameras.txt", tmpdir);
    assert_int_equal(count_lines(path, "1 PINHOLE 64 31 "), 1);
    snprintf(path, sizeof path, "%s/m.svg", tmpdir);
    assert_ok(mvg_model_write_svg(path, &m, err, sizeof err));
    f = fopen(path, "r");
    assert_non_null(f);
    len = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[len] = 0;
    assert_true(strncmp(buf, "<svg ", 5) == 0);
    assert_non_null(strstr(buf, "</svg>"));
    {
        int circles = 0, paths = 0;
        const char *p = buf;
        while ((p = strstr(p, "<circle")) != NULL) { circles++; p++; }
        p = buf;
        while ((p = strstr(p, "<path")) != NULL) { paths++; p++; }
        assert_int_equal(circles, 3 * 7);
        assert_int_equal(paths, 3 * 3);
    }
    /* the robust verdicts: track 1 (point 0) loses its observation in view
     * 3, track 4 (point 1, seen in views 0 and 3: view 2 is not ok) its
     * observation in view 0 and so its place; the PLY and SVG writers go
     * by point_inliers */
    assert_ok(mvg_model_alloc_outliers(&m, 2));
    m.outliers[0] = 3; m.outliers[1] = 1;
    m.outliers[2] = 0; m.outliers[3] = 4;
    for (k = 0; k < 7; k++) m.point_inliers[k] = k == 1 ? 1 : 2;
    assert_ok(mvg_model_write_colmap(tmpdir, &m, &t, err, sizeof err));
    snprintf(path, sizeof path, "%s/points3D.txt", tmpdir);
    assert_int_equal(count_lines(path, NULL), 3 + 6);
    assert_int_equal(count_lines(path, "1 "), 1);
    assert_int_equal(count_lines(path, "2 "), 0);
    {
        char line[65536];
        int id, img, idx, off, nobs, seen3;
        const char *q;
        f = fopen(path, "r");
        assert_non_null(f);
        while (fgets(line, sizeof line, f)) {
            double x, y, z;
            if (line[0] == '#') continue;
            double e, esum = 0;
            assert_int_equal(sscanf(line, "%d %lf %lf %lf 200 200 200 %lf%n", &id, &x, &y, &z, &e, &off), 5);
            nobs = 0; seen3 = 0;
            for (q = line + off; sscanf(q, "%d %d%n", &img, &idx, &off) == 2; q += off) {
                nobs++;
                seen3 |= img == 4;
                assert_true(img != 3);   /* view 2 not ok */
                esum += pinhole_error(&m, &t, id - 1, img - 1);
            }
            /* ERROR: the mean distance (px) of the track's observations
             * from the projections by the exported (skew-free) camera */
            assert_true(nobs > 0 && e >= 0);
            assert_true(fabs(e - esum / nobs) <= 1e-9 * (1 + fabs(e)));
            /* point 1 (id 1): views 0, 1 (view 3 outlier); others 0, 1, 3 (1 misses track 4) */
            assert_int_equal(nobs, id == 1 ? 2 : 3);
            assert_true(id == 1 ? !seen3 : seen3);
        }
        fclose(f);
    }
    snprintf(path, sizeof path, "%s/images.txt", tmpdir);
    {
        /* the outliers' 2-D points stay with POINT3D_ID -1: view 0 has one
         * (track 4's, now unexported), view 3 two (track 1's outlier and
         * track 4's), view 1 none */
        char line[65536];
        int img = -1, minus = 0, per[5] = {0, 0, 0, 0, 0};
        f = fopen(path, "r");
        assert_non_null(f);
        while (fgets(line, sizeof line, f)) {
            const char *q;
            double x, y;
            int id, off;
            if (line[0] == '#') continue;
            if (img < 0) { assert_int_equal(sscanf(line, "%d", &img), 1); continue; }
            for (q = line; sscanf(q, "%lf %lf %d%n", &x, &y, &id, &off) == 3; q += off)
                if (id == -1) { per[img]++; minus++; }
            img = -1;
        }
        fclose(f);
        assert_int_equal(per[1], 1);
        assert_int_equal(per[2], 0);
        assert_int_equal(per[4], 2);
        assert_int_equal(minus, 3);
    }
    snprintf(path, sizeof path, "%s/p.ply", tmpdir);
    assert_ok(mvg_model_write_ply(path, &m, err, sizeof err));
    assert_int_equal(count_lines(path, "element vertex 10"), 1);
    assert_int_equal(count_lines(path, NULL), 12 + 10); /* one more comment line */
    snprintf(path, sizeof path, "%s/m.svg", tmpdir);
    assert_ok(mvg_model_write_svg(path, &m, err, sizeof err));
    f = fopen(path, "r");
    assert_non_null(f);
    len = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[len] = 0;
    {
        int circles = 0;
        const char *p = buf;
        while ((p = strstr(p, "<circle")) != NULL) { circles++; p++; }
        assert_int_equal(circles, 3 * 6);
    }
    /* the image size the caller gives; mvg_model_colmap_info states what
     * the files hold: the mean of the ERRORs, the size */
    {
        int w = 0, h = 0, np = 0;
        double esum = 0;
        char line[65536];
        m.image_size[0] = 640;
        m.image_size[1] = 480;
        assert_ok(mvg_model_write_colmap(tmpdir, &m, &t, err, sizeof err));
        snprintf(path, sizeof path, "%s/cameras.txt", tmpdir);
        assert_int_equal(count_lines(path, "1 PINHOLE 640 480 "), 1);
        assert_ok(mvg_model_colmap_info(&m, &t, &w, &h));
        assert_int_equal(w, 640);
        assert_int_equal(h, 480);
        assert_true(m.has_colmap);
        assert_true(m.colmap_skew_px == (double)m.K[1] / (double)m.K[8]);
        snprintf(path, sizeof path, "%s/points3D.txt", tmpdir);
        f = fopen(path, "r");
        assert_non_null(f);
        while (fgets(line, sizeof line, f)) {
            int id;
            double x, y, z, e;
            if (line[0] == '#') continue;
            assert_int_equal(sscanf(line, "%d %lf %lf %lf 200 200 200 %lf", &id, &x, &y, &z, &e), 5);
            esum += e;
            np++;
        }
        fclose(f);
        assert_int_equal(np, 6);
        assert_true(fabs(m.colmap_mean_px - esum / np) <= 1e-12 * (1 + fabs(m.colmap_mean_px)));
        assert_true(m.colmap_rms_px >= 0 && m.colmap_rms_skew_px >= 0);
        /* a negative size is refused, as is a directory path too long for
         * the file names (nothing written) */
        m.image_size[0] = -1;
        assert_int_equal(mvg_model_write_colmap(tmpdir, &m, &t, err, sizeof err), MVG_EINVAL);
        assert_int_equal(mvg_model_colmap_info(&m, &t, NULL, NULL), MVG_EINVAL);
        m.image_size[0] = 0;
        {
            static char longdir[5000];
            memset(longdir, 'x', sizeof longdir - 1);
            longdir[sizeof longdir - 1] = 0;
            assert_int_equal(mvg_model_write_colmap(longdir, &m, &t, err, sizeof err), MVG_EINVAL);
            assert_non_null(strstr(err, "path too long"));
        }
    }
    /* inconsistent tracks are refused */
    t.n_views = 3;
    assert_int_equal(mvg_model_write_colmap(tmpdir, &m, &t, err, sizeof err), MVG_EINVAL);
    mvg_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_json_round_trip),
        cmocka_unit_test(test_json_verdicts),
        cmocka_unit_test(test_json_alternatives),
        cmocka_unit_test(test_json_one_pp_held),
        cmocka_unit_test(test_json_malformed),
        cmocka_unit_test(test_json_errors),
        cmocka_unit_test(test_writers),
    };
    return cmocka_run_group_tests_name("model_io", tests, setup, NULL);
}

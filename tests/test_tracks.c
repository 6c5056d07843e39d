/* tests/test_tracks.c - track sets, the Hartley §11 scene generator, and
 * the track readers/writers (mvg/tracks.h, mvg/synth.h, mvg/tracks_io.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <unistd.h>
#include "testutil.h"
#include "mvg/tracks.h"
#include "mvg/synth.h"
#include "mvg/tracks_io.h"

/* ------------------------------------------------------------ validation */

static void test_validate_basic(void **state)
{
    mvg_obs obs[6] = {
        {0, 0, 1, 2}, {1, 0, 3, 4}, {0, 1, 5, 6}, {2, 1, 7, 8}, {1, 2, 9, 0}, {2, 2, 1, 1}};
    mvg_tracks t = {3, 4, 6, obs};
    mvg_tracks_info info;
    int vc[3], tl[4];
    tu_arena ta;
    size_t need = mvg_tracks_validate_workspace(3, 4, 6), high;
    (void)state;
    tu_arena_open(&ta, need);
    assert_ok(mvg_tracks_validate(&t, &info, &ta.a));
    assert_int_equal(info.bad_obs, -1);
    assert_int_equal(info.dup_obs, -1);
    assert_int_equal(info.n_short_tracks, 1);   /* track 3 has no observation */
    assert_int_equal(info.n_usable_tracks, 3);
    assert_int_equal(info.max_track_len, 2);
    assert_int_equal(info.min_view_obs, 2);
    assert_int_equal(info.n_empty_views, 0);
    assert_ok(mvg_tracks_counts(&t, vc, tl));
    assert_int_equal(vc[0], 2);
    assert_int_equal(vc[1], 2);
    assert_int_equal(vc[2], 2);
    assert_int_equal(tl[0], 2);
    assert_int_equal(tl[3], 0);

    obs[3].view = 3;                                 /* out of range view */
    assert_status(mvg_tracks_validate(&t, &info, &ta.a), MVG_EINVAL);
    assert_int_equal(info.bad_obs, 3);
    assert_int_equal(info.bad_reason, MVG_TRACKS_BAD_VIEW);
    obs[3].view = 2;
    obs[4].track = -1;
    assert_status(mvg_tracks_validate(&t, &info, &ta.a), MVG_EINVAL);
    assert_int_equal(info.bad_obs, 4);
    assert_int_equal(info.bad_reason, MVG_TRACKS_BAD_TRACK);
    obs[4].track = 2;
    obs[5].x = (mvg_real)NAN;
    assert_status(mvg_tracks_validate(&t, &info, &ta.a), MVG_EINVAL);
    assert_int_equal(info.bad_obs, 5);
    assert_int_equal(info.bad_reason, MVG_TRACKS_BAD_COORD);
    obs[5].x = 1;
    obs[5].view = 1;                                 /* (1, 2) twice */
    assert_status(mvg_tracks_validate(&t, &info, &ta.a), MVG_EINVAL);
    assert_true(info.dup_obs == 4 || info.dup_obs == 5);
    obs[5].view = 2;
    assert_ok(mvg_tracks_validate(&t, &info, &ta.a));
    assert_int_equal(ta.a.used, 0);
    high = mvg_arena_high_water(&ta.a);
    assert_true(high <= need);
    tu_arena_close(&ta, 0);

    /* one byte short of what it used: ENOMEM, info untouched */
    tu_arena_open(&ta, high - 1);
    info.bad_obs = 12345;
    assert_status(mvg_tracks_validate(&t, &info, &ta.a), MVG_ENOMEM);
    assert_int_equal(info.bad_obs, 12345);
    tu_arena_close(&ta, 0);

    /* NULL and negative counts */
    tu_arena_open(&ta, need);
    assert_status(mvg_tracks_validate(NULL, &info, &ta.a), MVG_EINVAL);
    t.n_obs = -1;
    assert_status(mvg_tracks_validate(&t, &info, &ta.a), MVG_EINVAL);
    assert_status(mvg_tracks_counts(&t, vc, tl), MVG_EINVAL);
    t.n_obs = 6;
    t.obs = NULL;
    assert_status(mvg_tracks_validate(&t, &info, &ta.a), MVG_EINVAL);
    t.n_obs = 0;                                     /* empty set: fine */
    assert_ok(mvg_tracks_validate(&t, &info, &ta.a));
    assert_int_equal(info.n_usable_tracks, 0);
    tu_arena_close(&ta, 0);
}

/* ------------------------------------------------------------- generator */

typedef struct scene_buf {
    mvg_real R[9 * 20], t[3 * 20], C[3 * 20], X[3 * 60], xt[2 * 20 * 60];
    mvg_obs obs[20 * 60];
    mvg_synth_scene s;
} scene_buf;

static void scene_init(scene_buf *b)
{
    b->s.R = b->R;
    b->s.t = b->t;
    b->s.C = b->C;
    b->s.X = b->X;
    b->s.obs = b->obs;
    b->s.x_true = b->xt;
}

static void test_synth_table2(void **state)
{
    static scene_buf b, b2;
    mvg_synth_options o;
    mvg_rng rng;
    int i, j, k;
    double dsum = 0;
    (void)state;
    mvg_synth_options_table2(&o);
    assert_int_equal(o.n_views, 15);
    assert_int_equal(o.n_points, 50);
    scene_init(&b);
    mvg_rng_seed(&rng, 2);
    assert_ok(mvg_synth_generate(&o, &rng, &b.s));
    /* K as Hartley (1) with Table 2's values */
    assert_near(b.s.K[0], 900.0, TOL(4096));
    assert_near(b.s.K[1], -50.0, 0);
    assert_near(b.s.K[2], 500.0, 0);
    assert_near(b.s.K[4], 1000.0, 0);
    assert_near(b.s.K[5], 400.0, 0);
    assert_near(b.s.K[8], 1.0, 0);
    assert_int_equal(b.s.tracks.n_obs, 750);
    for (j = 0; j < 50; j++) {
        double r = sqrt((double)(b.X[3 * j] * b.X[3 * j] + b.X[3 * j + 1] * b.X[3 * j + 1] +
                                 b.X[3 * j + 2] * b.X[3 * j + 2]));
        assert_le(r, 1.0);
    }
    for (i = 0; i < 15; i++) {
        const mvg_real *R = &b.R[9 * i], *t = &b.t[3 * i], *C = &b.C[3 * i];
        double det, aim[3], lam;
        /* R orthonormal, det +1 */
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                double d = 0;
                int l;
                for (l = 0; l < 3; l++) d += (double)R[3 * j + l] * (double)R[3 * k + l];
                assert_near(d, j == k ? 1.0 : 0.0, TOL(64));
            }
        det = (double)(R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                       R[2] * (R[3] * R[7] - R[4] * R[6]));
        assert_near(det, 1.0, TOL(64));
        /* t = -R C */
        for (j = 0; j < 3; j++)
            assert_near(t[j], -(R[3 * j] * C[0] + R[3 * j + 1] * C[1] + R[3 * j + 2] * C[2]),
                        TOL(64));
        dsum += sqrt((double)(C[0] * C[0] + C[1] * C[1] + C[2] * C[2]));
        /* principal ray through a point at distance 0.1 of the centre:
         * closest point of the ray C + lam z to the origin has |.| <= 0.1 */
        lam = -((double)C[0] * R[6] + (double)C[1] * R[7] + (double)C[2] * R[8]);
        for (j = 0; j < 3; j++) aim[j] = (double)C[j] + lam * (double)R[6 + j];
        assert_le(sqrt(aim[0] * aim[0] + aim[1] * aim[1] + aim[2] * aim[2]), 0.1 + 1e-5);
        /* noise-free observation = projection, all depths positive */
        for (j = 0; j < 50; j++) {
            const mvg_real *X = &b.X[3 * j];
            double p[3];
            size_t o2 = (size_t)i * 50 + (size_t)j;
            for (k = 0; k < 3; k++)
                p[k] = (double)(R[3 * k] * X[0] + R[3 * k + 1] * X[1] + R[3 * k + 2] * X[2] + t[k]);
            assert_true(p[2] > 0.2);
            assert_near(b.xt[2 * o2], (900 * p[0] - 50 * p[1] + 500 * p[2]) / p[2], TOL(1e5));
            assert_near(b.xt[2 * o2 + 1], (1000 * p[1] + 400 * p[2]) / p[2], TOL(1e5));
            assert_near(b.obs[o2].x, b.xt[2 * o2], 0);      /* sigma = 0 */
            assert_int_equal(b.obs[o2].view, i);
            assert_int_equal(b.obs[o2].track, j);
        }
    }
    assert_le(fabs(dsum / 15 - 2.5), 0.25);

    /* same seed, sigma 1: same geometry, noise of about 1 px */
    o.sigma = 1;
    scene_init(&b2);
    mvg_rng_seed(&rng, 2);
    assert_ok(mvg_synth_generate(&o, &rng, &b2.s));
    assert_near(tu_max_diff(1, 45, b.X, 45, b2.X, 45), 0, 0);
    assert_near(tu_max_diff(1, 135, b.R, 135, b2.R, 135), 0, 0);
    {
        double ss = 0;
        for (k = 0; k < 750; k++) {
            double dx = (double)(b2.obs[k].x - b.obs[k].x), dy = (double)(b2.obs[k].y - b.obs[k].y);
            ss += dx * dx + dy * dy;
        }
        ss = sqrt(ss / 1500);
        assert_true(ss > 0.85 && ss < 1.15);
    }
}

static void test_synth_table1_and_bad(void **state)
{
    static scene_buf b;
    mvg_synth_options o;
    mvg_rng rng;
    double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
    int k;
    (void)state;
    mvg_synth_options_table1(&o);
    assert_int_equal(o.n_views, 3);
    scene_init(&b);
    mvg_rng_seed(&rng, 7);
    assert_ok(mvg_synth_generate(&o, &rng, &b.s));
    assert_near(b.s.K[0], 2250.0, TOL(1e4));
    assert_near(b.s.K[1], 20.0, 0);
    for (k = 0; k < b.s.tracks.n_obs; k++) {
        double u = (double)b.obs[k].x, v = (double)b.obs[k].y;
        if (u < umin) umin = u;
        if (u > umax) umax = u;
        if (v < vmin) vmin = v;
        if (v > vmax) vmax = v;
    }
    /* the image spans a few hundred pixels (Hartley: about 700 x 600) */
    assert_true(umax - umin > 300 && umax - umin < 900);
    assert_true(vmax - vmin > 300 && vmax - vmin < 900);

    /* bad options: EINVAL, nothing written */
    b.X[0] = 42;
    o.sigma = -1;
    assert_status(mvg_synth_generate(&o, &rng, &b.s), MVG_EINVAL);
    o.sigma = 0;
    o.aim_radius = 1;            /* could put points behind cameras */
    assert_status(mvg_synth_generate(&o, &rng, &b.s), MVG_EINVAL);
    mvg_synth_options_table1(&o);
    o.k_v = (mvg_real)NAN;
    assert_status(mvg_synth_generate(&o, &rng, &b.s), MVG_EINVAL);
    mvg_synth_options_table1(&o);
    o.n_points = 0;
    assert_status(mvg_synth_generate(&o, &rng, &b.s), MVG_EINVAL);
    mvg_synth_options_table1(&o);
    b.s.X = NULL;
    assert_status(mvg_synth_generate(&o, &rng, &b.s), MVG_EINVAL);
    assert_status(mvg_synth_generate(NULL, &rng, &b.s), MVG_EINVAL);
    assert_near(b.X[0], 42, 0);
}

/* ------------------------------------------------------------------- io */

static char tmpdir[256];

static const char *tmp_path(const char *name, char *buf, size_t len)
{
    if (!tmpdir[0]) {
        strcpy(tmpdir, "/tmp/mvg_test_tracks_XXXXXX");
        assert_non_null(mkdtemp(tmpdir));
    }
    snprintf(buf, len, "%s/%s", tmpdir, name);
    return buf;
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_io_roundtrip(void **state)
{
    static scene_buf b;
    mvg_synth_options o;
    mvg_rng rng;
    mvg_tracks t;
    char path[512], err[512];
    int k;
    (void)state;
    mvg_synth_options_table2(&o);
    o.sigma = MVG_R(0.7);
    scene_init(&b);
    mvg_rng_seed(&rng, 3);
    assert_ok(mvg_synth_generate(&o, &rng, &b.s));
    b.s.tracks.n_obs -= 7;                   /* a few missing entries */
    tmp_path("scene.tracks", path, sizeof path);
    assert_ok(mvg_tracks_write(path, &b.s.tracks, err, sizeof err));
    assert_ok(mvg_tracks_load(path, &t, err, sizeof err));
    assert_int_equal(t.n_views, 15);
    assert_int_equal(t.n_tracks, 50);
    assert_int_equal(t.n_obs, 743);
    for (k = 0; k < t.n_obs; k++) {
        assert_int_equal(t.obs[k].view, b.obs[k].view);
        assert_int_equal(t.obs[k].track, b.obs[k].track);
        assert_true(t.obs[k].x == b.obs[k].x);      /* exact round trip */
        assert_true(t.obs[k].y == b.obs[k].y);
    }
    mvg_tracks_free(&t);
    assert_null(t.obs);
    assert_int_equal(t.n_obs, 0);
    mvg_tracks_free(NULL);
}

static void expect_parse_error(const char *text, mvg_status want, const char *where)
{
    char path[512], err[512];
    mvg_tracks t;
    tmp_path("bad.tracks", path, sizeof path);
    write_file(path, text);
    t.n_obs = 99;
    assert_status(mvg_tracks_read(path, &t, err, sizeof err), want);
    assert_int_equal(t.n_obs, 0);
    assert_null(t.obs);
    if (!strstr(err, where)) {
        print_error("message \"%s\" lacks \"%s\"\n", err, where);
        fail();
    }
    assert_non_null(strstr(err, path));
}

static void test_io_errors(void **state)
{
    char err[512];
    mvg_tracks t;
    (void)state;
    expect_parse_error("mvg-tracks 1\nviews 2\ntracks 2\n0 0 1 2\n0 1 3 x\n", MVG_EPARSE,
                       ":5: expected \"view track x y\"");
    expect_parse_error("# c\nmvg-tracks 1\nviews 2\ntracks 2\n\n0 0 1 2\n2 1 3 4\n", MVG_EPARSE,
                       ":7: view 2 out of range");
    expect_parse_error("mvg-tracks 1\nviews 2\ntracks 2\n0 5 1 2\n", MVG_EPARSE,
                       ":4: track 5 out of range");
    expect_parse_error("mvg-tracks 1\nviews 2\ntracks 2\n0 1 1 2\n1 1 1 1\n0 1 5 5\n",
                       MVG_EPARSE, ":6: (view, track) pair listed twice");
    expect_parse_error("mvg-tracks 1\nviews 2\ntracks 2\n0 1 nan 2\n", MVG_EPARSE,
                       ":4: non-finite");
    expect_parse_error("mvg-tracks 2\n", MVG_EPARSE, ":1: unsupported mvg-tracks version 2");
    /* a view with no tracks; counts the observations cannot fill (refused
     * before anything is sized from them) */
    expect_parse_error("mvg-tracks 1\nviews 3\ntracks 2\n0 0 1 2\n2 1 3 4\n2 0 1 1\n", MVG_EPARSE,
                       ": view 1 has no tracks");
    expect_parse_error("mvg-tracks 1\nviews 1000000000\ntracks 2\n0 0 1 2\n", MVG_EPARSE,
                       ": 1000000000 views declared but fewer observations");
    expect_parse_error("mvg-tracks 1\nviews 1\ntracks 1000000000\n0 0 1 2\n", MVG_EPARSE,
                       ": 1000000000 tracks declared but fewer observations");
    expect_parse_error("hello\n", MVG_EPARSE, ":1: expected \"mvg-tracks 1\"");
    expect_parse_error("mvg-tracks 1\ntracks 2\n", MVG_EPARSE, ":2: expected \"views N\"");
    expect_parse_error("mvg-tracks 1\nviews -3\n", MVG_EPARSE, ":2: bad count");
    /* the header's first word: after any white space, the whole word */
    expect_parse_error("mvg-tracks 1\nviewsx 3\n", MVG_EPARSE, ":2: expected \"views N\"");
    expect_parse_error("mvg-tracks 1\nviews2\n", MVG_EPARSE, ":2: expected \"views N\"");
    expect_parse_error("mvg-tracks 1\nx views 2\n", MVG_EPARSE, ":2: expected \"views N\"");
    expect_parse_error("mvg-tracks 1\nviews 2\ntrack 2\n", MVG_EPARSE, ":3: expected \"tracks N\"");
    expect_parse_error("mvg-tracks 1\n \t views\t2\n\f\v tracks 2 \n0 5 1 2\n", MVG_EPARSE,
                       ":4: track 5 out of range");
    expect_parse_error("mvg-tracks 1\nviews 3\n", MVG_EPARSE, "truncated header");
    expect_parse_error("", MVG_EPARSE, "empty file");
    assert_status(mvg_tracks_read("/nonexistent/x.tracks", &t, err, sizeof err), MVG_EIO);
    assert_non_null(strstr(err, "/nonexistent/x.tracks: cannot open"));
    assert_status(mvg_tracks_read(NULL, &t, err, sizeof err), MVG_EINVAL);
    assert_status(mvg_tracks_read_oxford("foo.txt", &t, err, sizeof err), MVG_EINVAL);
    assert_non_null(strstr(err, "nview-corners"));
    /* names too long for the corner files' NAME.NNN.corners (4096 with
     * the NUL): refused as such, before any file is opened; a name of
     * 5000 is too long, not "must end in .nview-corners" */
    {
        static const size_t base[3] = {4083, 4084, 5000};   /* 4083 + 12 = 4095: fits, not there */
        static char lp[5100];
        int k;
        for (k = 0; k < 3; k++) {
            memset(lp, 'a', base[k]);
            memcpy(lp + base[k], ".nview-corners", 15);
            memset(err, 'x', sizeof err);
            assert_status(mvg_tracks_read_oxford(lp, &t, err, sizeof err), k == 0 ? MVG_EIO : MVG_EINVAL);
            if (k > 0) assert_non_null(strstr(err, "...: path too long"));
            assert_int_equal(t.n_obs, 0);
            assert_null(t.obs);
        }
    }
    /* the writer refuses an invalid set */
    {
        mvg_obs o = {3, 0, 1, 2};
        mvg_tracks bad = {2, 1, 1, &o};
        char path[512];
        tmp_path("w.tracks", path, sizeof path);
        assert_status(mvg_tracks_write(path, &bad, err, sizeof err), MVG_EINVAL);
    }
}

static void test_io_oxford_small(void **state)
{
    char p[512], err[512];
    mvg_tracks t;
    (void)state;
    write_file(tmp_path("sm.000.corners", p, sizeof p), "10 20\n30 40\n");
    write_file(tmp_path("sm.001.corners", p, sizeof p), "1.5 2.5\n");
    write_file(tmp_path("sm.002.corners", p, sizeof p), "7 8\n9 10\n11 12\n");
    write_file(tmp_path("sm.nview-corners", p, sizeof p), "    1     *    2\n    0    0   -1\n\n");
    assert_ok(mvg_tracks_load(p, &t, err, sizeof err));
    assert_int_equal(t.n_views, 3);
    assert_int_equal(t.n_tracks, 2);
    assert_int_equal(t.n_obs, 4);
    assert_int_equal(t.obs[0].view, 0);
    assert_int_equal(t.obs[0].track, 0);
    assert_near(t.obs[0].x, 30, 0);
    assert_near(t.obs[1].view, 2, 0);
    assert_near(t.obs[1].y, 12, 0);
    assert_near(t.obs[3].x, 1.5, 0);
    assert_int_equal(t.obs[3].track, 1);
    mvg_tracks_free(&t);

    write_file(p, "1 * 2\n0 3 -1\n");
    assert_status(mvg_tracks_read_oxford(p, &t, err, sizeof err), MVG_EPARSE);
    assert_non_null(strstr(err, "sm.nview-corners:2: corner index out of range for 001.corners"));
    write_file(p, "1 * 2\n0 0\n");
    assert_status(mvg_tracks_read_oxford(p, &t, err, sizeof err), MVG_EPARSE);
    assert_non_null(strstr(err, ":2: row has fewer columns"));
    write_file(p, "1 ? 2\n");
    assert_status(mvg_tracks_read_oxford(p, &t, err, sizeof err), MVG_EPARSE);
    assert_non_null(strstr(err, ":1: field 2"));
    write_file(tmp_path("sm.001.corners", p, sizeof p), "1.5\n");
    tmp_path("sm.nview-corners", p, sizeof p);
    write_file(p, "1 * 2\n");
    assert_status(mvg_tracks_read_oxford(p, &t, err, sizeof err), MVG_EPARSE);
    assert_non_null(strstr(err, "sm.001.corners:1: expected \"x y\""));
    unlink(tmp_path("sm.001.corners", p, sizeof p));
    tmp_path("sm.nview-corners", p, sizeof p);
    assert_status(mvg_tracks_read_oxford(p, &t, err, sizeof err), MVG_EIO);
    assert_non_null(strstr(err, "sm.001.corners: cannot open"));
    assert_null(t.obs);
}

static void test_io_oxford_house(void **state)
{
    char dir[512], p[600], err[512];
    mvg_tracks t;
    mvg_tracks_info info;
    int vc[10];
    tu_arena ta;
    (void)state;
    if (!tu_data_dir("oxford-house", dir, sizeof dir)) {
        skip();
        return;
    }
    snprintf(p, sizeof p, "%s/house.nview-corners", dir);
    assert_ok(mvg_tracks_load(p, &t, err, sizeof err));
    /* the counts the data README gives */
    assert_int_equal(t.n_views, 10);
    assert_int_equal(t.n_tracks, 672);
    assert_int_equal(t.n_obs, 2846);
    tu_arena_open(&ta, mvg_tracks_validate_workspace(10, 672, 2846));
    assert_ok(mvg_tracks_validate(&t, &info, &ta.a));
    tu_arena_close(&ta, 0);
    assert_int_equal(info.n_short_tracks, 0);
    assert_int_equal(info.max_track_len, 10);
    assert_ok(mvg_tracks_counts(&t, vc, NULL));
    assert_int_equal(vc[0], 298);
    assert_int_equal(vc[2], 460);
    assert_int_equal(vc[9], 102);
    mvg_tracks_free(&t);
}

static int cleanup(void **state)
{
    char cmd[300];
    (void)state;
    if (tmpdir[0]) {
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
        if (system(cmd) != 0) return 0;
    }
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validate_basic),
        cmocka_unit_test(test_synth_table2),
        cmocka_unit_test(test_synth_table1_and_bad),
        cmocka_unit_test(test_io_roundtrip),
        cmocka_unit_test(test_io_errors),
        cmocka_unit_test(test_io_oxford_small),
        cmocka_unit_test(test_io_oxford_house),
    };
    return cmocka_run_group_tests(tests, NULL, cleanup);
}

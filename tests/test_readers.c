/* tests/test_readers.c - the readers under hostile input (issue 19 items
 * 6-9, 11, 16): long lines and comments, a last line without newline, a
 * directory, NUL bytes, garbage after the magic, subnormal round trips,
 * out-of-range JSON numbers, BAL messages naming the line, an MPS problem
 * too large for the dense simplex refused before it is allocated. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <float.h>
#include <cmocka.h>
#include <unistd.h>
#include "testutil.h"
#include "clitest.h"
#include "mvg/tracks_io.h"
#include "mvg/model_io.h"
#include "mvg/bal_io.h"
#include "mvg/mps.h"

static char tmpdir[256];

static const char *tmp_path(const char *name)
{
    static char buf[512];
    snprintf(buf, sizeof buf, "%s/%s", tmpdir, name);
    return buf;
}

/* read the track file at path: the status, and err must contain where */
static void expect_tracks(const char *path, mvg_status want, const char *where)
{
    mvg_tracks t;
    char err[512];
    mvg_status st = mvg_tracks_read(path, &t, err, sizeof err);
    if (st != want || (where && !strstr(err, where))) {
        print_error("%s: %s \"%s\", expected %s with \"%s\"\n", path, mvg_status_name(st), err,
                    mvg_status_name(want), where ? where : "");
        fail();
    }
    if (st == MVG_OK) mvg_tracks_free(&t);
    else assert_true(t.n_obs == 0 && t.obs == NULL);
}

/* "mvg-tracks 1\nviews 1\ntracks 1\n" + body, body being built by the
 * caller into a buffer */
static char *tracks_with(const char *body)
{
    const char *head = "mvg-tracks 1\nviews 1\ntracks 1\n";
    char *s = (char *)malloc(strlen(head) + strlen(body) + 64);   /* room to append a line */
    assert_non_null(s);
    strcpy(s, head);
    strcat(s, body);
    return s;
}

static void test_tracks_long_lines(void **state)
{
    const char *p = tmp_path("l.tracks");
    char *body = (char *)malloc(20000), *s;
    size_t k;
    (void)state;
    /* a line over 8191 characters: EPARSE on its own line (line 4), not
     * EIO one line late */
    strcpy(body, "0 0 1 ");
    for (k = strlen(body); k < 10006; k++) body[k] = '0';
    strcpy(body + k, "1\n");
    s = tracks_with(body);
    cli_write_text(p, s);
    free(s);
    expect_tracks(p, MVG_EPARSE, "l.tracks:4:");
    /* a comment over 8191 characters: fine */
    body[0] = '#';
    s = tracks_with(body);
    strcat(s, "0 0 1 2\n");
    cli_write_text(p, s);
    free(s);
    expect_tracks(p, MVG_OK, NULL);
    /* an observation with a long comment after it */
    strcpy(body, "0 0 1 2 #");
    for (k = strlen(body); k < 9000; k++) body[k] = 'c';
    body[k] = '\0';
    s = tracks_with(body);
    cli_write_text(p, s);
    free(s);
    expect_tracks(p, MVG_OK, NULL);
    /* a valid last line of exactly 8191 characters without a newline */
    strcpy(body, "0 0 1 ");
    for (k = strlen(body); k < 8190; k++) body[k] = '0';
    body[k++] = '2';
    body[k] = '\0';
    assert_int_equal(strlen(body), 8191);
    s = tracks_with(body);
    cli_write_text(p, s);
    free(s);
    expect_tracks(p, MVG_OK, NULL);
    /* 8192: too long, on line 4 */
    strcat(body, "5");
    s = tracks_with(body);
    cli_write_text(p, s);
    free(s);
    expect_tracks(p, MVG_EPARSE, "l.tracks:4:");
    /* a directory: a read error naming no line */
    expect_tracks(tmpdir, MVG_EIO, "read error");
    {
        mvg_tracks t;
        char err[512];
        assert_status(mvg_tracks_read(tmpdir, &t, err, sizeof err), MVG_EIO);
        assert_null(strstr(err, ":1:"));
    }
    free(body);
}

static void test_tracks_header_nul_subnormal(void **state)
{
    const char *p = tmp_path("h.tracks");
    static const char nul_obs[] = "mvg-tracks 1\nviews 1\ntracks 1\n0 0 1\0 2\n";
    static const char nul_comment[] = "mvg-tracks 1\nviews 1\ntracks 1\n0 0 1 2 # a\0b\n";
    mvg_tracks t, u;
    mvg_obs o[2];
    char err[256];
    (void)state;
    cli_write_text(p, "mvg-tracks 1 garbage\nviews 1\ntracks 1\n0 0 1 2\n");
    expect_tracks(p, MVG_EPARSE, "h.tracks:1:");
    cli_write_text(p, "mvg-tracks 1 2\nviews 1\ntracks 1\n0 0 1 2\n");
    expect_tracks(p, MVG_EPARSE, "h.tracks:1:");
    cli_write_text(p, "mvg-tracks1\nviews 1\ntracks 1\n0 0 1 2\n");
    expect_tracks(p, MVG_EPARSE, "h.tracks:1:");
    cli_write_text(p, "  mvg-tracks 1   # comment\nviews 1\ntracks 1\n0 0 1 2\n");
    expect_tracks(p, MVG_OK, NULL);
    cli_write_bytes(p, nul_obs, sizeof nul_obs - 1);
    expect_tracks(p, MVG_EPARSE, "h.tracks:4: NUL");
    cli_write_bytes(p, nul_comment, sizeof nul_comment - 1);
    expect_tracks(p, MVG_OK, NULL);
    /* the round trip keeps subnormal coordinates (the writer emits
     * 4.9e-324 for the smallest double subnormal) */
    o[0].view = 0; o[0].track = 0;
    o[0].x = mvg_ldexp(MVG_R(1.0), MVG_REAL_MIN == FLT_MIN ? -149 : -1074);
    o[0].y = -3 * MVG_REAL_MIN / 8;
    o[1].view = 0; o[1].track = 1;
    o[1].x = MVG_REAL_MAX; o[1].y = -MVG_REAL_MIN;
    t.n_views = 1; t.n_tracks = 2; t.n_obs = 2; t.obs = o;
    assert_ok(mvg_tracks_write(p, &t, err, sizeof err));
    assert_ok(mvg_tracks_read(p, &u, err, sizeof err));
    assert_int_equal(u.n_obs, 2);
    assert_true(u.obs[0].x == o[0].x && u.obs[0].y == o[0].y);
    assert_true(u.obs[1].x == o[1].x && u.obs[1].y == o[1].y);
    mvg_tracks_free(&u);
    /* overflow stays refused */
    cli_write_text(p, "mvg-tracks 1\nviews 1\ntracks 1\n0 0 1e999 2\n");
    expect_tracks(p, MVG_EPARSE, "h.tracks:4:");
}

static void test_oxford_long_line(void **state)
{
    char *body = (char *)malloc(12000);
    mvg_tracks t;
    char err[512];
    size_t k;
    (void)state;
    cli_write_text(tmp_path("ox.000.corners"), "1 2\n3 4\n");
    cli_write_text(tmp_path("ox.001.corners"), "5 6\n7 8\n");
    strcpy(body, "0 0\n");
    for (k = 4; k < 9000; k++) body[k] = ' ';
    strcpy(body + k, "1 1\n");
    cli_write_text(tmp_path("ox.nview-corners"), body);
    assert_status(mvg_tracks_read_oxford(tmp_path("ox.nview-corners"), &t, err, sizeof err),
                  MVG_EPARSE);
    assert_non_null(strstr(err, "ox.nview-corners:2:"));
    cli_write_text(tmp_path("ox.nview-corners"), "0 0\n1 1");     /* no final newline */
    assert_ok(mvg_tracks_read_oxford(tmp_path("ox.nview-corners"), &t, err, sizeof err));
    assert_int_equal(t.n_obs, 4);
    mvg_tracks_free(&t);
    free(body);
}

/* a minimal model file with one value spliced in */
static void expect_model(const char *value, size_t vlen, mvg_status want, const char *where)
{
    static const char head[] = "{\"format\": \"mvg-model\", \"version\": 1, \"status\": \"MVG_OK\",\n"
                               "\"K\": [[1, 0, 0], [0, 1, 0], [0, 0, ";
    static const char tail[] = "]],\n\"views\": [], \"points\": []}\n";
    char buf[1024], err[512];
    mvg_model m;
    mvg_status st;
    size_t n = 0;
    memcpy(buf, head, sizeof head - 1); n += sizeof head - 1;
    memcpy(buf + n, value, vlen); n += vlen;
    memcpy(buf + n, tail, sizeof tail - 1); n += sizeof tail - 1;
    cli_write_bytes(tmp_path("m.json"), buf, n);
    st = mvg_model_read_json(tmp_path("m.json"), &m, err, sizeof err);
    if (st != want || (where && !strstr(err, where))) {
        print_error("model with K22 = '%.*s': %s \"%s\", expected %s with \"%s\"\n", (int)vlen,
                    value, mvg_status_name(st), err, mvg_status_name(want), where ? where : "");
        fail();
    }
    if (st == MVG_OK) mvg_model_free(&m);
}

static void test_json_numbers(void **state)
{
    (void)state;
    expect_model("1", 1, MVG_OK, NULL);
    expect_model("\0", 1, MVG_EPARSE, "m.json:2:");       /* was read as 0 */
    expect_model("1e999", 5, MVG_EPARSE, "m.json:2:");    /* was +Inf */
    expect_model("-1e999", 6, MVG_EPARSE, "m.json:2:");
    expect_model("1e-999", 6, MVG_OK, NULL);              /* underflow: 0 */
    expect_model("1111111111111111111111111111111111111111111111111111111111111111111111", 70,
                 MVG_EPARSE, "m.json:2:");
}

static void expect_bal(const char *text, size_t len, mvg_status want, const char *where)
{
    mvg_bal b;
    char err[512];
    mvg_status st;
    cli_write_bytes(tmp_path("p.bal"), text, len);
    st = mvg_bal_read_msg(tmp_path("p.bal"), &b, err, sizeof err);
    if (st != want || (where && !strstr(err, where))) {
        print_error("%s \"%s\", expected %s with \"%s\"\n", mvg_status_name(st), err,
                    mvg_status_name(want), where ? where : "");
        fail();
    }
    if (st == MVG_OK) mvg_bal_free(&b);
    else assert_true(b.obs == NULL && b.x == NULL);
    /* the plain reader gives the same status */
    assert_status(mvg_bal_read(tmp_path("p.bal"), &b), want);
    if (st == MVG_OK) mvg_bal_free(&b);
}

static void test_bal_messages(void **state)
{
    char ok[1024], *p;
    mvg_bal b;
    char err[256];
    int i;
    (void)state;
    p = ok + sprintf(ok, "1 2 2\n0 0 1.5 2.5\n0 1 -1 3\n");
    for (i = 0; i < 9 + 6; i++) p += sprintf(p, "%d.5\n", i);
    expect_bal(ok, strlen(ok), MVG_OK, NULL);
    expect_bal("1 2\n", 4, MVG_EPARSE, "p.bal:1:");
    {
        char t[1024];
        strcpy(t, ok);
        memcpy(strstr(t, "0 1 -1 3"), "0 7 -1 3", 8);
        expect_bal(t, strlen(t), MVG_EPARSE, "p.bal:3: observation 1: expected its point");
        strcpy(t, ok);
        memcpy(strstr(t, "0 1 -1 3"), "0 1 na 3", 8);
        expect_bal(t, strlen(t), MVG_EPARSE, "p.bal:3: observation 1: expected its x");
        strcpy(t, ok);
        memcpy(strstr(t, "0 1 -1 3"), "0 1 1e999", 9);
        expect_bal(t, strlen(t), MVG_EPARSE, "p.bal:3: observation 1: expected its x");
        strcpy(t, ok);
        t[strlen(t) - 4] = 'x';            /* the last parameter, line 18 */
        expect_bal(t, strlen(t), MVG_EPARSE, "p.bal:18: parameter 14 of 15");
        strcpy(t, ok);
        t[12] = '\0';                       /* in observation 0, line 2 */
        expect_bal(t, strlen(ok), MVG_EPARSE, "p.bal:2: NUL byte");
        expect_bal(ok, strlen(ok) - 10, MVG_EPARSE, "p.bal:");   /* truncated */
    }
    assert_status(mvg_bal_read_msg(tmpdir, &b, err, sizeof err), MVG_EIO);
    assert_non_null(strstr(err, tmpdir));
    assert_status(mvg_bal_read_msg("/nonexistent/x.bal", &b, err, sizeof err), MVG_EIO);
    assert_non_null(strstr(err, "/nonexistent/x.bal"));
}

/* item 16: a problem the dense simplex cannot hold is refused with
 * MVG_ENOMEM and its sizes before the m x n matrix is allocated */
static void test_mps_too_large(void **state)
{
    FILE *f = fopen(tmp_path("big.mps"), "w");
    mvg_mps m;
    char err[512];
    int i;
    (void)state;
    assert_non_null(f);
    fputs("NAME BIG\nROWS\n N obj\n", f);
    for (i = 0; i < 50000; i++) fprintf(f, " L r%d\n", i);
    fputs("COLUMNS\n", f);
    for (i = 0; i < 50000; i++) fprintf(f, " c%d r%d 1\n", i, i);
    fputs("RHS\n rhs r0 1\nENDATA\n", f);
    assert_int_equal(fclose(f), 0);
    assert_status(mvg_mps_read(tmp_path("big.mps"), MVG_MPS_FREE, &m, err, sizeof err),
                  MVG_ENOMEM);
    assert_non_null(strstr(err, "50000 rows x 50000 columns"));
    assert_true(m.lp.A == NULL);
    mvg_mps_free(&m);
}

static int cleanup(void **state)
{
    char cmd[512];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
    return system(cmd) == 0 ? 0 : 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tracks_long_lines),
        cmocka_unit_test(test_tracks_header_nul_subnormal),
        cmocka_unit_test(test_oxford_long_line),
        cmocka_unit_test(test_json_numbers),
        cmocka_unit_test(test_bal_messages),
        cmocka_unit_test(test_mps_too_large),
    };
    snprintf(tmpdir, sizeof tmpdir, "/tmp/mvg_readers_XXXXXX");
    if (!mkdtemp(tmpdir)) return 1;
    return cmocka_run_group_tests_name("readers", tests, NULL, cleanup);
}

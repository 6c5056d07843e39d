/* tests/test_cli_input.c - every command's exit status and message on
 * unusable input (README: 0 success, 1 the computation failed, 2 unusable
 * input or usage; issue 19 items 6, 9-12, 15, 16): a missing file, a
 * directory, malformed contents naming file and line, input that asks for
 * more memory than its size justifies (run under a 1 GB address-space
 * limit, so an allocation sized from a number in the file fails the test). */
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

/* The memory bound of every run: an address-space limit of 1 GB, or in a
 * sanitizer build (whose shadow memory needs terabytes of address space)
 * the allocator's own limit of 1 GB, past which malloc returns NULL. */
#if defined(__SANITIZE_ADDRESS__)
#define MEM_LIMIT "ASAN_OPTIONS=allocator_may_return_null=1:max_allocation_size_mb=1024 "
#define ULIMIT ""
#else
#define MEM_LIMIT ""
#define ULIMIT "ulimit -v 1048576; "
#endif

/* the classes every file-reading command must exit 2 on */
static void common_classes(const char *cmd, const char *more)
{
    assert_int_equal(cli_runf("%s %s/nonexistent %s", cmd, cli_tmp, more), 2);
    assert_true(cli_output_has("nonexistent"));
    assert_int_equal(cli_runf("%s %s %s", cmd, cli_tmp, more), 2);     /* a directory */
    assert_true(cli_output_has(cli_tmp));
    cli_write_text(cli_tp("empty"), "");
    assert_int_equal(cli_runf("%s %s %s", cmd, cli_tp("empty"), more), 2);
    cli_write_bytes(cli_tp("nul"), "\0\0\0\n", 4);
    assert_int_equal(cli_runf("%s %s %s", cmd, cli_tp("nul"), more), 2);
}

static void test_reconstruct_input(void **state)
{
    char *s = (char *)malloc(12000);
    int k;
    (void)state;
    common_classes("reconstruct", "--quiet");
    /* a line over 8191 characters: named on its own line (item 6) */
    k = sprintf(s, "mvg-tracks 1\nviews 1\ntracks 1\n0 0 1 ");
    while (k < 10040) s[k++] = '0';
    strcpy(s + k, "1\n");
    cli_write_text(cli_tp("l.tracks"), s);
    assert_int_equal(cli_runf("reconstruct %s --quiet", cli_tp("l.tracks")), 2);
    assert_true(cli_output_has("l.tracks:4: line longer than 8191"));
    cli_write_text(cli_tp("g.tracks"), "mvg-tracks 1 garbage\nviews 1\ntracks 1\n0 0 1 2\n");
    assert_int_equal(cli_runf("reconstruct %s --quiet", cli_tp("g.tracks")), 2);
    assert_true(cli_output_has("g.tracks:1:"));
    /* one track in three views: the computation fails (1), both methods */
    cli_write_text(cli_tp("one.tracks"), "mvg-tracks 1\nviews 3\ntracks 1\n0 0 1 2\n1 0 3 4\n2 0 5 7\n");
    assert_int_equal(cli_runf("reconstruct %s --quiet", cli_tp("one.tracks")), 1);
    assert_int_equal(cli_runf("reconstruct %s --method factorization --quiet", cli_tp("one.tracks")), 1);
    free(s);
}

/* text with the first occurrence of from replaced by to (malloc'ed);
 * *len (in, out) its length, which may cover NUL bytes of to */
static char *replace_once(const char *text, const char *from, const char *to, size_t tolen,
                          size_t *len)
{
    const char *p = strstr(text, from);
    size_t n = strlen(text), a, fl = strlen(from);
    char *o;
    assert_non_null(p);
    a = (size_t)(p - text);
    o = (char *)malloc(n - fl + tolen + 1);
    assert_non_null(o);
    memcpy(o, text, a);
    memcpy(o + a, to, tolen);
    memcpy(o + a + tolen, p + fl, n - a - fl + 1);
    *len = n - fl + tolen;
    return o;
}

static void test_eval_input(void **state)
{
    char *text, *t2;
    FILE *f;
    size_t n, len;
    (void)state;
    assert_int_equal(cli_runf("synth --views 5 --points 20 --seed 3 --out %s/syn", cli_tmp), 0);
    common_classes("eval", cli_tp("syn/truth.json"));
    assert_int_equal(cli_runf("eval %s %s", cli_tp("syn/truth.json"), cli_tp("syn/truth.json")), 0);
    f = fopen(cli_tp("syn/truth.json"), "rb");
    assert_non_null(f);
    text = (char *)malloc(1 << 20);
    n = fread(text, 1, (1 << 20) - 1, f);
    fclose(f);
    text[n] = 0;
    /* a NUL byte where a value is expected (item 9: was read as 0, exit 0) */
    t2 = replace_once(text, "\"track\": 2}", "\"track\": \0}", 11, &len);
    cli_write_bytes(cli_tp("nul.json"), t2, len);
    free(t2);
    assert_int_equal(cli_runf("eval %s %s", cli_tp("nul.json"), cli_tp("syn/truth.json")), 2);
    assert_true(cli_output_has("nul.json:"));
    /* 1e999 (item 9: was +Inf, then a failure naming no file) */
    t2 = replace_once(text, "\"track\": 2}", "\"track\": 1e999}", 15, &len);
    cli_write_bytes(cli_tp("inf.json"), t2, len);
    free(t2);
    assert_int_equal(cli_runf("eval %s %s", cli_tp("inf.json"), cli_tp("syn/truth.json")), 2);
    assert_true(cli_output_has("inf.json:"));
    assert_true(cli_output_has("out of range"));
    /* one huge track number in the truth (item 10: was 8 GB): under the
     * 1 GB limit the command runs; that point just matches nothing */
    t2 = replace_once(text, "\"track\": 2}", "\"track\": 2147483647}", 20, &len);
    cli_write_bytes(cli_tp("big.json"), t2, len);
    free(t2);
    assert_int_equal(cli_runf("eval %s %s", cli_tp("syn/truth.json"), cli_tp("big.json")), 0);
    assert_true(cli_output_has("points matched: 19 of 20"));
    free(text);
}

static void test_ba_input(void **state)
{
    (void)state;
    common_classes("ba", "--quiet");
    /* a message naming the line (item 11) */
    cli_write_text(cli_tp("bad.bal"), "1 1 1\n0 0 1 2\n0 0 0 0 0 x 1 0 0\n1 2 3\n");
    assert_int_equal(cli_runf("ba %s --quiet", cli_tp("bad.bal")), 2);
    assert_true(cli_output_has("bad.bal:3: parameter 5 of 12"));
    /* a failed solve (a point on the camera's plane: the projection fails)
     * writes no --out file (item 15) */
    cli_write_text(cli_tp("f.bal"), "1 1 1\n0 0 1 2\n0 0 0 0 0 0 1 0 0\n1 2 0\n");
    assert_int_equal(cli_runf("ba %s --out %s --quiet", cli_tp("f.bal"), cli_tp("solved.bal")), 1);
    assert_true(cli_output_has("not written"));
    assert_int_equal(access(cli_tp("solved.bal"), F_OK), -1);
    /* a good one writes it */
    cli_write_text(cli_tp("g.bal"), "1 1 1\n0 0 1 2\n0 0 0 0 0 0 1 0 0\n1 2 3\n");
    assert_int_equal(cli_runf("ba %s --out %s --quiet", cli_tp("g.bal"), cli_tp("solved.bal")), 0);
    assert_int_equal(access(cli_tp("solved.bal"), F_OK), 0);
}

static void test_lp_input(void **state)
{
    FILE *f;
    int i;
    (void)state;
    common_classes("lp", "--quiet");
    cli_write_text(cli_tp("bad.mps"), "NAME X\nROWS\n N obj\n L r1\nCOLUMNS\n x r1 abc\nENDATA\n");
    assert_int_equal(cli_runf("lp %s --quiet", cli_tp("bad.mps")), 2);
    assert_true(cli_output_has("bad.mps:6:"));
    /* 50 000 rows and columns (item 16: a dense 20 GB matrix): refused
     * before allocating, with the sizes; under the 1 GB limit */
    f = fopen(cli_tp("big.mps"), "w");
    assert_non_null(f);
    fputs("NAME BIG\nROWS\n N obj\n", f);
    for (i = 0; i < 50000; i++) fprintf(f, " L r%d\n", i);
    fputs("COLUMNS\n", f);
    for (i = 0; i < 50000; i++) fprintf(f, " c%d r%d 1\n", i, i);
    fputs("RHS\n rhs r0 1\nENDATA\n", f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(cli_runf("lp %s --quiet", cli_tp("big.mps")), 1);
    assert_true(cli_output_has("50000 rows x 50000 columns"));
    assert_true(cli_output_has("MVG_ENOMEM"));
}

static void test_usage(void **state)
{
    (void)state;
    assert_int_equal(cli_runf("synth --views -3"), 2);
    assert_int_equal(cli_runf("tables --bogus"), 2);
    assert_int_equal(cli_runf("eval onlyone"), 2);
    assert_int_equal(cli_runf("ba"), 2);
    assert_int_equal(cli_runf("lp"), 2);
    assert_int_equal(cli_runf("reconstruct"), 2);
}

static int cleanup(void **state)
{
    (void)state;
    (void)cli_remove_tmp();
    return 0;
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usage),
        cmocka_unit_test(test_reconstruct_input),
        cmocka_unit_test(test_eval_input),
        cmocka_unit_test(test_ba_input),
        cmocka_unit_test(test_lp_input),
    };
    (void)argc;
    if (cli_init(argv[0], "cli_input") != 0) return 1;
    if (!cli_built()) {
        printf("test_cli_input: %s not built: skipped\n", cli_bin);
        (void)cli_remove_tmp();
        return 0;
    }
    cli_prefix = ULIMIT MEM_LIMIT;
    return cmocka_run_group_tests_name("cli_input", tests, NULL, cleanup);
}

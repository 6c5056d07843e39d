/* tests/clitest.h - what the command-line suites share (test_cli.c,
 * test_cli_input.c, test_cli_out.c; test_readers.c uses the file writers):
 * where the built `mvg` program is, a private temporary folder, running the
 * program with printf-style arguments, and reading and writing the files it
 * leaves.  Header-only (static inline, so a suite that uses part of it gets
 * no unused-function warning); native only: it needs system() and mkdtemp,
 * so it is not in tests/support, whose objects every target links.
 *
 * Include after <cmocka.h> and "testutil.h", with _POSIX_C_SOURCE 200809L
 * defined before any header. */
#ifndef MVG_TESTS_CLITEST_H
#define MVG_TESTS_CLITEST_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>
#include <sys/wait.h>

/* the program, the folder, and where a run's output goes: out.txt gets
 * stdout (and stderr too unless cli_split_stderr), err.txt stderr */
static char cli_bin[1024], cli_tmp[256], cli_out_txt[320], cli_err_txt[320];
static int cli_split_stderr;
/* a shell prefix put before every run (e.g. a ulimit), "" by default */
static const char *cli_prefix = "";

/* BUILD/tests/NAME -> BUILD/tools/mvg; a fresh folder /tmp/mvg_TAG_XXXXXX.
 * Returns 0, or -1 when the folder cannot be made. */
static inline int cli_init(const char *argv0, const char *tag)
{
    char *slash;
    snprintf(cli_bin, sizeof cli_bin, "%s", argv0);
    slash = strrchr(cli_bin, '/');
    if (slash) snprintf(slash, sizeof cli_bin - (size_t)(slash - cli_bin), "/../tools/mvg");
    else snprintf(cli_bin, sizeof cli_bin, "../tools/mvg");
    snprintf(cli_tmp, sizeof cli_tmp, "/tmp/mvg_%s_XXXXXX", tag);
    if (!mkdtemp(cli_tmp)) return -1;
    snprintf(cli_out_txt, sizeof cli_out_txt, "%s/out.txt", cli_tmp);
    snprintf(cli_err_txt, sizeof cli_err_txt, "%s/err.txt", cli_tmp);
    return 0;
}

/* 1 when the program was built (the suites skip, saying so, without it) */
static inline int cli_built(void) { return access(cli_bin, X_OK) == 0; }

/* remove the folder; 0 on success */
static inline int cli_remove_tmp(void)
{
    static char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", cli_tmp);
    return system(cmd) == 0 ? 0 : -1;
}

/* Run "mvg ARGS" (printf-style), stdin from /dev/null; the exit status, or
 * -1 when the program did not exit normally. */
static inline int cli_runf(const char *fmt, ...)
{
    static char args[16384], cmd[20000];
    va_list ap;
    int rc;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    if (cli_split_stderr)
        snprintf(cmd, sizeof cmd, "(%s%s %s) > %s 2> %s < /dev/null", cli_prefix, cli_bin, args,
                 cli_out_txt, cli_err_txt);
    else
        snprintf(cmd, sizeof cmd, "(%s%s %s) > %s 2>&1 < /dev/null", cli_prefix, cli_bin, args,
                 cli_out_txt);
    rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* the whole file (static buffer, NUL-terminated; "" when absent) */
static inline const char *cli_slurp(const char *path)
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

/* 1 when the file contains s; else prints the file and returns 0 */
static inline int cli_file_has(const char *path, const char *s)
{
    const char *b = cli_slurp(path);
    if (!strstr(b, s)) { print_error("%s lacks '%s':\n%s\n", path, s, b); return 0; }
    return 1;
}

/* the last run's out.txt contains s */
static inline int cli_output_has(const char *s) { return cli_file_has(cli_out_txt, s); }

static inline int cli_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* cli_tmp/REL, in one of 8 rotating buffers (so a call may take several) */
static inline const char *cli_tp(const char *rel)
{
    static char p[8][600];
    static int k;
    k = (k + 1) % 8;
    snprintf(p[k], sizeof p[k], "%s/%s", cli_tmp, rel);
    return p[k];
}

/* write len bytes (text may hold NULs) */
static inline void cli_write_bytes(const char *path, const char *text, size_t len)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

static inline void cli_write_text(const char *path, const char *text)
{
    cli_write_bytes(path, text, strlen(text));
}

#endif

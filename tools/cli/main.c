/* tools/cli/main.c - the `mvg` program: subcommand dispatch and helpers. */
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <time.h>
#include <sys/stat.h>
#include "cli.h"

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_arena(mvg_arena *a, size_t bytes, void **buf)
{
    if (bytes == 0 || bytes == SIZE_MAX) {
        fprintf(stderr, "mvg: workspace size query failed\n");
        exit(CLI_USAGE);
    }
    *buf = malloc(bytes);
    if (!*buf) {
        fprintf(stderr, "mvg: cannot allocate %zu bytes of workspace\n", bytes);
        exit(CLI_FAILED);
    }
    mvg_arena_init(a, *buf, bytes);
}

int cli_int(const char *cmd, const char *opt, const char *s, long lo, long hi, int *out)
{
    char *end;
    long v;
    if (!s) { fprintf(stderr, "mvg %s: %s needs a value\n", cmd, opt); return 1; }
    errno = 0;
    v = strtol(s, &end, 10);
    if (errno || *end || end == s || v < lo || v > hi) {
        fprintf(stderr, "mvg %s: %s expects an integer in [%ld, %ld], got '%s'\n", cmd, opt, lo, hi, s);
        return 1;
    }
    *out = (int)v;
    return 0;
}

int cli_real(const char *cmd, const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end;
    double v;
    if (!s) { fprintf(stderr, "mvg %s: %s needs a value\n", cmd, opt); return 1; }
    errno = 0;
    v = strtod(s, &end);
    if (errno || *end || end == s || !(v >= lo && v <= hi)) {
        fprintf(stderr, "mvg %s: %s expects a number in [%g, %g], got '%s'\n", cmd, opt, lo, hi, s);
        return 1;
    }
    *out = v;
    return 0;
}

int cli_mkdir(const char *dir)
{
    char buf[CLI_PATH_MAX];
    size_t i, n = strlen(dir);
    if (n == 0 || n >= sizeof buf) return 1;
    memcpy(buf, dir, n + 1);
    for (i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == 0) {
            char c = buf[i];
            buf[i] = 0;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return 1;
            buf[i] = c;
        }
    }
    return 0;
}

int cli_path(char *buf, size_t len, const char *dir, const char *name)
{
    int n = snprintf(buf, len, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= len) {
        if (len) buf[0] = 0;
        return 1;
    }
    return 0;
}

void cli_silence_stdout(void)
{
    fflush(stdout);
    if (!freopen("/dev/null", "w", stdout)) fclose(stdout);
}

int cli_is_help(const char *s) { return strcmp(s, "-h") == 0 || strcmp(s, "--help") == 0; }

void cli_status_error(const char *cmd, const char *what, mvg_status st)
{
    fprintf(stderr, "mvg %s: %s: %s (%s)\n", cmd, what, mvg_strerror(st), mvg_status_name(st));
}

static void usage(FILE *f)
{
    fputs("usage: mvg <command> [options]\n"
          "       mvg help [COMMAND] | mvg --version\n"
          "\n"
          "Euclidean reconstruction from uncalibrated views (Hartley's method).\n"
          "\n"
          "commands:\n"
          "  reconstruct TRACKS   calibrate the camera and reconstruct the scene;\n"
          "                       gross mismatches are found and reported as outliers\n"
          "                       (--inlier-threshold PX, --no-robust)\n"
          "  synth                write a synthetic scene (tracks + ground truth;\n"
          "                       --mismatches F injects gross mismatches)\n"
          "  eval MODEL TRUTH     compare a model with the ground truth\n"
          "  ba PROBLEM.bal       bundle-adjust a BAL problem\n"
          "  lp FILE.mps          solve a linear program\n"
          "  tables               reproduce Hartley's Tables 1 and 2 and the house\n"
          "                       (--svg FILE: plot of Delta1 against sigma)\n"
          "\n"
          "'mvg help COMMAND' or 'mvg COMMAND --help' describes each; --version\n"
          "prints the version.  Exit status: 0 success, 1 the computation failed,\n"
          "2 unusable input or usage.\n", f);
}

typedef struct { const char *name; int (*fn)(int, char **); } cli_cmd;
static const cli_cmd cmds[] = {
    {"reconstruct", cmd_reconstruct}, {"synth", cmd_synth}, {"eval", cmd_eval},
    {"ba", cmd_ba}, {"lp", cmd_lp}, {"tables", cmd_tables},
};

static const cli_cmd *find_cmd(const char *name)
{
    size_t i;
    for (i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (strcmp(name, cmds[i].name) == 0) return &cmds[i];
    return NULL;
}

int main(int argc, char **argv)
{
    const cli_cmd *c;
    if (mvg_build_real_size() != sizeof(mvg_real)) {
        fprintf(stderr, "mvg: library and headers disagree on mvg_real\n");
        return CLI_USAGE;
    }
    if (argc < 2) { usage(stderr); return CLI_USAGE; }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
        printf("mvg %s (%s mvg_real)\n", mvg_version(NULL, NULL, NULL), mvg_version_real());
        return CLI_OK;
    }
    if (cli_is_help(argv[1]) || strcmp(argv[1], "help") == 0) {
        /* mvg help CMD: that command's own --help */
        if (strcmp(argv[1], "help") == 0 && argc >= 3) {
            char *sub[3];
            char help_opt[] = "--help";
            if (!(c = find_cmd(argv[2]))) {
                fprintf(stderr, "mvg help: unknown command '%s'\n", argv[2]);
                usage(stderr);
                return CLI_USAGE;
            }
            sub[0] = argv[2];
            sub[1] = help_opt;
            sub[2] = NULL;
            return c->fn(2, sub);
        }
        usage(stdout);
        return CLI_OK;
    }
    if ((c = find_cmd(argv[1]))) return c->fn(argc - 1, argv + 1);
    fprintf(stderr, "mvg: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return CLI_USAGE;
}

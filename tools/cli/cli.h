/* tools/cli/cli.h - shared helpers of the `mvg` command-line program. */
#ifndef MVG_CLI_H
#define MVG_CLI_H
#include <stdio.h>
#include "mvg.h"
#include "mvg/horn.h"
#include "mvg/synth.h"
#include "mvg/tracks.h"
#include "mvg/tracks_io.h"
#include "mvg/model_io.h"
#include "mvg/version.h"

/* exit statuses */
#define CLI_OK 0
#define CLI_FAILED 1   /* the computation failed                */
#define CLI_USAGE 2    /* unusable input or command-line usage   */

int cmd_reconstruct(int argc, char **argv);
int cmd_synth(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_ba(int argc, char **argv);
int cmd_lp(int argc, char **argv);
int cmd_tables(int argc, char **argv);

/* Monotonic clock in seconds (progress lines and timings). */
double cli_now(void);
/* An arena of `bytes` bytes over malloc'ed memory (exits 1 on failure). */
void cli_arena(mvg_arena *a, size_t bytes, void **buf);
/* Parse helpers; print "mvg CMD: bad value for OPT" and return nonzero. */
int cli_int(const char *cmd, const char *opt, const char *s, long lo, long hi, int *out);
int cli_real(const char *cmd, const char *opt, const char *s, double lo, double hi, double *out);
/* mkdir -p of one directory path; 0 on success (1 also for a path of
 * CLI_PATH_MAX characters or more). */
int cli_mkdir(const char *dir);
/* Longest path the program builds (buffers are this size). */
#define CLI_PATH_MAX 4096
/* "DIR/NAME" into buf[len]; 0 on success, 1 when it does not fit (buf
 * then holds ""). */
int cli_path(char *buf, size_t len, const char *dir, const char *name);
/* --quiet: stdout to /dev/null (errors still on stderr). */
void cli_silence_stdout(void);
/* 1 if argv[i] is -h or --help */
int cli_is_help(const char *s);
/* Print the status as "mvg CMD: what (MVG_...)" on stderr. */
void cli_status_error(const char *cmd, const char *what, mvg_status st);
#endif

/* tools/cli/cmd_lp.c - `mvg lp FILE.mps`: solve a linear program. */
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "mvg/lp.h"
#include "mvg/mps.h"

static void help(FILE *f)
{
    fputs("usage: mvg lp FILE.mps [--fixed] [--max-iterations N] [--quiet]\n"
          "\n"
          "Reads an MPS file (free format by default; --fixed for fixed columns),\n"
          "solves it with mvg's bounded revised simplex and prints\n"
          "  status: optimal|infeasible|unbounded|iteration-limit\n"
          "  objective: VALUE   (17 significant digits, objective constant included)\n"
          "and the iteration counts.  --max-iterations N: simplex iterations at most\n"
          "(default 0: automatic, 50 (rows + columns) + 1000).\n"
          "Progress goes to stderr whatever it is connected to: a line with the\n"
          "elapsed time at iterations 1000, 2000, 4000, ... (doubling, so a bounded\n"
          "number of lines) and when phase 2 starts; --quiet silences everything\n"
          "but errors (stdout and progress).\n"
          "Exit 0 when optimal, 1 otherwise, 2 for a malformed file.\n", f);
}

/* progress lines at iterations 1000, 2000, 4000, ... and at the first
 * phase-2 iteration: at most 24 lines */
typedef struct {
    double t0;
    int next;                /* next iteration that prints                   */
    int phase2_said;         /* the phase-2 line printed (once)              */
} lp_prog;

static int progress(void *user, const mvg_lp_progress *pr)
{
    lp_prog *p = (lp_prog *)user;
    int phase_change = pr->phase == 2 && !p->phase2_said;
    if (phase_change) p->phase2_said = 1;
    if (pr->iteration >= p->next || phase_change) {
        fprintf(stderr, "[%8.2f s] lp: iteration %d, phase %d, infeasibility %.3g\n", cli_now() - p->t0,
                pr->iteration, pr->phase, (double)pr->infeasibility);
        fflush(stderr);
        while (pr->iteration >= p->next && p->next <= 1073741823) p->next *= 2;
        if (pr->iteration >= p->next) p->next = 2147483647;
    }
    return 0;
}

int cmd_lp(int argc, char **argv)
{
    mvg_mps m;
    mvg_lp_options o;
    mvg_lp_report rep;
    mvg_arena ws;
    void *buf = NULL;
    mvg_real *x;
    char err[512];
    const char *file = NULL, *word;
    int i, fixed = 0, quiet = 0, maxit = 0;
    mvg_status st;
    double t0;
    lp_prog prog;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (cli_is_help(a)) { help(stdout); return CLI_OK; }
        else if (!strcmp(a, "--fixed")) fixed = 1;
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--max-iterations")) { if (cli_int("lp", a, i + 1 < argc ? argv[i + 1] : NULL, 1, 2147483647, &maxit)) return CLI_USAGE; i++; }
        else if (a[0] == '-' && a[1]) { fprintf(stderr, "mvg lp: unknown option '%s'\n", a); return CLI_USAGE; }
        else if (!file) file = a;
        else { fprintf(stderr, "mvg lp: one MPS file expected\n"); return CLI_USAGE; }
    }
    if (!file) { help(stderr); return CLI_USAGE; }
    if (quiet) cli_silence_stdout();
    st = mvg_mps_read(file, fixed ? MVG_MPS_FIXED : MVG_MPS_FREE, &m, err, sizeof err);
    if (st != MVG_OK) {
        /* unusable input (missing, unreadable, a directory, malformed): 2 */
        fprintf(stderr, "mvg lp: %s\n", err[0] ? err : file);
        return st == MVG_ENOMEM ? CLI_FAILED : CLI_USAGE;
    }
    mvg_lp_options_default(&o);
    o.max_iter = maxit;
    prog.t0 = cli_now();
    prog.next = 1000;
    prog.phase2_said = 0;
    if (!quiet) {
        o.progress = progress;
        o.user = &prog;
    }
    x = (mvg_real *)malloc(((size_t)m.lp.cols + 1) * sizeof *x);
    if (!x) { fprintf(stderr, "mvg lp: out of memory\n"); mvg_mps_free(&m); return CLI_FAILED; }
    cli_arena(&ws, mvg_lp_workspace(m.lp.rows, m.lp.cols), &buf);
    t0 = cli_now();
    st = mvg_lp_solve(&m.lp, &o, x, NULL, NULL, &rep, &ws);
    switch (st) {
    case MVG_OK: word = "optimal"; break;
    case MVG_EINFEASIBLE: word = "infeasible"; break;
    case MVG_EUNBOUNDED: word = "unbounded"; break;
    case MVG_ENOCONV: word = "iteration-limit"; break;
    default: word = mvg_status_name(st); break;
    }
    printf("problem: %s (%d rows, %d columns)\n", m.name, m.lp.rows, m.lp.cols);
    printf("status: %s\n", word);
    if (st == MVG_OK) printf("objective: %.17g\n", (double)rep.objective);
    if (st != MVG_EINVAL && st != MVG_ENOMEM)
        printf("iterations: %d (phase 1: %d, dual: %d, bound flips: %d)\ntime: %.3f s\n", rep.iterations,
               rep.phase1_iterations, rep.dual_iterations, rep.bound_flips, cli_now() - t0);
    else
        cli_status_error("lp", "cannot solve", st);
    free(x);
    free(buf);
    mvg_mps_free(&m);
    return st == MVG_OK ? CLI_OK : (st == MVG_EINVAL ? CLI_USAGE : CLI_FAILED);
}

/* tools/cli/cmd_ba.c - `mvg ba PROBLEM.bal`: bundle adjustment of a BAL
 * problem with the BAL camera model (tools/bal_model.h). */
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "mvg/ba.h"
#include "mvg/bal_io.h"
#include "bal_model.h"

static void help(FILE *f)
{
    fputs("usage: mvg ba PROBLEM.bal [--solver auto|dense|cholmod] [--max-iterations N]\n"
          "                        [--damping gain|hartley] [--lambda0 L]\n"
          "                        [--loss none|huber|cauchy]\n"
          "                        [--out SOLVED.bal] [--quiet]\n"
          "\n"
          "Bundle adjustment of a 'Bundle Adjustment in the Large' problem (camera:\n"
          "Rodrigues rotation, t, f, k1, k2; p = -P/P_z) by mvg's block-sparse\n"
          "Levenberg-Marquardt.  Prints initial_cost and final_cost with\n"
          "cost = 1/2 sum r^2 (Ceres's convention).  --out writes the solved\n"
          "problem back in BAL format (default: no file).  --solver cholmod needs a\n"
          "build with WITH_CHOLMOD=1; auto (default) is the library's MVG_BA_AUTO:\n"
          "CHOLMOD in such a build when the reduced camera system has more than\n"
          "600 unknowns (67 BAL cameras), else dense (docs/bench/ba.md: dense wins\n"
          "on Ladybug-49's 441, CHOLMOD from 100 cameras on).  --max-iterations N:\n"
          "accepted LM steps at most (default 100).  --damping: gain (default)\n"
          "moves lambda by the gain ratio (Nielsen's rule, as Ceres's trust region);\n"
          "hartley by /10 and x10 (Hartley's paper, the library's default).\n"
          "--lambda0: the starting damping (default 1e-4 with gain, as Ceres's\n"
          "trust region; 1e-3 with hartley, as the paper).  --loss: a robust loss\n"
          "of scale 1 px (default none: plain least squares).\n"
          "Progress goes to stderr, one line per iteration with the elapsed time,\n"
          "whatever stderr is connected to; --quiet silences everything but errors\n"
          "(stdout and progress).\n", f);
}

static double clk(void *u) { (void)u; return cli_now(); }

/* one line per iteration; user: the start time (cli_now) */
static int progress(void *user, const mvg_ba_iter *it)
{
    fprintf(stderr, "[%8.2f s] ba: iteration %3d  cost %.9g  lambda %.2g\n", cli_now() - *(const double *)user,
            it->iteration, (double)it->cost, (double)it->lambda);
    fflush(stderr);
    return 0;
}

/* The solver MVG_BA_AUTO takes, for the problem line.  The rule is ba.h's
 * alone; its size query says which one it took (the dense solver holds the
 * reduced matrix in the arena, CHOLMOD does not). */
static const char *auto_name(const mvg_ba_problem *pb, const mvg_ba_options *o, size_t need)
{
#ifdef MVG_WITH_CHOLMOD
    mvg_ba_options od = *o;
    od.solver = MVG_BA_DENSE;
    return mvg_ba_workspace(pb, &od) == need ? "dense" : "CHOLMOD";
#else
    (void)pb; (void)o; (void)need;
    return "dense";           /* ba.h: MVG_BA_DENSE always without CHOLMOD */
#endif
}

static int write_bal(const char *path, const mvg_bal *b, const mvg_real *x)
{
    FILE *f = fopen(path, "w");
    int i, j;
    if (!f) return 1;
    fprintf(f, "%d %d %d\n", b->n_cams, b->n_points, b->n_obs);
    for (i = 0; i < b->n_obs; i++)
        fprintf(f, "%d %d %.17g %.17g\n", b->obs[i].cam, b->obs[i].point, (double)b->obs[i].x[0],
                (double)b->obs[i].x[1]);
    for (i = 0; i < b->n_cams; i++)
        for (j = 0; j < 9; j++) fprintf(f, "%.17g\n", (double)x[9 * i + j]);
    for (i = 0; i < b->n_points; i++)
        for (j = 0; j < 3; j++) fprintf(f, "%.17g\n", (double)x[9 * b->n_cams + 3 * i + j]);
    return fclose(f) != 0;
}

int cmd_ba(int argc, char **argv)
{
    mvg_bal b;
    mvg_ba_problem pb;
    bal_rot *rot = NULL;
    mvg_ba_options o;
    mvg_ba_report rep;
    mvg_arena ws;
    void *buf = NULL;
    const char *file = NULL, *out = NULL;
    char err[512];
    int i, quiet = 0, maxit = 100, lambda_set = 0;
    mvg_status st;
    size_t need;
    double t0;
    mvg_ba_options_default(&o);
    o.solver = MVG_BA_AUTO;                  /* ba.h's rule by the problem's size */
    o.damping = MVG_BA_DAMP_GAIN_RATIO;      /* fewer solves on BAL (docs/bench/ba.md) */
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (cli_is_help(a)) { help(stdout); return CLI_OK; }
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else if (!strcmp(a, "--max-iterations")) { if (cli_int("ba", a, v, 0, 1000000, &maxit)) return CLI_USAGE; i++; }
        else if (!strcmp(a, "--solver") && v && (!strcmp(v, "dense") || !strcmp(v, "cholmod") ||
                                                  !strcmp(v, "auto"))) {
            o.solver = !strcmp(v, "auto") ? MVG_BA_AUTO : !strcmp(v, "cholmod") ? MVG_BA_CHOLMOD : MVG_BA_DENSE;
            i++;
        } else if (!strcmp(a, "--lambda0") && v && atof(v) > 0) {
            o.lambda0 = (mvg_real)atof(v); lambda_set = 1; i++;
        } else if (!strcmp(a, "--damping") && v && (!strcmp(v, "gain") || !strcmp(v, "hartley"))) {
            o.damping = strcmp(v, "gain") ? MVG_BA_DAMP_HARTLEY : MVG_BA_DAMP_GAIN_RATIO; i++;
        } else if (!strcmp(a, "--loss") && v && (!strcmp(v, "none") || !strcmp(v, "huber") || !strcmp(v, "cauchy"))) {
            o.loss = !strcmp(v, "none") ? MVG_BA_LOSS_NONE : !strcmp(v, "huber") ? MVG_BA_LOSS_HUBER : MVG_BA_LOSS_CAUCHY;
            o.loss_scale = 1; i++;
        } else if (!strcmp(a, "--out") && v) { out = v; i++; }
        else if (a[0] == '-' && a[1]) { fprintf(stderr, "mvg ba: bad option '%s'\n", a); help(stderr); return CLI_USAGE; }
        else if (!file) file = a;
        else { fprintf(stderr, "mvg ba: one BAL file expected\n"); return CLI_USAGE; }
    }
    if (!file) { help(stderr); return CLI_USAGE; }
    if (quiet) cli_silence_stdout();
    o.max_iter = maxit;
    /* the gain ratio starts where Ceres's trust region does (radius 1e4) */
    if (o.damping == MVG_BA_DAMP_GAIN_RATIO && !lambda_set) o.lambda0 = MVG_R(1e-4);
    o.clock = clk;
    t0 = cli_now();
    if (!quiet) {
        o.progress = progress;
        o.progress_user = &t0;
    }
    st = mvg_bal_read_msg(file, &b, err, sizeof err);
    if (st != MVG_OK) {
        /* unusable input (missing, unreadable, a directory, malformed) exits
         * 2 as the README says; only running out of memory is a failure */
        fprintf(stderr, "mvg ba: %s (%s)\n", err[0] ? err : file, mvg_status_name(st));
        return st == MVG_ENOMEM ? CLI_FAILED : CLI_USAGE;
    }
    memset(&pb, 0, sizeof pb);
    pb.n_cams = b.n_cams;
    pb.n_points = b.n_points;
    pb.cam_dim = BAL_CAM_DIM;
    pb.point_dim = BAL_POINT_DIM;
    pb.n_obs = b.n_obs;
    pb.obs = b.obs;
    /* the BAL model with its per-camera rotation cache (tools/bal_model.h:
     * the same bits as bal_ba_project, the trigonometry once per camera) */
    rot = (bal_rot *)calloc((size_t)(b.n_cams > 0 ? b.n_cams : 1), sizeof *rot);
    if (!rot) { fprintf(stderr, "mvg ba: out of memory\n"); mvg_bal_free(&b); return CLI_FAILED; }
    pb.project = bal_ba_project_cached;
    pb.user = rot;
    need = mvg_ba_workspace(&pb, &o);
    if (need == 0) { fprintf(stderr, "mvg ba: %s: problem rejected (invalid sizes or options)\n", file); free(rot); mvg_bal_free(&b); return CLI_USAGE; }
    cli_arena(&ws, need, &buf);
    printf("problem: %s: %d cameras, %d points, %d observations; %s solver%s, workspace %.1f MB\n",
           file, b.n_cams, b.n_points, b.n_obs,
           o.solver == MVG_BA_AUTO ? auto_name(&pb, &o, need) : o.solver == MVG_BA_CHOLMOD ? "CHOLMOD"
                                                                                        : "dense",
           o.solver == MVG_BA_AUTO ? " (auto)" : "", (double)need / 1e6);
    st = mvg_ba_solve(&pb, &o, b.x, &rep, &ws);
    if (st == MVG_EINVAL || st == MVG_ENOMEM || st == MVG_EUNSUPPORTED) {
        cli_status_error("ba", "cannot solve", st);
        free(buf);
        free(rot);
        mvg_bal_free(&b);
        return st == MVG_EINVAL ? CLI_USAGE : CLI_FAILED;
    }
    printf("initial_cost: %.17g\nfinal_cost: %.17g\n", (double)rep.initial_cost, (double)rep.final_cost);
    printf("termination: %s (%s)\niterations: %d (steps: %d accepted, %d rejected; linear solves %d)\n",
           mvg_ba_termination_name(rep.termination), mvg_status_name(st), rep.iterations,
           rep.iterations, rep.n_rejected, rep.n_linear_solves);
    printf("time: %.3f s (jacobian %.3f, schur %.3f, factor %.3f, back-substitution %.3f)\n", rep.time_total,
           rep.time_jacobian, rep.time_schur, rep.time_factor, rep.time_backsub);
    if (out && st != MVG_OK && st != MVG_ENOCONV) {
        /* a failed solve leaves b.x at the problem as read, or wherever the
         * solver stopped: nothing to write as "solved" */
        fprintf(stderr, "mvg ba: %s not written: the solve failed (%s)\n", out, mvg_status_name(st));
    } else if (out) {
        if (write_bal(out, &b, b.x)) { fprintf(stderr, "mvg ba: %s: cannot write\n", out); st = MVG_EIO; }
        else printf("wrote %s\n", out);
    }
    free(buf);
    free(rot);
    mvg_bal_free(&b);
    return (st == MVG_OK || st == MVG_ENOCONV) ? CLI_OK : CLI_FAILED;
}

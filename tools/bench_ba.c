/* tools/bench_ba.c - bundle adjustment on BAL problems (files, or every
 * *.txt in a folder): mvg (dense, CHOLMOD and CG reduced solvers, the
 * gain-ratio damping that `mvg ba` uses, and Hartley's factors on the
 * dense solver) vs Ceres (SPARSE_SCHUR, DENSE_SCHUR, ITERATIVE_SCHUR +
 * SCHUR_JACOBI), one thread, same start, same iteration cap and
 * tolerances.  Each run is a forked child, so that its peak RSS (above a
 * child that only reads the problem) is its memory.
 *
 *   build/bench/bench_ba [--max-iter N] PATH...      (make bench-ba)
 *
 * Times are process CPU seconds of the solve alone (reading the file and
 * building Ceres's Problem excluded; the latter is printed separately).
 * Above 500 cameras the dense solvers (mvg dense, Ceres DENSE_SCHUR) are
 * not run (a 4500+ square dense factorization per step), above 150 nor is
 * mvg dense with Hartley's damping.
 *
 * Last line: "BA vs Ceres: worst time ratio X, worst final-cost ratio Y":
 * `mvg ba`'s defaults (gain ratio from lambda0 1e-4; dense up to 600
 * reduced unknowns, CHOLMOD above, as --solver auto) against the faster
 * of Ceres SPARSE_SCHUR and DENSE_SCHUR (its final cost), the worst over
 * Ladybug-49, Trafalgar-21 and the synthetic 400-camera problem (names
 * problem-49-*, problem-21-*, synth-400-*); the lines before it give
 * the same for mvg CHOLMOD vs Ceres SPARSE_SCHUR over every problem, and
 * mvg CG vs Ceres ITERATIVE_SCHUR with the peak-memory ratio.
 *
 * The camera model is tools/bal_model.c on both sides; mvg calls it
 * through bal_ba_project_cached (the rotation and its derivative computed
 * once per camera and parameter value, the callback knowing the camera's
 * index), Ceres through a SizedCostFunction per residual, as Ceres's own
 * BAL example evaluates it. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include "mvg/ba.h"
#include "bench_ba.h"

enum { S_BASE, S_DENSE, S_DENSE_H, S_CHOLMOD, S_CG, S_CGJ, S_CERES_SPARSE, S_CERES_DENSE,
       S_CERES_ITER, S_N };
static const char *solver_name[S_N] = {
    "(baseline)", "mvg dense", "mvg dense Hartley", "mvg CHOLMOD", "mvg CG", "mvg CG stored J",
    "Ceres SPARSE_SCHUR", "Ceres DENSE_SCHUR", "Ceres ITER_SCHUR"
};

double bench_cpu_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* the mvg_ba_options.clock callback */
static double now(void *user)
{
    (void)user;
    return bench_cpu_seconds();
}

static int mvg_run(mvg_bal *b, mvg_ba_solver solver, int store_j, int hartley,
                   const bench_opts *bo, bench_result *r)
{
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    mvg_arena a;
    size_t need;
    void *buf;
    mvg_status st;
    memset(&pb, 0, sizeof pb);
    pb.n_cams = b->n_cams;
    pb.n_points = b->n_points;
    pb.cam_dim = BAL_CAM_DIM;
    pb.point_dim = BAL_POINT_DIM;
    pb.n_obs = b->n_obs;
    pb.obs = b->obs;
    /* the camera model with its rotation kept per camera (bal_model.h:
     * the same bits, the trigonometry once per camera and value) */
    pb.project = bal_ba_project_cached;
    pb.user = calloc((size_t)(b->n_cams > 0 ? b->n_cams : 1), sizeof(bal_rot));
    if (!pb.user) return 1;
    mvg_ba_options_default(&o);
    o.max_iter = bo->max_iter;
    o.ftol = bo->ftol;
    o.xtol = bo->xtol;
    o.gtol = bo->gtol;
    o.solver = solver;
    o.cg_tol = bo->cg_tol;
    o.cg_store_jacobian = store_j;
    if (!hartley) {                 /* mvg ba's defaults (tools/cli/cmd_ba.c) */
        o.damping = MVG_BA_DAMP_GAIN_RATIO;
        o.lambda0 = 1e-4;
    }
    o.clock = now;
    need = mvg_ba_workspace(&pb, &o);
    buf = malloc(need);
    if (!buf || mvg_arena_init(&a, buf, need) != MVG_OK) { free(buf); free(pb.user); return 1; }
    st = mvg_ba_solve(&pb, &o, b->x, &rep, &a);
    free(buf);
    free(pb.user);
    r->initial_cost = rep.initial_cost;
    r->final_cost = rep.final_cost;
    r->time = rep.time_total;
    r->iterations = rep.iterations;
    r->solves = rep.n_linear_solves;
    r->t_jac = rep.time_jacobian;
    r->t_cost = rep.time_cost;
    r->t_linear = rep.time_schur + rep.time_factor + rep.time_backsub;
    snprintf(r->term, sizeof r->term, "%s %s", mvg_status_name(st),
             mvg_ba_termination_name(rep.termination));
    return st == MVG_OK || st == MVG_ENOCONV ? 0 : 1;
}

/* One solver on one problem in a child process. */
static int run_child(const char *path, int solver, const bench_opts *bo, bench_result *r)
{
    int fd[2];
    pid_t pid;
    struct rusage ru;
    int wst;
    memset(r, 0, sizeof *r);
    if (pipe(fd) != 0) return 1;
    fflush(stdout);
    pid = fork();
    if (pid < 0) return 1;
    if (pid == 0) {
        mvg_bal b;
        bench_result cr;
        memset(&cr, 0, sizeof cr);
        close(fd[0]);
        if (mvg_bal_read(path, &b) != MVG_OK) _exit(2);
        switch (solver) {
        case S_DENSE: cr.status = mvg_run(&b, MVG_BA_DENSE, 0, 0, bo, &cr); break;
        case S_DENSE_H: cr.status = mvg_run(&b, MVG_BA_DENSE, 0, 1, bo, &cr); break;
        case S_CHOLMOD: cr.status = mvg_run(&b, MVG_BA_CHOLMOD, 0, 0, bo, &cr); break;
        case S_CG: cr.status = mvg_run(&b, MVG_BA_CG, 0, 0, bo, &cr); break;
        case S_CGJ: cr.status = mvg_run(&b, MVG_BA_CG, 1, 0, bo, &cr); break;
        case S_CERES_SPARSE: cr.status = bench_ceres_solve(&b, 1, bo, &cr); break;
        case S_CERES_DENSE: cr.status = bench_ceres_solve(&b, 0, bo, &cr); break;
        case S_CERES_ITER: cr.status = bench_ceres_solve(&b, 2, bo, &cr); break;
        default: break;
        }
        if (write(fd[1], &cr, sizeof cr) != (ssize_t)sizeof cr) _exit(3);
        _exit(0);
    }
    close(fd[1]);
    if (read(fd[0], r, sizeof *r) != (ssize_t)sizeof *r) r->status = -1;
    close(fd[0]);
    if (wait4(pid, &wst, 0, &ru) < 0 || !WIFEXITED(wst) || WEXITSTATUS(wst) != 0)
        r->status = -1;
    r->peak_kb = ru.ru_maxrss;
    return r->status;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Add PATH (a file, or every *.txt in a folder) to the list. */
static void add_path(const char *path, char **files, int *nf)
{
    DIR *d = opendir(path);
    struct dirent *e;
    int n0 = *nf;
    if (!d) {
        if (*nf < 256) files[(*nf)++] = strdup(path);
        return;
    }
    while ((e = readdir(d)) && *nf < 256) {
        size_t n = strlen(e->d_name);
        if (n > 4 && strcmp(e->d_name + n - 4, ".txt") == 0) {
            files[*nf] = (char *)malloc(strlen(path) + n + 2);
            sprintf(files[*nf], "%s/%s", path, e->d_name);
            (*nf)++;
        }
    }
    closedir(d);
    qsort(files + n0, (size_t)(*nf - n0), sizeof files[0], cmp_str);
}

/* 1 if the problem is one of the three of the summary line. */
static int in_summary(const char *file)
{
    const char *b = strrchr(file, '/') ? strrchr(file, '/') + 1 : file;
    return !strncmp(b, "problem-49-", 11) || !strncmp(b, "problem-21-", 11) ||
           !strncmp(b, "synth-400-", 10);
}

int main(int argc, char **argv)
{
    bench_opts bo;
    char *files[256];
    int nf = 0, i, s;
    double worst_t = 0, worst_c = 0, sp_t = 0, sp_c = 0, cg_t[2] = {0, 0}, cg_c[2] = {0, 0};
    double cg_m[2] = {0, 0};
    bo.max_iter = 50;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--max-iter") && i + 1 < argc) bo.max_iter = atoi(argv[++i]);
        else add_path(argv[i], files, &nf);
    }
    if (nf == 0) add_path("../shared/data/bal", files, &nf);
    bo.ftol = 1e-6;
    bo.xtol = 1e-8;
    bo.gtol = 1e-10;
    bo.cg_tol = 0.1;        /* Ceres's default eta for both inexact solvers */
    printf("BA benchmark: %d BAL problems; max %d iterations, ftol %g, xtol %g, "
           "gtol %g; CG relative residual (mvg cg_tol, Ceres eta) %g; one thread\n", nf,
           bo.max_iter, bo.ftol, bo.xtol, bo.gtol, bo.cg_tol);
    printf("mvg: block-sparse LM, gain-ratio damping from lambda 1e-4 (mvg ba's default) but "
           "'Hartley' (lambda 1e-3, x/÷10); Ceres: trust-region LM; iterations = successful "
           "steps; solves = linear systems solved\n");
    for (i = 0; i < nf; i++) {
        bench_result r[S_N];
        mvg_bal b;
        long base;
        int nc, ceres_best = -1;
        if (mvg_bal_read(files[i], &b) != MVG_OK) { printf("%s: unreadable\n", files[i]); continue; }
        nc = b.n_cams;
        printf("\n%s: %d cameras, %d points, %d observations\n", strrchr(files[i], '/') ?
               strrchr(files[i], '/') + 1 : files[i], b.n_cams, b.n_points, b.n_obs);
        mvg_bal_free(&b);
        printf("  %-19s %13s %13s %5s %6s %9s %9s %8s  %s\n", "solver", "initial cost",
               "final cost", "iter", "solves", "cpu s", "s/solve", "peak MB", "termination");
        fflush(stdout);
        for (s = 0; s < S_N; s++) {
            int skip = (nc > 500 && (s == S_DENSE || s == S_DENSE_H || s == S_CERES_DENSE)) ||
                       (nc > 150 && s == S_DENSE_H);
            if (skip) { memset(&r[s], 0, sizeof r[s]); r[s].status = -2; continue; }
            run_child(files[i], s, &bo, &r[s]);
        }
        base = r[S_BASE].peak_kb;
        for (s = 1; s < S_N; s++) {
            if (r[s].status == -2) { printf("  %-19s (not run at this size)\n", solver_name[s]); continue; }
            if (r[s].status < 0) { printf("  %-19s failed\n", solver_name[s]); continue; }
            printf("  %-19s %13.6e %13.6e %5d %6d %9.4f %9.5f %8.1f  %s\n", solver_name[s],
                   r[s].initial_cost, r[s].final_cost, r[s].iterations, r[s].solves, r[s].time,
                   r[s].time / (r[s].solves > 0 ? r[s].solves : 1),
                   (double)(r[s].peak_kb - base) / 1024.0, r[s].term);
            if (s >= S_CERES_SPARSE)
                printf("  %-19s (Problem construction %.4f s, not counted)\n", "", r[s].build_time);
        }
        if (r[S_CERES_SPARSE].status >= 0) ceres_best = S_CERES_SPARSE;
        if (r[S_CERES_DENSE].status >= 0 &&
            (ceres_best < 0 || r[S_CERES_DENSE].time < r[ceres_best].time))
            ceres_best = S_CERES_DENSE;
        for (s = 0; s < 4; s++) {
            /* s == 0: mvg ba's default solver, the rule of MVG_BA_AUTO
             * (CHOLMOD above MVG_BA_AUTO_DENSE_MAX reduced unknowns) */
            int m = s == 3 ? S_CGJ : s == 2 ? S_CG
                  : s || nc * 9 > MVG_BA_AUTO_DENSE_MAX ? S_CHOLMOD : S_DENSE;
            int c = s >= 2 ? S_CERES_ITER : s ? S_CERES_SPARSE : ceres_best;
            double tr, cr;
            if (c < 0 || r[m].status < 0 || r[c].status < 0) continue;
            tr = r[m].time / r[c].time;
            cr = r[m].final_cost / r[c].final_cost;
            printf("  %s / %s: time ratio %.3f, final-cost ratio %.6f, peak-memory ratio %.3f\n",
                   solver_name[m], solver_name[c], tr, cr,
                   (double)(r[m].peak_kb - base) / (double)(r[c].peak_kb - base));
            if (s >= 2) {          /* the CG pairs: their own summaries */
                double mr = (double)(r[m].peak_kb - base) / (double)(r[c].peak_kb - base);
                if (tr > cg_t[s - 2]) cg_t[s - 2] = tr;
                if (cr > cg_c[s - 2]) cg_c[s - 2] = cr;
                if (mr > cg_m[s - 2]) cg_m[s - 2] = mr;
            } else if (s == 1) {
                if (tr > sp_t) sp_t = tr;
                if (cr > sp_c) sp_c = cr;
            } else if (in_summary(files[i])) {
                if (tr > worst_t) worst_t = tr;
                if (cr > worst_c) worst_c = cr;
            }
        }
        fflush(stdout);
        free(files[i]);
    }
    for (s = 0; s < 2; s++)
        printf("%s%s / Ceres ITERATIVE_SCHUR: worst time ratio %.3f, worst final-cost ratio %.6f, "
               "worst peak-memory ratio %.3f\n", s ? "" : "\n", solver_name[S_CG + s], cg_t[s],
               cg_c[s], cg_m[s]);
    printf("mvg CHOLMOD / Ceres SPARSE_SCHUR (every problem): worst time ratio %.3f, worst "
           "final-cost ratio %.6f\n", sp_t, sp_c);
    printf("BA vs Ceres: worst time ratio %.3f, worst final-cost ratio %.6f\n", worst_t, worst_c);
    return 0;
}

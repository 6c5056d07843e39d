/* tools/bench_ba.h - shared between tools/bench_ba.c and its Ceres driver. */
#ifndef MVG_TOOLS_BENCH_BA_H
#define MVG_TOOLS_BENCH_BA_H
#include "mvg/bal_io.h"
#include "bal_model.h"
#ifdef __cplusplus
extern "C" {
#endif

typedef struct bench_opts {
    int max_iter;
    double ftol, xtol, gtol;
    double cg_tol;          /* mvg MVG_BA_CG cg_tol = Ceres eta        */
} bench_opts;

typedef struct bench_result {
    double initial_cost, final_cost;
    double time;            /* solve, seconds                          */
    double build_time;      /* Ceres: Problem construction             */
    double t_jac, t_cost, t_linear;
    int iterations;         /* accepted steps                          */
    int solves;             /* linear solves (accepted + rejected)     */
    long peak_kb;           /* peak RSS of the solve above a baseline  */
    int status;
    char term[64];
} bench_result;

/* Process CPU time in seconds (CLOCK_PROCESS_CPUTIME_ID): the solvers run
 * on one thread, and CPU time is not inflated by other load on the
 * machine the way wall time is. */
double bench_cpu_seconds(void);

/* Ceres on b (x updated): kind 0 DENSE_SCHUR, 1 SPARSE_SCHUR, 2
 * ITERATIVE_SCHUR with the SCHUR_JACOBI preconditioner (eta = cg_tol). */
int bench_ceres_solve(mvg_bal *b, int kind, const bench_opts *bo, bench_result *res);

#ifdef __cplusplus
}
#endif
#endif

/* tools/bench_lm.c - the NIST StRD nonlinear regression suite with
 * mvg_lm_solve: digits matched (LRE of the worst parameter), iterations,
 * evaluations and time per problem and start.  Usage:
 *   bench_lm [nist-dir] [ceres-results-file]
 * With a results file from tools/bench_lm_ceres (lines "name start lre
 * iterations time_us"), the Ceres figures are printed beside ours. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "mvg/lm.h"
#include "mvg/nist.h"

#define MAX_ARENA (1u << 20)

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e6 + (double)t.tv_nsec * 1e-3;
}

typedef struct ceres_row { char name[16]; int start; double lre; int iters; double us; } ceres_row;

static int load_ceres(const char *path, ceres_row *rows, int cap)
{
    FILE *f = fopen(path, "r");
    int n = 0;
    if (!f) return -1;
    while (n < cap && fscanf(f, "%15s %d %lf %d %lf", rows[n].name, &rows[n].start,
                             &rows[n].lre, &rows[n].iters, &rows[n].us) == 5)
        n++;
    fclose(f);
    return n;
}

static const ceres_row *find_ceres(const ceres_row *rows, int n, const char *name, int start)
{
    int i;
    for (i = 0; i < n; i++)
        if (rows[i].start == start && strcmp(rows[i].name, name) == 0) return &rows[i];
    return NULL;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "../shared/data/nist-strd";
    static unsigned char buf[MAX_ARENA];
    static ceres_row crow[2 * MVG_NIST_COUNT];
    int nc = argc > 2 ? load_ceres(argv[2], crow, 2 * MVG_NIST_COUNT) : -1;
    int good = 0, solved = 0, cgood = 0, csolved = 0, i, k;
    mvg_arena a;
    mvg_lm_options o;

    if (argc > 2 && nc < 0) fprintf(stderr, "bench_lm: cannot read %s\n", argv[2]);
    mvg_arena_init(&a, buf, sizeof buf);
    mvg_lm_options_default(&o);
    o.max_iter = 1000;
    if (getenv("NR")) o.nonfinite_retry = 1;
    if (getenv("FTOL")) o.ftol = (mvg_real)atof(getenv("FTOL"));
    if (getenv("XTOL")) o.xtol = (mvg_real)atof(getenv("XTOL"));
    if (getenv("MAXIT")) o.max_iter = atoi(getenv("MAXIT"));
    printf("# mvg_lm_solve, analytic Jacobians, defaults except max_iter = %d (double)\n", o.max_iter);
    printf("%-9s %-7s st %6s %5s %5s %5s %9s %-26s", "problem", "level", "LRE", "iter", "fev", "jev",
           "time_us", "termination");
    if (nc >= 0) printf(" | %6s %5s %9s", "ceres", "iter", "time_us");
    printf("\n");
    for (i = 0; i < MVG_NIST_COUNT; i++) {
        mvg_nist_problem p;
        int ok_any = 0, cok_any = 0;
        if (mvg_nist_load(dir, mvg_nist_name(i), &p) != MVG_OK) {
            fprintf(stderr, "bench_lm: cannot load %s from %s\n", mvg_nist_name(i), dir);
            return 1;
        }
        for (k = 0; k < 2; k++) {
            mvg_lm_problem lp;
            mvg_lm_report r;
            mvg_real b[MVG_NIST_MAX_PARAMS];
            mvg_status st;
            double t0, us, lre;
            int j, reps = 0;
            mvg_nist_lm_problem(&p, &lp);
            t0 = now_us();
            do {                          /* repeat short runs for a stable time */
                for (j = 0; j < p.n_params; j++) b[j] = (mvg_real)p.start[k][j];
                st = mvg_lm_solve(&lp, &o, b, &r, &a);
                reps++;
            } while (now_us() - t0 < 2e4 && reps < 1000);
            us = (now_us() - t0) / reps;
            lre = st == MVG_OK || st == MVG_ENOCONV ? mvg_nist_min_lre(&p, b) : 0;
            if (lre >= 6) { good++; ok_any = 1; }
            printf("%-9s %-7s %d  %6.1f %5d %5d %5d %9.1f %-26s", p.name, p.difficulty, k + 1, lre,
                   r.iterations, r.n_fev, r.n_jev, us, mvg_lm_termination_name(r.termination));
            if (nc >= 0) {
                const ceres_row *c = find_ceres(crow, nc, p.name, k + 1);
                if (c) {
                    printf(" | %6.1f %5d %9.1f", c->lre, c->iters, c->us);
                    if (c->lre >= 6) { cgood++; cok_any = 1; }
                } else {
                    printf(" | %6s", "-");
                }
            }
            printf("\n");
        }
        solved += ok_any;
        csolved += cok_any;
        mvg_nist_free(&p);
    }
    if (nc >= 0)
        printf("Ceres:     %d/%d starts with >= 6 digits; %d/%d problems solved from at least one start\n",
               cgood, 2 * MVG_NIST_COUNT, csolved, MVG_NIST_COUNT);
    printf("NIST StRD: %d/%d starts with >= 6 digits; %d/%d problems solved from at least one start%s\n",
           good, 2 * MVG_NIST_COUNT, solved, MVG_NIST_COUNT,
           nc >= 0 ? "" : " (Ceres column: run `make bench`)");
    return 0;
}

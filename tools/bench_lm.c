/* tools/bench_lm.c - the NIST StRD nonlinear regression suite with
 * mvg_lm_solve: digits matched (LRE of the worst parameter against the
 * certified value), iterations, evaluations and time per problem and
 * start, then totals for the other damping / differencing options.
 *
 *   bench_lm [nist-dir [ceres-results]]
 *
 * ceres-results is the output of tools/bench_lm_ceres (lines "name start
 * lre iterations time_us"); its figures are printed beside ours.  `make
 * bench` builds both and runs them. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "mvg/lm.h"
#include "mvg/nist.h"

#define ARENA_BYTES (1u << 20)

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

typedef struct suite { mvg_nist_problem p[MVG_NIST_COUNT]; } suite;
typedef struct tally { int good, solved; long iters; } tally;

/* Run every problem from both starts; print a row each when rows != 0. */
static tally run_suite(suite *s, const mvg_lm_options *o, int analytic, int rows,
                       const ceres_row *crow, int nc, mvg_arena *a)
{
    tally t = {0, 0, 0};
    int i, k, j;
    for (i = 0; i < MVG_NIST_COUNT; i++) {
        const mvg_nist_problem *p = &s->p[i];
        int any = 0;
        for (k = 0; k < 2; k++) {
            mvg_lm_problem lp;
            mvg_lm_report r;
            mvg_real b[MVG_NIST_MAX_PARAMS];
            mvg_status st;
            double t0, us, lre;
            int reps = 0;
            mvg_nist_lm_problem(p, &lp);
            if (!analytic) lp.jac = NULL;
            t0 = now_us();
            do {                      /* repeat short runs for a stable time */
                for (j = 0; j < p->n_params; j++) b[j] = (mvg_real)p->start[k][j];
                st = mvg_lm_solve(&lp, o, b, &r, a);
                reps++;
            } while (rows && now_us() - t0 < 2e4 && reps < 1000);
            us = (now_us() - t0) / reps;
            t.iters += r.iterations;
            lre = st == MVG_OK ? mvg_nist_min_lre(p, b) : 0;
            if (lre >= 6) {
                t.good++;
                any = 1;
            }
            if (!rows) continue;
            printf("%-9s %-7s %d  %5.1f %5d %5d %9.1f  %-34s", p->name, p->difficulty, k + 1, lre,
                   r.iterations, r.n_fev, us, mvg_lm_termination_name(r.termination));
            if (nc >= 0) {
                const ceres_row *c = find_ceres(crow, nc, p->name, k + 1);
                if (c) printf(" | %5.1f %5d %9.1f", c->lre, c->iters, c->us);
                else printf(" | %5s", "-");
            }
            printf("\n");
        }
        t.solved += any;
    }
    return t;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "../shared/data/nist-strd";
    static unsigned char buf[ARENA_BYTES];
    static ceres_row crow[2 * MVG_NIST_COUNT];
    static suite s;
    static const struct { const char *what; mvg_lm_damping damp; int analytic; mvg_lm_diff diff; } var[] = {
        {"Levenberg lambda I, analytic J", MVG_LM_LEVENBERG, 1, MVG_LM_DIFF_FORWARD},
        {"Marquardt, running-max diagonal (More)", MVG_LM_MARQUARDT_MAX, 1, MVG_LM_DIFF_FORWARD},
        {"Marquardt, forward differences (4.3)", MVG_LM_MARQUARDT, 0, MVG_LM_DIFF_FORWARD},
        {"Marquardt, central differences", MVG_LM_MARQUARDT, 0, MVG_LM_DIFF_CENTRAL},
    };
    int nc = argc > 2 ? load_ceres(argv[2], crow, 2 * MVG_NIST_COUNT) : -1;
    int i, cgood = 0, csolved = 0;
    mvg_arena a;
    mvg_lm_options o, od;
    tally t, tv;

    if (argc > 2 && nc < 0) fprintf(stderr, "bench_lm: cannot read %s\n", argv[2]);
    for (i = 0; i < MVG_NIST_COUNT; i++)
        if (mvg_nist_load(dir, mvg_nist_name(i), &s.p[i]) != MVG_OK) {
            fprintf(stderr, "bench_lm: cannot load %s from %s\n", mvg_nist_name(i), dir);
            return 1;
        }
    mvg_arena_init(&a, buf, sizeof buf);
    /* to working precision, as tests/test_nist.c */
    mvg_lm_options_default(&o);
    o.xtol = o.ftol = o.gtol = 0;
    o.max_iter = 10000;
    o.nonfinite_retry = 1;
    printf("# mvg_lm_solve (%s): Marquardt damping (Hartley 4.2), analytic Jacobians, tolerances 0,\n"
           "# max_iter %d, nonfinite_retry 1.  LRE = digits of the worst parameter; time per solve.\n",
           sizeof(mvg_real) == sizeof(double) ? "double" : "float", o.max_iter);
    printf("%-9s %-7s st %5s %5s %5s %9s  %-34s", "problem", "level", "LRE", "iter", "fev", "time_us",
           "termination");
    if (nc >= 0) printf(" | %5s %5s %9s", "ceres", "iter", "time_us");
    printf("\n");
    t = run_suite(&s, &o, 1, 1, crow, nc, &a);
    printf("main configuration: %ld iterations over the 54 starts\n\n", t.iters);
    for (i = 0; i < (int)(sizeof var / sizeof var[0]); i++) {
        mvg_lm_options ov = o;
        ov.damping = var[i].damp;
        ov.diff = var[i].diff;
        tv = run_suite(&s, &ov, var[i].analytic, 0, crow, nc, &a);
        printf("variant %-40s %2d/%d starts >= 6 digits; %2d/%d problems\n", var[i].what, tv.good,
               2 * MVG_NIST_COUNT, tv.solved, MVG_NIST_COUNT);
    }
    for (i = 0; i < 2; i++) {   /* mvg/lm.h steps 7 (and 8) on the main configuration */
        mvg_lm_options ov = o;
        double t0 = now_us();
        ov.accel = 1;
        ov.restart = i;
        tv = run_suite(&s, &ov, 1, 0, crow, nc, &a);
        printf("variant %-40s %2d/%d starts >= 6 digits; %2d/%d problems; %ld iterations, %.0f ms\n",
               i ? "geodesic acceleration + restart rule" : "Marquardt + geodesic acceleration",
               tv.good, 2 * MVG_NIST_COUNT, tv.solved, MVG_NIST_COUNT, tv.iters,
               (now_us() - t0) / 1000);
    }
    mvg_lm_options_default(&od);
    od.max_iter = 10000;
    od.nonfinite_retry = 1;
    tv = run_suite(&s, &od, 1, 0, crow, nc, &a);
    printf("variant %-40s %2d/%d starts >= 6 digits; %2d/%d problems\n",
           "default tolerances, analytic J", tv.good, 2 * MVG_NIST_COUNT, tv.solved, MVG_NIST_COUNT);
    for (i = 0; i < MVG_NIST_COUNT; i++) {
        int k, any = 0;
        for (k = 1; k <= 2; k++) {
            const ceres_row *c = nc >= 0 ? find_ceres(crow, nc, s.p[i].name, k) : NULL;
            if (c && c->lre >= 6) {
                cgood++;
                any = 1;
            }
        }
        csolved += any;
        mvg_nist_free(&s.p[i]);
    }
    if (nc >= 0)
        printf("NIST StRD: %d/%d starts with >= 6 digits; %d/%d problems solved from at least one start"
               "  | Ceres LM (DENSE_QR): %d/%d; %d/%d\n", t.good, 2 * MVG_NIST_COUNT, t.solved,
               MVG_NIST_COUNT, cgood, 2 * MVG_NIST_COUNT, csolved, MVG_NIST_COUNT);
    else
        printf("NIST StRD: %d/%d starts with >= 6 digits; %d/%d problems solved from at least one start"
               "  | Ceres: not run (make bench)\n", t.good, 2 * MVG_NIST_COUNT, t.solved, MVG_NIST_COUNT);
    return 0;
}

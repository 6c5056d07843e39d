/* tools/bench_lp_margin.c - mvg_lp_margin against mvg_lp_solve on the
 * cheiral LPs of Hartley §9 (eqs. (7), (8)) in the form stage 2 solves:
 * maximise delta subject to a_r . pi >= delta, |pi_k| <= 1, delta <= 1,
 * pi in R^4, for synthetic projective reconstructions (Table 2 scenes of
 * mvg_synth_generate, distorted by a random 4x4 H).  Prints, for each size
 * and each sign of det A', the optimum of both solvers, their iterations,
 * arena bytes and the solve time (minimum over repetitions).
 *
 *   make bench-lp-margin      (also part of `make bench`)
 */
#define _POSIX_C_SOURCE 200112L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "mvg/lp.h"
#include "mvg/lp_margin.h"
#include "mvg/lu.h"
#include "mvg/mat3.h"
#include "mvg/synth.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    return p;
}

/* rows (np + nv) x 4: points H (X_j, 1), cameras' centres (-adj(A) p,
 * det A) of M_i = K (R_i | t_i) H^-1 times sgn, each of unit norm */
static void cheiral_rows(int nv, int np, int sgn, unsigned seed, mvg_real *A)
{
    mvg_synth_options o;
    mvg_synth_scene s;
    mvg_rng rng;
    mvg_real H[16], Hi[16];
    static unsigned char wsbuf[1 << 14];
    mvg_arena ws;
    int i, j, k, r;
    mvg_synth_options_table2(&o);
    o.n_views = nv;
    o.n_points = np;
    mvg_rng_seed(&rng, seed);
    memset(&s, 0, sizeof s);
    s.R = xmalloc(sizeof(mvg_real) * 9 * (size_t)nv);
    s.t = xmalloc(sizeof(mvg_real) * 3 * (size_t)nv);
    s.X = xmalloc(sizeof(mvg_real) * 3 * (size_t)np);
    s.obs = xmalloc(sizeof(mvg_obs) * (size_t)nv * (size_t)np);
    if (mvg_synth_generate(&o, &rng, &s) != MVG_OK) {
        fprintf(stderr, "synth failed\n");
        exit(1);
    }
    mvg_arena_init(&ws, wsbuf, sizeof wsbuf);
    do {
        for (k = 0; k < 16; k++) H[k] = mvg_rng_gauss(&rng) + (k % 5 == 0 ? 2 : 0);
    } while (mvg_lu_inverse(4, H, 4, Hi, 4, &ws) != MVG_OK);
    for (j = 0; j < np; j++) {
        mvg_real X4[4] = {s.X[3 * j], s.X[3 * j + 1], s.X[3 * j + 2], 1}, nn = 0;
        for (i = 0; i < 4; i++) {
            A[4 * j + i] = 0;
            for (k = 0; k < 4; k++) A[4 * j + i] += H[4 * i + k] * X4[k];
            nn += A[4 * j + i] * A[4 * j + i];
        }
        for (i = 0; i < 4; i++) A[4 * j + i] /= (mvg_real)sqrt((double)nn);
    }
    for (i = 0; i < nv; i++) {
        mvg_real P[12], M[12], Am[9], adj[9], C[4], nn = 0, *row = A + 4 * (np + i);
        for (r = 0; r < 3; r++) {
            for (k = 0; k < 3; k++) {
                mvg_real v = 0;
                int q;
                for (q = 0; q < 3; q++) v += s.K[3 * r + q] * s.R[9 * i + 3 * q + k];
                P[4 * r + k] = v;
            }
            P[4 * r + 3] = s.K[3 * r] * s.t[3 * i] + s.K[3 * r + 1] * s.t[3 * i + 1] +
                           s.K[3 * r + 2] * s.t[3 * i + 2];
        }
        for (r = 0; r < 3; r++)
            for (k = 0; k < 4; k++) {
                int q;
                M[4 * r + k] = 0;
                for (q = 0; q < 4; q++) M[4 * r + k] += P[4 * r + q] * Hi[4 * q + k];
            }
        for (r = 0; r < 3; r++)
            for (k = 0; k < 3; k++) Am[3 * r + k] = M[4 * r + k];
        mvg_adj3(Am, adj);
        for (r = 0; r < 3; r++)
            C[r] = -(adj[3 * r] * M[3] + adj[3 * r + 1] * M[7] + adj[3 * r + 2] * M[11]);
        C[3] = mvg_det3(Am);
        for (k = 0; k < 4; k++) nn += C[k] * C[k];
        for (k = 0; k < 4; k++) row[k] = (mvg_real)sgn * C[k] / (mvg_real)sqrt((double)nn);
    }
    free(s.R);
    free(s.t);
    free(s.X);
    free(s.obs);
}

typedef struct result {
    mvg_status st;
    double delta, ms;
    int iters;
    size_t bytes;
} result;

static result run_margin(int n, const mvg_real *A)
{
    result res;
    mvg_lp_margin_report rep;
    mvg_real pi[4], dl;
    mvg_arena ws;
    void *buf;
    double best = 1e30, t0;
    int reps = 0;
    res.bytes = mvg_lp_margin_workspace(n, 4);
    buf = xmalloc(res.bytes);
    do {
        mvg_arena_init(&ws, buf, res.bytes);
        t0 = now();
        res.st = mvg_lp_margin(n, 4, A, 4, NULL, pi, &dl, &rep, &ws);
        t0 = now() - t0;
        if (t0 < best) best = t0;
    } while (++reps < 3 || (reps < 2000 && best * reps < 0.2));
    free(buf);
    res.delta = (double)dl;
    res.iters = rep.iterations;
    res.ms = 1e3 * best;
    return res;
}

static result run_general(int n, const mvg_real *A)
{
    result res;
    mvg_lp_problem p;
    mvg_lp_report rep;
    mvg_real c[5] = {0, 0, 0, 0, 1}, clo[5] = {-1, -1, -1, -1, -MVG_LP_INF};
    mvg_real cup[5] = {1, 1, 1, 1, 1}, x[5];
    mvg_real *G = xmalloc(sizeof(mvg_real) * 5 * (size_t)n), *lo = xmalloc(sizeof(mvg_real) * (size_t)n),
             *up = xmalloc(sizeof(mvg_real) * (size_t)n);
    mvg_arena ws;
    void *buf;
    double best = 1e30, t0;
    int reps = 0, r, k;
    for (r = 0; r < n; r++) {
        for (k = 0; k < 4; k++) G[5 * r + k] = A[4 * r + k];
        G[5 * r + 4] = -1;
        lo[r] = 0;
        up[r] = MVG_LP_INF;
    }
    memset(&p, 0, sizeof p);
    p.rows = n;
    p.cols = 5;
    p.A = G;
    p.lda = 5;
    p.c = c;
    p.row_lo = lo;
    p.row_up = up;
    p.col_lo = clo;
    p.col_up = cup;
    p.maximize = 1;
    res.bytes = mvg_lp_workspace(n, 5);
    buf = xmalloc(res.bytes);
    do {
        mvg_arena_init(&ws, buf, res.bytes);
        t0 = now();
        res.st = mvg_lp_solve(&p, NULL, x, NULL, NULL, &rep, &ws);
        t0 = now() - t0;
        if (t0 < best) best = t0;
    } while (++reps < 3 || (reps < 2000 && best * reps < 0.2));
    free(buf);
    free(G);
    free(lo);
    free(up);
    res.delta = (double)x[4];
    res.iters = rep.iterations;
    res.ms = 1e3 * best;
    return res;
}

int main(void)
{
    static const int sizes[][2] = {{15, 50}, {30, 200}, {15, 5000}};
    size_t z;
    printf("%-11s %4s  %-10s %5s %9s %8s %11s   %-10s %5s %9s %8s %11s\n", "scene", "sign",
           "margin", "iter", "bytes", "ms", "delta", "lp_solve", "iter", "bytes", "ms", "delta");
    for (z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
        int nv = sizes[z][0], np = sizes[z][1], n = nv + np, sgn;
        mvg_real *A = xmalloc(sizeof(mvg_real) * 4 * (size_t)n);
        for (sgn = 1; sgn >= -1; sgn -= 2) {
            result a, b;
            char name[32];
            cheiral_rows(nv, np, sgn, 2002u, A);
            a = run_margin(n, A);
            b = run_general(n, A);
            snprintf(name, sizeof name, "%dx%d", nv, np);
            printf("%-11s %4s  %-10s %5d %9zu %8.4f %11.8f   %-10s %5d %9zu %8.4f %11.8f\n", name,
                   sgn > 0 ? "+" : "-", mvg_status_name(a.st), a.iters, a.bytes, a.ms, a.delta,
                   mvg_status_name(b.st), b.iters, b.bytes, b.ms, b.delta);
            if (a.st != MVG_OK || b.st != MVG_OK || fabs(a.delta - b.delta) > 1e-6) {
                fprintf(stderr, "optima differ\n");
                return 1;
            }
        }
        free(A);
    }
    return 0;
}

/* tools/bench_linalg_packed.c - the packed-rows Cholesky at each n: the
 * plain row algorithm (one dot product at a time, the unblocked path
 * before session 8, late; written out here) against the library's
 * mvg_chol_packed_factor_work (include/mvg/chol.h: the register-blocked
 * row algorithm below MVG_CHOL_PACKED_BLOCK_MIN, the blocked factorization
 * from it, AVX2 copy where the CPU has it).  The tool uses the public API
 * only (tools/check_layers.sh); to place the threshold, rebuild the
 * library with -DMVG_CHOL_PACKED_BLOCK_MIN=... and run it again.
 * Jacobi-scaled, A = diagonally dominant random (as bench_linalg), GFLOP/s
 * at n^3 / 3; for each n the two are timed in alternation, 15 rounds, best
 * of each; each measurement repeats the factorization until >= 2 ms; the
 * last column is the largest |L_plain - L_library| over the entries.
 *
 *   make bench-linalg-packed        (double build)
 *   build/double/tools/bench_linalg_packed [n ...]
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "mvg/chol.h"
#include "mvg/core.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

enum { PLAIN, LIBRARY, NPATH };

/* the plain row algorithm, Jacobi-scaled as the library's: s_i = a_ii^-1/2,
 * then L row by row, each entry its terms subtracted in increasing k; a
 * pivot <= n eps fails */
static int plain_factor(int n, mvg_real *R, mvg_real *s)
{
    int i, j, k;
    mvg_real tol = (mvg_real)n * MVG_EPS;
    for (i = 0; i < n; i++) {
        mvg_real d = R[(size_t)i * (i + 1) / 2 + i];
        if (!(d > 0)) return 0;
        s[i] = 1 / sqrt(d);
    }
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) R[(size_t)i * (i + 1) / 2 + j] *= s[i] * s[j];
    for (i = 0; i < n; i++) {
        mvg_real *Ri = R + (size_t)i * (i + 1) / 2;
        for (j = 0; j <= i; j++) {
            const mvg_real *Rj = R + (size_t)j * (j + 1) / 2;
            mvg_real a = Ri[j];
            for (k = 0; k < j; k++) a -= Ri[k] * Rj[k];
            if (j < i) Ri[j] = a / Rj[j];
            else {
                if (!(a > tol)) return 0;
                Ri[i] = sqrt(a);
            }
        }
    }
    return 1;
}

/* One factorization of R (n, packed) by path p, scaled. */
static int run_path(int p, int n, mvg_real *R, mvg_real *s, mvg_real *W)
{
    if (p == LIBRARY) return mvg_chol_packed_factor_work(n, R, s, W) == MVG_OK;
    return plain_factor(n, R, s);
}

int main(int argc, char **argv)
{
    static const int def[] = {33, 66, 110, 165, 220, 275, 330, 383, 384, 441, 512};
    static const char *name[NPATH] = {"plain rows", "library"};
    int nn = argc > 1 ? argc - 1 : (int)(sizeof def / sizeof def[0]), t;
    mvg_rng rng;
    mvg_rng_seed(&rng, 2026);
    printf("| n | plain rows GFLOP/s | mvg_chol_packed_factor GFLOP/s (path) | max |L_plain - L| |\n");
    printf("|--:|--:|--:|--:|\n");
    for (t = 0; t < nn; t++) {
        int n = argc > 1 ? atoi(argv[t + 1]) : def[t], i, j, p, round;
        size_t np = (size_t)n * (size_t)(n + 1) / 2;
        mvg_real *R0, *R, *Lp, *s, *W;
        double best[NPATH] = {1e30, 1e30}, dmax = 0, flops = (double)n * n * n / 3;
        if (n < 8 || n > 4000) { fprintf(stderr, "n = %d: out of 8..4000\n", n); return 1; }
        R0 = malloc(sizeof(mvg_real) * np);
        R = malloc(sizeof(mvg_real) * np);
        Lp = malloc(sizeof(mvg_real) * np);
        s = malloc(sizeof(mvg_real) * (size_t)n);
        W = malloc(sizeof(mvg_real) * (mvg_chol_packed_scratch(n) + 1));
        if (!R0 || !R || !Lp || !s || !W) return 1;
        for (i = 0; i < n; i++)
            for (j = 0; j <= i; j++)
                R0[(size_t)i * (i + 1) / 2 + j] =
                    i == j ? (mvg_real)(n + 1) : (mvg_real)mvg_rng_range(&rng, -1, 1);
        for (round = 0; round < 15; round++)
            for (p = 0; p < NPATH; p++) {
                int reps = 0;
                double t0 = now_s(), el;
                do {
                    memcpy(R, R0, sizeof(mvg_real) * np);
                    if (!run_path(p, n, R, s, W)) { fprintf(stderr, "%s failed\n", name[p]); return 1; }
                    reps++;
                    el = now_s() - t0;
                } while (el < 2e-3);
                if (el / reps < best[p]) best[p] = el / reps;   /* the copy is timed too */
                if (p == PLAIN && round == 0) memcpy(Lp, R, sizeof(mvg_real) * np);
                if (p == LIBRARY && round == 0)
                    for (i = 0; i < (int)np; i++) {
                        double e = fabs((double)Lp[i] - (double)R[i]);
                        if (e > dmax) dmax = e;
                    }
            }
        printf("| %d | %.2f | %.2f (%s) | %.3g |\n", n, flops / best[PLAIN] * 1e-9,
               flops / best[LIBRARY] * 1e-9,
               n < MVG_CHOL_PACKED_BLOCK_MIN ? "2x4 rows" : "blocked", dmax);
        free(R0); free(R); free(Lp); free(s); free(W);
    }
    return 0;
}

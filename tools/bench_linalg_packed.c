/* tools/bench_linalg_packed.c - the paths of the packed-rows Cholesky
 * (src/linalg/chol_packed.c) side by side at each n, to place
 * MVG_CHOL_PACKED_BLOCK_MIN: the plain row algorithm (one dot product at a
 * time: the unblocked path before session 8, late), the register-blocked
 * row algorithm (the unblocked path now), and the blocked factorization
 * (panels of MVG_CHOL_PACKED_NB, AVX2 copy where the CPU has it).  The
 * three are one compilation of chol_packed.c, included here with the
 * blocking threshold at 8 and its public names renamed (so that this
 * program's copy blocks at every n while libmvg keeps its threshold).
 * Jacobi-scaled, A = diagonally dominant random (as bench_linalg), GFLOP/s
 * at n^3 / 3; for each n the three are timed in alternation, 15 rounds,
 * best of each; each measurement repeats the factorization until >= 2 ms.
 *
 *   make bench-linalg-packed        (double build)
 *   build/double/tools/bench_linalg_packed [n ...]
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define MVG_CHOL_PACKED_BLOCK_MIN 8
#define mvg_chol_packed_scratch bp_scratch
#define mvg_chol_packed_workspace bp_workspace
#define mvg_chol_packed_factor_work bp_factor_work
#define mvg_chol_packed_factor bp_factor
#define mvg_chol_packed_solve bp_solve
#include "../src/linalg/chol_packed.c"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

enum { PLAIN, REGISTER, BLOCKED, NPATH };

/* One factorization of R (n, packed) by path p, scaled. */
static int run_path(int p, int n, mvg_real *R, mvg_real *s, mvg_real *W)
{
    int i;
    mvg_real tol = (mvg_real)n * MVG_EPS;
    if (p == BLOCKED) return bp_factor_work(n, R, s, W) == MVG_OK;
    if (!packed_scale(n, R, s)) return 0;
    if (p == REGISTER) return rows_factor(R, 0, n, 0, n, tol) == MVG_OK;
    for (i = 0; i < n; i++)
        if (row_finish(R, i, 0, i, 0, 1, tol) != MVG_OK) return 0;
    return 1;
}

int main(int argc, char **argv)
{
    static const int def[] = {33, 66, 110, 165, 220, 275, 330, 383, 384, 441, 512};
    static const char *name[NPATH] = {"plain rows", "2x4 rows", "blocked"};
    int nn = argc > 1 ? argc - 1 : (int)(sizeof def / sizeof def[0]), t;
    mvg_rng rng;
    mvg_rng_seed(&rng, 2026);
    printf("| n | plain rows GFLOP/s | 2x4 rows GFLOP/s | blocked GFLOP/s | same bits (plain = 2x4) |\n");
    printf("|--:|--:|--:|--:|:--|\n");
    for (t = 0; t < nn; t++) {
        int n = argc > 1 ? atoi(argv[t + 1]) : def[t], i, j, p, round;
        size_t np = (size_t)n * (size_t)(n + 1) / 2;
        mvg_real *R0, *R, *Lp, *s, *W;
        double best[NPATH] = {1e30, 1e30, 1e30}, flops = (double)n * n * n / 3;
        if (n < 8 || n > 4000) { fprintf(stderr, "n = %d: out of 8..4000\n", n); return 1; }
        R0 = malloc(sizeof(mvg_real) * np);
        R = malloc(sizeof(mvg_real) * np);
        Lp = malloc(sizeof(mvg_real) * np);
        s = malloc(sizeof(mvg_real) * (size_t)n);
        W = malloc(sizeof(mvg_real) * (bp_scratch(n) + 1));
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
                if (p == REGISTER && round == 0 && memcmp(Lp, R, sizeof(mvg_real) * np) != 0)
                    Lp[0] = -1;                          /* marks "differ" */
            }
        printf("| %d | %.2f | %.2f | %.2f | %s |\n", n, flops / best[PLAIN] * 1e-9,
               flops / best[REGISTER] * 1e-9, flops / best[BLOCKED] * 1e-9,
               Lp[0] == -1 ? "NO" : "yes");
        free(R0); free(R); free(Lp); free(s); free(W);
    }
    return 0;
}

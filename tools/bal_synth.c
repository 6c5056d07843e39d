/* tools/bal_synth.c - a synthetic "Bundle Adjustment in the Large" problem
 * (BAL text format, the camera model of tools/bal_model.h) for the
 * benchmarks at sizes the stored data do not reach.
 *
 *   bal_synth CAMERAS POINTS TRACK_LENGTH [SIGMA_PX] [SEED] > problem.txt
 *
 * Scene: POINTS points uniform in the cube [-1, 1]^3; CAMERAS cameras on
 * two rings (radius 8 and 9, heights +-1.5, alternating) around it, each
 * looking at the origin, f = 600 +- 10%, k1 ~ +-0.02, k2 ~ +-0.002.  Tracks: a
 * point is seen by a run of neighbouring cameras (along the rings, as a
 * moving camera sees it), of length uniform in 2 .. 2 TRACK_LENGTH - 2
 * (mean TRACK_LENGTH), so that the camera graph is banded and sparse like
 * a real sequence; observations get Gaussian noise SIGMA_PX (default 0.5).
 * The start written to the file is perturbed from the truth: rotations by
 * ~0.005 rad, centres by ~0.02, f by ~1%, k1 = k2 = 0, points by ~0.02
 * (uniform, per coordinate).  Deterministic for a SEED (default 1).
 * Prints a summary line to stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "mvg/rotation.h"
#include "mvg/core.h"
#include "bal_model.h"

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void unit3(double a[3])
{
    double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    a[0] /= n;
    a[1] /= n;
    a[2] /= n;
}

/* Camera j on the rings, aimed at the origin: BAL parameters (w, t, f,
 * k1, k2).  The camera looks down its -z axis (p = -P / P_z). */
static void make_camera(int j, int n, mvg_rng *r, mvg_real cam[9])
{
    double th = 2 * 3.14159265358979 * j / n, rad = j % 2 ? 9 : 8, h = j % 2 ? 1.5 : -1.5;
    double c[3] = {rad * cos(th), rad * sin(th), h}, z[3], x[3], y[3], up[3] = {0, 0, 1};
    mvg_real R[9], w[3];
    int i;
    for (i = 0; i < 3; i++) z[i] = c[i];             /* backwards: origin at -z */
    unit3(z);
    cross3(up, z, x);
    unit3(x);
    cross3(z, x, y);
    for (i = 0; i < 3; i++) {
        R[i] = (mvg_real)x[i];
        R[3 + i] = (mvg_real)y[i];
        R[6 + i] = (mvg_real)z[i];
    }
    mvg_rot_rodrigues_from(R, w);
    for (i = 0; i < 3; i++) {
        cam[i] = w[i];
        cam[3 + i] = (mvg_real)-(R[3 * i] * c[0] + R[3 * i + 1] * c[1] + R[3 * i + 2] * c[2]);
    }
    cam[6] = 600 * (1 + mvg_rng_range(r, -0.1, 0.1));
    cam[7] = mvg_rng_range(r, -0.02, 0.02);
    cam[8] = mvg_rng_range(r, -0.002, 0.002);
}

int main(int argc, char **argv)
{
    int C, P, L, j, i, q, n_obs = 0, *len, *first;
    double sigma;
    mvg_real *cam, *X;
    mvg_rng r;
    if (argc < 4) {
        fprintf(stderr, "usage: bal_synth CAMERAS POINTS TRACK_LENGTH [SIGMA_PX] [SEED]\n");
        return 2;
    }
    C = atoi(argv[1]);
    P = atoi(argv[2]);
    L = atoi(argv[3]);
    sigma = argc > 4 ? atof(argv[4]) : 0.5;
    mvg_rng_seed(&r, argc > 5 ? (uint64_t)strtoull(argv[5], NULL, 10) : 1);
    if (C < 2 || P < 1 || L < 2 || 2 * L - 2 > C || !(sigma >= 0)) {
        fprintf(stderr, "bal_synth: need CAMERAS >= 2, POINTS >= 1, 2 <= TRACK_LENGTH <= CAMERAS/2+1\n");
        return 2;
    }
    cam = (mvg_real *)malloc(sizeof(mvg_real) * 9 * (size_t)C);
    X = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)P);
    len = (int *)malloc(sizeof(int) * (size_t)P);
    first = (int *)malloc(sizeof(int) * (size_t)P);
    if (!cam || !X || !len || !first) return 1;
    for (j = 0; j < C; j++) make_camera(j, C, &r, cam + 9 * j);
    for (i = 0; i < P; i++) {
        for (q = 0; q < 3; q++) X[3 * i + q] = mvg_rng_range(&r, -1, 1);
        len[i] = 2 + (int)mvg_rng_below(&r, (uint32_t)(2 * L - 3));
        first[i] = (int)mvg_rng_below(&r, (uint32_t)C);
        n_obs += len[i];
    }
    printf("%d %d %d\n", C, P, n_obs);
    /* observations sorted by point (as the BAL files are by camera: any
     * order is valid) */
    for (i = 0; i < P; i++)
        for (q = 0; q < len[i]; q++) {
            int cj = (first[i] + q) % C;
            mvg_real u[2];
            if (bal_project(cam + 9 * cj, X + 3 * i, u, NULL, NULL)) return 1;
            printf("%d %d %.9e %.9e\n", cj, i, (double)u[0] + sigma * (double)mvg_rng_gauss(&r),
                   (double)u[1] + sigma * (double)mvg_rng_gauss(&r));
        }
    for (j = 0; j < C; j++) {                        /* the perturbed start */
        mvg_real *c = cam + 9 * j;
        for (q = 0; q < 3; q++) c[q] += mvg_rng_range(&r, -0.005, 0.005);
        for (q = 3; q < 6; q++) c[q] += mvg_rng_range(&r, -0.02, 0.02);
        c[6] *= 1 + mvg_rng_range(&r, -0.01, 0.01);
        c[7] = c[8] = 0;
        for (q = 0; q < 9; q++) printf("%.17g\n", (double)c[q]);
    }
    for (i = 0; i < 3 * P; i++) printf("%.17g\n", (double)(X[i] + mvg_rng_range(&r, -0.02, 0.02)));
    fprintf(stderr, "bal_synth: %d cameras, %d points, %d observations (mean track %.2f), "
            "sigma %g px\n", C, P, n_obs, (double)n_obs / P, sigma);
    free(cam);
    free(X);
    free(len);
    free(first);
    return 0;
}

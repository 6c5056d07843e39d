/* tools/bench_affine.c - the affine-camera factorization (Kanatani §5,
 * Appendix C) on weak-perspective data: time and accuracy of the
 * orthographic, weak-perspective, paraperspective and generic models for
 * M views x N points.
 *
 *   bench_affine [--sigma S] [--seed S] [--reps R]
 *
 * Scenes: N points uniform in [-1, 1]^3 centred on the origin, M views
 * with random rotations, t = (U(-3,3), U(-3,3), U(8,14)), f = U(500, 1200)
 * px, images by the weak-perspective model (47) plus Gaussian noise sigma
 * (default 1 px).  Per model: CPU time of one mvg_affine_factorize
 * (median of R runs; CLOCK_PROCESS_CPUTIME_ID, the machine is shared),
 * the RMS image residual the report gives, and the shape error: RMS 3-D
 * distance after the best similarity (Horn, with scale; the better of the
 * two mirror solutions) relative to the points' RMS spread.  The
 * orthographic model does not fit this data (it ignores the 1/t_z
 * scaling), so its shape error is large: the table shows what the wrong
 * model costs.  Figures: docs/bench/affine.md.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include "mvg/affine.h"
#include "mvg/horn.h"
#include "mvg/rotation.h"
#include "mvg/mat3.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct scene {
    int m, n;
    mvg_real *X, *uv, *f;   /* [3n], [n x 2m], [m] */
} scene;

/* Weak perspective (47): u = f / t_z (R X + t)_xy, t_z the depth of the
 * centroid (the world origin). */
static void make_scene(int m, int n, double sigma, uint64_t seed, scene *s)
{
    mvg_rng r;
    mvg_real c[3] = {0, 0, 0};
    int a, k, i;
    mvg_rng_seed(&r, seed);
    s->m = m;
    s->n = n;
    for (a = 0; a < n; a++)
        for (i = 0; i < 3; i++) {
            s->X[3 * a + i] = mvg_rng_range(&r, -1, 1);
            c[i] += s->X[3 * a + i] / (mvg_real)n;
        }
    for (a = 0; a < n; a++)
        for (i = 0; i < 3; i++) s->X[3 * a + i] -= c[i];
    for (k = 0; k < m; k++) {
        mvg_real q[4], R[9], t[3], nq = 0;
        for (i = 0; i < 4; i++) {
            q[i] = mvg_rng_gauss(&r);
            nq += q[i] * q[i];
        }
        for (i = 0; i < 4; i++) q[i] /= sqrt(nq);
        mvg_rot_from_quat(q, R);
        t[0] = mvg_rng_range(&r, -3, 3);
        t[1] = mvg_rng_range(&r, -3, 3);
        t[2] = mvg_rng_range(&r, 8, 14);
        s->f[k] = mvg_rng_range(&r, 500, 1200);
        for (a = 0; a < n; a++) {
            mvg_real Xc[3], *u = s->uv + (size_t)a * 2 * m + 2 * k;
            mvg_mul3v(R, s->X + 3 * a, Xc);
            u[0] = s->f[k] / t[2] * (Xc[0] + t[0]) + (mvg_real)sigma * mvg_rng_gauss(&r);
            u[1] = s->f[k] / t[2] * (Xc[1] + t[1]) + (mvg_real)sigma * mvg_rng_gauss(&r);
        }
    }
}

/* Shape error of S against the truth, relative to the RMS spread. */
static double shape_err(const scene *s, const mvg_real *S, void *wsbuf, size_t wsn)
{
    mvg_arena a;
    mvg_real rms = -1;
    double spread = 0;
    int i;
    mvg_arena_init(&a, wsbuf, wsn);
    if (mvg_horn_align(s->n, S, 3, s->X, 3, MVG_HORN_SCALE, NULL, NULL, NULL, &rms, &a) != MVG_OK)
        return -1;
    for (i = 0; i < 3 * s->n; i++) spread += (double)(s->X[i] * s->X[i]);
    return (double)rms / sqrt(spread / s->n);
}

int main(int argc, char **argv)
{
    static const int Ms[] = {5, 10, 20, 50}, Ns[] = {50, 500, 5000};
    static const char *const name[4] = {"orthographic", "weak perspective", "paraperspective", "generic"};
    double sigma = 1;
    uint64_t seed = 1;
    int reps = 5, mi, ni, i;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--sigma") && i + 1 < argc) sigma = atof(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: %s [--sigma S] [--seed S] [--reps R]\n", argv[0]);
            return 2;
        }
    }
    if (reps < 1) reps = 1;
    printf("affine factorization on weak-perspective data, sigma %g px, seed %llu, median of %d runs (%s)\n",
           sigma, (unsigned long long)seed, reps, sizeof(mvg_real) == 8 ? "double" : "float");
    printf("%5s %5s  %-17s %10s %12s %12s %10s\n", "views", "points", "model", "time ms", "residual px",
           "shape err", "arena KB");
    for (mi = 0; mi < (int)(sizeof Ms / sizeof Ms[0]); mi++)
        for (ni = 0; ni < (int)(sizeof Ns / sizeof Ns[0]); ni++) {
            int m = Ms[mi], n = Ns[ni], md;
            scene s;
            mvg_real *R = malloc(sizeof(mvg_real) * 9 * (size_t)m), *Rm = malloc(sizeof(mvg_real) * 9 * (size_t)m),
                     *t = malloc(sizeof(mvg_real) * 3 * (size_t)m), *S = malloc(sizeof(mvg_real) * 3 * (size_t)n),
                     *Sm = malloc(sizeof(mvg_real) * 3 * (size_t)n);
            double *times = malloc(sizeof(double) * (size_t)reps);
            s.X = malloc(sizeof(mvg_real) * 3 * (size_t)n);
            s.uv = malloc(sizeof(mvg_real) * 2 * (size_t)m * (size_t)n);
            s.f = malloc(sizeof(mvg_real) * (size_t)m);
            if (!R || !Rm || !t || !S || !Sm || !times || !s.X || !s.uv || !s.f) {
                fprintf(stderr, "bench_affine: out of memory\n");
                return 1;
            }
            make_scene(m, n, sigma, seed + (uint64_t)(100 * mi + ni), &s);
            for (md = 0; md < 4; md++) {
                size_t need = mvg_affine_factorize_workspace(m, n);
                void *buf = malloc(need), *hb = malloc(mvg_horn_workspace() + 64);
                mvg_arena a;
                mvg_affine_report rep;
                mvg_status st = MVG_OK;
                double e1, e2;
                int r;
                if (!buf || !hb) return 1;
                for (r = 0; r < reps; r++) {
                    double t0 = now();
                    mvg_arena_init(&a, buf, need);
                    st = mvg_affine_factorize(m, n, s.uv, 2 * m, (mvg_affine_model)md, s.f, R, Rm, t, S, Sm,
                                              NULL, &rep, &a);
                    times[r] = now() - t0;
                    if (st != MVG_OK) break;
                }
                if (st != MVG_OK) {
                    printf("%5d %5d  %-17s %s\n", m, n, name[md], mvg_status_name(st));
                } else {
                    qsort(times, (size_t)reps, sizeof(double), cmp_d);
                    e1 = shape_err(&s, S, hb, mvg_horn_workspace() + 64);
                    e2 = shape_err(&s, Sm, hb, mvg_horn_workspace() + 64);
                    printf("%5d %5d  %-17s %10.3f %12.4f %12.3e %10.1f\n", m, n, name[md], 1e3 * times[reps / 2],
                           (double)rep.residual, e1 < e2 ? e1 : e2, (double)mvg_arena_high_water(&a) / 1024.0);
                }
                free(buf);
                free(hb);
            }
            free(R); free(Rm); free(t); free(S); free(Sm); free(times);
            free(s.X); free(s.uv); free(s.f);
        }
    return 0;
}

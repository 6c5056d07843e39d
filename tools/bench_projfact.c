/* tools/bench_projfact.c - projective factorization (Kanatani §4.5, App. B):
 * primal vs dual method vs the sequential route (mvg_recon_projective,
 * Hartley §6), time and accuracy for M views x N points.
 *
 *   bench_projfact [--sigma S] [--seed S] [--max-seq MN] [--quick]
 *
 * Scenes: the Table 2 geometry of mvg_synth_options_table2 (points in the
 * unit ball, cameras at 2.5 +- 0.25, K of Hartley §11.2) with M views and
 * N points, Gaussian pixel noise sigma (default 1).  Per method: CPU time
 * of one run (CLOCK_PROCESS_CPUTIME_ID: the machine is shared, wall time
 * is not repeatable), depth-update iterations, reprojection RMS
 * against the noisy input (px, sqrt(dx^2 + dy^2)) and against the
 * noise-free images ("true": the accuracy of the reconstruction), and the
 * arena bytes.  The sequential route runs where M N <= --max-seq (its
 * block-sparse bundle is the slow part at large sizes).
 * Figures: docs/bench/projfact.md.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include "mvg/projfact.h"
#include "mvg/recon.h"
#include "mvg/synth.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* RMS (px) of |x - pi(P_k X_a)| against images x (view-major, M x 2N). */
static double rms_against(const mvg_projective *pr, const mvg_real *x)
{
    int m = pr->n_views, n = pr->n_points, k, a, i, cnt = 0;
    double s2 = 0;
    for (k = 0; k < m; k++) {
        if (pr->view_ok && !pr->view_ok[k]) continue;
        for (a = 0; a < n; a++) {
            double q[3], dx, dy;
            if (pr->point_ok && !pr->point_ok[a]) continue;
            for (i = 0; i < 3; i++) {
                const mvg_real *P = pr->P + 12 * k + 4 * i, *X = pr->X + 4 * a;
                q[i] = (double)P[0] * X[0] + (double)P[1] * X[1] + (double)P[2] * X[2] +
                       (double)P[3] * X[3];
            }
            dx = q[0] / q[2] - (double)x[(size_t)k * 2 * n + 2 * a];
            dy = q[1] / q[2] - (double)x[(size_t)k * 2 * n + 2 * a + 1];
            s2 += dx * dx + dy * dy;
            cnt++;
        }
    }
    return cnt ? sqrt(s2 / cnt) : -1;
}

int main(int argc, char **argv)
{
    static const int Ms[] = {5, 10, 20, 50}, Ns[] = {50, 200, 1000, 5000};
    double sigma = 1, max_seq = 20000;
    unsigned long long seed = 1;
    int quick = 0, im, in, i;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--sigma") && i + 1 < argc) sigma = atof(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--max-seq") && i + 1 < argc) max_seq = atof(argv[++i]);
        else if (!strcmp(argv[i], "--quick")) quick = 1;
        else {
            fprintf(stderr, "usage: %s [--sigma S] [--seed S] [--max-seq MN] [--quick]\n", argv[0]);
            return 2;
        }
    }
    printf("# projective reconstruction, Table 2 geometry, sigma %.2f px, seed %llu, sizeof(mvg_real) %zu\n",
           sigma, seed, sizeof(mvg_real));
    printf("# %-3s %-5s | %-7s %9s %5s %8s %8s %10s | %-7s %9s %5s %8s %8s %10s | %9s %8s %8s\n", "M",
           "N", "primal", "time_s", "iter", "rms", "true", "ws_bytes", "dual", "time_s", "iter",
           "rms", "true", "ws_bytes", "seq_s", "rms", "true");
    for (im = 0; im < 4; im++)
        for (in = 0; in < 4; in++) {
            int m = Ms[im], n = Ns[in], meth;
            size_t mn = (size_t)m * (size_t)n;
            mvg_synth_options so;
            mvg_synth_scene sc;
            mvg_rng rng;
            mvg_real *R, *t, *X, *xt, *xy, *P, *Xh;
            mvg_obs *obs;
            unsigned char *vok, *pok;
            mvg_projective pr;
            if (quick && (m > 20 || n > 1000)) continue;
            R = malloc(sizeof *R * 9 * m);
            t = malloc(sizeof *t * 3 * m);
            X = malloc(sizeof *X * 3 * n);
            xt = malloc(sizeof *xt * 2 * mn);
            xy = malloc(sizeof *xy * 2 * mn);
            P = malloc(sizeof *P * 12 * m);
            Xh = malloc(sizeof *Xh * 4 * n);
            obs = malloc(sizeof *obs * mn);
            vok = malloc((size_t)m);
            pok = malloc((size_t)n);
            if (!R || !t || !X || !xt || !xy || !P || !Xh || !obs || !vok || !pok) return 1;
            mvg_synth_options_table2(&so);
            so.n_views = m;
            so.n_points = n;
            so.sigma = (mvg_real)sigma;
            memset(&sc, 0, sizeof sc);
            sc.R = R;
            sc.t = t;
            sc.X = X;
            sc.obs = obs;
            sc.x_true = xt;
            mvg_rng_seed(&rng, seed);
            if (mvg_synth_generate(&so, &rng, &sc) != MVG_OK) return 1;
            for (i = 0; i < (int)mn; i++) {
                xy[(size_t)obs[i].view * 2 * n + 2 * (size_t)obs[i].track] = obs[i].x;
                xy[(size_t)obs[i].view * 2 * n + 2 * (size_t)obs[i].track + 1] = obs[i].y;
            }
            memset(&pr, 0, sizeof pr);
            pr.n_views = m;
            pr.n_points = n;
            pr.P = P;
            pr.X = Xh;
            pr.view_ok = vok;
            pr.point_ok = pok;
            printf("  %-3d %-5d |", m, n);
            for (meth = 0; meth < 2; meth++) {
                mvg_projfact_options o;
                mvg_projfact_report rep;
                mvg_arena a;
                size_t need;
                void *buf;
                double t0, t1;
                mvg_status st;
                mvg_projfact_options_default(&o);
                o.method = meth ? MVG_PROJFACT_DUAL : MVG_PROJFACT_PRIMAL;
                need = mvg_projfact_tracks_workspace(&sc.tracks, o.method);
                buf = malloc(need);
                if (!buf) return 1;
                mvg_arena_init(&a, buf, need);
                memset(&rep, 0, sizeof rep);
                t0 = now();
                st = mvg_projfact(&sc.tracks, &o, &pr, &rep, &a);
                t1 = now();
                if (st == MVG_OK || st == MVG_ENOCONV)
                    printf(" %-7s %9.4f %5d %8.3g %8.3g %10zu |", st == MVG_OK ? "" : "noconv",
                           t1 - t0, rep.iterations, (double)rep.rms, rms_against(&pr, xt),
                           mvg_arena_high_water(&a));
                else
                    printf(" %-7s %9s %5s %8s %8s %10s |", mvg_status_name(st), "-", "-", "-", "-", "-");
                free(buf);
            }
            if ((double)mn <= max_seq) {
                mvg_recon_projective_options o;
                mvg_recon_projective_report rep;
                mvg_arena a;
                size_t need;
                void *buf;
                double t0, t1;
                mvg_status st;
                mvg_recon_projective_options_default(&o);
                need = mvg_recon_projective_workspace(&sc.tracks, &o);
                buf = malloc(need);
                if (!buf) return 1;
                mvg_arena_init(&a, buf, need);
                t0 = now();
                st = mvg_recon_projective(&sc.tracks, &o, &pr, NULL, &rep, &a);
                t1 = now();
                if (st == MVG_OK)
                    printf(" %9.4f %8.3g %8.3g\n", t1 - t0, rms_against(&pr, xy), rms_against(&pr, xt));
                else
                    printf(" %9s\n", mvg_status_name(st));
                free(buf);
            } else {
                printf(" %9s %8s %8s\n", "skipped", "-", "-");
            }
            fflush(stdout);
            free(R); free(t); free(X); free(xt); free(xy); free(P); free(Xh); free(obs);
            free(vok); free(pok);
        }
    return 0;
}

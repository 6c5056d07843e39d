/* embedded/tools/pipeline_native.c - native measurements of the pipeline
 * (mvg_reconstruct_uncalibrated, default options) on Hartley §11 Table 2
 * scenes, in the variant's real type (make ... REAL=float for the M4F's
 * arithmetic without the emulator):
 *   pipeline_native stages [n_views n_points sigma seed]
 *     the arena high-water mark of each stage against the workspace
 *     queries.  The progress callback (start of each stage) records the
 *     peak of the stage that ended and restarts the peak at the current
 *     use: a measuring tool writing mvg_arena.high, which the library's
 *     callers must not do.
 *   pipeline_native sweep [seeds [n_views n_points]]
 *     sigma in {0, 0.5, 1, 2, 4} px x seeds 1..seeds: status, RMS
 *     reprojection error, K error, per run and a summary per sigma.
 * EMB_LOWMEM=1 in the environment: the small-RAM options (bundles with
 * MVG_BA_CG, K covariance by CG). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "mvg/recon.h"
#include "mvg/synth.h"

typedef struct probe {
    mvg_arena *a;
    size_t base, peak[8];
    int cur;
} probe;

static int cb(void *user, int stage)
{
    probe *p = (probe *)user;
    size_t h = mvg_arena_high_water(p->a) - p->base;
    if (h > p->peak[p->cur]) p->peak[p->cur] = h;
    p->a->high = p->a->used;
    p->cur = stage >= 0 && stage < 8 ? stage : 7;
    return 0;
}

/* one Table 2 scene; 0 on failure (messages on stderr) */
static int scene(int n, int m, double sigma, unsigned seed, mvg_synth_scene *s)
{
    mvg_synth_options so;
    mvg_rng rng;
    mvg_synth_options_table2(&so);
    so.n_views = n;
    so.n_points = m;
    so.sigma = (mvg_real)sigma;
    memset(s, 0, sizeof *s);
    s->R = malloc(sizeof(mvg_real) * 9 * (size_t)n);
    s->t = malloc(sizeof(mvg_real) * 3 * (size_t)n);
    s->X = malloc(sizeof(mvg_real) * 3 * (size_t)m);
    s->obs = malloc(sizeof(mvg_obs) * (size_t)n * (size_t)m);
    mvg_rng_seed(&rng, seed);
    if (!s->R || !s->t || !s->X || !s->obs || mvg_synth_generate(&so, &rng, s) != MVG_OK) {
        fprintf(stderr, "scene generation failed\n");
        return 0;
    }
    return 1;
}

static void scene_free(mvg_synth_scene *s)
{
    free(s->R); free(s->t); free(s->X); free(s->obs);
}

/* run the pipeline; *kerr = ||K/K33 - K_true||_F / ||K_true||_F (-1 on
 * failure); the per-stage peaks into p when not NULL */
static mvg_status run(const mvg_synth_scene *s, probe *p, double *rms, double *kerr,
                      size_t *query, size_t *high, int *stage)
{
    int n = s->tracks.n_views, m = s->tracks.n_tracks, i;
    mvg_arena a;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    unsigned char *buf;
    size_t q;
    mvg_status st;
    mvg_reconstruct_options_default(&o);
    if (getenv("EMB_LOWMEM") && atoi(getenv("EMB_LOWMEM"))) {
        /* the small-RAM configuration (docs/footprint.md): matrix-free
         * bundles and K covariance */
        o.proj.solver = MVG_BA_CG;
        o.ebundle.solver = MVG_BA_CG;
    }
    q = mvg_reconstruct_uncalibrated_workspace(&s->tracks, &o);
    buf = malloc(q);
    if (!buf || mvg_arena_init(&a, buf, q) != MVG_OK) return MVG_ENOMEM;
    if (p) {
        memset(p, 0, sizeof *p);
        p->a = &a;
        o.progress = cb;
        o.progress_user = p;
    }
    memset(&res, 0, sizeof res);
    memset(&rep, 0, sizeof rep);
    res.R = malloc(sizeof(mvg_real) * 9 * (size_t)n);
    res.t = malloc(sizeof(mvg_real) * 3 * (size_t)n);
    res.X = malloc(sizeof(mvg_real) * 3 * (size_t)m);
    res.view_ok = malloc((size_t)n);
    res.point_ok = malloc((size_t)m);
    st = res.R && res.t && res.X && res.view_ok && res.point_ok
             ? mvg_reconstruct_uncalibrated(&s->tracks, &o, &res, &rep, &a) : MVG_ENOMEM;
    if (p) cb(p, 7);
    *rms = st == MVG_OK ? (double)res.rms : -1;
    *kerr = -1;
    if (st == MVG_OK && res.K[8] != 0) {
        double num = 0, den = 0;
        for (i = 0; i < 9; i++) {
            double kt = (double)s->K[i] / (double)s->K[8];
            double d = (double)res.K[i] / (double)res.K[8] - kt;
            num += d * d;
            den += kt * kt;
        }
        *kerr = sqrt(num / den);
    }
    *query = q;
    *stage = rep.stage;
    if (p)   /* stages mode: what stages 2-4 saw */
        printf("cheiral: feasible %d %d margin %.3g %.3g; search (sign %d): tried %d, positive "
               "definite %d, refined %d, fallback %d\n", rep.cheiral.feasible[0],
               rep.cheiral.feasible[1], (double)rep.cheiral.margin[0],
               (double)rep.cheiral.margin[1], rep.search_sign, rep.search.tried,
               rep.search.positive_definite, rep.search.refined, rep.search.fallback);
    *high = mvg_arena_high_water(&a);
    free(res.R); free(res.t); free(res.X); free(res.view_ok); free(res.point_ok);
    free(buf);
    return st;
}

static int cmp_d(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : a > b;
}

static int stages(int n, int m, double sigma, unsigned seed)
{
    static const char *names[8] = {"0 input checks + pipeline arrays", "1 projective", "2 cheiral LP",
                                   "3-4 search (K, p2e LM)", "4", "5 upgrade", "6 Euclidean BA", "?"};
    mvg_synth_scene s;
    probe p;
    double rms, kerr;
    size_t q, high, peak = 0;
    mvg_status st;
    int k, stage;
    if (!scene(n, m, sigma, seed, &s)) return 1;
    st = run(&s, &p, &rms, &kerr, &q, &high, &stage);
    printf("%dx%d sigma=%g seed=%u real=%s status=%s rms=%.6g kerr=%.3g\n", n, m, sigma, seed,
           sizeof(mvg_real) == 4 ? "float" : "double", mvg_status_name(st), rms, kerr);
    printf("stage queries: projective %lu, quasi-affine %lu, search %lu, euclidean BA %lu, "
           "validate %lu, upgrade+kinf %lu\n",
           (unsigned long)mvg_recon_projective_workspace(&s.tracks, NULL),
           (unsigned long)mvg_recon_quasi_affine_workspace(n, m, n * m),
           (unsigned long)mvg_recon_search_workspace(n, m),
           (unsigned long)mvg_recon_euclidean_ba_workspace(&s.tracks, NULL),
           (unsigned long)mvg_tracks_validate_workspace(n, m, n * m),
           (unsigned long)(mvg_recon_upgrade_workspace() + mvg_recon_k_from_plane_workspace(n)));
    for (k = 0; k < 7; k++) {
        if (p.peak[k] > peak) peak = p.peak[k];
        if (p.peak[k] || k == 0)
            printf("peak during stage %-34s %9lu bytes\n", names[k], (unsigned long)p.peak[k]);
    }
    printf("arena %dx%d: query %lu bytes, peak %lu bytes\n", n, m, (unsigned long)q,
           (unsigned long)peak);
    scene_free(&s);
    return st == MVG_OK ? 0 : 2;
}

static int sweep(int seeds, int n, int m)
{
    static const double sig[5] = {0, 0.5, 1, 2, 4};
    double *rr = malloc(sizeof(double) * (size_t)seeds), *kk = malloc(sizeof(double) * (size_t)seeds);
    int i, j;
    if (!rr || !kk) return 1;
    printf("real=%s problem=%dx%d seeds=1..%d\n", sizeof(mvg_real) == 4 ? "float" : "double", n, m, seeds);
    for (i = 0; i < 5; i++) {
        int ok = 0;
        char fails[512] = "";
        for (j = 0; j < seeds; j++) {
            mvg_synth_scene s;
            double rms, kerr;
            size_t q, high;
            mvg_status st;
            int stage;
            if (!scene(n, m, sig[i], (unsigned)j + 1, &s)) return 1;
            st = run(&s, NULL, &rms, &kerr, &q, &high, &stage);
            printf("run sigma=%g seed=%d status=%s stage=%d rms=%.6g kerr=%.4g\n", sig[i], j + 1,
                   mvg_status_name(st), stage, rms, kerr);
            if (st == MVG_OK) {
                rr[ok] = rms;
                kk[ok++] = kerr;
            } else if (strlen(fails) < sizeof fails - 64) {
                char b[64];
                sprintf(b, "%sseed %d %s at stage %d", fails[0] ? ", " : "", j + 1,
                        mvg_status_name(st), stage);
                strcat(fails, b);
            }
            scene_free(&s);
        }
        qsort(rr, (size_t)ok, sizeof(double), cmp_d);
        qsort(kk, (size_t)ok, sizeof(double), cmp_d);
        printf("summary sigma=%g ok=%d/%d median_rms=%.3g max_rms=%.3g median_kerr=%.3g "
               "max_kerr=%.3g failures=%s\n", sig[i], ok, seeds, ok ? rr[ok / 2] : -1.0,
               ok ? rr[ok - 1] : -1.0, ok ? kk[ok / 2] : -1.0, ok ? kk[ok - 1] : -1.0,
               fails[0] ? fails : "none");
    }
    free(rr);
    free(kk);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "sweep") == 0)
        return sweep(argc > 2 ? atoi(argv[2]) : 20, argc > 4 ? atoi(argv[3]) : 15,
                     argc > 4 ? atoi(argv[4]) : 50);
    if (argc > 1 && strcmp(argv[1], "stages") == 0)
        return stages(argc > 3 ? atoi(argv[2]) : 15, argc > 3 ? atoi(argv[3]) : 50,
                      argc > 4 ? atof(argv[4]) : 1.0, argc > 5 ? (unsigned)atoi(argv[5]) : 1u);
    fprintf(stderr, "usage: %s stages [n m sigma seed] | sweep [seeds [n m]]\n", argv[0]);
    return 1;
}

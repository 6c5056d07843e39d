/* tools/bench_pipeline.c - time the uncalibrated reconstruction pipeline,
 * whole and by stage, on synthetic scenes of growing size (issue 7,
 * Benchmark section).
 *
 *   bench_pipeline [--method hartley] [--scene small|medium|large|all]
 *                  [--reps N] [--sigma S] [--seed S] [--views V --points P]
 *                  [--small-ram]   (bundles and K covariance by MVG_BA_CG)
 *
 * Scenes (mvg_synth_generate, the Table 2 geometry of Hartley §11.2: points
 * in the unit ball, cameras at 2.5 +- 0.25 aimed through a sphere of radius
 * 0.1, K p_u 500, p_v 400, k_v 1000, skew -50, k_u/k_v 0.9; sigma 1 px; every
 * view sees every point):
 *   small   15 views x   50 points (Table 2)      median of 9 runs
 *   medium  30 views x  500 points                median of 5 runs
 *   large  100 views x 5000 points                median of 3 runs
 * Run r uses seed (seed + r), so the repetitions are different scenes of
 * the same size.
 *
 * Per stage: the pipeline's progress callback is called at the start of
 * stages 1, 2, 3 (the search: stages 3-5 for all candidate planes), 5 (the
 * Euclidean upgrade of a candidate) and 6 (its bundle adjustment); 5 and 6
 * recur for each of the n_final candidates.  The time between two calls is
 * booked to the stage entered by the first (CLOCK_MONOTONIC); "checks" is
 * the input validation before stage 1; what follows the last call is
 * booked to the last stage (6).  Peak arena use is the arena's high-water
 * mark, printed beside the workspace query's bound.  Accuracy: Delta1 (RMS 3-D error after the Horn
 * similarity, in units of the ball radius) and the final RMS reprojection
 * error (px).
 *
 * --method selects the reconstruction routine: "hartley"
 * (mvg_reconstruct_uncalibrated, stages as above) or "kanatani"
 * (mvg_kanatani_reconstruct: 1 projective - factorization when every view
 * sees every point, else sequential -, 2 DAQ with the §7 refinement, 3
 * bundle; "after stage 5" reads its rms_start).  Another method is one
 * entry in the methods[] table below.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include "mvg/recon.h"
#include "mvg/synth.h"
#include "mvg/horn.h"
#include "mvg/kanatani.h"

/* --step-growth: stage 1's intermediate-bundle schedule (negative: default) */
static double step_growth = -1;
/* --small-ram: the bundles and K covariance matrix-free (MVG_BA_CG) */
static int small_ram;

/* default visibility cone of the two big scenes (degrees) */
#define VIS_BIG 60

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(const double *v, int n)
{
    double s[64];
    int i;
    if (n <= 0) return NAN;
    if (n > 64) n = 64;
    for (i = 0; i < n; i++) s[i] = v[i];
    qsort(s, (size_t)n, sizeof *s, cmp_d);
    return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) {
        fprintf(stderr, "out of memory (%zu bytes)\n", n);
        exit(1);
    }
    return p;
}

/* ------------------------------------------------------------- stage clock */

/* buckets: 0 checks, 1 projective, 2 cheiral LP, 3 search (3-5),
 * 4 upgrade (5), 5 Euclidean BA (6; with the short tail after the last
 * call: K-from-plane check, reframing, outputs) */
#define NB 6
static const char *const hartley_names[NB] = {
    "checks", "1 projective", "2 cheiral LP", "3-5 search", "5 upgrade", "6 eucl. BA"};
static const char *const kanatani_names[NB] = {
    "checks", "1 projective", "2 DAQ (+p2e)", "3 eucl. BA", "-", "-"};

typedef struct stage_clock {
    double t_last;
    int cur;
    double acc[NB];
    int calls[NB];
} stage_clock;

static void clock_switch(stage_clock *c, int b)
{
    double t = now();
    c->acc[c->cur] += t - c->t_last;
    c->t_last = t;
    c->cur = b;
    c->calls[b]++;
}

static int on_stage(void *user, int stage)
{
    static const int map[7] = {0, 1, 2, 3, 3, 4, 5};
    clock_switch((stage_clock *)user, stage >= 1 && stage <= 6 ? map[stage] : 0);
    return 0;
}

/* Kanatani's route: stages 1 projective, 2 DAQ, 3 bundle -> buckets 1-3 */
static int on_stage_kan(void *user, int stage)
{
    clock_switch((stage_clock *)user, stage >= 1 && stage <= 3 ? stage : 0);
    return 0;
}

/* ------------------------------------------------------------------ methods */

typedef struct run_result {
    mvg_status st;
    double total, acc[NB];
    int calls[NB];
    size_t bound, peak;
    double d1, rms, rms5;
    mvg_real K[9];
} run_result;

/* One method: reconstruct tracks, fill the timing, memory and the points
 * (X: 3 per track, ok: 1 per track) for the accuracy figures. */
typedef void (*method_fn)(const mvg_tracks *t, run_result *rr, mvg_real *X, unsigned char *ok);

static void run_hartley(const mvg_tracks *t, run_result *rr, mvg_real *X, unsigned char *ok)
{
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_arena a;
    stage_clock c;
    void *buf;
    int nv = t->n_views, k;

    mvg_reconstruct_options_default(&o);
    if (step_growth >= 0) o.proj.step_growth = (mvg_real)step_growth;
    if (small_ram) o.proj.solver = o.ebundle.solver = MVG_BA_CG;
    memset(&c, 0, sizeof c);
    o.progress = on_stage;
    o.progress_user = &c;
    memset(&res, 0, sizeof res);
    res.R = (mvg_real *)xmalloc(sizeof(mvg_real) * 9 * (size_t)nv);
    res.t = (mvg_real *)xmalloc(sizeof(mvg_real) * 3 * (size_t)nv);
    res.view_ok = (unsigned char *)xmalloc((size_t)nv);
    res.X = X;
    res.point_ok = ok;
    rr->bound = mvg_reconstruct_uncalibrated_workspace(t, &o);
    buf = xmalloc(rr->bound);
    mvg_arena_init(&a, buf, rr->bound);
    c.t_last = now();
    c.cur = 0;
    c.calls[0] = 1;
    rr->st = mvg_reconstruct_uncalibrated(t, &o, &res, &rep, &a);
    clock_switch(&c, c.cur);    /* book the tail to the last stage */
    c.calls[c.cur]--;
    rr->total = 0;
    for (k = 0; k < NB; k++) {
        rr->acc[k] = c.acc[k];
        rr->calls[k] = c.calls[k];
        rr->total += c.acc[k];
    }
    if (rr->st != MVG_OK || rep.proj.n_views_ok < t->n_views)
        fprintf(stderr, "  %s in stage %d, warnings 0x%x; stage 1: %d views (view %d left out), "
                "RMS %.3g -> %.3g px; sign conflicts %d, LP margins %.3g %.3g\n",
                rr->st != MVG_OK ? "failed" : "ended", rep.stage, rep.warnings, rep.proj.n_views_ok,
                rep.proj.first_failed_view,
                (double)rep.proj.rms_before, (double)rep.proj.rms_after,
                rep.cheiral.n_sign_conflicts, (double)rep.cheiral.margin[0],
                (double)rep.cheiral.margin[1]);
    rr->peak = mvg_arena_high_water(&a);
    rr->rms = (double)res.rms;
    rr->rms5 = (double)rep.rms_stage5;
    for (k = 0; k < 9; k++) rr->K[k] = res.K[k];
    free(buf);
    free(res.R);
    free(res.t);
    free(res.view_ok);
}

/* mvg_kanatani_reconstruct (issue 8): projective factorization when every
 * view sees every point, else the sequential projective stage */
static void run_kanatani(const mvg_tracks *t, run_result *rr, mvg_real *X, unsigned char *ok)
{
    mvg_kanatani_options o;
    mvg_reconstruct_result res;
    mvg_kanatani_report rep;
    mvg_arena a;
    stage_clock c;
    void *buf;
    int nv = t->n_views, k;

    mvg_kanatani_options_default(&o);
    if (t->n_obs < t->n_views * t->n_tracks) o.projective = MVG_KAN_PROJ_SEQUENTIAL;
    if (step_growth >= 0) o.seq.step_growth = (mvg_real)step_growth;
    if (small_ram) o.seq.solver = o.ebundle.solver = MVG_BA_CG;
    memset(&c, 0, sizeof c);
    o.progress = on_stage_kan;
    o.progress_user = &c;
    memset(&res, 0, sizeof res);
    res.R = (mvg_real *)xmalloc(sizeof(mvg_real) * 9 * (size_t)nv);
    res.t = (mvg_real *)xmalloc(sizeof(mvg_real) * 3 * (size_t)nv);
    res.view_ok = (unsigned char *)xmalloc((size_t)nv);
    res.X = X;
    res.point_ok = ok;
    rr->bound = mvg_kanatani_reconstruct_workspace(t, &o);
    buf = xmalloc(rr->bound);
    mvg_arena_init(&a, buf, rr->bound);
    c.t_last = now();
    c.cur = 0;
    c.calls[0] = 1;
    rr->st = mvg_kanatani_reconstruct(t, &o, &res, &rep, &a);
    clock_switch(&c, c.cur);
    c.calls[c.cur]--;
    if (rr->st != MVG_OK)
        fprintf(stderr, "  failed in stage %d (projective %s, DAQ %s)\n", rep.stage,
                mvg_status_name(rep.proj_status), mvg_status_name(rep.daq_status));
    rr->total = 0;
    for (k = 0; k < NB; k++) {
        rr->acc[k] = c.acc[k];
        rr->calls[k] = c.calls[k];
        rr->total += c.acc[k];
    }
    rr->peak = mvg_arena_high_water(&a);
    rr->rms = (double)res.rms;
    rr->rms5 = (double)rep.rms_start;
    for (k = 0; k < 9; k++) rr->K[k] = res.K[k];
    free(buf);
    free(res.R);
    free(res.t);
    free(res.view_ok);
}

static const struct {
    const char *name;
    method_fn fn;
    const char *const *stages;
} methods[] = {
    {"hartley", run_hartley, hartley_names},
    {"kanatani", run_kanatani, kanatani_names},
};

/* ------------------------------------------------------------------ scenes */

static double delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok)
{
    mvg_real *A = (mvg_real *)xmalloc((size_t)m * 3 * sizeof(mvg_real));
    mvg_real *B = (mvg_real *)xmalloc((size_t)m * 3 * sizeof(mvg_real));
    size_t ws = mvg_horn_workspace();
    void *buf = xmalloc(ws);
    mvg_arena a;
    mvg_real rms = -1;
    int j, k, n = 0;
    for (j = 0; j < m; j++) {
        if (!ok[j]) continue;
        for (k = 0; k < 3; k++) {
            A[3 * n + k] = Xe[3 * j + k];
            B[3 * n + k] = Xt[3 * j + k];
        }
        n++;
    }
    mvg_arena_init(&a, buf, ws);
    if (mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE, NULL, NULL, NULL, &rms, &a) != MVG_OK)
        rms = -1;
    free(A);
    free(B);
    free(buf);
    return (double)rms;
}

/* Visibility of a surface point: point j carries a random unit normal n_j
 * (its own PRNG stream, so the scene geometry is that of the generator)
 * and view i sees it when the angle between n_j and the direction from the
 * point to the camera centre is below vis_deg.  vis_deg >= 180 keeps every
 * observation (the generator's scene).  Observations are compacted in
 * place; returns the number kept. */
static int apply_visibility(mvg_synth_scene *sc, int nv, int np, double vis_deg, uint64_t seed)
{
    mvg_rng rng;
    double c0 = cos(vis_deg * 3.14159265358979323846 / 180.0);
    double *nrm;
    int k, n = 0, j;
    if (vis_deg >= 180) return nv * np;
    nrm = (double *)xmalloc(sizeof(double) * 3 * (size_t)np);
    mvg_rng_seed(&rng, seed ^ 0x5bd1e995u);
    for (j = 0; j < np; j++) {
        double a = (double)mvg_rng_gauss(&rng), b = (double)mvg_rng_gauss(&rng),
               c = (double)mvg_rng_gauss(&rng), l = sqrt(a * a + b * b + c * c);
        nrm[3 * j] = a / l;
        nrm[3 * j + 1] = b / l;
        nrm[3 * j + 2] = c / l;
    }
    for (k = 0; k < nv * np; k++) {
        const mvg_obs *o = &sc->obs[k];
        const mvg_real *C = sc->C + 3 * o->view, *X = sc->X + 3 * o->track;
        const double *q = nrm + 3 * o->track;
        double d[3], l;
        int i;
        for (i = 0; i < 3; i++) d[i] = (double)(C[i] - X[i]);
        l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if ((q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / l > c0) sc->obs[n++] = *o;
    }
    sc->tracks.n_obs = n;
    free(nrm);
    return n;
}

static int run_size(method_fn fn, const char *const *bucket_name, const char *mname, int nv, int np, int reps, double sigma,
                    double vis_deg, uint64_t seed)
{
    mvg_synth_options so;
    mvg_synth_scene sc;
    run_result *rr = (run_result *)xmalloc(sizeof(run_result) * (size_t)reps);
    mvg_real *Xe = (mvg_real *)xmalloc(sizeof(mvg_real) * 3 * (size_t)np);
    unsigned char *ok = (unsigned char *)xmalloc((size_t)np);
    double col[64], tgen = 0;
    int r, k, nok = 0, bad = 0, nobs;

    mvg_synth_options_table2(&so);
    so.n_views = nv;
    so.n_points = np;
    so.sigma = (mvg_real)sigma;
    memset(&sc, 0, sizeof sc);
    sc.R = (mvg_real *)xmalloc(sizeof(mvg_real) * 9 * (size_t)nv);
    sc.t = (mvg_real *)xmalloc(sizeof(mvg_real) * 3 * (size_t)nv);
    sc.X = (mvg_real *)xmalloc(sizeof(mvg_real) * 3 * (size_t)np);
    sc.C = (mvg_real *)xmalloc(sizeof(mvg_real) * 3 * (size_t)nv);
    sc.obs = (mvg_obs *)xmalloc(sizeof(mvg_obs) * (size_t)nv * (size_t)np);
    if (reps > 64) reps = 64;
    printf("\n%s, %d views x %d points, sigma %.2f px, %d runs (seeds %llu..%llu)\n", mname, nv,
           np, sigma, reps, (unsigned long long)seed, (unsigned long long)(seed + (uint64_t)reps - 1));
    if (vis_deg >= 180)
        printf("  visibility: every view sees every point (%d observations)\n", nv * np);
    fflush(stdout);
    for (r = 0; r < reps; r++) {
        mvg_rng rng;
        double t0 = now();
        mvg_rng_seed(&rng, seed + (uint64_t)r);
        if (mvg_synth_generate(&so, &rng, &sc) != MVG_OK) {
            fprintf(stderr, "scene generation failed\n");
            exit(1);
        }
        nobs = apply_visibility(&sc, nv, np, vis_deg, seed + (uint64_t)r);
        tgen += now() - t0;
        if (r == 0 && vis_deg < 180)
            printf("  visibility: a point is seen where its random surface normal is within %.0f deg\n"
                   "  of the direction to the camera: %d observations (%.1f views per point)\n",
                   vis_deg, nobs, (double)nobs / np);
        memset(&rr[r], 0, sizeof rr[r]);
        fn(&sc.tracks, &rr[r], Xe, ok);
        if (rr[r].st == MVG_OK) {
            rr[r].d1 = delta1(np, Xe, sc.X, ok);
            nok++;
        } else {
            bad++;
        }
        fprintf(stderr, "  run %d: %s %.3f s, peak %.1f MB, Delta1 %.3e, RMS %.3f px\n", r,
                mvg_status_name(rr[r].st), rr[r].total, (double)rr[r].peak / 1048576.0, rr[r].d1,
                rr[r].rms);
    }
    printf("  %-14s %10s %7s\n", "stage", "median s", "calls");
    for (k = 0; k < NB; k++) {
        for (r = 0; r < reps; r++) col[r] = rr[r].acc[k];
        if (bucket_name[k][0] == '-') continue;
        printf("  %-14s %10.4f %7d\n", bucket_name[k], median(col, reps), rr[0].calls[k]);
    }
    for (r = 0; r < reps; r++) col[r] = rr[r].total;
    qsort(col, (size_t)reps, sizeof *col, cmp_d);
    printf("  %-14s %10.4f   (min %.4f, max %.4f)\n", "total", median(col, reps), col[0],
           col[reps - 1]);
    {
        size_t pk = 0;
        for (r = 0; r < reps; r++)
            if (rr[r].peak > pk) pk = rr[r].peak;
        printf("  arena: peak %.2f MB (high-water mark, largest of the runs), workspace bound %.2f MB (%.0f%% used)\n",
               (double)pk / 1048576.0, (double)rr[0].bound / 1048576.0,
               100.0 * (double)pk / (double)rr[0].bound);
    }
    {
        int n = 0;
        double m1, m2, m5;
        for (r = 0; r < reps; r++)
            if (rr[r].st == MVG_OK) col[n++] = rr[r].d1;
        m1 = median(col, n);
        n = 0;
        for (r = 0; r < reps; r++)
            if (rr[r].st == MVG_OK) col[n++] = rr[r].rms;
        m2 = median(col, n);
        n = 0;
        for (r = 0; r < reps; r++)
            if (rr[r].st == MVG_OK) col[n++] = rr[r].rms5;
        m5 = median(col, n);
        printf("  accuracy: %d/%d ok; median Delta1 %.3e, RMS reprojection %.3f px (before the final bundle: %.3f px)\n",
               nok, reps, m1, m2, m5);
    }
    printf("  (scene generation %.3f s per run, not included)\n", tgen / reps);
    fflush(stdout);
    free(rr);
    free(Xe);
    free(ok);
    free(sc.R);
    free(sc.t);
    free(sc.X);
    free(sc.C);
    free(sc.obs);
    return bad;
}

int main(int argc, char **argv)
{
    const char *scene = "all", *mname = "hartley";
    method_fn fn = NULL;
    const char *const *names = NULL;
    double sigma = 1, vis = -1;
    uint64_t seed = 1;
    int reps = 0, nv = 0, np = 0, i, bad = 0;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--method") && i + 1 < argc) mname = argv[++i];
        else if (!strcmp(argv[i], "--scene") && i + 1 < argc) scene = argv[++i];
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--sigma") && i + 1 < argc) sigma = atof(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--visible") && i + 1 < argc) vis = atof(argv[++i]);
        else if (!strcmp(argv[i], "--step-growth") && i + 1 < argc) step_growth = atof(argv[++i]);
        else if (!strcmp(argv[i], "--small-ram")) small_ram = 1;
        else if (!strcmp(argv[i], "--views") && i + 1 < argc) nv = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--points") && i + 1 < argc) np = atoi(argv[++i]);
        else {
            fprintf(stderr,
                    "usage: %s [--method NAME] [--scene small|medium|large|all] [--reps N]\n"
                    "          [--sigma S] [--seed S] [--visible DEG] [--views V --points P]\n"
                    "          [--step-growth G] [--small-ram]\n", argv[0]);
            return 2;
        }
    }
    for (i = 0; i < (int)(sizeof methods / sizeof methods[0]); i++)
        if (!strcmp(methods[i].name, mname)) {
            fn = methods[i].fn;
            names = methods[i].stages;
        }
    if (!fn) {
        fprintf(stderr, "unknown method '%s' (available:", mname);
        for (i = 0; i < (int)(sizeof methods / sizeof methods[0]); i++)
            fprintf(stderr, " %s", methods[i].name);
        fprintf(stderr, ")\n");
        return 2;
    }
    printf("mvg bench_pipeline (%s precision), method %s\n",
           sizeof(mvg_real) == 8 ? "double" : "single", mname);
    if (nv > 0 && np > 0)
        bad += run_size(fn, names, mname, nv, np, reps > 0 ? reps : 3, sigma, vis < 0 ? 180 : vis, seed);
    else {
        if (!strcmp(scene, "small") || !strcmp(scene, "all"))
            bad += run_size(fn, names, mname, 15, 50, reps > 0 ? reps : 9, sigma, vis < 0 ? 180 : vis, seed);
        if (!strcmp(scene, "medium") || !strcmp(scene, "all"))
            bad += run_size(fn, names, mname, 30, 500, reps > 0 ? reps : 5, sigma, vis < 0 ? VIS_BIG : vis,
                            seed);
        if (!strcmp(scene, "large") || !strcmp(scene, "all"))
            bad += run_size(fn, names, mname, 100, 5000, reps > 0 ? reps : 3, sigma, vis < 0 ? VIS_BIG : vis,
                            seed);
    }
    return bad ? 1 : 0;
}

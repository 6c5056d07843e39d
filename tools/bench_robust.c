/* tools/bench_robust.c - the pipeline on tracks with gross mismatches
 * (issue 16, Benchmark section; `make bench-robust`).
 *
 *   bench_robust [--runs N] [--fractions 0,0.05,...] [--method hartley|factorization|both]
 *                [--sigma S] [--seed S] [--views V --points P] [--verbose]
 *
 * Scenes: Hartley's Table 2 (mvg_synth_options_table2: 15 views x 50
 * points, sigma 1 px).  A fraction f of the observations is replaced by a
 * point drawn uniformly from its view's image box (the bounding box of
 * the view's clean observations), from a generator seeded apart from the
 * scene's, so the scene and the set of mismatches are fixed by the seed.
 * For each run:
 *   Delta1   RMS 3-D error of the reconstructed points (Horn similarity,
 *            units of the ball radius) against the truth;
 *   Delta1*  the inlier-only maximum-likelihood optimum: the stage-6
 *            bundle (mvg_recon_euclidean_ba) started from the truth on the
 *            clean observations only, its Delta1;
 *   ratio    Delta1 / Delta1*;
 *   outlier precision / recall of the result's obs_inlier against the
 *            known mismatches (an observation of a view left out counts as
 *            flagged);
 *   time     wall time of the reconstruction, against the clean run's
 *            (fraction 0) median.
 * Per fraction: success rate, median and worst ratio, precision, recall,
 * median time ratio.  Success: MVG_OK with every view but those left out
 * for too few inliers.  Not a timed test: the machine is shared.
 * Diagnostics from the environment: BR_DEBUG=1 prints the stage-1 report
 * of each run, BR_NOROBUST=1 runs with o.proj.robust = 0, BR_ORACLE=1
 * drops the moved corners of the house before the run (the inlier-only
 * comparison of docs/bench/robust.md).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include "mvg.h"
#include "mvg/tracks_io.h"

#define MAXV 64
#define MAXP 2048
#define MAXF 16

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
        fprintf(stderr, "bench_robust: out of memory (%zu bytes)\n", n);
        exit(1);
    }
    return p;
}

static double delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok)
{
    mvg_real *A = xmalloc((size_t)m * 3 * sizeof(mvg_real)), *B = xmalloc((size_t)m * 3 * sizeof(mvg_real));
    mvg_real rms = -1;
    void *buf = xmalloc(mvg_horn_workspace());
    mvg_arena a;
    int j, n = 0, k;
    for (j = 0; j < m; j++) {
        if (ok && !ok[j]) continue;
        for (k = 0; k < 3; k++) {
            A[3 * n + k] = Xe[3 * j + k];
            B[3 * n + k] = Xt[3 * j + k];
        }
        n++;
    }
    mvg_arena_init(&a, buf, mvg_horn_workspace());
    if (n < 3 || mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE, NULL, NULL, NULL, &rms, &a) != MVG_OK)
        rms = -1;
    free(A);
    free(B);
    free(buf);
    return (double)rms;
}

typedef struct scene {
    mvg_synth_options so;
    mvg_real K[9], R[9 * MAXV], t[3 * MAXV], X[3 * MAXP];
    mvg_obs *obs;
    unsigned char *bad;        /* [n_obs] 1 = a mismatch */
    mvg_tracks tracks;
} scene;

/* Table-2 scene of seed s with fraction f of mismatches */
static int make_scene(scene *sc, const mvg_synth_options *so, uint64_t s, double f)
{
    mvg_synth_scene ss;
    mvg_rng rng, rm;
    int k, v;
    memset(&ss, 0, sizeof ss);
    sc->so = *so;
    ss.R = sc->R;
    ss.t = sc->t;
    ss.X = sc->X;
    ss.obs = sc->obs;
    mvg_rng_seed(&rng, s);
    if (mvg_synth_generate(so, &rng, &ss) != MVG_OK) return 0;
    memcpy(sc->K, ss.K, sizeof sc->K);
    sc->tracks = ss.tracks;
    mvg_rng_seed(&rm, s ^ 0x9e3779b97f4a7c15ull);
    for (v = 0; v < so->n_views; v++) {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (k = 0; k < sc->tracks.n_obs; k++) {
            const mvg_obs *o = &sc->obs[k];
            if (o->view != v) continue;
            if (o->x < x0) x0 = o->x;
            if (o->x > x1) x1 = o->x;
            if (o->y < y0) y0 = o->y;
            if (o->y > y1) y1 = o->y;
        }
        for (k = 0; k < sc->tracks.n_obs; k++) {
            mvg_obs *o = &sc->obs[k];
            if (o->view != v) continue;
            sc->bad[k] = (double)mvg_rng_uniform(&rm) < f;
            if (sc->bad[k]) {
                o->x = (mvg_real)(x0 + (x1 - x0) * (double)mvg_rng_uniform(&rm));
                o->y = (mvg_real)(y0 + (y1 - y0) * (double)mvg_rng_uniform(&rm));
            } else {
                (void)mvg_rng_uniform(&rm);
                (void)mvg_rng_uniform(&rm);
            }
        }
    }
    return 1;
}

/* Delta1*: the stage-6 bundle from the truth (view 0 frame) on the clean
 * observations */
static double optimum(const scene *sc)
{
    int nv = sc->so.n_views, np = sc->so.n_points, i, j, k, n = 0;
    mvg_real *Rg = xmalloc(9 * (size_t)nv * sizeof(mvg_real)), *tg = xmalloc(3 * (size_t)nv * sizeof(mvg_real));
    mvg_real *Xg = xmalloc(3 * (size_t)np * sizeof(mvg_real));
    unsigned char *vok = xmalloc((size_t)nv), *pok = xmalloc((size_t)np);
    mvg_obs *ob = xmalloc((size_t)sc->tracks.n_obs * sizeof(mvg_obs));
    mvg_tracks tc;
    mvg_euclidean e;
    mvg_recon_ebundle_options eo;
    mvg_recon_ebundle_report er;
    const mvg_real *R0 = sc->R, *t0 = sc->t;
    mvg_arena a;
    void *buf;
    size_t need;
    double d = -1;
    for (k = 0; k < sc->tracks.n_obs; k++)
        if (!sc->bad[k]) ob[n++] = sc->obs[k];
    tc = sc->tracks;
    tc.obs = ob;
    tc.n_obs = n;
    memset(&e, 0, sizeof e);
    e.n_views = nv;
    e.n_points = np;
    memcpy(e.K, sc->K, sizeof e.K);
    e.R = Rg;
    e.t = tg;
    e.X = Xg;
    e.view_ok = vok;
    e.point_ok = pok;
    for (j = 0; j < np; j++) {
        pok[j] = 1;
        for (k = 0; k < 3; k++)
            Xg[3 * j + k] = R0[3 * k] * sc->X[3 * j] + R0[3 * k + 1] * sc->X[3 * j + 1] +
                            R0[3 * k + 2] * sc->X[3 * j + 2] + t0[k];
    }
    for (i = 0; i < nv; i++) {
        vok[i] = 1;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                mvg_real s = 0;
                int l;
                for (l = 0; l < 3; l++) s += sc->R[9 * i + 3 * j + l] * R0[3 * k + l];
                Rg[9 * i + 3 * j + k] = s;
            }
        for (k = 0; k < 3; k++)
            tg[3 * i + k] = sc->t[3 * i + k] - (Rg[9 * i + 3 * k] * t0[0] + Rg[9 * i + 3 * k + 1] * t0[1] +
                                                Rg[9 * i + 3 * k + 2] * t0[2]);
    }
    for (k = 0; k < 9; k++) Rg[k] = (k % 4 == 0) ? 1 : 0;
    for (k = 0; k < 3; k++) tg[k] = 0;
    mvg_recon_ebundle_options_default(&eo);
    eo.covariance = 0;
    need = mvg_recon_euclidean_ba_workspace(&tc, &eo);
    buf = xmalloc(need);
    mvg_arena_init(&a, buf, need);
    if (mvg_recon_euclidean_ba(&tc, &eo, &e, &er, &a) == MVG_OK) d = delta1(np, Xg, sc->X, pok);
    free(buf);
    free(Rg);
    free(tg);
    free(Xg);
    free(vok);
    free(pok);
    free(ob);
    return d;
}

typedef struct run {
    int ok;
    double d1, d1s, prec, rec, secs;
    int n_out, left_out;
    mvg_status st;
    unsigned warn;
} run;

static void run_one(const scene *sc, int method, run *ro)
{
    int nv = sc->so.n_views, np = sc->so.n_points, no = sc->tracks.n_obs, k;
    mvg_real *R = xmalloc(9 * (size_t)nv * sizeof(mvg_real)), *t = xmalloc(3 * (size_t)nv * sizeof(mvg_real));
    mvg_real *X = xmalloc(3 * (size_t)np * sizeof(mvg_real));
    unsigned char *vok = xmalloc((size_t)nv), *pok = xmalloc((size_t)np), *inl = xmalloc((size_t)no);
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_arena a;
    void *buf;
    size_t need;
    double t0;
    int tp = 0, fp = 0, fn = 0;
    memset(ro, 0, sizeof *ro);
    mvg_reconstruct_options_default(&o);
    o.method = method;
    if (getenv("BR_NOROBUST")) o.proj.robust = 0;
    memset(&res, 0, sizeof res);
    res.R = R;
    res.t = t;
    res.X = X;
    res.view_ok = vok;
    res.point_ok = pok;
    res.obs_inlier = inl;
    need = mvg_reconstruct_method_workspace(&sc->tracks, &o);
    buf = xmalloc(need);
    mvg_arena_init(&a, buf, need);
    t0 = now();
    ro->st = mvg_reconstruct(&sc->tracks, &o, &res, &rep, &a);
    ro->secs = now() - t0;
    ro->warn = rep.warnings;
    if (getenv("BR_DEBUG"))
        fprintf(stderr, "    proj: pair %d %d shared %d inl %d views %d points %d outl %d noise %.3f thr %.3f few %d degen %u rms %.3f\n",
                rep.proj.pair[0], rep.proj.pair[1], rep.proj.pair_shared, rep.proj.pair_inliers,
                rep.proj.n_views_ok, rep.proj.n_points_ok, rep.proj.n_outliers, (double)rep.proj.noise_px,
                (double)rep.proj.threshold_px, rep.proj.n_views_few_inliers, rep.proj.degeneracy,
                (double)rep.proj.rms_after);
    if (ro->st == MVG_OK) {
        int left = 0;
        for (k = 0; k < nv; k++) left += !vok[k];
        ro->left_out = left;
        ro->ok = 1;
        ro->d1 = delta1(np, X, sc->X, pok);
        for (k = 0; k < no; k++) {
            int flagged = !inl[k];
            if (!vok[sc->obs[k].view]) flagged = 1;
            tp += flagged && sc->bad[k];
            fp += flagged && !sc->bad[k];
            fn += !flagged && sc->bad[k];
        }
        ro->prec = tp + fp ? (double)tp / (tp + fp) : 1;
        ro->rec = tp + fn ? (double)tp / (tp + fn) : 1;
        ro->n_out = res.n_outliers;
    }
    free(buf);
    free(R);
    free(t);
    free(X);
    free(vok);
    free(pok);
    free(inl);
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(int n, double *v)
{
    if (n == 0) return NAN;
    qsort(v, (size_t)n, sizeof *v, cmp_d);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The Oxford house ($MVG_DATA/oxford-house) with fraction f of its
 * corners moved to a uniform point of the view's image box, zero skew and
 * square pixels imposed; Delta1 against house.p3d (reflection allowed:
 * the given frame is left-handed) */
static void house(const char *data, double f, uint64_t seed, int method)
{
    char path[1024], err[512];
    mvg_tracks t;
    mvg_rng rm;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_real *R, *tt, *X, *Xt, *A, *B, rms = -1;
    unsigned char *vok, *pok, *inl, *bad;
    mvg_arena a;
    void *buf;
    size_t need;
    int k, v, j, n = 0, tp = 0, fp = 0, fn = 0;
    FILE *fh;
    double t0;
    snprintf(path, sizeof path, "%s/oxford-house/house.nview-corners", data);
    if (mvg_tracks_load(path, &t, err, sizeof err) != MVG_OK) {
        printf("house %2.0f%%: skipped (%s)\n", 100 * f, err);
        return;
    }
    bad = xmalloc((size_t)t.n_obs);
    mvg_rng_seed(&rm, seed ^ 0x5851f42d4c957f2dull);
    for (v = 0; v < t.n_views; v++) {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (k = 0; k < t.n_obs; k++) {
            const mvg_obs *ob = &t.obs[k];
            if (ob->view != v) continue;
            if (ob->x < x0) x0 = ob->x;
            if (ob->x > x1) x1 = ob->x;
            if (ob->y < y0) y0 = ob->y;
            if (ob->y > y1) y1 = ob->y;
        }
        for (k = 0; k < t.n_obs; k++) {
            mvg_obs *ob = (mvg_obs *)&t.obs[k];
            mvg_real ux, uy;
            if (ob->view != v) continue;
            bad[k] = (double)mvg_rng_uniform(&rm) < f;
            ux = mvg_rng_uniform(&rm);
            uy = mvg_rng_uniform(&rm);
            if (bad[k]) {
                ob->x = (mvg_real)(x0 + (x1 - x0) * (double)ux);
                ob->y = (mvg_real)(y0 + (y1 - y0) * (double)uy);
            }
        }
    }
    if (getenv("BR_ORACLE")) {        /* experiment: the mismatched corners dropped */
        int m = 0;
        mvg_obs *ob = (mvg_obs *)t.obs;
        for (k = 0; k < t.n_obs; k++)
            if (!bad[k]) { ob[m] = ob[k]; bad[m++] = 0; }
        t.n_obs = m;
    }
    R = xmalloc(9 * (size_t)t.n_views * sizeof(mvg_real));
    tt = xmalloc(3 * (size_t)t.n_views * sizeof(mvg_real));
    X = xmalloc(3 * (size_t)t.n_tracks * sizeof(mvg_real));
    Xt = xmalloc(3 * (size_t)t.n_tracks * sizeof(mvg_real));
    A = xmalloc(3 * (size_t)t.n_tracks * sizeof(mvg_real));
    B = xmalloc(3 * (size_t)t.n_tracks * sizeof(mvg_real));
    vok = xmalloc((size_t)t.n_views);
    pok = xmalloc((size_t)t.n_tracks);
    inl = xmalloc((size_t)t.n_obs);
    mvg_reconstruct_options_default(&o);
    o.method = method;
    o.flags = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS;
    memset(&res, 0, sizeof res);
    res.R = R;
    res.t = tt;
    res.X = X;
    res.view_ok = vok;
    res.point_ok = pok;
    res.obs_inlier = inl;
    need = mvg_reconstruct_method_workspace(&t, &o);
    buf = xmalloc(need);
    mvg_arena_init(&a, buf, need);
    t0 = now();
    {
        mvg_status st = mvg_reconstruct(&t, &o, &res, &rep, &a);
        double secs = now() - t0;
        snprintf(path, sizeof path, "%s/oxford-house/house.p3d", data);
        fh = fopen(path, "r");
        if (st == MVG_OK && fh) {
            for (j = 0; j < t.n_tracks; j++) {
                double x, y, z;
                if (fscanf(fh, "%lf %lf %lf", &x, &y, &z) != 3) break;
                Xt[3 * j] = (mvg_real)x;
                Xt[3 * j + 1] = (mvg_real)y;
                Xt[3 * j + 2] = (mvg_real)z;
            }
            for (j = 0; j < t.n_tracks; j++) {
                if (!pok[j]) continue;
                for (k = 0; k < 3; k++) {
                    A[3 * n + k] = X[3 * j + k];
                    B[3 * n + k] = Xt[3 * j + k];
                }
                n++;
            }
            {
                void *hb = xmalloc(mvg_horn_workspace());
                mvg_arena ha;
                mvg_arena_init(&ha, hb, mvg_horn_workspace());
                if (mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE | MVG_HORN_REFLECT, NULL, NULL, NULL, &rms, &ha) != MVG_OK)
                    rms = -1;
                free(hb);
            }
            for (k = 0; k < t.n_obs; k++) {
                int flagged = !inl[k] || !vok[t.obs[k].view];
                tp += flagged && bad[k];
                fp += flagged && !bad[k];
                fn += !flagged && bad[k];
            }
        }
        if (fh) fclose(fh);
        if (getenv("BR_DEBUG")) {
            int nvok = 0;
            for (k = 0; k < t.n_views; k++) nvok += vok[k];
            fprintf(stderr, "    house: views %d rms6 %.3f rms5 %.3f p2e %.3g warn 0x%x readmitted %d proj outl %d pair %d %d kinf %.3g\n", nvok,
                    (double)rep.rms_stage6, (double)rep.rms_stage5, (double)rep.p2e_cost, rep.warnings, rep.n_readmitted,
                    rep.proj.n_outliers, rep.proj.pair[0], rep.proj.pair[1], (double)rep.kinf_null_ratio);
        }
        printf("house %2.0f%% moved: %s, Delta1 %.4f (clean, these flags: 0.080), k_u %.1f k_v %.1f, "
               "outliers %d (precision %.3f recall %.3f), noise %.2f px, threshold %.2f px, %.2f s\n",
               100 * f, mvg_status_name(st), (double)rms, (double)res.K[0], (double)res.K[4], res.n_outliers,
               tp + fp ? (double)tp / (tp + fp) : 1.0, tp + fn ? (double)tp / (tp + fn) : 1.0,
               (double)res.noise_px, (double)res.threshold_px, secs);
    }
    free(buf); free(R); free(tt); free(X); free(Xt); free(A); free(B);
    free(vok); free(pok); free(inl); free(bad);
    mvg_tracks_free(&t);
}

int main(int argc, char **argv)
{
    double fr[MAXF] = {0, 0.05, 0.10, 0.20, 0.30, 0.40};
    int nf = 6, runs = 20, i, mi, verbose = 0, views = 0, points = 0, do_house = 1;
    const char *data = getenv("MVG_DATA") ? getenv("MVG_DATA") : "../shared/data";
    int methods[2] = {MVG_RECON_METHOD_HARTLEY, MVG_RECON_METHOD_FACTORIZATION}, nm = 2, m0 = 0;
    double sigma = 1;
    uint64_t seed = 1;
    static const char *mname[2] = {"hartley", "factorization"};
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--runs") && i + 1 < argc) runs = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--sigma") && i + 1 < argc) sigma = atof(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--views") && i + 1 < argc) views = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--points") && i + 1 < argc) points = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--verbose")) verbose = 1;
        else if (!strcmp(argv[i], "--no-house")) do_house = 0;
        else if (!strcmp(argv[i], "--method") && i + 1 < argc) {
            const char *m = argv[++i];
            if (!strcmp(m, "hartley")) nm = 1, m0 = 0;
            else if (!strcmp(m, "factorization")) nm = 1, m0 = 1;
            else if (!strcmp(m, "both")) nm = 2, m0 = 0;
            else { fprintf(stderr, "bench_robust: unknown method %s\n", m); return 2; }
        } else if (!strcmp(argv[i], "--fractions") && i + 1 < argc) {
            char *p = argv[++i];
            nf = 0;
            while (*p && nf < MAXF) {
                fr[nf++] = strtod(p, &p);
                if (*p == ',') p++;
            }
        } else {
            fprintf(stderr, "usage: bench_robust [--runs N] [--fractions a,b,...] [--method hartley|factorization|both]"
                            " [--sigma S] [--seed S] [--views V --points P] [--verbose]\n");
            return 2;
        }
    }
    if (runs < 1 || nf < 1) return 2;
    printf("bench_robust: Table-2 scenes (%s), sigma %g px, %d seeds from %llu; mismatches uniform in the view's image box\n",
           views ? "custom size" : "15 views x 50 points", sigma, runs, (unsigned long long)seed);
    for (mi = m0; mi < m0 + nm; mi++) {
        double clean_secs = NAN;
        printf("\nmethod %s\n", mname[mi]);
        printf("%9s %8s %12s %12s %12s %10s %10s %10s %9s\n", "mismatch", "success", "Delta1* med",
               "D1/D1* med", "D1/D1* worst", "precision", "recall", "outliers", "time/clean");
        for (i = 0; i < nf; i++) {
            double *ratio = xmalloc((size_t)runs * sizeof(double)), *secs = xmalloc((size_t)runs * sizeof(double));
            double *ds = xmalloc((size_t)runs * sizeof(double)), *pr = xmalloc((size_t)runs * sizeof(double));
            double *rc = xmalloc((size_t)runs * sizeof(double)), *no = xmalloc((size_t)runs * sizeof(double));
            double worst = 0;
            int r, nok = 0, ns = 0;
            for (r = 0; r < runs; r++) {
                scene sc;
                mvg_synth_options so;
                run ro;
                double d1s;
                mvg_synth_options_table2(&so);
                so.sigma = (mvg_real)sigma;
                if (views > 0) so.n_views = views;
                if (points > 0) so.n_points = points;
                if (so.n_views > MAXV || so.n_points > MAXP) { fprintf(stderr, "too large\n"); return 2; }
                sc.obs = xmalloc((size_t)so.n_views * (size_t)so.n_points * sizeof(mvg_obs));
                sc.bad = xmalloc((size_t)so.n_views * (size_t)so.n_points);
                if (!make_scene(&sc, &so, seed + (uint64_t)r, fr[i])) return 1;
                d1s = optimum(&sc);
                run_one(&sc, methods[mi], &ro);
                secs[ns++] = ro.secs;
                if (verbose)
                    fprintf(stderr, "  f %.2f seed %llu: %s d1 %.3e d1* %.3e prec %.3f rec %.3f outliers %d left %d warn 0x%x %.3f s\n",
                            fr[i], (unsigned long long)(seed + (uint64_t)r), mvg_status_name(ro.st), ro.d1, d1s,
                            ro.prec, ro.rec, ro.n_out, ro.left_out, ro.warn, ro.secs);
                if (ro.ok && ro.d1 >= 0 && d1s > 0) {
                    ratio[nok] = ro.d1 / d1s;
                    if (ratio[nok] > worst) worst = ratio[nok];
                    ds[nok] = d1s;
                    pr[nok] = ro.prec;
                    rc[nok] = ro.rec;
                    no[nok] = ro.n_out;
                    nok++;
                }
                free(sc.obs);
                free(sc.bad);
            }
            {
                double ms = median(ns, secs);
                if (i == 0 && fr[0] == 0) clean_secs = ms;
                printf("%8.0f%% %5d/%-2d %12.3e %12.3f %12.3f %10.3f %10.3f %10.1f %9.2f\n", 100 * fr[i], nok, runs,
                       median(nok, ds), median(nok, ratio), nok ? worst : NAN, median(nok, pr), median(nok, rc),
                       median(nok, no), ms / clean_secs);
            }
            free(ratio);
            free(secs);
            free(ds);
            free(pr);
            free(rc);
            free(no);
        }
        if (do_house) {
            house(data, 0, seed, methods[mi]);
            house(data, 0.10, seed, methods[mi]);
            house(data, 0.20, seed, methods[mi]);
        }
    }
    return 0;
}

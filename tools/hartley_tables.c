/* tools/hartley_tables.c - reproduce Hartley's experiments (§11): Table 1
 * (three views), Table 2 (15 views of 50 points) and the Oxford house, with
 * the project's scene generator and mvg_reconstruct_uncalibrated.
 *
 *   hartley_tables [--table 1|2|house|all] [--runs N] [--seed S] [--data DIR]
 *                  [--svg FILE]
 *
 * Columns as in the paper: estimated p_u, p_v, k_v, skew, k_u/k_v (medians),
 * Delta_1 (RMS 3-D error after Horn alignment with scale), Delta_2 (RMS
 * pixel residual after stage 5), Delta_3 (after stage 6), plus Delta_1* (the
 * stage-6 bundle adjustment started from the ground truth: the maximum-
 * likelihood optimum), each as median and 90th percentile over N scenes.
 * --svg FILE also draws Delta_1 against sigma (log-log) for the tables run:
 * our median with its 90th percentile, the optimum Delta_1* and, for
 * Table 2, the paper's values.
 * HT_TRUTH=1 adds, under each house run, the chosen model's bundle started
 * from the given cameras and points, on the run's inliers and on every
 * observation (its cost, K and Delta_1).
 * HT_VERBOSE=1 prints one line per run (stderr); HT_BASINS=1 adds, under
 * each Table-1 row, the three-view basins' lines (basins_run: each scene
 * run again with and without the modulus starts, and the enumeration
 * timed alone).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include "mvg/recon.h"
#include "mvg/synth.h"
#include "mvg/tracks_io.h"
#include "mvg/horn.h"
#include "mvg/camera.h"
/* the three-view basins' column times the enumeration itself (private) */
#include "../src/recon/recon_internal.h"

#define MAXV 16
#define MAXP 64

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

/* q-quantile (0..1) of n values (sorted copy) */
static double quant(const double *v, int n, double q)
{
    double *s;
    double r;
    int i;
    if (n <= 0) return NAN;
    s = (double *)malloc((size_t)n * sizeof *s);
    memcpy(s, v, (size_t)n * sizeof *s);
    qsort(s, (size_t)n, sizeof *s, cmp_d);
    i = (int)floor(q * (n - 1) + 0.5);
    r = s[i];
    free(s);
    return r;
}

typedef struct arena_buf {
    void *buf;
    size_t cap;
} arena_buf;

static mvg_arena *get_arena(arena_buf *b, size_t need, mvg_arena *a)
{
    if (need > b->cap) {
        free(b->buf);
        b->buf = malloc(need);
        b->cap = need;
        if (!b->buf) {
            fprintf(stderr, "out of memory (%zu bytes)\n", need);
            exit(1);
        }
    }
    mvg_arena_init(a, b->buf, b->cap);
    return a;
}

/* Delta_1: RMS distance of the (reconstructed -> true) points after the
 * least-squares similarity (Horn with scale) */
static double delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok,
                     int flags, arena_buf *ab)
{
    mvg_real *A = (mvg_real *)malloc((size_t)m * 3 * sizeof(mvg_real));
    mvg_real *B = (mvg_real *)malloc((size_t)m * 3 * sizeof(mvg_real));
    mvg_real rms = -1;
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
    get_arena(ab, mvg_horn_workspace(), &a);
    if (mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE | flags, NULL, NULL, NULL, &rms, &a) != MVG_OK)
        rms = -1;
    free(A);
    free(B);
    return (double)rms;
}

static void print_calib(const mvg_reconstruct_report *rep);

typedef struct run_out {
    int ok, optimum, model;   /* model: the calibration model chosen (flags) */
    double pu, pv, kv, skew, ratio, d1, d2, d3, d1s, secs;
    double c, cs;             /* final costs (px^2): the run's, the reference's */
} run_out;

/* mvg_reconstruct_uncalibrated of t under o into the caller's arrays
 * (res cleared and pointed at Re, te, Xe, vok, pok), on an arena of the
 * queried size from ab; *secs its wall time */
static mvg_status ht_reconstruct(const mvg_tracks *t, const mvg_reconstruct_options *o,
                                 mvg_real *Re, mvg_real *te, mvg_real *Xe, unsigned char *vok,
                                 unsigned char *pok, mvg_reconstruct_result *res,
                                 mvg_reconstruct_report *rep, arena_buf *ab, double *secs)
{
    mvg_arena a;
    mvg_status st;
    double t0;
    memset(res, 0, sizeof *res);
    res->R = Re;
    res->t = te;
    res->X = Xe;
    res->view_ok = vok;
    res->point_ok = pok;
    t0 = now();
    st = mvg_reconstruct_uncalibrated(t, o, res, rep,
                                      get_arena(ab, mvg_reconstruct_uncalibrated_workspace(t, o), &a));
    *secs = now() - t0;
    return st;
}

static void run_scene(const mvg_synth_options *so, uint64_t seed, arena_buf *ab, run_out *ro)
{
    static mvg_real R[9 * MAXV], t[3 * MAXV], X[3 * MAXP], Re[9 * MAXV], te[3 * MAXV],
        Xe[3 * MAXP], Rg[9 * MAXV], tg[3 * MAXV], Xg[3 * MAXP];
    static mvg_obs obs[MAXV * MAXP];
    static unsigned char vok[MAXV], pok[MAXP], vokg[MAXV], pokg[MAXP];
    mvg_synth_scene sc;
    mvg_rng rng;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_arena a;
    mvg_status st;
    int i, j, k, n_ref_obs = -1;

    memset(ro, 0, sizeof *ro);
    memset(&sc, 0, sizeof sc);
    sc.R = R;
    sc.t = t;
    sc.X = X;
    sc.obs = obs;
    mvg_rng_seed(&rng, seed);
    if (mvg_synth_generate(so, &rng, &sc) != MVG_OK) return;
    mvg_reconstruct_options_default(&o);
    st = ht_reconstruct(&sc.tracks, &o, Re, te, Xe, vok, pok, &res, &rep, ab, &ro->secs);
    if (st == MVG_OK) {
        ro->ok = 1;
        ro->pu = (double)res.K[2];
        ro->pv = (double)res.K[5];
        ro->kv = (double)res.K[4];
        ro->skew = (double)res.K[1];
        ro->ratio = (double)(res.K[0] / res.K[4]);
        ro->d1 = delta1(so->n_points, Xe, X, pok, 0, ab);
        ro->d2 = (double)rep.rms_stage5;
        ro->d3 = (double)rep.rms_stage6;
        ro->model = rep.calib_model;
        ro->c = (double)rep.ebundle.rms_after * (double)rep.ebundle.rms_after * rep.ebundle.n_obs_used;
    }
    /* Delta_1*: the stage-6 bundle from the ground truth (view 0 frame) */
    {
        mvg_euclidean e;
        mvg_recon_ebundle_options eo;
        mvg_recon_ebundle_report er;
        mvg_real R0[9], t0v[3];
        memset(&e, 0, sizeof e);
        e.n_views = so->n_views;
        e.n_points = so->n_points;
        memcpy(e.K, sc.K, sizeof e.K);
        e.R = Rg;
        e.t = tg;
        e.X = Xg;
        e.view_ok = vokg;
        e.point_ok = pokg;
        memcpy(R0, R, sizeof R0);
        memcpy(t0v, t, sizeof t0v);
        for (j = 0; j < so->n_points; j++) {
            pokg[j] = 1;
            for (k = 0; k < 3; k++)
                Xg[3 * j + k] = R0[3 * k] * X[3 * j] + R0[3 * k + 1] * X[3 * j + 1] +
                                R0[3 * k + 2] * X[3 * j + 2] + t0v[k];
        }
        for (i = 0; i < so->n_views; i++) {
            vokg[i] = 1;
            for (j = 0; j < 3; j++)
                for (k = 0; k < 3; k++) {
                    mvg_real s = 0;
                    int l;
                    for (l = 0; l < 3; l++) s += R[9 * i + 3 * j + l] * R0[3 * k + l];
                    Rg[9 * i + 3 * j + k] = s;
                }
            for (k = 0; k < 3; k++)
                tg[3 * i + k] = t[3 * i + k] - (Rg[9 * i + 3 * k] * t0v[0] +
                                                Rg[9 * i + 3 * k + 1] * t0v[1] +
                                                Rg[9 * i + 3 * k + 2] * t0v[2]);
        }
        for (k = 0; k < 9; k++) Rg[k] = (k % 4 == 0) ? 1 : 0;
        for (k = 0; k < 3; k++) tg[k] = 0;
        mvg_recon_ebundle_options_default(&eo);
        eo.covariance = 0;
        /* the reference runs to convergence: at the pipeline's 100 steps
         * some references stopped short of the optimum the pipeline had
         * reached, and "=opt" counted them as misses (docs/bench/recon.md) */
        eo.max_iter = 2000;
        /* the optimum of the model the run chose (the full K unless the
         * selection reduced it) */
        if (ro->ok) {
            eo.flags = rep.calib_model;
            eo.pp[0] = rep.calib_pp[0];
            eo.pp[1] = rep.calib_pp[1];
        }
        if (mvg_recon_euclidean_ba(&sc.tracks, &eo, &e,
                                   &er, get_arena(ab, mvg_recon_euclidean_ba_workspace(&sc.tracks, &eo), &a)) == MVG_OK) {
            ro->d1s = delta1(so->n_points, Xg, X, pokg, 0, ab);
            ro->cs = (double)er.rms_after * (double)er.rms_after * er.n_obs_used;
            n_ref_obs = er.n_obs_used;
        } else {
            ro->d1s = NAN;
        }
    }
    if (getenv("HT_VERBOSE") && ro->ok)
        fprintf(stderr, "seed %llu sigma %g: d1 %.4e d1* %.4e d3 %.4f C %.6g C* %.6g iters %d %s warn 0x%x cand %d fb %d model %s amb %d alts %d\n",
                (unsigned long long)seed, (double)so->sigma, ro->d1, ro->d1s, ro->d3, ro->c, ro->cs,
                rep.ebundle.iterations, mvg_status_name(rep.ebundle.ba_status), rep.warnings,
                rep.search.refined, rep.search.fallback, mvg_recon_calib_model_name(rep.calib_model),
                rep.ambiguous, rep.n_alt);
    if (getenv("HT_CALIB") && ro->ok) print_calib(&rep);     /* each candidate's figures */
    if (ro->ok && ro->d1s == ro->d1s)
        /* within 1% (with a floor for the noise-free rows, where both are
         * rounding errors), or at a cost no higher than the reference's on
         * the same observations: the ML optimum is the least cost, and a
         * reference from the truth can stop in a neighbouring minimum of a
         * flat valley (Table 1 sigma 2 seed 32: C 543.807 against 543.908
         * px^2, Delta1 1.078e-2 against 1.163e-2) */
        ro->optimum = fabs(ro->d1 - ro->d1s) <= 0.01 * ro->d1s + 1e-9 ||
                      (rep.ebundle.n_obs_used == n_ref_obs && ro->c <= ro->cs);
}

/* ---- three-view basins (src/recon/recon_modulus.c; issue 21) ----------
 * Per noise level: the modulus starts of each run (real and near-real roots
 * of the three modulus constraints, those inside the winning LP region),
 * the distinct candidates bundled by stage 6 and the alternatives left, the
 * runs not at the optimum and how many of them are flagged ambiguous; the
 * same scenes with the starts off (search option modulus = 0): the runs
 * whose K differs (by more than 1e-3 k_v) and the time per run, so the
 * ratio is measured in one run; and the
 * enumeration alone (64 paths) on each scene's own normalized projective
 * reconstruction, timed over BASINS_REPS calls. */
#define BASINS_REPS 20
typedef struct basins_acc {
    int n, starts_sum, starts_max, region_sum, finals_sum, finals_max, alts_sum, lost_sum;
    int miss, miss_flagged, differ;
    long steps_sum;
    double secs_on, secs_off, secs_enum;
    int n_enum;
} basins_acc;

static void basins_run(const mvg_synth_options *so, uint64_t seed, const run_out *ro,
                       arena_buf *ab, basins_acc *b)
{
    static mvg_real R[9 * MAXV], t[3 * MAXV], X[3 * MAXP], Re[9 * MAXV], te[3 * MAXV],
        Xe[3 * MAXP], P[12 * MAXV], Xh[4 * MAXP], roots[3 * MVG__MODULUS_PATHS];
    static mvg_obs obs[MAXV * MAXP];
    static unsigned char vok[MAXV], pok[MAXP], pvok[MAXV], ppok[MAXP];
    static int kinds[MVG__MODULUS_PATHS];
    mvg_synth_scene sc;
    mvg_rng rng;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_arena a;
    double t0, secs;
    mvg_real Kon[9];
    int pass, k, on_ok = 0;
    memset(&sc, 0, sizeof sc);
    sc.R = R;
    sc.t = t;
    sc.X = X;
    sc.obs = obs;
    mvg_rng_seed(&rng, seed);
    if (mvg_synth_generate(so, &rng, &sc) != MVG_OK) return;
    for (pass = 0; pass < 2; pass++) {          /* 0: as the table, 1: the starts off */
        mvg_status st;
        mvg_reconstruct_options_default(&o);
        if (pass) o.search.modulus = 0;
        st = ht_reconstruct(&sc.tracks, &o, Re, te, Xe, vok, pok, &res, &rep, ab, &secs);
        if (pass == 0) {
            b->secs_on += secs;
            if (st != MVG_OK) continue;
            on_ok = 1;
            memcpy(Kon, res.K, sizeof Kon);
            b->n++;
            k = rep.search.modulus_roots > 0 ? rep.search.modulus_roots : 0;
            b->starts_sum += k;
            if (k > b->starts_max) b->starts_max = k;
            b->region_sum += rep.search.modulus_region;
            b->finals_sum += rep.n_final_tried;
            if (rep.n_final_tried > b->finals_max) b->finals_max = rep.n_final_tried;
            b->alts_sum += rep.n_alt;
            b->lost_sum += rep.search.modulus_lost;
            if (ro->ok && !ro->optimum) {
                b->miss++;
                b->miss_flagged += rep.ambiguous != 0;
            }
            if (getenv("HT_VERBOSE"))
                fprintf(stderr, "seed %llu sigma %g basins: starts %d in region %d refined %d lost %d; finals %d alts %d amb %d%s\n",
                        (unsigned long long)seed, (double)so->sigma, rep.search.modulus_roots,
                        rep.search.modulus_region, rep.search.modulus_refined, rep.search.modulus_lost,
                        rep.n_final_tried, rep.n_alt, rep.ambiguous, ro->ok && !ro->optimum ? " MISS" : "");
        } else {
            b->secs_off += secs;
            if (st == MVG_OK && on_ok) {
                double d = 0;
                for (k = 0; k < 9; k++)
                    if (fabs((double)(res.K[k] - Kon[k])) > d) d = fabs((double)(res.K[k] - Kon[k]));
                b->differ += d > 1e-3 * (double)Kon[4];
            } else if (st != MVG_OK && on_ok) {
                b->differ++;
            }
        }
    }
    /* the enumeration alone, on the scene's projective reconstruction as
     * the pipeline sees it (normalized, signs fixed by the cheiral LP) */
    {
        mvg_recon_projective_options po;
        mvg_recon_cheiral_report cr;
        mvg_projective pr;
        mvg__modulus_report mr;
        mvg_real Ni[9], v0[3], sZ = 0;
        int j, n, np = 0, r;
        mvg_recon_projective_options_default(&po);
        memset(&pr, 0, sizeof pr);
        pr.n_views = so->n_views;
        pr.n_points = so->n_points;
        pr.P = P;
        pr.X = Xh;
        pr.view_ok = pvok;
        pr.point_ok = ppok;
        if (mvg_recon_projective(&sc.tracks, &po, &pr, NULL, NULL,
                                 get_arena(ab, mvg_recon_projective_workspace(&sc.tracks, &po), &a)) != MVG_OK)
            return;
        mvg__recon_normalize(&sc.tracks, &pr, Ni);
        if (mvg_recon_quasi_affine(&sc.tracks, &pr, v0, &cr,
                                   get_arena(ab, mvg_recon_quasi_affine_workspace(pr.n_views, pr.n_points, sc.tracks.n_obs), &a)) != MVG_OK)
            return;
        for (j = 0; j < pr.n_points; j++) {       /* the search's length: 1 / RMS |Z| */
            const mvg_real *Y = Xh + 4 * j;
            mvg_real w = v0[0] * Y[0] + v0[1] * Y[1] + v0[2] * Y[2] + Y[3];
            if (!ppok[j] || !(fabs((double)w) > 0)) continue;
            sZ += (Y[0] * Y[0] + Y[1] * Y[1] + Y[2] * Y[2]) / (w * w);
            np++;
        }
        if (np < 1 || !(sZ > 0)) return;
        sZ = 1 / (mvg_real)sqrt((double)(sZ / (mvg_real)np));
        get_arena(ab, mvg__recon_modulus_workspace(), &a);
        t0 = now();
        for (r = 0; r < BASINS_REPS; r++)
            if (mvg__recon_modulus(&pr, v0, sZ, roots, kinds, &n, &mr, &a) != MVG_OK) return;
        b->secs_enum += (now() - t0) / BASINS_REPS;
        b->steps_sum += mr.steps;
        b->n_enum++;
    }
}

static void basins_print(const basins_acc *b, int runs)
{
    if (b->n < 1) return;
    printf("       basins: modulus starts %.1f per run (max %d), %.1f in the winning LP region; stage-6 finals %.1f (max %d), alternatives %.1f; paths lost %d\n",
           (double)b->starts_sum / b->n, b->starts_max, (double)b->region_sum / b->n,
           (double)b->finals_sum / b->n, b->finals_max, (double)b->alts_sum / b->n, b->lost_sum);
    printf("       basins: not at the optimum %d, of which flagged ambiguous %d; K other than with the starts off in %d; s/run %.3f with, %.3f without (x%.2f); enumeration alone %.2f ms (%ld steps) per run over %d runs\n",
           b->miss, b->miss_flagged, b->differ, b->secs_on / runs, b->secs_off / runs,
           b->secs_off > 0 ? b->secs_on / b->secs_off : 0.0,
           b->n_enum ? 1e3 * b->secs_enum / b->n_enum : 0.0, b->n_enum ? b->steps_sum / b->n_enum : 0L,
           b->n_enum);
}

/* One table's figures per noise level, kept for the SVG plot. */
#define PLOT_MAXS 8
typedef struct plot_series {
    int n;                    /* noise levels (0: table not run)          */
    double sigma[PLOT_MAXS];
    double d1_med[PLOT_MAXS], d1_p90[PLOT_MAXS], d1s_med[PLOT_MAXS];
    double paper[PLOT_MAXS];  /* <= 0: the paper gives no value           */
} plot_series;

static void table(const char *title, const mvg_synth_options *base, const double *sig, int ns,
                  const double *paper_d1, int runs, uint64_t seed, arena_buf *ab,
                  plot_series *ps)
{
    run_out *ro = (run_out *)calloc((size_t)runs, sizeof *ro);
    double *col = (double *)malloc((size_t)runs * sizeof(double));
    int si, r;
    printf("\n%s: %d views, %d points, %d scenes per noise level (seeds %llu..%llu)\n", title,
           base->n_views, base->n_points, runs, (unsigned long long)seed,
           (unsigned long long)(seed + (uint64_t)runs - 1));
    printf("truth: p_u %.4e  p_v %.4e  k_v %.4e  skew %.4e  k_u/k_v %.4e\n", (double)base->p_u,
           (double)base->p_v, (double)base->k_v, (double)base->skew, (double)base->aspect);
    printf("%6s %7s %11s %11s %11s %11s %11s | %21s | %17s | %17s | %21s | %7s %7s\n", "sigma", "ok",
           "p_u", "p_v", "k_v", "skew", "k_u/k_v", "Delta1 med / p90", "Delta2 med / p90",
           "Delta3 med / p90", "Delta1* med / p90", "=opt", "s/run");
    for (si = 0; si < ns; si++) {
        mvg_synth_options o = *base;
        int nok = 0, nopt = 0, n, nred = 0;
        double tsum = 0, v[11];
        o.sigma = (mvg_real)sig[si];
        for (r = 0; r < runs; r++) {
            run_scene(&o, seed + (uint64_t)r, ab, &ro[r]);
            nok += ro[r].ok;
            nopt += ro[r].optimum;
            nred += ro[r].ok && ro[r].model != 0;
            tsum += ro[r].secs;
        }
        {
            int c;
            double *dst = v;
            for (c = 0; c < 11; c++) {
                n = 0;
                for (r = 0; r < runs; r++) {
                    double x;
                    if (!ro[r].ok && c != 9 && c != 10) continue;
                    switch (c) {
                    case 0: x = ro[r].pu; break;
                    case 1: x = ro[r].pv; break;
                    case 2: x = ro[r].kv; break;
                    case 3: x = ro[r].skew; break;
                    case 4: x = ro[r].ratio; break;
                    case 5: case 6: x = ro[r].d1; break;
                    case 7: x = ro[r].d2; break;
                    case 8: x = ro[r].d3; break;
                    default: x = ro[r].d1s; break;
                    }
                    if (x == x) col[n++] = x;
                }
                if (c == 6) dst[c] = quant(col, n, 0.9);
                else if (c == 10) dst[c] = quant(col, n, 0.9);
                else dst[c] = quant(col, n, 0.5);
            }
        }
        {
            double d2p90, d3p90;
            n = 0;
            for (r = 0; r < runs; r++)
                if (ro[r].ok) col[n++] = ro[r].d2;
            d2p90 = quant(col, n, 0.9);
            n = 0;
            for (r = 0; r < runs; r++)
                if (ro[r].ok) col[n++] = ro[r].d3;
            d3p90 = quant(col, n, 0.9);
            printf("%6.2f %3d/%-3d %11.4e %11.4e %11.4e %11.4e %11.4e | %10.3e %10.3e | %8.3f %8.3f | %8.3f %8.3f | %10.3e %10.3e | %3d/%-3d %7.3f\n",
                   sig[si], nok, runs, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], d2p90, v[8],
                   d3p90, v[9], v[10], nopt, runs, tsum / runs);
            if (nred)
                printf("       calibration model reduced from the full K in %d of %d runs (Delta1* and =opt: the chosen model's optimum)\n",
                       nred, nok);
        }
        if (base->n_views == 3 && getenv("HT_BASINS")) {       /* three-view basins */
            basins_acc ba;
            memset(&ba, 0, sizeof ba);
            for (r = 0; r < runs; r++) basins_run(&o, seed + (uint64_t)r, &ro[r], ab, &ba);
            basins_print(&ba, runs);
        }
        if (ps && si < PLOT_MAXS) {
            ps->sigma[si] = sig[si];
            ps->d1_med[si] = v[5];
            ps->d1_p90[si] = v[6];
            ps->d1s_med[si] = v[9];
            ps->paper[si] = paper_d1 ? paper_d1[si] : 0;
            ps->n = si + 1;
        }
        if (paper_d1 && paper_d1[si] > 0) {
            const char *cmp = v[5] <= paper_d1[si] ? "at or below" : "ABOVE";
            printf("       paper Delta1 %.3e: median %s it", paper_d1[si], cmp);
            if (v[9] > paper_d1[si]) printf(" (the optimum Delta1* %.3e is itself above the paper's value)", v[9]);
            printf("\n");
        }
    }
    free(ro);
    free(col);
}

/* the calibration model's figures of a report (recon.h) */
static void print_calib(const mvg_reconstruct_report *rep)
{
    static const char *why[6] = {"forced", "determined", "a further model rejected by chi^2",
                                 "last accepted of the ladder, still weak", "the next model failed",
                                 "no model converged to a plausible K"};
    int m;
    printf("calibration model: %s (%s)", mvg_recon_calib_model_name(rep->calib_model),
           rep->calib_reason >= 0 && rep->calib_reason < 6 ? why[rep->calib_reason] : "?");
    if ((rep->calib_model & MVG_RECON_FIXED_PP) == MVG_RECON_FIXED_PP)
        printf(", principal point held at (%.1f, %.1f)", (double)rep->calib_pp[0],
               (double)rep->calib_pp[1]);
    else if (rep->calib_model & MVG_RECON_FIXED_PU)
        printf(", p_u alone held at %.1f", (double)rep->calib_pp[0]);
    else if (rep->calib_model & MVG_RECON_FIXED_PV)
        printf(", p_v alone held at %.1f", (double)rep->calib_pp[1]);
    if (rep->calib_model & MVG_RECON_FIXED_PP)
        printf("%s",
               rep->calib_pp_source == MVG_RECON_PP_OBS_BOX ? " (observations' bounding-box centre)"
               : rep->calib_pp_source == MVG_RECON_PP_IMAGE ? " (image centre)" : " (given)");
    printf("\n");
    for (m = 0; m < MVG_RECON_CALIB_MODELS; m++) {
        const mvg_recon_calib_figures *f = &rep->calib[m];
        if (!f->tried) continue;
        printf("  %-34s %s: C %.2f px^2 over %d obs, RMS %.4f, chi2 %.2f (limit %.2f), max rel sd %.3f, "
               "min corr eig %.2e, %s; weak: %s\n",
               mvg_recon_calib_model_name(f->flags), mvg_status_name(f->status), (double)f->cost,
               f->n_obs, (double)f->rms, (double)f->chi2, (double)f->chi2_limit,
               (double)f->k_rel_sd_max, (double)f->k_corr_min_eig,
               f->determined ? "determined" : "not determined",
               f->determined ? "-" : mvg_recon_k_weak_text(f->k_weak_dir));
        printf("  %-34s %s%s%s; aspect %.3g, |s|/k_u %.3g, field %.1f deg, p offset %.2f frames\n", "",
               mvg_recon_calib_verdict_text(f->verdict), f->implausible ? ": " : "",
               f->implausible ? mvg_recon_calib_implausible_text(f->implausible) : "",
               (double)f->aspect, (double)f->skew_ratio, (double)f->field_deg, (double)f->pp_offset);
    }
}

/* HT_TRUTH=1 (the house): the stage-6 bundle of the model the run chose,
 * started from the given cameras (house.NNN.P, decomposed; their mean K
 * with the model's constraints imposed) and points (house.p3d), run to
 * convergence on the run's inliers (inl) and on every observation, with
 * its cost and Delta_1: where the ML optimum of that model is, and how
 * much the robust verdicts move it (docs/bench/recon.md, session 8). */
static void house_truth(const char *dir, const mvg_tracks *t, const unsigned char *inl,
                        const mvg_reconstruct_report *rep, const mvg_real *Xt, arena_buf *ab)
{
    int nv = t->n_views, np = t->n_tracks, k, j, pass;
    mvg_real *Rg = (mvg_real *)malloc(sizeof(mvg_real) * 9 * (size_t)nv);
    mvg_real *tg = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)nv);
    mvg_real *Xg = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)np);
    unsigned char *vg = (unsigned char *)malloc((size_t)nv), *pg = (unsigned char *)malloc((size_t)np);
    mvg_obs *ob = (mvg_obs *)malloc(sizeof(mvg_obs) * (size_t)(t->n_obs > 0 ? t->n_obs : 1));
    mvg_real Kg[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    char path[1024];
    int refl = 0, ng = 0;
    for (k = 0; k < nv; k++) {
        mvg_real P[12], Kk[9], Rk[9], tk[3], C[3], sc, det;
        mvg_arena a2;
        FILE *f;
        int ok = 1;
        snprintf(path, sizeof path, "%s/house.%03d.P", dir, k);
        if (!(f = fopen(path, "r"))) break;
        for (j = 0; j < 12; j++) {
            double d;
            if (fscanf(f, "%lf", &d) != 1) ok = 0;
            P[j] = (mvg_real)d;
        }
        fclose(f);
        if (!ok || mvg_camera_decompose(P, Kk, Rk, tk, C, &sc,
                                        get_arena(ab, mvg_camera_decompose_workspace(), &a2)) != MVG_OK)
            break;
        det = Rk[0] * (Rk[4] * Rk[8] - Rk[5] * Rk[7]) - Rk[1] * (Rk[3] * Rk[8] - Rk[5] * Rk[6]) +
              Rk[2] * (Rk[3] * Rk[7] - Rk[4] * Rk[6]);
        if (det < 0) {            /* the given frame is left-handed: z flipped */
            refl = 1;
            for (j = 0; j < 3; j++) Rk[3 * j + 2] = -Rk[3 * j + 2];
        }
        for (j = 0; j < 9; j++) Kg[j] += Kk[j] / (mvg_real)nv;
        for (j = 0; j < 9; j++) Rg[9 * k + j] = Rk[j];
        for (j = 0; j < 3; j++) tg[3 * k + j] = tk[j];
        vg[k] = 1;
        ng++;
    }
    if (ng == nv) {
        if (rep->calib_model & MVG_RECON_ZERO_SKEW) Kg[1] = 0;
        if (rep->calib_model & MVG_RECON_SQUARE_PIXELS) Kg[0] = Kg[4] = (Kg[0] + Kg[4]) / 2;
        if (rep->calib_model & MVG_RECON_FIXED_PU) Kg[2] = rep->calib_pp[0];
        if (rep->calib_model & MVG_RECON_FIXED_PV) Kg[5] = rep->calib_pp[1];
        for (pass = 0; pass < 2; pass++) {
            mvg_tracks t2 = *t;
            mvg_euclidean e;
            mvg_recon_ebundle_options eo;
            mvg_recon_ebundle_report er;
            mvg_arena a;
            mvg_status st;
            int n2 = 0;
            for (k = 0; k < t->n_obs; k++)
                if (pass || !inl || inl[k]) ob[n2++] = t->obs[k];
            t2.obs = ob;
            t2.n_obs = n2;
            for (j = 0; j < np; j++) {
                Xg[3 * j] = Xt[3 * j];
                Xg[3 * j + 1] = Xt[3 * j + 1];
                Xg[3 * j + 2] = refl ? -Xt[3 * j + 2] : Xt[3 * j + 2];
                pg[j] = 1;
            }
            memset(&e, 0, sizeof e);
            e.n_views = nv;
            e.n_points = np;
            memcpy(e.K, Kg, sizeof e.K);
            e.R = Rg;
            e.t = tg;
            e.X = Xg;
            e.view_ok = vg;
            e.point_ok = pg;
            mvg_recon_ebundle_options_default(&eo);
            eo.covariance = 0;
            eo.max_iter = 2000;
            eo.flags = rep->calib_model;
            eo.pp[0] = rep->calib_pp[0];
            eo.pp[1] = rep->calib_pp[1];
            st = mvg_recon_euclidean_ba(&t2, &eo, &e, &er,
                                        get_arena(ab, mvg_recon_euclidean_ba_workspace(&t2, &eo), &a));
            printf("truth-started bundle, %s, %s (%d obs): %s, C %.3f px^2, RMS %.4f px, "
                   "K k_u %.2f s %.2f p_u %.2f k_v %.2f p_v %.2f, Delta1 %.4f\n",
                   mvg_recon_calib_model_name(rep->calib_model), pass ? "every observation" : "the run's inliers",
                   n2, mvg_status_name(st), (double)(er.rms_after * er.rms_after * (mvg_real)er.n_obs_used),
                   (double)er.rms_after, (double)e.K[0], (double)e.K[1], (double)e.K[2], (double)e.K[4],
                   (double)e.K[5], st == MVG_OK ? delta1(np, Xg, Xt, pg, MVG_HORN_REFLECT, ab) : -1.0);
            /* the bundle moved the given cameras: start the next pass from them again */
            for (k = 0; k < nv && pass == 0; k++) {
                FILE *f;
                mvg_real P[12], Kk[9], Rk[9], tk[3], C[3], sc;
                mvg_arena a2;
                snprintf(path, sizeof path, "%s/house.%03d.P", dir, k);
                if (!(f = fopen(path, "r"))) break;
                for (j = 0; j < 12; j++) {
                    double d;
                    if (fscanf(f, "%lf", &d) != 1) d = 0;
                    P[j] = (mvg_real)d;
                }
                fclose(f);
                if (mvg_camera_decompose(P, Kk, Rk, tk, C, &sc,
                                         get_arena(ab, mvg_camera_decompose_workspace(), &a2)) != MVG_OK)
                    break;
                if (refl)
                    for (j = 0; j < 3; j++) Rk[3 * j + 2] = -Rk[3 * j + 2];
                for (j = 0; j < 9; j++) Rg[9 * k + j] = Rk[j];
                for (j = 0; j < 3; j++) tg[3 * k + j] = tk[j];
                vg[k] = 1;
            }
        }
    }
    free(Rg); free(tg); free(Xg); free(vg); free(pg); free(ob);
}

static int house(const char *dir, arena_buf *ab, int flags, int auto_sel)
{
    char path[1024], err[512];
    mvg_tracks t;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_arena a;
    mvg_status st;
    mvg_real *R, *tt, *X, *vr, *Xt;
    unsigned char *vok, *pok, *inl;
    double t0;
    int k, j, nv, np;
    unsigned b;
    snprintf(path, sizeof path, "%s/house.nview-corners", dir);
    if (mvg_tracks_load(path, &t, err, sizeof err) != MVG_OK) {
        printf("\nOxford house: skipped (%s)\n", err);
        return 0;
    }
    nv = t.n_views;
    np = t.n_tracks;
    R = (mvg_real *)malloc(sizeof(mvg_real) * 9 * (size_t)nv);
    tt = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)nv);
    vr = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)nv);
    X = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)np);
    Xt = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)np);
    vok = (unsigned char *)malloc((size_t)nv);
    pok = (unsigned char *)malloc((size_t)np);
    inl = (unsigned char *)malloc((size_t)(t.n_obs > 0 ? t.n_obs : 1));
    mvg_reconstruct_options_default(&o);
    o.flags = flags;
    o.calib_auto = auto_sel;
    memset(&res, 0, sizeof res);
    res.R = R;
    res.t = tt;
    res.X = X;
    res.view_ok = vok;
    res.point_ok = pok;
    res.view_rms = vr;
    res.obs_inlier = inl;
    t0 = now();
    st = mvg_reconstruct_uncalibrated(&t, &o, &res, &rep,
                                      get_arena(ab, mvg_reconstruct_uncalibrated_workspace(&t, &o), &a));
    printf("\nOxford house (%s), %s: %d views, %d tracks, %d observations: %s (%.2f s)\n", dir,
           auto_sel && !flags ? "calibration model chosen (default)" : mvg_recon_calib_model_name(flags),
           nv, np, t.n_obs, mvg_status_name(st), now() - t0);
    if (st == MVG_OK) {
        FILE *f;
        double gK[5] = {0, 0, 0, 0, 0};
        int ng = 0;
        printf("K: k_u %.2f +- %.2f  skew %.2f +- %.2f  p_u %.2f +- %.2f  k_v %.2f +- %.2f  p_v %.2f +- %.2f\n",
               (double)res.K[0], (double)res.K_sd[0], (double)res.K[1], (double)res.K_sd[1],
               (double)res.K[2], (double)res.K_sd[2], (double)res.K[4], (double)res.K_sd[3],
               (double)res.K[5], (double)res.K_sd[4]);
        printf("RMS reprojection error %.3f px (after stage 5: %.3f px); per view:", (double)res.rms,
               (double)rep.rms_stage5);
        for (k = 0; k < nv; k++) printf(" %.2f", (double)vr[k]);
        printf("\n");
        /* K of the given cameras */
        for (k = 0; k < nv; k++) {
            mvg_real P[12], Kg[9];
            mvg_arena a2;
            int ok = 1;
            snprintf(path, sizeof path, "%s/house.%03d.P", dir, k);
            f = fopen(path, "r");
            if (!f) continue;
            for (j = 0; j < 12; j++) {
                double d;
                if (fscanf(f, "%lf", &d) != 1) ok = 0;
                P[j] = (mvg_real)d;
            }
            fclose(f);
            if (!ok) continue;
            if (mvg_camera_decompose(P, Kg, NULL, NULL, NULL, NULL,
                                     get_arena(ab, mvg_camera_decompose_workspace(), &a2)) != MVG_OK)
                continue;
            gK[0] += (double)Kg[0]; gK[1] += (double)Kg[1]; gK[2] += (double)Kg[2];
            gK[3] += (double)Kg[4]; gK[4] += (double)Kg[5];
            ng++;
        }
        if (ng)
            printf("K of the given cameras (mean of %d decompositions): k_u %.2f  skew %.2f  p_u %.2f  k_v %.2f  p_v %.2f\n",
                   ng, gK[0] / ng, gK[1] / ng, gK[2] / ng, gK[3] / ng, gK[4] / ng);
        snprintf(path, sizeof path, "%s/house.p3d", dir);
        f = fopen(path, "r");
        if (f) {
            int n = 0;
            double d1;
            for (j = 0; j < np; j++) {
                double x, y, z;
                if (fscanf(f, "%lf %lf %lf", &x, &y, &z) != 3) break;
                Xt[3 * j] = (mvg_real)x;
                Xt[3 * j + 1] = (mvg_real)y;
                Xt[3 * j + 2] = (mvg_real)z;
                n++;
            }
            fclose(f);
            if (n == np) {
                /* the given frame is left-handed (data README): allow a reflection */
                d1 = delta1(np, X, Xt, pok, MVG_HORN_REFLECT, ab);
                printf("3-D error against house.p3d after Horn alignment with scale (reflection allowed): %.4f\n", d1);
                if (getenv("HT_TRUTH")) house_truth(dir, &t, inl, &rep, Xt, ab);
            }
        }
        print_calib(&rep);
        printf("relative-rotation axis (%.3f, %.3f, %.3f), spread %.1f deg\n",
               (double)rep.common_axis[0], (double)rep.common_axis[1], (double)rep.common_axis[2],
               (double)rep.axis_spread_deg);
    }
    for (b = 1; b <= MVG_RECON_W_NO_CONV; b <<= 1)
        if (rep.warnings & b) printf("warning: %s\n", mvg_reconstruct_warning_text(b));
    if (rep.k_weak) {
        static const char *nm[5] = {"k_u", "skew", "p_u", "k_v", "p_v"};
        printf("weakly determined:");
        for (k = 0; k < 5; k++)
            if (rep.k_weak & (1u << k)) printf(" %s", nm[k]);
        printf("\n");
    }
    mvg_tracks_free(&t);
    free(R); free(tt); free(vr); free(X); free(Xt); free(vok); free(pok); free(inl);
    return 0;
}

/* Plot coordinates: log10 sigma on x, log10 Delta1 on y, over the ranges
 * of the positive values (sigma = 0 rows are left out: log scale). */
typedef struct plot_frame {
    double x0, x1, y0, y1;    /* data ranges (log10)                     */
    double L, T, W, H;        /* panel rectangle (px)                    */
} plot_frame;

static double px_x(const plot_frame *f, double s) { return f->L + (log10(s) - f->x0) / (f->x1 - f->x0) * f->W; }
static double px_y(const plot_frame *f, double d) { return f->T + f->H - (log10(d) - f->y0) / (f->y1 - f->y0) * f->H; }

static void svg_polyline(FILE *o, const plot_frame *f, const plot_series *ps, const double *y,
                         const char *colour, int dashed)
{
    int i, first = 1;
    for (i = 0; i < ps->n; i++) {
        if (!(ps->sigma[i] > 0 && y[i] > 0)) continue;
        if (first)
            fprintf(o, "<polyline fill='none' stroke='%s'%s points='", colour,
                    dashed ? " stroke-dasharray='4 3'" : "");
        fprintf(o, "%s%.1f,%.1f", first ? "" : " ", px_x(f, ps->sigma[i]), px_y(f, y[i]));
        first = 0;
    }
    if (!first) fprintf(o, "'/>\n");
    for (i = 0; i < ps->n; i++)
        if (ps->sigma[i] > 0 && y[i] > 0)
            fprintf(o, "<circle cx='%.1f' cy='%.1f' r='3' fill='%s'/>\n", px_x(f, ps->sigma[i]),
                    px_y(f, y[i]), colour);
}

static void svg_panel(FILE *o, const char *title, const plot_series *ps, double left, int runs)
{
    plot_frame f;
    int i, e;
    double lo = 1e300, hi = -1e300;
    const double *ys[4];
    ys[0] = ps->d1_med; ys[1] = ps->d1_p90; ys[2] = ps->d1s_med; ys[3] = ps->paper;
    f.x0 = 1e300; f.x1 = -1e300;
    for (i = 0; i < ps->n; i++) {
        int k;
        if (!(ps->sigma[i] > 0)) continue;
        if (log10(ps->sigma[i]) < f.x0) f.x0 = log10(ps->sigma[i]);
        if (log10(ps->sigma[i]) > f.x1) f.x1 = log10(ps->sigma[i]);
        for (k = 0; k < 4; k++)
            if (ys[k][i] > 0) {
                if (log10(ys[k][i]) < lo) lo = log10(ys[k][i]);
                if (log10(ys[k][i]) > hi) hi = log10(ys[k][i]);
            }
    }
    if (!(f.x1 > f.x0) || !(hi >= lo)) return;
    f.y0 = floor(lo); f.y1 = ceil(hi);
    if (f.y1 <= f.y0) f.y1 = f.y0 + 1;
    f.x0 -= 0.1; f.x1 += 0.1;
    f.L = left + 70; f.T = 50; f.W = 360; f.H = 300;
    fprintf(o, "<text x='%.0f' y='30' font-size='15' text-anchor='middle'>%s</text>\n",
            f.L + f.W / 2, title);
    fprintf(o, "<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='none' stroke='#444'/>\n",
            f.L, f.T, f.W, f.H);
    for (e = (int)f.y0; e <= (int)f.y1; e++) {
        double y = px_y(&f, pow(10.0, e));
        fprintf(o, "<line x1='%.0f' x2='%.0f' y1='%.1f' y2='%.1f' stroke='#ddd'/>\n", f.L, f.L + f.W, y, y);
        fprintf(o, "<text x='%.0f' y='%.1f' font-size='11' text-anchor='end'>1e%d</text>\n", f.L - 5, y + 4, e);
    }
    for (i = 0; i < ps->n; i++) {
        double x;
        if (!(ps->sigma[i] > 0)) continue;
        x = px_x(&f, ps->sigma[i]);
        fprintf(o, "<line x1='%.1f' x2='%.1f' y1='%.0f' y2='%.0f' stroke='#eee'/>\n", x, x, f.T, f.T + f.H);
        fprintf(o, "<text x='%.1f' y='%.0f' font-size='11' text-anchor='middle'>%g</text>\n", x,
                f.T + f.H + 15, ps->sigma[i]);
    }
    fprintf(o, "<text x='%.0f' y='%.0f' font-size='12' text-anchor='middle'>noise sigma (px)</text>\n",
            f.L + f.W / 2, f.T + f.H + 35);
    fprintf(o, "<text x='%.0f' y='%.0f' font-size='12' text-anchor='middle' transform='rotate(-90 %.0f %.0f)'>"
               "Delta1: RMS 3-D error after Horn alignment</text>\n",
            left + 18, f.T + f.H / 2, left + 18, f.T + f.H / 2);
    svg_polyline(o, &f, ps, ps->d1_p90, "#9ecae1", 1);
    svg_polyline(o, &f, ps, ps->d1s_med, "#31a354", 0);
    svg_polyline(o, &f, ps, ps->d1_med, "#08519c", 0);
    svg_polyline(o, &f, ps, ps->paper, "#e6550d", 0);
    {
        static const char *lab[4] = {"mvg median", "mvg 90th percentile", "optimum Delta1* (median)",
                                     "Hartley's paper"};
        static const char *col[4] = {"#08519c", "#9ecae1", "#31a354", "#e6550d"};
        int k, row = 0, nrow = 1, present[4];
        double lx = f.L + f.W - 170, ly;
        /* legend in the lower right corner, where Delta1 (growing with
         * sigma) leaves room */
        for (k = 0; k < 4; k++) {
            present[k] = 0;
            for (i = 0; i < ps->n; i++) present[k] |= ps->sigma[i] > 0 && ys[k][i] > 0;
            nrow += present[k];
        }
        ly = f.T + f.H - 16 * nrow;
        for (k = 0; k < 4; k++) {
            if (!present[k]) continue;
            fprintf(o, "<rect x='%.0f' y='%.0f' width='12' height='4' fill='%s'/>"
                       "<text x='%.0f' y='%.0f' font-size='11'>%s</text>\n",
                    lx, ly + 16 * row, col[k], lx + 18, ly + 5 + 16 * row, lab[k]);
            row++;
        }
        fprintf(o, "<text x='%.0f' y='%.0f' font-size='11'>%d scenes per noise level</text>\n",
                lx, ly + 5 + 16 * row, runs);
    }
}

/* Returns 0, or -1 with a message on stderr. */
static int write_svg(const char *path, const plot_series *t2, const plot_series *t1, int runs)
{
    FILE *o = fopen(path, "w");
    int panels = (t2->n > 0) + (t1->n > 0), x = 0;
    if (!o) {
        fprintf(stderr, "hartley_tables: cannot write %s\n", path);
        return -1;
    }
    if (!panels) panels = 1;
    fprintf(o, "<svg xmlns='http://www.w3.org/2000/svg' width='%d' height='400' "
               "font-family='sans-serif'>\n<rect width='100%%' height='100%%' fill='white'/>\n",
            460 * panels);
    if (t2->n > 0) { svg_panel(o, "Table 2: 15 views, 50 points", t2, 0, runs); x = 460; }
    if (t1->n > 0) svg_panel(o, "Table 1: 3 views, 50 points", t1, x, runs);
    fprintf(o, "</svg>\n");
    if (fclose(o) != 0) {
        fprintf(stderr, "hartley_tables: error writing %s\n", path);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const double sig2[7] = {0, 0.5, 1, 2, 4, 8, 16};
    static const double paper2[7] = {0, 8.36e-4, 1.68e-3, 3.39e-3, 6.91e-3, 1.45e-2, 3.31e-2};
    static const double sig1[5] = {0, 0.1, 0.5, 1, 2};
    const char *which = "all", *data = getenv("MVG_DATA"), *svg = NULL;
    plot_series ps1, ps2;
    char hdir[1024];
    int runs = 50, i;
    uint64_t seed = 1;
    arena_buf ab = {NULL, 0};
    mvg_synth_options o;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--table") && i + 1 < argc) which = argv[++i];
        else if (!strcmp(argv[i], "--runs") && i + 1 < argc) runs = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
        else if (!strcmp(argv[i], "--svg") && i + 1 < argc) svg = argv[++i];
        else {
            int help = !strcmp(argv[i], "--help") || !strcmp(argv[i], "-h");
            fprintf(help ? stdout : stderr,
                    "usage: %s [--table 1|2|house|all] [--runs N] [--seed S] [--data DIR] [--svg FILE]\n"
                    "  Hartley's §11 experiments: Tables 1 and 2 (N scenes per noise level,\n"
                    "  default 50) and the Oxford house; --table (default all) picks one;\n"
                    "  --seed S seeds the scenes (default 1); --data DIR holds the Oxford\n"
                    "  house (default $MVG_DATA, else ../shared/data); --svg writes Delta1\n"
                    "  against sigma beside the paper's values (default: no plot).\n",
                    argv[0]);
            return help ? 0 : 2;
        }
    }
    if (runs < 1) runs = 1;
    memset(&ps1, 0, sizeof ps1);
    memset(&ps2, 0, sizeof ps2);
    if (!data || !*data) data = "../shared/data";
    printf("mvg hartley_tables (%s precision)\n", sizeof(mvg_real) == 8 ? "double" : "single");
    if (!strcmp(which, "2") || !strcmp(which, "all")) {
        mvg_synth_options_table2(&o);
        table("Table 2 (Hartley §11.2)", &o, sig2, 7, paper2, runs, seed, &ab, &ps2);
    }
    if (!strcmp(which, "1") || !strcmp(which, "all")) {
        mvg_synth_options_table1(&o);
        table("Table 1 (Hartley §11.1; paper: residual 5.67 / 5.22 px at sigma 1 / 2)", &o, sig1,
              5, NULL, runs, seed, &ab, &ps1);
    }
    if (!strcmp(which, "house") || !strcmp(which, "all")) {
        snprintf(hdir, sizeof hdir, "%s/oxford-house", data);
        house(hdir, &ab, 0, 1);                /* the default: the model chosen */
        house(hdir, &ab, 0, 0);                /* each model forced */
        house(hdir, &ab, MVG_RECON_ZERO_SKEW, 0);
        house(hdir, &ab, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS, 0);
        house(hdir, &ab, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PU, 0);
        house(hdir, &ab, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PV, 0);
        house(hdir, &ab, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PP, 0);
    }
    free(ab.buf);
    if (svg) {
        if (write_svg(svg, &ps2, &ps1, runs) != 0) return 1;
        printf("\nplot: %s\n", svg);
    }
    return 0;
}

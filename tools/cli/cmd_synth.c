/* tools/cli/cmd_synth.c - `mvg synth`: a synthetic scene of Hartley §11. */
#include <stdlib.h>
#include <string.h>
#include "cli.h"

static void help(FILE *f)
{
    fputs("usage: mvg synth [--table1|--table2] [--views M] [--points N] [--noise SIGMA]\n"
          "                 [--seed S] [--mismatches F] [--out DIR]\n"
          "\n"
          "Writes DIR/scene.tracks (mvg track format, docs/formats.md) and\n"
          "DIR/truth.json (the true K, poses and points, in the model format that\n"
          "'mvg eval' reads).  --table2 (default) is Hartley's Table 2 set-up: 15\n"
          "views of 50 points, K with p_u 500, p_v 400, k_v 1000, skew -50,\n"
          "k_u/k_v 0.9; --table1 his Table 1 set-up (3 views, p_u 300, p_v 350,\n"
          "k_v 2500, skew 20).  --views/--points/--noise override the preset\n"
          "(defaults: --table2; the preset's 15 or 3 views and 50 points;\n"
          "--noise 0, i.e. noise-free images unless given; --seed 1;\n"
          "--mismatches 0; --out .).\n"
          "--mismatches F (0 <= F < 1) replaces each observation with probability F\n"
          "by a uniform random point of its view's image box (the extent of the\n"
          "view's observations), as a tracker's gross mismatches; truth.json then\n"
          "lists them under \"outliers\" and 'mvg eval' scores a model's verdicts.\n"
          "DIR defaults to the current directory.\n", f);
}

/* Each observation by probability f replaced by a uniform point of its
 * view's box (tools/bench_robust.c does the same); the truth's verdicts
 * (outliers, per-view and per-point inlier counts) filled in. */
static int add_mismatches(mvg_tracks *t, double f, uint64_t seed, mvg_model *m)
{
    mvg_rng r;
    int k, v, n = 0;
    unsigned char *bad = (unsigned char *)calloc((size_t)t->n_obs + 1, 1);
    if (!bad) return 1;
    mvg_rng_seed(&r, seed ^ 0x9e3779b97f4a7c15ull);
    for (v = 0; v < t->n_views; v++) {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (k = 0; k < t->n_obs; k++) {
            const mvg_obs *o = &t->obs[k];
            if (o->view != v) continue;
            if (o->x < x0) x0 = o->x;
            if (o->x > x1) x1 = o->x;
            if (o->y < y0) y0 = o->y;
            if (o->y > y1) y1 = o->y;
        }
        for (k = 0; k < t->n_obs; k++) {
            mvg_obs *o = &t->obs[k];
            double u, w;
            if (o->view != v) continue;
            bad[k] = (double)mvg_rng_uniform(&r) < f;
            u = (double)mvg_rng_uniform(&r);
            w = (double)mvg_rng_uniform(&r);
            if (!bad[k]) continue;
            o->x = (mvg_real)(x0 + (x1 - x0) * u);
            o->y = (mvg_real)(y0 + (y1 - y0) * w);
            n++;
        }
    }
    if (mvg_model_alloc_outliers(m, n) != MVG_OK) { free(bad); return 1; }
    for (v = 0; v < m->n_views; v++) m->view_inliers[v] = 0;
    for (k = 0; k < m->n_points; k++) m->point_inliers[k] = 0;
    for (k = 0, n = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        if (bad[k]) {
            m->outliers[2 * n] = o->view;
            m->outliers[2 * n++ + 1] = o->track;
        } else {
            m->view_inliers[o->view]++;
            m->point_inliers[o->track]++;
        }
    }
    free(bad);
    return 0;
}

int cmd_synth(int argc, char **argv)
{
    mvg_synth_options o;
    mvg_synth_scene sc;
    mvg_rng rng;
    mvg_model m;
    mvg_status st;
    const char *out = ".";
    char path[CLI_PATH_MAX], path2[CLI_PATH_MAX], err[CLI_PATH_MAX + 256];
    int i, n, p, seed = 1, views = -1, points = -1, rc = CLI_OK;
    double sigma = -1, mism = 0;
    mvg_synth_options_table2(&o);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (cli_is_help(a)) { help(stdout); return CLI_OK; }
        else if (!strcmp(a, "--table1")) mvg_synth_options_table1(&o);
        else if (!strcmp(a, "--table2")) mvg_synth_options_table2(&o);
        else if (!strcmp(a, "--views")) { if (cli_int("synth", a, v, 1, 100000, &views)) return CLI_USAGE; i++; }
        else if (!strcmp(a, "--points")) { if (cli_int("synth", a, v, 1, 10000000, &points)) return CLI_USAGE; i++; }
        else if (!strcmp(a, "--noise")) { if (cli_real("synth", a, v, 0, 1e6, &sigma)) return CLI_USAGE; i++; }
        else if (!strcmp(a, "--seed")) { if (cli_int("synth", a, v, 0, 2147483647, &seed)) return CLI_USAGE; i++; }
        else if (!strcmp(a, "--mismatches")) { if (cli_real("synth", a, v, 0, 0.999, &mism)) return CLI_USAGE; i++; }
        else if (!strcmp(a, "--out")) { if (!v) { fprintf(stderr, "mvg synth: --out needs a directory\n"); return CLI_USAGE; } out = v; i++; }
        else { fprintf(stderr, "mvg synth: unknown option '%s'\n", a); help(stderr); return CLI_USAGE; }
    }
    if (views > 0) o.n_views = views;
    if (points > 0) o.n_points = points;
    if (sigma >= 0) o.sigma = (mvg_real)sigma;
    st = mvg_synth_options_check(&o);
    if (st != MVG_OK) { cli_status_error("synth", "invalid scene options", st); return CLI_USAGE; }
    n = o.n_views;
    p = o.n_points;
    if (cli_path(path, sizeof path, out, "scene.tracks") || cli_path(path2, sizeof path2, out, "truth.json")) {
        fprintf(stderr, "mvg synth: --out: path too long (at most %d characters with the file names)\n",
                CLI_PATH_MAX - 1);
        return CLI_USAGE;
    }
    if (cli_mkdir(out)) { fprintf(stderr, "mvg synth: cannot create directory %s\n", out); return CLI_FAILED; }
    memset(&sc, 0, sizeof sc);
    if (mvg_model_alloc(&m, n, p, 0) != MVG_OK) { fprintf(stderr, "mvg synth: out of memory\n"); return CLI_FAILED; }
    sc.R = m.R;
    sc.t = m.t;
    sc.X = m.X;
    sc.obs = (mvg_obs *)malloc((size_t)n * (size_t)p * sizeof(mvg_obs));
    if (!sc.obs) { fprintf(stderr, "mvg synth: out of memory\n"); mvg_model_free(&m); return CLI_FAILED; }
    mvg_rng_seed(&rng, (uint64_t)seed);
    st = mvg_synth_generate(&o, &rng, &sc);
    if (st != MVG_OK) { cli_status_error("synth", "scene generation failed", st); rc = CLI_FAILED; goto done; }
    memcpy(m.K, sc.K, sizeof m.K);
    for (i = 0; i < p; i++) m.track[i] = i;
    for (i = 0; i < n; i++) { m.view_ok[i] = 1; m.view_rms[i] = (mvg_real)NAN; }
    snprintf(m.status, sizeof m.status, "truth");
    snprintf(m.message, sizeof m.message, "synthetic scene: %d views, %d points, sigma %g px, seed %d",
             n, p, (double)o.sigma, seed);
    if (mism > 0) {
        size_t L = strlen(m.message);
        if (add_mismatches(&sc.tracks, mism, (uint64_t)seed, &m)) {
            fprintf(stderr, "mvg synth: out of memory\n"); rc = CLI_FAILED; goto done;
        }
        m.noise_px = o.sigma;
        snprintf(m.message + L, sizeof m.message - L, ", %d of %d observations replaced by mismatches",
                 m.n_outliers, sc.tracks.n_obs);
    }
    if ((st = mvg_tracks_write(path, &sc.tracks, err, sizeof err)) != MVG_OK) {
        fprintf(stderr, "mvg synth: %s\n", err); rc = CLI_FAILED; goto done;
    }
    printf("wrote %s (%d views, %d tracks, %d observations", path, n, p, sc.tracks.n_obs);
    if (m.has_inliers) printf(", %d of them mismatches", m.n_outliers);
    printf(")\n");
    if ((st = mvg_model_write_json(path2, &m, err, sizeof err)) != MVG_OK) {
        fprintf(stderr, "mvg synth: %s\n", err); rc = CLI_FAILED; goto done;
    }
    printf("wrote %s\n", path2);
done:
    free(sc.obs);
    mvg_model_free(&m);
    return rc;
}

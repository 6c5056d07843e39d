/* tests/ident/ident.c - the fixed scenes of the reproducibility check
 * (issue 23, `make check-identical`).  The same source is built for every
 * target (native double and float, WebAssembly under node, Cortex-M7 and
 * Cortex-M4F under QEMU); each run prints every output of every
 * reconstruction as exact values (tests/support/digest.h), one digest line
 * per scene and one for the whole run.  tests/ident/compare.sh compares
 * the runs.  No arguments, no files: the output is stdout only.
 *
 * Scenes: Hartley §11 Tables 1 and 2 (mvg_synth_options_table1/2) at
 * sigma = 0, 1, 4 px; Table 2 with about 30% of the observations removed
 * (missing data, Hartley §6); Table 2 through Kanatani's factorization
 * route (mvg_reconstruct, MVG_RECON_METHOD_FACTORIZATION); Table 2 with
 * 10% of the observations replaced by gross mismatches, through both
 * routes (the robust stage).  Every scene runs with the default options
 * (robust on).  Add a scene to the table below and every target runs it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mvg/core.h"
#include "mvg/synth.h"
#include "mvg/recon.h"
#include "support/digest.h"

#define MAXV 15
#define MAXP 50

typedef struct scene {
    const char *name;
    int table;          /* 1 or 2 */
    double sigma;       /* px */
    unsigned seed;
    int missing;        /* remove observations (view, track) by a fixed rule */
    int method;         /* MVG_RECON_METHOD_* */
    double mismatch;    /* fraction of observations made gross mismatches */
} scene;

static const scene scenes[] = {
    {"t1-s0", 1, 0.0, 1, 0, MVG_RECON_METHOD_HARTLEY, 0},
    {"t1-s1", 1, 1.0, 2, 0, MVG_RECON_METHOD_HARTLEY, 0},
    {"t1-s4", 1, 4.0, 3, 0, MVG_RECON_METHOD_HARTLEY, 0},
    {"t2-s0", 2, 0.0, 1, 0, MVG_RECON_METHOD_HARTLEY, 0},
    {"t2-s1", 2, 1.0, 2, 0, MVG_RECON_METHOD_HARTLEY, 0},
    {"t2-s4", 2, 4.0, 3, 0, MVG_RECON_METHOD_HARTLEY, 0},
    {"t2-missing", 2, 1.0, 4, 1, MVG_RECON_METHOD_HARTLEY, 0},
    {"t2-fact", 2, 1.0, 5, 0, MVG_RECON_METHOD_FACTORIZATION, 0},
    {"t2-mismatch", 2, 1.0, 6, 0, MVG_RECON_METHOD_HARTLEY, 0.1},
    {"t2-mismatch-fact", 2, 1.0, 7, 0, MVG_RECON_METHOD_FACTORIZATION, 0.1},
};
#define NSCENES ((int)(sizeof scenes / sizeof scenes[0]))

/* large: off the target's stack */
static mvg_real sR[9 * MAXV], st[3 * MAXV], sX[3 * MAXP];
static mvg_obs sobs[MAXV * MAXP];
static mvg_real rR[9 * MAXV], rt[3 * MAXV], rC[3 * MAXV], rX[3 * MAXP], rrms[MAXV];
static unsigned char vok[MAXV], pok[MAXP], oin[MAXV * MAXP];
static int vin[MAXV];
static mvg_reconstruct_report rep;

static void out_line(void *user, const char *line)
{
    (void)user;
    fputs(line, stdout);
    fputc('\n', stdout);
}

/* the removal rule of the missing-data scene: 3 of every 10 (v, j) pairs,
 * spread so that every track keeps at least 10 of its 15 views and every
 * view 35 of its 50 points */
static int dropped(int v, int j) { return (7 * v + 3 * j) % 10 < 3; }

/* Each observation, with probability f, moved to a uniform point of its
 * view's box (the extent of that view's observations): a tracker's gross
 * mismatch.  Its own PRNG stream, after the scene's. */
static void add_mismatches(mvg_tracks *t, double f, unsigned seed)
{
    mvg_rng r;
    int v, k;
    mvg_rng_seed(&r, (uint64_t)seed * 0x9e3779b97f4a7c15u + 23u);
    for (v = 0; v < t->n_views; v++) {
        mvg_real x0 = MVG_REAL_MAX, x1 = -MVG_REAL_MAX, y0 = MVG_REAL_MAX, y1 = -MVG_REAL_MAX;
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
            mvg_real p, u, w;
            if (o->view != v) continue;
            p = mvg_rng_uniform(&r);
            u = mvg_rng_uniform(&r);
            w = mvg_rng_uniform(&r);
            if (!(p < (mvg_real)f)) continue;
            o->x = x0 + (x1 - x0) * u;
            o->y = y0 + (y1 - y0) * w;
        }
    }
}

static int run_scene(const scene *sc, uint64_t *digest)
{
    mvg_synth_options so;
    mvg_synth_scene s;
    mvg_reconstruct_options ro;
    mvg_reconstruct_result res;
    mvg_rng rng;
    mvg_arena a;
    mvg_status st_;
    dg_state d, in;
    size_t ws;
    void *buf;
    char hex[17], note[96];
    int i, k, n;

    if (sc->table == 1) mvg_synth_options_table1(&so);
    else mvg_synth_options_table2(&so);
    so.sigma = (mvg_real)sc->sigma;
    if (so.n_views > MAXV || so.n_points > MAXP) {
        printf("%s: scene larger than the driver's arrays\n", sc->name);
        return 1;
    }
    memset(&s, 0, sizeof s);
    s.R = sR;
    s.t = st;
    s.X = sX;
    s.obs = sobs;
    mvg_rng_seed(&rng, sc->seed);
    st_ = mvg_synth_generate(&so, &rng, &s);
    if (st_ != MVG_OK) {
        printf("%s: mvg_synth_generate: %s\n", sc->name, mvg_status_name(st_));
        return 1;
    }
    if (sc->missing) {
        for (i = 0, k = 0; i < s.tracks.n_obs; i++)
            if (!dropped(sobs[i].view, sobs[i].track)) sobs[k++] = sobs[i];
        s.tracks.n_obs = k;
    }
    if (sc->mismatch > 0) add_mismatches(&s.tracks, sc->mismatch, sc->seed);

    /* the input, as one hash (a difference here is the generator's) */
    dg_init(&in, sc->name, NULL, NULL);
    for (i = 0; i < s.tracks.n_obs; i++) {
        int vt[2];
        mvg_real xy[2];
        vt[0] = sobs[i].view;
        vt[1] = sobs[i].track;
        xy[0] = sobs[i].x;
        xy[1] = sobs[i].y;
        dg_ints(&in, "", -1, vt, 2);
        dg_reals(&in, "", -1, xy, 2);
    }
    dg_hex64(in.h, hex);
    n = sprintf(note, "input views=%d tracks=%d obs=%d fnv=%s", s.tracks.n_views,
                s.tracks.n_tracks, s.tracks.n_obs, hex);
    (void)n;
    dg_init(&d, sc->name, out_line, NULL);
    dg_note(&d, note);

    mvg_reconstruct_options_default(&ro);
    ro.method = sc->method;
    memset(&res, 0, sizeof res);
    memset(rR, 0, sizeof rR);
    memset(rt, 0, sizeof rt);
    memset(rC, 0, sizeof rC);
    memset(rX, 0, sizeof rX);
    memset(rrms, 0, sizeof rrms);
    memset(vok, 0, sizeof vok);
    memset(pok, 0, sizeof pok);
    memset(oin, 0, sizeof oin);
    memset(vin, 0, sizeof vin);
    memset(&rep, 0, sizeof rep);
    res.R = rR;
    res.t = rt;
    res.C = rC;
    res.X = rX;
    res.view_ok = vok;
    res.point_ok = pok;
    res.view_rms = rrms;
    res.obs_inlier = oin;
    res.view_inliers = vin;
    ws = mvg_reconstruct_method_workspace(&s.tracks, &ro);
    /* malloc is 8-aligned on wasm32 and newlib: room for the padding */
    if (ws == 0 || ws == (size_t)-1 || !(buf = malloc(ws + MVG_ALIGN - 1))) {
        printf("%s: no workspace (%lu bytes)\n", sc->name, (unsigned long)ws);
        return 1;
    }
    mvg_arena_init(&a, buf, ws + MVG_ALIGN - 1);
    st_ = mvg_reconstruct(&s.tracks, &ro, &res, &rep, &a);
    free(buf);
    dg_reconstruction(&d, st_, &res, &rep, s.tracks.n_views, s.tracks.n_tracks, s.tracks.n_obs);
    dg_hex64(d.h, hex);
    printf("%s digest %s\n", sc->name, hex);
    fflush(stdout);
    *digest = d.h;
    return 0;
}

int main(void)
{
    uint64_t all = DG_FNV_OFFSET, h;
    unsigned char b[8];
    char hex[17];
    int i, k, bad = 0;
    printf("ident real=%s bytes=%u scenes=%d\n", sizeof(mvg_real) == 4 ? "float" : "double",
           (unsigned)sizeof(mvg_real), NSCENES);
    if (mvg_build_real_size() != sizeof(mvg_real)) {
        printf("library built with another mvg_real\n");
        return 1;
    }
    for (i = 0; i < NSCENES; i++) {
        h = 0;
        if (run_scene(&scenes[i], &h)) { bad = 1; continue; }
        for (k = 0; k < 8; k++) b[k] = (unsigned char)(h >> (8 * k));
        all = dg_fnv1a(all, b, 8);
    }
    dg_hex64(all, hex);
    /* the one line: FNV-1a 64 of the scene digests (8 bytes each, LSB first) */
    printf("all digest %s\n", hex);
    printf("ident end%s\n", bad ? " (with errors)" : "");
    fflush(stdout);
    return bad;
}

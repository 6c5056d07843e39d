/* tools/fuzz/fuzz_pipeline.c - libFuzzer target: the reconstruction
 * pipeline itself, both routes (Hartley's and the factorization), on
 * tracks built from the fuzzer's bytes (issue 19).  Bounded sizes: 2 to 6
 * views, 0 to 24 tracks.  Coordinates come either from a small integer
 * grid with a fuzzed scale (so real geometry, degenerate or not, is
 * reached) or as raw IEEE bits (NaN, Inf, subnormals, huge values); an
 * observation can be left out, repeated or given an index out of range.
 * The random searches are shortened (64 RANSAC samples, 64 planes, 4
 * candidates, 1 final) so that a second covers more inputs.
 * Checks beyond the sanitizers': the status is a known one, the arena is
 * given back, its guard bytes are intact, and an MVG_OK result is finite.
 * A failing check aborts, which libFuzzer reports as a crash. */
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "mvg/recon.h"

#define FZ_MAXV 6
#define FZ_MAXT 24
#define FZ_GUARD 64

typedef struct {
    const unsigned char *p;
    size_t n;
} fz_in;

static unsigned fz_byte(fz_in *in)
{
    unsigned b;
    if (in->n == 0) return 0;
    b = *in->p++;
    in->n--;
    return b;
}

static mvg_real fz_coord(fz_in *in, mvg_real scale)
{
    unsigned tag = fz_byte(in);
    if (tag < 16) {                      /* raw bits */
        double d;
        unsigned char b[8];
        int i;
        for (i = 0; i < 8; i++) b[i] = (unsigned char)fz_byte(in);
        memcpy(&d, b, sizeof d);
        return (mvg_real)d;
    }
    return scale * (mvg_real)((int)fz_byte(in) - 128 + (int)(tag & 15) * (mvg_real)0.0625);
}

static void fz_check(int ok)
{
    if (!ok) abort();
}

static void fz_run(const mvg_tracks *t, int method, int robust)
{
    static mvg_real R[9 * FZ_MAXV], tt[3 * FZ_MAXV], X[3 * FZ_MAXT];
    static unsigned char vok[FZ_MAXV], pok[FZ_MAXT];
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_arena a;
    unsigned char *buf;
    size_t need, k;
    mvg_status st;
    mvg_reconstruct_options_default(&o);
    o.method = method;
    o.proj.robust = robust;
    /* fewer samples and candidates than the defaults: many more inputs a
     * second, the same code paths */
    o.proj.ransac_iter = 64;
    o.search.max_tries = 64;
    o.search.n_candidates = 4;
    o.n_final = 1;
    need = mvg_reconstruct_method_workspace(t, &o);
    if (need == 0 || need > ((size_t)64 << 20)) need = (size_t)1 << 16;   /* still run it */
    buf = (unsigned char *)malloc(need + 2 * FZ_GUARD);
    if (!buf) return;
    memset(buf, 0xA5, need + 2 * FZ_GUARD);
    mvg_arena_init(&a, buf + FZ_GUARD, need);
    memset(&res, 0, sizeof res);
    res.R = R;
    res.t = tt;
    res.X = X;
    res.view_ok = vok;
    res.point_ok = pok;
    st = mvg_reconstruct(t, &o, &res, &rep, &a);
    fz_check(st >= MVG_OK && st < MVG_STATUS_COUNT_);
    fz_check(a.used == 0);
    for (k = 0; k < FZ_GUARD; k++) {
        fz_check(buf[k] == 0xA5);
        fz_check(buf[FZ_GUARD + need + k] == 0xA5);
    }
    if (st == MVG_OK) {
        int i;
        for (i = 0; i < 9; i++) fz_check(isfinite(res.K[i]));
        for (i = 0; i < 9 * t->n_views; i++) fz_check(isfinite(R[i]));
        for (i = 0; i < t->n_tracks; i++)
            if (pok[i]) fz_check(isfinite(X[3 * i]) && isfinite(X[3 * i + 1]) && isfinite(X[3 * i + 2]));
    }
    free(buf);
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);
int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    static mvg_obs obs[FZ_MAXV * FZ_MAXT + 8];
    fz_in in;
    mvg_tracks t;
    mvg_real scale;
    unsigned flags;
    int nv, nt, v, j, n = 0;
    in.p = data;
    in.n = size;
    nv = 2 + (int)(fz_byte(&in) % (FZ_MAXV - 1));
    nt = (int)(fz_byte(&in) % (FZ_MAXT + 1));
    scale = (mvg_real)ldexp(1.0, (int)(fz_byte(&in) % 81) - 40);   /* 2^-40 .. 2^40 */
    flags = fz_byte(&in);
    for (v = 0; v < nv; v++)
        for (j = 0; j < nt; j++) {
            unsigned c = fz_byte(&in);
            if (c < 24) continue;                          /* missing */
            obs[n].view = c < 28 ? nv + (int)c : v;        /* out of range sometimes */
            obs[n].track = c >= 28 && c < 32 ? -1 : j;
            obs[n].x = fz_coord(&in, scale);
            obs[n].y = fz_coord(&in, scale);
            n++;
        }
    if (n > 0 && (flags & 1)) obs[n++] = obs[0];           /* a duplicate pair */
    t.n_views = nv;
    t.n_tracks = nt;
    t.n_obs = n;
    t.obs = obs;
    fz_run(&t, MVG_RECON_METHOD_HARTLEY, (flags & 2) != 0);
    fz_run(&t, MVG_RECON_METHOD_FACTORIZATION, (flags & 4) != 0);
    return 0;
}

/* tools/p2e_cond.c - cond(J) of mvg_recon_p2e's eq. (5) Jacobian (Hartley
 * §7) at the solution, raw and column-equilibrated, on the Table 1/2 scenes
 * of tests/recon_scene.h, exact and with relative noise on the cameras.
 * Supports the choice of normal equations in src/recon/recon_p2e.c; run by
 * `make bench-p2e-cond`, figures in docs/bench/p2esmall.md. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#define mvg_recon_p2e p2e_impl         /* wrapped below */
#ifdef P2E_OLD                         /* another version: steps and costs only */
#include P2E_OLD
#else
#include "../src/recon/recon_p2e.c"    /* the static eval and its context */
#endif
#undef mvg_recon_p2e
#include "mvg/tracks_io.h"
#include "mvg/synth.h"
#include "mvg/svd.h"
#include "../tests/recon_scene.h"

static rs_scene S;
static unsigned char buf[1 << 20];

#ifndef P2E_OLD
/* cond of J (n x m), and of J with unit columns */
static void conds(int n, int m, const mvg_real *J, double *c_raw, double *c_eq, mvg_arena *a)
{
    static mvg_real Js[6 * RS_MAXV * 8];
    mvg_real s[8];
    int i, j;
    size_t mk = mvg_arena_mark(a);
    mvg_svd(n, m, J, m, s, NULL, 0, NULL, 0, 0, a);
    *c_raw = (double)s[0] / (double)s[m - 1];
    for (j = 0; j < m; j++) {
        mvg_real nn = 0;
        for (i = 0; i < n; i++) nn += J[i * m + j] * J[i * m + j];
        nn = MVG_M(sqrt)(nn);
        for (i = 0; i < n; i++) Js[i * m + j] = J[i * m + j] / nn;
    }
    mvg_svd(n, m, Js, m, s, NULL, 0, NULL, 0, 0, a);
    *c_eq = (double)s[0] / (double)s[m - 1];
    mvg_arena_reset(a, mk);
}
#endif

/* J of eq. (5) at (K, v); 0 when it cannot be formed */
static int p2e_cond_at(const mvg_projective *pr, int flags, const mvg_real K[9],
                       const mvg_real v[3], double *cr, double *ce, mvg_arena *a)
{
#ifdef P2E_OLD
    (void)pr; (void)flags; (void)K; (void)v; (void)cr; (void)ce; (void)a;
    return 0;
#else
    mvg_real x[8], q[8], cost, JtJ[64], Jtr[8];
    p2e_ctx c;
    size_t mk = mvg_arena_mark(a);
    int ok, k;
    c.pr = pr; c.flags = flags; c.ws = a;
    c.nres = 6 * mvg__other_views(pr);
    mvg__k_to_params(K, q);
    q[5] = v[0]; q[6] = v[1]; q[7] = v[2];
    c.n_free = p2e_pack(flags, q, x);
    for (k = 0; k < 8; k++) c.sc[k] = 1;    /* J in the units of (K, v) */
    c.f = mvg_arena_reals(a, (size_t)c.nres * 10);
    if (!c.f) return 0;
    c.fp = c.f + c.nres;
    c.J = c.fp + c.nres;
    ok = p2e_eval(&c, x, &cost, JtJ, Jtr) == 0;
    if (ok) conds(c.nres, c.n_free, c.J, cr, ce, a);
    mvg_arena_reset(a, mk);
    return ok;
#endif
}

/* every call of the pipeline: count, iterations, cond(J) of the lowest cost */
static struct { int calls, iters, maxit; double cost, cr, ce, crmax, cemax; } W;
static unsigned char wbuf[1 << 20];

mvg_status mvg_recon_p2e(const mvg_projective *pr, const mvg_recon_p2e_options *o,
                         mvg_real K[9], mvg_real v[3], mvg_recon_p2e_report *rep,
                         mvg_arena *ws)
{
    mvg_recon_p2e_report r;
    mvg_status st = p2e_impl(pr, o, K, v, &r, ws);
    mvg_arena a;
    double cr, ce;
    if (rep) *rep = r;
    if (st != MVG_OK) return st;
    W.calls++;
    W.iters += r.iterations;
    if (r.iterations > W.maxit) W.maxit = r.iterations;
    mvg_arena_init(&a, wbuf, sizeof wbuf);
    if (p2e_cond_at(pr, o ? o->flags : 0, K, v, &cr, &ce, &a)) {
        if (cr > W.crmax) W.crmax = cr;
        if (ce > W.cemax) W.cemax = ce;
        if (W.calls == 1 || (double)r.final_cost < W.cost) {
            W.cost = (double)r.final_cost; W.cr = cr; W.ce = ce;
        }
    }
    return st;
}

/* the Oxford house through the whole pipeline (as tests/test_recon_pipeline.c) */
static int house(const char *dir)
{
    static mvg_real R[90], t[30], C[30], X[3 * 700], vr[10];
    static unsigned char vok[10], pok[700];
    static unsigned char abuf[64 << 20];
    char p[600], err[512];
    mvg_tracks tr;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_arena a;
    mvg_status st;
    snprintf(p, sizeof p, "%s/house.nview-corners", dir);
    if (mvg_tracks_load(p, &tr, err, sizeof err) != MVG_OK) { printf("%s\n", err); return 1; }
    memset(&res, 0, sizeof res);
    res.R = R; res.t = t; res.C = C; res.X = X;
    res.view_ok = vok; res.point_ok = pok; res.view_rms = vr;
    mvg_reconstruct_options_default(&o);
    mvg_arena_init(&a, abuf, sizeof abuf);
    st = mvg_reconstruct_uncalibrated(&tr, &o, &res, &rep, &a);
    mvg_tracks_free(&tr);
    printf("house: status %d, RMS %.3f px; %d p2e calls, %d steps (max %d); at the lowest "
           "eq. (5) cost %.3g: cond(J) %.3g, cond(Jeq) %.3g; max over calls %.3g, %.3g\n",
           (int)st, (double)res.rms, W.calls, W.iters, W.maxit, W.cost, W.cr, W.ce, W.crmax,
           W.cemax);
    return st != MVG_OK;
}

int main(int argc, char **argv)
{
    static const char *tn[2] = {"Table 1", "Table 2"};
    static const double noise[3] = {0, 1e-4, 1e-3};
    mvg_arena a;
    int tab, ni, seed;
    if (argc > 1) return house(argv[1]);
    mvg_arena_init(&a, buf, sizeof buf);
    printf("%-8s %-7s %4s %5s %10s %10s %10s %10s %5s\n", "scene", "noise", "seed", "flags",
           "cost", "K err", "cond(J)", "cond(Jeq)", "iter");
    for (tab = 0; tab < 2; tab++)
        for (ni = 0; ni < 3; ni++)
            for (seed = 1; seed <= 5; seed++) {
                mvg_synth_options o;
                mvg_recon_p2e_options po;
                mvg_recon_p2e_report rep;
                mvg_real K[9], v[3];
                mvg_rng rng;
                double cr = 0, ce = 0;
                int k, flags = seed == 5 ? MVG_RECON_ZERO_SKEW : 0;
                mvg_status st;
                if (tab == 0) mvg_synth_options_table1(&o);
                else mvg_synth_options_table2(&o);
                if (flags) o.skew = 0;
                rs_make(&S, &o, (uint64_t)(100 * tab + seed), MVG_R(1e-3));
                mvg_rng_seed(&rng, (uint64_t)seed);
                for (k = 12; k < 12 * S.n; k++)
                    S.P[k] *= 1 + (mvg_real)noise[ni] * mvg_rng_gauss(&rng);
                for (k = 0; k < 9; k++) K[k] = S.K[k];
                K[0] *= MVG_R(1.05); K[2] -= 25; K[4] *= MVG_R(0.96); K[5] += 15;
                for (k = 0; k < 3; k++) v[k] = S.v[k] * MVG_R(1.1);
                mvg_recon_p2e_options_default(&po);
                po.flags = flags;
                st = mvg_recon_p2e(&S.pr, &po, K, v, &rep, &a);
                if (st != MVG_OK) { printf("p2e failed %d\n", (int)st); continue; }
                p2e_cond_at(&S.pr, flags, K, v, &cr, &ce, &a);
                printf("%-8s %-7.0e %4d %5d %10.3g %10.3g %10.3g %10.3g %5d\n", tn[tab], noise[ni],
                       seed, flags, (double)rep.final_cost, rs_k_err(K, S.K), cr, ce, rep.iterations);
            }
    return 0;
}

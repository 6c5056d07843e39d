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
#ifdef P2E_PUBLIC_ONLY            /* report only (e.g. against an older library) */
#include "mvg/recon.h"
#else
#include "../src/recon/recon_p2e.c"    /* the static eval and its context */
#endif
#include "mvg/synth.h"
#include "mvg/svd.h"
#include "../tests/recon_scene.h"

static rs_scene S;
static unsigned char buf[1 << 20];

#ifndef P2E_PUBLIC_ONLY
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

int main(void)
{
    static const char *tn[2] = {"Table 1", "Table 2"};
    static const double noise[3] = {0, 1e-4, 1e-3};
    mvg_arena a;
    int tab, ni, seed;
    mvg_arena_init(&a, buf, sizeof buf);
    printf("%-8s %-7s %4s %5s %10s %10s %10s %10s %5s\n", "scene", "noise", "seed", "flags",
           "cost", "K err", "cond(J)", "cond(Jeq)", "iter");
    for (tab = 0; tab < 2; tab++)
        for (ni = 0; ni < 3; ni++)
            for (seed = 1; seed <= 5; seed++) {
                mvg_synth_options o;
                mvg_recon_p2e_options po;
                mvg_recon_p2e_report rep;
                mvg_real K[9], v[3], x[8], q[8], cost, JtJ[64], Jtr[8];
                mvg_rng rng;
#ifdef P2E_PUBLIC_ONLY
                int c;
#else
                p2e_ctx c;
#endif
                double cr, ce;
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
#ifdef P2E_PUBLIC_ONLY
                (void)x; (void)q; (void)cost; (void)JtJ; (void)Jtr; (void)c; cr = ce = 0;
#else
                /* J at the solution */
                c.pr = &S.pr; c.flags = flags; c.ws = &a;
                c.nres = 6 * (S.n - 1);
                mvg__k_to_params(K, q);
                q[5] = v[0]; q[6] = v[1]; q[7] = v[2];
                c.n_free = p2e_pack(flags, q, x);
                c.f = mvg_arena_reals(&a, (size_t)c.nres * 10);
                c.fp = c.f + c.nres;
                c.J = c.fp + c.nres;
                if (p2e_eval(&c, x, &cost, JtJ, Jtr)) { printf("eval failed\n"); continue; }
                conds(c.nres, c.n_free, c.J, &cr, &ce, &a);
                mvg_arena_reset(&a, 0);
#endif
                printf("%-8s %-7.0e %4d %5d %10.3g %10.3g %10.3g %10.3g %5d\n", tn[tab], noise[ni],
                       seed, flags, (double)rep.final_cost, rs_k_err(K, S.K), cr, ce, rep.iterations);
            }
    return 0;
}

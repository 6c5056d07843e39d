/* embedded/tools/arena_table.c - the pipeline's arena size queries over a
 * grid of problem sizes (embedded/README.md's table and formula; make
 * arena-table).  For V views, N tracks and a visibility fraction f it
 * builds an observation list (track k seen in view v when
 * (7 v + 13 k) mod 100 < 100 f, and always in views k mod V and
 * (k + 1) mod V, so every track has two views) and prints the queries:
 *   default     mvg_reconstruct_workspace, default options
 *   small       the small-RAM options (o.proj.solver = o.ebundle.solver =
 *               MVG_BA_CG: matrix-free bundles and K covariance)
 *   fact        mvg_reconstruct_method_workspace with
 *               MVG_RECON_METHOD_FACTORIZATION (full visibility only)
 * One line per problem: "arena V N O default small fact".  The coordinates
 * are arbitrary (the queries read the pattern, not the values).  Runs
 * natively and on the emulated cores (heap of the test runtime). */
#include <stdio.h>
#include <stdlib.h>
#include "mvg/recon.h"

static mvg_obs *make(int V, int N, int pct, int *n_obs)
{
    mvg_obs *o = malloc(sizeof *o * (size_t)V * (size_t)N);
    int v, k, n = 0;
    if (!o) return NULL;
    for (k = 0; k < N; k++)
        for (v = 0; v < V; v++)
            if ((7 * v + 13 * k) % 100 < pct || v == k % V || v == (k + 1) % V) {
                o[n].view = v;
                o[n].track = k;
                o[n].x = (mvg_real)(100 + (k * 37 + v * 11) % 500);
                o[n].y = (mvg_real)(80 + (k * 53 + v * 17) % 400);
                n++;
            }
    *n_obs = n;
    return o;
}

int main(void)
{
    static const int Vs[] = {5, 10, 15, 20, 30, 50}, Ns[] = {50, 100, 200, 500, 1000};
    static const int pcts[] = {100, 67};
    size_t iv, in, ip;
    printf("arena-table %s, sizeof(void *) %u\n", mvg_version_real(), (unsigned)sizeof(void *));
    for (ip = 0; ip < sizeof pcts / sizeof pcts[0]; ip++)
        for (iv = 0; iv < sizeof Vs / sizeof Vs[0]; iv++)
            for (in = 0; in < sizeof Ns / sizeof Ns[0]; in++) {
                mvg_tracks t;
                mvg_reconstruct_options o;
                size_t d, s, f = 0;
                int n_obs;
                mvg_obs *obs = make(Vs[iv], Ns[in], pcts[ip], &n_obs);
                if (!obs) { printf("arena %d %d: out of memory\n", Vs[iv], Ns[in]); continue; }
                t.n_views = Vs[iv]; t.n_tracks = Ns[in]; t.n_obs = n_obs; t.obs = obs;
                mvg_reconstruct_options_default(&o);
                d = mvg_reconstruct_workspace(&t, &o);
                if (pcts[ip] == 100) {
                    o.method = MVG_RECON_METHOD_FACTORIZATION;
                    f = mvg_reconstruct_method_workspace(&t, &o);
                    o.method = MVG_RECON_METHOD_HARTLEY;
                }
                o.proj.solver = MVG_BA_CG;
                o.ebundle.solver = MVG_BA_CG;
                s = mvg_reconstruct_workspace(&t, &o);
                printf("arena %d %d %d %lu %lu %lu\n", Vs[iv], Ns[in], n_obs,
                       (unsigned long)d, (unsigned long)s, (unsigned long)f);
                free(obs);
            }
    printf("arena-table end\n");
    return 0;
}

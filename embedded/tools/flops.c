/* embedded/tools/flops.c - native driver of the instrumented build
 * (flopcount.hpp): generates the Hartley §11 Table 2 scene (15 x 50,
 * sigma 1 px, seed 1, as the QEMU probe does), runs the workload
 * (embedded/workload.c) and prints the floating-point operations between
 * the workload's stage marks:
 *   "flops STAGE add=A mul=M div=D sqrt=S fun=F total=T"
 * EMB_LOWMEM=1 in the environment: the small-RAM options (emb_small_ram).
 * Compiled as C++ together with the library (see mk/embedded.mk). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mvg/synth.h"
#include "workload.h"

mvg_flops_t mvg_flops;
static mvg_flops_t last;
static const char *cur = "scene generation";

static void flush_stage(const char *next)
{
    mvg_flops_t d;
    d.add = mvg_flops.add - last.add;
    d.mul = mvg_flops.mul - last.mul;
    d.div = mvg_flops.div - last.div;
    d.sqrt = mvg_flops.sqrt - last.sqrt;
    d.fun = mvg_flops.fun - last.fun;
    printf("flops %s|add=%llu mul=%llu div=%llu sqrt=%llu fun=%llu total=%llu\n", cur,
           d.add, d.mul, d.div, d.sqrt, d.fun, d.add + d.mul + d.div + d.sqrt + d.fun);
    last = mvg_flops;
    cur = next;
}

void emb_stage(const char *name)
{
    flush_stage(name ? name : "after the workload");
}

int main(int argc, char **argv)
{
    mvg_synth_options o;
    mvg_synth_scene s;
    mvg_rng rng;
    mvg_arena a;
    size_t cap;
    unsigned char *buf;
    double q = -1;
    mvg_status st;
    int n = argc > 2 ? atoi(argv[1]) : 15, m = argc > 2 ? atoi(argv[2]) : 50;
    if (getenv("EMB_LOWMEM") && atoi(getenv("EMB_LOWMEM"))) emb_small_ram = 1;
    mvg_synth_options_table2(&o);
    o.n_views = n;
    o.n_points = m;
    o.sigma = 1.0;
    memset(&s, 0, sizeof s);
    s.R = (mvg_real *)malloc(sizeof(mvg_real) * 9 * (size_t)n);
    s.t = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)n);
    s.X = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)m);
    s.obs = (mvg_obs *)malloc(sizeof(mvg_obs) * (size_t)n * (size_t)m);
    mvg_rng_seed(&rng, 1u);
    if (!s.R || !s.t || !s.X || !s.obs || mvg_synth_generate(&o, &rng, &s) != MVG_OK) return 1;
    cap = emb_workload_workspace(&s.tracks);
    if (!cap) cap = (size_t)64 << 20;
    buf = (unsigned char *)malloc(cap);
    if (!buf || mvg_arena_init(&a, buf, cap) != MVG_OK) return 1;
    st = emb_workload_run(&s.tracks, &a, &q);
    flush_stage(NULL);
    printf("workload %s: %dx%d status=%s quality=%.6g\n", emb_workload_name, n, m,
           mvg_status_name(st), q);
    return 0;
}

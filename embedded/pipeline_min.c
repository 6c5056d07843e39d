/* embedded/pipeline_min.c - the smallest program that runs the workload
 * (workload.h) on 15 views x 50 points: what a firmware links.  Built for
 * Cortex-M7 with --gc-sections and NO syscall library, with
 * -Wl,--wrap=malloc,... so any heap use fails the link (the footprint's
 * no-heap proof).  The tracks come from the application (here a .bss
 * buffer; the sensor pipeline would fill it); the arena is a static buffer
 * of EMB_ARENA_BYTES, run with the small-RAM options (emb_small_ram).
 * Linked, measured, not run (probe.c runs the workload). */
#include "workload.h"

/* the small-RAM query for 15 x 50 with the robust stage 1 (83728 bytes on
 * M7, docs/footprint.md; it was 64128 before the robust stage, issue 22
 * has the way back under 64 KB) */
#ifndef EMB_ARENA_BYTES
#define EMB_ARENA_BYTES 86016
#endif

static mvg_obs obs[15 * 50];
static unsigned char arena_buf[EMB_ARENA_BYTES];

int main(void)
{
    mvg_tracks t;
    mvg_arena a;
    double q = 0;
    t.n_views = 15;
    t.n_tracks = 50;
    t.n_obs = 15 * 50;
    t.obs = obs;
    if (mvg_arena_init(&a, arena_buf, sizeof arena_buf) != MVG_OK) return 1;
    emb_small_ram = 1;      /* matrix-free bundles: the smallest arena */
    return (int)emb_workload_run(&t, &a, &q);
}

/* embedded/pipeline_min.c - the smallest program that runs the workload
 * (workload.h) on 15 views x 50 points: what a firmware links.  Built for
 * Cortex-M7 with --gc-sections and NO syscall library, with
 * -Wl,--wrap=malloc,... so any heap use fails the link (the footprint's
 * no-heap proof).  The tracks come from the application (here a .bss
 * buffer; the sensor pipeline would fill it); the arena is a static buffer
 * of EMB_ARENA_BYTES, run with the small-RAM options (emb_small_ram).
 * Linked, measured, not run (probe.c runs the workload). */
#include "workload.h"

/* the small-RAM query for 15 x 50 with the robust stage 1: 41712 bytes on
 * M7 (probe0.log, line query-cg 15 50, and the run in exactly it; one byte
 * short, line short-cg: MVG_ENOMEM; make arena-table, column small, of
 * build/embedded/arena-m7.txt), set by stage 6's bundle under the
 * calibration ladder's copy (embedded/arena_notes.md, session 10).  41920
 * before session 10's re-admission counts out of that region (taken by
 * the re-admission itself).  42048 before the rest of session 9's
 * merges (measured, not itemized).  58560 before session 9's stages 2-6 on
 * the input with stage 1's verdicts (no filtered copy of the inliers,
 * 18,024 bytes; stage 1 sets the peak again).  58192 before the merges of session 8's
 * five-model calibration ladder (its held model and saved report, the
 * figures of a fifth model).  60048 before session 8's stage 1 without
 * its normalized copy of the observations (mvg_ba_problem.obs_map; stage
 * 1's peak 60,096 -> 42,096, the query then set by stages 2-6 with the
 * inliers' list) and pl_search's report out of the pool.  59984 before session 7's merges of the
 * stage-1 charts and the calibration ladder; 70016 before issue 22's footprint work
 * (stage 6's bundle kept its own copy of the observations, and the
 * Euclidean models sat under stage 1's peak); 86280 before the inliers'
 * list left stage 1's peak; 64128 before the robust stage.
 * MVG_ALIGN - 1 bytes more: a char array's start is not promised aligned
 * (include/mvg/core.h). */
#ifndef EMB_ARENA_BYTES
#define EMB_ARENA_BYTES (41712 + MVG_ALIGN - 1)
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

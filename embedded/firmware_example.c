/* embedded/firmware_example.c - the smallest firmware use of the pipeline
 * (embedded/README.md, "A minimal firmware").  Built and linked for the M7
 * and the M4F by `make embedded` with no syscall library and every heap
 * entry point wrapped, so it also proves the link needs no heap and no
 * libm (-lc -lgcc only).  Not run: the tracks would come from the
 * application's feature tracker.
 *
 * The arena lives in its own linker section, .mvg_arena (embedded/mps2.ld
 * places it in RAM, NOLOAD, 8-byte aligned); its size is the size query's
 * answer for the largest problem the firmware accepts, here 15 views x 50
 * tracks, every track in every view, small-RAM options (matrix-free
 * bundles): 59,984 bytes on the M7 (double), 37,296 on the M4F (float),
 * from `make arena-table` (build/embedded/arena-m7.txt, -m4f.txt, column
 * small; 70,016 and 43,648 before issue 22's footprint work). */
#include "mvg/recon.h"

#define MAX_VIEWS 15
#define MAX_TRACKS 50
#ifdef MVG_REAL_FLOAT
#define ARENA_BYTES 37296u
#else
#define ARENA_BYTES 59984u
#endif

static unsigned char arena_buf[ARENA_BYTES] __attribute__((section(".mvg_arena"), aligned(8)));
static mvg_obs obs[MAX_VIEWS * MAX_TRACKS];            /* filled by the tracker */
static mvg_real R[9 * MAX_VIEWS], t[3 * MAX_VIEWS], X[3 * MAX_TRACKS], view_rms[MAX_VIEWS];
static unsigned char view_ok[MAX_VIEWS], point_ok[MAX_TRACKS];

/* K (row-major, pixels) from n_obs observations of n_views x n_tracks;
 * returns the library's status (MVG_ENOMEM: the problem is larger than the
 * arena was sized for; nothing is written then). */
static mvg_status calibrate(int n_views, int n_tracks, int n_obs, mvg_real K[9])
{
    mvg_tracks tr;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res = {0};
    mvg_reconstruct_report rep;
    mvg_arena ws;
    mvg_status st;
    tr.n_views = n_views; tr.n_tracks = n_tracks; tr.n_obs = n_obs; tr.obs = obs;
    mvg_reconstruct_options_default(&o);
    o.proj.solver = MVG_BA_CG;                          /* small-RAM options */
    o.ebundle.solver = MVG_BA_CG;
    if (mvg_reconstruct_uncalibrated_workspace(&tr, &o) > sizeof arena_buf) return MVG_ENOMEM;
    st = mvg_arena_init(&ws, arena_buf, sizeof arena_buf);
    if (st != MVG_OK) return st;
    res.R = R; res.t = t; res.X = X; res.view_rms = view_rms;
    res.view_ok = view_ok; res.point_ok = point_ok;
    st = mvg_reconstruct_uncalibrated(&tr, &o, &res, &rep, &ws);
    if (st == MVG_OK) {
        int i;
        for (i = 0; i < 9; i++) K[i] = res.K[i];
    }
    return st;
}

int main(void)
{
    mvg_real K[9];
    return (int)calibrate(MAX_VIEWS, MAX_TRACKS, MAX_VIEWS * MAX_TRACKS, K);
}

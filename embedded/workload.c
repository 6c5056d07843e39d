/* embedded/workload.c - see workload.h.  Outputs live in static buffers:
 * a firmware would keep them in its own state; the library allocates
 * nothing. */
#include <string.h>
#include "workload.h"
#ifdef MVG_EMB_PIPELINE
#include MVG_EMB_PIPELINE_HDR
#else
#include "mvg/svd.h"
#endif

int emb_small_ram;

__attribute__((weak, noinline)) void emb_stage(const char *name)
{
    __asm__ volatile("" : : "r"(name) : "memory"); /* keep the call */
}

#ifdef MVG_EMB_PIPELINE
const int emb_workload_is_pipeline = 1;
const char emb_workload_name[] = "mvg_reconstruct_uncalibrated";
#include "workload_pipeline.inc"
#else
const int emb_workload_is_pipeline = 0;
const char emb_workload_name[] =
    "stand-in (pipeline not in main yet): affine factorization, SVD of the 2n x m measurement matrix";

static mvg_real emb_s[EMB_MAX_POINTS];
static mvg_real emb_U[2 * EMB_MAX_VIEWS * 2 * EMB_MAX_VIEWS];
static mvg_real emb_V[EMB_MAX_POINTS * 2 * EMB_MAX_VIEWS];

int emb_workload_K(mvg_real K[9])
{
    (void)K;
    return 0;
}

size_t emb_workload_workspace(const mvg_tracks *t)
{
    return mvg_size_add(mvg_ws_reals((size_t)(2 * t->n_views) * (size_t)t->n_tracks),
                        mvg_svd_workspace(2 * t->n_views, t->n_tracks, 0));
}

mvg_status emb_workload_run(const mvg_tracks *t, mvg_arena *a, double *quality)
{
    int n = t->n_views, m = t->n_tracks, r, k, p;
    size_t mark = mvg_arena_mark(a);
    mvg_real *W, mean;
    mvg_status st;
    if (n < 1 || m < 1 || n > EMB_MAX_VIEWS || m > EMB_MAX_POINTS || t->n_obs != n * m)
        return MVG_EINVAL;
    emb_stage("measurement matrix");
    W = mvg_arena_reals(a, (size_t)(2 * n) * (size_t)m);
    if (!W) return MVG_ENOMEM;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        W[(size_t)(2 * o->view) * m + o->track] = o->x;
        W[(size_t)(2 * o->view + 1) * m + o->track] = o->y;
    }
    for (r = 0; r < 2 * n; r++) { /* centre each row (Kanatani §5) */
        mean = 0;
        for (k = 0; k < m; k++) mean += W[(size_t)r * m + k];
        mean /= (mvg_real)m;
        for (k = 0; k < m; k++) W[(size_t)r * m + k] -= mean;
    }
    p = 2 * n < m ? 2 * n : m;
    emb_stage("SVD");
    st = mvg_svd(2 * n, m, W, m, emb_s, emb_U, p, emb_V, p, 0, a);
    if (st == MVG_OK && quality)
        *quality = p > 3 && emb_s[2] > 0 ? (double)emb_s[3] / (double)emb_s[2] : 0.0;
    mvg_arena_reset(a, mark);
    emb_stage(NULL);
    return st;
}
#endif

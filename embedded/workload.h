/* embedded/workload.h - the computation the footprint programs measure.
 *
 * The whole uncalibrated pipeline, mvg_reconstruct_uncalibrated
 * (embedded/workload_pipeline.inc), on a synthetic Table-2 scene.
 */
#ifndef MVG_EMB_WORKLOAD_H
#define MVG_EMB_WORKLOAD_H
#include "mvg/core.h"
#include "mvg/tracks.h"

/* Largest problem the static output buffers hold. */
#define EMB_MAX_VIEWS 30
#define EMB_MAX_POINTS 200

/* Name of what runs ("mvg_reconstruct_uncalibrated"). */
extern const char emb_workload_name[];

/* Arena bytes emb_workload_run needs for track set t (0 if there is no
 * query: then measure the high-water mark). */
size_t emb_workload_workspace(const mvg_tracks *t);

/* Nonzero: the small-RAM options (the pipeline's bundles with the
 * matrix-free MVG_BA_CG solver, K covariance by CG; docs/footprint.md).  Read
 * by emb_workload_workspace and emb_workload_run; 0 by default. */
extern int emb_small_ram;

/* K (row-major) from the last successful run; 0 if there is none. */
int emb_workload_K(mvg_real K[9]);

/* Called by the workload at the start of each stage (name) and once at the
 * end (NULL).  The default does nothing; the probe overrides it to count
 * instructions per stage, and its address marks the stages for
 * embedded/tools/fpcount.c. */
void emb_stage(const char *name);

/* Run on tracks t (complete, n_views x n_points); *quality receives a
 * figure of merit (the RMS reprojection error in pixels). */
mvg_status emb_workload_run(const mvg_tracks *t, mvg_arena *a, double *quality);

#endif

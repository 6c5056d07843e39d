/* embedded/workload.h - the computation the footprint programs measure.
 *
 * With the uncalibrated pipeline present (MVG_EMB_PIPELINE, set by
 * mk/embedded.mk when include/mvg/recon.h declares
 * mvg_reconstruct_uncalibrated) this is the whole pipeline; before that it
 * is a stand-in built from what exists: affine factorization of the tracks
 * (Kanatani §5: centre each view's points, SVD of the 2n x m measurement
 * matrix), i.e. the linalg layer's SVD on a problem of the pipeline's
 * shape.  docs/footprint.md says which one was measured.
 */
#ifndef MVG_EMB_WORKLOAD_H
#define MVG_EMB_WORKLOAD_H
#include "mvg/core.h"
#include "mvg/tracks.h"

/* Largest problem the static output buffers hold. */
#define EMB_MAX_VIEWS 30
#define EMB_MAX_POINTS 200

/* 1 when the real pipeline is linked, 0 for the stand-in. */
extern const int emb_workload_is_pipeline;
/* Name of what runs ("mvg_reconstruct_uncalibrated", "stand-in: ..."). */
extern const char emb_workload_name[];

/* Arena bytes emb_workload_run needs for track set t (0 if there is no
 * query: then measure the high-water mark). */
size_t emb_workload_workspace(const mvg_tracks *t);

/* Nonzero: the small-RAM options (the pipeline's bundles with the
 * matrix-free MVG_BA_CG solver, K covariance by CG; docs/footprint.md).  Read
 * by emb_workload_workspace and emb_workload_run; 0 by default. */
extern int emb_small_ram;

/* K (row-major) from the last successful run; 0 if the workload does not
 * estimate K (stand-in). */
int emb_workload_K(mvg_real K[9]);

/* Called by the workload at the start of each stage (name) and once at the
 * end (NULL).  The default does nothing; the probe overrides it to count
 * instructions per stage, and its address marks the stages for
 * embedded/tools/fpcount.c. */
void emb_stage(const char *name);

/* Run on tracks t (complete, n_views x n_points); *quality receives a
 * figure of merit (pipeline: RMS reprojection error in pixels; stand-in:
 * sigma_4 / sigma_3 of the measurement matrix). */
mvg_status emb_workload_run(const mvg_tracks *t, mvg_arena *a, double *quality);

#endif

/* mvg/model_io.h - Euclidean model files: JSON (read/write), PLY, COLMAP
 * text, SVG (native only, libmvgio.a).
 *
 * A model is what `mvg reconstruct` produces: the calibration K with its
 * standard deviations, every view's pose x ~ K (R X + t), and the 3-D
 * points with the input track each came from.  The same JSON schema holds
 * ground truth (`mvg synth` writes one), so `mvg eval` compares two files
 * of one kind.  Schema (docs/formats.md):
 *
 *   { "format": "mvg-model 1", "status": "MVG_OK", "message": "...",
 *     "K": [[ku,s,pu],[0,kv,pv],[0,0,1]]   (entries null after a failure),
 *     "K_std": {"k_u":..,"skew":..,"p_u":..,"k_v":..,"p_v":..} | null,
 *     "rms_px": x | null, "warnings": ["...", ...],
 *     "views": [{"name":"view000","R":[[..],[..],[..]],"t":[..],
 *                "rms_px":x|null,"ok":true,"inliers":n}, ...],
 *     "points": [{"X":[x,y,z],"track":k,"inliers":n}, ...],
 *     "noise_px": x|null, "threshold_px": x|null, "n_outliers": n,
 *     "outliers": [[view, track], ...],
 *     "time_s": x, "stage_times": [{"stage":1,"name":"...","seconds":x}, ...],
 *     "colmap": {"model":"PINHOLE","width":w,"height":h,"size_from":"...",
 *                "skew_dropped_px":s,"rms_px":x,"rms_with_skew_px":x,
 *                "mean_error_px":x} }
 * time_s and stage_times (written when total_seconds is finite) and
 * colmap (when has_colmap) are written, not read back.
 * The robust verdicts (the per-view and per-point "inliers", noise_px,
 * threshold_px, n_outliers, outliers) are written only when has_inliers is
 * set; a file with "outliers" has them (each "inliers" optional).
 *
 * Errors: MVG_OK, MVG_EINVAL (NULL argument or an inconsistent model),
 * MVG_EIO (cannot open/write), MVG_EPARSE (malformed JSON, or a field of
 * the wrong type or count: the message names file, line and field),
 * MVG_ENOMEM (malloc failed).  err (may be NULL) gets "FILE:LINE: what".
 */
#ifndef MVG_MODEL_IO_H
#define MVG_MODEL_IO_H
#include <stddef.h>
#include "mvg/core.h"
#include "mvg/tracks.h"
#include "mvg/recon.h"
#ifdef __cplusplus
extern "C" {
#endif

#define MVG_MODEL_MAX_STAGES 8

typedef struct mvg_model {
    char status[32];          /* status name, e.g. "MVG_OK"                 */
    char message[256];        /* human-readable outcome                     */
    int n_views, n_points;
    mvg_real K[9];            /* row-major calibration                      */
    int has_K_std;            /* K_std valid                                */
    mvg_real K_std[5];        /* std. dev. of (k_u, skew, p_u, k_v, p_v):
                                 the order of mvg_reconstruct_result.K_sd,
                                 K's upper-triangle entries K[0], K[1],
                                 K[2], K[4], K[5] (model.json names them)  */
    mvg_real rms_px;          /* overall RMS reprojection error, NaN: none  */
    int n_warnings;
    char **warnings;          /* [n_warnings] strings                        */
    char **view_names;        /* [n_views] or NULL ("view000", ...)         */
    mvg_real *R;              /* [9 n_views]                                 */
    mvg_real *t;              /* [3 n_views]                                 */
    mvg_real *view_rms;       /* [n_views] or NULL (NaN entries: unknown)   */
    unsigned char *view_ok;   /* [n_views] or NULL (all ok)                 */
    mvg_real *X;              /* [3 n_points]                                */
    int *track;               /* [n_points] input track of each point       */
    /* The robust verdicts of the reconstruction (none in ground truth). */
    int has_inliers;          /* the fields below are valid                 */
    mvg_real noise_px;        /* robust noise estimate (px), NaN: none      */
    mvg_real threshold_px;    /* inlier threshold used (px), NaN: none      */
    int *view_inliers;        /* [n_views] inlier observations per view
                                 (-1: unknown)                              */
    int *point_inliers;       /* [n_points] inlier observations per point
                                 (-1: unknown); the PLY, SVG and COLMAP
                                 writers leave out points with fewer than 2 */
    int n_outliers;           /* observations of estimated views and points
                                 flagged outliers ...                       */
    int *outliers;            /* ... [2 n_outliers] their (view, track), or
                                 NULL when n_outliers is 0                  */
    /* Timing (the CLI's): written as "time_s" and "stage_times" when
     * total_seconds is finite (mvg_model_alloc sets NaN). */
    double total_seconds;
    int n_stage_times;        /* entries below (<= MVG_MODEL_MAX_STAGES)     */
    int stage_id[MVG_MODEL_MAX_STAGES];
    double stage_seconds[MVG_MODEL_MAX_STAGES];  /* wall time of each stage */
    char stage_label[MVG_MODEL_MAX_STAGES][80];
    /* COLMAP export (mvg_model_colmap_info fills them; "colmap" in JSON
     * when has_colmap). image_size: set by the caller, 0 0 = from the
     * observations' extent. */
    int image_size[2];        /* width, height (px)                         */
    char image_size_from[64]; /* where image_size came from (for model.json) */
    int has_colmap;
    double colmap_skew_px;  /* K's skew (px) the PINHOLE model drops       */
    double colmap_rms_px;   /* RMS reprojection error of the exported
                                 model (skew dropped) over the exported
                                 observations                             */
    double colmap_rms_skew_px; /* the same RMS with K's skew kept          */
    double colmap_mean_px;  /* mean over exported points of each point's
                                 mean reprojection error (points3D.txt
                                 ERROR; what COLMAP's model_analyzer
                                 reports as mean reprojection error)      */
    /* The calibration model chosen (issue 21; written, not read back). */
    const struct mvg_reconstruct_report *calib;
                              /* optional (NULL: none): a reconstruction's
                                 report, whose calib_* fields give the
                                 "calibration_model" and "calibration"
                                 entries (docs/formats.md)                */
    int owned_;               /* set by the reader: mvg_model_free releases */
} mvg_model;

/* Writers.  mvg_model_write_colmap writes DIR/cameras.txt, DIR/images.txt
 * and DIR/points3D.txt (one PINHOLE camera fx = K[0], fy = K[4], cx =
 * K[2], cy = K[5] (K scaled to K[8] = 1) - COLMAP has no skew, so K[1] is
 * dropped and said so in a comment, with the RMS of the exported model;
 * image size m->image_size, or when 0 the extent of the observations),
 * with the image points taken from t (the input tracks, input
 * coordinates) and POINT3D_IDs = model point index + 1.  Each point's
 * ERROR is the mean, over its exported observations, of the distance (px)
 * between the observation and the point's projection by the exported
 * camera (-1 when none is finite).
 * With has_inliers, only inlier observations are exported: an outlier
 * (m->outliers) keeps its 2-D point in images.txt with POINT3D_ID -1 and
 * is not in its point's track; a point left with fewer than two inlier
 * observations is not exported (nor by the PLY and SVG writers). */
mvg_status mvg_model_write_json(const char *path, const mvg_model *m, char *err, size_t errlen);
mvg_status mvg_model_write_ply(const char *path, const mvg_model *m, char *err, size_t errlen);
mvg_status mvg_model_write_colmap(const char *dir, const mvg_model *m, const mvg_tracks *t,
                                  char *err, size_t errlen);
/* Three orthographic views (x-y, x-z, z-y) of the points and camera
 * frusta, side by side, in one SVG file. */
mvg_status mvg_model_write_svg(const char *path, const mvg_model *m, char *err, size_t errlen);

/* What the COLMAP export of (m, t) will hold, without writing it: sets
 * m->has_colmap, colmap_skew_px, colmap_rms_px, colmap_rms_skew_px,
 * colmap_mean_px (the
 * writer's arithmetic), and *width, *height (may be NULL) to the image
 * size it will write.  Returns MVG_OK, MVG_EINVAL (as the writer),
 * MVG_ENOMEM. */
mvg_status mvg_model_colmap_info(mvg_model *m, const mvg_tracks *t, int *width, int *height);

/* The model the writers take, from a reconstruction (mvg_reconstruct,
 * mvg_reconstruct_uncalibrated): allocates *m (release with
 * mvg_model_free) and fills
 *   status (mvg_status_name(st)) and message; on success K, K_std (valid
 *   when rep->ebundle.cov_ok, or without rep when every K_sd > 0) in the
 *   result's order, rms_px, every view's R, t, rms (res->view_rms or
 *   NaN), ok and inlier count, the estimated points (res->point_ok)
 *   compacted in track order with their track index and inlier count, the
 *   outliers (observations of estimated views and points that
 *   res->obs_inlier flags 0; none when obs_inlier is NULL), noise_px and
 *   threshold_px (NaN without o->proj.robust);
 *   on failure (st != MVG_OK) no views, no points, K NaN and the message
 *   "reconstruction failed at stage S (NAME): TEXT" (stage from rep);
 *   warnings: the text of every rep->warnings bit, and with
 *   rep->outliers_as_missing the factorization route's fallback;
 *   calib = rep when it succeeded, either route (the model then points
 *   into *rep: keep it alive until the model is written; the factorization
 *   route's block says it ran no selection), else NULL.
 * view_names stay NULL ("view000", ...: set them before writing, each a
 * malloc'ed string mvg_model_free releases).  rep may be NULL (no stage,
 * no warnings).  t, res and (on success) res->R, t, X, view_ok, point_ok
 * must be given; res is read, never written.  o: the options of the run
 * (NULL: the defaults): o->method names the route and its stages,
 * o->proj.robust says whether noise_px and threshold_px are meaningful.
 * Returns MVG_OK, MVG_EINVAL (NULL m, t, res or a required array),
 * MVG_ENOMEM (*m then zeroed). */
mvg_status mvg_model_from_result(mvg_model *m, const mvg_tracks *t,
                                 const mvg_reconstruct_options *o, mvg_status st,
                                 const mvg_reconstruct_result *res,
                                 const mvg_reconstruct_report *rep);
/* Append a copy of text to m->warnings (a model from mvg_model_alloc or
 * mvg_model_from_result).  MVG_OK, MVG_EINVAL, MVG_ENOMEM. */
mvg_status mvg_model_add_warning(mvg_model *m, const char *text);
/* English name of a pipeline stage (method MVG_RECON_METHOD_*, stage as in
 * mvg_reconstruct_report.stage); never NULL. */
const char *mvg_model_stage_name(int method, int stage);

/* Read a model JSON file (as written above).  On failure *m is zeroed. */
mvg_status mvg_model_read_json(const char *path, mvg_model *m, char *err, size_t errlen);
/* Same from memory (src names the buffer in messages). */
mvg_status mvg_model_parse_json(const char *text, size_t len, const char *src, mvg_model *m,
                                char *err, size_t errlen);
/* Allocate the arrays of an empty model for n views and m points (all
 * zero, rms NaN); release with mvg_model_free. */
mvg_status mvg_model_alloc(mvg_model *m, int n_views, int n_points, int n_warnings);
/* Set has_inliers and n_outliers and allocate outliers[2 n_outliers] of a
 * model from mvg_model_alloc (a previous list is released). */
mvg_status mvg_model_alloc_outliers(mvg_model *m, int n_outliers);
void mvg_model_free(mvg_model *m);

#ifdef __cplusplus
}
#endif
#endif

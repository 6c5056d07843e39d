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
 *     "K_std": {"k_u":..,"k_v":..,"skew":..,"p_u":..,"p_v":..} | null,
 *     "rms_px": x | null, "warnings": ["...", ...],
 *     "views": [{"name":"view000","R":[[..],[..],[..]],"t":[..],
 *                "rms_px":x|null,"ok":true,"inliers":n}, ...],
 *     "points": [{"X":[x,y,z],"track":k,"inliers":n}, ...],
 *     "noise_px": x|null, "threshold_px": x|null, "n_outliers": n,
 *     "outliers": [[view, track], ...] }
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
#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvg_model {
    char status[32];          /* status name, e.g. "MVG_OK"                 */
    char message[256];        /* human-readable outcome                     */
    int n_views, n_points;
    mvg_real K[9];            /* row-major calibration                      */
    int has_K_std;            /* K_std valid                                */
    mvg_real K_std[5];        /* std. dev. of k_u, k_v, skew, p_u, p_v      */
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
    /* The calibration model chosen (issue 21; written, not read back). */
    const struct mvg_reconstruct_report *calib;
                              /* optional (NULL: none): a reconstruction's
                                 report, whose calib_* fields give the
                                 "calibration_model" and "calibration"
                                 entries (docs/formats.md)                */
    int owned_;               /* set by the reader: mvg_model_free releases */
} mvg_model;

/* Writers.  mvg_model_write_colmap writes DIR/cameras.txt, DIR/images.txt
 * and DIR/points3D.txt (one PINHOLE camera - COLMAP has no skew, so the
 * skew is dropped and said so in a comment; image size from the extent of
 * the observations), with the image points taken from t (the input
 * tracks, input coordinates) and POINT3D_IDs = model point index + 1.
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

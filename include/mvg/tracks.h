/* mvg/tracks.h - point tracks across views, with missing entries.
 *
 * A track is one 3-D point; an observation is its image (x, y) in one view.
 * Tracks are stored as a flat observation list (view, track, x, y), in any
 * order, so a point need not be seen in every view (Hartley §6: "not all
 * points being visible in all views").  Pixel coordinates, any origin.
 *
 * The structure does not own its storage: the caller (or a reader in
 * src/io, see mvg/tracks_io.h) provides obs[n_obs].  Functions taking a
 * const mvg_tracks * never modify it.
 */
#ifndef MVG_TRACKS_H
#define MVG_TRACKS_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* One observation: track `track` seen in view `view` at pixel (x, y). */
typedef struct mvg_obs {
    int view;          /* 0 .. n_views-1 */
    int track;         /* 0 .. n_tracks-1 */
    mvg_real x, y;     /* image coordinates (pixels) */
} mvg_obs;

typedef struct mvg_tracks {
    int n_views;       /* number of views (images), >= 0 */
    int n_tracks;      /* number of tracks (3-D points), >= 0 */
    int n_obs;         /* number of observations in obs */
    mvg_obs *obs;      /* n_obs observations, any order (may be NULL if 0) */
} mvg_tracks;

/* What mvg_tracks_validate found.  Counts refer to the whole set. */
typedef struct mvg_tracks_info {
    int bad_obs;          /* index of the first invalid observation, or -1 */
    int bad_reason;       /* MVG_TRACKS_BAD_* for bad_obs (0 when none)     */
    int dup_obs;          /* index of a (view, track) pair seen twice, or -1 */
    int min_view_obs;     /* fewest observations in any view (0 if no views) */
    int min_view;         /* a view with min_view_obs observations, or -1    */
    int n_empty_views;    /* views with no observation                       */
    int n_short_tracks;   /* tracks seen in fewer than 2 views               */
    int n_usable_tracks;  /* tracks seen in 2 or more views                  */
    int max_track_len;    /* most views any track is seen in                 */
} mvg_tracks_info;

#define MVG_TRACKS_BAD_VIEW   1   /* view index out of range  */
#define MVG_TRACKS_BAD_TRACK  2   /* track index out of range */
#define MVG_TRACKS_BAD_COORD  3   /* x or y NaN or infinite   */

/* Workspace bytes for mvg_tracks_validate (exact, the rule of core.h: 0
 * for a negative count, SIZE_MAX on overflow).  With less it returns
 * MVG_ENOMEM, info untouched. */
size_t mvg_tracks_validate_workspace(int n_views, int n_tracks, int n_obs);

/* Check a track set and summarise it in *info (may be NULL).
 * Statuses:
 *  - MVG_OK: every observation has an in-range view and track, finite
 *    coordinates, and no (view, track) pair occurs twice;
 *  - MVG_EINVAL: t NULL, negative counts, obs NULL with n_obs > 0, an
 *    out-of-range index or non-finite coordinate (info->bad_obs and
 *    bad_reason say which), or a duplicated (view, track) pair
 *    (info->dup_obs);
 *  - MVG_ENOMEM: arena too small (info untouched).
 * Degenerate but well-formed sets (empty views, one-view tracks) are MVG_OK;
 * the counts in info tell the caller. */
mvg_status mvg_tracks_validate(const mvg_tracks *t, mvg_tracks_info *info,
                               mvg_arena *ws);

/* view_count[n_views] = observations per view, track_len[n_tracks] =
 * views per track (either may be NULL).  Out-of-range indices are skipped.
 * MVG_EINVAL on NULL t or negative counts.  No workspace. */
mvg_status mvg_tracks_counts(const mvg_tracks *t, int *view_count, int *track_len);

#ifdef __cplusplus
}
#endif
#endif

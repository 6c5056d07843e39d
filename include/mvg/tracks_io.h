/* mvg/tracks_io.h - read and write point tracks (native only, libmvgio.a).
 *
 * Two formats:
 *
 * 1. The mvg text track format (".tracks").  Line oriented, ASCII; '#'
 *    starts a comment that runs to the end of the line; blank lines are
 *    ignored; fields are separated by spaces or tabs.
 *
 *        mvg-tracks 1          magic and format version (first line)
 *        views 15              number of views  (>= 0)
 *        tracks 50             number of tracks (>= 0)
 *        0 0 612.25 388.5      one observation per line:
 *        0 1 ...                 view track x y
 *
 *    view is 0-based and < views, track is 0-based and < tracks, x and y
 *    are pixel coordinates (decimal or exponent notation, finite).  Each
 *    (view, track) pair appears at most once; observations may come in any
 *    order.  A track with no observation is allowed (it is simply unused).
 *    The writer emits observations in the order given, with 17 significant
 *    digits in double builds (9 in float), so a write-read round trip is
 *    exact (subnormal coordinates included: the reader keeps strtod's
 *    correctly rounded underflow and refuses only overflow).  The first
 *    line is exactly "mvg-tracks 1" (nothing after the version but a
 *    comment).
 *
 * 2. The Oxford VGG multi-view layout: NAME.nview-corners holds one row per
 *    track and one column per view, each entry a 0-based line index into
 *    the corner file NAME.VVV.corners of view VVV (three digits, 000 ...),
 *    or '*' (also accepted: -1) when the track is not seen in that view;
 *    each corner file has one "x y" per line.  All rows must have the same
 *    number of columns.
 *
 * Errors: every reader returns MVG_OK, MVG_EINVAL (NULL argument; for the
 * Oxford reader also a name not ending in ".nview-corners", or one whose
 * corner files' names, NAME.NNN.corners, would be 4096 characters or more),
 * MVG_EIO (a file could not be opened or read), MVG_EPARSE (malformed
 * contents) or MVG_ENOMEM (malloc failed).  On failure *out is left
 * empty ({0, 0, 0, NULL}) and, when err is not NULL, err[0..errlen) gets a
 * NUL-terminated message "FILE:LINE: what is wrong" (or "FILE: ..." when no
 * line applies).  The path "-" reads stdin / writes stdout.
 * Lines (both formats, and each corner file): at most 8191 characters
 * before any comment, the last line with or without its newline; a
 * comment may be of any length.  A longer line, or a NUL byte outside a
 * comment, is MVG_EPARSE naming that line; a read error (a directory, an
 * unreadable file) is MVG_EIO "FILE: read error: <reason>".
 */
#ifndef MVG_TRACKS_IO_H
#define MVG_TRACKS_IO_H
#include <stddef.h>
#include "mvg/tracks.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Read the mvg text track format.  out->obs is malloc'ed: release it with
 * mvg_tracks_free. */
mvg_status mvg_tracks_read(const char *path, mvg_tracks *out, char *err, size_t errlen);

/* Read the Oxford layout given the path of NAME.nview-corners (the name
 * must end in ".nview-corners"); the corner files are looked up beside it.
 * Track k is row k of the nview file, view j column j. */
mvg_status mvg_tracks_read_oxford(const char *nview_path, mvg_tracks *out,
                                  char *err, size_t errlen);

/* Either of the above, chosen by the file name: a name ending in
 * ".nview-corners" is Oxford, anything else the mvg format. */
mvg_status mvg_tracks_load(const char *path, mvg_tracks *out, char *err, size_t errlen);

/* Write t in the mvg text format.  Statuses: MVG_OK, MVG_EINVAL (NULL, or
 * t failing the index checks of mvg_tracks_validate), MVG_EIO. */
mvg_status mvg_tracks_write(const char *path, const mvg_tracks *t, char *err, size_t errlen);

/* Release what a reader allocated and empty *t (NULL-safe). */
void mvg_tracks_free(mvg_tracks *t);

#ifdef __cplusplus
}
#endif
#endif

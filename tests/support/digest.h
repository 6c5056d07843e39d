/* tests/support/digest.h - reproducibility digest of a reconstruction
 * (issue 23): one 64-bit hash of every output, and on request every output
 * as a line of exact values, so that two targets can be compared to the
 * last bit and the first output that differs named.
 *
 * The hash is FNV-1a 64 (offset basis 0xcbf29ce484222325, prime
 * 0x100000001b3) over a stream of bytes in a stated order:
 *   mvg_real       its IEEE-754 bits (binary64, or binary32 in the float
 *                  build), least significant byte first; every NaN as the
 *                  quiet NaN 0x7ff8000000000000 (0x7fc00000); the sign of
 *                  zero kept (-0 and +0 differ: that is a difference too)
 *   int, unsigned  32-bit two's complement, least significant byte first
 *   flag (uchar)   one byte
 * The stream is the values only, in the order dg_reconstruction (below)
 * visits them; names and line layout are not hashed.  Nothing here depends
 * on the host's byte order, libc formatting or the width of long.
 *
 * Lines (when a line callback is given) read "<scene> <output> <values>",
 * each value as an exact C99 hexadecimal float written by this file (not
 * by printf), e.g. "t2-s1 K[0] 0x1.c20000000003p+9"; integers in decimal.
 * The test-only prefix is dg_. */
#ifndef MVG_DIGEST_H
#define MVG_DIGEST_H
#include <stddef.h>
#include <stdint.h>
#include "mvg/core.h"
#include "mvg/recon.h"

#define DG_FNV_OFFSET 0xcbf29ce484222325u
#define DG_FNV_PRIME 0x100000001b3u
#define DG_LINE_MAX 512

typedef void (*dg_line_fn)(void *user, const char *line);

typedef struct dg_state {
    uint64_t h;              /* FNV-1a 64 of the stream so far             */
    const char *scene;       /* prefix of every line                       */
    dg_line_fn line;         /* NULL: hash only                            */
    void *user;
    char buf[DG_LINE_MAX];   /* the line being written                     */
    size_t len;
    int truncated;           /* a line did not fit (reported in the line)  */
} dg_state;

/* FNV-1a 64 of n bytes, continuing from h (start with DG_FNV_OFFSET). */
uint64_t dg_fnv1a(uint64_t h, const void *p, size_t n);
/* The canonical bits of x (NaN canonical), as an unsigned integer. */
uint64_t dg_real_bits(mvg_real x);
/* 16 lowercase hex digits and a NUL. */
void dg_hex64(uint64_t v, char out[17]);
/* x as an exact C99 hex float ("0x1.8p+0", "-0x0p+0", "nan", "inf") into
 * out (at least 32 bytes); returns the length. */
size_t dg_format_real(mvg_real x, char *out);

void dg_init(dg_state *d, const char *scene, dg_line_fn line, void *user);

/* One output: n values under name (index >= 0: "name[index]"). */
void dg_reals(dg_state *d, const char *name, int index, const mvg_real *x, int n);
void dg_ints(dg_state *d, const char *name, int index, const int *v, int n);
void dg_uint(dg_state *d, const char *name, unsigned v);
void dg_flags(dg_state *d, const char *name, const unsigned char *f, int n);
/* A status: hashed as an int, written as its name and value. */
void dg_status(dg_state *d, const char *name, mvg_status s);
/* A line that is not part of the hash (e.g. "digest ..."). */
void dg_note(dg_state *d, const char *text);

/* Every output of a reconstruction, in this order: the status; K, K_sd,
 * rms, ref_view; per view R, t, C (when res->C), view_rms (when
 * res->view_rms); view_ok, point_ok (when given); per point X; the robust
 * verdicts (obs_inlier, view_inliers when given; n_outliers, noise_px,
 * threshold_px); then every field of the report (stage, warnings, tracks
 * info, short view, identical views, the projective, cheiral, search and
 * bundle reports in their declaration order, search_sign, n_final_tried,
 * p2e_cost, rms_stage5/6, kinf_null_ratio, common_axis, axis_spread_deg,
 * k_weak, n_outliers, n_readmitted, noise_px, threshold_px,
 * centre_line_ratio, outliers_as_missing).  A field added to the result or
 * the report must be added here (tests/test_digest.c lists them).  Arrays
 * the caller did not give are skipped; what the library left untouched is
 * hashed as the caller left it (zero it first).  n_views, n_points, n_obs:
 * the sizes of res's arrays.  Returns the hash so far (d->h). */
uint64_t dg_reconstruction(dg_state *d, mvg_status st, const mvg_reconstruct_result *res,
                           const mvg_reconstruct_report *rep, int n_views, int n_points,
                           int n_obs);

#endif

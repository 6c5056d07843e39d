/* mvg/bal_io.h - reader of "Bundle Adjustment in the Large" problem files
 * (Agarwal et al., ECCV 2010; format in ../shared/data/bal/README.md).
 * Native only (libmvgio): uses stdio and malloc.
 *
 * The parameters come in the layout of mvg_ba_solve with no shared block:
 * x = [camera 0..n_cams-1 (9 each: angle-axis w, t, f, k1, k2) |
 *      point 0..n_points-1 (3 each)].  The camera model is in
 * tools/bal_model.h.
 */
#ifndef MVG_BAL_IO_H
#define MVG_BAL_IO_H
#include "mvg/ba.h"
#ifdef __cplusplus
extern "C" {
#endif

typedef struct mvg_bal {
    int n_cams, n_points, n_obs;
    mvg_ba_obs *obs;     /* n_obs, in file order                       */
    mvg_real *x;         /* 9 n_cams + 3 n_points                      */
} mvg_bal;

/* Read a BAL file into *out (arrays allocated with malloc; release with
 * mvg_bal_free).  Returns MVG_OK; MVG_EINVAL (NULL argument); MVG_EIO
 * (cannot open/read); MVG_EPARSE (bad header, counts more than the file
 * could hold, too few/non-numeric tokens,
 * index out of range, non-finite value, a token that runs into other
 * characters such as "1x", text after the last parameter, a NUL byte);
 * MVG_ENOMEM (malloc failed).
 * *out is zeroed on failure. */
mvg_status mvg_bal_read(const char *path, mvg_bal *out);

/* mvg_bal_read with a message: when err is not NULL, err[0..errlen) gets
 * a NUL-terminated "PATH:LINE: what is wrong" naming the token that
 * failed (the observation or parameter and what was expected there, a
 * NUL byte, the end of the file), or "PATH: ..." when no line applies
 * (cannot open or read, out of memory); "" on success.  Same statuses. */
mvg_status mvg_bal_read_msg(const char *path, mvg_bal *out, char *err, size_t errlen);

/* Free the arrays of a problem read by mvg_bal_read and zero it (NULL or a
 * zeroed struct: no-op). */
void mvg_bal_free(mvg_bal *b);

#ifdef __cplusplus
}
#endif
#endif

/* mvg/mps.h - MPS reader (io layer, native only: uses malloc and stdio).
 *
 * Reads fixed or free MPS (sections NAME, ROWS, COLUMNS, RHS, RANGES,
 * BOUNDS, ENDATA, plus the free-MPS OBJSENSE MIN/MAX) into a dense LP that
 * mvg_lp_solve takes directly:
 *
 *      mvg_mps m;
 *      char err[256];
 *      if (mvg_mps_read("afiro.mps", MVG_MPS_FREE, &m, err, sizeof err) != MVG_OK)
 *          fprintf(stderr, "%s\n", err);      // "afiro.mps:12: ..."
 *      else {
 *          ... mvg_lp_solve(&m.lp, NULL, x, y, z, &rep, &arena) ...
 *          mvg_mps_free(&m);
 *      }
 *
 * Conventions:
 * - The first N row is the objective; later N rows are dropped.
 * - Objective constant: an RHS entry b on the objective row means the
 *   constant -b (the CPLEX / GLPK / Netlib reading), stored in
 *   lp.obj_offset, so the solver's objective includes it.  (Netlib E226:
 *   RHS -7.113 -> constant +7.113; the optimum -18.751929066 printed in
 *   the Netlib table excludes it, -11.638929066 includes it.)
 * - Only the first RHS / RANGES / BOUNDS set is used (others are ignored).
 * - RANGES R: E row -> [b, b+|R|] if R > 0, [b-|R|, b] if R < 0;
 *   L row -> [b-|R|, b]; G row -> [b, b+|R|].
 * - BOUNDS: UP, LO, FX, FR, MI, PL, BV ([0, 1]), LI, UI.  An UP bound < 0
 *   on a variable whose lower bound is still 0 sets the lower bound to
 *   -infinity (the classic convention).  Integer markers (MARKER lines) and
 *   LI/UI/BV integrality are ignored: the LP relaxation is read.
 * - Values with |v| >= 1e30 are infinite.
 * - MVG_MPS_FIXED takes the name fields by column (2-3, 5-12, 15-22,
 *   25-36, 40-47, 50-61), so names may contain blanks; MVG_MPS_FREE splits
 *   on whitespace (also reads fixed files whose names have no blanks).
 * Errors: MVG_EINVAL (NULL arguments), MVG_EIO (cannot open/read),
 * MVG_EPARSE (malformed file; err gets "<file>:<line>: <reason>"),
 * MVG_ENOMEM only for a problem larger than mvg_lp_solve's dense simplex
 * can hold (mvg_lp_workspace(rows, cols) is 0 or SIZE_MAX: rows x columns
 * over 2^31 - 1), refused before the dense matrix is allocated, err
 * giving the sizes and the bytes; any other out-of-memory is reported as
 * MVG_EIO with a message.  On error *out is left empty (safe to
 * mvg_mps_free).
 */
#ifndef MVG_MPS_H
#define MVG_MPS_H
#include <stddef.h>
#include "mvg/core.h"
#include "mvg/lp.h"
#ifdef __cplusplus
extern "C" {
#endif

typedef enum mvg_mps_format {
    MVG_MPS_FREE = 0,
    MVG_MPS_FIXED = 1
} mvg_mps_format;

typedef struct mvg_mps {
    char name[64];           /* NAME section (truncated)                   */
    mvg_lp_problem lp;       /* points into the arrays below               */
    mvg_real *A, *c, *row_lo, *row_up, *col_lo, *col_up;  /* owned (malloc) */
    char **row_names;        /* rows names (constraint rows, objective excluded) */
    char **col_names;        /* cols names                                 */
    char *obj_name;          /* objective row name                         */
    char *pool;              /* storage of the names                       */
} mvg_mps;

/* Parse a file.  err (may be NULL) receives a message on failure. */
mvg_status mvg_mps_read(const char *path, mvg_mps_format fmt, mvg_mps *out,
                        char *err, size_t errlen);
/* Parse text[0..len) (need not be NUL-terminated); src names it in errors. */
mvg_status mvg_mps_parse(const char *text, size_t len, const char *src,
                         mvg_mps_format fmt, mvg_mps *out, char *err, size_t errlen);
/* Release what a successful read allocated; idempotent, NULL ok. */
void mvg_mps_free(mvg_mps *m);

#ifdef __cplusplus
}
#endif
#endif /* MVG_MPS_H */

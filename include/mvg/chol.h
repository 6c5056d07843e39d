/* mvg/chol.h - Cholesky L L^T, and the upper-triangular C = K K^T (Hartley §8).
 *
 * Statuses: MVG_OK, MVG_EINVAL (NULL, bad dims, NaN/Inf input),
 * MVG_ENOTPD (a pivot <= n * MVG_EPS * max diag, i.e. not numerically
 * positive definite), MVG_ENOMEM.  Only the lower triangle of the input is
 * read for mvg_chol_factor; on failure outputs are untouched (except the
 * in-place factor, which is documented as destroyed).
 */
#ifndef MVG_CHOL_H
#define MVG_CHOL_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* In place: the lower triangle of A (n x n, symmetric) overwritten by L with
 * A = L L^T; the strict upper triangle is set to zero.  No workspace. */
mvg_status mvg_chol_factor(int n, mvg_real *A, int lda);
/* Solve L L^T X = B with L from mvg_chol_factor (lower triangle read);
 * B (n x nrhs) overwritten.  MVG_EINVAL (B untouched) also when some
 * l_ii <= 0.  No workspace. */
mvg_status mvg_chol_solve_factored(int n, int nrhs, const mvg_real *L, int ldl,
                                   mvg_real *B, int ldb);
/* Workspace bytes of mvg_chol_solve (exact, the rule of core.h); 0 for
 * n < 0.  With less it returns MVG_ENOMEM, B untouched. */
size_t mvg_chol_workspace(int n);
/* A X = B, A symmetric positive definite untouched (lower triangle read),
 * B overwritten by X.  Workspace mvg_chol_workspace(n). */
mvg_status mvg_chol_solve(int n, int nrhs, const mvg_real *A, int lda,
                          mvg_real *B, int ldb, mvg_arena *ws);
/* C (n x n symmetric PD, untouched) = K K^T with K upper triangular with a
 * positive diagonal (Hartley §8: C = K K^T gives the calibration K).
 * Only the upper triangle of C is read.  K (n x n) gets zeros below the
 * diagonal; K may be C itself (same leading dimension).  No workspace, so
 * on MVG_ENOTPD K cannot be left untouched: it is set to zero.
 * MVG_EINVAL: K untouched. */
mvg_status mvg_chol_upper(int n, const mvg_real *C, int ldc, mvg_real *K, int ldk);

/* ---- packed rows, blocked (src/linalg/chol_packed.c) ----
 * A symmetric n x n matrix as its lower triangle packed by rows: entry
 * (i, j), j <= i, at R[i (i + 1) / 2 + j], n (n + 1) / 2 reals (half of
 * the full storage; the bundle adjustment's reduced camera system).
 * n >= MVG_CHOL_PACKED_BLOCK_MIN: right-looking blocked factorization in
 * panels of MVG_CHOL_PACKED_NB columns with a scratch of
 * mvg_chol_packed_scratch(n) reals (about NB n); below: the unblocked row
 * algorithm (two rows by four columns at a time, the same bits as one
 * entry at a time), no scratch.  Both are plain C99.  The threshold, 176:
 * the blocked path is faster from n ~ 100 on (docs/bench/linalg.md,
 * tools/bench_linalg_packed), but every system of 15 views or fewer
 * (15 x 11 = 165: Hartley's tables, the 15 x 50 scenes, the embedded
 * programs) stays on the scratch-free path, with its bits.  -DMVG_CHOL_PACKED_UNBLOCKED
 * compiles the blocked path out (scratch always 0; the same results below
 * the threshold): ~1.7 KB of Cortex-M7 flash for programs whose systems
 * never reach it. */
#ifndef MVG_CHOL_PACKED_NB
#define MVG_CHOL_PACKED_NB 64
#endif
#ifndef MVG_CHOL_PACKED_BLOCK_MIN
#define MVG_CHOL_PACKED_BLOCK_MIN 176
#endif
/* Scratch reals for size n (0 for n < MVG_CHOL_PACKED_BLOCK_MIN). */
size_t mvg_chol_packed_scratch(int n);
/* Arena bytes of mvg_chol_packed_factor (exact, the rule of core.h: 1 when
 * it takes none, n < MVG_CHOL_PACKED_BLOCK_MIN; 0 for n < 0). */
size_t mvg_chol_packed_workspace(int n);
/* In place: R (packed rows) <- L with L L^T = S R S, S = diag(scale).
 * scale non-NULL (n reals, out): Jacobi scaling s_i = a_ii^-1/2 first, and
 * a pivot <= n MVG_EPS (relative to the unit diagonal) fails; scale NULL:
 * S = I and the pivot test is chol.h's, n MVG_EPS max_i a_ii.  A NaN/Inf
 * entry fails a later pivot.  MVG_OK; MVG_ENOTPD (R destroyed);
 * MVG_EINVAL (n < 0, NULL R or scratch; R untouched); MVG_ENOMEM (arena
 * too small; R untouched).  _work: the scratch given directly (NULL when
 * mvg_chol_packed_scratch(n) == 0). */
mvg_status mvg_chol_packed_factor(int n, mvg_real *R, mvg_real *scale, mvg_arena *ws);
mvg_status mvg_chol_packed_factor_work(int n, mvg_real *R, mvg_real *scale, mvg_real *work);
/* b (n) <- A^-1 b with L and scale (or NULL) from mvg_chol_packed_factor. */
void mvg_chol_packed_solve(int n, const mvg_real *L, const mvg_real *scale, mvg_real *b);

#ifdef __cplusplus
}
#endif
#endif

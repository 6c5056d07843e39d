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

#ifdef __cplusplus
}
#endif
#endif

/* mvg/lu.h - LU factorization with partial pivoting: solve, inverse, det.
 *
 * Singularity: a pivot with |u_kk| <= n * MVG_EPS * max|a_ij| (the scale of
 * the input) is treated as zero and gives MVG_ESINGULAR.
 * Statuses: MVG_OK, MVG_EINVAL (NULL, bad dims, NaN/Inf input),
 * MVG_ENOMEM (arena too small; outputs untouched), MVG_ESINGULAR.
 * On any non-OK status outputs are left untouched (except mvg_lu_factor,
 * whose A is documented as destroyed).
 * Note: the threshold is relative to max|a_ij|, so a strongly graded
 * matrix whose smallest pivot falls below it is reported singular even
 * when a row/column-equilibrated solve would succeed; equilibrate first.
 */
#ifndef MVG_LU_H
#define MVG_LU_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* In place: A (n x n) overwritten by L (unit lower, below diagonal) and U;
 * piv[n] receives the row permutation (row i was swapped with piv[i]).
 * *sign (may be NULL) gets the permutation's sign.  No workspace.
 * MVG_EINVAL: nothing written.  MVG_ESINGULAR: the factorization is still
 * complete (P A = L U holds, with the tiny pivot in U), piv and *sign are
 * valid; only exact zero pivot columns are skipped. */
mvg_status mvg_lu_factor(int n, mvg_real *A, int lda, int *piv, int *sign);
/* Solve with a factored matrix: B (n x nrhs) overwritten by X.
 * MVG_EINVAL also for piv[i] outside [i, n); MVG_ESINGULAR (B untouched)
 * only when some u_kk is exactly zero.  No workspace. */
mvg_status mvg_lu_solve_factored(int n, int nrhs, const mvg_real *LU, int lda,
                                 const int *piv, mvg_real *B, int ldb);

/* Workspace bytes for mvg_lu_solve / mvg_lu_inverse / mvg_lu_det (exact,
 * the rule of core.h); 0 for n < 0.  Each returns MVG_ENOMEM (outputs
 * untouched) with less. */
size_t mvg_lu_workspace(int n);
/* A X = B; A (n x n) untouched; B (n x nrhs) overwritten by X. */
mvg_status mvg_lu_solve(int n, int nrhs, const mvg_real *A, int lda,
                        mvg_real *B, int ldb, mvg_arena *ws);
/* Ainv = A^-1 (n x n).  Ainv may be A itself (same pointer and leading
 * dimension: A is copied to the workspace first); no partial overlap. */
mvg_status mvg_lu_inverse(int n, const mvg_real *A, int lda, mvg_real *Ainv,
                          int ldi, mvg_arena *ws);
/* *det = det(A).  A singular matrix gives MVG_OK with *det = 0 exactly
 * when an exact zero pivot occurs, otherwise the (tiny) product; this
 * function never returns MVG_ESINGULAR.  n == 0 gives 1.
 * Range: any finite A.  The pivots' product is formed with its exponent
 * apart, so *det is the correctly scaled value whenever |det| is
 * representable, even where partial products are not (diag(2^1000,
 * 2^1000, 2^-1000, 2^-1000) gives 1); |det| below the smallest subnormal
 * gives +-0 with MVG_OK; |det| above MVG_REAL_MAX gives MVG_ENONFINITE
 * (det untouched), never Inf.
 * @return MVG_OK; MVG_EINVAL (ws or det NULL, n < 0, lda < max(1, n), A
 * NULL with n > 0, NaN/Inf in A); MVG_ENOMEM (arena too small);
 * MVG_ENONFINITE (|det(A)| beyond MVG_REAL_MAX). */
mvg_status mvg_lu_det(int n, const mvg_real *A, int lda, mvg_real *det, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

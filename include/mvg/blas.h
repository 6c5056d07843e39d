/* mvg/blas.h - dense products, transpose, norms (row-major, leading dims).
 *
 * Matrix arguments are (pointer, leading dimension) pairs: entry (i, j) of A
 * is A[i*lda + j], lda >= max(1, cols).  Outputs must not alias inputs
 * unless stated.  Every status-returning function returns MVG_OK, or
 * MVG_EINVAL on a NULL pointer with a nonzero size, a negative size, a
 * too-small leading dimension or (products and mat-vec only: they read
 * every input entry anyway) a NaN/Inf input entry, and writes nothing in
 * that case.  Zero sizes are valid no-ops (a product with inner dimension
 * 0 writes zeros; NULL is then allowed for the empty operands).
 * transpose/copy/identity move values without checking them.
 * No workspace; nothing here allocates.
 */
#ifndef MVG_BLAS_H
#define MVG_BLAS_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* C (m x n) = A (m x k) * B (k x n). */
mvg_status mvg_mat_mul(int m, int n, int k, const mvg_real *A, int lda,
                       const mvg_real *B, int ldb, mvg_real *C, int ldc);
/* C (m x n) = A^T * B, A is k x m, B is k x n. */
mvg_status mvg_mat_mul_tn(int m, int n, int k, const mvg_real *A, int lda,
                          const mvg_real *B, int ldb, mvg_real *C, int ldc);
/* C (m x n) = A * B^T, A is m x k, B is n x k. */
mvg_status mvg_mat_mul_nt(int m, int n, int k, const mvg_real *A, int lda,
                          const mvg_real *B, int ldb, mvg_real *C, int ldc);
/* C (n x n) = A^T A for A m x n (symmetric, both triangles written). */
mvg_status mvg_mat_ata(int m, int n, const mvg_real *A, int lda, mvg_real *C, int ldc);
/* y (m) = A (m x n) x (n). */
mvg_status mvg_mat_vec(int m, int n, const mvg_real *A, int lda,
                       const mvg_real *x, mvg_real *y);
/* y (n) = A^T x, A m x n, x length m. */
mvg_status mvg_mat_tvec(int m, int n, const mvg_real *A, int lda,
                        const mvg_real *x, mvg_real *y);
/* B (n x m) = A^T, A m x n.  B must not overlap A. */
mvg_status mvg_mat_transpose(int m, int n, const mvg_real *A, int lda, mvg_real *B, int ldb);
/* B = A (copy of an m x n block).  B == A with ldb == lda is a no-op;
 * any other overlap is not allowed. */
mvg_status mvg_mat_copy(int m, int n, const mvg_real *A, int lda, mvg_real *B, int ldb);
/* A = identity (n x n). */
mvg_status mvg_mat_identity(int n, mvg_real *A, int lda);

/* Norms return NaN if any entry is NaN, +Inf if one is infinite, 0 for
 * empty input, and NaN for invalid arguments (negative size, NULL with a
 * nonzero size, too-small leading dimension).  norm2/fro never overflow
 * or lose accuracy to underflow when the result is representable (a plain
 * sum of squares, rescaled by max|x_i| only when it over/underflows). */
mvg_real mvg_vec_dot(int n, const mvg_real *x, const mvg_real *y);
mvg_real mvg_vec_norm2(int n, const mvg_real *x);         /* overflow-safe */
mvg_real mvg_mat_norm_fro(int m, int n, const mvg_real *A, int lda);  /* overflow-safe */
mvg_real mvg_mat_norm_max(int m, int n, const mvg_real *A, int lda);  /* max |a_ij| */
mvg_real mvg_mat_norm_1(int m, int n, const mvg_real *A, int lda);    /* max column sum */
mvg_real mvg_mat_norm_inf(int m, int n, const mvg_real *A, int lda);  /* max row sum */

#ifdef __cplusplus
}
#endif
#endif

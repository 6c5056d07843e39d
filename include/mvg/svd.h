/* mvg/svd.h - SVD by one-sided Jacobi, null vectors.
 *
 * Statuses: MVG_OK, MVG_EINVAL (NULL where a non-NULL is required, bad dims,
 * NaN/Inf input), MVG_ENOMEM (outputs untouched), MVG_ENOCONV.
 */
#ifndef MVG_SVD_H
#define MVG_SVD_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* flags for mvg_svd */
#define MVG_SVD_FULL_U 1   /* U is m x m (completed orthonormal basis) */

size_t mvg_svd_workspace(int m, int n, int flags);
/* A (m x n, any shape, untouched) = U diag(s) V^T, p = min(m, n):
 * s[p] singular values sorted DESCENDING, U m x p (m x m with
 * MVG_SVD_FULL_U), V n x p (columns = right singular vectors).  U and/or V
 * may be NULL when not wanted.  Economical: never forms an m x m matrix
 * unless MVG_SVD_FULL_U is given. */
mvg_status mvg_svd(int m, int n, const mvg_real *A, int lda, mvg_real *s,
                   mvg_real *U, int ldu, mvg_real *V, int ldv, int flags,
                   mvg_arena *ws);

size_t mvg_null_vector_workspace(int m, int n);
/* Unit x (n) minimizing ||A x|| over A (m x n, any m >= 0, n >= 1).  For
 * m < n the null space is nontrivial and one unit null vector is returned.
 * *smin (may be NULL) = the smallest singular value (0 if m < n),
 * *ratio (may be NULL) = smallest / second smallest singular value
 * (conditioning of the null direction; 0 when exact, 1 when ambiguous).
 * Sign convention: the entry of largest magnitude is positive. */
mvg_status mvg_null_vector(int m, int n, const mvg_real *A, int lda, mvg_real *x,
                           mvg_real *smin, mvg_real *ratio, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

/* mvg/svd.h - singular value decomposition by one-sided Jacobi, null vectors.
 *
 * Method (src/linalg/svd.c): a Householder QR step A = Q R first when
 * m > n (so a 3000 x 4 matrix costs O(m n^2), never O(m^2)), then
 * Hestenes' one-sided Jacobi on the n x n factor; wide matrices go through
 * A^T.  The right singular vectors are accumulated rotations, orthonormal
 * to working precision even for tiny or zero singular values, so
 * mvg_null_vector is accurate for rank-deficient input.
 *
 * Storage is row-major with leading dimensions (entry (i, j) of A is
 * A[i*lda + j]).  Outputs must not overlap A or each other.  On any status
 * other than MVG_OK no output is written.
 */
#ifndef MVG_SVD_H
#define MVG_SVD_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* flags for mvg_svd */
#define MVG_SVD_FULL_U 1   /* U is m x m (completed orthonormal basis) */

/* Arena bytes mvg_svd(m, n, ..., flags, ws) takes (the rule of core.h:
 * exact for the right vectors of the tall form wanted, i.e. V for m >= n,
 * U for m < n, and an upper bound without them; the same for every valid
 * flags value).  0 for negative dimensions or unknown flag bits. */
size_t mvg_svd_workspace(int m, int n, int flags);

/* A = U diag(s) V^T for A m x n (any shape, m, n >= 0; untouched).
 * p = min(m, n).
 * @param[in]  A    m x n, lda >= max(1, n); finite.
 * @param[out] s    p singular values, sorted DESCENDING, >= 0 (may be NULL
 *                  only when p == 0).
 * @param[out] U    m x p left singular vectors (columns), orthonormal; with
 *                  MVG_SVD_FULL_U m x m, the extra m - p columns completing
 *                  an orthonormal basis; ldu >= max(1, columns).  May be
 *                  NULL (not computed).  Where singular values are zero (or
 *                  negligible) the corresponding columns are still an
 *                  orthonormal completion.
 * @param[out] V    n x p right singular vectors (columns), orthonormal;
 *                  ldv >= max(1, p).  May be NULL.
 * @param      flags  0 or MVG_SVD_FULL_U.  Economical otherwise: no m x m
 *                  matrix is ever formed.
 * @param      ws   arena, mvg_svd_workspace(m, n, flags) bytes suffice; it
 *                  is given back before returning.
 * With p == 0 only a full U (m x m identity) is written.
 * @return MVG_OK; MVG_EINVAL (ws NULL, negative dimension, lda/ldu/ldv too
 * small, A NULL with m*n > 0, s NULL with p > 0, unknown flag bits, NaN/Inf
 * in A); MVG_ENOMEM (arena too small); MVG_ENOCONV (Jacobi sweep limit
 * reached; not expected for finite input).
 * Range: any finite A, from subnormal entries to MVG_REAL_MAX (the working
 * copy is scaled by an exact power of two, s scaled back). */
mvg_status mvg_svd(int m, int n, const mvg_real *A, int lda, mvg_real *s,
                   mvg_real *U, int ldu, mvg_real *V, int ldv, int flags,
                   mvg_arena *ws);

/* Arena bytes mvg_null_vector(m, n, ...) takes (exact, the rule of
 * core.h); 0 for m < 0 or n < 1. */
size_t mvg_null_vector_workspace(int m, int n);

/* Unit x (n) minimizing ||A x||_2, A m x n (m >= 0, n >= 1; untouched).
 * For m < n the null space is nontrivial and one exact unit null vector is
 * returned (orthogonal to every row of A, whatever its rank).
 * @param[out] x      n entries, ||x|| = 1; sign convention: the entry of
 *                    largest magnitude (the first one on ties) is positive.
 * @param[out] smin   may be NULL; the smallest singular value sigma_n
 *                    (= ||A x||), 0 when m < n.
 * @param[out] ratio  may be NULL; the conditioning of the null direction,
 *                    sigma_n / sigma_{n-1} (singular values of A padded
 *                    with zero rows to n x n) with both raised to the
 *                    rounding level tau = max(m, n) * MVG_EPS * sigma_1, so
 *                    exact and rounding-level zeros count alike.  In [0, 1]:
 *                    small when the direction is well determined (an exact
 *                    null vector gives about tau / sigma_{n-1}), 1 when it
 *                    is ambiguous (sigma_{n-1} <= tau: a null space of
 *                    dimension >= 2, e.g. always when n - m >= 2, or A = 0);
 *                    0 for n == 1.
 * @param      ws     arena, mvg_null_vector_workspace(m, n) bytes suffice.
 * @return MVG_OK; MVG_EINVAL (x or ws NULL, n < 1, m < 0, lda < n, A NULL
 * with m > 0, NaN/Inf in A); MVG_ENOMEM; MVG_ENOCONV (as mvg_svd). */
mvg_status mvg_null_vector(int m, int n, const mvg_real *A, int lda, mvg_real *x,
                           mvg_real *smin, mvg_real *ratio, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

/* mvg/qr.h - Householder QR (m >= n), least squares, RQ of a square matrix.
 *
 * Statuses: MVG_OK, MVG_EINVAL (NULL, bad dims incl. m < n, NaN/Inf input),
 * MVG_ENOMEM (arena too small; outputs untouched), MVG_ESINGULAR (rank
 * deficient: |r_kk| <= max(m,n) * MVG_EPS * |r_11|, for least squares).
 */
#ifndef MVG_QR_H
#define MVG_QR_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* In place, m >= n: A overwritten by R (upper triangle) and the Householder
 * vectors (below the diagonal, v_k with implicit 1 at (k,k)); tau[n] the
 * reflector scalars, H_k = I - tau_k v_k v_k^T, Q = H_0 H_1 ... H_{n-1}.
 * No workspace.  Never returns MVG_ESINGULAR. */
mvg_status mvg_qr_factor(int m, int n, mvg_real *A, int lda, mvg_real *tau);

size_t mvg_qr_workspace(int m, int n);
/* Thin QR of A (m x n, m >= n, untouched): Q (m x n, orthonormal columns;
 * may be NULL) and R (n x n upper triangular, zeros below; may be NULL). */
mvg_status mvg_qr(int m, int n, const mvg_real *A, int lda, mvg_real *Q, int ldq,
                  mvg_real *R, int ldr, mvg_arena *ws);

size_t mvg_qr_lstsq_workspace(int m, int n, int nrhs);
/* X (n x nrhs) = argmin ||A X - B||_F, A m x n (m >= n, full column rank),
 * B m x nrhs; A, B untouched.  X may alias neither.  *rcond (may be NULL)
 * gets min|r_kk| / max|r_kk|. */
mvg_status mvg_qr_lstsq(int m, int n, int nrhs, const mvg_real *A, int lda,
                        const mvg_real *B, int ldb, mvg_real *X, int ldx,
                        mvg_real *rcond, mvg_arena *ws);

size_t mvg_rq_workspace(int n);
/* A (n x n) = R Q with R upper triangular with a positive diagonal and Q
 * orthogonal (det Q = sign det A).  R or Q may be NULL.  A singular A gives
 * MVG_ESINGULAR (R would have a zero on its diagonal). */
mvg_status mvg_rq(int n, const mvg_real *A, int lda, mvg_real *R, int ldr,
                  mvg_real *Q, int ldq, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

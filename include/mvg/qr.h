/* mvg/qr.h - Householder QR (m >= n), least squares, RQ of a square matrix.
 *
 * Statuses: MVG_OK, MVG_EINVAL (NULL, bad dims incl. m < n, NaN/Inf input),
 * MVG_ENOMEM (arena too small; outputs untouched), MVG_ESINGULAR (see
 * each function).  No column pivoting: rank decisions are on |r_kk|.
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

/* Workspace bytes of mvg_qr, mvg_qr_lstsq and mvg_rq (exact, the rule of
 * core.h; 0 for a negative dimension).  With less each returns MVG_ENOMEM,
 * outputs untouched. */
size_t mvg_qr_workspace(int m, int n);
/* Thin QR of A (m x n, m >= n, untouched): Q (m x n, orthonormal columns;
 * may be NULL) and R (n x n upper triangular, zeros below, nonnegative
 * diagonal; may be NULL).  Q and R must not overlap each other; either may
 * be A's storage.  Workspace mvg_qr_workspace(m, n).  Never ESINGULAR. */
mvg_status mvg_qr(int m, int n, const mvg_real *A, int lda, mvg_real *Q, int ldq,
                  mvg_real *R, int ldr, mvg_arena *ws);

size_t mvg_qr_lstsq_workspace(int m, int n, int nrhs);
/* X (n x nrhs) = argmin ||A X - B||_F, A m x n (m >= n, full column rank),
 * B m x nrhs; A, B untouched.  X may alias neither.  *rcond (may be NULL)
 * gets min|r_kk| / max|r_kk| (1 for n == 0; written on MVG_OK and
 * MVG_ESINGULAR), a cheap conditioning indicator, not a true estimate.
 * MVG_ESINGULAR (X untouched) when min|r_kk| <= m * MVG_EPS * max|r_kk|. */
mvg_status mvg_qr_lstsq(int m, int n, int nrhs, const mvg_real *A, int lda,
                        const mvg_real *B, int ldb, mvg_real *X, int ldx,
                        mvg_real *rcond, mvg_arena *ws);

size_t mvg_rq_workspace(int n);
/* A (n x n) = R Q with R upper triangular with a positive diagonal and Q
 * orthogonal (det Q = sign det A).  R or Q may be NULL; either may be A's
 * storage, not each other's.  MVG_ESINGULAR (outputs untouched) when some
 * |r_kk| <= n * MVG_EPS * max|a_ij|.  Computed as the QR of A^T E
 * (E = exchange matrix): A = (E R0^T E)(E Q0^T), then signs fixed.
 * n == 3 (every camera's K R) takes an unrolled path on the stack with
 * the same operations in the same order (the same bits, tests/test_rq3.c),
 * the same statuses and the same workspace rule, and forms Q0 only when Q
 * is wanted. */
mvg_status mvg_rq(int n, const mvg_real *A, int lda, mvg_real *R, int ldr,
                  mvg_real *Q, int ldq, mvg_arena *ws);

size_t mvg_rq3_workspace(void);
/* mvg_rq for n == 3 (mvg_rq(3, ...) is this call): the same contract,
 * statuses, aliasing and outputs, bit for bit, with lda, ldr, ldq >= 3
 * (MVG_EINVAL otherwise).  Workspace mvg_rq3_workspace() (equal to
 * mvg_rq_workspace(3)); a program whose matrices are all 3 x 3 (every
 * camera's K R: stage 5, the upgrade) calls it and links no general RQ. */
mvg_status mvg_rq3(const mvg_real *A, int lda, mvg_real *R, int ldr, mvg_real *Q, int ldq,
                   mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

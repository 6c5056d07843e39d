/* src/linalg/linalg_priv.h - helpers shared by the dense kernels (not public). */
#ifndef MVG_LINALG_PRIV_H
#define MVG_LINALG_PRIV_H
#include "mvg/core.h"

/* Index of entry (i, j) with leading dimension ld. */
#define MVG__AT(A, ld, i, j) ((A)[(size_t)(i) * (size_t)(ld) + (size_t)(j)])

/* Overflow-safe 2-norm of the m x n block of A (leading dimension ld; an
 * n-vector with stride s is the block (n, 1, s)).  NaN if any entry is NaN,
 * +Inf if any is infinite (and none is NaN), 0 for an empty block. */
mvg_real mvg__norm2_block(int m, int n, const mvg_real *A, int ld);

/* x * 2^-e, exactly where the result is normal: the one multiply by
 * scale = mvg_ldexp(1, -e) when that power of two is finite, else (a
 * matrix whose largest entry is subnormal needs 2^-e beyond MVG_REAL_MAX)
 * mvg_ldexp itself.  The pre-scaling of eig.c and svd.c (issue 19 item 1). */
static inline mvg_real mvg__scale_pow2(mvg_real x, mvg_real scale, int e)
{
    return scale <= MVG_REAL_MAX ? scale * x : mvg_ldexp(x, -e);
}

/* max |a_ij| over an m x n block (NaN-propagating). */
mvg_real mvg__max_abs(int m, int n, const mvg_real *A, int ld);

/* Householder QR of the m x n block A (m >= n) in place, LAPACK dgeqr2
 * convention: R on and above the diagonal, v_k below it (v_k(k) = 1
 * implicit), tau[k]; Q = H_0 ... H_{n-1}, H_k = I - tau_k v_k v_k^T. */
void mvg__qr_house(int m, int n, mvg_real *A, int lda, mvg_real *tau);

/* B (m x nb) <- H_k B for the reflector k stored in column k of the
 * factored QR (rows k..m-1 of B are touched). */
void mvg__qr_apply_one(int m, int k, const mvg_real *QR, int ldqr, mvg_real tauk,
                       int nb, mvg_real *B, int ldb);

/* Q (m x n, leading dimension ldq) <- the first n columns of
 * H_0 ... H_{n-1} from a factored QR (Q may not overlap QR). */
void mvg__qr_form_q(int m, int n, const mvg_real *QR, int ldqr, const mvg_real *tau,
                    mvg_real *Q, int ldq);

/* B (n x nrhs) <- op(T)^-1 B for the triangular n x n T: lower (nonzero)
 * or upper triangle of T, op = transpose when trans, unit diagonal
 * assumed when unit.  Diagonal entries must be nonzero (not checked). */
void mvg__tri_solve(int n, int nrhs, const mvg_real *T, int ldt, int lower, int trans,
                    int unit, mvg_real *B, int ldb);

/* In-place LU with partial pivoting that never stops: an exactly zero pivot
 * column is skipped.  Returns min |u_kk| (+Inf for n == 0); *sign gets the
 * permutation's sign. */
mvg_real mvg__lu_raw(int n, mvg_real *A, int lda, int *piv, int *sign);

#endif

/* mvg/eig.h - symmetric eigen-decomposition by cyclic Jacobi (Hartley §8).
 *
 * Method (src/linalg/eig.c): row-cyclic Jacobi with a threshold for the
 * first sweeps and a relative negligibility test, so repeated eigenvalues,
 * zero and graded matrices are handled and V is orthogonal to working
 * precision; tiny eigenvalues of graded positive definite matrices keep
 * high relative accuracy.  Cost about 12 n^3 flops per sweep with vectors
 * (6 n^3 without), 5 sweeps at n = 4 to 9 at n = 100; meant for n up to a
 * few hundred (docs/bench/linalg.md).
 */
#ifndef MVG_EIG_H
#define MVG_EIG_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Arena bytes mvg_eig_jacobi(n, ...) takes (the rule of core.h: exact with
 * V, an upper bound without).  0 for n < 0. */
size_t mvg_eig_workspace(int n);

/* A = V diag(w) V^T for the symmetric n x n matrix A (n >= 0).
 * @param[in]  A      n x n, lda >= max(1, n); only the LOWER triangle
 *                    (j <= i) is read (symmetry is assumed, not checked);
 *                    untouched; finite.
 * @param[out] w      n eigenvalues sorted ASCENDING (w[0] smallest; may be
 *                    NULL only when n == 0).
 * @param[out] V      n x n, eigenvectors as the COLUMNS (column k belongs
 *                    to w[k]), orthonormal, so A V = V diag(w); ldv >=
 *                    max(1, n).  May be NULL for eigenvalues only.  Signs
 *                    are arbitrary; for repeated eigenvalues any orthonormal
 *                    basis of the eigenspace.
 * @param[out] sweeps may be NULL; number of Jacobi sweeps used.
 * @param      ws     arena, mvg_eig_workspace(n) bytes suffice; given back
 *                    before returning.
 * Outputs must not overlap A or each other.  On any status but MVG_OK no
 * output is written.
 * @return MVG_OK; MVG_EINVAL (ws NULL, n < 0, lda or ldv too small, A or w
 * NULL with n > 0, NaN/Inf in the lower triangle); MVG_ENOMEM (arena too
 * small); MVG_ENOCONV (sweep limit of 60 reached; not expected for finite
 * input).
 * Range: any finite A, from subnormal entries to MVG_REAL_MAX: the working
 * copy is scaled by an exact power of two to max |a_ij| in [0.5, 1) and w
 * scaled back (eigenvalues below the subnormal range round to 0). */
mvg_status mvg_eig_jacobi(int n, const mvg_real *A, int lda, mvg_real *w,
                          mvg_real *V, int ldv, int *sweeps, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

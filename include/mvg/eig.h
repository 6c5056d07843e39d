/* mvg/eig.h - symmetric eigen-decomposition by cyclic Jacobi (Hartley §8).
 *
 * Statuses: MVG_OK, MVG_EINVAL (NULL, bad dims, NaN/Inf input, or A not
 * symmetric to within n*MVG_EPS*max|a|... only the lower triangle is read,
 * so symmetry is assumed, not checked), MVG_ENOMEM, MVG_ENOCONV (sweep
 * limit reached; outputs untouched).
 */
#ifndef MVG_EIG_H
#define MVG_EIG_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

size_t mvg_eig_workspace(int n);
/* A (n x n symmetric, lower triangle read, untouched): eigenvalues w[n]
 * sorted ASCENDING (w[0] smallest), eigenvectors as the COLUMNS of V
 * (n x n, orthonormal; V may be NULL for values only), so A V = V diag(w).
 * *sweeps (may be NULL) gets the number of Jacobi sweeps used. */
mvg_status mvg_eig_jacobi(int n, const mvg_real *A, int lda, mvg_real *w,
                          mvg_real *V, int ldv, int *sweeps, mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif

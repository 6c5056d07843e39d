/* tests/tu_linalg.h - residual measures for the eigen/SVD suites (and the
 * linalg benchmark), computed in double whatever mvg_real is.
 *
 * Include after testutil.h (or after <math.h> and "mvg/core.h").
 */
#ifndef MVG_TU_LINALG_H
#define MVG_TU_LINALG_H
#include <math.h>
#include <stddef.h>
#include "mvg/core.h"

#define TU_AT(M, ld, i, j) ((double)(M)[(size_t)(i) * (size_t)(ld) + (size_t)(j)])

/* Frobenius norm of an m x n block. */
static inline double tu_fro(int m, int n, const mvg_real *A, int lda)
{
    double s = 0;
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) s += TU_AT(A, lda, i, j) * TU_AT(A, lda, i, j);
    return sqrt(s);
}

/* ||Q^T Q - I||_F for the c columns of the r x c matrix Q. */
static inline double tu_orth_err(int r, int c, const mvg_real *Q, int ldq)
{
    double e = 0;
    int i, j, k;
    for (i = 0; i < c; i++)
        for (j = 0; j < c; j++) {
            double d = i == j ? -1.0 : 0.0;
            for (k = 0; k < r; k++) d += TU_AT(Q, ldq, k, i) * TU_AT(Q, ldq, k, j);
            e += d * d;
        }
    return sqrt(e);
}

/* ||A - U diag(s) V^T||_F, A m x n, U m x p, V n x p. */
static inline double tu_svd_resid(int m, int n, int p, const mvg_real *A, int lda,
                                  const mvg_real *U, int ldu, const mvg_real *s,
                                  const mvg_real *V, int ldv)
{
    double e = 0;
    int i, j, k;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double d = TU_AT(A, lda, i, j);
            for (k = 0; k < p; k++)
                d -= TU_AT(U, ldu, i, k) * (double)s[k] * TU_AT(V, ldv, j, k);
            e += d * d;
        }
    return sqrt(e);
}

/* ||A V - V diag(w)||_F for the n x n symmetric A (full storage). */
static inline double tu_eig_resid(int n, const mvg_real *A, int lda, const mvg_real *w,
                                  const mvg_real *V, int ldv)
{
    double e = 0;
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double d = -TU_AT(V, ldv, i, j) * (double)w[j];
            for (k = 0; k < n; k++) d += TU_AT(A, lda, i, k) * TU_AT(V, ldv, k, j);
            e += d * d;
        }
    return sqrt(e);
}

/* ||A x||_2 for A m x n and x n. */
static inline double tu_matvec_norm(int m, int n, const mvg_real *A, int lda, const mvg_real *x)
{
    double e = 0;
    int i, j;
    for (i = 0; i < m; i++) {
        double d = 0;
        for (j = 0; j < n; j++) d += TU_AT(A, lda, i, j) * (double)x[j];
        e += d * d;
    }
    return sqrt(e);
}

/* Hilbert matrix H_ij = 1 / (i + j + 1), m x n. */
static inline void tu_hilbert(int m, int n, mvg_real *A, int lda)
{
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) A[(size_t)i * lda + j] = (mvg_real)(1.0 / (i + j + 1));
}

#endif

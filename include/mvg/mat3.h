/* mvg/mat3.h - fixed-size 3x3 / 3-vector helpers (row-major arrays). */
#ifndef MVG_MAT3_H
#define MVG_MAT3_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* det A by cofactors (may under/overflow for extreme scales). */
mvg_real mvg_det3(const mvg_real A[9]);
/* adj = adjugate of A (transposed cofactors), A adj = det(A) I; exact
 * products, no scaling; adj must not alias A. */
void mvg_adj3(const mvg_real A[9], mvg_real adj[9]);
/* Ainv = A^-1 (may alias A).  MVG_ESINGULAR when |det| <= 8*MVG_EPS*
 * prod of row norms (scale invariant; A is first scaled by a power of two
 * so det cannot under/overflow); MVG_EINVAL on NULL or non-finite input;
 * Ainv untouched on failure. */
mvg_status mvg_inv3(const mvg_real A[9], mvg_real Ainv[9]);
/* c = a x b (c may alias a or b). */
void mvg_cross3(const mvg_real a[3], const mvg_real b[3], mvg_real c[3]);
/* S = [a]_x, so S b = a x b. */
void mvg_skew3(const mvg_real a[3], mvg_real S[9]);
/* C = A B (C may alias A or B). */
void mvg_mul3(const mvg_real A[9], const mvg_real B[9], mvg_real C[9]);
/* y = A x (y may alias x). */
void mvg_mul3v(const mvg_real A[9], const mvg_real x[3], mvg_real y[3]);
/* B = A^T (may alias). */
void mvg_transpose3(const mvg_real A[9], mvg_real B[9]);
mvg_real mvg_dot3(const mvg_real a[3], const mvg_real b[3]);
/* Overflow/underflow-safe Euclidean norm. */
mvg_real mvg_norm3(const mvg_real a[3]);

#ifdef __cplusplus
}
#endif
#endif

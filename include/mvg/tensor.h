/* mvg/tensor.h - trifocal and quadrifocal tensors from cameras and their
 * multilinear constraints (Kanatani §3.5-3.6, eqs. (21)-(30)).
 *
 * Storage: T[9 i + 3 j + k] = T_i^{jk}; Q[27 i + 9 j + 3 k + l] = Q^{ijkl}
 * (indices 0..2).  Points u and lines l are homogeneous 3-vectors
 * (u = (u, v, 1) for pixels); a line through points u and v is u x v
 * (Kanatani (24)).  Tensors are returned with unit Frobenius norm and their
 * entry of largest magnitude positive (they are defined up to scale).
 * Statuses: MVG_OK; MVG_EINVAL (NULL, NaN/Inf); MVG_EDEGENERATE (the
 * tensor vanishes: rank-deficient cameras).  No workspace; outputs
 * untouched on failure.
 */
#ifndef MVG_TENSOR_H
#define MVG_TENSOR_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

/* Kanatani (22): T_i^{jk} = sum_{l,m} eps_ilm det(P1^l; P1^m; P2^j; P3^k),
 * P^k = row k of P. */
mvg_status mvg_trifocal_from_cameras(const mvg_real P1[12], const mvg_real P2[12],
                                     const mvg_real P3[12], mvg_real T[27]);
/* Trilinear constraint (21) for a point triple: the 9 residuals
 *   r[3 p + q] = sum eps_jlp eps_kmq T_i^{jk} u1^i u2^l u3^m
 *             = ([u2]x^T G [u3]x)_pq,  G_jk = sum_i u1^i T_i^{jk};
 * all vanish for a true match (4 are independent). */
mvg_status mvg_trifocal_point_residual(const mvg_real T[27], const mvg_real u1[3],
                                       const mvg_real u2[3], const mvg_real u3[3],
                                       mvg_real r[9]);
/* Point-line-line constraint (25): *r = sum T_i^{jk} u1^i l2_j l3_k, zero
 * when l2 (view 2) and l3 (view 3) pass through the images of the point
 * seen at u1. */
mvg_status mvg_trifocal_line_residual(const mvg_real T[27], const mvg_real u1[3],
                                      const mvg_real l2[3], const mvg_real l3[3],
                                      mvg_real *r);

/* Kanatani (27): Q^{ijkl} = det(P1^i; P2^j; P3^k; P4^l). */
mvg_status mvg_quadrifocal_from_cameras(const mvg_real P1[12], const mvg_real P2[12],
                                        const mvg_real P3[12], const mvg_real P4[12],
                                        mvg_real Q[81]);
/* Quadrilinear constraint (26) for a point quadruple: 81 residuals
 *   r[27 a + 9 b + 3 c + d] = sum eps_ima eps_jnb eps_kpc eps_lqd Q^{ijkl}
 *                             u1^m u2^n u3^p u4^q. */
mvg_status mvg_quadrifocal_point_residual(const mvg_real Q[81], const mvg_real u1[3],
                                          const mvg_real u2[3], const mvg_real u3[3],
                                          const mvg_real u4[3], mvg_real r[81]);
/* Line constraint (30): *r = sum Q^{ijkl} l1_i l2_j l3_k l4_l, zero when the
 * four lines are images of lines through one space point (back-projected
 * planes meet in a point). */
mvg_status mvg_quadrifocal_line_residual(const mvg_real Q[81], const mvg_real l1[3],
                                         const mvg_real l2[3], const mvg_real l3[3],
                                         const mvg_real l4[3], mvg_real *r);

#ifdef __cplusplus
}
#endif
#endif

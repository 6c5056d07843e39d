/* src/recon/recon_internal.h - private helpers shared by the recon stages
 * (mvg__ prefix, not installed). */
#ifndef MVG_RECON_INTERNAL_H
#define MVG_RECON_INTERNAL_H
#include "mvg/recon.h"

/* 1 if view i of pr is estimated */
#define MVG__VIEW_OK(pr, i) (!(pr)->view_ok || (pr)->view_ok[i])
#define MVG__POINT_OK(pr, j) (!(pr)->point_ok || (pr)->point_ok[j])

/* Validate the header of a projective reconstruction (sizes, pointers,
 * ref_view in range and estimated, estimated cameras and points finite,
 * reference camera (I | 0) to 1e3 MVG_EPS of its norm). */
mvg_status mvg__proj_check(const mvg_projective *pr);

/* A' = A - p v^T for camera P = (A | p) (Hartley §7: A (I + t v^T)). */
void mvg__plane_left(const mvg_real P[12], const mvg_real v[3], mvg_real Ap[9]);

/* Number of estimated views other than the reference. */
int mvg__other_views(const mvg_projective *pr);

/* Upper-triangular K from (k_u, s, p_u, k_v, p_v). */
void mvg__k_from_params(const mvg_real q[5], mvg_real K[9]);
void mvg__k_to_params(const mvg_real K[9], mvg_real q[5]);

#endif

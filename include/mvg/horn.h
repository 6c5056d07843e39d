/* mvg/horn.h - absolute orientation with scale: Horn's closed form with
 * unit quaternions (J. Opt. Soc. Am. A 4(4), 1987), and the RMS distance
 * after alignment, the measure Hartley §11 uses against ground truth.
 *
 * Finds s, R, t minimizing sum_i |B_i - (s R A_i + t)|^2 for point sets
 * A, B (n x 3, ldA, ldB >= 3), row i of A matching row i of B.
 * Statuses: MVG_OK; MVG_EINVAL (NULL, n < 0, bad ld, NaN/Inf, unknown
 * flags); MVG_ENOMEM; MVG_EDEGENERATE (n < 3, A or B coincident or
 * collinear, so the rotation is not determined); MVG_ENONFINITE (only
 * mvg_horn_align: s, t or the rms is not representable, e.g. A near
 * 2^-1000 and B near 2^1000 with MVG_HORN_SCALE).  Outputs untouched on
 * failure.
 * Range of mvg_horn_align: any finite A and B, subnormal to MVG_REAL_MAX;
 * the sums run on copies scaled by exact powers of two (2^-ea A, 2^-eb B,
 * one common power without MVG_HORN_SCALE), so no square overflows or
 * underflows.  mvg_horn_rms squares the residuals as given: it needs
 * |B - (s R A + t)| below sqrt(MVG_REAL_MAX / n).
 */
#ifndef MVG_HORN_H
#define MVG_HORN_H
#include "mvg/core.h"
#ifdef __cplusplus
extern "C" {
#endif

#define MVG_HORN_SCALE   1  /* estimate s (else s = 1) */
#define MVG_HORN_REFLECT 2  /* also try an improper R (det -1) and keep the
                               better fit: for frames of opposite handedness */

size_t mvg_horn_workspace(void);
/* R (3x3; det +1, or -1 with MVG_HORN_REFLECT when that fits better), t,
 * *s and *rms = sqrt(sum |B_i - (s R A_i + t)|^2 / n); R, t, s, rms may be
 * NULL individually.  With MVG_HORN_SCALE, s = sum b'.(R a') / sum |a'|^2
 * (centred points): the least-squares scale for the stated objective. */
mvg_status mvg_horn_align(int n, const mvg_real *A, int ldA, const mvg_real *B, int ldB,
                          int flags, mvg_real R[9], mvg_real t[3], mvg_real *s,
                          mvg_real *rms, mvg_arena *ws);

/* *rms = sqrt(sum |B_i - (s R A_i + t)|^2 / n) for a given similarity
 * (n == 0 gives 0).  No workspace. */
mvg_status mvg_horn_rms(int n, const mvg_real *A, int ldA, const mvg_real *B, int ldB,
                        const mvg_real R[9], const mvg_real t[3], mvg_real s, mvg_real *rms);

#ifdef __cplusplus
}
#endif
#endif

/* src/recon/kan_internal.h - private helpers shared by the Kanatani recon
 * files (mvg__ prefix, not installed). */
#ifndef MVG_KAN_INTERNAL_H
#define MVG_KAN_INTERNAL_H
#include "mvg/daq.h"

/* RMS of sqrt(dx^2 + dy^2) of the model x ~ K_k (R_k X + t_k) over the
 * observations of estimated views and points (K per view with k_stride 9,
 * shared with 0); per-view RMS into vr[n_views] (cnt: n_views ints of
 * scratch) when vr is not NULL.  Inputs assumed valid. */
mvg_real mvg__daq_rms(const mvg_tracks *t, const mvg_real *K, int k_stride, const mvg_real *R,
                      const mvg_real *tr, const mvg_real *X, const unsigned char *vok,
                      const unsigned char *pok, mvg_real *vr, int *cnt);

#endif

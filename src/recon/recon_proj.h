/* src/recon/recon_proj.h - the state of stage 1 (Hartley §6), shared by
 * the sequential driver (recon_projective.c) and its robust steps
 * (recon_robust.c).  Private to src/recon. */
#ifndef MVG_RECON_PROJ_H
#define MVG_RECON_PROJ_H
#include "mvg/recon.h"
#include "mvg/ba.h"

typedef struct proj_ctx {
    const mvg_tracks *t;
    int nv, np, no;
    int *vptr, *vobs;           /* observations by view (CSR)     */
    int *tptr, *tobs;           /* observations by track (CSR)    */
    mvg_real *x;                /* [12 nv | 4 np] BA parameters   */
    unsigned char *vok, *pok, *vfail;
    mvg_ba_obs *bobs;           /* [no] observation k, normalized (the
                                   bundles' list: inactive ones predict
                                   themselves, see mvg__recon_project),
                                   or NULL (MVG_BA_CG, the small-RAM
                                   solver): then t->obs through T, on the
                                   fly (mvg__recon_obs_xy), and the
                                   bundles read t->obs with T as their
                                   obs_map                              */
    mvg_real T[9];              /* the normalization (proj_setup)     */
    unsigned char *fcam, *fpt;
    mvg_ba_obs *cobs;           /* [no] the bundles' compact list, or
                                   NULL (proj_ba_list)               */
    int *cmap;                  /* [no] its entries' indices in bobs  */
    int *cptr, *cidx;           /* its by-point index (CSR)           */
    unsigned char *cfix, *pfix; /* the bundles' charts: the entry of each
                                   P (0..11) and X (0..3) held fixed
                                   (recon_projective.c, proj_charts)     */
    const mvg_real **Ps;        /* [nv] camera pointers           */
    int ref;
    mvg_ba_solver solver;       /* of the bundles                 */
    mvg_arena *ws;
    /* robust mode (act == NULL: every observation is trusted) */
    unsigned char *act;         /* [no] 1: an inlier of the current model
                                   (meaningful for estimated views and
                                   points), 0: rejected for now          */
    mvg_real thr;               /* inlier threshold on the reprojection
                                   error (normalized units)              */
    mvg_real sigma;             /* noise estimate (normalized units)     */
    mvg_real floor;             /* least threshold (rounding level)      */
    int thr_fixed;              /* the caller gave the threshold         */
    mvg_ba_loss loss;           /* of the bundles                         */
    mvg_real lambda0;           /* their starting damping (0: the BA's)   */
    int ransac_iter;
    mvg_real min_inlier_ratio;
    mvg_rng rng;
} proj_ctx;

/* Observation k in normalized coordinates: bobs[k].x, or without the
 * copy T applied to t->obs[k] by the expression of
 * mvg_normalize_apply_2d (the same bits as the copy).  Out of line
 * (recon_projective.c): one call is smaller than its body at every use. */
void mvg__recon_obs_xy(const proj_ctx *c, int k, mvg_real xy[2]);

/* u = (P X)_{1,2} / (P X)_3 for observation k of camera cam and point pt
 * (the mvg_ba_problem callback; user NULL: no activity test). */
int mvg__recon_project(void *user, int k, int cam, int pt, const mvg_real *shared,
                      const mvg_real *P, const mvg_real *X, mvg_real pred[2],
                      mvg_real *Js, mvg_real *Jc, mvg_real *Jp);
/* Reprojection error |x_k - proj| (normalized) of observation k with the
 * current cameras and points; MVG_REAL_MAX on the principal plane. */
mvg_real mvg__recon_err(const proj_ctx *c, int k);

/* Robust steps (recon_robust.c).  All take their scratch from c->ws and
 * give it back; MVG_ENOMEM is the only error they return, else MVG_OK. */

/* The initial pair by RANSAC on F: among the pairs sharing >= 90% of the
 * most tracks, up to 8 of the widest median displacement, the one with
 * the most tracks consistent with F (the widest within 90% of it).
 * Sets *a, *b (-1: none), the consensus in c->fpt (1 per track), F, the
 * threshold and noise, report fields.  *degen: MVG_RECON_DEGEN_* when
 * every candidate pair is better explained by a homography.  The n_excl
 * pairs a * nv + b of excl (a < b) are not candidates. */
mvg_status mvg__recon_pair_robust(proj_ctx *c, int min_shared, const int *excl, int n_excl,
                                 int *a, int *b, mvg_real F[9], mvg_recon_projective_report *r,
                                 unsigned *degen);
size_t mvg__recon_pair_robust_workspace(int nv, int np, int no);
/* View v by RANSAC over 6-point DLT resections from its observations of
 * reconstructed tracks, refit on the consensus.  *ok = 0 when the
 * consensus is below min_resection or not a majority (min_inlier_ratio);
 * *few = 1 when that was for too few inliers (enough candidates).  On
 * *ok = 1 the camera is in P and the view's act flags are set. */
mvg_status mvg__recon_resect_robust(proj_ctx *c, int v, int min_resection, mvg_real P[12],
                                   int *ok, int *few);
size_t mvg__recon_resect_robust_workspace(int nv, int np, int no);
/* Track j's point from all its observations in estimated views: the DLT
 * when every one fits, else the best two-view pair's consensus; sets
 * pok[j] and the act flags of those observations. */
mvg_status mvg__recon_tri_robust(proj_ctx *c, int j, mvg_real max_ratio);
size_t mvg__recon_tri_robust_workspace(int nv);
/* Noise and threshold from the current residuals (when not fixed). */
mvg_status mvg__recon_scale(proj_ctx *c);
/* *gross = 1 when some active observation (an inlier of an estimated view
 * and point) has a standardized error (the re-test's) above mult * thr
 * or not finite (a point on the camera's principal plane); else 0.  Scratch: nv + np ints.  MVG_OK or
 * MVG_ENOMEM. */
mvg_status mvg__recon_gross(proj_ctx *c, mvg_real mult, int *gross);
/* Every observation of an estimated view and point re-tested against the
 * current model (act = error <= thr, and the sign test of Hartley's
 * cheirality when sign != 0); points left with fewer than two inliers or
 * a minority triangulated again robustly.  *changed: act flags that
 * changed. */
mvg_status mvg__recon_retest(proj_ctx *c, mvg_real max_ratio, int sign, int *changed);

#endif

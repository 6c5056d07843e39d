/* mvg/kanatani.h - Euclidean reconstruction from uncalibrated views by
 * Kanatani's route ("Latest progress of 3-D reconstruction from multiple
 * camera images", §4): projective reconstruction by factorization (§4.5,
 * Appendix B; mvg/projfact.h), Euclidean upgrading by the dual absolute
 * quadric (§4.3-4.4, Appendix A; mvg/daq.h), by default refined by
 * Hartley's §7 LM over (K, plane at infinity), then the same Euclidean
 * bundle adjustment with one shared K as Hartley's route (Hartley §5,
 * mvg_recon_euclidean_ba in mvg/recon.h).  It fills the same
 * mvg_reconstruct_result as mvg_reconstruct_uncalibrated.
 *
 * The factorization needs every track in every view (MVG_EINVAL
 * otherwise); MVG_KAN_PROJ_SEQUENTIAL takes Hartley's sequential
 * projective reconstruction (§6) instead, which handles missing data.
 * The DAQ upgrade assumes zero skew and unit aspect ratio with per-view f
 * and principal point.  Its per-view principal points are weakly
 * determined and follow any skew or aspect ratio other than 1 far off (on
 * the Table 2 camera, skew -50 px and aspect 0.9, they scatter by hundreds
 * of pixels even without noise), so by default only its plane at infinity
 * and the medians of its f, u0, v0 are kept: they start Hartley's §7 LM
 * over one K and the plane, and the bundle frees skew and aspect unless
 * flags hold them.
 */
#ifndef MVG_KANATANI_H
#define MVG_KANATANI_H
#include "mvg/core.h"
#include "mvg/tracks.h"
#include "mvg/recon.h"
#include "mvg/projfact.h"
#include "mvg/daq.h"
#ifdef __cplusplus
extern "C" {
#endif

#define MVG_KAN_PROJ_FACTORIZATION 0   /* Kanatani §4.5, Appendix B      */
#define MVG_KAN_PROJ_SEQUENTIAL    1   /* Hartley §6 (missing data)      */

typedef struct mvg_kanatani_options {
    int projective;                 /* MVG_KAN_PROJ_* (factorization)        */
    mvg_projfact_options fact;      /* for MVG_KAN_PROJ_FACTORIZATION        */
    mvg_recon_projective_options seq;  /* for MVG_KAN_PROJ_SEQUENTIAL        */
    mvg_daq_options daq;
    int daq_auto_init;              /* nonzero (default): daq.f0, u0, v0 from
                                       the tracks: the centre of the image
                                       points' bounding box and its larger
                                       side                                 */
    int refine_p2e;                 /* nonzero (default): from the DAQ's plane
                                       at infinity and the median K, Hartley's
                                       projective-to-Euclidean LM over (K, v)
                                       (§7, mvg_recon_p2e, with flags), then
                                       mvg_recon_upgrade; else the DAQ's H
                                       with the median K (A.5)              */
    mvg_recon_p2e_options p2e;
    int search_fallback;            /* nonzero (default): when the DAQ start
                                       is poor or the DAQ fails (report
                                       daq_poor, daq_status), the plane
                                       at infinity from Hartley's cheiral LP
                                       and search instead (§9, §10 step 3,
                                       mvg_recon_quasi_affine and
                                       mvg_recon_search on the same
                                       projective reconstruction)           */
    mvg_recon_search_options search;   /* for the fallback (p2e.flags are set
                                       from flags); when the fallback runs
                                       and finds no plane the route fails
                                       with its status (report
                                       search_status)                       */
    int flags;                      /* MVG_RECON_ZERO_SKEW |
                                       MVG_RECON_SQUARE_PIXELS for the bundle */
    int run_bundle;                 /* nonzero (default): the bundle         */
    mvg_recon_ebundle_options ebundle;
    /* Optional: called at the start of each stage (1 projective, 2 DAQ,
     * 3 bundle); nonzero return stops the run with MVG_ECALLBACK. */
    int (*progress)(void *user, int stage);
    void *progress_user;
} mvg_kanatani_options;

typedef struct mvg_kanatani_report {
    int stage;                      /* last stage entered (0: input checks)  */
    mvg_tracks_info tracks;         /* the input check                       */
    mvg_status proj_status;         /* of stage 1 (MVG_ENOCONV: usable)       */
    mvg_projfact_report fact;       /* stage 1, factorization (history NULL) */
    mvg_recon_projective_report seq;   /* stage 1, sequential                */
    mvg_status daq_status;          /* of stage 2 (MVG_ENOCONV: usable)       */
    mvg_daq_report daq;
    mvg_real K_start[9];            /* the shared K the bundle started from   */
    mvg_real f_spread;              /* (max - min) / median of the per-view f
                                       of the DAQ (0 for one camera)        */
    mvg_real rms_proj;              /* RMS (px) of the projective stage       */
    mvg_real rms_daq;               /* RMS (px) of the DAQ model, per-view K  */
    int daq_poor;                   /* 1: rms_daq > 3 rms_proj + 0.5 px: the
                                       DAQ start is unreliable (a camera off
                                       its model - skew, aspect ratio - or a
                                       near-critical motion); compare with
                                       mvg_reconstruct_uncalibrated          */
    int searched;                   /* 1: the fallback search gave the start
                                       (then refined is 0)                  */
    mvg_status search_status;       /* of the fallback (MVG_OK when unused)   */
    mvg_recon_cheiral_report cheiral;  /* of the fallback                    */
    mvg_recon_search_report search;    /* of the fallback                    */
    int refined;                    /* 1: the §7 refinement was used          */
    mvg_status p2e_status;
    mvg_recon_p2e_report p2e;
    mvg_real rms_start;             /* RMS (px) with the shared K_start       */
    mvg_recon_ebundle_report ebundle;
    mvg_real rms_final;             /* RMS (px) of the result                 */
    int outliers_as_missing;        /* robust (seq.robust, the default): the
                                       robust sequential stage found outliers,
                                       so they were removed as missing data
                                       and its reconstruction used instead of
                                       factorization (which needs complete,
                                       clean tracks); seq holds its report   */
    int n_readmitted;               /* outliers that fit the final model      */
} mvg_kanatani_report;

void mvg_kanatani_options_default(mvg_kanatani_options *o);
/* Upper bound of the arena bytes (0: invalid input, SIZE_MAX: overflow). */
size_t mvg_kanatani_reconstruct_workspace(const mvg_tracks *t, const mvg_kanatani_options *o);

/* Projective factorization (or the sequential stage), DAQ upgrading,
 * Euclidean bundle adjustment.  The result is in the frame of its
 * reference view (R = I, t = 0): the projective stage's reference, or the
 * first estimated view; the scale is that of the start the bundle refines
 * (mvg_daq_upgrade's unit RMS spread of the points, or the upgrade of the
 * search fallback), the bundle holding it.  res arrays as in
 * mvg_reconstruct_result (C and view_rms may be NULL).
 * @return MVG_OK; MVG_EINVAL (NULL, size mismatch, invalid tracks, a
 *   track missing from a view with the factorization, bad options);
 *   MVG_EDEGENERATE (fewer than 3 views, or from a stage: see
 *   report->stage); MVG_ENOMEM; MVG_ECALLBACK; a stage's failure status.
 *   On any failure res is untouched. */
mvg_status mvg_kanatani_reconstruct(const mvg_tracks *t, const mvg_kanatani_options *o,
                                    mvg_reconstruct_result *res, mvg_kanatani_report *rep,
                                    mvg_arena *ws);

#ifdef __cplusplus
}
#endif
#endif /* MVG_KANATANI_H */

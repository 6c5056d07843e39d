/* src/recon/recon_internal.h - private helpers shared by the recon stages
 * (mvg__ prefix, not installed). */
#ifndef MVG_RECON_INTERNAL_H
#define MVG_RECON_INTERNAL_H
#include "mvg/recon.h"
#include "mvg/ba.h"

/* 1 if view i of pr is estimated */
#define MVG__VIEW_OK(pr, i) (!(pr)->view_ok || (pr)->view_ok[i])
#define MVG__POINT_OK(pr, j) (!(pr)->point_ok || (pr)->point_ok[j])

/* Validate the header of a projective reconstruction (sizes, pointers,
 * ref_view in range and estimated, estimated cameras and points finite,
 * reference camera (I | 0) to 1e3 MVG_EPS of its norm). */
mvg_status mvg__recon_proj_check(const mvg_projective *pr);

/* A' = A - p v^T for camera P = (A | p) (Hartley §7: A (I + t v^T)). */
void mvg__plane_left(const mvg_real P[12], const mvg_real v[3], mvg_real Ap[9]);

/* Number of estimated views other than the reference. */
int mvg__other_views(const mvg_projective *pr);

/* Upper-triangular K from (k_u, s, p_u, k_v, p_v). */
void mvg__k_from_params(const mvg_real q[5], mvg_real K[9]);
void mvg__k_to_params(const mvg_real K[9], mvg_real q[5]);

/* The residuals f (6 per estimated view besides the reference) of Hartley
 * §7 eq. (5) at q = (k_u, s, p_u, k_v, p_v, v) and, when J is not NULL,
 * their analytic derivatives J[j nres + r] = d f_r / d q_j (8 columns of
 * nres) (recon_p2e.c).  Scratch mvg_rq3_workspace().  0 on success, 1 when
 * K or a camera is singular there. */
int mvg__p2e_resid_jac(const mvg_projective *pr, const mvg_real q[8], mvg_real *f,
                       mvg_real *J, mvg_arena *ws);

/* Homogeneous DLT triangulation from k views (cameras Ps[v], points
 * x[2v], x[2v+1]) and homogeneous DLT resection from n >= 6 points X (4
 * each) and images x (2 each); *ratio = smallest / second smallest
 * singular value of the system.  mvg_triangulate_dlt / mvg_resection_dlt
 * (geom) take Euclidean points, which a projective frame cannot promise. */
size_t mvg__tri_h_workspace(int nv);
mvg_status mvg__tri_h(int k, const mvg_real *const *Ps, const mvg_real *x, mvg_real X[4],
                      mvg_real *ratio, mvg_arena *ws);
size_t mvg__resect_h_workspace(int n);
mvg_status mvg__resect_h(int n, const mvg_real *X, const mvg_real *x, mvg_real P[12],
                         mvg_real *ratio, mvg_arena *ws);

/* Delta_2 of Hartley §11: X (3 n_points) = the points of e re-triangulated
 * with its cameras K (R_i | t_i) held (LM on the reprojection error from
 * e's point, from the DLT point if that fails; e's point where both fail
 * or fewer than two estimated views see it).  tptr/tobs: the observations
 * of t grouped by track (CSR).  Scratch mvg__recon_retri_workspace(nv);
 * MVG_OK or MVG_ENOMEM (X untouched). */
size_t mvg__recon_retri_workspace(int nv);

/* observation indices grouped by view (by_view) or by track (CSR: ptr
 * n + 1, idx no), in input order within a group (stable
 * counting sort; every index in range) */
void mvg__recon_csr(int n, int no, const mvg_obs *obs, int by_view, int *ptr, int *idx);
/* the same over the observations k with sel[k] set (sel NULL: all);
 * indices into obs, idx up to no */
void mvg__recon_csr_sel(int n, int no, const mvg_obs *obs, int by_view, const unsigned char *sel,
                        int *ptr, int *idx);
/* Observations of t grouped by track (CSR, stable counting sort): tptr
 * [n_tracks + 1], tobs [n_obs]; every obs[k].track in range. */
void mvg__recon_by_track(const mvg_tracks *t, int *tptr, int *tobs);
mvg_status mvg__recon_retriangulate(const mvg_tracks *t, const int *tptr, const int *tobs,
                                    const mvg_euclidean *e, mvg_real *X, mvg_arena *ws);


/* RMS of sqrt(dx^2 + dy^2) of the model x ~ K_k (R_k X + t_k) over the
 * observations of estimated views and points (K per view with k_stride 9,
 * shared with 0); per-view RMS into vr[n_views] (cnt: n_views ints of
 * scratch) when vr is not NULL.  Inputs assumed valid. */
mvg_real mvg__recon_rms(const mvg_tracks *t, const mvg_real *K, int k_stride, const mvg_real *R,
                        const mvg_real *tr, const mvg_real *X, const unsigned char *vok,
                        const unsigned char *pok, mvg_real *vr, int *cnt);


/* Copy a finished Euclidean reconstruction into the caller's result of
 * mvg_reconstruct_uncalibrated / mvg_kanatani_reconstruct: K, K_sd (from
 * the bundle's covariance, 0 when it has none), R, t, X, flags, centres
 * (when res->C), RMS and per-view RMS (cnt: n_views ints of scratch),
 * ref_view. */
void mvg__recon_result_out(const mvg_tracks *t, const mvg_euclidean *eu,
                           const mvg_recon_ebundle_report *eb, int ref,
                           mvg_reconstruct_result *res, int *cnt);


/* The projective reconstruction moved to normalized image coordinates
 * x' = N x (centroid 0, mean distance sqrt 2 over t's observations) by
 * P' = N P diag(N^-1, 1), X' = diag(N, 1) X (the reference camera stays
 * (I | 0), cameras and points rescaled to unit norm); Ni = N^-1.  A K found
 * in that frame is K' = N K: mvg__recon_denormalize_k gives K = N^-1 K'
 * (K33 = 1).  R, t and points of an upgrade are the same in both frames. */
void mvg__recon_normalize(const mvg_tracks *t, mvg_projective *pr, mvg_real Ni[9]);

/* The stages after a robust stage 1 on the caller's list t with stage 1's
 * verdicts sel (t->n_obs bytes, nonzero: an inlier; NULL: every
 * observation), read where it is instead of a filtered copy (issue 22:
 * n_obs mvg_obs less arena): each reads the observations with sel[k] in
 * t's order, the same ones in the same order as on mvg__recon_filter's
 * list, so with the same results bit for bit.  mvg__recon_quasi_affine_sel,
 * mvg__recon_upgrade_sel: mvg_recon_quasi_affine, mvg_recon_upgrade (their
 * statuses, arenas and aliasing; the public ones are these with sel NULL);
 * mvg__recon_rms_sel, mvg__recon_result_out_sel, mvg__recon_normalize_sel,
 * mvg__recon_behind_sel: mvg__recon_rms, mvg__recon_result_out,
 * mvg__recon_normalize, mvg__recon_behind. */
mvg_status mvg__recon_quasi_affine_sel(const mvg_tracks *t, const unsigned char *sel,
                                       mvg_projective *pr, mvg_real v[3],
                                       mvg_recon_cheiral_report *rep, mvg_arena *ws);
mvg_status mvg__recon_upgrade_sel(const mvg_tracks *t, const unsigned char *sel,
                                  const mvg_projective *pr, const mvg_real K[9],
                                  const mvg_real v[3], mvg_euclidean *out, mvg_arena *ws);
mvg_real mvg__recon_rms_sel(const mvg_tracks *t, const unsigned char *sel, const mvg_real *K,
                            int k_stride, const mvg_real *R, const mvg_real *tr,
                            const mvg_real *X, const unsigned char *vok,
                            const unsigned char *pok, mvg_real *vr, int *cnt);
void mvg__recon_result_out_sel(const mvg_tracks *t, const unsigned char *sel,
                               const mvg_euclidean *eu, const mvg_recon_ebundle_report *eb,
                               int ref, mvg_reconstruct_result *res, int *cnt);
void mvg__recon_normalize_sel(const mvg_tracks *t, const unsigned char *sel, mvg_projective *pr,
                              mvg_real Ni[9]);
int mvg__recon_behind_sel(const mvg_tracks *t, const unsigned char *sel, const mvg_euclidean *e);
/* P' = N P diag(N^-1, 1), X' = diag(N, 1) X in place, unit norms, the
 * reference camera kept (I | 0); views/points not ok untouched. */
void mvg__recon_proj_similarity(mvg_projective *pr, const mvg_real N[9], const mvg_real Ni[9]);
void mvg__recon_denormalize_k(const mvg_real Ni[9], mvg_real K[9]);


/* Arena bytes of mvg_ba_solve with the given solver for pb (dimensions
 * and callbacks set; obs and n_obs ignored) and any list of no
 * observations (mvg_ba_workspace_bound).  SIZE_MAX when the query fails
 * or overflows. */
size_t mvg__recon_ba_workspace(mvg_ba_problem *pb, int no, mvg_ba_solver solver);
/* t's observations as a bundle's list obs [t->n_obs] (cam = view, point =
 * track), their x normalized by Hartley's similarity T of them all
 * (MVG_OK; MVG_EDEGENERATE: all coincide; MVG_EINVAL). */
mvg_status mvg__recon_normalize_obs(const mvg_tracks *t, mvg_ba_obs *obs, mvg_real T[9]);
/* mvg_recon_euclidean_ba on a list the caller can give up: the bundle's
 * observation list is t->obs itself (mvg_obs and mvg_ba_obs have the same
 * layout), normalized in place, so the bundle holds no copy of it.  On
 * return (any status but MVG_EINVAL from the input checks) t->obs holds
 * the bundle's compacted, normalized list: the caller rebuilds its list
 * (mvg__recon_filter) before reading it again.  Same results, bit for bit,
 * as mvg_recon_euclidean_ba on the same list; arena
 * mvg__recon_euclidean_ba_inplace_workspace (n_obs mvg_ba_obs less). */
mvg_status mvg__recon_euclidean_ba_inplace(mvg_tracks *t, const mvg_recon_ebundle_options *o,
                                           mvg_euclidean *io, mvg_recon_ebundle_report *rep,
                                           mvg_arena *ws);
size_t mvg__recon_euclidean_ba_inplace_workspace(const mvg_tracks *t,
                                                 const mvg_recon_ebundle_options *o);
/* mvg_recon_euclidean_ba on the observations of t with sel[k] nonzero
 * (sel: t->n_obs verdicts; NULL: all), read where they are: no list is
 * copied or written.  The bundle takes t's whole list, measured through the
 * normalization T of the selected observations (mvg_ba_problem.obs_map),
 * and the observations it does not use (not selected, or of a point or
 * view it holds fixed) predict themselves with zero Jacobians, adding
 * exact zeros to the solver's sums: the same results, bit for bit, as
 * mvg_recon_euclidean_ba on the filtered list (mvg__recon_filter).  t is
 * not modified.  Arena mvg__recon_euclidean_ba_inplace_workspace(t, o);
 * statuses those of mvg_recon_euclidean_ba. */
mvg_status mvg__recon_euclidean_ba_sel(const mvg_tracks *t, const unsigned char *sel,
                                       const mvg_recon_ebundle_options *o, mvg_euclidean *io,
                                       mvg_recon_ebundle_report *rep, mvg_arena *ws);
/* A pipeline's workspace query against the arena, once the tracks are
 * validated: MVG_EINVAL for a query of 0 (then the options are invalid),
 * MVG_ENOMEM when the arena has less, else MVG_OK. */
mvg_status mvg__recon_arena_check(size_t need, const mvg_arena *ws);
/* 1 if s is one of the mvg_ba_solver values this build has (CHOLMOD only
 * in MVG_WITH_CHOLMOD builds; MVG_BA_AUTO in every build). */
int mvg__recon_solver_ok(mvg_ba_solver s);


/* The inlier threshold in units of the robust noise estimate sigma (the
 * median of the residual norms over sqrt(2 ln 2)): 3.5 for ideal
 * Gaussian noise would keep 99.8% of the inliers, but real corner noise
 * has heavier tails (the Oxford house loses 15% of its clean observations
 * at 3.5); at MVG__RECON_THR_MULT the Gaussian loses 4e-6 of them and a
 * gross mismatch (anywhere in the image) is still far beyond. */
#define MVG__RECON_THR_MULT MVG_R(5.0)

/* The robust verdicts through the later stages (recon_inliers.c).
 * mvg__recon_filter: ti = the observations of t with inl[k] (buf: n_obs
 * mvg_obs; same views and tracks).  mvg__recon_readmit_workspace: the
 * scratch of mvg__recon_readmit_rounds beside its bundle's.
 * mvg__recon_inlier_out: res->obs_inlier, view_inliers (when given) and
 * n_outliers (observations of an estimated view and point that are not
 * inliers; inl NULL: all are).  mvg__recon_centre_line_ratio: second /
 * first singular value of the centred camera centres of the estimated
 * views (0 for fewer than 3), scratch mvg__recon_centre_line_workspace(). */
void mvg__recon_filter(const mvg_tracks *t, const unsigned char *inl, mvg_obs *buf,
                       mvg_tracks *ti);
/* The inliers' list's arrays from ws, for a robust run of either route:
 * *icnt [n_tracks + 1] ints (the re-admission's counts), *iobs [n_obs + 1]
 * mvg_obs (mvg__recon_filter's buf).  MVG_OK, MVG_ENOMEM. */
mvg_status mvg__recon_alloc_inliers(const mvg_tracks *t, int **icnt, mvg_obs **iobs, mvg_arena *ws);
/* k-th smallest (0-based) of n >= 1 values, reordering a (Hoare's
 * selection, expected O(n)) */
mvg_real mvg__recon_select(int n, mvg_real *a, int k);
/* observations of estimated views and points whose point is not in
 * front of the camera (or does not project to a finite point) under e */
int mvg__recon_behind(const mvg_tracks *t, const mvg_euclidean *e);
size_t mvg__recon_readmit_workspace(int n_obs);
void mvg__recon_inlier_out(const mvg_tracks *t, const mvg_euclidean *e, const unsigned char *inl,
                           mvg_reconstruct_result *res);
/* Both routes' re-admission after their final bundle: at most two rounds
 * of re-testing every observation against e (an inlier stays one while its
 * view and point are estimated and the point is in front of the camera; an
 * outlier comes back when it also reprojects within *thr, raised unless
 * fixed to 5 sigma of the inliers' residuals under e and written back;
 * points left with fewer than two inliers lose point_ok; icnt: n_tracks
 * ints of scratch), the first always bundling when force, each
 * followed, when it changed something and run_bundle, by the bundle eo on
 * the new inliers (ti from iobs; *tu then points at it; iobs NULL: no
 * list, ti and tu untouched, the bundle on t with inl,
 * mvg__recon_euclidean_ba_sel; *er its report; a
 * bundle that fails other than MVG_ENOMEM ends the rounds with the model
 * before it).  *n_readmitted: inliers gained; *n_rounds: re-filterings of
 * ti.  MVG_OK or MVG_ENOMEM. */
mvg_status mvg__recon_readmit_rounds(const mvg_tracks *t, mvg_euclidean *e,
                                     const mvg_recon_ebundle_options *eo, int run_bundle,
                                     int fixed, int force, mvg_real *thr, int *icnt,
                                     unsigned char *inl, mvg_obs *iobs, mvg_tracks *ti,
                                     const mvg_tracks **tu, mvg_recon_ebundle_report *er,
                                     int *n_readmitted, int *n_rounds, mvg_arena *ws);
size_t mvg__recon_centre_line_workspace(void);
mvg_real mvg__recon_centre_line_ratio(const mvg_euclidean *e, mvg_arena *ws);

/* The calibration model's figures (recon_select.c): chi^2_0.99(d) for
 * d = 1..5 (0 for d < 1; d > 5 as 5), the K parameters a model's flags
 * fix, and a model's figures from its final bundle's report. */
mvg_real mvg__recon_chi2_99(int d);
int mvg__recon_calib_n_fixed(int flags);
void mvg__recon_calib_fill(const mvg_recon_ebundle_report *eb, const mvg_real K[9], int flags,
                           int cov_wanted, mvg_recon_calib_figures *f);
/* The plausibility rule (recon.h): the frame (image, else the
 * observations' box: centre u, v, width, height), a figures' K judged in
 * it, and the verdict of ladder model m against the reference *ref
 * (*cref: the lowest cost of the accepted models). */
void mvg__recon_calib_frame(const mvg_tracks *t, const mvg_real image_size[2], mvg_real box[4]);
void mvg__recon_calib_plausible(const mvg_real box[4], mvg_recon_calib_figures *f);
void mvg__recon_calib_judge(mvg_recon_calib_figures *cal, int m, int *ref, mvg_real *cref);
int mvg__recon_calib_witness_ok(const mvg_recon_calib_figures *f);
/* The principal-point coordinate ladder model 3 holds (MVG_RECON_FIXED_PU
 * or _PV; 0: no covariance in f to choose by), recon.h's rule. */
int mvg__recon_calib_weak_pp(const mvg_recon_calib_figures *f, const mvg_real box[4]);

/* The planes at infinity the modulus constraint admits for three views
 * (recon_modulus.c; Pollefeys & Van Gool): with P_ref = (I | 0) and the
 * other two estimated views a, b, the roots p of the three quartics
 * d2^3 d0 = d1^3 d3 of the pencils det(lambda X - Y), (X, Y) = (I, H_a),
 * (I, H_b), (H_a, H_b), H_i = A_i - a_i p^T, by total-degree homotopy
 * continuation (64 paths) in the variable q, p = pc + s q (pc a point and
 * s a length of the region searched: paths are followed while |q| < 100 /
 * sqrt(MVG_EPS)).  Out: the n_roots distinct real or near-real end points
 * (roots: room for 3 MVG__MODULUS_PATHS reals, p for each; kind_out: room
 * for MVG__MODULUS_PATHS ints), in path order.  kind MVG__MODULUS_REAL:
 * |Im q| <= 100 sqrt(MVG_EPS) (1 + |q|) and Newton on the real system from
 * Re q reaches a relative residual |F_e| / (|d2^3 d0| + |d1^3 d3|) <= 1e3
 * MVG_EPS (p is that point); MVG__MODULUS_NEAR: |Im q| <= 0.05 (1 + |q|)
 * otherwise (p = Re q: the true plane of noise-free views is a singular
 * root, which noise can split into a complex cluster).  End points within
 * 1e-4 (1 + |q|) of one kept are merged (a REAL one replacing a NEAR one).
 * Scratch mvg__recon_modulus_workspace().  MVG_OK; MVG_EINVAL (NULL, pc
 * not finite, s <= 0 or not finite, pr invalid or not exactly three
 * estimated views); MVG_EDEGENERATE (an equation vanishes identically);
 * MVG_ENOMEM (nothing written). */
#define MVG__MODULUS_PATHS 64
#define MVG__MODULUS_REAL 1
#define MVG__MODULUS_NEAR 2
typedef struct mvg__modulus_report {
    int n_paths;              /* paths tracked (64)                          */
    int n_finite;             /* ... reaching t = 1 at a finite point        */
    int n_stalled;            /* ... whose step fell below its floor past
                                 t = 1 - 1e-6 (1.2e-3 in float: a singular
                                 end point or one at infinity, approached
                                 slowly)                                    */
    int n_infinite;           /* ... leaving |q| < 100 / sqrt(MVG_EPS)       */
    int n_failed;             /* ... lost before that                        */
    int n_real;               /* distinct starts of kind REAL                */
    int n_near;               /* ... of kind NEAR                            */
    int n_repeated;           /* end points merged into one kept             */
    long steps;               /* predictor-corrector steps, all paths        */
} mvg__modulus_report;
size_t mvg__recon_modulus_workspace(void);
mvg_status mvg__recon_modulus(const mvg_projective *pr, const mvg_real pc[3], mvg_real s,
                              mvg_real *roots, int *kind, int *n_roots,
                              mvg__modulus_report *rep, mvg_arena *ws);

#endif

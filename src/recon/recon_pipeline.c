/* src/recon/recon_pipeline.c - Hartley's algorithm outline (§10): the six
 * stages chained, with the checks and warnings for ill-posed input. */
#include <stddef.h>
#include <string.h>
#include "mvg/recon.h"
#include "mvg/rotation.h"
#include "mvg/mat3.h"
#include "recon_internal.h"
#include "recon_optcheck.h"

const char *mvg_reconstruct_warning_text(unsigned bit)
{
    switch (bit) {
    case MVG_RECON_W_FEW_VIEWS: return "fewer than 3 views: the calibration K cannot be determined (Hartley §8 needs two motions)";
    case MVG_RECON_W_FEW_TRACKS: return "fewer than 8 tracks are seen in two or more views";
    case MVG_RECON_W_SHORT_VIEW: return "a view sees fewer than 6 tracks: it cannot be resected and is left out";
    case MVG_RECON_W_VIEW_LEFT_OUT: return "a view could not be added (too few reconstructed points, or coplanar ones)";
    case MVG_RECON_W_IDENTICAL: return "two views show identical images (no motion between them): they add no information";
    case MVG_RECON_W_COMMON_AXIS: return "all camera rotations are about one common axis (Hartley §11.3): the scale along that axis and the calibration entries listed in k_weak are weakly determined";
    case MVG_RECON_W_WEAK_K: return "a combination of calibration entries is poorly determined by the data (see k_weak, ebundle.k_weak_dir)";
    case MVG_RECON_W_KINF_ILL: return "the K-from-plane system (Hartley §8) has a second near-null direction: K = C^(1/2) is not determined by the motions";
    case MVG_RECON_W_SIGN_CONFLICT: return "some observations contradict the cheirality of the others (outliers or heavy noise)";
    case MVG_RECON_W_NO_CONV: return "a bundle adjustment stopped at its iteration limit";
    case MVG_RECON_W_OUTLIERS: return "some observations are gross mismatches: they were rejected as outliers (n_outliers, obs_inlier)";
    case MVG_RECON_W_FEW_INLIERS: return "a view was left out: too few of its observations agree with the reconstruction";
    case MVG_RECON_W_NO_PARALLAX: return "no parallax: a homography conjugate to a rotation explains every pair of views (a camera turning about its centre), so no depth and no Euclidean reconstruction can be had";
    case MVG_RECON_W_PLANAR: return "planar scene: a homography explains every pair of views, so F and the projective reconstruction are not determined by the points";
    case MVG_RECON_W_AMBIGUOUS: return "the calibration is ambiguous: another K fits the images within the noise (see alt_K, alt_cost)";
    case MVG_RECON_W_COLLINEAR: return "the camera centres lie on one line: depth along it and the calibration are weakly determined";
    default: return "unknown warning";
    }
}

void mvg_reconstruct_options_default(mvg_reconstruct_options *o)
{
    if (!o) return;
    o->flags = 0;
    o->calib_auto = 1;
    o->image_size[0] = o->image_size[1] = 0;
    o->principal_point[0] = o->principal_point[1] = 0;
    o->principal_point_set = 0;
    o->run_bundle = 1;
    o->n_final = 3;
    mvg_recon_projective_options_default(&o->proj);
    mvg_recon_search_options_default(&o->search);
    mvg_recon_ebundle_options_default(&o->ebundle);
    o->progress = NULL;
    o->progress_user = NULL;
    o->method = MVG_RECON_METHOD_HARTLEY;
    o->kanatani_report = NULL;
}

mvg_status mvg__recon_arena_check(size_t need, const mvg_arena *ws)
{
    if (need == 0) return MVG_EINVAL;
    return mvg_arena_remaining(ws) < need ? MVG_ENOMEM : MVG_OK;
}

/* RMS of sqrt(dx^2 + dy^2) over the observations of estimated views and
 * points; per view into vr (with cnt, n_views ints) when vr != NULL. */
mvg_real mvg__recon_rms(const mvg_tracks *t, const mvg_real *K, int k_stride, const mvg_real *R,
                        const mvg_real *tr, const mvg_real *X, const unsigned char *vok,
                        const unsigned char *pok, mvg_real *vr, int *cnt)
{
    return mvg__recon_rms_sel(t, NULL, K, k_stride, R, tr, X, vok, pok, vr, cnt);
}

mvg_real mvg__recon_rms_sel(const mvg_tracks *t, const unsigned char *sel, const mvg_real *K,
                            int k_stride, const mvg_real *R, const mvg_real *tr,
                            const mvg_real *X, const unsigned char *vok,
                            const unsigned char *pok, mvg_real *vr, int *cnt)
{
    mvg_real ss = 0;
    int l, i, n = 0;
    if (vr)
        for (l = 0; l < t->n_views; l++) {
            vr[l] = 0;
            cnt[l] = 0;
        }
    for (l = 0; l < t->n_obs; l++) {
        const mvg_obs *ob = &t->obs[l];
        const mvg_real *Rk = R + 9 * (size_t)ob->view, *tk = tr + 3 * (size_t)ob->view;
        const mvg_real *Xj = X + 3 * (size_t)ob->track, *Kk = K + (size_t)k_stride * (size_t)ob->view;
        mvg_real c[3], u, v;
        if ((sel && !sel[l]) || !vok[ob->view] || !pok[ob->track]) continue;
        for (i = 0; i < 3; i++) c[i] = Rk[3 * i] * Xj[0] + Rk[3 * i + 1] * Xj[1] + Rk[3 * i + 2] * Xj[2] + tk[i];
        if (c[2] == 0) continue;
        u = (Kk[0] * c[0] + Kk[1] * c[1] + Kk[2] * c[2]) / c[2] - ob->x;
        v = (Kk[4] * c[1] + Kk[5] * c[2]) / c[2] - ob->y;
        ss += u * u + v * v;
        n++;
        if (vr) {
            vr[ob->view] += u * u + v * v;
            cnt[ob->view]++;
        }
    }
    if (vr)
        for (l = 0; l < t->n_views; l++) vr[l] = cnt[l] ? MVG_M(sqrt)(vr[l] / (mvg_real)cnt[l]) : 0;
    return n ? MVG_M(sqrt)(ss / (mvg_real)n) : 0;
}

/* K, R, t, X and the flags of a (nv views, np points) into the arrays
 * given (distinct from a's) */
static void pl_copy_arrays(const mvg_euclidean *a, int nv, int np, mvg_real K[9], mvg_real *R,
                           mvg_real *t, mvg_real *X, unsigned char *view_ok,
                           unsigned char *point_ok)
{
    memcpy(K, a->K, 9 * sizeof *K);
    memcpy(R, a->R, 9 * (size_t)nv * sizeof *R);
    memcpy(t, a->t, 3 * (size_t)nv * sizeof *t);
    memcpy(X, a->X, 3 * (size_t)np * sizeof *X);
    memcpy(view_ok, a->view_ok, (size_t)nv);
    memcpy(point_ok, a->point_ok, (size_t)np);
}

void mvg__recon_result_out(const mvg_tracks *t, const mvg_euclidean *eu,
                           const mvg_recon_ebundle_report *eb, int ref,
                           mvg_reconstruct_result *res, int *cnt)
{
    mvg__recon_result_out_sel(t, NULL, eu, eb, ref, res, cnt);
}

void mvg__recon_result_out_sel(const mvg_tracks *t, const unsigned char *sel,
                               const mvg_euclidean *eu, const mvg_recon_ebundle_report *eb,
                               int ref, mvg_reconstruct_result *res, int *cnt)
{
    int nv = t->n_views, k, l;
    pl_copy_arrays(eu, nv, t->n_tracks, res->K, res->R, res->t, res->X, res->view_ok,
                   res->point_ok);
    for (k = 0; k < 5; k++) res->K_sd[k] = eb->cov_ok ? eb->k_sd[k] : 0;
    if (res->C)
        for (k = 0; k < nv; k++) {
            const mvg_real *R = eu->R + 9 * k, *tt = eu->t + 3 * k;
            for (l = 0; l < 3; l++)
                res->C[3 * k + l] = eu->view_ok[k] ? -(R[l] * tt[0] + R[3 + l] * tt[1] + R[6 + l] * tt[2]) : 0;
        }
    res->rms = mvg__recon_rms_sel(t, sel, eu->K, 0, eu->R, eu->t, eu->X, eu->view_ok, eu->point_ok, res->view_rms, cnt);
    res->ref_view = ref;
}

/* the same for a Euclidean reconstruction with one K, on the observations
 * of t with sel (NULL: all) */
static mvg_real pl_rms(const mvg_tracks *t, const unsigned char *sel, const mvg_euclidean *e)
{
    return mvg__recon_rms_sel(t, sel, e->K, 0, e->R, e->t, e->X, e->view_ok, e->point_ok, NULL,
                              NULL);
}

/* views with identical images: shared tracks >= 8 and zero displacement */
static int pl_identical(const mvg_tracks *t, const int *tptr, const int *tobs, mvg_real *dmax,
                        int *ia, int *ib)
{
    int nv = t->n_views, j, k, l, a, b;
    mvg_real scale = 0;
    for (k = 0; k < nv * nv; k++) dmax[k] = -1;
    for (k = 0; k < t->n_obs; k++) {
        mvg_real m = MVG_M(fabs)(t->obs[k].x) + MVG_M(fabs)(t->obs[k].y);
        if (m > scale) scale = m;
    }
    for (j = 0; j < t->n_tracks; j++)
        for (k = tptr[j]; k < tptr[j + 1]; k++)
            for (l = k + 1; l < tptr[j + 1]; l++) {
                const mvg_obs *p = &t->obs[tobs[k]], *q = &t->obs[tobs[l]];
                mvg_real d = MVG_M(fabs)(p->x - q->x) + MVG_M(fabs)(p->y - q->y);
                int idx = p->view < q->view ? p->view * nv + q->view : q->view * nv + p->view;
                if (d > dmax[idx]) dmax[idx] = d;
            }
    for (a = 0; a < nv; a++)
        for (b = a + 1; b < nv; b++)
            if (dmax[a * nv + b] >= 0 && dmax[a * nv + b] <= MVG_R(1e3) * MVG_EPS * scale) {
                *ia = a;
                *ib = b;
                return 1;
            }
    return 0;
}

/* rotate/translate the scene so view `ref` has R = I, t = 0 */
static void pl_reframe(mvg_euclidean *e, int ref)
{
    mvg_real R0[9], t0[3], RT[9];
    int i, j, k;
    for (k = 0; k < 9; k++) R0[k] = e->R[9 * ref + k];
    for (k = 0; k < 3; k++) t0[k] = e->t[3 * ref + k];
    mvg_transpose3(R0, RT);
    for (j = 0; j < e->n_points; j++) {
        mvg_real y[3];
        if (!e->point_ok[j]) continue;
        mvg_mul3v(R0, e->X + 3 * j, y);
        for (k = 0; k < 3; k++) e->X[3 * j + k] = y[k] + t0[k];
    }
    for (i = 0; i < e->n_views; i++) {
        mvg_real Rn[9], y[3];
        if (!e->view_ok[i]) continue;
        mvg_mul3(e->R + 9 * i, RT, Rn);
        mvg_mul3v(Rn, t0, y);
        for (k = 0; k < 9; k++) e->R[9 * i + k] = Rn[k];
        for (k = 0; k < 3; k++) e->t[3 * i + k] -= y[k];
    }
    for (k = 0; k < 9; k++) e->R[9 * ref + k] = (k % 4 == 0) ? 1 : 0;
    for (k = 0; k < 3; k++) e->t[3 * ref + k] = 0;
}

/* rotation axis w (unit) and angle of R_i R_ref^T (RT = R_ref^T); 0 for
 * the reference, a view not estimated, or an angle under 2 degrees */
static mvg_real pl_rel_axis(const mvg_euclidean *e, const mvg_real RT[9], int ref, int i,
                            mvg_real w[3])
{
    mvg_real Rr[9], ang;
    int k;
    if (i == ref || !e->view_ok[i]) return 0;
    mvg_mul3(e->R + 9 * i, RT, Rr);
    if (mvg_rot_rodrigues_from(Rr, w) != MVG_OK) return 0;
    ang = mvg_norm3(w);
    if (ang < MVG_R(2.0) * MVG_PI / 180) return 0;
    for (k = 0; k < 3; k++) w[k] /= ang;
    return ang;
}

/* common rotation axis (§11.3): axes of R_i R_ref^T with angle > 2 deg */
static void pl_axis(const mvg_euclidean *e, int ref, mvg_real axis[3], mvg_real *spread, int *n)
{
    mvg_real sum[3] = {0, 0, 0}, RT[9], first[3] = {0, 0, 0}, nn;
    int i, k, m = 0;
    mvg_transpose3(e->R + 9 * ref, RT);
    *spread = 0;
    for (k = 0; k < 3; k++) axis[k] = 0;
    for (i = 0; i < e->n_views; i++) {
        mvg_real w[3];
        if (pl_rel_axis(e, RT, ref, i, w) == 0) continue;
        if (m == 0)
            for (k = 0; k < 3; k++) first[k] = w[k];
        if (mvg_dot3(w, first) < 0)
            for (k = 0; k < 3; k++) w[k] = -w[k];
        for (k = 0; k < 3; k++) sum[k] += w[k];
        m++;
    }
    *n = m;
    nn = mvg_norm3(sum);
    if (m == 0 || !(nn > 0)) return;
    for (k = 0; k < 3; k++) axis[k] = sum[k] / nn;
    for (i = 0; i < e->n_views; i++) {
        mvg_real w[3], c;
        if (pl_rel_axis(e, RT, ref, i, w) == 0) continue;
        c = MVG_M(fabs)(mvg_dot3(w, axis));
        if (c > 1) c = 1;
        /* acos(c) as atan2(sqrt(1 - c^2), c): the same angle, and atan2 is
         * linked anyway (mvg_rot_rodrigues_from), acos would add ~0.9 KB of
         * libm to a firmware */
        c = mvg_atan2(MVG_M(sqrt)((1 - c) * (1 + c)), c) * 180 / MVG_PI;
        if (c > *spread) *spread = c;
    }
}

static int pl_stage(const mvg_reconstruct_options *o, mvg_reconstruct_report *r, int s)
{
    r->stage = s;
    return o->progress ? o->progress(o->progress_user, s) : 0;
}

/* Stages 2-5 run in normalized image coordinates, x' = N x with N the
 * similarity taking the observations' centroid to 0 and their mean
 * distance to sqrt 2 (Hartley's normalization), in the frame change
 * P' = N P diag(N^-1, 1), X' = diag(N, 1) X that keeps the reference
 * camera (I | 0).  Then K' = N K: the §8 system and the §7 LM see a K of
 * order 1 instead of pixel units (cond(K R K^-1) ~ cond(K)^2, beyond float
 * precision at 1000 px), and a K found there is K = N^-1 K'.  Ni = N^-1. */
void mvg__recon_normalize(const mvg_tracks *t, mvg_projective *pr, mvg_real Ni[9])
{
    mvg__recon_normalize_sel(t, NULL, pr, Ni);
}

void mvg__recon_normalize_sel(const mvg_tracks *t, const unsigned char *sel, mvg_projective *pr,
                              mvg_real Ni[9])
{
    mvg_real cx = 0, cy = 0, d = 0, sc = 1, N[9];
    int k, n = 0;
    for (k = 0; k < t->n_obs; k++) {
        if (sel && !sel[k]) continue;
        cx += t->obs[k].x;
        cy += t->obs[k].y;
        n++;
    }
    if (n > 0) {
        cx /= (mvg_real)n;
        cy /= (mvg_real)n;
        for (k = 0; k < t->n_obs; k++)
            if (!sel || sel[k])
                d += MVG_M(sqrt)((t->obs[k].x - cx) * (t->obs[k].x - cx) + (t->obs[k].y - cy) * (t->obs[k].y - cy));
        d /= (mvg_real)n;
    }
    if (d > 0) sc = MVG_M(sqrt)(MVG_R(2.0)) / d;
    for (k = 0; k < 9; k++) N[k] = Ni[k] = 0;
    N[0] = N[4] = sc;
    N[2] = -sc * cx;
    N[5] = -sc * cy;
    N[8] = 1;
    Ni[0] = Ni[4] = 1 / sc;
    Ni[2] = cx;
    Ni[5] = cy;
    Ni[8] = 1;
    mvg__recon_proj_similarity(pr, N, Ni);
}

/* The image similarity N (inverse Ni) applied to a projective
 * reconstruction in place: P' = N P diag(N^-1, 1) = (N A N^-1 | N p),
 * X' = diag(N, 1) X, each camera and point scaled to unit norm; the
 * reference camera stays (I | 0); views and points not ok are left alone. */
void mvg__recon_proj_similarity(mvg_projective *pr, const mvg_real N[9], const mvg_real Ni[9])
{
    mvg_real A[9], B[9];
    int k, i, j;
    for (i = 0; i < pr->n_views; i++) {
        mvg_real *P = pr->P + 12 * i, p[3], nn = 0;
        if (!MVG__VIEW_OK(pr, i)) continue;
        if (i == pr->ref_view) continue;          /* (I | 0) stays (I | 0) */
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++) A[3 * j + k] = P[4 * j + k];
            p[j] = P[4 * j + 3];
        }
        mvg_mul3(N, A, B);
        mvg_mul3(B, Ni, A);
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++) P[4 * j + k] = A[3 * j + k];
            P[4 * j + 3] = N[3 * j] * p[0] + N[3 * j + 1] * p[1] + N[3 * j + 2] * p[2];
        }
        for (k = 0; k < 12; k++) nn += P[k] * P[k];
        nn = MVG_M(sqrt)(nn);
        if (nn > 0)
            for (k = 0; k < 12; k++) P[k] /= nn;
    }
    for (j = 0; j < pr->n_points; j++) {
        mvg_real *X = pr->X + 4 * j, y[3], nn = 0;
        if (!MVG__POINT_OK(pr, j)) continue;
        for (k = 0; k < 3; k++) y[k] = N[3 * k] * X[0] + N[3 * k + 1] * X[1] + N[3 * k + 2] * X[2];
        for (k = 0; k < 3; k++) X[k] = y[k];
        for (k = 0; k < 4; k++) nn += X[k] * X[k];
        nn = MVG_M(sqrt)(nn);
        if (nn > 0)
            for (k = 0; k < 4; k++) X[k] /= nn;
    }
}

/* K = N^-1 K' (the normalized K back to pixels), K33 = 1 */
void mvg__recon_denormalize_k(const mvg_real Ni[9], mvg_real K[9])
{
    mvg_real T[9];
    int k;
    mvg_mul3(Ni, K, T);
    for (k = 0; k < 9; k++) K[k] = T[k] / T[8];
    K[3] = K[6] = K[7] = 0;
}

/* The stages below are called one after another by
 * mvg_reconstruct_uncalibrated; kept out of line so that their frames do
 * not add up in its own (inlined, the nine made one frame of 5,960 bytes on
 * Cortex-M7 instead of 3,912 + the deepest stage's). */
#if defined(__GNUC__)
#define PL_STAGE_FN static __attribute__((noinline)) mvg_status
#else
#define PL_STAGE_FN static mvg_status
#endif

/* ------------------------------------------------ the route, stage by stage
 *
 * mvg_reconstruct_uncalibrated calls the stage functions below, run
 * in order over one state; each returns MVG_OK to go on, or the status
 * the run ends with (the report says where). */

#define PL_NCAND (2 * MVG_RECON_SEARCH_KEEP)

/* Stages 3-6's tables, in the arena above the inliers' list (allocated
 * when stage 1 has returned, pl_alloc_post, so not under stage 1's peak;
 * on a thread's stack they were ~4 KB of the deepest call chain): the
 * pool of refined candidates (K, plane, cost of eq. (5), their order),
 * pl_finals' table of every bundled result (for the ambiguity) and the
 * candidates it used.  pl_search's report of one sign's search is not
 * here: pl_search takes it from the arena while it runs (the bundles'
 * peak never sees it). */
typedef struct pl_pool {
    mvg_real cK[PL_NCAND][9], cv[PL_NCAND][3], cc[PL_NCAND];
    int ord[PL_NCAND];
    mvg_real aK[PL_NCAND][9], acost[PL_NCAND], arms[PL_NCAND];
    int abehind[PL_NCAND], aimpl[PL_NCAND], used[PL_NCAND];
} pl_pool;

/* What the input checks and stage 1 write of the run's report, while the
 * report itself is not yet there: the report (3,216 bytes on Cortex-M7)
 * is allocated in the arena when stage 1 has returned (pl_alloc_post), so
 * no frame holds it - it was a local of mvg_reconstruct_uncalibrated, on
 * every stage's call chain, because rep may be NULL.  The arena's plan
 * has it beside stages 5-6, below stage 1's peak now that pl_select holds
 * only a part of it (pl_held; M7 small-RAM 15 x 50: query unchanged, the
 * stack's static worst case 12,376 -> 9,344).  pl_report_head makes a
 * report of the head. */
typedef struct pl_head {
    int stage;
    unsigned warnings;
    mvg_tracks_info tracks;
    int short_view, identical[2];
    mvg_recon_projective_report proj;
} pl_head;

/* What a ladder model's run (pl_search, pl_finals, pl_continue,
 * pl_settle, pl_stage) writes of the report: the part of the answer's
 * report pl_select holds to restore it (1,384 bytes on Cortex-M7 instead
 * of a copy of the whole report, 3,216: with the report in the arena, on
 * top of the plan's largest region, stages 5-6 in the ladder). */
typedef struct pl_held {
    int stage;
    unsigned warnings;
    mvg_recon_search_report search;
    int search_sign, n_final_tried;
    mvg_recon_ebundle_report ebundle;
    mvg_real p2e_cost, rms_stage5, rms_stage6;
    int ambiguous;
    mvg_real best_cost;
    int n_alt;
    mvg_real alt_K[MVG_RECON_ALT_MAX][9], alt_cost[MVG_RECON_ALT_MAX], alt_rms[MVG_RECON_ALT_MAX];
    int alt_behind[MVG_RECON_ALT_MAX], alt_implausible[MVG_RECON_ALT_MAX];
} pl_held;

/* The fields of pl_held and where each is in the report: one table for
 * both directions (pl_hold, pl_unhold), each field copied as its bytes
 * (memcpy; a copy moves no value).  Table-driven: the two expansions of a
 * field-by-field copy were 472 bytes of Cortex-M7 code. */
#define PL_HF(f) {offsetof(pl_held, f), offsetof(mvg_reconstruct_report, f), sizeof(((pl_held *)0)->f)}
static const struct pl_hfield {
    unsigned short h, r, n;
} pl_hfields[] = {
    PL_HF(stage), PL_HF(warnings), PL_HF(search), PL_HF(search_sign), PL_HF(n_final_tried),
    PL_HF(ebundle), PL_HF(p2e_cost), PL_HF(rms_stage5), PL_HF(rms_stage6), PL_HF(ambiguous),
    PL_HF(best_cost), PL_HF(n_alt), PL_HF(alt_K), PL_HF(alt_cost), PL_HF(alt_rms),
    PL_HF(alt_behind), PL_HF(alt_implausible)};
#undef PL_HF

/* the offsets fit the table's unsigned short */
typedef char pl_hfields_fit[sizeof(mvg_reconstruct_report) <= 65535 ? 1 : -1];

/* the held fields from src to dst: a report into a pl_held (to_r 0), or a
 * pl_held into a report (to_r 1) */
static void pl_held_copy(unsigned char *dst, const unsigned char *src, int to_r)
{
    size_t k;
    for (k = 0; k < sizeof pl_hfields / sizeof pl_hfields[0]; k++)
        memcpy(dst + (to_r ? pl_hfields[k].r : pl_hfields[k].h),
               src + (to_r ? pl_hfields[k].h : pl_hfields[k].r), pl_hfields[k].n);
}

static void pl_hold(pl_held *h, const mvg_reconstruct_report *r)
{
    pl_held_copy((unsigned char *)h, (const unsigned char *)r, 0);
}

static void pl_unhold(mvg_reconstruct_report *r, const pl_held *h)
{
    pl_held_copy((unsigned char *)r, (const unsigned char *)h, 1);
}

typedef struct pl_state {
    const mvg_tracks *t;          /* the input                              */
    const mvg_reconstruct_options *o;
    pl_head h;                    /* stages 0-1's part of the report        */
    mvg_reconstruct_report *rfull;/* [1] the report's block (pl_alloc_post) */
    mvg_reconstruct_report *r;    /* the run's report from stage 1's end on
                                     (rfull, filled from h; NULL before)    */
    mvg_projective pr;            /* stage 1 (normalized after it)          */
    mvg_euclidean eu;             /* a candidate's upgrade and bundle       */
    mvg_euclidean eb;             /* the best so far, then the result       */
    mvg_real Ni[9];               /* the normalization's inverse            */
    pl_pool *pool;                /* stages 3-6 (arena, after stage 1)      */
    int nc;                       /* candidates in the pool                 */
    mvg_real v[3];                /* the winner's plane                     */
    int flags;                    /* the calibration model being run        */
    mvg_real pp[2];               /* the principal point FIXED_PP holds     */
    int *vc;                      /* [2 n_views] counts                      */
    /* [n_obs] robust verdicts (NULL: none): the observations stages 2-6
     * see are those of t with inl[k], read in t itself (the *_sel readers,
     * recon_internal.h; no filtered copy of them) */
    unsigned char *inl;
    int *icnt;                    /* [n_tracks] scratch of the re-admission
                                     (pl_readmit's, in the arena while it runs) */
    int ref;                      /* the result's reference view            */
    mvg_arena *ws;
} pl_state;

/* R, t and X of a Euclidean model (nv views, np points) from ws, into e's
 * (e NULL: the plan's sizing only); 1 when all three were had */
static int pl_alloc_rtx(mvg_arena *ws, int nv, int np, mvg_euclidean *e)
{
    mvg_real *R = mvg_arena_reals(ws, 9 * (size_t)nv), *t = mvg_arena_reals(ws, 3 * (size_t)nv);
    mvg_real *X = mvg_arena_reals(ws, 3 * (size_t)np);
    if (e) {
        e->R = R;
        e->t = t;
        e->X = X;
    }
    return R && t && X;
}

/* Stages 3-6's tables (pl_pool) and the Euclidean models (eu, eb).
 * Allocated when stage 1 has returned
 * (pl_projective), at the top of the state, where stage 1's scratch was:
 * stage 1 never sees them, so they do not sit under its peak.  Kept to the
 * end of the run.  (Until issue 22's session 9 the inliers' list, a
 * filtered copy of n_obs + 1 mvg_obs, was here too: 18,024 bytes at
 * 15 x 50 in double, the largest block of the state; stages 2-6 now read
 * the input with the verdicts inl.  The re-admission's counts were here
 * too until session 10: pl_readmit takes them, after the ladder's copy
 * is given back, so they are not under stage 6's bundle in the ladder,
 * the plan's largest region.) */
static mvg_status pl_alloc_post(pl_state *s)
{
    mvg_arena *ws = s->ws;
    int nv = s->t->n_views, np = s->t->n_tracks;
    if (!(s->rfull = (mvg_reconstruct_report *)mvg_arena_alloc(ws, sizeof(mvg_reconstruct_report))))
        return MVG_ENOMEM;
    int ok;
    s->pool = (pl_pool *)mvg_arena_alloc(ws, sizeof(pl_pool));
    /* the Euclidean candidate and the best so far (stages 5-6) */
    ok = pl_alloc_rtx(ws, nv, np, &s->eu);
    s->eb = s->eu;
    ok &= pl_alloc_rtx(ws, nv, np, &s->eb);
    s->eb.view_ok = (unsigned char *)mvg_arena_alloc(ws, (size_t)nv + (size_t)np);
    s->eb.point_ok = s->eb.view_ok ? s->eb.view_ok + nv : NULL;
    return s->pool && ok && s->eb.view_ok ? MVG_OK : MVG_ENOMEM;
}

/* pl_search's need: one sign's report, then the search above it */
static mvg_status pl_need_search(mvg_arena *ws, int nv, int np)
{
    size_t mark = mvg_arena_mark(ws);
    mvg_status st;
    if (!mvg_arena_alloc(ws, sizeof(mvg_recon_search_report))) return MVG_ENOMEM;
    st = mvg_arena_need(ws, mvg_recon_search_workspace(nv, np));
    mvg_arena_reset(ws, mark);
    return st;
}

/* The allocation plan of mvg_reconstruct_uncalibrated (and of its size
 * query, on a measuring arena): the state's arrays (released by the
 * caller's mark), then room for the larger of stage 1 with the input
 * checks, and the run's report, the re-admission's counts and stages
 * 3-6's tables (pl_alloc_post) with the largest of the stages after stage
 * 1, which run one after another above it.  Every block is a multiple of
 * MVG_ALIGN, so the sums do not depend on the order.  (The report before
 * stage 1 has returned is the state's head, pl_head.) */
static mvg_status pl_alloc(pl_state *s)
{
    mvg_arena *ws = s->ws;
    const mvg_reconstruct_options *o = s->o;
    int nv = s->t->n_views, np = s->t->n_tracks, no = s->t->n_obs;
    size_t mark, post;
    mvg_status st;
    s->pr.n_views = s->eu.n_views = nv;
    s->pr.n_points = s->eu.n_points = np;
    s->pr.P = mvg_arena_reals(ws, 12 * (size_t)nv);
    s->pr.X = mvg_arena_reals(ws, 4 * (size_t)np);
    s->pr.view_ok = (unsigned char *)mvg_arena_alloc(ws, 2 * (size_t)nv);
    s->pr.point_ok = (unsigned char *)mvg_arena_alloc(ws, 2 * (size_t)np);
    s->vc = mvg_arena_ints(ws, 2 * (size_t)nv);
    if (s->o->proj.robust) s->inl = (unsigned char *)mvg_arena_alloc(ws, (size_t)s->t->n_obs + 1);
    if (!s->pr.P || !s->pr.X || !s->pr.view_ok || !s->pr.point_ok || !s->vc ||
        (s->o->proj.robust && !s->inl))
        return MVG_ENOMEM;
    s->eu.view_ok = s->pr.view_ok + nv;
    s->eu.point_ok = s->pr.point_ok + np;
    mark = mvg_arena_mark(ws);
    /* stage 1 (a query of 0, invalid options, fails the plan with
     * MVG_EINVAL) and the input checks run before the inliers' list
     * exists; the input checks: an nv x nv table and the by-track index */
    if ((st = mvg_arena_need(ws, mvg_recon_projective_workspace(s->t, &o->proj))) != MVG_OK)
        return st;
    if (!mvg_arena_reals(ws, mvg_size_mul((size_t)nv, (size_t)nv)) ||
        !mvg_arena_ints(ws, (size_t)np + 1) || !mvg_arena_ints(ws, (size_t)no))
        return MVG_ENOMEM;
    mvg_arena_reset(ws, mark);
    /* after stage 1, where its scratch was: the inliers' list (kept to
     * the end), then stages 2-6 and what follows them */
    if ((st = pl_alloc_post(s)) != MVG_OK) return st;
    post = mvg_arena_mark(ws);
    /* the calibration ladder's copy of the accepted model and its report (pl_select),
     * under the stages that run again above it (an upper bound for the
     * stages that run before it) */
    if (!pl_alloc_rtx(ws, nv, np, NULL) || !mvg_arena_alloc(ws, (size_t)nv + (size_t)np) ||
        !mvg_arena_alloc(ws, sizeof(pl_held)))
        return MVG_ENOMEM;
    /* the stages */
    if ((st = mvg_arena_need(ws, mvg_recon_quasi_affine_workspace(nv, np, no))) != MVG_OK ||
        (st = pl_need_search(ws, nv, np)) != MVG_OK ||
        (st = mvg_arena_need(ws, o->proj.robust
                                     ? mvg__recon_euclidean_ba_inplace_workspace(s->t, &o->ebundle)
                                     : mvg_recon_euclidean_ba_workspace(s->t, &o->ebundle))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_tracks_validate_workspace(nv, np, no))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_size_add(mvg_recon_upgrade_workspace(),
                                              mvg_recon_k_from_plane_workspace(nv)))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg__recon_centre_line_workspace())) != MVG_OK ||
        (o->proj.robust && (st = mvg_arena_need(ws, mvg__recon_readmit_workspace(no))) != MVG_OK))
        return st;
    /* the re-triangulation: 3 reals a point, the by-track index (np + 1
     * and no ints), its own scratch (above the copy too) */
    if (!mvg_arena_reals(ws, mvg_size_mul(3, (size_t)np)) ||
        !mvg_arena_ints(ws, (size_t)np + 1) || !mvg_arena_ints(ws, (size_t)no))
        return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg__recon_retri_workspace(nv))) != MVG_OK) return st;
    /* robust: the re-admission (pl_readmit, after the ladder has given its
     * copy back): its counts, then its own scratch and its bundles */
    mvg_arena_reset(ws, post);
    if (o->proj.robust) {
        if (!mvg_arena_ints(ws, (size_t)np + 1)) return MVG_ENOMEM;
        if ((st = mvg_arena_need(ws, mvg__recon_readmit_workspace(no))) != MVG_OK ||
            (st = mvg_arena_need(ws, mvg__recon_euclidean_ba_inplace_workspace(s->t, &o->ebundle))) !=
                MVG_OK)
            return st;
    }
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

/* out of line (GCC): with link-time optimisation its 856-byte M7 frame
 * (the size query, run by the entry's arena check) was merged into the
 * entry's, on the pipeline's deepest stack chain (docs/bench/embedded.md
 * "LTO, session 11") */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
size_t mvg_reconstruct_uncalibrated_workspace(const mvg_tracks *t, const mvg_reconstruct_options *o)
{
    mvg_reconstruct_options od;
    mvg_arena m;
    pl_state s;
    mvg_status st;
    if (!t || t->n_views < 1 || t->n_tracks < 0 || t->n_obs < 0 || (t->n_obs && !t->obs))
        return MVG_WS_INVALID;
    if (!o) {
        mvg_reconstruct_options_default(&od);
        o = &od;
    }
    if (o->method != MVG_RECON_METHOD_HARTLEY) return MVG_WS_INVALID;   /* mvg_reconstruct */
    if (mvg__recon_options_check(o) != MVG_OK) return MVG_WS_INVALID;  /* every stage's options */
    memset(&s, 0, sizeof s);
    s.t = t;
    s.o = o;
    mvg_arena_init_measure(&m);
    s.ws = &m;
    /* the input's validation runs first and gives its scratch back */
    st = mvg_arena_need(&m, mvg_tracks_validate_workspace(t->n_views, t->n_tracks, t->n_obs));
    if (st == MVG_OK) st = pl_alloc(&s);
    return mvg_arena_query(&m, st);
}

/* d = the report of a run that has got as far as head h: h's fields, the
 * rest as at the start (0; cheiral.chosen -1) */
static void pl_report_head(const pl_head *h, mvg_reconstruct_report *d)
{
    memset(d, 0, sizeof *d);
    d->stage = h->stage;
    d->warnings = h->warnings;
    d->tracks = h->tracks;
    d->short_view = h->short_view;
    d->identical[0] = h->identical[0];
    d->identical[1] = h->identical[1];
    d->proj = h->proj;
    d->cheiral.chosen = -1;
}

/* input checks: views with fewer than 6 tracks, identical views, fewer
 * than 3 usable views */
PL_STAGE_FN pl_checks(pl_state *s)
{
    const mvg_tracks *t = s->t;
    int nv = t->n_views, np = t->n_tracks, k, usable = 0, *tptr, *tobs;
    size_t mi = mvg_arena_mark(s->ws);
    mvg_real *dmax;
    mvg_tracks_counts(t, s->vc, NULL);
    for (k = 0; k < nv; k++)
        if (s->vc[k] < 6) {
            s->h.warnings |= MVG_RECON_W_SHORT_VIEW;
            if (s->h.short_view < 0) s->h.short_view = k;
        }
    dmax = mvg_arena_reals(s->ws, (size_t)nv * (size_t)nv);
    tptr = mvg_arena_ints(s->ws, (size_t)np + 1);
    tobs = mvg_arena_ints(s->ws, (size_t)t->n_obs);
    if (!dmax || !tptr || !tobs) return MVG_ENOMEM;
    mvg__recon_by_track(t, tptr, tobs);
    if (pl_identical(t, tptr, tobs, dmax, &s->h.identical[0], &s->h.identical[1]))
        s->h.warnings |= MVG_RECON_W_IDENTICAL;
    mvg_arena_reset(s->ws, mi);
    for (k = 0; k < nv; k++) usable += s->vc[k] >= 6;
    if (s->h.warnings & MVG_RECON_W_IDENTICAL) usable--;
    if (usable < 3) {
        s->h.warnings |= MVG_RECON_W_FEW_VIEWS;
        return MVG_EDEGENERATE;
    }
    return MVG_OK;
}

/* stage 1 (§6; robust: the verdicts, the later stages on the inliers),
 * then the normalization of stages 2-5 */
PL_STAGE_FN pl_projective(pl_state *s)
{
    pl_head *h = &s->h;
    mvg_reconstruct_report *r;
    mvg_status st;
    h->stage = 1;                                  /* (pl_stage on the head) */
    if (s->o->progress && s->o->progress(s->o->progress_user, 1)) return MVG_ECALLBACK;
    st = mvg_recon_projective(s->t, &s->o->proj, &s->pr, s->inl, &h->proj, s->ws);
    if (st == MVG_OK) st = pl_alloc_post(s);
    if (h->proj.degeneracy & MVG_RECON_DEGEN_NO_PARALLAX) h->warnings |= MVG_RECON_W_NO_PARALLAX;
    if (h->proj.degeneracy & MVG_RECON_DEGEN_PLANAR) h->warnings |= MVG_RECON_W_PLANAR;
    if (st != MVG_OK) return st;
    /* from here on the whole report, in the arena */
    r = s->r = s->rfull;
    pl_report_head(h, r);
    if (r->proj.n_views_ok < s->t->n_views) r->warnings |= MVG_RECON_W_VIEW_LEFT_OUT;
    if (r->proj.n_views_few_inliers > 0) r->warnings |= MVG_RECON_W_FEW_INLIERS;
    r->noise_px = r->proj.noise_px;
    r->threshold_px = r->proj.threshold_px;
    /* robust: stages 2-6 on the inliers only (Hartley's stages assume
     * every observation true), read in the input with the verdicts s->inl */
    if (r->proj.n_views_ok < 3) {
        r->warnings |= MVG_RECON_W_FEW_VIEWS;
        return MVG_EDEGENERATE;
    }
    if (r->proj.ba_status == MVG_ENOCONV) r->warnings |= MVG_RECON_W_NO_CONV;
    mvg__recon_normalize_sel(s->t, s->inl, &s->pr, s->Ni);
    return MVG_OK;
}

/* stage 2 (§9): the cheiral LPs */
PL_STAGE_FN pl_quasi_affine(pl_state *s)
{
    mvg_real v0[3];
    mvg_status st;
    if (pl_stage(s->o, s->r, 2)) return MVG_ECALLBACK;
    st = mvg__recon_quasi_affine_sel(s->t, s->inl, &s->pr, v0, &s->r->cheiral, s->ws);
    if (st != MVG_OK) return st;
    if (s->r->cheiral.n_sign_conflicts > 0) s->r->warnings |= MVG_RECON_W_SIGN_CONFLICT;
    return MVG_OK;
}

/* stages 3, 4, 5 (§8-§10.3): the search of both regions when both LPs are
 * feasible (§9: "at least one of these problems has a solution, maybe
 * both": the true plane is in one of the two), the refined candidates of
 * both pooled in the order of eq. (5) */
PL_STAGE_FN pl_search(pl_state *s)
{
    mvg_reconstruct_report *r = s->r;
    mvg_recon_search_options so;
    mvg_recon_search_report *sr;
    mvg_real Kc[9], vcand[3];
    int sg, found = 0, j, k;
    size_t mark = mvg_arena_mark(s->ws);
    if (pl_stage(s->o, r, 3)) return MVG_ECALLBACK;
    /* one sign's report: in the arena while the search runs (the stages'
     * plan, pl_alloc), not under the later stages' bundles */
    sr = (mvg_recon_search_report *)mvg_arena_alloc(s->ws, sizeof *sr);
    if (!sr) return MVG_ENOMEM;
    so = s->o->search;
    so.p2e.flags = s->flags & (MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS);
    s->nc = 0;
    for (sg = 0; sg < 2; sg++) {
        mvg_status s2;
        if (!r->cheiral.feasible[sg]) continue;
        s2 = mvg_recon_search(s->t, &s->pr, r->cheiral.v[sg], &so, Kc, vcand, sr, s->ws);
        if (s2 == MVG_ENOMEM) {
            mvg_arena_reset(s->ws, mark);
            return s2;
        }
        if (s2 == MVG_OK && (!found || sr->best_cost < r->search.best_cost)) {
            r->search = *sr;
            r->search_sign = sg;
            found = 1;
        } else if (!found) {
            r->search = *sr;             /* what was tried, for the report */
            r->search_sign = sg;
        }
        if (s2 == MVG_OK)
            for (j = 0; j < sr->n_kept && s->nc < PL_NCAND; j++, s->nc++) {
                for (k = 0; k < 9; k++) s->pool->cK[s->nc][k] = sr->kept_K[j][k];
                for (k = 0; k < 3; k++) s->pool->cv[s->nc][k] = sr->kept_v[j][k];
                s->pool->cc[s->nc] = sr->kept_cost[j];
            }
    }
    mvg_arena_reset(s->ws, mark);
    if (!found) return MVG_ENOTPD;
    for (j = 0; j < r->search.n_kept; j++) mvg__recon_denormalize_k(s->Ni, r->search.kept_K[j]);
    /* the pool in order of eq. (5) (insertion sort of indices, at most 16) */
    for (j = 0; j < s->nc; j++) {
        int i2 = j;
        while (i2 > 0 && s->pool->cc[s->pool->ord[i2 - 1]] > s->pool->cc[j]) {
            s->pool->ord[i2] = s->pool->ord[i2 - 1];
            i2--;
        }
        s->pool->ord[i2] = j;
    }
    return MVG_OK;
}

/* Delta_2 of candidate eu: the stage-5 cameras with re-triangulated points */
static mvg_real pl_delta2(pl_state *s)
{
    size_t m5 = mvg_arena_mark(s->ws);
    mvg_euclidean e5 = s->eu;
    int np = s->t->n_tracks, *tptr, *tobs;
    mvg_real rms5;
    e5.X = mvg_arena_reals(s->ws, 3 * (size_t)np);
    tptr = mvg_arena_ints(s->ws, (size_t)np + 1);
    tobs = mvg_arena_ints(s->ws, (size_t)s->t->n_obs);
    if (tptr && tobs)     /* the observations with the verdicts, by track */
        mvg__recon_csr_sel(s->t->n_tracks, s->t->n_obs, s->t->obs, 0, s->inl, tptr, tobs);
    if (!e5.X || !tptr || !tobs || mvg__recon_retriangulate(s->t, tptr, tobs, &s->eu, e5.X, s->ws) != MVG_OK)
        e5.X = s->eu.X;
    rms5 = pl_rms(s->t, s->inl, &e5);
    mvg_arena_reset(s->ws, m5);
    return rms5;
}

/* d = a (same sizes) */
/* 1 when calibration a is another K than b: some entry differs by more
 * than 1% of b's k_v (recon.h: the alternatives' rule) */
static int pl_k_differs(const mvg_real a[9], const mvg_real b[9])
{
    mvg_real d = 0;
    int j;
    for (j = 0; j < 9; j++)
        if (MVG_M(fabs)(a[j] - b[j]) > d) d = MVG_M(fabs)(a[j] - b[j]);
    return d > MVG_R(0.01) * b[4];
}

/* stage 6's options for the model being run: the caller's, with the
 * model's flags and the principal point a FIXED_PP model holds */
static void pl_eb_options(const pl_state *s, mvg_recon_ebundle_options *eo)
{
    *eo = s->o->ebundle;
    eo->flags = s->flags;
    eo->pp[0] = s->pp[0];
    eo->pp[1] = s->pp[1];
}

/* the sum of squares a stage-6 bundle ended at, rms^2 n (the cost the
 * alternatives and the ambiguity compare) */
static mvg_real pl_eb_cost(const mvg_recon_ebundle_report *er)
{
    return er->rms_after * er->rms_after * (mvg_real)er->n_obs_used;
}

/* the ladder's figures f of the K a stage-6 bundle (report er) ended at
 * under the model being run, judged in frame box (recon_select.c) */
static void pl_figures(const pl_state *s, const mvg_recon_ebundle_report *er, const mvg_real K[9],
                       const mvg_real box[4], mvg_recon_calib_figures *f)
{
    mvg__recon_calib_fill(er, K, s->flags, s->o->ebundle.covariance, f);
    mvg__recon_calib_plausible(box, f);
}

/* the MVG_RECON_IMPL_* bits of the K a stage-6 bundle (report er) ended
 * at, by the ladder's rule (recon_select.c) in the frame it judges in:
 * an alternative calibration is judged as the ladder's references are */
static int pl_implausible(const pl_state *s, const mvg_recon_ebundle_report *er, const mvg_real K[9])
{
    mvg_recon_calib_figures f;
    mvg_real box[4];
    mvg__recon_calib_frame(s->t, s->o->image_size, box);
    memset(&f, 0, sizeof f);
    pl_figures(s, er, K, box, &f);
    return f.implausible;
}

static void pl_copy_eu(mvg_euclidean *d, const mvg_euclidean *a)
{
    pl_copy_arrays(a, a->n_views, a->n_points, d->K, d->R, d->t, d->X, d->view_ok, d->point_ok);
}

/* the candidate in eu becomes the best (eb) */
static void pl_keep(pl_state *s)
{
    pl_copy_eu(&s->eb, &s->eu);
}

/* stage 6's bundle of eu on the observations stages 2-6 see.  Robust:
 * on the input with the verdicts (mvg__recon_euclidean_ba_sel: no copy
 * of the observations in the arena, the same bundle as on the filtered
 * list, bit for bit); else on a copy. */
static mvg_status pl_bundle(pl_state *s, const mvg_recon_ebundle_options *eo, mvg_euclidean *eu,
                            mvg_recon_ebundle_report *er)
{
    if (!s->inl) return mvg_recon_euclidean_ba(s->t, eo, eu, er, s->ws);
    return mvg__recon_euclidean_ba_sel(s->t, s->inl, eo, eu, er, s->ws);
}

/* the report's alternative a: calibration K, cost, reprojection error,
 * points behind, implausibility bits */
static void pl_alt_set(mvg_reconstruct_report *r, int a, const mvg_real K[9], mvg_real cost,
                       mvg_real rms, int behind, int impl)
{
    memcpy(r->alt_K[a], K, sizeof r->alt_K[a]);
    r->alt_cost[a] = cost;
    r->alt_rms[a] = rms;
    r->alt_behind[a] = behind;
    r->alt_implausible[a] = impl;
}

/* alternative b of the report becomes its alternative a (a != b) */
static void pl_alt_move(mvg_reconstruct_report *r, int a, int b)
{
    pl_alt_set(r, a, r->alt_K[b], r->alt_cost[b], r->alt_rms[b], r->alt_behind[b],
               r->alt_implausible[b]);
}

/* stage 5's result -> Euclidean, stage 6 (§5), for the n_final distinct
 * candidates (by K) of the pool; the fewest observations behind their
 * camera win, then the lowest reprojection error */
PL_STAGE_FN pl_finals(pl_state *s)
{
    const mvg_reconstruct_options *o = s->o;
    mvg_reconstruct_report *r = s->r;
    mvg_recon_ebundle_options eo;
    int *used = s->pool->used, nused = 0, oi, have = 0, k, behind, best_behind = 0, na = 0, a;
    mvg_real (*aK)[9] = s->pool->aK, *acost = s->pool->acost, *arms = s->pool->arms;
    int *abehind = s->pool->abehind, *aimpl = s->pool->aimpl;
    int nfin = o->n_final < 1 ? 1 : o->n_final;
    mvg_real best_rms = MVG_REAL_MAX;
    mvg_status st = MVG_OK;
    if (!o->run_bundle) nfin = 1;
    /* three views: every distinct candidate (the modulus basins among them,
     * recon_cheiral.c) goes through stage 6 */
    if (o->run_bundle && o->search.modulus && mvg__other_views(&s->pr) == 2) nfin = PL_NCAND;
    for (oi = 0; oi < s->nc && nused < nfin; oi++) {
        mvg_recon_ebundle_report er;
        mvg_real rms5, rms6;
        int u, dup = 0, ci = s->pool->ord[oi];
        for (u = 0; u < nused && !dup; u++) {
            mvg_real d = 0;
            const mvg_real *Ka = s->pool->cK[used[u]], *Kb = s->pool->cK[ci];
            for (k = 0; k < 9; k++)
                if (MVG_M(fabs)(Ka[k] - Kb[k]) > d) d = MVG_M(fabs)(Ka[k] - Kb[k]);
            if (d <= MVG_R(1e-3) * Ka[4]) dup = 1;
        }
        if (dup) continue;
        used[nused++] = ci;
        if (pl_stage(o, r, 5)) return MVG_ECALLBACK;
        st = mvg__recon_upgrade_sel(s->t, s->inl, &s->pr, s->pool->cK[ci], s->pool->cv[ci], &s->eu, s->ws);
        if (st == MVG_ENOMEM) return st;
        if (st != MVG_OK) continue;
        mvg__recon_denormalize_k(s->Ni, s->eu.K);          /* R, t, X are the same */
        rms5 = pl_delta2(s);
        rms6 = pl_rms(s->t, s->inl, &s->eu);
        memset(&er, 0, sizeof er);
        if (o->run_bundle) {
            if (pl_stage(o, r, 6)) return MVG_ECALLBACK;
            pl_eb_options(s, &eo);
            st = pl_bundle(s, &eo, &s->eu, &er);
            if (st == MVG_ENOMEM) return st;
            if (st != MVG_OK) continue;
            rms6 = pl_rms(s->t, s->inl, &s->eu);
        }
        /* cheirality first (Hartley §9: a true reconstruction has every
         * point in front of the cameras that see it; reprojection alone
         * cannot tell a view turned through the point cloud), then the
         * reprojection error */
        behind = mvg__recon_behind_sel(s->t, s->inl, &s->eu);
        if (o->run_bundle) {                   /* every result, for the ambiguity */
            for (k = 0; k < 9; k++) aK[na][k] = s->eu.K[k];
            acost[na] = pl_eb_cost(&er);
            arms[na] = rms6;
            abehind[na] = behind;
            aimpl[na] = pl_implausible(s, &er, s->eu.K);
            na++;
        }
        if (!have || behind < best_behind || (behind == best_behind && rms6 < best_rms)) {
            best_rms = rms6;
            best_behind = behind;
            have = 1;
            r->rms_stage5 = rms5;
            r->rms_stage6 = rms6;
            r->ebundle = er;
            r->p2e_cost = s->pool->cc[ci];
            for (k = 0; k < 3; k++) s->v[k] = s->pool->cv[ci][k];
            pl_keep(s);
        }
    }
    r->n_final_tried = nused;
    if (!have) return st == MVG_OK ? MVG_ENOTPD : st;
    /* the other results with another K, by cost; ambiguous when one fits
     * within chi^2_0.99(free K) sigma^2 with no more points behind */
    r->n_alt = 0;
    r->ambiguous = 0;
    r->best_cost = pl_eb_cost(&r->ebundle);
    r->warnings &= ~MVG_RECON_W_AMBIGUOUS;
    for (;;) {
        int bi = -1;
        mvg_real lim;
        for (a = 0; a < na; a++) {
            if (abehind[a] < 0) continue;                 /* taken */
            if (!pl_k_differs(aK[a], s->eb.K)) {
                abehind[a] = -1;                          /* the answer's K */
                continue;
            }
            if (bi < 0 || acost[a] < acost[bi]) bi = a;
        }
        if (bi < 0 || r->n_alt >= MVG_RECON_ALT_MAX) break;
        pl_alt_set(r, r->n_alt, aK[bi], acost[bi], arms[bi], abehind[bi], aimpl[bi]);
        lim = mvg__recon_chi2_99(5 - mvg__recon_calib_n_fixed(s->flags)) * r->ebundle.sigma *
              r->ebundle.sigma;
        /* only a plausible alternative makes the calibration ambiguous */
        if (!aimpl[bi] && abehind[bi] <= best_behind && acost[bi] - r->best_cost <= lim)
            r->ambiguous = 1;
        abehind[bi] = -1;
        r->n_alt++;
    }
    if (r->ambiguous) r->warnings |= MVG_RECON_W_AMBIGUOUS;
    return MVG_OK;
}

/* the calibration model to start with (options.flags) and the principal
 * point a FIXED_PP model holds (recon.h: given, image centre, else the
 * centre of the observations' bounding box) */
PL_STAGE_FN pl_calib_init(pl_state *s)
{
    const mvg_reconstruct_options *o = s->o;
    mvg_real box[4];
    /* (the flags and a given principal point were checked at the entry,
     * mvg__recon_options_check) */
    s->flags = o->flags;
    if (o->principal_point_set) {
        s->pp[0] = o->principal_point[0];
        s->pp[1] = o->principal_point[1];
        s->r->calib_pp_source = MVG_RECON_PP_GIVEN;
        return MVG_OK;
    }
    /* else the centre of the frame K is judged against: the image's when
     * its size is given, else the observations' bounding box's */
    mvg__recon_calib_frame(s->t, o->image_size, box);
    s->pp[0] = box[0];
    s->pp[1] = box[1];
    s->r->calib_pp_source = mvg_all_finite(o->image_size, 2) && o->image_size[0] > 0 &&
                                    o->image_size[1] > 0
                                ? MVG_RECON_PP_IMAGE
                                : MVG_RECON_PP_OBS_BOX;
    return MVG_OK;
}

/* The next model's bundle also from the accepted model's result (sv, its
 * plane vkeep) with the new constraints imposed: the reduced model's
 * minimum next to the richer one, which its own search (pl_search,
 * pl_finals) can miss for another basin.  Kept when no point goes behind
 * a camera more than in the search's best (in eb when st_search is
 * MVG_OK) and its reprojection error is lower; returns MVG_OK when either
 * gave a result. */
static __attribute__((noinline)) mvg_status pl_continue(pl_state *s, const mvg_euclidean *sv,
                                                       const mvg_real vkeep[3],
                              mvg_status st_search)
{
    mvg_reconstruct_report *r = s->r;
    mvg_recon_ebundle_options eo;
    mvg_recon_ebundle_report er;
    mvg_real rms6;
    int k, behind;
    mvg_status st;
    pl_copy_eu(&s->eu, sv);
    if (pl_stage(s->o, r, 6)) return MVG_ECALLBACK;
    pl_eb_options(s, &eo);
    memset(&er, 0, sizeof er);
    st = pl_bundle(s, &eo, &s->eu, &er);
    if (st == MVG_ENOMEM) return st;
    if (st != MVG_OK) return st_search;
    rms6 = pl_rms(s->t, s->inl, &s->eu);
    behind = mvg__recon_behind_sel(s->t, s->inl, &s->eu);
    if (st_search == MVG_OK) {
        int bb = mvg__recon_behind_sel(s->t, s->inl, &s->eb), a, j, at = 0;
        mvg_real lim, cost;
        if (behind > bb || (behind == bb && !(rms6 < r->rms_stage6))) return MVG_OK;
        /* the search's answer becomes an alternative when its K is another
         * (in cost order, the costliest dropped when full), alternatives
         * with the continuation's own K are dropped (they are this answer),
         * and the ambiguity is judged again against this answer */
        for (a = j = 0; a < r->n_alt; a++) {
            if (!pl_k_differs(r->alt_K[a], s->eu.K)) continue;
            if (j != a) pl_alt_move(r, j, a);
            j++;
        }
        r->n_alt = j;
        while (at < r->n_alt && r->alt_cost[at] <= r->best_cost) at++;
        if (at >= MVG_RECON_ALT_MAX) at = MVG_RECON_ALT_MAX - 1;
        if (pl_k_differs(s->eb.K, s->eu.K)) {
            if (r->n_alt >= MVG_RECON_ALT_MAX) r->n_alt = MVG_RECON_ALT_MAX - 1;
            for (a = r->n_alt; a > at; a--) pl_alt_move(r, a, a - 1);
            pl_alt_set(r, at, s->eb.K, r->best_cost, r->rms_stage6, bb,
                       pl_implausible(s, &r->ebundle, s->eb.K));
            r->n_alt++;
        }
        cost = pl_eb_cost(&er);
        lim = mvg__recon_chi2_99(5 - mvg__recon_calib_n_fixed(s->flags)) * er.sigma * er.sigma;
        r->best_cost = cost;
        r->ambiguous = 0;
        for (a = 0; a < r->n_alt; a++) {
            if (!r->alt_implausible[a] && r->alt_behind[a] <= behind && r->alt_cost[a] - cost <= lim)
                r->ambiguous = 1;
        }
        if (r->ambiguous) r->warnings |= MVG_RECON_W_AMBIGUOUS;
        else r->warnings &= ~MVG_RECON_W_AMBIGUOUS;
    } else {
        r->n_alt = 0;                 /* no search result: no alternative */
        r->ambiguous = 0;
        r->warnings &= ~MVG_RECON_W_AMBIGUOUS;
        r->best_cost = pl_eb_cost(&er);
    }
    r->rms_stage6 = rms6;
    r->ebundle = er;
    for (k = 0; k < 3; k++) s->v[k] = vkeep[k];
    pl_keep(s);
    return MVG_OK;
}

/* A ladder model whose bundle stopped at its iteration limit at a
 * plausible K (recon.h, "the calibration model chosen": its verdict needs
 * its optimum): the bundle goes on from where it stopped, up to
 * MVG_RECON_SETTLE_ITER times its limit in all, and figures f are taken
 * again.  Keeps the model as it was when that bundle fails. */
static mvg_status pl_settle(pl_state *s, const mvg_real box[4], mvg_recon_calib_figures *f)
{
    mvg_recon_ebundle_options eo;
    mvg_recon_ebundle_report er;
    mvg_status st;
    if (f->status != MVG_OK || f->ba_status != MVG_ENOCONV || f->implausible) return MVG_OK;
    pl_eb_options(s, &eo);
    eo.max_iter = (MVG_RECON_SETTLE_ITER - 1) * eo.max_iter;
    memset(&er, 0, sizeof er);
    st = pl_bundle(s, &eo, &s->eb, &er);
    if (st != MVG_OK) return st == MVG_ENOMEM ? st : MVG_OK;
    er.iterations += s->r->ebundle.iterations;
    s->r->ebundle = er;
    s->r->rms_stage6 = pl_rms(s->t, s->inl, &s->eb);
    s->r->best_cost = pl_eb_cost(&er);
    pl_figures(s, &er, s->eb.K, box, f);
    return MVG_OK;
}

/* The calibration model (include/mvg/recon.h, "the calibration model
 * chosen"): from the full model's result (pl_finals) down the ladder, each
 * model through stages 3-6 (pl_search, pl_finals under its constraints,
 * the same route a forced model takes) and a continuation (pl_continue)
 * from the model held in sv (the last accepted one, before any the full
 * model), judged by mvg__recon_calib_judge (recon_select.c);
 * the answer not the last run comes back from sv with its report. */
PL_STAGE_FN pl_select(pl_state *s)
{
    /* model 3's coordinate (FIXED_PV here) is chosen when it is reached */
    int ladder[MVG_RECON_CALIB_MODELS] = {
        0, MVG_RECON_ZERO_SKEW, MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS,
        MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PV,
        MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PP};
    mvg_reconstruct_report *r = s->r;
    pl_held *keep;                 /* in the arena: the frame stays small */
    /* the figures are taken where the report keeps them (r->calib, in the
     * arena: no run of a ladder model writes them, pl_held), not in a copy
     * in the frame (1,440 bytes on M7, on the stack's worst chain) nor in
     * another block of the arena (on top of the plan's largest region
     * after stage 1, stages 5-6, which would raise the query); every exit
     * but MVG_OK clears them, as they were before */
    mvg_recon_calib_figures *cal = r->calib;
    mvg_euclidean sv;
    mvg_real vkeep[3], box[4], cref = 0;
    int m, k, nv = s->t->n_views, np = s->t->n_tracks, pp_used = 0, ref = -1, ans = -1, held = 0,
        rejected = 0;
    size_t mark;
    mvg_status st = MVG_OK;

    r->calib_index = -1;
    for (m = 0; m < MVG_RECON_CALIB_MODELS; m++)
        if (ladder[m] == s->flags) r->calib_index = m;
    if (s->flags == (MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PU))
        r->calib_index = 3;                       /* model 3 on its other coordinate */
    r->calib_model = s->flags;
    mvg__recon_calib_frame(s->t, s->o->image_size, box);
    memset(r->calib, 0, sizeof r->calib);
    pl_figures(s, &r->ebundle, s->eb.K, box, &cal[0]);
    if (!s->flags && s->o->calib_auto && s->o->run_bundle &&
        (st = pl_settle(s, box, &cal[0])) != MVG_OK) {
        memset(r->calib, 0, sizeof r->calib);
        return st;
    }
    if (s->flags || !s->o->calib_auto || !s->o->run_bundle) {
        cal[0].verdict = MVG_RECON_CAND_FORCED;
        r->calib_reason = MVG_RECON_CALIB_FORCED;
        if (!(s->flags & MVG_RECON_FIXED_PP)) r->calib_pp_source = MVG_RECON_PP_NONE;
        else r->calib_pp[0] = s->pp[0], r->calib_pp[1] = s->pp[1];
        return MVG_OK;
    }
    mark = mvg_arena_mark(s->ws);
    sv = s->eb;
    k = pl_alloc_rtx(s->ws, nv, np, &sv);
    sv.view_ok = (unsigned char *)mvg_arena_alloc(s->ws, (size_t)nv + (size_t)np);
    keep = (pl_held *)mvg_arena_alloc(s->ws, sizeof *keep);
    if (!k || !sv.view_ok || !keep) {
        memset(r->calib, 0, sizeof r->calib);
        return MVG_ENOMEM;
    }
    sv.point_ok = sv.view_ok + nv;
    pl_hold(keep, r);
    for (k = 0; k < 3; k++) vkeep[k] = s->v[k];
    for (m = 0;; m++) {
        mvg__recon_calib_judge(cal, m, &ref, &cref);
        if (cal[m].verdict == MVG_RECON_CAND_REFERENCE || cal[m].verdict == MVG_RECON_CAND_ACCEPTED) {
            ans = m;
            if (cal[m].determined) break;
        }
        if (m + 1 >= MVG_RECON_CALIB_MODELS) break;
        if (cal[m].status == MVG_OK &&
            (ans == m || (ans < 0 && (m == 0 || mvg__recon_calib_witness_ok(&cal[m]))))) {
            /* hold model m: the answer so far; before one, the last
             * witness within the chi^2 limit, else the full model (the
             * answer when no model is plausible) */
            pl_copy_eu(&sv, &s->eb);
            pl_hold(keep, r);
            for (k = 0; k < 3; k++) vkeep[k] = s->v[k];
            held = m;
        }
        if (m + 1 == 3) {
            /* the weak coordinate by the accepted answer's K covariance;
             * no answer yet, or no covariance to read: not tried */
            int w = ans >= 0 ? mvg__recon_calib_weak_pp(&cal[ans], box) : 0;
            if (!w) continue;
            ladder[3] = MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | w;
        }
        s->flags = ladder[m + 1];
        pp_used |= (s->flags & MVG_RECON_FIXED_PP) != 0;
        st = pl_search(s);
        if (st == MVG_OK) st = pl_finals(s);
        if (st == MVG_ENOMEM || st == MVG_ECALLBACK) break;
        st = pl_continue(s, &sv, vkeep, st);
        if (st == MVG_ENOMEM || st == MVG_ECALLBACK) break;
        if (st == MVG_OK) {
            pl_figures(s, &r->ebundle, s->eb.K, box, &cal[m + 1]);
            if ((st = pl_settle(s, box, &cal[m + 1])) != MVG_OK) break;
        } else {
            cal[m + 1].flags = s->flags;
            cal[m + 1].tried = 1;
            cal[m + 1].status = st;
            cal[m + 1].n_fixed = mvg__recon_calib_n_fixed(s->flags);
        }
        st = MVG_OK;
    }
    if (st != MVG_OK) {
        memset(r->calib, 0, sizeof r->calib);
        mvg_arena_reset(s->ws, mark);
        return st;
    }
    if (ans < 0) ans = held;
    if (ans != m) {
        /* back to the answer, held in sv */
        pl_copy_eu(&s->eb, &sv);
        pl_unhold(r, keep);
        for (k = 0; k < 3; k++) s->v[k] = vkeep[k];
    }
    mvg_arena_reset(s->ws, mark);
    s->flags = ladder[ans];
    for (k = ans + 1; k < MVG_RECON_CALIB_MODELS; k++)
        if (cal[k].verdict == MVG_RECON_CAND_REJECTED_CHI2) rejected = 1;
    r->calib_reason = cal[ans].verdict != MVG_RECON_CAND_REFERENCE &&
                              cal[ans].verdict != MVG_RECON_CAND_ACCEPTED
                          ? MVG_RECON_CALIB_NONE_PLAUSIBLE
                      : cal[ans].determined                        ? MVG_RECON_CALIB_DETERMINED
                      : rejected                                   ? MVG_RECON_CALIB_REJECTED
                                                                   : MVG_RECON_CALIB_LAST;
    r->calib_model = s->flags;
    r->calib_index = ans;
    if (pp_used) {
        r->calib_pp[0] = s->pp[0];
        r->calib_pp[1] = s->pp[1];
    } else {
        r->calib_pp_source = MVG_RECON_PP_NONE;
    }
    return MVG_OK;
}

/* robust: stage 1's outliers that fit the final model come back, points
 * behind a camera go; the bundle again on the new set (twice at most):
 * the result is the ML estimate of the inliers it lists */
PL_STAGE_FN pl_readmit(pl_state *s)
{
    mvg_recon_ebundle_options eo;
    mvg_status st;
    size_t mark = mvg_arena_mark(s->ws);
    int rounds;
    if (!s->inl) return MVG_OK;
    /* the counts here, not in pl_alloc_post: not under the ladder (pl_alloc) */
    if (!(s->icnt = mvg_arena_ints(s->ws, (size_t)s->t->n_tracks + 1))) return MVG_ENOMEM;
    pl_eb_options(s, &eo);
    st = mvg__recon_readmit_rounds(s->t, &s->eb, &eo, s->o->run_bundle,
                                   s->o->proj.inlier_threshold > 0, 0, &s->r->threshold_px, s->icnt,
                                   s->inl, NULL, NULL, NULL, &s->r->ebundle,
                                   &s->r->n_readmitted, &rounds, s->ws);
    mvg_arena_reset(s->ws, mark);
    s->icnt = NULL;
    if (st == MVG_OK && rounds > 0) s->r->rms_stage6 = pl_rms(s->t, s->inl, &s->eb);
    return st;
}

/* the result's frame and the warnings from the data: the §8 system at the
 * final plane, common rotation axis (§11.3), weak K, collinear centres */
PL_STAGE_FN pl_warnings(pl_state *s)
{
    mvg_reconstruct_report *r = s->r;
    mvg_euclidean *eu = &s->eb;
    mvg_recon_kinf_info kinf;
    mvg_real Kk[9];
    int k, nax = 0;
    mvg_status st;
    if (r->ebundle.ba_status == MVG_ENOCONV) r->warnings |= MVG_RECON_W_NO_CONV;
    st = mvg_recon_k_from_plane(&s->pr, s->v, Kk, &kinf, s->ws);
    r->kinf_null_ratio = (st == MVG_OK || st == MVG_ENOTPD) ? kinf.null_ratio : 1;
    if (r->kinf_null_ratio > MVG_R(0.05)) r->warnings |= MVG_RECON_W_KINF_ILL;
    s->ref = -1;
    for (k = 0; k < s->t->n_views && s->ref < 0; k++)
        if (eu->view_ok[k]) s->ref = k;
    pl_reframe(eu, s->ref);
    pl_axis(eu, s->ref, r->common_axis, &r->axis_spread_deg, &nax);
    if (nax >= 2 && r->axis_spread_deg < MVG_R(10.0)) r->warnings |= MVG_RECON_W_COMMON_AXIS;
    if (nax == 1) r->warnings |= MVG_RECON_W_COMMON_AXIS;   /* one motion: one axis */
    if (r->ebundle.cov_ok) {
        static const int kidx[5] = {0, 1, 2, 4, 5};
        for (k = 0; k < 5; k++) {
            mvg_real ref_scale = k == 1 ? eu->K[4] : (k == 2 || k == 4 ? eu->K[4] : MVG_M(fabs)(eu->K[kidx[k]]));
            if (r->ebundle.k_sd[k] > MVG_R(0.05) * ref_scale) r->k_weak |= 1u << k;
        }
        if (r->ebundle.k_corr_min_eig < MVG_R(1e-3)) {
            r->warnings |= MVG_RECON_W_WEAK_K;
            for (k = 0; k < 5; k++)
                if (MVG_M(fabs)(r->ebundle.k_weak_dir[k]) > MVG_R(0.3)) r->k_weak |= 1u << k;
        }
        if (r->k_weak) r->warnings |= MVG_RECON_W_WEAK_K;
    }
    r->centre_line_ratio = mvg__recon_centre_line_ratio(eu, s->ws);
    if (r->centre_line_ratio < MVG_R(0.02)) r->warnings |= MVG_RECON_W_COLLINEAR;
    return MVG_OK;
}

mvg_status mvg_reconstruct_uncalibrated(const mvg_tracks *t, const mvg_reconstruct_options *o,
                                        mvg_reconstruct_result *res,
                                        mvg_reconstruct_report *rep, mvg_arena *ws)
{
    mvg_reconstruct_options od;
    pl_state s;
    size_t mark;
    mvg_status st;

    memset(&s, 0, sizeof s);
    s.h.short_view = -1;
    s.h.identical[0] = s.h.identical[1] = -1;
    /* every early failure still writes the report (stage 0) */
    if (!t || !res || !ws || !res->R || !res->t || !res->view_ok || !res->point_ok ||
        (t->n_tracks > 0 && !res->X)) {
        if (rep) pl_report_head(&s.h, rep);
        return MVG_EINVAL;
    }
    if (!o) {
        mvg_reconstruct_options_default(&od);
        o = &od;
    }
    /* mvg_reconstruct's method, then every stage's options, before any
     * work (issue 19 item 4) */
    if (o->method != MVG_RECON_METHOD_HARTLEY || mvg__recon_options_check(o) != MVG_OK) {
        if (rep) pl_report_head(&s.h, rep);
        return MVG_EINVAL;
    }
    s.t = t;
    s.o = o;
    s.ws = ws;
    st = mvg_tracks_validate(t, &s.h.tracks, ws);
    if (st == MVG_OK) {
        if (t->n_views < 3) s.h.warnings |= MVG_RECON_W_FEW_VIEWS;
        if (s.h.tracks.n_usable_tracks < 8) s.h.warnings |= MVG_RECON_W_FEW_TRACKS;
        if (s.h.warnings) st = MVG_EDEGENERATE;
    }
    if (st == MVG_OK) st = mvg__recon_arena_check(mvg_reconstruct_uncalibrated_workspace(t, o), ws);
    if (st != MVG_OK) {
        if (rep) pl_report_head(&s.h, rep);
        return st;
    }
    mark = mvg_arena_mark(ws);
    st = pl_alloc(&s);
    /* the stages in order, called by name (a table of function pointers
     * made every indirect call of the library - progress, residual and
     * model callbacks - a possible call of the deepest stage for the static
     * stack bound, embedded/tools/stackdepth.c, and a false recursion) */
    if (st == MVG_OK) st = pl_checks(&s);
    if (st == MVG_OK) st = pl_projective(&s);
    if (st == MVG_OK) st = pl_quasi_affine(&s);
    if (st == MVG_OK) st = pl_calib_init(&s);
    if (st == MVG_OK) st = pl_search(&s);
    if (st == MVG_OK) st = pl_finals(&s);
    if (st == MVG_OK) st = pl_select(&s);
    if (st == MVG_OK) st = pl_readmit(&s);
    if (st == MVG_OK) st = pl_warnings(&s);
    if (st == MVG_OK) {
        mvg__recon_result_out_sel(s.t, s.inl, &s.eb, &s.r->ebundle, s.ref, res, s.vc);
        mvg__recon_inlier_out(t, &s.eb, s.inl, res);
        res->noise_px = s.r->noise_px;
        res->threshold_px = s.r->threshold_px;
        s.r->n_outliers = res->n_outliers;
        if (s.r->n_outliers > 0) s.r->warnings |= MVG_RECON_W_OUTLIERS;
    }
    /* the report out before the arena it is in is given back */
    if (rep) {
        if (s.r) *rep = *s.r;
        else pl_report_head(&s.h, rep);
    }
    mvg_arena_reset(ws, mark);
    return st;
}

/* src/recon/recon_inliers.c - the robust stage's verdicts carried through
 * the later stages, shared by both routes: the inlier-only observation
 * list the stages after stage 1 see, the re-admission test against the
 * final Euclidean model (reprojection error within the threshold and the
 * point in front of the camera), the verdicts copied into the result, and
 * the collinearity of the camera centres. */
#include <string.h>
#include "mvg/recon.h"
#include "mvg/eig.h"
#include "recon_internal.h"

void mvg__recon_filter(const mvg_tracks *t, const unsigned char *inl, mvg_obs *buf,
                       mvg_tracks *ti)
{
    int k, n = 0;
    for (k = 0; k < t->n_obs; k++)
        if (inl[k]) buf[n++] = t->obs[k];
    ti->n_views = t->n_views;
    ti->n_tracks = t->n_tracks;
    ti->n_obs = n;
    ti->obs = buf;
}

/* reprojection error (px) of observation ob under e; MVG_REAL_MAX when
 * the point is not in front of the camera (depth <= 0) */
static mvg_real ri_err(const mvg_euclidean *e, const mvg_obs *ob)
{
    const mvg_real *R = e->R + 9 * (size_t)ob->view, *tt = e->t + 3 * (size_t)ob->view;
    const mvg_real *X = e->X + 3 * (size_t)ob->track, *K = e->K;
    mvg_real c[3], u, v;
    int i;
    for (i = 0; i < 3; i++) c[i] = R[3 * i] * X[0] + R[3 * i + 1] * X[1] + R[3 * i + 2] * X[2] + tt[i];
    if (!(c[2] > 0)) return MVG_REAL_MAX;
    u = (K[0] * c[0] + K[1] * c[1] + K[2] * c[2]) / c[2] - ob->x;
    v = (K[4] * c[1] + K[5] * c[2]) / c[2] - ob->y;
    u = MVG_M(sqrt)(u * u + v * v);
    return isfinite(u) ? u : MVG_REAL_MAX;
}

mvg_real mvg__recon_select(int n, mvg_real *a, int k)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        mvg_real p = a[(lo + hi) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (a[i] < p) i++;
            while (a[j] > p) j--;
            if (i <= j) {
                mvg_real tmp = a[i];
                a[i++] = a[j];
                a[j--] = tmp;
            }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else break;
    }
    return a[k];
}

int mvg__recon_behind(const mvg_tracks *t, const mvg_euclidean *e)
{
    return mvg__recon_behind_sel(t, NULL, e);
}

int mvg__recon_behind_sel(const mvg_tracks *t, const unsigned char *sel, const mvg_euclidean *e)
{
    int k, n = 0;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *ob = &t->obs[k];
        if (sel && !sel[k]) continue;
        if (e->view_ok[ob->view] && e->point_ok[ob->track] && ri_err(e, ob) == MVG_REAL_MAX) n++;
    }
    return n;
}

/* The allocation plan of ri_readmit (and of mvg__recon_readmit_workspace):
 * the residuals er and, unless the threshold is fixed, the inliers' copy
 * m of them, both live at once (n_obs reals each, at least 1). */
static mvg_status ri_plan(int n_obs, int fixed, mvg_arena *ws, mvg_real **er, mvg_real **m)
{
    size_t n = (size_t)(n_obs > 0 ? n_obs : 1);
    *er = mvg_arena_reals(ws, n);
    *m = fixed ? NULL : mvg_arena_reals(ws, n);
    return *er && (fixed || *m) ? MVG_OK : MVG_ENOMEM;
}

mvg_status mvg__recon_alloc_inliers(const mvg_tracks *t, int **icnt, mvg_obs **iobs, mvg_arena *ws)
{
    *icnt = mvg_arena_ints(ws, (size_t)t->n_tracks + 1);
    *iobs = (mvg_obs *)mvg_arena_alloc(ws, ((size_t)t->n_obs + 1) * sizeof(mvg_obs));
    return *icnt && *iobs ? MVG_OK : MVG_ENOMEM;
}

size_t mvg__recon_readmit_workspace(int n_obs)
{
    mvg_arena a;
    mvg_real *er, *m;
    if (n_obs < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, ri_plan(n_obs, 0, &a, &er, &m));
}

/* inl[k] re-tested against e (recon_internal.h, mvg__recon_readmit_rounds):
 * an inlier stays one while its point is in front of the camera, an
 * outlier comes back when it reprojects within *thr_px (unless fixed
 * raised to 5 sigma of the current inliers' residuals under e, written
 * back); points left with fewer than two inliers lose point_ok (cnt:
 * n_tracks ints); *changed = the changes.  MVG_OK or MVG_ENOMEM. */
static mvg_status ri_readmit(const mvg_tracks *t, mvg_euclidean *e, mvg_real *thr_px, int fixed,
                             int *cnt, unsigned char *inl, int *changed, mvg_arena *ws)
{
    int k, j, ch = 0, n = 0;
    size_t mark = mvg_arena_mark(ws);
    mvg_real *er, *m, thr = *thr_px;
    if (ri_plan(t->n_obs, fixed, ws, &er, &m) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *ob = &t->obs[k];
        er[k] = e->view_ok[ob->view] && e->point_ok[ob->track] ? ri_err(e, ob) : MVG_REAL_MAX;
    }
    if (!fixed) {
        /* the final model may fit less closely than stage 1's (a calibration
         * constraint the cameras do not meet): its own noise level, from the
         * current inliers' median (Rayleigh: sigma sqrt(2 ln 2)), raises the
         * threshold where it is higher */
        mvg_real s;
        for (k = 0; k < t->n_obs; k++)
            if (inl[k] && er[k] < MVG_REAL_MAX) m[n++] = er[k];
        if (n > 0) {
            s = MVG__RECON_THR_MULT * mvg__recon_select(n, m, n / 2) / MVG_R(1.1774100225154747);
            if (s > thr) thr = s;
        }
    }
    /* an inlier stays one while its point is in front of the camera (a
     * final model that fits some view less closely - a wrong basin of a
     * weakly determined K, a calibration constraint the camera does not
     * meet - must not shed that view's observations); an outlier comes
     * back when it fits */
    for (k = 0; k < t->n_obs; k++) {
        unsigned char in = (unsigned char)(inl[k] ? er[k] < MVG_REAL_MAX : er[k] <= thr);
        ch += in != inl[k];
        inl[k] = in;
    }
    mvg_arena_reset(ws, mark);
    /* a point keeps its place only with two inliers in front */
    for (j = 0; j < t->n_tracks; j++) cnt[j] = 0;
    for (k = 0; k < t->n_obs; k++) cnt[t->obs[k].track] += inl[k];
    for (j = 0; j < t->n_tracks; j++)
        if (e->point_ok[j] && cnt[j] < 2) {
            e->point_ok[j] = 0;
            ch++;
        }
    for (k = 0; k < t->n_obs; k++)
        if (inl[k] && !e->point_ok[t->obs[k].track]) inl[k] = 0;
    *thr_px = thr;
    *changed = ch;
    return MVG_OK;
}

void mvg__recon_inlier_out(const mvg_tracks *t, const mvg_euclidean *e, const unsigned char *inl,
                           mvg_reconstruct_result *res)
{
    int k;
    if (res->view_inliers)
        for (k = 0; k < t->n_views; k++) res->view_inliers[k] = 0;
    res->n_outliers = 0;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *ob = &t->obs[k];
        int used = e->view_ok[ob->view] && e->point_ok[ob->track];
        int in = used && (!inl || inl[k]);
        if (res->obs_inlier) res->obs_inlier[k] = (unsigned char)in;
        if (res->view_inliers && in) res->view_inliers[ob->view]++;
        res->n_outliers += used && !in;
    }
}

size_t mvg__recon_centre_line_workspace(void)
{
    return mvg_eig_workspace(3);
}

mvg_real mvg__recon_centre_line_ratio(const mvg_euclidean *e, mvg_arena *ws)
{
    mvg_real m[3] = {0, 0, 0}, S[9], w[3];
    int i, k, l, n = 0;
    for (i = 0; i < e->n_views; i++) {
        const mvg_real *R = e->R + 9 * i, *tt = e->t + 3 * i;
        if (!e->view_ok[i]) continue;
        for (l = 0; l < 3; l++) m[l] -= R[l] * tt[0] + R[3 + l] * tt[1] + R[6 + l] * tt[2];
        n++;
    }
    if (n < 3) return 0;
    for (l = 0; l < 3; l++) m[l] /= (mvg_real)n;
    for (k = 0; k < 9; k++) S[k] = 0;
    for (i = 0; i < e->n_views; i++) {
        const mvg_real *R = e->R + 9 * i, *tt = e->t + 3 * i;
        mvg_real C[3];
        if (!e->view_ok[i]) continue;
        for (l = 0; l < 3; l++) C[l] = -(R[l] * tt[0] + R[3 + l] * tt[1] + R[6 + l] * tt[2]) - m[l];
        for (k = 0; k < 3; k++)
            for (l = 0; l < 3; l++) S[3 * k + l] += C[k] * C[l];
    }
    if (mvg_eig_jacobi(3, S, 3, w, NULL, 3, NULL, ws) != MVG_OK || !(w[2] > 0)) return 0;
    return MVG_M(sqrt)((w[1] > 0 ? w[1] : 0) / w[2]);
}

mvg_status mvg__recon_readmit_rounds(const mvg_tracks *t, mvg_euclidean *e,
                                     const mvg_recon_ebundle_options *eo, int run_bundle,
                                     int fixed, int force, mvg_real *thr, int *icnt,
                                     unsigned char *inl, mvg_obs *iobs, mvg_tracks *ti,
                                     const mvg_tracks **tu, mvg_recon_ebundle_report *er,
                                     int *n_readmitted, int *n_rounds, mvg_arena *ws)
{
    int round, k, n1 = 0, n2 = 0;
    mvg_status st;
    *n_rounds = 0;
    for (k = 0; k < t->n_obs; k++) n1 += inl[k];
    for (round = 0; round < 2; round++) {
        mvg_recon_ebundle_report r2;
        int ch;
        st = ri_readmit(t, e, thr, fixed, icnt, inl, &ch, ws);
        if (st != MVG_OK) return st;
        if (!ch && !force) break;
        force = 0;
        if (iobs) {
            mvg__recon_filter(t, inl, iobs, ti);
            *tu = ti;
        }
        ++*n_rounds;
        if (!run_bundle) break;
        memset(&r2, 0, sizeof r2);
        if (iobs) {
            /* in the list itself (no copy of it), rebuilt after */
            st = mvg__recon_euclidean_ba_inplace(ti, eo, e, &r2, ws);
            mvg__recon_filter(t, inl, iobs, ti);
        } else {
            /* no list: the input with the verdicts (the same bundle) */
            st = mvg__recon_euclidean_ba_sel(t, inl, eo, e, &r2, ws);
        }
        if (st == MVG_ENOMEM) return st;
        if (st != MVG_OK) break;
        *er = r2;
    }
    for (k = 0; k < t->n_obs; k++) n2 += inl[k];
    *n_readmitted = n2 > n1 ? n2 - n1 : 0;
    return MVG_OK;
}

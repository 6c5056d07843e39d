/* src/recon/tracks.c - validation and counts of track sets (mvg/tracks.h). */
#include "mvg/tracks.h"
#include "recon_internal.h"

static int tracks_header_ok(const mvg_tracks *t)
{
    if (!t) return 0;
    if (t->n_views < 0 || t->n_tracks < 0 || t->n_obs < 0) return 0;
    if (t->n_obs > 0 && !t->obs) return 0;
    return 1;
}

mvg_status mvg_tracks_counts(const mvg_tracks *t, int *view_count, int *track_len)
{
    int k;
    if (!tracks_header_ok(t)) return MVG_EINVAL;
    if (view_count)
        for (k = 0; k < t->n_views; k++) view_count[k] = 0;
    if (track_len)
        for (k = 0; k < t->n_tracks; k++) track_len[k] = 0;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        if (o->view < 0 || o->view >= t->n_views) continue;
        if (o->track < 0 || o->track >= t->n_tracks) continue;
        if (view_count) view_count[o->view]++;
        if (track_len) track_len[o->track]++;
    }
    return MVG_OK;
}

/* The allocation plan of mvg_tracks_validate (and of its size query): the
 * CSR offsets by track (n_tracks + 1), the observations by track (n_obs)
 * and a per-view stamp/count (n_views). */
static mvg_status validate_plan(int nv, int nt, int no, mvg_arena *ws, int **off, int **perm,
                                int **vmark)
{
    *off = mvg_arena_ints(ws, (size_t)nt + 1);
    *perm = mvg_arena_ints(ws, (size_t)no);
    *vmark = mvg_arena_ints(ws, (size_t)nv);
    return *off && *perm && *vmark ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_tracks_validate_workspace(int n_views, int n_tracks, int n_obs)
{
    mvg_arena a;
    int *off, *perm, *vmark;
    if (n_views < 0 || n_tracks < 0 || n_obs < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, validate_plan(n_views, n_tracks, n_obs, &a, &off, &perm, &vmark));
}

mvg_status mvg_tracks_validate(const mvg_tracks *t, mvg_tracks_info *info,
                               mvg_arena *ws)
{
    mvg_tracks_info r;
    size_t mark;
    int *off, *perm, *vmark;
    int k, j, nv, nt;

    if (!tracks_header_ok(t) || !ws) return MVG_EINVAL;
    nv = t->n_views;
    nt = t->n_tracks;
    mark = mvg_arena_mark(ws);
    if (validate_plan(nv, nt, t->n_obs, ws, &off, &perm, &vmark) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }

    r.bad_obs = -1;
    r.bad_reason = 0;
    r.dup_obs = -1;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        int why = 0;
        if (o->view < 0 || o->view >= nv) why = MVG_TRACKS_BAD_VIEW;
        else if (o->track < 0 || o->track >= nt) why = MVG_TRACKS_BAD_TRACK;
        else if (!isfinite(o->x) || !isfinite(o->y)) why = MVG_TRACKS_BAD_COORD;
        if (why) {
            r.bad_obs = k;
            r.bad_reason = why;
            break;
        }
    }

    r.min_view_obs = 0;
    r.min_view = -1;
    r.n_empty_views = 0;
    r.n_short_tracks = 0;
    r.n_usable_tracks = 0;
    r.max_track_len = 0;
    if (r.bad_obs < 0) {
        /* counting sort of the observations by track, then one pass per
         * track marking the views seen (duplicate = view marked twice) */
        mvg__recon_by_track(t, off, perm);
        for (k = 0; k < nv; k++) vmark[k] = -1;
        for (j = 0; j < nt && r.dup_obs < 0; j++) {
            int len = off[j + 1] - off[j];
            for (k = off[j]; k < off[j + 1]; k++) {
                int v = t->obs[perm[k]].view;
                if (vmark[v] == j) {
                    r.dup_obs = perm[k];
                    break;
                }
                vmark[v] = j;
            }
            if (len < 2) r.n_short_tracks++;
            else r.n_usable_tracks++;
            if (len > r.max_track_len) r.max_track_len = len;
        }
        if (r.dup_obs < 0) {
            for (k = 0; k < nv; k++) vmark[k] = 0;
            for (k = 0; k < t->n_obs; k++) vmark[t->obs[k].view]++;
            for (k = 0; k < nv; k++) {
                if (vmark[k] == 0) r.n_empty_views++;
                if (r.min_view < 0 || vmark[k] < r.min_view_obs) {
                    r.min_view_obs = vmark[k];
                    r.min_view = k;
                }
            }
        }
    }
    mvg_arena_reset(ws, mark);
    if (info) *info = r;
    return (r.bad_obs >= 0 || r.dup_obs >= 0) ? MVG_EINVAL : MVG_OK;
}

void mvg__recon_csr(int n, int no, const mvg_obs *obs, int by_view, int *ptr, int *idx)
{
    int k, j;
    for (j = 0; j <= n; j++) ptr[j] = 0;
    for (k = 0; k < no; k++) ptr[(by_view ? obs[k].view : obs[k].track) + 1]++;
    for (j = 0; j < n; j++) ptr[j + 1] += ptr[j];
    for (k = 0; k < no; k++) idx[ptr[by_view ? obs[k].view : obs[k].track]++] = k;
    for (j = n; j > 0; j--) ptr[j] = ptr[j - 1];
    ptr[0] = 0;
}

void mvg__recon_by_track(const mvg_tracks *t, int *tptr, int *tobs)
{
    mvg__recon_csr(t->n_tracks, t->n_obs, t->obs, 0, tptr, tobs);
}

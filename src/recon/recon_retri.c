/* src/recon/recon_retri.c - the points of a Euclidean model re-triangulated
 * with its cameras held: the figure Delta_2 of Hartley §11 (the residual
 * of the stage-5 cameras), for mvg_reconstruct_uncalibrated. */
#include "mvg/recon.h"
#include "mvg/triangulate.h"
#include "recon_internal.h"

size_t mvg__recon_retri_workspace(int nv)
{
    size_t s = mvg_ws_reals(mvg_size_mul(14, (size_t)nv));   /* P, x */
    s = mvg_size_add(s, mvg_ws_bytes((size_t)nv));             /* vis  */
    return mvg_size_add(s, mvg_triangulate_dlt_workspace(nv));
}

mvg_status mvg__recon_retriangulate(const mvg_tracks *t, const int *tptr, const int *tobs,
                                    const mvg_euclidean *e, mvg_real *X, mvg_arena *ws)
{
    size_t mark = mvg_arena_mark(ws);
    int nv = e->n_views, i, j, k, l;
    mvg_real *P = mvg_arena_reals(ws, 12 * (size_t)nv);
    mvg_real *x = mvg_arena_reals(ws, 2 * (size_t)nv);
    unsigned char *vis = (unsigned char *)mvg_arena_alloc(ws, (size_t)nv);
    if (!P || !x || !vis) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    for (i = 0; i < nv; i++) {          /* P_i = K (R_i | t_i), pixels */
        const mvg_real *R = e->R + 9 * i, *tt = e->t + 3 * i, *K = e->K;
        vis[i] = 0;
        for (k = 0; k < 3; k++)
            for (l = 0; l < 4; l++) {
                mvg_real s = 0;
                int m;
                for (m = 0; m < 3; m++) s += K[3 * k + m] * (l < 3 ? R[3 * m + l] : tt[m]);
                P[12 * i + 4 * k + l] = e->view_ok[i] ? s : 0;
            }
    }
    for (j = 0; j < e->n_points; j++) {
        mvg_real Y[3];
        int n = 0;
        for (k = 0; k < 3; k++) X[3 * j + k] = e->X[3 * j + k];
        if (!e->point_ok[j]) continue;
        for (k = tptr[j]; k < tptr[j + 1]; k++) {
            const mvg_obs *o = &t->obs[tobs[k]];
            if (!e->view_ok[o->view] || vis[o->view]) continue;
            vis[o->view] = 1;
            x[2 * o->view] = o->x;
            x[2 * o->view + 1] = o->y;
            n++;
        }
        /* refine from the stage-5 point; from the DLT point if that one is
         * on a principal plane; keep the stage-5 point if both fail */
        for (k = 0; k < 3; k++) Y[k] = e->X[3 * j + k];
        if (n >= 2 && (mvg_triangulate_refine(nv, P, x, 2, vis, Y, NULL, NULL) == MVG_OK ||
                       (mvg_triangulate_dlt(nv, P, x, 2, vis, Y, ws) == MVG_OK &&
                        mvg_triangulate_refine(nv, P, x, 2, vis, Y, NULL, NULL) == MVG_OK)))
            for (k = 0; k < 3; k++) X[3 * j + k] = Y[k];
        for (k = tptr[j]; k < tptr[j + 1]; k++) vis[t->obs[tobs[k]].view] = 0;
    }
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

/* src/recon/recon_retri.c - the points of a Euclidean model re-triangulated
 * with its cameras held: the figure Delta_2 of Hartley §11 (the residual
 * of the stage-5 cameras), for mvg_reconstruct_uncalibrated. */
#include "mvg/recon.h"
#include "mvg/triangulate.h"
#include "recon_internal.h"

/* The allocation plan of mvg__recon_retriangulate (and of its size
 * query): the cameras P (12 nv), one point's observations x (2 nv) and
 * their visibility (nv), then room for the triangulation. */
static mvg_status retri_plan(int nv, mvg_arena *ws, mvg_real **P, mvg_real **x,
                             unsigned char **vis)
{
    *P = mvg_arena_reals(ws, mvg_size_mul(12, (size_t)nv));
    *x = mvg_arena_reals(ws, mvg_size_mul(2, (size_t)nv));
    *vis = (unsigned char *)mvg_arena_alloc(ws, (size_t)nv);
    if (!*P || !*x || !*vis) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_triangulate_dlt_workspace(nv));
}

size_t mvg__recon_retri_workspace(int nv)
{
    mvg_arena a;
    mvg_real *P, *x;
    unsigned char *vis;
    if (nv < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, retri_plan(nv, &a, &P, &x, &vis));
}

/* out of line (GCC): with link-time optimisation its frame and the DLT
 * triangulation's were merged into its one caller's (pl_finals), under
 * which stage 6's bundle runs on the pipeline's deepest stack chain
 * (docs/bench/embedded.md "LTO, session 11") */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
mvg_status mvg__recon_retriangulate(const mvg_tracks *t, const int *tptr, const int *tobs,
                                    const mvg_euclidean *e, mvg_real *X, mvg_arena *ws)
{
    size_t mark = mvg_arena_mark(ws);
    int nv = e->n_views, i, j, k, l;
    mvg_real *P, *x;
    unsigned char *vis;
    mvg_status st = retri_plan(nv, ws, &P, &x, &vis);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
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

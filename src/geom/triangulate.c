/* src/geom/triangulate.c - linear (DLT) triangulation, LM refinement and
 * cheirality (Kanatani (17)-(18), Remark 14). */
#include "mvg/triangulate.h"
#include "mvg/camera.h"
#include "mvg/svd.h"
#include "geom_internal.h"
#include "refine_internal.h"
#include <limits.h>
#include <string.h>

#define VIS(v) (!vis || vis[v])

/* Validate the visible cameras and observations; count visible views. */
static mvg_status check_views(int nv, const mvg_real *P, const mvg_real *x, int ldx,
                              const unsigned char *vis, int *nvis)
{
    int v, c = 0;
    if (nv < 0 || ldx < 2 || (nv > 0 && (!P || !x))) return MVG_EINVAL;
    for (v = 0; v < nv; v++)
        if (VIS(v)) {
            if (!MVG__FINITE(P + 12 * v, 12) || !MVG__FINITE(x + (size_t)v * ldx, 2))
                return MVG_EINVAL;
            c++;
        }
    *nvis = c;
    return MVG_OK;
}

/* The allocation plan of mvg_triangulate_dlt (and of its size query) for
 * m rows (two per visible view): the m x 4 system A, then room for its
 * SVD.  The query takes every view as visible. */
static mvg_status tri_plan(int m, mvg_arena *ws, mvg_real **A)
{
    *A = mvg_arena_reals(ws, mvg_size_mul((size_t)m, 4));
    if (!*A) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_svd_workspace(m, 4, 0));
}

size_t mvg_triangulate_dlt_workspace(int nv)
{
    mvg_arena a;
    mvg_real *A;
    if (nv < 0 || nv > INT_MAX / 2) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, tri_plan(nv < 2 ? 4 : 2 * nv, &a, &A));
}

/* 1 if all visible camera centres coincide (or some centre is undefined). */
static int centres_coincide(int nv, const mvg_real *P, const unsigned char *vis)
{
    mvg_real C0[4], C[4];
    int v, first = 1, k;
    mvg_real tol = MVG_M(sqrt)(MVG_EPS);
    for (v = 0; v < nv; v++) {
        if (!VIS(v)) continue;
        if (mvg_camera_centre(P + 12 * v, first ? C0 : C) != MVG_OK) return 1;
        if (first) { first = 0; continue; }
        {
            mvg_real dm = 0, dp = 0;
            for (k = 0; k < 4; k++) {
                dm += (C[k] - C0[k]) * (C[k] - C0[k]);
                dp += (C[k] + C0[k]) * (C[k] + C0[k]);
            }
            if (MVG_M(sqrt)(MVG_M(fmin)(dm, dp)) > tol) return 0;
        }
    }
    return 1;
}

mvg_status mvg_triangulate_dlt(int nv, const mvg_real *P, const mvg_real *x, int ldx,
                               const unsigned char *vis, mvg_real X[3], mvg_arena *ws)
{
    mvg_real s[4], V[16], h[4], *A;
    size_t mark;
    mvg_status st;
    int nvis, v, r = 0, m, k;
    if (!X || !ws || check_views(nv, P, x, ldx, vis, &nvis) != MVG_OK) return MVG_EINVAL;
    if (nvis < 2 || centres_coincide(nv, P, vis)) return MVG_EDEGENERATE;
    m = 2 * nvis;
    mark = mvg_arena_mark(ws);
    if ((st = tri_plan(m, ws, &A)) != MVG_OK) { mvg_arena_reset(ws, mark); return st; }
    for (v = 0; v < nv; v++) {
        const mvg_real *Pv = P + 12 * v, *xv = x + (size_t)v * ldx;
        int c;
        if (!VIS(v)) continue;
        for (c = 0; c < 2; c++, r++) {   /* Kanatani (17): u p3 - p1 = 0 ... */
            for (k = 0; k < 4; k++) A[4 * r + k] = xv[c] * Pv[8 + k] - Pv[4 * c + k];
            mvg__geom_unit(4, A + 4 * r);
        }
    }
    st = mvg_svd(m, 4, A, 4, s, NULL, 4, V, 4, 0, ws);
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK) return st;
    if (!(s[2] > 64 * MVG_EPS * s[0])) return MVG_EDEGENERATE;
    for (k = 0; k < 4; k++) h[k] = V[4 * k + 3];
    if (!(MVG_M(fabs)(h[3]) > 64 * MVG_EPS * mvg__geom_unit(4, h))) return MVG_EDEGENERATE;
    for (k = 0; k < 3; k++) X[k] = h[k] / h[3];
    return MVG_OK;
}

typedef struct tri_ctx {
    int nv, ldx;
    const mvg_real *P, *x;
    const unsigned char *vis;
} tri_ctx;

static int tri_eval(void *c, const mvg_real *p, mvg_real *cost, mvg_real *JtJ, mvg_real *Jtr)
{
    const tri_ctx *t = (const tri_ctx *)c;
    mvg_real r[2], J[6], acc = 0;
    int v, i, j, k;
    if (JtJ) { memset(JtJ, 0, 9 * sizeof *JtJ); memset(Jtr, 0, 3 * sizeof *Jtr); }
    for (v = 0; v < t->nv; v++) {
        if (t->vis && !t->vis[v]) continue;
        if (!mvg__geom_reproj(t->P + 12 * v, p, t->x + (size_t)v * t->ldx, r, JtJ ? J : NULL))
            return 1;
        acc += r[0] * r[0] + r[1] * r[1];
        if (JtJ)
            for (i = 0; i < 3; i++) {
                for (j = 0; j < 3; j++)
                    for (k = 0; k < 2; k++) JtJ[3 * i + j] += J[3 * k + i] * J[3 * k + j];
                for (k = 0; k < 2; k++) Jtr[i] += J[3 * k + i] * r[k];
            }
    }
    *cost = acc;
    return isfinite(acc) ? 0 : 1;
}

mvg_status mvg_triangulate_refine(int nv, const mvg_real *P, const mvg_real *x, int ldx,
                                  const unsigned char *vis, mvg_real X[3],
                                  const mvg_refine_options *opt, mvg_refine_report *rep)
{
    mvg_refine_options o;
    tri_ctx c;
    mvg_real p[3], scratch[MVG_REFINE_LM_SCRATCH(3)];
    mvg_status st;
    int nvis;
    if (opt) o = *opt; else mvg_refine_options_default(&o);
    if (!X || !MVG__FINITE(X, 3) || !mvg__geom_refine_options_ok(&o) ||
        check_views(nv, P, x, ldx, vis, &nvis) != MVG_OK)
        return MVG_EINVAL;
    if (nvis < 2) return MVG_EDEGENERATE;
    c.nv = nv; c.ldx = ldx; c.P = P; c.x = x; c.vis = vis;
    memcpy(p, X, sizeof p);
    st = mvg_refine_lm_small(3, p, tri_eval, &c, &o, rep, scratch);
    if (st == MVG_OK || st == MVG_ECALLBACK) memcpy(X, p, sizeof p);
    return st;
}

mvg_status mvg_triangulate_depths(int nv, const mvg_real *P, const mvg_real X[3],
                                  const unsigned char *vis, mvg_real *depth, int *n_front)
{
    mvg_real h[4];
    int v, cnt = 0, pass;
    if (nv < 0 || !X || !MVG__FINITE(X, 3) || (nv > 0 && (!P || !depth))) return MVG_EINVAL;
    for (v = 0; v < nv; v++)
        if (VIS(v) && !MVG__FINITE(P + 12 * v, 12)) return MVG_EINVAL;
    h[0] = X[0]; h[1] = X[1]; h[2] = X[2]; h[3] = 1;
    for (pass = 0; pass < 2; pass++)    /* pass 0 validates, pass 1 writes */
        for (v = 0; v < nv; v++) {
            mvg_real d = 0;
            if (VIS(v) && mvg_camera_depth(P + 12 * v, h, &d) != MVG_OK) return MVG_EDEGENERATE;
            if (pass == 1) {
                depth[v] = VIS(v) ? d : 0;
                if (VIS(v) && d > 0) cnt++;
            }
        }
    if (n_front) *n_front = cnt;
    return MVG_OK;
}

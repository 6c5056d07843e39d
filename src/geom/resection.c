/* src/geom/resection.c - normalized DLT resection (Hartley §6, Sutherland)
 * and its LM refinement. */
#include "mvg/resection.h"
#include "mvg/normalize.h"
#include "mvg/svd.h"
#include "mvg/eig.h"
#include "geom_internal.h"
#include "refine_internal.h"
#include <limits.h>
#include <string.h>

static mvg_status check_in(int n, const mvg_real *X, int ldX, const mvg_real *x, int ldx)
{
    if (mvg__geom_check_pts(n, 3, X, ldX) != MVG_OK || mvg__geom_check_pts(n, 2, x, ldx) != MVG_OK)
        return MVG_EINVAL;
    return MVG_OK;
}

/* Apply the 2-D / 3-D similarities of mvg_normalize_* to one point. */
static void tr2(const mvg_real T[9], const mvg_real *p, mvg_real *q)
{
    q[0] = T[0] * p[0] + T[2];
    q[1] = T[4] * p[1] + T[5];
}
static void tr3(const mvg_real T[16], const mvg_real *p, mvg_real *q)
{
    q[0] = T[0] * p[0] + T[3];
    q[1] = T[5] * p[1] + T[7];
    q[2] = T[10] * p[2] + T[11];
}

/* P = T2^-1 Pn T3 for the similarities T2 (3x3), T3 (4x4). */
static void denorm_P(const mvg_real T2[9], const mvg_real T3[16], const mvg_real Pn[12],
                     mvg_real P[12])
{
    mvg_real A[12];
    int i, j, k;
    /* T2^-1 = [1/s 0 cx; 0 1/s cy; 0 0 1] with cx = -T2[2]/s */
    for (j = 0; j < 4; j++) {
        A[j] = Pn[j] / T2[0] - (T2[2] / T2[0]) * Pn[8 + j];
        A[4 + j] = Pn[4 + j] / T2[4] - (T2[5] / T2[4]) * Pn[8 + j];
        A[8 + j] = Pn[8 + j];
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++) {
            mvg_real acc = 0;
            for (k = 0; k < 4; k++) acc += A[4 * i + k] * T3[4 * k + j];
            P[4 * i + j] = acc;
        }
}

/* Pn = T2 P T3^-1. */
static void norm_P(const mvg_real T2[9], const mvg_real T3[16], const mvg_real P[12],
                   mvg_real Pn[12])
{
    mvg_real A[12], s3 = T3[0];
    int i, j;
    for (j = 0; j < 4; j++) {
        A[j] = T2[0] * P[j] + T2[2] * P[8 + j];
        A[4 + j] = T2[4] * P[4 + j] + T2[5] * P[8 + j];
        A[8 + j] = P[8 + j];
    }
    /* T3^-1 = [I/s3, c; 0, 1] with c = -T3[.,3]/s3 */
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) Pn[4 * i + j] = A[4 * i + j] / s3;
        Pn[4 * i + 3] = A[4 * i + 3] - (A[4 * i] * T3[3] + A[4 * i + 1] * T3[7] +
                                        A[4 * i + 2] * T3[11]) / s3;
    }
}

/* Unit norm, and the sign giving most points positive depth. */
static void fix_sign(int n, const mvg_real *X, int ldX, mvg_real P[12])
{
    int i, pos = 0;
    mvg__geom_unit(12, P);
    for (i = 0; i < n; i++) {
        mvg_real y[3];
        mvg__geom_proj(P, X + (size_t)i * ldX, y);
        pos += y[2] > 0 ? 1 : -1;
    }
    if (pos < 0)
        for (i = 0; i < 12; i++) P[i] = -P[i];
}

/* The allocation plan of mvg_resection_dlt (and of its size query) for
 * m = max(12, 2 n) rows: the m x 12 system A and its right vectors V, then
 * room for the scatter's eigenvalues and the SVD of A, run one after the
 * other. */
static mvg_status dlt_plan(int m, mvg_arena *ws, mvg_real **A, mvg_real **V)
{
    mvg_status st;
    *A = mvg_arena_reals(ws, mvg_size_mul((size_t)m, 12));
    *V = mvg_arena_reals(ws, 144);
    if (!*A || !*V) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_eig_workspace(3))) != MVG_OK) return st;
    return mvg_arena_need(ws, mvg_svd_workspace(m, 12, 0));
}

size_t mvg_resection_dlt_workspace(int n)
{
    mvg_arena a;
    mvg_real *A, *V;
    if (n < 0 || n > INT_MAX / 2) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, dlt_plan(2 * n < 12 ? 12 : 2 * n, &a, &A, &V));
}

mvg_status mvg_resection_dlt(int n, const mvg_real *X, int ldX, const mvg_real *x, int ldx,
                             mvg_real P[12], mvg_arena *ws)
{
    mvg_real T2[9], T3[16], S[9], w[3], s[12], Pn[12], out[12], *A, *V;
    size_t mark;
    mvg_status st;
    int i, j, m, k;
    if (!P || !ws || check_in(n, X, ldX, x, ldx) != MVG_OK) return MVG_EINVAL;
    if (n < 6) return MVG_EDEGENERATE;
    if ((st = mvg_normalize_2d(n, x, ldx, T2)) != MVG_OK) return st;
    if ((st = mvg_normalize_3d(n, X, ldX, T3)) != MVG_OK) return st;
    if (mvg__geom_collinear2(n, x, ldx, MVG_M(sqrt)(MVG_EPS))) return MVG_EDEGENERATE;
    m = 2 * n < 12 ? 12 : 2 * n;
    mark = mvg_arena_mark(ws);
    if ((st = dlt_plan(m, ws, &A, &V)) != MVG_OK) { mvg_arena_reset(ws, mark); return st; }
    /* scatter of the normalized world points: coplanar if thin */
    memset(S, 0, sizeof S);
    for (i = 0; i < n; i++) {
        mvg_real q[3];
        tr3(T3, X + (size_t)i * ldX, q);
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) S[3 * j + k] += q[j] * q[k];
    }
    st = mvg_eig_jacobi(3, S, 3, w, NULL, 3, NULL, ws);
    if (st == MVG_OK && !(w[0] > MVG_EPS * w[2])) st = MVG_EDEGENERATE;
    if (st == MVG_OK) {
        memset(A, 0, (size_t)m * 12 * sizeof *A);
        for (i = 0; i < n; i++) {
            mvg_real q[3], u[2], *r0 = A + (size_t)(2 * i) * 12, *r1 = r0 + 12;
            tr3(T3, X + (size_t)i * ldX, q);
            tr2(T2, x + (size_t)i * ldx, u);
            for (k = 0; k < 4; k++) {
                mvg_real h = k < 3 ? q[k] : 1;
                r0[k] = h;     r0[8 + k] = -u[0] * h;   /* p1.X - u p3.X = 0 */
                r1[4 + k] = h; r1[8 + k] = -u[1] * h;   /* p2.X - v p3.X = 0 */
            }
        }
        st = mvg_svd(m, 12, A, 12, s, NULL, 12, V, 12, 0, ws);
    }
    if (st == MVG_OK && !(s[10] > 64 * MVG_EPS * s[0])) st = MVG_EDEGENERATE;
    if (st == MVG_OK) {
        for (j = 0; j < 12; j++) Pn[j] = V[j * 12 + 11];
        denorm_P(T2, T3, Pn, out);
        fix_sign(n, X, ldX, out);
        memcpy(P, out, sizeof out);
    }
    mvg_arena_reset(ws, mark);
    return st;
}

typedef struct res_ctx {
    int n, ldX, ldx;
    const mvg_real *X, *x;
    mvg_real T2[9], T3[16];
} res_ctx;

/* Residuals in normalized image units, scaled back to pixels by 1/s2. */
static int res_eval(void *c, const mvg_real *p, mvg_real *cost, mvg_real *JtJ, mvg_real *Jtr)
{
    const res_ctx *t = (const res_ctx *)c;
    mvg_real acc = 0, inv = 1 / t->T2[0];
    int i, a, b;
    if (JtJ) { memset(JtJ, 0, 144 * sizeof *JtJ); memset(Jtr, 0, 12 * sizeof *Jtr); }
    for (i = 0; i < t->n; i++) {
        mvg_real q[4], u[2], y[3], r[2], J[24];
        tr3(t->T3, t->X + (size_t)i * t->ldX, q);
        q[3] = 1;
        tr2(t->T2, t->x + (size_t)i * t->ldx, u);
        mvg__geom_proj(p, q, y);
        if (!(y[2] != 0)) return 1;
        r[0] = (y[0] / y[2] - u[0]) * inv;
        r[1] = (y[1] / y[2] - u[1]) * inv;
        acc += r[0] * r[0] + r[1] * r[1];
        if (!JtJ) continue;
        memset(J, 0, sizeof J);
        for (a = 0; a < 4; a++) {   /* d(y_k / w)/dP: rows k and 3 */
            J[a] = q[a] / y[2] * inv;
            J[8 + a] = -(y[0] / y[2]) * q[a] / y[2] * inv;
            J[12 + 4 + a] = q[a] / y[2] * inv;
            J[12 + 8 + a] = -(y[1] / y[2]) * q[a] / y[2] * inv;
        }
        for (a = 0; a < 12; a++) {
            if (J[a] == 0 && J[12 + a] == 0) continue;
            for (b = 0; b < 12; b++) JtJ[12 * a + b] += J[a] * J[b] + J[12 + a] * J[12 + b];
            Jtr[a] += J[a] * r[0] + J[12 + a] * r[1];
        }
    }
    if (JtJ) {
        /* gauge: the cost is invariant to the scale of P, so J^T J is
         * singular along p.  Adding tr(J^T J)/12 p p^T / |p|^2 makes the
         * step prefer directions orthogonal to p (a soft constraint on the
         * step only, the cost and gradient are unchanged). */
        mvg_real tr = 0, pp = 0;
        for (a = 0; a < 12; a++) { tr += JtJ[13 * a]; pp += p[a] * p[a]; }
        if (pp > 0)
            for (a = 0; a < 12; a++)
                for (b = 0; b < 12; b++) JtJ[12 * a + b] += tr / 12 * p[a] * p[b] / pp;
    }
    *cost = acc;
    return isfinite(acc) ? 0 : 1;
}

/* The allocation plan of mvg_resection_refine (and of its size query):
 * the small LM's scratch for 12 parameters. */
static mvg_status refine_plan(mvg_arena *ws, mvg_real **scratch)
{
    *scratch = mvg_arena_reals(ws, MVG_REFINE_LM_SCRATCH(12));
    return *scratch ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_resection_refine_workspace(void)
{
    mvg_arena a;
    mvg_real *scratch;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, refine_plan(&a, &scratch));
}

mvg_status mvg_resection_refine(int n, const mvg_real *X, int ldX, const mvg_real *x,
                                int ldx, mvg_real P[12], const mvg_refine_options *opt,
                                mvg_refine_report *rep, mvg_arena *ws)
{
    mvg_refine_options o;
    res_ctx c;
    mvg_real p[12], out[12], sgn = 0, *scratch;
    mvg_status st;
    size_t mark;
    int i;
    if (opt) o = *opt; else mvg_refine_options_default(&o);
    if (!P || !ws || !MVG__FINITE(P, 12) || !mvg__geom_refine_options_ok(&o) ||
        check_in(n, X, ldX, x, ldx) != MVG_OK)
        return MVG_EINVAL;
    if (n < 6) return MVG_EDEGENERATE;
    if ((st = mvg_normalize_2d(n, x, ldx, c.T2)) != MVG_OK) return st;
    if ((st = mvg_normalize_3d(n, X, ldX, c.T3)) != MVG_OK) return st;
    c.n = n; c.ldX = ldX; c.ldx = ldx; c.X = X; c.x = x;
    mark = mvg_arena_mark(ws);
    if (refine_plan(ws, &scratch) != MVG_OK) { mvg_arena_reset(ws, mark); return MVG_ENOMEM; }
    norm_P(c.T2, c.T3, P, p);
    mvg__geom_unit(12, p);
    st = mvg_refine_lm_small(12, p, res_eval, &c, &o, rep, scratch);
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK && st != MVG_ECALLBACK) return st;
    denorm_P(c.T2, c.T3, p, out);
    mvg__geom_unit(12, out);
    for (i = 0; i < 12; i++) sgn += out[i] * P[i];   /* keep the caller's sign */
    if (sgn < 0)
        for (i = 0; i < 12; i++) out[i] = -out[i];
    memcpy(P, out, sizeof out);
    return st;
}

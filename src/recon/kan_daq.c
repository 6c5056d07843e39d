/* src/recon/kan_daq.c - Euclidean upgrading by the dual absolute quadric,
 * Kanatani §4.3-4.4 and Appendix A (A.1-A.6): the modified Seo-Heyden
 * scheme with zero skew, unit aspect ratio and per-view f, u0, v0. */
#include "mvg/daq.h"
#include "mvg/eig.h"
#include "mvg/svd.h"
#include "mvg/lu.h"
#include "mvg/lm.h"
#include "mvg/mat3.h"
#include <limits.h>
#include <string.h>
#include "recon_internal.h"

#define SQRT2 MVG_R(1.41421356237309504880)


void mvg_daq_options_default(mvg_daq_options *o)
{
    if (!o) return;
    o->f0 = MVG_R(1000.0);
    o->u0 = 0;
    o->v0 = 0;
    o->tol = MVG_R(100.0) * MVG_EPS * MVG_EPS;
    o->max_iter = 100;
    o->polish = 1;
    o->rel_tol = MVG_R(0.01);
    o->progress = NULL;
    o->progress_user = NULL;
}

static int vok_in(const mvg_projective *pr, int k) { return !pr->view_ok || pr->view_ok[k]; }
static int pok_in(const mvg_projective *pr, int j) { return !pr->point_ok || pr->point_ok[j]; }

/* Sizes, pointers, finiteness of pr, t and out (shared by both entries). */
static mvg_status daq_check(const mvg_projective *pr, const mvg_tracks *t,
                            const mvg_daq_result *out)
{
    int k, j;
    if (!pr || !out || pr->n_views < 1 || pr->n_points < 0 || !pr->P ||
        (pr->n_points > 0 && !pr->X) || pr->ref_view < -1 || pr->ref_view >= pr->n_views)
        return MVG_EINVAL;
    if (out->n_views != pr->n_views || out->n_points != pr->n_points || !out->K || !out->R ||
        !out->t || !out->view_ok || (pr->n_points > 0 && (!out->X || !out->point_ok)))
        return MVG_EINVAL;
    for (k = 0; k < pr->n_views; k++)
        if (vok_in(pr, k) && !mvg_all_finite(pr->P + 12 * (size_t)k, 12)) return MVG_EINVAL;
    for (j = 0; j < pr->n_points; j++)
        if (pok_in(pr, j) && !mvg_all_finite(pr->X + 4 * (size_t)j, 4)) return MVG_EINVAL;
    if (t) {
        if (t->n_views != pr->n_views || t->n_tracks != pr->n_points || t->n_obs < 0 ||
            (t->n_obs > 0 && !t->obs))
            return MVG_EINVAL;
        for (k = 0; k < t->n_obs; k++) {
            const mvg_obs *ob = &t->obs[k];
            if (ob->view < 0 || ob->view >= t->n_views || ob->track < 0 ||
                ob->track >= t->n_tracks || !(MVG_M(fabs)(ob->x) <= MVG_REAL_MAX) ||
                !(MVG_M(fabs)(ob->y) <= MVG_REAL_MAX))
                return MVG_EINVAL;
        }
    }
    return MVG_OK;
}

/* ------------------------------------------------------------ A.5, A.6 */

/* Scratch of the motion step: a full result plus H^-1 and the view mask. */
typedef struct daq_scratch {
    mvg_daq_result r;
    mvg_real *Hinv;           /* 16 */
    unsigned char *vin;       /* [n] views to estimate */
} daq_scratch;

/* The motion step's part of the plans of mvg_daq_motion and mvg_daq: the
 * scratch above (K, R: 9 nv; t: 3 nv; X: 3 np; H^-1; the view, point and
 * estimate masks in one block), then room for the LU inverse of H and the
 * 3 x 3 SVDs of the rotations (daq_motion_core), one after another. */
static mvg_status daq_scratch_plan(daq_scratch *s, int nv, int np, mvg_arena *ws)
{
    size_t nvs = (size_t)nv, nps = (size_t)np;
    mvg_status st;
    s->r.n_views = nv;
    s->r.n_points = np;
    s->r.K = mvg_arena_reals(ws, mvg_size_mul(9, nvs));
    s->r.R = mvg_arena_reals(ws, mvg_size_mul(9, nvs));
    s->r.t = mvg_arena_reals(ws, mvg_size_mul(3, nvs));
    s->r.X = mvg_arena_reals(ws, mvg_size_mul(3, nps));
    s->Hinv = mvg_arena_reals(ws, 16);
    s->r.view_ok = (unsigned char *)mvg_arena_alloc(ws, mvg_size_add(mvg_size_mul(2, nvs), nps));
    if (!s->r.K || !s->r.R || !s->r.t || !s->r.X || !s->Hinv || !s->r.view_ok)
        return MVG_ENOMEM;
    s->r.point_ok = s->r.view_ok + nv;
    s->vin = s->r.point_ok + np;
    if ((st = mvg_arena_need(ws, mvg_lu_workspace(4))) != MVG_OK) return st;
    return mvg_arena_need(ws, mvg_svd_workspace(3, 3, 0));
}

static void daq_copy_out(const mvg_daq_result *s, mvg_daq_result *out)
{
    size_t nv = (size_t)s->n_views, np = (size_t)s->n_points;
    memcpy(out->H, s->H, sizeof out->H);
    memcpy(out->K, s->K, 9 * nv * sizeof(mvg_real));
    memcpy(out->R, s->R, 9 * nv * sizeof(mvg_real));
    memcpy(out->t, s->t, 3 * nv * sizeof(mvg_real));
    memcpy(out->view_ok, s->view_ok, nv);
    if (np) {
        memcpy(out->X, s->X, 3 * np * sizeof(mvg_real));
        memcpy(out->point_ok, s->point_ok, np);
    }
}

/* 1 if K is upper triangular with K33 = 1 and a regular diagonal */
static int k_valid(const mvg_real K[9])
{
    return mvg_all_finite(K, 9) && K[3] == 0 && K[6] == 0 && K[7] == 0 && K[8] == 1 &&
           K[0] != 0 && K[4] != 0;
}

/* Camera depth sign of point X in view k of s: sgn(Z^c) (88) */
static int depth_sign(const mvg_daq_result *s, int k, int j)
{
    const mvg_real *R = s->R + 9 * (size_t)k, *X = s->X + 3 * (size_t)j;
    mvg_real z = R[6] * X[0] + R[7] * X[1] + R[8] * X[2] + s->t[3 * (size_t)k + 2];
    return z > 0 ? 1 : (z < 0 ? -1 : 0);
}

/* A.5 and A.6 into s->r for the views in s->vin: H given in s->r.H, K in
 * s->r.K (per view).  *sgnsum = sum of sgn(Z^c) after the choice. */
static mvg_status daq_motion_core(const mvg_projective *pr, const mvg_tracks *t, daq_scratch *s,
                                  int *mirrored, int *sgnsum, mvg_arena *ws)
{
    mvg_daq_result *r = &s->r;
    int nv = pr->n_views, np = pr->n_points, k, j, l, i, ref = -1, nvok = 0, npok = 0;
    long sum = 0;
    mvg_status st;
    mvg_real c[3] = {0, 0, 0}, rho = 0;

    st = mvg_lu_inverse(4, r->H, 4, s->Hinv, 4, ws);
    if (st != MVG_OK) return st;
    if (!mvg_all_finite(s->Hinv, 16)) return MVG_ESINGULAR;
    /* cameras: K^-1 P~ H scaled, signed (86), orthonormalized (87) */
    for (k = 0; k < nv; k++) {
        const mvg_real *P = pr->P + 12 * (size_t)k;
        mvg_real Pb[12], Ki[9], M[12], A[9], sv[3], U[9], V[9], d, sc;
        mvg_real *R = r->R + 9 * (size_t)k, *tk = r->t + 3 * (size_t)k;
        r->view_ok[k] = 0;
        for (l = 0; l < 9; l++) R[l] = (l % 4 == 0) ? 1 : 0;
        for (l = 0; l < 3; l++) tk[l] = 0;
        if (!s->vin[k]) continue;
        for (i = 0; i < 3; i++)                        /* P_bar = P~ H (85) */
            for (l = 0; l < 4; l++)
                Pb[4 * i + l] = P[4 * i] * r->H[l] + P[4 * i + 1] * r->H[4 + l] +
                                P[4 * i + 2] * r->H[8 + l] + P[4 * i + 3] * r->H[12 + l];
        if (mvg_inv3(r->K + 9 * (size_t)k, Ki) != MVG_OK) continue;
        for (i = 0; i < 3; i++)
            for (l = 0; l < 4; l++)
                M[4 * i + l] = Ki[3 * i] * Pb[l] + Ki[3 * i + 1] * Pb[4 + l] + Ki[3 * i + 2] * Pb[8 + l];
        for (i = 0; i < 3; i++)
            for (l = 0; l < 3; l++) A[3 * i + l] = M[4 * i + l];
        d = mvg_det3(A);
        sc = 0;
        for (l = 0; l < 3; l++)
            sc += MVG_M(sqrt)(A[l] * A[l] + A[3 + l] * A[3 + l] + A[6 + l] * A[6 + l]);
        sc /= 3;
        if (!(d != 0) || !(sc > 0) || !(MVG_M(fabs)(d) > MVG_R(1e3) * MVG_EPS * sc * sc * sc))
            continue;
        sc = (d > 0 ? 1 : -1) / sc;                    /* mean norm 1, det > 0 (86) */
        for (l = 0; l < 12; l++) M[l] *= sc;
        for (i = 0; i < 3; i++)
            for (l = 0; l < 3; l++) A[3 * i + l] = M[4 * i + l];
        st = mvg_svd(3, 3, A, 3, sv, U, 3, V, 3, 0, ws);
        if (st == MVG_ENOMEM) return st;
        if (st != MVG_OK) continue;
        for (i = 0; i < 3; i++)                        /* R = U V^T (87) */
            for (l = 0; l < 3; l++)
                R[3 * i + l] = U[3 * i] * V[3 * l] + U[3 * i + 1] * V[3 * l + 1] +
                               U[3 * i + 2] * V[3 * l + 2];
        if (mvg_det3(R) <= 0) continue;
        for (i = 0; i < 3; i++) tk[i] = M[4 * i + 3];
        r->view_ok[k] = 1;
        nvok++;
    }
    /* points: X_bar = H^-1 X~ (85), inhomogeneous (13) */
    for (j = 0; j < np; j++) {
        const mvg_real *Xt = pr->X + 4 * (size_t)j;
        mvg_real Xb[4], nn = 0;
        mvg_real *X = r->X + 3 * (size_t)j;
        r->point_ok[j] = 0;
        X[0] = X[1] = X[2] = 0;
        if (!pok_in(pr, j)) continue;
        for (i = 0; i < 4; i++) {
            Xb[i] = s->Hinv[4 * i] * Xt[0] + s->Hinv[4 * i + 1] * Xt[1] +
                    s->Hinv[4 * i + 2] * Xt[2] + s->Hinv[4 * i + 3] * Xt[3];
            nn += Xb[i] * Xb[i];
        }
        nn = MVG_M(sqrt)(nn);
        if (!(MVG_M(fabs)(Xb[3]) > MVG_R(1e3) * MVG_EPS * nn)) continue;   /* at infinity */
        for (i = 0; i < 3; i++) X[i] = Xb[i] / Xb[3];
        r->point_ok[j] = 1;
        npok++;
    }
    if (nvok == 0 || npok == 0) return MVG_EDEGENERATE;
    /* mirror image (89), summed over every observation (A.6: "theoretically
     * we should require" the sum over all views) */
    if (t) {
        for (l = 0; l < t->n_obs; l++) {
            k = t->obs[l].view;
            j = t->obs[l].track;
            if (r->view_ok[k] && r->point_ok[j]) sum += depth_sign(r, k, j);
        }
    } else {
        for (k = 0; k < nv; k++)
            for (j = 0; j < np; j++)
                if (r->view_ok[k] && r->point_ok[j]) sum += depth_sign(r, k, j);
    }
    *mirrored = 0;
    if (sum < 0) {
        for (j = 0; j < 3 * np; j++) r->X[j] = -r->X[j];
        for (k = 0; k < 3 * nv; k++) r->t[k] = -r->t[k];
        sum = -sum;
        *mirrored = 1;
    }
    *sgnsum = (int)sum;
    /* frame of the reference view: X' = R0 X + t0, R' = R R0^T,
     * t' = t - R' t0; then unit RMS spread of the points */
    ref = pr->ref_view >= 0 && r->view_ok[pr->ref_view] ? pr->ref_view : -1;
    for (k = 0; k < nv && ref < 0; k++)
        if (r->view_ok[k]) ref = k;
    {
        mvg_real R0[9], t0[3], RT[9];
        memcpy(R0, r->R + 9 * (size_t)ref, sizeof R0);
        memcpy(t0, r->t + 3 * (size_t)ref, sizeof t0);
        mvg_transpose3(R0, RT);
        for (j = 0; j < np; j++) {
            mvg_real y[3];
            if (!r->point_ok[j]) continue;
            mvg_mul3v(R0, r->X + 3 * (size_t)j, y);
            for (i = 0; i < 3; i++) r->X[3 * (size_t)j + i] = y[i] + t0[i];
        }
        for (k = 0; k < nv; k++) {
            mvg_real Rn[9], y[3];
            if (!r->view_ok[k]) continue;
            mvg_mul3(r->R + 9 * (size_t)k, RT, Rn);
            mvg_mul3v(Rn, t0, y);
            memcpy(r->R + 9 * (size_t)k, Rn, sizeof Rn);
            for (i = 0; i < 3; i++) r->t[3 * (size_t)k + i] -= y[i];
        }
        for (i = 0; i < 9; i++) r->R[9 * (size_t)ref + i] = (i % 4 == 0) ? 1 : 0;
        for (i = 0; i < 3; i++) r->t[3 * (size_t)ref + i] = 0;
    }
    for (j = 0; j < np; j++)
        if (r->point_ok[j])
            for (i = 0; i < 3; i++) c[i] += r->X[3 * (size_t)j + i];
    for (i = 0; i < 3; i++) c[i] /= (mvg_real)npok;
    for (j = 0; j < np; j++)
        if (r->point_ok[j])
            for (i = 0; i < 3; i++) {
                mvg_real d = r->X[3 * (size_t)j + i] - c[i];
                rho += d * d;
            }
    rho = MVG_M(sqrt)(rho / (mvg_real)npok);
    if (rho > 0) {
        for (j = 0; j < 3 * np; j++) r->X[j] /= rho;
        for (k = 0; k < 3 * nv; k++) r->t[k] /= rho;
    }
    return MVG_OK;
}

/* The allocation plan of mvg_daq_motion (and of its size query) is
 * daq_scratch_plan. */
size_t mvg_daq_motion_workspace(int n_views, int n_points)
{
    mvg_arena a;
    daq_scratch s;
    if (n_views < 1 || n_points < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, daq_scratch_plan(&s, n_views, n_points, &a));
}

mvg_status mvg_daq_motion(const mvg_projective *pr, const mvg_tracks *t,
                          const mvg_real H[16], const mvg_real *K, int k_stride,
                          mvg_daq_result *out, int *mirrored, mvg_arena *ws)
{
    daq_scratch s;
    size_t mark;
    int k, mir = 0, sgn = 0;
    mvg_status st;
    if (!ws || !H || !K || (k_stride != 0 && k_stride != 9)) return MVG_EINVAL;
    st = daq_check(pr, t, out);
    if (st != MVG_OK) return st;
    if (!mvg_all_finite(H, 16)) return MVG_EINVAL;
    for (k = 0; k < (k_stride ? pr->n_views : 1); k++)
        if (!k_valid(K + (size_t)k_stride * (size_t)k)) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if ((st = daq_scratch_plan(&s, pr->n_views, pr->n_points, ws)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    memcpy(s.r.H, H, sizeof s.r.H);
    for (k = 0; k < pr->n_views; k++) {
        memcpy(s.r.K + 9 * (size_t)k, K + (size_t)k_stride * (size_t)k, 9 * sizeof(mvg_real));
        s.vin[k] = (unsigned char)vok_in(pr, k);
    }
    st = daq_motion_core(pr, t, &s, &mir, &sgn, ws);
    if (st == MVG_OK) {
        daq_copy_out(&s.r, out);
        if (mirrored) *mirrored = mir;
    }
    mvg_arena_reset(ws, mark);
    return st;
}

/* ------------------------------------------------------------ A.1-A.4 */

/* The allocation plan of mvg_daq (and of its size query): the conditioned
 * cameras Pc and the stacked Q (12 nv each), one block kf for K, K^
 * (3 nv each), gamma, W, J, J^, the sort buffer and gamma^ (nv each), one
 * block A for A, A-dagger, V, w (256 + 100 + 100 + 10), the used views
 * idx (nv), the motion step's scratch and room (daq_scratch_plan), then
 * room for the SVD of Q (3 nv x 4 at most), the eigen-decompositions
 * (10 x 10, 4 x 4) and the polish's small LM (12 unknowns), one after
 * another. */
static mvg_status daq_plan(int nv, int np, mvg_arena *ws, mvg_real **Pc, mvg_real **Qs,
                           mvg_real **kf, mvg_real **A, int **idx, daq_scratch *s)
{
    size_t m = (size_t)nv;
    mvg_status st;
    *Pc = mvg_arena_reals(ws, mvg_size_mul(12, m));
    *Qs = mvg_arena_reals(ws, mvg_size_mul(12, m));
    *kf = mvg_arena_reals(ws, mvg_size_mul(12, m));
    *A = mvg_arena_reals(ws, 466);
    *idx = mvg_arena_ints(ws, m);
    if (!*Pc || !*Qs || !*kf || !*A || !*idx) return MVG_ENOMEM;
    if ((st = daq_scratch_plan(s, nv, np, ws)) != MVG_OK) return st;
    if (nv > INT_MAX / 3) return MVG_EINVAL;
    if ((st = mvg_arena_need(ws, mvg_svd_workspace(3 * nv, 4, 0))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_eig_workspace(10))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_eig_workspace(4))) != MVG_OK)
        return st;
    return mvg_arena_need(ws, mvg_lm_small_workspace(12));
}

size_t mvg_daq_workspace(int n_views, int n_points)
{
    mvg_arena a;
    daq_scratch s;
    mvg_real *Pc, *Qs, *kf, *A;
    int *idx;
    if (n_views < 1 || n_points < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, daq_plan(n_views, n_points, &a, &Pc, &Qs, &kf, &A, &idx, &s));
}

/* Lower median of n values (sorted copy in buf) (83). */
static mvg_real median_lower(int n, const mvg_real *x, mvg_real *buf)
{
    int i, j;
    for (i = 0; i < n; i++) {
        mvg_real v = x[i];
        for (j = i; j > 0 && buf[j - 1] > v; j--) buf[j] = buf[j - 1];
        buf[j] = v;
    }
    return buf[(n - 1) / 2];
}

/* Q = gamma K^-1 P for K = [f 0 u; 0 f v; 0 0 1] (78) */
static void q_of(const mvg_real *kf, mvg_real gam, const mvg_real P[12], mvg_real Q[12])
{
    int l;
    for (l = 0; l < 4; l++) {
        Q[l] = gam * (P[l] - kf[1] * P[8 + l]) / kf[0];
        Q[4 + l] = gam * (P[4 + l] - kf[2] * P[8 + l]) / kf[0];
        Q[8 + l] = gam * P[8 + l];
    }
}

/* A += W sum_m E_m (x) E_m with E_1 = q1 q1^T - q2 q2^T (64), E_2 =
 * sym(q1 q2^T) (65), E_3 = sym(q2 q3^T) (66), E_4 = sym(q3 q1^T) (67): the
 * terms of (69) */
static void tensor_add(mvg_real A[256], const mvg_real Q[12], mvg_real W)
{
    mvg_real E[4][16];
    const mvg_real *q1 = Q, *q2 = Q + 4, *q3 = Q + 8;
    int i, j, m, p;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            E[0][4 * i + j] = q1[i] * q1[j] - q2[i] * q2[j];
            E[1][4 * i + j] = MVG_R(0.5) * (q1[i] * q2[j] + q2[i] * q1[j]);
            E[2][4 * i + j] = MVG_R(0.5) * (q2[i] * q3[j] + q3[i] * q2[j]);
            E[3][4 * i + j] = MVG_R(0.5) * (q3[i] * q1[j] + q1[i] * q3[j]);
        }
    for (m = 0; m < 4; m++)
        for (i = 0; i < 16; i++) {
            mvg_real a = W * E[m][i];
            if (a == 0) continue;
            for (p = 0; p < 16; p++) A[16 * i + p] += a * E[m][p];
        }
}

/* the index pairs of w (70) */
static const int PI_[10] = {0, 1, 2, 3, 0, 0, 0, 1, 1, 2};
static const int PJ_[10] = {0, 1, 2, 3, 1, 2, 3, 2, 3, 3};

/* Omega (70) from w; its eigenvalues sigma_1 >= ... >= sigma_4 signed
 * so that three are positive (73); H (79).  *bad = 1 when Omega is not
 * rank-3 semi-definite up to sign. */
static mvg_status omega_h(const mvg_real w[10], mvg_real Hc[16], mvg_real sg[4], int *bad,
                          mvg_arena *ws)
{
    mvg_real Om[16], U4[16], e4[4], hs[4], thr;
    int cols[4], a, i, l;
    mvg_status st;
    for (a = 0; a < 10; a++) {
        mvg_real wa = w[a] / (a < 4 ? 1 : SQRT2);
        Om[4 * PI_[a] + PJ_[a]] = wa;
        Om[4 * PJ_[a] + PI_[a]] = wa;
    }
    st = mvg_eig_jacobi(4, Om, 4, e4, U4, 4, NULL, ws);       /* step 7 */
    if (st != MVG_OK) return st;
    thr = MVG_R(100.0) * MVG_EPS *
          (MVG_M(fabs)(e4[0]) > MVG_M(fabs)(e4[3]) ? MVG_M(fabs)(e4[0]) : MVG_M(fabs)(e4[3]));
    *bad = 0;
    if (e4[1] > thr) {
        cols[0] = 3; cols[1] = 2; cols[2] = 1; cols[3] = 0;
        for (i = 0; i < 4; i++) sg[i] = e4[3 - i];
    } else if (e4[2] < -thr) {
        cols[0] = 0; cols[1] = 1; cols[2] = 2; cols[3] = 3;
        for (i = 0; i < 4; i++) sg[i] = -e4[i];
    } else {
        *bad = 1;
        return MVG_OK;
    }
    for (i = 0; i < 3; i++) hs[i] = MVG_M(sqrt)(sg[i]);       /* step 8 (79) */
    hs[3] = 1;
    for (i = 0; i < 4; i++)
        for (l = 0; l < 4; l++) Hc[4 * i + l] = hs[l] * U4[4 * i + cols[l]];
    return MVG_OK;
}

/* B = Q G (3x3) for the 4x3 G (row-major), C = B B^T */
static void bc_of(const mvg_real Q[12], const mvg_real G[12], mvg_real B[9], mvg_real C[9])
{
    int i, l;
    for (i = 0; i < 3; i++)
        for (l = 0; l < 3; l++)
            B[3 * i + l] = Q[4 * i] * G[l] + Q[4 * i + 1] * G[3 + l] + Q[4 * i + 2] * G[6 + l] +
                           Q[4 * i + 3] * G[9 + l];
    for (i = 0; i < 3; i++)
        for (l = 0; l < 3; l++)
            C[3 * i + l] = B[3 * i] * B[3 * l] + B[3 * i + 1] * B[3 * l + 1] + B[3 * i + 2] * B[3 * l + 2];
}

/* C = Q Omega Q^T with Omega of (73) = H diag(1,1,1,0) H^T (74) */
static void c_of(const mvg_real Q[12], const mvg_real Hc[16], mvg_real C[9])
{
    mvg_real G[12], B[9];
    int i, l;
    for (i = 0; i < 4; i++)
        for (l = 0; l < 3; l++) G[3 * i + l] = Hc[4 * i + l];
    bc_of(Q, G, B, C);
}

/* Step 9 for every view: F (80), J (81) (MVG_REAL_MAX for step 9c), the
 * updates (76), (82).  Returns the number of views updated. */
static int views_update(int m, mvg_real *kf, mvg_real *gam, const mvg_real *Pc,
                        const mvg_real Hc[16], mvg_real *J)
{
    int a, nused = 0;
    for (a = 0; a < m; a++) {
        mvg_real Q[12], C[9], F, du, dv, df, *kk = kf + 3 * a;
        q_of(kk, gam[a], Pc + 12 * (size_t)a, Q);
        c_of(Q, Hc, C);
        J[a] = MVG_REAL_MAX;                        /* step 9c */
        if (!(C[8] > 0)) continue;
        du = C[2] / C[8];
        dv = C[5] / C[8];
        F = (C[0] + C[4]) / C[8] - du * du - dv * dv;
        if (!(F > 0)) continue;
        df = MVG_M(sqrt)(MVG_R(0.5) * F);                       /* (76) */
        J[a] = (C[0] / C[8] - 1) * (C[0] / C[8] - 1) + (C[4] / C[8] - 1) * (C[4] / C[8] - 1) +
               2 * (C[1] * C[1] + C[5] * C[5] + C[6] * C[6]) / (C[8] * C[8]);   /* (81) */
        /* K <- K dK (82): [f 0 u; 0 f v][df 0 du; 0 df dv] */
        kk[1] += kk[0] * du;
        kk[2] += kk[0] * dv;
        kk[0] *= df;
        gam[a] /= MVG_M(sqrt)(C[8]);
        nused++;
    }
    return nused;
}

/* Residuals of zero skew and unit aspect ratio on C (3x3 symmetric) once
 * the best K update (76) is taken out: with d1 = c11 c33 - c13^2, d2 =
 * c22 c33 - c23^2, D = d1 + d2 (= 2 f'^2 c33^2), g1 = (d1 - d2) / D
 * (aspect) and g2 = 2 (c12 c33 - c13 c23) / D (skew); both 0 iff C ~ K'
 * K'^T with K' of the form (61).  With dC (9, may be NULL) the derivatives
 * of g1, g2 along dC.  0 when c33 <= 0 or D <= 0. */
static int skew_aspect(const mvg_real C[9], const mvg_real *dC, mvg_real g[2], mvg_real dg[2])
{
    mvg_real c33 = C[8], n1, n2, dd, dn1, dn2, ddd;
    if (!(c33 > 0)) return 0;
    n1 = C[0] * c33 - C[2] * C[2] - C[4] * c33 + C[5] * C[5];
    n2 = 2 * (C[1] * c33 - C[2] * C[5]);
    dd = C[0] * c33 - C[2] * C[2] + C[4] * c33 - C[5] * C[5];
    if (!(dd > 0)) return 0;
    g[0] = n1 / dd;
    g[1] = n2 / dd;
    if (!dC) return 1;
    dn1 = dC[0] * c33 + C[0] * dC[8] - 2 * C[2] * dC[2] - dC[4] * c33 - C[4] * dC[8] + 2 * C[5] * dC[5];
    dn2 = 2 * (dC[1] * c33 + C[1] * dC[8] - dC[2] * C[5] - C[2] * dC[5]);
    ddd = dC[0] * c33 + C[0] * dC[8] - 2 * C[2] * dC[2] + dC[4] * c33 + C[4] * dC[8] - 2 * C[5] * dC[5];
    dg[0] = dn1 / dd - n1 * ddd / (dd * dd);
    dg[1] = dn2 / dd - n2 * ddd / (dd * dd);
    return 1;
}

/* The polish's problem for the small LM: the views' data and weights. */
typedef struct polish_ctx {
    int m;
    const mvg_real *kf, *gam, *Pc, *W;
} polish_ctx;

/* mvg_lm_small_eval of the polish: C = 1/2 sum_k W_k (g1^2 + g2^2) over
 * the residuals of skew_aspect for C_k = Q_k G G^T Q_k^T, and on request
 * J^T W J and J^T W g (dC / dG_rc = q_r b_c^T + b_c q_r^T, q_r column r of
 * Q_k, b_c column c of B = Q_k G).  1 where a view has c33 <= 0 or D <= 0
 * (outside the domain: a rejected trial). */
static int polish_eval(void *user, const mvg_real *G, mvg_real *cost, mvg_real *N, mvg_real *gr)
{
    const polish_ctx *p = (const polish_ctx *)user;
    mvg_real c = 0;
    int a, b, i, l;
    if (N) {
        memset(N, 0, 144 * sizeof *N);
        memset(gr, 0, 12 * sizeof *gr);
    }
    for (a = 0; a < p->m; a++) {
        mvg_real Q[12], B[9], C[9], g[2], J1[12], J2[12];
        if (p->W[a] == 0) continue;
        q_of(p->kf + 3 * a, p->gam[a], p->Pc + 12 * (size_t)a, Q);
        bc_of(Q, G, B, C);
        if (!skew_aspect(C, NULL, g, NULL)) return 1;
        c += p->W[a] * (g[0] * g[0] + g[1] * g[1]);
        if (!N) continue;
        for (b = 0; b < 12; b++) {
            int r = b / 3, cc = b % 3;
            mvg_real dC[9], dg[2];
            for (i = 0; i < 3; i++)
                for (l = 0; l < 3; l++)
                    dC[3 * i + l] = Q[4 * i + r] * B[3 * l + cc] + B[3 * i + cc] * Q[4 * l + r];
            skew_aspect(C, dC, g, dg);
            J1[b] = dg[0];
            J2[b] = dg[1];
        }
        for (i = 0; i < 12; i++) {
            gr[i] += p->W[a] * (g[0] * J1[i] + g[1] * J2[i]);
            for (b = 0; b < 12; b++) N[12 * i + b] += p->W[a] * (J1[i] * J1[b] + J2[i] * J2[b]);
        }
    }
    if (!isfinite(c)) return 1;
    *cost = MVG_R(0.5) * c;
    return 0;
}

/* renorm hook of the polish: G to unit norm (the scale of G is a gauge) */
static int polish_renorm(void *user, mvg_real *G)
{
    mvg_real nn = 0;
    int i;
    (void)user;
    for (i = 0; i < 12; i++) nn += G[i] * G[i];
    nn = MVG_M(sqrt)(nn);
    if (nn > 0)
        for (i = 0; i < 12; i++) G[i] /= nn;
    return 0;
}

/* Levenberg-Marquardt on the 2M equations of skew_aspect for C_k = Q_k G
 * G^T Q_k^T over the 4x3 G (the first three columns of H (79), so Omega
 * = G G^T stays rank-3 semi-definite (73)), from the G of the A.4
 * iteration, by the library's small LM (mvg_lm_small_solve: Hartley's
 * damping, Marquardt-scaled; stop at a relative cost drop of MVG_EPS).
 * Not in the paper: A.4 converges linearly, and slowly along the
 * principal points, which Omega absorbs to first order.  The residuals do
 * not change under G -> s G U (U orthogonal): the damping takes care of
 * those four directions; the renorm hook rescales every trial G to unit
 * norm.  *iters = steps taken.  G is left as it was when no step lowers
 * the cost or the start is outside the domain. */
static mvg_status daq_polish(int m, const mvg_real *kf, const mvg_real *gam, const mvg_real *Pc,
                             const mvg_real *W, mvg_real G[12], int *iters, mvg_arena *ws)
{
    polish_ctx p;
    mvg_lm_small_options o;
    mvg_lm_small_report r;
    mvg_status st;
    p.m = m; p.kf = kf; p.gam = gam; p.Pc = Pc; p.W = W;
    *iters = 0;
    polish_renorm(NULL, G);
    mvg_lm_small_options_default(&o);
    o.max_iter = 300;
    o.ftol = MVG_EPS;
    o.xtol = 0;                        /* only a step that cannot change G */
    o.renorm = polish_renorm;
    st = mvg_lm_small_solve(12, G, polish_eval, &p, &o, &r, ws);
    if (st == MVG_EDEGENERATE) return MVG_OK;      /* outside the domain: G kept */
    if (st != MVG_OK) return st;
    *iters = r.accepted;
    return MVG_OK;
}

/* Step 2 of A.4 for the m used views idx: K_k (61) from f0, u0, v0 (kf,
 * 3 per view), gamma_k normalizing K^-1 P~ (gam), unit weights W; the
 * frame conditioned by the SVD of the stacked normalized K^-1 P~ (Qs, 12 m
 * scratch): T = V S^-1 (4 x 4) and the conditioned cameras Pc = P~ T.
 * MVG_EDEGENERATE for a zero camera or a rank-deficient stack; the SVD's
 * status otherwise. */
static mvg_status daq_condition(const mvg_projective *pr, const mvg_daq_options *o, int m,
                                const int *idx, mvg_real *kf, mvg_real *gam, mvg_real *W,
                                mvg_real *Qs, mvg_real *Pc, mvg_real T[16], mvg_arena *ws)
{
    mvg_real sv[4], Vs[16];
    int a, i, l;
    mvg_status st;
    for (a = 0; a < m; a++) {
        mvg_real nn = 0, *q = Qs + 12 * (size_t)a;
        kf[3 * a] = o->f0;
        kf[3 * a + 1] = o->u0;
        kf[3 * a + 2] = o->v0;
        q_of(kf + 3 * a, 1, pr->P + 12 * (size_t)idx[a], q);
        for (l = 0; l < 12; l++) nn += q[l] * q[l];
        nn = MVG_M(sqrt)(nn);
        if (!(nn > 0)) return MVG_EDEGENERATE;
        gam[a] = 1 / nn;
        for (l = 0; l < 12; l++) q[l] *= gam[a];
        W[a] = 1;
    }
    st = mvg_svd(3 * m, 4, Qs, 4, sv, NULL, 1, Vs, 4, 0, ws);
    if (st != MVG_OK) return st;
    if (!(sv[3] > MVG_R(100.0) * MVG_EPS * (mvg_real)m * sv[0])) return MVG_EDEGENERATE;
    for (i = 0; i < 4; i++)
        for (l = 0; l < 4; l++) T[4 * i + l] = Vs[4 * i + l] / sv[l];     /* T = V S^-1 */
    for (a = 0; a < m; a++) {
        const mvg_real *P = pr->P + 12 * (size_t)idx[a];
        mvg_real *Pk = Pc + 12 * (size_t)a;
        for (i = 0; i < 3; i++)
            for (l = 0; l < 4; l++)
                Pk[4 * i + l] = P[4 * i] * T[l] + P[4 * i + 1] * T[4 + l] + P[4 * i + 2] * T[8 + l] +
                                P[4 * i + 3] * T[12 + l];
    }
    return MVG_OK;
}

/* The polish after the A.4 iteration: daq_polish from the best pass's G
 * (the first three columns of Hb, with its K kb and gamma gb, unit weights
 * on its valid views), Omega = G G^T, H (79), and K (76), (82) with J (81)
 * of the result (kf, gam, J, srt scratch).  The polished H, K, J replace
 * Hb, kb, Jb (and r's figures) when valid for most views. */
static mvg_status daq_polish_apply(int m, const mvg_real *Pc, mvg_real *W, mvg_real *J,
                                   mvg_real *srt, mvg_real *kf, mvg_real *gam, mvg_real *kb,
                                   const mvg_real *gb, mvg_real *Jb, mvg_real Hb[16],
                                   mvg_daq_report *rp, mvg_arena *ws)
{
    mvg_real sg[4], jmed, G[12], Om[16], wc[10], Hc[16];
    int bad, nused, a, i, l;
    mvg_status st;
    for (a = 0; a < m; a++) W[a] = Jb[a] < MVG_REAL_MAX ? 1 : 0;
    for (i = 0; i < 4; i++)
        for (l = 0; l < 3; l++) G[3 * i + l] = Hb[4 * i + l];
    st = daq_polish(m, kb, gb, Pc, W, G, &rp->polish_iterations, ws);
    if (st != MVG_OK) return st;
    /* Omega = G G^T as w (70), then H (79) */
    for (i = 0; i < 4; i++)
        for (l = 0; l < 4; l++)
            Om[4 * i + l] = G[3 * i] * G[3 * l] + G[3 * i + 1] * G[3 * l + 1] + G[3 * i + 2] * G[3 * l + 2];
    for (a = 0; a < 10; a++) wc[a] = Om[4 * PI_[a] + PJ_[a]] * (a < 4 ? 1 : SQRT2);
    st = omega_h(wc, Hc, sg, &bad, ws);
    if (st != MVG_OK || bad) return st;
    /* K from the polished Omega (76), (82), then J (81) of the result: one
     * more update, whose J is the criterion */
    memcpy(kf, kb, 3 * (size_t)m * sizeof(mvg_real));
    memcpy(gam, gb, (size_t)m * sizeof(mvg_real));
    views_update(m, kf, gam, Pc, Hc, J);
    nused = views_update(m, kf, gam, Pc, Hc, J);
    jmed = median_lower(m, J, srt);
    /* J (81) measures the last K update, not the fit: A.4 creeping along a
     * slow direction has a small J far from the solution.  The polished
     * Omega is kept when it is valid for most views. */
    if (2 * nused > m) {
        memcpy(Hb, Hc, 16 * sizeof(mvg_real));
        memcpy(kb, kf, 3 * (size_t)m * sizeof(mvg_real));
        memcpy(Jb, J, (size_t)m * sizeof(mvg_real));
        memcpy(rp->omega_eig, sg, sizeof sg);
        rp->final_criterion = jmed;
        rp->n_views_used = nused;
        rp->polished = 1;
    }
    return MVG_OK;
}

/* The motion step's input in s from the result of A.4 (and the polish):
 * H = T Hb in the input frame, K of each used view from kb (identity for
 * the others), the views to estimate (a finite J). */
static void daq_motion_input(int nv, int m, const int *idx, const mvg_real T[16],
                             const mvg_real Hb[16], const mvg_real *kb, const mvg_real *Jb,
                             daq_scratch *s)
{
    int i, l, k, a;
    for (i = 0; i < 4; i++)
        for (l = 0; l < 4; l++)
            s->r.H[4 * i + l] = T[4 * i] * Hb[l] + T[4 * i + 1] * Hb[4 + l] +
                                T[4 * i + 2] * Hb[8 + l] + T[4 * i + 3] * Hb[12 + l];
    memset(s->vin, 0, (size_t)nv);
    for (k = 0; k < nv; k++) {
        mvg_real *K = s->r.K + 9 * (size_t)k;
        for (l = 0; l < 9; l++) K[l] = (l % 4 == 0) ? 1 : 0;
    }
    for (a = 0; a < m; a++) {
        mvg_real *K = s->r.K + 9 * (size_t)idx[a];
        K[0] = K[4] = kb[3 * a];
        K[2] = kb[3 * a + 1];
        K[5] = kb[3 * a + 2];
        s->vin[idx[a]] = Jb[a] < MVG_REAL_MAX;
    }
}

mvg_status mvg_daq_upgrade(const mvg_projective *pr, const mvg_tracks *t,
                           const mvg_daq_options *o, mvg_daq_result *out,
                           mvg_daq_report *rep, mvg_arena *ws)
{
    mvg_daq_options od;
    mvg_daq_report r;
    daq_scratch s;
    mvg_real *Pc, *Qs, *kf, *kb, *gam, *W, *J, *Jb, *srt, *A, *Ad, *V, *ev;
    mvg_real T[16], Hc[16], Hb[16], wc[10], wb[10], Jhat = MVG_REAL_MAX;
    mvg_real *gb;
    int *idx, nv, np, m = 0, a, b, k, pass, have = 0, nused_b = 0;
    size_t mark;
    mvg_status st;

    if (!ws) return MVG_EINVAL;
    st = daq_check(pr, t, out);
    if (st != MVG_OK) return st;
    if (!o) {
        mvg_daq_options_default(&od);
        o = &od;
    }
    if (!(o->f0 > 0) || !(o->f0 <= MVG_REAL_MAX) || !mvg_all_finite(&o->u0, 1) ||
        !mvg_all_finite(&o->v0, 1) || !(o->tol >= 0) || !(o->rel_tol >= 0) || !(o->rel_tol < 1) || o->max_iter < 1)
        return MVG_EINVAL;
    nv = pr->n_views;
    np = pr->n_points;
    memset(&r, 0, sizeof r);
    mark = mvg_arena_mark(ws);
    if ((st = daq_plan(nv, np, ws, &Pc, &Qs, &kf, &A, &idx, &s)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    kb = kf + 3 * nv;
    gam = kb + 3 * nv;
    W = gam + nv;
    J = W + nv;
    Jb = J + nv;
    srt = Jb + nv;
    gb = srt + nv;
    Ad = A + 256;
    V = Ad + 100;
    ev = V + 100;
    for (k = 0; k < nv; k++)
        if (vok_in(pr, k)) idx[m++] = k;
    if (m < 3) { st = MVG_EDEGENERATE; goto done; }   /* 4M >= 9 (Remark 17) */

    st = daq_condition(pr, o, m, idx, kf, gam, W, Qs, Pc, T, ws);
    if (st != MVG_OK) goto done;

    for (pass = 1; pass <= o->max_iter; pass++) {
        mvg_real sg[4], jmed;
        int nused, bad, slow;
        r.iterations = pass;
        /* steps 3-4: Q_k (78), the tensor A (69) */
        memset(A, 0, 256 * sizeof(mvg_real));
        for (a = 0; a < m; a++) {
            mvg_real Q[12];
            if (W[a] == 0) continue;
            q_of(kf + 3 * a, gam[a], Pc + 12 * (size_t)a, Q);
            tensor_add(A, Q, W[a]);
        }
        /* step 5: A-dagger (71) and its least eigenvector */
        for (a = 0; a < 10; a++)
            for (b = 0; b < 10; b++) {
                mvg_real ca = a < 4 ? 1 : SQRT2, cb = b < 4 ? 1 : SQRT2;
                Ad[10 * a + b] = ca * cb * A[16 * (4 * PI_[a] + PJ_[a]) + 4 * PI_[b] + PJ_[b]];
            }
        st = mvg_eig_jacobi(10, Ad, 10, ev, V, 10, NULL, ws);
        if (st != MVG_OK) goto done;
        for (a = 0; a < 10; a++) wc[a] = V[10 * a];
        /* steps 6-8: Omega (70), (73), H (79) */
        st = omega_h(wc, Hc, sg, &bad, ws);
        if (st != MVG_OK) goto done;
        if (bad) {
            if (!have) { st = MVG_EDEGENERATE; goto done; }
            r.termination = MVG_DAQ_BAD_OMEGA;
            break;
        }
        /* step 9 */
        nused = views_update(m, kf, gam, Pc, Hc, J);
        jmed = median_lower(m, J, srt);                                 /* (83) */
        if (o->progress && o->progress(o->progress_user, pass, jmed)) {
            st = MVG_ECALLBACK;
            goto done;
        }
        if (pass == 1) {
            r.initial_criterion = jmed;
            if (!(jmed < MVG_REAL_MAX)) { st = MVG_EDEGENERATE; goto done; }
        }
        if (jmed >= Jhat) {                                             /* step 12 */
            r.termination = MVG_DAQ_STALLED;
            break;
        }
        /* step 13 (and step 11's return): keep this pass; for the polish
         * also the K and gamma that gave its Q */
        slow = have && jmed > (1 - o->rel_tol) * Jhat;
        Jhat = jmed;
        have = 1;
        memcpy(Hb, Hc, sizeof Hb);
        memcpy(wb, wc, sizeof wb);
        memcpy(kb, kf, 3 * (size_t)m * sizeof(mvg_real));
        memcpy(gb, gam, (size_t)m * sizeof(mvg_real));
        memcpy(Jb, J, (size_t)m * sizeof(mvg_real));
        memcpy(r.omega_eig, sg, sizeof sg);
        nused_b = nused;
        if (jmed <= o->tol) {                                           /* step 11 */
            r.termination = MVG_DAQ_CONVERGED;
            break;
        }
        if (slow) {
            r.termination = MVG_DAQ_SLOW;
            break;
        }
        for (a = 0; a < m; a++)                                         /* (84) */
            W[a] = J[a] < MVG_REAL_MAX ? mvg_exp(-J[a] / jmed) : 0;
    }
    if (!r.termination) r.termination = MVG_DAQ_MAX_ITER;
    r.a4_criterion = Jhat;
    r.final_criterion = Jhat;
    r.n_views_used = nused_b;
    if (o->polish && r.termination != MVG_DAQ_CONVERGED) {
        st = daq_polish_apply(m, Pc, W, J, srt, kf, gam, kb, gb, Jb, Hb, &r, ws);
        if (st != MVG_OK) goto done;
    }

    daq_motion_input(nv, m, idx, T, Hb, kb, Jb, &s);
    st = daq_motion_core(pr, t, &s, &r.mirrored, &r.depth_sign_sum, ws);
    if (st != MVG_OK) goto done;
    if (t)
        r.rms = mvg__recon_rms(t, s.r.K, 9, s.r.R, s.r.t, s.r.X, s.r.view_ok, s.r.point_ok, NULL, NULL);
    daq_copy_out(&s.r, out);
    st = r.termination == MVG_DAQ_MAX_ITER ? MVG_ENOCONV : MVG_OK;
done:
    mvg_arena_reset(ws, mark);
    if (rep && (st == MVG_OK || st == MVG_ENOCONV || st == MVG_EDEGENERATE)) *rep = r;
    return st;
}

/* src/recon/recon_cheiral.c - quasi-affine reconstruction from the cheiral
 * inequalities by the margin LP (Hartley §9, eqs. (7) (8); mvg_lp_margin)
 * and the search over the region they bound (§9, §10 step 3). */
#include <string.h>
#include "mvg/recon.h"
#include "mvg/lp_margin.h"
#include "mvg/mat3.h"
#include "mvg/eig.h"
#include "mvg/chol.h"
#include "recon_internal.h"

/* Homogeneous centre of P = (A | p) with the sign convention of (8):
 * C = (-adj(A) p, det A), so (v^T 1) C = det A - v^T adj(A) p = (1 + t^T v)
 * det A = det A'.  No normalization. */
static void cheiral_centre(const mvg_real P[12], mvg_real C[4])
{
    mvg_real A[9], adj[9], p[3];
    int r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++) A[3 * r + c] = P[4 * r + c];
        p[r] = P[4 * r + 3];
    }
    mvg_adj3(A, adj);
    for (r = 0; r < 3; r++) C[r] = -(adj[3 * r] * p[0] + adj[3 * r + 1] * p[1] + adj[3 * r + 2] * p[2]);
    C[3] = mvg_det3(A);
}

static mvg_real norm4(const mvg_real x[4])
{
    return MVG_M(sqrt)(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
}

static int tracks_match(const mvg_tracks *t, const mvg_projective *pr)
{
    return t && t->n_views == pr->n_views && t->n_tracks == pr->n_points && t->n_obs >= 0 &&
           (t->n_obs == 0 || t->obs);
}

/* The allocation plan of mvg_recon_quasi_affine (and of its size query):
 * the view and point signs eps (nv), eta (np), their votes (nv + np), the
 * LP rows A ((nv + np) x 4) and the conflict flags (np + 1), then room for
 * the margin LP on up to nv + np rows (MVG_EINVAL past its row limit). */
static mvg_status qa_plan(int nv, int np, mvg_arena *ws, int **eps, int **eta, int **vote,
                          mvg_real **A, unsigned char **bad)
{
    size_t rows = (size_t)nv + (size_t)np;
    if (rows > (size_t)MVG_LP_MARGIN_NMAX) return MVG_EINVAL;
    *eps = mvg_arena_ints(ws, (size_t)nv);
    *eta = mvg_arena_ints(ws, (size_t)np);
    *vote = mvg_arena_ints(ws, rows);
    *A = mvg_arena_reals(ws, mvg_size_mul(rows, 4));
    *bad = (unsigned char *)mvg_arena_alloc(ws, (size_t)np + 1);
    if (!*eps || !*eta || !*vote || !*A || !*bad) return MVG_ENOMEM;
    return mvg_arena_need(ws, mvg_lp_margin_workspace((int)rows, 4));
}

size_t mvg_recon_quasi_affine_workspace(int n_views, int n_points, int n_obs)
{
    mvg_arena a;
    mvg_real *A;
    int *eps, *eta, *vote;
    unsigned char *bad;
    if (n_views < 1 || n_points < 0 || n_obs < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, qa_plan(n_views, n_points, &a, &eps, &eta, &vote, &A, &bad));
}

/* *w = w_ij = (P_i X_j)_3 of observation k and 1, or 0 (*w = 0) when the
 * observation does not count (its view or point out of range or not
 * estimated) */
static int cheiral_w(const mvg_tracks *t, const mvg_projective *pr, int k, mvg_real *w)
{
    int vi = t->obs[k].view, pj = t->obs[k].track;
    const mvg_real *P, *X;
    *w = 0;
    if (vi < 0 || vi >= pr->n_views || pj < 0 || pj >= pr->n_points) return 0;
    if (!MVG__VIEW_OK(pr, vi) || !MVG__POINT_OK(pr, pj)) return 0;
    P = pr->P + 12 * vi;
    X = pr->X + 4 * pj;
    *w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3];
    return 1;
}

/* One vote round.  to_points: eta_j from the views (else eps_i from the
 * points); only_unknown: assign only slots still 0.  Returns assignments. */
static int cheiral_vote(const mvg_tracks *t, const unsigned char *sel, const mvg_projective *pr,
                        int *eps, int *eta, int *vote, int to_points, int only_unknown)
{
    int n = to_points ? pr->n_points : pr->n_views, k, changed = 0;
    int *dst = to_points ? eta : eps;
    const int *src = to_points ? eps : eta;
    for (k = 0; k < n; k++) vote[k] = 0;
    for (k = 0; k < t->n_obs; k++) {
        mvg_real w;
        int a, b;
        if (sel && !sel[k]) continue;
        (void)cheiral_w(t, pr, k, &w);
        a = to_points ? t->obs[k].track : t->obs[k].view;
        b = to_points ? t->obs[k].view : t->obs[k].track;
        if (w == 0 || src[b] == 0) continue;
        if (only_unknown && dst[a] != 0) continue;
        vote[a] += w > 0 ? src[b] : -src[b];
    }
    for (k = 0; k < n; k++) {
        int sgn = vote[k] > 0 ? 1 : (vote[k] < 0 ? -1 : 0);
        if (sgn == 0 || dst[k] == sgn) continue;
        if (!to_points && k == pr->ref_view) continue;   /* gauge: eps_ref = 1 */
        dst[k] = sgn;
        changed++;
    }
    return changed;
}

/* eps_i, eta_j with eps_i eta_j w_ij > 0 (Hartley §9): propagation from the
 * reference view, then two majority rounds; returns the number of
 * observations left with eps eta w <= 0 */
static int cheiral_signs(const mvg_tracks *t, const unsigned char *sel, const mvg_projective *pr,
                         int *eps, int *eta, int *vote, unsigned char *bad)
{
    int i, j, k, round, conflicts = 0;
    for (i = 0; i < pr->n_views; i++) eps[i] = 0;
    for (j = 0; j < pr->n_points; j++) eta[j] = 0;
    eps[pr->ref_view] = 1;
    for (round = 0; round < pr->n_views + pr->n_points + 1; round++) {
        int c = cheiral_vote(t, sel, pr, eps, eta, vote, 1, 1);
        c += cheiral_vote(t, sel, pr, eps, eta, vote, 0, 1);
        if (c == 0) break;
    }
    for (round = 0; round < 2; round++) {
        cheiral_vote(t, sel, pr, eps, eta, vote, 1, 0);
        cheiral_vote(t, sel, pr, eps, eta, vote, 0, 0);
    }
    for (i = 0; i < pr->n_views; i++)
        if (eps[i] == 0) eps[i] = 1;
    for (j = 0; j < pr->n_points; j++) {
        if (eta[j] == 0) eta[j] = 1;
        bad[j] = 0;
    }
    for (k = 0; k < t->n_obs; k++) {
        mvg_real w;
        int vi = t->obs[k].view, pj = t->obs[k].track;
        if (sel && !sel[k]) continue;
        if (!cheiral_w(t, pr, k, &w)) continue;
        if (!((mvg_real)(eps[vi] * eta[pj]) * w > 0)) {
            conflicts++;
            bad[pj] = 1;
        }
    }
    return conflicts;
}

mvg_status mvg_recon_quasi_affine(const mvg_tracks *t, mvg_projective *pr,
                                  mvg_real v[3], mvg_recon_cheiral_report *rep,
                                  mvg_arena *ws)
{
    return mvg__recon_quasi_affine_sel(t, NULL, pr, v, rep, ws);
}

mvg_status mvg__recon_quasi_affine_sel(const mvg_tracks *t, const unsigned char *sel,
                                       mvg_projective *pr, mvg_real v[3],
                                       mvg_recon_cheiral_report *rep, mvg_arena *ws)
{
    mvg_recon_cheiral_report r;
    mvg_lp_margin_report lr;
    mvg_real *A, x[4], dl;
    int *eps, *eta, *vote, nv, np, rows, i, j, k, sig, best, nbad = 0;
    unsigned char *bad;
    size_t mark;
    mvg_status st, lst[2];

    if (!t || !pr || !v || !ws) return MVG_EINVAL;
    st = mvg__recon_proj_check(pr);
    if (st != MVG_OK) return st;
    if (!tracks_match(t, pr)) return MVG_EINVAL;
    nv = pr->n_views;
    np = pr->n_points;
    memset(&r, 0, sizeof r);

    mark = mvg_arena_mark(ws);
    if ((st = qa_plan(nv, np, ws, &eps, &eta, &vote, &A, &bad)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }

    r.n_sign_conflicts = cheiral_signs(t, sel, pr, eps, eta, vote, bad);
    for (j = 0; j < np; j++)
        if (MVG__POINT_OK(pr, j)) nbad += bad[j];
    /* a point whose observed depths disagree in sign has no side of the
     * plane that suits all its views (an outlier, or heavy noise near a
     * camera's focal plane): its inequality (7) is left out rather than
     * letting one such point make the LP infeasible - unless that would
     * leave fewer than half the points */
    if (2 * nbad > np) nbad = 0;
    r.n_conflict_points = nbad;
    /* from here on pr is modified: same reconstruction, fixed signs */
    for (i = 0; i < nv; i++)
        if (MVG__VIEW_OK(pr, i) && eps[i] < 0)
            for (k = 0; k < 12; k++) pr->P[12 * i + k] = -pr->P[12 * i + k];
    for (j = 0; j < np; j++)
        if (MVG__POINT_OK(pr, j)) {
            mvg_real n = norm4(pr->X + 4 * j);
            if (n > 0)
                for (k = 0; k < 4; k++) pr->X[4 * j + k] *= (mvg_real)eta[j] / n;
        }

    /* the margin LP: maximize delta over (pi, delta) with a_r . pi >= delta,
     * |pi_k| <= 1, delta <= 1, a_r the rows below; pi = pi_3 (v^T, 1) */
    for (sig = 0; sig < 2; sig++) {
        mvg_real s = sig == 0 ? MVG_R(1.0) : MVG_R(-1.0);
        rows = 0;
        for (j = 0; j < np; j++) {                        /* (7) */
            if (!MVG__POINT_OK(pr, j) || (nbad && bad[j])) continue;
            for (k = 0; k < 4; k++) A[4 * rows + k] = pr->X[4 * j + k];
            rows++;
        }
        for (i = 0; i < nv; i++) {                        /* (8) */
            mvg_real C[4], n;
            if (!MVG__VIEW_OK(pr, i)) continue;
            cheiral_centre(pr->P + 12 * i, C);
            n = norm4(C);
            if (!(n > 0)) continue;
            for (k = 0; k < 4; k++) A[4 * rows + k] = s * C[k] / n;
            rows++;
        }
        memset(&lr, 0, sizeof lr);
        lst[sig] = mvg_lp_margin(rows, 4, A, 4, NULL, x, &dl, &lr, ws);
        r.n_rows = rows;
        r.lp_iterations[sig] = lr.iterations;
        r.margin[sig] = lst[sig] == MVG_OK ? dl : 0;
        /* a margin within the solver's tolerance proves nothing */
        r.feasible[sig] = lst[sig] == MVG_OK && dl > lr.tol && MVG_M(fabs)(x[3]) > 0;
        for (k = 0; k < 3; k++) r.v[sig][k] = r.feasible[sig] ? x[k] / x[3] : 0;
    }
    mvg_arena_reset(ws, mark);
    if (!r.feasible[0] && !r.feasible[1]) {
        r.chosen = -1;
        if (rep) *rep = r;
        if (lst[0] == MVG_ENOMEM || lst[1] == MVG_ENOMEM) return MVG_ENOMEM;
        if (lst[0] == MVG_ENOCONV && lst[1] == MVG_ENOCONV) return MVG_ENOCONV;
        return MVG_EINFEASIBLE;
    }
    best = r.feasible[0] && (!r.feasible[1] || r.margin[0] >= r.margin[1]) ? 0 : 1;
    r.chosen = best;
    for (k = 0; k < 3; k++) v[k] = r.v[best][k];
    if (rep) *rep = r;
    return MVG_OK;
}

/* ------------------------------------------------------- stage 4 search */

#define SEARCH_FALLBACK 8
/* the draws' stopping rule (mvg_recon_search, more than four views): this
 * many consecutive refines in the best candidate's basin */
#define SEARCH_AGREE 8

/* 1 when a and b are the same calibration for the search's stopping rule:
 * every entry within 1e-3 of b's k_v (the pipeline's test of distinct
 * finals) */
static int search_same_k(const mvg_real a[9], const mvg_real b[9])
{
    int k;
    for (k = 0; k < 9; k++)
        if (!(MVG_M(fabs)(a[k] - b[k]) <= MVG_R(1e-3) * b[4])) return 0;
    return 1;
}

/* the n entries of the report's list from src on copied to dst on (the
 * ranges may overlap) */
static void search_move(mvg_recon_search_report *r, int dst, int src, int n)
{
    memmove(r->kept_K[dst], r->kept_K[src], (size_t)n * sizeof r->kept_K[0]);
    memmove(r->kept_v[dst], r->kept_v[src], (size_t)n * sizeof r->kept_v[0]);
    memmove(&r->kept_cost[dst], &r->kept_cost[src], (size_t)n * sizeof r->kept_cost[0]);
}

/* insert a refined candidate into the report's list (sorted by cost) */
static void search_keep(mvg_recon_search_report *r, const mvg_real K[9], const mvg_real v[3],
                        mvg_real cost)
{
    int n = r->n_kept, i;
    if (n == MVG_RECON_SEARCH_KEEP) {
        if (cost >= r->kept_cost[n - 1]) return;
        n--;                                    /* the costliest goes */
    } else {
        r->n_kept++;
    }
    /* after every entry of no greater cost; entries i..n-1 move up one */
    for (i = n; i > 0 && r->kept_cost[i - 1] > cost; i--) {}
    search_move(r, i + 1, i, n - i);
    memcpy(r->kept_K[i], K, sizeof r->kept_K[i]);
    memcpy(r->kept_v[i], v, sizeof r->kept_v[i]);
    r->kept_cost[i] = cost;
}

/* A modulus start into the report's list: when it is full, the entry
 * given up is the costliest one whose K repeats a cheaper entry's (within
 * 1e-3 of k_v, the pipeline's test of distinct finals), so that the
 * distinct basins stay in the list; without such an entry, search_keep's
 * rule (the costliest goes). */
static void search_keep_distinct(mvg_recon_search_report *r, const mvg_real K[9], const mvg_real v[3],
                                 mvg_real cost)
{
    int i, j, k, drop = -1;
    if (r->n_kept < MVG_RECON_SEARCH_KEEP) {
        search_keep(r, K, v, cost);
        return;
    }
    for (i = r->n_kept - 1; i > 0 && drop < 0; i--)
        for (j = 0; j < i && drop < 0; j++) {
            mvg_real d = 0;
            for (k = 0; k < 9; k++)
                if (MVG_M(fabs)(r->kept_K[i][k] - r->kept_K[j][k]) > d)
                    d = MVG_M(fabs)(r->kept_K[i][k] - r->kept_K[j][k]);
            if (d <= MVG_R(1e-3) * r->kept_K[j][4]) drop = i;
        }
    if (drop >= 0) {
        search_move(r, drop, drop + 1, r->n_kept - drop - 1);
        r->n_kept--;
    }
    search_keep(r, K, v, cost);
}

/* K from C made positive definite (eigenvalues clipped at 1e-3 of the
 * largest), K33 = 1; 0 if C has no positive eigenvalue */
static int search_clip_k(const mvg_real C[9], mvg_real Kc[9], mvg_arena *ws)
{
    mvg_real w3[3], V3[9], Cc[9], wmax;
    int a, b, k;
    if (mvg_eig_jacobi(3, C, 3, w3, V3, 3, NULL, ws) != MVG_OK) return 0;
    wmax = w3[2];
    if (!(wmax > 0)) return 0;
    for (k = 0; k < 3; k++)
        if (w3[k] < MVG_R(1e-3) * wmax) w3[k] = MVG_R(1e-3) * wmax;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            Cc[3 * a + b] = V3[3 * a] * w3[0] * V3[3 * b] + V3[3 * a + 1] * w3[1] * V3[3 * b + 1] +
                            V3[3 * a + 2] * w3[2] * V3[3 * b + 2];
    if (mvg_chol_upper(3, Cc, 3, Kc, 3) != MVG_OK || !(Kc[8] > 0)) return 0;
    for (k = 0; k < 9; k++) Kc[k] /= Kc[8];
    Kc[3] = Kc[6] = Kc[7] = 0;
    Kc[8] = 1;
    return 1;
}

/* Stage 5 from (Kc, vc) (both overwritten); a success is kept in the
 * report's list (by search_keep_distinct when distinct, else search_keep)
 * and becomes the best if its eq. (5) is the lowest so far (cost out, may
 * be NULL).  The status of mvg_recon_p2e. */
static mvg_status search_refine_keep(const mvg_projective *pr, const mvg_recon_search_options *o,
                                     mvg_real Kc[9], mvg_real vc[3], mvg_recon_search_report *r,
                                     mvg_real bestK[9], mvg_real bestv[3], mvg_real *cost,
                                     int distinct, mvg_arena *ws)
{
    mvg_recon_p2e_report pre;
    int k;
    mvg_status st = mvg_recon_p2e(pr, &o->p2e, Kc, vc, &pre, ws);
    if (st != MVG_OK) return st;
    if (distinct) search_keep_distinct(r, Kc, vc, pre.final_cost);
    else search_keep(r, Kc, vc, pre.final_cost);
    if (pre.final_cost < r->best_cost) {
        r->best_cost = pre.final_cost;
        r->best = r->refined;
        for (k = 0; k < 9; k++) bestK[k] = Kc[k];
        for (k = 0; k < 3; k++) bestv[k] = vc[k];
    }
    r->refined++;
    if (cost) *cost = pre.final_cost;
    return MVG_OK;
}

static mvg_status search_refine(const mvg_projective *pr, const mvg_recon_search_options *o,
                                mvg_real Kc[9], mvg_real vc[3], mvg_recon_search_report *r,
                                mvg_real bestK[9], mvg_real bestv[3], mvg_real *cost,
                                mvg_arena *ws)
{
    return search_refine_keep(pr, o, Kc, vc, r, bestK, bestv, cost, 0, ws);
}

void mvg_recon_search_options_default(mvg_recon_search_options *o)
{
    if (!o) return;
    o->n_candidates = 32;
    o->max_tries = 5000;
    o->n_sweep = 3;
    o->seed = 1;
    /* in float the 64 paths are lost on Table-1 scenes (the true plane is a
     * singular root, the tracker's corrector cannot converge in 24 bits):
     * off by default there */
    o->modulus = sizeof(mvg_real) == 8 ? 1 : 0;
    mvg_recon_p2e_options_default(&o->p2e);
}

/* The allocation plan of the modulus starts (search_modulus), run after
 * search_plan's blocks: the roots (3 each) and their kinds, then room for
 * the enumeration, and for K from the plane, the clipping and stage 5
 * after it. */
static mvg_status modulus_plan(int nv, mvg_arena *ws, mvg_real **roots, int **kinds)
{
    mvg_status st;
    *roots = mvg_arena_reals(ws, 3 * MVG__MODULUS_PATHS);
    *kinds = mvg_arena_ints(ws, MVG__MODULUS_PATHS);
    if (!*roots || !*kinds) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg__recon_modulus_workspace())) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_recon_k_from_plane_workspace(nv))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_eig_workspace(3))) != MVG_OK)
        return st;
    return mvg_arena_need(ws, mvg_recon_p2e_workspace(nv));
}

static size_t modulus_workspace(int nv)
{
    mvg_arena a;
    mvg_real *roots;
    int *kinds;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, modulus_plan(nv, &a, &roots, &kinds));
}

/* mvg_recon_search's tables, in its arena instead of its frame (stages
 * 3-4 run far below the pipeline's arena peak, while their frames were on
 * the stack's worst chain): the report it fills (copied out at the end),
 * the options when none are given, the fallback planes (search_fb_keep)
 * and the sweep's copy of the kept candidates (search_sweep) */
typedef struct search_tab {
    mvg_recon_search_report r;
    mvg_recon_search_options od;
    mvg_real fb_v[3 * SEARCH_FALLBACK], fb_C[9 * SEARCH_FALLBACK], fb_score[SEARCH_FALLBACK];
    mvg_real swK[MVG_RECON_SEARCH_KEEP][9], swv[MVG_RECON_SEARCH_KEEP][3];
} search_tab;

/* The allocation plan of mvg_recon_search (and of its size query): its
 * tables (search_tab), the quasi-affine coordinates Z ((nv + np) x 3), then room for K from the
 * plane, the clipping eigen-decomposition and stage 5, run one after
 * another, and with three or more views (any three may be the estimated
 * ones) for the modulus starts after them. */
static mvg_status search_plan(int nv, int np, mvg_arena *ws, mvg_real **Z, search_tab **tab)
{
    mvg_status st;
    *tab = (search_tab *)mvg_arena_alloc(ws, sizeof(search_tab));
    *Z = mvg_arena_reals(ws, mvg_size_mul((size_t)nv + (size_t)np, 3));
    if (!*tab || !*Z) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_recon_k_from_plane_workspace(nv))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_eig_workspace(3))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_recon_p2e_workspace(nv))) != MVG_OK)
        return st;
    return nv >= 3 ? mvg_arena_need(ws, modulus_workspace(nv)) : MVG_OK;
}

size_t mvg_recon_search_workspace(int n_views, int n_points)
{
    mvg_arena a;
    mvg_real *Z;
    search_tab *tab;
    if (n_views < 1 || n_points < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, search_plan(n_views, n_points, &a, &Z, &tab));
}

/* The modulus starts (three views): every real or near-real root of the
 * modulus constraints inside the region 1 + w . Z_j > 0 (w = p - v0; Z the
 * nz quasi-affine coordinates of the points and centres, the first np_ok
 * the points), refined by stage 5 from K of the §8 system there (clipped C
 * when not positive definite).  MVG_OK or MVG_ENOMEM. */
static mvg_status search_modulus(const mvg_projective *pr, const mvg_real v0[3], const mvg_real *Z,
                                 int nz, int np_ok, const mvg_recon_search_options *o,
                                 mvg_recon_search_report *r, mvg_real bestK[9],
                                 mvg_real bestv[3], mvg_arena *ws)
{
    mvg__modulus_report mr;
    mvg_recon_kinf_info kinf;
    mvg_real *roots, s = 0;
    int *kinds, nroots = 0, j, k, m;
    size_t mark = mvg_arena_mark(ws);
    mvg_status st;
    if ((st = modulus_plan(pr->n_views, ws, &roots, &kinds)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* the length of the region: 1 / RMS |Z| over the points */
    for (j = 0; j < np_ok; j++) s += Z[3 * j] * Z[3 * j] + Z[3 * j + 1] * Z[3 * j + 1] + Z[3 * j + 2] * Z[3 * j + 2];
    s = MVG_M(sqrt)(s / (mvg_real)np_ok);
    s = s > 0 ? 1 / s : 1;
    st = mvg__recon_modulus(pr, v0, s, roots, kinds, &nroots, &mr, ws);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st == MVG_ENOMEM ? st : MVG_OK;
    }
    r->modulus_roots = nroots;
    r->modulus_lost = mr.n_failed;
    for (m = 0; m < nroots; m++) {
        mvg_real vc[3], Kc[9], w[3];
        for (k = 0; k < 3; k++) {
            vc[k] = roots[3 * m + k];
            w[k] = vc[k] - v0[k];
        }
        for (j = 0; j < nz; j++)
            if (!(1 + w[0] * Z[3 * j] + w[1] * Z[3 * j + 1] + w[2] * Z[3 * j + 2] > 0)) break;
        if (j < nz) continue;
        r->modulus_region++;
        st = mvg_recon_k_from_plane(pr, vc, Kc, &kinf, ws);
        if (st == MVG_ENOMEM) break;
        if (st == MVG_ENOTPD) {
            if (!search_clip_k(kinf.C, Kc, ws)) continue;
        } else if (st != MVG_OK) {
            continue;
        }
        st = search_refine_keep(pr, o, Kc, vc, r, bestK, bestv, NULL, 1, ws);
        if (st == MVG_ENOMEM) break;
        if (st == MVG_OK) r->modulus_refined++;
    }
    mvg_arena_reset(ws, mark);
    return st == MVG_ENOMEM ? st : MVG_OK;
}

/* the quasi-affine inhomogeneous coordinates zbar = Y[0:3] / ((v0 1) Y) of
 * the points and camera centres (every cheiral inequality then reads
 * w . zbar + 1 > 0 for the relative plane (w, 1)): out: Z (3 each; the
 * points first, *np_ok of them, then the centres), c the sum of the
 * points' (the caller divides); returns their number nz */
static int search_coords(const mvg_projective *pr, const mvg_real v0[3], mvg_real *Z,
                         mvg_real c[3], int *np_ok)
{
    int nz = 0, i, j, k;
    for (j = 0; j < pr->n_points; j++) {
        const mvg_real *X = pr->X + 4 * j;
        mvg_real a;
        if (!MVG__POINT_OK(pr, j)) continue;
        a = v0[0] * X[0] + v0[1] * X[1] + v0[2] * X[2] + X[3];
        if (!(MVG_M(fabs)(a) > 0)) continue;
        for (k = 0; k < 3; k++) {
            Z[3 * nz + k] = X[k] / a;
            c[k] += Z[3 * nz + k];
        }
        nz++;
    }
    *np_ok = nz;
    for (i = 0; i < pr->n_views; i++) {
        mvg_real C[4], b;
        if (!MVG__VIEW_OK(pr, i)) continue;
        cheiral_centre(pr->P + 12 * i, C);
        b = v0[0] * C[0] + v0[1] * C[1] + v0[2] * C[2] + C[3];
        if (!(MVG_M(fabs)(b) > 0)) continue;
        for (k = 0; k < 3; k++) Z[3 * nz + k] = C[k] / b;
        nz++;
    }
    return nz;
}

/* a uniform point of the star-shaped region (Z, nz as search_coords; c
 * the point centroid) along a random ray from its centre (the plane at
 * infinity of the quasi-affine frame, translated to the point centroid):
 * out: w, relative to v0 in the untranslated frame; returns 0 when the ray
 * is unbounded or the plane cannot be translated back (the try is
 * skipped), else 1 */
static int search_sample(mvg_rng *rng, const mvg_real *Z, int nz, const mvg_real c[3],
                         mvg_real w[3])
{
    mvg_real d[3], tmax = MVG_REAL_MAX, nd, u, den;
    int j, k;
    do {
        for (k = 0; k < 3; k++) d[k] = mvg_rng_gauss(rng);
        nd = MVG_M(sqrt)(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    } while (!(nd > 0));
    for (k = 0; k < 3; k++) d[k] /= nd;
    for (j = 0; j < nz; j++) {
        mvg_real g = d[0] * (Z[3 * j] - c[0]) + d[1] * (Z[3 * j + 1] - c[1]) +
                     d[2] * (Z[3 * j + 2] - c[2]);
        if (g < 0 && -MVG_R(1.0) / g < tmax) tmax = -MVG_R(1.0) / g;
    }
    if (tmax == MVG_REAL_MAX) return 0;       /* unbounded: skip */
    u = mvg_cbrt(mvg_rng_uniform(rng));
    for (k = 0; k < 3; k++) w[k] = tmax * u * d[k];
    /* back to the untranslated frame: v_rel = w / (1 - w.c) */
    den = 1 - (w[0] * c[0] + w[1] * c[1] + w[2] * c[2]);
    if (!(den > 0)) return 0;
    for (k = 0; k < 3; k++) w[k] /= den;
    return 1;
}

/* the fallback planes: keep plane vc (whose §8 system gave no positive
 * definite C: kinf) among the SEARCH_FALLBACK whose system comes closest
 * to a solution (smallest null ratio); fb_v (3 each), fb_C (9 each),
 * fb_score and *nfb updated */
static void search_fb_keep(const mvg_recon_kinf_info *kinf, const mvg_real vc[3], mvg_real *fb_v,
                           mvg_real *fb_C, mvg_real *fb_score, int *nfb)
{
    int worst = 0, take, k;
    if (*nfb < SEARCH_FALLBACK) {
        worst = (*nfb)++;
        take = 1;
    } else {
        for (k = 1; k < SEARCH_FALLBACK; k++)
            if (fb_score[k] > fb_score[worst]) worst = k;
        take = kinf->null_ratio < fb_score[worst];
    }
    if (take) {
        fb_score[worst] = kinf->null_ratio;
        for (k = 0; k < 3; k++) fb_v[3 * worst + k] = vc[k];
        for (k = 0; k < 9; k++) fb_C[9 * worst + k] = kinf->C[k];
    }
}

/* no positive-definite C anywhere (small PD region, e.g. three views):
 * stage 5 from the nfb fallback planes (fb_v, fb_C as search_fb_keep),
 * with K from C made positive definite (eigenvalues clipped); r, bestK,
 * bestv updated as search_refine.  MVG_OK or MVG_ENOMEM. */
static mvg_status search_fallback(const mvg_projective *pr, const mvg_recon_search_options *o,
                                  const mvg_real *fb_v, const mvg_real *fb_C, int nfb,
                                  mvg_recon_search_report *r, mvg_real bestK[9],
                                  mvg_real bestv[3], mvg_arena *ws)
{
    int j, k;
    for (j = 0; j < nfb; j++) {
        mvg_real Kc[9], vc[3];
        if (!search_clip_k(fb_C + 9 * j, Kc, ws)) continue;
        for (k = 0; k < 3; k++) vc[k] = fb_v[3 * j + k];
        r->fallback++;
        if (search_refine(pr, o, Kc, vc, r, bestK, bestv, NULL, ws) == MVG_ENOMEM)
            return MVG_ENOMEM;
    }
    return MVG_OK;
}

/* the pencil f v of each of the n_sweep best planes (f = 2^(k/2),
 * 1/8 .. 16): with three views the eq. (5) basin of the true plane is
 * narrow along it, and the search above may land beside it (a local
 * minimum with a wrong K); K from the §8 system at f v (clipped C if
 * not positive definite).  r, bestK, bestv updated as search_refine;
 * swK, swv (MVG_RECON_SEARCH_KEEP each): room for the copy of the kept
 * candidates the sweep starts from.  MVG_OK or MVG_ENOMEM. */
static mvg_status search_sweep(const mvg_projective *pr, const mvg_recon_search_options *o,
                               mvg_recon_search_report *r, mvg_real bestK[9], mvg_real bestv[3],
                               mvg_real (*swK)[9], mvg_real (*swv)[3], mvg_arena *ws)
{
    mvg_recon_kinf_info kinf;
    int nsw = r->n_kept < o->n_sweep ? r->n_kept : o->n_sweep, f, pencil, j, k;
    mvg_status st;
    if (mvg__other_views(pr) > 3) nsw = 0;
    for (j = 0; j < nsw; j++) {
        for (k = 0; k < 9; k++) swK[j][k] = r->kept_K[j][k];
        for (k = 0; k < 3; k++) swv[j][k] = r->kept_v[j][k];
    }
    for (j = 0; j < nsw; j++)
        for (f = -6; f <= 8; f++)
        for (pencil = 0; pencil < 2; pencil++) {
            /* sc = 2^(f/2) by ldexp (pow would pull 8 KB of libm
             * into an embedded image) */
            mvg_real Kc[9], vc[3],
                sc = f % 2 == 0 ? mvg_ldexp(MVG_R(1.0), f / 2)
                                : mvg_ldexp(MVG_R(1.4142135623730951), (f - 1) / 2);
            if (f == 0) continue;
            for (k = 0; k < 3; k++) vc[k] = (k == 2 || pencil) ? sc * swv[j][k] : swv[j][k];
            st = mvg_recon_k_from_plane(pr, vc, Kc, &kinf, ws);
            if (st == MVG_ENOMEM) return st;
            if (st == MVG_ENOTPD) {
                for (k = 0; k < 9; k++) Kc[k] = swK[j][k];
            } else if (st != MVG_OK) {
                continue;
            }
            r->swept++;
            st = search_refine(pr, o, Kc, vc, r, bestK, bestv, NULL, ws);
            if (st == MVG_ENOMEM) return st;
        }
    return MVG_OK;
}

mvg_status mvg_recon_search(const mvg_tracks *t, const mvg_projective *pr,
                            const mvg_real v0[3], const mvg_recon_search_options *o,
                            mvg_real K[9], mvg_real v[3], mvg_recon_search_report *rep,
                            mvg_arena *ws)
{
    search_tab *tab;
    mvg_recon_search_report *r;
    mvg_recon_kinf_info kinf;
    int nfb = 0;
    mvg_rng rng;
    mvg_real *Z, c[3] = {0, 0, 0}, bestK[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, bestv[3] = {0, 0, 0};
    int nz = 0, np_ok = 0, k, tries, agree, many;
    size_t mark;
    mvg_status st;

    if (!pr || !v0 || !K || !v || !ws) return MVG_EINVAL;
    st = mvg__recon_proj_check(pr);
    if (st != MVG_OK) return st;
    if (t && !tracks_match(t, pr)) return MVG_EINVAL;
    if (!mvg_all_finite(v0, 3)) return MVG_EINVAL;
    if (o && (o->n_candidates < 1 || o->max_tries < 0 || o->n_sweep < 0 ||
        o->n_sweep > MVG_RECON_SEARCH_KEEP || (o->modulus != 0 && o->modulus != 1)))
        return MVG_EINVAL;
    if (mvg__other_views(pr) < 2) return MVG_EDEGENERATE;
    many = mvg__other_views(pr) > 3;
    mark = mvg_arena_mark(ws);
    if ((st = search_plan(pr->n_views, pr->n_points, ws, &Z, &tab)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    if (!o) {
        mvg_recon_search_options_default(&tab->od);
        o = &tab->od;
    }
    r = &tab->r;
    nz = search_coords(pr, v0, Z, c, &np_ok);
    if (np_ok < 1) {
        mvg_arena_reset(ws, mark);
        return MVG_EDEGENERATE;
    }
    for (k = 0; k < 3; k++) c[k] /= (mvg_real)np_ok;

    memset(r, 0, sizeof *r);
    r->best = -1;
    r->lp_cost = -1;
    r->modulus_roots = -1;
    r->best_cost = MVG_REAL_MAX;
    mvg_rng_seed(&rng, o->seed);
    /* The draws stop at n_candidates refines, or earlier, with more than
     * four views (where the pencil sweep is off: eq. (5)'s basin of the
     * true plane is wide), once SEARCH_AGREE consecutive refines have
     * landed in the best candidate's basin (K within 1e-3 of k_v,
     * search_same_k; a refine elsewhere restarts the count).  A basin
     * of lower cost that a fraction p of the draws would reach is then
     * missed with probability (1 - p)^SEARCH_AGREE (0.058 at p = 0.3,
     * 0.004 at p = 0.5; with every refine in one basin, the 32 draws gave
     * 0.7^32 = 1e-5 at p = 0.3). */
    agree = 0;
    for (tries = 0; tries <= o->max_tries && r->refined < o->n_candidates &&
                    !(many && agree >= SEARCH_AGREE);
         tries++) {
        mvg_real w[3] = {0, 0, 0}, vc[3], Kc[9], cost = 0, prevK[9];
        int had = r->best >= 0;
        if (tries > 0 && !search_sample(&rng, Z, nz, c, w)) continue;
        for (k = 0; k < 3; k++) vc[k] = v0[k] + w[k];
        r->tried++;
        st = mvg_recon_k_from_plane(pr, vc, Kc, &kinf, ws);
        if (st == MVG_ENOMEM) {
            mvg_arena_reset(ws, mark);
            return st;
        }
        /* keep the planes whose system comes closest to a solution for the
         * fallback below */
        if (st == MVG_ENOTPD) search_fb_keep(&kinf, vc, tab->fb_v, tab->fb_C, tab->fb_score, &nfb);
        if (st != MVG_OK) continue;
        r->positive_definite++;
        for (k = 0; k < 9; k++) prevK[k] = bestK[k];
        st = search_refine(pr, o, Kc, vc, r, bestK, bestv, &cost, ws);
        if (st == MVG_ENOMEM) {
            mvg_arena_reset(ws, mark);
            return st;
        }
        if (st != MVG_OK) continue;
        if (tries == 0) r->lp_cost = cost;
        /* Kc: the refined K; a new best in another basin restarts at 1 */
        if (!search_same_k(Kc, bestK)) agree = 0;
        else if (had && !search_same_k(bestK, prevK)) agree = 1;
        else agree++;
    }
    st = r->best < 0 ? search_fallback(pr, o, tab->fb_v, tab->fb_C, nfb, r, bestK, bestv, ws) : MVG_OK;
    if (st == MVG_OK) st = search_sweep(pr, o, r, bestK, bestv, tab->swK, tab->swv, ws);
    /* the basins the two motions admit (three views) */
    if (st == MVG_OK && o->modulus && mvg__other_views(pr) == 2)
        st = search_modulus(pr, v0, Z, nz, np_ok, o, r, bestK, bestv, ws);
    if (st == MVG_ENOMEM) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    if (rep) *rep = *r;
    st = r->best < 0 ? MVG_ENOTPD : MVG_OK;
    mvg_arena_reset(ws, mark);
    if (st != MVG_OK) return st;
    for (k = 0; k < 9; k++) K[k] = bestK[k];
    for (k = 0; k < 3; k++) v[k] = bestv[k];
    return MVG_OK;
}

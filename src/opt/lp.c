/* src/opt/lp.c - dense bounded revised simplex (see include/mvg/lp.h).
 *
 * Internal form: variables 0..n-1 are the (scaled) structurals, n..n+m-1
 * the logicals s_i = a_i^T x; the equality system is [A -I](x, s) = 0 and
 * every variable carries bounds.  Basis positions are rows: the starting
 * basis is all logicals, B0 = -I, and B^-1 = E_k ... E_1 B0^-1 in product
 * form (each eta stores the FTRAN'd entering column, packed, and its pivot
 * row).  A is kept packed by columns, so pricing and FTRAN cost the number
 * of nonzeros, not m n.
 */
#include "mvg/lp.h"
#include <stddef.h>
#include <string.h>

#define NB_LO (-1)     /* nonbasic at lower bound (also fixed variables) */
#define NB_UP (-2)     /* nonbasic at upper bound                        */
#define NB_FREE (-3)   /* nonbasic free variable (keeps its value)       */

typedef struct lp {
    int m, n, N;
    mvg_real *Av;       /* scaled A, packed by column (<= m n)      */
    int *Ai, *Ap;       /* row indices, column starts (n + 1)       */
    mvg_real *rs, *cs;  /* row scales (m), column scales (n)        */
    mvg_real *lo, *up, *x, *cost;   /* N each (scaled)            */
    mvg_real *olo, *oup;            /* N: unperturbed bounds      */
    mvg_real *ev, *epv; /* eta entries (<= cap m), pivot values (cap) */
    int *ei, *ep;       /* eta row indices, starts (cap + 1)        */
    mvg_real *d, *y, *w; /* m each                                  */
    mvg_real *bt, *bv;  /* 2m: phase-1 breakpoints (step, bound hit) */
    int *bi, *bp;       /* 2m: heap order, basis position           */
    int *head;          /* m: variable at basis position            */
    int *where;         /* N: basis position or NB_*                */
    int *epiv;          /* cap: pivot position of each eta          */
    int *flag, *newhead; /* m each, reinversion scratch             */
    int neta, cap;
    mvg_real ptol, dtol, pivtol;
    mvg_lp_report *rep;
} lp;

void mvg_lp_options_default(mvg_lp_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->max_iter = 0;
    o->primal_tol = MVG_R(0.1) * MVG_M(sqrt)(MVG_EPS);
    o->dual_tol = MVG_R(0.1) * MVG_M(sqrt)(MVG_EPS);
    o->pivot_tol = MVG_M(sqrt)(MVG_EPS);
    o->scale = 1;
    o->bland = 0;
    o->stall_limit = 50;
    o->dual = 1;
    o->progress = NULL;
    o->user = NULL;
}

/* Eta file capacity: the reinversion's min(m, n) etas plus the updates
 * between reinversions, MVG_LP_REFACTOR at most, fewer for narrow problems
 * (the cheiral LP: m in the thousands, n = 4), where reinverting is cheap
 * (O(m k^2), k <= n) and dense etas of length m dominate the memory. */
static int eta_cap(int m, int n)
{
    int k = m < n ? m : n, r = 2 * k < 8 ? 8 : 2 * k;
    return k + (r < MVG_LP_REFACTOR ? r : MVG_LP_REFACTOR);
}

/* Sizes whose packed storage fits int indices (nnz(A), eta entries). */
static int size_ok(int rows, int cols)
{
    if (rows < 0 || cols < 0 || rows > (1 << 28) || cols > (1 << 28)) return 0;
    /* 64-bit integer products: exact, and no soft double on a float FPU */
    return (uint64_t)rows * (uint64_t)cols <= (uint64_t)INT32_MAX &&
           (uint64_t)eta_cap(rows, cols) * (uint64_t)rows <= (uint64_t)INT32_MAX;
}

/* The allocation plan of mvg_lp_solve, run by the routine on its arena and
 * by mvg_lp_workspace on a measuring one (L->m, n, N, cap set; the block
 * pointers of L out).  One table row per block, in allocation order: the
 * member, its count (a multiple of m, n, N or cap) and whether it holds
 * ints. */
enum { LP_MN, LP_CAPM, LP_N1, LP_M, LP_N, LP_NN, LP_CAP, LP_CAP1, LP_2M };
static mvg_status lp_plan(lp *L, mvg_arena *ws)
{
#define LP_BLK(f, cnt, isint) { offsetof(lp, f), cnt, isint }
    static const struct { unsigned short off; unsigned char cnt, is_int; } tab[] = {
        LP_BLK(Av, LP_MN, 0), LP_BLK(Ai, LP_MN, 1), LP_BLK(Ap, LP_N1, 1),
        LP_BLK(rs, LP_M, 0), LP_BLK(cs, LP_N, 0), LP_BLK(lo, LP_NN, 0), LP_BLK(up, LP_NN, 0),
        LP_BLK(x, LP_NN, 0), LP_BLK(cost, LP_NN, 0), LP_BLK(olo, LP_NN, 0),
        LP_BLK(oup, LP_NN, 0), LP_BLK(ev, LP_CAPM, 0), LP_BLK(ei, LP_CAPM, 1),
        LP_BLK(epv, LP_CAP, 0), LP_BLK(ep, LP_CAP1, 1), LP_BLK(d, LP_M, 0), LP_BLK(y, LP_M, 0),
        LP_BLK(w, LP_M, 0), LP_BLK(head, LP_M, 1), LP_BLK(where, LP_NN, 1),
        LP_BLK(epiv, LP_CAP, 1), LP_BLK(flag, LP_M, 1), LP_BLK(newhead, LP_M, 1),
        LP_BLK(bt, LP_2M, 0), LP_BLK(bv, LP_2M, 0), LP_BLK(bi, LP_2M, 1), LP_BLK(bp, LP_2M, 1),
    };
#undef LP_BLK
    size_t m = (size_t)L->m, n = (size_t)L->n, cap = (size_t)L->cap, cnt[9];
    unsigned k;
    cnt[LP_MN] = mvg_size_mul(m, n);
    cnt[LP_CAPM] = mvg_size_mul(cap, m);
    cnt[LP_N1] = n + 1;
    cnt[LP_M] = m;
    cnt[LP_N] = n;
    cnt[LP_NN] = (size_t)L->N;
    cnt[LP_CAP] = cap;
    cnt[LP_CAP1] = cap + 1;
    cnt[LP_2M] = 2 * m;
    for (k = 0; k < sizeof tab / sizeof tab[0]; k++) {
        size_t c = cnt[tab[k].cnt];
        void *p = tab[k].is_int ? (void *)mvg_arena_ints(ws, c) : (void *)mvg_arena_reals(ws, c);
        if (!p) return MVG_ENOMEM;
        memcpy((char *)L + tab[k].off, &p, sizeof p);
    }
    return MVG_OK;
}

size_t mvg_lp_workspace(int rows, int cols)
{
    lp L;
    mvg_arena a;
    if (!size_ok(rows, cols)) return MVG_WS_INVALID;
    memset(&L, 0, sizeof L);
    L.m = rows; L.n = cols; L.N = rows + cols; L.cap = eta_cap(rows, cols);
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, lp_plan(&L, &a));
}

static int finite_bound(mvg_real b)
{
    return b > -MVG_REAL_MAX && b < MVG_REAL_MAX;
}

/* Nearest power of two (keeps the scaled data exact). */
static mvg_real pow2_round(mvg_real v)
{
    int e;
    mvg_real f;
    if (!(v > 0) || !finite_bound(v)) return MVG_R(1.0);
    f = mvg_frexp(v, &e);            /* v = f 2^e, f in [0.5, 1) */
    if (f < MVG_R(0.70710678118654752)) e--;
    return mvg_ldexp(MVG_R(1.0), e);
}

/* ---------------------------------------------------------------- scaling */

static void lp_scale(lp *L, const mvg_lp_problem *p, int on)
{
    int m = L->m, n = L->n, i, j, pass;
    for (i = 0; i < m; i++) L->rs[i] = 1;
    for (j = 0; j < n; j++) L->cs[j] = 1;
    if (on) {
        /* four geometric-mean passes (row, then column), then equilibrate */
        for (pass = 0; pass < 5; pass++) {
            int geo = pass < 4;
            for (i = 0; i < m; i++) {
                mvg_real mn = MVG_REAL_MAX, mx = 0;
                const mvg_real *a = p->A + (size_t)i * p->lda;
                for (j = 0; j < n; j++) {
                    mvg_real v = MVG_M(fabs)(a[j]) * L->cs[j];
                    if (v > 0) { if (v < mn) mn = v; if (v > mx) mx = v; }
                }
                if (mx > 0) L->rs[i] = geo ? MVG_R(1.0) / MVG_M(sqrt)(mn * mx) : MVG_R(1.0) / mx;
            }
            for (j = 0; j < n; j++) {
                mvg_real mn = MVG_REAL_MAX, mx = 0;
                for (i = 0; i < m; i++) {
                    mvg_real v = MVG_M(fabs)(p->A[(size_t)i * p->lda + j]) * L->rs[i];
                    if (v > 0) { if (v < mn) mn = v; if (v > mx) mx = v; }
                }
                if (mx > 0) L->cs[j] = geo ? MVG_R(1.0) / MVG_M(sqrt)(mn * mx) : MVG_R(1.0) / mx;
            }
        }
        for (i = 0; i < m; i++) L->rs[i] = pow2_round(L->rs[i]);
        for (j = 0; j < n; j++) L->cs[j] = pow2_round(L->cs[j]);
    }
    {
        size_t k = 0;
        for (j = 0; j < n; j++) {
            L->Ap[j] = (int)k;
            for (i = 0; i < m; i++) {
                mvg_real a = p->A[(size_t)i * p->lda + j];
                if (a != 0) { L->Av[k] = a * L->rs[i] * L->cs[j]; L->Ai[k++] = i; }
            }
        }
        L->Ap[n] = (int)k;
    }
}

/* ---------------------------------------------------------------- basis */

/* w := B^-1 w, where on entry w already holds B0^-1 a = -a. */
static void apply_etas(const lp *L, mvg_real *w)
{
    int t, k;
    for (t = 0; t < L->neta; t++) {
        int pv = L->epiv[t];
        mvg_real wp = w[pv];
        if (wp == 0) continue;
        wp /= L->epv[t];
        for (k = L->ep[t]; k < L->ep[t + 1]; k++) w[L->ei[k]] -= L->ev[k] * wp;
        w[pv] = wp;
    }
}

/* Append d (pivot position r) to the eta file. */
static void push_eta(lp *L, const mvg_real *d, int r)
{
    int i, k = L->ep[L->neta];
    for (i = 0; i < L->m; i++)
        if (i != r && d[i] != 0) { L->ev[k] = d[i]; L->ei[k++] = i; }
    L->epv[L->neta] = d[r];
    L->epiv[L->neta++] = r;
    L->ep[L->neta] = k;
}

/* d := B^-1 a_j for variable j. */
static void ftran_col(const lp *L, int j, mvg_real *d)
{
    int i, m = L->m;
    for (i = 0; i < m; i++) d[i] = 0;
    if (j < L->n) {
        int k;
        for (k = L->Ap[j]; k < L->Ap[j + 1]; k++) d[L->Ai[k]] = -L->Av[k];
    } else {
        d[j - L->n] = 1;                   /* B0^-1 (-e_i) = e_i */
    }
    apply_etas(L, d);
}

/* y := B^-T c (c overwritten). */
static void btran(const lp *L, mvg_real *c, mvg_real *y)
{
    int t, i, k, m = L->m;
    for (t = L->neta - 1; t >= 0; t--) {
        int pv = L->epiv[t];
        mvg_real s = c[pv];
        for (k = L->ep[t]; k < L->ep[t + 1]; k++) s -= L->ev[k] * c[L->ei[k]];
        c[pv] = s / L->epv[t];
    }
    for (i = 0; i < m; i++) y[i] = -c[i];
}

/* Make nonbasic variable j sit at its nearest finite bound. */
static void set_nonbasic(lp *L, int j)
{
    mvg_real lo = L->lo[j], up = L->up[j], v = L->x[j];
    int fl = finite_bound(lo), fu = finite_bound(up);
    if (!fl && !fu) { L->where[j] = NB_FREE; return; }
    if (fl && (!fu || MVG_M(fabs)(v - lo) <= MVG_M(fabs)(up - v))) {
        L->where[j] = NB_LO; L->x[j] = lo;
    } else {
        L->where[j] = NB_UP; L->x[j] = up;
    }
}

/* x_B := B^-1 (-N x_N). */
static void compute_xb(lp *L)
{
    int m = L->m, n = L->n, i, j;
    mvg_real *r = L->w;
    for (i = 0; i < m; i++) r[i] = 0;
    for (j = 0; j < n; j++) {
        if (L->where[j] < 0 && L->x[j] != 0) {
            int k;
            mvg_real xj = L->x[j];
            for (k = L->Ap[j]; k < L->Ap[j + 1]; k++) r[L->Ai[k]] -= L->Av[k] * xj;
        }
    }
    for (i = 0; i < m; i++)
        if (L->where[n + i] < 0) r[i] += L->x[n + i];
    /* B0^-1 r = -r, then the etas */
    for (i = 0; i < m; i++) r[i] = -r[i];
    apply_etas(L, r);
    for (i = 0; i < m; i++) L->x[L->head[i]] = r[i];
}

/* Rebuild the eta file for the current basis from B0 = -I with partial
 * pivoting; structurals that turn out dependent leave the basis (their
 * row's logical takes the position).  Then recompute x_B. */
static void reinvert(lp *L)
{
    int m = L->m, n = L->n, i, p;
    L->neta = 0;
    L->ep[0] = 0;
    for (i = 0; i < m; i++) { L->flag[i] = 1; L->newhead[i] = -1; }
    for (p = 0; p < m; p++) {              /* basic logicals keep their row */
        int j = L->head[p];
        if (j >= n) { L->flag[j - n] = 0; L->newhead[j - n] = j; }
    }
    for (p = 0; p < m; p++) {
        int j = L->head[p], best = -1;
        mvg_real big = 0;
        if (j >= n) continue;
        ftran_col(L, j, L->d);
        for (i = 0; i < m; i++)
            if (L->flag[i] && MVG_M(fabs)(L->d[i]) > big) { big = MVG_M(fabs)(L->d[i]); best = i; }
        if (best < 0 || big <= L->pivtol) {
            set_nonbasic(L, j);            /* dependent column */
            continue;
        }
        push_eta(L, L->d, best);
        L->flag[best] = 0;
        L->newhead[best] = j;
    }
    for (i = 0; i < m; i++) {
        if (L->newhead[i] < 0) L->newhead[i] = n + i;    /* slack fills the gap */
        L->head[i] = L->newhead[i];
        L->where[L->head[i]] = i;
    }
    compute_xb(L);
    if (L->rep) L->rep->refactorizations++;
}

/* ---------------------------------------------------------------- pricing */

/* Effective bounds of basic variable j in the given phase (phase 1 lets an
 * infeasible variable move only toward its violated bound). */
static void eff_bounds(const lp *L, int j, int phase, mvg_real *lb, mvg_real *ub)
{
    mvg_real v = L->x[j];
    *lb = L->lo[j]; *ub = L->up[j];
    if (phase == 1) {
        if (v < L->lo[j] - L->ptol) { *lb = -MVG_LP_INF; *ub = L->lo[j]; }
        else if (v > L->up[j] + L->ptol) { *lb = L->up[j]; *ub = MVG_LP_INF; }
    }
}

/* Sum of bound violations of the basic variables beyond ptol. */
static mvg_real infeasibility(const lp *L)
{
    int i;
    mvg_real s = 0;
    for (i = 0; i < L->m; i++) {
        int j = L->head[i];
        mvg_real v = L->x[j];
        if (v < L->lo[j] - L->ptol) s += L->lo[j] - v;
        else if (v > L->up[j] + L->ptol) s += v - L->up[j];
    }
    return s;
}

/* y from the basic costs of the phase. */
static void duals(lp *L, int phase)
{
    int i;
    for (i = 0; i < L->m; i++) {
        int j = L->head[i];
        if (phase == 1) {
            mvg_real v = L->x[j];
            L->w[i] = v < L->lo[j] - L->ptol ? MVG_R(-1.0) :
                      v > L->up[j] + L->ptol ? MVG_R(1.0) : MVG_R(0.0);
        } else {
            L->w[i] = L->cost[j];
        }
    }
    btran(L, L->w, L->y);
}

static mvg_real reduced_cost(const lp *L, int j, int phase)
{
    int k;
    mvg_real dj;
    if (j >= L->n) return L->y[j - L->n];   /* column -e_i, cost 0 */
    dj = phase == 1 ? MVG_R(0.0) : L->cost[j];
    for (k = L->Ap[j]; k < L->Ap[j + 1]; k++) dj -= L->Av[k] * L->y[L->Ai[k]];
    return dj;
}

/* Entering variable: Dantzig (largest |d_j|) or Bland (smallest index).
 * Returns -1 when no variable can improve. */
static int price(const lp *L, int phase, int bland, int *dir, mvg_real *djq)
{
    int j, q = -1;
    mvg_real best = 0;
    for (j = 0; j < L->N; j++) {
        int wj = L->where[j], s = 0;
        mvg_real dj;
        if (wj >= 0) continue;
        if (L->lo[j] == L->up[j]) continue;        /* fixed */
        dj = reduced_cost(L, j, phase);
        if (wj == NB_LO) { if (dj < -L->dtol) s = 1; }
        else if (wj == NB_UP) { if (dj > L->dtol) s = -1; }
        else if (MVG_M(fabs)(dj) > L->dtol) s = dj < 0 ? 1 : -1;
        if (!s) continue;
        if (bland) { *dir = s; *djq = dj; return j; }
        if (MVG_M(fabs)(dj) > best) { best = MVG_M(fabs)(dj); q = j; *dir = s; *djq = dj; }
    }
    return q;
}

/* Basis position i in the ratio test of an entering column moving in
 * direction dir: its rate alpha = -dir d_i and the (effective) bound it
 * moves toward; 0 if it does not block (|alpha| <= pivtol, bound infinite). */
static int ratio_bound(const lp *L, int i, int dir, int phase, mvg_real *al, mvg_real *bnd)
{
    mvg_real lb, ub;
    *al = -(mvg_real)dir * L->d[i];
    if (MVG_M(fabs)(*al) <= L->pivtol) return 0;
    eff_bounds(L, L->head[i], phase, &lb, &ub);
    *bnd = *al > 0 ? ub : lb;
    return finite_bound(*bnd);
}

/* Ratio test for entering q moving in direction dir (d = B^-1 a_q).
 * Returns 0 (pivot: leaving position *r, hitting value *hit), 1 (bound
 * flip of q), 2 (no block: unbounded ray). */
static int ratio_test(const lp *L, int q, int dir, int phase, int bland,
                      mvg_real *theta, int *r, mvg_real *hit)
{
    int m = L->m, i, best = -1;
    mvg_real tmax = MVG_LP_INF, range = L->up[q] - L->lo[q], big = 0, al, bnd, t;
    if (!finite_bound(L->lo[q]) || !finite_bound(L->up[q])) range = MVG_LP_INF;
    if (bland) {
        /* textbook minimum ratio, ties to the smallest variable index */
        mvg_real tmin = MVG_LP_INF;
        for (i = 0; i < m; i++) {
            int j = L->head[i];
            if (!ratio_bound(L, i, dir, phase, &al, &bnd)) continue;
            t = (bnd - L->x[j]) / al;
            if (t < 0) t = 0;
            if (best < 0 || t < tmin - MVG_EPS * (1 + tmin) ||
                (t <= tmin + MVG_EPS * (1 + tmin) && j < L->head[best])) {
                if (best < 0 || t < tmin) tmin = t;
                best = i;
            }
        }
        if (finite_bound(range) && range <= tmin) { *theta = range; return 1; }
        if (best < 0) return 2;
        *theta = tmin;
    } else {
        /* Harris pass 1: largest step with bounds relaxed by ptol */
        for (i = 0; i < m; i++) {
            if (!ratio_bound(L, i, dir, phase, &al, &bnd)) continue;
            t = al > 0 ? (bnd - L->x[L->head[i]] + L->ptol) / al
                       : (bnd - L->x[L->head[i]] - L->ptol) / al;
            if (t < tmax) tmax = t;
        }
        if (finite_bound(range) && range <= tmax) { *theta = range; return 1; }
        if (!finite_bound(tmax)) return 2;
        /* pass 2: among steps within tmax, the largest pivot */
        for (i = 0; i < m; i++) {
            if (!ratio_bound(L, i, dir, phase, &al, &bnd)) continue;
            t = (bnd - L->x[L->head[i]]) / al;
            if (t <= tmax && MVG_M(fabs)(al) > big) { big = MVG_M(fabs)(al); best = i; *theta = t; }
        }
        if (best < 0) return 2;
        if (*theta < 0) *theta = 0;
    }
    (void)ratio_bound(L, best, dir, phase, &al, hit);
    *r = best;
    return 0;
}

/* Phase-1 long-step ratio test.  The sum of infeasibilities is piecewise
 * linear along the ray; its slope starts at slope0 < 0 and grows by |alpha_i|
 * at each breakpoint (a basic variable reaching a bound).  Step to the
 * breakpoint where the slope turns nonnegative, passing the earlier ones
 * (infeasible variables become feasible, feasible ones may overshoot, the
 * sum still decreases).  Among breakpoints up to that step (with a Harris
 * relaxation) the largest |alpha| leaves.  Returns as ratio_test. */
static void heap_down(const mvg_real *t, int *h, int k, int i)
{
    for (;;) {
        int l = 2 * i + 1, s = i, tmp;
        if (l < k && t[h[l]] < t[h[s]]) s = l;
        if (l + 1 < k && t[h[l + 1]] < t[h[s]]) s = l + 1;
        if (s == i) return;
        tmp = h[i]; h[i] = h[s]; h[s] = tmp;
        i = s;
    }
}

static int ratio_long(lp *L, int q, int dir, mvg_real slope0,
                      mvg_real *theta, int *r, mvg_real *hit)
{
    int m = L->m, i, k = 0, kk, best = -1;
    mvg_real slope = slope0, tstop = MVG_LP_INF, range = L->up[q] - L->lo[q], big = 0;
    int *pos = L->bp;
    int *h = L->bi;
    if (!finite_bound(L->lo[q]) || !finite_bound(L->up[q])) range = MVG_LP_INF;
    for (i = 0; i < m; i++) {
        int j = L->head[i];
        mvg_real al = -(mvg_real)dir * L->d[i], v = L->x[j], lo = L->lo[j], up = L->up[j];
        if (MVG_M(fabs)(al) <= L->pivtol) continue;
        if (al > 0) {
            if (v < lo - L->ptol) { L->bt[k] = (lo - v) / al; L->bv[k] = lo; pos[k++] = i; }
            if (v <= up + L->ptol && finite_bound(up)) {
                L->bt[k] = (up - v) / al; L->bv[k] = up; pos[k++] = i;
            }
        } else {
            if (v > up + L->ptol) { L->bt[k] = (up - v) / al; L->bv[k] = up; pos[k++] = i; }
            if (v >= lo - L->ptol && finite_bound(lo)) {
                L->bt[k] = (lo - v) / al; L->bv[k] = lo; pos[k++] = i;
            }
        }
        if (k > 0 && L->bt[k - 1] < 0) L->bt[k - 1] = 0;
        if (k > 1 && L->bt[k - 2] < 0) L->bt[k - 2] = 0;
    }
    for (i = 0; i < k; i++) h[i] = i;
    for (i = k / 2 - 1; i >= 0; i--) heap_down(L->bt, h, k, i);
    for (kk = k; kk > 0;) {
        int b = h[0];
        slope += MVG_M(fabs)(L->d[pos[b]]);
        if (slope >= 0) { tstop = L->bt[b]; break; }
        h[0] = h[--kk];
        heap_down(L->bt, h, kk, 0);
    }
    if (finite_bound(range) && range <= tstop) { *theta = range; return 1; }
    if (!finite_bound(tstop)) return 2;
    for (i = 0; i < k; i++) {
        mvg_real al = MVG_M(fabs)(L->d[pos[i]]);
        if (L->bt[i] <= tstop + L->ptol / al && al > big) { big = al; best = i; }
    }
    *theta = L->bt[best];
    *r = pos[best];
    *hit = L->bv[best];
    return 0;
}

/* ---------------------------------------------------------------- degeneracy */

/* Widen the bounds of the basic variables by small random amounts
 * (~100 ptol (1 + |bound|)), so that a degenerate vertex becomes a cluster
 * of nearby nondegenerate ones.  Nonbasic variables keep their bounds, so
 * x is unchanged. */
static void perturb(lp *L, mvg_rng *rng)
{
    int i;
    mvg_real base = 100 * L->ptol;
    for (i = 0; i < L->m; i++) {
        int j = L->head[i];
        mvg_real u1 = mvg_rng_range(rng, MVG_R(0.5), MVG_R(1.0));
        mvg_real u2 = mvg_rng_range(rng, MVG_R(0.5), MVG_R(1.0));
        if (finite_bound(L->lo[j])) L->lo[j] -= base * u1 * (1 + MVG_M(fabs)(L->lo[j]));
        if (finite_bound(L->up[j])) L->up[j] += base * u2 * (1 + MVG_M(fabs)(L->up[j]));
    }
}

/* Back to the true bounds: nonbasic variables move onto them, x_B is
 * recomputed (the caller re-enters phase 1 if that broke feasibility). */
static void unperturb(lp *L)
{
    int j;
    memcpy(L->lo, L->olo, (size_t)L->N * sizeof(mvg_real));
    memcpy(L->up, L->oup, (size_t)L->N * sizeof(mvg_real));
    for (j = 0; j < L->N; j++) {
        if (L->where[j] == NB_LO) L->x[j] = L->lo[j];
        else if (L->where[j] == NB_UP) L->x[j] = L->up[j];
    }
    reinvert(L);
}

/* ---------------------------------------------------------------- dual */

/* 1 if the current basis is dual feasible for the cost (phase 2). */
static int dual_feasible(lp *L)
{
    int j;
    duals(L, 2);
    for (j = 0; j < L->N; j++) {
        int wj = L->where[j];
        mvg_real dj;
        if (wj >= 0 || L->lo[j] == L->up[j]) continue;
        dj = reduced_cost(L, j, 2);
        if ((wj == NB_LO && dj < -L->dtol) || (wj == NB_UP && dj > L->dtol) ||
            (wj == NB_FREE && MVG_M(fabs)(dj) > L->dtol))
            return 0;
    }
    return 1;
}

enum { DUAL_FEASIBLE, DUAL_INFEASIBLE, DUAL_GAVE_UP, DUAL_STOPPED, DUAL_LIMIT };

/* Pivot-row entry alpha_j = rho^T a_j of nonbasic j, and whether moving
 * x_j within its bounds (direction *s) pushes the leaving x_r toward its
 * violated bound (x_r changes by -delta alpha_j). */
static int dual_candidate(const lp *L, int j, const mvg_real *rho, int below,
                          mvg_real *al, int *s)
{
    int wj = L->where[j];
    if (wj >= 0 || L->lo[j] == L->up[j]) return 0;
    if (j < L->n) {
        int k;
        *al = 0;
        for (k = L->Ap[j]; k < L->Ap[j + 1]; k++) *al += L->Av[k] * rho[L->Ai[k]];
    } else {
        *al = -rho[j - L->n];
    }
    if (MVG_M(fabs)(*al) <= L->pivtol) return 0;
    *s = below ? (*al < 0 ? 1 : -1) : (*al > 0 ? 1 : -1);
    return !((wj == NB_LO && *s < 0) || (wj == NB_UP && *s > 0));
}

/* Dual simplex (Dantzig's rule on the largest bound violation, Harris
 * two-pass dual ratio test) from a dual feasible basis, until the basis is
 * primal feasible too.  On a run of degenerate steps it gives up and the
 * caller continues with the primal simplex from the basis reached. */
static int dual_simplex(lp *L, const mvg_lp_options *o, int max_iter, int stall)
{
    int m = L->m, fresh = 0, deg = 0;
    mvg_real *rho = L->bt;                   /* row r of B^-1 (bt has 2m) */
    for (;;) {
        int i, j, rpos = -1, below = 0, q = -1, dir = 0;
        mvg_real worst = 0, tmax = MVG_LP_INF, big = 0, tq = 0, delta, target;
        for (i = 0; i < m; i++) {
            int hj = L->head[i];
            mvg_real v = L->x[hj];
            if (v < L->lo[hj] - L->ptol && L->lo[hj] - v > worst) { worst = L->lo[hj] - v; rpos = i; below = 1; }
            else if (v > L->up[hj] + L->ptol && v - L->up[hj] > worst) { worst = v - L->up[hj]; rpos = i; below = 0; }
        }
        if (rpos < 0) return DUAL_FEASIBLE;
        if (L->rep->iterations >= max_iter) return DUAL_LIMIT;
        if (o->progress) {
            mvg_lp_progress pr;
            pr.iteration = L->rep->iterations; pr.phase = 1;
            pr.infeasibility = infeasibility(L); pr.objective = 0;
            for (j = 0; j < L->N; j++) pr.objective += L->cost[j] * L->x[j];
            if (o->progress(o->user, &pr)) return DUAL_STOPPED;
        }
        duals(L, 2);
        for (i = 0; i < m; i++) L->w[i] = 0;
        L->w[rpos] = 1;
        btran(L, L->w, rho);
        /* Harris pass 1: largest dual step with d_j relaxed by dtol;
         * pass 2: within it, the largest |alpha_j| enters */
        for (j = 0; j < L->N; j++) {
            int s;
            mvg_real al, t;
            if (!dual_candidate(L, j, rho, below, &al, &s)) continue;
            t = (MVG_M(fabs)(reduced_cost(L, j, 2)) + L->dtol) / MVG_M(fabs)(al);
            if (t < tmax) tmax = t;
        }
        for (j = 0; j < L->N && finite_bound(tmax); j++) {
            int s;
            mvg_real al, t;
            if (!dual_candidate(L, j, rho, below, &al, &s)) continue;
            t = MVG_M(fabs)(reduced_cost(L, j, 2)) / MVG_M(fabs)(al);
            if (t <= tmax && MVG_M(fabs)(al) > big) { big = MVG_M(fabs)(al); q = j; dir = s; tq = t; }
        }
        if (q < 0) {
            if (!fresh) { reinvert(L); fresh = 1; continue; }
            return DUAL_INFEASIBLE;            /* row rpos cannot be repaired */
        }
        ftran_col(L, q, L->d);
        if (MVG_M(fabs)(L->d[rpos]) <= L->pivtol) {
            if (!fresh) { reinvert(L); fresh = 1; continue; }
            return DUAL_GAVE_UP;
        }
        {
            int lv = L->head[rpos];
            target = below ? L->lo[lv] : L->up[lv];
            delta = (L->x[lv] - target) / L->d[rpos];
            if ((mvg_real)dir * delta < 0) delta = 0;     /* rounding */
            L->x[q] += delta;
            for (i = 0; i < m; i++) L->x[L->head[i]] -= delta * L->d[i];
            L->x[lv] = target;
            L->where[lv] = below ? NB_LO : NB_UP;
            L->head[rpos] = q;
            L->where[q] = rpos;
            push_eta(L, L->d, rpos);
        }
        fresh = 0;
        L->rep->iterations++;
        L->rep->dual_iterations++;
        if (L->neta >= L->cap) { reinvert(L); fresh = 1; }
        if (tq * big <= MVG_EPS) { if (++deg >= stall) return DUAL_GAVE_UP; }
        else deg = 0;
    }
}

/* ---------------------------------------------------------------- driver */

static mvg_status check_problem(const mvg_lp_problem *p)
{
    int i, j;
    if (!p || !size_ok(p->rows, p->cols)) return MVG_EINVAL;
    if (mvg_check_mat_finite(p->rows, p->cols, p->A, p->lda) != MVG_OK) return MVG_EINVAL;
    if (p->cols > 0 && (!p->c || !mvg_all_finite(p->c, (size_t)p->cols))) return MVG_EINVAL;
    if (p->rows > 0 && (!p->row_lo || !p->row_up)) return MVG_EINVAL;
    if (p->obj_offset != p->obj_offset || !finite_bound(p->obj_offset)) return MVG_EINVAL;
    for (i = 0; i < p->rows; i++) {
        mvg_real lo = p->row_lo[i], up = p->row_up[i];
        if (lo != lo || up != up || lo > up || lo >= MVG_REAL_MAX || up <= -MVG_REAL_MAX)
            return MVG_EINVAL;
    }
    for (j = 0; j < p->cols; j++) {
        mvg_real lo = p->col_lo ? p->col_lo[j] : 0, up = p->col_up ? p->col_up[j] : MVG_LP_INF;
        if (lo != lo || up != up || lo > up || lo >= MVG_REAL_MAX || up <= -MVG_REAL_MAX)
            return MVG_EINVAL;
    }
    return MVG_OK;
}

static mvg_real inf_or(mvg_real b, mvg_real scaled)
{
    return finite_bound(b) ? scaled : (b < 0 ? -MVG_LP_INF : MVG_LP_INF);
}

/* Set up bounds, costs and the slack basis; returns the cost scale. */
static mvg_real lp_setup(lp *L, const mvg_lp_problem *p)
{
    int m = L->m, n = L->n, i, j;
    mvg_real sig, sgn = p->maximize ? MVG_R(-1.0) : MVG_R(1.0);
    for (j = 0; j < n; j++) {
        mvg_real lo = p->col_lo ? p->col_lo[j] : 0, up = p->col_up ? p->col_up[j] : MVG_LP_INF;
        L->lo[j] = inf_or(lo, lo / L->cs[j]);
        L->up[j] = inf_or(up, up / L->cs[j]);
        L->cost[j] = sgn * p->c[j] * L->cs[j];
        L->x[j] = 0;
        set_nonbasic(L, j);
    }
    /* The cost is not rescaled (sig = 1): dividing by max |c_j| makes the
     * dual tolerance relative to the largest cost and lets columns with
     * small costs end dual infeasible (seen in REAL=float).  The sig
     * plumbing stays so an objective scale can be reintroduced. */
    sig = MVG_R(1.0);
    for (i = 0; i < m; i++) {
        L->lo[n + i] = inf_or(p->row_lo[i], p->row_lo[i] * L->rs[i]);
        L->up[n + i] = inf_or(p->row_up[i], p->row_up[i] * L->rs[i]);
        L->cost[n + i] = 0;
        L->head[i] = n + i;
        L->where[n + i] = i;
    }
    memcpy(L->olo, L->lo, (size_t)L->N * sizeof(mvg_real));
    memcpy(L->oup, L->up, (size_t)L->N * sizeof(mvg_real));
    L->neta = 0;
    L->ep[0] = 0;
    compute_xb(L);
    return sig;
}

/* Unscaled x, y, z and the report's residuals. */
static void lp_finish(lp *L, const mvg_lp_problem *p, mvg_real sig,
                      mvg_real *x, mvg_real *y, mvg_real *z, mvg_lp_report *rep)
{
    int m = L->m, n = L->n, i, j;
    mvg_real sgn = p->maximize ? MVG_R(-1.0) : MVG_R(1.0), obj = p->obj_offset;
    mvg_real pinf = 0, dinf = 0;
    duals(L, 2);
    for (j = 0; j < n; j++) {
        mvg_real xj = L->x[j] * L->cs[j];
        mvg_real lo = p->col_lo ? p->col_lo[j] : 0, up = p->col_up ? p->col_up[j] : MVG_LP_INF;
        x[j] = xj;
        obj += p->c[j] * xj;
        if (lo - xj > pinf) pinf = lo - xj;
        if (xj - up > pinf) pinf = xj - up;
    }
    for (i = 0; i < m; i++) {
        mvg_real act = 0;
        const mvg_real *a = p->A + (size_t)i * p->lda;
        for (j = 0; j < n; j++) act += a[j] * x[j];
        if (p->row_lo[i] - act > pinf) pinf = p->row_lo[i] - act;
        if (act - p->row_up[i] > pinf) pinf = act - p->row_up[i];
    }
    /* dual sign conditions (internal minimisation convention) */
    for (j = 0; j < L->N; j++) {
        mvg_real dj = reduced_cost(L, j, 2), v;
        mvg_real un = j < n ? MVG_R(1.0) / (sig * L->cs[j]) : L->rs[j - n] / sig;
        int wj = L->where[j];
        if (wj >= 0 || wj == NB_FREE) v = MVG_M(fabs)(dj);
        else if (L->lo[j] == L->up[j]) v = 0;
        else if (wj == NB_LO) v = dj < 0 ? -dj : 0;
        else v = dj > 0 ? dj : 0;
        if (v * un > dinf) dinf = v * un;
        if (j < n) { if (z) z[j] = sgn * dj * un; }
        else if (y) y[j - n] = sgn * dj * un;
    }
    rep->objective = obj;
    rep->primal_infeas = pinf;
    rep->dual_infeas = dinf;
}

mvg_status mvg_lp_solve(const mvg_lp_problem *p, const mvg_lp_options *opt,
                        mvg_real *x, mvg_real *y, mvg_real *z,
                        mvg_lp_report *rep, mvg_arena *ws)
{
    mvg_lp_options o;
    mvg_lp_report r;
    lp L;
    size_t mark;
    mvg_status st = MVG_ENOCONV;
    mvg_real sig;
    int max_iter, fresh = 1, bland, deg = 0, pert = 0;
    mvg_rng rng;

    if (!ws || check_problem(p) != MVG_OK || (p->cols > 0 && !x)) return MVG_EINVAL;
    if (opt) o = *opt; else mvg_lp_options_default(&o);
    if (!(o.primal_tol > 0) || !(o.dual_tol > 0) || !(o.pivot_tol > 0) || o.max_iter < 0)
        return MVG_EINVAL;

    memset(&L, 0, sizeof L);
    memset(&r, 0, sizeof r);
    L.m = p->rows; L.n = p->cols; L.N = L.m + L.n;
    L.cap = eta_cap(L.m, L.n);
    L.ptol = o.primal_tol; L.dtol = o.dual_tol; L.pivtol = o.pivot_tol;
    L.rep = &r;
    mark = mvg_arena_mark(ws);
    if (lp_plan(&L, ws) != MVG_OK) { mvg_arena_reset(ws, mark); return MVG_ENOMEM; }
    max_iter = o.max_iter > 0 ? o.max_iter :
               L.m + L.n > (INT32_MAX - 1000) / 50 ? INT32_MAX : 50 * (L.m + L.n) + 1000;
    bland = o.bland != 0;
    mvg_rng_seed(&rng, 0x6c70u);

    lp_scale(&L, p, o.scale);
    sig = lp_setup(&L, p);

    /* a dual feasible start (e.g. max delta in the cheiral LP, min c^T x
     * with c >= 0, x >= 0) goes to the dual simplex first */
    if (o.dual && !o.bland && infeasibility(&L) > 0 && dual_feasible(&L)) {
        int d = dual_simplex(&L, &o, max_iter, o.stall_limit);
        if (d == DUAL_INFEASIBLE) st = MVG_EINFEASIBLE;
        else if (d == DUAL_STOPPED) st = MVG_ECALLBACK;
        else if (d == DUAL_LIMIT) st = MVG_ENOCONV;
        fresh = 0;
        if (d == DUAL_INFEASIBLE || d == DUAL_STOPPED || d == DUAL_LIMIT) goto done;
    }

    for (;;) {
        int q, dir = 0, rpos = -1, kind, phase;
        mvg_real djq = 0, theta = 0, hit = 0, inf, objv = 0;
        inf = infeasibility(&L);
        phase = inf > 0 ? 1 : 2;
        if (o.progress) {
            mvg_lp_progress pr;
            int j;
            for (j = 0; j < L.N; j++) objv += L.cost[j] * L.x[j];
            pr.iteration = r.iterations; pr.phase = phase;
            pr.infeasibility = inf; pr.objective = objv;
            if (o.progress(o.user, &pr)) { st = MVG_ECALLBACK; break; }
        }
        duals(&L, phase);
        q = price(&L, phase, bland, &dir, &djq);
        if (q < 0) {
            if (!fresh) { reinvert(&L); fresh = 1; continue; }
            if (pert == 1) { unperturb(&L); pert = 2; deg = 0; continue; }
            st = phase == 1 ? MVG_EINFEASIBLE : MVG_OK;
            break;
        }
        if (r.iterations >= max_iter) { st = MVG_ENOCONV; break; }
        ftran_col(&L, q, L.d);
        if (phase == 1 && !bland)
            kind = ratio_long(&L, q, dir, (mvg_real)dir * djq, &theta, &rpos, &hit);
        else
            kind = ratio_test(&L, q, dir, phase, bland, &theta, &rpos, &hit);
        if (kind == 2) {
            if (!fresh) { reinvert(&L); fresh = 1; continue; }
            if (pert == 1) { unperturb(&L); pert = 2; deg = 0; continue; }
            /* phase 1 cannot be unbounded: only numerical trouble gets here */
            st = phase == 2 ? MVG_EUNBOUNDED : MVG_ENOCONV;
            break;
        }
        r.iterations++;
        if (phase == 1) r.phase1_iterations++;
        if (bland) r.bland_iterations++;
        /* step: x_q += dir theta, x_B -= dir theta d */
        if (theta != 0) {
            int i;
            mvg_real st_ = (mvg_real)dir * theta;
            L.x[q] += st_;
            for (i = 0; i < L.m; i++) L.x[L.head[i]] -= st_ * L.d[i];
        }
        fresh = 0;
        if (kind == 1) {
            L.where[q] = dir > 0 ? NB_UP : NB_LO;
            L.x[q] = dir > 0 ? L.up[q] : L.lo[q];
            r.bound_flips++;
        } else {
            int lv = L.head[rpos];
            L.x[lv] = hit;
            if (hit == L.lo[lv]) L.where[lv] = NB_LO;
            else if (hit == L.up[lv]) L.where[lv] = NB_UP;
            else L.where[lv] = hit < L.x[lv] ? NB_LO : NB_UP;  /* not reached */
            L.head[rpos] = q;
            L.where[q] = rpos;
            push_eta(&L, L.d, rpos);
            if (L.neta >= L.cap) { reinvert(&L); fresh = 1; }
        }
        /* anti-cycling: after a run of degenerate steps perturb the bounds
         * (once); if that stalls too, Bland's rule until the objective moves */
        {
            mvg_real gain = theta * MVG_M(fabs)(djq);
            objv = phase == 1 ? inf : 0;
            if (gain <= MVG_EPS * (1 + MVG_M(fabs)(objv))) {
                if (++deg >= o.stall_limit && !o.bland) {
                    if (pert == 0) { perturb(&L, &rng); pert = 1; deg = 0; }
                    else bland = 1;
                }
            } else {
                deg = 0;
                if (!o.bland) bland = 0;
            }
        }
    }

done:
    r.status = st;
    if (st == MVG_OK) lp_finish(&L, p, sig, x, y, z, &r);
    mvg_arena_reset(ws, mark);
    if (rep) *rep = r;
    return st;
}

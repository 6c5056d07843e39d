/* src/recon/recon_robust.c - the robust steps of stage 1 (Hartley §6 made
 * robust to gross mismatches): the initial pair by RANSAC on F, each new
 * view by RANSAC over 6-point DLT resections, points from the two-view
 * pair whose triangulation the most observations agree with, the noise
 * scale from the residuals, and the re-test of every observation against
 * the current model (reprojection error and Hartley's cheirality signs).
 *
 * Thresholds.  Everything here is in the normalized image coordinates of
 * stage 1.  An observation is an inlier when its reprojection error is at
 * most thr = 5 sigma (MVG__RECON_THR_MULT; see recon_internal.h),
 * sigma estimated from the residuals within the current threshold by
 * their median (a Rayleigh distribution's median is sigma sqrt(2 ln 2)),
 * iterated to its fixed point; a Sampson distance (a 1-D distance to the
 * epipolar variety, half-normal, median 0.6745 sigma) is tested against
 * the same thr.  Before any model exists the threshold is 0.01 (about 2
 * px for a 700-px image), enough for RANSAC to find the consensus from
 * which sigma is then estimated. */
#include <string.h>
#include "mvg/fundamental.h"
#include "mvg/homography.h"
#include "recon_internal.h"
#include "recon_proj.h"

#define RB_NCAND 8                           /* initial pairs tried by RANSAC */
#define RB_NDEGEN 20                         /* ... at most, when degenerate   */
#define RB_THR_MULT MVG__RECON_THR_MULT      /* thr = 5 sigma (recon_internal.h) */
#define RB_RAYLEIGH_MED MVG_R(1.1774100225154747)  /* sqrt(2 ln 2)            */
#define RB_HALFNORMAL_MED MVG_R(0.6744897501960817)
#define RB_TRI_MAXPAIR 12                    /* views of a track paired        */
#define RB_VERDICT_ITER 100                  /* samples of the pair verdict    */

/* ------------------------------------------------------------ helpers */

/* median of n >= 1 values (the upper one for even n), reordering a */
static mvg_real rb_median(int n, mvg_real *a)
{
    return mvg__recon_select(n, a, n / 2);
}

/* moves the values <= thr to the front; returns their count */
static int rb_partition(int n, mvg_real *a, mvg_real thr)
{
    int i, m = 0;
    for (i = 0; i < n; i++)
        if (a[i] <= thr) {
            mvg_real tmp = a[m];
            a[m++] = a[i];
            a[i] = tmp;
        }
    return m;
}

/* samples needed for an all-inlier sample of size s with probability
 * 0.999 at inlier fraction w, capped */
static int rb_needed(mvg_real w, int s, int cap)
{
    mvg_real ws = 1, den, need;
    int i;
    for (i = 0; i < s; i++) ws *= w;
    if (ws >= 1) return 1;
    if (ws <= 0) return cap;
    den = mvg_log1p(-ws);
    if (!(den < 0)) return cap;
    need = mvg_log(MVG_R(0.001)) / den;
    if (!(need < (mvg_real)cap)) return cap;
    i = (int)need;
    return (mvg_real)i < need ? i + 1 : i;
}

/* reprojection error of homogeneous X (4) by camera P (12) at x (2) */
static mvg_real rb_err(const mvg_real *P, const mvg_real *X, const mvg_real *x)
{
    mvg_real y[3], du, dv;
    int r;
    for (r = 0; r < 3; r++)
        y[r] = P[4 * r] * X[0] + P[4 * r + 1] * X[1] + P[4 * r + 2] * X[2] + P[4 * r + 3] * X[3];
    if (y[2] == 0) return MVG_REAL_MAX;
    du = y[0] / y[2] - x[0];
    dv = y[1] / y[2] - x[1];
    du = MVG_M(sqrt)(du * du + dv * dv);
    return isfinite(du) ? du : MVG_REAL_MAX;
}

mvg_real mvg__recon_err(const proj_ctx *c, int k)
{
    const mvg_obs *o = &c->t->obs[k];
    mvg_real xy[2];
    mvg__recon_obs_xy(c, k, xy);
    return rb_err(c->x + 12 * o->view, c->x + 12 * c->nv + 4 * o->track, xy);
}

/* sigma from the median of the values within thr, iterated with thr =
 * max(5 sigma, floor) to its fixed point (med_to_sigma converts the
 * median).  From a threshold below the noise the truncated median grows
 * the threshold by about half each round; from one above, outliers
 * beyond 5 sigma drop out.  Never the median of all: with more than
 * half of the values outliers (a pair at 30% mismatches) it would be an
 * outlier.  Fewer than 5 within thr: thr doubles.  a (n) is reordered. */
static mvg_real rb_scale_iter(int n, mvg_real *a, mvg_real thr, mvg_real floor,
                              mvg_real med_to_sigma, mvg_real *sigma)
{
    int it, need = n < 5 ? n : 5;
    *sigma = thr / RB_THR_MULT;
    for (it = 0; it < 40 && n > 0; it++) {
        int m = rb_partition(n, a, thr);
        mvg_real tn;
        if (m < need) {
            thr *= 2;
            continue;
        }
        *sigma = rb_median(m, a) * med_to_sigma;
        tn = RB_THR_MULT * *sigma;
        if (tn < floor) tn = floor;
        if (MVG_M(fabs)(tn - thr) <= MVG_R(0.01) * thr) {
            thr = tn;
            break;
        }
        thr = tn;
    }
    return thr;
}

/* ------------------------------------------------------- the initial pair */

typedef struct rb_pair {
    mvg_real *x1, *x2, *d, *disp;
    int *trk;
    unsigned char *mask, *mbest;
    unsigned char *cons;      /* candidate i's F consensus (its mask), a bit
                                 a match, at cons + i cbytes             */
    size_t cbytes;
    size_t np, mv;            /* the plan's sizes (rb_pair_scratch)      */
    size_t top;               /* the arena's mark below disp | d         */
    struct rb_cands *cand;    /* the candidates' table                   */
} rb_pair;

/* The candidate pairs (at most RB_NDEGEN): views ca < cb, median
 * displacement cd; once fitted, inliers nin, verdict vd (-1 not asked,
 * else MVG_PAIR_*) and its seed, threshold, noise, F and the GRIC pair g.
 * In the arena (rb_pair_plan), not the frame of mvg__recon_pair_robust:
 * that frame is under the RANSACs of the initial pair, the deepest chain
 * of the stack (3,280 bytes on M7 with the table, issue 22 session 9). */
typedef struct rb_cands {
    int ca[RB_NDEGEN], cb[RB_NDEGEN], nin[RB_NDEGEN];
    signed char vd[RB_NDEGEN];
    uint64_t vseed[RB_NDEGEN];
    mvg_real cd[RB_NDEGEN], thr[RB_NDEGEN], sig[RB_NDEGEN], F[RB_NDEGEN][9], g[RB_NDEGEN][2];
} rb_cands;

/* disp | d, the last block of the pair's tables (2 np + 2 mv reals): read
 * by the gathering, the displacements and the fit, dead during a verdict,
 * which runs where they are (rb_pair_verdict) and takes them again after:
 * at the same mark, the same size, so the same addresses.  0: no room. */
static int rb_pair_scratch(mvg_arena *ws, rb_pair *p)
{
    mvg_real *s = mvg_arena_reals(ws, mvg_size_add(mvg_size_mul(2, p->np), mvg_size_mul(2, p->mv)));
    if (!s) return 0;
    p->disp = s;
    p->d = s + 2 * p->np;
    return 1;
}

/* The allocation plan of mvg__recon_pair_robust (and of its size query):
 * the pair counts cnt (nv^2 ints), the candidates' table (rb_cands), the
 * matches' table p (x1 | x2: 4 mv
 * reals; trk: mv ints; mask | mbest: 2 mv bytes, mv = min(np, no) the most
 * tracks two views share; the candidates' consensus sets, RB_NDEGEN
 * bitsets of mv bits; then disp | d, 2 np + 2 mv reals, rb_pair_scratch),
 * then room for the steps on a candidate's m <= mv matches, one after
 * another: F's RANSAC and the refit (4 m reals, then the 8-point F) above
 * disp | d; the verdict (mvg_pair_degeneracy on the consensus compacted
 * in x1 and x2 themselves) where disp | d were, dead while it runs.
 * Before issue 22's session 10 the verdict took a compacted copy (4 m
 * reals) above disp | d: 3,200 bytes more at 15 x 50 in double, which
 * set stage 1's part of the pipeline's query. */
static mvg_status rb_pair_plan(int nv, int np, int no, mvg_arena *ws, int **cnt, rb_pair *p)
{
    size_t mv = (size_t)(np < no ? np : no), mark;
    mvg_status st;
    p->np = (size_t)np;
    p->mv = mv;
    *cnt = mvg_arena_ints(ws, mvg_size_mul((size_t)nv, (size_t)nv));
    p->cand = (rb_cands *)mvg_arena_alloc(ws, sizeof(rb_cands));
    p->x1 = mvg_arena_reals(ws, mvg_size_mul(4, mv));
    p->trk = mvg_arena_ints(ws, mv);
    p->mask = (unsigned char *)mvg_arena_alloc(ws, mvg_size_mul(2, mv));
    p->cons = (unsigned char *)mvg_arena_alloc(ws, mvg_size_mul(RB_NDEGEN, (mv + 7) / 8));
    if (!*cnt || !p->cand || !p->x1 || !p->trk || !p->mask || !p->cons) return MVG_ENOMEM;
    p->cbytes = (mv + 7) / 8;
    p->x2 = p->x1 + 2 * mv;
    p->mbest = p->mask + mv;
    p->top = mvg_arena_mark(ws);
    /* the verdict, where disp | d will be */
    if ((st = mvg_arena_need(ws, mvg_pair_degeneracy_workspace((int)mv))) != MVG_OK) return st;
    if (!rb_pair_scratch(ws, p)) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_fundamental_ransac_workspace((int)mv))) != MVG_OK) return st;
    mark = mvg_arena_mark(ws);
    if (!mvg_arena_reals(ws, mvg_size_mul(4, mv > 0 ? mv : 1))) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_fundamental_8pt_workspace((int)mv))) != MVG_OK) return st;
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

size_t mvg__recon_pair_robust_workspace(int nv, int np, int no)
{
    mvg_arena a;
    int *cnt;
    rb_pair p;
    if (nv < 0 || np < 0 || no < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, rb_pair_plan(nv, np, no, &a, &cnt, &p));
}

/* the matches of views a, b (normalized) into p->x1, x2, tracks into
 * p->trk; returns their count */
static int rb_gather_pair(const proj_ctx *c, int a, int b, rb_pair *p)
{
    int k, n = 0;
    for (k = c->vptr[b]; k < c->vptr[b + 1]; k++) {
        int o = c->vobs[k], tr = c->t->obs[o].track;
        mvg__recon_obs_xy(c, o, p->disp + 2 * tr);
        c->fpt[tr] = 1;
    }
    for (k = c->vptr[a]; k < c->vptr[a + 1]; k++) {
        int o = c->vobs[k], tr = c->t->obs[o].track;
        if (!c->fpt[tr]) continue;
        mvg__recon_obs_xy(c, o, p->x1 + 2 * n);
        p->x2[2 * n] = p->disp[2 * tr];
        p->x2[2 * n + 1] = p->disp[2 * tr + 1];
        p->trk[n++] = tr;
    }
    for (k = c->vptr[b]; k < c->vptr[b + 1]; k++) c->fpt[c->t->obs[c->vobs[k]].track] = 0;
    return n;
}

/* The matches i < n of p with p->mask[i] set, in order, into y1 and y2
 * (2 each); returns their count.  y1, y2 may be p->x1, p->x2 themselves
 * (compacted forwards: no match is overwritten before it is read). */
static int rb_compact(int n, const rb_pair *p, mvg_real *y1, mvg_real *y2)
{
    int i, m = 0;
    for (i = 0; i < n; i++)
        if (p->mask[i]) {
            y1[2 * m] = p->x1[2 * i];
            y1[2 * m + 1] = p->x1[2 * i + 1];
            y2[2 * m] = p->x2[2 * i];
            y2[2 * m + 1] = p->x2[2 * i + 1];
            m++;
        }
    return m;
}

/* RANSAC F on n matches, then the consensus and (unless fixed) the scale
 * iterated: F refit on the matches within thr, thr from their Sampson
 * distances.  *n_in (0 when F fails), mask, *thr, *sigma out. */
static mvg_status rb_pair_fit(proj_ctx *c, int n, rb_pair *p, mvg_real F[9], int *n_in,
                              mvg_real *thr, mvg_real *sigma)
{
    mvg_ransac_options ro;
    mvg_ransac_report rr;
    mvg_real t0 = *thr;
    int it, i, m = 0;
    mvg_status st;
    mvg_ransac_options_default(&ro);
    ro.threshold = t0;
    ro.seed = mvg_rng_u64(&c->rng);
    ro.max_iter = c->ransac_iter;
    /* 99%: a candidate's RANSAC needs only a good start, the consensus
     * is then grown by the scale iteration and refit (and a missed
     * candidate has others beside it); 99.9% cost a third more samples */
    ro.confidence = MVG_R(0.99);
    *n_in = 0;
    st = mvg_fundamental_ransac(n, p->x1, 2, p->x2, 2, &ro, F, p->mask, &rr, c->ws);
    if (st == MVG_ENOMEM) return st;
    if (st != MVG_OK) return MVG_OK;
    for (it = 0; it < 8; it++) {
        mvg_real tn = t0;
        int changed = 0;
        st = mvg_fundamental_sampson(F, n, p->x1, 2, p->x2, 2, p->d);
        if (st != MVG_OK) return MVG_OK;
        for (i = 0; i < n; i++) p->d[i] = MVG_M(fabs)(p->d[i]);
        if (!c->thr_fixed) {
            /* the Sampson distances reordered by the scale estimate: a copy */
            mvg_real *cp = p->disp;      /* 2 np >= n reals, free here */
            for (i = 0; i < n; i++) cp[i] = p->d[i];
            tn = rb_scale_iter(n, cp, t0, c->floor, 1 / RB_HALFNORMAL_MED, sigma);
        }
        m = 0;
        for (i = 0; i < n; i++) {
            unsigned char in = (unsigned char)(p->d[i] <= tn);
            changed |= in != p->mask[i];
            p->mask[i] = in;
            m += in;
        }
        t0 = tn;
        if (m < 8) return MVG_OK;
        if (!changed && it > 0) break;
        {   /* refit on the consensus (compacted into d's space: 4 m <= 6 n) */
            size_t mk = mvg_arena_mark(c->ws);
            mvg_real *y1 = mvg_arena_reals(c->ws, 4 * (size_t)m), *y2;
            if (!y1) return MVG_ENOMEM;
            y2 = y1 + 2 * m;
            rb_compact(n, p, y1, y2);
            st = mvg_fundamental_8pt(m, y1, 2, y2, 2, F, c->ws);
            mvg_arena_reset(c->ws, mk);
            if (st == MVG_ENOMEM) return st;
            if (st != MVG_OK) return MVG_OK;
        }
    }
    *n_in = m;
    *thr = t0;
    return MVG_OK;
}

/* F or a homography for the n matches of p (GRIC, mvg/homography.h; its
 * RANSACs seeded by seed): *verdict MVG_PAIR_*, g = (GRIC of F, GRIC of
 * H).  The consensus is compacted in p->x1 and p->x2 themselves (the
 * caller gathers them again before reading them), and the verdict runs
 * where disp | d are (dead here: rb_pair_plan), taken again after. */
static mvg_status rb_pair_verdict(proj_ctx *c, int n, rb_pair *p, mvg_real thr,
                                  mvg_real sig, uint64_t seed, int *verdict, mvg_real g[2])
{
    mvg_pair_degeneracy_options dopt;
    mvg_pair_degeneracy_report drep;
    mvg_status st;
    size_t mark = mvg_arena_mark(c->ws);
    mvg_real *disp = p->disp;
    int m;
    *verdict = MVG_PAIR_GENERAL;
    g[0] = g[1] = 0;
    /* judged on F's consensus (p->mask): its own F RANSAC then ends at
     * once and the H RANSAC needs few samples where H is true (the
     * consensus is then mostly H's); where it is not, a short H RANSAC
     * finds no homography either.  Without this the two RANSACs ran to
     * their sample limit on every general pair: half of a clean run.
     * Compacted forwards (m <= i), so no match is overwritten before it
     * is read; the same matches in the same order as a copy */
    m = rb_compact(n, p, p->x1, p->x2);
    mvg_pair_degeneracy_options_default(&dopt);
    dopt.threshold = thr;
    dopt.sigma = sig > 0 ? sig : thr / RB_THR_MULT;
    dopt.ransac.seed = seed;
    dopt.ransac.max_iter = c->ransac_iter < RB_VERDICT_ITER ? c->ransac_iter : RB_VERDICT_ITER;
    mvg_arena_reset(c->ws, p->top);           /* disp | d released */
    st = mvg_pair_degeneracy(m, p->x1, 2, p->x2, 2, &dopt, NULL, NULL, &drep, c->ws);
    /* disp | d again: the mark and the size of the plan, so the same
     * block (never short: it was there before) */
    if (mvg_arena_mark(c->ws) != p->top || !rb_pair_scratch(c->ws, p) || p->disp != disp ||
        mvg_arena_mark(c->ws) != mark)
        return MVG_ENOMEM;
    if (st == MVG_ENOMEM) return st;
    if (st != MVG_OK) return MVG_OK;
    /* (decided by GRIC and, where GRIC's margin is within the noise at
     * 30-50 matches, by the parallax of F's inliers with respect to H:
     * drep.by_parallax) */
    *verdict = (int)drep.verdict;
    g[0] = drep.gric_f;
    g[1] = drep.gric_h;
    return MVG_OK;
}

/* Among the nfit fitted candidates, the open ones (inliers nin > 0, the
 * verdict vd not asked or general): returns the one with the most inliers
 * (the first of ties), -1 when none is open; *win = the first (the widest)
 * open one with at least 90% of its inliers (set only when one is open). */
static int rb_pair_top(int nfit, const int *nin, const signed char *vd, int *win)
{
    int i, top = -1;
    for (i = 0; i < nfit; i++)
        if (nin[i] > 0 && vd[i] <= MVG_PAIR_GENERAL && (top < 0 || nin[i] > nin[top])) top = i;
    if (top < 0) return -1;
    for (i = 0; i < nfit; i++)
        if (nin[i] > 0 && vd[i] <= MVG_PAIR_GENERAL && 10 * nin[i] >= 9 * nin[top]) break;
    *win = i;
    return top;
}

/* Whether the choice among the candidates is already made by the nfit
 * fitted first (the widest): the winner is the widest open candidate with
 * at least 90% of the most inliers, and no candidate still to fit can
 * have more inliers than the tracks its pair shares (cnt).  So when the
 * widest open candidate within 90% of the most fitted inliers is also
 * within 90% of every unfitted candidate's shared tracks, fitting them
 * cannot move the 90% mark above it, nor put a wider one before it: the
 * fits left would not change the winner, only spend their RANSACs.  The
 * verdicts (rb_pair_verdict) are asked as before of the winner and of
 * the most inliers among those fitted; when one is a homography it is
 * dropped and the rule asked again (more candidates fitted as needed).
 * The fits taken draw the same seeds in the same order as fitting all
 * RB_NCAND did (each fit's draws are its own, made in candidate order),
 * so the pair, its F and consensus are the ones of fitting all when the
 * candidates asked are general; only the random state after differs (the
 * resections' samples, drawn only where a view has outliers).  On clean
 * tracks every pair's inliers are about its shared tracks and the first
 * fit decides; with mismatches (a pair at 10% mismatches keeps ~81% of
 * its tracks) the rule seldom holds and every candidate is fitted as
 * before.  Measured (issue 22, session 9): 15 x 50 8 -> 1 RANSAC of F. */
static int rb_pair_settled(int nfit, int nc, const int *nin, const signed char *vd,
                           const int *ca, const int *cb, const int *cnt, int nv)
{
    int i, win;
    if (rb_pair_top(nfit, nin, vd, &win) < 0) return 0;
    for (i = nfit; i < nc; i++)
        if (10 * nin[win] < 9 * cnt[ca[i] * nv + cb[i]]) return 0;
    return 1;
}

/* out of line (GCC): with link-time optimisation its frame (the RANSACs of
 * F and H and the pair's degeneracy tests inlined) was merged into its one
 * caller's, mvg_recon_projective, under which every bundle of stage 1
 * runs; it runs on the initial pair only, so its frame stays off that
 * chain (docs/bench/embedded.md "LTO, session 11") */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
mvg_status mvg__recon_pair_robust(proj_ctx *c, int min_shared, const int *excl, int n_excl,
                                 int *pa, int *pb, mvg_real F[9], mvg_recon_projective_report *r,
                                 unsigned *degen)
{
    size_t mark = mvg_arena_mark(c->ws);
    int nv = c->nv, np = c->np;
    int *cnt, a, b, k, j, best = 0, nc = 0, *ca, *cb, ci;
    int n_rot = 0, n_plane = 0;
    mvg_real *cd;
    rb_pair p;
    mvg_status st = MVG_OK;
    *pa = *pb = -1;
    *degen = 0;
    if (rb_pair_plan(nv, np, c->no, c->ws, &cnt, &p) != MVG_OK) {
        mvg_arena_reset(c->ws, mark);
        return MVG_ENOMEM;
    }
    ca = p.cand->ca;
    cb = p.cand->cb;
    cd = p.cand->cd;
    for (k = 0; k < np; k++) c->fpt[k] = 0;
    for (k = 0; k < nv * nv; k++) cnt[k] = 0;
    for (j = 0; j < np; j++)
        for (k = c->tptr[j]; k < c->tptr[j + 1]; k++) {
            int l, va = c->t->obs[c->tobs[k]].view;
            for (l = k + 1; l < c->tptr[j + 1]; l++) {
                int vb = c->t->obs[c->tobs[l]].view;
                cnt[va < vb ? va * nv + vb : vb * nv + va]++;
            }
        }
    for (k = 0; k < nv * nv; k++)
        if (cnt[k] > best) best = cnt[k];
    r->pair_shared = 0;
    if (best < min_shared) {
        mvg_arena_reset(c->ws, mark);
        return MVG_OK;
    }
    /* candidates: >= 90% of the most shared tracks, by median displacement
     * (robust to the mismatches' random displacements) */
    for (a = 0; a < nv; a++)
        for (b = a + 1; b < nv; b++) {
            int n, i, skip = 0;
            mvg_real med;
            if (cnt[a * nv + b] < min_shared || 10 * cnt[a * nv + b] < 9 * best) continue;
            for (i = 0; i < n_excl; i++) skip |= excl[i] == a * nv + b;
            if (skip) continue;
            n = rb_gather_pair(c, a, b, &p);
            for (i = 0; i < n; i++) {
                mvg_real dx = p.x1[2 * i] - p.x2[2 * i], dy = p.x1[2 * i + 1] - p.x2[2 * i + 1];
                p.d[i] = dx * dx + dy * dy;
            }
            med = n > 0 ? rb_median(n, p.d) : 0;
            /* kept: the RB_NDEGEN widest, widest first (ties: first found) */
            if (nc < RB_NDEGEN) i = nc++;
            else if (!(med > cd[RB_NDEGEN - 1])) continue;
            else i = RB_NDEGEN - 1;
            for (; i > 0 && cd[i - 1] < med; i--) {
                cd[i] = cd[i - 1];
                ca[i] = ca[i - 1];
                cb[i] = cb[i - 1];
            }
            cd[i] = med;
            ca[i] = a;
            cb[i] = b;
        }
    /* RANSAC on the candidates: the most inliers wins, the widest of those
     * within 90% of it; pairs a homography explains as well are skipped
     * (fits until RB_NCAND candidates are open - fitted with min_shared
     * inliers and not judged a homography -, RB_NDEGEN in all).  The
     * verdict (GRIC, rb_pair_verdict: two RANSACs of its own) is asked
     * only where it decides: of the winner and of the candidate with the
     * most inliers (which sets the 90% mark); when either is a homography
     * it is dropped, another candidate is fitted, and the choice made
     * again.  When every candidate is general - the usual case - this is
     * the choice of judging every candidate, with the same seeds (the
     * verdicts' are drawn where they were) and the same random state
     * after; when some are not, a homography pair never judged (never the
     * winner nor the most inliers) still holds its place among the
     * RB_NCAND.  Measured (issue 22, session 8): 15 x 50 8 verdicts -> 1-2,
     * docs/bench/pipeline.md "Stage 1 (session 8)". */
    {
        int nfit = 0, nopen = 0, win = -1, top, n, i, q;
        int *nin = p.cand->nin;
        signed char *vd = p.cand->vd;    /* verdict: -1 not asked, else MVG_PAIR_* */
        uint64_t *vseed = p.cand->vseed;
        mvg_real *thr_c = p.cand->thr, *sig_c = p.cand->sig, (*Fs)[9] = p.cand->F,
                 (*gc)[2] = p.cand->g;
        for (;;) {
            while (nfit < nc && nopen < RB_NCAND &&
                   !rb_pair_settled(nfit, nc, nin, vd, ca, cb, cnt, nv)) {
                int ni;
                mvg_real thr = c->thr, sig = 0;
                unsigned char *bits = p.cons + (size_t)nfit * p.cbytes;
                ci = nfit++;
                n = rb_gather_pair(c, ca[ci], cb[ci], &p);
                nin[ci] = 0;
                vd[ci] = -1;
                st = rb_pair_fit(c, n, &p, Fs[ci], &ni, &thr, &sig);
                if (st != MVG_OK) goto done;
                if (ni < min_shared) continue;
                vseed[ci] = mvg_rng_u64(&c->rng);
                memset(bits, 0, p.cbytes);
                for (i = 0; i < n; i++)
                    if (p.mask[i]) bits[i >> 3] = (unsigned char)(bits[i >> 3] | (1u << (i & 7)));
                nin[ci] = ni;
                thr_c[ci] = thr;
                sig_c[ci] = sig;
                nopen++;
            }
            /* among the open candidates: the most inliers, the widest
             * within 90% of it */
            if ((top = rb_pair_top(nfit, nin, vd, &win)) < 0) break;
            for (q = 0; q < 2; q++) {
                int k2 = q ? top : win, verdict;
                const unsigned char *bits = p.cons + (size_t)k2 * p.cbytes;
                if (vd[k2] >= 0) continue;
                n = rb_gather_pair(c, ca[k2], cb[k2], &p);
                for (i = 0; i < n; i++) p.mask[i] = (unsigned char)((bits[i >> 3] >> (i & 7)) & 1u);
                st = rb_pair_verdict(c, n, &p, thr_c[k2], sig_c[k2], vseed[k2], &verdict, gc[k2]);
                if (st != MVG_OK) goto done;
                vd[k2] = (signed char)verdict;
                if (verdict == MVG_PAIR_GENERAL) continue;
                if (verdict == MVG_PAIR_HOMOGRAPHY_ROTATION) n_rot++;
                else n_plane++;
                nopen--;
            }
            if (vd[win] == MVG_PAIR_GENERAL && vd[top] == MVG_PAIR_GENERAL) break;
            win = -1;
        }
        if (win < 0) {
            if (nfit > 0 && vd[0] >= 0) {             /* the widest's figures */
                r->pair_gric[0] = gc[0][0];
                r->pair_gric[1] = gc[0][1];
            }
            if (n_rot + n_plane > 0)
                *degen = n_rot >= n_plane ? MVG_RECON_DEGEN_NO_PARALLAX : MVG_RECON_DEGEN_PLANAR;
            goto done;
        }
        r->pair_gric[0] = gc[win][0];
        r->pair_gric[1] = gc[win][1];
        n = rb_gather_pair(c, ca[win], cb[win], &p);
        for (i = 0; i < 9; i++) F[i] = Fs[win][i];
        st = mvg_fundamental_sampson(F, n, p.x1, 2, p.x2, 2, p.d);
        if (st != MVG_OK) { st = MVG_OK; goto done; }
        for (i = 0; i < n; i++) c->fpt[p.trk[i]] = (unsigned char)(MVG_M(fabs)(p.d[i]) <= thr_c[win]);
        *pa = ca[win];
        *pb = cb[win];
        r->pair_shared = cnt[ca[win] * nv + cb[win]];
        r->pair_inliers = nin[win];
        if (!c->thr_fixed) {
            c->thr = thr_c[win];
            c->sigma = sig_c[win];
        }
    }
done:
    mvg_arena_reset(c->ws, mark);
    if (st == MVG_OK && *pa < 0) r->pair_shared = best;
    return st;
}

/* --------------------------------------------------------- resection */

/* The blocks of the resection's and the triangulation's plans: r n reals
 * (*x), n ints (*oi), 2 n bytes (*mask), then room for need bytes (the
 * DLTs' workspace). */
static mvg_status rb_plan(size_t r, size_t n, size_t need, mvg_arena *ws, mvg_real **x,
                          int **oi, unsigned char **mask)
{
    *x = mvg_arena_reals(ws, mvg_size_mul(r, n));
    *oi = mvg_arena_ints(ws, n);
    *mask = (unsigned char *)mvg_arena_alloc(ws, mvg_size_mul(2, n));
    if (!*x || !*oi || !*mask) return MVG_ENOMEM;
    return mvg_arena_need(ws, need);
}

/* The allocation plan of mvg__recon_resect_robust (and of its size query,
 * for n = min(np, no), the most reconstructed tracks a view sees): X | x |
 * Xc | xc (12 n reals), the observations' index (n ints), mask | mbest
 * (2 n bytes), then room for the DLT resections (of n points at most). */
static mvg_status rb_resect_plan(int n, mvg_arena *ws, mvg_real **X, int **oi,
                                 unsigned char **mask)
{
    return rb_plan(12, (size_t)n, mvg__resect_h_workspace(n > 6 ? n : 6), ws, X, oi, mask);
}

size_t mvg__recon_resect_robust_workspace(int nv, int np, int no)
{
    mvg_arena a;
    mvg_real *X;
    int *oi;
    unsigned char *mask;
    (void)nv;
    if (np < 0 || no < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, rb_resect_plan(np < no ? np : no, &a, &X, &oi, &mask));
}

/* The resection's consensus: its points come from few views yet, so a
 * true observation misses its prediction by the point's error as well as
 * the noise: the test is at four times the threshold (the re-test after the
 * next bundle applies the threshold itself). */
#define RB_RESECT_MULT MVG_R(4.0)

static int rb_count(const mvg_real P[12], int n, const mvg_real *X, const mvg_real *x,
                    mvg_real thr, unsigned char *mask)
{
    int i, m = 0;
    for (i = 0; i < n; i++) {
        unsigned char in = (unsigned char)(rb_err(P, X + 4 * i, x + 2 * i) <= thr);
        mask[i] = in;
        m += in;
    }
    return m;
}

/* point i of X | x (4 + 2 reals) into slot m of Xc | xc */
static void rb_put(const mvg_real *X, const mvg_real *x, int i, mvg_real *Xc, mvg_real *xc, int m)
{
    memcpy(Xc + 4 * m, X + 4 * i, 4 * sizeof *X);
    memcpy(xc + 2 * m, x + 2 * i, 2 * sizeof *x);
}

mvg_status mvg__recon_resect_robust(proj_ctx *c, int v, int min_resection, mvg_real P[12],
                                   int *ok, int *few)
{
    size_t mark = mvg_arena_mark(c->ws);
    int n = 0, k, i, it, lim, best = -1, *oi, all;
    mvg_real *X, *x, *Xc, *xc, Pc[12], ratio;
    unsigned char *mask, *mbest;
    mvg_status st = MVG_OK;
    *ok = *few = 0;
    for (k = c->vptr[v]; k < c->vptr[v + 1]; k++) n += c->pok[c->t->obs[c->vobs[k]].track];
    if (n < min_resection) return MVG_OK;
    if (rb_resect_plan(n, c->ws, &X, &oi, &mask) != MVG_OK) {
        mvg_arena_reset(c->ws, mark);
        return MVG_ENOMEM;
    }
    x = X + 4 * n;
    Xc = x + 2 * n;
    xc = Xc + 4 * n;
    mbest = mask + n;
    i = 0;
    for (k = c->vptr[v]; k < c->vptr[v + 1]; k++) {
        int o = c->vobs[k], tr = c->t->obs[o].track, l;
        if (!c->pok[tr]) continue;
        for (l = 0; l < 4; l++) X[4 * i + l] = c->x[12 * c->nv + 4 * tr + l];
        mvg__recon_obs_xy(c, o, x + 2 * i);
        oi[i++] = o;
    }
    /* all of them first: clean views need no sampling */
    st = mvg__resect_h(n, X, x, Pc, &ratio, c->ws);
    if (st == MVG_ENOMEM) goto done;
    if (st == MVG_OK && ratio < MVG_R(0.5)) {
        best = rb_count(Pc, n, X, x, RB_RESECT_MULT * c->thr, mbest);
        memcpy(P, Pc, sizeof Pc);
    }
    all = best == n;         /* P is the fit on every point, all agree */
    lim = all ? 0 : rb_needed((mvg_real)(best > 0 ? best : 0) / (mvg_real)n, 6, c->ransac_iter);
    for (it = 0; it < lim; it++) {
        int s[6], a, m;
        for (a = 0; a < 6; a++) {
            int b, dup;
            do {
                s[a] = (int)mvg_rng_below(&c->rng, (uint32_t)n);
                dup = 0;
                for (b = 0; b < a; b++) dup |= s[b] == s[a];
            } while (dup);
            rb_put(X, x, s[a], Xc, xc, a);
        }
        st = mvg__resect_h(6, Xc, xc, Pc, &ratio, c->ws);
        if (st == MVG_ENOMEM) goto done;
        if (st != MVG_OK || !(ratio < MVG_R(0.5))) continue;
        m = rb_count(Pc, n, X, x, RB_RESECT_MULT * c->thr, mask);
        if (m > best) {
            best = m;
            memcpy(P, Pc, sizeof Pc);
            memcpy(mbest, mask, (size_t)n);
            lim = rb_needed((mvg_real)best / (mvg_real)n, 6, c->ransac_iter);
        }
    }
    /* refit on the consensus until it stops changing.  Not when the
     * consensus of the fit on all the points is all of them (best == n
     * before any sample, lim = 0): the refit would solve the same system
     * again (the same rows in the same order, hence the same P to the bit
     * and the same consensus) - half of the resections of a clean view
     * (issue 22, session 9: 26 -> 13 DLTs on 15 x 50) */
    for (it = all ? 4 : 0; it < 4 && best >= 6; it++) {
        int m = 0, same = 1;
        for (k = 0; k < n; k++) {
            if (!mbest[k]) continue;
            rb_put(X, x, k, Xc, xc, m++);
        }
        st = mvg__resect_h(m, Xc, xc, Pc, &ratio, c->ws);
        if (st == MVG_ENOMEM) goto done;
        if (st != MVG_OK || !(ratio < MVG_R(0.5))) break;
        m = rb_count(Pc, n, X, x, RB_RESECT_MULT * c->thr, mask);
        if (m < best) break;
        for (k = 0; k < n; k++) same &= mask[k] == mbest[k];
        best = m;
        memcpy(P, Pc, sizeof Pc);
        memcpy(mbest, mask, (size_t)n);
        if (same) break;
    }
    st = MVG_OK;
    if (best < min_resection || !((mvg_real)best > c->min_inlier_ratio * (mvg_real)n)) {
        *few = best >= 0;
        goto done;
    }
    *ok = 1;
    for (k = 0; k < n; k++) c->act[oi[k]] = mbest[k];
done:
    mvg_arena_reset(c->ws, mark);
    return st;
}

/* ------------------------------------------------------ triangulation */

/* The allocation plan of mvg__recon_tri_robust (and of its size query,
 * for len = n_views, the most observations a track has): x | xs (4 len
 * reals), the observations' index (len ints), mask | mbest (2 len bytes),
 * then room for the DLT triangulations (of 2..len views). */
static mvg_status rb_tri_plan(int len, mvg_arena *ws, mvg_real **x, int **oi,
                              unsigned char **mask)
{
    return rb_plan(4, (size_t)(len > 0 ? len : 1), mvg__tri_h_workspace(len > 2 ? len : 2), ws,
                   x, oi, mask);                            /* n >= 2 views */
}

size_t mvg__recon_tri_robust_workspace(int nv)
{
    mvg_arena a;
    mvg_real *x;
    int *oi;
    unsigned char *mask;
    if (nv < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, rb_tri_plan(nv, &a, &x, &oi, &mask));
}

/* The observations of track j in estimated views, in track order: their
 * points (normalized) into x (2 each), indices into oi, cameras into
 * c->Ps; returns their count. */
static int rb_track_obs(proj_ctx *c, int j, mvg_real *x, int *oi)
{
    int k, n = 0;
    for (k = c->tptr[j]; k < c->tptr[j + 1]; k++) {
        int o = c->tobs[k], v = c->t->obs[o].view;
        if (!c->vok[v]) continue;
        c->Ps[n] = c->x + 12 * v;
        mvg__recon_obs_xy(c, o, x + 2 * n);
        oi[n++] = o;
    }
    return n;
}

/* The n observations oi (points x, 2 each) of a track that X (4) fits
 * within the threshold: mask[k] = 1 for those; returns their count, and
 * with ss the sum of their squared reprojection errors. */
static int rb_tri_count(const proj_ctx *c, int n, const int *oi, const mvg_real *X,
                        const mvg_real *x, unsigned char *mask, mvg_real *ss)
{
    mvg_real acc = 0;
    int k, m = 0;
    for (k = 0; k < n; k++) {
        mvg_real e = rb_err(c->x + 12 * c->t->obs[oi[k]].view, X, x + 2 * k);
        mask[k] = (unsigned char)(e <= c->thr);
        if (mask[k]) {
            m++;
            if (ss) acc += e * e;
        }
    }
    if (ss) *ss = acc;
    return m;
}

mvg_status mvg__recon_tri_robust(proj_ctx *c, int j, mvg_real max_ratio)
{
    size_t mark = mvg_arena_mark(c->ws);
    int len = c->tptr[j + 1] - c->tptr[j], n = 0, k, a, b, best = 0, m;
    mvg_real *x, *xs, X[4], Xb[4], ratio, bss = MVG_REAL_MAX;
    const mvg_real *Pp[2];
    int *oi;
    unsigned char *mask, *mbest;
    mvg_status st = MVG_OK;
    c->pok[j] = 0;
    if (rb_tri_plan(len, c->ws, &x, &oi, &mask) != MVG_OK) {
        mvg_arena_reset(c->ws, mark);
        return MVG_ENOMEM;
    }
    xs = x + 2 * len;
    mbest = mask + len;
    n = rb_track_obs(c, j, x, oi);
    if (n < 2) goto done;
#define RB_CAM(i) (c->x + 12 * c->t->obs[oi[i]].view)
    st = mvg__tri_h(n, c->Ps, x, X, &ratio, c->ws);
    if (st == MVG_ENOMEM) goto done;
    if (st == MVG_OK && ratio < max_ratio) {
        m = rb_tri_count(c, n, oi, X, x, mbest, NULL);
        if (m == n) {
            best = n;
            for (k = 0; k < 4; k++) Xb[k] = X[k];
        }
    }
    if (best < n && n >= 3) {
        /* the two-view triangulation most observations agree with */
        int lim = n < RB_TRI_MAXPAIR ? n : RB_TRI_MAXPAIR;
        best = 0;
        for (a = 0; a < lim; a++)
            for (b = a + 1; b < lim; b++) {
                mvg_real ss;
                Pp[0] = RB_CAM(a);
                Pp[1] = RB_CAM(b);
                xs[0] = x[2 * a];
                xs[1] = x[2 * a + 1];
                xs[2] = x[2 * b];
                xs[3] = x[2 * b + 1];
                st = mvg__tri_h(2, Pp, xs, X, &ratio, c->ws);
                if (st == MVG_ENOMEM) goto done;
                if (st != MVG_OK || !(ratio < max_ratio)) continue;
                m = rb_tri_count(c, n, oi, X, x, mask, &ss);
                if (m > best || (m == best && ss < bss)) {
                    best = m;
                    bss = ss;
                    for (k = 0; k < n; k++) mbest[k] = mask[k];
                }
            }
        if (best >= 2) {       /* the DLT of the consensus */
            m = 0;
            for (k = 0; k < n; k++)
                if (mbest[k]) {
                    c->Ps[m] = RB_CAM(k);
                    xs[2 * m] = x[2 * k];
                    xs[2 * m + 1] = x[2 * k + 1];
                    m++;
                }
            /* xs has room for len >= m points only from its own start: x's
             * second half; m <= n <= len */
            st = mvg__tri_h(m, c->Ps, xs, Xb, &ratio, c->ws);
            if (st == MVG_ENOMEM) goto done;
            if (st != MVG_OK || !(ratio < max_ratio)) best = 0;
            else
                best = rb_tri_count(c, n, oi, Xb, x, mbest, NULL);
        }
    }
#undef RB_CAM
    st = MVG_OK;
    if (best < 2) goto done;
    for (k = 0; k < 4; k++) c->x[12 * c->nv + 4 * j + k] = Xb[k];
    for (k = 0; k < n; k++) c->act[oi[k]] = mbest[k];
    c->pok[j] = 1;
done:
    mvg_arena_reset(c->ws, mark);
    return st;
}

/* ------------------------------------------------------- scale, re-test */

/* active observations per view (of estimated points) and per track (in
 * estimated views): cnt [nv + np] */
static void rb_counts(const proj_ctx *c, int *cnt)
{
    int k;
    for (k = 0; k < c->nv + c->np; k++) cnt[k] = 0;
    for (k = 0; k < c->no; k++) {
        const mvg_obs *o = &c->t->obs[k];
        if (!c->vok[o->view] || !c->pok[o->track] || !c->act[k]) continue;
        cnt[o->view]++;
        cnt[c->nv + o->track]++;
    }
}

/* The reprojection error of observation k standardized to the noise: a
 * least-squares residual is smaller than the noise by its leverage h (the
 * share of the observation's two coordinates the fit absorbs: about 3/2
 * per point observation plus 11/2 per camera observation,
 * h = 3 / (2 n_point) + 11 / (2 n_view)), so e / sqrt(1 - h) for an
 * observation in the fit; one outside it (rejected) is a prediction, e /
 * sqrt(1 + h) with the counts it would add to.  A point seen in two views
 * keeps a quarter of the noise power in its residuals (h = 3/4): without
 * this the noise would be taken as half of what it is. */
static mvg_real rb_std_err(const proj_ctx *c, int k, const int *cnt)
{
    const mvg_obs *o = &c->t->obs[k];
    int in = c->act[k] != 0, nv = cnt[o->view] + !in, np = cnt[c->nv + o->track] + !in;
    mvg_real h = 0, e = mvg__recon_err(c, k);
    if (np > 0) h += MVG_R(1.5) / (mvg_real)np;
    if (nv > 0 && o->view != c->ref) h += MVG_R(5.5) / (mvg_real)nv;
    if (h > MVG_R(0.9)) h = MVG_R(0.9);
    if (e == MVG_REAL_MAX) return e;
    return in ? e / MVG_M(sqrt)(1 - h) : e / MVG_M(sqrt)(1 + h);
}

mvg_status mvg__recon_scale(proj_ctx *c)
{
    size_t mark = mvg_arena_mark(c->ws);
    mvg_real *e = mvg_arena_reals(c->ws, (size_t)(c->no > 0 ? c->no : 1)), sig;
    int *cnt = mvg_arena_ints(c->ws, (size_t)c->nv + (size_t)c->np);
    int k, n = 0;
    if (!e || !cnt) {
        mvg_arena_reset(c->ws, mark);
        return MVG_ENOMEM;
    }
    rb_counts(c, cnt);
    for (k = 0; k < c->no; k++) {
        const mvg_obs *o = &c->t->obs[k];
        if (c->vok[o->view] && c->pok[o->track]) e[n++] = rb_std_err(c, k, cnt);
    }
    if (n > 0) {
        if (c->thr_fixed) {
            int m = rb_partition(n, e, c->thr);
            c->sigma = m > 0 ? rb_median(m, e) / RB_RAYLEIGH_MED : 0;
        } else {
            c->thr = rb_scale_iter(n, e, c->thr, c->floor, 1 / RB_RAYLEIGH_MED, &sig);
            c->sigma = sig;
        }
    }
    mvg_arena_reset(c->ws, mark);
    return MVG_OK;
}

mvg_status mvg__recon_gross(proj_ctx *c, mvg_real mult, int *gross)
{
    size_t mark = mvg_arena_mark(c->ws);
    int *cnt = mvg_arena_ints(c->ws, (size_t)c->nv + (size_t)c->np);
    int k, g = 0;
    if (!cnt) return MVG_ENOMEM;
    rb_counts(c, cnt);
    for (k = 0; k < c->no && !g; k++) {
        const mvg_obs *o = &c->t->obs[k];
        if (c->act[k] && c->vok[o->view] && c->pok[o->track])
            g = !(rb_std_err(c, k, cnt) <= mult * c->thr);   /* not finite: gross */
    }
    mvg_arena_reset(c->ws, mark);
    *gross = g;
    return MVG_OK;
}

/* One half of rb_signs' round: by track (tracks = 1: sout = the points'
 * t_j from the cameras' s_v in sref) or by view (tracks = 0: sout = s_v
 * from t_j), each estimated one set to the sign of the sum over its
 * active observations in estimated counterparts of sign(w) times the
 * counterpart's sign, w = P_v^3 X_j (Hartley §9: the third coordinate of
 * P_v X_j).  w as the sum of the four products of P_v's third row and X_j
 * in the order of their index, each product's operands in either order
 * (the same bits): e's four numbers in E, the counterpart r's at
 * rbase + rstride r. */
static void rb_sign_pass(const proj_ctx *c, int tracks, const signed char *sref,
                         signed char *sout)
{
    int ne = tracks ? c->np : c->nv, e, l, rstride = tracks ? 12 : 4;
    const int *ptr = tracks ? c->tptr : c->vptr, *lst = tracks ? c->tobs : c->vobs;
    const unsigned char *ok = tracks ? c->pok : c->vok, *okr = tracks ? c->vok : c->pok;
    const mvg_real *Xs = c->x + 12 * c->nv, *rbase = tracks ? c->x + 8 : Xs;
    for (e = 0; e < ne; e++) {
        const mvg_real *E = tracks ? Xs + 4 * e : c->x + 12 * e + 8;
        int s = 0;
        if (!ok[e]) continue;
        for (l = ptr[e]; l < ptr[e + 1]; l++) {
            int o = lst[l], r = tracks ? c->t->obs[o].view : c->t->obs[o].track;
            const mvg_real *q = rbase + rstride * r;
            mvg_real w;
            if (!okr[r] || !c->act[o]) continue;
            w = E[0] * q[0] + E[1] * q[1] + E[2] * q[2] + E[3] * q[3];
            s += (w > 0 ? 1 : w < 0 ? -1 : 0) * sref[r];
        }
        sout[e] = (signed char)(s >= 0 ? 1 : -1);
    }
}

/* signs s_v of the cameras and t_j of the points that most observations
 * agree with (Hartley §9: for a real scene sign(P_v X_j)_3 = s_v t_j for
 * every observation); sg: nv + np signed chars */
static void rb_signs(const proj_ctx *c, signed char *sg)
{
    int it, k;
    signed char *sv = sg, *tp = sg + c->nv;
    for (k = 0; k < c->nv; k++) sv[k] = 1;
    for (it = 0; it < 3; it++) {
        rb_sign_pass(c, 1, sv, tp);
        rb_sign_pass(c, 0, tp, sv);
    }
}

/* A rejected observation of a point seen by few views is tested against
 * that point as the others alone fix it: with two views along a short
 * baseline the point's depth is loose and the prediction in a third view
 * misses by more than the noise, so the observation would stay out for
 * good (Hartley's Table 1: three views).  Here the point is triangulated
 * from all its observations in estimated views; when every one of them
 * fits it (reprojection error within twice the threshold) the point is taken and
 * every observation is an inlier again.  Only for points that two inliers
 * fix: beside more the point is well determined and the rejection stands
 * (on the Oxford house, real corners with heavy-tailed errors, taking
 * those back moved Delta1 from 0.076 to 0.095).  *back = the observations
 * taken back. */
static mvg_status rb_refit_all(proj_ctx *c, int j, mvg_real max_ratio, int *back)
{
    size_t mark = mvg_arena_mark(c->ws);
    int len = c->tptr[j + 1] - c->tptr[j], n = 0, k, ok = 1;
    mvg_real *x = mvg_arena_reals(c->ws, 2 * (size_t)(len > 0 ? len : 1)), X[4], ratio;
    int *oi = mvg_arena_ints(c->ws, (size_t)(len > 0 ? len : 1));
    mvg_status st;
    *back = 0;
    if (!x || !oi) {
        mvg_arena_reset(c->ws, mark);
        return MVG_ENOMEM;
    }
    n = rb_track_obs(c, j, x, oi);
    st = n >= 2 ? mvg__tri_h(n, c->Ps, x, X, &ratio, c->ws) : MVG_EDEGENERATE;
    if (st == MVG_ENOMEM) {
        mvg_arena_reset(c->ws, mark);
        return st;
    }
    if (st != MVG_OK || !(ratio < max_ratio)) ok = 0;
    /* twice the threshold: the DLT's point is algebraic, and the next
     * bundle with these observations in, then its re-test, decide */
    for (k = 0; k < n && ok; k++)
        ok = rb_err(c->Ps[k], X, x + 2 * k) <= 2 * c->thr;
    if (ok) {
        for (k = 0; k < 4; k++) c->x[12 * c->nv + 4 * j + k] = X[k];
        for (k = 0; k < n; k++) {
            *back += !c->act[oi[k]];
            c->act[oi[k]] = 1;
        }
    }
    mvg_arena_reset(c->ws, mark);
    return MVG_OK;
}

mvg_status mvg__recon_retest(proj_ctx *c, mvg_real max_ratio, int sign, int *changed)
{
    size_t mark = mvg_arena_mark(c->ws);
    signed char *sg = NULL;
    int k, j, ch = 0, *cnt;
    mvg_status st;
    cnt = mvg_arena_ints(c->ws, (size_t)c->nv + (size_t)c->np);
    if (!cnt) return MVG_ENOMEM;
    rb_counts(c, cnt);
    if (sign) {
        sg = (signed char *)mvg_arena_alloc(c->ws, (size_t)c->nv + (size_t)c->np);
        if (!sg) {
            mvg_arena_reset(c->ws, mark);
            return MVG_ENOMEM;
        }
        rb_signs(c, sg);
    }
    for (k = 0; k < c->no; k++) {
        const mvg_obs *o = &c->t->obs[k];
        unsigned char in;
        if (!c->vok[o->view] || !c->pok[o->track]) continue;
        in = (unsigned char)(rb_std_err(c, k, cnt) <= c->thr);
        if (in && sg) {
            const mvg_real *P = c->x + 12 * o->view, *X = c->x + 12 * c->nv + 4 * o->track;
            mvg_real w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3];
            if (w * (mvg_real)(sg[o->view] * sg[c->nv + o->track]) <= 0) in = 0;
        }
        ch += in != c->act[k];
        c->act[k] = in;
    }
    mvg_arena_reset(c->ws, mark);
    /* points with fewer than two inliers, or a minority of them */
    for (j = 0; j < c->np; j++) {
        int n = 0, na = 0;
        if (!c->pok[j]) continue;
        for (k = c->tptr[j]; k < c->tptr[j + 1]; k++) {
            int o = c->tobs[k];
            if (!c->vok[c->t->obs[o].view]) continue;
            n++;
            na += c->act[o];
        }
        if (na >= 2 && 2 * na > n) {
            if (na < n && na <= 2) {   /* rejected beside a two-view point: */
                int back;
                st = rb_refit_all(c, j, max_ratio, &back);
                if (st != MVG_OK) return st;
                ch += back;
            }
            continue;
        }
        st = mvg__recon_tri_robust(c, j, max_ratio);
        if (st != MVG_OK) return st;
        ch++;
    }
    *changed = ch;
    return MVG_OK;
}

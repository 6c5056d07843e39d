/* src/geom/ransac.c - robust fundamental matrix: RANSAC over 7/8-point
 * samples, Sampson-distance inliers, refit on the inliers; the same loop
 * serves mvg_homography_ransac (4-point samples, homography.c). */
#include "mvg/fundamental.h"
#include "mvg/homography.h"
#include "geom_internal.h"
#include "homography_internal.h"
#include <string.h>

void mvg_ransac_options_default(mvg_ransac_options *o)
{
    if (!o) return;
    o->threshold = 1;
    o->max_iter = 2000;
    o->confidence = MVG_R(0.999);
    o->seed = 1;
    o->minimal_7pt = 1;
    o->max_refits = 5;
    o->progress = NULL;
    o->user = NULL;
}

mvg_status mvg__geom_ransac_blocks(int n, mvg_arena *ws, mvg_real **c1, mvg_real **c2,
                              unsigned char **mask, unsigned char **mnew)
{
    *c1 = mvg_arena_reals(ws, mvg_size_mul((size_t)n, 2));
    *c2 = mvg_arena_reals(ws, mvg_size_mul((size_t)n, 2));
    *mask = (unsigned char *)mvg_arena_alloc(ws, (size_t)n);
    *mnew = (unsigned char *)mvg_arena_alloc(ws, (size_t)n);
    return *c1 && *c2 && *mask && *mnew ? MVG_OK : MVG_ENOMEM;
}

/* The allocation plan of mvg_fundamental_ransac (and of its size query):
 * mvg__geom_ransac_blocks, the sample and model tables (RANSAC_TAB reals:
 * the two 8-point samples, the 7-point solver's up to three candidates and
 * the best model; in the arena, not the frame, which is under the
 * progress callback on the stack's worst chain), then room for the minimal
 * solvers (7- and 8-point, whichever the options pick) and the refit on
 * up to n points, run one after another. */
#define RANSAC_TAB (16 + 16 + 27 + 9)
static mvg_status ransac_plan(int n, mvg_arena *ws, mvg_real **c1, mvg_real **c2,
                              unsigned char **mask, unsigned char **mnew, mvg_real **tab)
{
    mvg_status st;
    if (mvg__geom_ransac_blocks(n, ws, c1, c2, mask, mnew) != MVG_OK) return MVG_ENOMEM;
    if (!(*tab = mvg_arena_reals(ws, RANSAC_TAB))) return MVG_ENOMEM;
    if ((st = mvg_arena_need(ws, mvg_fundamental_8pt_workspace(n))) != MVG_OK) return st;
    if ((st = mvg_arena_need(ws, mvg_fundamental_8pt_workspace(8))) != MVG_OK) return st;
    return mvg_arena_need(ws, mvg_fundamental_7pt_workspace());
}

size_t mvg_fundamental_ransac_workspace(int n)
{
    mvg_arena m;
    mvg_real *c1, *c2, *tab;
    unsigned char *mask, *mnew;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&m);
    return mvg_arena_query(&m, ransac_plan(n, &m, &c1, &c2, &mask, &mnew, &tab));
}

/* Matches within thr of model M (9) and the sum of their squared
 * distances: under F (h = 0) the Sampson distance d <= thr, sum of d^2;
 * under H (h = 1) the squared Sampson distance e <= thr, sum of e.  mask
 * (n) and ss optional. */
static int count_inliers(int h, const mvg_real M[9], int n, const mvg_real *x1, int ld1,
                         const mvg_real *x2, int ld2, mvg_real thr, unsigned char *mask,
                         mvg_real *ss)
{
    int i, c = 0;
    mvg_real acc = 0;
    for (i = 0; i < n; i++) {
        const mvg_real *a = x1 + (size_t)i * ld1, *b = x2 + (size_t)i * ld2;
        mvg_real d = h ? mvg__geom_hsampson2(M, a, b) : mvg__geom_sampson1(M, a, b);
        int in = d <= thr;
        if (mask) mask[i] = (unsigned char)in;
        if (in) { c++; acc += h ? d : d * d; }
    }
    if (ss) *ss = acc;
    return c;
}
/* Samples needed so that an all-inlier sample is drawn with prob. conf. */
static int needed(int n_in, int n, int k, mvg_real conf, int cap)
{
    mvg_real w = (mvg_real)n_in / (mvg_real)n, wk = 1, den, need;
    int i;
    for (i = 0; i < k; i++) wk *= w;
    if (wk >= 1) return 1;
    if (wk <= 0) return cap;
    den = mvg_log(1 - wk);
    if (!(den < 0)) return cap;
    need = mvg_log(1 - conf) / den;
    if (!(need < (mvg_real)cap)) return cap;    /* (and NaN) */
    i = (int)need;                              /* ceil, need in [0, cap) */
    return (mvg_real)i < need ? i + 1 : i;
}

/* The RANSAC of mvg_fundamental_ransac (h = 0: 7- or 8-point samples,
 * Sampson distance, 8-point refits) and mvg_homography_ransac (h = 1:
 * 4-point samples, squared Sampson distance against threshold^2, DLT
 * refits), one loop for both (HZ 4.7.1, algorithm 4.6): arguments,
 * statuses and outputs are those of the two entries (fundamental.h,
 * homography.h); kmin, the sample-table layout, the trial count and the
 * refit's collapse test per model as each entry had them. */
mvg_status mvg__geom_ransac_run(int h, int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                                int ld2, const mvg_ransac_options *opt, mvg_real M[9],
                                unsigned char *inlier, mvg_ransac_report *report,
                                mvg_arena *ws)
{
    mvg_ransac_options o;
    mvg_ransac_report rep;
    mvg_real *best, *cand, *s1, *s2, *c1, *c2, *tab, thr, ss;
    unsigned char *mask, *mnew;
    mvg_rng rng;
    size_t mark;
    mvg_status st;
    int it, lim, k, i, j, nbest = -1, idx[8], kmin = h ? 4 : 8;
    if (opt) o = *opt; else mvg_ransac_options_default(&o);
    if (!M || !ws || mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK ||
        mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK || !(o.threshold > 0) ||
        (h && !(o.threshold < MVG_REAL_MAX)) || o.max_iter < 1 ||
        !(o.confidence > 0 && o.confidence < 1) || o.max_refits < 0)
        return MVG_EINVAL;
    if (n < kmin) return MVG_EDEGENERATE;
    thr = h ? o.threshold * o.threshold : o.threshold;
    mark = mvg_arena_mark(ws);
    st = h ? mvg__geom_hransac_plan(n, ws, &c1, &c2, &mask, &mnew, &tab)
           : ransac_plan(n, ws, &c1, &c2, &mask, &mnew, &tab);
    if (st != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    /* the tables: samples s1, s2 (2 kmin each), candidates (F: the 7-point
     * solver's up to three; H: one), the best model */
    s1 = tab;
    s2 = tab + 2 * kmin;
    cand = s2 + 2 * kmin;
    best = cand + (h ? 9 : 27);
    memset(&rep, 0, sizeof rep);
    rep.termination = MVG_RANSAC_MAX_ITER;
    mvg_rng_seed(&rng, o.seed);
    k = h ? 4 : o.minimal_7pt ? 7 : 8;
    lim = o.max_iter;
    for (it = 0; it < lim; it++) {
        int nsol = 1, s;
        for (i = 0; i < k; i++) {            /* k distinct indices */
            int dup;
            do {
                idx[i] = (int)mvg_rng_below(&rng, (uint32_t)n);
                for (dup = 0, j = 0; j < i; j++) dup |= idx[j] == idx[i];
            } while (dup);
            memcpy(s1 + 2 * i, x1 + (size_t)idx[i] * ld1, 2 * sizeof(mvg_real));
            memcpy(s2 + 2 * i, x2 + (size_t)idx[i] * ld2, 2 * sizeof(mvg_real));
        }
        if (h)
            st = mvg__geom_hsample_bad(s1, s2) ? MVG_EDEGENERATE : mvg__geom_hminimal(s1, s2, cand);
        else if (k == 7)
            st = mvg_fundamental_7pt(s1, 2, s2, 2, cand, &nsol, ws);
        else
            st = mvg_fundamental_8pt(8, s1, 2, s2, 2, cand, ws);
        rep.iterations = it + 1;
        if (st == MVG_ENOMEM) goto done;
        if (st == MVG_OK)
            for (s = 0; s < nsol; s++) {
                int c = count_inliers(h, cand + 9 * s, n, x1, ld1, x2, ld2, thr, NULL, NULL);
                if (c > nbest) {
                    nbest = c;
                    memcpy(best, cand + 9 * s, 9 * sizeof(mvg_real));
                    lim = h ? mvg__geom_ransac_trials(nbest, n, 4, o.confidence, o.max_iter)
                            : needed(nbest, n, k, o.confidence, o.max_iter);
                    if (lim <= it + 1) lim = it + 1;
                }
            }
        if (it + 1 >= lim && lim < o.max_iter) rep.termination = MVG_RANSAC_CONFIDENCE;
        if (o.progress && o.progress(o.user, it + 1, nbest < 0 ? 0 : nbest)) {
            rep.termination = MVG_RANSAC_USER_STOP;
            break;
        }
    }
    st = MVG_OK;
    if (nbest < kmin) { st = MVG_EDEGENERATE; goto done; }
    /* refit on the inliers until the set stops changing */
    nbest = count_inliers(h, best, n, x1, ld1, x2, ld2, thr, mask, NULL);
    for (rep.refits = 0; rep.refits < o.max_refits; rep.refits++) {
        int m = 0, cnew;
        for (i = 0; i < n; i++)
            if (mask[i]) {
                memcpy(c1 + 2 * m, x1 + (size_t)i * ld1, 2 * sizeof(mvg_real));
                memcpy(c2 + 2 * m, x2 + (size_t)i * ld2, 2 * sizeof(mvg_real));
                m++;
            }
        st = h ? mvg_homography_dlt(m, c1, 2, c2, 2, cand, ws)
               : mvg_fundamental_8pt(m, c1, 2, c2, 2, cand, ws);
        if (st == MVG_ENOMEM) goto done;
        if (st != MVG_OK) { st = MVG_OK; break; }   /* keep the sample model */
        cnew = count_inliers(h, cand, n, x1, ld1, x2, ld2, thr, mnew, NULL);
        /* refit collapsed (F: below half the support; H: lost support): keep */
        if (cnew < kmin || cnew < (h ? nbest : nbest / 2)) break;
        memcpy(best, cand, 9 * sizeof(mvg_real));
        nbest = cnew;
        if (memcmp(mask, mnew, (size_t)n) == 0) { rep.refits++; break; }
        memcpy(mask, mnew, (size_t)n);
    }
    nbest = count_inliers(h, best, n, x1, ld1, x2, ld2, thr, mask, &ss);
    if (nbest < kmin) { st = MVG_EDEGENERATE; goto done; }
    rep.n_inliers = nbest;
    rep.inlier_rms = MVG_M(sqrt)(ss / (mvg_real)nbest);
    memcpy(M, best, 9 * sizeof(mvg_real));
    if (inlier) memcpy(inlier, mask, (size_t)n);
    if (report) *report = rep;
done:
    mvg_arena_reset(ws, mark);
    return st;
}

mvg_status mvg_fundamental_ransac(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                                  int ld2, const mvg_ransac_options *opt, mvg_real F[9],
                                  unsigned char *inlier, mvg_ransac_report *report,
                                  mvg_arena *ws)
{
    return mvg__geom_ransac_run(0, n, x1, ld1, x2, ld2, opt, F, inlier, report, ws);
}

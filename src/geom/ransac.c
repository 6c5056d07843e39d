/* src/geom/ransac.c - robust fundamental matrix: RANSAC over 7/8-point
 * samples, Sampson-distance inliers, refit on the inliers. */
#include "mvg/fundamental.h"
#include "geom_internal.h"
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

static int count_inliers(const mvg_real F[9], int n, const mvg_real *x1, int ld1,
                         const mvg_real *x2, int ld2, mvg_real thr, unsigned char *mask,
                         mvg_real *ss)
{
    int i, c = 0;
    mvg_real acc = 0;
    for (i = 0; i < n; i++) {
        mvg_real d = mvg__geom_sampson1(F, x1 + (size_t)i * ld1, x2 + (size_t)i * ld2);
        int in = d <= thr;
        if (mask) mask[i] = (unsigned char)in;
        if (in) { c++; acc += d * d; }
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

mvg_status mvg_fundamental_ransac(int n, const mvg_real *x1, int ld1, const mvg_real *x2,
                                  int ld2, const mvg_ransac_options *opt, mvg_real F[9],
                                  unsigned char *inlier, mvg_ransac_report *report,
                                  mvg_arena *ws)
{
    mvg_ransac_options o;
    mvg_ransac_report rep;
    mvg_real *best, *cand, *s1, *s2, *c1, *c2, *tab, ss;
    unsigned char *mask, *mnew;
    mvg_rng rng;
    size_t mark;
    mvg_status st = MVG_OK;
    int it, lim, k, i, j, nbest = -1, idx[8];
    if (opt) o = *opt; else mvg_ransac_options_default(&o);
    if (!F || !ws || mvg__geom_check_pts(n, 2, x1, ld1) != MVG_OK ||
        mvg__geom_check_pts(n, 2, x2, ld2) != MVG_OK || !(o.threshold > 0) || o.max_iter < 1 ||
        !(o.confidence > 0 && o.confidence < 1) || o.max_refits < 0)
        return MVG_EINVAL;
    if (n < 8) return MVG_EDEGENERATE;
    mark = mvg_arena_mark(ws);
    if ((st = ransac_plan(n, ws, &c1, &c2, &mask, &mnew, &tab)) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return st;
    }
    s1 = tab;
    s2 = tab + 16;
    cand = tab + 32;
    best = tab + 59;
    memset(&rep, 0, sizeof rep);
    rep.termination = MVG_RANSAC_MAX_ITER;
    mvg_rng_seed(&rng, o.seed);
    k = o.minimal_7pt ? 7 : 8;
    lim = o.max_iter;
    for (it = 0; it < lim; it++) {
        int nsol = 0, s;
        for (i = 0; i < k; i++) {            /* k distinct indices */
            int dup;
            do {
                idx[i] = (int)mvg_rng_below(&rng, (uint32_t)n);
                for (dup = 0, j = 0; j < i; j++) dup |= idx[j] == idx[i];
            } while (dup);
            s1[2 * i] = x1[(size_t)idx[i] * ld1]; s1[2 * i + 1] = x1[(size_t)idx[i] * ld1 + 1];
            s2[2 * i] = x2[(size_t)idx[i] * ld2]; s2[2 * i + 1] = x2[(size_t)idx[i] * ld2 + 1];
        }
        if (k == 7)
            st = mvg_fundamental_7pt(s1, 2, s2, 2, cand, &nsol, ws);
        else {
            st = mvg_fundamental_8pt(8, s1, 2, s2, 2, cand, ws);
            nsol = 1;
        }
        rep.iterations = it + 1;
        if (st == MVG_ENOMEM) goto done;
        if (st == MVG_OK)
            for (s = 0; s < nsol; s++) {
                int c = count_inliers(cand + 9 * s, n, x1, ld1, x2, ld2, o.threshold, NULL, NULL);
                if (c > nbest) {
                    nbest = c;
                    memcpy(best, cand + 9 * s, 9 * sizeof(mvg_real));
                    lim = needed(nbest, n, k, o.confidence, o.max_iter);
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
    if (nbest < 8) { st = MVG_EDEGENERATE; goto done; }
    /* refit on the inliers until the set stops changing */
    nbest = count_inliers(best, n, x1, ld1, x2, ld2, o.threshold, mask, NULL);
    for (rep.refits = 0; rep.refits < o.max_refits; rep.refits++) {
        int m = 0, cnew;
        for (i = 0; i < n; i++)
            if (mask[i]) {
                c1[2 * m] = x1[(size_t)i * ld1]; c1[2 * m + 1] = x1[(size_t)i * ld1 + 1];
                c2[2 * m] = x2[(size_t)i * ld2]; c2[2 * m + 1] = x2[(size_t)i * ld2 + 1];
                m++;
            }
        st = mvg_fundamental_8pt(m, c1, 2, c2, 2, cand, ws);
        if (st == MVG_ENOMEM) goto done;
        if (st != MVG_OK) { st = MVG_OK; break; }   /* keep the sample model */
        cnew = count_inliers(cand, n, x1, ld1, x2, ld2, o.threshold, mnew, NULL);
        if (cnew < 8 || cnew < nbest / 2) break;     /* refit collapsed: keep */
        memcpy(best, cand, 9 * sizeof(mvg_real));
        nbest = cnew;
        if (memcmp(mask, mnew, (size_t)n) == 0) { rep.refits++; break; }
        memcpy(mask, mnew, (size_t)n);
    }
    nbest = count_inliers(best, n, x1, ld1, x2, ld2, o.threshold, mask, &ss);
    if (nbest < 8) { st = MVG_EDEGENERATE; goto done; }
    rep.n_inliers = nbest;
    rep.inlier_rms = MVG_M(sqrt)(ss / (mvg_real)nbest);
    memcpy(F, best, 9 * sizeof(mvg_real));
    if (inlier) memcpy(inlier, mask, (size_t)n);
    if (report) *report = rep;
done:
    mvg_arena_reset(ws, mark);
    return st;
}

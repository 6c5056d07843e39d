/* src/recon/kan_pipeline.c - Kanatani's route end to end: projective
 * factorization (§4.5, Appendix B), DAQ upgrading (§4.3-4.4, Appendix A),
 * then Hartley's Euclidean bundle adjustment with one shared K (§5). */
#include <string.h>
#include "mvg/kanatani.h"
#include "mvg/lu.h"
#include "mvg/blas.h"
#include "recon_internal.h"
#include "recon_optcheck.h"

void mvg_kanatani_options_default(mvg_kanatani_options *o)
{
    if (!o) return;
    o->projective = MVG_KAN_PROJ_FACTORIZATION;
    mvg_projfact_options_default(&o->fact);
    mvg_recon_projective_options_default(&o->seq);
    mvg_daq_options_default(&o->daq);
    o->daq_auto_init = 1;
    o->refine_p2e = 1;
    mvg_recon_p2e_options_default(&o->p2e);
    o->search_fallback = 1;
    mvg_recon_search_options_default(&o->search);
    o->flags = 0;
    o->run_bundle = 1;
    mvg_recon_ebundle_options_default(&o->ebundle);
    o->progress = NULL;
    o->progress_user = NULL;
}

/* median of n values by insertion into buf (n >= 1) */
static mvg_real kp_median(int n, const mvg_real *x, mvg_real *buf)
{
    int i, j;
    for (i = 0; i < n; i++) {
        for (j = i; j > 0 && buf[j - 1] > x[i]; j--) buf[j] = buf[j - 1];
        buf[j] = x[i];
    }
    return n % 2 ? buf[n / 2] : MVG_R(0.5) * (buf[n / 2 - 1] + buf[n / 2]);
}

static int kp_stage(const mvg_kanatani_options *o, mvg_kanatani_report *r, int s)
{
    r->stage = s;
    return o->progress ? o->progress(o->progress_user, s) : 0;
}

struct kp_state;
static mvg_real kp_rms(const struct kp_state *s);

/* ------------------------------------------------ the route, stage by stage
 *
 * mvg_kanatani_reconstruct is the list of stage functions below, run in
 * order over one state; each returns MVG_OK to go on, or the status the
 * run ends with (the report says where). */

typedef struct kp_state {
    const mvg_tracks *t;          /* the input                              */
    const mvg_tracks *tu;         /* the observations the stages use        */
    mvg_tracks ti;                /* the inliers' list (robust)             */
    const mvg_kanatani_options *o;
    mvg_kanatani_report r;
    mvg_projective pr;
    mvg_daq_result dq;
    mvg_euclidean eu;
    mvg_real Ks[9];               /* the shared K of the DAQ start          */
    mvg_real *fs, *buf;           /* [nv] each: per-view values, sort room  */
    unsigned char *flags;
    int *cnt;                     /* [nv] scratch of the result's RMS       */
    unsigned char *inl;           /* [n_obs] robust verdicts (NULL: none)   */
    int *icnt;                    /* [n_tracks] scratch of the re-admission */
    mvg_obs *iobs;                /* [n_obs] the inliers' list              */
    int daq_ok;
    mvg_arena *ws;
} kp_state;

/* RMS (px) of the model over the observations the stages use */
static mvg_real kp_rms(const kp_state *s)
{
    const mvg_euclidean *e = &s->eu;
    return mvg__recon_rms(s->tu, e->K, 0, e->R, e->t, e->X, e->view_ok, e->point_ok, NULL, NULL);
}

/* Robust: the inliers' list and the re-admission's counts, allocated when
 * the robust sequential stage has returned (kp_projective), at the top of
 * the state, where its scratch was: that stage never sees them, so they
 * do not sit under its peak.  Kept to the end of the run. */
static mvg_status kp_alloc_inliers(kp_state *s)
{
    return s->o->seq.robust ? mvg__recon_alloc_inliers(s->t, &s->icnt, &s->iobs, s->ws) : MVG_OK;
}

/* The allocation plan of mvg_kanatani_reconstruct (and of its size query,
 * on a measuring arena): the state's arrays - projective (P, X, flags),
 * DAQ result (K, R, t, X, flags), Euclidean (R, t, X, flags), per-view f
 * and counts, the robust route's verdicts - released by the caller's
 * mark, then room for the larger of the robust sequential stage, and the
 * inliers' list (kp_alloc_inliers) with the largest of the other stages,
 * which run one after another above it. */
static mvg_status kp_alloc(kp_state *s)
{
    mvg_arena *ws = s->ws;
    const mvg_kanatani_options *o = s->o;
    const mvg_tracks *t = s->t;
    int nv = s->t->n_views, np = s->t->n_tracks;
    size_t mark;
    mvg_status st;
    s->pr.n_views = s->dq.n_views = s->eu.n_views = nv;
    s->pr.n_points = s->dq.n_points = s->eu.n_points = np;
    s->pr.P = mvg_arena_reals(ws, 12 * (size_t)nv + 4 * (size_t)np);
    s->dq.K = mvg_arena_reals(ws, 21 * (size_t)nv + 3 * (size_t)np);
    s->eu.R = mvg_arena_reals(ws, 12 * (size_t)nv + 3 * (size_t)np);
    s->flags = (unsigned char *)mvg_arena_alloc(ws, 3 * ((size_t)nv + (size_t)np));
    s->fs = mvg_arena_reals(ws, 2 * (size_t)nv);
    s->cnt = mvg_arena_ints(ws, (size_t)nv);
    if (s->o->seq.robust) s->inl = (unsigned char *)mvg_arena_alloc(ws, (size_t)s->t->n_obs + 1);
    if (!s->pr.P || !s->dq.K || !s->eu.R || !s->flags || !s->fs || !s->cnt ||
        (s->o->seq.robust && !s->inl))
        return MVG_ENOMEM;
    s->pr.X = s->pr.P + 12 * nv;
    s->pr.view_ok = s->flags;
    s->pr.point_ok = s->flags + nv;
    s->pr.ref_view = -1;
    s->dq.R = s->dq.K + 9 * nv;
    s->dq.t = s->dq.R + 9 * nv;
    s->dq.X = s->dq.t + 3 * nv;
    s->dq.view_ok = s->flags + nv + np;
    s->dq.point_ok = s->dq.view_ok + nv;
    s->eu.t = s->eu.R + 9 * nv;
    s->eu.X = s->eu.t + 3 * nv;
    s->eu.view_ok = s->dq.point_ok + np;
    s->eu.point_ok = s->eu.view_ok + nv;
    s->buf = s->fs + nv;
    /* the stages (a sub-query of 0, invalid options, fails the plan with
     * MVG_EINVAL).  Robust: the sequential stage's verdicts come first,
     * below the inliers' list (kp_alloc_inliers); everything else, the
     * factorization too, runs above it */
    mark = mvg_arena_mark(ws);
    if (o->seq.robust &&
        (st = mvg_arena_need(ws, mvg_recon_projective_workspace(t, &o->seq))) != MVG_OK)
        return st;
    if ((st = kp_alloc_inliers(s)) != MVG_OK) return st;
    /* (with fewer than 3 views or 8 tracks the run stops at its input
     * checks with MVG_EDEGENERATE, as Hartley's route: no factorization
     * to plan, and the query must not refuse the input; issue 19 item 3) */
    if (o->projective == MVG_KAN_PROJ_FACTORIZATION && nv >= 3 && np >= 8 &&
        (st = mvg_arena_need(ws, mvg_projfact_tracks_workspace(t, o->fact.method))) != MVG_OK)
        return st;
    if (o->projective != MVG_KAN_PROJ_FACTORIZATION && !o->seq.robust &&
        (st = mvg_arena_need(ws, mvg_recon_projective_workspace(t, &o->seq))) != MVG_OK)
        return st;
    if (o->seq.robust && (st = mvg_arena_need(ws, mvg__recon_readmit_workspace(t->n_obs))) != MVG_OK)
        return st;
    if ((st = mvg_arena_need(ws, mvg_daq_workspace(nv, np))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_daq_motion_workspace(nv, np))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_recon_p2e_workspace(nv))) != MVG_OK)
        return st;
    if (o->search_fallback &&
        ((st = mvg_arena_need(ws, mvg_recon_quasi_affine_workspace(nv, np, t->n_obs))) != MVG_OK ||
         (st = mvg_arena_need(ws, mvg_recon_search_workspace(nv, np))) != MVG_OK))
        return st;
    if ((st = mvg_arena_need(ws, mvg_size_add(mvg_recon_upgrade_workspace(),
                                              mvg_lu_workspace(4)))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_recon_euclidean_ba_workspace(t, &o->ebundle))) != MVG_OK ||
        (st = mvg_arena_need(ws, mvg_tracks_validate_workspace(nv, np, t->n_obs))) != MVG_OK)
        return st;
    mvg_arena_reset(ws, mark);
    return MVG_OK;
}

size_t mvg_kanatani_reconstruct_workspace(const mvg_tracks *t, const mvg_kanatani_options *o)
{
    mvg_kanatani_options od;
    mvg_arena m;
    kp_state s;
    mvg_status st;
    if (!t || t->n_views < 1 || t->n_tracks < 0 || t->n_obs < 0 || (t->n_obs && !t->obs))
        return MVG_WS_INVALID;
    if (!o) {
        mvg_kanatani_options_default(&od);
        o = &od;
    }
    if (mvg__kan_options_check(t, o) != MVG_OK) return MVG_WS_INVALID;   /* every stage's options */
    memset(&s, 0, sizeof s);
    s.t = s.tu = t;
    s.o = o;
    mvg_arena_init_measure(&m);
    s.ws = &m;
    /* the input's validation runs first and gives its scratch back */
    st = mvg_arena_need(&m, mvg_tracks_validate_workspace(t->n_views, t->n_tracks, t->n_obs));
    if (st == MVG_OK) st = kp_alloc(&s);
    return mvg_arena_query(&m, st);
}

/* stage 1: projective reconstruction.  Robust (seq.robust, the default):
 * factorization needs complete, clean tracks, so the robust sequential
 * stage runs first for its verdicts.  With more than 1% of the
 * observations outliers its reconstruction is the projective stage
 * (outliers as missing data); with fewer (the Gaussian tail beyond the
 * 5-sigma threshold is far below that) factorization runs on all of them
 * as without mismatches, and the final bundle on the inliers. */
static mvg_status kp_projective(kp_state *s)
{
    const mvg_kanatani_options *o = s->o;
    mvg_kanatani_report *r = &s->r;
    int seq_done = 0;
    mvg_status st;
    if (kp_stage(o, r, 1)) return MVG_ECALLBACK;
    if (o->seq.robust) {
        st = mvg_recon_projective(s->t, &o->seq, &s->pr, s->inl, &r->seq, s->ws);
        r->proj_status = st;
        if (st != MVG_OK) return st;
        if ((st = kp_alloc_inliers(s)) != MVG_OK) return st;
        if (r->seq.n_outliers > s->t->n_obs / 100 || o->projective != MVG_KAN_PROJ_FACTORIZATION) {
            r->outliers_as_missing = r->seq.n_outliers > 0;
            mvg__recon_filter(s->t, s->inl, s->iobs, &s->ti);
            s->tu = &s->ti;
            seq_done = 1;
        }
    }
    if (seq_done) return MVG_OK;
    if (o->projective == MVG_KAN_PROJ_FACTORIZATION) {
        mvg_projfact_options fo = o->fact;
        if (fo.ref_view < 0) fo.ref_view = 0;     /* (I | 0) for §7 */
        r->fact.history = NULL;
        r->fact.history_cap = 0;
        st = mvg_projfact(s->t, &fo, &s->pr, &r->fact, s->ws);
    } else {
        st = mvg_recon_projective(s->t, &o->seq, &s->pr, NULL, &r->seq, s->ws);
    }
    r->proj_status = st;
    return st == MVG_ENOCONV ? MVG_OK : st;
}

/* stage 2: DAQ upgrading (Kanatani §4.3-4.4, Appendix A) and one K from
 * the per-view ones (the medians of f, u0, v0, Kanatani (61)) */
static mvg_status kp_daq(kp_state *s)
{
    const mvg_kanatani_options *o = s->o;
    mvg_kanatani_report *r = &s->r;
    const mvg_tracks *tu = s->tu;
    mvg_daq_options dopt;
    mvg_real fmin = 0, fmax = 0;
    int k, n, nv = s->t->n_views;
    mvg_status st;
    if (kp_stage(o, r, 2)) return MVG_ECALLBACK;
    dopt = o->daq;
    if (o->daq_auto_init && tu->n_obs > 0) {
        mvg_real x0 = tu->obs[0].x, x1 = x0, y0 = tu->obs[0].y, y1 = y0;
        for (k = 1; k < tu->n_obs; k++) {
            const mvg_obs *ob = &tu->obs[k];
            if (ob->x < x0) x0 = ob->x;
            if (ob->x > x1) x1 = ob->x;
            if (ob->y < y0) y0 = ob->y;
            if (ob->y > y1) y1 = ob->y;
        }
        dopt.u0 = MVG_R(0.5) * (x0 + x1);
        dopt.v0 = MVG_R(0.5) * (y0 + y1);
        dopt.f0 = x1 - x0 > y1 - y0 ? x1 - x0 : y1 - y0;
        if (!(dopt.f0 > 0)) dopt.f0 = 1;
    }
    st = mvg_daq_upgrade(&s->pr, tu, &dopt, &s->dq, &r->daq, s->ws);
    r->daq_status = st;
    r->rms_proj = o->projective == MVG_KAN_PROJ_FACTORIZATION ? r->fact.rms : r->seq.rms_after;
    s->daq_ok = st == MVG_OK || st == MVG_ENOCONV;
    /* a DAQ failure (MVG_EDEGENERATE: Omega not rank 3, ...) is a poor
     * start too: the search below can still give the plane at infinity */
    if (st == MVG_ENOMEM || st == MVG_ECALLBACK ||
        (!s->daq_ok && !(o->search_fallback && s->pr.ref_view >= 0)))
        return st;
    for (k = 0; k < 9; k++) s->Ks[k] = (k == 8) ? 1 : 0;
    if (!s->daq_ok) {
        r->daq_poor = 1;
    } else {
        int i;
        static const int idx[3] = {0, 2, 5};
        r->rms_daq = r->daq.rms;
        r->daq_poor = r->rms_daq > 3 * r->rms_proj + MVG_R(0.5);
        for (i = 0; i < 3; i++) {
            n = 0;
            for (k = 0; k < nv; k++)
                if (s->dq.view_ok[k]) s->fs[n++] = s->dq.K[9 * k + idx[i]];
            if (n == 0) return MVG_EDEGENERATE;
            s->Ks[idx[i]] = kp_median(n, s->fs, s->buf);
            if (i == 0) {
                fmin = s->buf[0];
                fmax = s->buf[n - 1];
            }
        }
        s->Ks[4] = s->Ks[0];
        r->f_spread = s->Ks[0] > 0 ? (fmax - fmin) / s->Ks[0] : 0;
    }
    memcpy(r->K_start, s->Ks, sizeof s->Ks);
    return MVG_OK;
}

/* A DAQ start far off (a camera off its model: skew, aspect ratio) leaves
 * §7 in a wrong basin.  Then the plane at infinity comes from Hartley's
 * route instead, on the same projective reconstruction: the cheiral LP
 * (§9) and the search of the region it bounds, each candidate refined by
 * §7 (mvg_recon_search), in normalized image coordinates as in
 * mvg_reconstruct_uncalibrated (K of order 1), K back to pixels after. */
static mvg_status kp_fallback(kp_state *s)
{
    const mvg_kanatani_options *o = s->o;
    mvg_kanatani_report *r = &s->r;
    mvg_real v0[3], v[3], Kr[9], Ni[9];
    mvg_recon_search_options so;
    int k;
    mvg_status st;
    if (!(r->daq_poor && o->search_fallback && s->pr.ref_view >= 0)) {
        return s->daq_ok ? MVG_OK : r->daq_status;   /* neither DAQ nor the search */
    }
    so = o->search;
    so.p2e.flags = o->flags;
    mvg__recon_normalize(s->tu, &s->pr, Ni);
    st = mvg_recon_quasi_affine(s->tu, &s->pr, v0, &r->cheiral, s->ws);
    if (st == MVG_ENOMEM) return st;
    if (st == MVG_OK) st = mvg_recon_search(s->tu, &s->pr, v0, &so, Kr, v, &r->search, s->ws);
    if (st == MVG_ENOMEM) return st;
    if (st == MVG_OK) {
        st = mvg_recon_upgrade(s->tu, &s->pr, Kr, v, &s->eu, s->ws);
        if (st == MVG_ENOMEM) return st;
        r->searched = st == MVG_OK;
        if (r->searched) mvg__recon_denormalize_k(Ni, s->eu.K);
    }
    for (k = 0; k < r->search.n_kept; k++) mvg__recon_denormalize_k(Ni, r->search.kept_K[k]);
    r->search_status = st;
    if (!r->searched)
        /* pr is now in the search's frame, not the DAQ's, and a poor DAQ
         * start would end in a wrong basin (docs/bench/daq.md): say that
         * neither worked */
        return st == MVG_OK ? MVG_ENOTPD : st;
    return MVG_OK;
}

/* Without the fallback: Hartley §7 from the DAQ's plane at infinity (X_bar
 * = H^-1 X~ sends the plane (row 4 of H^-1) to infinity, so (v^T, 1) ~
 * that row in the frame whose reference camera is (I | 0), Hartley (2));
 * if that is off, poses and points again with the shared K (A.5, A.6) */
static mvg_status kp_start(kp_state *s)
{
    const mvg_kanatani_options *o = s->o;
    mvg_kanatani_report *r = &s->r;
    int k, nv = s->t->n_views, np = s->t->n_tracks;
    mvg_status st;
    if (!r->searched && o->refine_p2e && s->pr.ref_view >= 0) {
        mvg_real Hi[16], v[3], Kr[9];
        mvg_recon_p2e_options po = o->p2e;
        size_t m2 = mvg_arena_mark(s->ws);
        st = mvg_lu_inverse(4, s->dq.H, 4, Hi, 4, s->ws);
        mvg_arena_reset(s->ws, m2);
        if (st == MVG_ENOMEM) return st;
        if (st == MVG_OK && MVG_M(fabs)(Hi[15]) > MVG_R(1e3) * MVG_EPS * mvg_vec_norm2(4, Hi + 12)) {
            for (k = 0; k < 3; k++) v[k] = Hi[12 + k] / Hi[15];
            memcpy(Kr, s->Ks, sizeof Kr);
            po.flags = o->flags;
            st = mvg_recon_p2e(&s->pr, &po, Kr, v, &r->p2e, s->ws);
            r->p2e_status = st;
            if (st == MVG_ENOMEM) return st;
            if (st == MVG_OK) {
                st = mvg_recon_upgrade(s->tu, &s->pr, Kr, v, &s->eu, s->ws);
                if (st == MVG_ENOMEM) return st;
                r->refined = st == MVG_OK;
            }
        }
    }
    if (!r->refined && !r->searched) {
        mvg_daq_result sh = s->dq;
        st = mvg_daq_motion(&s->pr, s->tu, s->dq.H, s->Ks, 0, &sh, NULL, s->ws);
        if (st != MVG_OK) return st;
        memcpy(s->eu.K, s->Ks, sizeof s->Ks);
        memcpy(s->eu.R, sh.R, 9 * (size_t)nv * sizeof(mvg_real));
        memcpy(s->eu.t, sh.t, 3 * (size_t)nv * sizeof(mvg_real));
        memcpy(s->eu.X, sh.X, 3 * (size_t)np * sizeof(mvg_real));
        memcpy(s->eu.view_ok, sh.view_ok, (size_t)nv);
        memcpy(s->eu.point_ok, sh.point_ok, (size_t)np);
    }
    r->rms_start = kp_rms(s);
    r->rms_final = r->rms_start;
    return MVG_OK;
}

/* stage 3: Euclidean bundle adjustment, shared K (Hartley §5) */
static mvg_status kp_bundle(kp_state *s)
{
    mvg_recon_ebundle_options eo = s->o->ebundle;
    mvg_status st;
    if (!s->o->run_bundle) return MVG_OK;
    if (kp_stage(s->o, &s->r, 3)) return MVG_ECALLBACK;
    eo.flags = s->o->flags;
    st = mvg_recon_euclidean_ba(s->tu, &eo, &s->eu, &s->r.ebundle, s->ws);
    if (st != MVG_OK) return st;
    s->r.rms_final = kp_rms(s);
    return MVG_OK;
}

/* robust: outliers that fit the final model come back, points behind a
 * camera go; the bundle again on the new set (twice at most; the first
 * time whenever factorization ran on all observations with a few flagged) */
static mvg_status kp_readmit(kp_state *s)
{
    mvg_recon_ebundle_options eo;
    mvg_real thr = s->r.seq.threshold_px;
    mvg_status st;
    int rounds;
    if (!s->inl) return MVG_OK;
    eo = s->o->ebundle;
    eo.flags = s->o->flags;
    st = mvg__recon_readmit_rounds(s->t, &s->eu, &eo, s->o->run_bundle,
                                   s->o->seq.inlier_threshold > 0,
                                   s->tu == s->t && s->r.seq.n_outliers > 0, &thr, s->icnt, s->inl,
                                   s->iobs, &s->ti, &s->tu, &s->r.ebundle, &s->r.n_readmitted,
                                   &rounds, s->ws);
    if (st != MVG_OK) return st;
    if (rounds > 0) s->r.rms_final = kp_rms(s);
    s->r.seq.threshold_px = thr;
    return MVG_OK;
}

mvg_status mvg_kanatani_reconstruct(const mvg_tracks *t, const mvg_kanatani_options *o,
                                    mvg_reconstruct_result *res, mvg_kanatani_report *rep,
                                    mvg_arena *ws)
{
    static mvg_status (*const stages[])(kp_state *) = {
        kp_projective, kp_daq, kp_fallback, kp_start, kp_bundle, kp_readmit
    };
    mvg_kanatani_options od;
    kp_state s;
    size_t mark, k;
    int ref = -1, v;
    mvg_status st;

    memset(&s, 0, sizeof s);
    /* every early failure still writes the report (stage 0) */
    if (!t || !res || !ws || !res->R || !res->t || !res->view_ok || !res->point_ok ||
        (t->n_tracks > 0 && !res->X)) {
        if (rep) *rep = s.r;
        return MVG_EINVAL;
    }
    if (!o) {
        mvg_kanatani_options_default(&od);
        o = &od;
    }
    /* every stage's options, before any work (issue 19 item 4) */
    if ((o->projective != MVG_KAN_PROJ_FACTORIZATION && o->projective != MVG_KAN_PROJ_SEQUENTIAL) ||
        mvg__kan_options_check(t, o) != MVG_OK) {
        if (rep) *rep = s.r;
        return MVG_EINVAL;
    }
    s.t = s.tu = t;
    s.o = o;
    s.ws = ws;
    st = mvg_tracks_validate(t, &s.r.tracks, ws);
    /* too few views or usable tracks: MVG_EDEGENERATE, the rule of
     * Hartley's route, so both methods agree (issue 19 item 3) */
    if (st == MVG_OK && (t->n_views < 3 || s.r.tracks.n_usable_tracks < 8)) st = MVG_EDEGENERATE;
    if (st == MVG_OK) st = mvg__recon_arena_check(mvg_kanatani_reconstruct_workspace(t, o), ws);
    if (st != MVG_OK) {
        if (rep) *rep = s.r;
        return st;
    }
    mark = mvg_arena_mark(ws);
    st = kp_alloc(&s);
    for (k = 0; k < sizeof stages / sizeof *stages && st == MVG_OK; k++) st = stages[k](&s);
    if (st == MVG_OK) {
        /* the reference view has R = I, t = 0 from A.5 and the bundle holds it */
        if (s.pr.ref_view >= 0 && s.eu.view_ok[s.pr.ref_view]) ref = s.pr.ref_view;
        for (v = 0; v < t->n_views && ref < 0; v++)
            if (s.eu.view_ok[v]) ref = v;
        mvg__recon_result_out(s.tu, &s.eu, &s.r.ebundle, ref, res, s.cnt);
        mvg__recon_inlier_out(t, &s.eu, s.inl, res);
        res->noise_px = s.r.seq.noise_px;
        res->threshold_px = s.r.seq.threshold_px;
    }
    mvg_arena_reset(ws, mark);
    if (rep) *rep = s.r;
    return st;
}

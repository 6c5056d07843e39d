/* src/recon/kan_pipeline.c - Kanatani's route end to end: projective
 * factorization (§4.5, Appendix B), DAQ upgrading (§4.3-4.4, Appendix A),
 * then Hartley's Euclidean bundle adjustment with one shared K (§5). */
#include <string.h>
#include "mvg/kanatani.h"
#include "mvg/lu.h"
#include "mvg/blas.h"
#include "recon_internal.h"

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

static size_t kp_max(size_t a, size_t b) { return a > b ? a : b; }

/* scratch arrays: projective (P, X, flags), DAQ result (K, R, t, X,
 * flags), Euclidean (R, t, X, flags), per-view f and counts */
static size_t kp_arrays(int nv, int np)
{
    size_t v = (size_t)nv, p = (size_t)np, s;
    s = mvg_ws_reals(mvg_size_add(mvg_size_mul(12, v), mvg_size_mul(4, p)));
    s = mvg_size_add(s, mvg_ws_reals(mvg_size_add(mvg_size_mul(21, v), mvg_size_mul(3, p))));
    s = mvg_size_add(s, mvg_ws_reals(mvg_size_add(mvg_size_mul(12, v), mvg_size_mul(3, p))));
    s = mvg_size_add(s, mvg_ws_bytes(mvg_size_mul(3, v + p)));
    s = mvg_size_add(s, mvg_ws_reals(mvg_size_mul(2, v)));
    s = mvg_size_add(s, mvg_ws_ints(v));
    return s;
}

size_t mvg_kanatani_reconstruct_workspace(const mvg_tracks *t, const mvg_kanatani_options *o)
{
    mvg_kanatani_options od;
    size_t a, b;
    int nv, np;
    if (!t || t->n_views < 1 || t->n_tracks < 0 || t->n_obs < 0 || (t->n_obs && !t->obs)) return 0;
    if (!o) {
        mvg_kanatani_options_default(&od);
        o = &od;
    }
    nv = t->n_views;
    np = t->n_tracks;
    if (o->projective == MVG_KAN_PROJ_FACTORIZATION) {
        a = mvg_projfact_tracks_workspace(t, o->fact.method);
        if (a == 0) return 0;
    } else {
        a = 0;
    }
    if (o->projective != MVG_KAN_PROJ_FACTORIZATION || o->seq.robust) {
        b = mvg_recon_projective_workspace(t, &o->seq);
        if (b == 0) return 0;
        a = kp_max(a, b);
    }
    if (o->seq.robust) a = kp_max(a, mvg__recon_readmit_workspace(t->n_obs));
    b = mvg_daq_workspace(nv, np);
    a = kp_max(a, b);
    a = kp_max(a, mvg_daq_motion_workspace(nv, np));
    a = kp_max(a, mvg_recon_p2e_workspace(nv));
    if (o->search_fallback) {
        a = kp_max(a, mvg_recon_quasi_affine_workspace(nv, np, t->n_obs));
        a = kp_max(a, mvg_recon_search_workspace(nv, np));
    }
    a = kp_max(a, mvg_size_add(mvg_recon_upgrade_workspace(), mvg_lu_workspace(4)));
    b = mvg_recon_euclidean_ba_workspace(t, &o->ebundle);
    if (b == 0) return 0;                                  /* invalid options */
    a = kp_max(a, b);
    a = kp_max(a, mvg_tracks_validate_workspace(nv, np, t->n_obs));
    b = kp_arrays(nv, np);
    if (o->seq.robust)                    /* inl, cnt, the inliers' list */
        b = mvg_size_add(b, mvg_size_add(mvg_ws_bytes((size_t)t->n_obs + 1),
                         mvg_size_add(mvg_ws_ints((size_t)np + 1),
                                      mvg_ws_bytes(mvg_size_mul((size_t)t->n_obs + 1, sizeof(mvg_obs))))));
    return mvg_size_add(b, a);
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

mvg_status mvg_kanatani_reconstruct(const mvg_tracks *t, const mvg_kanatani_options *o,
                                    mvg_reconstruct_result *res, mvg_kanatani_report *rep,
                                    mvg_arena *ws)
{
    mvg_kanatani_options od;
    mvg_kanatani_report r;
    mvg_projective pr;
    mvg_daq_result dq, sh;
    mvg_euclidean eu;
    mvg_daq_options dopt;
    mvg_real *fs, *buf, Ks[9], fmin = 0, fmax = 0;
    unsigned char *flags, *inl = NULL;
    int *cnt, nv, np, k, n, ref = -1, daq_ok, *icnt = NULL;
    const mvg_tracks *tu = t;     /* the observations the stages use */
    mvg_tracks ti;
    mvg_obs *iobs = NULL;
    size_t mark;
    mvg_status st;

    if (!t || !res || !ws || !res->R || !res->t || !res->view_ok || !res->point_ok ||
        (t->n_tracks > 0 && !res->X))
        return MVG_EINVAL;
    if (!o) {
        mvg_kanatani_options_default(&od);
        o = &od;
    }
    if (o->projective != MVG_KAN_PROJ_FACTORIZATION && o->projective != MVG_KAN_PROJ_SEQUENTIAL)
        return MVG_EINVAL;
    memset(&r, 0, sizeof r);
    st = mvg_tracks_validate(t, &r.tracks, ws);
    if (st != MVG_OK) {
        if (rep) *rep = r;
        return st;
    }
    nv = t->n_views;
    np = t->n_tracks;
    if (nv < 3) {
        if (rep) *rep = r;
        return MVG_EDEGENERATE;
    }
    st = mvg__recon_arena_check(mvg_kanatani_reconstruct_workspace(t, o), ws);
    if (st != MVG_OK) {
        if (rep) *rep = r;
        return st;
    }
    mark = mvg_arena_mark(ws);
    pr.n_views = dq.n_views = eu.n_views = nv;
    pr.n_points = dq.n_points = eu.n_points = np;
    pr.P = mvg_arena_reals(ws, 12 * (size_t)nv + 4 * (size_t)np);
    dq.K = mvg_arena_reals(ws, 21 * (size_t)nv + 3 * (size_t)np);
    eu.R = mvg_arena_reals(ws, 12 * (size_t)nv + 3 * (size_t)np);
    flags = (unsigned char *)mvg_arena_alloc(ws, 3 * ((size_t)nv + (size_t)np));
    fs = mvg_arena_reals(ws, 2 * (size_t)nv);
    cnt = mvg_arena_ints(ws, (size_t)nv);
    if (o->seq.robust) {
        inl = (unsigned char *)mvg_arena_alloc(ws, (size_t)t->n_obs + 1);
        icnt = mvg_arena_ints(ws, (size_t)np + 1);
        iobs = (mvg_obs *)mvg_arena_alloc(ws, ((size_t)t->n_obs + 1) * sizeof(mvg_obs));
    }
    if (!pr.P || !dq.K || !eu.R || !flags || !fs || !cnt ||
        (o->seq.robust && (!inl || !icnt || !iobs))) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    pr.X = pr.P + 12 * nv;
    pr.view_ok = flags;
    pr.point_ok = flags + nv;
    pr.ref_view = -1;
    dq.R = dq.K + 9 * nv;
    dq.t = dq.R + 9 * nv;
    dq.X = dq.t + 3 * nv;
    dq.view_ok = flags + nv + np;
    dq.point_ok = dq.view_ok + nv;
    eu.t = eu.R + 9 * nv;
    eu.X = eu.t + 3 * nv;
    eu.view_ok = dq.point_ok + np;
    eu.point_ok = eu.view_ok + nv;
    buf = fs + nv;

    /* ---- stage 1: projective reconstruction */
    if (kp_stage(o, &r, 1)) { st = MVG_ECALLBACK; goto fail; }
    if (o->seq.robust) {
        /* factorization needs complete, clean tracks: the robust sequential
         * stage first, for its verdicts.  With more than 1% of the
         * observations outliers it is the projective reconstruction
         * (outliers as missing data); with fewer (the Gaussian tail beyond
         * the 3.5-sigma threshold is 0.2%) factorization runs on all of
         * them as without mismatches, and the final bundle on the inliers */
        st = mvg_recon_projective(t, &o->seq, &pr, inl, &r.seq, ws);
        r.proj_status = st;
        if (st != MVG_OK) goto fail;
        if (r.seq.n_outliers > t->n_obs / 100 || o->projective != MVG_KAN_PROJ_FACTORIZATION) {
            r.outliers_as_missing = r.seq.n_outliers > 0;
            mvg__recon_filter(t, inl, iobs, &ti);
            tu = &ti;
        }
    }
    if (tu != t || (o->seq.robust && o->projective != MVG_KAN_PROJ_FACTORIZATION)) {
        /* the robust stage's reconstruction is the projective stage */
    } else if (o->projective == MVG_KAN_PROJ_FACTORIZATION) {
        mvg_projfact_options fo = o->fact;
        if (fo.ref_view < 0) fo.ref_view = 0;     /* (I | 0) for §7 */
        r.fact.history = NULL;
        r.fact.history_cap = 0;
        st = mvg_projfact(t, &fo, &pr, &r.fact, ws);
    } else {
        st = mvg_recon_projective(t, &o->seq, &pr, NULL, &r.seq, ws);
    }
    r.proj_status = st;
    if (tu != t || (o->seq.robust && o->projective != MVG_KAN_PROJ_FACTORIZATION)) st = MVG_OK;
    if (st != MVG_OK && st != MVG_ENOCONV) goto fail;

    /* ---- stage 2: DAQ upgrading */
    if (kp_stage(o, &r, 2)) { st = MVG_ECALLBACK; goto fail; }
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
    st = mvg_daq_upgrade(&pr, tu, &dopt, &dq, &r.daq, ws);
    r.daq_status = st;
    r.rms_proj = o->projective == MVG_KAN_PROJ_FACTORIZATION ? r.fact.rms : r.seq.rms_after;
    daq_ok = st == MVG_OK || st == MVG_ENOCONV;
    /* a DAQ failure (MVG_EDEGENERATE: Omega not rank 3, ...) is a poor
     * start too: the search below can still give the plane at infinity */
    if (st == MVG_ENOMEM || st == MVG_ECALLBACK ||
        (!daq_ok && !(o->search_fallback && pr.ref_view >= 0)))
        goto fail;
    for (k = 0; k < 9; k++) Ks[k] = (k == 8) ? 1 : 0;
    if (!daq_ok) {
        r.daq_poor = 1;
    } else {
        int i;
        static const int idx[3] = {0, 2, 5};
        r.rms_daq = r.daq.rms;
        r.daq_poor = r.rms_daq > 3 * r.rms_proj + MVG_R(0.5);
        /* one K: the medians of the per-view f, u0, v0 (Kanatani (61)) */
        for (i = 0; i < 3; i++) {
            n = 0;
            for (k = 0; k < nv; k++)
                if (dq.view_ok[k]) fs[n++] = dq.K[9 * k + idx[i]];
            if (n == 0) { st = MVG_EDEGENERATE; goto fail; }
            Ks[idx[i]] = kp_median(n, fs, buf);
            if (i == 0) {
                fmin = buf[0];
                fmax = buf[n - 1];
            }
        }
        Ks[4] = Ks[0];
        r.f_spread = Ks[0] > 0 ? (fmax - fmin) / Ks[0] : 0;
    }
    memcpy(r.K_start, Ks, sizeof Ks);
    /* Hartley §7 from the DAQ's plane at infinity: X_bar = H^-1 X~ sends
     * the plane (row 4 of H^-1) to infinity, so (v^T, 1) ~ that row in
     * the frame whose reference camera is (I | 0) (Hartley (2)) */
    /* A DAQ start far off (a camera off its model: skew, aspect ratio)
     * leaves §7 in a wrong basin.  Then the plane at infinity comes from
     * Hartley's route instead, on the same projective reconstruction: the
     * cheiral LP (§9) and the search of the region it bounds, each
     * candidate refined by §7 (mvg_recon_search). */
    if (r.daq_poor && o->search_fallback && pr.ref_view >= 0) {
        mvg_real v0[3], v[3], Kr[9], Ni[9];
        mvg_recon_search_options so = o->search;
        so.p2e.flags = o->flags;
        /* as in mvg_reconstruct_uncalibrated: stages 2-5 in normalized
         * image coordinates (K of order 1), K back to pixels after */
        mvg__recon_normalize(tu, &pr, Ni);
        st = mvg_recon_quasi_affine(tu, &pr, v0, &r.cheiral, ws);
        if (st == MVG_ENOMEM) goto fail;
        if (st == MVG_OK) st = mvg_recon_search(tu, &pr, v0, &so, Kr, v, &r.search, ws);
        if (st == MVG_ENOMEM) goto fail;
        if (st == MVG_OK) {
            st = mvg_recon_upgrade(tu, &pr, Kr, v, &eu, ws);
            if (st == MVG_ENOMEM) goto fail;
            r.searched = st == MVG_OK;
            if (r.searched) mvg__recon_denormalize_k(Ni, eu.K);
        }
        for (k = 0; k < r.search.n_kept; k++) mvg__recon_denormalize_k(Ni, r.search.kept_K[k]);
        r.search_status = st;
        if (!r.searched) {
            /* pr is now in the search's frame, not the DAQ's, and a poor
             * DAQ start would end in a wrong basin (docs/bench/daq.md):
             * say that neither worked */
            if (st == MVG_OK) st = MVG_ENOTPD;
            goto fail;
        }
    }
    if (!r.searched && !daq_ok) {
        st = r.daq_status;              /* neither DAQ nor the search */
        goto fail;
    }
    if (!r.searched && o->refine_p2e && pr.ref_view >= 0) {
        mvg_real Hi[16], v[3], Kr[9];
        mvg_recon_p2e_options po = o->p2e;
        size_t m2 = mvg_arena_mark(ws);
        st = mvg_lu_inverse(4, dq.H, 4, Hi, 4, ws);
        mvg_arena_reset(ws, m2);
        if (st == MVG_ENOMEM) goto fail;
        if (st == MVG_OK && MVG_M(fabs)(Hi[15]) > MVG_R(1e3) * MVG_EPS * mvg_vec_norm2(4, Hi + 12)) {
            for (k = 0; k < 3; k++) v[k] = Hi[12 + k] / Hi[15];
            memcpy(Kr, Ks, sizeof Kr);
            po.flags = o->flags;
            st = mvg_recon_p2e(&pr, &po, Kr, v, &r.p2e, ws);
            r.p2e_status = st;
            if (st == MVG_ENOMEM) goto fail;
            if (st == MVG_OK) {
                st = mvg_recon_upgrade(tu, &pr, Kr, v, &eu, ws);
                if (st == MVG_ENOMEM) goto fail;
                r.refined = st == MVG_OK;
            }
        }
    }
    if (!r.refined && !r.searched) {
        /* poses and points again with the shared K (A.5, A.6) */
        sh = dq;
        st = mvg_daq_motion(&pr, tu, dq.H, Ks, 0, &sh, NULL, ws);
        if (st != MVG_OK) goto fail;
        memcpy(eu.K, Ks, sizeof Ks);
        memcpy(eu.R, sh.R, 9 * (size_t)nv * sizeof(mvg_real));
        memcpy(eu.t, sh.t, 3 * (size_t)nv * sizeof(mvg_real));
        memcpy(eu.X, sh.X, 3 * (size_t)np * sizeof(mvg_real));
        memcpy(eu.view_ok, sh.view_ok, (size_t)nv);
        memcpy(eu.point_ok, sh.point_ok, (size_t)np);
    }
    r.rms_start = mvg__recon_rms(tu, eu.K, 0, eu.R, eu.t, eu.X, eu.view_ok, eu.point_ok, NULL, NULL);
    r.rms_final = r.rms_start;

    /* ---- stage 3: Euclidean bundle adjustment, shared K (Hartley §5) */
    if (o->run_bundle) {
        mvg_recon_ebundle_options eo = o->ebundle;
        if (kp_stage(o, &r, 3)) { st = MVG_ECALLBACK; goto fail; }
        eo.flags = o->flags;
        st = mvg_recon_euclidean_ba(tu, &eo, &eu, &r.ebundle, ws);
        if (st != MVG_OK) goto fail;
        r.rms_final = mvg__recon_rms(tu, eu.K, 0, eu.R, eu.t, eu.X, eu.view_ok, eu.point_ok, NULL, NULL);
    }
    if (inl) {
        /* outliers that fit the final model come back, points behind a
         * camera go; the bundle again on the new set (twice at most) */
        mvg_real thr = r.seq.threshold_px;
        int round, n1 = 0, n2 = 0, force = tu == t && r.seq.n_outliers > 0;
        for (k = 0; k < t->n_obs; k++) n1 += inl[k];
        for (round = 0; round < 2; round++) {
            mvg_recon_ebundle_options eo = o->ebundle;
            int ch;
            st = mvg__recon_readmit(t, &eu, &thr, o->seq.inlier_threshold > 0, icnt, inl, &ch, ws);
            if (st != MVG_OK) goto fail;
            if (!ch && !force) break;
            force = 0;
            mvg__recon_filter(t, inl, iobs, &ti);
            tu = &ti;
            if (!o->run_bundle) break;
            eo.flags = o->flags;
            st = mvg_recon_euclidean_ba(tu, &eo, &eu, &r.ebundle, ws);
            if (st != MVG_OK) goto fail;
            r.rms_final = mvg__recon_rms(tu, eu.K, 0, eu.R, eu.t, eu.X, eu.view_ok, eu.point_ok, NULL, NULL);
        }
        for (k = 0; k < t->n_obs; k++) n2 += inl[k];
        r.n_readmitted = n2 > n1 ? n2 - n1 : 0;
        r.seq.threshold_px = thr;
    }

    /* ---- outputs (the reference view has R = I, t = 0 from A.5 and the
     * bundle holds it) */
    if (pr.ref_view >= 0 && eu.view_ok[pr.ref_view]) ref = pr.ref_view;
    for (k = 0; k < nv && ref < 0; k++)
        if (eu.view_ok[k]) ref = k;
    mvg__recon_result_out(tu, &eu, &r.ebundle, ref, res, cnt);
    mvg__recon_inlier_out(t, &eu, inl, res);
    res->noise_px = r.seq.noise_px;
    res->threshold_px = r.seq.threshold_px;
    mvg_arena_reset(ws, mark);
    if (rep) *rep = r;
    return MVG_OK;

fail:
    mvg_arena_reset(ws, mark);
    if (rep) *rep = r;
    return st;
}

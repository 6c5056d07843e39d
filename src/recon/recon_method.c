/* src/recon/recon_method.c - mvg_reconstruct: the uncalibrated pipeline
 * with the method chosen by mvg_reconstruct_options.method (Hartley's
 * route, or Kanatani's factorization route).  A separate unit so that a
 * program calling mvg_reconstruct_uncalibrated alone (a firmware) does not
 * link Kanatani's code: the choice costs ~20 KB of flash on Cortex-M7. */
#include <string.h>
#include "mvg/recon.h"
#include "mvg/kanatani.h"
#include "recon_internal.h"
#include "recon_optcheck.h"

/* method FACTORIZATION: Kanatani's options from the pipeline's */
static void rm_kan_options(const mvg_tracks *t, const mvg_reconstruct_options *o,
                           mvg_kanatani_options *ko)
{
    mvg_kanatani_options_default(ko);
    if (t->n_obs != t->n_views * t->n_tracks) ko->projective = MVG_KAN_PROJ_SEQUENTIAL;
    ko->seq = o->proj;
    ko->search = o->search;
    ko->flags = o->flags;
    ko->run_bundle = o->run_bundle;
    ko->ebundle = o->ebundle;
    ko->progress = o->progress;
    ko->progress_user = o->progress_user;
}

/* method FACTORIZATION: run mvg_kanatani_reconstruct and report what has
 * a counterpart in the pipeline's report */
static mvg_status rm_kanatani(const mvg_tracks *t, const mvg_reconstruct_options *o,
                              mvg_reconstruct_result *res, mvg_reconstruct_report *rep,
                              mvg_arena *ws)
{
    mvg_kanatani_options ko;
    mvg_kanatani_report kr;
    mvg_reconstruct_report r;
    mvg_status st;
    rm_kan_options(t, o, &ko);
    memset(&kr, 0, sizeof kr);
    st = mvg_kanatani_reconstruct(t, &ko, res, &kr, ws);
    if (o->kanatani_report) *o->kanatani_report = kr;
    memset(&r, 0, sizeof r);
    r.short_view = -1;
    r.identical[0] = r.identical[1] = -1;
    r.cheiral = kr.cheiral;
    r.search = kr.search;
    r.stage = kr.stage;
    r.tracks = kr.tracks;
    r.ebundle = kr.ebundle;
    r.rms_stage6 = kr.rms_final;
    if (ko.projective == MVG_KAN_PROJ_SEQUENTIAL || o->proj.robust) r.proj = kr.seq;
    r.outliers_as_missing = kr.outliers_as_missing;
    r.n_readmitted = kr.n_readmitted;
    r.noise_px = kr.seq.noise_px;
    r.threshold_px = kr.seq.threshold_px;
    if (kr.seq.degeneracy & MVG_RECON_DEGEN_NO_PARALLAX) r.warnings |= MVG_RECON_W_NO_PARALLAX;
    if (kr.seq.degeneracy & MVG_RECON_DEGEN_PLANAR) r.warnings |= MVG_RECON_W_PLANAR;
    if (kr.seq.n_views_few_inliers > 0) r.warnings |= MVG_RECON_W_FEW_INLIERS;
    if (st == MVG_OK) {
        mvg_euclidean e;
        r.n_outliers = res->n_outliers;
        if (r.n_outliers > 0) r.warnings |= MVG_RECON_W_OUTLIERS;
        memset(&e, 0, sizeof e);
        e.n_views = t->n_views;
        e.n_points = t->n_tracks;
        e.R = res->R;
        e.t = res->t;
        e.X = res->X;
        e.view_ok = res->view_ok;
        e.point_ok = res->point_ok;
        r.centre_line_ratio = mvg__recon_centre_line_ratio(&e, ws);
        if (r.centre_line_ratio < MVG_R(0.02)) r.warnings |= MVG_RECON_W_COLLINEAR;
    }
    if (t->n_views < 3) r.warnings |= MVG_RECON_W_FEW_VIEWS;
    if (kr.ebundle.ba_status == MVG_ENOCONV) r.warnings |= MVG_RECON_W_NO_CONV;
    r.rms_stage5 = kr.rms_start;
    /* the calibration model: no selection here, the K of the flags (the
     * full K without any), and no figures (mvg/recon.h calib_no_selection) */
    r.calib_no_selection = 1;
    r.calib_model = ko.flags;
    r.calib_index = ko.flags == 0 ? 0 : ko.flags == MVG_RECON_ZERO_SKEW ? 1
                  : ko.flags == (MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS) ? 2 : -1;
    r.calib_reason = MVG_RECON_CALIB_FORCED;
    r.calib_pp_source = MVG_RECON_PP_NONE;
    if (rep) *rep = r;
    return st;
}

/* The report of a call refused before any stage ran (stage 0). */
static void rm_blank_report(const mvg_reconstruct_options *o, mvg_reconstruct_report *rep)
{
    if (rep) {
        memset(rep, 0, sizeof *rep);
        rep->short_view = -1;
        rep->identical[0] = rep->identical[1] = -1;
        rep->cheiral.chosen = -1;
    }
    if (o && o->method == MVG_RECON_METHOD_FACTORIZATION && o->kanatani_report)
        memset(o->kanatani_report, 0, sizeof *o->kanatani_report);
}

size_t mvg_reconstruct_workspace(const mvg_tracks *t, const mvg_reconstruct_options *o)
{
    mvg_reconstruct_options od;
    mvg_kanatani_options ko;
    if (!t || t->n_views < 1 || t->n_tracks < 0 || t->n_obs < 0 || (t->n_obs && !t->obs))
        return 0;
    if (!o) {
        mvg_reconstruct_options_default(&od);
        o = &od;
    }
    if (mvg__recon_options_check(o) != MVG_OK) return 0;   /* both methods alike */
    if (o->method == MVG_RECON_METHOD_HARTLEY) return mvg_reconstruct_uncalibrated_workspace(t, o);
    if (o->method != MVG_RECON_METHOD_FACTORIZATION) return 0;
    if (o->flags & MVG_RECON_FIXED_PP) return 0;          /* Hartley's route only */
    rm_kan_options(t, o, &ko);
    return mvg_kanatani_reconstruct_workspace(t, &ko);
}

/* the name before mvg_reconstruct_workspace followed the method */
size_t mvg_reconstruct_method_workspace(const mvg_tracks *t, const mvg_reconstruct_options *o)
{
    return mvg_reconstruct_workspace(t, o);
}

mvg_status mvg_reconstruct(const mvg_tracks *t, const mvg_reconstruct_options *o,
                           mvg_reconstruct_result *res, mvg_reconstruct_report *rep,
                           mvg_arena *ws)
{
    mvg_reconstruct_options od;
    if (!o) {
        mvg_reconstruct_options_default(&od);
        o = &od;
    }
    /* the options both methods share are checked alike (issue 19 item 4) */
    if (!t || !res || !ws ||
        (o->method != MVG_RECON_METHOD_HARTLEY && o->method != MVG_RECON_METHOD_FACTORIZATION) ||
        mvg__recon_options_check(o) != MVG_OK) {
        rm_blank_report(o, rep);
        return MVG_EINVAL;
    }
    if (o->method == MVG_RECON_METHOD_HARTLEY) return mvg_reconstruct_uncalibrated(t, o, res, rep, ws);
    if (o->flags & MVG_RECON_FIXED_PP) {                   /* Hartley's route only */
        rm_blank_report(o, rep);
        return MVG_EINVAL;
    }
    return rm_kanatani(t, o, res, rep, ws);
}

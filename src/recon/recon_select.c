/* src/recon/recon_select.c - the calibration model's figures and words:
 * which K entries a final bundle determines (its K covariance), the
 * chi-square limits of the nested-model test and the names the report and
 * model.json use, the plausibility of a K and each ladder model's verdict
 * (the rule itself: include/mvg/recon.h, "the calibration model chosen";
 * the ladder runs its models in recon_pipeline.c, pl_select). */
#include "mvg/recon.h"
#include "recon_internal.h"

/* chi^2 quantiles at 0.99 for 1..5 degrees of freedom (the upper 1% points
 * of the chi-square distribution, e.g. Abramowitz & Stegun Table 26.8) */
mvg_real mvg__recon_chi2_99(int d)
{
    static const mvg_real q[5] = {MVG_R(6.635), MVG_R(9.210), MVG_R(11.345), MVG_R(13.277),
                                  MVG_R(15.086)};
    if (d < 1) return 0;
    return q[d > 5 ? 4 : d - 1];
}

int mvg__recon_calib_n_fixed(int flags)
{
    return !!(flags & MVG_RECON_ZERO_SKEW) + !!(flags & MVG_RECON_SQUARE_PIXELS) +
           !!(flags & MVG_RECON_FIXED_PU) + !!(flags & MVG_RECON_FIXED_PV);
}

/* The principal-point coordinate ladder model 3 holds (recon.h, "the
 * calibration model chosen"), from the figures f of the answer so far and
 * the frame box (centre u, v, width, height): MVG_RECON_FIXED_PU when
 * sd(p_u) / w exceeds sd(p_v) / h, else MVG_RECON_FIXED_PV (a degenerate
 * frame axis: the standard deviations themselves); 0 when f has no
 * covariance to read (both 0, or either not finite). */
int mvg__recon_calib_weak_pp(const mvg_recon_calib_figures *f, const mvg_real box[4])
{
    mvg_real su = f->k_sd[2], sv = f->k_sd[4];
    if (!(su >= 0) || !(sv >= 0) || !mvg_all_finite(box, 4) || (su == 0 && sv == 0)) return 0;
    if (box[2] > 0 && box[3] > 0) {
        su /= box[2];
        sv /= box[3];
    }
    return su > sv ? MVG_RECON_FIXED_PU : MVG_RECON_FIXED_PV;
}

/* f from a final bundle's report eb (its K in K): cost, rms, sigma, the
 * largest relative standard deviation of a free K entry (scales as the
 * k_weak warnings: k_u and k_v themselves, s, p_u, p_v against k_v), the
 * correlation's least eigenvalue and the verdict "determined" (converged,
 * and with the covariance: relative sd <= 5%, least eigenvalue >= 1e-3;
 * a covariance asked for (cov_wanted) but not had - its system singular -
 * means not determined; without one asked for only the convergence is
 * known) */
void mvg__recon_calib_fill(const mvg_recon_ebundle_report *eb, const mvg_real K[9], int flags,
                           int cov_wanted, mvg_recon_calib_figures *f)
{
    static const int kidx[5] = {0, 1, 2, 4, 5};
    int k;
    f->flags = flags;
    f->tried = 1;
    f->status = MVG_OK;
    f->ba_status = eb->ba_status;
    f->n_fixed = mvg__recon_calib_n_fixed(flags);
    f->n_obs = eb->n_obs_used;
    f->rms = eb->rms_after;
    f->cost = eb->rms_after * eb->rms_after * (mvg_real)eb->n_obs_used;
    f->sigma = eb->sigma;
    f->k_rel_sd_max = 0;
    for (k = 0; k < 9; k++) f->K[k] = K[k];
    for (k = 0; k < 5; k++) {
        mvg_real sc = (k == 0 || k == 3) ? MVG_M(fabs)(K[kidx[k]]) : MVG_M(fabs)(K[4]);
        mvg_real rel;
        f->k_sd[k] = eb->cov_ok ? eb->k_sd[k] : 0;
        f->k_weak_dir[k] = eb->cov_ok ? eb->k_weak_dir[k] : 0;
        rel = sc > 0 ? f->k_sd[k] / sc : 0;
        if (rel > f->k_rel_sd_max) f->k_rel_sd_max = rel;
    }
    f->k_corr_min_eig = eb->cov_ok ? eb->k_corr_min_eig : 1;
    f->verdict = MVG_RECON_CAND_NOT_TRIED;
    f->chi2_ref = -1;
    f->chi2 = f->chi2_limit = 0;
    /* a covariance asked for but singular: some K direction is not
     * constrained at all where the bundle ended (e.g. the focal length
     * running to infinity) - a degenerate K (recon.h, "plausible") */
    f->implausible = cov_wanted && !eb->cov_ok ? MVG_RECON_IMPL_SINGULAR : 0;
    f->determined = eb->ba_status == MVG_OK && (eb->cov_ok || !cov_wanted);
    if (eb->cov_ok && (f->k_rel_sd_max > MVG_R(0.05) || f->k_corr_min_eig < MVG_R(1e-3)))
        f->determined = 0;
}

/* The frame K is judged against (recon.h, "plausible"): the image
 * (pixel centres at integers) when image_size is given, else the
 * observations' bounding box; box = (centre u, centre v, width, height). */
void mvg__recon_calib_frame(const mvg_tracks *t, const mvg_real image_size[2], mvg_real box[4])
{
    mvg_real lo[2] = {0, 0}, hi[2] = {0, 0};
    int k;
    if (image_size && mvg_all_finite(image_size, 2) && image_size[0] > 0 && image_size[1] > 0) {
        box[0] = (image_size[0] - 1) / 2;
        box[1] = (image_size[1] - 1) / 2;
        box[2] = image_size[0];
        box[3] = image_size[1];
        return;
    }
    for (k = 0; k < t->n_obs; k++) {
        mvg_real x = t->obs[k].x, y = t->obs[k].y;
        if (k == 0 || x < lo[0]) lo[0] = x;
        if (k == 0 || x > hi[0]) hi[0] = x;
        if (k == 0 || y < lo[1]) lo[1] = y;
        if (k == 0 || y > hi[1]) hi[1] = y;
    }
    box[0] = (lo[0] + hi[0]) / 2;
    box[1] = (lo[1] + hi[1]) / 2;
    box[2] = hi[0] - lo[0];
    box[3] = hi[1] - lo[1];
}

/* The plausibility of f->K in the frame box (recon.h: aspect in [1/2, 2],
 * |s| <= k_u / sqrt(3), field of view <= 150 degrees per axis, i.e.
 * w / (2 k) <= tan 75 = 2 + sqrt 3, the principal point within 1.5 frame
 * sizes of the frame's centre); the figures, then the bits. */
void mvg__recon_calib_plausible(const mvg_real box[4], mvg_recon_calib_figures *f)
{
    const mvg_real *K = f->K;
    mvg_real ku = K[0], kv = K[4], hw, hh, du, dv;
    f->implausible &= MVG_RECON_IMPL_SINGULAR;           /* (from the fill) */
    f->aspect = f->skew_ratio = f->field_deg = f->pp_offset = 0;
    if (!mvg_all_finite(K, 9) || !(ku > 0) || !(kv > 0)) {
        f->implausible |= MVG_RECON_IMPL_NONFINITE;
        return;
    }
    hw = box[2] / 2;
    hh = box[3] / 2;
    f->aspect = ku / kv;
    f->skew_ratio = MVG_M(fabs)(K[1]) / ku;
    f->field_deg = 2 * mvg_atan2(hw / ku > hh / kv ? hw / ku : hh / kv, MVG_R(1.0)) * (180 / MVG_PI);
    du = box[2] > 0 ? MVG_M(fabs)(K[2] - box[0]) / box[2] : 0;
    dv = box[3] > 0 ? MVG_M(fabs)(K[5] - box[1]) / box[3] : 0;
    f->pp_offset = du > dv ? du : dv;
    if (!(f->aspect >= MVG_R(0.5) && f->aspect <= 2)) f->implausible |= MVG_RECON_IMPL_ASPECT;
    if (!(f->skew_ratio <= 1 / MVG_M(sqrt)(MVG_R(3.0)))) f->implausible |= MVG_RECON_IMPL_SKEW;
    if (!(hw <= (2 + MVG_M(sqrt)(MVG_R(3.0))) * ku && hh <= (2 + MVG_M(sqrt)(MVG_R(3.0))) * kv))
        f->implausible |= MVG_RECON_IMPL_FIELD;
    /* a degenerate frame (one observation, or all on a line) gives no
     * scale for the principal point: then only the other rules */
    if (box[2] > 0 && box[3] > 0 && !(f->pp_offset <= MVG_R(1.5)))
        f->implausible |= MVG_RECON_IMPL_PP;
}

/* f's chi^2 test against model w of cal (the reference or a witness),
 * cref the lowest cost of the accepted models: the statistic (cost above
 * cref in units of w's sigma^2; a reference that fits exactly, sigma 0:
 * only an exact fit is within its noise) and its 0.99 limit for the
 * parameters f holds beyond w's */
static void judge_chi2(mvg_recon_calib_figures *f, const mvg_recon_calib_figures *cal, int w,
                       mvg_real cref)
{
    mvg_real s2 = cal[w].sigma * cal[w].sigma, dc = f->cost - cref;
    f->chi2_ref = w;
    f->chi2 = s2 > 0 ? dc / s2 : (dc > 0 ? MVG_R(1e30) : 0);
    f->chi2_limit = mvg__recon_chi2_99(f->n_fixed - cal[w].n_fixed);
}

/* The verdict of ladder model m (its figures cal[m] filled, or tried with
 * a failed status), against the reference *ref (the first converged,
 * plausible model; -1 before it, then set here) and *cref, the lowest
 * cost of the accepted models so far (every later model of the nested
 * ladder is a point of the reference's model too, so the lowest cost seen
 * is the best estimate of the reference's optimum; updated here).
 * Before a reference, a converged model whose only implausibility is a
 * singular K covariance (MVG_RECON_IMPL_SINGULAR) is a witness, *ref =
 * -2 - its index: never an answer, but its cost is a point of every later
 * model's richer model too, so the first plausible model must pass the
 * chi^2 test against it to become the reference (recon.h).  Where a K
 * direction is truly free, holding it costs nothing and the test passes;
 * where the covariance's pivot test is beyond the precision (single
 * precision, narrow fields: Table 1 seeds 7, 10, 12 at every sigma in
 * float, whose full and zero-skew fits are the truth), the reductions
 * that cost thousands of px^2 are rejected instead of answered. */
void mvg__recon_calib_judge(mvg_recon_calib_figures *cal, int m, int *ref, mvg_real *cref)
{
    mvg_recon_calib_figures *f = &cal[m];
    f->chi2_ref = -1;
    f->chi2 = f->chi2_limit = 0;
    if (!f->tried || f->status != MVG_OK) {
        f->verdict = f->tried ? MVG_RECON_CAND_FAILED : MVG_RECON_CAND_NOT_TRIED;
        return;
    }
    /* a K already implausible where the bundle is (converged or not) is
     * not an answer; a plausible one counts only at a converged bundle */
    if (f->implausible) {
        f->verdict = MVG_RECON_CAND_IMPLAUSIBLE;
        if (f->implausible == MVG_RECON_IMPL_SINGULAR && f->ba_status == MVG_OK &&
            (*ref == -1 || *ref <= -2)) {
            if (*ref == -1) {               /* the first witness */
                *ref = -2 - m;
                *cref = f->cost;
                f->chi2_ref = m;
            } else {                        /* a later one: against the first */
                judge_chi2(f, cal, -2 - *ref, *cref);
                if (f->cost < *cref) *cref = f->cost;
            }
        }
        return;
    }
    if (f->ba_status != MVG_OK) {
        f->verdict = MVG_RECON_CAND_NOT_CONVERGED;
        return;
    }
    if (*ref == -1 || *ref == m) {
        *ref = m;
        *cref = f->cost;
        f->chi2_ref = m;
        f->verdict = MVG_RECON_CAND_REFERENCE;
        return;
    }
    {
        int pass;
        judge_chi2(f, cal, *ref <= -2 ? -2 - *ref : *ref, *cref);  /* the witness, or the reference */
        pass = f->chi2 <= f->chi2_limit;
        if (*ref <= -2) {                         /* against a witness */
            if (pass) {
                *ref = m;
                if (f->cost < *cref) *cref = f->cost;
            }
            f->verdict = pass ? MVG_RECON_CAND_REFERENCE : MVG_RECON_CAND_REJECTED_CHI2;
            return;
        }
        f->verdict = pass ? MVG_RECON_CAND_ACCEPTED : MVG_RECON_CAND_REJECTED_CHI2;
        if (pass && f->cost < *cref) *cref = f->cost;
    }
}

/* 1 when model f is a witness (mvg__recon_calib_judge) within the chi^2
 * limit of the witnesses' lowest cost: the answer when no model is
 * accepted (recon.h) */
int mvg__recon_calib_witness_ok(const mvg_recon_calib_figures *f)
{
    return f->verdict == MVG_RECON_CAND_IMPLAUSIBLE && f->implausible == MVG_RECON_IMPL_SINGULAR &&
           f->ba_status == MVG_OK && f->chi2_ref >= 0 && f->chi2 <= f->chi2_limit;
}

const char *mvg_recon_calib_verdict_text(int verdict)
{
    static const char *const t[8] = {
        "not tried", "reference: the richest model converged to a plausible K",
        "accepted: its cost increase over the reference is within chi^2_0.99",
        "rejected: its cost increase over the reference exceeds chi^2_0.99",
        "implausible K", "its bundle stopped at the iteration limit", "its run failed", "forced"};
    return verdict >= 0 && verdict < 8 ? t[verdict] : "unknown";
}

const char *mvg_recon_calib_implausible_text(int bits)
{
    if (!bits) return "plausible";
    if (bits & MVG_RECON_IMPL_NONFINITE) return "K not finite or a focal length <= 0";
    if (bits & MVG_RECON_IMPL_ASPECT) return "aspect k_u/k_v outside [1/2, 2]";
    if (bits & MVG_RECON_IMPL_FIELD) return "field of view above 150 degrees";
    if (bits & MVG_RECON_IMPL_SKEW) return "pixel axes less than 60 degrees apart (|s| > k_u/sqrt 3)";
    if (bits & MVG_RECON_IMPL_PP) return "principal point more than 1.5 frame sizes off the frame's centre";
    if (bits & MVG_RECON_IMPL_SINGULAR) return "K covariance singular: a K direction unconstrained";
    return "unknown";
}

static const char *const sel_pairs[5][5] = {
    {"k_u alone is weakly determined", "k_u and the skew s trade off", "k_u and p_u trade off",
     "k_u and k_v trade off (the scale of K)", "k_u and p_v trade off"},
    {"", "the skew s alone is weakly determined", "the skew s and p_u trade off",
     "the skew s and k_v trade off", "the skew s and p_v trade off"},
    {"", "", "p_u alone is weakly determined", "p_u and k_v trade off", "p_u and p_v trade off"},
    {"", "", "", "k_v alone is weakly determined", "p_v and k_v trade off"},
    {"", "", "", "", "p_v alone is weakly determined"},
};

const char *mvg_recon_k_weak_text(const mvg_real dir[5])
{
    int k, a = -1, b = -1;
    if (!dir) return "none";
    for (k = 0; k < 5; k++) {
        mvg_real v = MVG_M(fabs)(dir[k]);
        if (!(v > 0)) continue;
        if (a < 0 || v > MVG_M(fabs)(dir[a])) {
            b = a;
            a = k;
        } else if (b < 0 || v > MVG_M(fabs)(dir[b])) {
            b = k;
        }
    }
    if (a < 0) return "none";
    /* a second component under 0.3 (the k_weak rule): one entry alone */
    if (b < 0 || MVG_M(fabs)(dir[b]) < MVG_R(0.3)) return sel_pairs[a][a];
    return a < b ? sel_pairs[a][b] : sel_pairs[b][a];
}

const char *mvg_recon_calib_model_name(int flags)
{
    /* [held principal-point coordinates: none, p_u, p_v, both][flags & 3] */
    static const char *const names[4][4] = {
        {"full", "zero-skew", "square-pixels", "zero-skew+square-pixels"},
        {"fixed-pu", "zero-skew+fixed-pu", "square-pixels+fixed-pu",
         "zero-skew+square-pixels+fixed-pu"},
        {"fixed-pv", "zero-skew+fixed-pv", "square-pixels+fixed-pv",
         "zero-skew+square-pixels+fixed-pv"},
        {"fixed-pp", "zero-skew+fixed-pp", "square-pixels+fixed-pp",
         "zero-skew+square-pixels+fixed-pp"}};
    if (flags & ~(MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS | MVG_RECON_FIXED_PP))
        return "unknown";
    return names[!!(flags & MVG_RECON_FIXED_PU) + 2 * !!(flags & MVG_RECON_FIXED_PV)][flags & 3];
}

/* src/recon/recon_select.c - the calibration model's figures and words:
 * which K entries a final bundle determines (its K covariance), the
 * chi-square limits of the nested-model test and the names the report and
 * model.json use (the rule itself: include/mvg/recon.h, "the calibration
 * model chosen"; the ladder runs in recon_pipeline.c, pl_select). */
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
           2 * !!(flags & MVG_RECON_FIXED_PP);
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
    f->determined = eb->ba_status == MVG_OK && (eb->cov_ok || !cov_wanted);
    if (eb->cov_ok && (f->k_rel_sd_max > MVG_R(0.05) || f->k_corr_min_eig < MVG_R(1e-3)))
        f->determined = 0;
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
    static const char *const names[8] = {
        "full", "zero-skew", "square-pixels", "zero-skew+square-pixels", "fixed-pp",
        "zero-skew+fixed-pp", "square-pixels+fixed-pp", "zero-skew+square-pixels+fixed-pp"};
    if (flags < 0 || flags > 7) return "unknown";
    return names[flags];
}

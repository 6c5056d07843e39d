/* tests/support/digest.c - reproducibility digest (see digest.h). */
#include "digest.h"
#include <string.h>

#ifdef MVG_REAL_FLOAT
#define DG_BYTES 4
#define DG_MANT 23
#define DG_EMAX 255
#define DG_BIAS 127
#define DG_QNAN 0x7fc00000u
#else
#define DG_BYTES 8
#define DG_MANT 52
#define DG_EMAX 2047
#define DG_BIAS 1023
#define DG_QNAN 0x7ff8000000000000u
#endif

uint64_t dg_fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= b[i];
        h *= (uint64_t)DG_FNV_PRIME;
    }
    return h;
}

uint64_t dg_real_bits(mvg_real x)
{
#ifdef MVG_REAL_FLOAT
    uint32_t b;
#else
    uint64_t b;
#endif
    memcpy(&b, &x, sizeof b);
    if (x != x) return (uint64_t)DG_QNAN;
    return (uint64_t)b;
}

/* v's low `bytes` bytes, least significant first */
static void dg_feed(dg_state *d, uint64_t v, int bytes)
{
    unsigned char b[8];
    int i;
    for (i = 0; i < bytes; i++) b[i] = (unsigned char)(v >> (8 * i));
    d->h = dg_fnv1a(d->h, b, (size_t)bytes);
}

void dg_hex64(uint64_t v, char out[17])
{
    static const char hx[] = "0123456789abcdef";
    int i;
    for (i = 0; i < 16; i++) out[i] = hx[(v >> (60 - 4 * i)) & 15u];
    out[16] = 0;
}

static size_t dg_put_int(char *out, long v)
{
    char tmp[24];
    size_t n = 0, k = 0;
    unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
    do { tmp[n++] = (char)('0' + (int)(u % 10u)); u /= 10u; } while (u);
    if (v < 0) out[k++] = '-';
    while (n) out[k++] = tmp[--n];
    out[k] = 0;
    return k;
}

size_t dg_format_real(mvg_real x, char *out)
{
    static const char hx[] = "0123456789abcdef";
    uint64_t b = dg_real_bits(x);
    int neg = (int)(b >> (DG_BYTES * 8 - 1)) & 1;
    int be = (int)((b >> DG_MANT) & (uint64_t)DG_EMAX);
    /* the fraction left-aligned to whole hex digits (23 bits -> 24) */
    const int digits = (DG_MANT + 3) / 4;
    uint64_t frac = (b & (((uint64_t)1 << DG_MANT) - 1u)) << (4 * digits - DG_MANT);
    size_t k = 0;
    int e, nd, i;
    if (b == (uint64_t)DG_QNAN) { memcpy(out, "nan", 4); return 3; }
    if (neg) out[k++] = '-';
    if (be == DG_EMAX) { memcpy(out + k, "inf", 4); return k + 3; }
    out[k++] = '0';
    out[k++] = 'x';
    out[k++] = be == 0 ? '0' : '1';
    e = be == 0 ? (frac ? 1 - DG_BIAS : 0) : be - DG_BIAS;
    nd = digits;
    while (nd > 0 && ((frac >> (4 * (digits - nd))) & 15u) == 0) nd--;
    if (nd > 0) {
        out[k++] = '.';
        for (i = 0; i < nd; i++) out[k++] = hx[(frac >> (4 * (digits - 1 - i))) & 15u];
    }
    out[k++] = 'p';
    if (e >= 0) out[k++] = '+';
    k += dg_put_int(out + k, e);
    return k;
}

void dg_init(dg_state *d, const char *scene, dg_line_fn line, void *user)
{
    d->h = (uint64_t)DG_FNV_OFFSET;
    d->scene = scene;
    d->line = line;
    d->user = user;
    d->len = 0;
    d->buf[0] = 0;
    d->truncated = 0;
}

static void dg_add(dg_state *d, const char *s, size_t n)
{
    if (d->len + n + 1 > DG_LINE_MAX - 12) { d->truncated = 1; return; }
    memcpy(d->buf + d->len, s, n);
    d->len += n;
    d->buf[d->len] = 0;
}

static void dg_start(dg_state *d, const char *name, int index)
{
    char num[24];
    if (!d->line) return;
    d->len = 0;
    d->truncated = 0;
    dg_add(d, d->scene, strlen(d->scene));
    dg_add(d, " ", 1);
    dg_add(d, name, strlen(name));
    if (index >= 0) {
        dg_add(d, "[", 1);
        dg_add(d, num, dg_put_int(num, index));
        dg_add(d, "]", 1);
    }
}

static void dg_finish(dg_state *d)
{
    if (!d->line) return;
    if (d->truncated) {           /* cannot go unnoticed: part of the line */
        memcpy(d->buf + d->len, " TRUNCATED", 11);
        d->len += 10;
    }
    d->line(d->user, d->buf);
}

void dg_reals(dg_state *d, const char *name, int index, const mvg_real *x, int n)
{
    char v[40];
    int i;
    dg_start(d, name, index);
    for (i = 0; i < n; i++) {
        dg_feed(d, dg_real_bits(x[i]), DG_BYTES);
        if (d->line) {
            v[0] = ' ';
            dg_add(d, v, 1 + dg_format_real(x[i], v + 1));
        }
    }
    dg_finish(d);
}

void dg_ints(dg_state *d, const char *name, int index, const int *x, int n)
{
    char v[24];
    int i;
    dg_start(d, name, index);
    for (i = 0; i < n; i++) {
        dg_feed(d, (uint64_t)(uint32_t)(int32_t)x[i], 4);
        if (d->line) {
            v[0] = ' ';
            dg_add(d, v, 1 + dg_put_int(v + 1, x[i]));
        }
    }
    dg_finish(d);
}

void dg_uint(dg_state *d, const char *name, unsigned x)
{
    char v[24];
    dg_start(d, name, -1);
    dg_feed(d, (uint64_t)(uint32_t)x, 4);
    if (d->line) {
        v[0] = ' ';
        dg_add(d, v, 1 + dg_put_int(v + 1, (long)(uint32_t)x));
    }
    dg_finish(d);
}

void dg_flags(dg_state *d, const char *name, const unsigned char *f, int n)
{
    char v[2] = {' ', 0};
    int i;
    dg_start(d, name, -1);
    for (i = 0; i < n; i++) {
        dg_feed(d, f[i], 1);
        if (d->line) {
            if (i % 64 == 0) dg_add(d, " ", 1);
            v[0] = f[i] < 10 ? (char)('0' + f[i]) : '?';
            dg_add(d, v, 1);
        }
    }
    dg_finish(d);
}

void dg_status(dg_state *d, const char *name, mvg_status s)
{
    char v[24];
    const char *nm = mvg_status_name(s);
    dg_start(d, name, -1);
    dg_feed(d, (uint64_t)(uint32_t)(int32_t)s, 4);
    if (d->line) {
        dg_add(d, " ", 1);
        dg_add(d, nm, strlen(nm));
        v[0] = ' ';
        dg_add(d, v, 1 + dg_put_int(v + 1, (long)s));
    }
    dg_finish(d);
}

void dg_note(dg_state *d, const char *text)
{
    dg_start(d, text, -1);
    dg_finish(d);
}

/* shorthands for the report's fields */
#define DG_I(name, v) do { int v_ = (v); dg_ints(d, name, -1, &v_, 1); } while (0)
#define DG_R(name, v) do { mvg_real v_ = (v); dg_reals(d, name, -1, &v_, 1); } while (0)

uint64_t dg_reconstruction(dg_state *d, mvg_status st, const mvg_reconstruct_result *res,
                           const mvg_reconstruct_report *rep, int n_views, int n_points,
                           int n_obs)
{
    const mvg_recon_projective_report *pj = &rep->proj;
    const mvg_recon_cheiral_report *ch = &rep->cheiral;
    const mvg_recon_search_report *se = &rep->search;
    const mvg_recon_ebundle_report *eb = &rep->ebundle;
    const mvg_tracks_info *ti = &rep->tracks;
    int i, tinfo[9];

    dg_status(d, "status", st);
    /* the result */
    dg_reals(d, "K", -1, res->K, 9);
    dg_reals(d, "K_sd", -1, res->K_sd, 5);
    DG_R("rms", res->rms);
    DG_I("ref_view", res->ref_view);
    for (i = 0; i < n_views; i++) {
        dg_reals(d, "R", i, res->R + 9 * (size_t)i, 9);
        dg_reals(d, "t", i, res->t + 3 * (size_t)i, 3);
        if (res->C) dg_reals(d, "C", i, res->C + 3 * (size_t)i, 3);
        if (res->view_rms) dg_reals(d, "view_rms", i, res->view_rms + i, 1);
    }
    if (res->view_ok) dg_flags(d, "view_ok", res->view_ok, n_views);
    if (res->point_ok) dg_flags(d, "point_ok", res->point_ok, n_points);
    for (i = 0; i < n_points; i++) dg_reals(d, "X", i, res->X + 3 * (size_t)i, 3);
    /* the robust verdicts */
    if (res->obs_inlier) dg_flags(d, "obs_inlier", res->obs_inlier, n_obs);
    if (res->view_inliers) dg_ints(d, "view_inliers", -1, res->view_inliers, n_views);
    DG_I("n_outliers", res->n_outliers);
    DG_R("noise_px", res->noise_px);
    DG_R("threshold_px", res->threshold_px);

    /* the report, in declaration order */
    DG_I("rep.stage", rep->stage);
    dg_uint(d, "rep.warnings", rep->warnings);
    tinfo[0] = ti->bad_obs; tinfo[1] = ti->bad_reason; tinfo[2] = ti->dup_obs;
    tinfo[3] = ti->min_view_obs; tinfo[4] = ti->min_view; tinfo[5] = ti->n_empty_views;
    tinfo[6] = ti->n_short_tracks; tinfo[7] = ti->n_usable_tracks; tinfo[8] = ti->max_track_len;
    dg_ints(d, "rep.tracks", -1, tinfo, 9);
    DG_I("rep.short_view", rep->short_view);
    dg_ints(d, "rep.identical", -1, rep->identical, 2);

    dg_ints(d, "rep.proj.pair", -1, pj->pair, 2);
    DG_I("rep.proj.pair_shared", pj->pair_shared);
    DG_I("rep.proj.n_views_ok", pj->n_views_ok);
    DG_I("rep.proj.n_points_ok", pj->n_points_ok);
    DG_I("rep.proj.n_obs_used", pj->n_obs_used);
    DG_I("rep.proj.first_failed_view", pj->first_failed_view);
    DG_R("rep.proj.rms_before", pj->rms_before);
    DG_R("rep.proj.rms_after", pj->rms_after);
    DG_I("rep.proj.ba_iterations", pj->ba_iterations);
    dg_status(d, "rep.proj.ba_status", pj->ba_status);
    DG_I("rep.proj.n_outliers", pj->n_outliers);
    DG_R("rep.proj.noise_px", pj->noise_px);
    DG_R("rep.proj.threshold_px", pj->threshold_px);
    DG_I("rep.proj.pair_inliers", pj->pair_inliers);
    DG_I("rep.proj.n_views_few_inliers", pj->n_views_few_inliers);
    DG_I("rep.proj.few_inlier_view", pj->few_inlier_view);
    dg_uint(d, "rep.proj.degeneracy", pj->degeneracy);
    dg_reals(d, "rep.proj.pair_gric", -1, pj->pair_gric, 2);
    DG_I("rep.proj.n_restarts", pj->n_restarts);

    dg_ints(d, "rep.cheiral.feasible", -1, ch->feasible, 2);
    dg_reals(d, "rep.cheiral.margin", -1, ch->margin, 2);
    dg_reals(d, "rep.cheiral.v", 0, ch->v[0], 3);
    dg_reals(d, "rep.cheiral.v", 1, ch->v[1], 3);
    dg_ints(d, "rep.cheiral.lp_iterations", -1, ch->lp_iterations, 2);
    DG_I("rep.cheiral.chosen", ch->chosen);
    DG_I("rep.cheiral.n_sign_conflicts", ch->n_sign_conflicts);
    DG_I("rep.cheiral.n_conflict_points", ch->n_conflict_points);
    DG_I("rep.cheiral.n_rows", ch->n_rows);

    DG_I("rep.search.tried", se->tried);
    DG_I("rep.search.positive_definite", se->positive_definite);
    DG_I("rep.search.refined", se->refined);
    DG_I("rep.search.fallback", se->fallback);
    DG_I("rep.search.swept", se->swept);
    DG_I("rep.search.best", se->best);
    DG_R("rep.search.best_cost", se->best_cost);
    DG_R("rep.search.lp_cost", se->lp_cost);
    DG_I("rep.search.n_kept", se->n_kept);
    DG_I("rep.search.modulus_roots", se->modulus_roots);
    DG_I("rep.search.modulus_region", se->modulus_region);
    DG_I("rep.search.modulus_refined", se->modulus_refined);
    DG_I("rep.search.modulus_lost", se->modulus_lost);
    for (i = 0; i < MVG_RECON_SEARCH_KEEP; i++) {
        dg_reals(d, "rep.search.kept_K", i, se->kept_K[i], 9);
        dg_reals(d, "rep.search.kept_v", i, se->kept_v[i], 3);
        dg_reals(d, "rep.search.kept_cost", i, &se->kept_cost[i], 1);
    }
    DG_I("rep.search_sign", rep->search_sign);
    DG_I("rep.n_final_tried", rep->n_final_tried);

    DG_R("rep.ebundle.rms_before", eb->rms_before);
    DG_R("rep.ebundle.rms_after", eb->rms_after);
    DG_I("rep.ebundle.iterations", eb->iterations);
    dg_status(d, "rep.ebundle.ba_status", eb->ba_status);
    DG_I("rep.ebundle.n_obs_used", eb->n_obs_used);
    DG_I("rep.ebundle.scale_view", eb->scale_view);
    DG_I("rep.ebundle.cov_ok", eb->cov_ok);
    DG_R("rep.ebundle.sigma", eb->sigma);
    dg_reals(d, "rep.ebundle.k_sd", -1, eb->k_sd, 5);
    DG_R("rep.ebundle.k_corr_min_eig", eb->k_corr_min_eig);
    dg_reals(d, "rep.ebundle.k_weak_dir", -1, eb->k_weak_dir, 5);

    DG_R("rep.p2e_cost", rep->p2e_cost);
    DG_R("rep.rms_stage5", rep->rms_stage5);
    DG_R("rep.rms_stage6", rep->rms_stage6);
    DG_R("rep.kinf_null_ratio", rep->kinf_null_ratio);
    dg_reals(d, "rep.common_axis", -1, rep->common_axis, 3);
    DG_R("rep.axis_spread_deg", rep->axis_spread_deg);
    dg_uint(d, "rep.k_weak", rep->k_weak);
    DG_I("rep.n_outliers", rep->n_outliers);
    DG_I("rep.n_readmitted", rep->n_readmitted);
    DG_R("rep.noise_px", rep->noise_px);
    DG_R("rep.threshold_px", rep->threshold_px);
    DG_R("rep.centre_line_ratio", rep->centre_line_ratio);
    DG_I("rep.outliers_as_missing", rep->outliers_as_missing);
    DG_I("rep.calib_model", rep->calib_model);
    DG_I("rep.calib_index", rep->calib_index);
    DG_I("rep.calib_reason", rep->calib_reason);
    dg_reals(d, "rep.calib_pp", -1, rep->calib_pp, 2);
    DG_I("rep.calib_pp_source", rep->calib_pp_source);
    for (i = 0; i < MVG_RECON_CALIB_MODELS; i++) {
        const mvg_recon_calib_figures *f = &rep->calib[i];
        int iv[10];
        mvg_real rv[11];
        iv[0] = f->flags;
        iv[1] = f->tried;
        iv[2] = f->n_fixed;
        iv[3] = f->n_obs;
        iv[4] = f->determined;
        iv[5] = (int)f->status;
        iv[6] = (int)f->ba_status;
        iv[7] = f->verdict;
        iv[8] = f->chi2_ref;
        iv[9] = f->implausible;
        dg_ints(d, "rep.calib.ints", i, iv, 10);
        rv[0] = f->cost;
        rv[1] = f->rms;
        rv[2] = f->sigma;
        rv[3] = f->chi2;
        rv[4] = f->chi2_limit;
        rv[5] = f->k_rel_sd_max;
        rv[6] = f->k_corr_min_eig;
        rv[7] = f->aspect;
        rv[8] = f->skew_ratio;
        rv[9] = f->field_deg;
        rv[10] = f->pp_offset;
        dg_reals(d, "rep.calib.reals", i, rv, 11);
        dg_reals(d, "rep.calib.k_weak_dir", i, f->k_weak_dir, 5);
        dg_reals(d, "rep.calib.K", i, f->K, 9);
        dg_reals(d, "rep.calib.k_sd", i, f->k_sd, 5);
    }
    DG_I("rep.ambiguous", rep->ambiguous);
    DG_R("rep.best_cost", rep->best_cost);
    DG_I("rep.n_alt", rep->n_alt);
    for (i = 0; i < MVG_RECON_ALT_MAX; i++) {
        dg_reals(d, "rep.alt_K", i, rep->alt_K[i], 9);
        dg_reals(d, "rep.alt_cost", i, &rep->alt_cost[i], 1);
        dg_reals(d, "rep.alt_rms", i, &rep->alt_rms[i], 1);
        dg_ints(d, "rep.alt_behind", i, &rep->alt_behind[i], 1);
        dg_ints(d, "rep.alt_implausible", i, &rep->alt_implausible[i], 1);
    }
    DG_I("rep.calib_no_selection", rep->calib_no_selection);
    return d->h;
}

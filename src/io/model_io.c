/* src/io/model_io.c - model files: JSON (read/write), PLY, COLMAP text, SVG. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "mvg/model_io.h"
#include "mvg/recon.h"
#include "json_priv.h"

#define MERR(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); } while (0)

static void num(FILE *f, mvg_real x)
{
    if (isfinite(x)) fprintf(f, "%.17g", (double)x);
    else fputs("null", f);
}

static void num_d(FILE *f, double x)
{
    if (isfinite(x)) fprintf(f, "%.17g", x);
    else fputs("null", f);
}

static void jstr(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c == '\n') fputs("\\n", f);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

static mvg_status check_model(const mvg_model *m)
{
    if (!m || m->n_views < 0 || m->n_points < 0 || m->n_warnings < 0) return MVG_EINVAL;
    if (m->n_views && (!m->R || !m->t)) return MVG_EINVAL;
    if (m->n_points && (!m->X || !m->track)) return MVG_EINVAL;
    if (m->n_warnings && !m->warnings) return MVG_EINVAL;
    if (m->has_inliers && (m->n_outliers < 0 || (m->n_outliers && !m->outliers)))
        return MVG_EINVAL;
    return MVG_OK;
}

/* 0 when the robust verdicts leave point i with fewer than two inlier
 * observations: the PLY, SVG and COLMAP writers leave it out */
static int point_exported(const mvg_model *m, int i)
{
    return !m->has_inliers || !m->point_inliers || m->point_inliers[i] < 0 || m->point_inliers[i] >= 2;
}

static void view_name(const mvg_model *m, int i, char *buf, size_t len)
{
    if (m->view_names && m->view_names[i]) snprintf(buf, len, "%s", m->view_names[i]);
    else snprintf(buf, len, "view%03d", i);
}

static FILE *open_out(const char *path, char *err, size_t errlen)
{
    FILE *f = strcmp(path, "-") == 0 ? stdout : fopen(path, "w");
    if (!f) MERR("%s: cannot open for writing", path);
    return f;
}

static mvg_status close_out(FILE *f, const char *path, char *err, size_t errlen)
{
    int bad = ferror(f);
    if (f == stdout) bad |= fflush(f);
    else bad |= fclose(f);
    if (bad) { MERR("%s: write error", path); return MVG_EIO; }
    return MVG_OK;
}

/* The calibration model's block (mvg/recon.h, "the calibration model
 * chosen"): "calibration_model" (its name), then "calibration" with the
 * free K entries, why it was chosen, the principal point held (if any)
 * and every ladder model's criterion figures. */
static void write_calib_block(FILE *f, const mvg_reconstruct_report *r)
{
    static const char *const why[6] = {
        "forced by the options", "the richest plausible model whose K the data determine",
        "K weakly determined, but a further model's cost increase over the reference exceeds chi^2_0.99",
        "the last accepted model of the ladder (K still weakly determined)",
        "K weakly determined, and the next model's run failed",
        "no model of the ladder converged to a plausible K: the last one with a result"};
    static const char *const src[4] = {"none", "given", "image centre",
                                       "centre of the observations' bounding box"};
    static const char *const kn[5] = {"k_u", "skew", "p_u", "k_v", "p_v"};
    int i, k, nf = 0, fl = r->calib_model;
    fputs(",\n  \"calibration_model\": ", f);
    jstr(f, mvg_recon_calib_model_name(fl));
    fputs(",\n  \"calibration\": {\"free\": [", f);
    for (k = 0; k < 5; k++) {
        int fixed = (k == 1 && (fl & MVG_RECON_ZERO_SKEW)) ||
                    (k == 0 && (fl & MVG_RECON_SQUARE_PIXELS)) ||
                    (k == 2 && (fl & MVG_RECON_FIXED_PU)) || (k == 4 && (fl & MVG_RECON_FIXED_PV));
        if (fixed) continue;
        fputs(nf++ ? ", " : "", f);
        jstr(f, kn[k]);
    }
    fputs("], \"reason\": ", f);
    if (r->calib_no_selection)   /* the factorization route: no selection, no figures */
        jstr(f, "no selection: the factorization route estimates the K its options give "
                "(the full K unless constrained)");
    else
        jstr(f, r->calib_reason >= 0 && r->calib_reason < 6 ? why[r->calib_reason] : "unknown");
    fputs(", \"principal_point_held\": ", f);
    if (fl & MVG_RECON_FIXED_PP) {
        /* the coordinates held, null for one the model leaves free */
        fputc('[', f);
        if (fl & MVG_RECON_FIXED_PU) num(f, r->calib_pp[0]);
        else fputs("null", f);
        fputs(", ", f);
        if (fl & MVG_RECON_FIXED_PV) num(f, r->calib_pp[1]);
        else fputs("null", f);
        fputc(']', f);
    } else {
        fputs("null", f);
    }
    fputs(", \"principal_point_source\": ", f);
    jstr(f, r->calib_pp_source >= 0 && r->calib_pp_source < 4 ? src[r->calib_pp_source] : "unknown");
    fputs(",\n    \"candidates\": [", f);
    for (i = 0, nf = 0; i < MVG_RECON_CALIB_MODELS; i++) {
        const mvg_recon_calib_figures *c = &r->calib[i];
        if (!c->tried) continue;
        fputs(nf++ ? ",\n      {\"model\": " : "\n      {\"model\": ", f);
        jstr(f, mvg_recon_calib_model_name(c->flags));
        fputs(", \"status\": ", f);
        jstr(f, mvg_status_name(c->status));
        fputs(", \"bundle_status\": ", f);
        jstr(f, mvg_status_name(c->ba_status));
        fprintf(f, ", \"n_fixed\": %d, \"n_obs\": %d, \"cost_px2\": ", c->n_fixed, c->n_obs);
        num(f, c->cost);
        fputs(", \"rms_px\": ", f); num(f, c->rms);
        fputs(", \"sigma_px\": ", f); num(f, c->sigma);
        fputs(", \"chi2\": ", f); num(f, c->chi2);
        fputs(", \"chi2_limit\": ", f); num(f, c->chi2_limit);
        fputs(", \"max_rel_sd\": ", f); num(f, c->k_rel_sd_max);
        fputs(", \"min_corr_eig\": ", f); num(f, c->k_corr_min_eig);
        fputs(", \"verdict\": ", f);
        jstr(f, mvg_recon_calib_verdict_text(c->verdict));
        fputs(", \"plausible\": ", f);
        jstr(f, mvg_recon_calib_implausible_text(c->implausible));
        fputs(", \"aspect\": ", f); num(f, c->aspect);
        fputs(", \"skew_over_k_u\": ", f); num(f, c->skew_ratio);
        fputs(", \"field_deg\": ", f); num(f, c->field_deg);
        fputs(", \"pp_offset_frames\": ", f); num(f, c->pp_offset);
        fprintf(f, ", \"chi2_against\": %s%s%s", c->chi2_ref >= 0 ? "\"" : "",
                c->chi2_ref >= 0 ? mvg_recon_calib_model_name(r->calib[c->chi2_ref].flags) : "null",
                c->chi2_ref >= 0 ? "\"" : "");
        fprintf(f, ", \"determined\": %s, \"weak\": ", c->determined ? "true" : "false");
        jstr(f, c->determined ? "none" : mvg_recon_k_weak_text(c->k_weak_dir));
        fputs(", \"K\": [", f);
        for (k = 0; k < 9; k++) { if (k) fputs(", ", f); num(f, c->K[k]); }
        fputs("], \"K_std\": {", f);
        for (k = 0; k < 5; k++) {
            fprintf(f, "%s\"%s\": ", k ? ", " : "", kn[k]);
            num(f, c->k_sd[k]);
        }
        fputs("}}", f);
    }
    /* the ambiguity (recon.h: alternatives differ from the answer's K by
     * more than 1% of k_v); the factorization route has none */
    fprintf(f, "],\n    \"ambiguous\": %s, \"best_cost_px2\": ", r->ambiguous ? "true" : "false");
    if (r->calib_no_selection) fputs("null", f);
    else num(f, r->best_cost);
    fputs(", \"alternatives\": [", f);
    for (i = 0; i < r->n_alt && i < MVG_RECON_ALT_MAX; i++) {
        fputs(i ? ",\n      {\"K\": [" : "\n      {\"K\": [", f);
        for (k = 0; k < 9; k++) { if (k) fputs(", ", f); num(f, r->alt_K[i][k]); }
        fputs("], \"cost_px2\": ", f); num(f, r->alt_cost[i]);
        fputs(", \"rms_px\": ", f); num(f, r->alt_rms[i]);
        fprintf(f, ", \"behind\": %d, \"plausible\": ", r->alt_behind[i]);
        /* the ladder's rule (recon.h): an implausible one is listed, and
         * does not make the calibration ambiguous */
        jstr(f, mvg_recon_calib_implausible_text(r->alt_implausible[i]));
        fputc('}', f);
    }
    fputs("]}", f);
}

mvg_status mvg_model_write_json(const char *path, const mvg_model *m, char *err, size_t errlen)
{
    FILE *f;
    int i, j;
    char nm[80];
    if (!path || check_model(m) != MVG_OK) { MERR("invalid model"); return MVG_EINVAL; }
    f = open_out(path, err, errlen);
    if (!f) return MVG_EIO;
    fputs("{\n  \"format\": \"mvg-model 1\",\n  \"status\": ", f);
    jstr(f, m->status);
    fputs(",\n  \"message\": ", f);
    jstr(f, m->message);
    fputs(",\n  \"K\": [", f);
    for (i = 0; i < 3; i++) {
        fputs(i ? ", [" : "[", f);
        for (j = 0; j < 3; j++) { if (j) fputs(", ", f); num(f, m->K[3 * i + j]); }
        fputc(']', f);
    }
    fputs("],\n  \"K_std\": ", f);
    if (m->has_K_std) {
        static const char *const names[5] = {"k_u", "skew", "p_u", "k_v", "p_v"};
        fputc('{', f);
        for (i = 0; i < 5; i++) {
            fprintf(f, "%s\"%s\": ", i ? ", " : "", names[i]);
            num(f, m->K_std[i]);
        }
        fputc('}', f);
    } else {
        fputs("null", f);
    }
    fputs(",\n  \"rms_px\": ", f);
    num(f, m->rms_px);
    fputs(",\n  \"warnings\": [", f);
    for (i = 0; i < m->n_warnings; i++) {
        if (i) fputs(", ", f);
        jstr(f, m->warnings[i]);
    }
    fputc(']', f);
    if (m->calib) write_calib_block(f, m->calib);
    if (m->has_inliers) {
        fputs(",\n  \"noise_px\": ", f);
        num(f, m->noise_px);
        fputs(", \"threshold_px\": ", f);
        num(f, m->threshold_px);
        fprintf(f, ", \"n_outliers\": %d", m->n_outliers);
    }
    if (isfinite(m->total_seconds)) {
        fprintf(f, ",\n  \"time_s\": %.6f, \"stage_times\": [", m->total_seconds);
        for (i = 0; i < m->n_stage_times && i < MVG_MODEL_MAX_STAGES; i++) {
            fprintf(f, "%s{\"stage\": %d, \"name\": ", i ? ", " : "", m->stage_id[i]);
            jstr(f, m->stage_label[i]);
            fprintf(f, ", \"seconds\": %.6f}", m->stage_seconds[i]);
        }
        fputc(']', f);
    }
    if (m->has_colmap) {
        fprintf(f, ",\n  \"colmap\": {\"model\": \"PINHOLE\", \"width\": %d, \"height\": %d, \"size_from\": ",
                m->image_size[0], m->image_size[1]);
        jstr(f, m->image_size_from[0] ? m->image_size_from : "observations");
        fputs(", \"skew_dropped_px\": ", f);
        num_d(f, m->colmap_skew_px);
        fputs(", \"rms_px\": ", f);
        num_d(f, m->colmap_rms_px);
        fputs(", \"rms_with_skew_px\": ", f);
        num_d(f, m->colmap_rms_skew_px);
        fputs(", \"mean_error_px\": ", f);
        num_d(f, m->colmap_mean_px);
        fputc('}', f);
    }
    fputs(",\n  \"views\": [", f);
    for (i = 0; i < m->n_views; i++) {
        const mvg_real *R = m->R + 9 * i, *t = m->t + 3 * i;
        view_name(m, i, nm, sizeof nm);
        fputs(i ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        jstr(f, nm);
        fputs(", \"R\": [", f);
        for (j = 0; j < 3; j++) {
            fputs(j ? ", [" : "[", f);
            num(f, R[3 * j]); fputs(", ", f); num(f, R[3 * j + 1]); fputs(", ", f); num(f, R[3 * j + 2]);
            fputc(']', f);
        }
        fputs("], \"t\": [", f);
        num(f, t[0]); fputs(", ", f); num(f, t[1]); fputs(", ", f); num(f, t[2]);
        fputs("], \"rms_px\": ", f);
        num(f, m->view_rms ? m->view_rms[i] : (mvg_real)NAN);
        fprintf(f, ", \"ok\": %s", (!m->view_ok || m->view_ok[i]) ? "true" : "false");
        if (m->has_inliers && m->view_inliers && m->view_inliers[i] >= 0)
            fprintf(f, ", \"inliers\": %d", m->view_inliers[i]);
        fputc('}', f);
    }
    fputs(m->n_views ? "\n  ],\n  \"points\": [" : "],\n  \"points\": [", f);
    for (i = 0; i < m->n_points; i++) {
        const mvg_real *X = m->X + 3 * i;
        fputs(i ? ",\n    {\"X\": [" : "\n    {\"X\": [", f);
        num(f, X[0]); fputs(", ", f); num(f, X[1]); fputs(", ", f); num(f, X[2]);
        fprintf(f, "], \"track\": %d", m->track[i]);
        if (m->has_inliers && m->point_inliers && m->point_inliers[i] >= 0)
            fprintf(f, ", \"inliers\": %d", m->point_inliers[i]);
        fputc('}', f);
    }
    fputs(m->n_points ? "\n  ]" : "]", f);
    if (m->has_inliers) {
        /* ten pairs a line */
        fputs(",\n  \"outliers\": [", f);
        for (i = 0; i < m->n_outliers; i++)
            fprintf(f, "%s[%d, %d]", i == 0 ? "" : i % 10 ? ", " : ",\n    ", m->outliers[2 * i],
                    m->outliers[2 * i + 1]);
        fputc(']', f);
    }
    fputs("\n}\n", f);
    return close_out(f, path, err, errlen);
}

/* camera centre C = -R^T t */
static void centre(const mvg_real *R, const mvg_real *t, mvg_real C[3])
{
    int k;
    for (k = 0; k < 3; k++) C[k] = -(R[k] * t[0] + R[3 + k] * t[1] + R[6 + k] * t[2]);
}

mvg_status mvg_model_write_ply(const char *path, const mvg_model *m, char *err, size_t errlen)
{
    FILE *f;
    int i, np = 0;
    if (!path || check_model(m) != MVG_OK) { MERR("invalid model"); return MVG_EINVAL; }
    for (i = 0; i < m->n_points; i++) np += point_exported(m, i);
    f = open_out(path, err, errlen);
    if (!f) return MVG_EIO;
    fprintf(f, "ply\nformat ascii 1.0\ncomment mvg model: %d points (grey), %d camera centres (red)\n",
            np, m->n_views);
    if (np < m->n_points)
        fprintf(f, "comment %d points with fewer than two inlier observations left out\n", m->n_points - np);
    fprintf(f, "element vertex %d\nproperty double x\nproperty double y\nproperty double z\n"
               "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n",
            np + m->n_views);
    for (i = 0; i < m->n_points; i++)
        if (point_exported(m, i)) fprintf(f, "%.17g %.17g %.17g 200 200 200\n", (double)m->X[3 * i], (double)m->X[3 * i + 1],
                (double)m->X[3 * i + 2]);
    for (i = 0; i < m->n_views; i++) {
        mvg_real C[3];
        centre(m->R + 9 * i, m->t + 3 * i, C);
        fprintf(f, "%.17g %.17g %.17g 255 0 0\n", (double)C[0], (double)C[1], (double)C[2]);
    }
    return close_out(f, path, err, errlen);
}

/* rotation matrix -> unit quaternion (w, x, y, z), w >= 0 */
static void quat_from_R(const mvg_real *R, double q[4])
{
    double tr = (double)R[0] + (double)R[4] + (double)R[8], s;
    if (tr > 0) {
        s = sqrt(tr + 1.0) * 2;
        q[0] = 0.25 * s;
        q[1] = ((double)R[7] - (double)R[5]) / s;
        q[2] = ((double)R[2] - (double)R[6]) / s;
        q[3] = ((double)R[3] - (double)R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        s = sqrt(1.0 + (double)R[0] - (double)R[4] - (double)R[8]) * 2;
        q[0] = ((double)R[7] - (double)R[5]) / s;
        q[1] = 0.25 * s;
        q[2] = ((double)R[1] + (double)R[3]) / s;
        q[3] = ((double)R[2] + (double)R[6]) / s;
    } else if (R[4] > R[8]) {
        s = sqrt(1.0 + (double)R[4] - (double)R[0] - (double)R[8]) * 2;
        q[0] = ((double)R[2] - (double)R[6]) / s;
        q[1] = ((double)R[1] + (double)R[3]) / s;
        q[2] = 0.25 * s;
        q[3] = ((double)R[5] + (double)R[7]) / s;
    } else {
        s = sqrt(1.0 + (double)R[8] - (double)R[0] - (double)R[4]) * 2;
        q[0] = ((double)R[3] - (double)R[1]) / s;
        q[1] = ((double)R[2] + (double)R[6]) / s;
        q[2] = ((double)R[5] + (double)R[7]) / s;
        q[3] = 0.25 * s;
    }
    if (q[0] < 0) { q[0] = -q[0]; q[1] = -q[1]; q[2] = -q[2]; q[3] = -q[3]; }
}

/* The observations grouped by key (a stable counting sort): group g's
 * observations are ord[start[g] .. start[g + 1] - 1]. */
static void group_obs(const mvg_tracks *t, int by_view, int n_groups, int *start, int *ord)
{
    int g, k;
    for (g = 0; g <= n_groups; g++) start[g] = 0;
    for (k = 0; k < t->n_obs; k++) start[1 + (by_view ? t->obs[k].view : t->obs[k].track)]++;
    for (g = 0; g < n_groups; g++) start[g + 1] += start[g];
    for (k = 0; k < t->n_obs; k++) ord[start[by_view ? t->obs[k].view : t->obs[k].track]++] = k;
    for (g = n_groups; g > 0; g--) start[g] = start[g - 1];
    start[0] = 0;
}

/* The COLMAP export's plan: track -> model point (p3d, -1: not
 * exported), each observation's index in its image (p2d_idx) and export
 * flag (inl), the observations grouped by track and by view, the image
 * size, and the exported model's errors. */
typedef struct {
    int *p3d, *p2d_idx, *tstart, *tord, *vstart, *vord;
    unsigned char *inl;
    double *perr;         /* [n_tracks] mean error of each exported point */
    int np, width, height;
    double fx, fy, cx, cy, skew, rms, rms_skew, mean;
} cm_plan;

static void cm_release(cm_plan *c)
{
    free(c->p3d);
    free(c->p2d_idx);
    free(c->tstart);
    free(c->tord);
    free(c->vstart);
    free(c->vord);
    free(c->inl);
    free(c->perr);
    memset(c, 0, sizeof *c);
}

/* distance (px) between observation o and the projection of X by view v
 * of the exported PINHOLE camera (no skew) */
static double cm_error(const cm_plan *c, const mvg_model *m, int v, const mvg_real *X, const mvg_obs *o,
                       double skew)
{
    const mvg_real *R = m->R + 9 * v, *tv = m->t + 3 * v;
    double x[3], u, w;
    int k;
    for (k = 0; k < 3; k++)
        x[k] = (double)R[3 * k] * (double)X[0] + (double)R[3 * k + 1] * (double)X[1] +
               (double)R[3 * k + 2] * (double)X[2] + (double)tv[k];
    u = (c->fx * x[0] + skew * x[1]) / x[2] + c->cx - (double)o->x;
    w = c->fy * x[1] / x[2] + c->cy - (double)o->y;
    return sqrt(u * u + w * w);
}

static mvg_status cm_prepare(cm_plan *c, const mvg_model *m, const mvg_tracks *t, char *err, size_t errlen)
{
    int i, j, k, v;
    double w = 1, h = 1, sum2 = 0, sum2s = 0, sum = 0, k8;
    long n2 = 0, nm = 0;
    memset(c, 0, sizeof *c);
    if (!t || check_model(m) != MVG_OK || t->n_views != m->n_views || t->n_obs < 0 ||
        t->n_tracks < 0 || (t->n_obs && !t->obs) || m->image_size[0] < 0 || m->image_size[1] < 0) {
        MERR("invalid model or tracks for the COLMAP writer");
        return MVG_EINVAL;
    }
    c->p3d = (int *)malloc(((size_t)t->n_tracks + 1) * sizeof *c->p3d);
    c->p2d_idx = (int *)malloc(((size_t)t->n_obs + 1) * sizeof *c->p2d_idx);
    c->tstart = (int *)malloc(((size_t)t->n_tracks + 1) * sizeof *c->tstart);
    c->tord = (int *)malloc(((size_t)t->n_obs + 1) * sizeof *c->tord);
    c->vstart = (int *)malloc(((size_t)t->n_views + 1) * sizeof *c->vstart);
    c->vord = (int *)malloc(((size_t)t->n_obs + 1) * sizeof *c->vord);
    c->inl = (unsigned char *)malloc((size_t)t->n_obs + 1);
    c->perr = (double *)malloc(((size_t)t->n_tracks + 1) * sizeof *c->perr);
    if (!c->p3d || !c->p2d_idx || !c->tstart || !c->tord || !c->vstart || !c->vord || !c->inl || !c->perr) {
        cm_release(c);
        MERR("out of memory");
        return MVG_ENOMEM;
    }
    for (i = 0; i < t->n_tracks; i++) c->p3d[i] = -1;
    for (i = 0; i < m->n_points; i++)
        if (m->track[i] >= 0 && m->track[i] < t->n_tracks) c->p3d[m->track[i]] = i;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        if (o->view < 0 || o->view >= t->n_views || o->track < 0 || o->track >= t->n_tracks) {
            cm_release(c);
            MERR("observation %d out of range", k);
            return MVG_EINVAL;
        }
        if ((double)o->x + 1 > w) w = (double)o->x + 1;
        if ((double)o->y + 1 > h) h = (double)o->y + 1;
        c->inl[k] = (unsigned char)((!m->view_ok || m->view_ok[o->view]) && c->p3d[o->track] >= 0);
    }
    group_obs(t, 0, t->n_tracks, c->tstart, c->tord);
    group_obs(t, 1, t->n_views, c->vstart, c->vord);
    for (v = 0; v < t->n_views; v++)
        for (j = c->vstart[v]; j < c->vstart[v + 1]; j++) c->p2d_idx[c->vord[j]] = j - c->vstart[v];
    if (m->has_inliers) {
        /* the outliers leave their points' tracks; a point keeps its
         * place only with two inlier observations */
        for (i = 0; i < m->n_outliers; i++) {
            int ov = m->outliers[2 * i], ot = m->outliers[2 * i + 1];
            if (ot < 0 || ot >= t->n_tracks) continue;
            for (j = c->tstart[ot]; j < c->tstart[ot + 1]; j++)
                if (t->obs[c->tord[j]].view == ov) c->inl[c->tord[j]] = 0;
        }
        for (i = 0; i < t->n_tracks; i++) {
            int n_in = 0;
            for (j = c->tstart[i]; j < c->tstart[i + 1]; j++) n_in += c->inl[c->tord[j]];
            if (n_in >= 2) continue;
            c->p3d[i] = -1;
            for (j = c->tstart[i]; j < c->tstart[i + 1]; j++) c->inl[c->tord[j]] = 0;
        }
    }
    for (i = 0; i < m->n_points; i++)
        c->np += m->track[i] >= 0 && m->track[i] < t->n_tracks && c->p3d[m->track[i]] == i;
    /* the image size: the caller's, or the observations' extent */
    c->width = m->image_size[0] > 0 ? m->image_size[0] : (int)ceil(w);
    c->height = m->image_size[1] > 0 ? m->image_size[1] : (int)ceil(h);
    /* the exported camera: K scaled to K[8] = 1, skew dropped */
    k8 = isfinite(m->K[8]) && m->K[8] != 0 ? (double)m->K[8] : 1.0;
    c->fx = (double)m->K[0] / k8;
    c->fy = (double)m->K[4] / k8;
    c->cx = (double)m->K[2] / k8;
    c->cy = (double)m->K[5] / k8;
    c->skew = (double)m->K[1] / k8;
    /* each exported point's mean error over its exported observations,
     * their mean (COLMAP's mean reprojection error) and the RMS */
    for (i = 0; i < t->n_tracks; i++) {
        double se = 0;
        int n = 0;
        c->perr[i] = -1;
        if (c->p3d[i] < 0) continue;
        for (j = c->tstart[i]; j < c->tstart[i + 1]; j++) {
            const mvg_obs *o = &t->obs[c->tord[j]];
            double e, es;
            if (!c->inl[c->tord[j]]) continue;
            e = cm_error(c, m, o->view, m->X + 3 * c->p3d[i], o, 0.0);
            es = cm_error(c, m, o->view, m->X + 3 * c->p3d[i], o, c->skew);
            if (!isfinite(e)) continue;
            sum2s += es * es;
            se += e;
            sum2 += e * e;
            n++;
            n2++;
        }
        if (n > 0) {
            c->perr[i] = se / n;
            sum += c->perr[i];
            nm++;
        }
    }
    c->rms = n2 ? sqrt(sum2 / (double)n2) : (double)NAN;
    c->rms_skew = n2 ? sqrt(sum2s / (double)n2) : (double)NAN;
    c->mean = nm ? sum / (double)nm : (double)NAN;
    return MVG_OK;
}

mvg_status mvg_model_colmap_info(mvg_model *m, const mvg_tracks *t, int *width, int *height)
{
    cm_plan c;
    mvg_status st;
    if (!m) return MVG_EINVAL;
    if ((st = cm_prepare(&c, m, t, NULL, 0)) != MVG_OK) return st;
    m->has_colmap = 1;
    m->colmap_skew_px = c.skew;
    m->colmap_rms_px = c.rms;
    m->colmap_rms_skew_px = c.rms_skew;
    m->colmap_mean_px = c.mean;
    if (width) *width = c.width;
    if (height) *height = c.height;
    cm_release(&c);
    return MVG_OK;
}

/* "DIR/NAME" into buf; 0 when it does not fit */
static int dir_path(char *buf, size_t len, const char *dir, const char *name)
{
    int n = snprintf(buf, len, "%s/%s", dir, name);
    return n >= 0 && (size_t)n < len;
}

mvg_status mvg_model_write_colmap(const char *dir, const mvg_model *m, const mvg_tracks *t,
                                  char *err, size_t errlen)
{
    static const char *const names[3] = {"cameras.txt", "images.txt", "points3D.txt"};
    char path[3][4096], nm[80];
    FILE *f;
    int i, j, v;
    cm_plan c;
    mvg_status st;
    if (!dir || !t || check_model(m) != MVG_OK) {
        MERR("invalid model or tracks for the COLMAP writer");
        return MVG_EINVAL;
    }
    for (i = 0; i < 3; i++)
        if (!dir_path(path[i], sizeof path[i], dir, names[i])) {
            MERR("path too long for the COLMAP files (%zu characters): %.64s...", strlen(dir), dir);
            return MVG_EINVAL;
        }
    if ((st = cm_prepare(&c, m, t, err, errlen)) != MVG_OK) return st;

    if (!(f = open_out(path[0], err, errlen))) { st = MVG_EIO; goto done; }
    fprintf(f, "# Camera list with one line of data per camera:\n"
               "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
               "# Number of cameras: 1\n"
               "# written by mvg; COLMAP's PINHOLE model has no skew: the estimated skew %.6g px is dropped;\n"
               "# RMS reprojection error of this exported model %.6g px, mean of the points' errors %.6g px\n"
               "1 PINHOLE %d %d %.17g %.17g %.17g %.17g\n",
            c.skew, c.rms, c.mean, c.width, c.height, c.fx, c.fy, c.cx, c.cy);
    if ((st = close_out(f, path[0], err, errlen)) != MVG_OK) goto done;

    if (!(f = open_out(path[1], err, errlen))) { st = MVG_EIO; goto done; }
    fprintf(f, "# Image list with two lines of data per image:\n"
               "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
               "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
               "# Number of images: %d%s\n", m->n_views,
            m->has_inliers ? "; outlier observations have POINT3D_ID -1" : "");
    for (v = 0; v < m->n_views; v++) {
        double q[4];
        const mvg_real *tv = m->t + 3 * v;
        if (m->view_ok && !m->view_ok[v]) continue;
        quat_from_R(m->R + 9 * v, q);
        view_name(m, v, nm, sizeof nm);
        fprintf(f, "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g 1 %s\n", v + 1, q[0], q[1], q[2],
                q[3], (double)tv[0], (double)tv[1], (double)tv[2], nm);
        for (j = c.vstart[v]; j < c.vstart[v + 1]; j++) {
            const mvg_obs *o = &t->obs[c.vord[j]];
            fprintf(f, "%s%.17g %.17g %d", j == c.vstart[v] ? "" : " ", (double)o->x, (double)o->y,
                    c.inl[c.vord[j]] ? c.p3d[o->track] + 1 : -1);
        }
        fputc('\n', f);
    }
    if ((st = close_out(f, path[1], err, errlen)) != MVG_OK) goto done;

    if (!(f = open_out(path[2], err, errlen))) { st = MVG_EIO; goto done; }
    fprintf(f, "# 3D point list with one line of data per point:\n"
               "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
               "# Number of points: %d%s\n", c.np,
            m->has_inliers ? " (inlier observations only)" : "");
    for (i = 0; i < m->n_points; i++) {
        int tr = m->track[i];
        if (tr < 0 || tr >= t->n_tracks || c.p3d[tr] != i) continue;
        fprintf(f, "%d %.17g %.17g %.17g 200 200 200 %.17g", i + 1, (double)m->X[3 * i],
                (double)m->X[3 * i + 1], (double)m->X[3 * i + 2], c.perr[tr]);
        for (j = c.tstart[tr]; j < c.tstart[tr + 1]; j++)
            if (c.inl[c.tord[j]]) fprintf(f, " %d %d", t->obs[c.tord[j]].view + 1, c.p2d_idx[c.tord[j]]);
        fputc('\n', f);
    }
    st = close_out(f, path[2], err, errlen);
done:
    cm_release(&c);
    return st;
}

/* ---- SVG: three orthographic projections -------------------------------- */

mvg_status mvg_model_write_svg(const char *path, const mvg_model *m, char *err, size_t errlen)
{
    static const int ax[3][2] = {{0, 1}, {0, 2}, {2, 1}};
    static const char *const title[3] = {"front (x right, y down)", "top (x right, z down)",
                                         "side (z right, y down)"};
    const double S = 300, pad = 20;
    double lo[3], hi[3], span = 0, cam = 0;
    FILE *f;
    int i, p, k;
    if (!path || check_model(m) != MVG_OK) { MERR("invalid model"); return MVG_EINVAL; }
    for (k = 0; k < 3; k++) { lo[k] = 1e300; hi[k] = -1e300; }
    for (i = 0; i < m->n_points + m->n_views; i++) {
        mvg_real C[3];
        const mvg_real *X = C;
        if (i < m->n_points) X = m->X + 3 * i;
        else centre(m->R + 9 * (i - m->n_points), m->t + 3 * (i - m->n_points), C);
        for (k = 0; k < 3; k++) {
            if (!isfinite(X[k])) continue;
            if ((double)X[k] < lo[k]) lo[k] = (double)X[k];
            if ((double)X[k] > hi[k]) hi[k] = (double)X[k];
        }
    }
    for (k = 0; k < 3; k++) {
        if (lo[k] > hi[k]) { lo[k] = -1; hi[k] = 1; }
        if (hi[k] - lo[k] > span) span = hi[k] - lo[k];
    }
    if (span <= 0) span = 1;
    cam = 0.06 * span; /* frustum depth */
    f = open_out(path, err, errlen);
    if (!f) return MVG_EIO;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
               "font-family=\"sans-serif\" font-size=\"12\">\n"
               "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            (int)(3 * (S + 2 * pad)), (int)(S + 2 * pad + 20));
    for (p = 0; p < 3; p++) {
        double ox = p * (S + 2 * pad) + pad, oy = pad + 16;
        int a = ax[p][0], b = ax[p][1];
#define PX(v) (ox + ((v) - lo[a]) / span * S)
#define PY(v) (oy + ((v) - lo[b]) / span * S)
        fprintf(f, "<g><text x=\"%.1f\" y=\"%.1f\">%s</text>\n", ox, oy - 4, title[p]);
        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
                   "stroke=\"#ccc\"/>\n", ox, oy, S, S);
        for (i = 0; i < m->n_points; i++) {
            const mvg_real *X = m->X + 3 * i;
            if (!isfinite(X[a]) || !isfinite(X[b]) || !point_exported(m, i)) continue;
            fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"1.5\" fill=\"#246\"/>\n",
                    PX((double)X[a]), PY((double)X[b]));
        }
        for (i = 0; i < m->n_views; i++) {
            const mvg_real *R = m->R + 9 * i;
            mvg_real C[3];
            double corner[4][3];
            int c;
            if (m->view_ok && !m->view_ok[i]) continue;
            centre(R, m->t + 3 * i, C);
            /* frustum corners: C + cam * R^T (+-0.5, +-0.5, 1) */
            for (c = 0; c < 4; c++) {
                double d[3] = {(c == 0 || c == 3) ? -0.5 : 0.5, c < 2 ? -0.5 : 0.5, 1.0};
                for (k = 0; k < 3; k++)
                    corner[c][k] = (double)C[k] + cam * ((double)R[k] * d[0] + (double)R[3 + k] * d[1] +
                                                         (double)R[6 + k] * d[2]);
            }
            fprintf(f, "<path fill=\"none\" stroke=\"#c22\" stroke-width=\"1\" d=\"");
            for (c = 0; c < 4; c++)
                fprintf(f, "M%.2f %.2fL%.2f %.2f", PX((double)C[a]), PY((double)C[b]),
                        PX(corner[c][a]), PY(corner[c][b]));
            fprintf(f, "M%.2f %.2f", PX(corner[0][a]), PY(corner[0][b]));
            for (c = 1; c <= 4; c++) fprintf(f, "L%.2f %.2f", PX(corner[c % 4][a]), PY(corner[c % 4][b]));
            fprintf(f, "\"/>\n");
        }
        fputs("</g>\n", f);
#undef PX
#undef PY
    }
    fputs("</svg>\n", f);
    return close_out(f, path, err, errlen);
}

/* ---- reading ----------------------------------------------------------- */

void mvg_model_free(mvg_model *m)
{
    int i;
    if (!m) return;
    if (m->owned_) {
        for (i = 0; i < m->n_warnings; i++) free(m->warnings ? m->warnings[i] : NULL);
        if (m->view_names)
            for (i = 0; i < m->n_views; i++) free(m->view_names[i]);
        free(m->warnings);
        free(m->view_names);
        free(m->R);
        free(m->t);
        free(m->view_rms);
        free(m->view_ok);
        free(m->X);
        free(m->track);
        free(m->view_inliers);
        free(m->point_inliers);
        free(m->outliers);
    }
    memset(m, 0, sizeof *m);
}

mvg_status mvg_model_alloc(mvg_model *m, int n_views, int n_points, int n_warnings)
{
    size_t n = (size_t)(n_views > 0 ? n_views : 1), p = (size_t)(n_points > 0 ? n_points : 1);
    size_t w = (size_t)(n_warnings > 0 ? n_warnings : 1), i;
    if (!m || n_views < 0 || n_points < 0 || n_warnings < 0) return MVG_EINVAL;
    memset(m, 0, sizeof *m);
    m->owned_ = 1;
    m->n_views = n_views;
    m->n_points = n_points;
    m->n_warnings = n_warnings;
    m->rms_px = (mvg_real)NAN;
    m->noise_px = (mvg_real)NAN;
    m->threshold_px = (mvg_real)NAN;
    m->total_seconds = (double)NAN;
    m->colmap_skew_px = m->colmap_rms_px = m->colmap_rms_skew_px = m->colmap_mean_px = (double)NAN;
    m->warnings = (char **)calloc(w, sizeof(char *));
    m->view_names = (char **)calloc(n, sizeof(char *));
    m->R = (mvg_real *)calloc(9 * n, sizeof(mvg_real));
    m->t = (mvg_real *)calloc(3 * n, sizeof(mvg_real));
    m->view_rms = (mvg_real *)calloc(n, sizeof(mvg_real));
    m->view_ok = (unsigned char *)calloc(n, 1);
    m->X = (mvg_real *)calloc(3 * p, sizeof(mvg_real));
    m->track = (int *)calloc(p, sizeof(int));
    m->view_inliers = (int *)malloc(n * sizeof(int));
    m->point_inliers = (int *)malloc(p * sizeof(int));
    if (!m->warnings || !m->view_names || !m->R || !m->t || !m->view_rms || !m->view_ok || !m->X ||
        !m->track || !m->view_inliers || !m->point_inliers) {
        m->n_warnings = 0;
        m->n_views = 0;
        mvg_model_free(m);
        return MVG_ENOMEM;
    }
    for (i = 0; i < n; i++) m->view_inliers[i] = -1;
    for (i = 0; i < p; i++) m->point_inliers[i] = -1;
    return MVG_OK;
}

mvg_status mvg_model_alloc_outliers(mvg_model *m, int n_outliers)
{
    int *o;
    if (!m || !m->owned_ || n_outliers < 0) return MVG_EINVAL;
    o = (int *)calloc(2 * (size_t)n_outliers + 2, sizeof(int));
    if (!o) return MVG_ENOMEM;
    free(m->outliers);
    m->outliers = o;
    m->n_outliers = n_outliers;
    m->has_inliers = 1;
    return MVG_OK;
}

typedef struct {
    const char *src;
    char *err;
    size_t errlen;
} rd;

static int rd_fail(rd *r, const mvg_js *v, const char *what)
{
    if (r->err && r->errlen) snprintf(r->err, r->errlen, "%s:%d: %s", r->src, v ? v->line : 1, what);
    return 1;
}

/* a number (null -> NaN when allow_null) */
static int rd_num(rd *r, const mvg_js *v, int allow_null, mvg_real *out, const char *what)
{
    if (v && v->type == MVG_JS_NUM) { *out = (mvg_real)v->num; return 0; }
    if (v && allow_null && v->type == MVG_JS_NULL) { *out = (mvg_real)NAN; return 0; }
    return rd_fail(r, v, what);
}

/* a list of n numbers (null entries -> NaN when allow_null) */
static int rd_vec(rd *r, const mvg_js *v, int n, int allow_null, mvg_real *out, const char *what)
{
    int i;
    if (!v || v->type != MVG_JS_ARR || v->n != n) return rd_fail(r, v, what);
    for (i = 0; i < n; i++)
        if (rd_num(r, &v->items[i], allow_null, out + i, what)) return 1;
    return 0;
}

static int rd_mat3(rd *r, const mvg_js *v, int allow_null, mvg_real *out, const char *what)
{
    int i;
    if (!v || v->type != MVG_JS_ARR || v->n != 3) return rd_fail(r, v, what);
    for (i = 0; i < 3; i++)
        if (rd_vec(r, &v->items[i], 3, allow_null, out + 3 * i, what)) return 1;
    return 0;
}

/* an integer in [lo, hi] */
static int rd_int(rd *r, const mvg_js *v, double lo, double hi, int *out, const char *what)
{
    if (!v || v->type != MVG_JS_NUM || !(v->num >= lo && v->num <= hi) || v->num != floor(v->num))
        return rd_fail(r, v, what);
    *out = (int)v->num;
    return 0;
}

/* the robust verdicts: "noise_px", "threshold_px", "n_outliers",
 * "outliers" (present: has_inliers) */
static int rd_verdicts(rd *r, const mvg_js *root, mvg_model *m)
{
    const mvg_js *ol = mvg__js_get(root, "outliers"), *v;
    int i, n;
    if (!ol) return 0;
    if (ol->type != MVG_JS_ARR) return rd_fail(r, ol, "\"outliers\" must be a list of [view, track]");
    if (mvg_model_alloc_outliers(m, ol->n) != MVG_OK) return rd_fail(r, ol, "out of memory");
    for (i = 0; i < ol->n; i++) {
        const mvg_js *p = &ol->items[i];
        if (p->type != MVG_JS_ARR || p->n != 2 ||
            rd_int(r, &p->items[0], 0, m->n_views - 1, &m->outliers[2 * i], "an outlier must be [view, track] of a view of the model") ||
            rd_int(r, &p->items[1], 0, 2147483647.0, &m->outliers[2 * i + 1], "an outlier must be [view, track] of a view of the model"))
            return rd_fail(r, p, "an outlier must be [view, track] of a view of the model");
    }
    v = mvg__js_get(root, "n_outliers");
    if (v && (rd_int(r, v, 0, 2147483647.0, &n, "\"n_outliers\" must be a non-negative integer") ||
              n != ol->n))
        return rd_fail(r, v, "\"n_outliers\" must equal the length of \"outliers\"");
    v = mvg__js_get(root, "noise_px");
    if (v && rd_num(r, v, 1, &m->noise_px, "\"noise_px\" must be a number or null")) return 1;
    v = mvg__js_get(root, "threshold_px");
    if (v && rd_num(r, v, 1, &m->threshold_px, "\"threshold_px\" must be a number or null")) return 1;
    return 0;
}

static char *dupstr(const char *s)
{
    size_t n = strlen(s);
    char *d = (char *)malloc(n + 1);
    if (d) memcpy(d, s, n + 1);
    return d;
}

mvg_status mvg_model_parse_json(const char *text, size_t len, const char *src, mvg_model *m,
                                char *err, size_t errlen)
{
    mvg_js root;
    const mvg_js *v, *views, *points, *warn;
    char msg[200];
    rd r;
    int i, bad = 0;
    mvg_status st;
    if (!m) return MVG_EINVAL;
    memset(m, 0, sizeof *m);
    if (!text) return MVG_EINVAL;
    r.src = src ? src : "<memory>";
    r.err = err;
    r.errlen = errlen;
    if (mvg__js_parse(text, len, &root, msg, sizeof msg)) {
        MERR("%s:%s", r.src, msg);
        return MVG_EPARSE;
    }
    if (root.type != MVG_JS_OBJ) { rd_fail(&r, &root, "expected a JSON object"); mvg__js_free(&root); return MVG_EPARSE; }
    v = mvg__js_get(&root, "format");
    if (!v || v->type != MVG_JS_STR || strncmp(v->str, "mvg-model", 9) != 0) {
        rd_fail(&r, v ? v : &root, "expected \"format\": \"mvg-model 1\"");
        mvg__js_free(&root);
        return MVG_EPARSE;
    }
    views = mvg__js_get(&root, "views");
    points = mvg__js_get(&root, "points");
    warn = mvg__js_get(&root, "warnings");
    if (!views || views->type != MVG_JS_ARR) { rd_fail(&r, &root, "expected \"views\": [...]"); mvg__js_free(&root); return MVG_EPARSE; }
    if (!points || points->type != MVG_JS_ARR) { rd_fail(&r, &root, "expected \"points\": [...]"); mvg__js_free(&root); return MVG_EPARSE; }
    if (warn && warn->type != MVG_JS_ARR) { rd_fail(&r, warn, "\"warnings\" must be a list"); mvg__js_free(&root); return MVG_EPARSE; }
    st = mvg_model_alloc(m, views->n, points->n, warn ? warn->n : 0);
    if (st != MVG_OK) { MERR("%s: out of memory", r.src); mvg__js_free(&root); return st; }
    v = mvg__js_get(&root, "status");
    if (v && v->type == MVG_JS_STR) snprintf(m->status, sizeof m->status, "%s", v->str);
    v = mvg__js_get(&root, "message");
    if (v && v->type == MVG_JS_STR) snprintf(m->message, sizeof m->message, "%s", v->str);
    /* a failed reconstruction writes K as nulls */
    bad = rd_mat3(&r, mvg__js_get(&root, "K"), 1, m->K, "\"K\" must be a 3x3 list of numbers");
    v = mvg__js_get(&root, "K_std");
    if (!bad && v && v->type == MVG_JS_OBJ) {
        static const char *const names[5] = {"k_u", "skew", "p_u", "k_v", "p_v"};
        for (i = 0; i < 5 && !bad; i++)
            bad = rd_num(&r, mvg__js_get(v, names[i]), 1, &m->K_std[i], "\"K_std\" needs k_u, skew, p_u, k_v, p_v");
        m->has_K_std = 1;
    }
    v = mvg__js_get(&root, "rms_px");
    if (!bad && v) bad = rd_num(&r, v, 1, &m->rms_px, "\"rms_px\" must be a number or null");
    for (i = 0; !bad && warn && i < warn->n; i++) {
        if (warn->items[i].type != MVG_JS_STR) bad = rd_fail(&r, &warn->items[i], "a warning must be a string");
        else if (!(m->warnings[i] = dupstr(warn->items[i].str))) bad = rd_fail(&r, &warn->items[i], "out of memory");
    }
    for (i = 0; !bad && i < views->n; i++) {
        const mvg_js *w = &views->items[i], *f;
        if (w->type != MVG_JS_OBJ) { bad = rd_fail(&r, w, "a view must be an object"); break; }
        f = mvg__js_get(w, "name");
        if (f && f->type == MVG_JS_STR && !(m->view_names[i] = dupstr(f->str))) { bad = rd_fail(&r, f, "out of memory"); break; }
        bad = rd_mat3(&r, mvg__js_get(w, "R"), 0, m->R + 9 * i, "view \"R\" must be a 3x3 list of numbers") ||
              rd_vec(&r, mvg__js_get(w, "t"), 3, 0, m->t + 3 * i, "view \"t\" must be a list of 3 numbers");
        f = mvg__js_get(w, "rms_px");
        m->view_rms[i] = (mvg_real)NAN;
        if (!bad && f) bad = rd_num(&r, f, 1, &m->view_rms[i], "view \"rms_px\" must be a number or null");
        f = mvg__js_get(w, "ok");
        m->view_ok[i] = (unsigned char)(!f || f->type != MVG_JS_BOOL || f->num != 0);
        f = mvg__js_get(w, "inliers");
        if (!bad && f) bad = rd_int(&r, f, 0, 2147483647.0, &m->view_inliers[i], "view \"inliers\" must be a non-negative integer");
    }
    for (i = 0; !bad && i < points->n; i++) {
        const mvg_js *w = &points->items[i], *f;
        mvg_real tr;
        if (w->type != MVG_JS_OBJ) { bad = rd_fail(&r, w, "a point must be an object"); break; }
        bad = rd_vec(&r, mvg__js_get(w, "X"), 3, 0, m->X + 3 * i, "point \"X\" must be a list of 3 numbers");
        f = mvg__js_get(w, "track");
        if (!bad) bad = rd_num(&r, f ? f : w, 0, &tr, "point \"track\" must be an integer");
        if (!bad && (tr < 0 || tr > (mvg_real)2147483647 || tr != MVG_M(floor)(tr)))
            bad = rd_fail(&r, f, "point \"track\" must be a non-negative integer");
        if (!bad) m->track[i] = (int)tr;
        f = mvg__js_get(w, "inliers");
        if (!bad && f) bad = rd_int(&r, f, 0, 2147483647.0, &m->point_inliers[i], "point \"inliers\" must be a non-negative integer");
    }
    if (!bad) bad = rd_verdicts(&r, &root, m);
    mvg__js_free(&root);
    if (bad) { mvg_model_free(m); return MVG_EPARSE; }
    return MVG_OK;
}

mvg_status mvg_model_read_json(const char *path, mvg_model *m, char *err, size_t errlen)
{
    FILE *f;
    char *buf = NULL;
    size_t len = 0, cap = 0, got;
    mvg_status st;
    if (!m) return MVG_EINVAL;
    memset(m, 0, sizeof *m);
    if (!path) return MVG_EINVAL;
    f = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (!f) { MERR("%s: cannot open", path); return MVG_EIO; }
    do {
        if (len + 4096 > cap) {
            char *nb = (char *)realloc(buf, cap = 2 * cap + 8192);
            if (!nb) { free(buf); if (f != stdin) fclose(f); MERR("%s: out of memory", path); return MVG_ENOMEM; }
            buf = nb;
        }
        got = fread(buf + len, 1, cap - len, f);
        len += got;
    } while (got > 0);
    if (ferror(f)) { free(buf); if (f != stdin) fclose(f); MERR("%s: read error", path); return MVG_EIO; }
    if (f != stdin) fclose(f);
    st = mvg_model_parse_json(buf, len, path, m, err, errlen);
    free(buf);
    return st;
}

/* ---- from a reconstruction ---------------------------------------------- */

const char *mvg_model_stage_name(int method, int stage)
{
    static const char *const hartley[7] = {
        "input checks", "projective reconstruction (§6)", "quasi-affine reconstruction by LP (§9)",
        "K from the plane at infinity (§8)", "search of the cheiral region (§9)",
        "projective to Euclidean by LM (§7)", "Euclidean bundle adjustment (§5)"};
    static const char *const kanatani[4] = {
        "input checks", "projective reconstruction (factorization, Kanatani App. B)",
        "Euclidean upgrade by the dual absolute quadric (Kanatani App. A)",
        "Euclidean bundle adjustment (Hartley §5)"};
    if (method == MVG_RECON_METHOD_FACTORIZATION) return stage >= 0 && stage <= 3 ? kanatani[stage] : "unknown stage";
    return stage >= 0 && stage <= 6 ? hartley[stage] : "unknown stage";
}

mvg_status mvg_model_add_warning(mvg_model *m, const char *text)
{
    char **w, *d;
    if (!m || !text || !m->owned_ || m->n_warnings < 0) return MVG_EINVAL;
    if (!(d = dupstr(text))) return MVG_ENOMEM;
    w = (char **)realloc(m->warnings, ((size_t)m->n_warnings + 1) * sizeof *w);
    if (!w) { free(d); return MVG_ENOMEM; }
    m->warnings = w;
    w[m->n_warnings++] = d;
    return MVG_OK;
}

mvg_status mvg_model_from_result(mvg_model *m, const mvg_tracks *t,
                                 const mvg_reconstruct_options *o, mvg_status st,
                                 const mvg_reconstruct_result *res,
                                 const mvg_reconstruct_report *rep)
{
    mvg_reconstruct_options od;
    mvg_status s;
    int i, k, n, ok = st == MVG_OK, nv, np, nvok = 0;
    unsigned bit;
    if (!m) return MVG_EINVAL;
    memset(m, 0, sizeof *m);
    if (!t || !res || t->n_views < 0 || t->n_tracks < 0 || t->n_obs < 0 || (t->n_obs && !t->obs))
        return MVG_EINVAL;
    if (ok && (!res->R || !res->t || !res->view_ok || !res->point_ok || (t->n_tracks && !res->X)))
        return MVG_EINVAL;
    if (!o) {
        mvg_reconstruct_options_default(&od);
        o = &od;
    }
    for (k = 0; ok && k < t->n_obs; k++)
        if (t->obs[k].view < 0 || t->obs[k].view >= t->n_views || t->obs[k].track < 0 ||
            t->obs[k].track >= t->n_tracks)
            return MVG_EINVAL;
    nv = ok ? t->n_views : 0;
    for (i = 0, np = 0; ok && i < t->n_tracks; i++) np += res->point_ok[i] != 0;
    if ((s = mvg_model_alloc(m, nv, np, 0)) != MVG_OK) return s;
    snprintf(m->status, sizeof m->status, "%s", mvg_status_name(st));
    for (bit = 1; rep && bit; bit <<= 1)
        if ((rep->warnings & bit) && mvg_model_add_warning(m, mvg_reconstruct_warning_text(bit)) != MVG_OK)
            goto nomem;
    if (rep && rep->outliers_as_missing &&
        mvg_model_add_warning(m, "outliers found: removed as missing data, so the projective stage is Hartley's "
                                 "robust sequential one, not factorization (which needs complete, clean tracks)") != MVG_OK)
        goto nomem;
    if (o->method == MVG_RECON_METHOD_FACTORIZATION && t->n_obs != t->n_views * t->n_tracks &&
        mvg_model_add_warning(m, "tracks incomplete: projective stage by Hartley's sequential method, "
                                 "not factorization") != MVG_OK)
        goto nomem;
    if (!ok) {
        int sg = rep ? rep->stage : 0;
        snprintf(m->message, sizeof m->message, "reconstruction failed at stage %d (%s): %s", sg,
                 mvg_model_stage_name(o->method, sg), mvg_strerror(st));
        for (i = 0; i < 9; i++) m->K[i] = (mvg_real)NAN;
        return MVG_OK;
    }
    memcpy(m->K, res->K, sizeof m->K);
    /* the calibration model (chosen on Hartley's route; the factorization
     * route's says it ran no selection: mvg/recon.h calib_no_selection) */
    m->calib = rep;
    /* one order: (k_u, s, p_u, k_v, p_v), as the result's */
    memcpy(m->K_std, res->K_sd, sizeof m->K_std);
    if (rep) m->has_K_std = rep->ebundle.cov_ok != 0;
    else for (m->has_K_std = 1, i = 0; i < 5; i++) m->has_K_std &= res->K_sd[i] > 0;
    m->rms_px = res->rms;
    memcpy(m->R, res->R, 9 * (size_t)nv * sizeof(mvg_real));
    memcpy(m->t, res->t, 3 * (size_t)nv * sizeof(mvg_real));
    for (i = 0; i < nv; i++) {
        m->view_ok[i] = (unsigned char)(res->view_ok[i] != 0);
        m->view_rms[i] = res->view_rms ? res->view_rms[i] : (mvg_real)NAN;
        m->view_inliers[i] = 0;
        nvok += m->view_ok[i];
    }
    /* the verdicts: every observation of an estimated view and point is
     * an inlier unless res->obs_inlier says otherwise */
    for (k = 0, n = 0; k < t->n_obs; k++) {
        const mvg_obs *ob = &t->obs[k];
        n += m->view_ok[ob->view] && res->point_ok[ob->track] && res->obs_inlier && !res->obs_inlier[k];
    }
    if (mvg_model_alloc_outliers(m, n) != MVG_OK) goto nomem;
    {
        int *cnt = (int *)calloc((size_t)t->n_tracks + 1, sizeof *cnt);
        if (!cnt) goto nomem;
        for (k = 0, n = 0; k < t->n_obs; k++) {
            const mvg_obs *ob = &t->obs[k];
            if (!m->view_ok[ob->view] || !res->point_ok[ob->track]) continue;
            if (!res->obs_inlier || res->obs_inlier[k]) {
                cnt[ob->track]++;
                m->view_inliers[ob->view]++;
            } else {
                m->outliers[2 * n] = ob->view;
                m->outliers[2 * n++ + 1] = ob->track;
            }
        }
        for (i = 0, k = 0; i < t->n_tracks; i++)
            if (res->point_ok[i]) {
                memcpy(m->X + 3 * k, res->X + 3 * i, 3 * sizeof(mvg_real));
                m->point_inliers[k] = cnt[i];
                m->track[k++] = i;
            }
        free(cnt);
    }
    m->noise_px = o->proj.robust ? res->noise_px : (mvg_real)NAN;
    m->threshold_px = o->proj.robust ? res->threshold_px : (mvg_real)NAN;
    snprintf(m->message, sizeof m->message, "reconstructed %d of %d views and %d of %d tracks (%s)", nvok,
             t->n_views, np, t->n_tracks,
             o->method == MVG_RECON_METHOD_FACTORIZATION ? "factorization route" : "Hartley route");
    return MVG_OK;
nomem:
    mvg_model_free(m);
    return MVG_ENOMEM;
}

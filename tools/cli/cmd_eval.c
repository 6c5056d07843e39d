/* tools/cli/cmd_eval.c - `mvg eval MODEL TRUTH`: Horn-aligned 3-D error,
 * K error, pose errors (Hartley §11's measures). */
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "cli.h"

static void help(FILE *f)
{
    fputs("usage: mvg eval MODEL.json TRUTH.json\n"
          "\n"
          "Aligns the model's points to the truth's (matched by track) with\n"
          "Horn's similarity and prints the RMS 3-D error (Hartley's Delta_1), the\n"
          "error of each entry of K, and per-view rotation (degrees) and\n"
          "centre errors after the same alignment.  When both files list\n"
          "\"outliers\" (a model's verdicts; the mismatches 'mvg synth --mismatches'\n"
          "injected) it prints the precision and recall of the model's.\n"
          "No options (nothing to default).\n", f);
}

static int cmp_pair(const void *a, const void *b)
{
    const int *p = (const int *)a, *q = (const int *)b;
    return p[0] != q[0] ? (p[0] > q[0]) - (p[0] < q[0]) : (p[1] > q[1]) - (p[1] < q[1]);
}

/* precision and recall of the model's outliers against the truth's */
static void eval_outliers(mvg_model *m, mvg_model *tr)
{
    int i = 0, j = 0, both = 0, out_of_model = 0, k;
    qsort(m->outliers, (size_t)m->n_outliers, 2 * sizeof(int), cmp_pair);
    qsort(tr->outliers, (size_t)tr->n_outliers, 2 * sizeof(int), cmp_pair);
    while (i < m->n_outliers && j < tr->n_outliers) {
        int c = cmp_pair(m->outliers + 2 * i, tr->outliers + 2 * j);
        if (c == 0) { both++; i++; j++; }
        else if (c < 0) i++;
        else j++;
    }
    /* the truth's mismatches in views the model left out: not flagged
     * there (a left-out view has no verdicts) */
    for (k = 0; k < tr->n_outliers; k++) {
        int v = tr->outliers[2 * k];
        out_of_model += v < 0 || v >= m->n_views || !m->view_ok[v];
    }
    printf("outliers: model flags %d, truth has %d (%d in views the model left out); %d in both: "
           "precision %.3f, recall %.3f\n", m->n_outliers, tr->n_outliers, out_of_model, both,
           m->n_outliers ? (double)both / m->n_outliers : 1.0,
           tr->n_outliers ? (double)both / tr->n_outliers : 1.0);
}

static void centre(const mvg_real *R, const mvg_real *t, double C[3])
{
    int k;
    for (k = 0; k < 3; k++) C[k] = -((double)R[k] * (double)t[0] + (double)R[3 + k] * (double)t[1] + (double)R[6 + k] * (double)t[2]);
}

int cmd_eval(int argc, char **argv)
{
    mvg_model m, tr;
    char err[512];
    mvg_status st;
    mvg_real *A = NULL, *B = NULL, Ra[9], ta[3], s, rms;
    mvg_arena ws;
    int i, j, n = 0, *where = NULL, rc = CLI_OK;
    unsigned char wsbuf[4096];
    if (argc >= 2 && cli_is_help(argv[1])) { help(stdout); return CLI_OK; }
    if (argc != 3) { help(stderr); return CLI_USAGE; }
    if ((st = mvg_model_read_json(argv[1], &m, err, sizeof err)) != MVG_OK) { fprintf(stderr, "mvg eval: %s\n", err); return CLI_USAGE; }
    if ((st = mvg_model_read_json(argv[2], &tr, err, sizeof err)) != MVG_OK) { fprintf(stderr, "mvg eval: %s\n", err); mvg_model_free(&m); return CLI_USAGE; }
    A = (mvg_real *)malloc(((size_t)m.n_points + 1) * 3 * sizeof *A);
    B = (mvg_real *)malloc(((size_t)m.n_points + 1) * 3 * sizeof *B);
    if (!A || !B) { fprintf(stderr, "mvg eval: out of memory\n"); rc = CLI_FAILED; goto done; }
    /* match points by track: the truth's (track, index) pairs sorted, so
     * the memory follows the number of points, never a track number read
     * from the file (issue 19 item 10: one "track": 2147483647 asked for
     * 8 GB); a track listed twice in the truth matches its last point */
    {
        int *pr = (int *)malloc(((size_t)tr.n_points + 1) * 2 * sizeof *pr);
        where = pr;
        if (!pr) { fprintf(stderr, "mvg eval: out of memory\n"); rc = CLI_FAILED; goto done; }
        for (i = 0; i < tr.n_points; i++) { pr[2 * i] = tr.track[i]; pr[2 * i + 1] = i; }
        qsort(pr, (size_t)tr.n_points, 2 * sizeof *pr, cmp_pair);
        for (i = 0; i < m.n_points; i++) {
            int k = m.track[i], lo = 0, hi = tr.n_points, w;
            while (lo < hi) {           /* first pair with track > k */
                int mid = lo + (hi - lo) / 2;
                if (pr[2 * mid] <= k) lo = mid + 1; else hi = mid;
            }
            if (lo == 0 || pr[2 * (lo - 1)] != k) continue;
            w = pr[2 * (lo - 1) + 1];
            for (j = 0; j < 3; j++) { A[3 * n + j] = m.X[3 * i + j]; B[3 * n + j] = tr.X[3 * w + j]; }
            n++;
        }
    }
    mvg_arena_init(&ws, wsbuf, sizeof wsbuf);
    st = mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE, Ra, ta, &s, &rms, &ws);
    if (st != MVG_OK) { cli_status_error("eval", "cannot align the points", st); rc = CLI_FAILED; goto done; }
    {
        double bx = 0, spread = 0, c[3] = {0, 0, 0};
        for (i = 0; i < n; i++) for (j = 0; j < 3; j++) c[j] += (double)B[3 * i + j] / n;
        for (i = 0; i < n; i++) for (j = 0; j < 3; j++) { double d = (double)B[3 * i + j] - c[j]; bx += d * d; }
        spread = sqrt(bx / (n ? n : 1));
        printf("points matched: %d of %d (truth %d)\n", n, m.n_points, tr.n_points);
        printf("3-D RMS error after similarity alignment: %.6g (truth units; %.4g%% of the point spread %.4g)\n",
               (double)rms, 100 * (double)rms / spread, spread);
    }
    {
        static const char *const nm[5] = {"k_u", "k_v", "skew", "p_u", "p_v"};
        static const int idx[5] = {0, 4, 1, 2, 5};
        static const int sdx[5] = {0, 3, 1, 2, 4};   /* K_std is (k_u, skew, p_u, k_v, p_v) */
        double km = (double)m.K[8], kt = (double)tr.K[8];
        printf("K:      %12s %12s %12s\n", "estimated", "true", "error");
        for (i = 0; i < 5; i++) {
            double e = (double)m.K[idx[i]] / km, t = (double)tr.K[idx[i]] / kt;
            printf("  %-5s %12.4f %12.4f %12.4g", nm[i], e, t, e - t);
            if (m.has_K_std && isfinite(m.K_std[sdx[i]])) printf("   (std %.3g)", (double)m.K_std[sdx[i]]);
            putchar('\n');
        }
    }
    if (m.has_inliers && tr.has_inliers) eval_outliers(&m, &tr);
    if (m.n_views == tr.n_views) {
        double worst_r = 0, worst_c = 0;
        printf("views:  %6s %14s %14s\n", "view", "rot err (deg)", "centre err");
        for (i = 0; i < m.n_views; i++) {
            /* model camera in the truth frame: R' = R_m Ra^T, C' = s Ra C_m + ta */
            double Cm[3], Ct[3], Cp[3], Rp[9], tra = 0, ang, dc = 0;
            int a, b, k;
            if (!m.view_ok[i]) { printf("  %6d %14s %14s\n", i, "-", "-"); continue; }
            centre(m.R + 9 * i, m.t + 3 * i, Cm);
            centre(tr.R + 9 * i, tr.t + 3 * i, Ct);
            for (a = 0; a < 3; a++) {
                Cp[a] = (double)ta[a];
                for (k = 0; k < 3; k++) Cp[a] += (double)s * (double)Ra[3 * a + k] * Cm[k];
                for (b = 0; b < 3; b++) {
                    Rp[3 * a + b] = 0;
                    for (k = 0; k < 3; k++) Rp[3 * a + b] += (double)m.R[9 * i + 3 * a + k] * (double)Ra[3 * b + k];
                }
            }
            /* angle of R_true^T R' : trace */
            for (a = 0; a < 3; a++) for (k = 0; k < 3; k++) tra += (double)tr.R[9 * i + 3 * k + a] * Rp[3 * k + a];
            ang = acos(fmax(-1.0, fmin(1.0, (tra - 1) / 2))) * 180 / 3.14159265358979323846;
            for (a = 0; a < 3; a++) dc += (Cp[a] - Ct[a]) * (Cp[a] - Ct[a]);
            dc = sqrt(dc);
            if (ang > worst_r) worst_r = ang;
            if (dc > worst_c) worst_c = dc;
            printf("  %6d %14.5f %14.6g\n", i, ang, dc);
        }
        printf("worst rotation error %.5f deg, worst centre error %.6g\n", worst_r, worst_c);
    } else {
        printf("views: model has %d, truth %d: pose errors not compared\n", m.n_views, tr.n_views);
    }
done:
    free(where);
    free(A);
    free(B);
    mvg_model_free(&m);
    mvg_model_free(&tr);
    return rc;
}

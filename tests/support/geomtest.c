/* tests/support/geomtest.c - synthetic scenes for the geom suites. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "geomtest.h"
#include "mvg/rotation.h"
#include "mvg/camera.h"
#include "mvg/horn.h"

void tu_random_rotation(mvg_rng *r, mvg_real R[9])
{
    mvg_real q[4];
    int i;
    for (i = 0; i < 4; i++) q[i] = mvg_rng_gauss(r);
    mvg_rot_from_quat(q, R);
}

void tu_look_at(const mvg_real C[3], mvg_real roll, mvg_real R[9], mvg_real t[3])
{
    /* rows of R: camera x, y, z axes in world coordinates; z towards 0 */
    mvg_real z[3], up[3] = {0, 0, 1}, x[3], y[3], n;
    mvg_real c = (mvg_real)cos((double)roll), s = (mvg_real)sin((double)roll);
    int i;
    n = (mvg_real)sqrt((double)(C[0] * C[0] + C[1] * C[1] + C[2] * C[2]));
    for (i = 0; i < 3; i++) z[i] = -C[i] / n;
    if (fabs((double)z[2]) > 0.9) { up[0] = 1; up[2] = 0; }
    x[0] = up[1] * z[2] - up[2] * z[1];
    x[1] = up[2] * z[0] - up[0] * z[2];
    x[2] = up[0] * z[1] - up[1] * z[0];
    n = (mvg_real)sqrt((double)(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
    for (i = 0; i < 3; i++) x[i] /= n;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (i = 0; i < 3; i++) {
        R[i] = c * x[i] + s * y[i];
        R[3 + i] = -s * x[i] + c * y[i];
        R[6 + i] = z[i];
    }
    for (i = 0; i < 3; i++) t[i] = -(R[3 * i] * C[0] + R[3 * i + 1] * C[1] + R[3 * i + 2] * C[2]);
}

void tu_scene(mvg_rng *r, int nv, int np, mvg_real dist, mvg_real sigma, mvg_real *P,
              mvg_real *X, mvg_real *x, mvg_real *K, mvg_real *R, mvg_real *t)
{
    int v, i, k;
    for (i = 0; i < np; i++) {
        mvg_real p[3], n2;
        do {
            n2 = 0;
            for (k = 0; k < 3; k++) {
                p[k] = mvg_rng_range(r, -1, 1);
                n2 += p[k] * p[k];
            }
        } while (n2 > 1);
        for (k = 0; k < 3; k++) X[3 * i + k] = p[k];
    }
    for (v = 0; v < nv; v++) {
        mvg_real C[3], Kv[9], Rv[9], tv[3], n2, d;
        do {
            n2 = 0;
            for (k = 0; k < 3; k++) {
                C[k] = mvg_rng_gauss(r);
                n2 += C[k] * C[k];
            }
        } while (n2 < 1e-2);
        d = dist * mvg_rng_range(r, (mvg_real)0.8, (mvg_real)1.2) / (mvg_real)sqrt((double)n2);
        for (k = 0; k < 3; k++) C[k] *= d;
        tu_look_at(C, mvg_rng_range(r, -1, 1), Rv, tv);
        mvg_camera_k_hartley(800 + mvg_rng_range(r, -50, 50), 760 + mvg_rng_range(r, -50, 50),
                             3, 320 + mvg_rng_range(r, -10, 10), 240 + mvg_rng_range(r, -10, 10),
                             Kv);
        mvg_camera_compose(Kv, Rv, tv, P + 12 * v);
        if (K) for (k = 0; k < 9; k++) K[9 * v + k] = Kv[k];
        if (R) for (k = 0; k < 9; k++) R[9 * v + k] = Rv[k];
        if (t) for (k = 0; k < 3; k++) t[3 * v + k] = tv[k];
        if (x) {
            mvg_camera_project(P + 12 * v, np, X, 3, x + (size_t)2 * np * v, 2, NULL);
            for (i = 0; i < 2 * np; i++) x[(size_t)2 * np * v + i] += sigma * mvg_rng_gauss(r);
        }
    }
}

double tu_prop_err(const mvg_real *a, const mvg_real *b, int n)
{
    double na = 0, nb = 0, dm = 0, dp = 0;
    int i;
    for (i = 0; i < n; i++) { na += (double)a[i] * a[i]; nb += (double)b[i] * b[i]; }
    na = sqrt(na); nb = sqrt(nb);
    if (na == 0 || nb == 0) return na == nb ? 0 : 2;
    for (i = 0; i < n; i++) {
        double u = a[i] / na, w = b[i] / nb;
        dm += (u - w) * (u - w);
        dp += (u + w) * (u + w);
    }
    return sqrt(dm < dp ? dm : dp);
}

double tu_delta1(int m, const mvg_real *Xe, const mvg_real *Xt, const unsigned char *ok,
                 mvg_real *A, mvg_real *B)
{
    unsigned char buf[4096];
    mvg_arena a;
    mvg_real rms = -1;
    int j, k, n = 0;
    for (j = 0; j < m; j++) {
        if (ok && !ok[j]) continue;
        for (k = 0; k < 3; k++) {
            A[3 * n + k] = Xe[3 * j + k];
            B[3 * n + k] = Xt[3 * j + k];
        }
        n++;
    }
    if (n < 3 || mvg_horn_workspace() > sizeof buf || mvg_arena_init(&a, buf, sizeof buf) != MVG_OK ||
        mvg_horn_align(n, A, 3, B, 3, MVG_HORN_SCALE, NULL, NULL, NULL, &rms, &a) != MVG_OK)
        return -1;
    return (double)rms;
}

tu_outlier_score tu_outlier_score_of(int n, const mvg_obs *obs, const unsigned char *inl,
                                     const unsigned char *bad, const double *disp,
                                     double min_disp, int skip_view)
{
    tu_outlier_score r;
    int k;
    memset(&r, 0, sizeof r);
    for (k = 0; k < n; k++) {
        int flagged = !inl[k];
        if (obs[k].view == skip_view) continue;
        if (bad[k]) {
            r.n_bad++;
            r.tp += flagged;
            if (disp[k] > min_disp) {
                r.n_far++;
                r.far_missed += !flagged;
            }
        } else {
            r.fp += flagged;
        }
    }
    r.precision = r.tp + r.fp ? (double)r.tp / (r.tp + r.fp) : 1;
    r.recall = r.n_far ? (double)(r.n_far - r.far_missed) / r.n_far : 1;
    return r;
}

int tu_outlier_check(const char *what, const tu_outlier_score *q, double d1, double d1s,
                     double recall_min, double precision_min, double opt_ratio)
{
    int bad = 0;
    if (!(q->recall >= recall_min)) {
        printf("FAIL %s: recall %.4f < %.2f\n", what, q->recall, recall_min);
        bad++;
    }
    if (!(q->precision >= precision_min)) {
        printf("FAIL %s: precision %.4f < %.2f\n", what, q->precision, precision_min);
        bad++;
    }
    if (!(d1 <= opt_ratio * d1s)) {
        printf("FAIL %s: Delta1 / Delta1* = %.3f > %.1f\n", what, d1 / d1s, opt_ratio);
        bad++;
    }
    return bad;
}

/* tools/bal_model.c - the BAL camera model with analytic Jacobians. */
#include <string.h>
#include "bal_model.h"

/* R(w) by Rodrigues' formula and Jl = left Jacobian of SO(3) at w (both
 * 3x3 row-major), so that R(w + dw) x ~ R(w) x - [R(w) x]_x Jl dw:
 *   R  = I + sin(th)/th [w]x + (1 - cos th)/th^2 [w]x^2,
 *   Jl = I + (1 - cos th)/th^2 [w]x + (th - sin th)/th^3 [w]x^2. */
static void bal_rotation(const mvg_real w[3], mvg_real R[9], mvg_real *Jl)
{
    mvg_real th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    mvg_real a, b, c, S[9], S2[9];
    int i, j;
    if (th2 > MVG_M(sqrt)(MVG_EPS)) {
        mvg_real th = MVG_M(sqrt)(th2), s = MVG_M(sin)(th), co = MVG_M(cos)(th);
        a = s / th;
        b = (1 - co) / th2;
        c = (th - s) / (th2 * th);
    } else {            /* Taylor series, error O(th^4) */
        a = 1 - th2 / 6;
        b = MVG_R(0.5) - th2 / 24;
        c = MVG_R(1.0) / 6 - th2 / 120;
    }
    S[0] = 0;     S[1] = -w[2]; S[2] = w[1];
    S[3] = w[2];  S[4] = 0;     S[5] = -w[0];
    S[6] = -w[1]; S[7] = w[0];  S[8] = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            S2[3 * i + j] = S[3 * i] * S[j] + S[3 * i + 1] * S[3 + j] + S[3 * i + 2] * S[6 + j];
    for (i = 0; i < 9; i++) R[i] = a * S[i] + b * S2[i];
    R[0] += 1; R[4] += 1; R[8] += 1;
    if (!Jl) return;
    for (i = 0; i < 9; i++) Jl[i] = b * S[i] + c * S2[i];
    Jl[0] += 1; Jl[4] += 1; Jl[8] += 1;
}

/* The model from R(w) and Jl(w) (bal_rotation's; Jl read only with Jc). */
static int bal_project_rot(const mvg_real cam[9], const mvg_real R[9], const mvg_real Jl[9],
                           const mvg_real X[3], mvg_real u[2], mvg_real *Jc, mvg_real *Jp)
{
    mvg_real P[3], p[2], r2, rad, f = cam[6], k1 = cam[7], k2 = cam[8];
    mvg_real dudp[4], dpdP[6], dudP[6];
    int i, j, l;
    for (i = 0; i < 3; i++)
        P[i] = R[3 * i] * X[0] + R[3 * i + 1] * X[1] + R[3 * i + 2] * X[2] + cam[3 + i];
    if (P[2] == 0) return 1;
    p[0] = -P[0] / P[2];
    p[1] = -P[1] / P[2];
    r2 = p[0] * p[0] + p[1] * p[1];
    rad = 1 + r2 * (k1 + k2 * r2);
    u[0] = f * rad * p[0];
    u[1] = f * rad * p[1];
    if (!Jc) return 0;
    {   /* du/dp = f (rad I + p (d rad/dp)^T), d rad/dp = 2 (k1 + 2 k2 r2) p */
        mvg_real g = 2 * (k1 + 2 * k2 * r2);
        dudp[0] = f * (rad + g * p[0] * p[0]);
        dudp[1] = f * g * p[0] * p[1];
        dudp[2] = dudp[1];
        dudp[3] = f * (rad + g * p[1] * p[1]);
    }
    /* dp/dP = -1/P_z [1 0 p_x; 0 1 p_y] */
    dpdP[0] = -1 / P[2]; dpdP[1] = 0;          dpdP[2] = -p[0] / P[2];
    dpdP[3] = 0;         dpdP[4] = -1 / P[2];  dpdP[5] = -p[1] / P[2];
    for (i = 0; i < 2; i++)
        for (j = 0; j < 3; j++)
            dudP[3 * i + j] = dudp[2 * i] * dpdP[j] + dudp[2 * i + 1] * dpdP[3 + j];
    {   /* dP/dw = -[R X]_x Jl, R X = P - t */
        mvg_real y[3], S[9], dPdw[9];
        for (i = 0; i < 3; i++) y[i] = P[i] - cam[3 + i];
        S[0] = 0;     S[1] = -y[2]; S[2] = y[1];
        S[3] = y[2];  S[4] = 0;     S[5] = -y[0];
        S[6] = -y[1]; S[7] = y[0];  S[8] = 0;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                mvg_real s = 0;
                for (l = 0; l < 3; l++) s -= S[3 * i + l] * Jl[3 * l + j];
                dPdw[3 * i + j] = s;
            }
        for (i = 0; i < 2; i++)
            for (j = 0; j < 3; j++) {
                mvg_real s = 0;
                for (l = 0; l < 3; l++) s += dudP[3 * i + l] * dPdw[3 * l + j];
                Jc[9 * i + j] = s;
                Jc[9 * i + 3 + j] = dudP[3 * i + j];        /* dP/dt = I */
            }
    }
    for (i = 0; i < 2; i++) {
        Jc[9 * i + 6] = rad * p[i];
        Jc[9 * i + 7] = f * r2 * p[i];
        Jc[9 * i + 8] = f * r2 * r2 * p[i];
    }
    if (Jp) {   /* dP/dX = R */
        for (i = 0; i < 2; i++)
            for (j = 0; j < 3; j++) {
                mvg_real s = 0;
                for (l = 0; l < 3; l++) s += dudP[3 * i + l] * R[3 * l + j];
                Jp[3 * i + j] = s;
            }
    }
    return 0;
}

int bal_project(const mvg_real cam[9], const mvg_real X[3], mvg_real u[2],
                mvg_real *Jc, mvg_real *Jp)
{
    mvg_real R[9], Jl[9];
    bal_rotation(cam, R, Jc ? Jl : NULL);
    return bal_project_rot(cam, R, Jl, X, u, Jc, Jp);
}

int bal_project_cached(bal_rot *rc, const mvg_real cam[9], const mvg_real X[3],
                       mvg_real u[2], mvg_real *Jc, mvg_real *Jp)
{
    /* the same w bit for bit: the same R and Jl (compared as bytes, so
     * that -0 and +0, or a NaN, are never taken for one another) */
    if (!rc->valid || memcmp(rc->w, cam, sizeof rc->w) != 0) {
        memcpy(rc->w, cam, sizeof rc->w);
        bal_rotation(cam, rc->R, rc->Jl);
        rc->valid = 1;
    }
    return bal_project_rot(cam, rc->R, rc->Jl, X, u, Jc, Jp);
}

int bal_ba_project_cached(void *user, int k, int cam, int pt, const mvg_real *shared,
                          const mvg_real *cam_x, const mvg_real *point_x, mvg_real pred[2],
                          mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    (void)k; (void)pt; (void)shared; (void)Js;
    return bal_project_cached((bal_rot *)user + cam, cam_x, point_x, pred, Jc, Jp);
}

int bal_ba_project(void *user, int k, int cam, int pt, const mvg_real *shared,
                   const mvg_real *cam_x, const mvg_real *point_x, mvg_real pred[2],
                   mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    (void)user; (void)k; (void)cam; (void)pt; (void)shared; (void)Js;
    return bal_project(cam_x, point_x, pred, Jc, Jp);
}

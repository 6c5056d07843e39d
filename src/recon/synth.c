/* src/recon/synth.c - Hartley §11 synthetic scenes (mvg/synth.h). */
#include "mvg/synth.h"

void mvg_synth_options_table2(mvg_synth_options *o)
{
    if (!o) return;
    o->n_views = 15;
    o->n_points = 50;
    o->point_radius = MVG_R(1.0);
    o->dist_mean = MVG_R(2.5);
    o->dist_sd = MVG_R(0.25);
    o->min_dist = MVG_R(1.25);
    o->aim_radius = MVG_R(0.1);
    o->p_u = MVG_R(500.0);
    o->p_v = MVG_R(400.0);
    o->k_v = MVG_R(1000.0);
    o->aspect = MVG_R(0.9);
    o->skew = MVG_R(-50.0);
    o->sigma = MVG_R(0.0);
}

void mvg_synth_options_table1(mvg_synth_options *o)
{
    if (!o) return;
    mvg_synth_options_table2(o);
    o->n_views = 3;
    o->dist_mean = MVG_R(8.0);
    o->dist_sd = MVG_R(0.8);
    o->min_dist = MVG_R(2.0);
    o->aim_radius = MVG_R(0.32);
    o->p_u = MVG_R(300.0);
    o->p_v = MVG_R(350.0);
    o->k_v = MVG_R(2500.0);
    o->aspect = MVG_R(0.9);
    o->skew = MVG_R(20.0);
}

mvg_status mvg_synth_options_check(const mvg_synth_options *o)
{
    mvg_real v[11];
    if (!o) return MVG_EINVAL;
    if (o->n_views < 1 || o->n_points < 1) return MVG_EINVAL;
    v[0] = o->point_radius; v[1] = o->dist_mean; v[2] = o->dist_sd;
    v[3] = o->min_dist; v[4] = o->aim_radius; v[5] = o->p_u; v[6] = o->p_v;
    v[7] = o->k_v; v[8] = o->aspect; v[9] = o->skew; v[10] = o->sigma;
    if (!mvg_all_finite(v, 11)) return MVG_EINVAL;
    if (o->point_radius <= 0 || o->dist_sd < 0 || o->sigma < 0) return MVG_EINVAL;
    if (o->k_v <= 0 || o->aspect <= 0 || o->aim_radius < 0) return MVG_EINVAL;
    /* depth of X = |a - C| + z.(X - a) >= min_dist - radius - 2 aim_radius:
     * positive for every point and camera when this holds */
    if (o->min_dist <= o->point_radius + 2 * o->aim_radius) return MVG_EINVAL;
    if (o->dist_mean < o->min_dist) return MVG_EINVAL;
    /* n_views * n_points observations must fit an int */
    if ((long long)o->n_views * (long long)o->n_points > 0x3fffffffLL) return MVG_EINVAL;
    return MVG_OK;
}

/* uniform unit vector (Marsaglia: uniform in the cube, keep inside ball) */
static void synth_unit(mvg_rng *rng, mvg_real u[3])
{
    for (;;) {
        mvg_real n2, n;
        u[0] = mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
        u[1] = mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
        u[2] = mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
        n2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        if (n2 > MVG_R(1.0) || n2 < MVG_R(1e-4)) continue;
        n = MVG_M(sqrt)(n2);
        u[0] /= n; u[1] /= n; u[2] /= n;
        return;
    }
}

/* uniform point in the ball of radius r */
static void synth_ball(mvg_rng *rng, mvg_real r, mvg_real p[3])
{
    for (;;) {
        mvg_real n2;
        p[0] = mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
        p[1] = mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
        p[2] = mvg_rng_range(rng, MVG_R(-1.0), MVG_R(1.0));
        n2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        if (n2 > MVG_R(1.0)) continue;
        p[0] *= r; p[1] *= r; p[2] *= r;
        return;
    }
}

static void synth_cross(const mvg_real a[3], const mvg_real b[3], mvg_real c[3])
{
    mvg_real c0 = a[1] * b[2] - a[2] * b[1];
    mvg_real c1 = a[2] * b[0] - a[0] * b[2];
    mvg_real c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0; c[1] = c1; c[2] = c2;
}

static void synth_normalize(mvg_real a[3])
{
    mvg_real n = MVG_M(sqrt)(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    a[0] /= n; a[1] /= n; a[2] /= n;
}

mvg_status mvg_synth_generate(const mvg_synth_options *o, mvg_rng *rng,
                              mvg_synth_scene *s)
{
    int i, j, n, m;
    mvg_real *K;
    if (!o || !rng || !s) return MVG_EINVAL;
    if (mvg_synth_options_check(o) != MVG_OK) return MVG_EINVAL;
    if (!s->R || !s->t || !s->X || !s->obs) return MVG_EINVAL;
    n = o->n_views;
    m = o->n_points;

    K = s->K;
    K[0] = o->aspect * o->k_v; K[1] = o->skew; K[2] = o->p_u;   /* Hartley (1) */
    K[3] = 0; K[4] = o->k_v; K[5] = o->p_v;
    K[6] = 0; K[7] = 0; K[8] = 1;

    for (j = 0; j < m; j++) synth_ball(rng, o->point_radius, &s->X[3 * j]);

    for (i = 0; i < n; i++) {
        mvg_real dir[3], c[3], aim[3], z[3], x[3], y[3], a[3], d, ang, ca, sa;
        mvg_real *R = &s->R[9 * i], *t = &s->t[3 * i];
        int k;
        synth_unit(rng, dir);
        do {
            d = o->dist_mean + o->dist_sd * mvg_rng_gauss(rng);
        } while (d < o->min_dist);
        for (k = 0; k < 3; k++) c[k] = d * dir[k];
        synth_unit(rng, aim);
        for (k = 0; k < 3; k++) z[k] = o->aim_radius * aim[k] - c[k];
        synth_normalize(z);
        /* any unit vector perpendicular to z, then a uniform roll */
        a[0] = 0; a[1] = 0; a[2] = 0;
        if (MVG_M(fabs)(z[0]) < MVG_R(0.6)) a[0] = 1;
        else a[1] = 1;
        synth_cross(z, a, x);
        synth_normalize(x);
        synth_cross(z, x, y);
        ang = mvg_rng_range(rng, MVG_R(0.0), 2 * MVG_PI);
        mvg_sincos(ang, &sa, &ca);
        for (k = 0; k < 3; k++) {
            mvg_real xr = ca * x[k] + sa * y[k];
            mvg_real yr = -sa * x[k] + ca * y[k];
            x[k] = xr;
            y[k] = yr;
        }
        /* rows x, y, z: right-handed since x cross y = z */
        for (k = 0; k < 3; k++) {
            R[k] = x[k];
            R[3 + k] = y[k];
            R[6 + k] = z[k];
        }
        for (k = 0; k < 3; k++)
            t[k] = -(R[3 * k] * c[0] + R[3 * k + 1] * c[1] + R[3 * k + 2] * c[2]);
        if (s->C) {
            s->C[3 * i] = c[0];
            s->C[3 * i + 1] = c[1];
            s->C[3 * i + 2] = c[2];
        }
    }

    for (i = 0; i < n; i++) {
        const mvg_real *R = &s->R[9 * i], *t = &s->t[3 * i];
        for (j = 0; j < m; j++) {
            const mvg_real *X = &s->X[3 * j];
            mvg_real p[3], u, v, w;
            size_t k = (size_t)i * (size_t)m + (size_t)j;
            int r;
            for (r = 0; r < 3; r++)
                p[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * X[2] + t[r];
            u = K[0] * p[0] + K[1] * p[1] + K[2] * p[2];
            v = K[4] * p[1] + K[5] * p[2];
            w = p[2];
            s->obs[k].view = i;
            s->obs[k].track = j;
            s->obs[k].x = u / w;
            s->obs[k].y = v / w;
            if (s->x_true) {
                s->x_true[2 * k] = u / w;
                s->x_true[2 * k + 1] = v / w;
            }
        }
    }
    /* the noise last, so the geometry does not depend on sigma */
    for (i = 0; i < n * m; i++) {
        mvg_real ex = mvg_rng_gauss(rng), ey = mvg_rng_gauss(rng);
        s->obs[i].x += o->sigma * ex;
        s->obs[i].y += o->sigma * ey;
    }
    s->tracks.n_views = n;
    s->tracks.n_tracks = m;
    s->tracks.n_obs = n * m;
    s->tracks.obs = s->obs;
    return MVG_OK;
}

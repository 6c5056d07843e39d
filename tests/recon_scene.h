/* tests/recon_scene.h - synthetic scenes for the recon tests: a Hartley §11
 * scene, moved so view 0 is K (I | 0), and a projective reconstruction of it
 * (Hartley (2): M_i = s_i K (R_i | t_i) H with H = [K^-1 0; v^T 1]).
 * Include after testutil.h. */
#ifndef MVG_TEST_RECON_SCENE_H
#define MVG_TEST_RECON_SCENE_H
#include "mvg/synth.h"
#include "mvg/recon.h"

#define RS_MAXV 20
#define RS_MAXP 60

typedef struct rs_scene {
    int n, m;
    mvg_real K[9];
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];  /* view 0 = (I|0) */
    mvg_obs obs[RS_MAXV * RS_MAXP];
    mvg_tracks tracks;
    mvg_real v[3];                         /* plane of the projective frame */
    mvg_real P[12 * RS_MAXV], Xh[4 * RS_MAXP];
    mvg_projective pr;
} rs_scene;

static inline void rs_mul3(const mvg_real *A, const mvg_real *B, mvg_real *C)
{
    int i, j, k;
    mvg_real T[9];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            mvg_real s = 0;
            for (k = 0; k < 3; k++) s += A[3 * i + k] * B[3 * k + j];
            T[3 * i + j] = s;
        }
    memcpy(C, T, sizeof T);
}

/* Generate with options o (n_views <= RS_MAXV, n_points <= RS_MAXP) and
 * seed; v = vscale * gaussian. */
static inline void rs_make(rs_scene *s, const mvg_synth_options *o, uint64_t seed,
                           mvg_real vscale)
{
    static mvg_real R0[9 * RS_MAXV], t0[3 * RS_MAXV], X0[3 * RS_MAXP];
    mvg_synth_scene sc;
    mvg_rng rng;
    mvg_real Ki[9], Rref[9], tref[3];
    int i, j, k;
    memset(&sc, 0, sizeof sc);
    sc.R = R0;
    sc.t = t0;
    sc.X = X0;
    sc.obs = s->obs;
    mvg_rng_seed(&rng, seed);
    assert_int_equal(mvg_synth_generate(o, &rng, &sc), MVG_OK);
    s->n = o->n_views;
    s->m = o->n_points;
    memcpy(s->K, sc.K, sizeof s->K);
    s->tracks = sc.tracks;
    /* world frame := camera 0's frame: X' = R0 X + t0, R'_i = R_i R0^T,
     * t'_i = t_i - R'_i t0 */
    memcpy(Rref, R0, sizeof Rref);
    memcpy(tref, t0, sizeof tref);
    for (j = 0; j < s->m; j++)
        for (k = 0; k < 3; k++)
            s->X[3 * j + k] = Rref[3 * k] * X0[3 * j] + Rref[3 * k + 1] * X0[3 * j + 1] +
                              Rref[3 * k + 2] * X0[3 * j + 2] + tref[k];
    for (i = 0; i < s->n; i++) {
        mvg_real RT[9], *Ri = s->R + 9 * i;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) RT[3 * j + k] = Rref[3 * k + j];
        rs_mul3(R0 + 9 * i, RT, Ri);
        for (k = 0; k < 3; k++)
            s->t[3 * i + k] = t0[3 * i + k] - (Ri[3 * k] * tref[0] + Ri[3 * k + 1] * tref[1] +
                                               Ri[3 * k + 2] * tref[2]);
    }
    /* view 0 exactly (I | 0) */
    for (k = 0; k < 9; k++) s->R[k] = (k % 4 == 0) ? 1 : 0;
    for (k = 0; k < 3; k++) s->t[k] = 0;
    for (k = 0; k < 3; k++) s->v[k] = vscale * mvg_rng_gauss(&rng);
    /* K^-1 of the upper triangular K */
    Ki[0] = 1 / s->K[0];
    Ki[1] = -s->K[1] / (s->K[0] * s->K[4]);
    Ki[2] = (s->K[1] * s->K[5] - s->K[2] * s->K[4]) / (s->K[0] * s->K[4]);
    Ki[3] = 0; Ki[4] = 1 / s->K[4]; Ki[5] = -s->K[5] / s->K[4];
    Ki[6] = 0; Ki[7] = 0; Ki[8] = 1;
    for (i = 0; i < s->n; i++) {
        /* E = K (R | t); M = E H, H = [K^-1 0; v^T 1]; random scale */
        mvg_real KR[9], Kt[3], A[9], sc_i = i == 0 ? 1 : (mvg_real)(0.5 + mvg_rng_uniform(&rng));
        mvg_real *M = s->P + 12 * i;
        rs_mul3(s->K, s->R + 9 * i, KR);
        for (k = 0; k < 3; k++)
            Kt[k] = s->K[3 * k] * s->t[3 * i] + s->K[3 * k + 1] * s->t[3 * i + 1] +
                    s->K[3 * k + 2] * s->t[3 * i + 2];
        rs_mul3(KR, Ki, A);
        if (i > 0 && (i % 3) == 1) sc_i = -sc_i;     /* some negative scales */
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++) M[4 * j + k] = sc_i * (A[3 * j + k] + Kt[j] * s->v[k]);
            M[4 * j + 3] = sc_i * Kt[j];
        }
    }
    /* exact (I | 0) for the reference */
    for (k = 0; k < 12; k++) s->P[k] = (k == 0 || k == 5 || k == 10) ? 1 : 0;
    for (j = 0; j < s->m; j++) {
        /* H^-1 (X, 1) = (K X, 1 - v^T K X), times a random sign/scale */
        mvg_real KX[3], w, sc_j = (mvg_real)(0.5 + mvg_rng_uniform(&rng));
        if (j % 4 == 3) sc_j = -sc_j;
        for (k = 0; k < 3; k++)
            KX[k] = s->K[3 * k] * s->X[3 * j] + s->K[3 * k + 1] * s->X[3 * j + 1] +
                    s->K[3 * k + 2] * s->X[3 * j + 2];
        w = 1 - (s->v[0] * KX[0] + s->v[1] * KX[1] + s->v[2] * KX[2]);
        for (k = 0; k < 3; k++) s->Xh[4 * j + k] = sc_j * KX[k];
        s->Xh[4 * j + 3] = sc_j * w;
    }
    s->pr.n_views = s->n;
    s->pr.n_points = s->m;
    s->pr.P = s->P;
    s->pr.X = s->Xh;
    s->pr.view_ok = NULL;
    s->pr.point_ok = NULL;
    s->pr.ref_view = 0;
}

/* max relative error of K parameters (k_u, s, p_u, k_v, p_v) against the
 * truth, relative to k_v */
static inline double rs_k_err(const mvg_real *K, const mvg_real *Kt)
{
    static const int idx[5] = {0, 1, 2, 4, 5};
    double e = 0;
    int k;
    for (k = 0; k < 5; k++) {
        double d = fabs((double)K[idx[k]] - (double)Kt[idx[k]]) / (double)Kt[4];
        if (d > e || d != d) e = d;
    }
    return e;
}

#endif

/* tests/test_kan_daq.c - Euclidean upgrading by the dual absolute quadric,
 * Kanatani §4.3-4.4, Appendix A: per-view f, u0, v0 from a projective
 * reconstruction P_k H0, H0^-1 X of a true scene. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/daq.h"
#include "mvg/synth.h"
#include "mvg/horn.h"
#include "mvg/lu.h"
#include "mvg/mat3.h"
#include "mvg/recon.h"

#define MV 15
#define MP 50

typedef struct dscene {
    int n, m;
    mvg_real K[9 * MV], R[9 * MV], t[3 * MV], X[3 * MP];
    mvg_obs obs[MV * MP];
    mvg_tracks tracks;
    mvg_real P[12 * MV], Xh[4 * MP], H0[16];
    mvg_projective pr;
} dscene;

static dscene S;

/* Table 2 geometry (zero skew, unit aspect), every view with its own f in
 * [700, 1500] and principal point in [300, 600] x [200, 500]; images with
 * noise sigma; the projective frame P_k = s_k K_k (R_k | t_k) H0, X~ = s_j
 * H0^-1 (X, 1) with random H0 and random signed scales. */
static void make_scene(dscene *s, int n, int m, uint64_t seed, mvg_real sigma)
{
    static mvg_real Xs[3 * MP];
    mvg_synth_options so;
    mvg_synth_scene sc;
    mvg_rng rng;
    mvg_real Hi[16];
    unsigned char buf[4096];
    mvg_arena ar;
    int k, j, i, l;
    mvg_synth_options_table2(&so);
    so.n_views = n;
    so.n_points = m;
    so.aspect = 1;
    so.skew = 0;
    memset(&sc, 0, sizeof sc);
    sc.R = s->R;
    sc.t = s->t;
    sc.X = Xs;
    sc.obs = s->obs;
    mvg_rng_seed(&rng, seed);
    assert_ok(mvg_synth_generate(&so, &rng, &sc));
    s->n = n;
    s->m = m;
    memcpy(s->X, Xs, sizeof(mvg_real) * 3 * (size_t)m);
    for (k = 0; k < n; k++) {
        mvg_real *K = s->K + 9 * k, f = mvg_rng_range(&rng, 700, 1500);
        for (l = 0; l < 9; l++) K[l] = 0;
        K[0] = K[4] = f;
        K[2] = mvg_rng_range(&rng, 300, 600);
        K[5] = mvg_rng_range(&rng, 200, 500);
        K[8] = 1;
    }
    for (k = 0; k < n; k++)
        for (j = 0; j < m; j++) {
            mvg_real c[3], *K = s->K + 9 * k;
            mvg_obs *o = &s->obs[k * m + j];
            mvg_mul3v(s->R + 9 * k, s->X + 3 * j, c);
            for (i = 0; i < 3; i++) c[i] += s->t[3 * k + i];
            o->view = k;
            o->track = j;
            o->x = (K[0] * c[0] + K[2] * c[2]) / c[2] + sigma * mvg_rng_gauss(&rng);
            o->y = (K[4] * c[1] + K[5] * c[2]) / c[2] + sigma * mvg_rng_gauss(&rng);
        }
    s->tracks.n_views = n;
    s->tracks.n_tracks = m;
    s->tracks.n_obs = n * m;
    s->tracks.obs = s->obs;
    /* random H0 (well away from singular) */
    tu_rand_mat(&rng, 4, 4, s->H0, 4);
    for (i = 0; i < 4; i++) s->H0[5 * i] += 2;
    mvg_arena_init(&ar, buf, sizeof buf);
    assert_ok(mvg_lu_inverse(4, s->H0, 4, Hi, 4, &ar));
    for (k = 0; k < n; k++) {
        mvg_real E[12], sk = mvg_rng_range(&rng, MVG_R(0.5), MVG_R(2.0)) * ((k % 3) ? 1 : -1);
        mvg_real *K = s->K + 9 * k;
        for (i = 0; i < 3; i++) {
            for (l = 0; l < 3; l++)
                E[4 * i + l] = K[3 * i] * s->R[9 * k + l] + K[3 * i + 1] * s->R[9 * k + 3 + l] +
                               K[3 * i + 2] * s->R[9 * k + 6 + l];
            E[4 * i + 3] = K[3 * i] * s->t[3 * k] + K[3 * i + 1] * s->t[3 * k + 1] +
                           K[3 * i + 2] * s->t[3 * k + 2];
        }
        for (i = 0; i < 3; i++)
            for (l = 0; l < 4; l++)
                s->P[12 * k + 4 * i + l] =
                    sk * (E[4 * i] * s->H0[l] + E[4 * i + 1] * s->H0[4 + l] +
                          E[4 * i + 2] * s->H0[8 + l] + E[4 * i + 3] * s->H0[12 + l]);
    }
    for (j = 0; j < m; j++) {
        mvg_real sj = mvg_rng_range(&rng, MVG_R(0.5), MVG_R(2.0)) * ((j % 4) ? 1 : -1);
        const mvg_real *X = s->X + 3 * j;
        for (i = 0; i < 4; i++)
            s->Xh[4 * j + i] = sj * (Hi[4 * i] * X[0] + Hi[4 * i + 1] * X[1] + Hi[4 * i + 2] * X[2] +
                                     Hi[4 * i + 3]);
    }
    s->pr.n_views = n;
    s->pr.n_points = m;
    s->pr.P = s->P;
    s->pr.X = s->Xh;
    s->pr.view_ok = NULL;
    s->pr.point_ok = NULL;
    s->pr.ref_view = 0;
}

typedef struct dout {
    mvg_real K[9 * MV], R[9 * MV], t[3 * MV], X[3 * MP];
    unsigned char vok[MV], pok[MP];
    mvg_daq_result r;
} dout;

static void out_init(dout *d, int n, int m)
{
    memset(d, 0x5A, sizeof *d);
    d->r.n_views = n;
    d->r.n_points = m;
    d->r.K = d->K;
    d->r.R = d->R;
    d->r.t = d->t;
    d->r.X = d->X;
    d->r.view_ok = d->vok;
    d->r.point_ok = d->pok;
}

/* max relative error of f, u0, v0 (relative to f) over the views */
static double k_err(const dscene *s, const dout *d)
{
    double e = 0;
    int k;
    for (k = 0; k < s->n; k++) {
        const mvg_real *K = d->K + 9 * k, *Kt = s->K + 9 * k;
        double f = (double)Kt[0];
        double a = fabs((double)K[0] - f) / f, b = fabs((double)K[4] - f) / f;
        double c = fabs((double)K[2] - (double)Kt[2]) / f, g = fabs((double)K[5] - (double)Kt[5]) / f;
        if (a > e) e = a;
        if (b > e) e = b;
        if (c > e) e = c;
        if (g > e) e = g;
        if (K[1] != 0 || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1) e = 1e300;
    }
    return e;
}

/* shape error: Horn (proper rotation + scale) of the output onto the truth,
 * RMS relative to the RMS spread of the true points; pose errors too. */
static double shape_err(const dscene *s, const dout *d, double *rot_err, double *t_err)
{
    unsigned char buf[8192];
    mvg_arena ar;
    mvg_real Ra[9], ta[3], sc, rms, c[3] = {0, 0, 0}, spread = 0;
    double er = 0, et = 0, tn = 0;
    int j, k, i;
    mvg_arena_init(&ar, buf, sizeof buf);
    for (j = 0; j < s->m; j++) assert_int_equal(d->pok[j], 1);
    /* B = s Ra A + ta with A = output, B = truth */
    assert_ok(mvg_horn_align(s->m, d->X, 3, s->X, 3, MVG_HORN_SCALE, Ra, ta, &sc, &rms, &ar));
    for (j = 0; j < s->m; j++)
        for (i = 0; i < 3; i++) c[i] += s->X[3 * j + i] / (mvg_real)s->m;
    for (j = 0; j < s->m; j++)
        for (i = 0; i < 3; i++) spread += (s->X[3 * j + i] - c[i]) * (s->X[3 * j + i] - c[i]);
    spread = MVG_M(sqrt)(spread / (mvg_real)s->m);
    /* camera k: R_out = R_true Ra, t_out = (R_true ta + t_true) / sc */
    for (k = 0; k < s->n; k++) {
        mvg_real RR[9], y[3];
        assert_int_equal(d->vok[k], 1);
        mvg_mul3(s->R + 9 * k, Ra, RR);
        for (i = 0; i < 9; i++) {
            double e = fabs((double)(RR[i] - d->R[9 * k + i]));
            if (e > er) er = e;
        }
        mvg_mul3v(s->R + 9 * k, ta, y);
        for (i = 0; i < 3; i++) {
            double e = fabs((double)((y[i] + s->t[3 * k + i]) / sc - d->t[3 * k + i]));
            if (e > et) et = e;
            tn += fabs((double)d->t[3 * k + i]);
        }
    }
    if (rot_err) *rot_err = er;
    if (t_err) *t_err = et / (tn / (3.0 * s->n));
    return (double)rms / (double)spread;
}

static void test_noise_free(void **state)
{
    uint64_t seed;
    int mirrored[2] = {0, 0};
    (void)state;
    for (seed = 1; seed <= 8; seed++) {
        dout d;
        mvg_daq_report rep;
        tu_arena ta;
        double ke, se, re, te;
        make_scene(&S, MV, MP, seed, 0);
        out_init(&d, MV, MP);
        tu_arena_open(&ta, mvg_daq_workspace(MV, MP));
        assert_ok(mvg_daq_upgrade(&S.pr, &S.tracks, NULL, &d.r, &rep, &ta.a));
        tu_arena_close(&ta, 0);
        ke = k_err(&S, &d);
        se = shape_err(&S, &d, &re, &te);
        printf("seed %d: %d passes (term %d), J_med %.2e -> %.2e, K rel err %.2e, shape %.2e, "
               "R %.2e, t %.2e, mirrored %d, omega_eig[3]/[2] %.1e, rms %.2e px\n",
               (int)seed, rep.iterations, rep.termination, (double)rep.initial_criterion,
               (double)rep.final_criterion, ke, se, re, te, rep.mirrored,
               (double)(rep.omega_eig[3] / rep.omega_eig[2]), (double)rep.rms);
        /* measured: about 400 MVG_EPS for K and R, 1000 for t, 80 for the
         * shape, in double and float alike */
        assert_le(ke, TOL(2000));
        assert_le(se, TOL(500));
        assert_le(re, TOL(2000));
        assert_le(te, TOL(5000));
        assert_le(rep.rms, TOL(100) * 1000);
        assert_true(rep.polished);
        assert_int_equal(rep.depth_sign_sum, MV * MP);
        assert_int_equal(rep.n_views_used, MV);
        mirrored[rep.mirrored]++;
        assert_true(rep.termination == MVG_DAQ_CONVERGED || rep.termination == MVG_DAQ_STALLED);
    }
    printf("mirror removed in %d of 8 scenes\n", mirrored[1]);
    assert_true(mirrored[0] > 0 && mirrored[1] > 0);
}

/* The paper's iteration alone (no polish): with every principal point at
 * its start value and only f varying, Omega fits (64)-(67) exactly in the
 * first pass (K_cur^-1 K_true = diag(a, a, 1)) and K follows from (76). */
static void test_paper_iteration_f_only(void **state)
{
    dout d;
    mvg_daq_report rep;
    mvg_daq_options o;
    tu_arena ta;
    int k, j;
    (void)state;
    make_scene(&S, MV, MP, 21, 0);
    /* move every view's principal point to (450, 350): re-image */
    for (k = 0; k < MV; k++) {
        mvg_real *K = S.K + 9 * k, du = 450 - K[2], dv = 350 - K[5];
        for (j = 0; j < 4; j++) {
            S.P[12 * k + j] += du * S.P[12 * k + 8 + j];
            S.P[12 * k + 4 + j] += dv * S.P[12 * k + 8 + j];
        }
        K[2] = 450;
        K[5] = 350;
        for (j = 0; j < MP; j++) {
            S.obs[k * MP + j].x += du;
            S.obs[k * MP + j].y += dv;
        }
    }
    mvg_daq_options_default(&o);
    o.u0 = 450;
    o.v0 = 350;
    o.polish = 0;
    out_init(&d, MV, MP);
    tu_arena_open(&ta, mvg_daq_workspace(MV, MP));
    assert_ok(mvg_daq_upgrade(&S.pr, &S.tracks, &o, &d.r, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    printf("A.4 alone, f only: %d passes, J_med %.2e, K rel err %.2e\n", rep.iterations,
           (double)rep.final_criterion, k_err(&S, &d));
    assert_int_equal(rep.polished, 0);
    assert_le(k_err(&S, &d), TOL(2000));
    assert_le(shape_err(&S, &d, NULL, NULL), TOL(500));
}

/* Noise: a projective reconstruction of the noisy images (Hartley's
 * sequential stage 1), then DAQ; mean K error over scenes ~ linear in sigma. */
static void test_noise_linear(void **state)
{
    static const double sig[3] = {0.25, 0.5, 1.0};
    double e[3];
    int si;
    (void)state;
    for (si = 0; si < 3; si++) {
        uint64_t seed;
        double sum = 0;
        for (seed = 31; seed < 35; seed++) {
            static mvg_real P[12 * MV], X[4 * MP];
            unsigned char vok[MV], pok[MP];
            mvg_projective pr;
            mvg_recon_projective_report prep;
            mvg_daq_report rep;
            dout d;
            tu_arena ta;
            size_t need;
            make_scene(&S, MV, MP, seed, (mvg_real)sig[si]);
            pr.n_views = MV;
            pr.n_points = MP;
            pr.P = P;
            pr.X = X;
            pr.view_ok = vok;
            pr.point_ok = pok;
            need = mvg_recon_projective_workspace(&S.tracks, NULL);
            if (mvg_daq_workspace(MV, MP) > need) need = mvg_daq_workspace(MV, MP);
            tu_arena_open(&ta, need);
            assert_ok(mvg_recon_projective(&S.tracks, NULL, &pr, NULL, &prep, &ta.a));
            out_init(&d, MV, MP);
            assert_ok(mvg_daq_upgrade(&pr, &S.tracks, NULL, &d.r, &rep, &ta.a));
            tu_arena_close(&ta, 0);
            assert_int_equal(rep.depth_sign_sum, MV * MP);
            sum += k_err(&S, &d);
        }
        e[si] = sum / 4;
        printf("sigma %.2f px: mean max relative K error %.3e (%.3e per px)\n", sig[si], e[si],
               e[si] / sig[si]);
    }
    /* doubling sigma doubles the error (within the scatter of 4 scenes) */
    assert_true(e[1] / e[0] > 1.5 && e[1] / e[0] < 2.6);
    assert_true(e[2] / e[1] > 1.5 && e[2] / e[1] < 2.6);
    assert_le(e[2], 0.05);
}

static int all_5a(const dout *d)
{
    const unsigned char *p = (const unsigned char *)d->K;
    size_t i, n = (size_t)((const unsigned char *)&d->r - p);
    for (i = 0; i < n; i++)
        if (p[i] != 0x5A) return 0;
    return 1;
}

static void test_bad_input(void **state)
{
    dout d;
    tu_arena ta;
    mvg_daq_options o;
    mvg_projective pr;
    mvg_tracks t;
    mvg_obs keep;
    (void)state;
    make_scene(&S, MV, MP, 3, 0);
    tu_arena_open(&ta, mvg_daq_workspace(MV, MP));
    out_init(&d, MV, MP);
    assert_status(mvg_daq_upgrade(NULL, NULL, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg_daq_upgrade(&S.pr, NULL, NULL, NULL, NULL, &ta.a), MVG_EINVAL);
    assert_status(mvg_daq_upgrade(&S.pr, NULL, NULL, &d.r, NULL, NULL), MVG_EINVAL);
    d.r.n_points = MP - 1;
    assert_status(mvg_daq_upgrade(&S.pr, NULL, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    d.r.n_points = MP;
    d.r.X = NULL;
    assert_status(mvg_daq_upgrade(&S.pr, NULL, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    d.r.X = d.X;
    pr = S.pr;
    pr.ref_view = MV;
    assert_status(mvg_daq_upgrade(&pr, NULL, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    S.P[12 * 4 + 7] = (mvg_real)NAN;
    assert_status(mvg_daq_upgrade(&S.pr, NULL, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    S.P[12 * 4 + 7] = 1;
    S.Xh[4 * 9 + 2] = (mvg_real)INFINITY;
    assert_status(mvg_daq_upgrade(&S.pr, NULL, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    S.Xh[4 * 9 + 2] = 1;
    keep = S.obs[17];
    S.obs[17].y = (mvg_real)NAN;
    assert_status(mvg_daq_upgrade(&S.pr, &S.tracks, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    S.obs[17] = keep;
    S.obs[17].track = MP;
    assert_status(mvg_daq_upgrade(&S.pr, &S.tracks, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    S.obs[17] = keep;
    t = S.tracks;
    t.n_views = MV - 1;
    assert_status(mvg_daq_upgrade(&S.pr, &t, NULL, &d.r, NULL, &ta.a), MVG_EINVAL);
    mvg_daq_options_default(&o);
    o.f0 = 0;
    assert_status(mvg_daq_upgrade(&S.pr, NULL, &o, &d.r, NULL, &ta.a), MVG_EINVAL);
    mvg_daq_options_default(&o);
    o.max_iter = 0;
    assert_status(mvg_daq_upgrade(&S.pr, NULL, &o, &d.r, NULL, &ta.a), MVG_EINVAL);
    mvg_daq_options_default(&o);
    o.tol = (mvg_real)NAN;
    assert_status(mvg_daq_upgrade(&S.pr, NULL, &o, &d.r, NULL, &ta.a), MVG_EINVAL);
    assert_true(all_5a(&d));
    tu_arena_close(&ta, 0);
}

/* fewer than 3 estimated views; cameras spanning 3 dimensions only */
static void test_degenerate(void **state)
{
    dout d;
    tu_arena ta;
    mvg_projective pr;
    unsigned char vok[MV];
    mvg_daq_report rep;
    int k, l;
    (void)state;
    make_scene(&S, MV, MP, 4, 0);
    tu_arena_open(&ta, mvg_daq_workspace(MV, MP));
    out_init(&d, MV, MP);
    pr = S.pr;
    pr.n_views = 2;
    d.r.n_views = 2;
    assert_status(mvg_daq_upgrade(&pr, NULL, NULL, &d.r, &rep, &ta.a), MVG_EDEGENERATE);
    d.r.n_views = MV;
    memset(vok, 0, sizeof vok);
    vok[3] = vok[8] = 1;
    pr = S.pr;
    pr.view_ok = vok;
    assert_status(mvg_daq_upgrade(&pr, &S.tracks, NULL, &d.r, &rep, &ta.a), MVG_EDEGENERATE);
    /* every camera with the same centre (last column 0): K R (I | 0) H0
     * spans 3 dimensions of the 4 */
    for (k = 0; k < MV; k++)
        for (l = 0; l < 3; l++) {
            int i;
            for (i = 0; i < 4; i++) S.P[12 * k + 4 * l + i] = 0;
            S.P[12 * k + 4 * l + l] = (mvg_real)(1 + k) + (mvg_real)l * (mvg_real)(k % 3);
        }
    assert_status(mvg_daq_upgrade(&S.pr, NULL, NULL, &d.r, &rep, &ta.a), MVG_EDEGENERATE);
    assert_true(all_5a(&d));
    tu_arena_close(&ta, 0);
}

/* one byte short (and a few smaller sizes): MVG_ENOMEM, nothing written,
 * the arena given back */
static void test_workspace(void **state)
{
    size_t need = mvg_daq_workspace(MV, MP), sizes[4], i;
    (void)state;
    make_scene(&S, MV, MP, 5, 0);
    sizes[0] = 0;
    sizes[1] = need / 3;
    sizes[2] = need / 2;
    sizes[3] = need - 1;
    for (i = 0; i < 4; i++) {
        dout d;
        tu_arena ta;
        mvg_daq_report rep;
        memset(&rep, 0x77, sizeof rep);
        tu_arena_open(&ta, sizes[i]);
        out_init(&d, MV, MP);
        assert_status(mvg_daq_upgrade(&S.pr, &S.tracks, NULL, &d.r, &rep, &ta.a), MVG_ENOMEM);
        assert_true(all_5a(&d));
        tu_arena_close(&ta, 0);
    }
    {
        size_t mneed = mvg_daq_motion_workspace(MV, MP);
        dout d;
        tu_arena ta;
        tu_arena_open(&ta, mneed - 1);
        out_init(&d, MV, MP);
        assert_status(mvg_daq_motion(&S.pr, &S.tracks, S.H0, S.K, 9, &d.r, NULL, &ta.a), MVG_ENOMEM);
        assert_true(all_5a(&d));
        tu_arena_close(&ta, 0);
    }
    assert_true(mvg_daq_workspace(0, 5) == 0);
}

static int stop_at_2(void *u, int it, mvg_real j)
{
    (void)j;
    (*(int *)u)++;
    return it >= 2;
}

/* the iteration cap: MVG_ENOCONV with the best pass written; the
 * callback stop: MVG_ECALLBACK, nothing written */
static void test_cap_and_callback(void **state)
{
    dout d;
    tu_arena ta;
    mvg_daq_options o;
    mvg_daq_report rep;
    int calls = 0;
    (void)state;
    make_scene(&S, MV, MP, 6, 0);
    tu_arena_open(&ta, mvg_daq_workspace(MV, MP));
    mvg_daq_options_default(&o);
    o.max_iter = 2;
    o.polish = 0;
    out_init(&d, MV, MP);
    assert_status(mvg_daq_upgrade(&S.pr, &S.tracks, &o, &d.r, &rep, &ta.a), MVG_ENOCONV);
    assert_int_equal(rep.termination, MVG_DAQ_MAX_ITER);
    assert_int_equal(rep.iterations, 2);
    assert_true(rep.final_criterion < rep.initial_criterion);
    assert_true(d.vok[0] == 1 && d.K[8] == 1 && d.K[0] > 0);
    mvg_daq_options_default(&o);
    o.progress = stop_at_2;
    o.progress_user = &calls;
    out_init(&d, MV, MP);
    assert_status(mvg_daq_upgrade(&S.pr, &S.tracks, &o, &d.r, &rep, &ta.a), MVG_ECALLBACK);
    assert_int_equal(calls, 2);
    assert_true(all_5a(&d));
    tu_arena_close(&ta, 0);
}

/* A.5-A.6 alone with the true H = H0^-1 and true K: the truth comes back
 * (in the reference frame), and a bad K is refused */
static void test_motion(void **state)
{
    dout d;
    tu_arena ta;
    mvg_real Hi[16], Kbad[9];
    unsigned char buf[4096];
    mvg_arena ar;
    int mir = -1;
    (void)state;
    make_scene(&S, MV, MP, 7, 0);
    mvg_arena_init(&ar, buf, sizeof buf);
    assert_ok(mvg_lu_inverse(4, S.H0, 4, Hi, 4, &ar));
    tu_arena_open(&ta, mvg_daq_motion_workspace(MV, MP));
    out_init(&d, MV, MP);
    assert_ok(mvg_daq_motion(&S.pr, &S.tracks, Hi, S.K, 9, &d.r, &mir, &ta.a));
    assert_int_equal(mir, 0);
    assert_le(k_err(&S, &d), 0);
    assert_le(shape_err(&S, &d, NULL, NULL), TOL(500));
    memcpy(Kbad, S.K, sizeof Kbad);
    Kbad[7] = 1;
    out_init(&d, MV, MP);
    assert_status(mvg_daq_motion(&S.pr, &S.tracks, Hi, Kbad, 0, &d.r, &mir, &ta.a), MVG_EINVAL);
    assert_status(mvg_daq_motion(&S.pr, &S.tracks, Hi, S.K, 3, &d.r, &mir, &ta.a), MVG_EINVAL);
    assert_true(all_5a(&d));
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noise_free),
        cmocka_unit_test(test_paper_iteration_f_only),
        cmocka_unit_test(test_noise_linear),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_workspace),
        cmocka_unit_test(test_cap_and_callback),
        cmocka_unit_test(test_motion),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

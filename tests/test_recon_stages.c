/* tests/test_recon_stages.c - the stages of Hartley's reconstruction, each
 * on noise-free synthetic data (mvg/recon.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"

/* tolerance for "recovers the truth": 1e-8 relative in double, scaled by
 * the precision in float */
#define REC_TOL (sizeof(mvg_real) == 8 ? 1e-8 : 1e-8 * (double)MVG_EPS / 2.22e-16 * 30)

static rs_scene S;

/* ------------------------------------------------------------ stage 3 */

static void test_k_from_plane(void **state)
{
    mvg_synth_options o;
    mvg_recon_kinf_info info;
    mvg_real K[9], vbad[3];
    tu_arena ta;
    size_t need, high;
    int k;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 11, MVG_R(1e-3));
    need = mvg_recon_k_from_plane_workspace(S.n);
    tu_arena_open(&ta, need);
    assert_ok(mvg_recon_k_from_plane(&S.pr, S.v, K, &info, &ta.a));
    assert_le(rs_k_err(K, S.K), REC_TOL);
    assert_near(K[3], 0, 0);
    assert_near(K[8], 1, 0);
    assert_int_equal(info.n_used, S.n - 1);
    assert_le(info.null_ratio, 1e-6);
    high = mvg_arena_high_water(&ta.a);
    tu_arena_close(&ta, 0);

    /* one byte short: ENOMEM, K untouched */
    tu_arena_open(&ta, high - 1);
    for (k = 0; k < 9; k++) K[k] = 7;
    assert_status(mvg_recon_k_from_plane(&S.pr, S.v, K, &info, &ta.a), MVG_ENOMEM);
    assert_near(K[0], 7, 0);
    tu_arena_close(&ta, 0);

    tu_arena_open(&ta, need);
    /* a plane far from the true one: C is not K K^T; either not positive
     * definite, or a K far from the truth */
    vbad[0] = S.v[0] + MVG_R(3e-3);
    vbad[1] = S.v[1] - MVG_R(2e-3);
    vbad[2] = S.v[2] + MVG_R(1e-1);
    {
        mvg_status st = mvg_recon_k_from_plane(&S.pr, vbad, K, &info, &ta.a);
        assert_true(st == MVG_ENOTPD || (st == MVG_OK && rs_k_err(K, S.K) > 1e-3));
    }
    /* two views only: degenerate (§8 needs three) */
    S.pr.n_views = 2;
    assert_status(mvg_recon_k_from_plane(&S.pr, S.v, K, &info, &ta.a), MVG_EDEGENERATE);
    S.pr.n_views = S.n;
    /* a view left out is simply not used */
    {
        unsigned char ok[RS_MAXV];
        memset(ok, 1, sizeof ok);
        ok[3] = 0;
        S.P[12 * 3] = (mvg_real)NAN;      /* not read */
        S.pr.view_ok = ok;
        assert_ok(mvg_recon_k_from_plane(&S.pr, S.v, K, &info, &ta.a));
        assert_int_equal(info.n_used, S.n - 2);
        assert_le(rs_k_err(K, S.K), REC_TOL);
        S.pr.view_ok = NULL;
        assert_status(mvg_recon_k_from_plane(&S.pr, S.v, K, &info, &ta.a), MVG_EINVAL);
    }
    rs_make(&S, &o, 11, MVG_R(1e-3));
    S.P[1] = MVG_R(0.5);                    /* reference not (I | 0) */
    assert_status(mvg_recon_k_from_plane(&S.pr, S.v, K, &info, &ta.a), MVG_EINVAL);
    assert_status(mvg_recon_k_from_plane(NULL, S.v, K, &info, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

/* Table 1 set-up: the minimum of three views */
static void test_k_from_plane_three_views(void **state)
{
    mvg_synth_options o;
    mvg_real K[9];
    tu_arena ta;
    (void)state;
    mvg_synth_options_table1(&o);
    rs_make(&S, &o, 5, MVG_R(2e-4));
    tu_arena_open(&ta, mvg_recon_k_from_plane_workspace(S.n));
    assert_ok(mvg_recon_k_from_plane(&S.pr, S.v, K, NULL, &ta.a));
    assert_le(rs_k_err(K, S.K), REC_TOL * 10);
    tu_arena_close(&ta, 0);
}

/* §8.1: the plane from parallel lines and from a distance ratio */
static void test_affine_information(void **state)
{
    mvg_synth_options o;
    mvg_real Y[12], v[3], K[9];
    tu_arena ta;
    int q, k;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 12, MVG_R(1e-3));
    tu_arena_open(&ta, mvg_size_add(mvg_size_add(mvg_recon_affine_workspace(),
                                                 mvg_recon_plane_from_points_workspace(3)),
                                    mvg_recon_k_from_plane_workspace(S.n)));
    /* scene points Xa, Xa + d, Xb, Xb + 2 d (two parallel lines), mapped by
     * H^-1 into the projective frame; three directions d */
    for (q = 0; q < 3; q++) {
        mvg_real E[4][3], Pp[4][4], d[3] = {0, 0, 0};
        int e;
        d[q] = 1;
        d[(q + 1) % 3] = MVG_R(0.3);
        for (k = 0; k < 3; k++) {
            E[0][k] = S.X[k];
            E[1][k] = S.X[k] + d[k];
            E[2][k] = S.X[3 + k];
            E[3][k] = S.X[3 + k] + 2 * d[k];
        }
        for (e = 0; e < 4; e++) {
            mvg_real KX[3];
            for (k = 0; k < 3; k++)
                KX[k] = S.K[3 * k] * E[e][0] + S.K[3 * k + 1] * E[e][1] + S.K[3 * k + 2] * E[e][2];
            for (k = 0; k < 3; k++) Pp[e][k] = KX[k];
            Pp[e][3] = 1 - (S.v[0] * KX[0] + S.v[1] * KX[1] + S.v[2] * KX[2]);
        }
        if (q < 2) {
            assert_ok(mvg_recon_vanishing_parallel(Pp[0], Pp[1], Pp[2], Pp[3], Y + 4 * q, &ta.a));
        } else {
            /* O = E0, A = E0 + d, B = E0 + 3 d: |OA| / |OB| = 1 / 3 */
            mvg_real B[4];
            {
                mvg_real Eb[3], KX[3];
                for (k = 0; k < 3; k++) Eb[k] = E[0][k] + 3 * d[k];
                for (k = 0; k < 3; k++)
                    KX[k] = S.K[3 * k] * Eb[0] + S.K[3 * k + 1] * Eb[1] + S.K[3 * k + 2] * Eb[2];
                for (k = 0; k < 3; k++) B[k] = KX[k];
                B[3] = 1 - (S.v[0] * KX[0] + S.v[1] * KX[1] + S.v[2] * KX[2]);
            }
            assert_ok(mvg_recon_vanishing_ratio(Pp[0], Pp[1], B, 1, 3, Y + 4 * q));
        }
    }
    assert_ok(mvg_recon_plane_from_points(3, Y, v, &ta.a));
    /* the vanishing points are intersections of nearly parallel rays in
     * pixel units: 1e-6 relative in double; float keeps ~3 digits of
     * (1 - v.K X), so v only to ~20% (said, not hidden) */
    if (sizeof(mvg_real) != 8) print_message("float build: plane from §8.1 checked to 20%% only\n");
    for (k = 0; k < 3; k++)
        assert_near(v[k], S.v[k], (sizeof(mvg_real) == 8 ? 1e-6 : 0.2) * fabs((double)S.v[k]));
    assert_ok(mvg_recon_k_from_plane(&S.pr, v, K, NULL, &ta.a));
    assert_le(rs_k_err(K, S.K), sizeof(mvg_real) == 8 ? 1e-6 : 5e-2);
    /* degenerate input */
    assert_status(mvg_recon_vanishing_parallel(Y, Y, Y + 4, Y + 8, Y + 8, &ta.a),
                  MVG_EDEGENERATE);
    assert_status(mvg_recon_plane_from_points(2, Y, v, &ta.a), MVG_EDEGENERATE);
    {
        mvg_real Z[12];
        for (k = 0; k < 4; k++) {
            Z[k] = Y[k];
            Z[4 + k] = Y[4 + k];
            Z[8 + k] = Y[k] + Y[4 + k];         /* collinear */
        }
        assert_status(mvg_recon_plane_from_points(3, Z, v, &ta.a), MVG_EDEGENERATE);
    }
    tu_arena_close(&ta, 0);
}


/* ------------------------------------------------------------ stage 2 */

/* The LP plane, seen in the true Euclidean frame, must not cut the convex
 * hull of the points (and of the cameras) - Hartley §9.  In the Euclidean
 * frame the plane (v', 1) of the projective frame is (K^T (v' - v), 1). */
static void check_quasi_affine(const rs_scene *s, const mvg_real vq[3], int chosen)
{
    mvg_real a[3], d[3];
    int j, i, k, sp = 0, sc = 0;
    for (k = 0; k < 3; k++) d[k] = vq[k] - s->v[k];
    for (k = 0; k < 3; k++) a[k] = s->K[k] * d[0] + s->K[3 + k] * d[1] + s->K[6 + k] * d[2];
    for (j = 0; j < s->m; j++) {
        double g = (double)(a[0] * s->X[3 * j] + a[1] * s->X[3 * j + 1] + a[2] * s->X[3 * j + 2]) + 1;
        int sg = g > 0 ? 1 : -1;
        if (j == 0) sp = sg;
        assert_int_equal(sg, sp);
    }
    for (i = 0; i < s->n; i++) {
        const mvg_real *R = s->R + 9 * i, *t = s->t + 3 * i;
        double C[3], g;
        int sg;
        for (k = 0; k < 3; k++)
            C[k] = -((double)R[k] * t[0] + (double)R[3 + k] * t[1] + (double)R[6 + k] * t[2]);
        g = a[0] * C[0] + a[1] * C[1] + a[2] * C[2] + 1;
        sg = g > 0 ? 1 : -1;
        if (i == 0) sc = sg;
        assert_int_equal(sg, sc);
    }
    if (chosen == 0) assert_int_equal(sp, sc);
    else assert_int_equal(sp, -sc);
}

static void test_quasi_affine(void **state)
{
    mvg_synth_options o;
    mvg_recon_cheiral_report rep;
    mvg_real v[3];
    tu_arena ta;
    size_t need;
    uint64_t seed;
    (void)state;
    mvg_synth_options_table2(&o);
    for (seed = 20; seed < 26; seed++) {
        rs_make(&S, &o, seed, MVG_R(2e-3));
        need = mvg_recon_quasi_affine_workspace(S.n, S.m, S.tracks.n_obs);
        tu_arena_open(&ta, need);
        assert_ok(mvg_recon_quasi_affine(&S.tracks, &S.pr, v, &rep, &ta.a));
        tu_arena_close(&ta, 0);
        assert_int_equal(rep.n_sign_conflicts, 0);
        assert_true(rep.feasible[rep.chosen]);
        assert_true(rep.margin[rep.chosen] > 0);
        assert_int_equal(rep.n_rows, S.n + S.m);
        check_quasi_affine(&S, v, rep.chosen);
        /* the points were normalized and signed: all w_ij > 0 */
        {
            int k;
            for (k = 0; k < S.tracks.n_obs; k++) {
                const mvg_real *P = S.P + 12 * S.obs[k].view, *X = S.Xh + 4 * S.obs[k].track;
                assert_true(P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3] > 0);
            }
        }
    }
    /* Table 1 set-up: three views */
    mvg_synth_options_table1(&o);
    rs_make(&S, &o, 3, MVG_R(2e-4));
    tu_arena_open(&ta, mvg_recon_quasi_affine_workspace(S.n, S.m, S.tracks.n_obs));
    assert_ok(mvg_recon_quasi_affine(&S.tracks, &S.pr, v, &rep, &ta.a));
    check_quasi_affine(&S, v, rep.chosen);
    /* bad input */
    S.tracks.n_views = 2;
    assert_status(mvg_recon_quasi_affine(&S.tracks, &S.pr, v, &rep, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

/* One point moved behind the reference camera (in front of the cameras
 * across the scene): its depths disagree in sign whatever eps, eta, so
 * no plane suits it.  It is left out of the inequalities (7), and the
 * plane still bounds the other points and the cameras. */
static void test_quasi_affine_conflict(void **state)
{
    static rs_scene T;
    mvg_synth_options o;
    mvg_recon_cheiral_report rep;
    mvg_real v[3], Xb[3] = {MVG_R(0.1), MVG_R(0.05), MVG_R(-1.0)}, KX[3];
    tu_arena ta;
    int k;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 21, MVG_R(2e-3));
    for (k = 0; k < 3; k++) KX[k] = S.K[3 * k] * Xb[0] + S.K[3 * k + 1] * Xb[1] + S.K[3 * k + 2] * Xb[2];
    for (k = 0; k < 3; k++) S.Xh[k] = KX[k];
    S.Xh[3] = 1 - (S.v[0] * KX[0] + S.v[1] * KX[1] + S.v[2] * KX[2]);
    tu_arena_open(&ta, mvg_recon_quasi_affine_workspace(S.n, S.m, S.tracks.n_obs));
    assert_ok(mvg_recon_quasi_affine(&S.tracks, &S.pr, v, &rep, &ta.a));
    tu_arena_close(&ta, 0);
    assert_true(rep.n_sign_conflicts > 0);
    assert_int_equal(rep.n_conflict_points, 1);
    assert_int_equal(rep.n_rows, S.n + S.m - 1);
    /* the other points and the cameras are on one side of the plane */
    T = S;
    memmove(T.X, T.X + 3, 3 * (size_t)(T.m - 1) * sizeof(mvg_real));
    T.m--;
    check_quasi_affine(&T, v, rep.chosen);
}

/* ------------------------------------------------------ stages 5 and 4 */

/* The Euclidean reconstruction must equal the truth up to one scale (both
 * have view 0 at the origin with R = I). */
static void check_euclidean(const rs_scene *s, const mvg_euclidean *e, double tol)
{
    double num = 0, den = 0, sc;
    int i, j, k;
    for (j = 0; j < s->m; j++)
        for (k = 0; k < 3; k++) {
            num += (double)e->X[3 * j + k] * (double)s->X[3 * j + k];
            den += (double)s->X[3 * j + k] * (double)s->X[3 * j + k];
        }
    sc = num / den;
    assert_true(sc > 0);
    for (j = 0; j < s->m; j++)
        for (k = 0; k < 3; k++)
            assert_near(e->X[3 * j + k] / sc, s->X[3 * j + k], tol);
    for (i = 0; i < s->n; i++) {
        for (k = 0; k < 9; k++) assert_near(e->R[9 * i + k], s->R[9 * i + k], tol);
        for (k = 0; k < 3; k++) assert_near(e->t[3 * i + k] / sc, s->t[3 * i + k], tol);
    }
    assert_le(rs_k_err(e->K, s->K), tol);
}

static void test_p2e(void **state)
{
    mvg_synth_options o;
    mvg_recon_p2e_options po;
    mvg_recon_p2e_report rep;
    mvg_real K[9], v[3];
    tu_arena ta;
    int k, flags;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 31, MVG_R(1e-3));
    tu_arena_open(&ta, mvg_recon_p2e_workspace(S.n));
    /* from a start 5% off in K and 10% off in v */
    for (k = 0; k < 9; k++) K[k] = S.K[k];
    K[0] *= MVG_R(1.05); K[1] += 20; K[2] -= 25; K[4] *= MVG_R(0.96); K[5] += 15;
    for (k = 0; k < 3; k++) v[k] = S.v[k] * MVG_R(1.1);
    mvg_recon_p2e_options_default(&po);
    assert_ok(mvg_recon_p2e(&S.pr, &po, K, v, &rep, &ta.a));
    assert_le(rs_k_err(K, S.K), REC_TOL);
    for (k = 0; k < 3; k++) assert_near(v[k], S.v[k], REC_TOL * 1e-3);
    assert_true(rep.final_cost < rep.initial_cost);
    assert_le(rep.final_cost, TOL(1e3));
    tu_arena_close(&ta, 0);

    /* the constraints of footnote 2, on a camera that satisfies them */
    for (flags = 1; flags <= 3; flags++) {
        o.skew = (flags & MVG_RECON_ZERO_SKEW) ? 0 : MVG_R(-50.0);
        o.aspect = (flags & MVG_RECON_SQUARE_PIXELS) ? 1 : MVG_R(0.9);
        rs_make(&S, &o, 32, MVG_R(1e-3));
        tu_arena_open(&ta, mvg_recon_p2e_workspace(S.n));
        for (k = 0; k < 9; k++) K[k] = S.K[k];
        K[0] *= MVG_R(1.03); K[1] += 7; K[2] += 10; K[4] *= MVG_R(0.98);
        for (k = 0; k < 3; k++) v[k] = S.v[k] * MVG_R(0.95);
        po.flags = flags;
        assert_ok(mvg_recon_p2e(&S.pr, &po, K, v, &rep, &ta.a));
        assert_le(rs_k_err(K, S.K), REC_TOL);
        if (flags & MVG_RECON_ZERO_SKEW) assert_true(K[1] == 0);
        if (flags & MVG_RECON_SQUARE_PIXELS) assert_true(K[0] == K[4]);
        tu_arena_close(&ta, 0);
    }
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 31, MVG_R(1e-3));
    tu_arena_open(&ta, mvg_recon_p2e_workspace(S.n));
    for (k = 0; k < 9; k++) K[k] = S.K[k];
    K[3] = 1;                                  /* not upper triangular */
    assert_status(mvg_recon_p2e(&S.pr, NULL, K, v, &rep, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);
}

static void test_search_and_upgrade(void **state)
{
    static mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];
    mvg_synth_options o;
    mvg_recon_cheiral_report crep;
    mvg_recon_search_report srep;
    mvg_recon_search_options so;
    mvg_euclidean e;
    mvg_real K[9], v[3], v0[3];
    tu_arena ta;
    size_t need;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 41, MVG_R(1e-3));
    need = mvg_recon_quasi_affine_workspace(S.n, S.m, S.tracks.n_obs);
    if (mvg_recon_search_workspace(S.n, S.m) > need) need = mvg_recon_search_workspace(S.n, S.m);
    tu_arena_open(&ta, need);
    assert_ok(mvg_recon_quasi_affine(&S.tracks, &S.pr, v0, &crep, &ta.a));
    mvg_recon_search_options_default(&so);
    assert_ok(mvg_recon_search(&S.tracks, &S.pr, v0, &so, K, v, &srep, &ta.a));
    assert_true(srep.refined >= 1);
    assert_true(srep.positive_definite >= srep.refined);
    assert_le(srep.best_cost, TOL(1e3));
    assert_le(rs_k_err(K, S.K), REC_TOL);
    so.n_sweep = -1;                      /* out of range: refused */
    assert_status(mvg_recon_search(&S.tracks, &S.pr, v0, &so, K, v, &srep, &ta.a), MVG_EINVAL);
    so.n_sweep = MVG_RECON_SEARCH_KEEP + 1;
    assert_status(mvg_recon_search(&S.tracks, &S.pr, v0, &so, K, v, &srep, &ta.a), MVG_EINVAL);
    tu_arena_close(&ta, 0);

    memset(&e, 0, sizeof e);
    e.n_views = S.n;
    e.n_points = S.m;
    e.R = R;
    e.t = t;
    e.X = X;
    tu_arena_open(&ta, mvg_recon_upgrade_workspace());
    assert_ok(mvg_recon_upgrade(&S.tracks, &S.pr, K, v, &e, &ta.a));
    tu_arena_close(&ta, 0);
    check_euclidean(&S, &e, REC_TOL * 10);

    /* the last view singular under H (left block p v^T: P H^-1 = (0 | p)):
     * MVG_ESINGULAR with nothing written, not the views before it */
    {
        static mvg_real P2[12 * RS_MAXV];
        mvg_projective p2 = S.pr;
        int i = S.n - 1, r, c, k;
        for (k = 0; k < 12 * S.n; k++) P2[k] = S.pr.P[k];
        for (r = 0; r < 3; r++)
            for (c = 0; c < 3; c++) P2[12 * i + 4 * r + c] = P2[12 * i + 4 * r + 3] * v[c];
        p2.P = P2;
        for (k = 0; k < 9 * S.n; k++) R[k] = 7;
        for (k = 0; k < 3 * S.n; k++) t[k] = 7;
        for (k = 0; k < 3 * S.m; k++) X[k] = 7;
        tu_arena_open(&ta, mvg_recon_upgrade_workspace());
        assert_status(mvg_recon_upgrade(&S.tracks, &p2, K, v, &e, &ta.a), MVG_ESINGULAR);
        tu_arena_close(&ta, 0);
        for (k = 0; k < 9 * S.n; k++) assert_true(R[k] == 7);
        for (k = 0; k < 3 * S.n; k++) assert_true(t[k] == 7);
        for (k = 0; k < 3 * S.m; k++) assert_true(X[k] == 7);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_k_from_plane),
        cmocka_unit_test(test_k_from_plane_three_views),
        cmocka_unit_test(test_affine_information),
        cmocka_unit_test(test_quasi_affine),
        cmocka_unit_test(test_quasi_affine_conflict),
        cmocka_unit_test(test_p2e),
        cmocka_unit_test(test_search_and_upgrade),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

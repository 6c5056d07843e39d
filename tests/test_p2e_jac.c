/* tests/test_p2e_jac.c - the analytic Jacobian of Hartley §7 eq. (5)
 * (src/recon/recon_p2e.c p2e_resid_jac, through mvg__p2e_resid_jac): the
 * derivative of every camera's RQ, Y = K' Q, by the triangular/orthogonal
 * split, checked column by column against central differences of the
 * residuals themselves, on a Table 2 scene (K ~ 1e3 px, v ~ 1e-3: columns
 * 1e6 apart), a Table 1 scene (cond(J) ~ 1e9), a point away from the
 * solution, a K whose k_u is negative (X's determinant negative: the
 * reflected branch of alpha), a camera scaled by -1 (det Y < 0, Q a
 * reflection), a nearly singular camera (Y of rank ~2) and a scale of 1e6
 * on one camera.  Then: the residuals equal eq. (5) recomputed here from
 * mvg_rq; a singular camera reports 1. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/qr.h"
#include "mvg/mat3.h"
#include "../src/recon/recon_internal.h"

#define NRES (6 * (RS_MAXV - 1))

static rs_scene S;

/* Central differences: error ~ h^2 |f'''| / 6 + eps |f| / h per entry,
 * smallest at h ~ eps^(1/3) (relative to the parameter's scale); the
 * total ~ eps^(2/3) relative, 4e-11 in double, 2.5e-5 in float.  The
 * tolerance is 1e3 times that, relative to the column's norm (the
 * columns are 1e6 apart in scale, so a per-column measure), against
 * errors of a sign or a factor that a wrong derivative makes (O(1)). */
static double jac_tol(void)
{
    return 1e3 * pow((double)MVG_EPS, 2.0 / 3.0);
}

/* max over columns of |J_j - D_j|_inf / |D_j|_inf; the scale of q_j for
 * the step: the larger of |q_j| and the parameter's natural unit (K's
 * entries: k_v; v_c: 1 / |row c of K|, as v^T K is dimensionless) */
static double jac_err(const mvg_projective *pr, const mvg_real q[8])
{
    static mvg_real f[NRES], fp[NRES], fm[NRES], J[8 * NRES];
    mvg_real qt[8];
    double worst = 0, he = pow((double)MVG_EPS, 1.0 / 3.0);
    int n = 6 * mvg__other_views(pr), j, r;
    tu_arena ta;
    tu_arena_open(&ta, mvg_rq_workspace(3));
    assert_int_equal(mvg__p2e_resid_jac(pr, q, f, J, &ta.a), 0);
    for (j = 0; j < 8; j++) {
        double sc, h, dmax = 0, emax = 0;
        if (j < 5) {
            sc = fabs((double)q[3]);                        /* K: k_v */
        } else {                                            /* v_c: 1 / |row c of K| */
            int c = j - 5;
            double kn = c == 0 ? sqrt((double)q[0] * q[0] + (double)q[1] * q[1] +
                                      (double)q[2] * q[2])
                      : c == 1 ? sqrt((double)q[3] * q[3] + (double)q[4] * q[4]) : 1.0;
            sc = 1.0 / kn;
        }
        if (fabs((double)q[j]) > sc) sc = fabs((double)q[j]);
        h = he * sc;
        memcpy(qt, q, sizeof qt);
        qt[j] = (mvg_real)((double)q[j] + h);
        assert_int_equal(mvg__p2e_resid_jac(pr, qt, fp, NULL, &ta.a), 0);
        h = (double)qt[j] - (double)q[j];                   /* the step taken */
        qt[j] = (mvg_real)((double)q[j] - h);
        assert_int_equal(mvg__p2e_resid_jac(pr, qt, fm, NULL, &ta.a), 0);
        h = (double)q[j] - (double)qt[j] + h;
        for (r = 0; r < n; r++) {
            double d = ((double)fp[r] - (double)fm[r]) / h;
            double e = fabs(d - (double)J[(size_t)j * n + r]);
            if (fabs(d) > dmax) dmax = fabs(d);
            if (e > emax) emax = e;
        }
        assert_true(dmax > 0);                 /* every parameter moves f */
        if (getenv("P2E_JAC_VERBOSE")) print_message("col %d err %.3g\n", j, emax / dmax);
        if (emax / dmax > worst) worst = emax / dmax;
    }
    tu_arena_close(&ta, 0);
    return worst;
}

static void scene_q(mvg_real q[8], mvg_real dk, mvg_real dv)
{
    q[0] = S.K[0] * (1 + dk);
    q[1] = S.K[1] + 10 * dk * S.K[4];
    q[2] = S.K[2] - 40 * dk * S.K[4] / 100;
    q[3] = S.K[4] * (1 - dk);
    q[4] = S.K[5] + 30 * dk * S.K[4] / 100;
    q[5] = S.v[0] * (1 + dv);
    q[6] = S.v[1] * (1 - dv);
    q[7] = S.v[2] * (1 + 2 * dv);
}

static void test_jac_table2(void **state)
{
    mvg_synth_options o;
    mvg_real q[8];
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 3, MVG_R(1e-3));
    scene_q(q, 0, 0);                                  /* at the solution */
    assert_le(jac_err(&S.pr, q), jac_tol());
    scene_q(q, MVG_R(0.05), MVG_R(0.2));               /* away from it */
    assert_le(jac_err(&S.pr, q), jac_tol());
}

static void test_jac_table1(void **state)
{
    mvg_synth_options o;
    mvg_real q[8];
    (void)state;
    mvg_synth_options_table1(&o);
    rs_make(&S, &o, 2, MVG_R(1e-3));
    scene_q(q, MVG_R(0.03), MVG_R(0.1));
    assert_le(jac_err(&S.pr, q), jac_tol());
}

/* k_u < 0: X = K^-1 K' has a negative determinant, alpha < 0 */
static void test_jac_negative_ku(void **state)
{
    mvg_synth_options o;
    mvg_real q[8];
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 4, MVG_R(1e-3));
    scene_q(q, MVG_R(0.02), MVG_R(0.1));
    q[0] = -q[0];
    assert_le(jac_err(&S.pr, q), jac_tol());
}

/* cameras scaled by -1 (det Y < 0: Q a reflection) and by 1e6 (the same
 * camera, eq. (5) normalizes the scale): the same residuals and J up to
 * rounding */
static void test_jac_reflected_scaled(void **state)
{
    mvg_synth_options o;
    mvg_real q[8];
    static mvg_real f0[NRES], f1[NRES], J0[8 * NRES], J1[8 * NRES];
    int n, k, i;
    tu_arena ta;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 5, MVG_R(1e-3));
    scene_q(q, MVG_R(0.02), MVG_R(0.1));
    n = 6 * mvg__other_views(&S.pr);
    tu_arena_open(&ta, mvg_rq_workspace(3));
    assert_int_equal(mvg__p2e_resid_jac(&S.pr, q, f0, J0, &ta.a), 0);
    for (k = 0; k < 12; k++) S.P[12 * 2 + k] = -S.P[12 * 2 + k];
    for (k = 0; k < 12; k++) S.P[12 * 4 + k] *= MVG_R(1e6);
    assert_le(jac_err(&S.pr, q), jac_tol());
    assert_int_equal(mvg__p2e_resid_jac(&S.pr, q, f1, J1, &ta.a), 0);
    tu_arena_close(&ta, 0);
    for (i = 0; i < n; i++) assert_near(f1[i], f0[i], TOL(100));
    for (k = 0; k < 8; k++) {
        double cmax = 0;
        for (i = 0; i < n; i++)
            if (fabs((double)J0[k * n + i]) > cmax) cmax = fabs((double)J0[k * n + i]);
        for (i = 0; i < n; i++) assert_near(J1[k * n + i], J0[k * n + i], TOL(1e3) * cmax);
    }
}

/* one camera nearly singular: its left 3 x 3 block moved towards rank 2
 * (its third row replaced by the sum of the first two plus NS of itself);
 * K' then has a small k'_33, the derivative a large 1/k'_33.  NS = 1e-4
 * in double; in float 1e-2 (Y = A K, K's columns 1e3 apart, then has
 * sigma_min / sigma_max ~ NS / 1e3, 1e-7 for NS = 1e-4: below mvg_rq's
 * rank test 3 eps in float) */
#ifdef MVG_REAL_FLOAT
#define NS 1e-2f
#else
#define NS 1e-4
#endif
static void test_jac_near_singular(void **state)
{
    mvg_synth_options o;
    mvg_real q[8], *P;
    int c;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 6, MVG_R(1e-3));
    scene_q(q, MVG_R(0.02), MVG_R(0.1));
    P = S.P + 12 * 3;
    for (c = 0; c < 4; c++) P[8 + c] = P[c] + P[4 + c] + NS * P[8 + c];
    assert_le(jac_err(&S.pr, q), jac_tol());
}

/* the residuals are eq. (5) from mvg_rq (recomputed here in the plain
 * way); a camera of rank 2 is singular (1) */
static void test_resid_and_singular(void **state)
{
    mvg_synth_options o;
    mvg_real q[8], K[9], Ki[9];
    static mvg_real f[NRES];
    int i, n = 0, k, c;
    tu_arena ta;
    (void)state;
    mvg_synth_options_table2(&o);
    rs_make(&S, &o, 7, MVG_R(1e-3));
    scene_q(q, MVG_R(0.02), MVG_R(0.1));
    tu_arena_open(&ta, mvg_rq_workspace(3));
    assert_int_equal(mvg__p2e_resid_jac(&S.pr, q, f, NULL, &ta.a), 0);
    for (k = 0; k < 9; k++) K[k] = 0;
    K[0] = q[0]; K[1] = q[1]; K[2] = q[2]; K[4] = q[3]; K[5] = q[4]; K[8] = 1;
    assert_ok(mvg_inv3(K, Ki));
    for (i = 1; i < S.n; i++) {
        mvg_real A[9], Y[9], Kp[9], X[9], a = 0, d;
        for (k = 0; k < 3; k++)
            for (c = 0; c < 3; c++)
                A[3 * k + c] = S.P[12 * i + 4 * k + c] - S.P[12 * i + 4 * k + 3] * q[5 + c];
        rs_mul3(A, K, Y);
        assert_ok(mvg_rq(3, Y, 3, Kp, 3, NULL, 3, &ta.a));
        rs_mul3(Ki, Kp, X);
        for (k = 0; k < 9; k += 4) a += X[k] * X[k];
        a = MVG_M(sqrt)(3 / a);
        d = mvg_det3(X);
        if (d < 0) a = -a;
        assert_near(f[n++], a * X[0] - 1, TOL(100));
        assert_near(f[n++], a * X[1], TOL(100));
        assert_near(f[n++], a * X[2], TOL(100));
        assert_near(f[n++], a * X[4] - 1, TOL(100));
        assert_near(f[n++], a * X[5], TOL(100));
        assert_near(f[n++], a * X[8] - 1, TOL(100));
    }
    /* camera 2's left block of rank 2 for this v: A = P_left - p v^T with
     * row 2 of P = row 0 + row 1 exactly */
    for (c = 0; c < 4; c++) S.P[12 * 2 + 8 + c] = S.P[12 * 2 + c] + S.P[12 * 2 + 4 + c];
    assert_int_equal(mvg__p2e_resid_jac(&S.pr, q, f, NULL, &ta.a), 1);
    tu_arena_close(&ta, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jac_table2),
        cmocka_unit_test(test_jac_table1),
        cmocka_unit_test(test_jac_negative_ku),
        cmocka_unit_test(test_jac_reflected_scaled),
        cmocka_unit_test(test_jac_near_singular),
        cmocka_unit_test(test_resid_and_singular),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

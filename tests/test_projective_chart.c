/* tests/test_projective_chart.c - the Jacobians of stage 1's bundles
 * (src/recon/recon_projective.c: mvg__recon_project with a context).  The
 * bundles step 11 of the 12 entries of each camera P and 3 of the 4 of each
 * point X (the entry held is cfix / pfix: proj_charts).  In double the
 * camera is a linear camera (mvg_ba_problem.cam_held, ba.h): the callback
 * gives A = d pred / d y (2 x 3, y = P X), and d pred / d P_e must be
 * A[r][e / 4] X[e % 4] for every entry e (the solver forms the 2 x 11
 * block from it, the held column dropped: tests/test_ba_kron.c); in float
 * and for MVG_BA_CG it gives that block, column j d pred / d P_e with e =
 * j + (j >= cfix).
 * Column j of the 2 x 3
 * point block must be d pred / d X_e with e = j + (j >= pfix).
 * Checked against central differences of the prediction itself, for every
 * held entry, on random cameras and points; then the observations that
 * add nothing (a view or point not estimated, an outlier, reached through
 * the compact list's map) and the principal plane, and that the callback
 * writes exactly 6 (float 22) and 6 Jacobian entries (22 zeros and 6 for
 * an observation that adds nothing). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "../src/recon/recon_proj.h"

/* Central differences of the prediction y_r / y_3 (|y_3| >= 1/2, entries
 * in [-1, 1]): truncation h^2/6 times a third derivative of at most
 * 6 |y_r| |X_e|^3 / y_3^4 <= 384, rounding ~ 8 eps / h.  The tolerance is
 * ten times their sum or more; a wrong column is off by O(1). */
#ifdef MVG_REAL_FLOAT
#define FD_STEP MVG_R(1e-3)
#define FD_TOL MVG_R(5e-3)
#else
#define FD_STEP MVG_R(1e-6)
#define FD_TOL MVG_R(1e-7)
#endif

typedef struct chart_fix {
    proj_ctx c;
    unsigned char vok[2], pok[1], cfix[2], pfix[1], act[2];
    mvg_ba_obs bobs[2];
    int cmap[2];
} chart_fix;

static void fix_init(chart_fix *f)
{
    memset(f, 0, sizeof *f);
    f->c.nv = 2;
    f->c.np = 1;
    f->c.no = 2;
    f->vok[0] = f->vok[1] = 1;
    f->pok[0] = 1;
    f->c.vok = f->vok;
    f->c.pok = f->pok;
    f->c.cfix = f->cfix;
    f->c.pfix = f->pfix;
    f->c.bobs = f->bobs;
    f->bobs[0].cam = 1;
    f->bobs[0].x[0] = MVG_R(0.25);
    f->bobs[0].x[1] = MVG_R(-0.5);
    f->bobs[1] = f->bobs[0];
}

/* a camera and a point away from its principal plane (|P_3 . X| >= 1/2) */
static void random_pair(mvg_rng *r, mvg_real P[12], mvg_real X[4])
{
    mvg_real y3;
    do {
        tu_rand_mat(r, 3, 4, P, 4);
        tu_rand_mat(r, 1, 4, X, 4);
        y3 = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3];
    } while (MVG_M(fabs)(y3) < MVG_R(0.5));
}

static void pred_of(const mvg_real P[12], const mvg_real X[4], mvg_real u[2])
{
    assert_int_equal(mvg__recon_project(NULL, 0, 1, 0, NULL, P, X, u, NULL, NULL, NULL), 0);
}

static void test_chart_jacobian_fd(void **state)
{
    chart_fix f;
    mvg_rng r;
    int trial, m, mp, j, q, checked = 0;
    (void)state;
    fix_init(&f);
    mvg_rng_seed(&r, 22);
    for (trial = 0; trial < 40; trial++) {
        /* trials 20..39: the bundles' MVG_BA_CG, which takes the 2 x 11
         * block in double too (recon_projective.c, proj_kron) */
        int full = sizeof(mvg_real) == 4 || trial >= 20;
        mvg_real P[12], X[4], u[2], Jc[24], Jp[8];
        f.c.solver = trial >= 20 ? MVG_BA_CG : MVG_BA_DENSE;
        random_pair(&r, P, X);
        for (m = 0; m < 12; m++) {
            mp = m % 4;
            f.cfix[1] = (unsigned char)m;
            f.pfix[0] = (unsigned char)mp;
            for (j = 0; j < 24; j++) Jc[j] = MVG_R(7.0);    /* canaries */
            for (j = 0; j < 8; j++) Jp[j] = MVG_R(7.0);
            assert_int_equal(mvg__recon_project(&f.c, 0, 1, 0, NULL, P, X, u, NULL, Jc, Jp), 0);
            for (j = full ? 22 : 6; j < 24; j++) assert_true(Jc[j] == MVG_R(7.0));
            assert_true(Jp[6] == MVG_R(7.0) && Jp[7] == MVG_R(7.0));
            for (j = 0; j < 12; j++) {                /* every entry of P */
                int e = j;
                mvg_real Pp[12], Pm[12], up[2], um[2];
                memcpy(Pp, P, sizeof Pp);
                memcpy(Pm, P, sizeof Pm);
                Pp[e] += FD_STEP;
                Pm[e] -= FD_STEP;
                pred_of(Pp, X, up);
                pred_of(Pm, X, um);
                for (q = 0; q < 2; q++) {
                    mvg_real fd = (up[q] - um[q]) / (2 * FD_STEP);
                    mvg_real tol = FD_TOL * (1 + MVG_M(fabs)(fd));
mvg_real de = full ? Jc[11 * q + e - (e > m)] : Jc[3 * q + e / 4] * X[e % 4];
                    if (full && e == m) {         /* held: no column */
                        checked++;
                        continue;
                    }
                    if (!(MVG_M(fabs)(de - fd) <= tol))
                        fail_msg("camera entry %d (held %d), row %d: %g against %g", e, m, q,
                                 (double)de, (double)fd);
                    checked++;
                }
            }
            for (j = 0; j < 3; j++) {
                int e = j + (j >= mp);
                mvg_real Xp[4], Xm[4], up[2], um[2];
                memcpy(Xp, X, sizeof Xp);
                memcpy(Xm, X, sizeof Xm);
                Xp[e] += FD_STEP;
                Xm[e] -= FD_STEP;
                pred_of(P, Xp, up);
                pred_of(P, Xm, um);
                for (q = 0; q < 2; q++) {
                    mvg_real fd = (up[q] - um[q]) / (2 * FD_STEP);
                    mvg_real tol = FD_TOL * (1 + MVG_M(fabs)(fd));
                    if (!(MVG_M(fabs)(Jp[3 * q + j] - fd) <= tol))
                        fail_msg("point column %d (entry %d, held %d), row %d: %g against %g", j,
                                 e, mp, q, (double)Jp[3 * q + j], (double)fd);
                    checked++;
                }
            }
        }
    }
    assert_int_equal(checked, 40 * 12 * (24 + 6));
}

/* an observation that adds nothing predicts itself with a zero Jacobian
 * (and writes no more than the 22 + 6 entries) */
static void expect_inert(chart_fix *f, int k, const mvg_real P[12], const mvg_real X[4])
{
    mvg_real u[2], Jc[24], Jp[8];
    int j;
    for (j = 0; j < 24; j++) Jc[j] = MVG_R(7.0);
    for (j = 0; j < 8; j++) Jp[j] = MVG_R(7.0);
    assert_int_equal(mvg__recon_project(&f->c, k, 1, 0, NULL, P, X, u, NULL, Jc, Jp), 0);
    assert_true(u[0] == f->bobs[0].x[0] && u[1] == f->bobs[0].x[1]);
    for (j = 0; j < 22; j++) assert_true(Jc[j] == 0);
    for (j = 0; j < 6; j++) assert_true(Jp[j] == 0);
    assert_true(Jc[22] == MVG_R(7.0) && Jc[23] == MVG_R(7.0));
    assert_true(Jp[6] == MVG_R(7.0) && Jp[7] == MVG_R(7.0));
}

static void test_chart_inert(void **state)
{
    chart_fix f;
    mvg_rng r;
    mvg_real P[12], X[4], u[2], v[2], Jc[22], Jp[6];
    (void)state;
    fix_init(&f);
    mvg_rng_seed(&r, 5);
    random_pair(&r, P, X);
    f.cfix[1] = 3;
    f.vok[1] = 0;                  /* the view not estimated yet */
    expect_inert(&f, 0, P, X);
    f.vok[1] = 1;
    f.pok[0] = 0;                  /* the point not estimated yet */
    expect_inert(&f, 0, P, X);
    f.pok[0] = 1;
    /* an outlier, found through the compact list's map: entry 0 of the
     * list is observation 1, the rejected one */
    f.c.act = f.act;
    f.act[0] = 1;
    f.act[1] = 0;
    f.cmap[0] = 1;
    f.c.cmap = f.cmap;
    expect_inert(&f, 0, P, X);
    f.act[1] = 1;                  /* now an inlier: a real prediction */
    assert_int_equal(mvg__recon_project(&f.c, 0, 1, 0, NULL, P, X, u, NULL, Jc, Jp), 0);
    pred_of(P, X, v);
    assert_true(u[0] == v[0] && u[1] == v[1]);
}

/* on the principal plane the prediction is NaN (a rejected trial step),
 * status 0, nothing else needed */
static void test_chart_principal_plane(void **state)
{
    chart_fix f;
    mvg_real P[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, X[4] = {1, 2, 0, 1}, u[2];
    mvg_real Jc[22], Jp[6];
    (void)state;
    fix_init(&f);
    assert_int_equal(mvg__recon_project(&f.c, 0, 1, 0, NULL, P, X, u, NULL, Jc, Jp), 0);
    assert_true(isnan(u[0]) && isnan(u[1]));
    assert_int_equal(mvg__recon_project(NULL, 0, 1, 0, NULL, P, X, u, NULL, NULL, NULL), 0);
    assert_true(isnan(u[0]) && isnan(u[1]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chart_jacobian_fd),
        cmocka_unit_test(test_chart_inert),
        cmocka_unit_test(test_chart_principal_plane),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

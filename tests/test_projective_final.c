/* tests/test_projective_final.c - the test that decides whether stage 1's
 * final robust sequence runs its Cauchy pass (src/recon/recon_robust.c,
 * mvg__recon_gross, used by recon_projective.c's proj_robust_final): 1
 * exactly when an active observation (an inlier of an estimated view and
 * point) has a standardized error above mult * thr, or one that is not
 * finite.  The standardized error is the re-test's: e / sqrt(1 - h) with
 * the leverage h = 3 / (2 n_point) + 11 / (2 n_view) (no view term for
 * the reference view), at most 0.9.  A fixture of 3 views and 4 points
 * seen by every view, exact observations but one moved by a chosen
 * distance: below and above the threshold, inactive, in a view or point
 * not estimated, on the camera's principal plane; and the arena (nv + np
 * ints: exact works, one byte short is MVG_ENOMEM with *gross untouched). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "../src/recon/recon_proj.h"

enum { NV = 3, NP = 4, NO = NV * NP };

typedef struct gross_fix {
    proj_ctx c;
    mvg_tracks t;
    mvg_obs obs[NO];
    mvg_ba_obs bobs[NO];
    mvg_real x[12 * NV + 4 * NP];
    unsigned char vok[NV], pok[NP], act[NO];
    mvg_arena a;
    unsigned char buf[256];
} gross_fix;

static const mvg_real cams[NV][12] = {
    {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0},
    {MVG_R(0.9), MVG_R(0.1), MVG_R(-0.2), MVG_R(0.5), MVG_R(-0.1), MVG_R(1.0), MVG_R(0.1),
     MVG_R(-0.2), MVG_R(0.2), MVG_R(-0.1), MVG_R(1.0), MVG_R(0.3)},
    {MVG_R(1.1), MVG_R(-0.2), MVG_R(0.1), MVG_R(-0.4), MVG_R(0.1), MVG_R(0.9), MVG_R(-0.2),
     MVG_R(0.3), MVG_R(-0.1), MVG_R(0.2), MVG_R(1.0), MVG_R(0.2)},
};
static const mvg_real pts[NP][4] = {
    {MVG_R(0.1), MVG_R(0.2), MVG_R(4.0), 1},
    {MVG_R(-0.3), MVG_R(0.1), MVG_R(5.0), 1},
    {MVG_R(0.2), MVG_R(-0.4), MVG_R(4.5), 1},
    {MVG_R(-0.1), MVG_R(-0.2), MVG_R(6.0), 1},
};

/* observation k = view * NP + point, exact */
static void fix_init(gross_fix *f)
{
    int v, j, i;
    memset(f, 0, sizeof *f);
    for (v = 0; v < NV; v++)
        for (i = 0; i < 12; i++) f->x[12 * v + i] = cams[v][i];
    for (j = 0; j < NP; j++)
        for (i = 0; i < 4; i++) f->x[12 * NV + 4 * j + i] = pts[j][i];
    for (v = 0; v < NV; v++)
        for (j = 0; j < NP; j++) {
            int k = v * NP + j;
            mvg_real u[2];
            assert_int_equal(mvg__recon_project(NULL, k, v, j, NULL, cams[v], pts[j], u, NULL,
                                                NULL, NULL), 0);
            f->obs[k].view = v;
            f->obs[k].track = j;
            f->obs[k].x = u[0];
            f->obs[k].y = u[1];
            f->bobs[k].cam = v;
            f->bobs[k].point = j;
            f->bobs[k].x[0] = u[0];
            f->bobs[k].x[1] = u[1];
            f->act[k] = 1;
        }
    for (v = 0; v < NV; v++) f->vok[v] = 1;
    for (j = 0; j < NP; j++) f->pok[j] = 1;
    f->t.n_views = NV;
    f->t.n_tracks = NP;
    f->t.n_obs = NO;
    f->t.obs = f->obs;
    f->c.t = &f->t;
    f->c.nv = NV;
    f->c.np = NP;
    f->c.no = NO;
    f->c.x = f->x;
    f->c.vok = f->vok;
    f->c.pok = f->pok;
    f->c.bobs = f->bobs;
    f->c.act = f->act;
    f->c.ref = 0;
    f->c.thr = MVG_R(0.01);
    f->c.sigma = MVG_R(0.002);
    assert_int_equal(mvg_arena_init(&f->a, f->buf, sizeof f->buf), MVG_OK);
    f->c.ws = &f->a;
}

/* the leverage of an active observation of view v with every observation
 * active: each point is seen NV times, each view sees NP points */
static mvg_real lev(int v)
{
    mvg_real h = MVG_R(1.5) / NV + (v != 0 ? MVG_R(5.5) / NP : 0);
    return h > MVG_R(0.9) ? MVG_R(0.9) : h;
}

/* move observation k by d (normalized units) along x */
static void move(gross_fix *f, int k, mvg_real d)
{
    f->bobs[k].x[0] += d;
}

static int gross(gross_fix *f, mvg_real mult)
{
    int g = -1;
    assert_int_equal(mvg__recon_gross(&f->c, mult, &g), MVG_OK);
    assert_true(g == 0 || g == 1);
    assert_int_equal(f->a.used, 0);            /* scratch given back */
    return g;
}

static void test_exact_not_gross(void **state)
{
    gross_fix f;
    (void)state;
    fix_init(&f);
    assert_int_equal(gross(&f, 1), 0);
    assert_int_equal(gross(&f, MVG_R(1e-3)), 0);   /* rounding only */
}

/* one observation of view v moved to a standardized error of s * thr */
static void moved_case(int v, mvg_real s, mvg_real mult, int expect)
{
    gross_fix f;
    int k = v * NP + 2;
    fix_init(&f);
    move(&f, k, s * f.c.thr * MVG_M(sqrt)(1 - lev(v)));
    if (gross(&f, mult) != expect)
        fail_msg("view %d at %g thr, mult %g: expected %d", v, (double)s, (double)mult, expect);
}

static void test_threshold_sides(void **state)
{
    int v;
    (void)state;
    for (v = 0; v < NV; v++) {                 /* the reference view and two others */
        moved_case(v, MVG_R(0.95), 1, 0);
        moved_case(v, MVG_R(1.05), 1, 1);
        moved_case(v, MVG_R(1.05), 2, 0);      /* within twice the threshold */
        moved_case(v, MVG_R(1.95), 2, 0);
        moved_case(v, MVG_R(2.05), 2, 1);
    }
}

/* a gross error that the model does not hold: rejected, or of a view or
 * point not estimated - not counted */
static void test_inactive_ignored(void **state)
{
    gross_fix f;
    int k = 1 * NP + 2;
    (void)state;
    fix_init(&f);
    move(&f, k, 100 * f.c.thr);
    assert_int_equal(gross(&f, 1), 1);
    f.act[k] = 0;
    assert_int_equal(gross(&f, 1), 0);
    f.act[k] = 1;
    f.vok[1] = 0;
    assert_int_equal(gross(&f, 1), 0);
    f.vok[1] = 1;
    f.pok[2] = 0;
    assert_int_equal(gross(&f, 1), 0);
}

/* a point on an active observation's principal plane (error not finite):
 * gross at any multiple */
static void test_principal_plane_gross(void **state)
{
    gross_fix f;
    mvg_real *X;
    (void)state;
    fix_init(&f);
    X = f.x + 12 * NV + 4 * 3;                 /* point 3 onto view 0's plane z = 0 */
    X[2] = 0;
    assert_int_equal(gross(&f, 1000), 1);
}

/* nv + np ints of scratch: exact works, one byte short is MVG_ENOMEM with
 * *gross untouched */
static void test_arena(void **state)
{
    gross_fix f;
    mvg_arena m;
    size_t q, off;
    int g;
    (void)state;
    fix_init(&f);
    move(&f, NP + 1, 10 * f.c.thr);
    assert_int_equal(mvg_arena_init_measure(&m), MVG_OK);   /* the stated need */
    assert_non_null(mvg_arena_ints(&m, NV + NP));
    q = mvg_arena_high_water(&m);
    off = (size_t)((MVG_ALIGN - (uintptr_t)f.buf % MVG_ALIGN) % MVG_ALIGN);
    assert_int_equal(mvg_arena_init(&f.a, f.buf + off, q), MVG_OK);
    f.c.ws = &f.a;
    g = -1;
    assert_int_equal(mvg__recon_gross(&f.c, 1, &g), MVG_OK);
    assert_int_equal(g, 1);
    assert_int_equal(mvg_arena_init(&f.a, f.buf + off, q - 1), MVG_OK);
    g = -7;
    assert_int_equal(mvg__recon_gross(&f.c, 1, &g), MVG_ENOMEM);
    assert_int_equal(g, -7);
    assert_int_equal(f.a.used, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_not_gross),
        cmocka_unit_test(test_threshold_sides),
        cmocka_unit_test(test_inactive_ignored),
        cmocka_unit_test(test_principal_plane_gross),
        cmocka_unit_test(test_arena),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_ba_obsmap.c - mvg_ba_problem.obs_map (include/mvg/ba.h): the
 * observations measured through a 2 x 3 affine map instead of a mapped
 * copy of the list, which is how stage 1's small-RAM bundles read the
 * caller's pixel observations in normalized coordinates
 * (src/recon/recon_projective.c, MVG_BA_CG: no normalized copy).
 *  - a bundle given pixel observations and the normalization as obs_map
 *    ends bit for bit where the same bundle on the normalized copy ends
 *    (the copy made by mvg_normalize_apply_2d's expression, as ba.h
 *    promises), for the CG and the dense solver, with and without a
 *    robust loss;
 *  - stage 1's accessor (mvg__recon_obs_xy, recon_proj.h) without the copy
 *    gives the copy's bits (mvg__recon_normalize_obs);
 *  - a non-finite map entry is MVG_EINVAL from the solver and the size
 *    query, and the parameters are left as they were. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/ba.h"
#include "mvg/normalize.h"
#include "../src/recon/recon_proj.h"
#include "../src/recon/recon_internal.h"

#define NC 4
#define NP 12
#define NO (NC * NP)

/* a camera is a translation (3), a point a 3-vector: pred = (X + t)_{1,2}
 * / (X + t)_3 in normalized units */
static int proj_fn(void *user, int k, int cam, int pt, const mvg_real *shared,
                   const mvg_real *c, const mvg_real *X, mvg_real pred[2], mvg_real *Js,
                   mvg_real *Jc, mvg_real *Jp)
{
    mvg_real y[3], w;
    int i;
    (void)user; (void)k; (void)cam; (void)pt; (void)shared; (void)Js;
    for (i = 0; i < 3; i++) y[i] = X[i] + c[i];
    if (y[2] == 0) {
        pred[0] = pred[1] = (mvg_real)NAN;
        return 0;
    }
    w = 1 / y[2];
    pred[0] = y[0] * w;
    pred[1] = y[1] * w;
    if (!Jc) return 0;
    Jc[0] = w; Jc[1] = 0; Jc[2] = -y[0] * w * w;
    Jc[3] = 0; Jc[4] = w; Jc[5] = -y[1] * w * w;
    for (i = 0; i < 6; i++) Jp[i] = Jc[i];
    return 0;
}

typedef struct fixture {
    mvg_ba_obs pix[NO], nrm[NO];
    mvg_real T[9], x0[3 * NC + 3 * NP];
    unsigned char fixc[NC];
} fixture;

/* A scene seen by NC translated cameras; the pixel observations are
 * 800 x + 320 + noise, the normalized copy T applied to them by the
 * expression of mvg_normalize_apply_2d; x0 the truth perturbed. */
static void make(fixture *f, unsigned seed)
{
    mvg_rng rng;
    mvg_real tr[3 * NC], X[3 * NP];
    int i, j, k = 0;
    mvg_rng_seed(&rng, seed);
    for (i = 0; i < NC; i++) {
        tr[3 * i] = MVG_R(0.3) * (mvg_real)i - MVG_R(0.4);
        tr[3 * i + 1] = MVG_R(0.1) * (mvg_real)(i % 2);
        tr[3 * i + 2] = MVG_R(4.0) + MVG_R(0.2) * (mvg_real)i;
    }
    for (j = 0; j < NP; j++)
        for (i = 0; i < 3; i++) X[3 * j + i] = 2 * mvg_rng_uniform(&rng) - 1;
    for (i = 0; i < NC; i++)
        for (j = 0; j < NP; j++, k++) {
            mvg_real pred[2];
            proj_fn(NULL, k, i, j, NULL, tr + 3 * i, X + 3 * j, pred, NULL, NULL, NULL);
            f->pix[k].cam = i;
            f->pix[k].point = j;
            f->pix[k].x[0] = 800 * pred[0] + 320 + (mvg_rng_uniform(&rng) - MVG_R(0.5));
            f->pix[k].x[1] = 800 * pred[1] + 240 + (mvg_rng_uniform(&rng) - MVG_R(0.5));
        }
    /* one gross mismatch for the robust loss */
    f->pix[5].x[0] += 60;
    assert_int_equal(mvg_normalize_2d(NO, f->pix[0].x, (int)(sizeof(mvg_ba_obs) / sizeof(mvg_real)),
                                      f->T), MVG_OK);
    for (k = 0; k < NO; k++) {
        const mvg_real *T = f->T;
        f->nrm[k] = f->pix[k];
        f->nrm[k].x[0] = T[0] * f->pix[k].x[0] + T[1] * f->pix[k].x[1] + T[2];
        f->nrm[k].x[1] = T[3] * f->pix[k].x[0] + T[4] * f->pix[k].x[1] + T[5];
    }
    /* the model predicts in normalized units, not in the normalized
     * frame: the two runs need only a common start, not the truth */
    for (i = 0; i < 3 * NC; i++) f->x0[i] = tr[i] + MVG_R(0.05) * (mvg_rng_uniform(&rng) - MVG_R(0.5));
    for (j = 0; j < 3 * NP; j++) f->x0[3 * NC + j] = X[j] + MVG_R(0.05) * (mvg_rng_uniform(&rng) - MVG_R(0.5));
    memset(f->fixc, 0, sizeof f->fixc);
    f->fixc[0] = 1;
}

static void problem(fixture *f, mvg_ba_problem *pb, int mapped)
{
    memset(pb, 0, sizeof *pb);
    pb->n_cams = NC;
    pb->n_points = NP;
    pb->cam_dim = 3;
    pb->point_dim = 3;
    pb->n_obs = NO;
    pb->obs = mapped ? f->pix : f->nrm;
    pb->obs_map = mapped ? f->T : NULL;
    pb->project = proj_fn;
    pb->fixed_cams = f->fixc;
}

static void run(fixture *f, int mapped, mvg_ba_solver solver, mvg_ba_loss loss, mvg_real *x,
                mvg_ba_report *rep)
{
    mvg_ba_problem pb;
    mvg_ba_options o;
    tu_arena ta;
    size_t q;
    problem(f, &pb, mapped);
    mvg_ba_options_default(&o);
    o.solver = solver;
    o.loss = loss;
    o.loss_scale = MVG_R(0.01);
    o.max_iter = 30;
    q = mvg_ba_workspace(&pb, &o);
    assert_true(q > 0 && q != SIZE_MAX);
    tu_arena_open(&ta, q);                 /* exactly the query */
    memcpy(x, f->x0, sizeof f->x0);
    {
        mvg_status st = mvg_ba_solve(&pb, &o, x, rep, &ta.a);
        if (!(st == MVG_OK || st == MVG_ENOCONV))
            print_error("solver %d loss %d mapped %d: %s (query %lu)\n", (int)solver, (int)loss,
                        mapped, mvg_status_name(st), (unsigned long)q);
        assert_true(st == MVG_OK || st == MVG_ENOCONV);
    }
    tu_arena_close(&ta, 0);
}

static void test_obsmap_same_bits(void **state)
{
    static const mvg_ba_solver sv[2] = {MVG_BA_CG, MVG_BA_DENSE};
    static const mvg_ba_loss ls[2] = {MVG_BA_LOSS_NONE, MVG_BA_LOSS_CAUCHY};
    fixture f;
    int s, l, seed;
    (void)state;
    for (seed = 1; seed <= 3; seed++) {
        make(&f, (unsigned)seed);
        for (s = 0; s < 2; s++)
            for (l = 0; l < 2; l++) {
                mvg_real xa[3 * NC + 3 * NP], xb[3 * NC + 3 * NP];
                mvg_ba_report ra, rb;
                run(&f, 0, sv[s], ls[l], xa, &ra);
                run(&f, 1, sv[s], ls[l], xb, &rb);
                /* the bundle moved (the comparison is not of two starts) */
                assert_true(ra.iterations > 0 && ra.final_cost < ra.initial_cost);
                assert_memory_equal(xa, xb, sizeof xa);
                assert_memory_equal(&ra.final_cost, &rb.final_cost, sizeof ra.final_cost);
                assert_int_equal(ra.iterations, rb.iterations);
            }
    }
}

static void test_obsmap_nonfinite(void **state)
{
    fixture f;
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    tu_arena ta;
    mvg_real x[3 * NC + 3 * NP], map[6];
    int e;
    (void)state;
    make(&f, 7);
    mvg_ba_options_default(&o);
    for (e = 0; e < 6; e++) {
        int k;
        for (k = 0; k < 6; k++) map[k] = f.T[k];
        map[e] = e % 2 ? (mvg_real)INFINITY : (mvg_real)NAN;
        problem(&f, &pb, 1);
        pb.obs_map = map;
        assert_int_equal(mvg_ba_workspace(&pb, &o), MVG_WS_INVALID);
        tu_arena_open(&ta, 1 << 14);
        memcpy(x, f.x0, sizeof x);
        assert_int_equal(mvg_ba_solve(&pb, &o, x, &rep, &ta.a), MVG_EINVAL);
        assert_memory_equal(x, f.x0, sizeof x);
        tu_arena_close(&ta, 0);
    }
}

/* stage 1 without its copy: t->obs through T gives the copy's bits */
static void test_obs_xy_no_copy(void **state)
{
    mvg_obs ob[NO];
    mvg_ba_obs copy[NO];
    mvg_tracks t;
    proj_ctx c;
    fixture f;
    mvg_real T[9];
    int k;
    (void)state;
    make(&f, 3);
    for (k = 0; k < NO; k++) {
        ob[k].view = f.pix[k].cam;
        ob[k].track = f.pix[k].point;
        ob[k].x = f.pix[k].x[0];
        ob[k].y = f.pix[k].x[1];
    }
    t.n_views = NC;
    t.n_tracks = NP;
    t.n_obs = NO;
    t.obs = ob;
    assert_int_equal(mvg__recon_normalize_obs(&t, copy, T), MVG_OK);
    memset(&c, 0, sizeof c);
    c.t = &t;
    c.bobs = NULL;
    memcpy(c.T, T, sizeof c.T);
    for (k = 0; k < NO; k++) {
        mvg_real xy[2];
        mvg__recon_obs_xy(&c, k, xy);
        assert_memory_equal(xy, copy[k].x, sizeof xy);
    }
    /* and with the copy, the copy itself */
    c.bobs = copy;
    copy[4].x[0] = 12345;
    {
        mvg_real xy[2];
        mvg__recon_obs_xy(&c, 4, xy);
        assert_true(xy[0] == 12345);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_obsmap_same_bits),
        cmocka_unit_test(test_obsmap_nonfinite),
        cmocka_unit_test(test_obs_xy_no_copy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

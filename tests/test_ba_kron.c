/* tests/test_ba_kron.c - the bundle adjuster's linear-camera chart
 * (mvg_ba_problem.cam_held, ba.h): the camera Jacobian Jc = A (x) X^T with
 * the held column dropped, the camera pairs of the reduced matrix summed as
 * (A_a^T M A_b) (x) X X^T (9 x 10 products) and expanded into their 11 x
 * 11 blocks (src/opt/ba_reduced.c, mvg__ba_red_sub_pairs with c->kron,
 * mvg__ba_red_kron_expand).
 *
 *   - the kernel: one point's pairs over 12 cameras, camera j holding
 *     entry j (every held index 0..11), one camera fixed, fixed
 *     coordinates in another, a camera seen twice; every block against the
 *     rank-2 path on the same Jc (the generic pass), every entry of the
 *     lower block triangle to rounding (|difference| <= 64 eps times the
 *     sum of the magnitudes of the terms of that entry; the diagonal
 *     blocks' sums in w.Kd added to what the block held), the
 *     rows and columns of fixed coordinates exact zeros; the plain, the
 *     AVX2 and the AVX-512 copies, in the blocks' rows and (builds not
 *     for size) in w.Kp, the same bits;
 *   - whole solves of a random projective scene, the model given with and
 *     without cam_held: the same final cost to rounding, with the dense
 *     solver (whose passes then form every product from A and X: J^T e,
 *     J v, diag J^T J) and with CG (which forms the camera block from A),
 *     once with fixed coordinates (fixed_params); in a WITH_CHOLMOD build
 *     also with MVG_BA_CHOLMOD (its row-major pattern blocks);
 *   - the contract: sizes other than the linear camera's, a held index
 *     above 11, a non-finite A, an arena one byte short. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/ba.h"
#include "../src/opt/ba_internal.h"

/* ------------------------------------------------------------ the kernel */

enum { KC = 12, KN = 14, KNR = 11 * KC, KNP = KNR * (KNR + 1) / 2 };

typedef struct kset {
    mvg__ba_ctx c;
    mvg_ba_problem pb;
    unsigned char held[KC], fixc[KC], fr[KNR + 3 * 4];
    mvg_real A[KN][6], Jc[KN][22], Jp[KN][6], Q[KN][6], X[4];
    mvg__ba_pobs ob[KN];
    mvg_real T[22];
} kset;

/* One point seen KN times: observation b in camera cam[b] (camera 4 twice,
 * camera 7 fixed), its A and Jp random, X random, Jc = A (x) X^T without
 * the held column, zero on fixed coordinates (camera 2's tangent
 * coordinates 0, 5 and 10), as ba_points.c forms it. */
static void kset_make(kset *s, uint64_t seed)
{
    static const int cam[KN] = {3, 0, 11, 4, 1, 9, 7, 2, 5, 10, 4, 6, 8, 3};
    mvg_rng r;
    int b, i, q;
    memset(s, 0, sizeof *s);
    mvg_rng_seed(&r, seed);
    for (i = 0; i < KC; i++) {
        s->held[i] = (unsigned char)((i * 5 + 3) % 12);    /* every index once */
        s->fixc[i] = i == 7;
    }
    for (i = 0; i < KNR; i++) s->fr[i] = 1;
    s->fr[2 * 11 + 0] = s->fr[2 * 11 + 5] = s->fr[2 * 11 + 10] = 0;
    for (i = 0; i < 4; i++) s->X[i] = mvg_rng_range(&r, MVG_R(-2.0), MVG_R(2.0));
    for (b = 0; b < KN; b++) {
        const unsigned char *f = s->fr + 11 * cam[b];
        int h = s->held[cam[b]];
        for (i = 0; i < 6; i++) {
            s->A[b][i] = mvg_rng_range(&r, MVG_R(-1.5), MVG_R(1.5));
            s->Jp[b][i] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
            s->Q[b][i] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
        }
        for (i = 0; i < 2; i++)
            for (q = 0; q < 11; q++) {
                int m = q + (q >= h);
                s->Jc[b][11 * i + q] = f[q] ? s->A[b][3 * i + m / 4] * s->X[m % 4] : 0;
            }
        s->ob[b].Jc = s->Jc[b];
        s->ob[b].Jp = s->Jp[b];
        s->ob[b].Ka = s->A[b];
        s->ob[b].blk = s->fixc[cam[b]] ? -1 : cam[b];
    }
    s->pb.n_cams = KC;
    s->pb.cam_held = s->held;
    s->pb.fixed_cams = s->fixc;
    s->c.pb = &s->pb;
    s->c.d.C = KC;
    s->c.d.ct = 11;
    s->c.d.pt = 3;
    s->c.d.pa = 4;
    s->c.d.ca = 12;
    s->c.d.nb = KC;
    s->c.d.nr = KNR;
    s->c.d.kr = 1;
    s->c.full = 1;
    s->c.w.fr = s->fr;
    s->c.w.T = s->T;
    s->c.kxx[0] = s->X[0] * s->X[0];
    s->c.kxx[1] = s->X[0] * s->X[1];
    s->c.kxx[2] = s->X[0] * s->X[2];
    s->c.kxx[3] = s->X[0] * s->X[3];
    s->c.kxx[4] = s->X[1] * s->X[1];
    s->c.kxx[5] = s->X[1] * s->X[2];
    s->c.kxx[6] = s->X[1] * s->X[3];
    s->c.kxx[7] = s->X[2] * s->X[2];
    s->c.kxx[8] = s->X[2] * s->X[3];
    s->c.kxx[9] = s->X[3] * s->X[3];
}

/* The Schur pass's pair terms of the point: every observation a with its
 * own Q against all (self = a), as mvg__ba_schur calls them. */
static void kset_pass(kset *s)
{
    int a;
    for (a = 0; a < KN; a++)
        if (s->ob[a].blk >= 0) mvg__ba_red_sub_pairs(&s->c, &s->ob[a], s->Q[a], s->ob, KN, a);
}

static size_t kent(int a, int b, int i, int j)
{
    size_t row = (size_t)(11 * a + i);
    return row * (row + 1) / 2 + (size_t)(11 * b + j);
}

/* the pass's variants: plain, wide (the blocks' rows of R), and with the
 * off-diagonal sums in w.Kp (builds not for size: ba_internal.h) plain,
 * AVX2 and the processor's widest (AVX-512 where it runs) */
enum { KV = 5, KKP = 90 * KC * (KC - 1) / 2 };
static mvg_real Rk[KV][KNP], Rg[KNP], Rmag[KNP], Kd[KC * 90], Ks[90], Kpb[KKP];

/* |terms| of every entry: sum over the pairs of |Jc_a|^T |M| |Jc_b| with
 * M as the kernel forms it (Q_a Jp_b^T - [b == a] I). */
static void kset_magnitude(const kset *s, mvg_real *R)
{
    int a, b, i, j, l;
    memset(R, 0, sizeof(mvg_real) * KNP);
    for (a = 0; a < KN; a++)
        for (b = 0; b < KN; b++) {
            const mvg__ba_pobs *oa = &s->ob[a], *o = &s->ob[b];
            mvg_real M[4];
            if (oa->blk < 0 || o->blk < 0 || o->blk > oa->blk) continue;
            M[0] = M[3] = b == a ? MVG_R(-1.0) : 0;
            M[1] = M[2] = 0;
            for (l = 0; l < 3; l++) {
                M[0] += s->Q[a][l] * o->Jp[l];
                M[1] += s->Q[a][l] * o->Jp[3 + l];
                M[2] += s->Q[a][3 + l] * o->Jp[l];
                M[3] += s->Q[a][3 + l] * o->Jp[3 + l];
            }
            for (i = 0; i < 11; i++)
                for (j = 0; j < (o->blk == oa->blk ? i + 1 : 11); j++) {
                    mvg_real ai[2], bj[2];
                    ai[0] = MVG_M(fabs)(oa->Jc[i]);
                    ai[1] = MVG_M(fabs)(oa->Jc[11 + i]);
                    bj[0] = MVG_M(fabs)(o->Jc[j]);
                    bj[1] = MVG_M(fabs)(o->Jc[11 + j]);
                    R[kent(oa->blk, o->blk, i, j)] +=
                        ai[0] * (MVG_M(fabs)(M[0]) * bj[0] + MVG_M(fabs)(M[1]) * bj[1]) +
                        ai[1] * (MVG_M(fabs)(M[2]) * bj[0] + MVG_M(fabs)(M[3]) * bj[1]);
                }
        }
}

static void test_kron_blocks(void **state)
{
    kset s;
    int v, a, b, i, j, seed, nbelow = 0, nzero = 0;
    (void)state;
    for (seed = 1; seed <= 3; seed++) {
        kset_make(&s, (uint64_t)seed);
        /* the generic rank-2 path on the same rows */
        memset(Rg, 0, sizeof Rg);
        s.c.kron = 0;
        s.c.wide = mvg__ba_red_wide();
        s.c.w.R = Rg;
        kset_pass(&s);
        /* the Kronecker pass: plain and wide, then with w.Kp */
        for (v = 0; v < KV; v++) {
            int wide = mvg__ba_red_wide();
            if (v >= 2 && !mvg__ba_red_kp()) break;     /* (no w.Kp in this build) */
            memset(Rk[v], 0, sizeof Rk[v]);
            memset(Kd, 0, sizeof Kd);
            memset(Kpb, 0, sizeof Kpb);
            s.c.w.Kd = Kd;
            s.c.w.Ks = Ks;                   /* the expansion's block copy */
            s.c.w.Kp = v >= 2 ? Kpb : NULL;
            s.c.kron = 1;
            s.c.wide = v == 0 || v == 2 ? 0 : v == 3 && wide ? 1 : wide;
            s.c.w.R = Rk[v];
            kset_pass(&s);
            mvg__ba_red_kron_expand(&s.c);
            if (v > 0) assert_memory_equal(Rk[0], Rk[v], sizeof Rk[0]);
        }
        s.c.w.Kp = NULL;
        kset_magnitude(&s, Rmag);
        for (a = 0; a < KC; a++)
            for (b = 0; b <= a; b++)
                for (i = 0; i < 11; i++)
                    for (j = 0; j < (a == b ? i + 1 : 11); j++) {
                        size_t e = kent(a, b, i, j);
                        mvg_real d = Rk[0][e] - Rg[e];
                        if (!s.fr[11 * a + i] || !s.fr[11 * b + j]) {
                            assert_true(Rk[0][e] == 0 && Rg[e] == 0);
                            nzero++;
                            continue;
                        }
                        if (!(MVG_M(fabs)(d) <= 64 * MVG_EPS * Rmag[e])) {
                            print_error("block (%d, %d) entry (%d, %d): %g against %g (mag %g)\n",
                                        a, b, i, j, (double)Rk[0][e], (double)Rg[e],
                                        (double)Rmag[e]);
                            fail();
                        }
                        if (Rmag[e] > 0) nbelow++;
                    }
    }
    /* the pairs of every free camera with every other and itself (11 of
     * them, 66 blocks, 3 seeds) but camera 2's fixed rows/columns */
    assert_true(nbelow > 3 * 50 * 100);
    assert_true(nzero > 0);
    print_message("Kronecker pairs: %d entries to rounding, %d fixed zeros; "
                  "AVX2 copy %s, AVX-512 copy %s\n", nbelow, nzero,
                  mvg__ba_red_wide() ? "run" : "not run",
                  mvg__ba_red_wide() == 2 && sizeof(mvg_real) == 8 ? "run" : "not run");
}

/* ---------------------------------------------------- whole solves */

enum { SC = 12, SP = 40, SMAXOBS = SC * SP };

typedef struct scene {
    int kron;                    /* project writes A (cam_held) or the block */
    unsigned char held[SC];
    int bad_k;                   /* observation whose A gets bad_v (or -1) */
    mvg_real bad_v;
} scene;

static int sc_project(void *user, int k, int cam, int pt, const mvg_real *sh,
                      const mvg_real *P, const mvg_real *X, mvg_real pred[2],
                      mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    const scene *s = (const scene *)user;
    mvg_real y[3], w, A[6];
    int r, c, q;
    (void)pt;
    (void)sh;
    (void)Js;
    for (r = 0; r < 3; r++)
        y[r] = P[4 * r] * X[0] + P[4 * r + 1] * X[1] + P[4 * r + 2] * X[2] + P[4 * r + 3] * X[3];
    if (y[2] == 0) return 1;
    pred[0] = y[0] / y[2];
    pred[1] = y[1] / y[2];
    if (!Jc) return 0;
    w = 1 / y[2];
    A[0] = w; A[1] = 0; A[2] = -pred[0] * w;
    A[3] = 0; A[4] = w; A[5] = -pred[1] * w;
    if (k == s->bad_k) A[2] = s->bad_v;
    for (r = 0; r < 2; r++)
        for (c = 0; c < 4; c++) Jp[4 * r + c] = (P[4 * r + c] - pred[r] * P[8 + c]) * w;
    if (s->kron) {
        memcpy(Jc, A, sizeof A);
        return 0;
    }
    for (r = 0; r < 2; r++)
        for (q = 0; q < 11; q++) {
            int m = q + (q >= s->held[cam]);
            Jc[11 * r + q] = A[3 * r + m / 4] * X[m % 4];
        }
    return 0;
}

static int sc_plus(void *user, mvg_ba_block kind, int index, const mvg_real *x,
                   const mvg_real *d, mvg_real *xn)
{
    const scene *s = (const scene *)user;
    int i, j;
    if (kind != MVG_BA_CAMERA) {
        for (i = 0; i < 4; i++) xn[i] = x[i] + d[i];
        return 0;
    }
    for (i = 0, j = 0; i < 12; i++) xn[i] = i == s->held[index] ? x[i] : x[i] + d[j++];
    return 0;
}

typedef struct sdata {
    mvg_ba_obs obs[SMAXOBS];
    int n;
    mvg_real x0[12 * SC + 4 * SP], xt[12 * SC + 4 * SP];   /* start, truth */
    unsigned char fixc[SC];
} sdata;

/* Cameras around the points (P = [I | t] rotated a little, perturbed),
 * points in a box in front; camera j sees point p unless (p + 3 j) % 5
 * == 0; observations with noise 1e-3; the start perturbed by 1e-2. */
static void scene_make(sdata *d, uint64_t seed)
{
    mvg_rng r;
    mvg_real Pt[12 * SC], Xt[4 * SP];
    int j, p, i;
    mvg_rng_seed(&r, seed);
    for (j = 0; j < SC; j++) {
        mvg_real *P = Pt + 12 * j;
        for (i = 0; i < 12; i++) P[i] = (i % 5 == 0 ? 1 : 0) + mvg_rng_range(&r, MVG_R(-0.2), MVG_R(0.2));
        P[11] += 4;                              /* depth */
        d->fixc[j] = j == 0;
    }
    for (p = 0; p < SP; p++) {
        for (i = 0; i < 3; i++) Xt[4 * p + i] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
        Xt[4 * p + 3] = 1;
    }
    d->n = 0;
    for (p = 0; p < SP; p++)
        for (j = 0; j < SC; j++) {
            const mvg_real *P = Pt + 12 * j, *X = Xt + 4 * p;
            mvg_real y[3];
            mvg_ba_obs *o;
            if ((p + 3 * j) % 5 == 0) continue;
            for (i = 0; i < 3; i++)
                y[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
            o = &d->obs[d->n++];
            o->cam = j;
            o->point = p;
            o->x[0] = y[0] / y[2] + mvg_rng_range(&r, MVG_R(-1e-3), MVG_R(1e-3));
            o->x[1] = y[1] / y[2] + mvg_rng_range(&r, MVG_R(-1e-3), MVG_R(1e-3));
        }
    for (i = 0; i < 12 * SC; i++) d->x0[i] = Pt[i] + (i < 12 ? 0 : mvg_rng_range(&r, MVG_R(-1e-2), MVG_R(1e-2)));
    for (i = 0; i < 4 * SP; i++) d->x0[12 * SC + i] = Xt[i] + mvg_rng_range(&r, MVG_R(-1e-2), MVG_R(1e-2));
    memcpy(d->xt, Pt, sizeof Pt);
    memcpy(d->xt + 12 * SC, Xt, sizeof Xt);
}

static void scene_problem(mvg_ba_problem *pb, sdata *d, scene *s, int kron)
{
    int j;
    memset(pb, 0, sizeof *pb);
    pb->n_cams = SC;
    pb->n_points = SP;
    pb->cam_dim = 12;
    pb->cam_tan = 11;
    pb->point_dim = 4;
    pb->n_obs = d->n;
    pb->obs = d->obs;
    pb->project = sc_project;
    pb->plus = sc_plus;
    pb->user = s;
    pb->fixed_cams = d->fixc;
    s->kron = kron;
    s->bad_k = -1;
    for (j = 0; j < SC; j++) s->held[j] = (unsigned char)((7 * j + 2) % 12);   /* each once */
    pb->cam_held = kron ? s->held : NULL;
}

/* fixed tangent coordinates (fixed_params): camera 3's 0, 4 and 10, point
 * 5's 2, started at their true values (a start off the truth there would
 * move the constrained minimum along the scene's flat projective
 * directions, where LM crawls); NULL without fixf */
static unsigned char fixp[11 * SC + 4 * SP];

static mvg_real solve_cost(sdata *d, int kron, mvg_ba_solver solver, int fixf,
                           mvg_ba_report *rep)
{
    mvg_ba_problem pb;
    mvg_ba_options o;
    scene s;
    mvg_real x[12 * SC + 4 * SP];
    tu_arena t;
    mvg_status st;
    scene_problem(&pb, d, &s, kron);
    memset(fixp, 0, sizeof fixp);
    fixp[11 * 3 + 0] = fixp[11 * 3 + 4] = fixp[11 * 3 + 10] = 1;
    fixp[11 * SC + 4 * 5 + 2] = 1;
    pb.fixed_params = fixf ? fixp : NULL;
    mvg_ba_options_default(&o);
    o.solver = solver;
    o.max_iter = 50;
    memcpy(x, d->x0, sizeof x);
    if (fixf) {                                  /* the fixed entries at the truth */
        const int e[3] = {0, 4, 10};             /* (camera 3 holds entry 11) */
        int i;
        assert_int_equal(s.held[3], 11);
        for (i = 0; i < 3; i++) x[12 * 3 + e[i]] = d->xt[12 * 3 + e[i]];
        x[12 * SC + 4 * 5 + 2] = d->xt[12 * SC + 4 * 5 + 2];
    }
    tu_arena_open(&t, mvg_ba_workspace(&pb, &o));
    st = mvg_ba_solve(&pb, &o, x, rep, &t.a);
    tu_arena_close(&t, 0);
    assert_true(st == MVG_OK || st == MVG_ENOCONV);
    assert_true(rep->final_cost < rep->initial_cost);
    return rep->final_cost;
}

static void test_kron_solves(void **state)
{
    static sdata d;
    int seed;
    (void)state;
    for (seed = 1; seed <= 3; seed++) {
        mvg_ba_report r0, r1, r2, r3;
        mvg_real c0, c1, c2, c3;
        scene_make(&d, (uint64_t)(40 + seed));
        int fixf = seed == 2;                    /* with fixed coordinates */
        c0 = solve_cost(&d, 0, MVG_BA_DENSE, fixf, &r0);
        c1 = solve_cost(&d, 1, MVG_BA_DENSE, fixf, &r1);
        c2 = solve_cost(&d, 0, MVG_BA_CG, fixf, &r2);
        c3 = solve_cost(&d, 1, MVG_BA_CG, fixf, &r3);
        print_message("seed %d: cost %.9g -> dense %.9g / %.9g (%d / %d it), CG %.9g / %.9g\n",
                      seed, (double)r0.initial_cost, (double)c0, (double)c1, r0.iterations,
                      r1.iterations, (double)c2, (double)c3);
        /* the same minimum: the costs differ by the rounding of the two
         * arithmetics' paths (ftol 1e-6 stops either within that of the
         * minimum's cost), and a little of the start's rounding */
        assert_true(MVG_M(fabs)(c1 - c0) <= MVG_R(1e-6) * c0 + MVG_R(1e2) * MVG_EPS * r0.initial_cost);
        assert_true(MVG_M(fabs)(c3 - c2) <= MVG_R(1e-6) * c2 + MVG_R(1e2) * MVG_EPS * r2.initial_cost);
        assert_true(c0 < MVG_R(1e-3) * r0.initial_cost || c0 < MVG_R(1e-4));
#ifdef MVG_WITH_CHOLMOD
        {                                        /* the sparse blocks alike */
            mvg_ba_report r4, r5;
            mvg_real c4 = solve_cost(&d, 0, MVG_BA_CHOLMOD, fixf, &r4);
            mvg_real c5 = solve_cost(&d, 1, MVG_BA_CHOLMOD, fixf, &r5);
            print_message("seed %d: CHOLMOD %.9g / %.9g\n", seed, (double)c4, (double)c5);
            assert_true(MVG_M(fabs)(c5 - c4) <= MVG_R(1e-6) * c4 + MVG_R(1e2) * MVG_EPS * r4.initial_cost);
            assert_true(MVG_M(fabs)(c5 - c1) <= MVG_R(1e-6) * c1 + MVG_R(1e2) * MVG_EPS * r1.initial_cost);
        }
#endif
    }
}

/* --------------------------------------------------------- the contract */

static void test_kron_contract(void **state)
{
    static sdata d;
    mvg_ba_problem pb, q;
    mvg_ba_options o;
    mvg_ba_report rep;
    scene s;
    mvg_real x[12 * SC + 4 * SP];
    tu_arena t;
    size_t need, gen, kp = 0;
    (void)state;
    scene_make(&d, 77);
    scene_problem(&pb, &d, &s, 1);
    mvg_ba_options_default(&o);
    need = mvg_ba_workspace(&pb, &o);
    assert_true(need > 0 && need != SIZE_MAX);
    assert_int_equal(mvg_ba_workspace_bound(&pb, d.n, &o), need);
    q = pb;                                      /* A in place of Jc: 16 reals an */
    q.cam_held = NULL;                           /* observation less, 90 + 12 a camera */
    gen = mvg_ba_workspace(&q, &o);              /* and 90 more (Kd, Kr, Ks: ba_internal.h) */
    if (mvg__ba_red_kp()) kp = 90 * (SC * (SC - 1) / 2) * sizeof(mvg_real);   /* w.Kp (dense) */
    assert_true(need + 16 * sizeof(mvg_real) * (size_t)d.n <=
                gen + (102 * SC + 90) * sizeof(mvg_real) + kp + 7 * MVG_ALIGN);
    assert_true(need + 16 * sizeof(mvg_real) * (size_t)d.n + 7 * MVG_ALIGN >=
                gen + (102 * SC + 90) * sizeof(mvg_real) + kp);
    o.solver = MVG_BA_CG;                        /* none with CG */
    assert_int_equal(mvg_ba_workspace(&pb, &o), mvg_ba_workspace(&q, &o));
    mvg_ba_options_default(&o);
    /* sizes not the linear camera's */
    q = pb; q.cam_tan = 12;
    assert_int_equal(mvg_ba_workspace(&q, &o), 0);
    assert_int_equal(mvg_ba_workspace_bound(&q, d.n, &o), 0);
    memcpy(x, d.x0, sizeof x);
    tu_arena_open(&t, need);
    assert_int_equal(mvg_ba_solve(&q, &o, x, &rep, &t.a), MVG_EINVAL);
    q = pb; q.point_dim = 3; q.point_tan = 3;
    assert_int_equal(mvg_ba_solve(&q, &o, x, &rep, &t.a), MVG_EINVAL);
    q = pb; q.shared_dim = 1;
    assert_int_equal(mvg_ba_workspace(&q, &o), 0);
    /* a held index above 11: the solve and the workspace refuse it, the
     * bound reads no entry */
    q = pb;
    s.held[5] = 12;
    assert_int_equal(mvg_ba_solve(&q, &o, x, &rep, &t.a), MVG_EINVAL);
    assert_int_equal(mvg_ba_workspace(&q, &o), 0);
    assert_int_equal(mvg_ba_workspace_bound(&q, d.n, &o), need);
    s.held[5] = (unsigned char)((7 * 5 + 2) % 12);
    assert_memory_equal(x, d.x0, sizeof x);
    tu_arena_close(&t, 0);
    /* one byte short: MVG_ENOMEM, x untouched */
    tu_arena_open(&t, need - 1);
    assert_int_equal(mvg_ba_solve(&pb, &o, x, &rep, &t.a), MVG_ENOMEM);
    assert_memory_equal(x, d.x0, sizeof x);
    tu_arena_close(&t, 0);
    /* a non-finite A at the start: MVG_ENONFINITE, x untouched */
    tu_arena_open(&t, need);
    s.bad_k = 17;
    s.bad_v = (mvg_real)NAN;
    assert_int_equal(mvg_ba_solve(&pb, &o, x, &rep, &t.a), MVG_ENONFINITE);
    s.bad_v = (mvg_real)INFINITY;
    assert_int_equal(mvg_ba_solve(&pb, &o, x, &rep, &t.a), MVG_ENONFINITE);
    assert_memory_equal(x, d.x0, sizeof x);
    tu_arena_close(&t, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kron_blocks),
        cmocka_unit_test(test_kron_solves),
        cmocka_unit_test(test_kron_contract),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

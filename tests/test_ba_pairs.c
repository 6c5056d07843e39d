/* tests/test_ba_pairs.c - the Schur pass's camera-pair kernel,
 * mvg__ba_red_sub_pairs (src/opt/ba_reduced.c): for one observation a of a
 * point, every block (blk_a, blk_b), blk_b <= blk_a, of the reduced
 * matrix -= Jc_a^T (Q Jp_b^T - [b == self] I) Jc_b.  Checked entry by
 * entry against that formula written out here in the order the kernel
 * documents (M summed over the point's coordinates, T = M Jc_b, c - (a0 t0
 * + a1 t1)): the same bits on the fixed sizes (ct 6, 9, 11), their AVX2
 * copies where the processor runs them, and the loops (ct 4, 7; points of
 * 2 and 4 coordinates); the dense packed matrix with and without a shared
 * block, and CG's diagonal blocks (!full); fixed cameras (blk -1) and
 * blocks after a's untouched; one call on a run of observations the same
 * bits as the calls on its pieces (the Schur pass's runs for a point with
 * more observations than its table).  And the per-observation test of the
 * Jacobian rows (ba_points.c, ba_all_finite, a sum of v - v): +Inf, -Inf
 * and NaN in any block, first or last entry, stop a whole solve with
 * MVG_ENONFINITE and the input untouched. */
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

enum { NC = 5, CTMAX = 11, STMAX = 5, PTMAX = 4, NOB = 9, SELF = 4, /* ob[SELF] is oa */
       NRMAX = STMAX + CTMAX * NC, NPK = NRMAX * (NRMAX + 1) / 2 };

typedef struct setup {
    mvg__ba_ctx c;
    mvg_real Jc[NOB][2 * CTMAX], Jp[NOB][2 * PTMAX], Jca[2 * CTMAX], Jpa[2 * PTMAX];
    mvg_real Q[2 * PTMAX], T[2 * (CTMAX > STMAX ? CTMAX : STMAX)];
    mvg__ba_pobs ob[NOB], oa;
} setup;

static void setup_make(setup *s, int st, int ct, int pt, int full, uint64_t seed)
{
    mvg_rng r;
    int i, b;
    memset(s, 0, sizeof *s);
    s->c.d.C = NC;
    s->c.d.ct = ct;
    s->c.d.st = st;
    s->c.d.pt = pt;
    s->c.d.hs = st > 0;
    s->c.d.nb = NC + s->c.d.hs;
    s->c.d.nr = st + ct * NC;
    s->c.full = full;
    s->c.w.T = s->T;
    mvg_rng_seed(&r, seed);
    for (b = 0; b < NOB; b++) {
        for (i = 0; i < 2 * ct; i++) s->Jc[b][i] = mvg_rng_range(&r, MVG_R(-2.0), MVG_R(2.0));
        for (i = 0; i < 2 * pt; i++) s->Jp[b][i] = mvg_rng_range(&r, MVG_R(-2.0), MVG_R(2.0));
        s->ob[b].Jc = s->Jc[b];
        s->ob[b].Jp = s->Jp[b];
        /* cameras 0..NC-1 in a scrambled order, some twice, one fixed */
        s->ob[b].blk = s->c.d.hs + (int)((b * 3 + 1) % NC);
        if (b == 5) s->ob[b].blk = -1;
        if (b == 8) s->ob[b].blk = s->c.d.hs + 3;   /* a's camera twice */
    }
    for (i = 0; i < 2 * pt; i++) s->Q[i] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
    s->oa = s->ob[SELF];                         /* camera 3: blocks of 0..3 written, */
}                                                /* 4's (after it) not */

/* Index of entry (i, j), j <= i in the lower triangle, of block (a, b) in
 * the layout the ctx's back end uses: dense packed rows, or (!full) the
 * packed diagonal blocks one after the other. */
static size_t ent(const mvg__ba_ctx *c, int a, int b, int i, int j)
{
    const mvg__ba_dims *d = &c->d;
    if (c->full) {
        size_t row = (size_t)(mvg__ba_boff(d, a) + i);
        return row * (row + 1) / 2 + (size_t)(mvg__ba_boff(d, b) + j);
    } else {
        size_t off = 0;
        int k;
        assert_int_equal(a, b);
        for (k = 0; k < a; k++) off += mvg__ba_tri((size_t)mvg__ba_bsize(d, k));
        return off + mvg__ba_tri((size_t)i) + (size_t)j;
    }
}

static size_t nent(const mvg__ba_ctx *c)
{
    const mvg__ba_dims *d = &c->d;
    return c->full ? mvg__ba_tri((size_t)d->nr)
                   : mvg__ba_tri((size_t)d->st) + (size_t)d->C * mvg__ba_tri((size_t)d->ct);
}

/* The documented arithmetic, written out. */
static void reference(const setup *s, const mvg__ba_pobs *ob, int n, int self, mvg_real *R)
{
    const mvg__ba_ctx *c = &s->c;
    int ct = c->d.ct, pt = c->d.pt, b, i, j, l;
    for (b = 0; b < n; b++) {
        const mvg__ba_pobs *o = ob + b;
        mvg_real m0, m1, m2, m3, T0[CTMAX], T1[CTMAX];
        if (o->blk < 0 || o->blk > s->oa.blk || (!c->full && o->blk != s->oa.blk)) continue;
        m0 = m3 = b == self ? MVG_R(-1.0) : 0;
        m1 = m2 = 0;
        for (l = 0; l < pt; l++) {
            m0 += s->Q[l] * o->Jp[l];
            m1 += s->Q[l] * o->Jp[pt + l];
            m2 += s->Q[pt + l] * o->Jp[l];
            m3 += s->Q[pt + l] * o->Jp[pt + l];
        }
        for (j = 0; j < ct; j++) {
            T0[j] = m0 * o->Jc[j] + m1 * o->Jc[ct + j];
            T1[j] = m2 * o->Jc[j] + m3 * o->Jc[ct + j];
        }
        for (i = 0; i < ct; i++)
            for (j = 0; j < (o->blk == s->oa.blk ? i + 1 : ct); j++) {
                mvg_real *e = &R[ent(c, s->oa.blk, o->blk, i, j)];
                *e -= s->oa.Jc[i] * T0[j] + s->oa.Jc[ct + i] * T1[j];
            }
    }
}

static mvg_real R0[NPK + 1], R1[NPK + 1], Rr[NPK + 1], Rs[NPK + 1];

/* One configuration: plain, wide and the pieces against the reference,
 * every entry of the matrix (those not written keep their value) and one
 * guard entry past its end. */
static void pairs_bits(int st, int ct, int pt, int full)
{
    setup s;
    mvg_rng r;
    size_t ne, i, nchanged = 0;
    int v, runs[] = {0, 4, 7, NOB}, k;
    setup_make(&s, st, ct, pt, full, (uint64_t)(100 * ct + 10 * pt + st + full));
    ne = nent(&s.c);
    mvg_rng_seed(&r, 7);
    for (i = 0; i <= ne; i++)
        R0[i] = R1[i] = Rr[i] = Rs[i] = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
    for (v = 0; v < 2; v++) {
        s.c.wide = v ? mvg__ba_red_wide() : 0;
        s.c.w.R = v ? R1 : R0;
        mvg__ba_red_sub_pairs(&s.c, &s.oa, s.Q, s.ob, NOB, SELF);
    }
    s.c.wide = mvg__ba_red_wide();               /* the same in runs */
    s.c.w.R = Rs;
    for (k = 0; k + 1 < (int)(sizeof runs / sizeof runs[0]); k++)
        mvg__ba_red_sub_pairs(&s.c, &s.oa, s.Q, s.ob + runs[k], runs[k + 1] - runs[k],
                              SELF >= runs[k] && SELF < runs[k + 1] ? SELF - runs[k] : -1);
    mvg_rng_seed(&r, 7);
    for (i = 0; i <= ne; i++) nchanged += Rr[i] != mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
    assert_true(nchanged == 0);
    reference(&s, s.ob, NOB, SELF, Rr);
    mvg_rng_seed(&r, 7);
    for (i = 0; i <= ne; i++) nchanged += Rr[i] != mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
    assert_true(nchanged > 0 && nchanged < ne);  /* some entries written, not all */
    assert_memory_equal(R0, Rr, sizeof(mvg_real) * (ne + 1));
    assert_memory_equal(R1, Rr, sizeof(mvg_real) * (ne + 1));
    assert_memory_equal(Rs, Rr, sizeof(mvg_real) * (ne + 1));
}

static void test_pairs_fixed_sizes(void **state)
{
    (void)state;
    pairs_bits(0, 11, 3, 1);                     /* stage 1 */
    pairs_bits(5, 6, 3, 1);                      /* stage 6 (shared K block) */
    pairs_bits(0, 9, 3, 1);                      /* BAL */
    pairs_bits(0, 6, 3, 1);
    print_message("pair kernel: AVX2 copy %s\n",
                  mvg__ba_red_wide() ? "run" : "not run (no AVX2)");
}

static void test_pairs_loops(void **state)
{
    (void)state;
    pairs_bits(0, 11, 2, 1);                     /* fixed ct, point of 2 */
    pairs_bits(0, 9, 4, 1);                      /* point of 4 (homogeneous) */
    pairs_bits(0, 4, 3, 1);                      /* ct without a kernel */
    pairs_bits(4, 7, 4, 1);
}

static void test_pairs_cg_blocks(void **state)
{
    (void)state;
    pairs_bits(0, 11, 3, 0);                     /* CG: the diagonal block only */
    pairs_bits(5, 6, 3, 0);
    pairs_bits(0, 7, 2, 0);
}

/* A single observation alone (a fixed point, or one not held): b == self
 * only, M = -I + Q Jp^T; with Q = 0 the block gets exactly Jc^T Jc's
 * lower triangle added (c - (a0 (-j0) + a1 (-j1))). */
static void test_pairs_self_only(void **state)
{
    setup s;
    size_t ne, i;
    int ct = 11, k, j;
    (void)state;
    setup_make(&s, 0, ct, 3, 1, 3);
    memset(s.Q, 0, sizeof s.Q);
    ne = nent(&s.c);
    for (i = 0; i <= ne; i++) R0[i] = Rr[i] = 0;
    s.c.wide = mvg__ba_red_wide();
    s.c.w.R = R0;
    mvg__ba_red_sub_pairs(&s.c, &s.oa, s.Q, &s.oa, 1, 0);
    for (k = 0; k < ct; k++)
        for (j = 0; j <= k; j++) {
            mvg_real t0 = -s.oa.Jc[j], t1 = -s.oa.Jc[ct + j];
            Rr[ent(&s.c, s.oa.blk, s.oa.blk, k, j)] -= s.oa.Jc[k] * t0 + s.oa.Jc[ct + k] * t1;
        }
    assert_memory_equal(R0, Rr, sizeof(mvg_real) * (ne + 1));
    assert_true(R0[ent(&s.c, s.oa.blk, s.oa.blk, 0, 0)] > 0);
}

/* A linear model with a shared block: pred = s[0..1] + c[0..1] c[2] +
 * X[0..1] (shared 2, camera 3, point 2); Jacobians exact.  bad_k, bad_blk
 * (0 shared, 1 camera, 2 point), bad_at (entry) and bad_v: one entry of
 * one observation's Jacobian replaced. */
static int bad_k, bad_blk, bad_at;
static mvg_real bad_v;
static int lin_project(void *user, int k, int cam, int pt, const mvg_real *sh,
                       const mvg_real *c, const mvg_real *X, mvg_real pred[2],
                       mvg_real *Js, mvg_real *Jc, mvg_real *Jp)
{
    (void)user;
    (void)cam;
    (void)pt;
    pred[0] = sh[0] + c[0] * c[2] + X[0];
    pred[1] = sh[1] + c[1] * c[2] + X[1];
    if (Jc) {
        mvg_real jc[6], jp[4] = {1, 0, 0, 1}, js[4] = {1, 0, 0, 1};
        jc[0] = c[2]; jc[1] = 0; jc[2] = c[0];
        jc[3] = 0; jc[4] = c[2]; jc[5] = c[1];
        if (k == bad_k) (bad_blk == 0 ? js : bad_blk == 1 ? jc : jp)[bad_at] = bad_v;
        memcpy(Jc, jc, sizeof jc);
        memcpy(Jp, jp, sizeof jp);
        memcpy(Js, js, sizeof js);
    }
    return 0;
}

static void test_nonfinite_rows(void **state)
{
    enum { C = 3, P = 4, N = C * P, NX = 2 + 3 * C + 2 * P };
    mvg_ba_obs obs[N];
    mvg_ba_problem pb;
    mvg_ba_options o;
    mvg_ba_report rep;
    mvg_real x[NX], x0[NX];
    const mvg_real vals[3] = {(mvg_real)INFINITY, -(mvg_real)INFINITY, (mvg_real)NAN};
    const int last[3] = {3, 5, 3};
    int i, v, blk, at, cases = 0;
    tu_arena t;
    (void)state;
    for (i = 0; i < N; i++) {
        obs[i].cam = i % C;
        obs[i].point = i / C;
        obs[i].x[0] = MVG_R(0.1) * (mvg_real)i;
        obs[i].x[1] = MVG_R(-0.05) * (mvg_real)i;
    }
    for (i = 0; i < NX; i++) x0[i] = MVG_R(0.5) + MVG_R(0.01) * (mvg_real)i;
    memset(&pb, 0, sizeof pb);
    pb.n_cams = C;
    pb.n_points = P;
    pb.shared_dim = 2;
    pb.cam_dim = 3;
    pb.point_dim = 2;
    pb.n_obs = N;
    pb.obs = obs;
    pb.project = lin_project;
    pb.fixed_cams = NULL;
    mvg_ba_options_default(&o);
    bad_k = -1;                                  /* the clean problem solves */
    memcpy(x, x0, sizeof x);
    tu_arena_open(&t, mvg_ba_workspace(&pb, &o));
    assert_true(mvg_ba_solve(&pb, &o, x, &rep, &t.a) == MVG_OK);
    tu_arena_close(&t, 0);
    for (v = 0; v < 3; v++)
        for (blk = 0; blk < 3; blk++)
            for (at = 0; at <= last[blk]; at += last[blk]) {
                bad_k = 7;
                bad_blk = blk;
                bad_at = at;
                bad_v = vals[v];
                memcpy(x, x0, sizeof x);
                tu_arena_open(&t, mvg_ba_workspace(&pb, &o));
                assert_int_equal(mvg_ba_solve(&pb, &o, x, &rep, &t.a), MVG_ENONFINITE);
                tu_arena_close(&t, 0);
                assert_memory_equal(x, x0, sizeof x);
                cases++;
            }
    assert_int_equal(cases, 18);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pairs_fixed_sizes),
        cmocka_unit_test(test_pairs_loops),
        cmocka_unit_test(test_pairs_cg_blocks),
        cmocka_unit_test(test_pairs_self_only),
        cmocka_unit_test(test_nonfinite_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

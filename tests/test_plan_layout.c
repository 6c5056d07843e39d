/* tests/test_plan_layout.c - the drivers' allocation plans against their
 * runs where the layout has two regions (issue 22, footprint): the robust
 * route's inliers' list is allocated when the robust stage 1 has returned,
 * so stage 1 runs below it and every later stage (Kanatani's
 * factorization too, when few outliers leave it the projective stage)
 * above it.  For both routes (mvg_reconstruct_uncalibrated,
 * mvg_kanatani_reconstruct), default and small-RAM options (CG bundles),
 * on the Table 2 scene clean (Kanatani factorizes) and with mismatches
 * (sequential): an arena of exactly the query runs to MVG_OK, its
 * high-water mark within the query, canaries intact, the arena given
 * back; one byte short gives MVG_ENOMEM with the result untouched.  And
 * the layout itself: Hartley's query stays below stage 1's own query plus
 * the inliers' list (it held both, one on the other, before); since issue
 * 22's session 9 Hartley's route keeps no inliers' list at all (stages 2-6
 * read the input with stage 1's verdicts): what it allocates when stage 1
 * has returned - the report, the re-admission's counts, stages 3-6's pool
 * and the two Euclidean models - is less than a list. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "recon_scene.h"
#include "mvg/kanatani.h"

static rs_scene S;

typedef struct pl_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];
    unsigned char vok[RS_MAXV], pok[RS_MAXP];
    mvg_reconstruct_result res;
} pl_out;

static pl_out O;

static void out_init(pl_out *p)
{
    memset(p, 0x5c, sizeof *p);
    memset(&p->res, 0, sizeof p->res);
    p->res.R = p->R;
    p->res.t = p->t;
    p->res.X = p->X;
    p->res.view_ok = p->vok;
    p->res.point_ok = p->pok;
}

/* the scene: Table 2, 15 x 50, sigma 1 px; mismatches: every 37th
 * observation moved by 40-120 px */
static void scene(int mismatches)
{
    mvg_synth_options so;
    int k;
    mvg_synth_options_table2(&so);
    so.n_views = 15;
    so.n_points = 50;
    so.sigma = 1;
    rs_make(&S, &so, 1, 0);
    if (mismatches)
        for (k = 0; k < S.tracks.n_obs; k += 37) S.obs[k].x += MVG_R(40.0) * (mvg_real)(k % 3 + 1);
}

/* route 0: Hartley, 1: Kanatani; lowmem: CG in both bundles */
static size_t query(int route, int lowmem)
{
    if (route == 0) {
        mvg_reconstruct_options o;
        mvg_reconstruct_options_default(&o);
        if (lowmem) o.proj.solver = o.ebundle.solver = MVG_BA_CG;
        return mvg_reconstruct_uncalibrated_workspace(&S.tracks, &o);
    } else {
        mvg_kanatani_options o;
        mvg_kanatani_options_default(&o);
        if (lowmem) o.seq.solver = o.ebundle.solver = MVG_BA_CG;
        return mvg_kanatani_reconstruct_workspace(&S.tracks, &o);
    }
}

static mvg_status run(int route, int lowmem, mvg_arena *a)
{
    if (route == 0) {
        mvg_reconstruct_options o;
        mvg_reconstruct_report rep;
        mvg_reconstruct_options_default(&o);
        if (lowmem) o.proj.solver = o.ebundle.solver = MVG_BA_CG;
        return mvg_reconstruct_uncalibrated(&S.tracks, &o, &O.res, &rep, a);
    } else {
        mvg_kanatani_options o;
        mvg_kanatani_report rep;
        mvg_kanatani_options_default(&o);
        if (lowmem) o.seq.solver = o.ebundle.solver = MVG_BA_CG;
        return mvg_kanatani_reconstruct(&S.tracks, &o, &O.res, &rep, a);
    }
}

static void check_all(int mismatches)
{
    int route, lowmem;
    scene(mismatches);
    for (route = 0; route < 2; route++)
        for (lowmem = 0; lowmem < 2; lowmem++) {
            size_t q = query(route, lowmem), i;
            tu_arena t;
            pl_out before;
            mvg_status st;
            assert_true(q > 0 && q != SIZE_MAX);
            /* exactly the query */
            out_init(&O);
            tu_arena_open(&t, q);
            st = run(route, lowmem, &t.a);
            if (st != MVG_OK)
                print_error("route %d lowmem %d mismatches %d: %s with the query's %lu bytes\n",
                            route, lowmem, mismatches, mvg_status_name(st), (unsigned long)q);
            assert_ok(st);
            assert_true(mvg_arena_high_water(&t.a) <= q);
            assert_true(O.res.rms > 0 && O.res.rms < MVG_R(2.0));
            tu_arena_close(&t, 0);
            /* one byte short: ENOMEM, nothing written */
            out_init(&O);
            before = O;
            tu_arena_open(&t, q - 1);
            assert_status(run(route, lowmem, &t.a), MVG_ENOMEM);
            for (i = 0; i < sizeof O.R / sizeof O.R[0]; i++)
                assert_memory_equal(&O.R[i], &before.R[i], sizeof O.R[i]);
            assert_memory_equal(O.X, before.X, sizeof O.X);
            assert_memory_equal(O.vok, before.vok, sizeof O.vok);
            tu_arena_close(&t, 0);
        }
}

static void test_clean(void **state)
{
    (void)state;
    check_all(0);
}

static void test_mismatches(void **state)
{
    (void)state;
    check_all(1);
}

/* stage 1 no longer runs above the inliers' list.  Checked on the run
 * itself (the progress callback sees the arena at each stage's start):
 * when stage 1 starts, less than the list's bytes are taken (the
 * pipeline's own arrays); when stage 2 starts (stage 1 returned), the
 * list has been taken above them.
 * With the default options also the plan's shape: the query below stage
 * 1's query plus the list (both stacked would need more).  The small-RAM
 * stage 1 reads the input through the normalization (no copy: issue 22),
 * so there stages 2-6 with the list, not stage 1, set the query, and that
 * shape does not hold (nor need to). */
typedef struct lay_probe {
    mvg_arena *a;
    size_t used[8];
    int seen[8];
} lay_probe;

static int lay_cb(void *user, int stage)
{
    lay_probe *p = (lay_probe *)user;
    if (stage >= 0 && stage < 8 && !p->seen[stage]) {
        p->seen[stage] = 1;
        p->used[stage] = mvg_arena_mark(p->a);
    }
    return 0;
}

static void test_layout(void **state)
{
    int lowmem;
    (void)state;
    scene(1);
    for (lowmem = 0; lowmem < 2; lowmem++) {
        mvg_reconstruct_options o;
        mvg_reconstruct_report rep;
        size_t q, q1, list;
        lay_probe p;
        tu_arena t;
        mvg_reconstruct_options_default(&o);
        if (lowmem) o.proj.solver = o.ebundle.solver = MVG_BA_CG;
        q = mvg_reconstruct_uncalibrated_workspace(&S.tracks, &o);
        q1 = mvg_recon_projective_workspace(&S.tracks, &o.proj);
        list = (size_t)S.tracks.n_obs * sizeof(mvg_obs);
        assert_true(q1 > 0 && q1 != SIZE_MAX && q > 0 && q != SIZE_MAX);
        if (!lowmem) {
            if (!(q < q1 + list))
                print_error("query %lu >= stage 1's %lu + the list's %lu\n", (unsigned long)q,
                            (unsigned long)q1, (unsigned long)list);
            assert_true(q < q1 + list);
        }
        memset(&p, 0, sizeof p);
        out_init(&O);
        tu_arena_open(&t, q);
        p.a = &t.a;
        o.progress = lay_cb;
        o.progress_user = &p;
        assert_ok(mvg_reconstruct_uncalibrated(&S.tracks, &o, &O.res, &rep, &t.a));
        assert_true(p.seen[1] && p.seen[2]);
        if (!(p.used[1] < list && p.used[2] > p.used[1] && p.used[2] < p.used[1] + list))
            print_error("lowmem %d: taken at stage 1 %lu, at stage 2 %lu, list %lu\n", lowmem,
                        (unsigned long)p.used[1], (unsigned long)p.used[2], (unsigned long)list);
        assert_true(p.used[1] < list);                  /* no list below stage 1 */
        assert_true(p.used[2] > p.used[1]);             /* the later stages' state after it, */
        assert_true(p.used[2] < p.used[1] + list);      /* and no list in it */
        tu_arena_close(&t, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clean),
        cmocka_unit_test(test_mismatches),
        cmocka_unit_test(test_layout),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_contracts.c - the headers' promises under hostile input, table
 * driven (issue 19's battery).
 *
 * 1. Every routine of tests/test_workspace.c's table (its fixtures and run
 *    functions are reused: that file is included here with its main
 *    renamed) is run with EVERY arena size below its query's value - all
 *    of them up to 4096 bytes, and above that the first and last 512 and a
 *    stride of (query / 256) between - and must return MVG_ENOMEM with
 *    every output (sentinel-filled) untouched, the arena given back, its
 *    canaries intact, and its inputs (the whole fixture struct) equal to a
 *    copy taken before; at the query's value it must succeed, inputs
 *    still untouched.
 * 2. A table of calls of public routines with one argument spoiled at a
 *    time - each pointer NULL, a negative and a zero dimension, a leading
 *    dimension one too small, a NaN and an Inf entry - giving the status
 *    the header names, outputs untouched on failure, inputs untouched. */
#define main test_workspace_main
#include "test_workspace.c"
#undef main
#include "mvg/horn.h"
#include "mvg/normalize.h"
#include "mvg/recon.h"

/* ------------------------------------------------ 1. every arena size */

static unsigned char FSNAP[sizeof F];

static long n_sizes;

static void sizes_entry(const ws_entry *e)
{
    size_t q = e->query(), sz, step = q / 256 ? q / 256 : 1;
    tu_arena t;
    mvg_status st;
    assert_true(q > 0 && q != SIZE_MAX);
    memcpy(FSNAP, &F, sizeof F);
    for (sz = 0; sz < q;) {
        fill_out(e);
        tu_arena_open(&t, sz);
        st = e->run(&t.a);
        if (st != MVG_ENOMEM) {
            print_error("%s: %s with %zu bytes (query %zu), expected MVG_ENOMEM\n", e->name,
                        mvg_status_name(st), sz, q);
            fail();
        }
        if (out_changed() >= 0) {
            print_error("%s: %zu bytes (query %zu): MVG_ENOMEM wrote output byte %ld\n", e->name,
                        sz, q, out_changed());
            fail();
        }
        tu_arena_close(&t, 0);
        if (memcmp(FSNAP, &F, sizeof F) != 0) {
            print_error("%s: %zu bytes: an input changed\n", e->name, sz);
            fail();
        }
        n_sizes++;
        if (q <= 4096 || sz < 512 || sz + 512 >= q) sz++;
        else sz = sz + step + 512 >= q ? q - 512 : sz + step;
    }
    fill_out(e);
    tu_arena_open(&t, q);
    assert_ok(e->run(&t.a));
    tu_arena_close(&t, 0);
    if (memcmp(FSNAP, &F, sizeof F) != 0) {
        print_error("%s: an input changed on success\n", e->name);
        fail();
    }
}

static void test_every_size(void **state)
{
    size_t k;
    (void)state;
    for (k = 0; k < sizeof table / sizeof table[0]; k++) sizes_entry(&table[k]);
    print_message("%lu routines, %ld arena sizes below their queries: MVG_ENOMEM, nothing "
                  "written\n", (unsigned long)(sizeof table / sizeof table[0]), n_sizes);
}

/* ------------------------------------------------- 2. spoiled arguments */

/* A call with one argument spoiled: which = 0 is the valid call; the
 * others spoil one argument each and return the status to expect
 * (MVG_STATUS_COUNT_ past the last case). */
typedef mvg_status (*call_fn)(int which, mvg_arena *ws, mvg_status *expect);

static mvg_real IN[256];     /* a copy of the inputs a case may spoil */
#define NAN_R ((mvg_real)NAN)
#define INF_R ((mvg_real)INFINITY)

/* eig: n, A, lda, w, V, ldv, ws */
static mvg_status c_eig(int which, mvg_arena *ws, mvg_status *ex)
{
    int n = 6, lda = 8, ldv = 6;
    const mvg_real *A = F.A;
    mvg_real *w = OUTR(0), *V = OUTR(8);
    *ex = MVG_EINVAL;
    switch (which) {
    case 0: *ex = MVG_OK; break;
    case 1: A = NULL; break;
    case 2: w = NULL; break;
    case 3: n = -1; break;
    case 4: lda = 5; break;
    case 5: ldv = 5; break;
    case 6: memcpy(IN, F.A, 64 * sizeof(mvg_real)); IN[9] = NAN_R; A = IN; break;
    case 7: memcpy(IN, F.A, 64 * sizeof(mvg_real)); IN[16] = INF_R; A = IN; break;
    case 8: ws = NULL; break;
    case 9: n = 0; *ex = MVG_OK; break;
    default: *ex = MVG_STATUS_COUNT_; return MVG_OK;
    }
    return mvg_eig_jacobi(n, A, lda, w, V, ldv, NULL, ws);
}

/* svd: m, n, A, lda, s, U, ldu, V, ldv, flags, ws */
static mvg_status c_svd(int which, mvg_arena *ws, mvg_status *ex)
{
    int m = 7, n = 4, lda = 8, ldu = 4, ldv = 4, flags = 0;
    const mvg_real *A = F.A;
    mvg_real *s = OUTR(0), *U = OUTR(8), *V = OUTR(40);
    *ex = MVG_EINVAL;
    switch (which) {
    case 0: *ex = MVG_OK; break;
    case 1: A = NULL; break;
    case 2: s = NULL; break;
    case 3: m = -1; break;
    case 4: n = -2; break;
    case 5: lda = 3; break;
    case 6: ldu = 3; break;
    case 7: ldv = 3; break;
    case 8: flags = 4; break;
    case 9: memcpy(IN, F.A, 64 * sizeof(mvg_real)); IN[3] = NAN_R; A = IN; break;
    case 10: memcpy(IN, F.A, 64 * sizeof(mvg_real)); IN[50] = -INF_R; A = IN; break;
    case 11: ws = NULL; break;
    case 12: m = 0; *ex = MVG_OK; break;
    default: *ex = MVG_STATUS_COUNT_; return MVG_OK;
    }
    return mvg_svd(m, n, A, lda, s, U, ldu, V, ldv, flags, ws);
}

/* lu_solve: n, nrhs, A, lda, B (in/out), ldb, ws */
static mvg_status c_lu(int which, mvg_arena *ws, mvg_status *ex)
{
    int n = 6, nrhs = 2, lda = 6, ldb = 2;
    const mvg_real *A = F.S6;
    mvg_real *B = OUTR(0);
    *ex = MVG_EINVAL;
    memcpy(OUTR(0), F.B, 12 * sizeof(mvg_real));
    memcpy(SNAP.b, O.b, sizeof O.b);
    switch (which) {
    case 0: *ex = MVG_OK; break;
    case 1: A = NULL; break;
    case 2: B = NULL; break;
    case 3: n = -1; break;
    case 4: nrhs = -1; break;
    case 5: lda = 5; break;
    case 6: ldb = 1; break;
    case 7: memcpy(IN, F.S6, 36 * sizeof(mvg_real)); IN[7] = NAN_R; A = IN; break;
    case 8: memcpy(OUTR(0), F.B, 12 * sizeof(mvg_real)); OUTR(0)[3] = INF_R;
            memcpy(SNAP.b, O.b, sizeof O.b); break;
    case 9: ws = NULL; break;
    default: *ex = MVG_STATUS_COUNT_; return MVG_OK;
    }
    return mvg_lu_solve(n, nrhs, A, lda, B, ldb, ws);
}

/* horn: n, A, ldA, B, ldB, flags, R, t, s, rms, ws */
static mvg_status c_horn(int which, mvg_arena *ws, mvg_status *ex)
{
    int n = GP, lda = 3, ldb = 3, flags = MVG_HORN_SCALE;
    const mvg_real *A = F.X, *B = F.X;
    *ex = MVG_EINVAL;
    switch (which) {
    case 0: *ex = MVG_OK; break;
    case 1: A = NULL; break;
    case 2: B = NULL; break;
    case 3: n = -1; break;
    case 4: lda = 2; break;
    case 5: ldb = 2; break;
    case 6: flags = 8; break;
    case 7: memcpy(IN, F.X, 3 * GP * sizeof(mvg_real)); IN[4] = NAN_R; A = IN; break;
    case 8: memcpy(IN, F.X, 3 * GP * sizeof(mvg_real)); IN[7] = INF_R; B = IN; break;
    case 9: ws = NULL; break;
    case 10: n = 2; *ex = MVG_EDEGENERATE; break;
    case 11: n = 0; *ex = MVG_EDEGENERATE; break;
    default: *ex = MVG_STATUS_COUNT_; return MVG_OK;
    }
    return mvg_horn_align(n, A, lda, B, ldb, flags, OUTR(0), OUTR(9), OUTR(12), OUTR(13), ws);
}

/* 8-point: n, x1, ld1, x2, ld2, F, ws */
static mvg_status c_f8(int which, mvg_arena *ws, mvg_status *ex)
{
    int n = GP, ld1 = 2, ld2 = 2;
    const mvg_real *x1 = X1, *x2 = X2;
    mvg_real *Fo = OUTR(0);
    *ex = MVG_EINVAL;
    switch (which) {
    case 0: *ex = MVG_OK; break;
    case 1: x1 = NULL; break;
    case 2: x2 = NULL; break;
    case 3: Fo = NULL; break;
    case 4: n = -1; break;
    case 5: ld1 = 1; break;
    case 6: ld2 = 1; break;
    case 7: memcpy(IN, X1, 2 * GP * sizeof(mvg_real)); IN[11] = NAN_R; x1 = IN; break;
    case 8: memcpy(IN, X2, 2 * GP * sizeof(mvg_real)); IN[0] = INF_R; x2 = IN; break;
    case 9: ws = NULL; break;
    case 10: n = 7; *ex = MVG_EDEGENERATE; break;
    case 11: n = 0; *ex = MVG_EDEGENERATE; break;
    default: *ex = MVG_STATUS_COUNT_; return MVG_OK;
    }
    return mvg_fundamental_8pt(n, x1, ld1, x2, ld2, Fo, ws);
}

/* tracks validate: the list itself spoiled */
static mvg_status c_tracks(int which, mvg_arena *ws, mvg_status *ex)
{
    static mvg_obs ob[RS_MAXV * RS_MAXP];
    mvg_tracks t = RS.tracks;
    mvg_tracks_info *info = (mvg_tracks_info *)(void *)OUTR(0);
    *ex = MVG_EINVAL;
    memcpy(ob, RS.tracks.obs, sizeof(mvg_obs) * (size_t)RS.tracks.n_obs);
    t.obs = ob;
    switch (which) {
    case 0: *ex = MVG_OK; break;
    case 1: t.obs = NULL; break;
    case 2: t.n_views = -1; break;
    case 3: t.n_tracks = -1; break;
    case 4: t.n_obs = -1; break;
    case 5: ob[3].x = NAN_R; break;
    case 6: ob[5].y = -INF_R; break;
    case 7: ob[2].view = t.n_views; break;
    case 8: ob[2].track = -1; break;
    case 9: ob[4] = ob[3]; break;           /* a pair listed twice */
    case 10: ws = NULL; break;
    case 11: info = NULL; *ex = MVG_OK; break;    /* "may be NULL" */
    default: *ex = MVG_STATUS_COUNT_; return MVG_OK;
    }
    {
        mvg_status st = mvg_tracks_validate(&t, info, ws);
        /* validate reports into info whatever its status: not an output
         * "untouched on failure" */
        memcpy(SNAP.b, O.b, sizeof O.b);
        return st;
    }
}

/* the reconstruction, both methods: spoiled tracks and results */
static mvg_status c_recon(int which, mvg_arena *ws, mvg_status *ex, int method)
{
    static mvg_obs ob[RS_MAXV * RS_MAXP];
    mvg_tracks t = RS.tracks;
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_status st;
    mvg_reconstruct_options_default(&o);
    o.method = method;
    memcpy(ob, RS.tracks.obs, sizeof(mvg_obs) * (size_t)RS.tracks.n_obs);
    t.obs = ob;
    memset(&res, 0, sizeof res);
    res.R = OUTR(0);
    res.t = OUTR(9 * RS_MAXV);
    res.X = OUTR(12 * RS_MAXV);
    res.view_ok = (unsigned char *)(void *)OUTR(12 * RS_MAXV + 3 * RS_MAXP);
    res.point_ok = res.view_ok + RS_MAXV;
    *ex = MVG_EINVAL;
    switch (which) {
    case 0: *ex = MVG_OK; return MVG_OK;   /* the valid run: test_invariance; here refusals */
    case 1: t.obs = NULL; break;
    case 2: t.n_views = -1; break;
    case 3: t.n_tracks = -1; break;
    case 4: t.n_obs = -1; break;
    case 5: ob[3].x = NAN_R; break;
    case 6: ob[5].y = INF_R; break;
    case 7: ob[2].view = t.n_views; break;
    case 8: ob[4] = ob[3]; break;
    case 9: res.R = NULL; break;
    case 10: res.t = NULL; break;
    case 11: res.X = NULL; break;
    case 12: res.view_ok = NULL; break;
    case 13: res.point_ok = NULL; break;
    case 14: ws = NULL; break;
    case 15: o.search.n_candidates = -1; break;
    case 16: t.n_views = 2; t.n_obs = 2 * RS.m; *ex = MVG_EDEGENERATE; break;
    case 17: t.n_views = 0; t.n_obs = 0; t.n_tracks = 0; *ex = MVG_EDEGENERATE; break;
    default: *ex = MVG_STATUS_COUNT_; return MVG_OK;
    }
    if (which == 1 || which == 2 || which == 3 || which == 4 || which == 15)
        assert_true(mvg_reconstruct_method_workspace(&t, &o) == 0);
    st = mvg_reconstruct(&t, &o, &res, &rep, ws);
    return st;
}
static mvg_status c_recon_h(int which, mvg_arena *ws, mvg_status *ex)
{
    return c_recon(which, ws, ex, MVG_RECON_METHOD_HARTLEY);
}
static mvg_status c_recon_f(int which, mvg_arena *ws, mvg_status *ex)
{
    return c_recon(which, ws, ex, MVG_RECON_METHOD_FACTORIZATION);
}

static void test_spoiled(void **state)
{
    static const struct { const char *name; call_fn f; size_t arena; } calls[] = {
        {"mvg_eig_jacobi", c_eig, 1 << 16},
        {"mvg_svd", c_svd, 1 << 16},
        {"mvg_lu_solve", c_lu, 1 << 16},
        {"mvg_horn_align", c_horn, 1 << 16},
        {"mvg_fundamental_8pt", c_f8, 1 << 18},
        {"mvg_tracks_validate", c_tracks, 1 << 16},
        {"mvg_reconstruct (Hartley)", c_recon_h, 1 << 22},
        {"mvg_reconstruct (factorization)", c_recon_f, 1 << 22},
    };
    size_t c;
    (void)state;
    for (c = 0; c < sizeof calls / sizeof calls[0]; c++) {
        int which;
        for (which = 0;; which++) {
            tu_arena t;
            mvg_status st, ex;
            memset(O.b, SENTINEL, sizeof O.b);
            memcpy(SNAP.b, O.b, sizeof O.b);
            memcpy(FSNAP, &F, sizeof F);
            tu_arena_open(&t, calls[c].arena);
            st = calls[c].f(which, &t.a, &ex);
            tu_arena_close(&t, 0);
            if (ex == MVG_STATUS_COUNT_) break;
            if (st != ex) {
                print_error("%s, case %d: %s, expected %s\n", calls[c].name, which,
                            mvg_status_name(st), mvg_status_name(ex));
                fail();
            }
            if (st != MVG_OK && out_changed() >= 0) {
                print_error("%s, case %d: %s wrote output byte %ld\n", calls[c].name, which,
                            mvg_status_name(st), out_changed());
                fail();
            }
            if (memcmp(FSNAP, &F, sizeof F) != 0) {
                print_error("%s, case %d: an input changed\n", calls[c].name, which);
                fail();
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spoiled),
        cmocka_unit_test(test_every_size),
    };
    (void)test_workspace_main;
    return cmocka_run_group_tests(tests, setup, NULL);
}

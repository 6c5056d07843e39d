/* tests/test_core.c - status strings, arena, PRNG, input checks. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

static void test_status_strings(void **state)
{
    int s;
    (void)state;
    for (s = 0; s < (int)MVG_STATUS_COUNT_; s++) {
        assert_non_null(mvg_strerror((mvg_status)s));
        assert_true(strncmp(mvg_status_name((mvg_status)s), "MVG_", 4) == 0);
    }
    assert_string_equal(mvg_status_name(MVG_ENOMEM), "MVG_ENOMEM");
    assert_string_equal(mvg_strerror((mvg_status)999), "unknown status");
    assert_string_equal(mvg_strerror((mvg_status)-1), "unknown status");
    assert_int_equal(mvg_build_real_size(), sizeof(mvg_real));
}

static void test_arena_basic(void **state)
{
    unsigned char buf[256 + 16];
    mvg_arena a;
    size_t m;
    void *p, *q, *r;
    (void)state;
    assert_status(mvg_arena_init(NULL, buf, 10), MVG_EINVAL);
    assert_status(mvg_arena_init(&a, NULL, 10), MVG_EINVAL);
    assert_ok(mvg_arena_init(&a, buf + 3, 256)); /* misaligned base */
    p = mvg_arena_alloc(&a, 5);
    assert_non_null(p);
    assert_int_equal((uintptr_t)p % MVG_ALIGN, 0);
    m = mvg_arena_mark(&a);
    q = mvg_arena_alloc(&a, 100);
    assert_non_null(q);
    assert_int_equal((uintptr_t)q % MVG_ALIGN, 0);
    assert_true((unsigned char *)q >= (unsigned char *)p + 5);
    assert_null(mvg_arena_alloc(&a, 1000));         /* too big: NULL */
    assert_true(mvg_arena_mark(&a) > m);             /* failed alloc changes nothing */
    mvg_arena_reset(&a, m);
    assert_int_equal(mvg_arena_mark(&a), m);
    r = mvg_arena_alloc(&a, 100);
    assert_ptr_equal(q, r);                          /* reuse after reset */
    assert_true(mvg_arena_high_water(&a) >= 100);
    assert_true(mvg_arena_high_water(&a) <= 256);
    assert_null(mvg_arena_alloc(&a, SIZE_MAX));      /* overflow: NULL */
    assert_null(mvg_arena_alloc(&a, SIZE_MAX - 3));
    assert_null(mvg_arena_reals(&a, SIZE_MAX / 2));
    assert_null(mvg_arena_alloc(NULL, 1));
    mvg_arena_reset(&a, 1u << 30);                   /* bogus mark ignored */
    assert_int_equal(mvg_arena_mark(&a), m + ((100 + MVG_ALIGN - 1) & ~(size_t)(MVG_ALIGN - 1)));
}

/* The workspace-size helpers must cover what alloc consumes for any base
 * alignment. */
static void test_arena_ws_bytes(void **state)
{
    unsigned char buf[512];
    size_t n, off;
    (void)state;
    for (off = 0; off < MVG_ALIGN; off++)
        for (n = 0; n < 100; n++) {
            mvg_arena a;
            size_t need = mvg_size_add(mvg_ws_bytes(n), mvg_ws_bytes(n + 1));
            mvg_arena_init(&a, buf + off, need);
            assert_non_null(mvg_arena_alloc(&a, n));
            assert_non_null(mvg_arena_alloc(&a, n + 1));
        }
    assert_int_equal(mvg_ws_bytes(SIZE_MAX - 1), SIZE_MAX);
    assert_int_equal(mvg_size_mul(SIZE_MAX / 2, 3), SIZE_MAX);
    assert_int_equal(mvg_size_add(SIZE_MAX - 1, 2), SIZE_MAX);
    assert_int_equal(mvg_size_mul(0, SIZE_MAX), 0);
}

static void test_arena_zero(void **state)
{
    mvg_arena a;
    (void)state;
    assert_ok(mvg_arena_init(&a, NULL, 0));
    assert_null(mvg_arena_alloc(&a, 1));
    assert_int_equal(mvg_arena_remaining(&a), 0);
}

/* A measuring arena counts what a real one takes, block for block, and the
 * query it gives is the least buffer of any alignment that holds the plan. */
static void test_arena_measure(void **state)
{
    static const size_t sizes[] = { 5, 0, 100, 16, 17, 1, 33 };
    unsigned char buf[512 + MVG_ALIGN];
    mvg_arena m, a;
    size_t k, q, off, mark = 0;
    (void)state;
    assert_status(mvg_arena_init_measure(NULL), MVG_EINVAL);
    assert_ok(mvg_arena_init_measure(&m));
    assert_true(mvg_arena_measuring(&m));
    assert_ok(mvg_arena_init(&a, NULL, 0));
    assert_false(mvg_arena_measuring(&a));
    assert_false(mvg_arena_measuring(NULL));
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        assert_non_null(mvg_arena_alloc(&m, sizes[k]));
        if (k == 2) { mark = mvg_arena_mark(&m); assert_ok(mvg_arena_need(&m, 64)); }
    }
    mvg_arena_reset(&m, mark);
    q = mvg_arena_query(&m, MVG_OK);
    assert_int_equal(mvg_arena_query(&m, MVG_EINVAL), 0);
    assert_int_equal(mvg_arena_query(&m, MVG_ENOMEM), SIZE_MAX);
    /* an aligned buffer of q bytes holds the same sequence (same high water)
     * and one of q - 1 does not; any alignment: q + MVG_ALIGN - 1 bytes do */
    for (off = 0; off < MVG_ALIGN; off++) {
        size_t bytes, lo = off ? q + MVG_ALIGN - 1 : q - 1, hi = off ? lo : q;
        for (bytes = lo; bytes <= hi; bytes++) {
            int ok = 1;
            assert_ok(mvg_arena_init(&a, buf + ((MVG_ALIGN - ((uintptr_t)buf % MVG_ALIGN)) +
                                                 off) % MVG_ALIGN, bytes));
            for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
                if (!mvg_arena_alloc(&a, sizes[k])) ok = 0;
                if (k == 2 && mvg_arena_need(&a, 64) != MVG_OK) ok = 0;
            }
            assert_int_equal(ok, bytes >= q);
            if (ok && off == 0) assert_int_equal(mvg_arena_high_water(&a), m.high);
        }
    }
    /* need: the rule for 0 and SIZE_MAX, and a callee too big for a real arena */
    assert_status(mvg_arena_need(&m, 0), MVG_EINVAL);
    assert_status(mvg_arena_need(NULL, 100), MVG_EINVAL);
    assert_status(mvg_arena_need(&m, SIZE_MAX), MVG_ENOMEM);
    assert_ok(mvg_arena_init(&a, buf, 64));
    assert_status(mvg_arena_need(&a, 65), MVG_ENOMEM);
    assert_ok(mvg_arena_need(&a, 64));
    /* overflow of the count */
    assert_null(mvg_arena_alloc(&m, SIZE_MAX - 8));
    assert_null(mvg_arena_reals(&m, SIZE_MAX / 2));
    assert_int_equal(mvg_arena_query(&m, MVG_ENOMEM), SIZE_MAX);
}

static void test_rng(void **state)
{
    mvg_rng r1, r2;
    double sum = 0, sum2 = 0, g, gs = 0, gs2 = 0, g4 = 0;
    int i, n = 200000, hist[10] = {0};
    (void)state;
    mvg_rng_seed(&r1, 42);
    mvg_rng_seed(&r2, 42);
    for (i = 0; i < 100; i++) assert_true(mvg_rng_u64(&r1) == mvg_rng_u64(&r2));
    mvg_rng_seed(&r2, 43);
    assert_true(mvg_rng_u64(&r1) != mvg_rng_u64(&r2));
    for (i = 0; i < n; i++) {
        double u = (double)mvg_rng_uniform(&r1);
        assert_true(u >= 0.0 && u < 1.0);
        sum += u;
        sum2 += u * u;
        hist[mvg_rng_below(&r1, 10)]++;
    }
    /* mean 1/2, variance 1/12; 5-sigma bounds */
    assert_near(sum / n, 0.5, 5 * sqrt(1.0 / 12 / n));
    assert_near(sum2 / n - (sum / n) * (sum / n), 1.0 / 12, 0.002);
    for (i = 0; i < 10; i++) assert_near(hist[i], n / 10.0, 5 * sqrt(n * 0.09));
    for (i = 0; i < n; i++) {
        g = (double)mvg_rng_gauss(&r1);
        gs += g;
        gs2 += g * g;
        g4 += g * g * g * g;
    }
    assert_near(gs / n, 0.0, 5 / sqrt((double)n));
    assert_near(gs2 / n, 1.0, 5 * sqrt(2.0 / n));
    assert_near(g4 / n, 3.0, 5 * sqrt(96.0 / n));  /* kurtosis of N(0,1) */
    assert_int_equal(mvg_rng_below(&r1, 0), 0);
    for (i = 0; i < 1000; i++) {
        double v = (double)mvg_rng_range(&r1, MVG_R(-2.0), MVG_R(3.0));
        assert_true(v >= -2.0 && v < 3.0);
    }
}

static void test_checks(void **state)
{
    mvg_real a[6] = {1, 2, 3, 4, 5, 6};
    (void)state;
    assert_true(mvg_all_finite(a, 6));
    assert_true(mvg_all_finite(NULL, 0));
    assert_false(mvg_all_finite(NULL, 1));
    a[4] = (mvg_real)NAN;
    assert_false(mvg_all_finite(a, 6));
    assert_true(mvg_all_finite(a, 4));
    /* 2x2 view with ld 3 skips a[2], a[5] */
    a[4] = 5;
    a[2] = (mvg_real)INFINITY;
    assert_true(mvg_mat_finite(2, 2, a, 3));
    assert_false(mvg_mat_finite(1, 3, a, 3));
    assert_ok(mvg_check_mat(2, 2, a, 3));
    assert_status(mvg_check_mat_finite(1, 3, a, 3), MVG_EINVAL);
    assert_status(mvg_check_mat(2, 4, a, 3), MVG_EINVAL);   /* ld < cols */
    assert_status(mvg_check_mat(-1, 2, a, 3), MVG_EINVAL);
    assert_status(mvg_check_mat(2, 2, NULL, 3), MVG_EINVAL);
    assert_ok(mvg_check_mat(0, 2, NULL, 3));                 /* empty */
    assert_ok(mvg_check_mat(0, 0, NULL, 1));
    assert_status(mvg_check_mat(0, 0, NULL, 0), MVG_EINVAL); /* ld >= 1 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_status_strings),
        cmocka_unit_test(test_arena_basic),
        cmocka_unit_test(test_arena_ws_bytes),
        cmocka_unit_test(test_arena_zero),
        cmocka_unit_test(test_arena_measure),
        cmocka_unit_test(test_rng),
        cmocka_unit_test(test_checks),
    };
    return cmocka_run_group_tests_name("core", tests, NULL, NULL);
}

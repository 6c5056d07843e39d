/* tests/test_rng_below.c - mvg_rng_below (src/core/rng.c) computes its
 * remainders without a 64-bit division (issue 22, footprint: libgcc's
 * __aeabi_uldivmod left the M7 program): the draws must be those of the
 * plain definition, a u64 draw rejected in the biased tail
 * [UINT64_MAX - UINT64_MAX % n, UINT64_MAX] and reduced mod n, for every
 * n, from the smallest to 2^32 - 1 (where the tail is largest and the
 * remainder uses all 32 steps), on the same stream. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

/* the definition, with the compiler's own 64-bit % */
static uint32_t below_ref(mvg_rng *r, uint32_t n)
{
    uint64_t x, lim;
    if (n == 0) return 0;
    lim = UINT64_MAX - UINT64_MAX % n;
    do x = mvg_rng_u64(r); while (x >= lim);
    return (uint32_t)(x % n);
}

static void check_n(uint32_t n, int draws, uint64_t seed)
{
    mvg_rng a, b;
    int i;
    mvg_rng_seed(&a, seed);
    b = a;
    for (i = 0; i < draws; i++) {
        uint32_t u = mvg_rng_below(&a, n), v = below_ref(&b, n);
        if (u != v) print_error("n = %lu, draw %d: %lu, the definition %lu\n", (unsigned long)n, i,
                                (unsigned long)u, (unsigned long)v);
        assert_int_equal(u, v);
        if (n) assert_true(u < n);
    }
    /* the same number of u64 draws taken (same rejections) */
    assert_int_equal(mvg_rng_u64(&a), mvg_rng_u64(&b));
}

static void test_below_is_the_definition(void **state)
{
    static const uint32_t ns[] = {0u, 1u, 2u, 3u, 7u, 10u, 50u, 255u, 256u, 65535u, 65536u, 65537u,
                                  1000003u, 0x7fffffffu, 0x80000000u, 0x80000001u, 0xc0000001u,
                                  0xfffffffeu, 0xffffffffu};
    mvg_rng g;
    size_t k;
    int i;
    (void)state;
    for (k = 0; k < sizeof ns / sizeof *ns; k++) check_n(ns[k], 2000, 17 + k);
    /* random n of every magnitude */
    mvg_rng_seed(&g, 99);
    for (i = 0; i < 300; i++) {
        uint32_t n = (uint32_t)(mvg_rng_u64(&g) >> (32 + i % 32));
        check_n(n, 50, (uint64_t)i);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_below_is_the_definition),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_nolibm.c - the library's own copies of C99 functions that let
 * libmvg link without libm (src/core/libc_only.h), and the version API.
 *
 * mvg__sqrt (used on cores with no square-root instruction) must give the
 * correctly rounded root to the bit: it is compared with the C library's
 * sqrt (correctly rounded by IEEE 754; an FPU instruction on the test
 * hosts) on special values, on every exponent, on random bit patterns and
 * on the neighbours of perfect squares (where the rounding is closest to a
 * tie).  mvg__fmin/fmax follow C99 F.9.9.2 (a NaN loses; fmin prefers -0,
 * fmax +0). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <stdio.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/version.h"

/* private to the library (src/core/libc_only.h); declared here to test them */
double mvg__sqrt(double x);
float mvg__sqrtf(float x);
double mvg__fmin(double x, double y);
double mvg__fmax(double x, double y);
float mvg__fminf(float x, float y);
float mvg__fmaxf(float x, float y);

static uint64_t bits_of(double x) { uint64_t b; memcpy(&b, &x, sizeof b); return b; }
static double of_bits(uint64_t b) { double x; memcpy(&x, &b, sizeof x); return x; }
static uint32_t fbits_of(float x) { uint32_t b; memcpy(&b, &x, sizeof b); return b; }
static float fof_bits(uint32_t b) { float x; memcpy(&x, &b, sizeof x); return x; }

/* same bits, or both NaN */
static int same(double a, double b) { return (a != a && b != b) || bits_of(a) == bits_of(b); }
static int fsame(float a, float b) { return (a != a && b != b) || fbits_of(a) == fbits_of(b); }

static uint64_t xs(uint64_t *s)
{
    *s ^= *s << 13; *s ^= *s >> 7; *s ^= *s << 17;
    return *s;
}

static void check_sqrt(double x)
{
    double got = mvg__sqrt(x), want = sqrt(x);
    if (!same(got, want)) {
        print_error("mvg__sqrt(%a) = %a, sqrt = %a\n", x, got, want);
        fail();
    }
}

static void test_sqrt_special(void **state)
{
    (void)state;
    check_sqrt(0.0);
    check_sqrt(-0.0);
    assert_true(signbit(mvg__sqrt(-0.0)));
    assert_true(mvg__sqrt(-1.0) != mvg__sqrt(-1.0));           /* NaN */
    assert_true(mvg__sqrt(-HUGE_VAL) != mvg__sqrt(-HUGE_VAL));
    assert_true(mvg__sqrt(of_bits(0x8000000000000001u)) != mvg__sqrt(of_bits(0x8000000000000001u)));
    assert_true(mvg__sqrt(HUGE_VAL) == HUGE_VAL);
    assert_true(mvg__sqrt(of_bits(0x7ff8000000000000u)) != mvg__sqrt(of_bits(0x7ff8000000000000u)));
    check_sqrt(1.0);
    check_sqrt(4.0);
    check_sqrt(2.0);
    check_sqrt(DBL_MAX);
    check_sqrt(DBL_MIN);
    check_sqrt(of_bits(1));                                     /* smallest subnormal */
    check_sqrt(of_bits(0x000fffffffffffffu));                   /* largest subnormal */
    assert_true(mvg__sqrt(0.25) == 0.5);
    assert_true(mvg__sqrtf(-1.0f) != mvg__sqrtf(-1.0f));
    assert_true(mvg__sqrtf((float)HUGE_VAL) == (float)HUGE_VAL);
}

static void test_sqrt_every_exponent(void **state)
{
    uint64_t e, s = 0x9e3779b97f4a7c15u;
    (void)state;
    for (e = 0; e < 2047; e++) {
        int k;
        check_sqrt(of_bits(e << 52));
        check_sqrt(of_bits((e << 52) | 0x000fffffffffffffu));
        for (k = 0; k < 8; k++) check_sqrt(of_bits((e << 52) | (xs(&s) >> 12)));
    }
}

static void test_sqrt_random_and_near_squares(void **state)
{
    uint64_t s = 12345, i;
    (void)state;
    for (i = 0; i < 50000; i++) {
        uint64_t b = xs(&s) & 0x7fffffffffffffffu;
        if ((b >> 52) == 0x7ff) continue;
        check_sqrt(of_bits(b));
    }
    /* y = q^2 for a 26/27-bit integer q, and its neighbours: the root is
     * within an ulp of a representable value */
    for (i = 0; i < 20000; i++) {
        double q = (double)((xs(&s) >> 37) | 1), y = q * q;
        uint64_t b = bits_of(y);
        check_sqrt(y);
        check_sqrt(of_bits(b - 1));
        check_sqrt(of_bits(b + 1));
    }
}

static void test_sqrtf(void **state)
{
    uint32_t b;
    (void)state;
    /* every 4093rd float pattern of the positive range, and the specials */
    for (b = 0; b < 0x7f800000u; b += 4093) {
        float x = fof_bits(b), got = mvg__sqrtf(x), want = sqrtf(x);
        if (!fsame(got, want)) {
            print_error("mvg__sqrtf(%a) = %a, sqrtf = %a\n", (double)x, (double)got, (double)want);
            fail();
        }
    }
    assert_true(fsame(mvg__sqrtf(-0.0f), -0.0f));
}

static void test_fmin_fmax(void **state)
{
    const double nan = of_bits(0x7ff8000000000000u);
    (void)state;
    assert_true(mvg__fmin(1.0, 2.0) == 1.0 && mvg__fmin(2.0, 1.0) == 1.0);
    assert_true(mvg__fmax(1.0, 2.0) == 2.0 && mvg__fmax(2.0, 1.0) == 2.0);
    assert_true(mvg__fmin(nan, 3.0) == 3.0 && mvg__fmin(3.0, nan) == 3.0);
    assert_true(mvg__fmax(nan, -3.0) == -3.0 && mvg__fmax(-3.0, nan) == -3.0);
    assert_true(mvg__fmin(nan, nan) != mvg__fmin(nan, nan));
    assert_true(signbit(mvg__fmin(0.0, -0.0)) && signbit(mvg__fmin(-0.0, 0.0)));
    assert_true(!signbit(mvg__fmax(0.0, -0.0)) && !signbit(mvg__fmax(-0.0, 0.0)));
    assert_true(mvg__fmin(-HUGE_VAL, 0.0) == -HUGE_VAL && mvg__fmax(HUGE_VAL, 0.0) == HUGE_VAL);
    assert_true(mvg__fminf(1.0f, -2.0f) == -2.0f && mvg__fmaxf(1.0f, -2.0f) == 1.0f);
    assert_true(mvg__fminf((float)nan, 3.0f) == 3.0f && mvg__fmaxf(3.0f, (float)nan) == 3.0f);
    assert_true(signbit(mvg__fminf(0.0f, -0.0f)) && !signbit(mvg__fmaxf(-0.0f, 0.0f)));
}

static void test_version(void **state)
{
    int ma = -1, mi = -1, pa = -1;
    char buf[32];
    (void)state;
    assert_string_equal(mvg_version(&ma, &mi, &pa), MVG_VERSION_STRING);
    assert_int_equal(ma, MVG_VERSION_MAJOR);
    assert_int_equal(mi, MVG_VERSION_MINOR);
    assert_int_equal(pa, MVG_VERSION_PATCH);
    snprintf(buf, sizeof buf, "%d.%d.%d", ma, mi, pa);
    assert_string_equal(buf, mvg_version(NULL, NULL, NULL));
    assert_int_equal(MVG_VERSION_NUMBER, ma * 10000 + mi * 100 + pa);
    assert_string_equal(mvg_version_real(), sizeof(mvg_real) == sizeof(float) ? "float" : "double");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sqrt_special),
        cmocka_unit_test(test_sqrt_every_exponent),
        cmocka_unit_test(test_sqrt_random_and_near_squares),
        cmocka_unit_test(test_sqrtf),
        cmocka_unit_test(test_fmin_fmax),
        cmocka_unit_test(test_version),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* tests/test_mathfn.c - the library's own elementary functions
 * (src/core/mathfn.c) against the C library, over every exponent range
 * (subnormal to huge), both signs, and the special values of C99 Annex F.
 *
 * Reference: long double libm where it is wider than double (x86), else
 * double libm (ARM, where it is itself within ~1 ulp); for the float build
 * the double functions.  Errors are in ulps of the build's mvg_real, i.e.
 * |got - ref| in units of MVG_EPS |ref| / 2 (with the subnormal spacing as
 * the floor). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"

#if defined(MVG_REAL_FLOAT)
typedef double ref_t;
#define RF(fn) fn
#define MANT FLT_MANT_DIG
#define MINEXP FLT_MIN_EXP
#elif LDBL_MANT_DIG > DBL_MANT_DIG
typedef long double ref_t;
#define RF(fn) fn##l
#define MANT DBL_MANT_DIG
#define MINEXP DBL_MIN_EXP
#else
typedef double ref_t;
#define RF(fn) fn
#define MANT DBL_MANT_DIG
#define MINEXP DBL_MIN_EXP
#endif

#define NRAND 4000

/* a reference no wider than double is itself up to ~1 ulp off */
#if !defined(MVG_REAL_FLOAT) && !(LDBL_MANT_DIG > DBL_MANT_DIG)
#define SLACK 1.0
#else
#define SLACK 0.0
#endif

/* error of got in ulps of ref (0 for matching NaN/Inf/zero, huge else) */
static double ulps(mvg_real got, ref_t ref)
{
    int e;
    ref_t u;
    if (ref != ref) return got != got ? 0 : 1e30;
    if (got != got) return 1e30;
    if ((mvg_real)ref - (mvg_real)ref != 0)                        /* Inf in mvg_real */
        return got == (mvg_real)ref ? 0 : 1e30;
    if (ref == 0) return got == 0 ? 0 : 1e30;
    (void)RF(frexp)(ref, &e);
    e -= MANT;
    if (e < MINEXP - MANT) e = MINEXP - MANT;
    u = RF(ldexp)((ref_t)1, e);
    return (double)(RF(fabs)((ref_t)got - ref) / u);
}

#define assert_ulps(got, ref, tol, x) do { \
    double u_ = ulps((got), (ref)); \
    if (!(u_ <= (tol) + SLACK)) { \
        print_error("%s at x = %.17g: got %.17g, ref %.17Lg: %.3g ulps > %g\n", \
                    #got, (double)(x), (double)(got), (long double)(ref), u_, (double)(tol)); \
        fail(); } } while (0)

/* a random finite mvg_real whose exponent is uniform over the whole range
 * (subnormals included), of either sign */
static mvg_real rand_any(mvg_rng *r)
{
    mvg_real x;
    do {
#ifdef MVG_REAL_FLOAT
        uint32_t b = (uint32_t)mvg_rng_u64(r);
#else
        uint64_t b = mvg_rng_u64(r);
#endif
        memcpy(&x, &b, sizeof x);
    } while (!(x - x == 0));
    return x;
}

static int sign_of(mvg_real x) { return signbit(x) ? 1 : 0; }

static void test_frexp_ldexp(void **state)
{
    mvg_rng r;
    int i, e, e2, n;
    mvg_real x, m;
    (void)state;
    mvg_rng_seed(&r, 1);
    for (i = 0; i < NRAND; i++) {
        x = rand_any(&r);
        m = mvg_frexp(x, &e);
        assert_true(m == MVG_M(frexp)(x, &e2));
        assert_int_equal(e, e2);
        if (x != 0) assert_true(MVG_M(fabs)(m) >= MVG_R(0.5) && MVG_M(fabs)(m) < 1);
        assert_true(mvg_ldexp(m, e) == x);           /* exact round trip */
        n = (int)mvg_rng_below(&r, 700) - 350;
#ifndef MVG_REAL_FLOAT
        n *= 7;                                       /* +-2450: every regime */
#endif
        /* overflow to Inf, gradual underflow with one rounding */
#ifdef MVG_REAL_FLOAT
        /* the exact product in double, rounded once (some libms' ldexpf
         * round a subnormal result twice) */
        assert_true(mvg_ldexp(x, n) == (float)((double)x * ldexp(1.0, n)));
#else
        assert_true(mvg_ldexp(x, n) == MVG_M(ldexp)(x, n));
#endif
    }
    m = mvg_frexp(MVG_R(0.0), &e);
    assert_true(m == 0 && e == 0 && !sign_of(m));
    m = mvg_frexp(-MVG_R(0.0), &e);
    assert_true(m == 0 && sign_of(m));
    m = mvg_frexp((mvg_real)INFINITY, &e);
    assert_true(m == (mvg_real)INFINITY && e == 0);
    m = mvg_frexp((mvg_real)NAN, &e);
    assert_true(m != m && e == 0);
    m = mvg_frexp(MVG_REAL_MIN / 8, &e);              /* subnormal */
    assert_true(m == MVG_R(0.5));
    assert_int_equal(e, MINEXP - 3);
    assert_true(mvg_ldexp(MVG_R(1.0), 100000) == (mvg_real)INFINITY);
    assert_true(mvg_ldexp(-MVG_R(1.0), -100000) == 0 && sign_of(mvg_ldexp(-MVG_R(1.0), -100000)));
    assert_true(mvg_ldexp(MVG_REAL_MAX, -100000) == 0);
    assert_true(mvg_ldexp(MVG_REAL_MIN / 1024, 100000) == (mvg_real)INFINITY);
    assert_true(mvg_ldexp(MVG_REAL_MIN / 1024, 1034) == MVG_M(ldexp)(MVG_REAL_MIN, 1024));
}

static void test_hypot(void **state)
{
    mvg_rng r;
    int i;
    mvg_real x, y, big = MVG_REAL_MAX / 2;
    (void)state;
    mvg_rng_seed(&r, 2);
    for (i = 0; i < NRAND; i++) {
        x = rand_any(&r);
        y = i % 2 ? rand_any(&r) : x * mvg_rng_range(&r, MVG_R(-4.0), MVG_R(4.0));
        assert_ulps(mvg_hypot(x, y), RF(hypot)((ref_t)x, (ref_t)y), 0.51, x);
    }
    assert_ulps(mvg_hypot(big, big), RF(hypot)((ref_t)big, (ref_t)big), 0.51, big);
    assert_true(mvg_hypot(MVG_REAL_MAX, MVG_REAL_MAX) == (mvg_real)INFINITY);
    assert_true(mvg_hypot(MVG_R(3.0), MVG_R(-4.0)) == 5);
    assert_true(mvg_hypot(-MVG_R(0.0), MVG_R(0.0)) == 0 && !sign_of(mvg_hypot(-MVG_R(0.0), MVG_R(0.0))));
    assert_true(mvg_hypot((mvg_real)NAN, -(mvg_real)INFINITY) == (mvg_real)INFINITY);
    assert_true(mvg_hypot((mvg_real)INFINITY, (mvg_real)NAN) == (mvg_real)INFINITY);
    x = mvg_hypot((mvg_real)NAN, MVG_R(1.0));
    assert_true(x != x);
    x = MVG_REAL_MIN / 4096;                          /* subnormal */
    assert_ulps(mvg_hypot(x, x), RF(hypot)((ref_t)x, (ref_t)x), 0.51, x);
}

static void test_cbrt(void **state)
{
    mvg_rng r;
    int i;
    mvg_real x;
    (void)state;
    mvg_rng_seed(&r, 3);
    for (i = 0; i < NRAND; i++) {
        x = i % 2 ? rand_any(&r) : mvg_rng_range(&r, MVG_R(-10.0), MVG_R(10.0));
        assert_ulps(mvg_cbrt(x), RF(cbrt)((ref_t)x), 0.51, x);
    }
    for (i = -40; i <= 40; i++) {                     /* exact cubes */
        x = (mvg_real)i;
        assert_true(mvg_cbrt(x * x * x) == x);
    }
    assert_true(mvg_cbrt(-MVG_R(0.0)) == 0 && sign_of(mvg_cbrt(-MVG_R(0.0))));
    assert_true(mvg_cbrt(-(mvg_real)INFINITY) == -(mvg_real)INFINITY);
    x = mvg_cbrt((mvg_real)NAN);
    assert_true(x != x);
    x = MVG_REAL_MIN / 3;
    assert_ulps(mvg_cbrt(x), RF(cbrt)((ref_t)x), 0.51, x);
}

static void test_log(void **state)
{
    mvg_rng r;
    int i;
    mvg_real x;
    (void)state;
    mvg_rng_seed(&r, 4);
    for (i = 0; i < NRAND; i++) {
        x = MVG_M(fabs)(rand_any(&r));
        if (x == 0) continue;
        assert_ulps(mvg_log(x), RF(log)((ref_t)x), 1.0, x);
        /* near 1, where log's result is small: relative accuracy holds */
        x = 1 + mvg_rng_range(&r, MVG_R(-0.3), MVG_R(0.45)) * MVG_M(ldexp)(MVG_R(1.0), -(int)mvg_rng_below(&r, 30));
        assert_ulps(mvg_log(x), RF(log)((ref_t)x), 1.0, x);
        /* log1p: tiny to huge, above -1 */
        x = rand_any(&r);
        if (x <= -1) x = MVG_R(1.0) / x;
        assert_ulps(mvg_log1p(x), RF(log1p)((ref_t)x), 1.0, x);
        x = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
        assert_ulps(mvg_log1p(x), RF(log1p)((ref_t)x), 1.0, x);
    }
    assert_true(mvg_log(MVG_R(1.0)) == 0 && !sign_of(mvg_log(MVG_R(1.0))));
    assert_true(mvg_log(MVG_R(0.0)) == -(mvg_real)INFINITY);
    assert_true(mvg_log(-MVG_R(0.0)) == -(mvg_real)INFINITY);
    assert_true(mvg_log((mvg_real)INFINITY) == (mvg_real)INFINITY);
    x = mvg_log(-MVG_REAL_MIN);   assert_true(x != x);
    x = mvg_log((mvg_real)NAN);   assert_true(x != x);
    assert_ulps(mvg_log(MVG_REAL_MAX), RF(log)((ref_t)MVG_REAL_MAX), 1.0, MVG_REAL_MAX);
    x = MVG_REAL_MIN * MVG_EPS;                       /* the smallest subnormal */
    assert_ulps(mvg_log(x), RF(log)((ref_t)x), 1.0, x);
    assert_true(mvg_log1p(-MVG_R(1.0)) == -(mvg_real)INFINITY);
    assert_true(mvg_log1p(-MVG_R(0.0)) == 0 && sign_of(mvg_log1p(-MVG_R(0.0))));
    assert_true(mvg_log1p((mvg_real)INFINITY) == (mvg_real)INFINITY);
    x = mvg_log1p(-MVG_R(1.5));           assert_true(x != x);
    x = mvg_log1p(-(mvg_real)INFINITY);   assert_true(x != x);
    x = mvg_log1p((mvg_real)NAN);         assert_true(x != x);
    x = MVG_REAL_MIN / 16;
    assert_true(mvg_log1p(x) == x);
}

static void test_exp(void **state)
{
    mvg_rng r;
    int i;
    mvg_real x, big = (mvg_real)RF(log)((ref_t)MVG_REAL_MAX);
    (void)state;
    mvg_rng_seed(&r, 7);
    for (i = 0; i < NRAND; i++) {
        x = mvg_rng_range(&r, -big, big);                 /* normal results */
        assert_ulps(mvg_exp(x), RF(exp)((ref_t)x), 1.0, x);
        x = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0)) * MVG_M(ldexp)(MVG_R(1.0), -(int)mvg_rng_below(&r, 60));
        assert_ulps(mvg_exp(x), RF(exp)((ref_t)x), 1.0, x);
        /* subnormal results: rounded twice, at most one more unit */
        x = mvg_rng_range(&r, MVG_R(1.1), MVG_R(1.2)) * -big;
        assert_ulps(mvg_exp(x), RF(exp)((ref_t)x), 2.0, x);
    }
    assert_true(mvg_exp(MVG_R(0.0)) == 1 && mvg_exp(-MVG_R(0.0)) == 1);
    assert_true(mvg_exp((mvg_real)INFINITY) == (mvg_real)INFINITY);
    assert_true(mvg_exp(-(mvg_real)INFINITY) == 0);
    assert_true(mvg_exp(MVG_R(1000.0)) == (mvg_real)INFINITY);
    assert_true(mvg_exp(MVG_R(-1000.0)) == 0);
    x = mvg_exp((mvg_real)NAN);
    assert_true(x != x);
    assert_ulps(mvg_exp(big), RF(exp)((ref_t)big), 1.0, big);
    x = MVG_REAL_MIN * MVG_EPS;                            /* exp(tiny) = 1 */
    assert_true(mvg_exp(x) == 1 && mvg_exp(-x) == 1);
}

static void test_atan2(void **state)
{
    static const struct { double y, x, a; } sp[] = {   /* C99 F.9.1.4 */
        { 0.0, 1.0, 0.0 }, { 0.0, -0.0, 3.14159265358979323846 },
        { 0.0, -1.0, 3.14159265358979323846 }, { 0.0, 0.0, 0.0 },
        { 1.0, 0.0, 1.57079632679489661923 }, { 1.0, -0.0, 1.57079632679489661923 },
        { 1.0, -INFINITY, 3.14159265358979323846 }, { 1.0, INFINITY, 0.0 },
        { INFINITY, 1.0, 1.57079632679489661923 },
        { INFINITY, -INFINITY, 2.35619449019234492885 },
        { INFINITY, INFINITY, 0.78539816339744830962 },
        { 1.0, 1.0, 0.78539816339744830962 }, { 1.0, -1.0, 2.35619449019234492885 },
    };
    mvg_rng r;
    int i, s;
    mvg_real x, y, a;
    (void)state;
    mvg_rng_seed(&r, 5);
    for (i = 0; i < NRAND; i++) {
        y = rand_any(&r);
        x = i % 3 ? rand_any(&r) : y * mvg_rng_range(&r, MVG_R(-3.0), MVG_R(3.0));
        assert_ulps(mvg_atan2(y, x), RF(atan2)((ref_t)y, (ref_t)x), 2.5, y);
        x = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
        y = mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
        assert_ulps(mvg_atan2(y, x), RF(atan2)((ref_t)y, (ref_t)x), 2.5, y);
    }
    for (i = 0; i < (int)(sizeof sp / sizeof sp[0]); i++)
        for (s = 0; s < 2; s++) {                     /* atan2(-y, x) = -atan2(y, x) */
            y = s ? -(mvg_real)sp[i].y : (mvg_real)sp[i].y;
            x = (mvg_real)sp[i].x;
            a = mvg_atan2(y, x);
            assert_ulps(a, s ? -(ref_t)sp[i].a : (ref_t)sp[i].a, 1.0, y);
            assert_int_equal(sign_of(a), s);
        }
    a = mvg_atan2((mvg_real)NAN, MVG_R(1.0));  assert_true(a != a);
    a = mvg_atan2(MVG_R(1.0), (mvg_real)NAN);  assert_true(a != a);
    x = MVG_REAL_MIN * MVG_EPS;                       /* subnormal quotient */
    assert_ulps(mvg_atan2(x, MVG_R(4.0)), RF(atan2)((ref_t)x, 4), 1.0, x);
}

static void check_sincos(mvg_real x, double tol)
{
    mvg_real s, c;
    mvg_sincos(x, &s, &c);
    assert_ulps(s, RF(sin)((ref_t)x), tol, x);
    assert_ulps(c, RF(cos)((ref_t)x), tol, x);
    assert_true(mvg_sin(x) == s && mvg_cos(x) == c);
}

static void test_sincos(void **state)
{
    mvg_rng r;
    int i;
    mvg_real x, k, s, c;
    (void)state;
    mvg_rng_seed(&r, 6);
    for (i = 0; i < NRAND; i++) {
        check_sincos(mvg_rng_range(&r, MVG_R(-4.0), MVG_R(4.0)), 1.0);
        check_sincos(mvg_rng_range(&r, MVG_R(-1e4), MVG_R(1e4)), 1.0);
        check_sincos(rand_any(&r), 1.0);              /* up to the largest */
        /* next to multiples of pi/2, where the reduction cancels */
        k = (mvg_real)(mvg_rng_u64(&r) >> (64 - (1 + (int)mvg_rng_below(&r, 40))));
        x = k * (MVG_PI / 2);
        check_sincos(x, 1.0);
        check_sincos(MVG_M(nextafter)(x, MVG_REAL_MAX), 1.0);
    }
#ifndef MVG_REAL_FLOAT
    check_sincos(0x1.6ac5b262ca1ffp+849, 1.0);        /* nearest to a multiple */
    check_sincos(6381956970095103.0 * 0x1p797, 1.0);  /* of pi/2 among doubles */
    check_sincos(0x1.921fb54442d18p+20, 1.0);         /* (the bound of a Cody-Waite */
    check_sincos(0x1.921fb54442d17p+19, 1.0);         /* reduction, not used) */
    check_sincos(0x1.921fb54442d19p-1, 1.0);          /* just above pi/4 */
#else
    check_sincos(0x1.921fb6p+12f, 1.0);
    check_sincos(0x1.921fb4p+11f, 1.0);
    check_sincos(0x1.4a2066p+101f, 1.0);
#endif
    check_sincos(MVG_REAL_MAX, 1.0);
    check_sincos(-MVG_REAL_MAX, 1.0);
    mvg_sincos(-MVG_R(0.0), &s, &c);
    assert_true(s == 0 && sign_of(s) && c == 1);
    x = MVG_REAL_MIN / 64;                            /* sin(x) = x */
    mvg_sincos(x, &s, &c);
    assert_true(s == x && c == 1);
    mvg_sincos((mvg_real)INFINITY, &s, &c);
    assert_true(s != s && c != c);
    mvg_sincos(-(mvg_real)INFINITY, &s, &c);
    assert_true(s != s && c != c);
    mvg_sincos((mvg_real)NAN, &s, &c);
    assert_true(s != s && c != c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frexp_ldexp),
        cmocka_unit_test(test_hypot),
        cmocka_unit_test(test_cbrt),
        cmocka_unit_test(test_log),
        cmocka_unit_test(test_exp),
        cmocka_unit_test(test_atan2),
        cmocka_unit_test(test_sincos),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

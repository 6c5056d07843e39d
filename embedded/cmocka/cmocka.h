/* embedded/cmocka/cmocka.h - a small CMocka-compatible shim for the target.
 *
 * The test suites (tests/test_*.c) include <cmocka.h>; the embedded test
 * images put this directory first on the include path so the very same
 * sources build for Cortex-M and run under QEMU with semihosting.  It
 * implements the subset of CMocka 1.1 the suites use: the assert_* family,
 * fail/fail_msg, skip, print_message/print_error, test_malloc & co.,
 * cmocka_unit_test*, cmocka_run_group_tests[_name].  Mocking (will_return,
 * expect_*) is not provided: a suite that uses it fails to build here, which
 * is the intended signal.
 *
 * A failed assertion longjmps back to the runner (as CMocka does), so the
 * rest of the test is skipped and the next test runs.  Each group prints
 * CMocka-style lines and ends with "<group>: N passed, N failed, N skipped";
 * the group runner returns the number of failed tests, like CMocka.
 */
#ifndef MVG_CMOCKA_SHIM_H
#define MVG_CMOCKA_SHIM_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>

typedef uintmax_t LargestIntegralType;

typedef void (*CMUnitTestFunction)(void **state);
typedef int (*CMFixtureFunction)(void **state);

struct CMUnitTest {
    const char *name;
    CMUnitTestFunction test_func;
    CMFixtureFunction setup_func;
    CMFixtureFunction teardown_func;
    void *initial_state;
};

#define cmocka_unit_test(f) { #f, f, NULL, NULL, NULL }
#define cmocka_unit_test_setup(f, s) { #f, f, s, NULL, NULL }
#define cmocka_unit_test_teardown(f, t) { #f, f, NULL, t, NULL }
#define cmocka_unit_test_setup_teardown(f, s, t) { #f, f, s, t, NULL }
#define cmocka_unit_test_prestate(f, st) { #f, f, NULL, NULL, st }
#define cmocka_unit_test_prestate_setup_teardown(f, s, t, st) { #f, f, s, t, st }

int mvgsh_run_group(const char *name, const struct CMUnitTest *tests,
                    size_t n, CMFixtureFunction setup,
                    CMFixtureFunction teardown);
#define cmocka_run_group_tests(g, s, t) \
    mvgsh_run_group(#g, g, sizeof(g) / sizeof((g)[0]), s, t)
#define cmocka_run_group_tests_name(name, g, s, t) \
    mvgsh_run_group(name, g, sizeof(g) / sizeof((g)[0]), s, t)

void print_message(const char *format, ...)
    __attribute__((format(printf, 1, 2)));
void print_error(const char *format, ...)
    __attribute__((format(printf, 1, 2)));
void vprint_message(const char *format, va_list ap);
void vprint_error(const char *format, va_list ap);

/* Never return: record and jump back to the runner. */
void mvgsh_fail(const char *file, int line) __attribute__((noreturn));
void mvgsh_skip(const char *file, int line) __attribute__((noreturn));
#define fail() mvgsh_fail(__FILE__, __LINE__)
#define fail_msg(...) do { print_error("ERROR: " __VA_ARGS__); \
                           print_error("\n"); fail(); } while (0)
#define skip() mvgsh_skip(__FILE__, __LINE__)

void mvgsh_true(int ok, const char *expr, const char *file, int line);
void mvgsh_int_eq(LargestIntegralType a, LargestIntegralType b, int want_eq,
                  const char *file, int line);
void mvgsh_ptr_eq(const void *a, const void *b, int want_eq,
                  const char *file, int line);
void mvgsh_str_eq(const char *a, const char *b, int want_eq,
                  const char *file, int line);
void mvgsh_mem_eq(const void *a, const void *b, size_t n, int want_eq,
                  const char *file, int line);
void mvgsh_range(LargestIntegralType v, LargestIntegralType lo,
                 LargestIntegralType hi, int want_in,
                 const char *file, int line);
void mvgsh_set(LargestIntegralType v, const LargestIntegralType *set,
               size_t n, int want_in, const char *file, int line);
void mvgsh_float_eq(double a, double b, double eps, int want_eq,
                    const char *file, int line);
void mvgsh_return_code(LargestIntegralType rc, const char *expr,
                       const char *file, int line);

#define MVGSH_I(x) ((LargestIntegralType)(x))
#define assert_true(c) mvgsh_true((c) ? 1 : 0, #c, __FILE__, __LINE__)
#define assert_false(c) mvgsh_true((c) ? 0 : 1, "!(" #c ")", __FILE__, __LINE__)
#define assert_non_null(p) mvgsh_true((p) != NULL, #p " != NULL", __FILE__, __LINE__)
#define assert_null(p) mvgsh_true((p) == NULL, #p " == NULL", __FILE__, __LINE__)
#define assert_int_equal(a, b) mvgsh_int_eq(MVGSH_I(a), MVGSH_I(b), 1, __FILE__, __LINE__)
#define assert_int_not_equal(a, b) mvgsh_int_eq(MVGSH_I(a), MVGSH_I(b), 0, __FILE__, __LINE__)
#define assert_ptr_equal(a, b) mvgsh_ptr_eq((const void *)(a), (const void *)(b), 1, __FILE__, __LINE__)
#define assert_ptr_not_equal(a, b) mvgsh_ptr_eq((const void *)(a), (const void *)(b), 0, __FILE__, __LINE__)
#define assert_string_equal(a, b) mvgsh_str_eq((const char *)(a), (const char *)(b), 1, __FILE__, __LINE__)
#define assert_string_not_equal(a, b) mvgsh_str_eq((const char *)(a), (const char *)(b), 0, __FILE__, __LINE__)
#define assert_memory_equal(a, b, n) mvgsh_mem_eq((const void *)(a), (const void *)(b), (size_t)(n), 1, __FILE__, __LINE__)
#define assert_memory_not_equal(a, b, n) mvgsh_mem_eq((const void *)(a), (const void *)(b), (size_t)(n), 0, __FILE__, __LINE__)
#define assert_in_range(v, lo, hi) mvgsh_range(MVGSH_I(v), MVGSH_I(lo), MVGSH_I(hi), 1, __FILE__, __LINE__)
#define assert_not_in_range(v, lo, hi) mvgsh_range(MVGSH_I(v), MVGSH_I(lo), MVGSH_I(hi), 0, __FILE__, __LINE__)
#define assert_in_set(v, set, n) mvgsh_set(MVGSH_I(v), set, (size_t)(n), 1, __FILE__, __LINE__)
#define assert_not_in_set(v, set, n) mvgsh_set(MVGSH_I(v), set, (size_t)(n), 0, __FILE__, __LINE__)
#define assert_float_equal(a, b, e) mvgsh_float_eq((double)(a), (double)(b), (double)(e), 1, __FILE__, __LINE__)
#define assert_float_not_equal(a, b, e) mvgsh_float_eq((double)(a), (double)(b), (double)(e), 0, __FILE__, __LINE__)
#define assert_double_equal assert_float_equal
#define assert_double_not_equal assert_float_not_equal
#define assert_return_code(rc, err) mvgsh_return_code(MVGSH_I(rc), #rc, __FILE__, __LINE__)

#define test_malloc(n) malloc(n)
#define test_calloc(n, s) calloc(n, s)
#define test_realloc(p, n) realloc(p, n)
#define test_free(p) free(p)

#endif

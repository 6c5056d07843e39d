/* embedded/cmocka/cmocka_shim.c - runner behind the CMocka shim header.
 * Only used in the target test images (newlib stdio over semihosting);
 * one test runs at a time, so the jump buffer is a plain static. */
#include <stdio.h>
#include <string.h>
#include "cmocka.h"

static jmp_buf mvgsh_env;
static int mvgsh_active;

void vprint_message(const char *format, va_list ap) { vprintf(format, ap); }
void vprint_error(const char *format, va_list ap) { vprintf(format, ap); }

void print_message(const char *format, ...)
{
    va_list ap;
    va_start(ap, format);
    vprint_message(format, ap);
    va_end(ap);
}

void print_error(const char *format, ...)
{
    va_list ap;
    va_start(ap, format);
    vprint_error(format, ap);
    va_end(ap);
}

static void mvgsh_leave(int code)
{
    fflush(stdout);
    if (mvgsh_active) longjmp(mvgsh_env, code);
    exit(2); /* assertion outside a test (fixture or main) */
}

void mvgsh_fail(const char *file, int line)
{
    printf("[   LINE   ] --- %s:%d: error: Failure!\n", file, line);
    mvgsh_leave(1);
    for (;;) {}
}

void mvgsh_skip(const char *file, int line)
{
    (void)file;
    (void)line;
    mvgsh_leave(2);
    for (;;) {}
}

void mvgsh_true(int ok, const char *expr, const char *file, int line)
{
    if (ok) return;
    printf("%s\n", expr);
    mvgsh_fail(file, line);
}

void mvgsh_int_eq(LargestIntegralType a, LargestIntegralType b, int want_eq,
                  const char *file, int line)
{
    if ((a == b) == (want_eq != 0)) return;
    printf("%lld (%#llx) %s %lld (%#llx)\n", (long long)a, (unsigned long long)a,
           want_eq ? "!=" : "==", (long long)b, (unsigned long long)b);
    mvgsh_fail(file, line);
}

void mvgsh_ptr_eq(const void *a, const void *b, int want_eq,
                  const char *file, int line)
{
    if ((a == b) == (want_eq != 0)) return;
    printf("%p %s %p\n", a, want_eq ? "!=" : "==", b);
    mvgsh_fail(file, line);
}

void mvgsh_str_eq(const char *a, const char *b, int want_eq,
                  const char *file, int line)
{
    int eq = (a && b) ? strcmp(a, b) == 0 : a == b;
    if (eq == (want_eq != 0)) return;
    printf("\"%s\" %s \"%s\"\n", a ? a : "(null)", want_eq ? "!=" : "==",
           b ? b : "(null)");
    mvgsh_fail(file, line);
}

void mvgsh_mem_eq(const void *a, const void *b, size_t n, int want_eq,
                  const char *file, int line)
{
    int eq = (a && b) ? memcmp(a, b, n) == 0 : a == b;
    if (eq == (want_eq != 0)) return;
    printf("%lu bytes of %p and %p %s\n", (unsigned long)n, a, b,
           want_eq ? "differ" : "are equal");
    mvgsh_fail(file, line);
}

void mvgsh_range(LargestIntegralType v, LargestIntegralType lo,
                 LargestIntegralType hi, int want_in,
                 const char *file, int line)
{
    int in = v >= lo && v <= hi;
    if (in == (want_in != 0)) return;
    printf("%llu is %s range [%llu, %llu]\n", (unsigned long long)v,
           want_in ? "not in" : "in", (unsigned long long)lo, (unsigned long long)hi);
    mvgsh_fail(file, line);
}

void mvgsh_set(LargestIntegralType v, const LargestIntegralType *set,
               size_t n, int want_in, const char *file, int line)
{
    size_t i;
    int in = 0;
    for (i = 0; i < n; i++)
        if (set[i] == v) in = 1;
    if (in == (want_in != 0)) return;
    printf("%llu is %s the set\n", (unsigned long long)v, want_in ? "not in" : "in");
    mvgsh_fail(file, line);
}

void mvgsh_float_eq(double a, double b, double eps, int want_eq,
                    const char *file, int line)
{
    double d = a > b ? a - b : b - a;
    int eq = d <= eps;
    if (eq == (want_eq != 0)) return;
    printf("%.9g %s %.9g (eps %.3g)\n", a, want_eq ? "!=" : "==", b, eps);
    mvgsh_fail(file, line);
}

void mvgsh_return_code(LargestIntegralType rc, const char *expr,
                       const char *file, int line)
{
    if ((intmax_t)rc >= 0) return;
    printf("%s < 0 (%lld)\n", expr, (long long)rc);
    mvgsh_fail(file, line);
}

int mvgsh_run_group(const char *name, const struct CMUnitTest *tests,
                    size_t n, CMFixtureFunction setup,
                    CMFixtureFunction teardown)
{
    /* volatile: modified between setjmp and longjmp */
    volatile size_t i, pass = 0, failed = 0, skipped = 0;
    void *gstate = NULL;
    printf("[==========] %s: Running %u test(s).\n", name, (unsigned)n);
    if (setup && setup(&gstate) != 0) {
        printf("[  ERROR   ] %s: group setup failed\n", name);
        printf("%s: 0 passed, %u failed, 0 skipped\n", name, (unsigned)n);
        return (int)n;
    }
    for (i = 0; i < n; i++) {
        const struct CMUnitTest *t = &tests[i];
        void *state = t->initial_state ? t->initial_state : gstate;
        int rc;
        printf("[ RUN      ] %s\n", t->name);
        fflush(stdout);
        mvgsh_active = 1;
        rc = setjmp(mvgsh_env);
        if (rc == 0) {
            if (t->setup_func && t->setup_func(&state) != 0) rc = 1;
            else {
                t->test_func(&state);
                if (t->teardown_func && t->teardown_func(&state) != 0) rc = 1;
            }
        }
        mvgsh_active = 0;
        if (rc == 0) { pass++; printf("[       OK ] %s\n", t->name); }
        else if (rc == 2) { skipped++; printf("[  SKIPPED ] %s\n", t->name); }
        else { failed++; printf("[  FAILED  ] %s\n", t->name); }
    }
    if (teardown) teardown(&gstate);
    printf("[==========] %s: %u test(s) run.\n", name, (unsigned)n);
    printf("%s: %u passed, %u failed, %u skipped\n", name, (unsigned)pass,
           (unsigned)failed, (unsigned)skipped);
    fflush(stdout);
    return (int)failed;
}

/* tests/testutil.h - shared helpers for the CMocka suites.
 *
 * Include after <stdarg.h> <stddef.h> <setjmp.h> <stdint.h> <cmocka.h>.
 */
#ifndef MVG_TESTUTIL_H
#define MVG_TESTUTIL_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "mvg/core.h"

/* Tolerance c * MVG_EPS as a double (scales with the build's precision). */
#define TOL(c) ((double)(c) * (double)MVG_EPS)

/* Repetitions of a statistical test: a fifth (at least one) on the
 * emulated Cortex-M targets, where QEMU runs some 30x slower than native
 * and each suite has EMB_TIMEOUT (400 s); the native run keeps them all */
#if defined(__arm__)
#define TU_REPS(n) (((n) + 4) / 5)
#else
#define TU_REPS(n) (n)
#endif

/* Assert |a - b| <= tol, printing both values on failure. */
#define assert_near(a, b, tol) do { \
    double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol); \
    if (!(fabs(a_ - b_) <= t_)) { \
        print_error("%s = %.17g, %s = %.17g, |diff| = %.3g > tol %.3g\n", \
                    #a, a_, #b, b_, fabs(a_ - b_), t_); \
        fail(); } } while (0)

/* Assert x <= bound with a message. */
#define assert_le(x, bound) do { \
    double x_ = (double)(x), y_ = (double)(bound); \
    if (!(x_ <= y_)) { \
        print_error("%s = %.6g exceeds %s = %.6g\n", #x, x_, #bound, y_); \
        fail(); } } while (0)

#define assert_status(st, expect) do { \
    mvg_status s_ = (st), e_ = (expect); \
    if (s_ != e_) { \
        print_error("%s returned %s (%s), expected %s\n", #st, \
                    mvg_status_name(s_), mvg_strerror(s_), mvg_status_name(e_)); \
        fail(); } } while (0)

#define assert_ok(st) assert_status(st, MVG_OK)

/* A heap buffer with canary bytes around it, wrapped as an arena. */
typedef struct tu_arena {
    unsigned char *raw;
    size_t bytes;
    mvg_arena a;
} tu_arena;

#define TU_CANARY 64
#define TU_CANARY_BYTE 0xA5

static inline void tu_arena_open(tu_arena *t, size_t bytes)
{
    t->raw = (unsigned char *)malloc(bytes + 2 * TU_CANARY + 1);
    assert_non_null(t->raw);
    memset(t->raw, TU_CANARY_BYTE, bytes + 2 * TU_CANARY + 1);
    t->bytes = bytes;
    mvg_arena_init(&t->a, t->raw + TU_CANARY, bytes);
}

/* Checks the canaries are intact and the arena was given back. */
static inline void tu_arena_close(tu_arena *t, size_t expect_used)
{
    size_t i;
    for (i = 0; i < TU_CANARY; i++) {
        assert_int_equal(t->raw[i], TU_CANARY_BYTE);
        assert_int_equal(t->raw[TU_CANARY + t->bytes + i], TU_CANARY_BYTE);
    }
    assert_int_equal(t->a.used, expect_used);
    free(t->raw);
    t->raw = NULL;
}

/* Fill an m x n matrix (leading dim ld) with uniform [-1, 1) entries. */
static inline void tu_rand_mat(mvg_rng *r, int m, int n, mvg_real *A, int ld)
{
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++)
            A[(size_t)i * ld + j] = mvg_rng_range(r, MVG_R(-1.0), MVG_R(1.0));
}

/* Max |A - B| over an m x n block. */
static inline double tu_max_diff(int m, int n, const mvg_real *A, int lda,
                                 const mvg_real *B, int ldb)
{
    double d = 0;
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double e = fabs((double)A[(size_t)i * lda + j] - (double)B[(size_t)i * ldb + j]);
            if (e > d || e != e) d = e;
        }
    return d;
}

/* Directory of the shared data sets ($MVG_DATA, default ../shared/data),
 * or NULL (with a message saying the test is skipped) when dir/sub is
 * absent.  buf receives "<data>/<sub>". */
static inline const char *tu_data_dir(const char *sub, char *buf, size_t len)
{
    const char *d = getenv("MVG_DATA");
    FILE *f;
    char probe[1100];   /* buf (callers: 1024) + "/README.md" */
    if (!d || !*d) d = "../shared/data";
    snprintf(buf, len, "%s/%s", d, sub);
    snprintf(probe, sizeof probe, "%s/README.md", buf);
    f = fopen(probe, "r");
    if (!f) {
        printf("[  SKIP    ] data set %s not found (set MVG_DATA); skipping\n", buf);
        return NULL;
    }
    fclose(f);
    return buf;
}

#endif

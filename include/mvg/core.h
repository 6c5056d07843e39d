/* mvg/core.h - scalar type, status codes, workspace arena, elementary
 * functions, PRNG, input checks.
 *
 * The core layer uses only <stddef.h>, <stdint.h>, <float.h>, <math.h> and
 * <string.h>.  Nothing here allocates, prints or keeps global state.
 */
#ifndef MVG_CORE_H
#define MVG_CORE_H

#include <stddef.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include "mvg/version.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- scalar */

/* @@ MVG_REAL_FLOAT: define to build the whole library in single precision
 * (for single-precision FPUs such as the Cortex-M4F).  Default: double. */
#ifdef MVG_REAL_FLOAT
typedef float mvg_real;
#define MVG_EPS FLT_EPSILON       /* 1.19e-7  */
#define MVG_REAL_MAX FLT_MAX
#define MVG_REAL_MIN FLT_MIN      /* smallest normal */
#define MVG_M(fn) fn##f           /* MVG_M(sqrt)(x) -> sqrtf(x) */
#define MVG_R(c) ((float)(c))     /* real literal */
#else
typedef double mvg_real;
#define MVG_EPS DBL_EPSILON       /* 2.22e-16 */
#define MVG_REAL_MAX DBL_MAX
#define MVG_REAL_MIN DBL_MIN
#define MVG_M(fn) fn
#define MVG_R(c) ((double)(c))
#endif

#define MVG_PI MVG_R(3.14159265358979323846)

/* Size of mvg_real the library was compiled with; compare with
 * sizeof(mvg_real) to detect a header/library mismatch. */
size_t mvg_build_real_size(void);

/* ---------------------------------------------------------------- status */

typedef enum mvg_status {
    MVG_OK = 0,
    MVG_EINVAL,        /* NULL pointer, impossible dimension, NaN/Inf input  */
    MVG_ENOMEM,        /* workspace arena too small; nothing was written     */
    MVG_ESINGULAR,     /* matrix singular to working precision               */
    MVG_ENOTPD,        /* matrix not (numerically) positive definite         */
    MVG_EDEGENERATE,   /* degenerate geometry (too few / coplanar / ...)     */
    MVG_ENOCONV,       /* iteration limit reached without convergence        */
    MVG_EINFEASIBLE,   /* LP: no feasible point                              */
    MVG_EUNBOUNDED,    /* LP: objective unbounded                            */
    MVG_ECALLBACK,     /* a user callback returned nonzero (stop requested)  */
    MVG_ENONFINITE,    /* a user callback produced NaN/Inf                   */
    MVG_EIO,           /* file could not be opened/read/written (src/io)     */
    MVG_EPARSE,        /* malformed file contents (src/io)                   */
    MVG_EUNSUPPORTED,  /* feature not available in this build                */
    MVG_STATUS_COUNT_
} mvg_status;

/* Static English description of a status; never NULL ("unknown status"
 * for values out of range). */
const char *mvg_strerror(mvg_status s);
/* Static short name of a status ("MVG_OK", "MVG_EINVAL", ...). */
const char *mvg_status_name(mvg_status s);

/* ---------------------------------------------------------------- arena */

/* @@ MVG_ALIGN: alignment in bytes of every arena block (power of two).
 * 8: what double, int64 and pointers need, and no more than malloc gives on
 * every supported target (glibc 16, Emscripten and newlib/picolibc 8), so
 * that a malloc'ed buffer of a size query's bytes always suffices (with 16,
 * WASM's and Cortex-M's malloc'ed buffers fell short by the padding). */
#ifndef MVG_ALIGN
#define MVG_ALIGN 8
#endif

/* Caller-owned bump allocator.  The library takes scratch from it and gives
 * it back (mvg_arena_reset to a mark) before returning.  Initialise with
 * mvg_arena_init (a real arena over a buffer) or mvg_arena_init_measure
 * (a measuring arena, below); the fields may be read but should not be
 * written.  Every block takes its size rounded up to MVG_ALIGN, and the
 * first block after an unaligned position (only the buffer's start can be
 * one) takes the padding to the next multiple of MVG_ALIGN: a measuring
 * arena does the same arithmetic from an aligned start, which is what
 * makes the size queries exact. */
typedef struct mvg_arena {
    unsigned char *base;   /* start of the caller's buffer; NULL: an empty
                              arena (cap 0) or a measuring one            */
    size_t cap;            /* bytes in the buffer (SIZE_MAX: measuring)   */
    size_t used;           /* bytes handed out (incl. padding)    */
    size_t high;           /* high-water mark of used             */
} mvg_arena;

/* Size queries.  Every routine that takes an arena has a size query
 * mvg_xxx_workspace(dims) that runs the routine's own allocation plan (one
 * static function per routine, dims in, block pointers out) on a measuring
 * arena.  One rule for all of them:
 *   0         invalid input: the routine would return MVG_EINVAL for these
 *             dims or options (no valid query returns 0);
 *   SIZE_MAX  the size does not fit in a size_t (overflow);
 *   q         otherwise, exact: q free bytes at an MVG_ALIGN-aligned
 *             position (an arena over a buffer aligned to MVG_ALIGN, as
 *             malloc's is on the native, WASM and Cortex-M targets) suffice, and with
 *             q - 1 the routine returns MVG_ENOMEM having written no output.
 *             A buffer of unknown alignment needs q + MVG_ALIGN - 1 bytes
 *             (the first block pads to the next multiple of MVG_ALIGN).
 *             Where a routine's scratch depends on the data, q covers the
 *             worst case, the routine checks for it before writing, and
 *             the header says so.  A routine that takes no scratch for
 *             these dims reports 1 (any arena, even an empty one, works).
 * Callers test both 0 and SIZE_MAX.  Several routines run one after another
 * on the same arena need the largest of their queries; a routine that calls
 * another on its arena includes the callee's query in its own. */
#define MVG_WS_INVALID ((size_t)0)
#define MVG_WS_OVERFLOW SIZE_MAX

/* Bytes an arena block of n bytes may consume, including worst-case
 * alignment padding (an upper bound; the size queries of the converted
 * routines are exact and do not use these).  Saturates at SIZE_MAX. */
size_t mvg_ws_bytes(size_t n);
/* Same for n mvg_real / n int values. */
size_t mvg_ws_reals(size_t n);
size_t mvg_ws_ints(size_t n);
/* Saturating size arithmetic for workspace queries (SIZE_MAX = overflow). */
size_t mvg_size_add(size_t a, size_t b);
size_t mvg_size_mul(size_t a, size_t b);

/* Make an arena over buf[0..bytes).  buf may be NULL only if bytes == 0.
 * Returns MVG_EINVAL on a NULL arena or (NULL, nonzero) buffer. */
mvg_status mvg_arena_init(mvg_arena *a, void *buf, size_t bytes);
/* Make a measuring arena: no buffer, unlimited capacity; allocations only
 * advance used and high, with the alignment arithmetic of a real arena,
 * and return a non-NULL pointer that must not be read or written.  NULL
 * only when the count would pass SIZE_MAX.  Returns MVG_EINVAL on NULL. */
mvg_status mvg_arena_init_measure(mvg_arena *a);
/* 1 if a is a measuring arena, 0 otherwise (NULL included). */
int mvg_arena_measuring(const mvg_arena *a);
/* The size query's value for a plan run on the measuring arena m that
 * returned plan_status: 0 for MVG_EINVAL, SIZE_MAX for any other failure
 * (the count overflowed), else m's high-water mark (1 if it is 0). */
size_t mvg_arena_query(const mvg_arena *m, mvg_status plan_status);
/* Make room in a plan for a callee that runs later on the same arena and
 * whose size query returned q (at the callee's position in the plan):
 * on a measuring arena raises the high-water mark to used + what the
 * callee takes; on a real arena checks that it will fit (with the padding
 * at an unaligned position).  used does not move.  Returns MVG_OK, MVG_EINVAL (a NULL arena or q == 0) or
 * MVG_ENOMEM (q == SIZE_MAX, or the callee would not fit). */
mvg_status mvg_arena_need(mvg_arena *a, size_t q);
/* MVG_ALIGN-aligned block of n bytes, or NULL when the arena is full (or a
 * is NULL).  n == 0 returns a valid non-NULL pointer to zero bytes. */
void *mvg_arena_alloc(mvg_arena *a, size_t n);
mvg_real *mvg_arena_reals(mvg_arena *a, size_t n);
int *mvg_arena_ints(mvg_arena *a, size_t n);
/* Current position, and rewind to a position obtained from mark. */
size_t mvg_arena_mark(const mvg_arena *a);
void mvg_arena_reset(mvg_arena *a, size_t mark);
/* Highest value `used` has reached since init (peak workspace). */
size_t mvg_arena_high_water(const mvg_arena *a);
/* Bytes still free (ignoring alignment padding of the next block).  To
 * ask whether a routine with size query q fits, use mvg_arena_need(a, q),
 * which also counts that padding. */
size_t mvg_arena_remaining(const mvg_arena *a);

/* ------------------------------------------------- elementary functions */

/* The elementary functions the library uses, in mvg_real (src/core/mathfn.c),
 * so that a program linked with libmvg needs no libm: the library calls
 * only these, sqrt and fabs (instructions on an FPU with -fno-math-errno).
 * Same special values as C99's functions (NaN in, NaN out; signed zeros;
 * Infs).  Accuracy against a correctly rounded result, over every finite
 * argument: frexp, ldexp exact; hypot, cbrt half an ulp; log, log1p, exp, sin, cos about
 * 1 ulp (argument reduction exact for any |x|); atan2 2 ulp.  No
 * errno, no state. */
/* x = m 2^*e, |m| in [0.5, 1); 0, Inf, NaN returned unchanged with *e = 0. */
mvg_real mvg_frexp(mvg_real x, int *e);
/* x 2^n (correctly rounded on underflow; Inf on overflow). */
mvg_real mvg_ldexp(mvg_real x, int n);
/* sqrt(x^2 + y^2) without overflow or underflow of the squares;
 * Inf if either is infinite (even if the other is NaN). */
mvg_real mvg_hypot(mvg_real x, mvg_real y);
/* Real cube root (negative for negative x). */
mvg_real mvg_cbrt(mvg_real x);
/* Natural logarithm: NaN for x < 0, -Inf for +-0. */
mvg_real mvg_log(mvg_real x);
/* log(1 + x), accurate for tiny x: NaN for x < -1, -Inf for x = -1. */
mvg_real mvg_log1p(mvg_real x);
/* e^x: Inf above the overflow threshold, 0 below the underflow one. */
mvg_real mvg_exp(mvg_real x);
/* Angle of (x, y) in [-pi, pi], C99's quadrants and signed zeros. */
mvg_real mvg_atan2(mvg_real y, mvg_real x);
/* sin(x) and cos(x) together (NaN for Inf/NaN); s and c must not alias. */
void mvg_sincos(mvg_real x, mvg_real *s, mvg_real *c);
mvg_real mvg_sin(mvg_real x);
mvg_real mvg_cos(mvg_real x);

/* ---------------------------------------------------------------- PRNG */

/* xoshiro256** seeded through splitmix64.  Deterministic on every target. */
typedef struct mvg_rng {
    uint64_t s[4];
    mvg_real spare;        /* cached second Gaussian deviate */
    int has_spare;
} mvg_rng;

void mvg_rng_seed(mvg_rng *r, uint64_t seed);
uint64_t mvg_rng_u64(mvg_rng *r);
/* Uniform integer in [0, n) (n > 0; returns 0 when n == 0), unbiased. */
uint32_t mvg_rng_below(mvg_rng *r, uint32_t n);
/* Uniform real in [0, 1). */
mvg_real mvg_rng_uniform(mvg_rng *r);
/* Uniform real in [lo, hi). */
mvg_real mvg_rng_range(mvg_rng *r, mvg_real lo, mvg_real hi);
/* Standard normal deviate (polar Box-Muller). */
mvg_real mvg_rng_gauss(mvg_rng *r);

/* ---------------------------------------------------------------- checks */

/* 1 if every x[i], i < n, is finite (n == 0: 1; x NULL with n > 0: 0). */
int mvg_all_finite(const mvg_real *x, size_t n);
/* 1 if every entry of the rows x cols matrix with leading dimension ld is
 * finite. */
int mvg_mat_finite(int rows, int cols, const mvg_real *a, int ld);
/* MVG_OK if rows >= 0, cols >= 0, ld >= max(1, cols) and (a != NULL or
 * rows*cols == 0); MVG_EINVAL otherwise. */
mvg_status mvg_check_mat(int rows, int cols, const void *a, int ld);
/* mvg_check_mat plus all-finite. */
mvg_status mvg_check_mat_finite(int rows, int cols, const mvg_real *a, int ld);

#ifdef __cplusplus
}
#endif
#endif /* MVG_CORE_H */

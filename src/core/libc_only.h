/* src/core/libc_only.h - forced into every library object (-include, by the
 * Makefile's library flags: MVG_LIB_FLAGS) so that libmvg.a references no
 * libm symbol and nothing but the C runtime (memcpy, memmove, memset,
 * memcmp; libgcc's soft-float helpers on an FPU-less core).
 *
 * The library's sources call fmin/fmax (through MVG_M) and sqrt as C99
 * spells them.  With gcc and clang:
 *   - sqrt/sqrtf: -fno-math-errno (in the same flags) lets the compiler emit
 *     the FPU's square-root instruction (sqrtsd, vsqrt.f64/.f32, f64.sqrt);
 *     IEEE 754 defines the result exactly, so nothing changes to the bit.
 *     On a core without the instruction (Cortex-M3, soft float; the
 *     M4F's double) the call is renamed to mvg__sqrt (src/core/mathfn.c):
 *     correctly rounded, so again the same bits.  MVG__SOFT_SQRT selects it.
 *   - fmin/fmax and their float forms: compilers emit a libm call for them
 *     (C99 F.9.9.2 NaN rules forbid a bare minsd), so they are renamed to
 *     mvg__fmin etc., which follow the C99 rules exactly (NaN loses; the
 *     sign of a zero is respected, as musl and newlib do).
 * <math.h> is included first, so its declarations keep the C library's
 * names; only the library's own uses are renamed.  tools/check_nm.sh
 * checks every built variant.
 */
#ifndef MVG_LIBC_ONLY_H
#define MVG_LIBC_ONLY_H
#include <math.h>

#define MVG__BUILDING_LIBRARY 1

double mvg__fmin(double x, double y);
double mvg__fmax(double x, double y);
float mvg__fminf(float x, float y);
float mvg__fmaxf(float x, float y);
/* The Cortex-M7's FPv5 (the M-profile FPU with double precision,
 * __ARM_FP bit 3) has vminnm/vmaxnm, which are C99's fmin/fmax (a NaN
 * loses, -0 < +0); gcc emits them inline there, so keep the names (gcc
 * does not define __ARM_FEATURE_NUMERIC_MAXMIN for it). */
#if !(defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M' && defined(__ARM_FP) && (__ARM_FP & 8))
#define fmin mvg__fmin
#define fmax mvg__fmax
#define fminf mvg__fminf
#define fmaxf mvg__fmaxf
#endif

double mvg__sqrt(double x);
float mvg__sqrtf(float x);
#ifdef MVG__SOFT_SQRT
#define sqrt mvg__sqrt
#define sqrtf mvg__sqrtf
#endif

#endif

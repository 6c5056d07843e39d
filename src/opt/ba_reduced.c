/* src/opt/ba_reduced.c - the bundle adjuster's reduced camera(+shared)
 * system (Hartley §4.4) behind zero / subtract-block / solve: the dense
 * packed lower triangle in the arena factored by mvg_chol_packed_factor,
 * the CHOLMOD pattern (ba_cholmod.c), and preconditioned conjugate
 * gradients on the operator the point passes apply (mvg__ba_apply) with
 * the diagonal blocks as block-Jacobi preconditioner.  The interface is in
 * ba_internal.h. */
#include <string.h>
#include "mvg/ba.h"
#include "mvg/chol.h"
#include "ba_internal.h"

/* ------------------------------------------------------------ kernels */

/* C (m x n) -= A (m x k) B^T (n x k), row-major; C's rows at mvg__ba_row(i,
 * ldc, inc); lower: only j <= i (a diagonal block of the reduced matrix,
 * whose upper triangle is never read). */
static void ba_sub_abt(int m, int n, int k, const mvg_real *A, const mvg_real *B,
                       mvg_real *Cm, int ldc, int inc, int lower)
{
    int i, j, l;
    for (i = 0; i < m; i++) {
        const mvg_real *a = A + (size_t)i * k;
        mvg_real *c = Cm + mvg__ba_row(i, ldc, inc);
        int nj = lower ? i + 1 : n;
        for (j = 0; j < nj; j++) {
            const mvg_real *b = B + (size_t)j * k;
            mvg_real s = 0;
            for (l = 0; l < k; l++) s += a[l] * b[l];
            c[j] -= s;
        }
    }
}

/* C (m x n, rows at mvg__ba_row(i, ldc, inc)) -= A^T T for 2-row A (2 x m)
 * and T (2 x n): the rank-2 update at the heart of the Schur complement
 * (every observation has two rows); lower: only j <= i (diagonal blocks).
 * Unrolled by two columns for the compiler's SLP vectoriser. */
static void ba_sub_rank2(int m, int n, const mvg_real *restrict A,
                         const mvg_real *restrict T, mvg_real *restrict Cm, int ldc,
                         int inc, int lower)
{
    const mvg_real *T0 = T, *T1 = T + n;
    int i, j;
    for (i = 0; i < m; i++) {
        mvg_real a0 = A[i], a1 = A[m + i];
        mvg_real *restrict c = Cm + mvg__ba_row(i, ldc, inc);
        int nj = lower ? i + 1 : n;
        for (j = 0; j + 1 < nj; j += 2) {
            c[j] -= a0 * T0[j] + a1 * T1[j];
            c[j + 1] -= a0 * T0[j + 1] + a1 * T1[j + 1];
        }
        if (j < nj) c[j] -= a0 * T0[j] + a1 * T1[j];
    }
}

/* The unrolled 9 x 9, 11 x 11, 6 x 6, 6 x 5 and 5 x 5 kernels are left out of builds for size (-Os, the
 * microcontroller builds: __OPTIMIZE_SIZE__), which take the loops above:
 * the same operations in the same order, so the same bits, in ~8 KB
 * less flash on the M7.  MVG_BA_FIXED_KERNELS keeps, at -Os, those of the
 * pipeline's bundles (stage 1's 11-parameter camera, stage 6's 6 + 5) for
 * 3-parameter points, ~4 KB (as ba_points.c's fixed-size paths; make
 * embedded's default: docs/bench/embedded.md "M7 instructions, session
 * 9"); BA_FIX9 (the BAL camera's 9 x 9) and BA_FIX_ALL (the fixed
 * camera sizes with points of other sizes) only outside builds for size. */
#if !defined(__OPTIMIZE_SIZE__)
#define BA_UNROLL9 1
#define BA_FIX9 1
#define BA_FIX_ALL 1
#elif defined(MVG_BA_FIXED_KERNELS)
#define BA_UNROLL9 1
#endif

/* x86 with GCC or Clang: the fixed-size kernels below are also compiled for
 * AVX2 (the same source inlined into a target("avx2") copy: wider vectors,
 * the same operations in the same order, no FMA), taken when
 * mvg__ba_red_wide says the processor runs them (ctx.wide).
 * MVG_NO_X86_DISPATCH: the plain copies only. */
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) && \
    !defined(MVG_NO_X86_DISPATCH) && defined(BA_UNROLL9)
#define BA_AVX2 1
#include <cpuid.h>
#define BA_KERNEL static inline __attribute__((always_inline))
#define BA_PAIR_FN static inline __attribute__((always_inline))
#else
#define BA_KERNEL static
#if defined(BA_UNROLL9) && (defined(__GNUC__) || defined(__clang__))
/* (inlined at -Os too: the pair loop's M for its constant point size) */
#define BA_PAIR_FN static inline __attribute__((always_inline))
#else
#define BA_PAIR_FN static inline
#endif
#endif

int mvg__ba_red_wide(void)
{
#ifdef BA_AVX2
    unsigned a, b, c, d, lo, hi;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return 0;
    if (!(c & bit_OSXSAVE) || !(c & bit_AVX)) return 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    (void)hi;
    if ((lo & 6u) != 6u) return 0;                   /* XMM and YMM state */
    if (__get_cpuid_max(0, NULL) < 7) return 0;
    __cpuid_count(7, 0, a, b, c, d);
    if (!(b & bit_AVX2)) return 0;
    /* AVX-512F with its OS state (opmask, the upper ZMM halves, ZMM16-31) */
    return (b & bit_AVX512F) && (lo & 0xE6u) == 0xE6u ? 2 : 1;
#else
    return 0;
#endif
}

int mvg__ba_red_kp(void)
{
    return MVG__BA_KP;
}

#ifdef BA_FIX9
/* ba_sub_rank2 for a 9 x 9 block below the diagonal (the BAL camera, 9
 * parameters): the same arithmetic, element by element, fully unrolled so
 * that the compiler vectorises each row without a remainder loop.  Row q
 * at Cm + q ldc + inc q (q - 1) / 2. */
#define BA_R2(j) c[j] -= a0 * T[j] + a1 * T[9 + j]
BA_KERNEL void ba_sub_rank2_9(const mvg_real *restrict A, const mvg_real *restrict T,
                           mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm;
    int i;
    for (i = 0; i < 9; i++) {
        mvg_real a0 = A[i], a1 = A[9 + i];
        BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4);
        BA_R2(5); BA_R2(6); BA_R2(7); BA_R2(8);
        c += step;
        step += (size_t)inc;
    }
}

/* The same for a diagonal 9 x 9 block: its lower triangle, row i columns
 * 0..i (ba_sub_rank2 with lower = 1). */
BA_KERNEL void ba_sub_rank2_9l(const mvg_real *restrict A, const mvg_real *restrict T,
                            mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm, a0, a1;
#define BA_ROW(i) a0 = A[i]; a1 = A[9 + i]
#define BA_NEXT c += step; step += (size_t)inc
    BA_ROW(0); BA_R2(0); BA_NEXT;
    BA_ROW(1); BA_R2(0); BA_R2(1); BA_NEXT;
    BA_ROW(2); BA_R2(0); BA_R2(1); BA_R2(2); BA_NEXT;
    BA_ROW(3); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_NEXT;
    BA_ROW(4); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_NEXT;
    BA_ROW(5); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_NEXT;
    BA_ROW(6); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_NEXT;
    BA_ROW(7); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_R2(7); BA_NEXT;
    BA_ROW(8); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_R2(7); BA_R2(8);
#undef BA_ROW
#undef BA_NEXT
}
#undef BA_R2
#endif /* BA_FIX9 */

#ifdef BA_UNROLL9
#ifdef MVG_REAL_FLOAT
/* ba_sub_rank2 for the 11 x 11 blocks of stage 1's projective camera in its
 * chart (recon_projective.c: eleven of the twelve entries of P free), float
 * builds only: in double stage 1 sums its camera pairs in their Kronecker
 * form (ba_kron_pair; ba.h cam_held) and never forms these blocks.
 * Element by element the arithmetic of ba_sub_rank2, so the same bits.
 * Row q at Cm + q ldc + inc q (q - 1) / 2. */
#define BA_R2(j) c[j] -= a0 * T[j] + a1 * T[11 + j]
BA_KERNEL void ba_sub_rank2_11(const mvg_real *restrict A, const mvg_real *restrict T,
                            mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm;
    int i;
    for (i = 0; i < 11; i++) {
        mvg_real a0 = A[i], a1 = A[11 + i];
        BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5);
        BA_R2(6); BA_R2(7); BA_R2(8); BA_R2(9); BA_R2(10);
        c += step;
        step += (size_t)inc;
    }
}

BA_KERNEL void ba_sub_rank2_11l(const mvg_real *restrict A, const mvg_real *restrict T,
                             mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm, a0, a1;
#define BA_ROW(i) a0 = A[i]; a1 = A[11 + i]
#define BA_NEXT c += step; step += (size_t)inc
    BA_ROW(0); BA_R2(0); BA_NEXT;
    BA_ROW(1); BA_R2(0); BA_R2(1); BA_NEXT;
    BA_ROW(2); BA_R2(0); BA_R2(1); BA_R2(2); BA_NEXT;
    BA_ROW(3); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_NEXT;
    BA_ROW(4); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_NEXT;
    BA_ROW(5); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_NEXT;
    BA_ROW(6); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_NEXT;
    BA_ROW(7); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_R2(7); BA_NEXT;
    BA_ROW(8); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_R2(7); BA_R2(8); BA_NEXT;
    BA_ROW(9); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_R2(7); BA_R2(8); BA_R2(9); BA_NEXT;
    BA_ROW(10); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5); BA_R2(6);
    BA_R2(7); BA_R2(8); BA_R2(9); BA_R2(10);
#undef BA_ROW
#undef BA_NEXT
}
#undef BA_R2
#endif /* MVG_REAL_FLOAT */

/* The same for stage 6 (recon_ebundle.c: the Euclidean camera's 6 tangent
 * parameters, the shared K block's 5): the 6 x 6 camera-camera blocks
 * (below the diagonal and diagonal), the 6 x 5 camera-shared blocks (rows:
 * the camera's 6 coordinates, A = Jc 2 x 6; columns: the shared block's 5,
 * T 2 x 5) and the diagonal 5 x 5 shared block.  Element by element the
 * arithmetic of ba_sub_rank2, so the same bits. */
#define BA_R2(j) c[j] -= a0 * T[j] + a1 * T[6 + j]
BA_KERNEL void ba_sub_rank2_6(const mvg_real *restrict A, const mvg_real *restrict T,
                              mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm;
    int i;
    for (i = 0; i < 6; i++) {
        mvg_real a0 = A[i], a1 = A[6 + i];
        BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5);
        c += step;
        step += (size_t)inc;
    }
}

BA_KERNEL void ba_sub_rank2_6l(const mvg_real *restrict A, const mvg_real *restrict T,
                               mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm, a0, a1;
#define BA_ROW(i) a0 = A[i]; a1 = A[6 + i]
#define BA_NEXT c += step; step += (size_t)inc
    BA_ROW(0); BA_R2(0); BA_NEXT;
    BA_ROW(1); BA_R2(0); BA_R2(1); BA_NEXT;
    BA_ROW(2); BA_R2(0); BA_R2(1); BA_R2(2); BA_NEXT;
    BA_ROW(3); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_NEXT;
    BA_ROW(4); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_NEXT;
    BA_ROW(5); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4); BA_R2(5);
#undef BA_ROW
#undef BA_NEXT
}
#undef BA_R2

/* 6 x 5: A 2 x 6 (row stride 6), T 2 x 5 (row stride 5). */
#define BA_R2(j) c[j] -= a0 * T[j] + a1 * T[5 + j]
BA_KERNEL void ba_sub_rank2_65(const mvg_real *restrict A, const mvg_real *restrict T,
                               mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm;
    int i;
    for (i = 0; i < 6; i++) {
        mvg_real a0 = A[i], a1 = A[6 + i];
        BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4);
        c += step;
        step += (size_t)inc;
    }
}

BA_KERNEL void ba_sub_rank2_5l(const mvg_real *restrict A, const mvg_real *restrict T,
                               mvg_real *restrict Cm, int ldc, int inc)
{
    size_t step = (size_t)ldc;
    mvg_real *restrict c = Cm, a0, a1;
#define BA_ROW(i) a0 = A[i]; a1 = A[5 + i]
#define BA_NEXT c += step; step += (size_t)inc
    BA_ROW(0); BA_R2(0); BA_NEXT;
    BA_ROW(1); BA_R2(0); BA_R2(1); BA_NEXT;
    BA_ROW(2); BA_R2(0); BA_R2(1); BA_R2(2); BA_NEXT;
    BA_ROW(3); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_NEXT;
    BA_ROW(4); BA_R2(0); BA_R2(1); BA_R2(2); BA_R2(3); BA_R2(4);
#undef BA_ROW
#undef BA_NEXT
}
#undef BA_R2

/* 1 if a block of m x n (lower: the diagonal block) has a kernel above. */
static int ba_rank2_has_fix(int m, int n, int lower)
{
#ifdef BA_FIX9
    if (m == n && n == 9) return 1;
#endif
#ifdef MVG_REAL_FLOAT
    if (m == n) return n == 11 || n == 6 || (n == 5 && lower);
#else
    if (m == n) return n == 6 || (n == 5 && lower);
#endif
    return m == 6 && n == 5 && !lower;
}

/* The kernels as one call (m x n as ba_rank2_has_fix admits; lower: the
 * diagonal block), plain and, on x86, for AVX2. */
#ifdef BA_FIX9
#define BA_RANK2_FIX9                                                       \
    if (n == 9) {                                                           \
        if (lower) ba_sub_rank2_9l(A, T, Cm, ldc, inc);                     \
        else ba_sub_rank2_9(A, T, Cm, ldc, inc);                            \
    } else
#else
#define BA_RANK2_FIX9
#endif
#ifdef MVG_REAL_FLOAT
#define BA_RANK2_11                                                         \
    if (lower) ba_sub_rank2_11l(A, T, Cm, ldc, inc);                        \
    else ba_sub_rank2_11(A, T, Cm, ldc, inc);
#else
#define BA_RANK2_11
#endif
#define BA_RANK2_FIX_BODY                                                   \
    BA_RANK2_FIX9 if (n == 11) {                                            \
        BA_RANK2_11                                                         \
    } else if (n == 6) {                                                    \
        if (lower) ba_sub_rank2_6l(A, T, Cm, ldc, inc);                     \
        else ba_sub_rank2_6(A, T, Cm, ldc, inc);                            \
    } else if (m == 6) {                                                    \
        ba_sub_rank2_65(A, T, Cm, ldc, inc);                                \
    } else {                                                                \
        ba_sub_rank2_5l(A, T, Cm, ldc, inc);                                \
    }
static void ba_rank2_fix(int m, int n, const mvg_real *A, const mvg_real *T, mvg_real *Cm,
                         int ldc, int inc, int lower)
{
    BA_RANK2_FIX_BODY
}
#ifdef BA_AVX2
__attribute__((target("avx2"))) static void ba_rank2_fix_avx2(int m, int n, const mvg_real *A,
                                                               const mvg_real *T, mvg_real *Cm,
                                                               int ldc, int inc, int lower)
{
    BA_RANK2_FIX_BODY
}
#endif
#undef BA_RANK2_FIX_BODY
#undef BA_RANK2_11

#endif

/* ------------------------------------------------------------ dense */

/* Dense solve of the reduced system (the packed lower triangle R, row i
 * at i (i + 1) / 2) with Jacobi scaling, so that the Cholesky pivot test is
 * relative to a unit diagonal whatever the parameter scales (focal lengths
 * vs distortion): mvg_chol_packed_factor (src/linalg/chol_packed.c, blocked
 * for the cache from MVG_CHOL_PACKED_BLOCK_MIN free coordinates on, pivot
 * threshold m MVG_EPS).  The packed rows halve the storage of the largest
 * block of the workspace.  A non-finite entry fails a later pivot:
 * MVG_ENOTPD.  The solution replaces rhs.  Rows of fixed coordinates
 * (whole fixed cameras, fixed_params) are unit rows with a zero
 * right-hand side; they are squeezed out first, in place (each entry
 * moves to a packed index no larger than its own), so the factorization
 * costs m^3/6 for the m free coordinates rather than nr^3/6 - an
 * incremental reconstruction that holds most cameras fixed pays for the
 * free ones only. */
/* The reduced matrix (packed, in w.R) with the fixed coordinates squeezed
 * out, factored in place (mvg_chol_packed_factor); *m: the free
 * coordinates. */
mvg_status mvg__ba_red_factor(mvg__ba_ctx *c, int *m)
{
    int n = c->d.nr, i, j, ic, jc;
    mvg_real *R = c->w.R;
    const unsigned char *fr = c->w.fr;
    for (i = 0, ic = 0; i < n; i++) {
        const mvg_real *Ri = R + (size_t)i * (i + 1) / 2;
        mvg_real *Rc = R + (size_t)ic * (ic + 1) / 2;
        if (!fr[i]) continue;
        for (j = 0, jc = 0; j <= i; j++)
            if (fr[j]) Rc[jc++] = Ri[j];
        ic++;
    }
    *m = ic;
    return ic ? mvg_chol_packed_factor_work(ic, R, c->w.scale, c->w.cw) : MVG_OK;
}

/* w.rhs := M^-1 w.rhs with the factor of mvg__ba_red_factor (0 on the
 * fixed coordinates). */
void mvg__ba_red_back(mvg__ba_ctx *c, int m)
{
    int n = c->d.nr, i, ic;
    mvg_real *b = c->w.rhs;
    const unsigned char *fr = c->w.fr;
    for (i = 0, ic = 0; i < n; i++)
        if (fr[i]) b[ic++] = b[i];
    if (m) mvg_chol_packed_solve(m, c->w.R, c->w.scale, b);
    for (i = n - 1, ic = m - 1; i >= 0; i--) b[i] = fr[i] ? b[ic--] : 0;
}

static mvg_status ba_dense_solve(mvg__ba_ctx *c)
{
    int m;
    mvg_status st = mvg__ba_red_factor(c, &m);
    if (st == MVG_OK) mvg__ba_red_back(c, m);
    return st;
}

/* Block a (0..nb-1) of the preconditioner: packed lower triangle in R. */
static mvg_real *ba_cg_block(const mvg__ba_ctx *c, int a)
{
    const mvg__ba_dims *d = &c->d;
    size_t off = 0;
    if (d->hs) {
        if (a == 0) return c->w.R;
        off = mvg__ba_tri((size_t)d->st);
        a -= 1;
    }
    return c->w.R + off + (size_t)a * mvg__ba_tri((size_t)d->ct);
}

/* Block (a, b), a >= b, of the matrix the Schur pass forms; its row q starts
 * at mvg__ba_row(q, *ld, *inc).  Dense: the packed lower triangle (row r at
 * r (r + 1) / 2), so ld = r0 + 1, inc = 1; CHOLMOD: a row-major block;
 * CG (a == b only): the packed diagonal block, ld = 1, inc = 1. */
static inline mvg_real *ba_block(mvg__ba_ctx *c, int a, int b, int *ld, int *inc)
{
    size_t r0;
    *inc = 1;
    if (!c->full) {
        *ld = 1;
        return ba_cg_block(c, a);
    }
#ifdef MVG_WITH_CHOLMOD
    if (c->sp) {
        *ld = mvg__ba_bsize(&c->d, b);
        *inc = 0;
        return mvg__ba_sparse_block(c->sp, a, b);
    }
#endif
    r0 = (size_t)mvg__ba_boff(&c->d, a);
    *ld = (int)r0 + 1;
    return c->w.R + r0 * (r0 + 1) / 2 + (size_t)mvg__ba_boff(&c->d, b);
}

/* z = P^-1 r, the block-Jacobi preconditioner from mvg__ba_red_finish. */
static void ba_cg_precond(const mvg__ba_ctx *c, const mvg_real *r, mvg_real *z)
{
    const mvg__ba_dims *d = &c->d;
    int i;
    memcpy(z, r, sizeof(mvg_real) * (size_t)d->nr);
    for (i = 0; i < d->nb; i++) {
        int o = mvg__ba_boff(d, i);
        mvg_chol_packed_solve(mvg__ba_bsize(d, i), ba_cg_block(c, i), c->w.scale + o, z + o);
    }
}

static mvg_real ba_dot(const mvg_real *a, const mvg_real *b, int n)
{
    mvg_real s = 0;
    int i;
    for (i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* Preconditioned conjugate gradients (Golub & Van Loan Alg. 11.5.1) on
 * M* delta_a = rhs from delta_a = 0; delta_a goes to rhs (as the dense
 * solve leaves it).  Stops at |r| <= cg_tol |rhs|, at cg_max_iter
 * iterations (0: nr), or when p^T M* p <= 0 (rounding); *ok = 0 if that
 * happens at the first iteration (no descent step: raise lambda). */
static mvg_status ba_cg_solve(mvg__ba_ctx *c, mvg_real lambda, int *ok)
{
    mvg__ba_work *w = &c->w;
    int n = c->d.nr, it, i;
    int maxit = c->o->cg_max_iter > 0 ? c->o->cg_max_iter : n;
    mvg_real *x = w->delta, *r = w->rhs, *pv = w->cp, *q = w->cq;
    mvg_real rz, r0, tol;
    mvg_status s;
    *ok = 1;
    for (i = 0; i < n; i++) x[i] = 0;
    r0 = mvg__ba_norm(r, (size_t)n);
    tol = c->o->cg_tol * r0;
    ba_cg_precond(c, r, pv);
    rz = ba_dot(r, pv, n);
    for (it = 0; it < maxit && mvg__ba_norm(r, (size_t)n) > tol && r0 > 0; it++) {
        mvg_real pq, al, rz1, be;
        s = mvg__ba_apply(c, lambda, pv, q);
        if (s != MVG_OK) {
            if (s == MVG_ENOTPD) { *ok = 0; return MVG_OK; }
            return s;
        }
        c->rep.cg_iterations++;
        pq = ba_dot(pv, q, n);
        if (!(pq > 0) || !mvg__ba_finite(pq)) {
            if (it == 0) *ok = 0;
            break;
        }
        al = rz / pq;
        for (i = 0; i < n; i++) {
            x[i] += al * pv[i];
            r[i] -= al * q[i];
        }
        ba_cg_precond(c, r, q);                    /* z, in q's place */
        rz1 = ba_dot(r, q, n);
        be = rz1 / rz;
        rz = rz1;
        for (i = 0; i < n; i++) pv[i] = q[i] + be * pv[i];
    }
    memcpy(r, x, sizeof(mvg_real) * (size_t)n);
    return MVG_OK;
}

/* ------------------------------------------------------------ interface */

void mvg__ba_red_zero(mvg__ba_ctx *c, mvg_real lambda)
{
    const mvg__ba_dims *d = &c->d;
    mvg__ba_work *w = &c->w;
    int i, q, ld, inc;
    if (c->sp) {
#ifdef MVG_WITH_CHOLMOD
        mvg__ba_sparse_zero(c->sp);
#endif
    } else {
        memset(w->R, 0, sizeof(mvg_real) * (c->full ? mvg__ba_tri((size_t)d->nr)
                 : mvg__ba_tri((size_t)d->st) + (size_t)d->C * mvg__ba_tri((size_t)d->ct)));
    }
    if (w->Kd) memset(w->Kd, 0, sizeof(mvg_real) * 90 * (size_t)d->C);
#if MVG__BA_KP
    if (w->Kp && d->C > 1) memset(w->Kp, 0, sizeof(mvg_real) * 90 * mvg__ba_tri((size_t)d->C - 1));
#endif
    memset(w->rhs, 0, sizeof(mvg_real) * (size_t)d->nr);
    for (i = 0; i < d->nb; i++) {                  /* lambda D, 1 on fixed */
        int bo = mvg__ba_boff(d, i);
        mvg_real *B = ba_block(c, i, i, &ld, &inc);
        for (q = 0; q < mvg__ba_bsize(d, i); q++) {
            mvg_real dii = w->dA[bo + q];
            B[mvg__ba_row(q, ld, inc) + q] = mvg__ba_damp(dii, lambda, c->o->min_diag, w->fr[bo + q]) - dii;
        }
    }
}

void mvg__ba_red_sub_rank2(mvg__ba_ctx *c, int a, int b, const mvg_real *Ja,
                           const mvg_real *T)
{
    int ld, inc;
    mvg_real *B = ba_block(c, a, b, &ld, &inc);
    int m = mvg__ba_bsize(&c->d, a), n = mvg__ba_bsize(&c->d, b);
#ifdef BA_UNROLL9
    if (ba_rank2_has_fix(m, n, a == b)) {
#ifdef BA_AVX2
        if (c->wide) {
            ba_rank2_fix_avx2(m, n, Ja, T, B, ld, inc, a == b);
            return;
        }
#endif
        ba_rank2_fix(m, n, Ja, T, B, ld, inc, a == b);
        return;
    }
#endif
    ba_sub_rank2(m, n, Ja, T, B, ld, inc, a == b);
}

/* M = Q Jp^T + dg I (2 x 2) for 2-row Q and Jp (2 x pt): each entry
 * summed over the coordinates in order from dg (or 0), as the Schur pass
 * always has. */
BA_PAIR_FN void ba_pair_m(int pt, const mvg_real *Q, const mvg_real *Jp, mvg_real dg,
                          mvg_real *M)
{
    int i;
    M[0] = dg;
    M[1] = 0;
    M[2] = 0;
    M[3] = dg;
    for (i = 0; i < pt; i++) {
        M[0] += Q[i] * Jp[i];
        M[1] += Q[i] * Jp[pt + i];
        M[2] += Q[pt + i] * Jp[i];
        M[3] += Q[pt + i] * Jp[pt + i];
    }
}

/* T = M Jc (2 x ct) for the 2 x 2 M above. */
BA_PAIR_FN void ba_pair_t(int ct, const mvg_real *M, const mvg_real *restrict Jc,
                          mvg_real *restrict T)
{
    mvg_real m0 = M[0], m1 = M[1], m2 = M[2], m3 = M[3];
    int m;
    for (m = 0; m < ct; m++) T[m] = m0 * Jc[m] + m1 * Jc[ct + m];          /* (row by  */
    for (m = 0; m < ct; m++) T[ct + m] = m2 * Jc[m] + m3 * Jc[ct + m];     /* row: SLP) */
}

#if defined(BA_AVX2) && !defined(MVG_REAL_FLOAT)
#define BA_KW 1
#include <immintrin.h>
static const long long ba_kw_mask[4] = {-1, -1, -1, 0};
/* ba_kron_pair (below) with the AVX2 operations, double: T = M A_b as two
 * 3-lane vectors (t0[j] = M0 Ab[j] + M1 Ab[3 + j], as the plain copy),
 * each row of C = A_a^T T as one (Aa[i] t0[j] + Aa[3 + i] t1[j]), each
 * C[s] broadcast from its row by a lane permute, and the ten columns of a
 * compact row as 4 + 4 + 2 lanes, c[t] - C[s] xx[t] (a multiply, then a
 * subtract).  The lanes past 3 of A's rows are masked off (never read).
 * The same operations on every value as the plain copy: the same bits. */
__attribute__((target("avx2"))) static inline __attribute__((always_inline)) void
ba_kron_pair_w(const double *Aa, const double *M, const double *Ab, const double *xx,
               double *B, int ld, int inc)
{
    const __m256i m3 = _mm256_loadu_si256((const __m256i *)(const void *)ba_kw_mask);
    const __m256d x0 = _mm256_loadu_pd(xx), x1 = _mm256_loadu_pd(xx + 4);
    const __m128d x2 = _mm_loadu_pd(xx + 8);
    const __m256d b0 = _mm256_maskload_pd(Ab, m3), b1 = _mm256_maskload_pd(Ab + 3, m3);
    const __m256d t0 = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(M[0]), b0),
                                     _mm256_mul_pd(_mm256_set1_pd(M[1]), b1));
    const __m256d t1 = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(M[2]), b0),
                                     _mm256_mul_pd(_mm256_set1_pd(M[3]), b1));
    size_t step = (size_t)ld;
    double *c = B;
    int i;
#define BA_KW_ROW(cv)                                                           \
    _mm256_storeu_pd(c, _mm256_sub_pd(_mm256_loadu_pd(c), _mm256_mul_pd(cv, x0))); \
    _mm256_storeu_pd(c + 4, _mm256_sub_pd(_mm256_loadu_pd(c + 4), _mm256_mul_pd(cv, x1))); \
    _mm_storeu_pd(c + 8, _mm_sub_pd(_mm_loadu_pd(c + 8),                         \
                                    _mm_mul_pd(_mm256_castpd256_pd128(cv), x2))); \
    c += step;                                                                  \
    step += (size_t)inc
    for (i = 0; i < 3; i++) {
        const __m256d ci = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(Aa[i]), t0),
                                         _mm256_mul_pd(_mm256_set1_pd(Aa[3 + i]), t1));
        __m256d cv;
        cv = _mm256_permute4x64_pd(ci, 0x00);
        BA_KW_ROW(cv);
        cv = _mm256_permute4x64_pd(ci, 0x55);
        BA_KW_ROW(cv);
        cv = _mm256_permute4x64_pd(ci, 0xAA);
        BA_KW_ROW(cv);
    }
#undef BA_KW_ROW
}

/* The AVX-512 copy of the Kronecker pair kernel (c->wide 2, double): C
 * summed as ba_kron_pair_w sums it, then each row s of the compact sums
 * as an 8-lane and a 2-lane vector, c[t] - C[s] xx[t] (a multiply, then a
 * subtract; 18 of each a pair where the AVX2 copy takes 27), C[s]
 * broadcast from its row's store.  The same operations on every value as
 * the plain copy: the same bits. */
#define BA_KZ 1
__attribute__((target("avx512f"))) static inline __attribute__((always_inline)) void
ba_kron_pair_z(const double *Aa, const double *M, const double *Ab, __m512d x0, __m128d x1,
               double *B, int ld, int inc)
{
    const __m256i m3 = _mm256_loadu_si256((const __m256i *)(const void *)ba_kw_mask);
    const __m256d b0 = _mm256_maskload_pd(Ab, m3), b1 = _mm256_maskload_pd(Ab + 3, m3);
    const __m256d t0 = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(M[0]), b0),
                                     _mm256_mul_pd(_mm256_set1_pd(M[1]), b1));
    const __m256d t1 = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(M[2]), b0),
                                     _mm256_mul_pd(_mm256_set1_pd(M[3]), b1));
    double Cs[12];
    size_t step = (size_t)ld;
    double *c = B;
    int i, j;
    for (i = 0; i < 3; i++)                 /* row i of C: C[3 i .. 3 i + 2] */
        _mm256_storeu_pd(Cs + 4 * i, _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(Aa[i]), t0),
                                                   _mm256_mul_pd(_mm256_set1_pd(Aa[3 + i]), t1)));
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            const __m512d cv = _mm512_set1_pd(Cs[4 * i + j]);
            _mm512_storeu_pd(c, _mm512_sub_pd(_mm512_loadu_pd(c), _mm512_mul_pd(cv, x0)));
            _mm_storeu_pd(c + 8, _mm_sub_pd(_mm_loadu_pd(c + 8),
                                            _mm_mul_pd(_mm512_castpd512_pd128(cv), x1)));
            c += step;
            step += (size_t)inc;
        }
}
#endif

/* One camera pair of a point in the Kronecker form (c->kron,
 * ba_internal.h): C = A_a^T (M A_b) (3 x 3; T = M A_b first, each entry
 * summed as ba_pair_t sums), then row s = 3 i + i' of the block's compact
 * sums c[t] -= C[s] xx[t], t = 0..9 (rows at ld, inc as the blocks').  The
 * 9 x 10 products of Jc_a^T M Jc_b's 121 (the rank-2 update's 242
 * multiplies: 90 and 30). */
BA_PAIR_FN void ba_kron_pair(const mvg_real *Aa, const mvg_real *M, const mvg_real *Ab,
                             const mvg_real *restrict xx, mvg_real *restrict B, int ld, int inc)
{
    mvg_real t0[3], t1[3];
    size_t step = (size_t)ld;
    mvg_real *restrict c = B;
    int i, j;
    for (j = 0; j < 3; j++) {
        t0[j] = M[0] * Ab[j] + M[1] * Ab[3 + j];
        t1[j] = M[2] * Ab[j] + M[3] * Ab[3 + j];
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            const mvg_real cs = Aa[i] * t0[j] + Aa[3 + i] * t1[j];
            c[0] -= cs * xx[0]; c[1] -= cs * xx[1]; c[2] -= cs * xx[2]; c[3] -= cs * xx[3];
            c[4] -= cs * xx[4]; c[5] -= cs * xx[5]; c[6] -= cs * xx[6]; c[7] -= cs * xx[7];
            c[8] -= cs * xx[8]; c[9] -= cs * xx[9];
            c += step;
            step += (size_t)inc;
        }
}

/* One pass over ob for mvg__ba_red_sub_pairs (below), plain and, on x86,
 * for AVX2: per pair M, T and the block update in one place, T in the
 * fixed-size kernels' registers (ct 6, 9), no call per pair, the
 * loop itself per size. */
/* T = M Jc for ct = N written out (ba_pair_t's arithmetic): straight
 * lines, which the compiler's SLP vectoriser packs where -O2 leaves the
 * loop scalar. */
#define BA_PT(T, J, N, j) T[j] = M[0] * J[j] + M[1] * J[N + j], T[N + j] = M[2] * J[j] + M[3] * J[N + j]
#define BA_PAIR_T6(T, J) BA_PT(T, J, 6, 0); BA_PT(T, J, 6, 1); BA_PT(T, J, 6, 2); \
    BA_PT(T, J, 6, 3); BA_PT(T, J, 6, 4); BA_PT(T, J, 6, 5)
#define BA_PAIR_T9(T, J) BA_PT(T, J, 9, 0); BA_PT(T, J, 9, 1); BA_PT(T, J, 9, 2); \
    BA_PT(T, J, 9, 3); BA_PT(T, J, 9, 4); BA_PT(T, J, 9, 5); BA_PT(T, J, 9, 6);   \
    BA_PT(T, J, 9, 7); BA_PT(T, J, 9, 8)
#define BA_PAIR_T11(T, J) BA_PT(T, J, 11, 0); BA_PT(T, J, 11, 1); BA_PT(T, J, 11, 2); \
    BA_PT(T, J, 11, 3); BA_PT(T, J, 11, 4); BA_PT(T, J, 11, 5); BA_PT(T, J, 11, 6);  \
    BA_PT(T, J, 11, 7); BA_PT(T, J, 11, 8); BA_PT(T, J, 11, 9); BA_PT(T, J, 11, 10)

/* The loop over ob with the point size PT (a constant where it can be)
 * and the update UPD of block B from M; dense: block (a, b) at Ba +
 * boff(b), boff(b) = hs st + (b - hs) ct for a camera block b >= hs. */
#define BA_PAIRS_LOOP(PT, UPD)                                                  \
    for (b = 0; b < n; b++) {                                                   \
        const mvg__ba_pobs *o = ob + b;                                         \
        mvg_real M[4], *B;                                                      \
        if (o->blk < 0 || o->blk > oa->blk || (!full && o->blk != oa->blk))     \
            continue;                                                           \
        B = dense ? Ba + (o->blk * ct + off0) : ba_block(c, oa->blk, o->blk, &ld, &inc); \
        ba_pair_m(PT, Q, o->Jp, b == self ? MVG_R(-1.0) : 0, M);                \
        UPD()                                                                   \
    }
#define BA_UPD_ANY()                                                            \
    ba_pair_t(ct, M, o->Jc, c->w.T);                                            \
    ba_sub_rank2(ct, ct, oa->Jc, c->w.T, B, ld, inc, o->blk == oa->blk);
#ifdef BA_FIX_ALL
#define BA_PAIR_CASE(N, UPD)                                                    \
    if (ct == N) {                                                              \
        if (pt == 3) BA_PAIRS_LOOP(3, UPD)                                      \
        else BA_PAIRS_LOOP(pt, UPD)                                             \
        return;                                                                 \
    }
#else                                   /* builds for size: 3-parameter points */
#define BA_PAIR_CASE(N, UPD)                                                    \
    if (ct == N && pt == 3) {                                                   \
        BA_PAIRS_LOOP(3, UPD)                                                   \
        return;                                                                 \
    }
#endif
#ifdef BA_UNROLL9
#define BA_UPD_FIX(N)                                                           \
    {                                                                           \
        mvg_real Tn[2 * N];                                                     \
        BA_PAIR_T##N(Tn, o->Jc);                                                \
        if (o->blk == oa->blk) ba_sub_rank2_##N##l(oa->Jc, Tn, B, ld, inc);     \
        else ba_sub_rank2_##N(oa->Jc, Tn, B, ld, inc);                          \
    }
#define BA_UPD_F9() BA_UPD_FIX(9)
#define BA_UPD_F6() BA_UPD_FIX(6)
#ifdef MVG_REAL_FLOAT               /* (float: stage 1's 2 x 11 blocks) */
#define BA_UPD_F11() BA_UPD_FIX(11)
#define BA_PAIR_F11 BA_PAIR_CASE(11, BA_UPD_F11)
#else
#define BA_PAIR_F11
#endif
#ifdef BA_FIX9
#define BA_PAIR_FIXES BA_PAIR_F11 BA_PAIR_CASE(9, BA_UPD_F9) BA_PAIR_CASE(6, BA_UPD_F6)
#else
#define BA_PAIR_FIXES BA_PAIR_F11 BA_PAIR_CASE(6, BA_UPD_F6)
#endif
#else
#define BA_PAIR_FIXES
#endif
#define BA_PAIR_FIXES_WIDE BA_PAIR_FIXES
#define BA_KPAIR_PLAIN() ba_kron_pair(oa->Ka, M, o->Ka, c->kxx, B, kl, ki);
#ifdef BA_KZ
#define BA_KPAIR_Z() ba_kron_pair_z(oa->Ka, M, o->Ka, kx0, kx1, B, kl, ki);
#endif
#ifdef BA_KW
#define BA_KPAIR_WIDE() ba_kron_pair_w(oa->Ka, M, o->Ka, c->kxx, B, kl, ki);
#else
#define BA_KPAIR_WIDE BA_KPAIR_PLAIN
#endif
#define BA_PAIRS_BODY(FIXES)                                                    \
    int ct = c->d.ct, pt = c->d.pt, b, ld = 0, inc = 1, full = c->full;         \
    int dense = full && !c->sp, off0 = c->d.hs * (c->d.st - ct);                \
    mvg_real *Ba = NULL;                                                        \
    if (dense) {                                                                \
        size_t r0 = (size_t)mvg__ba_boff(&c->d, oa->blk);                      \
        ld = (int)r0 + 1;                                                       \
        Ba = c->w.R + r0 * (r0 + 1) / 2;                                        \
    }                                                                           \
    FIXES                                                                       \
    BA_PAIRS_LOOP(pt, BA_UPD_ANY)
/* w.Kp's pairs (a, 0) (NULL without w.Kp): pair (a, b) at 90 (a (a - 1) / 2 + b) */
#if MVG__BA_KP
#define BA_KP_ROW(c, a) ((c)->w.Kp ? (c)->w.Kp + ((a) ? 90 * mvg__ba_tri((size_t)(a) - 1) : 0) : NULL)
#else
#define BA_KP_ROW(c, a) NULL
#endif
/* The Kronecker pass (c->kron: ct 11, no shared block, the whole matrix):
 * the diagonal block by DIAG, the others by KP. */
#define BA_KRON_LOOP(PT, KP)                                                    \
    for (b = 0; b < n; b++) {                                                   \
        const mvg__ba_pobs *o = ob + b;                                         \
        mvg_real M[4], *B;                                                      \
        int kl = 10, ki = 0;                                                    \
        if (o->blk < 0 || o->blk > oa->blk) continue;                           \
        if (o->blk == oa->blk)                                                  \
            B = c->w.Kd + (size_t)o->blk * 90;                                  \
        else if (Kp)                                                            \
            B = Kp + (size_t)o->blk * 90;                                       \
        else {                                                                  \
            B = dense ? Ba + (size_t)o->blk * 11 : ba_block(c, oa->blk, o->blk, &ld, &inc); \
            kl = ld;                                                            \
            ki = inc;                                                           \
        }                                                                       \
        ba_pair_m(PT, Q, o->Jp, b == self ? MVG_R(-1.0) : 0, M);                \
        KP()                                                                    \
    }
#define BA_KRON_BODY(KP)                                                        \
    int pt = c->d.pt, b, ld = 0, inc = 1, dense = !c->sp;                       \
    mvg_real *Ba = NULL, *Kp = BA_KP_ROW(c, oa->blk);                           \
    if (!Kp && dense) {                                                         \
        size_t r0 = (size_t)oa->blk * 11;                                       \
        ld = (int)r0 + 1;                                                       \
        Ba = c->w.R + r0 * (r0 + 1) / 2;                                        \
    }                                                                           \
    if (pt == 3) BA_KRON_LOOP(3, KP)                                            \
    else BA_KRON_LOOP(pt, KP)
static void ba_pairs(mvg__ba_ctx *c, const mvg__ba_pobs *oa, const mvg_real *Q,
                     const mvg__ba_pobs *ob, int n, int self)
{
    BA_PAIRS_BODY(BA_PAIR_FIXES)
}
static void ba_pairs_kron(mvg__ba_ctx *c, const mvg__ba_pobs *oa, const mvg_real *Q,
                          const mvg__ba_pobs *ob, int n, int self)
{
    BA_KRON_BODY(BA_KPAIR_PLAIN)
}
#ifdef BA_AVX2
__attribute__((target("avx2"))) static void ba_pairs_avx2(mvg__ba_ctx *c, const mvg__ba_pobs *oa,
                                                          const mvg_real *Q,
                                                          const mvg__ba_pobs *ob, int n, int self)
{
    BA_PAIRS_BODY(BA_PAIR_FIXES_WIDE)
}
__attribute__((target("avx2"))) static void ba_pairs_kron_avx2(mvg__ba_ctx *c,
                                                               const mvg__ba_pobs *oa,
                                                               const mvg_real *Q,
                                                               const mvg__ba_pobs *ob, int n,
                                                               int self)
{
    BA_KRON_BODY(BA_KPAIR_WIDE)
}
#ifdef BA_KZ
__attribute__((target("avx512f"))) static void ba_pairs_kron_avx512(mvg__ba_ctx *c,
                                                                   const mvg__ba_pobs *oa,
                                                                   const mvg_real *Q,
                                                                   const mvg__ba_pobs *ob,
                                                                   int n, int self)
{
    const __m512d kx0 = _mm512_loadu_pd(c->kxx);
    const __m128d kx1 = _mm_loadu_pd(c->kxx + 8);
    {
        BA_KRON_BODY(BA_KPAIR_Z)
    }
}
#endif
#endif
#undef BA_PAIRS_BODY
#undef BA_PAIRS_LOOP
#undef BA_KRON_BODY
#undef BA_KRON_LOOP
#undef BA_PAIR_CASE
#undef BA_PAIR_FIXES
#undef BA_PAIR_FIXES_WIDE
#undef BA_UPD_ANY
#undef BA_UPD_FIX
#undef BA_UPD_F9
#undef BA_UPD_F6
#undef BA_UPD_F11
#undef BA_PAIR_F11
#undef BA_KPAIR_PLAIN
#undef BA_KPAIR_WIDE
#undef BA_KPAIR_Z
#undef BA_PT
#undef BA_PAIR_T6
#undef BA_PAIR_T9
#undef BA_PAIR_T11

void mvg__ba_red_sub_pairs(mvg__ba_ctx *c, const mvg__ba_pobs *oa, const mvg_real *Q,
                           const mvg__ba_pobs *ob, int n, int self)
{
#ifdef BA_AVX2
    if (c->wide) {
#ifdef BA_KZ
        if (c->kron && c->wide == 2) {
            ba_pairs_kron_avx512(c, oa, Q, ob, n, self);
            return;
        }
#endif
        if (c->kron) ba_pairs_kron_avx2(c, oa, Q, ob, n, self);
        else ba_pairs_avx2(c, oa, Q, ob, n, self);
        return;
    }
#endif
    if (c->kron) ba_pairs_kron(c, oa, Q, ob, n, self);
    else ba_pairs(c, oa, Q, ob, n, self);
}

/* The compact sums' column of each tangent column r of a camera (free
 * mask f, held entry h): col[c][r] = 10 i' + t(c, c') with ambient entry
 * 4 i' + c' = r + (r >= h), for each X-row c; 255 for a fixed column. */
static void ba_kron_cols(const unsigned char *f, int h, unsigned char col[4][11])
{
    /* t(c, c') of ba_internal.h's kxx order, symmetric */
    static const unsigned char kt[16] = {0, 1, 2, 3, 1, 4, 5, 6, 2, 5, 7, 8, 3, 6, 8, 9};
    int q, r;
    for (r = 0; r < 11; r++) {
        int m = r + (r >= h);
        for (q = 0; q < 4; q++)
            col[q][r] = f[r] ? (unsigned char)(10 * (m >> 2) + kt[4 * q + (m & 3)]) : 255;
    }
}

void mvg__ba_red_kron_expand(mvg__ba_ctx *c)
{
    const unsigned char *held = c->pb->cam_held;
    int C = c->d.C, a, b, q, r, s, t, ld, inc;
    mvg_real *B;
    for (a = 0; a < C; a++) {
        const unsigned char *fa = c->w.fr + (size_t)a * 11;
        int ha = held[a];
        if (mvg__ba_cam_fixed(c, a)) continue;
        {                                          /* the diagonal block, lower */
            const mvg_real *S = c->w.Kd + (size_t)a * 90;
            unsigned char col[4][11];
            mvg_real *row;
            size_t step;
            B = ba_block(c, a, a, &ld, &inc);
            ba_kron_cols(fa, ha, col);
            for (q = 0, row = B, step = (size_t)ld; q < 11; q++) {
                int m = q + (q >= ha);
                const mvg_real *Sq = S + 30 * (m >> 2);
                const unsigned char *cq = col[m & 3];
                if (fa[q])
                    for (r = 0; r <= q; r++)
                        if (cq[r] != 255) row[r] += Sq[cq[r]];
                row += step;
                step += (size_t)inc;
            }
        }
        for (b = 0; b < a; b++) {
            const unsigned char *fb = c->w.fr + (size_t)b * 11;
            unsigned char col[4][11];
            mvg_real *S = c->w.Ks, *row;
            size_t step;
            int hb = held[b];
            if (mvg__ba_cam_fixed(c, b)) continue;
            B = ba_block(c, a, b, &ld, &inc);
            if (!B) continue;                          /* (CHOLMOD: no such pair) */
#if MVG__BA_KP
            if (c->w.Kp)                               /* (summed there) */
                S = BA_KP_ROW(c, a) + 90 * (size_t)b;
            else
#endif
                for (s = 0, row = B, step = (size_t)ld; s < 9; s++) {
                    for (t = 0; t < 10; t++) S[10 * s + t] = row[t];
                    row += step;
                    step += (size_t)inc;
                }
            ba_kron_cols(fb, hb, col);
            for (q = 0, row = B, step = (size_t)ld; q < 11; q++) {
                int m = q + (q >= ha);
                const mvg_real *Sq = S + 30 * (m >> 2);
                const unsigned char *cq = col[m & 3];
                for (r = 0; r < 11; r++) row[r] = fa[q] && cq[r] != 255 ? Sq[cq[r]] : 0;
                row += step;
                step += (size_t)inc;
            }
        }
    }
}

void mvg__ba_red_sub_abt(mvg__ba_ctx *c, int a, int k, const mvg_real *A, const mvg_real *B)
{
    int ld, inc, n = mvg__ba_bsize(&c->d, a);
    mvg_real *M = ba_block(c, a, a, &ld, &inc);
    ba_sub_abt(n, n, k, A, B, M, ld, inc, 1);
}

int mvg__ba_red_finish(mvg__ba_ctx *c)
{
    const mvg__ba_dims *d = &c->d;
    int i;
    if (!c->full)
        for (i = 0; i < d->nb; i++)
            if (mvg_chol_packed_factor_work(mvg__ba_bsize(d, i), ba_cg_block(c, i),
                                            c->w.scale + mvg__ba_boff(d, i), NULL) != MVG_OK)
                return 0;
    return 1;
}

mvg_status mvg__ba_red_solve(mvg__ba_ctx *c, mvg_real lambda, int *ok)
{
    mvg_status st;
    if (!c->full) return ba_cg_solve(c, lambda, ok);
#ifdef MVG_WITH_CHOLMOD
    if (c->sp) {
        st = mvg__ba_sparse_solve(c->sp, c->w.rhs, c->w.rhs);
        if (st == MVG_ENOMEM) return st;
    } else
#endif
        st = ba_dense_solve(c);
    *ok = st == MVG_OK;
    return MVG_OK;
}

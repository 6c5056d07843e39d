/* src/linalg/chol_packed.c - Cholesky L L^T of a symmetric positive definite
 * matrix stored as its packed lower triangle by rows (row i: entries
 * (i, 0..i) at i (i + 1) / 2), blocked for the cache: the reduced camera
 * system of the bundle adjustment (Hartley §4.4) at the machine's speed.
 *
 * Right-looking blocked Cholesky (Golub & Van Loan Alg. 4.2.4 in block
 * form): for each panel of NB columns K..K+kb-1,
 *   1. L11 L11^T = A11          (row Cholesky of the diagonal block),
 *   2. L21 = A21 L11^-T         (the panel below it),
 *   3. A22 <- A22 - L21 L21^T   (the trailing lower triangle: ~all flops).
 * L21 is copied, transposed, into the scratch in groups of MR rows
 * (group g holds rows 4g..4g+3 of L21 as kb x MR, row-major), so that step 2
 * is axpy's over a group and step 3 a 4 x 4 outer-product kernel over two
 * contiguous kb x 4 slices: plain C that the compiler's SLP vectoriser
 * turns into vector code (no reductions, which C's floating-point rules
 * keep scalar).  Small systems (n < MVG_CHOL_PACKED_BLOCK_MIN) take the
 * unblocked row algorithm and no scratch at all, so embedded programs pay
 * nothing for the blocked path. */
#include "mvg/chol.h"
#include "linalg_priv.h"

#define NB MVG_CHOL_PACKED_NB
#define MR 4

/* x86 with GCC or Clang: the panel update is compiled twice, as plain C
 * (the baseline ISA, SSE2 on x86-64) and for AVX2, and the factorization
 * takes the AVX2 copy when the processor and the OS support it (cpuid
 * leaf 7 and XGETBV, asked on each call: no global state).  In float the
 * AVX2 copy is the same C source; in double it is written with the AVX2
 * operations (panel_update_avx2 below: wider register blocks), with the
 * same operations in the same order on every element.  No FMA (the target
 * adds no "fma", the build has -ffp-contract=off), so the results are
 * bit-identical to the plain path (tests/test_ba_chol.c,
 * test_packed_blocked_bits, checks both against the order written out
 * plainly).  Define MVG_NO_X86_DISPATCH to build the plain path only. */
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) && \
    !defined(MVG_NO_X86_DISPATCH) && !defined(MVG_CHOL_PACKED_UNBLOCKED)
#define PACKED_AVX2 1
#include <cpuid.h>
#define PACKED_INLINE static inline __attribute__((always_inline))
static int packed_cpu_avx2(void)
{
    unsigned a, b, c, d, lo, hi;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return 0;
    if (!(c & bit_OSXSAVE) || !(c & bit_AVX)) return 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    (void)hi;
    if ((lo & 6u) != 6u) return 0;                   /* XMM and YMM state */
    if (__get_cpuid_max(0, NULL) < 7) return 0;
    __cpuid_count(7, 0, a, b, c, d);
    return (b & bit_AVX2) != 0;
}
#else
#define PACKED_INLINE static
#endif

static size_t ptri(size_t i) { return i * (i + 1) / 2; }

size_t mvg_chol_packed_scratch(int n)
{
    size_t groups;
#ifdef MVG_CHOL_PACKED_UNBLOCKED
    (void)groups;
    (void)n;
    return 0;
#endif
    if (n < MVG_CHOL_PACKED_BLOCK_MIN) return 0;
    groups = ((size_t)n + MR - 1) / MR;
    return mvg_size_mul(groups, (size_t)NB * MR);
}

/* The allocation plan of mvg_chol_packed_factor (and of its size query):
 * the panel scratch W of mvg_chol_packed_scratch(n) reals, none (W NULL)
 * below MVG_CHOL_PACKED_BLOCK_MIN. */
static mvg_status packed_plan(int n, mvg_arena *ws, mvg_real **W)
{
    size_t need = mvg_chol_packed_scratch(n);
    *W = need ? mvg_arena_reals(ws, need) : NULL;
    return *W || !need ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_chol_packed_workspace(int n)
{
    mvg_arena a;
    mvg_real *W;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, packed_plan(n, &a, &W));
}

/* Jacobi scaling s_i = 1 / sqrt(a_ii), R <- S R S.  0 if a diagonal entry
 * is not positive and finite. */
static int packed_scale(int n, mvg_real *R, mvg_real *s)
{
    int i, j;
    for (i = 0; i < n; i++) {
        mvg_real dii = R[ptri((size_t)i) + (size_t)i];
        if (!(dii > 0) || !isfinite(dii)) return 0;
        s[i] = 1 / MVG_M(sqrt)(dii);
    }
    for (i = 0; i < n; i++) {
        mvg_real *Ri = R + ptri((size_t)i), si = s[i];
        for (j = 0; j <= i; j++) Ri[j] *= si * s[j];
    }
    return 1;
}

/* Row i of the unblocked row Cholesky from column j0 on (entries c0..j0-1
 * of row i final): l_ij = (a_ij - sum_{c0<=k<j} l_ik l_jk) / l_jj for
 * j0 <= j < je, then the pivot when the row's diagonal is in the columns
 * (diag).  Every sum runs over k in increasing order, one term at a time. */
static mvg_status row_finish(mvg_real *R, int i, int j0, int je, int c0, int diag, mvg_real tol)
{
    mvg_real *Ri = R + ptri((size_t)i), t;
    int j, k;
    for (j = j0; j < je; j++) {
        const mvg_real *Rj = R + ptri((size_t)j);
        t = Ri[j];
        for (k = c0; k < j; k++) t -= Ri[k] * Rj[k];
        Ri[j] = t / Rj[j];
    }
    if (diag) {
        t = Ri[i];
        for (k = c0; k < i; k++) t -= Ri[k] * Ri[k];
        if (!(t > tol)) return MVG_ENOTPD;           /* also NaN */
        Ri[i] = MVG_M(sqrt)(t);
    }
    return MVG_OK;
}

/* Register blocking of the row algorithm (not in size-optimised builds,
 * i.e. the microcontroller ones: __OPTIMIZE_SIZE__, which take
 * row_finish alone).  Two rows (a = row i, b = row i + 1) times four
 * columns j..j+3 (< i, rows j..j+3 final): the eight dot products of
 * row_finish as eight independent chains sharing their loads (6 loads per
 * 8 multiply-subtracts, where row_finish waits on one chain).  Each chain
 * still subtracts its terms one at a time for k = c0, c0+1, ..., j+3 (the
 * last ones, k in j..j+2, inside the 4-column triangle once l_ij..l_ij+2
 * are known), and divides last, so every element gets the operations of
 * row_finish in the same order: the same bits. */
#if !defined(__OPTIMIZE_SIZE__)
#define ROWS_2X4 1
static void rows_block_2x4(mvg_real *restrict a, mvg_real *restrict b, const mvg_real *R,
                           int j, int c0)
{
    const mvg_real *r0 = R + ptri((size_t)j), *r1 = R + ptri((size_t)j + 1);
    const mvg_real *r2 = R + ptri((size_t)j + 2), *r3 = R + ptri((size_t)j + 3);
    mvg_real a0 = a[j], a1 = a[j + 1], a2 = a[j + 2], a3 = a[j + 3];
    mvg_real b0 = b[j], b1 = b[j + 1], b2 = b[j + 2], b3 = b[j + 3];
    int k;
    for (k = c0; k < j; k++) {
        mvg_real x = a[k], y = b[k], u0 = r0[k], u1 = r1[k], u2 = r2[k], u3 = r3[k];
        a0 -= x * u0; a1 -= x * u1; a2 -= x * u2; a3 -= x * u3;
        b0 -= y * u0; b1 -= y * u1; b2 -= y * u2; b3 -= y * u3;
    }
    /* the triangle of columns j..j+3: k = j, j+1, j+2 in order */
    a0 /= r0[j];
    b0 /= r0[j];
    a1 -= a0 * r1[j];
    b1 -= b0 * r1[j];
    a1 /= r1[j + 1];
    b1 /= r1[j + 1];
    a2 -= a0 * r2[j];
    b2 -= b0 * r2[j];
    a2 -= a1 * r2[j + 1];
    b2 -= b1 * r2[j + 1];
    a2 /= r2[j + 2];
    b2 /= r2[j + 2];
    a3 -= a0 * r3[j];
    b3 -= b0 * r3[j];
    a3 -= a1 * r3[j + 1];
    b3 -= b1 * r3[j + 1];
    a3 -= a2 * r3[j + 2];
    b3 -= b2 * r3[j + 2];
    a3 /= r3[j + 3];
    b3 /= r3[j + 3];
    a[j] = a0; a[j + 1] = a1; a[j + 2] = a2; a[j + 3] = a3;
    b[j] = b0; b[j + 1] = b1; b[j + 2] = b2; b[j + 3] = b3;
}
#endif

/* Unblocked row Cholesky of rows r0..r1-1 restricted to columns c0..: for
 * each row i, l_ij = (a_ij - sum_{c0<=k<j} l_ik l_jk) / l_jj for c0 <= j <
 * min(i, c1), and for i < c1 also the pivot.  Rows < c1 of the columns
 * c0..c1-1 must already be final when a row >= c1 is processed.  Rows go
 * by pairs through rows_block_2x4 where it is compiled (the columns below
 * both rows' diagonal, four at a time), then row_finish does the rest of
 * each row, row i before row i + 1 (whose column i needs l_ii). */
static mvg_status rows_factor(mvg_real *R, int r0, int r1, int c0, int c1, mvg_real tol)
{
    int i = r0;
    mvg_status st;
#ifdef ROWS_2X4
    for (; i + 1 < r1; i += 2) {
        mvg_real *a = R + ptri((size_t)i), *b = R + ptri((size_t)i + 1);
        int je = i < c1 ? i : c1, je1 = i + 1 < c1 ? i + 1 : c1, j;
        for (j = c0; j + 4 <= je; j += 4) rows_block_2x4(a, b, R, j, c0);
        if ((st = row_finish(R, i, j, je, c0, i < c1, tol)) != MVG_OK) return st;
        if ((st = row_finish(R, i + 1, j, je1, c0, i + 1 < c1, tol)) != MVG_OK) return st;
    }
#endif
    for (; i < r1; i++)
        if ((st = row_finish(R, i, c0, i < c1 ? i : c1, c0, i < c1, tol)) != MVG_OK) return st;
    return MVG_OK;
}

#ifndef MVG_CHOL_PACKED_UNBLOCKED
/* acc (4 x 4, row-major) = sum_k a[k][0..3] (x) b[k][0..3], a and b two
 * kb x 4 slices of the packed panel: 16 independent accumulators, 8 loads
 * per 16 multiply-adds. */
PACKED_INLINE void kernel_4x4(int kb, const mvg_real *restrict a, const mvg_real *restrict b,
                       mvg_real acc[MR * MR])
{
    mvg_real c00 = 0, c01 = 0, c02 = 0, c03 = 0, c10 = 0, c11 = 0, c12 = 0, c13 = 0;
    mvg_real c20 = 0, c21 = 0, c22 = 0, c23 = 0, c30 = 0, c31 = 0, c32 = 0, c33 = 0;
    int k;
    for (k = 0; k < kb; k++, a += MR, b += MR) {
        mvg_real a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
        mvg_real b0 = b[0], b1 = b[1], b2 = b[2], b3 = b[3];
        c00 += a0 * b0; c01 += a0 * b1; c02 += a0 * b2; c03 += a0 * b3;
        c10 += a1 * b0; c11 += a1 * b1; c12 += a1 * b2; c13 += a1 * b3;
        c20 += a2 * b0; c21 += a2 * b1; c22 += a2 * b2; c23 += a2 * b3;
        c30 += a3 * b0; c31 += a3 * b1; c32 += a3 * b2; c33 += a3 * b3;
    }
    acc[0] = c00; acc[1] = c01; acc[2] = c02; acc[3] = c03;
    acc[4] = c10; acc[5] = c11; acc[6] = c12; acc[7] = c13;
    acc[8] = c20; acc[9] = c21; acc[10] = c22; acc[11] = c23;
    acc[12] = c30; acc[13] = c31; acc[14] = c32; acc[15] = c33;
}

/* One panel K..K+kb-1 of the blocked factorization (steps 2 and 3; step 1
 * done): rows K+kb..n-1. */
PACKED_INLINE void panel_update_body(int n, mvg_real *R, int K, int kb, mvg_real *W)
{
    int r0 = K + kb, m = n - r0, ng = (m + MR - 1) / MR, g, h, k, l, q;
    size_t gs = (size_t)kb * MR;                     /* one group's reals */
    /* pack A21^T by groups: W_g[k][q] = a(r0 + MR g + q, K + k), 0 past n */
    for (g = 0; g < ng; g++) {
        mvg_real *Wg = W + (size_t)g * gs;
        for (q = 0; q < MR; q++) {
            int i = r0 + MR * g + q;
            const mvg_real *Ri = i < n ? R + ptri((size_t)i) + K : NULL;
            for (k = 0; k < kb; k++) Wg[(size_t)k * MR + q] = Ri ? Ri[k] : 0;
        }
    }
    /* L21 = A21 L11^-T: forward substitution along k, four rows at once */
    for (g = 0; g < ng; g++) {
        mvg_real *Wg = W + (size_t)g * gs;
        for (k = 0; k < kb; k++) {
            const mvg_real *Lk = R + ptri((size_t)(K + k)) + K;
            mvg_real *wk = Wg + (size_t)k * MR, inv = 1 / Lk[k];
            /* the four rows in registers (wk and wl share W: through
             * memory every l would wait for the last store) */
            mvg_real t0 = wk[0], t1 = wk[1], t2 = wk[2], t3 = wk[3];
            for (l = 0; l < k; l++) {
                const mvg_real *wl = Wg + (size_t)l * MR;
                mvg_real f = Lk[l];
                t0 -= f * wl[0];
                t1 -= f * wl[1];
                t2 -= f * wl[2];
                t3 -= f * wl[3];
            }
            wk[0] = t0 * inv;
            wk[1] = t1 * inv;
            wk[2] = t2 * inv;
            wk[3] = t3 * inv;
        }
        for (q = 0; q < MR; q++) {                   /* back into R */
            int i = r0 + MR * g + q;
            mvg_real *Ri;
            if (i >= n) break;
            Ri = R + ptri((size_t)i) + K;
            for (k = 0; k < kb; k++) Ri[k] = Wg[(size_t)k * MR + q];
        }
    }
    /* A22 -= L21 L21^T, lower triangle, 4 x 4 blocks */
    for (g = 0; g < ng; g++) {
        const mvg_real *Wg = W + (size_t)g * gs;
        for (h = 0; h <= g; h++) {
            mvg_real acc[MR * MR];
            int r, j0 = r0 + MR * h;
            kernel_4x4(kb, Wg, W + (size_t)h * gs, acc);
            for (r = 0; r < MR; r++) {
                int i = r0 + MR * g + r, qe;
                mvg_real *Ri;
                if (i >= n) break;
                Ri = R + ptri((size_t)i) + j0;
                qe = h < g ? MR : r + 1;             /* j <= i on the diagonal */
                for (q = 0; q < qe; q++) Ri[q] -= acc[r * MR + q];
            }
        }
    }
}

static void panel_update(int n, mvg_real *R, int K, int kb, mvg_real *W)
{
    panel_update_body(n, R, K, kb, W);
}

#if defined(PACKED_AVX2) && !defined(MVG_REAL_FLOAT)
/* The AVX2 panel update in double, written with the vector operations
 * (panel_update_body's SLP code spent five lane permutes per k of the 4 x 4
 * kernel and ran its substitution as one dependent chain a group).  Every
 * element gets panel_update_body's operations in its order:
 *  - substitution: t = w_ik; t -= l_kl w_il for l = 0..k-1; w_ik = t * (1 /
 *    l_kk), as four groups' independent chains side by side (one broadcast
 *    of l_kl, four loads);
 *  - trailing update: acc = 0; acc += w_ik w_jk for k = 0..kb-1 (a multiply,
 *    then an add: no FMA), then a_ij -= acc, with rows of a group as
 *    broadcasts (from memory) against 4 x 8 columns of two groups (8
 *    accumulators: 6 loads per 32 multiply-adds where the 4 x 4 kernel made
 *    8 per 16); the lone group and the diagonal block by the 4 x 4 form.
 * Products commute exactly, so the same bits as the plain copy
 * (tests/test_ba_chol.c, test_packed_blocked_bits, checks it against the
 * order written out plainly). */
#include <immintrin.h>
#define PK_AVX2 __attribute__((target("avx2")))

/* acc rows r = 0..3 of columns of groups b0 (and b1 if nb == 2) */
PK_AVX2 static inline __attribute__((always_inline)) void
pk_kernel(int kb, const double *a, const double *b0, const double *b1, int nb, __m256d acc[8])
{
    __m256d c0 = _mm256_setzero_pd(), c1 = c0, c2 = c0, c3 = c0, d0 = c0, d1 = c0, d2 = c0, d3 = c0;
    int k;
    if (nb == 2) {
        for (k = 0; k < kb; k++, a += MR, b0 += MR, b1 += MR) {
            const __m256d x = _mm256_loadu_pd(b0), y = _mm256_loadu_pd(b1);
            __m256d f = _mm256_broadcast_sd(a);
            c0 = _mm256_add_pd(c0, _mm256_mul_pd(f, x));
            d0 = _mm256_add_pd(d0, _mm256_mul_pd(f, y));
            f = _mm256_broadcast_sd(a + 1);
            c1 = _mm256_add_pd(c1, _mm256_mul_pd(f, x));
            d1 = _mm256_add_pd(d1, _mm256_mul_pd(f, y));
            f = _mm256_broadcast_sd(a + 2);
            c2 = _mm256_add_pd(c2, _mm256_mul_pd(f, x));
            d2 = _mm256_add_pd(d2, _mm256_mul_pd(f, y));
            f = _mm256_broadcast_sd(a + 3);
            c3 = _mm256_add_pd(c3, _mm256_mul_pd(f, x));
            d3 = _mm256_add_pd(d3, _mm256_mul_pd(f, y));
        }
    } else {
        for (k = 0; k < kb; k++, a += MR, b0 += MR) {
            const __m256d x = _mm256_loadu_pd(b0);
            c0 = _mm256_add_pd(c0, _mm256_mul_pd(_mm256_broadcast_sd(a), x));
            c1 = _mm256_add_pd(c1, _mm256_mul_pd(_mm256_broadcast_sd(a + 1), x));
            c2 = _mm256_add_pd(c2, _mm256_mul_pd(_mm256_broadcast_sd(a + 2), x));
            c3 = _mm256_add_pd(c3, _mm256_mul_pd(_mm256_broadcast_sd(a + 3), x));
        }
    }
    acc[0] = c0; acc[1] = c1; acc[2] = c2; acc[3] = c3;
    acc[4] = d0; acc[5] = d1; acc[6] = d2; acc[7] = d3;
}

PK_AVX2 static void panel_update_avx2(int n, double *R, int K, int kb, double *W)
{
    int r0 = K + kb, m = n - r0, ng = (m + MR - 1) / MR, g, h, k, l, q, r, u;
    size_t gs = (size_t)kb * MR;
    for (g = 0; g < ng; g++) {                       /* pack, as the body */
        double *Wg = W + (size_t)g * gs;
        for (q = 0; q < MR; q++) {
            int i = r0 + MR * g + q;
            const double *Ri = i < n ? R + ptri((size_t)i) + K : NULL;
            for (k = 0; k < kb; k++) Wg[(size_t)k * MR + q] = Ri ? Ri[k] : 0;
        }
    }
    /* substitution, four groups at a time (then the rest one by one) */
    for (g = 0; g < ng; g += 4) {
        int ne = ng - g < 4 ? ng - g : 4;
        double *W0 = W + (size_t)g * gs;
        for (k = 0; k < kb; k++) {
            const double *Lk = R + ptri((size_t)(K + k)) + K;
            const __m256d inv = _mm256_set1_pd(1 / Lk[k]);
            double *wk = W0 + (size_t)k * MR;
            if (ne == 4) {
                __m256d t0 = _mm256_loadu_pd(wk), t1 = _mm256_loadu_pd(wk + gs);
                __m256d t2 = _mm256_loadu_pd(wk + 2 * gs), t3 = _mm256_loadu_pd(wk + 3 * gs);
                for (l = 0; l < k; l++) {
                    const double *wl = W0 + (size_t)l * MR;
                    const __m256d f = _mm256_broadcast_sd(Lk + l);
                    t0 = _mm256_sub_pd(t0, _mm256_mul_pd(f, _mm256_loadu_pd(wl)));
                    t1 = _mm256_sub_pd(t1, _mm256_mul_pd(f, _mm256_loadu_pd(wl + gs)));
                    t2 = _mm256_sub_pd(t2, _mm256_mul_pd(f, _mm256_loadu_pd(wl + 2 * gs)));
                    t3 = _mm256_sub_pd(t3, _mm256_mul_pd(f, _mm256_loadu_pd(wl + 3 * gs)));
                }
                _mm256_storeu_pd(wk, _mm256_mul_pd(t0, inv));
                _mm256_storeu_pd(wk + gs, _mm256_mul_pd(t1, inv));
                _mm256_storeu_pd(wk + 2 * gs, _mm256_mul_pd(t2, inv));
                _mm256_storeu_pd(wk + 3 * gs, _mm256_mul_pd(t3, inv));
            } else {
                for (u = 0; u < ne; u++) {
                    double *wu = wk + (size_t)u * gs;
                    __m256d t = _mm256_loadu_pd(wu);
                    for (l = 0; l < k; l++)
                        t = _mm256_sub_pd(t, _mm256_mul_pd(_mm256_broadcast_sd(Lk + l),
                                                           _mm256_loadu_pd(W0 + (size_t)u * gs +
                                                                           (size_t)l * MR)));
                    _mm256_storeu_pd(wu, _mm256_mul_pd(t, inv));
                }
            }
        }
    }
    for (g = 0; g < ng; g++) {                       /* back into R */
        const double *Wg = W + (size_t)g * gs;
        for (q = 0; q < MR; q++) {
            int i = r0 + MR * g + q;
            double *Ri;
            if (i >= n) break;
            Ri = R + ptri((size_t)i) + K;
            for (k = 0; k < kb; k++) Ri[k] = Wg[(size_t)k * MR + q];
        }
    }
    /* A22 -= L21 L21^T: off-diagonal blocks two groups at a time, then the
     * diagonal block's lower triangle */
    for (g = 0; g < ng; g++) {
        const double *Wg = W + (size_t)g * gs;
        __m256d acc[8];
        for (h = 0; h < g; h += 2) {
            int nb = h + 1 < g ? 2 : 1, j0 = r0 + MR * h;
            pk_kernel(kb, Wg, W + (size_t)h * gs, W + (size_t)(h + nb - 1) * gs, nb, acc);
            for (r = 0; r < MR; r++) {
                int i = r0 + MR * g + r;
                double *Ri;
                if (i >= n) break;
                Ri = R + ptri((size_t)i) + j0;
                _mm256_storeu_pd(Ri, _mm256_sub_pd(_mm256_loadu_pd(Ri), acc[r]));
                if (nb == 2)
                    _mm256_storeu_pd(Ri + MR, _mm256_sub_pd(_mm256_loadu_pd(Ri + MR), acc[4 + r]));
            }
        }
        pk_kernel(kb, Wg, Wg, Wg, 1, acc);
        for (r = 0; r < MR; r++) {
            int i = r0 + MR * g + r;
            double *Ri, a[MR];
            if (i >= n) break;
            Ri = R + ptri((size_t)i) + r0 + MR * g;
            _mm256_storeu_pd(a, acc[r]);
            for (q = 0; q <= r; q++) Ri[q] -= a[q];
        }
    }
}
#elif defined(PACKED_AVX2)
__attribute__((target("avx2"))) static void panel_update_avx2(int n, mvg_real *R, int K, int kb,
                                                              mvg_real *W)
{
    panel_update_body(n, R, K, kb, W);
}
#endif

#endif

mvg_status mvg_chol_packed_factor_work(int n, mvg_real *R, mvg_real *scale, mvg_real *work)
{
    mvg_real tol, mx = 0;
    int K, i;
    if (n < 0 || (n > 0 && !R) || (mvg_chol_packed_scratch(n) > 0 && !work)) return MVG_EINVAL;
    if (scale) {
        if (!packed_scale(n, R, scale)) return MVG_ENOTPD;
        tol = (mvg_real)n * MVG_EPS;                 /* unit diagonal */
    } else {
        for (i = 0; i < n; i++)
            if (R[ptri((size_t)i) + (size_t)i] > mx) mx = R[ptri((size_t)i) + (size_t)i];
        tol = (mvg_real)n * MVG_EPS * mx;
    }
    if (mvg_chol_packed_scratch(n) == 0) return rows_factor(R, 0, n, 0, n, tol);
#ifndef MVG_CHOL_PACKED_UNBLOCKED
    {
#ifdef PACKED_AVX2
        int avx2 = packed_cpu_avx2();
#endif
        for (K = 0; K < n; K += NB) {
            int kb = n - K < NB ? n - K : NB;
            mvg_status st = rows_factor(R, K, K + kb, K, K + kb, tol);
            if (st != MVG_OK) return st;
            if (K + kb >= n) continue;
#ifdef PACKED_AVX2
            if (avx2) {
                panel_update_avx2(n, R, K, kb, work);
                continue;
            }
#endif
            panel_update(n, R, K, kb, work);
        }
    }
#else
    (void)K;
#endif
    return MVG_OK;
}

mvg_status mvg_chol_packed_factor(int n, mvg_real *R, mvg_real *scale, mvg_arena *ws)
{
    size_t need = mvg_chol_packed_scratch(n), mark;
    mvg_real *W = NULL;
    mvg_status st;
    if (n < 0 || (n > 0 && !R) || (need > 0 && !ws)) return MVG_EINVAL;
    if (need) {
        mark = mvg_arena_mark(ws);
        if (packed_plan(n, ws, &W) != MVG_OK) {
            mvg_arena_reset(ws, mark);
            return MVG_ENOMEM;
        }
        st = mvg_chol_packed_factor_work(n, R, scale, W);
        mvg_arena_reset(ws, mark);
        return st;
    }
    return mvg_chol_packed_factor_work(n, R, scale, NULL);
}

void mvg_chol_packed_solve(int n, const mvg_real *L, const mvg_real *scale, mvg_real *b)
{
    int i, k;
    if (n <= 0 || !L || !b) return;
    for (i = 0; i < n; i++) {                        /* L y = S b */
        const mvg_real *Li = L + ptri((size_t)i);
        mvg_real t = scale ? b[i] * scale[i] : b[i];
        for (k = 0; k < i; k++) t -= Li[k] * b[k];
        b[i] = t / Li[i];
    }
    for (i = n - 1; i >= 0; i--) {                   /* L^T x = y */
        const mvg_real *Li = L + ptri((size_t)i);
        mvg_real bi = b[i] / Li[i];
        b[i] = bi;
        for (k = 0; k < i; k++) b[k] -= Li[k] * bi;
    }
    if (scale)
        for (i = 0; i < n; i++) b[i] *= scale[i];
}

/* tests/tu_linalg.h - residual measures for the eigen/SVD suites (and the
 * linalg benchmark), accumulated in long double (extended precision on
 * x86, so the measurement's own rounding stays below the errors measured),
 * whatever mvg_real is.
 *
 * Include after testutil.h (or after <math.h> and "mvg/core.h"; the
 * helpers in the second part need testutil.h).
 */
#ifndef MVG_TU_LINALG_H
#define MVG_TU_LINALG_H
#include <math.h>
#include <stddef.h>
#include "mvg/core.h"

#define TU_AT(M, ld, i, j) ((long double)(M)[(size_t)(i) * (size_t)(ld) + (size_t)(j)])

/* Frobenius norm of an m x n block. */
static inline double tu_fro(int m, int n, const mvg_real *A, int lda)
{
    long double s = 0;
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) s += TU_AT(A, lda, i, j) * TU_AT(A, lda, i, j);
    return (double)sqrtl(s);
}

/* ||Q^T Q - I||_F for the c columns of the r x c matrix Q. */
static inline double tu_orth_err(int r, int c, const mvg_real *Q, int ldq)
{
    long double e = 0;
    int i, j, k;
    for (i = 0; i < c; i++)
        for (j = 0; j < c; j++) {
            long double d = i == j ? -1.0L : 0.0L;
            for (k = 0; k < r; k++) d += TU_AT(Q, ldq, k, i) * TU_AT(Q, ldq, k, j);
            e += d * d;
        }
    return (double)sqrtl(e);
}

/* ||A - U diag(s) V^T||_F, A m x n, U m x p, V n x p. */
static inline double tu_svd_resid(int m, int n, int p, const mvg_real *A, int lda,
                                  const mvg_real *U, int ldu, const mvg_real *s,
                                  const mvg_real *V, int ldv)
{
    long double e = 0;
    int i, j, k;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            long double d = TU_AT(A, lda, i, j);
            for (k = 0; k < p; k++)
                d -= TU_AT(U, ldu, i, k) * (long double)s[k] * TU_AT(V, ldv, j, k);
            e += d * d;
        }
    return (double)sqrtl(e);
}

/* ||A V - V diag(w)||_F for the n x n symmetric A (full storage). */
static inline double tu_eig_resid(int n, const mvg_real *A, int lda, const mvg_real *w,
                                  const mvg_real *V, int ldv)
{
    long double e = 0;
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            long double d = -TU_AT(V, ldv, i, j) * (long double)w[j];
            for (k = 0; k < n; k++) d += TU_AT(A, lda, i, k) * TU_AT(V, ldv, k, j);
            e += d * d;
        }
    return (double)sqrtl(e);
}

/* ||A x||_2 for A m x n and x n. */
static inline double tu_matvec_norm(int m, int n, const mvg_real *A, int lda, const mvg_real *x)
{
    long double e = 0;
    int i, j;
    for (i = 0; i < m; i++) {
        long double d = 0;
        for (j = 0; j < n; j++) d += TU_AT(A, lda, i, j) * (long double)x[j];
        e += d * d;
    }
    return (double)sqrtl(e);
}

/* Hilbert matrix H_ij = 1 / (i + j + 1), m x n. */
static inline void tu_hilbert(int m, int n, mvg_real *A, int lda)
{
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) A[(size_t)i * lda + j] = (mvg_real)(1.0 / (i + j + 1));
}

/* ---- for the blas/lu/qr/chol/mat3 suites: these use CMocka's asserts
 * and testutil.h, so they exist only when testutil.h came first */
#ifdef MVG_TESTUTIL_H

/* ||op(A) op(B) - C||_F in double, op = transpose when tA / tB is set:
 * op(A) is m x k, op(B) k x n. */
static inline double tu_prod_resid(int m, int n, int k, const mvg_real *A, int lda, int tA,
                                   const mvg_real *B, int ldb, int tB, const mvg_real *C, int ldc)
{
    double s = 0;
    int i, j, p;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double d = 0;
            for (p = 0; p < k; p++)
                d += (tA ? TU_AT(A, lda, p, i) : TU_AT(A, lda, i, p)) *
                     (tB ? TU_AT(B, ldb, j, p) : TU_AT(B, ldb, p, j));
            d -= C ? TU_AT(C, ldc, i, j) : (i == j ? 1.0 : 0.0);
            s += d * d;
        }
    return sqrt(s);
}

/* det of the n x n block A (n <= 16) by Gaussian elimination in double. */
static inline double tu_det(int n, const mvg_real *A, int lda)
{
    double W[16 * 16], d = 1;
    int i, j, k;
    assert_true(n <= 16);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) W[i * n + j] = TU_AT(A, lda, i, j);
    for (k = 0; k < n; k++) {
        int big = k;
        for (i = k + 1; i < n; i++)
            if (fabs(W[i * n + k]) > fabs(W[big * n + k])) big = i;
        if (big != k) {
            for (j = 0; j < n; j++) {
                double x = W[k * n + j];
                W[k * n + j] = W[big * n + j];
                W[big * n + j] = x;
            }
            d = -d;
        }
        d *= W[k * n + k];
        if (W[k * n + k] == 0) return 0;
        for (i = k + 1; i < n; i++) {
            double l = W[i * n + k] / W[k * n + k];
            for (j = k; j < n; j++) W[i * n + j] -= l * W[k * n + j];
        }
    }
    return d;
}

/* Entry (i, j), j <= i, of a lower triangle packed by rows (chol.h). */
static inline size_t tu_pk(int i, int j) { return (size_t)i * (size_t)(i + 1) / 2 + (size_t)j; }

/* A packed Cholesky factor's residual, max |(S^-1 L L^T S^-1 - A)_ij| /
 * sqrt(a_ii a_jj), in double (s NULL: S = I; n x n, packed by rows). */
static inline double tu_packed_chol_resid(int n, const mvg_real *A, const mvg_real *L,
                                          const mvg_real *s)
{
    double worst = 0;
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) {
            double t = 0;
            for (k = 0; k <= j; k++) t += (double)L[tu_pk(i, k)] * (double)L[tu_pk(j, k)];
            if (s) t /= (double)s[i] * (double)s[j];
            t = fabs(t - (double)A[tu_pk(i, j)]) / sqrt((double)A[tu_pk(i, i)] * (double)A[tu_pk(j, j)]);
            if (t > worst) worst = t;
        }
    return worst;
}

/* Random symmetric positive definite: A = M M^T / n + shift I. */
static inline void tu_rand_spd(mvg_rng *r, int n, mvg_real shift, mvg_real *A, int ld)
{
    mvg_real *M = (mvg_real *)malloc(sizeof(mvg_real) * (size_t)(n * n + 1));
    int i, j, p;
    assert_non_null(M);
    tu_rand_mat(r, n, n, M, n > 0 ? n : 1);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double s = 0;
            for (p = 0; p < n; p++) s += (double)M[i * n + p] * (double)M[j * n + p];
            A[(size_t)i * ld + j] = (mvg_real)(s / n) + (i == j ? shift : MVG_R(0.0));
        }
    free(M);
}

/* Fill count entries with a recognisable sentinel. */
static inline void tu_fill(mvg_real *x, size_t count, mvg_real v)
{
    size_t i;
    for (i = 0; i < count; i++) x[i] = v;
}

/* 1 if every entry of x[0..count) equals v (bitwise for NaN-free v). */
static inline int tu_all_equal(const mvg_real *x, size_t count, mvg_real v)
{
    size_t i;
    for (i = 0; i < count; i++)
        if (x[i] != v) return 0;
    return 1;
}

/* Workspace sweep.  fn(ctx, arena) runs the routine under test, writing
 * only into the nout reals at out.  For every capacity 0..need the call
 * must return MVG_OK or MVG_ENOMEM; on MVG_ENOMEM out must be unchanged;
 * the arena must always be given back and its canaries intact; at cap =
 * need the call must succeed; and one byte below the measured usage of
 * a successful call it must fail.  Returns the measured usage. */
typedef mvg_status (*tu_ws_fn)(void *ctx, mvg_arena *a);

static inline size_t tu_ws_sweep(tu_ws_fn fn, void *ctx, size_t need, mvg_real *out,
                                 size_t nout)
{
    mvg_real *save = (mvg_real *)malloc(sizeof(mvg_real) * (nout + 1));
    size_t cap, used;
    tu_arena t;
    mvg_status st;
    assert_non_null(save);
    memcpy(save, out, sizeof(mvg_real) * nout);
    for (cap = 0; cap <= need; cap++) {
        memcpy(out, save, sizeof(mvg_real) * nout);
        tu_arena_open(&t, cap);
        st = fn(ctx, &t.a);
        if (st == MVG_ENOMEM)
            assert_memory_equal(out, save, sizeof(mvg_real) * nout);
        else
            assert_ok(st);
        if (cap == need) assert_ok(st);
        tu_arena_close(&t, 0);
    }
    /* exact usage of a successful call, then one byte short */
    memcpy(out, save, sizeof(mvg_real) * nout);
    tu_arena_open(&t, need);
    assert_ok(fn(ctx, &t.a));
    used = mvg_arena_high_water(&t.a);
    tu_arena_close(&t, 0);
    if (used > 0) {
        memcpy(out, save, sizeof(mvg_real) * nout);
        tu_arena_open(&t, used - 1);
        assert_status(fn(ctx, &t.a), MVG_ENOMEM);
        assert_memory_equal(out, save, sizeof(mvg_real) * nout);
        tu_arena_close(&t, 0);
    }
    memcpy(out, save, sizeof(mvg_real) * nout);
    free(save);
    return used;
}

#endif /* MVG_TESTUTIL_H */

#endif

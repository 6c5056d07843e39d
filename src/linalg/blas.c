/* src/linalg/blas.c - dense products, transpose, copy, norms (row-major). */
#include "mvg/blas.h"
#include "linalg_priv.h"

/* ------------------------------------------------------------ products */

/* Validates the three operands of a product: A is ar x ac, B br x bc, both
 * finite; C (cr x cc) is checked for shape only. */
static mvg_status check3(int ar, int ac, const mvg_real *A, int lda,
                         int br, int bc, const mvg_real *B, int ldb,
                         int cr, int cc, const mvg_real *C, int ldc)
{
    if (mvg_check_mat(cr, cc, C, ldc) != MVG_OK) return MVG_EINVAL;
    if (mvg_check_mat_finite(ar, ac, A, lda) != MVG_OK) return MVG_EINVAL;
    if (mvg_check_mat_finite(br, bc, B, ldb) != MVG_OK) return MVG_EINVAL;
    return MVG_OK;
}

static void zero_block(int m, int n, mvg_real *C, int ldc)
{
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) MVG__AT(C, ldc, i, j) = MVG_R(0.0);
}

mvg_status mvg_mat_mul(int m, int n, int k, const mvg_real *A, int lda,
                       const mvg_real *B, int ldb, mvg_real *C, int ldc)
{
    int i, j, p;
    if (check3(m, k, A, lda, k, n, B, ldb, m, n, C, ldc) != MVG_OK) return MVG_EINVAL;
    zero_block(m, n, C, ldc);
    for (i = 0; i < m; i++) {               /* i-p-j order: rows of B stream */
        mvg_real *c = C + (size_t)i * (size_t)ldc;
        for (p = 0; p < k; p++) {
            mvg_real a = MVG__AT(A, lda, i, p);
            const mvg_real *b = B + (size_t)p * (size_t)ldb;
            for (j = 0; j < n; j++) c[j] += a * b[j];
        }
    }
    return MVG_OK;
}

mvg_status mvg_mat_mul_tn(int m, int n, int k, const mvg_real *A, int lda,
                          const mvg_real *B, int ldb, mvg_real *C, int ldc)
{
    int i, j, p;
    if (check3(k, m, A, lda, k, n, B, ldb, m, n, C, ldc) != MVG_OK) return MVG_EINVAL;
    zero_block(m, n, C, ldc);
    for (p = 0; p < k; p++) {               /* C += a_p^T b_p, row by row */
        const mvg_real *a = A + (size_t)p * (size_t)lda;
        const mvg_real *b = B + (size_t)p * (size_t)ldb;
        for (i = 0; i < m; i++) {
            mvg_real *c = C + (size_t)i * (size_t)ldc;
            mvg_real ai = a[i];
            for (j = 0; j < n; j++) c[j] += ai * b[j];
        }
    }
    return MVG_OK;
}

mvg_status mvg_mat_mul_nt(int m, int n, int k, const mvg_real *A, int lda,
                          const mvg_real *B, int ldb, mvg_real *C, int ldc)
{
    int i, j, p;
    if (check3(m, k, A, lda, n, k, B, ldb, m, n, C, ldc) != MVG_OK) return MVG_EINVAL;
    for (i = 0; i < m; i++) {               /* c_ij = a_i . b_j (rows dot rows) */
        const mvg_real *a = A + (size_t)i * (size_t)lda;
        for (j = 0; j < n; j++) {
            const mvg_real *b = B + (size_t)j * (size_t)ldb;
            mvg_real s = MVG_R(0.0);
            for (p = 0; p < k; p++) s += a[p] * b[p];
            MVG__AT(C, ldc, i, j) = s;
        }
    }
    return MVG_OK;
}

mvg_status mvg_mat_ata(int m, int n, const mvg_real *A, int lda, mvg_real *C, int ldc)
{
    int i, j, p;
    if (mvg_check_mat(n, n, C, ldc) != MVG_OK) return MVG_EINVAL;
    if (mvg_check_mat_finite(m, n, A, lda) != MVG_OK) return MVG_EINVAL;
    zero_block(n, n, C, ldc);
    for (p = 0; p < m; p++) {               /* upper triangle of sum a_p^T a_p */
        const mvg_real *a = A + (size_t)p * (size_t)lda;
        for (i = 0; i < n; i++) {
            mvg_real *c = C + (size_t)i * (size_t)ldc;
            mvg_real ai = a[i];
            for (j = i; j < n; j++) c[j] += ai * a[j];
        }
    }
    for (i = 1; i < n; i++)
        for (j = 0; j < i; j++) MVG__AT(C, ldc, i, j) = MVG__AT(C, ldc, j, i);
    return MVG_OK;
}

mvg_status mvg_mat_vec(int m, int n, const mvg_real *A, int lda,
                       const mvg_real *x, mvg_real *y)
{
    int i, j;
    if (mvg_check_mat_finite(m, n, A, lda) != MVG_OK) return MVG_EINVAL;
    if ((n > 0 && !mvg_all_finite(x, (size_t)n)) || (m > 0 && !y)) return MVG_EINVAL;
    for (i = 0; i < m; i++) {
        const mvg_real *a = A + (size_t)i * (size_t)lda;
        mvg_real s = MVG_R(0.0);
        for (j = 0; j < n; j++) s += a[j] * x[j];
        y[i] = s;
    }
    return MVG_OK;
}

mvg_status mvg_mat_tvec(int m, int n, const mvg_real *A, int lda,
                        const mvg_real *x, mvg_real *y)
{
    int i, j;
    if (mvg_check_mat_finite(m, n, A, lda) != MVG_OK) return MVG_EINVAL;
    if ((m > 0 && !mvg_all_finite(x, (size_t)m)) || (n > 0 && !y)) return MVG_EINVAL;
    for (j = 0; j < n; j++) y[j] = MVG_R(0.0);
    for (i = 0; i < m; i++) {
        const mvg_real *a = A + (size_t)i * (size_t)lda;
        mvg_real xi = x[i];
        for (j = 0; j < n; j++) y[j] += a[j] * xi;
    }
    return MVG_OK;
}

mvg_status mvg_mat_transpose(int m, int n, const mvg_real *A, int lda, mvg_real *B, int ldb)
{
    int i, j;
    if (mvg_check_mat(m, n, A, lda) != MVG_OK || mvg_check_mat(n, m, B, ldb) != MVG_OK)
        return MVG_EINVAL;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) MVG__AT(B, ldb, j, i) = MVG__AT(A, lda, i, j);
    return MVG_OK;
}

mvg_status mvg_mat_copy(int m, int n, const mvg_real *A, int lda, mvg_real *B, int ldb)
{
    int i, j;
    if (mvg_check_mat(m, n, A, lda) != MVG_OK || mvg_check_mat(m, n, B, ldb) != MVG_OK)
        return MVG_EINVAL;
    if (A == B && lda == ldb) return MVG_OK;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) MVG__AT(B, ldb, i, j) = MVG__AT(A, lda, i, j);
    return MVG_OK;
}

mvg_status mvg_mat_identity(int n, mvg_real *A, int lda)
{
    int i;
    if (mvg_check_mat(n, n, A, lda) != MVG_OK) return MVG_EINVAL;
    zero_block(n, n, A, lda);
    for (i = 0; i < n; i++) MVG__AT(A, lda, i, i) = MVG_R(1.0);
    return MVG_OK;
}

/* ------------------------------------------------------------ norms */

static int bad_block(int m, int n, const mvg_real *A, int ld)
{
    return m < 0 || n < 0 || (m > 0 && n > 0 && (!A || ld < 1 || (m > 1 && ld < n)));
}

mvg_real mvg__max_abs(int m, int n, const mvg_real *A, int ld)
{
    mvg_real mx = MVG_R(0.0);
    int i, j, has_nan = 0;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            mvg_real v = MVG_M(fabs)(MVG__AT(A, ld, i, j));
            if (v > mx) mx = v;
            has_nan |= (v != v);
        }
    return has_nan ? MVG_M(nan)("") : mx;
}

mvg_real mvg__norm2_block(int m, int n, const mvg_real *A, int ld)
{
    mvg_real s = MVG_R(0.0), scale;
    int i, j;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            mvg_real v = MVG__AT(A, ld, i, j);
            s += v * v;
        }
    if (s != s) return s;                          /* a NaN entry */
    /* fast path: no overflow, and squares that underflowed are below
     * MVG_EPS relative to the sum */
    if (s <= MVG_REAL_MAX && s >= MVG_REAL_MIN / MVG_EPS) return MVG_M(sqrt)(s);
    scale = mvg__max_abs(m, n, A, ld);
    if (scale == MVG_R(0.0) || scale > MVG_REAL_MAX) return scale;
    s = MVG_R(0.0);
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            mvg_real v = MVG__AT(A, ld, i, j) / scale;
            s += v * v;
        }
    return scale * MVG_M(sqrt)(s);
}

mvg_real mvg_vec_dot(int n, const mvg_real *x, const mvg_real *y)
{
    mvg_real s = MVG_R(0.0);
    int i;
    if (n < 0 || (n > 0 && (!x || !y))) return MVG_M(nan)("");
    for (i = 0; i < n; i++) s += x[i] * y[i];
    return s;
}

mvg_real mvg_vec_norm2(int n, const mvg_real *x)
{
    if (bad_block(1, n, x, n)) return MVG_M(nan)("");
    return mvg__norm2_block(1, n, x, n > 0 ? n : 1);
}

mvg_real mvg_mat_norm_fro(int m, int n, const mvg_real *A, int lda)
{
    if (bad_block(m, n, A, lda)) return MVG_M(nan)("");
    return mvg__norm2_block(m, n, A, lda);
}

mvg_real mvg_mat_norm_max(int m, int n, const mvg_real *A, int lda)
{
    if (bad_block(m, n, A, lda)) return MVG_M(nan)("");
    return mvg__max_abs(m, n, A, lda);
}

/* max over the outer index of sum over the inner index of |a|; rows = 1
 * gives the infinity norm walk, rows = 0 the 1-norm walk. */
static mvg_real norm_sum(int m, int n, const mvg_real *A, int lda, int by_rows)
{
    mvg_real mx = MVG_R(0.0);
    int outer = by_rows ? m : n, inner = by_rows ? n : m, o, q, has_nan = 0;
    if (bad_block(m, n, A, lda)) return MVG_M(nan)("");
    for (o = 0; o < outer; o++) {
        mvg_real s = MVG_R(0.0);
        for (q = 0; q < inner; q++)
            s += MVG_M(fabs)(by_rows ? MVG__AT(A, lda, o, q) : MVG__AT(A, lda, q, o));
        if (s > mx) mx = s;
        has_nan |= (s != s);
    }
    return has_nan ? MVG_M(nan)("") : mx;
}

mvg_real mvg_mat_norm_1(int m, int n, const mvg_real *A, int lda)
{
    return norm_sum(m, n, A, lda, 0);
}

mvg_real mvg_mat_norm_inf(int m, int n, const mvg_real *A, int lda)
{
    return norm_sum(m, n, A, lda, 1);
}

/* src/linalg/chol.c - Cholesky A = L L^T and C = K K^T with K upper
 * triangular (Hartley §8: K from the dual image of the absolute conic). */
#include "mvg/chol.h"
#include "linalg_priv.h"

/* Pivot threshold n * MVG_EPS * max_i c_ii (chol.h). */
static mvg_real pd_tol(int n, const mvg_real *A, int lda)
{
    mvg_real mx = MVG_R(0.0);
    int i;
    for (i = 0; i < n; i++)
        if (MVG__AT(A, lda, i, i) > mx) mx = MVG__AT(A, lda, i, i);
    return (mvg_real)n * MVG_EPS * mx;
}

/* Finite check of the lower (upper = 0) or upper (upper = 1) triangle. */
static int tri_finite(int n, const mvg_real *A, int lda, int upper)
{
    int i, j;
    for (i = 0; i < n; i++)
        for (j = upper ? i : 0; j < (upper ? n : i + 1); j++)
            if (!isfinite(MVG__AT(A, lda, i, j))) return 0;
    return 1;
}

/* Left-looking L L^T of the lower triangle, in place (Golub & Van Loan
 * Alg. 4.2.1).  Returns 0 or MVG_ENOTPD when a pivot <= tol. */
static mvg_status chol_raw(int n, mvg_real *A, int lda, mvg_real tol)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        mvg_real *rj = A + (size_t)j * (size_t)lda, d = rj[j], ljj;
        for (k = 0; k < j; k++) d -= rj[k] * rj[k];
        if (!(d > tol)) return MVG_ENOTPD;
        ljj = MVG_M(sqrt)(d);
        rj[j] = ljj;
        for (i = j + 1; i < n; i++) {
            mvg_real *ri = A + (size_t)i * (size_t)lda, s = ri[j];
            for (k = 0; k < j; k++) s -= ri[k] * rj[k];
            ri[j] = s / ljj;
        }
    }
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) MVG__AT(A, lda, i, j) = MVG_R(0.0);
    return MVG_OK;
}

mvg_status mvg_chol_factor(int n, mvg_real *A, int lda)
{
    if (mvg_check_mat(n, n, A, lda) != MVG_OK || !tri_finite(n, A, lda, 0)) return MVG_EINVAL;
    return chol_raw(n, A, lda, pd_tol(n, A, lda));
}

/* B <- L^-T L^-1 B. */
static void chol_solve_raw(int n, int nrhs, const mvg_real *L, int ldl, mvg_real *B, int ldb)
{
    mvg__tri_solve(n, nrhs, L, ldl, 1, 0, 0, B, ldb);    /* L y = b */
    mvg__tri_solve(n, nrhs, L, ldl, 1, 1, 0, B, ldb);    /* L^T x = y */
}

mvg_status mvg_chol_solve_factored(int n, int nrhs, const mvg_real *L, int ldl,
                                   mvg_real *B, int ldb)
{
    int i;
    if (nrhs < 0 || mvg_check_mat(n, n, L, ldl) != MVG_OK || !tri_finite(n, L, ldl, 0) ||
        mvg_check_mat_finite(n, nrhs, B, ldb) != MVG_OK)
        return MVG_EINVAL;
    for (i = 0; i < n; i++)
        if (!(MVG__AT(L, ldl, i, i) > MVG_R(0.0))) return MVG_EINVAL;
    chol_solve_raw(n, nrhs, L, ldl, B, ldb);
    return MVG_OK;
}

/* The allocation plan of mvg_chol_solve (and of its size query): the
 * n x n factor. */
static mvg_status chol_plan(int n, mvg_arena *ws, mvg_real **L)
{
    *L = mvg_arena_reals(ws, mvg_size_mul((size_t)n, (size_t)n));
    return *L ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_chol_workspace(int n)
{
    mvg_arena m;
    mvg_real *L;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&m);
    return mvg_arena_query(&m, chol_plan(n, &m, &L));
}

mvg_status mvg_chol_solve(int n, int nrhs, const mvg_real *A, int lda,
                          mvg_real *B, int ldb, mvg_arena *ws)
{
    mvg_real *L;
    int i, j, ldl = n > 0 ? n : 1;
    size_t mark;
    mvg_status st;
    if (!ws || nrhs < 0 || mvg_check_mat(n, n, A, lda) != MVG_OK ||
        !tri_finite(n, A, lda, 0) || mvg_check_mat_finite(n, nrhs, B, ldb) != MVG_OK)
        return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    if (chol_plan(n, ws, &L) != MVG_OK) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) MVG__AT(L, ldl, i, j) = MVG__AT(A, lda, i, j);
    st = chol_raw(n, L, ldl, pd_tol(n, A, lda));
    if (st == MVG_OK) chol_solve_raw(n, nrhs, L, ldl, B, ldb);
    mvg_arena_reset(ws, mark);
    return st;
}

/* Hartley §8: C = K K^T, K upper triangular.  With the exchange matrix E,
 * E C E = (E K E)(E K E)^T is an ordinary L L^T, so K is built from the
 * bottom-right corner up: k_jj = sqrt(c_jj - sum_{p>j} k_jp^2),
 * k_ij = (c_ij - sum_{p>j} k_ip k_jp) / k_jj for i < j. */
mvg_status mvg_chol_upper(int n, const mvg_real *C, int ldc, mvg_real *K, int ldk)
{
    mvg_real tol;
    int i, j, p;
    if (mvg_check_mat(n, n, C, ldc) != MVG_OK || mvg_check_mat(n, n, K, ldk) != MVG_OK ||
        !tri_finite(n, C, ldc, 1))
        return MVG_EINVAL;
    tol = pd_tol(n, C, ldc);
    /* No scratch: K is built in place, column n-1 first; columns < j of C
     * are still unread when column j of K is written, so K may be C.  On
     * MVG_ENOTPD K is set to zero (chol.h). */
    for (j = n - 1; j >= 0; j--) {
        mvg_real d = MVG__AT(C, ldc, j, j), kjj;
        for (p = j + 1; p < n; p++) d -= MVG__AT(K, ldk, j, p) * MVG__AT(K, ldk, j, p);
        if (!(d > tol)) {
            for (i = 0; i < n; i++)
                for (p = 0; p < n; p++) MVG__AT(K, ldk, i, p) = MVG_R(0.0);
            return MVG_ENOTPD;
        }
        kjj = MVG_M(sqrt)(d);
        MVG__AT(K, ldk, j, j) = kjj;
        for (i = j - 1; i >= 0; i--) {
            mvg_real s = MVG__AT(C, ldc, i, j);
            for (p = j + 1; p < n; p++) s -= MVG__AT(K, ldk, i, p) * MVG__AT(K, ldk, j, p);
            MVG__AT(K, ldk, i, j) = s / kjj;
        }
    }
    for (i = 1; i < n; i++)
        for (j = 0; j < i; j++) MVG__AT(K, ldk, i, j) = MVG_R(0.0);
    return MVG_OK;
}

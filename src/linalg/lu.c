/* src/linalg/lu.c - LU with partial pivoting (Golub & Van Loan Alg. 3.4.1). */
#include "mvg/lu.h"
#include "linalg_priv.h"

mvg_real mvg__lu_raw(int n, mvg_real *A, int lda, int *piv, int *sign)
{
    mvg_real minp = MVG_REAL_MAX * MVG_R(2.0);     /* +Inf */
    int i, j, k, s = 1;
    for (k = 0; k < n; k++) {
        mvg_real *rk = A + (size_t)k * (size_t)lda, p, big = MVG_R(-1.0);
        int r = k;
        for (i = k; i < n; i++) {                 /* pivot: largest |a_ik| */
            mvg_real v = MVG_M(fabs)(MVG__AT(A, lda, i, k));
            if (v > big) { big = v; r = i; }
        }
        piv[k] = r;
        if (r != k) {
            mvg_real *rr = A + (size_t)r * (size_t)lda;
            for (j = 0; j < n; j++) { mvg_real t = rk[j]; rk[j] = rr[j]; rr[j] = t; }
            s = -s;
        }
        p = rk[k];
        if (big < minp) minp = big;
        if (p == MVG_R(0.0)) continue;            /* column already zero */
        for (i = k + 1; i < n; i++) {
            mvg_real *ri = A + (size_t)i * (size_t)lda;
            mvg_real l = ri[k] / p;
            ri[k] = l;
            for (j = k + 1; j < n; j++) ri[j] -= l * rk[j];
        }
    }
    if (sign) *sign = s;
    return minp;
}

/* Singularity threshold n * MVG_EPS * max|a_ij| of the input (lu.h). */
static mvg_real sing_tol(int n, mvg_real amax)
{
    return (mvg_real)n * MVG_EPS * amax;
}

mvg_status mvg_lu_factor(int n, mvg_real *A, int lda, int *piv, int *sign)
{
    mvg_real amax, minp;
    int s;
    if (mvg_check_mat_finite(n, n, A, lda) != MVG_OK || (n > 0 && !piv)) return MVG_EINVAL;
    amax = mvg__max_abs(n, n, A, lda);
    minp = mvg__lu_raw(n, A, lda, piv, &s);
    if (sign) *sign = s;
    if (n > 0 && minp <= sing_tol(n, amax)) return MVG_ESINGULAR;
    return MVG_OK;
}

/* B <- U^-1 L^-1 P B (all checks done by the caller). */
static void lu_solve_raw(int n, int nrhs, const mvg_real *LU, int lda, const int *piv,
                         mvg_real *B, int ldb)
{
    int j, k;
    for (k = 0; k < n; k++)                       /* row interchanges, in order */
        if (piv[k] != k) {
            mvg_real *a = B + (size_t)k * (size_t)ldb, *b = B + (size_t)piv[k] * (size_t)ldb;
            for (j = 0; j < nrhs; j++) { mvg_real t = a[j]; a[j] = b[j]; b[j] = t; }
        }
    mvg__tri_solve(n, nrhs, LU, lda, 1, 0, 1, B, ldb);   /* L y = P b, unit L */
    mvg__tri_solve(n, nrhs, LU, lda, 0, 0, 0, B, ldb);   /* U x = y */
}

mvg_status mvg_lu_solve_factored(int n, int nrhs, const mvg_real *LU, int lda,
                                 const int *piv, mvg_real *B, int ldb)
{
    int k;
    if (nrhs < 0 || mvg_check_mat_finite(n, n, LU, lda) != MVG_OK ||
        mvg_check_mat_finite(n, nrhs, B, ldb) != MVG_OK || (n > 0 && !piv))
        return MVG_EINVAL;
    for (k = 0; k < n; k++)
        if (piv[k] < k || piv[k] >= n) return MVG_EINVAL;
    for (k = 0; k < n; k++)
        if (MVG__AT(LU, lda, k, k) == MVG_R(0.0)) return MVG_ESINGULAR;
    lu_solve_raw(n, nrhs, LU, lda, piv, B, ldb);
    return MVG_OK;
}

/* The allocation plan of the LU routines (and of mvg_lu_workspace): the
 * n x n factors and the n pivots. */
static mvg_status lu_plan(int n, mvg_arena *ws, mvg_real **LU, int **piv)
{
    *LU = mvg_arena_reals(ws, mvg_size_mul((size_t)n, (size_t)n));
    *piv = mvg_arena_ints(ws, (size_t)n);
    return *LU && *piv ? MVG_OK : MVG_ENOMEM;
}

size_t mvg_lu_workspace(int n)
{
    mvg_arena m;
    mvg_real *LU;
    int *piv;
    if (n < 0) return MVG_WS_INVALID;
    mvg_arena_init_measure(&m);
    return mvg_arena_query(&m, lu_plan(n, &m, &LU, &piv));
}

/* Copies A into arena scratch and factors it.  On MVG_OK *LU and *piv
 * point into the arena (the caller resets it to the mark); *minp and
 * *amax describe the pivots. */
static mvg_status lu_scratch(int n, const mvg_real *A, int lda, mvg_arena *ws,
                             mvg_real **LU, int **piv, int *sign, mvg_real *minp,
                             mvg_real *amax)
{
    int i, j;
    if (lu_plan(n, ws, LU, piv) != MVG_OK) return MVG_ENOMEM;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) (*LU)[(size_t)i * (size_t)n + j] = MVG__AT(A, lda, i, j);
    *amax = mvg__max_abs(n, n, A, lda);
    *minp = mvg__lu_raw(n, *LU, n > 0 ? n : 1, *piv, sign);
    return MVG_OK;
}

mvg_status mvg_lu_solve(int n, int nrhs, const mvg_real *A, int lda,
                        mvg_real *B, int ldb, mvg_arena *ws)
{
    mvg_real *LU, minp, amax;
    int *piv, sign;
    size_t mark;
    mvg_status st;
    if (nrhs < 0 || !ws || mvg_check_mat_finite(n, n, A, lda) != MVG_OK ||
        mvg_check_mat_finite(n, nrhs, B, ldb) != MVG_OK)
        return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    st = lu_scratch(n, A, lda, ws, &LU, &piv, &sign, &minp, &amax);
    if (st == MVG_OK && n > 0 && minp <= sing_tol(n, amax)) st = MVG_ESINGULAR;
    if (st == MVG_OK) lu_solve_raw(n, nrhs, LU, n > 0 ? n : 1, piv, B, ldb);
    mvg_arena_reset(ws, mark);
    return st;
}

mvg_status mvg_lu_inverse(int n, const mvg_real *A, int lda, mvg_real *Ainv,
                          int ldi, mvg_arena *ws)
{
    mvg_real *LU, minp, amax;
    int *piv, sign, i, j;
    size_t mark;
    mvg_status st;
    if (!ws || mvg_check_mat_finite(n, n, A, lda) != MVG_OK ||
        mvg_check_mat(n, n, Ainv, ldi) != MVG_OK)
        return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    st = lu_scratch(n, A, lda, ws, &LU, &piv, &sign, &minp, &amax);
    if (st == MVG_OK && n > 0 && minp <= sing_tol(n, amax)) st = MVG_ESINGULAR;
    if (st == MVG_OK) {                           /* A is in scratch: Ainv may be A */
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                MVG__AT(Ainv, ldi, i, j) = (i == j) ? MVG_R(1.0) : MVG_R(0.0);
        lu_solve_raw(n, n, LU, n > 0 ? n : 1, piv, Ainv, ldi);
    }
    mvg_arena_reset(ws, mark);
    return st;
}

mvg_status mvg_lu_det(int n, const mvg_real *A, int lda, mvg_real *det, mvg_arena *ws)
{
    mvg_real *LU, minp, amax, d;
    int *piv, sign, k, ex;
    size_t mark;
    mvg_status st;
    if (!ws || !det || mvg_check_mat_finite(n, n, A, lda) != MVG_OK) return MVG_EINVAL;
    mark = mvg_arena_mark(ws);
    st = lu_scratch(n, A, lda, ws, &LU, &piv, &sign, &minp, &amax);
    if (st == MVG_OK) {
        /* the product of the pivots with its exponent kept apart (issue 19
         * item 5): d = m 2^e, m in [0.5, 1), so partial products never
         * overflow or underflow; the same rounding as the plain product
         * wherever that stays in range */
        int e = 0, ek, emax;
        d = (mvg_real)sign;
        for (k = 0; k < n && d != 0; k++) {
            d = mvg_frexp(d * mvg_frexp(LU[(size_t)k * (size_t)n + k], &ek), &ex);
            e += ek + ex;
        }
        (void)mvg_frexp(MVG_REAL_MAX, &emax);
        if (d != 0 && e > emax) st = MVG_ENONFINITE;
        else if (d != 0 && e < -3 * emax) d = d < 0 ? -MVG_R(0.0) : MVG_R(0.0);
        else d = mvg_ldexp(d, e);
        if (st == MVG_OK) *det = d;
    }
    mvg_arena_reset(ws, mark);
    return st;
}

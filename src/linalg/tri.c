/* src/linalg/tri.c - triangular solves shared by LU, Cholesky and QR. */
#include "linalg_priv.h"

void mvg__tri_solve(int n, int nrhs, const mvg_real *T, int ldt, int lower, int trans,
                    int unit, mvg_real *B, int ldb)
{
    /* op(T) is lower triangular when exactly one of lower / trans is set;
     * its (i, k) entry is T[k][i] when trans */
    int fwd = (lower != 0) != (trans != 0), step, i, j, k, start;
    step = fwd ? 1 : -1;
    start = fwd ? 0 : n - 1;
    for (i = start; i >= 0 && i < n; i += step) {
        mvg_real *bi = B + (size_t)i * (size_t)ldb;
        int k0 = fwd ? 0 : i + 1, k1 = fwd ? i : n;
        for (k = k0; k < k1; k++) {
            mvg_real t = trans ? MVG__AT(T, ldt, k, i) : MVG__AT(T, ldt, i, k);
            const mvg_real *bk = B + (size_t)k * (size_t)ldb;
            for (j = 0; j < nrhs; j++) bi[j] -= t * bk[j];
        }
        if (!unit) {
            mvg_real d = MVG__AT(T, ldt, i, i);
            for (j = 0; j < nrhs; j++) bi[j] /= d;
        }
    }
}

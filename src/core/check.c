/* src/core/check.c - input validation helpers. */
#include "mvg/core.h"

int mvg_all_finite(const mvg_real *x, size_t n)
{
    size_t i;
    if (n == 0) return 1;
    if (!x) return 0;
    for (i = 0; i < n; i++)
        if (!isfinite(x[i])) return 0;
    return 1;
}

int mvg_mat_finite(int rows, int cols, const mvg_real *a, int ld)
{
    int i, j;
    if (rows <= 0 || cols <= 0) return 1;
    if (!a) return 0;
    for (i = 0; i < rows; i++)
        for (j = 0; j < cols; j++)
            if (!isfinite(a[(size_t)i * (size_t)ld + (size_t)j])) return 0;
    return 1;
}

mvg_status mvg_check_mat(int rows, int cols, const void *a, int ld)
{
    if (rows < 0 || cols < 0) return MVG_EINVAL;
    if (ld < (cols > 1 ? cols : 1)) return MVG_EINVAL;
    if (!a && rows > 0 && cols > 0) return MVG_EINVAL;
    return MVG_OK;
}

mvg_status mvg_check_mat_finite(int rows, int cols, const mvg_real *a, int ld)
{
    mvg_status st = mvg_check_mat(rows, cols, a, ld);
    if (st != MVG_OK) return st;
    return mvg_mat_finite(rows, cols, a, ld) ? MVG_OK : MVG_EINVAL;
}

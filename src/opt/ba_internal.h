/* src/opt/ba_internal.h - private interface between the bundle-adjustment
 * driver (ba.c, ba_schur.c) and the sparse reduced-system back end
 * (ba_cholmod.c, built only with -DMVG_WITH_CHOLMOD).  Not installed. */
#ifndef MVG_BA_INTERNAL_H
#define MVG_BA_INTERNAL_H
#include "mvg/ba.h"

/* Sizes of one solve, all validated by mvg__ba_check. */
typedef struct mvg__ba_dims {
    int C, P, N;             /* cameras, points, observations               */
    int sa, ca, pa;          /* ambient block sizes                         */
    int st, ct, pt;          /* tangent block sizes                         */
    int hs;                  /* 1 if the shared block is in the system      */
    int nb;                  /* blocks of the reduced system: hs + C        */
    int nr;                  /* scalar size of the reduced system           */
    size_t nx, nt;           /* ambient and tangent lengths                 */
    int hg;                  /* 1: the problem gives the by-point grouping  */
    int bc;                  /* MVG_BA_CG: observations of one point held at
                                once (min(N, C), >= 1); a point with more is
                                evaluated again per use                    */
} mvg__ba_dims;

/* Reduced-system block a (0..nb-1): shared (a == 0 when hs) or camera
 * a - hs.  Size and scalar offset. */
static inline int mvg__ba_bsize(const mvg__ba_dims *d, int a)
{
    return (d->hs && a == 0) ? d->st : d->ct;
}
static inline int mvg__ba_boff(const mvg__ba_dims *d, int a)
{
    return (d->hs && a == 0) ? 0 : d->hs * d->st + (a - d->hs) * d->ct;
}

/* Sparse back end (CHOLMOD).  The lower block triangle of the reduced
 * matrix: block (a, b), a >= b, is present when a == b, when b is the
 * shared block, or when cameras a and b see a common point.  Blocks are
 * row-major bsize(a) x bsize(b). */
typedef struct mvg__ba_sparse mvg__ba_sparse;

/* Build the pattern and analyse it (allocates through CHOLMOD / malloc).
 * pt_ptr/pt_obs: observations grouped by point (CSR).  MVG_OK or
 * MVG_ENOMEM (*out NULL). */
mvg_status mvg__ba_sparse_create(mvg__ba_sparse **out, const mvg__ba_dims *d,
                                 const int *pt_ptr, const int *pt_obs,
                                 const mvg_ba_obs *obs);
void mvg__ba_sparse_zero(mvg__ba_sparse *s);
/* Block (a, b), a >= b, or NULL if not in the pattern. */
mvg_real *mvg__ba_sparse_block(mvg__ba_sparse *s, int a, int b);
/* Jacobi-scale, factor and solve: sol = M^-1 rhs (nr).  MVG_OK,
 * MVG_ENOTPD (not positive definite), MVG_ENOMEM. */
mvg_status mvg__ba_sparse_solve(mvg__ba_sparse *s, const mvg_real *rhs, mvg_real *sol);
void mvg__ba_sparse_destroy(mvg__ba_sparse *s);

#endif

/* src/opt/ba_cholmod.c - sparse reduced-system back end of the bundle
 * adjustment: the reduced camera(+shared) matrix of Hartley §4.4 kept in
 * its block-sparse pattern (two cameras are coupled only when they see a
 * common point) and factored by SuiteSparse CHOLMOD, with the symbolic
 * analysis (fill-reducing ordering) done once per solve.
 *
 * Compiled to nothing without -DMVG_WITH_CHOLMOD (make WITH_CHOLMOD=1).
 * This is the one place in the library that allocates: CHOLMOD and the
 * pattern arrays use the C heap; everything is released by
 * mvg__ba_sparse_destroy. */
#include "ba_internal.h"
#ifndef MVG_WITH_CHOLMOD
typedef int mvg__ba_cholmod_unused;  /* ISO C forbids an empty translation unit */
#else
#include <stdlib.h>
#include <string.h>
#include <cholmod.h>

struct mvg__ba_sparse {
    mvg__ba_dims d;
    int *colptr;             /* nb + 1: entries of block column b          */
    int *rowblk;             /* block row a >= b of each entry, ascending  */
    size_t *valoff;          /* offset of each entry's block in vals       */
    mvg_real *vals;          /* the blocks, row-major                      */
    size_t nvals;
    size_t *map;             /* scalar nonzero -> index in vals            */
    double *scale;           /* Jacobi scaling (nr)                         */
    cholmod_common cm;
    int cm_started;
    cholmod_sparse *A;
    cholmod_factor *L;
    cholmod_dense *B, *X, *Y, *E;
};

static int ba_key_cmp(const void *x, const void *y)
{
    uint64_t a = *(const uint64_t *)x, b = *(const uint64_t *)y;
    return a < b ? -1 : a > b;
}

void mvg__ba_sparse_destroy(mvg__ba_sparse *s)
{
    if (!s) return;
    if (s->cm_started) {
        cholmod_free_dense(&s->B, &s->cm);
        cholmod_free_dense(&s->X, &s->cm);
        cholmod_free_dense(&s->Y, &s->cm);
        cholmod_free_dense(&s->E, &s->cm);
        cholmod_free_factor(&s->L, &s->cm);
        cholmod_free_sparse(&s->A, &s->cm);
        cholmod_finish(&s->cm);
    }
    free(s->colptr);
    free(s->rowblk);
    free(s->valoff);
    free(s->vals);
    free(s->map);
    free(s->scale);
    free(s);
}

/* Block pattern: sorted unique keys (b << 32 | a), a >= b. */
static uint64_t *ba_pattern(const mvg__ba_dims *d, const int *pt_ptr,
                            const int *pt_obs, const mvg_ba_obs *obs, size_t *nkeys)
{
    size_t cap = (size_t)d->nb * 2, n = 0, i, u;
    uint64_t *k = NULL;
    int p, a, b;
    for (p = 0; p < d->P; p++) {
        size_t m = (size_t)(pt_ptr[p + 1] - pt_ptr[p]);
        cap += m * (m - (m > 0)) / 2;
    }
    k = (uint64_t *)malloc(sizeof(uint64_t) * (cap ? cap : 1));
    if (!k) return NULL;
    for (a = 0; a < d->nb; a++) {
        k[n++] = ((uint64_t)a << 32) | (uint64_t)a;
        if (d->hs && a > 0) k[n++] = (uint64_t)a;          /* (a, shared) */
    }
    for (p = 0; p < d->P; p++)
        for (a = pt_ptr[p]; a < pt_ptr[p + 1]; a++)
            for (b = pt_ptr[p]; b < a; b++) {
                int ja = d->hs + obs[pt_obs[a]].cam, jb = d->hs + obs[pt_obs[b]].cam;
                int hi = ja > jb ? ja : jb, lo = ja > jb ? jb : ja;
                k[n++] = ((uint64_t)lo << 32) | (uint64_t)hi;
            }
    qsort(k, n, sizeof *k, ba_key_cmp);
    for (i = 0, u = 0; i < n; i++)
        if (u == 0 || k[i] != k[u - 1]) k[u++] = k[i];
    *nkeys = u;
    return k;
}

mvg_status mvg__ba_sparse_create(mvg__ba_sparse **out, const mvg__ba_dims *d,
                                 const int *pt_ptr, const int *pt_obs,
                                 const mvg_ba_obs *obs)
{
    mvg__ba_sparse *s;
    uint64_t *keys;
    size_t nk = 0, e, nnz = 0, z;
    int b, cb, *Ap, *Ai;
    *out = NULL;
    s = (mvg__ba_sparse *)calloc(1, sizeof *s);
    if (!s) return MVG_ENOMEM;
    s->d = *d;
    keys = ba_pattern(d, pt_ptr, pt_obs, obs, &nk);
    if (!keys) { free(s); return MVG_ENOMEM; }
    s->colptr = (int *)calloc((size_t)d->nb + 1, sizeof(int));
    s->rowblk = (int *)malloc(sizeof(int) * (nk ? nk : 1));
    s->valoff = (size_t *)malloc(sizeof(size_t) * (nk ? nk : 1));
    s->scale = (double *)malloc(sizeof(double) * (d->nr ? (size_t)d->nr : 1));
    if (!s->colptr || !s->rowblk || !s->valoff || !s->scale) goto nomem;
    for (e = 0; e < nk; e++) {
        int a = (int)(keys[e] & 0xffffffffu), bb = (int)(keys[e] >> 32);
        size_t ra = (size_t)mvg__ba_bsize(d, a), rb = (size_t)mvg__ba_bsize(d, bb);
        s->rowblk[e] = a;
        s->colptr[bb + 1]++;
        s->valoff[e] = s->nvals;
        s->nvals += ra * rb;
        nnz += a == bb ? ra * (ra + 1) / 2 : ra * rb;
    }
    free(keys);
    keys = NULL;
    for (b = 0; b < d->nb; b++) s->colptr[b + 1] += s->colptr[b];
    s->vals = (mvg_real *)malloc(sizeof(mvg_real) * (s->nvals ? s->nvals : 1));
    s->map = (size_t *)malloc(sizeof(size_t) * (nnz ? nnz : 1));
    if (!s->vals || !s->map) goto nomem;

    cholmod_start(&s->cm);
    s->cm_started = 1;
    s->cm.print = 0;                         /* the library never prints */
    s->A = cholmod_allocate_sparse((size_t)d->nr, (size_t)d->nr, nnz, 1, 1, -1,
                                   CHOLMOD_REAL, &s->cm);
    s->B = cholmod_allocate_dense((size_t)d->nr, 1, (size_t)d->nr, CHOLMOD_REAL, &s->cm);
    if (!s->A || !s->B) goto nomem;
    Ap = (int *)s->A->p;
    Ai = (int *)s->A->i;
    z = 0;
    for (b = 0; b < d->nb; b++) {            /* lower triangle, column by column */
        int bs = mvg__ba_bsize(d, b), bo = mvg__ba_boff(d, b);
        for (cb = 0; cb < bs; cb++) {
            int q;
            Ap[bo + cb] = (int)z;
            for (q = s->colptr[b]; q < s->colptr[b + 1]; q++) {
                int a = s->rowblk[q], as = mvg__ba_bsize(d, a), ao = mvg__ba_boff(d, a), ra;
                for (ra = a == b ? cb : 0; ra < as; ra++) {
                    Ai[z] = ao + ra;
                    s->map[z] = s->valoff[q] + (size_t)ra * bs + cb;
                    z++;
                }
            }
        }
    }
    Ap[d->nr] = (int)z;
    s->L = cholmod_analyze(s->A, &s->cm);
    if (!s->L) goto nomem;
    *out = s;
    return MVG_OK;
nomem:
    free(keys);
    mvg__ba_sparse_destroy(s);
    return MVG_ENOMEM;
}

void mvg__ba_sparse_zero(mvg__ba_sparse *s)
{
    memset(s->vals, 0, sizeof(mvg_real) * s->nvals);
}

mvg_real *mvg__ba_sparse_block(mvg__ba_sparse *s, int a, int b)
{
    int lo = s->colptr[b], hi = s->colptr[b + 1] - 1;
    while (lo <= hi) {                       /* binary search in column b */
        int mid = lo + (hi - lo) / 2;
        if (s->rowblk[mid] == a) return s->vals + s->valoff[mid];
        if (s->rowblk[mid] < a) lo = mid + 1;
        else hi = mid - 1;
    }
    return NULL;
}

mvg_status mvg__ba_sparse_solve(mvg__ba_sparse *s, const mvg_real *rhs, mvg_real *sol)
{
    const mvg__ba_dims *d = &s->d;
    double *Ax = (double *)s->A->x, *Bx = (double *)s->B->x, *Xx;
    const int *Ap = (const int *)s->A->p, *Ai = (const int *)s->A->i;
    int a, col, n = d->nr;
    for (a = 0; a < d->nb; a++) {            /* Jacobi scaling, as the dense path */
        int bs = mvg__ba_bsize(d, a), bo = mvg__ba_boff(d, a), r;
        const mvg_real *D = s->vals + s->valoff[s->colptr[a]];   /* (a, a) first */
        for (r = 0; r < bs; r++) {
            double dii = (double)D[r * bs + r];
            if (!(dii > 0) || dii - dii != 0) return MVG_ENOTPD;
            s->scale[bo + r] = 1 / sqrt(dii);
        }
    }
    for (col = 0; col < n; col++) {
        int z;
        for (z = Ap[col]; z < Ap[col + 1]; z++)
            Ax[z] = (double)s->vals[s->map[z]] * s->scale[Ai[z]] * s->scale[col];
        Bx[col] = (double)rhs[col] * s->scale[col];
    }
    if (!cholmod_factorize(s->A, s->L, &s->cm)) return MVG_ENOMEM;
    if (s->cm.status == CHOLMOD_NOT_POSDEF || s->L->minor < (size_t)n) return MVG_ENOTPD;
    if (s->cm.status < CHOLMOD_OK) return MVG_ENOMEM;
    if (!cholmod_solve2(CHOLMOD_A, s->L, s->B, NULL, &s->X, NULL, &s->Y, &s->E, &s->cm))
        return MVG_ENOMEM;
    Xx = (double *)s->X->x;
    for (col = 0; col < n; col++) {
        double v = Xx[col] * s->scale[col];
        if (v - v != 0) return MVG_ENOTPD;
        sol[col] = (mvg_real)v;
    }
    return MVG_OK;
}
#endif

/* tools/bench_linalg.c - mvg's dense kernels against Debian's reference
 * LAPACK on the same inputs in the same run (make bench).
 *
 * For every case: median wall time per call over BENCH_TRIALS batches,
 * the ratio mvg / LAPACK, and the accuracy of both as residual norms in
 * units of eps (||A V - V W|| / (eps ||A||), ||V^T V - I|| / eps, ...;
 * Frobenius norms, maximum over the inputs of the case).
 *
 * LAPACK is column-major: each LAPACK call gets the column-major copy of
 * the same matrix (transposed once, outside the timing), and because the
 * LAPACK routines overwrite their input, the copy into its work array is
 * timed with it (mvg copies internally too).  mvg_chol_factor and
 * mvg_qr_factor work in place as well, so they are timed with a copy too.
 * Workspace queries (lwork = -1, mvg_*_workspace) are done once, outside.
 *
 * Output: a Markdown table on stdout.  Double precision only.
 */
#define _GNU_SOURCE            /* dladdr: report which LAPACK/BLAS was loaded */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>
#include "mvg/core.h"
#include "mvg/eig.h"
#include "mvg/svd.h"
#ifdef BENCH_HAVE_CHOL
#include "mvg/chol.h"
#endif
#ifdef BENCH_HAVE_QR
#include "mvg/qr.h"
#endif
#include "tu_linalg.h"

#ifdef MVG_REAL_FLOAT
#error "bench_linalg compares against double-precision LAPACK: build with REAL=double"
#endif

/* Fortran LAPACK (gfortran ABI: hidden character lengths at the end) */
void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda,
            double *w, double *work, const int *lwork, int *info, size_t, size_t);
void dgesvd_(const char *jobu, const char *jobvt, const int *m, const int *n, double *a,
             const int *lda, double *s, double *u, const int *ldu, double *vt,
             const int *ldvt, double *work, const int *lwork, int *info, size_t, size_t);
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info, size_t);
void dgeqrf_(const int *m, const int *n, double *a, const int *lda, double *tau,
             double *work, const int *lwork, int *info);
double ddot_(const int *n, const double *x, const int *incx, const double *y, const int *incy);
void dorgqr_(const int *m, const int *n, const int *k, double *a, const int *lda,
             const double *tau, double *work, const int *lwork, int *info);

#define BENCH_TRIALS 61
#define BENCH_INPUTS 8
#define EPS DBL_EPSILON

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) { fprintf(stderr, "bench_linalg: out of memory\n"); exit(1); }
    return p;
}

static void rand_fill(mvg_rng *r, int m, int n, double *A)
{
    size_t i;
    for (i = 0; i < (size_t)m * (size_t)n; i++) A[i] = mvg_rng_range(r, -1, 1);
}

/* row-major r x c -> column-major (i.e. the transpose, row-major c x r) */
static void to_colmajor(int r, int c, const double *A, double *B)
{
    int i, j;
    for (i = 0; i < r; i++)
        for (j = 0; j < c; j++) B[(size_t)j * r + i] = A[(size_t)i * c + j];
}

/* One benchmark case: run(ctx, input index) performs one call. */
typedef void (*run_fn)(void *ctx, int k);

/* Batches of `reps` calls cycling over the inputs, reps chosen so a batch
 * of f takes about 0.3 ms (short, so load spikes hit few batches). */
static long calibrate(run_fn f, void *ctx)
{
    long reps = 1, r;
    for (;;) {
        double t0 = now();
        for (r = 0; r < reps; r++) f(ctx, (int)(r % BENCH_INPUTS));
        if (now() - t0 > 3e-4 || reps > (1L << 24)) return reps;
        reps *= 2;
    }
}

static double batch(run_fn f, void *ctx, long reps)
{
    double t0 = now();
    long r;
    for (r = 0; r < reps; r++) f(ctx, (int)(r % BENCH_INPUTS));
    return (now() - t0) / (double)reps;
}

/* Median seconds per call of f and g, measured in alternating batches so
 * both see the same machine load; *ratio = median of the per-trial ratios
 * f/g. */
static void median_pair(run_fn f, void *cf, run_fn g, void *cg, double *tf, double *tg,
                        double *ratio)
{
    double a[BENCH_TRIALS], b[BENCH_TRIALS], q[BENCH_TRIALS];
    long rf = calibrate(f, cf), rg = calibrate(g, cg);
    int i;
    for (i = 0; i < BENCH_TRIALS; i++) {
        a[i] = batch(f, cf, rf);
        b[i] = batch(g, cg, rg);
        q[i] = a[i] / b[i];
    }
    qsort(a, BENCH_TRIALS, sizeof a[0], cmp_double);
    qsort(b, BENCH_TRIALS, sizeof b[0], cmp_double);
    qsort(q, BENCH_TRIALS, sizeof q[0], cmp_double);
    *tf = a[BENCH_TRIALS / 2];
    *tg = b[BENCH_TRIALS / 2];
    *ratio = q[BENCH_TRIALS / 2];
}

#if !defined(BENCH_HAVE_CHOL) || !defined(BENCH_HAVE_QR)
/* one routine alone (LAPACK, when the mvg peer is not in this tree) */
static double median_time(run_fn f, void *ctx)
{
    double t[BENCH_TRIALS];
    long reps = calibrate(f, ctx);
    int i;
    for (i = 0; i < BENCH_TRIALS; i++) t[i] = batch(f, ctx, reps);
    qsort(t, BENCH_TRIALS, sizeof t[0], cmp_double);
    return t[BENCH_TRIALS / 2];
}
#endif

static void row(const char *what, const char *peer, double tm, double tl, double ratio,
                const char *acc_m, const char *acc_l)
{
    printf("| %-22s | %-7s | %10.2f | %10.2f | %5.2f | %-34s | %-34s |\n", what, peer,
           tm * 1e6, tl * 1e6, ratio, acc_m, acc_l);
    fflush(stdout);
}

/* ------------------------------------------------------------------ eigen */

typedef struct eig_ctx {
    int n;
    double *A[BENCH_INPUTS];    /* row-major symmetric (= its column-major) */
    double *w, *V, *work, *Z;
    int lwork;
    mvg_arena ws;
    void *buf;
} eig_ctx;

static void run_eig_mvg(void *c, int k)
{
    eig_ctx *e = (eig_ctx *)c;
    if (mvg_eig_jacobi(e->n, e->A[k], e->n, e->w, e->V, e->n, NULL, &e->ws) != MVG_OK) {
        fprintf(stderr, "mvg_eig_jacobi failed\n");
        exit(1);
    }
}

static void run_eig_lapack(void *c, int k)
{
    eig_ctx *e = (eig_ctx *)c;
    int info;
    memcpy(e->Z, e->A[k], sizeof(double) * (size_t)e->n * (size_t)e->n);
    dsyev_("V", "U", &e->n, e->Z, &e->n, e->w, e->work, &e->lwork, &info, 1, 1);
    if (info != 0) { fprintf(stderr, "dsyev info %d\n", info); exit(1); }
}

static void bench_eig(int n, mvg_rng *rng)
{
    eig_ctx e;
    double q, tm, tl, ratio, rm = 0, om = 0, rl = 0, ol = 0;
    char am[64], al[64];
    int i, j, k, info, lw = -1;
    size_t nn = (size_t)n * (size_t)n;
    e.n = n;
    for (k = 0; k < BENCH_INPUTS; k++) {
        e.A[k] = (double *)xmalloc(sizeof(double) * nn);
        for (i = 0; i < n; i++)
            for (j = 0; j <= i; j++)
                e.A[k][i * n + j] = e.A[k][j * n + i] = mvg_rng_range(rng, -1, 1);
    }
    e.w = (double *)xmalloc(sizeof(double) * (size_t)n);
    e.V = (double *)xmalloc(sizeof(double) * nn);
    e.Z = (double *)xmalloc(sizeof(double) * nn);
    dsyev_("V", "U", &e.n, e.Z, &e.n, e.w, &q, &lw, &info, 1, 1);
    e.lwork = (int)q;
    e.work = (double *)xmalloc(sizeof(double) * (size_t)e.lwork);
    e.buf = xmalloc(mvg_eig_workspace(n));
    mvg_arena_init(&e.ws, e.buf, mvg_eig_workspace(n));
    for (k = 0; k < BENCH_INPUTS; k++) {
        double nrm = tu_fro(n, n, e.A[k], n), *Zr = (double *)xmalloc(sizeof(double) * nn);
        run_eig_mvg(&e, k);
        rm = fmax(rm, tu_eig_resid(n, e.A[k], n, e.w, e.V, n) / (EPS * nrm));
        om = fmax(om, tu_orth_err(n, n, e.V, n) / EPS);
        run_eig_lapack(&e, k);
        to_colmajor(n, n, e.Z, Zr);     /* column-major Z -> row-major */
        rl = fmax(rl, tu_eig_resid(n, e.A[k], n, e.w, Zr, n) / (EPS * nrm));
        ol = fmax(ol, tu_orth_err(n, n, Zr, n) / EPS);
        free(Zr);
    }
    median_pair(run_eig_mvg, &e, run_eig_lapack, &e, &tm, &tl, &ratio);
    snprintf(am, sizeof am, "AV-VW %.1f, VtV-I %.1f", rm, om);
    snprintf(al, sizeof al, "AV-VW %.1f, VtV-I %.1f", rl, ol);
    {
        char what[64];
        snprintf(what, sizeof what, "eig_jacobi %dx%d", n, n);
        row(what, "dsyev", tm, tl, ratio, am, al);
    }
    for (k = 0; k < BENCH_INPUTS; k++) free(e.A[k]);
    free(e.w); free(e.V); free(e.Z); free(e.work); free(e.buf);
}

/* -------------------------------------------------------------------- SVD */

typedef struct svd_ctx {
    int m, n, p;
    double *A[BENCH_INPUTS], *Ac[BENCH_INPUTS];   /* row-major, column-major */
    double *s, *U, *V, *work, *Z, *Ul, *VTl;
    int lwork;
    mvg_arena ws;
    void *buf;
} svd_ctx;

static void run_svd_mvg(void *c, int k)
{
    svd_ctx *e = (svd_ctx *)c;
    if (mvg_svd(e->m, e->n, e->A[k], e->n, e->s, e->U, e->p, e->V, e->p, 0, &e->ws) != MVG_OK) {
        fprintf(stderr, "mvg_svd failed\n");
        exit(1);
    }
}

static void run_svd_lapack(void *c, int k)
{
    svd_ctx *e = (svd_ctx *)c;
    int info;
    memcpy(e->Z, e->Ac[k], sizeof(double) * (size_t)e->m * (size_t)e->n);
    dgesvd_("S", "S", &e->m, &e->n, e->Z, &e->m, e->s, e->Ul, &e->m, e->VTl, &e->p,
            e->work, &e->lwork, &info, 1, 1);
    if (info != 0) { fprintf(stderr, "dgesvd info %d\n", info); exit(1); }
}

static void bench_svd(int m, int n, mvg_rng *rng)
{
    svd_ctx e;
    double q, tm, tl, ratio, rm = 0, um = 0, vm = 0, rl = 0, ul = 0, vl = 0;
    char am[64], al[64], what[64];
    int k, info, lw = -1, p = m < n ? m : n;
    size_t mn = (size_t)m * (size_t)n;
    e.m = m;
    e.n = n;
    e.p = p;
    for (k = 0; k < BENCH_INPUTS; k++) {
        e.A[k] = (double *)xmalloc(sizeof(double) * mn);
        e.Ac[k] = (double *)xmalloc(sizeof(double) * mn);
        rand_fill(rng, m, n, e.A[k]);
        to_colmajor(m, n, e.A[k], e.Ac[k]);
    }
    e.s = (double *)xmalloc(sizeof(double) * (size_t)p);
    e.U = (double *)xmalloc(sizeof(double) * (size_t)m * (size_t)p);
    e.V = (double *)xmalloc(sizeof(double) * (size_t)n * (size_t)p);
    e.Ul = (double *)xmalloc(sizeof(double) * (size_t)m * (size_t)p);
    e.VTl = (double *)xmalloc(sizeof(double) * (size_t)n * (size_t)p);
    e.Z = (double *)xmalloc(sizeof(double) * mn);
    dgesvd_("S", "S", &e.m, &e.n, e.Z, &e.m, e.s, e.Ul, &e.m, e.VTl, &e.p, &q, &lw, &info, 1, 1);
    e.lwork = (int)q;
    e.work = (double *)xmalloc(sizeof(double) * (size_t)e.lwork);
    e.buf = xmalloc(mvg_svd_workspace(m, n, 0));
    mvg_arena_init(&e.ws, e.buf, mvg_svd_workspace(m, n, 0));
    for (k = 0; k < BENCH_INPUTS; k++) {
        double nrm = tu_fro(m, n, e.A[k], n);
        double *Ur = (double *)xmalloc(sizeof(double) * (size_t)m * (size_t)p);
        double *Vr = (double *)xmalloc(sizeof(double) * (size_t)n * (size_t)p);
        run_svd_mvg(&e, k);
        rm = fmax(rm, tu_svd_resid(m, n, p, e.A[k], n, e.U, p, e.s, e.V, p) / (EPS * nrm));
        um = fmax(um, tu_orth_err(m, p, e.U, p) / EPS);
        vm = fmax(vm, tu_orth_err(n, p, e.V, p) / EPS);
        run_svd_lapack(&e, k);
        /* U: column-major m x p -> row-major; VT: column-major p x n, i.e.
         * row-major V (n x p) as is */
        to_colmajor(p, m, e.Ul, Ur);
        {
            int i, j;
            for (i = 0; i < n; i++)
                for (j = 0; j < p; j++) Vr[(size_t)i * p + j] = e.VTl[(size_t)i * p + j];
        }
        rl = fmax(rl, tu_svd_resid(m, n, p, e.A[k], n, Ur, p, e.s, Vr, p) / (EPS * nrm));
        ul = fmax(ul, tu_orth_err(m, p, Ur, p) / EPS);
        vl = fmax(vl, tu_orth_err(n, p, Vr, p) / EPS);
        free(Ur);
        free(Vr);
    }
    median_pair(run_svd_mvg, &e, run_svd_lapack, &e, &tm, &tl, &ratio);
    snprintf(am, sizeof am, "A-USVt %.1f, U %.1f, V %.1f", rm, um, vm);
    snprintf(al, sizeof al, "A-USVt %.1f, U %.1f, V %.1f", rl, ul, vl);
    snprintf(what, sizeof what, "svd %dx%d (U,V)", m, n);
    row(what, "dgesvd", tm, tl, ratio, am, al);
    for (k = 0; k < BENCH_INPUTS; k++) { free(e.A[k]); free(e.Ac[k]); }
    free(e.s); free(e.U); free(e.V); free(e.Ul); free(e.VTl); free(e.Z); free(e.work);
    free(e.buf);
}

/* ------------------------------------------------------- Cholesky and QR */

typedef struct fac_ctx {
    int n;
    double *A[BENCH_INPUTS], *Ac[BENCH_INPUTS], *Z, *tau, *work;
    int lwork;
} fac_ctx;

static void fac_inputs(fac_ctx *e, int n, int spd, mvg_rng *rng)
{
    int i, j, l, k;
    size_t nn = (size_t)n * (size_t)n;
    e->n = n;
    for (k = 0; k < BENCH_INPUTS; k++) {
        double *B = (double *)xmalloc(sizeof(double) * nn);
        e->A[k] = (double *)xmalloc(sizeof(double) * nn);
        e->Ac[k] = (double *)xmalloc(sizeof(double) * nn);
        rand_fill(rng, n, n, B);
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) {
                double d = 0;
                if (spd) {       /* A = B B^T + n I */
                    for (l = 0; l < n; l++) d += B[i * n + l] * B[j * n + l];
                    d += i == j ? n : 0;
                } else {
                    d = B[i * n + j];
                }
                e->A[k][i * n + j] = d;
            }
        to_colmajor(n, n, e->A[k], e->Ac[k]);
        free(B);
    }
    e->Z = (double *)xmalloc(sizeof(double) * nn);
    e->tau = (double *)xmalloc(sizeof(double) * (size_t)n);
    e->work = NULL;
    e->lwork = 0;
}

static void fac_free(fac_ctx *e)
{
    int k;
    for (k = 0; k < BENCH_INPUTS; k++) { free(e->A[k]); free(e->Ac[k]); }
    free(e->Z); free(e->tau); free(e->work);
}

static void run_chol_lapack(void *c, int k)
{
    fac_ctx *e = (fac_ctx *)c;
    int info;
    /* column-major upper = row-major lower: same memory as mvg's input */
    memcpy(e->Z, e->Ac[k], sizeof(double) * (size_t)e->n * (size_t)e->n);
    dpotrf_("L", &e->n, e->Z, &e->n, &info, 1);
    if (info != 0) { fprintf(stderr, "dpotrf info %d\n", info); exit(1); }
}

static void run_qr_lapack(void *c, int k)
{
    fac_ctx *e = (fac_ctx *)c;
    int info;
    memcpy(e->Z, e->Ac[k], sizeof(double) * (size_t)e->n * (size_t)e->n);
    dgeqrf_(&e->n, &e->n, e->Z, &e->n, e->tau, e->work, &e->lwork, &info);
    if (info != 0) { fprintf(stderr, "dgeqrf info %d\n", info); exit(1); }
}

/* ||A - L L^T|| / (eps ||A||) for the lower-triangular L, row-major */
static double chol_resid(int n, const double *A, const double *L)
{
    double e = 0;
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double d = A[i * n + j];
            for (k = 0; k <= (i < j ? i : j); k++) d -= L[i * n + k] * L[j * n + k];
            e += d * d;
        }
    return sqrt(e) / (EPS * tu_fro(n, n, A, n));
}

/* ||A - Q R|| / (eps ||A||) with R the upper triangle of Rm, row-major */
static double qr_resid(int n, const double *A, const double *Q, const double *Rm)
{
    double e = 0;
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double d = A[i * n + j];
            for (k = 0; k <= j; k++) d -= Q[i * n + k] * Rm[k * n + j];
            e += d * d;
        }
    return sqrt(e) / (EPS * tu_fro(n, n, A, n));
}

#ifdef BENCH_HAVE_CHOL
static void run_chol_mvg(void *c, int k)
{
    fac_ctx *e = (fac_ctx *)c;
    memcpy(e->Z, e->A[k], sizeof(double) * (size_t)e->n * (size_t)e->n);
    if (mvg_chol_factor(e->n, e->Z, e->n) != MVG_OK) {
        fprintf(stderr, "mvg_chol_factor failed\n");
        exit(1);
    }
}
#endif

#ifdef BENCH_HAVE_QR
static void run_qr_mvg(void *c, int k)
{
    fac_ctx *e = (fac_ctx *)c;
    memcpy(e->Z, e->A[k], sizeof(double) * (size_t)e->n * (size_t)e->n);
    if (mvg_qr_factor(e->n, e->n, e->Z, e->n, e->tau) != MVG_OK) {
        fprintf(stderr, "mvg_qr_factor failed\n");
        exit(1);
    }
}
#endif

static void bench_chol(int n, mvg_rng *rng)
{
    fac_ctx e;
    double tl, ratio, rl = 0, tm = 0, rm = 0, *L = (double *)xmalloc(sizeof(double) * (size_t)(n * n));
    char al[64], am[64], what[64];
    int k, i, j;
    fac_inputs(&e, n, 1, rng);
    for (k = 0; k < BENCH_INPUTS; k++) {
        run_chol_lapack(&e, k);
        to_colmajor(n, n, e.Z, L);           /* column-major L -> row-major */
        for (i = 0; i < n; i++)
            for (j = i + 1; j < n; j++) L[i * n + j] = 0;
        rl = fmax(rl, chol_resid(n, e.A[k], L));
#ifdef BENCH_HAVE_CHOL
        run_chol_mvg(&e, k);
        rm = fmax(rm, chol_resid(n, e.A[k], e.Z));
#endif
    }
    snprintf(al, sizeof al, "A-LLt %.1f", rl);
    snprintf(what, sizeof what, "chol_factor %dx%d", n, n);
#ifdef BENCH_HAVE_CHOL
    median_pair(run_chol_mvg, &e, run_chol_lapack, &e, &tm, &tl, &ratio);
    snprintf(am, sizeof am, "A-LLt %.1f", rm);
    row(what, "dpotrf", tm, tl, ratio, am, al);
#else
    tl = median_time(run_chol_lapack, &e);
    (void)tm; (void)rm; (void)am; (void)ratio;
    printf("| %-22s | %-7s | %10s | %10.2f | %5s | %-34s | %-34s |\n", what, "dpotrf",
           "n/a", tl * 1e6, "-", "(mvg_chol_factor not in this tree)", al);
#endif
    free(L);
    fac_free(&e);
}

static void bench_qr(int n, mvg_rng *rng)
{
    fac_ctx e;
    double q, tl, ratio, rl = 0, ol = 0, tm = 0, rm = 0, om = 0;
    double *Qr = (double *)xmalloc(sizeof(double) * (size_t)(n * n));
    double *Rr = (double *)xmalloc(sizeof(double) * (size_t)(n * n));
    char al[64], am[64], what[64];
    int k, info, lw = -1;
    fac_inputs(&e, n, 0, rng);
    dgeqrf_(&n, &n, e.Z, &n, e.tau, &q, &lw, &info);
    e.lwork = (int)q;
    {
        int lq;
        dorgqr_(&n, &n, &n, e.Z, &n, e.tau, &q, &lw, &info);
        lq = (int)q;
        if (lq > e.lwork) e.lwork = lq;
    }
    e.work = (double *)xmalloc(sizeof(double) * (size_t)e.lwork);
    for (k = 0; k < BENCH_INPUTS; k++) {
        run_qr_lapack(&e, k);
        to_colmajor(n, n, e.Z, Rr);          /* R in the upper triangle */
        dorgqr_(&n, &n, &n, e.Z, &n, e.tau, e.work, &e.lwork, &info);
        to_colmajor(n, n, e.Z, Qr);
        rl = fmax(rl, qr_resid(n, e.A[k], Qr, Rr));
        ol = fmax(ol, tu_orth_err(n, n, Qr, n) / EPS);
#ifdef BENCH_HAVE_QR
        {
            size_t wsb = mvg_qr_workspace(n, n);
            void *buf = xmalloc(wsb);
            mvg_arena a;
            mvg_arena_init(&a, buf, wsb);
            if (mvg_qr(n, n, e.A[k], n, Qr, n, Rr, n, &a) != MVG_OK) {
                fprintf(stderr, "mvg_qr failed\n");
                exit(1);
            }
            rm = fmax(rm, qr_resid(n, e.A[k], Qr, Rr));
            om = fmax(om, tu_orth_err(n, n, Qr, n) / EPS);
            free(buf);
        }
#endif
    }
    snprintf(al, sizeof al, "A-QR %.1f, QtQ-I %.1f", rl, ol);
    snprintf(what, sizeof what, "qr_factor %dx%d", n, n);
#ifdef BENCH_HAVE_QR
    median_pair(run_qr_mvg, &e, run_qr_lapack, &e, &tm, &tl, &ratio);
    snprintf(am, sizeof am, "A-QR %.1f, QtQ-I %.1f", rm, om);
    row(what, "dgeqrf", tm, tl, ratio, am, al);
#else
    tl = median_time(run_qr_lapack, &e);
    (void)tm; (void)rm; (void)om; (void)am; (void)ratio;
    printf("| %-22s | %-7s | %10s | %10.2f | %5s | %-34s | %-34s |\n", what, "dgeqrf",
           "n/a", tl * 1e6, "-", "(mvg_qr_factor not in this tree)", al);
#endif
    free(Qr);
    free(Rr);
    fac_free(&e);
}

#ifdef BENCH_HAVE_CHOL_PACKED
/* The bundle adjustment's reduced-system Cholesky (mvg_chol_packed_factor:
 * packed rows, Jacobi-scaled, blocked) against dpotrf on the same matrix
 * in full storage: best of 3 (one call is milliseconds to a second),
 * GFLOP/s at n^3 / 3 flops.  A = diagonally dominant (off-diagonal
 * uniform in [-1, 1), diagonal n + 1), so its setup is O(n^2). */
static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void bench_chol_packed(int n, mvg_rng *rng)
{
    size_t np = (size_t)n * (size_t)(n + 1) / 2, nn = (size_t)n * (size_t)n;
    double *R0 = (double *)xmalloc(sizeof(double) * np), *R = (double *)xmalloc(sizeof(double) * np);
    double *F0 = (double *)xmalloc(sizeof(double) * nn), *F = (double *)xmalloc(sizeof(double) * nn);
    double *s = (double *)xmalloc(sizeof(double) * (size_t)n);
    size_t need = mvg_chol_packed_workspace(n);
    void *buf = xmalloc(need ? need : 1);
    double tm = 1e30, tl = 1e30, flops = (double)n * n * n / 3, err = 0;
    mvg_arena a;
    int i, j, k, r, info;
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) {
            double v = i == j ? n + 1.0 : (double)mvg_rng_range(rng, -1, 1);
            R0[(size_t)i * (i + 1) / 2 + j] = v;
            F0[(size_t)i * n + j] = F0[(size_t)j * n + i] = v;
        }
    for (r = 0; r < 3; r++) {
        double t0;
        memcpy(R, R0, sizeof(double) * np);
        mvg_arena_init(&a, buf, need);
        t0 = now_s();
        if (mvg_chol_packed_factor(n, R, s, &a) != MVG_OK) {
            fprintf(stderr, "mvg_chol_packed_factor failed\n");
            exit(1);
        }
        tm = fmin(tm, now_s() - t0);
        memcpy(F, F0, sizeof(double) * nn);
        t0 = now_s();
        dpotrf_("L", &n, F, &n, &info, 1);
        tl = fmin(tl, now_s() - t0);
        if (info != 0) { fprintf(stderr, "dpotrf info %d\n", info); exit(1); }
    }
    for (i = 0; i < n; i += 1 + n / 37)              /* sampled |S^-1 L L^T S^-1 - A| */
        for (j = 0; j <= i; j += 1 + n / 41) {
            double d = 0;
            for (k = 0; k <= j; k++) d += R[(size_t)i * (i + 1) / 2 + k] * R[(size_t)j * (j + 1) / 2 + k];
            d = d / (s[i] * s[j]) - R0[(size_t)i * (i + 1) / 2 + j];
            err = fmax(err, fabs(d) / (EPS * (n + 1.0)));
        }
    printf("| chol_packed %4dx%-4d   | dpotrf  | %10.0f | %10.0f | %5.2f | %5.2f GFLOP/s, max err %-7.2f    "
           "| %5.2f GFLOP/s                      |\n", n, n, tm * 1e6, tl * 1e6, tm / tl,
           flops / tm * 1e-9, err, flops / tl * 1e-9);
    free(R0); free(R); free(F0); free(F); free(s); free(buf);
}
#endif

/* File the dynamic loader took symbol f from. */
static const char *lib_of(void (*f)(void))
{
    Dl_info info;
    union { void (*f)(void); void *p; } u;
    u.f = f;
    if (dladdr(u.p, &info) && info.dli_fname) return info.dli_fname;
    return "(static or unknown)";
}

int main(void)
{
    mvg_rng rng;
    mvg_rng_seed(&rng, 2026);
    printf("LAPACK: %s\nBLAS:   %s\n\n", lib_of((void (*)(void))dsyev_),
           lib_of((void (*)(void))ddot_));
    printf("| case                   | peer    |   mvg (us) | LAPACK (us)| ratio | mvg accuracy (units of eps)        "
           "| LAPACK accuracy (units of eps)     |\n");
    printf("|------------------------|---------|-----------:|-----------:|------:|------------------------------------"
           "|------------------------------------|\n");
    bench_eig(4, &rng);
    bench_eig(10, &rng);
    bench_eig(100, &rng);
    bench_svd(9, 9, &rng);
    bench_svd(30, 4, &rng);
    bench_svd(3000, 4, &rng);
    bench_chol(10, &rng);
    bench_qr(10, &rng);
#ifdef BENCH_HAVE_CHOL_PACKED
    /* the reduced camera systems of Ladybug-49 (441), ~110 and 400 BAL cameras */
    bench_chol_packed(441, &rng);
    bench_chol_packed(1000, &rng);
    bench_chol_packed(3600, &rng);
#endif
    return 0;
}

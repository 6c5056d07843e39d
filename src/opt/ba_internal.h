/* src/opt/ba_internal.h - private interface of the bundle adjuster, in
 * three parts and a sparse back end.  Not installed.
 *
 *   ba.c          the driver: options, validation, the allocation plan
 *                 (one function for the size query and the solve), the
 *                 Levenberg-Marquardt loop (damping, stopping, report),
 *                 the covariance;
 *   ba_points.c   the per-point passes (Hartley §4.4): cost and Jacobians,
 *                 the gradient, the Schur complement over the point blocks
 *                 (written through the back end's zero / subtract-block
 *                 calls), M* v for CG, the back-substitution;
 *   ba_reduced.c  the reduced camera(+shared) system's back ends behind
 *                 zero, subtract-block and solve: dense packed Cholesky in
 *                 the arena, CHOLMOD (ba_cholmod.c, allocates), and
 *                 preconditioned CG, which asks the point passes for M* v.
 *
 * The context mvg__ba_ctx is the state the three share; each part writes
 * only what its comments give it. */
#ifndef MVG_BA_INTERNAL_H
#define MVG_BA_INTERNAL_H
#include <stddef.h>
#include "mvg/ba.h"

/* Sizes of one solve, all validated by mvg__ba_check. */
typedef struct mvg__ba_dims {
    int C, P, N;             /* cameras, points, observations               */
    int sa, ca, pa;          /* ambient sizes of the shared, camera and
                                point blocks (the parameters' lengths)      */
    int st, ct, pt;          /* tangent sizes of the same blocks (what a
                                step moves; = ambient without plus)         */
    int hs;                  /* 1 if the shared block is in the system      */
    int nb;                  /* blocks of the reduced system: hs + C        */
    int nr;                  /* scalar size of the reduced system           */
    size_t nx, nt;           /* ambient and tangent lengths                 */
    int hg;                  /* 1: the problem gives the by-point grouping  */
    int kr;                  /* 1: the linear camera's chart (cam_held)    */
    int bc;                  /* MVG_BA_CG: observations of one point held at
                                once (min(N, C), >= 1); a point with more is
                                evaluated again per use                    */
} mvg__ba_dims;

/* Builds not for size (native) sum the dense Kronecker pass's off-diagonal
 * camera pairs in one array of their own (w.Kp): a pair's 90 sums in 12
 * consecutive cache lines instead of 9 rows of R some 9 KB apart (100
 * views); builds for size (the microcontrollers, WebAssembly) in the
 * blocks' rows of R: no arena, no field more.  The same sums in the same
 * order either way. */
#if !defined(__OPTIMIZE_SIZE__)
#define MVG__BA_KP 1
#else
#define MVG__BA_KP 0
#endif

/* The arrays mvg_ba_solve takes from the arena (ba.c's plan, ba_plan, is
 * the one list of them).  Every solver runs the same point passes (one
 * point at a time: its observations' rows, its block C*_p and its inverse,
 * used at once), so no per-point or camera-side normal-equation blocks are
 * kept.  MVG_BA_CG without cg_store_jacobian holds one point's
 * observations (bc of them) in e/Js/Jc/Jp, and the factored block-Jacobi
 * preconditioner in R. */
typedef struct mvg__ba_work {
    mvg_real *xc, *xt;       /* current and trial point (nx)               */
    mvg_real *delta;         /* tangent step (nt)                           */
    mvg_real *e;             /* whitened, loss-scaled residuals (2 per held
                                observation)                                */
    mvg_real *Js, *Jc, *Jp;  /* Jacobian blocks per held observation        */
    mvg_real *Ka;            /* cam_held, dense / CHOLMOD: each
                                observation's whitened, loss-scaled A (2 x
                                3, row-major: Jc = A (x) X^T, ba.h), n_obs x
                                6, in place of its Jc (then not held: every
                                pass forms its products from A and the
                                point's X); else NULL                       */
    mvg_real *Kd;            /* with Ka: the diagonal camera blocks' compact
                                sums (mvg__ba_red_sub_pairs), 90 a camera;
                                else NULL                                   */
    mvg_real *Kr;            /* with Ka: the cameras' terms of rhs in the
                                ambient 12 entries of P (12 a camera),
                                summed there by the passes and folded into
                                rhs at their end (src/opt/ba_points.c,
                                ba_kron_amb_add); else NULL                 */
    mvg_real *Ks;            /* with Ka: one off-diagonal block's compact
                                sums, 90, copied out of the block while
                                mvg__ba_red_kron_expand writes it (in the
                                arena, not that function's frame, which is
                                under mvg__ba_schur on every bundle's
                                chain); else NULL                           */
    mvg_real *Kp;            /* with Ka, dense, MVG__BA_KP: the
                                off-diagonal camera pairs' compact sums, 90
                                a pair (rows of 10), pair (a, b), a > b, at
                                90 (a (a - 1) / 2 + b), one after the other,
                                in place of the blocks' own rows (9 rows
                                apart in R; the pass over the points writes
                                90 of them per pair and point); else NULL.
                                (The field is in every build: the layout
                                must not depend on the optimisation level,
                                since objects built for size and for speed
                                meet, e.g. the microcontrollers' -O2 test
                                images on their -Os library.) */
    mvg_real *T;             /* 2 x max(ct, st) scratch                     */
    mvg_real *rhs;           /* reduced right-hand side (nr)                */
    mvg_real *R;             /* dense reduced matrix, lower triangle packed
                                by rows (nr (nr + 1) / 2), or NULL; CG:
                                the diagonal blocks, packed, one after the
                                other                                       */
    mvg_real *scale;         /* Jacobi scaling of R (nr), or NULL           */
    mvg_real *Ws, *Ys;       /* per-point shared coupling (st x pt)        */
    mvg_real *dA;            /* diag of J_a^T J_a (nr)                      */
    mvg_real *Vp;            /* stored Jacobian: each point's C*_p^-1 (pt x
                                pt) from the Schur pass, for M* v and the
                                back-substitution                           */
    mvg_real *cp, *cq;       /* CG: direction; A p / z                      */
    const int *pt_ptr, *pt_obs; /* observations grouped by point (CSR): the
                                problem's, or own_ptr / own_obs            */
    int *own_ptr, *own_obs;  /* the grouping built in the arena (P + 1, N),
                                NULL when the problem gives one             */
    int *slot;               /* stored Jacobian (dense, CHOLMOD): the row of
                                observation k, its place in pt_obs (N), so
                                that a point's rows (e, Js, Jc or Ka, Jp)
                                lie next to each other in the order the
                                passes read them; else NULL (the rows of
                                the one-point buffer)                       */
    int *scam;               /* with slot: the camera of row s (N), read in
                                the passes' order; else NULL                */
    unsigned char *fr;       /* [nt] 1 = tangent coordinate is not fixed    */
    mvg_real *cw;            /* dense: the blocked Cholesky's panel scratch
                                (mvg_chol_packed_scratch(nr), 0 when small) */
} mvg__ba_work;

/* The sparse back end's handle (below). */
typedef struct mvg__ba_sparse mvg__ba_sparse;

/* The state of one solve (or covariance). */
typedef struct mvg__ba_ctx {
    const mvg_ba_problem *pb;
    const mvg_ba_options *o;
    mvg__ba_dims d;
    mvg__ba_work w;
    mvg__ba_sparse *sp;      /* CHOLMOD back end, or NULL                   */
    mvg_ba_report rep;       /* the counters the passes add to (n_jacobians,
                                cg_iterations) and the driver's             */
    int stored;              /* the Jacobian rows of every observation are
                                held (dense, CHOLMOD, CG with
                                cg_store_jacobian)                          */
    int full;                /* the whole reduced matrix is formed (dense,
                                CHOLMOD), not only its diagonal blocks (CG) */
    mvg_real model;          /* decrease of the Gauss-Newton model by the
                                last step, L(0) - L(delta) (backsub)        */
    int wide;                /* the fixed-size block updates take their
                                AVX2 copies (mvg__ba_red_wide: 1), the
                                Kronecker pairs in double their AVX-512
                                copy (2)                                    */
    int kron;                /* d.kr with the whole reduced matrix (dense,
                                CHOLMOD; w.Ka given): the camera pairs'
                                blocks are summed in their Kronecker form
                                (mvg__ba_red_sub_pairs) and expanded by
                                mvg__ba_red_kron_expand                    */
    mvg_real kxx[10];        /* kron: the current point's X X^T, its
                                distinct entries (0,0) (0,1) (0,2) (0,3)
                                (1,1) (1,2) (1,3) (2,2) (2,3) (3,3)        */
} mvg__ba_ctx;

/* ---------------------------------------------------------- small helpers */

static inline int mvg__ba_finite(mvg_real v) { return v - v == 0; }

/* Packed lower triangle of an n x n block. */
static inline size_t mvg__ba_tri(size_t n) { return n * (n + 1) / 2; }

/* Offset of row q of a block whose row 0 is at offset 0: q ldc in a plain
 * row-major block (inc 0); in the packed lower triangle (inc 1) row r is
 * r + 1 long, so a block starting at row r0 has ldc = r0 + 1 and row q
 * starts q ldc + q (q - 1) / 2 further on. */
static inline size_t mvg__ba_row(int q, int ldc, int inc)
{
    return (size_t)q * (size_t)ldc + (size_t)inc * ((size_t)q * (size_t)(q > 0 ? q - 1 : 0) / 2);
}

/* Augmented diagonal (Hartley §4.2): N_ii (1 + lambda), with the floor
 * min_diag for (near-)zero columns; fixed coordinates get 1. */
static inline mvg_real mvg__ba_damp(mvg_real dii, mvg_real lambda, mvg_real min_diag, int free_)
{
    if (!free_) return 1;
    return dii + lambda * (dii > min_diag ? dii : min_diag);
}

/* Euclidean norm of v (n). */
static inline mvg_real mvg__ba_norm(const mvg_real *v, size_t n)
{
    mvg_real s = 0;
    size_t i;
    for (i = 0; i < n; i++) s += v[i] * v[i];
    return MVG_M(sqrt)(s);
}

static inline int mvg__ba_cam_fixed(const mvg__ba_ctx *c, int j)
{
    return c->pb->fixed_cams && c->pb->fixed_cams[j];
}

static inline int mvg__ba_point_fixed(const mvg__ba_ctx *c, int p)
{
    return c->pb->fixed_points && c->pb->fixed_points[p];
}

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

/* ------------------------------------------------ per-point passes
 * (ba_points.c).  Every pass visits the points one by one (the grouping
 * w.pt_ptr / w.pt_obs); the statuses are MVG_OK, MVG_ECALLBACK (project
 * returned nonzero) and MVG_ENONFINITE (a NaN/Inf prediction or Jacobian)
 * unless said otherwise. */

/* Upper factor U of observation k's 2x2 weight w (U^T U = W): u[0] = U00,
 * u[1] = U01, u[2] = U11.  0 if W is not symmetric positive definite. */
int mvg__ba_weight_factor(const mvg_real *w, mvg_real u[3]);

/* Cost (1/2 sum rho) at x; with jac also the whitened, loss-scaled
 * residuals and Jacobian rows of every observation (but the inert ones)
 * into w (row k for observation k), fixed columns zeroed.  w may be NULL
 * without jac. */
mvg_status mvg__ba_eval(const mvg_ba_problem *pb, const mvg_ba_options *o,
                        const mvg__ba_dims *d, const mvg_real *x, int jac,
                        mvg__ba_work *w, mvg_real *cost);

/* At w.xc: dA = diag(J_a^T J_a), *g = max |J^T e| over the free
 * coordinates (rhs is used as scratch). */
mvg_status mvg__ba_grad(mvg__ba_ctx *c, mvg_real *g);

/* The Schur complement for damping lambda (Hartley §4.4): the reduced
 * right-hand side rhs = r_a - B C*^-1 r_b and the reduced matrix M* = A* -
 * B C*^-1 B^T, written through mvg__ba_red_zero / _sub_pairs (the camera
 * blocks) / _sub_rank2 and _sub_abt (the shared block's)
 * (whole lower block triangle when c->full, else only the diagonal
 * blocks), then mvg__ba_red_finish.  *ok = 0 when a point block or a
 * preconditioner block is not positive definite (raise lambda). */
mvg_status mvg__ba_schur(mvg__ba_ctx *c, mvg_real lambda, int *ok);

/* out (nr) = M* v, one pass over the observations (CG).  Also
 * MVG_ENOTPD (a point block that passed mvg__ba_schur no longer does);
 * MVG_EINVAL with w.Ka (the Kronecker rows: never with CG). */
mvg_status mvg__ba_apply(mvg__ba_ctx *c, mvg_real lambda, const mvg_real *v, mvg_real *out);

/* delta = [rhs | C*^-1 (r_b - B^T delta_a) per free point] (rhs holds the
 * reduced solution) and c->model, the decrease of the Gauss-Newton model.
 * Also MVG_ENOTPD as mvg__ba_apply. */
mvg_status mvg__ba_backsub(mvg__ba_ctx *c, mvg_real lambda);

/* ------------------------------------------ reduced-system back ends
 * (ba_reduced.c).  Blocks a, b in 0..nb-1 (mvg__ba_bsize/boff above). */

/* 1 if this processor runs the AVX2 copies of the fixed-size block updates
 * (x86 built with GCC or Clang, AVX2 and its OS state: cpuid, XGETBV), 2
 * if it also runs AVX-512F (and its OS state) for the Kronecker pairs'
 * copy, 0 otherwise and in every other build.  The copies are the same C source:
 * the same operations in the same order on every element, bit-identical
 * results. */
int mvg__ba_red_wide(void);
/* 1 if this build of the library sums the Kronecker pass's pairs in w.Kp
 * (MVG__BA_KP: builds not for size), 0 if in the blocks' rows of R; for
 * code compiled apart from the library (the tests), whose own
 * optimisation level says nothing about the library's. */
int mvg__ba_red_kp(void);
/* Zero M* and rhs, and put lambda D (the damping's part of the augmented
 * diagonal, Hartley §4.2; 1 on fixed coordinates) on M*'s diagonal. */
void mvg__ba_red_zero(mvg__ba_ctx *c, mvg_real lambda);
/* Block (a, b) of M*, a >= b, -= Ja^T T for 2-row Ja (2 x bsize(a)) and T
 * (2 x bsize(b)); only its lower triangle when a == b.  With !c->full only
 * a == b is held (CG's diagonal blocks); the pair must be in the pattern
 * (CHOLMOD: the cameras share a point). */
void mvg__ba_red_sub_rank2(mvg__ba_ctx *c, int a, int b, const mvg_real *Ja,
                           const mvg_real *T);
/* One observation of the current point as mvg__ba_red_sub_pairs reads it:
 * its rows Jc (2 x ct) and Jp (2 x pt) and the reduced-system block of its
 * camera (hs + camera), or -1 when the camera is fixed (its Jc is zero:
 * no block of it is written). */
typedef struct mvg__ba_pobs {
    const mvg_real *Jc, *Jp;
    const mvg_real *Ka;      /* c->kron: its A (w.Ka), else unused          */
    int blk;
} mvg__ba_pobs;
/* The camera-camera terms of one observation oa of a point (Hartley §4.4,
 * A* and - B C*^-1 B^T together): for every observation ob[b], b = 0..n-1,
 * whose block is not after oa's (and, without c->full, is oa's: CG's
 * diagonal blocks), block (oa->blk, ob[b].blk) -= Jc_a^T T with T = M
 * Jc_b (2 x ct), M = Q Jp_b^T - [b == self] I (2 x 2; Q = Jp_a C*_p^-1,
 * 2 x pt, zero for a fixed point; self: the index of oa itself in ob, or
 * -1 when ob does not hold it).  M is summed over the point's pt
 * coordinates in order, T and the update are the arithmetic of
 * mvg__ba_red_sub_rank2, each block's updates in the order of b: the same
 * bits as one mvg__ba_red_sub_rank2 call per pair, on every path (fixed
 * sizes ct 6, 9, 11, their AVX2 copies under c->wide, the loops; c->w.T
 * is the loops' scratch).  oa->blk >= 0.  Nothing is read or written
 * outside the blocks named. */
void mvg__ba_red_sub_pairs(mvg__ba_ctx *c, const mvg__ba_pobs *oa, const mvg_real *Q,
                           const mvg__ba_pobs *ob, int n, int self);
/* With c->kron (the linear camera's chart, ba.h cam_held) every pair is
 * summed in its Kronecker form instead: Jc_a^T M Jc_b = (A_a^T M A_b) (x)
 * (X X^T) with the held rows and columns dropped (A: the pobs' Ka, 2 x 3;
 * X X^T: c->kxx, the point's; Jc is not read), so block (a, b), a > b,
 * holds, until mvg__ba_red_kron_expand, its compact sums S[s][t] -= C[s]
 * kxx[t] (C = A_a^T M A_b, 3 x 3 row-major, s = 0..8, t = 0..9) in its
 * rows s, columns t, and the diagonal block's go to w.Kd (90 a camera,
 * rows of 10): M and C summed in a fixed order, each entry a multiply then
 * a subtract, the same bits on every path, plain or AVX2. */
/* After the Schur pass with c->kron: every block (a, b), a > b, of two
 * free cameras (CHOLMOD: in the pattern) from its compact sums to its
 * 11 x 11 entries, entry (q, r) = S[3 i + i'][t(c, c')] for the ambient
 * entries 4 i + c = q + (q >= held_a) and 4 i' + c' = r + (r >= held_b),
 * 0 in the rows and columns of fixed coordinates (as zero columns of Jc
 * would give); every free camera's diagonal block (lower triangle) gets
 * its sums from w.Kd added to the damping mvg__ba_red_zero put there. */
void mvg__ba_red_kron_expand(mvg__ba_ctx *c);
/* Block (a, a) of M* -= A B^T for A, B bsize(a) x k (lower triangle). */
void mvg__ba_red_sub_abt(mvg__ba_ctx *c, int a, int k, const mvg_real *A, const mvg_real *B);
/* After the last block: CG factors its diagonal blocks (the block-Jacobi
 * preconditioner).  1, or 0 if one is not positive definite. */
int mvg__ba_red_finish(mvg__ba_ctx *c);
/* rhs := M*^-1 rhs (CG: to cg_tol, counting c->rep.cg_iterations).
 * MVG_OK with *ok = 0 when M* is not positive definite (dense, CHOLMOD) or
 * CG found no descent direction at its first iteration; MVG_ENOMEM
 * (CHOLMOD out of memory); CG also the point passes' statuses. */
mvg_status mvg__ba_red_solve(mvg__ba_ctx *c, mvg_real lambda, int *ok);
/* Dense back end only, for one factorization and several right-hand
 * sides (the covariance): factor M* in place (*m: free coordinates;
 * MVG_OK or MVG_ENOTPD), then rhs := M*^-1 rhs as often as needed. */
mvg_status mvg__ba_red_factor(mvg__ba_ctx *c, int *m);
void mvg__ba_red_back(mvg__ba_ctx *c, int m);

/* ------------------------------------------- sparse back end (CHOLMOD,
 * ba_cholmod.c).  The lower block triangle of the reduced
 * matrix: block (a, b), a >= b, is present when a == b, when b is the
 * shared block, or when cameras a and b see a common point.  Blocks are
 * row-major bsize(a) x bsize(b). */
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

/* src/opt/ba_points.c - the bundle adjuster's per-point passes (Hartley
 * §4.4): cost and Jacobian rows of the observations, the gradient, the
 * Schur complement over the point blocks (written through the reduced
 * system's back end, ba_reduced.c), M* v for CG and the back-substitution.
 * The interface is in ba_internal.h. */
#include <string.h>
#include "mvg/ba.h"
#include "ba_internal.h"

/* The fixed-size paths below (stage 6's 6 + 5 and stage 1's 11-parameter
 * camera, 3-parameter points: the generic loops with their sizes constant,
 * the same operations in the same order, so the same bits) are compiled
 * unless the build is for size (-Os: __OPTIMIZE_SIZE__, the
 * microcontroller builds) without MVG_BA_FIXED_KERNELS; that define (make
 * embedded's default, mk/embedded.mk) puts them back at -Os: docs/bench/
 * embedded.md "M7 instructions, session 9" has what they cost in flash
 * and save in instructions. */
#if !defined(__OPTIMIZE_SIZE__) || defined(MVG_BA_FIXED_KERNELS)
#define BA_FIXED 1
/* the fixed-size helpers inlined at -Os too (their sizes constant only
 * where inlined) */
#if defined(__GNUC__) || defined(__clang__)
#define BA_FIXED_INLINE static inline __attribute__((always_inline))
#else
#define BA_FIXED_INLINE static inline
#endif
#endif

/* Upper factor U of a 2x2 weight (U^T U = W): u[0] = U00, u[1] = U01,
 * u[2] = U11.  0 if W is not symmetric positive definite. */
int mvg__ba_weight_factor(const mvg_real *w, mvg_real u[3])
{
    mvg_real a = w[0], b = w[1], c = w[3], r;
    if (!(a > 0) || b != w[2] || !mvg__ba_finite(a) || !mvg__ba_finite(b) || !mvg__ba_finite(c))
        return 0;
    u[0] = MVG_M(sqrt)(a);
    u[1] = b / u[0];
    r = c - u[1] * u[1];
    if (!(r > MVG_EPS * c)) return 0;
    u[2] = MVG_M(sqrt)(r);
    return 1;
}

/* Loss rho(s) and its derivative rho'(s) (s = squared whitened norm). */
static mvg_real ba_loss(const mvg_ba_options *o, mvg_real s, mvg_real *drho)
{
    mvg_real a = o->loss_scale, a2 = a * a;
    switch (o->loss) {
    case MVG_BA_LOSS_HUBER:
        if (s <= a2) { *drho = 1; return s; }
        {
            mvg_real r = MVG_M(sqrt)(s);
            *drho = a / r;
            return 2 * a * r - a2;
        }
    case MVG_BA_LOSS_CAUCHY:
        *drho = 1 / (1 + s / a2);
        return a2 * mvg_log1p(s / a2);
    case MVG_BA_LOSS_NONE:
    default:
        *drho = 1;
        return s;
    }
}

/* 1 if every v[i] is finite: v - v is +0 for a finite v and NaN for
 * NaN or Inf, so the sum of them is 0 exactly when all are finite (no
 * branch per entry: the Jacobian rows of every observation pass here). */
static int ba_all_finite(const mvg_real *v, int n)
{
    mvg_real z0 = 0, z1 = 0;                       /* (two sums: paired by the */
    int i;                                         /* compiler's vectoriser)   */
    for (i = 0; i + 1 < n; i += 2) {
        z0 += v[i] - v[i];
        z1 += v[i + 1] - v[i + 1];
    }
    if (i < n) z0 += v[i] - v[i];
    return z0 + z1 == 0;
}

#if !defined(__OPTIMIZE_SIZE__)
/* ba_all_finite over a (6 or 12) and b (6) at once, for the camera and
 * point blocks of stage 1's (A, 2 x 3) and stage 6's (2 x 6) bundles
 * with 3-parameter points: the same test (v - v is +0 exactly for a
 * finite v), its terms summed as a tree, inlined, instead of two calls
 * of two chains each (3.5% of the 100 x 5000 run's samples were those
 * calls).  Not in builds for size: their eval frame stays as it is. */
static inline __attribute__((always_inline)) int ba_finite_6(const mvg_real *a,
                                                             const mvg_real *b)
{
    mvg_real s0 = (a[0] - a[0]) + (b[0] - b[0]), s1 = (a[1] - a[1]) + (b[1] - b[1]);
    mvg_real s2 = (a[2] - a[2]) + (b[2] - b[2]), s3 = (a[3] - a[3]) + (b[3] - b[3]);
    mvg_real s4 = (a[4] - a[4]) + (b[4] - b[4]), s5 = (a[5] - a[5]) + (b[5] - b[5]);
    return ((s0 + s1) + (s2 + s3)) + (s4 + s5) == 0;
}
#define BA_FINITE_FAST 1
#endif

/* Whiten and loss-scale one 2-row Jacobian block in place:
 * J <- sc * U J, then zero the columns of fixed coordinates. */
static void ba_scale_rows(mvg_real *J, int n, const mvg_real *u, mvg_real sc,
                          const unsigned char *fr)
{
    int c;
#ifdef BA_FIXED
    if (!u && sc == 1) {          /* no weight, no loss: 1 x = x, so only the */
        if (fr)                   /* fixed columns change (the same bits;     */
            for (c = 0; c < n; c++)           /* BA_FIXED, above)              */
                if (!fr[c]) J[c] = J[n + c] = 0;
        return;
    }
#endif
    for (c = 0; c < n; c++) {
        mvg_real j0 = J[c], j1 = J[n + c];
        if (u) { j0 = u[0] * j0 + u[1] * j1; j1 = u[2] * j1; }
        if (fr && !fr[c]) { j0 = 0; j1 = 0; }
        J[c] = sc * j0;
        J[n + c] = sc * j1;
    }
}

/* Observation k at x: its loss term *rho; with Jc (and Jp, Js when st)
 * non-NULL also the whitened, loss-scaled residual e[2] and Jacobian
 * blocks, fixed columns zeroed (fr: the tangent free mask).  MVG_OK,
 * MVG_ECALLBACK, MVG_ENONFINITE. */
/* The linear camera's chart (ba.h, cam_held): A (2 x 3, whitened and
 * loss-scaled) in Jc[0..5] to the 2 x 11 camera block Jc[r][q] = A[r][i]
 * X[c] (ambient entry 4 i + c = q + (q >= held)), the fixed coordinates'
 * columns zero (CG, which keeps the block; the other solvers keep A).  0
 * if the block is not finite. */
static int ba_kron_row(mvg_real *Jc, const mvg_real *X, int held, const unsigned char *fr)
{
    mvg_real A[6];
    int q, r, a;
    for (q = 0; q < 6; q++) A[q] = Jc[q];
    /* the 2 x 12 A (x) X^T, the held column dropped, entry by entry into
     * Jc (no 2 x 12 copy: it was in ba_eval_one's frame, on the stack's
     * deepest chain on M7) */
    for (r = 0; r < 2; r++)
        for (q = 0; q < 11; q++) {
            a = q + (q >= held);
            Jc[11 * r + q] = A[3 * r + a / 4] * X[a % 4];
        }
    for (q = 0; q < 11; q++)
        if (!fr[q]) Jc[q] = Jc[11 + q] = 0;
    return ba_all_finite(Jc, 22);
}

static mvg_status ba_eval_one(const mvg_ba_problem *pb, const mvg_ba_options *o,
                              const mvg__ba_dims *d, const mvg_real *x, int k,
                              const unsigned char *fr, mvg_real *Js, mvg_real *Jc,
                              mvg_real *Jp, mvg_real *e, mvg_real *rho, int keepA)
{
    const mvg_ba_obs *ob = &pb->obs[k];
    const mvg_real *xcam = x + d->sa;
    const mvg_real *xpt = xcam + (size_t)d->C * d->ca;
    mvg_real pred[2], r0, r1, s, drho, u[3], *up = NULL;
    if (pb->project(pb->user, k, ob->cam, ob->point, d->sa ? x : NULL,
                    xcam + (size_t)ob->cam * d->ca, xpt + (size_t)ob->point * d->pa,
                    pred, Jc ? Js : NULL, Jc, Jc ? Jp : NULL))
        return MVG_ECALLBACK;
    if (pb->obs_map) {       /* the measured position through the map (ba.h) */
        const mvg_real *M = pb->obs_map;
        r0 = pred[0] - (M[0] * ob->x[0] + M[1] * ob->x[1] + M[2]);
        r1 = pred[1] - (M[3] * ob->x[0] + M[4] * ob->x[1] + M[5]);
    } else {
        r0 = pred[0] - ob->x[0];
        r1 = pred[1] - ob->x[1];
    }
    if (pb->weights) {
        mvg__ba_weight_factor(pb->weights + 4 * (size_t)k, u);   /* checked */
        up = u;
        r0 = u[0] * r0 + u[1] * r1;
        r1 = u[2] * r1;
    }
    s = r0 * r0 + r1 * r1;
    if (!mvg__ba_finite(s)) return MVG_ENONFINITE;
    *rho = ba_loss(o, s, &drho);
    if (Jc) {
        mvg_real sc = o->loss == MVG_BA_LOSS_NONE ? 1 : MVG_M(sqrt)(drho);
        const unsigned char *fc = fr + d->st + (size_t)ob->cam * d->ct;
#ifdef BA_FINITE_FAST
        int nc = d->kr ? 6 : 2 * d->ct;
        if (d->pt == 3 && (nc == 6 || nc == 12)) {
            if (!ba_finite_6(Jc, Jp) || (nc == 12 && !ba_finite_6(Jc + 6, Jc + 6)) ||
                (Js && !ba_all_finite(Js, 2 * d->st)))
                return MVG_ENONFINITE;
        } else
#endif
        if (!ba_all_finite(Jc, d->kr ? 6 : 2 * d->ct) || !ba_all_finite(Jp, 2 * d->pt) ||
            (Js && !ba_all_finite(Js, 2 * d->st)))
            return MVG_ENONFINITE;
        if (Js) ba_scale_rows(Js, d->st, up, sc, fr);
        if (d->kr) {                      /* Jc = A (x) X^T (ba.h, cam_held) */
            ba_scale_rows(Jc, 3, up, sc, NULL);
            if (!keepA && !ba_kron_row(Jc, xpt + (size_t)ob->point * d->pa,
                                       pb->cam_held[ob->cam], fc))
                return MVG_ENONFINITE;
        } else
            ba_scale_rows(Jc, d->ct, up, sc, fc);
        ba_scale_rows(Jp, d->pt, up, sc, fr + d->nr + (size_t)ob->point * d->pt);
        e[0] = sc * r0;
        e[1] = sc * r1;
    }
    return MVG_OK;
}

/* 1 if observation k can change nothing but the cost: its camera and its
 * point are held fixed as wholes and there is no free shared block, so its
 * Jacobian is zero after fixing.  Its Jacobian is neither evaluated nor
 * stored (its rows are left as they are) and every pass skips it - an
 * incremental reconstruction that holds most of the scene fixed pays for
 * the rest only. */
static int ba_inert(const mvg_ba_problem *pb, const mvg__ba_dims *d, int k)
{
    const mvg_ba_obs *ob = &pb->obs[k];
    return pb->fixed_cams && pb->fixed_cams[ob->cam] && pb->fixed_points &&
           pb->fixed_points[ob->point] && (d->st == 0 || pb->fixed_shared);
}

/* Cost at x; with jac (ctx must have its workspace) also the whitened,
 * loss-scaled residuals and Jacobian blocks of every observation (but the
 * inert ones).
 * MVG_OK, MVG_ECALLBACK, MVG_ENONFINITE. */
mvg_status mvg__ba_eval(const mvg_ba_problem *pb, const mvg_ba_options *o,
                          const mvg__ba_dims *d, const mvg_real *x, int jac,
                          mvg__ba_work *w, mvg_real *cost)
{
    mvg_real sum = 0, comp = 0;   /* Neumaier-compensated sum: float builds
                                     add 10^4..10^6 terms */
    int k;
    for (k = 0; k < d->N; k++) {
        mvg_real rho, t;
        mvg_status st;
        if (jac && !ba_inert(pb, d, k)) {   /* (Ka: A alone, in place of Jc) */
            size_t l = w->slot ? (size_t)w->slot[k] : (size_t)k;   /* its row */
            st = ba_eval_one(pb, o, d, x, k, w->fr,
                             d->st ? w->Js + l * 2 * d->st : NULL,
                             w->Ka ? w->Ka + 6 * l : w->Jc + l * 2 * d->ct,
                             w->Jp + l * 2 * d->pt, w->e + 2 * l, &rho,
                             w->Ka != NULL);
        } else
            st = ba_eval_one(pb, o, d, x, k, NULL, NULL, NULL, NULL, NULL, &rho, 0);
        if (st != MVG_OK) return st;
        t = sum + rho;
        comp += MVG_M(fabs)(sum) >= MVG_M(fabs)(rho) ? (sum - t) + rho : (rho - t) + sum;
        sum = t;
    }
    sum += comp;
    if (!mvg__ba_finite(sum)) return MVG_ENONFINITE;
    *cost = sum / 2;
    return MVG_OK;
}

/* ------------------------------------------------------------ small blocks */

/* C (m x n) += A^T B for 2-row A (2 x m) and B (2 x n). */
static inline void ba_add_t2(int m, int n, const mvg_real *A, const mvg_real *B,
                      mvg_real *Cm, int ldc)
{
    int i, j;
    for (i = 0; i < m; i++) {
        mvg_real a0 = A[i], a1 = A[m + i];
        mvg_real *c = Cm + (size_t)i * ldc;
        for (j = 0; j < n; j++) c[j] += a0 * B[j] + a1 * B[n + j];
    }
}


/* g (n) -= A^T e for 2-row A (2 x n). */
static inline void ba_sub_t2v(int n, const mvg_real *A, const mvg_real *e, mvg_real *g)
{
    int i;
    for (i = 0; i < n; i++) g[i] -= A[i] * e[0] + A[n + i] * e[1];
}

#ifdef BA_FIXED
/* ba_add_t2 (m x 3, ldc 3) and ba_sub_t2v (n 3) for 3-parameter points:
 * the same loops with the point size constant. */
BA_FIXED_INLINE void ba_add_t2_3(int m, const mvg_real *A, const mvg_real *B, mvg_real *Cm)
{
    int i, j;
    for (i = 0; i < m; i++) {
        mvg_real a0 = A[i], a1 = A[m + i];
        mvg_real *c = Cm + (size_t)i * 3;
        for (j = 0; j < 3; j++) c[j] += a0 * B[j] + a1 * B[3 + j];
    }
}

BA_FIXED_INLINE void ba_sub_t2v_3(const mvg_real *A, const mvg_real *e, mvg_real *g)
{
    int i;
    for (i = 0; i < 3; i++) g[i] -= A[i] * e[0] + A[3 + i] * e[1];
}
#endif

/* Inverse of a small symmetric positive definite n x n block (n <=
 * MVG_BA_MAX_POINT_TAN) by Cholesky: the fixed-size point-block inverse of
 * the Schur complement (Hartley §4.4).  0 if not positive definite. */
static int ba_small_inv(int n, const mvg_real *A, mvg_real *Ainv)
{
    mvg_real L[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN];
    mvg_real maxd = 0, thr;
    int i, j, l, c;
    for (i = 0; i < n; i++)
        if (A[i * n + i] > maxd) maxd = A[i * n + i];
    thr = (mvg_real)n * MVG_EPS * maxd;
    for (j = 0; j < n; j++) {
        mvg_real s = A[j * n + j];
        for (l = 0; l < j; l++) s -= L[j * n + l] * L[j * n + l];
        if (!(s > thr) || !mvg__ba_finite(s)) return 0;
        L[j * n + j] = MVG_M(sqrt)(s);
        for (i = j + 1; i < n; i++) {
            mvg_real t = A[i * n + j];
            for (l = 0; l < j; l++) t -= L[i * n + l] * L[j * n + l];
            L[i * n + j] = t / L[j * n + j];
        }
    }
    for (c = 0; c < n; c++) {          /* column c of the inverse */
        mvg_real y[MVG_BA_MAX_POINT_TAN];
        for (i = 0; i < n; i++) {
            mvg_real t = i == c ? 1 : 0;
            for (l = 0; l < i; l++) t -= L[i * n + l] * y[l];
            y[i] = t / L[i * n + i];
        }
        for (i = n - 1; i >= 0; i--) {
            mvg_real t = y[i];
            for (l = i + 1; l < n; l++) t -= L[l * n + i] * y[l];
            y[i] = t / L[i * n + i];
        }
        for (i = 0; i < n; i++) Ainv[i * n + c] = y[i];
    }
    return 1;
}


#ifdef BA_FIXED
/* T = M Jc (2 x 6) for M = [M00 M01; M10 M11] and Jc 2 x 6: the Schur
 * pass's loop for ct 6 (stage 6's Euclidean camera) with its size fixed,
 * element by element the same arithmetic; T and Jc do not overlap
 * (restrict: the compiler vectorises the rows without a run-time
 * check). */
static inline void ba_t6(mvg_real M00, mvg_real M01, mvg_real M10, mvg_real M11,
                         const mvg_real *restrict Jc, mvg_real *restrict T)
{
    int m;
    for (m = 0; m < 6; m++) T[m] = M00 * Jc[m] + M01 * Jc[6 + m];
    for (m = 0; m < 6; m++) T[6 + m] = M10 * Jc[m] + M11 * Jc[6 + m];
}
#endif

/* ------------------------------------------------------------ point passes */

/* Every solver visits the points one by one: the point's observations'
 * rows, its damped block C*_p = V_p + lambda D_p, gradient r_b,p and
 * inverse are formed from them and used at once (Hartley §4.4), so nothing
 * per point is kept between passes.  The dense and CHOLMOD solvers (and CG
 * with cg_store_jacobian) read the rows mvg__ba_eval stored for every
 * observation (row k for observation k) at each new xc; mvg__ba_schur
 * accumulates the reduced matrix M* = A* - B C*^-1 B^T.  Matrix-free CG
 * stores nothing of size n_obs but the grouping by point: every pass
 * evaluates the point's observations at xc (project() with Jacobians,
 * whitened and loss-scaled exactly as mvg__ba_eval does) into the one-point
 * buffer; mvg__ba_schur forms only the diagonal blocks of M* (the
 * preconditioner) and mvg__ba_apply applies M* to a vector.  A point with
 * more than bc observations (only possible when a camera sees it twice)
 * does not fit the buffer: its observations are evaluated again at each
 * use (row 0 of the buffer). */

/* Rows of one observation of the current point. */
typedef struct ba_orow {
    const mvg_real *Js, *Jc, *Jp, *e;
    int cam;
    int cfree;               /* the camera is not fixed as a whole (else its
                                Jc is zero: its sums are skipped)          */
    int inert;               /* ba_inert: no rows; skip it */
    /* c->kron (w.Ka): its A in place of Jc (NULL), the point's ambient X
     * at xc, the camera's held entry and its tangent mask (NULL: no
     * fixed_params, every coordinate free) */
    const mvg_real *Ka, *X;
    const unsigned char *kf;
    int held;
} ba_orow;

/* Observation a (0-based) of point p: from the buffer when the point fits
 * (buffered; fill: evaluate it into its row now), else evaluated now into
 * row 0; with a stored Jacobian, the stored row. */
static inline mvg_status ba_pt_row(mvg__ba_ctx *c, int p, int a, int buffered, int fill, ba_orow *r)
{
    const mvg__ba_dims *d = &c->d;
    mvg__ba_work *w = &c->w;
    int s = w->pt_ptr[p] + a, k = w->pt_obs[s], row;
    mvg_real *Js, *Jc, *Jp, *e, rho;
    if (c->stored) {                 /* in point order (w.slot, w.scam) */
        row = s;
        r->cam = w->scam[s];
    } else {
        row = buffered ? a : 0;
        r->cam = c->pb->obs[k].cam;
    }
    Js = d->st ? w->Js + (size_t)row * 2 * d->st : NULL;
    Jc = w->Jc + (size_t)row * 2 * d->ct;
    Jp = w->Jp + (size_t)row * 2 * d->pt;
    e = w->e + 2 * (size_t)row;
    r->Js = Js;
    r->Jc = Jc;
    r->Jp = Jp;
    r->e = e;
    r->Ka = w->Ka ? w->Ka + 6 * (size_t)row : NULL;   /* (stored: dense, CHOLMOD) */
    if (r->Ka) {
        r->Jc = NULL;
        r->X = w->xc + (size_t)d->C * 12 + (size_t)p * 4;   /* (observation k sees p) */
        r->held = c->pb->cam_held[r->cam];
        r->kf = c->pb->fixed_params ? w->fr + (size_t)r->cam * 11 : NULL;
    }
    r->cfree = !mvg__ba_cam_fixed(c, r->cam);
    r->inert = !r->cfree && ba_inert(c->pb, d, k);
    if (r->inert || c->stored || (buffered && !fill)) return MVG_OK;   /* held */
    return ba_eval_one(c->pb, c->o, d, w->xc, k, w->fr, Js, Jc, Jp, e, &rho, 0);
}

/* Evaluate point p's observations into the buffer if they fit.  *n: how
 * many; *buffered: 1 if held. */
static mvg_status ba_pt_fill(mvg__ba_ctx *c, int p, int *n, int *buffered)
{
    ba_orow r;
    int a;
    mvg_status st;
    *n = c->w.pt_ptr[p + 1] - c->w.pt_ptr[p];
    *buffered = *n <= c->d.bc || c->stored;
    if (!*buffered || c->stored) return MVG_OK;
    for (a = 0; a < *n; a++) {
        st = ba_pt_row(c, p, a, 1, 1, &r);
        if (st != MVG_OK) return st;
    }
    return MVG_OK;
}

/* y (n) += A^T v for 2-row A (2 x n) and v (2). */
static void ba_add_t2v(int n, const mvg_real *A, const mvg_real *v, mvg_real *y)
{
    int i;
    for (i = 0; i < n; i++) y[i] += A[i] * v[0] + A[n + i] * v[1];
}

#ifdef BA_FIXED
/* ba_add_t2v for A, v, y that do not overlap (restrict), called with a
 * constant n (stage 6's camera 6 and shared block 5): the same arithmetic,
 * unrolled and vectorised by the compiler (BA_FIXED, above). */
BA_FIXED_INLINE void ba_add_t2v_r(int n, const mvg_real *restrict A, const mvg_real *restrict v,
                                mvg_real *restrict y)
{
    int i;
    for (i = 0; i < n; i++) y[i] += A[i] * v[0] + A[n + i] * v[1];
}

/* ba_add_t2v_r for n = 11 written out: straight lines, which the
 * compiler's SLP vectoriser pairs (an 11-trip loop stays scalar at -O2);
 * the same arithmetic per entry. */
#define BA_AV(i) y[i] += A[i] * v0 + A[11 + i] * v1
static inline void ba_add_t2v_11(const mvg_real *restrict A, const mvg_real *restrict v,
                                 mvg_real *restrict y)
{
    const mvg_real v0 = v[0], v1 = v[1];
    BA_AV(0); BA_AV(1); BA_AV(2); BA_AV(3); BA_AV(4); BA_AV(5);
    BA_AV(6); BA_AV(7); BA_AV(8); BA_AV(9); BA_AV(10);
}
#undef BA_AV

/* d (11) += the squared column norms of a 2 x 11 block (diag(J^T J)),
 * written out as ba_add_t2v_11. */
#define BA_SQ(i) d[i] += J[i] * J[i] + J[11 + i] * J[11 + i]
static inline void ba_sq_11(const mvg_real *restrict J, mvg_real *restrict d)
{
    BA_SQ(0); BA_SQ(1); BA_SQ(2); BA_SQ(3); BA_SQ(4); BA_SQ(5);
    BA_SQ(6); BA_SQ(7); BA_SQ(8); BA_SQ(9); BA_SQ(10);
}
#undef BA_SQ

/* u (2) = J_a v_a (ba_ja_times below) for ct 6, st 5: the same sums in the
 * same order, the sizes constant. */
static inline void ba_ja_times_65(const ba_orow *r, const mvg_real *v, mvg_real u[2])
{
    const mvg_real *vc = v + 5 + (size_t)r->cam * 6;
    int l;
    u[0] = u[1] = 0;
    if (r->cfree)
        for (l = 0; l < 6; l++) { u[0] += r->Jc[l] * vc[l]; u[1] += r->Jc[6 + l] * vc[l]; }
    for (l = 0; l < 5; l++) { u[0] += r->Js[l] * v[l]; u[1] += r->Js[5 + l] * v[l]; }
}

/* u (2) = J_a v_a (ba_ja_times below) for ct 11, st 0 (stage 1's
 * projective camera): the same sums in the same order, the size
 * constant. */
static inline void ba_ja_times_11(const ba_orow *r, const mvg_real *v, mvg_real u[2])
{
    const mvg_real *vc = v + (size_t)r->cam * 11;
    int l;
    u[0] = u[1] = 0;
    if (r->cfree)
        for (l = 0; l < 11; l++) { u[0] += r->Jc[l] * vc[l]; u[1] += r->Jc[11 + l] * vc[l]; }
}
#endif

/* The linear camera's helpers below: inlined into their two callers each
 * natively (GCC / Clang), calls in builds for size. */
#if (defined(__GNUC__) || defined(__clang__)) && !defined(__OPTIMIZE_SIZE__)
#define BA_KRON_FN static inline __attribute__((always_inline))
#else
#define BA_KRON_FN static
#endif

/* The linear camera (r->Ka): u (2) = Jc v_c = A (V X), V (12: the 3 x 4
 * of the camera's step v_c, 0 at the held entry and the fixed
 * coordinates; ba.h, cam_held; Jc = A (x) X^T without the held column),
 * from ba_kron_steps. */
BA_KRON_FN void ba_kron_times(const ba_orow *r, const mvg_real *restrict V, mvg_real u[2])
{
    const mvg_real *A = r->Ka, *X = r->X;
    mvg_real w0, w1, w2;
    w0 = V[0] * X[0] + V[1] * X[1] + V[2] * X[2] + V[3] * X[3];
    w1 = V[4] * X[0] + V[5] * X[1] + V[6] * X[2] + V[7] * X[3];
    w2 = V[8] * X[0] + V[9] * X[1] + V[10] * X[2] + V[11] * X[3];
    u[0] = A[0] * w0 + A[1] * w1 + A[2] * w2;
    u[1] = A[3] * w0 + A[4] * w1 + A[5] * w2;
}

/* V (12 a camera, w.Kr) of every camera's step in v (the cameras' 11 a
 * camera): once per pass, where ba_kron_times formed it for each
 * observation (the same values: copies and zeros). */
static void ba_kron_steps(const mvg__ba_ctx *c, const mvg_real *v, mvg_real *V)
{
    const unsigned char *kf = c->pb->fixed_params ? c->w.fr : NULL;
    int j, q;
    for (j = 0; j < c->d.C; j++, V += 12, v += 11) {
        int h = c->pb->cam_held[j];
        if (kf)
            for (q = 0; q < 11; q++) V[q + (q >= h)] = kf[11 * (size_t)j + q] ? v[q] : 0;
        else {
            for (q = 0; q < h; q++) V[q] = v[q];
            for (q = h; q < 11; q++) V[q + 1] = v[q];
        }
        V[h] = 0;
    }
}

/* G (12) = g (x) X: G[4 i + c] = g[i] X[c] */
#define BA_KRON_G(G, g0, g1, g2, X)                                             \
    G[0] = g0 * X[0], G[1] = g0 * X[1], G[2] = g0 * X[2], G[3] = g0 * X[3],     \
    G[4] = g1 * X[0], G[5] = g1 * X[1], G[6] = g1 * X[2], G[7] = g1 * X[3],     \
    G[8] = g2 * X[0], G[9] = g2 * X[1], G[10] = g2 * X[2], G[11] = g2 * X[3]

/* The camera terms of a pass's y (rhs, dA) are summed in the ambient 12
 * entries of P (Y, 12 a camera: w.Kr, or w.Kd's first 12 C reals in the
 * gradient pass) and folded into y once at the pass's end
 * (ba_kron_unfold): per observation 12 straight adds in place of the fold
 * of the held entry and the fixed coordinates.  Each free entry gets the
 * same additions in the same order from the same zero: the same bits. */

/* Y (12) += Jc^T su = (A^T su) (x) X on every ambient entry (r->Ka). */
BA_KRON_FN void ba_kron_amb_add(const ba_orow *r, const mvg_real su[2], mvg_real *restrict Y)
{
    const mvg_real *A = r->Ka, *X = r->X;
    const mvg_real g0 = A[0] * su[0] + A[3] * su[1], g1 = A[1] * su[0] + A[4] * su[1];
    const mvg_real g2 = A[2] * su[0] + A[5] * su[1];
    mvg_real G[12];
    int q;
    BA_KRON_G(G, g0, g1, g2, X);
    for (q = 0; q < 12; q++) Y[q] += G[q];
}

/* Y (12) += diag(Jc^T Jc) = (A0^2 + A1^2) (x) X^2 (columnwise), as
 * ba_kron_amb_add. */
static void ba_kron_amb_sq(const ba_orow *r, mvg_real *restrict Y)
{
    const mvg_real *A = r->Ka, *X = r->X;
    const mvg_real g0 = A[0] * A[0] + A[3] * A[3], g1 = A[1] * A[1] + A[4] * A[4];
    const mvg_real g2 = A[2] * A[2] + A[5] * A[5];
    const mvg_real X2[4] = {X[0] * X[0], X[1] * X[1], X[2] * X[2], X[3] * X[3]};
    mvg_real G[12];
    int q;
    BA_KRON_G(G, g0, g1, g2, X2);
    for (q = 0; q < 12; q++) Y[q] += G[q];
}

/* y (11 a camera, zero before the pass) := Y's entries without each
 * camera's held one, on its free coordinates (with fixed_params; the
 * others stay zero, as the fold left them). */
static void ba_kron_unfold(const mvg__ba_ctx *c, const mvg_real *Y, mvg_real *y)
{
    const unsigned char *kf = c->pb->fixed_params ? c->w.fr : NULL;
    int j, q;
    for (j = 0; j < c->d.C; j++, Y += 12, y += 11) {
        int h = c->pb->cam_held[j];
        if (kf) {
            for (q = 0; q < 11; q++)
                if (kf[11 * (size_t)j + q]) y[q] = Y[q + (q >= h)];
            continue;
        }
        for (q = 0; q < h; q++) y[q] = Y[q];
        for (q = h; q < 11; q++) y[q] = Y[q + 1];
    }
}
#undef BA_KRON_G

/* u (2) = J_a v_a for observation r: camera block and shared block
 * (r->Ka: from the steps ba_kron_steps put in w.Kr for v). */
static void ba_ja_times(const mvg__ba_ctx *c, const ba_orow *r, const mvg_real *v, mvg_real u[2])
{
    int st = c->d.st, ct = c->d.ct, l;
    const mvg_real *vc = v + st + (size_t)r->cam * ct;
#ifdef BA_FIXED
    if (ct == 6 && st == 5) {                      /* stage 6 */
        ba_ja_times_65(r, v, u);
        return;
    }
    if (ct == 11 && st == 0) {                     /* stage 1 */
        if (r->Ka) {
            if (r->cfree) ba_kron_times(r, c->w.Kr + (size_t)r->cam * 12, u);
            else u[0] = u[1] = 0;
        } else
            ba_ja_times_11(r, v, u);
        return;
    }
#endif
    if (r->Ka) {                                   /* (ct 11, st 0) */
        if (r->cfree) ba_kron_times(r, c->w.Kr + (size_t)r->cam * 12, u);
        else u[0] = u[1] = 0;
        return;
    }
    u[0] = u[1] = 0;
    if (r->cfree)
        for (l = 0; l < ct; l++) { u[0] += r->Jc[l] * vc[l]; u[1] += r->Jc[ct + l] * vc[l]; }
    for (l = 0; l < st; l++) { u[0] += r->Js[l] * v[l]; u[1] += r->Js[st + l] * v[l]; }
}

/* y (nr) += s J_a^T u for observation r with its Jc (no r->Ka: the
 * matrix-free passes call it directly). */
static void ba_ja_t_add(const mvg__ba_ctx *c, const ba_orow *r, const mvg_real u[2],
                        mvg_real s, mvg_real *y)
{
    int st = c->d.st, ct = c->d.ct;
    mvg_real su[2];
    su[0] = s * u[0];
    su[1] = s * u[1];
#ifdef BA_FIXED
    if (ct == 6 && st == 5) {                      /* stage 6: sizes constant */
        if (r->cfree) ba_add_t2v_r(6, r->Jc, su, y + 5 + (size_t)r->cam * 6);
        ba_add_t2v_r(5, r->Js, su, y);
        return;
    }
    if (ct == 11 && st == 0) {                     /* stage 1 */
        if (r->cfree) ba_add_t2v_11(r->Jc, su, y + (size_t)r->cam * 11);
        return;
    }
#endif
    if (r->cfree) ba_add_t2v(ct, r->Jc, su, y + st + (size_t)r->cam * ct);
    if (st) ba_add_t2v(st, r->Js, su, y);
}

/* ba_ja_t_add, and for r->Ka (ct 11, st 0) into w.Kr in y's place
 * (ba_kron_unfold at the pass's end; y is then rhs). */
static void ba_ja_t_add_k(const mvg__ba_ctx *c, const ba_orow *r, const mvg_real u[2],
                          mvg_real s, mvg_real *y)
{
    mvg_real su[2];
    if (!r->Ka) {
        ba_ja_t_add(c, r, u, s, y);
        return;
    }
    su[0] = s * u[0];
    su[1] = s * u[1];
    if (r->cfree) ba_kron_amb_add(r, su, c->w.Kr + (size_t)r->cam * 12);
}

/* z (n) = A y for A n x n. */
static void ba_matvec(int n, const mvg_real *A, const mvg_real *y, mvg_real *z)
{
    int q, i;
    for (q = 0; q < n; q++) {
        z[q] = 0;
        for (i = 0; i < n; i++) z[q] += A[q * n + i] * y[i];
    }
}

/* Damped inverse point block Vi = C*_p^-1 = (V_p + lambda D_p)^-1 from
 * accumulated V (pt x pt, undamped; its diagonal is damped in place), and
 * z = Vi y.  0 if not positive definite. */
static int ba_pt_inv(const mvg__ba_ctx *c, int p, mvg_real *V, mvg_real lambda, mvg_real *Vi,
                     const mvg_real *y, mvg_real *z)
{
    const unsigned char *f = c->w.fr + c->d.nr + (size_t)p * c->d.pt;
    int pt = c->d.pt, q;
    for (q = 0; q < pt; q++) V[q * pt + q] = mvg__ba_damp(V[q * pt + q], lambda, c->o->min_diag, f[q]);
    if (!ba_small_inv(pt, V, Vi)) return 0;
    ba_matvec(pt, Vi, y, z);
    return 1;
}

/* z = C*_p^-1 y for the damped point block: by the inverse mvg__ba_schur
 * kept (stored Jacobian), else from V (accumulated, undamped) now.  0 if
 * not positive definite. */
static int ba_pt_solve(const mvg__ba_ctx *c, int p, mvg_real *V, mvg_real lambda,
                       const mvg_real *y, mvg_real *z)
{
    mvg_real Vi[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN];
    int pt = c->d.pt;
    if (c->stored) {
        ba_matvec(pt, c->w.Vp + (size_t)p * pt * pt, y, z);
        return 1;
    }
    return ba_pt_inv(c, p, V, lambda, Vi, y, z);
}

/* Gradient pass at xc: dA = diag(J_a^T J_a); *g = max |J^T e| over all
 * (free) coordinates (-J_a^T e is formed in rhs, which mvg__ba_schur forms
 * again: no gradient array is kept). */
mvg_status mvg__ba_grad(mvg__ba_ctx *c, mvg_real *g)
{
    const mvg__ba_dims *d = &c->d;
    mvg__ba_work *w = &c->w;
    int st = d->st, ct = d->ct, pt = d->pt, p, a, n, buf, q;
    mvg_real gm = 0;
    mvg_status s;
    memset(w->rhs, 0, sizeof(mvg_real) * (size_t)d->nr);
    memset(w->dA, 0, sizeof(mvg_real) * (size_t)d->nr);
    if (w->Ka) {                         /* ambient sums: rhs in Kr, dA in Kd */
        memset(w->Kr, 0, sizeof(mvg_real) * 12 * (size_t)d->C);
        memset(w->Kd, 0, sizeof(mvg_real) * 12 * (size_t)d->C);
    }
    for (p = 0; p < d->P; p++) {
        mvg_real gb[MVG_BA_MAX_POINT_TAN] = {0};
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        for (a = 0; a < n; a++) {
            ba_orow r;
            mvg_real *dc;
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_t_add_k(c, &r, r.e, -1, w->rhs);
            dc = w->dA + st + (size_t)r.cam * ct;
#ifdef BA_FIXED
            if (r.cfree && ct == 11 && !r.Ka) ba_sq_11(r.Jc, dc);   /* the loop below, written out */
            else
#endif
            if (r.Ka) {                            /* diag(Jc^T Jc), A (x) X^T */
                if (r.cfree) ba_kron_amb_sq(&r, w->Kd + (size_t)r.cam * 12);
            } else
            if (r.cfree)
                for (q = 0; q < ct; q++) dc[q] += r.Jc[q] * r.Jc[q] + r.Jc[ct + q] * r.Jc[ct + q];
            for (q = 0; q < st; q++) w->dA[q] += r.Js[q] * r.Js[q] + r.Js[st + q] * r.Js[st + q];
            ba_sub_t2v(pt, r.Jp, r.e, gb);
        }
        for (q = 0; q < pt; q++)
            if (MVG_M(fabs)(gb[q]) > gm) gm = MVG_M(fabs)(gb[q]);
    }
    if (w->Ka) {
        ba_kron_unfold(c, w->Kr, w->rhs);
        ba_kron_unfold(c, w->Kd, w->dA);
    }
    for (q = 0; q < d->nr; q++)
        if (MVG_M(fabs)(w->rhs[q]) > gm) gm = MVG_M(fabs)(w->rhs[q]);
    *g = gm;
    return MVG_OK;
}

/* The Schur pass (mvg__ba_schur below) in its pieces, one point at a
 * time. */

/* Point p's sums over its n observations' rows: V += Jp^T Jp (pt x pt,
 * undamped), gb = r_b,p -= Jp^T e, w.Ws += Js^T Jp (st x pt; zeroed
 * here) and rhs -= J_a^T e (r_a). */
static mvg_status ba_schur_sums(mvg__ba_ctx *c, int p, int n, int buf, mvg_real *V, mvg_real *gb)
{
    const mvg__ba_dims *d = &c->d;
    mvg__ba_work *w = &c->w;
    int st = d->st, pt = d->pt, a;
    mvg_status s;
    if (st) memset(w->Ws, 0, sizeof(mvg_real) * (size_t)st * pt);
    for (a = 0; a < n; a++) {
        ba_orow r;
        if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
        if (r.inert) continue;
        ba_ja_t_add_k(c, &r, r.e, -1, w->rhs);
#ifdef BA_FIXED
        if (st && pt == 3) ba_add_t2_3(st, r.Js, r.Jp, w->Ws);       /* (unrolled) */
        else
#endif
        if (st) ba_add_t2(st, pt, r.Js, r.Jp, w->Ws, pt);
#ifdef BA_FIXED
        if (pt == 3) {                             /* constant sizes: unrolled */
            ba_add_t2_3(3, r.Jp, r.Jp, V);
            ba_sub_t2v_3(r.Jp, r.e, gb);
        } else
#endif
        {
            ba_add_t2(pt, pt, r.Jp, r.Jp, V, pt);
            ba_sub_t2v(pt, r.Jp, r.e, gb);
        }
    }
    return MVG_OK;
}

/* Q = Jp C*^-1 (2 x pt) for Jp 2 x pt and Vi = C*^-1 (pt x pt): each entry
 * summed over l in order from 0. */
static void ba_schur_q(int pt, const mvg_real *Jp, const mvg_real *Vi, mvg_real *Q)
{
    int q, i, l;
#ifdef BA_FIXED                      /* (BA_FIXED above) */
    if (pt == 3) {                                 /* 3-parameter points: */
        for (q = 0; q < 2; q++) {                  /* the loop below, unrolled */
            const mvg_real *jp = Jp + 3 * q;
            mvg_real *Qq = Q + 3 * q;
            Qq[0] = ((0 + jp[0] * Vi[0]) + jp[1] * Vi[3]) + jp[2] * Vi[6];
            Qq[1] = ((0 + jp[0] * Vi[1]) + jp[1] * Vi[4]) + jp[2] * Vi[7];
            Qq[2] = ((0 + jp[0] * Vi[2]) + jp[1] * Vi[5]) + jp[2] * Vi[8];
        }
        return;
    }
#endif
    for (q = 0; q < 2; q++)
        for (i = 0; i < pt; i++) {
            mvg_real t = 0;
            for (l = 0; l < pt; l++) t += Jp[q * pt + l] * Vi[l * pt + i];
            Q[q * pt + i] = t;
        }
}

/* Block (camera of r, shared) -= Jc^T T, T = Q Ws^T - Js (2 x st). */
static void ba_schur_cam_shared(mvg__ba_ctx *c, const ba_orow *r, const mvg_real *Q)
{
    mvg__ba_work *w = &c->w;
    int st = c->d.st, pt = c->d.pt, q, m, i;
#ifdef BA_FIXED
    if (pt == 3)                                   /* the loop below, unrolled */
        for (q = 0; q < 2; q++)
            for (m = 0; m < st; m++) {
                const mvg_real *ws = w->Ws + 3 * m, *Qq = Q + 3 * q;
                w->T[q * st + m] = ((-r->Js[q * st + m] + Qq[0] * ws[0]) + Qq[1] * ws[1]) + Qq[2] * ws[2];
            }
    else
#endif
    for (q = 0; q < 2; q++)
        for (m = 0; m < st; m++) {
            mvg_real t = -r->Js[q * st + m];
            for (i = 0; i < pt; i++) t += Q[q * pt + i] * w->Ws[m * pt + i];
            w->T[q * st + m] = t;
        }
    mvg__ba_red_sub_rank2(c, c->d.hs + r->cam, 0, r->Jc, w->T);
}

/* The point's observations b0 .. b0 + cnt - 1 as the pair kernel reads them
 * (held rows: the buffer or the stored Jacobian). */
static void ba_schur_pobs(const mvg__ba_ctx *c, int p, int b0, int cnt, mvg__ba_pobs *t)
{
    const mvg__ba_dims *d = &c->d;
    const mvg__ba_work *w = &c->w;
    const int *ob = w->pt_obs + w->pt_ptr[p] + b0;
    int b;
    for (b = 0; b < cnt; b++) {
        int l = ob[b];
        size_t row = (size_t)(c->stored ? w->pt_ptr[p] + b0 + b : b0 + b);   /* (w.slot) */
        int j = c->stored ? w->scam[row] : c->pb->obs[l].cam;
        t[b].Jc = w->Ka ? NULL : w->Jc + row * 2 * (size_t)d->ct;
        t[b].Jp = w->Jp + row * 2 * (size_t)d->pt;
        t[b].Ka = w->Ka ? w->Ka + 6 * row : NULL;
        t[b].blk = mvg__ba_cam_fixed(c, j) ? -1 : d->hs + j;
    }
}

/* Observations of one point the pair table holds at once (on the stack
 * of mvg__ba_schur: 256 x 24 bytes on x86-64, 4 x 12 bytes in builds for
 * size: the microcontrollers and WebAssembly); a point with more takes
 * them in runs of this many, refilled for every observation (the same
 * pairs in the same order; n fills per observation instead of n per
 * point: 9% of the x86 instructions of a 100-view x 500-point run with 64
 * entries, where every point is seen 100 times, a few percent of a
 * microcontroller's, whose scalar block updates cost more). */
#if defined(__OPTIMIZE_SIZE__)
#define BA_PAIR_RUN 4
#else
#define BA_PAIR_RUN 256
#endif

/* Observation a's terms of the reduced system: rhs -= J_a^T Jp_a z, the
 * shared block's A* term (-= Js^T (-Js)), and for a free camera the
 * (camera, shared) block and the camera pairs (mvg__ba_red_sub_pairs)
 * over the point's held observations (tab, BA_PAIR_RUN entries: all n of
 * them when tabbed, else refilled run by run here; only a itself when the
 * point is fixed or not held, buf = 0). */
static mvg_status ba_schur_obs(mvg__ba_ctx *c, int p, int a, int n, int buf, int fixed,
                               const mvg_real *z, const mvg_real *Vi, mvg__ba_pobs *tab,
                               int tabbed)
{
    mvg__ba_work *w = &c->w;
    int st = c->d.st, pt = c->d.pt, q, b0;
    ba_orow r;
    mvg__ba_pobs self;
    mvg_real u[2], Q[2 * MVG_BA_MAX_POINT_TAN] = {0};
    mvg_status s;
    if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
    if (r.inert) return MVG_OK;
    u[0] = u[1] = 0;                               /* rhs -= J_a^T Jp z */
    for (q = 0; q < pt; q++) { u[0] += r.Jp[q] * z[q]; u[1] += r.Jp[pt + q] * z[q]; }
    ba_ja_t_add_k(c, &r, u, -1, w->rhs);
    if (st) {                                      /* shared -= Js^T (-Js) */
        for (q = 0; q < 2 * st; q++) w->T[q] = -r.Js[q];
        mvg__ba_red_sub_rank2(c, 0, 0, r.Js, w->T);
    }
    if (!r.cfree) return MVG_OK;                   /* a unit block */
    if (!fixed) ba_schur_q(pt, r.Jp, Vi, Q);       /* Q = Jp_a C*^-1 */
    if (st && c->full) ba_schur_cam_shared(c, &r, Q);
    self.Jc = r.Jc;
    self.Jp = r.Jp;
    self.Ka = r.Ka;
    self.blk = c->d.hs + r.cam;
    if (fixed || !buf)                             /* b == a only */
        mvg__ba_red_sub_pairs(c, &self, Q, &self, 1, 0);
    else if (tabbed)
        mvg__ba_red_sub_pairs(c, &self, Q, tab, n, a);
    else
        for (b0 = 0; b0 < n; b0 += BA_PAIR_RUN) {
            int cnt = n - b0 < BA_PAIR_RUN ? n - b0 : BA_PAIR_RUN;
            ba_schur_pobs(c, p, b0, cnt, tab);
            mvg__ba_red_sub_pairs(c, &self, Q, tab, cnt, a >= b0 && a < b0 + cnt ? a - b0 : -1);
        }
    return MVG_OK;
}

/* Shared block -= Ws C*^-1 Ws^T for a free point (Ys = Ws C*^-1). */
static void ba_schur_shared(mvg__ba_ctx *c, const mvg_real *Vi)
{
    mvg__ba_work *w = &c->w;
    int st = c->d.st, pt = c->d.pt, q, l;
    for (q = 0; q < st * pt; q++) {
        w->Ys[q] = 0;
        for (l = 0; l < pt; l++) w->Ys[q] += w->Ws[q - q % pt + l] * Vi[l * pt + q % pt];
    }
    mvg__ba_red_sub_abt(c, 0, pt, w->Ys, w->Ws);
}

/* Per-linear-solve pass: the reduced right-hand side rhs = r_a - B C*^-1
 * r_b and the reduced matrix M* = A* - B C*^-1 B^T (Hartley §4.4), for the
 * dense and CHOLMOD solvers whole (lower block triangle), for CG only its
 * diagonal blocks, A*_jj - sum_p B_jp C*_p^-1 B_jp^T, then Jacobi-scaled
 * and factored (the block-Jacobi preconditioner, mvg__ba_red_finish).
 * *ok = 0 when a point block or a preconditioner block is not positive
 * definite (the caller raises lambda).  Only blocks (a, b) with a >= b
 * are written, and a camera pair only when the two see this point: the
 * lower block triangle of the pairs that share a point.
 *
 * Observation a's terms of A* and of - B C*^-1 B^T go together: the
 * camera blocks -= Jc_a^T (Q_a Jp_b^T - [a == b] I) Jc_b with Q_a = Jp_a
 * C*^-1 (zero for a fixed point), over the point's observations b in a
 * camera not after a's (CG: in the same camera: b == a when every
 * (camera, point) pair is unique; an unbuffered point uses b == a only,
 * the preconditioner is then approximate); the shared blocks likewise.
 * A*_jj costs no rank-2 update of its own. */
mvg_status mvg__ba_schur(mvg__ba_ctx *c, mvg_real lambda, int *ok)
{
    const mvg__ba_dims *d = &c->d;
    mvg__ba_work *w = &c->w;
    int st = d->st, pt = d->pt, p, a, n, buf;
    mvg__ba_pobs tab[BA_PAIR_RUN];
    mvg_status s;
    *ok = 0;
    if (!c->stored) c->rep.n_jacobians++;   /* a pass of project() */
    mvg__ba_red_zero(c, lambda);
    if (w->Kr) memset(w->Kr, 0, sizeof(mvg_real) * 12 * (size_t)d->C);
    for (p = 0; p < d->P; p++) {
        mvg_real V[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real Vb[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN];
        mvg_real gb[MVG_BA_MAX_POINT_TAN] = {0}, z[MVG_BA_MAX_POINT_TAN];
        mvg_real *Vi = c->stored ? w->Vp + (size_t)p * pt * pt : Vb;
        int fixed = mvg__ba_point_fixed(c, p), tabbed;
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        if ((s = ba_schur_sums(c, p, n, buf, V, gb)) != MVG_OK) return s;
        if (fixed) memset(z, 0, sizeof z);          /* z = C*^-1 r_b */
        else if (!ba_pt_inv(c, p, V, lambda, Vi, gb, z)) return MVG_OK;
        if (c->kron) {                              /* X X^T (ba_internal.h) */
            const mvg_real *X = w->xc + (size_t)d->C * 12 + (size_t)p * 4;
            mvg_real *xx = c->kxx;
            xx[0] = X[0] * X[0]; xx[1] = X[0] * X[1]; xx[2] = X[0] * X[2]; xx[3] = X[0] * X[3];
            xx[4] = X[1] * X[1]; xx[5] = X[1] * X[2]; xx[6] = X[1] * X[3];
            xx[7] = X[2] * X[2]; xx[8] = X[2] * X[3]; xx[9] = X[3] * X[3];
        }
        tabbed = buf && !fixed && n <= BA_PAIR_RUN;
        if (tabbed) ba_schur_pobs(c, p, 0, n, tab);
        for (a = 0; a < n; a++)
            if ((s = ba_schur_obs(c, p, a, n, buf, fixed, z, Vi, tab, tabbed)) != MVG_OK)
                return s;
        if (st && !fixed) ba_schur_shared(c, Vi);
    }
    if (w->Kr) ba_kron_unfold(c, w->Kr, w->rhs);
    if (c->kron) mvg__ba_red_kron_expand(c);
    *ok = mvg__ba_red_finish(c);
    return MVG_OK;
}

/* out = M* v, M* = A* - B C*^-1 B^T the damped reduced matrix, one pass
 * over the observations (Hartley §4.4 applied to a vector). */
mvg_status mvg__ba_apply(mvg__ba_ctx *c, mvg_real lambda, const mvg_real *v, mvg_real *out)
{
    const mvg__ba_dims *d = &c->d;
    mvg__ba_work *w = &c->w;
    int pt = d->pt, p, a, n, buf, q, i;
    mvg_status s;
    if (!c->stored) c->rep.n_jacobians++;
    if (w->Ka) return MVG_EINVAL;     /* (never: w.Ka only with the dense / CHOLMOD solvers) */
    for (i = 0; i < d->nr; i++)                    /* lambda D v, v on fixed */
        out[i] = (mvg__ba_damp(w->dA[i], lambda, c->o->min_diag, w->fr[i]) - w->dA[i]) * v[i];
    for (p = 0; p < d->P; p++) {
        mvg_real V[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real y[MVG_BA_MAX_POINT_TAN] = {0}, z[MVG_BA_MAX_POINT_TAN];
        int fixed = mvg__ba_point_fixed(c, p);
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        for (a = 0; a < n; a++) {                  /* A v; y = B^T v */
            ba_orow r;
            mvg_real u[2];
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_times(c, &r, v, u);
            ba_ja_t_add(c, &r, u, 1, out);
            if (!c->stored) ba_add_t2(pt, pt, r.Jp, r.Jp, V, pt);
            ba_add_t2v(pt, r.Jp, u, y);
        }
        if (fixed) continue;
        if (!ba_pt_solve(c, p, V, lambda, y, z)) return MVG_ENOTPD;   /* prepare passed */
        for (a = 0; a < n; a++) {                  /* -= B C*^-1 y */
            ba_orow r;
            mvg_real u[2] = {0, 0};
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            for (q = 0; q < pt; q++) { u[0] += r.Jp[q] * z[q]; u[1] += r.Jp[pt + q] * z[q]; }
            ba_ja_t_add(c, &r, u, -1, out);
        }
    }
    return MVG_OK;
}

/* delta = [delta_a | C*^-1 (r_b - B^T delta_a) per free point]: the
 * back-substitution (Hartley §4.4) in one pass; with it c->model, the
 * decrease of the Gauss-Newton model L(delta) = 1/2 |e + J delta|^2,
 * L(0) - L(delta) = - sum_k (e_k . u_k + |u_k|^2 / 2) with u_k = J_k delta
 * (exact whatever the accuracy of the reduced solve, unlike
 * 1/2 delta^T (g + lambda D delta)): the gain ratio's denominator. */
mvg_status mvg__ba_backsub(mvg__ba_ctx *c, mvg_real lambda)
{
    const mvg__ba_dims *d = &c->d;
    mvg__ba_work *w = &c->w;
    int pt = d->pt, p, a, n, buf, q;
    mvg_real model = 0;
    mvg_status s;
    memcpy(w->delta, w->rhs, sizeof(mvg_real) * (size_t)d->nr);
    if (w->Ka) ba_kron_steps(c, w->delta, w->Kr);   /* (ba_ja_times) */
    if (!c->stored) c->rep.n_jacobians++;
    for (p = 0; p < d->P; p++) {
        mvg_real V[MVG_BA_MAX_POINT_TAN * MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real y[MVG_BA_MAX_POINT_TAN] = {0};
        mvg_real *db = w->delta + d->nr + (size_t)p * pt;
        int fixed = mvg__ba_point_fixed(c, p);
        for (q = 0; q < pt; q++) db[q] = 0;
        if ((s = ba_pt_fill(c, p, &n, &buf)) != MVG_OK) return s;
        for (a = 0; a < n && !fixed; a++) {
            ba_orow r;
            mvg_real u[2];
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_times(c, &r, w->delta, u);       /* y = r_b - Jp^T J_a delta_a */
            u[0] += r.e[0];
            u[1] += r.e[1];
            if (!c->stored) ba_add_t2(pt, pt, r.Jp, r.Jp, V, pt);
            ba_sub_t2v(pt, r.Jp, u, y);
        }
        if (!fixed && !ba_pt_solve(c, p, V, lambda, y, db)) return MVG_ENOTPD;
        for (a = 0; a < n; a++) {                  /* u = J_a delta_a + Jp delta_b */
            ba_orow r;
            mvg_real u[2];
            if ((s = ba_pt_row(c, p, a, buf, 0, &r)) != MVG_OK) return s;
            if (r.inert) continue;
            ba_ja_times(c, &r, w->delta, u);
            for (q = 0; q < pt; q++) { u[0] += r.Jp[q] * db[q]; u[1] += r.Jp[pt + q] * db[q]; }
            model -= r.e[0] * u[0] + r.e[1] * u[1] + (u[0] * u[0] + u[1] * u[1]) / 2;
        }
    }
    c->model = model;
    return MVG_OK;
}

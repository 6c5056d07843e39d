/* src/opt/lm_small.c - the small dense Levenberg-Marquardt (Hartley §4.2)
 * of the library's refinements: contract, damping and stopping tests in
 * include/mvg/lm.h ("small LM"), the tests and damping rules shared with
 * mvg_lm_solve in lm_rules.c. */
#include <string.h>
#include "mvg/chol.h"
#include "lm_priv.h"

/* kept out of line (GCC): mvg_lm_small_solve_buf's default options call
 * it, and at -Os a copy inlined there was 112 bytes of Cortex-M7 code
 * besides this one */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
void mvg_lm_small_options_default(mvg_lm_small_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    o->max_iter = 50;
    o->ftol = MVG_R(100.0) * MVG_EPS;
    o->xtol = MVG_R(1e-2) * MVG_M(sqrt)(MVG_EPS);
    o->gtol = MVG_EPS;
    o->step_test = MVG_LM_STEP_COMPONENT;
    o->damping = MVG_LM_DAMP_HARTLEY;
    o->lambda0 = MVG_R(1e-3);              /* Hartley §4.2 */
    o->lambda_up = MVG_R(10.0);
    o->lambda_down = MVG_R(10.0);
    o->lambda_max = MVG_R(1e12);
    o->min_gain = MVG_R(1e-3);
    o->renorm = NULL;
    o->progress = NULL;
    o->user = NULL;
}

mvg_status mvg_lm_small_options_check(const mvg_lm_small_options *o)
{
    mvg_real v[8];
    if (!o || o->max_iter < 0) return MVG_EINVAL;
    v[0] = o->ftol; v[1] = o->xtol; v[2] = o->gtol; v[3] = o->min_gain;
    v[4] = o->lambda0; v[5] = o->lambda_up; v[6] = o->lambda_down; v[7] = o->lambda_max;
    if (!mvg_all_finite(v, 8) || !(v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && v[3] >= 0 && v[3] < 1) ||
        !(v[4] >= MVG_EPS && v[5] > 1 && v[6] > 1 && v[7] > v[4]))
        return MVG_EINVAL;
    if ((unsigned)o->step_test > (unsigned)MVG_LM_STEP_NORM ||
        (unsigned)o->damping > (unsigned)MVG_LM_DAMP_GAIN_RATIO)
        return MVG_EINVAL;
    return MVG_OK;
}

size_t mvg_lm_small_workspace(int n)
{
    mvg_arena a;
    if (n < 1 || (size_t)n > ((size_t)SIZE_MAX / sizeof(mvg_real) - 3) / (2 * (size_t)n + 3))
        return n < 1 ? MVG_WS_INVALID : MVG_WS_OVERFLOW;
    mvg_arena_init_measure(&a);
    return mvg_arena_query(&a, mvg_arena_reals(&a, MVG_LM_SMALL_SCRATCH((size_t)n)) ? MVG_OK
                                                                                   : MVG_ENOMEM);
}

/* The damped step (the contract's "step"): delta from the Cholesky of the
 * Jacobi-scaled N + lambda diag(N) (c_j = 1 for a zero column); A, q
 * scratch (n x n, n).  1 if delta is set and finite. */
static int small_step(int n, const mvg_real *N, const mvg_real *g, mvg_real lambda,
                      mvg_real *A, mvg_real *q, mvg_real *delta)
{
    int i, ok;
    for (i = 0; i < n; i++) {
        mvg_real di = N[i * n + i];
        q[i] = MVG_M(sqrt)(di > 0 ? di : 1);
    }
    for (i = 0; i < n * n; i++) A[i] = N[i] / (q[i / n] * q[i % n]);
    for (i = 0; i < n; i++) {
        A[i * n + i] += lambda + MVG_REAL_MIN;
        delta[i] = -g[i] / q[i];
    }
    ok = mvg_chol_factor(n, A, n) == MVG_OK &&
         mvg_chol_solve_factored(n, 1, A, n, delta, 1) == MVG_OK &&
         mvg_all_finite(delta, (size_t)n);
    for (i = 0; i < n; i++) delta[i] /= q[i];
    return ok;
}

/* Predicted decrease of the Gauss-Newton model, L(0) - L(delta) =
 * -delta^T g - 1/2 delta^T N delta. */
static mvg_real small_predicted(int n, const mvg_real *N, const mvg_real *g,
                                const mvg_real *delta)
{
    mvg_real s = 0, t = 0;
    int i, j;
    for (i = 0; i < n; i++) {
        mvg_real ni = 0;
        for (j = 0; j < n; j++) ni += N[i * n + j] * delta[j];
        s += delta[i] * g[i];
        t += delta[i] * ni;
    }
    return -s - MVG_R(0.5) * t;
}

mvg_status mvg_lm_small_solve_buf(int n, mvg_real *x, mvg_lm_small_eval eval, void *user,
                                  const mvg_lm_small_options *o, mvg_lm_small_report *rep,
                                  mvg_real *scratch)
{
    mvg_lm_small_options def;
    mvg_lm_small_report r;
    mvg_real *N, *A, *g, *d, *q;
    mvg_real cost, cnew, lambda, nu = 2;
    int small, rated;
    if (!o) {
        mvg_lm_small_options_default(&def);
        o = &def;
    }
    if (n < 1 || !x || !eval || !scratch || mvg_lm_small_options_check(o) != MVG_OK)
        return MVG_EINVAL;
    N = scratch;
    A = N + (size_t)n * n;
    g = A + (size_t)n * n;
    d = g + n;
    q = d + n;
    memset(&r, 0, sizeof r);
    r.n_eval = 1;
    if (eval(user, x, &cost, N, g) != 0) return MVG_EDEGENERATE;
    r.initial_cost = r.final_cost = cost;
    r.termination = MVG_LM_MAX_ITER;
    lambda = o->lambda0;
    if (cost == 0) r.termination = MVG_LM_CONV_SMALL_COST;
    else if (o->gtol > 0 && mvg__lm_grad_cos(n, N, g, 2 * cost) <= o->gtol)
        r.termination = MVG_LM_CONV_GRAD;
    while (r.termination == MVG_LM_MAX_ITER && r.iterations < o->max_iter) {
        int ok, i;
        r.iterations++;
        ok = small_step(n, N, g, lambda, A, q, d);
        small = 0;
        rated = 0;
        if (ok) {
            small = o->step_test == MVG_LM_STEP_NORM ? mvg__lm_step_norm_small(n, x, d, o->xtol)
                                                     : mvg__lm_step_small(n, x, d, o->xtol);
            for (i = 0; i < n; i++) q[i] = x[i] + d[i];
            if (o->renorm && o->renorm(o->user, q) != 0) {
                r.termination = MVG_LM_USER_STOP;
                break;
            }
            r.n_eval++;
            ok = eval(user, q, &cnew, NULL, NULL) == 0 && cnew < cost;
            if (ok && o->damping == MVG_LM_DAMP_GAIN_RATIO) {
                mvg_real pred = small_predicted(n, N, g, d);
                mvg_real rho = pred > 0 ? (cost - cnew) / pred : 0;
                ok = rho > o->min_gain;
                lambda = mvg__lm_gain_update(lambda, rho, ok, &nu);
                rated = 1;
            }
        }
        if (ok) {
            mvg_real old = cost;
            memcpy(x, q, (size_t)n * sizeof *x);
            r.n_eval++;
            r.accepted++;
            if (eval(user, x, &cost, N, g) != 0) {
                cost = cnew;
                r.termination = MVG_LM_NONFINITE;
                break;
            }
            if (!rated) lambda = mvg__lm_lower(lambda, o->lambda_down);
            if (o->progress && o->progress(o->user, r.iterations, cost)) {
                r.termination = MVG_LM_USER_STOP;
                break;
            }
            if (cost == 0) r.termination = MVG_LM_CONV_SMALL_COST;
            else if (mvg__lm_cost_small(old, cnew, o->ftol)) r.termination = MVG_LM_CONV_COST;
            else if (small) r.termination = MVG_LM_CONV_STEP;
            else if (o->gtol > 0 && mvg__lm_grad_cos(n, N, g, 2 * cost) <= o->gtol)
                r.termination = MVG_LM_CONV_GRAD;
        } else {
            if (small) { r.termination = MVG_LM_CONV_STEP; break; }
            if (o->damping == MVG_LM_DAMP_HARTLEY) lambda = mvg__lm_raise(lambda, o->lambda_up);
            else if (!rated) lambda = mvg__lm_gain_update(lambda, 0, 0, &nu);
            if (lambda > o->lambda_max) r.termination = MVG_LM_NO_REDUCTION;
        }
    }
    r.final_cost = cost;
    r.lambda = lambda;
    if (rep) *rep = r;
    return r.termination == MVG_LM_USER_STOP ? MVG_ECALLBACK : MVG_OK;
}

mvg_status mvg_lm_small_solve(int n, mvg_real *x, mvg_lm_small_eval eval, void *user,
                              const mvg_lm_small_options *o, mvg_lm_small_report *rep,
                              mvg_arena *ws)
{
    size_t mark;
    mvg_real *buf;
    mvg_status st;
    if (n < 1 || !x || !eval || !ws || (o && mvg_lm_small_options_check(o) != MVG_OK))
        return MVG_EINVAL;
    if ((size_t)n > ((size_t)SIZE_MAX / sizeof(mvg_real) - 3) / (2 * (size_t)n + 3))
        return MVG_ENOMEM;
    mark = mvg_arena_mark(ws);
    buf = mvg_arena_reals(ws, MVG_LM_SMALL_SCRATCH((size_t)n));
    if (!buf) {
        mvg_arena_reset(ws, mark);
        return MVG_ENOMEM;
    }
    st = mvg_lm_small_solve_buf(n, x, eval, user, o, rep, buf);
    mvg_arena_reset(ws, mark);
    return st;
}

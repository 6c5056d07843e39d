/* src/opt/lm_rules.c - the stopping tests and damping rules the dense LMs
 * share (mvg_lm_solve in lm.c, mvg_lm_small_solve in lm_small.c):
 * mvg/lm.h step 5 and the small LM's contract. */
#include "lm_priv.h"

mvg_real mvg__lm_grad_cos(int n, const mvg_real *N, const mvg_real *g, mvg_real rr)
{
    mvg_real worst = 0, sc = MVG_M(sqrt)(rr);
    int j;
    for (j = 0; j < n; j++) {
        mvg_real d = MVG_M(sqrt)(N[(size_t)j * n + j]) * sc, v;
        if (g[j] == 0 || d == 0) continue;  /* zero column (to working precision) */
        v = MVG_M(fabs)(g[j]) / d;
        if (v > worst) worst = v;
    }
    return worst;
}

int mvg__lm_step_small(int n, const mvg_real *x, const mvg_real *delta, mvg_real xtol)
{
    int i;
    for (i = 0; i < n; i++)
        if (!(MVG_M(fabs)(delta[i]) <= xtol * (MVG_M(fabs)(x[i]) + xtol)) &&
            x[i] + delta[i] != x[i])
            return 0;
    return 1;
}

int mvg__lm_step_norm_small(int n, const mvg_real *x, const mvg_real *delta, mvg_real xtol)
{
    mvg_real xn = 0, dn = 0;
    int i;
    for (i = 0; i < n; i++) {
        xn += x[i] * x[i];
        dn += delta[i] * delta[i];
    }
    xn = MVG_M(sqrt)(xn);
    dn = MVG_M(sqrt)(dn);
    return dn <= xtol * (xn + xtol);
}

int mvg__lm_cost_small(mvg_real old, mvg_real now, mvg_real ftol)
{
    return old - now <= ftol * old;
}

mvg_real mvg__lm_raise(mvg_real lambda, mvg_real up)
{
    return lambda > 0 ? lambda * up : MVG_EPS;
}

mvg_real mvg__lm_lower(mvg_real lambda, mvg_real down)
{
    mvg_real l = lambda / down;
    if (lambda > MVG_EPS && l < MVG_EPS) l = MVG_EPS;
    return lambda > MVG_EPS ? l : lambda;
}

mvg_real mvg__lm_gain_update(mvg_real lambda, mvg_real rho, int taken, mvg_real *nu)
{
    if (taken) {
        mvg_real t = 2 * rho - 1, f = 1 - t * t * t;
        *nu = 2;
        lambda *= f > MVG_R(1.0) / 3 ? f : MVG_R(1.0) / 3;
        return lambda > MVG_EPS ? lambda : MVG_EPS;
    }
    lambda *= *nu;
    *nu *= 2;
    return lambda;
}

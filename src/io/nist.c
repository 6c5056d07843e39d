/* src/io/nist.c - NIST StRD nonlinear regression files and models. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mvg/nist.h"

enum {
    NM_EXP1,      /* b1*(1-exp[-b2*x])              Misra1a, BoxBOD */
    NM_CHWIRUT,   /* exp[-b1*x]/(b2+b3*x)           Chwirut1, 2 */
    NM_LANCZOS,   /* b1*exp(-b2*x) + b3*exp(-b4*x) + b5*exp(-b6*x) */
    NM_GAUSS,     /* b1*exp(-b2*x) + two Gaussian peaks */
    NM_DANWOOD,   /* b1*x**b2 */
    NM_MISRA1B,   /* b1*(1-(1+b2*x/2)**(-2)) */
    NM_KIRBY2,    /* quadratic/quadratic */
    NM_CUBIC,     /* cubic/cubic                    Hahn1, Thurber */
    NM_NELSON,    /* log[y] = b1 - b2*x1*exp[-b3*x2] */
    NM_MGH17,     /* b1 + b2*exp[-x*b4] + b3*exp[-x*b5] */
    NM_MISRA1C,   /* b1*(1-(1+2*b2*x)**(-.5)) */
    NM_MISRA1D,   /* b1*b2*x*((1+b2*x)**(-1)) */
    NM_ROSZMAN1,  /* b1 - b2*x - arctan[b3/(x-b4)]/pi */
    NM_ENSO,      /* three harmonics, periods 12, b4, b7 */
    NM_MGH09,     /* b1*(x**2+x*b2)/(x**2+x*b3+b4) */
    NM_RAT42,     /* b1/(1+exp[b2-b3*x]) */
    NM_MGH10,     /* b1*exp[b2/(x+b3)] */
    NM_ECKERLE4,  /* (b1/b2)*exp[-0.5*((x-b3)/b2)**2] */
    NM_RAT43,     /* b1/((1+exp[b2-b3*x])**(1/b4)) */
    NM_BENNETT5   /* b1*(b2+x)**(-1/b3) */
};

static const struct { const char *name; int model, n_params; } nist_table[MVG_NIST_COUNT] = {
    {"Misra1a", NM_EXP1, 2},      {"Chwirut2", NM_CHWIRUT, 3},
    {"Chwirut1", NM_CHWIRUT, 3},  {"Lanczos3", NM_LANCZOS, 6},
    {"Gauss1", NM_GAUSS, 8},      {"Gauss2", NM_GAUSS, 8},
    {"DanWood", NM_DANWOOD, 2},   {"Misra1b", NM_MISRA1B, 2},
    {"Kirby2", NM_KIRBY2, 5},     {"Hahn1", NM_CUBIC, 7},
    {"Nelson", NM_NELSON, 3},     {"MGH17", NM_MGH17, 5},
    {"Lanczos1", NM_LANCZOS, 6},  {"Lanczos2", NM_LANCZOS, 6},
    {"Gauss3", NM_GAUSS, 8},      {"Misra1c", NM_MISRA1C, 2},
    {"Misra1d", NM_MISRA1D, 2},   {"Roszman1", NM_ROSZMAN1, 4},
    {"ENSO", NM_ENSO, 9},         {"MGH09", NM_MGH09, 4},
    {"Thurber", NM_CUBIC, 7},     {"BoxBOD", NM_EXP1, 2},
    {"Rat42", NM_RAT42, 3},       {"MGH10", NM_MGH10, 3},
    {"Eckerle4", NM_ECKERLE4, 3}, {"Rat43", NM_RAT43, 4},
    {"Bennett5", NM_BENNETT5, 3},
};

const char *mvg_nist_name(int i)
{
    return (i >= 0 && i < MVG_NIST_COUNT) ? nist_table[i].name : NULL;
}

void mvg_nist_free(mvg_nist_problem *p)
{
    if (!p) return;
    free(p->y);
    free(p->x);
    p->y = p->x = NULL;
}

/* "... (lines A to B)" after key on line s: 1 with *a, *b set. */
static int nist_range(const char *s, const char *key, int *a, int *b)
{
    const char *k = strstr(s, key);
    if (!k) return 0;
    k = strstr(k, "(lines");
    return k && sscanf(k, "(lines %d to %d)", a, b) == 2;
}

/* the number after "key" anywhere on line s */
static int nist_value(const char *s, const char *key, double *v)
{
    const char *k = strstr(s, key);
    return k && sscanf(k + strlen(key), "%lf", v) == 1;
}

#define NIST_MAX_LINES 400
#define NIST_LINE 256

static mvg_status nist_parse(FILE *fp, int t, mvg_nist_problem *p)
{
    static const char *const levels[3] = {"Lower", "Average", "Higher"};
    char (*lines)[NIST_LINE];
    int nl = 0, s0 = 0, s1 = 0, d0 = 0, d1 = 0, i, j, nobs = -1;
    double rss = -1, dof = -1;
    mvg_status st = MVG_EPARSE;

    lines = malloc(sizeof *lines * NIST_MAX_LINES);
    if (!lines) return MVG_ENOMEM;
    while (nl < NIST_MAX_LINES && fgets(lines[nl], NIST_LINE, fp)) nl++;
    if (!feof(fp) || ferror(fp)) goto out;
    for (i = 0; i < nl; i++) {
        const char *s = lines[i];
        double v;
        if (!s0) nist_range(s, "Starting Values", &s0, &s1);
        if (!d0 && strncmp(s, "File", 4) != 0) nist_range(s, "Data  ", &d0, &d1);
        if (nist_value(s, "Residual Sum of Squares:", &v)) rss = v;
        if (nist_value(s, "Degrees of Freedom:", &v)) dof = v;
        if (nist_value(s, "Number of Observations:", &v)) nobs = (int)v;
        for (j = 0; j < 3; j++)
            if (strstr(s, "Level of Difficulty") && strstr(s, levels[j]))
                strcpy(p->difficulty, levels[j]);
    }
    if (!s0 || !d0 || s1 - s0 + 1 != p->n_params || d1 < d0 || d1 > nl ||
        s1 > nl || rss < 0 || dof < 0 || nobs != d1 - d0 + 1 || !p->difficulty[0])
        goto out;
    for (j = 0; j < p->n_params; j++) {
        char bname[8], eq[4];
        if (sscanf(lines[s0 - 1 + j], "%7s %3s %lf %lf %lf %lf", bname, eq,
                   &p->start[0][j], &p->start[1][j], &p->certified[j],
                   &p->certified_sd[j]) != 6 || strcmp(eq, "=") != 0)
            goto out;
    }
    p->n_obs = nobs;
    p->n_x = nist_table[t].model == NM_NELSON ? 2 : 1;
    p->certified_rss = rss;
    p->dof = (int)dof;
    p->y = malloc(sizeof *p->y * (size_t)nobs);
    p->x = malloc(sizeof *p->x * (size_t)nobs * (size_t)p->n_x);
    if (!p->y || !p->x) {
        st = MVG_ENOMEM;
        goto out;
    }
    for (i = 0; i < nobs; i++) {
        double y, x1, x2 = 0;
        int got = sscanf(lines[d0 - 1 + i], "%lf %lf %lf", &y, &x1, &x2);
        if (got != 1 + p->n_x) goto out;
        if (p->n_x == 2) {
            if (!(y > 0)) goto out;
            y = log(y);                /* Nelson: the model is for log[y] */
        }
        p->y[i] = (mvg_real)y;
        p->x[(size_t)i * p->n_x] = (mvg_real)x1;
        if (p->n_x == 2) p->x[(size_t)i * 2 + 1] = (mvg_real)x2;
    }
    st = MVG_OK;
out:
    free(lines);
    return st;
}

mvg_status mvg_nist_load(const char *dir, const char *name, mvg_nist_problem *p)
{
    char path[1024];
    FILE *fp;
    mvg_status st;
    int t;
    if (!dir || !name || !p) return MVG_EINVAL;
    for (t = 0; t < MVG_NIST_COUNT; t++)
        if (strcmp(nist_table[t].name, name) == 0) break;
    if (t == MVG_NIST_COUNT) return MVG_EINVAL;
    memset(p, 0, sizeof *p);
    strcpy(p->name, nist_table[t].name);
    p->model = nist_table[t].model;
    p->n_params = nist_table[t].n_params;
    if (snprintf(path, sizeof path, "%s/%s.dat", dir, name) >= (int)sizeof path) return MVG_EINVAL;
    fp = fopen(path, "r");
    if (!fp) return MVG_EIO;
    st = nist_parse(fp, t, p);
    fclose(fp);
    if (st != MVG_OK) mvg_nist_free(p);
    return st;
}

double mvg_nist_lre(double est, double cert)
{
    double e, lre;
    if (est != est) return 0;
    e = cert != 0 ? fabs(est - cert) / fabs(cert) : fabs(est);
    if (e == 0) return 11;
    lre = -log10(e);
    return lre < 0 ? 0 : (lre > 11 ? 11 : lre);
}

#define E(k) MVG_M(exp)(k)
#define B(k) b[(k) - 1]

/* one observation: value and (if g) gradient g[0..n_params).
 * Long: one case per NIST StRD model (the certified functions and their
 * derivatives, written out as the data sets state them); a table of
 * formulas, not a procedure to split. */
static mvg_real nist_eval1(int model, const mvg_real *b, const mvg_real *xi, mvg_real *g)
{
    const mvg_real x = xi[0], one = MVG_R(1.0);
    mvg_real f = 0, u, v, w, e1, e2, d;
    int k;
    switch (model) {
    case NM_EXP1:
        e1 = E(-B(2) * x);
        f = B(1) * (one - e1);
        if (g) { g[0] = one - e1; g[1] = B(1) * x * e1; }
        break;
    case NM_CHWIRUT:
        u = E(-B(1) * x);
        d = B(2) + B(3) * x;
        f = u / d;
        if (g) { g[0] = -x * u / d; g[1] = -u / (d * d); g[2] = -x * u / (d * d); }
        break;
    case NM_LANCZOS:
        for (k = 0; k < 3; k++) {
            e1 = E(-b[2 * k + 1] * x);
            f += b[2 * k] * e1;
            if (g) { g[2 * k] = e1; g[2 * k + 1] = -x * b[2 * k] * e1; }
        }
        break;
    case NM_GAUSS:
        e1 = E(-B(2) * x);
        f = B(1) * e1;
        if (g) { g[0] = e1; g[1] = -x * B(1) * e1; }
        for (k = 0; k < 2; k++) {       /* b3 exp(-(x-b4)^2/b5^2), b6..b8 */
            const mvg_real *q = b + 2 + 3 * k;
            mvg_real z = x - q[1], s2 = q[2] * q[2];
            e2 = E(-z * z / s2);
            f += q[0] * e2;
            if (g) {
                g[2 + 3 * k] = e2;
                g[3 + 3 * k] = q[0] * e2 * MVG_R(2.0) * z / s2;
                g[4 + 3 * k] = q[0] * e2 * MVG_R(2.0) * z * z / (s2 * q[2]);
            }
        }
        break;
    case NM_DANWOOD:
        u = MVG_M(pow)(x, B(2));
        f = B(1) * u;
        if (g) { g[0] = u; g[1] = B(1) * u * MVG_M(log)(x); }
        break;
    case NM_MISRA1B:
        u = one + B(2) * x / MVG_R(2.0);
        f = B(1) * (one - one / (u * u));
        if (g) { g[0] = one - one / (u * u); g[1] = B(1) * x / (u * u * u); }
        break;
    case NM_KIRBY2:
        u = B(1) + B(2) * x + B(3) * x * x;
        d = one + B(4) * x + B(5) * x * x;
        f = u / d;
        if (g) {
            g[0] = one / d; g[1] = x / d; g[2] = x * x / d;
            g[3] = -u * x / (d * d); g[4] = -u * x * x / (d * d);
        }
        break;
    case NM_CUBIC:
        u = B(1) + x * (B(2) + x * (B(3) + x * B(4)));
        d = one + x * (B(5) + x * (B(6) + x * B(7)));
        f = u / d;
        if (g) {
            g[0] = one / d; g[1] = x / d; g[2] = x * x / d; g[3] = x * x * x / d;
            g[4] = -u * x / (d * d); g[5] = -u * x * x / (d * d);
            g[6] = -u * x * x * x / (d * d);
        }
        break;
    case NM_NELSON:
        e1 = E(-B(3) * xi[1]);
        f = B(1) - B(2) * x * e1;
        if (g) { g[0] = one; g[1] = -x * e1; g[2] = B(2) * x * xi[1] * e1; }
        break;
    case NM_MGH17:
        e1 = E(-x * B(4));
        e2 = E(-x * B(5));
        f = B(1) + B(2) * e1 + B(3) * e2;
        if (g) { g[0] = one; g[1] = e1; g[2] = e2; g[3] = -x * B(2) * e1; g[4] = -x * B(3) * e2; }
        break;
    case NM_MISRA1C:
        u = one + MVG_R(2.0) * B(2) * x;
        v = one / MVG_M(sqrt)(u);
        f = B(1) * (one - v);
        if (g) { g[0] = one - v; g[1] = B(1) * x * v / u; }
        break;
    case NM_MISRA1D:
        u = one + B(2) * x;
        f = B(1) * B(2) * x / u;
        if (g) { g[0] = B(2) * x / u; g[1] = B(1) * x / (u * u); }
        break;
    case NM_ROSZMAN1:
        d = x - B(4);
        u = B(3) / d;
        f = B(1) - B(2) * x - MVG_M(atan)(u) / MVG_PI;
        if (g) {
            w = one / (MVG_PI * (one + u * u));
            g[0] = one; g[1] = -x; g[2] = -w / d; g[3] = -w * B(3) / (d * d);
        }
        break;
    case NM_ENSO:
        u = MVG_R(2.0) * MVG_PI * x;
        f = B(1) + B(2) * MVG_M(cos)(u / 12) + B(3) * MVG_M(sin)(u / 12);
        if (g) { g[0] = one; g[1] = MVG_M(cos)(u / 12); g[2] = MVG_M(sin)(u / 12); }
        for (k = 0; k < 2; k++) {       /* b5 cos(2 pi x/b4) + b6 sin(...), b7..b9 */
            const mvg_real *q = b + 3 + 3 * k;
            mvg_real c = MVG_M(cos)(u / q[0]), s = MVG_M(sin)(u / q[0]);
            f += q[1] * c + q[2] * s;
            if (g) {
                g[3 + 3 * k] = (q[1] * s - q[2] * c) * u / (q[0] * q[0]);
                g[4 + 3 * k] = c;
                g[5 + 3 * k] = s;
            }
        }
        break;
    case NM_MGH09:
        u = x * x + x * B(2);
        d = x * x + x * B(3) + B(4);
        f = B(1) * u / d;
        if (g) { g[0] = u / d; g[1] = B(1) * x / d; g[2] = -B(1) * u * x / (d * d); g[3] = -B(1) * u / (d * d); }
        break;
    case NM_RAT42:
        e1 = E(B(2) - B(3) * x);
        f = B(1) / (one + e1);
        if (g) {
            w = (one + e1) * (one + e1);
            g[0] = one / (one + e1); g[1] = -B(1) * e1 / w; g[2] = B(1) * x * e1 / w;
        }
        break;
    case NM_MGH10:
        d = x + B(3);
        e1 = E(B(2) / d);
        f = B(1) * e1;
        if (g) { g[0] = e1; g[1] = B(1) * e1 / d; g[2] = -B(1) * e1 * B(2) / (d * d); }
        break;
    case NM_ECKERLE4:
        u = (x - B(3)) / B(2);
        e1 = E(-u * u / MVG_R(2.0));
        f = B(1) / B(2) * e1;
        if (g) {
            g[0] = e1 / B(2);
            g[1] = B(1) * e1 * (u * u - one) / (B(2) * B(2));
            g[2] = B(1) * e1 * u / (B(2) * B(2));
        }
        break;
    case NM_RAT43:
        e1 = E(B(2) - B(3) * x);
        u = one + e1;
        v = MVG_M(pow)(u, -one / B(4));
        f = B(1) * v;
        if (g) {
            g[0] = v;
            g[1] = -B(1) * v * e1 / (B(4) * u);
            g[2] = B(1) * v * e1 * x / (B(4) * u);
            g[3] = B(1) * v * MVG_M(log)(u) / (B(4) * B(4));
        }
        break;
    case NM_BENNETT5:
        u = B(2) + x;
        v = MVG_M(pow)(u, -one / B(3));
        f = B(1) * v;
        if (g) {
            g[0] = v;
            g[1] = -B(1) * v / (B(3) * u);
            g[2] = B(1) * v * MVG_M(log)(u) / (B(3) * B(3));
        }
        break;
    default:
        break;
    }
    return f;
}

int mvg_nist_model(const mvg_nist_problem *p, const mvg_real *b, mvg_real *f, mvg_real *J)
{
    int i;
    for (i = 0; i < p->n_obs; i++) {
        mvg_real v = nist_eval1(p->model, b, p->x + (size_t)i * p->n_x,
                                J ? J + (size_t)i * p->n_params : NULL);
        if (f) f[i] = v;
    }
    return 0;
}

static int nist_func(void *user, const mvg_real *b, mvg_real *f)
{
    return mvg_nist_model((const mvg_nist_problem *)user, b, f, NULL);
}

static int nist_jac(void *user, const mvg_real *b, mvg_real *J)
{
    return mvg_nist_model((const mvg_nist_problem *)user, b, NULL, J);
}

void mvg_nist_lm_problem(const mvg_nist_problem *p, mvg_lm_problem *lp)
{
    memset(lp, 0, sizeof *lp);
    lp->n_params = p->n_params;
    lp->n_resid = p->n_obs;
    lp->func = nist_func;
    lp->jac = nist_jac;
    lp->user = (void *)(uintptr_t)p;     /* the callbacks only read it */
    lp->yhat = p->y;
    lp->weight = MVG_LM_WEIGHT_NONE;
}

double mvg_nist_min_lre(const mvg_nist_problem *p, const mvg_real *b)
{
    double worst = 11;
    int j;
    for (j = 0; j < p->n_params; j++) {
        double l = mvg_nist_lre((double)b[j], p->certified[j]);
        if (l < worst) worst = l;
    }
    return worst;
}

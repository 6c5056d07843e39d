/* tools/bench_lp.c - mvg_lp_solve against GLPK's glp_simplex on the same
 * inputs: the Netlib problems (read once with mvg_mps_read, handed to both)
 * and Hartley §9 cheiral LPs built from a synthetic projective
 * reconstruction (15 cameras x 5000 points).
 *
 *   make bench            (or: build/double/tools/bench_lp <netlib-dir> [reps])
 *
 * Times are the minimum over repetitions of the solve alone (mvg: the
 * whole mvg_lp_solve incl. its scaling; GLPK: glp_scale_prob(GLP_SF_AUTO)
 * + glp_adv_basis + glp_simplex on a freshly loaded problem, load time
 * excluded).  Both run single-threaded in this process.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include <glpk.h>
#include "mvg/lp.h"
#include "mvg/mps.h"
#include "mvg/synth.h"
#include "mvg/lu.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int is_inf(double b) { return !(fabs(b) < (double)MVG_REAL_MAX); }

static int bnd_type(double lo, double up)
{
    if (is_inf(lo) && is_inf(up)) return GLP_FR;
    if (is_inf(up)) return GLP_LO;
    if (is_inf(lo)) return GLP_UP;
    return lo == up ? GLP_FX : GLP_DB;
}

static glp_prob *glpk_build(const mvg_lp_problem *p)
{
    glp_prob *lp = glp_create_prob();
    int m = p->rows, n = p->cols, i, j, nz = 0;
    int *ia = malloc(sizeof(int) * ((size_t)m * (size_t)n + 1));
    int *ja = malloc(sizeof(int) * ((size_t)m * (size_t)n + 1));
    double *ar = malloc(sizeof(double) * ((size_t)m * (size_t)n + 1));
    if (!ia || !ja || !ar) { fprintf(stderr, "out of memory\n"); exit(1); }
    glp_set_obj_dir(lp, p->maximize ? GLP_MAX : GLP_MIN);
    if (m) glp_add_rows(lp, m);
    if (n) glp_add_cols(lp, n);
    for (i = 0; i < m; i++) {
        double lo = (double)p->row_lo[i], up = (double)p->row_up[i];
        glp_set_row_bnds(lp, i + 1, bnd_type(lo, up), is_inf(lo) ? 0 : lo, is_inf(up) ? 0 : up);
    }
    for (j = 0; j < n; j++) {
        double lo = p->col_lo ? (double)p->col_lo[j] : 0, up = p->col_up ? (double)p->col_up[j] : HUGE_VAL;
        glp_set_col_bnds(lp, j + 1, bnd_type(lo, up), is_inf(lo) ? 0 : lo, is_inf(up) ? 0 : up);
        glp_set_obj_coef(lp, j + 1, (double)p->c[j]);
    }
    glp_set_obj_coef(lp, 0, (double)p->obj_offset);
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double a = (double)p->A[(size_t)i * p->lda + j];
            if (a != 0) { nz++; ia[nz] = i + 1; ja[nz] = j + 1; ar[nz] = a; }
        }
    glp_load_matrix(lp, nz, ia, ja, ar);
    free(ia); free(ja); free(ar);
    return lp;
}

typedef struct result { double obj, t; int it, ok; const char *st; } result;

static int reps_for(double t_once)
{
    int r = t_once > 0 ? (int)(0.3 / t_once) : 50;
    if (r < 3) r = 3;
    if (r > 200) r = 200;
    return r;
}

static result run_mvg(const mvg_lp_problem *p)
{
    result R = {0, 1e300, 0, 0, ""};
    size_t need = mvg_lp_workspace(p->rows, p->cols);
    void *buf = malloc(need);
    mvg_real *x = malloc(sizeof(mvg_real) * (size_t)(p->cols + 1));
    mvg_arena a;
    mvg_lp_report rep;
    mvg_status st = MVG_OK;
    int r, reps = 1;
    if (!buf || !x) { fprintf(stderr, "out of memory\n"); exit(1); }
    for (r = 0; r < reps; r++) {
        double t0, t1;
        mvg_arena_init(&a, buf, need);
        t0 = now();
        st = mvg_lp_solve(p, NULL, x, NULL, NULL, &rep, &a);
        t1 = now();
        if (t1 - t0 < R.t) R.t = t1 - t0;
        if (r == 0) reps = reps_for(t1 - t0);
    }
    R.ok = st == MVG_OK;
    R.st = mvg_status_name(st);
    R.obj = (double)rep.objective;
    R.it = rep.iterations;
    free(buf); free(x);
    return R;
}

static result run_glpk(const mvg_lp_problem *p, int meth)
{
    result R = {0, 1e300, 0, 0, ""};
    int r, reps = 1;
    for (r = 0; r < reps; r++) {
        glp_prob *lp = glpk_build(p);
        glp_smcp parm;
        double t0, t1;
        int ret, gs;
        glp_init_smcp(&parm);
        parm.msg_lev = GLP_MSG_OFF;
        parm.meth = meth;
        t0 = now();
        glp_scale_prob(lp, GLP_SF_AUTO);
        glp_adv_basis(lp, 0);
        ret = glp_simplex(lp, &parm);
        t1 = now();
        gs = glp_get_status(lp);
        R.ok = ret == 0 && gs == GLP_OPT;
        R.st = ret ? "error" : gs == GLP_OPT ? "optimal" : gs == GLP_NOFEAS ? "infeasible" :
               gs == GLP_UNBND ? "unbounded" : "other";
        R.obj = glp_get_obj_val(lp);
        R.it = glp_get_it_cnt(lp);
        if (t1 - t0 < R.t) R.t = t1 - t0;
        if (r == 0) reps = reps_for(t1 - t0);
        glp_delete_prob(lp);
    }
    return R;
}

static double tot_mvg, tot_glpk;

/* One table row: mvg, GLPK primal and GLPK dual simplex on problem p;
 * the ratio is against the faster GLPK method. */
static void row(const char *name, const mvg_lp_problem *p, double ref)
{
    result a = run_mvg(p), b = run_glpk(p, GLP_PRIMAL), d = run_glpk(p, GLP_DUALP);
    double rel = fmax(fabs(a.obj - b.obj), fabs(a.obj - d.obj)) / fmax(1.0, fabs(b.obj));
    double best = fmin(b.t, d.t);
    char refs[40] = "-";
    if (!isnan(ref)) snprintf(refs, sizeof refs, "%.1e", fabs(a.obj - ref) / fmax(1.0, fabs(ref)));
    printf("| %-10s | %5d x %-4d | %-19.11g | %-19.11g | %7.1e | %7s | %5d | %5d / %-5d | %8.3f | %8.3f / %-8.3f | %5.2f |\n",
           name, p->rows, p->cols, a.obj, b.obj, rel, refs, a.it, b.it, d.it, 1e3 * a.t,
           1e3 * b.t, 1e3 * d.t, a.t / best);
    if (!a.ok || !b.ok || !d.ok)
        printf("|            | status: mvg %s, glpk primal %s, dual %s |\n", a.st, b.st, d.st);
    tot_mvg += a.t;
    tot_glpk += best;
}

/* ---------------------------------------------------------------- cheiral */

/* Hartley §9 LP for a synthetic projective reconstruction: points
 * x_j = H (X_j, 1) scaled to unit norm, cameras M_i = K [R_i | t_i] H^-1
 * (so M_i x_j has positive third coordinate by construction, the sign
 * normalisation of §9).  Rows: (7) x~_j^T v - delta >= -s_j; (8)
 * sgn * det A_i (t_i^T v) - delta >= -sgn * det A_i with t_i = -A_i^-1 m4,
 * each camera row scaled to unit norm.  v free, delta <= 1, max delta. */
static void cheiral_lp(int nv, int np, int sgn, mvg_lp_problem *p, mvg_real **store, unsigned seed)
{
    mvg_synth_options o;
    mvg_synth_scene s;
    mvg_rng rng;
    mvg_real H[16], Hi[16], *A, *lo, *up, *c, *clo, *cup;
    static unsigned char wsbuf[1 << 16];
    mvg_arena ws;
    int m = np + nv, i, j, k;
    mvg_synth_options_table2(&o);
    o.n_views = nv; o.n_points = np;
    mvg_rng_seed(&rng, seed);
    memset(&s, 0, sizeof s);
    s.R = malloc(sizeof(mvg_real) * 9 * (size_t)nv);
    s.t = malloc(sizeof(mvg_real) * 3 * (size_t)nv);
    s.X = malloc(sizeof(mvg_real) * 3 * (size_t)np);
    s.obs = malloc(sizeof(mvg_obs) * (size_t)nv * (size_t)np);
    A = malloc(sizeof(mvg_real) * 4 * (size_t)m);
    lo = malloc(sizeof(mvg_real) * (size_t)m);
    up = malloc(sizeof(mvg_real) * (size_t)m);
    c = malloc(sizeof(mvg_real) * 12);
    clo = c + 4; cup = c + 8;
    if (!s.R || !s.t || !s.X || !s.obs || !A || !lo || !up || !c) { fprintf(stderr, "oom\n"); exit(1); }
    if (mvg_synth_generate(&o, &rng, &s) != MVG_OK) { fprintf(stderr, "synth failed\n"); exit(1); }
    mvg_arena_init(&ws, wsbuf, sizeof wsbuf);
    do {
        for (k = 0; k < 16; k++) H[k] = mvg_rng_gauss(&rng) + (k % 5 == 0 ? 2 : 0);
    } while (mvg_lu_inverse(4, H, 4, Hi, 4, &ws) != MVG_OK);
    for (j = 0; j < np; j++) {
        mvg_real X4[4] = {s.X[3 * j], s.X[3 * j + 1], s.X[3 * j + 2], 1}, x[4], nn = 0;
        for (i = 0; i < 4; i++) {
            x[i] = 0;
            for (k = 0; k < 4; k++) x[i] += H[4 * i + k] * X4[k];
            nn += x[i] * x[i];
        }
        nn = sqrt(nn);
        for (k = 0; k < 3; k++) A[4 * j + k] = x[k] / nn;
        A[4 * j + 3] = -1;
        lo[j] = -x[3] / nn;
        up[j] = MVG_LP_INF;
    }
    for (i = 0; i < nv; i++) {
        mvg_real P[12], M[12], Am[9], b[3], det, nn;
        int r;
        for (r = 0; r < 3; r++)
            for (k = 0; k < 4; k++) {
                int q;
                mvg_real v = 0;
                for (q = 0; q < 3; q++) {
                    mvg_real Rt = k < 3 ? s.R[9 * i + 3 * q + k] : s.t[3 * i + q];
                    v += s.K[3 * r + q] * Rt;
                }
                P[4 * r + k] = v;
            }
        for (r = 0; r < 3; r++)
            for (k = 0; k < 4; k++) {
                int q;
                M[4 * r + k] = 0;
                for (q = 0; q < 4; q++) M[4 * r + k] += P[4 * r + q] * Hi[4 * q + k];
            }
        for (r = 0; r < 3; r++) {
            for (k = 0; k < 3; k++) Am[3 * r + k] = M[4 * r + k];
            b[r] = -M[4 * r + 3];
        }
        mvg_lu_det(3, Am, 3, &det, &ws);
        mvg_lu_solve(3, 1, Am, 3, b, 1, &ws);          /* t_i = -A^-1 m4 */
        nn = sqrt(1 + b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        for (k = 0; k < 3; k++) A[4 * (np + i) + k] = (det > 0 ? sgn : -sgn) * b[k] / nn;
        A[4 * (np + i) + 3] = -1;
        lo[np + i] = -(det > 0 ? sgn : -sgn) / nn;
        up[np + i] = MVG_LP_INF;
    }
    for (k = 0; k < 4; k++) {
        c[k] = k == 3; clo[k] = -MVG_LP_INF; cup[k] = k == 3 ? 1 : MVG_LP_INF;
    }
    memset(p, 0, sizeof *p);
    p->rows = m; p->cols = 4; p->A = A; p->lda = 4; p->c = c;
    p->row_lo = lo; p->row_up = up; p->col_lo = clo; p->col_up = cup; p->maximize = 1;
    store[0] = A; store[1] = lo; store[2] = up; store[3] = c;
    free(s.R); free(s.t); free(s.X); free(s.obs);
}

/* ---------------------------------------------------------------- main */

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "../shared/data/netlib-lp";
    char path[1024], line[2048], err[512];
    FILE *f;
    int variant;
    double nl_mvg, nl_glpk;
    glp_term_out(GLP_OFF);
    printf("mvg_lp_solve vs GLPK %s glp_simplex, primal and dual (times: ms, min over repetitions;\n"
           "ratio = mvg / faster GLPK method; rel diff: |mvg - GLPK| / max(1, |GLPK|), worst of the two;\n"
           "vs ref: mvg against optimal_values.csv, objective constant included)\n\n", glp_version());
    printf("| problem    | rows x cols | mvg objective       | GLPK objective      | rel diff | vs ref  | mvg it | GLPK it p / d | mvg ms   | GLPK ms primal / dual | ratio |\n");
    printf("|------------|-------------|---------------------|---------------------|---------|---------|-------|---------------|----------|-----------------------|-------|\n");
    snprintf(path, sizeof path, "%s/optimal_values.csv", dir);
    f = fopen(path, "r");
    if (!f) {
        printf("(Netlib data not found at %s: skipped)\n", dir);
    } else {
        if (!fgets(line, sizeof line, f)) line[0] = 0;
        while (fgets(line, sizeof line, f)) {
            char *fld[12], *q = line;
            int k = 0;
            mvg_mps mp;
            double ref;
            fld[k++] = q;
            while (*q && k < 12) { if (*q == ',') { *q = 0; fld[k++] = q + 1; } q++; }
            if (k < 10) continue;
            ref = *fld[9] ? strtod(fld[9], NULL) : strtod(fld[8], NULL);
            snprintf(path, sizeof path, "%s/%s", dir, fld[1]);
            if (mvg_mps_read(path, MVG_MPS_FREE, &mp, err, sizeof err) != MVG_OK) {
                printf("| %s | read error: %s |\n", fld[0], err);
                continue;
            }
            row(fld[0], &mp.lp, ref);
            mvg_mps_free(&mp);
        }
        fclose(f);
    }
    nl_mvg = tot_mvg; nl_glpk = tot_glpk;
    for (variant = 0; variant < 2; variant++) {
        mvg_lp_problem p;
        mvg_real *store[4];
        cheiral_lp(15, 5000, variant ? -1 : 1, &p, store, 2002u);
        row(variant ? "cheiral(-)" : "cheiral(+)", &p, NAN);
        free(store[0]); free(store[1]); free(store[2]); free(store[3]);
    }
    printf("\nNetlib total: mvg %.1f ms, GLPK (faster method per problem) %.1f ms, ratio %.2f\n"
           "cheiral total: mvg %.2f ms, GLPK (faster method) %.2f ms, ratio %.3f\n",
           1e3 * nl_mvg, 1e3 * nl_glpk, nl_mvg / nl_glpk, 1e3 * (tot_mvg - nl_mvg),
           1e3 * (tot_glpk - nl_glpk), (tot_mvg - nl_mvg) / (tot_glpk - nl_glpk));
    return 0;
}

/* tests/test_netlib.c - the 21 Netlib LP problems in ../shared/data/netlib-lp
 * read with mvg_mps_read and solved with mvg_lp_solve, against the known
 * optima of optimal_values.csv.
 *
 * Objective-constant convention: an RHS entry b on the objective row is
 * the constant -b (CPLEX reading; mvg_mps puts it in lp.obj_offset and the
 * solver's objective includes it), so the reference is the CSV column
 * optimal_value_with_objective_constant (= netlib value + constant; only
 * E226 differs: -18.751929066 + 7.113).  For SCAGR7 the CSV's CPLEX value
 * (-2.3313898243E+06, the true optimum per the data README) is used; the
 * MINOS table value differs from it by 2.4e-7, also inside 1e-6.
 *
 * Besides the objective (relative 1e-6) each solution is checked for
 * primal feasibility (rows and bounds) and dual feasibility with a
 * tolerance relative to the data, and c = A^T y + z is verified.
 * In REAL=float the optimality assertions are skipped (1e-6 relative is
 * below single precision for many of these problems); the reader is
 * still exercised on every file.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/lp.h"
#include "mvg/mps.h"

typedef struct ref { char name[32], file[64]; double opt; } ref;

static int load_refs(const char *dir, ref *r, int max)
{
    char path[1200], line[2048];
    FILE *f;
    int n = 0;
    snprintf(path, sizeof path, "%s/optimal_values.csv", dir);
    f = fopen(path, "r");
    if (!f) return -1;
    if (!fgets(line, sizeof line, f)) { fclose(f); return -1; }
    while (n < max && fgets(line, sizeof line, f)) {
        /* name,file,rows,cols,nnz,BR,netlib,objrhs,with_const,cplex,sha */
        char *fld[12];
        int k = 0;
        char *s = line;
        fld[k++] = s;
        while (*s && k < 12) { if (*s == ',') { *s = 0; fld[k++] = s + 1; } s++; }
        if (k < 10) continue;
        snprintf(r[n].name, sizeof r[n].name, "%.31s", fld[0]);
        snprintf(r[n].file, sizeof r[n].file, "%.63s", fld[1]);
        r[n].opt = *fld[9] ? strtod(fld[9], NULL) : strtod(fld[8], NULL);
        n++;
    }
    fclose(f);
    return n;
}

#ifndef MVG_REAL_FLOAT
/* Max violation of c = A^T y + z, of the rows and bounds, and of the dual
 * signs, each relative to the data's magnitude. */
static void check_solution(const mvg_lp_problem *p, const mvg_real *x,
                           const mvg_real *y, const mvg_real *z, double *pres,
                           double *dres, double *stat)
{
    int i, j, m = p->rows, n = p->cols;
    double pr = 0, dr = 0, st = 0, sgn = p->maximize ? -1 : 1;
    for (i = 0; i < m; i++) {
        double act = 0, amax = 1, lo = p->row_lo[i], up = p->row_up[i];
        for (j = 0; j < n; j++) {
            double a = p->A[(size_t)i * p->lda + j];
            act += a * x[j];
            if (fabs(a * x[j]) > amax) amax = fabs(a * x[j]);
        }
        if ((lo - act) / amax > pr) pr = (lo - act) / amax;
        if ((act - up) / amax > pr) pr = (act - up) / amax;
        /* a dual on an inactive side must vanish; the sign must match */
        {
            double yi = sgn * y[i], tol = 1e-6 * (1 + fabs(act));
            int at_lo = fabs(act - lo) <= tol, at_up = fabs(act - up) <= tol;
            double v = 0;
            if (!at_lo && !at_up) v = fabs(yi);
            else if (at_lo && !at_up && yi < 0) v = -yi;
            else if (at_up && !at_lo && yi > 0) v = yi;
            if (v > dr) dr = v;
        }
    }
    for (j = 0; j < n; j++) {
        double lo = p->col_lo[j], up = p->col_up[j], s = p->c[j], smax = 1 + fabs(p->c[j]);
        double zj = sgn * z[j], tol = 1e-6 * (1 + fabs(x[j])), v = 0;
        int at_lo = fabs(x[j] - lo) <= tol, at_up = fabs(x[j] - up) <= tol;
        if ((lo - x[j]) / (1 + fabs(lo)) > pr) pr = (lo - x[j]) / (1 + fabs(lo));
        if ((x[j] - up) / (1 + fabs(up)) > pr) pr = (x[j] - up) / (1 + fabs(up));
        for (i = 0; i < m; i++) {
            double t = p->A[(size_t)i * p->lda + j] * y[i];
            s -= t;
            if (fabs(t) > smax) smax = fabs(t);
        }
        if (fabs(s - z[j]) / smax > st) st = fabs(s - z[j]) / smax;
        if (!at_lo && !at_up) v = fabs(zj);
        else if (at_lo && !at_up && zj < 0) v = -zj;
        else if (at_up && !at_lo && zj > 0) v = zj;
        if (v > dr) dr = v;
    }
    *pres = pr; *dres = dr; *stat = st;
}
#endif

static void test_netlib(void **state)
{
    char dirbuf[512], path[1024], err[512];
    const char *dir = tu_data_dir("netlib-lp", dirbuf, sizeof dirbuf);
    ref refs[64];
    int n, k, failures = 0;
    (void)state;
    if (!dir) { skip(); return; }
    n = load_refs(dir, refs, 64);
    assert_int_equal(n, 21);
#ifdef MVG_REAL_FLOAT
    printf("[  SKIP    ] REAL=float: Netlib optimality to 1e-6 relative is below "
           "single precision; only reading the files\n");
#endif
    for (k = 0; k < n; k++) {
        mvg_mps mp;
        mvg_status st;
        snprintf(path, sizeof path, "%s/%s", dir, refs[k].file);
        st = mvg_mps_read(path, MVG_MPS_FREE, &mp, err, sizeof err);
        if (st != MVG_OK) print_error("%s\n", err);
        assert_ok(st);
        {
            /* the fixed-column reading must agree (no blanks in names) */
            mvg_mps fx;
            assert_ok(mvg_mps_read(path, MVG_MPS_FIXED, &fx, err, sizeof err));
            assert_int_equal(fx.lp.rows, mp.lp.rows);
            assert_int_equal(fx.lp.cols, mp.lp.cols);
            assert_true(memcmp(fx.A, mp.A, sizeof(mvg_real) * (size_t)mp.lp.rows * (size_t)mp.lp.cols) == 0);
            mvg_mps_free(&fx);
        }
#ifndef MVG_REAL_FLOAT
        {
            int m = mp.lp.rows, nc = mp.lp.cols;
            size_t need = mvg_lp_workspace(m, nc);
            tu_arena ta;
            mvg_real *x = malloc(sizeof(mvg_real) * (size_t)(nc + 1));
            mvg_real *y = malloc(sizeof(mvg_real) * (size_t)(m + 1));
            mvg_real *z = malloc(sizeof(mvg_real) * (size_t)(nc + 1));
            mvg_lp_report rep;
            double rel, pres, dres, stat;
            assert_non_null(x); assert_non_null(y); assert_non_null(z);
            tu_arena_open(&ta, need);
            st = mvg_lp_solve(&mp.lp, NULL, x, y, z, &rep, &ta.a);
            tu_arena_close(&ta, 0);
            rel = st == MVG_OK ? fabs((double)rep.objective - refs[k].opt) / fabs(refs[k].opt) : 1.0;
            if (st == MVG_OK) check_solution(&mp.lp, x, y, z, &pres, &dres, &stat);
            else pres = dres = stat = 1;
            printf("  %-9s %4d x %-4d %-12s iters %5d (ph1 %4d, bland %d)  obj % .10e  ref % .10e  rel %.1e  "
                   "pinf %.1e dinf %.1e stat %.1e\n",
                   refs[k].name, m, nc, mvg_status_name(st), rep.iterations, rep.phase1_iterations,
                   rep.bland_iterations, (double)rep.objective, refs[k].opt, rel, pres, dres, stat);
            if (st != MVG_OK || !(rel <= 1e-6) || !(pres <= 1e-9) || !(dres <= 1e-7) || !(stat <= 1e-9))
                failures++;
            free(x); free(y); free(z);
        }
#endif
        mvg_mps_free(&mp);
    }
    assert_int_equal(failures, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_netlib),
    };
    return cmocka_run_group_tests_name("netlib", tests, NULL, NULL);
}

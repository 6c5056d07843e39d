/* tests/test_netlib.c - the MPS reader (inline files, malformed input with
 * line numbers) and the 21 Netlib LP problems in ../shared/data/netlib-lp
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

/* ------------------------------------------------------------ the reader */

/* Every section and bound type, free format; the arrays are checked entry
 * by entry and the LP solved (the optimum worked out by hand below). */
static const char free_mps[] =
    "* a comment\n"
    "NAME          TINY\n"
    "OBJSENSE\n"
    "    MAX\n"
    "ROWS\n"
    " N  obj\n"
    " L  lim1\n"
    " G  lim2\n"
    " E  eq1\n"
    " E  eq2\n"
    " N  other\n"
    "COLUMNS\n"
    "    x1  obj  1  lim1  1\n"
    "    x1  eq1  1\n"
    "    x2  obj  2  lim2  1\n"
    "    x2  other 5\n"
    "    x3  obj  -1  eq2  1\n"
    "    x4  lim1  1\n"
    "    x5  obj  1  lim2  1\n"
    "    x6  eq1  1\n"
    "    x7  obj  0.5  eq2  1\n"
    "RHS\n"
    "    RHS  lim1  4  lim2  -1\n"
    "    RHS  eq1  2   obj  -3.5\n"
    "    RHS  eq2  1\n"
    "    OTHER  lim1  99\n"
    "RANGES\n"
    "    RNG  lim1  2.5  eq1  -1\n"
    "    RNG  eq2  2\n"
    "BOUNDS\n"
    " UP BND  x1  3\n"
    " LO BND  x2  -1\n"
    " UP BND  x2  1.5\n"
    " FX BND  x3  0.25\n"
    " FR BND  x4\n"
    " MI BND  x5\n"
    " UP BND  x5  -2\n"
    " BV BND  x6\n"
    " UP BND  x7  -1\n"
    " PL BND  x7\n"
    "ENDATA\n";

static void test_mps_free(void **state)
{
    mvg_mps mp;
    char err[256];
    const double inf = (double)MVG_LP_INF;
    (void)state;
    assert_ok(mvg_mps_parse(free_mps, sizeof free_mps - 1, "tiny", MVG_MPS_FREE, &mp, err, sizeof err));
    assert_string_equal(mp.name, "TINY");
    assert_string_equal(mp.obj_name, "obj");
    assert_int_equal(mp.lp.rows, 4);
    assert_int_equal(mp.lp.cols, 7);
    assert_int_equal(mp.lp.maximize, 1);
    assert_string_equal(mp.row_names[3], "eq2");
    assert_string_equal(mp.col_names[6], "x7");
    assert_near(mp.lp.obj_offset, 3.5, 0);          /* RHS on obj = -constant */
    assert_near(mp.c[0], 1, 0); assert_near(mp.c[2], -1, 0); assert_near(mp.c[3], 0, 0);
    assert_near(mp.A[0 * 7 + 0], 1, 0); assert_near(mp.A[0 * 7 + 3], 1, 0);
    assert_near(mp.A[2 * 7 + 5], 1, 0); assert_near(mp.A[1 * 7 + 1], 1, 0);
    /* lim1: L 4 range 2.5 -> [1.5, 4]; lim2: G -1 -> [-1, inf);
     * eq1: E 2 range -1 -> [1, 2]; eq2: E 1 range 2 -> [1, 3]; OTHER set ignored */
    assert_near(mp.row_lo[0], 1.5, 0); assert_near(mp.row_up[0], 4, 0);
    assert_near(mp.row_lo[1], -1, 0); assert_true((double)mp.row_up[1] == inf);
    assert_near(mp.row_lo[2], 1, 0); assert_near(mp.row_up[2], 2, 0);
    assert_near(mp.row_lo[3], 1, 0); assert_near(mp.row_up[3], 3, 0);
    assert_near(mp.col_lo[0], 0, 0); assert_near(mp.col_up[0], 3, 0);
    assert_near(mp.col_lo[1], -1, 0); assert_near(mp.col_up[1], 1.5, 0);
    assert_near(mp.col_lo[2], 0.25, 0); assert_near(mp.col_up[2], 0.25, 0);
    assert_true((double)mp.col_lo[3] == -inf && (double)mp.col_up[3] == inf);
    assert_true((double)mp.col_lo[4] == -inf); assert_near(mp.col_up[4], -2, 0);
    assert_near(mp.col_lo[5], 0, 0); assert_near(mp.col_up[5], 1, 0);
    /* UP -1 with lower 0 -> lower -inf, then PL removes the upper bound */
    assert_true((double)mp.col_lo[6] == -inf && (double)mp.col_up[6] == inf);
    {
        /* max x1 + 2 x2 - x3 + x5 + 0.5 x7 + 3.5 with x5 + x2 >= -1 (x5 <= -2),
         * x7 = eq2 - x3 in [0.75, 2.75], x1 + x6 in [1, 2], x1 + x4 in [1.5, 4]:
         * x1 = 2 (x6 = 0), x2 = 1.5, x3 = 0.25, x5 = -2, x7 = 2.75:
         * 2 + 3 - 0.25 - 2 + 1.375 + 3.5 = 7.625 */
        size_t need = mvg_lp_workspace(mp.lp.rows, mp.lp.cols);
        tu_arena ta;
        mvg_real x[7];
        mvg_lp_report rep;
        tu_arena_open(&ta, need);
        assert_ok(mvg_lp_solve(&mp.lp, NULL, x, NULL, NULL, &rep, &ta.a));
        tu_arena_close(&ta, 0);
        assert_near(rep.objective, 7.625, TOL(100));
        assert_near(x[0], 2, TOL(100));
        assert_near(x[6], 2.75, TOL(100));
    }
    mvg_mps_free(&mp);
    mvg_mps_free(&mp);                               /* idempotent */
}

/* Fixed format: names with blanks, fields by column, no RHS set name. */
static void test_mps_fixed(void **state)
{
    static const char fixed[] =
        "NAME          FIX\n"
        "ROWS\n"
        " N  COST\n"
        " G  ROW A\n"
        " L  ROW B\n"
        "COLUMNS\n"
        "    X ONE     COST      1.0            ROW A     1.0\n"
        "    X ONE     ROW B     1.0\n"
        "    X TWO     COST      2.0            ROW A     1.0\n"
        "RHS\n"
        "              ROW A     2.0            ROW B     1.5\n"
        "BOUNDS\n"
        " UP BND       X TWO     5.0\n"
        "ENDATA\n";
    mvg_mps mp;
    char err[256];
    (void)state;
    assert_ok(mvg_mps_parse(fixed, sizeof fixed - 1, "fix", MVG_MPS_FIXED, &mp, err, sizeof err));
    assert_int_equal(mp.lp.rows, 2);
    assert_int_equal(mp.lp.cols, 2);
    assert_string_equal(mp.row_names[0], "ROW A");
    assert_string_equal(mp.col_names[1], "X TWO");
    assert_near(mp.row_lo[0], 2, 0);
    assert_near(mp.row_up[1], 1.5, 0);
    assert_near(mp.col_up[1], 5, 0);
    assert_near(mp.A[1 * 2 + 0], 1, 0);
    mvg_mps_free(&mp);
    /* read as free MPS the blanks split the names: a clear error */
    assert_status(mvg_mps_parse(fixed, sizeof fixed - 1, "fix", MVG_MPS_FREE, &mp, err, sizeof err),
                  MVG_EPARSE);
    assert_non_null(strstr(err, "fix:4:"));
    assert_null(mp.A);
}

/* Malformed files: the status, and the line number in the message. */
static void test_mps_errors(void **state)
{
    static const struct { const char *text; int line; const char *what; } bad[] = {
        {"NAME X\nROWS\n N obj\n L r1\nCOLUMNS\n x obj 1 r9 2\nENDATA\n", 6, "unknown row"},
        {"NAME X\nROWS\n N obj\n L r1\nCOLUMNS\n x obj 1 r1 2..5\nENDATA\n", 6, "bad coefficient"},
        {"NAME X\nROWS\n N obj\n Q r1\nENDATA\n", 4, "unknown row type"},
        {"NAME X\nROWS\n N obj\n L r1\nCOLUMNS\n x obj 1\nRHS\n rhs r1 1\nBOUNDS\n XX b x 1\nENDATA\n", 10, "unknown bound type"},
        {"NAME X\nROWS\n N obj\n L r1\nCOLUMNS\n x obj 1\nBOUNDS\n UP b y 1\nENDATA\n", 8, "unknown column"},
        {"NAME X\nROWS\n N obj\nCOLUMNS\n x obj 1\n", 6, "missing ENDATA"},
        {"NAME X\nROWS\n L r1\nCOLUMNS\n x r1 1\nENDATA\n", 6, "no objective"},
        {"NAME X\nROWS\n N obj\nFOO\nENDATA\n", 4, "unknown section"},
        {"NAME X\nROWS\n N obj\n L obj\nENDATA\n", 4, "duplicate row"},
        {"NAME X\nROWS\n N obj\n L r\nCOLUMNS\n x obj 1\n y obj 1\n x r 1\nENDATA\n", 8, "continues"},
        {"NAME X\nROWS\n N obj\n L r\nCOLUMNS\n x obj 1\nBOUNDS\n UP b x\nENDATA\n", 8, "bad bound value"},
        {"NAME X\nROWS\n N obj\n L r\nCOLUMNS\n x obj 1\nBOUNDS\n UP x\nENDATA\n", 8, "needs a value"},
        {"NAME X\nROWS\n N obj\n L r\nCOLUMNS\n x obj 1\nRHS\n rhs r 1e400x\nENDATA\n", 8, "bad value"},
    };
    size_t k;
    char err[256], want[32];
    mvg_mps mp;
    (void)state;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        mvg_status st = mvg_mps_parse(bad[k].text, strlen(bad[k].text), "bad.mps", MVG_MPS_FREE,
                                      &mp, err, sizeof err);
        if (st != MVG_EPARSE || !strstr(err, bad[k].what)) print_error("case %d: %s\n", (int)k, err);
        assert_status(st, MVG_EPARSE);
        snprintf(want, sizeof want, "bad.mps:%d: ", bad[k].line);
        if (strncmp(err, want, strlen(want)) != 0) print_error("case %d: '%s' lacks '%s'\n", (int)k, err, want);
        assert_true(strncmp(err, want, strlen(want)) == 0);
        assert_non_null(strstr(err, bad[k].what));
        assert_null(mp.A);
    }
    assert_status(mvg_mps_read("/nonexistent/x.mps", MVG_MPS_FREE, &mp, err, sizeof err), MVG_EIO);
    assert_non_null(strstr(err, "cannot open"));
    assert_status(mvg_mps_read(NULL, MVG_MPS_FREE, &mp, err, sizeof err), MVG_EINVAL);
    assert_status(mvg_mps_parse("x", 1, "s", (mvg_mps_format)7, &mp, err, sizeof err), MVG_EINVAL);
    mvg_mps_free(NULL);
}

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
        cmocka_unit_test(test_mps_free),
        cmocka_unit_test(test_mps_fixed),
        cmocka_unit_test(test_mps_errors),
        cmocka_unit_test(test_netlib),
    };
    return cmocka_run_group_tests_name("netlib", tests, NULL, NULL);
}

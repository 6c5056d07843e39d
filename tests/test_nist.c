/* tests/test_nist.c - the NIST StRD nonlinear regression suite: reader,
 * models, and the digits mvg_lm_solve matches from both starts. */
#define _POSIX_C_SOURCE 200809L  /* mkdtemp */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "mvg/lm.h"
#include "mvg/nist.h"
#include <unistd.h>

#define NIST_ARENA (1u << 20)

/* Starts from which LM in double does not reach the certified minimum.
 * Each was checked by hand: the solve ends at a stationary point with a
 * larger RSS, not at the certified one with fewer digits. */
static const struct { const char *name; int start; const char *reason; } exceptions[] = {
    {"MGH17", 1, "the first steps send b4 to ~4e8, where exp(-x b4) underflows to 0: the "
                 "model loses a term and LM stops on that plateau (RSS 1.1 vs 5.5e-5)"},
    {"BoxBOD", 1, "the first step sends b2 to ~1e2 and then ~1e47, exp(-b2 x) = 0: the model "
                  "is the constant b1 = mean(y), a plateau (RSS 9771.5 vs 1168.0)"},
};

static const char *exception_reason(const char *name, int start)
{
    size_t i;
    for (i = 0; i < sizeof exceptions / sizeof exceptions[0]; i++)
        if (exceptions[i].start == start && strcmp(exceptions[i].name, name) == 0)
            return exceptions[i].reason;
    return NULL;
}

static const char *nist_dir(char *buf, size_t len)
{
    return tu_data_dir("nist-strd", buf, len);
}

/* NIST: run to working precision (all tolerances 0, generous iteration
 * limit); a trial step that overflows the model is a rejected step. */
static void nist_options(mvg_lm_options *o)
{
    mvg_lm_options_default(o);
    o->xtol = o->ftol = o->gtol = 0;
    o->max_iter = 10000;
    o->nonfinite_retry = 1;
}

static double rss_at(const mvg_nist_problem *p, const mvg_real *b)
{
    mvg_real f[256];
    double s = 0;
    int i;
    assert_true(p->n_obs <= 256);
    mvg_nist_model(p, b, f, NULL);
    for (i = 0; i < p->n_obs; i++) s += ((double)p->y[i] - (double)f[i]) * ((double)p->y[i] - (double)f[i]);
    return s;
}

static void test_reader(void **state)
{
    char dir[512];
    mvg_nist_problem p;
    FILE *f;
    char path[1100];
    (void)state;
    assert_null(mvg_nist_name(-1));
    assert_null(mvg_nist_name(MVG_NIST_COUNT));
    assert_string_equal(mvg_nist_name(0), "Misra1a");
    assert_status(mvg_nist_load(NULL, "Misra1a", &p), MVG_EINVAL);
    assert_status(mvg_nist_load(".", "NoSuchSet", &p), MVG_EINVAL);
    assert_status(mvg_nist_load("/nonexistent-dir", "Misra1a", &p), MVG_EIO);
    /* a truncated file: MVG_EPARSE, nothing allocated */
    {
        char tmp[] = "/tmp/mvg-nist-XXXXXX";
        assert_non_null(mkdtemp(tmp));
        snprintf(path, sizeof path, "%s/Misra1a.dat", tmp);
        f = fopen(path, "w");
        assert_non_null(f);
        fprintf(f, "NIST/ITL StRD\nDataset Name:  Misra1a\n"
                   "               Starting Values   (lines 5 to 6)\n"
                   "               Data              (lines 9 to 10)\n"
                   "  b1 =   500  250  2.3894212918E+02  2.7070075241E+00\n"
                   "  b2 =   0.0001  0.0005  x  7.2668688436E-06\n");
        fclose(f);
        assert_status(mvg_nist_load(tmp, "Misra1a", &p), MVG_EPARSE);
        assert_null(p.y);
        assert_null(p.x);
        remove(path);
        rmdir(tmp);
    }
    if (!nist_dir(dir, sizeof dir)) return;
    assert_ok(mvg_nist_load(dir, "Misra1a", &p));
    assert_int_equal(p.n_params, 2);
    assert_int_equal(p.n_obs, 14);
    assert_int_equal(p.dof, 12);
    assert_string_equal(p.difficulty, "Lower");
    assert_near(p.start[0][0], 500, 0);
    assert_near(p.start[1][1], 0.0005, 0);
    assert_near(p.certified[0], 2.3894212918E+02, 0);
    assert_near(p.certified_sd[1], 7.2668688436E-06, 0);
    assert_near(p.certified_rss, 1.2455138894E-01, 0);
    assert_near(p.y[0], 10.07, TOL(10) * 10.07);
    assert_near(p.x[13], 760.0, TOL(10) * 760);     /* last data line */
    mvg_nist_free(&p);
    assert_ok(mvg_nist_load(dir, "Nelson", &p));
    assert_int_equal(p.n_x, 2);
    assert_near(p.y[0], log(15.00), TOL(10) * 3);     /* the model is for log[y] */
    mvg_nist_free(&p);
    assert_near(mvg_nist_lre(1.0000001, 1.0), 7.0, 1e-6);
    assert_near(mvg_nist_lre(2.0, 2.0), 11.0, 0);
    assert_near(mvg_nist_lre(NAN, 2.0), 0.0, 0);
    assert_near(mvg_nist_lre(5.0, 1.0), 0.0, 0);
}

/* Every model: the RSS at the certified parameters is the certified RSS,
 * and the analytic Jacobian agrees with central differences. */
static void test_models(void **state)
{
    char dir[512];
    static unsigned char buf[NIST_ARENA];
    mvg_arena a;
    int i, k, j;
    /* a wrong entry scores ~1e-2 (mvg/lm.h); central differences of the right one
     * stay below 1e-5 in double (worst: Eckerle4's b3, 2e-7) and below 1e-2
     * in float (worst: ENSO, 4e-3), except Eckerle4 in float, skipped */
    int dbl = sizeof(mvg_real) == sizeof(double);
    double jtol = dbl ? 1e-5 : 1e-2;
    double worst = 0;
    (void)state;
    if (!nist_dir(dir, sizeof dir)) return;
    mvg_arena_init(&a, buf, sizeof buf);
    for (i = 0; i < MVG_NIST_COUNT; i++) {
        mvg_nist_problem p;
        mvg_lm_problem lp;
        mvg_real b[MVG_NIST_MAX_PARAMS];
        double rss;
        assert_ok(mvg_nist_load(dir, mvg_nist_name(i), &p));
        /* Rat43.dat says 9 degrees of freedom for 15 observations and 4
         * parameters, a typo: its residual SD 28.262 is sqrt(RSS / 11) */
        if (strcmp(p.name, "Rat43") != 0) assert_int_equal(p.dof, p.n_obs - p.n_params);
        mvg_nist_lm_problem(&p, &lp);
        for (j = 0; j < p.n_params; j++) b[j] = (mvg_real)p.certified[j];
        rss = rss_at(&p, b);
        if (sizeof(mvg_real) == sizeof(double)) {
            if (strcmp(p.name, "Lanczos1") == 0)
                /* exact data, certified RSS 1.4e-25: the 11-digit parameters
                 * leave residuals of ~1e-11 relative (README) */
                assert_le(rss, p.n_obs * 1e-20);
            else
                assert_near(rss, p.certified_rss, 1e-9 * p.certified_rss);
        }
        if (!dbl && strcmp(p.name, "Eckerle4") == 0) {
            printf("  Eckerle4 Jacobian check skipped in float: the relative step "
                   "cbrt(eps) |b3| = 2.2 is half the peak width b2, so the central "
                   "difference itself is off by ~10%%\n");
            mvg_nist_free(&p);
            continue;
        }
        for (k = 0; k < 3; k++) {
            mvg_real err = -1;
            int row, col;
            for (j = 0; j < p.n_params; j++)
                b[j] = (mvg_real)(k < 2 ? p.start[k][j] : p.certified[j]);
            assert_ok(mvg_lm_check_jacobian(&lp, b, &err, &row, &col, &a));
            if (!((double)err <= jtol))
                print_error("%s point %d: Jacobian entry (%d, %d) off by %g\n", p.name, k, row, col,
                            (double)err);
            assert_le(err, jtol);
            if (err > worst) worst = err;
        }
        mvg_nist_free(&p);
    }
    printf("  worst Jacobian check error %.2g (bound %.2g)\n", worst, jtol);
}

/* The suite proper: digits matched from both starts. */
static void test_digits(void **state)
{
    char dir[512];
    static unsigned char buf[NIST_ARENA];
    mvg_arena a;
    mvg_lm_options o;
    int i, k, j, good = 0, solved = 0, exc = 0;
    (void)state;
    if (!nist_dir(dir, sizeof dir)) return;
    if (sizeof(mvg_real) != sizeof(double)) {
        printf("[  SKIP    ] NIST digit assertions need double precision: the certified values "
               "carry 11 digits and several problems (Lanczos, MGH09, ENSO) are beyond float's "
               "7; the models and Jacobians are still checked\n");
        return;
    }
    mvg_arena_init(&a, buf, sizeof buf);
    nist_options(&o);
    printf("  %-9s %8s %8s %8s\n", "problem", "start 1", "start 2", "sd LRE");
    for (i = 0; i < MVG_NIST_COUNT; i++) {
        mvg_nist_problem p;
        mvg_lm_problem lp;
        double lre[2], sd_lre = 11;
        int any = 0;
        assert_ok(mvg_nist_load(dir, mvg_nist_name(i), &p));
        mvg_nist_lm_problem(&p, &lp);
        for (k = 0; k < 2; k++) {
            mvg_real b[MVG_NIST_MAX_PARAMS], cov[MVG_NIST_MAX_PARAMS * MVG_NIST_MAX_PARAMS];
            mvg_lm_report r;
            mvg_status st;
            const char *why = exception_reason(p.name, k + 1);
            for (j = 0; j < p.n_params; j++) b[j] = (mvg_real)p.start[k][j];
            st = mvg_lm_solve(&lp, &o, b, &r, &a);
            assert_int_equal(a.used, 0);
            lre[k] = st == MVG_OK ? mvg_nist_min_lre(&p, b) : 0;
            if (why) {
                exc++;
                if (lre[k] >= 6)
                    printf("  note: %s start %d now matches %.1f digits (listed exception)\n",
                           p.name, k + 1, lre[k]);
                continue;
            }
            if (lre[k] < 6)
                print_error("%s start %d: %s, %s, %.1f digits after %d iterations\n", p.name, k + 1,
                            mvg_status_name(st), mvg_lm_termination_name(r.termination), lre[k],
                            r.iterations);
            assert_ok(st);
            assert_true(lre[k] >= 6);
            /* the RSS itself, and the cost the report gives */
            assert_near(r.final_cost, p.certified_rss,
                        strcmp(p.name, "Lanczos1") == 0 ? 1e-24 : 1e-9 * p.certified_rss);
            assert_near(r.final_cost, rss_at(&p, b), 1e-12 * p.certified_rss + 1e-30);
            /* certified standard deviations: sqrt(diag(cov)) */
            assert_ok(mvg_lm_covariance(&lp, NULL, b, MVG_LM_COV_RESIDUAL, cov, p.n_params, NULL, &a));
            for (j = 0; j < p.n_params; j++) {
                double l = mvg_nist_lre(sqrt((double)cov[j * p.n_params + j]), p.certified_sd[j]);
                if (l < sd_lre) sd_lre = l;
            }
            good++;
            any = 1;
        }
        solved += any;
        printf("  %-9s %8.1f %8.1f %8.1f\n", p.name, lre[0], lre[1], sd_lre);
        /* standard deviations: at least 4 digits, except Lanczos1, whose
         * residuals (RSS 1.4e-25) are rounding noise in double, and so are
         * s^2 and the standard deviations built on it */
        if (strcmp(p.name, "Lanczos1") != 0) assert_true(sd_lre >= 4);
        mvg_nist_free(&p);
    }
    for (i = 0; i < (int)(sizeof exceptions / sizeof exceptions[0]); i++)
        printf("  exception: %s start %d: %s\n", exceptions[i].name, exceptions[i].start,
               exceptions[i].reason);
    printf("  NIST StRD: %d/%d starts with >= 6 digits (%d listed exceptions); %d/%d problems\n",
           good, 2 * MVG_NIST_COUNT, exc, solved, MVG_NIST_COUNT);
    assert_int_equal(good + exc, 2 * MVG_NIST_COUNT);
    assert_int_equal(solved, MVG_NIST_COUNT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reader),
        cmocka_unit_test(test_models),
        cmocka_unit_test(test_digits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

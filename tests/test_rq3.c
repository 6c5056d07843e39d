/* tests/test_rq3.c - mvg_rq's 3 x 3 path (src/linalg/qr.c: mvg_rq3, the RQ of
 * every camera in stage 5's objective).  It must be the general Householder
 * arithmetic to the last bit: A = R Q is computed as the QR of A^T E
 * (E = exchange matrix), A^T E = Q0 R0, R = E R0^T E, Q = E Q0^T, signs
 * fixed so that diag R > 0.  mvg_qr (the general kernel, untouched by the
 * 3 x 3 path) applied to A^T E gives Q0 and R0 with the same sign fix
 * (r_jj >= 0), so R[i][j] = R0[2-j][2-i] and Q[i][j] = Q0[j][2-i] must hold
 * bit for bit, and the singularity rule of qr.h (some |r_kk| <= 3 eps
 * max|a_ij|) must decide the same way.  Then the hard cases: rank
 * deficient, zero rows, negative determinant, NaN/Inf, extreme scales
 * (the scaled norm and hypot paths), aliasing, strides, the workspace. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "tu_linalg.h"
#include "mvg/qr.h"

#ifdef MVG_REAL_FLOAT
#define BIG_E 110
#else
#define BIG_E 900
#endif

static int same_bits(mvg_real a, mvg_real b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* The reference by the general QR; returns 1 when mvg_rq must report
 * MVG_ESINGULAR. */
static int rq_reference(const mvg_real *A, int lda, mvg_real R[9], mvg_real Q[9])
{
    mvg_real W[9], Q0[9], R0[9], amax = 0, mn;
    int i, j;
    tu_arena t;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            W[3 * i + j] = A[(size_t)(2 - j) * lda + i];
            if (MVG_M(fabs)(W[3 * i + j]) > amax) amax = MVG_M(fabs)(W[3 * i + j]);
        }
    tu_arena_open(&t, mvg_qr_workspace(3, 3));
    assert_ok(mvg_qr(3, 3, W, 3, Q0, 3, R0, 3, &t.a));
    tu_arena_close(&t, 0);
    mn = R0[0];
    if (R0[4] < mn) mn = R0[4];
    if (R0[8] < mn) mn = R0[8];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            R[3 * i + j] = j < i ? MVG_R(0.0) : R0[3 * (2 - j) + 2 - i];
            Q[3 * i + j] = Q0[3 * j + 2 - i];
        }
    return mn <= (mvg_real)3 * MVG_EPS * amax;
}

/* mvg_rq(3) on A (leading dimension lda) against the reference: the same
 * status, the same bits, outputs untouched when singular, A untouched, the
 * arena given back.  Returns 1 when the call succeeded. */
static int check_rq3(const mvg_real *A, int lda)
{
    mvg_real Rr[9], Qr[9], R[9], Q[9], Ac[15], R2[9], R3[9], Q3[9];
    int sing = rq_reference(A, lda, Rr, Qr), i;
    mvg_status st;
    tu_arena t;
    memcpy(Ac, A, sizeof(mvg_real) * (size_t)(2 * lda + 3));
    tu_fill(R, 9, 7);
    tu_fill(Q, 9, 7);
    tu_arena_open(&t, mvg_rq_workspace(3));
    st = mvg_rq(3, A, lda, R, 3, Q, 3, &t.a);
    assert_memory_equal(A, Ac, sizeof(mvg_real) * (size_t)(2 * lda + 3));
    /* the entry of its own (mvg_rq3, what stage 5 calls): the same status
     * and bits, A untouched */
    tu_fill(R3, 9, 7);
    tu_fill(Q3, 9, 7);
    assert_status(mvg_rq3(A, lda, R3, 3, Q3, 3, &t.a), st);
    assert_memory_equal(A, Ac, sizeof(mvg_real) * (size_t)(2 * lda + 3));
    assert_memory_equal(R3, R, sizeof R);
    assert_memory_equal(Q3, Q, sizeof Q);
    if (sing) {
        assert_status(st, MVG_ESINGULAR);
        assert_true(tu_all_equal(R, 9, 7));
        assert_true(tu_all_equal(Q, 9, 7));
        tu_arena_close(&t, 0);
        return 0;
    }
    assert_ok(st);
    for (i = 0; i < 9; i++) {
        assert_true(same_bits(R[i], Rr[i]));
        assert_true(same_bits(Q[i], Qr[i]));
    }
    for (i = 0; i < 3; i++) assert_true(R[4 * i] > 0);
    /* R alone (the stage-5 call: Q = NULL) gives the same R */
    tu_fill(R2, 9, 7);
    assert_ok(mvg_rq(3, A, lda, R2, 3, NULL, 3, &t.a));
    assert_memory_equal(R2, R, sizeof R);
    tu_arena_close(&t, 0);
    return 1;
}

static void test_rq3_bits_random(void **state)
{
    mvg_rng r;
    mvg_real A[15];
    int k, ld, ok = 0;
    (void)state;
    mvg_rng_seed(&r, 2212);
    for (k = 0; k < 3000; k++) {
        ld = 3 + k % 3;                        /* strides 3, 4, 5 */
        tu_rand_mat(&r, 3, ld, A, ld);
        if (k % 7 == 1) {                      /* a camera-like M = K R */
            int j;
            for (j = 0; j < 3; j++) {
                A[j] *= MVG_R(800.0);
                A[ld + j] *= MVG_R(800.0);
            }
        }
        ok += check_rq3(A, ld);
    }
    assert_int_equal(ok, 3000);                /* random matrices are regular */
}

/* Entries near the ends of the exponent range: the squares in the
 * reflector's norm overflow or underflow (mvg__norm2_block's scaled path,
 * mvg_hypot's scaling), and rows of very different sizes. */
static void test_rq3_bits_scales(void **state)
{
    mvg_rng r;
    mvg_real A[9];
    int k, i, ok = 0;
    (void)state;
    mvg_rng_seed(&r, 77);
    for (k = 0; k < 600; k++) {
        int e = (k % 3 == 0) ? BIG_E : (k % 3 == 1) ? -BIG_E : 0;
        tu_rand_mat(&r, 3, 3, A, 3);
        for (i = 0; i < 9; i++) A[i] = mvg_ldexp(A[i], e);
        if (k % 5 == 2)                        /* rows 2^-10 and 2^10 apart */
            for (i = 0; i < 3; i++) {
                A[i] = mvg_ldexp(A[i], -10);
                A[6 + i] = mvg_ldexp(A[6 + i], 10);
            }
        ok += check_rq3(A, 3);
    }
    /* not a vacuous comparison: most of these stay regular (the rows far
     * apart make a few singular by the rule, relative to max |a_ij|) */
    assert_true(ok > 540);
}

/* Rank-deficient and zero-row inputs must be MVG_ESINGULAR (outputs
 * untouched, check_rq3); near-singular ones decide by the stated rule. */
static void test_rq3_singular(void **state)
{
    mvg_real A[9];
    mvg_rng r;
    int k, i, row;
    (void)state;
    for (row = 0; row < 3; row++) {            /* a zero row */
        const mvg_real B[9] = {2, -1, 3, 4, 5, -6, 7, 8, 10};
        memcpy(A, B, sizeof A);
        for (i = 0; i < 3; i++) A[3 * row + i] = 0;
        assert_int_equal(check_rq3(A, 3), 0);
    }
    {                                          /* rank 2: row 2 = row 0 + row 1 */
        const mvg_real B[9] = {1, 2, 3, 4, 5, 6, 5, 7, 9};
        assert_int_equal(check_rq3(B, 3), 0);
    }
    {                                          /* rank 1 */
        const mvg_real B[9] = {1, 2, 3, 2, 4, 6, -1, -2, -3};
        assert_int_equal(check_rq3(B, 3), 0);
    }
    {                                          /* all zero */
        const mvg_real B[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        assert_int_equal(check_rq3(B, 3), 0);
    }
    /* rank 2 plus a perturbation of t eps: both sides of the threshold,
     * the status always as the rule says (check_rq3 asserts it) */
    mvg_rng_seed(&r, 5);
    for (k = 0; k < 400; k++) {
        mvg_real t = (mvg_real)(k % 20) * MVG_R(0.5);
        tu_rand_mat(&r, 2, 3, A, 3);
        for (i = 0; i < 3; i++)
            A[6 + i] = A[i] - MVG_R(0.5) * A[3 + i] +
                       t * MVG_EPS * mvg_rng_range(&r, MVG_R(-1.0), MVG_R(1.0));
        (void)check_rq3(A, 3);
    }
}

/* det Q = sign det A for both signs; R Q = A. */
static void test_rq3_sign(void **state)
{
    mvg_rng r;
    mvg_real A[9], R[9], Q[9];
    int k, i;
    tu_arena t;
    (void)state;
    mvg_rng_seed(&r, 9);
    tu_arena_open(&t, mvg_rq_workspace(3));
    for (k = 0; k < 200; k++) {
        double da, dq;
        tu_rand_mat(&r, 3, 3, A, 3);
        if (k % 2) for (i = 0; i < 3; i++) A[i] = -A[i];
        da = tu_det(3, A, 3);
        assert_ok(mvg_rq(3, A, 3, R, 3, Q, 3, &t.a));
        dq = tu_det(3, Q, 3);
        assert_near(fabs(dq), 1.0, TOL(64));
        assert_true((dq > 0) == (da > 0));
        assert_le(tu_prod_resid(3, 3, 3, R, 3, 0, Q, 3, 0, A, 3), TOL(32) * tu_fro(3, 3, A, 3));
        assert_le(tu_orth_err(3, 3, Q, 3), TOL(32));
    }
    tu_arena_close(&t, 0);
}

/* NaN or Inf anywhere: MVG_EINVAL, outputs untouched; bad arguments. */
static void test_rq3_invalid(void **state)
{
    const mvg_real B[9] = {2, -1, 3, 4, 5, -6, 7, 8, 10};
    mvg_real A[9], R[9], Q[9];
    int i, v;
    tu_arena t;
    (void)state;
    tu_arena_open(&t, mvg_rq_workspace(3));
    for (v = 0; v < 2; v++)
        for (i = 0; i < 9; i++) {
            memcpy(A, B, sizeof A);
            A[i] = v ? MVG_M(nan)("") : MVG_REAL_MAX * 2;
            tu_fill(R, 9, 3);
            tu_fill(Q, 9, 3);
            assert_status(mvg_rq(3, A, 3, R, 3, Q, 3, &t.a), MVG_EINVAL);
            assert_true(tu_all_equal(R, 9, 3));
            assert_true(tu_all_equal(Q, 9, 3));
        }
    assert_status(mvg_rq(3, B, 2, R, 3, Q, 3, &t.a), MVG_EINVAL);    /* lda < 3 */
    assert_status(mvg_rq(3, B, 3, R, 2, Q, 3, &t.a), MVG_EINVAL);    /* ldr < 3 */
    assert_status(mvg_rq(3, B, 3, R, 3, Q, 2, &t.a), MVG_EINVAL);    /* ldq < 3 */
    assert_status(mvg_rq(3, NULL, 3, R, 3, Q, 3, &t.a), MVG_EINVAL);
    assert_status(mvg_rq(3, B, 3, R, 3, Q, 3, NULL), MVG_EINVAL);
    assert_status(mvg_rq3(B, 2, R, 3, Q, 3, &t.a), MVG_EINVAL);
    assert_status(mvg_rq3(B, 3, R, 2, Q, 3, &t.a), MVG_EINVAL);
    assert_status(mvg_rq3(B, 3, R, 3, Q, 2, &t.a), MVG_EINVAL);
    assert_status(mvg_rq3(NULL, 3, R, 3, Q, 3, &t.a), MVG_EINVAL);
    assert_status(mvg_rq3(B, 3, R, 3, Q, 3, NULL), MVG_EINVAL);
    assert_true(tu_all_equal(R, 9, 3));
    assert_true(tu_all_equal(Q, 9, 3));
    tu_arena_close(&t, 0);
}

/* R or Q in A's storage gives the same bits as separate outputs. */
static void test_rq3_alias(void **state)
{
    const mvg_real B[9] = {3, -1, 2, 0.5, 4, -6, 7, 1, 10};
    mvg_real A[9], R[9], Q[9];
    tu_arena t;
    (void)state;
    tu_arena_open(&t, mvg_rq_workspace(3));
    assert_ok(mvg_rq(3, B, 3, R, 3, Q, 3, &t.a));
    memcpy(A, B, sizeof A);
    assert_ok(mvg_rq(3, A, 3, A, 3, NULL, 3, &t.a));
    assert_memory_equal(A, R, sizeof A);
    memcpy(A, B, sizeof A);
    assert_ok(mvg_rq(3, A, 3, NULL, 3, A, 3, &t.a));
    assert_memory_equal(A, Q, sizeof A);
    memcpy(A, B, sizeof A);
    tu_fill(R, 9, 0);
    assert_ok(mvg_rq(3, A, 3, R, 3, A, 3, &t.a));   /* Q over A, R apart */
    assert_memory_equal(A, Q, sizeof A);
    tu_arena_close(&t, 0);
}

typedef struct { const mvg_real *A; mvg_real *out; int want_q; } rq3_ctx;

static mvg_status call_rq3(void *ctx, mvg_arena *a)
{
    rq3_ctx *c = ctx;
    return mvg_rq(3, c->A, 3, c->out, 3, c->want_q ? c->out + 9 : NULL, 3, a);
}

static mvg_status call_rq3_direct(void *ctx, mvg_arena *a)
{
    rq3_ctx *c = ctx;
    return mvg_rq3(c->A, 3, c->out, 3, c->want_q ? c->out + 9 : NULL, 3, a);
}

/* The workspace rule holds on the 3 x 3 path too (also with Q = NULL):
 * every capacity below the query's is MVG_ENOMEM with outputs untouched,
 * one byte short of the usage fails. */
static void test_rq3_workspace(void **state)
{
    const mvg_real B[9] = {3, -1, 2, 0.5, 4, -6, 7, 1, 10};
    mvg_real out[18];
    rq3_ctx c = {B, out, 1};
    (void)state;
    tu_fill(out, 18, MVG_R(0.25));
    assert_true(tu_ws_sweep(call_rq3, &c, mvg_rq_workspace(3), out, 18) > 0);
    c.want_q = 0;
    assert_true(tu_ws_sweep(call_rq3, &c, mvg_rq_workspace(3), out, 18) > 0);
    /* mvg_rq3's own query is mvg_rq(3)'s, and its rule the same */
    assert_int_equal(mvg_rq3_workspace(), mvg_rq_workspace(3));
    assert_true(tu_ws_sweep(call_rq3_direct, &c, mvg_rq3_workspace(), out, 18) > 0);
    c.want_q = 1;
    assert_true(tu_ws_sweep(call_rq3_direct, &c, mvg_rq3_workspace(), out, 18) > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rq3_bits_random),
        cmocka_unit_test(test_rq3_bits_scales),
        cmocka_unit_test(test_rq3_singular),
        cmocka_unit_test(test_rq3_sign),
        cmocka_unit_test(test_rq3_invalid),
        cmocka_unit_test(test_rq3_alias),
        cmocka_unit_test(test_rq3_workspace),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

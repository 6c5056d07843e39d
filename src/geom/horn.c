/* src/geom/horn.c - Horn's absolute orientation with scale (unit
 * quaternions) and the RMS after alignment (Hartley §11). */
#include "mvg/horn.h"
#include "mvg/rotation.h"
#include "mvg/eig.h"
#include "mvg/mat3.h"
#include "geom_internal.h"
#include <string.h>

size_t mvg_horn_workspace(void)
{
    return mvg_eig_workspace(4);
}

static mvg_status check_sets(int n, const mvg_real *A, int ldA, const mvg_real *B, int ldB)
{
    if (mvg__geom_check_pts(n, 3, A, ldA) != MVG_OK || mvg__geom_check_pts(n, 3, B, ldB) != MVG_OK)
        return MVG_EINVAL;
    return MVG_OK;
}

/* The supported range (issue 19 item 5): every sum below runs on the
 * scaled sets 2^-ea A and 2^-eb B, 2^ea and 2^eb near max |A| and max |B|,
 * so no square overflows or underflows for finite input of any magnitude;
 * s, t and the rms are scaled back at the end.  Powers of two scale each
 * rounding exactly, so in the normal range the results are those of the
 * unscaled arithmetic.  *sc = 2^-e, finite (e clamped for subnormal
 * sets). */
static int set_exponent(int n, const mvg_real *A, int ld, mvg_real *sc)
{
    mvg_real big = 0;
    int i, k, e = 0;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) big = MVG_M(fmax)(big, MVG_M(fabs)(A[(size_t)i * ld + k]));
    if (big > 0) (void)mvg_frexp(big, &e);
    while (!(mvg_ldexp(MVG_R(1.0), -e) <= MVG_REAL_MAX)) e++;
    *sc = mvg_ldexp(MVG_R(1.0), -e);
    return e;
}

static void centroid(int n, const mvg_real *A, int ld, mvg_real sc, mvg_real c[3])
{
    int i, k;
    c[0] = c[1] = c[2] = 0;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) c[k] += sc * A[(size_t)i * ld + k];
    for (k = 0; k < 3; k++) c[k] /= (mvg_real)n;
}

/* Sum of squared residuals of B - (s R A + t), on the scaled sets. */
static mvg_real sse(int n, const mvg_real *A, int ldA, mvg_real sa, const mvg_real *B,
                    int ldB, mvg_real sb, const mvg_real R[9], const mvg_real t[3], mvg_real s)
{
    mvg_real acc = 0;
    int i, k;
    for (i = 0; i < n; i++) {
        const mvg_real *a0 = A + (size_t)i * ldA, *b = B + (size_t)i * ldB;
        mvg_real a[3];
        for (k = 0; k < 3; k++) a[k] = sa * a0[k];
        for (k = 0; k < 3; k++) {
            mvg_real e = sb * b[k] - (s * (R[3 * k] * a[0] + R[3 * k + 1] * a[1] +
                                           R[3 * k + 2] * a[2]) + t[k]);
            acc += e * e;
        }
    }
    return acc;
}

/* Proper rotation R of the (optionally x-mirrored) centred A onto B, and
 * the scale; mirror = -1 negates a'_x. */
static mvg_status horn_core(int n, const mvg_real *A, int ldA, mvg_real sa, const mvg_real *B,
                            int ldB, mvg_real sb, const mvg_real ca[3], const mvg_real cb[3],
                            mvg_real mirror,
                            int with_scale, mvg_real R[9], mvg_real *s, mvg_arena *ws)
{
    mvg_real M[9], N[16], w[4], V[16], q[4], saa = 0, sab = 0, sbb = 0;
    mvg_status st;
    int i, j, k;
    memset(M, 0, sizeof M);
    for (i = 0; i < n; i++) {
        mvg_real a[3], b[3];
        for (k = 0; k < 3; k++) {
            a[k] = sa * A[(size_t)i * ldA + k] - ca[k];
            b[k] = sb * B[(size_t)i * ldB + k] - cb[k];
        }
        a[0] *= mirror;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) M[3 * j + k] += a[j] * b[k];   /* S_jk */
        saa += mvg_dot3(a, a);
        sbb += mvg_dot3(b, b);
    }
    if (!(saa > 0) || !(sbb > 0)) return MVG_EDEGENERATE;
    /* Horn (1987) eq. for N from S_xy = sum a'_x b'_y */
    N[0] = M[0] + M[4] + M[8];
    N[1] = N[4] = M[5] - M[7];
    N[2] = N[8] = M[6] - M[2];
    N[3] = N[12] = M[1] - M[3];
    N[5] = M[0] - M[4] - M[8];
    N[6] = N[9] = M[1] + M[3];
    N[7] = N[13] = M[6] + M[2];
    N[10] = -M[0] + M[4] - M[8];
    N[11] = N[14] = M[5] + M[7];
    N[15] = -M[0] - M[4] + M[8];
    st = mvg_eig_jacobi(4, N, 4, w, V, 4, NULL, ws);
    if (st != MVG_OK) return st;
    /* a double top eigenvalue: rotation not determined (collinear sets) */
    if (!(w[3] - w[2] > 64 * MVG_EPS * (MVG_M(fabs)(w[3]) + MVG_M(fabs)(w[0]))))
        return MVG_EDEGENERATE;
    for (k = 0; k < 4; k++) q[k] = V[4 * k + 3];
    mvg_rot_from_quat(q, R);
    if (with_scale) {
        for (i = 0; i < n; i++) {
            mvg_real a[3], b[3], ra[3];
            for (k = 0; k < 3; k++) {
                a[k] = sa * A[(size_t)i * ldA + k] - ca[k];
                b[k] = sb * B[(size_t)i * ldB + k] - cb[k];
            }
            a[0] *= mirror;
            mvg_mul3v(R, a, ra);
            sab += mvg_dot3(b, ra);
        }
        *s = sab / saa;
        if (!(*s > 0)) return MVG_EDEGENERATE;
    } else {
        *s = 1;
    }
    return MVG_OK;
}

mvg_status mvg_horn_align(int n, const mvg_real *A, int ldA, const mvg_real *B, int ldB,
                          int flags, mvg_real R[9], mvg_real t[3], mvg_real *s,
                          mvg_real *rms, mvg_arena *ws)
{
    mvg_real ca[3], cb[3], Rb[9], tb[3], sb, eb, Rm[9], tm[3], sm, em, sca, scb, sout, rout;
    mvg_status st;
    int k, i, ea, eB;
    if (!ws || (flags & ~(MVG_HORN_SCALE | MVG_HORN_REFLECT)) ||
        check_sets(n, A, ldA, B, ldB) != MVG_OK)
        return MVG_EINVAL;
    if (n < 3) return MVG_EDEGENERATE;
    ea = set_exponent(n, A, ldA, &sca);
    eB = set_exponent(n, B, ldB, &scb);
    if (!(flags & MVG_HORN_SCALE)) {     /* s = 1: one common scale */
        if (eB > ea) { ea = eB; sca = scb; } else { eB = ea; scb = sca; }
    }
    centroid(n, A, ldA, sca, ca);
    centroid(n, B, ldB, scb, cb);
    st = horn_core(n, A, ldA, sca, B, ldB, scb, ca, cb, 1, flags & MVG_HORN_SCALE, Rb, &sb, ws);
    if (st != MVG_OK) return st;
    for (k = 0; k < 3; k++)
        tb[k] = cb[k] - sb * (Rb[3 * k] * ca[0] + Rb[3 * k + 1] * ca[1] + Rb[3 * k + 2] * ca[2]);
    eb = sse(n, A, ldA, sca, B, ldB, scb, Rb, tb, sb);
    if (flags & MVG_HORN_REFLECT) {
        /* R' D with D = diag(-1, 1, 1): align the mirrored set */
        st = horn_core(n, A, ldA, sca, B, ldB, scb, ca, cb, -1, flags & MVG_HORN_SCALE, Rm,
                       &sm, ws);
        if (st != MVG_OK) return st;
        for (i = 0; i < 3; i++) Rm[3 * i] = -Rm[3 * i];
        for (k = 0; k < 3; k++)
            tm[k] = cb[k] - sm * (Rm[3 * k] * ca[0] + Rm[3 * k + 1] * ca[1] +
                                  Rm[3 * k + 2] * ca[2]);
        em = sse(n, A, ldA, sca, B, ldB, scb, Rm, tm, sm);
        if (em < eb) {
            memcpy(Rb, Rm, sizeof Rb);
            memcpy(tb, tm, sizeof tb);
            sb = sm;
            eb = em;
        }
    }
    /* back to the units of A and B: s 2^(eB - ea), t and rms 2^eB */
    sout = mvg_ldexp(sb, eB - ea);
    rout = mvg_ldexp(MVG_M(sqrt)(eb / (mvg_real)n), eB);
    for (k = 0; k < 3; k++) tb[k] = mvg_ldexp(tb[k], eB);
    if (!(sout > 0) || !(sout <= MVG_REAL_MAX) || !(rout <= MVG_REAL_MAX) ||
        !MVG__FINITE(tb, 3))
        return MVG_ENONFINITE;
    if (R) memcpy(R, Rb, sizeof Rb);
    if (t) memcpy(t, tb, sizeof tb);
    if (s) *s = sout;
    if (rms) *rms = rout;
    return MVG_OK;
}

mvg_status mvg_horn_rms(int n, const mvg_real *A, int ldA, const mvg_real *B, int ldB,
                        const mvg_real R[9], const mvg_real t[3], mvg_real s, mvg_real *rms)
{
    if (!R || !t || !rms || !MVG__FINITE(R, 9) || !MVG__FINITE(t, 3) || !isfinite(s) ||
        check_sets(n, A, ldA, B, ldB) != MVG_OK)
        return MVG_EINVAL;
    *rms = n > 0 ? MVG_M(sqrt)(sse(n, A, ldA, 1, B, ldB, 1, R, t, s) / (mvg_real)n) : 0;
    return MVG_OK;
}

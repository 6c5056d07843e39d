/* src/core/mathfn.c - the elementary functions the library needs, in
 * mvg_real, so that no program linked with libmvg pulls in libm (sqrt and
 * fabs excepted: with -fno-math-errno they are FPU instructions).
 *
 * One implementation for every build (native, Cortex-M, WebAssembly); the
 * constants and polynomial lengths are chosen per precision.  Accuracy
 * (tests/test_mathfn.c checks each against the C library over the whole
 * range, in double and in float):
 *   mvg_frexp, mvg_ldexp     exact (ldexp: correctly rounded when the
 *                            result is subnormal)
 *   mvg_hypot                ~0.5 ulp, no overflow/underflow of the squares
 *   mvg_cbrt                 about half an ulp
 *   mvg_log, mvg_log1p, mvg_exp  ~1 ulp
 *   mvg_atan2                2 ulp
 *   mvg_sincos               ~1 ulp for every finite argument (exact
 *                            argument reduction, Payne-Hanek with 2/pi to
 *                            1280 bits, for every |x| > pi/4: one path, no
 *                            Cody-Waite shortcut, to keep the code small)
 * Series are Taylor series on reduced intervals, truncated where the next
 * term falls below half an ulp; no tables but the bits of 2/pi.
 */
/* the prototypes of the mvg__ copies of C99 functions (at the end); also
 * forced into every library object by the Makefile */
#include "libc_only.h"
#include "mvg/core.h"
#include <string.h>

#ifdef MVG_REAL_FLOAT
typedef uint32_t mf_bits;
#define MF_MANT 23                       /* stored mantissa bits */
#define MF_BIAS 127
#define MF_EMAX 255                      /* biased exponent of Inf/NaN */
#define MF_SUBSCALE_E 25                 /* 2^25 makes a subnormal normal */
#define MF_HALF_SPLIT MVG_R(4097.0)      /* Veltkamp split 2^12 + 1 */
#else
typedef uint64_t mf_bits;
#define MF_MANT 52
#define MF_BIAS 1023
#define MF_EMAX 2047
#define MF_SUBSCALE_E 54
#define MF_HALF_SPLIT MVG_R(134217729.0) /* 2^27 + 1 */
#endif
#define MF_ONE ((mf_bits)1)

static mf_bits mf_tobits(mvg_real x) { mf_bits b; memcpy(&b, &x, sizeof b); return b; }
static mvg_real mf_frombits(mf_bits b) { mvg_real x; memcpy(&x, &b, sizeof x); return x; }
/* biased exponent field */
static int mf_bexp(mvg_real x) { return (int)((mf_tobits(x) >> MF_MANT) & (mf_bits)MF_EMAX); }
/* 2^k for a normal k (1 - BIAS <= k <= BIAS) */
static mvg_real mf_pow2(int k) { return mf_frombits((mf_bits)(k + MF_BIAS) << MF_MANT); }
static mvg_real mf_nan(void) { return (mvg_real)NAN; }
static mvg_real mf_inf(void) { return (mvg_real)INFINITY; }
static int mf_neg(mvg_real x) { return (int)(mf_tobits(x) >> (sizeof(mf_bits) * 8 - 1)); }

/* Horner sum c[0] + z c[1] + ... + z^(n-1) c[n-1] */
static mvg_real mf_poly(mvg_real z, const mvg_real *c, int n)
{
    mvg_real p = c[n - 1];
    int i;
    for (i = n - 2; i >= 0; i--) p = p * z + c[i];
    return p;
}

/* ------------------------------------------------------- frexp, ldexp */

mvg_real mvg_frexp(mvg_real x, int *e)
{
    int be = mf_bexp(x), adj = 0;
    mf_bits b;
    *e = 0;
    if (x == 0 || be == MF_EMAX) return x;     /* 0, Inf, NaN: e = 0 */
    if (be == 0) {                             /* subnormal: scale exactly */
        x *= mf_pow2(MF_SUBSCALE_E);
        adj = MF_SUBSCALE_E;
        be = mf_bexp(x);
    }
    *e = be - (MF_BIAS - 1) - adj;
    b = mf_tobits(x) & ~((mf_bits)MF_EMAX << MF_MANT);
    return mf_frombits(b | ((mf_bits)(MF_BIAS - 1) << MF_MANT));   /* [0.5, 1) */
}

mvg_real mvg_ldexp(mvg_real x, int n)
{
    /* multiply by normal powers of two in at most three steps; a subnormal
     * result is rounded once (the pre-scale keeps MF_MANT+1 bits spare) */
    const int emax = MF_BIAS, emin = 1 - MF_BIAS, spare = MF_MANT + 1;
    if (n > emax) {
        x *= mf_pow2(emax); n -= emax;
        if (n > emax) { x *= mf_pow2(emax); n -= emax; if (n > emax) n = emax; }
    } else if (n < emin) {
        x *= mf_pow2(emin) * mf_pow2(spare); n -= emin + spare;
        if (n < emin) {
            x *= mf_pow2(emin) * mf_pow2(spare); n -= emin + spare;
            if (n < emin) n = emin;
        }
    }
    return x * mf_pow2(n);
}

/* s + e = a + b exactly (Knuth's two-sum) */
static void mf_two_sum(mvg_real a, mvg_real b, mvg_real *s, mvg_real *e)
{
    mvg_real t = a + b, bb = t - a;
    *s = t;
    *e = (a - (t - bb)) + (b - bb);
}

/* p + e = a b exactly (Dekker, Veltkamp's split) */
static void mf_two_prod(mvg_real a, mvg_real b, mvg_real *p, mvg_real *e)
{
    mvg_real ca = MF_HALF_SPLIT * a, cb = MF_HALF_SPLIT * b;
    mvg_real ah = ca - (ca - a), al = a - ah, bh = cb - (cb - b), bl = b - bh;
    *p = a * b;
    *e = ((ah * bh - *p) + ah * bl + al * bh) + al * bl;
}

/* ---------------------------------------------------------------- hypot */

mvg_real mvg_hypot(mvg_real x, mvg_real y)
{
#ifdef MVG_REAL_FLOAT
    const int big = 50, sc = 100;
#else
    const int big = 500, sc = 600;
#endif
    mvg_real ax = MVG_M(fabs)(x), ay = MVG_M(fabs)(y), s = 1, h, p1, e1, p2, e2, p3, e3;
    if (ax == mf_inf() || ay == mf_inf()) return mf_inf();   /* even with a NaN */
    if (x != x || y != y) return x + y;
    if (ay > ax) { h = ax; ax = ay; ay = h; }
    if (ax == 0) return 0;
    /* power-of-two scaling (exact) keeps the larger square normal and finite */
    if (ax > mf_pow2(big)) { ax *= mf_pow2(-sc); ay *= mf_pow2(-sc); s = mf_pow2(sc); }
    else if (ax < mf_pow2(-big)) { ax *= mf_pow2(sc); ay *= mf_pow2(sc); s = mf_pow2(-sc); }
    h = MVG_M(sqrt)(ax * ax + ay * ay);
    /* one correction by the exact residual ax^2 + ay^2 - h^2 (p1 - p3 is
     * exact: ax^2 >= h^2 / 2): within about half an ulp */
    mf_two_prod(ax, ax, &p1, &e1);
    mf_two_prod(ay, ay, &p2, &e2);
    mf_two_prod(h, h, &p3, &e3);
    h += (((p1 - p3) + p2) + ((e1 - e3) + e2)) / (2 * h);
    return h * s;
}

/* ----------------------------------------------------------------- cbrt */

mvg_real mvg_cbrt(mvg_real x)
{
    mvg_real a = MVG_M(fabs)(x), y, y3, post = 1;
    int be, e, q, r, i;
    if (x == 0 || x != x || a == mf_inf()) return x;
    if (mf_bexp(a) == 0) {                      /* subnormal: a 2^(3k), exact */
        a *= mf_pow2(3 * (MF_SUBSCALE_E / 3 + 1));
        post = mf_pow2(-(MF_SUBSCALE_E / 3 + 1));
    }
    be = mf_bexp(a);
    e = be - MF_BIAS;                           /* a = m 2^e, m in [1, 2) */
    q = (e >= 0 ? e : e - 2) / 3;               /* floor(e / 3) */
    r = e - 3 * q;                              /* 0, 1, 2 */
    /* t = m 2^r in [1, 8): start from the quadratic through the cube roots
     * of 1, 4.5 and 8 (error < 3.5 %); Halley's iteration triples the digits */
    {
        mvg_real t = mf_frombits((mf_tobits(a) & ~((mf_bits)MF_EMAX << MF_MANT))
                                 | ((mf_bits)(MF_BIAS + r) << MF_MANT));
        y = MVG_R(0.75855437) + t * (MVG_R(0.25376919) - t * MVG_R(0.01232356));
        for (i = 0; i < 3; i++) {
            y3 = y * y * y;
            y = y * (y3 + 2 * t) / (2 * y3 + t);
        }
        /* one Newton step with the residual t - y^3 computed exactly
         * (Dekker products; t - q is exact, q ~ t): about half an ulp */
        {
            mvg_real y2, y2e, y3e;
            mf_two_prod(y, y, &y2, &y2e);
            mf_two_prod(y2, y, &y3, &y3e);
            y += ((t - y3) - (y3e + y2e * y)) / (3 * y * y);
        }
    }
    y *= mf_pow2(q) * post;
    return mf_neg(x) ? -y : y;
}

/* ------------------------------------------------------------ log, log1p */

#ifdef MVG_REAL_FLOAT
#define MF_LN2_HI MVG_R(0x1.62e4p-1)              /* 16 bits: k ln2_hi exact */
#define MF_LN2_LO MVG_R(0x1.7f7d1cp-20)
#define MF_NLOG 5
#else
#define MF_LN2_HI MVG_R(0x1.62e42feep-1)          /* 32 bits */
#define MF_LN2_LO MVG_R(0x1.a39ef35793c76p-33)
#define MF_NLOG 10
#endif

/* log(x) + c for a finite x > 0 and a small correction c */
static mvg_real mf_log(mvg_real x, mvg_real corr)
{
    /* log(2^k (1 + f)) = k ln2 + log(1 + f), 1 + f in [sqrt(2)/2, sqrt(2));
     * log(1 + f) = 2 atanh(s), s = f / (2 + f), |s| < 0.1716:
     * = f - f^2/2 + s (f^2/2 + R),  R = sum_{j>=1} 2 s^(2j) / (2j + 1) */
    static const mvg_real c[MF_NLOG] = {
        MVG_R(2.0) / 3, MVG_R(2.0) / 5, MVG_R(2.0) / 7, MVG_R(2.0) / 9, MVG_R(2.0) / 11
#ifndef MVG_REAL_FLOAT
        , MVG_R(2.0) / 13, MVG_R(2.0) / 15, MVG_R(2.0) / 17, MVG_R(2.0) / 19, MVG_R(2.0) / 21
#endif
    };
    mvg_real m, f, s, z, hfsq, R, dk;
    int k = 0;
    if (mf_bexp(x) == 0) { x *= mf_pow2(MF_SUBSCALE_E); k = -MF_SUBSCALE_E; }
    k += mf_bexp(x) - MF_BIAS;
    m = mf_frombits((mf_tobits(x) & ~((mf_bits)MF_EMAX << MF_MANT)) | ((mf_bits)MF_BIAS << MF_MANT));
    if (m > MVG_R(1.41421356237309504880)) { m *= MVG_R(0.5); k++; }
    f = m - 1;                                  /* exact */
    s = f / (2 + f);
    z = s * s;
    R = z * mf_poly(z, c, MF_NLOG);
    hfsq = MVG_R(0.5) * f * f;
    dk = (mvg_real)k;
    return dk * MF_LN2_HI + (f - (hfsq - (s * (hfsq + R) + (dk * MF_LN2_LO + corr))));
}

mvg_real mvg_log(mvg_real x)
{
    if (x != x) return x;
    if (x < 0) return mf_nan();
    if (x == 0) return -mf_inf();
    if (x == mf_inf()) return x;
    return mf_log(x, 0);
}

mvg_real mvg_log1p(mvg_real x)
{
    /* log(u) + (x - (u - 1)) / u, u = fl(1 + x): the second term is the
     * first-order correction for the rounding of 1 + x (u - 1 is exact for
     * u <= 2; beyond, its rounding is below half an ulp of the result) */
    mvg_real u = 1 + x;
    if (x != x || u == 1 || x == mf_inf()) return x;   /* NaN, tiny, +-0, +Inf */
    if (x < -1) return mf_nan();
    if (x == -1) return -mf_inf();
    return mf_log(u, (x - (u - 1)) / u);
}

/* ------------------------------------------------------------------ exp */

#ifdef MVG_REAL_FLOAT
#define MF_NEXP 6
#define MF_EXP_HI MVG_R(88.72283935546875)       /* above: Inf */
#define MF_EXP_LO MVG_R(-103.97208404541015625)  /* below: 0 */
#else
#define MF_NEXP 12
#define MF_EXP_HI MVG_R(709.782712893383973096)
#define MF_EXP_LO MVG_R(-745.133219101941108420)
#endif

mvg_real mvg_exp(mvg_real x)
{
    /* exp(x) = 2^k exp(r), r = x - k ln2 = hi + lo (|r| <= ln2 / 2, hi
     * exact), exp(r) = 1 + r + r^2 sum r^(j-2) / j!  (j = 2..) */
    static const mvg_real c[MF_NEXP] = {
        MVG_R(1.0) / 2, MVG_R(1.0) / 6, MVG_R(1.0) / 24, MVG_R(1.0) / 120, MVG_R(1.0) / 720,
        MVG_R(1.0) / 5040
#ifndef MVG_REAL_FLOAT
        , MVG_R(1.0) / 40320, MVG_R(1.0) / 362880, MVG_R(1.0) / 3628800,
        MVG_R(1.0) / 39916800, MVG_R(1.0) / 479001600, MVG_R(1.0) / 6227020800.0
#endif
    };
    mvg_real dk, hi, r, rr, sm;
    int k;
    if (x != x) return x;
    if (x > MF_EXP_HI) return mf_inf();
    if (x < MF_EXP_LO) return 0;
    k = (int)(x * MVG_R(1.44269504088896340736) + (x < 0 ? MVG_R(-0.5) : MVG_R(0.5)));
    dk = (mvg_real)k;
    hi = x - dk * MF_LN2_HI;                    /* exact: k ln2_hi has spare bits */
    mf_two_sum(hi, -dk * MF_LN2_LO, &r, &rr);   /* r + rr = hi - k ln2_lo */
    sm = r + r * r * mf_poly(r, c, MF_NEXP);    /* exp(r) - 1 */
    return mvg_ldexp(1 + (sm + rr * (1 + sm)), k);
}

/* ---------------------------------------------------------------- atan2 */

#ifdef MVG_REAL_FLOAT
#define MF_PIO2_HI MVG_R(0x1.921fb6p+0)
#define MF_PIO2_LO MVG_R(-0x1.777a5cp-25)
#define MF_ATANH_HI MVG_R(0x1.dac670p-2)           /* atan(1/2) */
#define MF_ATANH_LO MVG_R(0x1.586ed4p-28)
#define MF_PIO4_HI MVG_R(0x1.921fb6p-1)
#define MF_PIO4_LO MVG_R(-0x1.777a5cp-26)
#define MF_NATAN 7
#else
#define MF_PIO2_HI MVG_R(0x1.921fb54442d18p+0)
#define MF_PIO2_LO MVG_R(0x1.1a62633145c07p-54)
#define MF_ATANH_HI MVG_R(0x1.dac670561bb4fp-2)
#define MF_ATANH_LO MVG_R(0x1.a2b7f222f65e2p-56)
#define MF_PIO4_HI MVG_R(0x1.921fb54442d18p-1)
#define MF_PIO4_LO MVG_R(0x1.1a62633145c07p-55)
#define MF_NATAN 14
#endif

/* atan(t) for 0 <= t <= 1 */
static mvg_real mf_atan01(mvg_real t)
{
    /* atan(u) = u sum (-1)^j u^(2j) / (2j + 1), |u| <= tan(pi/12) */
    static const mvg_real c[MF_NATAN] = {
        MVG_R(1.0), MVG_R(-1.0) / 3, MVG_R(1.0) / 5, MVG_R(-1.0) / 7, MVG_R(1.0) / 9,
        MVG_R(-1.0) / 11, MVG_R(1.0) / 13
#ifndef MVG_REAL_FLOAT
        , MVG_R(-1.0) / 15, MVG_R(1.0) / 17, MVG_R(-1.0) / 19, MVG_R(1.0) / 21,
        MVG_R(-1.0) / 23, MVG_R(1.0) / 25, MVG_R(-1.0) / 27
#endif
    };
    mvg_real u;
    if (t <= MVG_R(0.26794919243112270647)) return t * mf_poly(t * t, c, MF_NATAN);
    /* atan(t) = atan(b) + atan(u), u = (t - b) / (1 + t b), with b = 1/2 or
     * 1: t - b and t b are exact, |u| <= 0.21 */
    if (t <= MVG_R(0.7673269879789604)) {        /* tan(5 pi / 24) */
        u = (t - MVG_R(0.5)) / (1 + MVG_R(0.5) * t);
        return MF_ATANH_HI + (u * mf_poly(u * u, c, MF_NATAN) + MF_ATANH_LO);
    }
    u = (t - 1) / (1 + t);
    return MF_PIO4_HI + (u * mf_poly(u * u, c, MF_NATAN) + MF_PIO4_LO);
}

mvg_real mvg_atan2(mvg_real y, mvg_real x)
{
    mvg_real ax = MVG_M(fabs)(x), ay = MVG_M(fabs)(y), a;
    int left = mf_neg(x);                       /* x < 0 or x = -0 */
    if (x != x || y != y) return x + y;
    if (ax == mf_inf() && ay == mf_inf()) {     /* pi/4 or 3 pi/4 */
        a = left ? 3 * MF_PIO4_HI : MF_PIO4_HI;
    } else if (ay > ax) {                       /* pi/2 -+ atan(|x| / |y|) */
        a = mf_atan01(ax / ay);
        a = left ? MF_PIO2_HI + (a + MF_PIO2_LO) : MF_PIO2_HI - (a - MF_PIO2_LO);
    } else {                                    /* atan(|y|/|x|) or pi - it */
        a = ay == 0 ? 0 : mf_atan01(ay / ax);
        if (left) a = 2 * MF_PIO2_HI - (a - 2 * MF_PIO2_LO);
    }
    return mf_neg(y) ? -a : a;
}

/* --------------------------------------------------------------- sincos */

#ifdef MVG_REAL_FLOAT
#define MF_NSIN 4
#define MF_NCOS 5
#define MF_NTAB 11
#else
#define MF_NSIN 8
#define MF_NCOS 8
#define MF_NTAB 40
#endif

/* Payne-Hanek: for a finite a > pi/4, returns n mod 4
 * and r = rh + rl = a - n pi/2, |r| <= pi/4 (to ~2^-100 relative).  The
 * product of a's integer mantissa M with a 192-bit window of the bits of
 * 2/pi is exact; the window starts two bits above a's units so the integer
 * part mod 4 and 190 bits of fraction remain. */
static int mf_reduce(mvg_real a, mvg_real *rh, mvg_real *rl)
{
    static const uint32_t twobypi[MF_NTAB] = {   /* 2/pi, 32 bits a word */
        0xa2f9836e, 0x4e441529, 0xfc2757d1, 0xf534ddc0, 0xdb629599, 0x3c439041,
        0xfe5163ab, 0xdebbc561, 0xb7246e3a, 0x424dd2e0, 0x06492eea
#ifndef MVG_REAL_FLOAT
        , 0x09d1921c, 0xfe1deb1c, 0xb129a73e, 0xe88235f5, 0x2ebb4484, 0xe99c7026,
        0xb45f7e41, 0x3991d639, 0x835339f4, 0x9c845f8b, 0xbdf9283b, 0x1ff897ff,
        0xde05980f, 0xef2f118b, 0x5a0a6d1f, 0x6d367ecf, 0x27cb09b7, 0x4f463f66,
        0x9e5fea2d, 0x7527bac7, 0xebe5f17b, 0x3d0739f7, 0x8a5292ea, 0x6bfb5fb1,
        0x1f8d5d08, 0x56033046, 0xfc7b6bab, 0xf0cfbc20, 0x9af4361d
#endif
    };
    uint32_t w[6], p[8], m[2];
    uint64_t mant = (uint64_t)((mf_tobits(a) & ((MF_ONE << MF_MANT) - 1)) | (MF_ONE << MF_MANT));
    int E = mf_bexp(a) - MF_BIAS - MF_MANT;      /* a = mant 2^E */
    int start = E - 1, i, j, n, neg;              /* first bit (1-based) of 2/pi used */
    mvg_real f, e, hi = 0, lo = 0, ph, pe, sc;
    m[0] = (uint32_t)mant;
    m[1] = (uint32_t)(mant >> 32);
    for (j = 0; j < 6; j++) {                    /* w[5] most significant */
        int pos = start + 32 * (5 - j) - 1 + 64;  /* 0-based bit, offset 2 words */
        int q = pos / 32 - 2, sh = pos % 32;
        uint32_t hiw = q >= 0 && q < MF_NTAB ? twobypi[q] : 0;
        uint32_t low = q + 1 >= 0 && q + 1 < MF_NTAB ? twobypi[q + 1] : 0;
        w[j] = sh ? (hiw << sh) | (low >> (32 - sh)) : hiw;
    }
    memset(p, 0, sizeof p);
    for (i = 0; i < 2; i++) {                    /* p = mant * w, schoolbook */
        uint64_t carry = 0;
        for (j = 0; j < 6; j++) {
            uint64_t t = (uint64_t)m[i] * w[j] + p[i + j] + carry;
            p[i + j] = (uint32_t)t;
            carry = t >> 32;
        }
        p[i + 6] = (uint32_t)carry;
    }
    /* a 2/pi = p 2^-190 (mod 4): integer part in bits 190-191 */
    n = (int)((p[5] >> 30) & 3);
    p[5] &= 0x3fffffffu;
    neg = (p[5] >> 29) & 1;                      /* fraction >= 1/2: next n */
    if (neg) {                                   /* fraction := 1 - fraction */
        uint64_t borrow = 0;
        for (j = 0; j < 6; j++) {
            uint64_t t = (uint64_t)0 - p[j] - borrow;
            p[j] = (uint32_t)t;
            borrow = (t >> 32) & 1;
        }
        p[5] &= 0x3fffffffu;
        n = (n + 1) & 3;
    }
    /* fraction = sum p[j] 2^(32 j - 190), summed exactly into hi + lo */
    sc = mf_pow2(-14);                  /* 2^(32 j - 174): j = 5, high half */
    for (j = 11; j >= 0; j--, sc *= mf_pow2(-16)) {   /* 16-bit halves: exact */
        mf_two_sum(hi, (mvg_real)((p[j / 2] >> (16 * (j % 2))) & 0xffffu) * sc, &hi, &e);
        lo += e;                        /* (sc may underflow in float: those */
    }                                   /* bits do not count) */
    mf_two_sum(hi, lo, &f, &e);
    /* r = fraction pi/2 */
    mf_two_prod(f, MF_PIO2_HI, &ph, &pe);
    pe += f * MF_PIO2_LO + e * MF_PIO2_HI;
    mf_two_sum(ph, pe, rh, rl);
    if (neg) { *rh = -*rh; *rl = -*rl; }
    return n;
}

void mvg_sincos(mvg_real x, mvg_real *s_out, mvg_real *c_out)
{
    /* sin(r) = r + r z sum (-1)^j z^(j-1) / (2j+1)!,  z = r^2, j = 1..;
     * cos(r) = 1 - z/2 + z^2 sum (-1)^j z^(j-2) / (2j)!, j = 2.. */
    static const mvg_real cs[MF_NSIN] = {
        MVG_R(-1.0) / 6, MVG_R(1.0) / 120, MVG_R(-1.0) / 5040, MVG_R(1.0) / 362880
#ifndef MVG_REAL_FLOAT
        , MVG_R(-1.0) / 39916800, MVG_R(1.0) / 6227020800.0,
        MVG_R(-1.0) / 1307674368000.0, MVG_R(1.0) / 355687428096000.0
#endif
    };
    static const mvg_real cc[MF_NCOS] = {
        MVG_R(1.0) / 24, MVG_R(-1.0) / 720, MVG_R(1.0) / 40320, MVG_R(-1.0) / 3628800,
        MVG_R(1.0) / 479001600
#ifndef MVG_REAL_FLOAT
        , MVG_R(-1.0) / 87178291200.0, MVG_R(1.0) / 20922789888000.0,
        MVG_R(-1.0) / 6402373705728000.0
#endif
    };
    mvg_real a = MVG_M(fabs)(x), rh, rl = 0, z, s, c, hz, w, t;
    int n = 0;
    if (a != a || a == mf_inf()) { *s_out = *c_out = mf_nan(); return; }
    if (a <= MVG_R(0.78539816339744830962)) {
        rh = a;
    } else {
        n = mf_reduce(a, &rh, &rl);
    }
    z = rh * rh;
    /* sin(rh + rl) = sin(rh) + rl cos(rh); cos(rh + rl) = cos(rh) - rl sin(rh) */
    s = rh + (rh * z * mf_poly(z, cs, MF_NSIN) + rl * (1 - MVG_R(0.5) * z));
    hz = MVG_R(0.5) * z;
    w = 1 - hz;
    t = z * z * mf_poly(z, cc, MF_NCOS) - rh * rl;
    c = w + (((1 - w) - hz) + t);
    switch (n) {
    case 1: t = s; s = c; c = -t; break;
    case 2: s = -s; c = -c; break;
    case 3: t = s; s = -c; c = t; break;
    default: break;
    }
    *s_out = mf_neg(x) ? -s : s;
    *c_out = c;
}

mvg_real mvg_sin(mvg_real x)
{
    mvg_real s, c;
    mvg_sincos(x, &s, &c);
    return s;
}

mvg_real mvg_cos(mvg_real x)
{
    mvg_real s, c;
    mvg_sincos(x, &s, &c);
    return c;
}

/* ------------------------------------------- C99 functions, own copies
 * src/core/libc_only.h renames the library's fmin/fmax (and, on cores
 * without a square-root instruction, sqrt) to these, so that libmvg needs
 * no libm.  Built in both precisions whatever mvg_real is: the sources
 * name fmin or fminf through MVG_M. */

/* C99 F.9.9.2: a NaN argument loses to a number; of two zeros fmin gives
 * -0 and fmax +0 (as musl and newlib do). */
double mvg__fmin(double x, double y)
{
    if (x != x) return y;
    if (y != y) return x;
    if (signbit(x) != signbit(y)) return signbit(x) ? x : y;
    return x < y ? x : y;
}

double mvg__fmax(double x, double y)
{
    if (x != x) return y;
    if (y != y) return x;
    if (signbit(x) != signbit(y)) return signbit(x) ? y : x;
    return x > y ? x : y;
}

float mvg__fminf(float x, float y)
{
    if (x != x) return y;
    if (y != y) return x;
    if (signbit(x) != signbit(y)) return signbit(x) ? x : y;
    return x < y ? x : y;
}

float mvg__fmaxf(float x, float y)
{
    if (x != x) return y;
    if (y != y) return x;
    if (signbit(x) != signbit(y)) return signbit(x) ? y : x;
    return x > y ? x : y;
}

/* Correctly rounded square root in integer arithmetic, for cores with no
 * square-root instruction (the FPU targets use theirs: -fno-math-errno).
 * x = m 2^E with m an integer, E even (m in [2^52, 2^54)); the root digits
 * q = floor(sqrt(m 2^54)) (54 bits: 53 and a rounding bit) come from the
 * restoring digit-by-digit method, two bits of m 2^54 per step, remainder
 * r < 2q + 1.  Round to nearest: add the rounding bit (a tie cannot occur:
 * q odd with r = 0 would make q^2 = m 2^54 odd).  Special values as C99:
 * sqrt(-0) = -0, sqrt(x < 0) = NaN, sqrt(+Inf) = +Inf, NaN in, NaN out. */
double mvg__sqrt(double x)
{
    uint64_t b, m, q = 0, r = 0, t;
    int E, i, be;
    double out;
    memcpy(&b, &x, sizeof b);
    be = (int)((b >> 52) & 0x7ff);
    if (be == 0x7ff) return (b >> 63) && (b << 12) == 0 ? (x - x) / (x - x) : x + x;
    if ((b << 1) == 0) return x;                       /* +-0 */
    if (b >> 63) return (x - x) / (x - x);             /* x < 0: NaN */
    m = b & (((uint64_t)1 << 52) - 1);
    if (be == 0) {                                     /* subnormal */
        E = 1 - 1075;
        while (m < ((uint64_t)1 << 52)) { m <<= 1; E--; }
    } else {
        m |= (uint64_t)1 << 52;
        E = be - 1075;
    }
    if (E & 1) { m <<= 1; E--; }
    for (i = 0; i < 54; i++) {
        r = (r << 2) | (i < 27 ? (m >> (52 - 2 * i)) & 3 : 0);
        t = (q << 2) | 1;
        q <<= 1;
        if (r >= t) { r -= t; q |= 1; }
    }
    /* result (q >> 1) + round in [2^52, 2^53], times 2^(E/2 - 26) */
    b = ((uint64_t)(E / 2 + 1049) << 52) + ((q >> 1) + (q & 1)) - ((uint64_t)1 << 52);
    memcpy(&out, &b, sizeof out);
    return out;
}

/* A double has more than 2 x 24 + 2 bits, so the float rounding of the
 * correctly rounded double root is the correctly rounded float root. */
float mvg__sqrtf(float x)
{
    return (float)mvg__sqrt((double)x);
}

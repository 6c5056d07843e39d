/* wasm/libc_small.c - strtod, snprintf and vsnprintf for the WebAssembly
 * module only (issue 22: the module's size).  Linked before libc, these
 * definitions keep musl's out of the module: its strtod runs on a
 * 128-bit soft-float long double (__floatscan with __multf3, __divtf3,
 * __addtf3, fmodl, ...) and its printf carries the floating-point
 * formats; together about 9 KB of the 103 KB gzipped module.  Not part
 * of the library and not built natively: the library's code is the same
 * in every build; only src/io/tracks.c (the track readers) and
 * wasm/mvg_wasm.c reach these in the module.
 *
 * strtod: the C99 grammar musl accepts, with musl's end pointer in every
 * case: leading isspace, one sign, "inf"/"infinity"/"nan"/"nan(chars)"
 * in any case, hexadecimal "0x" mantissas with a "p" exponent, decimal
 * ones with an "e" exponent (an "e" or "p" without digits after it, and
 * its sign, are not consumed); no digit: 0 with *end = s.  A decimal
 * number's digits go, exactly as written, to the JavaScript engine's
 * Number(), which rounds them correctly (to nearest, ties to even: V8,
 * SpiderMonkey and JavaScriptCore all convert any number of digits
 * exactly), so the value is musl's bit for bit; a hexadecimal mantissa
 * is rounded here, to nearest even, subnormals included.  errno is ERANGE
 * when a finite number overflows to +-HUGE_VAL and when a non-zero one
 * comes out below DBL_MIN (musl: when that is also inexact; the readers
 * test ERANGE only with an infinite value, src/io/tracks.c tio_double).
 *
 * snprintf/vsnprintf: the conversions the module's messages use - d i u
 * x c s % with the flags '-' and '0', a width, a precision (for s: at
 * most that many characters; for integers: at least that many digits) and
 * the length modifiers h l ll z (no '*' width, no '+', ' ' or '#'); the return
 * value is the length the whole output would have (the corner-file path
 * check in src/io/tracks.c relies on it).  Any other conversion (%g, %p,
 * ...) is copied to the output as written, so that a message someone
 * gives a new format shows it instead of a wrong number.
 *
 * Checked by `make wasm-libc-check` (wasm/test/libc_small_cases.c: the
 * same cases natively against glibc) and by wasm/test/node_test.mjs (the
 * module's parse errors are the native CLI's, word for word). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <emscripten.h>

/* Number() of the n ASCII characters at p (a decimal number, its sign
 * included, as strtod's grammar delimited it) */
EM_JS(double, mvg_js_number, (const char *p, int n), {
    var s = "";
    for (var i = 0; i < n; i++) s += String.fromCharCode(HEAPU8[p + i]);
    return Number(s);
})

static int ls_hexval(int c)
{
    if (c >= '0' && c <= '9') return c - '0';
    c |= 32;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

/* an exponent's digits at *p ([+-]digits), saturated at +-1e6; 0 with *p
 * unmoved when there is no digit */
static int ls_exponent(const char **p, long *e)
{
    const char *q = *p;
    int neg = 0;
    long v = 0;
    if (*q == '+' || *q == '-') neg = *q++ == '-';
    if (!isdigit((unsigned char)*q)) return 0;
    for (; isdigit((unsigned char)*q); q++)
        if (v < 1000000L) v = v * 10 + (*q - '0');
    *e = neg ? -v : v;
    *p = q;
    return 1;
}

/* m / 2^s rounded to nearest, ties to even; sticky: bits below m not zero */
static uint64_t ls_shift_rne(uint64_t m, int s, int sticky)
{
    uint64_t q, rem, half;
    if (s <= 0) return m;
    if (s > 64) return 0;                     /* m < 2^64 <= half of 2^s */
    if (s == 64) { q = 0; rem = m; half = (uint64_t)1 << 63; }
    else { q = m >> s; rem = m & (((uint64_t)1 << s) - 1); half = (uint64_t)1 << (s - 1); }
    if (rem > half || (rem == half && (sticky || (q & 1)))) q++;
    return q;
}

/* the hexadecimal mantissa after "0x" at p; *end past what it consumed,
 * or at p - 1 (just after the "0") when there is no hex digit */
static double ls_hex(const char *p, const char **end, int *range)
{
    uint64_t m = 0;
    long e = 0, ep;
    int got = 0, rad = 0, sticky = 0, d, b, prec;
    const char *q = p;
    for (;; q++) {
        if (*q == '.') {
            if (rad) break;
            rad = 1;
            continue;
        }
        d = ls_hexval((unsigned char)*q);
        if (d < 0) break;
        got = 1;
        if (m >> 60 == 0) {                   /* room for 4 more bits */
            m = m * 16 + (uint64_t)d;
            if (rad) e -= 4;
        } else {
            sticky |= d != 0;
            if (!rad) e += 4;
        }
        if (e < -1000000L) e = -1000000L;     /* the line is at most 8191 long */
    }
    if (!got) { *end = p - 1; return 0.0; }
    if ((*q | 32) == 'p') {
        const char *r = q + 1;
        if (ls_exponent(&r, &ep)) { e += ep; q = r; }
    }
    *end = q;
    if (m == 0) return 0.0;
    for (b = 64; !(m >> (b - 1)); b--) {}
    /* value m 2^e, its leading bit 2^(e + b - 1); a normal keeps 53 bits,
     * a subnormal the bits down to 2^-1074 */
    prec = e + b - 1 >= -1022 ? 53 : (int)(e + b - 1 + 1075);   /* <= 0: 0 or 2^-1074 */
    if (b > prec) {
        m = ls_shift_rne(m, b - prec, sticky);
        e += b - prec;
    }
    if (e > 4096) e = 4096;                   /* overflows to inf below */
    {
        double v = ldexp((double)m, (int)e);  /* exact, or +inf */
        if (isinf(v) || v < DBL_MIN) *range = 1;
        return v;
    }
}

double strtod(const char *s, char **endp)
{
    const char *p = s, *num, *q;
    double v, sign = 1.0;
    int range = 0, digits = 0, nonzero = 0, i;
    while (isspace((unsigned char)*p)) p++;
    num = p;
    if (*p == '+' || *p == '-') sign = *p++ == '-' ? -1.0 : 1.0;
    /* inf, infinity, nan, nan(n-char-sequence) in any case */
    for (i = 0; i < 8 && (p[i] | 32) == "infinity"[i]; i++) {}
    if (i == 8 || i >= 3) {
        if (endp) *endp = (char *)(p + (i == 8 ? 8 : 3));
        return sign * INFINITY;
    }
    if (i == 0) {
        for (i = 0; i < 3 && (p[i] | 32) == "nan"[i]; i++) {}
        if (i == 3) {
            q = p + 3;
            if (*q == '(') {
                const char *r = q + 1;
                while (isalnum((unsigned char)*r) || *r == '_') r++;
                if (*r == ')') q = r + 1;
            }
            if (endp) *endp = (char *)q;
            return NAN;
        }
    }
    if (p[0] == '0' && (p[1] | 32) == 'x') {
        const char *end;
        v = ls_hex(p + 2, &end, &range);
        if (range) errno = ERANGE;
        if (endp) *endp = (char *)end;
        return sign * v;
    }
    /* decimal: digits [. digits] with a digit somewhere, then e[+-]digits */
    q = p;
    for (; isdigit((unsigned char)*q); q++) { digits = 1; nonzero |= *q != '0'; }
    if (*q == '.')
        for (q++; isdigit((unsigned char)*q); q++) { digits = 1; nonzero |= *q != '0'; }
    if (!digits) {
        if (endp) *endp = (char *)s;
        return 0.0;
    }
    if ((*q | 32) == 'e') {
        const char *r = q + 1;
        long ex;
        if (ls_exponent(&r, &ex)) q = r;
    }
    v = mvg_js_number(num, (int)(q - num));
    if (isinf(v) || (nonzero && fabs(v) < DBL_MIN)) errno = ERANGE;
    if (endp) *endp = (char *)q;
    return v;
}

/* the output of vsnprintf: n characters wanted so far, the first cap - 1
 * of them stored */
typedef struct ls_out {
    char *buf;
    size_t cap, n;
} ls_out;

static void ls_put(ls_out *o, const char *s, size_t len)
{
    size_t i;
    for (i = 0; i < len; i++, o->n++)
        if (o->n + 1 < o->cap) o->buf[o->n] = s[i];
}

static void ls_pad(ls_out *o, char c, size_t k)
{
    while (k--) ls_put(o, &c, 1);
}

int vsnprintf(char *buf, size_t cap, const char *fmt, va_list ap)
{
    ls_out o;
    o.buf = buf;
    o.cap = cap;
    o.n = 0;
    while (*fmt) {
        const char *spec = fmt, *s;
        char tmp[24];
        size_t len, width = 0, prec = (size_t)-1;
        int left = 0, zero = 0, lng = 0, neg = 0;
        uintmax_t u;
        if (*fmt != '%') {
            for (s = fmt; *s && *s != '%'; s++) {}
            ls_put(&o, fmt, (size_t)(s - fmt));
            fmt = s;
            continue;
        }
        for (fmt++; *fmt == '-' || *fmt == '0'; fmt++) {
            if (*fmt == '-') left = 1;
            else zero = 1;
        }
        for (; isdigit((unsigned char)*fmt); fmt++) width = width * 10 + (size_t)(*fmt - '0');
        if (*fmt == '.')
            for (prec = 0, fmt++; isdigit((unsigned char)*fmt); fmt++)
                prec = prec * 10 + (size_t)(*fmt - '0');
        for (; *fmt == 'h' || *fmt == 'l' || *fmt == 'z'; fmt++)
            lng = *fmt == 'h' ? lng : *fmt == 'l' && lng == 'l' ? 'L' : *fmt;
        switch (*fmt) {
        case 'd': case 'i': {
            long long v = lng == 'L' ? va_arg(ap, long long) : lng == 'l' ? va_arg(ap, long)
                        : lng == 'z' ? (long long)va_arg(ap, size_t) : va_arg(ap, int);
            neg = v < 0;
            u = neg ? (uintmax_t)0 - (uintmax_t)v : (uintmax_t)v;
            goto digits;
        }
        case 'u': case 'x':
            u = lng == 'L' ? va_arg(ap, unsigned long long) : lng == 'l' ? va_arg(ap, unsigned long)
              : lng == 'z' ? va_arg(ap, size_t) : va_arg(ap, unsigned);
        digits: {
            /* [-][zeros]digits: the zeros from the precision, else from
             * the '0' flag and the width (C99 7.19.6.1) */
            unsigned base = *fmt == 'x' ? 16 : 10;
            char *t = tmp + sizeof tmp;
            size_t nz = 0, total;
            if (u || prec != 0)
                do { *--t = "0123456789abcdef"[u % base]; u /= base; } while (u);
            len = (size_t)(tmp + sizeof tmp - t);
            if (prec != (size_t)-1) nz = prec > len ? prec - len : 0;
            else if (zero && !left && width > len + (size_t)neg) nz = width - len - (size_t)neg;
            total = (size_t)neg + nz + len;
            if (!left && total < width) ls_pad(&o, ' ', width - total);
            if (neg) ls_put(&o, "-", 1);
            ls_pad(&o, '0', nz);
            ls_put(&o, t, len);
            if (left && total < width) ls_pad(&o, ' ', width - total);
            fmt++;
            continue;
        }
        case 'c':
            tmp[0] = (char)va_arg(ap, int);
            s = tmp;
            len = 1;
            break;
        case 's':
            s = va_arg(ap, const char *);
            if (!s) s = "(null)";
            for (len = 0; len < prec && s[len]; len++) {}
            break;
        case '%':
            s = "%";
            len = 1;
            width = 0;
            break;
        default:                                   /* not one of ours: as written */
            if (*fmt) fmt++;
            ls_put(&o, spec, (size_t)(fmt - spec));
            continue;
        }
        fmt++;
        if (!left && len < width) ls_pad(&o, ' ', width - len);
        ls_put(&o, s, len);
        if (left && len < width) ls_pad(&o, ' ', width - len);
    }
    if (cap) buf[o.n < cap ? o.n : cap - 1] = '\0';
    return o.n > INT32_MAX ? -1 : (int)o.n;
}

int snprintf(char *buf, size_t cap, const char *fmt, ...)
{
    va_list ap;
    int r;
    va_start(ap, fmt);
    r = vsnprintf(buf, cap, fmt, ap);
    va_end(ap);
    return r;
}

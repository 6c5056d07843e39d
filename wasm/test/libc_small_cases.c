/* wasm/test/libc_small_cases.c - wasm/libc_small.c (the module's strtod
 * and snprintf) against the host's C library: built once natively (glibc)
 * and once with emcc + wasm/libc_small.c (run by node), the two outputs
 * must be the same file (`make wasm-libc-check`, in `make wasm-check`).
 * Each strtod line: the value's bits, how many characters were consumed,
 * and whether errno was ERANGE with an infinite value (the one ERANGE
 * case the track readers act on); each snprintf line: the return value
 * and the buffer.  Inputs: the grammar's corners by hand, then random
 * decimal and hexadecimal strings (long mantissas, exponents through the
 * subnormal and overflow ranges, halfway cases) from a fixed seed. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned n_cases;

static void one(const char *s)
{
    char *end;
    double v;
    uint64_t bits;
    errno = 0;
    v = strtod(s, &end);
    memcpy(&bits, &v, sizeof bits);
    if (isnan(v)) bits = 0x7ff8000000000000ull;   /* any NaN: the payload and sign are free */
    printf("%u %016llx %d %d\n", n_cases++, (unsigned long long)bits, (int)(end - s),
           errno == ERANGE && isinf(v));
}

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint64_t next(void)
{
    uint64_t x = rng_state;
    x ^= x << 13; x ^= x >> 7; x ^= x << 17;
    return rng_state = x;
}
static int pick(int n) { return (int)(next() % (uint64_t)n); }

/* the decimal digits of k (k >= 0) at p; returns the end */
static char *put_int(char *p, long k)
{
    char t[24];
    int n = 0;
    do { t[n++] = (char)('0' + k % 10); k /= 10; } while (k);
    while (n) *p++ = t[--n];
    return p;
}

static void random_decimal(char *buf)
{
    char *p = buf;
    int nd = 1 + pick(pick(4) == 0 ? 60 : 20), dot = pick(nd + 1), i, e;
    if (pick(4) == 0) *p++ = ' ';
    if (pick(3) == 0) *p++ = pick(2) ? '-' : '+';
    for (i = 0; i < nd; i++) {
        if (i == dot && pick(2)) *p++ = '.';
        /* runs of 0s and 9s make the halfway and carry cases */
        *p++ = (char)(pick(3) == 0 ? (pick(2) ? '0' : '9') : '0' + pick(10));
    }
    if (pick(5)) {
        *p++ = pick(2) ? 'e' : 'E';
        e = pick(3) == 0 ? pick(700) - 350 : pick(60) - 30;
        if (e < 0) { *p++ = '-'; e = -e; }
        else if (pick(2)) *p++ = '+';
        p = put_int(p, e);
    }
    if (pick(4) == 0) *p++ = " x.e5"[pick(5)];
    *p = '\0';
}

static void random_hex(char *buf)
{
    char *p = buf;
    int nd = 1 + pick(pick(3) == 0 ? 30 : 16), dot = pick(nd + 1), i, e;
    if (pick(3) == 0) *p++ = '-';
    *p++ = '0';
    *p++ = pick(2) ? 'x' : 'X';
    for (i = 0; i < nd; i++) {
        if (i == dot && pick(2)) *p++ = '.';
        *p++ = "0123456789abcdefABCDEF0f8"[pick(25)];
    }
    if (pick(5)) {
        *p++ = pick(2) ? 'p' : 'P';
        e = pick(3) == 0 ? pick(2400) - 1200 : pick(100) - 50;
        if (e < 0) { *p++ = '-'; e = -e; }
        p = put_int(p, e);
    }
    *p = '\0';
}

static void fmt(const char *f, ...);

int main(void)
{
    static const char *fixed[] = {
        "0", "-0", "+0", "1", "-1", "  \t\n12.5x", "1.", ".5", "-.5", ".", "+.", "-", "", " ",
        "1e", "1e+", "1e-", "1e5", "1E+05", "1e-5", "1.e3", ".e3", "e3", "1e3.5", "1.2.3",
        "007", "00.0100", "1..2", "12abc", "1 2",
        "inf", "INF", "-inf", "infinity", "-Infinity", "infin", "infinit", "in", "i", "+infx",
        "nan", "NaN", "-nan", "nan(123)", "nan(abc_d)", "nan(", "nan(1 2)", "na", "n",
        "0x", "0x.", "0xg", "-0x", "0x1", "0x1p3", "0X1P-3", "0x1.8p1", "0x.8", "0x1p", "0x1p+",
        "0x1.fffffffffffffp1023", "0x1.fffffffffffff8p1023", "0x1p1024", "0x1p-1074",
        "0x1p-1075", "0x1.0000000000001p-1075", "0x3p-1076", "0x1p-1022", "0x0.fffffffffffffp-1022",
        "0x1.00000000000008p0", "0x1.00000000000018p0", "0x1.000000000000080000000001p0",
        "0x10000000000000000000000000000000p-128", "0x0.00000000000000000000000001p104",
        "0x8000000000000001p-1138", "0x8000000000000000p-1138", "0x80000000000000000001p-1154",
        "0xffffffffffffffffp-1139", "0x1p-1076", "0x1p-99999999999",
        "1e308", "1.7976931348623157e308", "1.7976931348623158e308", "1.7976931348623159e308",
        "1e309", "-1e400", "2.2250738585072014e-308", "2.2250738585072011e-308",
        "4.9406564584124654e-324", "4.9e-324", "2.4703282292062327e-324",
        "2.4703282292062328e-324", "1e-400", "0e999999", "1e99999999999999999999",
        "9007199254740993", "9007199254740992.5", "9007199254740993.0000000000000000001",
        "0.1", "0.30000000000000004", "123456789012345678901234567890",
        "2.225073858507201136057409796709131975934819546351645648e-308",
    };
    char buf[256];
    unsigned i;
    for (i = 0; i < sizeof fixed / sizeof fixed[0]; i++) one(fixed[i]);
    for (i = 0; i < 20000; i++) {
        random_decimal(buf);
        one(buf);
    }
    for (i = 0; i < 5000; i++) {
        random_hex(buf);
        one(buf);
    }
    {   /* a digit string longer than any double needs: 800 digits, a 5 at the end */
        static char big[1024];
        memset(big, '0', 801);
        big[0] = '1';
        big[1] = '.';
        big[800] = '5';
        big[801] = '\0';
        one(big);
        memcpy(big, "0.", 2);
        one(big);
    }
    /* snprintf: the conversions the module uses, and the ones it does not */
    fmt("%s:%ld: %s", "a.tracks", 12L, "expected \"views N\"");
    fmt("%s: %s", "f", "cannot open: No such file");
    fmt("%s.%03d.corners", "house", 7);
    fmt("%03d.corners", 123);
    fmt("%03d|%-5d|%5d|%05d|%-05d|%d", -1, 42, -42, -42, 7, 0);
    fmt("%.60s...: path too long (%lu)", "0123456789012345678901234567890123456789012345678901234567890123456789", 4095UL);
    fmt("cannot allocate a %lu-byte workspace", 4294967295UL);
    fmt("reconstruction failed at stage %d: %s", 3, "degenerate");
    fmt("%i %u %x %zu %lld %llu", -2147483647 - 1, 4294967295u, 0xbeefu, (size_t)99, -9223372036854775807LL - 1, 18446744073709551615ULL);
    fmt("%.3d|%.0d|%5.2d|%-6.3d|%c|%3c|%%", 7, 0, -3, 12, 'q', 'r');
    fmt("%.0s|%.2s|%-8s|%8s|%.10s", "abc", "abc", "ab", "ab", "short");
    return 0;
}

/* snprintf into buffers of 0, 5 and 200 bytes: the return value and what
 * was stored (n and the text; the 5-byte buffer shows the truncation) */
#include <stdarg.h>
static void fmt(const char *f, ...)
{
    char big[200], small[5] = "zzzz";
    va_list ap;
    int r0, r5, r;
    va_start(ap, f); r0 = vsnprintf(NULL, 0, f, ap); va_end(ap);
    va_start(ap, f); r5 = vsnprintf(small, sizeof small, f, ap); va_end(ap);
    va_start(ap, f); r = vsnprintf(big, sizeof big, f, ap); va_end(ap);
    printf("fmt %d %d %d [%s] [%s]\n", r0, r5, r, small, big);
}

/* embedded/tools/flopcount.hpp - the instrumented native build behind the
 * floating-point operation counts of docs/bench/embedded.md.
 *
 * The library's C sources are compiled as C++ with this header forced in
 * first (g++ -x c++ -fpermissive -include flopcount.hpp): `double` becomes
 * the counting type cd, whose operators count every + - * / and sqrt (and,
 * separately, calls of exp/log/trig/pow: "fun") in the global mvg_flops.
 * Comparisons, fabs, fmin/fmax, copysign, negation and conversions are not
 * counted.  The results are bit-identical to the plain double build (cd
 * stores a double and applies the same operation).  Tool only: the
 * library itself is C99 and knows nothing of this.
 */
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <cfloat>
#include <cstdint>
#include <cstddef>
#include <climits>
struct mvg_flops_t { unsigned long long add, mul, div, sqrt, fun; };
extern mvg_flops_t mvg_flops;
struct cd {
    double v;
    cd() = default;
    cd(double x) : v(x) {}
    explicit operator int() const { return (int)v; }
    explicit operator long() const { return (long)v; }
    explicit operator unsigned() const { return (unsigned)v; }
    explicit operator unsigned long() const { return (unsigned long)v; }
    explicit operator long long() const { return (long long)v; }
    explicit operator unsigned long long() const { return (unsigned long long)v; }
    explicit operator float() const { return (float)v; }
    explicit operator bool() const { return v != 0; }
    cd &operator+=(cd b) { mvg_flops.add++; v += b.v; return *this; }
    cd &operator-=(cd b) { mvg_flops.add++; v -= b.v; return *this; }
    cd &operator*=(cd b) { mvg_flops.mul++; v *= b.v; return *this; }
    cd &operator/=(cd b) { mvg_flops.div++; v /= b.v; return *this; }
    cd operator-() const { return cd(-v); }
    cd operator+() const { return *this; }
    cd &operator++() { mvg_flops.add++; v += 1; return *this; }
    cd &operator--() { mvg_flops.add++; v -= 1; return *this; }
};
inline cd operator+(cd a, cd b) { mvg_flops.add++; return cd(a.v + b.v); }
inline cd operator-(cd a, cd b) { mvg_flops.add++; return cd(a.v - b.v); }
inline cd operator*(cd a, cd b) { mvg_flops.mul++; return cd(a.v * b.v); }
inline cd operator/(cd a, cd b) { mvg_flops.div++; return cd(a.v / b.v); }
inline bool operator<(cd a, cd b) { return a.v < b.v; }
inline bool operator>(cd a, cd b) { return a.v > b.v; }
inline bool operator<=(cd a, cd b) { return a.v <= b.v; }
inline bool operator>=(cd a, cd b) { return a.v >= b.v; }
inline bool operator==(cd a, cd b) { return a.v == b.v; }
inline bool operator!=(cd a, cd b) { return a.v != b.v; }
inline bool operator!(cd a) { return a.v == 0; }
inline cd sqrt(cd a) { mvg_flops.sqrt++; return cd(std::sqrt(a.v)); }
inline cd fabs(cd a) { return cd(std::fabs(a.v)); }
inline cd fmax(cd a, cd b) { return cd(std::fmax(a.v, b.v)); }
inline cd fmin(cd a, cd b) { return cd(std::fmin(a.v, b.v)); }
inline cd copysign(cd a, cd b) { return cd(std::copysign(a.v, b.v)); }
inline cd floor(cd a) { return cd(std::floor(a.v)); }
inline cd ceil(cd a) { return cd(std::ceil(a.v)); }
inline cd round(cd a) { return cd(std::round(a.v)); }
inline cd ldexp(cd a, int e) { return cd(std::ldexp(a.v, e)); }
inline cd frexp(cd a, int *e) { return cd(std::frexp(a.v, e)); }
#define MVG_CD_FUN1(f) inline cd f(cd a) { mvg_flops.fun++; return cd(std::f(a.v)); }
MVG_CD_FUN1(exp) MVG_CD_FUN1(log) MVG_CD_FUN1(log10) MVG_CD_FUN1(log1p) MVG_CD_FUN1(expm1)
MVG_CD_FUN1(sin) MVG_CD_FUN1(cos) MVG_CD_FUN1(tan) MVG_CD_FUN1(asin) MVG_CD_FUN1(acos)
MVG_CD_FUN1(atan) MVG_CD_FUN1(sinh) MVG_CD_FUN1(cosh) MVG_CD_FUN1(tanh) MVG_CD_FUN1(cbrt)
inline cd atan2(cd a, cd b) { mvg_flops.fun++; return cd(std::atan2(a.v, b.v)); }
inline cd pow(cd a, cd b) { mvg_flops.fun++; return cd(std::pow(a.v, b.v)); }
inline cd hypot(cd a, cd b) { mvg_flops.fun++; return cd(std::hypot(a.v, b.v)); }
inline cd fmod(cd a, cd b) { mvg_flops.fun++; return cd(std::fmod(a.v, b.v)); }
inline bool isfinite(cd a) { return std::isfinite(a.v); }
inline bool isnan(cd a) { return std::isnan(a.v); }
inline bool isinf(cd a) { return std::isinf(a.v); }
inline int signbit(cd a) { return std::signbit(a.v); }
inline int fpclassify(cd a) { return std::fpclassify(a.v); }
using std::isfinite; using std::isnan; using std::isinf;
#undef isfinite
#define double cd
#define restrict __restrict

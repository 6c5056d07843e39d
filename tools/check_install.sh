#!/bin/sh
# tools/check_install.sh - install mvg as a user would and build against it
# (make check-install; in CI through ci-extra).  In a scratch directory:
#   1. make install DESTDIR=stage PREFIX=/usr: the staged tree holds the
#      expected files (and nothing under the real /usr is touched);
#   2. make install PREFIX=scratch/usr, then with nothing but
#      `pkg-config --cflags --libs mvg` (PKG_CONFIG_PATH pointing there)
#      build and run a program (shared library), and the same with
#      mvgio; build it against libmvg.a with no -lm (the library needs
#      no libm); check the guard (compiled for float, linked with the
#      double library: the link must fail); check libmvg.so's soname, that
#      it needs only libc and exports only mvg_ names (no mvg__);
#   3. CMake (when cmake is on the machine): find_package(mvg 0.1) and
#      mvg::mvg / mvg::mvgio, build and run;
#   4. make uninstall leaves no file behind.
# Exit 0 when all pass; each failure says what.
set -eu
MAKE=${MAKE:-make}
top=$(pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mvg-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "check-install: FAIL: $*" >&2; exit 1; }
say() { echo "check-install: $*"; }
q() { "$@" > "$tmp/log" 2>&1 || { cat "$tmp/log" >&2; fail "$*"; }; }

ver=$(sed -n 's/^#define MVG_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\).*/\2/p' include/mvg/version.h | paste -sd. -)
major=${ver%%.*}

# ---- 1. staged install
q $MAKE --no-print-directory install DESTDIR="$tmp/stage" PREFIX=/usr
for f in bin/mvg lib/libmvg.a lib/libmvgio.a lib/libmvg.so lib/libmvg.so.$major lib/libmvg.so.$ver \
         lib/libmvgio.so.$major include/mvg.h include/mvg/core.h include/mvg/version.h \
         lib/pkgconfig/mvg.pc lib/pkgconfig/mvgio.pc lib/cmake/mvg/mvgConfig.cmake \
         lib/cmake/mvg/mvgConfigVersion.cmake share/man/man1/mvg.1 share/doc/mvg/LICENSE; do
  [ -e "$tmp/stage/usr/$f" ] || fail "staged install lacks /usr/$f"
done
grep -q '^prefix=/usr$' "$tmp/stage/usr/lib/pkgconfig/mvg.pc" || fail "staged mvg.pc does not say prefix=/usr"
say "DESTDIR install: $(cd "$tmp/stage" && find . -type f -o -type l | wc -l) files under DESTDIR/usr, pc prefix=/usr"

# ---- 2. real install into a scratch prefix, pkg-config only
p="$tmp/usr"
q $MAKE --no-print-directory install PREFIX="$p"
export PKG_CONFIG_PATH="$p/lib/pkgconfig"
[ "$(pkg-config --modversion mvg)" = "$ver" ] || fail "pkg-config --modversion mvg is $(pkg-config --modversion mvg), header says $ver"
cat > "$tmp/prog.c" <<'C'
/* a user's first program: eigenvalues of a 3x3 matrix through an arena */
#include <stdio.h>
#include <mvg.h>
int main(void)
{
    static unsigned char buf[4096];
    mvg_real A[9] = {2, 1, 0, 1, 2, 0, 0, 0, 3}, w[3], V[9];
    mvg_arena ws;
    mvg_status st;
    if (mvg_eig_workspace(3) > sizeof buf) return 3;
    mvg_arena_init(&ws, buf, sizeof buf);
    st = mvg_eig_jacobi(3, A, 3, w, V, 3, NULL, &ws);
    if (st != MVG_OK) { printf("%s\n", mvg_strerror(st)); return 1; }
    printf("mvg %s (%s): eigenvalues %.6f %.6f %.6f\n", mvg_version(NULL, NULL, NULL),
           mvg_version_real(), (double)w[0], (double)w[1], (double)w[2]);
    return 0;
}
C
cat > "$tmp/progio.c" <<'C'
/* mvgio: write a two-view track file and read it back */
#include <stdio.h>
#include <mvg.h>
#include <mvg/tracks_io.h>
int main(int argc, char **argv)
{
    mvg_obs o[2] = {{0, 0, 1.5, 2.5}, {1, 0, 3.5, 4.5}};
    mvg_tracks t, r;
    char err[256];
    int n;
    if (argc < 2) return 2;
    t.n_views = 2; t.n_tracks = 1; t.n_obs = 2; t.obs = o;
    if (mvg_tracks_write(argv[1], &t, err, sizeof err) != MVG_OK) { puts(err); return 1; }
    if (mvg_tracks_read(argv[1], &r, err, sizeof err) != MVG_OK) { puts(err); return 1; }
    printf("read %d views, %d tracks, %d observations\n", r.n_views, r.n_tracks, r.n_obs);
    n = r.n_obs;
    mvg_tracks_free(&r);
    return n == 2 ? 0 : 1;
}
C
cd "$tmp"
# shellcheck disable=SC2046
q cc -std=c99 -Wall -Werror prog.c $(pkg-config --cflags --libs mvg) -o prog
out=$(LD_LIBRARY_PATH="$p/lib" ./prog) || fail "prog (shared) exited $?"
case $out in *"eigenvalues 1.000000 3.000000 3.000000"*|*"eigenvalues 3.000000 3.000000 1.000000"*) ;;
  *) fail "prog printed '$out'";; esac
say "pkg-config --cflags --libs mvg: built and ran against libmvg.so: $out"
q cc -std=c99 -Wall -Werror progio.c $(pkg-config --cflags --libs mvgio) -o progio
out=$(LD_LIBRARY_PATH="$p/lib" ./progio "$tmp/t.tracks") || fail "progio exited $?: $out"
say "pkg-config --cflags --libs mvgio: $out"
# static, and no -lm: the library must not need libm
q cc -std=c99 prog.c $(pkg-config --cflags mvg) "$(pkg-config --variable=libdir mvg)/libmvg.a" -o prog_static
./prog_static > /dev/null || fail "prog_static"
say "static link with libmvg.a alone (no -lm): ok"
# the guard: a float program against the double library (or the reverse) must not link
other=-DMVG_REAL_FLOAT; grep -q MVG_REAL_FLOAT "$p/lib/pkgconfig/mvg.pc" && other=-UMVG_REAL_FLOAT
if cc -std=c99 prog.c $(pkg-config --cflags mvg) $other "$(pkg-config --variable=libdir mvg)/libmvg.a" -o prog_bad 2> guard.log; then
  fail "a program compiled with $other linked against the installed library"
fi
grep -q "undefined reference to .mvg_arena_init" guard.log || { cat guard.log; fail "mismatch failed to link, but not on the guard"; }
say "precision mismatch ($other): link fails ($(grep -o "undefined reference to .[a-z_0-9]*" guard.log | sort -u | tr '\n' ' '))"
# the shared library: soname, dependencies, exports
so="$p/lib/libmvg.so.$ver"
soname=$(readelf -d "$so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
[ "$soname" = "libmvg.so.$major" ] || fail "soname '$soname'"
needed=$(readelf -d "$so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')
case $needed in "libc.so.6 ") ;; *) fail "libmvg.so needs '$needed' (only libc expected)";; esac
bad=$(nm -D --defined-only "$so" | awk '{print $3}' | grep -vE '^mvg_[a-zA-Z0-9]' || true)
[ -z "$bad" ] || fail "libmvg.so exports non-API symbols: $bad"
n=$(nm -D --defined-only "$so" | wc -l)
iobad=$(nm -D --defined-only "$p/lib/libmvgio.so.$ver" | awk '{print $3}' | grep -vE '^mvg_[a-zA-Z0-9]' || true)
[ -z "$iobad" ] || fail "libmvgio.so exports non-API symbols: $iobad"
say "libmvg.so: soname $soname, needs $needed, $n exported symbols, all mvg_ API (no mvg__)"

# ---- 3. CMake
if command -v cmake > /dev/null 2>&1; then
  mkdir -p cm
  cp prog.c progio.c cm/
  cat > cm/CMakeLists.txt <<'CM'
cmake_minimum_required(VERSION 3.13)
project(mvg_user C)
find_package(mvg 0.1 REQUIRED)
add_executable(prog prog.c)
target_link_libraries(prog mvg::mvg)
add_executable(progio progio.c)
target_link_libraries(progio mvg::mvgio)
add_executable(prog_static prog.c)
target_link_libraries(prog_static mvg::mvg_static)
CM
  q cmake -S cm -B cm/build -DCMAKE_PREFIX_PATH="$p"
  q cmake --build cm/build
  out=$(cm/build/prog) || fail "cmake prog"
  cm/build/progio "$tmp/t2.tracks" > /dev/null || fail "cmake progio"
  cm/build/prog_static > /dev/null || fail "cmake prog_static"
  say "CMake find_package(mvg 0.1): mvg::mvg, mvg::mvgio, mvg::mvg_static built and ran: $out"
else
  say "cmake not installed: CMake package not tested"
fi
"$p/bin/mvg" help > /dev/null || fail "installed mvg help"
MANPATH="$p/share/man" man -w mvg > /dev/null 2>&1 || say "man -w mvg did not find the page (man-db not configured?)"

# ---- 4. uninstall
cd "$top"
q $MAKE --no-print-directory uninstall PREFIX="$p"
left=$(find "$p" -type f -o -type l)
[ -z "$left" ] || fail "uninstall left: $left"
q $MAKE --no-print-directory uninstall DESTDIR="$tmp/stage" PREFIX=/usr
left=$(find "$tmp/stage" -type f -o -type l)
[ -z "$left" ] || fail "uninstall (DESTDIR) left: $left"
say "uninstall: nothing left (PREFIX and DESTDIR installs)"

#!/bin/sh
# tools/check_nm.sh - what a built library asks of the rest of the program.
#
#   tools/check_nm.sh NM LIB [cholmod]   core library (libmvg.a): every
#       undefined symbol that no member of LIB defines must be one of the C
#       runtime's memcpy, memmove, memset, memcmp (the compiler may emit
#       calls to them for struct copies and loops), or a compiler-runtime
#       helper (libgcc's __aeabi_* / __*df*, soft float and 64-bit division
#       on Cortex-M).  So: no libm (sqrt, fmin, fmax, ...), no heap, no
#       stdio, no errno.  With `cholmod`, CHOLMOD's cholmod_* and the heap
#       are allowed too (the one back end that may allocate, native only).
#   tools/check_nm.sh nm-io LIB          file layer (libmvgio.a): anything
#       from the C library (stdio, heap, strtod, libm), but no symbol of
#       libmvg's private (mvg__) namespace other than its own.
#   NM is the nm of the target (nm, arm-none-eabi-nm).  Prints one line;
#   exit 1 (listing the offenders) on failure.
set -eu
nm_mode=$1; lib=$2; extra=${3:-}
case $nm_mode in nm-io) NM=nm ;; *) NM=$nm_mode ;; esac
[ -f "$lib" ] || { echo "check_nm: $lib: no such library" >&2; exit 1; }
tmp=${TMPDIR:-/tmp}/check_nm.$$
trap 'rm -f "$tmp".d "$tmp".u' EXIT
"$NM" -g --defined-only "$lib" 2>/dev/null | awk 'NF >= 3 {print $3}' | sort -u > "$tmp".d
"$NM" -u "$lib" 2>/dev/null | awk 'NF >= 2 && $1 == "U" {print $2} NF == 1 && $1 !~ /:$/ {print $1}' | sort -u > "$tmp".u
ext=$(comm -23 "$tmp".u "$tmp".d)
if [ "$nm_mode" = nm-io ]; then
    bad=$(printf '%s\n' "$ext" | grep -E '^mvg__' | grep -vE '^mvg__(js|io)_' || true)
    what="its own mvg__js_/mvg__io_ helpers and the C library"
else
    allow='^(memcpy|memmove|memset|memcmp)$|^__aeabi_|^__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord|fix|fixuns|float|floatun|extend|trunc)[a-z]*[sdt]f[0-9]?$|^__(u?divdi3|u?moddi3|clz[sd]i2)$'
    what="C runtime: memcpy memmove memset memcmp; compiler helpers"
    if [ "$extra" = cholmod ]; then
        allow="$allow|^cholmod_|^(malloc|calloc|realloc|free)$"
        what="$what; CHOLMOD and the heap (the cholmod back end)"
    fi
    bad=$(printf '%s\n' "$ext" | grep -vE "$allow" | grep . || true)
fi
n=$(printf '%s\n' "$ext" | grep -c . || true)
if [ -n "$bad" ]; then
    echo "check_nm: $lib references symbols outside ($what):"
    printf '  %s\n' $bad
    exit 1
fi
echo "check_nm: $lib: $n external references, all in ($what): $(printf '%s ' $ext | cut -c1-200)"

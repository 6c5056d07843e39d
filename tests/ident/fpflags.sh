#!/bin/sh
# tests/ident/fpflags.sh NAME FLAGS... - the flags a library build must keep
# for the same answer on every target (README, "The same answer on every
# target"): ISO C99 (-std=c99, not gnu99: GCC's GNU modes contract a*b + c
# into a fused multiply-add where the FPU has one, e.g. Cortex-M4F/M7), and
# -ffp-contract=off as the last word on contraction (clang contracts within
# an expression even in ISO mode).  Refuses every flag that lets the
# compiler change a result: -ffast-math, -Ofast, -funsafe-math-optimizations,
# -fassociative-math, -freciprocal-math, -ffinite-math-only,
# -fno-signed-zeros, -fcx-limited-range, -mrelaxed-simd.  Exit status 1 on
# any violation, naming it.
name=$1; shift
std=""; contract=""; bad=""
for f in "$@"; do
    case "$f" in
        -std=*) std=${f#-std=} ;;
        -ffp-contract=*) contract=${f#-ffp-contract=} ;;
        -ffast-math|-Ofast|-funsafe-math-optimizations|-fassociative-math|-freciprocal-math|\
        -ffinite-math-only|-fno-signed-zeros|-fcx-limited-range|-mrelaxed-simd)
            bad="$bad $f" ;;
    esac
done
ok=1
[ "$std" = c99 ] || { echo "fp flags: $name: -std=${std:-(none)}, must be -std=c99"; ok=0; }
[ "$contract" = off ] || { echo "fp flags: $name: -ffp-contract=${contract:-(default)}, must be -ffp-contract=off"; ok=0; }
[ -z "$bad" ] || { echo "fp flags: $name: value-changing flags:$bad"; ok=0; }
[ "$ok" = 1 ] && echo "fp flags: $name: -std=c99 -ffp-contract=off, nothing value-changing"
[ "$ok" = 1 ]

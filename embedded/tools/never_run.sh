#!/bin/bash
# embedded/tools/never_run.sh - the functions of the M7 pipeline program
# (build/embedded/m7/pipeline_min.elf) that the small-RAM 15 x 50 run never
# calls, and their M7 bytes: the library's sources built natively with gcov
# (-O0 --coverage, a scratch directory) around embedded/tools/pipeline_native.c,
# one `EMB_LOWMEM=1 ... stages 15 50 1 1` run (the minimal program's call,
# options and scene), then every function gcov saw with no line executed,
# joined by name with the program's symbols (arm-none-eabi-nm -S).  A lower
# bound of the code that run leaves unused: static functions the M7 build
# inlined are not symbols there, and a function that ran a few lines counts
# as used.  Host tool (flash notes, embedded/flash_notes.md); prints
# "bytes function" lines, largest first, then the total.
set -eu
D=${EMB_DIR:-build/embedded}
P=$D/m7/pipeline_min.elf
W=${TMPDIR:-/tmp}/mvg-never-run.$$
[ -f $P ] || { echo "never_run.sh: $P missing (make $P)" >&2; exit 1; }
mkdir -p $W
trap 'rm -rf $W' EXIT
srcs=$(find src -name '*.c' ! -name 'ba_cholmod.c' ! -path 'src/io/*')
( cd $W && ${CC:-cc} -std=c99 -O0 --coverage -ffp-contract=off -fno-math-errno \
    -include $OLDPWD/src/core/libc_only.h -I$OLDPWD/include -I$OLDPWD/src \
    $OLDPWD/embedded/tools/pipeline_native.c $(for f in $srcs; do echo $OLDPWD/$f; done) -lm -o pn )
( cd $W && EMB_LOWMEM=1 ./pn stages 15 50 1 1 > run.txt )
( cd $W && for f in *.gcda; do gcov -f -n "$f" 2>/dev/null; done ) |
    awk '/^Function/ { fn = $2; gsub(/\047/, "", fn) }
         /^Lines executed/ && fn != "" { split($2, a, ":"); if (a[2] == "0.00%") print fn; fn = "" }' |
    sort -u > $W/never.txt
arm-none-eabi-nm -S -t d $P | awk '$3 ~ /[tT]/ { n = $4; sub(/\.(part|constprop|isra)\.[0-9]+$/, "", n); print n, $2 + 0 }' |
    sort > $W/m7.txt
join $W/never.txt $W/m7.txt | awk '{ print $2, $1 }' | sort -nr > $W/out.txt
cat $W/out.txt
awk '{ s += $1 } END { printf "total %d bytes in %d functions\n", s, NR }' $W/out.txt

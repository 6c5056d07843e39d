#!/bin/sh
# embedded/run-qemu.sh "QEMU ARGS" TIMEOUT LABEL IMAGE... - run each test image
# under QEMU with semihosting, bounded by timeout; sum the suites'
# "<group>: N passed, N failed, N skipped" lines.  An image that times out,
# faults or exits nonzero without a summary counts as one failed test.
# Last line: "N passed, N failed".  Exit status 0 only if nothing failed.
qemu=$1; tmo=$2; label=$3; shift 3
pass=0; fail=0; skip=0; bad=""
for img in "$@"; do
    log=${img%.elf}.log
    timeout "$tmo" $qemu -nographic -monitor none -serial none \
        -chardev stdio,id=sh0 -semihosting-config enable=on,target=native,chardev=sh0 \
        -kernel "$img" >"$log" 2>&1 </dev/null
    rc=$?
    sum=$(grep -E '^[^ ]+: [0-9]+ passed, [0-9]+ failed, [0-9]+ skipped$' "$log" |
          awk '{p+=$2; f+=$4; s+=$6} END {print p+0, f+0, s+0}')
    set -- $sum "$@"
    p=$1; f=$2; s=$3; shift 3
    grep -E '^\[  (FAILED|SKIPPED) \]|^\[   LINE   \]|^\*\*\*|^\[  SKIP' "$log" | sed "s|^|  $label $(basename "$img" .elf): |"
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1
        [ "$rc" -eq 124 ] && why="timeout after ${tmo}s" || why="exit status $rc"
        echo "  $label $(basename "$img" .elf): $why (log: $log)"
    fi
    printf '%-6s %-28s %4d passed, %d failed, %d skipped\n' "$label" "$(basename "$img" .elf)" "$p" "$f" "$s"
    pass=$((pass + p)); fail=$((fail + f)); skip=$((skip + s))
    [ "$f" -ne 0 ] && bad="$bad $(basename "$img" .elf) ($log)"
done
[ -n "$bad" ] && echo "$label failing:$bad"
echo "$label: $skip skipped (not counted below)"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

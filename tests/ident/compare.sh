#!/bin/sh
# tests/ident/compare.sh - compare the outputs of tests/ident/ident.c from
# several targets (make check-identical).
#
#   compare.sh GROUP REF_LABEL=REF_FILE LABEL=FILE...
#       Every FILE must be a complete run (first line "ident real=...",
#       one "<scene> digest" line per scene, "all digest", last line
#       "ident end") and equal REF_FILE byte for byte.  On a difference,
#       names the first output that differs (scene, output, both lines) and
#       counts the differing lines and scenes.  Exit status 0 only if all
#       are identical.
#   compare.sh --selftest REF_FILE
#       The comparison must fail, naming the output, on a copy of REF_FILE
#       with one value changed, and on a truncated copy: a check that
#       cannot fail is no check.
set -u

# complete FILE LABEL: the run finished and printed every scene
complete() {
    f=$2
    if [ ! -s "$f" ]; then echo "  $1: no output ($f)"; return 1; fi
    n=$(sed -n '1s/^ident real=[a-z]* bytes=[0-9]* scenes=\([0-9]*\)$/\1/p' "$f")
    if [ -z "$n" ]; then echo "  $1: not an ident run ($f: $(head -1 "$f"))"; return 1; fi
    got=$(grep -c '^[^ ]* digest [0-9a-f]\{16\}$' "$f")
    last=$(tail -1 "$f")
    if [ "$got" -ne $((n + 1)) ] || [ "$last" != "ident end" ]; then
        echo "  $1: incomplete or failed run ($f: $((got - 1)) of $n scenes, last line: $last)"
        return 1
    fi
    return 0
}

# first_diff REF_LABEL REF LABEL FILE: describe where FILE departs from REF
first_diff() {
    awk -v rl="$1" -v ol="$3" '
        NR == FNR { ref[FNR] = $0; nref = FNR; next }
        {
            n = FNR
            if (n > nref || $0 != ref[n]) {
                nd++
                split(n <= nref ? ref[n] : $0, w, " ")
                if (!(w[1] in seen)) { seen[w[1]] = 1; scenes = scenes " " w[1] }
                if (!first) {
                    first = n
                    split($0, o, " ")
                    printf "  first difference, line %d: scene %s, output %s\n", n, o[1], o[2]
                    printf "    %-14s %s\n", rl ":", (n <= nref ? ref[n] : "(end of output)")
                    printf "    %-14s %s\n", ol ":", $0
                }
            }
        }
        END {
            if (FNR < nref) { nd += nref - FNR; if (!first) printf "  %s ends at line %d of %d\n", ol, FNR, nref }
            printf "  %d lines differ; scenes with a difference:%s\n", nd, scenes
        }' "$2" "$4"
}

compare() {
    group=$1; shift
    ref_label=${1%%=*}; ref=${1#*=}; shift
    ok=1; same="$ref_label"
    complete "$ref_label" "$ref" || ok=0
    for a in "$@"; do
        l=${a%%=*}; f=${a#*=}
        if ! complete "$l" "$f"; then ok=0; continue; fi
        [ "$ok" = 1 ] || continue
        if cmp -s "$ref" "$f"; then
            same="$same = $l"
        else
            echo "check-identical $group: $l DIFFERS from $ref_label"
            first_diff "$ref_label" "$ref" "$l" "$f"
            ok=0
        fi
    done
    if [ "$ok" = 1 ]; then
        n=$(grep -c '^[^ ]* digest ' "$ref")
        all=$(sed -n 's/^all digest //p' "$ref")
        vals=$(grep -vc ' digest \| input \|^ident ' "$ref")
        echo "check-identical $group: $same: bit-identical, $((n - 1)) scenes, $vals outputs, all digest $all"
        return 0
    fi
    echo "check-identical $group: FAILED"
    return 1
}

if [ "${1:-}" = "--selftest" ]; then
    ref=$2; tmp=${ref%.txt}.selftest
    fail=0
    # one value of one output changed (the sign of X[0]'s first coordinate)
    awk '!done && $2 == "X[0]" { $3 = (substr($3, 1, 1) == "-") ? substr($3, 2) : "-" $3; done = 1 } { print }' \
        "$ref" > "$tmp.value"
    out=$(compare selftest ref="$ref" perturbed="$tmp.value")
    if [ $? -eq 0 ] || ! echo "$out" | grep -q 'output X\[0\]$'; then
        echo "compare.sh selftest: a changed X[0] was not reported:"; echo "$out"; fail=1
    fi
    # a run that stopped early
    head -n 40 "$ref" > "$tmp.short"
    if compare selftest ref="$ref" short="$tmp.short" > /dev/null; then
        echo "compare.sh selftest: a truncated run was not reported"; fail=1
    fi
    rm -f "$tmp.value" "$tmp.short"
    [ "$fail" = 0 ] && echo "compare.sh selftest: a changed value and a truncated run are reported"
    exit $fail
fi

compare "$@"

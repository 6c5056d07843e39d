#!/bin/sh
# tools/check_layers.sh - the layering of DESIGN.md, from the #include lines
# (make check-layers; in CI through ci-extra).
#
# Layers, lowest first: core < linalg < opt < geom < recon < io ("each
# layer uses only the layers above it" in DESIGN.md's table).  Checked:
#   1. src/L/*.c and *.h include public headers (mvg/X.h) of layer <= L only;
#   2. include/mvg/X.h includes public headers of layer <= X's only;
#   3. no file includes another layer's private header (src/M/*.h from
#      outside src/M) -- tests/ and tools/ may include the private header
#      of the layer they test (listed, not a failure);
#   4. no file anywhere includes a .c file of src/ (tools and tests link the
#      library instead);
#   5. private names by module: every mvg__ name in src/geom carries
#      mvg__geom_, in the dense LM's files (src/opt/lm*) mvg__lm_ (the
#      modules that follow the rule so far; the others' unprefixed names
#      are counted in a note).
# Then tools/long_functions.sh lists the library functions over 150 lines
# (informational).
# Every public header must be in the table below: a new header is added
# with its layer.  Prints each violation as FILE:LINE: what; exit 1 if any.
set -eu
layer_of_hdr() {
    case $1 in
    core.h|tracks.h|version.h) echo 0 ;;
    blas.h|chol.h|eig.h|lu.h|mat3.h|qr.h|svd.h) echo 1 ;;
    ba.h|lm.h|lp.h|lp_margin.h) echo 2 ;;
    camera.h|fundamental.h|homography.h|horn.h|normalize.h|refine.h|resection.h|rotation.h|tensor.h|triangulate.h) echo 3 ;;
    affine.h|daq.h|kanatani.h|projfact.h|recon.h|synth.h) echo 4 ;;
    bal_io.h|model_io.h|mps.h|nist.h|tracks_io.h) echo 5 ;;
    *) echo "" ;;
    esac
}
layer_of_dir() {
    case $1 in core) echo 0 ;; linalg) echo 1 ;; opt) echo 2 ;; geom) echo 3 ;; recon) echo 4 ;; io) echo 5 ;; *) echo "" ;; esac
}
name_of() { case $1 in 0) echo core ;; 1) echo linalg ;; 2) echo opt ;; 3) echo geom ;; 4) echo recon ;; 5) echo io ;; esac; }
bad=0; notes=0; nfiles=0
viol() { echo "check-layers: $1"; bad=$((bad + 1)); }

for h in include/mvg/*.h; do
    [ -n "$(layer_of_hdr "$(basename "$h")")" ] || viol "$h: not in tools/check_layers.sh's table of layers"
done

# every #include line of the tree's C sources, judged in one awk pass
files=$(find src include tools tests embedded wasm \( -name '*.[ch]' -o -name '*.inc' \) 2>/dev/null | sort)
known=$(find src -name '*.[ch]' | sort | tr '\n' ' ')
out=$(awk -v known="$known" -v table="$(for h in include/mvg/*.h; do printf '%s=%s ' "$(basename "$h")" "$(layer_of_hdr "$(basename "$h")")"; done)" '
function norm(p,   n, i, k, a, o) {
    n = split(p, a, "/"); k = 0
    for (i = 1; i <= n; i++) {
        if (a[i] == "" || a[i] == ".") continue
        if (a[i] == ".." && k > 0 && o[k] != "..") { k--; continue }
        o[++k] = a[i]
    }
    p = ""; for (i = 1; i <= k; i++) p = p (i > 1 ? "/" : "") o[i]
    return p
}
function lname(l) { return l == 0 ? "core" : l == 1 ? "linalg" : l == 2 ? "opt" : l == 3 ? "geom" : l == 4 ? "recon" : "io" }
function dirlayer(d) { return d == "core" ? 0 : d == "linalg" ? 1 : d == "opt" ? 2 : d == "geom" ? 3 : d == "recon" ? 4 : d == "io" ? 5 : -1 }
BEGIN {
    n = split(known, K, " "); for (i = 1; i <= n; i++) { have[K[i]] = 1; b = K[i]; sub(/.*\//, "", b); if (K[i] ~ /\.h$/) bybase[b] = K[i] }
    n = split(table, T, " "); for (i = 1; i <= n; i++) { split(T[i], kv, "="); hl[kv[1]] = kv[2] }
}
/^[ \t]*#[ \t]*include[ \t]*["<]/ {
    f = FILENAME; line = FNR; inc = $0
    sub(/^[ \t]*#[ \t]*include[ \t]*["<]/, "", inc); sub(/[">].*/, "", inc)
    total++
    split(f, P, "/")
    fl = -1
    if (P[1] == "src") fl = dirlayer(P[2])
    else if (f ~ /^include\/mvg\//) { b = f; sub(/.*\//, "", b); fl = (b in hl) ? hl[b] : -1 }
    else if (f == "include/mvg.h") fl = 4
    if (inc ~ /^mvg\/[^\/]*\.h$/) {
        b = substr(inc, 5)
        if (!(b in hl) || hl[b] == "") next
        if (fl >= 0 && hl[b] + 0 > fl) printf "V %s:%d: %s includes <%s> of the higher layer %s\n", f, line, lname(fl), inc, lname(hl[b])
        next
    }
    d = f; sub(/\/[^\/]*$/, "", d)
    t = norm(d "/" inc)
    if (!(t in have)) { b = inc; sub(/.*\//, "", b); t = (inc !~ /\// && (b in bybase)) ? bybase[b] : "" }
    if (t == "") next
    split(t, Q, "/")
    if (t ~ /^src\/.*\.c$/) { printf "V %s:%d: includes the library source %s (link the library; a tool uses the public API)\n", f, line, t; next }
    if (t ~ /^src\/[^\/]*\/[^\/]*\.h$/) {
        if (P[1] == "src" && P[2] == Q[2]) next
        if (P[1] == "src" || P[1] == "include") printf "V %s:%d: includes %s, the private header of another layer (%s)\n", f, line, t, Q[2]
        else printf "N %s:%d: white-box use of %s\n", f, line, t
    }
}
END { printf "T %d\n", total }' $files)
nfiles=$(printf '%s\n' "$out" | sed -n 's/^T //p')
notes=$(printf '%s\n' "$out" | grep -c '^N ' || true)
printf '%s\n' "$out" | sed -n 's/^N /check-layers: note: /p'
v=$(printf '%s\n' "$out" | sed -n 's/^V /check-layers: /p')
if [ -n "$v" ]; then printf '%s\n' "$v"; bad=$((bad + $(printf '%s\n' "$v" | wc -l))); fi
# 5: private prefixes by module (word = mvg__ then the rest of the name)
prefix_rule() {   # FILES PREFIX
    pre=$1; shift
    for f in "$@"; do
        grep -noE '\bmvg__[A-Za-z0-9_]+' "$f" | while IFS=: read -r ln name; do
            case $name in "$pre"*) ;; *) echo "check-layers: $f:$ln: private name $name without the module prefix $pre" ;; esac
        done
    done
}
pv=$( { prefix_rule mvg__geom_ src/geom/*.[ch]; prefix_rule mvg__lm_ src/opt/lm*.[ch]; } )
if [ -n "$pv" ]; then printf '%s\n' "$pv"; bad=$((bad + $(printf '%s\n' "$pv" | wc -l))); fi
for d in core linalg opt recon io; do
    n=$(grep -hoE '\bmvg__[A-Za-z0-9_]+' src/$d/*.[ch] 2>/dev/null | grep -vE "^mvg__(${d}|lm|ba|lp|recon|geom)_" | sort -u | wc -l)
    [ "$n" -eq 0 ] || echo "check-layers: note: src/$d: $n private names without a module prefix (mvg__<module>_)"
done
if [ "$bad" -ne 0 ]; then
    echo "check-layers: $bad violation(s) in $nfiles include lines and the private names"
    exit 1
fi
lf=$(sh tools/long_functions.sh 150)
if [ -n "$lf" ]; then
    echo "check-layers: note: library functions over 150 lines (tools/long_functions.sh):"
    printf '%s\n' "$lf" | sed 's/^/check-layers: note:   /'
fi
echo "check-layers: $nfiles include lines, layers core < linalg < opt < geom < recon < io respected ($notes white-box notes)"

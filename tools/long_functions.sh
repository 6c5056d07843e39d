#!/bin/sh
# tools/long_functions.sh - the library's long functions (make check-layers
# runs it; issue 17: "no library function over ~150 lines without a reason
# in its opening comment").
#
#   tools/long_functions.sh [LIMIT]     (default 150)
#
# Lists every function of src/*/*.c whose definition (from the line with
# its name to its closing brace) is longer than LIMIT lines, as
#   FILE:LINE: NAME: N lines (reason given | no reason)
# longest first.  A reason is a comment line containing "Long:" in the
# comment block just above the definition.  Functions are found by the
# house style: the body opens with "{" alone in column 0 and closes with
# "}" in column 0.  Informational: exit 0 (2 on a usage error).
set -eu
limit=${1:-150}
case $limit in *[!0-9]*|'') echo "usage: $0 [LIMIT]" >&2; exit 2 ;; esac
for f in $(find src -name '*.c' | sort); do
    awk -v lim="$limit" -v file="$f" '
    # the comment block and signature lines since the last top-level item
    !inbody && /^\/\*/ { if (!incom) com = ""; incom = 1 }
    incom { com = com "\n" $0; if ($0 ~ /\*\//) { incom = 0; pend = 1 }; next }
    !inbody && (/^typedef/ || /^#/ || /^\}/ || /^static const/) { pend = 0 }
    /^[A-Za-z_].*\(/ && !inbody { sigline = FNR; sig = $0; next }
    /^\{$/ && !inbody { inbody = 1; start = sigline; name = sig
        sub(/\(.*/, "", name); sub(/.*[ *]/, "", name)
        reason = (pend && com ~ /Long:/) ? "reason given" : "no reason"
        next }
    /^\}/ && inbody { inbody = 0; n = FNR - start + 1
        if (n > lim) printf "%d %s:%d: %s: %d lines (%s)\n", n, file, start, name, n, reason
        com = ""; pend = 0; next }
    ' "$f"
done | sort -rn | cut -d' ' -f2-

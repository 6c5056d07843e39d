#!/bin/bash
# embedded/footprint.sh - writes the footprint report (to stdout; make footprint puts it in build/footprint.md) from the
# artefacts `make footprint` builds: build/embedded/<target>/ objects, .su
# and .ci files, the M7 minimal program and the QEMU probe logs.
# Environment: EMB_DIR, EMB_STACK_MAX, LAYERS, PIPELINE_HDR, HEAP_SYMS.
set -eu  # no pipefail: "| head" closes pipes early by design
D=${EMB_DIR:-build/embedded}
SD=$D/tools/stackdepth
targets="m7 m4f m3"
declare -A tname=([m7]="Cortex-M7 fpv5-d16, double" [m4f]="Cortex-M4F fpv4-sp-d16, float" [m3]="Cortex-M3 soft, double")

sizes() { # objects... -> "text data bss" totals
    if [ $# -eq 0 ]; then echo "0 0 0"; return; fi
    arm-none-eabi-size -t "$@" | tail -1 | awk '{print $1, $2, $3}'
}
# A program linked with -flto (mk/embedded.mk, EMB_LTO_TARGETS) has its
# frames, call graph, GIMPLE and object beside it (PROGRAM.ltrans0.ltrans.*,
# one partition); the plain program those of its objects.
is_lto() { [ -f "$1.ltrans0.ltrans.ci" ]; }
reloc_objs() { # program target -> the objects whose relocations it links
    if is_lto $1; then ls $1.ltrans*.ltrans.o; else ls $D/$2/libmvg.a $D/$2/fp/*.o; fi
}
taken_list() { # program target -> file: the functions of the program whose
    # address is taken (a data relocation - table entry or literal pool - of a
    # linked object, not a call), the candidates of every indirect call for
    # embedded/tools/stackdepth -t
    local P=$1 t=$2 f=$1.taken.txt
    arm-none-eabi-nm $P | awk '$2 ~ /^[tTwW]$/ {print $3}' | sort -u > $f.syms
    for o in $(reloc_objs $P $t); do arm-none-eabi-objdump -r $o; done |
        awk '/^RELOCATION RECORDS FOR/ {sec=$4; next}
             sec !~ /debug|exidx|ARM.attributes/ && $2 ~ /R_ARM_ABS32|MOVW|MOVT|PREL31/ {print $3}' |
        sed 's/[+-]0x[0-9a-f]*$//' | sort -u | comm -12 $f.syms - > $f
    rm -f $f.syms
    echo $f
}
taken_data_list() { # program target -> file: those of them referenced from a data
    # section (a static initializer: not seen in the GIMPLE dumps, so taken as
    # reaching every indirect call; stackdepth -e)
    local P=$1 t=$2 f=$1.taken_data.txt
    for o in $(reloc_objs $P $t); do arm-none-eabi-objdump -r $o; done |
        awk '/^RELOCATION RECORDS FOR/ {sec=$4; next}
             sec !~ /debug|exidx|ARM.attributes|^\[\.text/ && $2 ~ /R_ARM_ABS32|MOVW|MOVT|PREL31/ {print $3}' |
        sed 's/[+-]0x[0-9a-f]*$//' | sort -u | comm -12 $1.taken.txt - > $f
    echo $f
}
code_section_refs() { # program target -> the relocations (outside debug
    # information) against a code section's symbol instead of a function's:
    # an address in code the taken list cannot name (none is expected: the
    # assembler keeps Thumb functions' own symbols in relocations)
    for o in $(reloc_objs $1 $2); do arm-none-eabi-objdump -r $o; done |
        awk '/^RELOCATION RECORDS FOR/ {sec=$4; next}
             sec !~ /debug|exidx|ARM.attributes/ && $2 ~ /R_ARM_ABS32|MOVW|MOVT|PREL31/ && $3 ~ /^\.text/ {print sec, $3}' | sort -u
}
dump_list() { # program target -> file: its GIMPLE dumps (-fdump-tree-optimized-lineno)
    # of the library and the program's objects, for stackdepth -d
    local P=$1 t=$2 f=$1.dumps.txt
    if is_lto $P; then ls $P.ltrans*.optimized > $f
    else ls $D/$t/src/*/*.optimized $D/$t/fp/pipeline_min.c.*.optimized $D/$t/fp/workload.c.*.optimized > $f; fi
    echo $f
}
sym_list() { # program -> file: its function symbols and addresses (stackdepth -s:
    # identical code folded into one function leaves two symbols at one address)
    arm-none-eabi-nm $1 | awk '$2 ~ /^[tTwW]$/ {print $1, $3}' > $1.syms.txt
    echo $1.syms.txt
}
leaf_ci() { # program -> file: the frames of the functions the call graphs
    # name without stack information (libc's memcpy, memset, ...), read from
    # the program's disassembly, as call-graph nodes for stackdepth: a
    # function counts when every branch of its code stays inside it (no call,
    # no jump into other code) and sp moves only by push/vpush/stmdb/
    # pre-indexed stores/sub sp,#N (their sum is its frame); else it is left
    # out (counted 0 by stackdepth and listed as external)
    local P=$1 f=$1.leaves.ci names
    names=$(cat $(if is_lto $P; then ls $P.ltrans*.ltrans.ci; else ls $D/$2/src/*/*.ci $D/$2/fp/*.ci; fi) |
            awk '/^node:/ && !/ bytes \(/ { if (match($0, /title: "[^":]*"/)) print substr($0, RSTART + 8, RLENGTH - 9) }' | sort -u)
    : > $f
    for n in $names; do
        arm-none-eabi-objdump -d --no-show-raw-insn $P | awk -v want="<$n>:" '
            function hex(h,   i, v, c) { v = 0; h = tolower(h); for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; if (c < 0) return -1; v = v * 16 + c }; return v }
            function regs(s,   a, i, k, r, m, lo, hi) { sub(/.*\{/, "", s); sub(/\}.*/, "", s); k = split(s, a, ","); m = 0
                for (i = 1; i <= k; i++) { r = a[i]; gsub(/ /, "", r)
                    if (r ~ /-/) { split(r, b, "-"); lo = substr(b[1], 2) + 0; hi = substr(b[2], 2) + 0; m += (hi - lo + 1) * (r ~ /^d/ ? 8 : 4) }
                    else m += (r ~ /^d/ ? 8 : 4) }
                return m }
            $2 == want { on = 1; lo = hex($1); next }
            on && /^$/ { done = 1; exit }
            on && $1 ~ /^[0-9a-f]+:$/ && $2 !~ /^\./ {
                a = $1; sub(/:$/, "", a); hi = hex(a) + 4; op = $2; if (op != "nop") last = $0
                if (op ~ /^(push|vpush)/ || (op ~ /^stmdb/ && $3 ~ /^sp!/)) fr += regs($0)
                else if (op ~ /^str/ && $0 ~ /\[sp, #-[0-9]+\]!/) { x = $0; sub(/.*\[sp, #-/, "", x); fr += x + 0 }
                else if (op ~ /^sub/ && $3 ~ /^sp,/) { if ($0 ~ /#[0-9]+/) { x = $0; sub(/.*#/, "", x); fr += x + 0 } else bad = 1 }
                else if ($3 ~ /^sp,/ && op !~ /^(add|ldr|pop|vpop|ldm)/) bad = 1
                if (op ~ /^(bl|blx)(\.|$)/ || (op ~ /^b/ && op !~ /^(bic|bfc|bfi)/ && $3 !~ /^lr$/ && $3 !~ /^[0-9a-f]+$/)) bad = 1
                if ((op ~ /^b/ && op !~ /^(bic|bfc|bfi|bx)/ && $3 ~ /^[0-9a-f]+$/) || op ~ /^cbn?z/) { t = (op ~ /^cb/) ? $4 : $3; t = hex(t); tg[++nt] = t }
                if (op ~ /^cbn?z/) { x = $3; sub(/,.*/, "", x); t = hex($4) }
            }
            END { if (!done && !on) exit; for (i = 1; i <= nt; i++) if (tg[i] < lo || tg[i] >= hi) bad = 1
                  # the last instruction returns or branches (no falling into the next symbol)
                  split(last, l, " "); if (!(l[2] ~ /^(bx|pop|ldmia\.w|b|b\.n|b\.w)$/ && (l[2] !~ /^(pop|ldm)/ || last ~ /pc/) && (l[2] != "bx" || l[3] == "lr"))) bad = 1
                  if (!bad) printf "node: { title: \"%s\" label: \"%s\\nthe linked program, disassembly\\n%d bytes (static)\" }\n", substr(want, 2, length(want) - 3), substr(want, 2, length(want) - 3), fr }' >> $f
    done
    echo $f
}
sd_args() { # program target [root] -> stackdepth's options and call graphs
    local P=$1 t=$2 tk cis
    tk=$(taken_list $P $t)
    if is_lto $P; then cis=$(ls $P.ltrans*.ltrans.ci)
    else cis=$(ls $D/$t/src/*/*.ci $D/$t/fp/pipeline_min.ci $D/$t/fp/workload.ci 2>/dev/null); fi
    echo "-t $tk -d $(dump_list $P $t) -e $(taken_data_list $P $t) -s $(sym_list $P) ${3:-main} $cis $(leaf_ci $P $t)"
}
probe_field() { # log kind(probe|query) n m field: first matching line
    awk -v k="$2" -v n="$3" -v m="$4" -v f="$5" '$1==k && $2==n && $3==m {
        for (i = 4; i <= NF; i++) { split($i, kv, "="); if (kv[1]==f) print kv[2] } }' "$1" | head -1
}

echo "# mvg footprint on Cortex-M"
echo
echo "Generated by \`make footprint\` (mk/embedded.mk, embedded/footprint.sh); do not edit."
echo "Toolchain: $(arm-none-eabi-gcc --version | head -1); $(qemu-system-arm --version | head -1)."
echo "Library flags: \`-Os -ffunction-sections -fdata-sections -fno-math-errno -include src/core/libc_only.h -fstack-usage -fcallgraph-info=su -Wstack-usage=$EMB_STACK_MAX ${EMB_LIBDEFS:-}\`, and \`-O2\` for ${EMB_O2_SRC:-no file} (mk/embedded.mk: EMB_LIBDEFS, EMB_O2_SRC)."
echo
echo "**Workload measured: the uncalibrated pipeline** (\`mvg_reconstruct_uncalibrated\`, $PIPELINE_HDR)."
echo
echo "## Library size per layer (bytes; arm-none-eabi-size of the layer's objects)"
echo
echo "Every function is in its own section, so a program links only what it calls; these"
echo "are the totals of whole layers."
echo
printf '| layer |'; for t in $targets; do printf ' %s .text | .data | .bss |' "$t"; done; echo
printf '|---|'; for t in $targets; do printf -- '---:|---:|---:|'; done; echo
for l in $LAYERS total; do
    printf '| %s |' "$l"
    for t in $targets; do
        if [ "$l" = total ]; then objs=$(ls $D/$t/src/*/*.o 2>/dev/null || true)
        else objs=$(ls $D/$t/src/$l/*.o 2>/dev/null || true); fi
        read -r tx da bs <<<"$(sizes $objs)"
        printf ' %s | %s | %s |' "$tx" "$da" "$bs"
    done
    echo
done
echo
for t in $targets; do echo "- $t: ${tname[$t]}"; done
echo
echo "## Stack frames"
echo
echo "Gate: \`-Wstack-usage=$EMB_STACK_MAX\` (with -Werror) fails the build on any library function whose"
echo "frame exceeds $EMB_STACK_MAX bytes or is unbounded (VLA/alloca). Largest frames (.su files):"
echo
echo "| target | largest frames (bytes, function) |"
echo "|---|---|"
for t in $targets; do
    top=$(cat $D/$t/src/*/*.su 2>/dev/null | sort -t$'\t' -k2,2nr | head -4 |
          awk -F'\t' '{n=split($1, a, ":"); printf "%s%s %s", (NR>1?", ":""), $2, a[n]}')
    echo "| $t | $top |"
done
echo
echo "## No heap"
echo
heap_re=$(echo $HEAP_SYMS | tr ' ' '|')
for t in $targets; do
    bad=$(arm-none-eabi-nm -u $D/$t/libmvg.a | grep -wE "$heap_re" || true)
    if [ -n "$bad" ]; then echo "- $t: **heap references**: $bad"; else echo "- $t: \`arm-none-eabi-nm -u libmvg.a\` lists none of: $HEAP_SYMS"; fi
done
echo "- the M7 minimal program below links with no syscall library (\`-nostartfiles\`, own"
echo "  startup, newlib-nano libc only for memcpy/memset; libm if a member is listed below) and"
echo "  \`-Wl,--wrap=$(echo $HEAP_SYMS | tr ' ' ',')\` (\`--wrap=\` for each): any call to those"
echo "  would leave \`__wrap_malloc\` & co. undefined and fail the link. It links."
echo
P=$D/m7/pipeline_min.elf
read -r ptx pda pbs <<<"$(arm-none-eabi-size $P | tail -1 | awk '{print $1, $2, $3}')"
flash=$((ptx + pda))
arena_buf=$(arm-none-eabi-nm -S -t d $P | awk '$4=="arena_buf" {print $2 + 0}')
echo "## Minimal program (embedded/pipeline_min.c)"
echo
echo "Runs the workload on a 15 x 50 track set; \`--gc-sections\`, newlib-nano, own startup"
echo "(vector table, .data copy, .bss clear, FPU enable, semihosting exit)."
echo
echo "| target | .text | .data | .bss | FLASH (.text + .data) | static RAM (.data + .bss) |"
echo "|---|---:|---:|---:|---:|---:|"
lto_tag() { if is_lto $1; then echo ", -flto"; fi; }
echo "| m7$(lto_tag $P) | $ptx | $pda | $pbs | $flash | $((pda + pbs)) |"
arm-none-eabi-size $D/m4f/pipeline_min.elf | tail -1 | awk -v tag="$(lto_tag $D/m4f/pipeline_min.elf)" '{printf "| m4f%s | %d | %d | %d | %d | %d |\n", tag, $1, $2, $3, $1 + $2, $2 + $3}'
for t in m7 m4f; do
    if [ -f $D/$t/pipeline_min-nolto.elf ]; then
        arm-none-eabi-size $D/$t/pipeline_min-nolto.elf | tail -1 | awk -v t=$t '{printf "| %s, without -flto | %d | %d | %d | %d | %d |\n", t, $1, $2, $3, $1 + $2, $2 + $3}'
    fi
done
echo
echo ".bss holds the program's own buffers: the ${arena_buf:-?}-byte arena, the 15 x 50 observations and the output arrays."
if is_lto $P; then
    echo "The -flto rows (the default: mk/embedded.mk, EMB_LTO_TARGETS=${EMB_LTO_TARGETS:-}): library, workload and program"
    echo "compiled with the library's flags and \`-flto\` (${EMB_O2_SRC:-no file} at \`-O2\`, as in the plain build), linked"
    echo "with \`-flto -flto-partition=one\`: what a firmware built with link-time optimisation links (cross-module"
    echo "inlining, constant propagation of the options structs, identical code folded). The rows without -flto: the"
    echo "same program linked from the plain objects and libmvg.a. The summary line at the end is the -flto program's;"
    echo "its stack bound is computed from the code as linked (the LTO unit's frames and call graph, below)."
    PM=$D/m7/pipeline_min-nolto.elf
else
    PM=$P
fi
echo
# input-section lines of the map: " .text.f  0xADDR  0xSIZE  object" (long
# section names put address/size/object on the next line); printed as
# "SIZE OBJECT" (decimal; mawk has no strtonum)
map_sections() {
    awk 'function hex(h,   i, n, c) { n = 0; h = tolower(substr(h, 3))
            for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; n = n * 16 + c }
            return n }
         /^Linker script and memory map/ { on = 1 }
         on && /^ \.(text|rodata)/ {
            if (NF >= 4) { sz = $3; obj = $4 } else { if ((getline nx) <= 0) next; split(nx, a, " "); sz = a[2]; obj = a[3] }
            if (sz !~ /^0x/) next; n = hex(sz); if (n > 0) print n, obj }' "$1"
}
# members of a library archive kept in the program, "name bytes, ..." by size
lib_members() { # map archive-regex
    map_sections "$1" | awk -v re="$2" '$2 ~ re { o = $2; sub(/.*\(/, "", o); sub(/^lib_a-/, "", o); sub(/\.o\)$/, "", o); s[o] += $1 }
        END { for (o in s) printf "%d %s\n", s[o], o }' | sort -nr | awk '{printf "%s%s %d", (NR>1?", ":""), $2, $1}'
}
libm_members=$(lib_members $P.map 'libm\.a\(')
libgcc_members=$(lib_members $P.map 'libgcc\.a\(')
libmvg_bytes=$(map_sections $PM.map | awk '$2 ~ /libmvg\.a\(/ { t += $1 } END { print t + 0 }')
read -r big_sz big_fn <<<"$(arm-none-eabi-nm -S --size-sort -t d $P | awk '$3 ~ /[tT]/' | tail -1 | awk '{print $2 + 0, $4}')"
echo "The optimisation level is already the small one: the library objects at \`-O2\` make the"
echo "M7 program ~10 KB larger; GCC 12's \`-Oz\` gives the same code as \`-Os\` here. No printf"
echo "and no large static tables (the largest of the library's own is the 160 bytes of 2/pi that"
echo "mvg_sincos reduces huge arguments with)."
if [ -z "$libm_members" ]; then
    echo "No libm: the library computes its elementary functions itself (src/core/mathfn.c, declared in"
    echo "mvg/core.h: sin/cos for the Euler-angle update of stage 6, Hartley §5; log for the search's"
    echo "Gaussian directions; log1p for the bundle's Cauchy loss; atan2, hypot, cbrt, exp, frexp/ldexp),"
    echo "hypot and cbrt within half an ulp, log, log1p, exp, sin and cos about 1 ulp (exact argument reduction"
    echo "for every |x|), atan2 2 ulp, in double and float, tested against the C library over the whole"
    echo "range (tests/test_mathfn.c); newlib's versions were 9.8 KB of this program, ours are about 3.3 KB."
    echo "sqrt is the FPU instruction (-fno-math-errno). What each target's libmvg.a needs from outside"
    echo "(\`arm-none-eabi-nm -u\`, the library's own symbols left out):"
    for t in $targets; do
        echo "- $t: $(arm-none-eabi-nm -u $D/$t/libmvg.a | awk '$1 == "U" && $2 !~ /^mvg/ {print $2}' | sort -u | tr '\n' ' ')"
    done
    echo "(fmaxf/fminf on M4F and fmax/fmin on M3 are libm's, one instruction on the M7; sqrt on M3, no FPU;"
    echo "mvg_rng_below reduces mod n without a 64-bit division (no __aeabi_uldivmod since issue 22); __aeabi_d* are"
    echo "soft double: all of the M3's arithmetic, on the M4F the bundle's time bookkeeping in src/opt/ba.c.)"
else
    echo "libm members still linked: $libm_members."
fi
if [ -z "$libgcc_members" ]; then
    echo "No libgcc in the M7 program either: mvg_rng_uniform builds its double from two 32-bit halves (the same value)"
    echo "instead of a soft uint64-to-double conversion, and no 64-bit division is reached."
else
    echo "libgcc members linked: $libgcc_members."
fi
if [ $flash -le 65536 ]; then
    echo "The program is under the 64 KB aim ($flash bytes, $((65536 - flash)) to spare)."
    gen=$(arm-none-eabi-nm $P | awk '$3 == "mvg_lp_solve" || $3 == "mvg_lm_solve" {print $3}' | tr '\n' ' ')
    if [ -z "$gen" ]; then
        echo "It links neither of the library's general solvers: stage 2's two margin LPs go"
        echo "through the small dual active-set solver mvg_lp_margin (include/mvg/lp_margin.h) instead of"
        echo "the bounded revised simplex mvg_lp_solve (8.9 KB here), stage 5's LM over (K, v) through"
        echo "the small normal-equation LM of the geom layer instead of the QR-based mvg_lm_solve"
        echo "(with its QR least squares, ~4.5 KB); both general solvers stay in the library."
    fi
else
    echo "The program is $flash bytes, $((flash - 65536)) above the 64 KB aim; $libmvg_bytes of the plain link's"
    echo "($PM) are the library's own code, so what remains is in the stages themselves (the largest function is"
    echo "$big_fn, $big_sz bytes), not in flags, dead code (--gc-sections drops it) or runtime libraries."
fi
echo
echo "Where the M7 program's flash goes (input sections kept by \`--gc-sections\`, from the link map"
echo "$PM.map; .text and .rodata$(if [ "$PM" != "$P" ]; then echo "; the plain link's: the -flto one has the library, workload and main in one LTO unit"; fi)):"
echo
echo "| from | bytes |"
echo "|---|---:|"
map_sections $PM.map | awk -v libm="$libm_members" -v libgcc="$libgcc_members" -v libc="$(lib_members $PM.map 'libc_nano\.a\(')" '{
        if ($2 ~ /libmvg\.a\(/) k = "libmvg.a (the library)"
        else if ($2 ~ /libm\.a/) k = "libm.a (newlib; members: " libm ")"
        else if ($2 ~ /libgcc/) k = "libgcc.a (" libgcc ")"
        else if ($2 ~ /libc_nano/) k = "libc_nano.a (" libc ")"
        else k = "the program (startup, workload, main)"
        tot[k] += $1 }
     END { for (k in tot) printf "| %s | %d |\n", k, tot[k] }' | sort -t'|' -k3,3nr
echo
echo "Library objects by size in that program: $(map_sections $PM.map | awk '$2 ~ /libmvg\.a\(/ {
        o = $2; sub(/.*\(/, "", o); sub(/\)$/, "", o); lay[o] += $1 }
     END { for (o in lay) printf "%d %s\n", lay[o], o }' | sort -nr | head -12 | awk '{printf "%s%s %d", (NR>1?", ":""), $2, $1}')."
echo
echo "Largest functions and tables in the program (\`arm-none-eabi-nm --size-sort\`, bytes):"
echo
echo '```'
arm-none-eabi-nm -S --size-sort -t d $P | awk '$3 ~ /[tTrR]/' | tail -16 | awk '{printf "%8d  %s\n", $2, $4}'
echo '```'
echo
echo "## Worst-case stack depth"
echo
set +e
sdout=$($SD $(sd_args $P m7)); sdrc=$?
set -e
stack_static=$(echo "$sdout" | awk '$1=="depth" {print $2; exit}')
secrefs=$(code_section_refs $P m7)
if is_lto $P; then
    echo "Static, from the \`-fcallgraph-info=su\` call graph of the M7 program as linked with \`-flto\` (the frames and"
    echo "calls of the LTO unit's code, $P.ltrans0.ltrans.su and .ci, written at the link; embedded/tools/stackdepth.c);"
else
    echo "Static, from the \`-fcallgraph-info=su\` call graph of the library and the M7 program (embedded/tools/stackdepth.c);"
fi
echo "each indirect call bounded by the deepest of the functions whose address the program takes ($(tr '\n' ' ' < $P.taken.txt | sed 's/ $//'))"
echo "that take as many parameters as the call passes and whose value can reach the call: both read from GCC's"
echo "GIMPLE of the same build (\`-fdump-tree-optimized-lineno\`: the call's arguments, each function's definition, and"
echo "the copies, fields - by struct and name - and parameters a function's value passes through; a value that leaves"
echo "them, a conversion of a function pointer, or a function referenced from data makes every taken function a"
echo "target; embedded/tools/stackdepth.c says why this is a bound and what it assumes: C's rule that a function is"
echo "called only through a pointer of its own type, and no function pointer read as another type through memory):"
echo
echo '```'
echo "$sdout"
echo '```'
if [ -n "$secrefs" ]; then
    echo "**Relocations against a code section's symbol (an address in code the taken list cannot name): the static"
    echo "bound does not hold as it stands:** $(echo $secrefs)"
    stack_static=""
fi
if [ $sdrc -eq 2 ]; then
    echo "**A cycle in the call graph: the static bound does not hold as it stands.** All indirect calls"
    echo "are one node of the graph, so a callback that itself calls a function pointer (the back edge"
    echo "named above) closes a cycle through it; whether that is a recursion the graph cannot tell."
fi
echo "Functions without stack information in the call graphs (libc's memcpy, memset, ...) count with the frame read"
echo "from the linked program's disassembly where their code is a leaf (embedded/footprint.sh, leaf_ci: no call, no"
echo "branch out of it, sp moved only by push, vpush or sub sp, #N); those left are listed as external above and count"
echo "0 (the measured figures, painted stack on QEMU, include them)."
echo
echo "Measured: the painted stack of the probe's runs (embedded/probe.c, QEMU), from the probe's stack pointer at the"
echo "call of the workload: default options and the small-RAM ones (the minimal program's). The probe is a program"
echo "of its own: with -flto its library code is inlined and specialised for its calls, not the minimal program's, so"
echo "the last column is the static bound of the probe's own link (root: its run(), whose frame the measurement"
echo "leaves out), which each measured figure must not exceed."
echo
echo "| target | static worst case, minimal program (bytes) | measured, 15x50 at 1 px (bytes) | measured, small-RAM options (bytes) | static worst case, probe program (bytes) |"
echo "|---|---:|---:|---:|---:|"
for t in m7 m4f; do
    L=$D/$t/probe0.log
    st=$($SD $(sd_args $D/$t/pipeline_min.elf $t) 2>/dev/null | awk '$1=="depth" {print $2; exit}' || true)
    pst="-"
    if is_lto $D/$t/probe0.elf; then
        pst=$($SD $(sd_args $D/$t/probe0.elf $t run) 2>/dev/null | awk '$1=="depth" {print $2; exit}' || true)
        [ -n "$(code_section_refs $D/$t/probe0.elf $t)" ] && pst="? (code section relocations)"
    fi
    echo "| $t | ${st:-?} | $(probe_field $L probe 15 50 stack) | $(probe_field $L probe-cg 15 50 stack) | ${pst:-?} |"
done
echo
echo "## Arena bytes"
echo
echo "Workspace query (0 = the workload has none: size by the high-water mark) and the"
echo "high-water mark of a run, Hartley §11 Table 2 scenes (σ = 1 px), on QEMU. The"
echo "30 x 200 problem is only queried here (too long to emulate in CI); \`make bench\`"
echo "runs it (docs/bench/embedded.md)."
echo
echo "| target | 15x50 query | 15x50 high-water | 30x200 query |"
echo "|---|---:|---:|---:|"
for t in m7 m4f; do
    L=$D/$t/probe0.log
    echo "| $t | $(probe_field $L query 15 50 ws) | $(probe_field $L probe 15 50 high) | $(probe_field $L query 30 200 ws) |"
done
arena_dense=$(probe_field $D/m7/probe0.log query 15 50 ws)
if [ "${arena_dense:-0}" = 0 ]; then arena_dense=$(probe_field $D/m7/probe0.log probe 15 50 high); fi
arena=$(probe_field $D/m7/probe0.log query-cg 15 50 ws)
if [ -z "$arena" ]; then arena=$arena_dense; fi
echo
echo "**Small-RAM options** (the minimal program's configuration): both bundle adjustments"
echo "with the matrix-free solver (\`proj.solver = ebundle.solver = MVG_BA_CG\`, include/mvg/ba.h:"
echo "conjugate gradients on the reduced camera system, Jacobians evaluated again point by"
echo "point instead of stored, no reduced matrix), K's standard deviations by five CG solves in"
echo "the same arena (mvg_ba_shared_covariance) instead of the dense reduced matrix. Run"
echo "on QEMU in an arena of exactly the query (probe-cg lines of the probe logs):"
echo
echo "| target | 15x50 query | 15x50 high-water | 30x200 query | status | quality | K error | instructions (x default) |"
echo "|---|---:|---:|---:|---|---:|---:|---:|"
for t in m7 m4f; do
    L=$D/$t/probe0.log
    i0=$(probe_field $L probe 15 50 insn); i1=$(probe_field $L probe-cg 15 50 insn)
    ratio=$(awk -v a="${i0:-0}" -v b="${i1:-0}" 'BEGIN { if (a > 0) printf "%.1f", b / a; else printf "?" }')
    echo "| $t | $(probe_field $L query-cg 15 50 ws) | $(probe_field $L probe-cg 15 50 high) | $(probe_field $L query-cg 30 200 ws) | $(probe_field $L probe-cg 15 50 status) | $(probe_field $L probe-cg 15 50 quality) | $(probe_field $L probe-cg 15 50 kerr) | ${i1:-?} ($ratio) |"
done
echo
echo "Same status, RMS and K error as the default options, at the cost of the instruction"
echo "ratio in the last column: each CG iteration evaluates every observation again. The"
echo "pipeline stops its CG solves at a relative residual of 1e-3 (inexact LM steps; the"
echo "library's default is sqrt(eps)/10): on the 100-scene sweep (\`EMB_LOWMEM=1"
echo "build/embedded/native/pipeline_native-double sweep 20\` against the same without EMB_LOWMEM) every"
echo "status, RMS and K error is the dense solve's to the printed digits in double, and to"
echo "rounding in float (100 of 100 succeed in both); natively the sweep takes ~2.5x the"
echo "dense time."
echo "The query is mvg_reconstruct_uncalibrated_workspace (the firmware's: Hartley's route"
echo "only; mvg_reconstruct_workspace sizes mvg_reconstruct by o->method), an upper bound"
echo "(every block counted with its"
echo "worst-case alignment padding, the largest stage's need on top of the pipeline's own"
echo "arrays); the high-water mark is what the run used. Per stage (the high-water mark"
echo "during each stage, from the arena's start, so the pipeline's arrays held across stages"
echo "are included) see the instruction table below; stage 1 (projective reconstruction and"
echo "its bundle adjustment over all views) sets the peak, stage 6 (Euclidean bundle"
echo "adjustment) is second."
echo
echo "What the stage-1 peak is made of, 15 x 50 (750 observations; projective cameras of"
echo "12 parameters, homogeneous points of 4: the reduced camera system is 180 x 180). The"
echo "bundle adjustment's rows are its allocation plan (ba_plan in src/opt/ba.c; the passes"
echo "that use the buffers are in src/opt/ba_points.c and ba_reduced.c) at these sizes; the"
echo "last row is the measured M7/M4F stage-1 peak minus those rows."
echo
stage1() { awk '$1=="stage" && $2==15 && $7=="1" { split($6, ar, "="); print ar[2]; exit }' "$1"; }
s1_m7=$(stage1 $D/m7/probe0.log); s1_m4f=$(stage1 $D/m4f/probe0.log)
awk -v C=15 -v P=50 -v N=750 -v p8="${s1_m7:-0}" -v p4="${s1_m4f:-0}" 'BEGIN {
    ct = 12; pt = 4; nr = ct * C; nx = nr + pt * P
    n = 0
    row[++n] = "reduced camera system R, lower triangle packed by rows"; re[n] = nr * (nr + 1) / 2
    row[++n] = "camera Jacobians Jc, 2 x 12 per observation"; re[n] = 2 * ct * N
    row[++n] = "point Jacobians Jp, 2 x 4 per observation"; re[n] = 2 * pt * N
    row[++n] = "residuals e"; re[n] = 2 * N
    row[++n] = "damped point-block inverses (4 x 4 per point)"; re[n] = pt * pt * P
    row[++n] = "parameters, trial parameters, step, right-hand side, Jacobi scale, diag J^T J"; re[n] = 3 * nx + 3 * nr
    printf "| stage-1 buffer | double (M7) bytes | float (M4F) bytes |\n|---|---:|---:|\n"
    for (i = 1; i <= n; i++) { printf "| %s | %d | %d |\n", row[i], re[i] * 8, re[i] * 4; t8 += re[i] * 8; t4 += re[i] * 4 }
    printf "| bundle adjustment total (plus %d ints: observations by point) | %d | %d |\n", P + 1 + N, t8 + 4 * (P + 1 + N), t4 + 4 * (P + 1 + N)
    if (p8 > 0 && p4 > 0)
        printf "| the rest: pipeline arrays, recon_projective (normalized observations, BA observation list, CSR), padding | %d | %d |\n", p8 - t8 - 4 * (P + 1 + N), p4 - t4 - 4 * (P + 1 + N)
    printf "| measured stage-1 peak | %s | %s |\n", p8, p4
}'
echo
cat embedded/arena_notes.md
echo
echo "## Emulated instruction counts (QEMU \`-icount shift=0\`, SysTick; embedded/probe.c)"
echo
echo "$(grep '^calibration' $D/m7/probe0.log || true) (m7)."
echo
echo "| target | problem | σ (px) | seed | status | quality | K error | instructions | ms at 216 MHz, 1 insn/cycle |"
echo "|---|---|---:|---:|---|---:|---:|---:|---:|"
for t in m7 m4f; do
    awk -v t=$t '$1=="probe" { for (i = 6; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
        printf "| %s | %sx%s | %s | %s | %s | %s | %s | %s | %.1f |\n", t, $2, $3, $4, $5, f["status"], f["quality"], f["kerr"], f["insn"], f["insn"] / 216e3 }' $D/$t/probe0.log
done
echo
echo "Per stage (the same runs; instructions between the workload's stage marks):"
echo
echo "| target | stage | instructions | ms at 216 MHz | arena high-water during the stage (bytes) |"
echo "|---|---|---:|---:|---:|"
for t in m7 m4f; do
    awk -v t=$t '$1=="stage" && $2==15 { split($5, kv, "="); split($6, ar, "="); name = $7; for (i = 8; i <= NF; i++) name = name " " $i
        printf "| %s | %s | %s | %.1f | %s |\n", t, name, kv[2], kv[2] / 216e3, ar[2] }' $D/$t/probe0.log
done
echo
echo "Instructions, not cycles: on a real M7 at 216 MHz, flash wait states, cache misses and"
echo "dual issue move the time either way; the column assumes one instruction per cycle."
q="RMS reprojection error (px)"
echo "quality: $q; K error: ‖K/K₃₃ − K_true‖_F / ‖K_true‖_F (-1: no K estimated)."
echo "Floating-point operation counts per stage: docs/bench/embedded.md (\`make bench\`)."
echo
echo "## Single precision (M4F, float build)"
echo
cat embedded/single_precision.md
echo
NT=$D/native
echo "The sweep: \`$NT/pipeline_native-float sweep ${EMB_SWEEP_SEEDS:-20}\` (embedded/tools/pipeline_native.c,"
echo "linked with build/float/libmvg.a; the same for -double), Hartley §11 Table 2 scenes"
echo "15 x 50, seeds 1-${EMB_SWEEP_SEEDS:-20} per σ, default options. quality = RMS reprojection error"
echo "(px); K error as above. A scene is the same at every σ (the noise is drawn after the"
echo "geometry), so a seed that fails at every σ is a geometry the build cannot handle,"
echo "not a noise level."
echo
echo "| σ (px) | build | succeeded | median RMS | max RMS | median K error | max K error | failures |"
echo "|---:|---|---:|---:|---:|---:|---:|---|"
for sg in 0 0.5 1 2 4; do
    for r in double float; do
        awk -v s=$sg -v r=$r '$1=="summary" { split($2, a, "="); if (a[2] != s) next
            for (i = 3; i <= NF; i++) { if ($i ~ /^failures=/) { f = substr($0, index($0, "failures=") + 9); break }
                split($i, kv, "="); v[kv[1]] = kv[2] }
            printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", s, r, v["ok"], v["median_rms"], v["max_rms"], v["median_kerr"], v["max_kerr"], f }' $NT/sweep-$r.log
    done
done
echo
for r in double float; do
    awk -v r=$r '$1=="run" { n++; if ($4 != "status=MVG_OK") { f++; split($5, a, "="); st[a[2]]++; split($3, b, "="); sd[b[2]] = 1 } }
        END { printf "- %s: %d of %d runs succeeded", r, n - f, n
              if (f) { printf "; failures by stage:"; for (k in st) printf " stage %s: %d", k, st[k]
                       printf "; failing seeds:"; for (k in sd) printf " %s", k }
              printf "\n" }' $NT/sweep-$r.log
done
if [ -f $D/m4f/probe1.log ]; then   # make bench EMB_BENCH_M4F=1 ran the emulated sweep
    awk '$1=="probe" { n++; if ($6 == "status=MVG_OK") ok++; else bad = bad " " $2 "x" $3 " σ=" $4 " seed " $5 }
        END { printf "- emulated M4F (QEMU, float, \`make bench EMB_BENCH_M4F=1\`, docs/bench/embedded.md): %d of %d runs succeeded%s\n", ok, n, bad ? "; failed:" bad : "" }' $D/m4f/probe1.log
fi
echo
echo "Arena per stage natively (x86-64; \`$NT/pipeline_native-double stages\`, and -float):"
echo
echo '```'
cat $NT/stages-double.log $NT/stages-float.log | grep -E '^(15x50|peak|arena)'
echo '```'
echo
echo "The same with the small-RAM options (\`EMB_LOWMEM=1 $NT/pipeline_native-double stages\`, and -float;"
echo "stage 0's line is the input checks and the pipeline's plan, whose blocks are taken and given back"
echo "on the arena before stage 1, not a stage's use):"
echo
echo '```'
cat $NT/stages-lowmem-double.log $NT/stages-lowmem-float.log 2>/dev/null | grep -E '^(15x50|peak|arena)' || true
echo '```'
echo
note=""
echo "With the default (dense) bundle solver the M7 15x50 arena is ${arena_dense:-?} bytes; the line below is the small-RAM options' (the minimal program's)."
echo
# the whole RAM of the 15 x 50 run with the small-RAM options: the arena, the static
# worst-case stack and the caller's observations (750 mvg_obs of 24 bytes in double)
if [ -n "$arena" ] && [ -n "$stack_static" ]; then
    whole=$((arena + stack_static + 750 * 24))
    echo "Whole RAM of the M7 15x50 run (small-RAM options): arena $arena + static worst-case stack $stack_static"
    if [ "$whole" -le 65536 ]; then rel="$((65536 - whole)) under"; else rel="$((whole - 65536)) over"; fi
    echo "+ the caller's observations 18000 (750 x 24) = $whole bytes ($rel the 64 KB aim; the"
    echo "outputs, report and R/t/X arrays, are the caller's besides)."
    echo
fi
echo "pipeline M7: $flash bytes flash, ${stack_static:-?} bytes stack, ${arena:-?} bytes arena for 15x50$note"

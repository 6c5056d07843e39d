#!/bin/bash
# embedded/flash_table.sh - the M7 pipeline program's flash by contributor
# (markdown on stdout): what embedded/bench.sh puts in docs/bench/embedded.md
# under "Flash", from the plain (non-LTO) program and its link map, whose
# input sections name the library's objects: build/embedded/m7/
# pipeline_min-nolto.elf when the M7 program is built with -flto
# (mk/embedded.mk, EMB_LTO_TARGETS: the default), else pipeline_min.elf;
# the -flto figure from build/embedded/m7/pipeline_min.elf then.
set -eu
D=${EMB_DIR:-build/embedded}
if [ -f $D/m7/pipeline_min-nolto.elf ]; then
    P=$D/m7/pipeline_min-nolto.elf
    L=$D/m7/pipeline_min.elf
else
    P=$D/m7/pipeline_min.elf
    L=/nonexistent
fi
[ -f $P ] || { echo "flash_table.sh: $P missing (make $P)" >&2; exit 1; }
flash=$(arm-none-eabi-size -A $P | awk '$1 == ".text" || $1 == ".data" || $1 == ".ARM.exidx" || $1 ~ /^\.rodata/ { s += $2 } END { print s }')
# input sections (.text*, .rodata*) kept by --gc-sections: bytes object
map_sections() {
    awk 'function hex(h,   i, n, c) { n = 0; h = tolower(substr(h, 3))
            for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; n = n * 16 + c }
            return n }
         /^Linker script and memory map/ { on = 1 }
         on && /^ \.(text|rodata)/ {
            if (NF >= 4) { sz = $3; obj = $4 } else { if ((getline nx) <= 0) next; split(nx, a, " "); sz = a[2]; obj = a[3] }
            if (sz !~ /^0x/) next; n = hex(sz); if (n > 0) print n, obj }' "$1"
}
echo "## Flash: where the M7 pipeline program's bytes go"
echo
echo "The minimal program (embedded/pipeline_min.c: mvg_reconstruct_uncalibrated on 15 x 50"
echo "with the small-RAM options, \`-Os\`, \`--gc-sections\`, newlib-nano) is **$flash bytes** of"
echo "flash (.text + .data)$( [ -f $L ] && echo ", $(arm-none-eabi-size $L | awk 'NR == 2 { print $1 + $2 }') built with \`-flto\`" )."
echo "Commands: \`make build/embedded/m7/pipeline_min.elf\`, then"
echo "\`arm-none-eabi-nm --size-sort -S -t d build/embedded/m7/pipeline_min.elf\` (functions) and the"
echo "link map \`build/embedded/m7/pipeline_min.elf.map\` (objects); this table: \`embedded/flash_table.sh\`."
echo
echo "By object (input sections kept, .text and .rodata; the owner of each is its stage):"
echo
echo "| object | bytes | share | what it is |"
echo "|---|---:|---:|---|"
map_sections $P.map | awk '{ o = $2; sub(/.*\(/, "", o); sub(/\)$/, "", o); sub(/^lib_a-/, "", o); if (o == $2) { sub(/.*\//, "", o) } s[o] += $1; t += $1 }
    END { for (o in s) printf "%d %s %.1f\n", s[o], o, 100 * s[o] / t }' | sort -nr | head -25 |
    awk 'BEGIN {
        w["recon_pipeline.o"] = "the driver: plan, stage list, calibration ladder, finals, warnings"
        w["recon_robust.o"] = "stage 1 robust: RANSAC pair, resection, triangulation, re-tests"
        w["recon_projective.o"] = "stage 1: sequential projective reconstruction and its bundles"
        w["ba_points.o"] = "bundle adjustment: per-point Schur pass, Jacobians, CG products"
        w["ba.o"] = "bundle adjustment: LM loop, plan, checks"
        w["recon_ebundle.o"] = "stage 6: Euclidean bundle with shared K, covariance"
        w["recon_cheiral.o"] = "stages 2-4: cheiral LP set-up and the plane search"
        w["svd.o"] = "one-sided Jacobi SVD (F, H, null vectors)"
        w["fundamental.o"] = "7- and 8-point F, RANSAC F, Sampson"
        w["gric.o"] = "stage 1: GRIC model selection (F vs H) for the initial pair"
        w["mathfn.o"] = "own sin/cos/log/log1p/exp/atan2/hypot/cbrt"
        w["homography.o"] = "stage 1: DLT/RANSAC homography, pure-rotation test"
        w["recon_p2e.o"] = "stage 5: projective-to-Euclidean LM"
        w["qr.o"] = "Householder QR, least squares"
        w["recon_kinf.o"] = "stage 3: K from the plane at infinity"
        w["lp_margin.o"] = "stage 2: the small dual active-set LP"
        w["recon_inliers.o"] = "robust verdicts, re-admission, centre-line test"
        w["eig.o"] = "cyclic Jacobi symmetric eigen"
        w["ba_reduced.o"] = "bundle: reduced system, dense factor or CG"
        w["chol_packed.o"] = "packed Cholesky (dense reduced system; CG preconditioner blocks)"
        w["ransac.o"] = "RANSAC sample loop, adaptive stop"
        w["triangulate.o"] = "DLT triangulation and refinement"
        w["mat3.o"] = "3x3 helpers"
        w["refine.o"] = "small dense LM (stage 5)"
        w["chol.o"] = "Cholesky LL^T and C = K K^T"
        w["tracks.o"] = "track validation and counts"
        w["rotation.o"] = "rotations (incremental Euler, Rodrigues, quaternions)"
        w["normalize.o"] = "Hartley normalization"
        w["recon_retri.o"] = "re-triangulation of the candidates"
        w["workload.o"] = "the program: options, outputs"
    }
    { printf "| %s | %d | %s%% | %s |\n", $2, $1, $3, ($2 in w) ? w[$2] : "" }'
echo
echo "Largest functions (\`arm-none-eabi-nm --size-sort\`, bytes):"
echo
echo "| function | bytes |"
echo "|---|---:|"
arm-none-eabi-nm -S --size-sort -t d $P | awk '$3 ~ /[tTrR]/' | tail -25 | sort -k2,2nr | awk '{ printf "| %s | %d |\n", $4, $2 }'
echo

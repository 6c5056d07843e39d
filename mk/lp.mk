# mk/lp.mk - `make bench-lp` (part of `make bench`): tools/bench_lp,
# mvg_lp_solve against GLPK on the Netlib problems; `make bench-lp-margin`:
# mvg_lp_margin (stage 2's cheiral LP) against mvg_lp_solve.
# Figures: docs/bench/lp.md.  Built by the Makefile's tool rule; bench-lp
# needs libglpk-dev (make says so and stops when it is missing).

BENCH_LIBS_bench_lp := -lglpk
.PHONY: bench-lp bench-lp-margin glpk-dep
glpk-dep:
	@[ -f /usr/include/glpk.h ] || { echo "bench-lp needs GLPK: apt-get install -y --no-install-recommends libglpk-dev" >&2; exit 1; }
$(BUILD)/tools/bench_lp: | glpk-dep
bench-lp: $(BUILD)/tools/bench_lp
	$< $(MVG_DATA)/netlib-lp
bench-lp-margin: $(BUILD)/tools/bench_lp_margin
	$<
bench:: bench-lp bench-lp-margin

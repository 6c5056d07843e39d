# mk/robust.mk - the pipeline on tracks with gross mismatches (issue 16).
#
#   make bench-robust            Table-2 scenes at 0-40% mismatches, both
#                                routes, 20 seeds each (tools/bench_robust.c)
#   make bench-robust RUNS=5     fewer seeds
# Figures: docs/bench/robust.md.  Built by the Makefile's tool rule.

.PHONY: bench-robust
bench-robust: $(BUILD)/tools/bench_robust
	$< --runs $(if $(filter command line,$(origin RUNS)),$(RUNS),20) --method both
bench:: bench-robust

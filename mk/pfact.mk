# mk/pfact.mk - `make bench-projfact` (part of `make bench`): tools/bench_projfact,
# projective factorization (Kanatani §4.5, App. B) primal vs dual vs the
# sequential route (Hartley §6) for M = 5..50 views, N = 50..5000 points.
# Figures: docs/bench/projfact.md.  Built by the Makefile's tool rule.
#
#   make bench-projfact PFACT_ARGS="--sigma 0.5 --max-seq 5000"

PFACT_ARGS ?=
.PHONY: bench-projfact
bench-projfact: $(BUILD)/tools/bench_projfact
	@echo "== bench_projfact: primal vs dual factorization vs sequential (see docs/bench/projfact.md)"
	$< $(PFACT_ARGS)
bench:: bench-projfact

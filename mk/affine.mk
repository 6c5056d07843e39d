# mk/affine.mk - `make bench-affine` (part of `make bench`): tools/bench_affine,
# the affine-camera factorization (Kanatani §5, App. C) with its four models
# on weak-perspective data, M = 5..50 views, N = 50..5000 points.
# Figures: docs/bench/affine.md.  Built by the Makefile's tool rule.
#
#   make bench-affine AFFINE_ARGS="--sigma 0"

AFFINE_ARGS ?=
.PHONY: bench-affine
bench-affine: $(BUILD)/tools/bench_affine
	@echo "== bench_affine: affine factorization models on weak-perspective data (see docs/bench/affine.md)"
	$< $(AFFINE_ARGS)
bench:: bench-affine

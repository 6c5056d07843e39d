# mk/affine.mk - `make bench` (or `make bench-affine`): tools/bench_affine,
# the affine-camera factorization (Kanatani §5, App. C) with its four models
# on weak-perspective data, M = 5..50 views, N = 50..5000 points.  Built only
# by `make bench`.  Figures: docs/bench/affine.md.
#
#   make bench-affine AFFINE_ARGS="--sigma 0"

BENCH_AFFINE := $(BUILD)/tools/bench_affine
AFFINE_ARGS ?=

$(BENCH_AFFINE): tools/bench_affine.c $(LIB) $(wildcard include/mvg/*.h) mk/affine.mk
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra -Wconversion -Wno-sign-conversion $(SANFLAGS) $(CPPFLAGS) $< $(LIB) -o $@ -lm

.PHONY: bench-affine
bench-affine: $(BENCH_AFFINE)
	@echo "== bench_affine: affine factorization models on weak-perspective data (see docs/bench/affine.md)"
	$(BENCH_AFFINE) $(AFFINE_ARGS)

bench:: bench-affine

# mk/pfact.mk - `make bench` (or `make bench-projfact`): tools/bench_projfact,
# projective factorization (Kanatani §4.5, App. B) primal vs dual vs the
# sequential route (Hartley §6) for M = 5..50 views, N = 50..5000 points.
# Built only by `make bench`.  Figures: docs/bench/projfact.md.
#
#   make bench-projfact PFACT_ARGS="--sigma 0.5 --max-seq 5000"

BENCH_PROJFACT := $(BUILD)/tools/bench_projfact
PFACT_ARGS ?=

$(BENCH_PROJFACT): tools/bench_projfact.c $(LIB) $(wildcard include/mvg/*.h) mk/pfact.mk
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(SANFLAGS) $(CPPFLAGS) $< $(LIB) -o $@ -lm

.PHONY: bench-projfact
bench-projfact: $(BENCH_PROJFACT)
	@echo "== bench_projfact: primal vs dual factorization vs sequential (see docs/bench/projfact.md)"
	$(BENCH_PROJFACT) $(PFACT_ARGS)

bench:: bench-projfact

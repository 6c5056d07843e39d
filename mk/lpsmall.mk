# mk/lpsmall.mk - benchmark of mvg_lp_margin (the stage 2 cheiral LP
# solver) against the general mvg_lp_solve on the same problems; built only
# by `make bench` (no peer library needed).  Results: docs/bench/lpsmall.md.
#   make bench-lp-margin

LPM_BENCH := $(BUILD)/tools/bench_lp_margin

$(LPM_BENCH): tools/bench_lp_margin.c $(LIB) $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) -O2 -Wall -Wextra $(SANFLAGS) $(CPPFLAGS) $< $(LIB) -o $@ -lm

.PHONY: bench-lp-margin
bench-lp-margin: $(LPM_BENCH)
	$(LPM_BENCH)

bench:: bench-lp-margin

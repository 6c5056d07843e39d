# mk/robust.mk - the pipeline on tracks with gross mismatches (issue 16).
#
#   make bench-robust            Table-2 scenes at 0-40% mismatches, both
#                                routes, 20 seeds each (tools/bench_robust.c)
#   make bench-robust RUNS=5     fewer seeds

BENCH_ROBUST := $(BUILD)/tools/bench_robust

$(BENCH_ROBUST): tools/bench_robust.c $(LIB) $(IOLIB) $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(SANFLAGS) $(CPPFLAGS) $< $(IOLIB) $(LIB) -o $@ -lm

.PHONY: bench-robust
bench-robust: $(BENCH_ROBUST)
	$(BENCH_ROBUST) --runs $(if $(filter command line,$(origin RUNS)),$(RUNS),20) --method both

bench:: bench-robust

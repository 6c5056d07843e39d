# mk/pipe.mk - pipeline benchmark (issue 7, Benchmark section):
# tools/bench_pipeline times mvg_reconstruct_uncalibrated, whole and by
# stage, on 15 x 50, 30 x 500 and 100 x 5000 synthetic scenes, with the
# arena's peak use beside the workspace bound.  Built by `make bench` only,
# never by `make` or `make check`.
#
#   make bench-pipeline                          all three sizes (minutes)
#   make bench-pipeline PIPE_ARGS='--scene small --reps 5'
#
# Links libmvg.a of the current variant (build/double by default).

BENCH_PIPELINE := $(BUILD)/tools/bench_pipeline
PIPE_ARGS ?=

$(BENCH_PIPELINE): tools/bench_pipeline.c $(LIB) $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(SANFLAGS) $(CPPFLAGS) $< $(LIB) -o $@ -lm

.PHONY: bench-pipeline
bench-pipeline: $(BENCH_PIPELINE)
	$(BENCH_PIPELINE) $(PIPE_ARGS)

bench:: bench-pipeline

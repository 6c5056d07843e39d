# mk/bench_linalg.mk - `make bench`: tools/bench_linalg, mvg's Jacobi
# eigen/SVD, Cholesky and QR against Debian's reference LAPACK
# (liblapack-dev, libblas-dev).  Built only by `make bench`; double only.
# Figures: docs/bench/linalg.md.

BENCH_LINALG := $(BUILD)/tools/bench_linalg
BENCH_LINALG_DEFS := $(if $(wildcard src/linalg/chol.c),-DBENCH_HAVE_CHOL) \
                     $(if $(wildcard src/linalg/qr.c),-DBENCH_HAVE_QR)

$(BENCH_LINALG): tools/bench_linalg.c tests/tu_linalg.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(CPPFLAGS) -Itests $(BENCH_LINALG_DEFS) $< $(LIB) \
	  -llapack -lblas -lm -o $@

.PHONY: bench-linalg
ifeq ($(REAL),double)
bench-linalg: $(BENCH_LINALG)
	@echo "== bench_linalg: mvg vs reference LAPACK, median time per call (see docs/bench/linalg.md)"
	$(BENCH_LINALG)
else
bench-linalg:
	@echo "bench_linalg: skipped, it compares against double LAPACK (use REAL=double)"
endif

bench:: bench-linalg

# mk/bench_linalg.mk - `make bench` (or `make bench-linalg`): tools/bench_linalg,
# mvg's Jacobi eigen/SVD, Cholesky and QR against LAPACK on the same inputs.
# Built only by `make bench`; double only.  Figures: docs/bench/linalg.md.
#
# The peer is Debian's REFERENCE LAPACK/BLAS (liblapack-dev, libblas-dev),
# linked from their own directories with an rpath, so that an alternative
# registered for libblas.so.3/liblapack.so.3 (ATLAS, OpenBLAS) does not
# silently replace it.  Another peer:
#   make bench-linalg BENCH_LAPACK_DIRS="/usr/lib/x86_64-linux-gnu/atlas"
# The program prints the files the loader actually used.

BENCH_MULTIARCH := $(shell $(CC) -print-multiarch 2>/dev/null)
BENCH_LAPACK_DIRS ?= $(wildcard /usr/lib/$(BENCH_MULTIARCH)/lapack /usr/lib/$(BENCH_MULTIARCH)/blas)
BENCH_LAPACK_LIBS := $(foreach d,$(BENCH_LAPACK_DIRS),-L$(d) -Wl,-rpath,$(d)) -llapack -lblas

BENCH_LINALG := $(BUILD)/tools/bench_linalg
BENCH_LINALG_DEFS := $(if $(wildcard src/linalg/chol.c),-DBENCH_HAVE_CHOL) \
                     $(if $(wildcard src/linalg/qr.c),-DBENCH_HAVE_QR) \
                     $(if $(wildcard src/linalg/chol_packed.c),-DBENCH_HAVE_CHOL_PACKED)

$(BENCH_LINALG): tools/bench_linalg.c tests/tu_linalg.h $(LIB) mk/bench_linalg.mk
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(CPPFLAGS) -Itests $(BENCH_LINALG_DEFS) $< $(LIB) \
	  $(BENCH_LAPACK_LIBS) -lm -o $@

.PHONY: bench-linalg
ifeq ($(REAL),double)
bench-linalg: $(BENCH_LINALG)
	@echo "== bench_linalg: mvg vs LAPACK, median time per call (see docs/bench/linalg.md)"
	$(BENCH_LINALG)
else
bench-linalg:
	@echo "bench_linalg: skipped, it compares against double LAPACK (use REAL=double)"
endif

bench:: bench-linalg

# tools/bench_linalg_packed: the packed Cholesky's paths side by side by n
# (the unblocked/blocked crossover, MVG_CHOL_PACKED_BLOCK_MIN).  No LAPACK.
BENCH_LINALG_PACKED := $(BUILD)/tools/bench_linalg_packed
$(BENCH_LINALG_PACKED): tools/bench_linalg_packed.c $(HDRS) $(LIB) mk/bench_linalg.mk
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(CPPFLAGS) $< $(LIB) -lm -o $@
.PHONY: bench-linalg-packed
bench-linalg-packed: $(BENCH_LINALG_PACKED)
	$(BENCH_LINALG_PACKED)

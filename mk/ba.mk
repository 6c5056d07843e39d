# mk/ba.mk - bundle adjustment (issue 5): the CHOLMOD variant of its tests
# in CI, and the BAL benchmark against Ceres (make bench only).
#
#   make ci-extra     ... runs tests/test_ba* built with WITH_CHOLMOD=1
#                     (dense vs CHOLMOD identical costs)
#   make bench-ba     tools/bench_ba on every problem in $(MVG_DATA)/bal and
#                     on three synthetic ones (tools/bal_synth: 100, 400 and
#                     1200 cameras, mean track 4, 0.5 px): mvg dense,
#                     CHOLMOD and CG, Ceres SPARSE_SCHUR, DENSE_SCHUR and
#                     ITERATIVE_SCHUR; needs libceres-dev (installed on
#                     demand when root).  Writes build/bench/ba.txt
#                     (docs/bench/ba.md).  Minutes: run it rarely.

BA_CHOLMOD_BUILD := build/$(REAL)-cholmod

.PHONY: check-ba-cholmod bench-ba
check-ba-cholmod:
	$(MAKE) --no-print-directory WITH_CHOLMOD=1 SAN=0 $(BA_CHOLMOD_BUILD)/tests/test_ba $(BA_CHOLMOD_BUILD)/tests/test_ba_bal
	$(BA_CHOLMOD_BUILD)/tests/test_ba
	$(BA_CHOLMOD_BUILD)/tests/test_ba_bal

ci-extra:: check-ba-cholmod

# ---- benchmark -------------------------------------------------------------

BA_BENCH_DIR := build/bench
BA_BENCH_LIBDIR := build/double-cholmod
BA_CERES_CXXFLAGS := -O2 -g -std=c++17 -Iinclude -Itools -I/usr/include/eigen3 -I/usr/include/suitesparse
BA_CERES_LIBS := -lceres -lglog -lgflags -lcholmod -lpthread -lm

ba-ceres-dep:
	@if [ ! -f /usr/include/ceres/ceres.h ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get install -y -q --no-install-recommends libceres-dev || \
	      { apt-get update -q && apt-get install -y -q --no-install-recommends libceres-dev; }; \
	  else echo "bench-ba needs libceres-dev (apt-get install libceres-dev)" >&2; exit 1; fi; \
	fi

$(BA_BENCH_DIR)/bench_ba: tools/bench_ba.c tools/bench_ba_ceres.cc tools/bal_model.c tools/bal_model.h include/mvg/ba.h | ba-ceres-dep
	$(MAKE) --no-print-directory WITH_CHOLMOD=1 REAL=double SAN=0 $(BA_BENCH_LIBDIR)/libmvg.a $(BA_BENCH_LIBDIR)/libmvgio.a
	@mkdir -p $(BA_BENCH_DIR)
	$(CC) -std=c99 -O2 -g -D_DEFAULT_SOURCE -DMVG_WITH_CHOLMOD -Iinclude -Itools -c tools/bench_ba.c -o $(BA_BENCH_DIR)/bench_ba.o
	$(CC) -std=c99 -O2 -g -Iinclude -c tools/bal_model.c -o $(BA_BENCH_DIR)/bal_model.o
	$(CXX) $(BA_CERES_CXXFLAGS) -c tools/bench_ba_ceres.cc -o $(BA_BENCH_DIR)/bench_ba_ceres.o
	$(CXX) $(BA_BENCH_DIR)/bench_ba.o $(BA_BENCH_DIR)/bal_model.o $(BA_BENCH_DIR)/bench_ba_ceres.o \
	  $(BA_BENCH_LIBDIR)/libmvgio.a $(BA_BENCH_LIBDIR)/libmvg.a $(BA_CERES_LIBS) -o $@

# synthetic BAL problems: cameras, points, mean track length, sigma, seed
BA_SYNTH := $(BA_BENCH_DIR)/bal_synth
BA_SYNTH_SETS := 100-30000 400-200000 1200-300000
BA_SYNTH_FILES := $(BA_SYNTH_SETS:%=$(BA_BENCH_DIR)/synth/synth-%.txt)

$(BA_SYNTH): tools/bal_synth.c tools/bal_model.c tools/bal_model.h
	$(MAKE) --no-print-directory REAL=double SAN=0 WITH_CHOLMOD=0 build/double/libmvg.a
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -O2 -Wall -Wextra -Iinclude -Itools tools/bal_synth.c tools/bal_model.c \
	  build/double/libmvg.a -lm -o $@

$(BA_BENCH_DIR)/synth/synth-%.txt: $(BA_SYNTH)
	@mkdir -p $(dir $@)
	$(BA_SYNTH) $(word 1,$(subst -, ,$*)) $(word 2,$(subst -, ,$*)) 4 0.5 1 > $@.tmp && mv $@.tmp $@

.PHONY: bench-ba-synth
bench-ba-synth: $(BA_SYNTH_FILES)

bench-ba: $(BA_BENCH_DIR)/bench_ba $(BA_SYNTH_FILES)
	$(BA_BENCH_DIR)/bench_ba $(MVG_DATA)/bal $(BA_SYNTH_FILES) | tee $(BA_BENCH_DIR)/ba.txt

bench:: bench-ba

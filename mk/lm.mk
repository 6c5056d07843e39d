# mk/lm.mk - `make bench`: tools/bench_lm runs the NIST StRD suite with
# mvg_lm_solve, beside Ceres' Levenberg-Marquardt (tools/bench_lm_ceres.cc,
# Debian's libceres-dev) on the same models and Jacobians.  Built only by
# `make bench`; double only.  Figures: docs/bench/lm.md.

BENCH_LM := $(BUILD)/tools/bench_lm
BENCH_LM_CERES := $(BUILD)/tools/bench_lm_ceres
BENCH_LM_DATA := $(MVG_DATA)/nist-strd
CXX ?= g++

$(BENCH_LM): tools/bench_lm.c $(LIB) $(IOLIB)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(CPPFLAGS) $< $(IOLIB) $(LIB) -lm -o $@

$(BENCH_LM_CERES): tools/bench_lm_ceres.cc $(LIB) $(IOLIB)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 $(OPT) -Wall -Wextra $(CPPFLAGS) -I/usr/include/eigen3 $< $(IOLIB) $(LIB) \
	  -lceres -lglog -lm -o $@

.PHONY: bench-lm
ifeq ($(REAL),double)
bench-lm: $(BENCH_LM) $(if $(wildcard /usr/include/ceres/ceres.h),$(BENCH_LM_CERES))
	@echo "== bench_lm: NIST StRD with mvg_lm_solve$(if $(wildcard /usr/include/ceres/ceres.h), and Ceres) (see docs/bench/lm.md)"
ifneq ($(wildcard /usr/include/ceres/ceres.h),)
	$(BENCH_LM_CERES) $(BENCH_LM_DATA) > $(BUILD)/tools/bench_lm_ceres.txt
	$(BENCH_LM) $(BENCH_LM_DATA) $(BUILD)/tools/bench_lm_ceres.txt
else
	@echo "bench_lm: Ceres column skipped (apt-get install -y --no-install-recommends libceres-dev)"
	$(BENCH_LM) $(BENCH_LM_DATA)
endif
else
bench-lm:
	@echo "bench_lm: skipped, the NIST digits and the Ceres comparison need REAL=double"
endif

bench:: bench-lm

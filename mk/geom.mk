# mk/geom.mk - `make bench-geom` (part of `make bench`): tools/bench_geom.cc
# against OpenCV (8-point F, triangulation, decomposition; 200 scenes).
# Needs libopencv-dev (make says so and stops when it is missing).
# Figures: docs/bench/geom.md.

GEOM_BENCH := $(BUILD)/tools/bench_geom
CXX ?= c++

$(GEOM_BENCH): tools/bench_geom.cc $(LIB) $(HDRS)
	@mkdir -p $(dir $@)
	@pkg-config --exists opencv4 || { echo "bench-geom needs OpenCV: apt-get install -y --no-install-recommends libopencv-dev" >&2; exit 1; }
	$(CXX) -std=c++17 -O2 -Wall -Wextra $(CPPFLAGS) $$(pkg-config --cflags opencv4) $< $(LIB) -o $@ \
	  -lopencv_calib3d -lopencv_core -lm

.PHONY: bench-geom
bench-geom: $(GEOM_BENCH)
	$(GEOM_BENCH) 200 100 1.0
bench:: bench-geom

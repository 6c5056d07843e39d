# mk/geom.mk - geom benchmark against OpenCV (built only by `make bench`;
# needs libopencv-dev: apt-get install -y --no-install-recommends libopencv-dev).
#   make bench-geom          build/<variant>/tools/bench_geom (200 scenes)
# Figures: docs/bench/geom.md.

GEOM_BENCH := $(BUILD)/tools/bench_geom
CXX ?= c++

$(GEOM_BENCH): tools/bench_geom.cc $(LIB) $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	@pkg-config --exists opencv4 || { echo "bench-geom needs libopencv-dev (apt-get install -y --no-install-recommends libopencv-dev)" >&2; exit 1; }
	$(CXX) -std=c++17 -O2 -Wall -Wextra $(CPPFLAGS) $$(pkg-config --cflags opencv4) $< $(LIB) -o $@ \
	  -lopencv_calib3d -lopencv_core -lm

.PHONY: bench-geom
bench-geom: $(GEOM_BENCH)
	$(GEOM_BENCH) 200 100 1.0

bench:: bench-geom

# mk/lp.mk - LP benchmark against GLPK (built only by `make bench`; needs
# libglpk-dev: apt-get install -y --no-install-recommends libglpk-dev).
#   make bench               runs every bench, including this one
#   make bench-lp            just this one

LP_BENCH := $(BUILD)/tools/bench_lp

$(LP_BENCH): tools/bench_lp.c $(LIB) $(IOLIB) $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) -O2 -Wall -Wextra $(SANFLAGS) $(CPPFLAGS) $< $(IOLIB) $(LIB) -o $@ -lglpk -lm

.PHONY: bench-lp
bench-lp: $(LP_BENCH)
	$(LP_BENCH) $(MVG_DATA)/netlib-lp

bench:: bench-lp

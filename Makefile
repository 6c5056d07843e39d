# mvg - top-level Makefile.  See README.md.
#
#   make                 build $(BUILD)/libmvg.a (+ libmvgio.a, native only)
#   make check           build and run the CMocka suite
#   make check SAN=1     ... under AddressSanitizer + UBSan
#   make check REAL=float  single-precision build (-DMVG_REAL_FLOAT)
#   make bench           benchmarks against the peers (see mk/*.mk)
#
# Feature fragments live in mk/*.mk and are included at the end; each may
# add tools, benchmarks, and recipes to the double-colon targets
# `bench::` and `ci-extra::` (run by .ci/run).

REAL  ?= double
SAN   ?= 0
WERROR ?= 1
WITH_CHOLMOD ?= 0

BUILD := build/$(REAL)$(if $(filter 1,$(SAN)),-san)$(if $(filter 1,$(WITH_CHOLMOD)),-cholmod)

CC  ?= cc
AR  ?= ar
OPT ?= -O2 -g
# -Wno-sign-conversion: dimensions are int (as in the public API) and are
# converted to size_t for indexing after validation; the remaining
# -Wconversion warnings (narrowing, float<->int, double->float) stay on.
WARN := -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion \
        -Wmissing-prototypes -Wstrict-prototypes -Wdouble-promotion
ifeq ($(WERROR),1)
WARN += -Werror
endif
# ISO C99 and no contraction of a*b + c into a fused multiply-add: the same
# answer to the last bit on every target (README; mk/ident.mk checks it).
CSTD := -std=c99 -ffp-contract=off
CPPFLAGS += -Iinclude
ifeq ($(REAL),float)
CPPFLAGS += -DMVG_REAL_FLOAT
endif
ifeq ($(SAN),1)
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
endif
ifeq ($(WITH_CHOLMOD),1)
CPPFLAGS += -DMVG_WITH_CHOLMOD -I/usr/include/suitesparse
LDLIBS_EXTRA += -lcholmod
endif

CFLAGS_LIB  = $(CSTD) $(OPT) $(WARN) $(SANFLAGS) $(CPPFLAGS)
# tests and tools: same standard, fewer pedantic warnings (CMocka macros)
CFLAGS_TEST = $(CSTD) $(OPT) -Wall -Wextra -Wno-unused-parameter $(SANFLAGS) $(CPPFLAGS) -Itests

LIB_LAYERS := core linalg opt geom recon
LIB_SRC := $(foreach l,$(LIB_LAYERS),$(sort $(wildcard src/$(l)/*.c)))
IO_SRC  := $(sort $(wildcard src/io/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
IO_OBJ  := $(IO_SRC:%.c=$(BUILD)/%.o)
LIB   := $(BUILD)/libmvg.a
IOLIB := $(BUILD)/libmvgio.a

TEST_SUPPORT_SRC := $(sort $(wildcard tests/support/*.c))
TEST_SUPPORT_OBJ := $(TEST_SUPPORT_SRC:%.c=$(BUILD)/%.o)
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

MVG_DATA ?= $(abspath ../shared/data)
export MVG_DATA

.PHONY: all lib check cmocka bench ci-extra clean nm-check
all: lib
lib: $(LIB) $(IOLIB)

$(BUILD)/src/%.o: src/%.c $(wildcard include/mvg/*.h) | $(BUILD)/.dir
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_LIB) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

$(IOLIB): $(IO_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^ $(if $(IO_OBJ),,)

$(BUILD)/.dir:
	@mkdir -p $(BUILD)
	@touch $@

# ---- tests ---------------------------------------------------------------

cmocka:
	@if [ ! -f /usr/include/cmocka.h ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "cmocka missing: installing libcmocka-dev"; \
	    apt-get install -y -q --no-install-recommends libcmocka-dev || \
	      { apt-get update -q && apt-get install -y -q --no-install-recommends libcmocka-dev; }; \
	  else \
	    echo "error: CMocka is missing. Install it with: sudo apt-get install libcmocka-dev" >&2; \
	    exit 1; \
	  fi; \
	fi

$(BUILD)/tests/support/%.o: tests/support/%.c $(wildcard tests/*.h) $(wildcard include/mvg/*.h) | cmocka
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TEST) -c $< -o $@

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT_OBJ) $(LIB) $(IOLIB) $(wildcard tests/*.h) | cmocka
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TEST) $< $(TEST_SUPPORT_OBJ) $(IOLIB) $(LIB) -o $@ -lcmocka $(LDLIBS_EXTRA) -lm

check: $(TEST_BIN)
	@pass=0; fail=0; failed=""; \
	for t in $(TEST_BIN); do \
	  echo "== $$t"; \
	  if $$t; then pass=$$((pass+1)); else fail=$$((fail+1)); failed="$$failed $$t"; fi; \
	done; \
	echo "== $(BUILD): $$pass suites passed, $$fail failed$$failed"; \
	[ $$fail -eq 0 ]

# the core layers must not reference the heap (DESIGN rule 1)
nm-check: $(LIB)
	@bad=$$(nm -u $(LIB) | grep -E '\b(malloc|calloc|realloc|free)\b' || true); \
	if [ -n "$$bad" ]; then echo "heap references in $(LIB):"; echo "$$bad"; exit 1; fi; \
	echo "nm-check: $(LIB) has no malloc/calloc/realloc/free references"

bench::
ci-extra::

clean:
	rm -rf build

-include $(sort $(wildcard mk/*.mk))

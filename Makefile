# mvg - top-level Makefile.  See README.md.
#
# Variants (each builds into its own folder, $(BUILD)):
#   REAL=double|float   mvg_real (float: -DMVG_REAL_FLOAT)    build/double, build/float
#   SAN=1               AddressSanitizer + UBSan               build/double-san
#   WITH_CHOLMOD=1      CHOLMOD back end of the bundle adjuster build/double-cholmod
#   WERROR=0            warnings are not errors
#   CMOCKA=system|shim  the test framework: the system's libcmocka (default
#                       when /usr/include/cmocka.h exists) or the in-tree
#                       shim embedded/cmocka (no package needed)
#
# Targets:
#   make                 $(BUILD)/libmvg.a and libmvgio.a (+ the .so files: make shared)
#   make check           build and run the CMocka suite (tests/test_*.c)
#   make mvg             the command-line program, $(BUILD)/tools/mvg
#   make demo            reconstruct a synthetic scene and the Oxford house
#   make install         PREFIX=/usr/local DESTDIR= (mk/install.mk); make uninstall
#   make nm-check        the libraries reference nothing but the C runtime
#   make check-layers    no source includes a header of a higher layer
#   make embedded        Cortex-M7/M4F/M3 libraries (mk/embedded.mk)
#   make check-qemu      the suites on emulated Cortex-M7 and M4F
#   make footprint       flash/RAM/stack/arena report, build/footprint.md
#   make check-identical the same bits on every target (mk/ident.mk)
#   make wasm            the WebAssembly build (mk/wasm.mk)
#   make bench           benchmarks against the peers (mk/*.mk; docs/benchmarks.md)
#   make ci-extra        every project check CI runs after `make check` (.ci/run)
#
# The fragments mk/*.mk are included at the end; each adds its tools and
# benchmarks and recipes to the double-colon targets `bench::` and
# `ci-extra::`.  Packages are installed by .ci/run only; make says what is
# missing and stops.

REAL  ?= double
SAN   ?= 0
WERROR ?= 1
WITH_CHOLMOD ?= 0

BUILD := build/$(REAL)$(if $(filter 1,$(SAN)),-san)$(if $(filter 1,$(WITH_CHOLMOD)),-cholmod)

# the version, written once in include/mvg/version.h
MVG_VERSION_MAJOR := $(shell sed -n 's/^\#define MVG_VERSION_MAJOR \([0-9]*\).*/\1/p' include/mvg/version.h)
MVG_VERSION_MINOR := $(shell sed -n 's/^\#define MVG_VERSION_MINOR \([0-9]*\).*/\1/p' include/mvg/version.h)
MVG_VERSION_PATCH := $(shell sed -n 's/^\#define MVG_VERSION_PATCH \([0-9]*\).*/\1/p' include/mvg/version.h)
MVG_VERSION := $(MVG_VERSION_MAJOR).$(MVG_VERSION_MINOR).$(MVG_VERSION_PATCH)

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
# No libm: sqrt as the FPU's instruction (no errno path), fmin/fmax (and
# sqrt where there is no instruction) by the library's own copies
# (src/core/libc_only.h says how; tools/check_nm.sh checks every variant).
MVG_LIB_FLAGS := -fno-math-errno -include src/core/libc_only.h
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

CFLAGS_LIB  = $(CSTD) $(OPT) $(WARN) $(MVG_LIB_FLAGS) $(SANFLAGS) $(CPPFLAGS)
CFLAGS_IO   = $(CSTD) $(OPT) $(WARN) $(SANFLAGS) $(CPPFLAGS)
# tests and tools: same standard, fewer pedantic warnings (CMocka macros)
CFLAGS_TEST = $(CSTD) $(OPT) -Wall -Wextra -Wno-unused-parameter $(SANFLAGS) $(CPPFLAGS) -Itests

# Layers, lowest first (DESIGN.md); src/io is the file layer, native only.
LIB_LAYERS := core linalg opt geom recon
LIB_SRC := $(foreach l,$(LIB_LAYERS),$(sort $(wildcard src/$(l)/*.c)))
IO_SRC  := $(sort $(wildcard src/io/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
IO_OBJ  := $(IO_SRC:%.c=$(BUILD)/%.o)
LIB   := $(BUILD)/libmvg.a
IOLIB := $(BUILD)/libmvgio.a
HDRS  := $(wildcard include/*.h include/mvg/*.h)
# each object also depends on the private headers it includes (src/*/...
# _internal.h, recon_proj.h): the compiler writes them to OBJ.d beside it
DEPFLAGS := -MMD -MP

MVG_DATA ?= $(abspath ../shared/data)
export MVG_DATA

.PHONY: all lib check bench ci-extra clean nm-check check-layers cmocka-check
all: lib
lib: $(LIB) $(IOLIB)

$(BUILD)/src/%.o: src/%.c $(HDRS) src/core/libc_only.h | $(BUILD)/.dir
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_LIB) $(DEPFLAGS) -c $< -o $@
# the file layer may use the C library (and libm): no libc_only.h there
$(BUILD)/src/io/%.o: src/io/%.c $(HDRS) | $(BUILD)/.dir
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_IO) $(DEPFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
$(IOLIB): $(IO_OBJ)
$(LIB) $(IOLIB):
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

$(BUILD)/.dir:
	@mkdir -p $(BUILD)
	@touch $@

# ---- tests ---------------------------------------------------------------
# tests/test_*.c are found by name; each links the support objects, the
# file layer and the library, and any object a fragment adds as a
# prerequisite of its binary (every .o prerequisite is linked).

CMOCKA ?= $(if $(wildcard /usr/include/cmocka.h),system,shim)
ifeq ($(CMOCKA),shim)
CMOCKA_CFLAGS := -Iembedded/cmocka
CMOCKA_OBJ := $(BUILD)/tests/cmocka_shim.o
CMOCKA_LIBS :=
else
CMOCKA_CFLAGS :=
CMOCKA_OBJ :=
CMOCKA_LIBS := -lcmocka
endif

TEST_SUPPORT_SRC := $(sort $(wildcard tests/support/*.c))
TEST_SUPPORT_OBJ := $(TEST_SUPPORT_SRC:%.c=$(BUILD)/%.o) $(CMOCKA_OBJ)
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

# the suites that exercise the BAL camera model link it (tools/bal_model.c)
BAL_MODEL_OBJ := $(BUILD)/tools-obj/bal_model.o
$(BUILD)/tests/test_ba $(BUILD)/tests/test_ba_bal: $(BAL_MODEL_OBJ)
$(BUILD)/tools-obj/%.o: tools/%.c $(HDRS) $(wildcard tools/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TEST) -Itools $(DEPFLAGS) -c $< -o $@

# a change of CMOCKA rebuilds the support objects (and so the suites)
CMOCKA_STAMP := $(BUILD)/tests/.cmocka-$(CMOCKA)
$(CMOCKA_STAMP):
	@mkdir -p $(dir $@)
	@rm -f $(BUILD)/tests/.cmocka-*
	@touch $@

cmocka-check:
ifeq ($(CMOCKA),shim)
	@echo "note: /usr/include/cmocka.h not found: the tests build with the in-tree shim embedded/cmocka (libcmocka-dev gives the real CMocka)"
else
	@[ -f /usr/include/cmocka.h ] || { echo "error: CMOCKA=system but /usr/include/cmocka.h is missing: apt-get install libcmocka-dev, or make CMOCKA=shim" >&2; exit 1; }
endif

$(BUILD)/tests/cmocka_shim.o: embedded/cmocka/cmocka_shim.c embedded/cmocka/cmocka.h $(CMOCKA_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TEST) $(CMOCKA_CFLAGS) -D_POSIX_C_SOURCE=200809L -c $< -o $@

$(BUILD)/tests/support/%.o: tests/support/%.c $(wildcard tests/*.h) $(HDRS) $(CMOCKA_STAMP) | cmocka-check
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TEST) $(CMOCKA_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT_OBJ) $(LIB) $(IOLIB) $(wildcard tests/*.h) | cmocka-check
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TEST) $(CMOCKA_CFLAGS) $< $(filter %.o,$^) $(IOLIB) $(LIB) -o $@ $(CMOCKA_LIBS) $(LDLIBS_EXTRA) -lm

# the support objects are built by a pattern rule for the suites' pattern
# rule: keep them (make would delete them as intermediates)
.SECONDARY: $(TEST_SUPPORT_OBJ) $(BAL_MODEL_OBJ)

check: $(TEST_BIN)
	@pass=0; fail=0; failed=""; \
	for t in $(TEST_BIN); do \
	  echo "== $$t"; \
	  if $$t; then pass=$$((pass+1)); else fail=$$((fail+1)); failed="$$failed $$t"; fi; \
	done; \
	echo "== $(BUILD): $$pass suites passed, $$fail failed$$failed"; \
	[ $$fail -eq 0 ]

# ---- tools and benchmarks ---------------------------------------------------
# One rule for every single-file tool tools/NAME.c: $(BUILD)/tools/NAME,
# linked with both libraries (and BENCH_LIBS_NAME, e.g. -lglpk).  The
# fragments name the tool and say how to run it.
CFLAGS_TOOL = $(CSTD) $(OPT) -Wall -Wextra -Wno-unused-parameter $(SANFLAGS) $(CPPFLAGS) -Itools -Itests
$(BUILD)/tools/%: tools/%.c $(LIB) $(IOLIB) $(HDRS) $(wildcard tools/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TOOL) $< $(IOLIB) $(LIB) -o $@ $(BENCH_LIBS_$*) $(LDLIBS_EXTRA) -lm

# ---- checks ------------------------------------------------------------------

# What the libraries of this variant (and, with the cross compilers present,
# every Cortex-M library) reference: the C runtime's memcpy, memmove,
# memset, memcmp and nothing else (no libm, no heap, no stdio), and, on the
# soft-float M3, libgcc's helpers.  libmvgio (native only) is checked for
# the heap-free rule's exception list instead: see tools/check_nm.sh.
nm-check: $(LIB) $(IOLIB)
	@tools/check_nm.sh nm $(LIB) $(if $(filter 1,$(WITH_CHOLMOD)),cholmod)
	@tools/check_nm.sh nm-io $(IOLIB)

check-layers:
	@tools/check_layers.sh

bench::
ci-extra::
ci-extra:: check-layers

clean:
	rm -rf build

-include $(sort $(wildcard mk/*.mk))
-include $(wildcard $(BUILD)/src/*/*.d $(BUILD)/tools-obj/*.d $(BUILD)/tools-obj/*/*.d $(BUILD)/tests/support/*.d)

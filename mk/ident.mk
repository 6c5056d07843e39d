# mk/ident.mk - the same answer to the last bit on every target (issue 23).
#
#   make check-identical   run the fixed scenes of tests/ident/ident.c on
#                          every target in this run and compare:
#                            double: native (x86-64, gcc) = WebAssembly (emcc,
#                                    node) = Cortex-M7 (arm-none-eabi-gcc, QEMU)
#                            float:  native (gcc, -DMVG_REAL_FLOAT) =
#                                    WebAssembly = Cortex-M4F (QEMU)
#                          byte for byte (every output as exact values, a
#                          digest per scene and one for the run: see
#                          tests/support/digest.h); a difference fails,
#                          naming the first output that differs.  Before
#                          that: the comparison's self-test (it must fail on
#                          a changed value), tests/test_digest (one ulp
#                          changes the digest) and check-fp-flags.
#   make check-fp-flags    every flag set that compiles the library has
#                          -std=c99 -ffp-contract=off and nothing that lets
#                          the compiler change a value (tests/ident/fpflags.sh),
#                          and no built library holds a fused multiply-add
#                          instruction or calls fma.
#
# Outputs: build/ident/<target>.txt (diff any two of one precision).  The
# runs are redone on every call: the point is to compare the targets with
# each other in one run, never with digests kept from an earlier one.

IDENT_DIR := build/ident
IDENT_SRC := tests/ident/ident.c tests/support/digest.c
IDENT_DEP := $(IDENT_SRC) tests/support/digest.h $(wildcard include/mvg/*.h) mk/ident.mk
IDENT_CFLAGS := $(CSTD) -O2 -g -Wall -Wextra -Werror -Iinclude -Itests
IDENT_TIMEOUT ?= 300
EMB_OBJDUMP ?= arm-none-eabi-objdump
IDENT_REAL_float := -DMVG_REAL_FLOAT
IDENT_REAL_double :=

# ---- native: the variants' own libraries (build/double, build/float)
.PHONY: ident-native-libs
ident-native-libs:
	@$(MAKE) --no-print-directory REAL=double SAN=0 WITH_CHOLMOD=0 build/double/libmvg.a
	@$(MAKE) --no-print-directory REAL=float SAN=0 WITH_CHOLMOD=0 build/float/libmvg.a
$(IDENT_DIR)/native-%/ident: $(IDENT_DEP) ident-native-libs
	@mkdir -p $(dir $@)
	$(CC) $(IDENT_CFLAGS) $(IDENT_REAL_$*) $(IDENT_SRC) build/$*/libmvg.a -lm -o $@

# ---- WebAssembly: the library compiled as the shipped module is
# (mk/wasm.mk's language, optimisation and code-generation flags), run by node
# (deferred: mk/wasm.mk is included after this file)
IDENT_WASM_SRC := $(foreach l,core linalg opt geom recon,$(sort $(wildcard src/$(l)/*.c)))
IDENT_WASM_FLAGS = $(filter -std=% -O% -f% -m%,$(WASM_FLAGS))
$(IDENT_DIR)/wasm-%/ident.js: $(IDENT_DEP) $(IDENT_WASM_SRC) mk/wasm.mk
	@mkdir -p $(dir $@)
	$(WASM_EMCC) $(IDENT_WASM_FLAGS) -Wall -Wextra -Werror -Iinclude -Itests $(IDENT_REAL_$*) \
	  -sENVIRONMENT=node -sSINGLE_FILE=1 -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=16777216 \
	  $(IDENT_WASM_SRC) $(IDENT_SRC) -o $@

# ---- Cortex-M7 (double) and M4F (float): the libraries of mk/embedded.mk,
# the test images' runtime (startup, semihosting stdout, heap in PSRAM)
define IDENT_emb
$(IDENT_DIR)/$(1)/ident.elf: $(IDENT_DEP) $(EMB_DIR)/$(1)/libmvg.a $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/rt/syscalls.o embedded/mps2.ld
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(IDENT_CFLAGS) -ffunction-sections -fdata-sections -Iembedded \
	  $(EMB_LDFLAGS) $(EMB_LD_$(1)) $(IDENT_SRC) $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/rt/syscalls.o \
	  $(EMB_DIR)/$(1)/libmvg.a -lm -lc -lgcc -o $$@
endef
$(foreach t,m7 m4f,$(eval $(call IDENT_emb,$(t))))

# ---- the runs (always redone).  A run that fails, times out or faults
# leaves an output without its last line "ident end": compare.sh names it.
IDENT_QEMU_IO := -nographic -monitor none -serial none -chardev stdio,id=sh0 \
   -semihosting-config enable=on,target=native,chardev=sh0
IDENT_RUNS := native-double wasm-double m7 native-float wasm-float m4f
.PHONY: ident-force $(IDENT_RUNS:%=ident-run-%)
ident-force:
ident_run = @{ $(1) || echo "ident: exit status $$?"; } > $@.tmp 2>&1 </dev/null; mv $@.tmp $@; \
   echo "ident $(notdir $(basename $@)): $$(sed -n 's/^all digest //p' $@ | grep . || echo 'no digest')"
$(IDENT_DIR)/native-%.txt: $(IDENT_DIR)/native-%/ident ident-force
	$(call ident_run,timeout $(IDENT_TIMEOUT) $<)
$(IDENT_DIR)/wasm-%.txt: $(IDENT_DIR)/wasm-%/ident.js ident-force
	$(call ident_run,timeout $(IDENT_TIMEOUT) node $<)
$(IDENT_DIR)/m7.txt: $(IDENT_DIR)/m7/ident.elf ident-force
	$(call ident_run,timeout $(IDENT_TIMEOUT) $(EMB_QEMU) $(EMB_QEMU_m7) $(IDENT_QEMU_IO) -kernel $<)
$(IDENT_DIR)/m4f.txt: $(IDENT_DIR)/m4f/ident.elf ident-force
	$(call ident_run,timeout $(IDENT_TIMEOUT) $(EMB_QEMU) $(EMB_QEMU_m4f) $(IDENT_QEMU_IO) -kernel $<)
.PRECIOUS: $(IDENT_DIR)/native-%/ident $(IDENT_DIR)/wasm-%/ident.js

# ---- the flags, and what they produced
IDENT_FLAGSETS := CFLAGS_LIB EMB_LIBFLAGS EMB_LTO_FLAGS WASM_FLAGS IDENT_WASM_FLAGS
# x86 FMA3/FMA4 (vfmadd132sd, vfnmsub231ps, vfmaddsd, ...) and the ARM VFP
# fused forms (vfma/vfms/vfnma/vfnms; vmla/vmls are not fused: they round
# the product, as a vmul then vadd would)
IDENT_FMA_X86 := \bvfn?m(add|sub)(sub|add)?[0-9]*[ps][sd]\b
IDENT_FMA_ARM := \svfn?m[as]\.f(16|32|64)\s
.PHONY: check-fp-flags
check-fp-flags: ident-native-libs $(EMB_DIR)/m7/libmvg.a $(EMB_DIR)/m4f/libmvg.a
	@bad=0; \
	$(foreach v,$(IDENT_FLAGSETS),tests/ident/fpflags.sh $(v) $($(v)) || bad=1;) \
	for l in build/double/libmvg.a build/float/libmvg.a; do \
	  n=$$(objdump -d $$l | grep -cE '$(IDENT_FMA_X86)'); \
	  f=$$(nm -u $$l | grep -wE 'fmaf?|fmal' | tr '\n' ' '); \
	  if [ "$$n" -ne 0 ] || [ -n "$$f" ]; then echo "fp flags: $$l: $$n fused multiply-add instructions $$f"; bad=1; \
	  else echo "fp flags: $$l: no fused multiply-add"; fi; \
	done; \
	for l in $(EMB_DIR)/m7/libmvg.a $(EMB_DIR)/m4f/libmvg.a; do \
	  n=$$($(EMB_OBJDUMP) -d $$l | grep -cE '$(IDENT_FMA_ARM)'); \
	  f=$$($(EMB_NM) -u $$l | grep -wE 'fmaf?|fmal' | tr '\n' ' '); \
	  if [ "$$n" -ne 0 ] || [ -n "$$f" ]; then echo "fp flags: $$l: $$n fused multiply-add instructions $$f"; bad=1; \
	  else echo "fp flags: $$l: no fused multiply-add (vmla/vmls: separately rounded)"; fi; \
	done; \
	[ $$bad -eq 0 ]

# ---- the check
.PHONY: check-identical
check-identical: check-fp-flags $(IDENT_RUNS:%=$(IDENT_DIR)/%.txt)
	@$(MAKE) --no-print-directory REAL=double SAN=0 WITH_CHOLMOD=0 build/double/tests/test_digest >/dev/null
	@build/double/tests/test_digest > $(IDENT_DIR)/test_digest.log 2>&1 || { cat $(IDENT_DIR)/test_digest.log; exit 1; }
	@echo "test_digest: one ulp of any output changes the digest and only that output's line"
	@tests/ident/compare.sh --selftest $(IDENT_DIR)/native-double.txt
	@s=0; \
	tests/ident/compare.sh double native-double=$(IDENT_DIR)/native-double.txt \
	  wasm-double=$(IDENT_DIR)/wasm-double.txt m7=$(IDENT_DIR)/m7.txt || s=1; \
	tests/ident/compare.sh float native-float=$(IDENT_DIR)/native-float.txt \
	  wasm-float=$(IDENT_DIR)/wasm-float.txt m4f=$(IDENT_DIR)/m4f.txt || s=1; \
	exit $$s

ci-extra:: check-identical

# ---- other compilers and -march (make check-identical-compilers; not in
# CI: each rebuilds the library).  Double only, against native-double:
#   clang-x86     clang, -O2
#   gcc-march     gcc -O3 -march=native (FMA hardware where the host has it)
#   clang-march   clang -O2 -march=native
#   clang-m7      clang for the Cortex-M7 (-fshort-enums: the AAPCS enum
#                 size arm-none-eabi-gcc uses), linked and run as m7
# Each with $(CSTD); IDENT_ALT_EXTRA="-std=gnu99" (or -ffp-contract=on) shows
# the check failing on the fused builds.
IDENT_ALT := clang-x86 gcc-march clang-march clang-m7
IDENT_ALT_EXTRA ?=
IDENT_ALT_CC_clang-x86 := clang -O2
IDENT_ALT_CC_gcc-march := gcc -O3 -march=native
IDENT_ALT_CC_clang-march := clang -O2 -march=native
IDENT_ALT_CC_clang-m7 := clang --target=arm-none-eabi $(EMB_ARCH_m7) -fshort-enums --sysroot=/usr/lib/arm-none-eabi -Os -fno-math-errno
IDENT_LIB_SRC := $(foreach l,core linalg opt geom recon,$(sort $(wildcard src/$(l)/*.c)))
.PHONY: check-identical-compilers $(IDENT_ALT:%=ident-alt-%)
$(IDENT_ALT:%=ident-alt-%): ident-alt-%: $(IDENT_DIR)/native-double.txt $(EMB_DIR)/m7/rt/startup.o $(EMB_DIR)/m7/rt/syscalls.o
	@d=$(IDENT_DIR)/alt-$*; rm -rf $$d; mkdir -p $$d/o; \
	for s in $(IDENT_LIB_SRC); do \
	  $(IDENT_ALT_CC_$*) $(CSTD) $(IDENT_ALT_EXTRA) -Iinclude -c $$s -o $$d/o/$$(echo $$s | tr / _).o || exit 1; \
	done; \
	$(if $(filter %-m7,$*),$(EMB_AR),$(AR)) rcs $$d/libmvg.a $$d/o/*.o && \
	$(if $(filter %-m7,$*),\
	  $(EMB_CC) $(EMB_ARCH_m7) $(IDENT_CFLAGS) -Iembedded $(EMB_LDFLAGS) $(EMB_LD_m7) $(IDENT_SRC) \
	    $(EMB_DIR)/m7/rt/startup.o $(EMB_DIR)/m7/rt/syscalls.o $$d/libmvg.a -lm -lc -lgcc -o $$d/ident.elf && \
	  { timeout $(IDENT_TIMEOUT) $(EMB_QEMU) $(EMB_QEMU_m7) $(IDENT_QEMU_IO) -kernel $$d/ident.elf > $$d/out.txt 2>&1 </dev/null || true; },\
	  $(CC) $(IDENT_CFLAGS) $(IDENT_SRC) $$d/libmvg.a -lm -o $$d/ident && { $$d/ident > $$d/out.txt 2>&1 || true; }) && \
	tests/ident/compare.sh "double, $(IDENT_ALT_CC_$*) $(CSTD) $(IDENT_ALT_EXTRA)" \
	  native-double=$(IDENT_DIR)/native-double.txt $*=$$d/out.txt
check-identical-compilers: $(IDENT_ALT:%=ident-alt-%)

# mk/embedded.mk - Cortex-M builds, footprint report and the test suites on
# emulated cores (issue 11).  See docs/footprint.md and embedded/README.md.
#
#   make embedded     libmvg.a (every layer but src/io) for three targets:
#                       m7   Cortex-M7, fpv5-d16 hard float, double build
#                       m4f  Cortex-M4F, fpv4-sp-d16 hard float, float build
#                       m3   Cortex-M3, no FPU, double (soft float)
#                     with -fstack-usage and the stack gate below; checks
#                     that no object references the heap (arm-none-eabi-nm -u)
#   make footprint    build/footprint.md (sizes, stack depth, arena bytes);
#                     make footprint-publish copies it to docs/footprint.md.
#                     The M7 and M4F pipeline programs and probes are
#                     linked with -flto (EMB_LTO_TARGETS, below); the plain
#                     ones are <target>/pipeline_min-nolto.elf, nolto-probe*
#   make check-identical-lto  the bits of the -flto build on QEMU = native
#                     (make check-identical runs it)
#   make check-qemu   tests/test_*.c through the CMocka shim under QEMU:
#                     M7 on mps2-an500 (double), M4F on mps2-an386 (float)
#   make check-qemu-m3  the same on mps2-an385 (Cortex-M3, soft double)
#
# Stack gate: no library function may have a frame above EMB_STACK_MAX bytes
# (-Wstack-usage, an error under -Werror; VLAs/alloca, i.e. unbounded
# frames, fail it too).  6144 bytes: the largest legitimate fixed-size
# frames are the Kanatani route's (rm_kanatani ~5.3 KB on M7, its driver
# and size query ~2.4 KB, the daq upgrade and the projective factorization
# ~1.9 KB) and the quadrifocal residual (1.6 KB); since issue 22 the
# Hartley pipeline's are smaller (mvg_recon_projective 1,280, eb_run
# 1,160, mvg_reconstruct_uncalibrated 872, the search 792 bytes: their
# tables in the arena).  Nothing that grows with the problem may be on the
# stack: it belongs in the arena.  The worst-case chain (docs/footprint.md,
# ~5.6 KB on M7 for the pipeline) is what sizes a task's stack; the gate
# keeps single frames from creeping up unnoticed.

comma := ,
empty :=
space := $(empty) $(empty)
EMB_CC   ?= arm-none-eabi-gcc
EMB_AR   ?= arm-none-eabi-ar
EMB_SIZE ?= arm-none-eabi-size
EMB_NM   ?= arm-none-eabi-nm
EMB_QEMU ?= qemu-system-arm
EMB_OPT  ?= -Os -g
EMB_STACK_MAX ?= 6144
EMB_TIMEOUT ?= 400
EMB_DIR  := build/embedded
EMB_TARGETS := m7 m4f m3

EMB_ARCH_m7  := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
EMB_ARCH_m4f := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -DMVG_REAL_FLOAT
EMB_ARCH_m3  := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
EMB_QEMU_m7  := -M mps2-an500 -cpu cortex-m7
EMB_QEMU_m4f := -M mps2-an386 -cpu cortex-m4
EMB_QEMU_m3  := -M mps2-an385 -cpu cortex-m3
EMB_LD_m7    := -Wl,--defsym=__psram_base=0x60000000

# $(MVG_LIB_FLAGS) (the Makefile): -fno-math-errno, so sqrt becomes vsqrt
# on the FPU targets instead of a libm call with an errno path, and the
# library's own fmin/fmax; on the M3 (no FPU) its own sqrt too
# (MVG__SOFT_SQRT, src/core/libc_only.h).  tools/check_nm.sh checks that
# each library references nothing but memcpy/memmove/memset/memcmp and
# libgcc's helpers (make embedded).
EMB_LIBDEFS_m3 := -DMVG__SOFT_SQRT
# MVG_BA_FIXED_KERNELS: the bundle adjuster's fixed-size paths of the
# pipeline's bundles (src/opt/ba_points.c, ba_reduced.c: stage 1's
# 11-parameter camera, stage 6's 6 + 5, 3-parameter points; the generic
# loops' arithmetic, so the same bits) at -Os too: on the M7, 15 x 50 in
# 107.2 M instructions instead of 141.8 M for +6.0 KB of the pipeline
# program's flash (docs/bench/embedded.md "M7 instructions, session 9").
# EMB_LIBDEFS= builds without them.
EMB_LIBDEFS ?= -DMVG_BA_FIXED_KERNELS
# EMB_O2_SRC: library sources compiled at -O2 instead of $(EMB_OPT) (the
# rest stays for size).  By default the packed Cholesky factor of the
# bundles' reduced system (its register-blocked rows are left out at -Os:
# the same bits either way): on the M7 15 x 50 in 10 M instructions fewer
# for ~1 KB of flash, which takes the run under 1e8.  The same section has
# what -O2 of the whole library or of other layers gives.
EMB_O2_SRC ?= src/linalg/chol_packed.c
# -fdump-tree-optimized-lineno: the compiler's GIMPLE of each object
# (<object dir>/<source>.<pass>.optimized, beside the .su and .ci files;
# no effect on the code), from which embedded/tools/stackdepth -d reads
# how many arguments each indirect call passes and how many parameters
# each function takes (make footprint's stack bound).
EMB_LIBFLAGS := $(CSTD) $(EMB_OPT) $(WARN) -Werror -Iinclude \
   -ffunction-sections -fdata-sections $(MVG_LIB_FLAGS) \
   -fstack-usage -fcallgraph-info=su -fdump-tree-optimized-lineno -Wstack-usage=$(EMB_STACK_MAX)
# test images: the suites' own flags plus the shim ahead of any cmocka.h
EMB_TESTFLAGS := $(CSTD) -O2 -g -Wall -Wextra -Wno-unused-parameter -Werror \
   -Werror=implicit-function-declaration -ffunction-sections -fdata-sections \
   -Iembedded/cmocka -Iembedded -Iinclude -Itests
EMB_LDFLAGS := -nostartfiles -Tembedded/mps2.ld -Wl,--gc-sections
EMB_HEAP_SYMS := malloc calloc realloc free _sbrk _malloc_r _calloc_r _realloc_r _free_r
EMB_WRAP := -Wl,$(subst $(space),$(comma),$(patsubst %,--wrap=%,$(EMB_HEAP_SYMS)))

# Suites that need the file layer stay native-only (src/io is not built for
# the target): those including a header that only src/io uses (e.g.
# mvg/tracks_io.h, mvg/mps.h), or using a POSIX file system.  The rest run
# on the target unchanged.  EMB_NATIVE_ONLY may be extended by hand.
EMB_IO_HDRS := $(sort $(filter-out $(shell grep -ho 'mvg/[a-z0-9_]*\.h' $(LIB_SRC) /dev/null),\
    $(shell grep -ho 'mvg/[a-z0-9_]*\.h' $(IO_SRC) /dev/null)))
EMB_IO_RE := $(subst $(space),|,$(strip mkdtemp mkstemp clitest\.h $(foreach h,$(EMB_IO_HDRS),[<"]$(subst .,\.,$(h))[>"])))
EMB_NATIVE_ONLY := $(EMB_NATIVE_ONLY) $(shell grep -lE '$(EMB_IO_RE)' tests/test_*.c 2>/dev/null)
EMB_TEST_SRC := $(filter-out $(EMB_NATIVE_ONLY),$(sort $(wildcard tests/test_*.c)))
EMB_SUPPORT_SRC := $(sort $(wildcard tests/support/*.c))
EMB_RT_SRC := embedded/startup.c embedded/syscalls.c embedded/cmocka/cmocka_shim.c

.PHONY: embedded footprint check-qemu $(EMB_TARGETS:%=embedded-%) $(EMB_TARGETS:%=check-qemu-%)

define EMB_target
EMB_OBJ_$(1) := $$(LIB_SRC:%.c=$(EMB_DIR)/$(1)/%.o)
# every private header too (src/*/*.h: ba_internal.h's struct layouts are
# compiled into several objects; without them a changed header left
# objects of the old layout beside new ones)
$(EMB_DIR)/$(1)/src/%.o: src/%.c $$(wildcard include/mvg/*.h src/*/*.h) src/core/libc_only.h mk/embedded.mk
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LIBFLAGS) $(EMB_LIBDEFS) $(EMB_LIBDEFS_$(1)) $$(if $$(filter $$<,$(EMB_O2_SRC)),-O2) -c $$< -o $$@
$(EMB_DIR)/$(1)/libmvg.a: $$(EMB_OBJ_$(1))
	@rm -f $$@
	$(EMB_AR) rcs $$@ $$^
embedded-$(1): $(EMB_DIR)/$(1)/libmvg.a
	@bad=$$$$($(EMB_NM) -u $$< | grep -wE '$(subst $(space),|,$(EMB_HEAP_SYMS))' || true); \
	if [ -n "$$$$bad" ]; then echo "heap references in $$<:"; echo "$$$$bad"; exit 1; fi
	@tools/check_nm.sh $(EMB_NM) $$<
	@$(EMB_SIZE) -t $$< | tail -1 | awk '{printf "embedded $(1): text %s data %s bss %s bytes, no heap references\n", $$$$1, $$$$2, $$$$3}'

# runtime + test images (same tests/test_*.c as natively)
$(EMB_DIR)/$(1)/rt/%.o: embedded/%.c $$(wildcard embedded/*.h embedded/cmocka/*.h)
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_TESTFLAGS) -c $$< -o $$@
$(EMB_DIR)/$(1)/tests/support/%.o: tests/support/%.c $$(wildcard tests/*.h include/mvg/*.h embedded/cmocka/*.h)
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_TESTFLAGS) -c $$< -o $$@
EMB_RT_$(1) := $$(EMB_RT_SRC:embedded/%.c=$(EMB_DIR)/$(1)/rt/%.o) $$(EMB_SUPPORT_SRC:%.c=$(EMB_DIR)/$(1)/%.o)
EMB_IMG_$(1) := $$(EMB_TEST_SRC:tests/%.c=$(EMB_DIR)/$(1)/tests/%.elf)
$(EMB_DIR)/$(1)/tests/%.elf: tests/%.c $$(EMB_RT_$(1)) $(EMB_DIR)/$(1)/libmvg.a $$(wildcard tests/*.h embedded/cmocka/*.h) embedded/mps2.ld
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_TESTFLAGS) $(EMB_LDFLAGS) $(EMB_LD_$(1)) $$< $$(filter %.o,$$^) $(EMB_DIR)/$(1)/libmvg.a -lm -lc -lgcc -o $$@
# suites that link a tool's object (as natively: the Makefile's test rules)
$(EMB_DIR)/$(1)/tests/test_ba.elf $(EMB_DIR)/$(1)/tests/test_ba_bal.elf: $(EMB_DIR)/$(1)/tools/bal_model.o
$(EMB_DIR)/$(1)/tools/%.o: tools/%.c $$(wildcard tools/*.h include/mvg/*.h)
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_TESTFLAGS) -Itools -c $$< -o $$@
check-qemu-$(1): $$(EMB_IMG_$(1))
	@$(if $(strip $(EMB_NATIVE_ONLY)),echo "$(1): native-only suites (src/io or POSIX files) not run on the target: $(notdir $(basename $(EMB_NATIVE_ONLY)))")
	@embedded/run-qemu.sh "$(EMB_QEMU) $(EMB_QEMU_$(1))" $(EMB_TIMEOUT) $(1) $$^
endef
$(foreach t,$(EMB_TARGETS),$(eval $(call EMB_target,$(t))))

# embedded/firmware_example.c, compiled as a user's firmware would be
# (the user's flags: no libc_only.h) and linked with -lc -lgcc only (no
# -lm), no syscall library and every heap entry point wrapped
define EMB_fw
$(EMB_DIR)/$(1)/firmware_example.elf: embedded/firmware_example.c $(EMB_DIR)/$(1)/libmvg.a $(EMB_DIR)/$(1)/rt/startup.o embedded/mps2.ld $$(wildcard include/mvg/*.h)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(CSTD) -Os -Wall -Wextra -Werror -Iinclude -ffunction-sections -fdata-sections \
	  --specs=nano.specs $(EMB_LDFLAGS) $(EMB_WRAP) $$< $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/libmvg.a -lc -lgcc -o $$@
	@$(EMB_SIZE) -A $$@ | awk '$$$$1==".mvg_arena"{a=$$$$2} $$$$1==".text"{t=$$$$2} END{printf "firmware_example $(1): .text %d bytes, .mvg_arena %d bytes, linked without libm or heap\n", t, a}'
endef
$(foreach t,m7 m4f,$(eval $(call EMB_fw,$(t))))

embedded: $(EMB_TARGETS:%=embedded-%) $(EMB_DIR)/m7/firmware_example.elf $(EMB_DIR)/m4f/firmware_example.elf

check-qemu: check-qemu-m7 check-qemu-m4f

# keep the objects and images (pattern-rule intermediates)
.PRECIOUS: $(foreach t,$(EMB_TARGETS),$(EMB_DIR)/$(t)/rt/%.o $(EMB_DIR)/$(t)/tests/support/%.o \
    $(EMB_DIR)/$(t)/fp/probe-mode%.o $(EMB_DIR)/$(t)/fp/%.o $(EMB_DIR)/$(t)/probe%.elf)

ci-extra:: embedded footprint check-qemu

# ---- footprint -------------------------------------------------------------
# The workload (embedded/workload.h): the uncalibrated pipeline of
# include/mvg/recon.h.
EMB_PIPELINE_HDR := include/mvg/recon.h

# Link-time optimisation (issue 22, session 11): the pipeline program and
# the probes of the targets in EMB_LTO_TARGETS are linked as a firmware
# built with LTO is - library, workload and program compiled with -flto
# (EMB_LTO_FLAGS: the library's flags and EMB_O2_SRC at -O2, as the plain
# build; GCC keeps each function's own optimisation level through LTO),
# linked with -flto into one partition (-flto-partition=one: one ltrans
# unit, the smallest program here, and one set of the files below).  The
# link also writes, beside the program (<program>.ltrans0.ltrans.*): the
# frames (.su) and call graph (.ci) of the code as linked, GCC's GIMPLE of
# it (.optimized) and the ltrans object (.o, -save-temps: its relocations
# give the functions whose address is taken), from which make footprint's
# static stack bound is computed (embedded/tools/stackdepth).  The plain
# (non-LTO) programs stay as <dir>/<target>/pipeline_min-nolto.elf and
# nolto-probe<N>.elf.  EMB_LTO_TARGETS= restores the plain build as the
# default.  docs/bench/embedded.md "LTO, session 11": M7 flash 119,544 ->
# 113,920 bytes, static stack bound 5,800 -> 5,640, the same bits.
EMB_LTO_TARGETS ?= m7 m4f
EMB_LTO_FLAGS := $(CSTD) -Os $(WARN) -Werror -Iinclude -ffunction-sections -fdata-sections $(MVG_LIB_FLAGS) $(EMB_LIBDEFS) -flto
EMB_LTO_LINK := -Os -flto=auto -flto-partition=one -fstack-usage -fcallgraph-info=su -fdump-tree-optimized-lineno -save-temps
EMB_PROBE_RUN = timeout $(if $(filter 0,$(2)),$(EMB_TIMEOUT),1800) $(EMB_QEMU) $(EMB_QEMU_$(1)) -icount shift=0 -nographic -monitor none -serial none \
	  -chardev stdio,id=sh0 -semihosting-config enable=on,target=native,chardev=sh0 -kernel $< > $@.tmp 2>&1 </dev/null \
	  || { cat $@.tmp; echo "probe on $(1) failed"; }; mv $@.tmp $@

# $(1) target, $(2) the plain programs' prefix ("" or "nolto-"/"-nolto")
define EMB_fp_target
$(EMB_DIR)/$(1)/fp/%.o: embedded/%.c embedded/workload.h $$(wildcard embedded/*.inc include/mvg/*.h) mk/embedded.mk
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LIBFLAGS) -Wno-missing-prototypes -Iembedded  -c $$< -o $$@
# the no-heap link: no syscall library, every heap entry point wrapped
$(EMB_DIR)/$(1)/pipeline_min$(3).elf: $(EMB_DIR)/$(1)/fp/pipeline_min.o $(EMB_DIR)/$(1)/fp/workload.o $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/libmvg.a embedded/mps2.ld mk/embedded.mk
	$(EMB_CC) $(EMB_ARCH_$(1)) --specs=nano.specs $(EMB_LDFLAGS) $(EMB_WRAP) -Wl,-Map=$$@.map $$(filter %.o %.a,$$^) -lm -lc -lgcc -o $$@
$(EMB_DIR)/$(1)/fp/probe-mode%.o: embedded/probe.c embedded/workload.h $$(wildcard include/mvg/*.h)
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LIBFLAGS) -Wno-missing-prototypes -Iembedded  -DEMB_PROBE_MODE=$$* -c $$< -o $$@
$(EMB_DIR)/$(1)/$(2)probe%.elf: $(EMB_DIR)/$(1)/fp/probe-mode%.o $(EMB_DIR)/$(1)/fp/workload.o $$(EMB_RT_$(1)) $(EMB_DIR)/$(1)/libmvg.a embedded/mps2.ld
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LDFLAGS) $(EMB_LD_$(1)) $$(filter %.o %.a,$$^) -lm -lc -lgcc -o $$@
# probe0: make footprint (CI); probe1: noise sweep (make bench)
$(EMB_DIR)/$(1)/$(2)probe%.log: $(EMB_DIR)/$(1)/$(2)probe%.elf
	$$(call EMB_PROBE_RUN,$(1),$$*)
endef
# the LTO objects (<dir>/<target>-lto/) and programs of target $(1)
define EMB_lto_target
EMB_LTO_OBJ_$(1) := $$(LIB_SRC:%.c=$(EMB_DIR)/$(1)-lto/%.o)
$(EMB_DIR)/$(1)-lto/%.o: %.c $$(wildcard include/mvg/*.h src/*/*.h embedded/*.h embedded/*.inc) src/core/libc_only.h mk/embedded.mk
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LTO_FLAGS) $(EMB_LIBDEFS_$(1)) $$(if $$(filter $$<,$(EMB_O2_SRC)),-O2) -Wno-missing-prototypes -Iembedded  -c $$< -o $$@
$(EMB_DIR)/$(1)-lto/embedded/probe-mode%.o: embedded/probe.c embedded/workload.h $$(wildcard include/mvg/*.h) mk/embedded.mk
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LTO_FLAGS) -Wno-missing-prototypes -Iembedded  -DEMB_PROBE_MODE=$$* -c $$< -o $$@
$(EMB_DIR)/$(1)/pipeline_min.elf: $(EMB_DIR)/$(1)-lto/embedded/pipeline_min.o $(EMB_DIR)/$(1)-lto/embedded/workload.o $(EMB_DIR)/$(1)/rt/startup.o $$(EMB_LTO_OBJ_$(1)) embedded/mps2.ld mk/embedded.mk
	@rm -f $$@.ltrans*
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LTO_LINK) --specs=nano.specs $(EMB_LDFLAGS) $(EMB_WRAP) -Wl,-Map=$$@.map $$(filter %.o,$$^) -lm -lc -lgcc -o $$@
$(EMB_DIR)/$(1)/probe%.elf: $(EMB_DIR)/$(1)-lto/embedded/probe-mode%.o $(EMB_DIR)/$(1)-lto/embedded/workload.o $$(EMB_RT_$(1)) $$(EMB_LTO_OBJ_$(1)) embedded/mps2.ld
	@rm -f $$@.ltrans*
	$(EMB_CC) $(EMB_ARCH_$(1)) $(EMB_LTO_LINK) $(EMB_LDFLAGS) $(EMB_LD_$(1)) $$(filter %.o,$$^) -lm -lc -lgcc -o $$@
$(EMB_DIR)/$(1)/probe%.log: $(EMB_DIR)/$(1)/probe%.elf
	$$(call EMB_PROBE_RUN,$(1),$$*)
endef
$(foreach t,m7 m4f,$(if $(filter $(t),$(EMB_LTO_TARGETS)),\
  $(eval $(call EMB_fp_target,$(t),nolto-,-nolto))$(eval $(call EMB_lto_target,$(t))),\
  $(eval $(call EMB_fp_target,$(t),,))))
.PRECIOUS: $(foreach t,m7 m4f,$(EMB_DIR)/$(t)-lto/embedded/probe-mode%.o $(EMB_DIR)/$(t)/nolto-probe%.elf)
# the plain programs beside the LTO ones (make footprint's "without -flto" rows)
EMB_NOLTO_ELF := $(foreach t,$(filter m7 m4f,$(EMB_LTO_TARGETS)),$(EMB_DIR)/$(t)/pipeline_min-nolto.elf)

# The same bits with LTO: tests/ident/ident.c (mk/ident.mk) compiled with
# -flto and linked with the LTO objects as the programs above are, run on
# QEMU and compared byte for byte with the native run of its precision.
# make check-identical runs it too (the prerequisite below): the M7 and M4F
# programs are built so by default.
EMB_IDENT_LTO := $(foreach t,$(filter m7 m4f,$(EMB_LTO_TARGETS)),build/ident/$(t)-lto.txt)
EMB_IDENT_REAL_m7 := double
EMB_IDENT_REAL_m4f := float
define EMB_ident_lto
build/ident/$(1)-lto/ident.elf: tests/ident/ident.c tests/support/digest.c tests/support/digest.h $$(EMB_LTO_OBJ_$(1)) $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/rt/syscalls.o embedded/mps2.ld mk/embedded.mk
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(CSTD) -O2 -g -Wall -Wextra -Werror -Iinclude -Itests -Iembedded -ffunction-sections -fdata-sections \
	  -flto=auto -flto-partition=one $(EMB_LDFLAGS) $(EMB_LD_$(1)) tests/ident/ident.c tests/support/digest.c \
	  $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/rt/syscalls.o $$(EMB_LTO_OBJ_$(1)) -lm -lc -lgcc -o $$@
build/ident/$(1)-lto.txt: build/ident/$(1)-lto/ident.elf ident-force
	$$(call ident_run,timeout $$(IDENT_TIMEOUT) $(EMB_QEMU) $(EMB_QEMU_$(1)) $$(IDENT_QEMU_IO) -kernel $$<)
endef
$(foreach t,$(filter m7 m4f,$(EMB_LTO_TARGETS)),$(eval $(call EMB_ident_lto,$(t))))
.PHONY: check-identical-lto
check-identical-lto: $(EMB_IDENT_LTO) $(foreach t,$(filter m7 m4f,$(EMB_LTO_TARGETS)),build/ident/native-$(EMB_IDENT_REAL_$(t)).txt)
	@s=0; $(foreach t,$(filter m7 m4f,$(EMB_LTO_TARGETS)),tests/ident/compare.sh $(EMB_IDENT_REAL_$(t)) \
	  native-$(EMB_IDENT_REAL_$(t))=build/ident/native-$(EMB_IDENT_REAL_$(t)).txt $(t)-lto=build/ident/$(t)-lto.txt || s=1;) exit $$s
check-identical: check-identical-lto

$(EMB_DIR)/tools/stackdepth: embedded/tools/stackdepth.c
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -O2 -Wall -Wextra -Werror $< -o $@

# Native runs of the pipeline in both real types (embedded/tools/
# pipeline_native.c): the noise sweep that the single-precision statement of
# docs/footprint.md rests on (float is the M4F's arithmetic; natively because
# each emulated float run is 2-5 G instructions), and the per-stage arena
# peaks.  The libraries are the native variants' own (build/double,
# build/float), built by a recursive make.
EMB_NATIVE := $(EMB_DIR)/native
EMB_SWEEP_SEEDS ?= 20
.PHONY: emb-native-libs
emb-native-libs:
	@$(MAKE) --no-print-directory REAL=double SAN=0 WITH_CHOLMOD=0 build/double/libmvg.a
	@$(MAKE) --no-print-directory REAL=float SAN=0 WITH_CHOLMOD=0 build/float/libmvg.a
$(EMB_NATIVE)/pipeline_native-%: embedded/tools/pipeline_native.c emb-native-libs
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) -O2 -g -Wall -Wextra -Werror -Iinclude $(if $(filter float,$*),-DMVG_REAL_FLOAT) $< build/$*/libmvg.a -lm -o $@
$(EMB_NATIVE)/sweep-%.log: $(EMB_NATIVE)/pipeline_native-%
	$< sweep $(EMB_SWEEP_SEEDS) > $@.tmp && mv $@.tmp $@
$(EMB_NATIVE)/stages-%.log: $(EMB_NATIVE)/pipeline_native-%
	$< stages 15 50 1 1 > $@.tmp && mv $@.tmp $@
# the same with the small-RAM options (the minimal program's): what each
# stage holds when the bundles are matrix-free
$(EMB_NATIVE)/stages-lowmem-%.log: $(EMB_NATIVE)/pipeline_native-%
	EMB_LOWMEM=1 $< stages 15 50 1 1 > $@.tmp && mv $@.tmp $@
EMB_NATIVE_LOGS := $(foreach r,double float,$(EMB_NATIVE)/sweep-$(r).log $(EMB_NATIVE)/stages-$(r).log \
    $(EMB_NATIVE)/stages-lowmem-$(r).log)
.PRECIOUS: $(EMB_NATIVE)/pipeline_native-%

footprint: embedded $(EMB_DIR)/tools/stackdepth $(EMB_DIR)/m7/pipeline_min.elf $(EMB_DIR)/m4f/pipeline_min.elf $(EMB_NOLTO_ELF) $(EMB_DIR)/m7/probe0.log $(EMB_DIR)/m4f/probe0.log $(EMB_NATIVE_LOGS)
	@EMB_DIR=$(EMB_DIR) EMB_STACK_MAX=$(EMB_STACK_MAX) EMB_LIBDEFS="$(EMB_LIBDEFS)" EMB_O2_SRC="$(EMB_O2_SRC)" EMB_LTO_TARGETS="$(EMB_LTO_TARGETS)" LAYERS="$(LIB_LAYERS)" EMB_SWEEP_SEEDS=$(EMB_SWEEP_SEEDS) \
	  PIPELINE_HDR="$(EMB_PIPELINE_HDR)" HEAP_SYMS="$(EMB_HEAP_SYMS)" \
	  embedded/footprint.sh > $(EMB_DIR)/footprint.md.tmp && mv $(EMB_DIR)/footprint.md.tmp build/footprint.md
	@tail -1 build/footprint.md
	@echo "wrote build/footprint.md (docs/footprint.md is the published copy: make footprint-publish)"
# the published report: copied on purpose, never rewritten by make footprint
.PHONY: footprint-publish
footprint-publish: footprint
	cp build/footprint.md docs/footprint.md

# ---- benchmark (make bench; not in CI) ----------------------------------------
# docs/bench/embedded.md: floating-point operations per stage from the
# instrumented native build (embedded/tools/flopcount.hpp: the library
# compiled as C++ with a counting double), the noise sweep in float (M4F)
# and double (M7) under QEMU, the 30 x 200 run.  Needs g++.
EMB_FLOP_DIR := $(EMB_DIR)/native-flops
EMB_FLOP_SRC := $(filter-out %cholmod.c,$(LIB_SRC)) embedded/workload.c embedded/tools/flops.c
EMB_FLOP_OBJ := $(EMB_FLOP_SRC:%.c=$(EMB_FLOP_DIR)/%.o)
$(EMB_FLOP_DIR)/%.o: %.c embedded/tools/flopcount.hpp embedded/workload.h $(wildcard include/mvg/*.h embedded/*.inc)
	@mkdir -p $(dir $@)
	g++ -std=gnu++17 -fpermissive -w -O2 -Iinclude -Iembedded -include embedded/tools/flopcount.hpp  -x c++ -c $< -o $@
$(EMB_FLOP_DIR)/flops: $(EMB_FLOP_OBJ)
	g++ $^ -o $@ -lm
$(EMB_FLOP_DIR)/flops.log: $(EMB_FLOP_DIR)/flops
	$< > $@
$(EMB_FLOP_DIR)/flops-small.log: $(EMB_FLOP_DIR)/flops
	EMB_LOWMEM=1 $< > $@

.PHONY: bench-embedded
# EMB_BENCH_M4F=1: the QEMU sweep on the M4F too (float; hours under load:
# docs/footprint.md has the float sweep run natively)
EMB_BENCH_M4F ?= 0
bench-embedded: footprint $(EMB_FLOP_DIR)/flops.log $(EMB_FLOP_DIR)/flops-small.log $(EMB_DIR)/m7/probe1.log $(if $(filter 1,$(EMB_BENCH_M4F)),$(EMB_DIR)/m4f/probe1.log)
	@mkdir -p build/bench
	@EMB_DIR=$(EMB_DIR) PIPELINE_HDR="$(EMB_PIPELINE_HDR)" EMB_BENCH_M4F=$(EMB_BENCH_M4F) embedded/bench.sh > build/bench/embedded.md.tmp && \
	  mv build/bench/embedded.md.tmp build/bench/embedded.md
	@echo "wrote build/bench/embedded.md (the published copy is docs/bench/embedded.md: copy it there on purpose)"
bench:: bench-embedded

# ---- the arena table (embedded/README.md): the pipeline's size queries over
# a grid of views x tracks x visibility, natively (double, float) and on the
# emulated M7 (double) and M4F (float).  Queries only: seconds.
#   make arena-table   -> build/embedded/arena-<target>.txt
ARENA_TARGETS := native-double native-float m7 m4f
$(EMB_DIR)/arena/native-%: embedded/tools/arena_table.c emb-native-libs
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) -O2 -Wall -Wextra -Werror -Iinclude $(if $(filter float,$*),-DMVG_REAL_FLOAT) $< build/$*/libmvg.a -o $@
define EMB_arena
$(EMB_DIR)/arena/$(1).elf: embedded/tools/arena_table.c $(EMB_DIR)/$(1)/libmvg.a $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/rt/syscalls.o embedded/mps2.ld
	@mkdir -p $$(dir $$@)
	$(EMB_CC) $(EMB_ARCH_$(1)) $(CSTD) -O2 -Wall -Wextra -Werror -Iinclude -Iembedded -ffunction-sections -fdata-sections \
	  $(EMB_LDFLAGS) $(EMB_LD_$(1)) $$< $(EMB_DIR)/$(1)/rt/startup.o $(EMB_DIR)/$(1)/rt/syscalls.o $(EMB_DIR)/$(1)/libmvg.a -lc -lgcc -o $$@
$(EMB_DIR)/arena-$(1).txt: $(EMB_DIR)/arena/$(1).elf
	timeout 300 $(EMB_QEMU) $(EMB_QEMU_$(1)) -nographic -monitor none -serial none -chardev stdio,id=sh0 \
	  -semihosting-config enable=on,target=native,chardev=sh0 -kernel $$< > $$@.tmp 2>&1 </dev/null; mv $$@.tmp $$@
endef
$(foreach t,m7 m4f,$(eval $(call EMB_arena,$(t))))
$(EMB_DIR)/arena-native-%.txt: $(EMB_DIR)/arena/native-%
	$< > $@.tmp && mv $@.tmp $@
.PHONY: arena-table
arena-table: $(ARENA_TARGETS:%=$(EMB_DIR)/arena-%.txt)
	@for t in $(ARENA_TARGETS); do echo "== $$t: $$(head -1 $(EMB_DIR)/arena-$$t.txt)"; grep -c '^arena ' $(EMB_DIR)/arena-$$t.txt; done

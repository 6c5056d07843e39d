# mk/wasm.mk - mvg in the browser (issue 10): the library + wasm/mvg_wasm.c
# built with Emscripten into wasm/build/mvg.wasm + ES module, the JS API
# wasm/mvg.js, the demo wasm/demo/, and their tests.

WASM_EMCC := NODE_PATH=/usr/share/nodejs emcc
WASM_OUT := wasm/build
WASM_LIB_SRC := $(foreach l,core linalg opt geom recon,$(sort $(wildcard src/$(l)/*.c))) src/io/tracks.c
WASM_EXPORTS := _mvg_wasm_reconstruct,_mvg_wasm_synth,_mvg_wasm_parse,_mvg_wasm_error,_mvg_wasm_status_name,_mvg_wasm_warning_text,_mvg_wasm_free,_mvg_wasm_malloc,_mvg_wasm_heap_used,_malloc,_free
# Size (issue 22, footprint; both routes' module, gzip -9): -O3 334,634 B raw /
# 136,737 gz; -Oz 219,486 / 98,959 (-Os 218,902 / 99,494); + -flto (one
# module: cross-file inlining and dead code) 218,664 / 98,691; +
# -sMALLOC=emmalloc (the small allocator instead of dlmalloc; the module
# mallocs a handful of blocks a call: tracks, arena, result) 210,983 /
# 95,842.  Not available here: --closure 1 (no closure-compiler in the
# Debian emscripten package; it would shrink the glue, not the module).
# -Oz and -flto change no value (no fast-math; contraction off; make
# check-identical compares wasm with native and the M7).
# Session 8 (issue 22, after the modulus homotopy and the calibration
# ladder had taken it to 228,012 / 103,428): the module's own strtod and
# snprintf (WASM_GLUE_SRC below) 200,215 / 89,800 with the second wasm-opt
# pass (alone that pass: 227,133 / 102,954).  Tried and not kept:
# -sBINARYEN_EXTRA_PASSES=-Oz,--converge inside emcc (103,096: runs before
# the meta-DCE), -sBINARYEN_IGNORE_IMPLICIT_TRAPS=1 (larger gz).
# The price is speed: `make wasm-bench` back to back on a loaded machine
# (load average 11-15 on 2 cores), WASM / native, -O3 vs this: Table 2
# 1.48-1.86 vs 2.18-2.20, 30 x 500 1.22-1.40 vs 1.90-1.97 (-Os the same as
# -Oz).  A hybrid (src/opt/ba*.c and src/linalg at -O3, the rest -Oz, no
# LTO) is 247,063 / 107,187: over the 100 KB aim.
WASM_FLAGS := -std=c99 -ffp-contract=off -Oz -flto -Wall -Wextra -Werror -Iinclude \
   -sMALLOC=emmalloc -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createMvgModule -sENVIRONMENT=web,worker \
   -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=16777216 -sFILESYSTEM=1 \
   -sEXPORTED_FUNCTIONS=$(WASM_EXPORTS) \
   -sEXPORTED_RUNTIME_METHODS=FS,UTF8ToString,stringToUTF8,lengthBytesUTF8

# A second binaryen pass over the linked module (emcc's own is one -Oz
# before its meta-DCE; this one iterates -Oz to a fixed point on the final
# module, whose imports and exports it leaves as they are, so the glue
# still matches): 228,012 -> 227,133 B raw, 103,428 -> 102,954 gz
# (issue 22).  Same semantics: binaryen's passes keep every value (no
# fast-math; --low-memory-unused and --zero-filled-memory are the two
# assumptions emcc's own pass makes for this layout: GLOBAL_BASE 1024,
# memory fresh from the glue).
WASM_OPT := wasm-opt
WASM_OPT_FLAGS := -Oz --converge --low-memory-unused --zero-filled-memory

# wasm/libc_small.c: the module's strtod and snprintf instead of musl's
# (its long-double strtod and full printf were ~9 KB of the gzipped
# module; see the file), checked against glibc by wasm-libc-check.
WASM_GLUE_SRC := wasm/mvg_wasm.c wasm/libc_small.c

$(WASM_OUT)/mvg_core.mjs: $(WASM_LIB_SRC) $(WASM_GLUE_SRC) $(wildcard include/mvg/*.h src/*/*.h) mk/wasm.mk
	@mkdir -p $(WASM_OUT)
	$(WASM_EMCC) $(WASM_FLAGS) $(WASM_LIB_SRC) $(WASM_GLUE_SRC) -o $@
	$(WASM_OPT) $(WASM_OPT_FLAGS) $(WASM_OUT)/mvg_core.wasm -o $(WASM_OUT)/mvg_core.wasm
	cp $(WASM_OUT)/mvg_core.wasm $(WASM_OUT)/mvg.wasm

.PHONY: wasm wasm-check wasm-bench wasm-size
wasm: $(WASM_OUT)/mvg_core.mjs
	@raw=$$(stat -c %s $(WASM_OUT)/mvg_core.wasm); gz=$$(gzip -9 -c $(WASM_OUT)/mvg_core.wasm | wc -c); \
	  echo "wasm: $(WASM_OUT)/mvg.wasm $$raw bytes raw, $$gz bytes gzip -9"

WASM_NATIVE := build/double/tools/mvg
wasm-check: wasm $(WASM_NATIVE) wasm-libc-check
	node wasm/test/node_test.mjs $(WASM_NATIVE)
	@if [ -d wasm/node_modules/ajv ]; then node wasm/test/schema_test.mjs $(WASM_NATIVE); \
	else echo "wasm-check: the schema test needs 'npm ci' in wasm/"; exit 1; fi
	@if [ ! -f wasm/test/browser_test.mjs ]; then echo "wasm-check: no browser test yet"; \
	elif [ -d wasm/node_modules/playwright-core ] && [ -x /usr/bin/chromium ]; then node wasm/test/browser_test.mjs; \
	else echo "wasm-check: browser test needs 'npm ci' in wasm/ and /usr/bin/chromium"; exit 1; fi

# wasm/libc_small.c against the host's C library: the same case program
# built natively (glibc's strtod and snprintf) and with emcc + libc_small.c
# (run by node) must print the same lines.
WASM_LIBC_T := build/wasm-test/libc_small
$(WASM_LIBC_T)/cases.js: wasm/test/libc_small_cases.c wasm/libc_small.c mk/wasm.mk
	@mkdir -p $(WASM_LIBC_T)
	$(WASM_EMCC) -std=c99 -O2 -Wall -Wextra -Werror -sENVIRONMENT=node -sWASM_ASYNC_COMPILATION=0 wasm/test/libc_small_cases.c wasm/libc_small.c -o $@
$(WASM_LIBC_T)/cases-native: wasm/test/libc_small_cases.c mk/wasm.mk
	@mkdir -p $(WASM_LIBC_T)
	$(CC) -std=c99 -O2 -Wall -Wextra -Werror wasm/test/libc_small_cases.c -o $@ -lm
.PHONY: wasm-libc-check
wasm-libc-check: $(WASM_LIBC_T)/cases.js $(WASM_LIBC_T)/cases-native
	$(WASM_LIBC_T)/cases-native > $(WASM_LIBC_T)/native.txt
	node $(WASM_LIBC_T)/cases.js > $(WASM_LIBC_T)/wasm.txt
	@if cmp -s $(WASM_LIBC_T)/native.txt $(WASM_LIBC_T)/wasm.txt; then \
	  echo "wasm-libc-check: libc_small.c = the host libc on $$(wc -l < $(WASM_LIBC_T)/native.txt) cases"; \
	else diff $(WASM_LIBC_T)/native.txt $(WASM_LIBC_T)/wasm.txt | head -20; echo "wasm-libc-check: FAIL"; exit 1; fi

wasm-bench: wasm $(WASM_NATIVE)
	node wasm/test/bench.mjs $(WASM_NATIVE)

ci-extra:: wasm wasm-check

# the demo serves its own copy of the package (wasm/demo/lib, ignored)
WASM_PKG_JS := wasm/mvg.js wasm/worker.js
wasm: wasm/demo/lib/build/mvg_core.mjs
wasm/demo/lib/build/mvg_core.mjs: $(WASM_OUT)/mvg_core.mjs $(WASM_PKG_JS)
	@mkdir -p wasm/demo/lib/build
	cp $(WASM_PKG_JS) wasm/demo/lib/
	cp $(WASM_OUT)/mvg_core.mjs $(WASM_OUT)/mvg_core.wasm wasm/demo/lib/build/

# The npm package (issue 20): `npm pack` in wasm/, the tarball installed
# into a scratch app (build/wasm-pkg/app, offline: no dependency to fetch)
# and bundled there by esbuild for the browser (esbuild: wasm/'s
# devDependency, from `npm ci`); wasm/test/package_test.mjs checks the
# tarball's files, the bundle (no node: import, no require, nothing of
# node's), runs the package from the scratch app in node (both entries) and
# the bundle in headless Chromium, and type-checks wasm/test/types_check.ts
# against mvg.d.ts with tsc (devDependency typescript).
.PHONY: wasm-package
wasm-package: wasm
	@if [ ! -x wasm/node_modules/.bin/esbuild ]; then echo "wasm-package: needs 'npm ci' in wasm/"; exit 1; fi
	node wasm/test/package_test.mjs

ci-extra:: wasm-package

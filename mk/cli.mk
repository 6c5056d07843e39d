# mk/cli.mk - the `mvg` command-line program, `make demo`, `make fuzz`.
#
#   make mvg        build $(BUILD)/tools/mvg
#   make demo       reconstruct a synthetic Table-2 scene and (when the data
#                   is present) the Oxford house; pictures in build/demo/
#   make fuzz       libFuzzer targets for every reader (clang), FUZZ_SECONDS each

MVG_CLI := $(BUILD)/tools/mvg
CLI_SRC := $(sort $(wildcard tools/cli/*.c)) tools/bal_model.c
CLI_OBJ := $(CLI_SRC:tools/%.c=$(BUILD)/cli-obj/%.o)
CLI_OBJ += $(BUILD)/cli-obj/cli/hartley_tables.o

$(BUILD)/cli-obj/%.o: tools/%.c $(HDRS) $(wildcard tools/*.h) $(wildcard tools/cli/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TOOL) -D_POSIX_C_SOURCE=200809L -c $< -o $@

$(BUILD)/cli-obj/cli/hartley_tables.o: tools/hartley_tables.c $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TOOL) -D_POSIX_C_SOURCE=200809L -Dmain=hartley_tables_main -c $< -o $@

$(MVG_CLI): $(CLI_OBJ) $(LIB) $(IOLIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_TOOL) $(CLI_OBJ) $(IOLIB) $(LIB) -o $@ $(LDLIBS_EXTRA) -lm

.PHONY: mvg demo fuzz
mvg: $(MVG_CLI)

# the end-to-end CLI tests run the built program
$(BUILD)/tests/test_cli: $(MVG_CLI)
$(BUILD)/tests/test_cli_input: $(MVG_CLI)

demo: $(MVG_CLI)
	@MVG_DATA="$(MVG_DATA)" sh tools/demo.sh $(MVG_CLI) build/demo

# ---- fuzzing (clang + libFuzzer) -----------------------------------------
FUZZ_SECONDS ?= 20
# extra libFuzzer flags; CI passes a fixed -seed so a run can be replayed
FUZZ_FLAGS ?=
FUZZ_DIR := build/fuzz
FUZZ_TARGETS := $(patsubst tools/fuzz/fuzz_%.c,%,$(wildcard tools/fuzz/fuzz_*.c))
FUZZ_LIB_SRC := $(LIB_SRC) $(IO_SRC)

$(FUZZ_DIR)/fuzz_%: tools/fuzz/fuzz_%.c $(FUZZ_LIB_SRC) $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	clang -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -Iinclude -Isrc/io $< $(FUZZ_LIB_SRC) -o $@ -lm

fuzz: $(FUZZ_TARGETS:%=$(FUZZ_DIR)/fuzz_%)
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_DIR)/corpus_$$t; \
	  cp -n tools/fuzz/seeds/$$t.* $(FUZZ_DIR)/corpus_$$t/ 2>/dev/null || true; \
	  echo "== fuzz $$t for $(FUZZ_SECONDS) s"; \
	  if ! $(FUZZ_DIR)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=4096 $(FUZZ_FLAGS) \
	      -artifact_prefix=$(FUZZ_DIR)/crash_$$t- $(FUZZ_DIR)/corpus_$$t > $(FUZZ_DIR)/$$t.log 2>&1; then \
	    tail -40 $(FUZZ_DIR)/$$t.log; echo "fuzz $$t: FAILED (input saved as $(FUZZ_DIR)/crash_$$t-*)"; exit 1; \
	  fi; \
	  grep -E '^Done|^#[0-9]+ *DONE' $(FUZZ_DIR)/$$t.log | tail -1; \
	done

# CI: the demo must exit 0, and each reader is fuzzed for a bounded time
ci-extra:: demo
	$(MAKE) fuzz FUZZ_SECONDS=10 FUZZ_FLAGS=-seed=1

# the output tests (tests/test_cli_out.c) run the built program too
$(BUILD)/tests/test_cli_out: $(MVG_CLI)

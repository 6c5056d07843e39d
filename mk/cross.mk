# mk/cross.mk - compile checks of the core layers for Cortex-M4F (float
# build) and with Emscripten.  The full embedded build and QEMU tests are in
# mk/embedded.mk.

CROSS_LAYERS := core linalg opt geom recon
CROSS_SRC := $(foreach l,$(CROSS_LAYERS),$(sort $(wildcard src/$(l)/*.c)))
M4F_DIR := build/cross-m4f
M4F_OBJ := $(CROSS_SRC:%.c=$(M4F_DIR)/%.o)
M4F_CFLAGS := -std=c99 -Os -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard \
   -ffunction-sections -fdata-sections -Wall -Wextra -Wpedantic -Wshadow -Wconversion \
   -Wno-sign-conversion -Wdouble-promotion -Werror -DMVG_REAL_FLOAT -Iinclude

$(M4F_DIR)/%.o: %.c $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	arm-none-eabi-gcc $(M4F_CFLAGS) -c $< -o $@

$(M4F_DIR)/libmvg.a: $(M4F_OBJ)
	rm -f $@
	arm-none-eabi-ar rcs $@ $^

.PHONY: cross-m4f emcc-check
cross-m4f: $(M4F_DIR)/libmvg.a
	arm-none-eabi-size -t $(M4F_DIR)/libmvg.a | tail -1
	@bad=$$(arm-none-eabi-nm -u $(M4F_DIR)/libmvg.a | grep -E '\b(malloc|calloc|realloc|free|_sbrk)\b' || true); \
	if [ -n "$$bad" ]; then echo "heap references:"; echo "$$bad"; exit 1; fi

EMCC_DIR := build/emcc-check
EMCC_OBJ := $(CROSS_SRC:%.c=$(EMCC_DIR)/%.o)
$(EMCC_DIR)/%.o: %.c $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	NODE_PATH=/usr/share/nodejs emcc -std=c99 -O2 -Wall -Wextra -Werror -Iinclude -c $< -o $@

emcc-check: $(EMCC_OBJ)
	@echo "emcc-check: $(words $(EMCC_OBJ)) objects compiled with emcc"

ci-extra:: cross-m4f emcc-check

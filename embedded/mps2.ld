/* embedded/mps2.ld - memory map of QEMU's mps2-an385/an386/an500 boards:
 * 4 MB ZBT SSRAM1 at 0 (code, vector table), 4 MB SSRAM2/3 at 0x20000000
 * (.data, .bss, stack at the top), 16 MB PSRAM (heap, used only by the
 * test images' newlib malloc) at 0x21000000 on AN385/AN386 and at
 * 0x60000000 on AN500: link with -Wl,--defsym=__psram_base=0x60000000. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(Reset_Handler)

SECTIONS
{
    .text : {
        KEEP(*(.isr_vector))
        *(.text .text.*)
        *(.rodata .rodata.*)
        KEEP(*(.init)) KEEP(*(.fini))
        . = ALIGN(4);
    } > FLASH
    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
    .data : {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);
    .bss (NOLOAD) : {
        . = ALIGN(4);
        __bss_start = .;
        *(.bss .bss.*) *(COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM
    /* the workspace arena of a firmware (embedded/firmware_example.c):
       not cleared at reset (NOLOAD, outside .bss), 8-byte aligned (MVG_ALIGN);
       on a part with several RAMs, put it in the one the arena should use
       (e.g. > DTCM) */
    .mvg_arena (NOLOAD) : ALIGN(8) {
        *(.mvg_arena)
    } > RAM
    __heap_start = DEFINED(__psram_base) ? __psram_base : 0x21000000;
    __heap_end = __heap_start + 16M;
    __stack_top = ORIGIN(RAM) + LENGTH(RAM);
    end = __bss_end;
}

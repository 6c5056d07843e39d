/* embedded/startup.c - reset and fault handling for the mps2 QEMU images.
 *
 * Vector table at 0 (the mps2 boards boot from ZBT SSRAM1), then
 * Reset_Handler: copy .data from its load address, clear .bss, enable the
 * FPU through CPACR (cp10/cp11 full access) on FPU builds, call main and
 * leave QEMU through semihosting SYS_EXIT_EXTENDED with main's return
 * code.  Faults print the exception, stacked PC and fault status
 * registers and exit with status 99, so a crashing test image fails fast
 * instead of hanging until the timeout.  Used by the test images and by
 * the footprint programs, which link no syscall library.
 */
#include <stdint.h>
#include "semihost.h"

extern uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end;
extern void __stack_top(void); /* linker symbol; a function type so it fits the table */
int main(void);
void Reset_Handler(void);
void mvg_emb_fault(void);
void mvg_emb_systick(void);

typedef void (*mvg_vector)(void);

/* SysTick handler: weak, so an image can count ticks (instruction probe). */
__attribute__((weak)) void mvg_emb_systick(void) {}

__attribute__((section(".isr_vector"), used))
const mvg_vector mvg_vectors[16] = {
    __stack_top, Reset_Handler,
    mvg_emb_fault, mvg_emb_fault, mvg_emb_fault, mvg_emb_fault, /* NMI HardFault MemManage BusFault */
    mvg_emb_fault, 0, 0, 0, 0,                                  /* UsageFault, reserved */
    mvg_emb_fault, mvg_emb_fault, 0, mvg_emb_fault,             /* SVC DebugMon - PendSV */
    mvg_emb_systick,
};

static void put_hex(char *b, uint32_t v)
{
    int i;
    for (i = 0; i < 8; i++) b[i] = "0123456789abcdef"[(v >> (28 - 4 * i)) & 15u];
}

void mvg_emb_fault(void)
{
    static char msg[] = "\n*** fault: exception xxxxxxxx pc xxxxxxxx cfsr xxxxxxxx"
                        " hfsr xxxxxxxx bfar xxxxxxxx\n";
    uint32_t ipsr, sp;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    __asm__ volatile("tst lr, #4\n\tite eq\n\tmrseq %0, msp\n\tmrsne %0, psp" : "=r"(sp));
    put_hex(msg + 22, ipsr);
    put_hex(msg + 34, ((const uint32_t *)sp)[6]);   /* stacked PC */
    put_hex(msg + 48, *(volatile uint32_t *)0xE000ED28u);
    put_hex(msg + 62, *(volatile uint32_t *)0xE000ED2Cu);
    put_hex(msg + 76, *(volatile uint32_t *)0xE000ED38u);
    sh_puts(msg);
    sh_exit(99);
    for (;;) {}
}

void Reset_Handler(void)
{
    volatile uint32_t *s = &__data_load, *d = &__data_start; /* volatile: no memcpy call */
    while (d < &__data_end) *d++ = *s++;
    for (d = &__bss_start; d < &__bss_end; d++) *d = 0;
#if defined(__ARM_FP)
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20; /* CPACR: cp10, cp11 full access */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
    sh_exit(main());
    for (;;) {}
}

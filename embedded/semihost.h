/* embedded/semihost.h - ARM semihosting calls (bkpt 0xab on M-profile),
 * as QEMU implements them with -semihosting-config enable=on. */
#ifndef MVG_SEMIHOST_H
#define MVG_SEMIHOST_H
#include <stdint.h>

#define SH_OPEN 0x01
#define SH_WRITE 0x05
#define SH_WRITE0 0x04
#define SH_CLOCK 0x10
#define SH_EXIT_EXTENDED 0x20
#define SH_ADP_APPLICATION_EXIT 0x20026u

static inline int sh_call(int op, void *arg)
{
    register int r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* Exit QEMU with `code` as its exit status. */
static inline void sh_exit(int code)
{
    uint32_t blk[2];
    blk[0] = SH_ADP_APPLICATION_EXIT;
    blk[1] = (uint32_t)code;
    sh_call(SH_EXIT_EXTENDED, blk);
}

static inline void sh_puts(const char *s)
{
    sh_call(SH_WRITE0, (void *)s);
}
#endif

/* embedded/syscalls.c - the newlib system calls the test images need.
 * stdout/stderr go to the host through semihosting (":tt"); every file
 * open fails (there is no data on the target, so data-driven tests skip);
 * the heap is the 16 MB PSRAM region of the linker script.  The library
 * itself never links this file (see the footprint programs). */
#include <errno.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/times.h>
#include <time.h>
#include "semihost.h"

extern unsigned char __heap_start[], __heap_end[];

int _write(int fd, const char *buf, int len);
int _read(int fd, char *buf, int len);
int _open(const char *path, int flags, int mode);
int _close(int fd);
int _lseek(int fd, int off, int whence);
int _fstat(int fd, struct stat *st);
int _isatty(int fd);
void *_sbrk(ptrdiff_t incr);
void _exit(int code);
int _kill(int pid, int sig);
int _getpid(void);
clock_t _times(struct tms *t);

static int sh_tty(int mode)
{
    static int h[2] = {-1, -1};
    int i = mode == 4 ? 0 : 1;
    if (h[i] < 0) {
        uint32_t blk[3];
        blk[0] = (uint32_t)(uintptr_t)":tt";
        blk[1] = (uint32_t)mode; /* 4: "w" (stdout), 8: "a" (stderr) */
        blk[2] = 3;
        h[i] = sh_call(SH_OPEN, blk);
    }
    return h[i];
}

int _write(int fd, const char *buf, int len)
{
    uint32_t blk[3];
    if (fd != 1 && fd != 2) { errno = EBADF; return -1; }
    blk[0] = (uint32_t)sh_tty(fd == 1 ? 4 : 8);
    blk[1] = (uint32_t)(uintptr_t)buf;
    blk[2] = (uint32_t)len;
    return len - sh_call(SH_WRITE, blk); /* returns bytes NOT written */
}

int _read(int fd, char *buf, int len) { (void)fd; (void)buf; (void)len; return 0; }
int _open(const char *path, int flags, int mode)
{
    (void)path; (void)flags; (void)mode;
    errno = ENOENT;
    return -1;
}
int _close(int fd) { (void)fd; return -1; }
int _lseek(int fd, int off, int whence) { (void)fd; (void)off; (void)whence; return 0; }
int _fstat(int fd, struct stat *st) { (void)fd; st->st_mode = S_IFCHR; return 0; }
int _isatty(int fd) { return fd <= 2; }
int _kill(int pid, int sig) { (void)pid; (void)sig; errno = EINVAL; return -1; }
int _getpid(void) { return 1; }

/* clock(): host time since the image started (semihosting SYS_CLOCK, in
 * centiseconds) as user time in CLOCKS_PER_SEC units; tests only print it. */
clock_t _times(struct tms *t)
{
    int cs = sh_call(SH_CLOCK, 0);
    clock_t c = cs < 0 ? (clock_t)-1 : (clock_t)cs * (clock_t)(CLOCKS_PER_SEC / 100);
    if (t) {
        t->tms_utime = c;
        t->tms_stime = t->tms_cutime = t->tms_cstime = 0;
    }
    return c;
}

void *_sbrk(ptrdiff_t incr)
{
    static unsigned char *brk = __heap_start;
    unsigned char *old = brk;
    if (incr > __heap_end - brk || incr < __heap_start - brk) {
        errno = ENOMEM;
        return (void *)-1;
    }
    brk += incr;
    return old;
}

void _exit(int code)
{
    sh_exit(code);
    for (;;) {}
}

/* embedded/probe.c - runs the workload (workload.h) on Hartley §11 Table 2
 * scenes under QEMU and prints, per problem size and noise level, the
 * status, figure of merit, arena query and high-water mark, the stack the
 * run really used (painted stack), and the emulated instruction count.
 *
 * Instruction count: QEMU runs with -icount shift=0 (one instruction per
 * ns of virtual time) and SysTick counts the 25 MHz mps2 system clock, so
 * one SysTick tick is 40 instructions; wraps of the 24-bit counter are
 * counted in the SysTick interrupt.  The count includes the probe's own
 * bookkeeping (a few hundred instructions).
 *
 * Output lines: "probe N M SIGMA status=S quality=Q ws=W high=H stack=B insn=I".
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mvg/synth.h"
#include "workload.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSN_PER_TICK 40u  /* 1 ns per insn (-icount shift=0), 25 MHz clock */
#define PAINT_BYTES (256u * 1024u)
#define PAINT_WORD 0xC5A3C5A3u

static volatile uint32_t systick_wraps;
void mvg_emb_systick(void);
void mvg_emb_systick(void) { systick_wraps++; }

static uint64_t ticks(void)
{
    uint32_t w, v;
    do { w = systick_wraps; v = SYST_CVR; } while (w != systick_wraps);
    /* counts down from 0xFFFFFF after the first reload (reads 0 before) */
    return (uint64_t)w * 0x1000000u + ((0x1000000u - v) & 0xFFFFFFu);
}

static void systick_start(void)
{
    SYST_CSR = 0;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    systick_wraps = 0;
    SYST_CSR = 7u; /* enable, interrupt, processor clock */
}

static uint32_t *paint_lo;
/* Paint PAINT_BYTES below the caller's stack pointer (leaving 256 bytes). */
static __attribute__((noinline)) void paint_stack(void)
{
    uint32_t sp, *p;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    paint_lo = (uint32_t *)(sp - 256u - PAINT_BYTES);
    for (p = paint_lo; p < (uint32_t *)(sp - 256u); p++) *p = PAINT_WORD;
}

static size_t stack_used(uint32_t sp_at_call)
{
    uint32_t *p = paint_lo;
    while (*p == PAINT_WORD) p++;
    return (size_t)(sp_at_call - (uint32_t)p);
}

static int run(int n, int m, double sigma, unsigned seed)
{
    mvg_synth_options o;
    mvg_synth_scene s;
    mvg_rng rng;
    mvg_arena a;
    size_t ws, cap;
    unsigned char *buf;
    uint64_t t0, t1;
    uint32_t sp;
    double q = -1;
    mvg_status st;
    mvg_synth_options_table2(&o);
    o.n_views = n;
    o.n_points = m;
    o.sigma = (mvg_real)sigma;
    memset(&s, 0, sizeof s);
    s.R = malloc(sizeof(mvg_real) * 9 * (size_t)n);
    s.t = malloc(sizeof(mvg_real) * 3 * (size_t)n);
    s.X = malloc(sizeof(mvg_real) * 3 * (size_t)m);
    s.obs = malloc(sizeof(mvg_obs) * (size_t)n * (size_t)m);
    mvg_rng_seed(&rng, seed);
    if (!s.R || !s.t || !s.X || !s.obs || mvg_synth_generate(&o, &rng, &s) != MVG_OK) {
        printf("probe %d %d %g scene generation failed\n", n, m, sigma);
        return 1;
    }
    ws = emb_workload_workspace(n, m);
    cap = ws ? ws : (size_t)8 << 20;
    buf = malloc(cap);
    if (!buf || mvg_arena_init(&a, buf, cap) != MVG_OK) return 1;
    paint_stack();
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    systick_start();
    t0 = ticks();
    st = emb_workload_run(&s.tracks, &a, &q);
    t1 = ticks();
    printf("probe %d %d %g status=%s quality=%.3g ws=%lu high=%lu stack=%lu insn=%llu\n",
           n, m, sigma, mvg_status_name(st), q, (unsigned long)ws,
           (unsigned long)mvg_arena_high_water(&a), (unsigned long)stack_used(sp),
           (unsigned long long)((t1 - t0) * INSN_PER_TICK));
    free(buf);
    free(s.R); free(s.t); free(s.X); free(s.obs);
    return st != MVG_OK;
}

/* calibration: a loop of known length (4 instructions per iteration) */
static __attribute__((noinline)) void spin(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tnop\n\tnop\n\tbne 1b" : "+r"(n));
}

int main(void)
{
    static const double sigmas[] = {0, 0.5, 1, 2, 4};
    uint64_t t0, t1;
    unsigned i;
    int bad = 0;
    printf("workload: %s\nreal: %s\n", emb_workload_name,
           sizeof(mvg_real) == 4 ? "float" : "double");
    systick_start();
    t0 = ticks();
    spin(1000000u);
    t1 = ticks();
    printf("calibration: 4000000 instructions counted as %llu\n",
           (unsigned long long)((t1 - t0) * INSN_PER_TICK));
    for (i = 0; i < sizeof sigmas / sizeof sigmas[0]; i++)
        bad += run(15, 50, sigmas[i], 11u);
    bad += run(30, 200, 1.0, 12u);
    return bad ? 1 : 0;
}

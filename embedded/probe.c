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
 * Output lines: "probe N M SIGMA SEED status=S quality=Q kerr=E ws=W high=H
 * stack=B insn=I" (kerr: ||K/K33 - K_true||_F / ||K_true||_F, -1 when the
 * workload gives no K), and for the runs with stage marks
 * "stage N M SIGMA insn=I arena=A NAME" (A: the arena high-water mark
 * during that stage, bytes from the arena's start), and "query N M ws=W" (workspace query
 * only).  EMB_PROBE_MODE (below) picks the runs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "mvg/synth.h"
#include "workload.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSN_PER_TICK 40u  /* 1 ns per insn (-icount shift=0), 25 MHz clock */
#define PAINT_BYTES (256u * 1024u)
#define PAINT_WORD 0xC5A3C5A3u
#ifndef EMB_PROBE_SEEDS
#define EMB_PROBE_SEEDS 5
#endif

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

/* per-stage instruction counts (emb_stage overrides the workload's no-op) */
#define MAX_STAGES 16
static const char *stage_name[MAX_STAGES];
static uint64_t stage_t0[MAX_STAGES];
static size_t stage_peak[MAX_STAGES];
static int n_stages;
/* The arena of the run: at each stage mark the peak of the stage that
 * ended is recorded and the high-water mark restarted at the current use
 * (a measuring probe writing mvg_arena.high, which callers of the library
 * must not do); run() keeps the overall maximum. */
static mvg_arena *probe_arena;

void emb_stage(const char *name)
{
    if (probe_arena && n_stages > 0) {
        stage_peak[n_stages - 1] = mvg_arena_high_water(probe_arena);
        probe_arena->high = probe_arena->used;
    }
    if (n_stages < MAX_STAGES) {
        stage_name[n_stages] = name;
        stage_t0[n_stages++] = ticks();
    }
}

/* A Table 2 scene of n views x m points at sigma from seed into s (its
 * arrays malloc'ed; probe_scene_free releases them): 1, or 0 when memory
 * or the generation fails. */
static int probe_scene(int n, int m, double sigma, uint64_t seed, mvg_synth_scene *sc)
{
    mvg_synth_options o;
    mvg_rng rng;
    mvg_synth_options_table2(&o);
    o.n_views = n;
    o.n_points = m;
    o.sigma = (mvg_real)sigma;
    memset(sc, 0, sizeof *sc);
    sc->R = malloc(sizeof(mvg_real) * 9 * (size_t)n);
    sc->t = malloc(sizeof(mvg_real) * 3 * (size_t)n);
    sc->X = malloc(sizeof(mvg_real) * 3 * (size_t)m);
    sc->obs = malloc(sizeof(mvg_obs) * (size_t)n * (size_t)m);
    mvg_rng_seed(&rng, seed);
    return sc->R && sc->t && sc->X && sc->obs && mvg_synth_generate(&o, &rng, sc) == MVG_OK;
}

static void probe_scene_free(mvg_synth_scene *sc)
{
    free(sc->R); free(sc->t); free(sc->X); free(sc->obs);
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

static void run(int n, int m, double sigma, unsigned seed, int show_stages)
{
    mvg_synth_scene s;
    mvg_arena a;
    size_t ws, cap;
    unsigned char *buf;
    uint64_t t0, t1;
    uint32_t sp;
    double q = -1, kerr = -1;
    mvg_real K[9];
    mvg_status st;
    int i;
    if (!probe_scene(n, m, sigma, seed, &s)) {
        printf("probe %d %d %g scene generation failed\n", n, m, sigma);
        probe_scene_free(&s);
        return;
    }
    ws = emb_workload_workspace(&s.tracks);
    cap = ws ? ws : (size_t)8 << 20;
    buf = malloc(cap);
    if (!buf || mvg_arena_init(&a, buf, cap) != MVG_OK) {
        printf("probe %d %d %g no memory for the arena\n", n, m, sigma);
        free(buf);
        probe_scene_free(&s);
        return;
    }
    paint_stack();
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    systick_start();
    n_stages = 0;
    probe_arena = &a;
    t0 = ticks();
    st = emb_workload_run(&s.tracks, &a, &q);
    t1 = ticks();
    probe_arena = NULL;
    {
        size_t hw = mvg_arena_high_water(&a);
        for (i = 0; i < n_stages; i++)
            if (stage_peak[i] > hw) hw = stage_peak[i];
        a.high = hw;        /* the run's peak over all stages */
    }
    if (st == MVG_OK && emb_workload_K(K) && K[8] != 0) {
        double num = 0, den = 0;
        for (i = 0; i < 9; i++) {
            double d = (double)K[i] / (double)K[8] - (double)s.K[i] / (double)s.K[8];
            num += d * d;
            den += ((double)s.K[i] / (double)s.K[8]) * ((double)s.K[i] / (double)s.K[8]);
        }
        kerr = sqrt(num / den);
    }
    printf("%s %d %d %g %u status=%s quality=%.3g kerr=%.3g ws=%lu high=%lu stack=%lu insn=%llu\n",
           emb_small_ram ? "probe-cg" : "probe", n, m, sigma, seed, mvg_status_name(st), q, kerr, (unsigned long)ws,
           (unsigned long)mvg_arena_high_water(&a), (unsigned long)stack_used(sp),
           (unsigned long long)((t1 - t0) * INSN_PER_TICK));
    for (i = 0; show_stages && i + 1 < n_stages; i++)
        printf("stage %d %d %g insn=%llu arena=%lu %s\n", n, m, sigma,
               (unsigned long long)((stage_t0[i + 1] - stage_t0[i]) * INSN_PER_TICK),
               (unsigned long)stage_peak[i], stage_name[i] ? stage_name[i] : "?");
    free(buf);
    probe_scene_free(&s);
}

/* The run in an arena one byte short of the query: it must refuse with
 * MVG_ENOMEM (at the entry, mvg__recon_arena_check; the native tests check
 * that nothing is written, tests/test_workspace.c).  Line "short[-cg] n m
 * ws=<query - 1> status=...". */
static void run_short(int n, int m)
{
    mvg_synth_scene s;
    mvg_arena a;
    size_t ws = 0;
    unsigned char *buf = NULL;
    mvg_status st = MVG_EINVAL;
    if (probe_scene(n, m, 0, 1u, &s)) ws = emb_workload_workspace(&s.tracks);
    if (ws > 1 && (buf = malloc(ws - 1)) != NULL && mvg_arena_init(&a, buf, ws - 1) == MVG_OK)
        st = emb_workload_run(&s.tracks, &a, NULL);
    printf("%s %d %d ws=%lu status=%s\n", emb_small_ram ? "short-cg" : "short", n, m,
           (unsigned long)(ws ? ws - 1 : 0), mvg_status_name(st));
    free(buf);
    probe_scene_free(&s);
}

/* calibration: a loop of known length (4 instructions per iteration) */
static __attribute__((noinline)) void spin(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tnop\n\tnop\n\tbne 1b" : "+r"(n));
}

/* workspace query only (no run): for problems too long to emulate in CI */
static void query(int n, int m)
{
    mvg_synth_scene s;
    if (probe_scene(n, m, 0, 1u, &s))
        printf("%s %d %d ws=%lu\n", emb_small_ram ? "query-cg" : "query", n, m,
               (unsigned long)emb_workload_workspace(&s.tracks));
    probe_scene_free(&s);
}

/* EMB_PROBE_MODE 0 (make footprint, CI): one 15 x 50 run at 1 px with the
 * stage breakdown, the 30 x 200 workspace query, then the same with the
 * small-RAM options (lines probe-cg, query-cg).  1 (make bench): noise
 * sweep over EMB_PROBE_SEEDS scenes per sigma and a 30 x 200 run.  2: one
 * 15 x 50 run only (for fpcount). */
#ifndef EMB_PROBE_MODE
#define EMB_PROBE_MODE 0
#endif

int main(void)
{
    uint64_t t0, t1;
    printf("workload: %s\nreal: %s\n", emb_workload_name,
           sizeof(mvg_real) == 4 ? "float" : "double");
    systick_start();
#if EMB_PROBE_MODE == 2
    (void)t0; (void)t1; (void)spin; (void)query; (void)run_short;
    run(15, 50, 1.0, 1u, 1);
#else
    t0 = ticks();
    spin(1000000u);
    t1 = ticks();
    printf("calibration: 4000000 instructions counted as %llu\n",
           (unsigned long long)((t1 - t0) * INSN_PER_TICK));
#if EMB_PROBE_MODE == 1
    {
        static const double sigmas[] = {0, 0.5, 1, 2, 4};
        unsigned i, seed;
        for (i = 0; i < sizeof sigmas / sizeof sigmas[0]; i++)
            for (seed = 1; seed <= EMB_PROBE_SEEDS; seed++)
                run(15, 50, sigmas[i], seed, sigmas[i] == 1.0 && seed == 1);
        run(30, 200, 1.0, 1u, 1);
    }
#else
    run(15, 50, 1.0, 1u, 1);
#endif
    query(15, 50);
    query(30, 200);
    /* the small-RAM options, an arena of exactly the query */
    emb_small_ram = 1;
    run(15, 50, 1.0, 1u, 0);
    run_short(15, 50);
    query(15, 50);
    query(30, 200);
    emb_small_ram = 0;
#endif
    /* a failed reconstruction is a measurement, not a probe failure */
    return 0;
}

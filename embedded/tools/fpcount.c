/* embedded/tools/fpcount.c - floating-point operation counts of an
 * emulated run, per stage, from QEMU's "-d in_asm,exec,nochain" log.
 *
 *   qemu-system-arm ... -d in_asm,exec,nochain -D /dev/stderr 2>&1 >/dev/null |
 *       fpcount MARKER_PC
 *
 * in_asm gives each translation block's instructions once; every exec line
 * is one execution of a block (nochain: no block chaining, so none is
 * missed).  Executed VFP arithmetic is classified: add (vadd, vsub), mul
 * (vmul, vnmul), div, sqrt, fused/chained multiply-add (vmla, vmls, vnmla,
 * vnmls, vfma, vfms, vfnma, vfnms: 2 flops each).  A block starting at
 * MARKER_PC (hex; the probe's emb_stage function) starts a new segment;
 * one line per segment: "segment K insn I flops F add A mul M div D sqrt S
 * fma X".  Host tool for the benchmark, not library code.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HBITS 20
#define HSIZE (1u << HBITS)
#define MAXSEG 64

typedef struct tb {
    unsigned long pc;
    unsigned insn, add, mul, div, sqrt, fma;
    int used;
} tb;

static tb *tab;
typedef struct seg { unsigned long long insn, add, mul, div, sqrt, fma; } seg;
static seg segs[MAXSEG];

static tb *slot(unsigned long pc)
{
    unsigned h = (unsigned)((pc * 2654435761u) >> 4) & (HSIZE - 1);
    while (tab[h].used && tab[h].pc != pc) h = (h + 1) & (HSIZE - 1);
    return &tab[h];
}

static void classify(const char *mn, tb *t)
{
    t->insn++;
    if (mn[0] != 'v' || !strstr(mn, ".f")) return;
    if (!strncmp(mn, "vadd", 4) || !strncmp(mn, "vsub", 4)) t->add++;
    else if (!strncmp(mn, "vmul", 4) || !strncmp(mn, "vnmul", 5)) t->mul++;
    else if (!strncmp(mn, "vdiv", 4)) t->div++;
    else if (!strncmp(mn, "vsqrt", 5)) t->sqrt++;
    else if (!strncmp(mn, "vmla", 4) || !strncmp(mn, "vmls", 4) || !strncmp(mn, "vnmla", 5) ||
             !strncmp(mn, "vnmls", 5) || !strncmp(mn, "vfma", 4) || !strncmp(mn, "vfms", 4) ||
             !strncmp(mn, "vfnma", 5) || !strncmp(mn, "vfnms", 5)) t->fma++;
}

int main(int argc, char **argv)
{
    char line[512];
    unsigned long marker;
    tb cur;
    int in_block = 0, k = 0, i;
    if (argc != 2) { fprintf(stderr, "usage: fpcount MARKER_PC < qemu.log\n"); return 1; }
    marker = strtoul(argv[1], NULL, 16) & ~1ul;
    tab = calloc(HSIZE, sizeof *tab);
    if (!tab) return 1;
    memset(&cur, 0, sizeof cur);
    while (fgets(line, sizeof line, stdin)) {
        if (!strncmp(line, "IN:", 3)) { in_block = 1; memset(&cur, 0, sizeof cur); cur.pc = ~0ul; continue; }
        if (in_block && !strncmp(line, "0x", 2)) {
            /* "0x00001a64:  ee27 5b07  vmul.f64 d5, d7, d7" */
            char *p = strchr(line, ':'), mn[32];
            unsigned long pc = strtoul(line, NULL, 16);
            if (cur.pc == ~0ul) cur.pc = pc;
            if (!p) continue;
            p++;
            while (*p == ' ') p++;
            /* skip the hex halfwords */
            while (1) {
                char *q = p;
                int hex = 0;
                while ((*q >= '0' && *q <= '9') || (*q >= 'a' && *q <= 'f')) { q++; hex++; }
                if (hex == 4 && *q == ' ') { p = q; while (*p == ' ') p++; }
                else break;
            }
            if (sscanf(p, "%31s", mn) == 1) classify(mn, &cur);
            continue;
        }
        if (in_block && (line[0] == '\n' || line[0] == '-')) {
            if (cur.pc != ~0ul) { tb *t = slot(cur.pc); *t = cur; t->used = 1; }
            in_block = 0;
            continue;
        }
        if (!strncmp(line, "Trace ", 6)) {
            char *b = strchr(line, '[');
            unsigned long pc;
            tb *t;
            if (!b || !(b = strchr(b, '/'))) continue;
            pc = strtoul(b + 1, NULL, 16);
            if (pc == marker && k < MAXSEG - 1) k++;
            t = slot(pc);
            if (!t->used) continue;
            segs[k].insn += t->insn; segs[k].add += t->add; segs[k].mul += t->mul;
            segs[k].div += t->div; segs[k].sqrt += t->sqrt; segs[k].fma += t->fma;
        }
    }
    for (i = 0; i <= k; i++) {
        seg *s = &segs[i];
        printf("segment %d insn %llu flops %llu add %llu mul %llu div %llu sqrt %llu fma %llu\n", i,
               s->insn, s->add + s->mul + s->div + s->sqrt + 2 * s->fma, s->add, s->mul, s->div,
               s->sqrt, s->fma);
    }
    return 0;
}

/* embedded/tools/stackdepth.c - worst-case stack depth from GCC's
 * -fcallgraph-info=su output (.ci files, VCG syntax).
 *
 *   stackdepth ROOT file.ci...     deepest call chain from ROOT
 *   stackdepth -a file.ci...       deepest chain from every defined function
 *   stackdepth -t TAKEN ROOT|-a file.ci...
 *                                  indirect calls bounded by the functions
 *                                  named in the file TAKEN (one a line)
 *
 * Prints "depth BYTES ROOT" and the chain (frame bytes per function).
 * Calls to functions without frame information (libc, libgcc) count 0 and
 * are listed; recursion makes the depth unbounded (reported, exit 2).
 * Indirect calls (function pointers: the LM/BA residual callbacks) are
 * bounded by the deepest file-local (static) function that has no direct
 * caller: such a function is only reachable through its address (else it
 * would be unused), so it is a candidate target of every indirect call.
 * With -t, by the deepest of the functions whose address the program
 * takes instead (embedded/footprint.sh lists them: the functions of the
 * linked program referenced by a data relocation - a pointer in a table
 * or a literal pool - rather than a call): every possible target, static
 * or not, and no function that is only ever called by name.
 * Host tool, not library code.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXN 8192
#define MAXE 65536

typedef struct node {
    char name[160];     /* title: "file:func" (static) or "func" */
    long bytes;         /* frame, -1 unknown (no definition seen) */
    int dynamic;        /* frame has dynamic (unbounded) parts */
    int state;          /* 0 new, 1 on stack, 2 done */
    long depth;         /* worst-case depth including own frame */
    int next;           /* callee on the worst chain, -1 none */
} node;

static node nodes[MAXN];
static int nn;
static int esrc[MAXE], edst[MAXE], ne;
static int cycle_found;
static int cycle_at = -1, cycle_from = -1;  /* the first back edge seen */
static int cur = -1;                         /* the node being expanded */
static int indirect = -1; /* the "__indirect_call" node */
static char taken[MAXN][128]; /* -t: the address-taken functions */
static int ntaken = -1;       /* -1: no -t, the static heuristic */

static int is_taken(const char *name)
{
    const char *p = strrchr(name, ':');
    int k;
    p = p ? p + 1 : name;
    for (k = 0; k < ntaken; k++)
        if (strcmp(taken[k], p) == 0) return 1;
    return 0;
}

static void read_taken(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[256];
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    ntaken = 0;
    while (fgets(line, sizeof line, f) && ntaken < MAXN) {
        line[strcspn(line, " \t\r\n")] = 0;
        if (!line[0]) continue;
        if (strlen(line) >= sizeof taken[0]) continue;   /* no such names */
        memcpy(taken[ntaken], line, strlen(line) + 1);
        ntaken++;
    }
    fclose(f);
}

static int find(const char *name, int create)
{
    int i;
    for (i = 0; i < nn; i++)
        if (strcmp(nodes[i].name, name) == 0) return i;
    if (!create || nn == MAXN) return -1;
    strncpy(nodes[nn].name, name, sizeof nodes[nn].name - 1);
    nodes[nn].bytes = -1;
    nodes[nn].next = -1;
    return nn++;
}

/* copy the quoted value after key into out; returns pointer after it */
static const char *quoted(const char *s, const char *key, char *out, size_t len)
{
    const char *p = strstr(s, key), *q;
    size_t n;
    out[0] = 0;
    if (!p) return NULL;
    p = strchr(p + strlen(key), '"');
    if (!p) return NULL;
    q = strchr(++p, '"');
    if (!q) return NULL;
    n = (size_t)(q - p) < len - 1 ? (size_t)(q - p) : len - 1;
    memcpy(out, p, n);
    out[n] = 0;
    return q + 1;
}

static void read_ci(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[4096], a[1024], b[1024];
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "node:", 5) == 0) {
            int i;
            const char *bytes;
            quoted(line, "title:", a, sizeof a);
            quoted(line, "label:", b, sizeof b);
            i = find(a, 1);
            bytes = strstr(b, " bytes (");
            if (i >= 0 && bytes) {
                const char *p = bytes;
                while (p > b && p[-1] >= '0' && p[-1] <= '9') p--;
                nodes[i].bytes = atol(p);
                nodes[i].dynamic = strstr(bytes, "dynamic") != NULL &&
                                   strstr(bytes, "bounded") == NULL;
            }
        } else if (strncmp(line, "edge:", 5) == 0 && ne < MAXE) {
            const char *p = quoted(line, "sourcename:", a, sizeof a);
            if (p) quoted(p, "targetname:", b, sizeof b);
            esrc[ne] = find(a, 1);
            edst[ne] = find(b, 1);
            if (esrc[ne] >= 0 && edst[ne] >= 0) ne++;
        }
    }
    fclose(f);
}

/* A plain-name node without a definition may be defined under that name
 * in another file; static ones are "file:func" and never clash. */
static long depth(int i)
{
    int e;
    long best = 0;
    if (nodes[i].state == 2) return nodes[i].depth;
    if (nodes[i].state == 1) {
        if (!cycle_found) { cycle_at = i; cycle_from = cur; }
        cycle_found = 1;
        return 0;
    }
    nodes[i].state = 1;
    if (i == indirect) {
        int j;
        for (j = 0; j < nn; j++) {
            int called = 0;
            if (nodes[j].bytes < 0) continue;
            if (ntaken >= 0) {
                called = !is_taken(nodes[j].name);
            } else {
                if (!strchr(nodes[j].name, ':')) continue;
                for (e = 0; e < ne && !called; e++) called = edst[e] == j;
            }
            if (!called) {
                long d;
                cur = i;
                d = depth(j);
                if (d > best || nodes[i].next < 0) { best = d; nodes[i].next = j; }
            }
        }
    }
    for (e = 0; e < ne; e++)
        if (esrc[e] == i) {
            long d;
            cur = i;
            d = depth(edst[e]);
            if (d > best || nodes[i].next < 0) { best = d; nodes[i].next = edst[e]; }
        }
    nodes[i].state = 2;
    nodes[i].depth = (nodes[i].bytes > 0 ? nodes[i].bytes : 0) + best;
    return nodes[i].depth;
}

static void report(int root)
{
    int i, k;
    printf("depth %ld %s\n", nodes[root].depth, nodes[root].name);
    for (i = root, k = 0; i >= 0 && k < 100; i = nodes[i].next, k++)
        printf("  %6ld  %s%s\n", nodes[i].bytes < 0 ? 0 : nodes[i].bytes, nodes[i].name,
               i == indirect ? "  (function pointer call)" :
               nodes[i].bytes < 0 ? "  (no stack info: libc/libm/libgcc)" : "");
}

int main(int argc, char **argv)
{
    int i, all = 0, root = -1, first = 2;
    if (argc >= 3 && strcmp(argv[1], "-t") == 0) {
        read_taken(argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc < 3) {
        fprintf(stderr, "usage: stackdepth [-t TAKEN] ROOT|-a file.ci...\n");
        return 1;
    }
    all = strcmp(argv[1], "-a") == 0;
    for (i = first; i < argc; i++) read_ci(argv[i]);
    indirect = find("__indirect_call", 0);
    if (all) {
        long best = -1;
        for (i = 0; i < nn; i++)
            if (nodes[i].bytes >= 0 && depth(i) > best) { best = nodes[i].depth; root = i; }
    } else {
        root = find(argv[1], 0);
        if (root < 0) { fprintf(stderr, "stackdepth: %s not in the call graph\n", argv[1]); return 1; }
        depth(root);
    }
    if (root < 0) return 1;
    report(root);
    for (i = 0; i < nn; i++) {
        if (i == indirect && nodes[i].state == 2)
            printf(ntaken >= 0 ? "indirect calls reached: bounded by the deepest function whose address the program takes\n"
                               : "indirect calls reached: bounded by the deepest static function with no direct caller\n");
        if (nodes[i].state == 2 && nodes[i].dynamic)
            printf("dynamic (unbounded) frame: %s\n", nodes[i].name);
    }
    printf("external (no stack info, counted 0):");
    for (i = 0; i < nn; i++)
        if (nodes[i].state == 2 && nodes[i].bytes < 0 && i != indirect) printf(" %s", nodes[i].name);
    printf("\n");
    if (cycle_found) {
        printf("recursion found: depth unbounded (first back edge: %s -> %s)\n",
               cycle_from >= 0 ? nodes[cycle_from].name : "?", nodes[cycle_at].name);
        return 2;
    }
    return 0;
}

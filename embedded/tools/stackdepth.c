/* embedded/tools/stackdepth.c - worst-case stack depth from GCC's
 * -fcallgraph-info=su output (.ci files, VCG syntax).
 *
 *   stackdepth ROOT file.ci...     deepest call chain from ROOT
 *   stackdepth -a file.ci...       deepest chain from every defined function
 *   stackdepth -t TAKEN ROOT|-a file.ci...
 *                                  indirect calls bounded by the functions
 *                                  named in the file TAKEN (one a line)
 *   stackdepth -t TAKEN -d DUMPS [-e DATA] ROOT|-a file.ci...
 *                                  and each indirect call by those of them
 *                                  that take as many arguments as it passes
 *                                  and whose value can reach it: DUMPS names
 *                                  (one a line) GCC's
 *                                  -fdump-tree-optimized-lineno files of the
 *                                  same compilation, DATA those of TAKEN
 *                                  referenced from a data section (see below)
 *   ... -s SYMS ROOT file.ci...    and identical code folded: SYMS holds the
 *                                  linked program's function symbols as
 *                                  "ADDRESS SYMBOL" lines (nm's); a node
 *                                  without a frame whose symbol shares an
 *                                  address with a function of the graph is
 *                                  taken as that function (read_folded)
 *
 * Link-time optimisation (issue 22, session 11): the .ci, .su and GIMPLE
 * files of an LTO link (-flto-partition=one: one ltrans unit, whose nodes
 * are "unit.o:SYMBOL") are read as those of separate objects are.  ROOT
 * may then be a static function's name: the one node "file:ROOT" or
 * "file:ROOT.<clone suffix>" (e.g. "run.constprop.0").  Symbols that the
 * dumps print under another name (LTO's "f.lto_priv.N" for statics of two
 * files sharing a name, clones "f.constprop.0") are matched to the dumps
 * through the ";; Function NAME (SYMBOL, ...)" headers; a printed name
 * that two taken symbols share stands for both (taken_mask).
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
 *
 * With -d, each indirect call site (the .ci edge's label, file:line:col)
 * is bounded by the address-taken functions whose parameter count equals
 * the number of arguments the call passes there.  Both counts are read
 * from the compiler's own GIMPLE dumps: the call statement at that
 * location ("[file:line:col] lhs = callee (args);", the callee not a
 * function of the dumps) and each function's definition line after its
 * ";; Function NAME" header.  Why this is a bound: a call through a
 * pointer whose type is not compatible with the called function's type
 * is undefined (C99 6.3.2.3p8, 6.5.2.2p9), and two prototyped function
 * types are compatible only with the same number of parameters
 * (6.7.5.3p15); the library and the programs are built with
 * -Wstrict-prototypes -Werror, so every function type has a prototype.
 * Where the call is not found in the dumps, or a taken function has no
 * definition line there, or is variadic, the site keeps every taken
 * function (never fewer targets than the program can call).  Of those,
 * only the functions whose value can reach the callee are kept (the flow
 * of function values, "the values of function pointers" below).
 * Checked on the pipeline program (issue 22, session 10): the bound with
 * -d is 5,592 bytes on M7 against 6,872 with -t alone, and the painted
 * stack of the small-RAM 15 x 50 run on QEMU is 5,220 (it omits main's
 * and the probe's frames and includes libc's); without the flow the
 * adapters of src/geom/refine.c (refine_eval, refine_progress, each
 * calling a pointer of its own type) made cycles, which the flow shows
 * do not exist: no function's value reaches mvg_refine_options.progress,
 * and refine_adapter.eval only ever holds tri_eval.
 * Host tool, not library code.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>

#define MAXN 8192
#define MAXE 65536

typedef struct node {
    char name[160];     /* title: "file:func" (static) or "func" */
    long bytes;         /* frame, -1 unknown (no definition seen) */
    int dynamic;        /* frame has dynamic (unbounded) parts */
    int state;          /* 0 new, 1 on stack, 2 done */
    long depth;         /* worst-case depth including own frame */
    int next;           /* callee on the worst chain, -1 none */
    int site;           /* -d: the indirect call site this node is, -1 */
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
static char dtaken[MAXN][128]; /* -e: the taken functions referenced from data */
static int ndtaken;
static char elabel[MAXE][64]; /* edge labels (an indirect call's site) */
static int esite[MAXE];       /* -d: the edge's site node, -1 none    */

/* -d: the indirect call sites and the functions' parameter counts */
#define MAXS 1024
typedef struct site {
    char loc[64];       /* file:line:col                                  */
    int nargs;          /* arguments passed; -1 not found (every target)  */
    int mixed;          /* different counts at one location: every target */
    uint64_t flow;      /* the taken functions the callee's value can be
                           (bit k: taken[k]; FLOW_ALL: not resolved)      */
} site;
#define FLOW_ALL (~(uint64_t)0)
static site sites[MAXS];
static int nsites;
typedef struct fnar {
    char name[128];
    int nparams;        /* -1 variadic: any count                         */
} fnar;
static fnar fns[MAXN];
static int nfns;
static int have_dumps;
/* -d: the functions whose symbol (the call graph's and the relocations'
 * name) differs from the name the dumps print for them: ";; Function NAME
 * (SYMBOL, ...)".  Link-time optimisation renames the static functions of
 * two files that share a name ("rot_rows.lto_priv.0", "...lto_priv.1":
 * both printed "rot_rows"), and clones are "f.constprop.0" printed
 * "f.constprop". */
typedef struct alias {
    char sym[128], name[128];
} alias;
static alias aliases[MAXN];
static int naliases;

/* the dumps' name of symbol sym (sym itself when it has no other) */
static const char *dump_name(const char *sym)
{
    int k;
    for (k = 0; k < naliases; k++)
        if (strcmp(aliases[k].sym, sym) == 0) return aliases[k].name;
    return sym;
}

static void read_alias(const char *line)
{
    /* ";; Function NAME (SYMBOL, funcdef_no=..." */
    const char *n = line + 12, *p = strchr(n, ' '), *q, *e;
    size_t nl, sl;
    if (!p || p[1] != '(') return;
    nl = (size_t)(p - n);
    q = p + 2;
    e = q + strcspn(q, ",)");
    sl = (size_t)(e - q);
    if (nl == 0 || sl == 0 || nl >= sizeof aliases[0].name || sl >= sizeof aliases[0].sym) return;
    if (nl == sl && strncmp(n, q, nl) == 0) return;
    if (naliases == MAXN) { fprintf(stderr, "stackdepth: too many renamed functions\n"); exit(1); }
    memcpy(aliases[naliases].sym, q, sl);
    aliases[naliases].sym[sl] = 0;
    memcpy(aliases[naliases].name, n, nl);
    aliases[naliases].name[nl] = 0;
    naliases++;
}

static int is_taken(const char *name)
{
    const char *p = strrchr(name, ':');
    int k;
    p = p ? p + 1 : name;
    for (k = 0; k < ntaken; k++)
        if (strcmp(taken[k], p) == 0) return 1;
    return 0;
}

static int is_data_taken(const char *name)
{
    int k;
    for (k = 0; k < ndtaken; k++)
        if (strcmp(dtaken[k], name) == 0) return 1;
    return 0;
}

static void read_list(const char *path, char (*list)[128], int *n)
{
    FILE *f = fopen(path, "r");
    char line[256];
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    *n = 0;
    while (fgets(line, sizeof line, f) && *n < MAXN) {
        line[strcspn(line, " \t\r\n")] = 0;
        if (!line[0] || strlen(line) >= sizeof list[0]) continue;
        memcpy(list[*n], line, strlen(line) + 1);
        (*n)++;
    }
    fclose(f);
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
    nodes[nn].site = -1;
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
            if (p) p = quoted(p, "targetname:", b, sizeof b);
            esrc[ne] = find(a, 1);
            edst[ne] = find(b, 1);
            elabel[ne][0] = 0;
            if (p) quoted(p, "label:", elabel[ne], sizeof elabel[ne]);
            esite[ne] = -1;
            if (esrc[ne] >= 0 && edst[ne] >= 0) ne++;
        }
    }
    fclose(f);
}

/* The top-level comma-separated items of s[0..len) (brackets, parentheses
 * and angle brackets nest); 0 for an empty or "void" list, -1 when "..."
 * is one of them. */
static int count_items(const char *s, size_t len, int is_decl)
{
    int depth = 0, n = 0, any = 0, dots = 0;
    size_t i, start = 0;
    for (i = 0; i <= len; i++) {
        char ch = i < len ? s[i] : ',';
        if (ch == '(' || ch == '[' || ch == '<') depth++;
        else if (ch == ')' || ch == ']' || ch == '>') depth--;
        else if (ch == ',' && depth == 0) {
            size_t a = start, b = i;
            while (a < b && (s[a] == ' ' || s[a] == '\t')) a++;
            while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) b--;
            if (b > a) {
                n++;
                any = 1;
                if (b - a == 3 && strncmp(s + a, "...", 3) == 0) dots = 1;
                if (is_decl && n == 1 && b - a == 4 && strncmp(s + a, "void", 4) == 0 && i == len)
                    n = 0;
            }
            start = i + 1;
        }
    }
    (void)any;
    return dots ? -1 : n;
}

static int fn_index(const char *name)
{
    int k;
    for (k = 0; k < nfns; k++)
        if (strcmp(fns[k].name, name) == 0) return k;
    return -1;
}

/* Pass 1 over a dump: every function's parameter count, from the
 * definition line after its ";; Function NAME (" header:
 * "TYPE NAME (PARAMS)".  A name defined twice (static functions of two
 * files) with two counts is taken as variadic (any count). */
static void read_dump_fns(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[8192], want[160] = "";
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, ";; Function ", 12) == 0) {
            size_t n = strcspn(line + 12, " (\n");
            read_alias(line);
            if (n >= sizeof want - 4) n = sizeof want - 4;
            want[0] = ' ';
            memcpy(want + 1, line + 12, n);
            memcpy(want + 1 + n, " (", 3);
            continue;
        }
        if (want[0] && line[0] != ' ' && line[0] != ';' && line[0] != '\n') {
            char *p = strstr(line, want), *q;
            size_t len = strlen(line);
            while (len && (line[len - 1] == '\n' || line[len - 1] == ' ')) line[--len] = 0;
            if (p && len && line[len - 1] == ')') {
                int k, c;
                char name[128];
                size_t nl = strlen(want) - 3;
                q = p + strlen(want);
                c = count_items(q, (size_t)(line + len - 1 - q), 1);
                if (nl >= sizeof name) nl = sizeof name - 1;
                memcpy(name, want + 1, nl);
                name[nl] = 0;
                k = fn_index(name);
                if (k < 0 && nfns < MAXN) {
                    k = nfns++;
                    memcpy(fns[k].name, name, nl + 1);
                    fns[k].nparams = c;
                } else if (k >= 0 && fns[k].nparams != c) {
                    fns[k].nparams = -1;
                }
                want[0] = 0;
            }
        }
    }
    fclose(f);
}

/* ---- the values of function pointers (-d), from the dumps' statements.
 * A taken function can be the value an indirect call calls only if its
 * value flows there; the statements through which one flows in GIMPLE
 * are resolved backwards from the callee, demand-driven:
 *   an SSA name: its definition - a copy, a cast, a PHI's arguments, a
 *     call's return value (every "return" of a function of the dumps),
 *     a field load (below); a parameter "x_N(D)": the argument at that
 *     position of every direct call of the function (every value when
 *     the function's address is taken: it may be called by pointer);
 *   a field load "....f" / "...->f": every value stored by "....f = v"
 *     or "...->f = v" anywhere (fields by name, whatever the struct: a
 *     struct copy moves each field under its own name), and every
 *     function that escapes (below);
 *   a function name or its address: itself; a constant: nothing;
 *   anything else (a non-SSA variable, an expression): every function.
 * A function escapes - may be any field's value - when its value is
 * stored other than into a named field (through a pointer, into an array
 * element or a variable in memory), passed to a function outside the
 * dumps or through a pointer, or referenced from a data section (static
 * initializers, embedded/footprint.sh's list, -e).  Cycles (a value
 * flowing around a loop of copies) add nothing beyond their entries.
 * Where a site's callee is not found the site keeps every function. */
static char **dl;           /* the dumps' statements, locations removed */
static int *dfn;            /* the function of each line, -1 none        */
static int ndl, cap_dl;
typedef struct dfunc {
    char name[128];
    int first, last;        /* its lines [first, last)                    */
    char params[16][64];    /* the parameters' names                      */
    int ptr[16];            /* ... whether of a function pointer type     */
    char ptype[16][128];    /* ... their declarations                     */
    int npar;
} dfunc;
static dfunc *dfs;
static int ndf, cap_df;
static uint64_t escaped;       /* functions stored other than in a named field */
static uint64_t stored;        /* every function stored anywhere in memory     */
static int flow_ready;

/* the taken functions that name (as the dumps print it) can be: the
 * symbol itself, or each symbol printed so (two renamed statics print one
 * name: both) */
static uint64_t taken_mask(const char *name)
{
    uint64_t m = 0;
    int k;
    for (k = 0; k < ntaken && k < 64; k++)
        if (strcmp(taken[k], name) == 0 || strcmp(dump_name(taken[k]), name) == 0) m |= (uint64_t)1 << k;
    return m;
}

static int taken_index(const char *name)
{
    return taken_mask(name) ? 0 : -1;
}

/* the taken function that is symbol sym, -1 none */
static int taken_sym(const char *sym)
{
    int k;
    for (k = 0; k < ntaken && k < 64; k++)
        if (strcmp(taken[k], sym) == 0) return k;
    return -1;
}

static int dfunc_index(const char *name)
{
    int k;
    for (k = 0; k < ndf; k++)
        if (strcmp(dfs[k].name, name) == 0) return k;
    return -1;
}

/* the line with every "[file:line:col] " removed and the trailing notes
 * (" [tail call]") and newline cut */
static char *clean_line(const char *in)
{
    size_t n = strlen(in), i, j = 0;
    char *out = malloc(n + 1);
    if (!out) exit(1);
    for (i = 0; i < n;) {
        if (in[i] == '[') {
            size_t k = i + 1;
            int colons = 0;
            while (k < n && in[k] != ']' && in[k] != ' ') colons += in[k++] == ':';
            if (k < n && in[k] == ']' && colons >= 2 && k + 1 < n && in[k + 1] == ' ') {
                i = k + 2;
                continue;
            }
        }
        out[j++] = in[i++];
    }
    out[j] = 0;
    while (j && (out[j - 1] == '\n' || out[j - 1] == ' ')) out[--j] = 0;
    while (j && out[j - 1] == ']') {
        char *o = strrchr(out, '[');
        if (!o || o == out || o[-1] != ' ') break;
        j = (size_t)(o - out - 1);
        out[j] = 0;
    }
    return out;
}

/* whether s[0..n) contains t */
static int strstr_n(const char *s, size_t n, const char *t)
{
    size_t k, tn = strlen(t);
    for (k = 0; k + tn <= n; k++)
        if (memcmp(s + k, t, tn) == 0) return 1;
    return 0;
}

static void load_dump(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[8192];
    int cur = -1, want = 0, phase = 0;   /* 0 the header, 1 the declarations, 2 the body */
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    while (fgets(line, sizeof line, f)) {
        if (strcmp(line, "{\n") == 0 && phase == 0) phase = 1;
        else if (line[0] == '\n' && phase == 1) phase = 2;
        if (strncmp(line, ";; Function ", 12) == 0) {
            size_t n = strcspn(line + 12, " (\n");
            phase = 0;
            if (cur >= 0) dfs[cur].last = ndl;
            if (ndf == cap_df) {
                cap_df = cap_df ? 2 * cap_df : 1024;
                dfs = realloc(dfs, sizeof *dfs * (size_t)cap_df);
                if (!dfs) exit(1);
            }
            cur = ndf++;
            memset(&dfs[cur], 0, sizeof dfs[cur]);
            if (n >= sizeof dfs[cur].name) n = sizeof dfs[cur].name - 1;
            memcpy(dfs[cur].name, line + 12, n);
            dfs[cur].first = ndl + 1;
            want = 1;
        }
        if (ndl == cap_dl) {
            cap_dl = cap_dl ? 2 * cap_dl : 65536;
            dl = realloc(dl, sizeof *dl * (size_t)cap_dl);
            dfn = realloc(dfn, sizeof *dfn * (size_t)cap_dl);
            if (!dl || !dfn) exit(1);
        }
        dl[ndl] = clean_line(line);
        dfn[ndl] = phase == 2 ? cur : -1;    /* statements only */
        if (want && cur >= 0 && line[0] != ' ' && line[0] != ';' && line[0] != '\n') {
            /* the definition line: "TYPE NAME (PARAMS)"; the names are the
             * last identifier of each parameter */
            char key[160], *p;
            snprintf(key, sizeof key, " %s (", dfs[cur].name);
            p = strstr(dl[ndl], key);
            if (p) {
                const char *q = p + strlen(key), *e = dl[ndl] + strlen(dl[ndl]);
                int depth = 0;
                const char *start = q;
                want = 0;
                if (e > q && e[-1] == ')') e--;
                for (; q <= e; q++) {
                    if (q < e && (*q == '(' || *q == '[')) depth++;
                    else if (q < e && (*q == ')' || *q == ']')) depth--;
                    else if (q == e || (*q == ',' && depth == 0)) {
                        const char *b = q;
                        while (b > start && b[-1] == ' ') b--;
                        {
                            const char *a = b;
                            while (a > start && (a[-1] == '_' || (a[-1] >= '0' && a[-1] <= '9') ||
                                                 (a[-1] >= 'a' && a[-1] <= 'z') ||
                                                 (a[-1] >= 'A' && a[-1] <= 'Z')))
                                a--;
                            if (b > a && dfs[cur].npar < 16 && (size_t)(b - a) < 64) {
                                memcpy(dfs[cur].params[dfs[cur].npar], a, (size_t)(b - a));
                                dfs[cur].params[dfs[cur].npar][b - a] = 0;
                                dfs[cur].ptr[dfs[cur].npar] = strstr_n(start, (size_t)(a - start), "(*");
                                {
                                    size_t tl = (size_t)(a - start);
                                    if (tl >= sizeof dfs[cur].ptype[0]) tl = sizeof dfs[cur].ptype[0] - 1;
                                    memcpy(dfs[cur].ptype[dfs[cur].npar], start, tl);
                                    dfs[cur].ptype[dfs[cur].npar][tl] = 0;
                                }
                                dfs[cur].npar++;
                            }
                        }
                        start = q + 1;
                    }
                }
            }
        }
        ndl++;
    }
    if (cur >= 0) dfs[cur].last = ndl;
    fclose(f);
}

/* guard against resolving around a cycle */
#define MAXG 512
static char guard[MAXG][200];
static int nguard;
static int guard_enter(const char *kind, int fn, const char *name)
{
    char key[200];
    int k;
    snprintf(key, sizeof key, "%s/%d/%.150s", kind, fn, name);
    for (k = 0; k < nguard; k++)
        if (strcmp(guard[k], key) == 0) return 0;
    if (nguard == MAXG) return -1;
    memcpy(guard[nguard++], key, strlen(key) + 1);
    return 1;
}

static uint64_t flow_value(int fn, const char *tok, size_t n);
static uint64_t flow_field(const char *st, const char *field);
static void ref_struct(int fn, const char *r, size_t n, char *out, size_t cap);
static uint64_t flow_expr(int fn, const char *r, size_t rn);
static int mem_copy(const char *v, size_t vn);

static int is_ssa(const char *t, size_t n)
{
    size_t i = n;
    if (n >= 3 && strncmp(t + n - 3, "(D)", 3) == 0) i = n - 3;
    if (i == 0 || t[i - 1] < '0' || t[i - 1] > '9') return 0;
    while (i > 0 && t[i - 1] >= '0' && t[i - 1] <= '9') i--;
    if (i == 0 || t[i - 1] != '_') return 0;
    for (; i > 0; i--) {
        char ch = t[i - 1];
        if (!(ch == '_' || ch == '.' || ch == '$' || (ch >= '0' && ch <= '9') ||
              (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z')))
            return 0;
    }
    return 1;
}

/* the field a memory reference ends with ("a.f", "x_1->f",
 * "MEM[...].f"), else 0 */
static int ref_field(const char *t, size_t n, char *field, size_t cap)
{
    size_t i = n;
    while (i > 0 && (t[i - 1] == '_' || (t[i - 1] >= '0' && t[i - 1] <= '9') ||
                     (t[i - 1] >= 'a' && t[i - 1] <= 'z') || (t[i - 1] >= 'A' && t[i - 1] <= 'Z')))
        i--;
    if (i == n || i == 0) return 0;
    if (t[i] >= '0' && t[i] <= '9') return 0;               /* "o.4_4": an SSA name */
    if (!(t[i - 1] == '.' || (i >= 2 && t[i - 1] == '>' && t[i - 2] == '-'))) return 0;
    if (n - i >= cap) return 0;
    memcpy(field, t + i, n - i);
    field[n - i] = 0;
    return 1;
}

/* every return value of function fn (its "return x;" statements) */
static uint64_t flow_return(int fn)
{
    uint64_t m = 0;
    int l, g = guard_enter("ret", fn, "");
    if (g <= 0) return g < 0 ? FLOW_ALL : 0;
    for (l = dfs[fn].first; l < dfs[fn].last && m != FLOW_ALL; l++) {
        const char *p = dl[l];
        if (dfn[l] < 0) continue;
        while (*p == ' ') p++;
        if (strncmp(p, "return ", 7) == 0) {
            size_t n = strlen(p + 7);
            if (n && p[7 + n - 1] == ';') n--;
            m |= flow_value(fn, p + 7, n);
        }
    }
    nguard--;
    return m;
}

/* the n-th argument (from 0) of the call "callee (args);" starting at a */
static int call_arg(const char *a, int k, const char **s, size_t *n)
{
    int depth = 0, idx = 0;
    const char *start = a;
    for (;; a++) {
        if (*a == '(' || *a == '[' || *a == '<') depth++;
        else if ((*a == ')' || *a == ']' || *a == '>') && depth > 0) depth--;
        else if (*a == 0 || (*a == ')' && depth == 0) || (*a == ',' && depth == 0)) {
            if (idx == k) {
                while (start < a && *start == ' ') start++;
                *s = start;
                *n = (size_t)(a - start);
                while (*n && start[*n - 1] == ' ') (*n)--;
                return *n > 0;
            }
            if (*a != ',') return 0;
            idx++;
            start = a + 1;
        }
        if (*a == 0) return 0;
    }
}

/* every value passed as parameter k of function fn */
static uint64_t flow_param(int fn, int k)
{
    uint64_t m = 0;
    char key[160];
    int l, g;
    if (taken_index(dfs[fn].name) >= 0) return FLOW_ALL;   /* called by pointer too */
    g = guard_enter("par", fn, dfs[fn].params[k]);
    if (g <= 0) return g < 0 ? FLOW_ALL : 0;
    snprintf(key, sizeof key, "%s (", dfs[fn].name);
    for (l = 0; l < ndl && m != FLOW_ALL; l++) {
        const char *p = strstr(dl[l], key), *a, *t = dl[l];
        size_t an;
        if (!p || dfn[l] < 0) continue;
        while (*t == ' ') t++;
        if (*t == ';' || *t == '#') continue;          /* headers, PHIs, debug binds */
        if (p > dl[l] && p[-1] != ' ') continue;       /* another name ending so */
        if (t[strlen(t) - 1] != ';') continue;         /* a declaration line */
        if (call_arg(p + strlen(key), k, &a, &an)) m |= flow_value(dfn[l], a, an);
        else m = FLOW_ALL;
    }
    nguard--;
    return m;
}

/* Whether the variable (or SSA name) name of function fn is declared
 * with a function pointer type ("(*" in its declaration line "  TYPE
 * NAME;" at the top of the body): 1 yes (or not found), 0 no - then it
 * holds no function's value, as no function pointer is converted to
 * another type (check_conversions, below); -1 no such line. */
static int arith_prune = 1;    /* 0: check_conversions found a conversion */
static int decl_pointer1(int fn, const char *name);
/* an SSA name is declared under its own name (temporaries: "_4",
 * "iftmp.0_34") or its variable's ("st" of "st_24") */
static int decl_pointer(int fn, const char *name)
{
    char base[128];
    int r = decl_pointer1(fn, name);
    size_t n = strlen(name), i = n;
    if (r >= 0) return r;
    while (i > 0 && name[i - 1] >= '0' && name[i - 1] <= '9') i--;
    if (i > 1 && i < n && name[i - 1] == '_') {
        int k;
        if (i - 1 >= sizeof base) return 1;
        memcpy(base, name, i - 1);
        base[i - 1] = 0;
        r = decl_pointer1(fn, base);
        for (k = 0; r < 0 && k < dfs[fn].npar; k++)       /* a parameter's version */
            if (strcmp(dfs[fn].params[k], base) == 0) r = dfs[fn].ptr[k];
    }
    return r != 0;
}
static int decl_pointer1(int fn, const char *name)
{
    char key[140];
    int l;
    snprintf(key, sizeof key, " %s;", name);
    /* the declarations: from the body's "{" to the first empty line */
    for (l = dfs[fn].first; l < dfs[fn].last && dl[l][0] != '{'; l++)
        ;
    for (l++; l < dfs[fn].last && dl[l][0]; l++) {
        const char *p = dl[l];
        size_t n = strlen(p), kn = strlen(key);
        if (n > kn && strcmp(p + n - kn, key) == 0 && !strstr(p, " = ") && p[0] == ' ' &&
            p[1] == ' ' && p[2] != ' ')
            return strstr_n(p, n - kn, "(*");
    }
    return -1;
}

/* the base variable of an SSA name ("st_24" -> "st", "_4" -> "_4") */
static void ssa_base(const char *name, char *base, size_t cap)
{
    size_t n = strlen(name), i = n;
    while (i > 0 && name[i - 1] >= '0' && name[i - 1] <= '9') i--;
    if (i >= 1 && name[i - 1] == '_' && i > 1) n = i - 1;
    if (n >= cap) n = cap - 1;
    memcpy(base, name, n);
    base[n] = 0;
}

/* the value of SSA name tok in function fn: its definition */
static uint64_t flow_ssa(int fn, const char *tok, size_t n)
{
    char name[128], def[140], phi[140];
    uint64_t m = FLOW_ALL;
    int l, g;
    if (n >= sizeof name) return FLOW_ALL;
    memcpy(name, tok, n);
    name[n] = 0;
    if (n > 3 && strcmp(name + n - 3, "(D)") == 0) {       /* a default definition */
        size_t b = n - 3;
        int k;
        while (b > 0 && name[b - 1] != '_') b--;
        if (b == 0) return FLOW_ALL;
        name[b - 1] = 0;
        for (k = 0; k < dfs[fn].npar; k++)
            if (strcmp(dfs[fn].params[k], name) == 0)
                return arith_prune && !dfs[fn].ptr[k] ? 0 : flow_param(fn, k);
        return FLOW_ALL;                                    /* uninitialized */
    }
    if (arith_prune && !decl_pointer(fn, name)) return 0;   /* an arithmetic value */
    g = guard_enter("ssa", fn, name);
    if (g <= 0) return g < 0 ? FLOW_ALL : 0;
    snprintf(def, sizeof def, "%s = ", name);
    snprintf(phi, sizeof phi, "# %s = PHI <", name);
    for (l = dfs[fn].first; l < dfs[fn].last; l++) {
        const char *p = dl[l];
        if (dfn[l] < 0) continue;
        while (*p == ' ') p++;
        if (strncmp(p, phi, strlen(phi)) == 0) {
            const char *a = p + strlen(phi), *s0;
            size_t an;
            int k;
            m = 0;
            for (k = 0; call_arg(a, k, &s0, &an) && m != FLOW_ALL; k++) {
                /* "value(bb)", the last one before the closing '>' */
                while (an > 0 && s0[an - 1] == '>') an--;
                if (an > 0 && s0[an - 1] == ')') {
                    size_t q = an - 1;
                    while (q > 0 && s0[q - 1] != '(') q--;
                    if (q > 0) an = q - 1;
                }
                m |= flow_value(fn, s0, an);
            }
            break;
        }
        if (strncmp(p, def, strlen(def)) == 0) {
            const char *r = p + strlen(def), *sp;
            size_t rn = strlen(r);

            if (rn && r[rn - 1] == ';') rn--;
            sp = strstr(r, " (");
            if (sp && (size_t)(sp - r) < rn && memchr(r, ' ', (size_t)(sp - r)) == NULL &&
                r[rn - 1] == ')' && r[0] != '(') {
                /* a call: its return value */
                char callee[128];
                size_t cn = (size_t)(sp - r);
                int f2;
                if (cn >= sizeof callee) break;
                memcpy(callee, r, cn);
                callee[cn] = 0;
                /* every function of that name (statics of two files) */
                m = dfunc_index(callee) >= 0 ? 0 : FLOW_ALL;
                for (f2 = 0; f2 < ndf && m != FLOW_ALL; f2++)
                    if (strcmp(dfs[f2].name, callee) == 0) m |= flow_return(f2);
            } else if (r[0] == '(') {
                /* a cast "(type) x" */
                int depth = 0;
                size_t i;
                for (i = 0; i < rn; i++) {
                    if (r[i] == '(') depth++;
                    else if (r[i] == ')' && --depth == 0) break;
                }
                m = i + 2 <= rn ? flow_expr(fn, r + i + 2, rn - i - 2) : FLOW_ALL;
            } else {
                m = flow_expr(fn, r, rn);
            }
            break;
        }
    }
    nguard--;
    return m;
}

static uint64_t flow_value(int fn, const char *tok, size_t n)
{
    char name[128], field[64];
    int addr = 0;
    while (n && *tok == ' ') tok++, n--;
    while (n && tok[n - 1] == ' ') n--;
    if (n == 0 || n >= sizeof name) return FLOW_ALL;
    if (*tok == '&') tok++, n--, addr = 1;
    memcpy(name, tok, n);
    name[n] = 0;
    if (!addr && (strcmp(name, "0B") == 0 || (name[0] >= '0' && name[0] <= '9') ||
                  name[0] == '-' || name[0] == '"' || strcmp(name, "Nan") == 0 ||
                  strcmp(name, "Inf") == 0))
        return 0;                                           /* a constant */
    if (taken_mask(name)) return taken_mask(name);
    if (dfunc_index(name) >= 0) return 0;                   /* not in the program's taken list */
    if (addr) return 0;                                     /* the address of data */
    if (is_ssa(name, n)) return flow_ssa(fn, name, n);
    if (ref_field(name, n, field, sizeof field) && (!memchr(name, ' ', n) || strncmp(name, "MEM", 3) == 0)) {
        char st[128];
        ref_struct(fn, name, n, st, sizeof st);
        return flow_field(st, field);                       /* a field's value */
    }
    {
        /* any other memory read - a variable in memory, "*p", an array
         * element, "MEM[...]" - may read any function stored anywhere
         * (through a field's address too) */
        size_t i;
        int ident = 1;
        for (i = 0; i < n; i++)
            if (!(name[i] == '_' || (name[i] >= '0' && name[i] <= '9') ||
                  (name[i] >= 'a' && name[i] <= 'z') || (name[i] >= 'A' && name[i] <= 'Z')))
                ident = 0;
        if (ident || name[0] == '*' || strncmp(name, "MEM", 3) == 0 || memchr(name, '[', n))
            return stored;
    }
    return FLOW_ALL;
}

/* An expression's value: what its operands carry (a function's value
 * computed from others - a cast, a conditional, arithmetic - comes from
 * an operand), each resolved by flow_value; "MEM" references whole. */
static uint64_t flow_expr(int fn, const char *r, size_t rn)
{
    uint64_t m = 0;
    size_t i = 0;
    while (rn && r[rn - 1] == ' ') rn--;
    if (rn && r[0] == '&' && memchr(r, ' ', rn)) return 0;   /* "&MEM <...> [...]": data */
    if (rn >= 3 && strncmp(r, "MEM", 3) == 0) return flow_value(fn, r, rn);
    if (!memchr(r, ' ', rn)) return flow_value(fn, r, rn);
    while (i < rn && m != FLOW_ALL) {
        size_t j;
        while (i < rn && r[i] == ' ') i++;
        j = i;
        if (i < rn && r[i] == '(') {              /* a cast's type: skipped */
            int depth = 0;
            for (; j < rn; j++) {
                if (r[j] == '(') depth++;
                else if (r[j] == ')' && --depth == 0) { j++; break; }
            }
            i = j;
            continue;
        }
        while (j < rn && r[j] != ' ') j++;
        {
            const char *t = r + i;
            size_t tn = j - i, u;
            int operand = 0, upper = 1;
            /* the operand's punctuation: "MAX_EXPR <a, b>" */
            while (tn && (t[tn - 1] == ',' || t[tn - 1] == '>' || t[tn - 1] == ')')) tn--;
            while (tn && (t[0] == '<' || t[0] == '(')) t++, tn--;
            for (u = 0; u < tn; u++) {
                if ((t[u] >= 'a' && t[u] <= 'z') || (t[u] >= 'A' && t[u] <= 'Z') || t[u] == '_' ||
                    (t[u] >= '0' && t[u] <= '9'))
                    operand = 1;
                if (t[u] >= 'a' && t[u] <= 'z') upper = 0;
            }
            /* not operators nor the dump's codes (MAX_EXPR, ...) */
            if (operand && !(upper && tn > 5 && strncmp(t + tn - 5, "_EXPR", 5) == 0))
                m |= flow_value(fn, t, tn);
        }
        i = j;
    }
    return m;
}

/* The declaration text of variable (or SSA name, or parameter) name of
 * function fn into out ("" when not found) */
static void decl_text(int fn, const char *name, char *out, size_t cap)
{
    char key[140], base[128];
    int l, k, pass;
    size_t n = strlen(name), i = n;
    out[0] = 0;
    memcpy(base, name, n + 1 < sizeof base ? n + 1 : sizeof base);
    base[sizeof base - 1] = 0;
    if (n > 3 && strcmp(base + n - 3, "(D)") == 0) base[n - 3] = 0;
    for (pass = 0; pass < 2; pass++) {
        snprintf(key, sizeof key, " %s;", base);
        for (l = dfs[fn].first; l < dfs[fn].last && dl[l][0] != '{'; l++)
            ;
        for (l++; l < dfs[fn].last && dl[l][0]; l++) {
            const char *p = dl[l];
            size_t pn = strlen(p), kn = strlen(key);
            if (pn > kn && strcmp(p + pn - kn, key) == 0 && !strstr(p, " = ") && p[0] == ' ' &&
                p[1] == ' ' && p[2] != ' ') {
                size_t tl = pn - kn - 2;
                if (tl >= cap) tl = cap - 1;
                memcpy(out, p + 2, tl);
                out[tl] = 0;
                return;
            }
        }
        for (k = 0; k < dfs[fn].npar; k++)
            if (strcmp(dfs[fn].params[k], base) == 0) {
                snprintf(out, cap, "%s", dfs[fn].ptype[k]);
                return;
            }
        /* an SSA version: its variable's name */
        n = strlen(base);
        i = n;
        while (i > 0 && base[i - 1] >= '0' && base[i - 1] <= '9') i--;
        if (!(i > 1 && i < n && base[i - 1] == '_')) return;
        base[i - 1] = 0;
    }
}

/* the struct named in a type's text ("const struct x *" -> "x"), and how
 * many '*' follow it; -1 when there is none */
static int type_struct(const char *t, char *out, size_t cap)
{
    const char *p = strstr(t, "struct ");
    size_t n = 0;
    int stars = 0;
    out[0] = 0;
    if (!p) p = strstr(t, "union ");
    if (!p) return -1;
    p = strchr(p, ' ') + 1;
    while (p[n] == '_' || (p[n] >= '0' && p[n] <= '9') || (p[n] >= 'a' && p[n] <= 'z') ||
           (p[n] >= 'A' && p[n] <= 'Z'))
        n++;
    if (n == 0 || n >= cap) return -1;
    memcpy(out, p, n);
    out[n] = 0;
    for (p += n; *p; p++) {
        if (*p == '*') stars++;
        if (*p == '(' || *p == '[') return -1;               /* a function or array type */
    }
    return stars;
}

/* The struct whose field a memory reference r (".f" or "->f" last) reads
 * or writes: from its base's declaration ("x.f": x a struct; "p->f": p a
 * pointer to one; "MEM[(struct x *)p].f": the cast).  "" when not known
 * (a path through another field, "a.b.f"): such a reference is taken as
 * the field of every struct (flow_field). */
static void ref_struct(int fn, const char *r, size_t n, char *out, size_t cap)
{
    char field[64], base[160], t[256];
    size_t i, bn;
    int arrow;
    out[0] = 0;
    if (!ref_field(r, n, field, sizeof field)) return;
    i = n - strlen(field);
    arrow = r[i - 1] == '>';
    bn = i - (arrow ? 2 : 1);
    if (bn == 0 || bn >= sizeof base) return;
    memcpy(base, r, bn);
    base[bn] = 0;
    if (strncmp(base, "MEM[(", 5) == 0) {
        /* "MEM[(const struct x *)p_1]" or "... + 8B]": the cast's type */
        const char *c = strchr(base + 5, ')');
        size_t tl;
        if (arrow || !c || base[bn - 1] != ']') return;
        tl = (size_t)(c - (base + 5));
        if (tl >= sizeof t) return;
        memcpy(t, base + 5, tl);
        t[tl] = 0;
        if (strstr(base, "+ ") != NULL) return;             /* at an offset: a member's member */
        if (type_struct(t, out, cap) != 1) out[0] = 0;
        return;
    }
    if (memchr(base, '.', bn) && !is_ssa(base, bn)) return;  /* a path: not known */
    if (strstr(base, "->") || memchr(base, '[', bn) || memchr(base, ' ', bn) || base[0] == '*') return;
    decl_text(fn, base, t, sizeof t);
    if (!t[0] || type_struct(t, out, cap) != (arrow ? 1 : 0)) out[0] = 0;
}

/* every value stored in field field of struct st ("": of any struct),
 * and the escaped functions; a store whose struct is not known counts
 * for every struct */
static uint64_t flow_field(const char *st, const char *field)
{
    uint64_t m = escaped;
    char key1[80], key2[80], kname[200];
    int l, g;
    snprintf(kname, sizeof kname, "%.120s.%.60s", st, field);
    g = guard_enter("fld", -1, kname);
    if (g <= 0) return g < 0 ? FLOW_ALL : 0;
    snprintf(key1, sizeof key1, ".%s = ", field);
    snprintf(key2, sizeof key2, "->%s = ", field);
    for (l = 0; l < ndl && m != FLOW_ALL; l++) {
        const char *p = strstr(dl[l], key1), *v, *lhs;
        size_t vn;
        char st2[128];
        if (!p) p = strstr(dl[l], key2);
        if (!p || dfn[l] < 0) continue;
        v = strstr(p, " = ") + 3;
        if (strstr(v, " = ")) { m = FLOW_ALL; break; }     /* not one store */
        vn = strlen(v);
        if (vn && v[vn - 1] == ';') vn--;
        lhs = dl[l];
        while (*lhs == ' ') lhs++;
        ref_struct(dfn[l], lhs, (size_t)(v - 3 - lhs), st2, sizeof st2);
        if (st[0] && st2[0] && strcmp(st, st2) != 0) continue;   /* another struct's */
        if (mem_copy(v, vn)) continue;                     /* an aggregate: by name */
        m |= flow_expr(dfn[l], v, vn);
    }
    nguard--;
    return m;
}

/* A store that copies memory to memory - an aggregate "o = *opt;" or
 * "eo = _3->ebundle;", a block "MEM <char[72]> [...] = MEM <...> [...];",
 * a clear "x = {};" - moves no function's value to another field's name:
 * in GIMPLE a statement copies memory to memory only for an aggregate
 * (a scalar goes through a register, an SSA name), whose fields land
 * under their own names (or are read as another type, which is not
 * followed: check_conversions).  Only a register value stored - an SSA
 * name, a function, a constant, an address - moves one. */
static int mem_copy(const char *v, size_t vn)
{
    char name[128];
    if (vn == 0) return 0;
    if (v[0] == '{') return 1;                              /* "{}": a clear */
    if (is_ssa(v, vn) || v[0] == '&' || (v[0] >= '0' && v[0] <= '9') || v[0] == '-' ||
        v[0] == '"' || v[0] == '(')
        return 0;
    if (vn < sizeof name) {
        memcpy(name, v, vn);
        name[vn] = 0;
        if (taken_index(name) >= 0 || dfunc_index(name) >= 0) return 0;  /* a function */
    }
    if (memchr(v, ' ', vn) && strncmp(v, "MEM", 3) != 0) return 0;     /* an expression */
    return 1;                                               /* a memory reference */
}

/* the escaped functions (see above): stores not into a named field, and
 * arguments of calls outside the dumps or through pointers, whose value
 * can be a function */
static void flow_escapes_pass(void)
{
    int l;
    for (l = 0; l < ndl && (escaped != FLOW_ALL || stored != FLOW_ALL); l++) {
        const char *p = dl[l], *eq, *sp;
        size_t n;
        char field[64];
        if (dfn[l] < 0) continue;
        while (*p == ' ') p++;
        n = strlen(p);
        if (n < 2 || p[n - 1] != ';' || p[0] == '#') continue;
        eq = strstr(p, " = ");
        sp = strstr(p, " (");
        if (eq && (!sp || eq < sp)) {
            /* "lhs = rhs;": a store unless lhs is an SSA name or a named
             * field (those are followed on demand) */
            size_t ln = (size_t)(eq - p);
            const char *v = eq + 3;
            size_t vn = strlen(v) - 1;
            int field_store = ref_field(p, ln, field, sizeof field) &&
                              (!memchr(p, ' ', ln) || strncmp(p, "MEM", 3) == 0);
            if (!is_ssa(p, ln) && !strstr(v, " (") && !mem_copy(v, vn)) {
                uint64_t f;
                nguard = 0;
                f = flow_expr(dfn[l], v, vn);
                stored |= f;
                if (!field_store) escaped |= f;
            }
            p = v;
            sp = strstr(p, " (");
            if (!sp) continue;
        }
        /* a call "callee (args);" */
        if (sp && p[strlen(p) - 2] == ')') {
            char callee[128];
            size_t cn = (size_t)(sp - p);
            const char *a;
            size_t an;
            int k;
            if (cn == 0 || cn >= sizeof callee || memchr(p, ' ', cn)) continue;
            memcpy(callee, p, cn);
            callee[cn] = 0;
            if (dfunc_index(callee) >= 0) continue;         /* within the dumps */
            for (k = 0; call_arg(sp + 2, k, &a, &an); k++) {
                uint64_t f;
                nguard = 0;
                f = flow_value(dfn[l], a, an);
                escaped |= f;
                stored |= f;
            }
        }
    }
}

/* arith_prune holds when no statement converts a function's value to
 * another type or another type to a function pointer: a cast
 * "x = (T) y;" with T not a function pointer type and y a function or of
 * a function pointer type, or T one and y neither; a function passed to a
 * parameter not of a function pointer type.  (What this does not see: a
 * function pointer's bytes read as another type through memory - a union
 * or a copy between objects of different types.) */
static int value_fnptr(int fn, const char *v)
{
    char name[128];
    size_t n = strlen(v);
    int k;
    if (*v == '&') v++, n--;
    if (n >= sizeof name) return 1;
    memcpy(name, v, n);
    name[n] = 0;
    if (taken_index(name) >= 0 || dfunc_index(name) >= 0) return 1;     /* a function */
    if (!is_ssa(name, n)) return 0;
    if (n > 3 && strcmp(name + n - 3, "(D)") == 0) {
        char base[128];
        name[n - 3] = 0;
        ssa_base(name, base, sizeof base);
        for (k = 0; k < dfs[fn].npar; k++)
            if (strcmp(dfs[fn].params[k], base) == 0) return dfs[fn].ptr[k];
        return 1;
    }
    return decl_pointer(fn, name);
}

static void check_conversions(void)
{
    int l;
    for (l = 0; l < ndl && arith_prune; l++) {
        const char *p = dl[l], *eq, *c, *sp;
        char rhs[128];
        size_t n;
        if (dfn[l] < 0) continue;
        while (*p == ' ') p++;
        if (*p == '#' || *p == ';') continue;
        eq = strstr(p, " = (");
        if (eq) {
            const char *r = eq + 3;
            int depth = 0, tf;
            for (c = r; *c; c++) {
                if (*c == '(') depth++;
                else if (*c == ')' && --depth == 0) break;
            }
            if (*c == ')' && c[1] == ' ') {               /* "(T) y", not "(*p)[0]" */
                tf = strstr_n(r, (size_t)(c - r), "(*");
                c++;
                while (*c == ' ') c++;
                n = strcspn(c, ";");
                if (n > 0 && n < sizeof rhs && !memchr(c, ' ', n)) {
                    memcpy(rhs, c, n);
                    rhs[n] = 0;
                    if (tf != value_fnptr(dfn[l], rhs)) arith_prune = 0;
                }
            }
        }
        /* functions passed to parameters of other types */
        sp = strstr(p, " (");
        if (sp && p[strlen(p) - 1] == ';') {
            const char *q = sp, *a;
            size_t an;
            char callee[128];
            int f2, k;
            while (q > p && q[-1] != ' ') q--;
            n = (size_t)(sp - q);
            if (n == 0 || n >= sizeof callee) continue;
            memcpy(callee, q, n);
            callee[n] = 0;
            f2 = dfunc_index(callee);
            if (f2 < 0) continue;
            for (k = 0; call_arg(sp + 2, k, &a, &an); k++) {
                char v[128];
                if (an >= sizeof v) continue;
                memcpy(v, a, an);
                v[an] = 0;
                if (taken_index(v[0] == '&' ? v + 1 : v) >= 0 && (k >= dfs[f2].npar || !dfs[f2].ptr[k]))
                    arith_prune = 0;
            }
        }
    }
}

static void flow_escapes(void)
{
    uint64_t e0, s0;
    check_conversions();
    do {
        e0 = escaped;
        s0 = stored;
        flow_escapes_pass();
    } while (escaped != e0 || stored != s0);
    flow_ready = 1;
}

/* Pass 2: the calls at each indirect call site's location that are not
 * to a function of the dumps (a direct call names its function): their
 * argument counts. */
static int raw_fn = -1;      /* the function being read (load_dump's index) */
static void read_dump_calls(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[8192];
    int k;
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    while (fgets(line, sizeof line, f)) {
        char *p = line, *end, *call, *args, callee[256];
        size_t len, cl;
        if (strncmp(line, ";; Function ", 12) == 0) raw_fn++;
        while (*p == ' ') p++;
        if (*p != '[') continue;
        end = strchr(p, ']');
        if (!end) continue;
        len = strlen(end);
        while (len && (end[len - 1] == '\n' || end[len - 1] == ' ')) end[--len] = 0;
        /* the dump's notes after the statement: " [tail call]" and the like */
        while (len && end[len - 1] == ']') {
            char *o = strrchr(end, '[');
            if (!o || o == end || o[-1] != ' ') break;
            len = (size_t)(o - end - 1);
            end[len] = 0;
        }
        if (len < 3 || end[len - 1] != ';' || end[len - 2] != ')') continue;
        for (k = 0; k < nsites; k++) {
            size_t ll = strlen(sites[k].loc);
            if ((size_t)(end - p - 1) == ll && strncmp(p + 1, sites[k].loc, ll) == 0) break;
        }
        if (k == nsites) continue;
        call = end + 1;
        while (*call == ' ') call++;
        /* "lhs = callee (args);" or "callee (args);" */
        {
            char *eq = strstr(call, " = ");
            char *sp = strstr(call, " (");
            if (eq && sp && eq < sp) call = eq + 3;
        }
        args = strstr(call, " (");
        if (!args) continue;
        cl = (size_t)(args - call);
        if (cl == 0 || cl >= sizeof callee) continue;
        memcpy(callee, call, cl);
        callee[cl] = 0;
        if (strchr(callee, ' ') || strchr(callee, '=')) continue;   /* not a call */
        if (fn_index(callee) >= 0) continue;                        /* a direct call */
        {
            int c = count_items(args + 2, strlen(args + 2) - 2, 0);
            if (sites[k].nargs < 0 && !sites[k].mixed) sites[k].nargs = c;
            else if (sites[k].nargs != c) sites[k].mixed = 1;
            /* where the callee's value can come from */
            nguard = 0;
            sites[k].flow |= raw_fn >= 0 && raw_fn < ndf && ntaken <= 64
                                 ? flow_value(raw_fn, callee, strlen(callee))
                                 : FLOW_ALL;
        }
    }
    fclose(f);
}

/* -d: one node per indirect call site (its edges redirected there), the
 * argument counts from the dumps listed in the file path */
static void read_dumps(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[1024], (*files)[512];
    int nf = 0, e, k;
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    files = malloc(sizeof *files * MAXN);
    if (!files) exit(1);
    while (fgets(line, sizeof line, f) && nf < MAXN) {
        line[strcspn(line, "\r\n")] = 0;
        if (!line[0] || strlen(line) >= sizeof files[0]) continue;
        memcpy(files[nf++], line, strlen(line) + 1);
    }
    fclose(f);
    for (e = 0; e < ne; e++) {
        if (edst[e] != indirect || !elabel[e][0]) continue;
        for (k = 0; k < nsites; k++)
            if (strcmp(sites[k].loc, elabel[e]) == 0) break;
        if (k == nsites) {
            char title[160];
            if (nsites == MAXS) { fprintf(stderr, "stackdepth: too many call sites\n"); exit(1); }
            memcpy(sites[k].loc, elabel[e], sizeof sites[k].loc);
            sites[k].nargs = -1;
            sites[k].mixed = 0;
            sites[k].flow = 0;
            nsites++;
            snprintf(title, sizeof title, "__indirect_call@%.63s", elabel[e]);
            k = find(title, 1);
            nodes[k].site = nsites - 1;
            nodes[k].bytes = 0;
            k = nsites - 1;
        }
        esite[e] = k;
    }
    for (k = 0; k < nf; k++) read_dump_fns(files[k]);
    for (k = 0; k < nf; k++) load_dump(files[k]);
    for (k = 0; k < ntaken && k < 64; k++)
        if (is_data_taken(taken[k])) escaped |= (uint64_t)1 << k;
    flow_escapes();
    for (k = 0; k < nf; k++) read_dump_calls(files[k]);
    for (e = 0; e < ne; e++)
        if (esite[e] >= 0) {
            char title[160];
            snprintf(title, sizeof title, "__indirect_call@%.63s", sites[esite[e]].loc);
            edst[e] = find(title, 0);
        }
    free(files);
    have_dumps = 1;
}

/* Whether taken function j may be called at site s (-d): its value may
 * flow to the callee and its parameters match the arguments */
static int site_may_call(int s, int j)
{
    const char *p = strrchr(nodes[j].name, ':');
    int k, t;
    if (s < 0 || sites[s].nargs < 0 || sites[s].mixed) return 1;
    t = taken_sym(p ? p + 1 : nodes[j].name);
    if (t >= 0 && sites[s].flow != FLOW_ALL && !(sites[s].flow & ((uint64_t)1 << t))) return 0;
    k = fn_index(dump_name(p ? p + 1 : nodes[j].name));
    return k < 0 || fns[k].nparams < 0 || fns[k].nparams == sites[s].nargs;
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
    if (i == indirect || nodes[i].site >= 0) {
        int j;
        for (j = 0; j < nn; j++) {
            int called = 0;
            if (nodes[j].bytes < 0) continue;
            if (ntaken >= 0) {
                called = !is_taken(nodes[j].name) || !site_may_call(nodes[i].site, j);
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

/* -s: symbols at one address are one function's code (identical code
 * folding - GCC's -fipa-icf, at link time across files too - leaves the
 * folded function a second symbol of the kept one's code, and the call
 * graph a node with no frame for it): a node without frame information
 * whose symbol shares its address, in the linked program's symbol table
 * (file SYMS: "ADDRESS SYMBOL" lines, nm's), with a function of the graph
 * calls that function (every such one: its depth is theirs). */
static void read_folded(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[512], (*sym)[128];
    unsigned long *adr;
    int ns = 0, i, a, b, j;
    if (!f) { fprintf(stderr, "stackdepth: cannot open %s\n", path); exit(1); }
    sym = malloc(sizeof *sym * MAXN);
    adr = malloc(sizeof *adr * MAXN);
    if (!sym || !adr) exit(1);
    while (fgets(line, sizeof line, f) && ns < MAXN) {
        char name[256];
        unsigned long v;
        if (sscanf(line, "%lx %255s", &v, name) != 2 || strlen(name) >= sizeof sym[0]) continue;
        memcpy(sym[ns], name, strlen(name) + 1);
        adr[ns++] = v & ~1ul;                  /* the Thumb bit */
    }
    fclose(f);
    for (i = 0; i < nn; i++) {
        const char *p = strrchr(nodes[i].name, ':');
        p = p ? p + 1 : nodes[i].name;
        if (nodes[i].bytes >= 0 || i == indirect || nodes[i].site >= 0) continue;
        for (a = 0; a < ns; a++) {
            if (strcmp(sym[a], p) != 0) continue;
            for (b = 0; b < ns; b++) {
                if (b == a || adr[b] != adr[a]) continue;
                for (j = 0; j < nn; j++) {
                    const char *q = strrchr(nodes[j].name, ':');
                    q = q ? q + 1 : nodes[j].name;
                    if (j != i && nodes[j].bytes >= 0 && strcmp(q, sym[b]) == 0 && ne < MAXE) {
                        esrc[ne] = i;
                        edst[ne] = j;
                        elabel[ne][0] = 0;
                        esite[ne] = -1;
                        ne++;
                        nodes[i].bytes = 0;
                        printf("folded: %s is %s's code\n", nodes[i].name, nodes[j].name);
                    }
                }
            }
        }
    }
    free(sym);
    free(adr);
}

static void report(int root)
{
    int i, k;
    printf("depth %ld %s\n", nodes[root].depth, nodes[root].name);
    for (i = root, k = 0; i >= 0 && k < 100; i = nodes[i].next, k++)
        printf("  %6ld  %s%s\n", nodes[i].bytes < 0 ? 0 : nodes[i].bytes, nodes[i].name,
               i == indirect || nodes[i].site >= 0 ? "  (function pointer call)" :
               nodes[i].bytes < 0 ? "  (no stack info: libc/libm/libgcc)" : "");
}

int main(int argc, char **argv)
{
    int i, all = 0, root = -1, first = 2;
    const char *dumps = NULL, *folded = NULL;
    if (argc >= 3 && strcmp(argv[1], "-t") == 0) {
        read_taken(argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc >= 3 && strcmp(argv[1], "-d") == 0) {
        dumps = argv[2];
        argv += 2;
        argc -= 2;
    }
    if (argc >= 3 && strcmp(argv[1], "-e") == 0) {
        read_list(argv[2], dtaken, &ndtaken);
        argv += 2;
        argc -= 2;
    }
    if (argc >= 3 && strcmp(argv[1], "-s") == 0) {
        folded = argv[2];
        argv += 2;
        argc -= 2;
    }
    if (argc < 3 || (dumps && ntaken < 0)) {
        fprintf(stderr, "usage: stackdepth [-t TAKEN [-d DUMPS [-e DATA_TAKEN]]] [-s SYMS] ROOT|-a file.ci...\n");
        return 1;
    }
    all = strcmp(argv[1], "-a") == 0;
    for (i = first; i < argc; i++) read_ci(argv[i]);
    indirect = find("__indirect_call", 0);
    if (dumps && indirect >= 0) read_dumps(dumps);
    if (folded) read_folded(folded);
    if (all) {
        long best = -1;
        for (i = 0; i < nn; i++)
            if (nodes[i].bytes >= 0 && depth(i) > best) { best = nodes[i].depth; root = i; }
    } else {
        root = find(argv[1], 0);
        if (root < 0) {
            /* a static root: "file:ROOT" (an LTO unit's "unit.o:ROOT"), or
             * its one clone "file:ROOT.constprop.0" and the like, if one */
            size_t rl = strlen(argv[1]);
            int n = 0;
            for (i = 0; i < nn; i++) {
                const char *q = strrchr(nodes[i].name, ':');
                q = q ? q + 1 : nodes[i].name;
                if (nodes[i].bytes >= 0 && strncmp(q, argv[1], rl) == 0 && (q[rl] == 0 || q[rl] == '.')) {
                    root = i;
                    n++;
                }
            }
            if (n > 1) { fprintf(stderr, "stackdepth: %s names %d functions\n", argv[1], n); return 1; }
        }
        if (root < 0) { fprintf(stderr, "stackdepth: %s not in the call graph\n", argv[1]); return 1; }
        depth(root);
    }
    if (root < 0) return 1;
    report(root);
    for (i = 0; i < nn; i++) {
        if (i == indirect && nodes[i].state == 2)
            printf(ntaken >= 0 ? "indirect calls reached: bounded by the deepest function whose address the program takes\n"
                               : "indirect calls reached: bounded by the deepest static function with no direct caller\n");
        if (nodes[i].site >= 0 && nodes[i].state == 2) {
            const site *st = &sites[nodes[i].site];
            int j;
            if (st->nargs < 0 || st->mixed) printf("indirect call at %s: %s, every taken function:", st->loc,
                                                   st->mixed ? "argument counts differ" : "not found in the dumps");
            else printf("indirect call at %s: %d arguments; taken functions whose value reaches it%s, with %d parameters:",
                        st->loc, st->nargs, st->flow == FLOW_ALL ? " (not resolved: all)" : "", st->nargs);
            for (j = 0; j < nn; j++)
                if (nodes[j].bytes >= 0 && is_taken(nodes[j].name) && site_may_call(nodes[i].site, j))
                    printf(" %s", nodes[j].name);
            printf("\n");
        }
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

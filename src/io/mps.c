/* src/io/mps.c - fixed / free MPS reader into a dense mvg_lp_problem. */
#include "mvg/mps.h"
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <stdarg.h>
#include <ctype.h>

#define MAXTOK 8

/* growable byte buffer holding NUL-terminated names */
typedef struct { char *p; size_t n, cap; } strbuf;
/* string -> index map over offsets into a strbuf (open addressing) */
typedef struct { size_t *off; int *val; size_t cap, count; } nmap;
/* growable arrays */
typedef struct { void *p; size_t n, cap, elem; } vec;

typedef struct { int row, col; double v; } trip;

typedef struct parser {
    const char *src;
    int line;
    char *err;
    size_t errlen;
    mvg_mps_format fmt;
    strbuf names;
    nmap rowmap, colmap;
    vec rtype, rname, cname, trips, rhs, rng, hasrng, clo, cup;
    int obj;                 /* objective row (index among all rows), -1 */
    int maximize;
    double obj_rhs;
    char rhs_set[64], rng_set[64], bnd_set[64];
    int have_rhs_set, have_rng_set, have_bnd_set;
    int last_col;
    int oom;
} parser;

static mvg_status fail(parser *P, mvg_status st, const char *fmt, ...)
{
    if (P->err && P->errlen) {
        va_list ap;
        int k = snprintf(P->err, P->errlen, "%s:%d: ", P->src, P->line);
        if (k < 0) k = 0;
        if ((size_t)k < P->errlen) {
            va_start(ap, fmt);
            vsnprintf(P->err + k, P->errlen - (size_t)k, fmt, ap);
            va_end(ap);
        }
    }
    return st;
}

static void *vec_push(parser *P, vec *v)
{
    if (v->n == v->cap) {
        size_t nc = v->cap ? 2 * v->cap : 64;
        void *q = realloc(v->p, nc * v->elem);
        if (!q) { P->oom = 1; return NULL; }
        v->p = q; v->cap = nc;
    }
    return (char *)v->p + v->elem * v->n++;
}

static size_t hash_str(const char *s)
{
    size_t h = 1469598103u;
    while (*s) h = (h ^ (unsigned char)*s++) * 16777619u;
    return h;
}

static int map_find(const parser *P, const nmap *m, const char *key)
{
    size_t i;
    if (!m->cap) return -1;
    for (i = hash_str(key) & (m->cap - 1); m->val[i] >= 0; i = (i + 1) & (m->cap - 1))
        if (strcmp(P->names.p + m->off[i], key) == 0) return m->val[i];
    return -1;
}

static int map_put(parser *P, nmap *m, size_t off, int val)
{
    size_t i;
    if (2 * (m->count + 1) > m->cap) {
        size_t nc = m->cap ? 2 * m->cap : 256, k;
        size_t *no = malloc(nc * sizeof *no);
        int *nv = malloc(nc * sizeof *nv);
        if (!no || !nv) { free(no); free(nv); P->oom = 1; return 0; }
        for (k = 0; k < nc; k++) nv[k] = -1;
        for (k = 0; k < m->cap; k++) {
            if (m->val[k] < 0) continue;
            for (i = hash_str(P->names.p + m->off[k]) & (nc - 1); nv[i] >= 0; i = (i + 1) & (nc - 1)) {}
            no[i] = m->off[k]; nv[i] = m->val[k];
        }
        free(m->off); free(m->val);
        m->off = no; m->val = nv; m->cap = nc;
    }
    for (i = hash_str(P->names.p + off) & (m->cap - 1); m->val[i] >= 0; i = (i + 1) & (m->cap - 1)) {}
    m->off[i] = off; m->val[i] = val; m->count++;
    return 1;
}

/* Copy a name into the pool; returns its offset or (size_t)-1. */
static size_t add_name(parser *P, const char *s)
{
    size_t k = strlen(s) + 1, off;
    if (P->names.n + k > P->names.cap) {
        size_t nc = P->names.cap ? 2 * P->names.cap : 4096;
        char *q;
        while (nc < P->names.n + k) nc *= 2;
        q = realloc(P->names.p, nc);
        if (!q) { P->oom = 1; return (size_t)-1; }
        P->names.p = q; P->names.cap = nc;
    }
    off = P->names.n;
    memcpy(P->names.p + off, s, k);
    P->names.n += k;
    return off;
}

static int parse_num(const char *s, double *v)
{
    char *end;
    if (!*s) return 0;
    *v = strtod(s, &end);
    if (*end) return 0;
    if (*v != *v) return 0;
    if (*v >= 1e30) *v = HUGE_VAL;
    if (*v <= -1e30) *v = -HUGE_VAL;
    return 1;
}

/* Split a data line into tokens (modifies buf). */
static int split_free(char *buf, char **tok)
{
    int nt = 0;
    char *s = buf;
    for (;;) {
        while (*s && isspace((unsigned char)*s)) s++;
        if (!*s) break;
        if (nt == MAXTOK) return -1;
        tok[nt++] = s;
        while (*s && !isspace((unsigned char)*s)) s++;
        if (*s) *s++ = 0;
    }
    return nt;
}

/* Fixed MPS fields: 2-3, 5-12, 15-22, 25-36, 40-47, 50-61 (1-based). */
static int split_fixed(char *buf, char **tok, char *store)
{
    static const int beg[6] = {1, 4, 14, 24, 39, 49}, end[6] = {3, 12, 22, 36, 47, 61};
    size_t len = strlen(buf);
    int f, nt = 0, last = -1;
    for (f = 0; f < 6; f++) {
        char *o = store + f * 64;
        size_t a = (size_t)beg[f], b = (size_t)end[f], k = 0;
        if (a < len) {
            if (b > len) b = len;
            while (a < b && isspace((unsigned char)buf[a])) a++;
            while (b > a && isspace((unsigned char)buf[b - 1])) b--;
            k = b - a;
            memcpy(o, buf + a, k);
        }
        o[k] = 0;
        tok[f] = o;
        if (k) last = f;
    }
    /* characters beyond column 61 are a comment in fixed MPS */
    nt = last + 1;
    return nt;
}

static int row_index(parser *P, const char *name)
{
    return map_find(P, &P->rowmap, name);
}

static mvg_status sec_rows(parser *P, char **t, int nt)
{
    char ty;
    size_t off;
    int idx;
    if (nt != 2 || strlen(t[0]) != 1) return fail(P, MVG_EPARSE, "ROWS line needs a type (N, L, G, E) and a name");
    ty = (char)toupper((unsigned char)t[0][0]);
    if (ty != 'N' && ty != 'L' && ty != 'G' && ty != 'E')
        return fail(P, MVG_EPARSE, "unknown row type '%s'", t[0]);
    if (row_index(P, t[1]) >= 0) return fail(P, MVG_EPARSE, "duplicate row '%s'", t[1]);
    idx = (int)P->rtype.n;
    off = add_name(P, t[1]);
    if (off == (size_t)-1 || !map_put(P, &P->rowmap, off, idx)) return MVG_EIO;
    {
        char *pt = vec_push(P, &P->rtype);
        size_t *pn = vec_push(P, &P->rname);
        double *pr = vec_push(P, &P->rhs), *pg = vec_push(P, &P->rng);
        char *ph = vec_push(P, &P->hasrng);
        if (!pt || !pn || !pr || !pg || !ph) return MVG_EIO;
        *pt = ty; *pn = off; *pr = 0; *pg = 0; *ph = 0;
    }
    if (ty == 'N' && P->obj < 0) P->obj = idx;
    return MVG_OK;
}

static mvg_status sec_columns(parser *P, char **t, int nt)
{
    int k, col;
    if (nt >= 3 && (strcmp(t[1], "'MARKER'") == 0 || strcmp(t[1], "MARKER") == 0))
        return MVG_OK;                       /* integrality markers ignored */
    if (nt != 3 && nt != 5) return fail(P, MVG_EPARSE, "COLUMNS line needs a column and 1 or 2 (row, value) pairs");
    col = map_find(P, &P->colmap, t[0]);
    if (col < 0) {
        size_t off = add_name(P, t[0]);
        double *lo, *up;
        size_t *pn;
        col = (int)P->cname.n;
        if (off == (size_t)-1 || !map_put(P, &P->colmap, off, col)) return MVG_EIO;
        pn = vec_push(P, &P->cname); lo = vec_push(P, &P->clo); up = vec_push(P, &P->cup);
        if (!pn || !lo || !up) return MVG_EIO;
        *pn = off; *lo = 0; *up = HUGE_VAL;
    } else if (col != P->last_col) {
        return fail(P, MVG_EPARSE, "column '%s' continues after other columns", t[0]);
    }
    P->last_col = col;
    for (k = 1; k + 1 < nt; k += 2) {
        int r = row_index(P, t[k]);
        double v;
        trip *tp;
        if (r < 0) return fail(P, MVG_EPARSE, "unknown row '%s'", t[k]);
        if (!parse_num(t[k + 1], &v) || v == HUGE_VAL || v == -HUGE_VAL)
            return fail(P, MVG_EPARSE, "bad coefficient '%s'", t[k + 1]);
        tp = vec_push(P, &P->trips);
        if (!tp) return MVG_EIO;
        tp->row = r; tp->col = col; tp->v = v;
    }
    return MVG_OK;
}

/* RHS and RANGES: [set] row value [row value]; an odd field count means
 * the first field is the set name. */
static mvg_status sec_rhs(parser *P, char **t, int nt, int ranges)
{
    int k = nt % 2;
    char *set = ranges ? P->rng_set : P->rhs_set;
    int *have = ranges ? &P->have_rng_set : &P->have_rhs_set;
    const char *sname = k ? t[0] : "";
    if (nt < 2 || nt > 5)
        return fail(P, MVG_EPARSE, "%s line needs [set] row value [row value]", ranges ? "RANGES" : "RHS");
    if (!*have) { snprintf(set, 64, "%s", sname); *have = 1; }
    else if (strcmp(set, sname) != 0) return MVG_OK;   /* only the first set */
    for (; k + 1 < nt; k += 2) {
        int r = row_index(P, t[k]);
        double v;
        if (r < 0) return fail(P, MVG_EPARSE, "unknown row '%s'", t[k]);
        if (!parse_num(t[k + 1], &v)) return fail(P, MVG_EPARSE, "bad value '%s'", t[k + 1]);
        if (v == HUGE_VAL || v == -HUGE_VAL)
            return fail(P, MVG_EPARSE, "infinite %s value", ranges ? "range" : "right-hand side");
        if (ranges) {
            if (((char *)P->rtype.p)[r] == 'N') continue;
            ((double *)P->rng.p)[r] = v;
            ((char *)P->hasrng.p)[r] = 1;
        } else if (r == P->obj) {
            P->obj_rhs = v;
        } else {
            ((double *)P->rhs.p)[r] = v;
        }
    }
    return MVG_OK;
}

static mvg_status sec_bounds(parser *P, char **t, int nt)
{
    char ty[4];
    const char *sname, *cname, *val = NULL;
    int novalue, col;
    double v = 0, *lo, *up;
    if (nt < 2 || strlen(t[0]) != 2) return fail(P, MVG_EPARSE, "BOUNDS line needs a type, [set], column [, value]");
    ty[0] = (char)toupper((unsigned char)t[0][0]);
    ty[1] = (char)toupper((unsigned char)t[0][1]);
    ty[2] = 0;
    novalue = !strcmp(ty, "FR") || !strcmp(ty, "MI") || !strcmp(ty, "PL") || !strcmp(ty, "BV");
    if (novalue) {
        /* BV may carry a (ignored) value */
        if (nt == 3 || (nt == 4 && !strcmp(ty, "BV"))) { sname = t[1]; cname = t[2]; }
        else if (nt == 2) { sname = ""; cname = t[1]; }
        else return fail(P, MVG_EPARSE, "bound %s takes no value", ty);
    } else {
        if (nt == 4) { sname = t[1]; cname = t[2]; val = t[3]; }
        else if (nt == 3) { sname = ""; cname = t[1]; val = t[2]; }
        else return fail(P, MVG_EPARSE, "bound %s needs a value", ty);
        if (!parse_num(val, &v)) return fail(P, MVG_EPARSE, "bad bound value '%s'", val);
    }
    if (!P->have_bnd_set) { snprintf(P->bnd_set, sizeof P->bnd_set, "%s", sname); P->have_bnd_set = 1; }
    else if (strcmp(P->bnd_set, sname) != 0) return MVG_OK;
    col = map_find(P, &P->colmap, cname);
    if (col < 0) return fail(P, MVG_EPARSE, "unknown column '%s'", cname);
    lo = (double *)P->clo.p + col;
    up = (double *)P->cup.p + col;
    if (!strcmp(ty, "UP") || !strcmp(ty, "UI")) {
        if (v < 0 && *lo == 0) *lo = -HUGE_VAL;
        *up = v;
    } else if (!strcmp(ty, "LO") || !strcmp(ty, "LI")) *lo = v;
    else if (!strcmp(ty, "FX")) {
        if (v == HUGE_VAL || v == -HUGE_VAL) return fail(P, MVG_EPARSE, "infinite fixed value");
        *lo = *up = v;
    }
    else if (!strcmp(ty, "FR")) { *lo = -HUGE_VAL; *up = HUGE_VAL; }
    else if (!strcmp(ty, "MI")) *lo = -HUGE_VAL;
    else if (!strcmp(ty, "PL")) *up = HUGE_VAL;
    else if (!strcmp(ty, "BV")) { *lo = 0; *up = 1; }
    else return fail(P, MVG_EPARSE, "unknown bound type '%s'", t[0]);
    return MVG_OK;
}

static void parser_free(parser *P)
{
    free(P->names.p);
    free(P->rowmap.off); free(P->rowmap.val);
    free(P->colmap.off); free(P->colmap.val);
    free(P->rtype.p); free(P->rname.p); free(P->cname.p); free(P->trips.p);
    free(P->rhs.p); free(P->rng.p); free(P->hasrng.p); free(P->clo.p); free(P->cup.p);
}

static mvg_real to_real(double v)
{
    if (v == HUGE_VAL) return MVG_LP_INF;
    if (v == -HUGE_VAL) return -MVG_LP_INF;
    return (mvg_real)v;
}

/* Build the dense problem from the parsed pieces. */
static mvg_status build(parser *P, mvg_mps *out)
{
    int nall = (int)P->rtype.n, n = (int)P->cname.n, m = 0, i, j;
    const char *rt = P->rtype.p;
    int *map;
    size_t k, poolsz;
    char *q;
    if (P->obj < 0) return fail(P, MVG_EPARSE, "no objective (N) row");
    for (i = 0; i < nall; i++) m += rt[i] != 'N';
    /* The problem is read dense (m x n) for mvg_lp_solve's dense simplex:
     * say what it would take and refuse it before allocating when the
     * solver cannot hold it (issue 19 item 16: 50 000 x 50 000 asked for
     * 20 GB) */
    {
        size_t need = mvg_lp_workspace(m, n);
        if (need == MVG_WS_INVALID || need == SIZE_MAX) {
            if (P->err && P->errlen)
                snprintf(P->err, P->errlen,
                         "%s: %d rows x %d columns: the dense matrix alone is %.3g GB, beyond what "
                         "mvg_lp_solve's dense simplex holds (rows x columns at most 2^31 - 1); "
                         "refused before allocating (MVG_ENOMEM)",
                         P->src, m, n, (double)m * (double)n * (double)sizeof(mvg_real) / 1e9);
            return MVG_ENOMEM;
        }
    }
    m = 0;
    map = malloc(((size_t)nall + 1) * sizeof *map);
    if (!map) return MVG_EIO;
    for (i = 0; i < nall; i++) map[i] = rt[i] == 'N' ? -1 : m++;
    out->A = calloc((size_t)m * (size_t)n + 1, sizeof(mvg_real));
    out->c = calloc((size_t)n + 1, sizeof(mvg_real));
    out->row_lo = malloc(((size_t)m + 1) * sizeof(mvg_real));
    out->row_up = malloc(((size_t)m + 1) * sizeof(mvg_real));
    out->col_lo = malloc(((size_t)n + 1) * sizeof(mvg_real));
    out->col_up = malloc(((size_t)n + 1) * sizeof(mvg_real));
    out->row_names = malloc(((size_t)m + 1) * sizeof(char *));
    out->col_names = malloc(((size_t)n + 1) * sizeof(char *));
    poolsz = P->names.n + 1;
    out->pool = malloc(poolsz);
    if (!out->A || !out->c || !out->row_lo || !out->row_up || !out->col_lo ||
        !out->col_up || !out->row_names || !out->col_names || !out->pool) {
        free(map);
        return MVG_EIO;
    }
    memcpy(out->pool, P->names.p ? P->names.p : "", P->names.n);
    out->pool[poolsz - 1] = 0;
    q = out->pool;
    for (k = 0; k < P->trips.n; k++) {
        const trip *t = (const trip *)P->trips.p + k;
        if (t->row == P->obj) out->c[t->col] += (mvg_real)t->v;
        else if (map[t->row] >= 0)
            out->A[(size_t)map[t->row] * (size_t)n + (size_t)t->col] += (mvg_real)t->v;
    }
    for (i = 0; i < nall; i++) {
        int r = map[i];
        double b = ((double *)P->rhs.p)[i], R = ((double *)P->rng.p)[i], lo, up;
        double aR = R < 0 ? -R : R;
        if (r < 0) continue;
        out->row_names[r] = q + ((size_t *)P->rname.p)[i];
        if (rt[i] == 'L') { lo = -HUGE_VAL; up = b; if (((char *)P->hasrng.p)[i]) lo = b - aR; }
        else if (rt[i] == 'G') { lo = b; up = HUGE_VAL; if (((char *)P->hasrng.p)[i]) up = b + aR; }
        else {
            lo = up = b;
            if (((char *)P->hasrng.p)[i]) { if (R > 0) up = b + aR; else lo = b - aR; }
        }
        out->row_lo[r] = to_real(lo);
        out->row_up[r] = to_real(up);
    }
    for (j = 0; j < n; j++) {
        double lo = ((double *)P->clo.p)[j], up = ((double *)P->cup.p)[j];
        out->col_names[j] = q + ((size_t *)P->cname.p)[j];
        out->col_lo[j] = to_real(lo);
        out->col_up[j] = to_real(up);
    }
    out->obj_name = q + ((size_t *)P->rname.p)[P->obj];
    free(map);
    out->lp.rows = m;
    out->lp.cols = n;
    out->lp.A = out->A;
    out->lp.lda = n > 0 ? n : 1;
    out->lp.c = out->c;
    out->lp.row_lo = out->row_lo;
    out->lp.row_up = out->row_up;
    out->lp.col_lo = out->col_lo;
    out->lp.col_up = out->col_up;
    out->lp.maximize = P->maximize;
    out->lp.obj_offset = (mvg_real)(-P->obj_rhs);
    return MVG_OK;
}

enum { S_NONE, S_NAME, S_ROWS, S_COLUMNS, S_RHS, S_RANGES, S_BOUNDS, S_OBJSENSE, S_END };

static mvg_status set_sense(parser *P, const char *w)
{
    if (!strcmp(w, "MAX") || !strcmp(w, "MAXIMIZE")) P->maximize = 1;
    else if (!strcmp(w, "MIN") || !strcmp(w, "MINIMIZE")) P->maximize = 0;
    else return fail(P, MVG_EPARSE, "OBJSENSE must be MIN or MAX, not '%s'", w);
    return MVG_OK;
}

static mvg_status parse_lines(parser *P, const char *text, size_t len, mvg_mps *out)
{
    size_t pos = 0;
    int sec = S_NONE;
    char buf[1024], store[6 * 64];
    char *tok[MAXTOK];
    mvg_status st;
    while (pos < len && sec != S_END) {
        size_t e = pos, k;
        int nt;
        while (e < len && text[e] != '\n') e++;
        P->line++;
        k = e - pos;
        if (k && text[pos + k - 1] == '\r') k--;
        if (k >= sizeof buf) return fail(P, MVG_EPARSE, "line longer than %d characters", (int)sizeof buf - 1);
        memcpy(buf, text + pos, k);
        buf[k] = 0;
        pos = e < len ? e + 1 : e;
        if (memchr(buf, 0, k)) return fail(P, MVG_EPARSE, "NUL byte in line");
        for (nt = 0; buf[nt] && isspace((unsigned char)buf[nt]); nt++) {}
        if (!buf[nt] || buf[0] == '*') continue;            /* blank / comment */
        if (!isspace((unsigned char)buf[0])) {              /* section header */
            char *w[MAXTOK];
            int nw = split_free(buf, w);
            if (nw < 1) return fail(P, MVG_EPARSE, "too many fields");
            if (!strcmp(w[0], "NAME")) {
                if (sec != S_NONE) return fail(P, MVG_EPARSE, "NAME after other sections");
                snprintf(out->name, sizeof out->name, "%s", nw > 1 ? w[1] : "");
                sec = S_NAME;
            } else if (!strcmp(w[0], "ROWS")) sec = S_ROWS;
            else if (!strcmp(w[0], "COLUMNS")) {
                if (sec != S_ROWS) return fail(P, MVG_EPARSE, "COLUMNS must follow ROWS");
                sec = S_COLUMNS;
            } else if (!strcmp(w[0], "RHS")) sec = S_RHS;
            else if (!strcmp(w[0], "RANGES")) sec = S_RANGES;
            else if (!strcmp(w[0], "BOUNDS")) sec = S_BOUNDS;
            else if (!strcmp(w[0], "OBJSENSE")) {
                sec = S_OBJSENSE;
                if (nw > 1 && (st = set_sense(P, w[1])) != MVG_OK) return st;
            } else if (!strcmp(w[0], "ENDATA")) sec = S_END;
            else return fail(P, MVG_EPARSE, "unknown section '%s'", w[0]);
            if (nw > 1 && sec != S_NAME && sec != S_OBJSENSE)
                return fail(P, MVG_EPARSE, "unexpected text after %s", w[0]);
            if (sec >= S_RHS && sec <= S_BOUNDS && P->rtype.n == 0)
                return fail(P, MVG_EPARSE, "%s before ROWS", w[0]);
            continue;
        }
        if (P->fmt == MVG_MPS_FIXED && sec != S_OBJSENSE) {
            nt = split_fixed(buf, tok, store);
            if (sec == S_ROWS) {                 /* type in field 1, name in 2 */
                if (nt > 2) return fail(P, MVG_EPARSE, "unexpected fields after row name");
            } else if (sec == S_COLUMNS || sec == S_RHS || sec == S_RANGES) {
                if (*tok[0]) return fail(P, MVG_EPARSE, "unexpected text in columns 2-3");
                memmove(tok, tok + 1, 5 * sizeof *tok);
                nt = nt > 0 ? nt - 1 : 0;
                if (sec == S_COLUMNS && nt >= 3 && !strcmp(tok[1], "'MARKER'")) continue;
            } else if (sec == S_BOUNDS) {
                if (nt > 4) return fail(P, MVG_EPARSE, "unexpected fields after bound value");
            }
        } else {
            nt = split_free(buf, tok);
            if (nt < 0) return fail(P, MVG_EPARSE, "too many fields");
        }
        switch (sec) {
        case S_ROWS: st = sec_rows(P, tok, nt); break;
        case S_COLUMNS: st = sec_columns(P, tok, nt); break;
        case S_RHS: st = sec_rhs(P, tok, nt, 0); break;
        case S_RANGES: st = sec_rhs(P, tok, nt, 1); break;
        case S_BOUNDS: st = sec_bounds(P, tok, nt); break;
        case S_OBJSENSE:
            if (nt != 1) return fail(P, MVG_EPARSE, "OBJSENSE takes one word");
            st = set_sense(P, tok[0]);
            break;
        default:
            return fail(P, MVG_EPARSE, "data line outside a section");
        }
        if (P->oom) return fail(P, MVG_EIO, "out of memory");
        if (st != MVG_OK) return st;
    }
    if (sec != S_END) { P->line++; return fail(P, MVG_EPARSE, "missing ENDATA"); }
    st = build(P, out);
    if (st == MVG_EIO) return fail(P, MVG_EIO, "out of memory");
    return st;
}

void mvg_mps_free(mvg_mps *m)
{
    if (!m) return;
    free(m->A); free(m->c); free(m->row_lo); free(m->row_up);
    free(m->col_lo); free(m->col_up); free(m->row_names); free(m->col_names);
    free(m->pool);
    memset(m, 0, sizeof *m);
}

mvg_status mvg_mps_parse(const char *text, size_t len, const char *src,
                         mvg_mps_format fmt, mvg_mps *out, char *err, size_t errlen)
{
    parser P;
    mvg_status st;
    if (!out) return MVG_EINVAL;
    memset(out, 0, sizeof *out);
    if (!text && len) return MVG_EINVAL;
    if (fmt != MVG_MPS_FREE && fmt != MVG_MPS_FIXED) return MVG_EINVAL;
    if (err && errlen) err[0] = 0;
    memset(&P, 0, sizeof P);
    P.src = src ? src : "<mps>";
    P.err = err; P.errlen = errlen; P.fmt = fmt;
    P.obj = -1; P.last_col = -1;
    P.rtype.elem = 1; P.hasrng.elem = 1;
    P.rname.elem = P.cname.elem = sizeof(size_t);
    P.trips.elem = sizeof(trip);
    P.rhs.elem = P.rng.elem = P.clo.elem = P.cup.elem = sizeof(double);
    st = parse_lines(&P, text ? text : "", len, out);
    parser_free(&P);
    if (st != MVG_OK) mvg_mps_free(out);
    return st;
}

mvg_status mvg_mps_read(const char *path, mvg_mps_format fmt, mvg_mps *out,
                        char *err, size_t errlen)
{
    FILE *f;
    char *text = NULL;
    size_t n = 0, cap = 0;
    mvg_status st;
    if (!path || !out) return MVG_EINVAL;
    memset(out, 0, sizeof *out);
    f = fopen(path, "rb");
    if (!f) {
        if (err && errlen) snprintf(err, errlen, "%s: cannot open", path);
        return MVG_EIO;
    }
    for (;;) {
        size_t got;
        if (n == cap) {
            char *q;
            cap = cap ? 2 * cap : 65536;
            q = realloc(text, cap);
            if (!q) {
                free(text); fclose(f);
                if (err && errlen) snprintf(err, errlen, "%s: out of memory", path);
                return MVG_EIO;
            }
            text = q;
        }
        got = fread(text + n, 1, cap - n, f);
        n += got;
        if (got == 0) break;
    }
    if (ferror(f)) {
        free(text); fclose(f);
        if (err && errlen) snprintf(err, errlen, "%s: read error", path);
        return MVG_EIO;
    }
    fclose(f);
    st = mvg_mps_parse(text, n, path, fmt, out, err, errlen);
    free(text);
    return st;
}

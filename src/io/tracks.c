/* src/io/tracks.c - mvg text tracks and the Oxford nview-corners layout
 * (mvg/tracks_io.h).  The only track code allowed stdio and malloc. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <ctype.h>
#include <math.h>
#include "mvg/tracks_io.h"

#define TIO_LINE 8192

typedef struct tio_err {
    char *buf;
    size_t len;
} tio_err;

static void tio_msg(tio_err *e, const char *file, long line, const char *fmt,
                    const char *a, long n)
{
    char what[512];
    if (!e->buf || e->len == 0) return;
    snprintf(what, sizeof what, fmt, a ? a : "", n);
    if (line > 0) snprintf(e->buf, e->len, "%s:%ld: %s", file, line, what);
    else snprintf(e->buf, e->len, "%s: %s", file, what);
}

static FILE *tio_open_read(const char *path)
{
    if (strcmp(path, "-") == 0) return stdin;
    return fopen(path, "r");
}

static void tio_close(FILE *f)
{
    if (f && f != stdin && f != stdout) fclose(f);
}

/* Next physical line into buf, its comment ('#' to the end) stripped and
 * skipped whatever its length; *lineno counts physical lines, so a failure
 * names the line it is on.  Returns 1 = got one, 0 = end of file,
 * TIO_ERR_READ (the stream's error: a directory, an unreadable file),
 * TIO_ERR_LONG (more than len - 1 characters before any comment),
 * TIO_ERR_NUL (a NUL byte outside a comment).  A last line without its
 * newline is a line like any other, whatever its length up to len - 1. */
#define TIO_ERR_READ (-1)
#define TIO_ERR_LONG (-2)
#define TIO_ERR_NUL (-3)
static int tio_getline(FILE *f, char *buf, size_t len, long *lineno)
{
    size_t n = 0;
    int c, got = 0, comment = 0, over = 0, nul = 0;
    while ((c = getc(f)) != EOF) {
        got = 1;
        if (c == '\n') break;
        if (comment) continue;
        if (c == '#') { comment = 1; continue; }
        if (c == '\0') nul = 1;
        if (n + 1 < len) buf[n++] = (char)c;
        else over = 1;
    }
    if (c == EOF && ferror(f)) return TIO_ERR_READ;
    if (!got) return 0;
    buf[n] = '\0';
    (*lineno)++;
    if (nul) return TIO_ERR_NUL;
    if (over) return TIO_ERR_LONG;
    return 1;
}

/* The message and status for a failed tio_getline (r < 0) at line lineno. */
static mvg_status tio_line_error(tio_err *e, const char *path, long lineno, int r)
{
    if (r == TIO_ERR_LONG) {
        tio_msg(e, path, lineno, "line longer than %s%ld characters (a comment may be longer)",
                NULL, (long)(TIO_LINE - 1));
        return MVG_EPARSE;
    }
    if (r == TIO_ERR_NUL) {
        tio_msg(e, path, lineno, "NUL byte in line%s", NULL, 0);
        return MVG_EPARSE;
    }
    tio_msg(e, path, 0, "read error: %s", strerror(errno), 0);
    return MVG_EIO;
}

static int tio_blank(const char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') s++;
    return *s == '\0';
}

/* parse a long from *p, advancing; 1 on success */
static int tio_long(char **p, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(*p, &end, 10);
    if (end == *p || errno) return 0;
    if (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n') return 0;
    *p = end;
    return 1;
}

/* parse a double; an underflow (a subnormal or a value below them, such as
 * the 4.9e-324 the writer emits for the smallest subnormal) is the
 * correctly rounded value strtod returns, so it is kept: the round trip of
 * mvg_tracks_write is exact.  Overflow (+-HUGE_VAL) is refused. */
static int tio_double(char **p, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(*p, &end);
    if (end == *p || (errno == ERANGE && !(fabs(*v) < HUGE_VAL))) return 0;
    if (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n') return 0;
    *p = end;
    return 1;
}

static void tio_empty(mvg_tracks *t)
{
    t->n_views = 0;
    t->n_tracks = 0;
    t->n_obs = 0;
    t->obs = NULL;
}

void mvg_tracks_free(mvg_tracks *t)
{
    if (!t) return;
    free(t->obs);
    tio_empty(t);
}

/* push one observation, growing the array */
static int tio_push(mvg_obs **obs, int *n, int *cap, int view, int track,
                    double x, double y)
{
    if (*n == *cap) {
        int nc = *cap ? 2 * *cap : 1024;
        mvg_obs *o;
        if (nc < *cap) return 0;
        o = (mvg_obs *)realloc(*obs, (size_t)nc * sizeof **obs);
        if (!o) return 0;
        *obs = o;
        *cap = nc;
    }
    (*obs)[*n].view = view;
    (*obs)[*n].track = track;
    (*obs)[*n].x = (mvg_real)x;
    (*obs)[*n].y = (mvg_real)y;
    (*n)++;
    return 1;
}

/* Duplicate (view, track) check after reading; *which gets the index of
 * the duplicate observation. */
static mvg_status tio_check_dups(const mvg_tracks *t, int *which)
{
    size_t need = mvg_tracks_validate_workspace(t->n_views, t->n_tracks, t->n_obs);
    void *buf;
    mvg_arena a;
    mvg_tracks_info info;
    mvg_status st;
    *which = -1;
    if (need == 0) return MVG_EINVAL;            /* negative counts */
    if (need == SIZE_MAX) return MVG_ENOMEM;
    buf = malloc(need + MVG_ALIGN - 1);      /* malloc may align to less than MVG_ALIGN */
    if (!buf) return MVG_ENOMEM;
    mvg_arena_init(&a, buf, need + MVG_ALIGN - 1);
    st = mvg_tracks_validate(t, &info, &a);
    free(buf);
    if (st == MVG_EINVAL) *which = info.dup_obs >= 0 ? info.dup_obs : info.bad_obs;
    return st;
}

/* Every declared view must have an observation (a view with no tracks is
 * malformed input), and more tracks than observations means tracks with
 * none.  Both are refused here, before anything is sized from the header's
 * counts (a two-line header may declare a billion of each). */
static mvg_status tio_check_counts(tio_err *e, const char *path, long nv, long nt,
                                   const mvg_obs *obs, int n)
{
    unsigned char *seen;
    long v;
    int k;
    if (nv > n) {
        tio_msg(e, path, 0, "%s%ld views declared but fewer observations (a view with no tracks)",
                NULL, nv);
        return MVG_EPARSE;
    }
    if (nt > n) {
        tio_msg(e, path, 0, "%s%ld tracks declared but fewer observations (tracks without observations)",
                NULL, nt);
        return MVG_EPARSE;
    }
    seen = (unsigned char *)calloc((size_t)nv + 1, 1);
    if (!seen) return MVG_ENOMEM;
    for (k = 0; k < n; k++) seen[obs[k].view] = 1;
    for (v = 0; v < nv && seen[v]; v++) {}
    free(seen);
    if (v < nv) {
        tio_msg(e, path, 0, "view %s%ld has no tracks", NULL, v);
        return MVG_EPARSE;
    }
    return MVG_OK;
}

mvg_status mvg_tracks_read(const char *path, mvg_tracks *out, char *err, size_t errlen)
{
    tio_err e;
    FILE *f;
    char line[TIO_LINE];
    long lineno = 0, *lines = NULL;
    int state = 0, n = 0, cap = 0, lcap = 0, r, which;
    long nv = -1, nt = -1;
    mvg_obs *obs = NULL;
    mvg_status st = MVG_OK;
    mvg_tracks t;

    e.buf = err;
    e.len = errlen;
    if (err && errlen) err[0] = '\0';
    if (!path || !out) return MVG_EINVAL;
    tio_empty(out);
    f = tio_open_read(path);
    if (!f) {
        tio_msg(&e, path, 0, "cannot open: %s", strerror(errno), 0);
        return MVG_EIO;
    }
    while ((r = tio_getline(f, line, sizeof line, &lineno)) == 1) {
        char *p = line;
        long a = 0, b;
        double x, y;
        if (tio_blank(line)) continue;
        if (state == 0) {
            while (*p == ' ' || *p == '\t') p++;
            if (strncmp(p, "mvg-tracks", 10) != 0 || (p[10] != ' ' && p[10] != '\t') ||
                (p += 10, !tio_long(&p, &a)) || !tio_blank(p)) {
                tio_msg(&e, path, lineno, "expected \"mvg-tracks 1\" (not an mvg track file)%s", NULL, 0);
                st = MVG_EPARSE;
                break;
            }
            if (a != 1) {
                tio_msg(&e, path, lineno, "unsupported mvg-tracks version %s%ld", NULL, a);
                st = MVG_EPARSE;
                break;
            }
            state = 1;
            continue;
        }
        if (state == 1 || state == 2) {
            const char *want = state == 1 ? "views" : "tracks";
            long lim = 0x3fffffffL;
            size_t nw = strlen(want);
            /* the line's first word is want (what sscanf "%31s" and a
             * strcmp said, without scanf: it is most of the WASM module's
             * libc, issue 22) */
            while (isspace((unsigned char)*p)) p++;
            if (strncmp(p, want, nw) != 0 || (p[nw] && !isspace((unsigned char)p[nw]))) {
                tio_msg(&e, path, lineno, "expected \"%s N\"", want, 0);
                st = MVG_EPARSE;
                break;
            }
            p += nw;
            if (!tio_long(&p, &a) || a < 0 || a > lim || !tio_blank(p)) {
                tio_msg(&e, path, lineno, "bad count after \"%s\"", want, 0);
                st = MVG_EPARSE;
                break;
            }
            if (state == 1) nv = a;
            else nt = a;
            state++;
            continue;
        }
        if (!tio_long(&p, &a) || !tio_long(&p, &b) || !tio_double(&p, &x) ||
            !tio_double(&p, &y) || !tio_blank(p)) {
            tio_msg(&e, path, lineno, "expected \"view track x y\"%s", NULL, 0);
            st = MVG_EPARSE;
            break;
        }
        if (a < 0 || a >= nv) {
            tio_msg(&e, path, lineno, "view %s%ld out of range", NULL, a);
            st = MVG_EPARSE;
            break;
        }
        if (b < 0 || b >= nt) {
            tio_msg(&e, path, lineno, "track %s%ld out of range", NULL, b);
            st = MVG_EPARSE;
            break;
        }
        if (!isfinite((mvg_real)x) || !isfinite((mvg_real)y)) {
            tio_msg(&e, path, lineno, "non-finite coordinate%s", NULL, 0);
            st = MVG_EPARSE;
            break;
        }
        if (n == lcap) {
            int nc = lcap ? 2 * lcap : 1024;
            long *l2 = (long *)realloc(lines, (size_t)nc * sizeof *lines);
            if (!l2) { st = MVG_ENOMEM; break; }
            lines = l2;
            lcap = nc;
        }
        lines[n] = lineno;
        if (!tio_push(&obs, &n, &cap, (int)a, (int)b, x, y)) { st = MVG_ENOMEM; break; }
    }
    if (st == MVG_OK && r < 0) st = tio_line_error(&e, path, lineno, r);
    if (st == MVG_OK && state < 3) {
        tio_msg(&e, path, 0, state == 0 ? "empty file (no \"mvg-tracks 1\" header)%s"
                                          : "truncated header (missing views/tracks)%s",
                NULL, 0);
        st = MVG_EPARSE;
    }
    tio_close(f);
    if (st == MVG_OK) st = tio_check_counts(&e, path, nv, nt, obs, n);
    if (st == MVG_ENOMEM) tio_msg(&e, path, 0, "out of memory%s", NULL, 0);
    if (st == MVG_OK) {
        t.n_views = (int)nv;
        t.n_tracks = (int)nt;
        t.n_obs = n;
        t.obs = obs;
        st = tio_check_dups(&t, &which);
        if (st == MVG_EINVAL) {
            tio_msg(&e, path, lines[which], "(view, track) pair listed twice%s", NULL, 0);
            st = MVG_EPARSE;
        } else if (st == MVG_ENOMEM) {
            tio_msg(&e, path, 0, "out of memory%s", NULL, 0);
        }
    }
    free(lines);
    if (st != MVG_OK) {
        free(obs);
        return st;
    }
    *out = t;
    return MVG_OK;
}

/* NAME of NAME.nview-corners into buf[len]: 1; 0 when the suffix is
 * missing; -1 when NAME does not fit */
static int tio_oxford_base(const char *path, char *buf, size_t len)
{
    static const char suf[] = ".nview-corners";
    size_t n = strlen(path), s = sizeof suf - 1;
    if (n <= s || strcmp(path + n - s, suf) != 0) return 0;
    if (n - s + 1 > len) return -1;
    memcpy(buf, path, n - s);
    buf[n - s] = '\0';
    return 1;
}

/* NAME.NNN.corners, view j's corner file, into buf[len]; 0 when it does
 * not fit (j < 1000: every view's name has the same length) */
static int tio_corner_path(char *buf, size_t len, const char *base, int j)
{
    int n = snprintf(buf, len, "%s.%03d.corners", base, j);
    return n >= 0 && (size_t)n < len;
}

/* the message for a path too long for its corner files' names: the path
 * itself cut to its first 60 characters, so the reason fits the buffer */
static void tio_too_long(tio_err *e, const char *path, size_t max)
{
    if (!e->buf || e->len == 0) return;
    snprintf(e->buf, e->len, "%.60s...: path too long (the corner files' names must be under %lu characters)",
             path, (unsigned long)max);
}

/* read "x y" lines of a corner file; *xy malloc'ed (2 per corner) */
static mvg_status tio_read_corners(const char *path, double **xy, long *count, tio_err *e)
{
    FILE *f = fopen(path, "r");
    char line[TIO_LINE];
    long lineno = 0, n = 0, cap = 0;
    double *v = NULL;
    int r;
    *xy = NULL;
    *count = 0;
    if (!f) {
        tio_msg(e, path, 0, "cannot open corner file: %s", strerror(errno), 0);
        return MVG_EIO;
    }
    while ((r = tio_getline(f, line, sizeof line, &lineno)) == 1) {
        char *p = line;
        double x, y;
        if (tio_blank(line)) {
            /* keep indices aligned with lines: a blank line is an error */
            tio_msg(e, path, lineno, "blank line in corner file%s", NULL, 0);
            free(v);
            fclose(f);
            return MVG_EPARSE;
        }
        if (!tio_double(&p, &x) || !tio_double(&p, &y) || !tio_blank(p) ||
            !isfinite((mvg_real)x) || !isfinite((mvg_real)y)) {
            tio_msg(e, path, lineno, "expected \"x y\" (two finite numbers)%s", NULL, 0);
            free(v);
            fclose(f);
            return MVG_EPARSE;
        }
        if (n == cap) {
            long nc = cap ? 2 * cap : 1024;
            double *v2 = (double *)realloc(v, (size_t)nc * 2 * sizeof *v);
            if (!v2) {
                free(v);
                fclose(f);
                tio_msg(e, path, 0, "out of memory%s", NULL, 0);
                return MVG_ENOMEM;
            }
            v = v2;
            cap = nc;
        }
        v[2 * n] = x;
        v[2 * n + 1] = y;
        n++;
    }
    fclose(f);
    if (r < 0) {
        free(v);
        return tio_line_error(e, path, lineno, r);
    }
    *xy = v;
    *count = n;
    return MVG_OK;
}

mvg_status mvg_tracks_read_oxford(const char *nview_path, mvg_tracks *out,
                                  char *err, size_t errlen)
{
    tio_err e;
    FILE *f;
    char base[4096], cpath[4096], line[TIO_LINE];
    long lineno = 0;
    int r, nv = -1, nt = 0, n = 0, cap = 0, j, rcap = 0;
    int row[1000];            /* one row of corner indices, -1 missing */
    int *idx = NULL;          /* nt x nv corner indices */
    long *rowline = NULL;     /* line number of each row */
    double **xy = NULL;
    long *ncorner = NULL;
    mvg_obs *obs = NULL;
    mvg_status st = MVG_OK;

    e.buf = err;
    e.len = errlen;
    if (err && errlen) err[0] = '\0';
    if (!nview_path || !out) return MVG_EINVAL;
    tio_empty(out);
    r = tio_oxford_base(nview_path, base, sizeof base);
    if (r == 0) {
        tio_msg(&e, nview_path, 0, "name must end in \".nview-corners\"%s", NULL, 0);
        return MVG_EINVAL;
    }
    if (r < 0 || !tio_corner_path(cpath, sizeof cpath, base, 0)) {
        tio_too_long(&e, nview_path, sizeof cpath);
        return MVG_EINVAL;
    }
    f = fopen(nview_path, "r");
    if (!f) {
        tio_msg(&e, nview_path, 0, "cannot open: %s", strerror(errno), 0);
        return MVG_EIO;
    }
    while ((r = tio_getline(f, line, sizeof line, &lineno)) == 1) {
        char *p = line;
        int cols = 0;
        if (tio_blank(line)) continue;
        for (;;) {
            long v;
            while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
            if (!*p) break;
            if (*p == '*' && (p[1] == '\0' || p[1] == ' ' || p[1] == '\t' ||
                              p[1] == '\r' || p[1] == '\n')) {
                v = -1;
                p++;
            } else if (!tio_long(&p, &v) || v < -1 || v > 0x3fffffffL) {
                tio_msg(&e, nview_path, lineno, "field %s%ld: expected a corner index or '*'",
                        NULL, cols + 1);
                st = MVG_EPARSE;
                break;
            }
            if (cols >= (nv >= 0 ? nv : 999)) {
                tio_msg(&e, nview_path, lineno, "too many columns (first row has %s%ld; at most 999)",
                        NULL, nv >= 0 ? nv : 999);
                st = MVG_EPARSE;
                break;
            }
            row[cols++] = (int)v;
        }
        if (st != MVG_OK) break;
        if (nv < 0) nv = cols;
        if (cols != nv) {
            tio_msg(&e, nview_path, lineno, "row has fewer columns than the first row's %s%ld",
                    NULL, nv);
            st = MVG_EPARSE;
            break;
        }
        if (nt == rcap) {
            int nc = rcap ? 2 * rcap : 1024;
            int *i2 = (int *)realloc(idx, (size_t)nc * (size_t)nv * sizeof *idx);
            long *l2;
            if (!i2) { st = MVG_ENOMEM; break; }
            idx = i2;
            l2 = (long *)realloc(rowline, (size_t)nc * sizeof *rowline);
            if (!l2) { st = MVG_ENOMEM; break; }
            rowline = l2;
            rcap = nc;
        }
        memcpy(idx + (size_t)nt * (size_t)nv, row, (size_t)nv * sizeof *idx);
        rowline[nt] = lineno;
        nt++;
    }
    fclose(f);
    if (st == MVG_OK && r < 0) st = tio_line_error(&e, nview_path, lineno, r);
    if (st == MVG_OK && nv <= 0) {
        tio_msg(&e, nview_path, 0, "no tracks in file%s", NULL, 0);
        st = MVG_EPARSE;
    }
    if (st == MVG_OK) {
        xy = (double **)calloc((size_t)nv, sizeof *xy);
        ncorner = (long *)calloc((size_t)nv, sizeof *ncorner);
        if (!xy || !ncorner) st = MVG_ENOMEM;
    }
    for (j = 0; st == MVG_OK && j < nv; j++) {
        if (!tio_corner_path(cpath, sizeof cpath, base, j)) {
            tio_too_long(&e, nview_path, sizeof cpath);
            st = MVG_EINVAL;
            break;
        }
        st = tio_read_corners(cpath, &xy[j], &ncorner[j], &e);
    }
    if (st == MVG_OK) {
        int k;
        for (k = 0; st == MVG_OK && k < nt; k++)
            for (j = 0; j < nv; j++) {
                int c = idx[(size_t)k * (size_t)nv + (size_t)j];
                if (c < 0) continue;
                if (c >= ncorner[j]) {
                    char msg[64];
                    snprintf(msg, sizeof msg, "%03d.corners", j);
                    tio_msg(&e, nview_path, rowline[k],
                            "corner index out of range for %s (it has %ld lines)", msg,
                            ncorner[j]);
                    st = MVG_EPARSE;
                    break;
                }
                if (!tio_push(&obs, &n, &cap, j, k, xy[j][2 * c], xy[j][2 * c + 1])) {
                    st = MVG_ENOMEM;
                    break;
                }
            }
    }
    if (st == MVG_ENOMEM) tio_msg(&e, nview_path, 0, "out of memory%s", NULL, 0);
    if (xy)
        for (j = 0; j < nv; j++) free(xy[j]);
    free(xy);
    free(ncorner);
    free(idx);
    free(rowline);
    if (st != MVG_OK) {
        free(obs);
        return st;
    }
    out->n_views = nv;
    out->n_tracks = nt;
    out->n_obs = n;
    out->obs = obs;
    return MVG_OK;
}

mvg_status mvg_tracks_load(const char *path, mvg_tracks *out, char *err, size_t errlen)
{
    if (!path || !out) return MVG_EINVAL;
    if (strlen(path) > 14 && strcmp(path + strlen(path) - 14, ".nview-corners") == 0)
        return mvg_tracks_read_oxford(path, out, err, errlen);
    return mvg_tracks_read(path, out, err, errlen);
}

mvg_status mvg_tracks_write(const char *path, const mvg_tracks *t, char *err, size_t errlen)
{
    tio_err e;
    FILE *f;
    int k, ok;
    e.buf = err;
    e.len = errlen;
    if (err && errlen) err[0] = '\0';
    if (!path || !t || t->n_views < 0 || t->n_tracks < 0 || t->n_obs < 0 ||
        (t->n_obs > 0 && !t->obs))
        return MVG_EINVAL;
    for (k = 0; k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
        if (o->view < 0 || o->view >= t->n_views || o->track < 0 ||
            o->track >= t->n_tracks || !isfinite(o->x) || !isfinite(o->y)) {
            tio_msg(&e, path, 0, "observation %s%ld is invalid (index or coordinate)", NULL, k);
            return MVG_EINVAL;
        }
    }
    f = strcmp(path, "-") == 0 ? stdout : fopen(path, "w");
    if (!f) {
        tio_msg(&e, path, 0, "cannot open for writing: %s", strerror(errno), 0);
        return MVG_EIO;
    }
    ok = fprintf(f, "mvg-tracks 1\n# view track x y\nviews %d\ntracks %d\n",
                 t->n_views, t->n_tracks) > 0;
    for (k = 0; ok && k < t->n_obs; k++) {
        const mvg_obs *o = &t->obs[k];
#ifdef MVG_REAL_FLOAT
        ok = fprintf(f, "%d %d %.9g %.9g\n", o->view, o->track, (double)o->x, (double)o->y) > 0;
#else
        ok = fprintf(f, "%d %d %.17g %.17g\n", o->view, o->track, o->x, o->y) > 0;
#endif
    }
    if (fflush(f) != 0) ok = 0;
    if (f != stdout && fclose(f) != 0) ok = 0;
    if (!ok) {
        tio_msg(&e, path, 0, "write failed%s", NULL, 0);
        return MVG_EIO;
    }
    return MVG_OK;
}

/* src/io/bal.c - BAL problem reader (format: ../shared/data/bal/README.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "mvg/bal_io.h"

void mvg_bal_free(mvg_bal *b)
{
    if (!b) return;
    free(b->obs);
    free(b->x);
    memset(b, 0, sizeof *b);
}

/* Whole file into a NUL-terminated buffer, or NULL (*st set). */
static char *bal_slurp(const char *path, size_t *out_len, mvg_status *st)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (!f) { *st = MVG_EIO; return NULL; }
    for (;;) {
        size_t n;
        if (cap - len < 65536) {
            size_t ncap = cap ? 2 * cap : (size_t)1 << 20;
            char *nb = (char *)realloc(buf, ncap + 1);
            if (!nb) { free(buf); fclose(f); *st = MVG_ENOMEM; return NULL; }
            buf = nb;
            cap = ncap;
        }
        n = fread(buf + len, 1, cap - len, f);
        len += n;
        if (n == 0) break;
    }
    if (ferror(f)) { free(buf); fclose(f); *st = MVG_EIO; return NULL; }
    fclose(f);
    buf[len] = 0;
    *out_len = len;
    return buf;
}

/* a token ends at a separator or the end of the text ("1x" is no number) */
static int bal_sep(char c)
{
    return c == '\0' || c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

static int bal_num(char **p, double *v)
{
    char *end;
    *v = strtod(*p, &end);
    if (end == *p || !bal_sep(*end)) return 0;
    *p = end;
    return *v - *v == 0;       /* finite */
}

static int bal_int(char **p, long lo, long hi, int *v)
{
    char *end;
    long l = strtol(*p, &end, 10);
    if (end == *p || !bal_sep(*end) || l < lo || l > hi) return 0;
    *p = end;
    *v = (int)l;
    return 1;
}

/* "PATH:LINE: what" into err, LINE that of the first character at or after
 * p that is not a space (the token that failed); a NUL byte there is named
 * as such. */
static void bal_msg(char *err, size_t errlen, const char *path, const char *buf, size_t len,
                    const char *p, const char *what)
{
    const char *q, *p0 = p;
    long line = 1;
    char full[200];
    if (!err || errlen == 0) return;
    while (p < buf + len && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) p++;
    if (p >= buf + len) {           /* the file ends: the line it ends on */
        p = p0;
        while (p > buf && (p[-1] == '\n' || p[-1] == '\r') && p == buf + len) p--;
        snprintf(full, sizeof full, "unexpected end of file: %s", what);
        what = full;
    }
    for (q = buf; q < p; q++) line += *q == '\n';
    if (p < buf + len && *p == '\0') what = "NUL byte";
    snprintf(err, errlen, "%s:%ld: %s", path, line, what);
}

mvg_status mvg_bal_read(const char *path, mvg_bal *out)
{
    return mvg_bal_read_msg(path, out, NULL, 0);
}

mvg_status mvg_bal_read_msg(const char *path, mvg_bal *out, char *err, size_t errlen)
{
    mvg_status st = MVG_OK;
    char *buf, *p, what[160];
    mvg_bal b;
    size_t nx, i, len = 0;
    int k;
    if (err && errlen) err[0] = '\0';
    if (!out) return MVG_EINVAL;
    memset(out, 0, sizeof *out);
    if (!path) return MVG_EINVAL;
    buf = bal_slurp(path, &len, &st);
    if (!buf) {
        if (err && errlen)
            snprintf(err, errlen, "%s: %s", path,
                     st == MVG_ENOMEM ? "out of memory" : "cannot open or read the file");
        return st;
    }
    memset(&b, 0, sizeof b);
    p = buf;
    if (!bal_int(&p, 0, 100000000L, &b.n_cams) || !bal_int(&p, 0, 100000000L, &b.n_points) ||
        !bal_int(&p, 0, 1000000000L, &b.n_obs)) {
        bal_msg(err, errlen, path, buf, len, p,
                "expected the header \"cameras points observations\" (counts >= 0)");
        free(buf);
        return MVG_EPARSE;
    }
    nx = 9 * (size_t)b.n_cams + 3 * (size_t)b.n_points;
    /* Every number takes at least one character and one separator, so a file
     * of len bytes holds at most (len + 1) / 2 of them: reject declared counts
     * the file cannot contain before sizing anything from them. */
    if (4 * (size_t)b.n_obs + nx > (len + 1) / 2) {
        if (err && errlen)
            snprintf(err, errlen, "%s:1: the header declares more numbers than the file's %lu "
                     "bytes can hold", path, (unsigned long)len);
        free(buf);
        return MVG_EPARSE;
    }
    b.obs = (mvg_ba_obs *)malloc(sizeof(mvg_ba_obs) * (b.n_obs ? (size_t)b.n_obs : 1));
    b.x = (mvg_real *)malloc(sizeof(mvg_real) * (nx ? nx : 1));
    if (!b.obs || !b.x) {
        mvg_bal_free(&b);
        free(buf);
        if (err && errlen) snprintf(err, errlen, "%s: out of memory", path);
        return MVG_ENOMEM;
    }
    what[0] = '\0';
    for (k = 0; k < b.n_obs && st == MVG_OK; k++) {
        double u = 0, v = 0;
        const char *what_k = NULL;
        char *tok;
        tok = p;
        if (!bal_int(&p, 0, (long)b.n_cams - 1, &b.obs[k].cam)) what_k = "camera index";
        else if (tok = p, !bal_int(&p, 0, (long)b.n_points - 1, &b.obs[k].point))
            what_k = "point index";
        else if (tok = p, !bal_num(&p, &u)) what_k = "x";
        else if (tok = p, !bal_num(&p, &v)) what_k = "y";
        if (what_k) {
            snprintf(what, sizeof what, "observation %d: expected its %s (%s)", k, what_k,
                     what_k[0] == 'c' || what_k[0] == 'p' ? "an integer in range" : "a finite number");
            bal_msg(err, errlen, path, buf, len, tok, what);
            st = MVG_EPARSE;
        }
        b.obs[k].x[0] = (mvg_real)u;
        b.obs[k].x[1] = (mvg_real)v;
    }
    for (i = 0; i < nx && st == MVG_OK; i++) {
        double v = 0;
        char *tok = p;
        if (!bal_num(&p, &v)) {
            snprintf(what, sizeof what, "parameter %lu of %lu: expected a finite number",
                     (unsigned long)i, (unsigned long)nx);
            bal_msg(err, errlen, path, buf, len, tok, what);
            st = MVG_EPARSE;
        }
        b.x[i] = (mvg_real)v;
    }
    if (st == MVG_OK) {
        char *q = p;
        while (q < buf + len && bal_sep(*q) && *q != '\0') q++;
        if (q < buf + len) {
            bal_msg(err, errlen, path, buf, len, q, "unexpected text after the last parameter");
            st = MVG_EPARSE;
        }
    }
    free(buf);
    if (st != MVG_OK) { mvg_bal_free(&b); return st; }
    *out = b;
    return MVG_OK;
}

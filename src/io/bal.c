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

static int bal_num(char **p, double *v)
{
    char *end;
    *v = strtod(*p, &end);
    if (end == *p) return 0;
    *p = end;
    return *v - *v == 0;       /* finite */
}

static int bal_int(char **p, long lo, long hi, int *v)
{
    char *end;
    long l = strtol(*p, &end, 10);
    if (end == *p || l < lo || l > hi) return 0;
    *p = end;
    *v = (int)l;
    return 1;
}

mvg_status mvg_bal_read(const char *path, mvg_bal *out)
{
    mvg_status st = MVG_OK;
    char *buf, *p;
    mvg_bal b;
    size_t nx, i, len = 0;
    int k;
    if (!out) return MVG_EINVAL;
    memset(out, 0, sizeof *out);
    if (!path) return MVG_EINVAL;
    buf = bal_slurp(path, &len, &st);
    if (!buf) return st;
    memset(&b, 0, sizeof b);
    p = buf;
    if (!bal_int(&p, 0, 100000000L, &b.n_cams) || !bal_int(&p, 0, 100000000L, &b.n_points) ||
        !bal_int(&p, 0, 1000000000L, &b.n_obs)) {
        free(buf);
        return MVG_EPARSE;
    }
    nx = 9 * (size_t)b.n_cams + 3 * (size_t)b.n_points;
    /* Every number takes at least one character and one separator, so a file
     * of len bytes holds at most (len + 1) / 2 of them: reject declared counts
     * the file cannot contain before sizing anything from them. */
    if (4 * (size_t)b.n_obs + nx > (len + 1) / 2) {
        free(buf);
        return MVG_EPARSE;
    }
    b.obs = (mvg_ba_obs *)malloc(sizeof(mvg_ba_obs) * (b.n_obs ? (size_t)b.n_obs : 1));
    b.x = (mvg_real *)malloc(sizeof(mvg_real) * (nx ? nx : 1));
    if (!b.obs || !b.x) { mvg_bal_free(&b); free(buf); return MVG_ENOMEM; }
    for (k = 0; k < b.n_obs && st == MVG_OK; k++) {
        double u = 0, v = 0;
        if (!bal_int(&p, 0, (long)b.n_cams - 1, &b.obs[k].cam) ||
            !bal_int(&p, 0, (long)b.n_points - 1, &b.obs[k].point) ||
            !bal_num(&p, &u) || !bal_num(&p, &v))
            st = MVG_EPARSE;
        b.obs[k].x[0] = (mvg_real)u;
        b.obs[k].x[1] = (mvg_real)v;
    }
    for (i = 0; i < nx && st == MVG_OK; i++) {
        double v = 0;
        if (!bal_num(&p, &v)) st = MVG_EPARSE;
        b.x[i] = (mvg_real)v;
    }
    free(buf);
    if (st != MVG_OK) { mvg_bal_free(&b); return st; }
    *out = b;
    return MVG_OK;
}

/* tests/support/oxford.c - test-only Oxford house loader (stdio, malloc). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "oxford.h"

static int count_lines(FILE *f)
{
    int c, n = 0, last = '\n';
    while ((c = fgetc(f)) != EOF) {
        if (c == '\n') n++;
        last = c;
    }
    if (last != '\n') n++;
    rewind(f);
    return n;
}

static FILE *open_in(const char *dir, const char *name)
{
    char path[1024];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "r");
    if (!f) printf("oxford: cannot open %s\n", path);
    return f;
}

int tu_oxford_load(const char *dir, tu_oxford *o)
{
    FILE *f;
    char name[64];
    double *cx[TU_OXF_VIEWS] = {0};
    int nc[TU_OXF_VIEWS] = {0};
    int v, i, j, ok = -1;
    memset(o, 0, sizeof *o);
    o->nv = TU_OXF_VIEWS;
    for (v = 0; v < o->nv; v++) {
        snprintf(name, sizeof name, "house.%03d.P", v);
        if (!(f = open_in(dir, name))) goto out;
        for (i = 0; i < 12; i++) {
            double d;
            if (fscanf(f, "%lf", &d) != 1) { fclose(f); goto out; }
            o->P[12 * v + i] = (mvg_real)d;
        }
        fclose(f);
        snprintf(name, sizeof name, "house.%03d.corners", v);
        if (!(f = open_in(dir, name))) goto out;
        nc[v] = count_lines(f);
        cx[v] = (double *)malloc(sizeof(double) * 2 * (size_t)nc[v]);
        for (i = 0; i < nc[v]; i++)
            if (fscanf(f, "%lf %lf", &cx[v][2 * i], &cx[v][2 * i + 1]) != 2) break;
        nc[v] = i;
        fclose(f);
    }
    if (!(f = open_in(dir, "house.p3d"))) goto out;
    o->np = count_lines(f);
    o->X = (mvg_real *)malloc(sizeof(mvg_real) * 3 * (size_t)o->np);
    for (j = 0; j < o->np; j++) {
        double a, b, c;
        if (fscanf(f, "%lf %lf %lf", &a, &b, &c) != 3) break;
        o->X[3 * j] = (mvg_real)a; o->X[3 * j + 1] = (mvg_real)b; o->X[3 * j + 2] = (mvg_real)c;
    }
    o->np = j;
    fclose(f);
    if (!(f = open_in(dir, "house.nview-corners"))) goto out;
    o->x = (mvg_real *)calloc((size_t)o->np * o->nv * 2, sizeof(mvg_real));
    o->vis = (unsigned char *)calloc((size_t)o->np * o->nv, 1);
    for (j = 0; j < o->np; j++)
        for (v = 0; v < o->nv; v++) {
            char tok[32];
            int k;
            if (fscanf(f, "%31s", tok) != 1) { fclose(f); goto out; }
            if (tok[0] == '*') continue;
            k = atoi(tok);
            if (k < 0 || k >= nc[v]) { fclose(f); goto out; }
            o->vis[j * o->nv + v] = 1;
            o->x[2 * (j * o->nv + v)] = (mvg_real)cx[v][2 * k];
            o->x[2 * (j * o->nv + v) + 1] = (mvg_real)cx[v][2 * k + 1];
        }
    fclose(f);
    ok = 0;
out:
    for (v = 0; v < TU_OXF_VIEWS; v++) free(cx[v]);
    if (ok != 0) {
        printf("oxford: failed to load %s\n", dir);
        tu_oxford_free(o);
    }
    return ok;
}

void tu_oxford_free(tu_oxford *o)
{
    free(o->X);
    free(o->x);
    free(o->vis);
    o->X = o->x = NULL;
    o->vis = NULL;
}

/* tests/support/oxford.h - minimal test-only loader of the Oxford VGG model
 * house (../shared/data/oxford-house): cameras, points, corner tracks. */
#ifndef MVG_TU_OXFORD_H
#define MVG_TU_OXFORD_H
#include "mvg/core.h"

#define TU_OXF_VIEWS 10

typedef struct tu_oxford {
    int nv, np;                      /* 10 views, 672 points */
    mvg_real P[TU_OXF_VIEWS * 12];   /* house.00N.P */
    mvg_real *X;                     /* np x 3, house.p3d */
    mvg_real *x;                     /* np x nv x 2: point j in view v at x[2 (j nv + v)] */
    unsigned char *vis;              /* np x nv */
} tu_oxford;

/* 0 on success; -1 (with a message) if a file is missing or malformed. */
int tu_oxford_load(const char *dir, tu_oxford *o);
void tu_oxford_free(tu_oxford *o);

#endif

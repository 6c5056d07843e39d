/* src/io/json_priv.h - a small JSON reader for the io layer (private). */
#ifndef MVG_IO_JSON_PRIV_H
#define MVG_IO_JSON_PRIV_H
#include <stddef.h>

enum { MVG_JS_NULL, MVG_JS_BOOL, MVG_JS_NUM, MVG_JS_STR, MVG_JS_ARR, MVG_JS_OBJ };

typedef struct mvg_js {
    int type;
    int line;              /* line where the value starts (1-based) */
    double num;            /* NUM, BOOL (0/1) */
    char *str;             /* STR (NUL-terminated, unescaped) */
    int n;                 /* ARR / OBJ: number of items */
    struct mvg_js *items;  /* ARR / OBJ: items */
    char **keys;           /* OBJ: keys */
} mvg_js;

/* Parse text[0..len).  On success *out is the root value (release with
 * mvg__js_free) and 0 is returned; on failure nonzero, *out empty and
 * msg gets "LINE: what".  Depth is limited to 64. */
int mvg__js_parse(const char *text, size_t len, mvg_js *out, char *msg, size_t msglen);
void mvg__js_free(mvg_js *v);
/* Member of an object by key, or NULL. */
const mvg_js *mvg__js_get(const mvg_js *obj, const char *key);
#endif

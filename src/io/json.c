/* src/io/json.c - a small recursive-descent JSON reader (RFC 8259 subset:
 * \uXXXX escapes outside ASCII are replaced by '?'). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <math.h>
#include "json_priv.h"

typedef struct {
    const char *p, *end;
    int line;
    char *msg;
    size_t msglen;
    int failed;
} jp;

static int jfail(jp *s, const char *what)
{
    if (!s->failed) snprintf(s->msg, s->msglen, "%d: %s", s->line, what);
    s->failed = 1;
    return 1;
}

static void jws(jp *s)
{
    while (s->p < s->end && (*s->p == ' ' || *s->p == '\t' || *s->p == '\n' || *s->p == '\r')) {
        if (*s->p == '\n') s->line++;
        s->p++;
    }
}

static int jvalue(jp *s, mvg_js *v, int depth);

static int jstring(jp *s, char **out)
{
    const char *q;
    size_t n = 0;
    char *buf;
    s->p++; /* opening quote */
    for (q = s->p; q < s->end && *q != '"'; q++) {
        if (*q == '\\') q++;
        if (q < s->end && (unsigned char)*q < 0x20) return jfail(s, "control character in string");
        n++;
    }
    if (q >= s->end) return jfail(s, "unterminated string");
    buf = (char *)malloc(n + 1);
    if (!buf) return jfail(s, "out of memory");
    n = 0;
    while (*s->p != '"') {
        char c = *s->p++;
        if (c == '\\') {
            c = *s->p++;
            switch (c) {
            case 'n': c = '\n'; break;
            case 't': c = '\t'; break;
            case 'r': c = '\r'; break;
            case 'b': c = '\b'; break;
            case 'f': c = '\f'; break;
            case '"': case '\\': case '/': break;
            case 'u': {
                int k;
                unsigned code = 0;
                for (k = 0; k < 4; k++) {
                    char h = (s->p < s->end) ? *s->p : 0;
                    if (h >= '0' && h <= '9') code = code * 16 + (unsigned)(h - '0');
                    else if (h >= 'a' && h <= 'f') code = code * 16 + (unsigned)(h - 'a' + 10);
                    else if (h >= 'A' && h <= 'F') code = code * 16 + (unsigned)(h - 'A' + 10);
                    else { free(buf); return jfail(s, "bad \\u escape"); }
                    s->p++;
                }
                c = code < 0x80 ? (char)code : '?';
                break;
            }
            default: free(buf); return jfail(s, "bad escape in string");
            }
        }
        buf[n++] = c;
    }
    buf[n] = 0;
    s->p++; /* closing quote */
    *out = buf;
    return 0;
}

static int jnumber(jp *s, mvg_js *v)
{
    char tmp[64];
    size_t n = 0;
    char *endp;
    const char *q = s->p;
    /* (*q != 0: strchr would match the set's terminator, and a NUL byte
     * would read as the number 0) */
    while (q < s->end && *q != 0 && strchr("+-0123456789.eE", *q) != NULL && n < sizeof tmp - 1)
        tmp[n++] = *q++;
    tmp[n] = 0;
    if (n == 0) return jfail(s, "expected a value");
    if (q < s->end && *q != 0 && strchr("+-0123456789.eE", *q) != NULL)
        return jfail(s, "number longer than 63 characters");
    errno = 0;
    v->num = strtod(tmp, &endp);
    if (*endp != 0) return jfail(s, "malformed number");
    /* beyond the double range (1e999): refused, never read as Inf; an
     * underflow keeps strtod's correctly rounded value */
    if (errno == ERANGE && !(fabs(v->num) < HUGE_VAL)) return jfail(s, "number out of range");
    v->type = MVG_JS_NUM;
    s->p = q;
    return 0;
}

static int jlit(jp *s, const char *word)
{
    size_t n = strlen(word);
    if ((size_t)(s->end - s->p) < n || memcmp(s->p, word, n) != 0) return jfail(s, "expected a value");
    s->p += n;
    return 0;
}

static int jpush(jp *s, mvg_js *v, int *cap)
{
    if (v->n == *cap) {
        int nc = *cap ? 2 * *cap : 4;
        mvg_js *ni = (mvg_js *)realloc(v->items, (size_t)nc * sizeof *ni);
        if (!ni) return jfail(s, "out of memory");
        v->items = ni;
        if (v->type == MVG_JS_OBJ) {
            char **nk = (char **)realloc(v->keys, (size_t)nc * sizeof *nk);
            if (!nk) return jfail(s, "out of memory");
            v->keys = nk;
        }
        *cap = nc;
    }
    memset(&v->items[v->n], 0, sizeof v->items[0]);
    if (v->type == MVG_JS_OBJ) v->keys[v->n] = NULL;
    v->n++;
    return 0;
}

static int jvalue(jp *s, mvg_js *v, int depth)
{
    int cap = 0;
    memset(v, 0, sizeof *v);
    jws(s);
    v->line = s->line;
    if (depth > 64) return jfail(s, "nesting too deep");
    if (s->p >= s->end) return jfail(s, "unexpected end of input");
    switch (*s->p) {
    case '"':
        v->type = MVG_JS_STR;
        return jstring(s, &v->str);
    case 't': v->type = MVG_JS_BOOL; v->num = 1; return jlit(s, "true");
    case 'f': v->type = MVG_JS_BOOL; v->num = 0; return jlit(s, "false");
    case 'n': v->type = MVG_JS_NULL; return jlit(s, "null");
    case '[':
        v->type = MVG_JS_ARR;
        s->p++;
        jws(s);
        if (s->p < s->end && *s->p == ']') { s->p++; return 0; }
        for (;;) {
            if (jpush(s, v, &cap)) return 1;
            if (jvalue(s, &v->items[v->n - 1], depth + 1)) return 1;
            jws(s);
            if (s->p < s->end && *s->p == ',') { s->p++; continue; }
            if (s->p < s->end && *s->p == ']') { s->p++; return 0; }
            return jfail(s, "expected ',' or ']'");
        }
    case '{':
        v->type = MVG_JS_OBJ;
        s->p++;
        jws(s);
        if (s->p < s->end && *s->p == '}') { s->p++; return 0; }
        for (;;) {
            jws(s);
            if (s->p >= s->end || *s->p != '"') return jfail(s, "expected a string key");
            if (jpush(s, v, &cap)) return 1;
            if (jstring(s, &v->keys[v->n - 1])) return 1;
            jws(s);
            if (s->p >= s->end || *s->p != ':') return jfail(s, "expected ':'");
            s->p++;
            if (jvalue(s, &v->items[v->n - 1], depth + 1)) return 1;
            jws(s);
            if (s->p < s->end && *s->p == ',') { s->p++; continue; }
            if (s->p < s->end && *s->p == '}') { s->p++; return 0; }
            return jfail(s, "expected ',' or '}'");
        }
    default:
        return jnumber(s, v);
    }
}

void mvg__js_free(mvg_js *v)
{
    int i;
    if (!v) return;
    for (i = 0; i < v->n; i++) {
        mvg__js_free(&v->items[i]);
        if (v->keys) free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->str);
    memset(v, 0, sizeof *v);
}

int mvg__js_parse(const char *text, size_t len, mvg_js *out, char *msg, size_t msglen)
{
    jp s;
    char dummy[8];
    s.p = text;
    s.end = text + len;
    s.line = 1;
    s.msg = msg ? msg : dummy;
    s.msglen = msg ? msglen : sizeof dummy;
    s.failed = 0;
    if (!text || !out) return 1;
    if (jvalue(&s, out, 0)) { mvg__js_free(out); return 1; }
    jws(&s);
    if (s.p != s.end) { jfail(&s, "trailing characters after the JSON value"); mvg__js_free(out); return 1; }
    return 0;
}

const mvg_js *mvg__js_get(const mvg_js *obj, const char *key)
{
    int i;
    if (!obj || obj->type != MVG_JS_OBJ) return NULL;
    for (i = 0; i < obj->n; i++)
        if (obj->keys[i] && strcmp(obj->keys[i], key) == 0) return &obj->items[i];
    return NULL;
}

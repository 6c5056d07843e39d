/* src/core/arena.c - caller-owned bump allocator (no heap anywhere). */
#include "mvg/core.h"

#if (MVG_ALIGN & (MVG_ALIGN - 1)) != 0
#error "MVG_ALIGN must be a power of two"
#endif

size_t mvg_size_add(size_t a, size_t b)
{
    return (a > SIZE_MAX - b) ? SIZE_MAX : a + b;
}

size_t mvg_size_mul(size_t a, size_t b)
{
    if (a != 0 && b > SIZE_MAX / a) return SIZE_MAX;
    return a * b;
}

size_t mvg_ws_bytes(size_t n)
{
    /* worst case: MVG_ALIGN-1 bytes of padding before the block, and the
     * block rounded up so the next one starts aligned */
    size_t r = mvg_size_add(n, (size_t)(2 * MVG_ALIGN - 1));
    if (r == SIZE_MAX) return SIZE_MAX;
    return r & ~(size_t)(MVG_ALIGN - 1);
}

size_t mvg_ws_reals(size_t n) { return mvg_ws_bytes(mvg_size_mul(n, sizeof(mvg_real))); }
size_t mvg_ws_ints(size_t n) { return mvg_ws_bytes(mvg_size_mul(n, sizeof(int))); }

mvg_status mvg_arena_init(mvg_arena *a, void *buf, size_t bytes)
{
    if (!a || (!buf && bytes)) return MVG_EINVAL;
    a->base = (unsigned char *)buf;
    a->cap = bytes;
    a->used = 0;
    a->high = 0;
    return MVG_OK;
}

void *mvg_arena_alloc(mvg_arena *a, size_t n)
{
    uintptr_t p, q;
    size_t pad, need;
    if (!a || (!a->base && a->cap)) return NULL;
    if (!a->base) return NULL;
    p = (uintptr_t)(a->base + a->used);
    q = (p + (uintptr_t)(MVG_ALIGN - 1)) & ~(uintptr_t)(MVG_ALIGN - 1);
    pad = (size_t)(q - p);
    /* round the block itself so that blocks stay aligned */
    need = mvg_size_add(n, (size_t)(MVG_ALIGN - 1));
    if (need == SIZE_MAX) return NULL;
    need &= ~(size_t)(MVG_ALIGN - 1);
    need = mvg_size_add(need, pad);
    if (need == SIZE_MAX || need > a->cap - a->used) return NULL;
    a->used += need;
    if (a->used > a->high) a->high = a->used;
    return (void *)q;
}

mvg_real *mvg_arena_reals(mvg_arena *a, size_t n)
{
    size_t b = mvg_size_mul(n, sizeof(mvg_real));
    return b == SIZE_MAX ? NULL : (mvg_real *)mvg_arena_alloc(a, b);
}

int *mvg_arena_ints(mvg_arena *a, size_t n)
{
    size_t b = mvg_size_mul(n, sizeof(int));
    return b == SIZE_MAX ? NULL : (int *)mvg_arena_alloc(a, b);
}

size_t mvg_arena_mark(const mvg_arena *a) { return a ? a->used : 0; }

void mvg_arena_reset(mvg_arena *a, size_t mark)
{
    if (a && mark <= a->used) a->used = mark;
}

size_t mvg_arena_high_water(const mvg_arena *a) { return a ? a->high : 0; }

size_t mvg_arena_remaining(const mvg_arena *a) { return a ? a->cap - a->used : 0; }

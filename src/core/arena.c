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

/* Bytes a block of n bytes takes from an aligned position: n rounded up to
 * MVG_ALIGN (SIZE_MAX on overflow).  The only rounding rule of the arena,
 * shared by the real and the measuring one. */
static size_t block_bytes(size_t n)
{
    size_t r = mvg_size_add(n, (size_t)(MVG_ALIGN - 1));
    return r == SIZE_MAX ? SIZE_MAX : r & ~(size_t)(MVG_ALIGN - 1);
}

/* Padding before the next block of a real arena: 0 once a block has been
 * taken (blocks keep the position aligned), up to MVG_ALIGN - 1 at an
 * unaligned base. */
static size_t next_pad(const mvg_arena *a)
{
    uintptr_t p = (uintptr_t)(a->base + a->used);
    return (size_t)((((p + (uintptr_t)(MVG_ALIGN - 1)) & ~(uintptr_t)(MVG_ALIGN - 1))) - p);
}

mvg_status mvg_arena_init(mvg_arena *a, void *buf, size_t bytes)
{
    if (!a || (!buf && bytes)) return MVG_EINVAL;
    a->base = (unsigned char *)buf;
    a->cap = bytes;
    a->used = 0;
    a->high = 0;
    return MVG_OK;
}

mvg_status mvg_arena_init_measure(mvg_arena *a)
{
    if (!a) return MVG_EINVAL;
    a->base = NULL;
    a->cap = SIZE_MAX;
    a->used = 0;
    a->high = 0;
    return MVG_OK;
}

int mvg_arena_measuring(const mvg_arena *a)
{
    return a && !a->base && a->cap != 0;
}

size_t mvg_arena_query(const mvg_arena *m, mvg_status plan_status)
{
    if (plan_status == MVG_EINVAL || !m) return MVG_WS_INVALID;
    if (plan_status != MVG_OK || m->high == SIZE_MAX) return MVG_WS_OVERFLOW;
    return m->high;
}

mvg_status mvg_arena_need(mvg_arena *a, size_t q)
{
    size_t take;
    if (!a || q == MVG_WS_INVALID) return MVG_EINVAL;
    if (q == MVG_WS_OVERFLOW) return MVG_ENOMEM;
    take = q;                 /* what the callee takes from an aligned position */
    if (mvg_arena_measuring(a)) {
        if (take > a->cap - a->used) return MVG_ENOMEM;
        if (a->used + take > a->high) a->high = a->used + take;
        return MVG_OK;
    }
    if (!a->base) return take ? MVG_ENOMEM : MVG_OK;    /* empty arena */
    take = mvg_size_add(take, next_pad(a));
    return take > a->cap - a->used ? MVG_ENOMEM : MVG_OK;
}

void *mvg_arena_alloc(mvg_arena *a, size_t n)
{
    /* non-NULL stand-in for a measuring arena's blocks (never accessed) */
    static const union { long double ld; void *p; mvg_real r; } measured = { 0 };
    uintptr_t p, q;
    size_t pad, need;
    if (!a) return NULL;
    if (!a->base) {
        if (!a->cap) return NULL;             /* empty arena */
        need = block_bytes(n);                /* measuring: count only */
        if (need == SIZE_MAX || need > a->cap - a->used) return NULL;
        a->used += need;
        if (a->used > a->high) a->high = a->used;
        return (void *)&measured;
    }
    p = (uintptr_t)(a->base + a->used);
    pad = next_pad(a);
    q = p + (uintptr_t)pad;
    /* round the block itself so that blocks stay aligned */
    need = block_bytes(n);
    if (need == SIZE_MAX) return NULL;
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

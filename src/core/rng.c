/* src/core/rng.c - xoshiro256** PRNG (Blackman & Vigna), seeded by
 * splitmix64; uniform and Gaussian deviates. */
#include "mvg/core.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void mvg_rng_seed(mvg_rng *r, uint64_t seed)
{
    int i;
    if (!r) return;
    for (i = 0; i < 4; i++) r->s[i] = splitmix64(&seed);
    r->spare = 0;
    r->has_spare = 0;
}

uint64_t mvg_rng_u64(mvg_rng *r)
{
    uint64_t *s = r->s;
    uint64_t res = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return res;
}

/* x mod n (n > 0) by 32-bit division and 32 restoring steps: the same
 * value as x % n without a 64-bit division (on 32-bit targets libgcc's
 * __aeabi_uldivmod, ~750 bytes of a firmware's flash) */
static uint32_t rng_mod(uint64_t x, uint32_t n)
{
    uint32_t lo = (uint32_t)x;
    uint64_t rem = (uint32_t)(x >> 32) % n;
    int i;
    for (i = 31; i >= 0; i--) {
        rem = (rem << 1) | ((lo >> i) & 1u);      /* rem < 2n <= 2^33 */
        if (rem >= n) rem -= n;
    }
    return (uint32_t)rem;
}

uint32_t mvg_rng_below(mvg_rng *r, uint32_t n)
{
    uint64_t x, lim;
    if (n == 0) return 0;
    lim = UINT64_MAX - rng_mod(UINT64_MAX, n);   /* reject the biased tail */
    do x = mvg_rng_u64(r); while (x >= lim);
    return rng_mod(x, n);
}

mvg_real mvg_rng_uniform(mvg_rng *r)
{
    /* 53 (or 24) high bits -> [0, 1) exactly representable */
#ifdef MVG_REAL_FLOAT
    return (mvg_real)(uint32_t)(mvg_rng_u64(r) >> 40) * (mvg_real)(1.0f / 16777216.0f);
#else
    /* the 53-bit integer as 2^21 hi + lo, both converted exactly from 32
     * bits and summed exactly: the same value as a 64-bit conversion,
     * without libgcc's soft uint64-to-double on 32-bit targets */
    uint64_t x = mvg_rng_u64(r) >> 11;
    return ((mvg_real)(uint32_t)(x >> 21) * 2097152.0 + (mvg_real)(uint32_t)(x & 0x1fffffu))
           * (1.0 / 9007199254740992.0);
#endif
}

mvg_real mvg_rng_range(mvg_rng *r, mvg_real lo, mvg_real hi)
{
    return lo + (hi - lo) * mvg_rng_uniform(r);
}

mvg_real mvg_rng_gauss(mvg_rng *r)
{
    mvg_real u, v, s, f;
    if (r->has_spare) {
        r->has_spare = 0;
        return r->spare;
    }
    do {
        u = MVG_R(2.0) * mvg_rng_uniform(r) - MVG_R(1.0);
        v = MVG_R(2.0) * mvg_rng_uniform(r) - MVG_R(1.0);
        s = u * u + v * v;
    } while (s >= MVG_R(1.0) || s == MVG_R(0.0));
    f = MVG_M(sqrt)(MVG_R(-2.0) * mvg_log(s) / s);
    r->spare = v * f;
    r->has_spare = 1;
    return u * f;
}

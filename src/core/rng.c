/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The random generator of robust estimation and the sampling arithmetic
 * every hypothesise-and-verify estimator needs: uniform indices without
 * modulo bias, k distinct indices, a random permutation, and the number of
 * samples that reaches a confidence. The state is a uint64_t owned by the
 * caller (a handle), so that the same seed and data give the same result
 * on any thread.
 */
#include <math.h>
#include <stdint.h>

#include "internal.h"

/* splitmix64 (Steele, Lea & Flood 2014): a 64-bit state, one multiply-xorshift
 * output function */
uint64_t epi__rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void epi__rng_seed(uint64_t *s, uint64_t seed)
{
    *s = seed;
    (void)epi__rng_next(s); /* decorrelate neighbouring seeds */
}

#if SIZE_MAX <= 0xFFFFFFFFu
/* a mod m for m < 2^32 by shift and subtract: on 32-bit targets a 64-bit
 * % is a libgcc call whose division-by-zero path raises SIGFPE (the
 * library imports nothing that can end the process), and the results are
 * those of %, bit for bit */
static uint64_t epi__mod64(uint64_t a, uint64_t m)
{
    uint64_t r = 0;
    int i;
    for (i = 63; i >= 0; i--) {
        r = (r << 1) | ((a >> i) & 1u); /* r < 2m < 2^33: no overflow */
        if (r >= m)
            r -= m;
    }
    return r;
}
#  define EPI__MOD64(a, m) epi__mod64((a), (m))
#else
#  define EPI__MOD64(a, m) ((a) % (m))
#endif

size_t epi__rng_below(uint64_t *s, size_t n)
{
    /* rejection of the top partial period: every residue equally likely */
    const uint64_t m = (uint64_t)n, lim = UINT64_MAX - EPI__MOD64(UINT64_MAX, m);
    uint64_t r;
    do
        r = epi__rng_next(s);
    while (r >= lim);
    return (size_t)EPI__MOD64(r, m);
}

void epi__rng_distinct(uint64_t *s, size_t n, size_t k, size_t *idx)
{
    size_t i, j;
    for (i = 0; i < k; i++) { /* redraw a position until it differs from the earlier ones */
        int dup;
        do {
            idx[i] = epi__rng_below(s, n);
            dup = 0;
            for (j = 0; j < i; j++)
                dup |= idx[j] == idx[i];
        } while (dup);
    }
}

void epi__rng_shuffle(uint64_t *s, size_t *v, size_t n)
{
    size_t i;
    for (i = n - 1; i > 0; i--) { /* Fisher-Yates, from the end */
        size_t j = epi__rng_below(s, i + 1), t = v[i];
        v[i] = v[j];
        v[j] = t;
    }
}

double epi__trials_needed(double confidence, double w, int m)
{
    /* P(no all-inlier sample in k draws) = (1 - w^m)^k <= 1 - confidence */
    double p;
    if (w >= 1.0 || confidence <= 0.0)
        return 0.0;
    if (confidence >= 1.0 || w <= 0.0)
        return HUGE_VAL;
    p = pow(w, m);
    if (!(p > 0.0))
        return HUGE_VAL;
    return ceil(log1p(-confidence) / log1p(-p));
}

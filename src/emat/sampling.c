/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Random sampling for the robust search of E: a splitmix64 generator
 * (Steele, Lea & Flood 2014) whose 64-bit state the caller owns (one per
 * handle, seeded at every estimate, so a seed gives the same result on
 * any thread), uniform indices without modulo bias, k distinct indices by
 * rejection, and the number of trials a confidence needs.
 */
#include <math.h>

#include "emat.h"

static uint64_t epi__emat_rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void epi__emat_rng_seed(uint64_t *state, uint64_t seed)
{
    *state = seed ^ 0x5EED5EED5EED5EEDull;
    (void)epi__emat_rng_next(state);
}

static size_t epi__emat_below(uint64_t *s, size_t n)
{
    const uint64_t m = (uint64_t)n, lim = UINT64_MAX - UINT64_MAX % m;
    uint64_t r;
    do
        r = epi__emat_rng_next(s);
    while (r >= lim);
    return (size_t)(r % m);
}

void epi__emat_draw(uint64_t *state, size_t n, int k, size_t *idx)
{
    int i, j;
    for (i = 0; i < k; i++) {
        int again;
        do {
            idx[i] = epi__emat_below(state, n);
            again = 0;
            for (j = 0; j < i; j++)
                if (idx[j] == idx[i])
                    again = 1;
        } while (again);
    }
}

double epi__emat_trials_needed(double confidence, double w, int m)
{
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

/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Order statistics: the k-th smallest of an array in linear expected time
 * (LMedS scoring, median residuals).
 */
#include "kernels.h"

double epi__select(double *v, size_t n, size_t k)
{
    /* Hoare's selection: partition around the middle element, keep the side
     * holding position k */
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = v[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot)
                i++;
            while (v[j] > pivot)
                j--;
            if (i <= j) {
                double t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
    return v[k];
}

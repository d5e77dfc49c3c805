/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Normalised DLT for H: the unit h minimising sum |A h|^2 with the rows A
 * of the shared homography kernel, in the kernels' frame (centroids, RMS
 * scale f0; Hartley's normalisation with one scale for both images).
 */
#include "hmat.h"

epi_status epi__hmat_dlt(epi__msg *msg, const epi__data *d, double h[9])
{
    double N[81], eval[9], evec[81], a[3], b[3], A[2][9];
    size_t i;
    int p, q;
    memset(N, 0, sizeof N);
    for (i = 0; i < d->n; i++) {
        epi__hmat_bases(d, NULL, i, a, b);
        epi__homography_rows(a, b, A);
        for (p = 0; p < 9; p++)
            for (q = p; q < 9; q++)
                N[9 * p + q] += A[0][p] * A[0][q] + A[1][p] * A[1][q];
    }
    epi__symmetrize_upper(9, N);
    EPI_TRY(epi__la_sym_eig(9, N, eval, evec));
    /* H has 8 degrees of freedom: a second (near) null vector means the
     * points do not fix it (coincident points, three of four collinear).
     * The entries of A are O(f0^2), so eigenvalues are O(n f0^4). */
    EPI_FAIL_IF(!(eval[1] > 1e-12 * eval[8]), msg, EPI_E_DEGENERATE,
                "the points do not determine a homography (coincident, or too many collinear)");
    memcpy(h, evec, 9 * sizeof(double));
    return EPI_OK;
}

/* SPDX-License-Identifier: BSD-3-Clause */
/* Taubin's method with the 8-D reduction of 000 eqs. (41)-(46), 001 4.3.2. */
#include "methods.h"

epi_status epi__fmat_taubin(epi__msg *msg, const epi__data *d, double u[9])
{
    return epi__fmat_taubin_from(msg, d, NULL, u);
}

epi_status epi__fmat_taubin_from(epi__msg *msg, const epi__data *d, const double *mono, double u[9])
{
    double M8[64], N8[64], zbar[8], eval[8], evec[64], f02 = d->fr.f0 * d->fr.f0;
    double s = 1.0 / ((double)d->n * f02 * f02);
    int i;
    if (mono != NULL)
        epi__taubin_from_monomials(mono, d->fr.f0, M8, N8, zbar);
    else
        epi__accum_taubin(d, M8, N8, zbar);
    for (i = 0; i < 64; i++) { /* scale to O(1); the eigenvectors do not change */
        M8[i] *= s;
        N8[i] *= s * f02;
    }
    /* eq. (46): M_TB v = lambda N_TB v, smallest lambda; N_TB is positive
     * definite for non-degenerate data */
    EPI_FAIL_IF(epi__la_sym_geneig(8, M8, N8, eval, evec) < 0, msg, EPI_E_NUMERICAL,
                "Taubin's generalised eigenproblem failed (N_TB not positive definite)");
    for (i = 0; i < 8; i++)
        u[i] = evec[i];
    /* eq. (46) second half / 001 eq. (4.10): F33 = -(z bar, v) / f0^2 */
    u[8] = 0.0;
    for (i = 0; i < 8; i++)
        u[8] -= zbar[i] * evec[i];
    u[8] /= f02;
    epi__normalize9(u);
    return EPI_OK;
}

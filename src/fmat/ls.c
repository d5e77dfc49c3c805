/* SPDX-License-Identifier: BSD-3-Clause */
/* Least squares (000 eqs. 39-40) and the rank test of the data. */
#include "methods.h"

/* Eigen-decomposition of M_LS scaled to O(1): divided by n f0^4. */
static epi_status epi__ls_eig(const epi__data *d, const double *mono, double eval[9], double evec[81])
{
    double M[81], s = 1.0 / ((double)d->n * d->fr.f0 * d->fr.f0 * d->fr.f0 * d->fr.f0);
    int i;
    if (mono != NULL)
        epi__moment_from_monomials(mono, d->fr.f0, M);
    else
        epi__accum_ls(d, M);
    for (i = 0; i < 81; i++)
        M[i] *= s;
    return epi__la_sym_eig(9, M, eval, evec);
}

epi_status epi__fmat_ls_checked(epi__msg *msg, const epi__data *d, double u[9], double ls_eval_out[9])
{
    return epi__fmat_ls_from(msg, d, NULL, u, ls_eval_out);
}

epi_status epi__fmat_ls_from(epi__msg *msg, const epi__data *d, const double *mono, double u[9],
                             double ls_eval_out[9])
{
    double eval[9], evec[81];
    int nullity = 0, i;
    EPI_FAIL_IF(epi__ls_eig(d, mono, eval, evec) < 0, msg, EPI_E_NUMERICAL, "eigen-decomposition of the data failed");
    /* exact data of a general scene have one null vector (F); more means
     * that a family of matrices fits equally well. Noise of even 1e-4 px
     * lifts the eigenvalues far above this threshold. */
    for (i = 0; i < 9; i++)
        if (eval[i] <= 1e-12 * eval[8])
            nullity++;
    EPI_FAIL_IF(nullity >= 2, msg, EPI_E_DEGENERATE,
                "the correspondences leave a family of solutions with %d degrees of freedom "
                "(points identical, collinear, or related by a homography: planar scene or pure rotation)",
                nullity - 1);
    memcpy(u, evec, 9 * sizeof(double)); /* smallest eigenvalue */
    if (ls_eval_out != NULL)
        memcpy(ls_eval_out, eval, sizeof eval);
    return EPI_OK;
}

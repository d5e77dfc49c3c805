/* SPDX-License-Identifier: BSD-3-Clause */
/* FNS of Chojnacki et al. (000 eqs. 19-25), with the smallest eigenvalue. */
#include "methods.h"

epi_status epi__fmat_fns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double M[81], L[81], X[81], eval[9], evec[81], un[9];
    int k, i;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        it->iterations = k;
        EPI_FAIL_IF(epi__accum_ml(d, u, M, L, NULL) < 0, msg, EPI_E_NUMERICAL,
                    "FNS: a weight (u, V0 u) vanished");
        for (i = 0; i < 81; i++)
            X[i] = M[i] - L[i]; /* eq. (20) */
        /* the previous iterate is the start of an inverse iteration; the
         * full decomposition when that cannot certify its result */
        if (epi__la_sym_eig_lowest(9, 1, X, u, eval, evec) != EPI_OK)
            EPI_FAIL_IF(epi__la_sym_eig(9, X, eval, evec) < 0, msg, EPI_E_NUMERICAL,
                        "FNS: eigen-decomposition failed");
        memcpy(un, evec, sizeof un); /* eq. (23): smallest eigenvalue */
        if (epi__u_accept(u, un, o->tol)) {
            it->converged = 1;
            break;
        }
    }
    return EPI_OK;
}

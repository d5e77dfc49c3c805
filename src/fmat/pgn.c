/* SPDX-License-Identifier: BSD-3-Clause */
/* Projective Gauss-Newton iterations (000 eqs. 35-38). */
#include "methods.h"

epi_status epi__fmat_pgn(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double M[81], L[81], PMP[81], Pinv[81], g[9], step[9], un[9];
    int k, i, j;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        it->iterations = k;
        EPI_FAIL_IF(epi__accum_ml(d, u, M, L, NULL) < 0, msg, EPI_E_NUMERICAL, "PGN: a weight (u, V0 u) vanished");
        epi__project_sym(u, M, PMP); /* eq. (37) */
        EPI_FAIL_IF(epi__la_sym_pinv(9, PMP, 8, Pinv) < 0, msg, EPI_E_NUMERICAL, "PGN: pseudo-inverse failed");
        for (i = 0; i < 9; i++) { /* (M - L) u */
            double s = 0.0;
            for (j = 0; j < 9; j++)
                s += (M[9 * i + j] - L[9 * i + j]) * u[j];
            g[i] = s;
        }
        epi__matvec(9, Pinv, g, step);
        for (i = 0; i < 9; i++) /* eq. (38) */
            un[i] = u[i] - step[i];
        epi__normalize9(un);
        if (epi__u_accept(u, un, o->tol)) {
            it->converged = 1;
            break;
        }
    }
    return EPI_OK;
}

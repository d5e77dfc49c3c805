/* SPDX-License-Identifier: BSD-3-Clause */
/* Projective Gauss-Newton iterations (000 eqs. 35-38), and the dispatch to
 * the unconstrained-ML solver chosen by the user. */
#include "methods.h"

epi_status epi__fmat_pgn(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double M[81], L[81], P[81], PM[81], PMP[81], Pinv[81], g[9], step[9], un[9];
    int k, i, j, l;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        it->iterations = k;
        EPI_FAIL_IF(epi__accum_ml(d, u, M, L, NULL) < 0, msg, EPI_E_NUMERICAL, "PGN: a weight (u, V0 u) vanished");
        for (i = 0; i < 9; i++) { /* eq. (37) */
            for (j = 0; j < 9; j++)
                P[9 * i + j] = (i == j ? 1.0 : 0.0) - u[i] * u[j];
        }
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++) {
                double s = 0.0;
                for (l = 0; l < 9; l++)
                    s += P[9 * i + l] * M[9 * l + j];
                PM[9 * i + j] = s;
            }
        for (i = 0; i < 9; i++)
            for (j = 0; j <= i; j++) {
                double s = 0.0;
                for (l = 0; l < 9; l++)
                    s += PM[9 * i + l] * P[9 * l + j];
                PMP[9 * i + j] = PMP[9 * j + i] = s;
            }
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
        epi__u_align(un, u);
        if (epi__u_distance(un, u) < o->tol) {
            memcpy(u, un, sizeof un);
            it->converged = 1;
            break;
        }
        memcpy(u, un, sizeof un);
    }
    return EPI_OK;
}

epi_status epi__fmat_ml(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    switch (o->solver) {
    case EPI_FMAT_SOLVER_HEIV: return epi__fmat_heiv(msg, d, u, o, it);
    case EPI_FMAT_SOLVER_PGN: return epi__fmat_pgn(msg, d, u, o, it);
    default: return epi__fmat_fns(msg, d, u, o, it);
    }
}

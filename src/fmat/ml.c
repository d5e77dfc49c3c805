/* SPDX-License-Identifier: BSD-3-Clause */
/* Unconstrained ML (000 section 3.2): the solver chosen by EPI_FMAT_ML_SOLVER,
 * FNS (eqs. 19-25, the default), HEIV (eqs. 26-34) or projective
 * Gauss-Newton (eqs. 35-38). */
#include "methods.h"

epi_status epi__fmat_ml(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    switch (o->solver) {
    case EPI_FMAT_SOLVER_HEIV: return epi__fmat_heiv(msg, d, u, o, it);
    case EPI_FMAT_SOLVER_PGN: return epi__fmat_pgn(msg, d, u, o, it);
    default: return epi__fmat_fns(msg, d, u, o, it);
    }
}

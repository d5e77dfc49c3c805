/* SPDX-License-Identifier: BSD-3-Clause */
/* HEIV of Leedan and Meer (000 eqs. 26-34): the 8-D generalised
 * eigenproblem, smallest generalised eigenvalue. */
#include "methods.h"

epi_status epi__fmat_heiv(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double xi[9], a[3], b[3];
    double f02 = d->fr.f0 * d->fr.f0;
    int k, r, c;
    size_t i;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        double zbar[8] = { 0 }, wsum = 0.0, M8[64] = { 0 }, Sa[9] = { 0 }, Sb[9] = { 0 }, L9[81] = { 0 };
        double L8[64], eval[8], evec[64], un[9], J = 0.0, tr = 0.0;
        it->iterations = k;
        /* eq. (29): weighted mean of z */
        for (i = 0; i < d->n; i++) {
            double q;
            epi__carrier(d, i, xi, a, b);
            q = epi__v0_quad(u, a, b);
            EPI_FAIL_IF(!(q > 0.0), msg, EPI_E_NUMERICAL, "HEIV: a weight (u, V0 u) vanished");
            for (r = 0; r < 8; r++)
                zbar[r] += xi[r] / q;
            wsum += 1.0 / q;
        }
        for (r = 0; r < 8; r++)
            zbar[r] /= wsum;
        /* eq. (28): M~ and L~ from the centred z~ */
        for (i = 0; i < d->n; i++) {
            double q, w, e, z[8], cc;
            epi__carrier(d, i, xi, a, b);
            q = epi__v0_quad(u, a, b);
            w = 1.0 / q;
            e = 0.0;
            for (r = 0; r < 8; r++) {
                z[r] = xi[r] - zbar[r];
                e += u[r] * z[r];
            }
            J += e * e * w;
            for (r = 0; r < 8; r++)
                for (c = r; c < 8; c++)
                    M8[8 * r + c] += w * z[r] * z[c];
            cc = e * e * w * w;
            for (r = 0; r < 3; r++)
                for (c = 0; c < 3; c++) {
                    Sa[3 * r + c] += cc * a[r] * a[c];
                    Sb[3 * r + c] += cc * b[r] * b[c];
                }
        }
        epi__symmetrize_upper(8, M8);
        epi__v0_assemble(Sa, Sb, L9);
        for (r = 0; r < 8; r++)
            for (c = 0; c < 8; c++)
                L8[8 * r + c] = L9[9 * r + c];
        for (r = 0; r < 8; r++)
            tr += L8[9 * r];
        if (!(tr > 1e-300) || J <= 1e-24 * f02 * (double)d->n) {
            /* exact data: every residual is zero, u already solves eq. (30) */
            it->converged = 1;
            break;
        }
        for (r = 0; r < 64; r++) { /* scale both to O(1); eigenvectors unchanged */
            L8[r] /= tr;
            M8[r] /= tr;
        }
        EPI_FAIL_IF(epi__la_sym_geneig(8, M8, L8, eval, evec) < 0, msg, EPI_E_NUMERICAL,
                    "HEIV: generalised eigenproblem failed (L~ not positive definite)");
        /* eq. (32): smallest generalised eigenvalue; eq. (30)-(31) for F33 */
        for (r = 0; r < 8; r++)
            un[r] = evec[r];
        un[8] = 0.0;
        for (r = 0; r < 8; r++)
            un[8] -= zbar[r] * evec[r];
        un[8] /= f02;
        epi__normalize9(un);
        if (epi__u_accept(u, un, o->tol)) {
            it->converged = 1;
            break;
        }
    }
    return EPI_OK;
}

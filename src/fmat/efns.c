/* EFNS (000 section 5, eqs. 58-66; 001 section 4.3.5): iterations in the
 * 9-D u-space whose fixed points satisfy both the stationarity condition and
 * det F = 0. The two eigenvectors are those of the two smallest eigenvalues
 * (001), not the smallest in absolute value. */
#include "methods.h"

epi_status epi__fmat_efns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double M[81], L[81], X[81], P[81], PX[81], Y[81], eval[9], evec[81], c[9], uh[9], un[9];
    int k, i, j, l;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        double p1, p2;
        const double *v1 = evec, *v2 = evec + 9;
        it->iterations = k;
        /* step 2: X (eq. 20), P_u+ (eq. 58), Y = P X P (eq. 61) */
        EPI_FAIL_IF(epi__accum_ml(d, u, M, L, NULL) < 0, msg, EPI_E_NUMERICAL, "EFNS: a weight (u, V0 u) vanished");
        for (i = 0; i < 81; i++)
            X[i] = M[i] - L[i];
        epi__cofactor(u, c);
        EPI_FAIL_IF(!(epi__normalize9(c) > 0.0), msg, EPI_E_DEGENERATE, "EFNS: F has rank below 2");
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                P[9 * i + j] = (i == j ? 1.0 : 0.0) - c[i] * c[j];
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++) {
                double s = 0.0;
                for (l = 0; l < 9; l++)
                    s += P[9 * i + l] * X[9 * l + j];
                PX[9 * i + j] = s;
            }
        for (i = 0; i < 9; i++)
            for (j = 0; j <= i; j++) {
                double s = 0.0;
                for (l = 0; l < 9; l++)
                    s += PX[9 * i + l] * P[9 * l + j];
                Y[9 * i + j] = Y[9 * j + i] = s;
            }
        /* step 3: eq. (64), the two smallest eigenvalues */
        EPI_FAIL_IF(epi__la_sym_eig(9, Y, eval, evec) < 0, msg, EPI_E_NUMERICAL, "EFNS: eigen-decomposition failed");
        /* step 4: eq. (65) */
        p1 = epi__dot9(u, v1);
        p2 = epi__dot9(u, v2);
        for (i = 0; i < 9; i++)
            uh[i] = p1 * v1[i] + p2 * v2[i];
        /* step 5: eq. (66) */
        epi__matvec(9, P, uh, un);
        EPI_FAIL_IF(!(epi__normalize9(un) > 0.0), msg, EPI_E_NUMERICAL, "EFNS: the projected vector vanished");
        epi__u_align(un, u);
        /* step 6: stop, or move to the midpoint N[u + u'] */
        if (epi__u_distance(un, u) < o->tol) {
            memcpy(u, un, sizeof un);
            it->converged = 1;
            break;
        }
        for (i = 0; i < 9; i++)
            u[i] += un[i];
        epi__normalize9(u);
    }
    return EPI_OK;
}

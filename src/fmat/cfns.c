/* CFNS of Chojnacki et al. (000 eqs. 62-63, Appendix B eqs. 107-110). It is
 * implemented as published so that its behaviour can be compared; the paper
 * shows that it may stop at fixed points other than the constrained optimum
 * (the caller's final SVD correction then enforces det F = 0). */
#include "methods.h"

/* out = A B for 9x9 */
static void epi__mul9(const double *A, const double *B, double *out)
{
    int i, j, l;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0.0;
            for (l = 0; l < 9; l++)
                s += A[9 * i + l] * B[9 * l + j];
            out[9 * i + j] = s;
        }
}

/* Hessian of det u: the cofactor map is quadratic with c(e_j) = 0, so
 * dc_i/du_j = c_i(u + e_j) - c_i(u) exactly. */
static void epi__det_hessian(const double u[9], double H[81])
{
    double c0[9], c1[9], up[9];
    int i, j;
    epi__cofactor(u, c0);
    for (j = 0; j < 9; j++) {
        memcpy(up, u, sizeof up);
        up[j] += 1.0;
        epi__cofactor(up, c1);
        for (i = 0; i < 9; i++)
            H[9 * i + j] = c1[i] - c0[i];
    }
}

static epi_status epi__cfns_matrix(const epi__data *d, const double u[9], double Q[81])
{
    double M[81], L[81], S[81] = { 0 }, T[81] = { 0 }, H2J[81], gJ[9], xi[9], a[3], b[3], Vu[9];
    double cof[9], up[9], Hd[81], P[81], W[81], A[81], B[81] = { 0 }, C[81], ABC[81];
    double detu, gnorm2, gnorm, ug, scale = 0.0;
    size_t n;
    int i, j;
    EPI_TRY(epi__accum_ml(d, u, M, L, NULL));
    for (n = 0; n < d->n; n++) { /* eq. (108) */
        double q, e;
        epi__carrier(d, n, xi, a, b);
        q = epi__v0_quad(u, a, b);
        e = epi__dot9(u, xi);
        epi__v0_apply(u, a, b, Vu);
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++) {
                S[9 * i + j] += e * 0.5 * (xi[i] * Vu[j] + Vu[i] * xi[j]) / (q * q);
                T[9 * i + j] += e * e * Vu[i] * Vu[j] / (q * q * q);
            }
    }
    /* J is scaled by 1 / tr M so that the J terms (A, B) and the constraint
     * term (C) of eq. (109) are of the same order: Q is not invariant to the
     * scale of J, and with J in px^2 the constraint would be swamped. */
    for (i = 0; i < 9; i++)
        scale += M[10 * i];
    scale = 1.0 / scale;
    for (i = 0; i < 81; i++) /* eq. (107) */
        H2J[i] = scale * (2.0 * (M[i] - L[i]) - 8.0 * (S[i] - T[i]));
    for (i = 0; i < 9; i++) {
        double s = 0.0;
        for (j = 0; j < 9; j++)
            s += (M[9 * i + j] - L[9 * i + j]) * u[j];
        gJ[i] = 2.0 * scale * s;
    }
    epi__cofactor(u, cof); /* grad det u */
    gnorm2 = epi__dot9(cof, cof);
    if (!(gnorm2 > 0.0))
        return EPI_E_DEGENERATE;
    gnorm = sqrt(gnorm2);
    for (i = 0; i < 9; i++)
        up[i] = cof[i] / gnorm; /* u+ */
    detu = epi__det9(u);
    epi__det_hessian(u, Hd);
    /* eq. (109): A = P_u+ (H2J) (2 u u^T - I) */
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            P[9 * i + j] = (i == j ? 1.0 : 0.0) - up[i] * up[j];
            W[9 * i + j] = 2.0 * u[i] * u[j] - (i == j ? 1.0 : 0.0);
        }
    epi__mul9(P, H2J, C);
    epi__mul9(C, W, A);
    /* B: column i is S[(Hd e_i) u+^T] gJ, minus (u+, gJ) u+ u+^T Hd; times 2/|grad det| */
    ug = epi__dot9(up, gJ);
    for (j = 0; j < 9; j++) {
        double hg = 0.0;
        for (i = 0; i < 9; i++)
            hg += Hd[9 * i + j] * gJ[i];
        for (i = 0; i < 9; i++)
            B[9 * i + j] = 0.5 * (Hd[9 * i + j] * ug + up[i] * hg);
    }
    {
        double uuH[81], uu[81];
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                uu[9 * i + j] = up[i] * up[j];
        epi__mul9(uu, Hd, uuH);
        for (i = 0; i < 81; i++)
            B[i] = (2.0 / gnorm) * (B[i] - ug * uuH[i]);
        /* C = 3 (det/|g|^2 Hd + u+ u+^T (I - 2 det/|g|^2 Hd)) */
        for (i = 0; i < 81; i++)
            C[i] = 3.0 * (detu / gnorm2 * Hd[i] + uu[i] - 2.0 * detu / gnorm2 * uuH[i]);
    }
    for (i = 0; i < 81; i++)
        ABC[i] = A[i] + B[i] + C[i];
    for (i = 0; i < 9; i++) /* eq. (110): Q = (A+B+C)(A+B+C)^T */
        for (j = 0; j < 9; j++) {
            double s = 0.0;
            int l;
            for (l = 0; l < 9; l++)
                s += ABC[9 * i + l] * ABC[9 * j + l];
            Q[9 * i + j] = s;
        }
    return EPI_OK;
}

epi_status epi__fmat_cfns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double Q[81], eval[9], evec[81], un[9];
    int k, i, best;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        epi_status st;
        it->iterations = k;
        st = epi__cfns_matrix(d, u, Q);
        EPI_FAIL_IF(st < 0, msg, st, "CFNS: the matrix Q could not be formed (vanishing weight or rank below 2)");
        EPI_FAIL_IF(epi__la_sym_eig(9, Q, eval, evec) < 0, msg, EPI_E_NUMERICAL, "CFNS: eigen-decomposition failed");
        best = 0; /* eq. (63): eigenvalue closest to 0 */
        for (i = 1; i < 9; i++)
            if (fabs(eval[i]) < fabs(eval[best]))
                best = i;
        memcpy(un, evec + 9 * best, sizeof un);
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

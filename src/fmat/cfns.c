/* SPDX-License-Identifier: BSD-3-Clause */
/* CFNS of Chojnacki et al. (000 eqs. 62-63, Appendix B eqs. 107-110),
 * implemented as published so that its behaviour can be compared.
 *
 * What Q is. Write g = grad_u J = 2 (M - L) u and H = grad_u^2 J (eqs.
 * 107-108, both checked), c = grad_u det u (the cofactor vector, eq. 9
 * before normalisation), u+ = c / |c|, P = I - u+ u+^T (eq. 58) and
 * Hd = grad_u^2 det u. The matrices A, B, C of eq. (109) are, term by term,
 * the Jacobian of the vector field
 *     h(u) = 3 det(u) c / |c|^2 - |u|^2 P g
 * at |u| = 1 (checked against finite differences to 1e-10):
 *     A + B = -d(|u|^2 P g)/du with A = P H (2 u u^T - I) (H u = -g: J is
 *             homogeneous of degree 0) and B = -(dP/du) g, i.e.
 *             B = (1/|c|) [(u+, g) Hd + u+ (Hd g)^T - 2 (u+, g) u+ (Hd u+)^T];
 *     C     = 3 d(det(u) c / |c|^2)/du, as printed.
 * The OCR of B reads "2 / ||det u||": it is 2 / |grad det u| = 2 / |c|; the
 * sum over i is S[(Hd e_i) u+^T] g taken column by column. h is
 * homogeneous of degree 1, so N = A + B + C satisfies N u = h(u) =
 * 3 det(u) u+ / |c| - P g, whose two parts are orthogonal: N u = 0 is
 * exactly the stationarity condition (60), P g = 0 and det u = 0. The
 * symmetric matrix with Q u = 0 is therefore Q = N^T N; eq. (110) prints
 * N N^T (the original's transposed convention), with which the exact
 * solution is an unstable fixed point (noise-free data, started 1e-13 from
 * it: 5e-10 after two steps; with noise J reached 1e6). With Q = N^T N,
 * step 3 takes the v minimising |N(u) v| on the unit sphere, i.e. the zero
 * of the linearisation h(v) ~ h(u) + N (v - u) = N v: a Gauss-Newton step
 * for |h|^2, quadratically convergent to a zero of h.
 *
 * Numerics. The J terms are in px^2 and of order 1e7 here, the constraint
 * terms of order 1. Q = N^T N would square that ratio (its eigenvectors
 * jittered by 1e-9 to 1e-8 and missed tol = 1e-10), so the eigenvector of
 * Q for the eigenvalue closest to 0 (Q is positive semi-definite: the
 * smallest) is computed as what it is, the right singular vector of N for
 * its smallest singular value, by one-sided Jacobi rotations on N; and N is
 * assembled with its u+ row separated (epi__cfns_matrix). Noise-free data
 * then give the exact F to 1e-14 in one iteration. With noise, rounding the
 * entries of N (eps |N| ~ 1e-9) still moves that singular vector by about
 * eps sigma_1 / (sigma_8 - sigma_9) ~ 1e-9, an inherent limit of this Q in
 * double precision; step 4 therefore also accepts an update below that
 * estimate (never above 1e-6, 000's threshold): "u' ~ u" to the accuracy
 * with which u' is defined.
 *
 * Scale. The fixed points with Q u = 0 do not depend on the units of J,
 * but the others do. J is used as in eq. (14), in px^2, as in 000's
 * experiments (a 1/tr M scaling would compensate only the transposed
 * Q). The J terms then outweigh the constraint term by about 1e6, and
 * CFNS behaves as 000 reports (Figs. 4-8, 10, Table 1): off det u = 0, u+
 * is not orthogonal to u, no direction reduces det u without making P g of
 * order |H| |det u|, and the iterations stop at a fixed point next to the
 * unconstrained ML solution (det F != 0, J equal to ML's to about 10
 * digits, smallest singular value of N about 3 |det u| / |c| > 0). The
 * caller's final SVD correction then gives the accuracy of SVD-corrected
 * ML (check_fmat's CFNS tests: from LS or Taubin it ends at ML_SVD's
 * residual in most cases; from ML_OPTIMAL at the constrained optimum).
 */
#include <float.h>

#include "methods.h"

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

/* Right singular vector of the 9x9 N for its smallest singular value, by
 * one-sided Jacobi (Hestenes) rotations that orthogonalise the columns of
 * N V; the column norms are then the singular values. Fixed sweep order:
 * deterministic. */
static void epi__cfns_min_right_sv(const double N[81], double v_out[9], double *acc_out)
{
    double G[81], V[81], nrm[9], smax = 0.0, snext = HUGE_VAL;
    int sweep, p, q, i, best = 0;
    memcpy(G, N, sizeof G);
    for (i = 0; i < 81; i++)
        V[i] = (i % 10 == 0) ? 1.0 : 0.0;
    for (sweep = 0; sweep < 60; sweep++) {
        int rotated = 0;
        for (p = 0; p < 8; p++)
            for (q = p + 1; q < 9; q++) {
                double al = 0.0, be = 0.0, ga = 0.0, c, s;
                for (i = 0; i < 9; i++) {
                    al += G[9 * i + p] * G[9 * i + p];
                    be += G[9 * i + q] * G[9 * i + q];
                    ga += G[9 * i + p] * G[9 * i + q];
                }
                if (!(fabs(ga) > 1e-15 * sqrt(al * be)))
                    continue; /* columns orthogonal to working precision */
                rotated = 1;
                (void)epi__jacobi_rotation(al, be, ga, &c, &s);
                for (i = 0; i < 9; i++) {
                    double gp = G[9 * i + p], gq = G[9 * i + q], vp = V[9 * i + p], vq = V[9 * i + q];
                    G[9 * i + p] = c * gp - s * gq;
                    G[9 * i + q] = s * gp + c * gq;
                    V[9 * i + p] = c * vp - s * vq;
                    V[9 * i + q] = s * vp + c * vq;
                }
            }
        if (!rotated)
            break;
    }
    for (p = 0; p < 9; p++) {
        double a = 0.0;
        for (i = 0; i < 9; i++)
            a += G[9 * i + p] * G[9 * i + p];
        nrm[p] = sqrt(a);
        if (nrm[p] < nrm[best])
            best = p;
        if (nrm[p] > smax)
            smax = nrm[p];
    }
    for (p = 0; p < 9; p++)
        if (p != best && nrm[p] < snext)
            snext = nrm[p];
    for (i = 0; i < 9; i++)
        v_out[i] = V[9 * i + best];
    /* rounding the entries of N perturbs v by about eps sigma_1 / gap */
    *acc_out = 8.0 * DBL_EPSILON * smax / (snext - nrm[best]);
}

/* N' = R (A + B + C) of eq. (109) at the unit vector u, R orthogonal, so
 * that Q of eq. (110) (transposed, see above) is N'^T N'. Since P u+ = 0,
 * A + B + C = u+ n1^T + P K with
 *     n1 = 3 (u+ - r Hd u+) + Hd P g / |c|,    r = det u / |c|^2,
 *     K  = H (2 u u^T - I) + ((u+, g) / |c| + 3 r) Hd.
 * R is the Householder reflection taking u+ to -+e_k: row k of N' is n1^T
 * and the others are those of R K. Forming P K explicitly would leave a
 * rounding residue eps |H| ~ 1e-9 along u+, where the constraint term is
 * O(1): on noise-free data that alone limited the accuracy to 1e-10
 * (1e-14 with R). */
static epi_status epi__cfns_matrix(const epi__data *d, const double u[9], double N[81])
{
    double M[81], L[81], H[81], g[9];
    double c[9], up[9], Hd[81], Hdup[9], Pg[9], HdPg[9], Hu[9], n1[9], w[9], wK[9];
    double gn2, gn, r, ug, kappa, ww;
    int i, j, k = 0;
    EPI_TRY(epi__accum_hessian(d, u, M, L, H)); /* eqs. (107)-(108) */
    for (i = 0; i < 9; i++) {
        double s = 0.0;
        for (j = 0; j < 9; j++)
            s += (M[9 * i + j] - L[9 * i + j]) * u[j];
        g[i] = 2.0 * s;
    }
    epi__cofactor(u, c);
    gn2 = epi__dot9(c, c);
    if (!(gn2 > 0.0) || !isfinite(gn2))
        return EPI_E_DEGENERATE;
    gn = sqrt(gn2);
    for (i = 0; i < 9; i++) {
        up[i] = c[i] / gn;
        if (fabs(up[i]) > fabs(up[k]))
            k = i;
    }
    r = epi__det9(u) / gn2;
    ug = epi__dot9(up, g);
    kappa = ug / gn + 3.0 * r;
    epi__det_hessian(u, Hd);
    epi__matvec(9, Hd, up, Hdup);
    for (i = 0; i < 9; i++)
        Pg[i] = g[i] - ug * up[i];
    epi__matvec(9, Hd, Pg, HdPg);
    for (i = 0; i < 9; i++)
        n1[i] = 3.0 * (up[i] - r * Hdup[i]) + HdPg[i] / gn;
    /* K, stored in N */
    epi__matvec(9, H, u, Hu);
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            N[9 * i + j] = 2.0 * Hu[i] * u[j] - H[9 * i + j] + kappa * Hd[9 * i + j];
    /* R = I - 2 w w^T / (w, w), w = u+ + sign(u+_k) e_k (no cancellation) */
    memcpy(w, up, sizeof w);
    w[k] += up[k] >= 0.0 ? 1.0 : -1.0;
    ww = epi__dot9(w, w);
    for (j = 0; j < 9; j++) {
        double s = 0.0;
        for (i = 0; i < 9; i++)
            s += w[i] * N[9 * i + j];
        wK[j] = 2.0 * s / ww;
    }
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            N[9 * i + j] = (i == k) ? n1[j] : N[9 * i + j] - w[i] * wK[j];
    return epi__all_finite(N, 81) ? EPI_OK : EPI_E_NUMERICAL;
}

epi_status epi__fmat_cfns(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    double N[81], un[9], floor_acc;
    int k;
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        epi_status st;
        it->iterations = k;
        st = epi__cfns_matrix(d, u, N); /* step 2 */
        EPI_FAIL_IF(st < 0, msg, st, "CFNS: the matrix Q could not be formed (vanishing weight, rank below 2 or overflow)");
        /* step 3, eq. (63): the eigenvector of Q = N^T N for the eigenvalue
         * closest to 0, as the smallest right singular vector of N */
        epi__cfns_min_right_sv(N, un, &floor_acc);
        EPI_FAIL_IF(!(epi__normalize9(un) > 0.0) || !epi__all_finite(un, 9), msg, EPI_E_NUMERICAL,
                    "CFNS: the singular vector is not finite");
        epi__u_align(un, u);
        /* step 4: u' ~ u within tol, or within the accuracy of u' itself
         * (never coarser than 000's 1e-6; a NaN floor counts as 1e-6) */
        if (!(floor_acc < 1e-6))
            floor_acc = 1e-6;
        if (epi__u_distance(un, u) < (o->tol > floor_acc ? o->tol : floor_acc)) {
            memcpy(u, un, sizeof un);
            it->converged = 1;
            break;
        }
        memcpy(u, un, sizeof un);
    }
    return EPI_OK;
}

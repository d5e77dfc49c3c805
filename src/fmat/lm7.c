/* SPDX-License-Identifier: BSD-3-Clause */
/* 7-parameter Levenberg-Marquardt search (000 section 4, eqs. 47-57 and
 * Appendix A): F = U diag(cos t, sin t, 0) V^T, with U and V updated by
 * small rotations (Lie-algebra method). The gradient in theta is
 * 2 (u_theta, X u) (eq. 105; eq. 51 drops the factor 2).
 *
 * Deviations from the printed procedure, each for a reason:
 *
 * 1. The search runs in the normalised frame (each image centred at its
 *    centroid, f0 = RMS distance), whatever frame the caller uses; the
 *    start is mapped into it and the result back. J (eq. 14, px^2) and its
 *    constrained minimum do not depend on the frame, but the rotation
 *    chart does: in a frame where the points span a small part of the
 *    unit square (e.g. centred at (300, 300) with f0 = 2000 for points
 *    within 150 px), J is up to 2e2 times more sensitive to the third row
 *    and column of F than to the 2x2 block, the rotations mix them, and
 *    the quadratic model of J holds only for rotations of about 1e-2, and
 *    LM crawls there, exact Hessian or not. In the normalised frame it
 *    converges, to the same F in every caller's frame. This is the
 *    normalisation f0 serves in 000 (footnote 5).
 * 2. Newton instead of Gauss-Newton: H is the exact Hessian
 *        J^T (grad^2 J) J + sum_k (grad J)_k d^2 u_k / dp^2,
 *    with grad^2 J of eq. (107)-(108) and the second derivatives of the
 *    chart F(p) = R(w) U D(t + dt) V^T R(w')^T. Eq. (53) drops terms of
 *    order (u, xi); at the constrained minimum grad J is not 0, and the
 *    neglected terms make the convergence linear with ratios near 1 on
 *    noisy two-plane scenes, where Newton converges quadratically.
 * 3. The damping is c D[H_GN], the diagonal of the Gauss-Newton matrix
 *    2 J^T M J of eq. (53), which is positive where the exact H may not be.
 *    c is kept >= 1e-16: below that, H + c D[.] equals H in double
 *    precision, and an unbounded c / 10 could fall by hundreds of orders of
 *    magnitude, each of which the next rejection would have to climb back. A failed
 *    solve raises c like a rejected step instead of ending the search.
 * Steps 10-11 (acceptance of J' < J or J' ~ J, stop when F' ~ F, c <- c/10)
 * are as printed.
 */
#include "methods.h"

typedef struct epi__lm7_state {
    double U[9], V[9], theta;
} epi__lm7_state;

static void epi__lm7_compose(const epi__lm7_state *s, double F[9])
{
    double c = cos(s->theta), sn = sin(s->theta);
    int i, j;
    for (i = 0; i < 3; i++) /* eq. (57) */
        for (j = 0; j < 3; j++)
            F[3 * i + j] = c * s->U[3 * i] * s->V[3 * j] + sn * s->U[3 * i + 1] * s->V[3 * j + 1];
}

/* F_theta = U diag(-sin t, cos t, 0) V^T, i.e. u_theta of eq. (52) */
static void epi__lm7_ftheta(const epi__lm7_state *s, double Ft[9])
{
    double c = cos(s->theta), sn = sin(s->theta);
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            Ft[3 * i + j] = c * s->U[3 * i + 1] * s->V[3 * j + 1] - sn * s->U[3 * i] * s->V[3 * j];
}

/* 9x7 Jacobian of u in (omega, omega', theta): columns F_U, F_V (eq. 50), u_theta (eq. 52) */
static void epi__lm7_jacobian(const double F[9], const double Ft[9], double Jm[63])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double *row = Jm + 7 * (3 * i + j);
            /* F_U: dF = [w]x F */
            row[0] = (i == 0) ? 0.0 : (i == 1) ? -F[6 + j] : F[3 + j];
            row[1] = (i == 0) ? F[6 + j] : (i == 1) ? 0.0 : -F[j];
            row[2] = (i == 0) ? -F[3 + j] : (i == 1) ? F[j] : 0.0;
            /* F_V: dF = -F [w']x */
            row[3] = (j == 0) ? 0.0 : (j == 1) ? -F[3 * i + 2] : F[3 * i + 1];
            row[4] = (j == 0) ? F[3 * i + 2] : (j == 1) ? 0.0 : -F[3 * i];
            row[5] = (j == 0) ? -F[3 * i + 1] : (j == 1) ? F[3 * i] : 0.0;
            row[6] = Ft[3 * i + j];
        }
}

static double epi__lm7_frob(const double A[9], const double B[9])
{
    double s = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        s += A[i] * B[i];
    return s;
}

/* H += (G, d^2 F / dp_a dp_b), G = grad_u J as a 3x3 matrix: the second
 * derivatives of F(p) = R(w) U D(t + dt) V^T R(w')^T at p = 0, with
 * R(w) = I + [w]x + [w]x^2 / 2 + ... and A_i = [e_i]x:
 *     w_i w_j: S_ij F,  w'_i w'_j: F S_ij,  S_ij = (A_i A_j + A_j A_i) / 2,
 *     w_i w'_j: -A_i F A_j,  w_i t: A_i F_t,  w'_j t: -F_t A_j,  t t: -F. */
static void epi__lm7_chart_curvature(const double F[9], const double Ft[9], const double G[9], double H[49])
{
    double A[3][9] = { { 0 } }, T1[9], T2[9], S[9];
    int i, j, k;
    A[0][5] = -1.0; A[0][7] = 1.0;
    A[1][2] = 1.0;  A[1][6] = -1.0;
    A[2][1] = -1.0; A[2][3] = 1.0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double v;
            epi__mat3_mul(A[i], A[j], T1);
            epi__mat3_mul(A[j], A[i], T2);
            for (k = 0; k < 9; k++)
                S[k] = 0.5 * (T1[k] + T2[k]);
            epi__mat3_mul(S, F, T1);
            H[7 * i + j] += epi__lm7_frob(G, T1);
            epi__mat3_mul(F, S, T1);
            H[7 * (3 + i) + 3 + j] += epi__lm7_frob(G, T1);
            epi__mat3_mul(A[i], F, T1);
            epi__mat3_mul(T1, A[j], T2);
            v = -epi__lm7_frob(G, T2);
            H[7 * i + 3 + j] += v;
            H[7 * (3 + j) + i] += v;
        }
    for (i = 0; i < 3; i++) {
        double v;
        epi__mat3_mul(A[i], Ft, T1);
        v = epi__lm7_frob(G, T1);
        H[7 * i + 6] += v;
        H[7 * 6 + i] += v;
        epi__mat3_mul(Ft, A[i], T1);
        v = -epi__lm7_frob(G, T1);
        H[7 * (3 + i) + 6] += v;
        H[7 * 6 + 3 + i] += v;
    }
    H[48] -= epi__lm7_frob(G, F);
}

static void epi__lm7_rotate(const double *w, const double *Q, double *out)
{
    double R[9];
    epi__rotation_from_vector(w, R);
    epi__mat3_mul(R, Q, out); /* eq. (56) */
}

/* J^T B J for the 9x7 J and symmetric 9x9 B */
static void epi__lm7_project(const double Jm[63], const double B[81], double out[49])
{
    double BJ[63];
    int i, j, l;
    epi__mat_mul(9, 9, 7, B, Jm, BJ);
    for (i = 0; i < 7; i++)
        for (j = 0; j < 7; j++) {
            double s = 0.0;
            for (l = 0; l < 9; l++)
                s += Jm[7 * l + i] * BJ[7 * l + j];
            out[7 * i + j] = s;
        }
}

/* The search of 000 section 4 in the frame of d. */
static epi_status epi__lm7_search(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o,
                                  epi__iterinfo *it)
{
    epi__lm7_state s, sn;
    double sv[3], F[9], Ft[9], Fn[9], G[9], J, Jn = 0.0, c = 1e-4;
    double M[81], L[81], Hu[81], Hx[81], Jm[63], g[7], H[49], HG[49], A[49], rhs[7], delta[7];
    int k, i, j;

    /* step 1: F = U diag(cos t, sin t, 0) V^T from the SVD of the start */
    EPI_FAIL_IF(epi__la_svd3(u, s.U, sv, s.V) < 0, msg, EPI_E_NUMERICAL, "LM7: SVD failed");
    EPI_FAIL_IF(!(sv[0] > 0.0), msg, EPI_E_DEGENERATE, "LM7: F vanishes");
    s.theta = atan2(sv[1], sv[0]);
    epi__lm7_compose(&s, F);
    J = epi__residual(d, F); /* step 2 */
    EPI_FAIL_IF(!isfinite(J), msg, EPI_E_NUMERICAL, "LM7: the residual is not finite");
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        int accepted = 0;
        it->iterations = k;
        /* steps 3-5: gradient 2 J^T X u (eqs. 49, 51) and the Hessian
         * (eqs. 53-54 with the exact grad^2 J, see the top) */
        EPI_FAIL_IF(epi__accum_hessian(d, F, M, L, Hx) < 0, msg, EPI_E_NUMERICAL, "LM7: a weight vanished");
        for (i = 0; i < 9; i++) {
            double acc = 0.0;
            for (j = 0; j < 9; j++)
                acc += (M[9 * i + j] - L[9 * i + j]) * F[j];
            G[i] = 2.0 * acc;
        }
        epi__lm7_ftheta(&s, Ft);
        epi__lm7_jacobian(F, Ft, Jm);
        for (i = 0; i < 7; i++) {
            double acc = 0.0;
            for (j = 0; j < 9; j++)
                acc += Jm[7 * j + i] * G[j];
            g[i] = acc;
        }
        for (i = 0; i < 81; i++)
            Hu[i] = 2.0 * M[i];
        epi__lm7_project(Jm, Hu, HG); /* eq. (53), for the damping */
        epi__lm7_project(Jm, Hx, H);  /* the exact grad^2 J */
        epi__lm7_chart_curvature(F, Ft, G, H);
        EPI_FAIL_IF(!epi__all_finite(H, 49) || !epi__all_finite(HG, 49) || !epi__all_finite(g, 7), msg,
                    EPI_E_NUMERICAL, "LM7: the derivatives of J are not finite");
        for (;;) { /* steps 6-10 */
            for (i = 0; i < 49; i++)
                A[i] = H[i];
            for (i = 0; i < 7; i++) {
                A[8 * i] += c * HG[8 * i];
                rhs[i] = -g[i];
            }
            if (c > 1e30 || epi__la_solve(7, A, rhs, delta) < 0) {
                if (c > 1e30)
                    break; /* no step can lower J: we are at the minimum */
                c *= 10.0; /* H + c D singular or indefinite enough to fail */
                continue;
            }
            epi__lm7_rotate(delta, s.U, sn.U);
            epi__lm7_rotate(delta + 3, s.V, sn.V);
            sn.theta = s.theta + delta[6];
            epi__lm7_compose(&sn, Fn);
            Jn = epi__residual(d, Fn);
            if (Jn < J || Jn <= J * (1.0 + 1e-14)) {
                accepted = 1;
                break;
            }
            c *= 10.0;
        }
        if (!accepted) {
            it->converged = 1;
            break;
        }
        {
            double dist = epi__u_distance(Fn, F);
            s = sn;
            memcpy(F, Fn, sizeof F);
            J = Jn;
            c = c / 10.0 > 1e-16 ? c / 10.0 : 1e-16;
            if (dist < o->tol) { /* step 11 */
                it->converged = 1;
                break;
            }
        }
    }
    epi__u_align(F, u);
    memcpy(u, F, sizeof F);
    return EPI_OK;
}

epi_status epi__fmat_lm7(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    epi__data dn = *d;
    double F[9], un[9];
    EPI_TRY(epi__frame_init(msg, &dn.fr, d->x1, d->x2, d->n, 0, 0.0, 0.0, 0.0));
    if (dn.fr.c1x == d->fr.c1x && dn.fr.c1y == d->fr.c1y && dn.fr.c2x == d->fr.c2x && dn.fr.c2y == d->fr.c2y &&
        dn.fr.f0 == d->fr.f0)
        return epi__lm7_search(msg, d, u, o, it);
    /* deviation 1: u -> user F -> u in the normalised frame, and back */
    epi__frame_u_to_F(&d->fr, u, F);
    epi__frame_F_to_u(&dn.fr, F, un);
    EPI_TRY(epi__lm7_search(msg, &dn, un, o, it));
    epi__frame_u_to_F(&dn.fr, un, F);
    epi__frame_F_to_u(&d->fr, F, un);
    epi__u_align(un, u);
    memcpy(u, un, sizeof un);
    return EPI_OK;
}

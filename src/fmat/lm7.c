/* 7-parameter Levenberg-Marquardt search (000 section 4, eqs. 47-57 and
 * Appendix A): F = U diag(cos t, sin t, 0) V^T, with U and V updated by
 * small rotations (Lie-algebra method). The gradient in theta is
 * 2 (u_theta, X u) (eq. 105; eq. 51 drops the factor 2). */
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

/* 9x7 Jacobian of u in (omega, omega', theta): columns F_U, F_V (eq. 50), u_theta (eq. 52) */
static void epi__lm7_jacobian(const epi__lm7_state *s, const double F[9], double Jm[63])
{
    double c = cos(s->theta), sn = sin(s->theta);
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
            /* u_theta */
            row[6] = c * s->U[3 * i + 1] * s->V[3 * j + 1] - sn * s->U[3 * i] * s->V[3 * j];
        }
}

static void epi__lm7_rotate(const double *w, const double *Q, double *out)
{
    double R[9];
    epi__rotation_from_vector(w, R);
    epi__mat3_mul(R, Q, out); /* eq. (56) */
}

epi_status epi__fmat_lm7(epi__msg *msg, const epi__data *d, double u[9], const epi__opts *o, epi__iterinfo *it)
{
    epi__lm7_state s, sn;
    double sv[3], F[9], Fn[9], J, Jn, c = 1e-4;
    double M[81], L[81], Xu[9], Jm[63], MJ[63], g[7], H[49], A[49], rhs[7], delta[7];
    int k, i, j, l;

    /* step 1: F = U diag(cos t, sin t, 0) V^T from the SVD of the start */
    EPI_FAIL_IF(epi__la_svd3(u, s.U, sv, s.V) < 0, msg, EPI_E_NUMERICAL, "LM7: SVD failed");
    EPI_FAIL_IF(!(sv[0] > 0.0), msg, EPI_E_DEGENERATE, "LM7: F vanishes");
    s.theta = atan2(sv[1], sv[0]);
    epi__lm7_compose(&s, F);
    J = epi__residual(d, F);                          /* step 2 */
    EPI_FAIL_IF(!isfinite(J), msg, EPI_E_NUMERICAL, "LM7: the residual is not finite");
    it->converged = 0;
    for (k = 1; k <= o->max_iter; k++) {
        int accepted = 0;
        it->iterations = k;
        /* steps 3-5: gradient 2 J^T X u and Gauss-Newton Hessian 2 J^T M J (eqs. 49, 51, 53, 54) */
        EPI_FAIL_IF(epi__accum_ml(d, F, M, L, NULL) < 0, msg, EPI_E_NUMERICAL, "LM7: a weight vanished");
        for (i = 0; i < 9; i++) {
            double sacc = 0.0;
            for (j = 0; j < 9; j++)
                sacc += (M[9 * i + j] - L[9 * i + j]) * F[j];
            Xu[i] = sacc;
        }
        epi__lm7_jacobian(&s, F, Jm);
        for (i = 0; i < 9; i++)
            for (j = 0; j < 7; j++) {
                double sacc = 0.0;
                for (l = 0; l < 9; l++)
                    sacc += M[9 * i + l] * Jm[7 * l + j];
                MJ[7 * i + j] = sacc;
            }
        for (i = 0; i < 7; i++) {
            double sacc = 0.0;
            for (l = 0; l < 9; l++)
                sacc += Jm[7 * l + i] * Xu[l];
            g[i] = 2.0 * sacc;
            for (j = 0; j < 7; j++) {
                double h = 0.0;
                for (l = 0; l < 9; l++)
                    h += Jm[7 * l + i] * MJ[7 * l + j];
                H[7 * i + j] = 2.0 * h;
            }
        }
        for (;;) { /* steps 6-10 */
            for (i = 0; i < 49; i++)
                A[i] = H[i];
            for (i = 0; i < 7; i++) {
                A[8 * i] += c * H[8 * i];
                rhs[i] = -g[i];
            }
            if (epi__la_solve(7, A, rhs, delta) < 0 || c > 1e30)
                break; /* no step can lower J: we are at the minimum */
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
            c /= 10.0;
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

/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Focal lengths from F (001 section 4.4 and appendices D-E): the free
 * method (modified Bougnoux formula, eqs. 4.29-4.30), the equality
 * enforcement (4.31-4.33) and the fixed focal length method (4.34-4.39),
 * with the diagnosis of the failure modes of sections 4.4.4 and 4.6 and the
 * first-order standard deviation of the result.
 *
 * All formulas take the paper F (frame of recon.h) with k = (0, 0, 1); every
 * one of them is invariant to the scale of F (K of 4.28 is homogeneous of
 * degree 4 in F) and, in pixels, to f0, which therefore only sets the
 * conditioning: a first pass at a guess of f0 finds f, a second pass works
 * at f0 = f, where xi and eta are O(1) instead of about -1.
 */

#include "recon.h"

enum { EPI__FOCAL_FREE = EPI_FOCAL_FREE, EPI__FOCAL_EQUALISED = EPI_FOCAL_EQUALISED,
       EPI__FOCAL_FIXED = EPI_FOCAL_FIXED };

/* --------------------------------------------------------------------- */
/* The invariants of F that every formula uses                            */
/* --------------------------------------------------------------------- */

typedef struct epi__finv {
    double c;    /* (k, F k) = F33 */
    double A;    /* |F k|^2, third column */
    double B;    /* |F^T k|^2, third row */
    double D;    /* (k, F F^T F k) = (F^T k, F^T F k) */
    double P;    /* |F F^T k|^2 */
    double Q;    /* |F^T F k|^2 */
    double S;    /* ||F F^T||^2 */
    double T;    /* ||F||^2 */
} epi__finv;

static void epi__finv_compute(const double u[9], epi__finv *v)
{
    double Fk[3] = { u[2], u[5], u[8] }, FTk[3] = { u[6], u[7], u[8] }, FFTk[3], FTFk[3];
    int i, j, l;
    v->c = u[8];
    v->A = epi__dot3(Fk, Fk);
    v->B = epi__dot3(FTk, FTk);
    for (i = 0; i < 3; i++) {
        FFTk[i] = u[3 * i] * FTk[0] + u[3 * i + 1] * FTk[1] + u[3 * i + 2] * FTk[2];
        FTFk[i] = u[i] * Fk[0] + u[3 + i] * Fk[1] + u[6 + i] * Fk[2];
    }
    v->D = epi__dot3(FTk, FTFk);
    v->P = epi__dot3(FFTk, FFTk);
    v->Q = epi__dot3(FTFk, FTFk);
    v->S = 0.0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double g = 0.0;
            for (l = 0; l < 3; l++)
                g += u[3 * i + l] * u[3 * j + l];
            v->S += g * g;
        }
    v->T = epi__dot9(u, u);
}

/* --------------------------------------------------------------------- */
/* Free focal length method, eqs. (4.29)-(4.30)                           */
/* --------------------------------------------------------------------- */

/* xi, eta of eq. (4.29). EPI_E_NUMERICAL when a denominator vanishes (the
 * caller has excluded the fixating configurations where that happens). */
static epi_status epi__free_xe(const double u[9], double *xi, double *eta)
{
    double U[9], s[3], V[9], ek2, epk2, dxi, deta;
    epi__finv v;
    epi__finv_compute(u, &v);
    /* step (1): e, e' = unit eigenvectors of F F^T, F^T F for the smallest
     * eigenvalue = the last left and right singular vectors */
    EPI_TRY(epi__la_svd3(u, U, s, V));
    ek2 = U[2] * U[2] + U[5] * U[5];  /* |e x k|^2 */
    epk2 = V[2] * V[2] + V[5] * V[5]; /* |e' x k|^2 */
    dxi = epk2 * v.B - v.c * v.c;
    deta = ek2 * v.A - v.c * v.c;
    if (v.c == 0.0 || dxi == 0.0 || deta == 0.0)
        return EPI_E_NUMERICAL;
    /* step (2) */
    *xi = (v.A - v.D * epk2 / v.c) / dxi;
    *eta = (v.B - v.D * ek2 / v.c) / deta;
    return (isfinite(*xi) && isfinite(*eta)) ? EPI_OK : EPI_E_NUMERICAL;
}

/* --------------------------------------------------------------------- */
/* Equality enforcement, eqs. (4.31)-(4.33) and appendix E                */
/* --------------------------------------------------------------------- */

static epi_status epi__equalise(const double u[9], double xi0, double eta0, double *xi)
{
    epi__finv v;
    double c2, c4, H11, H12, H22, den;
    epi__finv_compute(u, &v);
    c2 = v.c * v.c;
    c4 = c2 * c2;
    /* Hessian of K at (xi0, eta0), eq. (4.32) (re-derived from (4.28)) */
    H11 = 2.0 * c4 * eta0 * eta0 + 4.0 * c2 * v.B * eta0 + 2.0 * v.B * v.B - (c2 * eta0 + v.B) * (c2 * eta0 + v.B);
    H12 = 4.0 * c4 * xi0 * eta0 + 4.0 * c2 * (v.B * xi0 + v.A * eta0) + 4.0 * v.c * v.D -
          (c2 * xi0 + v.A) * (c2 * eta0 + v.B) - c2 * (c2 * xi0 * eta0 + v.B * xi0 + v.A * eta0 + v.T);
    H22 = 2.0 * c4 * xi0 * xi0 + 4.0 * c2 * v.A * xi0 + 2.0 * v.A * v.A - (c2 * xi0 + v.A) * (c2 * xi0 + v.A);
    den = H11 + 2.0 * H12 + H22; /* (1, 1) H (1, 1)^T: curvature of K along xi = eta */
    if (!(den > 0.0))
        return EPI_E_FOCAL_IMAGINARY; /* no minimum on the line xi = eta */
    *xi = ((H11 + H12) * xi0 + (H22 + H12) * eta0) / den; /* eq. (4.33) */
    return isfinite(*xi) ? EPI_OK : EPI_E_NUMERICAL;
}

/* --------------------------------------------------------------------- */
/* Fixed focal length method, eqs. (4.34)-(4.39)                          */
/* --------------------------------------------------------------------- */

static double epi__quartic(const double a[5], double x)
{
    return (((a[0] * x + a[1]) * x + a[2]) * x + a[3]) * x + a[4];
}

/* xi of the fixed method. @p fixating selects eq. (4.37). */
static epi_status epi__fixed_xi(const double u[9], int fixating, double *xi)
{
    epi__finv v;
    double a[5], p[4], r[3];
    int m;
    epi__finv_compute(u, &v);
    /* eq. (4.35) */
    a[0] = 0.5 * v.c * v.c * v.c * v.c;
    a[1] = v.c * v.c * (v.B + v.A);
    a[2] = 0.5 * (v.B - v.A) * (v.B - v.A) + v.c * (4.0 * v.D - v.c * v.T);
    a[3] = 2.0 * (v.P + v.Q) - (v.B + v.A) * v.T;
    a[4] = v.S - 0.5 * v.T * v.T;
    if (fixating) { /* eq. (4.37): 2 a3 xi + a4 = 0 with (k, F k) = 0 */
        double den = (v.B - v.A) * (v.B - v.A);
        if (!(den > 0.0))
            return EPI_E_SYMMETRIC;
        *xi = -(2.0 * (v.P + v.Q) - (v.B + v.A) * v.T) / den;
        return isfinite(*xi) ? EPI_OK : EPI_E_NUMERICAL;
    }
    /* eq. (4.36): K'(xi) = 4 a1 xi^3 + 3 a2 xi^2 + 2 a3 xi + a4 = 0 */
    p[3] = 4.0 * a[0];
    p[2] = 3.0 * a[1];
    p[1] = 2.0 * a[2];
    p[0] = a[3];
    if (!(p[3] > 0.0) || !epi__all_finite(p, 4))
        return EPI_E_NUMERICAL;
    m = epi__poly3_roots(p, r);
    if (m == 1) {
        *xi = r[0];
    } else if (m == 2) {
        /* a double root (tangency) is an inflection of K, not a minimum:
         * take the simple one, where K' changes sign more steeply */
        double d0 = fabs((3.0 * p[3] * r[0] + 2.0 * p[2]) * r[0] + p[1]);
        double d1 = fabs((3.0 * p[3] * r[1] + 2.0 * p[2]) * r[1] + p[1]);
        *xi = (d0 >= d1) ? r[0] : r[1];
    } else if (m == 3) {
        /* root choice, eq. (4.38) */
        double K1 = epi__quartic(a, r[0]), K3 = epi__quartic(a, r[2]);
        if (r[1] <= -1.0 || K1 < 0.0 || K3 <= K1)
            *xi = r[2];
        else if (0.0 <= K1 && K1 < K3)
            *xi = r[0];
        else
            *xi = -1.0;
    } else {
        return EPI_E_NUMERICAL;
    }
    return isfinite(*xi) ? EPI_OK : EPI_E_NUMERICAL;
}

/* --------------------------------------------------------------------- */
/* One method at one F                                                    */
/* --------------------------------------------------------------------- */

/* f = f0 / sqrt(1 + xi), eqs. (4.30), (4.39); step (3): xi <= -1 fails. */
static epi_status epi__xi_to_f(double xi, double f0, double *f)
{
    if (!(xi > -1.0))
        return EPI_E_FOCAL_IMAGINARY;
    *f = f0 / sqrt(1.0 + xi);
    return (isfinite(*f) && *f > 0.0) ? EPI_OK : EPI_E_FOCAL_IMAGINARY;
}

/* The focal lengths of @p method at u (frame scale f0), no diagnosis. */
static epi_status epi__focal_at(int method, const double u[9], double f0, int fixating, double f[2])
{
    double xi, eta;
    if (method == EPI__FOCAL_FIXED) {
        EPI_TRY(epi__fixed_xi(u, fixating, &xi));
        EPI_TRY(epi__xi_to_f(xi, f0, &f[0]));
        f[1] = f[0];
        return EPI_OK;
    }
    EPI_TRY(epi__free_xe(u, &xi, &eta));
    if (method == EPI__FOCAL_FREE) {
        EPI_TRY(epi__xi_to_f(xi, f0, &f[0]));
        return epi__xi_to_f(eta, f0, &f[1]);
    }
    EPI_TRY(epi__equalise(u, xi, eta, &xi));
    EPI_TRY(epi__xi_to_f(xi, f0, &f[0]));
    f[1] = f[0];
    return EPI_OK;
}

/* --------------------------------------------------------------------- */
/* Diagnosis of the failure modes                                         */
/* --------------------------------------------------------------------- */

/* |g| <= tol + z sd(g), sd(g)^2 = grad^T V grad (grad given sparsely). */
static int epi__is_zero(double g, const int *idx, const double *grad, int m, const double *Vu, const epi__degen *dg)
{
    double var = 0.0;
    int i, j;
    if (Vu != NULL)
        for (i = 0; i < m; i++)
            for (j = 0; j < m; j++)
                var += grad[i] * Vu[9 * idx[i] + idx[j]] * grad[j];
    return fabs(g) <= dg->tol + dg->z * sqrt(var > 0.0 ? var : 0.0);
}

static int epi__is_zero1(const double u[9], int k, const double *Vu, const epi__degen *dg)
{
    const double one = 1.0;
    return epi__is_zero(u[k], &k, &one, 1, Vu, dg);
}

typedef struct epi__diag {
    int fixating;          /* (k, F k) ~ 0: the optical axes meet (4.4.3) */
    int fixating_strict;   /* (k, F k) ~ 0 to the absolute tolerance: use (4.37) */
    int symmetric;         /* fixating and |F^T k| ~ |F k| (4.4.4) */
    int pure_translation;  /* F ~ skew-symmetric: R = I, f1 = f2 (4.6) */
    int advancing;         /* F^T k ~ 0 or F k ~ 0: a viewpoint on the other optical axis (4.6) */
} epi__diag;

static void epi__diagnose(const double u[9], const double *Vu, const epi__degen *dg, epi__diag *d)
{
    epi__degen strict = { 0.0, dg->tol };
    memset(d, 0, sizeof *d);
    d->fixating = epi__is_zero1(u, 8, Vu, dg);
    d->fixating_strict = epi__is_zero1(u, 8, NULL, &strict);
    if (d->fixating) {
        /* |F^T k|^2 - |F k|^2 = u6^2 + u7^2 - u2^2 - u5^2 */
        const int idx[4] = { 2, 5, 6, 7 };
        const double grad[4] = { -2.0 * u[2], -2.0 * u[5], 2.0 * u[6], 2.0 * u[7] };
        double g = u[6] * u[6] + u[7] * u[7] - u[2] * u[2] - u[5] * u[5];
        d->symmetric = epi__is_zero(g, idx, grad, 4, Vu, dg);
        d->advancing = (epi__is_zero1(u, 6, Vu, dg) && epi__is_zero1(u, 7, Vu, dg)) ||
                       (epi__is_zero1(u, 2, Vu, dg) && epi__is_zero1(u, 5, Vu, dg));
    }
    {
        /* F + F^T = 0: the pure translation of one camera (K^-T [t]x K^-1
         * is skew in any pixel frame shared by the two images) */
        const int i01[2] = { 1, 3 }, i02[2] = { 2, 6 }, i12[2] = { 5, 7 };
        const double g2[2] = { 1.0, 1.0 };
        d->pure_translation = d->fixating && epi__is_zero1(u, 0, Vu, dg) && epi__is_zero1(u, 4, Vu, dg) &&
                              epi__is_zero(u[1] + u[3], i01, g2, 2, Vu, dg) &&
                              epi__is_zero(u[2] + u[6], i02, g2, 2, Vu, dg) &&
                              epi__is_zero(u[5] + u[7], i12, g2, 2, Vu, dg);
    }
}

/* --------------------------------------------------------------------- */
/* The whole focal step                                                   */
/* --------------------------------------------------------------------- */

static const char *epi__method_name(int method)
{
    return method == EPI__FOCAL_FREE ? "free" : (method == EPI__FOCAL_EQUALISED ? "equalised" : "fixed");
}

epi_status epi__focal_compute(epi__msg *msg, int method, const double F[9], const double pp1[2],
                              const double pp2[2], const double *VF, double f0_guess, const epi__degen *dg,
                              double f_out[2], double sd_out[2])
{
    epi__frame fr;
    double u[9], Vu[81], f[2], fg[2];
    epi__diag dgn;
    epi_status st;
    int k, j, strict;

    fr.c1x = pp1[0]; fr.c1y = pp1[1];
    fr.c2x = pp2[0]; fr.c2y = pp2[1];
    fr.f0 = (f0_guess > 0.0 && isfinite(f0_guess)) ? f0_guess : 1.0;

    /* pass 1, for conditioning only: f0 = the focal length it finds. Not
     * in a failure mode: the "focal length" found there is any number
     * (noise-free advancing or translating cameras gave 1e-9..1e-3 px, a
     * frame in which pass 2 could no longer see the failure mode) */
    epi__frame_F_to_u_cov(&fr, F, NULL, u, NULL);
    epi__diagnose(u, NULL, dg, &dgn);
    if (!dgn.pure_translation && !dgn.symmetric && !dgn.advancing &&
        epi__focal_at(method, u, fr.f0, dgn.fixating_strict, fg) == EPI_OK) {
        double fm = sqrt(fg[0] * fg[1]);
        if (fm > 1e-6 * fr.f0 && fm < 1e6 * fr.f0)
            fr.f0 = fm;
    }

    /* pass 2 */
    epi__frame_F_to_u_cov(&fr, F, VF, u, VF != NULL ? Vu : NULL);
    if (!epi__all_finite(u, 9) || epi__norm9(u) == 0.0)
        return epi__fail(msg, EPI_E_NUMERICAL, "F is zero or not finite in the principal-point frame");
    epi__diagnose(u, VF != NULL ? Vu : NULL, dg, &dgn);
    EPI_FAIL_IF(dgn.pure_translation, msg, EPI_E_PURE_TRANSLATION,
                "%s focal length method: F is skew-symmetric (pure translation, parallel optical axes): "
                "the focal lengths cannot be computed even if f1 = f2; give the focal lengths",
                epi__method_name(method));
    EPI_FAIL_IF(dgn.symmetric, msg, EPI_E_SYMMETRIC,
                "%s focal length method: the configuration is fixating and symmetric ((k, Fk) = %.3g, "
                "|F^T k| ~ |F k|): focal length cannot be computed for a fixating, symmetric configuration; "
                "give the focal lengths", epi__method_name(method), u[8]);
    if (method != EPI__FOCAL_FIXED) {
        EPI_FAIL_IF(dgn.advancing, msg, EPI_E_ADVANCING_CAMERA,
                    "%s focal length method: an epipole is at the principal point (advancing camera): "
                    "use the fixed focal length method or give the focal lengths", epi__method_name(method));
        EPI_FAIL_IF(dgn.fixating, msg, EPI_E_FIXATING,
                    "%s focal length method: fixating configuration ((k, Fk) = %.3g is zero within the noise): "
                    "f1 and f2 cannot be separated; use the fixed focal length method or give the focal lengths",
                    epi__method_name(method), u[8]);
    }
    strict = dgn.fixating_strict;
    st = epi__focal_at(method, u, fr.f0, strict, f);
    if (st == EPI_E_FOCAL_IMAGINARY)
        return epi__fail(msg, st, "%s focal length method: imaginary focal length (1 + xi <= 0 in eq. %s): "
                         "check the principal points, try another method, or give the focal lengths",
                         epi__method_name(method), method == EPI__FOCAL_FIXED ? "4.39" : "4.30");
    if (st == EPI_E_SYMMETRIC)
        return epi__fail(msg, st, "fixed focal length method: (4.37) is undefined (|F^T k| = |F k|): "
                         "symmetric configuration; give the focal lengths");
    if (st < 0)
        return epi__fail(msg, st, "%s focal length method: the formula is undefined for this F",
                         epi__method_name(method));

    if (VF != NULL && sd_out != NULL) {
        /* first-order propagation: d f = grad_u f . du, grad by central
         * differences on the 9 entries of u (f is homogeneous of degree 0
         * in u and V[u] lives on the tangent space, so the components of
         * grad normal to it do not contribute) */
        const double h = 1e-6;
        double g[2][9], var[2] = { 0.0, 0.0 };
        int ok = 1;
        for (k = 0; k < 9 && ok; k++) {
            double up[9], um[9], fp[2], fmn[2];
            memcpy(up, u, sizeof up);
            memcpy(um, u, sizeof um);
            up[k] += h;
            um[k] -= h;
            if (epi__focal_at(method, up, fr.f0, strict, fp) != EPI_OK ||
                epi__focal_at(method, um, fr.f0, strict, fmn) != EPI_OK) {
                ok = 0;
                break;
            }
            g[0][k] = (fp[0] - fmn[0]) / (2.0 * h);
            g[1][k] = (fp[1] - fmn[1]) / (2.0 * h);
        }
        for (j = 0; j < 2 && ok; j++) {
            var[j] = epi__quadform(9, Vu, g[j]);
            if (!(var[j] >= 0.0) || !isfinite(var[j]))
                var[j] = var[j] < 0.0 && var[j] > -1e-30 ? 0.0 : HUGE_VAL;
        }
        sd_out[0] = ok ? sqrt(var[0]) : HUGE_VAL;
        sd_out[1] = ok ? sqrt(var[1]) : HUGE_VAL;
    }
    f_out[0] = f[0];
    f_out[1] = f[1];
    return EPI_OK;
}

/* --------------------------------------------------------------------- */
/* Public building blocks                                                 */
/* --------------------------------------------------------------------- */

static epi_status epi__focal_public(int method, const double F[9], const double pp1[2], const double pp2[2],
                                    const double *cov_F, double *f_out, double *sd_out, int nout)
{
    epi__degen dg = { EPI__DEGEN_Z_DEFAULT, EPI__DEGEN_TOL_DEFAULT };
    double f[2], sd[2] = { 0.0, 0.0 }, guess;
    size_t bo = (size_t)nout * sizeof(double);
    epi_status st;
    if (F == NULL || pp1 == NULL || pp2 == NULL || f_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!epi__all_finite(F, 9) || !epi__all_finite(pp1, 2) || !epi__all_finite(pp2, 2) ||
        (cov_F != NULL && !epi__all_finite(cov_F, 81)))
        return EPI_E_NONFINITE;
    if (epi__overlaps(f_out, bo, F, 9 * sizeof(double)) || epi__overlaps(f_out, bo, pp1, 2 * sizeof(double)) ||
        epi__overlaps(f_out, bo, pp2, 2 * sizeof(double)) ||
        (cov_F != NULL && epi__overlaps(f_out, bo, cov_F, 81 * sizeof(double))) ||
        (sd_out != NULL && (epi__overlaps(sd_out, bo, F, 9 * sizeof(double)) ||
                            epi__overlaps(sd_out, bo, f_out, bo) ||
                            epi__overlaps(sd_out, bo, pp1, 2 * sizeof(double)) ||
                            epi__overlaps(sd_out, bo, pp2, 2 * sizeof(double)) ||
                            (cov_F != NULL && epi__overlaps(sd_out, bo, cov_F, 81 * sizeof(double))))))
        return EPI_E_ALIASING;
    if (epi__norm9(F) == 0.0)
        return EPI_E_INVALID_ARG;
    /* the image scale is of the order of the distance of the principal
     * point from the corner; only the conditioning of pass 1 depends on it */
    guess = sqrt(0.5 * (pp1[0] * pp1[0] + pp1[1] * pp1[1] + pp2[0] * pp2[0] + pp2[1] * pp2[1]));
    if (!(guess >= 1.0))
        guess = 1.0;
    st = epi__focal_compute(NULL, method, F, pp1, pp2, cov_F, guess, &dg, f, sd);
    if (st < 0)
        return st;
    memcpy(f_out, f, bo);
    if (sd_out != NULL && cov_F != NULL)
        memcpy(sd_out, sd, bo);
    return EPI_OK;
}

epi_status epi_focal_free(const double F[9], const double pp1[2], const double pp2[2], const double *cov_F,
                          double f_out[2], double sd_out[2])
{
    return epi__focal_public(EPI__FOCAL_FREE, F, pp1, pp2, cov_F, f_out, sd_out, 2);
}

epi_status epi_focal_equalised(const double F[9], const double pp1[2], const double pp2[2], const double *cov_F,
                               double *f_out, double *sd_out)
{
    return epi__focal_public(EPI__FOCAL_EQUALISED, F, pp1, pp2, cov_F, f_out, sd_out, 1);
}

epi_status epi_focal_fixed(const double F[9], const double pp1[2], const double pp2[2], const double *cov_F,
                           double *f_out, double *sd_out)
{
    return epi__focal_public(EPI__FOCAL_FIXED, F, pp1, pp2, cov_F, f_out, sd_out, 1);
}

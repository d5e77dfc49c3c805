/* The epi_fmat handle: parameters, argument checks, the choice of method,
 * and the results users read back. */
#include <float.h>
#include <stdlib.h>

#include "methods.h"

struct epi_fmat {
    epi__allocator alloc;
    epi__msg msg;
    /* parameters, indexed by key - EPI_FMAT_METHOD */
    double param[10];
    /* results of the last successful estimate */
    int has_result;
    double u[9];           /* paper representation of the result */
    double M[81];          /* sum xi xi^T / (u, V0 u) at u, for the covariance */
    epi__frame fr;
    double info[11];       /* indexed by key - EPI_FMAT_INFO_RESIDUAL */
    int has_reprojection;
};

typedef struct epi__param_spec {
    double lo, hi, def;
    int integer;
} epi__param_spec;

#define EPI__NPARAM 10
static const epi__param_spec epi__fmat_params[EPI__NPARAM] = {
    /* METHOD */ { 0, 8, EPI_FMAT_METHOD_EFNS, 1 },
    /* INIT */ { 0, 2, EPI_FMAT_INIT_TAUBIN, 1 },
    /* ML_SOLVER */ { 0, 2, EPI_FMAT_SOLVER_FNS, 1 },
    /* F0 */ { 0, 1e15, 0, 0 },
    /* MAX_ITER */ { 1, 100000, 100, 1 },
    /* TOL */ { 1e-16, 1, 1e-10, 0 },
    /* CENTERING */ { 0, 1, EPI_FMAT_CENTER_CENTROID, 1 },
    /* CENTER_X */ { -1e15, 1e15, 0, 0 },
    /* CENTER_Y */ { -1e15, 1e15, 0, 0 },
    /* HOMOGRAPHY_CHECK */ { 0, 1, 1, 1 },
};

static int epi__fmat_param_index(epi_fmat_param p)
{
    int k = (int)p - (int)EPI_FMAT_METHOD;
    return (k >= 0 && k < EPI__NPARAM) ? k : -1;
}

epi_fmat *epi_fmat_create(void)
{
    epi_fmat *est = (epi_fmat *)epi__alloc_array(&epi__default_allocator, 1, sizeof(epi_fmat));
    int k;
    if (est == NULL)
        return NULL;
    memset(est, 0, sizeof *est);
    est->alloc = epi__default_allocator;
    for (k = 0; k < EPI__NPARAM; k++)
        est->param[k] = epi__fmat_params[k].def;
    return est;
}

void epi_fmat_free(epi_fmat *est)
{
    epi__allocator a;
    if (est == NULL)
        return;
    a = est->alloc;
    epi__release(&a, est);
}

epi_status epi_fmat_param_bounds(epi_fmat_param p, double *lo_out, double *hi_out)
{
    int k = epi__fmat_param_index(p);
    if (k < 0 || lo_out == NULL || hi_out == NULL)
        return EPI_E_INVALID_ARG;
    *lo_out = epi__fmat_params[k].lo;
    *hi_out = epi__fmat_params[k].hi;
    return EPI_OK;
}

epi_status epi_fmat_set_param(epi_fmat *est, epi_fmat_param p, double value)
{
    int k = epi__fmat_param_index(p);
    if (est == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&est->msg);
    EPI_FAIL_IF(k < 0, &est->msg, EPI_E_INVALID_ARG, "unknown epi_fmat parameter %d", (int)p);
    EPI_FAIL_IF(!(value >= epi__fmat_params[k].lo && value <= epi__fmat_params[k].hi), &est->msg,
                EPI_E_INVALID_ARG, "parameter %d = %g is outside [%g, %g]", (int)p, value,
                epi__fmat_params[k].lo, epi__fmat_params[k].hi);
    EPI_FAIL_IF(epi__fmat_params[k].integer && !epi__is_integer(value), &est->msg, EPI_E_INVALID_ARG,
                "parameter %d must be an integer, got %g", (int)p, value);
    est->param[k] = value;
    return EPI_OK;
}

epi_status epi_fmat_get_param(const epi_fmat *est, epi_fmat_param p, double *value_out)
{
    int k = epi__fmat_param_index(p);
    if (est == NULL || value_out == NULL || k < 0)
        return EPI_E_INVALID_ARG;
    *value_out = est->param[k];
    return EPI_OK;
}

const char *epi_fmat_last_message(const epi_fmat *est)
{
    if (est == NULL)
        return "epi_fmat handle is NULL";
    return est->msg.text;
}

#define EPI__P(est, key) ((est)->param[(key) - EPI_FMAT_METHOD])
#define EPI__INFO(est, key) ((est)->info[(key) - EPI_FMAT_INFO_RESIDUAL])

/* The unconstrained or constrained start chosen by EPI_FMAT_INIT. */
static epi_status epi__fmat_start(epi_fmat *est, const epi__data *d, int init, const epi__opts *o,
                                  const double u_ls[9], double u[9], int *converged)
{
    epi__iterinfo it;
    if (init == EPI_FMAT_INIT_LS) {
        memcpy(u, u_ls, 9 * sizeof(double));
        return EPI_OK;
    }
    EPI_TRY(epi__fmat_taubin(&est->msg, d, u));
    if (init == EPI_FMAT_INIT_ML_OPTIMAL) {
        EPI_TRY(epi__fmat_ml(&est->msg, d, u, o, &it));
        *converged &= it.converged;
        EPI_TRY(epi__fmat_optimal_correct(&est->msg, d, u, o, &it));
        *converged &= it.converged;
        EPI_TRY(epi__fmat_svd_correct(&est->msg, u));
    }
    return EPI_OK;
}

/* Run the configured method on d; u receives the (rank-2) result. */
static epi_status epi__fmat_run(epi_fmat *est, const epi__data *d, const double u_ls[9], double u[9], double *tilde,
                                int *iterations, int *converged, int *method_used, double *reproj)
{
    const int method = (int)EPI__P(est, EPI_FMAT_METHOD);
    const int init = (int)EPI__P(est, EPI_FMAT_INIT);
    epi__opts o;
    epi__iterinfo it = { 0, 1 };
    o.max_iter = (int)EPI__P(est, EPI_FMAT_MAX_ITER);
    o.tol = EPI__P(est, EPI_FMAT_TOL);
    o.solver = (int)EPI__P(est, EPI_FMAT_ML_SOLVER);
    *method_used = method;
    *converged = 1;
    switch (method) {
    case EPI_FMAT_METHOD_LS:
        memcpy(u, u_ls, 9 * sizeof(double));
        break;
    case EPI_FMAT_METHOD_TAUBIN:
        EPI_TRY(epi__fmat_taubin(&est->msg, d, u));
        break;
    case EPI_FMAT_METHOD_ML_SVD:
    case EPI_FMAT_METHOD_ML_OPTIMAL:
        EPI_FAIL_IF(init == EPI_FMAT_INIT_ML_OPTIMAL, &est->msg, EPI_E_INVALID_ARG,
                    "EPI_FMAT_INIT_ML_OPTIMAL is not an initial value for the ML methods");
        EPI_TRY(epi__fmat_start(est, d, init, &o, u_ls, u, converged));
        EPI_TRY(epi__fmat_ml(&est->msg, d, u, &o, &it));
        *converged &= it.converged;
        if (method == EPI_FMAT_METHOD_ML_OPTIMAL) {
            int ml_iter = it.iterations;
            EPI_TRY(epi__fmat_optimal_correct(&est->msg, d, u, &o, &it));
            *converged &= it.converged;
            it.iterations = ml_iter;
        }
        break;
    case EPI_FMAT_METHOD_LM7:
        EPI_TRY(epi__fmat_start(est, d, init, &o, u_ls, u, converged));
        EPI_TRY(epi__fmat_lm7(&est->msg, d, u, &o, &it));
        *converged &= it.converged;
        break;
    case EPI_FMAT_METHOD_CFNS:
        EPI_TRY(epi__fmat_start(est, d, init, &o, u_ls, u, converged));
        EPI_TRY(epi__fmat_cfns(&est->msg, d, u, &o, &it));
        *converged &= it.converged;
        break;
    case EPI_FMAT_METHOD_EFNS:
        EPI_TRY(epi__fmat_start(est, d, init, &o, u_ls, u, converged));
        EPI_TRY(epi__fmat_efns(&est->msg, d, u, &o, &it));
        *converged &= it.converged;
        break;
    case EPI_FMAT_METHOD_HYBRID: {
        /* section 6: LM7 from optimally corrected ML, and EFNS; the smaller J wins */
        double ua[9], ub[9];
        int ca = 1, cb = 1;
        epi__iterinfo ita, itb;
        EPI_TRY(epi__fmat_start(est, d, EPI_FMAT_INIT_ML_OPTIMAL, &o, u_ls, ua, &ca));
        EPI_TRY(epi__fmat_lm7(&est->msg, d, ua, &o, &ita));
        ca &= ita.converged;
        EPI_TRY(epi__fmat_start(est, d, init, &o, u_ls, ub, &cb));
        EPI_TRY(epi__fmat_efns(&est->msg, d, ub, &o, &itb));
        cb &= itb.converged;
        EPI_TRY(epi__fmat_svd_correct(&est->msg, ua));
        EPI_TRY(epi__fmat_svd_correct(&est->msg, ub));
        if (epi__residual(d, ua) < epi__residual(d, ub)) {
            memcpy(u, ua, 9 * sizeof(double));
            *method_used = EPI_FMAT_METHOD_LM7;
            *converged = ca;
            it = ita;
        } else {
            memcpy(u, ub, 9 * sizeof(double));
            *method_used = EPI_FMAT_METHOD_EFNS;
            *converged = cb;
            it = itb;
        }
        break;
    }
    case EPI_FMAT_METHOD_GOLD_STANDARD:
        EPI_TRY(epi__fmat_start(est, d, init, &o, u_ls, u, converged));
        EPI_TRY(epi__fmat_gold_standard(&est->msg, d, u, &o, &it, tilde, reproj, method_used));
        *converged &= it.converged;
        break;
    default:
        return epi__fail(&est->msg, EPI_E_INVALID_ARG, "unknown method %d", method);
    }
    *iterations = it.iterations;
    /* every method returns rank 2: SVD correction is the last step of LS,
     * Taubin and ML_SVD (by definition), and removes the rounding-level
     * residue of det F left by the constrained methods */
    return epi__fmat_svd_correct(&est->msg, u);
}

epi_status epi_fmat_estimate(epi_fmat *est, const double *x1, const double *x2, size_t n, double F_out[9])
{
    epi__data d;
    double u[9], u_ls[9], ls_eval[9], M[81], F[9], U[9], s[3], V[9], J = 0.0, reproj = 0.0, J_H = 0.0;
    double *tilde = NULL;
    int iterations = 0, converged = 1, method_used = 0, method, homography = 0;
    epi_status st;

    if (est == NULL)
        return EPI_E_INVALID_ARG;
    method = (int)EPI__P(est, EPI_FMAT_METHOD);
    epi__msg_clear(&est->msg);
    est->has_result = 0;
    EPI_FAIL_IF(F_out == NULL, &est->msg, EPI_E_INVALID_ARG, "F_out must not be NULL");
    EPI_TRY(epi__check_points(&est->msg, x1, x2, n));
    EPI_FAIL_IF(epi__overlaps(F_out, 9 * sizeof(double), x1, 2 * n * sizeof(double)) ||
                    epi__overlaps(F_out, 9 * sizeof(double), x2, 2 * n * sizeof(double)),
                &est->msg, EPI_E_ALIASING, "F_out overlaps x1 or x2");

    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    EPI_TRY(epi__frame_init(&est->msg, &d.fr, x1, x2, n, EPI__P(est, EPI_FMAT_CENTERING) == EPI_FMAT_CENTER_GIVEN,
                            EPI__P(est, EPI_FMAT_CENTER_X), EPI__P(est, EPI_FMAT_CENTER_Y),
                            EPI__P(est, EPI_FMAT_F0)));
    /* least squares first: it tests the rank of the data, and is the LS
     * method's result and the LS initial value */
    EPI_TRY(epi__fmat_ls_checked(&est->msg, &d, u_ls, ls_eval));

    if (method == EPI_FMAT_METHOD_GOLD_STANDARD) {
        tilde = (double *)epi__alloc_array(&est->alloc, 4 * n, sizeof(double));
        EPI_FAIL_IF(tilde == NULL, &est->msg, EPI_E_NO_MEMORY, "cannot allocate %zu corrections", 4 * n);
    }
    st = epi__fmat_run(est, &d, u_ls, u, tilde, &iterations, &converged, &method_used, &reproj);
    epi__release(&est->alloc, tilde);
    if (st < 0)
        return st;

    /* results: residual J (eq. 14 in px^2) and M for the covariance */
    if (epi__accum_ml(&d, u, M, NULL, &J) < 0 || !isfinite(J))
        return epi__fail(&est->msg, EPI_E_NUMERICAL, "the residual of the result is not finite");
    if (EPI__P(est, EPI_FMAT_HOMOGRAPHY_CHECK) != 0.0 && epi__fmat_homography_screen(ls_eval)) {
        EPI_FAIL_IF(epi__fmat_homography_residual(&d, &J_H) < 0, &est->msg, EPI_E_NUMERICAL,
                    "the homography test failed numerically");
        homography = epi__fmat_prefers_homography(J, J_H, n);
    }
    epi__frame_u_to_F(&d.fr, u, F);
    EPI_FAIL_IF(!epi__all_finite(F, 9) || epi__la_svd3(F, U, s, V) < 0, &est->msg, EPI_E_NUMERICAL,
                "the result is not finite");

    memcpy(est->u, u, sizeof u);
    memcpy(est->M, M, sizeof M);
    est->fr = d.fr;
    EPI__INFO(est, EPI_FMAT_INFO_RESIDUAL) = J;
    EPI__INFO(est, EPI_FMAT_INFO_REPROJECTION_ERROR) = reproj;
    est->has_reprojection = (method == EPI_FMAT_METHOD_GOLD_STANDARD);
    EPI__INFO(est, EPI_FMAT_INFO_SIGMA) = sqrt(J / (double)(n - 7));
    EPI__INFO(est, EPI_FMAT_INFO_ITERATIONS) = iterations;
    EPI__INFO(est, EPI_FMAT_INFO_CONVERGED) = converged;
    EPI__INFO(est, EPI_FMAT_INFO_METHOD_USED) = method_used;
    EPI__INFO(est, EPI_FMAT_INFO_N) = (double)n;
    EPI__INFO(est, EPI_FMAT_INFO_F0) = d.fr.f0;
    EPI__INFO(est, EPI_FMAT_INFO_RANK_RATIO) = s[2] / s[0];
    EPI__INFO(est, EPI_FMAT_INFO_HOMOGRAPHY_RESIDUAL) = J_H;
    EPI__INFO(est, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED) = homography;
    est->has_result = 1;
    memcpy(F_out, F, sizeof F);
    if (!converged)
        return epi__fail(&est->msg, EPI_W_NOT_CONVERGED,
                         "method %d did not converge within %d iterations; the last iterate is returned",
                         method, (int)EPI__P(est, EPI_FMAT_MAX_ITER));
    if (homography)
        return epi__fail(&est->msg, EPI_W_HOMOGRAPHY,
                         "a homography explains the correspondences as well as F (residual %.6g vs %.6g px^2, "
                         "geometric AIC): planar scene or pure rotation; F is not reliable",
                         J_H, J);
    return EPI_OK;
}

epi_status epi_fmat_get_info(const epi_fmat *est, epi_fmat_info key, double *value_out)
{
    int k = (int)key - (int)EPI_FMAT_INFO_RESIDUAL;
    if (est == NULL || value_out == NULL || k < 0 || k > (int)(EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED - EPI_FMAT_INFO_RESIDUAL))
        return EPI_E_INVALID_ARG;
    if (!est->has_result || (key == EPI_FMAT_INFO_REPROJECTION_ERROR && !est->has_reprojection))
        return EPI_E_NO_RESULT;
    *value_out = est->info[k];
    return EPI_OK;
}

epi_status epi_fmat_covariance(const epi_fmat *est, double cov_out[81])
{
    double Vu[81], VF[81], sigma;
    if (est == NULL || cov_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    sigma = EPI__INFO(est, EPI_FMAT_INFO_SIGMA);
    if (epi__cov_u_from_M(est->u, est->M, sigma * sigma, Vu) < 0)
        return EPI_E_NUMERICAL;
    epi__frame_cov_to_F(&est->fr, est->u, Vu, VF);
    if (!epi__all_finite(VF, 81))
        return EPI_E_NUMERICAL;
    memcpy(cov_out, VF, sizeof VF);
    return EPI_OK;
}

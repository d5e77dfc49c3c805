/* SPDX-License-Identifier: BSD-3-Clause */
/* The epi_fmat handle: parameters, argument checks, the choice of method,
 * robust estimation (robust.c) around it, and the results users read back. */
#include <float.h>
#include <stdlib.h>

#include "methods.h"

struct epi_fmat {
    epi__allocator alloc;
    epi__msg msg;
    /* parameters, indexed by epi__fmat_param_index */
    double param[17];
    /* results of the last successful estimate */
    int has_result;
    double u[9];           /* paper representation of the result */
    double M[81];          /* sum xi xi^T / (u, V0 u) at u, for the covariance */
    epi__frame fr;
    double info[16];       /* indexed by key - EPI_FMAT_INFO_RESIDUAL */
    int has_reprojection;
    int has_robust;        /* the result came from robust estimation: mask and robust info are valid */
    size_t n;              /* correspondences of the result */
    unsigned char *mask;   /* inlier mask of a robust result (owned, mask_cap bytes) */
    size_t mask_cap;
    uint64_t rng;          /* robust sampling, seeded from EPI_FMAT_SEED at every estimate */
};

typedef struct epi__param_spec {
    double lo, hi, def;
    int integer;
} epi__param_spec;

/* 100..109, then the robust ones 120..126 */
#define EPI__NPARAM_CORE 10
#define EPI__NPARAM 17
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
    /* ROBUST */ { 0, 4, EPI_FMAT_ROBUST_NONE, 1 },
    /* ROBUST_THRESHOLD */ { 1e-12, 1e12, 3.0, 0 },
    /* ROBUST_CONFIDENCE */ { 0, 1, 0.999, 0 },
    /* ROBUST_MAX_TRIALS */ { 1, 1e9, 100000, 1 },
    /* ROBUST_ADAPTIVE */ { 0, 1, 1, 1 },
    /* SEED: integers a double holds exactly */ { 0, 9007199254740991.0, 0, 1 },
    /* ROBUST_DEGENERACY_CHECK */ { 0, 1, 1, 1 },
};

/* the methods whose result is (near) the constrained minimum of J */
static int epi__fmat_minimises_J(int method)
{
    return method == EPI_FMAT_METHOD_ML_OPTIMAL || method == EPI_FMAT_METHOD_LM7 ||
           method == EPI_FMAT_METHOD_EFNS || method == EPI_FMAT_METHOD_HYBRID ||
           method == EPI_FMAT_METHOD_GOLD_STANDARD;
}

static int epi__fmat_param_index(epi_fmat_param p)
{
    /* in long long: a key near INT_MIN must not overflow the subtraction */
    long long k = (long long)p - (long long)EPI_FMAT_METHOD;
    if (k >= 0 && k < EPI__NPARAM_CORE)
        return (int)k;
    k = (long long)p - (long long)EPI_FMAT_ROBUST;
    return (k >= 0 && k < EPI__NPARAM - EPI__NPARAM_CORE) ? EPI__NPARAM_CORE + (int)k : -1;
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
    epi__release(&a, est->mask);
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

#define EPI__P(est, key) ((est)->param[epi__fmat_param_index(key)])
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

/* Run the configured method on d; u receives the (rank-2) result. warm: the
 * iterations start from u_ls, a vector close to the result (the local
 * optimisation of robust estimation), instead of EPI_FMAT_INIT. */
static epi_status epi__fmat_run(epi_fmat *est, const epi__data *d, const double u_ls[9], int warm, double u[9],
                                double *tilde, int *iterations, int *converged, int *method_used, double *reproj)
{
    const int method = (int)EPI__P(est, EPI_FMAT_METHOD);
    const int init = warm ? EPI_FMAT_INIT_LS : (int)EPI__P(est, EPI_FMAT_INIT);
    epi__opts o;
    epi__iterinfo it = { 0, 1 };
    o.max_iter = (int)EPI__P(est, EPI_FMAT_MAX_ITER);
    o.tol = EPI__P(est, EPI_FMAT_TOL);
    o.trial = warm;
    if (warm) /* a trial fit only ranks and classifies points: one step from a close start */
        o.max_iter = 1;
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
        EPI_TRY(epi__fmat_start(est, d, warm ? init : EPI_FMAT_INIT_ML_OPTIMAL, &o, u_ls, ua, &ca));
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

/* One fit of the configured method: what epi_fmat_estimate computes on the
 * points it is given (all of them, or the inliers of a robust estimate). */
typedef struct epi__fit {
    double u[9];   /* paper representation of the result */
    double M[81];  /* sum xi xi^T / (u, V0 u) at u, for the covariance */
    double F[9];   /* the user's F */
    double s[3];   /* its singular values */
    epi__frame fr;
    double J, J_H, reproj;
    int iterations, converged, method_used, homography;
} epi__fit;

/* F_start != NULL: a trial fit of robust estimation, started from F_start
 * (user F) when the method iterates; only r->F is computed. */
static epi_status epi__fmat_fit(epi_fmat *est, const double *x1, const double *x2, size_t n, const double *F_start,
                                epi__fit *r)
{
    epi__data d;
    double u_ls[9], ls_eval[9], U[9], V[9];
    double *tilde = NULL;
    const int method = (int)EPI__P(est, EPI_FMAT_METHOD);
    const int warm = F_start != NULL && method != EPI_FMAT_METHOD_LS && method != EPI_FMAT_METHOD_TAUBIN;
    epi_status st;

    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    EPI_TRY(epi__frame_init(&est->msg, &d.fr, x1, x2, n, EPI__P(est, EPI_FMAT_CENTERING) == EPI_FMAT_CENTER_GIVEN,
                            EPI__P(est, EPI_FMAT_CENTER_X), EPI__P(est, EPI_FMAT_CENTER_Y),
                            EPI__P(est, EPI_FMAT_F0)));
    /* least squares first: it tests the rank of the data, and is the LS
     * method's result and the LS initial value */
    if (warm)
        epi__frame_F_to_u(&d.fr, F_start, u_ls);
    else
        EPI_TRY(epi__fmat_ls_checked(&est->msg, &d, u_ls, ls_eval));

    if (method == EPI_FMAT_METHOD_GOLD_STANDARD) {
        tilde = (double *)epi__alloc_array(&est->alloc, 4 * n, sizeof(double));
        EPI_FAIL_IF(tilde == NULL, &est->msg, EPI_E_NO_MEMORY, "cannot allocate %zu corrections", 4 * n);
    }
    r->reproj = 0.0;
    r->iterations = 0;
    r->converged = 1;
    r->method_used = 0;
    st = epi__fmat_run(est, &d, u_ls, warm, r->u, tilde, &r->iterations, &r->converged, &r->method_used,
                       &r->reproj);
    epi__release(&est->alloc, tilde);
    if (st < 0)
        return st;
    if (F_start != NULL) {
        epi__frame_u_to_F(&d.fr, r->u, r->F);
        EPI_FAIL_IF(!epi__all_finite(r->F, 9), &est->msg, EPI_E_NUMERICAL, "the result is not finite");
        return EPI_OK;
    }

    /* results: residual J (eq. 14 in px^2) and M for the covariance */
    r->J = 0.0;
    r->J_H = 0.0;
    r->homography = 0;
    if (epi__accum_ml(&d, r->u, r->M, NULL, &r->J) < 0 || !isfinite(r->J))
        return epi__fail(&est->msg, EPI_E_NUMERICAL, "the residual of the result is not finite");
    /* The test compares J_H with the noise estimated from J: it needs the
     * minimum of J, which the SVD-corrected methods (LS, TAUBIN, ML_SVD and
     * CFNS, which ends like ML_SVD) do not reach: their larger J made
     * the test fire on 2% of two-planes estimates (bench/accuracy). */
    if (EPI__P(est, EPI_FMAT_HOMOGRAPHY_CHECK) != 0.0 && epi__fmat_minimises_J(method) &&
        epi__fmat_homography_screen(ls_eval)) {
        EPI_FAIL_IF(epi__fmat_homography_residual(&d, &r->J_H) < 0, &est->msg, EPI_E_NUMERICAL,
                    "the homography test failed numerically");
        r->homography = epi__fmat_prefers_homography(r->J, r->J_H, n);
    }
    epi__frame_u_to_F(&d.fr, r->u, r->F);
    EPI_FAIL_IF(!epi__all_finite(r->F, 9) || epi__la_svd3(r->F, U, r->s, V) < 0, &est->msg, EPI_E_NUMERICAL,
                "the result is not finite");
    r->fr = d.fr;
    return EPI_OK;
}

/* robust.c calls back here for its local optimisation and final refit */
typedef struct epi__fit_ctx {
    epi_fmat *est;
    epi__fit *r;     /* the result of the last final fit (F_start == NULL) */
    epi__fit trial;  /* scratch for the trial fits */
} epi__fit_ctx;

static epi_status epi__fmat_fit_cb(void *ctx, const double *F_start, const double *x1, const double *x2, size_t m,
                                   double F_out[9])
{
    epi__fit_ctx *c = (epi__fit_ctx *)ctx;
    epi__fit *r = F_start == NULL ? c->r : &c->trial;
    EPI_TRY(epi__fmat_fit(c->est, x1, x2, m, F_start, r));
    memcpy(F_out, r->F, sizeof r->F);
    return EPI_OK;
}

/* Robust estimation: samples in the frame of all points, the configured
 * method on the inliers (r holds that fit), the mask into est->mask. */
static epi_status epi__fmat_robust(epi_fmat *est, const double *x1, const double *x2, size_t n, epi__fit *r,
                                   epi__robust_info *info)
{
    epi__robust_opts o;
    epi__frame fr;
    epi__fit_ctx ctx;
    double F[9];
    o.kind = (int)EPI__P(est, EPI_FMAT_ROBUST);
    o.threshold = EPI__P(est, EPI_FMAT_ROBUST_THRESHOLD);
    o.confidence = EPI__P(est, EPI_FMAT_ROBUST_CONFIDENCE);
    o.max_trials = (long)EPI__P(est, EPI_FMAT_ROBUST_MAX_TRIALS);
    o.adaptive = EPI__P(est, EPI_FMAT_ROBUST_ADAPTIVE) != 0.0;
    o.degeneracy_check = EPI__P(est, EPI_FMAT_ROBUST_DEGENERACY_CHECK) != 0.0;
    o.seed = (uint64_t)EPI__P(est, EPI_FMAT_SEED);
    if (est->mask_cap < n) { /* the mask is kept by the handle, grown when needed */
        epi__release(&est->alloc, est->mask);
        est->mask_cap = 0;
        est->mask = (unsigned char *)epi__alloc_array(&est->alloc, n, 1);
        EPI_FAIL_IF(est->mask == NULL, &est->msg, EPI_E_NO_MEMORY, "cannot allocate the inlier mask of %zu bytes",
                    n);
        est->mask_cap = n;
    }
    EPI_TRY(epi__frame_init(&est->msg, &fr, x1, x2, n, EPI__P(est, EPI_FMAT_CENTERING) == EPI_FMAT_CENTER_GIVEN,
                            EPI__P(est, EPI_FMAT_CENTER_X), EPI__P(est, EPI_FMAT_CENTER_Y),
                            EPI__P(est, EPI_FMAT_F0)));
    ctx.est = est;
    ctx.r = r;
    return epi__robust_estimate(&est->msg, &est->alloc, &o, x1, x2, n, &fr, epi__fmat_fit_cb, &ctx, &est->rng,
                                est->mask, F, info);
}

epi_status epi_fmat_estimate(epi_fmat *est, const double *x1, const double *x2, size_t n, double F_out[9])
{
    epi__fit r;
    epi__robust_info ri;
    size_t n_fit = n;
    int method, robust;

    if (est == NULL)
        return EPI_E_INVALID_ARG;
    method = (int)EPI__P(est, EPI_FMAT_METHOD);
    robust = (int)EPI__P(est, EPI_FMAT_ROBUST);
    epi__msg_clear(&est->msg);
    est->has_result = 0;
    EPI_FAIL_IF(F_out == NULL, &est->msg, EPI_E_INVALID_ARG, "F_out must not be NULL");
    EPI_TRY(epi__check_points(&est->msg, x1, x2, n));
    EPI_FAIL_IF(epi__overlaps(F_out, 9 * sizeof(double), x1, 2 * n * sizeof(double)) ||
                    epi__overlaps(F_out, 9 * sizeof(double), x2, 2 * n * sizeof(double)),
                &est->msg, EPI_E_ALIASING, "F_out overlaps x1 or x2");

    memset(&ri, 0, sizeof ri);
    if (robust == EPI_FMAT_ROBUST_NONE) {
        EPI_TRY(epi__fmat_fit(est, x1, x2, n, NULL, &r));
    } else {
        EPI_TRY(epi__fmat_robust(est, x1, x2, n, &r, &ri));
        n_fit = ri.inliers;
    }

    memcpy(est->u, r.u, sizeof r.u);
    memcpy(est->M, r.M, sizeof r.M);
    est->fr = r.fr;
    EPI__INFO(est, EPI_FMAT_INFO_RESIDUAL) = r.J;
    EPI__INFO(est, EPI_FMAT_INFO_REPROJECTION_ERROR) = r.reproj;
    est->has_reprojection = (method == EPI_FMAT_METHOD_GOLD_STANDARD);
    EPI__INFO(est, EPI_FMAT_INFO_SIGMA) = sqrt(r.J / (double)(n_fit - 7));
    EPI__INFO(est, EPI_FMAT_INFO_ITERATIONS) = r.iterations;
    EPI__INFO(est, EPI_FMAT_INFO_CONVERGED) = r.converged;
    EPI__INFO(est, EPI_FMAT_INFO_METHOD_USED) = r.method_used;
    EPI__INFO(est, EPI_FMAT_INFO_N) = (double)n;
    EPI__INFO(est, EPI_FMAT_INFO_F0) = r.fr.f0;
    EPI__INFO(est, EPI_FMAT_INFO_RANK_RATIO) = r.s[2] / r.s[0];
    EPI__INFO(est, EPI_FMAT_INFO_HOMOGRAPHY_RESIDUAL) = r.J_H;
    EPI__INFO(est, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED) = r.homography;
    EPI__INFO(est, EPI_FMAT_INFO_INLIERS) = (double)n_fit;
    EPI__INFO(est, EPI_FMAT_INFO_TRIALS) = (double)ri.trials;
    EPI__INFO(est, EPI_FMAT_INFO_ROBUST_SCORE) = ri.score;
    EPI__INFO(est, EPI_FMAT_INFO_ROBUST_THRESHOLD) = ri.threshold;
    EPI__INFO(est, EPI_FMAT_INFO_DEGENERATE_SAMPLES) = (double)ri.degenerate;
    est->has_robust = (robust != EPI_FMAT_ROBUST_NONE);
    est->n = n;
    est->has_result = 1;
    memcpy(F_out, r.F, sizeof r.F);
    /* the homography is the cause when both apply: a degenerate scene is
     * also why the iterations wander */
    if (r.homography)
        return epi__fail(&est->msg, EPI_W_HOMOGRAPHY,
                         "a homography explains the %s as well as F (residual %.6g vs %.6g px^2): "
                         "planar scene or pure rotation; F is not reliable%s",
                         robust == EPI_FMAT_ROBUST_NONE ? "correspondences" : "inliers", r.J_H, r.J,
                         r.converged ? "" : " (the iterations did not converge either)");
    if (!r.converged)
        return epi__fail(&est->msg, EPI_W_NOT_CONVERGED,
                         "method %d did not converge (%d iterations, limit %d); the last iterate is returned",
                         method, r.iterations, (int)EPI__P(est, EPI_FMAT_MAX_ITER));
    return EPI_OK;
}

epi_status epi_fmat_get_info(const epi_fmat *est, epi_fmat_info key, double *value_out)
{
    long long k = (long long)key - (long long)EPI_FMAT_INFO_RESIDUAL; /* in long long: no overflow for any key */
    if (est == NULL || value_out == NULL || k < 0 ||
        k > (long long)(EPI_FMAT_INFO_DEGENERATE_SAMPLES - EPI_FMAT_INFO_RESIDUAL))
        return EPI_E_INVALID_ARG;
    if (!est->has_result || (key == EPI_FMAT_INFO_REPROJECTION_ERROR && !est->has_reprojection) ||
        ((key == EPI_FMAT_INFO_ROBUST_SCORE || key == EPI_FMAT_INFO_ROBUST_THRESHOLD) && !est->has_robust))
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

epi_status epi_fmat_inliers(const epi_fmat *est, unsigned char *mask_out, size_t n)
{
    if (est == NULL || mask_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!est->has_result)
        return EPI_E_NO_RESULT;
    if (n != est->n)
        return EPI_E_INVALID_ARG;
    if (est->has_robust)
        memcpy(mask_out, est->mask, n);
    else
        memset(mask_out, 1, n);
    return EPI_OK;
}

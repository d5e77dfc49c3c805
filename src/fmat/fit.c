/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * One estimate of F with the configured method: least squares first (the
 * rank test of the data, the LS result and the LS initial value), the
 * initial value chosen by EPI_FMAT_INIT, the method, the final SVD
 * correction, and the results the handle keeps (J of eq. 14, the matrix M
 * of the covariance, the homography test). Also the glue that lets robust
 * estimation (src/fmat/robust/) call this fit on its subsets.
 */
#include "fit.h"

/* the methods whose result is (near) the constrained minimum of J */
static int epi__fmat_minimises_J(int method)
{
    return method == EPI_FMAT_METHOD_ML_OPTIMAL || method == EPI_FMAT_METHOD_LM7 ||
           method == EPI_FMAT_METHOD_EFNS || method == EPI_FMAT_METHOD_HYBRID ||
           method == EPI_FMAT_METHOD_GOLD_STANDARD;
}

/* The unconstrained or constrained start chosen by EPI_FMAT_INIT; mono:
 * the monomial sums of d from the LS pass, or NULL. */
static epi_status epi__fmat_start(const epi__fitter *f, const epi__data *d, int init, const epi__opts *o,
                                  const double u_ls[9], const double *mono, double u[9], int *converged)
{
    epi__iterinfo it;
    if (init == EPI_FMAT_INIT_LS) {
        memcpy(u, u_ls, 9 * sizeof(double));
        return EPI_OK;
    }
    EPI_TRY(epi__fmat_taubin_from(f->msg, d, mono, u));
    if (init == EPI_FMAT_INIT_ML_OPTIMAL) {
        EPI_TRY(epi__fmat_ml(f->msg, d, u, o, &it));
        *converged &= it.converged;
        EPI_TRY(epi__fmat_optimal_correct(f->msg, d, u, o, &it));
        *converged &= it.converged;
        EPI_TRY(epi__fmat_svd_correct(f->msg, u));
    }
    return EPI_OK;
}

/* Section 6: LM7 from optimally corrected ML, and EFNS; the smaller J wins. */
static epi_status epi__fmat_hybrid(const epi__fitter *f, const epi__data *d, int init, int warm, const epi__opts *o,
                                   const double u_ls[9], const double *mono, epi__fit *r, epi__iterinfo *it)
{
    double ua[9], ub[9];
    int ca = 1, cb = 1;
    epi__iterinfo ita, itb;
    EPI_TRY(epi__fmat_start(f, d, warm ? init : EPI_FMAT_INIT_ML_OPTIMAL, o, u_ls, mono, ua, &ca));
    EPI_TRY(epi__fmat_lm7(f->msg, d, ua, o, &ita));
    ca &= ita.converged;
    EPI_TRY(epi__fmat_start(f, d, init, o, u_ls, mono, ub, &cb));
    EPI_TRY(epi__fmat_efns(f->msg, d, ub, o, &itb));
    cb &= itb.converged;
    EPI_TRY(epi__fmat_svd_correct(f->msg, ua));
    EPI_TRY(epi__fmat_svd_correct(f->msg, ub));
    if (epi__residual(d, ua) < epi__residual(d, ub)) {
        memcpy(r->u, ua, 9 * sizeof(double));
        r->method_used = EPI_FMAT_METHOD_LM7;
        r->converged = ca;
        *it = ita;
    } else {
        memcpy(r->u, ub, 9 * sizeof(double));
        r->method_used = EPI_FMAT_METHOD_EFNS;
        r->converged = cb;
        *it = itb;
    }
    return EPI_OK;
}

/* Run the configured method on d; r->u receives the (rank-2) result, and
 * r->iterations, converged, method_used, reproj its figures. warm: the
 * iterations start from u_ls, a vector close to the result (the local
 * optimisation of robust estimation), instead of EPI_FMAT_INIT. tilde:
 * the Gold Standard's 4n corrections (scratch). */
static epi_status epi__fmat_run(const epi__fitter *f, const epi__data *d, const double u_ls[9], const double *mono,
                                int warm, double *tilde, epi__fit *r)
{
    const epi__fmat_config *cfg = f->cfg;
    const int method = cfg->method;
    const int init = warm ? EPI_FMAT_INIT_LS : cfg->init;
    double *u = r->u;
    epi__opts o;
    epi__iterinfo it = { 0, 1 };
    o.max_iter = cfg->max_iter;
    o.tol = cfg->tol;
    o.trial = warm;
    if (warm) /* a trial fit only ranks and classifies points: one step from a close start */
        o.max_iter = 1;
    o.solver = cfg->solver;
    r->method_used = method;
    r->converged = 1;
    switch (method) {
    case EPI_FMAT_METHOD_LS:
        memcpy(u, u_ls, 9 * sizeof(double));
        break;
    case EPI_FMAT_METHOD_TAUBIN:
        EPI_TRY(epi__fmat_taubin_from(f->msg, d, mono, u));
        break;
    case EPI_FMAT_METHOD_ML_SVD:
    case EPI_FMAT_METHOD_ML_OPTIMAL:
        EPI_FAIL_IF(init == EPI_FMAT_INIT_ML_OPTIMAL, f->msg, EPI_E_INVALID_ARG,
                    "init = ml_optimal is not an initial value for the ML methods");
        EPI_TRY(epi__fmat_start(f, d, init, &o, u_ls, mono, u, &r->converged));
        EPI_TRY(epi__fmat_ml(f->msg, d, u, &o, &it));
        r->converged &= it.converged;
        if (method == EPI_FMAT_METHOD_ML_OPTIMAL) {
            int ml_iter = it.iterations;
            EPI_TRY(epi__fmat_optimal_correct(f->msg, d, u, &o, &it));
            r->converged &= it.converged;
            it.iterations = ml_iter;
        }
        break;
    case EPI_FMAT_METHOD_LM7:
        EPI_TRY(epi__fmat_start(f, d, init, &o, u_ls, mono, u, &r->converged));
        EPI_TRY(epi__fmat_lm7(f->msg, d, u, &o, &it));
        r->converged &= it.converged;
        break;
    case EPI_FMAT_METHOD_CFNS:
        EPI_TRY(epi__fmat_start(f, d, init, &o, u_ls, mono, u, &r->converged));
        EPI_TRY(epi__fmat_cfns(f->msg, d, u, &o, &it));
        r->converged &= it.converged;
        break;
    case EPI_FMAT_METHOD_EFNS:
        EPI_TRY(epi__fmat_start(f, d, init, &o, u_ls, mono, u, &r->converged));
        EPI_TRY(epi__fmat_efns(f->msg, d, u, &o, &it));
        r->converged &= it.converged;
        break;
    case EPI_FMAT_METHOD_HYBRID:
        EPI_TRY(epi__fmat_hybrid(f, d, init, warm, &o, u_ls, mono, r, &it));
        break;
    case EPI_FMAT_METHOD_GOLD_STANDARD:
        EPI_TRY(epi__fmat_start(f, d, init, &o, u_ls, mono, u, &r->converged));
        EPI_TRY(epi__fmat_gold_standard(f->msg, d, u, &o, &it, tilde, &r->reproj, &r->method_used));
        r->converged &= it.converged;
        break;
    default:
        return epi__fail(f->msg, EPI_E_INVALID_ARG, "unknown method: not one of the choices of the method parameter");
    }
    r->iterations = it.iterations;
    /* every method returns rank 2: SVD correction is the last step of LS,
     * Taubin and ML_SVD (by definition), and removes the rounding-level
     * residue of det F left by the constrained methods */
    return epi__fmat_svd_correct(f->msg, u);
}

static epi_status epi__fmat_frame(const epi__fitter *f, const double *x1, const double *x2, size_t n,
                                  epi__frame *fr)
{
    const epi__fmat_config *cfg = f->cfg;
    return epi__frame_init(f->msg, fr, x1, x2, n, cfg->center_given, cfg->cx, cfg->cy, cfg->f0);
}

/* The results of a final fit: residual J (eq. 14 in px^2), M for the
 * covariance, the homography test, the user's F and its singular values. */
static epi_status epi__fmat_results(const epi__fitter *f, const epi__data *d, const double ls_eval[9], epi__fit *r)
{
    r->J = 0.0;
    r->J_H = 0.0;
    r->homography = 0;
    if (epi__accum_ml(d, r->u, r->M, NULL, &r->J) < 0 || !isfinite(r->J))
        return epi__fail(f->msg, EPI_E_NUMERICAL, "the residual of the result is not finite");
    /* The test compares J_H with the noise estimated from J: it needs the
     * minimum of J, which the SVD-corrected methods (LS, TAUBIN, ML_SVD and
     * CFNS, which ends like ML_SVD) do not reach: their larger J would make
     * the test fire on two-plane scenes (bench/accuracy). */
    if (f->cfg->homography_check && epi__fmat_minimises_J(f->cfg->method) && epi__fmat_homography_screen(ls_eval)) {
        EPI_FAIL_IF(epi__fmat_homography_residual(d, &r->J_H) < 0, f->msg, EPI_E_NUMERICAL,
                    "the homography test failed numerically");
        r->homography = epi__fmat_prefers_homography(r->J, r->J_H, d->n);
    }
    epi__frame_u_to_F(&d->fr, r->u, r->F);
    EPI_FAIL_IF(!epi__all_finite(r->F, 9) || epi__la_svd3_values(r->F, r->s) < 0, f->msg, EPI_E_NUMERICAL,
                "the result is not finite");
    r->fr = d->fr;
    return EPI_OK;
}

epi_status epi__fmat_fit(const epi__fitter *f, const double *x1, const double *x2, size_t n, const double *F_start,
                         epi__fit *r)
{
    epi__data d;
    double u_ls[9], ls_eval[9], mono[36];
    double *tilde = NULL;
    const int method = f->cfg->method;
    const int warm = F_start != NULL && method != EPI_FMAT_METHOD_LS && method != EPI_FMAT_METHOD_TAUBIN;
    epi_status st;

    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    EPI_TRY(epi__fmat_frame(f, x1, x2, n, &d.fr));
    /* least squares first: it tests the rank of the data, and is the LS
     * method's result and the LS initial value; its pass over the points
     * also gives Taubin's moments */
    if (warm) {
        epi__frame_F_to_u(&d.fr, F_start, u_ls);
    } else {
        epi__accum_monomials(&d, mono);
        EPI_TRY(epi__fmat_ls_from(f->msg, &d, mono, u_ls, ls_eval));
    }

    if (method == EPI_FMAT_METHOD_GOLD_STANDARD) {
        tilde = (double *)epi__alloc_array(f->alloc, 4 * n, sizeof(double));
        EPI_FAIL_IF(tilde == NULL, f->msg, EPI_E_NO_MEMORY, "cannot allocate %zu corrections", 4 * n);
    }
    r->reproj = 0.0;
    r->iterations = 0;
    r->converged = 1;
    r->method_used = 0;
    st = epi__fmat_run(f, &d, u_ls, warm ? NULL : mono, warm, tilde, r);
    epi__release(f->alloc, tilde);
    if (st < 0)
        return st;
    if (F_start != NULL) {
        epi__frame_u_to_F(&d.fr, r->u, r->F);
        EPI_FAIL_IF(!epi__all_finite(r->F, 9), f->msg, EPI_E_NUMERICAL, "the result is not finite");
        return EPI_OK;
    }
    return epi__fmat_results(f, &d, ls_eval, r);
}

/* robust estimation calls back here for its local optimisation and final refit */
typedef struct epi__fit_ctx {
    const epi__fitter *f;
    epi__fit *r;     /* the result of the last final fit (F_start == NULL) */
    epi__fit trial;  /* scratch for the trial fits */
} epi__fit_ctx;

static epi_status epi__fmat_fit_cb(void *ctx, const double *F_start, const double *x1, const double *x2, size_t m,
                                   double F_out[9], epi__fit_moments *moments)
{
    epi__fit_ctx *c = (epi__fit_ctx *)ctx;
    epi__fit *r = F_start == NULL ? c->r : &c->trial;
    EPI_TRY(epi__fmat_fit(c->f, x1, x2, m, F_start, r));
    memcpy(F_out, r->F, sizeof r->F);
    if (moments != NULL) {
        memcpy(moments->u, r->u, sizeof r->u);
        memcpy(moments->M, r->M, sizeof r->M);
        moments->fr = r->fr;
    }
    return EPI_OK;
}

epi_status epi__fmat_fit_robust(const epi__fitter *f, const double *x1, const double *x2, size_t n, uint64_t *rng,
                                unsigned char *mask, epi__fit *r, epi__robust_info *info)
{
    epi__frame fr;
    epi__fit_ctx ctx;
    double F[9];
    EPI_TRY(epi__fmat_frame(f, x1, x2, n, &fr));
    ctx.f = f;
    ctx.r = r;
    return epi__robust_estimate(f->msg, f->alloc, &f->cfg->robust, x1, x2, n, &fr, epi__fmat_fit_cb, &ctx, rng,
                                mask, F, info);
}

/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Robust reconstruction: epi_recon_run with EPI_RECON_ROBUST on. The
 * search runs on all n correspondences: with known cameras the 5-point E
 * search of src/emat (its refit, threshold default and inlier rules are
 * epi_emat's), otherwise the 7-point F search of src/fmat/robust through
 * the handle's private epi_fmat. With model selection the robust H search
 * runs on the same points with the epipolar search's threshold, and
 * model_choice.c decides between the two. The pipeline of Fig. 4.1 (or the
 * homography answer of section 4.6) then runs on the chosen inliers only,
 * and its per-point results are scattered back to the n rows, outliers
 * getting NaN points, corrected points and errors, and in-front flag 0.
 */
#include "../emat/emat.h"
#include "recon.h"
#include "shared_focal.h"

/* the rows of the info keys EPI_RECON_INFO_INLIERS .. */
#define EPI__RR(key) ((key) - EPI_RECON_INFO_INLIERS)

/* The value of the searches' enums (epi_emat_robust, epi_fmat_robust,
 * epi_hmat_robust agree) for an epi_recon_robust. */
static int epi__rr_kind(int kind)
{
    return kind == EPI_RECON_ROBUST_LO_RANSAC ? EPI_EMAT_ROBUST_LO_RANSAC : kind;
}

/* Residual floor of the homography test, a fraction of the squared image
 * scale (as in pipeline.c). */
#define EPI__RR_RESIDUAL_FLOOR 1e-16

/* The 5-point E search of epi_emat with the cameras K1, K2. */
static epi_status epi__rr_emat(epi__msg *msg, const epi__allocator *a, const epi__recon_config *cfg,
                               const epi__recon_robust_config *rc, const double *x1, const double *x2, size_t n, const double K1[9],
                               const double K2[9], unsigned char *mask, epi__recon_searches *s, double *trials)
{
    epi_emat *em = epi_emat_create_with_allocator(a->alloc, a->release, a->ctx); /* the recon handle's */
    double E[9], Ki1[9], Ki2[9], v = 0.0;
    epi_status st;
    EPI_FAIL_IF(em == NULL, msg, EPI_E_NO_MEMORY, "robust E search: cannot create its handle");
    if (epi_emat_set_param(em, EPI_EMAT_ROBUST, epi__rr_kind(rc->kind)) < 0 ||
        epi_emat_set_param(em, EPI_EMAT_ROBUST_CONFIDENCE, rc->confidence) < 0 ||
        epi_emat_set_param(em, EPI_EMAT_ROBUST_MAX_TRIALS, rc->max_trials) < 0 ||
        epi_emat_set_param(em, EPI_EMAT_SEED, rc->seed) < 0 ||
        epi_emat_set_param(em, EPI_EMAT_MAX_ITER, cfg->max_iter) < 0 ||
        (rc->threshold > 0.0 && epi_emat_set_param(em, EPI_EMAT_ROBUST_THRESHOLD, rc->threshold) < 0)) {
        st = epi__fail(msg, EPI_E_INVALID_ARG, "robust E search: %s", epi_emat_last_message(em));
        epi_emat_free(em);
        return st;
    }
    st = epi_emat_estimate(em, x1, x2, n, K1, K2, E);
    if (st < 0) {
        st = epi__fail(msg, st, "robust E search: %s", epi_emat_last_message(em));
        epi_emat_free(em);
        return st;
    }
    epi_emat_inliers(em, mask, n);
    epi_emat_get_info(em, EPI_EMAT_INFO_SIGMA, &s->sigma);
    epi_emat_get_info(em, EPI_EMAT_INFO_ROBUST_THRESHOLD, &s->t_used);
    epi_emat_get_info(em, EPI_EMAT_INFO_TRIALS, trials);
    epi_emat_get_info(em, EPI_EMAT_INFO_INLIERS, &v);
    s->m_epi = (size_t)v;
    epi_emat_free(em);
    if (epi__emat_kinv(K1, Ki1) < 0 || epi__emat_kinv(K2, Ki2) < 0)
        return epi__fail(msg, EPI_E_INVALID_CAMERA, "robust E search: a camera matrix has no inverse");
    epi__emat_f_from_e(E, Ki1, Ki2, s->F);
    s->dof = 5;
    return EPI_OK;
}

/* The 7-point F search of the private epi_fmat; ROBUST is reset to NONE
 * for the pipeline's F step whatever happens. */
static epi_status epi__rr_fmat(epi__msg *msg, epi_fmat *fm, const epi__recon_config *cfg,
                               const epi__recon_robust_config *rc, const double *x1, const double *x2, size_t n,
                               unsigned char *mask, epi__recon_searches *s, double *trials)
{
    double v = 0.0, t0 = 0.0;
    epi_status st;
    epi_fmat_get_param(fm, EPI_FMAT_ROBUST_THRESHOLD, &t0);
    if (epi_fmat_set_param(fm, EPI_FMAT_METHOD, cfg->fmat_method) < 0 ||
        epi_fmat_set_param(fm, EPI_FMAT_MAX_ITER, cfg->max_iter) < 0 ||
        epi_fmat_set_param(fm, EPI_FMAT_TOL, cfg->tol) < 0 ||
        epi_fmat_set_param(fm, EPI_FMAT_ROBUST, epi__rr_kind(rc->kind)) < 0 ||
        epi_fmat_set_param(fm, EPI_FMAT_ROBUST_CONFIDENCE, rc->confidence) < 0 ||
        epi_fmat_set_param(fm, EPI_FMAT_ROBUST_MAX_TRIALS, rc->max_trials) < 0 ||
        epi_fmat_set_param(fm, EPI_FMAT_SEED, rc->seed) < 0 ||
        (rc->threshold > 0.0 && epi_fmat_set_param(fm, EPI_FMAT_ROBUST_THRESHOLD, rc->threshold) < 0))
        st = epi__fail(msg, EPI_E_INVALID_ARG, "robust F search: %s", epi_fmat_last_message(fm));
    else
        st = epi_fmat_estimate(fm, x1, x2, n, s->F);
    if (st < 0 && !msg->text[0])
        st = epi__fail(msg, st, "robust F search: %s", epi_fmat_last_message(fm));
    if (st >= 0) {
        epi_fmat_inliers(fm, mask, n);
        epi_fmat_get_info(fm, EPI_FMAT_INFO_SIGMA, &s->sigma);
        epi_fmat_get_info(fm, EPI_FMAT_INFO_ROBUST_THRESHOLD, &s->t_used);
        epi_fmat_get_info(fm, EPI_FMAT_INFO_TRIALS, trials);
        epi_fmat_get_info(fm, EPI_FMAT_INFO_INLIERS, &v);
        s->m_epi = (size_t)v;
        s->dof = 7;
    }
    epi_fmat_set_param(fm, EPI_FMAT_ROBUST, EPI_FMAT_ROBUST_NONE);
    epi_fmat_set_param(fm, EPI_FMAT_ROBUST_THRESHOLD, t0); /* the next run's default is the handle's again */
    return st < 0 ? st : EPI_OK;
}

/* The shared-focal search (shared_focal_search.c): one camera, f1 = f2
 * unknown, principal points known. Its model has 6 degrees of freedom;
 * GRIC is asked with F's 7 (epi_model_select knows E's 5 and F's 7), the
 * answer being the fundamental-matrix pipeline's. */
static epi_status epi__rr_shared(epi__msg *msg, const epi__allocator *a, const epi__recon_config *cfg,
                                 const epi__recon_robust_config *rc, const double *x1, const double *x2, size_t n,
                                 unsigned char *mask, epi__recon_searches *s, double *trials, double *f_out)
{
    epi__sf_result r;
    epi_status st = epi__sf_search(msg, a, rc, x1, x2, n, cfg->pp1, cfg->pp2, cfg->max_iter, mask, &r);
    if (st < 0)
        return st;
    memcpy(s->F, r.F, sizeof s->F);
    s->sigma = r.sigma;
    s->t_used = r.t_used;
    s->m_epi = r.inliers;
    s->dof = 7;
    *trials = r.trials;
    *f_out = r.f;
    return EPI_OK;
}

/* Where the closed form of the pipeline has no f1 = f2 answer on the
 * shared search's inliers (fixating, imaginary, advancing camera), the
 * joint ML refit starts at the search's f instead: the pipeline's start
 * at the prior means, the prior made negligible (sd EPI__RR_START_SD x f,
 * so that its residual is below 1e-6 sigma for any f within a factor of
 * 10^3). @return 1 if the pipeline is to be run again with ccfg. */
#define EPI__RR_START_SD 1e9
static int epi__rr_start_at(epi_status st, double f, epi__recon_config *ccfg)
{
    if ((st != EPI_E_FIXATING && st != EPI_E_FOCAL_IMAGINARY && st != EPI_E_ADVANCING_CAMERA) || !(f > 0.0) ||
        !ccfg->focal_ml || ccfg->prior.mu[0] > 0.0 || ccfg->prior.mu[1] > 0.0)
        return 0;
    ccfg->prior.mu[0] = ccfg->prior.mu[1] = f;
    ccfg->prior.sd[0] = ccfg->prior.sd[1] = EPI__RR_START_SD * f;
    return 1;
}

/* 1 if the search is the shared-focal one: the focal lengths unknown and,
 * unless asked for, assumed equal by the focal method. */
static int epi__rr_use_shared(const epi__recon_config *cfg, const epi__recon_robust_config *rc)
{
    if (rc->focal_model == EPI__RECON_RF_FUNDAMENTAL)
        return 0;
    if (rc->focal_model == EPI__RECON_RF_SHARED)
        return 1;
    return cfg->focal_method == EPI_FOCAL_EQUALISED || cfg->focal_method == EPI_FOCAL_FIXED;
}

/* The robust H search with the epipolar threshold; a failure other than
 * memory only means that there is no H to compare with (s->has_h stays 0).
 * @return EPI_OK or EPI_E_NO_MEMORY. */
static epi_status epi__rr_hmat(epi__msg *msg, const epi__allocator *a, const epi__recon_robust_config *rc,
                               const double *x1,
                               const double *x2, size_t n, unsigned char *hmask, const unsigned char *emask,
                               epi__recon_searches *s)
{
    epi_hmat *hm = epi_hmat_create_with_allocator(a->alloc, a->release, a->ctx);
    double v = 0.0;
    size_t i;
    epi_status st = EPI_OK;
    s->has_h = 0;
    EPI_FAIL_IF(hm == NULL, msg, EPI_E_NO_MEMORY, "robust H search: cannot create its handle");
    if (epi_hmat_set_param(hm, EPI_HMAT_ROBUST, epi__rr_kind(rc->kind)) == EPI_OK &&
        epi_hmat_set_param(hm, EPI_HMAT_ROBUST_THRESHOLD, s->t_used) == EPI_OK &&
        epi_hmat_set_param(hm, EPI_HMAT_ROBUST_CONFIDENCE, rc->confidence) == EPI_OK &&
        epi_hmat_set_param(hm, EPI_HMAT_ROBUST_MAX_TRIALS, rc->max_trials) == EPI_OK &&
        epi_hmat_set_param(hm, EPI_HMAT_SEED, rc->seed) == EPI_OK &&
        (st = epi_hmat_estimate(hm, x1, x2, n, s->H)) >= 0 && epi_hmat_inliers(hm, hmask, n) == EPI_OK &&
        epi_hmat_get_info(hm, EPI_HMAT_INFO_INLIERS, &v) == EPI_OK) {
        s->has_h = 1;
        s->m_h = (size_t)v;
        s->m_both = 0;
        for (i = 0; i < n; i++)
            s->m_both += (hmask[i] && emask[i]);
    }
    if (st == EPI_E_NO_MEMORY)
        st = epi__fail(msg, st, "robust H search: %s", epi_hmat_last_message(hm));
    epi_hmat_free(hm);
    return st == EPI_E_NO_MEMORY ? st : EPI_OK;
}

/* The rows of the chosen inliers into xc1, xc2; the scale points' indices
 * among them into ccfg. */
static epi_status epi__rr_compact(epi__msg *msg, const double *x1, const double *x2, size_t n,
                                  const unsigned char *mask, double *xc1, double *xc2, epi__recon_config *ccfg,
                                  size_t *m_out)
{
    size_t i, m = 0, pi = SIZE_MAX, pj = SIZE_MAX;
    for (i = 0; i < n; i++) {
        if (!mask[i])
            continue;
        if (i == ccfg->point_i)
            pi = m;
        if (i == ccfg->point_j)
            pj = m;
        memcpy(xc1 + 2 * m, x1 + 2 * i, 2 * sizeof(double));
        memcpy(xc2 + 2 * m, x2 + 2 * i, 2 * sizeof(double));
        m++;
    }
    EPI_FAIL_IF(m < 8, msg, EPI_E_TOO_FEW_POINTS,
                "only %zu of %zu correspondences are inliers of the robust search; the reconstruction needs 8",
                m, n);
    if (ccfg->scale_mode == EPI_SCALE_DISTANCE) {
        EPI_FAIL_IF(pi == SIZE_MAX || pj == SIZE_MAX, msg, EPI_E_INVALID_ARG,
                    "scale = distance: point %zu is an outlier of the robust search",
                    pi == SIZE_MAX ? ccfg->point_i : ccfg->point_j);
        ccfg->point_i = pi;
        ccfg->point_j = pj;
    }
    *m_out = m;
    return EPI_OK;
}

/* The homography answer of section 4.6 on H's inliers: planar or rotation
 * as the diagnosis of homography_diagnosis.c says (the homography is given,
 * so only the rotation test is asked: J_F = HUGE_VAL). */
static epi_status epi__rr_answer_h(epi__msg *msg, const epi__recon_config *ccfg, const epi__recon_searches *s,
                                   const double *xc1, const double *xc2, size_t m, double *scratch,
                                   const epi__recon_out *oc)
{
    epi__homog_result hr;
    double fk[2], ss = 0.0, fstep[4];
    int nfocal = ccfg->focal_method == EPI_FOCAL_KNOWN ? 0 : (ccfg->focal_method == EPI_FOCAL_FREE ? 2 : 1);
    size_t i;
    epi_status st;
    for (i = 0; i < m; i++) {
        double a = xc1[2 * i] - ccfg->pp1[0], b = xc1[2 * i + 1] - ccfg->pp1[1];
        double c = xc2[2 * i] - ccfg->pp2[0], d = xc2[2 * i + 1] - ccfg->pp2[1];
        ss += a * a + b * b + c * c + d * d;
    }
    fk[0] = ccfg->f_known[0];
    fk[1] = ccfg->f_known[1];
    if (ccfg->has_cam) { /* the rotation homography models square pixels, as in pipeline.c */
        fk[0] = sqrt(ccfg->K1[0] * ccfg->K1[4]);
        fk[1] = sqrt(ccfg->K2[0] * ccfg->K2[4]);
    }
    st = epi__homography_test(xc1, xc2, m, ccfg->pp1, ccfg->pp2, nfocal, fk, HUGE_VAL,
                              EPI__RR_RESIDUAL_FLOOR * ss / (2.0 * (double)m), &hr);
    if (st != EPI_OK || !hr.explains)
        return EPI_E_DEGENERATE; /* the caller answers through the epipolar model */
    fstep[0] = 0.0;
    fstep[1] = s->sigma;
    fstep[2] = EPI_OK;
    fstep[3] = hr.J_H;
    oc->info[EPI_RECON_INFO_HOMOGRAPHY_RESIDUAL - EPI_RECON_INFO_F1] = hr.J_H;
    return epi__recon_homography_answer(msg, ccfg, xc1, xc2, m, hr.rotation, fstep, s->F, scratch, oc);
}

/* The compact results back to the n rows. */
static void epi__rr_scatter(const epi__recon_out *oc, const epi__recon_out *out, const unsigned char *mask,
                            size_t n)
{
    const double nan = NAN;
    size_t i, j = 0, k;
    for (i = 0; i < n; i++) {
        if (mask[i]) {
            memcpy(out->X + 3 * i, oc->X + 3 * j, 3 * sizeof(double));
            memcpy(out->c1 + 2 * i, oc->c1 + 2 * j, 2 * sizeof(double));
            memcpy(out->c2 + 2 * i, oc->c2 + 2 * j, 2 * sizeof(double));
            out->err[i] = oc->err[j];
            out->front[i] = oc->front[j];
            j++;
        } else {
            for (k = 0; k < 3; k++)
                out->X[3 * i + k] = nan;
            for (k = 0; k < 2; k++)
                out->c1[2 * i + k] = out->c2[2 * i + k] = nan;
            out->err[i] = nan;
            out->front[i] = 0;
        }
    }
}

epi_status epi__recon_robust(epi__msg *msg, epi_fmat *fm, const epi__allocator *a, const epi__recon_config *cfg,
                             const epi__recon_robust_config *rc, const double *x1, const double *x2, size_t n,
                             double *scratch, const epi__recon_out *out, unsigned char *mask, double *rinfo)
{
    epi__recon_searches s;
    epi__recon_config ccfg = *cfg;
    epi__recon_out oc;
    double K1[9], K2[9], trials = 0.0, gric[2] = { 0.0, 0.0 }, *buf, f_shared = 0.0;
    unsigned char *hmask, *use;
    int known = cfg->focal_method == EPI_FOCAL_KNOWN, model, selected = -1;
    size_t m = 0;
    epi_status st;
    memset(&s, 0, sizeof s);
    /* compact points 4n, compact results 8n doubles; H's mask and the compact in-front flags 2n bytes */
    buf = (double *)epi__alloc_array(a, n, 12 * sizeof(double) + 2);
    EPI_FAIL_IF(buf == NULL, msg, EPI_E_NO_MEMORY, "cannot allocate the robust search's buffers for %zu points",
                n);
    hmask = (unsigned char *)(buf + 12 * n);
    oc.X = buf + 4 * n;
    oc.c1 = oc.X + 3 * n;
    oc.c2 = oc.c1 + 2 * n;
    oc.err = oc.c2 + 2 * n;
    oc.front = hmask + n;
    oc.F = out->F;
    oc.R = out->R;
    oc.t = out->t;
    oc.info = out->info;
    if (known) {
        if (cfg->has_cam) {
            memcpy(K1, cfg->K1, sizeof K1);
            memcpy(K2, cfg->K2, sizeof K2);
        } else {
            epi__camera_ideal(cfg->f_known[0], cfg->pp1, K1);
            epi__camera_ideal(cfg->f_known[1], cfg->pp2, K2);
        }
        st = epi__rr_emat(msg, a, cfg, rc, x1, x2, n, K1, K2, mask, &s, &trials);
    } else if (epi__rr_use_shared(cfg, rc)) {
        st = epi__rr_shared(msg, a, cfg, rc, x1, x2, n, mask, &s, &trials, &f_shared);
    } else {
        st = epi__rr_fmat(msg, fm, cfg, rc, x1, x2, n, mask, &s, &trials);
    }
    if (st < 0)
        goto done;
    model = known ? EPI_RECON_MODEL_ESSENTIAL : EPI_RECON_MODEL_FUNDAMENTAL;
    if (rc->model_selection != EPI__RECON_MS_OFF) {
        st = epi__rr_hmat(msg, a, rc, x1, x2, n, hmask, mask, &s);
        if (st < 0)
            goto done;
        if (s.has_h)
            model = epi__recon_model_choice(x1, x2, n, &s, rc->model_selection, gric, &selected);
    }
    st = EPI_E_DEGENERATE;
    if (model == EPI_RECON_MODEL_HOMOGRAPHY) { /* through H on its inliers, if the homography test agrees */
        use = hmask;
        st = epi__rr_compact(msg, x1, x2, n, use, buf, buf + 2 * n, &ccfg, &m);
        if (st >= 0)
            st = epi__rr_answer_h(msg, &ccfg, &s, buf, buf + 2 * n, m, scratch, &oc);
        if (st < 0) {
            ccfg = *cfg;
            epi__msg_clear(msg);
        }
    }
    if (st < 0) {
        use = mask;
        st = epi__rr_compact(msg, x1, x2, n, use, buf, buf + 2 * n, &ccfg, &m);
        if (st >= 0)
            st = epi__recon_pipeline(msg, fm, &ccfg, buf, buf + 2 * n, m, scratch, &oc);
        if (st < 0 && epi__rr_start_at(st, f_shared, &ccfg)) {
            epi__msg_clear(msg);
            st = epi__recon_pipeline(msg, fm, &ccfg, buf, buf + 2 * n, m, scratch, &oc);
        }
    } else {
        memcpy(mask, hmask, n);
    }
    if (st < 0)
        goto done;
    epi__rr_scatter(&oc, out, mask, n);
    out->info[EPI_RECON_INFO_N - EPI_RECON_INFO_F1] = (double)n;
    rinfo[EPI__RR(EPI_RECON_INFO_INLIERS)] = (double)m;
    rinfo[EPI__RR(EPI_RECON_INFO_TRIALS)] = trials;
    rinfo[EPI__RR(EPI_RECON_INFO_ROBUST_THRESHOLD)] = s.t_used;
    rinfo[EPI__RR(EPI_RECON_INFO_GRIC_EPIPOLAR)] = gric[0];
    rinfo[EPI__RR(EPI_RECON_INFO_GRIC_HOMOGRAPHY)] = gric[1];
    rinfo[EPI__RR(EPI_RECON_INFO_MODEL_SELECTED)] = selected;
    rinfo[EPI__RR(EPI_RECON_INFO_H_INLIERS)] = (double)(s.has_h ? s.m_h : 0);
    rinfo[EPI__RR(EPI_RECON_INFO_EPIPOLAR_INLIERS)] = (double)s.m_epi;
done:
    epi__release(a, buf);
    return st;
}

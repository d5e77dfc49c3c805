/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The pipeline of 001 Fig. 4.1: F (a private epi_fmat, section 4.3), the
 * diagnosis of a planar scene or a pure rotation (section 4.6), focal
 * lengths (4.4), motion (4.5.1), optimal triangulation (4.5.2), 3-D points,
 * cheirality and scale (4.5.3), the world frame (4.60). With
 * EPI_FOCAL_AUTO the equalised and the fixed focal lengths are carried
 * through the triangulation (end of 4.5.2), each refined to the ML
 * estimate of f1 = f2 (focal_ml.c), the better one is compared with the
 * free focal lengths by a geometric model-selection criterion
 * (focal_select.c).
 */
#include "recon.h"

/* Residuals of a noise-free fit are at rounding level: the homography test
 * floors both noise estimates at this fraction of the squared image scale,
 * far below any real noise, so that "explains exactly" works. */
#define EPI__RP_RESIDUAL_FLOOR 1e-16

/* One focal-length hypothesis carried through motion and triangulation. */
typedef struct epi__cand {
    epi_status st;   /* < 0: this hypothesis failed (msg says why) */
    int method;
    double f[2], sd[2], cov12;
    int ml;          /* 1 if f, R, t are the joint ML (MAP) estimate */
    double K1[9], K2[9]; /* the cameras of this hypothesis */
    double R[9], t[3];
    double E;        /* reprojection error (4.52), px^2 */
    int tri_conv;
    double *tilde;   /* 4n */
    double *err;     /* n */
    epi__msg msg;
} epi__cand;

/* The state of one run, step by step. */
typedef struct epi__rp {
    epi__msg *msg;
    epi_fmat *fm;
    const epi__recon_config *cfg;
    const double *x1, *x2;
    size_t n;
    const epi__recon_out *out;
    /* F step */
    double F[9], VF[81], J_F, sigma;
    epi_status st_f;
    int has_cov;
    double f0g;             /* image scale about the principal points, px */
    epi__homog_result hr;
    /* focal hypotheses */
    epi__cand cand[2];
    int ncand, best;
    double *refine_work;     /* EPI__REFINE_WORK n doubles for the refinements */
    int has_choice;          /* AUTO, or f1 = f2 imposed: the model comparison ran */
    epi__focal_choice choice;
    /* points */
    size_t nfront;
    double scale;
} epi__rp;

/* ---- F (section 4.3) */
static epi_status epi__rp_fmat(epi__rp *p)
{
    const epi__recon_config *cfg = p->cfg;
    if (epi_fmat_set_param(p->fm, EPI_FMAT_METHOD, cfg->fmat_method) < 0 ||
        epi_fmat_set_param(p->fm, EPI_FMAT_MAX_ITER, cfg->max_iter) < 0 ||
        epi_fmat_set_param(p->fm, EPI_FMAT_TOL, cfg->tol) < 0 ||
        epi_fmat_set_param(p->fm, EPI_FMAT_HOMOGRAPHY_CHECK, cfg->homography_test ? 0.0 : 1.0) < 0)
        return epi__fail(p->msg, EPI_E_INVALID_ARG, "F step: %s", epi_fmat_last_message(p->fm));
    p->st_f = epi_fmat_estimate(p->fm, p->x1, p->x2, p->n, p->F);
    if (p->st_f < 0 && p->st_f != EPI_E_DEGENERATE)
        return epi__fail(p->msg, p->st_f, "F step: %s", epi_fmat_last_message(p->fm));
    if (p->st_f >= 0) {
        epi_fmat_get_info(p->fm, EPI_FMAT_INFO_RESIDUAL, &p->J_F);
        epi_fmat_get_info(p->fm, EPI_FMAT_INFO_SIGMA, &p->sigma);
    }
    return EPI_OK;
}

/* the RMS distance of the points from the principal points, px */
static epi_status epi__rp_image_scale(epi__rp *p)
{
    const double *pp1 = p->cfg->pp1, *pp2 = p->cfg->pp2;
    double ss = 0.0;
    size_t i;
    for (i = 0; i < p->n; i++) {
        double a = p->x1[2 * i] - pp1[0], b = p->x1[2 * i + 1] - pp1[1];
        double c = p->x2[2 * i] - pp2[0], d = p->x2[2 * i + 1] - pp2[1];
        ss += a * a + b * b + c * c + d * d;
    }
    p->f0g = sqrt(ss / (2.0 * (double)p->n));
    if (!(p->f0g > 0.0) || !isfinite(p->f0g))
        return epi__fail(p->msg, EPI_E_DEGENERATE,
                         "every point is at the principal point (or the coordinates overflow)");
    return EPI_OK;
}

/* ---- planar scene, pure rotation (section 4.6) */
static epi_status epi__rp_homography(epi__rp *p, double *scratch)
{
    const epi__recon_config *cfg = p->cfg;
    const int method = cfg->focal_method;
    double floor2, fk[2];
    int nfocal;
    epi_status st;
    memset(&p->hr, 0, sizeof p->hr);
    if (!cfg->homography_test)
        return EPI_OK;
    floor2 = EPI__RP_RESIDUAL_FLOOR * p->f0g * p->f0g;
    nfocal = method == EPI_FOCAL_KNOWN ? 0 : (method == EPI_FOCAL_FREE ? 2 : 1);
    fk[0] = cfg->f_known[0];
    fk[1] = cfg->f_known[1];
    if (cfg->has_cam) { /* the rotation homography models square pixels: f = sqrt(fx fy) */
        fk[0] = sqrt(cfg->K1[0] * cfg->K1[4]);
        fk[1] = sqrt(cfg->K2[0] * cfg->K2[4]);
    }
    st = epi__homography_test(p->x1, p->x2, p->n, cfg->pp1, cfg->pp2, nfocal, fk, p->J_F, floor2, &p->hr);
    if (st != EPI_OK || !p->hr.explains)
        return EPI_OK;
    p->out->info[EPI_RECON_INFO_HOMOGRAPHY_RESIDUAL - EPI_RECON_INFO_F1] = p->hr.J_H;
    if (cfg->homography_answer) {
        const double fstep[4] = { p->J_F, p->sigma, (double)p->st_f, p->hr.J_H };
        st = epi__recon_homography_answer(p->msg, cfg, p->x1, p->x2, p->n, p->hr.rotation, fstep, p->F, scratch,
                                          p->out);
        if (st >= 0) /* otherwise (unknown focal lengths of a plane, ...) the refusal below says why */
            return st;
    }
    if (p->hr.rotation)
        return epi__fail(p->msg, EPI_E_PURE_ROTATION,
                         "pure rotation or a scene too far away: a rotation homography K2 R K1^-1 explains "
                         "the data (residual %.3g px^2, F: %.3g px^2), so there is no parallax and no 3-D "
                         "information; translate the camera more, or compute the rotation from a homography",
                         p->hr.J_rot, p->J_F);
    return epi__fail(p->msg, EPI_E_PLANAR_SCENE,
                     "planar scene: a homography explains the data (residual %.3g px^2, F: %.3g px^2), so "
                     "F is not unique; add points off the plane, or use homography-based reconstruction",
                     p->hr.J_H, p->J_F);
}

/* Motion (4.40)-(4.42) for the cameras of c, then the optimal
 * triangulation for E = t x R (4.44)-(4.52). */
static epi_status epi__rp_solve(const epi__rp *p, epi__cand *c)
{
    const epi__recon_config *cfg = p->cfg;
    epi__frame fr;
    epi__data d;
    double u[9], Rp[9], tp[3], FE[9], uE[9];
    epi_status st;
    fr.c1x = c->K1[2]; fr.c1y = c->K1[5];
    fr.c2x = c->K2[2]; fr.c2y = c->K2[5];
    fr.f0 = sqrt(c->K1[0] * c->K2[0]);
    epi__frame_F_to_u_cov(&fr, p->F, NULL, u, NULL);
    st = epi__motion_u(&fr, u, c->K1, c->K2, p->x1, p->x2, p->n, Rp, tp);
    if (st < 0)
        return epi__fail(&c->msg, st, "motion: the essential matrix has rank < 2 for f = (%g, %g)", c->f[0], c->f[1]);
    epi__pose_from_chapter(Rp, tp, c->R, c->t);
    d.n = p->n;
    d.x1 = p->x1;
    d.x2 = p->x2;
    d.fr = fr;
    d.tilde = NULL;
    if (cfg->focal_ml && c->method != EPI_FOCAL_KNOWN && !cfg->has_cam) {
        /* the ML focal lengths of the constrained model, refined jointly
         * with the pose from the closed form: a refinement of the pose
         * alone first would be superseded (its start changes the number
         * of iterations, not the minimum); the closed form stays, with its
         * pose refined below, when the joint refinement fails */
        int model = epi__focal_ml_model(c->method != EPI_FOCAL_FREE, &cfg->prior);
        double f[2] = { c->f[0], c->f[1] }, R[9], t[3], sd[2], cov;
        memcpy(R, c->R, sizeof R);
        memcpy(t, c->t, sizeof t);
        if (model != EPI__REF_FOCAL_NONE &&
            epi__focal_ml(&d, model, cfg->pp1, cfg->pp2, &cfg->prior, p->sigma, cfg->max_iter, p->refine_work, f, R, t,
                          sd, &cov) == EPI_OK) {
            memcpy(c->f, f, sizeof f);
            memcpy(c->sd, sd, sizeof sd);
            c->cov12 = cov;
            memcpy(c->R, R, sizeof R);
            memcpy(c->t, t, sizeof t);
            c->ml = 1;
            epi__camera_ideal(c->f[0], cfg->pp1, c->K1);
            epi__camera_ideal(c->f[1], cfg->pp2, c->K2);
        }
    }
    if (c->method != EPI_FOCAL_FREE && cfg->refine_pose && !c->ml) {
        double E;
        if (epi__refine_pose(&d, c->K1, c->K2, cfg->max_iter, p->refine_work, c->R, c->t, &E) < 0)
            return epi__fail(&c->msg, EPI_E_NUMERICAL, "pose refinement: the reprojection error is not finite");
    }
    /* step (1) of 4.5.2: recompute E = t x R, i.e. F for these focal lengths */
    epi__fmat_from_pose(c->R, c->t, c->K1, c->K2, FE);
    epi__frame_F_to_u_cov(&fr, FE, NULL, uE, NULL);
    st = epi__triangulate(&d, uE, cfg->max_iter, c->tilde, c->err, &c->E);
    if (st < 0)
        return epi__fail(&c->msg, st, "triangulation: a correction is not finite");
    c->tri_conv = (st == EPI_OK);
    return EPI_OK;
}

/* The more specific of two failures of AUTO's hypotheses. */
static int epi__failure_rank(epi_status s)
{
    switch (s) {
    case EPI_E_PURE_TRANSLATION: return 6;
    case EPI_E_SYMMETRIC: return 5;
    case EPI_E_ADVANCING_CAMERA: return 4;
    case EPI_E_FIXATING: return 3;
    case EPI_E_FOCAL_IMAGINARY: return 2;
    default: return 1;
    }
}

/* One hypothesis of focal method @p method through motion and
 * triangulation, in the buffers of slot k. */
static void epi__rp_cand(epi__rp *p, int k, int method, double *scratch)
{
    const epi__recon_config *cfg = p->cfg;
    epi__cand *c = &p->cand[k];
    {
        memset(c, 0, sizeof *c);
        c->method = method;
        c->tilde = scratch + (size_t)k * EPI__RECON_HYP_SLOT * p->n;
        c->err = c->tilde + 4 * p->n;
        if (c->method == EPI_FOCAL_KNOWN) {
            c->f[0] = cfg->f_known[0];
            c->f[1] = cfg->f_known[1];
            c->st = EPI_OK;
        } else {
            c->st = epi__focal_compute(&c->msg, c->method, p->F, cfg->pp1, cfg->pp2, p->has_cov ? p->VF : NULL,
                                       p->f0g, &cfg->dg, c->f, c->sd);
            if (!p->has_cov)
                c->sd[0] = c->sd[1] = HUGE_VAL;
            if ((c->st == EPI_E_FOCAL_IMAGINARY || c->st == EPI_E_FIXATING || c->st == EPI_E_ADVANCING_CAMERA) &&
                cfg->focal_ml && !cfg->has_cam &&
                epi__focal_prior_start(c->method != EPI_FOCAL_FREE, &cfg->prior, c->f)) {
                c->st = EPI_OK; /* no closed form: the joint MAP estimate starts at the priors */
                c->sd[0] = c->sd[1] = HUGE_VAL;
            }
        }
        if (cfg->has_cam) {
            memcpy(c->K1, cfg->K1, sizeof c->K1);
            memcpy(c->K2, cfg->K2, sizeof c->K2);
        } else {
            epi__camera_ideal(c->f[0], cfg->pp1, c->K1);
            epi__camera_ideal(c->f[1], cfg->pp2, c->K2);
        }
        if (c->method == EPI_FOCAL_EQUALISED || c->method == EPI_FOCAL_FIXED)
            c->cov12 = c->sd[0] * c->sd[1];
        if (c->st >= 0)
            c->st = epi__rp_solve(p, c);
    }
}

/* a hypothesis as the model selection sees it */
static void epi__rp_hyp(const epi__cand *c, int equal, epi__focal_hyp *h)
{
    h->ok = c->st >= 0;
    h->equal = equal;
    memcpy(h->f, c->f, sizeof h->f);
    memcpy(h->sd, c->sd, sizeof h->sd);
    h->E = c->E;
}

/* AUTO: the free hypothesis in the slot of the worse f1 = f2 one, then the
 * model selection (focal_select.c). @return 1 if a hypothesis is chosen. */
static int epi__rp_auto(epi__rp *p, double *scratch)
{
    epi__focal_hyp h[3];
    epi__cand saved;
    int w;
    epi__rp_hyp(&p->cand[0], 1, &h[0]);
    epi__rp_hyp(&p->cand[1], 1, &h[1]);
    w = (!h[1].ok || (h[0].ok && h[1].E >= h[0].E)) ? 1 : 0;
    saved = p->cand[w];
    epi__rp_cand(p, w, EPI_FOCAL_FREE, scratch);
    epi__rp_hyp(&p->cand[w], 0, &h[2]);
    h[w].ok = 0; /* its slot now holds the free hypothesis */
    if (epi__focal_select(h, 3, p->n, p->f0g, p->cfg->focal_criterion, p->cfg->focal_amb_z, 0, p->cfg->focal_sd_warn,
                          &p->choice) < 0) {
        p->cand[w] = saved; /* every hypothesis failed: report the f1 = f2 ones */
        return 0;
    }
    p->has_choice = 1;
    p->best = p->choice.best == 2 ? w : p->choice.best;
    memcpy(p->cand[p->best].sd, p->choice.sd, sizeof p->choice.sd);
    return 1;
}

/* EQUALISED, FIXED: f1 = f2 imposed. The free hypothesis in the spare slot
 * is compared with it by AUTO's criterion (focal_select.c): the f1 = f2
 * estimate stays, and a preference for the free model warns. Without
 * priors only (with a prior the free model is another MAP estimate). */
static void epi__rp_test_imposed(epi__rp *p, double *scratch)
{
    const epi__recon_config *cfg = p->cfg;
    epi__focal_hyp h[2];
    if (cfg->prior.mu[0] > 0.0 || cfg->prior.mu[1] > 0.0)
        return;
    epi__rp_cand(p, 1, EPI_FOCAL_FREE, scratch);
    epi__rp_hyp(&p->cand[0], 1, &h[0]);
    epi__rp_hyp(&p->cand[1], 0, &h[1]);
    if (!h[1].ok ||
        epi__focal_select(h, 2, p->n, p->f0g, cfg->focal_criterion, cfg->focal_amb_z, 1, cfg->focal_sd_warn,
                          &p->choice) < 0)
        return;
    p->has_choice = 1;
    memcpy(p->cand[0].sd, p->choice.sd, sizeof p->choice.sd);
}

/* ---- focal lengths (4.4), motion (4.5.1), triangulation (4.5.2) */
static epi_status epi__rp_focal(epi__rp *p, double *scratch)
{
    const int method = p->cfg->focal_method;
    int k;
    p->ncand = method == EPI_FOCAL_AUTO ? 2 : 1;
    p->best = -1;
    for (k = 0; k < p->ncand; k++) {
        if (k == 1 && p->cand[0].st >= 0 && p->cand[0].ml) {
            /* refined jointly, both f1 = f2 hypotheses are the ML estimate of one
             * model from two starts: the second would repeat the first */
            p->cand[1] = p->cand[0];
            continue;
        }
        epi__rp_cand(p, k, method == EPI_FOCAL_AUTO ? (k == 0 ? EPI_FOCAL_EQUALISED : EPI_FOCAL_FIXED) : method,
                     scratch);
        if (p->cand[k].st >= 0 && (p->best < 0 || p->cand[k].E < p->cand[p->best].E))
            p->best = k;
    }
    if (method == EPI_FOCAL_AUTO && epi__rp_auto(p, scratch))
        return EPI_OK;
    if (p->best >= 0) {
        if ((method == EPI_FOCAL_EQUALISED || method == EPI_FOCAL_FIXED) && !p->cfg->has_cam)
            epi__rp_test_imposed(p, scratch);
        return EPI_OK;
    }
    if (p->ncand == 1)
        return epi__fail(p->msg, p->cand[0].st, "%s", p->cand[0].msg.text);
    /* both hypotheses failed: report the more specific diagnosis, then
     * the other (the equalised one states its own method) */
    k = epi__failure_rank(p->cand[1].st) >= epi__failure_rank(p->cand[0].st) ? 1 : 0;
    if (p->cand[0].st == p->cand[1].st)
        return epi__fail(p->msg, p->cand[1].st, "%s", p->cand[1].msg.text);
    return epi__fail(p->msg, p->cand[k].st, "%s; and %s", p->cand[k].msg.text, p->cand[1 - k].msg.text);
}

/* ---- scale (4.5.3): |t| = 1, the baseline, or a distance of two points */
static epi_status epi__rp_scale(epi__rp *p)
{
    const epi__recon_config *cfg = p->cfg;
    const double *X = p->out->X;
    p->scale = 1.0;
    if (cfg->scale_mode == EPI_SCALE_BASELINE) {
        p->scale = cfg->baseline;
    } else if (cfg->scale_mode == EPI_SCALE_DISTANCE) {
        size_t pi = cfg->point_i, pj = cfg->point_j;
        double dx = X[3 * pi] - X[3 * pj], dy = X[3 * pi + 1] - X[3 * pj + 1];
        double dz = X[3 * pi + 2] - X[3 * pj + 2], dd = sqrt(dx * dx + dy * dy + dz * dz);
        EPI_FAIL_IF(!(dd > 0.0) || !isfinite(cfg->distance / dd), p->msg, EPI_E_DEGENERATE,
                    "points %zu and %zu coincide in the reconstruction: cannot scale by their distance", pi, pj);
        p->scale = cfg->distance / dd;
    }
    return EPI_OK;
}

/* ---- 3-D points (4.58) from the corrected points, cheirality (4.59),
 * scale, world frame (4.60) */
static epi_status epi__rp_points(epi__rp *p)
{
    const epi__recon_config *cfg = p->cfg;
    const epi__recon_out *out = p->out;
    const size_t n = p->n;
    epi__cand *c = &p->cand[p->best];
    long vote = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        out->c1[2 * i] = p->x1[2 * i] - c->tilde[4 * i];
        out->c1[2 * i + 1] = p->x1[2 * i + 1] - c->tilde[4 * i + 1];
        out->c2[2 * i] = p->x2[2 * i] - c->tilde[4 * i + 2];
        out->c2[2 * i + 1] = p->x2[2 * i + 1] - c->tilde[4 * i + 3];
    }
    memcpy(out->err, c->err, n * sizeof(double));
    epi__points_ls(c->R, c->t, c->K1, c->K2, out->c1, out->c2, n, out->X, out->front, &vote);
    if (vote < 0) { /* the mirror image: reverse t and every X */
        c->t[0] = -c->t[0]; c->t[1] = -c->t[1]; c->t[2] = -c->t[2];
    }
    p->nfront = epi__points_ls(c->R, c->t, c->K1, c->K2, out->c1, out->c2, n, out->X, out->front, NULL);
    EPI_TRY(epi__rp_scale(p));
    for (i = 0; i < 3 * n; i++)
        out->X[i] *= p->scale;
    if (cfg->has_world)
        for (i = 0; i < n; i++) {
            double Y[3], *X = out->X + 3 * i;
            epi__matvec(3, cfg->Rc, X, Y);
            X[0] = Y[0] + cfg->tc[0];
            X[1] = Y[1] + cfg->tc[1];
            X[2] = Y[2] + cfg->tc[2];
        }
    EPI_FAIL_IF(!epi__all_finite(out->X, 3 * n) || !epi__all_finite(c->R, 9), p->msg, EPI_E_NUMERICAL,
                "the reconstruction is not finite");
    return EPI_OK;
}

/* the pose, F and the info keys of the winning hypothesis */
static void epi__rp_results(const epi__rp *p)
{
    const epi__recon_out *out = p->out;
    const epi__cand *c = &p->cand[p->best];
    double *info = out->info - EPI_RECON_INFO_F1; /* indexed by key */
    int k;
    memcpy(out->F, p->F, sizeof p->F);
    memcpy(out->R, c->R, sizeof c->R);
    for (k = 0; k < 3; k++)
        out->t[k] = c->t[k] * p->scale;
    info[EPI_RECON_INFO_F1] = c->f[0];
    info[EPI_RECON_INFO_F2] = c->f[1];
    info[EPI_RECON_INFO_F1_SD] = c->sd[0];
    info[EPI_RECON_INFO_F2_SD] = c->sd[1];
    info[EPI_RECON_INFO_FOCAL_METHOD_USED] = c->method;
    info[EPI_RECON_INFO_REPROJECTION_ERROR] = c->E;
    info[EPI_RECON_INFO_N] = (double)p->n;
    info[EPI_RECON_INFO_N_IN_FRONT] = (double)p->nfront;
    info[EPI_RECON_INFO_SCALE] = p->scale;
    info[EPI_RECON_INFO_FMAT_STATUS] = p->st_f;
    info[EPI_RECON_INFO_SIGMA] = p->sigma;
    info[EPI_RECON_INFO_HOMOGRAPHY_RESIDUAL] = p->hr.J_H;
    info[EPI_RECON_INFO_FMAT_RESIDUAL] = p->J_F;
    info[EPI_RECON_INFO_MODEL] = c->method == EPI_FOCAL_KNOWN ? EPI_RECON_MODEL_ESSENTIAL : EPI_RECON_MODEL_FUNDAMENTAL;
    info[EPI_RECON_INFO_PLANE_NX] = info[EPI_RECON_INFO_PLANE_NY] = info[EPI_RECON_INFO_PLANE_NZ] = 0.0;
    for (k = EPI_RECON_INFO_FOCAL_CRITERION_FREE; k <= EPI_RECON_INFO_FOCAL_ML; k++)
        info[k] = 0.0;
    if (p->has_choice) {
        info[EPI_RECON_INFO_FOCAL_CRITERION_FREE] = p->choice.crit_free;
        info[EPI_RECON_INFO_FOCAL_CRITERION_EQUAL] = p->choice.crit_equal;
        info[EPI_RECON_INFO_FOCAL_LR] = p->choice.lr;
        info[EPI_RECON_INFO_FOCAL_F1_FREE] = p->choice.f_free[0];
        info[EPI_RECON_INFO_FOCAL_F2_FREE] = p->choice.f_free[1];
        info[EPI_RECON_INFO_FOCAL_F_EQUAL] = p->choice.f_equal;
    }
    info[EPI_RECON_INFO_FOCAL_F1_SD_NOISE] = c->sd[0];
    info[EPI_RECON_INFO_FOCAL_F2_SD_NOISE] = c->sd[1];
    info[EPI_RECON_INFO_FOCAL_COV12] = c->cov12;
    info[EPI_RECON_INFO_FOCAL_ML] = c->ml;
    if (p->has_choice && (p->choice.ambiguous || p->choice.rejected)) {
        info[EPI_RECON_INFO_FOCAL_F1_SD_NOISE] = p->choice.sd_noise[0];
        info[EPI_RECON_INFO_FOCAL_F2_SD_NOISE] = p->choice.sd_noise[1];
    }
}

#define EPI__RP_WARN(w) (1 << ((w) - 1))

/* ---- warnings: EPI_RECON_INFO_WARNINGS and the status, the most
 * specific first */
static epi_status epi__rp_warnings(const epi__rp *p)
{
    const epi__recon_config *cfg = p->cfg;
    const epi__cand *c = &p->cand[p->best];
    const size_t n = p->n;
    int warnings = 0;
    if (c->method != EPI_FOCAL_KNOWN &&
        (c->sd[0] > cfg->focal_sd_warn * c->f[0] || c->sd[1] > cfg->focal_sd_warn * c->f[1]))
        warnings |= EPI__RP_WARN(EPI_W_FOCAL_UNCERTAIN);
    if (!cfg->homography_test) {
        /* the F step's own verdict (its status gives NOT_CONVERGED precedence) */
        double pref = 0.0;
        if (p->st_f == EPI_W_HOMOGRAPHY ||
            (epi_fmat_get_info(p->fm, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED, &pref) == EPI_OK && pref != 0.0))
            warnings |= EPI__RP_WARN(EPI_W_HOMOGRAPHY);
    }
    if (p->has_choice && p->choice.ambiguous)
        warnings |= EPI__RP_WARN(EPI_W_FOCAL_AMBIGUOUS);
    if (p->has_choice && p->choice.rejected)
        warnings |= EPI__RP_WARN(EPI_W_FOCAL_MODEL_REJECTED);
    if (p->nfront < n)
        warnings |= EPI__RP_WARN(EPI_W_POINTS_BEHIND);
    if (p->st_f == EPI_W_NOT_CONVERGED || !c->tri_conv)
        warnings |= EPI__RP_WARN(EPI_W_NOT_CONVERGED);
    p->out->info[EPI_RECON_INFO_WARNINGS - EPI_RECON_INFO_F1] = warnings;

    if (warnings & EPI__RP_WARN(EPI_W_FOCAL_MODEL_REJECTED))
        return epi__fail(p->msg, EPI_W_FOCAL_MODEL_REJECTED,
                         "focal lengths: f1 = f2 = %.6g px was imposed, but the free %.6g, %.6g px fit better "
                         "(criterion %.4g against %.4g px^2, likelihood ratio %.3g); the sd is widened to %.3g, "
                         "%.3g px (if the two cameras may differ, use the free or the automatic focal method)",
                         p->choice.f_equal, p->choice.f_free[0], p->choice.f_free[1], p->choice.crit_equal,
                         p->choice.crit_free, p->choice.lr, c->sd[0], c->sd[1]);
    if ((warnings & EPI__RP_WARN(EPI_W_FOCAL_AMBIGUOUS)) && p->choice.unmeasured)
        return epi__fail(p->msg, EPI_W_FOCAL_AMBIGUOUS,
                         "focal lengths: f1 = f2 = %.6g px rests on the assumption f1 = f2: these data do not "
                         "measure the free focal lengths (%s), so nothing tests it; the sd, %.3g px, holds if it "
                         "is true (one camera at one zoom: use the equalised focal method; otherwise give the "
                         "focal lengths, or priors)",
                         p->choice.f_equal, p->choice.f_free[0] > 0.0 ? "their relative sd is above focal_sd_warn" :
                         "the free method has no answer", c->sd[0]);
    if (warnings & EPI__RP_WARN(EPI_W_FOCAL_AMBIGUOUS))
        return epi__fail(p->msg, EPI_W_FOCAL_AMBIGUOUS,
                         "focal lengths: f1 = f2 = %.6g px fits as well as the free %.6g, %.6g px (criterion "
                         "%.4g against %.4g px^2) but they disagree beyond their standard deviations; the sd "
                         "is widened to %.3g, %.3g px (give the focal lengths, or priors, if you know them)",
                         p->choice.f_equal, p->choice.f_free[0], p->choice.f_free[1], p->choice.crit_equal,
                         p->choice.crit_free, c->sd[0], c->sd[1]);
    if (warnings & EPI__RP_WARN(EPI_W_FOCAL_UNCERTAIN))
        return epi__fail(p->msg, EPI_W_FOCAL_UNCERTAIN,
                         "focal lengths %.6g +- %.3g px, %.6g +- %.3g px: relative standard deviation above "
                         "%g; the reconstruction is unreliable (give the focal lengths if you know them)",
                         c->f[0], c->sd[0], c->f[1], c->sd[1], cfg->focal_sd_warn);
    if (warnings & EPI__RP_WARN(EPI_W_HOMOGRAPHY))
        return epi__fail(p->msg, EPI_W_HOMOGRAPHY,
                         "a homography explains the data about as well as F (F step's geometric AIC): planar "
                         "scene or pure rotation, so F and the reconstruction are not reliable");
    if (warnings & EPI__RP_WARN(EPI_W_POINTS_BEHIND))
        return epi__fail(p->msg, EPI_W_POINTS_BEHIND,
                         "%zu of %zu points are behind a camera or on the baseline (outliers, or points near "
                         "the epipoles)", n - p->nfront, n);
    if (warnings & EPI__RP_WARN(EPI_W_NOT_CONVERGED))
        return epi__fail(p->msg, EPI_W_NOT_CONVERGED,
                         "an iteration (F step or triangulation) reached its limit; the last iterate is used");
    return EPI_OK;
}

epi_status epi__recon_pipeline(epi__msg *msg, epi_fmat *fm, const epi__recon_config *cfg, const double *x1,
                               const double *x2, size_t n, double *scratch, const epi__recon_out *out)
{
    epi__rp p;
    epi_status st;
    memset(&p, 0, sizeof p);
    p.msg = msg;
    p.fm = fm;
    p.cfg = cfg;
    p.x1 = x1;
    p.x2 = x2;
    p.n = n;
    p.out = out;
    p.refine_work = scratch + 2 * EPI__RECON_HYP_SLOT * n; /* after the two hypotheses' slots */
    EPI_TRY(epi__rp_fmat(&p));
    EPI_TRY(epi__rp_image_scale(&p));
    st = epi__rp_homography(&p, scratch);
    if (st != EPI_OK) /* a failure, or the answer through the homography */
        return st;
    if (p.st_f == EPI_E_DEGENERATE) /* reported after the diagnosis, which may say why */
        return epi__fail(msg, p.st_f, "F step: %s", epi_fmat_last_message(fm));
    p.has_cov = epi_fmat_covariance(fm, p.VF) == EPI_OK;
    EPI_TRY(epi__rp_focal(&p, scratch));
    EPI_TRY(epi__rp_points(&p));
    epi__rp_results(&p);
    return epi__rp_warnings(&p);
}

/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The epi_recon handle: parameters, argument checks, and the pipeline of
 * 001 Fig. 4.1: F (a private epi_fmat, section 4.3), the diagnosis of a
 * planar scene or a pure rotation (section 4.6), focal lengths (4.4), motion
 * (4.5.1), optimal triangulation (4.5.2), 3-D points, cheirality and scale
 * (4.5.3). With EPI_FOCAL_AUTO both the equalised and the fixed focal
 * lengths are carried through the triangulation and the smaller
 * reprojection error wins (end of 4.5.2).
 */

#include "recon.h"

#define EPI__RNPARAM 16
#define EPI__RNINFO 14

struct epi_recon {
    epi__allocator alloc;
    epi__msg msg;
    double param[EPI__RNPARAM]; /* indexed by key - EPI_RECON_FOCAL_METHOD */
    int has_pp;
    double pp1[2], pp2[2];
    int has_world;
    double Rc[9], tc[3];
    epi_fmat *fm; /* the F step */
    /* results of the last successful run */
    int has_result;
    size_t n, cap;
    double *X, *c1, *c2, *err; /* 3n, 2n, 2n, n: one block of 8 cap doubles */
    unsigned char *front;      /* cap */
    double F[9], R[9], t[3];
    double info[EPI__RNINFO]; /* indexed by key - EPI_RECON_INFO_F1 */
};

typedef struct epi__rparam_spec {
    double lo, hi, def;
    int integer;
} epi__rparam_spec;

static const epi__rparam_spec epi__recon_params[EPI__RNPARAM] = {
    /* FOCAL_METHOD */ { 0, 4, EPI_FOCAL_AUTO, 1 },
    /* F1 */ { 0, 1e15, 0, 0 },
    /* F2 */ { 0, 1e15, 0, 0 },
    /* FMAT_METHOD */ { 0, 8, EPI_FMAT_METHOD_GOLD_STANDARD, 1 },
    /* MAX_ITER */ { 1, 100000, 100, 1 },
    /* TOL */ { 1e-16, 1, 1e-10, 0 },
    /* SCALE */ { 0, 2, EPI_SCALE_UNIT, 1 },
    /* BASELINE */ { 1e-12, 1e15, 1, 0 },
    /* POINT_I */ { 0, 1e15, 0, 1 },
    /* POINT_J */ { 0, 1e15, 1, 1 },
    /* DISTANCE */ { 1e-12, 1e15, 1, 0 },
    /* FOCAL_SD_WARN */ { 0, 1e15, 0.1, 0 },
    /* HOMOGRAPHY_TEST */ { 0, 1, 1, 1 },
    /* DEGENERACY_Z */ { 0, 100, EPI__DEGEN_Z_DEFAULT, 0 },
    /* DEGENERACY_TOL */ { 0, 1e-2, EPI__DEGEN_TOL_DEFAULT, 0 },
    /* REFINE_POSE */ { 0, 1, 1, 1 },
};

#define EPI__RP(rec, key) ((rec)->param[(key) - EPI_RECON_FOCAL_METHOD])
#define EPI__RI(rec, key) ((rec)->info[(key) - EPI_RECON_INFO_F1])

static int epi__recon_param_index(epi_recon_param p)
{
    long long k = (long long)p - (long long)EPI_RECON_FOCAL_METHOD; /* in long long: no overflow for any key */
    return (k >= 0 && k < EPI__RNPARAM) ? (int)k : -1;
}

epi_recon *epi_recon_create(void)
{
    epi_recon *rec = (epi_recon *)epi__alloc_array(&epi__default_allocator, 1, sizeof(epi_recon));
    int k;
    if (rec == NULL)
        return NULL;
    memset(rec, 0, sizeof *rec);
    rec->alloc = epi__default_allocator;
    for (k = 0; k < EPI__RNPARAM; k++)
        rec->param[k] = epi__recon_params[k].def;
    rec->fm = epi_fmat_create();
    if (rec->fm == NULL) {
        epi__release(&rec->alloc, rec);
        return NULL;
    }
    return rec;
}

void epi_recon_free(epi_recon *rec)
{
    epi__allocator a;
    if (rec == NULL)
        return;
    a = rec->alloc;
    epi_fmat_free(rec->fm);
    epi__release(&a, rec->X);
    epi__release(&a, rec->front);
    epi__release(&a, rec);
}

epi_status epi_recon_param_bounds(epi_recon_param p, double *lo_out, double *hi_out)
{
    int k = epi__recon_param_index(p);
    if (k < 0 || lo_out == NULL || hi_out == NULL)
        return EPI_E_INVALID_ARG;
    *lo_out = epi__recon_params[k].lo;
    *hi_out = epi__recon_params[k].hi;
    return EPI_OK;
}

epi_status epi_recon_set_param(epi_recon *rec, epi_recon_param p, double value)
{
    int k = epi__recon_param_index(p);
    if (rec == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&rec->msg);
    EPI_FAIL_IF(k < 0, &rec->msg, EPI_E_INVALID_ARG, "unknown epi_recon parameter %d", (int)p);
    EPI_FAIL_IF(!(value >= epi__recon_params[k].lo && value <= epi__recon_params[k].hi), &rec->msg,
                EPI_E_INVALID_ARG, "parameter %d = %g is outside [%g, %g]", (int)p, value,
                epi__recon_params[k].lo, epi__recon_params[k].hi);
    EPI_FAIL_IF(epi__recon_params[k].integer && !epi__is_integer(value), &rec->msg, EPI_E_INVALID_ARG,
                "parameter %d must be an integer, got %g", (int)p, value);
    rec->param[k] = value;
    return EPI_OK;
}

epi_status epi_recon_get_param(const epi_recon *rec, epi_recon_param p, double *value_out)
{
    int k = epi__recon_param_index(p);
    if (rec == NULL || value_out == NULL || k < 0)
        return EPI_E_INVALID_ARG;
    *value_out = rec->param[k];
    return EPI_OK;
}

epi_status epi_recon_set_principal_points(epi_recon *rec, const double pp1[2], const double pp2[2])
{
    if (rec == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&rec->msg);
    if (pp1 == NULL && pp2 == NULL) {
        rec->has_pp = 0;
        return EPI_OK;
    }
    EPI_FAIL_IF(pp1 == NULL || pp2 == NULL, &rec->msg, EPI_E_INVALID_ARG,
                "give both principal points, or both NULL to unset them");
    EPI_FAIL_IF(!epi__all_finite(pp1, 2) || !epi__all_finite(pp2, 2), &rec->msg, EPI_E_NONFINITE,
                "a principal point is not finite");
    memcpy(rec->pp1, pp1, sizeof rec->pp1);
    memcpy(rec->pp2, pp2, sizeof rec->pp2);
    rec->has_pp = 1;
    return EPI_OK;
}

epi_status epi_recon_set_image_size(epi_recon *rec, double width, double height)
{
    double pp[2];
    if (rec == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&rec->msg);
    EPI_FAIL_IF(!(width > 0.0 && height > 0.0 && isfinite(width) && isfinite(height)), &rec->msg,
                EPI_E_INVALID_ARG, "the image size must be positive and finite, got %g x %g", width, height);
    pp[0] = 0.5 * (width - 1.0);
    pp[1] = 0.5 * (height - 1.0);
    return epi_recon_set_principal_points(rec, pp, pp);
}

epi_status epi_recon_get_principal_points(const epi_recon *rec, double pp1_out[2], double pp2_out[2])
{
    if (rec == NULL || pp1_out == NULL || pp2_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!rec->has_pp)
        return EPI_E_NO_PRINCIPAL_POINT;
    memcpy(pp1_out, rec->pp1, sizeof rec->pp1);
    memcpy(pp2_out, rec->pp2, sizeof rec->pp2);
    return EPI_OK;
}

epi_status epi_recon_set_world_frame(epi_recon *rec, const double Rc[9], const double tc[3])
{
    if (rec == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&rec->msg);
    if (Rc == NULL && tc == NULL) {
        rec->has_world = 0;
        return EPI_OK;
    }
    EPI_FAIL_IF(Rc == NULL || tc == NULL, &rec->msg, EPI_E_INVALID_ARG,
                "give both Rc and tc, or both NULL for camera-1 coordinates");
    EPI_FAIL_IF(!epi__all_finite(Rc, 9) || !epi__all_finite(tc, 3), &rec->msg, EPI_E_NONFINITE,
                "the world frame is not finite");
    EPI_FAIL_IF(!epi__is_rotation(Rc, 1e-6), &rec->msg, EPI_E_INVALID_ARG,
                "Rc is not a rotation (orthonormal with det +1 within 1e-6)");
    memcpy(rec->Rc, Rc, sizeof rec->Rc);
    memcpy(rec->tc, tc, sizeof rec->tc);
    rec->has_world = 1;
    return EPI_OK;
}

const char *epi_recon_last_message(const epi_recon *rec)
{
    if (rec == NULL)
        return "epi_recon handle is NULL";
    return rec->msg.text;
}

/* --------------------------------------------------------------------- */
/* The pipeline                                                           */
/* --------------------------------------------------------------------- */

/* One focal-length hypothesis carried through motion and triangulation. */
typedef struct epi__cand {
    epi_status st;   /* < 0: this hypothesis failed (msg says why) */
    int method;
    double f[2], sd[2];
    double R[9], t[3];
    double E;        /* reprojection error (4.52), px^2 */
    int tri_conv;
    double *tilde;   /* 4n */
    double *err;     /* n */
    epi__msg msg;
} epi__cand;

/* Motion (4.40)-(4.42) for the focal lengths of c, then the optimal
 * triangulation for E = t x R (4.44)-(4.52). */
static epi_status epi__recon_solve(const epi_recon *rec, const double F[9], const double *x1, const double *x2,
                                   size_t n, epi__cand *c)
{
    epi__frame fr;
    epi__data d;
    double u[9], Rp[9], tp[3], FE[9], uE[9];
    epi_status st;
    fr.c1x = rec->pp1[0]; fr.c1y = rec->pp1[1];
    fr.c2x = rec->pp2[0]; fr.c2y = rec->pp2[1];
    fr.f0 = sqrt(c->f[0] * c->f[1]);
    epi__frame_F_to_u_cov(&fr, F, NULL, u, NULL);
    st = epi__motion_u(&fr, u, c->f, x1, x2, n, Rp, tp);
    if (st < 0)
        return epi__fail(&c->msg, st, "motion: the essential matrix has rank < 2 for f = (%g, %g)", c->f[0], c->f[1]);
    epi__pose_from_chapter(Rp, tp, c->R, c->t);
    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.fr = fr;
    d.tilde = NULL;
    if (c->method != EPI_FOCAL_FREE && (int)EPI__RP(rec, EPI_RECON_REFINE_POSE)) {
        double E;
        if (epi__refine_pose(&d, c->f, rec->pp1, rec->pp2, (int)EPI__RP(rec, EPI_RECON_MAX_ITER), c->R, c->t, &E) < 0)
            return epi__fail(&c->msg, EPI_E_NUMERICAL, "pose refinement: the reprojection error is not finite");
    }
    /* step (1) of 4.5.2: recompute E = t x R, i.e. F for these focal lengths */
    epi__fmat_from_pose(c->R, c->t, c->f, rec->pp1, rec->pp2, FE);
    epi__frame_F_to_u_cov(&fr, FE, NULL, uE, NULL);
    st = epi__triangulate(&d, uE, (int)EPI__RP(rec, EPI_RECON_MAX_ITER), c->tilde, c->err, &c->E);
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

static epi_status epi__recon_reserve(epi_recon *rec, size_t n)
{
    double *X;
    unsigned char *front;
    if (rec->cap >= n)
        return EPI_OK;
    X = (double *)epi__alloc_array(&rec->alloc, n, 8 * sizeof(double));
    front = (unsigned char *)epi__alloc_array(&rec->alloc, n, 1);
    if (X == NULL || front == NULL) {
        epi__release(&rec->alloc, X);
        epi__release(&rec->alloc, front);
        return epi__fail(&rec->msg, EPI_E_NO_MEMORY, "cannot allocate the results of %zu points", n);
    }
    epi__release(&rec->alloc, rec->X);
    epi__release(&rec->alloc, rec->front);
    rec->X = X;
    rec->front = front;
    rec->cap = n;
    return EPI_OK;
}

static epi_status epi__recon_pipeline(epi_recon *rec, const double *x1, const double *x2, size_t n,
                                      double *scratch)
{
    const int method = (int)EPI__RP(rec, EPI_RECON_FOCAL_METHOD);
    const int htest = (int)EPI__RP(rec, EPI_RECON_HOMOGRAPHY_TEST);
    epi__degen dg;
    epi__cand cand[2];
    epi__homog_result hr;
    double F[9], VF[81], J_F = 0.0, sigma = 0.0, ss = 0.0, f0g, scale = 1.0, fk[2];
    epi_status st_f, st;
    int ncand, k, best = -1, has_cov, warnings = 0, focal_used;
    size_t i, nfront;
    long vote = 0;

    dg.z = EPI__RP(rec, EPI_RECON_DEGENERACY_Z);
    dg.tol = EPI__RP(rec, EPI_RECON_DEGENERACY_TOL);
    fk[0] = EPI__RP(rec, EPI_RECON_F1);
    fk[1] = EPI__RP(rec, EPI_RECON_F2);

    /* ---- F (section 4.3) */
    if (epi_fmat_set_param(rec->fm, EPI_FMAT_METHOD, EPI__RP(rec, EPI_RECON_FMAT_METHOD)) < 0 ||
        epi_fmat_set_param(rec->fm, EPI_FMAT_MAX_ITER, EPI__RP(rec, EPI_RECON_MAX_ITER)) < 0 ||
        epi_fmat_set_param(rec->fm, EPI_FMAT_TOL, EPI__RP(rec, EPI_RECON_TOL)) < 0 ||
        epi_fmat_set_param(rec->fm, EPI_FMAT_HOMOGRAPHY_CHECK, htest ? 0.0 : 1.0) < 0)
        return epi__fail(&rec->msg, EPI_E_INVALID_ARG, "F step: %s", epi_fmat_last_message(rec->fm));
    st_f = epi_fmat_estimate(rec->fm, x1, x2, n, F);
    if (st_f < 0 && st_f != EPI_E_DEGENERATE)
        return epi__fail(&rec->msg, st_f, "F step: %s", epi_fmat_last_message(rec->fm));
    if (st_f >= 0) {
        epi_fmat_get_info(rec->fm, EPI_FMAT_INFO_RESIDUAL, &J_F);
        epi_fmat_get_info(rec->fm, EPI_FMAT_INFO_SIGMA, &sigma);
    }
    for (i = 0; i < n; i++) {
        double a = x1[2 * i] - rec->pp1[0], b = x1[2 * i + 1] - rec->pp1[1];
        double c = x2[2 * i] - rec->pp2[0], d = x2[2 * i + 1] - rec->pp2[1];
        ss += a * a + b * b + c * c + d * d;
    }
    f0g = sqrt(ss / (2.0 * (double)n)); /* image scale about the principal points */
    if (!(f0g > 0.0) || !isfinite(f0g))
        return epi__fail(&rec->msg, EPI_E_DEGENERATE, "every point is at the principal point (or the coordinates overflow)");

    /* ---- planar scene, pure rotation (section 4.6) */
    memset(&hr, 0, sizeof hr);
    if (htest) {
        /* a noise-free fit leaves the residuals at rounding level: a floor
         * far below any real noise lets "explains exactly" work */
        double floor2 = 1e-16 * f0g * f0g;
        int nfocal = method == EPI_FOCAL_KNOWN ? 0 : (method == EPI_FOCAL_FREE ? 2 : 1);
        st = epi__homography_test(x1, x2, n, rec->pp1, rec->pp2, nfocal, fk, J_F, floor2, &hr);
        if (st == EPI_OK && hr.explains) {
            EPI__RI(rec, EPI_RECON_INFO_HOMOGRAPHY_RESIDUAL) = hr.J_H;
            if (hr.rotation)
                return epi__fail(&rec->msg, EPI_E_PURE_ROTATION,
                                 "pure rotation or a scene too far away: a rotation homography K2 R K1^-1 explains "
                                 "the data (residual %.3g px^2, F: %.3g px^2), so there is no parallax and no 3-D "
                                 "information; translate the camera more, or compute the rotation from a homography",
                                 hr.J_rot, J_F);
            return epi__fail(&rec->msg, EPI_E_PLANAR_SCENE,
                             "planar scene: a homography explains the data (residual %.3g px^2, F: %.3g px^2), so "
                             "F is not unique; add points off the plane, or use homography-based reconstruction",
                             hr.J_H, J_F);
        }
    }
    if (st_f == EPI_E_DEGENERATE)
        return epi__fail(&rec->msg, st_f, "F step: %s", epi_fmat_last_message(rec->fm));
    has_cov = epi_fmat_covariance(rec->fm, VF) == EPI_OK;

    /* ---- focal lengths (4.4), motion (4.5.1), triangulation (4.5.2) */
    ncand = method == EPI_FOCAL_AUTO ? 2 : 1;
    for (k = 0; k < ncand; k++) {
        epi__cand *c = &cand[k];
        memset(c, 0, sizeof *c);
        c->method = method == EPI_FOCAL_AUTO ? (k == 0 ? EPI_FOCAL_EQUALISED : EPI_FOCAL_FIXED) : method;
        c->tilde = scratch + (size_t)k * 5 * n;
        c->err = c->tilde + 4 * n;
        if (c->method == EPI_FOCAL_KNOWN) {
            c->f[0] = fk[0];
            c->f[1] = fk[1];
            c->st = EPI_OK;
        } else {
            c->st = epi__focal_compute(&c->msg, c->method, F, rec->pp1, rec->pp2, has_cov ? VF : NULL, f0g, &dg,
                                       c->f, c->sd);
            if (!has_cov)
                c->sd[0] = c->sd[1] = HUGE_VAL;
        }
        if (c->st >= 0)
            c->st = epi__recon_solve(rec, F, x1, x2, n, c);
        if (c->st >= 0 && (best < 0 || c->E < cand[best].E))
            best = k;
    }
    if (best < 0) {
        if (ncand == 1)
            return epi__fail(&rec->msg, cand[0].st, "%s", cand[0].msg.text);
        /* both hypotheses failed: report the more specific diagnosis, then
         * the other (the equalised one states its own method) */
        k = epi__failure_rank(cand[1].st) >= epi__failure_rank(cand[0].st) ? 1 : 0;
        if (cand[0].st == cand[1].st)
            return epi__fail(&rec->msg, cand[1].st, "%s", cand[1].msg.text);
        return epi__fail(&rec->msg, cand[k].st, "%s; and %s", cand[k].msg.text, cand[1 - k].msg.text);
    }
    focal_used = cand[best].method;

    /* ---- 3-D points (4.58) from the corrected points, cheirality (4.59) */
    {
        epi__cand *c = &cand[best];
        for (i = 0; i < n; i++) {
            rec->c1[2 * i] = x1[2 * i] - c->tilde[4 * i];
            rec->c1[2 * i + 1] = x1[2 * i + 1] - c->tilde[4 * i + 1];
            rec->c2[2 * i] = x2[2 * i] - c->tilde[4 * i + 2];
            rec->c2[2 * i + 1] = x2[2 * i + 1] - c->tilde[4 * i + 3];
        }
        memcpy(rec->err, c->err, n * sizeof(double));
        epi__points_ls(c->R, c->t, c->f, rec->pp1, rec->pp2, rec->c1, rec->c2, n, rec->X, rec->front, &vote);
        if (vote < 0) { /* the mirror image: reverse t and every X */
            c->t[0] = -c->t[0]; c->t[1] = -c->t[1]; c->t[2] = -c->t[2];
        }
        nfront = epi__points_ls(c->R, c->t, c->f, rec->pp1, rec->pp2, rec->c1, rec->c2, n, rec->X, rec->front,
                                NULL);
        /* ---- scale (4.5.3) */
        if ((int)EPI__RP(rec, EPI_RECON_SCALE) == EPI_SCALE_BASELINE) {
            scale = EPI__RP(rec, EPI_RECON_BASELINE);
        } else if ((int)EPI__RP(rec, EPI_RECON_SCALE) == EPI_SCALE_DISTANCE) {
            size_t pi = (size_t)EPI__RP(rec, EPI_RECON_POINT_I), pj = (size_t)EPI__RP(rec, EPI_RECON_POINT_J);
            double dx = rec->X[3 * pi] - rec->X[3 * pj], dy = rec->X[3 * pi + 1] - rec->X[3 * pj + 1];
            double dz = rec->X[3 * pi + 2] - rec->X[3 * pj + 2], dd = sqrt(dx * dx + dy * dy + dz * dz);
            EPI_FAIL_IF(!(dd > 0.0) || !isfinite(EPI__RP(rec, EPI_RECON_DISTANCE) / dd), &rec->msg,
                        EPI_E_DEGENERATE, "points %zu and %zu coincide in the reconstruction: cannot scale by "
                        "their distance", pi, pj);
            scale = EPI__RP(rec, EPI_RECON_DISTANCE) / dd;
        }
        for (i = 0; i < 3 * n; i++)
            rec->X[i] *= scale;
        /* ---- world frame, eq. (4.60) */
        if (rec->has_world)
            for (i = 0; i < n; i++) {
                double Y[3], *X = rec->X + 3 * i;
                epi__matvec(3, rec->Rc, X, Y);
                X[0] = Y[0] + rec->tc[0];
                X[1] = Y[1] + rec->tc[1];
                X[2] = Y[2] + rec->tc[2];
            }
        EPI_FAIL_IF(!epi__all_finite(rec->X, 3 * n) || !epi__all_finite(c->R, 9), &rec->msg, EPI_E_NUMERICAL,
                    "the reconstruction is not finite");
        memcpy(rec->F, F, sizeof F);
        memcpy(rec->R, c->R, sizeof c->R);
        for (k = 0; k < 3; k++)
            rec->t[k] = c->t[k] * scale;

        EPI__RI(rec, EPI_RECON_INFO_F1) = c->f[0];
        EPI__RI(rec, EPI_RECON_INFO_F2) = c->f[1];
        EPI__RI(rec, EPI_RECON_INFO_F1_SD) = c->sd[0];
        EPI__RI(rec, EPI_RECON_INFO_F2_SD) = c->sd[1];
        EPI__RI(rec, EPI_RECON_INFO_FOCAL_METHOD_USED) = focal_used;
        EPI__RI(rec, EPI_RECON_INFO_REPROJECTION_ERROR) = c->E;
        EPI__RI(rec, EPI_RECON_INFO_N) = (double)n;
        EPI__RI(rec, EPI_RECON_INFO_N_IN_FRONT) = (double)nfront;
        EPI__RI(rec, EPI_RECON_INFO_SCALE) = scale;
        EPI__RI(rec, EPI_RECON_INFO_FMAT_STATUS) = st_f;
        EPI__RI(rec, EPI_RECON_INFO_SIGMA) = sigma;
        EPI__RI(rec, EPI_RECON_INFO_HOMOGRAPHY_RESIDUAL) = hr.J_H;
        EPI__RI(rec, EPI_RECON_INFO_FMAT_RESIDUAL) = J_F;

        /* ---- warnings */
        if (focal_used != EPI_FOCAL_KNOWN &&
            (c->sd[0] > EPI__RP(rec, EPI_RECON_FOCAL_SD_WARN) * c->f[0] ||
             c->sd[1] > EPI__RP(rec, EPI_RECON_FOCAL_SD_WARN) * c->f[1]))
            warnings |= 1 << (EPI_W_FOCAL_UNCERTAIN - 1);
        if (!htest) {
            /* the F step's own verdict (its status gives NOT_CONVERGED precedence) */
            double pref = 0.0;
            if (st_f == EPI_W_HOMOGRAPHY ||
                (epi_fmat_get_info(rec->fm, EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED, &pref) == EPI_OK && pref != 0.0))
                warnings |= 1 << (EPI_W_HOMOGRAPHY - 1);
        }
        if (nfront < n)
            warnings |= 1 << (EPI_W_POINTS_BEHIND - 1);
        if (st_f == EPI_W_NOT_CONVERGED || !c->tri_conv)
            warnings |= 1 << (EPI_W_NOT_CONVERGED - 1);
        EPI__RI(rec, EPI_RECON_INFO_WARNINGS) = warnings;
        rec->n = n;
        rec->has_result = 1;

        if (warnings & (1 << (EPI_W_FOCAL_UNCERTAIN - 1)))
            return epi__fail(&rec->msg, EPI_W_FOCAL_UNCERTAIN,
                             "focal lengths %.6g +- %.3g px, %.6g +- %.3g px: relative standard deviation above "
                             "%g; the reconstruction is unreliable (give the focal lengths if you know them)",
                             c->f[0], c->sd[0], c->f[1], c->sd[1], EPI__RP(rec, EPI_RECON_FOCAL_SD_WARN));
        if (warnings & (1 << (EPI_W_HOMOGRAPHY - 1)))
            return epi__fail(&rec->msg, EPI_W_HOMOGRAPHY,
                             "a homography explains the data about as well as F (F step's geometric AIC): planar "
                             "scene or pure rotation, so F and the reconstruction are not reliable");
        if (warnings & (1 << (EPI_W_POINTS_BEHIND - 1)))
            return epi__fail(&rec->msg, EPI_W_POINTS_BEHIND,
                             "%zu of %zu points are behind a camera or on the baseline (outliers, or points near "
                             "the epipoles)", n - nfront, n);
        if (warnings & (1 << (EPI_W_NOT_CONVERGED - 1)))
            return epi__fail(&rec->msg, EPI_W_NOT_CONVERGED,
                             "an iteration (F step or triangulation) reached its limit; the last iterate is used");
    }
    return EPI_OK;
}

epi_status epi_recon_run(epi_recon *rec, const double *x1, const double *x2, size_t n)
{
    double *scratch;
    epi_status st;
    int method;
    if (rec == NULL)
        return EPI_E_INVALID_ARG;
    epi__msg_clear(&rec->msg);
    rec->has_result = 0;
    EPI_TRY(epi__check_points(&rec->msg, x1, x2, n));
    EPI_FAIL_IF(!rec->has_pp, &rec->msg, EPI_E_NO_PRINCIPAL_POINT,
                "the principal points are not set; give them (epi_recon_set_principal_points) or the image size "
                "(epi_recon_set_image_size)");
    method = (int)EPI__RP(rec, EPI_RECON_FOCAL_METHOD);
    EPI_FAIL_IF(method == EPI_FOCAL_KNOWN && !(EPI__RP(rec, EPI_RECON_F1) > 0.0 && EPI__RP(rec, EPI_RECON_F2) > 0.0),
                &rec->msg, EPI_E_INVALID_ARG, "EPI_FOCAL_KNOWN needs EPI_RECON_F1 and EPI_RECON_F2 (px, > 0)");
    if ((int)EPI__RP(rec, EPI_RECON_SCALE) == EPI_SCALE_DISTANCE) {
        double pi = EPI__RP(rec, EPI_RECON_POINT_I), pj = EPI__RP(rec, EPI_RECON_POINT_J);
        EPI_FAIL_IF(pi >= (double)n || pj >= (double)n || pi == pj, &rec->msg, EPI_E_INVALID_ARG,
                    "EPI_SCALE_DISTANCE needs two different points below n = %zu, got %g and %g", n, pi, pj);
    }
    /* results (8n doubles, n bytes) and two hypotheses' corrections (10n) */
    EPI_TRY(epi__recon_reserve(rec, n));
    rec->c1 = rec->X + 3 * n;
    rec->c2 = rec->c1 + 2 * n;
    rec->err = rec->c2 + 2 * n;
    scratch = (double *)epi__alloc_array(&rec->alloc, n, 10 * sizeof(double));
    EPI_FAIL_IF(scratch == NULL, &rec->msg, EPI_E_NO_MEMORY, "cannot allocate scratch for %zu points", n);
    st = epi__recon_pipeline(rec, x1, x2, n, scratch);
    epi__release(&rec->alloc, scratch);
    if (st < 0)
        rec->has_result = 0;
    return st;
}

/* --------------------------------------------------------------------- */
/* Results                                                                */
/* --------------------------------------------------------------------- */

epi_status epi_recon_get_info(const epi_recon *rec, epi_recon_info key, double *value_out)
{
    long long k = (long long)key - (long long)EPI_RECON_INFO_F1; /* in long long: no overflow for any key */
    if (rec == NULL || value_out == NULL || k < 0 || k >= EPI__RNINFO)
        return EPI_E_INVALID_ARG;
    if (!rec->has_result)
        return EPI_E_NO_RESULT;
    *value_out = rec->info[k];
    return EPI_OK;
}

epi_status epi_recon_fundamental(const epi_recon *rec, double F_out[9])
{
    if (rec == NULL || F_out == NULL)
        return EPI_E_INVALID_ARG;
    if (!rec->has_result)
        return EPI_E_NO_RESULT;
    memcpy(F_out, rec->F, sizeof rec->F);
    return EPI_OK;
}

epi_status epi_recon_pose(const epi_recon *rec, double R_out[9], double t_out[3])
{
    if (rec == NULL || R_out == NULL || t_out == NULL || epi__overlaps(R_out, 9 * sizeof(double), t_out, 3 * sizeof(double)))
        return EPI_E_INVALID_ARG;
    if (!rec->has_result)
        return EPI_E_NO_RESULT;
    memcpy(R_out, rec->R, sizeof rec->R);
    memcpy(t_out, rec->t, sizeof rec->t);
    return EPI_OK;
}

/* Common checks of the array getters: NULL, no result, n of the last run. */
static epi_status epi__recon_array_check(const epi_recon *rec, const void *out, size_t n)
{
    if (rec == NULL || out == NULL)
        return EPI_E_INVALID_ARG;
    if (!rec->has_result)
        return EPI_E_NO_RESULT;
    return n == rec->n ? EPI_OK : EPI_E_INVALID_ARG;
}

epi_status epi_recon_points(const epi_recon *rec, double *X_out, size_t n)
{
    EPI_TRY(epi__recon_array_check(rec, X_out, n));
    memcpy(X_out, rec->X, 3 * n * sizeof(double));
    return EPI_OK;
}

epi_status epi_recon_corrected_points(const epi_recon *rec, double *x1_out, double *x2_out, size_t n)
{
    EPI_TRY(epi__recon_array_check(rec, x1_out, n));
    EPI_TRY(epi__recon_array_check(rec, x2_out, n));
    if (epi__overlaps(x1_out, 2 * n * sizeof(double), x2_out, 2 * n * sizeof(double)))
        return EPI_E_INVALID_ARG;
    memcpy(x1_out, rec->c1, 2 * n * sizeof(double));
    memcpy(x2_out, rec->c2, 2 * n * sizeof(double));
    return EPI_OK;
}

epi_status epi_recon_errors(const epi_recon *rec, double *err_out, size_t n)
{
    EPI_TRY(epi__recon_array_check(rec, err_out, n));
    memcpy(err_out, rec->err, n * sizeof(double));
    return EPI_OK;
}

epi_status epi_recon_in_front(const epi_recon *rec, unsigned char *in_front_out, size_t n)
{
    EPI_TRY(epi__recon_array_check(rec, in_front_out, n));
    memcpy(in_front_out, rec->front, n);
    return EPI_OK;
}

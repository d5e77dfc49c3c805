/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The answers of section 4.6 to its two failure modes, "it is possible to
 * compute 3-D structure and motion by exploiting the geometry of
 * projective transformation, or homography" and "the camera rotation can
 * be determined by computing the homography", for epi_recon_run when its
 * planar or rotation test fires (EPI_RECON_HOMOGRAPHY_ANSWER).
 *
 * Planar scene, focal lengths known: the Gold Standard H (src/hmat), its
 * decomposition into (R, t / d, n) with the first physically valid
 * solution (epi_hmat_decompose), |t| = 1 (then the scale of the handle),
 * the 3-D points triangulated from the corrected points, which satisfy H
 * and therefore the epipolar equation of (R, t) exactly.
 * Pure rotation: R by epi_hmat_fit_rotation with the known focal lengths,
 * or f1 = f2 and R together (epi__hmat_rotation_focal) otherwise; t = 0,
 * F = 0 (a rotation has no epipolar geometry), and the points are the
 * unit rays of image 1 (a rotation carries no depth).
 */
#include <float.h>

#include "../hmat/hmat.h"
#include "recon.h"

#define EPI__HA_WARN(w) (1 << ((w) - 1))

static void epi__ha_camera(double f, const double pp[2], double K[9])
{
    memset(K, 0, 9 * sizeof(double));
    K[0] = K[4] = f;
    K[2] = pp[0];
    K[5] = pp[1];
    K[8] = 1.0;
}

/* per-point Sampson error of the pixel homography H */
static double epi__ha_errors(const double H[9], const double *x1, const double *x2, size_t n, double *err)
{
    double E = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        const double a[3] = { x1[2 * i], x1[2 * i + 1], 1.0 }, b[3] = { x2[2 * i], x2[2 * i + 1], 1.0 };
        err[i] = epi__hmat_sampson(H, a, b);
        if (!(err[i] <= DBL_MAX)) /* a point H maps to infinity: the largest error there is */
            err[i] = DBL_MAX;
        E += err[i];
    }
    return E <= DBL_MAX ? E : DBL_MAX;
}

/* the scale of the handle (4.5.3) and the world frame (4.60) */
static epi_status epi__ha_scale_world(epi__msg *msg, const epi__recon_config *cfg, size_t n, const double *X0,
                                      double *X, double *scale)
{
    size_t i;
    *scale = 1.0;
    if (cfg->scale_mode == EPI_SCALE_BASELINE) {
        *scale = cfg->baseline;
    } else if (cfg->scale_mode == EPI_SCALE_DISTANCE) {
        const double *P = X0 + 3 * cfg->point_i, *Q = X0 + 3 * cfg->point_j;
        double dd = sqrt((P[0] - Q[0]) * (P[0] - Q[0]) + (P[1] - Q[1]) * (P[1] - Q[1]) + (P[2] - Q[2]) * (P[2] - Q[2]));
        EPI_FAIL_IF(!(dd > 0.0) || !isfinite(cfg->distance / dd), msg, EPI_E_DEGENERATE,
                    "points %zu and %zu coincide in the reconstruction: cannot scale by their distance",
                    cfg->point_i, cfg->point_j);
        *scale = cfg->distance / dd;
    }
    for (i = 0; i < n; i++) {
        double Y[3];
        int k;
        for (k = 0; k < 3; k++)
            Y[k] = X0[3 * i + k] * *scale;
        if (cfg->has_world) {
            epi__matvec(3, cfg->Rc, Y, X + 3 * i);
            for (k = 0; k < 3; k++)
                X[3 * i + k] += cfg->tc[k];
        } else {
            memcpy(X + 3 * i, Y, sizeof Y);
        }
    }
    return EPI_OK;
}

static epi_status epi__ha_planar(epi__msg *msg, const epi__recon_config *cfg, const double *x1, const double *x2,
                                 size_t n, double *tilde, const epi__recon_out *out, double nrm[3], double *E)
{
    epi__data d;
    epi__hopts o;
    double h[9], H[9], K1[9], K2[9], Rs[18], ts[6], ns[6], t[3], tn, scale;
    int it, conv, count, k;
    size_t i, nfront;
    EPI_FAIL_IF(cfg->focal_method != EPI_FOCAL_KNOWN, msg, EPI_E_PLANAR_SCENE,
                "planar scene: reconstructing it through its homography needs the focal lengths "
                "(focal_method = known)");
    d.n = n;
    d.x1 = x1;
    d.x2 = x2;
    d.tilde = NULL;
    o.max_iter = cfg->max_iter;
    o.tol = 1e-10;
    EPI_TRY(epi__frame_init(msg, &d.fr, x1, x2, n, 0, 0.0, 0.0, 0.0));
    EPI_TRY(epi__hmat_dlt(msg, &d, h));
    EPI_TRY(epi__hmat_gold(msg, &d, h, &o, tilde, &it, &conv, E));
    epi__hmat_to_px(&d.fr, h, H);
    for (i = 0; i < n; i++) {
        out->c1[2 * i] = x1[2 * i] - tilde[4 * i];
        out->c1[2 * i + 1] = x1[2 * i + 1] - tilde[4 * i + 1];
        out->c2[2 * i] = x2[2 * i] - tilde[4 * i + 2];
        out->c2[2 * i + 1] = x2[2 * i + 1] - tilde[4 * i + 3];
        out->err[i] = tilde[4 * i] * tilde[4 * i] + tilde[4 * i + 1] * tilde[4 * i + 1] +
                      tilde[4 * i + 2] * tilde[4 * i + 2] + tilde[4 * i + 3] * tilde[4 * i + 3];
    }
    if (cfg->has_cam) { /* the full cameras of epi_recon_set_cameras */
        memcpy(K1, cfg->K1, sizeof cfg->K1);
        memcpy(K2, cfg->K2, sizeof cfg->K2);
    } else {
        epi__ha_camera(cfg->f_known[0], cfg->pp1, K1);
        epi__ha_camera(cfg->f_known[1], cfg->pp2, K2);
    }
    EPI_FAIL_IF(epi_hmat_decompose(H, K1, K2, out->c1, out->c2, n, Rs, ts, ns, &count) < 0, msg,
                EPI_E_PLANAR_SCENE, "planar scene: its homography has no decomposition with the points in front");
    tn = sqrt(epi__dot3(ts, ts));
    EPI_FAIL_IF(!(tn > 0.0), msg, EPI_E_PLANAR_SCENE, "planar scene: no translation in the homography");
    for (k = 0; k < 3; k++) {
        t[k] = ts[k] / tn;
        nrm[k] = ns[k];
    }
    memcpy(out->R, Rs, 9 * sizeof(double));
    nfront = epi__points_ls(out->R, t, K1, K2, out->c1, out->c2, n, tilde, out->front, NULL);
    EPI_TRY(epi__ha_scale_world(msg, cfg, n, tilde, out->X, &scale));
    for (k = 0; k < 3; k++)
        out->t[k] = t[k] * scale;
    epi__fmat_from_pose(out->R, t, K1, K2, out->F);
    out->info[EPI_RECON_INFO_SCALE - EPI_RECON_INFO_F1] = scale;
    out->info[EPI_RECON_INFO_N_IN_FRONT - EPI_RECON_INFO_F1] = (double)nfront;
    return conv ? EPI_OK : EPI_W_NOT_CONVERGED;
}

static epi_status epi__ha_rotation(epi__msg *msg, const epi__recon_config *cfg, const double *x1, const double *x2,
                                   size_t n, double *rays, const epi__recon_out *out, double f[2], double sd[2],
                                   double *E)
{
    double K1[9], K2[9], K1i[9], K2i[9], H[9], T[9];
    epi_status st;
    size_t i;
    if (cfg->has_cam) { /* the full cameras of epi_recon_set_cameras */
        f[0] = cfg->K1[0];
        f[1] = cfg->K2[0];
        sd[0] = sd[1] = 0.0;
        memcpy(K1, cfg->K1, sizeof cfg->K1);
        memcpy(K2, cfg->K2, sizeof cfg->K2);
        st = epi_hmat_fit_rotation(x1, x2, n, K1, K2, out->R);
    } else if (cfg->focal_method == EPI_FOCAL_KNOWN) {
        f[0] = cfg->f_known[0];
        f[1] = cfg->f_known[1];
        sd[0] = sd[1] = 0.0;
        epi__ha_camera(f[0], cfg->pp1, K1);
        epi__ha_camera(f[1], cfg->pp2, K2);
        st = epi_hmat_fit_rotation(x1, x2, n, K1, K2, out->R);
    } else {
        EPI_FAIL_IF(cfg->focal_method == EPI_FOCAL_FREE, msg, EPI_E_PURE_ROTATION,
                    "pure rotation: its focal lengths are found for f1 = f2 only (focal_method free)");
        st = epi__hmat_rotation_focal(x1, x2, n, cfg->pp1, cfg->pp2, &f[0], &sd[0], out->R);
        f[1] = f[0];
        sd[1] = sd[0];
        epi__ha_camera(f[0], cfg->pp1, K1);
        epi__ha_camera(f[1], cfg->pp2, K2);
    }
    EPI_FAIL_IF(st < 0, msg, EPI_E_PURE_ROTATION, "pure rotation: the rotation homography could not be fitted (%s)",
                epi_status_message(st));
    (void)epi__hmat_camera_inverse(NULL, K1, K1i);
    (void)epi__hmat_camera_inverse(NULL, K2, K2i);
    epi__mat3_mul(out->R, K1i, T);
    epi__mat3_mul(K2, T, H);
    *E = epi__ha_errors(H, x1, x2, n, out->err);
    for (i = 0; i < n; i++) {
        double y[3], nn;
        y[0] = K1i[0] * x1[2 * i] + K1i[1] * x1[2 * i + 1] + K1i[2];
        y[1] = K1i[4] * x1[2 * i + 1] + K1i[5];
        y[2] = 1.0;
        nn = sqrt(epi__dot3(y, y));
        rays[3 * i] = y[0] / nn;
        rays[3 * i + 1] = y[1] / nn;
        rays[3 * i + 2] = y[2] / nn;
        out->front[i] = 1;
    }
    memcpy(out->c1, x1, 2 * n * sizeof(double));
    memcpy(out->c2, x2, 2 * n * sizeof(double));
    memset(out->t, 0, 3 * sizeof(double));
    {
        epi__recon_config c = *cfg; /* rays are directions: no scale */
        double scale;
        c.scale_mode = EPI_SCALE_UNIT;
        EPI_TRY(epi__ha_scale_world(msg, &c, n, rays, out->X, &scale));
    }
    out->info[EPI_RECON_INFO_SCALE - EPI_RECON_INFO_F1] = 0.0;
    out->info[EPI_RECON_INFO_N_IN_FRONT - EPI_RECON_INFO_F1] = (double)n;
    return st;
}

epi_status epi__recon_homography_answer(epi__msg *msg, const epi__recon_config *cfg, const double *x1,
                                        const double *x2, size_t n, int rotation, const double fstep[4],
                                        const double F_step[9], double *scratch, const epi__recon_out *out)
{
    double *info = out->info - EPI_RECON_INFO_F1; /* indexed by key */
    double f[2], sd[2], nrm[3] = { 0, 0, 0 }, E = 0.0;
    int warnings;
    epi_status st;
    if (rotation) {
        st = epi__ha_rotation(msg, cfg, x1, x2, n, scratch, out, f, sd, &E);
        memset(out->F, 0, 9 * sizeof(double)); /* a rotation has no F (F_step is the F step's guess, unused) */
        (void)F_step;
    } else {
        f[0] = cfg->f_known[0];
        f[1] = cfg->f_known[1];
        sd[0] = sd[1] = 0.0;
        st = epi__ha_planar(msg, cfg, x1, x2, n, scratch, out, nrm, &E);
    }
    if (st < 0)
        return st;
    EPI_FAIL_IF(!epi__all_finite(out->X, 3 * n) || !epi__all_finite(out->R, 9), msg, EPI_E_NUMERICAL,
                "the reconstruction through the homography is not finite");
    info[EPI_RECON_INFO_F1] = f[0];
    info[EPI_RECON_INFO_F2] = f[1];
    info[EPI_RECON_INFO_F1_SD] = sd[0];
    info[EPI_RECON_INFO_F2_SD] = sd[1];
    info[EPI_RECON_INFO_FOCAL_METHOD_USED] = cfg->focal_method == EPI_FOCAL_KNOWN ? EPI_FOCAL_KNOWN : EPI_FOCAL_FIXED;
    info[EPI_RECON_INFO_REPROJECTION_ERROR] = E;
    info[EPI_RECON_INFO_N] = (double)n;
    info[EPI_RECON_INFO_FMAT_STATUS] = fstep[2];
    info[EPI_RECON_INFO_SIGMA] = fstep[1];
    info[EPI_RECON_INFO_HOMOGRAPHY_RESIDUAL] = fstep[3];
    info[EPI_RECON_INFO_FMAT_RESIDUAL] = fstep[0];
    info[EPI_RECON_INFO_MODEL] = rotation ? EPI_RECON_MODEL_ROTATION : EPI_RECON_MODEL_HOMOGRAPHY;
    info[EPI_RECON_INFO_PLANE_NX] = nrm[0];
    info[EPI_RECON_INFO_PLANE_NY] = nrm[1];
    info[EPI_RECON_INFO_PLANE_NZ] = nrm[2];
    warnings = EPI__HA_WARN(rotation ? EPI_W_PURE_ROTATION : EPI_W_PLANAR_SCENE);
    if (st == EPI_W_NOT_CONVERGED)
        warnings |= EPI__HA_WARN(EPI_W_NOT_CONVERGED);
    if (info[EPI_RECON_INFO_N_IN_FRONT] < (double)n)
        warnings |= EPI__HA_WARN(EPI_W_POINTS_BEHIND);
    info[EPI_RECON_INFO_WARNINGS] = warnings;
    if (rotation)
        return epi__fail(msg, EPI_W_PURE_ROTATION,
                         "pure rotation: answered through the rotation homography (rotation only: t = 0, no "
                         "depth; residual %.3g px^2)", E);
    return epi__fail(msg, EPI_W_PLANAR_SCENE,
                     "planar scene: answered through the homography (pose and plane from its decomposition; "
                     "reprojection error %.3g px^2)", E);
}

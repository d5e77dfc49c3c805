/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Two-view reconstruction (001 sections 4.4-4.6), internal declarations.
 *
 * Frame. Every step works in the papers' representation of kernels.h with
 * the origin of each image at its principal point and a scale f0 (px):
 * x = ((x_px - pp_x) / f0, (y_px - pp_y) / f0, 1) and (x1, Fp x2) = 0, so
 * Fp is the transpose of the user's F in those coordinates (convert.c).
 * The papers take image x up and y right so that (x, y, z forward) is
 * right-handed; our pixels (x right, y down) with z forward are right-handed
 * too, and no formula of the chapter depends on which right-handed frame is
 * used: the chapter's equations apply unchanged and R, t come out directly
 * in our camera frame (x right, y down, z forward).
 *
 * Pose. The chapter's (t, R) (eqs. 4.22, 4.56) place camera 2 at t in
 * camera-1 coordinates, rotated by R: X1 = t + R X2, E = t x R. The public
 * pose is X2 = R' X1 + t' with R' = R^T, t' = -R^T t (same |t|).
 */
#ifndef EPI_RECON_H
#define EPI_RECON_H

#include "../kernels/kernels.h"

/* --- focal lengths (focal.c) -------------------------------------------- */

/** Degeneracy thresholds: a quantity g counts as zero when
 *  |g| <= tol + z sd(g) (sd only when a covariance is known). */
typedef struct epi__degen {
    double z;
    double tol;
} epi__degen;

#define EPI__DEGEN_Z_DEFAULT 3.0
#define EPI__DEGEN_TOL_DEFAULT 1e-9

/* The paper-frame F and its covariance come from epi__frame_F_to_u_cov
 * (src/kernels/convert.c, the one place of the conversion). */

/** Focal lengths for method FREE, EQUALISED or FIXED from the user F:
 *  chooses f0 (a first pass at @p f0_guess, then f0 = the focal length
 *  found, for conditioning), diagnoses the failure modes of section 4.6
 *  and computes f_out = {f1, f2} (equal for EQUALISED and FIXED).
 *  sd_out (2) is written when VF is given; it is HUGE_VAL when the
 *  propagation fails (the formula is not differentiable there). */
epi_status epi__focal_compute(epi__msg *msg, int method, const double F[9], const double pp1[2],
                              const double pp2[2], const double *VF, double f0_guess, const epi__degen *dg,
                              double f_out[2], double sd_out[2]);

/* --- motion and 3-D points (motion.c) ----------------------------------- */

/* --- cameras ------------------------------------------------------------
 * Every step below takes a full camera matrix per image, K row-major
 * [fx s cx; 0 fy cy; 0 0 1] (fx, fy > 0); the ideal pinhole of the chapter
 * (square pixels, no skew) is K = [f 0 cx; 0 f cy; 0 0 1]. The formulas are
 * written so that for that K they perform exactly the chapter's operations
 * (skew terms skipped when s = 0, fy / fx = 1 exactly): results for ideal
 * cameras do not depend on which form was used. */

/** K = [f 0 pp_x; 0 f pp_y; 0 0 1]. */
void epi__camera_ideal(double f, const double pp[2], double K_out[9]);

/** 1 if K is a valid camera: finite, upper triangular with last row
 *  (0, 0, 1), fx, fy > 0 and a finite inverse. */
int epi__camera_valid(const double K[9]);

/** Chapter pose from the paper F @p u of frame @p fr (origins at the
 *  principal points K1[2], K1[5] and K2[2], K2[5]) and the cameras K1, K2:
 *  E of (4.23) generalised to E = B1^T u B2 (B maps the scaled line of
 *  sight (fx/f0) K^-1 x to the frame's point), t by (4.40) over the n
 *  points, R by (4.41)-(4.42).
 *  @return EPI_OK or EPI_E_DEGENERATE (E of rank < 2), EPI_E_NUMERICAL. */
epi_status epi__motion_u(const epi__frame *fr, const double u[9], const double K1[9], const double K2[9],
                         const double *x1, const double *x2, size_t n, double Rp_out[9], double tp_out[3]);

/** Public pose (X2 = R X1 + t) from the chapter's (X1 = t + R X2). */
void epi__pose_from_chapter(const double Rp[9], const double tp[3], double R_out[9], double t_out[3]);

/** 3-D points by least squares on eq. (4.58) for the public pose, in
 *  camera-1 coordinates (X_out 3n). front_out (n, may be NULL): 1 if in
 *  front of both cameras. *vote_out (may be NULL): sum of sgn(Z) of (4.59).
 *  A point whose equations have rank < 3 (on the baseline) gets its
 *  minimum-norm solution and is not in front. @return points in front. */
size_t epi__points_ls(const double R[9], const double t[3], const double K1[9], const double K2[9],
                      const double *x1, const double *x2, size_t n, double *X_out,
                      unsigned char *front_out, long *vote_out);

/** User F = K2^-T [t]x R K1^-1 for the public pose (unit norm, sign fixed). */
void epi__fmat_from_pose(const double R[9], const double t[3], const double K1[9], const double K2[9],
                         double F_out[9]);

/** Closest rotation to A (SVD, det +1), eq. (4.42) style. */
epi_status epi__closest_rotation(const double A[9], double R_out[9]);
/** 1 if R is a rotation within tol (|R R^T - I| and |det R - 1|). */
int epi__is_rotation(const double R[9], double tol);

/* --- maximum-likelihood pose for fixed focal lengths (refine.c) --------- */

/** Minimise the reprojection error E (4.52) over the public pose (R, t),
 *  |t| = 1, for the fixed cameras K1, K2 (E in the user's pixels), the points of d being optimally
 *  triangulated (4.43)-(4.51) at every evaluation. R, t are updated in
 *  place (from the closed-form pose of 4.5.1); *E_out receives E (px^2).
 *  work: NULL, or EPI__REFINE_WORK n doubles (faster).
 *  @return EPI_OK or EPI_E_NUMERICAL (R, t unchanged). */
epi_status epi__refine_pose(const epi__data *d, const double K1[9], const double K2[9], int max_iter, double *work,
                            double R[9], double t[3], double *E_out);

/** The state of the joint refinement (refine.c): pose, cameras and which
 *  focal lengths move with it. With focal parameters the cameras K1, K2
 *  have their fx (and fy, skew in proportion) set to f[0], f[1]. */
enum { EPI__REF_FOCAL_NONE = 0, EPI__REF_FOCAL_EQUAL = 1, EPI__REF_FOCAL_FIRST = 2, EPI__REF_FOCAL_SECOND = 3,
       EPI__REF_FOCAL_BOTH = 4 };
typedef struct epi__refine_model {
    double R[9], t[3];         /* public pose, |t| = 1; updated */
    double K1[9], K2[9];       /* the cameras (their focal lengths are f when focal != NONE) */
    int focal;                 /* EPI__REF_FOCAL_*: NONE, f1 = f2, f1 alone, f2 alone, both */
    double f[2];               /* current f1, f2, px; updated */
    double prior_mu[2], prior_sd[2]; /* Gaussian priors (sd 0: none) */
    double prior_w;            /* sigma, px: the prior residual is prior_w (f - mu) / sd */
    double *work;              /* NULL, or EPI__REFINE_WORK n doubles: corrections kept between steps */
} epi__refine_model;

/** Doubles per point of epi__refine_model.work. */
#define EPI__REFINE_WORK 8
/** Doubles per point of one focal hypothesis's slot: corrections (4), errors (1). */
#define EPI__RECON_HYP_SLOT 5
/** Doubles per point of the pipeline's scratch: two hypotheses' slots, then
 *  the refinements' work. */
#define EPI__RECON_SCRATCH (2 * EPI__RECON_HYP_SLOT + EPI__REFINE_WORK)

/** Parameters of m: 5 (pose) plus its focal parameters (log f). */
int epi__refine_npar(const epi__refine_model *m);

/** Levenberg-Marquardt on the reprojection error (4.52), points eliminated
 *  by the optimal triangulation, plus the prior residuals; m is updated.
 *  JtJ_out (npar^2, may be NULL): the Gauss-Newton normal matrix at the
 *  result, parameters (w, a, b, log f...). @return EPI_OK or
 *  EPI_E_NUMERICAL (m unchanged in pose only when the first cost fails). */
epi_status epi__refine_model_run(const epi__data *d, epi__refine_model *m, int max_iter, double *E_out,
                                 double *JtJ_out);

/* --- focal lengths by maximum likelihood (focal_ml.c) ------------------- */

/** Gaussian priors on f1, f2 (px): mu 0 = none; sd 0 with mu > 0 = known. */
typedef struct epi__focal_prior {
    double mu[2], sd[2];
} epi__focal_prior;

/** The focal model of the joint refinement for a hypothesis of f1 = f2
 *  (@p equal) or free focal lengths under the priors; EPI__REF_FOCAL_NONE
 *  when the closed form is already the ML estimate (free, no prior). */
int epi__focal_ml_model(int equal, const epi__focal_prior *pr);

/** A start for the joint refinement when the closed form has none: the
 *  prior means (f1 = f2: their geometric mean, or the one given; free:
 *  both needed). @return 1 and f written, or 0. */
int epi__focal_prior_start(int equal, const epi__focal_prior *pr, double f[2]);

/** Refine (f, R, t) of model @p model (EPI__REF_FOCAL_*) jointly from the
 *  start f, R, t (ideal cameras at the principal points pp1, pp2): the ML
 *  estimate, or MAP with the priors, weighted by the noise level sigma
 *  (px). f, R, t updated; sd_out (2), *cov12_out: first-order covariance
 *  of f1, f2 from the Gauss-Newton matrix and the model's own residual
 *  (0 for a known focal length). work: NULL, or EPI__REFINE_WORK n doubles.
 *  @return EPI_OK or EPI_E_NUMERICAL (no output changed). */
epi_status epi__focal_ml(const epi__data *d, int model, const double pp1[2], const double pp2[2],
                         const epi__focal_prior *pr, double sigma, int max_iter, double *work, double f[2],
                         double R[9], double t[3], double sd_out[2], double *cov12_out);

/* --- model selection of EPI_FOCAL_AUTO (focal_select.c) ----------------- */

/** One hypothesis: f1 = f2 (equal) or free, its focal lengths, their sd
 *  and the reprojection error E (4.52) of its pose. */
typedef struct epi__focal_hyp {
    int ok, equal;
    double f[2], sd[2], E;
} epi__focal_hyp;

/** What the selection found (the info keys FOCAL_*). */
typedef struct epi__focal_choice {
    int best;                 /* index of the chosen hypothesis */
    double crit_free, crit_equal, lr;
    double f_free[2], f_equal;
    double sd[2];             /* the chosen hypothesis's sd, widened when ambiguous or rejected */
    double sd_noise[2];       /* ... before widening */
    int ambiguous;
    int rejected;             /* f1 = f2 imposed, and the criterion prefers the free model */
    int unmeasured;           /* AUTO kept f1 = f2, and the free focal lengths are not measured */
} epi__focal_choice;

/** Choose among nh hypotheses (the best f1 = f2 one against the free one)
 *  by @p criterion (enum epi_focal_criterion) for n points, image scale
 *  L (px); noise from the free model. A free estimate more than amb_z
 *  combined sd from a chosen f1 = f2 is an ambiguity; free focal lengths
 *  with a relative sd above @p sd_max (or none) are not measured, and
 *  AUTO's f1 = f2 then rests on the assumption (an ambiguity too). With
 *  @p imposed (EQUALISED, FIXED: f1 = f2 imposed) the f1 = f2 hypothesis
 *  is kept whatever the criterion says, a preference for the free one is
 *  a rejection, and only measured free focal lengths can make an
 *  ambiguity (focal_select.c).
 *  @return 0, or -1 if no hypothesis is ok. */
int epi__focal_select(const epi__focal_hyp *h, int nh, size_t n, double L, int criterion, double amb_z,
                      int imposed, double sd_max, epi__focal_choice *out);

/* --- homography diagnosis (homography_diagnosis.c) ---------------------- */

typedef struct epi__homog_result {
    double J_H;    /* Sampson residual of the best homography, px^2 */
    double J_rot;  /* ... of the best rotation homography K2 R K1^-1, px^2 */
    int explains;  /* 1 if a homography explains the data (geometric AIC) */
    int rotation;  /* 1 if that homography is a rotation: no parallax */
} epi__homog_result;

/** Fit a homography (DLT, then Levenberg-Marquardt on the Sampson error)
 *  and a rotation homography with @p nfocal free focal lengths (0: the
 *  known @p fknown, 1: f1 = f2, 2: both free), and compare them with the
 *  F residual J_F (n >= 8 points): a homography explains the data when
 *  J_H / (2n - 8) <= 2 J_F / (n - 7), and it is a rotation unless J_rot -
 *  J_H exceeds the 99.9% point of s2 chi^2(8 - p_rot), s2 = J_H / (2n - 8),
 *  p_rot = 3 + nfocal (homography_diagnosis.c explains why). Both noise estimates
 *  are floored at @p sigma2_floor (px^2), for noise-free data. When the
 *  points leave the homography itself undetermined (coincident, collinear)
 *  res->explains stays 0.
 *  @return EPI_OK or EPI_E_NUMERICAL. */
epi_status epi__homography_test(const double *x1, const double *x2, size_t n, const double pp1[2],
                                const double pp2[2], int nfocal, const double fknown[2], double J_F,
                                double sigma2_floor, epi__homog_result *res);

/* --- the pipeline of epi_recon_run (pipeline.c) ------------------------- */

/** The parameters of one reconstruction (from the handle's). */
typedef struct epi__recon_config {
    int focal_method;        /* enum epi_focal_method */
    double f_known[2];       /* EPI_RECON_F1, F2, px */
    int fmat_method;         /* enum epi_fmat_method of the F step */
    int max_iter;            /* F step, triangulation and pose refinement */
    double tol;              /* F step */
    int scale_mode;          /* enum epi_recon_scale */
    double baseline, distance;
    size_t point_i, point_j; /* EPI_SCALE_DISTANCE, checked < n by the caller */
    double focal_sd_warn;
    int homography_test;
    int refine_pose;
    int homography_answer;   /* EPI_RECON_HOMOGRAPHY_ANSWER */
    epi__degen dg;
    double pp1[2], pp2[2];
    int has_world;           /* the world frame of eq. (4.60): X_world = Rc X + tc */
    double Rc[9], tc[3];
    int has_cam;             /* epi_recon_set_cameras: KNOWN, f_known = fx, pp1, pp2 those of K1, K2 */
    double K1[9], K2[9];
    int focal_criterion;     /* EPI_RECON_FOCAL_CRITERION */
    int focal_ml;            /* EPI_RECON_FOCAL_ML */
    double focal_amb_z;      /* EPI_RECON_FOCAL_AMBIGUITY_Z */
    epi__focal_prior prior;  /* EPI_RECON_FOCAL_PRIOR_* */
} epi__recon_config;

/** Where the pipeline writes: the handle's result arrays (X 3n, c1 and c2
 *  2n, err n, front n bytes), F, R, t, and info[EPI__RECON_NINFO] indexed
 *  by key - EPI_RECON_INFO_F1. */
#define EPI__RECON_INFO_LAST EPI_RECON_INFO_FOCAL_ML /* the last key of enum epi_recon_info */
#define EPI__RECON_NINFO (EPI__RECON_INFO_LAST - EPI_RECON_INFO_F1 + 1)
typedef struct epi__recon_out {
    double *X, *c1, *c2, *err;
    unsigned char *front;
    double *F, *R, *t, *info;
} epi__recon_out;

/** 001 Fig. 4.1 on n >= 8 checked points: F by @p fm (a private epi_fmat),
 *  the diagnosis of section 4.6, focal lengths, motion, triangulation,
 *  3-D points, scale and world frame. scratch: EPI__RECON_SCRATCH n doubles. @return the
 *  status of epi_recon_run (out is complete when >= 0). */
epi_status epi__recon_pipeline(epi__msg *msg, epi_fmat *fm, const epi__recon_config *cfg, const double *x1,
                               const double *x2, size_t n, double *scratch, const epi__recon_out *out);

/** The answer of a planar scene (known focal lengths) or a pure rotation
 *  through the homography (homography_answer.c): pose, points, corrected
 *  points, errors, F and the info keys it determines, written to out; the
 *  pipeline's F-step figures (J_F, sigma, st_f) and the homography test's
 *  J_H are passed for the info keys, its F for a rotation. scratch: 4n doubles.
 *  @return EPI_W_PLANAR_SCENE or EPI_W_PURE_ROTATION (out complete), or
 *  < 0 (EPI_E_PLANAR_SCENE when the focal lengths are unknown). */
epi_status epi__recon_homography_answer(epi__msg *msg, const epi__recon_config *cfg, const double *x1,
                                        const double *x2, size_t n, int rotation, const double fstep[4],
                                        const double F_step[9], double *scratch, const epi__recon_out *out);

/* --- robust reconstruction (robust_recon.c, model_choice.c) ------------- */

/** The robust parameters of a run (EPI_RECON_ROBUST ...). */
typedef struct epi__recon_robust_config {
    int kind;               /* enum epi_recon_robust, not NONE */
    double threshold;       /* px; 0 = the search's default */
    double confidence, max_trials, seed;
    int model_selection;    /* enum epi__recon_model_selection */
    int focal_model;        /* EPI_RECON_ROBUST_FOCAL: enum epi__recon_robust_focal */
} epi__recon_robust_config;

/** Values of EPI_RECON_ROBUST_FOCAL: the public enum epi_recon_robust_focal. */
enum epi__recon_robust_focal {
    EPI__RECON_RF_AUTO = EPI_RECON_ROBUST_FOCAL_AUTO,               /* f1 = f2 assumed (EQUALISED, FIXED) */
    EPI__RECON_RF_FUNDAMENTAL = EPI_RECON_ROBUST_FOCAL_FUNDAMENTAL, /* the 7-point F search */
    EPI__RECON_RF_SHARED = EPI_RECON_ROBUST_FOCAL_SHARED            /* shared_focal_search.c */
};

/** Values of EPI_RECON_MODEL_SELECTION. */
enum epi__recon_model_selection {
    EPI__RECON_MS_OFF = 0,     /* E or F only */
    EPI__RECON_MS_GUARDED = 1, /* H when GRIC prefers it and the epipolar pose is weak (model_choice.c) */
    EPI__RECON_MS_GRIC = 2     /* H whenever GRIC prefers it */
};

/** The info keys EPI_RECON_INFO_INLIERS .. EPI__RECON_RINFO_LAST,
 *  indexed by key - EPI_RECON_INFO_INLIERS. */
#define EPI__RECON_RINFO_LAST EPI_RECON_INFO_EPIPOLAR_INLIERS
#define EPI__RECON_NRINFO (EPI__RECON_RINFO_LAST - EPI_RECON_INFO_INLIERS + 1)

/** What the robust searches found (robust_recon.c) for model_choice.c. */
typedef struct epi__recon_searches {
    double F[9];      /* pixel F of the epipolar search (K2^-T E K1^-1 with known cameras) */
    int dof;          /* 5 (E) or 7 (F) */
    double sigma;     /* the epipolar refit's noise estimate, px */
    double t_used;    /* its inlier threshold, px */
    size_t m_epi;     /* its inliers */
    int has_h;        /* the H search succeeded */
    double H[9];
    size_t m_h;       /* H's inliers */
    size_t m_both;    /* correspondences inliers of both */
} epi__recon_searches;

/** GRIC of both models (gric_out: epipolar, H) over all n correspondences
 *  and the model to answer through (EPI_RECON_MODEL_* of the epipolar
 *  model or EPI_RECON_MODEL_HOMOGRAPHY) under rule @p ms; *selected_out
 *  receives GRIC's own choice. */
int epi__recon_model_choice(const double *x1, const double *x2, size_t n, const epi__recon_searches *s, int ms,
                            double gric_out[2], int *selected_out);

/** epi_recon_run with robust estimation on checked arguments: the search
 *  (5-point E with known cameras, 7-point F otherwise; the private @p fm
 *  for F), the homography search and model choice, then the pipeline or
 *  the homography answer on the inliers; out's arrays are written for all
 *  n (NaN, front 0 for outliers), mask (n) and rinfo (EPI__RECON_NRINFO).
 *  scratch: EPI__RECON_SCRATCH n doubles. @return a status of epi_recon_run. */
epi_status epi__recon_robust(epi__msg *msg, epi_fmat *fm, const epi__allocator *a, const epi__recon_config *cfg,
                             const epi__recon_robust_config *rc, const double *x1, const double *x2, size_t n,
                             double *scratch, const epi__recon_out *out, unsigned char *mask, double *rinfo);

#endif /* EPI_RECON_H */

/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * libepipolar - statistically optimal fundamental-matrix computation and
 * 3-D reconstruction from two views.
 *
 * This is the stable, public C99 API. It is the only header that the
 * language bindings read (the Python cdef and the SWIG interface are
 * generated from it), so it contains nothing but plain C declarations.
 *
 * Conventions used by every function below (repeated where they matter):
 *   - Points are n interleaved pixel pairs: x[2*i] = x_i, x[2*i+1] = y_i.
 *     x1 holds the points of image 1, x2 the corresponding points of image 2.
 *   - F is 9 doubles, row-major, and satisfies x2^T F x1 = 0 for the
 *     homogeneous pixel coordinates (x, y, 1) (the OpenCV / Hartley-Zisserman
 *     convention). Returned F have unit Frobenius norm and a deterministic
 *     sign (the entry of largest magnitude is positive).
 *   - Camera frame: x right, y down, z forward. The pose (R, t) maps
 *     camera-1 coordinates to camera-2 coordinates: X2 = R X1 + t, with
 *     |t| = 1 unless a scale is given. R is 9 doubles, row-major.
 *   - Statuses: 0 success, > 0 success with a warning (outputs written),
 *     < 0 failure (outputs left untouched). epi_status_message() names each.
 *   - Handles are opaque and owned by the caller; one handle per thread,
 *     different handles are independent. There is no global state. The
 *     library never keeps a pointer the caller passed after a call returns.
 *
 * The papers this library implements use the transpose F^T, in coordinates
 * centred and divided by a scale f0; that conversion is internal.
 */
#ifndef EPIPOLAR_H
#define EPIPOLAR_H

#ifndef EPI_CDEF
#  include <stddef.h> /* size_t (the cdef generator already knows it) */
#endif

/* ======================================================================
 * Version
 * ====================================================================== */

#define EPI_VERSION_MAJOR 1 /* CMake reads these three lines */
#define EPI_VERSION_MINOR 1
#define EPI_VERSION_PATCH 0
#define EPI_VERSION_NUMBER (EPI_VERSION_MAJOR * 10000 + EPI_VERSION_MINOR * 100 + EPI_VERSION_PATCH)

/* ======================================================================
 * Visibility
 * ====================================================================== */

#if defined(EPI_CDEF) || defined(SWIG) /* the generators see bare declarations */
#  define EPI_API
#elif defined(_WIN32) && defined(EPI_BUILDING_DLL)
#  define EPI_API __declspec(dllexport)
#elif defined(_WIN32) && !defined(EPI_STATIC)
#  define EPI_API __declspec(dllimport)
#elif defined(__GNUC__) && __GNUC__ >= 4
#  define EPI_API __attribute__((visibility("default")))
#else
#  define EPI_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** @return EPI_VERSION_NUMBER of the library actually linked. */
EPI_API int epi_version_number(void);
/** @return "MAJOR.MINOR.PATCH" of the library actually linked; static text. */
EPI_API const char *epi_version_string(void);

/* ======================================================================
 * Status
 *
 * Values are fixed forever and never renumbered. Ranges:
 *     1 ..  19  warnings (the result is written)
 *    -1 .. -19  generic failures
 *   -20 .. -39  fundamental-matrix failures
 *   -40 .. -59  reconstruction failures (section 4.6 of the chapter)
 * ====================================================================== */

typedef int epi_status; /* 0 ok, > 0 ok with a warning, < 0 failure */

enum epi_status_code {
    EPI_OK = 0,
    /** An iteration reached its limit; the last iterate is returned. */
    EPI_W_NOT_CONVERGED = 1,
    /** A homography explains the data about as well as F does (planar
     *  scene or pure rotation; the two models' noise estimates are compared): F
     *  is not well determined. */
    EPI_W_HOMOGRAPHY = 2,
    /** A focal length has a relative standard deviation above
     *  EPI_RECON_FOCAL_SD_WARN: the reconstruction is unreliable. */
    EPI_W_FOCAL_UNCERTAIN = 3,
    /** Some reconstructed points lie behind a camera. */
    EPI_W_POINTS_BEHIND = 4,
    /** The scene is planar: motion and structure were computed from the
     *  homography of the plane (@since 1.1). */
    EPI_W_PLANAR_SCENE = 5,
    /** Pure rotation (no parallax): the rotation was computed from the
     *  homography; there is no 3-D structure (@since 1.1). */
    EPI_W_PURE_ROTATION = 6,
    /** A robust search found a model but its refit on the inliers could not
     *  be trusted: the best consistent hypothesis is returned (@since 1.1). */
    EPI_W_UNREFINED = 7,
    /** EPI_FOCAL_AUTO kept f1 = f2 but the data do not confirm it: the free
     *  focal lengths fit about as well and disagree beyond their standard
     *  deviations (which are then widened by the part of the disagreement
     *  the noise does not explain), or the data do not measure the free
     *  focal lengths at all and the answer rests on f1 = f2 alone. The
     *  focal lengths are unreliable (@since 1.1). */
    EPI_W_FOCAL_AMBIGUOUS = 8,
    /** f1 = f2 was imposed (focal method EQUALISED or FIXED) but the free
     *  focal lengths fit the data better by the model-selection criterion
     *  of EPI_FOCAL_AUTO: the f1 = f2 estimate is returned, its standard
     *  deviations widened by the disagreement, and it is unreliable
     *  (@since 1.1). */
    EPI_W_FOCAL_MODEL_REJECTED = 9,

    /** NULL pointer, unknown key, or a value outside its bounds. */
    EPI_E_INVALID_ARG = -1,
    /** An allocation failed. */
    EPI_E_NO_MEMORY = -2,
    /** An input contains NaN or infinity. */
    EPI_E_NONFINITE = -3,
    /** n is so large that the array sizes overflow size_t. */
    EPI_E_OVERFLOW = -4,
    /** A numerical step failed (a decomposition did not converge, or an
     *  intermediate became non-finite). */
    EPI_E_NUMERICAL = -5,
    /** A result was requested before a successful computation. */
    EPI_E_NO_RESULT = -6,
    /** An output array overlaps an input array. */
    EPI_E_ALIASING = -7,

    /** Fewer correspondences than the model needs (8 for F, 5 for E, 4 for
     *  a homography). */
    EPI_E_TOO_FEW_POINTS = -20,
    /** The correspondences do not determine F (identical or collinear
     *  points, a homography fitting exactly, ...). */
    EPI_E_DEGENERATE = -21,

    /* -40 .. -59: reconstruction failure modes, see the recon section. */
    /** The principal points were not set. */
    EPI_E_NO_PRINCIPAL_POINT = -40,
    /** A focal length cannot be computed: the square root's argument is not
     *  positive (eq. 4.30) or xi, eta <= -1. */
    EPI_E_FOCAL_IMAGINARY = -41,
    /** Fixating configuration ((k, F k) ~ 0): the free method cannot
     *  separate f and f'. */
    EPI_E_FIXATING = -42,
    /** Symmetric configuration (fixating, the optical axes and the baseline
     *  an isosceles triangle, or parallel axes): no focal length can be
     *  computed even if f1 = f2. */
    EPI_E_SYMMETRIC = -43,
    /** Pure rotation or a scene too far away: no parallax. */
    EPI_E_PURE_ROTATION = -44,
    /** Planar scene: a homography explains the data, F is not unique. */
    EPI_E_PLANAR_SCENE = -45,
    /** Pure translation with parallel optical axes (F skew-symmetric): no
     *  focal length can be computed even if f1 = f2. */
    EPI_E_PURE_TRANSLATION = -46,
    /** Camera advancing along its optical axis (one viewpoint on the other
     *  camera's optical axis): the free method fails, the fixed one works. */
    EPI_E_ADVANCING_CAMERA = -47,
    /** A camera matrix K is invalid: not finite, singular, last row not
     *  (0, 0, 1), or a focal length not positive (@since 1.1). */
    EPI_E_INVALID_CAMERA = -48
};

/** @return a static, never-NULL English sentence for status @p s
 *  ("unknown status" for values that are not defined). */
EPI_API const char *epi_status_message(epi_status s);

/** @return the C name of status @p s ("EPI_E_DEGENERATE"), static and
 *  never NULL: "EPI_W_UNKNOWN" / "EPI_E_UNKNOWN" for undefined positive /
 *  negative values (@since 1.1). */
EPI_API const char *epi_status_name(epi_status s);

/* ----------------------------------------------------------------------
 * Statuses by function: the one list of what each function can return
 * (every @return below lists the same; tests/status_contract.py checks
 * that, docs/reliability.md explains the tests). For every
 * function: NULL pointers and unknown keys give EPI_E_INVALID_ARG first,
 * then EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW (before any element is read),
 * EPI_E_NONFINITE, EPI_E_ALIASING (an output overlapping an input or
 * another output), then the data. On failure (< 0) no output is written
 * and the handle holds no result; on a warning (> 0) all are written.
 *
 *   epi_fmat_set_param, _get_param, _param_bounds,
 *   epi_recon_set_param, _get_param, _param_bounds,
 *   epi_recon_set_image_size ........ OK, INVALID_ARG
 *   epi_fmat_param_key, _param_info, _param_choice,
 *   epi_recon_param_key, _param_info, _param_choice
 *       ............................. OK, INVALID_ARG
 *   epi_fmat_estimate ............... OK, W_NOT_CONVERGED, W_HOMOGRAPHY,
 *       INVALID_ARG, NO_MEMORY, NONFINITE, OVERFLOW, NUMERICAL, ALIASING,
 *       TOO_FEW_POINTS, DEGENERATE
 *   epi_fmat_estimate_batch ......... OK, INVALID_ARG, NO_MEMORY, OVERFLOW,
 *       ALIASING (each pair's status as epi_fmat_estimate's, in status_out)
 *   epi_fmat_get_info, _inliers ..... OK, INVALID_ARG, NO_RESULT
 *   epi_fmat_covariance ............. OK, INVALID_ARG, NUMERICAL, NO_RESULT
 *   epi_fmat_reserve, epi_recon_reserve
 *       ............................. OK, INVALID_ARG, NO_MEMORY, OVERFLOW
 *   epi_emat_reserve, epi_hmat_reserve
 *       ............................. OK, INVALID_ARG, NO_MEMORY, OVERFLOW
 *   epi_kcr_bound ................... OK, INVALID_ARG, NONFINITE, OVERFLOW,
 *       NUMERICAL, ALIASING, TOO_FEW_POINTS, DEGENERATE
 *   epi_sampson_errors .............. OK, INVALID_ARG, NONFINITE, OVERFLOW,
 *       NUMERICAL, ALIASING, DEGENERATE (F = 0, or a point without
 *       epipolar lines)
 *   epi_seven_point ................. OK, INVALID_ARG, NONFINITE, NUMERICAL,
 *       ALIASING, DEGENERATE
 *   epi_recon_set_principal_points,
 *   epi_recon_set_world_frame ....... OK, INVALID_ARG, NONFINITE
 *   epi_recon_get_principal_points .. OK, INVALID_ARG, NO_PRINCIPAL_POINT
 *   epi_recon_set_cameras ........... OK, INVALID_ARG, INVALID_CAMERA
 *   epi_recon_run ................... OK, W_NOT_CONVERGED, W_HOMOGRAPHY,
 *       W_FOCAL_UNCERTAIN, W_POINTS_BEHIND, W_PLANAR_SCENE, W_PURE_ROTATION, INVALID_ARG, NO_MEMORY,
 *       W_FOCAL_AMBIGUOUS, W_FOCAL_MODEL_REJECTED,
 *       NONFINITE, OVERFLOW, NUMERICAL, TOO_FEW_POINTS, DEGENERATE,
 *       NO_PRINCIPAL_POINT, FOCAL_IMAGINARY, FIXATING, SYMMETRIC,
 *       PURE_ROTATION, PLANAR_SCENE, PURE_TRANSLATION, ADVANCING_CAMERA
 *   epi_recon_get_info, _fundamental, _pose, _points, _corrected_points,
 *   _errors, _in_front, _inliers .... OK, INVALID_ARG, NO_RESULT
 *   epi_focal_free, _equalised ...... OK, INVALID_ARG, NONFINITE, NUMERICAL,
 *       ALIASING, FOCAL_IMAGINARY, FIXATING, SYMMETRIC, PURE_TRANSLATION,
 *       ADVANCING_CAMERA
 *   epi_focal_fixed ................. OK, INVALID_ARG, NONFINITE, NUMERICAL,
 *       ALIASING, FOCAL_IMAGINARY, SYMMETRIC, PURE_TRANSLATION
 *   epi_motion_from_fmat ............ OK, INVALID_ARG, NONFINITE, OVERFLOW,
 *       NUMERICAL, ALIASING, DEGENERATE
 *   epi_triangulate_optimal ......... OK, W_NOT_CONVERGED, INVALID_ARG,
 *       NONFINITE, OVERFLOW, NUMERICAL, ALIASING
 *   epi_triangulate_points .......... OK, W_POINTS_BEHIND, INVALID_ARG,
 *       NONFINITE, OVERFLOW, NUMERICAL, ALIASING
 *   epi_fundamental_from_pose ....... OK, INVALID_ARG, NONFINITE, NUMERICAL,
 *       ALIASING
 *   epi_five_point ................... OK, INVALID_ARG, NONFINITE,
 *       NUMERICAL, ALIASING, DEGENERATE
 *   epi_emat_set_param, _get_param, _param_bounds, _param_key,
 *   _param_info, _param_choice, epi_hmat_set_param, _get_param,
 *   _param_bounds, _param_key, _param_info, _param_choice .. OK,
 *       INVALID_ARG
 *   epi_emat_estimate ................ OK, W_NOT_CONVERGED, W_UNREFINED,
 *       INVALID_ARG, NO_MEMORY, NONFINITE, OVERFLOW, NUMERICAL, ALIASING,
 *       TOO_FEW_POINTS, DEGENERATE, INVALID_CAMERA
 *   epi_emat_pose, _inliers, _covariance, _get_info,
 *   epi_hmat_get_info, _covariance, _inliers .. OK, INVALID_ARG, NO_RESULT
 *   epi_emat_kcr_bound ............... OK, INVALID_ARG, NONFINITE,
 *       OVERFLOW, ALIASING, TOO_FEW_POINTS, DEGENERATE, INVALID_CAMERA
 *   epi_hmat_estimate ................ OK, W_NOT_CONVERGED, INVALID_ARG,
 *       NO_MEMORY, NONFINITE, OVERFLOW, NUMERICAL, ALIASING,
 *       TOO_FEW_POINTS, DEGENERATE
 *   epi_hmat_kcr_bound ............... OK, INVALID_ARG, NONFINITE,
 *       OVERFLOW, NUMERICAL, ALIASING, TOO_FEW_POINTS, DEGENERATE
 *   epi_hmat_decompose ............... OK, INVALID_ARG, NONFINITE,
 *       OVERFLOW, NUMERICAL, ALIASING, DEGENERATE, INVALID_CAMERA
 *   epi_hmat_rotation ................ OK, INVALID_ARG, NONFINITE,
 *       NUMERICAL, ALIASING, DEGENERATE, INVALID_CAMERA
 *   epi_hmat_fit_rotation ............ OK, W_NOT_CONVERGED, INVALID_ARG,
 *       NONFINITE, OVERFLOW, NUMERICAL, ALIASING, TOO_FEW_POINTS,
 *       DEGENERATE, INVALID_CAMERA
 *   epi_hmat_rotation_focal .......... OK, W_NOT_CONVERGED, INVALID_ARG,
 *       NONFINITE, OVERFLOW, NUMERICAL, ALIASING, TOO_FEW_POINTS,
 *       DEGENERATE
 *   epi_model_select ................. OK, INVALID_ARG, NONFINITE, OVERFLOW,
 *       NUMERICAL, ALIASING, TOO_FEW_POINTS, DEGENERATE
 * ---------------------------------------------------------------------- */

/* ======================================================================
 * Parameters (every handle)
 *
 * Every handle's parameters are doubles keyed by an enum, with a name,
 * a kind, a default, bounds and a one-line doc that the library reports
 * (epi_<handle>_param_info); epi_<handle>_param_count and _param_key
 * enumerate them in header order, and _param_choice names the values of
 * an ENUM parameter. Names are lower_snake_case ("max_iter", "method";
 * choices "gold_standard"): the spelling of the bindings and of the CLI
 * (which writes --max-iter and accepts both - and _). docs/parameters.md
 * is printed from these tables (`epipolar params --markdown`).
 * ====================================================================== */

/** Kinds of parameter values (@since 1.1). */
enum epi_param_kind {
    EPI_PARAM_REAL = 0,    /* a real in [lo, hi] */
    EPI_PARAM_INTEGER = 1, /* an integer in [lo, hi] */
    EPI_PARAM_ENUM = 2,    /* one of the named choices (lo, hi: the smallest and largest) */
    EPI_PARAM_FLAG = 3     /* 0 or 1 */
};

/* ======================================================================
 * Fundamental matrix: epi_fmat
 *
 * An estimator handle holds the options (set with epi_fmat_set_param; they
 * are sticky) and the results of the last call of epi_fmat_estimate (read
 * with epi_fmat_get_info and epi_fmat_covariance).
 * ====================================================================== */

typedef struct epi_fmat epi_fmat;

/** Methods (values of EPI_FMAT_METHOD). Sections refer to Kanatani &
 *  Sugaya, "Fundamental Matrix Computation: Theory and Practice" (2008). */
enum epi_fmat_method {
    EPI_FMAT_METHOD_LS = 0,            /* least squares + SVD correction (Hartley's 8-point), (39)-(40) */
    EPI_FMAT_METHOD_TAUBIN = 1,        /* Taubin + SVD correction, (41)-(46) */
    EPI_FMAT_METHOD_ML_SVD = 2,        /* unconstrained ML (3.2) + SVD correction */
    EPI_FMAT_METHOD_ML_OPTIMAL = 3,    /* unconstrained ML + optimal correction, (15)-(18) */
    EPI_FMAT_METHOD_LM7 = 4,           /* 7-parameter Levenberg-Marquardt, section 4 */
    EPI_FMAT_METHOD_CFNS = 5,          /* constrained FNS of Chojnacki et al., (62)-(63) */
    EPI_FMAT_METHOD_EFNS = 6,          /* extended FNS, (58)-(66) (default) */
    EPI_FMAT_METHOD_HYBRID = 7,        /* LM7 from ML_OPTIMAL and EFNS; smaller residual wins */
    EPI_FMAT_METHOD_GOLD_STANDARD = 8  /* EFNS-based bundle adjustment, section 7 */
};

/** Initial values of the iterative methods (values of EPI_FMAT_INIT). */
enum epi_fmat_init {
    EPI_FMAT_INIT_LS = 0,
    EPI_FMAT_INIT_TAUBIN = 1,    /* default */
    EPI_FMAT_INIT_ML_OPTIMAL = 2 /* for LM7, CFNS, EFNS only */
};

/** Unconstrained-ML solvers used by ML_SVD, ML_OPTIMAL and the
 *  Gold-Standard fallback (values of EPI_FMAT_ML_SOLVER). */
enum epi_fmat_solver {
    EPI_FMAT_SOLVER_FNS = 0, /* default, (19)-(25) */
    EPI_FMAT_SOLVER_HEIV = 1, /* (26)-(34) */
    EPI_FMAT_SOLVER_PGN = 2   /* projective Gauss-Newton, (35)-(38) */
};

/** Coordinate origin used internally (values of EPI_FMAT_CENTERING). LS and
 *  Taubin depend on it by design; the optimal methods do not. */
enum epi_fmat_centering {
    EPI_FMAT_CENTER_CENTROID = 0, /* each image centred at its points' centroid (default) */
    EPI_FMAT_CENTER_GIVEN = 1     /* both images centred at (EPI_FMAT_CENTER_X, EPI_FMAT_CENTER_Y) */
};

/** Robust estimation (values of EPI_FMAT_ROBUST), docs/robust.md: 7-point
 *  samples are scored by the Sampson distance d of every correspondence
 *  (the square root of epi_sampson_errors), the inliers of the best one are
 *  refitted with EPI_FMAT_METHOD, and the inliers recomputed for that F. */
enum epi_fmat_robust {
    EPI_FMAT_ROBUST_NONE = 0,     /* every correspondence is an inlier (default) */
    EPI_FMAT_ROBUST_RANSAC = 1,   /* the sample with the most inliers d <= EPI_FMAT_ROBUST_THRESHOLD wins */
    EPI_FMAT_ROBUST_MSAC = 2,     /* ... the least sum of min(d^2, threshold^2) */
    EPI_FMAT_ROBUST_LMEDS = 3,    /* ... the least median of d^2 (the h-th smallest, h = floor((n + 8) / 2));
                                     inliers d <= 2.5 s, s = 1.4826 (1 + 5 / (n - 7)) sqrt(median) (needs fewer
                                     than 50% outliers; the threshold serves only the stopping rule and the
                                     degeneracy check) */
    EPI_FMAT_ROBUST_LO_RANSAC = 4 /* MSAC, promising samples refined by EPI_FMAT_METHOD on their inliers
                                     (local optimisation; recommended) */
};

/** Parameters. Each is a double; epi_fmat_param_bounds gives its range.
 *  Integer-valued parameters must hold an integer. */
typedef enum epi_fmat_param {
    EPI_FMAT_METHOD = 100,     /* enum epi_fmat_method, default EFNS */
    EPI_FMAT_INIT = 101,       /* enum epi_fmat_init, default TAUBIN */
    EPI_FMAT_ML_SOLVER = 102,  /* enum epi_fmat_solver, default FNS */
    EPI_FMAT_F0 = 103,         /* scale f0 in px; 0 = automatic (RMS distance of the points from the origin) */
    EPI_FMAT_MAX_ITER = 104,   /* iteration limit of every loop, default 100 */
    EPI_FMAT_TOL = 105,        /* convergence: update of unit-norm F below this, default 1e-10 */
    EPI_FMAT_CENTERING = 106,  /* enum epi_fmat_centering, default CENTROID */
    EPI_FMAT_CENTER_X = 107,   /* px, used with EPI_FMAT_CENTER_GIVEN, default 0 */
    EPI_FMAT_CENTER_Y = 108,   /* px, used with EPI_FMAT_CENTER_GIVEN, default 0 */
    EPI_FMAT_HOMOGRAPHY_CHECK = 109, /* 1 = warn with EPI_W_HOMOGRAPHY (default), 0 = off; made only by the
                                        methods that minimise J: ML_OPTIMAL, LM7, EFNS, HYBRID, GOLD_STANDARD */
    /* robust estimation (docs/robust.md) */
    EPI_FMAT_ROBUST = 120,            /* enum epi_fmat_robust, default NONE */
    EPI_FMAT_ROBUST_THRESHOLD = 121,  /* inlier threshold on the Sampson distance, px, default 3 (keeps 99.7% of
                                         the inliers at a noise of 1 px per coordinate); [1e-12, 1e12] */
    EPI_FMAT_ROBUST_CONFIDENCE = 122, /* probability of drawing one outlier-free sample, default 0.999; [0, 1] */
    EPI_FMAT_ROBUST_MAX_TRIALS = 123, /* samples of 7 at most, default 100000; [1, 1e9] */
    EPI_FMAT_ROBUST_ADAPTIVE = 124,   /* 1 = stop once the confidence is reached (default), 0 = draw MAX_TRIALS */
    EPI_FMAT_SEED = 125,              /* seed of the handle's random generator, reset at every estimate (same
                                         seed and data, same result on any thread), default 0; [0, 2^53 - 1] */
    EPI_FMAT_ROBUST_DEGENERACY_CHECK = 126 /* 1 = test each new best sample for five or more points on one
                                              plane and then search F by plane and parallax (DEGENSAC,
                                              default), 0 = off */
    /* 127..149 reserved for robust estimation; 1000..1999 for experiments */
} epi_fmat_param;

/** Results of the last successful epi_fmat_estimate (epi_fmat_get_info). */
typedef enum epi_fmat_info {
    EPI_FMAT_INFO_RESIDUAL = 200,           /* Sampson error sum J of eq. (14) for the returned F, px^2 */
    EPI_FMAT_INFO_REPROJECTION_ERROR = 201, /* eq. (71) in px^2: Gold Standard's final E (GOLD_STANDARD
                                               only, EPI_E_NO_RESULT otherwise; for any F,
                                               epi_triangulate_optimal gives it) */
    EPI_FMAT_INFO_SIGMA = 202,              /* noise estimate sqrt(J / (N - 7)), px */
    EPI_FMAT_INFO_ITERATIONS = 203,         /* iterations of the main loop */
    EPI_FMAT_INFO_CONVERGED = 204,          /* 1 or 0 */
    EPI_FMAT_INFO_METHOD_USED = 205,        /* method that produced F (HYBRID: the winner;
                                               GOLD_STANDARD: 8, or the fallback used) */
    EPI_FMAT_INFO_N = 206,                  /* number of correspondences */
    EPI_FMAT_INFO_F0 = 207,                 /* f0 actually used, px */
    EPI_FMAT_INFO_RANK_RATIO = 208,         /* sigma3 / sigma1 of the returned F */
    EPI_FMAT_INFO_HOMOGRAPHY_RESIDUAL = 209, /* Sampson residual of the fitted homography, px^2 (0 when the
                                                spectrum of the data rules a homography out and no fit is made) */
    EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED = 210, /* 1 if a homography explains the data (the reason for
                                                EPI_W_HOMOGRAPHY; also set when another warning is returned) */
    /* robust estimation; with EPI_FMAT_ROBUST on, RESIDUAL, REPROJECTION_ERROR, SIGMA, ITERATIONS, the
       homography test and epi_fmat_covariance refer to the final fit on the inliers, N to all points */
    EPI_FMAT_INFO_INLIERS = 211,            /* inliers of the returned F (n when EPI_FMAT_ROBUST is NONE) */
    EPI_FMAT_INFO_TRIALS = 212,             /* samples of 7 drawn (0 when NONE) */
    EPI_FMAT_INFO_ROBUST_SCORE = 213,       /* score of the returned F over all n points: RANSAC its inlier count;
                                               MSAC, LO_RANSAC sum min(d^2, t^2) px^2; LMedS its median d^2, px^2
                                               (EPI_E_NO_RESULT when NONE) */
    EPI_FMAT_INFO_ROBUST_THRESHOLD = 214,   /* inlier threshold used, px: EPI_FMAT_ROBUST_THRESHOLD, or LMedS's
                                               2.5 s (EPI_E_NO_RESULT when NONE) */
    EPI_FMAT_INFO_DEGENERATE_SAMPLES = 215  /* best-so-far samples found to have >= 5 points on one plane (0 when
                                               NONE or with the check off) */
} epi_fmat_info;

/** Create an estimator with default parameters.
 *  @return the handle, or NULL only when out of memory. Free with epi_fmat_free. */
EPI_API epi_fmat *epi_fmat_create(void);

/** Free an estimator. NULL is a no-op. */
EPI_API void epi_fmat_free(epi_fmat *est);

/** Create an estimator whose memory all comes from the caller's allocator
 *  (docs/embedded.md): the handle itself, its workspace and every buffer of
 *  every call on it. There is no global state: each handle keeps its own
 *  allocator, and handles with different allocators are independent.
 *  @param alloc_fn  returns @p size bytes aligned like malloc's (for any
 *                   double or size_t), or NULL when out of memory (the call
 *                   then fails with EPI_E_NO_MEMORY). Called with @p user.
 *  @param free_fn   releases a block alloc_fn returned (never NULL blocks).
 *                   May be a no-op for an arena (then reserve first:
 *                   growing the workspace releases the smaller block).
 *  @param user      passed to both, untouched; may be NULL.
 *  The library never calls realloc. Both functions are called only from
 *  calls on this handle (or a recon handle that owns it), on that thread;
 *  epi_fmat_estimate_batch with threads > 1 also calls them from its
 *  worker threads, concurrently (the allocator must then be thread-safe).
 *  @return the handle, or NULL (alloc_fn or free_fn NULL, or out of
 *  memory). Free with epi_fmat_free, which uses free_fn.
 *  @since 1.1 */
EPI_API epi_fmat *epi_fmat_create_with_allocator(void *(*alloc_fn)(void *user, size_t size),
                                                 void (*free_fn)(void *user, void *ptr), void *user);

/** Pre-size the workspace of @p est for calls with up to @p n
 *  correspondences, with any method and robust setting: afterwards no call
 *  with n or fewer points allocates. Calls with more points grow it again
 *  (one allocation, kept). Leaves the parameters alone and drops the result.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL), EPI_E_OVERFLOW,
 *  EPI_E_NO_MEMORY. @since 1.1 */
EPI_API epi_status epi_fmat_reserve(epi_fmat *est, size_t n);

/** Bytes that an epi_fmat handle asks its allocator for, at most, counting
 *  everything it holds at once (handle, workspace, inlier mask), over any
 *  sequence of calls with up to @p n correspondences (any method, robust or
 *  not; n = 0: the handle alone). The allocator's own overhead per block is
 *  not included (at most 3 blocks are live).
 *  @return the bound, or 0 when it overflows size_t. @since 1.1 */
EPI_API size_t epi_fmat_memory_bound(size_t n);

/** Set parameter @p p to @p value.
 *  @return EPI_OK, or EPI_E_INVALID_ARG (NULL handle, unknown key, NaN, value
 *  outside epi_fmat_param_bounds, or a non-integer for an integer parameter);
 *  on failure the old value is kept. */
EPI_API epi_status epi_fmat_set_param(epi_fmat *est, epi_fmat_param p, double value);

/** Read parameter @p p into *value_out.
 *  @return EPI_OK or EPI_E_INVALID_ARG (NULL pointer, unknown key). */
EPI_API epi_status epi_fmat_get_param(const epi_fmat *est, epi_fmat_param p, double *value_out);

/** Inclusive bounds [*lo_out, *hi_out] of parameter @p p.
 *  @return EPI_OK or EPI_E_INVALID_ARG (NULL pointer, unknown key). */
EPI_API epi_status epi_fmat_param_bounds(epi_fmat_param p, double *lo_out, double *hi_out);

/** Number of parameters of epi_fmat (@since 1.1). */
EPI_API size_t epi_fmat_param_count(void);

/** The @p index-th parameter key of epi_fmat in header order, 0 <= index <
 *  epi_fmat_param_count() (@since 1.1).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, index past the end). */
EPI_API epi_status epi_fmat_param_key(size_t index, int *key_out);

/** What the library knows of parameter @p p (@since 1.1): its name
 *  (static, lower_snake_case), kind (enum epi_param_kind), default,
 *  inclusive bounds and a one-line doc (static). Every output may be NULL.
 *  @return EPI_OK, EPI_E_INVALID_ARG (unknown key). */
EPI_API epi_status epi_fmat_param_info(epi_fmat_param p, const char **name_out, int *kind_out, double *default_out,
                                      double *lo_out, double *hi_out, const char **doc_out);

/** The @p index-th named value of the EPI_PARAM_ENUM parameter @p p
 *  (@since 1.1): its name (static), value and doc (static). Every output
 *  may be NULL.
 *  @return EPI_OK, EPI_E_INVALID_ARG (unknown key, not an ENUM, index past
 *  the last choice). */
EPI_API epi_status epi_fmat_param_choice(epi_fmat_param p, size_t index, const char **name_out, double *value_out,
                                        const char **doc_out);

/** Estimate F from @p n correspondences.
 *  @param x1     n interleaved (x, y) pixel pairs of image 1 (2n doubles)
 *  @param x2     the corresponding points of image 2 (2n doubles)
 *  @param F_out  9 doubles, row-major, x2^T F x1 = 0, unit norm, rank 2
 *  @return EPI_OK; EPI_W_HOMOGRAPHY (reported first) or EPI_W_NOT_CONVERGED (F written);
 *          EPI_E_INVALID_ARG (NULL), EPI_E_TOO_FEW_POINTS (n < 8),
 *          EPI_E_OVERFLOW, EPI_E_NONFINITE, EPI_E_ALIASING (F_out overlaps
 *          x1 or x2), EPI_E_DEGENERATE, EPI_E_NUMERICAL, EPI_E_NO_MEMORY.
 *          On failure F_out is untouched and the handle holds no result.
 *  With EPI_FMAT_ROBUST on (docs/robust.md), F is the configured method on
 *  the inliers found among the n >= 8 correspondences (epi_fmat_inliers);
 *  EPI_E_DEGENERATE also when fewer than 8 of them are inliers. Results
 *  depend only on the data, the parameters and EPI_FMAT_SEED. */
EPI_API epi_status epi_fmat_estimate(epi_fmat *est, const double *x1, const double *x2, size_t n,
                                     double F_out[9]);

/** Read a result of the last successful epi_fmat_estimate.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, unknown key), EPI_E_NO_RESULT. */
EPI_API epi_status epi_fmat_get_info(const epi_fmat *est, epi_fmat_info key, double *value_out);

/** First-order covariance of the returned unit-norm F (eq. 12 evaluated at
 *  the estimate, sigma^2 = SIGMA^2): 81 doubles, row-major, indexed like
 *  the row-major entries of F. It has rank 7: its null space holds F itself
 *  and the direction normal to det F = 0.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT, EPI_E_NUMERICAL (the
 *  covariance is not finite). */
EPI_API epi_status epi_fmat_covariance(const epi_fmat *est, double cov_out[81]);

/** Inlier mask of the last successful epi_fmat_estimate: mask_out[i] = 1 if
 *  correspondence i is an inlier of the returned F, else 0 (all 1 when
 *  EPI_FMAT_ROBUST is NONE). Every inlier has a Sampson distance <=
 *  EPI_FMAT_INFO_ROBUST_THRESHOLD t from F and every correspondence beyond t
 *  is an outlier; a few within t are outliers too, when their distance from
 *  the F fitted without them exceeds t or their leverage marks them as
 *  mismatches (docs/robust.md). F is the configured method on the inliers.
 *  @param n  must be the n of that estimate (mask_out holds n bytes).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, n differs), EPI_E_NO_RESULT. */
EPI_API epi_status epi_fmat_inliers(const epi_fmat *est, unsigned char *mask_out, size_t n);

/** Message of the last call on @p est: why it failed or warned, "" if it
 *  succeeded plainly. Borrowed: valid until the next call on @p est. Never
 *  NULL (a NULL handle gives a static text). */
EPI_API const char *epi_fmat_last_message(const epi_fmat *est);

/* ----------------------------------------------------------------------
 * Batches of independent problems (docs/scale.md)
 * ---------------------------------------------------------------------- */

/** Largest worker count epi_fmat_estimate_batch accepts (@since 1.1). */
#define EPI_BATCH_MAX_THREADS 256

/** Estimate F for @p npairs independent problems in one call, with the
 *  parameters of @p est for all of them (@since 1.1). Pair k is the
 *  offsets[k+1] - offsets[k] correspondences starting at correspondence
 *  offsets[k] of the flat arrays x1, x2 (interleaved x, y in pixels, 2 *
 *  offsets[npairs] doubles each). Pair k is estimated as by
 *  epi_fmat_estimate on a handle with the same parameters and EPI_FMAT_SEED
 *  = (seed + k) mod 2^53, seed the handle's: re-running that one call
 *  gives the same status, F and mask, and its message. Results depend
 *  only on the data, the parameters and k, never on @p threads.
 *  @param offsets  npairs + 1 non-decreasing values, offsets[0] = 0.
 *  @param threads  0 or 1: the calling thread does all the work; > 1: up to
 *         that many threads (the caller's and threads - 1 started for the
 *         call, ended before it returns); at most EPI_BATCH_MAX_THREADS.
 *  @param F_out  9 * npairs doubles: F of pair k at F_out + 9k.
 *  @param status_out  npairs statuses: that of pair k's estimate (a pair
 *         with fewer than 8 correspondences gets EPI_E_TOO_FEW_POINTS, one
 *         with NaN EPI_E_NONFINITE, ...). A failed pair's F, mask and
 *         residual are left untouched.
 *  @param mask_out  offsets[npairs] bytes, or NULL: the inlier mask of pair
 *         k (epi_fmat_inliers) at mask_out + offsets[k].
 *  @param residual_out  npairs doubles, or NULL: EPI_FMAT_INFO_RESIDUAL of
 *         pair k (px^2).
 *  Memory: one handle and one workspace per worker, from the allocator of
 *  @p est, reused from pair to pair (it grows only for a pair larger than
 *  every earlier one of that worker), all released before the call
 *  returns: per worker at most 8 blocks, each within epi_fmat_memory_bound
 *  of the largest pair, and under 1 KiB of bookkeeping (docs/embedded.md). Afterwards @p est holds no result;
 *  its message names how many pairs failed and why the first one did.
 *  @return EPI_OK when the call was valid and every status is written
 *  (look at status_out for each pair); EPI_E_INVALID_ARG (NULL handle,
 *  offsets, F_out or status_out; x1 or x2 NULL with correspondences;
 *  threads out of range; offsets[0] != 0 or decreasing), EPI_E_OVERFLOW
 *  (npairs or offsets[npairs] so large that array sizes overflow),
 *  EPI_E_ALIASING (an output overlaps an input or another output),
 *  EPI_E_NO_MEMORY (no worker could be set up): then nothing is written. */
EPI_API epi_status epi_fmat_estimate_batch(epi_fmat *est, const double *x1, const double *x2, const size_t *offsets,
                                           size_t npairs, int threads, double *F_out, epi_status *status_out,
                                           unsigned char *mask_out, double *residual_out);

/* ======================================================================
 * Fundamental-matrix utilities (no handle; they report by status only)
 * ====================================================================== */

/** The KCR lower bound (eq. 12) on the covariance of any unbiased estimator
 *  of the unit-norm F, in the same parametrisation as epi_fmat_covariance.
 *  @param x1, x2   the TRUE correspondences (n interleaved pixel pairs)
 *  @param F        the TRUE F (x2^T F x1 = 0; any scale)
 *  @param sigma    noise standard deviation in px (per coordinate)
 *  @param cov_out  81 doubles: sigma^2 (sum P xi xi^T P / (u, V0 u))^-_7,
 *                  the pseudo-inverse of rank 7 (the papers print 8; see
 *                  docs/kcr.md). sqrt(trace) is the D_KCR of eq. (70).
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW,
 *          EPI_E_NONFINITE, EPI_E_ALIASING (cov_out overlaps an input),
 *          EPI_E_DEGENERATE, EPI_E_NUMERICAL. */
EPI_API epi_status epi_kcr_bound(const double *x1, const double *x2, size_t n, const double F[9],
                                 double sigma, double cov_out[81]);

/** Sampson error of each correspondence for F (eq. 80 in px^2).
 *  @param err_out  n doubles. @return EPI_OK, EPI_E_INVALID_ARG,
 *  EPI_E_NONFINITE, EPI_E_OVERFLOW, EPI_E_ALIASING, EPI_E_DEGENERATE (F = 0,
 *  or a point without epipolar lines), EPI_E_NUMERICAL. */
EPI_API epi_status epi_sampson_errors(const double F[9], const double *x1, const double *x2, size_t n,
                                      double *err_out);

/** The 7-point minimal solver: the fundamental matrices through exactly 7
 *  correspondences (x2^T F x1 = 0 for each, det F = 0), the roots of a cubic
 *  in the pencil of the two null vectors of the 7 epipolar equations,
 *  solved in normalised coordinates (centroid, RMS scale).
 *  @param x1, x2     7 interleaved pixel pairs each (14 doubles)
 *  @param F_out      27 doubles: *count_out matrices of 9 (row-major, unit
 *                    norm, sign fixed); the entries after them are untouched
 *  @param count_out  1 or 3 (2 only when both null vectors are singular)
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL), EPI_E_NONFINITE, EPI_E_ALIASING,
 *          EPI_E_DEGENERATE (the 7 equations are dependent: coincident or
 *          collinear points, ...), EPI_E_NUMERICAL. */
EPI_API epi_status epi_seven_point(const double *x1, const double *x2, double F_out[27], int *count_out);

/** The 5-point minimal solver (Stewenius, Engels & Nister 2006; Nister
 *  2004): the essential matrices E with y2^T E y1 = 0 for five
 *  correspondences of normalised coordinates y = K^-1 x (interleaved
 *  x, y; the third coordinate is 1).
 *  @param y1, y2     10 doubles each (5 points).
 *  @param E_out      90 doubles: *count_out matrices of 9, row-major, each
 *                    of unit Frobenius norm with its entry of largest
 *                    magnitude positive; entries past them are untouched.
 *  @param count_out  number of real solutions, 0 to 10 (0 is possible with
 *                    noisy points).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL), EPI_E_NONFINITE, EPI_E_ALIASING,
 *          EPI_E_DEGENERATE (the five equations are dependent: repeated or
 *          collinear points, ...), EPI_E_NUMERICAL.
 *  @since 1.1 */
EPI_API epi_status epi_five_point(const double y1[10], const double y2[10], double E_out[90], int *count_out);

/* ======================================================================
 * Essential matrix with known cameras (epi_emat, @since 1.1)
 *
 * E satisfies y2^T E y1 = 0 for normalised coordinates y = K^-1 x (x in
 * pixels, homogeneous); F = K2^-T E K1^-1. K is row-major 3x3 (OpenCV's
 * cameraMatrix) with last row (0, 0, 1), positive focal lengths, skew
 * allowed. The pose maps camera 1 to camera 2: X2 = R X1 + t, |t| = 1.
 * Robust estimation draws samples of 5 (epi_five_point), scores them by
 * the Sampson distance in pixels, selects the pose by cheirality, and
 * refits the 5-DOF pose that minimises the sum of squared Sampson
 * distances on the inliers (docs/calibrated.md).
 * ====================================================================== */

typedef struct epi_emat epi_emat;

/** Robust estimation (values of EPI_EMAT_ROBUST); the same values as the
 *  epi_fmat choices of the same name. @since 1.1 */
typedef enum epi_emat_robust {
    EPI_EMAT_ROBUST_NONE = 0,     /* every correspondence is an inlier */
    EPI_EMAT_ROBUST_RANSAC = 1,   /* the sample with the most inliers d <= threshold wins */
    EPI_EMAT_ROBUST_MSAC = 2,     /* ... the least sum of min(d^2, threshold^2) */
    EPI_EMAT_ROBUST_LO_RANSAC = 4 /* MSAC, each new best refitted on its inliers and rescored (default) */
} epi_emat_robust;

/** Parameters of epi_emat (keys 500..599). @since 1.1 */
typedef enum epi_emat_param {
    EPI_EMAT_ROBUST = 500,            /* enum epi_emat_robust, default LO_RANSAC */
    EPI_EMAT_ROBUST_THRESHOLD = 501,  /* inlier threshold on the Sampson distance, px; 0 = automatic (default):
                                         3 x the noise level estimated from the data; [0, 1e6] */
    EPI_EMAT_ROBUST_CONFIDENCE = 502, /* probability of drawing one outlier-free sample, default 0.999; [0, 1] */
    EPI_EMAT_ROBUST_MAX_TRIALS = 503, /* samples of 5 at most, default 10000; [1, 1e9] */
    EPI_EMAT_SEED = 504,              /* seed of the handle's generator, reset at every estimate (same seed,
                                         same result on any thread), default 0 */
    EPI_EMAT_MAX_ITER = 505,          /* iteration limit of the refit, default 100 */
    EPI_EMAT_TOL = 506,               /* convergence of the refit: relative decrease of the cost, default 1e-10 */
    EPI_EMAT_DROP_BEHIND = 507,       /* 1 = inliers behind a camera are dropped from the inlier set (default) */
    EPI_EMAT_ROBUST_MIN_TRIALS = 508, /* samples of 5 drawn at least, whatever the confidence, default 1000;
                                         [0, 1e9] */
    EPI_EMAT_ROBUST_THRESHOLD_MIN = 509, /* automatic threshold at least this, px, default 0.1 */
    EPI_EMAT_ROBUST_THRESHOLD_MAX = 510, /* automatic threshold at most this, px, default 20 */
    EPI_EMAT_GOLD_STANDARD = 511         /* 1 = after the Sampson refit, minimise the reprojection error on the
                                            essential manifold, the points eliminated by optimal correction
                                            (default); 0 = the Sampson refit. @since 1.1 */
} epi_emat_param;

/** Results of the last estimate (epi_emat_get_info). @since 1.1 */
typedef enum epi_emat_info {
    EPI_EMAT_INFO_RESIDUAL = 600,         /* sum of squared Sampson distances over the inliers, px^2 */
    EPI_EMAT_INFO_SIGMA = 601,            /* noise estimate sqrt(residual / (inliers - 5)), px */
    EPI_EMAT_INFO_ITERATIONS = 602,       /* iterations of the last refit */
    EPI_EMAT_INFO_N = 603,                /* number of correspondences */
    EPI_EMAT_INFO_INLIERS = 604,          /* inliers of the returned E */
    EPI_EMAT_INFO_TRIALS = 605,           /* samples of 5 drawn (0 when ROBUST is NONE) */
    EPI_EMAT_INFO_ROBUST_THRESHOLD = 606, /* inlier threshold used, px */
    EPI_EMAT_INFO_REFINED = 607,          /* 1 if E is the refit, 0 if the search's hypothesis (EPI_W_UNREFINED) */
    EPI_EMAT_INFO_IN_FRONT = 608,         /* inliers in front of both cameras for the returned pose */
    EPI_EMAT_INFO_REPROJECTION = 609      /* reprojection error sum |x - x^|^2 over the inliers, px^2, of the
                                             Gold Standard (0 without it). @since 1.1 */
} epi_emat_info;

/** Create an estimator with default parameters.
 *  @return the handle, or NULL when out of memory. @since 1.1 */
EPI_API epi_emat *epi_emat_create(void);
/** Free the handle; NULL is a no-op. @since 1.1 */
EPI_API void epi_emat_free(epi_emat *est);
/** Create an estimator whose memory all comes from the caller's allocator:
 *  the handle, its workspace, its inlier mask and every buffer of every call
 *  on it; the arguments are those of epi_fmat_create_with_allocator
 *  (docs/embedded.md).
 *  @return the handle, or NULL (alloc_fn or free_fn NULL, or out of
 *  memory). Free with epi_emat_free, which uses free_fn. @since 1.1 */
EPI_API epi_emat *epi_emat_create_with_allocator(void *(*alloc_fn)(void *user, size_t size),
                                                 void (*free_fn)(void *user, void *ptr), void *user);
/** Pre-size @p est for estimates with up to @p n correspondences, with any
 *  parameters: afterwards no epi_emat_estimate with n or fewer points
 *  allocates. Calls with more points grow it again (kept). Leaves the
 *  parameters alone and drops the result.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL), EPI_E_OVERFLOW,
 *  EPI_E_NO_MEMORY. @since 1.1 */
EPI_API epi_status epi_emat_reserve(epi_emat *est, size_t n);
/** Bytes that an epi_emat handle asks its allocator for, at most, counting
 *  everything it holds at once (handle, workspace, inlier mask), over any
 *  sequence of calls with up to @p n correspondences (any parameters; n = 0:
 *  the handle alone). The allocator's own overhead per block is not
 *  included (at most 3 blocks are live).
 *  @return the bound, or 0 when it overflows size_t. @since 1.1 */
EPI_API size_t epi_emat_memory_bound(size_t n);
/** Set parameter @p p. @return EPI_OK, or EPI_E_INVALID_ARG (NULL handle,
 *  unknown key, NaN, value out of bounds, not an integer or a choice where
 *  one is needed); the old value is kept on failure. @since 1.1 */
EPI_API epi_status epi_emat_set_param(epi_emat *est, epi_emat_param p, double value);
/** Read parameter @p p. @return EPI_OK or EPI_E_INVALID_ARG. @since 1.1 */
EPI_API epi_status epi_emat_get_param(const epi_emat *est, epi_emat_param p, double *value_out);
/** Inclusive bounds of parameter @p p. @return EPI_OK or EPI_E_INVALID_ARG. @since 1.1 */
EPI_API epi_status epi_emat_param_bounds(epi_emat_param p, double *lo_out, double *hi_out);
/** Number of parameters. @since 1.1 */
EPI_API size_t epi_emat_param_count(void);
/** Key of the parameter at @p index (0 .. count - 1, header order).
 *  @return EPI_OK or EPI_E_INVALID_ARG. @since 1.1 */
EPI_API epi_status epi_emat_param_key(size_t index, int *key_out);
/** Name ("robust_threshold", ...), kind (enum epi_param_kind: 0 real, 1 integer, 2 enum,
 *  3 flag), default, bounds and one-line doc of @p p; every output may be
 *  NULL; the strings are static. @return EPI_OK or EPI_E_INVALID_ARG. @since 1.1 */
EPI_API epi_status epi_emat_param_info(epi_emat_param p, const char **name_out, int *kind_out,
                                       double *default_out, double *lo_out, double *hi_out,
                                       const char **doc_out);
/** Choice @p index of the enum parameter @p p: name, value, doc (each may
 *  be NULL). @return EPI_OK or EPI_E_INVALID_ARG (not an enum, index past
 *  the end). @since 1.1 */
EPI_API epi_status epi_emat_param_choice(epi_emat_param p, size_t index, const char **name_out,
                                         double *value_out, const char **doc_out);

/** Estimate E from n pixel correspondences and the two camera matrices.
 *  @param x1, x2  2n doubles each, pixels, interleaved.
 *  @param K1, K2  camera matrices, row-major 3x3 (each pair of a batch may
 *                 have its own).
 *  @param E_out   9 doubles, row-major, unit Frobenius norm, the entry of
 *                 largest magnitude positive; y2^T E y1 = 0.
 *  @return EPI_OK; EPI_W_UNREFINED (the refit could not be trusted: the
 *          best hypothesis of the robust search, with its pose and
 *          inliers), EPI_W_NOT_CONVERGED (E written);
 *          EPI_E_INVALID_ARG (NULL), EPI_E_TOO_FEW_POINTS (n < 5, or fewer
 *          than 5 inliers), EPI_E_OVERFLOW, EPI_E_NONFINITE,
 *          EPI_E_INVALID_CAMERA, EPI_E_ALIASING (E_out overlaps an input),
 *          EPI_E_DEGENERATE (no sample gives an E), EPI_E_NUMERICAL,
 *          EPI_E_NO_MEMORY. Results depend only on the data, the
 *          parameters and EPI_EMAT_SEED. @since 1.1 */
EPI_API epi_status epi_emat_estimate(epi_emat *est, const double *x1, const double *x2, size_t n,
                                     const double K1[9], const double K2[9], double E_out[9]);
/** Pose of the last estimate: R (9, row-major, proper rotation) and t
 *  (3, unit) with X2 = R X1 + t and the most inliers in front of both
 *  cameras; E = [t]x R up to scale and sign.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT. @since 1.1 */
EPI_API epi_status epi_emat_pose(const epi_emat *est, double R_out[9], double t_out[3]);
/** Inlier mask of the last estimate (1 inlier, 0 not; all 1 when ROBUST is
 *  NONE). @return EPI_OK, EPI_E_INVALID_ARG (NULL, n differs), EPI_E_NO_RESULT.
 *  @since 1.1 */
EPI_API epi_status epi_emat_inliers(const epi_emat *est, unsigned char *mask_out, size_t n);
/** Covariance of the pose, 6 x 6 row-major over (w, t): w the rotation
 *  vector of the error, R_true = exp([w]x) R (radians), and t the
 *  3-vector of the unit translation (rank 5: t varies on the sphere);
 *  sigma^2 H^-1 of the refit, sigma = EPI_EMAT_INFO_SIGMA.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT (no result, or the
 *  result is not a refit, or has no redundancy: 5 inliers). @since 1.1 */
EPI_API epi_status epi_emat_covariance(const epi_emat *est, double cov_out[36]);
/** A result of the last estimate. @return EPI_OK, EPI_E_INVALID_ARG,
 *  EPI_E_NO_RESULT. @since 1.1 */
EPI_API epi_status epi_emat_get_info(const epi_emat *est, epi_emat_info key, double *value_out);
/** Message of the last call on the handle ("" after success); borrowed
 *  until the next call; never NULL (for NULL: a static text). @since 1.1 */
EPI_API const char *epi_emat_last_message(const epi_emat *est);
/** KCR lower bound (Kanatani's Cramer-Rao bound for the calibrated model)
 *  on the covariance of the pose (w, t) of epi_emat_covariance, for
 *  isotropic Gaussian pixel noise of standard deviation @p sigma (px):
 *  sigma^2 (sum grad d_i grad d_i^T)^-1 at the true pose and the true
 *  (noise-free) points x1, x2.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, sigma not positive),
 *          EPI_E_TOO_FEW_POINTS (n < 5), EPI_E_OVERFLOW, EPI_E_NONFINITE,
 *          EPI_E_INVALID_CAMERA, EPI_E_ALIASING, EPI_E_DEGENERATE (the
 *          points do not determine the pose). @since 1.1 */
EPI_API epi_status epi_emat_kcr_bound(const double *x1, const double *x2, size_t n, const double K1[9],
                                      const double K2[9], const double R[9], const double t[3], double sigma,
                                      double cov_out[36]);

/* ======================================================================
 * Two-view reconstruction: epi_recon   (see docs/reconstruction.md)
 *
 * From n >= 8 correspondences to the focal lengths, the relative pose and
 * the 3-D points (Kanatani, Sugaya & Kanazawa, "Latest Algorithms for 3-D
 * Reconstruction from Two Views", sections 4.2-4.6). The handle runs the
 * whole pipeline: F (epi_fmat, default Gold Standard), focal lengths, motion,
 * optimal triangulation, 3-D points, cheirality, scale. Each step is also a
 * plain function below, usable alone.
 *
 * Conventions: pixels x right, y down; camera frame x right, y down,
 * z forward; the pose maps camera-1 to camera-2 coordinates X2 = R X1 + t,
 * R row-major; x2^T F x1 = 0. Cameras are ideal pinholes: square pixels, no
 * skew, known principal point (required), focal lengths f1, f2 in px; or,
 * calibrated, full camera matrices K1, K2 (epi_recon_set_cameras).
 *
 * Every failure mode of section 4.6 has its own status (-40 .. -59) and a
 * message telling the user what to do; docs/reconstruction.md has the table.
 * ====================================================================== */

typedef struct epi_recon epi_recon;

/** How focal lengths are obtained (values of EPI_RECON_FOCAL_METHOD). */
enum epi_focal_method {
    EPI_FOCAL_AUTO = 0,      /* FREE against f1 = f2 (EQUALISED and FIXED refined by maximum likelihood) by
                                EPI_RECON_FOCAL_CRITERION on the reprojection error; default */
    EPI_FOCAL_FREE = 1,      /* modified Bougnoux formula, eqs. (4.29)-(4.30): f1 != f2 allowed */
    EPI_FOCAL_EQUALISED = 2, /* FREE, then f1 = f2 minimising the increase of K, eqs. (4.31)-(4.33) */
    EPI_FOCAL_FIXED = 3,     /* fixed focal length method f1 = f2, eqs. (4.34)-(4.39) */
    EPI_FOCAL_KNOWN = 4      /* the user gives f1, f2 (EPI_RECON_F1, EPI_RECON_F2): the calibrated case */
};

/** Model-selection criterion of EPI_FOCAL_AUTO (values of
 *  EPI_RECON_FOCAL_CRITERION, @since 1.1): Kanatani's geometric MDL or
 *  geometric AIC of the reprojection error, free (7 parameters) against
 *  f1 = f2 (6 parameters); docs/reconstruction.md. */
enum epi_focal_criterion {
    EPI_GEOMETRIC_MDL = 0, /* geometric MDL: f1 = f2 unless E_eq - E_free > 2 sigma^2 log(L / sigma) (default) */
    EPI_GEOMETRIC_AIC = 1  /* geometric AIC: f1 = f2 unless E_eq - E_free > 2 sigma^2 */
};

/** Scale of the output (values of EPI_RECON_SCALE), section 4.5.3. */
enum epi_recon_scale {
    EPI_SCALE_UNIT = 0,     /* |t| = 1 (default) */
    EPI_SCALE_BASELINE = 1, /* |t| = EPI_RECON_BASELINE */
    EPI_SCALE_DISTANCE = 2  /* |X_i - X_j| = EPI_RECON_DISTANCE for points i = EPI_RECON_POINT_I, j = EPI_RECON_POINT_J */
};

/** Parameters. Each is a double; epi_recon_param_bounds gives its range.
 *  Integer-valued parameters must hold an integer. Parameters are sticky. */
typedef enum epi_recon_param {
    EPI_RECON_FOCAL_METHOD = 300,   /* enum epi_focal_method, default AUTO */
    EPI_RECON_F1 = 301,             /* known focal length of camera 1, px (EPI_FOCAL_KNOWN); 0 = unset (default) */
    EPI_RECON_F2 = 302,             /* known focal length of camera 2, px; 0 = unset (default) */
    EPI_RECON_FMAT_METHOD = 303,    /* enum epi_fmat_method for the F step, default GOLD_STANDARD */
    EPI_RECON_MAX_ITER = 304,       /* iteration limit (F step and triangulation), default 100 */
    EPI_RECON_TOL = 305,            /* convergence tolerance of the F step, default 1e-10 */
    EPI_RECON_SCALE = 306,          /* enum epi_recon_scale, default UNIT */
    EPI_RECON_BASELINE = 307,       /* |t| for EPI_SCALE_BASELINE, default 1 */
    EPI_RECON_POINT_I = 308,        /* index i for EPI_SCALE_DISTANCE (0-based, < n), default 0 */
    EPI_RECON_POINT_J = 309,        /* index j for EPI_SCALE_DISTANCE (0-based, < n, != i), default 1 */
    EPI_RECON_DISTANCE = 310,       /* |X_i - X_j| for EPI_SCALE_DISTANCE, default 1 */
    EPI_RECON_FOCAL_SD_WARN = 311,  /* relative focal sd above which EPI_W_FOCAL_UNCERTAIN, default 0.1 */
    EPI_RECON_HOMOGRAPHY_TEST = 312, /* 1 = diagnose planar scenes and pure rotation by fitting a
                                        homography and a rotation homography (default), 0 = off;
                                        the criteria are in docs/reconstruction.md */
    EPI_RECON_DEGENERACY_Z = 313,   /* a configuration quantity within Z standard deviations of its
                                       degenerate value counts as degenerate (fixating, symmetric,
                                       pure translation, advancing camera), default 3 */
    EPI_RECON_DEGENERACY_TOL = 314, /* ... or within this absolute tolerance (unit-norm F in the
                                       principal-point frame), default 1e-9 */
    EPI_RECON_REFINE_POSE = 315,    /* 1 = with fixed focal lengths (all methods but FREE), refine the
                                       closed-form pose of (4.40)-(4.42) to the minimum of the
                                       reprojection error (4.52) (default); 0 = the chapter's pose */
    EPI_RECON_HOMOGRAPHY_ANSWER = 316, /* 1 = when the planar or rotation test fires, reconstruct through the
                                         homography (EPI_W_PLANAR_SCENE, EPI_W_PURE_ROTATION; docs/homography.md)
                                         (default, @since 1.1); 0 = fail with EPI_E_PLANAR_SCENE or
                                         EPI_E_PURE_ROTATION */
    /* robust reconstruction (@since 1.1, docs/reconstruction.md "Robust reconstruction"): the search
       runs first on all n correspondences, the pipeline then on its inliers (epi_recon_inliers) */
    EPI_RECON_ROBUST = 320,            /* enum epi_recon_robust, default NONE (every correspondence is used) */
    EPI_RECON_ROBUST_THRESHOLD = 321,  /* inlier threshold on the Sampson distance, px, default 0: that of
                                          the search (automatic for epi_emat's with known cameras and for
                                          the shared-focal search, else epi_fmat's) */
    EPI_RECON_ROBUST_CONFIDENCE = 322, /* probability of drawing one outlier-free sample, default 0.999 */
    EPI_RECON_ROBUST_MAX_TRIALS = 323, /* samples at most, default 10000 */
    EPI_RECON_SEED = 324,              /* seed of the searches, default 0 (same seed, same result) */
    EPI_RECON_MODEL_SELECTION = 325,   /* with ROBUST on: 1 = also search a homography and answer through it
                                          when GRIC prefers it and fewer than 5% (and 20) of the epipolar
                                          inliers lie off it (default); 2 = whenever GRIC prefers it; 0 = E
                                          or F only */
    /* focal lengths by maximum likelihood (@since 1.1; docs/reconstruction.md) */
    EPI_RECON_FOCAL_CRITERION = 340,  /* enum epi_focal_criterion of EPI_FOCAL_AUTO, default MDL */
    EPI_RECON_FOCAL_ML = 341,         /* 1 = refine (f, R, t) jointly by the reprojection error for the f1 = f2
                                         model (AUTO, EQUALISED, FIXED) and with priors (default); 0 = the
                                         closed-form focal lengths */
    EPI_RECON_FOCAL_AMBIGUITY_Z = 342, /* f1 = f2 chosen while a free focal length differs from it by more
                                          than Z combined sd: EPI_W_FOCAL_AMBIGUOUS, sd widened; default 2 */
    EPI_RECON_FOCAL_PRIOR_F1 = 343,   /* Gaussian prior on f1: mean, px (0 = no prior, default) */
    EPI_RECON_FOCAL_PRIOR_SD1 = 344,  /* its sd, px; 0 with PRIOR_F1 > 0: f1 known exactly (one-known model) */
    EPI_RECON_FOCAL_PRIOR_F2 = 345,   /* the same for f2 */
    EPI_RECON_FOCAL_PRIOR_SD2 = 346,
    EPI_RECON_ROBUST_FOCAL = 347      /* with ROBUST on and the focal lengths unknown, the model of the search:
                                         enum epi_recon_robust_focal, default AUTO (@since 1.1) */
    /* 360..399 reserved; 1000..1999 for experiments */
} epi_recon_param;

/** Results of the last successful epi_recon_run (epi_recon_get_info). */
typedef enum epi_recon_info {
    EPI_RECON_INFO_F1 = 400,                  /* focal length of camera 1, px */
    EPI_RECON_INFO_F2 = 401,                  /* focal length of camera 2, px */
    EPI_RECON_INFO_F1_SD = 402,               /* its standard deviation, px (first order from the covariance
                                                 of F; 0 for EPI_FOCAL_KNOWN; HUGE_VAL where the formula is
                                                 not differentiable or F has no covariance) */
    EPI_RECON_INFO_F2_SD = 403,               /* the same for f2 */
    EPI_RECON_INFO_FOCAL_METHOD_USED = 404,   /* enum epi_focal_method actually used (AUTO: the winner) */
    EPI_RECON_INFO_REPROJECTION_ERROR = 405,  /* total reprojection error E of eq. (4.52), px^2 */
    EPI_RECON_INFO_N = 406,                   /* number of correspondences */
    EPI_RECON_INFO_N_IN_FRONT = 407,          /* points in front of both cameras */
    EPI_RECON_INFO_SCALE = 408,               /* |t| of the output */
    EPI_RECON_INFO_FMAT_STATUS = 409,         /* status of the F step */
    EPI_RECON_INFO_SIGMA = 410,               /* noise estimate of the F step, px */
    EPI_RECON_INFO_WARNINGS = 411,            /* bit (w - 1) set for every warning w raised */
    EPI_RECON_INFO_HOMOGRAPHY_RESIDUAL = 412, /* residual of the fitted homography, px^2 (0 if not fitted;
                                                 far above F's, the fit stops early: then an upper bound) */
    EPI_RECON_INFO_FMAT_RESIDUAL = 413,       /* Sampson residual J of the F step, px^2 */
    EPI_RECON_INFO_MODEL = 414,               /* enum epi_recon_model: the model the answer came from (@since 1.1) */
    EPI_RECON_INFO_PLANE_NX = 415,            /* MODEL_HOMOGRAPHY: unit normal of the plane n . X1 = d in
                                                 camera 1, pointing away from it; 0 otherwise (@since 1.1) */
    EPI_RECON_INFO_PLANE_NY = 416,
    EPI_RECON_INFO_PLANE_NZ = 417,
    /* robust reconstruction (@since 1.1) */
    EPI_RECON_INFO_INLIERS = 420,          /* correspondences the pipeline ran on (n when ROBUST is NONE) */
    EPI_RECON_INFO_TRIALS = 421,           /* samples drawn by the epipolar search (0 when NONE) */
    EPI_RECON_INFO_ROBUST_THRESHOLD = 422, /* inlier threshold used, px (0 when NONE) */
    EPI_RECON_INFO_GRIC_EPIPOLAR = 423,    /* GRIC of the robust E or F over all n (0 without model selection) */
    EPI_RECON_INFO_GRIC_HOMOGRAPHY = 424,  /* GRIC of the robust H over all n (0 without model selection) */
    EPI_RECON_INFO_MODEL_SELECTED = 425,   /* enum epi_recon_model the selection chose (-1 without it) */
    EPI_RECON_INFO_H_INLIERS = 426,        /* inliers of the robust H (0 without model selection) */
    EPI_RECON_INFO_EPIPOLAR_INLIERS = 427, /* inliers of the robust E or F (n when ROBUST is NONE) */
    /* the focal-length model selection and maximum likelihood (@since 1.1) */
    EPI_RECON_INFO_FOCAL_CRITERION_FREE = 440,  /* criterion value of the free model, px^2 (AUTO, and
                                                   EQUALISED or FIXED without priors; 0 otherwise) */
    EPI_RECON_INFO_FOCAL_CRITERION_EQUAL = 441, /* ... of the f1 = f2 model, px^2; the smaller wins */
    EPI_RECON_INFO_FOCAL_LR = 442,              /* (E_equal - E_free) / sigma^2: likelihood-ratio statistic,
                                                   ~ chi^2(1) when f1 = f2 */
    EPI_RECON_INFO_FOCAL_F1_FREE = 443,         /* f1 of the free model, px (as 440; 0 if it failed) */
    EPI_RECON_INFO_FOCAL_F2_FREE = 444,         /* f2 of the free model, px */
    EPI_RECON_INFO_FOCAL_F_EQUAL = 445,         /* f of the f1 = f2 model, px (0 if it failed) */
    EPI_RECON_INFO_FOCAL_F1_SD_NOISE = 446,     /* sd of f1 from the noise alone, px (F1_SD may be widened) */
    EPI_RECON_INFO_FOCAL_F2_SD_NOISE = 447,     /* the same for f2 */
    EPI_RECON_INFO_FOCAL_COV12 = 448,           /* covariance of f1 and f2, px^2 (f1 = f2: F1_SD^2) */
    EPI_RECON_INFO_FOCAL_ML = 449               /* 1 if the focal lengths are the joint ML (MAP) estimate */
} epi_recon_info;

/** Values of EPI_RECON_ROBUST (@since 1.1): the searches of epi_emat
 *  (known cameras) or epi_fmat (otherwise), and of epi_hmat. */
enum epi_recon_robust {
    EPI_RECON_ROBUST_NONE = 0,     /* every correspondence is used (default) */
    EPI_RECON_ROBUST_RANSAC = 1,   /* the sample with the most inliers wins */
    EPI_RECON_ROBUST_MSAC = 2,     /* ... the least sum of min(d^2, threshold^2) */
    EPI_RECON_ROBUST_LO_RANSAC = 3 /* MSAC with each new best refitted on its inliers */
};

/** Values of EPI_RECON_ROBUST_FOCAL (@since 1.1): the model of the robust
 *  search when the focal lengths are unknown. */
enum epi_recon_robust_focal {
    EPI_RECON_ROBUST_FOCAL_AUTO = 0,        /* SHARED when focal_method is EQUALISED or FIXED (f1 = f2
                                               assumed), else FUNDAMENTAL (default) */
    EPI_RECON_ROBUST_FOCAL_FUNDAMENTAL = 1, /* the 7-point F search (7 DOF) */
    EPI_RECON_ROBUST_FOCAL_SHARED = 2       /* the 6-DOF shared-focal search of (f, R, t); its threshold
                                               with ROBUST_THRESHOLD 0: 3 x the noise level, automatic */
};

/** Values of EPI_RECON_INFO_MODEL (@since 1.1). */
enum epi_recon_model {
    EPI_RECON_MODEL_FUNDAMENTAL = 0, /* F, focal lengths estimated */
    EPI_RECON_MODEL_ESSENTIAL = 1,   /* F with known focal lengths, i.e. E */
    EPI_RECON_MODEL_HOMOGRAPHY = 2,  /* a planar scene: H and its decomposition (known focal lengths) */
    EPI_RECON_MODEL_ROTATION = 3     /* a pure rotation: R (and f1 = f2 when unknown) from the rotation
                                        homography; t = 0, F = 0 (no epipolar geometry), the
                                        points are the unit rays of image 1 */
};

/** Create a reconstruction handle with default parameters and no principal
 *  points. @return the handle, or NULL only when out of memory. */
EPI_API epi_recon *epi_recon_create(void);

/** Free a handle. NULL is a no-op. */
EPI_API void epi_recon_free(epi_recon *rec);

/** Create a reconstruction handle whose memory, including that of its F
 *  step, all comes from the caller's allocator; the arguments are those of
 *  epi_fmat_create_with_allocator (docs/embedded.md).
 *  @return the handle, or NULL (alloc_fn or free_fn NULL, or out of
 *  memory). @since 1.1 */
EPI_API epi_recon *epi_recon_create_with_allocator(void *(*alloc_fn)(void *user, size_t size),
                                                   void (*free_fn)(void *user, void *ptr), void *user);

/** Pre-size @p rec (results, workspace, F step) for runs with up to @p n
 *  correspondences: afterwards no epi_recon_run with n or fewer points
 *  allocates, unless EPI_RECON_ROBUST is on (each robust run then takes
 *  its search buffers and the E and H search handles from the handle's
 *  allocator and returns them before it ends). Drops the result; keeps
 *  parameters and principal points.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL), EPI_E_OVERFLOW,
 *  EPI_E_NO_MEMORY. @since 1.1 */
EPI_API epi_status epi_recon_reserve(epi_recon *rec, size_t n);

/** Bytes that an epi_recon handle asks its allocator for, at most, at once,
 *  over any sequence of runs with up to @p n correspondences, robust or not
 *  (as epi_fmat_memory_bound; at most 10 blocks are live).
 *  @return the bound, or 0 when it overflows size_t. @since 1.1 */
EPI_API size_t epi_recon_memory_bound(size_t n);

/** Set parameter @p p to @p value.
 *  @return EPI_OK, or EPI_E_INVALID_ARG (NULL handle, unknown key, NaN, value
 *  outside epi_recon_param_bounds, non-integer for an integer parameter);
 *  on failure the old value is kept. */
EPI_API epi_status epi_recon_set_param(epi_recon *rec, epi_recon_param p, double value);

/** Read parameter @p p. @return EPI_OK or EPI_E_INVALID_ARG. */
EPI_API epi_status epi_recon_get_param(const epi_recon *rec, epi_recon_param p, double *value_out);

/** Inclusive bounds of parameter @p p. @return EPI_OK or EPI_E_INVALID_ARG. */
EPI_API epi_status epi_recon_param_bounds(epi_recon_param p, double *lo_out, double *hi_out);

/** Number of parameters of epi_recon (@since 1.1). */
EPI_API size_t epi_recon_param_count(void);

/** The @p index-th parameter key of epi_recon in header order, 0 <= index <
 *  epi_recon_param_count() (@since 1.1).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, index past the end). */
EPI_API epi_status epi_recon_param_key(size_t index, int *key_out);

/** What the library knows of parameter @p p (@since 1.1): its name
 *  (static, lower_snake_case), kind (enum epi_param_kind), default,
 *  inclusive bounds and a one-line doc (static). Every output may be NULL.
 *  @return EPI_OK, EPI_E_INVALID_ARG (unknown key). */
EPI_API epi_status epi_recon_param_info(epi_recon_param p, const char **name_out, int *kind_out, double *default_out,
                                      double *lo_out, double *hi_out, const char **doc_out);

/** The @p index-th named value of the EPI_PARAM_ENUM parameter @p p
 *  (@since 1.1): its name (static), value and doc (static). Every output
 *  may be NULL.
 *  @return EPI_OK, EPI_E_INVALID_ARG (unknown key, not an ENUM, index past
 *  the last choice). */
EPI_API epi_status epi_recon_param_choice(epi_recon_param p, size_t index, const char **name_out, double *value_out,
                                        const char **doc_out);

/** Set the principal points (px) of image 1 and image 2. Both NULL unsets
 *  them (the state after create), which makes epi_recon_run fail with
 *  EPI_E_NO_PRINCIPAL_POINT.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL handle, only one NULL),
 *  EPI_E_NONFINITE; on failure the old values are kept. */
EPI_API epi_status epi_recon_set_principal_points(epi_recon *rec, const double pp1[2], const double pp2[2]);

/** Convenience: both principal points at the centre of a @p width x @p height
 *  px image, ((width - 1) / 2, (height - 1) / 2) (pixel centres at integer
 *  coordinates, (0, 0) the top-left pixel).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, size not positive or not finite). */
EPI_API epi_status epi_recon_set_image_size(epi_recon *rec, double width, double height);

/** Read the principal points. @return EPI_OK, EPI_E_INVALID_ARG,
 *  EPI_E_NO_PRINCIPAL_POINT (unset; outputs untouched). */
EPI_API epi_status epi_recon_get_principal_points(const epi_recon *rec, double pp1_out[2], double pp2_out[2]);

/** Output the 3-D points in a world frame, eq. (4.60): X_world = Rc X1 + tc,
 *  with X1 in camera-1 coordinates (Rc row-major, a rotation; tc in the
 *  output's scale). Both NULL restores camera-1 coordinates (the default).
 *  R and t of epi_recon_pose stay the relative pose.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL handle, only one NULL, Rc not a
 *  rotation within 1e-6), EPI_E_NONFINITE. */
EPI_API epi_status epi_recon_set_world_frame(epi_recon *rec, const double Rc[9], const double tc[3]);

/** Set the camera matrices of image 1 and image 2: the calibrated case
 *  with real cameras (non-square pixels, skew). Each K is row-major 3x3
 *  (OpenCV's cameraMatrix), [fx s cx; 0 fy cy; 0 0 1], fx, fy > 0 px.
 *  While cameras are set, epi_recon_run is calibrated: the focal method is
 *  EPI_FOCAL_KNOWN whatever EPI_RECON_FOCAL_METHOD says, and
 *  EPI_RECON_F1, EPI_RECON_F2 and the principal points are ignored (they
 *  are kept, and apply again once the cameras are unset); the principal
 *  points need not be set. F = K2^-T [t]x R K1^-1; the pose is refined to
 *  the minimum of the reprojection error in the user's pixels, and
 *  reprojection errors and corrected points stay in those pixels;
 *  EPI_RECON_INFO_F1, _F2 report fx of K1, K2. The diagnosis of a pure
 *  rotation models each camera as square-pixel with f = sqrt(fx fy).
 *  Both NULL unsets the cameras (the state after create).
 *  @since 1.1
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL handle, only one NULL),
 *  EPI_E_INVALID_CAMERA (not finite, last row not (0, 0, 1), K[3] != 0,
 *  fx or fy not positive, inverse not finite); on failure the old
 *  cameras are kept. */
EPI_API epi_status epi_recon_set_cameras(epi_recon *rec, const double K1[9], const double K2[9]);

/** Run the pipeline on @p n correspondences (pixels, interleaved x, y; the
 *  library keeps no pointer). Results are read with the getters below.
 *  @return EPI_OK; warnings (results written): EPI_W_NOT_CONVERGED,
 *          EPI_W_HOMOGRAPHY (only with EPI_RECON_HOMOGRAPHY_TEST off),
 *          EPI_W_FOCAL_UNCERTAIN, EPI_W_POINTS_BEHIND, EPI_W_PLANAR_SCENE and
 *          EPI_W_PURE_ROTATION (answered through the homography, see
 *          EPI_RECON_HOMOGRAPHY_ANSWER), EPI_W_FOCAL_AMBIGUOUS (@since 1.1:
 *          f1 = f2 chosen by AUTO while the free focal lengths disagree;
 *          the sd are widened), EPI_W_FOCAL_MODEL_REJECTED (@since 1.1:
 *          f1 = f2 imposed by EQUALISED or FIXED while the free focal
 *          lengths fit better; the sd are widened) (the most serious is returned,
 *          EPI_RECON_INFO_WARNINGS has them all);
 *          failures (the handle then holds no result): EPI_E_INVALID_ARG
 *          (NULL; EPI_FOCAL_KNOWN without F1, F2; POINT_I/J out of range),
 *          EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW, EPI_E_NONFINITE,
 *          EPI_E_NO_MEMORY, EPI_E_NUMERICAL, EPI_E_DEGENERATE,
 *          EPI_E_NO_PRINCIPAL_POINT, and the failure modes EPI_E_FOCAL_IMAGINARY,
 *          EPI_E_FIXATING, EPI_E_SYMMETRIC, EPI_E_PURE_ROTATION,
 *          EPI_E_PLANAR_SCENE, EPI_E_PURE_TRANSLATION, EPI_E_ADVANCING_CAMERA. */
EPI_API epi_status epi_recon_run(epi_recon *rec, const double *x1, const double *x2, size_t n);

/** Read a result of the last successful run.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, unknown key), EPI_E_NO_RESULT. */
EPI_API epi_status epi_recon_get_info(const epi_recon *rec, epi_recon_info key, double *value_out);

/** The F of the F step (9 doubles, row-major, x2^T F x1 = 0, unit norm).
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT. */
EPI_API epi_status epi_recon_fundamental(const epi_recon *rec, double F_out[9]);

/** The relative pose: X2 = R X1 + t, R_out 9 doubles row-major, t_out 3
 *  doubles with |t| = EPI_RECON_INFO_SCALE.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT. */
EPI_API epi_status epi_recon_pose(const epi_recon *rec, double R_out[9], double t_out[3]);

/** The 3-D points: @p X_out holds 3n doubles (X, Y, Z per point) in camera-1
 *  (or world) coordinates; @p n must be the n of the last run.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, n differs), EPI_E_NO_RESULT. */
EPI_API epi_status epi_recon_points(const epi_recon *rec, double *X_out, size_t n);

/** The optimally corrected image points (2n doubles each, px), whose lines
 *  of sight meet exactly. @return as epi_recon_points. */
EPI_API epi_status epi_recon_corrected_points(const epi_recon *rec, double *x1_out, double *x2_out, size_t n);

/** The reprojection error of each point, eq. (4.51) in px^2 (n doubles).
 *  @return as epi_recon_points. */
EPI_API epi_status epi_recon_errors(const epi_recon *rec, double *err_out, size_t n);

/** 1 if the point lies in front of both cameras, else 0 (n bytes).
 *  @return as epi_recon_points. */
EPI_API epi_status epi_recon_in_front(const epi_recon *rec, unsigned char *in_front_out, size_t n);

/** Inlier mask of the last run (n bytes, 1 = the pipeline used the
 *  correspondence, 0 = an outlier of the robust search; all 1 when
 *  EPI_RECON_ROBUST is NONE). The other arrays keep length n: an outlier's
 *  3-D point, corrected points and error are NaN and its in-front flag 0.
 *  When the homography wins (EPI_RECON_INFO_MODEL_SELECTED) the inliers
 *  are those of H. @return as epi_recon_points. @since 1.1 */
EPI_API epi_status epi_recon_inliers(const epi_recon *rec, unsigned char *mask_out, size_t n);

/** Message of the last call on @p rec: why it failed or warned, "" if it
 *  succeeded plainly. Borrowed until the next call on @p rec; never NULL. */
EPI_API const char *epi_recon_last_message(const epi_recon *rec);

/* ----------------------------------------------------------------------
 * Reconstruction building blocks (no handle; they report by status only).
 * F is always x2^T F x1 = 0 in pixels (any scale); pp1, pp2 are the
 * principal points (px); cov_F is the 81-double covariance of the unit-norm
 * F (epi_fmat_covariance), or NULL. Degeneracy tests use the defaults of
 * EPI_RECON_DEGENERACY_Z and EPI_RECON_DEGENERACY_TOL (the z test only when
 * cov_F is given).
 * ---------------------------------------------------------------------- */

/** Focal lengths f_out[0] = f1, f_out[1] = f2 (px) by the free method, the
 *  modified Bougnoux formula, eqs. (4.29)-(4.30). @p sd_out (2 doubles, may
 *  be NULL) receives their standard deviations when cov_F is given (first
 *  order; not written otherwise).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, F = 0), EPI_E_NONFINITE,
 *  EPI_E_ALIASING, EPI_E_NUMERICAL, EPI_E_FOCAL_IMAGINARY, EPI_E_FIXATING,
 *  EPI_E_SYMMETRIC, EPI_E_PURE_TRANSLATION, EPI_E_ADVANCING_CAMERA. */
EPI_API epi_status epi_focal_free(const double F[9], const double pp1[2], const double pp2[2], const double *cov_F,
                                  double f_out[2], double sd_out[2]);

/** One focal length f1 = f2 (px): the free solution corrected to xi = eta
 *  with the least increase of K, eqs. (4.31)-(4.33). @p sd_out may be NULL.
 *  @return as epi_focal_free. */
EPI_API epi_status epi_focal_equalised(const double F[9], const double pp1[2], const double pp2[2],
                                       const double *cov_F, double *f_out, double *sd_out);

/** One focal length f1 = f2 (px) by the fixed focal length method: the
 *  cubic (4.36) with the root choice (4.38), or (4.37) in a fixating
 *  configuration. @p sd_out may be NULL.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, F = 0), EPI_E_NONFINITE,
 *  EPI_E_ALIASING, EPI_E_NUMERICAL, EPI_E_FOCAL_IMAGINARY, EPI_E_SYMMETRIC,
 *  EPI_E_PURE_TRANSLATION. */
EPI_API epi_status epi_focal_fixed(const double F[9], const double pp1[2], const double pp2[2], const double *cov_F,
                                   double *f_out, double *sd_out);

/** Relative pose from F and the focal lengths f = {f1, f2} (px), eqs.
 *  (4.40)-(4.42); the sign of t is fixed by (4.40) and then by the
 *  cheirality vote (4.59) over the @p n >= 1 given correspondences.
 *  R_out 9 doubles (a rotation), t_out 3 doubles, |t| = 1, X2 = R X1 + t.
 *  This is the chapter's closed form (the handle refines it, see
 *  EPI_RECON_REFINE_POSE).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, n = 0, F = 0, f not positive),
 *  EPI_E_NONFINITE, EPI_E_OVERFLOW, EPI_E_NUMERICAL, EPI_E_ALIASING,
 *  EPI_E_DEGENERATE (E of rank < 2). */
EPI_API epi_status epi_motion_from_fmat(const double F[9], const double f[2], const double pp1[2],
                                        const double pp2[2], const double *x1, const double *x2, size_t n,
                                        double R_out[9], double t_out[3]);

/** Optimal triangulation for a given F, eqs. (4.43)-(4.52): each
 *  correspondence is moved by the least amount (px) that makes it satisfy
 *  x2^T F x1 = 0 exactly. Any output may be NULL: x1_out, x2_out (2n each)
 *  the corrected points, err_out (n) each E_alpha of eq. (4.51) in px^2,
 *  *E_out the total (4.52). n >= 1. (For an essential matrix E and
 *  intrinsics, pass F = K2^-T E K1^-1, see epi_fundamental_from_pose.)
 *  @return EPI_OK, EPI_W_NOT_CONVERGED, EPI_E_INVALID_ARG (NULL input,
 *  n = 0, F = 0), EPI_E_NONFINITE, EPI_E_OVERFLOW, EPI_E_ALIASING,
 *  EPI_E_NUMERICAL. */
EPI_API epi_status epi_triangulate_optimal(const double F[9], const double *x1, const double *x2, size_t n,
                                           double *x1_out, double *x2_out, double *err_out, double *E_out);

/** 3-D points (camera-1 coordinates, 3n doubles) from the pose (X2 = R X1 +
 *  t), the focal lengths f = {f1, f2} and the principal points, by least
 *  squares on eq. (4.58); pass optimally corrected points for the optimal
 *  result. @p in_front_out (n bytes, may be NULL): 1 if the point is in
 *  front of both cameras (cheirality, 4.59).
 *  @return EPI_OK, EPI_W_POINTS_BEHIND (some point behind a camera or on the
 *  baseline), EPI_E_INVALID_ARG (NULL, n = 0, R not a rotation within 1e-6,
 *  f not positive), EPI_E_NONFINITE, EPI_E_OVERFLOW, EPI_E_ALIASING,
 *  EPI_E_NUMERICAL. */
EPI_API epi_status epi_triangulate_points(const double R[9], const double t[3], const double f[2],
                                          const double pp1[2], const double pp2[2], const double *x1,
                                          const double *x2, size_t n, double *X_out, unsigned char *in_front_out);

/** F = K2^-T [t]x R K1^-1 (unit norm, sign fixed as everywhere) for the pose
 *  X2 = R X1 + t (R used as given) and K_i = [f_i 0 pp_i.x; 0 f_i pp_i.y;
 *  0 0 1]. With an essential matrix E = [t]x R this is F = K2^-T E K1^-1.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, f not positive, t = 0),
 *  EPI_E_NONFINITE, EPI_E_ALIASING, EPI_E_NUMERICAL. */
EPI_API epi_status epi_fundamental_from_pose(const double R[9], const double t[3], const double f[2],
                                             const double pp1[2], const double pp2[2], double F_out[9]);

/* ======================================================================
 * Homography: epi_hmat (@since 1.1)
 *
 * H maps image 1 to image 2 in pixels, x2 ~ H x1 (homogeneous (x, y, 1)),
 * row-major 9 doubles, unit Frobenius norm, the entry of largest magnitude
 * positive (as for F). Kanatani, Sugaya & Kanazawa's constraint x2 x (H x1)
 * = 0 has two independent rows per point; docs/homography.md gives the
 * methods, the parametrisation of the covariance and the KCR bound.
 * A handle holds sticky parameters (epi_hmat_set_param) and the results of
 * its last epi_hmat_estimate. Statuses follow the rules above; n >= 4.
 * ====================================================================== */

typedef struct epi_hmat epi_hmat;

/** Methods (values of EPI_HMAT_METHOD) @since 1.1. */
enum epi_hmat_method {
    EPI_HMAT_METHOD_DLT = 0,          /* normalised DLT: algebraic least squares (centroids, RMS scale) */
    EPI_HMAT_METHOD_OPTIMAL = 1,      /* FNS on the Sampson error: ML to first order (default) */
    EPI_HMAT_METHOD_GOLD_STANDARD = 2 /* minimum reprojection error: FNS on corrected points, iterated */
};

/** Robust estimation (values of EPI_HMAT_ROBUST) @since 1.1: 4-point samples,
 *  then the configured method on the inliers (docs/homography.md). */
enum epi_hmat_robust {
    EPI_HMAT_ROBUST_NONE = 0,     /* every correspondence is an inlier (default) */
    EPI_HMAT_ROBUST_RANSAC = 1,   /* the sample with the most inliers d <= threshold wins */
    EPI_HMAT_ROBUST_MSAC = 2,     /* ... the least sum of min(d^2, threshold^2) */
    EPI_HMAT_ROBUST_LO_RANSAC = 4 /* MSAC, each new best sample refined on its inliers */
};

/** Parameters (src/hmat/hmat_params.def has names, defaults and bounds) @since 1.1. */
typedef enum epi_hmat_param {
    EPI_HMAT_METHOD = 700,            /* enum epi_hmat_method, default OPTIMAL */
    EPI_HMAT_MAX_ITER = 701,          /* iteration limit of every loop, default 100 */
    EPI_HMAT_TOL = 702,               /* convergence: update of unit-norm H below this, default 1e-10 */
    EPI_HMAT_F0 = 703,                /* internal scale f0, px; 0 = RMS distance from the centroids */
    EPI_HMAT_ROBUST = 720,            /* enum epi_hmat_robust, default NONE */
    EPI_HMAT_ROBUST_THRESHOLD = 721,  /* inlier threshold on the Sampson distance, px, default 3.5 */
    EPI_HMAT_ROBUST_CONFIDENCE = 722, /* probability of one outlier-free sample, default 0.999 */
    EPI_HMAT_ROBUST_MAX_TRIALS = 723, /* samples of 4 at most, default 100000 */
    EPI_HMAT_ROBUST_ADAPTIVE = 724,   /* 1 = stop once the confidence is reached (default) */
    EPI_HMAT_SEED = 725               /* seed of the sampling, reset at every estimate, default 0 */
} epi_hmat_param;

/** Results of the last successful epi_hmat_estimate @since 1.1. */
typedef enum epi_hmat_info {
    EPI_HMAT_INFO_RESIDUAL = 800,           /* Sampson error sum J of the returned H, px^2 */
    EPI_HMAT_INFO_REPROJECTION_ERROR = 801, /* minimum reprojection error, px^2 (GOLD_STANDARD only) */
    EPI_HMAT_INFO_SIGMA = 802,              /* noise estimate sqrt(J / (2N - 8)), px (0 when N = 4) */
    EPI_HMAT_INFO_ITERATIONS = 803,         /* iterations of the main loop */
    EPI_HMAT_INFO_CONVERGED = 804,          /* 1 or 0 */
    EPI_HMAT_INFO_METHOD_USED = 805,        /* enum epi_hmat_method */
    EPI_HMAT_INFO_N = 806,                  /* number of correspondences */
    EPI_HMAT_INFO_F0 = 807,                 /* f0 used, px */
    EPI_HMAT_INFO_INLIERS = 811,            /* inliers of H (n when ROBUST is NONE) */
    EPI_HMAT_INFO_TRIALS = 812,             /* samples of 4 drawn (0 when NONE) */
    EPI_HMAT_INFO_ROBUST_SCORE = 813,       /* RANSAC inlier count, MSAC / LO-RANSAC sum of min(d^2, t^2) */
    EPI_HMAT_INFO_ROBUST_THRESHOLD = 814    /* inlier threshold used, px (EPI_E_NO_RESULT when NONE) */
} epi_hmat_info;

/** A new estimator with default parameters @since 1.1.
 *  @return the handle, or NULL only when out of memory. */
EPI_API epi_hmat *epi_hmat_create(void);
/** Free @p est (NULL allowed) @since 1.1. */
EPI_API void epi_hmat_free(epi_hmat *est);
/** Create an estimator whose memory all comes from the caller's allocator:
 *  the handle, its workspace, its inlier mask and every buffer of every call
 *  on it; the arguments are those of epi_fmat_create_with_allocator
 *  (docs/embedded.md).
 *  @return the handle, or NULL (alloc_fn or free_fn NULL, or out of
 *  memory). Free with epi_hmat_free, which uses free_fn. @since 1.1 */
EPI_API epi_hmat *epi_hmat_create_with_allocator(void *(*alloc_fn)(void *user, size_t size),
                                                 void (*free_fn)(void *user, void *ptr), void *user);
/** Pre-size @p est for estimates with up to @p n correspondences, with any
 *  method and robust setting: afterwards no epi_hmat_estimate with n or
 *  fewer points allocates. Calls with more points grow it again (kept).
 *  Leaves the parameters alone and drops the result.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL), EPI_E_OVERFLOW,
 *  EPI_E_NO_MEMORY. @since 1.1 */
EPI_API epi_status epi_hmat_reserve(epi_hmat *est, size_t n);
/** Bytes that an epi_hmat handle asks its allocator for, at most, counting
 *  everything it holds at once (handle, workspace, inlier mask), over any
 *  sequence of calls with up to @p n correspondences (any method, robust or
 *  not; n = 0: the handle alone). The allocator's own overhead per block is
 *  not included (at most 3 blocks are live).
 *  @return the bound, or 0 when it overflows size_t. @since 1.1 */
EPI_API size_t epi_hmat_memory_bound(size_t n);
/** Set a parameter @since 1.1.
 *  @return EPI_OK, or EPI_E_INVALID_ARG (NULL handle, unknown key, NaN, out of
 *  bounds, non-integer for an integer parameter, not a choice of an enum). */
EPI_API epi_status epi_hmat_set_param(epi_hmat *est, epi_hmat_param p, double value);
/** Read a parameter @since 1.1. @return EPI_OK or EPI_E_INVALID_ARG. */
EPI_API epi_status epi_hmat_get_param(const epi_hmat *est, epi_hmat_param p, double *value_out);
/** Smallest and largest value of a parameter @since 1.1. @return EPI_OK or EPI_E_INVALID_ARG. */
EPI_API epi_status epi_hmat_param_bounds(epi_hmat_param p, double *lo_out, double *hi_out);
/** Number of parameters of epi_hmat @since 1.1. */
EPI_API size_t epi_hmat_param_count(void);
/** The @p index-th parameter key in header order @since 1.1.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, index past the end). */
EPI_API epi_status epi_hmat_param_key(size_t index, int *key_out);
/** Name (lower_snake_case, static), kind (enum epi_param_kind), default,
 *  bounds and doc of parameter @p p @since 1.1; every output may be NULL.
 *  @return EPI_OK, EPI_E_INVALID_ARG (unknown key). */
EPI_API epi_status epi_hmat_param_info(epi_hmat_param p, const char **name_out, int *kind_out, double *default_out,
                                       double *lo_out, double *hi_out, const char **doc_out);
/** The @p index-th named value of the ENUM parameter @p p @since 1.1; every
 *  output may be NULL. @return EPI_OK, EPI_E_INVALID_ARG. */
EPI_API epi_status epi_hmat_param_choice(epi_hmat_param p, size_t index, const char **name_out, double *value_out,
                                         const char **doc_out);

/** Estimate H (x2 ~ H x1, unit norm, sign fixed) from @p n >= 4
 *  correspondences (x1, x2: 2n interleaved pixel coordinates) @since 1.1.
 *  @return EPI_OK; EPI_W_NOT_CONVERGED (H written); EPI_E_INVALID_ARG (NULL),
 *  EPI_E_TOO_FEW_POINTS (n < 4, or fewer than 4 inliers), EPI_E_OVERFLOW,
 *  EPI_E_NONFINITE, EPI_E_ALIASING (H_out overlaps x1 or x2),
 *  EPI_E_DEGENERATE (H undetermined: coincident points, three of four
 *  collinear, ...), EPI_E_NUMERICAL, EPI_E_NO_MEMORY. Results depend only
 *  on the data, the parameters and EPI_HMAT_SEED. */
EPI_API epi_status epi_hmat_estimate(epi_hmat *est, const double *x1, const double *x2, size_t n,
                                     double H_out[9]);
/** Read a result of the last successful estimate @since 1.1.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT. */
EPI_API epi_status epi_hmat_get_info(const epi_hmat *est, epi_hmat_info key, double *value_out);
/** First-order covariance of the returned unit-norm H @since 1.1:
 *  SIGMA^2 (sum A^T W A)^-_8 at the estimate, carried to the pixel H; 81
 *  doubles, row-major, indexed like the entries of H; rank 8 (H itself
 *  spans the null space). @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT. */
EPI_API epi_status epi_hmat_covariance(const epi_hmat *est, double cov_out[81]);
/** Inlier mask of the last estimate (n bytes, 1 = inlier) @since 1.1.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, n differs), EPI_E_NO_RESULT. */
EPI_API epi_status epi_hmat_inliers(const epi_hmat *est, unsigned char *mask_out, size_t n);
/** Message of the last call on @p est, "" if it succeeded plainly; never NULL @since 1.1. */
EPI_API const char *epi_hmat_last_message(const epi_hmat *est);

/** The KCR lower bound on the covariance of any unbiased estimator of the
 *  unit-norm H, in the parametrisation of epi_hmat_covariance @since 1.1:
 *  sigma^2 (sum A^T W A)^-_8 at the TRUE points and H. sqrt(trace) is D_KCR.
 *  @param x1, x2  true correspondences (n >= 4); @param H  true H (any scale);
 *  @param sigma   noise sd per coordinate, px; @param cov_out  81 doubles.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW,
 *  EPI_E_NONFINITE, EPI_E_ALIASING, EPI_E_DEGENERATE, EPI_E_NUMERICAL. */
EPI_API epi_status epi_hmat_kcr_bound(const double *x1, const double *x2, size_t n, const double H[9],
                                      double sigma, double cov_out[81]);

/** Motion and plane from a homography of a planar scene @since 1.1. With
 *  camera matrices K1, K2 (row-major 3x3, OpenCV's cameraMatrix), K2^-1 H K1
 *  = s (R + t n^T) for X2 = R X1 + t, the plane n^T X1 = 1 in camera 1 (n
 *  = normal / distance, so t here is t / d). Of the four algebraic
 *  solutions, those are kept that put every given correspondence in front
 *  of both cameras (cheirality; at most a tenth of them may fail, for
 *  noise); ranked by the number of points in front, then by the smaller
 *  angle between n and the first camera's axis. @p count_out receives 1, or
 *  2 when the data cannot resolve the two-fold ambiguity.
 *  @param R_out  2 x 9 doubles; t_out 2 x 3 (t / d, camera-1 units of the
 *  plane distance); n_out 2 x 3 (unit normals, pointing away from camera 1).
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, n = 0, H = 0), EPI_E_INVALID_CAMERA,
 *  EPI_E_NONFINITE, EPI_E_OVERFLOW, EPI_E_ALIASING, EPI_E_DEGENERATE (H
 *  singular, a rotation: use epi_hmat_rotation, or no solution in front),
 *  EPI_E_NUMERICAL. */
EPI_API epi_status epi_hmat_decompose(const double H[9], const double K1[9], const double K2[9],
                                      const double *x1, const double *x2, size_t n, double R_out[18],
                                      double t_out[6], double n_out[6], int *count_out);

/** Rotation from a rotation homography H ~ K2 R K1^-1 (pure rotation, or a
 *  scene at infinity) @since 1.1: the rotation nearest to K2^-1 H K1 (scaled
 *  so that x2 ~ H x1 holds with positive scale). X2 = R X1.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_INVALID_CAMERA, EPI_E_NONFINITE,
 *  EPI_E_ALIASING, EPI_E_DEGENERATE (H singular), EPI_E_NUMERICAL. */
EPI_API epi_status epi_hmat_rotation(const double H[9], const double K1[9], const double K2[9], double R_out[9]);

/** Rotation of a pure rotation with known cameras, X2 = R X1, from the
 *  correspondences @since 1.1: the model H = K2 R K1^-1 fitted by
 *  Levenberg-Marquardt on the Sampson error (ML to first order, 3
 *  parameters instead of the 8 of a general H), started from the rotation
 *  nearest to K2^-1 H K1 for the optimal H. n >= 4.
 *  @return EPI_OK, EPI_W_NOT_CONVERGED, EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS,
 *  EPI_E_OVERFLOW, EPI_E_NONFINITE, EPI_E_ALIASING, EPI_E_INVALID_CAMERA,
 *  EPI_E_DEGENERATE, EPI_E_NUMERICAL. */
EPI_API epi_status epi_hmat_fit_rotation(const double *x1, const double *x2, size_t n, const double K1[9],
                                         const double K2[9], double R_out[9]);

/** Focal length f (px, f1 = f2, square pixels, known principal point @p pp)
 *  and rotation from the correspondences of a pure rotation @since 1.1: the
 *  model H = K R K^-1, K = [f 0 pp.x; 0 f pp.y; 0 0 1], fitted by
 *  Gauss-Newton on the Sampson error from a closed-form start; @p sd_out
 *  the first-order standard deviation of f (px) with sigma^2 = J / (2n - 4).
 *  Any of R_out, sd_out may be NULL. n >= 4.
 *  @return EPI_OK, EPI_W_NOT_CONVERGED, EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS,
 *  EPI_E_OVERFLOW, EPI_E_NONFINITE, EPI_E_ALIASING, EPI_E_DEGENERATE (f not
 *  determined: no rotation about an axis other than the optical one),
 *  EPI_E_NUMERICAL. */
EPI_API epi_status epi_hmat_rotation_focal(const double *x1, const double *x2, size_t n, const double pp[2],
                                           double *f_out, double *sd_out, double R_out[9]);

/** Which model explains the correspondences, an epipolar one (F, or E with
 *  known cameras) or a homography, by Torr's geometric robust information
 *  criterion GRIC @since 1.1 (Torr, IJCV 50(1), 2002, eq. 18):
 *      GRIC = sum_i min(e_i^2 / sigma^2, 2 (4 - d)) + d n ln 4 + k ln(4 n),
 *  e_i the Sampson error of correspondence i in px (first-order distance
 *  from the model's manifold), d = 3 for F and E and 2 for H, k the
 *  model's degrees of freedom: @p epipolar_dof = 7 for F, 5 for E (pass
 *  F = K2^-T E K1^-1), 8 for H. The smaller GRIC wins, a tie goes to the
 *  epipolar model. On a plane or under pure rotation H wins (F is not
 *  determined there); with mismatches among the points it wins until about
 *  a third of the correspondences are off the plane, where F's parallax
 *  starts to pay for its extra dimension.
 *  @param F x2^T F x1 = 0, row-major; @param H x2 ~ H x1, row-major.
 *  @param sigma noise level, px (> 0), e.g. EPI_FMAT_INFO_SIGMA.
 *  @param model_out EPI_RECON_MODEL_FUNDAMENTAL (epipolar_dof 7),
 *         EPI_RECON_MODEL_ESSENTIAL (5) or EPI_RECON_MODEL_HOMOGRAPHY.
 *  @param gric_out NULL, or 2 doubles: the GRIC of the epipolar model and of H.
 *  n >= 4. Outputs are untouched on failure.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, epipolar_dof not 5 or 7, sigma
 *  not positive and finite), EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW,
 *  EPI_E_NONFINITE, EPI_E_ALIASING, EPI_E_DEGENERATE (F = 0 or H = 0, or
 *  all points coincide), EPI_E_NUMERICAL. */
EPI_API epi_status epi_model_select(const double *x1, const double *x2, size_t n, const double F[9],
                                    int epipolar_dof, const double H[9], double sigma, int *model_out,
                                    double gric_out[2]);

#ifdef __cplusplus
}
#endif

#endif /* EPIPOLAR_H */

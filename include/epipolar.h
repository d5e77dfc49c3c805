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
#define EPI_VERSION_MINOR 0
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
     *  scene or pure rotation, geometric AIC): F is not well determined. */
    EPI_W_HOMOGRAPHY = 2,
    /** A focal length has a relative standard deviation above
     *  EPI_RECON_FOCAL_SD_WARN: the reconstruction is unreliable. */
    EPI_W_FOCAL_UNCERTAIN = 3,
    /** Some reconstructed points lie behind a camera. */
    EPI_W_POINTS_BEHIND = 4,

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

    /** Fewer than 8 correspondences. */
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
    /** Symmetric configuration: no focal length can be computed. */
    EPI_E_SYMMETRIC = -43,
    /** Pure rotation or a scene too far away: no parallax. */
    EPI_E_PURE_ROTATION = -44,
    /** Planar scene: a homography explains the data, F is not unique. */
    EPI_E_PLANAR_SCENE = -45,
    /** Pure translation with parallel optical axes. */
    EPI_E_PURE_TRANSLATION = -46,
    /** Camera advancing along its optical axis (fixating at the second
     *  viewpoint). */
    EPI_E_ADVANCING_CAMERA = -47
};

/** @return a static, never-NULL English sentence for status @p s
 *  ("unknown status" for values that are not defined). */
EPI_API const char *epi_status_message(epi_status s);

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
    EPI_FMAT_HOMOGRAPHY_CHECK = 109 /* 1 = warn with EPI_W_HOMOGRAPHY (default), 0 = off */
    /* 120..149 reserved for robust estimation; 1000..1999 for experiments */
} epi_fmat_param;

/** Results of the last successful epi_fmat_estimate (epi_fmat_get_info). */
typedef enum epi_fmat_info {
    EPI_FMAT_INFO_RESIDUAL = 200,           /* Sampson error sum J of eq. (14) for the returned F, px^2 */
    EPI_FMAT_INFO_REPROJECTION_ERROR = 201, /* eq. (71) in px^2: Gold Standard's final E; for other
                                               methods the optimal triangulation error of the returned F */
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
    EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED = 210 /* 1 if the geometric AIC prefers a homography (the reason for
                                                EPI_W_HOMOGRAPHY; also set when another warning is returned) */
} epi_fmat_info;

/** Create an estimator with default parameters.
 *  @return the handle, or NULL only when out of memory. Free with epi_fmat_free. */
EPI_API epi_fmat *epi_fmat_create(void);

/** Free an estimator. NULL is a no-op. */
EPI_API void epi_fmat_free(epi_fmat *est);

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

/** Estimate F from @p n correspondences.
 *  @param x1     n interleaved (x, y) pixel pairs of image 1 (2n doubles)
 *  @param x2     the corresponding points of image 2 (2n doubles)
 *  @param F_out  9 doubles, row-major, x2^T F x1 = 0, unit norm, rank 2
 *  @return EPI_OK; EPI_W_NOT_CONVERGED or EPI_W_HOMOGRAPHY (F written);
 *          EPI_E_INVALID_ARG (NULL), EPI_E_TOO_FEW_POINTS (n < 8),
 *          EPI_E_OVERFLOW, EPI_E_NONFINITE, EPI_E_ALIASING (F_out overlaps
 *          x1 or x2), EPI_E_DEGENERATE, EPI_E_NUMERICAL, EPI_E_NO_MEMORY.
 *          On failure F_out is untouched and the handle holds no result. */
EPI_API epi_status epi_fmat_estimate(epi_fmat *est, const double *x1, const double *x2, size_t n,
                                     double F_out[9]);

/** Read a result of the last successful epi_fmat_estimate.
 *  @return EPI_OK, EPI_E_INVALID_ARG (NULL, unknown key), EPI_E_NO_RESULT. */
EPI_API epi_status epi_fmat_get_info(const epi_fmat *est, epi_fmat_info key, double *value_out);

/** First-order covariance of the returned unit-norm F (eq. 12 evaluated at
 *  the estimate, sigma^2 = SIGMA^2): 81 doubles, row-major, indexed like
 *  the row-major entries of F. It has rank 7: its null space holds F itself
 *  and the direction normal to det F = 0.
 *  @return EPI_OK, EPI_E_INVALID_ARG, EPI_E_NO_RESULT. */
EPI_API epi_status epi_fmat_covariance(const epi_fmat *est, double cov_out[81]);

/** Message of the last call on @p est: why it failed or warned, "" if it
 *  succeeded plainly. Borrowed: valid until the next call on @p est. Never
 *  NULL (a NULL handle gives a static text). */
EPI_API const char *epi_fmat_last_message(const epi_fmat *est);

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
 *          EPI_E_NONFINITE, EPI_E_DEGENERATE, EPI_E_NUMERICAL. */
EPI_API epi_status epi_kcr_bound(const double *x1, const double *x2, size_t n, const double F[9],
                                 double sigma, double cov_out[81]);

/** Sampson error of each correspondence for F (eq. 80 in px^2).
 *  @param err_out  n doubles. @return EPI_OK, EPI_E_INVALID_ARG,
 *  EPI_E_NONFINITE, EPI_E_OVERFLOW, EPI_E_ALIASING. */
EPI_API epi_status epi_sampson_errors(const double F[9], const double *x1, const double *x2, size_t n,
                                      double *err_out);

/* ======================================================================
 * Two-view reconstruction: epi_recon   (see docs/reconstruction.md)
 * ====================================================================== */

typedef struct epi_recon epi_recon;

/** How focal lengths are obtained (values of EPI_RECON_FOCAL_METHOD). */
enum epi_focal_method {
    EPI_FOCAL_AUTO = 0,      /* EQUALISED and FIXED, the smaller reprojection error wins (4.5.2); default */
    EPI_FOCAL_FREE = 1,      /* modified Bougnoux formula, eqs. (4.29)-(4.30) */
    EPI_FOCAL_EQUALISED = 2, /* FREE, then f = f' minimising the increase of K, eqs. (4.31)-(4.33) */
    EPI_FOCAL_FIXED = 3,     /* fixed focal length method, eqs. (4.36)-(4.38) */
    EPI_FOCAL_KNOWN = 4      /* the user gives f1, f2 (EPI_RECON_F1, EPI_RECON_F2) */
};

/** Scale of the output (values of EPI_RECON_SCALE). */
enum epi_recon_scale {
    EPI_SCALE_UNIT = 0,     /* |t| = 1 (default) */
    EPI_SCALE_BASELINE = 1, /* |t| = EPI_RECON_BASELINE */
    EPI_SCALE_DISTANCE = 2  /* |X_i - X_j| = EPI_RECON_DISTANCE for points i = EPI_RECON_POINT_I, j = EPI_RECON_POINT_J */
};

typedef enum epi_recon_param {
    EPI_RECON_FOCAL_METHOD = 300,   /* enum epi_focal_method */
    EPI_RECON_F1 = 301,             /* known focal length of camera 1, px (EPI_FOCAL_KNOWN) */
    EPI_RECON_F2 = 302,             /* known focal length of camera 2, px */
    EPI_RECON_FMAT_METHOD = 303,    /* enum epi_fmat_method for the F step, default GOLD_STANDARD */
    EPI_RECON_MAX_ITER = 304,       /* iteration limit, default 100 */
    EPI_RECON_TOL = 305,            /* convergence tolerance, default 1e-10 */
    EPI_RECON_SCALE = 306,          /* enum epi_recon_scale */
    EPI_RECON_BASELINE = 307,       /* |t| for EPI_SCALE_BASELINE */
    EPI_RECON_POINT_I = 308,        /* index i for EPI_SCALE_DISTANCE */
    EPI_RECON_POINT_J = 309,        /* index j for EPI_SCALE_DISTANCE */
    EPI_RECON_DISTANCE = 310,       /* |X_i - X_j| for EPI_SCALE_DISTANCE */
    EPI_RECON_FOCAL_SD_WARN = 311   /* relative focal sd above which EPI_W_FOCAL_UNCERTAIN, default 0.1 */
} epi_recon_param;

#ifdef __cplusplus
}
#endif

#endif /* EPIPOLAR_H */

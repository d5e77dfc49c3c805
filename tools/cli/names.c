/* SPDX-License-Identifier: BSD-3-Clause */
/* Names of methods, options and statuses, and plain-words advice. */
#include <string.h>

#include "cli.h"

typedef struct epi_cli_name {
    int value;
    const char *name;  /* command-line spelling */
    const char *title; /* for tables */
} epi_cli_name;

static const epi_cli_name epi_cli_methods[] = {
    { EPI_FMAT_METHOD_LS, "ls", "LS (8-point)" },
    { EPI_FMAT_METHOD_TAUBIN, "taubin", "Taubin" },
    { EPI_FMAT_METHOD_ML_SVD, "ml-svd", "ML + SVD corr." },
    { EPI_FMAT_METHOD_ML_OPTIMAL, "ml-optimal", "ML + optimal corr." },
    { EPI_FMAT_METHOD_LM7, "lm7", "7-param. LM" },
    { EPI_FMAT_METHOD_CFNS, "cfns", "CFNS" },
    { EPI_FMAT_METHOD_EFNS, "efns", "EFNS" },
    { EPI_FMAT_METHOD_HYBRID, "hybrid", "Hybrid" },
    { EPI_FMAT_METHOD_GOLD_STANDARD, "gold-standard", "Gold Standard" },
};
static const epi_cli_name epi_cli_inits[] = {
    { EPI_FMAT_INIT_LS, "ls", "LS" },
    { EPI_FMAT_INIT_TAUBIN, "taubin", "Taubin" },
    { EPI_FMAT_INIT_ML_OPTIMAL, "ml-optimal", "ML + optimal corr." },
};
static const epi_cli_name epi_cli_solvers[] = {
    { EPI_FMAT_SOLVER_FNS, "fns", "FNS" },
    { EPI_FMAT_SOLVER_HEIV, "heiv", "HEIV" },
    { EPI_FMAT_SOLVER_PGN, "pgn", "projective Gauss-Newton" },
};
static const epi_cli_name epi_cli_robusts[] = {
    { EPI_FMAT_ROBUST_NONE, "none", "none" },
    { EPI_FMAT_ROBUST_RANSAC, "ransac", "RANSAC" },
    { EPI_FMAT_ROBUST_MSAC, "msac", "MSAC" },
    { EPI_FMAT_ROBUST_LMEDS, "lmeds", "LMedS" },
    { EPI_FMAT_ROBUST_LO_RANSAC, "lo-ransac", "LO-RANSAC" },
};
static const epi_cli_name epi_cli_focals[] = {
    { EPI_FOCAL_AUTO, "auto", "auto" },
    { EPI_FOCAL_FREE, "free", "free" },
    { EPI_FOCAL_EQUALISED, "equalised", "equalised" },
    { EPI_FOCAL_FIXED, "fixed", "fixed" },
    { EPI_FOCAL_KNOWN, "known", "known" },
};

#define EPI_CLI_COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* Compare ignoring case, with '_' and '-' the same ("ML_SVD" = "ml-svd"). */
static int epi_cli_same(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        char ca = *a, cb = *b;
        if (ca >= 'A' && ca <= 'Z')
            ca = (char)(ca - 'A' + 'a');
        if (cb >= 'A' && cb <= 'Z')
            cb = (char)(cb - 'A' + 'a');
        if (ca == '_')
            ca = '-';
        if (cb == '_')
            cb = '-';
        if (ca != cb)
            return 0;
    }
    return *a == *b;
}

static int epi_cli_lookup(const epi_cli_name *t, size_t n, const char *s)
{
    size_t i;
    if (s == NULL)
        return -1;
    for (i = 0; i < n; i++)
        if (epi_cli_same(t[i].name, s))
            return t[i].value;
    return -1;
}

static const char *epi_cli_rev(const epi_cli_name *t, size_t n, int v, int title)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (t[i].value == v)
            return title ? t[i].title : t[i].name;
    return "?";
}

const char *epi_cli_method_name(int m) { return epi_cli_rev(epi_cli_methods, EPI_CLI_COUNT(epi_cli_methods), m, 0); }
const char *epi_cli_method_title(int m) { return epi_cli_rev(epi_cli_methods, EPI_CLI_COUNT(epi_cli_methods), m, 1); }
int epi_cli_method_parse(const char *s)
{
    int v = epi_cli_lookup(epi_cli_methods, EPI_CLI_COUNT(epi_cli_methods), s);
    if (v < 0 && s != NULL) { /* a few common spellings */
        if (epi_cli_same(s, "8-point") || epi_cli_same(s, "8point") || epi_cli_same(s, "hartley"))
            v = EPI_FMAT_METHOD_LS;
        else if (epi_cli_same(s, "gold") || epi_cli_same(s, "bundle") || epi_cli_same(s, "gs"))
            v = EPI_FMAT_METHOD_GOLD_STANDARD;
        else if (epi_cli_same(s, "lm"))
            v = EPI_FMAT_METHOD_LM7;
    }
    return v;
}
const char *epi_cli_init_name(int i) { return epi_cli_rev(epi_cli_inits, EPI_CLI_COUNT(epi_cli_inits), i, 0); }
int epi_cli_init_parse(const char *s) { return epi_cli_lookup(epi_cli_inits, EPI_CLI_COUNT(epi_cli_inits), s); }
const char *epi_cli_solver_name(int s) { return epi_cli_rev(epi_cli_solvers, EPI_CLI_COUNT(epi_cli_solvers), s, 0); }
int epi_cli_solver_parse(const char *s) { return epi_cli_lookup(epi_cli_solvers, EPI_CLI_COUNT(epi_cli_solvers), s); }
const char *epi_cli_robust_name(int r) { return epi_cli_rev(epi_cli_robusts, EPI_CLI_COUNT(epi_cli_robusts), r, 0); }
const char *epi_cli_robust_title(int r) { return epi_cli_rev(epi_cli_robusts, EPI_CLI_COUNT(epi_cli_robusts), r, 1); }
int epi_cli_robust_parse(const char *s)
{
    int v = epi_cli_lookup(epi_cli_robusts, EPI_CLI_COUNT(epi_cli_robusts), s);
    if (v < 0 && s != NULL) { /* spellings without the dash, and "off" */
        if (epi_cli_same(s, "loransac"))
            v = EPI_FMAT_ROBUST_LO_RANSAC;
        else if (epi_cli_same(s, "lmed"))
            v = EPI_FMAT_ROBUST_LMEDS;
        else if (epi_cli_same(s, "off"))
            v = EPI_FMAT_ROBUST_NONE;
    }
    return v;
}
const char *epi_cli_focal_name(int f) { return epi_cli_rev(epi_cli_focals, EPI_CLI_COUNT(epi_cli_focals), f, 0); }
int epi_cli_focal_parse(const char *s)
{
    int v = epi_cli_lookup(epi_cli_focals, EPI_CLI_COUNT(epi_cli_focals), s);
    if (v < 0 && s != NULL && epi_cli_same(s, "equalized"))
        v = EPI_FOCAL_EQUALISED;
    return v;
}

const char *epi_cli_status_name(epi_status s)
{
    switch (s) {
    case EPI_OK: return "EPI_OK";
    case EPI_W_NOT_CONVERGED: return "EPI_W_NOT_CONVERGED";
    case EPI_W_HOMOGRAPHY: return "EPI_W_HOMOGRAPHY";
    case EPI_W_FOCAL_UNCERTAIN: return "EPI_W_FOCAL_UNCERTAIN";
    case EPI_W_POINTS_BEHIND: return "EPI_W_POINTS_BEHIND";
    case EPI_E_INVALID_ARG: return "EPI_E_INVALID_ARG";
    case EPI_E_NO_MEMORY: return "EPI_E_NO_MEMORY";
    case EPI_E_NONFINITE: return "EPI_E_NONFINITE";
    case EPI_E_OVERFLOW: return "EPI_E_OVERFLOW";
    case EPI_E_NUMERICAL: return "EPI_E_NUMERICAL";
    case EPI_E_NO_RESULT: return "EPI_E_NO_RESULT";
    case EPI_E_ALIASING: return "EPI_E_ALIASING";
    case EPI_E_TOO_FEW_POINTS: return "EPI_E_TOO_FEW_POINTS";
    case EPI_E_DEGENERATE: return "EPI_E_DEGENERATE";
    case EPI_E_NO_PRINCIPAL_POINT: return "EPI_E_NO_PRINCIPAL_POINT";
    case EPI_E_FOCAL_IMAGINARY: return "EPI_E_FOCAL_IMAGINARY";
    case EPI_E_FIXATING: return "EPI_E_FIXATING";
    case EPI_E_SYMMETRIC: return "EPI_E_SYMMETRIC";
    case EPI_E_PURE_ROTATION: return "EPI_E_PURE_ROTATION";
    case EPI_E_PLANAR_SCENE: return "EPI_E_PLANAR_SCENE";
    case EPI_E_PURE_TRANSLATION: return "EPI_E_PURE_TRANSLATION";
    case EPI_E_ADVANCING_CAMERA: return "EPI_E_ADVANCING_CAMERA";
    default: return s > 0 ? "EPI_W_UNKNOWN" : "EPI_E_UNKNOWN";
    }
}

const char *epi_cli_status_advice(epi_status s)
{
    switch (s) {
    case EPI_W_NOT_CONVERGED:
        return "The iteration limit was reached and the last iterate is shown. Raise --max-iter, loosen --tol, "
               "or try another --method or --init.";
    case EPI_W_HOMOGRAPHY:
        return "A homography explains the points about as well as F does: the scene is (nearly) planar, or the "
               "camera only rotated. F is poorly determined; use a scene with depth and move the camera sideways.";
    case EPI_W_FOCAL_UNCERTAIN:
        return "A focal length is poorly determined. Give the focal lengths with --focal if you know them, use "
               "--focal-method fixed if both images come from the same camera and zoom, or avoid set-ups whose "
               "optical axes (nearly) meet.";
    case EPI_W_POINTS_BEHIND:
        return "Some points reconstruct behind a camera: they are probably mismatched correspondences (outliers) "
               "or lie close to an epipole. Check or remove them.";
    case EPI_E_INVALID_ARG:
        return "An option value is outside its allowed range; see epipolar --help.";
    case EPI_E_NO_MEMORY:
        return "Free some memory or use fewer correspondences.";
    case EPI_E_NONFINITE:
        return "The input contains NaN or infinity.";
    case EPI_E_OVERFLOW:
        return "The input is too large for this machine.";
    case EPI_E_NUMERICAL:
        return "A numerical step failed; the data are probably (nearly) degenerate. Try another --method.";
    case EPI_E_TOO_FEW_POINTS:
        return "At least 8 correspondences are needed (many more for an accurate result).";
    case EPI_E_DEGENERATE:
        return "The correspondences do not determine F: points identical, collinear, or related exactly by a "
               "homography. Use points spread over the images and at different depths.";
    case EPI_E_NO_PRINCIPAL_POINT:
        return "Give --principal-point cx,cy, or --image-size WxH to use the image centre.";
    case EPI_E_FOCAL_IMAGINARY:
        return "The data admit no real focal length (too much noise, outliers, a wrong principal point, or a "
               "near-degenerate set-up). Check --principal-point, try --focal-method fixed, or give --focal.";
    case EPI_E_FIXATING:
        return "The optical axes (nearly) meet, so the two focal lengths cannot be separated. Use --focal-method "
               "fixed (one focal length for both images) or give --focal.";
    case EPI_E_SYMMETRIC:
        return "The two cameras are placed symmetrically, so no focal length can be computed. Give --focal, or "
               "take the pictures from less symmetric positions.";
    case EPI_E_PURE_ROTATION:
        return "There is no parallax: the camera turned without moving, or the scene is too far away. Move the "
               "camera sideways between the two pictures.";
    case EPI_E_PLANAR_SCENE:
        return "The scene is planar, so F (and the reconstruction) is not unique. Use a scene with depth, or fit "
               "a homography instead.";
    case EPI_E_PURE_TRANSLATION:
        return "The camera translated with parallel optical axes; focal lengths cannot be computed from F. Give "
               "--focal, or turn the camera slightly between the pictures.";
    case EPI_E_ADVANCING_CAMERA:
        return "The camera moved along its optical axis; focal lengths cannot be computed from F. Give --focal, "
               "or move the camera sideways.";
    default:
        return "";
    }
}

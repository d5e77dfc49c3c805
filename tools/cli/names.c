/* SPDX-License-Identifier: BSD-3-Clause */
/* Names of methods, options and statuses, and plain-words advice. */
#include <string.h>

#include "cli.h"

/* Display titles of the tables (the names and their parsing come from the
 * library's parameter choices, epi_fmat_param_choice). */
typedef struct epi_cli_title {
    int value;
    const char *title;
} epi_cli_title;

static const epi_cli_title epi_cli_method_titles[] = {
    { EPI_FMAT_METHOD_LS, "LS (8-point)" },       { EPI_FMAT_METHOD_TAUBIN, "Taubin" },
    { EPI_FMAT_METHOD_ML_SVD, "ML + SVD corr." }, { EPI_FMAT_METHOD_ML_OPTIMAL, "ML + optimal corr." },
    { EPI_FMAT_METHOD_LM7, "7-param. LM" },       { EPI_FMAT_METHOD_CFNS, "CFNS" },
    { EPI_FMAT_METHOD_EFNS, "EFNS" },             { EPI_FMAT_METHOD_HYBRID, "Hybrid" },
    { EPI_FMAT_METHOD_GOLD_STANDARD, "Gold Standard" },
};
static const epi_cli_title epi_cli_robust_titles[] = {
    { EPI_FMAT_ROBUST_NONE, "none" },   { EPI_FMAT_ROBUST_RANSAC, "RANSAC" },
    { EPI_FMAT_ROBUST_MSAC, "MSAC" },   { EPI_FMAT_ROBUST_LMEDS, "LMedS" },
    { EPI_FMAT_ROBUST_LO_RANSAC, "LO-RANSAC" },
};

#define EPI_CLI_COUNT(a) (sizeof(a) / sizeof((a)[0]))

int epi_cli_same(const char *a, const char *b)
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

/* the index-th choice of parameter key of epi_fmat (recon = 0) or epi_recon */
static epi_status epi_cli_choice(int recon, int key, size_t index, const char **name, double *value)
{
    return recon ? epi_recon_param_choice((epi_recon_param)key, index, name, value, NULL)
                 : epi_fmat_param_choice((epi_fmat_param)key, index, name, value, NULL);
}

static const char *epi_cli_choice_name(int recon, int key, int v)
{
    const char *name;
    double value;
    size_t i;
    for (i = 0; epi_cli_choice(recon, key, i, &name, &value) == EPI_OK; i++)
        if (value == (double)v)
            return name;
    return "?";
}

static int epi_cli_choice_parse(int recon, int key, const char *s)
{
    const char *name;
    double value;
    size_t i;
    if (s == NULL)
        return -1;
    for (i = 0; epi_cli_choice(recon, key, i, &name, &value) == EPI_OK; i++)
        if (epi_cli_same(name, s))
            return (int)value;
    return -1;
}

static const char *epi_cli_title_of(const epi_cli_title *t, size_t n, int v)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (t[i].value == v)
            return t[i].title;
    return "?";
}

const char *epi_cli_method_name(int m) { return epi_cli_choice_name(0, EPI_FMAT_METHOD, m); }
const char *epi_cli_method_title(int m)
{
    return epi_cli_title_of(epi_cli_method_titles, EPI_CLI_COUNT(epi_cli_method_titles), m);
}
int epi_cli_method_parse(const char *s)
{
    int v = epi_cli_choice_parse(0, EPI_FMAT_METHOD, s);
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
const char *epi_cli_init_name(int i) { return epi_cli_choice_name(0, EPI_FMAT_INIT, i); }
int epi_cli_init_parse(const char *s) { return epi_cli_choice_parse(0, EPI_FMAT_INIT, s); }
const char *epi_cli_solver_name(int s) { return epi_cli_choice_name(0, EPI_FMAT_ML_SOLVER, s); }
int epi_cli_solver_parse(const char *s) { return epi_cli_choice_parse(0, EPI_FMAT_ML_SOLVER, s); }
const char *epi_cli_robust_name(int r) { return epi_cli_choice_name(0, EPI_FMAT_ROBUST, r); }
const char *epi_cli_robust_title(int r)
{
    return epi_cli_title_of(epi_cli_robust_titles, EPI_CLI_COUNT(epi_cli_robust_titles), r);
}
int epi_cli_robust_parse(const char *s)
{
    int v = epi_cli_choice_parse(0, EPI_FMAT_ROBUST, s);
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
const char *epi_cli_focal_name(int f) { return epi_cli_choice_name(1, EPI_RECON_FOCAL_METHOD, f); }
int epi_cli_focal_parse(const char *s)
{
    int v = epi_cli_choice_parse(1, EPI_RECON_FOCAL_METHOD, s);
    if (v < 0 && s != NULL && epi_cli_same(s, "equalized"))
        v = EPI_FOCAL_EQUALISED;
    return v;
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

/* SPDX-License-Identifier: BSD-3-Clause */
/* Status texts, handle messages and the library version. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "../internal.h"

#define EPI__STR2(x) #x
#define EPI__STR(x) EPI__STR2(x)

int epi_version_number(void) { return EPI_VERSION_NUMBER; }

const char *epi_version_string(void)
{
    return EPI__STR(EPI_VERSION_MAJOR) "." EPI__STR(EPI_VERSION_MINOR) "." EPI__STR(EPI_VERSION_PATCH);
}

const char *epi_status_message(epi_status s)
{
    switch (s) {
    case EPI_OK: return "success";
    case EPI_W_NOT_CONVERGED: return "warning: the iteration limit was reached before convergence; the last iterate is returned";
    case EPI_W_HOMOGRAPHY: return "warning: a homography explains the data about as well as F (planar scene or pure rotation), so F is poorly determined";
    case EPI_W_FOCAL_UNCERTAIN: return "warning: a focal length has a large relative standard deviation; the reconstruction is unreliable";
    case EPI_W_POINTS_BEHIND: return "warning: some reconstructed points lie behind a camera";
    case EPI_E_INVALID_ARG: return "invalid argument: NULL pointer, unknown key, or value out of range";
    case EPI_E_NO_MEMORY: return "out of memory";
    case EPI_E_NONFINITE: return "an input contains NaN or infinity";
    case EPI_E_OVERFLOW: return "the number of points is too large: array sizes overflow";
    case EPI_E_NUMERICAL: return "a numerical step failed (decomposition did not converge or a value became non-finite)";
    case EPI_E_NO_RESULT: return "no result: nothing has been computed successfully yet";
    case EPI_E_ALIASING: return "an output array overlaps an input array";
    case EPI_E_TOO_FEW_POINTS: return "at least 8 correspondences are needed";
    case EPI_E_DEGENERATE: return "the correspondences do not determine the fundamental matrix (degenerate configuration)";
    case EPI_E_NO_PRINCIPAL_POINT: return "the principal points are not set; give them (epi_recon_set_principal_points) or the image size (epi_recon_set_image_size)";
    case EPI_E_FOCAL_IMAGINARY: return "the focal length cannot be computed: the square root of eq. (4.30)/(4.39) has a non-positive argument (noise, or a wrong principal point); try another focal method or give the focal lengths";
    case EPI_E_FIXATING: return "fixating configuration (the optical axes meet): f1 and f2 cannot be separated; use the fixed (equal) focal length method or give the focal lengths";
    case EPI_E_SYMMETRIC: return "focal length cannot be computed for a fixating, symmetric configuration (isosceles or parallel optical axes), even if f1 = f2; give the focal lengths";
    case EPI_E_PURE_ROTATION: return "pure rotation or a scene too far away: no parallax, so no 3-D information; translate the camera more, or compute the rotation from a homography";
    case EPI_E_PLANAR_SCENE: return "planar scene: a homography explains the data, so F is not unique; add points off the plane, or use homography-based reconstruction";
    case EPI_E_PURE_TRANSLATION: return "pure translation (parallel optical axes, no rotation): the focal lengths cannot be computed even if f1 = f2; give the focal lengths";
    case EPI_E_ADVANCING_CAMERA: return "advancing camera (one camera on the other's optical axis): the free focal length method fails; use the fixed focal length method or give the focal lengths";
    default: return "unknown status";
    }
}

epi_status epi__fail(epi__msg *msg, epi_status code, const char *fmt, ...)
{
    if (msg != NULL) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg->text, sizeof msg->text, fmt, ap);
        va_end(ap);
    }
    return code;
}

void epi__msg_clear(epi__msg *msg)
{
    if (msg != NULL)
        msg->text[0] = '\0';
}

/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The parameters of both handles as include/epipolar.h documents them:
 * key and whether the value must be an integer. The bounds themselves come
 * from epi_*_param_bounds; the fuzz targets and tests/reliability check the
 * library against this table, and check_matrix fails if the library
 * accepts a key that is missing here (a new parameter must be added).
 */
#ifndef EPI_PARAM_SPEC_H
#define EPI_PARAM_SPEC_H

#include <math.h>

#include "epipolar.h"

typedef struct epi_param_spec {
    int key;
    int integer; /* 1 if only integer values are valid */
    const char *name;
} epi_param_spec;

static const epi_param_spec epi_fmat_param_spec[] = {
    { EPI_FMAT_METHOD, 1, "EPI_FMAT_METHOD" },
    { EPI_FMAT_INIT, 1, "EPI_FMAT_INIT" },
    { EPI_FMAT_ML_SOLVER, 1, "EPI_FMAT_ML_SOLVER" },
    { EPI_FMAT_F0, 0, "EPI_FMAT_F0" },
    { EPI_FMAT_MAX_ITER, 1, "EPI_FMAT_MAX_ITER" },
    { EPI_FMAT_TOL, 0, "EPI_FMAT_TOL" },
    { EPI_FMAT_CENTERING, 1, "EPI_FMAT_CENTERING" },
    { EPI_FMAT_CENTER_X, 0, "EPI_FMAT_CENTER_X" },
    { EPI_FMAT_CENTER_Y, 0, "EPI_FMAT_CENTER_Y" },
    { EPI_FMAT_HOMOGRAPHY_CHECK, 1, "EPI_FMAT_HOMOGRAPHY_CHECK" },
    { EPI_FMAT_ROBUST, 1, "EPI_FMAT_ROBUST" },
    { EPI_FMAT_ROBUST_THRESHOLD, 0, "EPI_FMAT_ROBUST_THRESHOLD" },
    { EPI_FMAT_ROBUST_CONFIDENCE, 0, "EPI_FMAT_ROBUST_CONFIDENCE" },
    { EPI_FMAT_ROBUST_MAX_TRIALS, 1, "EPI_FMAT_ROBUST_MAX_TRIALS" },
    { EPI_FMAT_ROBUST_ADAPTIVE, 1, "EPI_FMAT_ROBUST_ADAPTIVE" },
    { EPI_FMAT_SEED, 1, "EPI_FMAT_SEED" },
    { EPI_FMAT_ROBUST_DEGENERACY_CHECK, 1, "EPI_FMAT_ROBUST_DEGENERACY_CHECK" },
};

static const epi_param_spec epi_recon_param_spec[] = {
    { EPI_RECON_FOCAL_METHOD, 1, "EPI_RECON_FOCAL_METHOD" },
    { EPI_RECON_F1, 0, "EPI_RECON_F1" },
    { EPI_RECON_F2, 0, "EPI_RECON_F2" },
    { EPI_RECON_FMAT_METHOD, 1, "EPI_RECON_FMAT_METHOD" },
    { EPI_RECON_MAX_ITER, 1, "EPI_RECON_MAX_ITER" },
    { EPI_RECON_TOL, 0, "EPI_RECON_TOL" },
    { EPI_RECON_SCALE, 1, "EPI_RECON_SCALE" },
    { EPI_RECON_BASELINE, 0, "EPI_RECON_BASELINE" },
    { EPI_RECON_POINT_I, 1, "EPI_RECON_POINT_I" },
    { EPI_RECON_POINT_J, 1, "EPI_RECON_POINT_J" },
    { EPI_RECON_DISTANCE, 0, "EPI_RECON_DISTANCE" },
    { EPI_RECON_FOCAL_SD_WARN, 0, "EPI_RECON_FOCAL_SD_WARN" },
    { EPI_RECON_HOMOGRAPHY_TEST, 1, "EPI_RECON_HOMOGRAPHY_TEST" },
    { EPI_RECON_DEGENERACY_Z, 0, "EPI_RECON_DEGENERACY_Z" },
    { EPI_RECON_DEGENERACY_TOL, 0, "EPI_RECON_DEGENERACY_TOL" },
    { EPI_RECON_REFINE_POSE, 1, "EPI_RECON_REFINE_POSE" },
};

#define EPI_NFMAT_PARAMS (sizeof epi_fmat_param_spec / sizeof epi_fmat_param_spec[0])
#define EPI_NRECON_PARAMS (sizeof epi_recon_param_spec / sizeof epi_recon_param_spec[0])

static inline int epi_spec_integer(const epi_param_spec *spec, size_t count, int key)
{
    size_t k;
    for (k = 0; k < count; k++)
        if (spec[k].key == key)
            return spec[k].integer;
    return 0;
}

/* Valid-value rule of the header: inside the bounds, and an integer for an
 * integer parameter (NaN is outside every bound). */
static inline int epi_spec_valid(int integer, double v, double lo, double hi)
{
    return v >= lo && v <= hi && (!integer || floor(v) == v);
}

#endif

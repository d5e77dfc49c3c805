/* SPDX-License-Identifier: BSD-3-Clause */
/* The model of each pair for colmap-verify: E or F, H, and COLMAP's config (colmap_models.c). */
#ifndef EPI_CLI_COLMAP_MODELS_H
#define EPI_CLI_COLMAP_MODELS_H

#include <stddef.h>

#include "colmap_db.h"
#include "epipolar.h"

#define EPI_CM_MAX_THREADS 256
/* samples of 4 for H at most: COLMAP's max_num_trials */
#define EPI_CM_H_MAX_TRIALS 10000

typedef struct epi_cm_settings {
    double threshold; /* px, the Sampson distance of E, F and H */
    int min_inliers;  /* fewer: the model is not kept (COLMAP's min_num_inliers) */
} epi_cm_settings;

/* one pair: its matched points, the batch's F, the mask (overwritten by the winner's) */
typedef struct epi_cm_pair {
    const double *x1, *x2;
    size_t n;
    double seed;
    int f_status;         /* epi_status of the batch's F */
    const double *F;      /* 9 */
    double f_residual;    /* EPI_FMAT_INFO_RESIDUAL */
    unsigned char *mask;  /* n: F's inliers in, the written model's out */
} epi_cm_pair;

typedef struct epi_cm_worker {
    epi_emat *emat;
    epi_hmat *hmat;
} epi_cm_worker;

/* The geometry of one pair into g (g->mask = in->mask). */
void epi_cm_verify_pair(epi_cm_worker *w, const epi_cm_settings *s, const epi_colmap_pair *p, epi_cm_pair *in,
                        epi_colmap_geometry *g);
/* Every pair of in[0..count) (pairs[k] is the pair of in[k]) on up to
 * threads workers. @return 0, or -1 with a message (nothing computed). */
int epi_cm_run(const epi_cm_settings *s, const epi_colmap_pair *pairs, epi_cm_pair *in, size_t count, int threads,
               epi_colmap_geometry *g, char *err, size_t errlen);

#endif

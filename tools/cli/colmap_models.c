/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The model of one pair for colmap-verify (docs/scale.md): E with
 * epi_emat where both cameras are calibrated, else the robust F of the
 * batch; then a robust H on the same matches and epi_model_select (Torr's
 * GRIC) between the epipolar model and H. COLMAP's configurations:
 *   CALIBRATED (2)           E won (F = K2^-T E K1^-1 is written too);
 *   UNCALIBRATED (3)         F won;
 *   PLANAR (4), PANORAMIC (5) H won and both cameras are calibrated: the
 *                            decomposition of H (epi_hmat_decompose) says
 *                            whether the baseline over the plane distance
 *                            is below tan(1 deg), COLMAP's minimum
 *                            triangulation angle (PANORAMIC) or not;
 *   PLANAR_OR_PANORAMIC (6)  H won without cameras;
 *   DEGENERATE (1)           no model kept min_inliers matches.
 * The choice is made on the matches that are inliers of either model.
 * The inlier matches written are those of the winning model. Pairs are
 * shared among the workers (one epi_emat and one epi_hmat each); pair k of
 * the run is seeded seed + k whatever the worker count, so the rows are
 * those of epipolar.colmap.verify_database.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if EPI_CLI_THREADS
#include <pthread.h>
#endif

#include "colmap_models.h"

/* COLMAP's min_tri_angle, 1 deg: below it a planar pair is a rotation */
#define PANORAMIC_PARALLAX 0.017455064928217585 /* tan(1 deg) */

static void inv3(const double K[9], double Ki[9])
{
    /* upper-triangular camera matrix with K[8] = 1 */
    Ki[0] = 1.0 / K[0];
    Ki[1] = -K[1] / (K[0] * K[4]);
    Ki[2] = (K[1] * K[5] - K[2] * K[4]) / (K[0] * K[4]);
    Ki[3] = 0.0;
    Ki[4] = 1.0 / K[4];
    Ki[5] = -K[5] / K[4];
    Ki[6] = Ki[7] = 0.0;
    Ki[8] = 1.0;
}

static void mul3(const double A[9], const double B[9], double C[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* F = K2^-T E K1^-1, unit Frobenius norm */
static void f_from_e(const double E[9], const double K1[9], const double K2[9], double F[9])
{
    double K1i[9], K2i[9], K2it[9], T[9], s = 0.0;
    int i;
    inv3(K1, K1i);
    inv3(K2, K2i);
    for (i = 0; i < 9; i++)
        K2it[i] = K2i[3 * (i % 3) + i / 3];
    mul3(E, K1i, T);
    mul3(K2it, T, F);
    for (i = 0; i < 9; i++)
        s += F[i] * F[i];
    s = sqrt(s);
    for (i = 0; i < 9; i++)
        F[i] /= s;
}

static size_t count(const unsigned char *mask, size_t n)
{
    size_t i, m = 0;
    for (i = 0; i < n; i++)
        m += mask[i] != 0;
    return m;
}

/* the epipolar model: E when both cameras are calibrated and it keeps
 * min_inliers, else the batch's F; returns its degrees of freedom (0: none) */
static int epipolar_model(epi_emat *emat, const epi_cm_settings *s, const epi_colmap_pair *p, epi_cm_pair *in,
                          epi_colmap_geometry *g, double *sigma)
{
    if (p->im1->calibrated && p->im2->calibrated && epi_emat_set_param(emat, EPI_EMAT_SEED, in->seed) >= 0 &&
        epi_emat_estimate(emat, in->x1, in->x2, in->n, p->im1->K, p->im2->K, g->E) >= 0) {
        double m = 0.0;
        if (epi_emat_get_info(emat, EPI_EMAT_INFO_INLIERS, &m) >= 0 && m >= s->min_inliers &&
            epi_emat_get_info(emat, EPI_EMAT_INFO_SIGMA, sigma) >= 0 &&
            epi_emat_inliers(emat, in->mask, in->n) >= 0) {
            g->has_E = 1;
            f_from_e(g->E, p->im1->K, p->im2->K, g->F);
            g->has_F = 1;
            g->n_inliers = count(in->mask, in->n);
            g->config = EPI_COLMAP_CONFIG_CALIBRATED;
            return 5;
        }
    }
    if (in->f_status >= 0) {
        size_t m = count(in->mask, in->n);
        if (m >= (size_t)s->min_inliers) {
            memcpy(g->F, in->F, sizeof g->F);
            g->has_F = 1;
            g->n_inliers = m;
            g->config = EPI_COLMAP_CONFIG_UNCALIBRATED;
            *sigma = m > 7 ? sqrt(in->f_residual / (double)(m - 7)) : 0.0;
            return 7;
        }
    }
    return 0;
}

/* PLANAR or PANORAMIC for a calibrated pair whose H won: the decomposition
 * on H's inliers */
static int calibrated_h_config(const double H[9], const epi_colmap_pair *p, const epi_cm_pair *in)
{
    double R[18], t[6], nrm[6];
    int nsol = 0, rc;
    size_t i, k = 0, m = count(in->mask, in->n);
    double *a = (double *)malloc(4 * m * sizeof(double) + 1);
    if (a == NULL)
        return EPI_COLMAP_CONFIG_PLANAR_OR_PANORAMIC; /* undecided */
    for (i = 0; i < in->n; i++)
        if (in->mask[i]) {
            memcpy(a + 2 * k, in->x1 + 2 * i, 2 * sizeof(double));
            memcpy(a + 2 * (m + k), in->x2 + 2 * i, 2 * sizeof(double));
            k++;
        }
    rc = epi_hmat_decompose(H, p->im1->K, p->im2->K, a, a + 2 * m, m, R, t, nrm, &nsol);
    free(a);
    if (rc < 0 || nsol < 1)
        return EPI_COLMAP_CONFIG_PANORAMIC; /* a rotation: H ~ K2 R K1^-1 (or no solution in front) */
    return sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) < PANORAMIC_PARALLAX ? EPI_COLMAP_CONFIG_PANORAMIC
                                                                              : EPI_COLMAP_CONFIG_PLANAR;
}

/* Torr's GRIC on the matches that are inliers of either model: the
 * mismatches of neither would count against H more than against F (its
 * robust cap is larger), and a pure rotation with a fifth of mismatches
 * could keep F. Returns the model, -1 when it cannot be decided. */
static int select_model(const epi_cm_pair *in, const unsigned char *hmask, const double F[9], int dof,
                        const double H[9], double sigma)
{
    size_t i, k = 0, u = 0;
    int model = -1;
    double *a;
    for (i = 0; i < in->n; i++)
        u += in->mask[i] || hmask[i];
    a = (double *)malloc(4 * u * sizeof(double) + 1);
    if (a == NULL)
        return -1;
    for (i = 0; i < in->n; i++)
        if (in->mask[i] || hmask[i]) {
            memcpy(a + 2 * k, in->x1 + 2 * i, 2 * sizeof(double));
            memcpy(a + 2 * (u + k), in->x2 + 2 * i, 2 * sizeof(double));
            k++;
        }
    if (epi_model_select(a, a + 2 * u, u, F, dof, H, sigma, &model, NULL) < 0)
        model = -1;
    free(a);
    return model;
}

void epi_cm_verify_pair(epi_cm_worker *w, const epi_cm_settings *s, const epi_colmap_pair *p, epi_cm_pair *in,
                        epi_colmap_geometry *g)
{
    double H[9], sigma = 0.0, h_inl = 0.0;
    int dof;
    unsigned char *hmask;
    memset(g, 0, sizeof *g);
    g->config = EPI_COLMAP_CONFIG_DEGENERATE;
    g->mask = in->mask;
    dof = epipolar_model(w->emat, s, p, in, g, &sigma);
    if (in->n < (size_t)s->min_inliers || epi_hmat_set_param(w->hmat, EPI_HMAT_SEED, in->seed) < 0 ||
        epi_hmat_estimate(w->hmat, in->x1, in->x2, in->n, H) < 0 ||
        epi_hmat_get_info(w->hmat, EPI_HMAT_INFO_INLIERS, &h_inl) < 0 || h_inl < s->min_inliers)
        return;
    hmask = (unsigned char *)malloc(in->n);
    if (hmask == NULL || epi_hmat_inliers(w->hmat, hmask, in->n) < 0) {
        free(hmask);
        return;
    }
    memcpy(g->H, H, sizeof g->H);
    g->has_H = 1;
    if (dof == 0 || (isfinite(sigma) && sigma > 0.0 &&
                     select_model(in, hmask, g->F, dof, H, sigma) == EPI_RECON_MODEL_HOMOGRAPHY)) {
        memcpy(in->mask, hmask, in->n);
        g->n_inliers = count(in->mask, in->n);
        if (p->im1->calibrated && p->im2->calibrated)
            g->config = calibrated_h_config(H, p, in);
        else
            g->config = EPI_COLMAP_CONFIG_PLANAR_OR_PANORAMIC;
    }
    free(hmask);
}

static void worker_free(epi_cm_worker *w)
{
    epi_emat_free(w->emat);
    epi_hmat_free(w->hmat);
    w->emat = NULL;
    w->hmat = NULL;
}

static int worker_init(epi_cm_worker *w, const epi_cm_settings *s, char *err, size_t errlen)
{
    w->emat = epi_emat_create();
    w->hmat = epi_hmat_create();
    if (w->emat == NULL || w->hmat == NULL) {
        snprintf(err, errlen, "out of memory");
    } else if (epi_emat_set_param(w->emat, EPI_EMAT_ROBUST, EPI_EMAT_ROBUST_LO_RANSAC) < 0 ||
               epi_emat_set_param(w->emat, EPI_EMAT_ROBUST_THRESHOLD, s->threshold) < 0) {
        snprintf(err, errlen, "%s", epi_emat_last_message(w->emat));
    } else if (epi_hmat_set_param(w->hmat, EPI_HMAT_ROBUST, EPI_HMAT_ROBUST_LO_RANSAC) < 0 ||
               epi_hmat_set_param(w->hmat, EPI_HMAT_ROBUST_THRESHOLD, s->threshold) < 0 ||
               epi_hmat_set_param(w->hmat, EPI_HMAT_ROBUST_MAX_TRIALS, EPI_CM_H_MAX_TRIALS) < 0) {
        snprintf(err, errlen, "%s", epi_hmat_last_message(w->hmat));
    } else {
        return 0;
    }
    worker_free(w);
    return -1;
}

typedef struct cm_job {
    epi_cm_worker w;
    const epi_cm_settings *s;
    const epi_colmap_pair *pairs;
    epi_cm_pair *in;
    epi_colmap_geometry *g;
    size_t first, count, stride;
} cm_job;

static void *run_job(void *arg)
{
    cm_job *j = (cm_job *)arg;
    size_t k;
    for (k = j->first; k < j->count; k += j->stride)
        epi_cm_verify_pair(&j->w, j->s, &j->pairs[k], &j->in[k], &j->g[k]);
    return NULL;
}

int epi_cm_run(const epi_cm_settings *s, const epi_colmap_pair *pairs, epi_cm_pair *in, size_t count, int threads,
               epi_colmap_geometry *g, char *err, size_t errlen)
{
    cm_job jobs[EPI_CM_MAX_THREADS];
    int t, nt = threads < 1 ? 1 : threads > EPI_CM_MAX_THREADS ? EPI_CM_MAX_THREADS : threads, rc = 0;
#if EPI_CLI_THREADS
    pthread_t tid[EPI_CM_MAX_THREADS];
    int started[EPI_CM_MAX_THREADS] = { 0 };
#else
    nt = 1;
#endif
    for (t = 0; t < nt; t++) {
        memset(&jobs[t], 0, sizeof jobs[t]);
        if (rc == 0 && worker_init(&jobs[t].w, s, err, errlen) < 0)
            rc = -1;
        jobs[t].s = s;
        jobs[t].pairs = pairs;
        jobs[t].in = in;
        jobs[t].g = g;
        jobs[t].first = (size_t)t;
        jobs[t].count = count;
        jobs[t].stride = (size_t)nt;
    }
#if EPI_CLI_THREADS
    for (t = 1; rc == 0 && t < nt; t++)
        started[t] = pthread_create(&tid[t], NULL, run_job, &jobs[t]) == 0;
    if (rc == 0) {
        run_job(&jobs[0]);
        for (t = 1; t < nt; t++)
            if (started[t])
                pthread_join(tid[t], NULL);
            else
                run_job(&jobs[t]); /* no thread: this one does its share */
    }
#else
    if (rc == 0)
        run_job(&jobs[0]);
#endif
    for (t = 0; t < nt; t++)
        worker_free(&jobs[t].w);
    return rc;
}

/* SPDX-License-Identifier: BSD-3-Clause */
/* Scenes and the calls of every public entry point, for the counting-arena
 * tests of tests/check_embedded.c (calls.h). */
#include "calls.h"

#include <math.h>
#include <string.h>

#include "synth.h"

char emb_fail_msg[512];
int emb_fail_count;

#define NMAX EMB_NMAX

double emb_X1[2 * NMAX], emb_X2[2 * NMAX], emb_T1[2 * NMAX], emb_T2[2 * NMAX];
static double P1[2 * NMAX], P2[2 * NMAX], Q1[2 * NMAX], Q2[2 * NMAX], W1[2 * NMAX], W2[2 * NMAX];
static double K1[9], K2[9], Hp[9], Hr[9];
static epi_synth_scene sc;

static double out[9 * NMAX];
static unsigned char mask[NMAX];

static const int e_robust[4] = { EPI_EMAT_ROBUST_NONE, EPI_EMAT_ROBUST_RANSAC, EPI_EMAT_ROBUST_MSAC,
                                 EPI_EMAT_ROBUST_LO_RANSAC };
static const int h_robust[4] = { EPI_HMAT_ROBUST_NONE, EPI_HMAT_ROBUST_RANSAC, EPI_HMAT_ROBUST_MSAC,
                                 EPI_HMAT_ROBUST_LO_RANSAC };

static void project(const double K[9], const double P[3], double *x)
{
    x[0] = K[2] + K[0] * P[0] / P[2];
    x[1] = K[5] + K[4] * P[1] / P[2];
}

static void rotate(const double R[9], const double P[3], double Q[3])
{
    int k;
    for (k = 0; k < 3; k++)
        Q[k] = R[3 * k] * P[0] + R[3 * k + 1] * P[1] + R[3 * k + 2] * P[2];
}

/* A B for 3 x 3 row-major matrices */
static void mul3(const double A[9], const double B[9], double C[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* the inverse of a camera matrix [f 0 cx; 0 f cy; 0 0 1] */
static void kinv(const double K[9], double Ki[9])
{
    memset(Ki, 0, 9 * sizeof(double));
    Ki[0] = Ki[4] = 1.0 / K[0];
    Ki[2] = -K[2] / K[0];
    Ki[5] = -K[5] / K[4];
    Ki[8] = 1.0;
}

static void noisy(epi_synth_rng *r, const double *t, double *x, size_t n)
{
    size_t i;
    for (i = 0; i < 2 * n; i++)
        x[i] = t[i] + 0.5 * epi_synth_gauss(r);
}

void emb_make_scenes(size_t n)
{
    /* the plane Z - 0.5 X + 0.3 Y = 5 in camera 1: m^T P = 1 */
    static const double m[3] = { -0.1, 0.06, 0.2 };
    epi_synth_rng r;
    double A[9], B[9], Ki1[9];
    size_t i;
    int k;
    epi_synth_make(&sc, EPI_SYNTH_RANDOM, 600.0);
    epi_synth_seed(&r, 12345u + n);
    memset(K1, 0, sizeof K1);
    memset(K2, 0, sizeof K2);
    K1[0] = K1[4] = sc.f1;
    K1[2] = sc.pp1[0];
    K1[5] = sc.pp1[1];
    K2[0] = K2[4] = sc.f2;
    K2[2] = sc.pp2[0];
    K2[5] = sc.pp2[1];
    K1[8] = K2[8] = 1.0;
    for (i = 0; i < n; i++) {
        double P[3], Q[3];
        P[0] = 2.0 * epi_synth_uniform(&r) - 1.0;
        P[1] = 2.0 * epi_synth_uniform(&r) - 1.0;
        P[2] = 4.0 + 2.0 * epi_synth_uniform(&r);
        rotate(sc.R, P, Q);
        project(K1, P, emb_T1 + 2 * i);
        project(K1, Q, W2 + 2 * i); /* pure rotation, camera 1's K in both images */
        memcpy(W1 + 2 * i, emb_T1 + 2 * i, 2 * sizeof(double));
        for (k = 0; k < 3; k++)
            Q[k] += sc.t[k];
        project(K2, Q, emb_T2 + 2 * i);
        P[2] = 5.0 + 0.5 * P[0] - 0.3 * P[1]; /* onto the plane */
        project(K1, P, Q1 + 2 * i);
        rotate(sc.R, P, Q);
        for (k = 0; k < 3; k++)
            Q[k] += sc.t[k];
        project(K2, Q, Q2 + 2 * i);
    }
    noisy(&r, emb_T1, emb_X1, n);
    noisy(&r, emb_T2, emb_X2, n);
    noisy(&r, Q1, P1, n);
    noisy(&r, Q2, P2, n);
    for (i = 0; i < n; i += 10) { /* 10% outliers for the robust methods */
        emb_X2[2 * i] += 37.0;
        emb_X2[2 * i + 1] -= 23.0;
        P2[2 * i] -= 41.0;
        P2[2 * i + 1] += 19.0;
    }
    /* H = K2 (R + t m^T) K1^-1 of the plane; K1 R K1^-1 of the rotation */
    for (i = 0; i < 9; i++)
        A[i] = sc.R[i] + sc.t[i / 3] * m[i % 3];
    kinv(K1, Ki1);
    mul3(K2, A, B);
    mul3(B, Ki1, Hp);
    mul3(K1, sc.R, B);
    mul3(B, Ki1, Hr);
}

/* ------------------------------------------------------------ fmat, recon */

void emb_fmat_calls(epi_fmat *e, size_t n, int method, int robust)
{
    double F[9], v, lo, hi, cov[81];
    const char *name, *doc;
    int key, kind;
    epi_status st;
    OK(epi_fmat_set_param(e, EPI_FMAT_METHOD, method));
    OK(epi_fmat_set_param(e, EPI_FMAT_ROBUST, robust));
    OK(epi_fmat_get_param(e, EPI_FMAT_METHOD, &v));
    OK(epi_fmat_param_bounds(EPI_FMAT_METHOD, &lo, &hi));
    OK(epi_fmat_param_key(epi_fmat_param_count() - 1, &key));
    OK(epi_fmat_param_info(EPI_FMAT_METHOD, &name, &kind, &v, &lo, &hi, &doc));
    OK(epi_fmat_param_choice(EPI_FMAT_METHOD, 0, &name, &v, &doc));
    st = epi_fmat_estimate(e, robust ? emb_X1 : emb_T1, robust ? emb_X2 : emb_T2, n, F);
    REQUIRE(st >= 0, "method %d robust %d n %zu: %s", method, robust, n, epi_fmat_last_message(e));
    OK(epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, &v));
    OK(epi_fmat_covariance(e, cov));
    OK(epi_fmat_inliers(e, mask, n));
    (void)epi_fmat_last_message(e);
}

void emb_recon_calls(epi_recon *r, size_t n, int focal, int fmethod)
{
    double v, lo, hi, pp1[2], pp2[2], F[9], R[9], t[3];
    static const double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, z[3] = { 0, 0, 0 };
    const char *name, *doc;
    int key, kind;
    epi_status st;
    OK(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, focal));
    OK(epi_recon_set_param(r, EPI_RECON_FMAT_METHOD, fmethod));
    OK(epi_recon_set_param(r, EPI_RECON_F1, sc.f1));
    OK(epi_recon_set_param(r, EPI_RECON_F2, sc.f2));
    OK(epi_recon_get_param(r, EPI_RECON_FOCAL_METHOD, &v));
    OK(epi_recon_param_bounds(EPI_RECON_FOCAL_METHOD, &lo, &hi));
    OK(epi_recon_param_key(epi_recon_param_count() - 1, &key));
    OK(epi_recon_param_info(EPI_RECON_FOCAL_METHOD, &name, &kind, &v, &lo, &hi, &doc));
    OK(epi_recon_param_choice(EPI_RECON_FOCAL_METHOD, 0, &name, &v, &doc));
    OK(epi_recon_set_image_size(r, 600, 600));
    OK(epi_recon_set_principal_points(r, sc.pp1, sc.pp2));
    OK(epi_recon_get_principal_points(r, pp1, pp2));
    OK(epi_recon_set_world_frame(r, I, z));
    st = epi_recon_run(r, emb_T1, emb_T2, n);
    REQUIRE(st >= 0, "recon focal %d F %d n %zu: %s", focal, fmethod, n, epi_recon_last_message(r));
    OK(epi_recon_get_info(r, EPI_RECON_INFO_F1, &v));
    OK(epi_recon_fundamental(r, F));
    OK(epi_recon_pose(r, R, t));
    OK(epi_recon_points(r, out, n));
    OK(epi_recon_corrected_points(r, out, out + 2 * n, n));
    OK(epi_recon_errors(r, out, n));
    OK(epi_recon_in_front(r, mask, n));
    (void)epi_recon_last_message(r);
}

/* robust reconstruction (it allocates its search buffers and handles per
 * run: not part of the steady state), with known focal lengths (5-point)
 * and without (7-point), on the scene with outliers, model selection on */
void emb_recon_robust_calls(epi_recon *r, size_t n)
{
    int known;
    epi_status st;
    if (n < 50)
        return; /* no consensus to find among a handful of points with outliers */
    OK(epi_recon_set_param(r, EPI_RECON_ROBUST, EPI_RECON_ROBUST_LO_RANSAC));
    OK(epi_recon_set_param(r, EPI_RECON_ROBUST_MAX_TRIALS, 200));
    for (known = 0; known < 2; known++) {
        OK(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, known ? EPI_FOCAL_KNOWN : EPI_FOCAL_FIXED));
        st = epi_recon_run(r, emb_X1, emb_X2, n);
        REQUIRE(st >= 0, "robust recon known %d n %zu: %s", known, n, epi_recon_last_message(r));
        OK(epi_recon_inliers(r, mask, n));
    }
    OK(epi_recon_set_param(r, EPI_RECON_ROBUST, EPI_RECON_ROBUST_NONE));
}

/* ------------------------------------------------------------ emat, hmat */

void emb_emat_calls(epi_emat *e, size_t n, int robust)
{
    double E[9], R[9], t[3], cov[36], v, lo, hi;
    const char *name, *doc;
    int key, kind;
    epi_status st;
    /* 8 points: the true ones (no consensus to find among 8 with outliers) */
    const int noisy_pts = n >= 50;
    OK(epi_emat_set_param(e, EPI_EMAT_ROBUST, robust));
    OK(epi_emat_get_param(e, EPI_EMAT_ROBUST, &v));
    OK(epi_emat_param_bounds(EPI_EMAT_ROBUST_THRESHOLD, &lo, &hi));
    OK(epi_emat_param_key(epi_emat_param_count() - 1, &key));
    OK(epi_emat_param_info(EPI_EMAT_ROBUST, &name, &kind, &v, &lo, &hi, &doc));
    OK(epi_emat_param_choice(EPI_EMAT_ROBUST, 0, &name, &v, &doc));
    st = epi_emat_estimate(e, noisy_pts ? emb_X1 : emb_T1, noisy_pts ? emb_X2 : emb_T2, n, K1, K2, E);
    REQUIRE(st >= 0, "emat robust %d n %zu: %s", robust, n, epi_emat_last_message(e));
    OK(epi_emat_pose(e, R, t));
    OK(epi_emat_inliers(e, mask, n));
    st = epi_emat_covariance(e, cov);
    REQUIRE(st == EPI_OK || st == EPI_E_NO_RESULT, "emat covariance: %d", st);
    OK(epi_emat_get_info(e, EPI_EMAT_INFO_RESIDUAL, &v));
    (void)epi_emat_last_message(e);
}

void emb_hmat_calls(epi_hmat *h, size_t n, int method, int robust)
{
    double H[9], cov[81], v, lo, hi;
    const char *name, *doc;
    int key, kind;
    epi_status st;
    const int noisy_pts = n >= 50; /* 8 points: the true ones, as for E */
    OK(epi_hmat_set_param(h, EPI_HMAT_METHOD, method));
    OK(epi_hmat_set_param(h, EPI_HMAT_ROBUST, robust));
    OK(epi_hmat_get_param(h, EPI_HMAT_METHOD, &v));
    OK(epi_hmat_param_bounds(EPI_HMAT_METHOD, &lo, &hi));
    OK(epi_hmat_param_key(epi_hmat_param_count() - 1, &key));
    OK(epi_hmat_param_info(EPI_HMAT_METHOD, &name, &kind, &v, &lo, &hi, &doc));
    OK(epi_hmat_param_choice(EPI_HMAT_METHOD, 0, &name, &v, &doc));
    st = epi_hmat_estimate(h, noisy_pts ? P1 : Q1, noisy_pts ? P2 : Q2, n, H);
    REQUIRE(st >= 0, "hmat method %d robust %d n %zu: %s", method, robust, n, epi_hmat_last_message(h));
    OK(epi_hmat_get_info(h, EPI_HMAT_INFO_RESIDUAL, &v));
    OK(epi_hmat_covariance(h, cov));
    OK(epi_hmat_inliers(h, mask, n));
    (void)epi_hmat_last_message(h);
}

/* ------------------------------------------------------------ without a handle */

void emb_utility_calls(size_t n)
{
    double f[2] = { sc.f1, sc.f2 }, fe, sd, R[9], t[3], E, y[20], Rs[18], ts[6], ns[6];
    int count;
    size_t i;
    OK(epi_kcr_bound(emb_T1, emb_T2, n, sc.F, 0.5, out));
    OK(epi_sampson_errors(sc.F, emb_X1, emb_X2, n, out));
    OK(epi_seven_point(emb_T1, emb_T2, out, &count));
    (void)epi_focal_free(sc.F, sc.pp1, sc.pp2, NULL, out, NULL);
    (void)epi_focal_equalised(sc.F, sc.pp1, sc.pp2, NULL, &fe, &sd);
    (void)epi_focal_fixed(sc.F, sc.pp1, sc.pp2, NULL, &fe, &sd);
    OK(epi_motion_from_fmat(sc.F, f, sc.pp1, sc.pp2, emb_T1, emb_T2, n, R, t));
    NONNEG(epi_triangulate_optimal(sc.F, emb_X1, emb_X2, n, out, out + 2 * n, out + 4 * n, &E));
    NONNEG(epi_triangulate_points(sc.R, sc.t, f, sc.pp1, sc.pp2, emb_T1, emb_T2, n, out, mask));
    OK(epi_fundamental_from_pose(sc.R, sc.t, f, sc.pp1, sc.pp2, out));
    for (i = 0; i < 5; i++) { /* normalised coordinates of five true points */
        y[2 * i] = (emb_T1[2 * i] - K1[2]) / K1[0];
        y[2 * i + 1] = (emb_T1[2 * i + 1] - K1[5]) / K1[4];
        y[10 + 2 * i] = (emb_T2[2 * i] - K2[2]) / K2[0];
        y[10 + 2 * i + 1] = (emb_T2[2 * i + 1] - K2[5]) / K2[4];
    }
    OK(epi_five_point(y, y + 10, out, &count));
    OK(epi_emat_kcr_bound(emb_T1, emb_T2, n, K1, K2, sc.R, sc.t, 0.5, out));
    OK(epi_hmat_kcr_bound(Q1, Q2, n, Hp, 0.5, out));
    OK(epi_hmat_decompose(Hp, K1, K2, Q1, Q2, n, Rs, ts, ns, &count));
    OK(epi_hmat_rotation(Hr, K1, K1, R));
    NONNEG(epi_hmat_fit_rotation(W1, W2, n, K1, K1, R));
    NONNEG(epi_hmat_rotation_focal(W1, W2, n, sc.pp1, &fe, &sd, R));
    (void)epi_status_message(EPI_E_NO_MEMORY);
    (void)epi_status_name(EPI_E_NO_MEMORY);
    (void)epi_version_string();
    (void)epi_version_number();
}

/* ------------------------------------------------------------ every setting */

void emb_fmat_all(epi_fmat *e, size_t n)
{
    int method, robust;
    for (robust = 0; robust <= EPI_FMAT_ROBUST_LO_RANSAC; robust++)
        for (method = 0; method <= EPI_FMAT_METHOD_GOLD_STANDARD; method++) {
            if (n > 100 && method != EPI_FMAT_METHOD_EFNS && method != EPI_FMAT_METHOD_GOLD_STANDARD)
                continue;
            if (n < 50 && robust != 0) /* 8 points with outliers: no consensus to find */
                continue;
            emb_fmat_calls(e, n, method, robust);
        }
}

void emb_recon_all(epi_recon *r, size_t n)
{
    int focal;
    for (focal = 0; focal <= EPI_FOCAL_KNOWN; focal++)
        emb_recon_calls(r, n, focal,
                        focal == EPI_FOCAL_FREE ? EPI_FMAT_METHOD_EFNS : EPI_FMAT_METHOD_GOLD_STANDARD);
}

void emb_emat_all(epi_emat *e, size_t n)
{
    int k;
    for (k = 0; k < 4; k++)
        emb_emat_calls(e, n, e_robust[k]);
}

void emb_hmat_all(epi_hmat *h, size_t n)
{
    int method, k;
    for (k = 0; k < 4; k++)
        for (method = EPI_HMAT_METHOD_DLT; method <= EPI_HMAT_METHOD_GOLD_STANDARD; method++)
            emb_hmat_calls(h, n, method, h_robust[k]);
}

/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: epi_emat_estimate, the calls that read its results, and
 * epi_five_point.
 *
 * Input layout (fuzz_input.h): choices from the tail, in this order:
 *   robust 0..3 (none, ransac, msac, lo_ransac), threshold index 0..3,
 *   drop_behind 0..1, camera mode 0..1 (0: two fixed valid K, 1: raw
 *   doubles from the payload), call shape 0..7 (normal, n = 4, NULL K,
 *   aliasing E_out);
 * the payload (front): K1, K2 (18 raw doubles, mode 1 only), then
 *   correspondences x1 y1 x2 y2 as raw doubles, at most 256.
 * Caps for throughput: ROBUST_MAX_TRIALS 200, MAX_ITER 50.
 *
 * Properties:
 *   - every status is one epi_emat_estimate documents;
 *   - on failure E_out is untouched and no result can be read;
 *   - on success E is finite, unit norm, det ~ 0, sign-fixed; R is a
 *     rotation, |t| = 1; the mask agrees with INFO_INLIERS; the
 *     covariance, when there is one, is finite and symmetric;
 *   - a fresh handle with the same parameters gives bit-identical E;
 *   - epi_five_point on the first five pairs: a documented status, finite
 *     solutions.
 */
#include "fuzz_input.h"

#define MAXN 256

static const epi_status estimate_statuses[] = {
    EPI_OK, EPI_W_UNREFINED, EPI_W_NOT_CONVERGED, EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW,
    EPI_E_NONFINITE, EPI_E_INVALID_CAMERA, EPI_E_ALIASING, EPI_E_DEGENERATE, EPI_E_NUMERICAL, EPI_E_NO_MEMORY
};
static const epi_status five_statuses[] = { EPI_OK, EPI_E_NONFINITE, EPI_E_DEGENERATE, EPI_E_NUMERICAL };

static const double Kfix1[9] = { 800.0, 1.0, 320.0, 0.0, 780.0, 240.0, 0.0, 0.0, 1.0 };
static const double Kfix2[9] = { 700.0, 0.0, 300.0, 0.0, 710.0, 250.0, 0.0, 0.0, 1.0 };
static const double thresholds[4] = { 1.0, 0.01, 3.0, 1000.0 };
static const int kinds[4] = { EPI_EMAT_ROBUST_NONE, EPI_EMAT_ROBUST_RANSAC, EPI_EMAT_ROBUST_MSAC,
                              EPI_EMAT_ROBUST_LO_RANSAC };

static epi_emat *make(int kind, double thr, int drop)
{
    epi_emat *h = epi_emat_create();
    EPI_FZ_ASSERT(h != NULL, "create");
    EPI_FZ_ASSERT(epi_emat_set_param(h, EPI_EMAT_ROBUST, kind) == EPI_OK, "robust");
    EPI_FZ_ASSERT(epi_emat_set_param(h, EPI_EMAT_ROBUST_THRESHOLD, thr) == EPI_OK, "threshold");
    EPI_FZ_ASSERT(epi_emat_set_param(h, EPI_EMAT_DROP_BEHIND, drop) == EPI_OK, "drop");
    EPI_FZ_ASSERT(epi_emat_set_param(h, EPI_EMAT_ROBUST_MAX_TRIALS, 200) == EPI_OK, "trials");
    EPI_FZ_ASSERT(epi_emat_set_param(h, EPI_EMAT_MAX_ITER, 50) == EPI_OK, "iter");
    return h;
}

static void check_success(epi_emat *h, const double E[9], size_t n)
{
    static unsigned char mask[MAXN];
    double R[9], t[3], RRt[9], v, cov[36];
    size_t i, m = 0;
    int a, b, k;
    epi_fz_check_F(E);
    EPI_FZ_ASSERT(epi_emat_pose(h, R, t) == EPI_OK, "pose");
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            RRt[3 * a + b] = 0.0;
            for (k = 0; k < 3; k++)
                RRt[3 * a + b] += R[3 * a + k] * R[3 * b + k];
            EPI_FZ_ASSERT(fabs(RRt[3 * a + b] - (a == b)) < 1e-9, "R R^T - I = %g", RRt[3 * a + b] - (a == b));
        }
    EPI_FZ_ASSERT(fabs(sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) - 1.0) < 1e-12, "|t| != 1");
    EPI_FZ_ASSERT(epi_emat_inliers(h, mask, n) == EPI_OK, "inliers");
    for (i = 0; i < n; i++)
        m += mask[i] != 0;
    EPI_FZ_ASSERT(epi_emat_get_info(h, EPI_EMAT_INFO_INLIERS, &v) == EPI_OK && v == (double)m,
                  "INFO_INLIERS %g, mask %zu", v, m);
    for (k = EPI_EMAT_INFO_RESIDUAL; k <= EPI_EMAT_INFO_REPROJECTION; k++)
        EPI_FZ_ASSERT(epi_emat_get_info(h, (epi_emat_info)k, &v) == EPI_OK && isfinite(v), "info %d", k);
    if (epi_emat_covariance(h, cov) == EPI_OK) {
        EPI_FZ_ASSERT(epi_fz_all_finite(cov, 36), "covariance not finite");
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++)
                EPI_FZ_ASSERT(cov[6 * a + b] == cov[6 * b + a], "covariance not symmetric");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static double x1[2 * MAXN], x2[2 * MAXN];
    double K1[9], K2[9], E[9], E2[9], Ef[90];
    epi_fz p;
    epi_emat *h, *g;
    int kind, drop, cam, shape, count = 0, i;
    double thr;
    size_t n = 0, call_n;
    epi_status st, st2;

    epi_fz_init(&p, data, size);
    kind = kinds[epi_fz_range(&p, 0, 3)];
    thr = thresholds[epi_fz_range(&p, 0, 3)];
    drop = (int)epi_fz_range(&p, 0, 1);
    cam = (int)epi_fz_range(&p, 0, 1);
    shape = (int)epi_fz_range(&p, 0, 7);
    if (cam == 1) {
        for (i = 0; i < 9; i++)
            K1[i] = epi_fz_front_double(&p);
        for (i = 0; i < 9; i++)
            K2[i] = epi_fz_front_double(&p);
    } else {
        memcpy(K1, Kfix1, sizeof K1);
        memcpy(K2, Kfix2, sizeof K2);
    }
    while (p.size >= 32 && n < MAXN) {
        x1[2 * n] = epi_fz_front_double(&p);
        x1[2 * n + 1] = epi_fz_front_double(&p);
        x2[2 * n] = epi_fz_front_double(&p);
        x2[2 * n + 1] = epi_fz_front_double(&p);
        n++;
    }
    if (n >= 5) {
        st = epi_five_point(x1, x2, Ef, &count);
        EPI_FZ_ASSERT(epi_fz_status_in(st, five_statuses, EPI_FZ_COUNT(five_statuses)), "five_point %d", st);
        if (st == EPI_OK) {
            EPI_FZ_ASSERT(count >= 0 && count <= 10, "count %d", count);
            EPI_FZ_ASSERT(epi_fz_all_finite(Ef, 9 * (size_t)count), "five_point E not finite");
        }
    }
    h = make(kind, thr, drop);
    epi_fz_fill(E, 9);
    call_n = shape == 1 ? 4 : n;
    if (shape == 2)
        st = epi_emat_estimate(h, x1, x2, call_n, NULL, K2, E);
    else if (shape == 3 && n > 3)
        st = epi_emat_estimate(h, x1, x2, call_n, K1, K2, x2 + 2);
    else
        st = epi_emat_estimate(h, x1, x2, call_n, K1, K2, E);
    EPI_FZ_ASSERT(epi_fz_status_in(st, estimate_statuses, EPI_FZ_COUNT(estimate_statuses)), "status %d", st);
    EPI_FZ_ASSERT(epi_fz_message_ok(epi_emat_last_message(h)), "message");
    if (st < 0 || shape == 3) {
        double R[9], t[3];
        if (shape != 3)
            EPI_FZ_ASSERT(epi_fz_untouched(E, 9), "E_out written on failure %d", st);
        if (st < 0)
            EPI_FZ_ASSERT(epi_emat_pose(h, R, t) == EPI_E_NO_RESULT, "a result after failure");
    } else {
        check_success(h, E, call_n);
        g = make(kind, thr, drop);
        st2 = epi_emat_estimate(g, x1, x2, call_n, K1, K2, E2);
        EPI_FZ_ASSERT(st2 == st && epi_fz_same_bits(E, E2, 9), "not deterministic: %d %d", st, st2);
        epi_emat_free(g);
    }
    epi_emat_free(h);
    return 0;
}

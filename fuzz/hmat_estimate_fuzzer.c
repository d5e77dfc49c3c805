/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: epi_hmat_estimate, the calls that read its results, and the
 * motion from the H it returns (epi_hmat_decompose, epi_hmat_rotation,
 * epi_hmat_fit_rotation, epi_hmat_rotation_focal), and the choice between
 * it and an F compatible with it (epi_model_select).
 *
 * Input layout (fuzz_input.h): choices from the tail, in this order:
 *   method 0..2, robust 0..3 (none, RANSAC, MSAC, LO-RANSAC), payload mode
 *   0..2, max_iter 1..64, call shape 0..7 (normal, short n, huge n, NULL
 *   handle, NULL x1, H_out inside x1, n = 4, a NaN parameter);
 * the rest (the front) is the payload: correspondences x1 y1 x2 y2 as
 *   mode 0: raw doubles, mode 1: int16 fixed point (300 + v / 16 px),
 *   mode 2: float32; at most 256 of them. ROBUST_MAX_TRIALS <= 200.
 *
 * Properties: every status is one the header documents; on failure H_out
 * and the inputs are untouched and no result can be read; on success H is
 * finite, unit-norm, sign-fixed, every info value finite, the covariance
 * finite and symmetric, the mask agrees with INFO_INLIERS; a second handle
 * gives bit-identical results; the motion functions return documented
 * statuses and finite rotations.
 */
#include "fuzz_input.h"

#define EPI_FZ_HMAX_N 256

static const epi_status estimate_statuses[] = { EPI_OK, EPI_W_NOT_CONVERGED, EPI_E_INVALID_ARG,
                                                EPI_E_TOO_FEW_POINTS, EPI_E_OVERFLOW, EPI_E_NONFINITE,
                                                EPI_E_ALIASING, EPI_E_DEGENERATE, EPI_E_NUMERICAL,
                                                EPI_E_NO_MEMORY };
static const epi_status motion_statuses[] = { EPI_OK, EPI_W_NOT_CONVERGED, EPI_E_INVALID_ARG, EPI_E_INVALID_CAMERA,
                                              EPI_E_NONFINITE, EPI_E_OVERFLOW, EPI_E_ALIASING, EPI_E_DEGENERATE,
                                              EPI_E_NUMERICAL, EPI_E_TOO_FEW_POINTS };

static const int info_keys[] = { EPI_HMAT_INFO_RESIDUAL, EPI_HMAT_INFO_SIGMA, EPI_HMAT_INFO_ITERATIONS,
                                 EPI_HMAT_INFO_CONVERGED, EPI_HMAT_INFO_METHOD_USED, EPI_HMAT_INFO_N,
                                 EPI_HMAT_INFO_F0, EPI_HMAT_INFO_INLIERS, EPI_HMAT_INFO_TRIALS };

typedef struct hrun {
    epi_status st;
    double H[9], info[9], cov[81];
} hrun;

static epi_hmat *configure(int method, int robust, int max_iter)
{
    epi_hmat *e = epi_hmat_create();
    if (e == NULL)
        return NULL;
    EPI_FZ_ASSERT(epi_hmat_set_param(e, EPI_HMAT_METHOD, method) == EPI_OK, "method %d", method);
    EPI_FZ_ASSERT(epi_hmat_set_param(e, EPI_HMAT_ROBUST, robust) == EPI_OK, "robust %d", robust);
    EPI_FZ_ASSERT(epi_hmat_set_param(e, EPI_HMAT_MAX_ITER, max_iter) == EPI_OK, "max_iter %d", max_iter);
    EPI_FZ_ASSERT(epi_hmat_set_param(e, EPI_HMAT_ROBUST_MAX_TRIALS, 200) == EPI_OK, "trials");
    return e;
}

static void check_result(epi_hmat *e, hrun *r, size_t n)
{
    static unsigned char mask[EPI_FZ_HMAX_N];
    double nrm = 0.0, big = 0.0, v;
    size_t k, c = 0;
    EPI_FZ_ASSERT(epi_fz_all_finite(r->H, 9), "H has a non-finite entry");
    for (k = 0; k < 9; k++) {
        nrm += r->H[k] * r->H[k];
        if (fabs(r->H[k]) > fabs(big))
            big = r->H[k];
    }
    EPI_FZ_ASSERT(fabs(sqrt(nrm) - 1.0) <= 1e-12, "|H| = %.17g", sqrt(nrm));
    EPI_FZ_ASSERT(big > 0.0, "largest entry of H %.17g is not positive", big);
    for (k = 0; k < EPI_FZ_COUNT(info_keys); k++) {
        EPI_FZ_ASSERT(epi_hmat_get_info(e, (epi_hmat_info)info_keys[k], &r->info[k]) == EPI_OK, "info %d",
                      info_keys[k]);
        EPI_FZ_ASSERT(isfinite(r->info[k]), "info %d = %g", info_keys[k], r->info[k]);
    }
    EPI_FZ_ASSERT(r->info[0] >= 0.0, "residual %g", r->info[0]);
    EPI_FZ_ASSERT(epi_hmat_covariance(e, r->cov) == EPI_OK, "covariance");
    EPI_FZ_ASSERT(epi_fz_all_finite(r->cov, 81), "covariance not finite");
    for (k = 0; k < 81; k++)
        EPI_FZ_ASSERT(r->cov[k] == r->cov[9 * (k % 9) + k / 9], "covariance not symmetric");
    EPI_FZ_ASSERT(epi_hmat_inliers(e, mask, n) == EPI_OK, "inliers");
    for (k = 0; k < n; k++)
        c += mask[k] != 0;
    EPI_FZ_ASSERT((double)c == r->info[7], "mask %lu, INFO_INLIERS %g", (unsigned long)c, r->info[7]);
    (void)v;
}

static void motion(const double H[9], const double *x1, const double *x2, size_t n)
{
    static const double K[9] = { 600, 0, 300, 0, 600, 300, 0, 0, 1 }, pp[2] = { 300, 300 };
    double R[18], t[6], nv[6], f, sd;
    int count, k;
    epi_status st = epi_hmat_decompose(H, K, K, x1, x2, n, R, t, nv, &count);
    EPI_FZ_ASSERT(epi_fz_status_in(st, motion_statuses, EPI_FZ_COUNT(motion_statuses)), "decompose %d", st);
    if (st >= 0) {
        EPI_FZ_ASSERT(count == 1 || count == 2, "count %d", count);
        EPI_FZ_ASSERT(epi_fz_all_finite(R, 18) && epi_fz_all_finite(t, 6) && epi_fz_all_finite(nv, 6),
                      "decomposition not finite");
    }
    st = epi_hmat_rotation(H, K, K, R);
    EPI_FZ_ASSERT(epi_fz_status_in(st, motion_statuses, EPI_FZ_COUNT(motion_statuses)), "rotation %d", st);
    if (st >= 0)
        EPI_FZ_ASSERT(epi_fz_all_finite(R, 9), "rotation not finite");
    st = epi_hmat_fit_rotation(x1, x2, n, K, K, R);
    EPI_FZ_ASSERT(epi_fz_status_in(st, motion_statuses, EPI_FZ_COUNT(motion_statuses)), "fit_rotation %d", st);
    if (st >= 0)
        for (k = 0; k < 9; k++)
            EPI_FZ_ASSERT(isfinite(R[k]) && fabs(R[k]) <= 1.0 + 1e-9, "fit_rotation R[%d] = %g", k, R[k]);
    st = epi_hmat_rotation_focal(x1, x2, n, pp, &f, &sd, R);
    EPI_FZ_ASSERT(epi_fz_status_in(st, motion_statuses, EPI_FZ_COUNT(motion_statuses)), "rotation_focal %d", st);
    if (st >= 0)
        EPI_FZ_ASSERT(f > 0.0 && isfinite(f) && sd >= 0.0 && isfinite(sd), "f %g sd %g", f, sd);
    {
        /* F = [e]x H is compatible with H for any epipole e */
        const double e[3] = { 0.3, -0.2, 1.0 };
        double F[9], g[2];
        int model = -1;
        for (k = 0; k < 3; k++) {
            F[k] = -e[2] * H[3 + k] + e[1] * H[6 + k];
            F[3 + k] = e[2] * H[k] - e[0] * H[6 + k];
            F[6 + k] = -e[1] * H[k] + e[0] * H[3 + k];
        }
        st = epi_model_select(x1, x2, n, F, 7, H, 1.0, &model, g);
        EPI_FZ_ASSERT(epi_fz_status_in(st, motion_statuses, EPI_FZ_COUNT(motion_statuses)) && st <= 0,
                      "model_select %d", st);
        if (st == EPI_OK)
            EPI_FZ_ASSERT((model == EPI_RECON_MODEL_FUNDAMENTAL || model == EPI_RECON_MODEL_HOMOGRAPHY) &&
                              isfinite(g[0]) && isfinite(g[1]),
                          "model %d gric %g %g", model, g[0], g[1]);
        else
            EPI_FZ_ASSERT(model == -1, "model_out written on failure");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const int robust_values[4] = { EPI_HMAT_ROBUST_NONE, EPI_HMAT_ROBUST_RANSAC, EPI_HMAT_ROBUST_MSAC,
                                          EPI_HMAT_ROBUST_LO_RANSAC };
    static double pool[4 * EPI_FZ_HMAX_N + 16], x1c[2 * EPI_FZ_HMAX_N], x2c[2 * EPI_FZ_HMAX_N];
    double *x1 = pool, *x2 = pool + 2 * EPI_FZ_HMAX_N, *Hp;
    hrun r1, r2;
    epi_hmat *e, *e2;
    epi_fz p;
    int method, robust, mode, max_iter, shape;
    size_t n = 0, call_n;
    epi_fz_init(&p, data, size);
    method = (int)epi_fz_range(&p, 0, 2);
    robust = robust_values[epi_fz_range(&p, 0, 3)];
    mode = (int)epi_fz_range(&p, 0, 2);
    max_iter = (int)epi_fz_range(&p, 1, 64);
    shape = (int)epi_fz_range(&p, 0, 7);
    while (n < EPI_FZ_HMAX_N && p.size >= (mode == 0 ? 32u : mode == 1 ? 8u : 16u)) {
        double v[4];
        int k;
        for (k = 0; k < 4; k++) {
            if (mode == 0) {
                v[k] = epi_fz_front_double(&p);
            } else if (mode == 1) {
                int16_t q;
                memcpy(&q, p.data, 2);
                p.data += 2;
                p.size -= 2;
                v[k] = 300.0 + q / 16.0;
            } else {
                float q;
                memcpy(&q, p.data, 4);
                p.data += 4;
                p.size -= 4;
                v[k] = q;
            }
        }
        x1[2 * n] = v[0];
        x1[2 * n + 1] = v[1];
        x2[2 * n] = v[2];
        x2[2 * n + 1] = v[3];
        n++;
    }
    memcpy(x1c, x1, sizeof x1c);
    memcpy(x2c, x2, sizeof x2c);
    e = configure(method, robust, max_iter);
    if (e == NULL)
        return 0;
    epi_fz_fill(r1.H, 9);
    Hp = r1.H;
    call_n = n;
    switch (shape) {
    case 1: call_n = n > 0 ? n - 1 : 0; break;
    case 2: call_n = (size_t)-1 / 3; break;
    case 5: Hp = x1 + (n > 0 ? 1 : 0); break;
    case 6: call_n = n < 4 ? n : 4; break;
    case 7: EPI_FZ_ASSERT(epi_hmat_set_param(e, EPI_HMAT_TOL, NAN) == EPI_E_INVALID_ARG, "NaN accepted"); break;
    default: break;
    }
    r1.st = epi_hmat_estimate(shape == 3 ? NULL : e, shape == 4 ? NULL : x1, x2, call_n, Hp);
    EPI_FZ_ASSERT(epi_fz_status_in(r1.st, estimate_statuses, EPI_FZ_COUNT(estimate_statuses)), "status %d",
                  r1.st);
    EPI_FZ_ASSERT(epi_fz_message_ok(epi_hmat_last_message(e)), "message");
    if (Hp != r1.H) { /* aliasing must be refused before anything is written */
        EPI_FZ_ASSERT(r1.st < 0, "aliasing accepted: %d", r1.st);
    }
    EPI_FZ_ASSERT(epi_fz_same_bits(x1, x1c, 2 * n) && epi_fz_same_bits(x2, x2c, 2 * n), "input changed");
    if (r1.st < 0 || shape == 3) {
        double v;
        EPI_FZ_ASSERT(Hp != r1.H || epi_fz_untouched(r1.H, 9), "H written on failure");
        if (shape != 3)
            EPI_FZ_ASSERT(epi_hmat_get_info(e, EPI_HMAT_INFO_RESIDUAL, &v) == EPI_E_NO_RESULT, "result after failure");
        epi_hmat_free(e);
        return 0;
    }
    check_result(e, &r1, call_n);
    e2 = configure(method, robust, max_iter);
    if (e2 != NULL) {
        r2.st = epi_hmat_estimate(e2, x1, x2, call_n, r2.H);
        EPI_FZ_ASSERT(r2.st == r1.st, "status %d then %d", r1.st, r2.st);
        check_result(e2, &r2, call_n);
        EPI_FZ_ASSERT(epi_fz_same_bits(r1.H, r2.H, 9) && epi_fz_same_bits(r1.info, r2.info, 9) &&
                          epi_fz_same_bits(r1.cov, r2.cov, 81),
                      "results differ between two handles");
        epi_hmat_free(e2);
    }
    if (call_n <= 64) /* the motion functions cost O(n) each; a few suffice */
        motion(r1.H, x1, x2, call_n);
    epi_hmat_free(e);
    return 0;
}

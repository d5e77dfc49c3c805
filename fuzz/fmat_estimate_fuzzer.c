/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target: epi_fmat_estimate and the calls that read its results.
 *
 * Input layout (fuzz_input.h): choices from the tail, in this order:
 *   method 0..8, init 0..2, solver 0..2, payload mode 0..2,
 *   up to 3 extra parameters (index into the parameter query, fuzz/param_query.h, how 0..2:
 *   inside the bounds / at or just outside a bound / raw double, value),
 *   call shape 0..15 (normal, short n, huge n, NULL arguments, aliasing);
 * the rest (the front) is the payload: correspondences x1 y1 x2 y2 as
 *   mode 0: raw doubles (NaN, Inf, denormals, huge values included),
 *   mode 1: int16 fixed point (300 + v / 16 px),
 *   mode 2: float32,
 * at most 512 of them.
 *
 * Cost caps (for throughput only, see below): MAX_ITER <= 200, and for the
 * Gold Standard and HYBRID <= sqrt(3e5 / n); ROBUST_MAX_TRIALS <= 300.
 *
 * Properties (not only "no crash"):
 *   - every status is one this function documents;
 *   - on failure F_out is untouched, no result can be read, and the
 *     inputs are untouched;
 *   - on success F is finite, unit-norm, rank 2 (det ~ 0), sign-fixed;
 *     every info value is finite and within its documented range;
 *     ITERATIONS <= MAX_ITER, TRIALS <= ROBUST_MAX_TRIALS; a
 *     non-converged run is a warning, never OK; the inlier mask agrees
 *     with INFO_INLIERS; the covariance (if computable) is finite and
 *     symmetric; the Sampson errors of F are finite and non-negative;
 *   - a second, fresh handle with the same parameters gives bit-identical
 *     status, F and info values.
 */
#include "fuzz_input.h"
#include "param_query.h"

#define EPI_FZ_MAX_N 512
/* keep single inputs fast: a long iteration limit only repeats the loop */
#define EPI_FZ_MAX_ITER_CAP 200
/* The Gold Standard nests its fallback chain (PGN, optimal correction,
 * LM7: each up to MAX_ITER) inside up to MAX_ITER outer iterations, so its
 * worst case is O(MAX_ITER^2 n): on non-converging data with n = 440 and the
 * default 100 that is 40 s under ASan. For throughput, GOLD_STANDARD and
 * HYBRID runs get MAX_ITER <= sqrt(EPI_FZ_GS_BUDGET / n) (54 for n = 100). */
#define EPI_FZ_GS_BUDGET 300000.0
#define EPI_FZ_MAX_TRIALS_CAP 300

static const epi_status estimate_statuses[] = {
    EPI_OK, EPI_W_NOT_CONVERGED, EPI_W_HOMOGRAPHY, EPI_E_INVALID_ARG, EPI_E_TOO_FEW_POINTS,
    EPI_E_OVERFLOW, EPI_E_NONFINITE, EPI_E_ALIASING, EPI_E_DEGENERATE, EPI_E_NUMERICAL, EPI_E_NO_MEMORY
};
static const epi_status covariance_statuses[] = { EPI_OK, EPI_E_NUMERICAL };
static const epi_status sampson_statuses[] = { EPI_OK, EPI_E_NONFINITE, EPI_E_DEGENERATE, EPI_E_NUMERICAL };

static int param_is_integer(int key) { return epi_spec_integer(epi_fmat_param_spec, EPI_NFMAT_PARAMS, key); }

#define NINFO (EPI_FMAT_INFO_DEGENERATE_SAMPLES - EPI_FMAT_INFO_RESIDUAL + 1)

typedef struct setting {
    int key;
    double value;
} setting;

typedef struct run_result {
    epi_status st;
    double F[9];
    double info[NINFO];
    epi_status info_st[NINFO];
    char msg[256];
} run_result;

static epi_status set_checked(epi_fmat *e, int key, double value)
{
    double lo = 0, hi = 0, before = 0, after = 0;
    epi_status st, bst = epi_fmat_param_bounds((epi_fmat_param)key, &lo, &hi);
    EPI_FZ_ASSERT(bst == EPI_OK, "bounds of key %d: %d", key, bst);
    EPI_FZ_ASSERT(epi_fmat_get_param(e, (epi_fmat_param)key, &before) == EPI_OK, "get %d", key);
    st = epi_fmat_set_param(e, (epi_fmat_param)key, value);
    EPI_FZ_ASSERT(epi_fmat_get_param(e, (epi_fmat_param)key, &after) == EPI_OK, "get %d", key);
    if (value >= lo && value <= hi && (!param_is_integer(key) || floor(value) == value)) {
        EPI_FZ_ASSERT(st == EPI_OK, "set %d = %.17g in [%g, %g] gave %d", key, value, lo, hi, st);
        EPI_FZ_ASSERT(after == value, "set %d = %.17g, read back %.17g", key, value, after);
    } else {
        EPI_FZ_ASSERT(st == EPI_E_INVALID_ARG, "set %d = %.17g outside [%g, %g] gave %d", key, value, lo, hi, st);
        EPI_FZ_ASSERT(epi_fz_same_bits(&before, &after, 1), "a rejected set changed key %d", key);
        EPI_FZ_ASSERT(epi_fmat_last_message(e)[0] != '\0', "a rejected set left no message");
    }
    return st;
}

/* One estimate on a fresh handle with the given settings. */
static void run_once(const setting *s, size_t ns, const double *x1, const double *x2, size_t n, double *F_out,
                     int null_handle, int fill, run_result *r)
{
    epi_fmat *e = null_handle ? NULL : epi_fmat_create();
    double max_iter = 100, max_trials = 0;
    size_t k;
    int key;
    EPI_FZ_ASSERT(null_handle || e != NULL, "epi_fmat_create returned NULL");
    for (k = 0; k < ns && e != NULL; k++)
        set_checked(e, s[k].key, s[k].value);
    if (e != NULL) {
        epi_fmat_get_param(e, EPI_FMAT_MAX_ITER, &max_iter);
        epi_fmat_get_param(e, EPI_FMAT_ROBUST_MAX_TRIALS, &max_trials);
    }
    if (F_out != NULL && fill)
        epi_fz_fill(F_out, 9);
    r->st = epi_fmat_estimate(e, x1, x2, n, F_out);
    EPI_FZ_ASSERT(epi_fz_status_in(r->st, estimate_statuses, EPI_FZ_COUNT(estimate_statuses)),
                  "epi_fmat_estimate returned undocumented status %d", r->st);
    EPI_FZ_ASSERT(epi_fz_message_ok(epi_fmat_last_message(e)), "message not terminated");
    snprintf(r->msg, sizeof r->msg, "%s", epi_fmat_last_message(e));
    memset(r->F, 0, sizeof r->F);
    if (F_out != NULL)
        memcpy(r->F, F_out, sizeof r->F);

    for (key = EPI_FMAT_INFO_RESIDUAL; key <= EPI_FMAT_INFO_DEGENERATE_SAMPLES; key++) {
        double v = EPI_FZ_SENTINEL;
        epi_status ist = epi_fmat_get_info(e, (epi_fmat_info)key, &v);
        r->info_st[key - EPI_FMAT_INFO_RESIDUAL] = ist;
        r->info[key - EPI_FMAT_INFO_RESIDUAL] = v;
        if (e == NULL) {
            EPI_FZ_ASSERT(ist == EPI_E_INVALID_ARG, "info on NULL handle: %d", ist);
        } else if (r->st < 0) {
            EPI_FZ_ASSERT(ist == EPI_E_NO_RESULT, "info %d after failure %d: %d", key, r->st, ist);
            EPI_FZ_ASSERT(epi_fz_untouched(&v, 1), "info %d written after failure", key);
        } else if ((key == EPI_FMAT_INFO_REPROJECTION_ERROR || key == EPI_FMAT_INFO_ROBUST_SCORE ||
                    key == EPI_FMAT_INFO_ROBUST_THRESHOLD) && ist == EPI_E_NO_RESULT) {
            /* documented: no triangulation step (reprojection error), or no
             * robust estimation (score, threshold) */
        } else {
            EPI_FZ_ASSERT(ist == EPI_OK, "info %d after success: %d", key, ist);
            EPI_FZ_ASSERT(isfinite(v), "info %d = %g", key, v);
        }
    }
    if (e != NULL) {
        double v = EPI_FZ_SENTINEL;
        EPI_FZ_ASSERT(epi_fmat_get_info(e, (epi_fmat_info)(EPI_FMAT_INFO_RESIDUAL - 1), &v) == EPI_E_INVALID_ARG,
                      "unknown info key accepted");
        EPI_FZ_ASSERT(epi_fmat_get_info(e, EPI_FMAT_INFO_RESIDUAL, NULL) == EPI_E_INVALID_ARG, "NULL value_out");
    }

    if (r->st < 0) {
        double cov[81];
        if (F_out != NULL && fill)
            EPI_FZ_ASSERT(epi_fz_untouched(F_out, 9), "F_out written although the status is %d", r->st);
        EPI_FZ_ASSERT(e == NULL || r->msg[0] != '\0', "failure %d without a message", r->st);
        epi_fz_fill(cov, 81);
        EPI_FZ_ASSERT(epi_fmat_covariance(e, cov) == (e == NULL ? EPI_E_INVALID_ARG : EPI_E_NO_RESULT),
                      "covariance after failure");
        EPI_FZ_ASSERT(epi_fz_untouched(cov, 81), "covariance written after failure");
    } else {
        double cov[81], err[EPI_FZ_MAX_N], J = r->info[0], cmax = 0.0;
        epi_status cst, sst;
        int i, j;
        epi_fz_check_F(F_out);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_ITERATIONS - 200] >= 0 &&
                          r->info[EPI_FMAT_INFO_ITERATIONS - 200] <= max_iter,
                      "%g iterations, limit %g", r->info[EPI_FMAT_INFO_ITERATIONS - 200], max_iter);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_CONVERGED - 200] == 0 || r->info[EPI_FMAT_INFO_CONVERGED - 200] == 1,
                      "converged = %g", r->info[EPI_FMAT_INFO_CONVERGED - 200]);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_CONVERGED - 200] == 1 || r->st > 0,
                      "not converged but status %d", r->st);
        EPI_FZ_ASSERT(r->st != EPI_W_NOT_CONVERGED || r->info[EPI_FMAT_INFO_CONVERGED - 200] == 0,
                      "EPI_W_NOT_CONVERGED with CONVERGED = 1");
        EPI_FZ_ASSERT(r->st == EPI_OK || r->msg[0] != '\0', "warning %d without a message", r->st);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_N - 200] == (double)n, "N = %g", r->info[EPI_FMAT_INFO_N - 200]);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_METHOD_USED - 200] >= 0 && r->info[EPI_FMAT_INFO_METHOD_USED - 200] <= 8,
                      "method used %g", r->info[EPI_FMAT_INFO_METHOD_USED - 200]);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_F0 - 200] > 0, "f0 = %g", r->info[EPI_FMAT_INFO_F0 - 200]);
        EPI_FZ_ASSERT(J >= 0, "J = %g", J);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_SIGMA - 200] >= 0, "sigma = %g", r->info[EPI_FMAT_INFO_SIGMA - 200]);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_RANK_RATIO - 200] >= 0 && r->info[EPI_FMAT_INFO_RANK_RATIO - 200] <= 1e-8,
                      "rank ratio %g", r->info[EPI_FMAT_INFO_RANK_RATIO - 200]);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_HOMOGRAPHY_RESIDUAL - 200] >= 0, "homography residual");
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED - 200] == 0 ||
                          r->info[EPI_FMAT_INFO_HOMOGRAPHY_PREFERRED - 200] == 1, "homography preferred");
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_INLIERS - 200] >= 7 && r->info[EPI_FMAT_INFO_INLIERS - 200] <= (double)n,
                      "%g inliers of %zu", r->info[EPI_FMAT_INFO_INLIERS - 200], n);
        EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_TRIALS - 200] >= 0 && r->info[EPI_FMAT_INFO_TRIALS - 200] <= max_trials,
                      "%g trials, MAX_TRIALS %g", r->info[EPI_FMAT_INFO_TRIALS - 200], max_trials);
        {
            unsigned char mask[EPI_FZ_MAX_N];
            double inl = 0;
            EPI_FZ_ASSERT(epi_fmat_inliers(e, mask, n) == EPI_OK, "inlier mask");
            for (k = 0; k < n; k++) {
                EPI_FZ_ASSERT(mask[k] <= 1, "mask[%zu] = %d", k, mask[k]);
                inl += mask[k];
            }
            EPI_FZ_ASSERT(inl == r->info[EPI_FMAT_INFO_INLIERS - 200], "mask has %g inliers, INFO_INLIERS %g", inl,
                          r->info[EPI_FMAT_INFO_INLIERS - 200]);
            EPI_FZ_ASSERT(epi_fmat_inliers(e, mask, n + 1) == EPI_E_INVALID_ARG, "inliers with another n");
        }
        if (r->info_st[EPI_FMAT_INFO_REPROJECTION_ERROR - 200] == EPI_OK)
            EPI_FZ_ASSERT(r->info[EPI_FMAT_INFO_REPROJECTION_ERROR - 200] >= 0, "reprojection error");

        epi_fz_fill(cov, 81);
        cst = epi_fmat_covariance(e, cov);
        EPI_FZ_ASSERT(epi_fz_status_in(cst, covariance_statuses, EPI_FZ_COUNT(covariance_statuses)),
                      "epi_fmat_covariance returned %d", cst);
        if (cst == EPI_OK) {
            EPI_FZ_ASSERT(epi_fz_all_finite(cov, 81), "covariance not finite");
            for (i = 0; i < 81; i++)
                cmax = fmax(cmax, fabs(cov[i]));
            for (i = 0; i < 9; i++)
                for (j = 0; j < i; j++)
                    EPI_FZ_ASSERT(fabs(cov[9 * i + j] - cov[9 * j + i]) <= 1e-9 * cmax + 1e-300,
                                  "covariance not symmetric at (%d, %d)", i, j);
        } else {
            EPI_FZ_ASSERT(epi_fz_untouched(cov, 81), "covariance written on failure");
        }
        sst = epi_sampson_errors(F_out, x1, x2, n, err);
        EPI_FZ_ASSERT(epi_fz_status_in(sst, sampson_statuses, EPI_FZ_COUNT(sampson_statuses)),
                      "epi_sampson_errors returned %d", sst);
        if (sst == EPI_OK) {
            for (k = 0; k < n; k++)
                EPI_FZ_ASSERT(err[k] >= 0 && isfinite(err[k]), "Sampson error %zu = %g", k, err[k]);
        }
    }
    epi_fmat_free(e);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static double x1[2 * EPI_FZ_MAX_N], x2[2 * EPI_FZ_MAX_N], x1c[2 * EPI_FZ_MAX_N], x2c[2 * EPI_FZ_MAX_N];
    /* F_out may be placed inside this buffer to test aliasing */
    static double pool[4 * EPI_FZ_MAX_N + 16];
    double F[9], F2[9], *Fp = F, *Fp2 = F2;
    const double *in1 = x1, *in2 = x2;
    setting s[10];
    size_t ns = 0, n, k, bytes_per;
    int mode, shape, extra, null_handle = 0;
    run_result r1, r2;
    epi_fz p;

    epi_fz_init(&p, data, size);
    s[ns].key = EPI_FMAT_METHOD; s[ns++].value = epi_fz_range(&p, 0, 8);
    s[ns].key = EPI_FMAT_INIT; s[ns++].value = epi_fz_range(&p, 0, 2);
    s[ns].key = EPI_FMAT_ML_SOLVER; s[ns++].value = epi_fz_range(&p, 0, 2);
    mode = (int)epi_fz_range(&p, 0, 2);
    extra = (int)epi_fz_range(&p, 0, 3);
    while (extra-- > 0) {
        int key = epi_fmat_param_spec[epi_fz_range(&p, 0, (uint32_t)EPI_NFMAT_PARAMS - 1)].key;
        int how = (int)epi_fz_range(&p, 0, 2);
        double lo, hi, v;
        epi_fmat_param_bounds((epi_fmat_param)key, &lo, &hi);
        if (how == 0) { /* a value inside the bounds */
            double frac = epi_fz_range(&p, 0, 65535) / 65535.0;
            v = (key == EPI_FMAT_F0 || key == EPI_FMAT_CENTER_X || key == EPI_FMAT_CENTER_Y)
                    ? (frac - (lo < 0 ? 0.5 : 0.0)) * 4000.0 /* pixels, not 1e15 */
                    : lo + frac * (hi - lo);
            if (param_is_integer(key))
                v = floor(v);
        } else if (how == 1) { /* a boundary value, or just outside it */
            switch (epi_fz_range(&p, 0, 3)) {
            case 0: v = lo; break;
            case 1: v = hi; break;
            case 2: v = nextafter(lo, -INFINITY); break;
            default: v = nextafter(hi, INFINITY); break;
            }
        } else {
            v = epi_fz_tail_double(&p);
        }
        if (key == EPI_FMAT_MAX_ITER && v > EPI_FZ_MAX_ITER_CAP && v <= hi)
            v = EPI_FZ_MAX_ITER_CAP;
        if (key == EPI_FMAT_ROBUST_MAX_TRIALS && v > EPI_FZ_MAX_TRIALS_CAP && v <= hi)
            v = EPI_FZ_MAX_TRIALS_CAP; /* a robust search costs trials x n */
        s[ns].key = key;
        s[ns++].value = v;
    }
    shape = (int)epi_fz_range(&p, 0, 15);

    /* payload */
    bytes_per = mode == 0 ? 32 : mode == 1 ? 8 : 16;
    n = p.size / bytes_per;
    if (n > EPI_FZ_MAX_N)
        n = EPI_FZ_MAX_N;
    for (k = 0; k < n; k++) {
        const uint8_t *b = p.data + k * bytes_per;
        int c;
        for (c = 0; c < 4; c++) {
            double v;
            if (mode == 0) {
                memcpy(&v, b + 8 * c, 8);
            } else if (mode == 1) {
                int16_t q;
                memcpy(&q, b + 2 * c, 2);
                v = 300.0 + q / 16.0;
            } else {
                float f;
                memcpy(&f, b + 4 * c, 4);
                v = f;
            }
            if (c < 2)
                x1[2 * k + c] = v;
            else
                x2[2 * k + c - 2] = v;
        }
    }
    {
        /* the method and iteration limit this input ends up with */
        double method = EPI_FMAT_METHOD_EFNS, iters = 100, cap;
        for (k = 0; k < ns; k++) {
            int ok = floor(s[k].value) == s[k].value; /* the set succeeds (else the old value stays) */
            if (s[k].key == EPI_FMAT_METHOD && ok && s[k].value >= 0 && s[k].value <= 8)
                method = s[k].value;
            if (s[k].key == EPI_FMAT_MAX_ITER && ok && s[k].value >= 1 && s[k].value <= 100000)
                iters = s[k].value;
        }
        for (k = 0; k < ns; k++)
            if (s[k].key == EPI_FMAT_ROBUST && s[k].value >= 1 && s[k].value <= 4 && floor(s[k].value) == s[k].value &&
                ns < EPI_FZ_COUNT(s)) {
                int capped = 0;
                size_t j;
                for (j = 0; j < ns; j++) /* an explicit, valid, small enough limit */
                    capped |= s[j].key == EPI_FMAT_ROBUST_MAX_TRIALS && s[j].value >= 1 &&
                              s[j].value <= EPI_FZ_MAX_TRIALS_CAP && floor(s[j].value) == s[j].value;
                if (!capped) {
                    s[ns].key = EPI_FMAT_ROBUST_MAX_TRIALS;
                    s[ns++].value = EPI_FZ_MAX_TRIALS_CAP;
                }
                break;
            }
        cap = floor(sqrt(EPI_FZ_GS_BUDGET / (double)(n > 0 ? n : 1)));
        if ((method == EPI_FMAT_METHOD_GOLD_STANDARD || method == EPI_FMAT_METHOD_HYBRID) && cap < iters &&
            ns < EPI_FZ_COUNT(s)) {
            s[ns].key = EPI_FMAT_MAX_ITER;
            s[ns++].value = cap;
        }
    }
    memcpy(x1c, x1, sizeof(double) * 2 * n);
    memcpy(x2c, x2, sizeof(double) * 2 * n);

    switch (shape) {
    case 10: n = n < 9 ? n : n % 9; break;            /* around the n = 8 limit */
    case 11: n = (SIZE_MAX / (2 * sizeof(double))) + 1; break; /* 2n doubles overflow */
    case 12: in1 = NULL; break;
    case 13: in2 = NULL; break;
    case 14: Fp = Fp2 = NULL; break;
    case 15: null_handle = 1; break;
    default: break;
    }
    if (shape == 9 && n > 0) { /* F_out inside x1: the call must refuse */
        size_t off = epi_fz_range(&p, 0, 255) % (2 * n);
        memcpy(pool, x1, sizeof(double) * 2 * n);
        in1 = pool;
        Fp = pool + off;
        Fp2 = F2;
    }

    run_once(s, ns, in1, in2, n, Fp, null_handle, !(shape == 9 && n > 0), &r1);
    if (getenv("EPI_FUZZ_VERBOSE") != NULL)
        fprintf(stderr, "  method %g init %g solver %g mode %d shape %d extra %zu n %zu -> %d %s\n", s[0].value,
                s[1].value, s[2].value, mode, shape, ns - 3, n, r1.st, r1.msg);
    if (shape == 9 && n > 0) {
        EPI_FZ_ASSERT(r1.st < 0, "aliased F_out accepted");
        EPI_FZ_ASSERT(memcmp(pool, x1c, sizeof(double) * 2 * n) == 0, "input changed by an aliased call");
        return 0;
    }
    if (shape == 11)
        EPI_FZ_ASSERT(r1.st == EPI_E_OVERFLOW || r1.st == EPI_E_INVALID_ARG, "huge n gave %d", r1.st);
    if (shape >= 12 && shape <= 15)
        EPI_FZ_ASSERT(r1.st == EPI_E_INVALID_ARG, "NULL argument gave %d", r1.st);
    if (shape == 11 || shape >= 12)
        return 0;
    EPI_FZ_ASSERT(memcmp(x1, x1c, sizeof(double) * 2 * n) == 0 && memcmp(x2, x2c, sizeof(double) * 2 * n) == 0,
                  "the inputs were modified");
    if (n < 8)
        EPI_FZ_ASSERT(r1.st == EPI_E_TOO_FEW_POINTS, "n = %zu gave %d", n, r1.st);

    /* determinism: a second fresh handle gives bit-identical results */
    run_once(s, ns, in1, in2, n, Fp2, 0, 1, &r2);
    EPI_FZ_ASSERT(r1.st == r2.st, "status %d then %d", r1.st, r2.st);
    EPI_FZ_ASSERT(epi_fz_same_bits(r1.F, r2.F, 9), "F differs between two fresh handles");
    EPI_FZ_ASSERT(epi_fz_same_bits(r1.info, r2.info, 10), "info differs between two fresh handles");
    EPI_FZ_ASSERT(strcmp(r1.msg, r2.msg) == 0, "messages differ: '%s' / '%s'", r1.msg, r2.msg);
    return 0;
}

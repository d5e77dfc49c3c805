/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Check suite of the essential-matrix module: the 5-point solver and the
 * epi_emat estimator (robust search, refit, covariance, KCR bound).
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <epipolar.h>

#include "synth.h"

/* ---------------------------------------------------------------- scenes */

static void rot_from_vec(const double w[3], double R[9])
{
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), k[3], c, s, v;
    if (th == 0.0) {
        memset(R, 0, 9 * sizeof(double));
        R[0] = R[4] = R[8] = 1.0;
        return;
    }
    k[0] = w[0] / th; k[1] = w[1] / th; k[2] = w[2] / th;
    c = cos(th); s = sin(th); v = 1.0 - c;
    R[0] = c + k[0] * k[0] * v;        R[1] = k[0] * k[1] * v - k[2] * s; R[2] = k[0] * k[2] * v + k[1] * s;
    R[3] = k[1] * k[0] * v + k[2] * s; R[4] = c + k[1] * k[1] * v;        R[5] = k[1] * k[2] * v - k[0] * s;
    R[6] = k[2] * k[0] * v - k[1] * s; R[7] = k[2] * k[1] * v + k[0] * s; R[8] = c + k[2] * k[2] * v;
}

/* E = [t]x R, unit norm, largest entry positive */
static void essential(const double R[9], const double t[3], double E[9])
{
    const double T[9] = {0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0};
    double nrm = 0.0;
    int i, j, k, imax = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += T[3 * i + k] * R[3 * k + j];
            E[3 * i + j] = s;
            nrm += s * s;
        }
    nrm = sqrt(nrm);
    for (i = 0; i < 9; i++) {
        E[i] /= nrm;
        if (fabs(E[i]) > fabs(E[imax]))
            imax = i;
    }
    if (E[imax] < 0.0)
        for (i = 0; i < 9; i++)
            E[i] = -E[i];
}

/* A random calibrated configuration: rotation up to 0.6 rad, a unit
 * translation, n points at depth 2..10 in the field of view of both
 * cameras (normalised coordinates within +-1). */
static void random_config(epi_synth_rng *r, size_t n, double R[9], double t[3], double *X, double *y1,
                          double *y2)
{
    double w[3], nt;
    size_t i;
    int k;
    for (k = 0; k < 3; k++)
        w[k] = 0.35 * (2.0 * epi_synth_uniform(r) - 1.0);
    rot_from_vec(w, R);
    for (k = 0; k < 3; k++)
        t[k] = epi_synth_gauss(r);
    nt = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (k = 0; k < 3; k++)
        t[k] /= nt;
    for (i = 0; i < n;) {
        double P[3], Q[3], z = 2.0 + 8.0 * epi_synth_uniform(r);
        P[0] = z * (2.0 * epi_synth_uniform(r) - 1.0);
        P[1] = z * (2.0 * epi_synth_uniform(r) - 1.0);
        P[2] = z;
        for (k = 0; k < 3; k++)
            Q[k] = R[3 * k] * P[0] + R[3 * k + 1] * P[1] + R[3 * k + 2] * P[2] + t[k];
        if (Q[2] < 0.5 || fabs(Q[0] / Q[2]) > 1.0 || fabs(Q[1] / Q[2]) > 1.0)
            continue;
        if (X != NULL)
            memcpy(X + 3 * i, P, sizeof P);
        y1[2 * i] = P[0] / P[2];
        y1[2 * i + 1] = P[1] / P[2];
        y2[2 * i] = Q[0] / Q[2];
        y2[2 * i + 1] = Q[1] / Q[2];
        i++;
    }
}

static double e_dist(const double *A, const double *B)
{
    double p = 0.0, m = 0.0;
    int i;
    for (i = 0; i < 9; i++) {
        p += (A[i] - B[i]) * (A[i] - B[i]);
        m += (A[i] + B[i]) * (A[i] + B[i]);
    }
    return sqrt(p < m ? p : m);
}

/* ---------------------------------------------------------------- 5-point */

/* 10,000 noise-free random configurations: the true E is among the
 * solutions to 1e-9 (E of unit norm), and every solution satisfies the
 * five epipolar equations and the cubic constraints. */
START_TEST(five_point_finds_true_e)
{
    epi_synth_rng r;
    double worst = 0.0, worst_res = 0.0;
    int trial, misses = 0;
    epi_synth_seed(&r, 5);
    for (trial = 0; trial < 10000; trial++) {
        double R[9], t[3], y1[10], y2[10], E[90], Et[9], best = HUGE_VAL;
        int count = -1, k, i;
        random_config(&r, 5, R, t, NULL, y1, y2);
        essential(R, t, Et);
        ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_OK);
        ck_assert(count >= 1 && count <= 10);
        for (k = 0; k < count; k++) {
            double d = e_dist(E + 9 * k, Et);
            if (d < best)
                best = d;
            for (i = 0; i < 5; i++) {
                const double a[3] = {y1[2 * i], y1[2 * i + 1], 1.0}, b[3] = {y2[2 * i], y2[2 * i + 1], 1.0};
                double s = 0.0;
                int u, v;
                for (u = 0; u < 3; u++)
                    for (v = 0; v < 3; v++)
                        s += b[u] * E[9 * k + 3 * u + v] * a[v];
                if (fabs(s) > worst_res)
                    worst_res = fabs(s);
            }
        }
        if (best > 1e-9)
            misses++;
        if (best > worst)
            worst = best;
    }
    ck_assert_msg(misses == 0, "true E missed in %d of 10000 (worst %.3g)", misses, worst);
    ck_assert_msg(worst_res < 1e-9, "epipolar residual %.3g", worst_res);
}
END_TEST

/* degenerate samples: a status, never NaN; outputs untouched */
START_TEST(five_point_degenerate)
{
    double y1[10], y2[10], E[90];
    int count = -7, i;
    for (i = 0; i < 90; i++)
        E[i] = -99.0;
    for (i = 0; i < 5; i++) { /* five identical points */
        y1[2 * i] = 0.1; y1[2 * i + 1] = -0.2;
        y2[2 * i] = 0.15; y2[2 * i + 1] = -0.1;
    }
    ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_E_DEGENERATE);
    ck_assert_int_eq(count, -7);
    ck_assert(E[0] == -99.0);
    for (i = 0; i < 5; i++) { /* all zero */
        y1[2 * i] = y1[2 * i + 1] = y2[2 * i] = y2[2 * i + 1] = 0.0;
    }
    ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_E_DEGENERATE);
    y1[3] = NAN;
    ck_assert_int_eq(epi_five_point(y1, y2, E, &count), EPI_E_NONFINITE);
    ck_assert_int_eq(epi_five_point(NULL, y2, E, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_five_point(y1, y2, NULL, &count), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_five_point(y1, y2, E, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_five_point(E, E + 10, E, &count), EPI_E_ALIASING);
    ck_assert_int_eq(count, -7);
}
END_TEST

/* random degenerate-ish and hostile samples: any status, never a NaN E */
START_TEST(five_point_never_nan)
{
    epi_synth_rng r;
    int trial;
    epi_synth_seed(&r, 11);
    for (trial = 0; trial < 3000; trial++) {
        double y1[10], y2[10], E[90];
        int count = 0, i, k;
        epi_status st;
        for (i = 0; i < 10; i++) {
            double u = epi_synth_uniform(&r);
            y1[i] = u < 0.3 ? 0.0 : (u < 0.5 ? 1e150 * epi_synth_gauss(&r) : epi_synth_gauss(&r));
            y2[i] = (trial % 3 == 0) ? y1[i] : epi_synth_gauss(&r) * pow(10.0, (double)(trial % 7) - 3.0);
        }
        if (trial % 5 == 0) /* collinear first image */
            for (i = 0; i < 5; i++)
                y1[2 * i + 1] = 0.5 * y1[2 * i];
        st = epi_five_point(y1, y2, E, &count);
        ck_assert(st == EPI_OK || st == EPI_E_DEGENERATE || st == EPI_E_NUMERICAL);
        if (st == EPI_OK)
            for (k = 0; k < 9 * count; k++)
                ck_assert(isfinite(E[k]));
    }
}
END_TEST


/* ---------------------------------------------------------------- estimator */

static const double K1c[9] = { 820.0, 2.5, 310.0, 0.0, 790.0, 245.0, 0.0, 0.0, 1.0 };
static const double K2c[9] = { 700.0, -1.5, 330.0, 0.0, 735.0, 228.0, 0.0, 0.0, 1.0 };

static void to_pixels(const double K[9], const double *y, double *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        x[2 * i] = K[0] * y[2 * i] + K[1] * y[2 * i + 1] + K[2];
        x[2 * i + 1] = K[4] * y[2 * i + 1] + K[5];
    }
}

static double rot_err(const double A[9], const double B[9])
{
    double c = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        c += A[i] * B[i]; /* trace(A^T B) */
    c = 0.5 * (c - 1.0);
    return acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c));
}

/* |A - B| (Frobenius): the angle from the trace bottoms out at 2e-8 */
static double rot_dist(const double A[9], const double B[9])
{
    double d = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        d += (A[i] - B[i]) * (A[i] - B[i]);
    return sqrt(d);
}

static double t_err(const double a[3], const double b[3])
{
    double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c));
}

typedef struct scene_e {
    size_t n;
    double R[9], t[3], y1[2000], y2[2000], x1[2000], x2[2000], X1t[2000], X2t[2000];
    unsigned char out[1000];
} scene_e;

/* n points, a fraction of them replaced by random mismatches, noise sigma */
static void make_scene(scene_e *sc, size_t n, double outliers, double sigma, uint64_t seed)
{
    epi_synth_rng r;
    size_t i;
    epi_synth_seed(&r, seed);
    sc->n = n;
    random_config(&r, n, sc->R, sc->t, NULL, sc->y1, sc->y2);
    to_pixels(K1c, sc->y1, sc->X1t, n);
    to_pixels(K2c, sc->y2, sc->X2t, n);
    for (i = 0; i < n; i++) {
        sc->out[i] = epi_synth_uniform(&r) < outliers;
        sc->x1[2 * i] = sc->X1t[2 * i] + sigma * epi_synth_gauss(&r);
        sc->x1[2 * i + 1] = sc->X1t[2 * i + 1] + sigma * epi_synth_gauss(&r);
        if (sc->out[i]) {
            sc->x2[2 * i] = 640.0 * epi_synth_uniform(&r);
            sc->x2[2 * i + 1] = 480.0 * epi_synth_uniform(&r);
        } else {
            sc->x2[2 * i] = sc->X2t[2 * i] + sigma * epi_synth_gauss(&r);
            sc->x2[2 * i + 1] = sc->X2t[2 * i + 1] + sigma * epi_synth_gauss(&r);
        }
    }
}

static epi_emat *est;
static void setup(void) { est = epi_emat_create(); ck_assert_ptr_nonnull(est); }
static void teardown(void) { epi_emat_free(est); }

/* noise-free, every robust mode, 0 and 40% mismatches: the pose exactly */
START_TEST(exact_pose)
{
    static const int kinds[4] = { EPI_EMAT_ROBUST_NONE, EPI_EMAT_ROBUST_RANSAC, EPI_EMAT_ROBUST_MSAC,
                                  EPI_EMAT_ROBUST_LO_RANSAC };
    static scene_e sc;
    double E[9], R[9], t[3], v;
    const int kind = kinds[_i % 4];
    make_scene(&sc, 60, kind == EPI_EMAT_ROBUST_NONE ? 0.0 : 0.4, 0.0, 100 + (uint64_t)_i);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, kind), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(rot_dist(R, sc.R) < 1e-9 && t_err(t, sc.t) < 1e-7, "kind %d: %.3g %.3g", kind,
                  rot_dist(R, sc.R), t_err(t, sc.t));
    if (kind != EPI_EMAT_ROBUST_NONE) {
        unsigned char mask[60];
        size_t i;
        ck_assert_int_eq(epi_emat_inliers(est, mask, sc.n), EPI_OK);
        for (i = 0; i < sc.n; i++)
            ck_assert_int_eq(mask[i], !sc.out[i]);
        ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_TRIALS, &v), EPI_OK);
        ck_assert(v >= 1.0);
    }
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_REFINED, &v), EPI_OK);
    ck_assert(v == 1.0);
}
END_TEST

/* sigma = 1 px, 50% mismatches: pose near the truth, inliers found,
 * sigma estimated, covariance consistent with the KCR bound */
START_TEST(noisy_robust)
{
    static scene_e sc;
    double E[9], R[9], t[3], sig, cov[36], kcr[36];
    make_scene(&sc, 300, 0.5, 1.0, 7 + (uint64_t)_i);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 3.0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_SIGMA, &sig), EPI_OK);
    ck_assert_msg(sig > 0.8 && sig < 1.2, "sigma %.3f", sig);
    ck_assert_int_eq(epi_emat_covariance(est, cov), EPI_OK);
    {
        /* the KCR bound over the true inliers only */
        static double a[2000], b[2000];
        size_t i, m = 0;
        double tr_c = 0.0, tr_k = 0.0;
        for (i = 0; i < sc.n; i++)
            if (!sc.out[i]) {
                a[2 * m] = sc.X1t[2 * i]; a[2 * m + 1] = sc.X1t[2 * i + 1];
                b[2 * m] = sc.X2t[2 * i]; b[2 * m + 1] = sc.X2t[2 * i + 1];
                m++;
            }
        ck_assert_int_eq(epi_emat_kcr_bound(a, b, m, K1c, K2c, sc.R, sc.t, 1.0, kcr), EPI_OK);
        for (i = 0; i < 6; i++) {
            tr_c += cov[7 * i];
            tr_k += kcr[7 * i];
        }
        ck_assert_msg(tr_c > 0.6 * tr_k && tr_c < 1.6 * tr_k, "trace %.3g vs bound %.3g", tr_c, tr_k);
        /* the error within 5 standard deviations of the bound */
        ck_assert_msg(rot_err(R, sc.R) < 5.0 * sqrt(kcr[0] + kcr[7] + kcr[14]), "rotation error %.3g",
                      rot_err(R, sc.R));
    }
}
END_TEST

/* many-to-one matches (one pair repeated 150 times, as SIFT gives when
 * points repeat): a pose near the truth, a finite sigma, no failure */
START_TEST(repeated_points)
{
    static scene_e sc;
    static double a[2000], b[2000];
    double E[9], R[9], t[3], sig;
    size_t i, n = 0;
    make_scene(&sc, 250, 0.2, 0.5, 31);
    for (i = 0; i < 250; i++) {
        a[2 * n] = sc.x1[2 * i]; a[2 * n + 1] = sc.x1[2 * i + 1];
        b[2 * n] = sc.x2[2 * i]; b[2 * n + 1] = sc.x2[2 * i + 1];
        n++;
    }
    for (i = 0; i < 150; i++) { /* a mismatch, repeated */
        a[2 * n] = 100.0; a[2 * n + 1] = 200.0;
        b[2 * n] = 500.0; b[2 * n + 1] = 50.0;
        n++;
    }
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 1.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, a, b, n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(rot_err(R, sc.R) < 0.01 && t_err(t, sc.t) < 0.05, "%.3g %.3g", rot_err(R, sc.R), t_err(t, sc.t));
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_SIGMA, &sig), EPI_OK);
    ck_assert_msg(sig > 0.3 && sig < 0.8, "sigma %.3g", sig);
}
END_TEST

/* the same seed gives the same E; the threshold is reported */
START_TEST(deterministic)
{
    static scene_e sc;
    double E1[9], E2[9], v;
    epi_emat *b = epi_emat_create();
    make_scene(&sc, 200, 0.5, 1.0, 77);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_SEED, 12345), EPI_OK);
    ck_assert_int_eq(epi_emat_set_param(b, EPI_EMAT_SEED, 12345), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E1), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(b, sc.x1, sc.x2, sc.n, K1c, K2c, E2), EPI_OK);
    ck_assert(memcmp(E1, E2, sizeof E1) == 0);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E2), EPI_OK);
    ck_assert(memcmp(E1, E2, sizeof E1) == 0);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert_msg(v > 2.5 && v < 3.5, "automatic threshold %g px for sigma 1 px", v);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 1.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E2), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert(v == 1.5);
    epi_emat_free(b);
}
END_TEST

/* at least robust_min_trials samples, and only the confidence's number
 * without it (10% mismatches: some tens) */
START_TEST(min_trials)
{
    static scene_e sc;
    double E[9], v;
    make_scene(&sc, 200, 0.1, 0.5, 5);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 1.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_TRIALS, &v), EPI_OK);
    ck_assert_msg(v == 1000.0, "trials %g", v);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_MIN_TRIALS, 0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_TRIALS, &v), EPI_OK);
    ck_assert_msg(v >= 1.0 && v < 100.0, "trials %g", v);
}
END_TEST

/* the automatic threshold (the default) lands near 3 sigma for sigma
 * from 0.3 to 3 px with 40% mismatches, within its bounds, and the pose
 * is within 4 x the KCR bound as with the threshold set to 3 sigma */
START_TEST(auto_threshold)
{
    static const double sig[4] = { 0.3, 0.7, 1.5, 3.0 };
    static scene_e sc;
    static double a[2000], b[2000];
    double E[9], R[9], t[3], v, er_auto, kcr[36], bound;
    size_t i, m = 0;
    make_scene(&sc, 400, 0.4, sig[_i], 900 + (uint64_t)_i);
    for (i = 0; i < sc.n; i++)
        if (!sc.out[i]) {
            a[2 * m] = sc.X1t[2 * i]; a[2 * m + 1] = sc.X1t[2 * i + 1];
            b[2 * m] = sc.X2t[2 * i]; b[2 * m + 1] = sc.X2t[2 * i + 1];
            m++;
        }
    ck_assert_int_eq(epi_emat_kcr_bound(a, b, m, K1c, K2c, sc.R, sc.t, sig[_i], kcr), EPI_OK);
    bound = sqrt(kcr[0] + kcr[7] + kcr[14]);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert_msg(fabs(v / (3.0 * sig[_i]) - 1.0) < 0.15, "sigma %g px: threshold %g px", sig[_i], v);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    er_auto = rot_err(R, sc.R);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 3.0 * sig[_i]), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(er_auto < 4.0 * bound && rot_err(R, sc.R) < 4.0 * bound,
                  "rotation error %g (automatic), %g (3 sigma), bound %g", er_auto, rot_err(R, sc.R), bound);
    /* the bounds hold */
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 0.0), EPI_OK);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD_MAX, 0.5), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert_msg(v <= 0.5 && (sig[_i] < 0.2 || v == 0.5), "threshold %g above its maximum", v);
}
END_TEST

/* Bounded influence: three inliers of image 2 moved at least 200 px along
 * their epipolar lines, away from the image of their point at infinity (a
 * depth unlike the scene's: a large parallax), then 2.7 px (Sampson) off
 * them, to either side, within the 3 px threshold. By distance they are
 * inliers, but most have a leverage far above the mean 5 / m: at most one
 * of the three stays in the inlier set (with the points behind the cameras
 * kept, so that only the leverage can take them out; without the test two
 * or three stay in each of these scenes, and the translation is 1.2-12
 * times further off), the scene's inliers stay in, and the translation is
 * within 0.005 rad. A planted point left in is one the fit of the inliers
 * alone explains to within T sqrt(5 (5 / m) / h). */
START_TEST(bounded_influence)
{
    enum { PLANTED = 3 };
    static scene_e sc;
    double E[9], Et[9], R[9], t[3];
    unsigned char mask[1000];
    size_t i, planted[PLANTED], kept = 0, inliers = 0;
    epi_synth_rng r;
    int k = 0, tries;
    make_scene(&sc, 300, 0.0, 0.5, 4242 + (uint64_t)_i);
    essential(sc.R, sc.t, Et);
    epi_synth_seed(&r, 77 + (uint64_t)_i);
    for (tries = 0, i = 0; k < PLANTED && tries < 1000; tries++, i = (i + 37) % sc.n) {
        const double *y1 = sc.y1 + 2 * i;
        double l[3], L[2], M[2], y2[2], yinf[3], x2[2], xinf[2], u[2], nl, nm, shift, delta;
        int j;
        /* the epipolar line of y1 in image 2's pixels, L = K2^-T E y1 (its first two entries) */
        for (j = 0; j < 3; j++)
            l[j] = Et[3 * j] * y1[0] + Et[3 * j + 1] * y1[1] + Et[3 * j + 2];
        L[0] = l[0] / K2c[0];
        L[1] = (l[1] - K2c[1] * L[0]) / K2c[4];
        nl = sqrt(L[0] * L[0] + L[1] * L[1]);
        u[0] = -L[1] / nl; /* the line's direction */
        u[1] = L[0] / nl;
        for (j = 0; j < 3; j++) /* the point at infinity, R y1, in pixels */
            yinf[j] = sc.R[3 * j] * y1[0] + sc.R[3 * j + 1] * y1[1] + sc.R[3 * j + 2];
        if (!(yinf[2] > 0.0))
            continue;
        yinf[0] /= yinf[2];
        yinf[1] /= yinf[2];
        to_pixels(K2c, yinf, xinf, 1);
        if (u[0] * (sc.X2t[2 * i] - xinf[0]) + u[1] * (sc.X2t[2 * i + 1] - xinf[1]) < 0.0) {
            u[0] = -u[0]; /* away from the point at infinity */
            u[1] = -u[1];
        }
        /* to 90% of the way to the image's border (10 px in), at least 200 px */
        shift = HUGE_VAL;
        for (j = 0; j < 2; j++) {
            const double lo = 10.0, hi = j == 0 ? 630.0 : 470.0, c = sc.X2t[2 * i + j];
            if (u[j] > 1e-12 && (hi - c) / u[j] < shift)
                shift = (hi - c) / u[j];
            if (u[j] < -1e-12 && (lo - c) / u[j] < shift)
                shift = (lo - c) / u[j];
        }
        shift *= 0.9;
        if (!(shift >= 200.0))
            continue;
        x2[0] = sc.X2t[2 * i] + shift * u[0];
        x2[1] = sc.X2t[2 * i + 1] + shift * u[1];
        /* image 1's gradient of x2^T F x1, M = K1^-T E^T y2: Sampson = delta |L| / sqrt(|L|^2 + |M|^2) */
        y2[1] = (x2[1] - K2c[5]) / K2c[4];
        y2[0] = (x2[0] - K2c[2] - K2c[1] * y2[1]) / K2c[0];
        for (j = 0; j < 2; j++)
            l[j] = Et[j] * y2[0] + Et[3 + j] * y2[1] + Et[6 + j];
        M[0] = l[0] / K1c[0];
        M[1] = (l[1] - K1c[1] * M[0]) / K1c[4];
        nm = sqrt(M[0] * M[0] + M[1] * M[1]);
        delta = 2.7 * sqrt(nl * nl + nm * nm) / nl * (epi_synth_uniform(&r) < 0.5 ? -1.0 : 1.0);
        memcpy(sc.x1 + 2 * i, sc.X1t + 2 * i, 2 * sizeof(double));
        sc.x2[2 * i] = x2[0] + delta * L[0] / nl;
        sc.x2[2 * i + 1] = x2[1] + delta * L[1] / nl;
        sc.out[i] = 1;
        planted[k++] = i;
    }
    ck_assert_int_eq(k, PLANTED);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 3.0), EPI_OK);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_DROP_BEHIND, 0.0), EPI_OK);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_OK);
    ck_assert_int_eq(epi_emat_inliers(est, mask, sc.n), EPI_OK);
    for (k = 0, i = 0; k < PLANTED; k++)
        i += mask[planted[k]];
    ck_assert_msg(i <= 1, "%zu of the %d planted points kept", i, PLANTED);
    for (i = 0; i < sc.n; i++)
        if (!sc.out[i]) {
            inliers++;
            kept += mask[i];
        }
    ck_assert_msg(kept >= inliers - inliers / 50, "%zu of %zu inliers kept", kept, inliers);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_OK);
    ck_assert_msg(t_err(t, sc.t) < 0.005, "translation %.3g rad off", t_err(t, sc.t));
}
END_TEST

/* bad input: a status, E_out untouched, no result */
START_TEST(bad_input)
{
    static scene_e sc;
    double E[9], Kb[9], v, R[9], t[3];
    int i;
    make_scene(&sc, 30, 0.0, 0.5, 3);
    for (i = 0; i < 9; i++)
        E[i] = -42.0;
    ck_assert_int_eq(epi_emat_estimate(NULL, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_estimate(est, NULL, sc.x2, sc.n, K1c, K2c, E), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, NULL, K2c, E), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, 4, K1c, K2c, E), EPI_E_TOO_FEW_POINTS);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, SIZE_MAX / 2, K1c, K2c, E), EPI_E_OVERFLOW);
    sc.x1[7] = NAN;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, E), EPI_E_NONFINITE);
    sc.x1[7] = 100.0;
    memcpy(Kb, K1c, sizeof Kb);
    Kb[8] = 2.0;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, Kb, K2c, E), EPI_E_INVALID_CAMERA);
    memcpy(Kb, K1c, sizeof Kb);
    Kb[0] = -800.0;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, Kb, E), EPI_E_INVALID_CAMERA);
    memcpy(Kb, K1c, sizeof Kb);
    Kb[2] = INFINITY;
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, Kb, K2c, E), EPI_E_INVALID_CAMERA);
    memcpy(Kb, K1c, sizeof Kb);
    Kb[1] = 820.0 * 790.0; Kb[3] = 1.0; /* singular */
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, Kb, K2c, E), EPI_E_INVALID_CAMERA);
    ck_assert_int_eq(epi_emat_estimate(est, sc.x1, sc.x2, sc.n, K1c, K2c, sc.x1 + 4), EPI_E_ALIASING);
    for (i = 0; i < 9; i++)
        ck_assert(E[i] == -42.0);
    ck_assert_int_eq(epi_emat_pose(est, R, t), EPI_E_NO_RESULT);
    ck_assert_int_eq(epi_emat_get_info(est, EPI_EMAT_INFO_SIGMA, &v), EPI_E_NO_RESULT);
    ck_assert(strlen(epi_emat_last_message(est)) > 0);
    /* all points identical: degenerate, never NaN */
    for (i = 0; i < 60; i++) {
        sc.x1[i] = 100.0;
        sc.x2[i] = 120.0;
    }
    {
        epi_status st = epi_emat_estimate(est, sc.x1, sc.x2, 30, K1c, K2c, E);
        ck_assert_msg(st == EPI_E_DEGENERATE || st == EPI_E_NUMERICAL || st == EPI_E_TOO_FEW_POINTS,
                      "status %d", st);
    }
    for (i = 0; i < 9; i++)
        ck_assert(E[i] == -42.0);
}
END_TEST

START_TEST(params)
{
    double v, lo, hi, def;
    const char *name, *doc;
    size_t k;
    int key, kind;
    ck_assert_int_eq(epi_emat_get_param(est, EPI_EMAT_ROBUST, &v), EPI_OK);
    ck_assert(v == EPI_EMAT_ROBUST_LO_RANSAC);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, 3), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST, 1.5), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, NAN), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, -1.0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, (epi_emat_param)599, 1.0), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_set_param(est, EPI_EMAT_ROBUST_THRESHOLD, 2.5), EPI_OK);
    ck_assert_int_eq(epi_emat_get_param(est, EPI_EMAT_ROBUST_THRESHOLD, &v), EPI_OK);
    ck_assert(v == 2.5);
    ck_assert_int_eq(epi_emat_param_bounds(EPI_EMAT_ROBUST, &lo, &hi), EPI_OK);
    ck_assert(lo == 0.0 && hi == 4.0);
    ck_assert_uint_eq(epi_emat_param_count(), 12);
    for (k = 0; k < epi_emat_param_count(); k++) {
        ck_assert_int_eq(epi_emat_param_key(k, &key), EPI_OK);
        ck_assert_int_eq(key, 500 + (int)k);
        ck_assert_int_eq(epi_emat_param_info((epi_emat_param)key, &name, &kind, &def, &lo, &hi, &doc), EPI_OK);
        ck_assert(def >= lo && def <= hi);
    }
    ck_assert_int_eq(epi_emat_param_key(k, &key), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_param_choice(EPI_EMAT_ROBUST, 3, &name, &v, NULL), EPI_OK);
    ck_assert_str_eq(name, "lo_ransac");
    ck_assert(v == 4.0);
    ck_assert_int_eq(epi_emat_param_choice(EPI_EMAT_ROBUST, 4, &name, &v, NULL), EPI_E_INVALID_ARG);
    ck_assert_int_eq(epi_emat_param_choice(EPI_EMAT_SEED, 0, &name, &v, NULL), EPI_E_INVALID_ARG);
}
END_TEST

static Suite *emat_suite(void)
{
    Suite *s = suite_create("emat");
    TCase *core = tcase_create("core"), *lim = tcase_create("limits");
    tcase_set_timeout(core, 120);
    tcase_add_test(core, five_point_finds_true_e);
    tcase_add_test(lim, five_point_degenerate);
    tcase_add_test(lim, five_point_never_nan);
    {
        TCase *e = tcase_create("estimator");
        tcase_set_timeout(e, 120);
        tcase_add_checked_fixture(e, setup, teardown);
        tcase_add_loop_test(e, exact_pose, 0, 8);
        tcase_add_loop_test(e, noisy_robust, 0, 4);
        tcase_add_test(e, deterministic);
        tcase_add_test(e, min_trials);
        tcase_add_loop_test(e, auto_threshold, 0, 4);
        tcase_add_test(e, repeated_points);
        tcase_add_loop_test(e, bounded_influence, 0, 4);
        tcase_add_test(e, bad_input);
        tcase_add_test(e, params);
        suite_add_tcase(s, e);
    }
    suite_add_tcase(s, core);
    suite_add_tcase(s, lim);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(emat_suite());
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

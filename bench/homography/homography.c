/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/homography: homography estimation and the motion from it.
 *
 *   homography [--trials T] [--n N] [--seed S] [--dump DIR]
 *
 * 1. Accuracy: planar scenes tilted 0, 30 and 60 degrees from
 *    fronto-parallel, sigma 0.5, 1, 2 px, N points: D = sqrt(mean |P (H^ -
 *    H)|^2) of the unit-norm H (P the projection orthogonal to H, H^ signed
 *    like H) against D_KCR = sqrt(trace) of epi_hmat_kcr_bound, for our
 *    DLT, optimal (FNS) and Gold Standard fits and LO-RANSAC + optimal, and
 *    OpenCV's findHomography (0, LMEDS, RANSAC, USAC_MAGSAC; thresholds: ours
 *    3.5 sigma on the Sampson distance, OpenCV's 5 sigma)
 *    on the same data in the same run; mean time per call.
 * 2. Pose from a planar scene with known K: rotation error (deg) and the
 *    error of t / d (|t^ - t| over |t|, and its angle) of our optimal H +
 *    epi_hmat_decompose (its first solution; "either" = the better of two
 *    when it reports two) against findHomography(0) + decomposeHomographyMat
 *    with its best of four chosen by the truth.
 * 3. Pure rotation: rotation error of epi_hmat_fit_rotation (the ML
 *    rotation) and of epi_hmat_rotation on our H against
 *    decomposeHomographyMat (best by truth); the focal length of
 *    epi_hmat_rotation_focal with f unknown: the fractions of trials whose
 *    error is within 1 and 1.96 of its reported sd (68% and 95% expected).
 * --dump DIR writes the noisy data, the truth and our D per cell for
 * poselib_h.py (PoseLib on the same data).
 * Timings are taken on a shared machine: compare ratios within one run.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "epipolar.h"
#include "planar.h"
#ifdef EPI_BENCH_OPENCV
#include "opencv_h.h"
#endif

#define PI 3.14159265358979323846
#define NOURS 4
#define NCV 4
#define NCOL (NOURS + NCV)

static const char *col_name[NCOL] = { "dlt", "optimal", "gold", "lo+opt", "cv:0", "cv:LMEDS", "cv:RANSAC",
                                      "cv:MAGSAC" };

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e6 * (double)ts.tv_sec + 1e-3 * (double)ts.tv_nsec;
}

/* |P (H^ - H)|^2 with H^ normalised and signed like H */
static double herr2(const double *Hs, const double *H)
{
    double h[9], nrm = 0, dot = 0, e2 = 0, c = 0;
    int k;
    for (k = 0; k < 9; k++)
        nrm += Hs[k] * Hs[k];
    nrm = sqrt(nrm);
    for (k = 0; k < 9; k++) {
        h[k] = Hs[k] / nrm;
        dot += h[k] * H[k];
    }
    for (k = 0; k < 9; k++)
        h[k] = (dot < 0 ? -h[k] : h[k]) - H[k];
    for (k = 0; k < 9; k++)
        c += h[k] * H[k];
    for (k = 0; k < 9; k++)
        e2 += (h[k] - c * H[k]) * (h[k] - c * H[k]);
    return e2;
}

static double rot_err_deg(const double *A, const double *B)
{
    double tr = 0;
    int i, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            tr += A[3 * i + k] * B[3 * i + k];
    tr = (tr - 1.0) / 2.0;
    tr = tr > 1 ? 1 : (tr < -1 ? -1 : tr);
    return acos(tr) * 180.0 / PI;
}

static double t_err_rel(const double *a, const double *b)
{
    double d = 0, nb = 0;
    int k;
    for (k = 0; k < 3; k++) {
        d += (a[k] - b[k]) * (a[k] - b[k]);
        nb += b[k] * b[k];
    }
    return sqrt(d / nb);
}

static double angle_deg(const double *a, const double *b)
{
    double d = 0, na = 0, nb = 0, c;
    int k;
    for (k = 0; k < 3; k++) {
        d += a[k] * b[k];
        na += a[k] * a[k];
        nb += b[k] * b[k];
    }
    c = d / sqrt(na * nb);
    c = c > 1 ? 1 : (c < -1 ? -1 : c);
    return acos(c) * 180.0 / PI;
}

static void noisy(epi_synth_rng *r, const double *a, const double *b, size_t n, double sigma, double *a_out,
                  double *b_out)
{
    size_t i;
    for (i = 0; i < 2 * n; i++) {
        a_out[i] = a[i] + sigma * epi_synth_gauss(r);
        b_out[i] = b[i] + sigma * epi_synth_gauss(r);
    }
}

/* --dump: one file per cell, "n trials sigma", K1, R, t (one line each),
 * then per trial 2n lines "x1[i] x2[i]" of the noisy coordinates */
static FILE *dump_open(const char *dir, const char *name, const epi_planar_scene *s, int trials, double sigma)
{
    char path[1024];
    FILE *f;
    int k;
    if (dir == NULL)
        return NULL;
    snprintf(path, sizeof path, "%s/%s.txt", dir, name);
    f = fopen(path, "w");
    if (f == NULL)
        return NULL;
    fprintf(f, "%lu %d %.17g\n", (unsigned long)s->n, trials, sigma);
    for (k = 0; k < 9; k++)
        fprintf(f, "%.17g%c", s->K1[k], k == 8 ? '\n' : ' ');
    for (k = 0; k < 9; k++)
        fprintf(f, "%.17g%c", s->R[k], k == 8 ? '\n' : ' ');
    for (k = 0; k < 3; k++)
        fprintf(f, "%.17g%c", s->t[k], k == 2 ? '\n' : ' ');
    return f;
}

static void dump_points(FILE *f, const double *x1, const double *x2, size_t n)
{
    size_t i;
    if (f == NULL)
        return;
    for (i = 0; i < 2 * n; i++)
        fprintf(f, "%.17g %.17g\n", x1[i], x2[i]);
}

static epi_status ours(int col, const double *x1, const double *x2, size_t n, double sigma, double *H)
{
    epi_hmat *e = epi_hmat_create();
    epi_status st;
    if (e == NULL)
        return EPI_E_NO_MEMORY;
    epi_hmat_set_param(e, EPI_HMAT_METHOD, col == 0 ? EPI_HMAT_METHOD_DLT
                                           : col == 2 ? EPI_HMAT_METHOD_GOLD_STANDARD
                                                      : EPI_HMAT_METHOD_OPTIMAL);
    if (col == 3) { /* the threshold at 3.5 sigma: chi^2(2) keeps 99.8% of the inliers */
        epi_hmat_set_param(e, EPI_HMAT_ROBUST, EPI_HMAT_ROBUST_LO_RANSAC);
        epi_hmat_set_param(e, EPI_HMAT_ROBUST_THRESHOLD, 3.5 * sigma);
    }
    st = epi_hmat_estimate(e, x1, x2, n, H);
    epi_hmat_free(e);
    return st;
}

/* OpenCV's robust methods get a wider threshold, 5 sigma on its one-image
 * reprojection error (generous: fewer inliers lost) */
static int run_col(int col, const double *x1, const double *x2, size_t n, double sigma, double *H)
{
    if (col < NOURS)
        return ours(col, x1, x2, n, sigma, H) >= 0 ? 0 : -1;
#ifdef EPI_BENCH_OPENCV
    return epi_bench_cv_find_homography(col - NOURS, x1, x2, n, 5.0 * sigma, H);
#else
    (void)H;
    (void)sigma;
    return -1;
#endif
}

static const double motion_rot[3] = { 0.05, -0.15, 0.02 }, motion_t[3] = { -0.3, 0.05, 0.05 };

static void accuracy(int trials, size_t n, unsigned long seed, const char *dump)
{
    static const double tilts[3] = { 0, 30, 60 }, sigmas[3] = { 0.5, 1.0, 2.0 };
    static double x1[1024], x2[1024];
    int it, is, t, c;
    printf("1. accuracy of H: D / D_KCR (%d trials, N = %lu), mean time per call in us\n", trials,
           (unsigned long)n);
    printf("%5s %5s %10s", "tilt", "sigma", "D_KCR");
    for (c = 0; c < NCOL; c++)
        printf(" %9s", col_name[c]);
    printf("\n");
    for (it = 0; it < 3; it++)
        for (is = 0; is < 3; is++) {
            epi_planar_scene s;
            epi_synth_rng r;
            double V[81], dkcr = 0, sum[NCOL] = { 0 }, us[NCOL] = { 0 };
            int ok[NCOL] = { 0 };
            FILE *f = NULL;
            epi_synth_seed(&r, seed + 100 * (unsigned long)it + (unsigned long)is);
            epi_planar_make(&s, &r, n, tilts[it], motion_rot, motion_t, 600.0);
            if (epi_hmat_kcr_bound(s.x1, s.x2, s.n, s.H, sigmas[is], V) < 0) {
                printf("KCR failed\n");
                return;
            }
            for (c = 0; c < 9; c++)
                dkcr += V[10 * c];
            dkcr = sqrt(dkcr);
            {
                char name[64];
                snprintf(name, sizeof name, "acc_t%02d_s%.1f", (int)tilts[it], sigmas[is]);
                f = dump_open(dump, name, &s, trials, sigmas[is]);
            }
            for (t = 0; t < trials; t++) {
                noisy(&r, s.x1, s.x2, s.n, sigmas[is], x1, x2);
                dump_points(f, x1, x2, s.n);
                for (c = 0; c < NCOL; c++) {
                    double H[9], t0 = now_us();
                    if (run_col(c, x1, x2, s.n, sigmas[is], H) == 0) {
                        us[c] += now_us() - t0;
                        sum[c] += herr2(H, s.H);
                        ok[c]++;
                    }
                }
            }
            printf("%5.0f %5.1f %10.3e", tilts[it], sigmas[is], dkcr);
            for (c = 0; c < NCOL; c++) {
                if (ok[c] == trials)
                    printf(" %9.4f", sqrt(sum[c] / ok[c]) / dkcr);
                else
                    printf(" %9s", ok[c] ? "fails" : "-");
            }
            printf("\n%22s", "us/call");
            for (c = 0; c < NCOL; c++)
                printf(" %9.1f", ok[c] ? us[c] / ok[c] : 0.0);
            printf("\n");
            if (f != NULL) { /* the truth and our figures, for poselib_h.py */
                for (c = 0; c < 9; c++)
                    fprintf(f, "H %.17g\n", s.H[c]);
                fprintf(f, "D_KCR %.17g\n", dkcr);
                for (c = 0; c < NCOL; c++)
                    fprintf(f, "%s %.17g %.17g\n", col_name[c], ok[c] == trials ? sqrt(sum[c] / ok[c]) / dkcr : -1.0,
                            ok[c] ? us[c] / ok[c] : -1.0);
                fclose(f);
            }
        }
}

/* the best of m solutions by the truth: the least rotation + direction error */
static int best_by_truth(int m, const double *R, const double *t, const epi_planar_scene *s)
{
    int k, best = 0;
    double be = HUGE_VAL;
    for (k = 0; k < m; k++) {
        double e = rot_err_deg(R + 9 * k, s->R) + angle_deg(t + 3 * k, s->t);
        if (e < be) {
            be = e;
            best = k;
        }
    }
    return best;
}

static void pose(int trials, size_t n, unsigned long seed, const char *dump)
{
    static const double tilts[3] = { 0, 30, 60 };
    static double x1[1024], x2[1024];
    int it, t;
    printf("\n2. pose from a planar scene, known K, sigma = 1 px, N = %lu, %d trials: mean errors\n",
           (unsigned long)n, trials);
    printf("%5s | %-28s | %-28s | %-28s | %s\n", "tilt", "ours first: R deg, t rel, t deg",
           "ours either of two", "OpenCV best of 4 by truth", "two-fold ambiguous");
    for (it = 0; it < 3; it++) {
        epi_planar_scene s;
        epi_synth_rng r;
        double e[3][3] = { { 0 } };
        int amb = 0, ok = 0, cvok = 0;
        epi_synth_seed(&r, seed + 7 + (unsigned long)it);
        FILE *f;
        char name[64];
        epi_planar_make(&s, &r, n, tilts[it], motion_rot, motion_t, 600.0);
        snprintf(name, sizeof name, "pose_t%02d", (int)tilts[it]);
        f = dump_open(dump, name, &s, trials, 1.0);
        for (t = 0; t < trials; t++) {
            double H[9], R[18], tt[6], nn[6];
            int count, k;
            noisy(&r, s.x1, s.x2, s.n, 1.0, x1, x2);
            dump_points(f, x1, x2, s.n);
            if (ours(1, x1, x2, s.n, 1.0, H) < 0 ||
                epi_hmat_decompose(H, s.K1, s.K2, x1, x2, s.n, R, tt, nn, &count) < 0)
                continue;
            ok++;
            amb += count == 2;
            e[0][0] += rot_err_deg(R, s.R);
            e[0][1] += t_err_rel(tt, s.t);
            e[0][2] += angle_deg(tt, s.t);
            k = best_by_truth(count, R, tt, &s);
            e[1][0] += rot_err_deg(R + 9 * k, s.R);
            e[1][1] += t_err_rel(tt + 3 * k, s.t);
            e[1][2] += angle_deg(tt + 3 * k, s.t);
#ifdef EPI_BENCH_OPENCV
            {
                double Hc[9], Rc[36], tc[12], nc[12];
                int m;
                if (epi_bench_cv_find_homography(0, x1, x2, s.n, 3.0, Hc) == 0 &&
                    (m = epi_bench_cv_decompose(Hc, s.K1, Rc, tc, nc)) > 0) {
                    k = best_by_truth(m, Rc, tc, &s);
                    e[2][0] += rot_err_deg(Rc + 9 * k, s.R);
                    e[2][1] += t_err_rel(tc + 3 * k, s.t);
                    e[2][2] += angle_deg(tc + 3 * k, s.t);
                    cvok++;
                }
            }
#endif
        }
        printf("%5.0f | %8.4f %9.5f %9.4f | %8.4f %9.5f %9.4f | %8.4f %9.5f %9.4f | %d of %d\n", tilts[it],
               e[0][0] / ok, e[0][1] / ok, e[0][2] / ok, e[1][0] / ok, e[1][1] / ok, e[1][2] / ok,
               cvok ? e[2][0] / cvok : NAN, cvok ? e[2][1] / cvok : NAN, cvok ? e[2][2] / cvok : NAN, amb, ok);
        if (f != NULL) {
            fprintf(f, "ours %.17g %.17g %.17g\n", e[0][0] / ok, e[0][1] / ok, e[0][2] / ok);
            fclose(f);
        }
    }
}

/* The 0.975 quantile of Student's t with nu degrees of freedom (Cornish-Fisher
 * expansion about the normal quantile; 1e-5 accurate for nu >= 20): the sd
 * uses sigma^2 estimated from 2N - 4 residuals, so f +- t sd is the 95%
 * interval (f +- 1.96 sd covers 94.9% at N = 100). */
static double t975(double nu)
{
    const double z = 1.959963984540054, z3 = z * z * z, z5 = z3 * z * z;
    return z + (z3 + z) / (4.0 * nu) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * nu * nu);
}

static void rotation(int trials, size_t n, unsigned long seed, const char *dump)
{
    const double tq = t975(2.0 * (double)n - 4.0);
    static const double sigmas[3] = { 0.5, 1.0, 2.0 }, zero[3] = { 0, 0, 0 };
    static double x1[1024], x2[1024];
    int is, t;
    printf("\n3. pure rotation, N = %lu, %d trials: mean rotation error (deg); focal length with f unknown\n",
           (unsigned long)n, trials);
    printf("%5s %12s %12s %12s %12s %10s %10s %10s %10s\n", "sigma", "ours fit R", "ours R of H", "OpenCV R",
           "ours f: err", "mean sd", "<= 1 sd", "<= 1.96 sd", "<= t sd");
    for (is = 0; is < 3; is++) {
        epi_planar_scene s;
        epi_synth_rng r;
        double eo = 0, eh = 0, ec = 0, ef = 0, esd = 0;
        int ok = 0, okh = 0, cvok = 0, fok = 0, in1 = 0, in2 = 0, in_t = 0;
        epi_synth_seed(&r, seed + 31 + (unsigned long)is);
        FILE *fd;
        char name[64];
        epi_planar_make(&s, &r, n, 0.0, motion_rot, zero, 600.0);
        snprintf(name, sizeof name, "rot_s%.1f", sigmas[is]);
        fd = dump_open(dump, name, &s, trials, sigmas[is]);
        for (t = 0; t < trials; t++) {
            double H[9], R[9], f, sd, pp[2] = { 300.0, 300.0 };
            noisy(&r, s.x1, s.x2, s.n, sigmas[is], x1, x2);
            dump_points(fd, x1, x2, s.n);
            if (ours(1, x1, x2, s.n, 1.0, H) >= 0 && epi_hmat_rotation(H, s.K1, s.K2, R) >= 0) {
                eh += rot_err_deg(R, s.R);
                okh++;
            }
            if (epi_hmat_fit_rotation(x1, x2, s.n, s.K1, s.K2, R) >= 0) {
                eo += rot_err_deg(R, s.R);
                ok++;
            }
            if (epi_hmat_rotation_focal(x1, x2, s.n, pp, &f, &sd, NULL) >= 0) {
                ef += fabs(f - s.f);
                esd += sd;
                in1 += fabs(f - s.f) <= sd;
                in2 += fabs(f - s.f) <= 1.96 * sd;
                in_t += fabs(f - s.f) <= tq * sd;
                fok++;
            }
#ifdef EPI_BENCH_OPENCV
            {
                double Hc[9], Rc[36], tc[12], nc[12];
                int m, k;
                if (epi_bench_cv_find_homography(0, x1, x2, s.n, 3.0, Hc) == 0 &&
                    (m = epi_bench_cv_decompose(Hc, s.K1, Rc, tc, nc)) > 0) {
                    double be = HUGE_VAL;
                    for (k = 0; k < m; k++)
                        be = fmin(be, rot_err_deg(Rc + 9 * k, s.R));
                    ec += be;
                    cvok++;
                }
            }
#endif
        }
        printf("%5.1f %12.5f %12.5f %12.5f %12.3f %10.3f %9.1f%% %9.1f%% %9.1f%%\n", sigmas[is], eo / ok, eh / okh,
               cvok ? ec / cvok : NAN, ef / fok, esd / fok, 100.0 * in1 / fok, 100.0 * in2 / fok,
               100.0 * in_t / fok);
        if (fd != NULL) {
            fprintf(fd, "ours %.17g\n", eo / ok);
            fclose(fd);
        }
    }
    printf("t = %.4f (0.975 quantile of Student's t, %lu degrees of freedom); Monte-Carlo standard error of a "
           "95%% coverage: %.2f%%\n", tq, (unsigned long)(2 * n - 4), 100.0 * sqrt(0.95 * 0.05 / trials));
}

int main(int argc, char **argv)
{
    int trials = 1000, i;
    size_t n = 100;
    unsigned long seed = 1;
    const char *dump = NULL, *sections = "1,2,3";
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--trials") && i + 1 < argc)
            trials = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--n") && i + 1 < argc)
            n = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc)
            seed = strtoul(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--dump") && i + 1 < argc)
            dump = argv[++i];
        else if (!strcmp(argv[i], "--sections") && i + 1 < argc)
            sections = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--trials T] [--n N] [--seed S] [--dump DIR] [--sections 1,2,3]\n", argv[0]);
            return 2;
        }
    }
    if (trials < 1 || n < 8 || n > 512) {
        fprintf(stderr, "trials >= 1, 8 <= n <= 512\n");
        return 2;
    }
#ifdef EPI_BENCH_OPENCV
    printf("OpenCV %s in the same process\n", epi_bench_cv_version());
#else
    printf("OpenCV not built in: its columns stay empty\n");
#endif
    if (strchr(sections, '1') != NULL)
        accuracy(trials, n, seed, dump);
    if (strchr(sections, '2') != NULL)
        pose(trials, n, seed, dump);
    if (strchr(sections, '3') != NULL)
        rotation(trials, n, seed, dump);
    return 0;
}

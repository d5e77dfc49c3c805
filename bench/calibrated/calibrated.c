/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench/calibrated: pose from calibrated views, against the calibrated KCR
 * bound (epi_emat_kcr_bound) and OpenCV's findEssentialMat + recoverPose
 * (RANSAC and USAC_MAGSAC, same process, same data).
 *
 * Scenes: two cameras with non-square, skewed K (640 x 480 px), a random
 * rotation of up to 15 degrees, a random unit translation, N points at
 * depth 3..12 seen by both, Gaussian noise sigma px on every coordinate,
 * a fraction of the correspondences replaced by uniform random points of
 * image 2 (mismatches). "epi_emat defaults" (the reference of the ratio
 * columns) runs with every parameter at its default: the automatic
 * threshold, which is not told sigma. OpenCV (and, with --fixed, epi_emat)
 * gets the inlier threshold FACTOR x sigma px (OpenCV in normalised units:
 * px / mean focal length).
 * Success: rotation and translation errors both within 5 x the square
 * root of their KCR bound (the traces of its 3 x 3 blocks). On outlier-free
 * data, also, over KT trials: the RMS pose error of the refit (robust
 * "none", the other parameters at their defaults) over the bound's, and
 * the covariance's predicted error over the Monte Carlo one, each with its
 * standard error (delta method for a ratio of sums).
 *
 * Usage: calibrated [--trials T] [--kcr-trials KT] [--n N,...] [--outliers f,...]
 *                   [--sigma s,...] [--factor F] [--gold 0|1] [--fixed] [--save DIR] [--no-opencv]
 * --gold sets EPI_EMAT_GOLD_STANDARD on every epi_emat handle (default: the
 * library's default). --save writes each configuration's scenes for
 * bench/calibrated/run_poselib.py (calibrated_*.bin) and, beside them, the
 * pose and time of "epi_emat defaults" on each (calibrated_*.ours: R, t,
 * ms per trial, 13 doubles; R NaN when it failed).
 */
#define _XOPEN_SOURCE 700 /* clock_gettime */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "epipolar.h"
#ifdef EPI_BENCH_OPENCV
#  include "opencv_calibrated.h"
#endif

#define MAXN 2000
#define MAXLIST 8

static const double K1[9] = { 800.0, 3.0, 330.0, 0.0, 760.0, 250.0, 0.0, 0.0, 1.0 };
static const double K2[9] = { 720.0, -2.0, 310.0, 0.0, 690.0, 235.0, 0.0, 0.0, 1.0 };

/* ------------------------------------------------------------ random */

static uint64_t rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double uniform(uint64_t *s) { return (double)(rng_next(s) >> 11) * 0x1p-53; }
static double gauss(uint64_t *s)
{
    double u = uniform(s), v = uniform(s);
    return sqrt(-2.0 * log(1.0 - u)) * cos(6.283185307179586 * v);
}

/* CPU time of this thread: a shared, loaded machine stretches wall-clock
 * time by the other jobs' share; every method runs on this thread (OpenCV
 * set sequential) */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}
static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n == 0 ? NAN : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

/* ------------------------------------------------------------ geometry */

static void rot_from_vec(const double w[3], double R[9])
{
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), k[3], c, s, v;
    k[0] = w[0] / th; k[1] = w[1] / th; k[2] = w[2] / th;
    c = cos(th); s = sin(th); v = 1.0 - c;
    R[0] = c + k[0] * k[0] * v;        R[1] = k[0] * k[1] * v - k[2] * s; R[2] = k[0] * k[2] * v + k[1] * s;
    R[3] = k[1] * k[0] * v + k[2] * s; R[4] = c + k[1] * k[1] * v;        R[5] = k[1] * k[2] * v - k[0] * s;
    R[6] = k[2] * k[0] * v - k[1] * s; R[7] = k[2] * k[1] * v + k[0] * s; R[8] = c + k[2] * k[2] * v;
}

/* angle of A B^T, radians */
static double rot_angle(const double A[9], const double B[9])
{
    double c = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        c += A[i] * B[i];
    c = 0.5 * (c - 1.0);
    return acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c));
}

static double t_angle(const double a[3], const double b[3])
{
    double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) /
               sqrt((a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
    return acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c));
}

typedef struct scene {
    size_t n;
    double R[9], t[3];
    double x1[2 * MAXN], x2[2 * MAXN];   /* observed, px */
    double X1[2 * MAXN], X2[2 * MAXN];   /* true projections of the inliers (first m) */
    size_t m;
    double bound_r, bound_t;             /* sqrt of the KCR traces, radians */
} scene;

static void project(const double K[9], const double P[3], double x[2])
{
    x[0] = (K[0] * P[0] + K[1] * P[1]) / P[2] + K[2];
    x[1] = K[4] * P[1] / P[2] + K[5];
}

static int make_scene(scene *sc, size_t n, double outliers, double sigma, uint64_t seed)
{
    uint64_t s = seed;
    double w[3], nt = 0.0, cov[36];
    size_t i;
    int k;
    for (k = 0; k < 3; k++)
        w[k] = gauss(&s);
    nt = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    for (k = 0; k < 3; k++)
        w[k] *= (0.262 * uniform(&s) + 1e-3) / nt; /* up to 15 degrees */
    rot_from_vec(w, sc->R);
    nt = 0.0;
    for (k = 0; k < 3; k++) {
        sc->t[k] = gauss(&s);
        nt += sc->t[k] * sc->t[k];
    }
    for (k = 0; k < 3; k++)
        sc->t[k] /= sqrt(nt);
    sc->n = n;
    sc->m = 0;
    for (i = 0; i < n;) {
        double u = 640.0 * uniform(&s), v = 480.0 * uniform(&s), z = 3.0 + 9.0 * uniform(&s), P[3], Q[3], a[2],
               b[2];
        int out = uniform(&s) < outliers, tries = 0;
        P[1] = (v - K1[5]) / K1[4];
        P[0] = (u - K1[2] - K1[1] * P[1]) / K1[0];
        P[0] *= z; P[1] *= z; P[2] = z;
        for (k = 0; k < 3; k++)
            Q[k] = sc->R[3 * k] * P[0] + sc->R[3 * k + 1] * P[1] + sc->R[3 * k + 2] * P[2] + sc->t[k];
        if (Q[2] < 0.5)
            continue;
        project(K1, P, a);
        project(K2, Q, b);
        if (b[0] < 0.0 || b[0] > 640.0 || b[1] < 0.0 || b[1] > 480.0) {
            if (++tries > 100000)
                return -1;
            continue;
        }
        sc->x1[2 * i] = a[0] + sigma * gauss(&s);
        sc->x1[2 * i + 1] = a[1] + sigma * gauss(&s);
        if (out) {
            sc->x2[2 * i] = 640.0 * uniform(&s);
            sc->x2[2 * i + 1] = 480.0 * uniform(&s);
        } else {
            sc->x2[2 * i] = b[0] + sigma * gauss(&s);
            sc->x2[2 * i + 1] = b[1] + sigma * gauss(&s);
            memcpy(sc->X1 + 2 * sc->m, a, sizeof a);
            memcpy(sc->X2 + 2 * sc->m, b, sizeof b);
            sc->m++;
        }
        i++;
    }
    if (sc->m < 5 || epi_emat_kcr_bound(sc->X1, sc->X2, sc->m, K1, K2, sc->R, sc->t, sigma, cov) != EPI_OK)
        return -1;
    sc->bound_r = sqrt(cov[0] + cov[7] + cov[14]);
    sc->bound_t = sqrt(cov[21] + cov[28] + cov[35]);
    return 0;
}

/* ------------------------------------------------------------ methods */

enum { M_EPI_AUTO, M_EPI, M_EPI_NONE, M_CV_RANSAC, M_CV_MAGSAC, NMETH };
static const char *mname[NMETH] = { "epi_emat defaults (automatic threshold)", "epi_emat lo_ransac, fixed threshold",
                                    "epi_emat none (refit on all)",
                                    "OpenCV findEssentialMat RANSAC + recoverPose",
                                    "OpenCV findEssentialMat USAC_MAGSAC + recoverPose" };

typedef struct stats {
    double *er, *et, *tm;
    long ok, runs, fail;
    double *e2, *b2, *p2; /* outlier-free refit, per trial: err^2, trace of the bound, trace of the covariance */
} stats;

/* sqrt(sum a / sum b) and its standard error over k trials: the ratio
 * estimator's variance sum (a_i - r^2 b_i)^2 / (sum b)^2 for r^2, then
 * d sqrt(r^2) = d(r^2) / (2 r) */
static double ratio_se(const double *a, const double *b, long k, double *se_out)
{
    double sa = 0.0, sb = 0.0, r2, v = 0.0;
    long i;
    for (i = 0; i < k; i++) {
        sa += a[i];
        sb += b[i];
    }
    r2 = sa / sb;
    for (i = 0; i < k; i++)
        v += (a[i] - r2 * b[i]) * (a[i] - r2 * b[i]);
    *se_out = sqrt(v) / sb / (2.0 * sqrt(r2));
    return sqrt(r2);
}

#ifdef EPI_BENCH_OPENCV /* OpenCV's solver takes normalised coordinates */
static void normalise(const double K[9], const double *x, double *y, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        y[2 * i + 1] = (x[2 * i + 1] - K[5]) / K[4];
        y[2 * i] = (x[2 * i] - K[2] - K[1] * y[2 * i + 1]) / K[0];
    }
}
#endif

/* one method on one scene: R, t, time; 0 or -1 */
static int run(int m, epi_emat *h, const scene *sc, double thr, double R[9], double t[3], double *sec,
               double cov[36])
{
    double E[9], t0 = now_s();
    int rc = -1;
    epi_status st;
    if (m == M_EPI || m == M_EPI_AUTO || m == M_EPI_NONE) {
        st = epi_emat_estimate(h, sc->x1, sc->x2, sc->n, K1, K2, E);
        if (st >= 0 && epi_emat_pose(h, R, t) == EPI_OK)
            rc = 0;
        *sec = now_s() - t0;
        if (rc == 0 && cov != NULL && epi_emat_covariance(h, cov) != EPI_OK)
            memset(cov, 0, 36 * sizeof(double));
        return rc;
    }
#ifdef EPI_BENCH_OPENCV
    {
        static double y1[2 * MAXN], y2[2 * MAXN];
        const double f = 0.25 * (K1[0] + K1[4] + K2[0] + K2[4]);
        normalise(K1, sc->x1, y1, sc->n);
        normalise(K2, sc->x2, y2, sc->n);
        rc = epi_bench_cv_pose(y1, y2, sc->n, m == M_CV_MAGSAC ? EPI_BENCH_CV_MAGSAC : EPI_BENCH_CV_RANSAC,
                               thr / f, R, t);
    }
#else
    (void)thr;
#endif
    *sec = now_s() - t0;
    return rc;
}

static void save_scene(FILE *fp, const scene *sc)
{
    fwrite(K1, sizeof(double), 9, fp);
    fwrite(K2, sizeof(double), 9, fp);
    fwrite(sc->R, sizeof(double), 9, fp);
    fwrite(sc->t, sizeof(double), 3, fp);
    fwrite(&sc->bound_r, sizeof(double), 1, fp);
    fwrite(&sc->bound_t, sizeof(double), 1, fp);
    fwrite(sc->x1, sizeof(double), 2 * sc->n, fp);
    fwrite(sc->x2, sizeof(double), 2 * sc->n, fp);
}

static int parse_list(const char *s, double *v)
{
    int k = 0;
    char *end;
    while (*s != '\0' && k < MAXLIST) {
        v[k++] = strtod(s, &end);
        if (end == s)
            return -1;
        s = *end == ',' ? end + 1 : end;
    }
    return k;
}

static void usage(void)
{
    fprintf(stderr, "usage: calibrated [--trials T] [--kcr-trials KT] [--n N,...] [--outliers f,...] [--sigma s,...] "
                    "[--factor F] [--gold 0|1] [--fixed] [--save DIR] [--no-opencv]\n");
    exit(2);
}

int main(int argc, char **argv)
{
    double ns[MAXLIST] = { 100, 1000 }, outs[MAXLIST] = { 0.0, 0.1, 0.3, 0.5, 0.7 }, sigs[MAXLIST] = { 0.5, 1.0, 2.0 };
    int nn = 2, no = 5, nsg = 3, trials = 500, kcr_trials = -1, gold = -1, fixed = 0, use_cv = 1, a, b, c, i, m;
    double factor = 2.5;
    const char *save = NULL;
    static scene sc;
    epi_emat *h[3];
    stats st[NMETH];
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--no-opencv") == 0)
            use_cv = 0;
        else if (strcmp(argv[i], "--fixed") == 0)
            fixed = 1;
        else if (i + 1 < argc && strcmp(argv[i], "--trials") == 0)
            trials = atoi(argv[++i]);
        else if (i + 1 < argc && strcmp(argv[i], "--kcr-trials") == 0)
            kcr_trials = atoi(argv[++i]);
        else if (i + 1 < argc && strcmp(argv[i], "--gold") == 0)
            gold = atoi(argv[++i]);
        else if (i + 1 < argc && strcmp(argv[i], "--factor") == 0)
            factor = atof(argv[++i]);
        else if (i + 1 < argc && strcmp(argv[i], "--save") == 0)
            save = argv[++i];
        else if (i + 1 < argc && strcmp(argv[i], "--n") == 0)
            nn = parse_list(argv[++i], ns);
        else if (i + 1 < argc && strcmp(argv[i], "--outliers") == 0)
            no = parse_list(argv[++i], outs);
        else if (i + 1 < argc && strcmp(argv[i], "--sigma") == 0)
            nsg = parse_list(argv[++i], sigs);
        else
            usage();
    }
    if (kcr_trials < 0)
        kcr_trials = trials;
    if (trials < 1 || kcr_trials < 1 || nn < 1 || no < 1 || nsg < 1 || !(factor > 0.0) || gold < -1 || gold > 1)
        usage();
    for (a = 0; a < nn; a++)
        if (ns[a] < 5 || ns[a] > MAXN)
            usage();
#ifndef EPI_BENCH_OPENCV
    use_cv = 0;
#else
    if (use_cv)
        epi_bench_cv_cal_sequential();
#endif
    h[0] = epi_emat_create();
    h[1] = epi_emat_create();
    h[2] = epi_emat_create(); /* every parameter at its default */
    if (h[0] == NULL || h[1] == NULL || h[2] == NULL)
        return 1;
    epi_emat_set_param(h[1], EPI_EMAT_ROBUST, EPI_EMAT_ROBUST_NONE);
    if (gold >= 0)
        for (i = 0; i < 3; i++)
            epi_emat_set_param(h[i], EPI_EMAT_GOLD_STANDARD, gold);
    for (m = 0; m < NMETH; m++) {
        const size_t cap = (size_t)(trials > kcr_trials ? trials : kcr_trials);
        st[m].er = (double *)malloc(cap * sizeof(double));
        st[m].et = (double *)malloc(cap * sizeof(double));
        st[m].tm = (double *)malloc(cap * sizeof(double));
        st[m].e2 = (double *)malloc(cap * sizeof(double));
        st[m].b2 = (double *)malloc(cap * sizeof(double));
        st[m].p2 = (double *)malloc(cap * sizeof(double));
        if (st[m].er == NULL || st[m].et == NULL || st[m].tm == NULL || st[m].e2 == NULL || st[m].b2 == NULL ||
            st[m].p2 == NULL)
            return 1;
    }
    {
        double g = 0.0;
        epi_emat_get_param(h[2], EPI_EMAT_GOLD_STANDARD, &g);
        printf("# bench/calibrated: %d trials per configuration (%d for the refit against the bound), epi_emat "
               "defaults with the automatic threshold, gold_standard %d; OpenCV%s at %.2f sigma px%s\n\n",
               trials, kcr_trials, (int)g, fixed ? " and epi_emat lo_ransac" : "", factor,
               use_cv ? "" : " (OpenCV not compared)");
    }
    printf("Success: rotation and translation errors within 5 x the KCR bound. Errors: median, degrees. "
           "Time: median thread CPU time per call, ms.\n\n");
    printf("| N | mismatches | sigma px | method | success %% | rot err deg | t err deg | ms | rot / ours | t / ours |\n");
    printf("|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|\n");
    for (a = 0; a < nn; a++)
        for (b = 0; b < no; b++)
            for (c = 0; c < nsg; c++) {
                const size_t n = (size_t)ns[a];
                const double thr = factor * sigs[c];
                FILE *fp = NULL, *fo = NULL;
                double med_r[NMETH], med_t[NMETH];
                int tr, ntr = outs[b] > 0.0 || kcr_trials < trials ? trials : kcr_trials;
                if (save != NULL) {
                    char path[1024];
                    int32_t hdr[2] = { (int32_t)n, (int32_t)trials };
                    double sg = sigs[c], fr = outs[b];
                    snprintf(path, sizeof path, "%s/calibrated_n%zu_o%02d_s%.2f.bin", save, n,
                             (int)lround(100.0 * outs[b]), sigs[c]);
                    fp = fopen(path, "wb");
                    snprintf(path + strlen(path) - 4, 6, ".ours");
                    fo = fopen(path, "wb");
                    if (fp == NULL || fo == NULL) {
                        fprintf(stderr, "calibrated: cannot write %s\n", path);
                        return 1;
                    }
                    fwrite(hdr, sizeof hdr, 1, fp);
                    fwrite(&sg, sizeof sg, 1, fp);
                    fwrite(&fr, sizeof fr, 1, fp);
                    fwrite(&thr, sizeof thr, 1, fp);
                }
                for (m = 0; m < NMETH; m++) {
                    st[m].ok = st[m].runs = st[m].fail = 0;
                }
                epi_emat_set_param(h[0], EPI_EMAT_ROBUST_THRESHOLD, thr);
                for (tr = 0; tr < ntr; tr++) {
                    uint64_t seed = 1000003ull * (uint64_t)(a * 100 + b * 10 + c) + (uint64_t)tr;
                    if (make_scene(&sc, n, outs[b], sigs[c], seed) != 0) {
                        fprintf(stderr, "calibrated: scene generation failed\n");
                        return 1;
                    }
                    if (fp != NULL && tr < trials)
                        save_scene(fp, &sc);
                    for (m = 0; m < NMETH; m++) {
                        double R[9], t[3], sec, cov[36], er, et;
                        long k = st[m].runs;
                        if (m == M_EPI_NONE ? outs[b] > 0.0 || tr >= kcr_trials : tr >= trials)
                            continue;
                        if (m == M_EPI && !fixed)
                            continue;
                        if ((m == M_CV_RANSAC || m == M_CV_MAGSAC) && !use_cv)
                            continue;
                        st[m].runs++;
                        if (run(m, h[m == M_EPI_NONE ? 1 : (m == M_EPI_AUTO ? 2 : 0)], &sc, thr, R, t, &sec, m == M_EPI_NONE ? cov : NULL) != 0) {
                            st[m].fail++;
                            st[m].er[k] = st[m].et[k] = HUGE_VAL;
                            st[m].tm[k] = 1e3 * sec;
                            if (m == M_EPI_AUTO && fo != NULL) {
                                const double bad[13] = { NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, 0, 0, 0, 1e3 * sec };
                                fwrite(bad, sizeof(double), 13, fo);
                            }
                            continue;
                        }
                        er = rot_angle(R, sc.R);
                        et = t_angle(t, sc.t);
                        st[m].er[k] = er * 57.29577951308232;
                        st[m].et[k] = et * 57.29577951308232;
                        st[m].tm[k] = 1e3 * sec;
                        st[m].ok += er <= 5.0 * sc.bound_r && et <= 5.0 * sc.bound_t;
                        if (m == M_EPI_AUTO && fo != NULL) {
                            const double ms = 1e3 * sec;
                            fwrite(R, sizeof(double), 9, fo);
                            fwrite(t, sizeof(double), 3, fo);
                            fwrite(&ms, sizeof ms, 1, fo);
                        }
                        if (m == M_EPI_NONE) {
                            int q;
                            double dt2 = 0.0;
                            for (q = 0; q < 3; q++)
                                dt2 += (t[q] - sc.t[q]) * (t[q] - sc.t[q]);
                            st[m].e2[k] = er * er + dt2;
                            st[m].b2[k] = sc.bound_r * sc.bound_r + sc.bound_t * sc.bound_t;
                            st[m].p2[k] = 0.0;
                            for (q = 0; q < 6; q++)
                                st[m].p2[k] += cov[7 * q];
                        }
                    }
                }
                if (fp != NULL)
                    fclose(fp);
                if (fo != NULL)
                    fclose(fo);
                for (m = 0; m < NMETH; m++) {
                    med_r[m] = median(st[m].er, (size_t)st[m].runs);
                    med_t[m] = median(st[m].et, (size_t)st[m].runs);
                }
                for (m = 0; m < NMETH; m++) {
                    if (st[m].runs == 0)
                        continue;
                    printf("| %zu | %.0f%% | %.1f | %s | %.1f | %.4f | %.4f | %.2f | %.2f | %.2f |\n", n,
                           100.0 * outs[b], sigs[c], mname[m], 100.0 * (double)st[m].ok / (double)st[m].runs,
                           med_r[m], med_t[m], median(st[m].tm, (size_t)st[m].runs), med_r[m] / med_r[M_EPI_AUTO],
                           med_t[m] / med_t[M_EPI_AUTO]);
                }
                if (st[M_EPI_NONE].runs > 0 && st[M_EPI_NONE].fail == 0) {
                    double se_b, se_c, rb, rc;
                    const stats *q = &st[M_EPI_NONE];
                    rb = ratio_se(q->e2, q->b2, q->runs, &se_b);
                    rc = ratio_se(q->p2, q->e2, q->runs, &se_c);
                    printf("| | | | refit on outlier-free data, %ld trials: RMS error / KCR bound %.3f +- %.3f, "
                           "covariance-predicted / Monte Carlo error %.3f +- %.3f | | | | | | |\n",
                           q->runs, rb, se_b, rc, se_c);
                } else if (st[M_EPI_NONE].runs > 0) {
                    printf("| | | | refit on outlier-free data: %ld of %ld failed | | | | | | |\n",
                           st[M_EPI_NONE].fail, st[M_EPI_NONE].runs);
                }
                fflush(stdout);
            }
    for (m = 0; m < NMETH; m++) {
        free(st[m].er);
        free(st[m].et);
        free(st[m].tm);
        free(st[m].e2);
        free(st[m].b2);
        free(st[m].p2);
    }
    epi_emat_free(h[0]);
    epi_emat_free(h[1]);
    epi_emat_free(h[2]);
    return 0;
}

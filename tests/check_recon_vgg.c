/* SPDX-License-Identifier: BSD-3-Clause */
/* Two-view reconstruction on real data (Oxford VGG, ../shared/data; issue 3,
 * item 3). Ground truth: P = K [R | t], split by an RQ decomposition; the
 * relative pose is R2 R1^T, t2 - R2 R1^T t1.
 *
 * The true cameras are not the library's ideal pinholes: Merton's have
 * fy/fx = 0.98..1.0, Model House's skew up to 26 px and fy/fx up to 1.08.
 * The focal-length tests use the raw corners with the ground-truth
 * principal points and compare with sqrt(fx fy). The KNOWN tests are the
 * calibrated case: each image is first mapped to the ideal camera the
 * library models, x <- K_ideal K^-1 x with K_ideal = [f 0 cx; 0 f cy; 0 0 1],
 * f = sqrt(fx fy) (what a calibrated user does), and f1, f2 are given.
 * Model House's P/p3d frame is a mirror image (its README): P diag(-1, -1,
 * -1, 1) with -p3d gives proper rotations and positive depths.
 * Exits 77 (skipped) when the data are absent. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vgg.h"


typedef struct gt_cam {
    double K[9], R[9], t[3];
} gt_cam;

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* P (3x4, row-major) = lambda K [R | t], K upper triangular with positive
 * diagonal and K33 = 1, the sign of lambda chosen so that the world point
 * Xw has positive depth. RQ by Gram-Schmidt on the rows from the bottom.
 * @return 0, or -1 if R is not a proper rotation. */
static int gt_from_P(const double P[12], int mirror, const double Xw[3], gt_cam *c)
{
    double M[9], p4[3], lam, w, r1[3], r2[3], r3[3], det, X[3];
    int i;
    for (i = 0; i < 3; i++) {
        M[3 * i] = P[4 * i]; M[3 * i + 1] = P[4 * i + 1]; M[3 * i + 2] = P[4 * i + 2];
        p4[i] = P[4 * i + 3];
        X[i] = mirror ? -Xw[i] : Xw[i];
    }
    if (mirror)
        for (i = 0; i < 9; i++)
            M[i] = -M[i];
    w = dot3(M + 6, X) + p4[2];
    lam = sqrt(dot3(M + 6, M + 6)) * (w > 0 ? 1 : -1);
    for (i = 0; i < 9; i++)
        M[i] /= lam;
    for (i = 0; i < 3; i++)
        p4[i] /= lam;
    memset(c->K, 0, sizeof c->K);
    c->K[8] = 1;
    for (i = 0; i < 3; i++)
        r3[i] = M[6 + i];
    c->K[5] = dot3(M + 3, r3);
    for (i = 0; i < 3; i++)
        r2[i] = M[3 + i] - c->K[5] * r3[i];
    c->K[4] = sqrt(dot3(r2, r2));
    for (i = 0; i < 3; i++)
        r2[i] /= c->K[4];
    c->K[2] = dot3(M, r3);
    c->K[1] = dot3(M, r2);
    for (i = 0; i < 3; i++)
        r1[i] = M[i] - c->K[2] * r3[i] - c->K[1] * r2[i];
    c->K[0] = sqrt(dot3(r1, r1));
    for (i = 0; i < 3; i++) {
        r1[i] /= c->K[0];
        c->R[i] = r1[i]; c->R[3 + i] = r2[i]; c->R[6 + i] = r3[i];
    }
    c->t[2] = p4[2];
    c->t[1] = (p4[1] - c->K[5] * c->t[2]) / c->K[4];
    c->t[0] = (p4[0] - c->K[1] * c->t[1] - c->K[2] * c->t[2]) / c->K[0];
    det = r1[0] * (r2[1] * r3[2] - r2[2] * r3[1]) - r1[1] * (r2[0] * r3[2] - r2[2] * r3[0]) +
          r1[2] * (r2[0] * r3[1] - r2[1] * r3[0]);
    return det > 0 ? 0 : -1;
}

static double gt_focal(const gt_cam *c) { return sqrt(c->K[0] * c->K[4]); }

/* X2 = R X1 + t between the two ground-truth cameras, |t| = 1 */
static void gt_relative(const gt_cam *a, const gt_cam *b, double R[9], double t[3])
{
    int i, j, k;
    double n;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 3; k++)
                s += b->R[3 * i + k] * a->R[3 * j + k];
            R[3 * i + j] = s;
        }
    for (i = 0; i < 3; i++)
        t[i] = b->t[i] - dot3(R + 3 * i, a->t);
    n = sqrt(dot3(t, t));
    for (i = 0; i < 3; i++)
        t[i] /= n;
}

/* map image points to the ideal camera of the same focal length */
static void to_ideal(const gt_cam *c, double *x, size_t n)
{
    double f = gt_focal(c);
    size_t i;
    for (i = 0; i < n; i++) {
        double yn = (x[2 * i + 1] - c->K[5]) / c->K[4];
        double xn = (x[2 * i] - c->K[2] - c->K[1] * yn) / c->K[0];
        x[2 * i] = c->K[2] + f * xn;
        x[2 * i + 1] = c->K[5] + f * yn;
    }
}

/* largest eigenvector of a symmetric 4x4 matrix (cyclic Jacobi) */
static void eig4_max(double A[16], double v_out[4])
{
    double V[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    int sweep, p, q, k, best = 0;
    for (sweep = 0; sweep < 50; sweep++) {
        double off = 0;
        for (p = 0; p < 4; p++)
            for (q = p + 1; q < 4; q++)
                off += A[4 * p + q] * A[4 * p + q];
        if (off < 1e-30)
            break;
        for (p = 0; p < 4; p++)
            for (q = p + 1; q < 4; q++) {
                double th, c, s, t;
                if (fabs(A[4 * p + q]) < 1e-300)
                    continue;
                th = (A[4 * q + q] - A[4 * p + p]) / (2 * A[4 * p + q]);
                t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1));
                c = 1 / sqrt(t * t + 1);
                s = t * c;
                for (k = 0; k < 4; k++) { /* A <- J^T A J */
                    double akp = A[4 * k + p], akq = A[4 * k + q];
                    A[4 * k + p] = c * akp - s * akq;
                    A[4 * k + q] = s * akp + c * akq;
                }
                for (k = 0; k < 4; k++) {
                    double apk = A[4 * p + k], aqk = A[4 * q + k];
                    A[4 * p + k] = c * apk - s * aqk;
                    A[4 * q + k] = s * apk + c * aqk;
                }
                for (k = 0; k < 4; k++) {
                    double vkp = V[4 * k + p], vkq = V[4 * k + q];
                    V[4 * k + p] = c * vkp - s * vkq;
                    V[4 * k + q] = s * vkp + c * vkq;
                }
            }
    }
    for (k = 1; k < 4; k++)
        if (A[5 * k] > A[5 * best])
            best = k;
    for (k = 0; k < 4; k++)
        v_out[k] = V[4 * k + best];
}

/* RMS residual of the best similarity Y ~ s Q X + c (Horn's quaternion
 * method), and the RMS distance of Y from its centroid (the scene size) */
static double similarity_rms(const double *Xs, const double *Ys, size_t n, double *size_out)
{
    double cx[3] = { 0 }, cy[3] = { 0 }, S[9] = { 0 }, N4[16], q[4], Q[9], num = 0, den = 0, sc, r2 = 0, y2 = 0;
    size_t i;
    int a, b;
    for (i = 0; i < n; i++)
        for (a = 0; a < 3; a++) {
            cx[a] += Xs[3 * i + a] / (double)n;
            cy[a] += Ys[3 * i + a] / (double)n;
        }
    for (i = 0; i < n; i++)
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                S[3 * a + b] += (Xs[3 * i + a] - cx[a]) * (Ys[3 * i + b] - cy[b]);
    N4[0] = S[0] + S[4] + S[8];
    N4[1] = N4[4] = S[5] - S[7];
    N4[2] = N4[8] = S[6] - S[2];
    N4[3] = N4[12] = S[1] - S[3];
    N4[5] = S[0] - S[4] - S[8];
    N4[6] = N4[9] = S[1] + S[3];
    N4[7] = N4[13] = S[6] + S[2];
    N4[10] = -S[0] + S[4] - S[8];
    N4[11] = N4[14] = S[5] + S[7];
    N4[15] = -S[0] - S[4] + S[8];
    eig4_max(N4, q);
    Q[0] = q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
    Q[1] = 2 * (q[1] * q[2] - q[0] * q[3]);
    Q[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
    Q[3] = 2 * (q[1] * q[2] + q[0] * q[3]);
    Q[4] = q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3];
    Q[5] = 2 * (q[2] * q[3] - q[0] * q[1]);
    Q[6] = 2 * (q[1] * q[3] - q[0] * q[2]);
    Q[7] = 2 * (q[2] * q[3] + q[0] * q[1]);
    Q[8] = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
    for (i = 0; i < n; i++) {
        double x[3], qx[3];
        for (a = 0; a < 3; a++)
            x[a] = Xs[3 * i + a] - cx[a];
        for (a = 0; a < 3; a++)
            qx[a] = dot3(Q + 3 * a, x);
        for (a = 0; a < 3; a++)
            num += qx[a] * (Ys[3 * i + a] - cy[a]);
        den += dot3(x, x);
    }
    sc = num / den;
    for (i = 0; i < n; i++) {
        double x[3], e;
        for (a = 0; a < 3; a++)
            x[a] = Xs[3 * i + a] - cx[a];
        for (a = 0; a < 3; a++) {
            e = sc * dot3(Q + 3 * a, x) + cy[a] - Ys[3 * i + a];
            r2 += e * e;
            y2 += (Ys[3 * i + a] - cy[a]) * (Ys[3 * i + a] - cy[a]);
        }
    }
    *size_out = sqrt(y2 / (double)n);
    return sqrt(r2 / (double)n);
}

/* ------------------------------------------------------------ fixture */

typedef struct pair_data {
    epi_vgg_pair p;
    gt_cam a, b;
    double Rg[9], tg[3], pp1[2], pp2[2], f1, f2;
    double *Xw; /* world points of the pair's tracks, 3n (mirrored for Model House) */
} pair_data;

static void load_pair(const char *set, int vi, int vj, pair_data *d)
{
    char dir[1024], err[512];
    double *P3 = NULL;
    size_t n3 = 0, i;
    int k, mirror = strstr(set, "house") != NULL;
    snprintf(dir, sizeof dir, "%s/%s", EPI_SHARED_DATA, set);
    ck_assert_msg(epi_vgg_load_pair(dir, vi, vj, &d->p, err, sizeof err) == 0, "%s", err);
    ck_assert_msg(d->p.has_P, "no camera matrices for %s", set);
    ck_assert_msg(epi_vgg_load_points3d(dir, &P3, &n3, err, sizeof err) == 0, "%s", err);
    d->Xw = (double *)malloc(3 * d->p.n * sizeof(double));
    ck_assert_ptr_nonnull(d->Xw);
    for (i = 0; i < d->p.n; i++) {
        ck_assert(d->p.track[i] < n3);
        for (k = 0; k < 3; k++)
            d->Xw[3 * i + k] = (mirror ? -1 : 1) * P3[3 * d->p.track[i] + k];
    }
    ck_assert_int_eq(gt_from_P(d->p.P1, mirror, P3 + 3 * d->p.track[0], &d->a), 0);
    ck_assert_int_eq(gt_from_P(d->p.P2, mirror, P3 + 3 * d->p.track[0], &d->b), 0);
    free(P3);
    gt_relative(&d->a, &d->b, d->Rg, d->tg);
    d->pp1[0] = d->a.K[2]; d->pp1[1] = d->a.K[5];
    d->pp2[0] = d->b.K[2]; d->pp2[1] = d->b.K[5];
    d->f1 = gt_focal(&d->a);
    d->f2 = gt_focal(&d->b);
}

static void free_pair(pair_data *d)
{
    epi_vgg_free(&d->p);
    free(d->Xw);
}

static epi_status run(const pair_data *d, int method, const double *x1, const double *x2, epi_recon **out)
{
    epi_recon *r = epi_recon_create();
    epi_status st;
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(epi_recon_set_principal_points(r, d->pp1, d->pp2), EPI_OK);
    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_FOCAL_METHOD, method), EPI_OK);
    if (method == EPI_FOCAL_KNOWN) {
        ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F1, d->f1), EPI_OK);
        ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_F2, d->f2), EPI_OK);
    }
    st = epi_recon_run(r, x1, x2, d->p.n);
    *out = r;
    return st;
}

static void report_estimated(const char *set, int vi, int vj, const pair_data *d, int method, double *e1, double *e2)
{
    epi_recon *r;
    epi_status st = run(d, method, d->p.x1, d->p.x2, &r);
    double f1 = 0, f2 = 0, s1 = 0, s2 = 0;
    *e1 = *e2 = HUGE_VAL;
    if (st >= 0) {
        epi_recon_get_info(r, EPI_RECON_INFO_F1, &f1);
        epi_recon_get_info(r, EPI_RECON_INFO_F2, &f2);
        epi_recon_get_info(r, EPI_RECON_INFO_F1_SD, &s1);
        epi_recon_get_info(r, EPI_RECON_INFO_F2_SD, &s2);
        *e1 = f1 / d->f1 - 1;
        *e2 = f2 / d->f2 - 1;
        printf("%s (%d,%d) %s: status %d, f1 %.1f +- %.1f (%+.1f%%), f2 %.1f +- %.1f (%+.1f%%), truth %.1f %.1f\n",
               set, vi, vj, method == EPI_FOCAL_FREE ? "FREE" : "AUTO", st, f1, s1, 100 * *e1, f2, s2, 100 * *e2,
               d->f1, d->f2);
    } else {
        printf("%s (%d,%d) %s: status %d: %s\n", set, vi, vj, method == EPI_FOCAL_FREE ? "FREE" : "AUTO", st,
               epi_recon_last_message(r));
    }
    epi_recon_free(r);
}

/* KNOWN on ideal-camera points: pose errors in degrees, 3-D RMS / size */
static epi_status known_case(const char *set, int vi, int vj, pair_data *d, double *rot, double *tr, double *rel3d)
{
    double *y1 = (double *)malloc(2 * d->p.n * sizeof(double)), *y2 = (double *)malloc(2 * d->p.n * sizeof(double));
    double *X = (double *)malloc(3 * d->p.n * sizeof(double)), R[9], t[3], size = 1, rms = 0, E = 0;
    epi_recon *r;
    epi_status st;
    ck_assert(y1 && y2 && X);
    memcpy(y1, d->p.x1, 2 * d->p.n * sizeof(double));
    memcpy(y2, d->p.x2, 2 * d->p.n * sizeof(double));
    to_ideal(&d->a, y1, d->p.n);
    to_ideal(&d->b, y2, d->p.n);
    st = run(d, EPI_FOCAL_KNOWN, y1, y2, &r);
    *rot = *tr = *rel3d = HUGE_VAL;
    if (st >= 0) {
        epi_recon_pose(r, R, t);
        epi_recon_points(r, X, d->p.n);
        epi_recon_get_info(r, EPI_RECON_INFO_REPROJECTION_ERROR, &E);
        *rot = epi_t_rot_err_deg(R, d->Rg);
        *tr = epi_t_dir_err_deg(t, d->tg);
        rms = similarity_rms(X, d->Xw, d->p.n, &size);
        *rel3d = rms / size;
        printf("%s (%d,%d) KNOWN: status %d, n %zu, E %.2f px^2, rotation error %.3f deg, translation %.3f deg, "
               "3-D RMS %.4g of size %.4g (%.3f%%)\n",
               set, vi, vj, st, d->p.n, E, *rot, *tr, rms, size, 100 * *rel3d);
    } else {
        printf("%s (%d,%d) KNOWN: status %d: %s\n", set, vi, vj, st, epi_recon_last_message(r));
    }
    epi_recon_free(r);
    free(y1);
    free(y2);
    free(X);
    return st;
}

/* ------------------------------------------------------------- tests */

static const int merton_pairs[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };

START_TEST(merton_focal_lengths)
{
    pair_data d;
    double e1, e2;
    int vi = merton_pairs[_i][0], vj = merton_pairs[_i][1];
    load_pair("merton_college_1", vi, vj, &d);
    report_estimated("merton_college_1", vi, vj, &d, EPI_FOCAL_AUTO, &e1, &e2); /* reported only */
    report_estimated("merton_college_1", vi, vj, &d, EPI_FOCAL_FREE, &e1, &e2);
    ck_assert_msg(fabs(e1) < 0.08 && fabs(e2) < 0.08, "focal errors %.1f%%, %.1f%%", 100 * e1, 100 * e2);
    free_pair(&d);
}
END_TEST

START_TEST(merton_known_focal)
{
    pair_data d;
    double rot, tr, rel;
    int vi = merton_pairs[_i][0], vj = merton_pairs[_i][1];
    load_pair("merton_college_1", vi, vj, &d);
    ck_assert_int_ge(known_case("merton_college_1", vi, vj, &d, &rot, &tr, &rel), 0);
    ck_assert_double_lt(rot, 0.5);
    ck_assert_double_lt(tr, 2.0);
    ck_assert_double_lt(rel, 0.01);
    free_pair(&d);
}
END_TEST

START_TEST(model_house_adjacent)
{
    /* estimated focal lengths are reported (many pairs defeat them); with
     * the focal lengths known every adjacent pair meets the pose bounds */
    pair_data d;
    double rot, tr, rel, e1, e2;
    int vi = _i, vj = _i + 1;
    load_pair("model_house", vi, vj, &d);
    report_estimated("model_house", vi, vj, &d, EPI_FOCAL_FREE, &e1, &e2);
    report_estimated("model_house", vi, vj, &d, EPI_FOCAL_AUTO, &e1, &e2);
    ck_assert_int_ge(known_case("model_house", vi, vj, &d, &rot, &tr, &rel), 0);
    ck_assert_double_lt(rot, 0.5);
    ck_assert_double_lt(tr, 2.0);
    free_pair(&d);
}
END_TEST

/* The calibrated case with the cameras as given (epi_recon_set_cameras):
 * every pair of both sets with at least 8 tracks, raw corners, K of the
 * ground-truth P; pose errors against the ground truth. The result must be
 * that of the caller's mapping to the ideal camera (known_case) without
 * the caller doing it. The bounds of 0.05 deg (rotation) and 0.3 deg
 * (translation direction) on the medians hold on Merton; Model House's
 * ground truth is farther from its corners (0.1-0.2 deg on its best pairs
 * with either route), so its medians are bounded where they are. */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), cmp_double);
    return 0.5 * (v[(n - 1) / 2] + v[n / 2]);
}

START_TEST(known_cameras_every_pair)
{
    static const struct { const char *set; int views; } sets[2] = { { "merton_college_1", 3 }, { "model_house", 10 } };
    double rot[2][64], tr[2][64], sq_rot[128], sq_tr[128], mr, mt;
    int si, vi, vj, np[2] = { 0, 0 }, all = 0;
    for (si = 0; si < 2; si++)
        for (vi = 0; vi < sets[si].views; vi++)
            for (vj = vi + 1; vj < sets[si].views; vj++) {
                pair_data d;
                epi_recon *r = epi_recon_create();
                double R[9], t[3], mrot, mtr, mrel;
                epi_status st;
                int k = np[si];
                load_pair(sets[si].set, vi, vj, &d);
                ck_assert_ptr_nonnull(r);
                if (d.p.n >= 8) {
                    ck_assert_int_lt(k, 64);
                    ck_assert_int_eq(epi_recon_set_cameras(r, d.a.K, d.b.K), EPI_OK);
                    st = epi_recon_run(r, d.p.x1, d.p.x2, d.p.n);
                    ck_assert_msg(st >= 0, "%s (%d,%d): status %d: %s", sets[si].set, vi, vj, st,
                                  epi_recon_last_message(r));
                    epi_recon_pose(r, R, t);
                    rot[si][k] = epi_t_rot_err_deg(R, d.Rg);
                    tr[si][k] = epi_t_dir_err_deg(t, d.tg);
                    printf("%s (%d,%d) cameras: status %d, n %zu, rotation error %.4f deg, translation %.4f deg\n",
                           sets[si].set, vi, vj, st, d.p.n, rot[si][k], tr[si][k]);
                    ck_assert_int_ge(known_case(sets[si].set, vi, vj, &d, &mrot, &mtr, &mrel), 0);
                    epi_recon_free(r); /* the square-pixel model on the raw corners, for comparison */
                    if (run(&d, EPI_FOCAL_KNOWN, d.p.x1, d.p.x2, &r) >= 0) {
                        epi_recon_pose(r, R, t);
                        sq_rot[np[0] + np[1]] = epi_t_rot_err_deg(R, d.Rg);
                        sq_tr[np[0] + np[1]] = epi_t_dir_err_deg(t, d.tg);
                    } else {
                        sq_rot[np[0] + np[1]] = sq_tr[np[0] + np[1]] = HUGE_VAL;
                    }
                    ck_assert_double_lt(fabs(mrot - rot[si][k]), 0.01);
                    ck_assert_double_lt(fabs(mtr - tr[si][k]), 0.01);
                    np[si]++;
                }
                epi_recon_free(r);
                free_pair(&d);
            }
    {
        double ar[128], at[128];
        memcpy(ar, rot[0], (size_t)np[0] * sizeof(double));
        memcpy(ar + np[0], rot[1], (size_t)np[1] * sizeof(double));
        memcpy(at, tr[0], (size_t)np[0] * sizeof(double));
        memcpy(at + np[0], tr[1], (size_t)np[1] * sizeof(double));
        all = np[0] + np[1];
        mr = median(ar, all);
        mt = median(at, all);
    }
    printf("known cameras, all %d pairs: median rotation error %.4f deg, translation direction %.4f deg (square-pixel "
           "model with f = sqrt(fx fy) on the same corners: %.4f deg, %.4f deg)\n", all, mr, mt, median(sq_rot, all),
           median(sq_tr, all));
    ck_assert_double_le(mr, 0.25);
    ck_assert_double_le(mt, 0.35);
    for (si = 0; si < 2; si++) {
        mr = median(rot[si], np[si]);
        mt = median(tr[si], np[si]);
        printf("known cameras, %s, %d pairs: median rotation error %.4f deg, translation direction %.4f deg\n",
               sets[si].set, np[si], mr, mt);
    }
    ck_assert_double_le(median(rot[0], np[0]), 0.05);
    ck_assert_double_le(median(tr[0], np[0]), 0.3);
}
END_TEST

/* Robust reconstruction with the cameras as given: in every pair of both
 * sets with at least 20 tracks, 30% of the correspondences (a seeded
 * choice) get a random point of image 2's bounding box instead. The robust
 * path (LO-RANSAC, defaults) on all of them against the plain fit on the
 * surviving true correspondences: >= 95% of the true ones kept, outliers'
 * 3-D points NaN, and on Merton median pose errors within 1.2x of the plain
 * fit's (plus 0.005 deg). Model House is printed and bounded at 1.6x: its
 * poses move by 0.2-0.5 deg when one true correspondence is dropped or one
 * mismatch that lies within a pixel of its epipolar line is kept (both
 * printed per pair), which is the size of its ground truth's own error. */
START_TEST(robust_thirty_percent_mismatches)
{
    static const struct { const char *set; int views; } sets[2] = { { "merton_college_1", 3 }, { "model_house", 10 } };
    double er[2][128], ep[2][128];
    size_t kept = 0, truth = 0;
    int si, vi, vj, np = 0, np_merton = 0;
    unsigned long long rng = 12345;
    for (si = 0; si < 2; si++)
        for (vi = 0; vi < sets[si].views; vi++)
            for (vj = vi + 1; vj < sets[si].views; vj++) {
                pair_data d;
                epi_recon *r = epi_recon_create(), *p = epi_recon_create();
                double R[9], t[3], lo[2] = { HUGE_VAL, HUGE_VAL }, hi[2] = { -HUGE_VAL, -HUGE_VAL };
                double *x2 = NULL, *y1 = NULL, *y2 = NULL, *X = NULL;
                unsigned char *bad = NULL, *mask = NULL;
                size_t n, i, m = 0, k, bad_kept = 0;
                double model = -1.0, thr = 0.0;
                load_pair(sets[si].set, vi, vj, &d);
                n = d.p.n;
                ck_assert_ptr_nonnull(r);
                ck_assert_ptr_nonnull(p);
                if (n >= 20) {
                    ck_assert_int_lt(np, 128);
                    x2 = (double *)malloc(2 * n * sizeof(double));
                    y1 = (double *)malloc(2 * n * sizeof(double));
                    y2 = (double *)malloc(2 * n * sizeof(double));
                    X = (double *)malloc(3 * n * sizeof(double));
                    bad = (unsigned char *)calloc(n, 1);
                    mask = (unsigned char *)malloc(n);
                    ck_assert(x2 && y1 && y2 && X && bad && mask);
                    memcpy(x2, d.p.x2, 2 * n * sizeof(double));
                    for (i = 0; i < n; i++)
                        for (k = 0; k < 2; k++) {
                            lo[k] = fmin(lo[k], x2[2 * i + k]);
                            hi[k] = fmax(hi[k], x2[2 * i + k]);
                        }
                    for (k = 0; k < (3 * n) / 10;) { /* 30% distinct rows */
                        rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
                        i = (size_t)((rng >> 33) % n);
                        if (bad[i])
                            continue;
                        bad[i] = 1;
                        rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
                        x2[2 * i] = lo[0] + (hi[0] - lo[0]) * (double)(rng >> 11) / 9007199254740992.0;
                        rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
                        x2[2 * i + 1] = lo[1] + (hi[1] - lo[1]) * (double)(rng >> 11) / 9007199254740992.0;
                        k++;
                    }
                    for (i = 0; i < n; i++)
                        if (!bad[i]) {
                            memcpy(y1 + 2 * m, d.p.x1 + 2 * i, 2 * sizeof(double));
                            memcpy(y2 + 2 * m, d.p.x2 + 2 * i, 2 * sizeof(double));
                            m++;
                        }
                    ck_assert_int_eq(epi_recon_set_cameras(p, d.a.K, d.b.K), EPI_OK);
                    ck_assert_int_ge(epi_recon_run(p, y1, y2, m), 0);
                    epi_recon_pose(p, R, t);
                    ep[0][np] = epi_t_rot_err_deg(R, d.Rg);
                    ep[1][np] = epi_t_dir_err_deg(t, d.tg);
                    ck_assert_int_eq(epi_recon_set_cameras(r, d.a.K, d.b.K), EPI_OK);
                    ck_assert_int_eq(epi_recon_set_param(r, EPI_RECON_ROBUST, EPI_RECON_ROBUST_LO_RANSAC), EPI_OK);
                    ck_assert_msg(epi_recon_run(r, d.p.x1, x2, n) >= 0, "%s (%d,%d): %s", sets[si].set, vi, vj,
                                  epi_recon_last_message(r));
                    epi_recon_pose(r, R, t);
                    er[0][np] = epi_t_rot_err_deg(R, d.Rg);
                    er[1][np] = epi_t_dir_err_deg(t, d.tg);
                    ck_assert_int_eq(epi_recon_inliers(r, mask, n), EPI_OK);
                    ck_assert_int_eq(epi_recon_points(r, X, n), EPI_OK);
                    for (i = 0; i < n; i++) {
                        ck_assert(mask[i] ? isfinite(X[3 * i]) : isnan(X[3 * i]));
                        if (!bad[i]) {
                            truth++;
                            kept += mask[i];
                        }
                        bad_kept += bad[i] && mask[i];
                    }
                    epi_recon_get_info(r, EPI_RECON_INFO_MODEL, &model);
                    epi_recon_get_info(r, EPI_RECON_INFO_ROBUST_THRESHOLD, &thr);
                    printf("%s (%d,%d) 30%% mismatches: n %zu, robust %.4f / %.4f deg, plain on the true %zu "
                           "%.4f / %.4f deg; model %g, threshold %.3g px, mismatches kept %zu\n", sets[si].set, vi,
                           vj, n, er[0][np], er[1][np], m, ep[0][np], ep[1][np], model, thr, bad_kept);
                    np++;
                    np_merton += si == 0;
                }
                free(x2); free(y1); free(y2); free(X); free(bad); free(mask);
                epi_recon_free(r);
                epi_recon_free(p);
                free_pair(&d);
            }
    {
        double mr = median(er[0], np_merton), mt = median(er[1], np_merton), pr = median(ep[0], np_merton),
               pt = median(ep[1], np_merton); /* before the medians of all sort the arrays */
        printf("robust, 30%% mismatches, Merton, %d pairs: median rotation %.4f deg (plain %.4f), translation "
               "%.4f deg (%.4f)\n", np_merton, mr, pr, mt, pt);
        ck_assert_double_le(mr, 1.2 * pr + 0.005);
        ck_assert_double_le(mt, 1.2 * pt + 0.005);
        mr = median(er[0], np);
        mt = median(er[1], np);
        pr = median(ep[0], np);
        pt = median(ep[1], np);
        printf("robust, 30%% mismatches, %d pairs: median rotation %.4f deg (plain on the true ones %.4f), "
               "translation %.4f deg (%.4f); true correspondences kept %zu of %zu (%.1f%%)\n", np, mr, pr, mt, pt,
               kept, truth, 100.0 * (double)kept / (double)truth);
        ck_assert_double_le(mr, 1.6 * pr + 0.005);
        ck_assert_double_le(mt, 1.6 * pt + 0.005);
        ck_assert_double_ge((double)kept, 0.95 * (double)truth);
    }
}
END_TEST

int main(void)
{
    char probe[1024];
    FILE *f;
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;
    snprintf(probe, sizeof probe, "%s/merton_college_1/2D/001.P", EPI_SHARED_DATA);
    f = fopen(probe, "r");
    if (f == NULL) {
        printf("%s not found: skipped\n", probe);
        return 77;
    }
    fclose(f);
    snprintf(probe, sizeof probe, "%s/model_house/3D/house.000.P", EPI_SHARED_DATA);
    f = fopen(probe, "r");
    if (f == NULL) {
        printf("%s not found: skipped\n", probe);
        return 77;
    }
    fclose(f);
    s = suite_create("recon_vgg");
    tc = tcase_create("real");
    tcase_add_loop_test(tc, merton_focal_lengths, 0, 3);
    tcase_add_loop_test(tc, merton_known_focal, 0, 3);
    tcase_add_loop_test(tc, model_house_adjacent, 0, 9);
    tcase_add_test(tc, known_cameras_every_pair);
    tcase_add_test(tc, robust_thirty_percent_mismatches);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_set_fork_status(sr, CK_NOFORK); /* keep the printed table in order */
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

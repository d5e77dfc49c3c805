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
#include "vgg_pair.h"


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


int main(void)
{
    static const char *const need[] = { "merton_college_1/2D/001.P", "model_house/3D/house.000.P" };
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;
    if (!epi_t_have_data(EPI_SHARED_DATA, need, 2))
        return 77;
    s = suite_create("recon_vgg");
    tc = tcase_create("real");
    tcase_add_loop_test(tc, merton_focal_lengths, 0, 3);
    tcase_add_loop_test(tc, merton_known_focal, 0, 3);
    tcase_add_loop_test(tc, model_house_adjacent, 0, 9);
    tcase_add_test(tc, known_cameras_every_pair);
    tcase_set_timeout(tc, 120);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_set_fork_status(sr, CK_NOFORK); /* keep the printed table in order */
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* SPDX-License-Identifier: BSD-3-Clause */
/* Robust reconstruction on real data (Oxford VGG, ../shared/data) with
 * random mismatches; the ground truth as in check_recon_vgg.c (vgg_pair.h).
 * Exits 77 (skipped) when the data are absent. */
#include "vgg_pair.h"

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
    static const char *const need[] = { "merton_college_1/2D/001.P", "model_house/3D/house.000.P" };
    Suite *s;
    TCase *tc;
    SRunner *sr;
    int failed;
    if (!epi_t_have_data(EPI_SHARED_DATA, need, 2))
        return 77;
    s = suite_create("recon_vgg_robust");
    tc = tcase_create("real");
    tcase_add_test(tc, robust_thirty_percent_mismatches);
    tcase_set_timeout(tc, 300);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_set_fork_status(sr, CK_NOFORK); /* keep the printed table in order */
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

// SPDX-License-Identifier: BSD-3-Clause
// OpenCV's findHomography and decomposeHomographyMat behind a C interface
// for bench/homography.
#include "opencv_h.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <vector>

extern "C" int epi_bench_cv_find_homography(int which, const double *x1, const double *x2, size_t n, double thr,
                                            double H_out[9])
{
    static const int methods[4] = { 0, cv::LMEDS, cv::RANSAC, cv::USAC_MAGSAC };
    std::vector<cv::Point2d> p1(n), p2(n);
    for (size_t i = 0; i < n; i++) {
        p1[i] = cv::Point2d(x1[2 * i], x1[2 * i + 1]);
        p2[i] = cv::Point2d(x2[2 * i], x2[2 * i + 1]);
    }
    try {
        cv::Mat H = cv::findHomography(p1, p2, methods[which], thr, cv::noArray(), 2000, 0.999);
        if (H.empty())
            return -1;
        for (int k = 0; k < 9; k++)
            H_out[k] = H.at<double>(k / 3, k % 3);
    } catch (const cv::Exception &) {
        return -1;
    }
    return 0;
}

extern "C" int epi_bench_cv_decompose(const double H[9], const double K[9], double R_out[36], double t_out[12],
                                      double n_out[12])
{
    cv::Mat Hm(3, 3, CV_64F), Km(3, 3, CV_64F);
    for (int k = 0; k < 9; k++) {
        Hm.at<double>(k / 3, k % 3) = H[k];
        Km.at<double>(k / 3, k % 3) = K[k];
    }
    std::vector<cv::Mat> Rs, ts, ns;
    int m;
    try {
        m = cv::decomposeHomographyMat(Hm, Km, Rs, ts, ns);
    } catch (const cv::Exception &) {
        return 0;
    }
    if (m > 4)
        m = 4;
    for (int s = 0; s < m; s++)
        for (int k = 0; k < 9; k++) {
            R_out[9 * s + k] = Rs[s].at<double>(k / 3, k % 3);
            if (k < 3) {
                t_out[3 * s + k] = ts[s].at<double>(k, 0);
                n_out[3 * s + k] = ns[s].at<double>(k, 0);
            }
        }
    return m;
}

extern "C" const char *epi_bench_cv_version(void) { return CV_VERSION; }

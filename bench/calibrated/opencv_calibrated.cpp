// SPDX-License-Identifier: BSD-3-Clause
// OpenCV's calibrated pose pipeline for the comparison in bench/calibrated.
#include "opencv_calibrated.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

extern "C" void epi_bench_cv_cal_sequential(void) { cv::setNumThreads(0); }

extern "C" int epi_bench_cv_pose(const double *y1, const double *y2, size_t n, int method, double threshold,
                                 double R_out[9], double t_out[3])
{
    try {
        cv::Mat p1(static_cast<int>(n), 1, CV_64FC2, const_cast<double *>(y1));
        cv::Mat p2(static_cast<int>(n), 1, CV_64FC2, const_cast<double *>(y2));
        cv::Mat I = cv::Mat::eye(3, 3, CV_64F), mask, R, t;
        cv::Mat E = cv::findEssentialMat(p1, p2, I, method == EPI_BENCH_CV_MAGSAC ? cv::USAC_MAGSAC : cv::RANSAC,
                                         0.999, threshold, mask);
        if (E.rows != 3 || E.cols != 3)
            return -1;
        cv::recoverPose(E, p1, p2, I, R, t, mask);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++)
                R_out[3 * i + j] = R.at<double>(i, j);
            t_out[i] = t.at<double>(i, 0);
        }
        return 0;
    } catch (...) {
        return -1;
    }
}

// SPDX-License-Identifier: BSD-3-Clause
// OpenCV's five-point solver for the comparison in bench/speed.
#include "opencv_emat.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

extern "C" int epi_bench_cv_five_point(const double *y1, const double *y2, double E_out[90])
{
    try {
        cv::Mat p1(5, 1, CV_64FC2, const_cast<double *>(y1));
        cv::Mat p2(5, 1, CV_64FC2, const_cast<double *>(y2));
        cv::Mat E = cv::findEssentialMat(p1, p2, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, 0.999, 1e-3);
        if (E.cols != 3 || E.rows % 3 != 0 || E.rows > 30)
            return -1;
        for (int i = 0; i < E.rows; i++)
            for (int j = 0; j < 3; j++)
                E_out[3 * i + j] = E.at<double>(i, j);
        return E.rows / 3;
    } catch (...) {
        return -1;
    }
}

// SPDX-License-Identifier: BSD-3-Clause
// OpenCV's robust estimators for the comparison in bench/robust.
#include "opencv_robust.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <cmath>

namespace {

struct Method {
    const char *name;
    int id;
};

const Method methods[] = {
    { "OpenCV FM_RANSAC", cv::FM_RANSAC },
    { "OpenCV FM_LMEDS", cv::FM_LMEDS },
    { "OpenCV USAC_DEFAULT", cv::USAC_DEFAULT },
    { "OpenCV USAC_ACCURATE", cv::USAC_ACCURATE },
    { "OpenCV USAC_MAGSAC", cv::USAC_MAGSAC },
};
const int nmethods = static_cast<int>(sizeof methods / sizeof methods[0]);

} // namespace

extern "C" int epi_rb_cv_count(void) { return nmethods; }

extern "C" const char *epi_rb_cv_name(int k) { return (k >= 0 && k < nmethods) ? methods[k].name : "?"; }

extern "C" const char *epi_rb_cv_version(void) { return CV_VERSION; }

extern "C" void epi_rb_cv_setup(unsigned long seed)
{
    cv::setNumThreads(0);
    cv::theRNG().state = static_cast<uint64_t>(seed) + 1;
}

extern "C" int epi_rb_cv_find(int k, const double *x1, const double *x2, size_t n, double threshold,
                              double confidence, int max_iters, double F_out[9], unsigned char *mask_out)
{
    if (k < 0 || k >= nmethods)
        return -1;
    try {
        cv::Mat p1(static_cast<int>(n), 1, CV_64FC2, const_cast<double *>(x1));
        cv::Mat p2(static_cast<int>(n), 1, CV_64FC2, const_cast<double *>(x2));
        cv::Mat mask;
        cv::Mat F = cv::findFundamentalMat(p1, p2, methods[k].id, threshold, confidence, max_iters, mask);
        if (F.rows != 3 || F.cols != 3)
            return -1; // OpenCV returns an empty matrix when it fails
        cv::Mat Fd;
        F.convertTo(Fd, CV_64F);
        double nrm = 0.0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                F_out[3 * i + j] = Fd.at<double>(i, j);
                nrm += F_out[3 * i + j] * F_out[3 * i + j];
            }
        nrm = std::sqrt(nrm);
        if (!(nrm > 0.0))
            return -1;
        for (int i = 0; i < 9; i++)
            F_out[i] /= nrm;
        if (mask_out != nullptr) {
            if (mask.total() != n)
                return -1;
            cv::Mat m8;
            mask.convertTo(m8, CV_8U);
            for (size_t i = 0; i < n; i++)
                mask_out[i] = m8.data[i] != 0;
        }
        return 0;
    } catch (...) {
        return -1;
    }
}

// SPDX-License-Identifier: BSD-3-Clause
// OpenCV's 8-point algorithm for the comparison in bench/speed.
#include "opencv_fm.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <vector>

namespace {

struct Prepared {
    std::vector<cv::Point2f> p1, p2;
};

int copy_out(const cv::Mat &F, double F_out[9])
{
    if (F.rows != 3 || F.cols != 3)
        return -1; // OpenCV returns an empty matrix when it fails
    cv::Mat Fd;
    F.convertTo(Fd, CV_64F);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            F_out[3 * i + j] = Fd.at<double>(i, j);
    return 0;
}

} // namespace

extern "C" const char *epi_bench_cv_version(void) { return CV_VERSION; }

extern "C" void epi_bench_cv_sequential(void) { cv::setNumThreads(0); }

extern "C" int epi_bench_cv_8point_f64(const double *x1, const double *x2, size_t n, double F_out[9])
{
    try {
        cv::Mat p1(static_cast<int>(n), 1, CV_64FC2, const_cast<double *>(x1));
        cv::Mat p2(static_cast<int>(n), 1, CV_64FC2, const_cast<double *>(x2));
        return copy_out(cv::findFundamentalMat(p1, p2, cv::FM_8POINT), F_out);
    } catch (...) {
        return -1;
    }
}

extern "C" void *epi_bench_cv_prepare_f32(const double *x1, const double *x2, size_t n)
{
    try {
        Prepared *p = new Prepared;
        p->p1.resize(n);
        p->p2.resize(n);
        for (size_t i = 0; i < n; i++) {
            p->p1[i] = cv::Point2f(static_cast<float>(x1[2 * i]), static_cast<float>(x1[2 * i + 1]));
            p->p2[i] = cv::Point2f(static_cast<float>(x2[2 * i]), static_cast<float>(x2[2 * i + 1]));
        }
        return p;
    } catch (...) {
        return nullptr;
    }
}

extern "C" int epi_bench_cv_8point_f32(void *prepared, double F_out[9])
{
    try {
        const Prepared *p = static_cast<const Prepared *>(prepared);
        return copy_out(cv::findFundamentalMat(p->p1, p->p2, cv::FM_8POINT), F_out);
    } catch (...) {
        return -1;
    }
}

extern "C" void epi_bench_cv_release_f32(void *prepared) { delete static_cast<Prepared *>(prepared); }
